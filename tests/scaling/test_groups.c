/* SPDX-License-Identifier: MIT
 * Dimensionless groups (M14 eq. 1; paper_setup.csv D1–D4, S16): M14's default drive A = 1 cm,
 * ω = 3 sqrt(980/1) rad/s gives Ã = 1, ω̃ = 3, Γ̃ = 9, ṽ_osc = 3; the same (Ã, ω̃) in every
 * gravity of L1 when ω ∝ sqrt(a_g) (the scaling M14 §3.5 rests on); the inverse round-trips;
 * bad inputs are refused. */
#include <string.h>

#include "scaling.h"
#include "test.h"

static void test_default_drive(void)
{
    struct scaling_groups g;
    struct dem_error err = {0};
    CHECK(scaling_groups_compute(1.0, 3 * sqrt(980.0), 980.0, 1.0, &g, &err) == SCALING_OK);
    CHECK_REL(g.amplitude_t, 1.0, 1e-15);
    CHECK_REL(g.omega_t, 3.0, 1e-15);
    CHECK_REL(g.gamma_t, 9.0, 1e-14);
    CHECK_REL(g.v_osc_t, 3.0, 1e-15);
    CHECK_REL(g.gamma_godoy, 72.0 / (3.14159265358979323846 * 3.14159265358979323846), 1e-14);
    CHECK_REL(g.zeta_godoy, 3.0 * sqrt(2.0), 1e-14);
    /* M14 §2.2: ω = 93.9 rad/s and v_max = Aω = 93.9 cm/s (S16). */
    CHECK_ABS(3 * sqrt(980.0), 93.9, 0.05);
    /* A = 2 cm, ω = 40 rad/s, d_s = 0.5 cm on Earth: Γ̃ = Aω²/a_g, ṽ = Aω/sqrt(a_g d_s). */
    CHECK(scaling_groups_compute(2.0, 40.0, 980.0, 0.5, &g, &err) == SCALING_OK);
    CHECK_REL(g.gamma_t, 2.0 * 1600.0 / 980.0, 1e-14);
    CHECK_REL(g.v_osc_t, 80.0 / sqrt(490.0), 1e-14);
    CHECK_REL(g.amplitude_t, 4.0, 1e-15);
}

static void test_gravity_invariance(void)
{
    /* Earth, Moon, Ceres, Sylvia, Eros, Itokawa [cm/s^2] (order of magnitude, L1). */
    const double a_g[] = {980.0, 162.0, 28.0, 6.5, 0.59, 0.0086};
    for (size_t i = 0; i < sizeof a_g / sizeof a_g[0]; i++) {
        double A, w;
        struct scaling_groups g;
        CHECK(scaling_shaking_from_groups(1.0, 3.0, a_g[i], 1.0, &A, &w, NULL) == SCALING_OK);
        CHECK_REL(w, 3.0 * sqrt(a_g[i]), 1e-15);
        CHECK(scaling_groups_compute(A, w, a_g[i], 1.0, &g, NULL) == SCALING_OK);
        CHECK_REL(g.omega_t, 3.0, 1e-14);
        CHECK_REL(g.amplitude_t, 1.0, 1e-15);
        CHECK_REL(g.gamma_t, 9.0, 1e-13);
        /* and the physical drive speed scales as sqrt(a_g) */
        CHECK_REL(A * w, 93.915 * sqrt(a_g[i] / 980.0), 1e-4);
        CHECK(scaling_shaking_from_groups(0.5, 1.0, a_g[i], 10.0, &A, &w, NULL) == SCALING_OK);
        CHECK(scaling_groups_compute(A, w, a_g[i], 10.0, &g, NULL) == SCALING_OK);
        CHECK_REL(g.amplitude_t, 0.5, 1e-15);
        CHECK_REL(g.omega_t, 1.0, 1e-14);
        CHECK_REL(g.v_osc_t, 0.5, 1e-14);
    }
}

static void test_refusals(void)
{
    const double bad[] = {0.0, -1.0, NAN, INFINITY};
    struct scaling_groups g;
    struct dem_error err = {0};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK(scaling_groups_compute(bad[i], 90, 980, 1, &g, &err) == SCALING_ERR_INVALID);
        CHECK(strstr(err.message, "amplitude") != NULL);
        CHECK(scaling_groups_compute(1, bad[i], 980, 1, &g, &err) == SCALING_ERR_INVALID);
        CHECK(strstr(err.message, "omega") != NULL);
        CHECK(scaling_groups_compute(1, 90, bad[i], 1, &g, &err) == SCALING_ERR_INVALID);
        CHECK(strstr(err.message, "a_g") != NULL);
        CHECK(scaling_groups_compute(1, 90, 980, bad[i], &g, &err) == SCALING_ERR_INVALID);
        CHECK(strstr(err.message, "d_s") != NULL);
        double A, w;
        CHECK(scaling_shaking_from_groups(bad[i], 3, 980, 1, &A, &w, &err) == SCALING_ERR_INVALID);
        CHECK(scaling_shaking_from_groups(1, 3, bad[i], 1, &A, &w, &err) == SCALING_ERR_INVALID);
    }
    CHECK(scaling_groups_compute(1e300, 1e300, 1e-300, 1, &g, &err) == SCALING_ERR_INVALID);
    CHECK(scaling_groups_compute(1, 90, 980, 1, NULL, &err) == SCALING_ERR_NULL);
}

int main(void)
{
    test_default_drive();
    test_gravity_invariance();
    test_refusals();
    return test_exit();
}
