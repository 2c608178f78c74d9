/* SPDX-License-Identifier: MIT
 * Dimensionless groups of the shaking (M14 §3.3 eq. 1; physics.md §8; paper_setup.csv D1–D4):
 *   Ã = A/d_s,  ω̃ = ω / sqrt(a_g/d_s),  Γ̃ = Ã ω̃² = A ω²/a_g,  ṽ_osc = Ã ω̃ = A ω / sqrt(a_g d_s)
 *   Godoy et al. 2008 (parabolic drive): Γ' = (8/π²) Ã ω̃²,  ζ' = √2 Ã ω̃
 * and the inverse A = Ã d_s, ω = ω̃ sqrt(a_g/d_s), which keeps (Ã, ω̃) fixed across gravities. */
#include <math.h>

#include "scaling_internal.h"

#define PI 3.14159265358979323846264338328

static enum scaling_status check_positive(const char *name, double v, struct dem_error *err)
{
    if (!isfinite(v) || !(v > 0))
        return scaling_fail_(err, SCALING_ERR_INVALID, "%s must be finite and > 0, got %g", name,
                             v);
    return SCALING_OK;
}

enum scaling_status scaling_groups_compute(double amplitude, double omega, double a_g, double d_s,
                                           struct scaling_groups *groups, struct dem_error *err)
{
    enum scaling_status rc;
    if (!groups)
        return scaling_fail_(err, SCALING_ERR_NULL, "groups is NULL");
    if ((rc = check_positive("amplitude A [cm]", amplitude, err)) ||
        (rc = check_positive("omega [rad/s]", omega, err)) ||
        (rc = check_positive("a_g [cm/s^2]", a_g, err)) ||
        (rc = check_positive("d_s [cm]", d_s, err)))
        return rc;
    double at = amplitude / d_s;
    double wt = omega / sqrt(a_g / d_s);
    if (!isfinite(at) || !isfinite(wt) || !(at > 0) || !(wt > 0) || !isfinite(at * wt * wt))
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "groups of A = %g cm, omega = %g rad/s, a_g = %g cm/s^2, d_s = %g cm "
                             "overflow or underflow",
                             amplitude, omega, a_g, d_s);
    groups->amplitude_t = at;
    groups->omega_t = wt;
    groups->gamma_t = at * wt * wt;
    groups->v_osc_t = at * wt;
    groups->gamma_godoy = 8.0 / (PI * PI) * at * wt * wt;
    groups->zeta_godoy = sqrt(2.0) * at * wt;
    return scaling_ok_(err);
}

enum scaling_status scaling_shaking_from_groups(double amplitude_t, double omega_t, double a_g,
                                                double d_s, double *amplitude, double *omega,
                                                struct dem_error *err)
{
    enum scaling_status rc;
    if (!amplitude || !omega)
        return scaling_fail_(err, SCALING_ERR_NULL, "amplitude and omega must not be NULL");
    if ((rc = check_positive("A~", amplitude_t, err)) ||
        (rc = check_positive("omega~", omega_t, err)) ||
        (rc = check_positive("a_g [cm/s^2]", a_g, err)) ||
        (rc = check_positive("d_s [cm]", d_s, err)))
        return rc;
    double a = amplitude_t * d_s, w = omega_t * sqrt(a_g / d_s);
    if (!isfinite(a) || !isfinite(w) || !(a > 0) || !(w > 0))
        return scaling_fail_(err, SCALING_ERR_INVALID, "shaking for A~ = %g, omega~ = %g overflows",
                             amplitude_t, omega_t);
    *amplitude = a;
    *omega = w;
    return scaling_ok_(err);
}
