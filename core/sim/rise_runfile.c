/* SPDX-License-Identifier: MIT
 * A run file's rise: the detector (rise.c) fed the file's /observables in order, configured by
 * the file's own scene, as the run fed it online (run.c), so the two agree by construction. */
#include <math.h>
#include <stdlib.h>

#include "sim_internal.h"
#include "dem_rise.h"
#include "dem_runfile.h"

/* The observables the detector reads, in dem_rise_sample's order after time. */
enum { S_CYCLE, S_ZL, S_ZS, S_HLOC, N_SERIES };
static const char *const series_name[N_SERIES] = {"cycle", "intruder_z", "median_small_z",
                                                  "local_surface_z"};

static void free_series(struct dem_runfile_series *s)
{
    for (int i = 0; i < N_SERIES; i++)
        dem_runfile_series_free(&s[i]);
}

/* The file's scene into *sc; DEM_ERR_FORMAT without one. */
static enum dem_status file_scene(struct dem_runfile *f, const char *path, struct dem_scene *sc,
                                  struct dem_error *err)
{
    char *text = dem_runfile_scene_text(f);
    if (!text)
        return dem_error_set(err, DEM_ERR_FORMAT, "%s: no /parameters/scene_ini", path);
    enum dem_status st = dem_scene_load_string(sc, text, path, err);
    free(text);
    return st ? dem_error_set(err, DEM_ERR_FORMAT, "%s: its scene does not load: %s", path,
                              dem_error_message(err))
              : DEM_OK;
}

enum dem_status dem_rise_of_runfile(struct dem_runfile *f, const char *path,
                                    struct dem_rise_result *out, double *z_l_mean_last_half,
                                    struct dem_error *err)
{
    struct dem_scene sc;
    enum dem_status st = file_scene(f, path, &sc, err);
    if (st)
        return st;
    struct dem_rise_config c;
    dem_rise_config_of_scene(&sc, &c);
    struct dem_runfile_series s[N_SERIES] = {{0}};
    int n_read = c.local ? N_SERIES : S_HLOC;
    for (int i = 0; i < n_read; i++) {
        if (dem_runfile_observable(f, series_name[i], &s[i]) || s[i].n != s[0].n) {
            free_series(s);
            return dem_error_set(err, DEM_ERR_FORMAT,
                                 "%s: /observables/%s is missing or not one value per "
                                 "observation",
                                 path, series_name[i]);
        }
    }
    struct dem_rise d;
    dem_rise_init(&d, &c);
    for (size_t i = 0; i < s[0].n; i++) {
        struct dem_rise_sample x = {.time = s[S_CYCLE].time[i], .cycle = s[S_CYCLE].value[i],
                                    .intruder_z = s[S_ZL].value[i],
                                    .median_small_z = s[S_ZS].value[i],
                                    .local_surface_z = c.local ? s[S_HLOC].value[i] : NAN};
        dem_rise_feed(&d, &x);
    }
    dem_rise_get(&d, out);
    *z_l_mean_last_half = dem_rise_mean_last_half(s[S_CYCLE].time, s[S_ZL].value, s[0].n);
    free_series(s);
    return DEM_OK;
}
