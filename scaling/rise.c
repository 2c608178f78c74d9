/* SPDX-License-Identifier: MIT
 * Rise detection in one run's time series (M14 §3.1, §3.3; physics.md §8; paper_setup.csv D5, D6).
 *
 * The options (defaults, validation) and the stroboscopic sampling of a series by them
 * (scaling_series_strobe) live here; series.c's reader does the sampling and knows nothing of
 * this file (one-way: rise.c -> series.c).
 *
 * The series is sampled stroboscopically (series.c): once per drive cycle k at the fixed phase φ,
 * i.e. at the continuous cycle count c_k = k + φ/2π. On these samples:
 *   surface arrival at cycle k     z_l(c_k) > 2 z̄_s(c_k)                      (D5)
 *   rise cycle k_rise              first k starting n_persist consecutive arrivals
 *   rise time                      T = k_rise · 2π/ω                          (D6)
 *   rise speed                     v = 2 z̄_s(c_{k_rise}) / T                   (D6)
 *   final height                   z_l(c_{k_final}) and z_l / (2 z̄_s) there (F1: after 150 cycles)
 * The verdict rule is the one documented at enum scaling_verdict in scaling.h.
 * With surface_rule = SCALING_SURFACE_LOCAL the test is z_l(c_k) > h_loc(c_k), the series'
 * local free-surface height sampled the same way, and h_loc replaces 2 z̄_s in the rise speed
 * and the ratios (a curved floor, where 2 z̄_s is not the surface: enum scaling_surface_rule).
 * Persistence: first_crossing is the first k whose test holds, rise_cycle the first k that
 * starts n_persist consecutive ones; both are reported. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "scaling_internal.h"

#define TWO_PI 6.283185307179586476925286766559

void scaling_rise_options_init(struct scaling_rise_options *options)
{
    options->sample_phase = 0.0;
    options->max_gap = SCALING_MAX_GAP_DEFAULT;
    options->n_persist = 1;
    options->first_cycle = 1;
    options->final_cycle = 150;
    options->surface_rule = SCALING_SURFACE_MEDIAN;
}

enum scaling_status scaling_rise_options_check_(const struct scaling_rise_options *o,
                                                struct dem_error *err)
{
    if (!isfinite(o->sample_phase) || o->sample_phase < 0 || o->sample_phase >= TWO_PI)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "sample_phase must be in [0, 2pi) rad, got %g", o->sample_phase);
    if (!isfinite(o->max_gap) || o->max_gap <= 0)
        return scaling_fail_(err, SCALING_ERR_INVALID, "max_gap must be finite and > 0, got %g",
                             o->max_gap);
    if (o->n_persist < 1)
        return scaling_fail_(err, SCALING_ERR_INVALID, "n_persist must be >= 1, got %u",
                             o->n_persist);
    if (o->first_cycle < 1)
        return scaling_fail_(err, SCALING_ERR_INVALID, "first_cycle must be >= 1, got %ld",
                             o->first_cycle);
    if (o->surface_rule != SCALING_SURFACE_MEDIAN && o->surface_rule != SCALING_SURFACE_LOCAL)
        return scaling_fail_(err, SCALING_ERR_INVALID, "surface_rule must be MEDIAN or LOCAL, got %d",
                             (int)o->surface_rule);
    if (o->final_cycle < 0)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "final_cycle must be >= 0 (0 = last sampled), got %ld",
                             o->final_cycle);
    return SCALING_OK;
}

/* The reader over the series at the options' phase and cycles: series first, then options
 * checked (in that order, so the first problem reported is the same whatever the caller). */
static enum scaling_status open_strobe(struct scaling_strobe_ *st, const struct scaling_series *s,
                                       const struct scaling_rise_options *o, struct dem_error *err)
{
    enum scaling_status rc = scaling_series_check_(s, err);
    if (rc)
        return rc;
    if ((rc = scaling_rise_options_check_(o, err)))
        return rc;
    return scaling_strobe_init_(st, s, o->sample_phase, o->max_gap, o->first_cycle, err);
}

enum scaling_status scaling_series_strobe(const struct scaling_series *series,
                                          const struct scaling_rise_options *options, size_t cap,
                                          double *cycle_out, double *intruder_z_out,
                                          double *median_small_z_out, size_t *n_out,
                                          struct dem_error *err)
{
    struct scaling_rise_options def;
    struct scaling_strobe_ st;
    if (!options) {
        scaling_rise_options_init(&def);
        options = &def;
    }
    if (!n_out || (cap > 0 && (!cycle_out || !intruder_z_out)))
        return scaling_fail_(err, SCALING_ERR_NULL, "strobe: output arrays must not be NULL");
    *n_out = 0;
    enum scaling_status rc = open_strobe(&st, series, options, err);
    if (rc)
        return rc;
    for (long k = st.k_lo; k <= st.k_hi && *n_out < cap; k++) {
        double zl, zs;
        if ((rc = scaling_strobe_at_(&st, k, &zl, &zs, err)))
            return rc;
        cycle_out[*n_out] = (double)k;
        intruder_z_out[*n_out] = zl;
        if (median_small_z_out)
            median_small_z_out[*n_out] = zs;
        (*n_out)++;
    }
    return scaling_ok_(err);
}

const char *scaling_verdict_str(enum scaling_verdict verdict)
{
    switch (verdict) {
    case SCALING_VERDICT_YES:
        return "BNE";
    case SCALING_VERDICT_NO:
        return "no BNE";
    case SCALING_VERDICT_UNDECIDED:
        return "undecided";
    }
    return "unknown verdict";
}

void scaling_rise_describe(struct scaling_rise *r)
{
    long pending_start = r->pending_from;
    const char *test = r->surface_rule == SCALING_SURFACE_LOCAL ? "z_l > h_loc (local surface)"
                                                                 : "z_l > 2*median(z_s)";
    const char *ratio = r->surface_rule == SCALING_SURFACE_LOCAL ? "z_l/h_loc" : "z_l/(2 median z_s)";
    char *t = r->verdict_text;
    size_t cap = sizeof r->verdict_text;
    switch (r->verdict) {
    case SCALING_VERDICT_YES:
        snprintf(t, cap,
                 "BNE: %s from cycle %.6g for %u consecutive cycle(s) (sampled at "
                 "phase %.3g rad, cycles %ld-%ld); rise time %.4g s, rise speed %.4g cm/s",
                 test, r->rise_cycle, r->n_persist, r->sample_phase, r->first_sampled, r->last_sampled,
                 r->rise_time, r->rise_speed);
        break;
    case SCALING_VERDICT_UNDECIDED:
        snprintf(t, cap,
                 "undecided: %s at the last cycle(s) from %ld, fewer than the %u "
                 "required (sampled at phase %.3g rad, cycles %ld-%ld)",
                 test, pending_start, r->n_persist, r->sample_phase, r->first_sampled, r->last_sampled);
        break;
    case SCALING_VERDICT_NO:
        snprintf(t, cap,
                 "no BNE: %s never held for %u consecutive cycle(s) (sampled at "
                 "phase %.3g rad, cycles %ld-%ld; %zu fall-back(s); max %s = %.3g)",
                 test, r->n_persist, r->sample_phase, r->first_sampled, r->last_sampled,
                 r->n_fallbacks, ratio, r->max_ratio);
        break;
    }
}

enum scaling_status scaling_rise_measure(const struct scaling_series *series,
                                         const struct scaling_rise_options *options,
                                         struct scaling_rise *rise, struct dem_error *err)
{
    struct scaling_rise_options def;
    struct scaling_strobe_ st;
    if (!options) {
        scaling_rise_options_init(&def);
        options = &def;
    }
    if (!rise)
        return scaling_fail_(err, SCALING_ERR_NULL, "rise is NULL");
    memset(rise, 0, sizeof *rise);
    rise->first_crossing = rise->rise_cycle = rise->final_cycle = rise->pending_from = -1;
    enum scaling_status rc = open_strobe(&st, series, options, err);
    if (rc)
        return rc;
    /* the local rule reads h_loc with a second reader over the same cycles */
    const int local = options->surface_rule == SCALING_SURFACE_LOCAL;
    struct scaling_series hs;
    struct scaling_strobe_ sth;
    if (local) {
        if (!series->surface_z)
            return scaling_fail_(err, SCALING_ERR_NULL,
                                 "series: surface_z must not be NULL with the local surface rule");
        for (size_t i = 0; i < series->n; i++)
            if (!isfinite(series->surface_z[i]))
                return scaling_fail_(err, SCALING_ERR_SERIES,
                                     "series: surface_z[%zu] is not finite", i);
        hs = *series;
        hs.median_small_z = series->surface_z;
        if ((rc = scaling_strobe_init_(&sth, &hs, options->sample_phase, options->max_gap,
                                       options->first_cycle, err)))
            return rc;
    }
    rise->surface_rule = options->surface_rule;

    long final = options->final_cycle == 0 ? st.k_hi : options->final_cycle;
    long run_start = -1;
    unsigned long run_len = 0;
    double run_zl = 0, run_zs = 0, run_thr = 0;
    rise->sample_phase = options->sample_phase;
    rise->n_persist = options->n_persist;
    rise->first_sampled = st.k_lo;
    rise->last_sampled = st.k_hi;
    rise->max_ratio = -INFINITY;
    for (long k = st.k_lo; k <= st.k_hi; k++) {
        double zl, zs, zl_h, thr;
        if ((rc = scaling_strobe_at_(&st, k, &zl, &zs, err)))
            return rc;
        thr = 2.0 * zs;
        if (local && (rc = scaling_strobe_at_(&sth, k, &zl_h, &thr, err)))
            return rc;
        double ratio = zl / thr;
        if (ratio > rise->max_ratio)
            rise->max_ratio = ratio;
        if (k == final) {
            rise->has_final = 1;
            rise->final_cycle = k;
            rise->final_intruder_z = zl;
            rise->final_median_small_z = zs;
            rise->final_ratio = ratio;
            rise->final_threshold = thr;
        }
        if (zl > thr) {
            if (run_len == 0) {
                run_start = k;
                run_zl = zl;
                run_zs = zs;
                run_thr = thr;
                if (rise->first_crossing < 0)
                    rise->first_crossing = k;
            }
            run_len++;
            if (rise->rise_cycle < 0 && run_len >= options->n_persist) {
                rise->rise_cycle = (double)run_start;
                rise->intruder_z_at_rise = run_zl;
                rise->median_small_z_at_rise = run_zs;
                rise->threshold_at_rise = run_thr;
            }
        } else {
            if (run_len > 0 && rise->rise_cycle < 0)
                rise->n_fallbacks++;
            run_len = 0;
        }
    }

    if (rise->rise_cycle >= 0) {
        rise->verdict = SCALING_VERDICT_YES;
        rise->rise_time = (double)rise->rise_cycle * TWO_PI / series->omega;
        rise->rise_speed = rise->threshold_at_rise / rise->rise_time;
    } else if (run_len > 0) {
        rise->verdict = SCALING_VERDICT_UNDECIDED;
        rise->pending_from = run_start;
    } else {
        rise->verdict = SCALING_VERDICT_NO;
    }
    scaling_rise_describe(rise);
    return scaling_ok_(err);
}
