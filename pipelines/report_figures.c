/* SPDX-License-Identifier: MIT
 * `regolith report` figures, drawn with PLplot's pngcairo driver.
 *
 * Figure 13 of M14 for one body: oscillation speed against amplitude, log-log, with
 *   the grain-size condition  v = sqrt(d_s a_g)  for each d_s (horizontal, M14 eq. 2),
 *   the amplitude condition   v = sqrt(A a_g)   (slope 1/2, Γ̃ = 1, M14 eq. 3),
 *   the critical speed        v_c(A) = max of the two, per d_s (the BNE needs v above it),
 *   the disruption-level seismic speeds v_s = sqrt(2 η Q*_D) at each impact speed (M14 eq. 7),
 *   the escape speed v_esc = sqrt(2GM/R) and A_max = v_esc²/a_g.
 * Rise-time chart: t = depth / v_rise against depth for each rise speed, M14's cases marked.
 * A fatal PLplot error ends the process through its exit handler with status 1 (run error). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <plplot.h>

#include "pipeline_util.h"
#include "report.h"
#include "scaling.h"

enum { C_BG, C_FG, C_GRID, C_G1, C_G2, C_G3, C_VS1, C_VS2, C_ESC, C_LAW, N_COLOURS };

static void palette(void)
{
    static const int rgb[N_COLOURS][3] = {
        {255, 255, 255}, {0, 0, 0},     {215, 215, 215}, {31, 119, 180}, {44, 160, 44},
        {148, 103, 189}, {255, 127, 14}, {214, 39, 40},  {0, 0, 0},      {140, 86, 75}};
    plscmap0n(16);
    for (int i = 0; i < N_COLOURS; i++)
        plscol0(i, rgb[i][0], rgb[i][1], rgb[i][2]);
}

static int begin(const char *path, const char *geometry)
{
    plsdev("pngcairo");
    plsfnam(path);
    plsetopt("geometry", geometry);
    palette();
    plinit();
    return 0;
}

/* Log-log frame on the left part of the page, legend space on the right. */
static void frame(double x0, double x1, double y0, double y1, const char *xlab, const char *ylab,
                  const char *title)
{
    pladv(0);
    plvpor(0.095, 0.60, 0.15, 0.90);
    plwind(log10(x0), log10(x1), log10(y0), log10(y1));
    plcol0(C_GRID);
    plwidth(0.5);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    plcol0(C_FG);
    plwidth(1.0);
    plschr(0.0, 0.9);
    plbox("bcnstl", 0.0, 0, "bcnstlv", 0.0, 0);
    plschr(0.0, 1.0);
    pllab(xlab, ylab, "");
    plschr(0.0, 0.85);
    plmtex("t", 1.5, 0.0, 0.0, title);
    plschr(0.0, 1.0);
}

static void line2(double xa, double ya, double xb, double yb, int colour, int style,
                  double width)
{
    PLFLT x[2] = {log10(xa), log10(xb)}, y[2] = {log10(ya), log10(yb)};
    plcol0(colour);
    pllsty(style);
    plwidth(width);
    plline(2, x, y);
    pllsty(1);
    plwidth(1.0);
}

#define MAX_LEG 24

struct legend {
    int n;
    PLINT opt[MAX_LEG], colour[MAX_LEG], style[MAX_LEG], tcol[MAX_LEG], symcol[MAX_LEG],
        symnum[MAX_LEG];
    PLFLT width[MAX_LEG], symscale[MAX_LEG];
    char text[MAX_LEG][128];
    const char *textp[MAX_LEG], *sym[MAX_LEG];
};

static void leg_add(struct legend *l, const char *text, int colour, int style, double width,
                    int symbol)
{
    if (l->n == MAX_LEG)
        return;
    int i = l->n++;
    l->opt[i] = symbol ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
    l->colour[i] = colour;
    l->style[i] = style;
    l->width[i] = width;
    l->tcol[i] = C_FG;
    l->symcol[i] = colour;
    l->symscale[i] = 1.0;
    l->symnum[i] = 1;
    l->sym[i] = "#(840)";
    snprintf(l->text[i], sizeof l->text[i], "%s", text);
    l->textp[i] = l->text[i];
}

static void leg_draw(struct legend *l)
{
    PLFLT w, h;
    plschr(0.0, 0.8);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.03, 0.0, 0.07,
             C_BG, C_FG, 1, 0, 0, l->n, l->opt, 0.8, 0.8, 2.2, 0.0, l->tcol,
             l->textp, NULL, NULL, NULL, NULL, l->colour, l->style, l->width, l->symcol,
             l->symscale, l->symnum, l->sym);
    plschr(0.0, 1.0);
}

static double decade_floor(double x)
{
    return pow(10.0, floor(log10(x)));
}

static double decade_ceil(double x)
{
    return pow(10.0, ceil(log10(x)));
}

static const int grain_colour[3] = {C_G1, C_G2, C_G3};

static int fig13(const struct seismic_report *rep, const char *path, struct dem_error *err)
{
    double a_g = rep->gravity;
    double x0 = 0.1, x1 = decade_ceil(10.0 * rep->amplitude_max);
    double vmin = rep->vc_grain[0], vmax = rep->escape_speed;
    for (size_t g = 0; g < rep->n_grains; g++)
        vmin = fmin(vmin, rep->vc_grain[g]);
    for (size_t i = 0; i < rep->n_impacts; i++)
        vmax = fmax(vmax, rep->impacts[i].v_s);
    vmin = fmin(vmin, sqrt(x0 * a_g));
    double y0 = decade_floor(0.5 * vmin), y1 = decade_ceil(2.0 * vmax);

    begin(path, "1100x680");
    char title[256];
    snprintf(title, sizeof title, "%s (M14 Fig. 13): a#dg#u = %.3g cm/s#u2#d", rep->body.name,
             a_g);
    frame(x0, x1, y0, y1, "oscillation amplitude A [cm]", "oscillation speed v [cm/s]", title);

    struct legend leg = {0};
    char text[128];
    /* Amplitude condition sqrt(A a_g): one line for all grain sizes. */
    line2(x0, sqrt(x0 * a_g), x1, sqrt(x1 * a_g), C_FG, 3, 1.2);
    leg_add(&leg, "v = (A a#dg#u)#u1/2#d  (A#gw#u2#d/a#dg#u = 1)", C_FG, 3, 1.2, 0);
    for (size_t g = 0; g < rep->n_grains; g++) {
        int c = grain_colour[g % 3];
        int style = g < 3 ? 1 : 1 + (int)(g / 3);
        double d = rep->grains[g], vc = rep->vc_grain[g];
        /* Grain-size condition alone, dashed across the frame. */
        line2(x0, vc, x1, vc, c, 2, 1.0);
        /* Critical speed max(sqrt(d a_g), sqrt(A a_g)): flat up to A = d_s, then the diagonal. */
        double knee = fmin(fmax(d, x0), x1);
        line2(x0, vc, knee, vc, c, style, 3.0);
        if (knee < x1)
            line2(knee, sqrt(knee * a_g), x1, sqrt(x1 * a_g), c, style, 3.0);
        char dtext[32];
        seismic_format_length(d, dtext, sizeof dtext);
        snprintf(text, sizeof text, "v#dc#u, d#ds#u = %s: %.3g cm/s", dtext, vc);
        leg_add(&leg, text, c, style, 3.0, 0);
    }
    leg_add(&leg, "(d#ds#u a#dg#u)#u1/2#d alone (dashed)", C_G1, 2, 1.0, 0);
    for (size_t i = 0; i < rep->n_impacts; i++) {
        const struct seismic_report_impact *im = &rep->impacts[i];
        int c = i % 2 ? C_VS2 : C_VS1;
        line2(x0, im->v_s, x1, im->v_s, c, 4, 2.5);
        char vt[32];
        seismic_format_speed(im->v_s, vt, sizeof vt);
        snprintf(text, sizeof text, "v#ds#u, Q*#dD#u impact at %g km/s: %s", im->v_imp / 1e5, vt);
        leg_add(&leg, text, c, 4, 2.5, 0);
    }
    line2(x0, rep->escape_speed, x1, rep->escape_speed, C_ESC, 1, 3.5);
    char vt[32], at[32];
    seismic_format_speed(rep->escape_speed, vt, sizeof vt);
    snprintf(text, sizeof text, "v#desc#u = %s", vt);
    leg_add(&leg, text, C_ESC, 1, 3.5, 0);
    /* A_max: where the amplitude condition meets escape. */
    line2(rep->amplitude_max, y0, rep->amplitude_max, rep->escape_speed, C_ESC, 3, 1.2);
    seismic_format_length(rep->amplitude_max, at, sizeof at);
    snprintf(text, sizeof text, "A#dmax#u = v#desc#u#u2#d/a#dg#u = %s", at);
    leg_add(&leg, text, C_ESC, 3, 1.2, 0);
    leg_draw(&leg);

    plcol0(C_FG);
    plschr(0.0, 0.75);
    char note[384];
    snprintf(note, sizeof note,
             "Q*#dD#u set %s (%s%s%s), #gy = %g",
             rep->set.name, rep->set_status, rep->set.stands_in_for[0] ? "; stand-in for " : "",
             rep->set.stands_in_for, rep->eta);
    plmtex("b", 6.2, 0.0, 0.0, note);
    plschr(0.0, 1.0);
    plend();
    return 0;
}

static int figrise(const struct seismic_report *rep, const char *path, struct dem_error *err)
{
    double d0, d1;
    seismic_report_depth_range(rep, &d0, &d1);
    double speeds[SEISMIC_MAX_RISE];
    const char *labels[SEISMIC_MAX_RISE];
    size_t n = seismic_report_rise_speeds(rep, speeds, labels, SEISMIC_MAX_RISE);
    const double h = 3600.0;
    double t0 = INFINITY, t1 = 0;
    for (size_t k = 0; k < n; k++) {
        t0 = fmin(t0, d0 / speeds[k] / h);
        t1 = fmax(t1, d1 / speeds[k] / h);
    }
    if (n == 0) {
        t0 = 1e-3;
        t1 = 1e3;
    }
    t0 = decade_floor(t0);
    t1 = decade_ceil(t1);

    begin(path, "1100x620");
    char title[256];
    snprintf(title, sizeof title, "%s: rise time t = depth / v#drise#u", rep->body.name);
    frame(d0 / 100.0, d1 / 100.0, t0, t1, "depth of the intruder [m]", "rise time [h]", title);
    struct legend leg = {0};
    static const int colours[] = {C_G1, C_G2, C_G3, C_VS1, C_VS2, C_LAW};
    for (size_t k = 0; k < n; k++) {
        int c = colours[k % 6];
        line2(d0 / 100.0, d0 / speeds[k] / h, d1 / 100.0, d1 / speeds[k] / h, c, 1 + (int)(k / 6),
              2.5);
        char vt[32], text[128];
        seismic_format_speed(speeds[k], vt, sizeof vt);
        snprintf(text, sizeof text, "v#drise#u = %s%s", vt,
                 !strncmp(labels[k], "M14", 3)         ? " (M14)"
                 : !strncmp(labels[k], "reference", 9) ? " (reference)"
                                                        : " (model)");
        leg_add(&leg, text, c, 1 + (int)(k / 6), 2.5, 0);
    }
    /* M14's estimates as points. */
    int any_m14 = 0;
    for (size_t i = 0; i < rep->n_rise; i++)
        if (rep->rise[i].quoted > 0) {
            PLFLT x = log10(rep->rise[i].depth / 100.0), y = log10(rep->rise[i].quoted / h);
            plcol0(C_ESC);
            plschr(0.0, 1.4);
            plstring(1, &x, &y, "#(840)");
            plschr(0.0, 1.0);
            any_m14 = 1;
        }
    if (any_m14)
        leg_add(&leg, "M14 quoted estimates", C_ESC, 1, 1.0, 1);
    if (leg.n)
        leg_draw(&leg);
    plend();
    return 0;
}

/* PLplot asks on stdin for a device it cannot find; check that pngcairo is there first. */
static int have_pngcairo(void)
{
    enum { CAP = 128 };
    PLCHAR_VECTOR menu[CAP], names[CAP];
    PLCHAR_VECTOR *pm = menu, *pn = names;
    int n = CAP;
    plgFileDevs(&pm, &pn, &n);
    for (int i = 0; i < n; i++)
        if (names[i] && !strcmp(names[i], "pngcairo"))
            return 1;
    return 0;
}

static void check_driver(void *have) { *(int *)have = have_pngcairo(); }

/* One figure under the scaling library's PLplot guard (its one error handler): a fatal
 * PLplot error or a plabort message becomes err's message, "PATH: PLplot: ...". */
struct figure_job {
    int (*fig)(const struct seismic_report *, const char *, struct dem_error *);
    const struct seismic_report *rep;
    const char *path;
    struct dem_error *err;
    int rc;
};

static void figure_run(void *c)
{
    struct figure_job *j = c;
    j->rc = j->fig(j->rep, j->path, j->err);
}

static int guarded(int (*fig)(const struct seismic_report *, const char *, struct dem_error *),
                   const struct seismic_report *rep, const char *path, struct dem_error *err)
{
    struct figure_job j = {fig, rep, path, err, 1};
    struct dem_error msg = {0};
    int stopped = scaling_plot_guard(figure_run, &j, &msg);
    if (stopped || msg.message[0]) {
        dem_error_set(err, DEM_ERR_IO, "%s: PLplot: %s", path,
                      msg.message[0] ? msg.message : "failed");
        return 1;
    }
    return j.rc;
}

int report_write_figures(const struct seismic_report *rep, const char *dir, struct dem_error *err)
{
    char path[PIPELINE_PATH];
    struct dem_error msg = {0};
    int have = 0;
    if (scaling_plot_guard(check_driver, &have, &msg)) { /* no drivers at all */
        dem_error_set(err, DEM_ERR_IO, "plotting failed: %s", msg.message);
        return 1;
    }
    if (!have) {
        dem_error_set(err, DEM_ERR_IO,
                      "PLplot's pngcairo driver is not installed (Debian package "
                      "plplot-driver-cairo; .ci/install-deps installs it)");
        return 1;
    }
    const char *name[2] = {REPORT_FIG13, REPORT_FIGRISE};
    int (*fig[2])(const struct seismic_report *, const char *, struct dem_error *) = {fig13,
                                                                                      figrise};
    for (int i = 0; i < 2; i++) {
        if (dem_format(path, sizeof path, "%s/%s", dir, name[i])) {
            dem_error_set(err, DEM_ERR_INVALID, "%s: the folder's name is too long", dir);
            return 1;
        }
        if (guarded(fig[i], rep, path, err))
            return 1;
    }
    return 0;
}
