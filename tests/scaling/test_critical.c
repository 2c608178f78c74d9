/* SPDX-License-Identifier: MIT
 * scaling/critical.c against answers worked out by hand (M14 Fig. 9, physics.md §8):
 *  1. the rise speed of a cycle, v = D ω / (2π k): a_g = 4π² cm/s², d_s = 1 cm, ω̃ = 1 give
 *     ω = 2π, a period of 1 s, so D = 30 cm at k = 10 is 3 cm/s;
 *  2. a point of speeds {2, 4} cm/s at cycles {10, 20}: mean 3, se 1, floor
 *     sqrt((0.2/√12)² · 2)/2 = 0.1/√6, sigma = sqrt(1 + 1/600); one run without a rise makes it
 *     unfitted;
 *  3. the two-point crossing of (1, 1) and (3, 5): ṽ_c = 0.5, and with σ = (1, 2) the
 *     covariance S = 1.25, Sx = 1.75, Sxx = 3.25, Δ = 1, so var ṽ_c = 3.25/4 - 2·1.75/8 +
 *     1.25/16 = 0.453125 (σ = (1, 1): 0.40625);
 *  4. three points go through scaling_fit_crossing (the same 0.5);
 *  5. refusals. */
#include <math.h>
#include <string.h>

#include "scaling.h"
#include "test.h"

static void test_speed(void)
{
    CHECK_REL(scaling_rise_speed_of_cycle(30, 10, 1, 4 * M_PI * M_PI, 1), 3.0, 1e-14);
    /* ω̃ = 4 on Earth: v = D ω̃ sqrt(980) / (2π k) */
    CHECK_REL(scaling_rise_speed_of_cycle(22.5, 50, 4, 980, 1),
              22.5 * 4 * sqrt(980.0) / (2 * M_PI * 50), 1e-14);
    CHECK(isnan(scaling_rise_speed_of_cycle(30, NAN, 1, 980, 1)));
    CHECK(isnan(scaling_rise_speed_of_cycle(30, 0, 1, 980, 1)));
    CHECK(isnan(scaling_rise_speed_of_cycle(-1, 10, 1, 980, 1)));
}

static void test_point(void)
{
    struct scaling_speed_point p;
    struct dem_error e = {0};
    double v[3] = {2, 4, NAN}, k[3] = {10, 20, NAN};
    CHECK(scaling_speed_point_compute(v, k, 2, &p, &e) == SCALING_OK);
    CHECK(p.n_rose == 2 && p.fitted == 1);
    CHECK_REL(p.mean, 3.0, 1e-15);
    CHECK_REL(p.se, 1.0, 1e-15);
    CHECK_REL(p.floor, 0.1 / sqrt(6.0), 1e-14);
    CHECK_REL(p.sigma, sqrt(1.0 + 1.0 / 600.0), 1e-14);
    CHECK(scaling_speed_point_compute(v, k, 3, &p, &e) == SCALING_OK);
    CHECK(p.n_runs == 3 && p.n_rose == 2 && p.fitted == 0);
    CHECK_REL(p.mean, 3.0, 1e-15);
    CHECK(scaling_speed_point_compute(v + 2, k + 2, 1, &p, &e) == SCALING_OK);
    CHECK(p.n_rose == 0 && !p.fitted && isnan(p.mean) && isnan(p.sigma));
    CHECK(scaling_speed_point_compute(v, k, 1, &p, &e) == SCALING_OK);
    CHECK(p.se == 0 && p.fitted);
    CHECK_REL(p.sigma, 2.0 / (10 * sqrt(12.0)), 1e-14);
    double bad[1] = {-1};
    CHECK(scaling_speed_point_compute(bad, k, 1, &p, &e) == SCALING_ERR_INVALID);
    CHECK(strstr(e.message, "run 0") != NULL);
    CHECK(scaling_speed_point_compute(NULL, k, 1, &p, &e) == SCALING_ERR_NULL);
}

static void test_crossing(void)
{
    struct scaling_crossing c;
    struct dem_error e = {0};
    double x[3] = {1, 3, 2}, y[3] = {1, 5, 3}, s11[2] = {1, 1}, s12[2] = {1, 2};
    CHECK(scaling_fit_critical_speed(x, y, s11, 2, &c, &e) == SCALING_OK);
    CHECK_ABS(c.value, 0.5, 1e-14);
    CHECK_REL(c.se, sqrt(0.40625), 1e-12);
    CHECK(c.line.n == 2 && c.line.dof == 0 && isnan(c.line.chisq_dof) && c.se_scaled == c.se);
    CHECK(scaling_fit_critical_speed(x, y, s12, 2, &c, &e) == SCALING_OK);
    CHECK_ABS(c.value, 0.5, 1e-14);
    CHECK_REL(c.line.cov00, 3.25, 1e-12);
    CHECK_REL(c.line.cov01, -1.75, 1e-12);
    CHECK_REL(c.line.cov11, 1.25, 1e-12);
    CHECK_REL(c.se, sqrt(0.453125), 1e-12);
    double s3[3] = {1, 2, 1};
    CHECK(scaling_fit_critical_speed(x, y, s3, 3, &c, &e) == SCALING_OK);
    CHECK_ABS(c.value, 0.5, 1e-12);
    CHECK(c.line.n == 3 && c.line.dof == 1);
    /* refusals */
    CHECK(scaling_fit_critical_speed(x, y, s11, 1, &c, &e) == SCALING_ERR_TOO_FEW);
    CHECK(strstr(e.message, "1 point with a rise") != NULL);
    CHECK(scaling_fit_critical_speed(x, y, NULL, 2, &c, &e) == SCALING_ERR_TOO_FEW);
    double xe[2] = {2, 2}, ye[2] = {3, 3}, s0[2] = {1, 0};
    CHECK(scaling_fit_critical_speed(xe, y, s11, 2, &c, &e) == SCALING_ERR_DEGENERATE);
    CHECK(scaling_fit_critical_speed(x, ye, s11, 2, &c, &e) == SCALING_ERR_NO_CROSSING);
    CHECK(scaling_fit_critical_speed(x, y, s0, 2, &c, &e) == SCALING_ERR_WEIGHT);
    CHECK(scaling_fit_critical_speed(NULL, y, s11, 2, &c, &e) == SCALING_ERR_NULL);
    double yn[2] = {1, NAN};
    CHECK(scaling_fit_critical_speed(x, yn, s11, 2, &c, &e) == SCALING_ERR_INVALID);
}

int main(void)
{
    test_speed();
    test_point();
    test_crossing();
    return test_exit();
}
