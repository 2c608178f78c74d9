/* SPDX-License-Identifier: MIT
 * The critical-speed figure (M14 Fig. 9; scaling.h, scaling_plot_critical_speed): rise speed
 * against ṽ_osc for several beds, first crossing (left) and persistent rise (right), with each
 * bed's fitted line and ṽ_c, the Γ̃ = 1 line ṽ_osc = 1/ω̃ (Γ̃ = Ã ω̃² = ṽ_osc ω̃ at fixed ω̃) and
 * M14's ṽ_c ≈ 1. PLplot pngcairo through plot.c's guard. */
#include <math.h>
#include <stdio.h>

#include <plplot/plplot.h>

#include "scaling_internal.h"

#define MAX_BEDS 8
#define MAX_OMEGAS 16

/* filled and hollow glyphs, one pair per bed */
static const char *const glyph_fill[MAX_BEDS] = {"●", "■", "▲", "◆", "▼", "★", "⬟", "⬢"};
static const char *const glyph_open[MAX_BEDS] = {"○", "□", "△", "◇", "▽", "☆", "⬠", "⬡"};

struct crit_ctx {
    const struct scaling_plot_bed *beds;
    size_t n_beds;
    unsigned n_persist;
    double omegas[MAX_OMEGAS];
    size_t n_omegas;
    double x0, x1, y0[2], y1[2];
};

static void vline(double x, double y0, double y1, int colour, int style)
{
    PLFLT vx[2] = {x, x}, vy[2] = {y0, y1};
    plcol0(colour);
    pllsty(style);
    plwidth(1.5);
    plline(2, vx, vy);
    pllsty(1);
}

static void panel(const struct crit_ctx *c, int kind)
{
    double y0 = c->y0[kind], y1 = c->y1[kind];
    char title[128];
    if (kind == 0)
        snprintf(title, sizeof title, "first crossing z#dl#u > 2 z#ds#u (M14)");
    else {
        if (c->n_persist)
            snprintf(title, sizeof title, "persistent: %u sampled cycles in a row", c->n_persist);
        else
            snprintf(title, sizeof title, "persistent rise ([stop] persist)");
    }
    scaling_plot_frame_(c->x0, c->x1, y0, y1, "bcnst", "bcnstv", "ṽ#dosc#u = Ã ω̃ [-]",
                        "rise speed [cm s#u-1#d]", title);
    PLFLT zx[2] = {c->x0, c->x1}, zy[2] = {0, 0};
    plcol0(SCALING_PLOT_FG_);
    plwidth(1);
    plline(2, zx, zy);
    for (size_t k = 0; k < c->n_omegas; k++) {
        double x = 1.0 / c->omegas[k];
        if (x >= c->x0 && x <= c->x1)
            vline(x, y0, y1, 9, 2); /* short dashes: "dotted" */
    }
    if (1.0 >= c->x0 && 1.0 <= c->x1)
        vline(1.0, y0, y1, SCALING_PLOT_FG_, 4); /* long dashes: "dashed" */
    double dx = c->x1 - c->x0, dy = y1 - y0;
    int row = 0;
    for (size_t b = 0; b < c->n_beds; b++) {
        const struct scaling_plot_bed *bed = &c->beds[b];
        int colour = 1 + (int)b;
        const struct scaling_crossing *cr = bed->crossing[kind];
        char text[128];
        if (cr) {
            PLFLT ly[2];
            scaling_line_eval(&cr->line, c->x0, &ly[0], NULL);
            scaling_line_eval(&cr->line, c->x1, &ly[1], NULL);
            plcol0(colour);
            plwidth(1.5);
            plline(2, zx, ly);
            if (cr->value >= c->x0 && cr->value <= c->x1) {
                PLFLT px = cr->value, py = 0;
                plstring(1, &px, &py, "|");
            }
            snprintf(text, sizeof text, "%s: ṽ#dc#u = %.2f ± %.2f (%zu pts)", bed->label, cr->value,
                     cr->se_scaled, cr->line.n);
        } else {
            snprintf(text, sizeof text, "%s: no fit", bed->label);
        }
        plcol0(colour);
        plwidth(1.2);
        for (size_t i = 0; i < bed->n; i++) {
            double v = bed->speed[kind][i];
            if (!isfinite(v))
                continue;
            PLFLT px = bed->v_osc[i], py = v;
            double s = bed->sigma[kind] && isfinite(bed->sigma[kind][i]) ? bed->sigma[kind][i] : 0;
            if (s > 0) {
                PLFLT lo = v - s, hi = v + s;
                plerry(1, &px, &lo, &hi);
            }
            int in = bed->fitted[kind] && bed->fitted[kind][i];
            plstring(1, &px, &py, in ? glyph_fill[b] : glyph_open[b]);
        }
        /* legend, top left */
        PLFLT lx = c->x0 + 0.03 * dx, ly = y1 - (0.06 + 0.06 * row) * dy;
        plstring(1, &lx, &ly, glyph_fill[b]);
        plcol0(SCALING_PLOT_FG_);
        plptex(lx + 0.04 * dx, ly, 1, 0, 0, text);
        row++;
    }
    char omegas[96] = "";
    size_t used = 0;
    for (size_t k = 0; k < c->n_omegas && used < sizeof omegas; k++)
        used += (size_t)snprintf(omegas + used, sizeof omegas - used, "%s%g", k ? ", " : "",
                                 c->omegas[k]);
    char note[160];
    snprintf(note, sizeof note, "dotted: Γ̃ = 1, ṽ#dosc#u = 1/ω̃ (ω̃ = %s)", omegas);
    const char *notes[3] = {"hollow: not every run rose (not fitted)", "dashed: ṽ#dc#u = 1 (M14)",
                            note};
    plcol0(SCALING_PLOT_FG_);
    for (int i = 0; i < 3; i++, row++)
        plptex(c->x0 + 0.03 * dx, y1 - (0.06 + 0.06 * row) * dy, 1, 0, 0, notes[i]);
}

static void draw_critical(const void *p)
{
    const struct crit_ctx *c = p;
    plschr(0, 0.75);
    plvpor(0.07, 0.485, 0.14, 0.91);
    panel(c, 0);
    plvpor(0.565, 0.98, 0.14, 0.91);
    panel(c, 1);
}

enum scaling_status scaling_plot_critical_speed(const char *path, int width, int height,
                                                const struct scaling_plot_bed *beds, size_t n_beds,
                                                unsigned n_persist, struct dem_error *err)
{
    if (!beds)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_critical_speed: beds is NULL");
    if (n_beds < 1 || n_beds > MAX_BEDS)
        return scaling_fail_(err, SCALING_ERR_INVALID, "plot_critical_speed: %zu beds (1 to %d)",
                             n_beds, MAX_BEDS);
    struct crit_ctx c = {beds, n_beds, n_persist, {0}, 0, 0, 0, {0, 0}, {0, 0}};
    double xmax = 1.2;
    for (size_t b = 0; b < n_beds; b++) {
        const struct scaling_plot_bed *bed = &beds[b];
        if (!bed->v_osc || !bed->omega_t || !bed->speed[0] || !bed->speed[1] || !bed->label)
            return scaling_fail_(err, SCALING_ERR_NULL,
                                 "plot_critical_speed: bed %zu: label, v_osc, omega_t and "
                                 "speed must not be NULL",
                                 b);
        for (size_t i = 0; i < bed->n; i++) {
            if (!isfinite(bed->v_osc[i]) || !(isfinite(bed->omega_t[i]) && bed->omega_t[i] > 0))
                return scaling_fail_(err, SCALING_ERR_INVALID,
                                     "plot_critical_speed: bed %zu point %zu: v_osc %g, omega %g",
                                     b, i, bed->v_osc[i], bed->omega_t[i]);
            xmax = fmax(xmax, bed->v_osc[i]);
            size_t k = 0;
            while (k < c.n_omegas && c.omegas[k] != bed->omega_t[i])
                k++;
            if (k == c.n_omegas && c.n_omegas < MAX_OMEGAS) {
                /* kept ascending, so the note lists them in order */
                while (k > 0 && c.omegas[k - 1] > bed->omega_t[i]) {
                    c.omegas[k] = c.omegas[k - 1];
                    k--;
                }
                c.omegas[k] = bed->omega_t[i];
                c.n_omegas++;
            }
            for (int kind = 0; kind < 2; kind++) {
                double v = bed->speed[kind][i];
                double s =
                    bed->sigma[kind] && isfinite(bed->sigma[kind][i]) ? bed->sigma[kind][i] : 0;
                if (isfinite(v))
                    c.y1[kind] = fmax(c.y1[kind], v + s);
            }
        }
    }
    double xmin = 0;
    for (size_t b = 0; b < n_beds; b++)
        for (int kind = 0; kind < 2; kind++) {
            const struct scaling_crossing *cr = beds[b].crossing[kind];
            if (cr && isfinite(cr->value) && cr->value < xmin && cr->value > -0.5 * xmax)
                xmin = cr->value;
        }
    double pad = 0.05 * (xmax - xmin);
    c.x0 = xmin - pad;
    c.x1 = xmax + pad;
    for (int kind = 0; kind < 2; kind++) {
        for (size_t b = 0; b < n_beds; b++) {
            const struct scaling_crossing *cr = beds[b].crossing[kind];
            if (!cr)
                continue;
            double ya, yb;
            scaling_line_eval(&cr->line, c.x0, &ya, NULL);
            scaling_line_eval(&cr->line, c.x1, &yb, NULL);
            if (isfinite(ya) && isfinite(yb)) {
                c.y0[kind] = fmin(c.y0[kind], fmin(ya, yb));
                c.y1[kind] = fmax(c.y1[kind], fmax(ya, yb));
            }
        }
        if (!(c.y1[kind] > c.y0[kind]))
            c.y1[kind] = c.y0[kind] + 1;
        double yp = 0.06 * (c.y1[kind] - c.y0[kind]);
        c.y0[kind] -= yp;
        c.y1[kind] += (6.0 + 1.2 * (double)n_beds) * yp;
    }
    return scaling_plot_run_(path, width ? width : 1400, height ? height : 650, draw_critical, &c,
                             err);
}
