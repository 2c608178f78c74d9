/* SPDX-License-Identifier: MIT
 * scaling_compare_horizon() and scaling_compare_window(): for how many cycles two runs stay
 * together (the gravity check's "within 1e-9 d_s up to cycle X" and "largest deviation over
 * the first N cycles"). Known answers: runs that differ by a step of known height from a known
 * sample on give that sample's cycle as the horizon for every tolerance below the step and NaN
 * above it; a deviation growing as 1e-12 · 10^c crosses 1e-9 at cycle 3 and 0.01 at cycle 10;
 * the windows see exactly the part of the deviation inside them and NaN past the runs' end. */
#include <math.h>

#include "scaling.h"
#include "test.h"

#define TWO_PI 6.283185307179586476925286766559
#define CAP 2048
#define PER_CYCLE 8

struct run {
    double t[CAP], c[CAP], zl[CAP], zs[CAP];
    struct scaling_series s;
};

static struct run ra, rb;

/* 8 samples a cycle over [0, cycles], zl = 2 + sin, zs = 5 (cm), omega = 10. */
static void fill(struct run *r, double cycles)
{
    size_t n = (size_t)llround(cycles * PER_CYCLE) + 1;
    for (size_t i = 0; i < n; i++) {
        r->c[i] = (double)i / PER_CYCLE;
        r->t[i] = r->c[i] * TWO_PI / 10.0;
        r->zl[i] = 2.0 + sin(TWO_PI * r->c[i]);
        r->zs[i] = 5.0;
    }
    r->s = (struct scaling_series){n, r->t, r->c, r->zl, r->zs, 10.0, NULL};
}

static void test_step(void)
{
    /* b = a + 0.5 cm from sample 100 (cycle 12.5) on, in z_l; then in z_s (the other height) */
    static const double tols[] = {1e-12, 1e-9, 0.01, 0.25, 0.4999};
    for (int which = 0; which < 2; which++) {
        fill(&ra, 40);
        fill(&rb, 40);
        for (size_t i = 100; i < rb.s.n; i++)
            (which ? rb.zs : rb.zl)[i] += 0.5;
        for (size_t k = 0; k < sizeof tols / sizeof tols[0]; k++) {
            double h;
            scaling_compare_horizon(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, tols[k], &h);
            CHECK(h == 12.5);
        }
        double h = 0;
        scaling_compare_horizon(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, 0.5 + 1e-12, &h);
        CHECK(isnan(h)); /* never above the step itself (0.5 to round-off) */
        /* windows: before the step 0, from it on 0.5 */
        static const struct { double w, want; } win[] = {
            {0.25, 0}, {1, 0}, {12, 0}, {12.375, 0.5}, {12.5, 0.5}, {20, 0.5}, {40, 0.5}};
        for (size_t k = 0; k < sizeof win / sizeof win[0]; k++) {
            double d;
            scaling_compare_window(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, win[k].w, &d);
            CHECK_ABS(d, win[k].want, 1e-15);
        }
        double d = 0;
        scaling_compare_window(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, 40.5, &d);
        CHECK(isnan(d)); /* the runs end at cycle 40 */
    }
    /* identical runs: never */
    fill(&rb, 40);
    double h = 0;
    scaling_compare_horizon(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, 0, &h);
    CHECK(isnan(h));
}

static void test_growth(void)
{
    /* |dz_l| = 1e-12 * 10^c: above 1e-9 d_s from the first sample past cycle 3, above 0.01
     * d_s past cycle 10 (d_s = 2 cm: 2e-9 and 0.02 cm) */
    fill(&ra, 20);
    fill(&rb, 20);
    for (size_t i = 0; i < rb.s.n; i++)
        rb.zl[i] += 2e-12 * pow(10.0, rb.c[i]);
    double ds = 2, h1, h2;
    scaling_compare_horizon(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, SCALING_HORIZON_ROUNDOFF_DS * ds,
                            &h1);
    scaling_compare_horizon(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, SCALING_HORIZON_VISIBLE_DS * ds,
                            &h2);
    CHECK(h1 == 3.125 && h2 == 10.125);
    MEASURE("horizon 1e-9 d_s", h1, "cycles");
    MEASURE("horizon 0.01 d_s", h2, "cycles");
    double d;
    scaling_compare_window(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, 5, &d);
    /* the first sample past the window is in it (cycle 5.125), so that the window is covered */
    CHECK_REL(d, 2e-12 * pow(10.0, 5.125), 1e-9);
}

static void test_bad(void)
{
    fill(&ra, 4);
    fill(&rb, 4);
    rb.zs[2] = -1; /* a malformed series: "never", not a crash */
    double h = 0, d = 0;
    scaling_compare_horizon(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, 1e-9, &h);
    scaling_compare_window(&ra.s, &rb.s, SCALING_MAX_GAP_DEFAULT, 1, &d);
    CHECK(isnan(h) && isnan(d));
    scaling_compare_window(NULL, &rb.s, SCALING_MAX_GAP_DEFAULT, 1, &d);
    CHECK(isnan(d));
}

int main(void)
{
    test_step();
    test_growth();
    test_bad();
    return test_exit();
}
