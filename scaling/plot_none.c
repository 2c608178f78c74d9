/* SPDX-License-Identifier: MIT
 * The plotting entry points of a build without PLplot (plplot_dep not found): each refuses with
 * SCALING_ERR_UNSUPPORTED so a caller can report it, and scaling_plot_available() says 0. */
#include "scaling_internal.h"

int scaling_plot_available(void)
{
    return 0;
}

enum scaling_status scaling_plot_heights(const char *path, int width, int height,
                                         const struct scaling_plot_curve *curves, size_t n_curves,
                                         struct dem_error *err)
{
    return scaling_fail_(err, SCALING_ERR_UNSUPPORTED, "%s: built without PLplot", path);
}

enum scaling_status scaling_plot_speed_gravity(const char *path, int width, int height,
                                               const double *a_g, const double *speed,
                                               const double *sigma, size_t n,
                                               const struct scaling_power_law *law,
                                               struct dem_error *err)
{
    return scaling_fail_(err, SCALING_ERR_UNSUPPORTED, "%s: built without PLplot", path);
}

enum scaling_status scaling_plot_speed_vosc(const char *path, int width, int height,
                                            const double *v_osc, const double *speed,
                                            const double *sigma, size_t n,
                                            const struct scaling_crossing *crossing,
                                            struct dem_error *err)
{
    return scaling_fail_(err, SCALING_ERR_UNSUPPORTED, "%s: built without PLplot", path);
}

int scaling_plot_guard(void (*draw)(void *ctx), void *ctx, struct dem_error *err)
{
    dem_error_set(err, SCALING_ERR_UNSUPPORTED, "built without PLplot");
    return -1;
}

enum scaling_status scaling_plot_convection(const char *path, int width, int height,
                                            const struct scaling_convection *convection,
                                            const double *cycle, const double *mixing, size_t n,
                                            const char *title, struct dem_error *err)
{
    return scaling_fail_(err, SCALING_ERR_UNSUPPORTED, "%s: built without PLplot", path);
}

enum scaling_status scaling_plot_critical_speed(const char *path, int width, int height,
                                                const struct scaling_plot_bed *beds, size_t n_beds,
                                                const struct scaling_plot_series *series,
                                                size_t n_series, struct dem_error *err)
{
    return scaling_fail_(err, SCALING_ERR_UNSUPPORTED, "%s: built without PLplot", path);
}
