/* SPDX-License-Identifier: MIT
 * scaling_series_compare(): the measure of how far two runs at the same (ω̃, Ã) depart from each
 * other against cycle (M14 §3.5's scaling). Known answers: the same trajectory in Earth's and
 * Itokawa's time units differs by exactly 0; a known bump is found at its cycle with its height
 * and rms; a finer second sampling differs only by the linear-interpolation bound; a partial
 * overlap compares only the common cycles; bad input is refused. */
#include <string.h>

#include "scaling.h"
#include "test.h"

#define TWO_PI 6.283185307179586476925286766559
#define CAP 8192

struct run {
    double t[CAP], c[CAP], zl[CAP], zs[CAP];
    struct scaling_series s;
};

static struct run ra, rb;

static double zl_of(double c)
{
    return 1.5 + 0.15 * c + 3.0 * sin(TWO_PI * c);
}
static double zs_of(double c)
{
    return 11.0 - 0.01 * c;
}

/* Samples per_cycle times a cycle over [c0, c1] at ω = 3 sqrt(a_g) (d_s = 1 cm). */
static void fill(struct run *r, double a_g, double c0, double c1, int per_cycle)
{
    double omega = 3.0 * sqrt(a_g);
    size_t n = (size_t)llround((c1 - c0) * per_cycle) + 1;
    for (size_t i = 0; i < n; i++) {
        r->c[i] = c0 + (double)i / per_cycle;
        r->t[i] = r->c[i] * TWO_PI / omega;
        r->zl[i] = zl_of(r->c[i]);
        r->zs[i] = zs_of(r->c[i]);
    }
    r->s = (struct scaling_series){n, r->t, r->c, r->zl, r->zs, omega, NULL};
}

static void test_known(void)
{
    struct scaling_comparison cmp;
    struct dem_error err = {0};

    /* Earth and Itokawa, written at the same cycles: identical against cycle. */
    fill(&ra, 980.0, 0, 150, 10);
    fill(&rb, 0.0086, 0, 150, 10);
    CHECK_REL(rb.t[1500] / ra.t[1500], sqrt(980.0 / 0.0086), 1e-12); /* 338 times slower */
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0.25, &cmp, &err) == SCALING_OK);
    CHECK(cmp.n == 1501 && cmp.first_cycle == 0 && cmp.last_cycle == 150);
    CHECK(cmp.max_dz_intruder == 0 && cmp.rms_dz_intruder == 0 && cmp.max_dz_median == 0);

    /* A bump of 0.3 cm centred on cycle 40 in b. */
    double s2 = 0;
    for (size_t i = 0; i < rb.s.n; i++) {
        double d = 0.3 * exp(-pow((rb.c[i] - 40.0) / 0.5, 2));
        rb.zl[i] += d;
        s2 += d * d;
    }
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0.25, &cmp, &err) == SCALING_OK);
    CHECK_REL(cmp.max_dz_intruder, 0.3, 1e-12);
    CHECK_ABS(cmp.cycle_at_max_intruder, 40.0, 1e-12);
    CHECK_REL(cmp.rms_dz_intruder, sqrt(s2 / 1501), 1e-12);
    CHECK(cmp.max_dz_median == 0);

    /* b sampled 40 times a cycle, a 10 times: b is read at a's cycles, which are on b's grid. */
    fill(&rb, 0.59, 0, 150, 40);
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0.25, &cmp, &err) == SCALING_OK);
    CHECK(cmp.n == 1501 && cmp.max_dz_intruder < 1e-12);
    /* the other way round: a's 40 points a cycle between b's 10, bound 3 (2π/10)²/8 = 0.148 cm */
    CHECK(scaling_series_compare(&rb.s, &ra.s, 0.25, &cmp, &err) == SCALING_OK);
    MEASURE("compare: interpolation deviation, 10 samples a cycle", cmp.max_dz_intruder, "cm");
    CHECK(cmp.n == 6001 && cmp.max_dz_intruder > 0.05 && cmp.max_dz_intruder <= 0.149);
    CHECK(cmp.max_dz_median < 1e-12); /* linear in cycle: interpolated exactly */

    /* Partial overlap: only cycles 50 to 100 are compared. */
    fill(&ra, 980.0, 0, 100, 10);
    fill(&rb, 162.0, 50, 150, 10);
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0.25, &cmp, &err) == SCALING_OK);
    CHECK(cmp.n == 501);
    CHECK_ABS(cmp.first_cycle, 50, 1e-9);
    CHECK_ABS(cmp.last_cycle, 100, 1e-9);
}

static void test_refusals(void)
{
    struct scaling_comparison cmp;
    struct dem_error err = {0};
    fill(&ra, 980.0, 0, 40, 10);
    fill(&rb, 980.0, 50, 90, 10);
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0.25, &cmp, &err) == SCALING_ERR_RANGE);
    CHECK(strstr(err.message, "no overlap") != NULL);
    fill(&rb, 980.0, 0, 40, 1);
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0.25, &cmp, &err) == SCALING_ERR_SAMPLING);
    CHECK(scaling_series_compare(&ra.s, &rb.s, 1.5, &cmp, &err) == SCALING_OK);
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0, &cmp, &err) == SCALING_ERR_INVALID);
    CHECK(scaling_series_compare(&ra.s, &rb.s, NAN, &cmp, &err) == SCALING_ERR_INVALID);
    CHECK(scaling_series_compare(&ra.s, NULL, 0.25, &cmp, &err) == SCALING_ERR_NULL);
    CHECK(scaling_series_compare(&ra.s, &rb.s, 0.25, NULL, &err) == SCALING_ERR_NULL);
    rb.zs[3] = -1;
    CHECK(scaling_series_compare(&ra.s, &rb.s, 1.5, &cmp, &err) == SCALING_ERR_SERIES);
}

int main(void)
{
    test_known();
    test_refusals();
    return test_exit();
}
