/* SPDX-License-Identifier: MIT
 * Reading back the sweep's table (DIR/summary.h5 /runs, written by sw_collect in
 * sweep_collect.c): what `regolith scaling` fits, so that the runs' numbers have one path from
 * the run files to the laws (issue 12). Doubles are read as written, and a rise is rebuilt
 * with collect's own sp_rise_of_detector, so it is collect's, bit for bit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "sweep_dir.h"

static const char *const table_cols[SW_T_N] = {
    SW_COL_SURFACED,  SW_COL_RISE_CYCLE, SW_COL_RISE_TIME,   SW_COL_RISE_SPEED,
    SW_COL_THRESHOLD, SW_COL_MAX_RATIO,  SW_COL_FINAL_RATIO, SW_COL_CYCLES_RUN};

/* A 1-D dataset of n elements read as type t into buf; 0 ok. */
static int read_column(hid_t g, const char *name, hid_t t, size_t n, void *buf)
{
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hid_t sp = H5Dget_space(d);
    int bad = H5Sget_simple_extent_ndims(sp) != 1 ||
              H5Sget_simple_extent_npoints(sp) != (hssize_t)n ||
              (n && H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0);
    H5Sclose(sp);
    H5Dclose(d);
    return bad ? -1 : 0;
}

int sw_table_read(const char *dir, struct sw_table *t, struct dem_error *err)
{
    memset(t, 0, sizeof *t);
    char path[SP_PATH + 32];
    snprintf(path, sizeof path, "%s/summary.h5", dir);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        dem_error_set(err, DEM_ERR_IO,
                      "%s: cannot open the sweep's table (run `regolith sweep collect %s`)", path,
                      dir);
        return -1;
    }
    hid_t g = H5Gopen2(f, "runs", H5P_DEFAULT);
    hid_t d = g < 0 ? -1 : H5Dopen2(g, "run_id", H5P_DEFAULT);
    hssize_t n = -1;
    if (d >= 0) {
        hid_t sp = H5Dget_space(d);
        n = H5Sget_simple_extent_npoints(sp);
        H5Sclose(sp);
        H5Dclose(d);
    }
    int bad = n < 0;
    const char *what = "run_id";
    if (!bad) {
        t->n = (size_t)n;
        t->id = calloc(t->n ? t->n : 1, sizeof *t->id);
        hid_t st = H5Tcopy(H5T_C_S1);
        H5Tset_size(st, SW_ID);
        bad = !t->id || read_column(g, "run_id", st, t->n, t->id);
        H5Tclose(st);
        for (int c = 0; c < SW_T_N && !bad; c++) {
            what = table_cols[c];
            t->col[c] = malloc((t->n ? t->n : 1) * sizeof(double));
            bad = !t->col[c] || read_column(g, table_cols[c], H5T_NATIVE_DOUBLE, t->n, t->col[c]);
        }
    }
    if (g >= 0)
        H5Gclose(g);
    H5Fclose(f);
    if (bad) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s: /runs/%s is missing or not one value per run (an older table? run "
                      "`regolith sweep collect %s`)",
                      path, what, dir);
        sw_table_free(t);
        return -1;
    }
    for (size_t i = 0; i < t->n; i++)
        t->id[i][SW_ID - 1] = '\0';
    return 0;
}

void sw_table_free(struct sw_table *t)
{
    free(t->id);
    for (int c = 0; c < SW_T_N; c++)
        free(t->col[c]);
    memset(t, 0, sizeof *t);
}

long sw_table_find(const struct sw_table *t, const char *id, size_t hint)
{
    if (hint < t->n && !strcmp(t->id[hint], id))
        return (long)hint;
    for (size_t i = 0; i < t->n; i++)
        if (!strcmp(t->id[i], id))
            return (long)i;
    return -1;
}

int sw_table_rise(const struct sw_table *t, size_t i, const struct scaling_rise_options *o,
                  struct scaling_rise *r)
{
    memset(r, 0, sizeof *r);
    r->rise_cycle = -1;
    r->final_cycle = r->pending_from = -1;
    if (isnan(t->col[SW_T_SURFACED][i]))
        return 0;
    struct dem_rise_result d = {.rise_cycle = NAN};
    if (t->col[SW_T_SURFACED][i] == 1) {
        d.rise_cycle = t->col[SW_T_RISE_CYCLE][i];
        d.rise_time = t->col[SW_T_RISE_TIME][i];
        d.rise_speed = t->col[SW_T_RISE_SPEED][i];
        d.threshold_at_rise = t->col[SW_T_THRESHOLD][i];
    }
    d.max_ratio = t->col[SW_T_MAX_RATIO][i];
    d.final_ratio = t->col[SW_T_FINAL_RATIO][i];
    sp_rise_of_detector(&d, t->col[SW_T_CYCLES_RUN][i], o, r);
    return 1;
}
