/* SPDX-License-Identifier: MIT
 * `regolith scaling`: from the sweep's table and the run files' curves to laws, and summary.h5.
 * The analysis itself is the scaling library's (scaling_point_compute, scaling_compare_horizon,
 * scaling_compare_window, scaling_fit_rise_law, scaling_fit_crossing); this file gathers the
 * points, picks the pairs of runs to compare and writes the notes and the HDF5 summary.
 *
 * Each run's rise is core's rise detector's over its run file's /observables (dem_rise_of_runfile,
 * M14's first crossing at [stop] test_phase, as the run's own stop rule), handed to the library as
 * a struct scaling_rise (sp_rise_of_detector). The /observables/{cycle,intruder_z,median_small_z}
 * (heights above the moving floor) also become a scaling_series with cycle = ω t/2π + phase/2π,
 * sampled stroboscopically at the test phase for the plots and compared between runs.
 * Points (runs that differ only in the seed) are summarised with scaling_ensemble_compute; the
 * rise speed that enters a fit is the mean over the seeds with
 *     sigma = sqrt(se^2 + floor^2),  floor = sqrt(Σ_j (v_j / (k_j √12))^2) / n
 * (the counting resolution of an integer rise cycle, scaling/README.md), se = 0 when fewer than
 * two seeds surfaced. A point enters a fit only if every one of its runs surfaced: a mean over
 * the surfaced runs alone is biased high, and an unsurfaced run has no rise speed (its rise time
 * is unknown, not infinite). Such points are counted and listed, never dropped silently.
 * gravity: β of v ∝ a_g^β by scaling_fit_power_law at a_ref = the geometric mean of a_g, for the
 * scaled runs and for the fixed-k_n runs (with the Earth run, which is both); the trajectories of
 * every scaled run against the Earth run of its seed by scaling_series_compare, in d_s.
 * critical-speed: ṽ_c by scaling_fit_crossing of rise speed against ṽ_osc.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "dem_runfile.h"
#include "pipeline_h5.h"
#include "pipeline_write.h"

#include "scaling_pipeline.h"
#include "sweep_dir.h"

void sp_run_result_free(struct sp_run_result *r)
{
    free(r->time);
    free(r->cycle);
    free(r->zl);
    free(r->zs);
    free(r->h_loc);
    free(r->s_cycle);
    free(r->s_zl);
    free(r->s_zs);
}

static void rise_options(const struct dem_scene *s, struct scaling_rise_options *o)
{
    scaling_rise_options_init(o);
    double ph = fmod(s->stop.test_phase, 2 * M_PI);
    o->sample_phase = ph < 0 ? ph + 2 * M_PI : ph;
    o->surface_rule = s->stop.surface_rule == DEM_SURFACE_LOCAL ? SCALING_SURFACE_LOCAL
                                                                : SCALING_SURFACE_MEDIAN;
}

static void series_of(const struct sp_run_result *r, struct scaling_series *s)
{
    *s = (struct scaling_series){.n = r->n, .time = r->time, .cycle = r->cycle,
                                 .intruder_z = r->zl, .median_small_z = r->zs,
                                 .omega = r->omega, .surface_z = r->h_loc};
}

/* The detector's result as the scaling library's struct scaling_rise (what its ensembles,
 * points and fits take): surfaced = M14's first crossing, censored at the cycles run. */
void sp_rise_of_detector(const struct dem_rise_result *d, double cycles_run,
                         const struct scaling_rise_options *o, struct scaling_rise *r)
{
    memset(r, 0, sizeof *r);
    r->final_cycle = r->pending_from = -1;
    r->rise_cycle = -1;
    r->sample_phase = o->sample_phase;
    r->n_persist = 1;
    r->surface_rule = o->surface_rule;
    r->first_sampled = 0;
    r->last_sampled = isfinite(cycles_run) ? (long)floor(cycles_run) : 0;
    r->cycles_run = isfinite(cycles_run) && cycles_run > 0 ? cycles_run : 0;
    r->max_ratio = d->max_ratio;
    if (!isnan(d->final_ratio)) {
        r->has_final = 1;
        r->final_ratio = d->final_ratio;
        r->final_cycle = r->last_sampled;
    }
    r->verdict = isnan(d->rise_cycle) ? SCALING_VERDICT_NO : SCALING_VERDICT_YES;
    if (r->verdict == SCALING_VERDICT_YES) {
        r->rise_cycle = d->rise_cycle;
        r->rise_time = d->rise_time;
        r->rise_speed = d->rise_speed;
        r->threshold_at_rise = d->threshold_at_rise;
    }
    scaling_rise_describe(r);
}

void sp_rise_of_job(const struct sp_job *j, const struct dem_rise_result *d, double cycles_run,
                    struct scaling_rise *r)
{
    struct scaling_rise_options o;
    rise_options(&j->scene, &o);
    sp_rise_of_detector(d, cycles_run, &o, r);
}

/* The run file's summary and series into r (opened once); r->have = 1 once the series is
 * there. measure: also run the rise detector over it. */
static int read_file(const struct sp_job *j, struct sp_run_result *r, int measure)
{
    struct dem_error err = {0};
    struct dem_runfile *f;
    struct dem_run_file_info info;
    if (dem_runfile_open(&f, j->out_path, &err) ||
        (dem_runfile_info(f, &info) && (dem_error_set(&err, DEM_ERR_FORMAT, "%s: %s", j->out_path,
                                                      dem_runfile_error(f)), 1))) {
        if (f)
            dem_runfile_close(f);
        snprintf(r->error, sizeof r->error, "%.250s", err.message);
        return -1;
    }
    r->summary = info.summary;
    r->a_g = info.a_g;
    struct dem_runfile_series cy = {0}, zl = {0}, zs = {0}, hl = {0};
    int ok = !dem_runfile_observable(f, "cycle", &cy) &&
             !dem_runfile_observable(f, "intruder_z", &zl) &&
             !dem_runfile_observable(f, "median_small_z", &zs);
    int local = j->scene.stop.surface_rule == DEM_SURFACE_LOCAL; /* the local rule's h_loc */
    if (ok && local)
        ok = !dem_runfile_observable(f, "local_surface_z", &hl);
    if (ok && measure) {
        if (dem_rise_of_runfile(f, j->out_path, &r->det, &r->z_l_mean_last_half, &err))
            snprintf(r->error, sizeof r->error, "%.200s: no rise measured: %.700s", j->out_path,
                     err.message);
        else
            r->rise_ok = 1;
    }
    dem_runfile_close(f);
    size_t n1 = cy.n, n3 = zl.n, n4 = zs.n, n5 = local ? hl.n : zs.n;
    r->time = cy.time; /* the arrays are r's now */
    r->cycle = cy.value;
    r->zl = zl.value;
    r->zs = zs.value;
    r->h_loc = hl.value;
    free(cy.step);
    free(zl.step);
    free(zl.time);
    free(zs.step);
    free(zs.time);
    free(hl.step);
    free(hl.time);
    if (!ok || n1 != n3 || n3 != n4 || n4 != n5 || (local && !r->h_loc)) {
        r->rise_ok = 0;
        snprintf(r->error, sizeof r->error, "%.200s: observables missing or of unequal length",
                 j->out_path);
        return -1;
    }
    r->n = n1;
    return 0;
}

/* The run file's series, its rise (measure) and the strobe at the test phase, for the plots. */
static void read_series(const struct sp_job *j, struct sp_run_result *r, int measure)
{
    memset(r, 0, sizeof *r);
    if (read_file(j, r, measure))
        return;
    struct dem_scene_derived d;
    struct dem_error e = {0};
    if (dem_scene_derive(&j->scene, r->a_g, &d, &e)) {
        r->rise_ok = 0;
        snprintf(r->error, sizeof r->error, "%.250s", e.message);
        return;
    }
    r->omega = d.omega;
    r->amplitude = d.amplitude;
    r->d_s = j->scene.particles.diameter;
    r->bed_depth = r->summary.bed_depth;
    r->cycles = r->summary.cycles;
    r->wall_seconds = r->summary.wall_seconds;
    snprintf(r->stopped_by, sizeof r->stopped_by, "%.*s", (int)sizeof r->stopped_by - 1,
             r->summary.stopped_by);
    for (size_t i = 0; i < r->n; i++)
        r->cycle[i] += j->scene.shaking.phase / (2 * M_PI);
    struct scaling_series s;
    series_of(r, &s);
    struct scaling_rise_options o;
    rise_options(&j->scene, &o);
    r->have = 1; /* the series is there: trajectories can be compared */
    if (r->rise_ok)
        sp_rise_of_detector(&r->det, r->cycles, &o, &r->rise);
    size_t cap = (size_t)ceil(r->cycles) + 2;
    r->s_cycle = malloc(cap * sizeof(double));
    r->s_zl = malloc(cap * sizeof(double));
    r->s_zs = malloc(cap * sizeof(double));
    if (!r->s_cycle || !r->s_zl || !r->s_zs ||
        scaling_series_strobe(&s, &o, cap, r->s_cycle, r->s_zl, r->s_zs, &r->n_strobe, &e)) {
        if (!r->error[0])
            snprintf(r->error, sizeof r->error, "%.200s: strobe: %.700s", j->out_path, e.message);
        r->n_strobe = 0;
    }
}

void sp_read_run(const struct sp_job *j, struct sp_run_result *r) { read_series(j, r, 1); }

/* A run's rise as the sweep's table holds it (sw_collect's measure, read back bit for bit). */
static void rise_from_table(const struct sp_job *j, const struct sw_table *t, size_t hint,
                            struct sp_run_result *r)
{
    long row = sw_table_find(t, j->name, hint);
    struct scaling_rise_options o;
    rise_options(&j->scene, &o);
    r->rise_ok = row >= 0 && sw_table_rise(t, (size_t)row, &o, &r->rise);
    if (!r->rise_ok && !r->error[0])
        snprintf(r->error, sizeof r->error, "%.200s: %s", j->out_path,
                 row < 0 ? "not in the sweep's table" : "no rise measured in the sweep's table");
}

/* The point of one group: its runs' rises summarised by scaling_point_compute, and the note
 * that says why it is (not) fitted. */
static void summarise_point(const struct sp_plan *p, const struct sp_analysis *an, int group,
                            struct sp_point *pt)
{
    memset(pt, 0, sizeof *pt);
    size_t n_runs = 0, n_read = 0;
    for (size_t k = 0; k < p->n_jobs; k++)
        n_runs += p->jobs[k].kind == SP_RUN && p->jobs[k].group == group;
    struct scaling_rise *rises = malloc((n_runs ? n_runs : 1) * sizeof *rises);
    for (size_t k = 0; k < p->n_jobs && rises; k++)
        if (p->jobs[k].kind == SP_RUN && p->jobs[k].group == group && an->runs[k].rise_ok)
            rises[n_read++] = an->runs[k].rise;
    struct scaling_point sp;
    if (!rises || scaling_point_compute(rises, n_read, n_runs, &sp, NULL)) {
        free(rises);
        pt->n_runs = n_runs;
        pt->mean = pt->se = pt->floor = pt->sigma = NAN;
        snprintf(pt->note, sizeof pt->note, "out of memory: not fitted");
        return;
    }
    free(rises);
    pt->n_runs = sp.n_runs;
    pt->n_read = sp.n_measured;
    pt->n_surfaced = sp.n_surfaced;
    pt->ens = sp.ens;
    pt->have_ens = sp.have_ens;
    pt->mean = sp.mean;
    pt->se = sp.se;
    pt->floor = sp.floor;
    pt->sigma = sp.sigma;
    pt->in_fit = sp.use == SCALING_POINT_FITTED;
    switch (sp.use) {
    case SCALING_POINT_NO_RUNS: snprintf(pt->note, sizeof pt->note, "no runs"); break;
    case SCALING_POINT_MISSING:
        snprintf(pt->note, sizeof pt->note, "%zu of %zu runs missing or not measured: not fitted",
                 pt->n_runs - pt->n_read, pt->n_runs);
        break;
    case SCALING_POINT_NONE_SURFACED:
        snprintf(pt->note, sizeof pt->note, "no run surfaced (no BNE within %g cycles): not fitted",
                 p->cycles);
        break;
    case SCALING_POINT_SOME_SURFACED:
        snprintf(pt->note, sizeof pt->note,
                 "%zu of %zu runs surfaced: not fitted (a mean over the surfaced runs is biased "
                 "high)",
                 pt->n_surfaced, pt->n_runs);
        break;
    case SCALING_POINT_FITTED: break;
    }
    if (pt->in_fit && pt->n_surfaced < 2)
        snprintf(pt->note, sizeof pt->note, "one seed: sigma is the counting floor alone");
}

const double sp_windows[SP_N_WINDOWS] = {0.25, 0.5, 1, 2, 5, 10, 20, 50, 100, 150};

static void compare_runs(const struct sp_run_result *ra, const struct sp_run_result *rb,
                         struct sp_compare *c)
{
    struct scaling_series a, b;
    series_of(ra, &a);
    series_of(rb, &b);
    const double gap = SCALING_MAX_GAP_DEFAULT;
    c->ok = scaling_series_compare(&a, &b, gap, &c->c, NULL) == SCALING_OK;
    if (!c->ok)
        return;
    double ds = ra->d_s;
    c->max_intruder_ds = c->c.max_dz_intruder / ds;
    c->rms_intruder_ds = c->c.rms_dz_intruder / ds;
    c->max_median_ds = c->c.max_dz_median / ds;
    scaling_compare_horizon(&a, &b, gap, SCALING_HORIZON_ROUNDOFF_DS * ds, &c->horizon_roundoff);
    scaling_compare_horizon(&a, &b, gap, SCALING_HORIZON_VISIBLE_DS * ds, &c->horizon_visible);
    for (int w = 0; w < SP_N_WINDOWS; w++) {
        scaling_compare_window(&a, &b, gap, sp_windows[w], &c->win_dev[w]);
        c->win_dev[w] /= ds; /* NaN stays NaN */
    }
    c->rise_diff = ra->rise.verdict == SCALING_VERDICT_YES && rb->rise.verdict == SCALING_VERDICT_YES
                       ? (double)(rb->rise.rise_cycle - ra->rise.rise_cycle)
                       : NAN;
}

static int find_run(const struct sp_plan *p, int group, int seed_index)
{
    for (size_t k = 0; k < p->n_jobs; k++)
        if (p->jobs[k].kind == SP_RUN && p->jobs[k].group == group &&
            p->jobs[k].seed_index == seed_index)
            return (int)k;
    return -1;
}

static void fit_gravity(const struct sp_plan *p, struct sp_analysis *an, enum sp_variant v,
                        struct sp_fit *fit)
{
    memset(fit, 0, sizeof *fit);
    snprintf(fit->what, sizeof fit->what, "%s",
             v == SP_SCALED ? "beta, k_n and dt scaled with a_g" : "beta, Earth's k_n and dt");
    snprintf(fit->rule, sizeof fit->rule,
             "weighted fit of ln v = ln k + beta ln(a_g/a_ref), a_ref = geometric mean of the "
             "fitted a_g, sigma = sqrt(se^2 + counting floor^2) per point; a gravity enters only "
             "if every seed surfaced%s",
             v == SP_FIXED_K ? "; Earth's point is the Earth run (the same in both variants)" : "");
    double a[64], y[64], s[64];
    size_t n = 0;
    for (size_t g = 0; g < p->n_groups && n < 64; g++) {
        int member = p->groups[g].variant == v || (v == SP_FIXED_K && g == 0);
        if (!member || !an->points[g].in_fit)
            continue;
        a[n] = p->groups[g].a_g;
        y[n] = an->points[g].mean;
        s[n] = an->points[g].sigma;
        n++;
    }
    fit->n_points = n;
    if (n < 3) {
        snprintf(fit->error, sizeof fit->error,
                 "%zu gravities with every seed surfaced: a fit needs 3", n);
        return;
    }
    struct dem_error e = {0};
    struct scaling_rise_law rl;
    if (scaling_fit_rise_law(a, y, s, n, &rl, &e)) {
        snprintf(fit->error, sizeof fit->error, "%.250s", e.message);
        return;
    }
    fit->ok = 1;
    fit->law = rl.law;
    fit->rise_law_c = rl.c;
    fit->rise_law_c_half = rl.c_half;
}

static void fit_critical(const struct sp_plan *p, struct sp_analysis *an, struct sp_fit *fit)
{
    memset(fit, 0, sizeof *fit);
    snprintf(fit->what, sizeof fit->what, "critical oscillation speed v~_c");
    snprintf(fit->rule, sizeof fit->rule,
             "weighted straight line of the mean rise speed [cm/s] against v~_osc = A~ w~, "
             "sigma = sqrt(se^2 + counting floor^2) per point; v~_c = -c0/c1 with the delta-method "
             "error; a point enters only if every seed surfaced (points where none or only some "
             "surfaced are listed, not fitted)");
    double x[SP_MAX_GRID * 2], y[SP_MAX_GRID * 2], s[SP_MAX_GRID * 2];
    size_t n = 0;
    for (size_t g = 0; g < p->n_groups; g++)
        if (an->points[g].in_fit) {
            x[n] = p->groups[g].v_osc_t;
            y[n] = an->points[g].mean;
            s[n] = an->points[g].sigma;
            n++;
        }
    fit->n_points = n;
    if (n < 3) {
        snprintf(fit->error, sizeof fit->error,
                 "%zu points with every seed surfaced: the line needs 3", n);
        return;
    }
    struct dem_error e = {0};
    if (scaling_fit_crossing(x, y, s, n, &fit->crossing, &e)) {
        snprintf(fit->error, sizeof fit->error, "%.250s", e.message);
        return;
    }
    fit->ok = 1;
}

int sp_analyse(const struct sp_plan *p, const struct sw_table *t, struct sp_analysis *an)
{
    memset(an, 0, sizeof *an);
    an->runs = calloc(p->n_jobs ? p->n_jobs : 1, sizeof *an->runs);
    an->compares = calloc(2 * (p->n_jobs ? p->n_jobs : 1), sizeof *an->compares);
    if (!an->runs || !an->compares)
        return -1;
    an->n_slots = p->n_jobs;
    for (size_t k = 0; k < p->n_jobs; k++) {
        if (p->jobs[k].kind != SP_RUN)
            continue;
        an->n_runs++;
        if (p->jobs[k].state == SP_DONE) {
            read_series(&p->jobs[k], &an->runs[k], 0); /* the curves: plots, comparisons */
            rise_from_table(&p->jobs[k], t, an->n_runs - 1, &an->runs[k]); /* the numbers */
        } else
            snprintf(an->runs[k].error, sizeof an->runs[k].error, "%s",
                     p->jobs[k].message[0] ? p->jobs[k].message : "did not finish");
        an->n_read += an->runs[k].rise_ok;
        an->n_failed_read += p->jobs[k].state == SP_DONE && !an->runs[k].have;
    }
    for (size_t g = 0; g < p->n_groups; g++)
        summarise_point(p, an, (int)g, &an->points[g]);
    if (p->mode == SP_CRITICAL) {
        fit_critical(p, an, &an->fits[0]);
        an->n_fits = 1;
        return 0;
    }
    /* scaled runs against Earth's; fixed-k runs against the scaled run of the same body
     * (fmin ignores a NAN, "never", so the minima start as NAN) */
    an->min_horizon_roundoff = an->min_horizon_visible = NAN;
    for (int w = 0; w < SP_N_WINDOWS; w++)
        an->win_max[w] = NAN;
    for (size_t si = 0; si < p->n_seeds; si++)
        for (size_t g = 1; g < p->n_groups; g++) {
            int ga = 0;
            if (p->groups[g].variant == SP_FIXED_K)
                for (size_t h = 1; h < p->n_groups; h++)
                    if (p->groups[h].variant == SP_SCALED &&
                        !strcmp(p->groups[h].key, p->groups[g].key))
                        ga = (int)h;
            int ka = find_run(p, ga, (int)si), kb = find_run(p, (int)g, (int)si);
            if (ka < 0 || kb < 0 || !an->runs[ka].have || !an->runs[kb].have)
                continue;
            struct sp_compare *c = &an->compares[an->n_compares++];
            c->group_a = ga;
            c->group_b = (int)g;
            c->seed_index = (int)si;
            compare_runs(&an->runs[ka], &an->runs[kb], c);
            if (c->ok && p->groups[g].variant == SP_SCALED) {
                an->max_dev_ds = fmax(an->max_dev_ds, fmax(c->max_intruder_ds, c->max_median_ds));
                an->min_horizon_roundoff = fmin(an->min_horizon_roundoff, c->horizon_roundoff);
                an->min_horizon_visible = fmin(an->min_horizon_visible, c->horizon_visible);
                for (int w = 0; w < SP_N_WINDOWS; w++)
                    an->win_max[w] = fmax(an->win_max[w], c->win_dev[w]);
            }
        }
    fit_gravity(p, an, SP_SCALED, &an->fits[0]);
    fit_gravity(p, an, SP_FIXED_K, &an->fits[1]);
    an->n_fits = 2;
    if (an->fits[0].ok)
        snprintf(an->report_command, sizeof an->report_command,
                 "regolith report itokawa eros --rise-law %.6g,%.6g --rise-law %.6g,0.5",
                 an->fits[0].rise_law_c, an->fits[0].law.beta, an->fits[0].rise_law_c_half);
    return 0;
}

void sp_analysis_free(struct sp_analysis *an)
{
    if (an->runs)
        for (size_t k = 0; k < an->n_slots; k++)
            sp_run_result_free(&an->runs[k]);
    free(an->runs);
    free(an->compares);
    an->runs = NULL;
    an->compares = NULL;
}

/* ---------------------------------------------------------------- summary.h5 ----- */

int sp_write_summary_h5(const struct sp_plan *p, const struct sp_analysis *an, const char *path,
                        struct dem_error *err)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    /* built in memory and written whole: a full disk never fails inside HDF5 */
    hid_t f = pipeline_h5_mem_create();
    if (f < 0) {
        dem_error_set(err, DEM_ERR_IO, "%s: HDF5 cannot make the table", path);
        return -1;
    }
    int bad = pipeline_h5_put_text(f, "kind", p->mode == SP_GRAVITY ? "regolith scaling gravity"
                                                        : "regolith scaling critical-speed");
    bad |= pipeline_h5_put_text(f, "command", p->command) | pipeline_h5_put_text(f, "program_version", REGOLITH_VERSION) |
           pipeline_h5_put_text(f, "bed", p->base_name) | pipeline_h5_put_attr(f, "cycles_max", p->cycles) |
           pipeline_h5_put_attr(f, "n_seeds", (double)p->n_seeds) | pipeline_h5_put_attr(f, "n_runs", (double)an->n_runs) |
           pipeline_h5_put_attr(f, "n_runs_read", (double)an->n_read);
    /* one row per run */
    size_t n = an->n_runs, r = 0;
    char (*names)[SP_NAME] = calloc(n ? n : 1, sizeof *names);
    char (*files)[SP_PATH] = calloc(n ? n : 1, sizeof *files);
    double *col = calloc((n ? n : 1) * 14, sizeof *col);
    if (!names || !files || !col) {
        free(names);
        free(files);
        free(col);
        H5Fclose(f);
        dem_error_set(err, DEM_ERR_NOMEM, "summary: out of memory");
        return -1;
    }
    for (size_t k = 0; k < p->n_jobs; k++) {
        const struct sp_job *j = &p->jobs[k];
        if (j->kind != SP_RUN)
            continue;
        const struct sp_run_result *x = &an->runs[k];
        const struct sp_group *g = &p->groups[j->group];
        snprintf(names[r], SP_NAME, "%s", j->name);
        snprintf(files[r], SP_PATH, "%s", j->out_path);
        double row[14] = {(double)j->group, (double)j->scene.seed, g->a_g, g->omega_t,
                          g->amplitude_t, g->v_osc_t, g->variant == SP_FIXED_K, x->rise_ok,
                          x->rise_ok ? (double)x->rise.verdict : NAN,
                          x->rise_ok && x->rise.rise_cycle >= 0 ? (double)x->rise.rise_cycle : NAN,
                          x->rise_ok && x->rise.verdict == SCALING_VERDICT_YES ? x->rise.rise_speed
                                                                                : NAN,
                          x->rise_ok ? x->rise.max_ratio : NAN, x->have ? x->cycles : NAN,
                          x->have ? x->wall_seconds : NAN};
        for (int c = 0; c < 14; c++)
            col[c * n + r] = row[c];
        r++;
    }
    static const char *const cols[14] = {
        "group",       "seed",       "a_g",      "omega_t",   "amplitude_t", "v_osc_t",
        "fixed_k",     "measured",       "verdict",  "rise_cycle", "rise_speed", "max_ratio",
        "cycles_run",  "wall_seconds"};
    hid_t g = H5Gcreate2(f, "runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= g < 0 || pipeline_h5_put_strings(g, "name", names[0], SP_NAME, n) ||
           pipeline_h5_put_strings(g, "run_file", files[0], SP_PATH, n) ||
           pipeline_h5_put_text(g, "units", "a_g cm s^-2, rise_speed cm/s, wall_seconds s; verdict 0 no BNE, "
                                "1 BNE, 2 undecided; fixed_k 1 = Earth's k_n and dt");
    for (int c = 0; c < 14 && !bad; c++)
        bad |= pipeline_h5_put_vec(g, cols[c], col + (size_t)c * n, n);
    if (g >= 0)
        H5Gclose(g);
    free(names);
    free(files);
    free(col);
    /* one row per point */
    size_t ng = p->n_groups;
    char (*labels)[64] = calloc(ng ? ng : 1, sizeof *labels);
    double *pc = calloc((ng ? ng : 1) * 11, sizeof *pc);
    if (labels && pc) {
        for (size_t i = 0; i < ng; i++) {
            const struct sp_point *pt = &an->points[i];
            snprintf(labels[i], 64, "%s", p->groups[i].label);
            double row[11] = {p->groups[i].a_g, p->groups[i].v_osc_t, (double)pt->n_runs,
                              (double)pt->n_read, (double)pt->n_surfaced, pt->mean, pt->se,
                              pt->floor, pt->sigma, pt->in_fit,
                              pt->have_ens ? pt->ens.rise_cycle.mean : NAN};
            for (int c = 0; c < 11; c++)
                pc[c * ng + i] = row[c];
        }
        static const char *const pcols[11] = {"a_g", "v_osc_t", "n_runs", "n_read", "n_surfaced",
                                              "rise_speed_mean", "rise_speed_se",
                                              "rise_speed_floor", "sigma", "in_fit",
                                              "rise_cycle_mean"};
        g = H5Gcreate2(f, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad |= g < 0 || pipeline_h5_put_strings(g, "label", labels[0], 64, ng);
        for (int c = 0; c < 11 && !bad; c++)
            bad |= pipeline_h5_put_vec(g, pcols[c], pc + (size_t)c * ng, ng);
        if (g >= 0)
            H5Gclose(g);
    } else {
        bad = 1;
    }
    free(labels);
    free(pc);
    for (size_t i = 0; i < an->n_fits && !bad; i++) {
        const struct sp_fit *ft = &an->fits[i];
        char name[32];
        snprintf(name, sizeof name, p->mode == SP_GRAVITY ? (i ? "/fit_beta_fixed_k" : "/fit_beta")
                                                          : "/fit_critical_speed");
        g = H5Gcreate2(f, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad |= g < 0 || pipeline_h5_put_text(g, "rule", ft->rule) || pipeline_h5_put_attr(g, "ok", ft->ok) ||
               pipeline_h5_put_attr(g, "n_points", (double)ft->n_points) || pipeline_h5_put_text(g, "error", ft->error);
        const struct scaling_line *l = p->mode == SP_GRAVITY ? &ft->law.line : &ft->crossing.line;
        if (ft->ok && p->mode == SP_GRAVITY)
            bad |= pipeline_h5_put_attr(g, "beta", ft->law.beta) | pipeline_h5_put_attr(g, "beta_se", ft->law.beta_se) |
                   pipeline_h5_put_attr(g, "beta_se_scaled", ft->law.beta_se_scaled) |
                   pipeline_h5_put_attr(g, "prefactor_cm_s", ft->law.prefactor) |
                   pipeline_h5_put_attr(g, "a_ref", ft->law.a_ref) | pipeline_h5_put_attr(g, "rise_law_c", ft->rise_law_c);
        if (ft->ok && p->mode == SP_CRITICAL)
            bad |= pipeline_h5_put_attr(g, "v_c", ft->crossing.value) | pipeline_h5_put_attr(g, "v_c_se", ft->crossing.se) |
                   pipeline_h5_put_attr(g, "v_c_se_scaled", ft->crossing.se_scaled) |
                   pipeline_h5_put_attr(g, "weak_slope", ft->crossing.weak_slope);
        if (ft->ok)
            bad |= pipeline_h5_put_attr(g, "c0", l->c0) | pipeline_h5_put_attr(g, "c1", l->c1) |
                   pipeline_h5_put_attr(g, "cov00", l->cov00) | pipeline_h5_put_attr(g, "cov01", l->cov01) |
                   pipeline_h5_put_attr(g, "cov11", l->cov11) | pipeline_h5_put_attr(g, "chisq_dof", l->chisq_dof) |
                   pipeline_h5_put_attr(g, "chisq_q", l->chisq_q);
        if (g >= 0)
            H5Gclose(g);
    }
    if (p->mode == SP_GRAVITY && !bad) {
        size_t nc = an->n_compares;
        double *cc = calloc((nc ? nc : 1) * 9, sizeof *cc);
        if (cc) {
            for (size_t i = 0; i < nc; i++) {
                const struct sp_compare *c = &an->compares[i];
                double row[9] = {c->group_a, c->group_b, (double)c->seed_index,
                                 c->ok ? c->max_intruder_ds : NAN, c->ok ? c->rms_intruder_ds : NAN,
                                 c->ok ? c->max_median_ds : NAN, c->horizon_roundoff,
                                 c->horizon_visible, c->rise_diff};
                for (int k = 0; k < 9; k++)
                    cc[k * nc + i] = row[k];
            }
            static const char *const ccols[9] = {"group_a", "group_b", "seed_index",
                                                 "max_dz_intruder_ds", "rms_dz_intruder_ds",
                                                 "max_dz_median_ds", "horizon_1e-9_ds",
                                                 "horizon_0.01_ds", "rise_cycle_b_minus_a"};
            g = H5Gcreate2(f, "comparisons", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            bad |= g < 0 || pipeline_h5_put_attr(g, "max_deviation_ds", an->max_dev_ds) ||
                   pipeline_h5_put_text(g, "what", "scaled runs against the Earth run of the same seed, fixed-k "
                                       "runs against the scaled run of the same body; heights in "
                                       "d_s against cycle");
            for (int k = 0; k < 9 && !bad; k++)
                bad |= pipeline_h5_put_vec(g, ccols[k], cc + (size_t)k * nc, nc);
            if (g >= 0)
                H5Gclose(g);
        } else {
            bad = 1;
        }
        free(cc);
        if (an->report_command[0])
            bad |= pipeline_h5_put_text(f, "report_command", an->report_command);
    }
    size_t n_image = 0;
    void *image = pipeline_h5_mem_image(f, &n_image); /* closes f */
    if (bad || !image) {
        free(image);
        dem_error_set(err, DEM_ERR_IO, "%s: HDF5 could not build the summary (out of memory?)",
                      path);
        return -1;
    }
    int rc = pipeline_write_tmp(path, image, n_image, err);
    free(image);
    if (!rc)
        rc = pipeline_tmp_rename(path, err);
    return rc;
}
