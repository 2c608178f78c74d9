/* SPDX-License-Identifier: MIT
 * `regolith sweep collect`: one row per run (DIR/summary.csv, /runs in DIR/summary.h5) and one
 * per point (DIR/points.csv, /points). A run's rise columns are core's rise detector's
 * (dem_rise.h, M14 D5-D6) over its run file's /observables, the one detector its online stop
 * used, so they equal its /summary; bed depth, run time and rate come from its /summary. A point's rise cycle is mean +- se over all its runs with
 * each unsurfaced run entered at its length in cycles (its rise, if any, comes later: a lower
 * bound), so unsurfaced runs are
 * counted, not dropped (scaling_stats_compute). Every number is printed with %.17g, and rows
 * are in manifest order, so the same run files give the same table bit for bit whichever
 * backend ran them (apart from the run time and rate columns, which are the runs' own
 * wall-clock measurements). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "convection_run.h"
#include "pipeline_h5.h"

#include "sweep_dir.h"

/* The columns after the run's keys (sweep_dir.h names the ones `regolith scaling` reads back).
 * The rise columns are core's rise detector's (dem_rise.h) over the run file's /observables,
 * the same numbers the run's own /summary holds: surfaced, rise_cycle, rise_time_s and
 * rise_speed_cm_s are M14's criterion (the first test at [stop] test_phase that holds);
 * rise_cycle_phase2..4 the first crossings at the other three test phases; rise_cycle_persist
 * the first one holding [stop] persist test cycles in a row (= rise_cycle for persist 1);
 * rise_cycle_median the crossing of the running median of z_l / threshold over the last 12 tests
 * (4 phases x 3 cycles); frac_above_after_rise and frac_at_surface the fraction of test-phase
 * cycles above the surface from the first crossing on and over the whole run; max_ratio and
 * final_ratio z_l / threshold, largest and at the last test; z_l_mean_last_half_cm the mean
 * intruder height above the floor over the last half of the run; t_end_s the shaking time run;
 * n_tests and n_sparse_tests the tests at the test phase and those of any phase that the
 * observations were too sparse to decide (never guessed). */
enum { C_SURF, C_RISE0, C_RISE1, C_RISE2, C_RISE3, C_TIME, C_SPEED, C_FINAL, C_DEPTH, C_CYCLES,
       C_WALL, C_RATE, C_T_END, C_THRESH, C_PERSIST, C_MEDIAN, C_FRAC_AFTER, C_FRAC_SURF,
       C_MAX_RATIO, C_FINAL_RATIO, C_ZMEAN, C_N_TESTS, C_N_SPARSE, C_CONV, C_CONV_SE, C_V_AXIS,
       C_V_WALL, C_MIX_FINAL, C_MIX_HALF, N_COLS };
static const char *const col_names[N_COLS] = {
    SW_COL_SURFACED, SW_COL_RISE_CYCLE, "rise_cycle_phase2", "rise_cycle_phase3",
    "rise_cycle_phase4", SW_COL_RISE_TIME, SW_COL_RISE_SPEED, "final_intruder_z_cm",
    "bed_depth_cm", SW_COL_CYCLES_RUN, "run_time_s", "particle_steps_per_s", "t_end_s",
    SW_COL_THRESHOLD, "rise_cycle_persist", "rise_cycle_median", "frac_above_after_rise",
    "frac_at_surface", SW_COL_MAX_RATIO, SW_COL_FINAL_RATIO, "z_l_mean_last_half_cm", "n_tests",
    "n_sparse_tests",
    /* the convection pattern from the run's snapshots (convection_run.c; nan without two
     * snapshots a whole number of cycles apart): axis - wall band net vertical displacement
     * per cycle with its se, each band's, the final mixing index and the first cycle >= 0.5 */
    "convection_cm_cycle", "convection_se_cm_cycle", "v_axis_cm_cycle", "v_wall_cm_cycle",
    "mixing_final", "mixing_half_cycle"};

/* The detector's columns of one measured run. */
static void rise_columns(const struct dem_rise_result *d, double z_mean, double *row)
{
    row[C_SURF] = !isnan(d->rise_cycle);
    for (int q = 0; q < DEM_N_TEST_PHASES; q++)
        row[C_RISE0 + q] = d->rise_cycle_phase[q];
    const double v[] = {d->rise_time, d->rise_speed};
    memcpy(row + C_TIME, v, sizeof v);
    row[C_T_END] = d->t_end;
    const double w[] = {d->threshold_at_rise, d->rise_cycle_persist, d->rise_cycle_median,
                        d->frac_above_after,  d->frac_at_surface,    d->max_ratio,
                        d->final_ratio,       z_mean,                d->n_tests,
                        d->n_sparse};
    _Static_assert(sizeof w / sizeof w[0] == C_N_SPARSE - C_THRESH + 1, "rise columns");
    memcpy(row + C_THRESH, w, sizeof w);
}

static void num(FILE *f, double v)
{
    if (isnan(v))
        fputs(",nan", f);
    else
        fprintf(f, ",%.17g", v);
}

/* A text field after a comma, quoted per RFC 4180 where it needs it (sw_csv_put): the plan
 * refuses quotes and control characters in names and values, this keeps any other text whole. */
static void text(FILE *f, const char *s)
{
    fputc(',', f);
    sw_csv_put(f, s);
}

/* the axis key columns: every tied key gets its own column */
static size_t key_columns(const struct sw_manifest *m, char (*name)[64], size_t *axis)
{
    size_t n = 0;
    for (size_t a = 0; a < m->n_axes; a++) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s", m->axis_keys[a]);
        for (char *save = NULL, *t = strtok_r(buf, ",", &save); t && n < 64;
             t = strtok_r(NULL, ",", &save)) {
            snprintf(name[n], 64, "%s", t);
            axis[n++] = a;
        }
    }
    return n;
}

/* What collect gathers from the run files and writes into the three tables. */
struct collect_table {
    size_t nr, np;              /* runs, points */
    double *col;                /* nr x N_COLS, NaN where not known */
    double *seed;               /* nr */
    struct scaling_rise *rises; /* nr: each measured run's rise ... */
    unsigned char *measured;    /* ... where this is 1 */
    double *pt;                 /* np x 6: runs measured surfaced mean se unsurfaced */
    char keys[64][64];          /* the axis key columns (key_columns) ... */
    size_t key_axis[64], nk;    /* ... each one's axis */
};

static void collect_table_free(struct collect_table *t)
{
    free(t->col);
    free(t->seed);
    free(t->rises);
    free(t->measured);
    free(t->pt);
}

/* The first run of point p (m->n_runs if none). */
static size_t first_run_of(const struct sw_manifest *m, size_t p)
{
    size_t first = 0;
    while (first < m->n_runs && m->runs[first].point != p)
        first++;
    return first;
}

/* Run r's columns from its finished run file j->out_path, opened once for the rise (its
 * /summary and core's rise detector over its /observables, sp_read_run), then the convection
 * pattern. 1 if it is missing or unreadable (its row stays NaN), else 0. */
static int read_run_row(const struct sp_job *j, size_t r, struct collect_table *t)
{
    double *row = t->col + r * N_COLS;
    for (int c = 0; c < N_COLS; c++)
        row[c] = NAN;
    if (sp_job_finished(j, NULL) != 1)
        return 1;
    struct sp_run_result res;
    sp_read_run(j, &res);
    if (!res.have) {
        sp_run_result_free(&res);
        return 1;
    }
    const struct dem_run_summary *s = &res.summary;
    row[C_DEPTH] = s->bed_depth;
    row[C_CYCLES] = s->cycles;
    row[C_WALL] = s->wall_seconds;
    row[C_RATE] = s->particle_steps_per_second;
    if (res.rise_ok) {
        t->rises[r] = res.rise;
        t->measured[r] = 1;
        rise_columns(&res.det, res.z_l_mean_last_half, row);
    }
    if (res.n)
        row[C_FINAL] = res.zl[res.n - 1];
    sp_run_result_free(&res);
    struct pc_convection pc;
    if (!pc_convection_read(j->out_path, &pc)) { /* /summary/convection, or measured */
        const double cv[] = {pc.c.convection, pc.c.convection_se, pc.c.v_axis,
                             pc.c.v_wall,     pc.c.mixing_final,  pc.c.mixing_half_cycle};
        memcpy(row + C_CONV, cv, sizeof cv);
        pc_convection_free(&pc);
    }
    return 0;
}

/* Every run's row, in manifest order; *n_missing counts the runs without a readable file.
 * 0, or -1 with the reason in err. */
static int gather_runs(const struct sw_manifest *m, struct collect_table *t, size_t *n_missing,
                       struct dem_error *err)
{
    *n_missing = 0;
    static struct sp_plan plan;
    memset(&plan, 0, sizeof plan);
    plan.out_dir = m->dir;
    if (sw_plan_jobs(m, 0, m->n_runs, 0, &plan, err)) {
        free(plan.jobs);
        return -1;
    }
    size_t nr = t->nr = m->n_runs;
    t->col = calloc((nr ? nr : 1) * N_COLS, sizeof *t->col);
    t->seed = calloc(nr ? nr : 1, sizeof *t->seed);
    t->rises = calloc(nr ? nr : 1, sizeof *t->rises);
    t->measured = calloc(nr ? nr : 1, 1);
    if (!t->col || !t->seed || !t->rises || !t->measured) {
        free(plan.jobs);
        dem_error_set(err, DEM_ERR_NOMEM, "out of memory");
        return -1;
    }
    size_t r = 0;
    for (size_t k = 0; k < plan.n_jobs; k++) {
        if (plan.jobs[k].kind != SP_RUN)
            continue;
        t->seed[r] = (double)m->runs[r].seed;
        *n_missing += (size_t)read_run_row(&plan.jobs[k], r, t);
        r++;
    }
    free(plan.jobs);
    return 0;
}

/* Open path's .tmp for writing (tmp: its name). NULL if it cannot be opened. */
static FILE *open_tmp(const struct sw_manifest *m, const char *name, char *path, size_t n_path,
                      char *tmp, size_t n_tmp)
{
    snprintf(path, n_path, "%s/%s", m->dir, name);
    snprintf(tmp, n_tmp, "%s.tmp", path);
    return fopen(tmp, "w");
}

/* DIR/summary.csv, one row per run, written to a .tmp file and renamed into place. 0 ok, 1 if
 * closing or renaming failed, -1 (with err) if it could not be opened. */
static int write_summary_csv(const struct sw_manifest *m, const struct collect_table *t,
                             struct dem_error *err)
{
    char path[SP_PATH + 32], tmp[SP_PATH + 40];
    FILE *f = open_tmp(m, "summary.csv", path, sizeof path, tmp, sizeof tmp);
    if (!f) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write", tmp);
        return -1;
    }
    fprintf(f, "run_id,plan");
    for (size_t c = 0; c < t->nk; c++)
        text(f, t->keys[c]);
    fprintf(f, ",seed,bed_id");
    for (int c = 0; c < N_COLS; c++)
        fprintf(f, ",%s", col_names[c]);
    fprintf(f, ",regolith_version,git_revision\n");
    for (size_t i = 0; i < t->nr; i++) {
        fprintf(f, "%s", m->runs[i].id);
        text(f, m->name);
        for (size_t c = 0; c < t->nk; c++)
            text(f, m->runs[i].values[t->key_axis[c]]);
        fprintf(f, ",%llu,%s", (unsigned long long)m->runs[i].seed, m->beds[m->runs[i].bed].id);
        for (int c = 0; c < N_COLS; c++)
            num(f, t->col[i * N_COLS + c]);
        fprintf(f, ",%s,%s\n", REGOLITH_VERSION, dem_git_revision());
    }
    return fclose(f) != 0 || rename(tmp, path);
}

/* Each point's rise cycle, mean +- se over its measured runs with the unsurfaced ones censored
 * (scaling_ensemble_compute), into t->pt. 0, or -1 out of memory. */
static int point_stats(const struct sw_manifest *m, struct collect_table *t)
{
    size_t np = t->np = m->n_points, nr = t->nr;
    t->pt = calloc((np ? np : 1) * 6, sizeof *t->pt);
    struct scaling_rise *pr = calloc(nr ? nr : 1, sizeof *pr);
    if (!t->pt || !pr) {
        free(pr);
        return -1;
    }
    for (size_t p = 0; p < np; p++) {
        size_t n = 0, nrun = 0;
        for (size_t i = 0; i < nr; i++) {
            if (m->runs[i].point != p)
                continue;
            nrun++;
            if (t->measured[i])
                pr[n++] = t->rises[i];
        }
        struct scaling_ensemble ens;
        struct dem_error e = {0};
        double mean = NAN, se = NAN, nsurf = 0;
        if (n && !scaling_ensemble_compute(pr, n, &ens, &e)) {
            mean = ens.rise_cycle_censored.mean;
            se = ens.rise_cycle_censored.se;
            nsurf = (double)ens.n_surfaced;
        }
        double v[6] = {(double)nrun, (double)n, nsurf, mean, se, (double)n - nsurf};
        memcpy(t->pt + 6 * p, v, sizeof v);
    }
    free(pr);
    return 0;
}

/* DIR/points.csv, one row per point. 0 ok, 1 if it could not be written. */
static int write_points_csv(const struct sw_manifest *m, const struct collect_table *t)
{
    char path[SP_PATH + 32], tmp[SP_PATH + 40];
    FILE *f = open_tmp(m, "points.csv", path, sizeof path, tmp, sizeof tmp);
    if (!f)
        return 1;
    fprintf(f, "point,plan");
    for (size_t c = 0; c < t->nk; c++)
        text(f, t->keys[c]);
    fprintf(f, ",n_runs,n_measured,n_surfaced,rise_cycle_mean,rise_cycle_se,n_unsurfaced,"
               "regolith_version,git_revision\n");
    for (size_t p = 0; p < t->np; p++) {
        size_t first = first_run_of(m, p);
        const double *pt = t->pt + 6 * p;
        fprintf(f, "%zu", p + 1);
        text(f, m->name);
        for (size_t c = 0; c < t->nk; c++)
            text(f, first < t->nr ? m->runs[first].values[t->key_axis[c]] : "");
        fprintf(f, ",%.0f,%.0f,%.0f", pt[0], pt[1], pt[2]);
        num(f, pt[3]);
        num(f, pt[4]);
        fprintf(f, ",%.0f,%s,%s\n", pt[5], REGOLITH_VERSION, dem_git_revision());
    }
    return fclose(f) != 0 || rename(tmp, path);
}

/* summary.h5 /runs: run and bed ids, the key columns, the seed and every column. bad: an
 * earlier failure, after which no dataset is written; returns it, or 1 on a failure here. */
static int h5_runs(hid_t h, const struct sw_manifest *m, const struct collect_table *t, int bad)
{
    size_t nr = t->nr;
    hid_t g = H5Gcreate2(h, "runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    char (*ids)[SW_ID] = calloc(nr ? nr : 1, sizeof *ids);
    char (*vals)[SW_VALUE] = calloc(nr ? nr : 1, sizeof *vals);
    double *v = calloc(nr ? nr : 1, sizeof *v);
    bad |= g < 0 || !ids || !vals || !v;
    if (!bad) {
        for (size_t i = 0; i < nr; i++)
            snprintf(ids[i], SW_ID, "%s", m->runs[i].id);
        bad |= pipeline_h5_put_strings(g, "run_id", ids[0], SW_ID, nr);
        for (size_t i = 0; i < nr; i++)
            snprintf(ids[i], SW_ID, "%s", m->beds[m->runs[i].bed].id);
        bad |= pipeline_h5_put_strings(g, "bed_id", ids[0], SW_ID, nr);
        for (size_t c = 0; c < t->nk && !bad; c++) {
            for (size_t i = 0; i < nr; i++)
                snprintf(vals[i], SW_VALUE, "%s", m->runs[i].values[t->key_axis[c]]);
            bad |= pipeline_h5_put_strings(g, t->keys[c], vals[0], SW_VALUE, nr);
        }
        bad |= pipeline_h5_put_vec(g, "seed", t->seed, nr);
        for (int c = 0; c < N_COLS && !bad; c++) {
            for (size_t i = 0; i < nr; i++)
                v[i] = t->col[i * N_COLS + c];
            bad |= pipeline_h5_put_vec(g, col_names[c], v, nr);
        }
    }
    if (g >= 0)
        H5Gclose(g);
    free(ids);
    free(vals);
    free(v);
    return bad;
}

/* summary.h5 /points: each point's axis values and its six numbers; bad as h5_runs. */
static int h5_points(hid_t h, const struct sw_manifest *m, const struct collect_table *t, int bad)
{
    size_t np = t->np;
    hid_t g = H5Gcreate2(h, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    static const char *const pn[6] = {"n_runs",          "n_measured",    "n_surfaced",
                                      "rise_cycle_mean", "rise_cycle_se", "n_unsurfaced"};
    double *pv = calloc(np ? np : 1, sizeof *pv);
    char (*pvals)[SW_VALUE] = calloc(np ? np : 1, sizeof *pvals);
    bad |= g < 0 || !pv || !pvals;
    for (size_t c = 0; c < t->nk && !bad; c++) { /* each point's axis values */
        for (size_t p = 0; p < np; p++) {
            size_t first = first_run_of(m, p);
            snprintf(pvals[p], SW_VALUE, "%s",
                     first < t->nr ? m->runs[first].values[t->key_axis[c]] : "");
        }
        bad |= pipeline_h5_put_strings(g, t->keys[c], pvals[0], SW_VALUE, np);
    }
    free(pvals);
    for (int c = 0; c < 6 && !bad; c++) {
        for (size_t p = 0; p < np; p++)
            pv[p] = t->pt[6 * p + c];
        bad |= pipeline_h5_put_vec(g, pn[c], pv, np);
    }
    free(pv);
    if (g >= 0)
        H5Gclose(g);
    return bad;
}

/* DIR/summary.h5 (/runs and /points), written to a .tmp file and renamed into place only if
 * nothing failed, here or before (bad: the CSV tables' failure), else removed. Returns bad, or
 * 1 on a failure here. */
static int write_summary_h5(const struct sw_manifest *m, const struct collect_table *t, int bad)
{
    char path[SP_PATH + 32], tmp[SP_PATH + 40];
    snprintf(path, sizeof path, "%s/summary.h5", m->dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t h = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (h < 0)
        return 1;
    bad |= pipeline_h5_put_text(h, "kind", "regolith sweep") |
           pipeline_h5_put_text(h, "plan", m->name) |
           pipeline_h5_put_text(h, "regolith_version", REGOLITH_VERSION) |
           pipeline_h5_put_text(h, "git_revision", dem_git_revision());
    bad = h5_runs(h, m, t, bad);
    bad = h5_points(h, m, t, bad);
    bad |= H5Fclose(h) < 0;
    if (!bad && rename(tmp, path))
        bad = 1;
    if (bad)
        remove(tmp);
    return bad;
}

int sw_collect(const struct sw_manifest *m, size_t *n_missing, struct dem_error *err)
{
    static struct collect_table t;
    memset(&t, 0, sizeof t);
    int rc = -1, bad;
    if (gather_runs(m, &t, n_missing, err))
        goto out;
    t.nk = key_columns(m, t.keys, t.key_axis);
    bad = write_summary_csv(m, &t, err);
    if (bad < 0)
        goto out;
    if (point_stats(m, &t)) {
        dem_error_set(err, DEM_ERR_NOMEM, "out of memory");
        goto out;
    }
    bad |= write_points_csv(m, &t);
    if (write_summary_h5(m, &t, bad)) {
        dem_error_set(err, DEM_ERR_IO, "%s: writing the table failed", m->dir);
        goto out;
    }
    rc = 0;
out:
    collect_table_free(&t);
    return rc;
}
