/* SPDX-License-Identifier: MIT
 * The contact law, one term per function: the soft-sphere model of Schwartz, Richardson &
 * Michel (2012, "S12") as PKDGRAV implements it (../shared/reference/physics.md, sections 2-5),
 * with the event quadrature of contact.c. Each function is pure (no state, no side effect: its
 * result returned, a second one, where there is one, through a pointer) and works on one
 * contact; the batched kernels (contact_kernels.h) call them once per lane inside their loops,
 * where the compiler inlines and vectorises them (the selects below are written `c ? a : b` so
 * that no term branches), and tests/core/test_golden.c calls them directly
 * (dem_law_pair_geometry, dem_law_wall_geometry, dem_law_force) as the scalar reference the
 * kernels must match bit for bit.
 *
 * Conventions: particle p and neighbour n (a wall: infinite mass and radius, no spin, lever
 * l_n = 0, 1/I_n = 0). n points from p towards n; u is the velocity of n's surface relative
 * to p's at the contact point; forces and torques are those on p unless named otherwise; the
 * force on n is minus the force on p. CGS units. Every operation here is in the order of the
 * law before it was split into functions (tests/core/golden_values.h, every recorded run):
 * reordering one, even (a + b) + c -> a + (b + c), changes bits of every run
 * (-ffp-contract=off keeps the compiler from fusing them).
 */
#ifndef REGOLITH_CONTACT_LAW_H
#define REGOLITH_CONTACT_LAW_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "contact_batch.h"

/* Forced inline: the vectoriser sees the whole law as one loop body. */
#define DEM_LAW static inline __attribute__((always_inline))

struct dem_vec3 {
    double x, y, z;
};

DEM_LAW struct dem_vec3 dem_vec3_of(const double *v)
{
    return (struct dem_vec3){v[0], v[1], v[2]};
}

DEM_LAW double dem_vec3_dot(struct dem_vec3 a, struct dem_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

DEM_LAW struct dem_vec3 dem_vec3_cross(struct dem_vec3 a, struct dem_vec3 b)
{
    return (struct dem_vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

DEM_LAW struct dem_vec3 dem_vec3_scale(double s, struct dem_vec3 a)
{
    return (struct dem_vec3){s * a.x, s * a.y, s * a.z};
}

/* c ? a : b, component-wise (a select, not a branch) */
DEM_LAW struct dem_vec3 dem_vec3_select(int64_t c, struct dem_vec3 a, struct dem_vec3 b)
{
    return (struct dem_vec3){c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

/* ---- geometry ----------------------------------------------------------------------------- */

/* What the law needs of one contact, from the geometry functions below. */
struct dem_law_contact {
    struct dem_vec3 n;    /* unit normal from p towards n */
    double ov;            /* overlap x [cm] (S12 eq. 2) */
    double lp, ln;        /* levers from the centres to the contact point [cm] (S12 eqs. 9-10) */
    struct dem_vec3 u;    /* relative surface velocity at the contact [cm/s] (S12 eq. 8) */
    struct dem_vec3 vrot; /* rolling velocity [cm/s] (S12 below eq. 20) */
    double twist;         /* relative spin about n, (w_n - w_p).n [rad/s] (S12 eq. 21) */
    double rc;            /* contact-circle radius [cm] (S12 eq. 21, PKDGRAV) */
    double mu;            /* reduced mass [g] (S12 eq. 15) */
};

/* Contact-circle radius r_c = sqrt(s^2 - l^2), 0 when l >= s (S12 eq. 21, PKDGRAV). The inner
 * select keeps a vector lane's square root off negative numbers. */
DEM_LAW double dem_law_contact_radius(double s, double l)
{
    double rc2 = s * s - l * l;
    return rc2 > 0 ? sqrt(rc2 > 0 ? rc2 : 0.0) : 0;
}

/* The normal, overlap and levers of two spheres (centres xi, xj, radii si, sj) touching:
 * rho = x_j - x_i, n = rho/|rho|, x = s_i + s_j - |rho| (S12 eq. 2);
 * l_p = (s_i^2 - s_j^2 + |rho|^2)/(2|rho|), l_n = |rho| - l_p (S12 eqs. 9-10). */
struct dem_law_normal {
    struct dem_vec3 n;
    double ov, lp, ln;
};

DEM_LAW struct dem_law_normal dem_law_pair_normal(struct dem_vec3 xi, struct dem_vec3 xj, double si,
                                                  double sj)
{
    double rx = xj.x - xi.x, ry = xj.y - xi.y, rz = xj.z - xi.z;
    double d2 = rx * rx + ry * ry + rz * rz;
    double rs = si + sj;
    double dist = sqrt(d2), inv_d = 1.0 / dist;
    double lp = (si * si - sj * sj + d2) * 0.5 * inv_d;
    return (struct dem_law_normal){{rx * inv_d, ry * inv_d, rz * inv_d}, rs - dist, lp, dist - lp};
}

/* The velocity of n's surface relative to p's at the contact point,
 * u = (v_n - v_p) - l_n (w_n x n) - l_p (w_p x n) (S12 eq. 8 with PKDGRAV's sign), given
 * ap = w_p x n and an = w_n x n. */
DEM_LAW struct dem_vec3 dem_law_surface_velocity(struct dem_vec3 vp, struct dem_vec3 vn,
                                                 struct dem_vec3 ap, struct dem_vec3 an, double lp,
                                                 double ln)
{
    return (struct dem_vec3){vn.x - vp.x - ln * an.x - lp * ap.x,
                             vn.y - vp.y - ln * an.y - lp * ap.y,
                             vn.z - vp.z - ln * an.z - lp * ap.z};
}

/* The rolling velocity v_rot = l_p (w_p x n) - l_n (w_n x n) (S12 below eq. 20), given
 * ap = w_p x n and an = w_n x n. */
DEM_LAW struct dem_vec3 dem_law_rolling_velocity(struct dem_vec3 ap, struct dem_vec3 an, double lp,
                                                 double ln)
{
    return (struct dem_vec3){lp * ap.x - ln * an.x, lp * ap.y - ln * an.y, lp * ap.z - ln * an.z};
}

/* The relative spin about the normal, (w_n - w_p).n (S12 eq. 21). */
DEM_LAW double dem_law_relative_twist(struct dem_vec3 wp, struct dem_vec3 wn, struct dem_vec3 n)
{
    return (wn.x - wp.x) * n.x + (wn.y - wp.y) * n.y + (wn.z - wp.z) * n.z;
}

/* Two spheres with masses mi, mj, predicted velocities vi, vj and spins wi, wj: the contact
 * (the functions above; mu = m_i m_j/(m_i + m_j), S12 eq. 15). */
DEM_LAW struct dem_law_contact dem_law_pair_geometry(struct dem_vec3 xi, struct dem_vec3 xj,
                                                     double si, double sj, struct dem_vec3 vi,
                                                     struct dem_vec3 vj, struct dem_vec3 wi,
                                                     struct dem_vec3 wj, double mi, double mj)
{
    struct dem_law_contact c;
    const struct dem_law_normal g = dem_law_pair_normal(xi, xj, si, sj);
    c.n = g.n;
    c.ov = g.ov;
    c.lp = g.lp;
    c.ln = g.ln;
    const struct dem_vec3 ai = dem_vec3_cross(wi, c.n), aj = dem_vec3_cross(wj, c.n);
    c.u = dem_law_surface_velocity(vi, vj, ai, aj, c.lp, c.ln);
    c.vrot = dem_law_rolling_velocity(ai, aj, c.lp, c.ln);
    c.twist = dem_law_relative_twist(wi, wj, c.n);
    c.rc = dem_law_contact_radius(si, c.lp);
    c.mu = mi * mj / (mi + mj);
    return c;
}

/* A sphere against a wall moving with velocity vw (the wall's mass and radius infinite, no
 * spin; S12 Appendix), the sphere's centre at distance d from the closest point, n towards it:
 * u = v_w - v - d (w x n), given a = w x n (S12 eq. 8 with l_p = d, l_n = 0). */
DEM_LAW struct dem_vec3 dem_law_wall_surface_velocity(struct dem_vec3 vw, struct dem_vec3 v,
                                                      struct dem_vec3 a, double d)
{
    return (struct dem_vec3){vw.x - v.x - d * a.x, vw.y - v.y - d * a.y, vw.z - v.z - d * a.z};
}

/* The relative spin about n against a wall, (0 - w).n (S12 eq. 21). */
DEM_LAW double dem_law_wall_twist(struct dem_vec3 w, struct dem_vec3 n)
{
    return -(w.x * n.x + w.y * n.y + w.z * n.z);
}

/* A sphere of radius s and mass m (predicted velocity v, spin wp) at distance d from the
 * closest point of a wall moving with velocity vw, n towards that point (dem_law_wall_distance):
 * the pair geometry with the wall's mass and radius infinite (S12 Appendix): x = s - d,
 * l_p = d, l_n = 0, u as above, v_rot = d (w x n), mu = m. */
DEM_LAW struct dem_law_contact dem_law_wall_geometry(double d, struct dem_vec3 n, double s,
                                                     double m, struct dem_vec3 v,
                                                     struct dem_vec3 wp, struct dem_vec3 vw)
{
    struct dem_law_contact c;
    const struct dem_vec3 a = dem_vec3_cross(wp, n);
    c.n = n;
    c.ov = s - d;
    c.lp = d;
    c.ln = 0;
    c.u = dem_law_wall_surface_velocity(vw, v, a, d);
    c.vrot = dem_vec3_scale(d, a);
    c.twist = dem_law_wall_twist(wp, n);
    c.rc = dem_law_contact_radius(s, d);
    c.mu = m;
    return c;
}

/* ---- walls: distance from a sphere's centre to the closest point of the surface ----------- */

/* Plane through o with unit normal a (pointing into the domain): the signed height of x. */
DEM_LAW double dem_law_plane_height(const double o[3], const double a[3], const double x[3])
{
    return (x[0] - o[0]) * a[0] + (x[1] - o[1]) * a[1] + (x[2] - o[2]) * a[2];
}

/* A sphere of radius s at height dd cannot touch the plane. */
DEM_LAW int64_t dem_law_plane_out(double dd, double s)
{
    return dd >= s;
}

/* Cylinder (inner surface) of axis a through o: distance of x from the axis, and x's
 * component p perpendicular to the axis. */
DEM_LAW double dem_law_cylinder_rho(const double o[3], const double a[3], const double x[3],
                                    struct dem_vec3 *p)
{
    double rx = x[0] - o[0], ry = x[1] - o[1], rz = x[2] - o[2];
    double ra = rx * a[0] + ry * a[1] + rz * a[2];
    *p = (struct dem_vec3){rx - ra * a[0], ry - ra * a[1], rz - ra * a[2]};
    return sqrt(p->x * p->x + p->y * p->y + p->z * p->z);
}

/* A sphere of radius s at distance rho from the axis cannot touch a cylinder of radius R (on
 * the axis the normal is undefined: never a contact there). */
DEM_LAW int64_t dem_law_cylinder_out(double rho, double radius, double s)
{
    return (rho <= radius - s) | (rho == 0);
}

/* Bowl of centre o, radius R, axis a (up) and rim plane at height cap above o: the inside of
 * the sphere up to the rim, continued above the rim by a vertical cylinder of the rim's radius
 * r_rim = sqrt(R^2 - cap^2) (so the bowl, like every container, is infinitely tall; a bed
 * thrown above the rim falls back inside it). For cap >= R the sphere is closed (no rim, no
 * cylinder). The surface has three pieces and the contact is with the nearest point of their
 * union, one contact, never two:
 *   cap      the radial projection o + R n of x, n = (x - o)/|x - o|, where n.a R <= cap;
 *            distance R - |x - o|
 *   cylinder x's own projection onto the cylinder, where (x - o).a >= cap; distance r_rim - rho
 *            (rho = distance of x from the axis)
 *   rim      the circle where they meet, nearest point o + cap a + r_rim p/rho (p = x's part
 *            perpendicular to the axis); distance |that point - x|
 * A piece's own nearest point is never farther than the rim (the rim lies on it), so the rim
 * wins only where neither projection is on its piece: under the lip of a bowl deeper than a
 * hemisphere (cap > 0). Ties go to the cap, then the cylinder. At the hemisphere (cap = 0,
 * r_rim = R exactly) the two pieces meet with the same tangent plane, and the rule is simply:
 * below the centre the sphere, at or above it the cylinder, with distance R - rho = R - |x - o|
 * on the seam itself (no gap, no double contact, the normal continuous). */
DEM_LAW double dem_law_bowl_distance(const double o[3], const double a[3], double radius, double cap,
                                     const double x[3], double s, struct dem_vec3 *n)
{
    double rx = x[0] - o[0], ry = x[1] - o[1], rz = x[2] - o[2];
    double dist = sqrt(rx * rx + ry * ry + rz * rz);
    double id = dist == 0 ? 1.0 : dist;
    *n = (struct dem_vec3){rx / id, ry / id, rz / id};
    double best = INFINITY;
    if ((dist != 0) & ((n->x * a[0] + n->y * a[1] + n->z * a[2]) * radius <= cap))
        best = radius - dist;
    if (cap < radius) {
        double ra = rx * a[0] + ry * a[1] + rz * a[2];
        struct dem_vec3 p = {rx - ra * a[0], ry - ra * a[1], rz - ra * a[2]};
        double rho = sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        if (rho != 0) {
            double rr = sqrt(radius * radius - cap * cap);
            struct dem_vec3 u = {p.x / rho, p.y / rho, p.z / rho};
            if (ra >= cap && rr - rho < best) {
                best = rr - rho;
                *n = u;
            }
            struct dem_vec3 q = {cap * a[0] + rr * u.x - rx, cap * a[1] + rr * u.y - ry,
                                 cap * a[2] + rr * u.z - rz};
            double dq = sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
            if (dq < best && dq > 0) {
                best = dq;
                *n = (struct dem_vec3){q.x / dq, q.y / dq, q.z / dq};
            }
        }
    }
    return best < s ? best : INFINITY;
}

/* The distance from the centre x of a sphere of radius s to the closest point of the wall
 * (kind, origin o with the motion offset, unit normal or axis a, radius, cap height), and the
 * unit normal n from the centre towards that point; INFINITY when the sphere is out of reach.
 * Plane: closest point x - dd a. Cylinder: on the radius through x. Bowl: the nearest point of
 * its cap, rim and the cylinder above the rim (dem_law_bowl_distance). */
DEM_LAW double dem_law_wall_distance(enum dem_wall_kind kind, const double o[3], const double a[3],
                                     double radius, double cap, const double x[3], double s,
                                     struct dem_vec3 *n)
{
    if (kind == DEM_WALL_PLANE) {
        double dd = dem_law_plane_height(o, a, x);
        *n = (struct dem_vec3){-a[0], -a[1], -a[2]};
        return dem_law_plane_out(dd, s) ? INFINITY : dd;
    }
    if (kind == DEM_WALL_CYLINDER) {
        struct dem_vec3 p;
        double rho = dem_law_cylinder_rho(o, a, x, &p);
        double irho = rho == 0 ? 1.0 : rho;
        *n = (struct dem_vec3){p.x / irho, p.y / irho, p.z / irho};
        return dem_law_cylinder_out(rho, radius, s) ? INFINITY : radius - rho;
    }
    return dem_law_bowl_distance(o, a, radius, cap, x, s, n);
}

/* ---- the law ------------------------------------------------------------------------------ */

/* The part of the step [t - h/2, t + h/2] this kick of a contact covers (event quadrature,
 * contact.c's comment; the kick-drift-kick leapfrog of S12 eq. 1 applies F(t) over it).
 * x: overlap, xd = dx/dt = -u.n; claim: the end of what the contact's previous kick covered,
 * relative to now; has_hist: the contact touched at the previous evaluation; onset: it began
 * since then (neither for contacts present at the first evaluation).
 *   lo = -x/xd if the contact began less than a step ago (x < xd h), else -h/2, and never
 *        before claim;  hi = -x/xd if it ends less than half a step ahead (x < -xd h), else
 *        h/2, and never before lo. */
struct dem_law_window {
    double lo, hi; /* [s] relative to the evaluation time */
    double wd;     /* (hi - lo)/h: the fraction of a step's impulse the dashpots deliver */
    double claim;  /* hi - h: the next evaluation's claim */
};

DEM_LAW struct dem_law_window dem_law_event_window(double x, double xd, double h, double inv_h,
                                                   double claim, int64_t has_hist, int64_t onset)
{
    double lo = -0.5 * h, hi = 0.5 * h;
    lo = (onset & (xd > 0) & (x < xd * h)) ? -x / xd : lo;
    lo = (has_hist & (claim > lo)) ? claim : lo;
    hi = ((xd < 0) & (x < -xd * h)) ? -x / xd : hi;
    hi = hi < lo ? lo : hi;
    return (struct dem_law_window){lo, hi, (hi - lo) * inv_h, hi - h};
}

/* Normal force on p along n (S12 eqs. 3, 13, 16; never clipped to repulsion, as PKDGRAV):
 * F_N = -k_n x + C_n u.n, integrated over the window with the overlap linear in time,
 * x(s) = x + xd s:  spring k_n [x (hi - lo) + xd (hi^2 - lo^2)/2]/h,  dashpot C_n u.n wd.
 * c_n = C_n = cn_fac sqrt(mu) (S12 eq. 15). */
DEM_LAW double dem_law_normal_force(double k_n, double c_n, double x, double xd, double un,
                                    struct dem_law_window win, double inv_h)
{
    double x_eff = (x * (win.hi - win.lo) + 0.5 * xd * (win.hi * win.hi - win.lo * win.lo)) * inv_h;
    return -k_n * x_eff + c_n * un * win.wd;
}

/* Tangential relative velocity u_t = u - (u.n) n (S12 eqs. 11-12). */
DEM_LAW struct dem_vec3 dem_law_tangential_velocity(struct dem_vec3 u, double un, struct dem_vec3 n)
{
    return (struct dem_vec3){u.x - un * n.x, u.y - un * n.y, u.z - un * n.z};
}

/* sin and cos of phi: Cody-Waite reduction by pi/2 (two-part constant; the angles of one step
 * are tiny), Taylor series on [-pi/4, pi/4] to r^17 / r^18 (truncation < 1e-17), quadrant by
 * selects. Accurate to about 1 ulp; identical on every target because it is plain arithmetic
 * (libm's sin and cos would not vectorise, nor give the same bits everywhere). */
DEM_LAW void dem_law_sincos(double phi, double *s_out, double *c_out)
{
    const double two_over_pi = 0.63661977236758134308;
    const double p1 = 1.57079632673412561417e+00, p2 = 6.07710050650619224932e-11;
    const double magic = 6755399441055744.0; /* 1.5 * 2^52: adding it rounds to an integer */
    double t = phi * two_over_pi + magic;
    int64_t q;
    memcpy(&q, &t, sizeof q); /* the low mantissa bits hold the integer, modulo 2^51 */
    double qf = t - magic;
    double r = (phi - qf * p1) - qf * p2;
    double r2 = r * r;
    /* clang-format off */
    double s = r * (1.0 + r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 +
               r2 * (1.0 / 362880 + r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800.0 +
               r2 * (-1.0 / 1307674368000.0 + r2 * (1.0 / 355687428096000.0)))))))));
    double c = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 +
               r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200.0 +
               r2 * (1.0 / 20922789888000.0 + r2 * (-1.0 / 6402373705728000.0)))))))));
    /* clang-format on */
    double sw_s = (q & 1) ? c : s, sw_c = (q & 1) ? s : c;
    *s_out = (q & 2) ? -sw_s : sw_s;
    *c_out = ((q + 1) & 2) ? -sw_c : sw_c;
}

/* The tangential spring S carried with the contact frame (S12 sec. 2.2, eq. 7; PKDGRAV):
 * first rotated about the averaged normal n_avg = (n_old + n)/|n_old + n| by the angle
 * (h/2)(w_p + w_n).n_avg (ws = w_p + w_n, the half-step spins), then by the rotation taking
 * n_old to n (axis n_old x n; skipped when n_old = -n). Rodrigues' formula both times. */
DEM_LAW struct dem_vec3 dem_law_spring_rotate(struct dem_vec3 s, struct dem_vec3 n_old,
                                              struct dem_vec3 n, struct dem_vec3 ws, double h)
{
    struct dem_vec3 a = {n_old.x + n.x, n_old.y + n.y, n_old.z + n.z};
    double len = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    double okl = len > 0;
    double il = okl ? len : 1.0;
    a = (struct dem_vec3){okl ? a.x / il : a.x, okl ? a.y / il : a.y, okl ? a.z / il : a.z};
    double phi = 0.5 * h * (ws.x * a.x + ws.y * a.y + ws.z * a.z);
    double sn, cs;
    dem_law_sincos(phi, &sn, &cs);
    double kv = a.x * s.x + a.y * s.y + a.z * s.z;
    struct dem_vec3 k = dem_vec3_cross(a, s);
    struct dem_vec3 r1 = {s.x * cs + k.x * sn + a.x * kv * (1.0 - cs),
                          s.y * cs + k.y * sn + a.y * kv * (1.0 - cs),
                          s.z * cs + k.z * sn + a.z * kv * (1.0 - cs)};
    s = (struct dem_vec3){okl ? r1.x : s.x, okl ? r1.y : s.y, okl ? r1.z : s.z};
    double c = n_old.x * n.x + n_old.y * n.y + n_old.z * n.z;
    struct dem_vec3 b = dem_vec3_cross(n_old, n);
    struct dem_vec3 t = dem_vec3_cross(b, s);
    double okc = c > -1.0 + 1e-12;
    double f = (b.x * s.x + b.y * s.y + b.z * s.z) / (okc ? 1.0 + c : 1.0);
    struct dem_vec3 r2 = {c * s.x + t.x + b.x * f, c * s.y + t.y + b.y * f,
                          c * s.z + t.z + b.z * f};
    return (struct dem_vec3){okc ? r2.x : s.x, okc ? r2.y : s.y, okc ? r2.z : s.z};
}

/* The spring stretched by this kick: S <- S + u_t ds (S12 eq. 7). A contact without history
 * starts from S = 0; ds = h in mid-contact, -lo (the time since the estimated onset) for a new
 * contact, 0 for one found at the first evaluation (it has no past). */
DEM_LAW struct dem_vec3 dem_law_spring_stretch(struct dem_vec3 s, struct dem_vec3 ut,
                                               int64_t has_hist, int64_t onset, double lo, double h)
{
    s = (struct dem_vec3){has_hist ? s.x : 0.0, has_hist ? s.y : 0.0, has_hist ? s.z : 0.0};
    double ds = has_hist ? h : onset ? -lo : 0.0;
    return (struct dem_vec3){s.x + ut.x * ds, s.y + ut.y * ds, s.z + ut.z * ds};
}

/* Tangential force on p and the spring after it (S12 eqs. 6, 14, 17-19; PKDGRAV's slip rule):
 * trial F_T = k_t S + C_t u_t wd; if |F_T| > mu_s N (N = |F_N|, dashpot included) the contact
 * slips: S = 0 and F_T = min(mu_s N, C_t |u_t| wd) u_t/|u_t| (0 when u_t = 0).
 * c_t = C_t = ct_fac sqrt(mu). */
struct dem_law_tangential {
    struct dem_vec3 force;  /* F_T on p [dyn] */
    struct dem_vec3 spring; /* S kept for the next evaluation [cm] */
};

DEM_LAW struct dem_law_tangential dem_law_tangential_force(double k_t, double c_t, double wd,
                                                           struct dem_vec3 ut, struct dem_vec3 s,
                                                           double mu_s, double big_n)
{
    struct dem_vec3 ft = {k_t * s.x + c_t * wd * ut.x, k_t * s.y + c_t * wd * ut.y,
                          k_t * s.z + c_t * wd * ut.z};
    double cap = mu_s * big_n;
    int64_t slip = ft.x * ft.x + ft.y * ft.y + ft.z * ft.z > cap * cap;
    double ut_len = sqrt(ut.x * ut.x + ut.y * ut.y + ut.z * ut.z);
    double ctu = c_t * wd * ut_len;
    double mag = ctu < cap ? ctu : cap;
    double scale = ut_len > 0 ? mag / (ut_len > 0 ? ut_len : 1.0) : 0;
    struct dem_law_tangential r;
    r.force = dem_vec3_select(slip, dem_vec3_scale(scale, ut), ft);
    r.spring = (struct dem_vec3){slip ? 0.0 : s.x, slip ? 0.0 : s.y, slip ? 0.0 : s.z};
    return r;
}

/* Torques on p and on n [dyn cm]. */
struct dem_law_torques {
    struct dem_vec3 p, n;
};

/* Torques of the tangential force: l_p n x F_T on p and l_n n x F_T on n, the same sign for
 * both (S12 sec. 2.4). */
DEM_LAW struct dem_law_torques dem_law_tangential_torques(struct dem_vec3 n, struct dem_vec3 ft,
                                                          double lp, double ln)
{
    struct dem_vec3 c = dem_vec3_cross(n, ft);
    return (struct dem_law_torques){dem_vec3_scale(lp, c), dem_vec3_scale(ln, c)};
}

/* Rolling friction (S12 eq. 20, the l_p / l_n "legacy" levers of 2012-2014):
 * M_p = mu_r l_p N (v^_rot x n), M_n = -mu_r l_n N (v^_rot x n), with PKDGRAV's guard in
 * impulse form: one step of it changes v_rot by h mu_r N (l_p^2/I_p + l_n^2/I_n) against v^_rot;
 * if that exceeds |v_rot| the torque is scaled to cancel v_rot exactly. None when v_rot = 0. */
DEM_LAW struct dem_law_torques dem_law_rolling_torques(struct dem_vec3 vrot, struct dem_vec3 n,
                                                       double mu_r, double big_n, double lp,
                                                       double ln, double inv_ip, double inv_in,
                                                       double h)
{
    double vr = sqrt(vrot.x * vrot.x + vrot.y * vrot.y + vrot.z * vrot.z);
    double okv = vr > 0;
    double dvr = okv ? vr : 1.0;
    struct dem_vec3 hat = {okv ? vrot.x / dvr : 0, okv ? vrot.y / dvr : 0, okv ? vrot.z / dvr : 0};
    struct dem_vec3 m = dem_vec3_cross(hat, n);
    double q = mu_r * big_n;
    double dv = h * q * (lp * lp * inv_ip + ln * ln * inv_in);
    double lim = dv > vr;
    q = lim ? q * (vr / (lim ? dv : 1.0)) : q;
    q = okv ? q : 0.0;
    return (struct dem_law_torques){{q * lp * m.x, q * lp * m.y, q * lp * m.z},
                                    {-(q * ln * m.x), -(q * ln * m.y), -(q * ln * m.z)}};
}

/* Twisting friction (S12 eq. 21): M_p = mu_t r_c N sign((w_n - w_p).n) n, M_n = -M_p, with the
 * guard of the rolling torque: h mu_t r_c N (1/I_p + 1/I_n) against |(w_n - w_p).n|. Returns
 * the signed magnitude q of M_p = q n (0 when mu_t = 0 or there is no relative twist). */
DEM_LAW double dem_law_twisting_torque(double twist, double mu_t, double rc, double big_n,
                                       double inv_ip, double inv_in, double h)
{
    double q = mu_t * rc * big_n;
    double dw = h * q * (inv_ip + inv_in);
    double a = fabs(twist);
    double lim = dw > a;
    q = lim ? q * (a / (lim ? dw : 1.0)) : q;
    q = twist > 0 ? q : -q;
    return ((mu_t > 0) & (twist != 0)) ? q : 0.0;
}

/* ---- one contact ------------------------------------------------------------------------- */

/* The history a contact carries from one force evaluation to the next (struct
 * dem_tangent_hist's fields, and whether it is the previous evaluation's). */
struct dem_law_history {
    struct dem_vec3 s;     /* tangential spring S [cm] */
    struct dem_vec3 n_old; /* the normal S was last carried with */
    double claim;          /* end of the interval the last kick covered, relative to now [s] */
    int64_t has_hist;      /* the contact touched at the previous evaluation */
};

/* Force on p and torques on p and n [dyn, dyn cm] (the force on n is -f), and the history for
 * the next evaluation. */
struct dem_law_result {
    struct dem_vec3 f, tp, tn;
    struct dem_law_history hist;
};

/* The whole law for lane l of batch b (contact_batch.h): from the contact's geometry (n, ov,
 * lp, ln, u, vrot, twist, rc, mu), its pair parameters, its history (s, n_old, claim,
 * has_hist) and ws = w_p + w_n (half-step spins, for the spring's frame) to the force on p and
 * the torques on p and n (f*, tp*, tn*) and the history for the next evaluation (in place; with
 * tang off only the claim), at step h (inv_h = 1/h); inv_ip, inv_in the inverse moments of
 * inertia (0 for a wall); first: the evaluation of dem_world_start; tang, roll, twist: which
 * terms to compute (the kernels skip a term whose coefficient is zero for every pair). The one
 * composition of the terms above: the batched kernels (contact_kernels.h, KFN(law)) run it
 * over their lanes, where each input is loaded where a term needs it and the history stored as
 * soon as it is known (the vectorised loop's registers stay free), and dem_law_force below on
 * one contact. */
DEM_LAW void dem_law_lane(struct dem_batch *restrict b, int l, double h, double inv_h, int first,
                          int tang, int roll, int twist)
{
    const struct dem_vec3 nrm = {b->nx[l], b->ny[l], b->nz[l]};
    const struct dem_vec3 u = {b->ux[l], b->uy[l], b->uz[l]};
    const double sqmu = sqrt(b->mu[l]), un = dem_vec3_dot(u, nrm);
    /* contacts present at the first evaluation are not onsets: they start with no past */
    const int64_t has_hist = b->has_hist[l], onset = (!has_hist) & (!first);
    const struct dem_law_window win =
        dem_law_event_window(b->ov[l], -un, h, inv_h, b->claim[l], has_hist, onset);
    b->claim[l] = win.claim;
    const double fn =
        dem_law_normal_force(b->k_n[l], b->cn_fac[l] * sqmu, b->ov[l], -un, un, win, inv_h);
    const double big_n = fabs(fn);
    double fx = fn * nrm.x, fy = fn * nrm.y, fz = fn * nrm.z;
    double tpx = 0, tpy = 0, tpz = 0, tnx = 0, tny = 0, tnz = 0;
    const double lp = b->lp[l], ln = b->ln[l];
    if (tang) {
        const struct dem_vec3 ut = dem_law_tangential_velocity(u, un, nrm);
        struct dem_vec3 s = dem_law_spring_rotate(
            (struct dem_vec3){b->sx[l], b->sy[l], b->sz[l]},
            (struct dem_vec3){b->ox[l], b->oy[l], b->oz[l]}, nrm,
            (struct dem_vec3){b->wsx[l], b->wsy[l], b->wsz[l]}, h);
        s = dem_law_spring_stretch(s, ut, has_hist, onset, win.lo, h);
        b->ox[l] = nrm.x;
        b->oy[l] = nrm.y;
        b->oz[l] = nrm.z;
        const struct dem_law_tangential t = dem_law_tangential_force(
            b->k_t[l], b->ct_fac[l] * sqmu, win.wd, ut, s, b->mu_s[l], big_n);
        b->sx[l] = t.spring.x;
        b->sy[l] = t.spring.y;
        b->sz[l] = t.spring.z;
        const struct dem_law_torques tq = dem_law_tangential_torques(nrm, t.force, lp, ln);
        fx += t.force.x;
        fy += t.force.y;
        fz += t.force.z;
        tpx = tq.p.x;
        tpy = tq.p.y;
        tpz = tq.p.z;
        tnx = tq.n.x;
        tny = tq.n.y;
        tnz = tq.n.z;
    }
    if (roll) {
        const struct dem_law_torques tq = dem_law_rolling_torques(
            (struct dem_vec3){b->vrx[l], b->vry[l], b->vrz[l]}, nrm, b->mu_r[l], big_n, lp, ln,
            b->inv_ip[l], b->inv_in[l], h);
        tpx += tq.p.x;
        tpy += tq.p.y;
        tpz += tq.p.z;
        tnx += tq.n.x;
        tny += tq.n.y;
        tnz += tq.n.z;
    }
    if (twist) {
        const double q = dem_law_twisting_torque(b->twist[l], b->mu_t[l], b->rc[l], big_n,
                                                 b->inv_ip[l], b->inv_in[l], h);
        tpx += q * nrm.x;
        tpy += q * nrm.y;
        tpz += q * nrm.z;
        tnx -= q * nrm.x;
        tny -= q * nrm.y;
        tnz -= q * nrm.z;
    }
    b->fx[l] = fx;
    b->fy[l] = fy;
    b->fz[l] = fz;
    b->tpx[l] = tpx;
    b->tpy[l] = tpy;
    b->tpz[l] = tpz;
    b->tnx[l] = tnx;
    b->tny[l] = tny;
    b->tnz[l] = tnz;
}

/* The whole law for one contact c with pair parameters pr and history hs (the arguments of
 * dem_law_lane): dem_law_lane on a batch of one. tests/core/test_golden.c calls it as the
 * scalar reference the vectorised kernels must match bit for bit. */
static inline struct dem_law_result dem_law_force(const struct dem_law_contact *c,
                                                  const struct dem_pair_params *pr,
                                                  struct dem_law_history hs, struct dem_vec3 ws,
                                                  double inv_ip, double inv_in, double h,
                                                  double inv_h, int first, int tang, int roll,
                                                  int twist)
{
    struct dem_batch b;
    b.n = 1;
    b.nx[0] = c->n.x, b.ny[0] = c->n.y, b.nz[0] = c->n.z, b.ov[0] = c->ov;
    b.lp[0] = c->lp, b.ln[0] = c->ln, b.mu[0] = c->mu;
    b.ux[0] = c->u.x, b.uy[0] = c->u.y, b.uz[0] = c->u.z;
    b.vrx[0] = c->vrot.x, b.vry[0] = c->vrot.y, b.vrz[0] = c->vrot.z;
    b.twist[0] = c->twist, b.rc[0] = c->rc, b.inv_ip[0] = inv_ip, b.inv_in[0] = inv_in;
    b.wsx[0] = ws.x, b.wsy[0] = ws.y, b.wsz[0] = ws.z;
    b.k_n[0] = pr->k_n, b.k_t[0] = pr->k_t, b.cn_fac[0] = pr->cn_fac, b.ct_fac[0] = pr->ct_fac;
    b.mu_s[0] = pr->mu_s, b.mu_r[0] = pr->mu_r, b.mu_t[0] = pr->mu_t;
    b.sx[0] = hs.s.x, b.sy[0] = hs.s.y, b.sz[0] = hs.s.z;
    b.ox[0] = hs.n_old.x, b.oy[0] = hs.n_old.y, b.oz[0] = hs.n_old.z;
    b.claim[0] = hs.claim, b.has_hist[0] = hs.has_hist;
    dem_law_lane(&b, 0, h, inv_h, first, tang, roll, twist);
    return (struct dem_law_result){
        .f = {b.fx[0], b.fy[0], b.fz[0]},
        .tp = {b.tpx[0], b.tpy[0], b.tpz[0]},
        .tn = {b.tnx[0], b.tny[0], b.tnz[0]},
        .hist = {.s = {b.sx[0], b.sy[0], b.sz[0]},
                 .n_old = {b.ox[0], b.oy[0], b.oz[0]},
                 .claim = b.claim[0],
                 .has_hist = hs.has_hist},
    };
}

#endif
