/* SPDX-License-Identifier: MIT
 * Materials: validation, mixing into the pair table the kernels read, the damping coefficient
 * and M14's rule for k_n and dt.
 *
 *   C = -2 ln(eps) sqrt(k mu / (pi^2 + ln^2 eps))              S12 eq. 15 (Cleary 1998 form)
 *   k_t = 2/7 k_n when unset                                   PKDGRAV default (S12 sec. 3.3)
 *   k_n = m (v_max / (f r))^2, dt = pi sqrt((m/2)/k_n) / N     S12 eqs. 4-5; physics.md sec. 7
 *
 * The dashpots depend on the reduced mass of each pair, so the table stores
 * cn_fac = -2 ln(eps_n) sqrt(k_n / (pi^2 + ln^2 eps_n)), the coefficient at mu = 1 g (k_n * 1
 * is k_n exactly: the same bits as the formula without mu), and C_n = cn_fac sqrt(mu) per
 * contact. Mixing a pair of materials is dem_material_mix (particles) and _wall_mix (walls).
 */
#include <math.h>

#include "dem_internal.h"

double dem_damping_coefficient(double eps, double k, double reduced_mass)
{
    double le = log(eps);
    return -2.0 * le * sqrt(k * reduced_mass / (M_PI * M_PI + le * le));
}

double dem_stability_bound(double k_n, double k_t, double reduced_mass, double eps)
{
    double k = k_n > 3.5 * k_t ? k_n : 3.5 * k_t;
    double le = log(eps), xi = -le / sqrt(M_PI * M_PI + le * le);
    return 2.0 * (sqrt(1.0 + xi * xi) - xi) / sqrt(k / reduced_mass);
}

enum dem_status dem_stiffness_rule(double radius, double density, double v_max,
                                   double overlap_frac, double steps_per_contact,
                                   double *k_n, double *dt)
{
    if (!(radius > 0) || !(density > 0) || !(v_max > 0) || !(overlap_frac > 0) ||
        !(steps_per_contact > 0))
        return DEM_ERR_INVALID;
    double m = 4.0 / 3.0 * M_PI * radius * radius * radius * density;
    double xmax = overlap_frac * radius;
    double k = m * (v_max / xmax) * (v_max / xmax);
    *k_n = k;
    *dt = M_PI * sqrt(0.5 * m / k) / steps_per_contact;
    return DEM_OK;
}

enum dem_status dem_material_validate(const struct dem_material *m, int is_wall, size_t index,
                                      struct dem_error *err)
{
    const char *what = is_wall ? "wall material" : "materials";
    if (!(m->eps_n > 0 && m->eps_n <= 1))
        return dem_set_error(err, DEM_ERR_INVALID, "%s[%zu]: eps_n must be in (0, 1], got %g",
                             what, index, m->eps_n);
    if (!(m->eps_t > 0 && m->eps_t <= 1))
        return dem_set_error(err, DEM_ERR_INVALID, "%s[%zu]: eps_t must be in (0, 1], got %g",
                             what, index, m->eps_t);
    if (!(m->mu_s >= 0) || !(m->mu_r >= 0) || !(m->mu_t >= 0))
        return dem_set_error(err, DEM_ERR_INVALID,
                             "%s[%zu]: friction coefficients must be >= 0, got mu_s = %g, "
                             "mu_r = %g, mu_t = %g",
                             what, index, m->mu_s, m->mu_r, m->mu_t);
    if (!(m->k_n > 0) && !(is_wall && m->k_n == 0))
        return dem_set_error(err, DEM_ERR_INVALID, "%s[%zu]: k_n must be > 0 [g s^-2], got %g",
                             what, index, m->k_n);
    if (!(m->k_t >= 0))
        return dem_set_error(err, DEM_ERR_INVALID,
                             "%s[%zu]: k_t must be >= 0 (0 = 2/7 k_n) [g s^-2], got %g", what,
                             index, m->k_t);
    return DEM_OK;
}

static double kt_of(const struct dem_material *m)
{
    return m->k_t > 0 ? m->k_t : 2.0 / 7.0 * m->k_n;
}

struct dem_material dem_material_mix(const struct dem_material *a, const struct dem_material *b)
{
    double kna = a->k_n, knb = b->k_n, kta = kt_of(a), ktb = kt_of(b);
    return (struct dem_material){
        .k_n = a == b ? kna : kna * knb / (kna + knb) * 2.0,
        .k_t = a == b ? kta : kta * ktb / (kta + ktb) * 2.0,
        .eps_n = 0.5 * (a->eps_n + b->eps_n),
        .eps_t = 0.5 * (a->eps_t + b->eps_t),
        .mu_s = 0.5 * (a->mu_s + b->mu_s),
        .mu_r = 0.5 * (a->mu_r + b->mu_r),
        .mu_t = 0.5 * (a->mu_t + b->mu_t),
    };
}

struct dem_material dem_material_wall_mix(const struct dem_material *particle,
                                          const struct dem_material *wall)
{
    struct dem_material m = *wall;
    m.k_n = wall->k_n > 0 ? wall->k_n : particle->k_n;
    m.k_t = wall->k_n > 0 ? kt_of(wall) : kt_of(particle);
    return m;
}

/* The kernels' parameters of a contact's material m (dem_material_mix or _wall_mix): the
 * dashpot factors are the damping coefficients per unit reduced mass, C = fac sqrt(mu). */
void dem_pair_params_of(const struct dem_material *m, struct dem_pair_params *o)
{
    o->k_n = m->k_n;
    o->k_t = m->k_t;
    o->cn_fac = dem_damping_coefficient(m->eps_n, m->k_n, 1.0);
    o->ct_fac = dem_damping_coefficient(m->eps_t, m->k_t, 1.0);
    o->mu_s = m->mu_s;
    o->mu_r = m->mu_r;
    o->mu_t = m->mu_t;
}
