/* SPDX-License-Identifier: MIT
 * Head-on normal impacts of the linear spring-dashpot, particle-particle and particle-wall,
 * against the exact solution of the damped oscillator (S12 sec. 2.6; benchmarks.md sec. 2.1):
 *   restitution v_out / v_in = eps_n, contact duration pi / w1, w1^2 = k/mu - (C_n / 2 mu)^2,
 * independent of the impact speed. With >= 200 steps per contact: restitution within 0.5 % and
 * duration within 1 % for eps_n = 0.1 ... 0.9 at 10, 50 and 200 cm/s. At M14's dt (about 31
 * steps per small-small contact) the error is reported, and the order of convergence is
 * measured by halving dt twice (second order expected: ratio about 4). */
#include <math.h>

#include "dem.h"
#include "test.h"

static const double RHO = 2.7, R = 0.5;

struct impact {
    double restitution; /* |v_out / v_in| along the normal */
    double duration;    /* contact time, from interpolated zero crossings of the overlap [s] */
    double t_exact;     /* pi / w1 */
};

/* wall = 0: two equal spheres approaching at v_rel; wall = 1: one sphere onto a plane.
 * phase in [0, 1) shifts the start so the contact onset falls at a different sub-step time. */
static struct impact impact(int wall, double eps, double v_rel, double steps_per_contact,
                            double phase)
{
    double m = 4.0 / 3.0 * M_PI * R * R * R * RHO;
    double k = 2.261947e9;
    double mu = wall ? m : 0.5 * m;
    double c = dem_damping_coefficient(eps, k, mu);
    double w0 = sqrt(k / mu), al = c / (2 * mu);
    double w1 = sqrt(w0 * w0 - al * al);
    struct impact out = {.t_exact = M_PI / w1};
    double dt = out.t_exact / steps_per_contact;

    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt;
    cfg.materials[0] = (struct dem_material){.eps_n = eps, .eps_t = 0.5, .mu_s = 0.7,
                                             .mu_r = 0.1, .k_n = k};
    double gap = (3.0 + phase) * v_rel * dt; /* a few steps before contact */
    if (wall) {
        cfg.n_walls = 1;
        cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_PLANE, .normal = {1, 0, 0}};
    }
    struct dem_world *w = dem_world_create(2);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    if (wall) {
        struct dem_particle a = {.x = {R + gap, 0, 0}, .v = {-v_rel, 0, 0}, .radius = R,
                                 .mass = m, .layer = -1};
        CHECK(dem_world_add_particle(w, &a) == DEM_OK);
    } else {
        struct dem_particle a = {.x = {-R - 0.5 * gap, 0, 0}, .v = {0.5 * v_rel, 0, 0},
                                 .radius = R, .mass = m, .layer = -1};
        struct dem_particle b = {.x = {R + 0.5 * gap, 0, 0}, .v = {-0.5 * v_rel, 0, 0},
                                 .radius = R, .mass = m, .layer = -1};
        CHECK(dem_world_add_particle(w, &a) == DEM_OK);
        CHECK(dem_world_add_particle(w, &b) == DEM_OK);
    }
    CHECK(dem_world_start(w, 0.0) == DEM_OK);
    double prev_ov = -1, t_on = NAN, t_off = NAN;
    for (int n = 0; n < 100000; n++) {
        CHECK(dem_world_step(w) == DEM_OK);
        struct dem_particles_view pv = dem_world_particles(w);
        double ov = wall ? R - pv.x[0][0] : 2 * R - (pv.x[1][0] - pv.x[0][0]);
        double t = dem_world_time(w);
        if (prev_ov <= 0 && ov > 0 && isnan(t_on))
            t_on = t - dt * ov / (ov - prev_ov);
        if (prev_ov > 0 && ov <= 0) {
            t_off = t - dt * ov / (ov - prev_ov);
            /* run a few more steps so the velocities are free-flight values */
            CHECK(dem_world_advance(w, 3) == DEM_OK);
            pv = dem_world_particles(w);
            double vout = wall ? pv.v[0][0] : pv.v[1][0] - pv.v[0][0];
            out.restitution = fabs(vout) / v_rel;
            break;
        }
        prev_ov = ov;
    }
    out.duration = t_off - t_on;
    dem_world_free(w);
    return out;
}

int main(void)
{
    const double eps_list[] = {0.1, 0.3, 0.5, 0.7, 0.9};
    const double speeds[] = {10, 50, 200};
    double worst_e = 0, worst_t = 0;
    for (int wall = 0; wall <= 1; wall++) {
        for (size_t ie = 0; ie < 5; ie++) {
            double e_min = INFINITY, e_max = -INFINITY;
            for (size_t iv = 0; iv < 3; iv++) {
                struct impact r = impact(wall, eps_list[ie], speeds[iv], 200, 0.37);
                double ee = r.restitution / eps_list[ie] - 1, te = r.duration / r.t_exact - 1;
                CHECK_ABS(ee, 0, 0.005);
                CHECK_ABS(te, 0, 0.01);
                worst_e = fmax(worst_e, fabs(ee));
                worst_t = fmax(worst_t, fabs(te));
                e_min = fmin(e_min, r.restitution);
                e_max = fmax(e_max, r.restitution);
            }
            /* speed independence: the three speeds agree to 0.5 % */
            CHECK((e_max - e_min) / eps_list[ie] < 0.005);
        }
    }
    MEASURE("worst restitution error at 200 steps/contact", worst_e, "(relative)");
    MEASURE("worst contact-duration error at 200 steps/contact", worst_t, "(relative)");

    /* M14's dt: 1.851201e-6 s, i.e. pi/w1 / dt = 30.72 steps for a small-small pair at
     * eps = 0.5. Average over sub-step phases of the onset; then dt/2 and dt/4. */
    double m = 4.0 / 3.0 * M_PI * R * R * R * RHO;
    for (int wall = 0; wall <= 1; wall++) {
        double k = 2.261947e9, mu = wall ? m : 0.5 * m;
        double c = dem_damping_coefficient(0.5, k, mu);
        double w0 = sqrt(k / mu), al = c / (2 * mu);
        double steps0 = M_PI / sqrt(w0 * w0 - al * al) / 1.851201e-6;
        double err[3], worst0 = 0;
        for (int lev = 0; lev < 3; lev++) {
            double sum = 0, worst = 0;
            int nph = 10;
            for (int ph = 0; ph < nph; ph++) {
                struct impact r = impact(wall, 0.5, 100, steps0 * (1 << lev), (ph + 0.5) / nph);
                double ee = r.restitution / 0.5 - 1;
                sum += ee;
                worst = fmax(worst, fabs(ee));
            }
            err[lev] = sum / nph;
            if (lev == 0)
                worst0 = worst;
            printf("%s eps_n = 0.5, %.1f steps/contact: mean restitution error %+.4f %%, worst "
                   "%.4f %%\n",
                   wall ? "sphere-wall  " : "sphere-sphere", steps0 * (1 << lev), 100 * err[lev],
                   100 * worst);
        }
        double order = log2(fabs(err[0] / err[1])), order2 = log2(fabs(err[1] / err[2]));
        MEASURE(wall ? "sphere-wall convergence order" : "sphere-sphere convergence order",
                0.5 * (order + order2), "");
        /* regolith must do clearly better than velocity-Verlet codes' 3.6 % */
        CHECK(worst0 < 0.01);
        CHECK(order > 1.7 && order2 > 1.7);
    }
    return test_exit();
}
