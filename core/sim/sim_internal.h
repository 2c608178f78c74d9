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
enum dem_status dem_world_save_state(const struct dem_world *w, int64_t group,
                                     struct dem_error *err);
enum dem_status dem_world_load_state(struct dem_world *w, int64_t group, struct dem_error *err);
long long dem_state_particle_count(int64_t group);

/* scene.c: d is dem_scene_derive(s, d->a_g), field for field (a derived scene handed to pour,
 * beds and runs must be the scene's own); DEM_ERR_INVALID naming the first field that differs. */
enum dem_status dem_scene_derived_check(const struct dem_scene *s,
                                        const struct dem_scene_derived *d, struct dem_error *err);

/* pour.c */
double dem_median(double *a, size_t n); /* reorders a; NAN when n = 0 */

#endif
