/* SPDX-License-Identifier: MIT
 * Small HDF5 helpers shared by the core's writers and readers: datasets of numbers with
 * optional chunking, deflate and Fletcher-32 checksums, scalar and string attributes, and the
 * translation of HDF5's error stack into our messages (HDF5's automatic printing is off). */
#include <stdio.h>
#include <string.h>

#include "h5io.h"

void h5io_quiet(void)
{
    /* REGOLITH_HDF5_DEBUG=1 keeps HDF5's own error trace on stderr, for diagnosis */
    if (!getenv("REGOLITH_HDF5_DEBUG"))
        H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static herr_t walk_cb(unsigned n, const H5E_error2_t *e, void *data)
{
    char *buf = data;
    if (n == 0 && e->desc)
        snprintf(buf, 200, "%s", e->desc);
    return 0;
}

const char *h5io_last_error(char buf[200])
{
    buf[0] = 0;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_cb, buf);
    if (!buf[0])
        snprintf(buf, 200, "unknown HDF5 error");
    return buf;
}

hid_t h5io_group(hid_t parent, const char *name)
{
    return H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

int h5io_write(hid_t parent, const char *name, hid_t type, int rank, const hsize_t *dims,
               const void *data, int compress)
{
    hsize_t total = 1;
    for (int i = 0; i < rank; i++)
        total *= dims[i];
    hid_t space = H5Screate_simple(rank, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (space < 0 || dcpl < 0)
        goto fail;
    if (compress && total > 0) {
        hsize_t chunk[8];
        hsize_t budget = 1 << 16; /* ~64k elements per chunk */
        for (int i = rank - 1; i >= 0; i--) {
            chunk[i] = dims[i] < budget ? dims[i] : budget;
            if (chunk[i] == 0)
                chunk[i] = 1;
            budget = budget / chunk[i] ? budget / chunk[i] : 1;
        }
        H5Pset_chunk(dcpl, rank, chunk);
        H5Pset_fletcher32(dcpl);
        H5Pset_shuffle(dcpl);
        H5Pset_deflate(dcpl, 4);
    }
    hid_t d = H5Dcreate2(parent, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (d < 0)
        goto fail;
    herr_t st = total ? H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    return st < 0 ? -1 : 0;
fail:
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    return -1;
}

int h5io_write_string(hid_t parent, const char *name, const char *text)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(text) + 1);
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t d = H5Dcreate2(parent, name, t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = d >= 0 ? H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, text) : -1;
    if (d >= 0)
        H5Dclose(d);
    H5Sclose(space);
    H5Tclose(t);
    return st < 0 ? -1 : 0;
}

char *h5io_read_string(hid_t parent, const char *name)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return NULL;
    hid_t t = H5Dget_type(d);
    size_t n = H5Tget_size(t);
    char *buf = calloc(n + 1, 1);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, n);
    if (!buf || H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
        free(buf);
        buf = NULL;
    }
    H5Tclose(mt);
    H5Tclose(t);
    H5Dclose(d);
    return buf;
}

int h5io_attr(hid_t obj, const char *name, hid_t type, const void *value)
{
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = a >= 0 ? H5Awrite(a, type, value) : -1;
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
    return st < 0 ? -1 : 0;
}

int h5io_attr_array(hid_t obj, const char *name, hid_t type, hsize_t n, const void *value)
{
    hid_t space = H5Screate_simple(1, &n, NULL);
    hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = a >= 0 ? H5Awrite(a, type, value) : -1;
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
    return st < 0 ? -1 : 0;
}

int h5io_attr_string(hid_t obj, const char *name, const char *text)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(text) + 1);
    int rc = h5io_attr(obj, name, t, text);
    H5Tclose(t);
    return rc;
}

/* Does a file's datatype convert to the memory type without surprises? The same class, and for
 * numbers the same size: a corrupt file can declare a float of millions of bits, which HDF5
 * converts by reading past its own buffers. */
static int type_ok(hid_t ftype, hid_t mtype)
{
    H5T_class_t fc = H5Tget_class(ftype), mc = H5Tget_class(mtype);
    if (fc != mc)
        return 0;
    return fc == H5T_STRING || H5Tget_size(ftype) == H5Tget_size(mtype);
}

/* Is the data stored as written? Every chunk went through every filter (a corrupt chunk index
 * can mark deflate and the Fletcher-32 check as skipped for a chunk, and HDF5 then copies the
 * compressed bytes as if they were the data, past their end); without filters the data must be
 * stored whole. With every filter applied, Fletcher-32 checks what is decoded. */
static int storage_ok(hid_t d, size_t bytes)
{
    hid_t dcpl = H5Dget_create_plist(d);
    if (dcpl < 0)
        return 0;
    int nf = H5Pget_nfilters(dcpl);
    H5D_layout_t layout = H5Pget_layout(dcpl);
    hsize_t chunk[H5S_MAX_RANK], dims[H5S_MAX_RANK], maxdims[H5S_MAX_RANK];
    int crank = layout == H5D_CHUNKED ? H5Pget_chunk(dcpl, H5S_MAX_RANK, chunk) : 0;
    H5Pclose(dcpl);
    if (nf < 0 || crank < 0)
        return 0;
    hid_t space = H5Dget_space(d);
    int rank = space >= 0 ? H5Sget_simple_extent_dims(space, dims, maxdims) : -1;
    /* HDF5 never writes a chunk larger than a fixed dimension; a corrupt one is read past */
    int ok = rank >= 0 && (layout != H5D_CHUNKED || crank == rank);
    for (int i = 0; ok && layout == H5D_CHUNKED && i < rank; i++)
        ok = maxdims[i] == H5S_UNLIMITED || chunk[i] <= maxdims[i];
    if (ok && nf == 0)
        ok = !bytes || (size_t)H5Dget_storage_size(d) >= bytes;
    else if (ok && layout != H5D_CHUNKED)
        ok = 0;
    hsize_t n_chunks = 0;
    if (ok && nf > 0)
        ok = H5Dget_num_chunks(d, space, &n_chunks) >= 0;
    for (hsize_t i = 0; ok && nf > 0 && i < n_chunks; i++) {
        hsize_t offset[H5S_MAX_RANK];
        unsigned mask = 1;
        haddr_t addr;
        hsize_t size;
        ok = H5Dget_chunk_info(d, space, i, offset, &mask, &addr, &size) >= 0 && mask == 0;
    }
    if (space >= 0)
        H5Sclose(space);
    return ok;
}

int h5io_read_attr_n(hid_t obj, const char *name, hid_t type, size_t n_expected, void *value)
{
    if (H5Aexists(obj, name) <= 0)
        return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0)
        return -1;
    hid_t space = H5Aget_space(a), ftype = H5Aget_type(a);
    hssize_t n = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
    herr_t st = -1;
    if (n >= 0 && (size_t)n == n_expected && ftype >= 0 && type_ok(ftype, type))
        st = H5Aread(a, type, value);
    if (ftype >= 0)
        H5Tclose(ftype);
    if (space >= 0)
        H5Sclose(space);
    H5Aclose(a);
    return st < 0 ? -1 : 0;
}

int h5io_read_attr(hid_t obj, const char *name, hid_t type, void *value)
{
    return h5io_read_attr_n(obj, name, type, 1, value);
}

int h5io_read(hid_t parent, const char *name, hid_t type, size_t n_expected, void *data)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hid_t space = H5Dget_space(d), ftype = H5Dget_type(d);
    hssize_t n = H5Sget_simple_extent_npoints(space);
    herr_t st = -1;
    if (n >= 0 && (size_t)n == n_expected && ftype >= 0 && type_ok(ftype, type) &&
        storage_ok(d, (size_t)n * H5Tget_size(ftype)))
        st = n ? H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    if (ftype >= 0)
        H5Tclose(ftype);
    H5Sclose(space);
    H5Dclose(d);
    return st < 0 ? -1 : 0;
}

long long h5io_count(hid_t parent, const char *name)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hid_t space = H5Dget_space(d);
    hssize_t n = H5Sget_simple_extent_npoints(space);
    H5Sclose(space);
    H5Dclose(d);
    return (long long)n;
}
