/* SPDX-License-Identifier: MIT
 * Private HDF5 helpers of the core (see h5io.c). Functions return 0 on success, -1 on an
 * HDF5 failure whose description h5io_last_error() gives. */
#ifndef REGOLITH_H5IO_H
#define REGOLITH_H5IO_H

#include <stdlib.h>

#include <hdf5.h>

void h5io_quiet(void);
const char *h5io_last_error(char buf[200]);
hid_t h5io_group(hid_t parent, const char *name);
int h5io_write(hid_t parent, const char *name, hid_t type, int rank, const hsize_t *dims,
               const void *data, int compress);
int h5io_write_string(hid_t parent, const char *name, const char *text);
char *h5io_read_string(hid_t parent, const char *name); /* caller frees */
int h5io_attr(hid_t obj, const char *name, hid_t type, const void *value);
int h5io_attr_array(hid_t obj, const char *name, hid_t type, hsize_t n, const void *value);
int h5io_attr_string(hid_t obj, const char *name, const char *text);
int h5io_read_attr(hid_t obj, const char *name, hid_t type, void *value); /* one element */
int h5io_read_attr_n(hid_t obj, const char *name, hid_t type, size_t n_expected, void *value);
int h5io_read(hid_t parent, const char *name, hid_t type, size_t n_expected, void *data);
long long h5io_count(hid_t parent, const char *name);

#endif
