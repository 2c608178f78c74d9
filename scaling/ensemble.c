/* SPDX-License-Identifier: MIT
 * Statistics over seeds (M14 §3.1 reports the mean and standard deviation of the rise cycle over
 * 10 realisations: 92.0 ± 6.7; paper_setup.csv R1, R2).
 *   mean  x̄ = Σ x_i / n
 *   sd    s = sqrt(Σ (x_i - x̄)² / (n - 1))
 *   se    s / sqrt(n)
 * Runs that did not surface are counted, kept out of the rise statistics (their rise time is not
 * known) and enter a censored lower bound on the mean rise cycle at the run's length in cycles
 * (cycles_run; last_sampled + 1 where it is not known), as `sweep plot` enters them. */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_statistics_double.h>

#include "scaling_internal.h"

void scaling_point_stats(const double *x, size_t n, struct scaling_stats *st)
{
    st->n = n;
    st->mean = st->sd = st->se = st->min = st->max = NAN;
    if (n == 0)
        return;
    st->mean = gsl_stats_mean(x, 1, n);
    gsl_stats_minmax(&st->min, &st->max, x, 1, n);
    if (n >= 2) {
        st->sd = gsl_stats_sd_m(x, 1, n, st->mean);
        st->se = st->sd / sqrt((double)n);
    }
}

enum scaling_status scaling_stats_compute(const double *x, size_t n, struct scaling_stats *stats,
                                          struct dem_error *err)
{
    if (!x || !stats)
        return scaling_fail_(err, SCALING_ERR_NULL, "stats: x and stats must not be NULL");
    if (n < 2)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW,
                             "stats: n = %zu, need at least 2 values for a standard deviation", n);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return scaling_fail_(err, SCALING_ERR_INVALID, "stats: x[%zu] = %g is not finite", i,
                                 x[i]);
    scaling_point_stats(x, n, stats);
    return scaling_ok_(err);
}

enum scaling_status scaling_ensemble_compute(const struct scaling_rise *runs, size_t n_runs,
                                             struct scaling_ensemble *ensemble,
                                             struct dem_error *err)
{
    if (!runs || !ensemble)
        return scaling_fail_(err, SCALING_ERR_NULL, "ensemble: runs and ensemble must not be NULL");
    if (n_runs < 1)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW, "ensemble: n_runs = 0");
    for (size_t i = 0; i < n_runs; i++) {
        const struct scaling_rise *r = &runs[i];
        if (r->verdict != SCALING_VERDICT_YES && r->verdict != SCALING_VERDICT_NO &&
            r->verdict != SCALING_VERDICT_UNDECIDED)
            return scaling_fail_(err, SCALING_ERR_INVALID, "ensemble: runs[%zu] has no verdict", i);
        if (r->verdict == SCALING_VERDICT_YES && (!(r->rise_cycle > 0) || !isfinite(r->rise_time) ||
                                                  !(r->rise_time > 0) || !isfinite(r->rise_speed)))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "ensemble: runs[%zu] surfaced but its rise cycle, time or speed "
                                 "is invalid (was it filled from the rise detector, sp_rise_of_detector?)",
                                 i);
    }

    double *cyc = malloc(5 * n_runs * sizeof *cyc);
    if (!cyc)
        return scaling_fail_(err, SCALING_ERR_NOMEM, "ensemble: %zu runs", n_runs);
    double *tim = cyc + n_runs, *spd = tim + n_runs, *fin = spd + n_runs, *cens = fin + n_runs;
    size_t n_yes = 0, n_fin = 0;
    double lower_sum = 0;
    ensemble->n_runs = n_runs;
    ensemble->n_no = ensemble->n_undecided = 0;
    for (size_t i = 0; i < n_runs; i++) {
        const struct scaling_rise *r = &runs[i];
        if (r->verdict == SCALING_VERDICT_YES) {
            cyc[n_yes] = (double)r->rise_cycle;
            tim[n_yes] = r->rise_time;
            spd[n_yes] = r->rise_speed;
            n_yes++;
            lower_sum += (double)r->rise_cycle;
            cens[i] = (double)r->rise_cycle;
        } else {
            if (r->verdict == SCALING_VERDICT_NO)
                ensemble->n_no++;
            else
                ensemble->n_undecided++;
            double at = r->cycles_run > 0 ? r->cycles_run : (double)r->last_sampled + 1.0;
            lower_sum += at;
            cens[i] = at;
        }
        if (r->has_final)
            fin[n_fin++] = r->final_ratio;
    }
    ensemble->n_surfaced = n_yes;
    ensemble->fraction_surfaced = (double)n_yes / (double)n_runs;
    scaling_point_stats(cyc, n_yes, &ensemble->rise_cycle);
    scaling_point_stats(tim, n_yes, &ensemble->rise_time);
    scaling_point_stats(spd, n_yes, &ensemble->rise_speed);
    scaling_point_stats(fin, n_fin, &ensemble->final_ratio);
    ensemble->rise_cycle_lower = lower_sum / (double)n_runs;
    scaling_point_stats(cens, n_runs, &ensemble->rise_cycle_censored);
    free(cyc);
    return scaling_ok_(err);
}
