/* SPDX-License-Identifier: MIT
 * `regolith scaling critical-speed --from DIR [DIR...] -o FIG.png`: M14 Fig. 9 refitted from
 * collected sweep tables, no runs. Each DIR's summary.csv (what `regolith sweep collect` writes,
 * and what data/results/m14/PLAN/ keeps) gives every run's rise_cycle_first, rise_cycle_persist
 * and bed_depth_cm; the run's Ã and ω̃ come from its shaking.amplitude_ratio and
 * shaking.omega_ratio columns, or --set when the plan did not vary them. Rise speed of each kind
 * v = D ω / (2π k) with D = bed_depth_cm (2 z̄_s of the poured bed, M14 D6) and k the rise cycle
 * (scaling_rise_speed_of_cycle); the runs of one (bed, Ã, ω̃) make a point
 * (scaling_speed_point_compute) and each bed with >= 2 fitted points a ṽ_c ± se
 * (scaling_fit_critical_speed). The summary.csv is read rather than summary.h5 because the
 * published results keep only the CSV: a clean clone can refit the page's figure. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "convection_run.h"
#include "pipeline_ids.h"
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
          "           [--persist N]\n"
          "\n"
          "M14 Fig. 9 from collected sweep tables: the rise speed of every run against\n"
          "v~_osc = A~ w~, one symbol per bed, in two panels (left the first crossing\n"
          "z_l > 2 z_s, M14's definition; right the persistent rise), the Gamma~ = 1 line\n"
          "v~_osc = 1/w~ for each w~ shown and M14's v~_c = 1, and per bed v~_c +- se, the zero\n"
          "crossing of the weighted straight line through its points (2 or more; with 2 the\n"
          "se comes from the points' sigma alone). Nothing is run.\n"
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
          "A run's rise speed is bed_depth_cm / (k 2 pi / omega), k its rise_cycle_first or\n"
          "rise_cycle_persist. A point (one bed, A~, w~) is the mean over its runs with\n"
          "sigma = sqrt(se^2 + floor^2), floor the counting resolution of a whole cycle; it is\n"
          "fitted only if every one of its runs rose (drawn hollow otherwise).\n"
          "\n"
          "output:\n"
          "  -o, --output FIG.png  the figure (PLplot)\n"
          "  --points CSV          one row per point: groups (Gamma~, Godoy's Gamma' and zeta'),\n"
          "                        speeds and sigma of both kinds\n"
          "  --fits CSV            one row per bed and kind: v~_c, se, the line, or why none\n"
          "  --persist N           the persistence the runs used, for the right panel's title\n"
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

/* the points of all beds */
struct point {
    size_t bed;
    double a, w, a_g, d_s;
    size_t n;
    double *speed[2], *cycle[2]; /* per run */
    size_t cap;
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

static struct point *point_of(struct point **pts, size_t *n_pts, size_t bed, double a, double w,
                              double a_g, double d_s)
{
    for (size_t i = 0; i < *n_pts; i++) {
        struct point *p = &(*pts)[i];
        if (p->bed == bed && p->a == a && p->w == w && p->a_g == a_g && p->d_s == d_s)
            return p;
    }
    struct point *grown = realloc(*pts, (*n_pts + 1) * sizeof *grown);
    if (!grown)
        return NULL;
    *pts = grown;
    struct point *p = &grown[(*n_pts)++];
    memset(p, 0, sizeof *p);
    p->bed = bed;
    p->a = a;
    p->w = w;
    p->a_g = a_g;
    p->d_s = d_s;
    return p;
}

static int add_run(struct point *p, const double speed[2], const double cycle[2])
{
    if (p->n == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 4;
        for (int k = 0; k < 2; k++) {
            double *s = realloc(p->speed[k], cap * sizeof *s);
            if (s)
                p->speed[k] = s;
            double *c = realloc(p->cycle[k], cap * sizeof *c);
            if (c)
                p->cycle[k] = c;
            if (!s || !c)
                return -1;
        }
        p->cap = cap;
    }
    for (int k = 0; k < 2; k++) {
        p->speed[k][p->n] = speed[k];
        p->cycle[k][p->n] = cycle[k];
    }
    p->n++;
    return 0;
}

/* The columns every table needs, and the scene keys a run's point is made of: a column, else
 * --set, else M14's value (gravity, diameter only). */
static const char *const need_cols[4] = {"run_id", "rise_cycle_first", "rise_cycle_persist",
                                         "bed_depth_cm"};
static const char *const scene_keys[4] = {"shaking.amplitude_ratio", "shaking.omega_ratio",
                                          "gravity.magnitude", "particles.diameter"};

/* Where one table keeps what read_source needs. */
struct columns {
    int need[4];          /* of need_cols */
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

/* One row (line lineno of path, already split) into its point of bed, unless --where drops it;
 * counts it in *n_rows. 0, or the exit code after a message. */
static int take_row(const struct source *src, const struct columns *c, size_t bed, const char *path,
                    unsigned lineno, char **field, struct point **pts, size_t *n_pts,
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
    double depth = num(field[c->need[3]]), cycle[2], speed[2];
    for (int k = 0; k < 2; k++) {
        cycle[k] = num(field[c->need[1 + k]]);
        speed[k] = scaling_rise_speed_of_cycle(depth, cycle[k], v[1], v[2], v[3]);
    }
    struct point *p = point_of(pts, n_pts, bed, v[0], v[1], v[2], v[3]);
    if (!p || add_run(p, speed, cycle)) {
        fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
        return EXIT_RUN_ERROR;
    }
    ++*n_rows;
    return 0;
}

/* Every run once: a run id in two rows (the same folder given twice, a copy of it, a link to it,
 * or a table with a repeated row) would count its run twice and shrink the se. 0, or
 * EXIT_USAGE after a message naming the run and both rows. */
static int refuse_duplicates(struct pipeline_ids *seen, const struct source *src)
{
    const struct pipeline_id_row *a, *b;
    if (!pipeline_ids_duplicate(seen, &a, &b))
        return 0;
    fprintf(stderr,
            "regolith scaling critical-speed: run %s is counted twice: %s/summary.csv:%zu and "
            "%s/summary.csv:%zu (the same folder twice, a copy or a link?); give each run once\n",
            a->id, src[a->src].dir, a->line, src[b->src].dir, b->line);
    return EXIT_USAGE;
}

/* Read one source's rows into the points (each kept row's run id noted in seen, as source s).
 * 0, or the exit code after a message. */
static int read_source(const struct source *src, size_t s, size_t bed, struct pipeline_ids *seen,
                       struct point **pts, size_t *n_pts, size_t *n_rows)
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
            size_t before = *n_rows;
            rc = take_row(src, &c, bed, path, lineno, field, pts, n_pts, n_rows);
            if (!rc && *n_rows > before && pipeline_ids_add(seen, field[c.need[0]], s, lineno)) {
                fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
                rc = EXIT_RUN_ERROR;
            }
        }
    }
    fclose(f);
    return rc;
}

static const char *const kind_name[2] = {"first crossing", "persistent rise"};
static const char *const kind_key[2] = {"first", "persist"};

/* Everything the command reads and works out, from the options to the fits. */
struct cs_run {
    struct source src[CS_MAX_DIRS]; /* the --from folders, each with its --bed/--where/--set */
    size_t n_src;
    const char *out, *points_csv, *fits_csv;
    unsigned persist;
    char beds[CS_MAX_BEDS][64]; /* in order of first appearance */
    size_t n_beds, src_bed[CS_MAX_DIRS];
    struct point *pts;
    size_t n_pts, n_rows;
    /* point i, kind k: sp[2 i + k] and fitted[k n_pts + i]; arr holds the columns below */
    struct scaling_speed_point *sp;
    int *fitted;
    double *arr, *vosc, *omg, *spd[2], *sig[2];
    struct scaling_crossing cross[CS_MAX_BEDS][2]; /* valid where have[b][k] */
    int have[CS_MAX_BEDS][2];
    size_t n_fit[CS_MAX_BEDS][2];
    char why[CS_MAX_BEDS][2][320]; /* why bed b has no fit of kind k */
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
    if (parse_kv(val, (w ? s->where : s->set) + *n))
        return usage("%s needs KEY=NUMBER, got '%s'", a, val);
    ++*n;
    return 0;
}

/* The tables of a --from folder that no output may replace. */
static const char *const cs_folder_tables[4] = {"summary.csv", "summary.h5", "points.csv",
                                                "sweep.tsv"};

/* -o is a .png, and no output is an input (a --from folder's table, by name or through a link)
 * or another output. CS_GO, or EXIT_USAGE after a message. */
static int check_outputs(const struct cs_run *r)
{
    size_t ol = strlen(r->out);
    if (ol < 5 || strcmp(r->out + ol - 4, ".png"))
        return usage("-o %s: the figure is a PNG file (FIG.png)%s", r->out, "");
    static char names[CS_MAX_DIRS * 4 + 2][PIPELINE_PATH_EXT];
    const char *inputs[CS_MAX_DIRS * 4 + 2];
    size_t n = 0;
    for (size_t s = 0; s < r->n_src; s++)
        for (size_t t = 0; t < 4; t++) {
            if (dem_format(names[n], sizeof names[n], "%s/%s", r->src[s].dir, cs_folder_tables[t]))
                return usage("--from %.200s...: path too long%s", r->src[s].dir, "");
            inputs[n] = names[n];
            n++;
        }
    const char *outs[3] = {r->out, r->points_csv, r->fits_csv};
    static const char *const opts[3] = {"-o", "--points", "--fits"};
    for (int o = 0; o < 3; o++) {
        struct dem_error e = {0};
        if (!outs[o])
            continue;
        if (pipeline_check_not_input(opts[o], outs[o], inputs, n, &e))
            return usage("%s%s", e.message, "");
        for (int q = 0; q < o; q++)
            if (outs[q] && pipeline_input_of(outs[o], &outs[q], 1) == 0)
                return usage("%s and %s name one file; give each its own", opts[q], opts[o]);
    }
    return CS_GO;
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
        } else if (!strcmp(a, "--persist")) {
            char *end;
            long p = strtol(val, &end, 10);
            if (*end || p < 1 || p > 1000)
                return usage("--persist needs a whole number in 1..1000, got '%s'%s", val, "");
            r->persist = (unsigned)p;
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
    return check_outputs(r);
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

/* Read every source's rows and make each (bed, Ã, ω̃) a point of both kinds
 * (scaling_speed_point_compute). 0, or the exit code after a message. */
static int compute_points(struct cs_run *r)
{
    int rc = 0;
    struct pipeline_ids seen = {0};
    for (size_t s = 0; s < r->n_src && !rc; s++)
        rc = read_source(&r->src[s], s, r->src_bed[s], &seen, &r->pts, &r->n_pts, &r->n_rows);
    if (!rc)
        rc = refuse_duplicates(&seen, r->src);
    pipeline_ids_free(&seen);
    if (rc)
        return rc;
    size_t n = r->n_pts;
    r->sp = calloc(n ? 2 * n : 1, sizeof *r->sp);
    r->arr = calloc(n ? 6 * n : 1, sizeof *r->arr);
    r->fitted = calloc(n ? 2 * n : 1, sizeof *r->fitted);
    if (!r->sp || !r->arr || !r->fitted) {
        fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
        return EXIT_RUN_ERROR;
    }
    if (!r->n_rows) {
        fprintf(stderr, "regolith scaling critical-speed: no rows in the tables (check --where)\n");
        return EXIT_USAGE;
    }
    r->vosc = r->arr;
    r->omg = r->arr + n;
    for (int k = 0; k < 2; k++) {
        r->spd[k] = r->arr + (2 + k) * n;
        r->sig[k] = r->arr + (4 + k) * n;
    }
    for (size_t i = 0; i < n; i++) {
        const struct point *p = &r->pts[i];
        r->vosc[i] = p->a * p->w;
        r->omg[i] = p->w;
        for (int k = 0; k < 2; k++) {
            struct scaling_speed_point *q = &r->sp[2 * i + k];
            struct dem_error e = {0};
            if (scaling_speed_point_compute(p->speed[k], p->cycle[k], p->n, q, &e)) {
                fprintf(stderr, "regolith scaling critical-speed: bed %s, A~ %g w~ %g: %s\n",
                        r->beds[p->bed], p->a, p->w, e.message);
                return EXIT_USAGE;
            }
            r->spd[k][i] = q->mean;
            r->sig[k][i] = q->sigma;
            r->fitted[k * n + i] = q->fitted;
        }
    }
    return 0;
}

/* Bed b's v~_c of kind k (scaling_fit_critical_speed) through its fitted points, or why none;
 * one line on stdout. fx, fy, fs: scratch of n_pts each. */
static void fit_bed(struct cs_run *r, size_t b, int k, double *fx, double *fy, double *fs)
{
    size_t m = 0, n_with = 0;
    for (size_t i = 0; i < r->n_pts; i++) {
        if (r->pts[i].bed != b)
            continue;
        n_with += r->sp[2 * i + k].n_rose > 0;
        if (!r->fitted[k * r->n_pts + i])
            continue;
        fx[m] = r->vosc[i];
        fy[m] = r->spd[k][i];
        fs[m] = r->sig[k][i];
        m++;
    }
    r->n_fit[b][k] = m;
    struct scaling_crossing *c = &r->cross[b][k];
    char *why = r->why[b][k];
    struct dem_error e = {0};
    if (m >= 2 && !scaling_fit_critical_speed(fx, fy, fs, m, c, &e)) {
        r->have[b][k] = 1;
        why[0] = '\0';
        printf("  %s, %s: v~_c = %.4g +- %.2g (%zu points%s)\n", r->beds[b], kind_name[k], c->value,
               c->se_scaled, m,
               m == 2                  ? "; a line through 2 points, se from their sigma only"
               : c->line.chisq_dof > 1 ? "; se Birge-scaled"
                                       : "");
        return;
    }
    if (m >= 2)
        snprintf(why, sizeof r->why[b][k], "the fit failed: %.250s", e.message);
    else
        snprintf(why, sizeof r->why[b][k],
                 "%zu point%s where every run rose (%zu with any rise); a line needs 2", m,
                 m == 1 ? "" : "s", n_with);
    printf("  %s, %s: no v~_c: %s\n", r->beds[b], kind_name[k], why);
}

/* The summary line and every bed's fits of both kinds. 0, or EXIT_RUN_ERROR. */
static int fit_beds(struct cs_run *r)
{
    size_t cap = r->n_pts ? r->n_pts : 1;
    double *fx = malloc(cap * sizeof *fx), *fy = malloc(cap * sizeof *fy),
           *fs = malloc(cap * sizeof *fs);
    int rc = fx && fy && fs ? 0 : EXIT_RUN_ERROR;
    if (!rc) {
        printf("critical speed from %zu runs in %zu folder%s: rise speed = bed_depth_cm / (k 2 "
               "pi / omega)\n",
               r->n_rows, r->n_src, r->n_src == 1 ? "" : "s");
        for (size_t b = 0; b < r->n_beds; b++)
            for (int k = 0; k < 2; k++)
                fit_bed(r, b, k, fx, fy, fs);
    }
    free(fx);
    free(fy);
    free(fs);
    return rc;
}

/* Each bed's points copied contiguously into bx (6 columns of n_pts) and bf (2 of n_pts), and
 * pb[b] pointed at them. */
static void lay_out_beds(const struct cs_run *r, struct scaling_plot_bed *pb, double *bx, int *bf)
{
    size_t n = r->n_pts, at = 0;
    for (size_t b = 0; b < r->n_beds; b++) {
        pb[b].label = r->beds[b];
        pb[b].n = 0;
        pb[b].v_osc = bx + at;
        pb[b].omega_t = bx + n + at;
        for (int k = 0; k < 2; k++) {
            pb[b].speed[k] = bx + (2 + k) * n + at;
            pb[b].sigma[k] = bx + (4 + k) * n + at;
            pb[b].fitted[k] = bf + k * n + at;
        }
        for (size_t i = 0; i < n; i++) {
            if (r->pts[i].bed != b)
                continue;
            bx[at] = r->vosc[i];
            bx[n + at] = r->omg[i];
            for (int k = 0; k < 2; k++) {
                bx[(2 + k) * n + at] = r->spd[k][i];
                bx[(4 + k) * n + at] = r->sig[k][i];
                bf[k * n + at] = r->fitted[k * n + i];
            }
            at++;
            pb[b].n++;
        }
        for (int k = 0; k < 2; k++)
            pb[b].crossing[k] = r->have[b][k] ? &r->cross[b][k] : NULL;
    }
}

/* The figure (scaling_plot_critical_speed) at r->out. 0, or EXIT_RUN_ERROR after a message. */
static int draw_figure(const struct cs_run *r)
{
    size_t cap = r->n_pts ? r->n_pts : 1;
    struct scaling_plot_bed pb[CS_MAX_BEDS];
    double *bx = malloc(cap * 6 * sizeof *bx);
    int *bf = malloc(cap * 2 * sizeof *bf);
    struct dem_error e = {0};
    int rc = EXIT_RUN_ERROR;
    if (!bx || !bf) {
        fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
    } else {
        lay_out_beds(r, pb, bx, bf);
        if (scaling_plot_critical_speed(r->out, 0, 0, pb, r->n_beds, r->persist, &e)) {
            fprintf(stderr, "regolith scaling critical-speed: %s\n", e.message);
        } else {
            printf("figure: %s\n", r->out);
            rc = 0;
        }
    }
    free(bx);
    free(bf);
    return rc;
}

/* --points: one row per point, its groups (scaling_groups_compute) and both kinds' speeds. */
static void write_points(FILE *f, const struct cs_run *r)
{
    fputs("bed,amplitude_ratio,omega_ratio,v_osc,gamma,gamma_godoy,zeta_godoy,runs", f);
    for (int k = 0; k < 2; k++)
        fprintf(f, ",%s_rose,%s_speed_cm_s,%s_se_cm_s,%s_sigma_cm_s,%s_fitted", kind_key[k],
                kind_key[k], kind_key[k], kind_key[k], kind_key[k]);
    fputc('\n', f);
    for (size_t i = 0; i < r->n_pts; i++) {
        struct scaling_groups g;
        const struct point *p = &r->pts[i];
        if (scaling_groups_compute(p->a * p->d_s, p->w * sqrt(p->a_g / p->d_s), p->a_g, p->d_s, &g,
                                   NULL))
            g.gamma_t = g.gamma_godoy = g.zeta_godoy = NAN;
        fprintf(f, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu", r->beds[p->bed], p->a, p->w,
                r->vosc[i], g.gamma_t, g.gamma_godoy, g.zeta_godoy, p->n);
        for (int k = 0; k < 2; k++) {
            const struct scaling_speed_point *q = &r->sp[2 * i + k];
            fprintf(f, ",%zu,%.17g,%.17g,%.17g,%d", q->n_rose, q->mean, q->se, q->sigma, q->fitted);
        }
        fputc('\n', f);
    }
}

/* --fits: one row per bed and kind, the fit or why there is none. */
static void write_fits(FILE *f, const struct cs_run *r)
{
    fputs("bed,kind,points,v_c,se,se_scaled,c0,c1,chisq_dof,weak_slope,why\n", f);
    for (size_t b = 0; b < r->n_beds; b++)
        for (int k = 0; k < 2; k++) {
            const struct scaling_crossing *c = &r->cross[b][k];
            if (r->have[b][k])
                fprintf(f, "%s,%s,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,\n", r->beds[b],
                        kind_key[k], c->line.n, c->value, c->se, c->se_scaled, c->line.c0,
                        c->line.c1, c->line.chisq_dof, c->weak_slope);
            else
                fprintf(f, "%s,%s,%zu,nan,nan,nan,nan,nan,nan,0,\"%s\"\n", r->beds[b], kind_key[k],
                        r->n_fit[b][k], r->why[b][k]);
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

static void cs_run_free(struct cs_run *r)
{
    for (size_t i = 0; i < r->n_pts; i++)
        for (int k = 0; k < 2; k++) {
            free(r->pts[i].speed[k]);
            free(r->pts[i].cycle[k]);
        }
    free(r->pts);
    free(r->sp);
    free(r->arr);
    free(r->fitted);
}

int cmd_scaling_critical_from(int argc, char **argv)
{
    static struct cs_run r; /* large (the sources' keys, the beds' fits): not on the stack */
    memset(&r, 0, sizeof r);
    int rc = parse_args(argc, argv, &r);
    if (rc != CS_GO)
        return rc;
    rc = assign_beds(&r);
    if (!rc)
        rc = compute_points(&r);
    if (!rc)
        rc = fit_beds(&r);
    if (!rc)
        rc = draw_figure(&r);
    if (!rc && r.points_csv)
        rc = write_table(r.points_csv, write_points, &r);
    if (!rc && r.fits_csv)
        rc = write_table(r.fits_csv, write_fits, &r);
    cs_run_free(&r);
    return rc;
}
