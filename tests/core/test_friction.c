/* SPDX-License-Identifier: MIT
 * Friction against exact solutions (benchmarks.md sec. 2; physics.md sec. 4-5):
 *  - a sphere sliding on the floor starts rolling at t = 2 v0 / (7 mu_s g) with v = 5 v0 / 7;
 *  - rolling friction decelerates a rolling sphere at (5/7) mu_r g and stops it at
 *    t = 7 v0 / (5 mu_r g) without reversing it (PKDGRAV's limiter);
 *  - a sphere resting on the floor carries mg with overlap mg / k_n;
 *  - oblique impact of a spinning sphere on a wall (Chung & Ooi 2011 test 6): in the sliding
 *    regime psi < 1 the contact-point tangential velocity ratio beta = psi - 1 (rigid Coulomb;
 *    within 0.05, the PKDGRAV slip rule's viscous cap explains the gap, see oblique_impacts);
 *    when the contact sticks throughout (mu_s large) beta = -eps_t of S12 eq. 35, the exact
 *    result for the linear tangential spring-dashpot;
 *  - twisting friction stops a sphere spinning about the normal without reversing it. */
#include <math.h>

#include "dem.h"
#include "test.h"

static const double G = 980.0;

static struct dem_world *floor_world(double r, double rho, double k_n, double dt,
                                     struct dem_material mat, double g, size_t n)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt;
    mat.k_n = k_n;
    cfg.materials[0] = mat;
    cfg.n_walls = 1;
    cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_PLANE, .normal = {0, 0, 1}};
    cfg.gravity.g[2] = -g;
    struct dem_world *w = dem_world_create(n);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    (void)r;
    (void)rho;
    return w;
}

static void sliding_to_rolling(void)
{
    double r = 0.5, rho = 2.7, m = 4.0 / 3.0 * M_PI * r * r * r * rho, k = 2.261947e9;
    double dt = 1.851201e-6, v0 = 100, mu = 0.7;
    struct dem_material mat = {.eps_n = 0.5, .eps_t = 0.5, .mu_s = mu, .mu_r = 0};
    struct dem_world *w = floor_world(r, rho, k, dt, mat, G, 1);
    struct dem_particle p = {.x = {0, 0, r - m * G / k}, .v = {v0, 0, 0}, .radius = r,
                             .mass = m, .layer = -1};
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    double t_roll = NAN, x_roll = NAN;
    double t_want = 2 * v0 / (7 * mu * G);
    while (dem_world_time(w) < 2 * t_want) {
        CHECK(dem_world_step(w) == DEM_OK);
        struct dem_particles_view v = dem_world_particles(w);
        double slip = v.v[0][0] - v.w[0][1] * (r - (r - v.x[0][2]));
        if (isnan(t_roll) && slip < 0.05) {
            t_roll = dem_world_time(w);
            x_roll = v.x[0][0];
        }
    }
    struct dem_particles_view v = dem_world_particles(w);
    CHECK_REL(t_roll, t_want, 0.01);
    CHECK_REL(v.v[0][0], 5.0 / 7.0 * v0, 0.01);
    CHECK_REL(v.w[0][1] * r, 5.0 / 7.0 * v0, 0.01);
    CHECK_REL(x_roll, 12 * v0 * v0 / (49 * mu * G), 0.01);
    MEASURE("sliding->rolling time error", t_roll / t_want - 1, "(relative)");
    MEASURE("rolling speed error (5/7 v0)", v.v[0][0] / (5.0 / 7.0 * v0) - 1, "(relative)");
    MEASURE("slip distance error", x_roll / (12 * v0 * v0 / (49 * mu * G)) - 1, "(relative)");
    dem_world_free(w);
}

static void rolling_friction(void)
{
    double r = 0.5, rho = 2.7, m = 4.0 / 3.0 * M_PI * r * r * r * rho, k = 2.261947e9;
    double dt = 1.851201e-6, v0 = 10, mu_r = 0.1;
    struct dem_material mat = {.eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7, .mu_r = mu_r};
    struct dem_world *w = floor_world(r, rho, k, dt, mat, G, 1);
    double z = r - m * G / k;
    struct dem_particle p = {.x = {0, 0, z}, .v = {v0, 0, 0}, .w = {0, v0 / z, 0}, .radius = r,
                             .mass = m, .layer = -1};
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    /* lever = r - overlap = z: a = (5/7) mu_r g z / r */
    double a = 5.0 / 7.0 * mu_r * G * z / r;
    double t_want = v0 / a, t_stop = NAN, x_stop = NAN, v_min = INFINITY;
    while (dem_world_time(w) < 1.5 * t_want) {
        CHECK(dem_world_step(w) == DEM_OK);
        struct dem_particles_view v = dem_world_particles(w);
        if (isnan(t_stop) && v.v[0][0] < 1e-3 * v0) {
            t_stop = dem_world_time(w);
            x_stop = v.x[0][0];
        }
        if (!isnan(t_stop))
            v_min = fmin(v_min, v.v[0][0]);
    }
    CHECK_REL(t_stop, t_want, 0.01);
    CHECK_REL(x_stop, v0 * v0 / (2 * a), 0.01);
    CHECK(v_min > -1e-3 * v0); /* stopped, not reversed */
    MEASURE("rolling-friction stop time error", t_stop / t_want - 1, "(relative)");
    MEASURE("rolling-friction stop distance error", x_stop / (v0 * v0 / (2 * a)) - 1,
            "(relative)");
    MEASURE("largest backward speed after stopping", -v_min, "cm/s");
    dem_world_free(w);
}

static void resting_load(void)
{
    double r = 0.5, rho = 2.7, m = 4.0 / 3.0 * M_PI * r * r * r * rho, k = 2.261947e9;
    struct dem_material mat = {.eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7, .mu_r = 0.1};
    struct dem_world *w = floor_world(r, rho, k, 1.851201e-6, mat, G, 1);
    struct dem_particle p = {.x = {0, 0, r}, .radius = r, .mass = m, .layer = -1};
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    CHECK(dem_world_advance(w, 20000) == DEM_OK);
    struct dem_diagnostics d;
    dem_world_diagnostics(w, &d);
    struct dem_particles_view v = dem_world_particles(w);
    double overlap = r - v.x[0][2];
    CHECK_REL(overlap, m * G / k, 1e-6);
    CHECK_REL(d.wall_force[0][2], -m * G, 1e-9);
    MEASURE("resting overlap / (mg/k_n) - 1", overlap / (m * G / k) - 1, "");
    MEASURE("floor load / mg - 1", d.wall_force[0][2] / (-m * G) - 1, "");
    dem_world_free(w);
}

/* Chung & Ooi test 6: R = 10 cm, rho = 2.7, v_n = 20 cm/s, mu = 0.4, e = 0.5; a spin w0 about
 * y gives the contact point a tangential speed v_t = w0 R. Returns beta = -v'_ct / v_ct. */
static double oblique(double psi, double mu_s, double eps_t, double *spin_ratio)
{
    double r = 10, rho = 2.7, m = 4.0 / 3.0 * M_PI * r * r * r * rho, vn = 20, e = 0.5;
    double k, dt0;
    dem_stiffness_rule(r, rho, vn, 0.01, 100, &k, &dt0);
    double mu_c = 0.4;
    double vt = 3.5 * mu_c * (1 + e) * vn / psi;
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt0;
    cfg.materials[0] = (struct dem_material){.eps_n = e, .eps_t = eps_t, .mu_s = mu_s,
                                             .mu_r = 0, .k_n = k};
    cfg.n_walls = 1;
    cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_PLANE, .normal = {0, 0, 1}};
    struct dem_world *w = dem_world_create(1);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    /* contact point velocity: v + w x (-R z) = (w_y * -R?) ; w = (0, -vt/R, 0) gives +vt in x */
    struct dem_particle p = {.x = {0, 0, r + 2.5 * vn * dt0}, .v = {0, 0, -vn},
                             .w = {0, -vt / r, 0}, .radius = r, .mass = m, .layer = -1};
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    int touched = 0;
    for (int n = 0; n < 1000000; n++) {
        CHECK(dem_world_step(w) == DEM_OK);
        struct dem_diagnostics d;
        dem_world_diagnostics(w, &d);
        if (d.n_wall_contacts)
            touched = 1;
        else if (touched)
            break;
    }
    CHECK(dem_world_advance(w, 3) == DEM_OK);
    struct dem_particles_view v = dem_world_particles(w);
    double vct = v.v[0][0] - v.w[0][1] * r; /* contact point: v + w x (-R z) */
    *spin_ratio = -v.w[0][1] * r / vt;
    dem_world_free(w);
    return -vct / vt;
}

static void oblique_impacts(void)
{
    /* Sliding regime: rigid Coulomb beta = psi - 1. The PKDGRAV slip rule caps the sliding
     * force at F_T = min(mu_s N, C_t |u_t|): friction is Coulomb only while the slip speed
     * exceeds mu_s N / C_t and viscous below it (near the start and end of the contact, and as
     * psi -> 1 where the slip dies out), so the model transfers slightly less impulse than a
     * rigid Coulomb contact. At M14's eps_t = 0.5 the measured beta and spin stay within 0.05
     * of the rigid values (0.013 at psi = 0.2, 0.037 at psi = 0.8). */
    const double psis[] = {0.2, 0.5, 0.8};
    for (int i = 0; i < 3; i++) {
        double sr, beta = oblique(psis[i], 0.4, 0.5, &sr);
        printf("Chung-Ooi 6, sliding psi = %.2f: beta = %+.4f (rigid %+.4f), spin ratio %.4f "
               "(rigid %.4f)\n",
               psis[i], beta, psis[i] - 1, sr, 1 - 2.5 / 3.5 * psis[i]);
        CHECK_ABS(beta, psis[i] - 1, 0.05);
        CHECK_ABS(sr, 1 - 2.5 / 3.5 * psis[i], 0.05);
        CHECK(beta < 0); /* still sliding: the contact point never reverses */
    }
    /* sticking throughout: S12 eq. 35 with k_t = 2/7 k_n */
    for (int ie = 0; ie < 2; ie++) {
        double eps = ie ? 0.999 : 0.5;
        double le = log(0.5), xi = -le / sqrt(M_PI * M_PI + le * le); /* eps_n = 0.5 */
        double w0 = 1.0, an = xi * w0, w1n = sqrt(w0 * w0 - an * an);
        double let = log(eps);
        /* C_t = -2 ln eps_t sqrt(k_t mu/(pi^2 + ln^2)), alpha_t = 7 C_t / (4 mu),
         * w0t^2 = 7 k_t / (2 mu) = w0^2 for k_t = 2/7 k_n */
        double at = 7.0 / 4.0 * (-2 * let) * sqrt(2.0 / 7.0 / (M_PI * M_PI + let * let)) * w0;
        double w1t = sqrt(w0 * w0 - at * at);
        double eps_t = exp(-at * M_PI / w1n) *
                       (cos(M_PI * w1t / w1n) - at / w1t * sin(M_PI * w1t / w1n));
        double sr, beta = oblique(4.0, 1e6, eps, &sr);
        printf("Chung-Ooi 6, sticking eps_t = %.3f: beta = %+.4f, S12 eq. 35 gives %+.4f\n", eps,
               beta, -eps_t);
        /* discretisation error at 100 steps per contact: 0.004 (eps_t 0.5), 0.02 (0.999);
         * at 400 steps 0.0005 and 0.007 */
        CHECK_ABS(beta, -eps_t, 0.025);
    }
}

/* The contact circle of a resting sphere is tiny (r_c = sqrt(2 r mg/k_n) = 7.7e-4 cm), so the
 * twisting torque is weak: a slow initial spin keeps the test short. */
static void twisting_friction(void)
{
    const double W0 = 0.05; /* rad/s */
    double r = 0.5, rho = 2.7, m = 4.0 / 3.0 * M_PI * r * r * r * rho, k = 2.261947e9;
    struct dem_material mat = {.eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7, .mu_r = 0, .mu_t = 0.1};
    struct dem_world *w = floor_world(r, rho, k, 1.851201e-6, mat, G, 1);
    double z = r - m * G / k;
    struct dem_particle p = {.x = {0, 0, z}, .w = {0, 0, W0}, .radius = r, .mass = m,
                             .layer = -1};
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    /* torque mu_t r_c m g with r_c = sqrt(r^2 - z^2): dw/dt = mu_t r_c m g / I */
    double rc = sqrt(r * r - z * z), alpha = 0.1 * rc * m * G / (0.4 * m * r * r);
    double t_want = W0 / alpha, t_stop = NAN, w_min = INFINITY;
    while (dem_world_time(w) < 1.5 * t_want) {
        CHECK(dem_world_step(w) == DEM_OK);
        struct dem_particles_view v = dem_world_particles(w);
        if (isnan(t_stop) && v.w[0][2] < 1e-3 * W0)
            t_stop = dem_world_time(w);
        if (!isnan(t_stop))
            w_min = fmin(w_min, v.w[0][2]);
    }
    CHECK_REL(t_stop, t_want, 0.01);
    CHECK(w_min > -1e-3 * W0);
    MEASURE("twisting-friction stop time error", t_stop / t_want - 1, "(relative)");
    dem_world_free(w);
}

int main(void)
{
    sliding_to_rolling();
    rolling_friction();
    resting_load();
    oblique_impacts();
    twisting_friction();
    return test_exit();
}
