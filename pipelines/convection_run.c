/* SPDX-License-Identifier: MIT
 * The convection pattern of one run file (issue 14), read through the run file's reader
 * (dem_runfile.h): every snapshot's positions, species and layer, each snapshot's cycle and
 * floor height from the observables cycle and container_z at the same step (a snapshot is always
 * taken on an observation step), and the container from the run's scene: R is the cylinder's
 * radius, the bowl's rim radius sqrt(R_b^2 - cap^2) (the cylinder above its rim; R_b for a closed
 * sphere), half the smaller side of a box; a floor alone has no axis and is not measured.
 * scaling_convection_measure does the rest (its bands and statistics are documented in
 * scaling/convection.c). `regolith scaling convection RUN.h5 [-o DIR]` prints the numbers and
 * writes DIR/convection.png. `regolith run` and the sweep's workers keep the numbers in the
 * finished run file's /summary/convection (pc_convection_store: measured here, written by core's
 * dem_runfile_put_summary_group, which copies the file, adds the group and renames the copy
 * over it); `regolith info` prints them and `regolith sweep collect` tabulates them from there,
 * or measure the snapshots when a run file made before has no such group. */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "commands.h"
#include "convection_run.h"
#include "dem.h"
#include "dem_runfile.h"
#include "pipeline_util.h"

void pc_convection_free(struct pc_convection *p)
{
    free(p->cycle);
    free(p->mixing);
    p->cycle = p->mixing = NULL;
}

/* The container's R (cylinder radius, the bowl's rim, half a box's smaller side) and d_s from
 * the run's scene, with at least two snapshots: 0, or -1 with out->why set. */
static int scene_of(const char *path, struct pc_convection *out, double *d_s)
{
    struct dem_run_file_info info;
    char *text = NULL;
    struct dem_error err = {0};
    if (dem_run_file_read(path, &info, &text, &err)) {
        snprintf(out->why, sizeof out->why, "%.500s", err.message);
        return -1;
    }
    struct dem_scene s;
    enum dem_status st = text ? dem_scene_load_string(&s, text, path, &err) : DEM_ERR_FORMAT;
    free(text);
    if (st) {
        snprintf(out->why, sizeof out->why, "%.200s: its scene does not load", path);
        return -1;
    }
    double R = NAN;
    switch (s.container.kind) {
    case DEM_CONTAINER_CYLINDER:
        R = s.container.radius;
        break;
    case DEM_CONTAINER_BOWL: {
        double rb = s.container.bowl_radius, cap = s.container.bowl_cap;
        R = cap < rb ? sqrt(rb * rb - cap * cap) : rb;
        break;
    }
    case DEM_CONTAINER_BOX:
        R = 0.5 * fmin(s.container.size_x, s.container.size_y);
        break;
    case DEM_CONTAINER_FLOOR:
        snprintf(out->why, sizeof out->why, "a floor alone has no axis or wall");
        return -1;
    }
    out->container_radius = R;
    *d_s = s.particles.diameter;
    if (info.n_snapshots < 2) {
        snprintf(out->why, sizeof out->why, "%llu snapshot(s): needs two at the same phase",
                 (unsigned long long)info.n_snapshots);
        return -1;
    }
    return 0;
}

/* each snapshot's cycle (into out->cycle) and floor height from the observation at its step
 * (both series in step order): 0, or -1 with out->why set */
static int frames_of(const char *path, const int64_t *step, size_t F,
                     const struct dem_runfile_series *cyc, const struct dem_runfile_series *cz,
                     struct pc_convection *out, double *floor_z)
{
    size_t j = 0;
    for (size_t k = 0; k < F; k++) {
        while (j < cyc->n && cyc->step[j] < step[k])
            j++;
        if (j == cyc->n || cyc->step[j] != step[k]) {
            snprintf(out->why, sizeof out->why,
                     "%.200s: snapshot %zu (step %lld) has no observation", path, k,
                     (long long)step[k]);
            return -1;
        }
        out->cycle[k] = cyc->value[j];
        floor_z[k] = cz->value[j];
    }
    return 0;
}

int pc_convection_of_run(const char *path, struct pc_convection *out)
{
    memset(out, 0, sizeof *out);
    double d_s = NAN;
    if (scene_of(path, out, &d_s))
        return -1;
    const double R = out->container_radius;
    struct dem_error err = {0};
    /* through the run file's reader (dem_runfile.h): the layout is its business */
    struct dem_runfile *f = NULL;
    if (dem_runfile_open(&f, path, &err)) {
        snprintf(out->why, sizeof out->why, "%.500s", err.message);
        return -1;
    }
    struct dem_runfile_particles pp = {0};
    struct dem_runfile_series cyc = {0}, cz = {0};
    int64_t *step = NULL;
    double *time = NULL, *x = NULL, *floor_z = NULL;
    size_t F = 0, N = 0;
    int rc = -1, bad = dem_runfile_read_particles(f, &pp) ||
                       dem_runfile_snapshots(f, &step, &time, &F) ||
                       dem_runfile_observable(f, "cycle", &cyc) ||
                       dem_runfile_observable(f, "container_z", &cz) || cz.n != cyc.n;
    N = pp.n;
    if (!bad) {
        x = malloc((F && N ? F * N : 1) * 3 * sizeof *x);
        floor_z = malloc((F ? F : 1) * sizeof *floor_z);
        out->cycle = malloc((F ? F : 1) * sizeof *out->cycle);
        out->mixing = malloc((F ? F : 1) * sizeof *out->mixing);
        bad = !x || !floor_z || !out->cycle || !out->mixing || !pp.layer;
    }
    for (size_t k = 0; k < F && !bad; k++)
        bad = dem_runfile_snapshot(f, DEM_RUNFILE_POSITION, k, N, (double(*)[3])(x + 3 * N * k)) !=
              DEM_OK;
    if (bad) {
        snprintf(out->why, sizeof out->why, "%.500s",
                 dem_runfile_error(f)[0] ? dem_runfile_error(f)
                                         : "snapshots or observables missing or of "
                                           "inconsistent sizes");
        goto done;
    }
    if (frames_of(path, step, F, &cyc, &cz, out, floor_z))
        goto done;
    struct scaling_snapshots sn = {.n_frames = F,
                                   .n_particles = N,
                                   .cycle = out->cycle,
                                   .position = x,
                                   .floor_z = floor_z,
                                   .species = pp.species,
                                   .layer = pp.layer,
                                   .axis = {0, 0},
                                   .container_radius = R,
                                   .d_s = d_s};
    struct dem_error e = {0};
    if (scaling_convection_measure(&sn, NULL, &out->c, out->mixing, &e)) {
        snprintf(out->why, sizeof out->why, "%.250s", e.message);
        goto done;
    }
    if (out->c.n_intervals == 0) {
        snprintf(out->why, sizeof out->why, "no two snapshots a whole number of cycles apart "
                                            "(from cycle 1 on)");
        goto done;
    }
    out->n_frames = F;
    out->first_cycle = out->cycle[0];
    out->final_cycle = out->cycle[F - 1];
    out->have = 1;
    rc = 0;
done:
    free(x);
    free(step);
    free(time);
    free(floor_z);
    dem_runfile_particles_free(&pp);
    dem_runfile_series_free(&cyc);
    dem_runfile_series_free(&cz);
    dem_runfile_close(f);
    if (rc)
        pc_convection_free(out);
    return rc;
}

/* /summary/convection: the attribute names and the fields they hold, in one table for the
 * writer and the reader. The reader needs every one: a group written before issue 22 (band
 * speeds not yet relative to the bed's own motion) lacks v_bed_cm_cycle, so its numbers are
 * not taken, the snapshots are measured again. */
#define PC_F(name, field)                                                                          \
    {                                                                                              \
        name, offsetof(struct pc_convection, field)                                                \
    }
static const struct {
    const char *name;
    size_t offset;
} pc_fields[] = {
    PC_F("container_radius_cm", container_radius),
    PC_F("first_cycle", first_cycle),
    PC_F("final_cycle", final_cycle),
    PC_F("cycles_covered", c.cycles_covered),
    PC_F("axis_band_r_max_cm", c.axis_r1),
    PC_F("wall_band_r_min_cm", c.wall_r0),
    PC_F("v_axis_cm_cycle", c.v_axis),
    PC_F("v_axis_se_cm_cycle", c.v_axis_se),
    PC_F("v_wall_cm_cycle", c.v_wall),
    PC_F("v_wall_se_cm_cycle", c.v_wall_se),
    PC_F("convection_cm_cycle", c.convection),
    PC_F("convection_se_cm_cycle", c.convection_se),
    PC_F("v_bed_cm_cycle", c.v_bed),
    PC_F("v_bed_se_cm_cycle", c.v_bed_se),
    PC_F("convection_abs_cm_cycle", c.convection_abs),
    PC_F("convection_abs_se_cm_cycle", c.convection_abs_se),
    PC_F("mixing_first", c.mixing_first),
    PC_F("mixing_final", c.mixing_final),
    PC_F("mixing_half_cycle", c.mixing_half_cycle),
};
#define PC_N_FIELDS (sizeof pc_fields / sizeof pc_fields[0])

int pc_convection_store(const char *path, struct pc_convection *out, struct dem_error *err)
{
    struct pc_convection p;
    if (pc_convection_of_run(path, &p)) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s", p.why);
        return 0;
    }
    const char *names[PC_N_FIELDS + 1];
    double values[PC_N_FIELDS + 1] = {0};
    for (size_t i = 0; i < PC_N_FIELDS; i++) {
        names[i] = pc_fields[i].name;
        memcpy(&values[i], (const char *)&p + pc_fields[i].offset, sizeof(double));
    }
    names[PC_N_FIELDS] = "intervals";
    values[PC_N_FIELDS] = (double)p.c.n_intervals;
    struct dem_error e = {0};
    enum dem_status st = dem_runfile_put_summary_group(
        path, "convection", PC_N_FIELDS + 1, names, values,
        "the convection pattern and layer mixing, measured from this file's snapshots after the "
        "run by regolith (pipelines/convection_run.c, scaling_convection_measure): band speeds "
        "relative to the bed's own vertical motion (v_bed), the _abs values without it",
        &e);
    if (st) {
        dem_error_copy(err, &e);
        pc_convection_free(&p);
        return -1;
    }
    if (out)
        *out = p;
    else
        pc_convection_free(&p);
    return 1;
}

int pc_convection_of_summary(const char *path, struct pc_convection *out)
{
    memset(out, 0, sizeof *out);
    struct dem_runfile *f = NULL;
    if (dem_runfile_open(&f, path, NULL))
        return -1;
    const char *names[PC_N_FIELDS + 1];
    double values[PC_N_FIELDS + 1] = {0};
    for (size_t i = 0; i < PC_N_FIELDS; i++)
        names[i] = pc_fields[i].name;
    names[PC_N_FIELDS] = "intervals";
    int bad = dem_runfile_summary_group(f, "convection", PC_N_FIELDS + 1, names, values) != DEM_OK;
    dem_runfile_close(f);
    double n_int = values[PC_N_FIELDS];
    if (bad || !(n_int >= 1)) {
        memset(out, 0, sizeof *out);
        snprintf(out->why, sizeof out->why, "no /summary/convection");
        return -1;
    }
    for (size_t i = 0; i < PC_N_FIELDS; i++)
        memcpy((char *)out + pc_fields[i].offset, &values[i], sizeof(double));
    out->c.n_intervals = (size_t)n_int;
    out->have = 1;
    out->from_summary = 1;
    return 0;
}

int pc_convection_read(const char *path, struct pc_convection *out)
{
    if (!pc_convection_of_summary(path, out))
        return 0;
    return pc_convection_of_run(path, out);
}

/* "0.123 ± 0.045" or "nan" */
static const char *pm(char *buf, size_t len, double v, double se)
{
    if (!isfinite(v))
        snprintf(buf, len, "n/a");
    else if (isfinite(se))
        snprintf(buf, len, "%.3g ± %.2g", v, se);
    else
        snprintf(buf, len, "%.3g", v);
    return buf;
}

static const char *verdict(const struct scaling_convection *c)
{
    if (!isfinite(c->convection) || !isfinite(c->convection_se))
        return "undetermined (fewer than two intervals)";
    if (fabs(c->convection) <= 2 * c->convection_se)
        return "no convection measured (|axis - wall| <= 2 se)";
    return c->convection > 0 ? "up at the axis, down at the wall"
                             : "down at the axis, up at the wall (reversed)";
}

static void print_of(const struct pc_convection *p)
{
    const struct scaling_convection *c = &p->c;
    char a[64], b[64], d[64];
    printf("convection (same-phase snapshots, %zu intervals over %.4g cycles; %s): axis - "
           "wall %s cm/cycle: %s\n",
           c->n_intervals, c->cycles_covered,
           p->from_summary ? "from /summary/convection" : "measured now from the snapshots",
           pm(d, sizeof d, c->convection, c->convection_se), verdict(c));
    printf("  small spheres' net vertical displacement per cycle relative to the bed's own "
           "motion: axis band r < %.3g cm %s, wall band r > %.3g cm %s\n",
           c->axis_r1, pm(a, sizeof a, c->v_axis, c->v_axis_se), c->wall_r0,
           pm(b, sizeof b, c->v_wall, c->v_wall_se));
    printf("  the bed's own motion (mean of all small spheres) %s cm/cycle; without removing it "
           "axis - wall %s\n",
           pm(a, sizeof a, c->v_bed, c->v_bed_se),
           pm(b, sizeof b, c->convection_abs, c->convection_abs_se));
    printf("layer mixing 1 - |Spearman rho(layer, height)|: %.3f at cycle %.4g, %.3f at cycle "
           "%.4g",
           c->mixing_first, p->first_cycle, c->mixing_final, p->final_cycle);
    if (isfinite(c->mixing_half_cycle))
        printf("; first >= 0.5 at cycle %.4g\n", c->mixing_half_cycle);
    else
        printf("; never >= 0.5\n");
}

void pc_convection_print(const char *path)
{
    struct pc_convection p;
    if (pc_convection_read(path, &p)) {
        printf("convection: not measured (%s)\n", p.why);
        return;
    }
    print_of(&p);
    pc_convection_free(&p);
}

static void num(cJSON *o, const char *name, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, name, v);
    else
        cJSON_AddNullToObject(o, name);
}

void pc_convection_json(const char *path, void *cjson_object)
{
    cJSON *o = cjson_object, *c = cJSON_CreateObject();
    struct pc_convection p;
    if (pc_convection_read(path, &p)) {
        cJSON_AddNullToObject(c, "intervals");
        cJSON_AddStringToObject(c, "not_measured", p.why);
    } else {
        const struct scaling_convection *v = &p.c;
        cJSON_AddNumberToObject(c, "intervals", (double)v->n_intervals);
        num(c, "axis_band_r_max_cm", v->axis_r1);
        num(c, "wall_band_r_min_cm", v->wall_r0);
        num(c, "v_axis_cm_per_cycle", v->v_axis);
        num(c, "v_axis_se_cm_per_cycle", v->v_axis_se);
        num(c, "v_wall_cm_per_cycle", v->v_wall);
        num(c, "v_wall_se_cm_per_cycle", v->v_wall_se);
        num(c, "axis_minus_wall_cm_per_cycle", v->convection);
        num(c, "axis_minus_wall_se_cm_per_cycle", v->convection_se);
        num(c, "v_bed_cm_per_cycle", v->v_bed);
        num(c, "v_bed_se_cm_per_cycle", v->v_bed_se);
        num(c, "axis_minus_wall_abs_cm_per_cycle", v->convection_abs);
        num(c, "mixing_first", v->mixing_first);
        num(c, "mixing_final", v->mixing_final);
        num(c, "mixing_half_cycle", v->mixing_half_cycle);
        cJSON_AddStringToObject(c, "verdict", verdict(v));
        cJSON_AddStringToObject(c, "source", p.from_summary ? "summary" : "snapshots");
        pc_convection_free(&p);
    }
    cJSON_AddItemToObject(o, "convection", c);
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: regolith scaling convection RUN.h5 [-o DIR]\n\n"
            "The convection pattern of one run, from its snapshots: the net vertical\n"
            "displacement per cycle of small spheres between snapshots a whole number of cycles\n"
            "apart, relative to the bed's own vertical motion (compaction, lift: the order-\n"
            "preserving map of the heights at one snapshot onto the next's), in the axis band\n"
            "(r < R/2), the wall band (r > R - 2 d_s) and five rings, axis - wall with its\n"
            "standard error over the intervals, and the mixing index 1 - |Spearman rho(initial\n"
            "layer, height)| at every snapshot. Writes DIR/convection.png (default DIR:\n"
            "results/scaling-convection).\n\n"
            "options:\n  -o, --output DIR  folder of the figure\n  -h, --help        this help\n"
            "\nexample:\n  regolith scaling convection results/quick.h5 -o results\n"
            "\nexit codes: 0 ok, 1 the run cannot be measured or the figure not written,\n"
            "2 usage error\n");
}

int cmd_scaling_convection(int argc, char **argv)
{
    const char *run = NULL, *dir = "results/scaling-convection";
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return EXIT_OK;
        }
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (i + 1 >= argc || !argv[i + 1][0]) {
                fprintf(stderr, "regolith scaling convection: %s needs a folder\n", a);
                return EXIT_USAGE;
            }
            dir = argv[++i];
        } else if (!strncmp(a, "--output=", 9) && a[9]) {
            dir = a + 9;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "regolith scaling convection: unknown option '%s'; see regolith "
                            "scaling convection --help\n", a);
            return EXIT_USAGE;
        } else if (run) {
            fprintf(stderr, "regolith scaling convection: one run file at a time\n");
            return EXIT_USAGE;
        } else {
            run = a;
        }
    }
    if (!run) {
        fprintf(stderr, "regolith scaling convection: no run file given; see regolith scaling "
                        "convection --help\n");
        return EXIT_USAGE;
    }
    if (pipeline_file_kind(run) != PIPELINE_FILE_RUN) {
        fprintf(stderr, "regolith scaling convection: %s is not a regolith run file\n", run);
        return EXIT_USAGE;
    }
    struct pc_convection p;
    if (pc_convection_of_run(run, &p)) {
        fprintf(stderr, "regolith scaling convection: %s: not measured: %s\n", run, p.why);
        return EXIT_RUN_ERROR;
    }
    print_of(&p);
    const struct scaling_convection *c = &p.c;
    printf("rings (r from - to [cm]: cm/cycle ± se):");
    for (unsigned b = 0; b < c->n_bins; b++)
        printf(" %.3g-%.3g: %.3g ± %.2g;", c->bin_lo[b], c->bin_hi[b], c->bin_v[b], c->bin_se[b]);
    printf("\n");
    if (pipeline_make_dirs(dir)) {
        fprintf(stderr, "regolith scaling convection: cannot create %s: %s\n", dir,
                strerror(errno));
        pc_convection_free(&p);
        return EXIT_RUN_ERROR;
    }
    char png[PIPELINE_PATH_EXT], title[128];
    if (dem_format(png, sizeof png, "%s/convection.png", dir)) {
        fprintf(stderr, "regolith scaling convection: %.200s...: path too long\n", dir);
        pc_convection_free(&p);
        return EXIT_USAGE;
    }
    const char *base = strrchr(run, '/');
    snprintf(title, sizeof title, "Vertical transport, %.100s", base ? base + 1 : run);
    struct dem_error e = {0};
    int rc = EXIT_OK;
    if (scaling_plot_convection(png, 0, 0, c, p.cycle, p.mixing, p.n_frames, title, &e)) {
        fprintf(stderr, "regolith scaling convection: %s\n", e.message);
        rc = EXIT_RUN_ERROR;
    } else {
        printf("figure: %s\n", png);
    }
    pc_convection_free(&p);
    return rc;
}
