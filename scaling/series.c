/* SPDX-License-Identifier: MIT
 * A run's time series: validation, the stroboscopic reader (used by rise.c, which owns the rise
 * options and scaling_series_strobe), and the comparison of two runs (scaling_series_compare).
 * This file needs nothing of rise.c: the dependency is one-way, rise.c -> series.c.
 *
 *   sampling      c_k = k + φ/2π (k = first_cycle, first_cycle + 1, ...; φ the sample phase);
 *                 f(c_k) = f_j + u (f_{j+1} - f_j), u = (c_k - c_j)/(c_{j+1} - c_j), for the two
 *                 samples j, j+1 around c_k, refused if c_{j+1} - c_j > max_gap; a sample within
 *                 1e-9 cycles of c_k is used as it is
 *   consistency   |(c_i - c_0) - ω (t_i - t_0)/2π| <= 1e-6 max(1, ω (t_i - t_0)/2π)
 *   comparison    Δ_i = |f_a(c_i) - f_b(c_i)| at every sample i of run a inside run b's cycles,
 *                 f_b interpolated as above; max and rms of Δ over those samples. At fixed
 *                 (ω̃, Ã) and d_s the trajectories against cycle coincide in every gravity
 *                 (M14 §3.5), so Δ measures how far a run departs from that scaling. */
#include <math.h>
#include <stdio.h>

#include "scaling_internal.h"

#define TWO_PI 6.283185307179586476925286766559
#define CYCLE_EPS SCALING_CYCLE_EPS /* [cycles] a sample this close to c_k is used as it is */
#define CYCLE_RTOL 1e-6 /* [cycles per cycle] allowed drift between cycle and ω t/2π */

enum scaling_status scaling_series_check_(const struct scaling_series *s, struct dem_error *err)
{
    if (!s)
        return scaling_fail_(err, SCALING_ERR_NULL, "series is NULL");
    if (!s->time || !s->cycle || !s->intruder_z || !s->median_small_z)
        return scaling_fail_(err, SCALING_ERR_NULL,
                             "series: time, cycle, intruder_z and median_small_z must not be NULL");
    if (s->n < 2)
        return scaling_fail_(err, SCALING_ERR_SERIES, "series: n = %zu, need at least 2 samples",
                             s->n);
    if (!isfinite(s->omega) || s->omega <= 0)
        return scaling_fail_(err, SCALING_ERR_SERIES,
                             "series: omega must be finite and > 0, got %g", s->omega);
    for (size_t i = 0; i < s->n; i++) {
        if (!isfinite(s->time[i]) || !isfinite(s->cycle[i]) || !isfinite(s->intruder_z[i]) ||
            !isfinite(s->median_small_z[i]))
            return scaling_fail_(err, SCALING_ERR_SERIES, "series: sample %zu is not finite", i);
        if (s->median_small_z[i] <= 0)
            return scaling_fail_(err, SCALING_ERR_SERIES,
                                 "series: median_small_z[%zu] must be > 0 cm, got %g", i,
                                 s->median_small_z[i]);
        if (i == 0)
            continue;
        if (!(s->time[i] > s->time[i - 1]))
            return scaling_fail_(err, SCALING_ERR_SERIES,
                                 "series: time must increase strictly, time[%zu] = %g after %g", i,
                                 s->time[i], s->time[i - 1]);
        if (!(s->cycle[i] > s->cycle[i - 1]))
            return scaling_fail_(err, SCALING_ERR_SERIES,
                                 "series: cycle must increase strictly (a continuous count "
                                 "omega t/2pi, not an integer index), cycle[%zu] = %g after %g",
                                 i, s->cycle[i], s->cycle[i - 1]);
        double expect = s->omega * (s->time[i] - s->time[0]) / TWO_PI;
        double got = s->cycle[i] - s->cycle[0];
        if (fabs(got - expect) > CYCLE_RTOL * fmax(1.0, fabs(expect)))
            return scaling_fail_(err, SCALING_ERR_SERIES,
                                 "series: cycle[%zu] - cycle[0] = %.9g but omega (time[%zu] - "
                                 "time[0]) / 2pi = %.9g",
                                 i, got, i, expect);
    }
    return SCALING_OK;
}

enum scaling_status scaling_strobe_init_(struct scaling_strobe_ *st, const struct scaling_series *s,
                                         double sample_phase, double max_gap, long first_cycle,
                                         struct dem_error *err)
{
    st->s = s;
    st->phase_frac = sample_phase / TWO_PI;
    st->max_gap = max_gap;
    st->j = 0;
    double lo = ceil(s->cycle[0] - st->phase_frac - CYCLE_EPS);
    double hi = floor(s->cycle[s->n - 1] - st->phase_frac + CYCLE_EPS);
    if (hi > 1e15 || lo < -1e15)
        return scaling_fail_(err, SCALING_ERR_SERIES, "series: cycle values out of range");
    st->k_lo = (long)lo > first_cycle ? (long)lo : first_cycle;
    st->k_hi = (long)hi;
    if (st->k_hi < st->k_lo)
        return scaling_fail_(err, SCALING_ERR_RANGE,
                             "series covers cycles %.6g to %.6g: no cycle k >= %ld at phase %g rad",
                             s->cycle[0], s->cycle[s->n - 1], first_cycle, sample_phase);
    return SCALING_OK;
}

/* z_l and z̄_s at c_k = k + φ/2π; k must not decrease between calls. */
enum scaling_status scaling_strobe_at_(struct scaling_strobe_ *st, long k, double *zl, double *zs,
                                       struct dem_error *err)
{
    const struct scaling_series *s = st->s;
    double c = (double)k + st->phase_frac;
    while (st->j + 2 < s->n && s->cycle[st->j + 1] <= c)
        st->j++;
    size_t j = st->j;
    if (fabs(s->cycle[j] - c) <= CYCLE_EPS || fabs(s->cycle[j + 1] - c) <= CYCLE_EPS) {
        size_t i = fabs(s->cycle[j] - c) <= CYCLE_EPS ? j : j + 1;
        *zl = s->intruder_z[i];
        *zs = s->median_small_z[i];
        return SCALING_OK;
    }
    double gap = s->cycle[j + 1] - s->cycle[j];
    if (gap > st->max_gap)
        return scaling_fail_(err, SCALING_ERR_SAMPLING,
                             "cycle %ld at phase %g rad falls between samples %.6g cycles apart "
                             "(max_gap %g): sample the run more often or at this phase",
                             k, st->phase_frac * TWO_PI, gap, st->max_gap);
    double u = (c - s->cycle[j]) / gap;
    *zl = s->intruder_z[j] + u * (s->intruder_z[j + 1] - s->intruder_z[j]);
    *zs = s->median_small_z[j] + u * (s->median_small_z[j + 1] - s->median_small_z[j]);
    return SCALING_OK;
}

enum scaling_status scaling_series_compare(const struct scaling_series *a,
                                           const struct scaling_series *b, double max_gap,
                                           struct scaling_comparison *comparison,
                                           struct dem_error *err)
{
    enum scaling_status rc;
    if (!comparison)
        return scaling_fail_(err, SCALING_ERR_NULL, "compare: comparison is NULL");
    if ((rc = scaling_series_check_(a, err)) || (rc = scaling_series_check_(b, err)))
        return rc;
    if (!isfinite(max_gap) || !(max_gap > 0))
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "compare: max_gap must be finite and > 0, "
                             "got %g",
                             max_gap);
    struct scaling_comparison c = {0, NAN, NAN, 0, NAN, 0, 0, 0};
    double s2_l = 0, s2_s = 0;
    size_t j = 0;
    const double b_lo = b->cycle[0], b_hi = b->cycle[b->n - 1];
    for (size_t i = 0; i < a->n; i++) {
        double x = a->cycle[i];
        if (x < b_lo - CYCLE_EPS || x > b_hi + CYCLE_EPS)
            continue;
        while (j + 2 < b->n && b->cycle[j + 1] <= x)
            j++;
        double zl, zs;
        if (fabs(b->cycle[j] - x) <= CYCLE_EPS || fabs(b->cycle[j + 1] - x) <= CYCLE_EPS) {
            size_t k = fabs(b->cycle[j] - x) <= CYCLE_EPS ? j : j + 1;
            zl = b->intruder_z[k];
            zs = b->median_small_z[k];
        } else {
            double gap = b->cycle[j + 1] - b->cycle[j];
            if (gap > max_gap)
                return scaling_fail_(err, SCALING_ERR_SAMPLING,
                                     "compare: cycle %.6g of run a falls between samples of run b "
                                     "%.6g cycles apart (max_gap %g)",
                                     x, gap, max_gap);
            double u = (x - b->cycle[j]) / gap;
            zl = b->intruder_z[j] + u * (b->intruder_z[j + 1] - b->intruder_z[j]);
            zs = b->median_small_z[j] + u * (b->median_small_z[j + 1] - b->median_small_z[j]);
        }
        double dl = a->intruder_z[i] - zl, ds = a->median_small_z[i] - zs;
        if (c.n == 0)
            c.first_cycle = x;
        c.last_cycle = x;
        c.n++;
        s2_l += dl * dl;
        s2_s += ds * ds;
        if (fabs(dl) > c.max_dz_intruder || c.n == 1) {
            c.max_dz_intruder = fabs(dl);
            c.cycle_at_max_intruder = x;
        }
        c.max_dz_median = fmax(c.max_dz_median, fabs(ds));
    }
    if (c.n == 0)
        return scaling_fail_(err, SCALING_ERR_RANGE,
                             "compare: run a covers cycles %.6g to %.6g, run b %.6g to %.6g: no "
                             "overlap",
                             a->cycle[0], a->cycle[a->n - 1], b_lo, b_hi);
    c.rms_dz_intruder = sqrt(s2_l / (double)c.n);
    c.rms_dz_median = sqrt(s2_s / (double)c.n);
    *comparison = c;
    return scaling_ok_(err);
}
