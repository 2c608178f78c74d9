/* SPDX-License-Identifier: MIT
 * A run whose files cannot be written (issue 11, item 1: a full disk crashed with SIGSEGV in
 * H5F__close_cb at exit, a half-flushed HDF5 file left open). Here the file-size limit
 * (RLIMIT_FSIZE, SIGXFSZ ignored so writes fail with EFBIG: no root and no mount needed) stands
 * in for the full disk:
 *  - a run file that does not fit: DEM_ERR_IO with a message naming the file and the size it
 *    needs, no HDF5 object left open (H5Fget_obj_count), no partial file, and the finished run
 *    kept in its checkpoint, which, once the limit is lifted, resumes into the same series;
 *  - neither the checkpoint nor the run file fits: an error as clean, nothing left open;
 *  - a bed file that does not fit: the same.
 * The tiny bed of tests/pipelines/tiny.ini, 20 000 steps. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include <hdf5.h>

#include "dem.h"
#include "test.h"

static const char *scene_text = "[scene]\nname = tiny\nseed = 7\n"
                                "[container]\nkind = cylinder\nradius = 3\n"
                                "[particles]\ncount = 150\n"
                                "[intruder]\ncount = 1\ndiameter = 2\n"
                                "[pour]\nz_min = 5\nz_max = 30\n"
                                "[numerics]\nv_max = 100\n"
                                "[output]\nsnapshot_every = 2\ncheckpoint_minutes = 0\n";

static void limit_file_size(rlim_t bytes)
{
    struct rlimit rl;
    getrlimit(RLIMIT_FSIZE, &rl);
    rl.rlim_cur = bytes < rl.rlim_max ? bytes : rl.rlim_max;
    setrlimit(RLIMIT_FSIZE, &rl);
}

static void unlimit(void)
{
    struct rlimit rl;
    getrlimit(RLIMIT_FSIZE, &rl);
    rl.rlim_cur = rl.rlim_max;
    setrlimit(RLIMIT_FSIZE, &rl);
}

static int exists(const char *p)
{
    return access(p, F_OK) == 0;
}

static long open_objects(void)
{
    return (long)H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
}

int main(void)
{
    signal(SIGXFSZ, SIG_IGN);
    struct rlimit rl;
    getrlimit(RLIMIT_FSIZE, &rl);
    if (rl.rlim_max != RLIM_INFINITY && rl.rlim_max < (rlim_t)1 << 22) {
        printf("the hard file-size limit is already small: skipped\n");
        return 77;
    }
    char dir[] = "/tmp/regolith-diskfull-XXXXXX";
    if (!mkdtemp(dir))
        return 1;
    char out[256], ckpt[300], tmp[300], bed[300];
    snprintf(out, sizeof out, "%s/run.h5", dir);
    snprintf(ckpt, sizeof ckpt, "%s.ckpt", out);
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    snprintf(bed, sizeof bed, "%s/bed.h5", dir);
    struct dem_scene s;
    struct dem_error err = {0};
    CHECK(dem_scene_load_string(&s, scene_text, "tiny", &err) == DEM_OK);
    double a_g = dem_scene_gravity_magnitude(&s);
    struct dem_scene_derived dg;
    CHECK(dem_scene_derive(&s, a_g, &dg, NULL) == DEM_OK);
    struct dem_world *w = NULL;
    CHECK(dem_pour(&s, &dg, s.seed, NULL, NULL, &w, &err) == DEM_OK);
    if (!w)
        return test_exit();

    /* a bed file that does not fit */
    limit_file_size(20000);
    enum dem_status st = dem_bed_write(bed, w, &s, &dg, s.seed, &err);
    unlimit();
    printf("bed over the limit: %s\n", err.message);
    CHECK(st == DEM_ERR_IO);
    CHECK(strstr(err.message, "file size limit exceeded") && strstr(err.message, "needs ~"));
    CHECK(open_objects() == 0);
    CHECK(!exists(bed));
    char bedtmp[320];
    snprintf(bedtmp, sizeof bedtmp, "%s.tmp", bed);
    CHECK(!exists(bedtmp));
    CHECK(dem_bed_write(bed, w, &s, &dg, s.seed, &err) == DEM_OK);

    /* the reference: the same run with no limit */
    struct dem_run_options o = {.output = out, .checkpoint_minutes = -1, .steps = 20000};
    struct dem_run *r = NULL;
    struct dem_world *w2 = NULL;
    CHECK(dem_bed_read(bed, &s, &dg, &w2, &err) == DEM_OK);
    CHECK(dem_run_create(&r, &s, &dg, w2, &o, &err) == DEM_OK);
    CHECK(r && dem_run_execute(r) == DEM_OK);
    struct dem_run_summary ref;
    dem_run_get_summary(r, &ref);
    dem_run_free(r);
    struct dem_run_file_info info_ref;
    CHECK(dem_run_file_read(out, &info_ref, NULL, &err) == DEM_OK);
    remove(out);

    /* the run file does not fit (it is ~190 kB, the final checkpoint ~100 kB) */
    CHECK(dem_bed_read(bed, &s, &dg, &w2, &err) == DEM_OK);
    CHECK(dem_run_create(&r, &s, &dg, w2, &o, &err) == DEM_OK);
    limit_file_size(150000);
    st = r ? dem_run_execute(r) : DEM_ERR_STATE;
    unlimit();
    printf("run file over the limit: %s\n", dem_run_error(r));
    CHECK(st == DEM_ERR_IO);
    CHECK(strstr(dem_run_error(r), "file size limit exceeded writing") &&
          strstr(dem_run_error(r), "run.h5.tmp"));
    CHECK(strstr(dem_run_error(r), "needs ~"));
    CHECK(strstr(dem_run_error(r), "kept in its checkpoint") &&
          strstr(dem_run_error(r), "--resume"));
    dem_run_free(r);
    CHECK(open_objects() == 0);
    CHECK(!exists(out) && !exists(tmp) && exists(ckpt));
    /* space is back: the checkpoint finishes the run */
    r = NULL;
    CHECK(dem_run_resume(&r, ckpt, &(struct dem_run_options){.checkpoint_minutes = -1}, &err) ==
          DEM_OK);
    CHECK(r && dem_run_execute(r) == DEM_OK);
    dem_run_free(r);
    CHECK(open_objects() == 0);
    struct dem_run_file_info info;
    CHECK(dem_run_file_read(out, &info, NULL, &err) == DEM_OK);
    CHECK(info.summary.steps == ref.steps && info.summary.cycles == info_ref.summary.cycles);
    CHECK(!strcmp(info.summary.stopped_by, "steps"));
    CHECK(info.n_snapshots == info_ref.n_snapshots);
    CHECK(info.n_observations == info_ref.n_observations);
    CHECK(!exists(ckpt));
    remove(out);

    /* neither the final checkpoint nor the run file fits */
    CHECK(dem_bed_read(bed, &s, &dg, &w2, &err) == DEM_OK);
    CHECK(dem_run_create(&r, &s, &dg, w2, &o, &err) == DEM_OK);
    limit_file_size(30000);
    st = r ? dem_run_execute(r) : DEM_ERR_STATE;
    unlimit();
    printf("both over the limit: %s\n", dem_run_error(r));
    CHECK(st == DEM_ERR_IO);
    CHECK(strstr(dem_run_error(r), "file size limit exceeded writing") &&
          strstr(dem_run_error(r), "the final checkpoint could not be written either"));
    dem_run_free(r);
    CHECK(open_objects() == 0);
    CHECK(!exists(out) && !exists(tmp));

    dem_world_free(w);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0);
    return test_exit();
}
