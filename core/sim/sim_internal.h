/* SPDX-License-Identifier: MIT
 * Private declarations of the regolith sim (core/sim): the functions its files share. It builds
 * on the engine's private layout (core/engine/dem_internal.h). Nothing here is part of the
 * public API (core/sim/include/dem_sim.h). */
#ifndef REGOLITH_SIM_INTERNAL_H
#define REGOLITH_SIM_INTERNAL_H

#include <stdio.h>

#include "dem_internal.h"
#include "dem_sim.h"

/* world_state_h5.c: a world's state in an HDF5 group (hid_t is HDF5's int64_t handle) */
enum dem_status dem_world_save_state(const struct dem_world *w, int64_t group, char *err,
                                     size_t len);
enum dem_status dem_world_load_state(struct dem_world *w, int64_t group, char *err, size_t len);
long long dem_state_particle_count(int64_t group);

/* pour.c */
double dem_median(double *a, size_t n); /* reorders a; NAN when n = 0 */

/* run.c accessors for output.c, which writes the run file */
const struct dem_scene *dem_run_scene(const struct dem_run *r);
const struct dem_scene_derived *dem_run_derived(const struct dem_run *r);
const struct dem_observation *dem_run_series(const struct dem_run *r, size_t *n);
FILE *dem_run_spool(const struct dem_run *r, uint64_t *n_snap, size_t *record_size);
const char *dem_run_spool_path(const struct dem_run *r);
const struct dem_run_options *dem_run_options_of(const struct dem_run *r);
enum dem_status dem_run_write_output(struct dem_run *r, char *err, size_t len);

#endif
