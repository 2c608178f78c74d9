/* SPDX-License-Identifier: MIT
 * Writes a run file laid out as core/README.md documents it (H5MD 1.1), with the HDF5 C API, for
 * the render tests and the frame-rate benchmark: /h5md (version, author, creator),
 * /particles/all/{box, position, velocity, angular_velocity, id, species, radius, mass, layer},
 * /observables/<name>/{step, time, value} for every documented observable, /parameters (program
 * version, seed, scene text, container and shaking groups). Observations are taken every
 * steps_per_obs steps and snapshots every obs_per_frame observations, so that a reader matching
 * container_z to a snapshot by index instead of by step would get it wrong. The container shakes
 * as z = A sin(omega t). `omit` leaves out one part, to test the reader's error messages. */
#ifndef REGOLITH_TEST_RENDER_RUNFILE_H
#define REGOLITH_TEST_RENDER_RUNFILE_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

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
    int vlen_strings;       /* string attributes as variable-length (else fixed-length) */
    unsigned omit;
};

static hid_t runfile_str_type(int vlen, const char *s)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, vlen ? H5T_VARIABLE : strlen(s) + 1);
    return t;
}

static void runfile_attr_str(hid_t obj, const char *name, const char *value, int vlen)
{
    hid_t t = runfile_str_type(vlen, value), sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (vlen)
        H5Awrite(a, t, &value);
    else
        H5Awrite(a, t, value);
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
}

static void runfile_attr_num(hid_t obj, const char *name, hid_t type, const void *v, hsize_t n)
{
    hid_t sp = n ? H5Screate_simple(1, &n, NULL) : H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, v);
    H5Aclose(a);
    H5Sclose(sp);
}

static void runfile_attr_double(hid_t obj, const char *name, double v)
{
    runfile_attr_num(obj, name, H5T_NATIVE_DOUBLE, &v, 0);
}

static void runfile_dataset(hid_t loc, const char *name, hid_t file_type, hid_t mem_type, int rank,
                            const hsize_t *dims, const void *data, const char *unit)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    hid_t ds = H5Dcreate2(loc, name, file_type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (unit)
        runfile_attr_str(ds, "unit", unit, 0);
    H5Dclose(ds);
    H5Sclose(sp);
}

/* One H5MD time-dependent group: step [K], time [K], value [K](...). */
static void runfile_timegroup(hid_t parent, const char *name, size_t k, const int64_t *step,
                              const double *time, const double *value, int rank,
                              const hsize_t *vdims, const char *unit)
{
    hid_t g = H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t dk = k;
    runfile_dataset(g, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, &dk, step, NULL);
    runfile_dataset(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &dk, time, "s");
    runfile_dataset(g, "value", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rank, vdims, value, unit);
    H5Gclose(g);
}

static hid_t runfile_group(hid_t parent, const char *name)
{
    return H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

/* Returns 0 on success. */
static int runfile_write(const char *path, const struct runfile_spec *s)
{
    const double pi = acos(-1.0);
    size_t n = s->n, f = s->n_frames, k = (f - 1) * s->obs_per_frame + 1;
    hid_t file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
        return -1;
    /* /h5md */
    hid_t h5md = runfile_group(file, "h5md"), g;
    const int version[2] = {1, 1};
    runfile_attr_num(h5md, "version", H5T_NATIVE_INT, version, 2);
    g = runfile_group(h5md, "author");
    runfile_attr_str(g, "name", "regolith render tests", s->vlen_strings);
    H5Gclose(g);
    g = runfile_group(h5md, "creator");
    runfile_attr_str(g, "name", "regolith", s->vlen_strings);
    runfile_attr_str(g, "version", REGOLITH_VERSION, s->vlen_strings);
    H5Gclose(g);
    H5Gclose(h5md);

    /* /particles/all */
    hid_t parts = runfile_group(file, "particles"), all = runfile_group(parts, "all");
    g = runfile_group(all, "box");
    const int dim = 3;
    runfile_attr_num(g, "dimension", H5T_NATIVE_INT, &dim, 0);
    {
        const char *none[3] = {"none", "none", "none"};
        hid_t t = runfile_str_type(1, "");
        hsize_t three = 3;
        hid_t sp = H5Screate_simple(1, &three, NULL);
        hid_t a = H5Acreate2(g, "boundary", t, sp, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, t, none);
        H5Aclose(a);
        H5Sclose(sp);
        H5Tclose(t);
    }
    H5Gclose(g);
    int64_t *fstep = malloc(f * sizeof *fstep), *ostep = malloc(k * sizeof *ostep);
    double *ftime = malloc(f * sizeof *ftime), *otime = malloc(k * sizeof *otime);
    for (size_t i = 0; i < f; i++) {
        fstep[i] = (int64_t)(i * s->obs_per_frame) * s->steps_per_obs;
        ftime[i] = fstep[i] * s->dt;
    }
    for (size_t i = 0; i < k; i++) {
        ostep[i] = (int64_t)i * s->steps_per_obs;
        otime[i] = ostep[i] * s->dt;
    }
    hsize_t d3[3] = {f, n, 3}, dn = n;
    runfile_timegroup(all, "position", f, fstep, ftime, s->pos, 3, d3, "cm");
    runfile_timegroup(all, "velocity", f, fstep, ftime, s->vel, 3, d3, "cm s-1");
    double *zeros = calloc(f * n * 3, sizeof *zeros), *mass = malloc(n * sizeof *mass);
    int64_t *id = malloc(n * sizeof *id);
    runfile_timegroup(all, "angular_velocity", f, fstep, ftime, zeros, 3, d3, "rad s-1");
    for (size_t i = 0; i < n; i++) {
        id[i] = (int64_t)i;
        mass[i] = 2.6 * 4.0 / 3.0 * pi * pow(s->radius[i], 3);
    }
    runfile_dataset(all, "id", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, &dn, id, NULL);
    runfile_dataset(all, "species", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &dn, s->species, NULL);
    runfile_dataset(all, "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &dn, s->radius, "cm");
    runfile_dataset(all, "mass", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &dn, mass, "g");
    if (!(s->omit & OMIT_LAYER))
        runfile_dataset(all, "layer", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &dn, s->layer, NULL);
    H5Gclose(all);
    H5Gclose(parts);

    /* /observables: every documented series, sampled at every observation step. */
    hid_t obs = runfile_group(file, "observables");
    static const char *names[] = {"cycle",          "phase",          "container_z",
                                  "container_vz",   "intruder_z",     "median_small_z",
                                  "surfaced",       "kinetic_energy", "max_overlap_ratio",
                                  "top_layer_z",    "bottom_layer_z"};
    static const char *units[] = {"1", "rad", "cm", "cm s-1", "cm", "cm", "1", "erg", "1", "cm",
                                  "cm"};
    double *val = malloc(k * sizeof *val);
    hsize_t dk = k;
    for (size_t q = 0; q < sizeof names / sizeof names[0]; q++) {
        if (!strcmp(names[q], "container_z") && (s->omit & OMIT_CONTAINER_Z))
            continue;
        for (size_t i = 0; i < k; i++) {
            double t = otime[i], wt = s->omega * t;
            val[i] = q == 0   ? wt / (2 * pi)
                     : q == 1 ? fmod(wt, 2 * pi)
                     : q == 2 ? s->amplitude * sin(wt)
                     : q == 3 ? s->amplitude * s->omega * cos(wt)
                     : q == 6 ? 0.0
                     : q == 8 ? 1e-3
                              : 1.0 + 0.01 * (double)i;
        }
        runfile_timegroup(obs, names[q], k, ostep, otime, val, 1, &dk, units[q]);
    }
    H5Gclose(obs);

    /* /parameters */
    hid_t par = runfile_group(file, "parameters");
    runfile_attr_str(par, "program_version", REGOLITH_VERSION, s->vlen_strings);
    const uint64_t seed = 42;
    runfile_attr_num(par, "seed", H5T_NATIVE_UINT64, &seed, 0);
    {
        const char *scene = "[container]\nkind = cylinder\n[shaking]\n";
        hid_t t = runfile_str_type(0, scene), sp = H5Screate(H5S_SCALAR);
        hid_t ds = H5Dcreate2(par, "scene", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, scene);
        H5Dclose(ds);
        H5Sclose(sp);
        H5Tclose(t);
    }
    g = runfile_group(par, "container");
    if (!(s->omit & OMIT_CONTAINER_KIND))
        runfile_attr_str(g, "kind", s->kind ? s->kind : "cylinder", s->vlen_strings);
    runfile_attr_double(g, "radius", s->container_radius);
    runfile_attr_double(g, "size_x", 2.0 * s->container_radius);
    runfile_attr_double(g, "size_y", 2.0 * s->container_radius);
    runfile_attr_double(g, "bowl_radius", 4.0 * s->container_radius);
    runfile_attr_double(g, "floor_z", s->floor_z);
    H5Gclose(g);
    g = runfile_group(par, "shaking");
    runfile_attr_double(g, "amplitude", s->amplitude);
    runfile_attr_double(g, "omega", s->omega);
    runfile_attr_double(g, "phase", 0.0);
    runfile_attr_double(g, "ramp_cycles", 0.0);
    H5Gclose(g);
    H5Gclose(par);
    free(val);
    free(zeros);
    free(mass);
    free(id);
    free(fstep);
    free(ostep);
    free(ftime);
    free(otime);
    return H5Fclose(file) < 0 ? -1 : 0;
}

#endif
