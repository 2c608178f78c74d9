/* SPDX-License-Identifier: MIT
 * The whole analysis chain the `regolith scaling` pipeline will run, on synthetic runs with a known
 * law: rises (as core's rise detector hands them over) -> scaling_ensemble_compute -> fits.
 *  - critical speed: at Ã = 1 and ṽ_osc = 1.2 ... 4 (ω = ṽ sqrt(a_g/d_s)), five seeds each, the
 *    intruder rises at v = 0.8 (ṽ - 1) cm/s · (1 + 0.1 ε) through a bed of 2 z̄_s = 20 cm; at
 *    ṽ = 1.2 some runs do not surface within 600 cycles and must be counted, not averaged; the
 *    fitted ṽ_c must be within 3 se of 1;
 *  - gravity: at (ω̃, Ã) = (3, 1) in the six gravities of L1, v = 0.1 sqrt(a_g) (1 + 0.05 ε):
 *    the rise cycle is then the same in every gravity (the scaling M14 §3.5 rests on) and the
 *    fitted β must be within 3 se of 1/2. */
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "scaling.h"
#include "test.h"

#define TWO_PI 6.283185307179586476925286766559
#define CYCLES 600
#define SEEDS 5

/* One run: the intruder climbs linearly from 1.5 cm to 2 z̄_s = 20 cm in rise_s seconds, tested
 * once a cycle (cycles k = 1 .. CYCLES at phase 0): the rise the pipelines hand the library
 * (core's detector's first crossing, sp_rise_of_detector) is the first k with k 2 pi / omega >
 * rise_s, the rise speed 20 cm over that time; none within CYCLES: not surfaced. */
static void run(double omega, double rise_s, struct scaling_rise *r)
{
    memset(r, 0, sizeof *r);
    r->final_cycle = r->pending_from = -1;
    r->rise_cycle = -1;
    r->n_persist = 1;
    r->first_sampled = 1;
    r->last_sampled = CYCLES;
    r->has_final = 1;
    r->final_cycle = CYCLES;
    r->final_ratio = (1.5 + 18.5 * (CYCLES * TWO_PI / omega) / rise_s) / 20.0;
    double k = floor(rise_s * omega / TWO_PI) + 1;
    if (k > CYCLES) {
        r->verdict = SCALING_VERDICT_NO;
        r->max_ratio = r->final_ratio;
    } else {
        r->verdict = SCALING_VERDICT_YES;
        r->rise_cycle = k;
        r->rise_time = k * TWO_PI / omega;
        r->threshold_at_rise = 20;
        r->rise_speed = 20 / r->rise_time;
        r->max_ratio = r->final_ratio;
    }
    scaling_rise_describe(r);
}

static void test_critical_speed(gsl_rng *rng)
{
    enum { NV = 7 };
    const double v_osc[NV] = {1.2, 1.5, 2, 2.5, 3, 3.5, 4};
    double x[NV], y[NV], se[NV];
    size_t m = 0, unsurfaced = 0;
    for (size_t j = 0; j < NV; j++) {
        double A, omega;
        CHECK(scaling_shaking_from_groups(1.0, v_osc[j], 980.0, 1.0, &A, &omega, NULL) ==
              SCALING_OK);
        struct scaling_groups g;
        CHECK(scaling_groups_compute(A, omega, 980.0, 1.0, &g, NULL) == SCALING_OK);
        CHECK_REL(g.v_osc_t, v_osc[j], 1e-14);
        struct scaling_rise r[SEEDS];
        for (int k = 0; k < SEEDS; k++) {
            double v = 0.8 * (v_osc[j] - 1.0) * (1 + 0.1 * gsl_ran_gaussian(rng, 1.0));
            run(omega, 20.0 / v, &r[k]);
        }
        struct scaling_ensemble e;
        CHECK(scaling_ensemble_compute(r, SEEDS, &e, NULL) == SCALING_OK);
        CHECK(e.n_surfaced + e.n_no + e.n_undecided == SEEDS);
        unsurfaced += e.n_no + e.n_undecided;
        printf("v_osc %.1f: %zu/%d surfaced, rise cycle %.1f +- %.1f, speed %.4f +- %.4f cm/s\n",
               v_osc[j], e.n_surfaced, SEEDS, e.rise_cycle.mean, e.rise_cycle.sd, e.rise_speed.mean,
               e.rise_speed.se);
        if (e.n_surfaced < SEEDS) {
            if (e.n_surfaced == 0)
                CHECK(e.rise_cycle_lower == CYCLES + 1 && isnan(e.rise_cycle.mean));
            else
                CHECK(e.rise_cycle_lower > e.rise_cycle.mean);
            continue; /* a point biased by its unsurfaced runs is not fitted */
        }
        x[m] = v_osc[j];
        y[m] = e.rise_speed.mean;
        se[m] = e.rise_speed.se;
        m++;
    }
    /* ṽ = 1.2: v = 0.16 cm/s needs 20/0.16 s = 747 cycles > 600. */
    CHECK(unsurfaced >= 3);
    CHECK(m == NV - 1);
    struct scaling_crossing cr;
    struct dem_error err = {0};
    CHECK(scaling_fit_crossing(x, y, se, m, &cr, &err) == SCALING_OK);
    MEASURE("chain: fitted v_c (truth 1)", cr.value, "");
    MEASURE("chain: se(v_c)", cr.se, "");
    MEASURE("chain: Birge-scaled se(v_c)", cr.se_scaled, "");
    MEASURE("chain: chi2/dof", cr.line.chisq_dof, "");
    CHECK(fabs(cr.value - 1.0) <= 3 * cr.se_scaled);
    CHECK(cr.se > 0.005 && cr.se < 0.3);
    CHECK_REL(cr.line.c1, 0.8, 0.25);
}

static void test_gravity(gsl_rng *rng)
{
    enum { NB = 6 };
    const double a_g[NB] = {980, 162, 28, 6.5, 0.59, 0.0086};
    double y[NB], se[NB];
    double cycle0 = 0;
    for (size_t j = 0; j < NB; j++) {
        double A, omega;
        CHECK(scaling_shaking_from_groups(1.0, 3.0, a_g[j], 1.0, &A, &omega, NULL) == SCALING_OK);
        struct scaling_rise r[SEEDS];
        for (int k = 0; k < SEEDS; k++) {
            double v = 0.1 * sqrt(a_g[j]) * (1 + 0.05 * gsl_ran_gaussian(rng, 1.0));
            run(omega, 20.0 / v, &r[k]);
        }
        struct scaling_ensemble e;
        CHECK(scaling_ensemble_compute(r, SEEDS, &e, NULL) == SCALING_OK);
        CHECK(e.n_surfaced == SEEDS);
        /* Same dimensionless experiment: about 20·3/(2π·0.1) = 95.5 cycles in every gravity. */
        if (j == 0)
            cycle0 = e.rise_cycle.mean;
        CHECK(fabs(e.rise_cycle.mean - 95.5) < 10);
        printf("a_g %g: rise cycle %.1f (Earth %.1f), speed %.4g +- %.2g cm/s\n", a_g[j],
               e.rise_cycle.mean, cycle0, e.rise_speed.mean, e.rise_speed.se);
        y[j] = e.rise_speed.mean;
        se[j] = e.rise_speed.se;
    }
    struct scaling_power_law law;
    CHECK(scaling_fit_power_law(a_g, y, se, NB, 1.0, &law, NULL) == SCALING_OK);
    MEASURE("chain: fitted beta (truth 0.5)", law.beta, "");
    MEASURE("chain: se(beta)", law.beta_se, "");
    CHECK(fabs(law.beta - 0.5) <= 3 * law.beta_se_scaled);
    CHECK(fabs(law.prefactor - 0.1) <= 3 * law.prefactor_se * law.beta_se_scaled / law.beta_se);
}

int main(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 14);
    test_critical_speed(rng);
    test_gravity(rng);
    gsl_rng_free(rng);
    return test_exit();
}
