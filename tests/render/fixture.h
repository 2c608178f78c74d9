/* SPDX-License-Identifier: MIT
 * The synthetic scene the render tests share: five spheres at known positions in a cylinder of
 * radius 5 cm whose floor is shaken up by 0.3 cm. Spheres 0-3 have their centres in the default
 * slab (|y| <= 0.5 cm, one small diameter); sphere 4 sits at y = 3 cm, outside it, and projects onto
 * empty background in the section view. */
#ifndef REGOLITH_TEST_RENDER_FIXTURE_H
#define REGOLITH_TEST_RENDER_FIXTURE_H

#include <stdint.h>
#include <string.h>

#include "render.h"

enum { FIX_N = 5, FIX_OUTSIDE = 4 };

struct fixture {
    double x[FIX_N][3], r[FIX_N], speed[FIX_N];
    int32_t species[FIX_N], layer[FIX_N];
    struct render_frame frame;
};

static inline void fixture_init(struct fixture *s)
{
    static const double x[FIX_N][3] = {
        {-2.0, 0.0, 2.0},  /* small, bottom layer -> blue */
        {2.0, 0.2, 3.0},   /* small, top layer -> red */
        {0.0, 0.0, 6.0},   /* intruder -> cyan */
        {-2.0, -0.3, 8.0}, /* small, middle layer -> neutral */
        {0.0, 3.0, 3.0},   /* small, outside the slab */
    };
    static const double r[FIX_N] = {0.5, 0.5, 1.5, 0.5, 0.5};
    static const int32_t species[FIX_N] = {0, 0, 1, 0, 0}, layer[FIX_N] = {0, 2, -1, 1, 0};
    static const double speed[FIX_N] = {0.0, 10.0, 5.0, 2.5, 7.0};
    memset(s, 0, sizeof *s);
    memcpy(s->x, x, sizeof x);
    memcpy(s->r, r, sizeof r);
    memcpy(s->species, species, sizeof species);
    memcpy(s->layer, layer, sizeof layer);
    memcpy(s->speed, speed, sizeof speed);
    s->frame.n = FIX_N;
    s->frame.x = &s->x[0][0];
    s->frame.r = s->r;
    s->frame.species = s->species;
    s->frame.layer = s->layer;
    s->frame.n_layers = 3;
    s->frame.speed = s->speed;
    s->frame.container.kind = RENDER_CONTAINER_CYLINDER;
    s->frame.container.radius = 5.0;
    s->frame.container.floor_z = 0.0;
    s->frame.container.offset_z = 0.3;
    s->frame.time = 1.25;
    s->frame.cycle = 2.5;
    s->frame.name = "five spheres";
}

#endif
