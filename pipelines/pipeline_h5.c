/* SPDX-License-Identifier: MIT
 * HDF5 writers of the pipelines' own summary tables (pipeline_h5.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pipeline_h5.h"

int pipeline_h5_put_vec(hid_t g, const char *name, const double *v, size_t n)
{
    hsize_t d = n;
    hid_t sp = H5Screate_simple(1, &d, NULL);
    hid_t ds = H5Dcreate2(g, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int bad = ds < 0 ||
              (n && H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0);
    if (ds >= 0)
        H5Dclose(ds);
    H5Sclose(sp);
    return bad;
}

int pipeline_h5_put_strings(hid_t g, const char *name, const char *base, size_t stride, size_t n)
{
    hsize_t d = n;
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, stride);
    hid_t sp = H5Screate_simple(1, &d, NULL);
    hid_t ds = H5Dcreate2(g, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int bad = ds < 0 || (n && H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, base) < 0);
    if (ds >= 0)
        H5Dclose(ds);
    H5Sclose(sp);
    H5Tclose(t);
    return bad;
}

int pipeline_h5_put_attr(hid_t o, const char *name, double v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(o, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int bad = a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0;
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    return bad;
}

int pipeline_h5_put_text(hid_t o, const char *name, const char *v)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(v) + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(o, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int bad = a < 0 || H5Awrite(a, t, v) < 0;
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    return bad;
}

hid_t pipeline_h5_mem_create(void)
{
    static unsigned serial;
    char name[64];
    snprintf(name, sizeof name, "regolith-table-in-memory-%u", serial++);
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0)
        return -1;
    hid_t f = -1;
    if (H5Pset_fapl_core(fapl, (size_t)1 << 20, 0) >= 0) /* no backing store */
        f = H5Fcreate(name, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    return f;
}

void *pipeline_h5_mem_image(hid_t f, size_t *n)
{
    *n = 0;
    /* the flush writes the superblock's end-of-file address into the image */
    ssize_t size = H5Fflush(f, H5F_SCOPE_GLOBAL) < 0 ? -1 : H5Fget_file_image(f, NULL, 0);
    void *image = size > 0 ? malloc((size_t)size) : NULL;
    int ok = image && H5Fget_file_image(f, image, (size_t)size) == size;
    if (H5Fclose(f) < 0)
        ok = 0;
    if (!ok) {
        free(image);
        return NULL;
    }
    *n = (size_t)size;
    return image;
}
