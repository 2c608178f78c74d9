/* SPDX-License-Identifier: MIT
 * Surfacing against the local free surface, and the rise with persistence (issue 14), on
 * synthetic series whose answers are known:
 *  - a run whose intruder crosses the local surface h_loc = 7 cm but not 2 z̄_s = 8 cm in some
 *    cycles, both in others: the first crossing and the first cycle starting P consecutive
 *    crossings, P = 1 and 3, under both rules, with the fall-backs counted and the rise speed
 *    taken with the rule's own depth (h_loc or 2 z̄_s);
 *  - linear heights sampled off the test phase: the interpolated h_loc gives the analytic
 *    crossing cycle;
 *  - a run that ends inside a streak (undecided), and the refusals (no surface_z, a non-finite
 *    one, an unknown rule). */
#include <string.h>

#include "scaling.h"
#include "test.h"

#define TWO_PI 6.283185307179586476925286766559
#define OMEGA 93.915
#define CAP 4096

static double tim_[CAP], c_[CAP], zl_[CAP], zs_[CAP], h_[CAP];

/* the intruder height at the test of cycle k (piecewise constant over each cycle) */
static double zl_steps(long k)
{
    if (k == 5)
        return 9; /* both rules: one cycle */
    if (k == 10 || k == 11)
        return 7.5; /* above h_loc = 7, under 2 z̄_s = 8: two cycles */
    if (k >= 14 && k <= 16)
        return 7.5; /* three cycles, local only */
    if (k >= 20)
        return 9; /* both, to the end */
    return 5;
}

/* n samples per cycle over cycles 0 .. n_cycles, test phase 3 pi/2 (c_k = k + 0.75) */
static struct scaling_series steps_series(int per_cycle, double n_cycles)
{
    size_t n = (size_t)(per_cycle * n_cycles) + 1;
    for (size_t i = 0; i < n && i < CAP; i++) {
        c_[i] = (double)i / per_cycle;
        tim_[i] = c_[i] * TWO_PI / OMEGA;
        zl_[i] = zl_steps((long)floor(c_[i] - 0.25)); /* cycle k's window [k + 0.25, k + 1.25) */
        zs_[i] = 4;
        h_[i] = 7;
    }
    return (struct scaling_series){n, tim_, c_, zl_, zs_, OMEGA, h_};
}

static struct scaling_rise measure(const struct scaling_series *s, enum scaling_surface_rule rule,
                                   unsigned persist)
{
    struct scaling_rise_options o;
    scaling_rise_options_init(&o);
    o.sample_phase = 1.5 * M_PI;
    o.n_persist = persist;
    o.surface_rule = rule;
    o.final_cycle = 0;
    struct scaling_rise r;
    struct dem_error e = {0};
    enum scaling_status st = scaling_rise_measure(s, &o, &r, &e);
    if (st)
        printf("measure: %s\n", e.message);
    CHECK(st == SCALING_OK);
    return r;
}

int main(void)
{
    const double T = TWO_PI / OMEGA;
    struct scaling_series s = steps_series(20, 30);
    /* local rule: crossings at 5, 10-11, 14-16, 20-29 */
    struct scaling_rise r = measure(&s, SCALING_SURFACE_LOCAL, 1);
    CHECK(r.first_crossing == 5 && r.rise_cycle == 5 && r.n_fallbacks == 0);
    CHECK(r.verdict == SCALING_VERDICT_YES);
    CHECK_REL(r.rise_speed, 7 / (5 * T), 1e-12);
    CHECK_ABS(r.threshold_at_rise, 7, 0);
    CHECK(strstr(r.verdict_text, "h_loc") != NULL);
    r = measure(&s, SCALING_SURFACE_LOCAL, 3);
    printf("local, persist 3: %s\n", r.verdict_text);
    CHECK(r.first_crossing == 5 && r.rise_cycle == 14 && r.n_fallbacks == 2);
    CHECK_REL(r.rise_speed, 7 / (14 * T), 1e-12);
    CHECK_REL(r.final_ratio, 9 / 7.0, 1e-12);
    CHECK_ABS(r.final_threshold, 7, 0);
    r = measure(&s, SCALING_SURFACE_LOCAL, 11);
    CHECK(r.first_crossing == 5 && r.rise_cycle == -1 && r.verdict == SCALING_VERDICT_UNDECIDED);
    r = measure(&s, SCALING_SURFACE_LOCAL, 10); /* 20..29: exactly ten */
    CHECK(r.rise_cycle == 20 && r.verdict == SCALING_VERDICT_YES && r.n_fallbacks == 3);
    /* median rule on the same run: crossings at 5 and 20-29 */
    r = measure(&s, SCALING_SURFACE_MEDIAN, 1);
    CHECK(r.first_crossing == 5 && r.rise_cycle == 5);
    CHECK_REL(r.rise_speed, 8 / (5 * T), 1e-12);
    r = measure(&s, SCALING_SURFACE_MEDIAN, 3);
    CHECK(r.first_crossing == 5 && r.rise_cycle == 20 && r.n_fallbacks == 1);
    CHECK_REL(r.rise_speed, 8 / (20 * T), 1e-12);
    CHECK_ABS(r.threshold_at_rise, 8, 0);
    CHECK(strstr(r.verdict_text, "2*median") != NULL);
    /* the median rule ignores surface_z: NULL gives the same */
    s.surface_z = NULL;
    struct scaling_rise r2 = measure(&s, SCALING_SURFACE_MEDIAN, 3);
    CHECK(r2.rise_cycle == 20 && r2.rise_speed == r.rise_speed);

    /* linear heights, sampled 5 times a cycle (c_k = k + 0.75 falls between samples):
     * z_l = 5 + 0.2 c, h_loc = 6 + 0.1 c -> crossing where c > 10: k = 10 (c = 10.75);
     * z̄_s = 4 -> 2 z̄_s = 8, crossing where c > 15: k = 15 */
    size_t n = 5 * 40 + 1;
    for (size_t i = 0; i < n; i++) {
        c_[i] = i / 5.0;
        tim_[i] = c_[i] * TWO_PI / OMEGA;
        zl_[i] = 5 + 0.2 * c_[i];
        zs_[i] = 4;
        h_[i] = 6 + 0.1 * c_[i];
    }
    struct scaling_series lin = {n, tim_, c_, zl_, zs_, OMEGA, h_};
    r = measure(&lin, SCALING_SURFACE_LOCAL, 1);
    CHECK(r.rise_cycle == 10);
    CHECK_REL(r.threshold_at_rise, 6 + 0.1 * 10.75, 1e-12);
    CHECK_REL(r.intruder_z_at_rise, 5 + 0.2 * 10.75, 1e-12);
    r = measure(&lin, SCALING_SURFACE_MEDIAN, 1);
    CHECK(r.rise_cycle == 15);

    /* refusals */
    struct scaling_rise_options o;
    scaling_rise_options_init(&o);
    CHECK(o.surface_rule == SCALING_SURFACE_MEDIAN);
    o.surface_rule = SCALING_SURFACE_LOCAL;
    struct dem_error e = {0};
    lin.surface_z = NULL;
    CHECK(scaling_rise_measure(&lin, &o, &r, &e) == SCALING_ERR_NULL);
    printf("no surface_z: %s\n", e.message);
    lin.surface_z = h_;
    h_[7] = NAN;
    CHECK(scaling_rise_measure(&lin, &o, &r, &e) == SCALING_ERR_SERIES);
    CHECK(strstr(e.message, "surface_z[7]") != NULL);
    o.surface_rule = (enum scaling_surface_rule)7;
    CHECK(scaling_rise_measure(&lin, &o, &r, &e) == SCALING_ERR_INVALID);
    return test_exit();
}
