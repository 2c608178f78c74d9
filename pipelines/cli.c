/* SPDX-License-Identifier: MIT
 * The option tables and the shared parser of cli.h, and the man page and bash completion
 * generated from them. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define FLAG(n, s, id) {n, s, NULL, id, NULL}
#define VAL(n, s, m, id, v) {n, s, m, id, v}

/* ids: the short letter where there is one, else 256 + k (the commands use these numbers). */
static const struct cli_option run_opts[] = {
    VAL("output", 'o', "FILE", 'o', "@file"),
    VAL("bed", 0, "BED.h5", OPT_RUN_BED, "@file"),
    VAL("cycles", 0, "N", OPT_RUN_CYCLES, NULL),
    VAL("steps", 0, "N", OPT_RUN_STEPS, NULL),
    VAL("seed", 0, "S", OPT_RUN_SEED, NULL),
    VAL("threads", 0, "T", OPT_RUN_THREADS, NULL),
    VAL("resume", 0, "CHECKPOINT", OPT_RUN_RESUME, "@file"),
    VAL("checkpoint-minutes", 0, "M", OPT_RUN_CHECKPOINT_MINUTES, NULL),
    VAL("checkpoint-steps", 0, "N", OPT_RUN_CHECKPOINT_STEPS, NULL),
    FLAG("force", 0, OPT_RUN_FORCE),
    VAL("author", 0, "NAME", OPT_RUN_AUTHOR, NULL),
    VAL("progress-json", 0, "FILE", OPT_RUN_PROGRESS_JSON, "@file"),
    FLAG("quiet", 'q', 'q'),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option pour_opts[] = {
    VAL("output", 'o', "BED.h5", 'o', "@file"),
    VAL("seed", 's', "S", 's', NULL),
    FLAG("force", 0, OPT_POUR_FORCE),
    VAL("author", 0, "NAME", OPT_POUR_AUTHOR, NULL),
    VAL("progress-json", 0, "FILE", OPT_POUR_PROGRESS_JSON, "@file"),
    FLAG("quiet", 'q', 'q'),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option info_opts[] = {
    FLAG("json", 0, OPT_INFO_JSON),
    FLAG("layout", 0, OPT_INFO_LAYOUT),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option scene_opts[] = {
    FLAG("keys", 0, OPT_SCENE_KEYS),
    VAL("check", 0, "FILE", OPT_SCENE_CHECK, "@file"),
    FLAG("list", 0, OPT_SCENE_LIST),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option render_opts[] = {
    VAL("output", 'o', "DIR|FILE.png", 'o', "@file"),
    VAL("time", 0, "T", OPT_RENDER_TIME, NULL),
    VAL("cycle", 0, "C", OPT_RENDER_CYCLE, NULL),
    VAL("frame", 0, "K", OPT_RENDER_FRAME, NULL),
    FLAG("all", 0, OPT_RENDER_ALL),
    VAL("width", 0, "W", OPT_RENDER_WIDTH, NULL),
    VAL("height", 0, "H", OPT_RENDER_HEIGHT, NULL),
    VAL("slab", 0, "CM", OPT_RENDER_SLAB, NULL),
    VAL("color", 0, "MODE", OPT_RENDER_COLOR, "kind layer speed"),
    VAL("view", 0, "VIEW", OPT_RENDER_VIEW, "section perspective"),
    VAL("vmax", 0, "CM_PER_S", OPT_RENDER_VMAX, NULL),
    VAL("window", 0, "auto|first|XLO,XHI,ZLO,ZHI", OPT_RENDER_WINDOW, "auto first"),
    VAL("movie", 0, "OUT.mp4", OPT_RENDER_MOVIE, "@file"),
    VAL("duration", 0, "SECONDS", OPT_RENDER_DURATION, NULL),
    VAL("fps", 0, "N", OPT_RENDER_FPS, NULL),
    FLAG("rgba", 0, OPT_RENDER_RGBA),
    VAL("level", 0, "0-9", OPT_RENDER_LEVEL, "0 1 2 3 4 5 6 7 8 9"),
    VAL("font", 0, "FILE.ttf", OPT_RENDER_FONT, "@file"),
    FLAG("timing", 0, OPT_RENDER_TIMING),
    FLAG("quiet", 'q', 'q'),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option export_opts[] = {
    VAL("format", 0, "FORMAT", OPT_EXPORT_FORMAT, "lammps-dump vtk"),
    VAL("output", 'o', "FILE|DIR", 'o', "@file"),
    VAL("time", 0, "T", OPT_EXPORT_TIME, NULL),
    VAL("cycle", 0, "C", OPT_EXPORT_CYCLE, NULL),
    VAL("frame", 0, "K", OPT_EXPORT_FRAME, NULL),
    FLAG("all", 0, OPT_EXPORT_ALL),
    FLAG("force", 0, OPT_EXPORT_FORCE),
    FLAG("quiet", 'q', 'q'),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option report_opts[] = {
    VAL("output", 'o', "DIR", 'o', "@file"),
    VAL("set", 0, "NAME", OPT_REPORT_SET, NULL),
    VAL("eta", 0, "X", OPT_REPORT_ETA, NULL),
    VAL("grain", 0, "LEN", OPT_REPORT_GRAIN, NULL),
    VAL("depth", 0, "LEN", OPT_REPORT_DEPTH, NULL),
    VAL("rise-speed", 0, "V", OPT_REPORT_RISE_SPEED, NULL),
    VAL("rise-fraction", 0, "F", OPT_REPORT_RISE_FRACTION, NULL),
    VAL("rise-law", 0, "C,BETA", OPT_REPORT_RISE_LAW, NULL),
    VAL("body", 0, "SPEC", OPT_REPORT_BODY, NULL),
    VAL("bodies", 0, "FILE", OPT_REPORT_BODIES, "@file"),
    VAL("radius-rule", 0, "RULE", OPT_REPORT_RADIUS_RULE, "mean_semiaxes volume_equivalent given"),
    VAL("data", 0, "DIR", OPT_REPORT_DATA, "@file"),
    FLAG("list", 0, OPT_REPORT_LIST),
    FLAG("help", 'h', 'h'),
    {0},
};

/* The backend options `sweep run` and the scaling commands share (sw_backend_take). */
#define BACKEND_OPTS                                                                            \
    VAL("jobs", 'j', "N", 'j', NULL), FLAG("slurm", 0, OPT_BK_SLURM),                           \
        FLAG("slurm-dry-run", 0, OPT_BK_SLURM_DRY_RUN),                                         \
        VAL("partition", 0, "P", OPT_BK_PARTITION, NULL), VAL("time", 0, "T", OPT_BK_TIME, NULL), \
        VAL("array-max", 0, "M", OPT_BK_ARRAY_MAX, NULL),                                       \
        VAL("chunk", 0, "K", OPT_BK_CHUNK, NULL), VAL("sbatch-arg", 0, "ARG", OPT_BK_SBATCH_ARG, NULL)

static const struct cli_option sweep_plan_opts[] = {
    FLAG("test-size", 0, OPT_SWEEP_TEST_SIZE),
    FLAG("runs", 0, OPT_SWEEP_RUNS),
    FLAG("estimate", 0, OPT_SWEEP_ESTIMATE),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option sweep_run_opts[] = {
    VAL("output", 'o', "DIR", 'o', "@file"),
    BACKEND_OPTS,
    FLAG("test-size", 0, OPT_SWEEP_TEST_SIZE),
    FLAG("quiet", 'q', 'q'),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option sweep_task_opts[] = {
    FLAG("bed", 0, OPT_SWEEP_BED),
    VAL("chunk", 0, "K", OPT_SWEEP_CHUNK, NULL),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option sweep_plot_opts[] = {
    VAL("output", 'o', "FILE.png", 'o', "@file"),
    VAL("x", 0, "AXIS", OPT_PLOT_X, NULL),
    VAL("y", 0, "COLUMN|AXIS", OPT_PLOT_Y, NULL),
    VAL("z", 0, "COLUMN", OPT_PLOT_Z, NULL),
    VAL("width", 0, "W", OPT_PLOT_WIDTH, NULL),
    VAL("height", 0, "H", OPT_PLOT_HEIGHT, NULL),
    FLAG("help", 'h', 'h'),
    {0},
};
static const struct cli_option help_only_opts[] = {
    FLAG("help", 'h', 'h'),
    {0},
};

#define SCALING_COMMON_OPTS                                                                      \
    VAL("output", 'o', "DIR", 'o', "@file"), BACKEND_OPTS, FLAG("quick", 0, OPT_SCALING_QUICK),    \
        FLAG("test-size", 0, OPT_SCALING_TEST_SIZE), VAL("seeds", 0, "N", OPT_SCALING_SEEDS, NULL), \
        VAL("seed", 0, "S", OPT_SCALING_SEED, NULL),                                             \
        VAL("cycles", 0, "N", OPT_SCALING_CYCLES, NULL),                                         \
        VAL("checkpoint-minutes", 0, "M", OPT_SCALING_CHECKPOINT_MINUTES, NULL),                 \
        VAL("scene", 0, "FILE", OPT_SCALING_SCENE, "@file"), FLAG("quiet", 'q', 'q'),            \
        FLAG("help", 'h', 'h')

static const struct cli_option scaling_gravity_opts[] = {
    SCALING_COMMON_OPTS,
    VAL("bodies", 0, "LIST", OPT_SCALING_BODIES, NULL),
    VAL("fixed-k", 0, "LIST|none", OPT_SCALING_FIXED_K, "none"),
    {0},
};

static const struct cli_option scaling_critical_opts[] = {
    SCALING_COMMON_OPTS,
    VAL("bed", 0, "NAME", OPT_SCALING_BED, "default shallow deep wide"),
    VAL("omegas", 0, "LIST", OPT_SCALING_OMEGAS, NULL),
    VAL("amplitudes", 0, "LIST", OPT_SCALING_AMPLITUDES, NULL),
    {0},
};

/* `scaling critical-speed --from DIR ...` and `scaling convection RUN.h5` parse their own
 * command lines (scaling_critical.c, convection_run.c; cli_next never sees these tables): the
 * tables are here for the man page and the completion, and name the options their --help
 * lists. The ids are unused. */
enum {
    OPT_CSF_FROM = 256,
    OPT_CSF_BED,
    OPT_CSF_WHERE,
    OPT_CSF_SET,
    OPT_CSF_POINTS,
    OPT_CSF_FITS
};
static const struct cli_option scaling_critical_from_opts[] = {
    VAL("from", 0, "DIR", OPT_CSF_FROM, "@file"),
    VAL("bed", 0, "NAME", OPT_CSF_BED, "default shallow deep wide"),
    VAL("where", 0, "KEY=VALUE", OPT_CSF_WHERE, NULL),
    VAL("set", 0, "KEY=VALUE", OPT_CSF_SET, NULL),
    VAL("output", 'o', "FIG.png", 'o', "@file"),
    VAL("points", 0, "CSV", OPT_CSF_POINTS, "@file"),
    VAL("fits", 0, "CSV", OPT_CSF_FITS, "@file"),
    FLAG("help", 'h', 'h'),
    {0},
};

static const struct cli_option scaling_convection_opts[] = {
    VAL("output", 'o', "DIR", 'o', "@file"),
    FLAG("help", 'h', 'h'),
    {0},
};

/* A command's options in a second mode, offered with its table's (each name once). */
static const struct {
    const char *command;
    const struct cli_option *opts;
} cli_more[] = {
    {"scaling critical-speed", scaling_critical_from_opts},
    {0},
};

const struct cli_command cli_commands[] = {
    {"run", run_opts, "@file"},
    {"pour", pour_opts, "@file"},
    {"info", info_opts, "@file"},
    {"scene", scene_opts, NULL},
    {"render", render_opts, "@file"},
    {"export", export_opts, "@file"},
    {"report", report_opts, "itokawa eros moon ceres sylvia earth"},
    {"scaling gravity", scaling_gravity_opts, NULL},
    {"scaling critical-speed", scaling_critical_opts, NULL},
    {"scaling convection", scaling_convection_opts, "@file"},
    {"sweep plan", sweep_plan_opts, "@file"},
    {"sweep run", sweep_run_opts, "@file"},
    {"sweep task", sweep_task_opts, "@file"},
    {"sweep status", help_only_opts, "@file"},
    {"sweep collect", help_only_opts, "@file"},
    {"sweep plot", sweep_plot_opts, "@file"},
    {0},
};

/* The length of a table name's first word ("sweep" of "sweep run"). */
static size_t first_word(const char *name) { return strcspn(name, " "); }

int cli_subcommands(const char *command, char *out, size_t cap)
{
    size_t n = strlen(command), used = 0;
    int k = 0;
    if (cap)
        out[0] = 0;
    for (const struct cli_command *c = cli_commands; c->name; c++)
        if (!strncmp(c->name, command, n) && c->name[n] == ' ' && used < cap) {
            used += (size_t)snprintf(out + used, cap - used, "%s%s", k ? " " : "", c->name + n + 1);
            k++;
        }
    return k;
}

const struct cli_command *cli_find(const char *name)
{
    for (const struct cli_command *c = cli_commands; c->name; c++)
        if (!strcmp(c->name, name))
            return c;
    return NULL;
}

int cli_edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    int d[64][64];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int sub = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
            d[i][j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
        }
    return d[la][lb] > 99 ? 99 : d[la][lb];
}

static const struct cli_option *find_long(const struct cli_command *c, const char *name, size_t n)
{
    for (const struct cli_option *o = c->opts; o->name; o++)
        if (strlen(o->name) == n && !strncmp(o->name, name, n))
            return o;
    return NULL;
}

static const struct cli_option *find_short(const struct cli_command *c, int ch)
{
    for (const struct cli_option *o = c->opts; o->name; o++)
        if (o->short_name && o->short_name == ch)
            return o;
    return NULL;
}

/* The k-th option of c for the man page and the completion: its table's, then those of its
 * second mode (cli_more) whose name the table does not have; NULL after the last. */
static const struct cli_option *documented_option(const struct cli_command *c, size_t k)
{
    const struct cli_option *o = c->opts;
    for (; o->name; o++)
        if (!k--)
            return o;
    for (size_t m = 0; cli_more[m].command; m++)
        if (!strcmp(cli_more[m].command, c->name))
            for (o = cli_more[m].opts; o->name; o++)
                if (!find_long(c, o->name, strlen(o->name)) && !k--)
                    return o;
    return NULL;
}

/* " (did you mean --cycles?)" for the nearest long name within a third of its length, else "";
 * a word that starts a long name (an abbreviation) always gets its completion suggested. */
static void suggest(const struct cli_command *c, const char *name, size_t n, char *out, size_t cap)
{
    char word[64];
    snprintf(word, sizeof word, "%.*s", (int)(n < 63 ? n : 63), name);
    const struct cli_option *best = NULL;
    int bd = 99;
    for (const struct cli_option *o = c->opts; o->name; o++) {
        int d = !strncmp(o->name, word, strlen(word)) ? 1 : cli_edit_distance(word, o->name);
        if (d < bd)
            bd = d, best = o;
    }
    out[0] = 0;
    if (best && bd <= 1 + (int)strlen(best->name) / 3)
        snprintf(out, cap, " (did you mean --%s?)", best->name);
}

/* Check every word against the table before getopt_long sees it: an abbreviation or unknown
 * name, a value given to a flag and a missing value are reported here, in one line. */
static int check_words(const struct cli_parser *p)
{
    const char *cmd = p->cmd->name;
    for (int i = 1; i < p->argc; i++) {
        const char *w = p->argv[i];
        if (!strcmp(w, "--"))
            return 0;
        if (w[0] != '-' || !w[1])
            continue; /* a positional word */
        if (w[1] == '-') {
            const char *name = w + 2, *eq = strchr(name, '=');
            size_t n = eq ? (size_t)(eq - name) : strlen(name);
            const struct cli_option *o = find_long(p->cmd, name, n);
            if (!o) {
                char hint[96];
                suggest(p->cmd, name, n, hint, sizeof hint);
                fprintf(stderr, "regolith %s: unknown option '--%.*s'%s; see regolith %s --help\n",
                        cmd, (int)n, name, hint, cmd);
                return -1;
            }
            if (!o->metavar && eq) {
                fprintf(stderr, "regolith %s: option --%s takes no value (got '%s'); see "
                                "regolith %s --help\n", cmd, o->name, w, cmd);
                return -1;
            }
            if (o->metavar && !eq) {
                if (i + 1 >= p->argc) {
                    fprintf(stderr, "regolith %s: option --%s needs a value (%s); see regolith "
                                    "%s --help\n", cmd, o->name, o->metavar, cmd);
                    return -1;
                }
                i++;
            }
            continue;
        }
        for (const char *s = w + 1; *s; s++) { /* -q, -qo FILE, -oFILE */
            const struct cli_option *o = find_short(p->cmd, *s);
            if (!o) {
                fprintf(stderr, "regolith %s: unknown option '-%c'; see regolith %s --help\n",
                        cmd, *s, cmd);
                return -1;
            }
            if (o->metavar) {
                if (!s[1] && i + 1 >= p->argc) {
                    fprintf(stderr, "regolith %s: option -%c needs a value (%s); see regolith "
                                    "%s --help\n", cmd, *s, o->metavar, cmd);
                    return -1;
                }
                if (!s[1])
                    i++;
                break;
            }
        }
    }
    return 0;
}

void cli_begin(struct cli_parser *p, const char *command, int argc, char **argv)
{
    memset(p, 0, sizeof *p);
    p->cmd = cli_find(command);
    p->argc = argc;
    p->argv = argv;
    optind = 1;
    opterr = 0;
}

int cli_next(struct cli_parser *p, const char **value)
{
    *value = NULL;
    if (!p->cmd) /* a command without a table: a programming error, reported */
        return fprintf(stderr, "regolith: no option table\n"), CLI_ERROR;
    if (!p->checked) {
        p->checked = 1;
        if (check_words(p))
            return CLI_ERROR;
        size_t n = 0;
        for (const struct cli_option *o = p->cmd->opts; o->name; o++)
            n++;
        struct option *lo = p->longopts;
        if (n + 1 > sizeof p->longopts / sizeof p->longopts[0])
            return fprintf(stderr, "regolith %s: option table too long\n", p->cmd->name),
                   CLI_ERROR;
        memset(p->longopts, 0, sizeof p->longopts);
        char *s = p->optstring;
        *s++ = ':';
        for (size_t k = 0; k < n; k++) {
            const struct cli_option *o = &p->cmd->opts[k];
            lo[k] = (struct option){o->name, o->metavar ? required_argument : no_argument, NULL,
                                    o->id};
            if (o->short_name && s < p->optstring + sizeof p->optstring - 3) {
                *s++ = (char)o->short_name;
                if (o->metavar)
                    *s++ = ':';
            }
        }
        *s = 0;
    }
    int c = getopt_long(p->argc, p->argv, p->optstring, p->longopts, NULL);
    if (c == -1)
        return CLI_END;
    if (c == '?' || c == ':') { /* check_words has seen every word; kept for safety */
        fprintf(stderr, "regolith %s: bad option '%s'; see regolith %s --help\n", p->cmd->name,
                p->argv[optind - 1], p->cmd->name);
        return CLI_ERROR;
    }
    *value = optarg;
    return c;
}

void cli_end(struct cli_parser *p) { (void)p; }

/* ---------------------------------------------------------------- man page and completion */

static void roff_text(FILE *out, const char *s)
{
    int bol = 1;
    for (; *s; s++) {
        if (bol && (*s == '.' || *s == '\''))
            fputs("\\&", out);
        if (*s == '\\')
            fputs("\\e", out);
        else if (*s == '-')
            fputs("\\-", out);
        else
            fputc(*s, out);
        bol = *s == '\n';
    }
}

void cli_write_man(FILE *out, const char *version, void (*help)(const char *cmd, FILE *out))
{
    fprintf(out, ".\\\" Generated by `regolith help --man` from the option tables and --help texts.\n"
                 ".TH REGOLITH 1 \"\" \"regolith %s\" \"User Commands\"\n"
                 ".SH NAME\nregolith \\- soft\\-sphere DEM of the Brazil\\-nut effect in low "
                 "gravity\n.SH SYNOPSIS\n", version);
    for (const struct cli_command *c = cli_commands; c->name; c++) {
        fprintf(out, ".B regolith %s\n", c->name);
        const struct cli_option *o;
        for (size_t k = 0; (o = documented_option(c, k)); k++) {
            fprintf(out, "[\\fB\\-\\-");
            roff_text(out, o->name);
            fprintf(out, "\\fR");
            if (o->metavar) {
                fprintf(out, "=\\fI");
                roff_text(out, o->metavar);
                fprintf(out, "\\fR");
            }
            fprintf(out, "]\n");
        }
        fprintf(out, ".br\n");
    }
    fprintf(out, ".SH DESCRIPTION\nEvery command takes \\fB\\-\\-opt VALUE\\fR or "
                 "\\fB\\-\\-opt=VALUE\\fR; long options are spelled out in full (an abbreviation "
                 "is an unknown option). Scenes and plans are looked up in $REGOLITH_DATA, the "
                 "source tree's data/ and the installed data folder.\n");
    for (const struct cli_command *c = cli_commands; c->name; c++) {
        size_t w = first_word(c->name);
        if (c > cli_commands && first_word(c[-1].name) == w && !strncmp(c[-1].name, c->name, w))
            continue; /* one section per command: "sweep", not each sub-command */
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)w, c->name);
        fprintf(out, ".SH \"regolith %s\"\n.nf\n", name);
        char *buf = NULL;
        size_t len = 0;
        FILE *m = open_memstream(&buf, &len);
        if (m) {
            help(name, m);
            fclose(m);
            roff_text(out, buf);
            free(buf);
        }
        fprintf(out, "\n.fi\n");
    }
    fprintf(out, ".SH EXIT STATUS\n0 ok, 1 run error (the run or writing failed, or it was "
                 "interrupted), 2 usage, scene or input error.\n.SH ENVIRONMENT\n.TP\n"
                 ".B REGOLITH_DATA\nthe data folder (scenes/, bodies.csv, ...), searched first\n");
}

/* One `case` arm: the options of table c, the values after those that take one, and the
 * positional words. */
static void completion_arm(FILE *out, const struct cli_command *c)
{
    fprintf(out, "    \"%s\")\n        opts=\"", c->name);
    const struct cli_option *o;
    for (size_t k = 0; (o = documented_option(c, k)); k++)
        fprintf(out, "--%s ", o->name);
    fprintf(out, "\"\n        case $prev in\n");
    for (size_t k = 0; (o = documented_option(c, k)); k++) {
        if (!o->metavar)
            continue;
        fprintf(out, "        --%s", o->name);
        if (o->short_name)
            fprintf(out, "|-%c", o->short_name);
        if (o->values && !strcmp(o->values, "@file"))
            fprintf(out, ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n");
        else if (o->values)
            fprintf(out, ") COMPREPLY=($(compgen -W \"%s\" -- \"$cur\")); return ;;\n", o->values);
        else
            fprintf(out, ") return ;;\n");
    }
    fprintf(out, "        esac\n");
    if (c->positional && !strcmp(c->positional, "@file"))
        fprintf(out, "        [[ $cur != -* ]] && { COMPREPLY=($(compgen -f -- \"$cur\")); "
                     "return; }\n");
    else if (c->positional)
        fprintf(out, "        [[ $cur != -* ]] && { COMPREPLY=($(compgen -W \"%s\" -- "
                     "\"$cur\")); return; }\n", c->positional);
    fprintf(out, "        ;;\n");
}

void cli_write_completion(FILE *out)
{
    fprintf(out, "# bash completion for regolith, generated by `regolith help --bash-completion`\n"
                 "# from the option tables of pipelines/cli.c.\n_regolith()\n{\n"
                 "    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
                 "    if [ \"$COMP_CWORD\" -eq 1 ]; then\n"
                 "        COMPREPLY=($(compgen -W \"");
    for (const struct cli_command *c = cli_commands; c->name; c++) {
        size_t w = first_word(c->name);
        if (c == cli_commands || first_word(c[-1].name) != w || strncmp(c[-1].name, c->name, w))
            fprintf(out, "%.*s ", (int)w, c->name);
    }
    fprintf(out, "version help --help --version\" -- \"$cur\"))\n        return\n"
                 "    fi\n    local opts= key=${COMP_WORDS[1]}\n    case $key in\n");
    /* a command with sub-commands: complete them second, then key on both words */
    for (const struct cli_command *c = cli_commands; c->name; c++) {
        size_t w = first_word(c->name);
        if (!c->name[w] || (c > cli_commands && !strncmp(c[-1].name, c->name, w + 1)))
            continue;
        char name[64], subs[512];
        snprintf(name, sizeof name, "%.*s", (int)w, c->name);
        cli_subcommands(name, subs, sizeof subs);
        fprintf(out, "    %s)\n        if [ \"$COMP_CWORD\" -eq 2 ]; then\n"
                     "            COMPREPLY=($(compgen -W \"%s --help%s\" -- \"$cur\"))\n"
                     "            return\n        fi\n        key=\"$key ${COMP_WORDS[2]}\" ;;\n",
                name, subs, !strcmp(name, "sweep") ? " --keys" : "");
    }
    fprintf(out, "    esac\n    case $key in\n");
    for (const struct cli_command *c = cli_commands; c->name; c++)
        completion_arm(out, c);
    fprintf(out, "    esac\n    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n}\n"
                 "complete -F _regolith regolith\n");
}
