/* SPDX-License-Identifier: MIT
 * seismic: impact and seismic energies, seismic speeds, and the Brazil-nut speed conditions.
 *
 * M14 §3.5 (after Richardson et al. 2005, Icarus 179:325):
 *   E_i = (2π/3) ρ_p R_p³ v_p²                      impact energy (= ½ m_p v_p²)          eq. 4
 *   E_s = η E_i,  E_s = (2π/3) ρ_t R_t³ v_s²        seismic energy of the target          eq. 5
 *   v_s = sqrt(η (ρ_p/ρ_t)(R_p/R_t)³) v_p                                                   eq. 6
 *   Q_s = ½ (ρ_p/ρ_t)(R_p/R_t)³ v_p²,  v_s = sqrt(2 η Q_s)                                  eq. 7
 * M14 §3.5 eqs. 2-3 (from ṽ_osc ≳ 1 and Γ̃ ≳ 1, physics.md §8):
 *   v ≳ sqrt(d_s a_g),  v ≳ sqrt(A a_g),  v < v_esc = sqrt(2GM/R)  ⇒  A < v_esc²/a_g
 * Tancredi et al. 2012 (MNRAS 420:3368) floor-speed threshold, SI: v_thre = 1.12 a_g^0.42
 * (9.81 m/s² gives 2.92 m/s; 1e-4 m/s² gives 2.3 cm/s; physics.md §8). */
#include <math.h>

#include "seismic_internal.h"

static int positive(double x)
{
    return isfinite(x) && x > 0;
}

static enum seismic_status check_eta(double eta, struct dem_error *err)
{
    if (!isfinite(eta) || !(eta > 0) || eta > 1)
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "seismic efficiency eta must be in (0, 1], got %g", eta);
    return SEISMIC_OK;
}

#define REQUIRE_POSITIVE(x, what, unit)                                                        \
    do {                                                                                       \
        if (!positive(x))                                                                      \
            return seismic_fail(err, SEISMIC_ERR_INVALID, "%s must be > 0 %s, got %g", what,   \
                                unit, (x));                                                    \
    } while (0)

enum seismic_status seismic_impact_energy(double rho_p, double r_p, double v_p, double *energy,
                                          struct dem_error *err)
{
    REQUIRE_POSITIVE(rho_p, "projectile density", "g/cm^3");
    REQUIRE_POSITIVE(r_p, "projectile radius", "cm");
    REQUIRE_POSITIVE(v_p, "impact speed", "cm/s");
    *energy = 2.0 * SEISMIC_PI / 3.0 * rho_p * r_p * r_p * r_p * v_p * v_p;
    return SEISMIC_OK;
}

enum seismic_status seismic_seismic_energy(double eta, double impact_energy, double *energy,
                                           struct dem_error *err)
{
    enum seismic_status st = check_eta(eta, err);
    if (st != SEISMIC_OK)
        return st;
    if (!isfinite(impact_energy) || impact_energy < 0)
        return seismic_fail(err, SEISMIC_ERR_INVALID, "impact energy must be >= 0 erg, got %g",
                            impact_energy);
    *energy = eta * impact_energy;
    return SEISMIC_OK;
}

enum seismic_status seismic_specific_energy(double rho_p, double r_p, double v_p, double rho_t,
                                            double r_t, double *q, struct dem_error *err)
{
    REQUIRE_POSITIVE(rho_p, "projectile density", "g/cm^3");
    REQUIRE_POSITIVE(r_p, "projectile radius", "cm");
    REQUIRE_POSITIVE(v_p, "impact speed", "cm/s");
    REQUIRE_POSITIVE(rho_t, "target density", "g/cm^3");
    REQUIRE_POSITIVE(r_t, "target radius", "cm");
    double x = r_p / r_t;
    *q = 0.5 * (rho_p / rho_t) * x * x * x * v_p * v_p;
    return SEISMIC_OK;
}

enum seismic_status seismic_speed_from_q(double eta, double q, double *v_s, struct dem_error *err)
{
    enum seismic_status st = check_eta(eta, err);
    if (st != SEISMIC_OK)
        return st;
    if (!isfinite(q) || q < 0)
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "specific impact energy must be >= 0 erg/g, got %g", q);
    *v_s = sqrt(2.0 * eta * q);
    return SEISMIC_OK;
}

enum seismic_status seismic_speed_from_projectile(double eta, double rho_p, double r_p, double v_p,
                                                  double rho_t, double r_t, double *v_s,
                                                  struct dem_error *err)
{
    double q;
    enum seismic_status st = check_eta(eta, err);
    if (st != SEISMIC_OK)
        return st;
    st = seismic_specific_energy(rho_p, r_p, v_p, rho_t, r_t, &q, err);
    if (st != SEISMIC_OK)
        return st;
    return seismic_speed_from_q(eta, q, v_s, err);
}

enum seismic_status seismic_vc_grain(double d_s, double a_g, double *v, struct dem_error *err)
{
    REQUIRE_POSITIVE(d_s, "grain diameter", "cm");
    REQUIRE_POSITIVE(a_g, "gravity", "cm/s^2");
    *v = sqrt(d_s * a_g);
    return SEISMIC_OK;
}

enum seismic_status seismic_vc_amplitude(double amplitude, double a_g, double *v,
                                         struct dem_error *err)
{
    REQUIRE_POSITIVE(amplitude, "amplitude", "cm");
    REQUIRE_POSITIVE(a_g, "gravity", "cm/s^2");
    *v = sqrt(amplitude * a_g);
    return SEISMIC_OK;
}

enum seismic_status seismic_vc_tancredi(double a_g, double *v, struct dem_error *err)
{
    REQUIRE_POSITIVE(a_g, "gravity", "cm/s^2");
    *v = 100.0 * 1.12 * pow(a_g / 100.0, 0.42); /* SI law, converted from and to CGS */
    return SEISMIC_OK;
}

enum seismic_status seismic_escape_speed(double mass, double radius, double *v,
                                         struct dem_error *err)
{
    REQUIRE_POSITIVE(mass, "mass", "g");
    REQUIRE_POSITIVE(radius, "radius", "cm");
    *v = sqrt(2.0 * SEISMIC_G_CGS * mass / radius);
    return SEISMIC_OK;
}

enum seismic_status seismic_amplitude_max(double v, double a_g, double *amplitude,
                                          struct dem_error *err)
{
    REQUIRE_POSITIVE(v, "speed", "cm/s");
    REQUIRE_POSITIVE(a_g, "gravity", "cm/s^2");
    *amplitude = v * v / a_g;
    return SEISMIC_OK;
}
