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
/* The plan file is not one the sweep writes in dir (its manifest, tables, scripts, lock, or
 * anything in runs/, beds/, scenes/, logs/, state/), by name or through a link: 0, or -1 with
 * the file named in err. */
int sw_refuse_plan_inside(const char *plan_path, const char *dir, struct dem_error *err);
/* A command that reads sweep folders' tables (dirs, at most SW_MAX_FOLDERS) and writes outs
 * (NULL entries skipped; opts: their options): no out is one of those tables (summary.csv,
 * summary.h5, points.csv, sweep.tsv; by name or through a link) or an earlier out. 0, or -1
 * with "OPTION PATH: is the input ..." in err. */
#define SW_MAX_FOLDERS 64
int sw_check_outputs(const char *const *opts, const char *const *outs, size_t n_outs,
                     const char *const *dirs, size_t n_dirs, struct dem_error *err);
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

/* The folder's lock, DIR/sweep.lock (sweep_lock.c): `sweep run` holds the runs and the tables,
 * each `sweep task` shares the runs, `sweep collect` holds the tables. took: what this call
 * locked (for sw_lock_release; 0 when this process held it already). 0, or -1 with the holder
 * named in err. With sw_lock_set_wait(1) a call waits for the holder instead of refusing. */
enum sw_lock_mode { SW_LOCK_RUN, SW_LOCK_TASK, SW_LOCK_COLLECT };
int sw_lock_take(const char *dir, enum sw_lock_mode mode, int *took, struct dem_error *err);
void sw_lock_release(int took);
void sw_lock_set_wait(int wait);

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

/* ---- committed rows (sweep_rows.c; issue 22 item 6) ---- */

/* The columns `sweep collect` writes for m's table, in order (run_id, plan, the axes' keys,
 * seed, bed_id, the measures, regolith_version, git_revision): *names (n_names strings)
 * allocated, freed by sw_table_header_free. 0, or -1 out of memory. */
int sw_table_header(const struct sw_manifest *m, char ***names, size_t *n_names,
                    struct dem_error *err);
void sw_table_header_free(char **names, size_t n_names);

/* Import a committed table's rows into m's folder as DIR/state/ID.row (see sweep_rows.c):
 * *n_imported rows written, *n_other rows of runs the plan does not have. 0, or -1 with err
 * (the table unreadable, of other columns, a row repeated or of another seed or bed). */
int sw_rows_import(const struct sw_manifest *m, const char *table, size_t *n_imported,
                   size_t *n_other, struct dem_error *err);

/* DIR/state/ID.row of the run whose output is DIR/runs/ID.h5; 0, or -1 if run_out is not of
 * that form (sweep_dir.c, as is sw_row_exists). */
int sw_row_path(const char *run_out, char (*out)[SP_PATH + 16]);
/* 1 if the run whose output is run_out (DIR/runs/ID.h5) has an imported row. */
int sw_row_exists(const char *run_out);

/* Who made an imported row. */
struct sw_row_origin {
    char version[32], revision[64];
};

/* The imported row of run_out: values[k] the number under column cols[k] (NaN: "nan" or not a
 * number). 0, or -1 with err. */
int sw_row_read(const struct sw_manifest *m, const char *run_out, const char *const *cols,
                size_t n_cols, double *values, struct sw_row_origin *origin,
                struct dem_error *err);

#endif
