/* SPDX-License-Identifier: MIT
 * `regolith sweep`, private to pipelines/: a plan file (INI, read with inih) names a base scene
 * and axes of scene keys; sweep_plan.c expands it into runs with stable ids and the beds they
 * share, sweep_dir.c keeps the output folder (manifest, scenes, run state), cmd_sweep.c drives
 * the local pool (scaling_pool.c) or a Slurm job array, sweep_collect.c writes the table. */
#ifndef REGOLITH_SWEEP_H
#define REGOLITH_SWEEP_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#include "dem.h"
#include "scaling_pipeline.h"

#define SW_MAX_AXES 16
#define SW_MAX_TIED 8
#define SW_VALUE 64
#define SW_MAX_RUNS 1000000     /* runs of a plan: its expansion holds each one's scene (1.7 kB) */
#define SW_ID 16                 /* "r" or "b" + 12 hex digits + NUL */
#define SW_RATE_RECORDED 5.2e7   /* particle-steps per CPU-second: README, the full default run
                                    on one core */

struct sw_axis {
    char name[64];
    int line;                        /* of its `values` in the plan */
    size_t n_keys;
    char section[SW_MAX_TIED][32], key[SW_MAX_TIED][32];
    int bed[SW_MAX_TIED];            /* the key defines the bed (or is a gravity key) */
    int resc[SW_MAX_TIED];           /* a gravity or spring key: with beds = rescaled the bed is
                                        poured at the base value and rescaled to the run's */
    size_t n_values;
    char (*values)[SW_VALUE];
};

struct sw_plan {
    char path[SP_PATH];              /* the plan file */
    char name[64];
    char scene_path[SP_PATH];        /* the base scene, resolved */
    int zip;                         /* 0 product, 1 zip */
    uint64_t *seeds;
    size_t n_seeds;
    double cycles;                   /* > 0 overrides [stop] cycles */
    int on_surface;                  /* -1 the scene's, 0 cycles, 1 surfaced */
    int persist;                     /* > 0 overrides [stop] persist */
    double checkpoint_minutes;       /* < 0 the scene's */
    double snapshot_every;           /* [output] snapshot_every of every run, cycles (0 none) */
    double rate;                     /* particle-steps per CPU-second for the estimate */
    int test_size;                   /* the tiny bed, a few cycles */
    int rescaled;                    /* beds = rescaled: dem_bed_rescale to each run's gravity */
    size_t n_axes;
    struct sw_axis axes[SW_MAX_AXES];
    size_t n_points;
    struct dem_scene base;           /* the base scene with the plan's common settings */
};

struct sw_bed {
    char id[SW_ID];
    uint64_t seed;
    double a_g, cost;
    struct dem_scene scene;          /* the pour's scene */
};

struct sw_run {
    char id[SW_ID];
    size_t point, seed_index, bed;
    uint64_t seed;
    double a_g, cost;
    int rescale;                     /* its bed is rescaled from the poured one (beds/ID.h5) */
    struct dem_scene scene;
};

struct sw_expansion {
    struct sw_run *runs;
    size_t n_runs;
    struct sw_bed *beds;
    size_t n_beds;
    double run_cost, bed_cost;       /* planned particle-steps (runs: an upper bound) */
};

/* Read and check a plan; every problem as "FILE:LINE: [section] key: message" into err (one per
 * line). test_size replaces the bed by the tiny one. 0 ok, -1 bad plan, -2 unreadable. */
int sw_plan_load(struct sw_plan *p, const char *path, int test_size, struct dem_error *err);
void sw_plan_free(struct sw_plan *p);

/* The value index of axis a at point. */
size_t sw_point_value(const struct sw_plan *p, size_t point, size_t a);

/* Expand the plan: every run's scene, id and bed. Each combination that fails the scene's
 * validation is reported (with its values) in err; returns the number of bad combinations
 * (0 ok), or -1 out of memory. */
long sw_expand(const struct sw_plan *p, struct sw_expansion *x, struct dem_error *err);
void sw_expansion_free(struct sw_expansion *x);

/* The descriptor table of plan keys, printed by `regolith sweep --keys`. */
void sw_print_keys(void);

/* FNV-1a 64-bit hash of text as 12 hex digits after prefix. */
void sw_hash_id(const char *text, char prefix, char out[SW_ID]);

/* Slurm options of `sweep run` and the scaling commands. */
struct sw_slurm {
    int on, dry;
    const char *partition, *time;
    uint64_t array_max, chunk;
    const char *extra[32];
    size_t n_extra;
};

#define SW_MAX_JOBS 4096       /* -j at most */

/* Take a backend option that cli_next returned (id 'j' or OPT_BK_*, cli.h) with its value:
 * 1 taken, 0 not a backend option, -1 bad value (message printed with prefix). */
int sw_backend_take(int id, const char *value, uint64_t *jobs, struct sw_slurm *so,
                    const char *prefix);
/* The Slurm-only options without --slurm, or -j with it: -1 with a message. */
int sw_backend_check(const struct sw_slurm *so, uint64_t jobs, const char *prefix);

/* `regolith sweep`'s --help text; a usage error "regolith sweep: ..." with the --help hint
 * (returns EXIT_USAGE); status and collect (sweep_status.c, argv[0] the sub-command). */
void sweep_help(FILE *f);
__attribute__((format(printf, 1, 2))) int sweep_usage_error(const char *fmt, ...);
int sweep_cmd_status(int argc, char **argv);
int sweep_cmd_collect(int argc, char **argv);

/* The CPUs this process may use (sched_getaffinity), at least 1. */
int sweep_default_jobs(void);

/* Expand plan_path into dir and run it (local pool of jobs processes, or submit to Slurm when
 * so->on). tag prefixes the progress lines. On return *submitted says the runs went to Slurm.
 * Returns an exit code; the manifest is read into *m (free with sw_manifest_free) when the
 * folder was prepared. n_bad: jobs that failed for good. */
struct sw_manifest;
int sweep_execute(const char *plan_path, const char *dir, int jobs, int test_size, int quiet,
                  const struct sw_slurm *so, const char *tag, struct sw_manifest *m,
                  int *submitted, int *n_bad);

/* `regolith sweep plot DIR ...` (sweep_plot.c): argv[0] is "plot". Returns an exit code. */
int sweep_cmd_plot(int argc, char **argv);

/* Text copied from the inputs into tables, file names and scripts (sweep_text.c). */
/* The first control character (TAB, newline, ...; a NUL ends s) or character of also in s, or
 * NULL. */
const char *sw_text_bad(const char *s, const char *also);
/* A character for a message: TAB, newline, \xHH or 'c'. */
void sw_text_char(char ch, char out[8]);
/* s as one CSV field (RFC 4180: quoted, with "" for ", when it holds a comma, quote, CR or LF).
 * 0, or -1 on a write error. */
int sw_csv_put(FILE *f, const char *s);
/* s as one argument of an #SBATCH line: in double quotes, with " and \ escaped by \ (sbatch's
 * own parsing of its directives) and, if percent, % as %% (not a filename pattern). s must have
 * no control characters (sw_text_bad). A new string (the caller frees it), NULL out of memory. */
char *sw_sbatch_arg(const char *s, int percent);
/* s onto f for a terminal: at most max characters ("..." after), each control or non-ASCII
 * byte and \ as \xHH. 0, or -1 on a write error. */
int sw_text_escape(FILE *f, const char *s, size_t max);

#endif
