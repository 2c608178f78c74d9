/* SPDX-License-Identifier: MIT
 * scaling/censored.c against known answers (GSL-test style; M14 Fig. 9, issue 22 point 3):
 *  1. no censoring: the Tobit fit is ordinary least squares. c0, c1 equal gsl_fit_linear's,
 *     σ² = RSS/n, and the ML covariance of (c0, c1) is OLS's times (n − 2)/n, so
 *     se(ṽ_c) = scaling_fit_crossing's unweighted se · sqrt((n − 2)/n) exactly.
 *  2. 400 synthetic series with censoring and scatter: ṽ_c = 1, b = 2 cm/s, σ = 0.3 cm/s at
 *     ṽ_osc = 1.25 ... 4 (6 points × 5 seeds), a run censored when its v is below the bound
 *     D/t_end = 1 cm/s (about a quarter of the runs). The mean ṽ_c must lie within 3 standard
 *     errors of the mean (sd/√400) of the truth; the stated ML 1σ must cover the truth in
 *     68.3 % ± 6 % of the series (6 % ≈ 2.6 binomial sd at n = 400), and the stated se must
 *     equal the spread of the estimates to 15 %. The survivors-only line (the old fit: surfaced
 *     runs alone) on the same series is biased by more than 10 of those standard errors: the
 *     test fails on it.
 *  3. the seed bootstrap on 100 of those series (100 resamples each): its 1σ covers the truth
 *     in 68.3 % ± 14 % (3 binomial sd at n = 100); same seed, same answer.
 *  4. the convection twin: y = 0.1 (ṽ_osc − 0.8) + N(0, 0.02²) cm/cycle at 12 seeds recovered
 *     within 3 se, and its bootstrap se within a factor 2 of the least-squares se.
 *  5. degenerate input: every run censored, one point, two surfaced runs, surfaced runs at one
 *     ṽ_osc, surfaced runs exactly on a line, NaN, v <= 0, NULL, too few seeds for the
 *     bootstrap: a clear status and message, no crash. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "scaling.h"
#include "test.h"

#define N_X 6
#define N_SEEDS 5
static const double xs[N_X] = {1.25, 1.5, 2, 2.5, 3, 4};
static const double TRUE_VC = 1.0, TRUE_B = 2.0, TRUE_SIGMA = 0.3, BOUND = 1.0;

static void test_ols(void)
{
    enum { N = 8 };
    const double x[N] = {1, 1.5, 2, 2.5, 3, 4, 5, 6};
    const double dv[N] = {0.1, -0.2, 0.15, -0.05, 0.2, -0.1, -0.15, 0.05};
    struct scaling_censored_run r[N];
    double v[N];
    for (int i = 0; i < N; i++) {
        v[i] = 2 * (x[i] - 1) + 0.5 + dv[i];
        r[i] = (struct scaling_censored_run){x[i], 1, v[i], i % 3};
    }
    struct scaling_censored_fit f;
    struct dem_error e = {0};
    CHECK(scaling_fit_censored(r, N, &f, &e) == SCALING_OK);
    double c0, c1, c00, c01, c11, rss;
    gsl_fit_linear(x, 1, v, 1, N, &c0, &c1, &c00, &c01, &c11, &rss);
    CHECK_REL(f.c0, c0, 1e-7);
    CHECK_REL(f.c1, c1, 1e-7);
    CHECK_REL(f.v_c, -c0 / c1, 1e-7);
    CHECK_REL(f.sigma, sqrt(rss / N), 1e-6);
    struct scaling_crossing cr;
    CHECK(scaling_fit_crossing(x, v, NULL, N, &cr, &e) == SCALING_OK);
    CHECK_REL(f.v_c_se, cr.se * sqrt((N - 2.0) / N), 1e-5);
    CHECK_REL(f.b_se, sqrt(c11 * (N - 2.0) / N), 1e-5);
    CHECK(f.n == N && f.n_censored == 0 && f.n_seeds == 3 && !f.weak_slope);
}

/* One synthetic series (N_X × N_SEEDS runs) from rng. */
static void synth(gsl_rng *rng, struct scaling_censored_run *r, double sigma_seed)
{
    for (int s = 0; s < N_SEEDS; s++) {
        double off = sigma_seed > 0 ? gsl_ran_gaussian(rng, sigma_seed) : 0;
        for (int i = 0; i < N_X; i++) {
            double v = TRUE_B * (xs[i] - TRUE_VC) + off + gsl_ran_gaussian(rng, TRUE_SIGMA);
            int up = v >= BOUND;
            r[s * N_X + i] = (struct scaling_censored_run){xs[i], up, up ? v : BOUND, 100 + s};
        }
    }
}

/* The old fit: the least-squares line through the surfaced runs alone; its ṽ_c. */
static double survivors_only(const struct scaling_censored_run *r, size_t n)
{
    double x[N_X * N_SEEDS], y[N_X * N_SEEDS];
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (r[i].surfaced) {
            x[m] = r[i].x;
            y[m++] = r[i].v;
        }
    double c0, c1, c00, c01, c11, rss;
    gsl_fit_linear(x, 1, y, 1, m, &c0, &c1, &c00, &c01, &c11, &rss);
    return -c0 / c1;
}

static void test_replicas(void)
{
    enum { REPS = 400 };
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 22);
    struct scaling_censored_run r[N_X * N_SEEDS];
    double sum = 0, sum2 = 0, sum_se = 0, sum_old = 0, censored = 0;
    int covered = 0, ok = 0;
    for (int k = 0; k < REPS; k++) {
        synth(rng, r, 0);
        struct scaling_censored_fit f;
        struct dem_error e = {0};
        if (scaling_fit_censored(r, N_X * N_SEEDS, &f, &e)) {
            printf("replica %d: %s\n", k, e.message);
            continue;
        }
        ok++;
        sum += f.v_c;
        sum2 += f.v_c * f.v_c;
        sum_se += f.v_c_se;
        covered += fabs(f.v_c - TRUE_VC) <= f.v_c_se;
        censored += (double)f.n_censored / (double)f.n;
        sum_old += survivors_only(r, N_X * N_SEEDS);
    }
    CHECK(ok == REPS);
    double mean = sum / ok, sd = sqrt(sum2 / ok - mean * mean), se_mean = sd / sqrt(ok);
    double cover = (double)covered / ok, old_bias = sum_old / ok - TRUE_VC;
    MEASURE("censored fraction of runs", censored / ok, "");
    MEASURE("censored fit: mean v~_c - 1", mean - TRUE_VC, "");
    MEASURE("censored fit: sd of v~_c", sd, "");
    MEASURE("censored fit: mean stated ML se", sum_se / ok, "");
    MEASURE("censored fit: ML 1-sigma coverage", cover, "");
    MEASURE("survivors-only line: mean v~_c - 1", old_bias, "");
    CHECK(fabs(mean - TRUE_VC) < 3 * se_mean);
    CHECK(fabs(cover - 0.683) < 0.06);
    CHECK_REL(sum_se / ok, sd, 0.15);
    CHECK(fabs(old_bias) > 10 * se_mean); /* the old fit fails this test */
    gsl_rng_free(rng);
}

static void test_bootstrap(void)
{
    enum { REPS = 100, B = 100 };
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2214);
    struct scaling_censored_run r[N_X * N_SEEDS];
    int covered = 0, ok = 0;
    double sum_se = 0, failed = 0;
    for (int k = 0; k < REPS; k++) {
        synth(rng, r, 0);
        struct scaling_censored_fit f;
        struct scaling_bootstrap bs;
        struct dem_error e = {0};
        if (scaling_fit_censored(r, N_X * N_SEEDS, &f, &e) ||
            scaling_bootstrap_seeds(r, N_X * N_SEEDS, SCALING_BOOT_CENSORED, B, 7 + k, &bs, &e)) {
            printf("replica %d: %s\n", k, e.message);
            continue;
        }
        ok++;
        sum_se += bs.se;
        failed += (double)bs.n_failed;
        covered += fabs(f.v_c - TRUE_VC) <= bs.se;
        if (k == 0) {
            struct scaling_bootstrap again;
            CHECK(scaling_bootstrap_seeds(r, N_X * N_SEEDS, SCALING_BOOT_CENSORED, B, 7, &again,
                                          &e) == SCALING_OK);
            CHECK(again.se == bs.se && again.p16 == bs.p16 && bs.n_seeds == N_SEEDS);
            CHECK(bs.p16 < f.v_c && f.v_c < bs.p84);
        }
    }
    CHECK(ok == REPS);
    double cover = (double)covered / ok;
    MEASURE("seed bootstrap: mean se", sum_se / ok, "");
    MEASURE("seed bootstrap: refused resamples per series", failed / ok, "");
    MEASURE("seed bootstrap: 1-sigma coverage", cover, "");
    CHECK(fabs(cover - 0.683) < 0.14);
    gsl_rng_free(rng);
}

static void test_convection(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5);
    enum { SEEDS = 12 };
    struct scaling_censored_run r[N_X * SEEDS];
    for (int s = 0; s < SEEDS; s++)
        for (int i = 0; i < N_X; i++)
            r[s * N_X + i] = (struct scaling_censored_run){
                xs[i], s % 2, 0.1 * (xs[i] - 0.8) + gsl_ran_gaussian(rng, 0.02), s};
    struct scaling_crossing c;
    struct scaling_bootstrap bs;
    struct dem_error e = {0};
    CHECK(scaling_fit_convection_crossing(r, N_X * SEEDS, &c, &e) == SCALING_OK);
    CHECK(fabs(c.value - 0.8) < 3 * c.se);
    CHECK(scaling_bootstrap_seeds(r, N_X * SEEDS, SCALING_BOOT_CONVECTION, 300, 1, &bs, &e) ==
          SCALING_OK);
    CHECK(bs.se > 0.5 * c.se && bs.se < 2 * c.se && bs.n_failed == 0);
    MEASURE("convection crossing", c.value, "");
    MEASURE("convection crossing: least-squares se", c.se, "");
    MEASURE("convection crossing: bootstrap se", bs.se, "");
    gsl_rng_free(rng);
}

/* status and a message naming the problem */
static void refused(const struct scaling_censored_run *r, size_t n, enum scaling_status want,
                    const char *text)
{
    struct scaling_censored_fit f;
    struct dem_error e = {0};
    enum scaling_status got = scaling_fit_censored(r, n, &f, &e);
    CHECK(got == want);
    CHECK(strstr(e.message, text) != NULL);
    if (got != want || !strstr(e.message, text))
        printf("want %s '%s', got %s '%s'\n", scaling_status_str(want), text,
               scaling_status_str(got), e.message);
}

static void test_refusals(void)
{
    const struct scaling_censored_run cens[3] = {{1, 0, 1, 1}, {2, 0, 1, 1}, {3, 0, 1, 2}};
    refused(cens, 3, SCALING_ERR_TOO_FEW, "every run censored");
    const struct scaling_censored_run one[1] = {{2, 1, 1, 1}};
    refused(one, 1, SCALING_ERR_TOO_FEW, "1 of 1 runs surfaced");
    refused(one, 0, SCALING_ERR_TOO_FEW, "0 of 0 runs surfaced");
    const struct scaling_censored_run two[3] = {{2, 1, 1, 1}, {3, 1, 3, 1}, {1, 0, 0.5, 1}};
    refused(two, 3, SCALING_ERR_TOO_FEW, "2 of 3 runs surfaced");
    const struct scaling_censored_run same_x[4] = {
        {3, 1, 4, 1}, {3, 1, 4.2, 2}, {3, 1, 3.9, 3}, {1, 0, 1, 1}};
    refused(same_x, 4, SCALING_ERR_DEGENERATE, "every surfaced run is at v~_osc = 3");
    const struct scaling_censored_run line[4] = {
        {2, 1, 2, 1}, {3, 1, 4, 1}, {4, 1, 6, 1}, {1, 0, 1, 1}};
    refused(line, 4, SCALING_ERR_NO_MAXIMUM, "grows without bound");
    const struct scaling_censored_run nan_x[3] = {{NAN, 1, 2, 1}, {3, 1, 4, 1}, {4, 1, 6, 1}};
    refused(nan_x, 3, SCALING_ERR_INVALID, "run 0 (v~_osc nan");
    const struct scaling_censored_run nan_v[3] = {{2, 1, 2, 1}, {3, 0, NAN, 1}, {4, 1, 6, 1}};
    refused(nan_v, 3, SCALING_ERR_INVALID, "run 1");
    const struct scaling_censored_run neg[3] = {{2, 1, 2, 1}, {3, 1, -1, 1}, {4, 1, 6, 1}};
    refused(neg, 3, SCALING_ERR_INVALID, "the speed > 0");
    refused(NULL, 3, SCALING_ERR_NULL, "NULL");

    struct scaling_censored_run r[N_X * N_SEEDS];
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    synth(rng, r, 0);
    for (size_t i = 0; i < N_X * N_SEEDS; i++)
        r[i].seed = (long)(i % 2); /* two seeds */
    struct scaling_bootstrap bs;
    struct dem_error e = {0};
    CHECK(scaling_bootstrap_seeds(r, N_X * N_SEEDS, SCALING_BOOT_CENSORED, 100, 1, &bs, &e) ==
          SCALING_ERR_TOO_FEW);
    CHECK(strstr(e.message, "2 seeds") != NULL && isnan(bs.se));
    CHECK(scaling_bootstrap_seeds(r, N_X * N_SEEDS, SCALING_BOOT_CENSORED, 5, 1, &bs, &e) ==
          SCALING_ERR_INVALID);
    CHECK(scaling_bootstrap_seeds(cens, 3, SCALING_BOOT_CENSORED, 100, 1, &bs, &e) ==
          SCALING_ERR_TOO_FEW);
    struct scaling_crossing c;
    CHECK(scaling_fit_convection_crossing(one, 1, &c, &e) == SCALING_ERR_TOO_FEW);
    CHECK(scaling_fit_convection_crossing(nan_x, 3, &c, &e) == SCALING_ERR_INVALID);
    gsl_rng_free(rng);
}

int main(void)
{
    test_ols();
    test_replicas();
    test_bootstrap();
    test_convection();
    test_refusals();
    return test_exit();
}
