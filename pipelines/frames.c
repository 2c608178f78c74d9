/* SPDX-License-Identifier: MIT
 * The snapshot selection render and export share (frames.h). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frames.h"
#include "pipeline_util.h"

int frames_take_option(struct frames_selection *s, const char *opt, const char *value,
                       struct dem_error *err)
{
    double x = 0;
    uint64_t u = 0;
    if (!strcmp(opt, "--time") || !strcmp(opt, "--cycle")) {
        int t = opt[2] == 't';
        if (pipeline_parse_double(opt, value, t ? -DBL_MAX : 0, DBL_MAX, &x, err))
            return -1;
        s->kind = t ? FRAMES_TIME : FRAMES_CYCLE;
        s->value = x;
    } else if (!strcmp(opt, "--frame")) {
        if (pipeline_parse_u64(opt, value, 0, UINT64_MAX, &u, err))
            return -1;
        s->kind = FRAMES_FRAME;
        s->frame = u;
    } else if (!strcmp(opt, "--all")) {
        s->kind = FRAMES_ALL;
    } else {
        return 0;
    }
    s->n_given++;
    return 1;
}

int frames_series_read(struct dem_runfile *f, const char *name, struct frames_series *s,
                       struct dem_error *err)
{
    struct dem_runfile_series rs;
    memset(s, 0, sizeof *s);
    if (dem_runfile_observable(f, name, &rs)) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s", dem_runfile_error(f));
        return -1;
    }
    free(rs.time);
    *s = (struct frames_series){.n = rs.n, .step = rs.step, .value = rs.value};
    return 0;
}

void frames_series_free(struct frames_series *s)
{
    free(s->step);
    free(s->value);
    memset(s, 0, sizeof *s);
}

double frames_series_at(const struct frames_series *s, int64_t step)
{
    size_t lo = 0, hi = s->n; /* first index with step[i] > step, in [lo, hi] */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (s->step[mid] <= step)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo ? s->value[lo - 1] : NAN;
}

int frames_cycles(struct dem_runfile *f, size_t n, const int64_t *step, const double *time,
                  double omega, double *cycles, struct dem_error *err)
{
    struct frames_series c = {0};
    if (dem_runfile_has_observable(f, "cycle") && frames_series_read(f, "cycle", &c, err))
        return -1;
    for (size_t k = 0; k < n; k++) {
        cycles[k] = c.n ? frames_series_at(&c, step[k]) : NAN;
        if (isnan(cycles[k]))
            cycles[k] = omega > 0 ? omega * time[k] / (2.0 * acos(-1.0)) : 0.0;
    }
    frames_series_free(&c);
    return 0;
}

static size_t nearest(size_t n, const double *v, double want)
{
    size_t best = 0;
    double bd = DBL_MAX;
    for (size_t k = 0; k < n; k++)
        if (fabs(v[k] - want) < bd)
            bd = fabs(v[k] - want), best = k;
    return best;
}

int frames_resolve(const struct frames_selection *s, const char *path, size_t n,
                   const double *time, const double *cycles, double omega, int default_all,
                   size_t *first, size_t *last, struct dem_error *err)
{
    *first = *last = n - 1;
    if (s->kind == FRAMES_ALL || (s->kind == FRAMES_DEFAULT && default_all)) {
        *first = 0;
    } else if (s->kind == FRAMES_FRAME) {
        if (s->frame >= n)
            return dem_error_set(err, DEM_ERR_INVALID,
                                 "%s: --frame %llu: past the end; the file has snapshots 0 ... %zu",
                                 path, (unsigned long long)s->frame, n - 1),
                   -1;
        *first = *last = (size_t)s->frame;
    } else if (s->kind == FRAMES_TIME || s->kind == FRAMES_CYCLE) {
        int by_cycle = s->kind == FRAMES_CYCLE;
        const double *v = by_cycle ? cycles : time;
        double lo = v[0], hi = v[n - 1];
        /* within half a snapshot interval of the first or last snapshot (half a cycle when
         * there is one snapshot) is near enough; beyond, the run has no such snapshot */
        double tol = n > 1         ? 0.5 * (hi - lo) / (double)(n - 1)
                     : by_cycle    ? 0.5
                     : omega > 0   ? 0.5 * 2.0 * acos(-1.0) / omega
                                   : 0.0;
        if (s->value < lo - tol || s->value > hi + tol)
            return dem_error_set(err, DEM_ERR_INVALID,
                                 "%s: --%s %g: %s the run; its %zu snapshot%s cover %s %.6g ... "
                                 "%.6g",
                                 path, by_cycle ? "cycle" : "time", s->value,
                                 s->value > hi ? "past the end of" : "before the start of", n,
                                 n == 1 ? "" : "s", by_cycle ? "cycles" : "times [s]", lo, hi),
                   -1;
        *first = *last = nearest(n, v, s->value);
    }
    return 0;
}
