/* SPDX-License-Identifier: MIT
 * The convection pattern and the mixing of the initial layers, measured from a run's snapshots
 * (issue 14; mass-conserving since issue 22; M14 §3.2 reads both from its layer pictures, Figs.
 * 5-7: the roll goes up in the middle and down at the walls).
 *
 * Vertical transport. Two snapshots a, b at the same drive phase (their cycles differ by a whole
 * number g >= 1, within phase_tol) see the floor at the same height. For every small sphere i
 * (N of them; the intruder is not counted), h_i = z_i - floor_z is its height above the floor,
 * r_i its distance from the container's axis at a, and
 *     u_i = [h_i(b) - h_i(a)] / g                                     [cm per cycle]
 * its net displacement per cycle. u mixes two things: the circulation, and the bed's own
 * vertical motion - compaction or dilation, the whole bed higher or lower at this phase in this
 * cycle than in the last, small spheres giving way to a rising intruder. At Gamma~ >~ 18 the
 * bed's flight is not periodic: the quick bed (9.4 cm deep) at A~ = 2, w~ = 4 is thrown up
 * when the shaking starts, its median height above the floor at the snapshot phase 19 cm at
 * cycle 1, 50 at cycle 6, 5 at cycle 13. Averaged over a band, u is then negative everywhere
 * (-0.04 at the axis, -0.77 at the wall over cycles 1-20); that is the bed falling back, not
 * circulation.
 *
 * What separates them is mass conservation. In a closed bed the circulation does not change
 * how many spheres lie below a height h: whatever the roll carries up through the plane at h at
 * the axis it carries down at the walls. Only the bed's own motion changes the heights'
 * distribution F_f(h) = #{i : h_i(f) <= h} / N. The bed's own motion from a to b is therefore
 * the order-preserving map that carries F_a into F_b (the monotone rearrangement):
 *     T(h) = F_b^-1(F_a(h))     (the k-th lowest sphere at a goes to the k-th lowest height at b;
 *                                spheres of equal height at a share the mean of their b heights)
 * and the circulation is what remains:
 *     w_i = [h_i(b) - T(h_i(a))] / g,        U_i = [T(h_i(a)) - h_i(a)] / g,    u_i = w_i + U_i.
 * Properties (each tested on imposed flows in tests/scaling/test_convection.c):
 *   - sum_i w_i = sum_i h_i(b) - sum_k h_(k)(b) = 0 exactly: the measured circulation moves no
 *     net mass up or down, in every interval;
 *   - a rigid lift h -> h + L gives T(h) = h + L; a uniform compaction h -> (1 - c) h gives
 *     T(h) = (1 - c) h; any height-only motion that keeps the spheres' order (non-uniform
 *     compaction included) is T itself: w = 0 for every sphere;
 *   - a roll that conserves mass leaves F unchanged, T = identity and w = u: in a steady bed the
 *     new numbers are the old ones (up to F's sampling noise, of order the spacing of N heights);
 *   - a roll followed by a compaction C: w_i = [C(h_i(a) + roll_i) - C(h_i(a))] / g, the roll's
 *     displacement as measured in the compacted bed.
 * Why not each height slab's mean displacement: a slab's spheres do not move as the flux
 * through a fixed plane does. In a steady roll the top slab's spheres rising at the axis turn
 * at the surface while those at the wall sink, so the slab's mean is negative (the bottom's
 * positive) with F unchanged; subtracting slab means would take that from the roll. T does not.
 * Why not instantaneous velocities: at Gamma~ = 9 they are the shaking's, a hundred times the
 * net transport.
 *
 * Averages, per interval (a, b), over the spheres of a band:
 *     wall band  r > R - w d_s   (default w = 2: the two outermost sphere layers)
 *     axis band  r < q R         (default q = 1/2: the central quarter of the floor area)
 *     bins       n_bins rings of equal width over [0, R] (the profile against radius)
 * then over intervals: value = mean over intervals, se = sd / sqrt(K) over the K intervals
 * (each interval is one sample of the bed's circulation; spheres of one interval are not
 * independent samples, so their count does not enter the error). Reported:
 *     v_axis, v_wall, bin_v   band means of w (relative to the bed's own motion)
 *     convection = v_axis - v_wall   (mean and se of the per-interval differences)
 *     v_bed      the mean of u over all small spheres = mean U (the bed's centre of mass, per
 *                cycle; 0 in a steady bed)
 *     v_axis_abs, v_wall_abs, convection_abs   the same band means of u (the measure before
 *                issue 22, kept to compare)
 * convection > 0: up in the middle, down at the walls (M14's rolls); < 0: the reverse; within
 * ~2 se of 0: no convection measured.
 *
 * Mixing index of the initial layers at one snapshot (small spheres, heights above the floor):
 *     M = 1 - |rho_s(layer, z)|
 * with rho_s Spearman's rank correlation (C. Spearman 1904, Am. J. Psychol. 15:72), Pearson's
 * correlation of the ranks, tied values given the mean of their ranks (midranks; M. G. Kendall &
 * J. D. Gibbons, Rank Correlation Methods, 5th ed. 1990, ch. 3): GSL's gsl_stats_spearman (the
 * hand-written one it replaced agreed within 3.3e-16 on 20000 random cases with ties; the last
 * bits differ because GSL's correlation sums by running means). The poured bed is cut into
 * layers by height, so M = 0 when every sphere is still in its layer's height order
 * (stratified); M -> 1 when height no longer tells the initial layer (mixed). An overturned bed
 * (rho_s = -1) counts as unmixed: it is ordered. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_sort_double.h>
#include <gsl/gsl_statistics_double.h>

#include "scaling_internal.h"

void scaling_convection_options_init(struct scaling_convection_options *o)
{
    o->wall_band = 2.0;
    o->axis_band = 0.5;
    o->n_bins = 5;
    o->phase_tol = 0.02;
    o->min_cycle = 1.0;
}

/* -------------------------------------------------------------------------- mixing ----- */

/* M = 1 - |rho_s| over n values (GSL's Spearman: Pearson's correlation of the ranks, ties given
 * their midranks); work: 2n doubles; NAN if a side is constant */
static double mixing_of(const double *z, const double *layer, size_t n, double *work)
{
    double rho = gsl_stats_spearman(z, 1, layer, 1, n, work);
    return isfinite(rho) ? 1.0 - fabs(rho) : NAN;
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
    if (!work)
        return scaling_fail_(err, SCALING_ERR_NOMEM, "mixing_index: out of memory");
    double *lay = work + 2 * n;
    for (size_t i = 0; i < n; i++)
        lay[i] = layer[i];
    *index = mixing_of(z, lay, n, work);
    free(work);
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

/* heights above the floor of the small spheres of frame f, in particle order, into h[0..m-1] */
static size_t heights(const struct scaling_snapshots *s, size_t f, double *h)
{
    const double *x = s->position + 3 * s->n_particles * f;
    double fl = s->floor_z ? s->floor_z[f] : 0;
    size_t m = 0;
    for (size_t i = 0; i < s->n_particles; i++)
        if (s->species[i] == 0)
            h[m++] = x[3 * i + 2] - fl;
    return m;
}

/* The bed's own motion from a to b: t[i] = T(ha[i]) = F_b^-1(F_a(ha[i])), the height at b of
 * the quantile sphere i held at a (the k-th lowest at a goes to the k-th lowest height at b);
 * spheres of equal height at a share the mean of their b heights. order (n) and sorted (n) are
 * scratch. */
static void bed_map(const double *ha, const double *hb, size_t n, size_t *order, double *sorted,
                    double *t)
{
    gsl_sort_index(order, ha, 1, n);
    memcpy(sorted, hb, n * sizeof *sorted);
    gsl_sort(sorted, 1, n);
    for (size_t j = 0; j < n;) {
        size_t e = j + 1;
        while (e < n && ha[order[e]] == ha[order[j]])
            e++;
        double m = gsl_stats_mean(sorted + j, 1, e - j);
        for (size_t q = j; q < e; q++)
            t[order[q]] = m;
        j = e;
    }
}

/* the frame a whole number of cycles after a (the first one), or F if none; *g its distance */
static size_t same_phase_after(const struct scaling_snapshots *s, double tol, size_t a, double *g)
{
    for (size_t b = a + 1; b < s->n_frames; b++) {
        *g = s->cycle[b] - s->cycle[a];
        double m = floor(*g + 0.5);
        if (m >= 1 && fabs(*g - m) <= tol)
            return b;
    }
    return s->n_frames;
}

/* running sums over intervals: relative (w) and absolute (u) band means, the bed's mean */
struct sums {
    struct acc wall, axis, diff, bed, wall_abs, axis_abs, diff_abs;
    struct acc bins[SCALING_CONVECTION_MAX_BINS];
};

/* band sums of one interval */
struct band {
    double w, u;
    size_t n;
};

static void band_add(struct band *b, double w, double u)
{
    b->w += w;
    b->u += u;
    b->n++;
}

/* one interval a -> b (g cycles; ha, hb, t: the small spheres' heights and T(ha)) */
static void interval(const struct scaling_snapshots *s, size_t a, double g, const double *ha,
                     const double *hb, const double *t, struct scaling_convection *c,
                     struct sums *z)
{
    const size_t N = s->n_particles;
    const double R = s->container_radius, *xa = s->position + 3 * N * a;
    struct band wall = {0}, axis = {0}, all = {0}, bins[SCALING_CONVECTION_MAX_BINS] = {{0}};
    for (size_t i = 0, m = 0; i < N; i++) {
        if (s->species[i] != 0)
            continue;
        double r = hypot(xa[3 * i] - s->axis[0], xa[3 * i + 1] - s->axis[1]);
        double u = (hb[m] - ha[m]) / g, w = (hb[m] - t[m]) / g;
        m++;
        band_add(&all, w, u);
        if (r > c->wall_r0)
            band_add(&wall, w, u);
        if (r < c->axis_r1)
            band_add(&axis, w, u);
        unsigned q = (unsigned)(r / R * c->n_bins);
        band_add(&bins[q < c->n_bins ? q : c->n_bins - 1], w, u); /* past the wall: the last */
    }
    c->n_intervals++;
    c->cycles_covered += g;
    c->n_wall += wall.n;
    c->n_axis += axis.n;
    acc_add(&z->bed, all.u / (double)all.n);
    if (wall.n) {
        acc_add(&z->wall, wall.w / (double)wall.n);
        acc_add(&z->wall_abs, wall.u / (double)wall.n);
    }
    if (axis.n) {
        acc_add(&z->axis, axis.w / (double)axis.n);
        acc_add(&z->axis_abs, axis.u / (double)axis.n);
    }
    if (wall.n && axis.n) {
        acc_add(&z->diff, axis.w / (double)axis.n - wall.w / (double)wall.n);
        acc_add(&z->diff_abs, axis.u / (double)axis.n - wall.u / (double)wall.n);
    }
    for (unsigned q = 0; q < c->n_bins; q++) {
        c->bin_n[q] += bins[q].n;
        if (bins[q].n)
            acc_add(&z->bins[q], bins[q].w / (double)bins[q].n);
    }
}

static void results(const struct sums *z, struct scaling_convection *c)
{
    double se;
    acc_get(&z->wall, &c->v_wall, &c->v_wall_se);
    acc_get(&z->axis, &c->v_axis, &c->v_axis_se);
    acc_get(&z->diff, &c->convection, &c->convection_se);
    acc_get(&z->bed, &c->v_bed, &c->v_bed_se);
    acc_get(&z->wall_abs, &c->v_wall_abs, &se);
    acc_get(&z->axis_abs, &c->v_axis_abs, &se);
    acc_get(&z->diff_abs, &c->convection_abs, &c->convection_abs_se);
    for (unsigned q = 0; q < c->n_bins; q++)
        acc_get(&z->bins[q], &c->bin_v[q], &c->bin_se[q]);
}

/* the mixing index at every frame; h and lay: N each, work: 2N */
static void mixing_all(const struct scaling_snapshots *s, struct scaling_convection *c,
                       double *mixing, double *h, double *lay, double *work)
{
    size_t m = 0;
    for (size_t i = 0; i < s->n_particles; i++)
        if (s->species[i] == 0)
            lay[m++] = s->layer[i];
    c->mixing_first = c->mixing_final = c->mixing_half_cycle = NAN;
    for (size_t f = 0; f < s->n_frames; f++) {
        double mi = mixing_of(h, lay, heights(s, f, h), work);
        if (mixing)
            mixing[f] = mi;
        if (f == 0)
            c->mixing_first = mi;
        if (f == s->n_frames - 1)
            c->mixing_final = mi;
        if (isnan(c->mixing_half_cycle) && mi >= 0.5)
            c->mixing_half_cycle = s->cycle[f];
    }
}

static void geometry(const struct scaling_snapshots *s, const struct scaling_convection_options *o,
                     struct scaling_convection *c)
{
    const double R = s->container_radius;
    c->wall_r0 = R - o->wall_band * s->d_s;
    c->axis_r1 = o->axis_band * R;
    c->n_bins = o->n_bins;
    for (unsigned b = 0; b < c->n_bins; b++) {
        c->bin_lo[b] = R * b / c->n_bins;
        c->bin_hi[b] = R * (b + 1) / c->n_bins;
    }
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
    geometry(s, options, c);
    const size_t N = s->n_particles;
    double *buf = malloc(4 * N * sizeof *buf); /* ha, hb, t, sorted */
    size_t *order = malloc(N * sizeof *order);
    if (!buf || !order) {
        free(buf);
        free(order);
        return scaling_fail_(err, SCALING_ERR_NOMEM, "convection: out of memory");
    }
    double *ha = buf, *hb = buf + N, *t = buf + 2 * N, *sorted = buf + 3 * N;
    /* transport over same-phase pairs: each frame from min_cycle on with the first later frame
     * a whole number of cycles on */
    struct sums z;
    memset(&z, 0, sizeof z);
    for (size_t a = 0; a < s->n_frames; a++) {
        double g = 0;
        size_t b = same_phase_after(s, options->phase_tol, a, &g);
        if (s->cycle[a] < options->min_cycle - options->phase_tol || b == s->n_frames)
            continue;
        size_t n = heights(s, a, ha);
        heights(s, b, hb);
        bed_map(ha, hb, n, order, sorted, t);
        interval(s, a, g, ha, hb, t, c, &z);
    }
    results(&z, c);
    /* the mixing: heights into ha, layers into hb, GSL's work in t and sorted */
    mixing_all(s, c, mixing, ha, hb, t);
    free(buf);
    free(order);
    return scaling_ok_(err);
}
