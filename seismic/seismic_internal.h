/* SPDX-License-Identifier: MIT
 * seismic: private declarations shared by the module's files (CSV reader, error helpers).
 * Not installed; users include only seismic/include/seismic.h. */
#ifndef SEISMIC_INTERNAL_H
#define SEISMIC_INTERNAL_H

#include <stddef.h>

#include "seismic.h"

#if defined(__GNUC__)
#define SEISMIC_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define SEISMIC_PRINTF(a, b)
#endif

#define SEISMIC_PI 3.14159265358979323846

/* seismic's spelling of dem_error_set (dem_error.h): the detail of a failure into err (if not
 * NULL), status returned. */
#define seismic_fail(err, status, ...)                                                             \
    ((enum seismic_status)dem_error_set((err), (int)(status), __VA_ARGS__))

/* snprintf that marks a truncated result with a trailing "..." (len >= 4). */
void seismic_format(char *buf, size_t len, const char *fmt, ...) SEISMIC_PRINTF(3, 4);

/* Copy src into dst of size len, truncating; returns 1 if truncated. */
int seismic_copy(char *dst, size_t len, const char *src);

/* Case-insensitive ASCII string equality. */
int seismic_streq_ci(const char *a, const char *b);


#endif
