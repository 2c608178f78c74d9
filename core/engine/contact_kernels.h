/* SPDX-License-Identifier: MIT
 * The contact kernels, written once and compiled once per instruction set (contact_portable.c,
 * contact_avx2.c, contact_avx512.c include this file after choosing a target and defining
 * KERNEL_NAME). The law is contact_law.h's (S12 as PKDGRAV implements it, with event
 * quadrature; contact.c's comment has the whole model), called once per lane of a batch; here
 * it is arranged for speed:
 *
 * 1. Detection apart from computation. A block of list pairs is scanned for touching pairs
 *    (|x_j - x_i| < r_i + r_j) into a list; only those are computed.
 * 2. Batches. Touching contacts are gathered (AoS particle rows -> structure-of-arrays batch of
 *    DEM_BATCH lanes), then the geometry and the law run branch-free over the batch: every `if`
 *    of the law is a select, so the compiler vectorises the loop for the target's width.
 * 3. Same bits on every target. The code has no reassociation and the build has
 *    -ffp-contract=off, so each lane performs exactly the scalar operation sequence; sqrt and
 *    division are correctly rounded in SSE2, AVX2 and AVX-512 alike, and the rotation's sine and
 *    cosine come from dem_law_sincos (contact_law.h: plain arithmetic), not from libm.
 * 4. Terms whose coefficients are all zero in the world are not computed (flags).
 */
#ifndef KERNEL_NAME
#error "define KERNEL_NAME before including contact_kernels.h"
#endif

#include <immintrin.h>
#include <math.h>
#include <string.h>

#include "contact_batch.h"
#include "contact_law.h"

/* rows of 4 doubles as one value (GCC vector extension; SSE2 splits it in two halves, which
 * passes through no function boundary: everything here is inlined) */
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double v4d __attribute__((vector_size(32)));
typedef int64_t v4i __attribute__((vector_size(32)));

static inline v4d ld4(const double *r)
{
    v4d v;
    memcpy(&v, r, sizeof v);
    return v;
}

static inline void st4(double *r, v4d v)
{
    memcpy(r, &v, sizeof v);
}

#define KPASTE2(a, b) a##_##b
#define KPASTE(a, b) KPASTE2(a, b)
#define KFN(name) KPASTE(name, KERNEL_NAME)

/* The law over one batch: contact inputs -> forces and torques, history updated in place,
 * lane by lane (contact_law.h's dem_law_lane, the one composition of the law's terms, which
 * loads each input where a term needs it and stores the history as soon as it is known).
 * TANG, ROLL, TWIST are compile-time constants after inlining (one specialisation each). */
static inline __attribute__((always_inline)) void KFN(law)(struct dem_batch *restrict b, double h,
                                                           int first, int TANG, int ROLL, int TWIST)
{
    const double inv_h = 1.0 / h;
    const int n = b->n;
    for (int l = 0; l < n; l++)
        dem_law_lane(b, l, h, inv_h, first, TANG, ROLL, TWIST);
}

static void KFN(law_dispatch)(struct dem_batch *b, double h, int first, unsigned flags)
{
    /* clang-format off */
    switch (flags & 7u) {
    case 0: KFN(law)(b, h, first, 0, 0, 0); break;
    case 1: KFN(law)(b, h, first, 1, 0, 0); break;
    case 2: KFN(law)(b, h, first, 0, 1, 0); break;
    case 3: KFN(law)(b, h, first, 1, 1, 0); break;
    case 4: KFN(law)(b, h, first, 0, 0, 1); break;
    case 5: KFN(law)(b, h, first, 1, 0, 1); break;
    case 6: KFN(law)(b, h, first, 0, 1, 1); break;
    default: KFN(law)(b, h, first, 1, 1, 1); break;
    }
    /* clang-format on */
}

/* Particle-particle geometry over a gathered batch (raw rows in b->x*, v*, w*, m*): the
 * parts of dem_law_pair_geometry, each stored as soon as it is known. */
static inline void KFN(pp_geometry)(struct dem_batch *restrict b)
{
    const int n = b->n;
    for (int l = 0; l < n; l++) {
        const struct dem_law_normal g =
            dem_law_pair_normal((struct dem_vec3){b->xix[l], b->xiy[l], b->xiz[l]},
                                (struct dem_vec3){b->xjx[l], b->xjy[l], b->xjz[l]}, b->si[l],
                                b->sj[l]);
        b->nx[l] = g.n.x;
        b->ny[l] = g.n.y;
        b->nz[l] = g.n.z;
        b->ov[l] = g.ov;
        b->lp[l] = g.lp;
        b->ln[l] = g.ln;
        const struct dem_vec3 wi = {b->wix[l], b->wiy[l], b->wiz[l]};
        const struct dem_vec3 wj = {b->wjx[l], b->wjy[l], b->wjz[l]};
        const struct dem_vec3 ai = dem_vec3_cross(wi, g.n), aj = dem_vec3_cross(wj, g.n);
        const struct dem_vec3 u = dem_law_surface_velocity(
            (struct dem_vec3){b->vix[l], b->viy[l], b->viz[l]},
            (struct dem_vec3){b->vjx[l], b->vjy[l], b->vjz[l]}, ai, aj, g.lp, g.ln);
        b->ux[l] = u.x;
        b->uy[l] = u.y;
        b->uz[l] = u.z;
        const struct dem_vec3 vr = dem_law_rolling_velocity(ai, aj, g.lp, g.ln);
        b->vrx[l] = vr.x;
        b->vry[l] = vr.y;
        b->vrz[l] = vr.z;
        b->twist[l] = dem_law_relative_twist(wi, wj, g.n);
        b->rc[l] = dem_law_contact_radius(b->si[l], g.lp);
        double mi = b->mi[l], mj = b->mj[l];
        b->mu[l] = mi * mj / (mi + mj);
    }
}

static inline void KFN(load_params)(struct dem_batch *restrict b, int l,
                                    const struct dem_pair_params *pr)
{
    b->k_n[l] = pr->k_n;
    b->k_t[l] = pr->k_t;
    b->cn_fac[l] = pr->cn_fac;
    b->ct_fac[l] = pr->ct_fac;
    b->mu_s[l] = pr->mu_s;
    b->mu_r[l] = pr->mu_r;
    b->mu_t[l] = pr->mu_t;
}

static inline void KFN(load_hist)(struct dem_batch *restrict b, int l,
                                  const struct dem_tangent_hist *hs, int64_t stamp, int first)
{
    b->sx[l] = hs->s[0];
    b->sy[l] = hs->s[1];
    b->sz[l] = hs->s[2];
    b->ox[l] = hs->n_old[0];
    b->oy[l] = hs->n_old[1];
    b->oz[l] = hs->n_old[2];
    b->claim[l] = hs->claim;
    b->has_hist[l] = hs->stamp == stamp - 1;
    (void)first;
}

static inline void KFN(store_hist)(const struct dem_batch *restrict b, int l,
                                   struct dem_tangent_hist *hs, int64_t stamp, int tang)
{
    if (tang) {
        hs->s[0] = b->sx[l];
        hs->s[1] = b->sy[l];
        hs->s[2] = b->sz[l];
        hs->n_old[0] = b->ox[l];
        hs->n_old[1] = b->oy[l];
        hs->n_old[2] = b->oz[l];
    }
    hs->claim = b->claim[l];
    hs->stamp = stamp;
}

/* 4 x 4 transpose of rows (a0 a1 a2 a3), (b..), (c..), (d..) into columns (a0 b0 c0 d0), ...
 * Moves only, so exact; GCC turns the shuffles into the target's permutes. */
static inline void KFN(transpose4)(v4d r0, v4d r1, v4d r2, v4d r3, v4d *c0, v4d *c1, v4d *c2,
                                   v4d *c3)
{
#ifdef __clang__ /* the fuzzing build (tests/fuzz): clang's spelling of the same moves */
    v4d t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6), t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
    v4d t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
    *c0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    *c1 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    *c2 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    *c3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
#else
    const v4i lo = {0, 4, 2, 6}, hi = {1, 5, 3, 7}, f = {0, 1, 4, 5}, g = {2, 3, 6, 7};
    v4d t0 = __builtin_shuffle(r0, r1, lo), t1 = __builtin_shuffle(r0, r1, hi);
    v4d t2 = __builtin_shuffle(r2, r3, lo), t3 = __builtin_shuffle(r2, r3, hi);
    *c0 = __builtin_shuffle(t0, t2, f);
    *c1 = __builtin_shuffle(t1, t3, f);
    *c2 = __builtin_shuffle(t0, t2, g);
    *c3 = __builtin_shuffle(t1, t3, g);
#endif
}

/* The lanes of a comparison as 4 bits (movmskpd). */
static inline unsigned KFN(mask4)(v4i t)
{
#ifdef __AVX__
    return (unsigned)_mm256_movemask_pd((__m256d)t);
#else
    __m128d lo, hi;
    memcpy(&lo, &t, sizeof lo);
    memcpy(&hi, (const char *)&t + sizeof lo, sizeof hi);
    return (unsigned)(_mm_movemask_pd(lo) | _mm_movemask_pd(hi) << 2);
#endif
}

/* Lane-wise min and max (the displacement box; the overlap ratio's smaller radius):
 * a < b ? a : b and a > b ? a : b, which is exactly what vminpd / vmaxpd (minpd / maxpd) do, NaN
 * and signed zeros included (the second operand unless the comparison holds): one instruction,
 * not a select. */
static inline v4d KFN(vmin)(v4d a, v4d b)
{
#ifdef __AVX__
    return (v4d)_mm256_min_pd((__m256d)a, (__m256d)b);
#else
    v4i m = a < b;
    return (v4d)(((v4i)a & m) | ((v4i)b & ~m));
#endif
}

static inline v4d KFN(vmax)(v4d a, v4d b)
{
#ifdef __AVX__
    return (v4d)_mm256_max_pd((__m256d)a, (__m256d)b);
#else
    v4i m = a > b;
    return (v4d)(((v4i)a & m) | ((v4i)b & ~m));
#endif
}

/* Lane-wise sqrt, correctly rounded as sqrt() (vsqrtpd / sqrtpd). */
static inline v4d KFN(vsqrt)(v4d x)
{
#ifdef __AVX__
    return (v4d)_mm256_sqrt_pd((__m256d)x);
#else
    __m128d lo, hi;
    memcpy(&lo, &x, sizeof lo);
    memcpy(&hi, (const char *)&x + sizeof lo, sizeof hi);
    lo = _mm_sqrt_pd(lo);
    hi = _mm_sqrt_pd(hi);
    memcpy(&x, &lo, sizeof lo);
    memcpy((char *)&x + sizeof lo, &hi, sizeof hi);
    return x;
#endif
}

/* rows[idx[q]] for q = 0..3 -> four columns stored at d0 .. d3 (lanes l .. l+3) */
static inline void KFN(gather4)(const double (*rows)[4], const uint32_t *idx, double *d0,
                                double *d1, double *d2, double *d3)
{
    v4d c0, c1, c2, c3;
    KFN(transpose4)
    (ld4(rows[idx[0]]), ld4(rows[idx[1]]), ld4(rows[idx[2]]), ld4(rows[idx[3]]), &c0, &c1, &c2,
     &c3);
    st4(d0, c0);
    st4(d1, c1);
    st4(d2, c2);
    st4(d3, c3);
}

/* The results of a computed batch (pp_batch): forces and torques by MODE (0: straight into f
 * and t; 2: every contact to a row, for tests/core/test_golden.c), then the histories. MODE is a constant after inlining: each path is its own loop. */
static inline __attribute__((always_inline)) void KFN(pp_out)(const struct dem_kernel_args *a,
                                                              const struct dem_batch *restrict b,
                                                              const uint32_t *ks, size_t slot0,
                                                              int64_t stamp,
                                                              struct dem_block_result *res,
                                                              const int MODE)
{
    const struct dem_particles *p = a->p;
    const int n = b->n;
    const int tang = (int)(a->flags_pp & DEM_TERM_TANG);
    const double stamp_bits = ((union {
                                  int64_t i;
                                  double d;
                              }){.i = stamp})
                                  .d;
    const v4d zero = {0, 0, 0, 0}, stampv = {stamp_bits, stamp_bits, stamp_bits, stamp_bits};
    for (int l = 0; l < n; l += 4) {
        int m = n - l < 4 ? n - l : 4;
        v4d r[4];
        double(*rows[3])[4] = {a->cf, a->cti, a->ctj};
        const double *src[3][3] = {
            {b->fx, b->fy, b->fz}, {b->tpx, b->tpy, b->tpz}, {b->tnx, b->tny, b->tnz}};
        if (MODE == 0) {
            /* in pair order: for each particle its contacts arrive by ascending pair index
             * (domain.c: a thread's copy keeps that order) */
            v4d rf[4], ri[4], rj[4];
            KFN(transpose4)
            (ld4(b->fx + l), ld4(b->fy + l), ld4(b->fz + l), zero, &rf[0], &rf[1], &rf[2], &rf[3]);
            KFN(transpose4)
            (ld4(b->tpx + l), ld4(b->tpy + l), ld4(b->tpz + l), zero, &ri[0], &ri[1], &ri[2],
             &ri[3]);
            KFN(transpose4)
            (ld4(b->tnx + l), ld4(b->tny + l), ld4(b->tnz + l), zero, &rj[0], &rj[1], &rj[2],
             &rj[3]);
            for (int q = 0; q < m; q++) {
                uint32_t i = a->ij[ks[l + q]][0], j = a->ij[ks[l + q]][1];
                st4(p->f[i], ld4(p->f[i]) + rf[q]);
                st4(p->t[i], ld4(p->t[i]) + ri[q]);
                st4(p->f[j], ld4(p->f[j]) - rf[q]);
                st4(p->t[j], ld4(p->t[j]) + rj[q]);
            }
        } else {
            for (int o = 0; o < 3; o++) {
                KFN(transpose4)
                (ld4(src[o][0] + l), ld4(src[o][1] + l), ld4(src[o][2] + l), zero, &r[0], &r[1],
                 &r[2], &r[3]);
                for (int q = 0; q < m; q++)
                    st4(rows[o][slot0 + res->n_rows + (size_t)q], r[q]);
            }
            for (int q = 0; q < m; q++)
                a->cpair[slot0 + res->n_rows + (size_t)q] = ks[l + q];
            res->n_rows += (size_t)m;
        }
        if (tang) {
            v4d h[4], g2[4];
            KFN(transpose4)
            (ld4(b->sx + l), ld4(b->sy + l), ld4(b->sz + l), ld4(b->ox + l), &h[0], &h[1], &h[2],
             &h[3]);
            KFN(transpose4)
            (ld4(b->oy + l), ld4(b->oz + l), ld4(b->claim + l), stampv, &g2[0], &g2[1], &g2[2],
             &g2[3]);
            for (int q = 0; q < m; q++) {
                double *hr = (double *)(void *)&a->hist[ks[l + q]];
                st4(hr, h[q]);
                st4(hr + 4, g2[q]);
            }
        } else {
            for (int q = 0; q < m; q++) {
                struct dem_tangent_hist *hs = &a->hist[ks[l + q]];
                hs->claim = b->claim[l + q];
                hs->stamp = stamp;
            }
        }
    }
}

/* One batch of touching pairs ks[0 .. b->n): gather, geometry, law; then the results are added
 * straight into f and t in pair order (a->scatter), or all go to contact rows: the block's
 * rows are slot0 + res->n_rows onwards (cpair, cf, cti, ctj). */
static void KFN(pp_batch)(const struct dem_kernel_args *a, struct dem_batch *restrict b,
                          const uint32_t *ks, size_t slot0, int64_t stamp,
                          struct dem_block_result *res)
{
    const struct dem_particles *p = a->p;
    const int n = b->n;
    const int tang = (int)(a->flags_pp & DEM_TERM_TANG);
    double pad[4];
    for (int l = 0; l < n; l += 4) {
        uint32_t ii[4], jj[4], kk[4];
        for (int q = 0; q < 4; q++) {
            int lq = l + q < n ? l + q : n - 1; /* lanes past n repeat the last contact */
            kk[q] = ks[lq];
            ii[q] = a->ij[kk[q]][0];
            jj[q] = a->ij[kk[q]][1];
        }
        KFN(gather4)(p->x, ii, b->xix + l, b->xiy + l, b->xiz + l, b->si + l);
        KFN(gather4)(p->x, jj, b->xjx + l, b->xjy + l, b->xjz + l, b->sj + l);
        KFN(gather4)(p->vp, ii, b->vix + l, b->viy + l, b->viz + l, pad);
        KFN(gather4)(p->vp, jj, b->vjx + l, b->vjy + l, b->vjz + l, pad);
        KFN(gather4)(p->wp, ii, b->wix + l, b->wiy + l, b->wiz + l, pad);
        KFN(gather4)(p->wp, jj, b->wjx + l, b->wjy + l, b->wjz + l, pad);
        v4d c0, c1, c2, c3;
        KFN(transpose4)
        (ld4(p->w[ii[0]]) + ld4(p->w[jj[0]]), ld4(p->w[ii[1]]) + ld4(p->w[jj[1]]),
         ld4(p->w[ii[2]]) + ld4(p->w[jj[2]]), ld4(p->w[ii[3]]) + ld4(p->w[jj[3]]), &c0, &c1, &c2,
         &c3);
        st4(b->wsx + l, c0);
        st4(b->wsy + l, c1);
        st4(b->wsz + l, c2);
        if (tang) {
            const double(*h0)[4] = (const double(*)[4])(const void *)a->hist;
            uint32_t r0[4] = {2 * kk[0], 2 * kk[1], 2 * kk[2], 2 * kk[3]};
            uint32_t r1[4] = {r0[0] + 1, r0[1] + 1, r0[2] + 1, r0[3] + 1};
            KFN(gather4)(h0, r0, b->sx + l, b->sy + l, b->sz + l, b->ox + l);
            KFN(gather4)(h0, r1, b->oy + l, b->oz + l, b->claim + l, pad);
            /* the rows' 4th column is the stamp: has_hist = (stamp of the row == stamp - 1) */
            v4d sp;
            memcpy(&sp, pad, sizeof sp);
            const v4i prev = {stamp - 1, stamp - 1, stamp - 1, stamp - 1}, one = {1, 1, 1, 1};
            const v4i hh = ((v4i)sp == prev) & one;
            memcpy(b->has_hist + l, &hh, sizeof hh);
        }
        for (int q = 0; q < 4; q++) {
            int lq = l + q;
            uint32_t i = ii[q], j = jj[q];
            b->mi[lq] = p->m[i];
            b->mj[lq] = p->m[j];
            b->inv_ip[lq] = p->inv_i[i];
            b->inv_in[lq] = p->inv_i[j];
            if (!tang) { /* else gathered with the history rows above */
                const struct dem_tangent_hist *hs = &a->hist[kk[q]];
                b->claim[lq] = hs->claim;
                b->has_hist[lq] = hs->stamp == stamp - 1;
            }
        }
    }
    /* The geometry and the law run over whole groups of 4 lanes: the gathers above filled the
     * lanes past n with copies of the last contact, whose results are never used. A lane's
     * result does not depend on the lanes beside it, so this changes no bit; it only keeps the
     * last lanes out of the compiler's scalar remainder loop. */
    const int n4 = (n + 3) & ~3;
    if (!a->single_material) { /* else dem_kernel_pairs filled every lane once */
        for (int l = 0; l < n4; l++) {
            uint32_t k = ks[l < n ? l : n - 1], i = a->ij[k][0], j = a->ij[k][1];
            KFN(load_params)(b, l, &a->pp[p->material[i]][p->material[j]]);
        }
    }
    b->n = n4;
    KFN(pp_geometry)(b);
    KFN(law_dispatch)(b, a->h, a->first, a->flags_pp);
    b->n = n;
    if (a->scatter)
        KFN(pp_out)(a, b, ks, slot0, stamp, res, 0);
    else
        KFN(pp_out)(a, b, ks, slot0, stamp, res, 2);
    /* the largest overlap ratio, first lane first: four ratios at a time (the scalar division,
     * vmin being si < sj ? si : sj), and only a group with a lane above the running maximum
     * goes through the lanes in order; the maximum only grows, so the result is the same */
    int l = 0;
    for (; l + 4 <= n; l += 4) {
        const v4d ratio = ld4(b->ov + l) / KFN(vmin)(ld4(b->si + l), ld4(b->sj + l));
        const double mo = res->max_overlap;
        if (!KFN(mask4)(ratio > (v4d){mo, mo, mo, mo}))
            continue;
        for (int q = 0; q < 4; q++)
            if (ratio[q] > res->max_overlap) {
                uint32_t k = ks[l + q];
                res->max_overlap = ratio[q];
                res->max_i = a->ij[k][0];
                res->max_j = a->ij[k][1];
                res->max_wall = -1;
            }
    }
    for (; l < n; l++) {
        double si = b->si[l], sj = b->sj[l];
        double ratio = b->ov[l] / (si < sj ? si : sj);
        if (ratio > res->max_overlap) {
            uint32_t k = ks[l];
            res->max_overlap = ratio;
            res->max_i = a->ij[k][0];
            res->max_j = a->ij[k][1];
            res->max_wall = -1;
        }
    }
}

/* Pairs k0 .. k1 of the list: detect the touching ones and compute them in batches (see
 * pp_batch for where the results go; the block's contact rows start at k0). */
void KFN(dem_kernel_pairs)(const struct dem_kernel_args *a, size_t k0, size_t k1, int64_t stamp,
                           struct dem_block_result *res)
{
    const struct dem_particles *p = a->p;
    uint32_t touch[DEM_PAIR_BLOCK];
    size_t nt = 0;
    *res = (struct dem_block_result){.max_overlap = 0, .max_wall = -1};
    const double (*restrict X)[4] = (const double (*)[4])p->x;
    const uint32_t (*restrict ij)[2] = a->ij;
    size_t k = k0;
    /* four pairs at a time: row differences and sums, transposed to columns; the lanes do the
     * operations of the remainder loop below exactly (x_j - x_i; r_i + r_j == r_j + r_i) */
    for (; k + 4 <= k1; k += 4) {
        v4d d[4];
        /* x_j - x_i in lanes 0..2, r_j + r_i in lane 3 (clang, the fuzzing build, spells the
         * same move __builtin_shufflevector) */
#ifndef __clang__
        const v4i pick = {0, 1, 2, 7};
#endif
        for (int q = 0; q < 4; q++) {
            v4d xi = ld4(X[ij[k + (size_t)q][0]]), xj = ld4(X[ij[k + (size_t)q][1]]);
#ifdef __clang__
            d[q] = __builtin_shufflevector(xj - xi, xj + xi, 0, 1, 2, 7);
#else
            d[q] = __builtin_shuffle(xj - xi, xj + xi, pick);
#endif
        }
        v4d dx, dy, dz, rs;
        KFN(transpose4)(d[0], d[1], d[2], d[3], &dx, &dy, &dz, &rs);
        unsigned m = KFN(mask4)(dx * dx + dy * dy + dz * dz < rs * rs);
        if (!m) /* most groups: ~5 % of the list pairs touch in a shaken bed */
            continue;
        for (int q = 0; q < 4; q++) {
            touch[nt] = (uint32_t)(k + (size_t)q);
            nt += (m >> q) & 1u;
        }
    }
    for (; k < k1; k++) {
        uint32_t i = a->ij[k][0], j = a->ij[k][1];
        const double *xi = p->x[i], *xj = p->x[j];
        double rx = xj[0] - xi[0], ry = xj[1] - xi[1], rz = xj[2] - xi[2];
        double rs = xi[3] + xj[3];
        int t = rx * rx + ry * ry + rz * rz < rs * rs;
        touch[nt] = (uint32_t)k;
        nt += (size_t)t;
    }
    res->n_touch = nt;
    struct dem_batch b;
    if (a->single_material && nt) /* the same parameters in every lane of every batch */
        for (int l = 0; l < DEM_BATCH; l++)
            KFN(load_params)(&b, l, &a->pp[0][0]);
    for (size_t s = 0; s < nt; s += DEM_BATCH) {
        b.n = (int)(nt - s < DEM_BATCH ? nt - s : DEM_BATCH);
        KFN(pp_batch)(a, &b, touch + s, k0, stamp, res);
    }
}


/* Distance from the centre x (radius s) to wall wl and the unit normal towards it
 * (dem_law_wall_distance: INFINITY when out of reach). */
static inline double KFN(wall_dist)(const struct dem_kernel_wall *wl, const double *x, double s,
                                    struct dem_vec3 *n)
{
    return dem_law_wall_distance(wl->kind, wl->o, wl->a, wl->radius, wl->cap, x, s, n);
}

static inline void KFN(box_store)(double box[6], v4d lo, v4d hi)
{
    for (int k = 0; k < 3; k++) {
        box[k] = lo[k];
        box[3 + k] = hi[k];
    }
}

/* The particle rows the kick and drift write, as restrict pointers. */
struct KFN(rows) {
    double (*restrict x)[4], (*restrict v)[4], (*restrict w)[4], (*restrict vp)[4],
        (*restrict wp)[4], (*restrict f)[4], (*restrict t)[4];
    const double (*restrict x0)[4];
    double h, hh;
};

static inline struct KFN(rows) KFN(rows_of)(const struct dem_kernel_args *a)
{
    struct dem_particles *p = a->p;
    return (struct KFN(rows)){p->x, p->v, p->w, p->vp, p->wp, p->f, p->t,
                              (const double (*)[4])p->x0, a->h, 0.5 * a->h};
}

/* Half kick of particle i from velocity v and spin om with accelerations acc, al, then drift,
 * predicted velocities, f and t cleared for the next evaluation, displacement box grown. Rows
 * of 4: the pads of v, w, f, t are 0, so x's 4th entry (the radius) is unchanged. */
static inline void KFN(kick_drift)(const struct KFN(rows) *r, size_t i, v4d v, v4d om, v4d acc,
                                   v4d al, v4d *lo, v4d *hi)
{
    const v4d zero = {0, 0, 0, 0};
    v += r->hh * acc;
    om += r->hh * al;
    st4(r->v[i], v);
    st4(r->w[i], om);
    v4d x = ld4(r->x[i]) + r->h * v;
    st4(r->x[i], x);
    st4(r->vp[i], v + r->hh * acc);
    st4(r->wp[i], om + r->hh * al);
    st4(r->f[i], zero);
    st4(r->t[i], zero);
    v4d dx = x - ld4(r->x0[i]);
    *lo = KFN(vmin)(dx, *lo);
    *hi = KFN(vmax)(dx, *hi);
}

/* Whether wall wi's candidates hold for the block whose displacement box since the rebuild is
 * box (lo[3], hi[3]): every particle moved less than cand_m across the axis, with a margin of
 * 1e-9 (R + cand_m) for the rounding of rho (a NaN box fails). */
static inline int KFN(cand_valid)(const struct dem_kernel_args *a, size_t wi, const double box[6])
{
    const int k = a->cand_ax[wi], j1 = (k + 1) % 3, j2 = (k + 2) % 3;
    const double l1 = fabs(box[j1]), h1 = fabs(box[3 + j1]), l2 = fabs(box[j2]),
                 h2 = fabs(box[3 + j2]);
    if (!(l1 + h1 + l2 + h2 < INFINITY)) /* NaN or infinite: test them all */
        return 0;
    const double m1 = l1 > h1 ? l1 : h1, m2 = l2 > h2 ? l2 : h2, mg = a->cand_m[wi];
    return sqrt(m1 * m1 + m2 * m2) < mg - 1e-9 * (a->walls[wi].radius + mg);
}

/* Lane l of a wall batch: particle i at distance d from the wall (moving with velocity vw), n
 * towards it; dem_law_wall_geometry's parts, each stored as soon as it is known. */
static inline __attribute__((always_inline)) void KFN(wall_lane)(struct dem_batch *restrict b,
                                                                 int l,
                                                                 const struct dem_particles *p,
                                                                 size_t i, double d,
                                                                 const double n[3],
                                                                 const double vw[3])
{
    const double s = p->x[i][3];
    const struct dem_vec3 nn = {n[0], n[1], n[2]};
    const struct dem_vec3 wp = dem_vec3_of(p->wp[i]);
    const struct dem_vec3 wxn = dem_vec3_cross(wp, nn);
    b->nx[l] = nn.x;
    b->ny[l] = nn.y;
    b->nz[l] = nn.z;
    b->ov[l] = s - d;
    b->lp[l] = d;
    b->ln[l] = 0;
    const struct dem_vec3 u =
        dem_law_wall_surface_velocity(dem_vec3_of(vw), dem_vec3_of(p->vp[i]), wxn, d);
    b->ux[l] = u.x;
    b->uy[l] = u.y;
    b->uz[l] = u.z;
    const struct dem_vec3 vr = dem_vec3_scale(d, wxn);
    b->vrx[l] = vr.x;
    b->vry[l] = vr.y;
    b->vrz[l] = vr.z;
    b->wsx[l] = p->w[i][0];
    b->wsy[l] = p->w[i][1];
    b->wsz[l] = p->w[i][2];
    b->twist[l] = dem_law_wall_twist(wp, nn);
    b->rc[l] = dem_law_contact_radius(s, d);
    b->mu[l] = p->m[i];
}

/* Particles i0 .. i1, whose f and t already hold their pair contacts: add the walls in order,
 * then (if kick) the second half kick and the finiteness probe, then (if fuse) the next step's
 * first half kick and drift (dem_kernel_drift's arithmetic, box of the displacements in box). */
void KFN(dem_kernel_particles)(const struct dem_kernel_args *a, size_t i0, size_t i1,
                               int64_t stamp, int fuse, struct dem_block_result *res,
                               double box[6])
{
    struct dem_particles *p = a->p;
    *res = (struct dem_block_result){.max_overlap = 0, .max_wall = -1};
    /* walls, one after the other: detect in a loop, then batches of touching particles */
    struct dem_batch b;
    uint32_t touch[DEM_PART_BLOCK];
    double dist[DEM_PART_BLOCK], nrm[DEM_PART_BLOCK][3];
    for (size_t wi = 0; wi < a->n_walls; wi++) {
        const struct dem_kernel_wall *wl = &a->walls[wi];
        /* the touching ones listed in ascending order: four rows at a time, transposed to
         * columns, each lane doing the scalar test's operations (dem_law_plane_height and _out,
         * dem_law_cylinder_rho and _out) exactly; then the remainder one by one */
        size_t m = i1 - i0, nt = 0, qd = 0;
        const double o[3] = {wl->o[0], wl->o[1], wl->o[2]}, ax[3] = {wl->a[0], wl->a[1], wl->a[2]};
        const double R = wl->radius;
        if (wl->kind == DEM_WALL_CYLINDER && a->cand_m[wi] > 0 && KFN(cand_valid)(a, wi, box)) {
            /* only the block's candidates (contact.c, wall_candidates): the others cannot
             * touch; each tested as the loops below test it, in ascending order */
            const uint32_t *cl = a->cand + wi * a->cand_n;
            const uint32_t *off = a->cand_off + wi * a->cand_nb + i0 / DEM_PART_BLOCK;
            for (uint32_t c = off[0]; c < off[1]; c++) {
                const double *x = p->x[cl[c]];
                struct dem_vec3 pr;
                touch[nt] = cl[c];
                nt += (size_t)!dem_law_cylinder_out(dem_law_cylinder_rho(o, ax, x, &pr), R, x[3]);
            }
            qd = m;
        }
        if (wl->kind == DEM_WALL_PLANE || wl->kind == DEM_WALL_CYLINDER) {
            const int plane = wl->kind == DEM_WALL_PLANE;
            for (; qd + 4 <= m; qd += 4) {
                const double(*x)[4] = (const double(*)[4])p->x + i0 + qd;
                v4d cx, cy, cz, cs;
                KFN(transpose4)(ld4(x[0]), ld4(x[1]), ld4(x[2]), ld4(x[3]), &cx, &cy, &cz, &cs);
                v4d rx = cx - o[0], ry = cy - o[1], rz = cz - o[2];
                v4d ra = rx * ax[0] + ry * ax[1] + rz * ax[2];
                unsigned near;
                if (plane) {
                    near = ~KFN(mask4)(ra >= cs) & 15u; /* ra is the height */
                } else {
                    v4d px = rx - ra * ax[0], py = ry - ra * ax[1], pz = rz - ra * ax[2];
                    v4d rho = KFN(vsqrt)(px * px + py * py + pz * pz);
                    const v4d zero = {0, 0, 0, 0};
                    near = ~KFN(mask4)((rho <= R - cs) | (rho == zero)) & 15u;
                }
                if (!near) /* most groups touch nothing */
                    continue;
                for (unsigned l = 0; l < 4; l++) {
                    touch[nt] = (uint32_t)(i0 + qd + l);
                    nt += (near >> l) & 1u;
                }
            }
        }
        for (; qd < m; qd++) {
            const double *x = p->x[i0 + qd];
            int64_t far;
            if (wl->kind == DEM_WALL_PLANE) {
                far = dem_law_plane_out(dem_law_plane_height(o, ax, x), x[3]);
            } else if (wl->kind == DEM_WALL_CYLINDER) {
                struct dem_vec3 pr;
                far = dem_law_cylinder_out(dem_law_cylinder_rho(o, ax, x, &pr), R, x[3]);
            } else {
                struct dem_vec3 nn;
                far = !(KFN(wall_dist)(wl, x, x[3], &nn) < x[3]);
            }
            touch[nt] = (uint32_t)(i0 + qd);
            nt += (size_t)!far;
        }
        for (size_t t = 0; t < nt; t++) {
            size_t i = touch[t];
            struct dem_vec3 nn;
            dist[t] = KFN(wall_dist)(wl, p->x[i], p->x[i][3], &nn);
            nrm[t][0] = nn.x;
            nrm[t][1] = nn.y;
            nrm[t][2] = nn.z;
        }
        res->n_wall_touch += nt;
        struct dem_tangent_hist *hist = a->wall_hist + wi * a->cap;
        const double *vw = wl->v;
        double wf0 = 0, wf1 = 0, wf2 = 0;
        for (size_t s0 = 0; s0 < nt; s0 += DEM_BATCH) {
            b.n = (int)(nt - s0 < DEM_BATCH ? nt - s0 : DEM_BATCH);
            for (int l = 0; l < b.n; l++) {
                size_t q = s0 + (size_t)l, i = touch[q];
                KFN(wall_lane)(&b, l, p, i, dist[q], nrm[q], vw);
                b.inv_ip[l] = p->inv_i[i];
                b.inv_in[l] = 0;
                KFN(load_params)(&b, l, &a->pw[p->material[i]][wi]);
                KFN(load_hist)(&b, l, &hist[i], stamp, a->first);
            }
            KFN(law_dispatch)(&b, a->h, a->first, a->flags_pw);
            for (int l = 0; l < b.n; l++) {
                size_t i = touch[s0 + (size_t)l];
                KFN(store_hist)(&b, l, &hist[i], stamp, (int)(a->flags_pw & 1u));
                p->f[i][0] += b.fx[l];
                p->f[i][1] += b.fy[l];
                p->f[i][2] += b.fz[l];
                p->t[i][0] += b.tpx[l];
                p->t[i][1] += b.tpy[l];
                p->t[i][2] += b.tpz[l];
                wf0 -= b.fx[l];
                wf1 -= b.fy[l];
                wf2 -= b.fz[l];
                double ratio = b.ov[l] / p->x[i][3];
                if (ratio > res->max_overlap) {
                    res->max_overlap = ratio;
                    res->max_i = (uint32_t)i;
                    res->max_j = UINT32_MAX;
                    res->max_wall = (int)wi;
                }
            }
        }
        res->wall_force[wi][0] = wf0;
        res->wall_force[wi][1] = wf1;
        res->wall_force[wi][2] = wf2;
    }
    if (!a->kick)
        return;
    const double hh = 0.5 * a->h;
    const v4d g = {a->g[0], a->g[1], a->g[2], 0}, zero = {0, 0, 0, 0};
    double(*restrict X)[4] = p->x, (*restrict V)[4] = p->v, (*restrict W)[4] = p->w;
    double(*restrict F)[4] = p->f, (*restrict T)[4] = p->t;
    const double *restrict im = p->inv_m, *restrict ii = p->inv_i;
    v4d probe = zero;
    if (!fuse) {
        for (size_t i = i0; i < i1; i++) {
            v4d v = ld4(V[i]), w = ld4(W[i]);
            v += hh * (ld4(F[i]) * im[i] + g);
            w += hh * (ld4(T[i]) * ii[i]); /* as the fused kick below: same bits */
            st4(V[i], v);
            st4(W[i], w);
            probe += (ld4(X[i]) + v + w) * 0.0;
        }
    } else {
        const struct KFN(rows) r = KFN(rows_of)(a);
        v4d lo = {INFINITY, INFINITY, INFINITY, INFINITY}, hi = -lo;
        for (size_t i = i0; i < i1; i++) {
            v4d acc = ld4(F[i]) * im[i] + g;
            v4d al = ld4(T[i]) * ii[i];
            v4d v = ld4(V[i]) + hh * acc, om = ld4(W[i]) + hh * al; /* full step */
            probe += (ld4(X[i]) + v + om) * 0.0;
            KFN(kick_drift)(&r, i, v, om, acc, al, &lo, &hi); /* the next step's half kick */
        }
        KFN(box_store)(box, lo, hi);
    }
    double pr = probe[0] + probe[1] + probe[2] + probe[3];
    res->bad = pr == 0.0 ? 0 : 1;
}

/* First half kick, drift and predicted velocities for particles i0 .. i1; the box enclosing
 * their displacements since the last neighbour-list build, lo[0..2] and hi[0..2]. f and t are
 * left zero for the pair contacts of the next evaluation. */
void KFN(dem_kernel_drift)(const struct dem_kernel_args *a, size_t i0, size_t i1, double box[6])
{
    const struct dem_particles *p = a->p;
    const v4d g = {a->g[0], a->g[1], a->g[2], 0};
    const struct KFN(rows) r = KFN(rows_of)(a);
    v4d lo = {INFINITY, INFINITY, INFINITY, INFINITY}, hi = -lo;
    for (size_t i = i0; i < i1; i++) {
        v4d acc = ld4(p->f[i]) * p->inv_m[i] + g;
        v4d al = ld4(p->t[i]) * p->inv_i[i];
        KFN(kick_drift)(&r, i, ld4(p->v[i]), ld4(p->w[i]), acc, al, &lo, &hi);
    }
    KFN(box_store)(box, lo, hi);
}
