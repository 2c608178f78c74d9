/* SPDX-License-Identifier: MIT
 * Rise detection on synthetic series with known answers (M14 §3.1; physics.md §8):
 * a steady rise with an in-cycle wiggle sampled at several phases (the rise cycle moves with the
 * phase exactly as the analytic stroboscopic value says), a run that never surfaces, one that
 * crosses and falls back (the persistence option), one that crosses at the very end (undecided),
 * a compacting bed (z̄_s at the rise enters the speed), final heights, and malformed series,
 * options and samplings that must be refused. */
#include <string.h>

#include "scaling.h"
#include "test.h"

#define TWO_PI 6.283185307179586476925286766559
#define CAP 8192
#define OMEGA 93.915 /* [rad/s] 3 sqrt(980/1), M14's default drive */

typedef double (*height_fn)(double c);

static double time_[CAP], cyc_[CAP], zlv_[CAP], zsv_[CAP];

/* Fill a series sampled per_cycle times a cycle over cycles [c0, c1]. */
static struct scaling_series make(double c0, double c1, size_t per_cycle, height_fn zl,
                                  height_fn zs)
{
    size_t n = (size_t)llround((c1 - c0) * (double)per_cycle) + 1;
    if (n > CAP)
        n = CAP;
    for (size_t i = 0; i < n; i++) {
        cyc_[i] = c0 + (double)i / (double)per_cycle;
        time_[i] = cyc_[i] * TWO_PI / OMEGA;
        zlv_[i] = zl(cyc_[i]);
        zsv_[i] = zs(cyc_[i]);
    }
    struct scaling_series s = {n, time_, cyc_, zlv_, zsv_, OMEGA, NULL};
    return s;
}

static double zs_const(double c)
{
    (void)c;
    return 10.0;
}
static double zl_wiggle(double c)
{
    return 1.3 + 0.25 * c + 3.0 * sin(TWO_PI * c);
}

/* A rise with a ±3 cm wiggle in the cycle: the stroboscopic height depends on the phase. */
static void test_phases(void)
{
    const double phases[] = {0, TWO_PI / 4, TWO_PI / 2, 3 * TWO_PI / 4, TWO_PI * 7 / 40, 1.0};
    struct scaling_series s = make(0, 150, 40, zl_wiggle, zs_const);
    for (size_t p = 0; p < sizeof phases / sizeof phases[0]; p++) {
        double phi = phases[p], frac = phi / TWO_PI;
        long want = -1;
        double margin = INFINITY;
        for (long k = 1; k <= 149; k++) {
            double z = zl_wiggle((double)k + frac);
            margin = fmin(margin, fabs(z - 20.0));
            if (want < 0 && z > 20.0)
                want = k;
        }
        /* Grid phases are sampled exactly; elsewhere the interpolation error at 40 samples per
         * cycle is < 3 (2π/40)²/8 = 0.01 cm, so the analytic answer must clear it. */
        int on_grid = fabs(frac * 40 - round(frac * 40)) < 1e-9;
        CHECK(want > 0 && margin > (on_grid ? 1e-6 : 0.02));
        struct scaling_rise_options o;
        scaling_rise_options_init(&o);
        o.sample_phase = phi;
        struct scaling_rise r;
        struct dem_error err = {0};
        CHECK(scaling_rise_measure(&s, &o, &r, &err) == SCALING_OK);
        CHECK(r.verdict == SCALING_VERDICT_YES);
        CHECK(r.rise_cycle == want);
        CHECK(r.first_crossing == want && r.n_fallbacks == 0);
        CHECK_REL(r.rise_time, (double)want * TWO_PI / OMEGA, 1e-14);
        CHECK_REL(r.rise_speed, 20.0 / r.rise_time, 1e-14);
        CHECK_REL(r.median_small_z_at_rise, 10.0, 1e-14);
        CHECK_ABS(r.intruder_z_at_rise, zl_wiggle((double)want + frac), 0.01);
        CHECK(r.sample_phase == phi && r.first_sampled == 1);
        CHECK(strncmp(r.verdict_text, "BNE:", 4) == 0);
        printf("phase %.4f rad: rise cycle %g (%s)\n", phi, r.rise_cycle, r.verdict_text);
    }
    /* The analytic answers at the four quarter phases, 1.3 + 0.25 (k + φ/2π) + 3 sin φ > 20. */
    const long quarter[] = {75, 63, 75, 87};
    for (int q = 0; q < 4; q++) {
        struct scaling_rise_options o;
        scaling_rise_options_init(&o);
        o.sample_phase = q * TWO_PI / 4;
        struct scaling_rise r;
        CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
        CHECK(r.rise_cycle == quarter[q]);
    }
}

static double zl_low(double c)
{
    return 5.0 + 2.0 * sin(TWO_PI * c);
}

static void test_never(void)
{
    struct scaling_series s = make(0, 150, 20, zl_low, zs_const);
    struct scaling_rise_options o;
    scaling_rise_options_init(&o);
    o.sample_phase = TWO_PI / 4;
    struct scaling_rise r;
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    CHECK(r.verdict == SCALING_VERDICT_NO);
    CHECK(r.rise_cycle == -1 && r.first_crossing == -1 && r.n_fallbacks == 0);
    CHECK(r.rise_time == 0 && r.rise_speed == 0);
    CHECK_REL(r.max_ratio, 7.0 / 20.0, 1e-12);
    CHECK(r.last_sampled == 149 && !r.has_final); /* cycle 150.25 is past the end */
    CHECK(strncmp(r.verdict_text, "no BNE:", 7) == 0);
    printf("%s\n", r.verdict_text);
}

/* Above the threshold in cycles [30, 33), [45, 47) and from 60 on. */
static double zl_fallback(double c)
{
    double k = floor(c + 1e-9);
    return ((k >= 30 && k < 33) || (k >= 45 && k < 47) || k >= 60) ? 25.0 : 15.0;
}

static void test_fallback(void)
{
    struct scaling_series s = make(0, 100, 20, zl_fallback, zs_const);
    const struct {
        unsigned persist;
        long rise;
        size_t fallbacks;
    } table[] = {{1, 30, 0}, {2, 30, 0}, {3, 30, 0}, {4, 60, 2}, {5, 60, 2}, {41, 60, 2}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        struct scaling_rise_options o;
        scaling_rise_options_init(&o);
        o.n_persist = table[i].persist;
        struct scaling_rise r;
        CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
        CHECK(r.verdict == SCALING_VERDICT_YES);
        CHECK(r.rise_cycle == table[i].rise);
        CHECK(r.first_crossing == 30);
        CHECK(r.n_fallbacks == table[i].fallbacks);
        CHECK(r.n_persist == table[i].persist);
        CHECK_REL(r.rise_speed, 20.0 / ((double)table[i].rise * TWO_PI / OMEGA), 1e-14);
    }
    /* Needing 42 cycles from 60 to 100 (41 of them) cannot be met: undecided, not NO. */
    struct scaling_rise_options o;
    scaling_rise_options_init(&o);
    o.n_persist = 42;
    struct scaling_rise r;
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    CHECK(r.verdict == SCALING_VERDICT_UNDECIDED && r.rise_cycle == -1);
    CHECK(r.n_fallbacks == 2 && r.first_crossing == 30);
    CHECK(strncmp(r.verdict_text, "undecided:", 10) == 0 && strstr(r.verdict_text, "from 60"));
    printf("%s\n", r.verdict_text);
}

static double zl_late(double c)
{
    return c >= 98 - 1e-9 ? 25.0 : 15.0;
}

static void test_undecided(void)
{
    struct scaling_series s = make(0, 100, 10, zl_late, zs_const);
    struct scaling_rise_options o;
    scaling_rise_options_init(&o);
    struct scaling_rise r;
    o.n_persist = 5;
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    CHECK(r.verdict == SCALING_VERDICT_UNDECIDED && r.first_crossing == 98);
    CHECK(r.rise_cycle == -1 && r.n_fallbacks == 0);
    o.n_persist = 3;
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    CHECK(r.verdict == SCALING_VERDICT_YES && r.rise_cycle == 98);
    CHECK(strcmp(scaling_verdict_str(SCALING_VERDICT_UNDECIDED), "undecided") == 0);
    CHECK(strcmp(scaling_verdict_str(SCALING_VERDICT_YES), "BNE") == 0);
}

static double zs_compact(double c)
{
    return 11.0 - 0.01 * c;
}
static double zl_lin(double c)
{
    return 2.0 + 0.3 * c;
}

static void test_compacting_bed_and_final(void)
{
    struct scaling_series s = make(0, 150, 10, zl_lin, zs_compact);
    struct scaling_rise r;
    struct scaling_rise_options o;
    scaling_rise_options_init(&o);
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    /* 2 + 0.3k > 22 - 0.02k  <=>  k > 62.5 */
    CHECK(r.rise_cycle == 63);
    CHECK_REL(r.median_small_z_at_rise, 11.0 - 0.63, 1e-12);
    CHECK_REL(r.rise_speed, 2 * (11.0 - 0.63) / (63 * TWO_PI / OMEGA), 1e-12);
    CHECK(r.has_final && r.final_cycle == 150);
    CHECK_REL(r.final_intruder_z, 2.0 + 45.0, 1e-12);
    CHECK_REL(r.final_ratio, 47.0 / (2 * 9.5), 1e-12);
    o.final_cycle = 100;
    o.sample_phase = TWO_PI / 2; /* c = 100.5 */
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    CHECK(r.has_final && r.final_cycle == 100);
    CHECK_REL(r.final_intruder_z, 2.0 + 0.3 * 100.5, 1e-12);
    CHECK_REL(r.final_median_small_z, 11.0 - 1.005, 1e-12);
    o.final_cycle = 0; /* the last sampled cycle, 149 at phase π */
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    CHECK(r.has_final && r.final_cycle == 149 && r.last_sampled == 149);
    o.final_cycle = 400;
    CHECK(scaling_rise_measure(&s, &o, &r, NULL) == SCALING_OK);
    CHECK(!r.has_final && r.final_cycle == -1 && r.final_intruder_z == 0);

    /* The strobe gives the same samples. */
    double kc[200], kz[200], ks[200];
    size_t n = 0;
    scaling_rise_options_init(&o);
    o.sample_phase = 1.0;
    CHECK(scaling_series_strobe(&s, &o, 200, kc, kz, ks, &n, NULL) == SCALING_OK);
    CHECK(n == 149 && kc[0] == 1 && kc[n - 1] == 149);
    CHECK_REL(kz[9], zl_lin(10 + 1.0 / TWO_PI), 1e-12);
    CHECK_REL(ks[9], zs_compact(10 + 1.0 / TWO_PI), 1e-12);
    CHECK(scaling_series_strobe(&s, &o, 5, kc, kz, NULL, &n, NULL) == SCALING_OK && n == 5);
}

/* Once per cycle at phase 0: exact there, refused elsewhere unless max_gap allows it. */
static void test_coarse_sampling_and_ranges(void)
{
    struct scaling_series s = make(0, 150, 1, zl_lin, zs_compact);
    struct scaling_rise_options o;
    scaling_rise_options_init(&o);
    struct scaling_rise r;
    struct dem_error err = {0};
    CHECK(scaling_rise_measure(&s, &o, &r, &err) == SCALING_OK && r.rise_cycle == 63);
    o.sample_phase = TWO_PI / 2;
    CHECK(scaling_rise_measure(&s, &o, &r, &err) == SCALING_ERR_SAMPLING);
    CHECK(err.status == SCALING_ERR_SAMPLING && strstr(err.message, "max_gap"));
    o.max_gap = 1.5;
    o.sample_phase = 1.0; /* 0.32 (k + 1/2π) > 20  <=>  k > 62.34 */
    CHECK(scaling_rise_measure(&s, &o, &r, &err) == SCALING_OK);
    CHECK(r.rise_cycle == 63);

    /* A series that starts mid-run. */
    struct scaling_series late = make(10.3, 80, 20, zl_lin, zs_compact);
    scaling_rise_options_init(&o);
    CHECK(scaling_rise_measure(&late, &o, &r, &err) == SCALING_OK);
    CHECK(r.first_sampled == 11 && r.last_sampled == 80 && r.rise_cycle == 63);
    o.first_cycle = 70;
    CHECK(scaling_rise_measure(&late, &o, &r, &err) == SCALING_OK);
    CHECK(r.first_sampled == 70 && r.rise_cycle == 70 && r.first_crossing == 70);

    /* Shorter than one cycle: nothing to sample. */
    struct scaling_series brief = make(0, 0.9, 20, zl_lin, zs_compact);
    scaling_rise_options_init(&o);
    CHECK(scaling_rise_measure(&brief, &o, &r, &err) == SCALING_ERR_RANGE);
    CHECK(strlen(err.message) > 10);
}

static void test_refusals(void)
{
    struct scaling_series s = make(0, 20, 10, zl_lin, zs_compact);
    struct scaling_rise r;
    struct dem_error err = {0};
    struct scaling_rise_options o;

    /* Options out of range. */
    const struct {
        double phase, gap;
        unsigned persist;
        long first, final;
    } bad_opts[] = {{TWO_PI, 0.25, 1, 1, 150}, {-0.1, 0.25, 1, 1, 150}, {NAN, 0.25, 1, 1, 150},
                    {0, 0, 1, 1, 150},         {0, NAN, 1, 1, 150},     {0, 0.25, 0, 1, 150},
                    {0, 0.25, 1, 0, 150},      {0, 0.25, 1, 1, -1}};
    for (size_t i = 0; i < sizeof bad_opts / sizeof bad_opts[0]; i++) {
        o.sample_phase = bad_opts[i].phase;
        o.max_gap = bad_opts[i].gap;
        o.n_persist = bad_opts[i].persist;
        o.first_cycle = bad_opts[i].first;
        o.final_cycle = bad_opts[i].final;
        CHECK(scaling_rise_measure(&s, &o, &r, &err) == SCALING_ERR_INVALID);
        CHECK(strlen(err.message) > 10);
    }
    /* Malformed series: each mutation must be refused, then undone. */
    CHECK(scaling_rise_measure(&s, NULL, &r, &err) == SCALING_OK);
    double keep;
    keep = cyc_[5];
    cyc_[5] = cyc_[4]; /* an integer-like repeated cycle */
    CHECK(scaling_rise_measure(&s, NULL, &r, &err) == SCALING_ERR_SERIES);
    CHECK(strstr(err.message, "cycle must increase strictly") != NULL);
    cyc_[5] = keep;
    keep = zsv_[7];
    zsv_[7] = 0;
    CHECK(scaling_rise_measure(&s, NULL, &r, &err) == SCALING_ERR_SERIES);
    zsv_[7] = keep;
    keep = zlv_[3];
    zlv_[3] = NAN;
    CHECK(scaling_rise_measure(&s, NULL, &r, &err) == SCALING_ERR_SERIES);
    zlv_[3] = keep;
    keep = time_[9];
    time_[9] = time_[8];
    CHECK(scaling_rise_measure(&s, NULL, &r, &err) == SCALING_ERR_SERIES);
    time_[9] = keep;
    struct scaling_series w = s;
    w.omega = 2 * OMEGA; /* cycle no longer omega t / 2π */
    CHECK(scaling_rise_measure(&w, NULL, &r, &err) == SCALING_ERR_SERIES);
    CHECK(strstr(err.message, "omega") != NULL);
    w.omega = 0;
    CHECK(scaling_rise_measure(&w, NULL, &r, &err) == SCALING_ERR_SERIES);
    w = s;
    w.n = 1;
    CHECK(scaling_rise_measure(&w, NULL, &r, &err) == SCALING_ERR_SERIES);
    w = s;
    w.cycle = NULL;
    CHECK(scaling_rise_measure(&w, NULL, &r, &err) == SCALING_ERR_NULL);
    CHECK(scaling_rise_measure(NULL, NULL, &r, &err) == SCALING_ERR_NULL);
    CHECK(scaling_rise_measure(&s, NULL, NULL, &err) == SCALING_ERR_NULL);
    CHECK(scaling_rise_measure(&s, NULL, &r, &err) == SCALING_OK && err.message[0] == '\0');
}

int main(void)
{
    test_phases();
    test_never();
    test_fallback();
    test_undecided();
    test_compacting_bed_and_final();
    test_coarse_sampling_and_ranges();
    test_refusals();
    return test_exit();
}
