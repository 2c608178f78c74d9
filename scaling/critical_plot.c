/* SPDX-License-Identifier: MIT
 * The critical-speed figure (M14 Fig. 9; scaling.h, scaling_plot_critical_speed): rise speed
 * against ṽ_osc for several beds, first crossing (left) and persistent rise (right), with each
 * bed's fitted line and ṽ_c, the Γ̃ = 1 line ṽ_osc = 1/ω̃ (Γ̃ = Ã ω̃² = ṽ_osc ω̃ at fixed ω̃) and
 * M14's ṽ_c ≈ 1. PLplot pngcairo through plot.c's guard. The legend is outside the plot
 * areas, so it never covers a point or a line: each panel's beds (symbol, ṽ_c or "no fit")
 * under its x label, and one line of notes (hollow, dashed, dotted) under both; the figure's
 * default height grows by a row per bed to make room. */
#include <math.h>
#include <stdio.h>

#include <plplot/plplot.h>

#include "scaling_internal.h"

#define MAX_BEDS 8
#define MAX_OMEGAS 16

/* filled and hollow glyphs, one pair per bed */
static const char *const glyph_fill[MAX_BEDS] = {"●", "■", "▲", "◆", "▼", "★", "⬟", "⬢"};
static const char *const glyph_open[MAX_BEDS] = {"○", "□", "△", "◇", "▽", "☆", "⬠", "⬡"};

/* the layout in pixels, from the top: title, plot, tick labels and x label, one legend row per
 * bed, the notes line */
#define PX_TOP 58.5
#define PX_PLOT 500.0
#define PX_XLABEL 91.0
#define PX_ROW 30.0
#define PX_NOTES 46.0

struct crit_ctx {
    const struct scaling_plot_bed *beds;
    size_t n_beds;
    unsigned n_persist;
    double omegas[MAX_OMEGAS];
    size_t n_omegas;
    double x0, x1, y0[2], y1[2];
    int height; /* [pixels] */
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
    for (size_t b = 0; b < c->n_beds; b++) {
        const struct scaling_plot_bed *bed = &c->beds[b];
        int colour = 1 + (int)b;
        const struct scaling_crossing *cr = bed->crossing[kind];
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
    }
}

/* Panel kind's legend, in the current viewport (under the panel's x label): one row per bed,
 * its symbol and ṽ_c ± se or "no fit". */
static void panel_legend(const struct crit_ctx *c, int kind)
{
    plwind(0, 1, 0, (double)c->n_beds);
    for (size_t b = 0; b < c->n_beds; b++) {
        const struct scaling_plot_bed *bed = &c->beds[b];
        const struct scaling_crossing *cr = bed->crossing[kind];
        char text[128];
        if (cr)
            snprintf(text, sizeof text, "%s: ṽ#dc#u = %.2f ± %.2f (%zu pts)", bed->label, cr->value,
                     cr->se_scaled, cr->line.n);
        else
            snprintf(text, sizeof text, "%s: no fit", bed->label);
        PLFLT lx = 0.02, ly = (double)(c->n_beds - b) - 0.5;
        plcol0(1 + (int)b);
        plwidth(1.2);
        plstring(1, &lx, &ly, glyph_fill[b]);
        plcol0(SCALING_PLOT_FG_);
        plptex(lx + 0.04, ly, 1, 0, 0, text);
    }
}

/* The notes both panels share, on one line in the current viewport. */
static void notes_line(const struct crit_ctx *c)
{
    char omegas[96] = "";
    size_t used = 0;
    for (size_t k = 0; k < c->n_omegas && used < sizeof omegas; k++)
        used += (size_t)snprintf(omegas + used, sizeof omegas - used, "%s%g", k ? ", " : "",
                                 c->omegas[k]);
    char note[320];
    snprintf(note, sizeof note,
             "hollow: not every run rose (not fitted)     dashed: ṽ#dc#u = 1 "
             "(M14)     dotted: Γ̃ = 1, ṽ#dosc#u = 1/ω̃ (ω̃ = %s)",
             omegas);
    plwind(0, 1, 0, 1);
    plcol0(SCALING_PLOT_FG_);
    plptex(0, 0.6, 1, 0, 0, note);
}

static void draw_critical(const void *p)
{
    const struct crit_ctx *c = p;
    const double h = c->height, rows = PX_ROW * (double)c->n_beds;
    const double left[2] = {0.07, 0.565}, right[2] = {0.485, 0.98};
    const double plot_bottom = (PX_NOTES + rows + PX_XLABEL) / h, plot_top = 1 - PX_TOP / h;
    plschr(0, 0.75);
    for (int kind = 0; kind < 2; kind++) {
        plvpor(left[kind], right[kind], plot_bottom, plot_top);
        panel(c, kind);
        plvpor(left[kind], right[kind], PX_NOTES / h, (PX_NOTES + rows) / h);
        panel_legend(c, kind);
    }
    plvpor(left[0], right[1], 0, PX_NOTES / h);
    notes_line(c);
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
    struct crit_ctx c = {beds, n_beds, n_persist, {0}, 0, 0, 0, {0, 0}, {0, 0}, 0};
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
        c.y1[kind] += yp; /* no headroom for a legend: it is below the plot */
    }
    /* the default height fits a 500-pixel plot above the legend's rows */
    double fixed = PX_TOP + PX_XLABEL + PX_ROW * (double)n_beds + PX_NOTES;
    c.height = height ? height : (int)ceil(fixed + PX_PLOT);
    if (c.height < fixed + 150)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "plot_critical_speed: height %d pixels: %.0f needed for %zu beds' "
                             "legend and a 150-pixel plot",
                             c.height, ceil(fixed + 150), n_beds);
    return scaling_plot_run_(path, width ? width : 1400, c.height, draw_critical, &c, err);
}
