/* SPDX-License-Identifier: MIT
 * The wall tests only for particles near a wall (issue 16; contact.c wall_candidates,
 * contact_kernels.h cand_valid): a cylinder that moves only along its axis is tested, block by
 * block, only against the particles that were within 2 skin of it at the last rebuild, while the
 * block's displacement box says none moved that far across the axis. The trap is the common
 * motion: the list is rebuilt only when particles move relative to each other, so a bed drifting
 * sideways as one keeps its old list while it crosses the cylinder.
 *  1. A cluster of 640 spheres drifts as one (zero gravity, no rebuild) into a static cylinder,
 *     then bounces off it: at every step the engine's wall contacts are exactly the particles a
 *     brute-force test of every particle finds touching (dem_law_cylinder_rho, the kernels'
 *     own arithmetic). A candidate test that trusted the rebuild list without the displacement
 *     bound misses every contact of the drift (checked by hand: cand_valid returning 1 fails
 *     here at the first contact).
 *  2. The same with the cylinder shaken along its axis (the list in use) and with one shaken
 *     across it (the list not used): the same check. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dem.h"
#include "test.h"

#include "../../core/engine/contact_law.h"

static const double R = 10, RAD = 0.5;

static struct dem_world *cluster(double vx, const double dir[3], double amp)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = 1e-4;
    cfg.materials[0] = (struct dem_material){
        .eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.5, .mu_r = 0.1, .mu_t = 0, .k_n = 1e6, .k_t = 0};
    cfg.gravity = (struct dem_gravity){.kind = DEM_GRAVITY_CONSTANT, .g = {0, 0, 0}};
    cfg.n_walls = 1;
    cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_CYLINDER, .normal = {0, 0, 1}, .radius = R};
    if (amp > 0)
        cfg.walls[0].motion = (struct dem_motion){.kind = DEM_MOTION_SINE, .amplitude = amp,
                                                  .omega = 60,
                                                  .direction = {dir[0], dir[1], dir[2]}};
    struct dem_world *w = dem_world_create(640);
    CHECK(w && dem_world_configure(w, &cfg) == DEM_OK);
    for (int k = 0; k < 640; k++) { /* 8 x 8 x 10 lattice, 1.2 apart, about the axis */
        int ix = k % 8, iy = (k / 8) % 8, iz = k / 64;
        struct dem_particle p = {.x = {-4.2 + 1.2 * ix, -4.2 + 1.2 * iy, 1.2 * iz},
                                 .v = {vx, 0.3 * vx, 0},
                                 .radius = RAD,
                                 .mass = 4.0 / 3.0 * M_PI * RAD * RAD * RAD * 2.7,
                                 .layer = -1};
        CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    }
    CHECK(dem_world_start(w, 0) == DEM_OK);
    return w;
}

/* particles touching wall 0 now, tested one by one as the kernels test them */
static size_t brute(const struct dem_world *w)
{
    struct dem_particles_view v = dem_world_particles(w);
    double off[3], vel[3];
    dem_world_wall_state(w, 0, off, vel);
    const double o[3] = {off[0], off[1], off[2]}, ax[3] = {0, 0, 1};
    size_t n = 0;
    for (size_t i = 0; i < v.n; i++) {
        struct dem_vec3 pr;
        n += !dem_law_cylinder_out(dem_law_cylinder_rho(o, ax, v.x[i], &pr), R, v.x[i][3]);
    }
    return n;
}

static void run(const char *what, double vx, const double dir[3], double amp, int steps)
{
    struct dem_world *w = cluster(vx, dir, amp);
    if (!w)
        return;
    size_t bad = 0, touched = 0, most = 0;
    struct dem_diagnostics d;
    for (int k = 0; k < steps; k++) {
        CHECK(dem_world_step(w) == DEM_OK);
        dem_world_diagnostics(w, &d);
        size_t want = brute(w);
        bad += d.n_wall_contacts != want;
        touched += want > 0;
        most = want > most ? want : most;
    }
    printf("%s: %d steps, %zu with wall contacts (at most %zu), %llu rebuilds, %zu steps "
           "differing from the brute-force count\n",
           what, steps, touched, most, (unsigned long long)d.n_rebuilds, bad);
    CHECK(touched > 50); /* the cluster did reach the wall */
    CHECK(bad == 0);
    dem_world_free(w);
}

int main(void)
{
    const double z[3] = {0, 0, 1}, x[3] = {1, 0, 0};
    run("drift into a static cylinder", 100, z, 0, 1500);
    run("drift, cylinder shaken along its axis", 100, z, 0.5, 1500);
    run("drift, cylinder shaken across its axis", 100, x, 0.5, 1500);
    return test_exit();
}
