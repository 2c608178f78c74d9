/* SPDX-License-Identifier: MIT
 * The critical-speed figure (M14 Fig. 9; scaling.h, scaling_plot_critical_speed): the rise speed
 * of every run against ṽ_osc, several beds, surfaced runs filled and censored ones as upper limits
 * (a hollow glyph at D/t_end, an arrow down: the run's speed is below it), each series' censored
 * fit from its ṽ_c up, the Γ̃ = 1 line ṽ_osc = 1/ω̃ (Γ̃ = Ã ω̃² = ṽ_osc ω̃ at fixed ω̃) and M14's
 * ṽ_c ≈ 1. PLplot pngcairo through plot.c's guard. The legend is under the plot, so it never
 * covers a point or a line: one row per bed (its symbol), one per series (its dash, ṽ_c and the
 * convection twin), and a line of notes; the default height grows by a row each. */
#include <math.h>
#include <stdio.h>

#include <plplot/plplot.h>

#include "scaling_internal.h"

#define MAX_BEDS 8
#define MAX_SERIES 16
#define MAX_OMEGAS 16

/* filled and hollow glyphs, one pair per bed */
static const char *const glyph_fill[MAX_BEDS] = {"●", "■", "▲", "◆", "▼", "★", "⬟", "⬢"};
static const char *const glyph_open[MAX_BEDS] = {"○", "□", "△", "◇", "▽", "☆", "⬠", "⬡"};

/* the layout in pixels, from the top: title, plot, tick labels and x label, one legend row per
 * bed and series, the notes line */
#define PX_TOP 58.5
#define PX_PLOT 500.0
#define PX_XLABEL 91.0
#define PX_ROW 26.0
#define PX_NOTES 46.0

struct crit_ctx {
    const struct scaling_plot_bed *beds;
    size_t n_beds;
    const struct scaling_plot_series *series;
    size_t n_series;
    double omegas[MAX_OMEGAS];
    size_t n_omegas;
    double x0, x1, y0, y1;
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

/* A series' dash: solid, then PLplot's styles 3.. (2 and 4 are the reference lines'). */
static int series_style(size_t s)
{
    static const int st[6] = {1, 3, 5, 6, 7, 8};
    return st[s % 6];
}

static void draw_runs(const struct crit_ctx *c)
{
    double arrow = 0.06 * (c->y1 - c->y0);
    for (size_t b = 0; b < c->n_beds; b++) {
        const struct scaling_plot_bed *bed = &c->beds[b];
        plcol0(1 + (int)b);
        plwidth(1.2);
        for (size_t i = 0; i < bed->n; i++) {
            PLFLT px = bed->v_osc[i], py = bed->speed[i];
            if (!isfinite(py))
                continue;
            if (bed->surfaced[i]) {
                plstring(1, &px, &py, glyph_fill[b]);
                continue;
            }
            PLFLT vx[2] = {px, px}, vy[2] = {py, py - arrow};
            plline(2, vx, vy);
            PLFLT hx[3] = {px - 0.012 * (c->x1 - c->x0), px, px + 0.012 * (c->x1 - c->x0)};
            PLFLT hy[3] = {py - 0.6 * arrow, py - arrow, py - 0.6 * arrow};
            plline(3, hx, hy);
            plstring(1, &px, &py, glyph_open[b]);
        }
    }
}

static void draw_plot(const struct crit_ctx *c)
{
    scaling_plot_frame_(c->x0, c->x1, c->y0, c->y1, "bcnst", "bcnstv", "ṽ#dosc#u = Ã ω̃ [-]",
                        "rise speed [cm s#u-1#d]",
                        "rise speed, censored runs as upper limits (M14 Fig. 9)");
    PLFLT zx[2] = {c->x0, c->x1}, zy[2] = {0, 0};
    plcol0(SCALING_PLOT_FG_);
    plwidth(1);
    plline(2, zx, zy);
    for (size_t k = 0; k < c->n_omegas; k++) {
        double x = 1.0 / c->omegas[k];
        if (x >= c->x0 && x <= c->x1)
            vline(x, c->y0, c->y1, 9, 2); /* short dashes: "dotted" */
    }
    if (1.0 >= c->x0 && 1.0 <= c->x1)
        vline(1.0, c->y0, c->y1, SCALING_PLOT_FG_, 4); /* long dashes: "dashed" */
    for (size_t s = 0; s < c->n_series; s++) {
        const struct scaling_plot_series *se = &c->series[s];
        if (!se->have)
            continue;
        double xa = fmax(c->x0, fmin(se->v_c, c->x1));
        PLFLT lx[2] = {xa, c->x1}, ly[2] = {se->c0 + se->c1 * xa, se->c0 + se->c1 * c->x1};
        plcol0(1 + (int)se->bed);
        pllsty(series_style(s));
        plwidth(1.5);
        plline(2, lx, ly);
        pllsty(1);
        if (se->v_c >= c->x0 && se->v_c <= c->x1) {
            PLFLT px = se->v_c, py = 0;
            plstring(1, &px, &py, "|");
        }
    }
    draw_runs(c);
}

/* One legend row (rows counted from the top of the legend's viewport). */
static void legend_row(const struct crit_ctx *c, size_t row, int colour, const char *glyph,
                       int style, const char *text)
{
    PLFLT ly = (double)(c->n_beds + c->n_series - row) - 0.5, lx = 0.02;
    plcol0(colour);
    plwidth(1.5);
    if (glyph) {
        plstring(1, &lx, &ly, glyph);
    } else {
        PLFLT sx[2] = {0.005, 0.045}, sy[2] = {ly, ly};
        pllsty(style);
        plline(2, sx, sy);
        pllsty(1);
    }
    plcol0(SCALING_PLOT_FG_);
    plptex(0.06, ly, 1, 0, 0, text);
}

static void draw_legend(const struct crit_ctx *c)
{
    plwind(0, 1, 0, (double)(c->n_beds + c->n_series));
    char text[256];
    for (size_t b = 0; b < c->n_beds; b++) {
        snprintf(text, sizeof text,
                 "%s (filled: surfaced; hollow with arrow: did not, v < D/t#dend#u)",
                 c->beds[b].label);
        legend_row(c, b, 1 + (int)b, glyph_fill[b], 1, text);
    }
    for (size_t s = 0; s < c->n_series; s++) {
        const struct scaling_plot_series *se = &c->series[s];
        char conv[96] = "";
        if (isfinite(se->conv_v_c))
            snprintf(conv, sizeof conv, "; convection zero %.2f ± %.2f", se->conv_v_c,
                     se->conv_err);
        if (se->have)
            snprintf(text, sizeof text, "%s: ṽ#dc#u = %.2f ± %.2f (censored fit)%s", se->label,
                     se->v_c, se->v_c_err, conv);
        else
            snprintf(text, sizeof text, "%s: no censored fit%s", se->label, conv);
        legend_row(c, c->n_beds + s, 1 + (int)se->bed, NULL, series_style(s), text);
    }
}

/* The notes, on one line in the current viewport. */
static void notes_line(const struct crit_ctx *c)
{
    char omegas[96] = "";
    size_t used = 0;
    for (size_t k = 0; k < c->n_omegas && used < sizeof omegas; k++)
        used += (size_t)snprintf(omegas + used, sizeof omegas - used, "%s%g", k ? ", " : "",
                                 c->omegas[k]);
    char note[320];
    snprintf(note, sizeof note,
             "dashed: ṽ#dc#u = 1 (M14)     dotted: Γ̃ = 1, ṽ#dosc#u = 1/ω̃ (ω̃ = %s)     "
             "|: a series' ṽ#dc#u",
             omegas);
    plwind(0, 1, 0, 1);
    plcol0(SCALING_PLOT_FG_);
    plptex(0, 0.6, 1, 0, 0, note);
}

static void draw_critical(const void *p)
{
    const struct crit_ctx *c = p;
    const double h = c->height, rows = PX_ROW * (double)(c->n_beds + c->n_series);
    const double plot_bottom = (PX_NOTES + rows + PX_XLABEL) / h, plot_top = 1 - PX_TOP / h;
    plschr(0, 0.75);
    plvpor(0.08, 0.97, plot_bottom, plot_top);
    draw_plot(c);
    plvpor(0.08, 0.97, PX_NOTES / h, (PX_NOTES + rows) / h);
    draw_legend(c);
    plvpor(0.08, 0.97, 0, PX_NOTES / h);
    notes_line(c);
}

/* Check the beds, collect the ω̃ (ascending) and the data's range into c. */
static enum scaling_status crit_scan(struct crit_ctx *c, struct dem_error *err)
{
    double xmax = 1.2, ymax = 0;
    for (size_t b = 0; b < c->n_beds; b++) {
        const struct scaling_plot_bed *bed = &c->beds[b];
        if (!bed->label ||
            (bed->n && (!bed->v_osc || !bed->omega_t || !bed->speed || !bed->surfaced)))
            return scaling_fail_(err, SCALING_ERR_NULL,
                                 "plot_critical_speed: bed %zu: label, v_osc, omega_t, speed and "
                                 "surfaced must not be NULL",
                                 b);
        for (size_t i = 0; i < bed->n; i++) {
            if (!isfinite(bed->v_osc[i]) || !(isfinite(bed->omega_t[i]) && bed->omega_t[i] > 0))
                return scaling_fail_(err, SCALING_ERR_INVALID,
                                     "plot_critical_speed: bed %zu run %zu: v_osc %g, omega %g", b,
                                     i, bed->v_osc[i], bed->omega_t[i]);
            xmax = fmax(xmax, bed->v_osc[i]);
            if (isfinite(bed->speed[i]))
                ymax = fmax(ymax, bed->speed[i]);
            size_t k = 0;
            while (k < c->n_omegas && c->omegas[k] != bed->omega_t[i])
                k++;
            if (k == c->n_omegas && c->n_omegas < MAX_OMEGAS) {
                while (k > 0 && c->omegas[k - 1] > bed->omega_t[i]) {
                    c->omegas[k] = c->omegas[k - 1];
                    k--;
                }
                c->omegas[k] = bed->omega_t[i];
                c->n_omegas++;
            }
        }
    }
    double xmin = 0;
    for (size_t s = 0; s < c->n_series; s++) {
        const struct scaling_plot_series *se = &c->series[s];
        if (se->bed >= c->n_beds)
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "plot_critical_speed: series %zu: bed %zu of %zu", s, se->bed,
                                 c->n_beds);
        if (se->have && isfinite(se->v_c) && se->v_c < xmin && se->v_c > -0.5 * xmax)
            xmin = se->v_c;
    }
    double pad = 0.05 * (xmax - xmin);
    c->x0 = xmin - pad;
    c->x1 = xmax + pad;
    for (size_t s = 0; s < c->n_series; s++)
        if (c->series[s].have && isfinite(c->series[s].c1))
            ymax = fmax(ymax, c->series[s].c0 + c->series[s].c1 * c->x1);
    c->y1 = ymax > 0 ? ymax : 1;
    c->y0 = -0.08 * c->y1; /* room for the arrows of bounds near 0 */
    c->y1 *= 1.06;
    return SCALING_OK;
}

enum scaling_status scaling_plot_critical_speed(const char *path, int width, int height,
                                                const struct scaling_plot_bed *beds, size_t n_beds,
                                                const struct scaling_plot_series *series,
                                                size_t n_series, struct dem_error *err)
{
    if (!beds || (n_series && !series))
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_critical_speed: beds or series is NULL");
    if (n_beds < 1 || n_beds > MAX_BEDS || n_series > MAX_SERIES)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "plot_critical_speed: %zu beds (1 to %d), %zu series (at most %d)",
                             n_beds, MAX_BEDS, n_series, MAX_SERIES);
    struct crit_ctx c = {beds, n_beds, series, n_series, {0}, 0, 0, 0, 0, 0, 0};
    enum scaling_status rc = crit_scan(&c, err);
    if (rc)
        return rc;
    double fixed = PX_TOP + PX_XLABEL + PX_ROW * (double)(n_beds + n_series) + PX_NOTES;
    c.height = height ? height : (int)ceil(fixed + PX_PLOT);
    if (c.height < fixed + 150)
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "plot_critical_speed: height %d pixels: %.0f needed for the legend "
                             "of %zu beds and %zu series and a 150-pixel plot",
                             c.height, ceil(fixed + 150), n_beds, n_series);
    return scaling_plot_run_(path, width ? width : 1100, c.height, draw_critical, &c, err);
}
