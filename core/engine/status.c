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

void *dem_grow(void *p, size_t *cap, size_t need, size_t size, int *fail)
{
    if (need <= *cap)
        return p;
    size_t c = need + need / 2 + 16;
    void *q = realloc(p, c * size);
    if (!q) {
        *fail = 1;
        return p;
    }
    *cap = c;
    return q;
}

void dem_particles_free(struct dem_particles *p)
{
    free(p->x);
    free(p->v);
    free(p->w);
    free(p->vp);
    free(p->wp);
    free(p->f);
    free(p->t);
    free(p->x0);
    free(p->m);
    free(p->inv_m);
    free(p->inv_i);
    free(p->id);
    free(p->tags);
    free(p->layer);
    free(p->material);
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
