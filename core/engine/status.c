/* SPDX-License-Identifier: MIT
 * Status codes (one X-macro list makes the enum and the strings; the message mechanism is
 * core/error's dem_error.h) and aligned allocation shared by the engine's objects. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_internal.h"

const char *dem_status_str(enum dem_status status)
{
    switch (status) {
#define X(name, text)                                                                   \
    case name:                                                                          \
        return text;
        DEM_STATUS_LIST(X)
#undef X
    }
    return "unknown status";
}

void *dem_alloc_aligned(size_t bytes)
{
    size_t rounded = (bytes + DEM_ALIGN - 1) / DEM_ALIGN * DEM_ALIGN;
    void *p = aligned_alloc(DEM_ALIGN, rounded ? rounded : DEM_ALIGN);
    if (p)
        memset(p, 0, rounded ? rounded : DEM_ALIGN);
    return p;
}

double dem_monotonic_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double dem_build_fp_contract_probe(double a, double b, double c)
{
    volatile double va = a, vb = b, vc = c;
    double x = va, y = vb, z = vc;
    return x * y + z;
}
