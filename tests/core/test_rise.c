/* SPDX-License-Identifier: MIT
 * The rise detector (dem_rise.h) on known sample sequences, 20 samples a cycle, test phase at
 * cycle fraction 0.75 (the default test_phase 3 pi/2, shaking phase 0), median rule with
 * 2 z_s = 10 cm unless said:
 *  - a clean crossing at cycle 30: rise_cycle 30.75 (the sample at the test phase), the other
 *    phases at their own first crossings, rise speed = 10 cm / t(30.75), frac_above_after 1;
 *  - a fall-back: above at the test phase of cycles 10 and 11 only, then from 40: rise_cycle is
 *    10.75 (M14's first crossing), persist 3 gives 40.75, the running median crosses after the
 *    intruder has been above for half the window, frac_above_after = the cycles above / tested;
 *  - a floating intruder at the threshold (z_l / 2 z_s = 1.03 at the test phase, 0.97 at the
 *    other three): surfaced at the first test, max_ratio 1.03, the median never crosses;
 *  - the local rule: z_l > h_loc decides, not 2 z_s;
 *  - sparse samples (one every 0.3 cycles): tests are counted sparse, never decided;
 *  - the first sample at or after the phase decides, not the one before;
 *  - settled: the stop waits for the other phases, at most one cycle;
 *  - the scene's test phase and shaking phase give the test cycles. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dem.h"
#include "test.h"

#define PER 20 /* samples a cycle */
#define T 0.5  /* [s] a cycle */

static struct dem_rise_config config(int local, unsigned persist)
{
    struct dem_rise_config c = {.local = local, .persist = persist, .max_gap = DEM_RISE_MAX_GAP};
    for (int j = 0; j < DEM_N_TEST_PHASES; j++)
        c.first_test[j] = fmod(0.75 + 0.25 * j, 1.0) == 0 ? 1.0 : fmod(0.75 + 0.25 * j, 1.0);
    return c;
}

/* Feed cycles 0 .. n_cycles at PER a cycle; ratio(c) gives z_l / (2 z_s) with z_s = 5 cm. */
static void run(struct dem_rise *d, double n_cycles, double (*ratio)(double))
{
    for (long i = 0; i <= (long)(n_cycles * PER); i++) {
        double c = (double)i / PER;
        struct dem_rise_sample s = {.time = c * T, .cycle = c, .intruder_z = 10 * ratio(c),
                                    .median_small_z = 5, .local_surface_z = NAN};
        dem_rise_feed(d, &s);
    }
}

static double clean(double c) { return c >= 30 ? 1.2 : 0.5; }

static double fallback(double c)
{
    double ph = c - floor(c);
    int at_test = fabs(ph - 0.75) < 1e-9;
    if (c >= 40)
        return 1.2;
    return at_test && (floor(c) == 10 || floor(c) == 11) ? 1.1 : 0.6;
}

static double floating(double c)
{
    double ph = c - floor(c);
    return fabs(ph - 0.75) < 1e-9 ? 1.03 : 0.97;
}

static void test_clean(void)
{
    struct dem_rise d;
    struct dem_rise_config c = config(0, 1);
    dem_rise_init(&d, &c);
    run(&d, 50, clean);
    struct dem_rise_result r;
    dem_rise_get(&d, &r);
    CHECK(r.rise_cycle == 30.75 && r.rise_cycle_phase[0] == 30.75);
    CHECK(r.rise_cycle_phase[1] == 30.0 && r.rise_cycle_phase[2] == 30.25 &&
          r.rise_cycle_phase[3] == 30.5);
    CHECK(r.rise_time == 30.75 * T && r.threshold_at_rise == 10);
    CHECK_REL(r.rise_speed, 10 / (30.75 * T), 1e-15);
    CHECK(r.rise_cycle_persist == 30.75);
    CHECK(r.frac_above_after == 1.0 && r.n_tests == 50 && r.n_sparse == 0);
    CHECK_REL(r.frac_at_surface, 20.0 / 50.0, 1e-15);
    CHECK(r.max_ratio == 1.2 && r.final_ratio == 1.2);
    /* the median of the last 12 tests passes 1 once 7 of them are above (30, 30.25, ...,
     * 31.5); it is looked at the next phase-0 test, 31.75 */
    CHECK(r.rise_cycle_median == 31.75);
    CHECK(r.t_end == 50 * T && r.cycle_end == 50);
}

static void test_fallback(void)
{
    struct dem_rise d;
    struct dem_rise_config c = config(0, 3);
    dem_rise_init(&d, &c);
    run(&d, 60, fallback);
    struct dem_rise_result r;
    dem_rise_get(&d, &r);
    CHECK(r.rise_cycle == 10.75);       /* M14's first crossing, whatever comes after */
    CHECK(r.rise_cycle_persist == 40.75);
    CHECK(r.rise_cycle_phase[1] == 40.0);
    /* phase-0 tests from 10.75 to 59.75: 50; above: 10, 11 and 40..59 = 22 */
    CHECK_REL(r.frac_above_after, 22.0 / 50.0, 1e-15);
    CHECK(r.rise_cycle_median == 41.75);
    CHECK(r.max_ratio == 1.2);
    printf("fall-back: first crossing %.2f, persist-3 %.2f, median %.2f, frac after %.3f\n",
           r.rise_cycle, r.rise_cycle_persist, r.rise_cycle_median, r.frac_above_after);
    /* the stop rule with persist 3 waits for the persistent rise */
    CHECK(dem_rise_settled(&d));
    struct dem_rise d1;
    dem_rise_init(&d1, &c);
    run(&d1, 12, fallback);
    CHECK(!dem_rise_settled(&d1));
}

static void test_floating(void)
{
    struct dem_rise d;
    struct dem_rise_config c = config(0, 1);
    dem_rise_init(&d, &c);
    run(&d, 40, floating);
    struct dem_rise_result r;
    dem_rise_get(&d, &r);
    CHECK(r.rise_cycle == 0.75 && r.frac_above_after == 1.0);
    CHECK(isnan(r.rise_cycle_phase[1]) && isnan(r.rise_cycle_phase[2]) &&
          isnan(r.rise_cycle_phase[3]));
    CHECK(r.max_ratio == 1.03);
    CHECK(isnan(r.rise_cycle_median)); /* 3 of every 4 tests are below */
    /* settled a whole cycle after the crossing, the other phases never crossing */
    struct dem_rise d1;
    dem_rise_init(&d1, &c);
    run(&d1, 1.7, floating);
    CHECK(!dem_rise_settled(&d1));
    dem_rise_init(&d1, &c);
    run(&d1, 1.75, floating);
    CHECK(dem_rise_settled(&d1));
}

static void test_local(void)
{
    struct dem_rise d;
    struct dem_rise_config c = config(1, 1);
    dem_rise_init(&d, &c);
    for (long i = 0; i <= 20 * PER; i++) {
        double cy = (double)i / PER;
        /* 2 z_s = 10 cm is always below z_l = 8 cm + ...; h_loc = 9 cm until cycle 12, then 7 */
        struct dem_rise_sample s = {.time = cy * T, .cycle = cy, .intruder_z = 8,
                                    .median_small_z = 3, .local_surface_z = cy < 12 ? 9 : 7};
        dem_rise_feed(&d, &s);
    }
    struct dem_rise_result r;
    dem_rise_get(&d, &r);
    CHECK(r.rise_cycle == 12.75 && r.threshold_at_rise == 7);
    CHECK_REL(r.rise_speed, 7 / (12.75 * T), 1e-15);
    CHECK_REL(r.max_ratio, 8.0 / 7.0, 1e-15);
}

static void test_sparse(void)
{
    struct dem_rise d;
    struct dem_rise_config c = config(0, 1);
    dem_rise_init(&d, &c);
    for (long i = 0; i <= 100; i++) { /* every 0.3 cycles, always above */
        double cy = 0.3 * (double)i;
        struct dem_rise_sample s = {.time = cy * T, .cycle = cy, .intruder_z = 20,
                                    .median_small_z = 5, .local_surface_z = NAN};
        dem_rise_feed(&d, &s);
    }
    struct dem_rise_result r;
    dem_rise_get(&d, &r);
    /* a sample within 0.05 cycles after a test phase only where 0.3 i lands on it: 0.3 i - k
     * - 0.75 in [0, 0.05] for i = 15 (4.5 - 0.75 - 3 = 0.75: no) ... the tests that a sample
     * hits exactly: i = 5 (1.5 at phase 0.5: j = 3), i = 25 (7.5), ...; any decided test is
     * at a sample within max_gap */
    CHECK(r.n_sparse > 0);
    CHECK(isnan(r.rise_cycle) || r.rise_cycle - floor(r.rise_cycle) - 0.75 <= DEM_RISE_MAX_GAP);
    printf("sparse: %.0f phase-0 tests decided, %.0f tests too sparse; rise cycle %g\n",
           r.n_tests, r.n_sparse, r.rise_cycle);
    /* a gap bigger than a cycle never decides anything */
    dem_rise_init(&d, &c);
    for (int i = 0; i <= 10; i++) {
        struct dem_rise_sample s = {.time = 1.5 * i * T, .cycle = 1.5 * i + 0.9,
                                    .intruder_z = 20, .median_small_z = 5,
                                    .local_surface_z = NAN};
        dem_rise_feed(&d, &s);
    }
    dem_rise_get(&d, &r);
    CHECK(isnan(r.rise_cycle) && r.n_tests == 0 && r.n_sparse > 10);
}

static void test_sample_choice(void)
{
    /* samples at 0.74 (above) and 0.76 (below): the one at or after 0.75 decides */
    struct dem_rise d;
    struct dem_rise_config c = config(0, 1);
    dem_rise_init(&d, &c);
    const double cy[] = {0.7, 0.74, 0.76, 0.8}, zl[] = {20, 20, 1, 1};
    for (int i = 0; i < 4; i++) {
        struct dem_rise_sample s = {.time = cy[i] * T, .cycle = cy[i], .intruder_z = zl[i],
                                    .median_small_z = 5, .local_surface_z = NAN};
        dem_rise_feed(&d, &s);
    }
    struct dem_rise_result r;
    dem_rise_get(&d, &r);
    CHECK(isnan(r.rise_cycle) && r.n_tests == 1 && r.final_ratio == 0.1);
}

static void test_scene_config(void)
{
    struct dem_scene s;
    dem_scene_defaults(&s);
    s.stop.test_phase = 0.5 * M_PI;
    s.shaking.phase = 0.25 * M_PI;
    s.stop.persist = 4;
    s.stop.surface_rule = DEM_SURFACE_LOCAL;
    struct dem_rise_config c;
    dem_rise_config_of_scene(&s, &c);
    CHECK_REL(c.first_test[0], 0.125, 1e-14);
    CHECK_REL(c.first_test[1], 0.375, 1e-14);
    CHECK_REL(c.first_test[3], 0.875, 1e-14);
    CHECK(c.local == 1 && c.persist == 4 && c.max_gap == DEM_RISE_MAX_GAP);
    s.stop.test_phase = 0; /* phase 0 at t = 0: the first test is a whole cycle later */
    s.shaking.phase = 0;
    dem_rise_config_of_scene(&s, &c);
    CHECK(c.first_test[0] == 1.0);
}

static void test_mean_last_half(void)
{
    const double t[] = {0, 1, 2, 3, 4}, z[] = {100, 100, 1, NAN, 3};
    CHECK(dem_rise_mean_last_half(t, z, 5) == 2.0);
    CHECK(isnan(dem_rise_mean_last_half(t, z, 0)));
}

int main(void)
{
    test_clean();
    test_fallback();
    test_floating();
    test_local();
    test_sparse();
    test_sample_choice();
    test_scene_config();
    test_mean_last_half();
    return test_exit();
}
