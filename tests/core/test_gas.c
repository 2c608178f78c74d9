/* SPDX-License-Identifier: MIT
 * Conservation:
 *  - an elastic (eps_n = 1), frictionless gas of 216 spheres in a closed box, at 50 steps per
 *    contact, keeps its energy (kinetic + elastic in the contact springs) within 1e-3 (relative) over 1e5 steps; the drift is
 *    reported, and again at 100 steps per contact over the same simulated time to show how it
 *    scales with dt;
 *  - without walls or gravity, total linear momentum is conserved to round-off with the full
 *    model (damping, friction, rolling friction on). */
#include <math.h>

#include <gsl/gsl_rng.h>

#include "dem.h"
#include "test.h"

static const double R = 0.5, RHO = 2.7, K = 2.261947e9;

static double mass(void)
{
    return 4.0 / 3.0 * M_PI * R * R * R * RHO;
}

/* 6 x 6 x 6 spheres on a jittered lattice in a cube of side L, random velocities. */
static struct dem_world *gas(double dt, int walls, struct dem_material mat, double spacing)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt;
    mat.k_n = K;
    cfg.materials[0] = mat;
    double L = 6 * spacing;
    if (walls) {
        const double nrm[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        cfg.n_walls = 6;
        for (int i = 0; i < 6; i++) {
            cfg.walls[i] = (struct dem_wall){.kind = DEM_WALL_PLANE};
            for (int k = 0; k < 3; k++) {
                cfg.walls[i].normal[k] = nrm[i][k];
                cfg.walls[i].point[k] = nrm[i][k] < 0 ? L : 0;
            }
        }
    }
    struct dem_world *w = dem_world_create(216);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 42);
    for (int i = 0; i < 216; i++) {
        struct dem_particle p = {.radius = R, .mass = mass(), .layer = -1};
        int c[3] = {i % 6, i / 6 % 6, i / 36};
        for (int k = 0; k < 3; k++) {
            p.x[k] = (c[k] + 0.5) * spacing + 0.1 * (gsl_rng_uniform(rng) - 0.5);
            p.v[k] = 100 * (gsl_rng_uniform(rng) - 0.5);
        }
        CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    }
    gsl_rng_free(rng);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    return w;
}

static double energy(const struct dem_world *w)
{
    struct dem_diagnostics d;
    dem_world_diagnostics(w, &d);
    return d.kinetic_energy + d.elastic_energy;
}

/* Largest relative energy deviation over n steps; counts contacts seen. */
static double energy_drift(double steps_per_contact, uint64_t n, size_t *collisions)
{
    double t_c = M_PI * sqrt(0.5 * mass() / K);
    struct dem_material mat = {.eps_n = 1, .eps_t = 1, .mu_s = 0, .mu_r = 0};
    struct dem_world *w = gas(t_c / steps_per_contact, 1, mat, 1.6);
    double e0 = energy(w), worst = 0;
    *collisions = 0;
    for (uint64_t s = 0; s < n; s++) {
        CHECK(dem_world_step(w) == DEM_OK);
        if (s % 100 == 0) {
            struct dem_diagnostics d;
            dem_world_diagnostics(w, &d);
            *collisions += d.n_contacts;
            worst = fmax(worst, fabs(energy(w) / e0 - 1));
        }
    }
    worst = fmax(worst, fabs(energy(w) / e0 - 1));
    dem_world_free(w);
    return worst;
}

int main(void)
{
    size_t c50, c100;
    double d50 = energy_drift(50, 100000, &c50);
    double d100 = energy_drift(100, 200000, &c100);
    MEASURE("elastic gas, 50 steps/contact, 1e5 steps: max |dE/E|", d50, "");
    MEASURE("elastic gas, 100 steps/contact, same time: max |dE/E|", d100, "");
    MEASURE("drift ratio (dt halved)", d50 / d100, "");
    MEASURE("contacts sampled (every 100 steps), 50 steps/contact", (double)c50, "");
    CHECK(c50 > 100); /* the gas really collides */
    CHECK(d50 < 1e-3);
    CHECK(d100 < d50);

    /* momentum: dense cluster, full model, no walls */
    struct dem_material mat = {.eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7, .mu_r = 0.1,
                               .mu_t = 0.05};
    struct dem_world *w = gas(1.851201e-6, 0, mat, 1.12);
    struct dem_diagnostics d0, d1;
    dem_world_diagnostics(w, &d0);
    double scale = 0;
    struct dem_particles_view v = dem_world_particles(w);
    for (size_t i = 0; i < v.n; i++)
        scale += v.mass[i] * sqrt(v.v[i][0] * v.v[i][0] + v.v[i][1] * v.v[i][1] +
                                  v.v[i][2] * v.v[i][2]);
    CHECK(dem_world_advance(w, 20000) == DEM_OK);
    dem_world_diagnostics(w, &d1);
    double dp = 0;
    for (int k = 0; k < 3; k++)
        dp = fmax(dp, fabs(d1.momentum[k] - d0.momentum[k]));
    MEASURE("momentum change / sum m|v| over 2e4 steps (full model, no walls)", dp / scale, "");
    CHECK(dp / scale < 1e-12);
    CHECK(d1.kinetic_energy < d0.kinetic_energy); /* the collisions did dissipate */
    dem_world_free(w);
    return test_exit();
}
