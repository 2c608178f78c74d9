/* SPDX-License-Identifier: MIT
 * The team of threads that takes a world's steps (their work: domain.c): how many threads, and
 * the clock of the phase profile. Nothing here changes a result: the threads' shares of the
 * bed move only who computes what (domain.c).
 */
#include <stdlib.h>
#include <string.h>

#include "contact_batch.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* Threads for the next steps: cfg.n_threads if set (at most one per block); else, if the user
 * set OMP_NUM_THREADS, what OpenMP offers, but only with at least 4 particle blocks per thread
 * (small worlds run on one); else one. Threads are opt-in because a step is
 * short (~30-50 us for M14's bed) and meets its threads at a barrier: on a machine whose cores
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

/* Wall time: CLOCK_THREAD_CPUTIME_ID is a system call (~1 us here, more than the phases it
 * would time); on an idle machine a thread's wall time is its CPU time. */
double dem_team_prof_clock(void)
{
    return dem_monotonic_seconds();
}
