/* SPDX-License-Identifier: MIT
 * One point of a scaling check (scaling.h, "One point of a scaling check"): the runs that differ
 * only in the seed, summarised by scaling_ensemble_compute, and the σ a fit weights it by,
 *     σ = sqrt(se² + floor²),   floor = sqrt(Σ_j (v_j / (k_j √12))²) / n_surfaced,
 * the counting resolution of a whole rise cycle (scaling/README.md, "Resolution"). */
#include <math.h>
#include <string.h>

#include "scaling_internal.h"

enum scaling_status scaling_point_compute(const struct scaling_rise *rises, size_t n_measured,
                                          size_t n_runs, struct scaling_point *pt,
                                          struct dem_error *err)
{
    if (!pt || (n_measured && !rises))
        return scaling_fail_(err, SCALING_ERR_NULL, "point_compute: rises or point is NULL");
    memset(pt, 0, sizeof *pt);
    if (n_measured > n_runs)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "point_compute: %zu runs measured of %zu", n_measured, n_runs);
    pt->n_runs = n_runs;
    pt->n_measured = n_measured;
    double floor2 = 0;
    for (size_t i = 0; i < n_measured; i++)
        if (rises[i].verdict == SCALING_VERDICT_YES) {
            pt->n_surfaced++;
            double fl = rises[i].rise_speed / ((double)rises[i].rise_cycle * sqrt(12.0));
            floor2 += fl * fl;
        }
    if (n_measured && scaling_ensemble_compute(rises, n_measured, &pt->ens, NULL) == SCALING_OK)
        pt->have_ens = 1;
    if (pt->n_surfaced) {
        pt->mean = pt->ens.rise_speed.mean;
        pt->se = pt->n_surfaced >= 2 ? pt->ens.rise_speed.se : 0;
        pt->floor = sqrt(floor2) / (double)pt->n_surfaced;
        pt->sigma = sqrt(pt->se * pt->se + pt->floor * pt->floor);
    } else {
        pt->mean = pt->se = pt->floor = pt->sigma = NAN;
    }
    pt->use = n_runs == 0                 ? SCALING_POINT_NO_RUNS
              : n_measured < n_runs       ? SCALING_POINT_MISSING
              : pt->n_surfaced == n_runs  ? SCALING_POINT_FITTED
              : pt->n_surfaced == 0       ? SCALING_POINT_NONE_SURFACED
                                          : SCALING_POINT_SOME_SURFACED;
    return scaling_ok_(err);
}
