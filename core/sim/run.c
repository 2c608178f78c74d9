/* SPDX-License-Identifier: MIT
 * A shaking run (M14 sec. 2.2): from a poured bed, the whole container moves as
 * z = A sin(omega t + phase) (optionally with a linear amplitude ramp) until a stop rule holds.
 *
 * Observations every K steps: time, cycle = omega t / 2 pi, container phase, intruder height
 * z_l and median small-particle height z_s (both relative to the moving floor), the surfacing
 * test z_l > 2 z_s (M14 sec. 3.1), kinetic energy, maximum overlap / radius and the median
 * heights of the initial top and bottom layers. Every observation is fed, as it is taken, to the
 * rise detector (dem_rise.h): the surfacing test at the container phase [stop] test_phase and
 * the three phases a quarter, half and three quarters of a cycle later, on the first observation
 * at or after each; the rise cycle is the first test at test_phase that holds (M14's criterion),
 * and the tables run the same detector over the run file's /observables.
 * [stop] surface_rule = local replaces z_l > 2 z_s by z_l > h_loc, the local free surface above
 * the intruder (local_surface below; for curved floors, where 2 z_s is not the surface).
 *
 * Never lose a run: snapshots go to an append-only spool file as they are taken; checkpoints
 * (world state with contact history and RNG, the time series so far, the spool length and the
 * run's counters) are written every N wall-clock minutes, every M steps if asked, and when the
 * progress callback asks to stop (SIGINT/SIGTERM in the command line), to a temporary file that
 * is flushed (fsync) and renamed over the previous one, which is kept as ".prev". A resumed run
 * truncates the spool to the checkpoint's length and continues; its results are bit-identical
 * to an uninterrupted run. The run file itself is written once, at the end, the same way,
 * through the run-file module (runfile.c); checkpoints are run_checkpoint.c's. A run the engine
 * stops with an error (a fatal overlap, a non-finite particle) writes its run file too, with
 * everything up to the error, and keeps its last checkpoint (stop_on_error).
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sim_internal.h"
#include "dem_runfile.h"
#include "h5io.h"
#include "run_internal.h"

/* ----------------------------------------------------------------- observation ----- */

static void heights(struct dem_run *r, double floor_z, double *zl, double *zs, double *top,
                    double *bottom)
{
    const struct dem_particles *p = &r->w->p;
    int32_t last = (int32_t)r->scene.pour.n_layers - 1;
    size_t m = 0;
    *zl = NAN;
    for (size_t i = 0; i < p->n; i++) {
        if (p->tags[i] & DEM_TAG_INTRUDER)
            *zl = p->x[i][2] - floor_z;
        else
            r->scratch[m++] = p->x[i][2] - floor_z;
    }
    *zs = dem_median(r->scratch, m);
    size_t mt = 0;
    for (size_t i = 0; i < p->n; i++)
        if (p->layer[i] == last)
            r->scratch[mt++] = p->x[i][2] - floor_z;
    *top = dem_median(r->scratch, mt);
    size_t mb = 0;
    for (size_t i = 0; i < p->n; i++)
        if (p->layer[i] == 0)
            r->scratch[mb++] = p->x[i][2] - floor_z;
    *bottom = dem_median(r->scratch, mb);
}

/* The local free-surface height above the intruder, relative to the floor ([stop] surface_rule
 * = local, enum dem_surface_rule): the small spheres whose centres lie within a horizontal
 * distance r_l + d_s of the intruder's centre form its column (its own cross-section and one
 * small diameter around it: a few tens of spheres per layer, so the column's top is the bed's
 * top there, not a neighbour's heap); h_loc is the third-highest top z_i + r_i among them. The
 * third, not the highest, so one or two spheres still in flight above the bed do not set the
 * surface; with fewer than three in the column the lowest of them, with none 0 (nothing above
 * or beside the intruder). On a flat floor with a level bed h_loc is the bed's top, about
 * 2 median z_s (M14's depth), so both rules ask the same question; in a bowl 2 median z_s lies
 * above the real surface (8.2 cm against ~7 cm for bowl.ini), h_loc does not. NAN without an
 * intruder. */
static double local_surface(const struct dem_run *r, double floor_z)
{
    const struct dem_particles *p = &r->w->p;
    size_t li = p->n;
    for (size_t i = 0; i < p->n && li == p->n; i++)
        if (p->tags[i] & DEM_TAG_INTRUDER)
            li = i;
    if (li == p->n)
        return NAN;
    double reach = p->x[li][3] + r->scene.particles.diameter, reach2 = reach * reach;
    double top[3] = {-INFINITY, -INFINITY, -INFINITY}; /* the three highest, descending */
    size_t m = 0;
    for (size_t i = 0; i < p->n; i++) {
        if (i == li)
            continue;
        double dx = p->x[i][0] - p->x[li][0], dy = p->x[i][1] - p->x[li][1];
        if (dx * dx + dy * dy > reach2)
            continue;
        double h = p->x[i][2] + p->x[i][3] - floor_z;
        m++;
        if (h > top[2]) {
            top[2] = h;
            if (top[2] > top[1]) {
                double t = top[1];
                top[1] = top[2];
                top[2] = t;
            }
            if (top[1] > top[0]) {
                double t = top[0];
                top[0] = top[1];
                top[1] = t;
            }
        }
    }
    return m == 0 ? 0.0 : top[m < 3 ? m - 1 : 2];
}

/* The scene's surfacing test on heights above the floor (h_loc: local_surface's value). */
static int surfaced_test(const struct dem_run *r, double zl, double zs, double h_loc)
{
    return r->scene.stop.surface_rule == DEM_SURFACE_LOCAL ? zl > h_loc : zl > 2 * zs;
}

static void observe(struct dem_run *r, struct dem_observation *o)
{
    struct dem_world *w = r->w;
    double off[3], vel[3];
    dem_world_wall_state(w, 0, off, vel);
    double t = shake_time(r);
    o->step = dem_world_step_count(w) - r->step0;
    o->time = t;
    o->cycle = cycle_of(r, t);
    double ph = fmod(r->d.omega * t + r->scene.shaking.phase, 2 * M_PI);
    o->phase = ph < 0 ? ph + 2 * M_PI : ph;
    o->container_z = off[2];
    o->container_vz = vel[2];
    heights(r, off[2], &o->intruder_z, &o->median_small_z, &o->top_layer_z, &o->bottom_layer_z);
    o->local_surface_z =
        r->scene.stop.surface_rule == DEM_SURFACE_LOCAL ? local_surface(r, off[2]) : NAN;
    o->surfaced = surfaced_test(r, o->intruder_z, o->median_small_z, o->local_surface_z) ? 1 : 0;
    struct dem_diagnostics d;
    dem_world_diagnostics(w, &d);
    o->kinetic_energy = d.kinetic_energy;
    o->max_overlap_ratio = d.max_overlap_ratio;
}

static int push_obs(struct dem_run *r, const struct dem_observation *o)
{
    if (r->n_obs == r->cap_obs) {
        size_t cap = r->cap_obs ? 2 * r->cap_obs : 1024;
        void *p = realloc(r->obs, cap * sizeof *r->obs);
        if (!p)
            return -1;
        r->obs = p;
        r->cap_obs = cap;
    }
    r->obs[r->n_obs++] = *o;
    return 0;
}

/* ------------------------------------------------------------------- snapshots ----- */

static size_t snap_record_size(const struct dem_run *r)
{
    return 2 * sizeof(double) + 9 * r->w->p.n * sizeof(double);
}

static int write_snapshot(struct dem_run *r)
{
    const struct dem_particles *p = &r->w->p;
    double head[2] = {(double)(dem_world_step_count(r->w) - r->step0), shake_time(r)};
    if (fwrite(head, sizeof head, 1, r->spool) != 1)
        return -1;
    double row[3];
    for (int q = 0; q < 3; q++) {
        double (*a)[4] = q == 0 ? p->x : (q == 1 ? p->v : p->w);
        for (size_t i = 0; i < p->n; i++) {
            memcpy(row, a[i], sizeof row);
            if (fwrite(row, sizeof row, 1, r->spool) != 1)
                return -1;
        }
    }
    if (fflush(r->spool))
        return -1;
    r->n_snap++;
    r->last_snap_step = (uint64_t)head[0];
    return 0;
}

/* Take an observation (and a snapshot when asked). */
static int record(struct dem_run *r, int snapshot, struct dem_error *err)
{
    struct dem_observation o;
    observe(r, &o);
    if (push_obs(r, &o)) {
        dem_error_set(err, DEM_ERR_NOMEM, "run: out of memory for the time series");
        return -1;
    }
    struct dem_rise_sample rs = dem_rise_sample_of(&o);
    dem_rise_feed(&r->rise, &rs);
    if (snapshot && write_snapshot(r)) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write the snapshot spool: %s", r->spool_path,
                      strerror(errno));
        return -1;
    }
    return 0;
}

/* A snapshot of a state already observed. */
static int snapshot_only(struct dem_run *r, struct dem_error *err)
{
    if (write_snapshot(r)) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write the snapshot spool: %s", r->spool_path,
                      strerror(errno));
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------- surfacing test ----- */

static void init_tests(struct dem_run *r)
{
    struct dem_rise_config c;
    dem_rise_config_of_scene(&r->scene, &c);
    dem_rise_init(&r->rise, &c);
}

/* ------------------------------------------------------------------- setting up ----- */

/* The run file, its checkpoint (given, or OUTPUT.ckpt) and its snapshot spool (SPOOL.snapshots,
 * SPOOL = the output); DEM_ERR_INVALID when a path does not fit (DEM_PATH_LEN). */
static enum dem_status set_paths(struct dem_run *r, const char *output, const char *checkpoint,
                                 const char *spool, struct dem_error *err)
{
    int bad = dem_format(r->output, sizeof r->output, "%s", output) ||
              (checkpoint && checkpoint[0]
                   ? dem_format(r->checkpoint, DEM_PATH_LEN, "%s", checkpoint)
                   : dem_format(r->checkpoint, sizeof r->checkpoint, "%s.ckpt", output)) ||
              strlen(spool) >= DEM_PATH_LEN ||
              dem_format(r->spool_path, sizeof r->spool_path, "%s.snapshots", spool);
    if (bad)
        return dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", output);
    return DEM_OK;
}

static enum dem_status plan(struct dem_run *r, struct dem_error *err)
{
    double cycles = r->o.cycles > 0 ? r->o.cycles : r->scene.stop.cycles;
    if (r->o.steps > 0) {
        r->planned = r->o.steps;
        return DEM_OK;
    }
    double steps = ceil(cycles * r->d.period / r->d.dt - 1e-9);
    /* a double of 2^63 or more (or not finite) has no uint64 value: refuse it, naming it */
    if (!(steps >= 0 && steps < 9.2e18)) {
        return dem_error_set(err, DEM_ERR_INVALID,
                             "%s %.6g would be %.3g steps of %.4g s: more than a run can count",
                             r->o.cycles > 0 ? "--cycles" : "[stop] cycles =", cycles, steps,
                             r->d.dt);
    }
    r->planned = (uint64_t)steps;
    return DEM_OK;
}

static struct dem_motion shaking_motion(const struct dem_run *r)
{
    return (struct dem_motion){.kind = DEM_MOTION_SINE, .amplitude = r->d.amplitude,
                               .omega = r->d.omega, .phase = r->scene.shaking.phase,
                               .direction = {0, 0, 1},
                               .ramp_cycles = r->scene.shaking.ramp_cycles};
}

/* The engine configuration of a shaking run: the scene's walls in motion, its gravity law. */
static enum dem_status run_config(struct dem_run *r, struct dem_config *cfg, struct dem_error *err)
{
    enum dem_status st = dem_scene_config(&r->scene, &r->d, cfg, err);
    if (st)
        return st;
    struct dem_motion m = shaking_motion(r);
    for (size_t i = 0; i < cfg->n_walls; i++)
        cfg->walls[i].motion = m;
    if (r->o.threads > 0)
        cfg->n_threads = r->o.threads;
    return DEM_OK;
}

static enum dem_status common_init(struct dem_run *r, struct dem_error *err)
{
    const struct dem_particles *p = &r->w->p;
    r->n_small = 0;
    for (size_t i = 0; i < p->n; i++)
        r->n_small += !(p->tags[i] & DEM_TAG_INTRUDER);
    r->scratch = malloc((p->n ? p->n : 1) * sizeof *r->scratch);
    if (!r->scratch) {
        return dem_error_set(err, DEM_ERR_NOMEM, "run: out of memory");
    }
    enum dem_status st = plan(r, err);
    if (st)
        return st;
    r->wall_start = dem_monotonic_seconds();
    r->last_ckpt_wall = r->wall_start;
    /* --checkpoint-steps counts from here, not from the bed's own steps (a bed poured for
     * 10^5 steps made the first observation checkpoint) */
    r->last_ckpt_step = dem_world_step_count(r->w);
    return DEM_OK;
}

enum dem_status dem_run_create(struct dem_run **out, const struct dem_scene *s,
                               const struct dem_scene_derived *d, struct dem_world *bed,
                               const struct dem_run_options *o, struct dem_error *err)
{
    *out = NULL;
    struct dem_run *r = calloc(1, sizeof *r);
    if (!r) {
        dem_world_free(bed);
        return DEM_ERR_NOMEM;
    }
    r->scene = *s;
    r->o = *o;
    r->w = bed;
    r->d = *d;
    enum dem_status st = set_paths(r, o->output, o->checkpoint, o->output, err);
    if (st || (st = dem_scene_derived_check(s, d, err)))
        goto fail;
    if (o->bed_file) { /* which bed the run starts from, for its run file */
        if ((st = dem_bed_record_read(o->bed_file, o->bed_material, &r->bed, err)))
            goto fail;
        r->have_bed = 1;
    }
    struct dem_config cfg;
    if ((st = run_config(r, &cfg, err)))
        goto fail;
    /* from the bed: the clock starts at 0 with the container in motion and the scene's law */
    struct dem_motion m = shaking_motion(r);
    for (size_t i = 0; i < bed->cfg.n_walls; i++)
        if ((st = dem_world_set_wall_motion(bed, i, &m)))
            goto world_err;
    if ((st = dem_world_set_gravity(bed, &cfg.gravity)) || (st = dem_world_reset_time(bed, 0)))
        goto world_err;
    bed->cfg.n_threads = cfg.n_threads;
    r->step0 = dem_world_step_count(bed);
    dem_bed_depth(bed, &r->bed_depth, &r->bed_surface);
    if ((st = common_init(r, err)))
        goto fail;
    r->spool = fopen(r->spool_path, "w+b");
    if (!r->spool) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot create: %s", r->spool_path, strerror(errno));
        st = DEM_ERR_IO;
        goto fail;
    }
    init_tests(r);
    r->next_snap_cycle = r->scene.output.snapshot_every;
    if (record(r, r->scene.output.snapshot_every > 0, err)) {
        st = DEM_ERR_IO;
        goto fail;
    }
    *out = r;
    return DEM_OK;
world_err:
    dem_error_set(err, st, "%s", dem_world_error(bed));
fail:
    dem_run_free(r);
    return st;
}

/* A checkpoint that fails to load: name the previous one when it is there and complete. */
static void prev_note(const char *checkpoint, struct dem_error *err)
{
    char prev[DEM_PATH_EXT_LEN + 8];
    snprintf(prev, sizeof prev, "%s.prev", checkpoint);
    if (access(prev, R_OK))
        return;
    hid_t f = H5Fopen(prev, H5F_ACC_RDONLY, H5P_DEFAULT);
    int complete = 0;
    if (f >= 0) {
        if (h5io_read_attr(f, "complete", H5T_NATIVE_INT, &complete))
            complete = 0;
        H5Fclose(f);
    }
    if (!complete)
        return;
    dem_error_append(err, err ? err->status : DEM_ERR_FORMAT,
                     "; the previous checkpoint is still there: regolith run --resume %s", prev);
}

/* On resume the run's files are found beside the checkpoint (it may have been copied to
 * another folder with its snapshot spool): DIR(checkpoint)/BASENAME(the output it names). */
static int beside(const char *checkpoint, const char *name, char *out, size_t n)
{
    const char *base = strrchr(name, '/');
    base = base ? base + 1 : name;
    const char *slash = strrchr(checkpoint, '/');
    if (slash)
        return dem_format(out, n, "%.*s/%s", (int)(slash - checkpoint), checkpoint, base);
    return dem_format(out, n, "%s", base);
}

enum dem_status dem_run_resume(struct dem_run **out, const char *checkpoint,
                               const struct dem_run_options *o, struct dem_error *err)
{
    *out = NULL;
    h5io_quiet();
    char e[200];
    hid_t f = H5Fopen(checkpoint, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s: not a readable checkpoint: the file is truncated or corrupt (HDF5: %s)",
                      checkpoint, h5io_last_error(e));
        prev_note(checkpoint, err);
        return DEM_ERR_FORMAT;
    }
    enum dem_status st = DEM_ERR_FORMAT;
    struct dem_run *r = calloc(1, sizeof *r);
    char *text = h5io_read_string(f, "scene");
    int complete = 0;
    double a_g = 0;
    char output[DEM_PATH_LEN] = "";
    hid_t gs = -1, gr = -1;
    if (!r) {
        st = DEM_ERR_NOMEM;
        goto out;
    }
    if (!text || h5io_read_attr(f, "complete", H5T_NATIVE_INT, &complete) || !complete ||
        h5io_read_attr(f, "a_g", H5T_NATIVE_DOUBLE, &a_g) ||
        h5io_read_attr_string(f, "output", output, sizeof output)) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s: incomplete checkpoint (no scene, completion mark or output)",
                      checkpoint);
        goto out;
    }
    struct dem_error msg = {0};
    if (dem_scene_load_string(&r->scene, text, checkpoint, &msg)) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: the checkpoint's scene does not load: %.400s",
                      checkpoint, msg.message);
        goto out;
    }
    r->o = *o;
    char here[DEM_PATH_LEN];
    if (beside(checkpoint, output, here, sizeof here)) {
        st = dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", checkpoint);
        goto out;
    }
    if ((st = set_paths(r, o->output && o->output[0] ? o->output : here, checkpoint, here, err)) ||
        (st = dem_scene_derive(&r->scene, a_g, &r->d, err)))
        goto out;
    struct dem_config cfg;
    if ((st = run_config(r, &cfg, err)))
        goto out;
    gs = H5Gopen2(f, "state", H5P_DEFAULT);
    gr = H5Gopen2(f, "run", H5P_DEFAULT);
    long long n = gs >= 0 ? dem_state_particle_count(gs) : -1;
    st = DEM_ERR_FORMAT;
    if (n < 0 || gr < 0) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: the checkpoint has no state or run group",
                      checkpoint);
        goto out;
    }
    r->w = dem_world_create((size_t)n);
    if (!r->w || dem_world_configure(r->w, &cfg)) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: %s", checkpoint, dem_world_error(r->w));
        goto out;
    }
    if ((st = dem_world_load_state(r->w, gs, err))) {
        dem_error_prefix(err, "%s: ", checkpoint);
        goto out;
    }
    uint64_t planned = 0, stop_steps = 0;
    st = DEM_ERR_FORMAT;
    if (dem_run_load_record(r, gr, &planned, &stop_steps)) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s: the checkpoint's run record is incomplete or fails its checksum",
                      checkpoint);
        goto out;
    }
    if (!r->have_bed && o->bed_file) { /* a checkpoint from before the record */
        if ((st = dem_bed_record_read(o->bed_file, o->bed_material, &r->bed, err)))
            goto out;
        r->have_bed = 1;
    }
    if ((st = common_init(r, err)))
        goto out;
    if (!(o->cycles > 0) && !o->steps) {
        /* the stop rule the run was started with: --steps N (absent in older checkpoints) */
        r->o.steps = stop_steps;
        r->planned = planned;
    }
    r->have_ckpt = 1;
    r->ckpt_cycle = cycle_of(r, shake_time(r));
    /* the spool: keep exactly the snapshots the checkpoint knows of */
    r->spool = fopen(r->spool_path, "r+b");
    long want = (long)(r->n_snap * snap_record_size(r));
    if (!r->spool || fseek(r->spool, 0, SEEK_END) || ftell(r->spool) < want ||
        ftruncate(fileno(r->spool), want) || fseek(r->spool, want, SEEK_SET)) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s: the snapshot spool is missing or shorter than the checkpoint "
                      "says (%llu snapshots)",
                      r->spool_path, (unsigned long long)r->n_snap);
        st = DEM_ERR_FORMAT;
        goto out;
    }
    /* the step of the last snapshot taken, so that a run resumed at its very end does not
     * take its final snapshot twice */
    if (r->n_snap) {
        double head[2];
        long last = (long)((r->n_snap - 1) * snap_record_size(r));
        if (fseek(r->spool, last, SEEK_SET) || fread(head, sizeof head, 1, r->spool) != 1 ||
            fseek(r->spool, want, SEEK_SET)) {
            dem_error_set(err, DEM_ERR_FORMAT, "%s: cannot read the snapshot spool", r->spool_path);
            st = DEM_ERR_FORMAT;
            goto out;
        }
        r->last_snap_step = (uint64_t)head[0];
    }
    *out = r;
    r = NULL;
    st = DEM_OK;
out:
    if (st != DEM_OK)
        prev_note(checkpoint, err);
    if (gs >= 0)
        H5Gclose(gs);
    if (gr >= 0)
        H5Gclose(gr);
    free(text);
    H5Fclose(f);
    dem_run_free(r);
    return st;
}

void dem_run_free(struct dem_run *r)
{
    if (!r)
        return;
    if (r->spool)
        fclose(r->spool);
    dem_world_free(r->w);
    free(r->obs);
    free(r->scratch);
    free(r);
}

const struct dem_observation *dem_run_observations(const struct dem_run *r, size_t *n)
{
    *n = r->n_obs;
    return r->obs;
}

const struct dem_world *dem_run_world(const struct dem_run *r)
{
    return r->w;
}

const char *dem_run_checkpoint_path(const struct dem_run *r)
{
    return r->checkpoint;
}

/* The intruder's mean height over the last half of the observations (dem_rise_mean_last_half,
 * as the tables compute it from the run file); NAN out of memory. */
static double mean_last_half(const struct dem_run *r)
{
    double *t = malloc((r->n_obs ? r->n_obs : 1) * sizeof *t);
    double *z = malloc((r->n_obs ? r->n_obs : 1) * sizeof *z);
    double m = NAN;
    if (t && z) {
        for (size_t i = 0; i < r->n_obs; i++) {
            t[i] = r->obs[i].time;
            z[i] = r->obs[i].intruder_z;
        }
        m = dem_rise_mean_last_half(t, z, r->n_obs);
    }
    free(t);
    free(z);
    return m;
}

void dem_run_get_summary(const struct dem_run *r, struct dem_run_summary *s)
{
    memset(s, 0, sizeof *s);
    struct dem_rise_result rr;
    dem_rise_get(&r->rise, &rr);
    dem_rise_to_summary(&rr, mean_last_half(r), s);
    for (int j = 0; j < DEM_N_TEST_PHASES; j++)
        s->test_phase[j] = fmod(r->scene.stop.test_phase + j * 0.5 * M_PI, 2 * M_PI);
    s->bed_depth = r->bed_depth;
    s->bed_surface = r->bed_surface;
    s->wall_seconds = r->wall_before + dem_monotonic_seconds() - r->wall_start;
    s->steps = dem_world_step_count(r->w) - r->step0;
    s->cycles = cycle_of(r, shake_time(r));
    s->particle_steps_per_second =
        s->wall_seconds > 0 ? (double)s->steps * (double)r->w->p.n / s->wall_seconds : 0;
    snprintf(s->stopped_by, sizeof s->stopped_by, "%s", r->stopped_by);
}

/* Append to the message (printf-style), keeping its status. */
__attribute__((format(printf, 2, 3))) static void append_note(struct dem_error *err,
                                                              const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dem_error_vappend(err, err->status, fmt, ap);
    va_end(ap);
}

/* After a failure that stops the run: where it can be resumed from. */
static void append_resume_hint(const struct dem_run *r, struct dem_error *err)
{
    if (r->have_ckpt && access(r->checkpoint, R_OK) == 0)
        append_note(err,
                    "; the run is kept up to cycle %.2f in %s: free some space and "
                    "continue with regolith run --resume %s",
                    r->ckpt_cycle, r->checkpoint, r->checkpoint);
    else
        append_note(err, "; no checkpoint of this run was written yet");
}

/* ------------------------------------------------------------------- the run file ----- */

/* Snapshot k from the spool: its step and time, and one element's rows. */
static int spool_frame(void *ctx, uint64_t k, enum dem_runfile_element which, int64_t *step,
                       double *time, double (*rows)[3])
{
    struct dem_run *r = ctx;
    size_t n = r->w->p.n;
    long off = (long)(k * snap_record_size(r));
    double head[2];
    if (fseek(r->spool, off, SEEK_SET) || fread(head, sizeof head, 1, r->spool) != 1 ||
        fseek(r->spool, off + (long)(sizeof head + (size_t)which * 3 * n * sizeof(double)),
              SEEK_SET) ||
        fread(rows, 3 * sizeof(double), n, r->spool) != n)
        return -1;
    *step = (int64_t)head[0];
    *time = head[1];
    return 0;
}

/* The run file (dem_runfile_write) of everything the run has. */
static enum dem_status write_run_file(struct dem_run *r, struct dem_error *err)
{
    if (fflush(r->spool)) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot write the snapshot spool: %s",
                             r->spool_path, strerror(errno));
    }
    struct dem_run_summary sm;
    dem_run_get_summary(r, &sm);
    struct dem_runfile_content c = {
        .scene = &r->scene, .derived = &r->d, .particles = dem_world_particles(r->w),
        .obs = r->obs, .n_obs = r->n_obs, .n_snapshots = r->n_snap, .frame = spool_frame,
        .frame_ctx = r, .summary = &sm, .bed = r->have_bed ? &r->bed : NULL};
    return dem_runfile_write(r->output, &c, err);
}

/* The run file of a finished run; then the run is safe in it, and the spool and checkpoints
 * are no longer needed. */
static enum dem_status write_output(struct dem_run *r, struct dem_error *err)
{
    enum dem_status st = write_run_file(r, err);
    if (st)
        return st;
    remove(r->spool_path);
    char ck[DEM_PATH_EXT_LEN + 8];
    snprintf(ck, sizeof ck, "%s", r->checkpoint);
    remove(ck);
    size_t cl = strlen(ck);
    strncat(ck, ".prev", sizeof ck - cl - 1);
    remove(ck);
    ck[cl] = 0; /* a checkpoint write that was killed half-way leaves its temporary file */
    strncat(ck, ".tmp", sizeof ck - cl - 1);
    remove(ck);
    return DEM_OK;
}

/* The engine stopped the run with an error (a fatal overlap, a non-finite particle): the run
 * file is written with what the run had, the state at the error (possibly part-way into the
 * failed step, dem_world_advance) as its last observation and, when snapshots are on, its
 * last snapshot; stopped_by is "error: " and the engine's message. The last checkpoint and
 * the spool it needs are kept (resuming it repeats the run up to the error); without a
 * checkpoint the spool goes, the run file holding its snapshots. Returns the engine's status
 * with the message in err. */
static enum dem_status stop_on_error(struct dem_run *r, enum dem_status st, struct dem_error *err)
{
    struct dem_error werr = {0};
    snprintf(r->stopped_by, sizeof r->stopped_by, DEM_STOPPED_BY_ERROR "%s", dem_world_error(r->w));
    dem_error_set(err, st, "%s", dem_world_error(r->w));
    if (record(r, r->scene.output.snapshot_every > 0, &werr) || write_run_file(r, &werr)) {
        append_note(err, "; the run file could not be written either (%s)", werr.message);
        append_resume_hint(r, err);
        return st;
    }
    append_note(err, "; the run up to this error is in %s", r->output);
    if (r->have_ckpt && access(r->checkpoint, R_OK) == 0)
        append_note(err, ", its last checkpoint (cycle %.2f) in %s", r->ckpt_cycle, r->checkpoint);
    else
        remove(r->spool_path);
    return st;
}

/* --------------------------------------------------------------------- the loop ----- */

/* Steps that can surely be taken before the clock reaches time t_event (2 steps of margin for
 * the rounding of the accumulated clock); at least 1. */
static uint64_t steps_before(const struct dem_run *r, double t_event)
{
    double left = (t_event - shake_time(r)) / r->d.dt;
    return left > 3 ? (uint64_t)floor(left) - 2 : 1;
}

/* How many steps the loop may take in one dem_world_advance: up to the next step at which
 * anything is looked at (an observation, which also feeds the surfacing tests, a progress
 * report, a snapshot or the end). Between those steps the loop would only have stepped, so the
 * run is the same bits whatever the chunks (the engine's steps do not depend on them). */
static uint64_t chunk_steps(const struct dem_run *r, uint64_t done, uint64_t K, uint64_t every)
{
    uint64_t n = r->planned - done;
    n = n < K - done % K ? n : K - done % K;
    if (r->o.progress)
        n = n < every - done % every ? n : every - done % every;
    if (r->scene.output.snapshot_every > 0) {
        uint64_t m = steps_before(r, (r->next_snap_cycle - 1e-12) * r->d.period);
        n = m < n ? m : n;
    }
    return n;
}

const char *dem_run_error(const struct dem_run *r)
{
    return r ? dem_error_message(r->err) : "no run (out of memory)";
}

enum dem_status dem_run_execute(struct dem_run *r)
{
    struct dem_error *err = r->err;
    dem_error_clear(err);
    uint64_t K = r->d.observe_every;
    uint64_t every = r->o.progress_every ? r->o.progress_every : 2000;
    double ckpt_min = r->o.checkpoint_minutes >= 0 ? r->o.checkpoint_minutes
                                                   : r->scene.output.checkpoint_minutes;
    double snap_every = r->scene.output.snapshot_every;
    enum dem_status st = DEM_OK;
    for (;;) {
        uint64_t done = dem_world_step_count(r->w) - r->step0;
        if (done >= r->planned) {
            snprintf(r->stopped_by, sizeof r->stopped_by, "%s", r->o.steps ? "steps" : "cycles");
            break;
        }
        if (r->scene.stop.on_surface && dem_rise_settled(&r->rise)) {
            snprintf(r->stopped_by, sizeof r->stopped_by, "surfaced");
            break;
        }
        uint64_t n = chunk_steps(r, done, K, every);
        if ((st = dem_world_advance(r->w, n)))
            return stop_on_error(r, st, err);
        done += n;
        double cyc = cycle_of(r, shake_time(r));
        int snap = snap_every > 0 && cyc >= r->next_snap_cycle - 1e-12;
        if (snap)
            while (r->next_snap_cycle <= cyc + 1e-12)
                r->next_snap_cycle += snap_every;
        if (done % K == 0 || snap) {
            if (record(r, snap, err)) {
                append_resume_hint(r, err);
                return DEM_ERR_IO;
            }
            int due = (ckpt_min > 0 && dem_monotonic_seconds() - r->last_ckpt_wall > 60 * ckpt_min) ||
                      (r->o.checkpoint_steps &&
                       dem_world_step_count(r->w) - r->last_ckpt_step >= r->o.checkpoint_steps);
            if (due && (st = dem_run_checkpoint_into(r, err))) {
                append_resume_hint(r, err);
                return st;
            }
        }
        if (r->o.progress && done % every == 0) {
            struct dem_run_summary sm;
            dem_run_get_summary(r, &sm);
            double wall = dem_monotonic_seconds() - r->wall_start;
            double rate = wall > 0 ? (double)sm.steps * (double)r->w->p.n / wall : 0;
            const struct dem_observation *o = &r->obs[r->n_obs - 1];
            struct dem_progress pr = {
                .phase = "shake", .time = shake_time(r),
                .fraction = (double)done / (double)r->planned, .cycle = cyc, .rate = rate,
                .eta = rate > 0 ? (double)(r->planned - done) * (double)r->w->p.n / rate : NAN,
                .intruder_z = o->intruder_z, .v_rms = NAN, .rise_cycle = r->rise.r.rise_cycle,
                .step = dem_world_step_count(r->w) - r->step0};
            if (r->o.progress(r->o.ctx, &pr)) {
                /* everything this step does (tests, observation, snapshot) is done: the state
                 * checkpointed here resumes into exactly the uninterrupted run */
                if ((st = dem_run_checkpoint_into(r, err))) {
                    append_resume_hint(r, err);
                    return st;
                }
                return dem_error_set(err, DEM_INTERRUPTED,
                                     "interrupted at cycle %.2f; resume with --resume %s", cyc,
                                     r->checkpoint);
            }
        }
    }
    /* the final state is always an observation, and a snapshot when snapshots are on */
    uint64_t final_step = dem_world_step_count(r->w) - r->step0;
    int need_obs = r->n_obs == 0 || r->obs[r->n_obs - 1].step != final_step;
    int need_snap = snap_every > 0 && r->last_snap_step != final_step;
    /* a run that stops on surfacing stops at an observation (the rise detector decides on
     * observations), which must not be taken twice: the series' cycles increase strictly */
    if (need_obs ? record(r, need_snap, err) : need_snap ? snapshot_only(r, err) : 0)
        return DEM_ERR_IO;
    r->finished = 1;
    /* The finished state is checkpointed before the run file is written, so that a run file
     * that cannot be written (a full disk) loses nothing: resuming this checkpoint only writes
     * the file. Its failure alone is not fatal (the file may still fit). */
    struct dem_error cerr = {0};
    enum dem_status cst = dem_run_checkpoint_into(r, &cerr);
    st = write_output(r, err);
    if (st && cst == DEM_OK)
        append_note(err,
                    "; the finished run is kept in its checkpoint: free some space "
                    "and run regolith run --resume %s to write the file",
                    r->checkpoint);
    else if (st) {
        append_note(err, "; the final checkpoint could not be written either (%s)", cerr.message);
        append_resume_hint(r, err);
    }
    return st;
}

const char *dem_run_output_path(const struct dem_run *r)
{
    return r->output;
}
