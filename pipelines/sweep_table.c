/* SPDX-License-Identifier: MIT
 * Reading back the sweep's table (DIR/summary.h5 /runs, written by sw_collect in
 * sweep_collect.c): what `regolith scaling` fits, so that the runs' numbers have one path from
 * the run files to the laws (issue 12). Doubles are read as written, so a rise rebuilt here is
 * the measure's own, bit for bit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "sweep_dir.h"

static const char *const table_cols[SW_T_N] = {
    SW_COL_RISE_TIME, SW_COL_RISE_SPEED, SW_COL_VERDICT, SW_COL_SAMPLED_RISE,
    SW_COL_FIRST_CROSSING, SW_COL_FALLBACKS, SW_COL_FIRST_SAMPLED, SW_COL_LAST_SAMPLED,
    SW_COL_MAX_RATIO, SW_COL_FINAL_RATIO, SW_COL_PENDING_FROM};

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

/* A cycle column: NaN is -1 ("none"). */
static long cycle_of(double v) { return isnan(v) ? -1 : (long)v; }

int sw_table_rise(const struct sw_table *t, size_t i, const struct scaling_rise_options *o,
                  struct scaling_rise *r)
{
    memset(r, 0, sizeof *r);
    r->first_crossing = r->rise_cycle = r->final_cycle = r->pending_from = -1;
    double v = t->col[SW_T_VERDICT][i];
    if (isnan(v))
        return 0;
    r->verdict = (enum scaling_verdict)v;
    r->sample_phase = o->sample_phase;
    r->n_persist = o->n_persist;
    r->rise_cycle = cycle_of(t->col[SW_T_SAMPLED_RISE][i]);
    r->first_crossing = cycle_of(t->col[SW_T_FIRST_CROSSING][i]);
    r->n_fallbacks = (size_t)t->col[SW_T_FALLBACKS][i];
    r->first_sampled = cycle_of(t->col[SW_T_FIRST_SAMPLED][i]);
    r->last_sampled = cycle_of(t->col[SW_T_LAST_SAMPLED][i]);
    r->max_ratio = t->col[SW_T_MAX_RATIO][i];
    r->pending_from = cycle_of(t->col[SW_T_PENDING_FROM][i]);
    double fr = t->col[SW_T_FINAL_RATIO][i];
    if (!isnan(fr)) {
        r->has_final = 1;
        r->final_ratio = fr;
        r->final_cycle = o->final_cycle;
    }
    if (r->verdict == SCALING_VERDICT_YES) {
        r->rise_time = t->col[SW_T_RISE_TIME][i];
        r->rise_speed = t->col[SW_T_RISE_SPEED][i];
    }
    scaling_rise_describe(r);
    return 1;
}
