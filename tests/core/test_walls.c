/* SPDX-License-Identifier: MIT
 * Walls other than the plane, and moving walls:
 *  - a sphere riding a floor shaken as z = A sin(wt) (A = 1 cm, w = 93.9 rad/s, Gamma~ = 9)
 *    leaves it when the floor's downward acceleration first exceeds g, at wt = asin(1/Gamma~)
 *    = 6.38 deg, t = 1.186e-3 s (benchmarks.md sec. 2.7); the spring's response time
 *    (1/w0 = 2.5e-5 s) bounds the delay, so the tolerance is 3 %;
 *  - a head-on impact on the inside of the cylinder wall rebounds with eps_n (0.5 %);
 *  - a sphere at the bottom of a bowl carries mg with overlap mg/k_n;
 *  - the amplitude ramp: A grows linearly over N cycles, and the velocity is the exact
 *    derivative of the offset (finite differences). */
#include <math.h>

#include "dem.h"
#include "test.h"

static const double R = 0.5, RHO = 2.7, K = 2.261947e9, G = 980;

static double mass(void)
{
    return 4.0 / 3.0 * M_PI * R * R * R * RHO;
}

static struct dem_world *one(struct dem_wall wall, double dt, double g, struct dem_particle p)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt;
    cfg.materials[0] = (struct dem_material){.eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7,
                                             .mu_r = 0.1, .k_n = K};
    cfg.n_walls = 1;
    cfg.walls[0] = wall;
    cfg.gravity.g[2] = -g;
    struct dem_world *w = dem_world_create(1);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    return w;
}

int main(void)
{
    double m = mass();
    /* shaken floor: start riding it (velocity A w upwards, resting overlap) */
    double A = 1, om = 3 * sqrt(G / 1.0);
    struct dem_wall floor = {.kind = DEM_WALL_PLANE, .normal = {0, 0, 1},
                             .motion = {.kind = DEM_MOTION_SINE, .amplitude = A, .omega = om,
                                        .direction = {0, 0, 1}}};
    struct dem_particle p = {.x = {0, 0, R - m * G / K}, .v = {0, 0, A * om}, .radius = R,
                             .mass = m, .layer = -1};
    struct dem_world *w = one(floor, 1.851201e-7, G, p);
    double t_off = NAN;
    for (int n = 0; n < 200000 && isnan(t_off); n++) {
        CHECK(dem_world_step(w) == DEM_OK);
        double off[3], vel[3];
        dem_world_wall_state(w, 0, off, vel);
        if (dem_world_particles(w).x[0][2] - R > off[2])
            t_off = dem_world_time(w);
    }
    double t_want = asin(1.0 / (A * om * om / G)) / om;
    CHECK_REL(t_off, t_want, 0.03);
    MEASURE("lift-off from the shaken floor: error", t_off / t_want - 1, "(relative)");
    dem_world_free(w);

    /* cylinder: radial head-on impact on the inner wall */
    double vin = 50;
    double c = dem_damping_coefficient(0.5, K, m), al = c / (2 * m);
    double tc = M_PI / sqrt(K / m - al * al);
    struct dem_wall cyl = {.kind = DEM_WALL_CYLINDER, .normal = {0, 0, 1}, .radius = 5};
    struct dem_particle q = {.x = {5 - R - 3 * vin * tc / 200, 0, 0}, .v = {vin, 0, 0},
                             .radius = R, .mass = m, .layer = -1};
    w = one(cyl, tc / 200, 0, q);
    CHECK(dem_world_advance(w, 600) == DEM_OK);
    double vout = dem_world_particles(w).v[0][0];
    CHECK_REL(-vout / vin, 0.5, 0.005);
    MEASURE("cylinder wall restitution error", -vout / vin / 0.5 - 1, "(relative)");
    dem_world_free(w);

    /* bowl: resting at the bottom of a sphere of radius 10 centred at z = 10 */
    struct dem_wall bowl = {.kind = DEM_WALL_BOWL, .point = {0, 0, 10}, .normal = {0, 0, 1},
                            .radius = 10, .cap = 0};
    struct dem_particle b = {.x = {0, 0, R}, .radius = R, .mass = m, .layer = -1};
    w = one(bowl, 1.851201e-6, G, b);
    CHECK(dem_world_advance(w, 20000) == DEM_OK);
    double ov = R - dem_world_particles(w).x[0][2];
    CHECK_REL(ov, m * G / K, 1e-6);
    struct dem_diagnostics d;
    dem_world_diagnostics(w, &d);
    CHECK_REL(d.wall_force[0][2], -m * G, 1e-8); /* residual ringing of the damped spring */
    MEASURE("bowl resting overlap / (mg/k_n) - 1", ov / (m * G / K) - 1, "");
    dem_world_free(w);

    /* amplitude ramp over 5 cycles */
    struct dem_motion ramp = {.kind = DEM_MOTION_SINE, .amplitude = 2, .omega = om,
                              .direction = {0, 0, 1}, .ramp_cycles = 5};
    double T = 2 * M_PI / om, worst = 0;
    for (int i = 1; i < 400; i++) {
        double t = i * 0.0173 * T, h = 1e-7, o1[3], o2[3], o[3], v[3];
        dem_motion_eval(&ramp, t, o, v);
        dem_motion_eval(&ramp, t - h, o1, v);
        dem_motion_eval(&ramp, t + h, o2, v);
        dem_motion_eval(&ramp, t, o, v);
        if (fabs(t - 5 * T) > 2 * h)
            worst = fmax(worst, fabs((o2[2] - o1[2]) / (2 * h) - v[2]) / (2 * om));
        double a_now = t < 5 * T ? 2 * t / (5 * T) : 2;
        CHECK_ABS(o[2], a_now * sin(om * t), 1e-12);
    }
    CHECK(worst < 1e-6);
    MEASURE("ramp: velocity vs finite difference of the offset", worst, "(relative)");
    return test_exit();
}
