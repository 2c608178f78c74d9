/* SPDX-License-Identifier: MIT
 * scaling_point_compute() (the σ of a point and whether it is fitted) and scaling_fit_rise_law()
 * (v = C a_g^β read at the geometric mean of a_g), against tables of known answers:
 *  - points of given rises: mean, se over seeds, floor = sqrt(Σ (v/(k√12))²)/n, σ, the use;
 *  - exact synthetic laws v = C a^β recover C, β and C_half = k/sqrt(a_ref) to round-off, with
 *    a_ref the geometric mean; refusals. */
#include <math.h>
#include <string.h>

#include "scaling.h"
#include "test.h"

static struct scaling_rise surfaced(long k, double v)
{
    struct scaling_rise r;
    memset(&r, 0, sizeof r);
    r.verdict = SCALING_VERDICT_YES;
    r.rise_cycle = k;
    r.first_sampled = 1;
    r.last_sampled = k + 3;
    r.rise_time = (double)k * 0.1;
    r.rise_speed = v;
    return r;
}

static struct scaling_rise unsurfaced(long last)
{
    struct scaling_rise r;
    memset(&r, 0, sizeof r);
    r.verdict = SCALING_VERDICT_NO;
    r.rise_cycle = -1;
    r.first_sampled = 1;
    r.last_sampled = last;
    return r;
}

static void test_points(void)
{
    struct scaling_point p;
    struct dem_error e = {0};
    const double s12 = sqrt(12.0);
    /* two seeds: v 3 and 5 at k 10 and 20: mean 4, sd sqrt(2), se 1; floor
     * sqrt((3/(10√12))² + (5/(20√12))²)/2 */
    struct scaling_rise two[2] = {surfaced(10, 3), surfaced(20, 5)};
    CHECK(scaling_point_compute(two, 2, 2, &p, &e) == SCALING_OK);
    double fl = sqrt(pow(3 / (10 * s12), 2) + pow(5 / (20 * s12), 2)) / 2;
    CHECK(p.use == SCALING_POINT_FITTED && p.n_surfaced == 2 && p.have_ens);
    CHECK_REL(p.mean, 4, 1e-15);
    CHECK_REL(p.se, 1, 1e-15);
    CHECK_REL(p.floor, fl, 1e-15);
    CHECK_REL(p.sigma, sqrt(1 + fl * fl), 1e-15);
    CHECK_REL(p.ens.rise_cycle.mean, 15, 1e-15);
    /* one seed: se = 0, sigma is the floor v/(k√12) */
    CHECK(scaling_point_compute(two, 1, 1, &p, &e) == SCALING_OK);
    CHECK(p.use == SCALING_POINT_FITTED && p.se == 0);
    CHECK_REL(p.sigma, 3 / (10 * s12), 1e-15);
    /* the same rise cycle in every seed: se = 0 but the floor keeps sigma > 0 */
    struct scaling_rise same[3] = {surfaced(12, 2), surfaced(12, 2), surfaced(12, 2)};
    CHECK(scaling_point_compute(same, 3, 3, &p, &e) == SCALING_OK);
    CHECK(p.se == 0 && p.sigma > 0);
    CHECK_REL(p.sigma, sqrt(3 * pow(2 / (12 * s12), 2)) / 3, 1e-15);
    /* some surfaced: not fitted, mean over the surfaced */
    struct scaling_rise mixed[3] = {surfaced(10, 3), unsurfaced(60), surfaced(20, 5)};
    CHECK(scaling_point_compute(mixed, 3, 3, &p, &e) == SCALING_OK);
    CHECK(p.use == SCALING_POINT_SOME_SURFACED && p.n_surfaced == 2);
    CHECK_REL(p.mean, 4, 1e-15);
    CHECK_REL(p.ens.rise_cycle_lower, (10 + 61 + 20) / 3.0, 1e-15);
    /* none surfaced: NaN speeds */
    struct scaling_rise none[2] = {unsurfaced(60), unsurfaced(60)};
    CHECK(scaling_point_compute(none, 2, 2, &p, &e) == SCALING_OK);
    CHECK(p.use == SCALING_POINT_NONE_SURFACED && isnan(p.mean) && isnan(p.sigma));
    /* a run missing: not fitted even though the measured ones surfaced */
    CHECK(scaling_point_compute(two, 2, 3, &p, &e) == SCALING_OK);
    CHECK(p.use == SCALING_POINT_MISSING && p.n_measured == 2 && p.n_runs == 3);
    CHECK(scaling_point_compute(NULL, 0, 0, &p, &e) == SCALING_OK && p.use == SCALING_POINT_NO_RUNS);
    CHECK(scaling_point_compute(two, 2, 1, &p, &e) == SCALING_ERR_INVALID);
    CHECK(scaling_point_compute(NULL, 2, 2, &p, &e) == SCALING_ERR_NULL);
}

static void test_rise_law(void)
{
    static const struct { double c, beta; } laws[] = {
        {0.2028, 0.5289}, {1.0, 0.5}, {0.114, 0.5}, {3.7, 1.0}, {1.12, 0.42}, {50, -0.3}};
    static const double a[6] = {980, 162.3, 28.01, 8.4, 0.59, 0.0086}; /* the six bodies */
    for (size_t k = 0; k < sizeof laws / sizeof laws[0]; k++) {
        double v[6], s[6];
        for (int i = 0; i < 6; i++) {
            v[i] = laws[k].c * pow(a[i], laws[k].beta);
            s[i] = 0.05 * v[i];
        }
        struct scaling_rise_law r;
        struct dem_error e = {0};
        CHECK(scaling_fit_rise_law(a, v, s, 6, &r, &e) == SCALING_OK);
        double lsum = 0;
        for (int i = 0; i < 6; i++)
            lsum += log(a[i]);
        CHECK_REL(r.law.a_ref, exp(lsum / 6), 1e-15);
        CHECK_REL(r.law.beta, laws[k].beta, 1e-12);
        CHECK_REL(r.c, laws[k].c, 1e-11);
        CHECK_REL(r.c_half, r.law.prefactor / sqrt(r.law.a_ref), 1e-15);
        /* the beta = 1/2 law through the point at a_ref */
        CHECK_REL(r.c_half * sqrt(r.law.a_ref), laws[k].c * pow(r.law.a_ref, laws[k].beta), 1e-11);
        CHECK(fabs(r.law.cov_lnk_beta) < 1e-12); /* uncorrelated at the geometric mean */
    }
    double a3[3] = {1, 2, 4}, v3[3] = {1, 2, 3};
    struct scaling_rise_law r;
    struct dem_error e = {0};
    a3[1] = -2;
    CHECK(scaling_fit_rise_law(a3, v3, NULL, 3, &r, &e) == SCALING_ERR_DOMAIN);
    a3[1] = 2;
    CHECK(scaling_fit_rise_law(a3, v3, NULL, 2, &r, &e) == SCALING_ERR_TOO_FEW);
    CHECK(scaling_fit_rise_law(NULL, v3, NULL, 3, &r, &e) == SCALING_ERR_NULL);
    CHECK(scaling_fit_rise_law(a3, v3, NULL, 3, &r, &e) == SCALING_OK);
}

int main(void)
{
    test_points();
    test_rise_law();
    return test_exit();
}
