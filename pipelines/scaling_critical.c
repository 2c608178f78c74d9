/* SPDX-License-Identifier: MIT
 * `regolith scaling critical-speed --from DIR [DIR...] -o FIG.png`: M14 Fig. 9 refitted from
 * collected sweep tables, no runs. Each DIR's summary.csv (what `regolith sweep collect` writes,
 * and what data/results/m14/PLAN/ keeps) gives every run's `surfaced`, rise time
 * (`rise_time_s`, else `rise_cycle` · 2π/ω), end (`t_end_s`, else `cycles_run` · 2π/ω),
 * `bed_depth_cm` D, `seed` and `convection_cm_cycle`; the run's Ã and ω̃ come from its
 * shaking.amplitude_ratio and shaking.omega_ratio columns, or --set. A surfaced run's speed is
 * D/t_rise, a censored run's bound D/t_end (the same D: scaling/censored.c says why). Every run
 * enters: per series (a bed at fixed Ã over >= 2 ω̃, or at fixed ω̃ over >= 2 Ã) the censored
 * ML fit (scaling_fit_censored) and its seed bootstrap, and the convection zero crossing beside
 * it (scaling_fit_convection_crossing). The summary.csv is read rather than summary.h5 because
 * the published results keep only the CSV: a clean clone can refit the page's figure. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "convection_run.h"
#include "pipeline_util.h"
#include "scaling.h"

#define CS_MAX_DIRS 16
#define CS_MAX_BEDS 8
#define CS_MAX_KV 8
#define CS_MAX_ROWS 4096
#define CS_MAX_COLS 128
#define CS_LINE 16384

static void help(FILE *f)
{
    fputs("usage: regolith scaling critical-speed --from DIR [--bed NAME] [--where KEY=VALUE]\n"
          "           [--set KEY=VALUE] [--from DIR ...] -o FIG.png [--points CSV] [--fits CSV]\n"
          "\n"
          "M14 Fig. 9 from collected sweep tables, every run used: the rise speed of each run\n"
          "against v~_osc = A~ w~ (a run that did not surface as an upper limit), and per\n"
          "series -- one bed at a fixed A~ over 2 or more w~, or at a fixed w~ over 2 or more\n"
          "A~ -- v~_c from a censored (Tobit) maximum-likelihood fit of v = b (v~_osc - v~_c)\n"
          "with a fitted scatter sigma: a surfaced run contributes the normal density of its\n"
          "speed, one that did not surface P(v < depth / t_end). Its error is the larger of\n"
          "the ML standard error and a bootstrap over whole seeds (1000 resamples; with 3 or\n"
          "more seeds). Beside it, the zero crossing of the least-squares line of every run's\n"
          "convection speed against v~_osc, with the same bootstrap. Nothing is run.\n"
          "\n"
          "Each --from DIR reads DIR/summary.csv (`regolith sweep collect DIR`, or a folder of\n"
          "data/results/m14/). The options after it apply to it:\n"
          "  --bed NAME        the bed its runs belong to (default: the folder's name); folders\n"
          "                    with the same NAME are one bed\n"
          "  --where KEY=VALUE keep only the rows whose column KEY equals VALUE (as numbers)\n"
          "  --set KEY=VALUE   the value of a scene key that is not a column: shaking.\n"
          "                    amplitude_ratio and shaking.omega_ratio must be a column or set;\n"
          "                    gravity.magnitude (cm/s^2) and particles.diameter (cm) default\n"
          "                    to M14's 980 and 1\n"
          "Columns read: surfaced (0/1), bed_depth_cm D, seed, rise_time_s (or rise_cycle),\n"
          "t_end_s (or cycles_run), convection_cm_cycle (optional). A surfaced run's speed is\n"
          "D / rise time, a censored run's bound D / t_end, t = cycles * 2 pi / omega.\n"
          "\n"
          "output:\n"
          "  -o, --output FIG.png  the figure (PLplot)\n"
          "  --points CSV          one row per (bed, A~, w~): groups (Gamma~, Godoy's Gamma'\n"
          "                        and zeta'), runs, surfaced, mean speed, tightest bound,\n"
          "                        mean convection\n"
          "  --fits CSV            one row per series: v~_c, its error and method, the ML and\n"
          "                        bootstrap se, b, sigma, runs / censored / seeds, and the\n"
          "                        convection v~_c beside it, or why none\n"
          "\n"
          "exit codes: 0 ok, 1 a file could not be written, 2 usage error or a bad table\n",
          f);
}

struct kv {
    char key[64];
    double value;
};

struct source {
    const char *dir;
    char bed[64];
    struct kv where[CS_MAX_KV], set[CS_MAX_KV];
    size_t n_where, n_set;
};

/* one row of a table: a run */
struct run {
    size_t bed;
    double a, w, a_g, d_s; /* Ã, ω̃, [cm/s²], [cm] */
    long seed;
    int surfaced;
    double v;    /* [cm/s] D/t_rise if surfaced, else the bound D/t_end */
    double conv; /* [cm/cycle] convection_cm_cycle, NaN if none */
};

static int usage(const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, "regolith scaling critical-speed: ");
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "\n(see regolith scaling critical-speed --help)\n");
    return EXIT_USAGE;
}

static int parse_kv(const char *s, struct kv *kv)
{
    const char *eq = strchr(s, '=');
    if (!eq || eq == s || (size_t)(eq - s) >= sizeof kv->key)
        return -1;
    memcpy(kv->key, s, (size_t)(eq - s));
    kv->key[eq - s] = '\0';
    char *end;
    errno = 0;
    kv->value = strtod(eq + 1, &end);
    return eq[1] && !*end && !errno && isfinite(kv->value) ? 0 : -1;
}

/* Split a CSV line in place (no quoted fields: the sweep tables have none). */
static size_t split(char *line, char **field, size_t cap)
{
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line; n < cap;) {
        field[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
    }
    return n;
}

static double num(const char *s)
{
    char *end;
    double v = strtod(s, &end);
    return end != s && !*end ? v : NAN;
}

static int col_of(char **head, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(head[i], name))
            return (int)i;
    return -1;
}

/* The columns every table needs, the ones read when present (-1 if not), and the scene keys a
 * run's point is made of: a column, else --set, else M14's value (gravity, diameter only). */
static const char *const need_cols[4] = {"run_id", "surfaced", "bed_depth_cm", "seed"};
enum { OPT_RISE_TIME, OPT_RISE_CYCLE, OPT_T_END, OPT_CYCLES_RUN, OPT_CONVECTION, N_OPT };
static const char *const opt_cols[N_OPT] = {"rise_time_s", "rise_cycle", "t_end_s", "cycles_run",
                                            "convection_cm_cycle"};
static const char *const scene_keys[4] = {"shaking.amplitude_ratio", "shaking.omega_ratio",
                                          "gravity.magnitude", "particles.diameter"};

/* Where one table keeps what read_source needs. */
struct columns {
    int need[4];          /* of need_cols */
    int opt[N_OPT];       /* of opt_cols, -1 if absent */
    int key[4];           /* of scene_keys, -1 if not a column ... */
    double fixed[4];      /* ... and then its value */
    int where[CS_MAX_KV]; /* of the source's --where keys */
};

/* Find src's columns in the header of path. 0, or EXIT_USAGE after a message. */
static int find_columns(const struct source *src, const char *path, char **head, size_t nh,
                        struct columns *c)
{
    for (int i = 0; i < 4; i++)
        if ((c->need[i] = col_of(head, nh, need_cols[i])) < 0) {
            fprintf(stderr,
                    "regolith scaling critical-speed: %s:1: no column '%s' (a table of "
                    "`regolith sweep collect` has it)\n",
                    path, need_cols[i]);
            return EXIT_USAGE;
        }
    for (int i = 0; i < N_OPT; i++)
        c->opt[i] = col_of(head, nh, opt_cols[i]);
    const char *missing =
        c->opt[OPT_RISE_TIME] < 0 && c->opt[OPT_RISE_CYCLE] < 0 ? "rise_time_s or rise_cycle"
        : c->opt[OPT_T_END] < 0 && c->opt[OPT_CYCLES_RUN] < 0   ? "t_end_s or cycles_run"
                                                                : NULL;
    if (missing) {
        fprintf(stderr,
                "regolith scaling critical-speed: %s:1: no column %s (a table of `regolith "
                "sweep collect` has it)\n",
                path, missing);
        return EXIT_USAGE;
    }
    const double m14[4] = {NAN, NAN, 980, 1};
    for (int i = 0; i < 4; i++) {
        c->key[i] = col_of(head, nh, scene_keys[i]);
        c->fixed[i] = m14[i];
        for (size_t s = 0; s < src->n_set; s++)
            if (!strcmp(src->set[s].key, scene_keys[i]))
                c->fixed[i] = src->set[s].value;
        if (c->key[i] >= 0 && !isnan(c->fixed[i]) && i < 2)
            for (size_t s = 0; s < src->n_set; s++)
                if (!strcmp(src->set[s].key, scene_keys[i])) {
                    fprintf(stderr,
                            "regolith scaling critical-speed: %s: --set %s: it is a "
                            "column of the table (use --where to pick rows)\n",
                            path, scene_keys[i]);
                    return EXIT_USAGE;
                }
        if (c->key[i] < 0 && isnan(c->fixed[i])) {
            fprintf(stderr,
                    "regolith scaling critical-speed: %s: no column '%s': give "
                    "--set %s=VALUE after --from %s\n",
                    path, scene_keys[i], scene_keys[i], src->dir);
            return EXIT_USAGE;
        }
    }
    for (size_t i = 0; i < src->n_where; i++)
        if ((c->where[i] = col_of(head, nh, src->where[i].key)) < 0) {
            fprintf(stderr, "regolith scaling critical-speed: %s: --where %s: no such column\n",
                    path, src->where[i].key);
            return EXIT_USAGE;
        }
    return 0;
}

/* A time column's value in seconds: col_s [s] if present and finite, else col_c [cycles] times
 * the period. */
static double seconds_of(char **field, int col_s, int col_c, double period)
{
    double t = col_s >= 0 ? num(field[col_s]) : NAN;
    return isfinite(t) || col_c < 0 ? t : num(field[col_c]) * period;
}

/* One row (line lineno of path, already split) into *runs, unless --where drops it; counts it in
 * *n_rows. 0, or the exit code after a message. */
static int take_row(const struct source *src, const struct columns *c, size_t bed, const char *path,
                    unsigned lineno, char **field, struct run **runs, size_t *n_runs,
                    size_t *n_rows)
{
    int keep = 1;
    for (size_t i = 0; i < src->n_where; i++)
        keep &= num(field[c->where[i]]) == src->where[i].value;
    if (!keep)
        return 0;
    double v[4];
    for (int i = 0; i < 4; i++) {
        v[i] = c->key[i] >= 0 ? num(field[c->key[i]]) : c->fixed[i];
        if (!(isfinite(v[i]) && v[i] > 0)) {
            fprintf(stderr,
                    "regolith scaling critical-speed: %s:%u: %s = '%s' (a number > 0 needed)\n",
                    path, lineno, scene_keys[i], c->key[i] >= 0 ? field[c->key[i]] : "?");
            return EXIT_USAGE;
        }
    }
    double up = num(field[c->need[1]]), depth = num(field[c->need[2]]),
           seed = num(field[c->need[3]]);
    double period = 2 * M_PI / (v[1] * sqrt(v[2] / v[3]));
    double t = up == 1 ? seconds_of(field, c->opt[OPT_RISE_TIME], c->opt[OPT_RISE_CYCLE], period)
                       : seconds_of(field, c->opt[OPT_T_END], c->opt[OPT_CYCLES_RUN], period);
    const char *bad =
        up != 0 && up != 1                        ? "surfaced must be 0 or 1"
        : !(isfinite(depth) && depth > 0)         ? "bed_depth_cm must be > 0"
        : !(isfinite(seed) && seed == (long)seed) ? "seed must be a whole number"
        : !(isfinite(t) && t > 0)
            ? (up == 1 ? "a surfaced run needs rise_time_s (or rise_cycle) > 0"
                       : "a run that did not surface needs t_end_s (or cycles_run) > 0")
            : NULL;
    if (bad) {
        fprintf(stderr, "regolith scaling critical-speed: %s:%u: run %s: %s\n", path, lineno,
                field[c->need[0]], bad);
        return EXIT_USAGE;
    }
    if (*n_runs % 64 == 0) {
        struct run *grown = realloc(*runs, (*n_runs + 64) * sizeof *grown);
        if (!grown) {
            fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
            return EXIT_RUN_ERROR;
        }
        *runs = grown;
    }
    double conv = c->opt[OPT_CONVECTION] >= 0 ? num(field[c->opt[OPT_CONVECTION]]) : NAN;
    (*runs)[(*n_runs)++] = (struct run){
        bed, v[0], v[1], v[2], v[3], (long)seed, up == 1, depth / t, isfinite(conv) ? conv : NAN};
    ++*n_rows;
    return 0;
}

/* Read one source's rows into the points. 0, or the exit code after a message. */
static int read_source(const struct source *src, size_t bed, struct run **runs, size_t *n_runs,
                       size_t *n_rows)
{
    char path[PIPELINE_PATH_EXT];
    if (dem_format(path, sizeof path, "%s/summary.csv", src->dir)) {
        fprintf(stderr, "regolith scaling critical-speed: %.200s...: path too long\n", src->dir);
        return EXIT_USAGE;
    }
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr,
                "regolith scaling critical-speed: %s: cannot read: %s (collect the sweep "
                "first: regolith sweep collect %s)\n",
                path, strerror(errno), src->dir);
        return EXIT_USAGE;
    }
    static char hline[CS_LINE], line[CS_LINE];
    char *head[CS_MAX_COLS], *field[CS_MAX_COLS];
    size_t nh = fgets(hline, sizeof hline, f) ? split(hline, head, CS_MAX_COLS) : 0;
    struct columns c;
    int rc = find_columns(src, path, head, nh, &c);
    for (unsigned lineno = 2; !rc && fgets(line, sizeof line, f); lineno++) {
        if (line[0] == '\n' || line[0] == '\0')
            continue;
        size_t nf = split(line, field, CS_MAX_COLS);
        if (nf != nh) {
            fprintf(stderr,
                    "regolith scaling critical-speed: %s:%u: %zu fields, the header has %zu\n",
                    path, lineno, nf, nh);
            rc = EXIT_USAGE;
        } else {
            rc = take_row(src, &c, bed, path, lineno, field, runs, n_runs, n_rows);
        }
    }
    fclose(f);
    return rc;
}

#define CS_MAX_SERIES 16
#define CS_BOOT_RESAMPLES 1000
#define CS_BOOT_RNG_SEED 22 /* issue 22: the same tables give the same errors */

/* One series of a bed: fixed Ã (key 0) or fixed ω̃ (key 1) at value, its fits. */
struct series {
    size_t bed;
    int key;
    double value;
    struct scaling_censored_fit fit;
    int have_fit, have_boot, have_conv, have_conv_boot;
    struct scaling_bootstrap boot, conv_boot;
    struct scaling_crossing conv;
    size_t n_conv;
    double err, conv_err; /* the reported errors: max(ML or least squares, bootstrap) */
    char why[240], conv_why[240];
    struct scaling_plot_series plot;
};

/* Everything the command reads and works out, from the options to the fits. */
struct cs_run {
    struct source src[CS_MAX_DIRS]; /* the --from folders, each with its --bed/--where/--set */
    size_t n_src;
    const char *out, *points_csv, *fits_csv;
    char beds[CS_MAX_BEDS][64]; /* in order of first appearance */
    size_t n_beds, src_bed[CS_MAX_DIRS];
    struct run *runs;
    size_t n_runs, n_rows;
    struct series ser[CS_MAX_SERIES];
    size_t n_ser;
};

/* parse_args' "go on" (any other value is the exit code) */
#define CS_GO (-1)

/* A folder's default bed name: its last component, trailing slashes dropped. */
static void default_bed(const char *dir, char *bed, size_t cap)
{
    const char *base = strrchr(dir, '/');
    while (base && !base[1] && base > dir) { /* a trailing slash */
        const char *q = base - 1;
        while (q > dir && *q != '/')
            q--;
        base = q;
    }
    snprintf(bed, cap, "%s", base && *base == '/' ? base + 1 : base ? base : dir);
    bed[strcspn(bed, "/")] = '\0';
}

/* --bed, --where or --set VAL: applies to the last --from. 0, or EXIT_USAGE after a message. */
static int take_source_option(struct cs_run *r, const char *a, const char *val)
{
    if (!r->n_src)
        return usage("%s '%s' must follow the --from it applies to", a, val);
    struct source *s = &r->src[r->n_src - 1];
    if (!strcmp(a, "--bed")) {
        if (!*val || strlen(val) >= sizeof s->bed)
            return usage("--bed needs a name of 1 to 63 characters, got '%s'%s", val, "");
        snprintf(s->bed, sizeof s->bed, "%s", val);
        return 0;
    }
    int w = !strcmp(a, "--where");
    size_t *n = w ? &s->n_where : &s->n_set;
    if (*n == CS_MAX_KV)
        return usage("at most 8 %s per --from (at '%s')", a, val);
    struct kv *kv = (w ? s->where : s->set) + *n;
    if (parse_kv(val, kv))
        return usage("%s needs KEY=NUMBER, got '%s'", a, val);
    if (!w) { /* a --set key is a scene key the fit reads, given once */
        int known = 0;
        for (int i = 0; i < 4; i++)
            known |= !strcmp(kv->key, scene_keys[i]);
        if (!known)
            return usage("--set %s: not a key the fit reads (shaking.amplitude_ratio, "
                         "shaking.omega_ratio, gravity.magnitude or particles.diameter)%s",
                         kv->key, "");
        for (size_t i = 0; i < *n; i++)
            if (!strcmp(s->set[i].key, kv->key))
                return usage("--set %s given twice for --from %s", kv->key, s->dir);
    }
    ++*n;
    return 0;
}

/* The command line into r: `--opt VALUE` or `--opt=VALUE`. CS_GO, or the exit code (EXIT_OK
 * after --help). */
static int parse_args(int argc, char **argv, struct cs_run *r)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            help(stdout);
            return EXIT_OK;
        }
        const char *val, *eq = !strncmp(a, "--", 2) ? strchr(a, '=') : NULL;
        char name[32];
        if (eq) { /* --opt=VALUE, as cli.c's commands take it */
            if ((size_t)(eq - a) >= sizeof name)
                return usage("unknown option '%s'%s", a, "");
            snprintf(name, sizeof name, "%.*s", (int)(eq - a), a);
            a = name;
            val = eq + 1;
        } else {
            if (!(val = i + 1 < argc ? argv[i + 1] : NULL))
                return usage("%s needs a value%s", a, "");
            i++;
        }
        int rc = 0;
        if (!strcmp(a, "--from")) {
            if (r->n_src == CS_MAX_DIRS)
                return usage("at most 16 --from folders (got more at '%s')%s", val, "");
            r->src[r->n_src].dir = val;
            default_bed(val, r->src[r->n_src].bed, sizeof r->src[r->n_src].bed);
            r->n_src++;
        } else if (!strcmp(a, "--bed") || !strcmp(a, "--where") || !strcmp(a, "--set")) {
            rc = take_source_option(r, a, val);
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            r->out = val;
        } else if (!strcmp(a, "--points")) {
            r->points_csv = val;
        } else if (!strcmp(a, "--fits")) {
            r->fits_csv = val;
        } else {
            return usage("unknown option '%s'%s", a, "");
        }
        if (rc)
            return rc;
    }
    if (!r->n_src)
        return usage("give at least one --from DIR%s%s", "", "");
    if (!r->out)
        return usage("give -o FIG.png%s%s", "", "");
    return CS_GO;
}

/* The beds, in order of first appearance, and each source's. 0, or EXIT_USAGE. */
static int assign_beds(struct cs_run *r)
{
    for (size_t s = 0; s < r->n_src; s++) {
        size_t b = 0;
        while (b < r->n_beds && strcmp(r->beds[b], r->src[s].bed))
            b++;
        if (b == r->n_beds) {
            if (r->n_beds == CS_MAX_BEDS)
                return usage("at most 8 beds (at '%s')%s", r->src[s].bed, "");
            snprintf(r->beds[r->n_beds++], 64, "%s", r->src[s].bed);
        }
        r->src_bed[s] = b;
    }
    return 0;
}

/* Read every source's rows into r->runs. 0, or the exit code after a message. */
static int read_all(struct cs_run *r)
{
    int rc = 0;
    for (size_t s = 0; s < r->n_src && !rc; s++)
        rc = read_source(&r->src[s], r->src_bed[s], &r->runs, &r->n_runs, &r->n_rows);
    if (!rc && !r->n_rows) {
        fprintf(stderr, "regolith scaling critical-speed: no rows in the tables (check --where)\n");
        return EXIT_USAGE;
    }
    return rc;
}

/* The value of run i's key (0 Ã, 1 ω̃), and of the other key. */
static double key_of(const struct run *u, int key)
{
    return key ? u->w : u->a;
}

/* Is (bed, key = value) a series: runs at 2 or more values of the other key? */
static int is_series(const struct cs_run *r, size_t bed, int key, double value)
{
    double other = NAN;
    for (size_t i = 0; i < r->n_runs; i++) {
        const struct run *u = &r->runs[i];
        if (u->bed != bed || key_of(u, key) != value)
            continue;
        if (isnan(other))
            other = key_of(u, !key);
        else if (key_of(u, !key) != other)
            return 1;
    }
    return 0;
}

/* Every bed's series: each Ã, then each ω̃, in order of first appearance. */
static void find_series(struct cs_run *r)
{
    for (size_t b = 0; b < r->n_beds; b++)
        for (int key = 0; key < 2; key++)
            for (size_t i = 0; i < r->n_runs; i++) {
                const struct run *u = &r->runs[i];
                double value = key_of(u, key);
                size_t j = 0;
                while (j < i && !(r->runs[j].bed == b && key_of(&r->runs[j], key) == value))
                    j++;
                if (u->bed != b || j < i || !is_series(r, b, key, value))
                    continue;
                if (r->n_ser == CS_MAX_SERIES) {
                    fprintf(stderr,
                            "regolith scaling critical-speed: more than %d series; bed %s, %s = "
                            "%g and later ones are left out\n",
                            CS_MAX_SERIES, r->beds[b], key ? "w~" : "A~", value);
                    return;
                }
                struct series *s = &r->ser[r->n_ser++];
                memset(s, 0, sizeof *s);
                s->bed = b;
                s->key = key;
                s->value = value;
            }
}

/* Series s's runs into cr (censored fit: every run; convection: those with a value). */
static size_t series_runs(const struct cs_run *r, const struct series *s, int convection,
                          struct scaling_censored_run *cr)
{
    size_t m = 0;
    for (size_t i = 0; i < r->n_runs; i++) {
        const struct run *u = &r->runs[i];
        if (u->bed != s->bed || key_of(u, s->key) != s->value || (convection && isnan(u->conv)))
            continue;
        cr[m++] = (struct scaling_censored_run){u->a * u->w, u->surfaced,
                                                convection ? u->conv : u->v, u->seed};
    }
    return m;
}

/* The censored fit of series s and its seed bootstrap. */
static void fit_censored(struct series *s, const struct scaling_censored_run *cr, size_t m)
{
    struct dem_error e = {0};
    if (scaling_fit_censored(cr, m, &s->fit, &e)) {
        snprintf(s->why, sizeof s->why, "%.230s", e.message);
        return;
    }
    s->have_fit = 1;
    s->err = s->fit.v_c_se;
    s->have_boot = !scaling_bootstrap_seeds(cr, m, SCALING_BOOT_CENSORED, CS_BOOT_RESAMPLES,
                                            CS_BOOT_RNG_SEED, &s->boot, &e);
    if (s->have_boot)
        s->err = fmax(s->err, s->boot.se);
    else
        snprintf(s->why, sizeof s->why, "no bootstrap: %.210s", e.message);
}

/* The convection twin of series s and its seed bootstrap. */
static void fit_convection(struct series *s, const struct scaling_censored_run *cr, size_t m)
{
    struct dem_error e = {0};
    s->n_conv = m;
    if (scaling_fit_convection_crossing(cr, m, &s->conv, &e)) {
        snprintf(s->conv_why, sizeof s->conv_why, "%.230s", e.message);
        return;
    }
    s->have_conv = 1;
    s->conv_err = s->conv.se;
    s->have_conv_boot = !scaling_bootstrap_seeds(cr, m, SCALING_BOOT_CONVECTION, CS_BOOT_RESAMPLES,
                                                 CS_BOOT_RNG_SEED, &s->conv_boot, &e);
    if (s->have_conv_boot)
        s->conv_err = fmax(s->conv_err, s->conv_boot.se);
    else
        snprintf(s->conv_why, sizeof s->conv_why, "no bootstrap: %.210s", e.message);
}

static const char *err_method(int have, int boot)
{
    return !have ? "" : boot ? "max_ml_seed_bootstrap" : "ml";
}

/* One line on stdout for series s. */
static void print_series(const struct cs_run *r, const struct series *s)
{
    printf("  %s, %s = %g: ", r->beds[s->bed], s->key ? "w~" : "A~", s->value);
    if (s->have_fit)
        printf("v~_c = %.4g +- %.2g (%s; ML se %.2g, bootstrap se %s%.2g), b = %.3g cm/s, "
               "sigma = %.3g cm/s; %zu runs, %zu censored, %zu seeds",
               s->fit.v_c, s->err, err_method(1, s->have_boot), s->fit.v_c_se,
               s->have_boot ? "" : "n/a ", s->have_boot ? s->boot.se : NAN, s->fit.b, s->fit.sigma,
               s->fit.n, s->fit.n_censored, s->fit.n_seeds);
    else
        printf("no censored v~_c: %s", s->why);
    if (s->have_conv)
        printf("; convection zero %.4g +- %.2g (%s)\n", s->conv.value, s->conv_err,
               s->have_conv_boot ? "max_ls_seed_bootstrap" : "least_squares");
    else
        printf("; no convection zero: %s\n", s->conv_why);
}

/* Every series' fits, printed. 0, or EXIT_RUN_ERROR. */
static int fit_all(struct cs_run *r)
{
    find_series(r);
    struct scaling_censored_run *cr = malloc((r->n_runs ? r->n_runs : 1) * sizeof *cr);
    if (!cr) {
        fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
        return EXIT_RUN_ERROR;
    }
    printf("critical speed from %zu runs in %zu folder%s, %zu series: censored ML fits of "
           "v = b (v~_osc - v~_c)\n",
           r->n_rows, r->n_src, r->n_src == 1 ? "" : "s", r->n_ser);
    for (size_t k = 0; k < r->n_ser; k++) {
        struct series *s = &r->ser[k];
        fit_censored(s, cr, series_runs(r, s, 0, cr));
        fit_convection(s, cr, series_runs(r, s, 1, cr));
        print_series(r, s);
        struct scaling_plot_series *p = &s->plot;
        snprintf(p->label, sizeof p->label, "%s, %s = %g", r->beds[s->bed], s->key ? "ω̃" : "Ã",
                 s->value);
        p->bed = s->bed;
        p->have = s->have_fit;
        p->c0 = s->fit.c0;
        p->c1 = s->fit.c1;
        p->v_c = s->fit.v_c;
        p->v_c_err = s->err;
        p->conv_v_c = s->have_conv ? s->conv.value : NAN;
        p->conv_err = s->conv_err;
    }
    if (!r->n_ser)
        printf("  no series: no bed has runs at 2 or more w~ of one A~, or A~ of one w~\n");
    free(cr);
    return 0;
}

/* The figure (scaling_plot_critical_speed) at r->out. 0, or EXIT_RUN_ERROR after a message. */
static int draw_figure(const struct cs_run *r)
{
    size_t n = r->n_runs ? r->n_runs : 1;
    struct scaling_plot_bed pb[CS_MAX_BEDS];
    struct scaling_plot_series ps[CS_MAX_SERIES];
    double *buf = malloc(3 * n * sizeof *buf);
    int *up = malloc(n * sizeof *up);
    struct dem_error e = {0};
    int rc = EXIT_RUN_ERROR;
    if (!buf || !up) {
        fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
        goto done;
    }
    size_t at = 0;
    for (size_t b = 0; b < r->n_beds; b++) {
        pb[b] = (struct scaling_plot_bed){r->beds[b],       0,      buf + at, buf + n + at,
                                          buf + 2 * n + at, up + at};
        for (size_t i = 0; i < r->n_runs; i++)
            if (r->runs[i].bed == b) {
                buf[at] = r->runs[i].a * r->runs[i].w;
                buf[n + at] = r->runs[i].w;
                buf[2 * n + at] = r->runs[i].v;
                up[at++] = r->runs[i].surfaced;
                pb[b].n++;
            }
    }
    for (size_t k = 0; k < r->n_ser; k++)
        ps[k] = r->ser[k].plot;
    if (scaling_plot_critical_speed(r->out, 0, 0, pb, r->n_beds, ps, r->n_ser, &e)) {
        fprintf(stderr, "regolith scaling critical-speed: %s\n", e.message);
    } else {
        printf("figure: %s\n", r->out);
        rc = 0;
    }
done:
    free(buf);
    free(up);
    return rc;
}

/* --points: one row per (bed, Ã, ω̃), its groups (scaling_groups_compute) and its runs. */
static void write_points(FILE *f, const struct cs_run *r)
{
    fputs("bed,amplitude_ratio,omega_ratio,v_osc,gamma,gamma_godoy,zeta_godoy,runs,surfaced,"
          "speed_cm_s,speed_sd_cm_s,bound_cm_s,convection_cm_cycle\n",
          f);
    for (size_t i = 0; i < r->n_runs; i++) {
        const struct run *p = &r->runs[i];
        size_t j = 0;
        while (j < i && !(r->runs[j].bed == p->bed && r->runs[j].a == p->a &&
                          r->runs[j].w == p->w && r->runs[j].a_g == p->a_g))
            j++;
        if (j < i)
            continue; /* not the point's first run */
        size_t n = 0, n_up = 0, n_conv = 0;
        double sum = 0, sum2 = 0, bound = INFINITY, conv = 0;
        for (size_t k = i; k < r->n_runs; k++) {
            const struct run *u = &r->runs[k];
            if (!(u->bed == p->bed && u->a == p->a && u->w == p->w && u->a_g == p->a_g))
                continue;
            n++;
            if (u->surfaced) {
                n_up++;
                sum += u->v;
                sum2 += u->v * u->v;
            } else {
                bound = fmin(bound, u->v);
            }
            if (!isnan(u->conv)) {
                n_conv++;
                conv += u->conv;
            }
        }
        double mean = n_up ? sum / (double)n_up : NAN;
        double sd = n_up > 1
                        ? sqrt(fmax(0, (sum2 - (double)n_up * mean * mean) / (double)(n_up - 1)))
                        : NAN;
        struct scaling_groups g;
        if (scaling_groups_compute(p->a * p->d_s, p->w * sqrt(p->a_g / p->d_s), p->a_g, p->d_s, &g,
                                   NULL))
            g.gamma_t = g.gamma_godoy = g.zeta_godoy = NAN;
        fprintf(f, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%zu,%.17g,%.17g,%.17g,%.17g\n",
                r->beds[p->bed], p->a, p->w, p->a * p->w, g.gamma_t, g.gamma_godoy, g.zeta_godoy, n,
                n_up, mean, sd, isfinite(bound) ? bound : NAN,
                n_conv ? conv / (double)n_conv : NAN);
    }
}

/* --fits: one row per series, the censored fit and the convection twin, or why none. */
static void write_fits(FILE *f, const struct cs_run *r)
{
    fputs("bed,series_key,series_value,runs,censored,seeds,v_c,v_c_err,err_method,v_c_se_ml,"
          "v_c_se_boot,boot_failed,b_cm_s,b_se_cm_s,sigma_cm_s,weak_slope,conv_runs,conv_v_c,"
          "conv_err,conv_err_method,conv_se_ls,conv_se_boot,why,conv_why\n",
          f);
    for (size_t k = 0; k < r->n_ser; k++) {
        const struct series *s = &r->ser[k];
        const struct scaling_censored_fit *t = &s->fit;
        double nan = NAN;
        fprintf(f, "%s,%s,%.17g,%zu,%zu,%zu,%.17g,%.17g,%s,%.17g,%.17g,%zu,%.17g,%.17g,%.17g,%d,",
                r->beds[s->bed], s->key ? "omega_ratio" : "amplitude_ratio", s->value, t->n,
                t->n_censored, t->n_seeds, s->have_fit ? t->v_c : nan, s->have_fit ? s->err : nan,
                err_method(s->have_fit, s->have_boot), s->have_fit ? t->v_c_se : nan,
                s->have_boot ? s->boot.se : nan, s->have_boot ? s->boot.n_failed : 0,
                s->have_fit ? t->b : nan, s->have_fit ? t->b_se : nan, s->have_fit ? t->sigma : nan,
                t->weak_slope);
        fprintf(f, "%zu,%.17g,%.17g,%s,%.17g,%.17g,\"%s\",\"%s\"\n", s->n_conv,
                s->have_conv ? s->conv.value : nan, s->have_conv ? s->conv_err : nan,
                !s->have_conv       ? ""
                : s->have_conv_boot ? "max_ls_seed_bootstrap"
                                    : "least_squares",
                s->have_conv ? s->conv.se : nan, s->have_conv_boot ? s->conv_boot.se : nan, s->why,
                s->conv_why);
    }
}

/* One table written by body at path. 0, or EXIT_RUN_ERROR after a message. */
static int write_table(const char *path, void (*body)(FILE *, const struct cs_run *),
                       const struct cs_run *r)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "regolith scaling critical-speed: %s: cannot write: %s\n", path,
                strerror(errno));
        return EXIT_RUN_ERROR;
    }
    body(f, r);
    if (fclose(f)) {
        fprintf(stderr, "regolith scaling critical-speed: %s: write failed\n", path);
        return EXIT_RUN_ERROR;
    }
    return 0;
}

int cmd_scaling_critical_from(int argc, char **argv)
{
    static struct cs_run r; /* large (the sources' keys, the series' fits): not on the stack */
    memset(&r, 0, sizeof r);
    int rc = parse_args(argc, argv, &r);
    if (rc != CS_GO)
        return rc;
    rc = assign_beds(&r);
    if (!rc)
        rc = read_all(&r);
    if (!rc)
        rc = fit_all(&r);
    if (!rc)
        rc = draw_figure(&r);
    if (!rc && r.points_csv)
        rc = write_table(r.points_csv, write_points, &r);
    if (!rc && r.fits_csv)
        rc = write_table(r.fits_csv, write_fits, &r);
    free(r.runs);
    return rc;
}
