/* SPDX-License-Identifier: MIT
 * A shaking run's checkpoints (run.c says when): the world state with contact history and RNG
 * (world_state.c), the time series so far, the spool length, the run's counters and surfacing
 * tests, the stop rule and the /bed record, written to a temporary file that is flushed (fsync)
 * and renamed over the previous one, which is kept as ".prev"; and the run record read back on
 * resume (dem_run_load_record). The series rows are step, time and the observables in
 * dem_observables' order. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"
#include "run_internal.h"

static int fsync_path(const char *path)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

static void fsync_dir_of(const char *path)
{
    char dir[DEM_PATH_EXT_LEN];
    h5io_dir_of(path, dir, sizeof dir);
    fsync_path(dir);
}

/* "series" [n][N_OBS_FIELDS], and with the local surfacing rule "local_surface" [n]
 * (local_surface_z; absent otherwise, so the checkpoints of every other run are unchanged) */
static int write_series(hid_t g, const struct dem_observation *obs, size_t n, int local)
{
    double *buf = malloc((n ? n : 1) * N_OBS_FIELDS * sizeof *buf);
    if (!buf)
        return -1;
    for (size_t i = 0; i < n; i++) {
        double *row = buf + i * N_OBS_FIELDS;
        row[0] = (double)obs[i].step;
        row[1] = obs[i].time;
        for (size_t j = 0; j < DEM_N_OBSERVABLES; j++)
            row[2 + j] = dem_observable_value(&dem_observables[j], &obs[i]);
    }
    hsize_t dims[2] = {n, N_OBS_FIELDS};
    int rc = h5io_write(g, "series", H5T_NATIVE_DOUBLE, 2, dims, buf, 1);
    if (!rc && local) {
        for (size_t i = 0; i < n; i++)
            buf[i] = obs[i].local_surface_z;
        hsize_t d1 = n;
        rc = h5io_write(g, "local_surface", H5T_NATIVE_DOUBLE, 1, &d1, buf, 1);
    }
    free(buf);
    return rc;
}

static int read_series(hid_t g, struct dem_run *r, size_t n, int local)
{
    double *buf = malloc((n ? n : 1) * N_OBS_FIELDS * sizeof *buf);
    r->obs = malloc((n ? n : 1) * sizeof *r->obs);
    if (!buf || !r->obs || h5io_read(g, "series", H5T_NATIVE_DOUBLE, n * N_OBS_FIELDS, buf)) {
        free(buf);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        const double *b = buf + i * N_OBS_FIELDS;
        struct dem_observation *o = &r->obs[i];
        o->step = (uint64_t)b[0];
        o->time = b[1];
        for (size_t j = 0; j < DEM_N_OBSERVABLES; j++)
            memcpy((char *)o + dem_observables[j].offset, &b[2 + j], sizeof(double));
        o->local_surface_z = NAN;
    }
    if (local) {
        if (h5io_read(g, "local_surface", H5T_NATIVE_DOUBLE, n, buf)) {
            free(buf);
            return -1;
        }
        for (size_t i = 0; i < n; i++)
            r->obs[i].local_surface_z = buf[i];
    }
    r->n_obs = r->cap_obs = n;
    free(buf);
    return 0;
}

/* The bed record in a checkpoint's run group (absent: the run did not start from a bed file,
 * or the checkpoint is older than the record). */
static int write_bed_record(hid_t gr, const struct dem_run *r)
{
    if (!r->have_bed)
        return 0;
    return h5io_attr_string(gr, "bed_file", r->bed.file) ||
           h5io_attr_string(gr, "bed_material", r->bed.material) ||
           h5io_attr(gr, "bed_seed", H5T_NATIVE_UINT64, &r->bed.seed) ||
           h5io_attr_string(gr, "bed_hash", r->bed.hash);
}

static void read_bed_record(hid_t gr, struct dem_run *r)
{
    struct dem_bed_record *b = &r->bed;
    r->have_bed = !h5io_read_attr_string(gr, "bed_file", b->file, sizeof b->file) &&
                  !h5io_read_attr_string(gr, "bed_material", b->material, sizeof b->material) &&
                  !h5io_read_attr(gr, "bed_seed", H5T_NATIVE_UINT64, &b->seed) &&
                  !h5io_read_attr_string(gr, "bed_hash", b->hash, sizeof b->hash);
}

enum dem_status dem_run_checkpoint(struct dem_run *r)
{
    dem_error_clear(r->err);
    return dem_run_checkpoint_into(r, r->err);
}

enum dem_status dem_run_checkpoint_into(struct dem_run *r, struct dem_error *err)
{
    h5io_quiet();
    char tmp[DEM_PATH_EXT_LEN + 8], prev[DEM_PATH_EXT_LEN + 8], e[200];
    if (dem_format(tmp, sizeof tmp, "%s.tmp", r->checkpoint) ||
        dem_format(prev, sizeof prev, "%s.prev", r->checkpoint))
        return dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", r->checkpoint);
    /* assembled in memory and written whole (h5io_mem_commit): a full disk fails the write
     * cleanly and leaves the previous checkpoint as it was */
    hid_t f = h5io_mem_create();
    if (f < 0) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot create the checkpoint: %s", tmp,
                             h5io_last_error(e));
    }
    size_t tl = dem_scene_format(&r->scene, NULL, 0);
    char *text = malloc(tl);
    if (!text) {
        H5Fclose(f);
        return dem_error_set(err, DEM_ERR_NOMEM, "checkpoint: out of memory");
    }
    dem_scene_format(&r->scene, text, tl);
    double wall = r->wall_before + dem_monotonic_seconds() - r->wall_start;
    uint64_t nobs = r->n_obs;
    /* the surfacing tests as checkpoints before the rise detector had them (next test [s],
     * streak, its first cycle, rise cycle): for the record only, since a resumed run rebuilds
     * its detector from the series (dem_run_load_record) */
    double tests[DEM_N_TEST_PHASES * 4];
    for (int j = 0; j < DEM_N_TEST_PHASES; j++) {
        tests[4 * j] = r->rise.next[j] * r->d.period;
        tests[4 * j + 1] = j == 0 ? (double)r->rise.streak : 0;
        tests[4 * j + 2] = j == 0 ? r->rise.streak_start : NAN;
        tests[4 * j + 3] = r->rise.r.rise_cycle_phase[j];
    }
    hid_t gs = h5io_group(f, "state"), gr = h5io_group(f, "run");
    enum dem_status st = gs >= 0 ? dem_world_save_state(r->w, gs, err) : DEM_ERR_IO;
    int bad = st != DEM_OK || gr < 0 || h5io_write_string(f, "scene", text) ||
              h5io_attr_string(f, "kind", "regolith checkpoint") || h5io_provenance(f) ||
              h5io_attr_string(f, "program_version", REGOLITH_VERSION) ||
              h5io_attr_string(f, "output", r->output) ||
              h5io_attr(f, "a_g", H5T_NATIVE_DOUBLE, &r->d.a_g) ||
              write_series(gr, r->obs, r->n_obs,
                           r->scene.stop.surface_rule == DEM_SURFACE_LOCAL) ||
              h5io_attr(gr, "n_obs", H5T_NATIVE_UINT64, &nobs) ||
              h5io_attr(gr, "n_snap", H5T_NATIVE_UINT64, &r->n_snap) ||
              h5io_attr(gr, "next_snap_cycle", H5T_NATIVE_DOUBLE, &r->next_snap_cycle) ||
              h5io_attr(gr, "step0", H5T_NATIVE_UINT64, &r->step0) ||
              h5io_attr(gr, "planned", H5T_NATIVE_UINT64, &r->planned) ||
              /* the stop rule the run was started with (--steps N), restored on resume */
              h5io_attr(gr, "stop_steps", H5T_NATIVE_UINT64, &r->o.steps) ||
              h5io_attr(gr, "wall_seconds", H5T_NATIVE_DOUBLE, &wall) ||
              h5io_attr(gr, "bed_depth", H5T_NATIVE_DOUBLE, &r->bed_depth) ||
              h5io_attr(gr, "bed_surface", H5T_NATIVE_DOUBLE, &r->bed_surface) ||
              h5io_attr_array(gr, "tests", H5T_NATIVE_DOUBLE, DEM_N_TEST_PHASES * 4, tests) ||
              write_bed_record(gr, r);
    free(text);
    /* written last: a checkpoint without it is incomplete */
    int one = 1;
    if (!bad && h5io_attr(f, "complete", H5T_NATIVE_INT, &one))
        bad = 1;
    if (gs >= 0)
        H5Gclose(gs);
    if (gr >= 0)
        H5Gclose(gr);
    if (bad) {
        if (st == DEM_OK)
            dem_error_set(err, DEM_ERR_IO, "%s: writing the checkpoint failed: %s", tmp,
                          h5io_last_error(e));
        H5Fclose(f);
        return st ? st : DEM_ERR_IO;
    }
    if (h5io_mem_commit(f, tmp, err))
        return dem_error_prefix(err, "checkpoint: ");
    /* the previous checkpoint becomes .prev by a hard link, so that a checkpoint is at its
     * name at every moment (the rename below replaces it atomically); where the file system
     * has no hard links, by a rename */
    if (access(r->checkpoint, F_OK) == 0) {
        remove(prev);
        if (link(r->checkpoint, prev) && rename(r->checkpoint, prev)) {
            dem_error_set(err, DEM_ERR_IO, "%s: cannot keep the previous checkpoint: %s", prev,
                          strerror(errno));
            remove(tmp);
            return DEM_ERR_IO;
        }
    }
    if (rename(tmp, r->checkpoint)) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot rename the checkpoint into place: %s",
                             r->checkpoint, strerror(errno));
    }
    fsync_dir_of(r->checkpoint);
    r->last_ckpt_wall = dem_monotonic_seconds();
    r->last_ckpt_step = dem_world_step_count(r->w);
    r->have_ckpt = 1;
    r->ckpt_cycle = cycle_of(r, shake_time(r));
    return DEM_OK;
}

int dem_run_load_record(struct dem_run *r, int64_t group, uint64_t *planned,
                        uint64_t *stop_steps)
{
    hid_t gr = group;
    uint64_t nobs = 0;
    double tests[DEM_N_TEST_PHASES * 4];
    *planned = *stop_steps = 0;
    if (h5io_read_attr(gr, "n_obs", H5T_NATIVE_UINT64, &nobs) ||
        h5io_read_attr(gr, "n_snap", H5T_NATIVE_UINT64, &r->n_snap) ||
        h5io_read_attr(gr, "next_snap_cycle", H5T_NATIVE_DOUBLE, &r->next_snap_cycle) ||
        h5io_read_attr(gr, "step0", H5T_NATIVE_UINT64, &r->step0) ||
        h5io_read_attr(gr, "planned", H5T_NATIVE_UINT64, planned) ||
        h5io_read_attr(gr, "wall_seconds", H5T_NATIVE_DOUBLE, &r->wall_before) ||
        h5io_read_attr(gr, "bed_depth", H5T_NATIVE_DOUBLE, &r->bed_depth) ||
        h5io_read_attr(gr, "bed_surface", H5T_NATIVE_DOUBLE, &r->bed_surface) ||
        h5io_read_attr_n(gr, "tests", H5T_NATIVE_DOUBLE, 4 * DEM_N_TEST_PHASES, tests) ||
        read_series(gr, r, (size_t)nobs, r->scene.stop.surface_rule == DEM_SURFACE_LOCAL))
        return -1;
    /* the rise detector fed the series again: the state it had, by construction (and the
     * same from a checkpoint of an older version, whose tests followed another rule) */
    struct dem_rise_config c;
    dem_rise_config_of_scene(&r->scene, &c);
    dem_rise_init(&r->rise, &c);
    for (size_t i = 0; i < r->n_obs; i++) {
        struct dem_rise_sample x = dem_rise_sample_of(&r->obs[i]);
        dem_rise_feed(&r->rise, &x);
    }
    read_bed_record(gr, r);
    /* the stop rule the run was started with: --steps N (absent in older checkpoints) */
    if (h5io_read_attr(gr, "stop_steps", H5T_NATIVE_UINT64, stop_steps))
        *stop_steps = 0;
    return 0;
}
