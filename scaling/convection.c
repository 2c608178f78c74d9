/* SPDX-License-Identifier: MIT
 * The convection pattern and the mixing of the initial layers, measured from a run's snapshots
 * (issue 14; M14 §3.2 reads both from its layer pictures, Figs. 5-7).
 *
 * Vertical transport. Two snapshots a, b at the same drive phase (their cycles differ by a whole
 * number m >= 1, within phase_tol) see the floor at the same height and the bed at the same
 * point of its breathing, so the displacement of a small sphere between them is its net
 * transport, free of the shaking. For every small sphere i, with heights above the moving floor
 * (z - floor_z) and r_i its distance from the container's axis at a:
 *     u_i = [(z_i,b - f_b) - (z_i,a - f_a)] / (c_b - c_a)          [cm per cycle]
 * averaged over the spheres of a band, per interval (a, b):
 *     wall band  r > R - w d_s   (default w = 2: the two outermost sphere layers)
 *     axis band  r < q R         (default q = 1/2: the central quarter of the floor area)
 *     bins       n_bins rings of equal width over [0, R] (the profile against radius)
 * and then over intervals: value = mean over intervals, se = sd / sqrt(K) over the K intervals
 * (each interval is one sample of the bed's circulation; spheres of one interval are not
 * independent samples, so their count does not enter the error). The verdict number is
 *     convection = v_axis - v_wall   (mean and se of the per-interval differences)
 * > 0: up in the middle, down at the walls (M14's rolls); < 0: the reverse; within ~2 se of 0:
 * no convection measured. Instantaneous velocities are not used: at Gamma~ = 9 they are the
 * shaking's, a hundred times the net transport.
 *
 * Mixing index of the initial layers at one snapshot (small spheres, heights above the floor):
 *     M = 1 - |rho_s(layer, z)|
 * with rho_s Spearman's rank correlation (C. Spearman 1904, Am. J. Psychol. 15:72), computed as
 * Pearson's correlation of the ranks, tied values given the mean of their ranks (midranks;
 * M. G. Kendall & J. D. Gibbons, Rank Correlation Methods, 5th ed. 1990, ch. 3). The poured bed
 * is cut into layers by height, so M = 0 when every sphere is still in its layer's height
 * order (stratified); M -> 1 when height no longer tells the initial layer (mixed). An
 * overturned bed (rho_s = -1) counts as unmixed: it is ordered. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scaling_internal.h"

void scaling_convection_options_init(struct scaling_convection_options *o)
{
    o->wall_band = 2.0;
    o->axis_band = 0.5;
    o->n_bins = 5;
    o->phase_tol = 0.02;
    o->min_cycle = 1.0;
}

/* ---------------------------------------------------------------- ranks and Spearman ----- */

struct keyed {
    double v;
    size_t i;
};

static int cmp_keyed(const void *a, const void *b)
{
    double x = ((const struct keyed *)a)->v, y = ((const struct keyed *)b)->v;
    return (x > y) - (x < y);
}

/* midranks of v[0..n-1] (1-based, ties get the mean of their ranks) into rank; k is scratch */
static void midranks(const double *v, size_t n, struct keyed *k, double *rank)
{
    for (size_t i = 0; i < n; i++)
        k[i] = (struct keyed){v[i], i};
    qsort(k, n, sizeof *k, cmp_keyed);
    for (size_t a = 0; a < n;) {
        size_t b = a + 1;
        while (b < n && k[b].v == k[a].v)
            b++;
        double r = 0.5 * (double)(a + 1 + b); /* mean of ranks a+1 .. b */
        for (size_t j = a; j < b; j++)
            rank[k[j].i] = r;
        a = b;
    }
}

static double pearson(const double *x, const double *y, size_t n)
{
    double mx = 0, my = 0;
    for (size_t i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    double sxy = 0, sxx = 0, syy = 0;
    for (size_t i = 0; i < n; i++) {
        double dx = x[i] - mx, dy = y[i] - my;
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    return sxx > 0 && syy > 0 ? sxy / sqrt(sxx * syy) : NAN;
}

/* M = 1 - |rho_s| over n values; work: 2n doubles and n keyed; NAN if a side is constant */
static double mixing_of(const double *z, const double *layer, size_t n, double *work,
                        struct keyed *k)
{
    double *rz = work, *rl = work + n;
    midranks(z, n, k, rz);
    midranks(layer, n, k, rl);
    double rho = pearson(rz, rl, n);
    return isnan(rho) ? NAN : 1.0 - fabs(rho);
}

enum scaling_status scaling_mixing_index(const double *z, const int *layer, size_t n, double *index,
                                         struct dem_error *err)
{
    if (!z || !layer || !index)
        return scaling_fail_(err, SCALING_ERR_NULL, "mixing_index: z, layer and index must not "
                                                    "be NULL");
    if (n < 2)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW, "mixing_index: n = %zu, need 2", n);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(z[i]))
            return scaling_fail_(err, SCALING_ERR_INVALID, "mixing_index: z[%zu] is not finite",
                                 i);
    double *work = malloc(3 * n * sizeof *work);
    struct keyed *k = malloc(n * sizeof *k);
    if (!work || !k) {
        free(work);
        free(k);
        return scaling_fail_(err, SCALING_ERR_NOMEM, "mixing_index: out of memory");
    }
    double *lay = work + 2 * n;
    for (size_t i = 0; i < n; i++)
        lay[i] = layer[i];
    *index = mixing_of(z, lay, n, work, k);
    free(work);
    free(k);
    if (isnan(*index))
        return scaling_fail_(err, SCALING_ERR_DEGENERATE,
                             "mixing_index: every height or every layer is the same");
    return scaling_ok_(err);
}

/* --------------------------------------------------------------------- the measure ----- */

/* running sum over intervals of one quantity */
struct acc {
    double sum, sum2;
    size_t k;
};

static void acc_add(struct acc *a, double v)
{
    a->sum += v;
    a->sum2 += v * v;
    a->k++;
}

static void acc_get(const struct acc *a, double *mean, double *se)
{
    *mean = a->k ? a->sum / (double)a->k : NAN;
    if (a->k < 2) {
        *se = NAN;
        return;
    }
    double var = (a->sum2 - a->sum * a->sum / (double)a->k) / (double)(a->k - 1);
    *se = sqrt(var > 0 ? var : 0) / sqrt((double)a->k);
}

static enum scaling_status check(const struct scaling_snapshots *s,
                                 const struct scaling_convection_options *o, struct dem_error *err)
{
    if (!s || !s->cycle || !s->position || !s->species || !s->layer)
        return scaling_fail_(err, SCALING_ERR_NULL,
                             "convection: cycle, position, species and layer must not be NULL");
    if (s->n_frames < 1 || s->n_particles < 2)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW,
                             "convection: %zu frames of %zu particles (need 1 and 2)",
                             s->n_frames, s->n_particles);
    if (!(s->container_radius > 0) || !isfinite(s->container_radius) || !(s->d_s > 0) ||
        !isfinite(s->d_s) || !isfinite(s->axis[0]) || !isfinite(s->axis[1]))
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "convection: container radius %g and d_s %g must be finite and > 0 "
                             "(axis finite)",
                             s->container_radius, s->d_s);
    if (!(o->wall_band > 0) || !isfinite(o->wall_band) || !(o->axis_band > 0) ||
        !(o->axis_band <= 1) || o->n_bins < 1 || o->n_bins > SCALING_CONVECTION_MAX_BINS ||
        !(o->phase_tol > 0) || !(o->phase_tol < 0.5) || !isfinite(o->min_cycle))
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "convection: options wall_band %g (> 0), axis_band %g (0, 1], n_bins "
                             "%u (1..%d), phase_tol %g (0, 0.5), min_cycle %g (finite)",
                             o->wall_band, o->axis_band, o->n_bins, SCALING_CONVECTION_MAX_BINS,
                             o->phase_tol, o->min_cycle);
    size_t n_small = 0;
    for (size_t i = 0; i < s->n_particles; i++)
        n_small += s->species[i] == 0;
    if (n_small < 2)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW, "convection: %zu small spheres", n_small);
    for (size_t f = 0; f < s->n_frames; f++) {
        if (!isfinite(s->cycle[f]) || (s->floor_z && !isfinite(s->floor_z[f])))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "convection: frame %zu: cycle or floor not finite", f);
        if (f && !(s->cycle[f] > s->cycle[f - 1]))
            return scaling_fail_(err, SCALING_ERR_SERIES,
                                 "convection: frame cycles must increase, %g after %g",
                                 s->cycle[f], s->cycle[f - 1]);
        const double *x = s->position + 3 * s->n_particles * f;
        for (size_t i = 0; i < 3 * s->n_particles; i++)
            if (!isfinite(x[i]))
                return scaling_fail_(err, SCALING_ERR_INVALID,
                                     "convection: frame %zu: position %zu not finite", f, i / 3);
    }
    return SCALING_OK;
}

enum scaling_status scaling_convection_measure(const struct scaling_snapshots *s,
                                               const struct scaling_convection_options *options,
                                               struct scaling_convection *c, double *mixing,
                                               struct dem_error *err)
{
    struct scaling_convection_options def;
    if (!options) {
        scaling_convection_options_init(&def);
        options = &def;
    }
    if (!c)
        return scaling_fail_(err, SCALING_ERR_NULL, "convection: result is NULL");
    memset(c, 0, sizeof *c);
    enum scaling_status rc = check(s, options, err);
    if (rc)
        return rc;
    const size_t N = s->n_particles, F = s->n_frames;
    const double R = s->container_radius;
    c->wall_r0 = R - options->wall_band * s->d_s;
    c->axis_r1 = options->axis_band * R;
    c->n_bins = options->n_bins;
    for (unsigned b = 0; b < c->n_bins; b++) {
        c->bin_lo[b] = R * b / c->n_bins;
        c->bin_hi[b] = R * (b + 1) / c->n_bins;
    }
    double *work = malloc(3 * N * sizeof *work);
    struct keyed *k = malloc(N * sizeof *k);
    if (!work || !k) {
        free(work);
        free(k);
        return scaling_fail_(err, SCALING_ERR_NOMEM, "convection: out of memory");
    }

    /* vertical transport over same-phase pairs: for each frame a from min_cycle on, the first
     * later frame b a whole number of cycles on */
    struct acc wall = {0}, axis = {0}, all = {0}, diff = {0}, bins[SCALING_CONVECTION_MAX_BINS];
    memset(bins, 0, sizeof bins);
    for (size_t a = 0; a < F; a++) {
        if (s->cycle[a] < options->min_cycle - options->phase_tol)
            continue;
        size_t b = a + 1;
        double g = 0;
        for (; b < F; b++) {
            g = s->cycle[b] - s->cycle[a];
            double m = floor(g + 0.5);
            if (m >= 1 && fabs(g - m) <= options->phase_tol)
                break;
        }
        if (b == F)
            continue;
        const double *xa = s->position + 3 * N * a, *xb = s->position + 3 * N * b;
        double fa = s->floor_z ? s->floor_z[a] : 0, fb = s->floor_z ? s->floor_z[b] : 0;
        double sw = 0, sa = 0, st = 0, sb[SCALING_CONVECTION_MAX_BINS] = {0};
        size_t nw = 0, na = 0, nt = 0, nb[SCALING_CONVECTION_MAX_BINS] = {0};
        for (size_t i = 0; i < N; i++) {
            if (s->species[i] != 0)
                continue;
            double r = hypot(xa[3 * i] - s->axis[0], xa[3 * i + 1] - s->axis[1]);
            double u = ((xb[3 * i + 2] - fb) - (xa[3 * i + 2] - fa)) / g;
            st += u;
            nt++;
            if (r > c->wall_r0) {
                sw += u;
                nw++;
            }
            if (r < c->axis_r1) {
                sa += u;
                na++;
            }
            unsigned bin = (unsigned)(r / R * c->n_bins);
            if (bin >= c->n_bins)
                bin = c->n_bins - 1; /* on or (by round-off or overlap) past the wall */
            sb[bin] += u;
            nb[bin]++;
        }
        c->n_intervals++;
        c->cycles_covered += g;
        c->n_wall += nw;
        c->n_axis += na;
        acc_add(&all, st / (double)nt);
        if (nw)
            acc_add(&wall, sw / (double)nw);
        if (na)
            acc_add(&axis, sa / (double)na);
        if (nw && na)
            acc_add(&diff, sa / (double)na - sw / (double)nw);
        for (unsigned q = 0; q < c->n_bins; q++) {
            c->bin_n[q] += nb[q];
            if (nb[q])
                acc_add(&bins[q], sb[q] / (double)nb[q]);
        }
    }
    double dummy;
    acc_get(&wall, &c->v_wall, &c->v_wall_se);
    acc_get(&axis, &c->v_axis, &c->v_axis_se);
    acc_get(&all, &c->v_all, &dummy);
    acc_get(&diff, &c->convection, &c->convection_se);
    for (unsigned q = 0; q < c->n_bins; q++)
        acc_get(&bins[q], &c->bin_v[q], &c->bin_se[q]);

    /* mixing index at every frame */
    double *z = malloc(2 * N * sizeof *z);
    if (!z) {
        free(work);
        free(k);
        return scaling_fail_(err, SCALING_ERR_NOMEM, "convection: out of memory");
    }
    double *lay = z + N;
    c->mixing_first = c->mixing_final = c->mixing_half_cycle = NAN;
    for (size_t f = 0; f < F; f++) {
        const double *x = s->position + 3 * N * f;
        double fl = s->floor_z ? s->floor_z[f] : 0;
        size_t m = 0;
        for (size_t i = 0; i < N; i++)
            if (s->species[i] == 0) {
                z[m] = x[3 * i + 2] - fl;
                lay[m++] = s->layer[i];
            }
        double mi = mixing_of(z, lay, m, work, k);
        if (mixing)
            mixing[f] = mi;
        if (f == 0)
            c->mixing_first = mi;
        if (f == F - 1)
            c->mixing_final = mi;
        if (isnan(c->mixing_half_cycle) && mi >= 0.5)
            c->mixing_half_cycle = s->cycle[f];
    }
    free(z);
    free(work);
    free(k);
    return scaling_ok_(err);
}
