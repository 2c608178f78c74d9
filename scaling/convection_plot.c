/* SPDX-License-Identifier: MIT
 * The convection figure of one run (issue 14): left, the net vertical displacement per cycle of
 * small spheres relative to the bed's own vertical motion (issue 22) against distance from the
 * axis (scaling_convection_measure's rings, ±se bars), with the axis and wall bands shaded, the
 * verdict number and the bed's own motion in the legend; right, the mixing index
 * 1 - |Spearman rho(layer, height)| against cycle. PLplot pngcairo through plot.c's guard. */
#include <math.h>
#include <stdio.h>

#include <plplot/plplot.h>

#include "scaling_internal.h"

#define MAX_FRAMES 100000

struct conv_ctx {
    const struct scaling_convection *c;
    const double *cycle, *mixing;
    size_t n;
    const char *title;
    double y0, y1, c0, c1;
};

/* points of the mixing curve drawn per plline call */
#define CONV_BATCH 4096

static void draw_convection(const void *p)
{
    const struct conv_ctx *x = p;
    const struct scaling_convection *c = x->c;
    double R = c->n_bins ? c->bin_hi[c->n_bins - 1] : 1;
    char title[160];
    /* left: the profile */
    plschr(0, 0.85);
    plvpor(0.10, 0.46, 0.11, 0.88);
    snprintf(title, sizeof title, "%s", x->title ? x->title : "Vertical transport");
    scaling_plot_frame_(0, R, x->y0, x->y1, "bcnst", "bcnstv", "distance from the axis r [cm]",
                        "displacement relative to the bed [cm/cycle]", title);
    PLFLT ax[4] = {0, c->axis_r1, c->axis_r1, 0}, wx[4] = {c->wall_r0, R, R, c->wall_r0};
    PLFLT by[4] = {x->y0, x->y0, x->y1, x->y1};
    plcol0(SCALING_PLOT_BAND_);
    plfill(4, ax, by);
    plfill(4, wx, by);
    PLFLT zx[2] = {0, R}, zy[2] = {0, 0};
    plcol0(SCALING_PLOT_FG_);
    plwidth(1);
    plline(2, zx, zy);
    PLFLT mx[SCALING_CONVECTION_MAX_BINS], my[SCALING_CONVECTION_MAX_BINS];
    PLFLT lo[SCALING_CONVECTION_MAX_BINS], hi[SCALING_CONVECTION_MAX_BINS];
    PLINT m = 0;
    for (unsigned b = 0; b < c->n_bins; b++) {
        if (!isfinite(c->bin_v[b]))
            continue;
        double se = isfinite(c->bin_se[b]) ? c->bin_se[b] : 0;
        mx[m] = 0.5 * (c->bin_lo[b] + c->bin_hi[b]);
        my[m] = c->bin_v[b];
        lo[m] = c->bin_v[b] - se;
        hi[m] = c->bin_v[b] + se;
        m++;
    }
    plcol0(1);
    plwidth(2);
    if (m > 1)
        plline(m, mx, my);
    if (m) {
        plerry(m, mx, lo, hi);
        plssym(0, 1.3);
        plpoin(m, mx, my, 17);
    }
    char text[128];
    snprintf(text, sizeof text, "rings ± se, %zu intervals", c->n_intervals);
    scaling_plot_legend_(0, 1, 1, 1, text);
    snprintf(text, sizeof text, "axis − wall %.3g ± %.2g", c->convection,
             c->convection_se);
    scaling_plot_legend_(1, SCALING_PLOT_BAND_, 0, 0, text);
    snprintf(text, sizeof text, "bed's own motion %.3g ± %.2g", c->v_bed, c->v_bed_se);
    scaling_plot_legend_(2, SCALING_PLOT_FG_, 0, 0, text);
    /* right: mixing against cycle */
    plvpor(0.61, 0.97, 0.11, 0.88);
    scaling_plot_frame_(x->c0, x->c1, 0, 1.05, "bcnst", "bcnstv", "cycle",
                        "mixing index 1 − |#gr#ds#u(layer, z)| [-]", "Mixing of the layers");
    PLFLT cx[CONV_BATCH], cy[CONV_BATCH];
    size_t done = 0;
    plcol0(2);
    plwidth(2);
    while (done < x->n) { /* in batches, skipping frames without an index */
        PLINT k = 0;
        while (done < x->n && k < CONV_BATCH) {
            if (isfinite(x->mixing[done])) {
                cx[k] = x->cycle[done];
                cy[k] = x->mixing[done];
                k++;
            }
            done++;
        }
        if (k > 1)
            plline(k, cx, cy);
        if (k)
            plpoin(k, cx, cy, 17);
    }
}

enum scaling_status scaling_plot_convection(const char *path, int width, int height,
                                            const struct scaling_convection *convection,
                                            const double *cycle, const double *mixing, size_t n,
                                            const char *title, struct dem_error *err)
{
    if (!convection || (n && (!cycle || !mixing)))
        return scaling_fail_(err, SCALING_ERR_NULL,
                             "plot_convection: convection, cycle and mixing must not be NULL");
    if (convection->n_bins < 1 || convection->n_bins > SCALING_CONVECTION_MAX_BINS ||
        n > MAX_FRAMES)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "plot_convection: %u rings (1..%d), %zu frames (at most %d)",
                             convection->n_bins, SCALING_CONVECTION_MAX_BINS, n, MAX_FRAMES);
    double y0 = 0, y1 = 0;
    for (unsigned b = 0; b < convection->n_bins; b++) {
        double v = convection->bin_v[b], se = convection->bin_se[b];
        if (!isfinite(v))
            continue;
        se = isfinite(se) ? se : 0;
        y0 = fmin(y0, v - se);
        y1 = fmax(y1, v + se);
    }
    if (!(y1 > y0))
        y1 = y0 + 1;
    double pad = 0.08 * (y1 - y0);
    double c0 = INFINITY, c1 = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(cycle[i])) {
            c0 = fmin(c0, cycle[i]);
            c1 = fmax(c1, cycle[i]);
        }
    if (!(c1 > c0)) {
        c0 = isfinite(c0) ? c0 - 1 : 0;
        c1 = c0 + 2;
    }
    struct conv_ctx x = {convection, cycle, mixing, n, title, y0 - pad, y1 + 4 * pad, c0, c1};
    return scaling_plot_run_(path, width, height, draw_convection, &x, err);
}
