/* SPDX-License-Identifier: MIT
 * Gravity as a law g(t).
 *  - constant vector;
 *  - schedule: segments k = 0..n-1 starting at t_k; during [t_k, t_k + ramp_k] the vector moves
 *    from segment k-1's to segment k's along the cubic smoothstep s(u) = 3u^2 - 2u^3, which has
 *    zero slope at both ends;
 *  - jolts after M14 sec. 3.5, drawn from a seeded GSL mt19937 stream as time advances:
 *    (a) vertical: g flips from the resting vector to its opposite (+z) for a random time in
 *        [on_min, on_max] (M14: 0.1-0.3 s), then back for a break in [break_min, break_max]
 *        (M14: 0.3-0.4 s), repeated; the flip may be smoothed over `ramp` seconds;
 *    (b) random: each component of a target drawn uniformly from [-2|g|, 2|g|]; g goes there and
 *        back as g_rest + (target - g_rest) sin^2(pi u) over a random on-time in [on_min, on_max]
 *        (M14: 0.1-0.3 s), then a break in [break_min, break_max] (M14: 0.3-0.4 s).
 * The first jolt starts after a first break, so a run begins at rest.
 */
#include <math.h>
#include <string.h>

#include "dem_internal.h"

enum dem_status dem_gravity_validate(const struct dem_gravity *g, struct dem_error *err)
{
    for (int k = 0; k < 3; k++)
        if (!isfinite(g->g[k]))
            return dem_set_error(err, DEM_ERR_INVALID, "gravity: vector must be finite");
    switch (g->kind) {
    case DEM_GRAVITY_CONSTANT:
        return DEM_OK;
    case DEM_GRAVITY_SCHEDULE:
        if (g->n_segments < 1 || g->n_segments > DEM_GRAVITY_MAX_SEGMENTS)
            return dem_set_error(err, DEM_ERR_INVALID,
                                 "gravity: a schedule needs 1 to %d segments, got %zu",
                                 DEM_GRAVITY_MAX_SEGMENTS, g->n_segments);
        for (size_t i = 0; i < g->n_segments; i++) {
            const struct dem_gravity_segment *s = &g->segments[i];
            if (!isfinite(s->t_start) || !(s->ramp >= 0) || !isfinite(s->ramp))
                return dem_set_error(err, DEM_ERR_INVALID,
                                     "gravity: segment %zu needs a finite start and ramp >= 0",
                                     i);
            if (!isfinite(s->g[0]) || !isfinite(s->g[1]) || !isfinite(s->g[2]))
                return dem_set_error(err, DEM_ERR_INVALID,
                                     "gravity: segment %zu: g must be finite", i);
            if (i > 0 && !(s->t_start >= g->segments[i - 1].t_start + g->segments[i - 1].ramp))
                return dem_set_error(err, DEM_ERR_INVALID,
                                     "gravity: segment %zu starts at %g s, before segment %zu's "
                                     "ramp ends",
                                     i, s->t_start, i - 1);
        }
        return DEM_OK;
    case DEM_GRAVITY_JOLT_VERTICAL:
    case DEM_GRAVITY_JOLT_RANDOM:
        if (!(g->on_min > 0 && g->on_max >= g->on_min && g->break_min > 0 &&
              g->break_max >= g->break_min && g->ramp >= 0))
            return dem_set_error(err, DEM_ERR_INVALID,
                                 "gravity: jolts need 0 < on_min <= on_max, 0 < break_min <= "
                                 "break_max and ramp >= 0 (got on %g-%g s, break %g-%g s)",
                                 g->on_min, g->on_max, g->break_min, g->break_max);
        if (g->kind == DEM_GRAVITY_JOLT_VERTICAL && 2 * g->ramp > g->on_min)
            return dem_set_error(err, DEM_ERR_INVALID,
                                 "gravity: the flip ramp (%g s) must fit twice in on_min (%g s)",
                                 g->ramp, g->on_min);
        return DEM_OK;
    }
    return dem_set_error(err, DEM_ERR_INVALID, "gravity: unknown kind %d", (int)g->kind);
}

static double uniform(gsl_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * gsl_rng_uniform(r);
}

static void draw_break(struct dem_gravity_state *s, double t0)
{
    s->seg_on = 0;
    s->seg_t0 = t0;
    s->seg_t1 = t0 + uniform(s->rng, s->law.break_min, s->law.break_max);
}

static void draw_jolt(struct dem_gravity_state *s, double t0)
{
    s->seg_on = 1;
    s->seg_t0 = t0;
    s->seg_t1 = t0 + uniform(s->rng, s->law.on_min, s->law.on_max);
    if (s->law.kind == DEM_GRAVITY_JOLT_RANDOM) {
        double g = sqrt(s->law.g[0] * s->law.g[0] + s->law.g[1] * s->law.g[1] +
                        s->law.g[2] * s->law.g[2]);
        for (int k = 0; k < 3; k++)
            s->target[k] = uniform(s->rng, -2 * g, 2 * g);
    }
}

enum dem_status dem_gravity_state_init(struct dem_gravity_state *s, const struct dem_gravity *g,
                                       double t0)
{
    dem_gravity_state_free(s);
    memset(s, 0, sizeof *s);
    s->law = *g;
    if (g->kind == DEM_GRAVITY_JOLT_VERTICAL || g->kind == DEM_GRAVITY_JOLT_RANDOM) {
        s->rng = gsl_rng_alloc(gsl_rng_mt19937);
        if (!s->rng)
            return DEM_ERR_NOMEM;
        gsl_rng_set(s->rng, (unsigned long)g->seed);
        draw_break(s, t0);
    }
    return DEM_OK;
}

void dem_gravity_state_free(struct dem_gravity_state *s)
{
    if (s->rng)
        gsl_rng_free(s->rng);
    s->rng = NULL;
}

static double smoothstep(double u)
{
    u = u < 0 ? 0 : (u > 1 ? 1 : u);
    return u * u * (3.0 - 2.0 * u);
}

static void schedule_eval(const struct dem_gravity *law, double t, double g[3])
{
    size_t k = 0;
    while (k + 1 < law->n_segments && t >= law->segments[k + 1].t_start)
        k++;
    const struct dem_gravity_segment *s = &law->segments[k];
    if (k == 0 || s->ramp == 0 || t >= s->t_start + s->ramp) {
        memcpy(g, s->g, 3 * sizeof(double));
        return;
    }
    double u = smoothstep((t - s->t_start) / s->ramp);
    const double *a = law->segments[k - 1].g;
    for (int i = 0; i < 3; i++)
        g[i] = a[i] + (s->g[i] - a[i]) * u;
}

void dem_gravity_state_eval(struct dem_gravity_state *s, double t, double g[3])
{
    const struct dem_gravity *law = &s->law;
    switch (law->kind) {
    case DEM_GRAVITY_CONSTANT:
        memcpy(g, law->g, 3 * sizeof(double));
        return;
    case DEM_GRAVITY_SCHEDULE:
        schedule_eval(law, t, g);
        return;
    case DEM_GRAVITY_JOLT_VERTICAL:
    case DEM_GRAVITY_JOLT_RANDOM:
        while (t >= s->seg_t1) {
            if (s->seg_on)
                draw_break(s, s->seg_t1);
            else
                draw_jolt(s, s->seg_t1);
        }
        if (!s->seg_on) {
            memcpy(g, law->g, 3 * sizeof(double));
            return;
        }
        double u = (t - s->seg_t0) / (s->seg_t1 - s->seg_t0);
        if (law->kind == DEM_GRAVITY_JOLT_RANDOM) {
            double b = sin(M_PI * u);
            for (int i = 0; i < 3; i++)
                g[i] = law->g[i] + (s->target[i] - law->g[i]) * b * b;
        } else {
            /* flip factor f goes 1 -> -1 -> 1: g = f g_rest */
            double f = -1.0, dur = s->seg_t1 - s->seg_t0, tt = t - s->seg_t0;
            if (law->ramp > 0) {
                if (tt < law->ramp)
                    f = 1.0 - 2.0 * smoothstep(tt / law->ramp);
                else if (tt > dur - law->ramp)
                    f = 1.0 - 2.0 * smoothstep((dur - tt) / law->ramp);
            }
            for (int i = 0; i < 3; i++)
                g[i] = f * law->g[i];
        }
        return;
    }
}
