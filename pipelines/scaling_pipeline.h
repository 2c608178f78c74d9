/* SPDX-License-Identifier: MIT
 * `regolith scaling`, private to pipelines/: a plan of jobs (pours and shaking runs) that a pool
 * of forked worker processes executes and resumes (scaling_pool.c), the analysis of the finished
 * run files with the scaling library (scaling_collect.c), and the outputs: summary.h5
 * (scaling_collect.c), PNG plots, summary.json and summary.html (scaling_page.c). The command
 * line and the plans of the two sub-commands are in cmd_scaling.c. */
#ifndef REGOLITH_SCALING_PIPELINE_H
#define REGOLITH_SCALING_PIPELINE_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "dem_error.h"
#include "dem.h"
#include "scaling.h"

#define SP_PATH 1024
#define SP_NAME 96
#define SP_COMMAND 4096 /* the command line as typed */
#define SP_MAX_BODIES 16
#define SP_MAX_GRID 32
#define SP_N_WINDOWS 10

/* The windows [cycles from the start] over which deviations are also reported. */
extern const double sp_windows[SP_N_WINDOWS];

enum sp_mode { SP_GRAVITY, SP_CRITICAL };
enum sp_kind { SP_POUR, SP_RUN };
enum sp_state { SP_QUEUED, SP_RUNNING, SP_DONE, SP_FAILED, SP_SKIPPED };
enum sp_variant { SP_SCALED, SP_FIXED_K }; /* gravity: k_n ∝ a_g and dt ∝ 1/sqrt(a_g), or Earth's */

/* One pour or one shaking run: a process of the pool. */
struct sp_job {
    enum sp_kind kind;
    char name[SP_NAME];         /* e.g. "moon-scaled-s1", "bed-s1" */
    char scene_path[SP_PATH];   /* the job's scene, written as INI (rerun it with regolith run) */
    char out_path[SP_PATH];     /* pour: the bed file; run: the run file */
    char bed_path[SP_PATH];     /* run: the bed it shakes */
    int dep;                    /* index of the pour job this one needs, or -1 */
    int rescale;                /* run: bed_path is made from the dep's bed by dem_bed_rescale */
    struct dem_scene scene;     /* the job's scene (threads = 1) */
    double a_g;                 /* [cm s^-2] */
    double cost;                /* planned particle-steps (an upper bound: runs may stop early) */
    /* what it stands for */
    int group;                  /* index into the plan's groups (runs), -1 for pours */
    int seed_index;             /* 0 .. n_seeds-1 */
    /* pool state */
    enum sp_state state;
    int was_done;               /* finished before this invocation (not redone) */
    int resumed;                /* started from a checkpoint */
    pid_t pid;
    int fd;
    char buf[512];
    size_t n_buf;
    double fraction, cycle, started, ended;
    char message[512];
    int attempts;               /* starts in this invocation (a failed job is retried once) */
};

/* A group of runs that differ only in the seed: one gravity (and variant), or one (w~, A~). */
struct sp_group {
    char label[64];             /* "Moon", "w~=3 A~=1" */
    char key[32];               /* "moon", "w3-A1" */
    enum sp_variant variant;
    double a_g;                 /* [cm s^-2] */
    double omega_t, amplitude_t; /* [-] */
    double v_osc_t;             /* [-] A~ w~ */
};

struct sp_plan {
    enum sp_mode mode;
    const char *out_dir;
    char command[SP_COMMAND];
    char base_name[64];         /* the bed: quick, default, ... */
    int quick, test_size, quiet, n_workers;
    size_t n_seeds;
    uint64_t seed0;
    double cycles;              /* cycles run at most */
    int on_surface;
    struct sp_job *jobs;
    size_t n_jobs, cap_jobs;
    struct sp_group groups[2 * SP_MAX_BODIES + 2 * SP_MAX_GRID];
    size_t n_groups;
    double a_ref;               /* gravity: the reference (Earth) gravity [cm s^-2] */
    double k_n_ref, dt_ref;     /* gravity: the reference springs and step */
    const char *tag;            /* progress lines' prefix (NULL: "scaling") */
    const char *state_dir;      /* if set: NAME.running while a job runs, NAME.failed after it
                                   failed for good (its last error line and log) */
};

/* Run every job not already finished, n_workers at a time. Returns the number of jobs that
 * failed or were skipped; *interrupted = 1 if SIGINT/SIGTERM stopped the pool (the running jobs
 * checkpoint and the next invocation resumes them). */
int sp_pool_run(struct sp_plan *plan, int *interrupted);

/* Run job k in this process (a Slurm task): the same work a pool worker does, with the log
 * going to the caller's stderr. 0 done, 1 failed (message in job->message), 3 interrupted by
 * SIGINT/SIGTERM (the run checkpointed). */
int sp_job_execute(struct sp_plan *plan, size_t k);

/* Record a job's final failure in plan->state_dir (no-op without one); clear it on success. */
void sp_job_record(const struct sp_plan *plan, const struct sp_job *job, int failed);

/* Is the job's output there and readable (and made by the job's scene)? 1 yes, 0 no, -1 it is
 * there but made by another scene (message in err; NULL: the status only). */
int sp_job_finished(const struct sp_job *job, struct dem_error *err);

/* ==== analysis ==== */

struct sp_run_result {
    int have;                   /* the run file and its series were read */
    int rise_ok;                /* and the rise was measured (error says why not) */
    char error[1024];
    struct scaling_rise rise;   /* the detector's numbers as the scaling library takes them */
    struct dem_rise_result det; /* core's rise detector over the run's /observables (dem_rise.h) */
    double z_l_mean_last_half;  /* [cm] dem_rise_mean_last_half of the same series */
    struct dem_run_summary summary; /* the run file's /summary */
    double a_g, omega, amplitude, d_s, bed_depth, cycles, wall_seconds;
    char stopped_by[32];
    size_t n;                   /* full series */
    double *time, *cycle, *zl, *zs;
    double *h_loc;              /* local_surface_z, with [stop] surface_rule = local; else NULL */
    size_t n_strobe;            /* once per cycle at the test phase */
    double *s_cycle, *s_zl, *s_zs;
};

struct sp_point {
    size_t n_runs, n_read, n_surfaced;
    struct scaling_ensemble ens;
    int have_ens;
    double mean, se, floor, sigma; /* rise speed [cm/s]: mean, se over seeds, counting floor,
                                      sigma = sqrt(se^2 + floor^2) used in the fits */
    int in_fit;
    char note[160];
};

/* Scaled vs Earth (or fixed-k vs scaled) for one seed: dimensionless deviations. */
struct sp_compare {
    int group_a, group_b, seed_index;
    int ok;
    struct scaling_comparison c;
    double max_intruder_ds, rms_intruder_ds, max_median_ds; /* [d_s] */
    double horizon_roundoff;    /* [cycles] first cycle where |dz_l| > 1e-9 d_s (NAN: never) */
    double horizon_visible;     /* [cycles] first cycle where |dz_l| > 0.01 d_s (NAN: never) */
    double rise_diff;           /* rise cycle b - a (NAN if either did not surface) */
    double win_dev[SP_N_WINDOWS]; /* [d_s] max |dz_l|, |dz_s| over the first sp_windows[w]
                                     cycles (NAN if the runs are shorter) */
};

struct sp_fit {
    int ok;
    char what[64];
    char error[256];
    char rule[512];
    size_t n_points;
    struct scaling_power_law law;     /* gravity */
    struct scaling_crossing crossing; /* critical speed */
    double rise_law_c;                /* gravity: C of v = C a_g^beta [cm/s, a_g in cm/s^2] */
    double rise_law_c_half;           /* C of the beta = 1/2 law through the same point */
};

struct sp_analysis {
    struct sp_run_result *runs;       /* per job (pours: have = 0) */
    size_t n_slots;                   /* jobs, the length of runs */
    struct sp_point points[2 * SP_MAX_BODIES + 2 * SP_MAX_GRID];
    struct sp_compare *compares;
    size_t n_compares;
    double max_dev_ds;                /* largest max |dz_l|, |dz_s| over scaled comparisons [d_s] */
    double min_horizon_roundoff;      /* smallest first cycle above 1e-9 d_s (NAN: never) */
    double min_horizon_visible;       /* smallest first cycle above 0.01 d_s (NAN: never) */
    double win_max[SP_N_WINDOWS];     /* [d_s] largest win_dev over the scaled comparisons */
    struct sp_fit fits[2];            /* gravity: scaled, fixed-k; critical: [0] */
    size_t n_fits;
    size_t n_runs, n_read, n_failed_read;
    char report_command[1024];        /* gravity: the regolith report command */
};

/* The analysis: each finished run's rise (verdict, rise cycle and speed, ...) from the sweep's
 * table t (DIR/summary.h5, sw_table_read), its curves from its run file; then the points, the
 * comparisons and the fits. -1 out of memory. */
struct sw_table;
int sp_analyse(const struct sp_plan *plan, const struct sw_table *t, struct sp_analysis *an);

/* One run file, opened once, read and measured (core's rise detector, dem_rise_of_runfile, over
 * its /observables): what the sweep's table holds (sw_collect); free with sp_run_result_free. */
void sp_read_run(const struct sp_job *j, struct sp_run_result *r);
void sp_run_result_free(struct sp_run_result *r);
/* The detector's result d of a run that ran cycles_run cycles as the scaling library's rise:
 * verdict YES at M14's first crossing (d->rise_cycle), else NO, censored at cycles_run. */
void sp_rise_of_detector(const struct dem_rise_result *d, double cycles_run,
                         const struct scaling_rise_options *o, struct scaling_rise *r);
void sp_analysis_free(struct sp_analysis *an);

/* summary.h5 (scaling_collect.c); plots, summary.json, summary.html (scaling_page.c). Each
 * returns 0 or -1 with the reason in err. */
int sp_write_summary_h5(const struct sp_plan *plan, const struct sp_analysis *an, const char *path,
                        struct dem_error *err);
int sp_write_plots(const struct sp_plan *plan, const struct sp_analysis *an, struct dem_error *err);
int sp_write_json(const struct sp_plan *plan, const struct sp_analysis *an, const char *path,
                  struct dem_error *err);
int sp_write_html(const struct sp_plan *plan, const struct sp_analysis *an, const char *path,
                  struct dem_error *err);

/* The points, the comparisons and the fits on stdout (scaling_page.c). */
void sp_print_results(const struct sp_plan *plan, const struct sp_analysis *an);

/* PNG names in the output folder. */
#define SP_PNG_HEIGHTS "heights.png"
#define SP_PNG_HEIGHTS_FIXED "heights_fixed_k.png"
#define SP_PNG_GRAVITY "speed_gravity.png"
#define SP_PNG_GRAVITY_FIXED "speed_gravity_fixed_k.png"
#define SP_PNG_VOSC "speed_vosc.png"

/* The work a job costs, in particle-steps (the pool starts the dearest first and the estimates
 * of `sweep plan` use it): a run's [stop] cycles of shaking, and a pour's time (its [pour]
 * max_time, else 10 free-fall times from z_max). 0 when the scene's numbers do not derive. */
double sp_run_cost(const struct dem_scene *s, double a_g);
double sp_pour_cost(const struct dem_scene *s, double a_g);

#endif
