/* SPDX-License-Identifier: MIT
 * Neighbour search: a cell grid feeding a Verlet list with a skin.
 *
 * A pair (i < j) enters the list when |x_i - x_j| < r_i + r_j + skin. Cells are at least
 * 2 r_max + skin wide, so every such pair lies in the same or adjacent cells whatever the size
 * distribution (a 3:1 intruder, Gaussian radii). The grid spans the particles' bounding box;
 * when that box is very large (a particle far from the rest) the cells are widened so the grid
 * never holds more than about 2N + 64 cells — indices stay monotone, so correctness holds.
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
    uint32_t *start; /* [n_cells + 1] */
    uint32_t *items; /* particle indices sorted by cell */
    uint32_t *cell;  /* cell of each particle */
};

static void grid_free(struct grid *g)
{
    free(g->start);
    free(g->items);
    free(g->cell);
}

static enum dem_status grid_build(struct grid *g, size_t n, const double (*x)[4], double skin,
                                  double r_cell)
{
    memset(g, 0, sizeof *g);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double rmax = 0;
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], x[i][k]);
            hi[k] = fmax(hi[k], x[i][k]);
        }
        rmax = fmax(rmax, x[i][3]);
    }
    (void)rmax;
    double cell = 2 * r_cell + skin;
    size_t max_cells = 2 * n + 64;
    for (;;) {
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
    memcpy(g->lo, lo, sizeof lo);
    g->n_cells = (size_t)g->n[0] * g->n[1] * g->n[2];
    g->start = calloc(g->n_cells + 1, sizeof *g->start);
    g->items = malloc((n ? n : 1) * sizeof *g->items);
    g->cell = malloc((n ? n : 1) * sizeof *g->cell);
    if (!g->start || !g->items || !g->cell) {
        grid_free(g);
        return DEM_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        int c[3];
        for (int k = 0; k < 3; k++) {
            int ci = (int)((x[i][k] - lo[k]) * g->inv_cell[k]);
            c[k] = ci < 0 ? 0 : (ci >= g->n[k] ? g->n[k] - 1 : ci);
        }
        g->cell[i] = (uint32_t)(((size_t)c[2] * g->n[1] + c[1]) * g->n[0] + c[0]);
        g->start[g->cell[i] + 1]++;
    }
    for (size_t c = 0; c < g->n_cells; c++)
        g->start[c + 1] += g->start[c];
    uint32_t *fill = malloc((g->n_cells + 1) * sizeof *fill);
    if (!fill) {
        grid_free(g);
        return DEM_ERR_NOMEM;
    }
    memcpy(fill, g->start, (g->n_cells + 1) * sizeof *fill);
    for (size_t i = 0; i < n; i++)
        g->items[fill[g->cell[i]]++] = (uint32_t)i;
    free(fill);
    return DEM_OK;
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

static void sort_row(uint32_t (*row)[2], size_t n)
{
    for (size_t a = 1; a < n; a++) {
        uint32_t j = row[a][1];
        size_t b = a;
        while (b > 0 && row[b - 1][1] > j) {
            row[b][1] = row[b - 1][1];
            b--;
        }
        row[b][1] = j;
    }
}

/* "Large" particles (radius > 2 x the smallest, e.g. M14's 3:1 intruder) would inflate every
 * cell to their size and multiply the candidates ~27-fold; instead the cells are sized for the
 * small ones, the few large ones are kept in a side list that every row checks directly, and a
 * large particle's own row searches as many cells as its reach needs. With many large
 * particles (more than 64, or 1/16 of all) the cells are simply sized for the largest. */
enum dem_status dem_neighbor_pairs(size_t n, const double (*x)[4], double skin,
                                   uint32_t (**pairs)[2], size_t *n_pairs)
{
    struct grid g;
    struct pairbuf b = {0};
    *pairs = NULL;
    *n_pairs = 0;
    if (n == 0)
        return DEM_OK;
    double rmin = INFINITY, rmax = 0;
    for (size_t i = 0; i < n; i++) {
        rmin = fmin(rmin, x[i][3]);
        rmax = fmax(rmax, x[i][3]);
    }
    size_t n_big = 0;
    for (size_t i = 0; i < n; i++)
        n_big += x[i][3] > 2 * rmin;
    double r_cell = rmax;
    uint32_t *big = NULL;
    if (n_big > 0 && n_big <= 64 && n_big * 16 <= n) {
        big = malloc(n_big * sizeof *big);
        if (!big)
            return DEM_ERR_NOMEM;
        n_big = 0;
        r_cell = 0;
        for (size_t i = 0; i < n; i++) {
            if (x[i][3] > 2 * rmin)
                big[n_big++] = (uint32_t)i;
            else
                r_cell = fmax(r_cell, x[i][3]);
        }
    } else {
        n_big = 0;
    }
    enum dem_status s = grid_build(&g, n, x, skin, r_cell);
    if (s) {
        free(big);
        return s;
    }
    double cell_min = INFINITY;
    for (int k = 0; k < 3; k++)
        cell_min = fmin(cell_min, 1.0 / g.inv_cell[k]);
    for (size_t i = 0; i < n; i++) {
        uint32_t c = g.cell[i];
        int cx = (int)(c % (uint32_t)g.n[0]);
        int cy = (int)(c / (uint32_t)g.n[0] % (uint32_t)g.n[1]);
        int cz = (int)(c / ((uint32_t)g.n[0] * (uint32_t)g.n[1]));
        int is_big = n_big > 0 && x[i][3] > 2 * rmin;
        int reach = 1;
        if (is_big)
            reach = (int)ceil((x[i][3] + r_cell + skin) / cell_min);
        size_t row0 = b.n;
        for (int dz = -reach; dz <= reach; dz++) {
            int z = cz + dz;
            if (z < 0 || z >= g.n[2])
                continue;
            for (int dy = -reach; dy <= reach; dy++) {
                int y = cy + dy;
                if (y < 0 || y >= g.n[1])
                    continue;
                for (int dx = -reach; dx <= reach; dx++) {
                    int xx = cx + dx;
                    if (xx < 0 || xx >= g.n[0])
                        continue;
                    size_t cc = ((size_t)z * g.n[1] + y) * g.n[0] + xx;
                    for (uint32_t k = g.start[cc]; k < g.start[cc + 1]; k++) {
                        uint32_t j = g.items[k];
                        if (j <= i || (n_big > 0 && x[j][3] > 2 * rmin))
                            continue; /* large ones come from the side list */
                        if (near(x[i], x[j], skin) && push_pair(&b, (uint32_t)i, j))
                            goto nomem;
                    }
                }
            }
        }
        for (size_t q = 0; q < n_big; q++) {
            uint32_t j = big[q];
            if (j > i && near(x[i], x[j], skin) && push_pair(&b, (uint32_t)i, j))
                goto nomem;
        }
        sort_row(b.ij + row0, b.n - row0);
    }
    grid_free(&g);
    free(big);
    *pairs = b.ij;
    *n_pairs = b.n;
    return DEM_OK;
nomem:
    grid_free(&g);
    free(big);
    free(b.ij);
    return DEM_ERR_NOMEM;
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

enum dem_status dem_pairlist_rebuild(struct dem_world *w)
{
    uint32_t (*ij)[2];
    size_t n;
    struct dem_particles *p = &w->p;
    enum dem_status s = dem_neighbor_pairs(p->n, (const double (*)[4])p->x, w->skin, &ij, &n);
    if (s)
        return dem_set_error(w->err, s, "neighbour list: out of memory for %zu particles", p->n);
    struct dem_tangent_hist *hist = malloc((n ? n : 1) * sizeof *hist);
    if (!hist) {
        free(ij);
        return dem_set_error(w->err, DEM_ERR_NOMEM, "neighbour list: out of memory");
    }
    /* carry over the histories of contacts that touched at the last evaluation */
    const struct dem_pairlist *old = &w->pairs;
    int64_t live = (int64_t)w->step - 1;
    size_t a = 0;
    for (size_t k = 0; k < n; k++) {
        memset(&hist[k], 0, sizeof hist[k]);
        hist[k].stamp = INT64_MIN;
        while (a < old->n && (old->ij[a][0] < ij[k][0] ||
                              (old->ij[a][0] == ij[k][0] && old->ij[a][1] < ij[k][1])))
            a++;
        if (a < old->n && old->ij[a][0] == ij[k][0] && old->ij[a][1] == ij[k][1] &&
            old->hist[a].stamp == live)
            hist[k] = old->hist[a];
    }
    free(w->pairs.ij);
    free(w->pairs.hist);
    w->pairs.ij = ij;
    w->pairs.hist = hist;
    w->pairs.n = n;
    w->pairs.cap = n;
    for (size_t i = 0; i < p->n; i++)
        memcpy(p->x0[i], p->x[i], sizeof p->x0[i]);
    w->n_rebuilds++;
    return dem_pairlist_reindex(w);
}
