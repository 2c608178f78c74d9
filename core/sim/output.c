/* SPDX-License-Identifier: MIT
 * The run file: HDF5 laid out as H5MD 1.1 (core/README.md gives the layout), written once at
 * the end of a run to a temporary file, flushed and renamed; an XDMF sidecar lets ParaView open
 * the snapshots. Also reads a run file's summary back for `regolith info`.
 *
 *   /h5md                         version [1, 1], author (--author or the login name),
 *                                 creator, modules/units (system "cgs")
 *   /provenance                   author, command line, host, start/end time, version, git
 *   /particles/all/{position,velocity,angular_velocity}/{step,time,value}, id, species,
 *                   radius, mass, layer, box
 *   /observables/<name>/{step,time,value}
 *   /parameters                   program_version, seed, a_g, the scene as INI text, one
 *                                 group per section with one attribute per key
 *   /summary                      rise cycle(s), bed depth, run time, particle-steps/s
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim_internal.h"
#include "h5io.h"

static const char *const obs_names[] = {
    NULL,           "time_",         "cycle",           "phase",
    "container_z",  "container_vz",  "intruder_z",      "median_small_z",
    "surfaced",     "kinetic_energy", "max_overlap_ratio", "top_layer_z",
    "bottom_layer_z", "local_surface_z"};
/* Unit strings of the H5MD units module (factors separated by spaces, signed powers); a
 * dimensionless element carries no unit (NULL). The energy is in erg = g cm+2 s-2. */
static const char *const obs_units[] = {NULL, "s",  NULL, "rad", "cm",         "cm s-1", "cm",
                                        "cm", NULL, "g cm+2 s-2", NULL, "cm", "cm", "cm"};

static int write_unit(hid_t parent, const char *name, const char *unit)
{
    if (!unit)
        return 0;
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    int rc = h5io_unit(d, unit);
    H5Dclose(d);
    return rc;
}

/* /observables/<name>/{step, time, value} from the series; local_surface_z only with
 * [stop] surface_rule = local. */
static int write_observables(hid_t file, const struct dem_observation *o, size_t n, int local)
{
    hid_t g = h5io_group(file, "observables");
    if (g < 0)
        return -1;
    int64_t *step = malloc((n ? n : 1) * sizeof *step);
    double *time = malloc((n ? n : 1) * sizeof *time), *val = malloc((n ? n : 1) * sizeof *val);
    int bad = !step || !time || !val;
    for (size_t i = 0; i < n && !bad; i++) {
        step[i] = (int64_t)o[i].step;
        time[i] = o[i].time;
    }
    hsize_t dn = n;
    for (int f = 2; f < 13 + local && !bad; f++) {
        for (size_t i = 0; i < n; i++) {
            const double row[14] = {0,
                                    o[i].time,
                                    o[i].cycle,
                                    o[i].phase,
                                    o[i].container_z,
                                    o[i].container_vz,
                                    o[i].intruder_z,
                                    o[i].median_small_z,
                                    o[i].surfaced,
                                    o[i].kinetic_energy,
                                    o[i].max_overlap_ratio,
                                    o[i].top_layer_z,
                                    o[i].bottom_layer_z,
                                    o[i].local_surface_z};
            val[i] = row[f];
        }
        hid_t og = h5io_group(g, obs_names[f]);
        bad = og < 0 || h5io_write(og, "step", H5T_NATIVE_INT64, 1, &dn, step, 1) ||
              h5io_write(og, "time", H5T_NATIVE_DOUBLE, 1, &dn, time, 1) ||
              h5io_write(og, "value", H5T_NATIVE_DOUBLE, 1, &dn, val, 1) ||
              write_unit(og, "value", obs_units[f]) || write_unit(og, "time", "s");
        if (og >= 0)
            H5Gclose(og);
    }
    free(step);
    free(time);
    free(val);
    H5Gclose(g);
    return bad ? -1 : 0;
}

struct param_ctx {
    hid_t root, group;
    char section[64];
    const struct dem_scene_derived *d;
    int bad;
};

static int param_cb(void *ctx, const struct dem_scene_key *k)
{
    struct param_ctx *c = ctx;
    if (strcmp(c->section, k->section)) {
        if (c->group >= 0)
            H5Gclose(c->group);
        c->group = h5io_group(c->root, k->section);
        snprintf(c->section, sizeof c->section, "%s", k->section);
        if (c->group < 0) {
            c->bad = 1;
            return 1;
        }
    }
    /* derived numbers replace "auto" where a reader needs the value in force */
    double v = NAN;
    if (!strcmp(k->section, "shaking") && !strcmp(k->key, "amplitude"))
        v = c->d->amplitude;
    else if (!strcmp(k->section, "shaking") && !strcmp(k->key, "omega"))
        v = c->d->omega;
    else if (!strcmp(k->section, "numerics") && !strcmp(k->key, "k_n"))
        v = c->d->k_n;
    else if (!strcmp(k->section, "numerics") && !strcmp(k->key, "k_t"))
        v = c->d->k_t;
    else if (!strcmp(k->section, "numerics") && !strcmp(k->key, "dt"))
        v = c->d->dt;
    else if (strcmp(k->type, "string") && strcmp(k->type, "choice") && strcmp(k->type, "bool") &&
             strcmp(k->type, "vector") && strcmp(k->value, "auto")) {
        char *end;
        v = strtod(k->value, &end);
        if (*end)
            v = NAN;
    }
    int rc;
    if (!isnan(v))
        rc = h5io_attr(c->group, k->key, H5T_NATIVE_DOUBLE, &v);
    else
        rc = h5io_attr_string(c->group, k->key, k->value);
    if (rc) {
        c->bad = 1;
        return 1;
    }
    return 0;
}

static int write_parameters(hid_t file, const struct dem_scene *s,
                            const struct dem_scene_derived *d)
{
    hid_t g = h5io_group(file, "parameters");
    if (g < 0)
        return -1;
    size_t tl = dem_scene_format(s, NULL, 0);
    char *text = malloc(tl);
    int bad = !text;
    if (text) {
        dem_scene_format(s, text, tl);
        bad = h5io_write_string(g, "scene_ini", text);
    }
    free(text);
    bad = bad || h5io_attr_string(g, "program_version", REGOLITH_VERSION) ||
          h5io_attr(g, "seed", H5T_NATIVE_UINT64, &s->seed) ||
          h5io_attr(g, "a_g", H5T_NATIVE_DOUBLE, &d->a_g);
    struct param_ctx c = {.root = g, .group = -1, .d = d};
    if (!bad)
        dem_scene_each(s, param_cb, &c);
    if (c.group >= 0)
        H5Gclose(c.group);
    bad = bad || c.bad;
    if (!bad) {
        hid_t cg = H5Gopen2(g, "container", H5P_DEFAULT);
        double zero = 0;
        bad = cg < 0 || h5io_attr(cg, "floor_z", H5T_NATIVE_DOUBLE, &zero);
        if (cg >= 0)
            H5Gclose(cg);
    }
    H5Gclose(g);
    return bad ? -1 : 0;
}

static int write_h5md_header(hid_t file)
{
    hid_t g = h5io_group(file, "h5md");
    if (g < 0)
        return -1;
    int version[2] = {1, 1}, units_version[2] = {1, 0};
    hid_t a = h5io_group(g, "author"), c = h5io_group(g, "creator");
    hid_t m = h5io_group(g, "modules"), u = m >= 0 ? h5io_group(m, "units") : -1;
    /* the units module (H5MD 1.1, module 1.0.0): unit strings of cm, g, s (h5io_unit) */
    const char *cgs = "cgs";
    hid_t sys = H5Tcopy(H5T_C_S1);
    H5Tset_size(sys, H5T_VARIABLE);
    int bad = h5io_attr_array(g, "version", H5T_NATIVE_INT, 2, version) || a < 0 || c < 0 ||
              u < 0 || h5io_attr_string(a, "name", h5io_author()) ||
              h5io_attr_string(c, "name", "regolith") ||
              h5io_attr_string(c, "version", REGOLITH_VERSION) ||
              h5io_attr_array(u, "version", H5T_NATIVE_INT, 2, units_version) ||
              h5io_attr(u, "system", sys, &cgs);
    H5Tclose(sys);
    if (a >= 0)
        H5Gclose(a);
    if (c >= 0)
        H5Gclose(c);
    if (u >= 0)
        H5Gclose(u);
    if (m >= 0)
        H5Gclose(m);
    H5Gclose(g);
    return bad || h5io_provenance(file) ? -1 : 0;
}

/* A time-dependent element [F][N][3] filled frame by frame from the spool. */
static int write_frames(hid_t all, const char *name, const char *unit, FILE *spool,
                        uint64_t n_snap, size_t n, int which, size_t record)
{
    hid_t g = h5io_group(all, name);
    if (g < 0)
        return -1;
    hsize_t dims[3] = {n_snap, n, 3}, chunk[3] = {1, n ? n : 1, 3};
    hid_t space = H5Screate_simple(3, dims, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    int bad = 0;
    if (n_snap && n) {
        H5Pset_chunk(dcpl, 3, chunk);
        H5Pset_shuffle(dcpl);
        H5Pset_deflate(dcpl, 4);
    }
    hid_t d = H5Dcreate2(g, "value", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    double *frame = malloc((n ? n : 1) * 3 * sizeof *frame);
    int64_t *step = malloc((n_snap ? n_snap : 1) * sizeof *step);
    double *time = malloc((n_snap ? n_snap : 1) * sizeof *time);
    bad = d < 0 || !frame || !step || !time;
    hsize_t mdims[3] = {1, n, 3};
    hid_t mspace = H5Screate_simple(3, mdims, NULL);
    for (uint64_t k = 0; k < n_snap && !bad; k++) {
        double head[2];
        long off = (long)(k * record);
        if (fseek(spool, off, SEEK_SET) || fread(head, sizeof head, 1, spool) != 1 ||
            fseek(spool, off + (long)(2 * sizeof(double) + (size_t)which * 3 * n * sizeof(double)),
                  SEEK_SET) ||
            fread(frame, 3 * sizeof(double), n, spool) != n) {
            bad = 1;
            break;
        }
        step[k] = (int64_t)head[0];
        time[k] = head[1];
        hsize_t start[3] = {k, 0, 0};
        H5Sselect_hyperslab(space, H5S_SELECT_SET, start, NULL, mdims, NULL);
        if (H5Dwrite(d, H5T_NATIVE_DOUBLE, mspace, space, H5P_DEFAULT, frame) < 0)
            bad = 1;
    }
    hsize_t fs = n_snap;
    if (!bad)
        bad = h5io_write(g, "step", H5T_NATIVE_INT64, 1, &fs, step, 0) ||
              h5io_write(g, "time", H5T_NATIVE_DOUBLE, 1, &fs, time, 0);
    if (!bad)
        bad = write_unit(g, "time", "s");
    if (d >= 0) {
        if (!bad && h5io_unit(d, unit))
            bad = 1;
        H5Dclose(d);
    }
    H5Sclose(mspace);
    H5Sclose(space);
    H5Pclose(dcpl);
    free(frame);
    free(step);
    free(time);
    H5Gclose(g);
    return bad ? -1 : 0;
}

/* /xdmf/<name>/<k>: frame k of /particles/all/<name>/value as an HDF5 virtual dataset [N][3]
 * (a view, no copy: "." is this file). The XDMF sidecar names these plain datasets; XDMF 3
 * readers as built into ParaView 5.11 load no points from a HyperSlab DataItem inside a
 * Geometry or Attribute ("Skipping unrecognized array type [None]"), the legacy reader does. */
static int write_frame_views(hid_t file, const char *name, uint64_t n_snap, size_t n)
{
    hid_t x = H5Lexists(file, "xdmf", H5P_DEFAULT) > 0 ? H5Gopen2(file, "xdmf", H5P_DEFAULT)
                                                       : h5io_group(file, "xdmf");
    hid_t g = x >= 0 ? h5io_group(x, name) : -1;
    char src[96];
    snprintf(src, sizeof src, "/particles/all/%s/value", name);
    hsize_t dims[3] = {n_snap, n, 3}, vd[2] = {n, 3};
    hid_t sspace = H5Screate_simple(3, dims, NULL), vspace = H5Screate_simple(2, vd, NULL);
    int bad = g < 0 || sspace < 0 || vspace < 0;
    for (uint64_t k = 0; k < n_snap && !bad && n; k++) {
        hsize_t start[3] = {k, 0, 0}, count[3] = {1, n, 3};
        hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        bad = dcpl < 0 || H5Sselect_all(vspace) < 0 ||
              H5Sselect_hyperslab(sspace, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
              H5Pset_virtual(dcpl, vspace, ".", src, sspace) < 0;
        char kn[32];
        snprintf(kn, sizeof kn, "%llu", (unsigned long long)k);
        hid_t d = bad ? -1
                      : H5Dcreate2(g, kn, H5T_NATIVE_DOUBLE, vspace, H5P_DEFAULT, dcpl,
                                   H5P_DEFAULT);
        bad = bad || d < 0;
        if (d >= 0)
            H5Dclose(d);
        if (dcpl >= 0)
            H5Pclose(dcpl);
    }
    /* the Polyvertex connectivity 0 .. N-1 (XDMF 3 readers make no cells without it) */
    if (!bad && !strcmp(name, "position") && n) {
        int64_t *ids = malloc(n * sizeof *ids);
        hsize_t dn = n;
        bad = !ids;
        for (size_t i = 0; i < n && !bad; i++)
            ids[i] = (int64_t)i;
        bad = bad || h5io_write(x, "vertices", H5T_NATIVE_INT64, 1, &dn, ids, 1);
        free(ids);
    }
    if (sspace >= 0)
        H5Sclose(sspace);
    if (vspace >= 0)
        H5Sclose(vspace);
    if (g >= 0)
        H5Gclose(g);
    if (x >= 0)
        H5Gclose(x);
    return bad ? -1 : 0;
}

static int write_particles(hid_t file, const struct dem_world *w, FILE *spool, uint64_t n_snap,
                           size_t record)
{
    const struct dem_particles *p = &w->p;
    size_t n = p->n;
    hid_t parts = h5io_group(file, "particles"), all = parts >= 0 ? h5io_group(parts, "all") : -1;
    if (all < 0)
        return -1;
    hid_t box = h5io_group(all, "box");
    int dim = 3;
    const char *const bnd[3] = {"none", "none", "none"};
    int bad = box < 0 || h5io_attr(box, "dimension", H5T_NATIVE_INT, &dim) ||
              h5io_attr_strings(box, "boundary", 3, bnd);
    if (box >= 0)
        H5Gclose(box);
    int32_t *species = malloc((n ? n : 1) * sizeof *species);
    double *radius = malloc((n ? n : 1) * sizeof *radius);
    bad = bad || !species || !radius;
    for (size_t i = 0; i < n && !bad; i++) {
        species[i] = (p->tags[i] & DEM_TAG_INTRUDER) ? 1 : 0;
        radius[i] = p->x[i][3];
    }
    hsize_t dn = n;
    bad = bad || h5io_write(all, "id", H5T_NATIVE_UINT64, 1, &dn, p->id, 1) ||
          h5io_write(all, "species", H5T_NATIVE_INT32, 1, &dn, species, 1) ||
          h5io_write(all, "radius", H5T_NATIVE_DOUBLE, 1, &dn, radius, 1) ||
          h5io_write(all, "mass", H5T_NATIVE_DOUBLE, 1, &dn, p->m, 1) ||
          h5io_write(all, "layer", H5T_NATIVE_INT32, 1, &dn, p->layer, 1) ||
          write_unit(all, "radius", "cm") || write_unit(all, "mass", "g") ||
          write_frames(all, "position", "cm", spool, n_snap, n, 0, record) ||
          write_frames(all, "velocity", "cm s-1", spool, n_snap, n, 1, record) ||
          write_frames(all, "angular_velocity", "rad s-1", spool, n_snap, n, 2, record);
    free(species);
    free(radius);
    H5Gclose(all);
    H5Gclose(parts);
    return bad ? -1 : 0;
}

static int write_summary(hid_t file, const struct dem_run_summary *s)
{
    hid_t g = h5io_group(file, "summary");
    if (g < 0)
        return -1;
    int bad = h5io_attr(g, "rise_cycle", H5T_NATIVE_DOUBLE, &s->rise_cycle) ||
              h5io_attr_array(g, "rise_cycle_phases", H5T_NATIVE_DOUBLE, DEM_N_TEST_PHASES,
                              s->rise_cycle_phase) ||
              h5io_attr_array(g, "test_phases", H5T_NATIVE_DOUBLE, DEM_N_TEST_PHASES,
                              s->test_phase) ||
              h5io_attr(g, "bed_depth", H5T_NATIVE_DOUBLE, &s->bed_depth) ||
              h5io_attr(g, "bed_surface", H5T_NATIVE_DOUBLE, &s->bed_surface) ||
              h5io_attr(g, "wall_seconds", H5T_NATIVE_DOUBLE, &s->wall_seconds) ||
              h5io_attr(g, "particle_steps_per_second", H5T_NATIVE_DOUBLE,
                        &s->particle_steps_per_second) ||
              h5io_attr(g, "steps", H5T_NATIVE_UINT64, &s->steps) ||
              h5io_attr(g, "cycles", H5T_NATIVE_DOUBLE, &s->cycles) ||
              h5io_attr_string(g, "stopped_by", s->stopped_by);
    H5Gclose(g);
    return bad ? -1 : 0;
}

/* ---------------------------------------------------------------- XDMF sidecar ----- */

/* The container as a triangle mesh at rest (floor at z = 0), for the sidecar: cylinder and
 * box walls up to height h, the bowl's sphere (centre R above its lowest point) up to its rim,
 * a floor alone as a square of side 2 h. Returns the number of points; *nt the triangles. */
#define XDMF_SEG 48
#define XDMF_RINGS 12
static size_t container_mesh(const struct dem_scene *s, double h, double (*pt)[3],
                             size_t (*tri)[3], size_t *nt)
{
    size_t np = 0, n = 0;
    switch (s->container.kind) {
    case DEM_CONTAINER_CYLINDER: {
        double r = s->container.radius;
        pt[np][0] = pt[np][1] = pt[np][2] = 0;
        np++;
        for (int k = 0; k < XDMF_SEG; k++) {
            double a = 2 * M_PI * k / XDMF_SEG;
            for (int up = 0; up < 2; up++) {
                pt[np][0] = r * cos(a);
                pt[np][1] = r * sin(a);
                pt[np][2] = up ? h : 0;
                np++;
            }
        }
        for (size_t k = 0; k < XDMF_SEG; k++) {
            size_t b0 = 1 + 2 * k, b1 = 1 + 2 * ((k + 1) % XDMF_SEG);
            size_t t1[3] = {0, b0, b1}, t2[3] = {b0, b1, b1 + 1}, t3[3] = {b0, b1 + 1, b0 + 1};
            memcpy(tri[n++], t1, sizeof t1);
            memcpy(tri[n++], t2, sizeof t2);
            memcpy(tri[n++], t3, sizeof t3);
        }
        break;
    }
    case DEM_CONTAINER_BOX:
    case DEM_CONTAINER_FLOOR: {
        int box = s->container.kind == DEM_CONTAINER_BOX;
        double hx = box ? 0.5 * s->container.size_x : h, hy = box ? 0.5 * s->container.size_y : h;
        const double c[4][2] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
        for (int k = 0; k < 4; k++)
            for (int up = 0; up < 2; up++) {
                pt[np][0] = c[k][0];
                pt[np][1] = c[k][1];
                pt[np][2] = up ? h : 0;
                np++;
            }
        size_t f1[3] = {0, 2, 4}, f2[3] = {0, 4, 6};
        memcpy(tri[n++], f1, sizeof f1);
        memcpy(tri[n++], f2, sizeof f2);
        for (size_t k = 0; k < 4 && box; k++) {
            size_t b0 = 2 * k, b1 = 2 * ((k + 1) % 4);
            size_t t2[3] = {b0, b1, b1 + 1}, t3[3] = {b0, b1 + 1, b0 + 1};
            memcpy(tri[n++], t2, sizeof t2);
            memcpy(tri[n++], t3, sizeof t3);
        }
        break;
    }
    case DEM_CONTAINER_BOWL: {
        double r = s->container.bowl_radius, top = fmin(s->container.bowl_cap, r);
        double th_max = acos(-top / r); /* polar angle from the lowest point up to the rim */
        pt[np][0] = pt[np][1] = pt[np][2] = 0;
        np++;
        for (int j = 1; j <= XDMF_RINGS; j++) {
            double th = th_max * j / XDMF_RINGS;
            for (int k = 0; k < XDMF_SEG; k++) {
                double a = 2 * M_PI * k / XDMF_SEG;
                pt[np][0] = r * sin(th) * cos(a);
                pt[np][1] = r * sin(th) * sin(a);
                pt[np][2] = r - r * cos(th);
                np++;
            }
        }
        for (size_t j = 0; j < XDMF_RINGS; j++)
            for (size_t k = 0; k < XDMF_SEG; k++) {
                size_t k1 = (k + 1) % XDMF_SEG;
                size_t a1 = 1 + j * XDMF_SEG + k, b1 = 1 + j * XDMF_SEG + k1;
                if (j == 0) {
                    size_t t[3] = {0, a1, b1};
                    memcpy(tri[n++], t, sizeof t);
                } else {
                    size_t a0 = a1 - XDMF_SEG, b0 = b1 - XDMF_SEG;
                    size_t t2[3] = {a0, b0, b1}, t3[3] = {a0, b1, a1};
                    memcpy(tri[n++], t2, sizeof t2);
                    memcpy(tri[n++], t3, sizeof t3);
                }
            }
        break;
    }
    }
    *nt = n;
    return np;
}

/* Frame k of a [F][N][3] element: its view /xdmf/<name>/<k> (write_frame_views). */
static void xdmf_frame(FILE *f, const char *base, const char *name, uint64_t k, size_t n)
{
    fprintf(f,
            "     <DataItem Dimensions=\"%zu 3\" NumberType=\"Float\" Precision=\"8\" "
            "Format=\"HDF\">%s:/xdmf/%s/%llu</DataItem>\n",
            n, base, name, (unsigned long long)k);
}

/* The sidecar: two temporal collections, "bed" (the spheres as a Polyvertex grid with
 * radius, species, layer and velocity) and "container" (its walls as triangles, at each
 * snapshot's floor height container_z[k]). */
static int write_xdmf(const char *h5path, size_t n, const double *times, const double *cz,
                      uint64_t n_snap, const struct dem_scene *sc, double wall_h)
{
    char path[4200];
    snprintf(path, sizeof path, "%.4090s", h5path);
    char *dot = strrchr(path, '.');
    if (dot && !strcmp(dot, ".h5"))
        *dot = 0;
    strcat(path, ".xdmf");
    const char *base = strrchr(h5path, '/');
    base = base ? base + 1 : h5path;
    enum { MAXP = 1 + XDMF_SEG * XDMF_RINGS + 8, MAXT = 2 * XDMF_SEG * XDMF_RINGS + 16 };
    double(*pt)[3] = malloc(MAXP * sizeof *pt);
    size_t(*tri)[3] = malloc(MAXT * sizeof *tri);
    FILE *f = pt && tri ? fopen(path, "w") : NULL;
    if (!f) {
        free(pt);
        free(tri);
        return -1;
    }
    size_t nt = 0, np = container_mesh(sc, wall_h, pt, tri, &nt);
    fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
               "  <Grid Name=\"bed\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (uint64_t k = 0; k < n_snap; k++) {
        fprintf(f, "   <Grid Name=\"frame%llu\" GridType=\"Uniform\">\n    <Time Value=\"%.17g\"/>\n",
                (unsigned long long)k, times[k]);
        fprintf(f, "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
                   "NodesPerElement=\"1\">\n"
                   "     <DataItem Dimensions=\"%zu\" NumberType=\"Int\" Precision=\"8\" "
                   "Format=\"HDF\">%s:/xdmf/vertices</DataItem>\n    </Topology>\n",
                n, n, base);
        fprintf(f, "    <Geometry GeometryType=\"XYZ\">\n");
        xdmf_frame(f, base, "position", k, n);
        fprintf(f, "    </Geometry>\n");
        const char *attrs[3][3] = {{"radius", "Float", "8"}, {"species", "Int", "4"},
                                   {"layer", "Int", "4"}};
        for (int a = 0; a < 3; a++)
            fprintf(f, "    <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                       "     <DataItem Dimensions=\"%zu\" NumberType=\"%s\" Precision=\"%s\" "
                       "Format=\"HDF\">%s:/particles/all/%s</DataItem>\n    </Attribute>\n",
                    attrs[a][0], n, attrs[a][1], attrs[a][2], base, attrs[a][0]);
        fprintf(f, "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n");
        xdmf_frame(f, base, "velocity", k, n);
        fprintf(f, "    </Attribute>\n   </Grid>\n");
    }
    fprintf(f, "  </Grid>\n"
               "  <Grid Name=\"container\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (uint64_t k = 0; k < n_snap; k++) {
        fprintf(f, "   <Grid Name=\"container%llu\" GridType=\"Uniform\">\n"
                   "    <Time Value=\"%.17g\"/>\n"
                   "    <Topology TopologyType=\"Triangle\" NumberOfElements=\"%zu\">\n"
                   "     <DataItem Dimensions=\"%zu 3\" NumberType=\"Int\" Format=\"XML\">",
                (unsigned long long)k, times[k], nt, nt);
        for (size_t t = 0; t < nt; t++)
            fprintf(f, "%s%zu %zu %zu", t ? " " : "", tri[t][0], tri[t][1], tri[t][2]);
        fprintf(f, "</DataItem>\n    </Topology>\n    <Geometry GeometryType=\"XYZ\">\n"
                   "     <DataItem Dimensions=\"%zu 3\" NumberType=\"Float\" Precision=\"8\" "
                   "Format=\"XML\">",
                np);
        for (size_t q = 0; q < np; q++)
            fprintf(f, "%s%.9g %.9g %.9g", q ? " " : "", pt[q][0], pt[q][1], pt[q][2] + cz[k]);
        fprintf(f, "</DataItem>\n    </Geometry>\n   </Grid>\n");
    }
    fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
    free(pt);
    free(tri);
    return fclose(f) ? -1 : 0;
}

enum dem_status dem_run_write_output(struct dem_run *r, char *err, size_t len)
{
    h5io_quiet();
    const char *path = dem_run_output_path(r);
    char tmp[4200], e[200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    /* assembled in memory and written whole (h5io_mem_commit): a full disk is a clean error */
    hid_t f = h5io_mem_create();
    if (f < 0) {
        snprintf(err, len, "%s: cannot create the run file: %s", tmp, h5io_last_error(e));
        return DEM_ERR_IO;
    }
    size_t n_obs;
    const struct dem_observation *obs = dem_run_series(r, &n_obs);
    uint64_t n_snap;
    size_t record;
    FILE *spool = dem_run_spool(r, &n_snap, &record);
    fflush(spool);
    struct dem_run_summary sm;
    dem_run_get_summary(r, &sm);
    const struct dem_world *w = dem_run_world(r);
    int bad = write_h5md_header(f) || write_particles(f, w, spool, n_snap, record) ||
              write_frame_views(f, "position", n_snap, w->p.n) ||
              write_frame_views(f, "velocity", n_snap, w->p.n) ||
              write_observables(f, obs, n_obs,
                                dem_run_scene(r)->stop.surface_rule == DEM_SURFACE_LOCAL) ||
              write_parameters(f, dem_run_scene(r), dem_run_derived(r)) ||
              write_summary(f, &sm);
    const struct dem_run_options *ro = dem_run_options_of(r);
    if (!bad && ro->bed_file) { /* which bed the run started from, and its material */
        hid_t bg = h5io_group(f, "bed");
        bad = bg < 0 || h5io_attr_string(bg, "file", ro->bed_file) ||
              h5io_attr_string(bg, "material", ro->bed_material ? ro->bed_material : "");
        if (bg >= 0)
            H5Gclose(bg);
    }
    if (bad) {
        snprintf(err, len, "%s: writing the run file failed: %s", tmp, h5io_last_error(e));
        H5Fclose(f);
        return DEM_ERR_IO;
    }
    char werr[1024];
    if (h5io_mem_commit(f, tmp, werr, sizeof werr)) {
        snprintf(err, len, "%s", werr);
        return DEM_ERR_IO;
    }
    if (rename(tmp, path)) {
        snprintf(err, len, "%s: cannot rename the run file into place: %s", path,
                 strerror(errno));
        remove(tmp);
        return DEM_ERR_IO;
    }
    double *times = malloc((n_snap ? n_snap : 1) * sizeof *times);
    double *cz = malloc((n_snap ? n_snap : 1) * sizeof *cz);
    if (times && cz) {
        size_t j = 0; /* every snapshot is taken with an observation of the same step */
        for (uint64_t k = 0; k < n_snap; k++) {
            double head[2] = {0, 0};
            if (fseek(spool, (long)(k * record), SEEK_SET) == 0 &&
                fread(head, sizeof head, 1, spool) == 1)
                times[k] = head[1];
            while (j + 1 < n_obs && (double)obs[j].step < head[0])
                j++;
            cz[k] = n_obs ? obs[j].container_z : 0;
        }
        /* walls drawn a little above the bed's top, or the intruder's if that is higher */
        const struct dem_scene *sc = dem_run_scene(r);
        double wall_h = fmax(1.5 * sm.bed_surface, sm.bed_surface + sc->intruder.diameter);
        if (write_xdmf(path, w->p.n, times, cz, n_snap, sc, wall_h)) {
            free(times);
            free(cz);
            snprintf(err, len, "%s is written, but not its XDMF sidecar for ParaView: %s", path,
                     strerror(errno));
            return DEM_ERR_IO;
        }
    }
    free(times);
    free(cz);
    /* the run is safe in its file: the spool and checkpoints are no longer needed */
    remove(dem_run_spool_path(r));
    char ck[4200];
    snprintf(ck, sizeof ck, "%s", dem_run_checkpoint_path(r));
    remove(ck);
    size_t cl = strlen(ck);
    strncat(ck, ".prev", sizeof ck - cl - 1);
    remove(ck);
    ck[cl] = 0; /* a checkpoint write that was killed half-way leaves its temporary file */
    strncat(ck, ".tmp", sizeof ck - cl - 1);
    remove(ck);
    return DEM_OK;
}

enum dem_status dem_run_file_read(const char *path, struct dem_run_file_info *info,
                                  char **scene_text, char *err, size_t len)
{
    memset(info, 0, sizeof *info);
    if (scene_text)
        *scene_text = NULL;
    h5io_quiet();
    char e[200];
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        snprintf(err, len, "%s: not a readable HDF5 file (%s)", path, h5io_last_error(e));
        return DEM_ERR_FORMAT;
    }
    enum dem_status st = DEM_ERR_FORMAT;
    hid_t sg = H5Gopen2(f, "summary", H5P_DEFAULT), pg = H5Gopen2(f, "parameters", H5P_DEFAULT);
    struct dem_run_summary *s = &info->summary;
    if (sg < 0 || pg < 0 || h5io_read_attr(sg, "rise_cycle", H5T_NATIVE_DOUBLE, &s->rise_cycle) ||
        h5io_read_attr_n(sg, "rise_cycle_phases", H5T_NATIVE_DOUBLE, DEM_N_TEST_PHASES,
                         s->rise_cycle_phase) ||
        h5io_read_attr_n(sg, "test_phases", H5T_NATIVE_DOUBLE, DEM_N_TEST_PHASES, s->test_phase) ||
        h5io_read_attr(sg, "bed_depth", H5T_NATIVE_DOUBLE, &s->bed_depth) ||
        h5io_read_attr(sg, "bed_surface", H5T_NATIVE_DOUBLE, &s->bed_surface) ||
        h5io_read_attr(sg, "wall_seconds", H5T_NATIVE_DOUBLE, &s->wall_seconds) ||
        h5io_read_attr(sg, "particle_steps_per_second", H5T_NATIVE_DOUBLE,
                       &s->particle_steps_per_second) ||
        h5io_read_attr(sg, "steps", H5T_NATIVE_UINT64, &s->steps) ||
        h5io_read_attr(sg, "cycles", H5T_NATIVE_DOUBLE, &s->cycles) ||
        h5io_read_attr_string(sg, "stopped_by", s->stopped_by, sizeof s->stopped_by) ||
        h5io_read_attr_string(pg, "program_version", info->program_version,
                              sizeof info->program_version) ||
        h5io_read_attr(pg, "seed", H5T_NATIVE_UINT64, &info->seed) ||
        h5io_read_attr(pg, "a_g", H5T_NATIVE_DOUBLE, &info->a_g)) {
        snprintf(err, len, "%s: not a regolith run file (no /summary or /parameters)", path);
        goto out;
    }
    long long np = h5io_count(f, "/particles/all/radius");
    long long ns = h5io_count(f, "/particles/all/position/step");
    long long no = h5io_count(f, "/observables/cycle/step");
    if (np < 0 || ns < 0 || no < 0) {
        snprintf(err, len, "%s: the particle or observable groups are missing", path);
        goto out;
    }
    info->n_particles = (uint64_t)np;
    info->n_snapshots = (uint64_t)ns;
    info->n_observations = (uint64_t)no;
    if (scene_text)
        *scene_text = h5io_read_string(pg, "scene_ini");
    st = DEM_OK;
out:
    if (sg >= 0)
        H5Gclose(sg);
    if (pg >= 0)
        H5Gclose(pg);
    H5Fclose(f);
    return st;
}
