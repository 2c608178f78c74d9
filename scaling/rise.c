/* SPDX-License-Identifier: MIT
 * A rise as the scaling library takes it (struct scaling_rise: the verdict in words), and the
 * stroboscopic sampling of a series for the plots (scaling_series_strobe: once per drive cycle k
 * at the phase φ, c_k = k + φ/2π, interpolated by series.c's reader).
 *
 * Detection is not here: whether and when the intruder surfaced is core's rise detector's
 * (core/sim/include/dem_rise.h, M14's first crossing at the test phase), the one the online
 * stop uses; the pipelines pass its numbers in a struct scaling_rise (scaling/ must not depend
 * on core/sim). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "scaling_internal.h"

#define TWO_PI 6.283185307179586476925286766559

void scaling_rise_options_init(struct scaling_rise_options *options)
{
    options->sample_phase = 0.0;
    options->max_gap = SCALING_MAX_GAP_DEFAULT;
    options->first_cycle = 1;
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
    if (o->first_cycle < 1)
        return scaling_fail_(err, SCALING_ERR_INVALID, "first_cycle must be >= 1, got %ld",
                             o->first_cycle);
    if (o->surface_rule != SCALING_SURFACE_MEDIAN && o->surface_rule != SCALING_SURFACE_LOCAL)
        return scaling_fail_(err, SCALING_ERR_INVALID, "surface_rule must be MEDIAN or LOCAL, got %d",
                             (int)o->surface_rule);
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
    const char *test = r->surface_rule == SCALING_SURFACE_LOCAL ? "z_l > h_loc (local surface)"
                                                                 : "z_l > 2*median(z_s)";
    const char *ratio = r->surface_rule == SCALING_SURFACE_LOCAL ? "z_l/h_loc" : "z_l/(2 median z_s)";
    char *t = r->verdict_text;
    size_t cap = sizeof r->verdict_text;
    switch (r->verdict) {
    case SCALING_VERDICT_YES:
        snprintf(t, cap,
                 "BNE: %s first at cycle %.6g (tested at phase %.3g rad, cycles %ld-%ld); rise "
                 "time %.4g s, rise speed %.4g cm/s",
                 test, r->rise_cycle, r->sample_phase, r->first_sampled, r->last_sampled,
                 r->rise_time, r->rise_speed);
        break;
    case SCALING_VERDICT_UNDECIDED:
        snprintf(t, cap,
                 "undecided: %s at the last cycle(s) from %ld, fewer than the %u required "
                 "(tested at phase %.3g rad, cycles %ld-%ld)",
                 test, r->pending_from, r->n_persist, r->sample_phase, r->first_sampled,
                 r->last_sampled);
        break;
    case SCALING_VERDICT_NO:
        snprintf(t, cap,
                 "no BNE: %s never held (tested at phase %.3g rad, cycles %ld-%ld; max %s = "
                 "%.3g)",
                 test, r->sample_phase, r->first_sampled, r->last_sampled, ratio, r->max_ratio);
        break;
    }
}
