/* SPDX-License-Identifier: MIT
 * The scaling fits against tables of problems with known answers, in GSL's test style:
 *  1. exact lines (weighted and not): c0, c1, zero crossing, and the covariance against the
 *     closed form Δ = S Sxx - Sx², var c0 = Sxx/Δ, var c1 = S/Δ, cov = -Sx/Δ (S = Σw, ...), and
 *     the crossing's se against J Σ Jᵀ written out here;
 *  2. exact power laws v = k a^β;
 *  3. seeded noise (gsl_rng mt19937, fixed seeds): each fit within 3 reported σ of the truth and,
 *     over many seeds, the reported σ equal to the empirical scatter, χ² averaging its dof;
 *  4. degenerate inputs that must be refused with the right status and a message. */
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_log.h>

#include "scaling.h"
#include "test.h"

#define MAXP 8

struct line_case {
    const char *name;
    double c0, c1; /* truth */
    size_t n;
    double x[MAXP];
    double sigma[MAXP]; /* all 0: unweighted */
};

/* One problem per line, read as a table. */
/* clang-format off */
static const struct line_case line_cases[] = {
    {"y = 2x - 3, unweighted", -3, 2, 6, {0, 1, 2, 3, 4, 5}, {0}},
    {"y = -0.5x + 4, weighted", 4, -0.5, 5, {1, 2, 4, 8, 16}, {0.1, 0.2, 0.1, 0.5, 1}},
    {"v_c = 1: y = 0.8x - 0.8", -0.8, 0.8, 6, {1.5, 2, 2.5, 3, 3.5, 4}, {0.05, 0.05, 0.1, 0.1, 0.2, 0.3}},
    {"far offset x ~ 1000", 5, 1e-3, 4, {1000, 1001, 1003, 1005}, {1e-4, 2e-4, 1e-4, 3e-4}},
    {"3 points, steep", 1e3, -250, 3, {3, 4, 6}, {2, 1, 4}},
};
/* clang-format on */

static void test_exact_lines(void)
{
    for (size_t c = 0; c < sizeof line_cases / sizeof line_cases[0]; c++) {
        const struct line_case *lc = &line_cases[c];
        double y[MAXP];
        int weighted = lc->sigma[0] > 0;
        for (size_t i = 0; i < lc->n; i++)
            y[i] = lc->c0 + lc->c1 * lc->x[i];
        struct scaling_crossing cr;
        struct dem_error err = {0};
        enum scaling_status rc =
            scaling_fit_crossing(lc->x, y, weighted ? lc->sigma : NULL, lc->n, &cr, &err);
        CHECK(rc == SCALING_OK);
        if (rc) {
            fprintf(stderr, "  case '%s': %s\n", lc->name, err.message);
            continue;
        }
        const struct scaling_line *l = &cr.line;
        CHECK_ABS(l->c0, lc->c0, 1e-9 * (fabs(lc->c0) + fabs(lc->c1) * 1e3));
        CHECK_REL(l->c1, lc->c1, 1e-9);
        CHECK_REL(cr.value, -lc->c0 / lc->c1, 1e-9);
        CHECK(l->n == lc->n && l->dof == lc->n - 2 && l->weighted == weighted);
        CHECK(l->chisq < 1e-12);
        CHECK_ABS(l->r2, 1.0, 1e-12);
        if (!weighted)
            continue;
        /* Covariance from the closed form (weights are exact, no χ² rescaling). */
        double S = 0, Sx = 0, Sxx = 0;
        for (size_t i = 0; i < lc->n; i++) {
            double w = 1 / (lc->sigma[i] * lc->sigma[i]);
            S += w;
            Sx += w * lc->x[i];
            Sxx += w * lc->x[i] * lc->x[i];
        }
        double D = S * Sxx - Sx * Sx;
        CHECK_REL(l->cov00, Sxx / D, 1e-6);
        CHECK_REL(l->cov11, S / D, 1e-6);
        CHECK_REL(l->cov01, -Sx / D, 1e-6);
        CHECK_ABS(l->chisq_q, 1.0, 1e-12);
        /* Crossing se by J Σ Jᵀ with J = (-1/c1, c0/c1²). */
        double j0 = -1 / lc->c1, j1 = lc->c0 / (lc->c1 * lc->c1);
        double var = j0 * j0 * Sxx / D + 2 * j0 * j1 * (-Sx / D) + j1 * j1 * S / D;
        CHECK_REL(cr.se, sqrt(var), 1e-6);
        /* The line's own se at the crossing equals |c1| se(x0) (first order identity). */
        double yy, yse;
        scaling_line_eval(l, cr.value, &yy, &yse);
        CHECK_ABS(yy, 0.0, 1e-9 * fabs(lc->c0) + 1e-12);
        CHECK_REL(yse, fabs(lc->c1) * cr.se, 1e-6);
        CHECK(!cr.weak_slope);
        CHECK(cr.se_scaled == cr.se); /* χ² = 0: no inflation */
    }
}

struct power_case {
    const char *name;
    double k, beta, a_ref;
    size_t n;
    double a[MAXP];
};

static const struct power_case power_cases[] = {
    {"sqrt law over the six bodies", 0.1, 0.5, 1.0, 6, {980, 162, 28, 6.5, 0.59, 0.0086}},
    {"linear law (Guttler 2013)", 2e-3, 1.0, 1.0, 4, {980, 372, 162, 28}},
    {"Tancredi v = 1.12 a^0.42 (SI)", 1.12, 0.42, 1.0, 5, {9.81, 1.62, 0.28, 5.9e-3, 1e-4}},
    {"negative exponent, a_ref = 980", 7.0, -0.75, 980.0, 3, {980, 98, 9.8}},
};

static void test_exact_power_laws(void)
{
    for (size_t c = 0; c < sizeof power_cases / sizeof power_cases[0]; c++) {
        const struct power_case *pc = &power_cases[c];
        double v[MAXP], s[MAXP];
        for (size_t i = 0; i < pc->n; i++) {
            v[i] = pc->k * pow(pc->a[i] / pc->a_ref, pc->beta);
            s[i] = 0.03 * v[i];
        }
        struct scaling_power_law law;
        struct dem_error err = {0};
        CHECK(scaling_fit_power_law(pc->a, v, s, pc->n, pc->a_ref, &law, &err) == SCALING_OK);
        CHECK_REL(law.beta, pc->beta, 1e-10);
        CHECK_REL(law.prefactor, pc->k, 1e-10);
        CHECK(law.line.chisq < 1e-16);
        CHECK_REL(law.prefactor_se, law.prefactor * law.ln_prefactor_se, 1e-14);
        CHECK(law.beta_se > 0 && law.a_ref == pc->a_ref);
        CHECK(scaling_fit_power_law(pc->a, v, NULL, pc->n, pc->a_ref, &law, &err) == SCALING_OK);
        CHECK_REL(law.beta, pc->beta, 1e-10);
        CHECK(law.beta_se < 1e-6);
    }
    /* Tancredi's threshold at Earth gravity: 2.92 m/s (physics.md §8). */
    struct scaling_power_law law;
    const struct power_case *t = &power_cases[2];
    double v[MAXP];
    for (size_t i = 0; i < t->n; i++)
        v[i] = 1.12 * pow(t->a[i], 0.42);
    CHECK(scaling_fit_power_law(t->a, v, NULL, t->n, 1.0, &law, NULL) == SCALING_OK);
    CHECK_ABS(law.prefactor * pow(9.81, law.beta), 2.92, 0.005);
}

/* Many seeded noisy lines: reported se(ṽ_c) must match the scatter, and would not without the
 * c0-c1 covariance term. */
static void test_noisy_crossing(void)
{
    enum { M = 4000, N = 6 };
    const double c0 = -1.0, c1 = 1.0; /* ṽ_c = 1 */
    const double x[N] = {1.5, 2, 2.5, 3, 3.5, 4};
    double sig[N], y[N];
    for (size_t i = 0; i < N; i++)
        sig[i] = 0.05 + 0.02 * x[i];
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 20140101);
    double sum = 0, sum2 = 0, se_sum = 0, se_nocov_sum = 0, chi_sum = 0;
    size_t inside = 0, q_low = 0, ok = 0;
    for (int m = 0; m < M; m++) {
        for (size_t i = 0; i < N; i++)
            y[i] = c0 + c1 * x[i] + gsl_ran_gaussian(r, sig[i]);
        struct scaling_crossing cr;
        if (scaling_fit_crossing(x, y, sig, N, &cr, NULL) != SCALING_OK)
            continue;
        ok++;
        sum += cr.value;
        sum2 += cr.value * cr.value;
        se_sum += cr.se;
        const struct scaling_line *l = &cr.line;
        se_nocov_sum += sqrt(l->cov00 / (l->c1 * l->c1) +
                             l->c0 * l->c0 * l->cov11 / (l->c1 * l->c1 * l->c1 * l->c1));
        inside += fabs(cr.value - 1.0) <= 3 * cr.se;
        chi_sum += l->chisq;
        q_low += l->chisq_q < 0.05;
    }
    gsl_rng_free(r);
    CHECK(ok == M);
    double mean = sum / M, sd = sqrt((sum2 - M * mean * mean) / (M - 1));
    double se_mean = se_sum / M, nocov = se_nocov_sum / M;
    MEASURE("crossing: empirical sd of v_c over 4000 seeds", sd, "");
    MEASURE("crossing: mean reported se(v_c)", se_mean, "");
    MEASURE("crossing: mean se(v_c) if cov01 were dropped", nocov, "");
    MEASURE("crossing: fraction within 3 reported se", (double)inside / M, "");
    MEASURE("crossing: mean chi2 (dof 4)", chi_sum / M, "");
    CHECK_ABS(mean, 1.0, 3 * sd / sqrt(M) + 1e-3); /* delta method: bias O(se^2) */
    CHECK_REL(se_mean, sd, 0.05);
    CHECK(fabs(nocov / sd - 1) > 0.3); /* the covariance term matters here */
    CHECK((double)inside / M >= 0.99);
    CHECK_ABS(chi_sum / M, 4.0, 0.15);
    CHECK_ABS((double)q_low / M, 0.05, 0.011);
}

static void test_noisy_power_law(void)
{
    enum { M = 4000, N = 6 };
    const double a[N] = {980, 162, 28, 6.5, 0.59, 0.0086}; /* Earth ... Itokawa [cm/s^2] */
    const double k = 0.1, beta = 0.5, srel = 0.05;
    double gm = 0;
    for (size_t i = 0; i < N; i++)
        gm += log(a[i]) / N;
    gm = exp(gm);
    double v[N], s[N];
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);

    /* One fixed seed: truth within 3 reported σ. */
    gsl_rng_set(r, 42);
    for (size_t i = 0; i < N; i++) {
        v[i] = k * pow(a[i], beta) * exp(gsl_ran_gaussian(r, srel));
        s[i] = srel * v[i];
    }
    struct scaling_power_law law;
    CHECK(scaling_fit_power_law(a, v, s, N, gm, &law, NULL) == SCALING_OK);
    MEASURE("power law seed 42: beta", law.beta, "");
    MEASURE("power law seed 42: se(beta)", law.beta_se, "");
    CHECK(fabs(law.beta - beta) <= 3 * law.beta_se);
    CHECK(fabs(log(law.prefactor) - log(k * pow(gm, beta))) <= 3 * law.ln_prefactor_se);

    /* Many seeds, multiplicative (log-normal) noise: exact in log space. */
    double sb = 0, sb2 = 0, sse = 0, slk = 0, slk2 = 0, slkse = 0;
    size_t inside = 0;
    for (int m = 0; m < M; m++) {
        gsl_rng_set(r, 1000 + (unsigned long)m);
        for (size_t i = 0; i < N; i++) {
            v[i] = k * pow(a[i], beta) * exp(gsl_ran_gaussian(r, srel));
            s[i] = srel * v[i];
        }
        if (scaling_fit_power_law(a, v, s, N, gm, &law, NULL) != SCALING_OK)
            continue;
        sb += law.beta;
        sb2 += law.beta * law.beta;
        sse += law.beta_se;
        double lk = log(law.prefactor);
        slk += lk;
        slk2 += lk * lk;
        slkse += law.ln_prefactor_se;
        inside += fabs(law.beta - beta) <= 3 * law.beta_se;
    }
    double mb = sb / M, sdb = sqrt((sb2 - M * mb * mb) / (M - 1));
    double mlk = slk / M, sdlk = sqrt((slk2 - M * mlk * mlk) / (M - 1));
    MEASURE("power law: empirical sd(beta) over 4000 seeds", sdb, "");
    MEASURE("power law: mean reported se(beta)", sse / M, "");
    MEASURE("power law: fraction within 3 se", (double)inside / M, "");
    CHECK_ABS(mb, beta, 3 * sdb / sqrt(M));
    CHECK_REL(sse / M, sdb, 0.05);
    CHECK_REL(slkse / M, sdlk, 0.05);
    CHECK((double)inside / M >= 0.99);

    /* Additive Gaussian noise of 2 %: the log transform is first order, so looser. */
    sb = sb2 = sse = 0;
    for (int m = 0; m < M; m++) {
        gsl_rng_set(r, 90000 + (unsigned long)m);
        for (size_t i = 0; i < N; i++) {
            double vt = k * pow(a[i], beta);
            s[i] = 0.02 * vt;
            v[i] = vt + gsl_ran_gaussian(r, s[i]);
        }
        CHECK(scaling_fit_power_law(a, v, s, N, gm, &law, NULL) == SCALING_OK);
        sb += law.beta;
        sb2 += law.beta * law.beta;
        sse += law.beta_se;
    }
    mb = sb / M;
    sdb = sqrt((sb2 - M * mb * mb) / (M - 1));
    MEASURE("power law, additive noise: sd(beta) / mean se(beta)", sdb / (sse / M), "");
    CHECK_ABS(mb, beta, 3 * sdb / sqrt(M) + 1e-4);
    CHECK_REL(sse / M, sdb, 0.08);

    /* Unweighted: GSL estimates the scatter from the residuals; mean se² = variance. */
    double sv = 0;
    sb = sb2 = 0;
    for (int m = 0; m < M; m++) {
        gsl_rng_set(r, 50000 + (unsigned long)m);
        for (size_t i = 0; i < N; i++)
            v[i] = k * pow(a[i], beta) * exp(gsl_ran_gaussian(r, srel));
        CHECK(scaling_fit_power_law(a, v, NULL, N, gm, &law, NULL) == SCALING_OK);
        sb += law.beta;
        sb2 += law.beta * law.beta;
        sv += law.beta_se * law.beta_se;
        CHECK(isnan(law.line.chisq_q) && !law.line.weighted);
    }
    mb = sb / M;
    double varb = (sb2 - M * mb * mb) / (M - 1);
    MEASURE("power law, unweighted: mean se^2 / var(beta)", (sv / M) / varb, "");
    CHECK_REL(sv / M, varb, 0.07);

    /* Reported σ three times too small: se is 1/3 of the scatter, the Birge-scaled se about
     * right (E sqrt(χ²_4 / 4) = 0.94 for the inflation factor, so slightly low on average). */
    double sscaled = 0;
    sb = sb2 = sse = 0;
    for (int m = 0; m < M; m++) {
        gsl_rng_set(r, 70000 + (unsigned long)m);
        for (size_t i = 0; i < N; i++) {
            v[i] = k * pow(a[i], beta) * exp(gsl_ran_gaussian(r, srel));
            s[i] = srel / 3 * v[i];
        }
        CHECK(scaling_fit_power_law(a, v, s, N, gm, &law, NULL) == SCALING_OK);
        sb += law.beta;
        sb2 += law.beta * law.beta;
        sse += law.beta_se;
        sscaled += law.beta_se_scaled;
    }
    mb = sb / M;
    sdb = sqrt((sb2 - M * mb * mb) / (M - 1));
    MEASURE("power law, sigma 3x too small: mean se / sd(beta)", (sse / M) / sdb, "");
    MEASURE("power law, sigma 3x too small: mean Birge se / sd(beta)", (sscaled / M) / sdb, "");
    CHECK_REL((sse / M) / sdb, 1.0 / 3.0, 0.05);
    CHECK((sscaled / M) / sdb > 0.85 && (sscaled / M) / sdb < 1.05);
    gsl_rng_free(r);
}

enum fit_kind { LINE, CROSSING, POWER };

struct bad_case {
    const char *name;
    enum fit_kind kind;
    size_t n;
    double x[MAXP], y[MAXP];
    int has_sigma;
    double sigma[MAXP];
    double a_ref;
    enum scaling_status want;
};

/* One problem per line, read as a table. */
/* clang-format off */
static const struct bad_case bad_cases[] = {
    {"line, 2 points", LINE, 2, {1, 2}, {1, 2}, 0, {0}, 1, SCALING_ERR_TOO_FEW},
    {"line, 0 points", LINE, 0, {0}, {0}, 0, {0}, 1, SCALING_ERR_TOO_FEW},
    {"crossing, 1 point", CROSSING, 1, {1}, {1}, 1, {1}, 1, SCALING_ERR_TOO_FEW},
    {"power, 2 points", POWER, 2, {1, 2}, {1, 2}, 0, {0}, 1, SCALING_ERR_TOO_FEW},
    {"line, all x equal", LINE, 4, {2, 2, 2, 2}, {1, 2, 3, 4}, 0, {0}, 1, SCALING_ERR_DEGENERATE},
    {"crossing, all x equal", CROSSING, 3, {3, 3, 3}, {1, 2, 3}, 1, {1, 1, 1}, 1,
     SCALING_ERR_DEGENERATE},
    {"power, all a equal", POWER, 3, {9.8, 9.8, 9.8}, {1, 2, 3}, 0, {0}, 1, SCALING_ERR_DEGENERATE},
    {"power, a = 0", POWER, 3, {0, 1, 2}, {1, 2, 3}, 0, {0}, 1, SCALING_ERR_DOMAIN},
    {"power, a < 0", POWER, 3, {1, -1, 2}, {1, 2, 3}, 0, {0}, 1, SCALING_ERR_DOMAIN},
    {"power, v = 0 (no rise)", POWER, 3, {1, 2, 3}, {1, 0, 3}, 1, {1, 1, 1}, 1, SCALING_ERR_DOMAIN},
    {"power, v < 0", POWER, 3, {1, 2, 3}, {1, 2, -3}, 0, {0}, 1, SCALING_ERR_DOMAIN},
    {"power, a_ref = 0", POWER, 3, {1, 2, 3}, {1, 2, 3}, 0, {0}, 0, SCALING_ERR_DOMAIN},
    {"line, sigma = 0", LINE, 3, {1, 2, 3}, {1, 2, 3}, 1, {1, 0, 1}, 1, SCALING_ERR_WEIGHT},
    {"crossing, sigma < 0", CROSSING, 3, {1, 2, 3}, {1, 2, 3}, 1, {1, 1, -1}, 1, SCALING_ERR_WEIGHT},
    {"line, sigma NaN", LINE, 3, {1, 2, 3}, {1, 2, 3}, 1, {NAN, 1, 1}, 1, SCALING_ERR_WEIGHT},
    {"line, sigma inf", LINE, 3, {1, 2, 3}, {1, 2, 3}, 1, {1, INFINITY, 1}, 1, SCALING_ERR_WEIGHT},
    {"line, weight overflows", LINE, 3, {1, 2, 3}, {1, 2, 3}, 1, {1, 1e-200, 1}, 1,
     SCALING_ERR_WEIGHT},
    {"power, sigma = 0", POWER, 3, {1, 2, 3}, {1, 2, 3}, 1, {0, 1, 1}, 1, SCALING_ERR_WEIGHT},
    {"line, y NaN", LINE, 3, {1, 2, 3}, {1, NAN, 3}, 0, {0}, 1, SCALING_ERR_INVALID},
    {"crossing, x inf", CROSSING, 3, {1, INFINITY, 3}, {1, 2, 3}, 0, {0}, 1, SCALING_ERR_INVALID},
    {"crossing, slope 0", CROSSING, 4, {1, 2, 3, 4}, {2.5, 2.5, 2.5, 2.5}, 1, {1, 1, 1, 1}, 1,
     SCALING_ERR_NO_CROSSING},
    {"crossing, slope 0 unweighted", CROSSING, 3, {1, 2, 4}, {-1, -1, -1}, 0, {0}, 1,
     SCALING_ERR_NO_CROSSING},
};
/* clang-format on */

static void test_refusals(void)
{
    for (size_t c = 0; c < sizeof bad_cases / sizeof bad_cases[0]; c++) {
        const struct bad_case *b = &bad_cases[c];
        struct dem_error err = {0};
        struct scaling_line line;
        struct scaling_crossing cr;
        struct scaling_power_law law;
        const double *s = b->has_sigma ? b->sigma : NULL;
        enum scaling_status rc = SCALING_OK;
        memset(&err, 0, sizeof err);
        switch (b->kind) {
        case LINE:
            rc = scaling_fit_line(b->x, b->y, s, b->n, &line, &err);
            break;
        case CROSSING:
            rc = scaling_fit_crossing(b->x, b->y, s, b->n, &cr, &err);
            break;
        case POWER:
            rc = scaling_fit_power_law(b->x, b->y, s, b->n, b->a_ref, &law, &err);
            break;
        }
        CHECK(rc == b->want);
        CHECK(err.status == (int)rc);
        CHECK(strlen(err.message) > 10);
        if (rc != b->want)
            fprintf(stderr, "  case '%s': got %s (%s), want %s\n", b->name, scaling_status_str(rc),
                    err.message, scaling_status_str(b->want));
    }
    double x[3] = {1, 2, 3};
    struct scaling_line line;
    CHECK(scaling_fit_line(NULL, x, NULL, 3, &line, NULL) == SCALING_ERR_NULL);
    CHECK(scaling_fit_line(x, x, NULL, 3, NULL, NULL) == SCALING_ERR_NULL);
    CHECK(scaling_fit_power_law(x, NULL, NULL, 3, 1, NULL, NULL) == SCALING_ERR_NULL);
    /* GSL's abort-on-error handler is off after any fit: a GSL domain error returns a code. */
    gsl_sf_result res;
    CHECK(gsl_sf_log_e(-1.0, &res) == GSL_EDOM);
    CHECK(strcmp(scaling_status_str(SCALING_OK), "ok") == 0);
    CHECK(strcmp(scaling_status_str((enum scaling_status)999), "unknown status") == 0);
}

int main(void)
{
    test_exact_lines();
    test_exact_power_laws();
    test_noisy_crossing();
    test_noisy_power_law();
    test_refusals();
    return test_exit();
}
