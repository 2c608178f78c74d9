/* SPDX-License-Identifier: MIT
 * Neighbour search: a cell grid feeding a Verlet list with a skin.
 *
 * A pair (i < j) enters the list when |x_i - x_j| < r_i + r_j + skin. Cells are at least
 * 2 r_max + skin wide, so every such pair lies in the same or adjacent cells whatever the size
 * distribution (a 3:1 intruder, Gaussian radii). The grid spans the particles' bounding box;
 * when that box is very large (a particle far from the rest) the cells are widened so the grid
 * never holds more than about 2N + 64 cells — indices stay monotone, so correctness holds.
 * The particles' rows are copied out in cell order and each cell is searched over a half shell
 * of its neighbours, so every candidate pair is tested once (search() below).
 * The list is rebuilt once the particles' displacements since the last build, taken relative
 * to their common motion, exceed skin/2 (world.c: the half-diagonal of the box enclosing all
 * displacements); then no pair can have come into contact unseen. Tangential histories are carried over from the
 * old list by a merge of the two sorted lists, so they are keyed by the pair, not the slot.
 * dem_neighbor_pairs_brute is the O(N^2) oracle for tests.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"

struct grid {
    double lo[3], inv_cell[3];
    int n[3];
    size_t n_cells;
};

#define DEM_SEARCH_SLABS 8 /* at most this many threads scan the cells of one rebuild */

/* The buffers of one search, grown as needed and reused by the next (never shrunk): the grid,
 * the small particles' rows copied out in cell order, the pairs in the order found, and the
 * sorted list. dem_pairlist_rebuild keeps one in the world's pair list, with a spare history
 * array, so a rebuild allocates nothing once the sizes have settled. */
struct dem_neighbor_cache {
    uint32_t *start;      /* [n_cells + 2]: cell cc holds rows [start[cc], start[cc + 1]) */
    uint32_t *cell;       /* [n]: cell of each particle */
    uint32_t *id;         /* [n]: particle index of each cell-ordered row */
    double (*xs)[4];      /* [n]: x, y, z, radius in cell order */
    uint32_t *row;        /* [n + 1]: pairs per row, then where each row ends */
    uint32_t (*found)[2]; /* pairs (i < j) in the order the scan meets them */
    uint32_t (*ij)[2];    /* the sorted list (for a rebuild: the spare one) */
    struct dem_tangent_hist *hist; /* the spare list's histories (rebuilds only) */
    size_t cap_start, cap_cell, cap_id, cap_xs, cap_row, cap_found, cap_ij, cap_hist;
    /* the search under way (search_begin .. search_end): its grid, the large particles, and
     * the pairs found per slab of cell planes (slab 0 in found; a team scans them side by side) */
    struct grid g;
    size_t n, n_big, n_slabs;
    const double (*x)[4];
    double skin, r_cell;
    uint32_t big[64];
    int zs[DEM_SEARCH_SLABS + 1]; /* slab s: cell planes zs[s] .. zs[s + 1] */
    uint32_t (*fs[DEM_SEARCH_SLABS])[2];
    size_t n_fs[DEM_SEARCH_SLABS], cap_fs[DEM_SEARCH_SLABS];
    int fail_fs[DEM_SEARCH_SLABS];
};

/* Makes p hold at least `need` items of `size` bytes. The contents are kept only if `keep`
 * (the others are refilled anyway, so they are not copied). On failure p is returned unchanged
 * and *fail set. */
static void *grow(void *p, size_t *cap, size_t need, size_t size, int keep, int *fail)
{
    if (need <= *cap)
        return p;
    size_t c = need + need / 2 + 16;
    void *q = keep ? realloc(p, c * size) : malloc(c * size);
    if (!q) {
        *fail = 1;
        return p;
    }
    if (!keep)
        free(p);
    *cap = c;
    return q;
}

static void cache_free(struct dem_neighbor_cache *c)
{
    free(c->start);
    free(c->cell);
    free(c->id);
    free(c->xs);
    free(c->row);
    free(c->found);
    free(c->ij);
    free(c->hist);
    for (int q = 1; q < DEM_SEARCH_SLABS; q++)
        free(c->fs[q]);
}

/* Cells at least 2 r_cell + skin wide spanning the bounding box of all n particles, widened
 * by factors of 1.5 until there are at most 2n + 64 of them. The widening starts where no single
 * axis alone has more than that many cells, so it takes a few dozen steps at most whatever the
 * extent; after DEM_GRID_MAX_WIDEN steps (which finite data never needs) the grid is one cell.
 * Returns -1 when the box is not finite (a NaN or infinite coordinate). */
#define DEM_GRID_MAX_WIDEN 200
static int grid_init(struct grid *g, size_t n, const double (*x)[4], double skin, double r_cell)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) {
            bad |= !isfinite(x[i][k]);
            lo[k] = x[i][k] < lo[k] ? x[i][k] : lo[k];
            hi[k] = x[i][k] > hi[k] ? x[i][k] : hi[k];
        }
    }
    double ext_max = 0;
    for (int k = 0; k < 3; k++)
        ext_max = fmax(ext_max, hi[k] - lo[k]);
    if (bad || !isfinite(ext_max) || !(2 * r_cell + skin > 0))
        return -1;
    double cell = 2 * r_cell + skin;
    size_t max_cells = 2 * n + 64;
    double axis_max = max_cells < 1 << 20 ? (double)max_cells : (double)(1 << 20);
    while (ext_max / cell >= axis_max + 1) /* at most ~log1.5(DBL_MAX / DBL_MIN) steps */
        cell *= 1.5;
    int it;
    for (it = 0; it < DEM_GRID_MAX_WIDEN; it++) {
        size_t total = 1;
        for (int k = 0; k < 3; k++) {
            double ext = hi[k] - lo[k];
            double nk = floor(ext / cell);
            if (nk < 1)
                nk = 1;
            if (nk > 1 << 20)
                nk = 1 << 20;
            g->n[k] = (int)nk;
            g->inv_cell[k] = nk / (ext > 0 ? ext : 1.0);
            total *= (size_t)g->n[k];
        }
        if (total <= max_cells)
            break;
        cell *= 1.5;
    }
    if (it == DEM_GRID_MAX_WIDEN)
        for (int k = 0; k < 3; k++) {
            double ext = hi[k] - lo[k];
            g->n[k] = 1;
            g->inv_cell[k] = 1.0 / (ext > 0 ? ext : 1.0);
        }
    memcpy(g->lo, lo, sizeof lo);
    g->n_cells = (size_t)g->n[0] * g->n[1] * g->n[2];
    return 0;
}

static void grid_coords(const struct grid *g, const double *x, int c[3])
{
    for (int k = 0; k < 3; k++) {
        int ci = (int)((x[k] - g->lo[k]) * g->inv_cell[k]);
        c[k] = ci < 0 ? 0 : (ci >= g->n[k] ? g->n[k] - 1 : ci);
    }
}

struct pairbuf {
    uint32_t (*ij)[2];
    size_t n, cap;
};

static int push_pair(struct pairbuf *b, uint32_t i, uint32_t j)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 1024;
        void *p = realloc(b->ij, cap * sizeof *b->ij);
        if (!p)
            return -1;
        b->ij = p;
        b->cap = cap;
    }
    b->ij[b->n][0] = i;
    b->ij[b->n][1] = j;
    b->n++;
    return 0;
}

static int near(const double *a, const double *b, double skin)
{
    double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
    double reach = a[3] + b[3] + skin;
    return dx * dx + dy * dy + dz * dz < reach * reach;
}

/* Appends to out the pairs of particle ia (row a) with the cell-ordered rows [s, e) that are
 * within reach, as (smaller index, larger); returns how many. Branch-free: every candidate is
 * written and the count advances on a hit, so out must have room for e - s. near() is
 * symmetric bit for bit (b - a is -(a - b) exactly, and a[3] + b[3] = b[3] + a[3]), so which
 * of the two is i does not change the test. */
static size_t scan(const struct dem_neighbor_cache *c, size_t s, size_t e, const double *a,
                   uint32_t ia, double skin, uint32_t (*out)[2])
{
    size_t m = 0;
    for (size_t k = s; k < e; k++) {
        uint32_t j = c->id[k];
        out[m][0] = ia < j ? ia : j;
        out[m][1] = ia < j ? j : ia;
        m += (size_t)near(a, c->xs[k], skin);
    }
    return m;
}

/* The search behind dem_neighbor_pairs and dem_pairlist_rebuild: the sorted pairs are left in
 * c->ij. Small particles are counting-sorted into cells and their rows copied out in cell
 * order, so a cell and its two x neighbours are one contiguous run; each cell is tested once
 * against itself and the half shell of 13 neighbours above it (dz > 0, or dz = 0 and dy > 0,
 * or dz = dy = 0 and dx > 0), which meets every pair once. The pairs are then counting-sorted
 * by their first index and each (short) row sorted by the second.
 * Three parts, so that a team of threads can share the bulk of a rebuild: search_begin (one
 * thread: the cells, and the cell planes cut into n_slabs slabs of about equal particle
 * counts), search_slab (the pairs of one slab's cells; the slabs side by side, each into its
 * own buffer), search_end (one thread: the large particles and the sorted list). The order in
 * which pairs are found does not matter: the list is sorted by (i, j) in the end, so any
 * number of slabs gives the same list, bit for bit. */
static enum dem_status search_begin(struct dem_neighbor_cache *c, size_t n, const double (*x)[4],
                                    double skin, size_t n_slabs)
{
    int fail = 0;
    double rmin = INFINITY, rmax = 0;
    for (size_t i = 0; i < n; i++) {
        rmin = x[i][3] < rmin ? x[i][3] : rmin;
        rmax = x[i][3] > rmax ? x[i][3] : rmax;
    }
    size_t n_big = 0;
    for (size_t i = 0; i < n; i++)
        n_big += x[i][3] > 2 * rmin;
    double r_cell = rmax;
    uint32_t big[64];
    if (n_big > 0 && n_big <= 64 && n_big * 16 <= n) {
        n_big = 0;
        r_cell = 0;
        for (size_t i = 0; i < n; i++) {
            if (x[i][3] > 2 * rmin)
                big[n_big++] = (uint32_t)i;
            else
                r_cell = x[i][3] > r_cell ? x[i][3] : r_cell;
        }
    } else {
        n_big = 0;
    }
    struct grid g;
    if (grid_init(&g, n, x, skin, r_cell))
        return DEM_ERR_INVALID;
    c->g = g;
    c->n = n;
    c->x = x;
    c->skin = skin;
    c->r_cell = r_cell;
    c->n_big = n_big;
    memcpy(c->big, big, n_big * sizeof big[0]);
    c->start = grow(c->start, &c->cap_start, g.n_cells + 2, sizeof *c->start, 0, &fail);
    c->cell = grow(c->cell, &c->cap_cell, n, sizeof *c->cell, 0, &fail);
    c->id = grow(c->id, &c->cap_id, n, sizeof *c->id, 0, &fail);
    c->xs = grow(c->xs, &c->cap_xs, n, sizeof *c->xs, 0, &fail);
    c->row = grow(c->row, &c->cap_row, n + 1, sizeof *c->row, 0, &fail);
    c->found = grow(c->found, &c->cap_found, 4 * n, sizeof *c->found, 0, &fail);
    if (fail)
        return DEM_ERR_NOMEM;

    /* counting sort of the small particles into cells: cell cc holds rows
     * [start[cc], start[cc + 1]) once the scatter below has moved each count along */
    uint32_t *start = c->start;
    memset(start, 0, (g.n_cells + 2) * sizeof *start);
    for (size_t i = 0; i < n; i++) {
        if (n_big > 0 && x[i][3] > 2 * rmin) {
            c->cell[i] = UINT32_MAX; /* large ones come from the side list */
            continue;
        }
        int q[3];
        grid_coords(&g, x[i], q);
        c->cell[i] = (uint32_t)(((size_t)q[2] * g.n[1] + q[1]) * g.n[0] + q[0]);
        start[c->cell[i] + 2]++;
    }
    for (size_t cc = 0; cc < g.n_cells; cc++)
        start[cc + 2] += start[cc + 1];
    for (size_t i = 0; i < n; i++) {
        if (c->cell[i] == UINT32_MAX)
            continue;
        uint32_t k = start[c->cell[i] + 1]++;
        c->id[k] = (uint32_t)i;
        memcpy(c->xs[k], x[i], sizeof c->xs[k]);
    }

    /* slabs of whole cell planes with about equal shares of the small particles */
    n_slabs = n_slabs < 1 ? 1 : n_slabs > DEM_SEARCH_SLABS ? DEM_SEARCH_SLABS : n_slabs;
    const size_t plane = (size_t)g.n[0] * g.n[1], total = start[g.n_cells];
    c->n_slabs = n_slabs;
    c->zs[0] = 0;
    for (size_t q = 1, z = 0; q < n_slabs; q++) {
        while ((int)z < g.n[2] && start[z * plane] < total * q / n_slabs)
            z++;
        c->zs[q] = (int)z;
    }
    c->zs[n_slabs] = g.n[2];
    for (size_t q = 0; q < n_slabs; q++) {
        c->n_fs[q] = 0;
        c->fail_fs[q] = 0;
    }
    return DEM_OK;
}

/* The pairs among the small particles whose cells lie in slab q (cell planes zs[q] ..
 * zs[q + 1]) against their half shells, into slab q's own buffer (slab 0: c->found). */
static void search_slab(struct dem_neighbor_cache *c, size_t q)
{
    if (q >= c->n_slabs)
        return;
    int fail = 0;
    const struct grid g = c->g;
    const double skin = c->skin;
    const uint32_t *start = c->start;
    uint32_t(**buf)[2] = q ? &c->fs[q] : &c->found;
    size_t *cap = q ? &c->cap_fs[q] : &c->cap_found;
    const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
    size_t np = 0;
    for (int z = c->zs[q]; z < c->zs[q + 1]; z++) {
        for (int y = 0; y < ny; y++) {
            for (int xx = 0; xx < nx; xx++) {
                size_t cc = ((size_t)z * ny + y) * nx + xx;
                size_t s0 = start[cc], e0 = start[cc + 1];
                if (s0 == e0)
                    continue;
                size_t e_same = start[xx + 1 < nx ? cc + 2 : cc + 1]; /* and the cell at +x */
                size_t x0 = xx > 0 ? (size_t)xx - 1 : (size_t)xx;
                size_t x1 = xx + 1 < nx ? (size_t)xx + 1 : (size_t)xx;
                size_t run[4][2], n_run = 0, n_cand = e_same - s0;
                if (y + 1 < ny) {
                    size_t base = ((size_t)z * ny + y + 1) * nx;
                    run[n_run][0] = start[base + x0];
                    run[n_run][1] = start[base + x1 + 1];
                    n_run++;
                }
                for (int yy = y > 0 ? y - 1 : y; z + 1 < nz && yy <= y + 1 && yy < ny; yy++) {
                    size_t base = ((size_t)(z + 1) * ny + yy) * nx;
                    run[n_run][0] = start[base + x0];
                    run[n_run][1] = start[base + x1 + 1];
                    n_run++;
                }
                for (size_t r = 0; r < n_run; r++)
                    n_cand += run[r][1] - run[r][0];
                for (size_t k = s0; k < e0; k++) {
                    *buf = grow(*buf, cap, np + n_cand, sizeof **buf, 1, &fail);
                    if (fail) {
                        c->fail_fs[q] = 1;
                        return;
                    }
                    np += scan(c, k + 1, e_same, c->xs[k], c->id[k], skin, *buf + np);
                    for (size_t r = 0; r < n_run; r++)
                        np += scan(c, run[r][0], run[r][1], c->xs[k], c->id[k], skin, *buf + np);
                }
            }
        }
    }

    c->n_fs[q] = np;
}

/* The large particles' pairs (into slab 0's buffer), then all slabs' pairs as the sorted
 * list in c->ij (*n_pairs of them). */
static enum dem_status search_end(struct dem_neighbor_cache *c, size_t *n_pairs)
{
    *n_pairs = 0;
    /* "Large" particles (radius > 2 x the smallest, e.g. M14's 3:1 intruder) would inflate
     * every cell to their size and multiply the candidates ~27-fold; instead the cells are
     * sized for the small ones and the few large ones are kept in a side list: a large
     * particle b finds the small j > b in as many cells as its reach needs, and every i < b
     * is tested against it directly. With many large particles (more than 64, or 1/16 of
     * all) the cells are simply sized for the largest. */
    int fail = 0;
    for (size_t q = 0; q < c->n_slabs; q++)
        if (c->fail_fs[q])
            return DEM_ERR_NOMEM;
    const struct grid g = c->g;
    const size_t n = c->n, n_big = c->n_big;
    const double(*x)[4] = c->x;
    const double skin = c->skin, r_cell = c->r_cell;
    const uint32_t *start = c->start, *big = c->big;
    const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
    size_t np = c->n_fs[0]; /* the large particles' pairs go after slab 0's */
    double cell_min = INFINITY;
    for (int k = 0; k < 3; k++)
        cell_min = fmin(cell_min, 1.0 / g.inv_cell[k]);
    for (size_t q = 0; q < n_big; q++) {
        uint32_t b = big[q];
        int bc[3];
        grid_coords(&g, x[b], bc);
        double reach_cells = ceil((x[b][3] + r_cell + skin) / cell_min);
        int n_max = nx > ny ? (nx > nz ? nx : nz) : (ny > nz ? ny : nz);
        int reach = reach_cells < n_max ? (int)reach_cells : n_max; /* no overflow below */
        int z0 = bc[2] - reach > 0 ? bc[2] - reach : 0;
        int z1 = bc[2] + reach < nz - 1 ? bc[2] + reach : nz - 1;
        int y0 = bc[1] - reach > 0 ? bc[1] - reach : 0;
        int y1 = bc[1] + reach < ny - 1 ? bc[1] + reach : ny - 1;
        int x0 = bc[0] - reach > 0 ? bc[0] - reach : 0;
        int x1 = bc[0] + reach < nx - 1 ? bc[0] + reach : nx - 1;
        for (int z = z0; z <= z1; z++) {
            for (int y = y0; y <= y1; y++) {
                size_t base = ((size_t)z * ny + y) * nx;
                size_t s = start[base + x0], e = start[base + x1 + 1];
                c->found = grow(c->found, &c->cap_found, np + (e - s), sizeof *c->found, 1,
                                &fail);
                if (fail)
                    return DEM_ERR_NOMEM;
                for (size_t k = s; k < e; k++) {
                    uint32_t j = c->id[k];
                    c->found[np][0] = b;
                    c->found[np][1] = j;
                    np += (size_t)((j > b) & near(x[b], c->xs[k], skin));
                }
            }
        }
        c->found = grow(c->found, &c->cap_found, np + b, sizeof *c->found, 1, &fail);
        if (fail)
            return DEM_ERR_NOMEM;
        for (uint32_t i = 0; i < b; i++) {
            c->found[np][0] = i;
            c->found[np][1] = b;
            np += (size_t)near(x[i], x[b], skin);
        }
    }

    /* rows in order of i, each sorted by j */
    c->n_fs[0] = np;
    np = 0;
    for (size_t q = 0; q < c->n_slabs; q++)
        np += c->n_fs[q];
    c->ij = grow(c->ij, &c->cap_ij, np ? np : 1, sizeof *c->ij, 0, &fail);
    if (fail)
        return DEM_ERR_NOMEM;
    uint32_t *row = c->row;
    memset(row, 0, (n + 1) * sizeof *row);
    for (size_t q = 0; q < c->n_slabs; q++) {
        const uint32_t(*f)[2] = q ? c->fs[q] : c->found;
        for (size_t k = 0; k < c->n_fs[q]; k++)
            row[f[k][0] + 1]++;
    }
    for (size_t i = 0; i < n; i++)
        row[i + 1] += row[i];
    for (size_t q = 0; q < c->n_slabs; q++) { /* afterwards row[i] is where row i ends */
        const uint32_t(*f)[2] = q ? c->fs[q] : c->found;
        for (size_t k = 0; k < c->n_fs[q]; k++) {
            uint32_t slot = row[f[k][0]]++;
            c->ij[slot][0] = f[k][0];
            c->ij[slot][1] = f[k][1];
        }
    }
    for (size_t i = 0, s = 0; i < n; s = row[i++]) {
        for (size_t a = s + 1; a < row[i]; a++) {
            uint32_t j = c->ij[a][1];
            size_t b = a;
            while (b > s && c->ij[b - 1][1] > j) {
                c->ij[b][1] = c->ij[b - 1][1];
                b--;
            }
            c->ij[b][1] = j;
        }
    }
    *n_pairs = np;
    return DEM_OK;
}

/* The whole search on the calling thread. */
static enum dem_status search(struct dem_neighbor_cache *c, size_t n, const double (*x)[4],
                              double skin, size_t *n_pairs)
{
    *n_pairs = 0;
    enum dem_status st = search_begin(c, n, x, skin, 1);
    if (st)
        return st;
    search_slab(c, 0);
    return search_end(c, n_pairs);
}

enum dem_status dem_neighbor_pairs(size_t n, const double (*x)[4], double skin,
                                   uint32_t (**pairs)[2], size_t *n_pairs)
{
    struct dem_neighbor_cache c = {0};
    *pairs = NULL;
    *n_pairs = 0;
    if (n == 0)
        return DEM_OK;
    enum dem_status s = search(&c, n, x, skin, n_pairs);
    if (s == DEM_OK) {
        *pairs = c.ij;
        c.ij = NULL;
    }
    cache_free(&c);
    return s;
}

enum dem_status dem_neighbor_pairs_brute(size_t n, const double (*x)[4], double skin,
                                         uint32_t (**pairs)[2], size_t *n_pairs)
{
    struct pairbuf b = {0};
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (near(x[i], x[j], skin) && push_pair(&b, (uint32_t)i, (uint32_t)j)) {
                free(b.ij);
                return DEM_ERR_NOMEM;
            }
    *pairs = b.ij;
    *n_pairs = b.n;
    return DEM_OK;
}

static uint64_t pair_key(const uint32_t ij[2])
{
    return (uint64_t)ij[0] << 32 | ij[1];
}

/* A rebuild in three parts (search_begin, _slab, _end above): dem_pairlist_search_begin on one
 * thread, then dem_pairlist_search_slab(w, q) for every slab q < nt (any threads, side by
 * side), then dem_pairlist_search_end on one thread: the list, its histories carried over,
 * the contact index. dem_pairlist_rebuild runs the three on the calling thread. */
static enum dem_status search_error(struct dem_world *w, enum dem_status st)
{
    if (st == DEM_ERR_INVALID)
        return dem_set_error(w->err, st,
                             "neighbour list: a particle position is not finite (NaN or "
                             "infinite), or the skin is not > 0");
    return dem_set_error(w->err, DEM_ERR_NOMEM, "neighbour list: out of memory for %zu particles",
                         w->p.n);
}

enum dem_status dem_pairlist_search_begin(struct dem_world *w, int nt)
{
    struct dem_pairlist *pl = &w->pairs;
    if (!pl->cache && !(pl->cache = calloc(1, sizeof *pl->cache)))
        return dem_set_error(w->err, DEM_ERR_NOMEM, "neighbour list: out of memory");
    enum dem_status st = search_begin(pl->cache, w->p.n, (const double (*)[4])w->p.x, w->skin,
                                      nt < 1 ? 1 : (size_t)nt);
    return st ? search_error(w, st) : DEM_OK;
}

void dem_pairlist_search_slab(struct dem_world *w, int q)
{
    if (q >= 0)
        search_slab(w->pairs.cache, (size_t)q);
}

enum dem_status dem_pairlist_rebuild(struct dem_world *w)
{
    enum dem_status st = dem_pairlist_search_begin(w, 1);
    if (st)
        return st;
    dem_pairlist_search_slab(w, 0);
    return dem_pairlist_search_end(w);
}

enum dem_status dem_pairlist_search_end(struct dem_world *w)
{
    struct dem_particles *p = &w->p;
    struct dem_pairlist *pl = &w->pairs;
    struct dem_neighbor_cache *c = pl->cache;
    size_t n;
    int fail = 0;
    enum dem_status st = search_end(c, &n);
    if (st)
        return search_error(w, st);
    c->hist = grow(c->hist, &c->cap_hist, n ? n : 1, sizeof *c->hist, 0, &fail);
    if (fail)
        return dem_set_error(w->err, DEM_ERR_NOMEM, "neighbour list: out of memory");
    /* carry over the histories of contacts that touched at the last evaluation */
    static const struct dem_tangent_hist fresh = {.stamp = INT64_MIN};
    const int64_t live = (int64_t)w->step - 1;
    size_t a = 0;
    for (size_t k = 0; k < n; k++) {
        uint64_t key = pair_key(c->ij[k]);
        while (a < pl->n && pair_key(pl->ij[a]) < key)
            a++;
        if (a < pl->n && pair_key(pl->ij[a]) == key && pl->hist[a].stamp == live)
            c->hist[k] = pl->hist[a];
        else
            c->hist[k] = fresh;
    }
    /* the new list becomes the world's, the old one the spare for the next rebuild */
    uint32_t (*old_ij)[2] = pl->ij;
    struct dem_tangent_hist *old_hist = pl->hist;
    size_t old_cap = pl->cap;
    pl->ij = c->ij;
    pl->hist = c->hist;
    pl->n = n;
    pl->cap = c->cap_ij < c->cap_hist ? c->cap_ij : c->cap_hist;
    c->ij = old_ij;
    c->hist = old_hist;
    c->cap_ij = c->cap_hist = old_ij && old_hist ? old_cap : 0;
    memcpy(p->x0, p->x, p->n * sizeof *p->x);
    w->n_rebuilds++;
    return dem_pairlist_reindex(w);
}

void dem_pairlist_free(struct dem_pairlist *pl)
{
    free(pl->ij);
    free(pl->hist);
    if (pl->cache) {
        cache_free(pl->cache);
        free(pl->cache);
    }
    *pl = (struct dem_pairlist){0};
}
