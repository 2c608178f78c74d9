/* SPDX-License-Identifier: MIT
 * Golden forces and torques, in two parts.
 *
 * 1. Kernels against the scalar law. A fixed, jittered cluster of 27 spheres (overlaps up to
 *    ~1 % of the radius, random velocities, spins and contact histories, half of them carried
 *    over from a previous evaluation) on a floor inside a cylinder and a bowl. Every batched
 *    kernel this CPU runs (portable, avx2, avx512) computes its particle-particle and
 *    particle-wall contacts for each of the 8 term combinations (tangential, rolling,
 *    twisting), at the first evaluation and a later one; the same contacts are computed one by
 *    one with the scalar law of core/contact_law.h called directly (geometry, dem_law_force).
 *    Tolerance: none. The kernels run the scalar functions' operations lane by lane
 *    (-ffp-contract=off, correctly rounded sqrt and division on every target), so every force,
 *    torque and history word must be the same bits (memcmp). A reference computed with h one
 *    ulp larger is checked to differ, so the comparison can fail.
 * 2. The recorded table. With every term on, the velocity and spin changes over five steps of
 *    the world (i.e. the forces and torques it applied) must match tests/core/golden_values.h
 *    to 1e-12 of the largest change, so that no change to the kernels, the law or the step
 *    (vectorised, threaded) can silently change the model. Run with --print to regenerate the
 *    table after a deliberate model change. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "dem.h"
#include "test.h"

/* core's private headers (the kernels' batch layout and the scalar law) */
#include "../../core/engine/contact_batch.h"
#include "../../core/engine/contact_law.h"

#include "golden_values.h"

#define N 27
#define NP (N * (N - 1) / 2)
#define NW 3

static int same_bits(const void *a, const void *b, size_t n)
{
    return memcmp(a, b, n) == 0;
}

/* The fixture: particles, all pairs i < j, contact histories, pair tables, walls. */
struct fixture {
    struct dem_particles p;
    uint32_t ij[NP][2];
    struct dem_tangent_hist hist[NP], whist[NW * N];
    struct dem_pair_params pp[DEM_MAX_MATERIALS][DEM_MAX_MATERIALS];
    struct dem_pair_params pw[DEM_MAX_MATERIALS][DEM_MAX_WALLS];
    struct dem_kernel_wall walls[NW];
    double h;
};

static double (*rows(void))[4]
{
    double(*r)[4] = dem_alloc_aligned(N * sizeof *r); /* 64-byte aligned, as the world's */
    memset(r, 0, N * sizeof *r);
    return r;
}

static void fixture_init(struct fixture *fx, int64_t stamp)
{
    memset(fx, 0, sizeof *fx);
    struct dem_particles *p = &fx->p;
    p->n = p->cap = N;
    p->x = rows(), p->v = rows(), p->w = rows(), p->vp = rows(), p->wp = rows();
    p->f = rows(), p->t = rows(), p->x0 = rows();
    p->m = calloc(N, sizeof *p->m);
    p->inv_m = calloc(N, sizeof *p->inv_m);
    p->inv_i = calloc(N, sizeof *p->inv_i);
    p->material = calloc(N, sizeof *p->material);
    fx->h = 1.851201e-6;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    for (int i = 0; i < N; i++) {
        int c[3] = {i % 3 - 1, i / 3 % 3 - 1, i / 9};
        double r = 0.5 * (1 + 0.02 * (gsl_rng_uniform(rng) - 0.5));
        for (int k = 0; k < 3; k++) {
            p->x[i][k] = c[k] * 0.99 + 0.004 * (gsl_rng_uniform(rng) - 0.5);
            p->v[i][k] = 20 * (gsl_rng_uniform(rng) - 0.5);
            p->w[i][k] = 40 * (gsl_rng_uniform(rng) - 0.5);
            p->vp[i][k] = p->v[i][k] + 0.5 * (gsl_rng_uniform(rng) - 0.5);
            p->wp[i][k] = p->w[i][k] + 1.0 * (gsl_rng_uniform(rng) - 0.5);
        }
        p->x[i][2] += 0.497;
        p->x[i][3] = r;
        p->m[i] = 4.0 / 3.0 * M_PI * r * r * r * 2.7;
        p->inv_m[i] = 1 / p->m[i];
        p->inv_i[i] = 1.0 / (0.4 * p->m[i] * r * r);
    }
    /* histories: half carried over from the previous evaluation (stamp - 1), with springs of
     * up to ~the Coulomb limit (so that some slip), normals near the pair's and claims inside
     * the step; the others stale (new contacts) with garbage the kernels must ignore */
    size_t k = 0;
    for (uint32_t i = 0; i < N; i++)
        for (uint32_t j = i + 1; j < N; j++, k++) {
            fx->ij[k][0] = i;
            fx->ij[k][1] = j;
        }
    for (size_t q = 0; q < NP + NW * N; q++) {
        struct dem_tangent_hist *hs = q < NP ? &fx->hist[q] : &fx->whist[q - NP];
        int carried = gsl_rng_uniform(rng) < 0.5;
        for (int c = 0; c < 3; c++) {
            hs->s[c] = 4e-5 * (gsl_rng_uniform(rng) - 0.5);
            hs->n_old[c] = gsl_rng_uniform(rng) - 0.5;
        }
        if (q < NP) { /* near the pair's normal */
            const double *xi = p->x[fx->ij[q][0]], *xj = p->x[fx->ij[q][1]];
            for (int c = 0; c < 3; c++)
                hs->n_old[c] = xj[c] - xi[c] + 0.02 * hs->n_old[c];
        }
        hs->claim = fx->h * (gsl_rng_uniform(rng) - 0.5);
        hs->stamp = carried ? stamp - 1 : INT64_MIN;
    }
    gsl_rng_free(rng);
    struct dem_material mat = {
        .eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7, .mu_r = 0.1, .mu_t = 0.05, .k_n = 2.261947e9};
    struct dem_material wmat = {
        .eps_n = 0.4, .eps_t = 0.6, .mu_s = 0.5, .mu_r = 0.2, .mu_t = 0.1, .k_n = 0};
    const struct dem_material pp = dem_material_mix(&mat, &mat),
                              pw = dem_material_wall_mix(&mat, &wmat);
    dem_pair_params_of(&pp, &fx->pp[0][0]);
    for (int wi = 0; wi < NW; wi++)
        dem_pair_params_of(&pw, &fx->pw[0][wi]);
    /* floor, cylinder (touching the corner columns), bowl (touching the lower corners);
     * the walls move */
    fx->walls[0] = (struct dem_kernel_wall){
        .kind = DEM_WALL_PLANE, .o = {0, 0, 0.001}, .a = {0, 0, 1}, .v = {0, 0, 3}};
    fx->walls[1] = (struct dem_kernel_wall){.kind = DEM_WALL_CYLINDER,
                                            .o = {0.002, 0, 0},
                                            .a = {0, 0, 1},
                                            .v = {1, -2, 0},
                                            .radius = 0.99 * M_SQRT2 + 0.497};
    fx->walls[2] = (struct dem_kernel_wall){.kind = DEM_WALL_BOWL,
                                            .o = {0, 0, 1.5},
                                            .a = {0, 0, 1},
                                            .v = {0, 0, -1},
                                            .radius = 2.0,
                                            .cap = 0.0};
}

static void fixture_free(struct fixture *fx)
{
    struct dem_particles *p = &fx->p;
    free(p->x), free(p->v), free(p->w), free(p->vp), free(p->wp), free(p->f), free(p->t);
    free(p->x0), free(p->m), free(p->inv_m), free(p->inv_i), free(p->material);
}

static struct dem_law_history history_of(const struct dem_tangent_hist *hs, int64_t stamp)
{
    return (struct dem_law_history){dem_vec3_of(hs->s), dem_vec3_of(hs->n_old), hs->claim,
                                    hs->stamp == stamp - 1};
}

/* The history row a kernel leaves after computing a contact (tangential history only with
 * the tangential term on). */
static void history_store(struct dem_tangent_hist *hs, const struct dem_law_history *lh,
                          int64_t stamp, int tang)
{
    if (tang) {
        hs->s[0] = lh->s.x, hs->s[1] = lh->s.y, hs->s[2] = lh->s.z;
        hs->n_old[0] = lh->n_old.x, hs->n_old[1] = lh->n_old.y, hs->n_old[2] = lh->n_old.z;
    }
    hs->claim = lh->claim;
    hs->stamp = stamp;
}

static int add3(double *acc, struct dem_vec3 v, double sign)
{
    acc[0] += sign * v.x, acc[1] += sign * v.y, acc[2] += sign * v.z;
    return 0;
}

/* One evaluation's pair contacts with kernel set kern vs the scalar law. Returns the number
 * of contacts compared; *bad counts words that differ. href: the scalar's history (in, out). */
static size_t compare_pairs(const struct dem_kernels *kern, struct fixture *fx, unsigned flags,
                            int first, int64_t stamp, double h_ref, size_t *bad)
{
    static uint32_t cpair[NP + 1];
    static double cf[NP + 1][4], cti[NP + 1][4], ctj[NP + 1][4];
    struct dem_tangent_hist href[NP];
    memcpy(href, fx->hist, sizeof href);
    struct dem_kernel_args a = {.p = &fx->p,
                                .ij = (const uint32_t(*)[2])fx->ij,
                                .hist = fx->hist,
                                .cap = N,
                                .cpair = cpair,
                                .cf = cf,
                                .cti = cti,
                                .ctj = ctj,
                                .pp = (const struct dem_pair_params(*)[DEM_MAX_MATERIALS])fx->pp,
                                .pw = (const struct dem_pair_params(*)[DEM_MAX_WALLS])fx->pw,
                                .n_walls = NW,
                                .flags_pp = flags,
                                .flags_pw = flags,
                                .h = fx->h,
                                .first = first,
                                .scatter = 0,
                                .single_material = 1};
    struct dem_block_result res;
    kern->pairs(&a, 0, NP, stamp, &res);
    const struct dem_particles *p = &fx->p;
    const int tang = flags & 1u, roll = (flags >> 1) & 1u, twist = (flags >> 2) & 1u;
    size_t c = 0;
    for (size_t k = 0; k < NP; k++) {
        uint32_t i = fx->ij[k][0], j = fx->ij[k][1];
        const double *xi = p->x[i], *xj = p->x[j];
        double rx = xj[0] - xi[0], ry = xj[1] - xi[1], rz = xj[2] - xi[2], rs = xi[3] + xj[3];
        if (!(rx * rx + ry * ry + rz * rz < rs * rs))
            continue;
        struct dem_law_contact ct = dem_law_pair_geometry(
            dem_vec3_of(xi), dem_vec3_of(xj), xi[3], xj[3], dem_vec3_of(p->vp[i]),
            dem_vec3_of(p->vp[j]), dem_vec3_of(p->wp[i]), dem_vec3_of(p->wp[j]), p->m[i], p->m[j]);
        struct dem_vec3 ws = {p->w[i][0] + p->w[j][0], p->w[i][1] + p->w[j][1],
                              p->w[i][2] + p->w[j][2]};
        struct dem_law_history lh = history_of(&href[k], stamp);
        struct dem_law_result r =
            dem_law_force(&ct, &fx->pp[0][0], lh, ws, p->inv_i[i], p->inv_i[j], h_ref, 1.0 / h_ref,
                          first, tang, roll, twist);
        history_store(&href[k], &r.hist, stamp, tang);
        double want[3][3] = {
            {r.f.x, r.f.y, r.f.z}, {r.tp.x, r.tp.y, r.tp.z}, {r.tn.x, r.tn.y, r.tn.z}};
        if (c >= res.n_touch || cpair[c] != k) {
            (*bad)++;
            c++;
            continue;
        }
        *bad += !same_bits(cf[c], want[0], sizeof want[0]);
        *bad += !same_bits(cti[c], want[1], sizeof want[1]);
        *bad += !same_bits(ctj[c], want[2], sizeof want[2]);
        c++;
    }
    *bad += c != res.n_touch;
    for (size_t k = 0; k < NP; k++)
        *bad += !same_bits(&href[k], &fx->hist[k], sizeof href[k]);
    return c;
}

/* One evaluation's wall contacts (no kick) with kern vs the scalar law, as compare_pairs. */
static size_t compare_walls(const struct dem_kernels *kern, struct fixture *fx, unsigned flags,
                            int first, int64_t stamp, double h_ref, size_t *bad)
{
    struct dem_tangent_hist href[NW * N];
    memcpy(href, fx->whist, sizeof href);
    struct dem_kernel_args a = {.p = &fx->p,
                                .ij = (const uint32_t(*)[2])fx->ij,
                                .hist = fx->hist,
                                .wall_hist = fx->whist,
                                .cap = N,
                                .pp = (const struct dem_pair_params(*)[DEM_MAX_MATERIALS])fx->pp,
                                .pw = (const struct dem_pair_params(*)[DEM_MAX_WALLS])fx->pw,
                                .n_walls = NW,
                                .flags_pp = flags,
                                .flags_pw = flags,
                                .h = fx->h,
                                .first = first,
                                .kick = 0,
                                .single_material = 1};
    memcpy(a.walls, fx->walls, sizeof fx->walls);
    struct dem_particles *p = &fx->p;
    memset(p->f, 0, N * sizeof p->f[0]);
    memset(p->t, 0, N * sizeof p->t[0]);
    struct dem_block_result res;
    double box[6];
    kern->particles(&a, 0, N, stamp, 0, &res, box);
    const int tang = flags & 1u, roll = (flags >> 1) & 1u, twist = (flags >> 2) & 1u;
    double f[N][4] = {{0}}, t[N][4] = {{0}};
    size_t n = 0;
    for (int wi = 0; wi < NW; wi++) {
        const struct dem_kernel_wall *wl = &fx->walls[wi];
        for (int i = 0; i < N; i++) {
            const double *x = p->x[i];
            struct dem_vec3 nrm;
            double d =
                dem_law_wall_distance(wl->kind, wl->o, wl->a, wl->radius, wl->cap, x, x[3], &nrm);
            if (wl->kind == DEM_WALL_BOWL ? !(d < x[3]) : d == INFINITY)
                continue;
            n++;
            struct dem_law_contact ct =
                dem_law_wall_geometry(d, nrm, x[3], p->m[i], dem_vec3_of(p->vp[i]),
                                      dem_vec3_of(p->wp[i]), dem_vec3_of(wl->v));
            struct dem_tangent_hist *hs = &href[wi * N + i];
            struct dem_law_history lh = history_of(hs, stamp);
            struct dem_law_result r =
                dem_law_force(&ct, &fx->pw[0][wi], lh, dem_vec3_of(p->w[i]), p->inv_i[i], 0, h_ref,
                              1.0 / h_ref, first, tang, roll, twist);
            history_store(hs, &r.hist, stamp, tang);
            add3(f[i], r.f, 1);
            add3(t[i], r.tp, 1);
        }
    }
    *bad += n != res.n_wall_touch;
    *bad += !same_bits(f, p->f, sizeof f);
    *bad += !same_bits(t, p->t, sizeof t);
    *bad += !same_bits(href, fx->whist, sizeof href);
    return n;
}

static void kernels_vs_scalar(void)
{
    const char *isa[] = {"portable", "avx2", "avx512"};
    int n_run = 0;
    for (int s = 0; s < 3; s++) {
        const struct dem_kernels *kern = dem_kernels_get(isa[s]);
        if (!kern) {
            printf("kernels %s: this CPU cannot run them (not compared)\n", isa[s]);
            continue;
        }
        n_run++;
        size_t n_pp = 0, n_pw = 0, bad = 0, bad_perturbed = 0;
        for (unsigned flags = 0; flags < 8; flags++)
            for (int first = 0; first < 2; first++) {
                struct fixture fx;
                const int64_t stamp = 41;
                fixture_init(&fx, stamp);
                n_pp += compare_pairs(kern, &fx, flags, first, stamp, fx.h, &bad);
                n_pw += compare_walls(kern, &fx, flags, first, stamp, fx.h, &bad);
                fixture_free(&fx);
                /* the comparison can fail: one ulp of h changes the reference */
                fixture_init(&fx, stamp);
                double h1 = nextafter(fx.h, 1.0);
                compare_pairs(kern, &fx, flags, first, stamp, h1, &bad_perturbed);
                compare_walls(kern, &fx, flags, first, stamp, h1, &bad_perturbed);
                fixture_free(&fx);
            }
        printf("kernels %s: %zu pair and %zu wall contacts over 8 term sets x 2 evaluations, "
               "%zu words differ from the scalar law (%zu with h one ulp off)\n",
               isa[s], n_pp, n_pw, bad, bad_perturbed);
        CHECK(n_pp >= 16 * 40 && n_pw >= 16 * 12);
        CHECK(bad == 0);
        CHECK(bad_perturbed > 0);
    }
    CHECK(n_run >= 1);
}

int main(int argc, char **argv)
{
    int print = argc > 1 && !strcmp(argv[1], "--print");
    if (!print)
        kernels_vs_scalar();
    double r = 0.5, m = 4.0 / 3.0 * M_PI * r * r * r * 2.7;
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = 1.851201e-6;
    cfg.materials[0] = (struct dem_material){
        .eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7, .mu_r = 0.1, .mu_t = 0.05, .k_n = 2.261947e9};
    cfg.n_walls = 2;
    cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_PLANE, .normal = {0, 0, 1}};
    cfg.walls[1] = (struct dem_wall){
        .kind = DEM_WALL_CYLINDER, .normal = {0, 0, 1}, .radius = 0.99 * M_SQRT2 + 0.497};
    cfg.gravity.g[2] = -980;
    struct dem_world *w = dem_world_create(N);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2024);
    for (int i = 0; i < N; i++) {
        int c[3] = {i % 3 - 1, i / 3 % 3 - 1, i / 9};
        struct dem_particle p = {
            .radius = r * (1 + 0.02 * (gsl_rng_uniform(rng) - 0.5)), .mass = m, .layer = -1};
        for (int k = 0; k < 3; k++) {
            p.x[k] = c[k] * 0.99 + 0.004 * (gsl_rng_uniform(rng) - 0.5);
            p.v[k] = 20 * (gsl_rng_uniform(rng) - 0.5);
            p.w[k] = 40 * (gsl_rng_uniform(rng) - 0.5);
        }
        p.x[2] += 0.497;
        CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    }
    gsl_rng_free(rng);
    struct dem_particles_view v = dem_world_particles(w);
    double v0[N][6];
    CHECK(dem_world_start(w, 0) == DEM_OK);
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++) {
            v0[i][k] = v.v[i][k];
            v0[i][3 + k] = v.w[i][k];
        }
    CHECK(dem_world_advance(w, 5) == DEM_OK);
    struct dem_diagnostics d;
    dem_world_diagnostics(w, &d);
    printf("contacts: %zu particle-particle, %zu particle-wall\n", d.n_contacts, d.n_wall_contacts);
    CHECK(d.n_contacts >= 40 && d.n_wall_contacts >= 12);
    v = dem_world_particles(w);
    double dv[N][6], scale = 0;
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++) {
            dv[i][k] = v.v[i][k] - v0[i][k];
            dv[i][3 + k] = v.w[i][k] - v0[i][3 + k];
            scale = fmax(scale, fabs(dv[i][k]));
        }
    if (print) {
        printf(
            "/* generated by test_core_golden --print */\nstatic const double golden[%d][6] = {\n",
            N);
        for (int i = 0; i < N; i++)
            printf("    {%a, %a, %a, %a, %a, %a},\n", dv[i][0], dv[i][1], dv[i][2], dv[i][3],
                   dv[i][4], dv[i][5]);
        printf("};\n");
        dem_world_free(w);
        return 0;
    }
    double worst_v = 0, worst_w = 0, scale_w = 0;
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++)
            scale_w = fmax(scale_w, fabs(golden[i][3 + k]));
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++) {
            worst_v = fmax(worst_v, fabs(dv[i][k] - golden[i][k]) / scale);
            worst_w = fmax(worst_w, fabs(dv[i][3 + k] - golden[i][3 + k]) / scale_w);
        }
    MEASURE("largest velocity-change deviation from the golden values", worst_v,
            "(of the largest)");
    MEASURE("largest spin-change deviation from the golden values", worst_w, "(of the largest)");
    CHECK(worst_v < 1e-12);
    CHECK(worst_w < 1e-12);
    dem_world_free(w);
    return test_exit();
}
