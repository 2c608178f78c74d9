/* SPDX-License-Identifier: MIT
 * Fuzz harness: the scene loader, with a round-trip oracle. Whatever dem_scene_load_buffer
 * accepts must validate, and its dem_scene_format text must load back to the same scene bit for
 * bit and format to the same text (issue 11 item 7); anything else aborts. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static struct dem_scene a, b;
    static char err[16384], t1[65536], t2[65536];
    if (dem_scene_load_buffer(&a, (const char *)data, size, "fuzz.ini", err, sizeof err))
        return 0;
    if (dem_scene_validate(&a, "fuzz.ini", err, sizeof err)) {
        fprintf(stderr, "loads but does not validate:\n%s", err);
        abort();
    }
    size_t need = dem_scene_format(&a, t1, sizeof t1);
    if (need > sizeof t1)
        abort();
    if (dem_scene_load_string(&b, t1, "formatted.ini", err, sizeof err)) {
        fprintf(stderr, "loads, but its formatted text does not:\n%s\n%s", t1, err);
        abort();
    }
    dem_scene_format(&b, t2, sizeof t2);
    if (strcmp(t1, t2) || memcmp(&a, &b, sizeof a)) {
        fprintf(stderr, "the round trip changes the scene:\n%s\n---\n%s", t1, t2);
        abort();
    }
    double a_g = dem_scene_gravity_magnitude(&a);
    struct dem_scene_derived d;
    if (a_g > 0 && dem_scene_derive(&a, a_g, &d, err, sizeof err) == DEM_OK) {
        struct dem_config cfg;
        (void)dem_scene_config(&a, &d, &cfg, err, sizeof err);
    }
    return 0;
}
