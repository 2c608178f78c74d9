/* SPDX-License-Identifier: MIT
 * The rise detector (dem_rise.h says what it measures and how): a state machine over
 * observation samples, shared by the online stop (run.c) and the tables (rise_runfile.c). */
#include <math.h>
#include <string.h>

#include "sim_internal.h"
#include "dem_rise.h"

void dem_rise_config_of_scene(const struct dem_scene *s, struct dem_rise_config *c)
{
    memset(c, 0, sizeof *c);
    for (int j = 0; j < DEM_N_TEST_PHASES; j++) {
        double phi = s->stop.test_phase + j * 0.5 * M_PI;
        double t = fmod(phi - s->shaking.phase, 2 * M_PI); /* the first omega t > 0 there */
        if (t <= 0)
            t += 2 * M_PI;
        c->first_test[j] = t / (2 * M_PI);
    }
    c->local = s->stop.surface_rule == DEM_SURFACE_LOCAL;
    c->persist = s->stop.persist ? (unsigned)s->stop.persist : 1;
    c->max_gap = DEM_RISE_MAX_GAP;
}

void dem_rise_init(struct dem_rise *d, const struct dem_rise_config *c)
{
    memset(d, 0, sizeof *d);
    d->c = *c;
    if (!d->c.persist)
        d->c.persist = 1;
    for (int j = 0; j < DEM_N_TEST_PHASES; j++) {
        d->next[j] = c->first_test[j];
        d->r.rise_cycle_phase[j] = NAN;
    }
    struct dem_rise_result *r = &d->r;
    r->rise_cycle = r->rise_time = r->rise_speed = r->threshold_at_rise = NAN;
    r->rise_cycle_persist = r->rise_cycle_median = NAN;
    r->frac_above_after = r->frac_at_surface = r->max_ratio = r->final_ratio = NAN;
    r->t_end = r->cycle_end = NAN;
}

struct dem_rise_sample dem_rise_sample_of(const struct dem_observation *o)
{
    return (struct dem_rise_sample){.time = o->time, .cycle = o->cycle,
                                    .intruder_z = o->intruder_z,
                                    .median_small_z = o->median_small_z,
                                    .local_surface_z = o->local_surface_z};
}

/* The median of the last DEM_RISE_MEDIAN_WINDOW ratios (NAN ones make it NAN). */
static double ring_median(const struct dem_rise *d)
{
    double a[DEM_RISE_MEDIAN_WINDOW];
    for (int i = 0; i < DEM_RISE_MEDIAN_WINDOW; i++) {
        if (isnan(d->ring[i]))
            return NAN;
        a[i] = d->ring[i];
    }
    return dem_median(a, DEM_RISE_MEDIAN_WINDOW);
}

/* The phase-0 test's own measures: the headline, persistence, the fractions, the ratios. */
static void phase0_test(struct dem_rise *d, const struct dem_rise_sample *s, int held, double thr,
                        double ratio)
{
    struct dem_rise_result *r = &d->r;
    r->n_tests++;
    d->n_above += (size_t)held;
    if (held && isnan(r->rise_cycle)) {
        r->rise_cycle = s->cycle;
        r->rise_time = s->time;
        r->threshold_at_rise = thr;
        r->rise_speed = thr / s->time;
    }
    if (!isnan(r->rise_cycle)) {
        d->n_after++;
        d->n_above_after += (size_t)held;
        r->frac_above_after = (double)d->n_above_after / (double)d->n_after;
    }
    r->frac_at_surface = (double)d->n_above / r->n_tests;
    if (held) {
        if (!d->streak++)
            d->streak_start = s->cycle;
        if (isnan(r->rise_cycle_persist) && d->streak >= d->c.persist)
            r->rise_cycle_persist = d->streak_start;
    } else {
        d->streak = 0;
    }
    if (!isnan(ratio) && (isnan(r->max_ratio) || ratio > r->max_ratio))
        r->max_ratio = ratio;
    r->final_ratio = ratio;
    if (isnan(r->rise_cycle_median) && d->n_ring >= DEM_RISE_MEDIAN_WINDOW &&
        ring_median(d) > 1.0)
        r->rise_cycle_median = s->cycle;
}

/* Test (j, the cycle d->next[j]) on sample s, which is at or after it. */
static void test_at(struct dem_rise *d, int j, const struct dem_rise_sample *s)
{
    double thr = d->c.local ? s->local_surface_z : 2.0 * s->median_small_z;
    int held = s->intruder_z > thr; /* false when either is NAN */
    double ratio = s->intruder_z / thr;
    d->ring[d->n_ring++ % DEM_RISE_MEDIAN_WINDOW] = ratio;
    if (held && isnan(d->r.rise_cycle_phase[j]))
        d->r.rise_cycle_phase[j] = s->cycle;
    if (j == 0)
        phase0_test(d, s, held, thr, ratio);
}

void dem_rise_feed(struct dem_rise *d, const struct dem_rise_sample *s)
{
    d->r.t_end = s->time;
    d->r.cycle_end = s->cycle;
    /* the tests due at this sample, in the order of their phases' cycles */
    for (;;) {
        int j = -1;
        for (int q = 0; q < DEM_N_TEST_PHASES; q++)
            if (s->cycle >= d->next[q] - DEM_RISE_CYCLE_EPS && (j < 0 || d->next[q] < d->next[j]))
                j = q;
        if (j < 0)
            break;
        if (s->cycle - d->next[j] <= d->c.max_gap) {
            test_at(d, j, s);
        } else {
            d->r.n_sparse++;
            if (j == 0)
                d->streak = 0;
        }
        d->k[j] += 1.0;
        d->next[j] = d->c.first_test[j] + d->k[j];
    }
    d->r.rise_cycle_phase[0] = d->r.rise_cycle;
}

void dem_rise_get(const struct dem_rise *d, struct dem_rise_result *out)
{
    *out = d->r;
}

int dem_rise_settled(const struct dem_rise *d)
{
    double rise = d->c.persist > 1 ? d->r.rise_cycle_persist : d->r.rise_cycle;
    if (isnan(rise))
        return 0;
    int all = 1;
    for (int j = 1; j < DEM_N_TEST_PHASES; j++)
        all &= !isnan(d->r.rise_cycle_phase[j]);
    return all || d->r.cycle_end >= rise + 1.0;
}

double dem_rise_mean_last_half(const double *t, const double *z, size_t n)
{
    if (!n)
        return NAN;
    double half = t[n - 1] / 2, sum = 0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (t[i] >= half && !isnan(z[i])) {
            sum += z[i];
            m++;
        }
    return m ? sum / (double)m : NAN;
}

void dem_rise_to_summary(const struct dem_rise_result *r, double z_l_mean_last_half,
                         struct dem_run_summary *s)
{
    s->rise_cycle = r->rise_cycle;
    for (int j = 0; j < DEM_N_TEST_PHASES; j++)
        s->rise_cycle_phase[j] = r->rise_cycle_phase[j];
    s->rise_time = r->rise_time;
    s->rise_speed = r->rise_speed;
    s->threshold_at_rise = r->threshold_at_rise;
    s->rise_cycle_persist = r->rise_cycle_persist;
    s->rise_cycle_median = r->rise_cycle_median;
    s->frac_above_after = r->frac_above_after;
    s->frac_at_surface = r->frac_at_surface;
    s->max_ratio = r->max_ratio;
    s->final_ratio = r->final_ratio;
    s->n_tests = r->n_tests;
    s->n_sparse = r->n_sparse;
    s->t_end = r->t_end;
    s->z_l_mean_last_half = z_l_mean_last_half;
}

void dem_rise_from_summary(const struct dem_run_summary *s, struct dem_rise_result *r,
                           double *z_l_mean_last_half)
{
    memset(r, 0, sizeof *r);
    r->rise_cycle = s->rise_cycle;
    for (int j = 0; j < DEM_N_TEST_PHASES; j++)
        r->rise_cycle_phase[j] = s->rise_cycle_phase[j];
    r->rise_time = s->rise_time;
    r->rise_speed = s->rise_speed;
    r->threshold_at_rise = s->threshold_at_rise;
    r->rise_cycle_persist = s->rise_cycle_persist;
    r->rise_cycle_median = s->rise_cycle_median;
    r->frac_above_after = s->frac_above_after;
    r->frac_at_surface = s->frac_at_surface;
    r->max_ratio = s->max_ratio;
    r->final_ratio = s->final_ratio;
    r->n_tests = s->n_tests;
    r->n_sparse = s->n_sparse;
    r->t_end = s->t_end;
    r->cycle_end = s->cycles;
    *z_l_mean_last_half = s->z_l_mean_last_half;
}
