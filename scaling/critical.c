/* SPDX-License-Identifier: MIT
 * The critical oscillation speed of one bed from the rise speeds of its runs (M14 §3.3, Fig. 9;
 * physics.md §8): each run's speed from its rise cycle, the runs of one (Ã, ω̃) summarised into a
 * point, and the zero crossing of the weighted straight line through the points.
 *
 *   rise speed   v = D / (k · 2π/ω),   ω = ω̃ sqrt(a_g/d_s)      (D6: D = 2 z̄_s, k the cycle)
 *   point        mean over its runs, σ = sqrt(se² + floor²), floor = sqrt(Σ (v_j/(k_j √12))²)/n
 *                (the counting resolution of a whole cycle, as scaling_point_compute)
 *   ṽ_c          -c0/c1 of v = c0 + c1 ṽ_osc, weights 1/σ² (scaling_fit_crossing for n >= 3).
 *                Two points: the line through both, its covariance (XᵀWX)⁻¹ from the σ alone
 *                (dof = 0, no χ²: nothing checks the line), the crossing's se by the same delta
 *                method (fit.c). */
#include <math.h>
#include <string.h>

#include <gsl/gsl_fit.h>

#include "scaling_internal.h"

double scaling_rise_speed_of_cycle(double depth, double cycle, double omega_t, double a_g,
                                   double d_s)
{
    if (!(isfinite(depth) && depth > 0 && isfinite(cycle) && cycle > 0 && isfinite(omega_t) &&
          omega_t > 0 && isfinite(a_g) && a_g > 0 && isfinite(d_s) && d_s > 0))
        return NAN;
    double omega = omega_t * sqrt(a_g / d_s);
    return depth / (cycle * 2.0 * M_PI / omega);
}

enum scaling_status scaling_speed_point_compute(const double *speed, const double *cycle,
                                                size_t n_runs, struct scaling_speed_point *pt,
                                                struct dem_error *err)
{
    if (!pt || (n_runs && (!speed || !cycle)))
        return scaling_fail_(err, SCALING_ERR_NULL, "speed_point: speed, cycle or point is NULL");
    memset(pt, 0, sizeof *pt);
    pt->n_runs = n_runs;
    double sum = 0, floor2 = 0;
    for (size_t i = 0; i < n_runs; i++) {
        if (isnan(speed[i]))
            continue;
        if (!(isfinite(speed[i]) && speed[i] > 0 && isfinite(cycle[i]) && cycle[i] > 0))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "speed_point: run %zu: speed %g at cycle %g (a rise needs both "
                                 "finite and > 0; NaN speed = no rise)",
                                 i, speed[i], cycle[i]);
        pt->n_rose++;
        sum += speed[i];
        double fl = speed[i] / (cycle[i] * sqrt(12.0));
        floor2 += fl * fl;
    }
    if (!pt->n_rose) {
        pt->mean = pt->se = pt->floor = pt->sigma = NAN;
        return scaling_ok_(err);
    }
    double n = (double)pt->n_rose;
    pt->mean = sum / n;
    double ss = 0;
    for (size_t i = 0; i < n_runs; i++)
        if (!isnan(speed[i]))
            ss += (speed[i] - pt->mean) * (speed[i] - pt->mean);
    pt->se = pt->n_rose >= 2 ? sqrt(ss / (n - 1.0)) / sqrt(n) : 0;
    pt->floor = sqrt(floor2) / n;
    pt->sigma = sqrt(pt->se * pt->se + pt->floor * pt->floor);
    pt->fitted = pt->n_rose == n_runs;
    return scaling_ok_(err);
}

/* The line through two weighted points and its zero crossing (see the file's comment). */
static enum scaling_status crossing_of_two(const double *x, const double *y, const double *sigma,
                                           struct scaling_crossing *cr, struct dem_error *err)
{
    if (!sigma)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW,
                             "critical_speed: two points need their sigma (an unweighted line "
                             "through two points has no error)");
    double w[2];
    for (int i = 0; i < 2; i++) {
        if (!(isfinite(sigma[i]) && sigma[i] > 0 && isfinite(1.0 / (sigma[i] * sigma[i]))))
            return scaling_fail_(err, SCALING_ERR_WEIGHT,
                                 "critical_speed: sigma[%d] must be finite and > 0, got %g", i,
                                 sigma[i]);
        w[i] = 1.0 / (sigma[i] * sigma[i]);
    }
    if (x[0] == x[1])
        return scaling_fail_(err, SCALING_ERR_DEGENERATE,
                             "critical_speed: both points at x = %g: the slope is undetermined",
                             x[0]);
    struct scaling_line *l = &cr->line;
    scaling_gsl_quiet_();
    int g = gsl_fit_wlinear(x, 1, w, 1, y, 1, 2, &l->c0, &l->c1, &l->cov00, &l->cov01, &l->cov11,
                            &l->chisq);
    if (g)
        return scaling_from_gsl_(err, g, "critical_speed");
    l->n = 2;
    l->dof = 0;
    l->chisq_dof = NAN;
    l->chisq_q = NAN;
    l->r2 = y[0] != y[1] ? 1.0 : NAN;
    l->weighted = 1;
    if (l->c1 == 0)
        return scaling_fail_(err, SCALING_ERR_NO_CROSSING,
                             "critical_speed: both points have speed %g: the line never crosses "
                             "zero",
                             y[0]);
    double c0 = l->c0, c1 = l->c1, x0 = -c0 / c1;
    double var = l->cov00 / (c1 * c1) - 2.0 * c0 * l->cov01 / (c1 * c1 * c1) +
                 c0 * c0 * l->cov11 / (c1 * c1 * c1 * c1);
    if (!isfinite(x0) || !isfinite(var))
        return scaling_fail_(err, SCALING_ERR_NO_CROSSING,
                             "critical_speed: slope %g is too small for a finite crossing", c1);
    cr->value = x0;
    cr->se = sqrt(fmax(var, 0.0));
    cr->se_scaled = cr->se; /* no dof: no Birge ratio */
    cr->weak_slope = fabs(c1) < 3.0 * sqrt(l->cov11);
    return scaling_ok_(err);
}

enum scaling_status scaling_fit_critical_speed(const double *v_osc, const double *speed,
                                               const double *sigma, size_t n,
                                               struct scaling_crossing *crossing,
                                               struct dem_error *err)
{
    if (!crossing || !v_osc || !speed)
        return scaling_fail_(err, SCALING_ERR_NULL,
                             "critical_speed: v_osc, speed and crossing must not be NULL");
    memset(crossing, 0, sizeof *crossing);
    if (n < 2)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW,
                             "critical_speed: %zu point%s with a rise; a line needs 2", n,
                             n == 1 ? "" : "s");
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v_osc[i]) || !isfinite(speed[i]))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "critical_speed: point %zu (%g, %g) is not finite", i, v_osc[i],
                                 speed[i]);
    if (n == 2)
        return crossing_of_two(v_osc, speed, sigma, crossing, err);
    return scaling_fit_crossing(v_osc, speed, sigma, n, crossing, err);
}
