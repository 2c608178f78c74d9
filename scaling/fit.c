/* SPDX-License-Identifier: MIT
 * Straight-line fits and what M14 §3.3 and §3.5 build on them (physics.md §8).
 *
 *   line        y = c0 + c1 x, weighted least squares with w_i = 1/σ_i² (gsl_fit_wlinear) or
 *               ordinary least squares (gsl_fit_linear); Σ = cov(c0, c1)
 *   quality     χ² = Σ w_i (y_i - c0 - c1 x_i)², dof = n - 2, Q = P(χ²_dof >= χ²)
 *               (gsl_cdf_chisq_Q), R² = 1 - χ² / Σ w_i (y_i - ȳ_w)²
 *   crossing    x0 = -c0/c1 (ṽ_c, M14 §3.3: the rise speed vanishes at the critical speed);
 *               var x0 = cov00/c1² - 2 c0 cov01/c1³ + c0² cov11/c1⁴ (delta method, J Σ Jᵀ with
 *               J = (-1/c1, c0/c1²))
 *   power law   ln v = ln k + β ln(a/a_ref), σ_ln v = σ_v / v (first order); k = e^{c0},
 *               se(k) = k se(ln k) (M14 §3.5: v_rise ∝ a_g^{1/2} at fixed ω̃, Ã)
 *   Birge ratio for weighted fits: se_scaled = se · sqrt(max(1, χ²/dof)), the error if the σ_i
 *               were underestimated by the common factor the residuals suggest
 * Degenerate input is refused before GSL sees it (GSL would return NaN or infinity for all-equal
 * x without an error); GSL's own codes are translated by scaling_from_gsl_(). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>

#include "scaling_internal.h"

void scaling_line_eval(const struct scaling_line *line, double x, double *y, double *y_se)
{
    double yy = 0, ee = 0;
    gsl_fit_linear_est(x, line->c0, line->c1, line->cov00, line->cov01, line->cov11, &yy, &ee);
    if (y)
        *y = yy;
    if (y_se)
        *y_se = ee;
}

static enum scaling_status check_points(const char *who, const double *x, const double *y,
                                        const double *sigma, size_t n, struct dem_error *err)
{
    if (!x || !y)
        return scaling_fail_(err, SCALING_ERR_NULL, "%s: x and y must not be NULL", who);
    if (n < 3)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW,
                             "%s: n = %zu, a line fit with a quality needs at least 3 points", who,
                             n);
    double xmin = INFINITY, xmax = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i]))
            return scaling_fail_(err, SCALING_ERR_INVALID, "%s: point %zu (%g, %g) is not finite",
                                 who, i, x[i], y[i]);
        if (sigma && !(isfinite(sigma[i]) && sigma[i] > 0 && isfinite(1.0 / (sigma[i] * sigma[i]))))
            return scaling_fail_(err, SCALING_ERR_WEIGHT,
                                 "%s: sigma[%zu] must be finite and > 0 (weight 1/sigma^2 finite), "
                                 "got %g",
                                 who, i, sigma[i]);
        xmin = fmin(xmin, x[i]);
        xmax = fmax(xmax, x[i]);
    }
    if (xmin == xmax)
        return scaling_fail_(err, SCALING_ERR_DEGENERATE,
                             "%s: all %zu x values equal %g: the slope is undetermined", who, n,
                             xmin);
    return SCALING_OK;
}

/* The fit proper, on checked points. */
static enum scaling_status fit_line_checked(const char *who, const double *x, const double *y,
                                            const double *sigma, size_t n,
                                            struct scaling_line *line, struct dem_error *err)
{
    double *w = NULL;
    int g;
    scaling_gsl_quiet_();
    if (sigma) {
        w = malloc(n * sizeof *w);
        if (!w)
            return scaling_fail_(err, SCALING_ERR_NOMEM, "%s: %zu weights", who, n);
        for (size_t i = 0; i < n; i++)
            w[i] = 1.0 / (sigma[i] * sigma[i]);
        g = gsl_fit_wlinear(x, 1, w, 1, y, 1, n, &line->c0, &line->c1, &line->cov00, &line->cov01,
                            &line->cov11, &line->chisq);
    } else {
        g = gsl_fit_linear(x, 1, y, 1, n, &line->c0, &line->c1, &line->cov00, &line->cov01,
                           &line->cov11, &line->chisq);
    }
    if (g) {
        free(w);
        return scaling_from_gsl_(err, g, who);
    }
    if (!isfinite(line->c0) || !isfinite(line->c1) || !isfinite(line->cov00) ||
        !isfinite(line->cov01) || !isfinite(line->cov11) || !isfinite(line->chisq)) {
        free(w);
        return scaling_fail_(err, SCALING_ERR_GSL,
                             "%s: the fit overflowed (c0 = %g, c1 = %g, chisq = %g)", who, line->c0,
                             line->c1, line->chisq);
    }
    line->n = n;
    line->dof = n - 2;
    line->chisq_dof = line->chisq / (double)line->dof;
    line->weighted = sigma != NULL;
    line->chisq_q = sigma ? gsl_cdf_chisq_Q(line->chisq, (double)line->dof) : NAN;

    double sw = 0, swy = 0;
    for (size_t i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        sw += wi;
        swy += wi * y[i];
    }
    double ybar = swy / sw, sst = 0;
    for (size_t i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        sst += wi * (y[i] - ybar) * (y[i] - ybar);
    }
    line->r2 = sst > 0 ? 1.0 - line->chisq / sst : NAN;
    free(w);
    return scaling_ok_(err);
}

/* sqrt(max(1, χ²/dof)) for a weighted fit; 1 for an unweighted one (already scaled). */
static double birge(const struct scaling_line *l)
{
    return l->weighted ? sqrt(fmax(1.0, l->chisq_dof)) : 1.0;
}

enum scaling_status scaling_fit_line(const double *x, const double *y, const double *sigma,
                                     size_t n, struct scaling_line *line, struct dem_error *err)
{
    if (!line)
        return scaling_fail_(err, SCALING_ERR_NULL, "fit_line: line is NULL");
    enum scaling_status rc = check_points("fit_line", x, y, sigma, n, err);
    if (rc)
        return rc;
    return fit_line_checked("fit_line", x, y, sigma, n, line, err);
}

enum scaling_status scaling_fit_crossing(const double *v_osc, const double *speed,
                                         const double *sigma, size_t n,
                                         struct scaling_crossing *crossing, struct dem_error *err)
{
    if (!crossing)
        return scaling_fail_(err, SCALING_ERR_NULL, "fit_crossing: crossing is NULL");
    enum scaling_status rc = check_points("fit_crossing", v_osc, speed, sigma, n, err);
    if (rc)
        return rc;
    struct scaling_line *l = &crossing->line;
    if ((rc = fit_line_checked("fit_crossing", v_osc, speed, sigma, n, l, err)))
        return rc;
    if (l->c1 == 0)
        return scaling_fail_(err, SCALING_ERR_NO_CROSSING,
                             "fit_crossing: the fitted slope is exactly 0 (intercept %g): the "
                             "line never crosses zero",
                             l->c0);
    double c0 = l->c0, c1 = l->c1;
    double x0 = -c0 / c1;
    double var = l->cov00 / (c1 * c1) - 2.0 * c0 * l->cov01 / (c1 * c1 * c1) +
                 c0 * c0 * l->cov11 / (c1 * c1 * c1 * c1);
    if (!isfinite(x0) || !isfinite(var))
        return scaling_fail_(err, SCALING_ERR_NO_CROSSING,
                             "fit_crossing: slope %g is too small for a finite crossing "
                             "(intercept %g)",
                             c1, c0);
    crossing->value = x0;
    crossing->se = sqrt(fmax(var, 0.0));
    crossing->se_scaled = crossing->se * birge(l);
    crossing->weak_slope = fabs(c1) < 3.0 * sqrt(l->cov11);
    return scaling_ok_(err);
}

enum scaling_status scaling_fit_power_law(const double *a, const double *v, const double *sigma,
                                          size_t n, double a_ref, struct scaling_power_law *law,
                                          struct dem_error *err)
{
    if (!a || !v || !law)
        return scaling_fail_(err, SCALING_ERR_NULL, "fit_power_law: a, v and law must not be NULL");
    if (n < 3)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW,
                             "fit_power_law: n = %zu, a fit with a quality needs at least 3 points",
                             n);
    if (!isfinite(a_ref) || !(a_ref > 0))
        return scaling_fail_(err, SCALING_ERR_DOMAIN,
                             "fit_power_law: a_ref must be finite and > 0, got %g", a_ref);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(a[i]) || !isfinite(v[i]))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "fit_power_law: point %zu (%g, %g) is not finite", i, a[i], v[i]);
        if (!(a[i] > 0) || !(v[i] > 0))
            return scaling_fail_(err, SCALING_ERR_DOMAIN,
                                 "fit_power_law: point %zu (a = %g, v = %g): a log-log fit needs "
                                 "a > 0 and v > 0",
                                 i, a[i], v[i]);
        if (sigma && !(isfinite(sigma[i]) && sigma[i] > 0))
            return scaling_fail_(err, SCALING_ERR_WEIGHT,
                                 "fit_power_law: sigma[%zu] must be finite and > 0, got %g", i,
                                 sigma[i]);
    }
    double *buf = malloc(3 * n * sizeof *buf);
    if (!buf)
        return scaling_fail_(err, SCALING_ERR_NOMEM, "fit_power_law: %zu points", n);
    double *lx = buf, *ly = buf + n, *ls = buf + 2 * n;
    for (size_t i = 0; i < n; i++) {
        lx[i] = log(a[i] / a_ref);
        ly[i] = log(v[i]);
        if (sigma)
            ls[i] = sigma[i] / v[i];
    }
    enum scaling_status rc = check_points("fit_power_law", lx, ly, sigma ? ls : NULL, n, err);
    if (!rc)
        rc = fit_line_checked("fit_power_law", lx, ly, sigma ? ls : NULL, n, &law->line, err);
    free(buf);
    if (rc)
        return rc;
    law->beta = law->line.c1;
    law->beta_se = sqrt(law->line.cov11);
    law->beta_se_scaled = law->beta_se * birge(&law->line);
    law->ln_prefactor_se = sqrt(law->line.cov00);
    law->prefactor = exp(law->line.c0);
    law->prefactor_se = law->prefactor * law->ln_prefactor_se;
    law->cov_lnk_beta = law->line.cov01;
    law->a_ref = a_ref;
    return scaling_ok_(err);
}

enum scaling_status scaling_fit_rise_law(const double *a_g, const double *v, const double *sigma,
                                         size_t n, struct scaling_rise_law *out,
                                         struct dem_error *err)
{
    if (!a_g || !v || !out)
        return scaling_fail_(err, SCALING_ERR_NULL, "fit_rise_law: a_g, v and out must not be NULL");
    memset(out, 0, sizeof *out);
    double lsum = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(a_g[i]) || !(a_g[i] > 0))
            return scaling_fail_(err, SCALING_ERR_DOMAIN,
                                 "fit_rise_law: a_g[%zu] must be finite and > 0, got %g", i,
                                 a_g[i]);
        lsum += log(a_g[i]);
    }
    double a_ref = n ? exp(lsum / (double)n) : 1; /* the geometric mean */
    enum scaling_status rc = scaling_fit_power_law(a_g, v, sigma, n, a_ref, &out->law, err);
    if (rc)
        return rc;
    out->c = out->law.prefactor / pow(out->law.a_ref, out->law.beta);
    out->c_half = out->law.prefactor / sqrt(out->law.a_ref);
    return scaling_ok_(err);
}
