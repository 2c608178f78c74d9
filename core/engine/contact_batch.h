/* SPDX-License-Identifier: MIT
 * Private layout shared by contact.c and the per-instruction-set kernels (contact_kernels.h):
 * the structure-of-arrays batch a kernel computes, the arguments of a block of work and the
 * per-block results that contact.c combines in a fixed order (so the sums do not depend on how
 * many threads ran the blocks). */
#ifndef REGOLITH_CONTACT_BATCH_H
#define REGOLITH_CONTACT_BATCH_H

#include "dem_internal.h"

#define DEM_BATCH 32       /* lanes of one batch */
#define DEM_PAIR_BLOCK 1024 /* list pairs per block of work */
#define DEM_PART_BLOCK 128 /* particles per block of work */

/* Flags: which terms any pair of the world needs (bit 0 tangential, 1 rolling, 2 twisting). */
#define DEM_TERM_TANG 1u
#define DEM_TERM_ROLL 2u
#define DEM_TERM_TWIST 4u

/* clang-format off */
#define DEM_LANES(X) double X[DEM_BATCH]
struct dem_batch {
    int n;
    /* gathered particle rows (particle-particle) */
    DEM_LANES(xix); DEM_LANES(xiy); DEM_LANES(xiz); DEM_LANES(si);
    DEM_LANES(xjx); DEM_LANES(xjy); DEM_LANES(xjz); DEM_LANES(sj);
    DEM_LANES(vix); DEM_LANES(viy); DEM_LANES(viz);
    DEM_LANES(vjx); DEM_LANES(vjy); DEM_LANES(vjz);
    DEM_LANES(wix); DEM_LANES(wiy); DEM_LANES(wiz);
    DEM_LANES(wjx); DEM_LANES(wjy); DEM_LANES(wjz);
    DEM_LANES(mi); DEM_LANES(mj);
    /* contact inputs (contact_law.h's struct dem_law_contact, one array per field) */
    DEM_LANES(nx); DEM_LANES(ny); DEM_LANES(nz); DEM_LANES(ov); DEM_LANES(lp); DEM_LANES(ln);
    DEM_LANES(ux); DEM_LANES(uy); DEM_LANES(uz); DEM_LANES(vrx); DEM_LANES(vry); DEM_LANES(vrz);
    DEM_LANES(twist); DEM_LANES(rc); DEM_LANES(mu); DEM_LANES(inv_ip); DEM_LANES(inv_in);
    DEM_LANES(wsx); DEM_LANES(wsy); DEM_LANES(wsz);
    /* pair parameters */
    DEM_LANES(k_n); DEM_LANES(k_t); DEM_LANES(cn_fac); DEM_LANES(ct_fac);
    DEM_LANES(mu_s); DEM_LANES(mu_r); DEM_LANES(mu_t);
    /* history in and out */
    DEM_LANES(sx); DEM_LANES(sy); DEM_LANES(sz); DEM_LANES(ox); DEM_LANES(oy); DEM_LANES(oz);
    DEM_LANES(claim);
    int64_t has_hist[DEM_BATCH]; /* the contact touched at the previous evaluation */
    double pad_[4]; /* transposed stores of a last partial group of 4 may reach here */
    /* outputs: force on p, torques on p and n */
    DEM_LANES(fx); DEM_LANES(fy); DEM_LANES(fz);
    DEM_LANES(tpx); DEM_LANES(tpy); DEM_LANES(tpz); DEM_LANES(tnx); DEM_LANES(tny);
    DEM_LANES(tnz);
};
/* clang-format on */
#undef DEM_LANES

/* A wall at the evaluation time: origin with the motion offset, axis, velocity. */
struct dem_kernel_wall {
    enum dem_wall_kind kind;
    double o[3], a[3], v[3];
    double radius, cap;
};

struct dem_kernel_args {
    struct dem_particles *p;
    const uint32_t (*ij)[2];
    struct dem_tangent_hist *hist;
    struct dem_tangent_hist *wall_hist; /* [n_walls][cap] */
    size_t cap;
    /* per contact of a pair block (at the block's first pair index + its rank among the
     * block's touching pairs): the pair, the force on i, the torques on i and on j */
    uint32_t *cpair;
    double (*cf)[4];
    double (*cti)[4], (*ctj)[4];
    const struct dem_pair_params (*pp)[DEM_MAX_MATERIALS];
    const struct dem_pair_params (*pw)[DEM_MAX_WALLS];
    size_t n_walls;
    unsigned flags_pp, flags_pw;
    double h;
    int first, kick;
    int scatter; /* pairs add straight into f, t; else they fill cpair, cf, ... (test_golden) */
    int single_material; /* one material: the pair parameters are the same for every lane */
    /* written by the master every step, read by the particle blocks: kept off the lines the
     * pair kernels read (a line written on one core and read on another costs ~0.5 us here) */
    char pad_[64];
    double g[3];
    struct dem_kernel_wall walls[DEM_MAX_WALLS];
    /* the wall candidates (struct dem_contact_index): wall wi's are used while cand_m[wi] > 0,
     * i.e. its list exists and the wall moves only along its axis (dem_forces_fields) */
    const uint32_t *cand, *cand_off;
    size_t cand_n, cand_nb; /* strides: particles, blocks + 1 */
    double cand_m[DEM_MAX_WALLS];
    int cand_ax[DEM_MAX_WALLS];
};

struct dem_block_result {
    size_t k0; /* pair blocks: the first list pair (its contact rows start there) */
    double max_overlap;
    uint32_t max_i, max_j;
    int max_wall;
    size_t n_touch, n_wall_touch;
    size_t n_rows; /* pair blocks: the contact rows written (from the block's first pair on) */
    int bad;
    double dmax2;
    double wall_force[DEM_MAX_WALLS][3];
};

/* stamp: the step the evaluation belongs to (histories touched now carry it). */
struct dem_kernels {
    const char *name;
    void (*pairs)(const struct dem_kernel_args *a, size_t k0, size_t k1, int64_t stamp,
                  struct dem_block_result *res);
    void (*particles)(const struct dem_kernel_args *a, size_t i0, size_t i1, int64_t stamp,
                      int fuse, struct dem_block_result *res, double box[6]);
    void (*drift)(const struct dem_kernel_args *a, size_t i0, size_t i1, double box[6]);
};

#define DEM_KERNEL_DECL(isa)                                                                       \
    void dem_kernel_pairs_##isa(const struct dem_kernel_args *a, size_t k0, size_t k1,             \
                                int64_t stamp, struct dem_block_result *res);                      \
    void dem_kernel_particles_##isa(const struct dem_kernel_args *a, size_t i0, size_t i1,         \
                                    int64_t stamp, int fuse, struct dem_block_result *res,         \
                                    double box[6]);                                                \
    void dem_kernel_drift_##isa(const struct dem_kernel_args *a, size_t i0, size_t i1,             \
                                double box[6]);
DEM_KERNEL_DECL(portable)
DEM_KERNEL_DECL(avx2)
DEM_KERNEL_DECL(avx512)

/* The kernels for an instruction set: "portable" (SSE2, any x86-64), "avx2", "avx512", or NULL
 * for the best this CPU runs (REGOLITH_ISA in the environment overrides). NULL if the CPU cannot
 * run the one asked for. */
const struct dem_kernels *dem_kernels_get(const char *isa);

#endif
