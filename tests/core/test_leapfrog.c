/* SPDX-License-Identifier: MIT
 * Second-order convergence of the integrator. A sphere pressed into the floor by gravity and
 * released from an overlap above the static one oscillates on the linear spring without ever
 * leaving the floor; its height follows the damped oscillator exactly:
 *   x(t) = x_eq + A e^(-alpha t) (cos w1 t + (alpha / w1) sin w1 t),
 * alpha = C_n / 2m, w1^2 = k/m - alpha^2. The error at a fixed time must fall by ~4 each time
 * dt halves, both undamped (eps_n = 1) and damped (eps_n = 0.5, testing the predicted
 * velocities in the dashpot). */
#include <math.h>

#include "dem.h"
#include "test.h"

static double height_error(double eps, double dt, double t_end)
{
    double r = 0.5, m = 4.0 / 3.0 * M_PI * r * r * r * 2.7, k = 2.261947e9, g = 980;
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt;
    cfg.materials[0] = (struct dem_material){.eps_n = eps, .eps_t = 0.5, .mu_s = 0.7,
                                             .mu_r = 0.1, .k_n = k};
    cfg.n_walls = 1;
    cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_PLANE, .normal = {0, 0, 1}};
    cfg.gravity.g[2] = -g;
    struct dem_world *w = dem_world_create(1);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    double x_eq = m * g / k, a0 = 0.8 * x_eq; /* overlap oscillates in [0.2, 1.8] x_eq */
    struct dem_particle p = {.x = {0, 0, r - x_eq - a0}, .radius = r, .mass = m, .layer = -1};
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    uint64_t n = (uint64_t)llround(t_end / dt);
    CHECK(dem_world_advance(w, n) == DEM_OK);
    double c = dem_damping_coefficient(eps, k, m), al = c / (2 * m);
    double w1 = sqrt(k / m - al * al), t = dem_world_time(w);
    double ov = x_eq + a0 * exp(-al * t) * (cos(w1 * t) + al / w1 * sin(w1 * t));
    double z = dem_world_particles(w).x[0][2];
    dem_world_free(w);
    return fabs((r - z) - ov) / a0;
}

int main(void)
{
    double eps_list[] = {1.0, 0.5};
    for (int ie = 0; ie < 2; ie++) {
        double dt = 2e-6, t_end = 6.4e-4, e[4];
        for (int l = 0; l < 4; l++)
            e[l] = height_error(eps_list[ie], dt / (1 << l), t_end);
        for (int l = 0; l < 3; l++) {
            double ratio = e[l] / e[l + 1];
            printf("eps_n = %.1f: dt = %.3g s, error %.3e of the amplitude, ratio %.3f\n",
                   eps_list[ie], dt / (1 << l), e[l], ratio);
            CHECK(ratio > 3.6 && ratio < 4.4);
        }
        MEASURE(ie ? "convergence order, damped" : "convergence order, undamped",
                log2(e[0] / e[3]) / 3, "");
    }
    return test_exit();
}
