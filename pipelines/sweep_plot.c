/* SPDX-License-Identifier: MIT
 * `regolith sweep plot DIR`: one PNG figure of a collected sweep (DIR/sweep.tsv, the manifest,
 * and DIR/summary.csv, the table `regolith sweep collect` writes), drawn with PLplot's pngcairo
 * driver. What is drawn follows from the manifest:
 *   - one axis that varies (or a zip plan, whose tied axes move together: the first one with
 *     the most distinct values is the x axis): the column against the axis value, each seed's run
 * as a small point and the mean +- se over the point's runs (se = sd/sqrt(n), sd with n - 1) as a
 *     marker with an error bar; with a second independent axis, one series per value of it;
 *   - two axes that vary independently (a product plan): a map, one coloured cell per pair of
 *     values with the mean printed in it, a colour bar with the column's units; cells whose
 *     runs all did not surface are grey and say so, cells without a readable run say "—".
 *   - --x COLUMN (a numeric column such as run_time_s): each point of the plan at its runs' mean
 *     of that column (+- se), against the y column's mean +- se, each run at its own (x, y),
 *     labelled by its axis values and n/N surfaced: what a saving in cost gives up.
 * The default column is the rise cycle (M14 D5), or the final intruder height when the plan
 * stops by cycles ([stop] on_surface = false, M14 Fig. 5). A cycle column (any name with
 * "cycle" in it but cycles_run) is censored: a run whose value is nan has not reached it and
 * enters at its cycles run, a lower bound (drawn as an open triangle; a mean that contains one is
 * a lower bound too, drawn open) - the same convention as points.csv (scaling_ensemble_compute's
 * rise_cycle_censored). Other nan values (a column a run does not have) are left out.
 * PLplot reports fatal errors through plexit(), which would exit(): the exit handler longjmps
 * back here (the jump never leaves this file) and abort messages become our error text, as
 * scaling/plot.c does for its own figures. Options follow cmd_sweep.c's style (one table below,
 * parsed by cli.c's parser). */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <plplot.h>

#include "cli.h"
#include "commands.h"
#include "pipeline_util.h"
#include "sweep_dir.h"

_Static_assert(sizeof(PLFLT) == sizeof(double), "PLplot must be built with double PLFLT");

/* ------------------------------------------------------------------ the table ----- */

#define PT_MAX_COLS 128

struct pt_table {
    size_t n_cols, n_rows;
    char names[PT_MAX_COLS][64];
    int numeric[PT_MAX_COLS];       /* every value parses as a number (or nan) */
    double *v;                      /* n_rows x n_cols, nan where not a number */
    size_t *run;                    /* the manifest run of each row */
    char version[64], revision[64]; /* regolith_version, git_revision of the first row */
};

static void pt_table_free(struct pt_table *t)
{
    free(t->v);
    free(t->run);
    memset(t, 0, sizeof *t);
}

static int pt_column(const struct pt_table *t, const char *name)
{
    for (size_t c = 0; c < t->n_cols; c++)
        if (!strcmp(t->names[c], name))
            return (int)c;
    return -1;
}

static size_t split_csv(char *line, char **f, size_t cap)
{
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *s = line;; s++) {
        char *e = strchr(s, ',');
        if (n < cap)
            f[n++] = s;
        if (!e)
            break;
        *e = '\0';
        s = e;
    }
    return n;
}

/* DIR/summary.csv, rows matched to the manifest's runs by run_id. 0 ok, else the reason in err. */
static int pt_table_read(const struct sw_manifest *m, struct pt_table *t, struct dem_error *err)
{
    memset(t, 0, sizeof *t);
    char path[SP_PATH + 32];
    snprintf(path, sizeof path, "%s/summary.csv", m->dir);
    FILE *f = fopen(path, "r");
    if (!f) {
        dem_error_set(err, DEM_ERR_IO,
                      "%s: cannot read (%s); run `regolith sweep collect %s` first", path,
                      strerror(errno), m->dir);
        return -1;
    }
    char *line = NULL;
    size_t cap = 0;
    char *fld[PT_MAX_COLS];
    int rc = -1, c_id = -1, c_ver = -1, c_rev = -1;
    if (getline(&line, &cap, f) < 0) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: empty", path);
        goto out;
    }
    t->n_cols = split_csv(line, fld, PT_MAX_COLS);
    for (size_t c = 0; c < t->n_cols; c++) {
        snprintf(t->names[c], sizeof t->names[c], "%s", fld[c]);
        t->numeric[c] = 1;
        if (!strcmp(fld[c], "run_id"))
            c_id = (int)c;
        else if (!strcmp(fld[c], "regolith_version"))
            c_ver = (int)c;
        else if (!strcmp(fld[c], "git_revision"))
            c_rev = (int)c;
    }
    if (c_id < 0) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: no run_id column: not a sweep table", path);
        goto out;
    }
    size_t nr = m->n_runs ? m->n_runs : 1;
    t->v = malloc(nr * t->n_cols * sizeof *t->v);
    t->run = malloc(nr * sizeof *t->run);
    if (!t->v || !t->run) {
        dem_error_set(err, DEM_ERR_NOMEM, "out of memory");
        goto out;
    }
    size_t lineno = 1;
    while (getline(&line, &cap, f) > 0) {
        lineno++;
        if (line[0] == '\n' || line[0] == '\0')
            continue;
        size_t n = split_csv(line, fld, PT_MAX_COLS);
        if (n != t->n_cols) {
            dem_error_set(err, DEM_ERR_FORMAT, "%s:%zu: %zu fields, the header has %zu", path,
                          lineno, n, t->n_cols);
            goto out;
        }
        size_t r = t->n_rows;
        if (r >= m->n_runs) {
            dem_error_set(err, DEM_ERR_FORMAT, "%s:%zu: more rows than the manifest's %zu runs",
                          path, lineno, m->n_runs);
            goto out;
        }
        size_t k = r; /* rows are in manifest order; search only when they are not */
        if (strcmp(m->runs[k].id, fld[c_id]))
            for (k = 0; k < m->n_runs && strcmp(m->runs[k].id, fld[c_id]); k++)
                ;
        if (k == m->n_runs) {
            dem_error_set(err, DEM_ERR_FORMAT, "%s:%zu: run %s is not in %s/sweep.tsv", path,
                          lineno, fld[c_id], m->dir);
            goto out;
        }
        t->run[r] = k;
        for (size_t c = 0; c < n; c++) {
            char *end;
            errno = 0;
            double x = strtod(fld[c], &end);
            if (end == fld[c] || *end) {
                x = NAN;
                if (fld[c][0])
                    t->numeric[c] = 0;
            }
            t->v[r * t->n_cols + c] = x;
        }
        if (!r && c_ver >= 0)
            snprintf(t->version, sizeof t->version, "%s", fld[c_ver]);
        if (!r && c_rev >= 0)
            snprintf(t->revision, sizeof t->revision, "%s", fld[c_rev]);
        t->n_rows++;
    }
    if (!t->n_rows) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: no rows", path);
        goto out;
    }
    rc = 0;
out:
    free(line);
    fclose(f);
    return rc;
}

/* ------------------------------------------------------------------ axes, columns ----- */

/* distinct values an axis of a plot may have (its points and the lines through them) */
#define PT_MAX_VALUES 4096

struct pt_axis {
    size_t index;          /* manifest axis */
    size_t n;              /* distinct values, in plan order */
    const char *value[PT_MAX_VALUES];
    double x[PT_MAX_VALUES]; /* the value as a number, or its position 1..n */
    int numeric;
    char label[256];
};

static size_t value_index(const struct pt_axis *a, const char *v)
{
    for (size_t i = 0; i < a->n; i++)
        if (!strcmp(a->value[i], v))
            return i;
    return (size_t)-1;
}

struct unit_ctx {
    char key[64];
    char unit[32];
};

static int find_unit(void *ctx, const struct dem_scene_key *k)
{
    struct unit_ctx *u = ctx;
    char full[96];
    snprintf(full, sizeof full, "%s.%s", k->section, k->key);
    if (strcmp(full, u->key))
        return 0;
    snprintf(u->unit, sizeof u->unit, "%s", k->unit ? k->unit : "");
    return 1;
}

static void axis_fill(const struct sw_manifest *m, size_t a, const struct dem_scene *s,
                      struct pt_axis *ax)
{
    memset(ax, 0, sizeof *ax);
    ax->index = a;
    for (size_t i = 0; i < m->n_runs && ax->n < PT_MAX_VALUES; i++)
        if (value_index(ax, m->runs[i].values[a]) == (size_t)-1)
            ax->value[ax->n++] = m->runs[i].values[a];
    ax->numeric = 1;
    for (size_t i = 0; i < ax->n; i++) {
        char *end;
        ax->x[i] = strtod(ax->value[i], &end);
        if (end == ax->value[i] || *end || !isfinite(ax->x[i]))
            ax->numeric = 0;
    }
    if (!ax->numeric)
        for (size_t i = 0; i < ax->n; i++)
            ax->x[i] = (double)(i + 1);
    struct unit_ctx u = {.unit = ""};
    const char *keys = m->axis_keys[a];
    size_t n_keys = 1;
    for (const char *c = keys; *c; c++)
        n_keys += *c == ',';
    snprintf(u.key, sizeof u.key, "%.*s", (int)strcspn(keys, ","), keys);
    if (s)
        dem_scene_each(s, find_unit, &u);
    char more[32] = "";
    if (n_keys > 1)
        snprintf(more, sizeof more, " (+%zu tied)", n_keys - 1);
    snprintf(ax->label, sizeof ax->label, "%s: %s%s [%s]", m->axis_name[a], u.key, more,
             u.unit[0] && strcmp(u.unit, "-") ? u.unit : "-");
}

/* The axis named by text: its name in the plan, or one of its keys. -1 if none. */
static int axis_find(const struct sw_manifest *m, const char *text)
{
    for (size_t a = 0; a < m->n_axes; a++) {
        if (!strcmp(m->axis_name[a], text))
            return (int)a;
        char buf[512];
        snprintf(buf, sizeof buf, "%s", m->axis_keys[a]);
        for (char *sv = NULL, *k = strtok_r(buf, ",", &sv); k; k = strtok_r(NULL, ",", &sv))
            if (!strcmp(k, text))
                return (int)a;
    }
    return -1;
}

/* Each run's value index on every axis (the order of axis_fill: first appearance), computed
 * once, so grouping runs into points and cells costs O(runs). */
static struct {
    size_t *vi;                      /* run i, axis a: vi[i * SW_MAX_AXES + a] */
    size_t n_distinct[SW_MAX_AXES];
} idx;

static int index_runs(const struct sw_manifest *m)
{
    free(idx.vi);
    idx.vi = malloc((m->n_runs ? m->n_runs : 1) * SW_MAX_AXES * sizeof *idx.vi);
    struct pt_axis *ax = malloc(sizeof *ax);
    if (!idx.vi || !ax) {
        free(ax);
        return -1;
    }
    for (size_t a = 0; a < m->n_axes; a++) {
        axis_fill(m, a, NULL, ax);
        idx.n_distinct[a] = ax->n;
        for (size_t i = 0; i < m->n_runs; i++)
            idx.vi[i * SW_MAX_AXES + a] = value_index(ax, m->runs[i].values[a]);
    }
    free(ax);
    return 0;
}

static size_t run_vi(size_t run, size_t a)
{
    return idx.vi[run * SW_MAX_AXES + a];
}

static size_t axis_distinct(const struct sw_manifest *m, size_t a)
{
    (void)m;
    return idx.n_distinct[a];
}

/* Axes a and b vary independently: every pair of their values occurs (a product plan). */
static int axes_independent(const struct sw_manifest *m, size_t a, size_t b)
{
    size_t na = axis_distinct(m, a), nb = axis_distinct(m, b);
    if (na < 2 || nb < 2)
        return 0;
    unsigned char *seen = calloc(na * nb, 1);
    if (!seen)
        return 0;
    size_t pairs = 0;
    for (size_t i = 0; i < m->n_runs; i++) {
        size_t ia = run_vi(i, a), ib = run_vi(i, b);
        if (ia < na && ib < nb && !seen[ia * nb + ib]) {
            seen[ia * nb + ib] = 1;
            pairs++;
        }
    }
    free(seen);
    return pairs == na * nb;
}

struct pt_colinfo {
    const char *name, *label, *unit;
};

static const struct pt_colinfo known_cols[] = {
    {"rise_cycle", "rise cycle", "cycles"},
    {"rise_cycle_phase2", "rise cycle at test phase 2", "cycles"},
    {"rise_cycle_phase3", "rise cycle at test phase 3", "cycles"},
    {"rise_cycle_phase4", "rise cycle at test phase 4", "cycles"},
    {"rise_time_s", "rise time", "s"},
    {"rise_speed_cm_s", "rise speed", "cm/s"},
    {"final_intruder_z_cm", "final intruder height z_l", "cm"},
    {"bed_depth_cm", "bed depth", "cm"},
    {"cycles_run", "cycles run", "cycles"},
    {"run_time_s", "run time", "s"},
    {"particle_steps_per_s", "particle-steps per second", "1/s"},
    {"surfaced", "surfaced fraction", "-"},
    {"t_end_s", "shaking time run", "s"},
    {"rise_cycle_persist", "persistent rise cycle", "cycles"},
    {"rise_cycle_median", "running-median rise cycle", "cycles"},
    {"frac_above_after_rise", "fraction of cycles above the surface after the rise", "-"},
    {"frac_at_surface", "fraction of cycles above the surface", "-"},
    {"max_ratio", "max z_l / threshold", "-"},
    {"z_l_mean_last_half_cm", "mean intruder height, last half", "cm"},
};

static void column_label(const char *name, char *out, size_t len)
{
    for (size_t i = 0; i < sizeof known_cols / sizeof known_cols[0]; i++)
        if (!strcmp(known_cols[i].name, name)) {
            snprintf(out, len, "%s [%s]", known_cols[i].label, known_cols[i].unit);
            return;
        }
    /* another family of columns: the unit from the name's CGS suffix */
    size_t n = strlen(name);
    const char *unit = "-";
    if (n > 5 && !strcmp(name + n - 5, "_cm_s"))
        unit = "cm/s";
    else if (n > 6 && !strcmp(name + n - 6, "_cm_s2"))
        unit = "cm/s²";
    else if (n > 3 && !strcmp(name + n - 3, "_cm"))
        unit = "cm";
    else if (n > 2 && !strcmp(name + n - 2, "_s"))
        unit = "s";
    else if (strstr(name, "cycle"))
        unit = "cycles";
    snprintf(out, len, "%.63s [%s]", name, unit);
}

/* A cycle column whose nan means "not reached": entered at cycles_run, a lower bound. */
static int censored_column(const char *name)
{
    return strstr(name, "cycle") && strcmp(name, "cycles_run");
}

/* ------------------------------------------------------------------ PLplot guard ----- */

static jmp_buf plot_jump;
static char plot_message[256];

static int on_plexit(PLCHAR_VECTOR message)
{
    snprintf(plot_message, sizeof plot_message, "%s", message ? message : "");
    longjmp(plot_jump, 1);
}

static void on_plabort(PLCHAR_VECTOR message)
{
    if (!plot_message[0])
        snprintf(plot_message, sizeof plot_message, "%s", message ? message : "");
}

/* ------------------------------------------------------------------ the figure ----- */

enum { COL_BG = 0, COL_FG = 1, COL_GRID = 2, COL_GREY = 3, COL_NOSURF = 4, COL_SERIES = 5,
       N_SERIES = 8 };
static const unsigned char series_rgb[N_SERIES][3] = {
    {31, 119, 180}, {214, 39, 40}, {44, 160, 44},   {148, 103, 189},
    {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {227, 119, 194}};

struct pt_cell {            /* the runs of one point (1-D) or one cell (map) */
    size_t n, n_cens, n_missing;
    double mean, se, lo, hi;
};

struct pt_figure {
    const struct sw_manifest *m;
    const struct pt_table *t;
    int col, c_cycles, c_surf, censor;
    int xcol; /* --x COLUMN: per-point means of it (else -1) */
    int map;
    struct pt_axis *xa, *ya;        /* ya: the map's vertical axis, or the series axis (1-D) */
    char col_label[160], title[200], footer[400], note[200];
    int width, height;
};

static double run_value(const struct pt_figure *F, size_t r, int *cens, int *missing)
{
    const struct pt_table *t = F->t;
    double v = t->v[r * t->n_cols + (size_t)F->col];
    double cyc = F->c_cycles >= 0 ? t->v[r * t->n_cols + (size_t)F->c_cycles] : NAN;
    *cens = 0;
    *missing = 0;
    if (F->c_cycles >= 0 && isnan(cyc)) { /* no readable run file */
        *missing = 1;
        return NAN;
    }
    if (isnan(v) && F->censor) {
        *cens = 1;
        return cyc;
    }
    if (isnan(v))
        *missing = 1;
    return v;
}

/* The runs r with xa value ix and (when ya) ya value iy, pooled. */
static void cell_stats(const struct pt_figure *F, size_t ix, size_t iy, int use_y,
                       struct pt_cell *c)
{
    memset(c, 0, sizeof *c);
    double *v = calloc(F->t->n_rows ? F->t->n_rows : 1, sizeof *v);
    size_t n = 0;
    for (size_t r = 0; r < F->t->n_rows; r++) {
        size_t run = F->t->run[r];
        if (run_vi(run, F->xa->index) != ix || (use_y && run_vi(run, F->ya->index) != iy))
            continue;
        int cens, miss;
        double x = run_value(F, r, &cens, &miss);
        if (miss) {
            c->n_missing++;
            continue;
        }
        c->n_cens += (size_t)cens;
        if (v)
            v[n++] = x;
    }
    struct scaling_stats st; /* the one point statistics, as points.csv's (scaling/ensemble.c) */
    scaling_point_stats(v, n, &st);
    free(v);
    c->n = n;
    c->mean = st.mean;
    c->se = st.se;
    c->lo = n ? st.min : INFINITY;
    c->hi = n ? st.max : -INFINITY;
}

static void page_begin(const char *path, int w, int h)
{
    char geometry[32];
    snprintf(geometry, sizeof geometry, "%dx%d", w, h);
    PLINT strm;
    plmkstrm(&strm);
    plsdev("pngcairo");
    plsfnam(path);
    plsetopt("geometry", geometry);
    plscmap0n(16);
    plscol0(COL_BG, 255, 255, 255);
    plscol0(COL_FG, 0, 0, 0);
    plscol0(COL_GRID, 215, 215, 215);
    plscol0(COL_GREY, 120, 120, 120);
    plscol0(COL_NOSURF, 200, 200, 200);
    for (int i = 0; i < N_SERIES; i++)
        plscol0(COL_SERIES + i, series_rgb[i][0], series_rgb[i][1], series_rgb[i][2]);
    /* cmap1 for the map: dark blue - teal - green - yellow (readable in grey scale too) */
    PLFLT pos[4] = {0, 0.35, 0.7, 1}, r[4] = {0.27, 0.13, 0.37, 0.99},
          g[4] = {0.0, 0.57, 0.79, 0.91}, b[4] = {0.33, 0.55, 0.35, 0.14};
    plscmap1n(256);
    plscmap1l(1, 4, pos, r, g, b, NULL);
    plinit();
    pladv(0);
}

static void page_text(const struct pt_figure *F)
{
    plvpor(0, 1, 0, 1);
    plwind(0, 1, 0, 1);
    plcol0(COL_FG);
    plschr(0, 1.25);
    plptex(0.5, 0.955, 1, 0, 0.5, F->title);
    plschr(0, 0.68);
    plcol0(COL_GREY);
    plptex(0.01, 0.015, 1, 0, 0, F->footer);
    if (F->note[0])
        plptex(0.99, 0.015, 1, 0, 1, F->note);
    plcol0(COL_FG);
    plschr(0, 1.0);
}

static void symbol_at(double x, double y, PLINT code, double scale)
{
    plssym(0, scale);
    plpoin(1, &x, &y, code);
}

/* The symbols' legend along the figure's top (whole-page coordinates): the mean, each run and,
 * for a censored measure, the not-surfaced run and the lower-bound mean, each symbol at
 * 0.11 + its offset with its label just right of it. Leaves the page window and size 0.8. */
static void symbol_legend(int censor, const char *mean_label, const char *run_label, double x_run,
                          double x_cens, double x_bound)
{
    plvpor(0, 1, 0, 1);
    plwind(0, 1, 0, 1);
    plschr(0, 0.8);
    double lx0 = 0.11, ly0 = 0.915;
    plcol0(COL_FG);
    symbol_at(lx0, ly0, 9, 1.3);
    plptex(lx0 + 0.02, ly0 - 0.005, 1, 0, 0, mean_label);
    symbol_at(lx0 + x_run, ly0, 17, 1.0);
    plptex(lx0 + x_run + 0.02, ly0 - 0.005, 1, 0, 0, run_label);
    if (censor) {
        plcol0(COL_GREY);
        symbol_at(lx0 + x_cens, ly0, 7, 1.3);
        plcol0(COL_FG);
        plptex(lx0 + x_cens + 0.02, ly0 - 0.005, 1, 0, 0, "not surfaced (≥ cycles run)");
        symbol_at(lx0 + x_bound, ly0, 4, 1.3);
        plptex(lx0 + x_bound + 0.02, ly0 - 0.005, 1, 0, 0, "mean: a lower bound");
    }
}

static void draw_line_plot(const struct pt_figure *F)
{
    const struct pt_axis *xa = F->xa, *sa = F->ya;
    size_t ns = sa ? sa->n : 1;
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t i = 0; i < xa->n; i++) {
        x0 = fmin(x0, xa->x[i]);
        x1 = fmax(x1, xa->x[i]);
    }
    for (size_t r = 0; r < F->t->n_rows; r++) {
        int cens, miss;
        double v = run_value(F, r, &cens, &miss);
        if (!miss) {
            y0 = fmin(y0, v);
            y1 = fmax(y1, v);
        }
    }
    if (!isfinite(y0)) /* nothing to draw: an empty frame */
        y0 = 0, y1 = 1;
    if (y0 >= 0 && y0 < 0.4 * y1) /* positive quantities close to zero: from zero */
        y0 = 0;
    /* at least 10 % of the values' size, so equal values do not give a frame of rounding */
    double dy = fmax(y1 - y0, 0.1 * fmax(fabs(y0), fabs(y1)));
    if (!(dy > 0))
        dy = 1;
    if (y1 - y0 < dy) {
        double mid = 0.5 * (y0 + y1);
        y0 = mid - 0.5 * dy, y1 = mid + 0.5 * dy;
    }
    double dx = x1 > x0 ? x1 - x0 : 1;
    double step = xa->n > 1 ? dx / (double)(xa->n - 1) : dx;
    double mx = 0.08 * dx + (ns > 1 ? 0.2 * step : 0);
    plvpor(0.10, ns > 1 ? 0.84 : 0.95, 0.14, 0.89);
    plwind(x0 - mx, x1 + mx, y0 - 0.1 * dy, y1 + 0.12 * dy);
    plcol0(COL_GRID);
    plbox("g", 0, 0, "g", 0, 0);
    plcol0(COL_FG);
    plbox(xa->numeric ? "bcnst" : "bc", 0, 0, "bcnstv", 0, 0);
    if (!xa->numeric)
        for (size_t i = 0; i < xa->n; i++) {
            double pos = (xa->x[i] - (x0 - mx)) / (dx + 2 * mx);
            plmtex("b", 1.6, pos, 0.5, xa->value[i][0] ? xa->value[i] : "(empty)");
        }
    pllab(xa->label, F->col_label, "");
    for (size_t s = 0; s < ns; s++) {
        PLINT colour = COL_SERIES + (PLINT)(s % N_SERIES);
        double off = ns > 1 ? (((double)s + 0.5) / (double)ns - 0.5) * 0.3 * step : 0;
        double lx[PT_MAX_VALUES], ly[PT_MAX_VALUES];
        size_t nl = 0;
        /* each run */
        for (size_t r = 0; r < F->t->n_rows; r++) {
            const struct sw_mrun *run = &F->m->runs[F->t->run[r]];
            if (sa && run_vi(F->t->run[r], sa->index) != s)
                continue;
            size_t ix = run_vi(F->t->run[r], xa->index);
            int cens, miss;
            double v = run_value(F, r, &cens, &miss);
            if (miss || ix == (size_t)-1)
                continue;
            double jit = ((double)(run->seed_index % 7) - 3) * 0.012 * step;
            plcol0(cens ? COL_GREY : colour);
            symbol_at(xa->x[ix] + off + jit, v, cens ? 7 : 17, cens ? 1.3 : 1.0);
        }
        /* mean +- se per point */
        for (size_t ix = 0; ix < xa->n; ix++) {
            struct pt_cell c;
            cell_stats(F, ix, s, sa != NULL, &c);
            if (!c.n)
                continue;
            double x = xa->x[ix] + off;
            plcol0(colour);
            if (isfinite(c.se) && c.se > 0) {
                double ylo = c.mean - c.se, yhi = c.mean + c.se;
                plwidth(1.6);
                plerry(1, &x, &ylo, &yhi);
                plwidth(1.0);
            }
            symbol_at(x, c.mean, c.n_cens ? 4 : 9, c.n_cens ? 1.6 : 1.3);
            lx[nl] = x;
            ly[nl++] = c.mean;
        }
        if (nl > 1) {
            plcol0(colour);
            pllsty(2);
            plline((PLINT)nl, lx, ly);
            pllsty(1);
        }
    }
    /* legend: symbols, then the series */
    symbol_legend(F->censor, "mean ± se", "each run (seed)", 0.14, 0.33, 0.65);
    if (ns > 1) {
        plptex(0.86, 0.87, 1, 0, 0, F->m->axis_name[sa->index]);
        for (size_t s = 0; s < ns && s < 24; s++) {
            double y = 0.83 - 0.035 * (double)s;
            plcol0(COL_SERIES + (PLINT)(s % N_SERIES));
            symbol_at(0.87, y + 0.005, 9, 1.3);
            plcol0(COL_FG);
            plptex(0.885, y, 1, 0, 0, sa->value[s][0] ? sa->value[s] : "(empty)");
        }
    }
    plschr(0, 1.0);
}

/* --x COLUMN (e.g. run_time_s): each manifest point at the mean of the column over its runs
 * (± se, horizontal bar), against the y column's mean ± se (vertical bar), each run at its own
 * (x, y); the point named by its varying axis values and, for a surfacing plan, how many of its
 * runs surfaced. */
static void point_label(const struct pt_figure *F, size_t p, char *out, size_t len)
{
    const struct sw_manifest *m = F->m;
    size_t u = 0, shown = 0;
    out[0] = '\0';
    size_t r0 = 0;
    while (r0 < m->n_runs && m->runs[r0].point != p)
        r0++;
    if (r0 == m->n_runs)
        return;
    size_t on[SW_MAX_AXES];
    for (size_t a = 0; a < m->n_axes && shown < 3 && u < len; a++) {
        if (axis_distinct(m, a) < 2)
            continue;
        /* skip an axis that tells no two points apart that the shown ones do not (a tied
         * key, as k_t beside k_n) */
        int tells = !shown;
        for (size_t i = 0; i < m->n_runs && !tells; i++)
            for (size_t j = i + 1; j < m->n_runs && !tells; j++) {
                int same = 1;
                for (size_t k = 0; k < shown; k++)
                    same &= run_vi(i, on[k]) == run_vi(j, on[k]);
                tells = same && run_vi(i, a) != run_vi(j, a);
            }
        if (!tells)
            continue;
        on[shown] = a;
        const char *v = m->runs[r0].values[a];
        char *end;
        double x = strtod(v, &end);
        if (end != v && !*end)
            u += (size_t)snprintf(out + u, len - u, "%s%s %.3g", shown ? ", " : "", m->axis_name[a],
                                  x);
        else
            u += (size_t)snprintf(out + u, len - u, "%s%s %s", shown ? ", " : "", m->axis_name[a],
                                  v[0] ? v : "(empty)");
        shown++;
    }
}

/* One point's runs in --x COLUMN mode: n runs with both values, means and se of x and y
 * (se NaN for one run), n_cens lower bounds among them, n_surf of n_read surfaced. */
struct pt_xstat {
    size_t n, n_cens, n_surf, n_read;
    double mx, my, sex, sey;
};

static void xcol_stats(const struct pt_figure *F, size_t p, struct pt_xstat *st)
{
    const struct pt_table *t = F->t;
    const struct sw_manifest *m = F->m;
    memset(st, 0, sizeof *st);
    double *xs = calloc(2 * (t->n_rows ? t->n_rows : 1), sizeof *xs);
    double *ys = xs ? xs + t->n_rows : NULL;
    for (size_t r = 0; r < t->n_rows; r++) {
        if (m->runs[t->run[r]].point != p)
            continue;
        int cens, miss;
        double v = run_value(F, r, &cens, &miss);
        double x = t->v[r * t->n_cols + (size_t)F->xcol];
        if (F->c_surf >= 0 && !isnan(t->v[r * t->n_cols + (size_t)F->c_surf])) {
            st->n_read++;
            st->n_surf += t->v[r * t->n_cols + (size_t)F->c_surf] == 1;
        }
        if (miss || !isfinite(x) || !xs)
            continue;
        st->n_cens += (size_t)cens;
        xs[st->n] = x;
        ys[st->n++] = v;
    }
    struct scaling_stats sx, sy; /* the one point statistics (scaling/ensemble.c) */
    scaling_point_stats(xs, st->n, &sx);
    scaling_point_stats(ys, st->n, &sy);
    free(xs);
    st->mx = sx.mean;
    st->my = sy.mean;
    st->sex = sx.se;
    st->sey = sy.se;
}

static void draw_xcol_plot(const struct pt_figure *F)
{
    const struct pt_table *t = F->t;
    const struct sw_manifest *m = F->m;
    size_t np = m->n_points;
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t r = 0; r < t->n_rows; r++) {
        int cens, miss;
        double v = run_value(F, r, &cens, &miss);
        double x = t->v[r * t->n_cols + (size_t)F->xcol];
        if (miss || !isfinite(x))
            continue;
        x0 = fmin(x0, x);
        x1 = fmax(x1, x);
        y0 = fmin(y0, v);
        y1 = fmax(y1, v);
    }
    if (!isfinite(x0))
        x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (x0 >= 0 && x0 < 0.4 * x1)
        x0 = 0;
    if (y0 >= 0 && y0 < 0.4 * y1)
        y0 = 0;
    double dy = fmax(y1 - y0, 0.1 * fmax(fabs(y0), fabs(y1)));
    double dx = fmax(x1 - x0, 0.1 * fmax(fabs(x0), fabs(x1)));
    if (!(dy > 0))
        dy = 1;
    if (!(dx > 0))
        dx = 1;
    plvpor(0.10, 0.95, 0.14, 0.89);
    plwind(x0 - 0.05 * dx, x1 + 0.25 * dx, y0 - 0.1 * dy, y1 + 0.12 * dy);
    plcol0(COL_GRID);
    plbox("g", 0, 0, "g", 0, 0);
    plcol0(COL_FG);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    char xl[160];
    column_label(t->names[F->xcol], xl, sizeof xl);
    char xlab[200];
    snprintf(xlab, sizeof xlab, "%s, mean over the point's runs", xl);
    pllab(xlab, F->col_label, "");
    for (size_t p = 0; p < np; p++) {
        PLINT colour = COL_SERIES + (PLINT)(p % N_SERIES);
        for (size_t r = 0; r < t->n_rows; r++) {
            if (m->runs[t->run[r]].point != p)
                continue;
            int cens, miss;
            double v = run_value(F, r, &cens, &miss);
            double x = t->v[r * t->n_cols + (size_t)F->xcol];
            if (miss || !isfinite(x))
                continue;
            plcol0(cens ? COL_GREY : colour);
            symbol_at(x, v, cens ? 7 : 17, cens ? 1.3 : 1.0);
        }
        struct pt_xstat st;
        xcol_stats(F, p, &st);
        if (!st.n)
            continue;
        double mx = st.mx, my = st.my;
        size_t n = st.n, n_cens = st.n_cens, n_surf = st.n_surf, n_read = st.n_read;
        plcol0(colour);
        plwidth(1.6);
        if (n > 1) {
            double xlo = mx - st.sex, xhi = mx + st.sex, ylo = my - st.sey, yhi = my + st.sey;
            plerrx(1, &xlo, &xhi, &my);
            plerry(1, &mx, &ylo, &yhi);
        }
        plwidth(1.0);
        symbol_at(mx, my, n_cens ? 4 : 9, n_cens ? 1.6 : 1.3);
        char lab[200], text[260];
        point_label(F, p, lab, sizeof lab);
        if (F->censor && F->c_surf >= 0)
            snprintf(text, sizeof text, "%s: %zu/%zu surfaced", lab, n_surf, n_read);
        else
            snprintf(text, sizeof text, "%s", lab);
        plschr(0, 0.7);
        int right = mx > x0 + 0.6 * dx; /* labels of the right-hand points go to their left */
        plptex(mx + (right ? -0.02 : 0.02) * dx, my + 0.025 * dy, 1, 0, right ? 1 : 0, text);
        plschr(0, 1.0);
    }
    symbol_legend(F->censor, "point: mean ± se (x, y)", "each run", 0.26, 0.38, 0.67);
    plschr(0, 1.0);
}

static void draw_map(const struct pt_figure *F)
{
    const struct pt_axis *xa = F->xa, *ya = F->ya;
    size_t nx = xa->n, ny = ya->n;
    struct pt_cell *cells = calloc(nx * ny, sizeof *cells);
    if (!cells) {
        snprintf(plot_message, sizeof plot_message, "out of memory");
        return;
    }
    double z0 = INFINITY, z1 = -INFINITY;
    for (size_t i = 0; i < nx; i++)
        for (size_t j = 0; j < ny; j++) {
            struct pt_cell *c = &cells[i * ny + j];
            cell_stats(F, i, j, 1, c);
            if (c->n && c->n_cens < c->n) {
                z0 = fmin(z0, c->mean);
                z1 = fmax(z1, c->mean);
            }
        }
    int no_colour = !isfinite(z0);
    if (no_colour)
        z0 = 0, z1 = 1;
    if (z1 <= z0)
        z1 = z0 + (fabs(z0) > 0 ? 0.05 * fabs(z0) : 1), z0 -= z1 - z0 - (z1 - z0) / 2;
    plvpor(0.12, 0.82, 0.13, 0.89);
    plwind(0.5, (double)nx + 0.5, 0.5, (double)ny + 0.5);
    double csize = fmin(1.0, 7.0 / (double)(nx > ny ? nx : ny) + 0.3);
    /* text in a cell only when it fits (a cell of at least ~70 x 36 pixels); labels on at
     * most ~12 values of an axis; cell borders only while they leave the colour visible */
    double cw = 0.70 * F->width / (double)nx, ch = 0.76 * F->height / (double)ny;
    int with_text = cw >= 70 && ch >= 36, with_border = cw >= 8 && ch >= 8;
    size_t lx = nx > 12 ? (nx + 11) / 12 : 1, ly = ny > 12 ? (ny + 11) / 12 : 1;
    for (size_t i = 0; i < nx; i++)
        for (size_t j = 0; j < ny; j++) {
            const struct pt_cell *c = &cells[i * ny + j];
            double x = (double)i + 1, y = (double)j + 1;
            double px[4] = {x - 0.5, x + 0.5, x + 0.5, x - 0.5},
                   py[4] = {y - 0.5, y - 0.5, y + 0.5, y + 0.5};
            char text[96], text2[96] = "";
            int dark = 0;
            if (!c->n) {
                plcol0(COL_BG);
                snprintf(text, sizeof text, "—");
                snprintf(text2, sizeof text2, "no run file");
            } else if (c->n_cens == c->n) {
                plcol0(COL_NOSURF);
                snprintf(text, sizeof text, "not surfaced");
                snprintf(text2, sizeof text2, "(≥ %.4g)", c->mean);
            } else {
                double frac = (c->mean - z0) / (z1 - z0);
                plcol1(frac);
                dark = frac < 0.45;
                snprintf(text, sizeof text, "%s%.4g", c->n_cens ? "≥ " : "", c->mean);
                if (c->n > 1 && isfinite(c->se))
                    snprintf(text2, sizeof text2, "± %.2g (n = %zu)", c->se, c->n);
            }
            plfill(4, px, py);
            if (with_border) {
                plcol0(COL_GREY);
                plline(4, px, py);
            }
            if (!with_text)
                continue;
            plcol0(dark ? COL_BG : COL_FG);
            plschr(0, csize);
            plptex(x, y + (text2[0] ? 0.08 : -0.03), 1, 0, 0.5, text);
            if (text2[0]) {
                plschr(0, 0.75 * csize);
                plptex(x, y - 0.18, 1, 0, 0.5, text2);
            }
        }
    plschr(0, 1.0);
    plcol0(COL_FG);
    plbox("bc", 0, 0, "bc", 0, 0);
    for (size_t i = 0; i < nx; i += lx)
        plmtex("b", 1.5, ((double)i + 0.5) / (double)nx, 0.5,
               xa->value[i][0] ? xa->value[i] : "(empty)");
    for (size_t j = 0; j < ny; j += ly)
        plmtex("lv", 0.8, ((double)j + 0.5) / (double)ny, 1.0,
               ya->value[j][0] ? ya->value[j] : "(empty)");
    if (!with_text) {
        plschr(0, 0.8);
        plmtex("t", 0.6, 1.0, 1.0, "cells too small for their values: grey, no run surfaced; "
                                   "white, no run file");
        plschr(0, 1.0);
    }
    plmtex("b", 3.2, 0.5, 0.5, xa->label);
    plmtex("l", 5.0, 0.5, 0.5, ya->label);
    /* colour bar (none when no cell has a value to colour) */
    if (no_colour) {
        plvpor(0.86, 0.885, 0.13, 0.89);
        plwind(0, 1, 0, 1);
        plptex(0.5, 0.5, 0, 1, 0.5, "no cell to colour: every run did not surface");
        free(cells);
        return;
    }
    plvpor(0.86, 0.885, 0.13, 0.89);
    plwind(0, 1, z0, z1);
    for (int k = 0; k < 128; k++) {
        double a = z0 + (z1 - z0) * k / 128.0, b = z0 + (z1 - z0) * (k + 1) / 128.0;
        double px[4] = {0, 1, 1, 0}, py[4] = {a, a, b, b};
        plcol1((k + 0.5) / 128.0);
        plfill(4, px, py);
    }
    plcol0(COL_FG);
    plbox("bc", 0, 0, "bcmstv", 0, 0);
    plmtex("r", 5.0, 0.5, 0.5, F->col_label);
    free(cells);
}

static int draw_figure(const char *path, const struct pt_figure *F, struct dem_error *err)
{
    if (!scaling_plot_available()) {
        dem_error_set(err, DEM_ERR_IO,
                      "PLplot has no pngcairo driver (Debian package plplot-driver-cairo; "
                      ".ci/install-deps installs it)");
        return -1;
    }
    /* a path that cannot be written is said once, before PLplot's driver retries it (eleven
     * "Can't open" lines, then an abort whose longjmp leaks the driver's buffers) */
    FILE *f = fopen(path, "wb");
    if (!f) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
        return -1;
    }
    fclose(f);
    plot_message[0] = '\0';
    plsexit(on_plexit);
    plsabort(on_plabort);
    if (setjmp(plot_jump)) {
        dem_error_set(err, DEM_ERR_IO, "%s: PLplot: %s", path, plot_message);
        return -1;
    }
    page_begin(path, F->width, F->height);
    if (F->xcol >= 0)
        draw_xcol_plot(F);
    else if (F->map)
        draw_map(F);
    else
        draw_line_plot(F);
    page_text(F);
    plend1();
    if (plot_message[0]) {
        dem_error_set(err, DEM_ERR_IO, "%s: PLplot: %s", path, plot_message);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ the command ----- */

static void plot_help(FILE *f)
{
    fputs("usage: regolith sweep plot DIR [-o FILE.png] [--x AXIS] [--y COLUMN|AXIS] [--z COLUMN]\n"
          "                           [--width W] [--height H]\n"
          "\n"
          "One PNG figure of a collected sweep (DIR/sweep.tsv and DIR/summary.csv; run\n"
          "`regolith sweep collect DIR` first). Default: DIR/plot.png, 1000 x 750 pixels.\n"
          "  one axis varies (or a zip plan: the tied axis with most values): COLUMN against\n"
          "      the axis value, each run a small point, mean +- se over the runs an error bar\n"
          "  two axes vary independently: a map of COLUMN (the mean in each cell, a colour bar)\n"
          "  --x AXIS       the horizontal axis: an axis name of the plan or one of its keys\n"
          "  --x COLUMN     or a numeric column of summary.csv (e.g. run_time_s): each point\n"
          "                 at its runs' mean of it (+- se), each run at its own value, the\n"
          "                 point named by its axis values (and its runs surfaced, n/N)\n"
          "  --y COLUMN     plot this column of summary.csv against --x (with a second\n"
          "                 independent axis: one series per value of it)\n"
          "  --y AXIS       the map's vertical axis\n"
          "  --z COLUMN     the map's value (forces a map)\n"
          "The default column is rise_cycle, or final_intruder_z_cm when the plan stops by\n"
          "cycles. A cycle column's nan (did not surface) enters at the run's cycles_run, a\n"
          "lower bound, drawn open.\n"
          "\n"
          "example: regolith sweep plot results/eps -o eps.png --y rise_speed_cm_s\n"
          "         regolith sweep plot results/cost -o cost.png --x run_time_s\n"
          "exit codes: 0 ok, 1 the figure could not be drawn, 2 usage error (an unknown axis or\n"
          "column is named with the ones there are)\n",
          f);
}

__attribute__((format(printf, 1, 2))) static int plot_usage(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "regolith sweep plot: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n(see regolith sweep plot --help)\n");
    va_end(ap);
    return EXIT_USAGE;
}

static void list_axes(const struct sw_manifest *m, char *out, size_t len)
{
    size_t u = 0;
    out[0] = '\0';
    for (size_t a = 0; a < m->n_axes && u < len; a++)
        u += (size_t)snprintf(out + u, len - u, "%s%s (%s)", a ? ", " : "", m->axis_name[a],
                              m->axis_keys[a]);
}

static void list_columns(const struct pt_table *t, char *out, size_t len)
{
    size_t u = 0;
    out[0] = '\0';
    for (size_t c = 0; c < t->n_cols && u < len; c++)
        if (t->numeric[c] && strcmp(t->names[c], "seed") && !strchr(t->names[c], '.'))
            u += (size_t)snprintf(out + u, len - u, "%s%s", u ? ", " : "", t->names[c]);
}

static int parse_size(const char *opt, const char *v, int *out)
{
    uint64_t n;
    struct dem_error e = {0};
    if (pipeline_parse_u64(opt, v, 150, 10000, &n, &e)) {
        fprintf(stderr, "regolith sweep plot: %s\n", e.message);
        return -1;
    }
    *out = (int)n;
    return 0;
}

/* What the command line asks for. */
struct plot_args {
    const char *dir, *out;    /* the sweep folder; the figure (default DIR/plot.png) */
    const char *xo, *yo, *zo; /* --x, --y, --z as given, or NULL */
    int width, height;        /* [pixels] */
};

/* What the figure draws, picked from the options and the sweep. */
struct plot_pick {
    int ax, ay; /* the horizontal axis; the map's vertical or the series axis (-1: none) */
    int xcol;   /* --x COLUMN: per-point means of it (else -1) */
    int ycol;   /* the column drawn (-1 until picked) */
    int map;    /* a map rather than a line plot */
};

/* plot_parse_args' "go on" (any other value is the exit code) */
#define PLOT_GO (-1)

/* The command line into a. PLOT_GO, or the exit code (EXIT_OK after --help). */
static int plot_parse_args(int argc, char **argv, struct plot_args *a)
{
    const char *val;
    struct cli_parser cp;
    cli_begin(&cp, "sweep plot", argc, argv);
    for (int id; (id = cli_next(&cp, &val)) != CLI_END;) {
        switch (id) {
        case 'h':
            plot_help(stdout);
            return EXIT_OK;
        case 'o': a->out = val; break;
        case OPT_PLOT_X: a->xo = val; break;
        case OPT_PLOT_Y: a->yo = val; break;
        case OPT_PLOT_Z: a->zo = val; break;
        case OPT_PLOT_WIDTH:
            if (parse_size("--width", val, &a->width))
                return EXIT_USAGE;
            break;
        case OPT_PLOT_HEIGHT:
            if (parse_size("--height", val, &a->height))
                return EXIT_USAGE;
            break;
        default:
            return EXIT_USAGE;
        }
    }
    if (optind != argc - 1)
        return plot_usage("give one sweep folder%s%s", optind < argc ? ", got more: " : "",
                          optind < argc ? argv[argc - 1] : "");
    a->dir = argv[optind];
    static char out_buf[SP_PATH + 16];
    if (!a->out) {
        snprintf(out_buf, sizeof out_buf, "%s/plot.png", a->dir);
        a->out = out_buf;
    }
    return PLOT_GO;
}

/* -o names a .png file and, if it exists, a PNG file: never replace a table or a run file given
 * by mistake. 0, or EXIT_USAGE after a message. */
static int check_output(const char *out)
{
    size_t ol = strlen(out);
    if (ol < 5 || strcmp(out + ol - 4, ".png"))
        return plot_usage("-o %s: the figure is a PNG file (FILE.png)", out);
    FILE *of = fopen(out, "rb");
    if (of) {
        unsigned char sig[8] = {0};
        size_t got = fread(sig, 1, 8, of);
        fclose(of);
        if (got && (got < 8 || memcmp(sig, "\x89PNG\r\n\x1a\n", 8)))
            return plot_usage("-o %s exists and is not a PNG file; not replacing it", out);
    }
    return 0;
}

/* The sweep in dir: its manifest, its table (rows matched to runs, idx), and the first run's
 * scene (the units of the axis keys and the stop rule; *have_scene 0 if it does not load). 0, or
 * the exit code after a message, with nothing left to free. */
static int plot_load(const char *dir, struct sw_manifest *m, struct pt_table *t,
                     struct dem_scene *scene, int *have_scene, int *on_surface)
{
    struct dem_error err = {0};
    if (sw_manifest_read(dir, m, &err)) {
        fprintf(stderr, "regolith sweep plot: %s\n", dem_error_message(&err));
        return EXIT_USAGE;
    }
    if (pt_table_read(m, t, &err)) {
        fprintf(stderr, "regolith sweep plot: %s\n", dem_error_message(&err));
        sw_manifest_free(m);
        return EXIT_USAGE;
    }
    if (index_runs(m)) {
        fprintf(stderr, "regolith sweep plot: out of memory\n");
        pt_table_free(t);
        sw_manifest_free(m);
        return EXIT_RUN_ERROR;
    }
    struct sw_paths ps;
    sw_paths(dir, m->runs[0].id, 0, &ps);
    *have_scene = 0;
    *on_surface = 1;
    if (dem_scene_load(scene, ps.scene, NULL) == DEM_OK) {
        *have_scene = 1;
        *on_surface = scene->stop.on_surface;
    }
    return 0;
}

/* A numeric column usable as --x, --y or --z: not a scene key (a name with a dot). */
static int value_column(const struct pt_table *t, const char *name)
{
    int c = pt_column(t, name);
    return c >= 0 && t->numeric[c] && !strchr(name, '.') ? c : -1;
}

/* --x: an axis (p->ax) or else a numeric column (p->xcol). 0, or EXIT_USAGE after a message. */
static int pick_x(const struct sw_manifest *m, const struct pt_table *t, const struct plot_args *a,
                  struct plot_pick *p)
{
    if (!a->xo || (p->ax = axis_find(m, a->xo)) >= 0)
        return 0;
    char names[PIPELINE_MSG];
    if ((p->xcol = value_column(t, a->xo)) < 0) {
        list_axes(m, names, sizeof names);
        size_t u = strlen(names);
        snprintf(names + u, sizeof names - u, "; or a numeric column of summary.csv: ");
        u = strlen(names);
        list_columns(t, names + u, sizeof names - u);
        return plot_usage("--x %s: not an axis of this sweep (axes: %s)", a->xo, names);
    }
    if (a->zo)
        return plot_usage("--x %s is a column: each point at its mean, no map (drop --z %s)", a->xo,
                          a->zo);
    return 0;
}

/* --y: a numeric column (p->ycol) or else the map's vertical axis (p->ay). 0, or EXIT_USAGE. */
static int pick_y(const struct sw_manifest *m, const struct pt_table *t, const struct plot_args *a,
                  struct plot_pick *p)
{
    if (!a->yo)
        return 0;
    char names[PIPELINE_MSG];
    p->ycol = value_column(t, a->yo);
    if (p->ycol < 0 && p->xcol >= 0) {
        list_columns(t, names, sizeof names);
        return plot_usage("--y %s: with --x %s (a column), --y is a numeric column "
                          "(columns: %s)",
                          a->yo, a->xo, names);
    }
    if (p->ycol < 0 && (p->ay = axis_find(m, a->yo)) < 0) {
        list_columns(t, names, sizeof names);
        size_t u = strlen(names);
        snprintf(names + u, sizeof names - u, "; or for a map's vertical axis: ");
        u = strlen(names);
        list_axes(m, names + u, sizeof names - u);
        return plot_usage("--y %s: not a numeric column of summary.csv nor an axis (columns: "
                          "%s)",
                          a->yo, names);
    }
    return 0;
}

/* --z: the map's column (p->ycol; --y is then an axis). 0, or EXIT_USAGE after a message. */
static int pick_z(const struct pt_table *t, const struct plot_args *a, struct plot_pick *p)
{
    if (!a->zo)
        return 0;
    int zc = value_column(t, a->zo);
    if (zc < 0) {
        char names[PIPELINE_MSG];
        list_columns(t, names, sizeof names);
        return plot_usage("--z %s: not a numeric column of summary.csv (columns: %s)", a->zo,
                          names);
    }
    if (p->ycol >= 0)
        return plot_usage("--y %s is a column and --z %s another: a map's --y is an axis", a->yo,
                          a->zo);
    p->ycol = zc;
    return 0;
}

/* The horizontal axis (unless --x named one), the second independent axis (for a map or for
 * series), and whether it is a map. 0, or EXIT_USAGE after a message. */
static int pick_axes(const struct sw_manifest *m, const struct plot_args *a, struct plot_pick *p)
{
    /* the first that tells most points apart (in a zip plan a tied axis may repeat a value, as
     * gravity.kind = vector, body, body does) */
    if (p->ax < 0) {
        size_t best = 1;
        for (size_t k = 0; k < m->n_axes; k++) {
            size_t n = axis_distinct(m, k);
            if (n > best)
                best = n, p->ax = (int)k;
        }
    }
    if (p->ax < 0)
        p->ax = 0;
    if (p->ay == p->ax)
        return plot_usage("--x %s and --y %s are the same axis", a->xo ? a->xo : "", a->yo);
    if (p->ay >= 0 && !axes_independent(m, (size_t)p->ax, (size_t)p->ay))
        return plot_usage("--y %s does not vary independently of %s (a zip plan's tied axes, or "
                          "one value): no map",
                          a->yo, m->axis_name[p->ax]);
    if (p->ay < 0 && p->xcol < 0)
        for (size_t k = 0; k < m->n_axes && p->ay < 0; k++)
            if ((int)k != p->ax && axes_independent(m, (size_t)p->ax, k))
                p->ay = (int)k;
    if (a->zo && p->ay < 0)
        return plot_usage("--z %s: a map needs two axes that vary independently; this sweep has "
                          "one",
                          a->zo);
    p->map = p->xcol < 0 && p->ay >= 0 && (a->zo || !a->yo || p->ycol < 0);
    return 0;
}

/* Without --y or --z: the rise cycle, or the final intruder height when the plan stops by
 * cycles. 0, or EXIT_USAGE after a message. */
static int pick_default_column(const struct pt_table *t, const char *dir, int on_surface,
                               struct plot_pick *p)
{
    if (p->ycol >= 0)
        return 0;
    const char *def = on_surface ? "rise_cycle" : "final_intruder_z_cm";
    p->ycol = pt_column(t, def);
    if (p->ycol < 0) {
        fprintf(stderr, "regolith sweep plot: %s/summary.csv has no %s column\n", dir, def);
        return EXIT_USAGE;
    }
    return 0;
}

/* The figure's title, its footer (runs, points, seeds; the table's regolith and, when it is
 * not this one, the figure's) and the note of the axes pooled over. */
static void figure_texts(struct pt_figure *F, const struct plot_pick *p)
{
    const struct sw_manifest *m = F->m;
    const struct pt_table *t = F->t;
    column_label(t->names[p->ycol], F->col_label, sizeof F->col_label);
    /* %.63s: the name is a char[64], said so for gcc's truncation check */
    snprintf(F->title, sizeof F->title, "%.63s: %.*s", m->name, (int)strcspn(F->col_label, "["),
             F->col_label);
    const char *tv = t->version[0] ? t->version : "?", *tr = t->revision[0] ? t->revision : "?";
    if (!strcmp(tv, REGOLITH_VERSION) && !strcmp(tr, dem_git_revision()))
        snprintf(F->footer, sizeof F->footer,
                 "%zu runs, %zu points, %zu seed%s · regolith %s, "
                 "git %s",
                 m->n_runs, m->n_points, m->n_seeds, m->n_seeds == 1 ? "" : "s", tv, tr);
    else
        snprintf(F->footer, sizeof F->footer,
                 "%zu runs, %zu points, %zu seed%s · table: "
                 "regolith %s, git %s · figure: regolith %s, git %s",
                 m->n_runs, m->n_points, m->n_seeds, m->n_seeds == 1 ? "" : "s", tv, tr,
                 REGOLITH_VERSION, dem_git_revision());
    size_t others = 0;
    for (size_t a = 0; a < m->n_axes; a++)
        if ((int)a != p->ax && (int)a != p->ay && axes_independent(m, (size_t)p->ax, a))
            others++;
    if (others)
        snprintf(F->note, sizeof F->note, "pooled over %zu more axis value set%s", others,
                 others == 1 ? "" : "s");
}

/* F for the picks: the column, its censoring (a cycle column with cycles_run), the axes. */
static void fill_figure(struct pt_figure *F, const struct sw_manifest *m, const struct pt_table *t,
                        const struct dem_scene *scene, const struct plot_args *a,
                        const struct plot_pick *p, struct pt_axis *xa, struct pt_axis *ya)
{
    memset(F, 0, sizeof *F);
    F->map = p->map;
    F->xcol = p->xcol;
    axis_fill(m, (size_t)p->ax, scene, xa);
    if (p->ay >= 0)
        axis_fill(m, (size_t)p->ay, scene, ya);
    F->m = m;
    F->t = t;
    F->col = p->ycol;
    F->c_cycles = pt_column(t, "cycles_run");
    F->c_surf = pt_column(t, "surfaced");
    F->censor = censored_column(t->names[p->ycol]) && F->c_cycles >= 0;
    F->xa = xa;
    F->ya = p->ay >= 0 ? ya : NULL;
    F->width = a->width;
    F->height = a->height;
    figure_texts(F, p);
}

/* What was drawn, on stdout: one line, and with --x COLUMN the numbers of every point. */
static void print_drawn(const struct pt_figure *F, const struct plot_args *a,
                        const struct plot_pick *p)
{
    const struct sw_manifest *m = F->m;
    const struct pt_table *t = F->t;
    if (p->xcol < 0) {
        printf("%s: %s (%d x %d pixels): %s %s %s%s%s\n", a->dir, a->out, a->width, a->height,
               t->names[p->ycol], F->map ? "map over" : "against", m->axis_name[p->ax],
               F->map || F->ya ? " and " : "", F->ya ? m->axis_name[p->ay] : "");
        return;
    }
    printf("%s: %s (%d x %d pixels): %s against %s (mean per point)\n", a->dir, a->out, a->width,
           a->height, t->names[p->ycol], t->names[p->xcol]);
    for (size_t k = 0; k < m->n_points; k++) {
        struct pt_xstat st;
        char lab[200];
        xcol_stats(F, k, &st);
        point_label(F, k, lab, sizeof lab);
        printf("  point %zu (%s): %s %.6g +- %.3g, %s %s%.6g +- %.3g over %zu run%s", k + 1, lab,
               t->names[p->xcol], st.mx, st.sex, t->names[p->ycol], st.n_cens ? ">= " : "", st.my,
               st.sey, st.n, st.n == 1 ? "" : "s");
        if (F->censor && F->c_surf >= 0)
            printf(", %zu/%zu surfaced", st.n_surf, st.n_read);
        putchar('\n');
    }
}

/* Did any run measure anything: a row with the column's value, or with cycles_run (its run
 * file was read; a run that never surfaced leaves a rise column empty, and that is a result)? */
static int any_value(const struct pt_figure *F)
{
    const struct pt_table *t = F->t;
    for (size_t r = 0; r < t->n_rows; r++) {
        const double *row = t->v + r * t->n_cols;
        if (isfinite(row[F->col]) || (F->c_cycles >= 0 && isfinite(row[F->c_cycles])))
            return 1;
    }
    return 0;
}

int sweep_cmd_plot(int argc, char **argv)
{
    struct plot_args a = {.width = 1000, .height = 750};
    int ret = plot_parse_args(argc, argv, &a);
    if (ret != PLOT_GO)
        return ret;
    if ((ret = check_output(a.out)))
        return ret;
    static struct sw_manifest m;
    static struct pt_table t;
    static struct dem_scene scene;
    int have_scene, on_surface;
    if ((ret = plot_load(a.dir, &m, &t, &scene, &have_scene, &on_surface)))
        return ret;
    struct plot_pick p = {.ax = -1, .ay = -1, .xcol = -1, .ycol = -1};
    ret = pick_x(&m, &t, &a, &p);
    if (!ret)
        ret = pick_y(&m, &t, &a, &p);
    if (!ret)
        ret = pick_z(&t, &a, &p);
    if (!ret)
        ret = pick_axes(&m, &a, &p);
    if (!ret)
        ret = pick_default_column(&t, a.dir, on_surface, &p);
    if (!ret) {
        static struct pt_axis xa, ya;
        static struct pt_figure F;
        struct dem_error err = {0};
        fill_figure(&F, &m, &t, have_scene ? &scene : NULL, &a, &p, &xa, &ya);
        if (!any_value(&F)) {
            fprintf(stderr, "regolith sweep plot: no run of %s measured anything (no %s, no "
                            "cycles_run): nothing to draw (see `regolith sweep status %s`)\n",
                    a.dir, t.names[p.ycol], a.dir);
            ret = EXIT_RUN_ERROR;
        } else if (draw_figure(a.out, &F, &err)) {
            fprintf(stderr, "regolith sweep plot: %s\n", dem_error_message(&err));
            remove(a.out);
            ret = EXIT_RUN_ERROR;
        } else {
            print_drawn(&F, &a, &p);
        }
    }
    free(idx.vi);
    idx.vi = NULL;
    pt_table_free(&t);
    sw_manifest_free(&m);
    return ret;
}
