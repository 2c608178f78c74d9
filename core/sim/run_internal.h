/* SPDX-License-Identifier: MIT
 * Private to the shaking run: the run's state (run.c: setting up, observing, the loop, the run
 * file) and its checkpoints (run_checkpoint.c: writing one, reading its run record back). The
 * dependency is one-way: run.c calls run_checkpoint.c. */
#ifndef REGOLITH_RUN_INTERNAL_H
#define REGOLITH_RUN_INTERNAL_H

#include <math.h>
#include <stdio.h>

#include "sim_internal.h"
#include "dem_rise.h"
#include "dem_runfile.h"

/* a checkpoint's series row: step, time, then the observables in dem_observables' order */
#define N_OBS_FIELDS (2 + DEM_N_OBSERVABLES)

struct dem_run {
    struct dem_error err[1]; /* the last error of execute and checkpoint (dem_run_error) */
    struct dem_scene scene;
    struct dem_scene_derived d;
    struct dem_world *w;
    struct dem_run_options o;
    char output[DEM_PATH_LEN], checkpoint[DEM_PATH_EXT_LEN], spool_path[DEM_PATH_EXT_LEN];
    struct dem_observation *obs;
    size_t n_obs, cap_obs;
    FILE *spool;
    uint64_t n_snap;
    uint64_t last_snap_step;
    double next_snap_cycle;
    struct dem_rise rise; /* the rise detector, fed every observation (record) */
    uint64_t step0;       /* world step when shaking began */
    uint64_t planned;     /* steps the run is planned for */
    double wall_before;   /* wall seconds of earlier sessions */
    double wall_start;    /* this session's start */
    double last_ckpt_wall;
    uint64_t last_ckpt_step;
    double bed_depth, bed_surface;
    char stopped_by[sizeof ((struct dem_run_summary *)0)->stopped_by];
    int finished;
    int have_ckpt;        /* a checkpoint of this session (or the one resumed) is on disk */
    double ckpt_cycle;    /* its cycle */
    size_t n_small;
    double *scratch;      /* heights for medians */
    int have_bed;         /* the run started from a bed file: */
    struct dem_bed_record bed; /* which (the run file's /bed) */
};

static inline double shake_time(const struct dem_run *r)
{
    return dem_world_time(r->w);
}

static inline double cycle_of(const struct dem_run *r, double t)
{
    return t * r->d.omega / (2 * M_PI);
}

/* run_checkpoint.c: read a checkpoint's run group (hid_t `group`) into r: the counters, the
 * surfacing tests, the series and the /bed record (if the checkpoint has one); *planned and
 * *stop_steps are the plan and the --steps stop rule it was started with (0 when absent).
 * Returns 0, or -1 when the record is incomplete or fails its checksum. */
/* run_checkpoint.c: dem_run_checkpoint with the message into err (the run's own, or the
 * caller's when a failure must not replace the run's message). */
enum dem_status dem_run_checkpoint_into(struct dem_run *r, struct dem_error *err);

int dem_run_load_record(struct dem_run *r, int64_t group, uint64_t *planned,
                        uint64_t *stop_steps);

#endif
