/* SPDX-License-Identifier: MIT
 * Contact forces and torques: the soft-sphere law of Schwartz, Richardson & Michel (2012, S12)
 * as PKDGRAV implements it, for particle-particle and particle-wall contacts.
 *
 * For particle p and neighbour n (a wall has infinite mass and radius and does not spin):
 *   rho = x_n - x_p, n = rho/|rho|, overlap x = s_p + s_n - |rho|                 S12 eq. 2
 *   levers l_p = (s_p^2 - s_n^2 + |rho|^2)/(2|rho|), l_n = |rho| - l_p          S12 eqs. 9-10
 *   u = (v_n - v_p) - l_n (w_n x n) - l_p (w_p x n)      (S12 eq. 8 with PKDGRAV's sign)
 *   u_n = (u.n) n, u_t = u - u_n                                               S12 eqs. 11-12
 *   F_N = -k_n x n + C_n u_n     (total normal force never clipped)       S12 eqs. 3, 13, 16
 *   S <- R(n_old -> n) R_navg((h/2)(w_p + w_n).n_avg) S + u_t h               S12 eq. 7, 2.2
 *   F_T = k_t S + C_t u_t; if |F_T| > mu_s |F_N|: S = 0, F_T = min(mu_s|F_N|, C_t|u_t|) t
 *                                                        S12 eqs. 18-19, PKDGRAV slip rule
 *   torque on p: l_p n x F_T, on n: l_n n x F_T                                  S12 sec. 2.4
 *   rolling: v_rot = l_p (w_p x n) - l_n (w_n x n),
 *            M_p = mu_r l_p |F_N| (v_rot^ x n), M_n = -mu_r l_n |F_N| (v_rot^ x n)   S12 eq. 20
 *   twisting: M_p = mu_t r_c |F_N| sign((w_n - w_p).n) n, M_n = -M_p,
 *             r_c = sqrt(s_p^2 - l_p^2)                                             S12 eq. 21
 * Force on p: F_N + F_T; on n: -(F_N + F_T).
 *
 * Damping uses the predicted velocities and spins v + h a of the previous step (S12 sec. 2,
 * PKDGRAV vPred/wPred), which keeps the scheme second order in dt: a dashpot evaluated with
 * half-step velocities (velocity-Verlet codes) is first order, and at M14's 31 steps per
 * contact costs several per cent of restitution; with predicted velocities the error is ~0.4 %.
 * The tangential frame rotation uses the half-step spins, as PKDGRAV does.
 *
 * Event quadrature at contact onset and end. A leapfrog kick at time t applies F(t) over the
 * interval [t - h/2, t + h/2]. The dashpot force jumps from 0 to C_n xdot when a contact begins
 * and from C_n xdot to 0 when it ends (the normal force is not clipped), so a plain scheme
 * gains or loses up to half a step of dashpot impulse at each end, depending on where the event
 * falls between steps: a first-order error of up to 3 % in restitution at 31 steps per contact.
 * Here the first kick of a new contact covers [t - tau_on, t + h/2] with tau_on = x / xdot (the
 * estimated onset, when it is less than a step ago), the last kick of a separating contact
 * covers [.., t + tau_off] with tau_off = x / |xdot| (the estimated end, when less than a step
 * ahead), and a kick never re-covers time the previous kick of the same contact covered. Over
 * the interval [lo, hi] the overlap is taken as linear, x(s) = x + xdot s, so the kick uses
 *   spring  k_n [x (hi - lo) + xdot (hi^2 - lo^2)/2] / h,   dashpot  C_n u_n (hi - lo) / h
 * (and C_t u_t (hi - lo)/h). In mid-contact [lo, hi] = [-h/2, h/2] and this is the ordinary
 * kick. Measured (tests/core/test_normal_impact.c): worst restitution error at M14's dt falls
 * from ~3 % to ~0.5 % and the error converges at second order.
 *
 * Guards against friction reversing the motion it opposes (PKDGRAV's limiter, in impulse form):
 * one step of rolling torque changes v_rot by h mu_r |F_N| (l_p^2/I_p + l_n^2/I_n) along -v_rot^;
 * if that exceeds |v_rot| the torque is scaled to cancel v_rot exactly. Twisting likewise, with
 * h mu_t r_c |F_N| (1/I_p + 1/I_n) against |(w_n - w_p).n|.
 * Each term is skipped entirely when its coefficient is zero (mu_s = 0: no tangential force).
 *
 * How it runs (speed, issue 7). The law is written once, term by term, as scalar functions in
 * contact_law.h; the batched kernels of contact_kernels.h call them per lane and are compiled
 * for SSE2, AVX2 and AVX-512 (contact_portable.c, contact_avx2.c, contact_avx512.c), chosen at
 * run time; all three give the scalar functions' bits (tests/core/test_golden.c). One
 * evaluation is two passes of fixed-size blocks:
 *   pairs:     each block of DEM_PAIR_BLOCK list pairs finds its touching pairs and computes
 *              them in branch-free batches, whose results are added straight into f and t in
 *              pair order (or, for tests/core/test_golden.c, go to a row per contact);
 *   particles: each block of DEM_PART_BLOCK particles adds the walls in order, then the second
 *              half kick (and, fused, the next step's first half kick and drift).
 * The per-block results (largest overlap, counts, wall forces) are combined in block order.
 * A team of threads runs the same kernels, each on its copy of a slab (domain.c): the same
 * bits on any number of threads. The elastic energy is a diagnostic and is computed on request
 * (dem_contacts_elastic_energy) from the positions and the histories.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contact_batch.h"
#include "contact_law.h"

static const struct dem_kernels kernels[] = {
    {"portable", dem_kernel_pairs_portable, dem_kernel_particles_portable,
     dem_kernel_drift_portable},
    {"avx2", dem_kernel_pairs_avx2, dem_kernel_particles_avx2, dem_kernel_drift_avx2},
    {"avx512", dem_kernel_pairs_avx512, dem_kernel_particles_avx512, dem_kernel_drift_avx512},
};

static int cpu_runs(int k)
{
    __builtin_cpu_init();
    if (k == 1)
        return __builtin_cpu_supports("avx2");
    if (k == 2)
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx512vl");
    return 1;
}

const struct dem_kernels *dem_kernels_get(const char *isa)
{
    if (!isa)
        isa = getenv("REGOLITH_ISA");
    if (isa && *isa) {
        for (int k = 0; k < 3; k++)
            if (!strcmp(isa, kernels[k].name))
                return cpu_runs(k) ? &kernels[k] : NULL;
    }
    for (int k = 2; k >= 0; k--)
        if (cpu_runs(k))
            return &kernels[k];
    return &kernels[0];
}

const char *dem_world_isa(const struct dem_world *w)
{
    const struct dem_kernels *k = w->kern ? w->kern : dem_kernels_get(NULL);
    return k ? k->name : "unsupported";
}

static unsigned term_flags(const struct dem_pair_params *pr)
{
    return (pr->mu_s > 0 ? DEM_TERM_TANG : 0u) | (pr->mu_r > 0 ? DEM_TERM_ROLL : 0u) |
           (pr->mu_t > 0 ? DEM_TERM_TWIST : 0u);
}

void dem_contact_index_free(struct dem_contact_index *x)
{
    free(x->cpair);
    free(x->cf);
    free(x->cti);
    free(x->ctj);
    free(x->pres);
    free(x->qres);
    free(x->dbox);
    free(x->cand);
    free(x->cand_off);
    memset(x, 0, sizeof *x);
}

/* The unit axis a is coordinate axis k (+ or -, the other two components exactly 0): k, else -1. */
static int axis_of(const double a[3])
{
    for (int k = 0; k < 3; k++)
        if (a[(k + 1) % 3] == 0 && a[(k + 2) % 3] == 0)
            return k;
    return -1;
}

/* Wall candidates (the kernels' wall tests only for particles near a wall): for each cylinder
 * whose axis is a coordinate axis, the particles whose rebuild position x0 lies within
 * m = 2 skin of touching it, i.e. not (rho <= R - s - m). Such a wall moving only along its
 * axis keeps each particle's distance from the axis a function of the particle's position
 * alone; a particle that moved by less than m across the axis since the rebuild (the block's
 * displacement box bounds it, contact_kernels.h) and was not a candidate cannot touch it:
 * rho <= rho0 + |dx_perp| < R - s. So the kernels test only the candidates of such a block
 * and find the same touching particles, in the same order, as the full test. A NaN x0 makes a
 * particle a candidate. Rows x0[0 .. n) in blocks of DEM_PART_BLOCK: wall wi's candidates of
 * block b are cand[wi * n + cand_off[wi * (nb + 1) + b] ...] (world's rows, or a slab's copy). */
void dem_wall_candidates(const struct dem_world *w, const double (*x0)[4], size_t n,
                         uint32_t *cand, uint32_t *cand_off, double *cand_m, int *cand_ax)
{
    const size_t nbq = (n + DEM_PART_BLOCK - 1) / DEM_PART_BLOCK;
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++) {
        const struct dem_wall *wl = &w->cfg.walls[wi];
        cand_m[wi] = 0;
        const int k = axis_of(wl->normal);
        if (wl->kind != DEM_WALL_CYLINDER || k < 0 || !(w->skin > 0) || !cand)
            continue;
        const double m = 2 * w->skin, R = wl->radius;
        /* moving along its axis only (the kernels use the list only then), the wall's offset
         * across the axis is 0: rho is taken from the wall's point whatever its motion now */
        const double *o = wl->point;
        uint32_t *c = cand + wi * n, *off = cand_off + wi * (nbq + 1);
        size_t nc = 0;
        for (size_t b = 0; b < nbq; b++) {
            off[b] = (uint32_t)nc;
            size_t i1 = (b + 1) * DEM_PART_BLOCK < n ? (b + 1) * DEM_PART_BLOCK : n;
            for (size_t i = b * DEM_PART_BLOCK; i < i1; i++) {
                struct dem_vec3 pr;
                const double rho = dem_law_cylinder_rho(o, wl->normal, x0[i], &pr);
                c[nc] = (uint32_t)i;
                nc += !(rho <= R - x0[i][3] - m);
            }
        }
        off[nbq] = (uint32_t)nc;
        cand_m[wi] = m;
        cand_ax[wi] = k;
    }
}

static void wall_candidates(struct dem_world *w)
{
    struct dem_contact_index *x = &w->index;
    dem_wall_candidates(w, (const double(*)[4])w->p.x0, w->p.n, x->cand, x->cand_off, x->cand_m,
                        x->cand_ax);
}

enum dem_status dem_pairlist_reindex(struct dem_world *w)
{
    struct dem_contact_index *x = &w->index;
    const struct dem_pairlist *pl = &w->pairs;
    size_t n = w->p.n, np = pl->n;
    size_t nb_p = (np + DEM_PAIR_BLOCK - 1) / DEM_PAIR_BLOCK + 1;
    size_t nb_q = (n + DEM_PART_BLOCK - 1) / DEM_PART_BLOCK + 1;
    int fail = 0;
    x->cpair = dem_grow(x->cpair, &x->cap_cpair, np + 1, sizeof *x->cpair, &fail);
    x->cf = dem_grow(x->cf, &x->cap_cf, np + 1, sizeof *x->cf, &fail);
    x->cti = dem_grow(x->cti, &x->cap_cti, np + 1, sizeof *x->cti, &fail);
    x->ctj = dem_grow(x->ctj, &x->cap_ctj, np + 1, sizeof *x->ctj, &fail);
    x->pres = dem_grow(x->pres, &x->cap_pres, nb_p, sizeof *x->pres, &fail);
    x->qres = dem_grow(x->qres, &x->cap_qres, nb_q, sizeof *x->qres, &fail);
    const size_t old_dbox = x->cap_dbox;
    x->dbox = dem_grow(x->dbox, &x->cap_dbox, nb_q, sizeof *x->dbox, &fail);
    if (x->cap_dbox > old_dbox) /* a box never drifted is no displacement (wall candidates) */
        memset(x->dbox + old_dbox, 0, (x->cap_dbox - old_dbox) * sizeof *x->dbox);
    size_t nw = w->cfg.n_walls ? w->cfg.n_walls : 1;
    x->cand = dem_grow(x->cand, &x->cap_cand, nw * (n ? n : 1), sizeof *x->cand, &fail);
    x->cand_off = dem_grow(x->cand_off, &x->cap_cand_off, nw * nb_q, sizeof *x->cand_off, &fail);
    if (fail)
        return dem_set_error(w->err, DEM_ERR_NOMEM, "contact index: out of memory for %zu pairs",
                             np);
    if (w->args)
        w->args->p = NULL; /* the kernels' arguments point into the old arrays */
    x->ij = pl->ij;
    x->n_pairs = np;
    x->n = n;
    x->nb_pairs = (np + DEM_PAIR_BLOCK - 1) / DEM_PAIR_BLOCK;
    x->nb_parts = (n + DEM_PART_BLOCK - 1) / DEM_PART_BLOCK;
    wall_candidates(w);
    return DEM_OK;
}

/* The world's walls and gravity at w->time (its fields; the jolt sequence advances). */
void dem_world_advance_fields(struct dem_world *w)
{
    for (size_t i = 0; i < w->cfg.n_walls; i++)
        dem_motion_eval(&w->cfg.walls[i].motion, w->time, w->wall_off[i], w->wall_vel[i]);
    dem_gravity_state_eval(&w->grav, w->time, w->g_now);
}

/* Gravity and the walls at the evaluation time (w's fields). */
void dem_forces_fields(const struct dem_world *w, struct dem_kernel_args *a)
{
    dem_forces_fields_at(w, a, w->g_now, (const double(*)[3])w->wall_off,
                         (const double(*)[3])w->wall_vel);
}

/* The same for gravity g and wall offsets and velocities off, vel (domain.c: a thread's own). */
void dem_forces_fields_at(const struct dem_world *w, struct dem_kernel_args *a, const double g[3],
                          const double (*off)[3], const double (*vel)[3])
{
    for (int k = 0; k < 3; k++)
        a->g[k] = g[k];
    for (size_t i = 0; i < w->cfg.n_walls; i++) {
        const struct dem_wall *wl = &w->cfg.walls[i];
        struct dem_kernel_wall *kw = &a->walls[i];
        kw->kind = wl->kind;
        for (int k = 0; k < 3; k++) {
            kw->o[k] = wl->point[k] + off[i][k];
            kw->a[k] = wl->normal[k];
            kw->v[k] = vel[i][k];
        }
        kw->radius = wl->radius;
        kw->cap = wl->cap;
        /* the candidates hold while the wall moves only along its axis */
        const struct dem_motion *mo = &wl->motion;
        const int k = w->index.cand_ax[i];
        const int axial = mo->kind == DEM_MOTION_STATIC ||
                          (mo->direction[(k + 1) % 3] == 0 && mo->direction[(k + 2) % 3] == 0);
        a->cand_m[i] = axial ? w->index.cand_m[i] : 0;
        a->cand_ax[i] = k;
    }
    a->cand = w->index.cand;
    a->cand_off = w->index.cand_off;
    a->cand_n = w->p.n;
    a->cand_nb = w->index.nb_parts + 1;
}

/* The kernels' arguments: rebuilt in full when the pair list changed, otherwise only what
 * moves with time (gravity, walls). */
enum dem_status dem_forces_prepare(struct dem_world *w, struct dem_kernel_args *a, int kick)
{
    struct dem_contact_index *x = &w->index;
    if (x->ij != w->pairs.ij || x->n_pairs != w->pairs.n || x->n != w->p.n || !w->kern) {
        enum dem_status s = dem_pairlist_reindex(w);
        if (s)
            return s;
    }
    if (!w->kern && !(w->kern = dem_kernels_get(NULL)))
        w->kern = dem_kernels_get(""); /* REGOLITH_ISA asks for more than the CPU has */
    if (a->ij != (const uint32_t(*)[2])w->pairs.ij || a->cf != x->cf || a->cpair != x->cpair ||
        a->hist != w->pairs.hist || a->wall_hist != w->wall_hist || a->p != &w->p) {
        unsigned fpp = 0, fpw = 0;
        for (size_t m = 0; m < w->cfg.n_materials; m++) {
            for (size_t q = 0; q < w->cfg.n_materials; q++)
                fpp |= term_flags(&w->pp[m][q]);
            for (size_t q = 0; q < w->cfg.n_walls; q++)
                fpw |= term_flags(&w->pw[m][q]);
        }
        *a = (struct dem_kernel_args){
            .p = &w->p,
            .ij = (const uint32_t(*)[2])w->pairs.ij,
            .hist = w->pairs.hist,
            .wall_hist = w->wall_hist,
            .cap = w->p.cap,
            .cpair = x->cpair,
            .cf = x->cf,
            .cti = x->cti,
            .ctj = x->ctj,
            .pp = (const struct dem_pair_params(*)[DEM_MAX_MATERIALS])w->pp,
            .pw = (const struct dem_pair_params(*)[DEM_MAX_WALLS])w->pw,
            .n_walls = w->cfg.n_walls,
            .flags_pp = fpp,
            .flags_pw = fpw,
            .h = w->cfg.dt,
            .single_material = w->cfg.n_materials == 1,
            .scatter = 1,
        };
    }
    a->flags_pw = 0;
    for (size_t m = 0; m < w->cfg.n_materials; m++)
        for (size_t q = 0; q < w->cfg.n_walls; q++)
            a->flags_pw |= term_flags(&w->pw[m][q]);
    /* written only on change: the pair kernels of other threads may be reading them */
    if (a->first != (int)w->first_eval)
        a->first = w->first_eval;
    if (a->kick != kick)
        a->kick = kick;
    dem_forces_fields(w, a);
    return DEM_OK;
}

/* The diagnostics of an evaluation on the world's own rows (step.c, the team of one): the
 * results of its n_pres pair blocks pres, then of the particle blocks (walls), combined in
 * block order. Returns 1 if a particle block saw a non-finite value. */
int dem_forces_combine(struct dem_world *w, const struct dem_block_result *pres, size_t n_pres)
{
    struct dem_contact_index *x = &w->index;
    w->max_overlap = 0;
    w->max_overlap_i = w->max_overlap_j = 0;
    w->max_overlap_wall = -1;
    w->n_contacts = 0;
    w->n_wall_contacts = 0;
    memset(w->wall_force, 0, sizeof w->wall_force);
    int bad = 0;
    for (int pass = 0; pass < 2; pass++) {
        size_t nb = pass ? x->nb_parts : n_pres;
        const struct dem_block_result *r = pass ? x->qres : pres;
        for (size_t b = 0; b < nb; b++) {
            if (r[b].max_overlap > w->max_overlap) {
                w->max_overlap = r[b].max_overlap;
                w->max_overlap_i = r[b].max_i;
                w->max_overlap_j = r[b].max_j;
                w->max_overlap_wall = r[b].max_wall;
            }
            w->n_contacts += r[b].n_touch;
            w->n_wall_contacts += r[b].n_wall_touch;
            bad |= r[b].bad;
            if (pass)
                for (size_t i = 0; i < w->cfg.n_walls; i++)
                    for (int k = 0; k < 3; k++)
                        w->wall_force[i][k] += r[b].wall_force[i][k];
        }
    }
    return bad;
}

/* Closest point of wall wl (at offset off) to a particle at x with radius s (diagnostics):
 * the kernels' distance (contact_law.h), with the wall where the kernels see it. */
static double wall_distance(const struct dem_wall *wl, const double *off, const double *x, double s)
{
    double o[3] = {wl->point[0] + off[0], wl->point[1] + off[1], wl->point[2] + off[2]};
    struct dem_vec3 n;
    return dem_law_wall_distance(wl->kind, o, wl->normal, wl->radius, wl->cap, x, s, &n);
}

double dem_contacts_elastic_energy(const struct dem_world *w)
{
    const struct dem_particles *p = &w->p;
    const int64_t stamp = (int64_t)w->step;
    double e = 0;
    for (size_t k = 0; k < w->pairs.n; k++) {
        uint32_t i = w->pairs.ij[k][0], j = w->pairs.ij[k][1];
        const double *xi = p->x[i], *xj = p->x[j];
        double r[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
        double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2], rs = xi[3] + xj[3];
        if (d2 >= rs * rs)
            continue;
        const struct dem_pair_params *pr = &w->pp[p->material[i]][p->material[j]];
        double x = rs - sqrt(d2);
        e += 0.5 * pr->k_n * x * x;
        const struct dem_tangent_hist *hs = &w->pairs.hist[k];
        if (pr->mu_s > 0 && hs->stamp == stamp)
            e += 0.5 * pr->k_t * (hs->s[0] * hs->s[0] + hs->s[1] * hs->s[1] + hs->s[2] * hs->s[2]);
    }
    double ew = 0;
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++) {
        const struct dem_tangent_hist *hist = w->wall_hist + wi * p->cap;
        for (size_t i = 0; i < p->n; i++) {
            double s = p->x[i][3],
                   d = wall_distance(&w->cfg.walls[wi], w->wall_off[wi], p->x[i], s);
            if (!(d < s))
                continue;
            const struct dem_pair_params *pr = &w->pw[p->material[i]][wi];
            ew += 0.5 * pr->k_n * (s - d) * (s - d);
            const struct dem_tangent_hist *hs = &hist[i];
            if (pr->mu_s > 0 && hs->stamp == stamp)
                ew += 0.5 * pr->k_t *
                      (hs->s[0] * hs->s[0] + hs->s[1] * hs->s[1] + hs->s[2] * hs->s[2]);
        }
    }
    return e + ew;
}
