/* SPDX-License-Identifier: MIT
 * The rise detector: one state machine over a run's observation samples, fed in time order,
 * that both the online stop of a shaking run (core/sim/run.c, fed each observation as it is
 * taken) and every table (fed the run file's /observables, dem_rise_of_runfile) use, so that
 * the two agree by construction. No I/O, no allocation: the state is a plain struct.
 *
 * Samples. Each is (time t [s], cycle c = omega t / 2 pi, z_l, z_s, h_loc): the intruder height
 * and the median small-sphere height above the floor [cm] and, with [stop] surface_rule =
 * local, the local free surface h_loc [cm] (dem_observation's fields of the same names).
 *
 * Tests. The surfacing test is evaluated at the 4 test phases phi_j = [stop] test_phase + j pi/2
 * (j = 0..3) of the container, i.e. at the cycles c_jk = f_j + k (k = 0, 1, ...) with
 * f_j = ((phi_j - [shaking] phase) / 2 pi mod 1) in (0, 1]. Test (j, k) is evaluated on the
 * FIRST SAMPLE AT OR AFTER c_jk (c >= c_jk - 1e-9), no interpolation: the sample's own numbers
 * decide. If that sample lies more than max_gap cycles after c_jk (observations too sparse to
 * see the phase), the test is not evaluated but counted in n_sparse, and it breaks a
 * persistence streak: nothing is guessed. The test is
 *     median rule   z_l > 2 z_s          (M14 sec. 3.1, paper_setup.csv D5)
 *     local rule    z_l > h_loc          (curved floors: the bowl)
 * and the threshold thr (2 z_s, or h_loc) is the bed depth at that test.
 *
 * Results (struct dem_rise_result; cycles are the deciding sample's own cycle c, NAN = never):
 *   rise_cycle           M14's criterion, the headline: the first test at phase j = 0 that holds
 *   rise_cycle_phase[j]  the first test at phase j that holds ([0] = rise_cycle)
 *   rise_time            [s] the deciding sample's time (= rise_cycle 2 pi / omega, D6)
 *   rise_speed           [cm/s] thr at the crossing / rise_time (D6)
 *   rise_cycle_persist   the first phase-0 test that starts `persist` consecutive holding phase-0
 *                        tests (= rise_cycle when persist = 1)
 *   rise_cycle_median    the first phase-0 test at which the running median of z_l / thr over
 *                        the last 12 evaluated tests of all 4 phases (the last 3 cycles) is > 1;
 *                        evaluated only once 12 tests are in
 *   frac_above_after     of the phase-0 tests from rise_cycle on, the fraction that hold
 *   frac_at_surface      of all phase-0 tests, the fraction that hold
 *   max_ratio            the largest z_l / thr of the phase-0 tests
 *   final_ratio          z_l / thr at the last phase-0 test
 *   n_tests, n_sparse    phase-0 tests evaluated; tests of any phase skipped as too sparse
 *   t_end, cycle_end     [s], [-] the last sample's time and cycle (jolt runs have no cycle)
 *
 * The online stop (dem_rise_settled) acts on rise_cycle (rise_cycle_persist when persist > 1)
 * and then waits for the other three phases' first crossings, at most one cycle. */
#ifndef REGOLITH_DEM_RISE_H
#define REGOLITH_DEM_RISE_H

#include <stddef.h>

#include "dem_sim.h"

#define DEM_RISE_MAX_GAP 0.05    /* [cycles] default: the sample deciding a test lies at most this
                                    far after the test phase (1/20 cycle; a default run observes
                                    100 times a cycle) */
#define DEM_RISE_MEDIAN_WINDOW 12 /* [tests] the running median: 4 phases x the last 3 cycles */
#define DEM_RISE_CYCLE_EPS 1e-9  /* [cycles] a sample this close before a test phase is at it */

struct dem_rise_config {
    double first_test[DEM_N_TEST_PHASES]; /* [cycles] f_j in (0, 1] */
    int local;                            /* 1: z_l > h_loc, 0: z_l > 2 z_s */
    unsigned persist;                     /* [tests] >= 1, default 1 */
    double max_gap;                       /* [cycles] > 0, default DEM_RISE_MAX_GAP */
};

/* The detector of a scene: its [stop] test_phase, surface_rule and persist, its [shaking] phase,
 * max_gap DEM_RISE_MAX_GAP. */
void dem_rise_config_of_scene(const struct dem_scene *s, struct dem_rise_config *c);

struct dem_rise_sample {
    double time;  /* [s] since shaking began */
    double cycle; /* [-] omega t / 2 pi */
    double intruder_z, median_small_z, local_surface_z; /* [cm] above the floor; h_loc: NAN
                                                             unless the rule is local */
};

struct dem_rise_result {
    double rise_cycle;                           /* [-] NAN: not surfaced */
    double rise_cycle_phase[DEM_N_TEST_PHASES];  /* [-] */
    double rise_time, rise_speed;                /* [s], [cm/s]; NAN: not surfaced */
    double threshold_at_rise;                    /* [cm] 2 z_s or h_loc at the crossing */
    double rise_cycle_persist, rise_cycle_median; /* [-] */
    double frac_above_after, frac_at_surface;    /* [-] NAN without the tests they count */
    double max_ratio, final_ratio;               /* [-] NAN without a phase-0 test */
    double n_tests, n_sparse;                    /* [-] counts */
    double t_end, cycle_end;                     /* [s], [-] NAN before any sample */
};

/* The state (read it through dem_rise_result). */
struct dem_rise {
    struct dem_rise_config c;
    double next[DEM_N_TEST_PHASES]; /* [cycles] the next test of each phase: first_test + k */
    double k[DEM_N_TEST_PHASES];    /* [cycles] its k */
    unsigned streak;                /* consecutive holding phase-0 tests */
    double streak_start;            /* [-] cycle of the streak's first test */
    double ring[DEM_RISE_MEDIAN_WINDOW]; /* the last z_l / thr of any phase */
    size_t n_ring;                  /* tests pushed into ring (all of them, mod the window) */
    size_t n_above, n_after, n_above_after;
    struct dem_rise_result r;
};

/* Start a detector (persist 0 is taken as 1). */
void dem_rise_init(struct dem_rise *d, const struct dem_rise_config *c);

/* Feed the next sample (cycles must not decrease). */
void dem_rise_feed(struct dem_rise *d, const struct dem_rise_sample *s);

/* The sample of an observation. */
struct dem_rise_sample dem_rise_sample_of(const struct dem_observation *o);

/* What the samples so far show. */
void dem_rise_get(const struct dem_rise *d, struct dem_rise_result *out);

/* 1 when an online stop on surfacing should stop now: the stop rule's rise (rise_cycle, or
 * rise_cycle_persist when persist > 1) was found and either every phase has crossed or the last
 * sample is a whole cycle past it. */
int dem_rise_settled(const struct dem_rise *d);

/* A result (and the mean height of the last half, dem_rise_mean_last_half) into a run's summary
 * and back: the one mapping of the detector's numbers onto /summary's attributes. */
void dem_rise_to_summary(const struct dem_rise_result *r, double z_l_mean_last_half,
                         struct dem_run_summary *s);
void dem_rise_from_summary(const struct dem_run_summary *s, struct dem_rise_result *r,
                           double *z_l_mean_last_half);

/* The mean of z[i] over the samples with t[i] >= t[n-1] / 2: the intruder's mean height above
 * the floor over the last half of the run [cm] (NAN values are left out; NAN if none). */
double dem_rise_mean_last_half(const double *t, const double *z, size_t n);

/* ==== A run file's rise (rise_runfile.c) ====================================================== */

struct dem_runfile;

/* The detector over an open run file's /observables, configured by the file's own scene
 * (/parameters/scene_ini), exactly as the run was online; *z_l_mean_last_half [cm] from the same
 * series (dem_rise_mean_last_half). Files written before the detector are read the same way.
 * DEM_ERR_FORMAT (message in err, naming path) when the scene or a series is missing. */
enum dem_status dem_rise_of_runfile(struct dem_runfile *f, const char *path,
                                    struct dem_rise_result *out, double *z_l_mean_last_half,
                                    struct dem_error *err);

#endif
