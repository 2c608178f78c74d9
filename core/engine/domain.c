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
 * which is the world's (neighbor.c), and at the end; the last step of a call is the world's
 * own one-thread step (world.c), so the diagnostics of the last evaluation (contacts, wall
 * forces, largest overlap) are summed over the world's blocks in their order, as always.
 * A stop (an unstable step) reports the largest overlap over the slabs.
 *
 * What crosses cores per step: the ghosts' rows (x, w, v_pred, w_pred: ~ one layer of spheres
 * at each slab face) and one summary line per thread; two barriers, after the pairs (the
 * master's clock and fields are then read) and after the particles (the ghosts' owners have
 * moved them). The wall candidate lists (contact.c) are the world's rows' and are not used
 * here: every wall is tested for every particle, which finds the same touching particles.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contact_batch.h"

#ifdef _OPENMP
#include <omp.h>
#define DEM_OMP(x) _Pragma(#x)
#else
#define DEM_OMP(x)
#endif

#define DOM_BINS 1024 /* height bins of the split (a bin is ~0.03 cm of M14's bed) */

/* One thread's summary of a step, on its own two cache lines: the box of its particles'
 * displacements since the rebuild, the largest overlap ratio (particles i, j in world rows;
 * j = UINT32_MAX and wall >= 0 for a wall) and the non-finite flag. */
struct dom_sum {
    double box[6];
    double max_overlap;
    uint32_t max_i, max_j;
    int max_wall, bad;
    double pad_[7];
};
_Static_assert(sizeof(struct dom_sum) == 128, "two cache lines per thread");

/* One thread's copy: rows [0, n_own) its particles, [n_own, n_rows) the ghosts. */
struct dem_domain {
    struct dem_particles p;
    size_t n_own, n_rows, cap_rows;
    uint32_t *gid;   /* [cap_rows] the world row of each row */
    uint32_t *src;   /* [cap_rows] a ghost's row in its owner's copy, then in its export rows */
    uint16_t *src_t; /* [cap_rows] a ghost's owner */
    /* the rows other threads hold as ghosts, and their copies (x, w, v_pred, w_pred) that
     * the owner writes after each drift and the others read: the working rows stay on
     * their core (a row another core has read must be won back before it is written) */
    uint32_t *exp_row; /* [cap_rows] own rows exported, in export order */
    uint32_t *exp_of;  /* [cap_rows] own row -> export index, UINT32_MAX if none */
    double (*exp)[4][4]; /* two sets of cap_rows, by stamp parity */
    size_t n_exp;
    uint32_t *map;   /* [world rows] the row here, UINT32_MAX if none */
    size_t cap_map;
    uint32_t (*ij)[2];
    struct dem_tangent_hist *hist;
    uint32_t *gk; /* [cap_pairs] the world's list index of each pair */
    uint8_t *wb;  /* [cap_pairs] 1: this thread writes the pair's history back (owns i) */
    size_t np, cap_pairs;
    struct dem_tangent_hist *wall_hist; /* [n_walls][cap_rows] own rows only */
    struct dem_block_result *qres;
    double (*dbox)[6];
    size_t cap_blocks;
    /* the wall candidates of its own rows (contact.c, dem_wall_candidates) */
    uint32_t *cand, *cand_off;
    double cand_m[DEM_MAX_WALLS];
    int cand_ax[DEM_MAX_WALLS];
    struct dem_kernel_args a;
    double busy; /* seconds of pairs and particles since the last split (the balance) */
    char pad_[64];
};

struct dem_domains {
    struct dem_domain *d; /* [cap_t] */
    int cap_t;
    uint16_t *owner; /* [cap] per world row: its thread */
    uint32_t *row;   /* [cap] per world row: its row in its thread's copy */
    uint32_t *order; /* [cap] world rows by height, thread by thread */
    uint32_t *bin;   /* [cap] scratch: each row's height bin */
    size_t cap;
    size_t off[DEM_MAX_THREADS + 1]; /* thread t owns order[off[t] .. off[t+1]) */
    double share[DEM_MAX_THREADS];   /* the balance: thread t's share of the particles */
    int share_nt;                    /* the team the shares are for (0: none yet) */
    struct dom_sum *sum;             /* [2][cap_t], by stamp parity */
};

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
    return fail;
}

/* The domains for nt threads over the world's rows as they are now. */
static enum dem_status domains_reserve(struct dem_world *w, int nt)
{
    struct dem_domains *D = w->dom;
    if (!D && !(D = w->dom = calloc(1, sizeof *D)))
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
static void domains_split(struct dem_world *w, int nt)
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

/* Thread t: its copy from the world's rows, list and histories (after domains_split). */
static void domain_build(struct dem_world *w, int t)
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
static void domain_write_back(struct dem_world *w, int t)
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
static void domain_import(struct dem_domains *D, int t, int64_t stamp)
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
static void domain_exports(struct dem_domains *D, int t, int nt)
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
static void domain_export(struct dem_domain *d, int64_t stamp)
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
static void domain_fields(struct dem_world *w, struct dem_domain *d, int local, double time)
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

static void box_grow(double box[6], const double b[6])
{
    for (int k = 0; k < 3; k++) {
        box[k] = b[k] < box[k] ? b[k] : box[k];
        box[3 + k] = b[3 + k] > box[3 + k] ? b[3 + k] : box[3 + k];
    }
}

static void box_empty(double box[6])
{
    for (int k = 0; k < 3; k++) {
        box[k] = INFINITY;
        box[3 + k] = -INFINITY;
    }
}

/* world.c's needs_rebuild over the threads' boxes (the same union, so the same decision). */
static int needs_rebuild(const struct dem_world *w, const struct dom_sum *s, int nt)
{
    double box[6];
    box_empty(box);
    for (int t = 0; t < nt; t++)
        box_grow(box, s[t].box);
    double dmax2 = 0;
    for (int k = 0; k < 3; k++)
        dmax2 += w->index.nb_parts ? 0.25 * (box[3 + k] - box[k]) * (box[3 + k] - box[k]) : 0;
    return dmax2 > 0.25 * w->skin * w->skin;
}

/* The result r of a block of this copy into the thread's summary (rows -> world rows). */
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

static void sum_result(struct dom_sum *s, const struct dem_domain *d,
                       const struct dem_block_result *r)
{
    const uint32_t i = d->gid[r->max_i], j = r->max_wall >= 0 ? UINT32_MAX : d->gid[r->max_j];
    if (r->max_overlap > 0 && overlap_before(r->max_overlap, i, j, r->max_wall, s)) {
        s->max_overlap = r->max_overlap;
        s->max_i = i;
        s->max_j = j;
        s->max_wall = r->max_wall;
    }
    s->bad |= r->bad;
}

/* Thread t's first half kick and drift of a call (world.c phase_kick_drift). */
static void domain_drift(struct dem_world *w, int t, struct dom_sum *s)
{
    struct dem_domain *d = &w->dom->d[t];
    box_empty(s->box);
    for (size_t i0 = 0, b = 0; i0 < d->n_own; i0 += DEM_PART_BLOCK, b++) {
        size_t i1 = i0 + DEM_PART_BLOCK < d->n_own ? i0 + DEM_PART_BLOCK : d->n_own;
        w->kern->drift(&d->a, i0, i1, d->dbox[b]);
        box_grow(s->box, d->dbox[b]);
    }
}

/* Thread t's pairs of the evaluation stamp, into its rows in list order. */
static void domain_pairs(struct dem_world *w, int t, int64_t stamp, struct dom_sum *s)
{
    struct dem_domain *d = &w->dom->d[t];
    for (size_t k0 = 0; k0 < d->np; k0 += DEM_PAIR_BLOCK) {
        size_t k1 = k0 + DEM_PAIR_BLOCK < d->np ? k0 + DEM_PAIR_BLOCK : d->np;
        struct dem_block_result r;
        w->kern->pairs(&d->a, k0, k1, stamp, &r);
        sum_result(s, d, &r);
    }
}

/* Thread t's particles: the walls at the new fields, the second half kick and (fuse) the next
 * step's first half kick and drift. */
static void domain_particles(struct dem_world *w, int t, int64_t stamp, int fuse,
                             struct dom_sum *s)
{
    struct dem_domain *d = &w->dom->d[t];
    box_empty(s->box);
    for (size_t i0 = 0, b = 0; i0 < d->n_own; i0 += DEM_PART_BLOCK, b++) {
        size_t i1 = i0 + DEM_PART_BLOCK < d->n_own ? i0 + DEM_PART_BLOCK : d->n_own;
        w->kern->particles(&d->a, i0, i1, stamp, fuse, &d->qres[b], d->dbox[b]);
        sum_result(s, d, &d->qres[b]);
        if (fuse)
            box_grow(s->box, d->dbox[b]);
    }
}

/* Thread t's part of a neighbour-list rebuild at the step's start: its copy written back, the
 * world's list (the master's parts and the team's cell scan, neighbor.c), the slabs cut again
 * and the copy built again. Returns 1 if the master stopped with *st. */
static int domain_rebuild(struct dem_world *w, int t, int nt, enum dem_status *st)
{
    domain_write_back(w, t);
    DEM_OMP(omp barrier)
    DEM_OMP(omp master)
    *st = dem_pairlist_search_begin(w, nt);
    DEM_OMP(omp barrier)
    if (*st)
        return 1;
    dem_pairlist_search_slab(w, t);
    DEM_OMP(omp barrier)
    DEM_OMP(omp master)
    {
        *st = dem_pairlist_search_end(w);
        if (!*st)
            *st = dem_forces_prepare(w, w->args, 1);
        if (!*st)
            *st = domains_reserve(w, nt);
        if (!*st)
            domains_split(w, nt);
    }
    DEM_OMP(omp barrier)
    if (*st)
        return 1;
    domain_build(w, t);
    DEM_OMP(omp barrier) /* every copy's ghosts known */
    domain_exports(w->dom, t, nt);
    return 0;
}

/* The profile's laps (w->prof, team.c) and the balance's busy time of one step. */
static void domain_lap(struct dem_world *w, int t, int rebuild, const double c[8])
{
    w->dom->d[t].busy += (c[2] - c[1]) + (c[4] - c[3]);
    if (!w->prof || t >= DEM_TEAM_PROF_MAX)
        return;
    struct dem_team_prof *pf = &w->prof[t];
    pf->fields += c[6] - c[0]; /* the master's world clock and fields */
    *(rebuild ? &pf->rebuild : &pf->ghosts) += c[1] - c[6];
    pf->ghosts += c[7] - c[4]; /* the export rows */
    pf->pairs += c[2] - c[1];
    pf->wait_pairs += c[3] - c[2];
    pf->parts += c[4] - c[3];
    pf->wait_parts += c[5] - c[7];
    pf->steps += 1;
}

/* Every thread, inside the team's region: steps 1 .. m of the call (the last unfused), from
 * the world's time t0. One barrier a step, after the particles (every thread then takes the
 * same stop and rebuild decisions from the summaries, and the ghosts have moved); a second,
 * after the pairs, only under a jolt sequence, whose gravity the master draws. A rebuild has
 * its own (domain_rebuild). The master also keeps the world's clock and fields, which the
 * others read only then. Returns 1 if the steps stopped. */
static int domain_steps(struct dem_world *w, uint64_t m, uint64_t step0, double t0, int t,
                        int nt, enum dem_status *st, int *stopped)
{
    struct dem_domains *D = w->dom;
    const int local = w->cfg.gravity.kind == DEM_GRAVITY_CONSTANT ||
                      w->cfg.gravity.kind == DEM_GRAVITY_SCHEDULE;
    double time = t0;
    for (uint64_t k = 0; k < m; k++) {
        const int64_t stamp = (int64_t)(step0 + k + 1);
        struct dom_sum *prev = D->sum + (size_t)((stamp - 1) & 1) * (size_t)nt,
                       *cur = D->sum + (size_t)(stamp & 1) * (size_t)nt;
        if (k == 0) {
            domain_drift(w, t, &prev[t]);
            domain_export(&D->d[t], stamp - 1);
            DEM_OMP(omp barrier)
        }
        const int rebuild = needs_rebuild(w, prev, nt); /* alike in every thread */
        double c[8]; /* start, pairs, pairs end, particles, end, barrier end, master end, export end */
        c[0] = dem_monotonic_seconds();
        time += w->cfg.dt; /* the world's clock, the same sum */
        c[6] = c[0];
        DEM_OMP(omp master)
        {
            w->step++;
            w->time += w->cfg.dt;
            dem_world_advance_fields(w);
            c[6] = dem_monotonic_seconds();
        }
        if (rebuild && domain_rebuild(w, t, nt, st))
            return 1;
        if (!rebuild)
            domain_import(D, t, stamp - 1);
        cur[t] = (struct dom_sum){.max_overlap = 0, .max_wall = -1};
        c[1] = dem_monotonic_seconds();
        domain_pairs(w, t, stamp, &cur[t]);
        c[2] = dem_monotonic_seconds();
        if (!local) {
            DEM_OMP(omp barrier) /* the master's gravity */
        }
        domain_fields(w, &D->d[t], local, time);
        c[3] = dem_monotonic_seconds();
        domain_particles(w, t, stamp, k + 1 < m, &cur[t]);
        c[4] = dem_monotonic_seconds();
        if (k + 1 < m)
            domain_export(&D->d[t], stamp);
        c[7] = dem_monotonic_seconds();
        DEM_OMP(omp barrier) /* every particle moved */
        c[5] = dem_monotonic_seconds();
        domain_lap(w, t, rebuild, c);
        int bad = 0;
        double mo = 0;
        for (int u = 0; u < nt; u++) {
            bad |= cur[u].bad;
            mo = cur[u].max_overlap > mo ? cur[u].max_overlap : mo;
        }
        if (bad || mo > w->fatal) {
            *stopped = 1;
            return 1;
        }
    }
    return 0;
}

/* The largest overlap of the evaluation stamp over the threads' summaries, into the world
 * (for the stop's message); returns the non-finite flag. */
static int domains_stop_report(struct dem_world *w, int64_t stamp, int nt)
{
    const struct dom_sum *s = w->dom->sum + (size_t)(stamp & 1) * (size_t)nt;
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

enum dem_status dem_domains_advance(struct dem_world *w, uint64_t m, int nt, int *stopped,
                                    int *bad)
{
    *stopped = 0;
    *bad = 0;
    enum dem_status st = domains_reserve(w, nt);
    if (st)
        return st;
    const uint64_t step0 = w->step;
    const double t0 = w->time;
    int team_size = nt;
    DEM_OMP(omp parallel num_threads(nt))
    {
        int t = 0, team = 1;
#ifdef _OPENMP
        t = omp_get_thread_num();
        team = omp_get_num_threads(); /* fewer than asked inside another region */
#endif
        DEM_OMP(omp master)
        {
            team_size = team;
            domains_split(w, team);
        }
        DEM_OMP(omp barrier)
        domain_build(w, t);
        DEM_OMP(omp barrier)
        domain_exports(w->dom, t, team);
        domain_steps(w, m, step0, t0, t, team, &st, stopped);
        if (!st)
            domain_write_back(w, t);
    }
    if (*stopped)
        *bad = domains_stop_report(w, (int64_t)w->step, team_size);
    return st;
}
