/* SPDX-License-Identifier: MIT
 * regolith: the command-line front end. Dispatches to the sub-commands listed in commands.h.
 * Exit codes: 0 ok, 1 run error, 2 usage or scene error. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "commands.h"

struct command {
    const char *name;
    const char *summary;
    int (*fn)(int argc, char **argv);
};

static const struct command commands[] = {
#define X(n, s) {#n, s, cmd_##n},
    REGOLITH_COMMANDS(X)
#undef X
};

static void usage(FILE *out)
{
    fprintf(out, "regolith %s: soft-sphere DEM of the Brazil-nut effect in low gravity\n\n",
            REGOLITH_VERSION);
    fprintf(out, "usage: regolith COMMAND [OPTIONS...]\n       regolith COMMAND --help\n\n");
    fprintf(out, "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(out, "\nexit codes: 0 ok, 1 run error, 2 usage or scene error\n");
}

int cmd_version(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    printf("regolith %s\n", REGOLITH_VERSION);
    return EXIT_OK;
}

int main(int argc, char **argv)
{
    /* past a file-size limit (ulimit -f) a write then fails with EFBIG, which the writers
     * report, instead of SIGXFSZ killing the process with its run unsaved */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return EXIT_OK;
    }
    if (!strcmp(argv[1], "--version"))
        return cmd_version(argc - 1, argv + 1);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "regolith: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return EXIT_USAGE;
}
