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

int scaling_plot_available(void)
{
    PLCHAR_VECTOR menu[128], names[128];
    PLCHAR_VECTOR *pm = menu, *pn = names;
    int n = 128;
    plgDevs(&pm, &pn, &n);
    for (int i = 0; i < n; i++)
        if (names[i] && strcmp(names[i], "pngcairo") == 0)
            return 1;
    return 0;
}

/* Line colours (cmap0 1..MAX_CURVES), readable on white. */
static const unsigned char palette[MAX_CURVES][3] = {
    {31, 119, 180}, {214, 39, 40},  {44, 160, 44},   {148, 103, 189}, {255, 127, 14}, {23, 190, 207},
    {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34},  {0, 0, 128},    {128, 0, 0},
};
enum { COL_BG = 0, COL_FG = 13, COL_BAND = 14, COL_GRID = 15 };

/* Check that path can be written (PLplot would exit on failure) and open a stream on it. */
static enum scaling_status plot_open(const char *path, int width, int height,
                                     struct scaling_error *err)
{
    if (!path)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot: path is NULL");
    if (width < 0 || height < 0 || (width == 0) != (height == 0) || width > 10000 ||
        height > 10000 || (width > 0 && (width < 200 || height < 150)))
        return scaling_fail_(err, SCALING_ERR_INVALID,
                             "plot: size %d x %d pixels (0 x 0 for the default, else 200 x 150 to "
                             "10000 x 10000)",
                             width, height);
    FILE *f = fopen(path, "wb");
    if (!f)
        return scaling_fail_(err, SCALING_ERR_IO, "plot: cannot write %s: %s", path,
                             strerror(errno));
    fclose(f);
    if (!scaling_plot_available())
        return scaling_fail_(err, SCALING_ERR_UNSUPPORTED,
                             "plot: PLplot has no pngcairo driver (install plplot-driver-cairo)");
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
    return SCALING_OK;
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

/* One legend entry at row `row` (0 = top) in the top-left (left = 1) or top-right corner. */
static void legend_entry(int row, int left, int colour, int style, int with_symbol,
                         const char *text)
{
    PLFLT xmin, xmax, ymin, ymax;
    plgvpw(&xmin, &xmax, &ymin, &ymax);
    double dx = xmax - xmin, dy = ymax - ymin;
    double xs = left ? xmin + 0.03 * dx : xmin + 0.62 * dx;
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

static enum scaling_status plot_close(const char *path, struct scaling_error *err)
{
    plend1();
    if (plot_message[0] || plot_errcode)
        return scaling_fail_(err, SCALING_ERR_PLOT, "plot %s: %s", path,
                             plot_message[0] ? plot_message : plot_errmsg);
    return scaling_ok_(err);
}

/* Everything PLplot-facing runs under this guard: returns nonzero after a plexit(). */
#define PLOT_GUARD(path, err)                                                                  \
    do {                                                                                       \
        plot_message[0] = '\0';                                                                \
        plsexit(on_plexit);                                                                    \
        plsabort(on_plabort);                                                                  \
        if (setjmp(plot_jump))                                                                 \
            return scaling_fail_(err, SCALING_ERR_PLOT, "plot %s: PLplot: %s", path,           \
                                 plot_message);                                                \
    } while (0)

static int finite_all(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

/* Draw a polyline of any length in batches PLplot's PLINT count can hold. */
static void polyline(size_t n, const double *x, const double *y)
{
    for (size_t i = 0; i + 1 < n; i += MAX_POINTS - 1) {
        size_t m = n - i < MAX_POINTS ? n - i : MAX_POINTS;
        plline((PLINT)m, x + i, y + i);
    }
}

enum scaling_status scaling_plot_heights(const char *path, int width, int height,
                                         const struct scaling_plot_curve *curves, size_t n_curves,
                                         struct scaling_error *err)
{
    if (!curves)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_heights: curves is NULL");
    if (n_curves < 1 || n_curves > MAX_CURVES)
        return scaling_fail_(err, SCALING_ERR_INVALID, "plot_heights: %zu curves (1 to %d)",
                             n_curves, MAX_CURVES);
    double x0 = INFINITY, x1 = -INFINITY, y1 = 0;
    for (size_t c = 0; c < n_curves; c++) {
        const struct scaling_plot_curve *k = &curves[c];
        if (!k->cycle || !k->intruder_z)
            return scaling_fail_(err, SCALING_ERR_NULL, "plot_heights: curves[%zu] has NULL data",
                                 c);
        if (k->n < 2)
            return scaling_fail_(err, SCALING_ERR_TOO_FEW, "plot_heights: curves[%zu]: n = %zu",
                                 c, k->n);
        if (!finite_all(k->cycle, k->n) || !finite_all(k->intruder_z, k->n) ||
            (k->median_small_z && !finite_all(k->median_small_z, k->n)))
            return scaling_fail_(err, SCALING_ERR_INVALID,
                                 "plot_heights: curves[%zu] has a value that is not finite", c);
        for (size_t i = 0; i < k->n; i++) {
            x0 = fmin(x0, k->cycle[i]);
            x1 = fmax(x1, k->cycle[i]);
            y1 = fmax(y1, k->intruder_z[i]);
            if (k->median_small_z)
                y1 = fmax(y1, 2 * k->median_small_z[i]);
        }
    }
    if (!(x1 > x0) || !(y1 > 0))
        return scaling_fail_(err, SCALING_ERR_DEGENERATE,
                             "plot_heights: cycles span %g to %g, heights up to %g cm: nothing "
                             "to draw",
                             x0, x1, y1);
    enum scaling_status rc = plot_open(path, width, height, err);
    if (rc)
        return rc;
    PLOT_GUARD(path, err);
    plot_frame(x0, x1, 0, 1.15 * y1, "bcnst", "bcnstv", "cycle", "intruder height z#dl#u [cm]",
               "Intruder height against cycle (dashed: 2 median z#ds#u, the surface)");
    for (size_t c = 0; c < n_curves; c++) {
        const struct scaling_plot_curve *k = &curves[c];
        plcol0((PLINT)(1 + c));
        plwidth(2);
        pllsty(1);
        polyline(k->n, k->cycle, k->intruder_z);
        if (k->median_small_z) {
            pllsty(2);
            double buf[MAX_POINTS];
            for (size_t i = 0; i + 1 < k->n; i += MAX_POINTS - 1) {
                size_t m = k->n - i < MAX_POINTS ? k->n - i : MAX_POINTS;
                for (size_t j = 0; j < m; j++)
                    buf[j] = 2 * k->median_small_z[i + j];
                plline((PLINT)m, k->cycle + i, buf);
            }
            pllsty(1);
        }
        legend_entry((int)c, 1, (int)(1 + c), 1, 0, k->label ? k->label : "");
    }
    return plot_close(path, err);
}

enum scaling_status scaling_plot_speed_gravity(const char *path, int width, int height,
                                               const double *a_g, const double *speed,
                                               const double *sigma, size_t n,
                                               const struct scaling_power_law *law,
                                               struct scaling_error *err)
{
    if (!a_g || !speed)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_speed_gravity: a_g and speed are NULL");
    if (n < 1 || n > MAX_POINTS)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW, "plot_speed_gravity: n = %zu", n);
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
    if (law && !(isfinite(law->beta) && isfinite(law->prefactor) && law->prefactor > 0 &&
                 law->a_ref > 0))
        return scaling_fail_(err, SCALING_ERR_INVALID, "plot_speed_gravity: the law is not valid");
    /* Anchor of the reference lines: the fit (or the data's centre) at the geometric mean. */
    double lva = law ? log10(law->prefactor) + law->beta * (lgm - log10(law->a_ref)) : lvm;
    double pad = lx1 > lx0 ? 0.08 * (lx1 - lx0) : 0.5;
    double X0 = lx0 - pad, X1 = lx1 + pad;
    /* The √ and linear lines must fit too, over the plotted range. */
    ly0 = fmin(ly0, fmin(lva + 0.5 * (X0 - lgm), lva + (X0 - lgm)));
    ly1 = fmax(ly1, fmax(lva + 0.5 * (X1 - lgm), lva + (X1 - lgm)));
    double ypad = 0.08 * (ly1 - ly0) + 0.05;
    enum scaling_status rc = plot_open(path, width, height, err);
    if (rc)
        return rc;
    PLOT_GUARD(path, err);
    plot_frame(X0, X1, ly0 - ypad, ly1 + 2.5 * ypad, "bcnstl", "bcnstlv",
               "gravity a#dg#u [cm s#u-2#d]", "rise speed [cm s#u-1#d]",
               "Rise speed against gravity");
    PLFLT lx[2] = {X0, X1}, ly[2];
    if (law) { /* first, so the dashed reference lines stay visible on top */
        ly[0] = log10(law->prefactor) + law->beta * (X0 - log10(law->a_ref));
        ly[1] = log10(law->prefactor) + law->beta * (X1 - log10(law->a_ref));
        plcol0(2);
        plwidth(3.5);
        plline(2, lx, ly);
        char text[96];
        snprintf(text, sizeof text, "fit: #gb = %.3f ± %.3f", law->beta, law->beta_se);
        legend_entry(0, 1, 2, 1, 0, text);
    }
    ly[0] = lva + 0.5 * (X0 - lgm);
    ly[1] = lva + 0.5 * (X1 - lgm);
    plcol0(3);
    pllsty(2);
    plwidth(1.5);
    plline(2, lx, ly);
    ly[0] = lva + (X0 - lgm);
    ly[1] = lva + (X1 - lgm);
    plcol0(5);
    pllsty(3);
    plline(2, lx, ly);
    pllsty(1);
    legend_entry(law ? 1 : 0, 1, 3, 2, 0, "v ∝ a#dg#u#u1/2#d (M14)");
    legend_entry(law ? 2 : 1, 1, 5, 3, 0, "v ∝ a#dg#u (linear)");
    double px[MAX_POINTS], py[MAX_POINTS], plo[MAX_POINTS], phi[MAX_POINTS];
    for (size_t i = 0; i < n; i++) {
        px[i] = log10(a_g[i]);
        py[i] = log10(speed[i]);
        if (sigma) {
            phi[i] = log10(speed[i] + sigma[i]);
            plo[i] = speed[i] > sigma[i] ? log10(speed[i] - sigma[i]) : ly0 - ypad;
        }
    }
    plcol0(1);
    plwidth(1.5);
    if (sigma)
        plerry((PLINT)n, px, plo, phi);
    plssym(0, 1.3);
    plpoin((PLINT)n, px, py, 17);
    return plot_close(path, err);
}

enum scaling_status scaling_plot_speed_vosc(const char *path, int width, int height,
                                            const double *v_osc, const double *speed,
                                            const double *sigma, size_t n,
                                            const struct scaling_crossing *crossing,
                                            struct scaling_error *err)
{
    if (!v_osc || !speed)
        return scaling_fail_(err, SCALING_ERR_NULL, "plot_speed_vosc: v_osc and speed are NULL");
    if (n < 1 || n > MAX_POINTS)
        return scaling_fail_(err, SCALING_ERR_TOO_FEW, "plot_speed_vosc: n = %zu", n);
    double x0 = INFINITY, x1 = -INFINITY, y0 = 0, y1 = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v_osc[i]) || !isfinite(speed[i]) || (sigma && !(sigma[i] >= 0)) ||
            (sigma && !isfinite(sigma[i])))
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
    double X0 = x0 - pad, X1 = x1 + pad;
    if (crossing) {
        double ya, yb;
        scaling_line_eval(&crossing->line, X0, &ya, NULL);
        scaling_line_eval(&crossing->line, X1, &yb, NULL);
        y0 = fmin(y0, fmin(ya, yb));
        y1 = fmax(y1, fmax(ya, yb));
    }
    if (!(y1 > y0))
        y1 = y0 + 1;
    double ypad = 0.06 * (y1 - y0);
    double Y0 = y0 - ypad, Y1 = y1 + 4 * ypad;
    enum scaling_status rc = plot_open(path, width, height, err);
    if (rc)
        return rc;
    PLOT_GUARD(path, err);
    plot_frame(X0, X1, Y0, Y1, "bcnst", "bcnstv",
               "oscillation speed ṽ#dosc#u = A#gw / (a#dg#u d#ds#u)#u1/2#d [-]",
               "rise speed [cm s#u-1#d]", "Rise speed against oscillation speed");
    PLFLT zx[2] = {X0, X1}, zy[2] = {0, 0};
    plcol0(COL_FG);
    plwidth(1);
    plline(2, zx, zy);
    if (crossing) {
        double c = crossing->value, s = crossing->se;
        PLFLT bx[4] = {c - s, c + s, c + s, c - s}, by[4] = {Y0, Y0, Y1, Y1};
        plcol0(COL_BAND);
        plfill(4, bx, by);
        PLFLT vx[2] = {c, c}, vy[2] = {Y0, Y1};
        plcol0(4);
        pllsty(2);
        plwidth(2);
        plline(2, vx, vy);
        pllsty(1);
        PLFLT lx[2] = {X0, X1}, ly[2];
        scaling_line_eval(&crossing->line, X0, &ly[0], NULL);
        scaling_line_eval(&crossing->line, X1, &ly[1], NULL);
        plcol0(2);
        plline(2, lx, ly);
        char text[96];
        snprintf(text, sizeof text, "fit, #gx#u2#d/dof = %.3g", crossing->line.chisq_dof);
        legend_entry(0, 1, 2, 1, 0, text);
        snprintf(text, sizeof text, "ṽ#dc#u = %.3f ± %.3f (band: ±1 se)", c, s);
        legend_entry(1, 1, 4, 2, 0, text);
    }
    double px[MAX_POINTS], plo[MAX_POINTS], phi[MAX_POINTS];
    for (size_t i = 0; i < n; i++) {
        px[i] = v_osc[i];
        if (sigma) {
            plo[i] = speed[i] - sigma[i];
            phi[i] = speed[i] + sigma[i];
        }
    }
    plcol0(1);
    plwidth(1.5);
    if (sigma)
        plerry((PLINT)n, px, plo, phi);
    plssym(0, 1.3);
    plpoin((PLINT)n, px, speed, 17);
    legend_entry(crossing ? 2 : 0, 1, 1, 0, 1, "mean over seeds ± se");
    return plot_close(path, err);
}
