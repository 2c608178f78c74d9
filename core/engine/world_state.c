/* SPDX-License-Identifier: MIT
 * The full state of a world as plain arrays, for the files that store it (checkpoints and bed
 * files: core/sim/world_state_h5.c writes and reads them in HDF5). The state is every particle
 * array the next step reads (positions, full-step velocities and spins, the forces and torques
 * of the last evaluation, which the next half kick uses, and the neighbour-list reference
 * positions), the neighbour pairs with their tangential histories, the particle-wall
 * histories, the gravity law's random stream and jolt segment, the clock and the step count.
 * Restoring it and stepping gives the same bits as never having stopped. The configuration is
 * not part of it: the caller configures the world first.
 *
 * Restoring, in order: dem_world_restore_check (a configured, empty world with room), fill
 * w->p's stored arrays and set w->p.n, dem_world_restore_particles (checks them, derives the
 * inverse masses and inertias, prepares the pair tables), dem_world_restore_pairs_alloc, fill
 * w->pairs.ij, dem_world_restore_pairs and dem_world_restore_wall_hist (the histories), set
 * w->time, dem_world_restore_clock (then fill the gravity RNG's state), and
 * dem_world_restore_finish. */
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "dem_internal.h"

/* A history as 7 doubles (s[3], n_old[3], claim) and its stamp. */
static void pack_hist(const struct dem_tangent_hist *h, double *row, int64_t *stamp)
{
    memcpy(row, h->s, 3 * sizeof(double));
    memcpy(row + 3, h->n_old, 3 * sizeof(double));
    row[6] = h->claim;
    *stamp = h->stamp;
}

static void unpack_hist(struct dem_tangent_hist *h, const double *row, int64_t stamp)
{
    memcpy(h->s, row, 3 * sizeof(double));
    memcpy(h->n_old, row + 3, 3 * sizeof(double));
    h->claim = row[6];
    h->stamp = stamp;
}

void dem_world_pack_pair_hist(const struct dem_world *w, double *rows, int64_t *stamps)
{
    for (size_t k = 0; k < w->pairs.n; k++)
        pack_hist(&w->pairs.hist[k], rows + 7 * k, stamps + k);
}

void dem_world_pack_wall_hist(const struct dem_world *w, double *rows, int64_t *stamps)
{
    const struct dem_particles *p = &w->p;
    size_t n = p->n;
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++)
        for (size_t i = 0; i < n; i++)
            pack_hist(&w->wall_hist[wi * p->cap + i], rows + 7 * (wi * n + i), stamps + wi * n + i);
}

void dem_world_gravity_segment(const struct dem_world *w, double seg[6])
{
    const struct dem_gravity_state *gs = &w->grav;
    seg[0] = gs->seg_t0;
    seg[1] = gs->seg_t1;
    seg[2] = gs->seg_on;
    seg[3] = gs->target[0];
    seg[4] = gs->target[1];
    seg[5] = gs->target[2];
}

enum dem_status dem_world_restore_check(const struct dem_world *w, long long n,
                                        struct dem_error *err)
{
    if (!w->configured || w->started || w->p.n)
        return dem_set_error(err, DEM_ERR_STATE, "load_state: needs a configured, empty world");
    if (n < 0 || (size_t)n > w->p.cap)
        return dem_set_error(err, DEM_ERR_FORMAT,
                             "state holds %lld particles, the world has room for %zu", n, w->p.cap);
    return DEM_OK;
}

enum dem_status dem_world_restore_particles(struct dem_world *w, struct dem_error *err)
{
    struct dem_particles *p = &w->p;
    for (size_t i = 0; i < p->n; i++) {
        if (!(p->m[i] > 0) || !(p->x[i][3] > 0) || p->material[i] < 0 ||
            (size_t)p->material[i] >= w->cfg.n_materials) {
            dem_set_error(err, DEM_ERR_FORMAT,
                          "state: particle %zu has an invalid mass, radius or material", i);
            p->n = 0;
            return DEM_ERR_FORMAT;
        }
        p->inv_m[i] = 1.0 / p->m[i];
        p->inv_i[i] = 1.0 / (0.4 * p->m[i] * p->x[i][3] * p->x[i][3]);
    }
    enum dem_status s = dem_world_prepare(w);
    if (s)
        dem_error_copy(err, w->err);
    return s;
}

enum dem_status dem_world_restore_pairs_alloc(struct dem_world *w, size_t n_pairs)
{
    free(w->pairs.ij);
    free(w->pairs.hist);
    w->pairs.ij = malloc((n_pairs ? n_pairs : 1) * sizeof *w->pairs.ij);
    w->pairs.hist = malloc((n_pairs ? n_pairs : 1) * sizeof *w->pairs.hist);
    w->pairs.n = w->pairs.cap = n_pairs;
    return w->pairs.ij && w->pairs.hist ? DEM_OK : DEM_ERR_NOMEM;
}

enum dem_status dem_world_restore_pairs(struct dem_world *w, const double *rows,
                                        const int64_t *stamps, struct dem_error *err)
{
    size_t un = w->p.n;
    for (size_t k = 0; k < w->pairs.n; k++) {
        struct dem_tangent_hist *h = &w->pairs.hist[k];
        if (w->pairs.ij[k][0] >= un || w->pairs.ij[k][1] >= un ||
            w->pairs.ij[k][0] >= w->pairs.ij[k][1]) {
            return dem_set_error(err, DEM_ERR_FORMAT, "state: neighbour pair %zu is invalid", k);
        }
        unpack_hist(h, rows + 7 * k, stamps[k]);
    }
    return DEM_OK;
}

void dem_world_restore_wall_hist(struct dem_world *w, const double *rows, const int64_t *stamps)
{
    struct dem_particles *p = &w->p;
    size_t un = p->n;
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++)
        for (size_t i = 0; i < un; i++)
            unpack_hist(&w->wall_hist[wi * p->cap + i], rows + 7 * (wi * un + i), stamps[wi * un + i]);
}

enum dem_status dem_world_restore_clock(struct dem_world *w, uint64_t step, uint64_t n_rebuilds,
                                        const double seg[6], struct dem_error *err)
{
    /* the jolt law's current segment [seg_t0, seg_t1) and whether it is a jolt (1) or a break
     * (0): a file's NaN, an infinity or a reversed segment would be UB or an endless redraw */
    if (!isfinite(seg[0]) || !isfinite(seg[1]) || !(seg[0] <= seg[1]) ||
        !(seg[2] == 0.0 || seg[2] == 1.0)) {
        return dem_set_error(err, DEM_ERR_FORMAT,
                             "state: gravity segment [%g, %g] s, flag %g: need finite t0 <= t1 "
                             "and a flag of 0 or 1",
                             seg[0], seg[1], seg[2]);
    }
    w->step = step;
    w->n_rebuilds = n_rebuilds;
    enum dem_status s = dem_gravity_state_init(&w->grav, &w->cfg.gravity, w->time);
    if (s) {
        return dem_set_error(err, s, "load_state: out of memory");
    }
    struct dem_gravity_state *gs = &w->grav;
    gs->seg_t0 = seg[0];
    gs->seg_t1 = seg[1];
    gs->seg_on = (int)seg[2];
    memcpy(gs->target, seg + 3, 3 * sizeof(double));
    return DEM_OK;
}

enum dem_status dem_world_restore_finish(struct dem_world *w, struct dem_error *err)
{
    /* walls at the restored time; gravity is g_now as saved (the next kick uses it) */
    double keep[3];
    memcpy(keep, w->g_now, sizeof keep);
    for (size_t i = 0; i < w->cfg.n_walls; i++)
        dem_motion_eval(&w->cfg.walls[i].motion, w->time, w->wall_off[i], w->wall_vel[i]);
    memcpy(w->g_now, keep, sizeof keep);
    /* the contact index (where each particle's pairs are) is derived from the pair list */
    enum dem_status s = dem_pairlist_reindex(w);
    if (s) {
        return dem_set_error(err, s, "load_state: %s", dem_error_message(w->err));
    }
    w->started = true;
    return DEM_OK;
}
