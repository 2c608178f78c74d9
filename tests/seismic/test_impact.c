/* SPDX-License-Identifier: MIT
 * seismic impacts and BNE conditions: E_i = (2π/3) ρ_p R_p³ v_p² equals ½ m_p v_p²; the seismic
 * speed from a projectile equals sqrt(2ηQ_s) and makes E_s = (2π/3) ρ_t R_t³ v_s² equal η E_i
 * (M14 §3.5 eqs. 4-7); sqrt(d_s a_g), sqrt(A a_g), v_esc and A_max = v_esc²/a_g by hand; and
 * nonsense (η outside (0, 1], negative sizes) is refused. */
#include <string.h>

#include "seismic.h"
#include "test.h"

int main(void)
{
    struct dem_error err = {0};
    const double pi = 3.14159265358979323846;
    double e_i, e_s, q, vs1, vs2, v;

    /* A 1 m basalt projectile at 5 km/s: E_i = ½ m v². */
    double rho_p = 2.7, r_p = 50.0, v_p = 5e5;
    CHECK(seismic_impact_energy(rho_p, r_p, v_p, &e_i, &err) == SEISMIC_OK);
    CHECK_REL(e_i, 0.5 * (4.0 / 3.0 * pi * r_p * r_p * r_p * rho_p) * v_p * v_p, 1e-14);
    CHECK(seismic_seismic_energy(1e-4, e_i, &e_s, &err) == SEISMIC_OK);
    CHECK_REL(e_s, 1e-4 * e_i, 1e-15);

    /* Into Itokawa (R_t = 173 m, rho_t = 1.9). */
    double rho_t = 1.9, r_t = 17300.0;
    CHECK(seismic_specific_energy(rho_p, r_p, v_p, rho_t, r_t, &q, &err) == SEISMIC_OK);
    double m_t = 4.0 / 3.0 * pi * r_t * r_t * r_t * rho_t;
    CHECK_REL(q, e_i / m_t, 1e-12);
    CHECK(seismic_speed_from_q(1e-4, q, &vs1, &err) == SEISMIC_OK);
    CHECK(seismic_speed_from_projectile(1e-4, rho_p, r_p, v_p, rho_t, r_t, &vs2, &err) ==
          SEISMIC_OK);
    CHECK_REL(vs1, vs2, 1e-13);
    CHECK_REL(vs2, sqrt(1e-4 * (rho_p / rho_t) * pow(r_p / r_t, 3)) * v_p, 1e-13);
    /* The target's seismic energy with that v_s equals η E_i (the definition it came from). */
    CHECK_REL(2.0 * pi / 3.0 * rho_t * r_t * r_t * r_t * vs2 * vs2, e_s, 1e-12);
    MEASURE("v_s of a 1 m projectile at 5 km/s on Itokawa", vs2, "cm/s");

    /* BNE conditions by hand (Eros a_g = 0.498 cm/s^2, d_s = 10 cm: 2.23 cm/s; M14 ~2.5). */
    CHECK(seismic_vc_grain(10.0, 0.498, &v, &err) == SEISMIC_OK);
    CHECK_REL(v, sqrt(4.98), 1e-15);
    CHECK(seismic_vc_amplitude(100.0, 0.498, &v, &err) == SEISMIC_OK);
    CHECK_REL(v, sqrt(49.8), 1e-15);
    CHECK(seismic_escape_speed(3.51e13, 17300.0, &v, &err) == SEISMIC_OK);
    CHECK_REL(v, 16.46, 0.001);
    double amax;
    CHECK(seismic_amplitude_max(v, 7.83e-3, &amax, &err) == SEISMIC_OK);
    CHECK_REL(amax, v * v / 7.83e-3, 1e-15);
    MEASURE("Itokawa A_max = v_esc^2/a_g", amax / 100, "m"); /* physics.md §10.4: ~350 m */
    CHECK_REL(amax, 3.46e4, 0.01);

    /* Tancredi et al. 2012 threshold, physics.md §8: Earth 2.92 m/s, a_g = 1e-4 m/s^2 2.3 cm/s. */
    CHECK(seismic_vc_tancredi(981.0, &v, &err) == SEISMIC_OK);
    MEASURE("Tancredi threshold at 9.81 m/s^2", v, "cm/s");
    CHECK_REL(v, 292.0, 0.005);
    CHECK(seismic_vc_tancredi(1e-2, &v, &err) == SEISMIC_OK);
    MEASURE("Tancredi threshold at 1e-4 m/s^2", v, "cm/s");
    CHECK_REL(v, 2.34, 0.01);
    CHECK(seismic_vc_tancredi(-1, &v, &err) == SEISMIC_ERR_INVALID);

    /* Nonsense. */
    double etas[] = {0.0, -1e-4, 1.5, NAN, INFINITY};
    for (size_t i = 0; i < 5; i++) {
        err.message[0] = '\0';
        CHECK(seismic_speed_from_q(etas[i], 1e6, &v, &err) == SEISMIC_ERR_INVALID);
        CHECK(strstr(err.message, "(0, 1]") != NULL);
        CHECK(seismic_seismic_energy(etas[i], 1.0, &v, &err) == SEISMIC_ERR_INVALID);
        CHECK(seismic_speed_from_projectile(etas[i], 1, 1, 1, 1, 1, &v, &err) ==
              SEISMIC_ERR_INVALID);
    }
    CHECK(seismic_speed_from_q(1.0, 1e6, &v, &err) == SEISMIC_OK); /* eta = 1 is allowed */
    CHECK(seismic_speed_from_q(1e-4, -1.0, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_impact_energy(-2.7, 50, 5e5, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_impact_energy(2.7, -50, 5e5, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(strstr(err.message, "projectile radius") != NULL);
    CHECK(seismic_specific_energy(2.7, 50, 5e5, 1.9, 0, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_vc_grain(-1, 0.5, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_vc_grain(1, 0, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_vc_amplitude(0, 0.5, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_escape_speed(1e10, -3, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_amplitude_max(1, -0.5, &v, &err) == SEISMIC_ERR_INVALID);
    /* Every status has a name. */
    for (int s = SEISMIC_OK; s <= SEISMIC_ERR_NOMEM; s++)
        CHECK(strcmp(seismic_status_str((enum seismic_status)s), "unknown status") != 0);
    return test_exit();
}
