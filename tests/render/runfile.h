/* SPDX-License-Identifier: MIT
 * Writes a run file with core's own writer (dem_runfile_write, the one `regolith run` uses) from
 * made-up data, for the render tests and the frame-rate benchmark: the given snapshots, and
 * every observable sampled every steps_per_obs steps with snapshots every obs_per_frame
 * observations, so that a reader matching container_z to a snapshot by index instead of by step
 * would get it wrong. The container shakes as z = A sin(omega t). Then, to test the reader's
 * messages and its reading of older files, the file is altered with the HDF5 C API: `omit`
 * deletes one part, an unknown `kind` replaces the container kind, and vlen_strings = 0
 * rewrites the string attributes the renderer reads as fixed-length strings (files written
 * before issue 13). */
#ifndef REGOLITH_TEST_RENDER_RUNFILE_H
#define REGOLITH_TEST_RENDER_RUNFILE_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "dem_runfile.h"

enum { OMIT_NONE = 0, OMIT_CONTAINER_Z = 1, OMIT_LAYER = 2, OMIT_CONTAINER_KIND = 4 };

struct runfile_spec {
    size_t n, n_frames;
    size_t obs_per_frame;   /* observations per snapshot interval */
    int64_t steps_per_obs;
    double dt;              /* [s] time step */
    const double *pos;      /* [F][N][3] cm */
    const double *vel;      /* [F][N][3] cm/s */
    const double *radius;   /* [N] cm */
    const int32_t *species; /* [N] */
    const int32_t *layer;   /* [N] */
    const char *kind;       /* container kind; NULL = "cylinder" */
    double container_radius, floor_z, amplitude, omega; /* cm, cm, cm, rad/s; a box is
                                                         * 2R x 2R, a bowl has radius 4R */
    int vlen_strings;       /* string attributes as written (else rewritten fixed-length) */
    unsigned omit;
};

static int runfile_frame(void *ctx, uint64_t k, enum dem_runfile_element which, int64_t *step,
                         double *time, double (*rows)[3])
{
    const struct runfile_spec *s = ctx;
    *step = (int64_t)(k * s->obs_per_frame) * s->steps_per_obs;
    *time = (double)*step * s->dt;
    const double *src = which == DEM_RUNFILE_POSITION   ? s->pos
                        : which == DEM_RUNFILE_VELOCITY ? s->vel
                                                        : NULL;
    for (size_t i = 0; i < s->n; i++)
        for (int c = 0; c < 3; c++)
            rows[i][c] = src ? src[(k * s->n + i) * 3 + c] : 0.0;
    return 0;
}

/* Replace a string attribute by a fixed-length one of the same text. */
static int runfile_fixed_string(hid_t file, const char *obj, const char *name, const char *text)
{
    hid_t o = H5Oopen(file, obj, H5P_DEFAULT);
    if (o < 0)
        return -1;
    H5Adelete(o, name);
    hid_t t = H5Tcopy(H5T_C_S1), sp = H5Screate(H5S_SCALAR);
    H5Tset_size(t, strlen(text) + 1);
    hid_t a = H5Acreate2(o, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int bad = a < 0 || H5Awrite(a, t, text) < 0;
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    H5Oclose(o);
    return bad ? -1 : 0;
}

/* Returns 0 on success. */
static int runfile_write(const char *path, const struct runfile_spec *s)
{
    const double pi = acos(-1.0);
    size_t n = s->n, f = s->n_frames, k = (f - 1) * s->obs_per_frame + 1;
    const char *kind = s->kind ? s->kind : "cylinder";
    struct dem_scene sc;
    dem_scene_defaults(&sc);
    snprintf(sc.name, sizeof sc.name, "run");
    sc.container.kind = !strcmp(kind, "box")     ? DEM_CONTAINER_BOX
                        : !strcmp(kind, "bowl")  ? DEM_CONTAINER_BOWL
                        : !strcmp(kind, "floor") ? DEM_CONTAINER_FLOOR
                                                 : DEM_CONTAINER_CYLINDER;
    sc.container.radius = s->container_radius;
    sc.container.size_x = sc.container.size_y = 2.0 * s->container_radius;
    sc.container.bowl_radius = 4.0 * s->container_radius;
    struct dem_scene_derived d = {.a_g = 980, .amplitude = s->amplitude, .omega = s->omega,
                                  .dt = s->dt, .period = 2 * pi / s->omega,
                                  .observe_every = (uint64_t)s->steps_per_obs};
    double(*x)[4] = calloc(n, sizeof *x);
    double *mass = malloc(n * sizeof *mass);
    uint64_t *id = malloc(n * sizeof *id);
    uint32_t *tags = malloc(n * sizeof *tags);
    struct dem_observation *obs = calloc(k, sizeof *obs);
    int rc = -1;
    if (!x || !mass || !id || !tags || !obs)
        goto out;
    for (size_t i = 0; i < n; i++) {
        x[i][3] = s->radius[i];
        id[i] = i;
        tags[i] = s->species[i] == 1 ? DEM_TAG_INTRUDER : 0;
        mass[i] = 2.6 * 4.0 / 3.0 * pi * pow(s->radius[i], 3);
    }
    for (size_t i = 0; i < k; i++) {
        struct dem_observation *o = &obs[i];
        o->step = (uint64_t)i * (uint64_t)s->steps_per_obs;
        o->time = (double)o->step * s->dt;
        double wt = s->omega * o->time;
        o->cycle = wt / (2 * pi);
        o->phase = fmod(wt, 2 * pi);
        o->container_z = s->amplitude * sin(wt);
        o->container_vz = s->amplitude * s->omega * cos(wt);
        o->intruder_z = o->median_small_z = o->kinetic_energy = 1.0 + 0.01 * (double)i;
        o->top_layer_z = o->bottom_layer_z = 1.0 + 0.01 * (double)i;
        o->surfaced = 0.0;
        o->max_overlap_ratio = 1e-3;
    }
    struct dem_run_summary sm = {.rise_cycle = NAN, .bed_depth = 5, .bed_surface = 5};
    snprintf(sm.stopped_by, sizeof sm.stopped_by, "cycles");
    struct dem_runfile_content c = {
        .scene = &sc, .derived = &d,
        .particles = {.n = n, .x = (const double(*)[4])x, .mass = mass, .id = id, .tags = tags,
                      .layer = s->layer},
        .obs = obs, .n_obs = k, .n_snapshots = f, .frame = runfile_frame,
        .frame_ctx = (void *)s, .summary = &sm};
    struct dem_error err = {0};
    if (dem_runfile_write(path, &c, &err)) {
        fprintf(stderr, "runfile_write: %s\n", err.message);
        goto out;
    }
    /* the alterations */
    hid_t file = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0)
        goto out;
    int bad = 0;
    if (s->omit & OMIT_CONTAINER_Z)
        bad |= H5Ldelete(file, "/observables/container_z", H5P_DEFAULT) < 0;
    if (s->omit & OMIT_LAYER)
        bad |= H5Ldelete(file, "/particles/all/layer", H5P_DEFAULT) < 0;
    if (s->omit & OMIT_CONTAINER_KIND)
        bad |= H5Adelete_by_name(file, "/parameters/container", "kind", H5P_DEFAULT) < 0;
    else if (strcmp(kind, "cylinder") && sc.container.kind == DEM_CONTAINER_CYLINDER)
        bad |= runfile_fixed_string(file, "/parameters/container", "kind", kind); /* unknown */
    if (!s->vlen_strings) {
        if (!(s->omit & OMIT_CONTAINER_KIND))
            bad |= runfile_fixed_string(file, "/parameters/container", "kind", kind);
        bad |= runfile_fixed_string(file, "/parameters/scene", "name", "run");
    }
    rc = H5Fclose(file) < 0 || bad ? -1 : 0;
out:
    free(x);
    free(mass);
    free(id);
    free(tags);
    free(obs);
    return rc;
}

#endif
