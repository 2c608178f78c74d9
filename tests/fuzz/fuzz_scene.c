/* SPDX-License-Identifier: MIT
 * Fuzz harness: the scene loader, with a round-trip oracle. Whatever dem_scene_load_buffer
 * accepts must validate, and its dem_scene_format text must load back to the same scene bit for
 * bit and format to the same text (issue 11 item 7); its derived numbers must be usable (item
 * 10) and its gravity law finite (item 9); anything else aborts. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static struct dem_scene a, b;
    static char t1[65536], t2[65536];
    static struct dem_error err;
    if (dem_scene_load_buffer(&a, (const char *)data, size, "fuzz.ini", &err))
        return 0;
    if (dem_scene_validate(&a, "fuzz.ini", &err)) {
        fprintf(stderr, "loads but does not validate:\n%s", err.message);
        abort();
    }
    size_t need = dem_scene_format(&a, t1, sizeof t1);
    if (need > sizeof t1)
        abort();
    if (dem_scene_load_string(&b, t1, "formatted.ini", &err)) {
        fprintf(stderr, "loads, but its formatted text does not:\n%s\n%s", t1, err.message);
        abort();
    }
    dem_scene_format(&b, t2, sizeof t2);
    if (strcmp(t1, t2) || memcmp(&a, &b, sizeof a)) {
        fprintf(stderr, "the round trip changes the scene:\n%s\n---\n%s", t1, t2);
        abort();
    }
    /* a scene that loads has usable derived numbers (item 10) and a finite gravity law (item 9) */
    double a_g = dem_scene_gravity_magnitude(&a);
    if (a.gravity.kind == DEM_SCENE_GRAVITY_BODY)
        return 0; /* resolved by the caller from data/bodies.csv */
    struct dem_scene_derived d;
    if (!(a_g > 0) || dem_scene_derive(&a, a_g, &d, &err) != DEM_OK ||
        !(d.dt > 0 && d.k_n > 0 && d.period / d.dt <= 1e9)) {
        fprintf(stderr, "loads, but its derived numbers are unusable (a_g %g):\n%s", a_g,
                err.message);
        abort();
    }
    struct dem_config cfg;
    if (dem_scene_config(&a, &d, &cfg, &err) != DEM_OK) {
        fprintf(stderr, "loads, but its engine configuration fails:\n%s", err.message);
        abort();
    }
    for (size_t i = 0; i < cfg.gravity.n_segments; i++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(cfg.gravity.segments[i].g[k]) || !isfinite(cfg.gravity.segments[i].ramp))
                abort();
    return 0;
}
