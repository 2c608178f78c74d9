/* SPDX-License-Identifier: MIT
 * regolith: the command-line front end. Dispatches to the sub-commands listed in commands.h.
 * Exit codes: 0 ok, 1 run error, 2 usage or scene error. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "pipeline_util.h"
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
    fprintf(out, "\nregolith help --man / --bash-completion writes the man page / the bash "
                 "completion script\n(both are installed by meson install).\n");
    fprintf(out, "\nexit codes: 0 ok, 1 run error, 2 usage or scene error\n");
}

/* A command's --help text, into out: the command prints it on stdout, which is pointed at a
 * temporary file meanwhile. */
static void command_help(const char *name, FILE *out)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        if (strcmp(commands[i].name, name))
            continue;
        FILE *tmp = tmpfile();
        if (!tmp)
            return;
        fflush(stdout);
        int saved = dup(1);
        if (saved < 0 || dup2(fileno(tmp), 1) < 0) {
            fclose(tmp);
            return;
        }
        char arg0[32], arg1[] = "--help";
        snprintf(arg0, sizeof arg0, "%s", name);
        char *argv[] = {arg0, arg1, NULL};
        commands[i].fn(2, argv);
        fflush(stdout);
        dup2(saved, 1);
        close(saved);
        rewind(tmp);
        char buf[PIPELINE_MSG];
        size_t n;
        while ((n = fread(buf, 1, sizeof buf, tmp)) > 0)
            fwrite(buf, 1, n, out);
        fclose(tmp);
    }
}

static int cmd_help(int argc, char **argv)
{
    if (argc == 2 && !strcmp(argv[1], "--man")) {
        cli_write_man(stdout, REGOLITH_VERSION, command_help);
        return EXIT_OK;
    }
    if (argc == 2 && !strcmp(argv[1], "--bash-completion")) {
        cli_write_completion(stdout);
        return EXIT_OK;
    }
    char subs[256];
    if (argc == 2 && (cli_find(argv[1]) || cli_subcommands(argv[1], subs, sizeof subs))) {
        command_help(argv[1], stdout);
        return EXIT_OK;
    }
    if (argc == 1) {
        usage(stdout);
        return EXIT_OK;
    }
    fprintf(stderr, "regolith help: give --man, --bash-completion or a command name\n");
    return EXIT_USAGE;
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
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(stdout);
        return EXIT_OK;
    }
    if (!strcmp(argv[1], "help"))
        return cmd_help(argc - 1, argv + 1);
    if (!strcmp(argv[1], "--version"))
        return cmd_version(argc - 1, argv + 1);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].fn(argc - 1, argv + 1);
    const char *near = NULL;
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (cli_edit_distance(argv[1], commands[i].name) <= 2)
            near = commands[i].name;
    fprintf(stderr, "regolith: unknown command '%s'%s%s%s; see regolith --help\n", argv[1],
            near ? " (did you mean " : "", near ? near : "", near ? "?)" : "");
    return EXIT_USAGE;
}
