/* SPDX-License-Identifier: MIT
 * Domains: how a team of threads takes a world's steps without sharing its rows.
 *
 * The world's rows are in the order the bed was poured in, not in space: in M14's shaken bed
 * half of the list pairs join a particle of the first half of the rows to one of the second
 * (issue 16). Threads that split the rows would read, every step, half of their neighbours
 * from cache lines the other core has just written. So each thread t instead takes a slab of
 * the bed (the particles between two heights, about n/nt of them) and steps a copy of it of
 * its own: its particles' rows (in height order), then the ghosts, the other threads'
 * particles that share a list pair with one of its own, and the list pairs that touch one of
 * its own, in the world's list order. Each step a thread copies its ghosts' positions and
 * velocities from their owners' copies (the only rows that cross cores), computes all its
 * pairs (the pairs across two slabs are computed by both threads, with the same inputs and so
 * the same bits), adds them into its own rows in list order, and adds the walls and kicks its
 * own particles.
 *
 * The same bits as one thread: a particle's force is the sum of its contacts in list order,
 * then its walls in order (contact.c); its copy holds all its list pairs in list order, so
 * the thread adds the same numbers in the same order. The pairs' histories are updated alike
 * by both threads of a pair across slabs. The rebuild decision, the stability scan and the
 * displacement box are maxima and minima over all particles, which no split changes. The
 * world's own rows are brought up to date (written back) before a neighbour-list rebuild,
 * which is the world's (neighbor.c), and at the end; the last step of a call is the team of
 * one's (step.c), on the world's own rows, so the diagnostics of the last evaluation (contacts, wall
 * forces, largest overlap) are summed over the world's blocks in their order, as always.
 * A stop (an unstable step) reports the largest overlap over the slabs.
 *
 * What crosses cores per step: the ghosts' rows (x, w, v_pred, w_pred: ~ one layer of spheres
 * at each slab face) and one summary line per thread; two barriers, after the pairs (the
 * master's clock and fields are then read) and after the particles (the ghosts' owners have
 * moved them). A copy has the wall candidates of its own rows (dem_wall_candidates).
 *
 * One thread is the team of one domain, the alias (dem_domain_alias): the world's own rows,
 * list, histories and block results, no copy, no ghosts. The step's phases (step.c) are the
 * same for both.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "domain.h"

#define DOM_BINS 1024 /* height bins of the split (a bin is ~0.03 cm of M14's bed) */

/* Rows of 4 doubles, 64-byte aligned (dem_alloc_aligned; contents not kept). */
static double (*rows4(double (*p)[4], size_t n, int *fail))[4]
{
    free(p);
    double(*q)[4] = dem_alloc_aligned(n * sizeof *q);
    *fail |= !q;
    return q;
}

static void domain_free(struct dem_domain *d)
{
    dem_particles_free(&d->p);
    free(d->gid);
    free(d->src);
    free(d->src_t);
    free(d->exp_row);
    free(d->exp_of);
    free(d->exp);
    free(d->map);
    free(d->ij);
    free(d->hist);
    free(d->gk);
    free(d->wb);
    free(d->wall_hist);
    free(d->pres);
    free(d->qres);
    free(d->dbox);
    free(d->cand);
    free(d->cand_off);
}

void dem_domains_free(struct dem_domains *D)
{
    if (!D)
        return;
    for (int t = 0; t < D->cap_t; t++)
        domain_free(&D->d[t]);
    free(D->d);
    free(D->owner);
    free(D->row);
    free(D->order);
    free(D->bin);
    free(D->sum);
    free(D);
}

/* Room in thread t's copy for up to n rows (all the world's) and np pairs. */
static int domain_reserve(struct dem_domain *d, size_t n, size_t np, size_t n_walls)
{
    int fail = 0;
    if (n > d->cap_rows) {
        size_t c = n + n / 4 + 16;
        struct dem_particles *p = &d->p;
        p->x = rows4(p->x, c, &fail);
        p->v = rows4(p->v, c, &fail);
        p->w = rows4(p->w, c, &fail);
        p->vp = rows4(p->vp, c, &fail);
        p->wp = rows4(p->wp, c, &fail);
        p->f = rows4(p->f, c, &fail);
        p->t = rows4(p->t, c, &fail);
        p->x0 = rows4(p->x0, c, &fail);
        size_t cm = d->cap_rows, ci = d->cap_rows, cr = d->cap_rows, cs = d->cap_rows,
               ct = d->cap_rows, cw = d->cap_rows, cmat = d->cap_rows;
        p->m = dem_grow(p->m, &cm, c, sizeof *p->m, &fail);
        p->inv_m = dem_grow(p->inv_m, &ci, c, sizeof *p->inv_m, &fail);
        p->inv_i = dem_grow(p->inv_i, &cr, c, sizeof *p->inv_i, &fail);
        p->material = dem_grow(p->material, &cmat, c, sizeof *p->material, &fail);
        d->gid = dem_grow(d->gid, &cs, c, sizeof *d->gid, &fail);
        d->src = dem_grow(d->src, &ct, c, sizeof *d->src, &fail);
        d->src_t = dem_grow(d->src_t, &cw, c, sizeof *d->src_t, &fail);
        size_t ce = d->cap_rows, co = d->cap_rows;
        d->exp_row = dem_grow(d->exp_row, &ce, c, sizeof *d->exp_row, &fail);
        d->exp_of = dem_grow(d->exp_of, &co, c, sizeof *d->exp_of, &fail);
        if (!fail)
            for (size_t i = 0; i < c; i++)
                d->exp_of[i] = UINT32_MAX;
        d->n_exp = 0;
        free(d->exp);
        d->exp = dem_alloc_aligned(2 * c * sizeof *d->exp);
        fail |= !d->exp;
        size_t nw = n_walls ? n_walls : 1;
        free(d->wall_hist);
        d->wall_hist = malloc(nw * c * sizeof *d->wall_hist);
        fail |= !d->wall_hist;
        size_t nb = (c + DEM_PART_BLOCK - 1) / DEM_PART_BLOCK + 1;
        free(d->qres);
        free(d->dbox);
        d->qres = malloc(nb * sizeof *d->qres);
        d->dbox = malloc(nb * sizeof *d->dbox);
        fail |= !d->qres || !d->dbox;
        d->cap_blocks = nb;
        free(d->cand);
        free(d->cand_off);
        d->cand = malloc(nw * c * sizeof *d->cand);
        d->cand_off = malloc(nw * (nb + 1) * sizeof *d->cand_off);
        fail |= !d->cand || !d->cand_off;
        d->cap_rows = fail ? 0 : c;
        p->cap = d->cap_rows;
    }
    if (n > d->cap_map) {
        size_t old = d->cap_map;
        d->map = dem_grow(d->map, &d->cap_map, n, sizeof *d->map, &fail);
        if (!fail)
            for (size_t i = old; i < d->cap_map; i++)
                d->map[i] = UINT32_MAX;
    }
    if (np > d->cap_pairs) {
        size_t ci = d->cap_pairs, ch = d->cap_pairs, ck = d->cap_pairs, cb = d->cap_pairs;
        d->ij = dem_grow(d->ij, &ci, np, sizeof *d->ij, &fail);
        d->hist = dem_grow(d->hist, &ch, np, sizeof *d->hist, &fail);
        d->gk = dem_grow(d->gk, &ck, np, sizeof *d->gk, &fail);
        d->wb = dem_grow(d->wb, &cb, np, sizeof *d->wb, &fail);
        d->cap_pairs = fail ? 0 : ci;
    }
    const size_t nbp = np / DEM_PAIR_BLOCK + 1;
    d->pres = dem_grow(d->pres, &d->cap_pres, nbp, sizeof *d->pres, &fail);
    return fail;
}

struct dem_domains *dem_domains_get(struct dem_world *w)
{
    if (!w->dom)
        w->dom = calloc(1, sizeof *w->dom);
    return w->dom;
}

/* The domains for nt threads over the world's rows as they are now. */
enum dem_status dem_domains_reserve(struct dem_world *w, int nt)
{
    struct dem_domains *D = dem_domains_get(w);
    if (!D)
        return dem_set_error(w->err, DEM_ERR_NOMEM, "domains: out of memory");
    int fail = 0;
    if (nt > D->cap_t) {
        struct dem_domain *d = dem_alloc_aligned((size_t)nt * sizeof *d);
        struct dom_sum *s = dem_alloc_aligned(2 * (size_t)nt * sizeof *s);
        if (!d || !s) {
            free(d);
            free(s);
            return dem_set_error(w->err, DEM_ERR_NOMEM, "domains: out of memory");
        }
        memset(d, 0, (size_t)nt * sizeof *d);
        if (D->cap_t)
            memcpy(d, D->d, (size_t)D->cap_t * sizeof *d);
        free(D->d);
        free(D->sum);
        D->d = d;
        D->sum = s;
        D->cap_t = nt;
    }
    const size_t n = w->p.n;
    size_t c0 = D->cap, c1 = D->cap, c2 = D->cap, c3 = D->cap;
    D->owner = dem_grow(D->owner, &c0, n, sizeof *D->owner, &fail);
    D->row = dem_grow(D->row, &c1, n, sizeof *D->row, &fail);
    D->order = dem_grow(D->order, &c2, n, sizeof *D->order, &fail);
    D->bin = dem_grow(D->bin, &c3, n, sizeof *D->bin, &fail);
    D->cap = fail ? D->cap : c0;
    for (int t = 0; t < nt && !fail; t++)
        fail |= domain_reserve(&D->d[t], n, w->pairs.n, w->cfg.n_walls);
    if (fail)
        return dem_set_error(w->err, DEM_ERR_NOMEM, "domains: out of memory for %zu particles",
                             n);
    return DEM_OK;
}

/* Master: the shares of the next split. Even for a new team; then, from each thread's busy
 * seconds per particle since the last split, halfway towards the shares that would have taken
 * the threads equally long (a thread's cost taken as proportional to its particles). Moves
 * only who computes what, never a result. */
static void balance(struct dem_domains *D, int nt)
{
    if (D->share_nt != nt) {
        for (int t = 0; t < nt; t++)
            D->share[t] = 1.0 / nt;
        D->share_nt = nt;
    }
    double speed[DEM_MAX_THREADS], total = 0;
    int ok = 1;
    for (int t = 0; t < nt; t++) {
        const double n_t = (double)(D->off[t + 1] - D->off[t]);
        ok &= D->d[t].busy > 0 && n_t > 0;
        speed[t] = ok ? n_t / D->d[t].busy : 0; /* particles per busy second */
        total += speed[t];
    }
    for (int t = 0; t < nt; t++)
        D->d[t].busy = 0;
    if (!ok || !(total > 0))
        return;
    double sum = 0;
    for (int t = 0; t < nt; t++) {
        double s = 0.5 * D->share[t] + 0.5 * speed[t] / total;
        D->share[t] = s < 0.25 / nt ? 0.25 / nt : s; /* never starve a thread */
        sum += D->share[t];
    }
    for (int t = 0; t < nt; t++)
        D->share[t] /= sum;
}

/* Master: the slabs. The rows counting-sorted by height bin (ties by row), then cut into nt
 * runs of equal count; owner and row of every world row. O(n). */
void dem_domains_split(struct dem_world *w, int nt)
{
    struct dem_domains *D = w->dom;
    const struct dem_particles *p = &w->p;
    const size_t n = p->n;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        lo = p->x[i][2] < lo ? p->x[i][2] : lo;
        hi = p->x[i][2] > hi ? p->x[i][2] : hi;
    }
    const double scale = hi > lo ? DOM_BINS / (hi - lo) : 0;
    size_t count[DOM_BINS + 1] = {0};
    for (size_t i = 0; i < n; i++) {
        double b = (p->x[i][2] - lo) * scale; /* NaN (an unstable particle): bin 0 */
        uint32_t k = b >= 0 && b < DOM_BINS ? (uint32_t)b : b >= DOM_BINS ? DOM_BINS - 1 : 0;
        D->bin[i] = k;
        count[k + 1]++;
    }
    for (size_t k = 0; k < DOM_BINS; k++)
        count[k + 1] += count[k];
    for (size_t i = 0; i < n; i++)
        D->order[count[D->bin[i]]++] = (uint32_t)i;
    balance(D, nt);
    double acc = 0;
    D->off[0] = 0;
    for (int t = 1; t < nt; t++) {
        acc += D->share[t - 1];
        size_t o = (size_t)(acc * (double)n + 0.5);
        D->off[t] = o < D->off[t - 1] ? D->off[t - 1] : o > n ? n : o;
    }
    D->off[nt] = n;
    for (int t = 0; t < nt; t++)
        for (size_t r = D->off[t]; r < D->off[t + 1]; r++) {
            D->owner[D->order[r]] = (uint16_t)t;
            D->row[D->order[r]] = (uint32_t)(r - D->off[t]);
        }
}

static void copy_row(double (*dst)[4], size_t s, const double (*src)[4], size_t g)
{
    memcpy(dst[s], src[g], sizeof dst[s]);
}

/* The kernels' wall candidates: the copy's own, where the fields would use the world's
 * (dem_forces_fields_at: a wall moving only along its axis). */
static void domain_candidates(const struct dem_world *w, struct dem_domain *d)
{
    d->a.cand = d->cand;
    d->a.cand_off = d->cand_off;
    d->a.cand_n = d->n_own;
    d->a.cand_nb = (d->n_own + DEM_PART_BLOCK - 1) / DEM_PART_BLOCK + 1;
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++)
        d->a.cand_m[wi] = d->a.cand_m[wi] > 0 ? d->cand_m[wi] : 0;
}

/* The team of one: the world's own rows, list, histories, block results and wall candidates
 * (no copy, no ghosts, no exports), with the kernels' arguments as dem_forces_prepare left
 * them. Called again after every change of the list (a rebuild) or of the arguments. */
void dem_domain_alias(struct dem_world *w, struct dem_domain *d)
{
    struct dem_contact_index *x = &w->index;
    d->alias = 1;
    d->n_own = d->n_rows = w->p.n;
    d->np = w->pairs.n;
    d->n_exp = 0;
    d->gid = NULL;
    d->pres = x->pres;
    d->qres = x->qres;
    d->dbox = x->dbox;
    d->cand = x->cand;
    d->cand_off = x->cand_off;
    memcpy(d->cand_m, x->cand_m, sizeof d->cand_m);
    memcpy(d->cand_ax, x->cand_ax, sizeof d->cand_ax);
    d->a = *w->args;
    domain_candidates(w, d);
}

/* Thread t: its copy from the world's rows, list and histories (after dem_domains_split). */
void dem_domain_build(struct dem_world *w, int t)
{
    struct dem_domains *D = w->dom;
    struct dem_domain *d = &D->d[t];
    const struct dem_particles *p = &w->p;
    for (size_t s = 0; s < d->n_rows; s++) /* the old copy's rows leave the map */
        d->map[d->gid[s]] = UINT32_MAX;
    size_t nr = 0;
    for (size_t r = D->off[t]; r < D->off[t + 1]; r++) {
        d->gid[nr] = D->order[r];
        d->map[D->order[r]] = (uint32_t)nr;
        nr++;
    }
    d->n_own = nr;
    size_t np = 0;
    for (size_t k = 0; k < w->pairs.n; k++) {
        const uint32_t i = w->pairs.ij[k][0], j = w->pairs.ij[k][1];
        const int oi = D->owner[i] == t, oj = D->owner[j] == t;
        if (!oi && !oj)
            continue;
        const uint32_t gh = oi ? j : i; /* the other one: a ghost unless it is ours too */
        if (!(oi && oj) && d->map[gh] == UINT32_MAX) {
            d->gid[nr] = gh;
            d->src[nr] = D->row[gh];
            d->src_t[nr] = D->owner[gh];
            d->map[gh] = (uint32_t)nr++;
        }
        d->ij[np][0] = d->map[i];
        d->ij[np][1] = d->map[j];
        d->hist[np] = w->pairs.hist[k];
        d->gk[np] = (uint32_t)k;
        d->wb[np] = (uint8_t)oi;
        np++;
    }
    d->n_rows = nr;
    d->np = np;
    struct dem_particles *q = &d->p;
    q->n = nr;
    for (size_t s = 0; s < nr; s++) {
        const size_t g = d->gid[s];
        copy_row(q->x, s, p->x, g);
        copy_row(q->v, s, p->v, g);
        copy_row(q->w, s, p->w, g);
        copy_row(q->vp, s, p->vp, g);
        copy_row(q->wp, s, p->wp, g);
        copy_row(q->x0, s, p->x0, g);
        copy_row(q->f, s, p->f, g);
        copy_row(q->t, s, p->t, g);
        q->m[s] = p->m[g];
        q->inv_m[s] = p->inv_m[g];
        q->inv_i[s] = p->inv_i[g];
        q->material[s] = p->material[g];
    }
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++)
        for (size_t s = 0; s < d->n_own; s++)
            d->wall_hist[wi * d->cap_rows + s] = w->wall_hist[wi * p->cap + d->gid[s]];
    dem_wall_candidates(w, (const double(*)[4])q->x0, d->n_own, d->cand, d->cand_off, d->cand_m,
                        d->cand_ax);
    d->a = *w->args; /* the world's parameters, flags and fields; then this copy's rows */
    d->a.p = q;
    d->a.ij = (const uint32_t(*)[2])d->ij;
    d->a.hist = d->hist;
    d->a.wall_hist = d->wall_hist;
    d->a.cap = d->cap_rows;
    d->a.cpair = NULL;
    d->a.cf = d->a.cti = d->a.ctj = NULL;
    d->a.scatter = 1;
    domain_candidates(w, d);
}

/* Thread t: its particles' rows, wall histories and (for the pairs whose i it owns) pair
 * histories back into the world's. */
void dem_domain_write_back(struct dem_world *w, int t)
{
    struct dem_domain *d = &w->dom->d[t];
    struct dem_particles *p = &w->p;
    const struct dem_particles *q = &d->p;
    for (size_t s = 0; s < d->n_own; s++) {
        const size_t g = d->gid[s];
        copy_row(p->x, g, q->x, s);
        copy_row(p->v, g, q->v, s);
        copy_row(p->w, g, q->w, s);
        copy_row(p->vp, g, q->vp, s);
        copy_row(p->wp, g, q->wp, s);
        copy_row(p->f, g, q->f, s);
        copy_row(p->t, g, q->t, s);
    }
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++)
        for (size_t s = 0; s < d->n_own; s++)
            w->wall_hist[wi * p->cap + d->gid[s]] = d->wall_hist[wi * d->cap_rows + s];
    for (size_t k = 0; k < d->np; k++)
        if (d->wb[k])
            w->pairs.hist[d->gk[k]] = d->hist[k];
}

/* Thread t: its ghosts' moving rows from their owners' copies (as the owners left them at
 * the end of the last step). */
void dem_domain_import(struct dem_domains *D, int t, int64_t stamp)
{
    struct dem_domain *d = &D->d[t];
    struct dem_particles *q = &d->p;
    const size_t set = (size_t)(stamp & 1);
    for (size_t s = d->n_own; s < d->n_rows; s++) {
        const struct dem_domain *o = &D->d[d->src_t[s]];
        const double(*e)[4] = (const double(*)[4])o->exp[set * o->cap_rows + d->src[s]];
        memcpy(q->x[s], e[0], sizeof q->x[s]);
        memcpy(q->w[s], e[1], sizeof q->w[s]);
        memcpy(q->vp[s], e[2], sizeof q->vp[s]);
        memcpy(q->wp[s], e[3], sizeof q->wp[s]);
    }
}

/* Owner t, after the other threads' domain_build: the export list of its rows they hold as
 * ghosts, each ghost pointed at its export index. Each ghost has one owner, so the threads
 * write different ghosts. */
void dem_domain_exports(struct dem_domains *D, int t, int nt)
{
    struct dem_domain *d = &D->d[t];
    for (size_t e = 0; e < d->n_exp; e++)
        d->exp_of[d->exp_row[e]] = UINT32_MAX;
    d->n_exp = 0;
    for (int u = 0; u < nt; u++) {
        struct dem_domain *r = &D->d[u];
        for (size_t s = r->n_own; s < r->n_rows; s++) {
            if (r->src_t[s] != t)
                continue;
            const uint32_t row = r->src[s];
            if (d->exp_of[row] == UINT32_MAX) {
                d->exp_of[row] = (uint32_t)d->n_exp;
                d->exp_row[d->n_exp++] = row;
            }
            r->src[s] = d->exp_of[row];
        }
    }
}

/* Owner t: its exported rows as they are now (after the drift to the evaluation stamp + 1),
 * into the set the others import at that evaluation. The two sets alternate, so an owner
 * writes one while the others still read the other: the step needs no barrier between the
 * imports and the drift. */
void dem_domain_export(struct dem_domain *d, int64_t stamp)
{
    const struct dem_particles *q = &d->p;
    double(*x)[4][4] = d->exp + (size_t)(stamp & 1) * d->cap_rows;
    for (size_t e = 0; e < d->n_exp; e++) {
        const size_t r = d->exp_row[e];
        memcpy(x[e][0], q->x[r], sizeof q->x[r]);
        memcpy(x[e][1], q->w[r], sizeof q->w[r]);
        memcpy(x[e][2], q->vp[r], sizeof q->vp[r]);
        memcpy(x[e][3], q->wp[r], sizeof q->wp[r]);
    }
}

/* Thread t's gravity and walls at time (its own: the walls' motions and a gravity without a
 * jolt sequence are functions of time, the world's arithmetic); with a jolt sequence, the
 * world's fields as the master advanced them (local 0). */
void dem_domain_fields(struct dem_world *w, struct dem_domain *d, int local, double time)
{
    if (!local) {
        dem_forces_fields(w, &d->a);
    } else {
        double g[3], off[DEM_MAX_WALLS][3], vel[DEM_MAX_WALLS][3];
        for (size_t i = 0; i < w->cfg.n_walls; i++)
            dem_motion_eval(&w->cfg.walls[i].motion, time, off[i], vel[i]);
        dem_gravity_state_eval(&w->grav, time, g); /* no state to advance: read only */
        dem_forces_fields_at(w, &d->a, g, (const double(*)[3])off, (const double(*)[3])vel);
    }
    domain_candidates(w, d);
}

void dem_dom_box_grow(double box[6], const double b[6])
{
    for (int k = 0; k < 3; k++) {
        box[k] = b[k] < box[k] ? b[k] : box[k];
        box[3 + k] = b[3 + k] > box[3 + k] ? b[3 + k] : box[3 + k];
    }
}

void dem_dom_box_empty(double box[6])
{
    for (int k = 0; k < 3; k++) {
        box[k] = INFINITY;
        box[3 + k] = -INFINITY;
    }
}


/* Whether the overlap ov of particles i, j (a wall: wall >= 0, j unused) goes before the one s
 * holds as the largest: larger first; among equal ones, in the order one thread meets them
 * (contact.c, dem_forces_combine): the pairs by list order, i.e. by (i, j), then the walls by
 * particle block, wall and particle. So a stop names the same particles on any thread count
 * (but for ties within one block of a copy, whose rows are in height order). */
static int overlap_before(double ov, uint32_t i, uint32_t j, int wall, const struct dom_sum *s)
{
    if (ov != s->max_overlap)
        return ov > s->max_overlap;
    if (!(ov > 0))
        return 0;
    if ((wall >= 0) != (s->max_wall >= 0))
        return wall < 0;
    if (wall < 0)
        return i != s->max_i ? i < s->max_i : j < s->max_j;
    const uint32_t b = i / DEM_PART_BLOCK, sb = s->max_i / DEM_PART_BLOCK;
    if (b != sb)
        return b < sb;
    return wall != s->max_wall ? wall < s->max_wall : i < s->max_i;
}

/* The result r of a block of this domain into the thread's summary (rows -> world rows). */
void dem_dom_sum_result(struct dom_sum *s, const struct dem_domain *d,
                        const struct dem_block_result *r)
{
    const uint32_t *g = d->gid;
    const uint32_t i = g ? g[r->max_i] : r->max_i,
                   j = r->max_wall >= 0 ? UINT32_MAX : g ? g[r->max_j] : r->max_j;
    if (r->max_overlap > 0 && overlap_before(r->max_overlap, i, j, r->max_wall, s)) {
        s->max_overlap = r->max_overlap;
        s->max_i = i;
        s->max_j = j;
        s->max_wall = r->max_wall;
    }
    s->bad |= r->bad;
}

/* The largest overlap of a step over the threads' summaries s[0 .. nt), into the world (for
 * the stop's message); returns the non-finite flag. */
int dem_domains_stop_report(struct dem_world *w, const struct dom_sum *s, int nt)
{
    struct dom_sum best = {.max_overlap = 0, .max_wall = -1};
    int bad = 0;
    for (int t = 0; t < nt; t++) {
        bad |= s[t].bad;
        if (overlap_before(s[t].max_overlap, s[t].max_i, s[t].max_j, s[t].max_wall, &best))
            best = s[t];
    }
    w->max_overlap = best.max_overlap;
    w->max_overlap_i = best.max_i;
    w->max_overlap_j = best.max_j;
    w->max_overlap_wall = best.max_wall;
    return bad;
}
