/* SPDX-License-Identifier: MIT
 * The three PNG plots of the `regolith scaling` pipeline, drawn with PLplot's pngcairo driver:
 *   1. intruder height z_l [cm] against cycle for several runs (2 z̄_s, the arrival level of
 *      M14 §3.1, dashed in the same colour);
 *   2. rise speed [cm/s] against a_g [cm/s²] on log axes with the fitted law v = k (a/a_ref)^β
 *      and the reference lines v ∝ a_g^{1/2} (M14 §3.5) and v ∝ a_g (Güttler et al. 2013), both
 *      through the fitted point at the geometric mean of a_g;
 *   3. rise speed [cm/s] against ṽ_osc = Aω/sqrt(a_g d_s) with the fitted line, ṽ_c = -c0/c1 and
 *      its ±1 se band (M14 §3.3).
 * PLplot keeps global state and reports fatal errors through plexit(), which calls exit(); the
 * exit handler installed here longjmps back into the plotting function instead (the jump never
 * leaves this file), and plabort() messages go into the error detail rather than to stderr. Each
 * plot uses its own PLplot stream, ended before returning. Not thread-safe. */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>

#include <plplot/plplot.h>

#include "scaling_internal.h"

_Static_assert(sizeof(PLFLT) == sizeof(double), "PLplot must be built with double PLFLT");

#define MAX_CURVES 12
#define MAX_POINTS 4096 /* points drawn per polyline segment batch */

static jmp_buf plot_jump;
static char plot_message[200];
static PLINT plot_errcode;
static char plot_errmsg[512]; /* PLplot writes plabort() messages here instead of stderr */

static int on_plexit(PLCHAR_VECTOR message)
{
    snprintf(plot_message, sizeof plot_message, "%s", message ? message : "");
    longjmp(plot_jump, 1);
}

static void on_plabort(PLCHAR_VECTOR message)
{
    if (plot_message[0] == '\0')
        snprintf(plot_message, sizeof plot_message, "%s", message ? message : "");
}

static void find_pngcairo(void *found)
{
    PLCHAR_VECTOR menu[128], names[128];
    PLCHAR_VECTOR *pm = menu, *pn = names;
    int n = 128;
    plgDevs(&pm, &pn, &n);
    for (int i = 0; i < n; i++)
        if (names[i] && strcmp(names[i], "pngcairo") == 0)
            *(int *)found = 1;
}

int scaling_plot_available(void)
{
    int found = 0;
    /* PLplot exits when it finds no drivers at all: caught, "not available" */
    if (scaling_plot_guard(find_pngcairo, &found, NULL))
        return 0;
    return found;
}

/* Line colours (cmap0 1..MAX_CURVES), readable on white. */
static const unsigned char palette[MAX_CURVES][3] = {
    {31, 119, 180},  {214, 39, 40},  {44, 160, 44}, {148, 103, 189},
    {255, 127, 14},  {23, 190, 207}, {140, 86, 75}, {227, 119, 194},
    {127, 127, 127}, {188, 189, 34}, {0, 0, 128},   {128, 0, 0},
};
enum { COL_BG = 0, COL_FG = 13, COL_BAND = 14, COL_GRID = 15 };

/* Checks made before PLplot sees anything: PLplot would exit on a bad file or prompt on stdin for
 * a missing driver. */
static enum scaling_status plot_check(const char *path, int width, int height,
                                      struct dem_error *err)
{
    if (!path)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot: path is NULL");
    if (width < 0 || height < 0 || (width == 0) != (height == 0) || width > 10000 ||
        height > 10000 || (width > 0 && (width < 200 || height < 150)))
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "plot: size %d x %d pixels (0 x 0 for the default, else 200 x 150 to "
                             "10000 x 10000)",
                             width, height);
    if (!scaling_plot_available())
        return scaling_fail_(err, SCALING_ERR_UNSUPPORTED,
                             "plot: PLplot has no pngcairo driver (install plplot-driver-cairo)");
    FILE *f = fopen(path, "wb");
    if (!f)
        return scaling_fail_(err, SCALING_ERR_IO, "plot: cannot write %s: %s", path,
                             strerror(errno));
    fclose(f);
    return SCALING_OK;
}

/* A new stream on path, white page, our palette, one viewport. */
static void plot_begin(const char *path, int width, int height)
{
    char geometry[32];
    snprintf(geometry, sizeof geometry, "%dx%d", width ? width : 1000, height ? height : 750);
    PLINT strm;
    plmkstrm(&strm);
    plot_errcode = 0;
    plot_errmsg[0] = '\0';
    plsError(&plot_errcode, plot_errmsg);
    plsdev("pngcairo");
    plsfnam(path);
    plsetopt("geometry", geometry);
    plscol0(COL_BG, 255, 255, 255);
    for (int i = 0; i < MAX_CURVES; i++)
        plscol0(1 + i, palette[i][0], palette[i][1], palette[i][2]);
    plscol0(COL_FG, 0, 0, 0);
    plscol0a(COL_BAND, 255, 165, 0, 0.3);
    plscol0(COL_GRID, 210, 210, 210);
    plinit();
    pladv(0);
    plschr(0, 1.1);
    plvpor(0.11, 0.96, 0.11, 0.92);
}

int scaling_plot_guard(void (*draw)(void *ctx), void *ctx, struct dem_error *err)
{
    plot_message[0] = '\0';
    plsexit(on_plexit);
    plsabort(on_plabort);
    if (setjmp(plot_jump)) { /* only unmodified parameters live across setjmp */
        dem_error_set(err, SCALING_ERR_PLOT, "%s", plot_message);
        return 1;
    }
    draw(ctx);
    dem_error_set(err, SCALING_OK, "%s", plot_message);
    return 0;
}

struct plot_job {
    const char *path;
    int width, height;
    void (*draw)(const void *ctx);
    const void *ctx;
};

static void plot_job_run(void *c)
{
    const struct plot_job *j = c;
    plot_begin(j->path, j->width, j->height);
    j->draw(j->ctx);
    plend1();
}

/* Run draw(ctx) on a fresh stream under the exit guard. */
static enum scaling_status plot_run(const char *path, int width, int height,
                                    void (*draw)(const void *ctx), const void *ctx,
                                    struct dem_error *err)
{
    enum scaling_status rc = plot_check(path, width, height, err);
    if (rc)
        return rc;
    struct plot_job job = {path, width, height, draw, ctx};
    struct dem_error guard = {0};
    if (scaling_plot_guard(plot_job_run, &job, &guard))
        return scaling_fail_(err, SCALING_ERR_PLOT, "plot %s: PLplot: %s", path, guard.message);
    if (guard.message[0] || plot_errcode)
        return scaling_fail_(err, SCALING_ERR_PLOT, "plot %s: %s", path,
                             guard.message[0] ? guard.message : plot_errmsg);
    return scaling_ok_(err);
}

static void plot_frame(double x0, double x1, double y0, double y1, const char *xopt,
                       const char *yopt, const char *xlabel, const char *ylabel, const char *title)
{
    plwind(x0, x1, y0, y1);
    plcol0(COL_GRID);
    plwidth(1);
    plbox(strstr(xopt, "l") ? "gh" : "g", 0, 0, strstr(yopt, "l") ? "gh" : "g", 0, 0);
    plcol0(COL_FG);
    plbox(xopt, 0, 0, yopt, 0, 0);
    pllab(xlabel, ylabel, title);
}

/* One legend entry at row `row` (0 = top) in the top-left corner: a line of the given style
 * (0 = none) and/or a symbol, then the text. */
static void legend_entry(int row, int colour, int style, int with_symbol, const char *text)
{
    PLFLT xmin, xmax, ymin, ymax;
    plgvpw(&xmin, &xmax, &ymin, &ymax);
    double dx = xmax - xmin, dy = ymax - ymin;
    double xs = xmin + 0.03 * dx;
    double y = ymax - (0.06 + 0.055 * row) * dy;
    PLFLT lx[2] = {xs, xs + 0.06 * dx}, ly[2] = {y, y};
    plcol0(colour);
    plwidth(2);
    if (style > 0) {
        pllsty(style);
        plline(2, lx, ly);
    }
    if (with_symbol) {
        PLFLT px = xs + 0.03 * dx, py = y;
        plpoin(1, &px, &py, 17);
    }
    pllsty(1);
    plcol0(COL_FG);
    plptex(xs + 0.075 * dx, y, 1, 0, 0, text);
}

static int finite_all(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

/* Draw a polyline of any length in batches of MAX_POINTS; y = scale * y_in. */
static void polyline(size_t n, const double *x, const double *y, double scale)
{
    double buf[MAX_POINTS];
    for (size_t i = 0; i + 1 < n; i += MAX_POINTS - 1) {
        size_t m = n - i < MAX_POINTS ? n - i : MAX_POINTS;
        for (size_t j = 0; j < m; j++)
            buf[j] = scale * y[i + j];
        plline((PLINT)m, x + i, buf);
    }
}

/* ---- 1. heights against cycle ---- */

struct heights_ctx {
    const struct scaling_plot_curve *curves;
    size_t n_curves;
    double x0, x1, y1;
};

static void draw_heights(const void *p)
{
    const struct heights_ctx *c = p;
    plot_frame(c->x0, c->x1, 0, 1.15 * c->y1, "bcnst", "bcnstv", "cycle",
               "intruder height z#dl#u [cm]",
               "Intruder height against cycle (dashed: 2 median z#ds#u, the surface)");
    for (size_t i = 0; i < c->n_curves; i++) {
        const struct scaling_plot_curve *k = &c->curves[i];
        plcol0((PLINT)(1 + i));
        plwidth(2);
        pllsty(1);
        polyline(k->n, k->cycle, k->intruder_z, 1.0);
        if (k->median_small_z) {
            pllsty(2);
            polyline(k->n, k->cycle, k->median_small_z, 2.0);
            pllsty(1);
        }
        legend_entry((int)i, (int)(1 + i), 1, 0, k->label ? k->label : "");
    }
}

enum scaling_status scaling_plot_heights(const char *path, int width, int height,
                                         const struct scaling_plot_curve *curves, size_t n_curves,
                                         struct dem_error *err)
{
    if (!curves)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_heights: curves is NULL");
    if (n_curves < 1 || n_curves > MAX_CURVES)
        return scaling_fail_(err, SCALING_ERR_INVALID, "plot_heights: %zu curves (1 to %d)",
                             n_curves, MAX_CURVES);
    struct heights_ctx c = {curves, n_curves, INFINITY, -INFINITY, 0};
    for (size_t i = 0; i < n_curves; i++) {
        const struct scaling_plot_curve *k = &curves[i];
        if (!k->cycle || !k->intruder_z)
            return scaling_fail_(err, SCALING_ERR_NULL, "plot_heights: curves[%zu] has NULL data",
                                 i);
        if (k->n < 2)
            return scaling_fail_(err, SCALING_ERR_TOO_FEW, "plot_heights: curves[%zu]: n = %zu", i,
                                 k->n);
        if (!finite_all(k->cycle, k->n) || !finite_all(k->intruder_z, k->n) ||
            (k->median_small_z && !finite_all(k->median_small_z, k->n)))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "plot_heights: curves[%zu] has a value that is not finite", i);
        for (size_t j = 0; j < k->n; j++) {
            c.x0 = fmin(c.x0, k->cycle[j]);
            c.x1 = fmax(c.x1, k->cycle[j]);
            c.y1 = fmax(c.y1, k->intruder_z[j]);
            if (k->median_small_z)
                c.y1 = fmax(c.y1, 2 * k->median_small_z[j]);
        }
    }
    if (!(c.x1 > c.x0) || !(c.y1 > 0))
        return scaling_fail_(err, SCALING_ERR_DEGENERATE,
                             "plot_heights: cycles span %g to %g, heights up to %g cm: nothing "
                             "to draw",
                             c.x0, c.x1, c.y1);
    return plot_run(path, width, height, draw_heights, &c, err);
}

/* ---- 2. rise speed against gravity, log-log ---- */

struct gravity_ctx {
    const double *a_g, *speed, *sigma;
    size_t n;
    const struct scaling_power_law *law;
    double X0, X1, Y0, Y1; /* log10 frame */
    double lgm, lva;       /* log10 of the anchor point of the reference lines */
};

static void draw_gravity(const void *p)
{
    const struct gravity_ctx *c = p;
    plot_frame(c->X0, c->X1, c->Y0, c->Y1, "bcnstl", "bcnstlv", "gravity a#dg#u [cm s#u-2#d]",
               "rise speed [cm s#u-1#d]", "Rise speed against gravity");
    PLFLT lx[2] = {c->X0, c->X1}, ly[2];
    int row = 0;
    if (c->law) { /* first, so the dashed reference lines stay visible on top */
        const struct scaling_power_law *law = c->law;
        ly[0] = log10(law->prefactor) + law->beta * (c->X0 - log10(law->a_ref));
        ly[1] = log10(law->prefactor) + law->beta * (c->X1 - log10(law->a_ref));
        plcol0(2);
        plwidth(3.5);
        plline(2, lx, ly);
        char text[96];
        snprintf(text, sizeof text, "fit: #gb = %.3f ± %.3f", law->beta, law->beta_se);
        legend_entry(row++, 2, 1, 0, text);
    }
    ly[0] = c->lva + 0.5 * (c->X0 - c->lgm);
    ly[1] = c->lva + 0.5 * (c->X1 - c->lgm);
    plcol0(3);
    pllsty(2);
    plwidth(1.5);
    plline(2, lx, ly);
    ly[0] = c->lva + (c->X0 - c->lgm);
    ly[1] = c->lva + (c->X1 - c->lgm);
    plcol0(5);
    pllsty(3);
    plline(2, lx, ly);
    pllsty(1);
    legend_entry(row++, 3, 2, 0, "v ∝ a#dg#u#u1/2#d (M14)");
    legend_entry(row++, 5, 3, 0, "v ∝ a#dg#u (linear)");
    double px[MAX_POINTS], py[MAX_POINTS], plo[MAX_POINTS], phi[MAX_POINTS];
    for (size_t i = 0; i < c->n; i++) {
        px[i] = log10(c->a_g[i]);
        py[i] = log10(c->speed[i]);
        if (c->sigma) {
            phi[i] = log10(c->speed[i] + c->sigma[i]);
            plo[i] = c->speed[i] > c->sigma[i] ? log10(c->speed[i] - c->sigma[i]) : c->Y0;
        }
    }
    plcol0(1);
    plwidth(1.5);
    if (c->sigma)
        plerry((PLINT)c->n, px, plo, phi);
    plssym(0, 1.3);
    plpoin((PLINT)c->n, px, py, 17);
    legend_entry(row, 1, 0, 1, c->sigma ? "mean over seeds ± se" : "runs");
}

enum scaling_status scaling_plot_speed_gravity(const char *path, int width, int height,
                                               const double *a_g, const double *speed,
                                               const double *sigma, size_t n,
                                               const struct scaling_power_law *law,
                                               struct dem_error *err)
{
    if (!a_g || !speed)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_speed_gravity: a_g and speed are NULL");
    if (n < 1 || n > MAX_POINTS)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW, "plot_speed_gravity: n = %zu (1 to %d)", n,
                             MAX_POINTS);
    double lx0 = INFINITY, lx1 = -INFINITY, ly0 = INFINITY, ly1 = -INFINITY, lgm = 0, lvm = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(a_g[i]) || !isfinite(speed[i]) || (sigma && !isfinite(sigma[i])))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "plot_speed_gravity: point %zu is not finite", i);
        if (!(a_g[i] > 0) || !(speed[i] > 0) || (sigma && sigma[i] < 0))
            return scaling_fail_(err, SCALING_ERR_DOMAIN,
                                 "plot_speed_gravity: point %zu (a_g = %g, v = %g): log axes need "
                                 "a_g > 0, v > 0, sigma >= 0",
                                 i, a_g[i], speed[i]);
        double lx = log10(a_g[i]), lo = log10(speed[i]), hi = lo;
        if (sigma) {
            hi = log10(speed[i] + sigma[i]);
            lo = speed[i] > sigma[i] ? log10(speed[i] - sigma[i]) : lo - 1;
        }
        lx0 = fmin(lx0, lx);
        lx1 = fmax(lx1, lx);
        ly0 = fmin(ly0, lo);
        ly1 = fmax(ly1, hi);
        lgm += lx / (double)n;
        lvm += log10(speed[i]) / (double)n;
    }
    if (law &&
        !(isfinite(law->beta) && isfinite(law->prefactor) && law->prefactor > 0 && law->a_ref > 0))
        return scaling_fail_(err, SCALING_ERR_INVALID, "plot_speed_gravity: the law is not valid");
    struct gravity_ctx c = {a_g, speed, sigma, n, law, 0, 0, 0, 0, lgm, lvm};
    /* Anchor of the reference lines: the fit (or the data's centre) at the geometric mean. */
    if (law)
        c.lva = log10(law->prefactor) + law->beta * (lgm - log10(law->a_ref));
    double pad = lx1 > lx0 ? 0.08 * (lx1 - lx0) : 0.5;
    c.X0 = lx0 - pad;
    c.X1 = lx1 + pad;
    /* The √ and linear lines must fit too, over the plotted range. */
    ly0 = fmin(ly0, fmin(c.lva + 0.5 * (c.X0 - lgm), c.lva + (c.X0 - lgm)));
    ly1 = fmax(ly1, fmax(c.lva + 0.5 * (c.X1 - lgm), c.lva + (c.X1 - lgm)));
    double ypad = 0.08 * (ly1 - ly0) + 0.05;
    c.Y0 = ly0 - ypad;
    c.Y1 = ly1 + 3 * ypad;
    return plot_run(path, width, height, draw_gravity, &c, err);
}

/* ---- 3. rise speed against ṽ_osc ---- */

struct vosc_ctx {
    const double *v_osc, *speed, *sigma;
    size_t n;
    const struct scaling_crossing *crossing;
    double X0, X1, Y0, Y1;
};

static void draw_vosc(const void *p)
{
    const struct vosc_ctx *c = p;
    plot_frame(c->X0, c->X1, c->Y0, c->Y1, "bcnst", "bcnstv",
               "oscillation speed ṽ#dosc#u = A#gw / (a#dg#u d#ds#u)#u1/2#d [-]",
               "rise speed [cm s#u-1#d]", "Rise speed against oscillation speed");
    PLFLT zx[2] = {c->X0, c->X1}, zy[2] = {0, 0};
    plcol0(COL_FG);
    plwidth(1);
    plline(2, zx, zy);
    int row = 0;
    if (c->crossing) {
        double x0 = c->crossing->value, s = c->crossing->se;
        PLFLT bx[4] = {x0 - s, x0 + s, x0 + s, x0 - s}, by[4] = {c->Y0, c->Y0, c->Y1, c->Y1};
        plcol0(COL_BAND);
        plfill(4, bx, by);
        PLFLT vx[2] = {x0, x0}, vy[2] = {c->Y0, c->Y1};
        plcol0(4);
        pllsty(2);
        plwidth(2);
        plline(2, vx, vy);
        pllsty(1);
        PLFLT ly[2];
        scaling_line_eval(&c->crossing->line, c->X0, &ly[0], NULL);
        scaling_line_eval(&c->crossing->line, c->X1, &ly[1], NULL);
        plcol0(2);
        plline(2, zx, ly);
        char text[96];
        snprintf(text, sizeof text, "fit, #gx#u2#d/dof = %.3g", c->crossing->line.chisq_dof);
        legend_entry(row++, 2, 1, 0, text);
        snprintf(text, sizeof text, "ṽ#dc#u = %.3f ± %.3f (band: ±1 se)", x0, s);
        legend_entry(row++, 4, 2, 0, text);
    }
    double plo[MAX_POINTS], phi[MAX_POINTS];
    if (c->sigma)
        for (size_t i = 0; i < c->n; i++) {
            plo[i] = c->speed[i] - c->sigma[i];
            phi[i] = c->speed[i] + c->sigma[i];
        }
    plcol0(1);
    plwidth(1.5);
    if (c->sigma)
        plerry((PLINT)c->n, c->v_osc, plo, phi);
    plssym(0, 1.3);
    plpoin((PLINT)c->n, c->v_osc, c->speed, 17);
    legend_entry(row, 1, 0, 1, c->sigma ? "mean over seeds ± se" : "runs");
}

enum scaling_status scaling_plot_speed_vosc(const char *path, int width, int height,
                                            const double *v_osc, const double *speed,
                                            const double *sigma, size_t n,
                                            const struct scaling_crossing *crossing,
                                            struct dem_error *err)
{
    if (!v_osc || !speed)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_speed_vosc: v_osc and speed are NULL");
    if (n < 1 || n > MAX_POINTS)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW, "plot_speed_vosc: n = %zu (1 to %d)", n,
                             MAX_POINTS);
    double x0 = INFINITY, x1 = -INFINITY, y0 = 0, y1 = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v_osc[i]) || !isfinite(speed[i]) ||
            (sigma && !(isfinite(sigma[i]) && sigma[i] >= 0)))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "plot_speed_vosc: point %zu is not finite (or sigma < 0)", i);
        double s = sigma ? sigma[i] : 0;
        x0 = fmin(x0, v_osc[i]);
        x1 = fmax(x1, v_osc[i]);
        y0 = fmin(y0, speed[i] - s);
        y1 = fmax(y1, speed[i] + s);
    }
    if (crossing) {
        if (!isfinite(crossing->value) || !isfinite(crossing->se))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "plot_speed_vosc: the crossing is not finite");
        x0 = fmin(x0, crossing->value - 1.5 * crossing->se);
        x1 = fmax(x1, crossing->value + 1.5 * crossing->se);
    }
    x0 = fmin(x0, 0.0);
    double pad = x1 > x0 ? 0.05 * (x1 - x0) : 0.5;
    struct vosc_ctx c = {v_osc, speed, sigma, n, crossing, x0 - pad, x1 + pad, 0, 0};
    if (crossing) {
        double ya, yb;
        scaling_line_eval(&crossing->line, c.X0, &ya, NULL);
        scaling_line_eval(&crossing->line, c.X1, &yb, NULL);
        y0 = fmin(y0, fmin(ya, yb));
        y1 = fmax(y1, fmax(ya, yb));
    }
    if (!(y1 > y0))
        y1 = y0 + 1;
    double ypad = 0.06 * (y1 - y0);
    c.Y0 = y0 - ypad;
    c.Y1 = y1 + 4 * ypad;
    return plot_run(path, width, height, draw_vosc, &c, err);
}

/* ---- for scaling's other plotting files (convection_plot.c): the same guard, frame and
 * legend, so every PNG of the library is drawn alike (scaling_internal.h) */

enum scaling_status scaling_plot_run_(const char *path, int width, int height,
                                      void (*draw)(const void *ctx), const void *ctx,
                                      struct dem_error *err)
{
    return plot_run(path, width, height, draw, ctx, err);
}

void scaling_plot_frame_(double x0, double x1, double y0, double y1, const char *xopt,
                         const char *yopt, const char *xlabel, const char *ylabel,
                         const char *title)
{
    plot_frame(x0, x1, y0, y1, xopt, yopt, xlabel, ylabel, title);
}

void scaling_plot_legend_(int row, int colour, int style, int with_symbol, const char *text)
{
    legend_entry(row, colour, style, with_symbol, text);
}
