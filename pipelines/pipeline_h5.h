/* SPDX-License-Identifier: MIT
 * The few HDF5 writers the pipelines' own tables use (regolith sweep collect's summary.h5 and
 * regolith scaling's summary.h5): a 1-D double dataset, a 1-D dataset of fixed-width strings, a
 * double and a text attribute, and a file built in memory. Each returns 0, or non-zero when HDF5 refused (its message is
 * on HDF5's error stack). Run, bed and checkpoint files are core's (core/runfile.c, pour.c,
 * run.c), not these. */
#ifndef REGOLITH_PIPELINE_H5_H
#define REGOLITH_PIPELINE_H5_H

#include <stddef.h>

#include <hdf5.h>

int pipeline_h5_put_vec(hid_t g, const char *name, const double *v, size_t n);
/* n strings, each in a stride-byte slot of base (NUL-padded) */
int pipeline_h5_put_strings(hid_t g, const char *name, const char *base, size_t stride,
                            size_t n);
int pipeline_h5_put_attr(hid_t o, const char *name, double v);
int pipeline_h5_put_text(hid_t o, const char *name, const char *v);

/* A table is built as a file in memory (HDF5's core driver, nothing on disk) and written out
 * whole by the caller (pipeline_write.h), so a full disk never fails inside HDF5 and no HDF5
 * file is left open on an error path. mem_create: the file, or -1. mem_image: its bytes
 * (malloc'd, *n of them) with f closed either way; NULL if HDF5 or memory failed. */
hid_t pipeline_h5_mem_create(void);
void *pipeline_h5_mem_image(hid_t f, size_t *n);

#endif
