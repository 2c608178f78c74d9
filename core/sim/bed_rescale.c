/* SPDX-License-Identifier: MIT
 * A bed in other units (M14 sec. 3.5: at fixed (A~, w~) the same experiment in any gravity).
 *
 * With lengths and masses kept and the time unit stretched by 1/r, r = sqrt(a_g' / a_g), the
 * equations of motion of the linear spring-dashpot model are unchanged when gravity goes as r^2,
 * the springs k_n, k_t as r^2 and dt as 1/r: velocities and spins scale as r, forces, torques
 * and energies as r^2, times as 1/r, and the dashpots C = c sqrt(k mu) as r by themselves.
 * Lengths (positions, overlaps, the tangential springs' stretch, the neighbour-list reference
 * positions) and directions do not change. So a bed rescaled this way, shaken at the same
 * (A~, w~), repeats the original run step for step in the new units, up to round-off.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_internal.h"

enum dem_status dem_bed_rescale(const char *in, const struct dem_scene *s_in,
                                const struct dem_scene_derived *d_in, const char *out,
                                const struct dem_scene *s_out,
                                const struct dem_scene_derived *d_out, struct dem_error *err)
{
    const double a_g_in = d_in->a_g, a_g_out = d_out->a_g;
    if (!(a_g_in > 0) || !(a_g_out > 0) || !isfinite(a_g_in) || !isfinite(a_g_out)) {
        return dem_error_set(err, DEM_ERR_INVALID,
                             "bed rescale: gravities must be finite and > 0, got %g and %g", a_g_in,
                             a_g_out);
    }
    struct dem_world *w = NULL;
    enum dem_status st = dem_bed_read(in, s_in, d_in, &w, err);
    if (st)
        return st;
    const double r = sqrt(a_g_out / a_g_in), r2 = a_g_out / a_g_in;
    struct dem_particles *p = &w->p;
    for (size_t i = 0; i < p->n; i++)
        for (int k = 0; k < 3; k++) {
            p->v[i][k] *= r;
            p->w[i][k] *= r;
            p->f[i][k] *= r2;
            p->t[i][k] *= r2;
        }
    for (size_t k = 0; k < w->pairs.n; k++)
        w->pairs.hist[k].claim /= r;
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++)
        for (size_t i = 0; i < p->n; i++)
            w->wall_hist[wi * p->cap + i].claim /= r;
    for (int k = 0; k < 3; k++)
        w->g_now[k] *= r2;
    w->time /= r;
    w->grav.seg_t0 /= r;
    w->grav.seg_t1 /= r;
    uint64_t seed = s_out->seed;
    st = dem_bed_write(out, w, s_out, d_out, seed, err);
    dem_world_free(w);
    return st;
}
