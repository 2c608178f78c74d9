/* SPDX-License-Identifier: MIT
 * Statistics over seeds: scaling_stats_compute() on a textbook table, and an ensemble of six
 * synthetic runs (four that surface at cycles 90, 92, 94, 100, one that never does, one that
 * crosses at the very end with a persistence of 3) summarised with the unsurfaced runs counted,
 * kept out of the rise statistics, and entering the censored lower bound at last cycle + 1. */
#include <string.h>

#include "scaling.h"
#include "test.h"

#define TWO_PI 6.283185307179586476925286766559
#define OMEGA 93.915

/* A run whose intruder jumps above 2 z̄_s = 20 cm (15 -> 25 cm) at cycle rise_at (never if
 * rise_at < 0), sampled once a cycle to cycle 150, as the rise the pipelines hand the library
 * (core's detector's numbers, sp_rise_of_detector); persist 3 with a jump at 149 leaves the
 * rise undecided (two of three cycles). */
static void run(long rise_at, unsigned persist, struct scaling_rise *r)
{
    memset(r, 0, sizeof *r);
    r->final_cycle = r->pending_from = -1;
    r->rise_cycle = -1;
    r->n_persist = persist;
    r->first_sampled = 1;
    r->last_sampled = 150;
    r->has_final = 1;
    r->final_cycle = 150;
    int rose = rise_at >= 0;
    r->max_ratio = r->final_ratio = rose ? 1.25 : 0.75;
    if (!rose) {
        r->verdict = SCALING_VERDICT_NO;
    } else if (rise_at + (long)persist - 1 > 150) {
        r->verdict = SCALING_VERDICT_UNDECIDED;
        r->pending_from = rise_at;
    } else {
        r->verdict = SCALING_VERDICT_YES;
        r->rise_cycle = (double)rise_at;
        r->rise_time = (double)rise_at * TWO_PI / OMEGA;
        r->threshold_at_rise = 20;
        r->rise_speed = 20 / r->rise_time;
    }
    scaling_rise_describe(r);
}

static void test_stats(void)
{
    const double x[] = {2, 4, 4, 4, 5, 5, 7, 9};
    struct scaling_stats st;
    struct dem_error err = {0};
    CHECK(scaling_stats_compute(x, 8, &st, &err) == SCALING_OK);
    CHECK(st.n == 8);
    CHECK_REL(st.mean, 5.0, 1e-15);
    CHECK_REL(st.sd, sqrt(32.0 / 7.0), 1e-14);
    CHECK_REL(st.se, sqrt(32.0 / 7.0) / sqrt(8.0), 1e-14);
    CHECK(st.min == 2 && st.max == 9);
    CHECK(scaling_stats_compute(x, 1, &st, &err) == SCALING_ERR_TOO_FEW);
    CHECK(strlen(err.message) > 10);
    const double bad[] = {1, NAN, 3};
    CHECK(scaling_stats_compute(bad, 3, &st, &err) == SCALING_ERR_INVALID);
    CHECK(scaling_stats_compute(NULL, 3, &st, &err) == SCALING_ERR_NULL);
}

static void test_ensemble(void)
{
    struct scaling_rise r[6];
    run(90, 3, &r[0]);
    run(92, 3, &r[1]);
    run(94, 3, &r[2]);
    run(100, 3, &r[3]);
    run(-1, 3, &r[4]);  /* never */
    run(149, 3, &r[5]); /* 149, 150: two of three cycles */
    CHECK(r[4].verdict == SCALING_VERDICT_NO && r[5].verdict == SCALING_VERDICT_UNDECIDED);
    struct scaling_ensemble e;
    struct dem_error err = {0};
    CHECK(scaling_ensemble_compute(r, 6, &e, &err) == SCALING_OK);
    CHECK(e.n_runs == 6 && e.n_surfaced == 4 && e.n_no == 1 && e.n_undecided == 1);
    CHECK_REL(e.fraction_surfaced, 4.0 / 6.0, 1e-15);
    CHECK(e.rise_cycle.n == 4);
    CHECK_REL(e.rise_cycle.mean, 94.0, 1e-15);
    CHECK_REL(e.rise_cycle.sd, sqrt(56.0 / 3.0), 1e-14);
    CHECK_REL(e.rise_cycle.se, sqrt(56.0 / 3.0) / 2.0, 1e-14);
    CHECK(e.rise_cycle.min == 90 && e.rise_cycle.max == 100);
    CHECK_REL(e.rise_time.mean, 94.0 * TWO_PI / OMEGA, 1e-14);
    double vs = 0;
    for (int i = 0; i < 4; i++)
        vs += 20.0 / (r[i].rise_cycle * TWO_PI / OMEGA) / 4.0;
    CHECK_REL(e.rise_speed.mean, vs, 1e-14);
    CHECK_REL(e.rise_cycle_lower, (90 + 92 + 94 + 100 + 151 + 151) / 6.0, 1e-14);
    /* the same bound as statistics over every run: values 90 92 94 100 151 151 */
    CHECK(e.rise_cycle_censored.n == 6);
    CHECK_REL(e.rise_cycle_censored.mean, e.rise_cycle_lower, 1e-15);
    {
        const double v[6] = {90, 92, 94, 100, 151, 151};
        double m = 678.0 / 6.0, ss = 0;
        for (int i = 0; i < 6; i++)
            ss += (v[i] - m) * (v[i] - m);
        CHECK_REL(e.rise_cycle_censored.sd, sqrt(ss / 5.0), 1e-13);
        CHECK_REL(e.rise_cycle_censored.se, sqrt(ss / 5.0) / sqrt(6.0), 1e-13);
        CHECK(e.rise_cycle_censored.min == 90 && e.rise_cycle_censored.max == 151);
    }
    CHECK(e.final_ratio.n == 6);
    CHECK_REL(e.final_ratio.mean, (5 * 1.25 + 0.75) / 6.0, 1e-14);
    MEASURE("ensemble: mean rise cycle of surfaced runs", e.rise_cycle.mean, "cycles");
    MEASURE("ensemble: censored lower bound over all runs", e.rise_cycle_lower, "cycles");

    /* One surfaced run: mean defined, sd and se not. None surfaced: all NaN, still counted. */
    CHECK(scaling_ensemble_compute(r + 3, 2, &e, &err) == SCALING_OK);
    CHECK(e.n_surfaced == 1 && e.rise_cycle.mean == 100 && isnan(e.rise_cycle.sd) &&
          isnan(e.rise_cycle.se));
    CHECK(scaling_ensemble_compute(r + 4, 2, &e, &err) == SCALING_OK);
    CHECK(e.n_surfaced == 0 && e.rise_cycle.n == 0 && isnan(e.rise_cycle.mean));
    CHECK(e.fraction_surfaced == 0 && e.rise_cycle_lower == 151);
    CHECK(e.rise_cycle_censored.n == 2 && e.rise_cycle_censored.mean == 151 &&
          e.rise_cycle_censored.sd == 0);

    /* Refusals. */
    CHECK(scaling_ensemble_compute(r, 0, &e, &err) == SCALING_ERR_TOO_FEW);
    CHECK(scaling_ensemble_compute(NULL, 3, &e, &err) == SCALING_ERR_NULL);
    struct scaling_rise junk;
    memset(&junk, 0xff, sizeof junk);
    CHECK(scaling_ensemble_compute(&junk, 1, &e, &err) == SCALING_ERR_INVALID);
    junk = r[0];
    junk.rise_time = 0;
    CHECK(scaling_ensemble_compute(&junk, 1, &e, &err) == SCALING_ERR_INVALID);
    CHECK(strstr(err.message, "runs[0]") != NULL);
}

int main(void)
{
    test_stats();
    test_ensemble();
    return test_exit();
}
