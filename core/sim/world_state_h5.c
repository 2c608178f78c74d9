/* SPDX-License-Identifier: MIT
 * The full state of a world in an HDF5 group, for checkpoints and bed files: the arrays the
 * engine's world_state.c names (core/engine/world_state.c says what they are and why they
 * suffice), one dataset each, the histories as rows of 7 doubles with their stamps apart, and
 * the clock, step count and gravity segment as attributes. Restoring it and stepping gives the
 * same bits as never having stopped. The configuration is not stored: the caller rebuilds it
 * from the scene, which is deterministic.
 * Every dataset carries a Fletcher-32 checksum, so a corrupted file fails to read. */
#include <string.h>

#include "sim_internal.h"
#include "h5io.h"

#define W(name, type, rank, dims, data)                                                   \
    do {                                                                                \
        if (h5io_write(g, name, type, rank, dims, data, 1))                              \
            goto fail;                                                                  \
    } while (0)

enum dem_status dem_world_save_state(const struct dem_world *w, hid_t g, struct dem_error *err)
{
    const struct dem_particles *p = &w->p;
    hsize_t n = p->n, rows[2] = {n, 4}, np = w->pairs.n;
    size_t nw = w->cfg.n_walls;
    double *buf = NULL;
    W("x", H5T_NATIVE_DOUBLE, 2, rows, p->x);
    W("v", H5T_NATIVE_DOUBLE, 2, rows, p->v);
    W("w", H5T_NATIVE_DOUBLE, 2, rows, p->w);
    W("f", H5T_NATIVE_DOUBLE, 2, rows, p->f);
    W("t", H5T_NATIVE_DOUBLE, 2, rows, p->t);
    W("x0", H5T_NATIVE_DOUBLE, 2, rows, p->x0);
    W("mass", H5T_NATIVE_DOUBLE, 1, &n, p->m);
    W("id", H5T_NATIVE_UINT64, 1, &n, p->id);
    W("tags", H5T_NATIVE_UINT32, 1, &n, p->tags);
    W("layer", H5T_NATIVE_INT32, 1, &n, p->layer);
    W("material", H5T_NATIVE_INT32, 1, &n, p->material);
    hsize_t pdims[2] = {np, 2};
    W("pairs", H5T_NATIVE_UINT32, 2, pdims, w->pairs.ij);
    /* histories as doubles: s[3], n_old[3], claim, and the stamp separately */
    size_t nh = np > nw * n ? np : nw * n;
    buf = malloc((nh ? nh : 1) * 7 * sizeof *buf);
    int64_t *stamp = malloc((nh ? nh : 1) * sizeof *stamp);
    if (!buf || !stamp) {
        free(buf);
        free(stamp);
        return dem_error_set(err, DEM_ERR_NOMEM, "checkpoint: out of memory");
    }
    dem_world_pack_pair_hist(w, buf, stamp);
    hsize_t hd[2] = {np, 7};
    if (h5io_write(g, "pair_hist", H5T_NATIVE_DOUBLE, 2, hd, buf, 1) ||
        h5io_write(g, "pair_stamp", H5T_NATIVE_INT64, 1, &np, stamp, 1))
        goto fail_free;
    dem_world_pack_wall_hist(w, buf, stamp);
    hsize_t wd[2] = {nw * n, 7}, wn = nw * n;
    if (h5io_write(g, "wall_hist", H5T_NATIVE_DOUBLE, 2, wd, buf, 1) ||
        h5io_write(g, "wall_stamp", H5T_NATIVE_INT64, 1, &wn, stamp, 1))
        goto fail_free;
    free(buf);
    free(stamp);
    buf = NULL;
    uint64_t step = w->step, nreb = w->n_rebuilds, nwalls = nw;
    double elastic = dem_contacts_elastic_energy(w); /* computed on request, not stored */
    if (h5io_attr(g, "time", H5T_NATIVE_DOUBLE, &w->time) ||
        h5io_attr(g, "step", H5T_NATIVE_UINT64, &step) ||
        h5io_attr(g, "n_rebuilds", H5T_NATIVE_UINT64, &nreb) ||
        h5io_attr(g, "n_walls", H5T_NATIVE_UINT64, &nwalls) ||
        h5io_attr_array(g, "g_now", H5T_NATIVE_DOUBLE, 3, w->g_now) ||
        h5io_attr(g, "max_overlap", H5T_NATIVE_DOUBLE, &w->max_overlap) ||
        h5io_attr(g, "elastic_energy", H5T_NATIVE_DOUBLE, &elastic))
        goto fail;
    double seg[6];
    dem_world_gravity_segment(w, seg);
    if (h5io_attr_array(g, "gravity_segment", H5T_NATIVE_DOUBLE, 6, seg))
        goto fail;
    const struct dem_gravity_state *gs = &w->grav;
    if (gs->rng) {
        hsize_t rs = gsl_rng_size(gs->rng);
        if (h5io_write(g, "gravity_rng", H5T_NATIVE_UCHAR, 1, &rs, gsl_rng_state(gs->rng), 0))
            goto fail;
    }
    return DEM_OK;
fail_free:
    free(buf);
    free(stamp);
fail: {
    char e[200];
    return dem_error_set(err, DEM_ERR_IO, "writing the world state: %s", h5io_last_error(e));
}
}

#define R(name, type, count, data)                                                                 \
    do {                                                                                           \
        if (h5io_read(g, name, type, count, data)) {                                               \
            dem_error_set(err, DEM_ERR_FORMAT,                                                     \
                          "state dataset '%s' is missing, of the wrong size or fails "             \
                          "its checksum",                                                          \
                          name);                                                                   \
            goto fail;                                                                             \
        }                                                                                          \
    } while (0)

long long dem_state_particle_count(hid_t g)
{
    return h5io_count(g, "mass");
}

enum dem_status dem_world_load_state(struct dem_world *w, hid_t g, struct dem_error *err)
{
    struct dem_particles *p = &w->p;
    long long n = h5io_count(g, "mass");
    double *buf = NULL;
    int64_t *stamp = NULL;
    enum dem_status s = dem_world_restore_check(w, n, err);
    if (s)
        return s;
    uint64_t nwalls = 0;
    if (h5io_read_attr(g, "n_walls", H5T_NATIVE_UINT64, &nwalls) ||
        nwalls != w->cfg.n_walls) {
        return dem_error_set(err, DEM_ERR_FORMAT,
                             "state was saved with %llu walls, the scene has %zu",
                             (unsigned long long)nwalls, w->cfg.n_walls);
    }
    p->n = (size_t)n;
    size_t un = (size_t)n;
    R("x", H5T_NATIVE_DOUBLE, 4 * un, p->x);
    R("v", H5T_NATIVE_DOUBLE, 4 * un, p->v);
    R("w", H5T_NATIVE_DOUBLE, 4 * un, p->w);
    R("f", H5T_NATIVE_DOUBLE, 4 * un, p->f);
    R("t", H5T_NATIVE_DOUBLE, 4 * un, p->t);
    R("x0", H5T_NATIVE_DOUBLE, 4 * un, p->x0);
    R("mass", H5T_NATIVE_DOUBLE, un, p->m);
    R("id", H5T_NATIVE_UINT64, un, p->id);
    R("tags", H5T_NATIVE_UINT32, un, p->tags);
    R("layer", H5T_NATIVE_INT32, un, p->layer);
    R("material", H5T_NATIVE_INT32, un, p->material);
    if ((s = dem_world_restore_particles(w, err)))
        return s;
    long long np = h5io_count(g, "pair_stamp");
    if (np < 0) {
        dem_error_set(err, DEM_ERR_FORMAT, "state dataset 'pair_stamp' is missing");
        goto fail_fmt;
    }
    /* a pair's row: 2 indices, 7 history doubles, a stamp (what pairs, pair_hist and
     * pair_stamp hold); a corrupt count must not be allocated */
    if (!h5io_extent_ok(g, "pair_stamp", (unsigned long long)np, 2 * 4 + 7 * 8 + 8, err)) {
        dem_error_prefix(err, "state dataset ");
        goto fail_fmt;
    }
    size_t unp = (size_t)np, nh = unp > nwalls * un ? unp : nwalls * un;
    s = dem_world_restore_pairs_alloc(w, unp);
    buf = malloc((nh ? nh : 1) * 7 * sizeof *buf);
    stamp = malloc((nh ? nh : 1) * sizeof *stamp);
    if (s || !buf || !stamp) {
        dem_error_set(err, DEM_ERR_NOMEM, "load_state: out of memory");
        free(buf);
        free(stamp);
        return DEM_ERR_NOMEM;
    }
    R("pairs", H5T_NATIVE_UINT32, 2 * unp, w->pairs.ij);
    R("pair_hist", H5T_NATIVE_DOUBLE, 7 * unp, buf);
    R("pair_stamp", H5T_NATIVE_INT64, unp, stamp);
    if (dem_world_restore_pairs(w, buf, stamp, err))
        goto fail_fmt;
    R("wall_hist", H5T_NATIVE_DOUBLE, 7 * nwalls * un, buf);
    R("wall_stamp", H5T_NATIVE_INT64, nwalls * un, stamp);
    dem_world_restore_wall_hist(w, buf, stamp);
    free(buf);
    free(stamp);
    buf = NULL;
    stamp = NULL;
    uint64_t step = 0, nreb = 0;
    double seg[6], elastic; /* informative: the world recomputes it from the state */
    if (h5io_read_attr(g, "time", H5T_NATIVE_DOUBLE, &w->time) ||
        h5io_read_attr(g, "step", H5T_NATIVE_UINT64, &step) ||
        h5io_read_attr(g, "n_rebuilds", H5T_NATIVE_UINT64, &nreb) ||
        h5io_read_attr_n(g, "g_now", H5T_NATIVE_DOUBLE, 3, w->g_now) ||
        h5io_read_attr(g, "max_overlap", H5T_NATIVE_DOUBLE, &w->max_overlap) ||
        h5io_read_attr(g, "elastic_energy", H5T_NATIVE_DOUBLE, &elastic) ||
        h5io_read_attr_n(g, "gravity_segment", H5T_NATIVE_DOUBLE, 6, seg)) {
        dem_error_set(err, DEM_ERR_FORMAT, "state: missing clock, step or gravity attributes");
        goto fail_fmt;
    }
    if ((s = dem_world_restore_clock(w, step, nreb, seg, err)))
        return s;
    struct dem_gravity_state *gs = &w->grav;
    if (gs->rng) {
        size_t rs = gsl_rng_size(gs->rng);
        if (h5io_count(g, "gravity_rng") != (long long)rs) {
            dem_error_set(err, DEM_ERR_FORMAT,
                          "state: the gravity random stream is missing or of another kind");
            goto fail_fmt;
        }
        R("gravity_rng", H5T_NATIVE_UCHAR, rs, gsl_rng_state(gs->rng));
    }
    return dem_world_restore_finish(w, err);
fail:
    free(buf);
    free(stamp);
    p->n = 0;
    return DEM_ERR_FORMAT;
fail_fmt:
    free(buf);
    free(stamp);
    p->n = 0;
    return DEM_ERR_FORMAT;
}
