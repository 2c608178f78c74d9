/* SPDX-License-Identifier: MIT
 * Where things are in a run file: the names of its groups, datasets and attributes, shared by
 * its writer (runfile.c) and reader (runfile_read.c) and by nothing else; runfile_layout.c
 * hands them to the Python package as JSON (`regolith info --layout`, layout.json). core/README.md
 * documents the layout; the observables are dem_observables (runfile.c). */
#ifndef REGOLITH_RUNFILE_LAYOUT_H
#define REGOLITH_RUNFILE_LAYOUT_H

#include <stddef.h>

#include "dem.h"

/* top-level groups */
#define RF_H5MD "h5md"
#define RF_PARTICLES "particles"
#define RF_ALL "all" /* the one particle group: /particles/all */
#define RF_ALL_PATH "/" RF_PARTICLES "/" RF_ALL
#define RF_OBSERVABLES "observables"
#define RF_PARAMETERS "parameters"
#define RF_SUMMARY "summary"
#define RF_BED "bed"
#define RF_XDMF "xdmf"

/* /h5md's author and creator groups and their name attribute; /provenance (also in beds and
 * checkpoints, h5io.c) */
#define RF_AUTHOR "author"
#define RF_CREATOR "creator"
#define RF_NAME "name"
#define RF_PROVENANCE "provenance"

/* /particles/all's per-particle datasets, and the unit attribute of a dimensionful dataset */
#define RF_ID "id"
#define RF_SPECIES "species"
#define RF_RADIUS "radius"
#define RF_MASS "mass"
#define RF_LAYER "layer"
#define RF_UNIT "unit"

/* an H5MD time-dependent element's datasets */
#define RF_STEP "step"
#define RF_TIME "time"
#define RF_VALUE "value"

/* /parameters: the scene text, and the attribute the writer adds to [container] */
#define RF_SCENE_INI "scene_ini"
#define RF_FLOOR_Z "floor_z"

/* /particles/all's time-dependent elements, by enum dem_runfile_element, with their units */
static const struct {
    const char *name, *unit;
} rf_elements[3] = {{"position", "cm"}, {"velocity", "cm s-1"}, {"angular_velocity", "rad s-1"}};

/* /summary's attributes: the fields of struct dem_run_summary, written and read by this
 * table (n: elements of a double array; type 's' = string, 'u' = uint64, 'd' = double). */
static const struct {
    const char *name;
    char type;
    size_t n, offset;
    int optional; /* 1: absent in older files, read as NAN */
} rf_summary[] = {
    {"rise_cycle", 'd', 1, offsetof(struct dem_run_summary, rise_cycle), 0},
    {"rise_cycle_phases", 'd', DEM_N_TEST_PHASES,
     offsetof(struct dem_run_summary, rise_cycle_phase), 0},
    {"test_phases", 'd', DEM_N_TEST_PHASES, offsetof(struct dem_run_summary, test_phase), 0},
    {"bed_depth", 'd', 1, offsetof(struct dem_run_summary, bed_depth), 0},
    {"bed_surface", 'd', 1, offsetof(struct dem_run_summary, bed_surface), 0},
    {"wall_seconds", 'd', 1, offsetof(struct dem_run_summary, wall_seconds), 0},
    {"particle_steps_per_second", 'd', 1,
     offsetof(struct dem_run_summary, particle_steps_per_second), 0},
    {"steps", 'u', 1, offsetof(struct dem_run_summary, steps), 0},
    {"cycles", 'd', 1, offsetof(struct dem_run_summary, cycles), 0},
    {"stopped_by", 's', 1, offsetof(struct dem_run_summary, stopped_by), 0},
    /* the rise detector's (dem_rise.h): optional, NAN when a file from before it lacks them */
#define RF_RISE(name, field) {name, 'd', 1, offsetof(struct dem_run_summary, field), 1}
    RF_RISE("rise_time_s", rise_time),
    RF_RISE("rise_speed_cm_s", rise_speed),
    RF_RISE("threshold_at_rise_cm", threshold_at_rise),
    RF_RISE("rise_cycle_persist", rise_cycle_persist),
    RF_RISE("rise_cycle_median", rise_cycle_median),
    RF_RISE("frac_above_after_rise", frac_above_after),
    RF_RISE("frac_at_surface", frac_at_surface),
    RF_RISE("max_ratio", max_ratio),
    RF_RISE("final_ratio", final_ratio),
    RF_RISE("n_tests", n_tests),
    RF_RISE("n_sparse_tests", n_sparse),
    RF_RISE("t_end_s", t_end),
    RF_RISE("z_l_mean_last_half_cm", z_l_mean_last_half),
#undef RF_RISE
};
#define RF_N_SUMMARY (sizeof rf_summary / sizeof rf_summary[0])

/* /bed's attributes */
#define RF_BED_FILE "file"
#define RF_BED_MATERIAL "material"
#define RF_BED_SEED "seed"
#define RF_BED_HASH "hash"

#endif
