/* SPDX-License-Identifier: MIT
 * A sweep's output folder: the manifest DIR/sweep.tsv, scene files and the pool's jobs
 * (sweep_dir.c); the table (sweep_collect.c). Private to pipelines/. */
#ifndef REGOLITH_SWEEP_DIR_H
#define REGOLITH_SWEEP_DIR_H

#include "dem_error.h"
#include "sweep.h"

struct sw_mbed {
    char id[SW_ID];
    uint64_t seed;
    double a_g, cost;
};

struct sw_mrun {
    char id[SW_ID];
    size_t point, bed;
    uint64_t seed;
    double a_g, cost;
    int rescale;
    size_t seed_index;
    char values[SW_MAX_AXES][SW_VALUE];
};

struct sw_manifest {
    char dir[SP_PATH];
    char name[64], plan_path[SP_PATH];
    int test_size;
    size_t n_seeds;
    size_t n_axes;
    char axis_name[SW_MAX_AXES][64], axis_keys[SW_MAX_AXES][512];
    struct sw_mbed *beds;
    size_t n_beds;
    struct sw_mrun *runs;
    size_t n_runs, n_points;
};

struct sw_paths {
    char scene[SP_PATH], out[SP_PATH];
};

int sw_make_dir(const char *path);
int sw_manifest_write(const char *dir, const struct sw_plan *p, const struct sw_expansion *x,
                      struct dem_error *err);
/* 0 ok, -1 malformed, -2 missing */
int sw_manifest_read(const char *dir, struct sw_manifest *m, struct dem_error *err);
void sw_manifest_free(struct sw_manifest *m);
void sw_paths(const char *dir, const char *id, int bed, struct sw_paths *out);
/* Write a scene as INI text (only if it differs from what is there). */
int sw_write_scene(const char *path, const struct dem_scene *s);

/* The pool's jobs for runs [run_lo, run_hi) and the beds they need (every bed if with_beds),
 * scenes read back from DIR/scenes/. */
int sw_plan_jobs(const struct sw_manifest *m, size_t run_lo, size_t run_hi, int with_beds,
                 struct sp_plan *plan, struct dem_error *err);

/* DIR/summary.csv, DIR/summary.h5 (runs and points). Returns 0, or -1 (the reason in err). n_missing: runs
 * without a readable run file. */
int sw_collect(const struct sw_manifest *m, size_t *n_missing, struct dem_error *err);

/* The columns `regolith scaling` reads back to rebuild each run's struct scaling_rise
 * (sp_rise_of_detector of core's rise detector, dem_rise.h): M14's first crossing and what the
 * fits and ensembles take. NaN: not surfaced, or not measured (surfaced NaN). */
#define SW_COL_SURFACED "surfaced"                 /* 1 first crossing at the test phase, 0 none */
#define SW_COL_RISE_CYCLE "rise_cycle"             /* its cycle */
#define SW_COL_RISE_TIME "rise_time_s"
#define SW_COL_RISE_SPEED "rise_speed_cm_s"
#define SW_COL_THRESHOLD "threshold_at_rise_cm"
#define SW_COL_MAX_RATIO "max_ratio"
#define SW_COL_FINAL_RATIO "final_ratio"           /* at the last test-phase test */
#define SW_COL_CYCLES_RUN "cycles_run"

enum { SW_T_SURFACED, SW_T_RISE_CYCLE, SW_T_RISE_TIME, SW_T_RISE_SPEED, SW_T_THRESHOLD,
       SW_T_MAX_RATIO, SW_T_FINAL_RATIO, SW_T_CYCLES_RUN, SW_T_N };

/* DIR/summary.h5's /runs as written by sw_collect (sweep_table.c): run ids and the columns
 * above, row i of each. */
struct sw_table {
    size_t n;
    char (*id)[SW_ID];
    double *col[SW_T_N];
};
int sw_table_read(const char *dir, struct sw_table *t, struct dem_error *err);
void sw_table_free(struct sw_table *t);
/* The row of run id, or -1 (hint: the row expected, tried first). */
long sw_table_find(const struct sw_table *t, const char *id, size_t hint);
/* Row i as the struct scaling_rise collect gave (sp_rise_of_detector; sample_phase and the
 * surface rule from o): 1, or 0 if the run was not measured. */
int sw_table_rise(const struct sw_table *t, size_t i, const struct scaling_rise_options *o,
                  struct scaling_rise *r);

/* Write DIR/beds.sbatch and DIR/sweep.sbatch and submit them (sweep_slurm.c); with so->dry
 * print them instead. Returns an exit code; messages on stderr, the runs' job id on stdout. */
int sw_submit_slurm(const char *dir, const struct sw_manifest *m, const struct sw_slurm *so);

#endif
