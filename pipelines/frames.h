/* SPDX-License-Identifier: MIT
 * Which snapshots of a run file a command takes, shared by `regolith render` and `regolith
 * export` so both read the same options the same way: --time T (the snapshot nearest to time T
 * [s]), --cycle C (nearest to shaking cycle C), --frame K (snapshot K, from 0) or --all. A
 * time or cycle more than half a snapshot interval beyond the first or last snapshot is an error
 * (the run has no such snapshot), as is a frame past the end. */
#ifndef REGOLITH_FRAMES_H
#define REGOLITH_FRAMES_H

#include <stddef.h>
#include <stdint.h>

#include "dem_runfile.h"

enum frames_kind { FRAMES_DEFAULT, FRAMES_TIME, FRAMES_CYCLE, FRAMES_FRAME, FRAMES_ALL };

struct frames_selection {
    enum frames_kind kind; /* the last option given; FRAMES_DEFAULT: none */
    double value;          /* --time [s], --cycle */
    uint64_t frame;        /* --frame */
    int n_given;           /* how many selection options were given (more than one: an error) */
};

/* An option of the command line: 1 when opt ("--time", "--cycle", "--frame", "--all") is a
 * selection option, taken into s; 0 when it is not one; -1 when its value is malformed (the
 * message, naming the option, in err). */
int frames_take_option(struct frames_selection *s, const char *opt, const char *value,
                       struct dem_error *err);

/* An observable's steps and values, read through the run-file reader. */
struct frames_series {
    size_t n;
    int64_t *step;
    double *value;
};
/* Read observable name into s (free with frames_series_free); -1 with the reader's message in
 * err when it cannot be read. */
int frames_series_read(struct dem_runfile *f, const char *name, struct frames_series *s,
                       struct dem_error *err);
void frames_series_free(struct frames_series *s);
/* The last sample at or before step (H5MD steps increase); NAN if the series starts later. */
double frames_series_at(const struct frames_series *s, int64_t step);

/* The shaking cycle of each of n snapshots (steps, times [s]) into cycles[n]: the observable
 * cycle at the snapshot's step where the run has it, else omega t / 2 pi (omega [rad s^-1];
 * 0 when there is no shaking). -1 with err set if the observable cannot be read. */
int frames_cycles(struct dem_runfile *f, size_t n, const int64_t *step, const double *time,
                  double omega, double *cycles, struct dem_error *err);

/* The snapshots [*first, *last] that s picks among n (n >= 1) with these times [s] and cycles;
 * FRAMES_DEFAULT picks every snapshot when default_all is set, else the last. -1 with
 * "PATH: --frame K: past the end ..." (and the like) in err when the run has no such snapshot. */
int frames_resolve(const struct frames_selection *s, const char *path, size_t n,
                   const double *time, const double *cycles, double omega, int default_all,
                   size_t *first, size_t *last, struct dem_error *err);

#endif
