/* SPDX-License-Identifier: MIT
 * scaling's private helpers: filling a struct dem_error, checking arrays, and the bridge
 * from GSL's error codes to ours. Not installed; only the .c files of scaling/ include it. */
#ifndef REGOLITH_SCALING_INTERNAL_H
#define REGOLITH_SCALING_INTERNAL_H

#include "scaling.h"

/* scaling's spelling of dem_error_set (dem_error.h): status and a printf-style detail in *err
 * (if err is not NULL); returns status, so a caller writes
 * `return scaling_fail_(err, SCALING_ERR_INVALID, "n = %zu", n);`. */
#define scaling_fail_(err, status, ...)                                                            \
    ((enum scaling_status)dem_error_set((err), (int)(status), __VA_ARGS__))

/* Mark *err (if not NULL) as a success; returns SCALING_OK. */
#define scaling_ok_(err) (dem_error_clear(err), SCALING_OK)

/* Switch GSL's abort-on-error handler off (idempotent, process-wide). */
void scaling_gsl_quiet_(void);

/* Translate a non-zero GSL status into SCALING_ERR_GSL (or _NOMEM) with GSL's own text. */
enum scaling_status scaling_from_gsl_(struct dem_error *err, int gsl_status, const char *what);

/* Validate a series (see struct scaling_series in scaling.h). */
enum scaling_status scaling_series_check_(const struct scaling_series *s, struct dem_error *err);

/* Validate rise options (ranges in scaling.h; rise.c). */
enum scaling_status scaling_rise_options_check_(const struct scaling_rise_options *o,
                                                struct dem_error *err);

/* A forward-only stroboscopic reader of a checked series (series.c; it knows nothing of the rise
 * options: rise.c passes their phase, gap and first cycle). */
struct scaling_strobe_ {
    const struct scaling_series *s;
    double phase_frac; /* φ/2π */
    double max_gap;    /* [cycles] */
    size_t j;          /* current bracket [cycle[j], cycle[j+1]] */
    long k_lo, k_hi;   /* sampled cycles */
};

/* Set up the reader over cycles k_lo..k_hi of s, already checked (scaling_series_check_), at
 * sample_phase [rad, in [0, 2pi)] with max_gap > 0 [cycles], from first_cycle >= 1 on. */
enum scaling_status scaling_strobe_init_(struct scaling_strobe_ *st, const struct scaling_series *s,
                                         double sample_phase, double max_gap, long first_cycle,
                                         struct dem_error *err);

/* z_l and z̄_s at c_k = k + φ/2π; k must not decrease between calls. */
enum scaling_status scaling_strobe_at_(struct scaling_strobe_ *st, long k, double *zl, double *zs,
                                       struct dem_error *err);

/* plot.c's guard (path and driver checks, PLplot's exit caught), frame and legend, for the
 * other plotting files (convection_plot.c). Colours: 1..12 the curve palette, 13 black, 14 a
 * translucent orange band, 15 the grid grey. PLplot builds only. */
#define SCALING_PLOT_FG_ 13
#define SCALING_PLOT_BAND_ 14
enum scaling_status scaling_plot_run_(const char *path, int width, int height,
                                      void (*draw)(const void *ctx), const void *ctx,
                                      struct dem_error *err);
void scaling_plot_frame_(double x0, double x1, double y0, double y1, const char *xopt,
                         const char *yopt, const char *xlabel, const char *ylabel,
                         const char *title);
void scaling_plot_legend_(int row, int colour, int style, int with_symbol, const char *text);

#endif
