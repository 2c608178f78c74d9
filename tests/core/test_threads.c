/* SPDX-License-Identifier: MIT
 * Determinism of the fast paths (issue 7):
 *  - a dense, shaken bed (600 spheres of two materials and a 3:1 intruder in a shaking cylinder
 *    on a shaking floor, all friction terms on, ~400 contacts) gives bit-identical positions, velocities and
 *    spins after 600 steps on 1 and on 2 threads (one call, step by step, or in chunks from
 *    inside the caller's own OpenMP region, one world per thread), and on 3 threads under
 *    random jolts (whose gravity the team's master draws: core/engine/domain.c); a bed thrown
 *    at the floor stops as unstable at the same step with the same message on 1 and 2 threads;
 *  - the contact kernels compiled for each instruction set this CPU runs (portable SSE2, AVX2,
 *    AVX-512) give bit-identical trajectories, also in a bowl;
 *  - the elastic energy computed on request equals what the kernels' state implies (sanity:
 *    positive and finite in the dense bed). */
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <gsl/gsl_rng.h>

#include "dem.h"
#include "test.h"

static int jolts; /* bed(): random jolts of gravity instead of a constant vector */
static int crash; /* bed(): every sphere thrown down at 30-40 m/s (the run must stop) */

static struct dem_world *bed(int n_threads, int bowl)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = 1.851201e-5; /* 100x softer springs than M14 so the bed settles within the test */
    cfg.n_threads = n_threads;
    cfg.n_materials = 2;
    cfg.materials[0] = (struct dem_material){.eps_n = 0.5, .eps_t = 0.5, .mu_s = 0.7,
                                             .mu_r = 0.1, .mu_t = 0.1, .k_n = 2.261947e7};
    cfg.materials[1] = (struct dem_material){.eps_n = 0.8, .eps_t = 0.6, .mu_s = 0.4,
                                             .mu_r = 0.05, .mu_t = 0, .k_n = 1e7};
    cfg.gravity = (struct dem_gravity){.kind = DEM_GRAVITY_CONSTANT, .g = {0, 0, -980}};
    if (jolts) /* jolts of 2-4 ms with breaks of 1-3 ms: several in the test's 11 ms */
        cfg.gravity = (struct dem_gravity){.kind = DEM_GRAVITY_JOLT_RANDOM, .g = {0, 0, -980},
                                           .on_min = 0.002, .on_max = 0.004,
                                           .break_min = 0.001, .break_max = 0.003, .seed = 5};
    struct dem_motion mo = {.kind = DEM_MOTION_SINE, .amplitude = 0.05, .omega = 93.915,
                            .direction = {0, 0, 1}};
    if (bowl) {
        cfg.n_walls = 1;
        cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_BOWL, .point = {0, 0, 8},
                                         .normal = {0, 0, 1}, .radius = 8, .cap = 4,
                                         .material = 1, .motion = mo};
    } else {
        cfg.n_walls = 2;
        cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_PLANE, .normal = {0, 0, 1},
                                         .material = 0, .motion = mo};
        cfg.walls[1] = (struct dem_wall){.kind = DEM_WALL_CYLINDER, .normal = {0, 0, 1},
                                         .radius = 4, .material = 1, .motion = mo};
    }
    struct dem_world *w = dem_world_create(600);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    struct dem_particle in = {.x = {0, 0, bowl ? 1.6 : 1.5}, .radius = 1.5, .mass = 38.17,
                              .tags = DEM_TAG_INTRUDER, .layer = -1};
    CHECK(dem_world_add_particle(w, &in) == DEM_OK);
    size_t n = 1;
    for (int l = 0; n < 600; l++)
        for (int a = -4; a <= 4 && n < 600; a++)
            for (int c = -4; c <= 4 && n < 600; c++) {
                double x = a * 0.981, y = c * 0.981, z = 0.49 + 0.98 * l;
                double lim = bowl ? 3.0 : 3.4;
                if (x * x + y * y > lim * lim || (l < 4 && x * x + y * y < 4.2))
                    continue;
                if (bowl) /* columns standing just above the bowl's surface */
                    z += 8 - sqrt(64 - x * x - y * y) + 0.05;
                /* columns of touching spheres: gravity and the shaking load every contact */
                struct dem_particle p = {.x = {x, y, z},
                                         .v = {4 * (gsl_rng_uniform(rng) - 0.5),
                                               4 * (gsl_rng_uniform(rng) - 0.5),
                                               crash ? -3000 - 1000 * gsl_rng_uniform(rng) : 0},
                                         .w = {20 * (gsl_rng_uniform(rng) - 0.5), 0,
                                               20 * (gsl_rng_uniform(rng) - 0.5)},
                                         .radius = 0.49, .mass = 1.3,
                                         .material = (int)(n % 3 == 0), .layer = l};
                CHECK(dem_world_add_particle(w, &p) == DEM_OK);
                n++;
            }
    gsl_rng_free(rng);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    return w;
}

static int same_state(const struct dem_world *a, const struct dem_world *b)
{
    struct dem_particles_view u = dem_world_particles(a), v = dem_world_particles(b);
    size_t bytes = u.n * 4 * sizeof(double);
    return u.n == v.n && !memcmp(u.x, v.x, bytes) && !memcmp(u.v, v.v, bytes) &&
           !memcmp(u.w, v.w, bytes);
}

static struct dem_world *run(int n_threads, int bowl, const char *isa, uint64_t steps)
{
    if (isa)
        setenv("REGOLITH_ISA", isa, 1);
    else
        unsetenv("REGOLITH_ISA");
    struct dem_world *w = bed(n_threads, bowl);
    enum dem_status s = dem_world_advance(w, steps);
    if (s)
        fprintf(stderr, "%s\n", dem_world_error(w));
    CHECK(s == DEM_OK);
    return w;
}

int main(void)
{
    const uint64_t steps = 600;
    struct dem_world *w1 = run(1, 0, NULL, steps), *w2 = run(2, 0, NULL, steps);
    struct dem_diagnostics d;
    dem_world_diagnostics(w1, &d);
    MEASURE("contacts in the shaken bed at the end", (double)d.n_contacts, "");
    MEASURE("wall contacts", (double)d.n_wall_contacts, "");
    CHECK(d.n_contacts > 250);
    CHECK(d.elastic_energy > 0 && isfinite(d.elastic_energy));
    CHECK(same_state(w1, w2));
    printf("1 vs 2 threads (%s kernels): %s\n", dem_world_isa(w1),
           same_state(w1, w2) ? "bit-identical" : "DIFFERENT");
    dem_world_free(w2);
    w2 = run(2, 0, NULL, 1); /* one step at a time as well */
    for (uint64_t k = 1; k < steps; k++)
        CHECK(dem_world_step(w2) == DEM_OK);
    CHECK(same_state(w1, w2));
    dem_world_free(w2);
#ifdef _OPENMP
    /* one world per thread of the caller's own parallel region (each world on one thread, and
     * a world asking for 2 threads inside it), in chunks of 100 steps */
    struct dem_world *ws[2] = {bed(1, 0), bed(2, 0)};
    int ok[2] = {1, 1};
#pragma omp parallel num_threads(2)
    {
        int t = omp_get_thread_num();
        for (uint64_t k = 0; k < steps; k += 100)
            ok[t] &= dem_world_advance(ws[t], 100) == DEM_OK;
    }
    CHECK(ok[0] && ok[1]);
    CHECK(same_state(w1, ws[0]) && same_state(w1, ws[1]));
    printf("one world per thread of the caller's region: %s\n",
           same_state(w1, ws[0]) && same_state(w1, ws[1]) ? "bit-identical" : "DIFFERENT");
    dem_world_free(ws[0]);
    dem_world_free(ws[1]);
#endif
    jolts = 1;
    struct dem_world *j1 = run(1, 0, NULL, steps), *j3 = run(3, 0, NULL, steps);
    CHECK(same_state(j1, j3));
    CHECK(!same_state(j1, w1)); /* the jolts changed the trajectory */
    printf("random jolts, 1 vs 3 threads: %s\n", same_state(j1, j3) ? "bit-identical" : "DIFFERENT");
    dem_world_free(j1);
    dem_world_free(j3);
    jolts = 0;
    crash = 1;
    struct dem_world *c1 = bed(1, 0), *c2 = bed(2, 0);
    enum dem_status s1 = dem_world_advance(c1, steps), s2 = dem_world_advance(c2, steps);
    CHECK(s1 == DEM_ERR_UNSTABLE && s2 == DEM_ERR_UNSTABLE);
    CHECK(dem_world_step_count(c1) == dem_world_step_count(c2));
    CHECK(!strcmp(dem_world_error(c1), dem_world_error(c2)));
    printf("thrown bed, 1 thread: %s\n           2 threads: %s\n", dem_world_error(c1),
           dem_world_error(c2));
    dem_world_free(c1);
    dem_world_free(c2);
    crash = 0;
    static const char *isas[] = {"portable", "avx2", "avx512"};
    for (int bowl = 0; bowl < 2; bowl++) {
        struct dem_world *ref = bowl ? run(1, 1, "portable", steps) : NULL;
        for (int k = 0; k < 3; k++) {
            setenv("REGOLITH_ISA", isas[k], 1);
            struct dem_world *probe = dem_world_create(1);
            int supported = !strcmp(dem_world_isa(probe), isas[k]);
            dem_world_free(probe);
            if (!supported) {
                printf("%s kernels: not supported by this CPU, skipped\n", isas[k]);
                continue;
            }
            struct dem_world *x = run(bowl ? 1 : 2, bowl, isas[k], steps);
            int same = same_state(x, bowl ? ref : w1);
            CHECK(same);
            printf("%s kernels vs %s (%s): %s\n", isas[k], bowl ? "portable" : "default",
                   bowl ? "bowl" : "cylinder bed", same ? "bit-identical" : "DIFFERENT");
            dem_world_free(x);
        }
        dem_world_free(ref);
    }
    unsetenv("REGOLITH_ISA");
    dem_world_free(w1);
    return test_exit();
}
