/* SPDX-License-Identifier: MIT
 * The team of threads that runs a world's steps (world.c): how many threads, how they share a
 * step, and the clock of their phase timings. Nothing here changes a result: every particle's
 * sum is in pair order whoever computes it (contact.c), so the count and the shares move only
 * the balance. The bed's lower half has most of the contacts, the upper half most of the free
 * flight, so the shares start even and then follow the timings.
 *
 * Shares: thread t takes the particle blocks sq[t] .. sq[t+1] and the list pairs (i, j) with
 * sp[t] <= i < sp[t+1]. Each thread keeps its own copy and all copies move alike: after every
 * step each boundary shifts towards the slower side of each phase (pairs by 16 particles when
 * one side took over 5 % longer, particle blocks by one when over 20 %), from the timings in
 * the thread summaries that every thread reads.
 */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "contact_batch.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* Threads for the next steps: cfg.n_threads if set (at most one per block); else, if the user
 * set OMP_NUM_THREADS, what OpenMP offers, but only with at least 4 particle blocks per thread
 * (small worlds run on one); else one. Threads are opt-in because a step is
 * short (~30 us for M14's bed) and meets its threads at 2 barriers: on a machine whose cores
 * are busy with other work, a descheduled thread stalls every barrier (measured: 2 threads
 * 10-20x slower than 1 under a load average of 5 on 2 cores). The count never changes the
 * results. */
int dem_team_size(const struct dem_world *w)
{
#ifdef _OPENMP
    size_t blocks = w->index.nb_parts < DEM_MAX_THREADS ? w->index.nb_parts : DEM_MAX_THREADS;
    int nt;
    if (w->cfg.n_threads > 0) {
        nt = w->cfg.n_threads;
        if ((size_t)nt > blocks)
            nt = (int)blocks;
    } else if (getenv("OMP_NUM_THREADS")) {
        nt = omp_get_max_threads();
        if ((size_t)nt > blocks / 4)
            nt = (int)(blocks / 4);
    } else {
        nt = 1;
    }
    return nt < 1 ? 1 : nt;
#else
    (void)w;
    return 1;
#endif
}

enum dem_status dem_team_profile(struct dem_world *w, int on)
{
    free(w->prof);
    w->prof = NULL;
    if (on && !(w->prof = dem_alloc_aligned(DEM_TEAM_PROF_MAX * sizeof *w->prof)))
        return dem_set_error(w->err, DEM_ERR_NOMEM, "team profile: out of memory");
    if (on)
        memset(w->prof, 0, DEM_TEAM_PROF_MAX * sizeof *w->prof);
    return DEM_OK;
}

void dem_team_init(struct dem_team *tm, const struct dem_world *w, int nt)
{
    tm->nt = nt;
    tm->tid = 0;
#ifdef _OPENMP
    tm->tid = omp_get_thread_num();
#endif
    tm->prof = w->prof && tm->tid < DEM_TEAM_PROF_MAX ? &w->prof[tm->tid] : NULL;
    const size_t nbq = w->index.nb_parts;
    for (int t = 0; t <= nt; t++) {
        tm->sq[t] = nbq * (size_t)t / (size_t)nt;
        tm->sp[t] = t == nt ? w->p.n : tm->sq[t] * DEM_PART_BLOCK;
    }
}

void dem_team_adapt(struct dem_team *tm, const struct dem_thread_sum *ts)
{
    const int nt = tm->nt;
    const size_t dp = DEM_PART_BLOCK / 8; /* pair boundaries move by 16 particles */
    for (int t = 1; t < nt; t++) {
        if (ts[t - 1].t_pairs > 1.05 * ts[t].t_pairs && tm->sp[t] >= tm->sp[t - 1] + 2 * dp)
            tm->sp[t] -= dp;
        else if (ts[t].t_pairs > 1.05 * ts[t - 1].t_pairs && tm->sp[t] + 2 * dp <= tm->sp[t + 1])
            tm->sp[t] += dp;
        double lo = ts[t - 1].t_parts, hi = ts[t].t_parts; /* a block is ~1/nbq of the work */
        if (lo > 1.2 * hi && tm->sq[t] > tm->sq[t - 1] + 1)
            tm->sq[t]--;
        else if (hi > 1.2 * lo && tm->sq[t] + 1 < tm->sq[t + 1])
            tm->sq[t]++;
    }
}

double dem_team_prof_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double dem_team_clock(const struct dem_team *tm)
{
    return tm->nt > 1 ? dem_monotonic_seconds() : 0;
}
