/* SPDX-License-Identifier: MIT
 * ṽ_c of one series from every run (M14 §3.3, Fig. 9; physics.md §8; issue 22 point 3).
 *
 * Model. M14 Fig. 9 reads the rise speed as a straight line in ṽ_osc = Ã ω̃ that vanishes at
 * ṽ_c ≈ 1. Per series (fixed Ã or fixed ω̃; Ã = 1 and Ã = 2 have other slopes, so they are never
 * one line) a run's speed is
 *     v = b (ṽ_osc − ṽ_c) + ε,   ε ~ N(0, σ²),
 * σ the run-to-run (seed-to-seed) scatter, one value per series, fitted. A constant σ is the
 * simplest model that carries the scatter; the committed seeds scatter by ~7 % of v at ṽ_osc = 3
 * (fig04), which over the ṽ_osc ≤ 4 of a threshold series is within a factor 2 of constant.
 *
 * Censoring (Tobit). A surfaced run gives v = D / t_rise. A run that did not surface by its end
 * t_end says t_rise > t_end, i.e. v < u = D / t_end, with the same depth D (the poured bed's
 * 2 z̄_s, `bed_depth_cm`: M14 D6 takes the bed depth as 2 z̄_s). The same D on both sides makes
 * "did not surface" and "v < u" the same statement; the table's `rise_speed_cm_s` divides the
 * threshold at the rise, which the shaken bed has dilated, and would put the bounds and the
 * speeds on two scales. So the log-likelihood is
 *     ℓ = Σ_surfaced [ln φ((v − μ)/σ) − ln σ] + Σ_censored ln Φ((u − μ)/σ),  μ = b (ṽ_osc − ṽ_c).
 * Below ṽ_c the line is negative and a censored run costs nothing (Φ → 1), which is what "no
 * BNE" means there; a run below Γ̃ = 1 enters the same way (it does not surface either).
 *
 * Maximisation. In Olsen's (1978) coordinates γ = (c0, c1)/σ, τ = 1/σ (c0 = −b ṽ_c, c1 = b) the
 * Tobit log-likelihood is concave, so it has one maximum if any. gsl_multimin's BFGS
 * (vector_bfgs2, at most 20 iterations) minimises −ℓ over (γ0, γ1, ln σ) (τ = e^{−ln σ} keeps
 * σ > 0) from the line through the surfaced runs, in units centred and scaled on them; Newton
 * steps on the analytic Hessian in (γ, τ) (gsl_linalg's Cholesky, with step halving) then take it
 * to round-off, where BFGS alone stalls on flat censored likelihoods. −H must stay positive
 * definite and the steps must converge, else the data have no interior maximum (σ → 0 when
 * the surfaced runs lie on a line the bounds allow).
 *
 * Errors. The ML covariance is (−H)⁻¹ in (γ, τ), mapped to (ṽ_c, b, ln σ) by the delta method,
 * J = ∂(−γ0/γ1, γ1/τ, −ln τ)/∂(γ0, γ1, τ). It contains σ, so the seed scatter is in ṽ_c's error,
 * but it treats runs as independent, while the runs of one seed share a poured bed (M14 §2.2).
 * scaling_bootstrap_seeds() therefore also resamples whole seeds (Efron & Tibshirani 1993, ch. 6:
 * the cluster bootstrap) and refits; resamples the fit refuses (e.g. all of a draw's runs
 * censored) are counted and left out.
 *
 * The convection twin: the convection speed of every run against ṽ_osc, the zero crossing of its
 * least-squares line (fit.c's scaling_fit_crossing, unweighted: the residuals give the scatter),
 * bootstrapped over the same seeds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_erf.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "scaling_internal.h"

#define CENS_MAX_ITER 20 /* BFGS; Newton steps (newton_polish) finish */
#define CENS_GRAD_TOL 1e-9
#define CENS_SIGMA_MIN 1e-9 /* σ / (typical |v|) below this: the likelihood is unbounded */

/* The runs as the likelihood sees them: x − xm and v / vs (xm the surfaced runs' mean ṽ_osc,
 * vs their mean speed), so the intercept and the slope are nearly uncorrelated and the
 * parameters of order 1 (the minimiser then converges in tens of iterations, not hundreds). */
struct tobit {
    const struct scaling_censored_run *runs;
    size_t n;
    double xm, vs;
};

/* ℓ and, if wanted, its gradient and Hessian in (γ0, γ1, τ). */
static double tobit_ll(const struct tobit *t, double g0, double g1, double tau, double grad[3],
                       double hess[3][3])
{
    double ll = 0, gr[3] = {0, 0, 0}, h[3][3] = {{0}};
    for (size_t i = 0; i < t->n; i++) {
        const struct scaling_censored_run *r = &t->runs[i];
        const double x = r->x - t->xm, v = r->v / t->vs, z[2] = {1.0, x};
        double w, e; /* ∂ℓ/∂γ = −w z, −∂²ℓ/∂γ∂γᵀ = e z zᵀ */
        if (r->surfaced) {
            double res = tau * v - g0 - g1 * x;
            ll += log(tau) - 0.5 * res * res - 0.5 * log(2 * M_PI);
            w = -res; /* ∂ℓ/∂γ = res z */
            gr[2] += 1.0 / tau - res * v;
            e = 1.0;
            h[2][2] -= 1.0 / (tau * tau) + v * v;
            for (int a = 0; a < 2; a++)
                h[a][2] += v * z[a];
        } else {
            double arg = tau * v - g0 - g1 * x;
            double lam = gsl_sf_hazard(-arg); /* φ(arg)/Φ(arg), the inverse Mills ratio */
            ll += gsl_sf_log_erfc(-arg / M_SQRT2) - M_LN2;
            w = lam; /* ∂ℓ/∂γ = −λ z */
            gr[2] += lam * v;
            e = lam * (arg + lam); /* in (0, 1) */
            h[2][2] -= e * v * v;
            for (int a = 0; a < 2; a++)
                h[a][2] += e * v * z[a];
        }
        for (int a = 0; a < 2; a++) {
            gr[a] -= w * z[a];
            for (int c = 0; c < 2; c++)
                h[a][c] -= e * z[a] * z[c];
        }
    }
    if (grad)
        memcpy(grad, gr, sizeof gr);
    if (hess) {
        for (int a = 0; a < 2; a++)
            h[2][a] = h[a][2];
        memcpy(hess, h, sizeof h);
    }
    return ll;
}

/* The minimiser's view: q = (γ0, γ1, s = ln σ), f = −ℓ. */
static double min_f(const gsl_vector *q, void *p)
{
    double tau = exp(-gsl_vector_get(q, 2));
    return -tobit_ll(p, gsl_vector_get(q, 0), gsl_vector_get(q, 1), tau, NULL, NULL);
}

static void min_fdf(const gsl_vector *q, void *p, double *f, gsl_vector *df)
{
    double tau = exp(-gsl_vector_get(q, 2)), g[3];
    double ll = tobit_ll(p, gsl_vector_get(q, 0), gsl_vector_get(q, 1), tau, g, NULL);
    if (f)
        *f = -ll;
    if (df) {
        gsl_vector_set(df, 0, -g[0]);
        gsl_vector_set(df, 1, -g[1]);
        gsl_vector_set(df, 2, tau * g[2]); /* ∂τ/∂s = −τ */
    }
}

static void min_df(const gsl_vector *q, void *p, gsl_vector *df)
{
    min_fdf(q, p, NULL, df);
}

/* Input checks and counts; t's xm and vs, and the start (c0, c1, σ) in t's units from the
 * least-squares line of the surfaced runs. */
static enum scaling_status censored_check(const struct scaling_censored_run *runs, size_t n,
                                          struct scaling_censored_fit *fit, struct tobit *t,
                                          double start[3], struct dem_error *err)
{
    size_t ns = 0;
    double sx = 0, sv = 0, sxx = 0, sxv = 0, xs_min = INFINITY, xs_max = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        const struct scaling_censored_run *r = &runs[i];
        if (!isfinite(r->x) || !(isfinite(r->v) && r->v > 0))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "fit_censored: run %zu (v~_osc %g, %s %g cm/s): both must be "
                                 "finite, the speed > 0",
                                 i, r->x, r->surfaced ? "speed" : "bound", r->v);
        size_t j = 0;
        while (j < i && runs[j].seed != r->seed)
            j++;
        fit->n_seeds += j == i;
        if (!r->surfaced)
            continue;
        ns++;
        sx += r->x;
        sv += r->v;
        sxx += r->x * r->x;
        sxv += r->x * r->v;
        xs_min = fmin(xs_min, r->x);
        xs_max = fmax(xs_max, r->x);
    }
    fit->n = n;
    fit->n_censored = n - ns;
    if (ns < 3)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW,
                             "fit_censored: %zu of %zu runs surfaced%s; the fit of v~_c, b and "
                             "sigma needs 3 or more (with fewer a line through them and sigma -> 0 "
                             "makes the likelihood unbounded)",
                             ns, n, ns ? "" : " (every run censored)");
    if (xs_min == xs_max)
        return scaling_fail_(err, SCALING_ERR_DEGENERATE,
                             "fit_censored: every surfaced run is at v~_osc = %g: the bounds alone "
                             "cannot fix the slope",
                             xs_min);
    double m = (double)ns, d = m * sxx - sx * sx, slope = (m * sxv - sx * sv) / d;
    t->xm = sx / m;
    t->vs = sv / m;
    double rss = 0;
    for (size_t i = 0; i < n; i++)
        if (runs[i].surfaced) {
            double res = runs[i].v - t->vs - slope * (runs[i].x - t->xm);
            rss += res * res;
        }
    start[0] = 1.0; /* the line passes through the surfaced runs' mean */
    start[1] = slope / t->vs;
    start[2] = fmax(sqrt(rss / m) / t->vs, 0.05); /* a start away from σ = 0 */
    return SCALING_OK;
}

/* Newton's method on the concave ℓ(γ0, γ1, τ) from q = (γ0, γ1, ln σ), halving a step until ℓ
 * rises and τ stays > 0, until the Newton decrement gᵀ(−H)⁻¹g (twice the distance to the maximum
 * of ℓ) is at round-off. BFGS gets close
 * (and alone stalls in the line search on flat, censored likelihoods); this makes the maximum
 * exact and says when there is none. */
static enum scaling_status newton_polish(const struct tobit *t, double q[3], unsigned *iterations,
                                         struct dem_error *err)
{
    double p[3] = {q[0], q[1], exp(-q[2])}, g[3], h[3][3];
    double ll = tobit_ll(t, p[0], p[1], p[2], g, h);
    for (int it = 0; it < 100; it++) {
        double a[9], d[3] = {g[0], g[1], g[2]};
        for (int i = 0; i < 9; i++)
            a[i] = -h[i / 3][i % 3];
        gsl_matrix_view mv = gsl_matrix_view_array(a, 3, 3);
        gsl_vector_view dv = gsl_vector_view_array(d, 3);
        if (gsl_linalg_cholesky_decomp1(&mv.matrix) ||
            gsl_linalg_cholesky_svx(&mv.matrix, &dv.vector))
            break; /* not concave here: no maximum (reported below) */
        double dec = g[0] * d[0] + g[1] * d[1] + g[2] * d[2];
        double step = 1, np[3] = {p[0], p[1], p[2]}, nll = -INFINITY;
        int done = dec < 1e-16 * (1 + fabs(ll)); /* ℓ_max − ℓ ≈ dec/2 is at round-off */
        for (int k = 0; k < 60 && !done; k++, step *= 0.5) {
            for (int i = 0; i < 3; i++)
                np[i] = p[i] + step * d[i];
            if (np[2] > 0 && (nll = tobit_ll(t, np[0], np[1], np[2], NULL, NULL)) > ll)
                break;
        }
        /* converged: the decrement at round-off, or no step rises while it is small */
        if (isfinite(dec) && (done || (!(nll > ll) && dec < 1e-8))) {
            q[0] = p[0];
            q[1] = p[1];
            q[2] = -log(p[2]);
            *iterations += (unsigned)it;
            return SCALING_OK;
        }
        if (!(nll > ll))
            break;
        memcpy(p, np, sizeof p);
        ll = tobit_ll(t, p[0], p[1], p[2], g, h);
    }
    return scaling_fail_(err, SCALING_ERR_NO_MAXIMUM,
                         "fit_censored: no maximum (sigma %g cm/s and falling: the surfaced runs "
                         "lie on a line that the bounds allow, and the likelihood grows without "
                         "bound)",
                         t->vs / p[2]);
}

/* BFGS from start = (c0, c1, σ) to q = (γ0, γ1, ln σ). */
static enum scaling_status censored_maximise(struct tobit *t, const double start[3], double q[3],
                                             unsigned *iterations, struct dem_error *err)
{
    gsl_multimin_function_fdf fn = {min_f, min_df, min_fdf, 3, t};
    gsl_vector *x = gsl_vector_alloc(3);
    gsl_multimin_fdfminimizer *m =
        gsl_multimin_fdfminimizer_alloc(gsl_multimin_fdfminimizer_vector_bfgs2, 3);
    if (!x || !m) {
        gsl_vector_free(x);
        gsl_multimin_fdfminimizer_free(m);
        return scaling_fail_(err, SCALING_ERR_NOMEM, "fit_censored: the minimiser");
    }
    gsl_vector_set(x, 0, start[0] / start[2]); /* (γ0, γ1, ln σ) */
    gsl_vector_set(x, 1, start[1] / start[2]);
    gsl_vector_set(x, 2, log(start[2]));
    int g = gsl_multimin_fdfminimizer_set(m, &fn, x, 0.1, 0.1);
    unsigned it = 0;
    while (!g && it < CENS_MAX_ITER) {
        it++;
        g = gsl_multimin_fdfminimizer_iterate(m);
        if (gsl_multimin_test_gradient(m->gradient, CENS_GRAD_TOL) == GSL_SUCCESS)
            break;
    }
    /* ENOPROG: the line search made no more progress; the Newton steps below finish the job */
    for (int k = 0; k < 3; k++)
        q[k] = gsl_vector_get(m->x, k);
    gsl_vector_free(x);
    gsl_multimin_fdfminimizer_free(m);
    *iterations = it;
    if (g && g != GSL_ENOPROG)
        return scaling_from_gsl_(err, g, "fit_censored");
    return newton_polish(t, q, iterations, err);
}

/* (−H)⁻¹ in (γ0, γ1, τ) mapped to (ṽ_c, b, ln σ): cov = J (−H)⁻¹ Jᵀ. */
static enum scaling_status censored_covariance(const double hess[3][3], double g0, double g1,
                                               double tau, double cov[3][3], struct dem_error *err)
{
    double a[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            a[3 * i + j] = -hess[i][j];
    gsl_matrix_view mv = gsl_matrix_view_array(a, 3, 3);
    if (gsl_linalg_cholesky_decomp1(&mv.matrix) || gsl_linalg_cholesky_invert(&mv.matrix))
        return scaling_fail_(err, SCALING_ERR_NO_MAXIMUM,
                             "fit_censored: the likelihood is not strictly concave at its "
                             "optimum (the data do not determine v~_c, b and sigma)");
    const double jac[3][3] = {
        {-1.0 / g1, g0 / (g1 * g1), 0}, {0, 1.0 / tau, -g1 / (tau * tau)}, {0, 0, -1.0 / tau}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++)
                for (int l = 0; l < 3; l++)
                    s += jac[i][k] * a[3 * k + l] * jac[j][l];
            cov[i][j] = s;
        }
    return SCALING_OK;
}

enum scaling_status scaling_fit_censored(const struct scaling_censored_run *runs, size_t n,
                                         struct scaling_censored_fit *fit, struct dem_error *err)
{
    if (!runs || !fit)
        return scaling_fail_(err, SCALING_ERR_NULL, "fit_censored: runs and fit must not be NULL");
    memset(fit, 0, sizeof *fit);
    double start[3] = {1, 0, 1}, q[3] = {0, 0, 0};
    struct tobit t = {runs, n, 0, 1};
    enum scaling_status rc = censored_check(runs, n, fit, &t, start, err);
    if (rc)
        return rc;
    scaling_gsl_quiet_();
    if ((rc = censored_maximise(&t, start, q, &fit->iterations, err)))
        return rc;
    double tau = exp(-q[2]), sigma = exp(q[2]), hess[3][3], grad[3];
    if (!isfinite(sigma) || sigma < CENS_SIGMA_MIN || q[1] == 0)
        return scaling_fail_(err, SCALING_ERR_NO_MAXIMUM,
                             "fit_censored: sigma -> %g cm/s: the surfaced runs lie on a line and "
                             "the likelihood grows without bound",
                             sigma * t.vs);
    fit->log_likelihood =
        tobit_ll(&t, q[0], q[1], tau, grad, hess) - (double)(n - fit->n_censored) * log(t.vs);
    if ((rc = censored_covariance(hess, q[0], q[1], tau, fit->cov, err)))
        return rc;
    for (int i = 0; i < 3; i++) { /* b in cm/s: its row and column times vs */
        fit->cov[1][i] *= t.vs;
        fit->cov[i][1] *= t.vs;
    }
    fit->v_c = t.xm - q[0] / q[1];
    fit->b = q[1] * sigma * t.vs;
    fit->sigma = sigma * t.vs;
    fit->c1 = fit->b;
    fit->c0 = -fit->b * fit->v_c;
    fit->v_c_se = sqrt(fit->cov[0][0]);
    fit->b_se = sqrt(fit->cov[1][1]);
    fit->ln_sigma_se = sqrt(fit->cov[2][2]);
    fit->weak_slope = !(fit->b > 3.0 * fit->b_se);
    if (!isfinite(fit->v_c) || !isfinite(fit->v_c_se))
        return scaling_fail_(err, SCALING_ERR_NO_MAXIMUM,
                             "fit_censored: slope %g cm/s: no finite crossing", fit->b);
    return scaling_ok_(err);
}

enum scaling_status scaling_fit_convection_crossing(const struct scaling_censored_run *runs,
                                                    size_t n, struct scaling_crossing *crossing,
                                                    struct dem_error *err)
{
    if (!runs || !crossing)
        return scaling_fail_(err, SCALING_ERR_NULL,
                             "fit_convection_crossing: runs and crossing must not be NULL");
    double *xy = malloc((n ? 2 * n : 1) * sizeof *xy);
    if (!xy)
        return scaling_fail_(err, SCALING_ERR_NOMEM, "fit_convection_crossing: %zu runs", n);
    for (size_t i = 0; i < n; i++) {
        xy[i] = runs[i].x;
        xy[n + i] = runs[i].v;
    }
    enum scaling_status rc = scaling_fit_crossing(xy, xy + n, NULL, n, crossing, err);
    free(xy);
    return rc;
}

/* ṽ_c of kind on n runs. */
static enum scaling_status estimate(const struct scaling_censored_run *runs, size_t n,
                                    enum scaling_bootstrap_kind kind, double *value,
                                    struct dem_error *err)
{
    if (kind == SCALING_BOOT_CENSORED) {
        struct scaling_censored_fit f;
        enum scaling_status rc = scaling_fit_censored(runs, n, &f, err);
        *value = f.v_c;
        return rc;
    }
    struct scaling_crossing c;
    enum scaling_status rc = scaling_fit_convection_crossing(runs, n, &c, err);
    *value = c.value;
    return rc;
}

/* The distinct seeds of runs (at most n) into seeds; their count. */
static size_t distinct_seeds(const struct scaling_censored_run *runs, size_t n, long *seeds)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = 0;
        while (j < m && seeds[j] != runs[i].seed)
            j++;
        if (j == m)
            seeds[m++] = runs[i].seed;
    }
    return m;
}

/* One resample: n_seeds seeds drawn with replacement, their runs into buf; the run count. */
static size_t resample(const struct scaling_censored_run *runs, size_t n, const long *seeds,
                       size_t n_seeds, gsl_rng *rng, struct scaling_censored_run *buf)
{
    size_t m = 0;
    for (size_t d = 0; d < n_seeds; d++) {
        long s = seeds[gsl_rng_uniform_int(rng, n_seeds)];
        for (size_t i = 0; i < n; i++)
            if (runs[i].seed == s)
                buf[m++] = runs[i];
    }
    return m;
}

/* The statistics of the k good estimates in est (sorted here). */
static void boot_stats(double *est, size_t k, struct scaling_bootstrap *out)
{
    gsl_sort(est, 1, k);
    out->mean = gsl_stats_mean(est, 1, k);
    out->se = gsl_stats_sd(est, 1, k);
    out->p16 = gsl_stats_quantile_from_sorted_data(est, 1, k, 0.158655);
    out->p84 = gsl_stats_quantile_from_sorted_data(est, 1, k, 0.841345);
}

enum scaling_status scaling_bootstrap_seeds(const struct scaling_censored_run *runs, size_t n,
                                            enum scaling_bootstrap_kind kind, size_t n_resamples,
                                            unsigned long rng_seed, struct scaling_bootstrap *out,
                                            struct dem_error *err)
{
    if (!runs || !out)
        return scaling_fail_(err, SCALING_ERR_NULL,
                             "bootstrap_seeds: runs and out must not be NULL");
    memset(out, 0, sizeof *out);
    out->se = out->p16 = out->p84 = out->mean = NAN;
    out->n_resamples = n_resamples;
    if (n_resamples < 10)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "bootstrap_seeds: %zu resamples (10 or more)", n_resamples);
    double full;
    enum scaling_status rc = estimate(runs, n, kind, &full, err);
    if (rc)
        return rc;
    long *seeds = malloc(n * sizeof *seeds);
    struct scaling_censored_run *buf = NULL;
    double *est = malloc(n_resamples * sizeof *est);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (seeds)
        out->n_seeds = distinct_seeds(runs, n, seeds);
    size_t most = 0; /* the most runs of one seed: a resample holds at most n_seeds of them */
    for (size_t s = 0; seeds && s < out->n_seeds; s++) {
        size_t c = 0;
        for (size_t i = 0; i < n; i++)
            c += runs[i].seed == seeds[s];
        most = c > most ? c : most;
    }
    if (seeds)
        buf = malloc((out->n_seeds * most > 0 ? out->n_seeds * most : 1) * sizeof *buf);
    if (!seeds || !buf || !est || !rng) {
        rc = scaling_fail_(err, SCALING_ERR_NOMEM, "bootstrap_seeds: %zu runs", n);
        goto done;
    }
    if (out->n_seeds < 3) {
        rc = scaling_fail_(err, SCALING_ERR_TOO_FEW,
                           "bootstrap_seeds: %zu seed%s; resampling seeds needs 3 or more",
                           out->n_seeds, out->n_seeds == 1 ? "" : "s");
        goto done;
    }
    gsl_rng_set(rng, rng_seed);
    size_t k = 0;
    for (size_t b = 0; b < n_resamples; b++) {
        size_t m = resample(runs, n, seeds, out->n_seeds, rng, buf);
        double v;
        if (!estimate(buf, m, kind, &v, NULL))
            est[k++] = v;
    }
    out->n_failed = n_resamples - k;
    if (2 * k < n_resamples) {
        rc = scaling_fail_(err, SCALING_ERR_NO_MAXIMUM,
                           "bootstrap_seeds: the fit refused %zu of %zu resamples of %zu seeds",
                           out->n_failed, n_resamples, out->n_seeds);
        goto done;
    }
    boot_stats(est, k, out);
    rc = scaling_ok_(err);
done:
    free(seeds);
    free(buf);
    free(est);
    gsl_rng_free(rng);
    return rc;
}
