/* SPDX-License-Identifier: MIT
 * How long two runs stay together (scaling.h, "Comparing two runs"), on top of
 * scaling_series_compare (series.c; the dependency is one-way, compare.c -> series.c):
 *   horizon   the first cycle c of a at which max_{i <= c} max(|Δz_l|, |Δz̄_s|) > tol; that
 *             maximum grows with the prefix, so the prefix length is bisected;
 *   window    max(|Δz_l|, |Δz̄_s|) over a's samples with c_i <= c_0 + W (and the first sample
 *             past it, so that the window is covered), NaN if either run ends before c_0 + W.
 * M14 §3.5: at fixed (ω̃, Ã) the trajectories of every gravity coincide, so these say for how
 * many cycles two gravities' runs are the same run. */
#include <math.h>

#include "scaling_internal.h"

static double worst(const struct scaling_comparison *c)
{
    return fmax(c->max_dz_intruder, c->max_dz_median);
}

void scaling_compare_horizon(const struct scaling_series *a, const struct scaling_series *b,
                             double max_gap, double tol, double *cycle)
{
    struct scaling_comparison c;
    *cycle = NAN;
    if (scaling_series_compare(a, b, max_gap, &c, NULL) || !(worst(&c) > tol))
        return;
    size_t lo = 2, hi = a->n; /* prefix hi exceeds, find the shortest that does */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        struct scaling_series pre = *a;
        pre.n = mid;
        if (scaling_series_compare(&pre, b, max_gap, &c, NULL) == SCALING_OK && worst(&c) > tol)
            hi = mid;
        else
            lo = mid + 1;
    }
    *cycle = a->cycle[hi - 1];
}

void scaling_compare_window(const struct scaling_series *a, const struct scaling_series *b,
                            double max_gap, double window, double *dev)
{
    *dev = NAN;
    if (!a || !b || !a->cycle || a->n < 2)
        return;
    size_t n = 0;
    while (n < a->n && a->cycle[n] <= a->cycle[0] + window + SCALING_CYCLE_EPS)
        n++;
    if (n < a->n)
        n++; /* and the first sample past the window, so it is covered */
    struct scaling_series pre = *a;
    pre.n = n;
    struct scaling_comparison cw;
    if (n >= 2 && a->cycle[n - 1] >= a->cycle[0] + window - SCALING_CYCLE_EPS &&
        scaling_series_compare(&pre, b, max_gap, &cw, NULL) == SCALING_OK &&
        cw.last_cycle >= a->cycle[0] + window - SCALING_CYCLE_EPS)
        *dev = worst(&cw);
}
