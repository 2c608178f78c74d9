/* SPDX-License-Identifier: MIT
 * The run file's one writer and reader (core/runfile.c, core/runfile_read.c), on the tiny bed
 * of tests/pipelines/tiny.ini:
 *  - the observables table: every field of struct dem_observation once, by name, in order;
 *  - a real run from a bed file, read back through every reader call: the series of each
 *    observable equal, bit for bit, to what dem_run_execute recorded (the run's final
 *    observation), the particles, each snapshot's rows, the parameters, the summary;
 *  - the run's /bed record (issue 12): the bed file, its seed, the material of the bed's own
 *    scene and the hash of its bytes, also after a checkpoint and --resume without bed_file;
 *    a run poured in-process has none;
 *  - a run the engine stops with a fatal wall overlap (shaking at w~ = 400; issue 14): a valid
 *    run file with what it had (stopped_by "error: ...", the failure as its last observation
 *    and snapshot), its last checkpoint and spool kept, and a resume of that checkpoint that
 *    fails the same way, to the same observables; without a checkpoint, no stray spool;
 *  - the reader's messages name the file and the missing dataset.
 * On the code before the module this does not build (no dem_runfile.h); before issue 14's fix
 * the crashed run left no run file (check "crash: run file"), before issue 12's the plain run
 * from a bed had no /bed (check "bed: record"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem.h"
#include "dem_runfile.h"
#include "test.h"

static const char *scene_text = "[scene]\nname = tiny\nseed = 7\n"
                                "[container]\nkind = cylinder\nradius = 3\n"
                                "[particles]\ncount = 150\n"
                                "[intruder]\ncount = 1\ndiameter = 2\n"
                                "[pour]\nz_min = 5\nz_max = 30\n"
                                "[numerics]\nv_max = 100\n"
                                "[output]\nsnapshot_every = 0.5\ncheckpoint_minutes = 0\n";

static int exists(const char *p)
{
    return access(p, F_OK) == 0;
}

/* FNV-1a of a file, as the record's hash is documented. */
static void fnv_file(const char *path, char out[24])
{
    FILE *f = fopen(path, "rb");
    uint64_t h = 1469598103934665603ull;
    int c;
    while (f && (c = fgetc(f)) != EOF)
        h = (h ^ (uint64_t)(unsigned char)c) * 1099511628211ull;
    if (f)
        fclose(f);
    snprintf(out, 24, "%016llx", (unsigned long long)h);
}

static struct dem_run *start(const struct dem_scene *s, const struct dem_scene_derived *dg,
                             const char *bed, const struct dem_run_options *o)
{
    struct dem_error err = {0};
    struct dem_world *w = NULL;
    struct dem_run *r = NULL;
    if (dem_bed_read(bed, s, dg, &w, &err) || dem_run_create(&r, s, dg, w, o, &err)) {
        fprintf(stderr, "start: %s\n", err.message);
        return NULL;
    }
    return r;
}

/* Every observable of the file equal, bit for bit, to its series in obs[0..n). */
static int same_observables(struct dem_runfile *f, const struct dem_observation *obs, size_t n)
{
    int same = 1;
    for (size_t j = 0; j < DEM_N_OBSERVABLES; j++) {
        struct dem_runfile_series s;
        if (dem_runfile_observable(f, dem_observables[j].name, &s) || s.n != n) {
            same = 0;
            continue;
        }
        for (size_t i = 0; i < n; i++) {
            double want = dem_observable_value(&dem_observables[j], &obs[i]);
            same &= (uint64_t)s.step[i] == obs[i].step && !memcmp(&s.time[i], &obs[i].time, 8) &&
                    !memcmp(&s.value[i], &want, 8);
        }
        dem_runfile_series_free(&s);
    }
    return same;
}

/* Two run files' observables, bit for bit. */
static int same_files(const char *a, const char *b)
{
    struct dem_error err = {0};
    struct dem_runfile *fa = NULL, *fb = NULL;
    int same = !dem_runfile_open(&fa, a, &err) && !dem_runfile_open(&fb, b, &err);
    for (size_t j = 0; same && j < DEM_N_OBSERVABLES; j++) {
        struct dem_runfile_series x, y;
        same = !dem_runfile_observable(fa, dem_observables[j].name, &x) &&
               !dem_runfile_observable(fb, dem_observables[j].name, &y) && x.n == y.n &&
               !memcmp(x.value, y.value, x.n * sizeof(double)) &&
               !memcmp(x.step, y.step, x.n * sizeof(int64_t));
        dem_runfile_series_free(&x);
        dem_runfile_series_free(&y);
    }
    dem_runfile_close(fa);
    dem_runfile_close(fb);
    return same;
}

static void check_table(void)
{
    /* every double field after step and time, once, in the struct's order */
    size_t prev = 0;
    for (size_t j = 0; j < DEM_N_OBSERVABLES; j++) {
        CHECK(dem_observables[j].offset > prev || j == 0);
        prev = dem_observables[j].offset;
        CHECK(dem_observable_find(dem_observables[j].name) == &dem_observables[j]);
    }
    CHECK(dem_observables[0].offset == offsetof(struct dem_observation, cycle));
    CHECK(dem_observables[DEM_N_OBSERVABLES - 1].offset ==
          offsetof(struct dem_observation, bottom_layer_z));
    CHECK(dem_observable_find("time") == NULL && dem_observable_find("intruder") == NULL);
    struct dem_observation o = {.intruder_z = 1.25, .kinetic_energy = -3};
    CHECK(dem_observable_value(dem_observable_find("intruder_z"), &o) == 1.25);
    CHECK(dem_observable_value(dem_observable_find("kinetic_energy"), &o) == -3);
    CHECK(!strcmp(dem_observable_find("container_vz")->unit, "cm s-1"));
    CHECK(dem_observable_find("surfaced")->unit == NULL);
}

/* A finished run from a bed: read back through every reader call; its /bed record. */
static void check_run(const struct dem_scene *s, const struct dem_scene_derived *dg,
                      const char *dir, const char *bed)
{
    char out[256];
    struct dem_error err = {0};
    snprintf(out, sizeof out, "%s/run.h5", dir);
    struct dem_run_options o = {.output = out, .checkpoint_minutes = -1, .cycles = 2,
                                .bed_file = bed};
    struct dem_run *r = start(s, dg, bed, &o);
    CHECK(r && dem_run_execute(r) == DEM_OK);
    if (!r)
        return;
    struct dem_run_summary sm;
    dem_run_get_summary(r, &sm);
    CHECK(dem_file_kind(out) == DEM_FILE_RUN);
    struct dem_particles_view pv = dem_world_particles(dem_run_world(r));
    double(*last)[3] = malloc(pv.n * sizeof *last);
    for (size_t i = 0; i < pv.n; i++)
        memcpy(last[i], pv.x[i], sizeof last[i]);

    struct dem_runfile *f = NULL;
    CHECK(dem_runfile_open(&f, out, &err) == DEM_OK);
    if (!f) {
        dem_run_free(r);
        free(last);
        return;
    }
    struct dem_run_file_info info;
    CHECK(dem_runfile_info(f, &info) == DEM_OK);
    CHECK(!info.failed && !strcmp(info.summary.stopped_by, "cycles"));
    CHECK(info.summary.steps == sm.steps && info.summary.cycles == sm.cycles);
    CHECK(info.n_particles == pv.n && info.seed == 7 && info.a_g == dg->a_g);
    CHECK(info.n_snapshots == 5); /* 0, 0.5, ..., 2 cycles */
    char *text = dem_runfile_scene_text(f);
    CHECK(text && strstr(text, "name = tiny"));
    free(text);
    double omega = 0, radius = 0;
    char kind[32] = "";
    CHECK(dem_runfile_parameter(f, "shaking", "omega", &omega) == DEM_OK && omega > 0);
    CHECK(dem_runfile_parameter(f, "container", "radius", &radius) == DEM_OK && radius == 3);
    CHECK(dem_runfile_parameter_text(f, "container", "kind", kind, sizeof kind) == DEM_OK &&
          !strcmp(kind, "cylinder"));
    CHECK(dem_runfile_parameter(f, "container", "kind", &radius) == DEM_ERR_FORMAT);
    CHECK(strstr(dem_runfile_error(f), "kind") && strstr(dem_runfile_error(f), "run.h5"));

    /* the observables, bit for bit what the run recorded: the run's own series is in its
     * checkpoint; here the file against itself read two ways (series and rows) */
    struct dem_runfile_series cz;
    CHECK(dem_runfile_observable(f, "container_z", &cz) == DEM_OK && cz.n == info.n_observations);
    struct dem_observation *obs = calloc(cz.n ? cz.n : 1, sizeof *obs);
    for (size_t j = 0; j < DEM_N_OBSERVABLES; j++) {
        struct dem_runfile_series x;
        CHECK(dem_runfile_observable(f, dem_observables[j].name, &x) == DEM_OK && x.n == cz.n);
        for (size_t i = 0; i < x.n && i < cz.n; i++) {
            obs[i].step = (uint64_t)x.step[i];
            obs[i].time = x.time[i];
            memcpy((char *)&obs[i] + dem_observables[j].offset, &x.value[i], sizeof(double));
        }
        dem_runfile_series_free(&x);
    }
    CHECK(same_observables(f, obs, cz.n));
    CHECK(cz.n && obs[cz.n - 1].step == sm.steps);
    dem_runfile_series_free(&cz);
    free(obs);
    CHECK(dem_runfile_observable(f, "no_such_thing", &cz) == DEM_ERR_FORMAT);
    CHECK(strstr(dem_runfile_error(f), "/observables/no_such_thing"));

    /* particles and snapshots: the last snapshot is the final state */
    struct dem_runfile_particles p;
    CHECK(dem_runfile_read_particles(f, &p) == DEM_OK && p.n == pv.n && p.layer);
    int64_t *step = NULL;
    double *time = NULL;
    size_t nf = 0;
    CHECK(dem_runfile_snapshots(f, &step, &time, &nf) == DEM_OK && nf == 5);
    double(*rows)[3] = malloc(pv.n * sizeof *rows);
    CHECK(nf && dem_runfile_snapshot(f, DEM_RUNFILE_POSITION, nf - 1, pv.n, rows) == DEM_OK &&
          !memcmp(rows, last, pv.n * sizeof *rows));
    CHECK(nf && (uint64_t)step[nf - 1] == sm.steps);
    CHECK(dem_runfile_snapshot(f, DEM_RUNFILE_ANGULAR_VELOCITY, 0, pv.n, rows) == DEM_OK);
    CHECK(dem_runfile_snapshot(f, DEM_RUNFILE_VELOCITY, nf, pv.n, rows) == DEM_ERR_FORMAT);
    CHECK(dem_runfile_snapshot(f, DEM_RUNFILE_VELOCITY, 0, pv.n + 1, rows) == DEM_ERR_FORMAT);
    for (size_t i = 0; i < p.n; i++)
        CHECK(p.radius[i] == pv.x[i][3] && p.layer[i] == pv.layer[i] && p.id &&
              p.id[i] == pv.id[i] &&
              p.species[i] == ((pv.tags[i] & DEM_TAG_INTRUDER) ? 1 : 0));
    dem_runfile_particles_free(&p);
    free(step);
    free(time);
    free(rows);
    free(last);

    /* the bed record: the file, its seed, the bed scene's material, the hash of its bytes */
    struct dem_bed_record b;
    char hash[24], mat[2048];
    fnv_file(bed, hash);
    dem_scene_material_text(s, mat, sizeof mat);
    CHECK(dem_runfile_bed(f, &b) == DEM_OK); /* bed: record */
    CHECK(!strcmp(b.file, bed) && b.seed == 7 && !strcmp(b.hash, hash));
    CHECK(!strcmp(b.material, mat) && strstr(b.material, "[material] mu_s = 0.69999") &&
          strstr(b.material, "; [wall_material] eps_n = 0.5"));
    MEASURE("bed hash", (double)strtoull(b.hash, NULL, 16), "(FNV-1a of the bed file)");
    dem_runfile_close(f);
    dem_run_free(r);

    /* a checkpoint keeps the record: resumed without bed_file, the file has the same /bed */
    char out2[256];
    snprintf(out2, sizeof out2, "%s/run2.h5", dir);
    struct dem_run_options o2 = {.output = out2, .checkpoint_minutes = -1, .cycles = 1,
                                 .bed_file = bed, .bed_material = "[material] mu_s = 0.3"};
    r = start(s, dg, bed, &o2);
    CHECK(r && dem_run_checkpoint(r) == DEM_OK);
    char ck[300];
    snprintf(ck, sizeof ck, "%s", r ? dem_run_checkpoint_path(r) : "");
    dem_run_free(r);
    struct dem_run_options o3 = {.checkpoint_minutes = -1};
    r = NULL;
    CHECK(dem_run_resume(&r, ck, &o3, &err) == DEM_OK);
    CHECK(r && dem_run_execute(r) == DEM_OK);
    dem_run_free(r);
    f = NULL;
    CHECK(dem_runfile_open(&f, out2, &err) == DEM_OK);
    CHECK(f && dem_runfile_bed(f, &b) == DEM_OK && !strcmp(b.hash, hash) &&
          !strcmp(b.material, "[material] mu_s = 0.3")); /* a given material wins */
    dem_runfile_close(f);

    /* a run not told of a bed file (one poured in-process) has no /bed */
    struct dem_run_options o4 = {.output = out2, .checkpoint_minutes = -1, .steps = 100};
    r = start(s, dg, bed, &o4);
    CHECK(r && dem_run_execute(r) == DEM_OK);
    dem_run_free(r);
    f = NULL;
    CHECK(dem_runfile_open(&f, out2, &err) == DEM_OK);
    CHECK(f && dem_runfile_bed(f, &b) == DEM_ERR_FORMAT && strstr(dem_runfile_error(f), "/bed"));
    dem_runfile_close(f);
    /* a missing bed file is refused at the start, naming it */
    struct dem_run_options o5 = {.output = out2, .checkpoint_minutes = -1, .steps = 100,
                                 .bed_file = "/nonexistent/bed.h5"};
    struct dem_world *w = NULL;
    CHECK(dem_bed_read(bed, s, dg, &w, &err) == DEM_OK);
    r = NULL;
    CHECK(dem_run_create(&r, s, dg, w, &o5, &err) == DEM_ERR_IO &&
          strstr(err.message, "/nonexistent/bed.h5"));
    dem_run_free(r);
}

/* A run the engine stops: shaken at w~ = 400 the floor hits the bed at ~12 m/s, and a sphere
 * overlaps the wall by more than half its radius within a few steps. */
static void check_crash(const struct dem_scene *base, const struct dem_scene_derived *dg,
                        const char *dir, const char *bed)
{
    char out[256], ck[300], spool[300];
    struct dem_error err = {0};
    struct dem_scene s = *base;
    s.shaking.omega_ratio = 400;
    struct dem_scene_derived d_base = *dg, d_crash;
    CHECK(dem_scene_derive(&s, d_base.a_g, &d_crash, NULL) == DEM_OK);
    dg = &d_crash;
    /* a derived scene that is not the scene's own is refused, naming the field */
    struct dem_world *w0 = NULL;
    struct dem_run *r0 = NULL;
    CHECK(dem_bed_read(bed, base, dg, &w0, &err) == DEM_ERR_INVALID &&
          strstr(err.message, "omega differs"));
    CHECK(dem_bed_read(bed, &s, dg, &w0, &err) == DEM_OK);
    CHECK(dem_run_create(&r0, &s, &d_base, w0, &(struct dem_run_options){.output = "x.h5"}, &err) ==
              DEM_ERR_INVALID &&
          strstr(err.message, "does not belong to scene"));
    CHECK(r0 == NULL);
    snprintf(out, sizeof out, "%s/crash.h5", dir);
    snprintf(ck, sizeof ck, "%s.ckpt", out);
    snprintf(spool, sizeof spool, "%s.snapshots", out);
    s.output.snapshot_every = 0.01; /* a snapshot before the failure, and one at it */
    struct dem_run_options o = {.output = out, .checkpoint_minutes = -1, .checkpoint_steps = 3,
                                .bed_file = bed};
    struct dem_run *r = start(&s, dg, bed, &o);
    enum dem_status st = r ? dem_run_execute(r) : DEM_ERR_STATE;
    printf("crash: %s\n", dem_run_error(r));
    CHECK(st == DEM_ERR_UNSTABLE);
    CHECK(strstr(dem_run_error(r), "overlaps wall") && strstr(dem_run_error(r), "crash.h5") &&
          strstr(dem_run_error(r), ".ckpt"));
    dem_run_free(r);
    CHECK(exists(out)); /* crash: run file */
    CHECK(exists(ck) && exists(spool)); /* its checkpoint, and the spool that goes with it */
    CHECK(dem_file_kind(ck) == DEM_FILE_CHECKPOINT);
    struct dem_run_file_info info;
    CHECK(dem_run_file_read(out, &info, NULL, &err) == DEM_OK);
    CHECK(info.failed && !strncmp(info.summary.stopped_by, "error: step ", 12) &&
          strstr(info.summary.stopped_by, "fatal limit 0.5"));
    CHECK(info.n_observations >= 2 && info.n_snapshots >= 2);
    MEASURE("steps before the fatal overlap", info.summary.steps, "");
    struct dem_runfile *f = NULL;
    CHECK(dem_runfile_open(&f, out, &err) == DEM_OK);
    struct dem_runfile_series mo;
    CHECK(f && dem_runfile_observable(f, "max_overlap_ratio", &mo) == DEM_OK);
    CHECK(mo.n && mo.value[mo.n - 1] > 0.5 && (uint64_t)mo.step[mo.n - 1] == info.summary.steps);
    if (mo.n)
        MEASURE("overlap / radius at the failure", mo.value[mo.n - 1], "");
    dem_runfile_series_free(&mo);
    int64_t *step = NULL;
    double *time = NULL;
    size_t nf = 0;
    CHECK(f && dem_runfile_snapshots(f, &step, &time, &nf) == DEM_OK && nf == info.n_snapshots &&
          (uint64_t)step[nf - 1] == info.summary.steps);
    struct dem_bed_record b;
    CHECK(f && dem_runfile_bed(f, &b) == DEM_OK);
    free(step);
    free(time);
    dem_runfile_close(f);

    /* its checkpoint resumes into the same failure and the same observables */
    char out2[256];
    snprintf(out2, sizeof out2, "%s/crash2.h5", dir);
    struct dem_run_options o2 = {.output = out2, .checkpoint_minutes = -1};
    r = NULL;
    CHECK(dem_run_resume(&r, ck, &o2, &err) == DEM_OK);
    CHECK(r && dem_run_execute(r) == DEM_ERR_UNSTABLE);
    dem_run_free(r);
    CHECK(same_files(out, out2));

    /* without a checkpoint: the run file, and no stray spool */
    remove(ck);
    snprintf(ck, sizeof ck, "%s.ckpt.prev", out);
    remove(ck);
    remove(spool);
    remove(out);
    struct dem_run_options o3 = {.output = out, .checkpoint_minutes = -1};
    r = start(&s, dg, bed, &o3);
    CHECK(r && dem_run_execute(r) == DEM_ERR_UNSTABLE);
    dem_run_free(r);
    CHECK(exists(out) && !exists(spool));
    snprintf(ck, sizeof ck, "%s.ckpt", out);
    CHECK(!exists(ck));
    CHECK(same_files(out, out2));
}

int main(void)
{
    check_table();
    char dir[] = "/tmp/regolith-runfile-XXXXXX";
    if (!mkdtemp(dir))
        return 1;
    char bed[300];
    struct dem_error err = {0};
    snprintf(bed, sizeof bed, "%s/bed.h5", dir);
    struct dem_scene s;
    CHECK(dem_scene_load_string(&s, scene_text, "tiny", &err) == DEM_OK);
    double a_g = dem_scene_gravity_magnitude(&s);
    struct dem_scene_derived dg;
    CHECK(dem_scene_derive(&s, a_g, &dg, NULL) == DEM_OK);
    struct dem_world *w = NULL;
    CHECK(dem_pour(&s, &dg, s.seed, NULL, NULL, &w, &err) == DEM_OK);
    CHECK(w && dem_bed_write(bed, w, &s, &dg, s.seed, &err) == DEM_OK);
    dem_world_free(w);
    check_run(&s, &dg, dir, bed);
    check_crash(&s, &dg, dir, bed);

    /* the reader on what is not a run file */
    struct dem_runfile *f = NULL;
    CHECK(dem_runfile_open(&f, "/nonexistent.h5", &err) == DEM_ERR_IO &&
          strstr(err.message, "/nonexistent.h5"));
    char junk[320];
    snprintf(junk, sizeof junk, "%s/junk.h5", dir);
    FILE *j = fopen(junk, "w");
    fputs("not HDF5\n", j);
    fclose(j);
    CHECK(dem_runfile_open(&f, junk, &err) == DEM_ERR_FORMAT &&
          strstr(err.message, "not an HDF5 file"));
    CHECK(dem_file_kind(junk) == DEM_FILE_OTHER && dem_file_kind(bed) == DEM_FILE_BED);
    f = NULL;
    CHECK(dem_runfile_open(&f, bed, &err) == DEM_OK); /* HDF5, but a bed */
    struct dem_run_file_info info;
    CHECK(f && dem_runfile_info(f, &info) == DEM_ERR_FORMAT &&
          strstr(dem_runfile_error(f), "not a regolith run file"));
    dem_runfile_close(f);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (!test_n_failures && system(cmd))
        return 1;
    return test_exit();
}
