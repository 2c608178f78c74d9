/* SPDX-License-Identifier: MIT
 * `regolith scene --keys | --check SCENE | --list`: every scene key with its type, unit,
 * default and range; load and validate a scene; the scenes found. Exit codes: 0 ok, 2 usage or
 * scene error. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "dem.h"
#include "pipeline_util.h"
#include "progress.h"

static int print_key(void *ctx, const struct dem_scene_key *k)
{
    const char **last = ctx;
    if (!*last || strcmp(*last, k->section))
        printf("\n[%s]\n", k->section);
    *last = k->section;
    printf("  %-18s %-12s %-9s default %-10s range %-22s %s\n", k->key, k->type, k->unit,
           k->default_value, k->range, k->doc);
    return 0;
}

static void scene_usage(FILE *f)
{
    fprintf(f, "usage: regolith scene --keys          every scene key with type, unit, default "
               "and range\n"
               "       regolith scene --check FILE    load and validate a scene\n"
               "       regolith scene --list          the scenes found (name, first comment "
               "line)\n\n"
               "A scene named without a folder (quick, default.ini) is looked up in\n"
               "$REGOLITH_DATA/scenes, the source tree's data/scenes and the installed data\n"
               "folder, in that order; --list shows which folder is used.\n\n"
               "example:\n  regolith scene --check data/scenes/default.ini\n"
               "\nexit codes: 0 ok, 2 usage error or a scene that does not load\n");
}

int cmd_scene(int argc, char **argv)
{
    struct cli_parser cp;
    const char *v, *check = NULL;
    int c, keys = 0, list = 0, n = 0;
    cli_begin(&cp, "scene", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        if (c == CLI_ERROR || c == 'h') {
            cli_end(&cp);
            if (c == 'h')
                scene_usage(stdout);
            return c == 'h' ? EXIT_OK : EXIT_USAGE;
        }
        n++;
        keys |= c == OPT_SCENE_KEYS;
        list |= c == OPT_SCENE_LIST;
        if (c == OPT_SCENE_CHECK)
            check = v;
    }
    cli_end(&cp);
    if (n != 1 || optind != argc) {
        fprintf(stderr, "regolith scene: give one of --keys, --check FILE, --list; see "
                        "regolith scene --help\n");
        return EXIT_USAGE;
    }
    if (list)
        return pipeline_list_scenes(stdout) ? EXIT_USAGE : EXIT_OK;
    if (keys) {
        struct dem_scene s;
        dem_scene_defaults(&s);
        const char *last = NULL;
        printf("scene keys: section, key, type, unit, default, range, meaning (CGS units)\n");
        dem_scene_each(&s, print_key, &last);
        return EXIT_OK;
    }
    {
        struct dem_scene s;
        struct dem_scene_derived d;
        int rc = pipeline_load_scene(check, &s, &d);
        if (rc)
            return rc;
        char found[PIPELINE_PATH_EXT];
        printf("%s: ok (a_g = %.6g cm s^-2, A = %.4g cm, omega = %.6g rad/s, k_n = %.7g g s^-2, "
               "dt = %.7g s)\n",
               pipeline_find_scene(check, found, sizeof found), d.a_g, d.amplitude, d.omega, d.k_n,
               d.dt);
        return EXIT_OK;
    }
}
