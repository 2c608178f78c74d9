/* SPDX-License-Identifier: MIT
 * Gravity laws g(t): a constant vector; a schedule whose ramps are smooth (continuous, between
 * the two vectors, at the midpoint exactly halfway); M14's jolts (sec. 3.5) — vertical flips
 * whose on-times lie in 0.1-0.3 s and breaks in 0.3-0.4 s, random jolts whose components stay
 * within [-2g, 2g] — and the same seed giving the same sequence, another seed another. */
#include <math.h>

#include "dem.h"
#include "test.h"

static struct dem_world *world(const struct dem_gravity *g)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = 1e-4;
    cfg.materials[0].k_n = 1e6;
    cfg.gravity = *g;
    struct dem_world *w = dem_world_create(1);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    struct dem_particle p = {.radius = 0.5, .mass = 1, .layer = -1};
    CHECK(dem_world_add_particle(w, &p) == DEM_OK);
    CHECK(dem_world_start(w, 0) == DEM_OK);
    return w;
}

static void jolts(enum dem_gravity_kind kind, uint64_t seed, double *trace, int n)
{
    struct dem_gravity g = {.kind = kind, .g = {0, 0, -980}, .on_min = 0.1, .on_max = 0.3,
                            .break_min = 0.3, .break_max = 0.4, .seed = seed};
    struct dem_world *w = world(&g);
    double on_start = -1, off_start = 0;
    int on = 0;
    for (int s = 0; s < n; s++) {
        CHECK(dem_world_step(w) == DEM_OK);
        double a[3];
        dem_world_gravity(w, a);
        double t = dem_world_time(w);
        trace[s] = a[0] + 3 * a[1] + 7 * a[2];
        if (kind == DEM_GRAVITY_JOLT_VERTICAL) {
            CHECK(fabs(fabs(a[2]) - 980) < 1e-9 && a[0] == 0 && a[1] == 0);
            int now = a[2] > 0;
            if (now && !on) {
                on_start = t;
                if (off_start > 0 || s > 10) {
                    double br = t - off_start;
                    CHECK(br > 0.3 - 2e-4 && br < 0.4 + 2e-4);
                }
            }
            if (!now && on) {
                double dur = t - on_start;
                CHECK(dur > 0.1 - 2e-4 && dur < 0.3 + 2e-4);
                off_start = t;
            }
            on = now;
        } else {
            for (int k = 0; k < 3; k++)
                CHECK(fabs(a[k] - (k == 2 ? -980 : 0)) <= 4 * 980 + 1e-9);
            CHECK(fabs(a[0]) <= 2 * 980 + 1e-9 && fabs(a[1]) <= 2 * 980 + 1e-9);
            CHECK(a[2] <= 2 * 980 + 1e-9 && a[2] >= -2 * 980 - 1e-9);
        }
    }
    dem_world_free(w);
}

int main(void)
{
    enum { N = 60000 }; /* 6 s of jolts */
    static double a[N], b[N], c[N];
    for (int kind = DEM_GRAVITY_JOLT_VERTICAL; kind <= DEM_GRAVITY_JOLT_RANDOM; kind++) {
        jolts(kind, 1, a, N);
        jolts(kind, 1, b, N);
        jolts(kind, 2, c, N);
        int same = 1, differ = 0;
        for (int s = 0; s < N; s++) {
            same &= a[s] == b[s];
            differ |= a[s] != c[s];
        }
        CHECK(same);
        CHECK(differ);
    }

    /* schedule: 1 g down, then ramp over 0.2 s at t = 1 to 0.1 g sideways */
    struct dem_gravity g = {.kind = DEM_GRAVITY_SCHEDULE, .n_segments = 2};
    g.segments[0] = (struct dem_gravity_segment){.t_start = 0, .g = {0, 0, -980}};
    g.segments[1] = (struct dem_gravity_segment){.t_start = 1, .ramp = 0.2, .g = {98, 0, 0}};
    struct dem_world *w = world(&g);
    double prev[3] = {0, 0, -980}, worst_jump = 0;
    for (int s = 0; s < 15000; s++) {
        CHECK(dem_world_step(w) == DEM_OK);
        double v[3], t = dem_world_time(w);
        dem_world_gravity(w, v);
        for (int k = 0; k < 3; k++)
            worst_jump = fmax(worst_jump, fabs(v[k] - prev[k]));
        if (fabs(t - 1.1) < 1e-9) {
            CHECK_REL(v[0], 49, 1e-9);
            CHECK_REL(v[2], -490, 1e-9);
        }
        if (t < 1 - 1e-9)
            CHECK(v[2] == -980);
        if (t > 1.2 + 1e-9)
            CHECK(v[0] == 98 && v[2] == 0);
        for (int k = 0; k < 3; k++)
            prev[k] = v[k];
    }
    /* smoothstep's steepest slope is 1.5 / ramp: per 1e-4 s step at most 1.5e-4/0.2 x 980 */
    CHECK(worst_jump < 1.5 * 1e-4 / 0.2 * 980 * 1.01);
    MEASURE("largest per-step change of g in the ramp", worst_jump, "cm s^-2");
    dem_world_free(w);

    /* bad input is refused */
    struct dem_gravity bad = {.kind = DEM_GRAVITY_JOLT_RANDOM, .on_min = 0.3, .on_max = 0.1,
                              .break_min = 0.3, .break_max = 0.4};
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = 1e-4;
    cfg.materials[0].k_n = 1e6;
    cfg.gravity = bad;
    struct dem_world *w2 = dem_world_create(1);
    CHECK(dem_world_configure(w2, &cfg) == DEM_ERR_INVALID);
    printf("refused: %s\n", dem_world_error(w2));
    dem_world_free(w2);
    return test_exit();
}
