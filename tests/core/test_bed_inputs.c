/* SPDX-License-Identifier: MIT
 * Bed files that must be refused by dem_bed_read (issue 11): a bed poured from a small scene is
 * copied and one thing in its state changed through the HDF5 API (so the Fletcher-32 checksums
 * stay valid): an infinite or absurd coordinate (which used to hang the neighbour grid), a NaN
 * velocity, a duplicate id, a layer tag out of range and a NaN clock. The intact bed loads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "dem.h"
#include "test.h"

static const char *scene_text = "[scene]\nname = bedtest\n"
                                "[container]\nradius = 2.5\n"
                                "[particles]\ncount = 40\n"
                                "[pour]\nz_min = 4\nz_max = 12\n";

enum what { X_INF, X_HUGE, V_NAN, ID_DUP, LAYER_BIG, TIME_NAN };

static int corrupt(const char *path, enum what what)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (f < 0)
        return -1;
    int rc = 0;
    if (what == TIME_NAN) {
        hid_t g = H5Gopen2(f, "state", H5P_DEFAULT);
        hid_t a = H5Aopen(g, "time", H5P_DEFAULT);
        double t = NAN;
        rc = H5Awrite(a, H5T_NATIVE_DOUBLE, &t) < 0;
        H5Aclose(a);
        H5Gclose(g);
    } else {
        const char *name = what == ID_DUP ? "state/id" : what == LAYER_BIG ? "state/layer"
                           : what == V_NAN ? "state/v" : "state/x";
        hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
        hid_t sp = H5Dget_space(d);
        hssize_t n = H5Sget_simple_extent_npoints(sp);
        H5Sclose(sp);
        if (what == ID_DUP) {
            uint64_t *id = malloc((size_t)n * sizeof *id);
            rc = H5Dread(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, id) < 0;
            id[n - 1] = id[0];
            rc |= H5Dwrite(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, id) < 0;
            free(id);
        } else if (what == LAYER_BIG) {
            int32_t *l = malloc((size_t)n * sizeof *l);
            rc = H5Dread(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, l) < 0;
            l[n - 1] = 99;
            rc |= H5Dwrite(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, l) < 0;
            free(l);
        } else {
            double *x = malloc((size_t)n * sizeof *x);
            rc = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x) < 0;
            x[4 * 5 + 2] = what == X_INF ? INFINITY : what == X_HUGE ? 1e200 : NAN;
            rc |= H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x) < 0;
            free(x);
        }
        H5Dclose(d);
    }
    H5Fclose(f);
    return rc ? -1 : 0;
}

static int copy(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    char buf[65536];
    size_t n;
    int rc = a && b ? 0 : -1;
    while (!rc && (n = fread(buf, 1, sizeof buf, a)) > 0)
        rc = fwrite(buf, 1, n, b) != n;
    if (a)
        fclose(a);
    if (b && fclose(b))
        rc = -1;
    return rc;
}

int main(void)
{
    struct dem_error err = {0};
    struct dem_scene s;
    CHECK(dem_scene_load_string(&s, scene_text, "bedtest.ini", &err) == DEM_OK);
    printf("%s", err.message);
    double a_g = dem_scene_gravity_magnitude(&s);
    struct dem_scene_derived dg;
    CHECK(dem_scene_derive(&s, a_g, &dg, NULL) == DEM_OK);
    struct dem_world *w = NULL;
    CHECK(dem_pour(&s, &dg, s.seed, NULL, NULL, &w, &err) == DEM_OK);
    if (!w) {
        printf("pour: %s\n", err.message);
        return test_exit();
    }
    char dir[] = "/tmp/regolith-bedtest-XXXXXX", bed[512], bad[512];
    CHECK(mkdtemp(dir) != NULL);
    snprintf(bed, sizeof bed, "%s/bed.h5", dir);
    snprintf(bad, sizeof bad, "%s/bad.h5", dir);
    CHECK(dem_bed_write(bed, w, &s, &dg, s.seed, &err) == DEM_OK);
    dem_world_free(w);

    struct dem_world *r = NULL;
    CHECK(dem_bed_read(bed, &s, &dg, &r, &err) == DEM_OK);
    dem_world_free(r);

    static const struct {
        enum what what;
        const char *want;
    } cases[] = {{X_INF, "non-finite or absurd position"}, {X_HUGE, "non-finite or absurd"},
                 {V_NAN, "non-finite or absurd"},        {ID_DUP, "used twice"},
                 {LAYER_BIG, "layer tag 99"},             {TIME_NAN, "clock reads nan"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        CHECK(copy(bed, bad) == 0);
        CHECK(corrupt(bad, cases[i].what) == 0);
        r = NULL;
        dem_error_clear(&err);
        enum dem_status st = dem_bed_read(bad, &s, &dg, &r, &err);
        int ok = st == DEM_ERR_FORMAT && r == NULL && strstr(err.message, cases[i].want) &&
                 strstr(err.message, bad);
        CHECK(ok);
        printf("case %zu: %s\n", i, err.message);
        if (r) {
            /* the old code accepted it: one step shows the hang/failure it leads to */
            dem_world_free(r);
        }
    }
    remove(bad);
    remove(bed);
    rmdir(dir);
    return test_exit();
}
