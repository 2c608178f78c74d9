/* SPDX-License-Identifier: MIT
 * Fuzz harness: the bed and checkpoint readers on HDF5 file images (HDF5's core driver, so no
 * temporary file): dem_bed_read_image with the scene the seed beds were poured from
 * (tests/fuzz/bed.ini), then the world-state reader dem_world_load_state (which `--resume`
 * uses for a checkpoint's /state) and dem_bed_check_state on whatever loads. A state that loads
 * is stepped once, so what the readers let through is exercised. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <hdf5.h>

#include "dem.h"
#include "sim_internal.h" /* dem_world_load_state, dem_state_particle_count */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* the text of tests/fuzz/bed.ini */
static const char bed_scene[] = "[scene]\nname = fuzz-bed\n"
                                "[container]\nradius = 2.5\n"
                                "[particles]\ncount = 12\n"
                                "[pour]\nz_min = 4\nz_max = 8\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static struct dem_scene s;
    static int ready;
    static struct dem_error err;
    if (!ready) {
        H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
        if (dem_scene_load_string(&s, bed_scene, "bed.ini", &err))
            return 0;
        ready = 1;
    }
    double a_g = dem_scene_gravity_magnitude(&s);
    struct dem_scene_derived dg;
    if (dem_scene_derive(&s, a_g, &dg, NULL))
        return 0;
    struct dem_world *w = NULL;
    if (dem_bed_read_image(data, size, "fuzz.h5", &s, &dg, &w, &err) == DEM_OK) {
        (void)dem_world_advance(w, 1);
        dem_world_free(w);
    }
    /* the state reader on its own, as a checkpoint's /state is read */
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(fapl, 65536, 0);
    H5Pset_file_image(fapl, (void *)data, size);
    hid_t f = H5Fopen("fuzz-state.h5", H5F_ACC_RDONLY, fapl);
    H5Pclose(fapl);
    if (f < 0)
        return 0;
    hid_t g = H5Gopen2(f, "state", H5P_DEFAULT);
    if (g >= 0) {
        struct dem_scene_derived d;
        struct dem_config cfg;
        long long n = dem_state_particle_count(g);
        if (n >= 0 && n < 100000 && !dem_scene_derive(&s, a_g, &d, &err) &&
            !dem_scene_config(&s, &d, &cfg, &err)) {
            struct dem_world *v = dem_world_create((size_t)n);
            if (v && !dem_world_configure(v, &cfg) && !dem_world_load_state(v, g, &err) &&
                !dem_bed_check_state(v, s.pour.n_layers, &err))
                (void)dem_world_advance(v, 1);
            dem_world_free(v);
        }
        H5Gclose(g);
    }
    H5Fclose(f);
    return 0;
}
