/* SPDX-License-Identifier: MIT
 * The few HDF5 writers the pipelines' own tables use (regolith sweep collect's summary.h5 and
 * regolith scaling's summary.h5): a 1-D double dataset, a 1-D dataset of fixed-width strings, a
 * double and a text attribute. Each returns 0, or non-zero when HDF5 refused (its message is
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

#endif
