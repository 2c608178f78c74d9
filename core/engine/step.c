/* SPDX-License-Identifier: MIT
 * The step, for one thread and for a team: one list of phases (`step`), run by every thread of
 * a team on its domain (domain.c: its copy of a slab of the bed), or by one thread on the team
 * of one, the world's own rows. Threads change who runs a phase, never which phases exist
 * (../shared/STYLE.md "The step"; REBOUND's reb_simulation_step is the model).
 *
 * Integration is the kick-drift-kick leapfrog of S12 eq. 1 for translation and rotation:
 *   v += (h/2) a(t);  x += h v;  [forces at t + h];  v += (h/2) a(t + h)
 * with a = F/m + g and dw/dt = torque / I, I = 0.4 m r^2 (solid sphere). The damping terms are
 * evaluated with S12's predicted velocities v_pred = v(t) + h a(t) (PKDGRAV vPred, wPred),
 * i.e. the half-step velocity plus another half kick with the previous acceleration, so that
 * velocities are consistent with positions to second order.
 *
 * The phases, in the order of the algorithm:
 *   kick + drift      v += (h/2) a, x += h v, v_pred = v + (h/2) a: the first step of a call;
 *                     later steps have it fused into the previous step's walls + kick pass,
 *                     which does the same arithmetic
 *   clock             the time, the walls and gravity to t + h
 *   rebuild | ghosts  the neighbour list rebuilt when two particles may have closed the skin
 *                     (the copies written back and cut again); else the ghosts' rows copied
 *   pairs             particle-particle contacts into f and t in list order (contact_law.h)
 *   fields            the walls and gravity at t + h for the kernels
 *   walls + kick      particle-wall contacts (the same law, the wall's mass and radius
 *                     infinite), v += (h/2) a(t + h), fused with the next step's kick + drift
 *   export            the rows other threads hold as ghosts
 *   check             non-finite values, overlap over the fatal limit -> DEM_ERR_UNSTABLE; the
 *                     team of one also combines the diagnostics (last step of a call, a stop)
 * Stale contact histories need no sweep: a history whose stamp is not the previous
 * evaluation's is a new contact (contact.c). Profiling hooks sit between phases (`hook`).
 *
 * One thread runs no OpenMP construct (its barriers are skipped, its master is thread 0), so a
 * caller's parallel region may hold one world per thread. A team (team.c: how many) takes all
 * but the last step of a call; the last is the team of one's, so the diagnostics of the last
 * evaluation (contacts, wall forces, largest overlap) are summed over the world's blocks in
 * their order, as always. The same bits on any thread count (domain.c says why).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "domain.h"

#ifdef _OPENMP
#include <omp.h>
#define DEM_OMP(x) _Pragma(#x)
#else
#define DEM_OMP(x)
#endif

/* Who takes the steps: nt domains (one per thread, or the alias of the team of one), their
 * summaries (two sets of nt, by stamp parity) and whether each thread evaluates the fields at
 * its own clock (a team under a gravity without jolts) or reads the master's. */
struct team {
    struct dem_domain *d;
    struct dom_sum *sum;
    int nt, local;
};

static void team_barrier(const struct team *T)
{
    if (T->nt > 1) {
        DEM_OMP(omp barrier)
    }
}

/* The accounts of the profile (struct dem_team_prof, in its order). */
enum phase { PH_PAIRS, PH_GHOSTS, PH_PARTS, PH_FIELDS, PH_REBUILD, PH_WAIT_PAIRS, PH_WAIT_PARTS };

/* The profiling hook between two phases: the seconds since the last hook to account ph (the
 * balance's busy time of a team: pairs and particles; the world's profile row t when
 * profiled, dem_team_profile). Reads the clock only then; never changes a result. */
static void hook(const struct dem_world *w, struct dem_domain *d, int t, enum phase ph)
{
    if (!d->timed)
        return;
    const double now = dem_team_prof_clock(), s = now - d->clock;
    d->clock = now;
    if (ph == PH_PAIRS || ph == PH_PARTS)
        d->busy += s;
    if (w->prof && t < DEM_TEAM_PROF_MAX) {
        struct dem_team_prof *pf = &w->prof[t];
        double *acc[] = {&pf->pairs,   &pf->ghosts,     &pf->parts,     &pf->fields,
                         &pf->rebuild, &pf->wait_pairs, &pf->wait_parts};
        *acc[ph] += s;
    }
}

static size_t pair_blocks(const struct dem_domain *d)
{
    return (d->np + DEM_PAIR_BLOCK - 1) / DEM_PAIR_BLOCK;
}

/* Half kick, drift and predicted velocities of the domain's particles; the box of their
 * displacements since the last rebuild into its summary. */
static void phase_kick_drift(struct dem_world *w, struct dem_domain *d, struct dom_sum *s)
{
    dem_dom_box_empty(s->box);
    for (size_t i0 = 0, b = 0; i0 < d->n_own; i0 += DEM_PART_BLOCK, b++) {
        size_t i1 = i0 + DEM_PART_BLOCK < d->n_own ? i0 + DEM_PART_BLOCK : d->n_own;
        w->kern->drift(&d->a, i0, i1, d->dbox[b]);
        dem_dom_box_grow(s->box, d->dbox[b]);
    }
}

/* Rebuild when two particles may have closed the skin: |dx_i - dx_j| <= 2 max_k |dx_k - c| for
 * any common shift c; with c the centre of the box enclosing all the displacements that is at
 * most the box's diagonal. A bed moving as one (in flight, with the shaking container) needs no
 * rebuild. The box is the union of the threads' of the last evaluation, so every thread and
 * every thread count takes the same decision. */
static int needs_rebuild(const struct dem_world *w, const struct dom_sum *s, int nt)
{
    double box[6];
    dem_dom_box_empty(box);
    for (int t = 0; t < nt; t++)
        dem_dom_box_grow(box, s[t].box);
    double dmax2 = 0;
    for (int k = 0; k < 3; k++)
        dmax2 += w->index.nb_parts ? 0.25 * (box[3 + k] - box[k]) * (box[3 + k] - box[k]) : 0;
    return dmax2 > 0.25 * w->skin * w->skin;
}

/* The clock to t + h: the thread's own; the master's also the world's, with its walls and
 * gravity (the jolt sequence advances), which the others read only after a barrier. */
static void phase_clock(struct dem_world *w, struct dem_domain *d, int t)
{
    d->time += w->cfg.dt; /* the world's clock, the same sum */
    if (t == 0) {
        w->step++;
        w->time += w->cfg.dt;
        dem_world_advance_fields(w);
    }
}

/* The neighbour list rebuilt: the copies written back, the world's list (the master's parts
 * and the team's cell scan side by side, neighbor.c), the kernels' arguments, the slabs cut
 * again and the copies built again (the team of one: the alias pointed at the new list).
 * Returns 1 if the master stopped with *st. */
static int phase_rebuild(struct dem_world *w, const struct team *T, int t, enum dem_status *st)
{
    struct dem_domain *d = &T->d[t];
    if (!d->alias)
        dem_domain_write_back(w, t);
    team_barrier(T);
    if (t == 0)
        *st = dem_pairlist_search_begin(w, T->nt);
    team_barrier(T);
    if (*st)
        return 1;
    dem_pairlist_search_slab(w, t);
    team_barrier(T);
    if (t == 0) {
        *st = dem_pairlist_search_end(w);
        if (!*st)
            *st = dem_forces_prepare(w, w->args, 1);
        if (!*st && !d->alias && !(*st = dem_domains_reserve(w, T->nt)))
            dem_domains_split(w, T->nt);
    }
    team_barrier(T);
    if (*st)
        return 1;
    if (d->alias) {
        dem_domain_alias(w, d);
        return 0;
    }
    dem_domain_build(w, t);
    team_barrier(T); /* every copy's ghosts known */
    dem_domain_exports(w->dom, t, T->nt);
    return 0;
}

/* The ghosts' moving rows from their owners' export rows of the evaluation stamp (the team of
 * one has none). */
static void phase_ghosts(struct dem_world *w, const struct dem_domain *d, int t, int64_t stamp)
{
    if (!d->alias)
        dem_domain_import(w->dom, t, stamp);
}

/* The domain's pairs of the evaluation stamp into its rows' f and t in list order, one result
 * per block of DEM_PAIR_BLOCK pairs; the largest overlap into its summary (reset here). */
static void phase_pairs(struct dem_world *w, struct dem_domain *d, int64_t stamp, struct dom_sum *s)
{
    *s = (struct dom_sum){.max_overlap = 0, .max_wall = -1};
    for (size_t k0 = 0, b = 0; k0 < d->np; k0 += DEM_PAIR_BLOCK, b++) {
        size_t k1 = k0 + DEM_PAIR_BLOCK < d->np ? k0 + DEM_PAIR_BLOCK : d->np;
        w->kern->pairs(&d->a, k0, k1, stamp, &d->pres[b]);
        dem_dom_sum_result(s, d, &d->pres[b]);
    }
}

/* Gravity and the walls at t + h for the domain's kernels: its own under a gravity without
 * jolts in a team, else the master's (after a barrier: it draws the jolts). */
static void phase_fields(struct dem_world *w, const struct team *T, struct dem_domain *d)
{
    if (!T->local)
        team_barrier(T);
    dem_domain_fields(w, d, T->local, d->time);
}

/* The domain's particles: the walls in order, the second half kick and (fuse) the next step's
 * first half kick and drift, whose displacement box goes into its summary. */
static void phase_walls_kick(struct dem_world *w, struct dem_domain *d, int64_t stamp, int fuse,
                             struct dom_sum *s)
{
    dem_dom_box_empty(s->box);
    for (size_t i0 = 0, b = 0; i0 < d->n_own; i0 += DEM_PART_BLOCK, b++) {
        size_t i1 = i0 + DEM_PART_BLOCK < d->n_own ? i0 + DEM_PART_BLOCK : d->n_own;
        w->kern->particles(&d->a, i0, i1, stamp, fuse, &d->qres[b], d->dbox[b]);
        dem_dom_sum_result(s, d, &d->qres[b]);
        if (fuse)
            dem_dom_box_grow(s->box, d->dbox[b]);
    }
}

/* The domain's rows the others hold as ghosts, as they are after the drift to stamp + 1. */
static void phase_export(struct dem_domain *d, int64_t stamp, int fuse)
{
    if (fuse && !d->alias)
        dem_domain_export(d, stamp);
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

/* The stop's message: particle bad non-finite (SIZE_MAX: none), else the largest overlap. */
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

/* The stability scan over the threads' summaries of this step (alike in every thread): a
 * non-finite value or an overlap over the fatal limit anywhere stops the steps (*stopped).
 * The team of one also combines its blocks' diagnostics in block order (contact.c) at the
 * last step of the call or the stop, and names the stop's particle(s) in *st. Returns 1 to
 * stop. */
static int phase_check(struct dem_world *w, const struct team *T, const struct dom_sum *cur,
                       int last, enum dem_status *st, int *stopped)
{
    int bad = 0;
    double mo = 0;
    for (int u = 0; u < T->nt; u++) {
        bad |= cur[u].bad;
        mo = cur[u].max_overlap > mo ? cur[u].max_overlap : mo;
    }
    const int stop = bad || mo > w->fatal;
    if (T->d->alias && (stop || last)) {
        dem_forces_combine(w, T->d->pres, pair_blocks(T->d));
        if (stop)
            *st = unstable(w, bad ? first_bad(w) : SIZE_MAX);
    }
    if (stop)
        *stopped = 1;
    return stop;
}

/* Step k (0-based) of a call of m steps after step step0, as thread t of the team takes it.
 * The team meets at one barrier a step, after the particles (the ghosts have moved; the
 * summaries are complete), at a second, after the pairs, under a jolt sequence (the master's
 * gravity), and in a rebuild. Returns 1 when the steps must stop (*st or *stopped set). */
static int step(struct dem_world *w, const struct team *T, int t, uint64_t k, uint64_t m,
                uint64_t step0, enum dem_status *st, int *stopped)
{
    struct dem_domain *d = &T->d[t];
    const int64_t stamp = (int64_t)(step0 + k + 1);
    struct dom_sum *prev = T->sum + (size_t)((stamp - 1) & 1) * (size_t)T->nt,
                   *cur = T->sum + (size_t)(stamp & 1) * (size_t)T->nt;
    const int fuse = k + 1 < m;
    if (k == 0) {
        phase_kick_drift(w, d, &prev[t]);
        phase_export(d, stamp - 1, 1);
        team_barrier(T);
        hook(w, d, t, PH_PARTS);
    }
    const int rebuild = needs_rebuild(w, prev, T->nt);
    phase_clock(w, d, t);
    hook(w, d, t, PH_FIELDS);
    if (rebuild) {
        if (phase_rebuild(w, T, t, st))
            return 1;
        hook(w, d, t, PH_REBUILD);
    } else {
        phase_ghosts(w, d, t, stamp - 1);
        hook(w, d, t, PH_GHOSTS);
    }
    phase_pairs(w, d, stamp, &cur[t]);
    hook(w, d, t, PH_PAIRS);
    phase_fields(w, T, d);
    hook(w, d, t, PH_WAIT_PAIRS);
    phase_walls_kick(w, d, stamp, fuse, &cur[t]);
    hook(w, d, t, PH_PARTS);
    phase_export(d, stamp, fuse);
    hook(w, d, t, PH_GHOSTS);
    team_barrier(T); /* every particle moved */
    hook(w, d, t, PH_WAIT_PARTS);
    return phase_check(w, T, cur, !fuse, st, stopped);
}

/* Thread t's m steps (the last unfused) from the world's step step0 and time t0. */
static void run_steps(struct dem_world *w, const struct team *T, int t, uint64_t m, uint64_t step0,
                      double t0, enum dem_status *st, int *stopped)
{
    struct dem_domain *d = &T->d[t];
    d->time = t0;
    d->timed = T->nt > 1 || w->prof;
    d->clock = d->timed ? dem_team_prof_clock() : 0;
    uint64_t k = 0;
    while (k < m && !step(w, T, t, k, m, step0, st, stopped))
        k++;
    if (w->prof && t < DEM_TEAM_PROF_MAX)
        w->prof[t].steps += (double)(k < m ? k + 1 : m);
}

/* m steps by a team of nt threads, each on its copy of a slab (domain.c), then the copies
 * written back. A stop names the largest overlap over the slabs. */
static enum dem_status team_advance(struct dem_world *w, uint64_t m, int nt)
{
    enum dem_status st = dem_domains_reserve(w, nt);
    if (st)
        return st;
    struct dem_domains *D = w->dom;
    const uint64_t step0 = w->step;
    const double t0 = w->time;
    const int local =
        w->cfg.gravity.kind == DEM_GRAVITY_CONSTANT || w->cfg.gravity.kind == DEM_GRAVITY_SCHEDULE;
    int team_size = nt, stopped = 0;
    DEM_OMP(omp parallel num_threads(nt))
    {
        int t = 0, team = 1;
#ifdef _OPENMP
        t = omp_get_thread_num();
        team = omp_get_num_threads(); /* fewer than asked inside another region */
#endif
        const struct team T = {D->d, D->sum, team, local};
        if (t == 0) {
            team_size = team;
            dem_domains_split(w, team);
        }
        team_barrier(&T);
        dem_domain_build(w, t);
        team_barrier(&T);
        dem_domain_exports(D, t, team);
        run_steps(w, &T, t, m, step0, t0, &st, &stopped);
        if (!st)
            dem_domain_write_back(w, t);
    }
    if (st || !stopped)
        return st;
    const struct dom_sum *s = D->sum + (size_t)(w->step & 1) * (size_t)team_size;
    return unstable(w, dem_domains_stop_report(w, s, team_size) ? first_bad(w) : SIZE_MAX);
}

/* The team of one (*d), pointed at the world's rows with the kernels' arguments up to date
 * (made on the first call, e.g. after dem_world_load_state). */
static enum dem_status one_slab(struct dem_world *w, int kick, struct dem_domain **d)
{
    struct dem_domains *D = dem_domains_get(w);
    if (!D || (!w->args && !(w->args = calloc(1, sizeof *w->args))))
        return dem_set_error(w->err, DEM_ERR_NOMEM, "step: out of memory");
    enum dem_status st = dem_forces_prepare(w, w->args, kick);
    if (st)
        return st;
    w->args->scatter = 1;
    dem_domain_alias(w, &D->one);
    *d = &D->one;
    return DEM_OK;
}

enum dem_status dem_world_evaluate(struct dem_world *w)
{
    struct dem_domain *d = NULL;
    enum dem_status st = one_slab(w, 0, &d);
    if (st)
        return st;
    memset(w->p.f, 0, w->p.n * sizeof w->p.f[0]);
    memset(w->p.t, 0, w->p.n * sizeof w->p.t[0]);
    const int64_t stamp = (int64_t)w->step;
    struct dom_sum s;
    phase_pairs(w, d, stamp, &s);
    phase_walls_kick(w, d, stamp, 0, &s);
    dem_forces_combine(w, d->pres, pair_blocks(d));
    return DEM_OK;
}

enum dem_status dem_world_step(struct dem_world *w)
{
    return dem_world_advance(w, 1);
}

/* One thread: the steps on the team of one. A team (dem_team_size): the first n - 1 steps on
 * the threads' slabs, the last one on the team of one. The same bits either way. A step that
 * stops with DEM_ERR_UNSTABLE may leave the state part-way into the next step. */
enum dem_status dem_world_advance(struct dem_world *w, uint64_t n_steps)
{
    if (!w->started)
        return dem_set_error(w->err, DEM_ERR_STATE, "step: the world has not started");
    struct dem_domain *d = NULL;
    enum dem_status st = one_slab(w, 1, &d);
    const int nt = n_steps > 1 ? dem_team_size(w) : 1;
    if (!st && nt > 1 && !(st = team_advance(w, n_steps - 1, nt))) {
        n_steps = 1;
        st = one_slab(w, 1, &d); /* the world's rows and fields as the team left them */
    }
    if (st)
        return st;
    const struct team T = {d, w->dom->one_sum, 1, 0};
    int stopped = 0;
    run_steps(w, &T, 0, n_steps, w->step, w->time, &st, &stopped);
    return st;
}
