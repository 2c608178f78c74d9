/* SPDX-License-Identifier: MIT
 * The world: particles, walls, gravity, materials and contact history; configure, start,
 * observe.
 *
 * The step and its integration: step.c (one list of phases for one thread and a team).
 *
 * Stability (leapfrog with a linear damped spring): h < 2 (sqrt(1 + xi^2) - xi) / w0 with
 * w0^2 = k/mu for the stiffest spring (k_n, or 7/2 k_t for the tangential mode, S12 eq. 30) and
 * the lightest reduced mass (m_min/2 between particles, m_min against a wall), xi the damping
 * ratio of the most damped material. A world whose dt exceeds it is refused.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contact_batch.h"

void dem_config_init(struct dem_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->n_materials = 1;
    cfg->materials[0] = (struct dem_material){
        .eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7, .mu_r = 0.1, .mu_t = 0, .k_n = 0, .k_t = 0};
    cfg->gravity.kind = DEM_GRAVITY_CONSTANT;
    cfg->n_threads = 0;
}

struct dem_world *dem_world_create(size_t capacity)
{
    struct dem_world *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    struct dem_particles *p = &w->p;
    size_t cap = capacity ? capacity : 1;
    p->cap = cap;
    size_t row = cap * 4 * sizeof(double);
    p->x = dem_alloc_aligned(row);
    p->v = dem_alloc_aligned(row);
    p->w = dem_alloc_aligned(row);
    p->vp = dem_alloc_aligned(row);
    p->wp = dem_alloc_aligned(row);
    p->f = dem_alloc_aligned(row);
    p->t = dem_alloc_aligned(row);
    p->x0 = dem_alloc_aligned(row);
    p->m = dem_alloc_aligned(cap * sizeof(double));
    p->inv_m = dem_alloc_aligned(cap * sizeof(double));
    p->inv_i = dem_alloc_aligned(cap * sizeof(double));
    p->id = dem_alloc_aligned(cap * sizeof(uint64_t));
    p->tags = dem_alloc_aligned(cap * sizeof(uint32_t));
    p->layer = dem_alloc_aligned(cap * sizeof(int32_t));
    p->material = dem_alloc_aligned(cap * sizeof(int32_t));
    if (!p->x || !p->v || !p->w || !p->vp || !p->wp || !p->f || !p->t || !p->x0 || !p->m ||
        !p->inv_m || !p->inv_i || !p->id || !p->tags || !p->layer || !p->material)
        goto fail;
    return w;
fail:
    dem_world_free(w);
    return NULL;
}

void dem_world_free(struct dem_world *w)
{
    if (!w)
        return;
    dem_particles_free(&w->p);
    dem_pairlist_free(&w->pairs);
    free(w->wall_hist);
    dem_contact_index_free(&w->index);
    free(w->args);
    free(w->prof);
    dem_domains_free(w->dom);
    dem_gravity_state_free(&w->grav);
    free(w);
}

const char *dem_world_error(const struct dem_world *w)
{
    return w ? dem_error_message(w->err) : "no world (out of memory)";
}

enum dem_status dem_world_configure(struct dem_world *w, const struct dem_config *cfg)
{
    if (w->started)
        return dem_set_error(w->err, DEM_ERR_STATE, "configure: the world has already started");
    if (!(cfg->dt > 0) || !isfinite(cfg->dt))
        return dem_set_error(w->err, DEM_ERR_INVALID, "dt must be > 0 [s], got %g", cfg->dt);
    if (!(cfg->skin >= 0))
        return dem_set_error(w->err, DEM_ERR_INVALID, "skin must be >= 0 [cm], got %g", cfg->skin);
    if (!(cfg->overlap_fatal >= 0))
        return dem_set_error(w->err, DEM_ERR_INVALID, "overlap_fatal must be >= 0, got %g",
                             cfg->overlap_fatal);
    if (cfg->n_materials < 1 || cfg->n_materials > DEM_MAX_MATERIALS)
        return dem_set_error(w->err, DEM_ERR_INVALID, "n_materials must be 1..%d, got %zu",
                             DEM_MAX_MATERIALS, cfg->n_materials);
    if (cfg->n_walls > DEM_MAX_WALLS)
        return dem_set_error(w->err, DEM_ERR_INVALID, "at most %d walls, got %zu", DEM_MAX_WALLS,
                             cfg->n_walls);
    enum dem_status s;
    for (size_t i = 0; i < cfg->n_materials; i++)
        if ((s = dem_material_validate(&cfg->materials[i], 1, i, w->err)))
            return s;
    for (size_t i = 0; i < cfg->n_walls; i++)
        if ((s = dem_wall_validate(&cfg->walls[i], i, cfg->n_materials, w->err)))
            return s;
    if ((s = dem_gravity_validate(&cfg->gravity, w->err)))
        return s;
    w->cfg = *cfg;
    w->configured = true;
    return DEM_OK;
}

enum dem_status dem_world_add_particle(struct dem_world *w, const struct dem_particle *q)
{
    struct dem_particles *p = &w->p;
    if (w->started || !w->configured)
        return dem_set_error(w->err, DEM_ERR_STATE,
                             "add_particle: configure first, and before start");
    if (p->n == p->cap)
        return dem_set_error(w->err, DEM_ERR_INVALID,
                             "add_particle: capacity of %zu particles reached", p->cap);
    size_t i = p->n;
    if (!(q->radius > 0) || !(q->mass > 0) || !isfinite(q->radius) || !isfinite(q->mass))
        return dem_set_error(w->err, DEM_ERR_INVALID,
                             "particle %zu: radius and mass must be > 0, got r = %g cm, "
                             "m = %g g",
                             i, q->radius, q->mass);
    if (q->material < 0 || (size_t)q->material >= w->cfg.n_materials)
        return dem_set_error(w->err, DEM_ERR_INVALID,
                             "particle %zu: material %d does not exist (%zu defined)", i,
                             q->material, w->cfg.n_materials);
    if (!(w->cfg.materials[q->material].k_n > 0))
        return dem_set_error(w->err, DEM_ERR_INVALID,
                             "particle %zu: its material %d needs k_n > 0 [g s^-2]", i,
                             q->material);
    for (int k = 0; k < 3; k++)
        if (!isfinite(q->x[k]) || !isfinite(q->v[k]) || !isfinite(q->w[k]))
            return dem_set_error(w->err, DEM_ERR_INVALID,
                                 "particle %zu: position, velocity and spin must be finite", i);
    for (int k = 0; k < 3; k++) {
        p->x[i][k] = q->x[k];
        p->v[i][k] = q->v[k];
        p->w[i][k] = q->w[k];
    }
    p->x[i][3] = q->radius;
    p->m[i] = q->mass;
    p->inv_m[i] = 1.0 / q->mass;
    p->inv_i[i] = 1.0 / (0.4 * q->mass * q->radius * q->radius);
    p->id[i] = i;
    p->tags[i] = q->tags;
    p->layer[i] = q->layer;
    p->material[i] = q->material;
    p->n++;
    return DEM_OK;
}

/* The material of the contacts of particle material a with particle material b < n_materials,
 * or with wall b - n_materials (material.c's one mixing rule). */
static struct dem_material pair_material(const struct dem_world *w, size_t a, size_t b)
{
    const struct dem_material *m = w->cfg.materials;
    if (b < w->cfg.n_materials)
        return dem_material_mix(&m[a], &m[b]);
    return dem_material_wall_mix(&m[a], &m[w->cfg.walls[b - w->cfg.n_materials].material]);
}

/* The largest stable dt of the world's stiffest, lightest pair (see the file comment). */
static double stability_bound(const struct dem_world *w, double *k_out, double *mu_out)
{
    const struct dem_particles *p = &w->p;
    double m_min = INFINITY;
    bool used[DEM_MAX_MATERIALS] = {false};
    for (size_t i = 0; i < p->n; i++) {
        m_min = fmin(m_min, p->m[i]);
        used[p->material[i]] = true;
    }
    double bound = INFINITY;
    for (size_t a = 0; a < w->cfg.n_materials; a++) {
        if (!used[a])
            continue;
        for (size_t b = 0; b < w->cfg.n_materials + w->cfg.n_walls; b++) {
            const struct dem_pair_params *pr;
            double mu;
            if (b < w->cfg.n_materials) {
                if (!used[b] || p->n < 2)
                    continue;
                pr = &w->pp[a][b];
                mu = 0.5 * m_min;
            } else {
                pr = &w->pw[a][b - w->cfg.n_materials];
                mu = m_min;
            }
            const double eps = pair_material(w, a, b).eps_n;
            double k = fmax(pr->k_n, 3.5 * pr->k_t);
            double hb = dem_stability_bound(pr->k_n, pr->k_t, mu, eps);
            if (hb < bound) {
                bound = hb;
                *k_out = k;
                *mu_out = mu;
            }
        }
    }
    return bound;
}

enum dem_status dem_world_prepare(struct dem_world *w)
{
    struct dem_particles *p = &w->p;
    for (size_t a = 0; a < w->cfg.n_materials; a++) {
        for (size_t b = 0; b < w->cfg.n_materials + w->cfg.n_walls; b++) {
            const struct dem_material m = pair_material(w, a, b);
            dem_pair_params_of(&m, b < w->cfg.n_materials ? &w->pp[a][b]
                                                          : &w->pw[a][b - w->cfg.n_materials]);
        }
    }
    double k = 0, mu = 0, bound = stability_bound(w, &k, &mu);
    if (w->cfg.dt > bound)
        return dem_set_error(w->err, DEM_ERR_INVALID,
                             "dt = %.6g s is above the stability bound %.6g s of the stiffest, "
                             "lightest pair (k = %.6g g s^-2, reduced mass %.6g g)",
                             w->cfg.dt, bound, k, mu);
    double r_min = INFINITY;
    for (size_t i = 0; i < p->n; i++)
        r_min = fmin(r_min, p->x[i][3]);
    w->skin = w->cfg.skin > 0 ? w->cfg.skin : (p->n ? 0.1 * r_min : 0.01);
    w->fatal = w->cfg.overlap_fatal > 0 ? w->cfg.overlap_fatal : 0.5;
    size_t nw = w->cfg.n_walls ? w->cfg.n_walls : 1;
    free(w->wall_hist);
    w->wall_hist = calloc(nw * p->cap, sizeof *w->wall_hist);
    if (!w->wall_hist)
        return dem_set_error(w->err, DEM_ERR_NOMEM, "start: out of memory");
    for (size_t i = 0; i < nw * p->cap; i++)
        w->wall_hist[i].stamp = INT64_MIN;
    return DEM_OK;
}

enum dem_status dem_world_start(struct dem_world *w, double time)
{
    if (!w->configured || w->started)
        return dem_set_error(w->err, DEM_ERR_STATE, "start: configure first, start once");
    if (!isfinite(time))
        return dem_set_error(w->err, DEM_ERR_INVALID, "start: time must be finite");
    struct dem_particles *p = &w->p;
    enum dem_status s = dem_world_prepare(w);
    if (s)
        return s;
    s = dem_gravity_state_init(&w->grav, &w->cfg.gravity, time);
    if (s)
        return dem_set_error(w->err, s, "start: out of memory");
    w->time = time;
    w->step = 0;
    s = dem_pairlist_rebuild(w);
    if (s)
        return s;
    w->n_rebuilds = 0;
    dem_world_advance_fields(w);
    memcpy(p->vp, p->v, p->n * sizeof p->v[0]);
    memcpy(p->wp, p->w, p->n * sizeof p->w[0]);
    w->first_eval = true;
    s = dem_world_evaluate(w);
    w->first_eval = false;
    if (s)
        return s;
    w->started = true;
    return DEM_OK;
}

enum dem_status dem_world_reset_time(struct dem_world *w, double time)
{
    if (!w->started)
        return dem_set_error(w->err, DEM_ERR_STATE, "reset_time: the world has not started");
    w->time = time;
    enum dem_status s = dem_gravity_state_init(&w->grav, &w->cfg.gravity, time);
    if (s)
        return dem_set_error(w->err, s, "reset_time: out of memory");
    dem_world_advance_fields(w);
    return DEM_OK;
}

enum dem_status dem_world_set_gravity(struct dem_world *w, const struct dem_gravity *g)
{
    enum dem_status s = dem_gravity_validate(g, w->err);
    if (s)
        return s;
    w->cfg.gravity = *g;
    if (!w->started)
        return DEM_OK;
    s = dem_gravity_state_init(&w->grav, g, w->time);
    if (s)
        return dem_set_error(w->err, s, "set_gravity: out of memory");
    return DEM_OK;
}

enum dem_status dem_world_set_wall_motion(struct dem_world *w, size_t i, const struct dem_motion *m)
{
    if (i >= w->cfg.n_walls)
        return dem_set_error(w->err, DEM_ERR_INVALID, "set_wall_motion: no wall %zu", i);
    struct dem_wall wl = w->cfg.walls[i];
    wl.motion = *m;
    enum dem_status s = dem_wall_validate(&wl, i, w->cfg.n_materials, w->err);
    if (s)
        return s;
    w->cfg.walls[i].motion = *m;
    return DEM_OK;
}

struct dem_particles_view dem_world_particles(const struct dem_world *w)
{
    const struct dem_particles *p = &w->p;
    return (struct dem_particles_view){
        .n = p->n,
        .x = (const double(*)[4])p->x,
        .v = (const double(*)[4])p->v,
        .w = (const double(*)[4])p->w,
        .mass = p->m,
        .id = p->id,
        .tags = p->tags,
        .layer = p->layer,
        .material = p->material,
    };
}

double dem_world_time(const struct dem_world *w)
{
    return w->time;
}

uint64_t dem_world_step_count(const struct dem_world *w)
{
    return w->step;
}

double dem_world_dt(const struct dem_world *w)
{
    return w->cfg.dt;
}

const struct dem_config *dem_world_config(const struct dem_world *w)
{
    return &w->cfg;
}

void dem_world_gravity(const struct dem_world *w, double g[3])
{
    memcpy(g, w->g_now, 3 * sizeof(double));
}

void dem_world_wall_state(const struct dem_world *w, size_t i, double offset[3], double vel[3])
{
    if (i >= w->cfg.n_walls) {
        memset(offset, 0, 3 * sizeof(double));
        memset(vel, 0, 3 * sizeof(double));
        return;
    }
    memcpy(offset, w->wall_off[i], 3 * sizeof(double));
    memcpy(vel, w->wall_vel[i], 3 * sizeof(double));
}

void dem_world_diagnostics(const struct dem_world *w, struct dem_diagnostics *d)
{
    const struct dem_particles *p = &w->p;
    memset(d, 0, sizeof *d);
    for (size_t i = 0; i < p->n; i++) {
        double v2 = 0, w2 = 0;
        for (int k = 0; k < 3; k++) {
            v2 += p->v[i][k] * p->v[i][k];
            w2 += p->w[i][k] * p->w[i][k];
            d->momentum[k] += p->m[i] * p->v[i][k];
        }
        d->kinetic_energy += 0.5 * p->m[i] * v2 + 0.5 * w2 / p->inv_i[i];
    }
    d->elastic_energy = dem_contacts_elastic_energy(w);
    d->max_overlap_ratio = w->max_overlap;
    d->n_contacts = w->n_contacts;
    d->n_wall_contacts = w->n_wall_contacts;
    d->n_pairs = w->pairs.n;
    d->n_rebuilds = w->n_rebuilds;
    memcpy(d->wall_force, w->wall_force, sizeof d->wall_force);
}
