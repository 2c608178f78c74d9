/* SPDX-License-Identifier: MIT
 * `regolith pour`: load a scene and pour its bed into a bed file, with progress on stderr, to be
 * shaken many times (`regolith run --bed`). Exit codes: 0 ok, 1 run error (or interrupted), 2
 * usage or scene error. */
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

static void pour_usage(FILE *f)
{
    fprintf(f, "usage: regolith pour SCENE.ini -o BED.h5 [--seed S] [--force] [--quiet]\n"
               "                     [--author NAME] [--progress-json FILE|-]\n\n"
               "Pour the scene's bed: the intruder on the floor, the small particles dropped from\n"
               "random heights ([pour] z_min..z_max) until the bed is at rest. --seed overrides\n"
               "[scene] seed and gives an independent bed. An existing BED.h5 is replaced only\n"
               "when it is a bed file (--force: any file; never the scene itself).\n\n"
               "options:\n"
               "  -o, --output BED.h5   the bed file to write (required)\n"
               "  -s, --seed S          override [scene] seed\n"
               "  --force               replace an existing file that is not a bed file\n"
               "  --author NAME         the bed's /h5md/author (default: the login name)\n"
               "  --progress-json FILE|-  also one JSON object per progress report (-: stderr)\n"
               "  -q, --quiet           no progress on stderr\n"
               "  -h, --help            this help\n\n"
               "A scene named without a folder (default) is found in the data folders (regolith\n"
               "scene --list).\n\n"
               "example:\n  regolith pour data/scenes/default.ini -o default-bed.h5 --seed 3\n"
               "\nexit codes: 0 ok, 1 run error (pouring or writing failed, or interrupted),\n"
               "2 usage or scene error\n");
}

int cmd_pour(int argc, char **argv)
{
    const char *out = NULL, *v, *author = NULL, *pjson = NULL;
    char *cmdline = progress_join_argv(argc, argv);
    uint64_t seed = 0;
    int have_seed = 0, quiet = 0, force = 0, c;
    struct cli_parser cp;
    cli_begin(&cp, "pour", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        switch (c) {
        case 'o':
            out = v;
            break;
        case 's':
            if (pipeline_opt_u64("pour", "--seed", v, 0, UINT64_MAX, &seed))
                c = CLI_ERROR;
            have_seed = 1;
            break;
        case OPT_POUR_FORCE:
            force = 1;
            break;
        case OPT_POUR_AUTHOR:
            author = v;
            break;
        case OPT_POUR_PROGRESS_JSON:
            pjson = v;
            break;
        case 'q':
            quiet = 1;
            break;
        case 'h':
            cli_end(&cp);
            pour_usage(stdout);
            return EXIT_OK;
        }
        if (c == CLI_ERROR) {
            cli_end(&cp);
            return EXIT_USAGE;
        }
    }
    cli_end(&cp);
    if (optind != argc - 1 || !out) {
        fprintf(stderr, "regolith pour: %s; see regolith pour --help\n",
                !out ? "-o BED.h5 is required" : optind == argc ? "no scene file given"
                                                               : "one scene file at a time");
        return EXIT_USAGE;
    }
    {
        char tmp[PIPELINE_PATH_EXT];
        struct dem_error perr = {0};
        const char *inputs[] = {argv[optind]};
        snprintf(tmp, sizeof tmp, "%.4000s.tmp", out);
        if (pipeline_check_output("-o", out, PIPELINE_FILE_BED, force, inputs, 1, &perr) ||
            (pipeline_same_file(tmp, argv[optind]) &&
             snprintf(perr.message, sizeof perr.message, "-o %s: its file %s is the input %s", out,
                      tmp, argv[optind]) > 0)) {
            fprintf(stderr, "regolith pour: %s\n", perr.message);
            return EXIT_USAGE;
        }
    }
    struct dem_scene s;
    struct dem_scene_derived d;
    int rc = pipeline_load_scene(argv[optind], &s, &d);
    if (rc)
        return rc;
    if (have_seed)
        s.seed = seed;
    pipeline_catch_stop_signals();
    struct progress_ctx pc = {.quiet = quiet, .tty = isatty(2)};
    dem_provenance_set(author, cmdline);
    if (progress_json_open("pour", pjson, &pc))
        return EXIT_USAGE;
    struct dem_world *w;
    struct dem_error err = {0};
    enum dem_status st = dem_pour(&s, &d, s.seed, progress_report, &pc, &w, &err);
    progress_done(&pc);
    progress_json_close(&pc);
    if (st) {
        fprintf(stderr, "regolith pour: %s\n", err.message);
        return st == DEM_ERR_INVALID ? EXIT_USAGE : EXIT_RUN_ERROR;
    }
    st = dem_bed_write(out, w, &s, &d, s.seed, &err);
    if (st) {
        fprintf(stderr, "regolith pour: %s\n", err.message);
        dem_world_free(w);
        return EXIT_RUN_ERROR;
    }
    pipeline_print_bed(w, out);
    dem_world_free(w);
    return EXIT_OK;
}

