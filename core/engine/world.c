/* SPDX-License-Identifier: MIT
 * The world: particles, walls, gravity, materials and contact history, and the step.
 *
 * Integration is the kick-drift-kick leapfrog of S12 eq. 1 for translation and rotation:
 *   v += (h/2) a(t);  x += h v;  [forces at t + h];  v += (h/2) a(t + h)
 * with a = F/m + g and dw/dt = torque / I, I = 0.4 m r^2 (solid sphere). The damping terms are
 * evaluated with S12's predicted velocities v_pred = v(t) + h a(t) (PKDGRAV vPred, wPred),
 * i.e. the half-step velocity plus another half kick with the previous acceleration, so that
 * velocities are consistent with positions to second order.
 *
 * The step (step_body), phase by phase:
 *   kick + drift       v += (h/2) a, x += h v, v_pred = v + (h/2) a     (phase_kick_drift)
 *   walls and gravity  the clock, wall offsets and velocities, g at t + h
 *   rebuild if needed  the neighbour list, when two particles may have closed the skin
 *   pair forces        particle-particle contacts into f and t          (contact_law.h)
 *   walls + kick       particle-wall contacts (the same law, the wall's mass and radius
 *                      infinite), v += (h/2) a(t + h); fused with the next step's kick + drift
 *   stability scan     non-finite values, overlap over the fatal limit -> DEM_ERR_UNSTABLE
 * Stale contact histories need no sweep: a history whose stamp is not the previous
 * evaluation's is a new contact (contact.c). Threads: team.c.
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
            double eps;
            if (b < w->cfg.n_materials) {
                if (!used[b] || p->n < 2)
                    continue;
                pr = &w->pp[a][b];
                mu = 0.5 * m_min;
                eps = 0.5 * (w->cfg.materials[a].eps_n + w->cfg.materials[b].eps_n);
            } else {
                size_t wi = b - w->cfg.n_materials;
                pr = &w->pw[a][wi];
                mu = m_min;
                eps = w->cfg.materials[w->cfg.walls[wi].material].eps_n;
            }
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

/* One force evaluation at the current positions (no kick): used by dem_world_start. */
static enum dem_status evaluate_forces(struct dem_world *w)
{
    if (!w->args && !(w->args = calloc(1, sizeof *w->args)))
        return dem_set_error(w->err, DEM_ERR_NOMEM, "start: out of memory");
    enum dem_status s = dem_forces_prepare(w, w->args, 0);
    if (s)
        return s;
    memset(w->p.f, 0, w->p.n * sizeof w->p.f[0]);
    memset(w->p.t, 0, w->p.n * sizeof w->p.t[0]);
    w->args->scatter = 1;
    const int64_t stamp = (int64_t)w->step;
    dem_forces_pair_range(w, w->args, 0, w->p.n, 0, stamp);
    for (size_t b = 0; b < w->index.nb_parts; b++)
        dem_forces_particle_block(w, w->args, b, stamp, 0);
    dem_forces_combine(w, dem_pair_chunks(w, 1), stamp);
    return DEM_OK;
}

enum dem_status dem_world_prepare(struct dem_world *w)
{
    struct dem_particles *p = &w->p;
    for (size_t a = 0; a < w->cfg.n_materials; a++) {
        for (size_t b = 0; b < w->cfg.n_materials; b++)
            dem_pair_params_mix(&w->cfg.materials[a], &w->cfg.materials[b], &w->pp[a][b]);
        for (size_t wi = 0; wi < w->cfg.n_walls; wi++)
            dem_pair_params_wall(&w->cfg.materials[a], &w->cfg.materials[w->cfg.walls[wi].material],
                                 &w->pw[a][wi]);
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
    s = evaluate_forces(w);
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

static enum dem_status unstable(struct dem_world *w, size_t bad)
{
    if (bad != SIZE_MAX)
        return dem_set_error(w->err, DEM_ERR_UNSTABLE,
                             "step %llu (t = %.9g s): particle %zu has a non-finite position, "
                             "velocity or spin",
                             (unsigned long long)w->step, w->time, bad);
    if (w->max_overlap_wall >= 0)
        return dem_set_error(w->err, DEM_ERR_UNSTABLE,
                             "step %llu (t = %.9g s): particle %u overlaps wall %d by %.4g "
                             "of its radius (fatal limit %.4g)",
                             (unsigned long long)w->step, w->time, w->max_overlap_i,
                             w->max_overlap_wall, w->max_overlap, w->fatal);
    return dem_set_error(w->err, DEM_ERR_UNSTABLE,
                         "step %llu (t = %.9g s): particles %u and %u overlap by %.4g of "
                         "the smaller radius (fatal limit %.4g)",
                         (unsigned long long)w->step, w->time, w->max_overlap_i, w->max_overlap_j,
                         w->max_overlap, w->fatal);
}

/* The first non-finite particle (the kick's probe only says that there is one). */
static size_t first_bad(const struct dem_world *w)
{
    const struct dem_particles *p = &w->p;
    for (size_t i = 0; i < p->n; i++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(p->x[i][k]) || !isfinite(p->v[i][k]) || !isfinite(p->w[i][k]))
                return i;
    return 0;
}

/* Rebuild when two particles may have closed the skin: |dx_i - dx_j| <= 2 max_k |dx_k - c| for
 * any common shift c; with c the centre of the box enclosing all the displacements that is at
 * most the box's diagonal. A bed moving as one (in flight, with the shaking container) needs no
 * rebuild. The box is the summary's of the evaluation before stamp (domain.c takes the same
 * decision from its threads' boxes). */
static int needs_rebuild(struct dem_world *w, int64_t stamp)
{
    const struct dem_thread_sum *ts = dem_thread_sums(w, stamp - 1);
    double dmax2 = 0;
    for (int k = 0; k < 3; k++)
        dmax2 += w->index.nb_parts ? 0.25 * (ts->box[3 + k] - ts->box[k]) * (ts->box[3 + k] - ts->box[k])
                                   : 0;
    return dmax2 > 0.25 * w->skin * w->skin;
}

/* The profile (w->prof, team.c): the seconds since *t added to *acc, *t moved to now. */
static void prof_lap(struct dem_team_prof *pf, double *acc, double *t)
{
    if (!pf)
        return;
    double now = dem_team_prof_clock();
    *acc += now - *t;
    *t = now;
}

/* The phases of a step on one thread (a team's step is domain.c's), in the order of the
 * algorithm (the file comment; ../shared/STYLE.md "The step"). Step k (0-based) of a call of n
 * steps after step step0; returns nonzero when the steps must stop (*st set).
 * Half kick, drift and predicted velocities of all particles and the box of their
 * displacements since the last rebuild: only the first step of a call runs it, later steps'
 * are fused into the previous step's pass over the particles, which does the same arithmetic. */
static void phase_kick_drift(struct dem_world *w, const struct dem_kernel_args *a, int64_t stamp)
{
    for (size_t b = 0; b < w->index.nb_parts; b++)
        dem_forces_drift_block(w, a, b);
    dem_forces_summarize(w, 0, w->index.nb_parts, 0, 0, 0, stamp, 0);
}

/* The clock, the walls and gravity to t + h; the neighbour list rebuilt if asked, then the
 * kernels' arguments in full (the pair list changed), else only gravity and the walls. */
static enum dem_status phase_fields_and_list(struct dem_world *w, struct dem_kernel_args *a,
                                             int rebuild)
{
    w->step++;
    w->time += w->cfg.dt;
    dem_world_advance_fields(w);
    if (!rebuild) {
        dem_forces_fields(w, a);
        return DEM_OK;
    }
    enum dem_status st = dem_pairlist_rebuild(w);
    return st ? st : dem_forces_prepare(w, a, 1);
}

/* The pairs into f and t; the walls in order, the second half kick and, unless this is the
 * last step of the call (fuse 0), the next step's first half kick and drift; the summary
 * (largest overlap, non-finite flag, displacement box). Then the stability scan: a non-finite
 * particle or an overlap over the fatal limit stops the steps with DEM_ERR_UNSTABLE naming the
 * particle(s); the block results are combined in full (diagnostics) at the last step or the
 * stop. Returns nonzero to stop. */
static int phase_forces(struct dem_world *w, struct dem_kernel_args *a, int64_t stamp, int last,
                        struct dem_team_prof *pf, double *tp, enum dem_status *st)
{
    dem_forces_pair_range(w, a, 0, w->p.n, 0, stamp);
    prof_lap(pf, pf ? &pf->pairs : NULL, tp);
    for (size_t b = 0; b < w->index.nb_parts; b++)
        dem_forces_particle_block(w, a, b, stamp, !last);
    dem_forces_summarize(w, 0, w->index.nb_parts, 0, w->p.n, 0, stamp, 1);
    prof_lap(pf, pf ? &pf->parts : NULL, tp);
    const struct dem_thread_sum *ts = dem_thread_sums(w, stamp);
    int stop = ts->bad || ts->max_overlap > w->fatal;
    if (stop || last) {
        dem_forces_combine(w, dem_pair_chunks(w, 1), stamp);
        if (stop)
            *st = unstable(w, ts->bad ? first_bad(w) : SIZE_MAX);
    }
    return stop;
}

static int step_body(struct dem_world *w, struct dem_kernel_args *a, uint64_t k, uint64_t n,
                     uint64_t step0, enum dem_status *st)
{
    const int64_t stamp = (int64_t)(step0 + k + 1);
    struct dem_team_prof *pf = w->prof;
    double tp = pf ? dem_team_prof_clock() : 0;
    if (k == 0) {
        phase_kick_drift(w, a, stamp - 1);
        prof_lap(pf, pf ? &pf->parts : NULL, &tp);
    }
    if ((*st = phase_fields_and_list(w, a, needs_rebuild(w, stamp))))
        return 1;
    prof_lap(pf, pf ? &pf->fields : NULL, &tp);
    const int stop = phase_forces(w, a, stamp, k + 1 == n, pf, &tp, st);
    if (pf)
        pf->steps += 1;
    return stop;
}

enum dem_status dem_world_step(struct dem_world *w)
{
    return dem_world_advance(w, 1);
}

/* One thread: the steps here, one after the other (no OpenMP construct, so a caller's parallel
 * region may hold one world per thread). A team (dem_team_size): the first n - 1 steps on the
 * threads' slabs (domain.c), the last one here. The same bits either way. A step that stops
 * with DEM_ERR_UNSTABLE may leave the state part-way into the next step. */
enum dem_status dem_world_advance(struct dem_world *w, uint64_t n_steps)
{
    if (!w->started)
        return dem_set_error(w->err, DEM_ERR_STATE, "step: the world has not started");
    if (!w->args && !(w->args = calloc(1, sizeof *w->args))) /* e.g. after dem_world_load_state */
        return dem_set_error(w->err, DEM_ERR_NOMEM, "step: out of memory");
    enum dem_status st = dem_forces_prepare(w, w->args, 1);
    if (st)
        return st;
    const int nt = n_steps > 1 ? dem_team_size(w) : 1;
    if (nt > 1) {
        int stopped = 0, bad = 0;
        st = dem_domains_advance(w, n_steps - 1, nt, &stopped, &bad);
        if (st)
            return st;
        if (stopped)
            return unstable(w, bad ? first_bad(w) : SIZE_MAX);
        return dem_world_advance(w, 1);
    }
    struct dem_kernel_args *a = w->args;
    a->scatter = 1;
    const uint64_t step0 = w->step;
    for (uint64_t k = 0; k < n_steps; k++)
        if (step_body(w, a, k, n_steps, step0, &st))
            break;
    return st;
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
