/* SPDX-License-Identifier: MIT
 * scaling: from runs to laws (Matsumura et al. 2014, "M14", §3.1, §3.3, §3.5; physics.md §8).
 *
 *   surface arrival   z_l > 2 z̄_s                      (M14 §3.1; paper_setup.csv D5)
 *   rise time         T_rise = k_rise · 2π/ω           (k_rise = rise cycle, an integer)
 *   rise speed        v_rise = 2 z̄_s(k_rise) / T_rise   (bed depth taken as 2 z̄_s; D6)
 *   groups            Ã = A/d_s, ω̃ = ω/sqrt(a_g/d_s), Γ̃ = Ãω̃², ṽ_osc = Ãω̃   (D1–D3)
 *                     Godoy: Γ' = (8/π²)Ãω̃², ζ' = √2 Ãω̃                   (D4)
 *   critical speed    v_rise = c0 + c1 ṽ_osc, ṽ_c = −c0/c1 (weighted least squares), with
 *                     var ṽ_c = J Σ Jᵀ, J = (−1/c1, c0/c1²), Σ the (c0, c1) covariance (O7);
 *                     from every run: v = b (ṽ_osc − ṽ_c) + N(0, σ²) by censored (Tobit) maximum
 *                     likelihood, a run that did not surface giving v < D/t_end (censored.c)
 *   gravity law       v_rise = k (a_g/a_ref)^β, fitted as ln v = ln k + β ln(a_g/a_ref) with
 *                     σ_ln v = σ_v / v; M14 §3.5 expects β = 1/2 at fixed (ω̃, Ã)
 *
 * Everything a user of the module needs is in this header. Units are CGS (cm, s). Library code
 * never prints and never exits: fallible functions return an enum scaling_status and, when the
 * caller passes a struct dem_error (dem_error.h), a message naming the offending input. The fit
 * functions switch GSL's abort-on-error handler off (gsl_set_error_handler_off(), process-wide) and
 * translate GSL's codes into ours. */
#ifndef REGOLITH_SCALING_H
#define REGOLITH_SCALING_H

#include <stddef.h>

#include "dem_error.h"

/* ==== Status and errors ======================================================================= */

#define SCALING_STATUS_LIST(X)                                                                     \
    X(SCALING_OK, "ok")                                                                            \
    X(SCALING_ERR_NULL, "a required pointer is NULL")                                              \
    X(SCALING_ERR_INVALID, "invalid argument")                                                     \
    X(SCALING_ERR_TOO_FEW, "too few points")                                                       \
    X(SCALING_ERR_DEGENERATE, "degenerate data (all x equal)")                                     \
    X(SCALING_ERR_WEIGHT, "a standard error is not finite and positive")                           \
    X(SCALING_ERR_DOMAIN, "a value is outside the function's domain (log of x <= 0)")              \
    X(SCALING_ERR_NO_CROSSING, "the fitted slope is zero: the line has no zero crossing")          \
    X(SCALING_ERR_SERIES, "the time series is malformed")                                          \
    X(SCALING_ERR_RANGE, "the series does not cover the requested cycles")                         \
    X(SCALING_ERR_SAMPLING, "the series is too coarse to sample at the requested phase")           \
    X(SCALING_ERR_GSL, "GSL reported an error")                                                    \
    X(SCALING_ERR_NOMEM, "out of memory")                                                          \
    X(SCALING_ERR_IO, "a file could not be written")                                               \
    X(SCALING_ERR_PLOT, "PLplot reported an error")                                                \
    X(SCALING_ERR_UNSUPPORTED, "this build has no PLplot: plotting is unavailable")             \
    X(SCALING_ERR_NO_MAXIMUM, "the likelihood has no maximum: the data do not determine the fit")

#define SCALING_X_ENUM_(name, text) name,
enum scaling_status { SCALING_STATUS_LIST(SCALING_X_ENUM_) SCALING_STATUS_COUNT };
#undef SCALING_X_ENUM_

/* The fixed text of a status ("ok", "too few points", ...); never NULL. */
const char *scaling_status_str(enum scaling_status status);

/* A fallible function puts its detail in the caller's struct dem_error (core/error's
 * dem_error.h; NULL if the detail is not wanted): status is the value it returned, message
 * e.g. "sigma[3] must be finite and > 0, got 0". On success status = SCALING_OK, message "". */

/* ==== A run's time series (borrowed) ========================================================== */

/* One run's observables, filled by the caller (the pipeline reads them from a run file's
 * /observables/<name>/{time,value}). The arrays are borrowed: scaling reads them during the
 * call and keeps no pointer. Requirements, checked by every function that takes a series:
 * n >= 2; time and cycle strictly increasing and finite; cycle[i] - cycle[0] equal to
 * omega (time[i] - time[0]) / 2π within 1e-6 cycles per cycle elapsed (so an integer cycle index
 * is refused: pass time·omega/2π, plus the drive's phase/2π if it has one); intruder_z finite;
 * median_small_z finite and > 0. */
struct scaling_series {
    size_t n;                     /* number of samples */
    const double *time;           /* [s] sample times */
    const double *cycle;          /* [-] continuous drive cycle count ω t/2π at each sample */
    const double *intruder_z;     /* [cm] intruder centre height above the floor, z_l */
    const double *median_small_z; /* [cm] median small-particle height above the floor, z̄_s */
    double omega;                 /* [rad/s] drive angular frequency ω, > 0 */
    const double *surface_z;      /* [cm] optional (NULL): the local free-surface height h_loc
                                     above the intruder (a run file's
                                     /observables/local_surface_z, written with [stop]
                                     surface_rule = local), finite; needed by
                                     SCALING_SURFACE_LOCAL */
};

/* ==== Rise detection ========================================================================== */

/* What "surfaced" means. MEDIAN: z_l > 2 z̄_s (M14 §3.1, D5: on a flat floor with a level bed
 * 2 z̄_s is the bed's depth). LOCAL: z_l > h_loc, the series' surface_z, the local free surface
 * above the intruder (core's [stop] surface_rule = local: the third-highest small-sphere top
 * within r_l + d_s of the intruder's axis), for a curved floor (a bowl), where 2 z̄_s lies
 * above the real surface. The threshold (2 z̄_s or h_loc) is also the depth in the rise speed. */
enum scaling_surface_rule {
    SCALING_SURFACE_MEDIAN = 0,
    SCALING_SURFACE_LOCAL,
};

/* How a series is read. Sampling is stroboscopic: the series is evaluated once per cycle k at the
 * fixed drive phase φ, i.e. at the continuous cycle count c_k = k + φ/2π, by linear interpolation
 * between the two samples that bracket c_k (a sample within 1e-9 cycles of c_k is used as is).
 * If those two samples are more than max_gap cycles apart the call fails with
 * SCALING_ERR_SAMPLING rather than average over an oscillation. */
struct scaling_rise_options {
    double sample_phase; /* [rad] φ in [0, 2π); default 0 (floor at its mid position, rising) */
    double max_gap;      /* [cycles] largest bracket allowed for interpolation, > 0; default 0.25 */
    long first_cycle;    /* [-] first cycle k considered, >= 1; default 1 */
    enum scaling_surface_rule surface_rule; /* the surfacing test; default MEDIAN */
};

/* Fill *options with the defaults above. */
void scaling_rise_options_init(struct scaling_rise_options *options);

/* The BNE verdict. From core's rise detector: BNE if the surfacing test held at some test-phase
 * test (M14's first crossing), NO otherwise. UNDECIDED (a rise asked to persist n_persist cycles
 * whose streak the run's end cut short) is kept for rises built by hand; the detector reports
 * persistence in its own column instead. */
enum scaling_verdict {
    SCALING_VERDICT_NO = 0,    /* no BNE within the sampled cycles */
    SCALING_VERDICT_YES,       /* BNE: surfaced, persistence satisfied */
    SCALING_VERDICT_UNDECIDED, /* crossed at the very end, persistence not yet shown */
};

/* "BNE", "no BNE", "undecided"; never NULL. */
const char *scaling_verdict_str(enum scaling_verdict verdict);

/* One run's rise as the library's ensembles, points and fits take it: in the pipelines, core's
 * rise detector's numbers (dem_rise.h: M14's first crossing at the test phase; verdict YES when
 * it crossed, NO when not, censored at last_sampled; sp_rise_of_detector). Cycle fields are -1
 * when absent; the speed and time fields are 0 unless verdict == SCALING_VERDICT_YES. */
struct scaling_rise {
    enum scaling_verdict verdict;  /* see enum scaling_verdict */
    double sample_phase;           /* [rad] the test phase */
    unsigned n_persist;            /* [cycles] persistence the verdict asked (1: M14) */
    long first_sampled;            /* [-] first cycle tested */
    long last_sampled;             /* [-] last whole cycle run */
    double cycles_run;             /* [-] the run's length in cycles: where a run that did not
                                      surface enters a censored mean (> 0; 0: not known, then
                                      last_sampled + 1) */
    double rise_cycle;             /* [-] the rise cycle (a continuous cycle count), or -1 */
    double max_ratio;              /* [-] largest z_l / threshold (2 z̄_s, or h_loc for LOCAL) */
    double rise_time;              /* [s] rise_cycle · 2π/ω */
    double rise_speed;             /* [cm/s] threshold at the rise / rise_time (D6) */
    enum scaling_surface_rule surface_rule; /* the surfacing test used */
    double threshold_at_rise;      /* [cm] the test's surface at the rise: 2 z̄_s or h_loc */
    int has_final;                 /* 1 if final_ratio is known, else 0 */
    long final_cycle;              /* [-] cycle of the final ratio */
    double final_ratio;            /* [-] z_l / threshold at the last test */
    long pending_from;             /* [-] undecided: first k of the unfinished run, else -1 */
    char verdict_text[256];        /* the verdict and the rule that gave it, in words */
};

/* Write rise->verdict_text from the other fields (for a rise built from a detector's or a
 * table's numbers). */
void scaling_rise_describe(struct scaling_rise *rise);

/* The stroboscopic samples themselves (for plots): cycles k = first_cycle ... last sampled, at
 * most cap of them, into cycle_out[i], intruder_z_out[i], median_small_z_out[i] (each of
 * capacity cap; median_small_z_out may be NULL). *n_out receives the number written. Returns
 * SCALING_OK, or SCALING_ERR_NULL, _INVALID (options), _SERIES, _RANGE or _SAMPLING. */
enum scaling_status scaling_series_strobe(const struct scaling_series *series,
                                          const struct scaling_rise_options *options, size_t cap,
                                          double *cycle_out, double *intruder_z_out,
                                          double *median_small_z_out, size_t *n_out,
                                          struct dem_error *err);

/* ==== Comparing two runs ====================================================================== */

/* How far run b departs from run a, sample by sample, against cycle. At fixed (ω̃, Ã) and d_s the
 * trajectories z_l(cycle) and z̄_s(cycle) of M14's scaling coincide in every gravity (M14 §3.5), so
 * this measures the scaling of two runs in different gravities. Lengths stay in cm: divide by d_s
 * for the dimensionless deviation. */
struct scaling_comparison {
    size_t n;                     /* samples of a that were compared (inside b's cycle range) */
    double first_cycle;           /* [-] first cycle compared */
    double last_cycle;            /* [-] last cycle compared */
    double max_dz_intruder;       /* [cm] max |z_l,a - z_l,b| */
    double cycle_at_max_intruder; /* [-] cycle of that maximum */
    double rms_dz_intruder;       /* [cm] rms of z_l,a - z_l,b */
    double max_dz_median;         /* [cm] max |z̄_s,a - z̄_s,b| */
    double rms_dz_median;         /* [cm] rms of z̄_s,a - z̄_s,b */
};

/* Compare b with a at every sample of a whose cycle lies inside b's. b is interpolated linearly
 * in cycle between its two samples around each point, and the call is refused
 * (SCALING_ERR_SAMPLING) when they are more than max_gap cycles apart (> 0). Runs written at the
 * same cycles are compared exactly. Returns SCALING_ERR_RANGE if the cycle ranges do not overlap,
 * and otherwise what scaling_series_strobe() returns for a malformed series. */
enum scaling_status scaling_series_compare(const struct scaling_series *a,
                                           const struct scaling_series *b, double max_gap,
                                           struct scaling_comparison *comparison,
                                           struct dem_error *err);

/* The default largest sample gap [cycles] of the stroboscopic reader and of the comparisons:
 * a series written at least 4 times a cycle is read without averaging over an oscillation. */
#define SCALING_MAX_GAP_DEFAULT 0.25
/* [cycles] a sample this close to a cycle boundary counts as on it (the reader's tolerance). */
#define SCALING_CYCLE_EPS 1e-9
/* The deviation thresholds of scaling_compare_horizon the gravity check reports, in units of
 * d_s: round-off (the runs are the same numbers) and visible (a picture would show it). */
#define SCALING_HORIZON_ROUNDOFF_DS 1e-9
#define SCALING_HORIZON_VISIBLE_DS 0.01

/* The first cycle of a at which the largest |Δz_l| or |Δz̄_s| over the samples so far exceeds
 * tol [cm] (the maximum over a prefix grows with the prefix, so the prefix length is bisected),
 * into *cycle; NaN if it never does (or the runs cannot be compared). Never fails on a
 * malformed series: it then reports NaN, as "never". */
void scaling_compare_horizon(const struct scaling_series *a, const struct scaling_series *b,
                             double max_gap, double tol, double *cycle);

/* The largest |Δz_l| or |Δz̄_s| [cm] over the first `window` cycles of a (from a's first sample,
 * the first sample past the window included so that it is covered), into *dev; NaN if either run
 * is shorter than the window. */
void scaling_compare_window(const struct scaling_series *a, const struct scaling_series *b,
                            double max_gap, double window, double *dev);

/* ==== Convection and layer mixing (convection.c; issue 14) ================================== */

/* A run's snapshots (borrowed, read during the call only): positions of every particle at F
 * frames, the frames' drive cycles and floor heights, and per particle its species and initial
 * layer. The container's axis is vertical through axis[]. */
struct scaling_snapshots {
    size_t n_frames;          /* F >= 1 */
    size_t n_particles;       /* N >= 2 */
    const double *cycle;      /* [F] continuous drive cycle ω t/2π (+ phase/2π), increasing */
    const double *position;   /* [F][N][3] [cm] lab frame */
    const double *floor_z;    /* [F] [cm] the floor's height (a run's container_z); NULL = 0 */
    const int *species;       /* [N] 0 = small sphere (measured), anything else is skipped */
    const int *layer;         /* [N] initial layer (0 = bottom) */
    double axis[2];           /* [cm] (x, y) of the container's axis; (0, 0) in regolith */
    double container_radius;  /* [cm] R: cylinder radius, bowl (rim) radius */
    double d_s;               /* [cm] small diameter */
};

#define SCALING_CONVECTION_MAX_BINS 16

struct scaling_convection_options {
    double wall_band; /* [d_s] the wall band is r > R - wall_band d_s; default 2 */
    double axis_band; /* [R] the axis band is r < axis_band R, in (0, 1]; default 0.5 */
    unsigned n_bins;  /* rings of equal width over [0, R] for the profile, 1..16; default 5 */
    double phase_tol; /* [cycles] frames a whole number of cycles apart within this are at the
                         same phase, in (0, 0.5); default 0.02 (a run observes 100 times a cycle) */
    double min_cycle; /* [cycles] frames before this are not used for transport; default 1 */
};

/* Fill *options with the defaults above. */
void scaling_convection_options_init(struct scaling_convection_options *options);

/* What scaling_convection_measure() found. Speeds are net vertical displacements per cycle of
 * small spheres between frames at the same phase (heights above the floor), up > 0, relative to
 * the bed's own vertical motion (compaction, lift: the order-preserving map T that carries the
 * heights' distribution at the first frame into the second's, convection.c), so that they carry
 * no net mass; each is the mean over K intervals of the interval's band mean, se = sd/√K (NAN
 * with K < 2, and every value NAN with K = 0). convection = v_axis − v_wall (> 0: up in the
 * middle, down at the walls). The _abs values are the displacements as they are, without T
 * (the measure before issue 22). */
struct scaling_convection {
    size_t n_intervals;        /* K: same-phase frame pairs used */
    double cycles_covered;     /* [cycles] their total length */
    double wall_r0;            /* [cm] the wall band is r > wall_r0 */
    double axis_r1;            /* [cm] the axis band is r < axis_r1 */
    double v_wall, v_wall_se;  /* [cm/cycle] wall band, relative to the bed's own motion */
    double v_axis, v_axis_se;  /* [cm/cycle] axis band, relative to the bed's own motion */
    size_t n_wall, n_axis;     /* sphere-intervals in each band */
    double v_bed, v_bed_se;    /* [cm/cycle] the bed's own motion: mean displacement of all small
                                  spheres (its centre of mass; 0 in a steady bed) */
    double convection, convection_se; /* [cm/cycle] v_axis − v_wall, per-interval differences */
    double v_axis_abs, v_wall_abs;    /* [cm/cycle] the bands' displacements as they are */
    double convection_abs, convection_abs_se; /* [cm/cycle] v_axis_abs − v_wall_abs */
    unsigned n_bins;
    double bin_lo[SCALING_CONVECTION_MAX_BINS], bin_hi[SCALING_CONVECTION_MAX_BINS]; /* [cm] */
    double bin_v[SCALING_CONVECTION_MAX_BINS], bin_se[SCALING_CONVECTION_MAX_BINS]; /* [cm/cycle]
                                                               relative, as v_axis */
    size_t bin_n[SCALING_CONVECTION_MAX_BINS]; /* sphere-intervals */
    double mixing_first;       /* [-] mixing index at the first frame */
    double mixing_final;       /* [-] at the last frame */
    double mixing_half_cycle;  /* [cycles] first frame with mixing >= 0.5, NAN if none */
};

/* The convection pattern and the layer mixing of one run (definitions in convection.c: the
 * bed's own motion T, bands, per-interval statistics, Spearman mixing index). mixing, if not
 * NULL, receives the index at every frame ([F]; NAN where heights or layers are all equal).
 * options may be NULL for the defaults. Returns SCALING_OK, SCALING_ERR_NULL, SCALING_ERR_TOO_FEW, SCALING_ERR_INVALID,
 * SCALING_ERR_SERIES (frame cycles not increasing) or SCALING_ERR_NOMEM. */
enum scaling_status scaling_convection_measure(const struct scaling_snapshots *snapshots,
                                               const struct scaling_convection_options *options,
                                               struct scaling_convection *convection,
                                               double *mixing, struct dem_error *err);

/* The mixing index M = 1 − |Spearman ρ(layer, z)| of n spheres (midranks for ties): 0 when
 * height order is layer order (stratified), → 1 when height tells nothing of the initial layer
 * (mixed). SCALING_ERR_DEGENERATE if every z or every layer is equal. */
enum scaling_status scaling_mixing_index(const double *z, const int *layer, size_t n, double *index,
                                         struct dem_error *err);

/* PNG (PLplot pngcairo, 1000 x 750 when width = height = 0): left, the mean vertical
 * displacement per cycle against radius (bins with ±se bars, the wall and axis bands shaded);
 * right, the mixing index against cycle (n frames). SCALING_ERR_UNSUPPORTED without PLplot. */
enum scaling_status scaling_plot_convection(const char *path, int width, int height,
                                            const struct scaling_convection *convection,
                                            const double *cycle, const double *mixing, size_t n,
                                            const char *title, struct dem_error *err);

/* ==== Statistics over seeds =================================================================== */

/* Sample statistics of n values: mean, standard deviation (n - 1 in the denominator) and the
 * standard error of the mean sd/sqrt(n). With n = 1, sd = se = NaN; with n = 0 everything is NaN.
 */
struct scaling_stats {
    size_t n;    /* number of values */
    double mean; /* mean */
    double sd;   /* standard deviation, n - 1 denominator */
    double se;   /* standard error of the mean, sd / sqrt(n) */
    double min;  /* smallest value */
    double max;  /* largest value */
};

/* The statistics of one point of a sweep, the one function the table (points.csv through
 * scaling_ensemble_compute), `sweep plot` and the pages use: x[0..n-1] finite, any n (n = 0: all
 * NaN; n = 1: sd = se = NaN). */
void scaling_point_stats(const double *x, size_t n, struct scaling_stats *stats);

/* Statistics of x[0..n-1]; n >= 2 and every value finite, else SCALING_ERR_TOO_FEW or
 * SCALING_ERR_INVALID. */
enum scaling_status scaling_stats_compute(const double *x, size_t n, struct scaling_stats *stats,
                                          struct dem_error *err);

/* An ensemble of runs that differ only in their seed. How runs that did not surface enter:
 * they are counted (n_no, n_undecided) and kept out of rise_cycle, rise_time and rise_speed,
 * which describe the surfaced runs only (their rise time is unknown, not infinite); the
 * fraction surfaced is n_surfaced / n_runs; rise_cycle_lower is the mean rise cycle of all runs
 * with each unsurfaced run entered at last_sampled + 1, a lower bound on the mean over all runs
 * (equal to rise_cycle.mean when every run surfaced). final_ratio uses every run with a final
 * height, surfaced or not. */
struct scaling_ensemble {
    size_t n_runs;                    /* runs given */
    size_t n_surfaced;                /* verdict YES */
    size_t n_no;                      /* verdict NO */
    size_t n_undecided;               /* verdict UNDECIDED */
    double fraction_surfaced;         /* [-] n_surfaced / n_runs */
    struct scaling_stats rise_cycle;  /* [-] over surfaced runs */
    struct scaling_stats rise_time;   /* [s] over surfaced runs */
    struct scaling_stats rise_speed;  /* [cm/s] over surfaced runs */
    struct scaling_stats final_ratio; /* [-] z_l / (2 z̄_s) at final_cycle, runs with has_final */
    double rise_cycle_lower;          /* [-] censored lower bound on the mean rise cycle */
    struct scaling_stats rise_cycle_censored; /* [-] over every run, an unsurfaced one entered
                                                 at last_sampled + 1 (mean = rise_cycle_lower) */
};

/* Summarise n_runs >= 1 rises (struct scaling_rise). Statistics with fewer than two runs
 * carry NaN where undefined (see struct scaling_stats). */
enum scaling_status scaling_ensemble_compute(const struct scaling_rise *runs, size_t n_runs,
                                             struct scaling_ensemble *ensemble,
                                             struct dem_error *err);

/* ==== Fits ==================================================================================== */

/* A fitted straight line y = c0 + c1 x and its quality. Weighted fits (sigma given) take the
 * weights w_i = 1/σ_i² as exact: the covariance is (XᵀWX)⁻¹, not rescaled by χ²/dof, and
 * chisq_q is the probability of a χ² at least this large. Unweighted fits (sigma NULL) estimate
 * the scatter from the residuals (covariance scaled by χ²/dof, GSL's gsl_fit_linear) and set
 * chisq_q = NaN. r2 = 1 - SS_res/SS_tot with weighted sums (NaN if all y are equal). */
struct scaling_line {
    double c0, c1;              /* intercept and slope */
    double cov00, cov01, cov11; /* their covariance matrix */
    double chisq;               /* Σ w (y - c0 - c1 x)², w = 1 if unweighted */
    size_t n;                   /* points */
    size_t dof;                 /* n - 2 */
    double chisq_dof;           /* chisq / dof */
    double chisq_q;             /* P(χ²_dof >= chisq); NaN if unweighted */
    double r2;                  /* coefficient of determination */
    int weighted;               /* 1 if sigma was given */
};

/* The line and its standard error at x (from the full covariance, GSL's gsl_fit_linear_est). */
void scaling_line_eval(const struct scaling_line *line, double x, double *y, double *y_se);

/* Fit y = c0 + c1 x to n >= 3 points. sigma (standard errors of y, each finite and > 0) may be
 * NULL for an unweighted fit. Refuses NULL x or y, fewer than 3 points, non-finite values,
 * all-equal x, and bad sigma, with SCALING_ERR_NULL, _TOO_FEW, _INVALID, _DEGENERATE, _WEIGHT. */
enum scaling_status scaling_fit_line(const double *x, const double *y, const double *sigma,
                                     size_t n, struct scaling_line *line, struct dem_error *err);

/* The critical oscillation speed: the zero crossing x0 = -c0/c1 of the line of rise speed against
 * ṽ_osc, with se from the delta method including the c0–c1 covariance. weak_slope flags
 * |c1| < 3 se(c1), where the first-order error is unreliable (the crossing is still returned). */
struct scaling_crossing {
    double value;     /* [-] ṽ_c = -c0/c1 */
    double se;        /* [-] its standard error */
    double se_scaled; /* [-] se · sqrt(max(1, χ²/dof)) (Birge ratio): use it when the σ_i
                         may be underestimated (few seeds); = se for unweighted fits */
    int weak_slope;   /* 1 if |c1| < 3 se(c1) */
    struct scaling_line line; /* the fitted line and its quality */
};

/* Fit the line of rise speed (y, any unit) against ṽ_osc (x) and return its zero crossing.
 * Refuses what scaling_fit_line() refuses, and a fitted slope of exactly zero or a non-finite
 * crossing with SCALING_ERR_NO_CROSSING. */
enum scaling_status scaling_fit_crossing(const double *v_osc, const double *speed,
                                         const double *sigma, size_t n,
                                         struct scaling_crossing *crossing, struct dem_error *err);

/* A fitted power law v = prefactor · (a/a_ref)^beta. */
struct scaling_power_law {
    double beta;              /* [-] exponent β */
    double beta_se;           /* [-] its standard error */
    double beta_se_scaled;    /* [-] beta_se · sqrt(max(1, χ²/dof)) (Birge ratio); = beta_se
                                 for unweighted fits */
    double prefactor;         /* [unit of v] k = v at a = a_ref */
    double prefactor_se;      /* [unit of v] k · se(ln k) (first order) */
    double ln_prefactor_se;   /* [-] se(ln k) */
    double cov_lnk_beta;      /* [-] covariance of ln k and β */
    double a_ref;             /* [unit of a] reference value used */
    struct scaling_line line; /* the log-log line: c0 = ln k, c1 = β, x = ln(a/a_ref) */
};

/* Fit v ∝ a^β (rise speed against a_g) by a weighted straight line in log-log, with σ_ln v =
 * sigma[i]/v[i]; sigma may be NULL (unweighted). a_ref > 0 sets where the prefactor is read (the
 * geometric mean of a minimises its correlation with β). Refuses what scaling_fit_line() refuses
 * and any a or v <= 0 with SCALING_ERR_DOMAIN. */
enum scaling_status scaling_fit_power_law(const double *a, const double *v, const double *sigma,
                                          size_t n, double a_ref, struct scaling_power_law *law,
                                          struct dem_error *err);

/* A rise-speed law v = C a_g^β fitted as scaling_fit_power_law does, read at a_ref = the
 * geometric mean of the a_g (where ln k and β are uncorrelated), with C = k / a_ref^β and the
 * β = 1/2 law through the same point, C_half = k / sqrt(a_ref) (M14 §3.5: v ∝ a_g^½). */
struct scaling_rise_law {
    struct scaling_power_law law; /* the fit; law.a_ref is the geometric mean */
    double c;                     /* [unit of v / (unit of a)^β] C */
    double c_half;                /* [unit of v / (unit of a)^½] C_half */
};

/* Fit a rise-speed law to n points (a_g[i] > 0, v[i] > 0, sigma[i] as for
 * scaling_fit_power_law, or NULL). Returns as scaling_fit_power_law. */
enum scaling_status scaling_fit_rise_law(const double *a_g, const double *v, const double *sigma,
                                         size_t n, struct scaling_rise_law *out,
                                         struct dem_error *err);

/* ==== ṽ_c from every run: the censored fit and its seed bootstrap (scaling/censored.c) ======= */

/* One run of a series (fixed Ã or fixed ω̃) for scaling_fit_censored(): a surfaced run's rise
 * speed, or a run that did not surface by its end and so bounds its speed from above. */
struct scaling_censored_run {
    double x;      /* [-] ṽ_osc = Ã ω̃ */
    int surfaced;  /* 1: v is the rise speed D/t_rise; 0: v is the bound D/t_end */
    double v;      /* [cm/s] finite and > 0; for the convection crossing any finite value */
    long seed;     /* the run's seed: runs of one seed share a bed (M14 §2.2), the bootstrap's
                      unit */
};

/* The Tobit-type maximum-likelihood fit of v = b (ṽ_osc − ṽ_c) + N(0, σ²) (censored.c's header
 * says why). cov is the inverse observed information, mapped to (ṽ_c, b, ln σ). */
struct scaling_censored_fit {
    double v_c, v_c_se;        /* [-] ṽ_c and its ML standard error (contains σ) */
    double b, b_se;            /* [cm/s per unit ṽ_osc] slope */
    double sigma, ln_sigma_se; /* [cm/s] the scatter of v about the line (seeds, realisations) */
    double c0, c1;             /* [cm/s] the line v = c0 + c1 ṽ_osc (c0 = −b ṽ_c, c1 = b) */
    double cov[3][3];          /* covariance of (ṽ_c, b, ln σ) */
    double log_likelihood;     /* at the maximum */
    size_t n, n_censored, n_seeds; /* runs, of them not surfaced, distinct seeds */
    int weak_slope;            /* 1 if b < 3 b_se: the first-order ṽ_c error is unreliable */
    unsigned iterations;       /* of the minimiser */
};

/* Fit n runs. Refuses NULL (SCALING_ERR_NULL), a non-finite x or v, or v <= 0
 * (SCALING_ERR_INVALID), every run censored or fewer than 3 surfaced runs (SCALING_ERR_TOO_FEW:
 * a line through 2 surfaced runs with σ → 0 makes the likelihood unbounded), surfaced runs at a
 * single ṽ_osc (SCALING_ERR_DEGENERATE: the bounds alone cannot fix the slope), and data whose
 * likelihood grows without bound or has no interior maximum (SCALING_ERR_NO_MAXIMUM, e.g.
 * surfaced runs exactly on a line). */
enum scaling_status scaling_fit_censored(const struct scaling_censored_run *runs, size_t n,
                                         struct scaling_censored_fit *fit, struct dem_error *err);

/* The convection twin of ṽ_c: the zero crossing of the ordinary least-squares line of the
 * convection speed (runs[i].v, cm per cycle, any sign; surfaced ignored: every run feeds it)
 * against ṽ_osc, its se from the residual scatter (scaling_fit_crossing with sigma NULL).
 * Refuses what scaling_fit_crossing refuses (n >= 3, >= 2 distinct x). */
enum scaling_status scaling_fit_convection_crossing(const struct scaling_censored_run *runs,
                                                    size_t n, struct scaling_crossing *crossing,
                                                    struct dem_error *err);

/* What the bootstrap over seeds refits. */
enum scaling_bootstrap_kind {
    SCALING_BOOT_CENSORED,   /* ṽ_c of scaling_fit_censored */
    SCALING_BOOT_CONVECTION  /* ṽ_c of scaling_fit_convection_crossing */
};

/* The spread of an estimate over resamples of whole seeds (with replacement, as many seeds as
 * the series has; every run of a drawn seed enters, once per draw). */
struct scaling_bootstrap {
    double se;              /* [-] standard deviation (n−1) of the resampled estimates */
    double p16, p84;        /* [-] their 15.87 % and 84.13 % quantiles (a ±1σ interval) */
    double mean;            /* [-] their mean (mean − full-sample value: the bias) */
    size_t n_resamples;     /* asked for */
    size_t n_failed;        /* resamples the fit refused (left out of se, quantiles, mean) */
    size_t n_seeds;
};

/* Bootstrap kind's ṽ_c over seeds: n_resamples >= 10 draws from a Mersenne twister seeded with
 * rng_seed (gsl_rng_mt19937; the same seed gives the same answer). Refuses fewer than 3
 * distinct seeds (SCALING_ERR_TOO_FEW), what the fit refuses on the full sample, and more than
 * half the resamples refused (SCALING_ERR_NO_MAXIMUM). */
enum scaling_status scaling_bootstrap_seeds(const struct scaling_censored_run *runs, size_t n,
                                            enum scaling_bootstrap_kind kind, size_t n_resamples,
                                            unsigned long rng_seed, struct scaling_bootstrap *out,
                                            struct dem_error *err);

/* ==== One point of a scaling check ============================================================ */

/* Why a point is in a fit or not (the rule of both scaling checks, scaling/README.md): a point
 * is fitted only if every one of its runs was measured and surfaced. A mean over the surfaced
 * runs alone is biased high, and an unsurfaced run has no rise speed. */
enum scaling_point_use {
    SCALING_POINT_FITTED = 0,   /* every run measured and surfaced */
    SCALING_POINT_NO_RUNS,      /* the point has no runs */
    SCALING_POINT_MISSING,      /* some runs are missing or were not measured */
    SCALING_POINT_NONE_SURFACED,/* no run surfaced (no BNE within the runs' length) */
    SCALING_POINT_SOME_SURFACED,/* some but not all surfaced */
};

/* The rise speed a point brings to a fit: the mean over its surfaced runs with
 *     sigma = sqrt(se² + floor²),   floor = sqrt(Σ_j (v_j / (k_j √12))²) / n_surfaced,
 * the counting resolution of a whole rise cycle (a uniform error of one cycle, σ_k = 1/√12, so
 * σ_v ≈ v/(k√12)), and se the standard error over the surfaced runs (0 if fewer than two). */
struct scaling_point {
    size_t n_runs;                /* runs of the point */
    size_t n_measured;            /* of them measured (rises given) */
    size_t n_surfaced;            /* of them surfaced */
    struct scaling_ensemble ens;  /* over the measured runs (valid if have_ens) */
    int have_ens;
    double mean, se, floor, sigma; /* [unit of rise_speed] NaN when none surfaced */
    enum scaling_point_use use;
};

/* Summarise a point of n_runs runs of which the n_measured in rises[] were measured. Returns
 * SCALING_OK, SCALING_ERR_NULL or SCALING_ERR_INVALID (n_measured > n_runs). */
enum scaling_status scaling_point_compute(const struct scaling_rise *rises, size_t n_measured,
                                          size_t n_runs, struct scaling_point *point,
                                          struct dem_error *err);

/* ==== Dimensionless groups ==================================================================== */

/* The groups of a shaking (A, ω) in gravity a_g with small-particle diameter d_s (M14 eq. 1). */
struct scaling_groups {
    double amplitude_t; /* [-] Ã = A/d_s */
    double omega_t;     /* [-] ω̃ = ω / sqrt(a_g/d_s) */
    double gamma_t;     /* [-] Γ̃ = Ã ω̃² = A ω²/a_g */
    double v_osc_t;     /* [-] ṽ_osc = Ã ω̃ = A ω / sqrt(a_g d_s) */
    double gamma_godoy; /* [-] Γ' = (8/π²) Ã ω̃² (Godoy et al. 2008) */
    double zeta_godoy;  /* [-] ζ' = √2 Ã ω̃ (Godoy et al. 2008) */
};

/* Groups from A [cm], ω [rad/s], a_g [cm/s²], d_s [cm]; each must be finite and > 0
 * (SCALING_ERR_INVALID names the first that is not). */
enum scaling_status scaling_groups_compute(double amplitude, double omega, double a_g, double d_s,
                                           struct scaling_groups *groups, struct dem_error *err);

/* The inverse: the shaking that gives (Ã, ω̃) in gravity a_g with diameter d_s:
 * A = Ã d_s [cm], ω = ω̃ sqrt(a_g/d_s) [rad/s]. All inputs finite and > 0. */
enum scaling_status scaling_shaking_from_groups(double amplitude_t, double omega_t, double a_g,
                                                double d_s, double *amplitude, double *omega,
                                                struct dem_error *err);

/* ==== Plots (PNG through PLplot's pngcairo driver) ============================================ */

/* 1 if this build can plot (PLplot with the cairo driver was found), else 0; without it every
 * scaling_plot_* function returns SCALING_ERR_UNSUPPORTED. The plot functions use PLplot's
 * global state: call them from one thread at a time. Each writes one PNG of width x height
 * pixels (0, 0 = 1000 x 750), overwriting path. */
int scaling_plot_available(void);

/* Run draw(ctx), which makes one PLplot stream (plinit ... plend), with PLplot's fatal errors
 * caught: plexit(), which would exit the process, longjmps back here instead, and plabort()
 * messages are kept rather than printed. The one PLplot error handler of the program (the
 * report's figures use it too). Returns 0 when draw ran to its end (err: status SCALING_OK and
 * the first plabort text, "" if none), 1 when PLplot stopped it (err: SCALING_ERR_PLOT and
 * plexit's text), -1 in a build without PLplot (SCALING_ERR_UNSUPPORTED). err may be NULL.
 * PLplot has global state: one thread at a time. */
int scaling_plot_guard(void (*draw)(void *ctx), void *ctx, struct dem_error *err);

/* One curve of intruder height against cycle (borrowed arrays). */
struct scaling_plot_curve {
    const char *label;            /* legend text, e.g. "Moon" */
    size_t n;                     /* points */
    const double *cycle;          /* [-] cycle */
    const double *intruder_z;     /* [cm] z_l */
    const double *median_small_z; /* [cm] z̄_s, or NULL; if given, 2 z̄_s is drawn dashed */
};

/* Intruder height [cm] against cycle for n_curves >= 1 runs, one colour each. */
enum scaling_status scaling_plot_heights(const char *path, int width, int height,
                                         const struct scaling_plot_curve *curves, size_t n_curves,
                                         struct dem_error *err);

/* Rise speed [cm/s] against a_g [cm/s²] on log axes, points with ±sigma bars (sigma may be NULL),
 * the fitted law (law may be NULL) and the lines v ∝ a_g^(1/2) and v ∝ a_g, both through the
 * fitted (or, without a law, the geometric-mean) point at the geometric mean of a_g. */
enum scaling_status scaling_plot_speed_gravity(const char *path, int width, int height,
                                               const double *a_g, const double *speed,
                                               const double *sigma, size_t n,
                                               const struct scaling_power_law *law,
                                               struct dem_error *err);

/* Rise speed [cm/s] against ṽ_osc, points with ±sigma bars (sigma may be NULL), the fitted line
 * and ṽ_c with its ±1 se band (crossing may be NULL for points only). */
enum scaling_status scaling_plot_speed_vosc(const char *path, int width, int height,
                                            const double *v_osc, const double *speed,
                                            const double *sigma, size_t n,
                                            const struct scaling_crossing *crossing,
                                            struct dem_error *err);

/* One bed of the critical-speed figure: its runs (borrowed arrays of n). */
struct scaling_plot_bed {
    const char *label;      /* legend text, e.g. "default" */
    size_t n;               /* runs */
    const double *v_osc;    /* [-] ṽ_osc = Ã ω̃ */
    const double *omega_t;  /* [-] ω̃ (Γ̃ = 1 lies at ṽ_osc = 1/ω̃) */
    const double *speed;    /* [cm/s] a surfaced run's D/t_rise, or a censored run's D/t_end */
    const int *surfaced;    /* 1 surfaced, 0 censored (drawn as an upper limit) */
};

/* One series' fitted line v = c0 + c1 ṽ_osc of the figure (have = 0: listed, no line). */
struct scaling_plot_series {
    char label[96];         /* e.g. "default, A~ = 1" */
    size_t bed;             /* index into the beds */
    int have;               /* 1 if the censored fit exists */
    double c0, c1;          /* [cm/s], [cm/s per unit ṽ_osc] */
    double v_c, v_c_err;    /* [-] */
    double conv_v_c, conv_err; /* [-] the convection twin (NaN: none) */
};

/* Rise speed [cm/s] against ṽ_osc: every run, surfaced ones filled, censored ones as upper
 * limits (a hollow glyph at D/t_end with an arrow down), each bed its own symbol and colour,
 * each series its line (its bed's colour, its own dash) from ṽ_c up and ṽ_c marked on the axis;
 * the Γ̃ = 1 line ṽ_osc = 1/ω̃ for each ω̃ among the runs (dotted) and M14's ṽ_c ≈ 1 (dashed).
 * At most 8 beds and 16 series. The legend (one row per bed and per series) is below the plot;
 * width 0 is 1100 pixels, height 0 a 500-pixel plot plus the legend (SCALING_ERR_INVALID if a
 * height leaves under 150). */
enum scaling_status scaling_plot_critical_speed(const char *path, int width, int height,
                                                const struct scaling_plot_bed *beds, size_t n_beds,
                                                const struct scaling_plot_series *series,
                                                size_t n_series, struct dem_error *err);

#endif
