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
 */
#include <math.h>
#include <string.h>

#include "dem_internal.h"

static inline double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Rotate v about the unit axis k by angle phi (Rodrigues). */
static inline void rotate_axis(double *v, const double *k, double phi)
{
    double c = cos(phi), s = sin(phi), kv = dot3(k, v), kxv[3];
    cross3(k, v, kxv);
    for (int i = 0; i < 3; i++)
        v[i] = v[i] * c + kxv[i] * s + k[i] * kv * (1.0 - c);
}

/* Rotate v by the smallest rotation taking unit a to unit b: v' = c v + (a x b) x v +
 * (a x b)((a x b).v)/(1 + c), c = a.b. */
static inline void rotate_a_to_b(double *v, const double *a, const double *b)
{
    double c = dot3(a, b), axb[3], t[3];
    if (c <= -1.0 + 1e-12)
        return; /* cannot happen for a contact: the normal never flips within a step */
    cross3(a, b, axb);
    cross3(axb, v, t);
    double f = dot3(axb, v) / (1.0 + c);
    for (int i = 0; i < 3; i++)
        v[i] = c * v[i] + t[i] + axb[i] * f;
}

/* Inputs of one contact, in p's view. For a wall l_n = 0, inv_in = 0 and w_n = 0. */
struct contact_in {
    double n[3];     /* unit normal from p towards the neighbour / contact point */
    double overlap;  /* [cm] */
    double lp, ln;   /* levers [cm] */
    double u[3];     /* relative surface velocity of n with respect to p (predicted) */
    double vrot[3];  /* rolling velocity (predicted) */
    double twist;    /* (w_n - w_p).n (predicted) */
    double rc;       /* contact-circle radius [cm] */
    double mu;       /* reduced mass [g] */
    double inv_ip, inv_in; /* 1 / moments of inertia */
    double wsum[3];  /* w_p + w_n, half-step spins, for the frame rotation */
};

struct contact_out {
    double energy; /* elastic energy stored in the springs, k_n x^2/2 + k_t |S|^2/2 [erg] */
    double f[3];  /* force on p */
    double tp[3]; /* torque on p */
    double tn[3]; /* torque on n */
};

static inline void contact_law(const struct dem_pair_params *pr, double h, int64_t stamp,
                               bool first_eval, const struct contact_in *c,
                               struct dem_tangent_hist *hist, struct contact_out *o)
{
    const double *n = c->n;
    double sqmu = sqrt(c->mu);
    double un = dot3(c->u, n);
    /* event quadrature: the kick interval [lo, hi] around this evaluation, clipped to the
     * contact's estimated start and end and to what the previous kick already covered */
    bool has_hist = hist->stamp == stamp - 1;
    bool onset = !has_hist && !first_eval; /* contacts present at the start are not onsets */
    double x = c->overlap, xd = -un, lo = -0.5 * h, hi = 0.5 * h;
    if (onset && xd > 0 && x < xd * h)
        lo = -x / xd;
    if (has_hist && hist->claim > lo)
        lo = hist->claim;
    if (xd < 0 && x < -xd * h)
        hi = -x / xd;
    if (hi < lo)
        hi = lo;
    hist->claim = hi - h;
    double inv_h = 1.0 / h;
    double x_eff = (x * (hi - lo) + 0.5 * xd * (hi * hi - lo * lo)) * inv_h;
    double wd = (hi - lo) * inv_h;
    double fn = -pr->k_n * x_eff + pr->cn_fac * sqmu * un * wd; /* along n; < 0 repels p */
    double big_n = fabs(fn);
    o->energy = 0.5 * pr->k_n * x * x;
    for (int i = 0; i < 3; i++) {
        o->f[i] = fn * n[i];
        o->tp[i] = 0;
        o->tn[i] = 0;
    }
    if (pr->mu_s > 0) {
        double ut[3] = {c->u[0] - un * n[0], c->u[1] - un * n[1], c->u[2] - un * n[2]};
        double *s = hist->s;
        double ds = h;
        if (has_hist) {
            double navg[3] = {hist->n_old[0] + n[0], hist->n_old[1] + n[1],
                              hist->n_old[2] + n[2]};
            double len = sqrt(dot3(navg, navg));
            if (len > 0) {
                for (int i = 0; i < 3; i++)
                    navg[i] /= len;
                rotate_axis(s, navg, 0.5 * h * dot3(c->wsum, navg));
            }
            rotate_a_to_b(s, hist->n_old, n);
        } else {
            s[0] = s[1] = s[2] = 0;
            /* stretched since the estimated onset; a contact found at the start has no past */
            ds = onset ? -lo : 0;
        }
        for (int i = 0; i < 3; i++) {
            s[i] += ut[i] * ds;
            hist->n_old[i] = n[i];
        }
        hist->stamp = stamp;
        double ct = pr->ct_fac * sqmu, ft[3];
        for (int i = 0; i < 3; i++)
            ft[i] = pr->k_t * s[i] + ct * wd * ut[i];
        double cap = pr->mu_s * big_n;
        if (dot3(ft, ft) > cap * cap) {
            s[0] = s[1] = s[2] = 0;
            double ut_len = sqrt(dot3(ut, ut));
            double mag = ct * wd * ut_len < cap ? ct * wd * ut_len : cap;
            double scale = ut_len > 0 ? mag / ut_len : 0;
            for (int i = 0; i < 3; i++)
                ft[i] = scale * ut[i];
        }
        o->energy += 0.5 * pr->k_t * dot3(s, s);
        double nxf[3];
        cross3(n, ft, nxf);
        for (int i = 0; i < 3; i++) {
            o->f[i] += ft[i];
            o->tp[i] = c->lp * nxf[i];
            o->tn[i] = c->ln * nxf[i];
        }
    } else {
        hist->stamp = stamp;
    }
    if (pr->mu_r > 0) {
        double vr = sqrt(dot3(c->vrot, c->vrot));
        if (vr > 0) {
            double vh[3] = {c->vrot[0] / vr, c->vrot[1] / vr, c->vrot[2] / vr}, m[3];
            cross3(vh, n, m);
            double q = pr->mu_r * big_n;
            double dv = h * q * (c->lp * c->lp * c->inv_ip + c->ln * c->ln * c->inv_in);
            if (dv > vr)
                q *= vr / dv;
            for (int i = 0; i < 3; i++) {
                o->tp[i] += q * c->lp * m[i];
                o->tn[i] -= q * c->ln * m[i];
            }
        }
    }
    if (pr->mu_t > 0 && c->twist != 0) {
        double q = pr->mu_t * c->rc * big_n;
        double dw = h * q * (c->inv_ip + c->inv_in);
        double a = fabs(c->twist);
        if (dw > a)
            q *= a / dw;
        q = c->twist > 0 ? q : -q;
        for (int i = 0; i < 3; i++) {
            o->tp[i] += q * n[i];
            o->tn[i] -= q * n[i];
        }
    }
}

static inline void note_overlap(struct dem_world *w, double ratio, uint32_t i, uint32_t j,
                                int wall)
{
    if (ratio > w->max_overlap) {
        w->max_overlap = ratio;
        w->max_overlap_i = i;
        w->max_overlap_j = j;
        w->max_overlap_wall = wall;
    }
}

void dem_contacts_pp(struct dem_world *w)
{
    struct dem_particles *p = &w->p;
    const double h = w->cfg.dt;
    const int64_t stamp = (int64_t)w->step;
    size_t n_touch = 0;
    double energy = 0;
    for (size_t k = 0; k < w->pairs.n; k++) {
        uint32_t i = w->pairs.ij[k][0], j = w->pairs.ij[k][1];
        const double *xi = p->x[i], *xj = p->x[j];
        double rho[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
        double d2 = dot3(rho, rho), rs = xi[3] + xj[3];
        if (d2 >= rs * rs)
            continue;
        n_touch++;
        double dist = sqrt(d2);
        struct contact_in c;
        double inv_d = 1.0 / dist;
        for (int a = 0; a < 3; a++)
            c.n[a] = rho[a] * inv_d;
        c.overlap = rs - dist;
        double si = xi[3], sj = xj[3];
        c.lp = (si * si - sj * sj + d2) * 0.5 * inv_d;
        c.ln = dist - c.lp;
        const double *vi = p->vp[i], *vj = p->vp[j], *wi = p->wp[i], *wj = p->wp[j];
        double wixn[3], wjxn[3];
        cross3(wi, c.n, wixn);
        cross3(wj, c.n, wjxn);
        for (int a = 0; a < 3; a++) {
            c.u[a] = vj[a] - vi[a] - c.ln * wjxn[a] - c.lp * wixn[a];
            c.vrot[a] = c.lp * wixn[a] - c.ln * wjxn[a];
            c.wsum[a] = p->w[i][a] + p->w[j][a];
        }
        c.twist = (wj[0] - wi[0]) * c.n[0] + (wj[1] - wi[1]) * c.n[1] + (wj[2] - wi[2]) * c.n[2];
        double rc2 = si * si - c.lp * c.lp;
        c.rc = rc2 > 0 ? sqrt(rc2) : 0;
        c.mu = p->m[i] * p->m[j] / (p->m[i] + p->m[j]);
        c.inv_ip = p->inv_i[i];
        c.inv_in = p->inv_i[j];
        const struct dem_pair_params *pr = &w->pp[p->material[i]][p->material[j]];
        struct contact_out o;
        contact_law(pr, h, stamp, w->first_eval, &c, &w->pairs.hist[k], &o);
        energy += o.energy;
        for (int a = 0; a < 3; a++) {
            p->f[i][a] += o.f[a];
            p->f[j][a] -= o.f[a];
            p->t[i][a] += o.tp[a];
            p->t[j][a] += o.tn[a];
        }
        note_overlap(w, c.overlap / (si < sj ? si : sj), i, j, -1);
    }
    w->n_contacts = n_touch;
    w->elastic_energy = energy;
}

/* Closest point of wall wl (at offset off) to a particle at x with radius s: returns the
 * distance d from the centre to the contact point and the unit normal from the centre towards
 * it, or d = INFINITY when the wall is out of reach. */
static inline double wall_geometry(const struct dem_wall *wl, const double *off, const double *x,
                                   double s, double *n)
{
    double o[3] = {wl->point[0] + off[0], wl->point[1] + off[1], wl->point[2] + off[2]};
    double r[3] = {x[0] - o[0], x[1] - o[1], x[2] - o[2]};
    const double *a = wl->normal;
    switch (wl->kind) {
    case DEM_WALL_PLANE: {
        double dd = dot3(r, a);
        if (dd >= s)
            return INFINITY;
        for (int k = 0; k < 3; k++)
            n[k] = -a[k];
        return dd;
    }
    case DEM_WALL_CYLINDER: {
        double ra = dot3(r, a);
        double rp[3] = {r[0] - ra * a[0], r[1] - ra * a[1], r[2] - ra * a[2]};
        double rho = sqrt(dot3(rp, rp));
        if (rho <= wl->radius - s || rho == 0)
            return INFINITY;
        for (int k = 0; k < 3; k++)
            n[k] = rp[k] / rho;
        return wl->radius - rho;
    }
    case DEM_WALL_BOWL: {
        double dist = sqrt(dot3(r, r));
        if (dist <= wl->radius - s || dist == 0)
            return INFINITY;
        for (int k = 0; k < 3; k++)
            n[k] = r[k] / dist;
        if (dot3(n, a) * wl->radius > wl->cap)
            return INFINITY;
        return wl->radius - dist;
    }
    }
    return INFINITY;
}

void dem_contacts_pw(struct dem_world *w)
{
    struct dem_particles *p = &w->p;
    const double h = w->cfg.dt;
    const int64_t stamp = (int64_t)w->step;
    size_t n_touch = 0;
    double energy = 0;
    for (size_t wi = 0; wi < w->cfg.n_walls; wi++) {
        const struct dem_wall *wl = &w->cfg.walls[wi];
        const double *off = w->wall_off[wi], *vw = w->wall_vel[wi];
        struct dem_tangent_hist *hist = w->wall_hist + wi * p->cap;
        double wf[3] = {0, 0, 0};
        for (size_t i = 0; i < p->n; i++) {
            const double *x = p->x[i];
            double s = x[3];
            struct contact_in c;
            double d = wall_geometry(wl, off, x, s, c.n);
            if (!(d < s))
                continue;
            n_touch++;
            c.overlap = s - d;
            c.lp = d;
            c.ln = 0;
            const double *v = p->vp[i], *wp = p->wp[i];
            double wxn[3];
            cross3(wp, c.n, wxn);
            for (int a = 0; a < 3; a++) {
                c.u[a] = vw[a] - v[a] - d * wxn[a];
                c.vrot[a] = d * wxn[a];
                c.wsum[a] = p->w[i][a];
            }
            c.twist = -dot3(wp, c.n);
            double rc2 = s * s - d * d;
            c.rc = rc2 > 0 ? sqrt(rc2) : 0;
            c.mu = p->m[i];
            c.inv_ip = p->inv_i[i];
            c.inv_in = 0;
            const struct dem_pair_params *pr = &w->pw[p->material[i]][wi];
            struct contact_out o;
            contact_law(pr, h, stamp, w->first_eval, &c, &hist[i], &o);
            energy += o.energy;
            for (int a = 0; a < 3; a++) {
                p->f[i][a] += o.f[a];
                p->t[i][a] += o.tp[a];
                wf[a] -= o.f[a];
            }
            note_overlap(w, c.overlap / s, (uint32_t)i, UINT32_MAX, (int)wi);
        }
        memcpy(w->wall_force[wi], wf, sizeof wf);
    }
    w->n_wall_contacts = n_touch;
    w->elastic_energy += energy;
}
