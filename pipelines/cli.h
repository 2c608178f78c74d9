/* SPDX-License-Identifier: MIT
 * The option tables of the commands run, pour, info, scene, render, export, report and the
 * sub-commands of sweep and scaling ("sweep run", "scaling gravity", ...), and the one
 * parser they share (getopt_long underneath). The same tables generate the man page and the bash
 * completion (`regolith help --man`, `regolith help --bash-completion`, run at build time).
 *
 * Rules every command follows:
 *  - `--opt VALUE` and `--opt=VALUE` are the same; short options take `-o VALUE` or `-oVALUE`;
 *  - long options are spelled out in full: an abbreviation (`run --cycle` for `--cycles`) is an
 *    unknown option, never a silent match (getopt_long's prefix matching is switched off by
 *    checking every word against the table before getopt_long sees it);
 *  - an unknown option, a missing value or a value given to a flag is one line on stderr naming
 *    the option, a "did you mean" when a table entry is near, and a hint to `--help`; exit 2. */
#ifndef REGOLITH_CLI_H
#define REGOLITH_CLI_H

#include <getopt.h>
#include <stddef.h>
#include <stdio.h>

struct cli_option {
    const char *name;    /* long name without "--" */
    int short_name;      /* 'o' for -o, 0 = none */
    const char *metavar; /* NULL = a flag; else the value's name in synopses ("FILE") */
    int id;              /* what cli_next returns: short_name when there is one, else >= 256 */
    const char *values;  /* for completion: space-separated choices, "@file" (a path), NULL */
};

struct cli_command {
    const char *name;              /* "run", or a sub-command: "sweep run" */
    const struct cli_option *opts; /* ends with {0} */
    const char *positional;        /* completion of non-option words: "@file" or NULL */
};

/* Every command with an option table, in `regolith --help` order; ends with {0}. */
extern const struct cli_command cli_commands[];
const struct cli_command *cli_find(const char *name);

/* The ids cli_next returns for long options without a short letter (pipelines/cli.c). */
enum {
    OPT_RUN_BED = 256,
    OPT_RUN_CYCLES = 257,
    OPT_RUN_STEPS = 258,
    OPT_RUN_SEED = 259,
    OPT_RUN_THREADS = 260,
    OPT_RUN_RESUME = 261,
    OPT_RUN_CHECKPOINT_MINUTES = 262,
    OPT_RUN_CHECKPOINT_STEPS = 263,
    OPT_RUN_FORCE = 264,
    OPT_RUN_AUTHOR = 265,
    OPT_RUN_PROGRESS_JSON = 266,
};
enum {
    OPT_POUR_FORCE = 256,
    OPT_POUR_AUTHOR = 257,
    OPT_POUR_PROGRESS_JSON = 258,
};
enum {
    OPT_INFO_JSON = 256,
    OPT_INFO_LAYOUT = 257,
};
enum {
    OPT_SCENE_KEYS = 256,
    OPT_SCENE_CHECK = 257,
    OPT_SCENE_LIST = 258,
};
enum {
    OPT_RENDER_TIME = 256,
    OPT_RENDER_CYCLE = 257,
    OPT_RENDER_FRAME = 258,
    OPT_RENDER_ALL = 259,
    OPT_RENDER_WIDTH = 260,
    OPT_RENDER_HEIGHT = 261,
    OPT_RENDER_SLAB = 262,
    OPT_RENDER_COLOR = 263,
    OPT_RENDER_VIEW = 264,
    OPT_RENDER_VMAX = 265,
    OPT_RENDER_WINDOW = 266,
    OPT_RENDER_MOVIE = 267,
    OPT_RENDER_DURATION = 268,
    OPT_RENDER_FPS = 269,
    OPT_RENDER_RGBA = 270,
    OPT_RENDER_LEVEL = 271,
    OPT_RENDER_FONT = 272,
    OPT_RENDER_TIMING = 273,
};
enum {
    OPT_EXPORT_FORMAT = 256,
    OPT_EXPORT_TIME = 257,
    OPT_EXPORT_CYCLE = 258,
    OPT_EXPORT_FRAME = 259,
    OPT_EXPORT_ALL = 260,
    OPT_EXPORT_FORCE = 261,
};
enum {
    OPT_REPORT_SET = 256,
    OPT_REPORT_ETA = 257,
    OPT_REPORT_GRAIN = 258,
    OPT_REPORT_DEPTH = 259,
    OPT_REPORT_RISE_SPEED = 260,
    OPT_REPORT_RISE_FRACTION = 261,
    OPT_REPORT_RISE_LAW = 262,
    OPT_REPORT_BODY = 263,
    OPT_REPORT_BODIES = 264,
    OPT_REPORT_RADIUS_RULE = 265,
    OPT_REPORT_DATA = 266,
    OPT_REPORT_LIST = 267,
};

/* The backend options of `sweep run` and both scaling commands (-j is 'j'). */
enum {
    OPT_BK_SLURM = 256,
    OPT_BK_SLURM_DRY_RUN = 257,
    OPT_BK_PARTITION = 258,
    OPT_BK_TIME = 259,
    OPT_BK_ARRAY_MAX = 260,
    OPT_BK_CHUNK = 261,
    OPT_BK_SBATCH_ARG = 262,
    OPT_BK_END = 263,
};
enum {
    OPT_SWEEP_TEST_SIZE = OPT_BK_END,
    OPT_SWEEP_RUNS,
    OPT_SWEEP_ESTIMATE,
    OPT_SWEEP_BED,
    OPT_SWEEP_CHUNK, /* sweep task --chunk */
};
enum { /* sweep plot (sweep_plot.c) */
    OPT_PLOT_X = 256,
    OPT_PLOT_Y,
    OPT_PLOT_Z,
    OPT_PLOT_WIDTH,
    OPT_PLOT_HEIGHT,
};
enum {
    OPT_SCALING_QUICK = OPT_BK_END,
    OPT_SCALING_TEST_SIZE,
    OPT_SCALING_SEEDS,
    OPT_SCALING_SEED,
    OPT_SCALING_CYCLES,
    OPT_SCALING_CHECKPOINT_MINUTES,
    OPT_SCALING_SCENE,
    OPT_SCALING_BODIES,
    OPT_SCALING_FIXED_K,
    OPT_SCALING_BED,
    OPT_SCALING_OMEGAS,
    OPT_SCALING_AMPLITUDES,
};

enum { CLI_END = -1, CLI_ERROR = -2 };

struct cli_parser {
    const struct cli_command *cmd;
    int argc;
    char **argv;
    int checked; /* the words were checked against the table */
    struct option longopts[48]; /* no allocation: a command may return in mid-parse */
    char optstring[64];
};

/* Start parsing argv (argv[0] = the command's or sub-command's name; command is the table's
 * name, "run" or "sweep run"). */
void cli_begin(struct cli_parser *p, const char *command, int argc, char **argv);
/* The next option's id with its value in *value (NULL for a flag); CLI_END when done (the
 * positional words are then argv[optind ... argc-1], GNU order: options may follow them);
 * CLI_ERROR after printing one line. */
int cli_next(struct cli_parser *p, const char **value);
void cli_end(struct cli_parser *p); /* nothing to release today; kept for symmetry */

/* The sub-commands of a command with sub-command tables ("sweep": "plan run task ..."),
 * space-separated into out; 0 if it has none. */
int cli_subcommands(const char *command, char *out, size_t cap);

/* The Levenshtein distance between a and b, at most 99. */
int cli_edit_distance(const char *a, const char *b);

/* `regolith help --man` and `regolith help --bash-completion`: write the man page (roff, with
 * each command's --help text, got by calling help(name, stream) once per command: "sweep", not
 * "sweep run") or the completion script (sub-commands complete after their command). */
void cli_write_man(FILE *out, const char *version, void (*help)(const char *cmd, FILE *out));
void cli_write_completion(FILE *out);

#endif
