/* SPDX-License-Identifier: MIT
 * The run file's writer (the reader is runfile_read.c; the layout is known to these two files
 * only, core/README.md documents it): HDF5 laid out as H5MD 1.1, assembled in memory and
 * written once, whole, to a temporary file, flushed and renamed; an XDMF sidecar lets ParaView
 * open the snapshots.
 *
 *   /h5md                         version [1, 1], author (--author or the login name),
 *                                 creator, modules/units (system "cgs")
 *   /provenance                   author, command line, host, start/end time, version, git
 *   /particles/all/{position,velocity,angular_velocity}/{step,time,value}, id, species,
 *                   radius, mass, layer, box
 *   /observables/<name>/{step,time,value}   one group per row of dem_observables
 *   /parameters                   program_version, seed, a_g, the scene as INI text, one
 *                                 group per section with one attribute per key
 *   /summary                      rise cycle(s), bed depth, run time, particle-steps/s
 *   /bed                          the bed the run started from (file, seed, material, hash)
 *   /xdmf                         frame views and the vertex list for the sidecar
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim_internal.h"
#include "dem_runfile.h"
#include "h5io.h"
#include "runfile_layout.h"

/* The observables: names, H5MD unit strings (factors separated by spaces, signed powers; NULL
 * for a dimensionless one, which carries no unit) and fields. The energy is in erg =
 * g cm+2 s-2. In the order of struct dem_observation's fields. */
#define OBS(name, unit) {#name, unit, offsetof(struct dem_observation, name)}
const struct dem_observable_desc dem_observables[DEM_N_OBSERVABLES] = {
    OBS(cycle, NULL),
    OBS(phase, "rad"),
    OBS(container_z, "cm"),
    OBS(container_vz, "cm s-1"),
    OBS(intruder_z, "cm"),
    OBS(median_small_z, "cm"),
    OBS(surfaced, NULL),
    OBS(kinetic_energy, "g cm+2 s-2"),
    OBS(max_overlap_ratio, NULL),
    OBS(top_layer_z, "cm"),
    OBS(bottom_layer_z, "cm"),
};
#undef OBS
/* The local surfacing rule's h_loc ([stop] surface_rule = local): the struct's last field,
 * written (and kept in a checkpoint) only under that rule, so every other run's files are
 * unchanged. */
const struct dem_observable_desc dem_observable_local_surface = {
    "local_surface_z", "cm", offsetof(struct dem_observation, local_surface_z)};
/* every field after step and time is a double of the table, in order, then local_surface_z */
_Static_assert(sizeof(struct dem_observation) ==
                   sizeof(uint64_t) + (2 + DEM_N_OBSERVABLES) * sizeof(double),
               "struct dem_observation and dem_observables must list the same fields");
_Static_assert(offsetof(struct dem_observation, local_surface_z) ==
                   (2 + DEM_N_OBSERVABLES) * sizeof(double),
               "local_surface_z is the struct's last field");
_Static_assert(offsetof(struct dem_observation, cycle) == 2 * sizeof(double) &&
                   offsetof(struct dem_observation, bottom_layer_z) ==
                       (1 + DEM_N_OBSERVABLES) * sizeof(double),
               "dem_observables follows the struct's field order");

const struct dem_observable_desc *dem_observable_find(const char *name)
{
    for (size_t i = 0; i < DEM_N_OBSERVABLES; i++)
        if (!strcmp(dem_observables[i].name, name))
            return &dem_observables[i];
    if (!strcmp(dem_observable_local_surface.name, name))
        return &dem_observable_local_surface;
    return NULL;
}

double dem_observable_value(const struct dem_observable_desc *d, const struct dem_observation *o)
{
    double v;
    memcpy(&v, (const char *)o + d->offset, sizeof v);
    return v;
}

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

/* /observables/<name>/{step, time, value} from the series, one group per dem_observables row,
 * and local_surface_z only with [stop] surface_rule = local. */
static int write_observables(hid_t file, const struct dem_observation *o, size_t n, int local)
{
    hid_t g = h5io_group(file, RF_OBSERVABLES);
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
    for (size_t f = 0; f < DEM_N_OBSERVABLES + (local != 0) && !bad; f++) {
        const struct dem_observable_desc *d =
            f < DEM_N_OBSERVABLES ? &dem_observables[f] : &dem_observable_local_surface;
        for (size_t i = 0; i < n; i++)
            val[i] = dem_observable_value(d, &o[i]);
        hid_t og = h5io_group(g, d->name);
        bad = og < 0 || h5io_write(og, RF_STEP, H5T_NATIVE_INT64, 1, &dn, step, 1) ||
              h5io_write(og, RF_TIME, H5T_NATIVE_DOUBLE, 1, &dn, time, 1) ||
              h5io_write(og, RF_VALUE, H5T_NATIVE_DOUBLE, 1, &dn, val, 1) ||
              write_unit(og, RF_VALUE, d->unit) || write_unit(og, RF_TIME, "s");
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
    hid_t g = h5io_group(file, RF_PARAMETERS);
    if (g < 0)
        return -1;
    size_t tl = dem_scene_format(s, NULL, 0);
    char *text = malloc(tl);
    int bad = !text;
    if (text) {
        dem_scene_format(s, text, tl);
        bad = h5io_write_string(g, RF_SCENE_INI, text);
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
        bad = cg < 0 || h5io_attr(cg, RF_FLOOR_Z, H5T_NATIVE_DOUBLE, &zero);
        if (cg >= 0)
            H5Gclose(cg);
    }
    H5Gclose(g);
    return bad ? -1 : 0;
}

static int write_h5md_header(hid_t file)
{
    hid_t g = h5io_group(file, RF_H5MD);
    if (g < 0)
        return -1;
    int version[2] = {1, 1}, units_version[2] = {1, 0};
    hid_t a = h5io_group(g, RF_AUTHOR), c = h5io_group(g, RF_CREATOR);
    hid_t m = h5io_group(g, "modules"), u = m >= 0 ? h5io_group(m, "units") : -1;
    /* the units module (H5MD 1.1, module 1.0.0): unit strings of cm, g, s (h5io_unit) */
    const char *cgs = "cgs";
    hid_t sys = H5Tcopy(H5T_C_S1);
    H5Tset_size(sys, H5T_VARIABLE);
    int bad = h5io_attr_array(g, "version", H5T_NATIVE_INT, 2, version) || a < 0 || c < 0 ||
              u < 0 || h5io_attr_string(a, RF_NAME, h5io_author()) ||
              h5io_attr_string(c, RF_NAME, "regolith") ||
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

/* The frames as the caller gives them, keeping each snapshot's step and time for the
 * sidecar. */
struct frame_tap {
    const struct dem_runfile_content *c;
    int64_t *step;
    double *time;
};

static int tap_frame(void *ctx, uint64_t k, enum dem_runfile_element which, int64_t *step,
                     double *time, double (*rows)[3])
{
    struct frame_tap *t = ctx;
    if (t->c->frame(t->c->frame_ctx, k, which, step, time, rows))
        return -1;
    t->step[k] = *step;
    t->time[k] = *time;
    return 0;
}

/* A time-dependent element [F][N][3] filled frame by frame from the content's frames. */
static int write_frames(hid_t all, const struct dem_runfile_content *c,
                        enum dem_runfile_element which)
{
    hid_t g = h5io_group(all, rf_elements[which].name);
    if (g < 0)
        return -1;
    uint64_t n_snap = c->n_snapshots;
    size_t n = c->particles.n;
    hsize_t dims[3] = {n_snap, n, 3}, chunk[3] = {1, n ? n : 1, 3};
    hid_t space = H5Screate_simple(3, dims, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    int bad = 0;
    if (n_snap && n) {
        H5Pset_chunk(dcpl, 3, chunk);
        H5Pset_shuffle(dcpl);
        H5Pset_deflate(dcpl, 4);
    }
    hid_t d = H5Dcreate2(g, RF_VALUE, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    double(*frame)[3] = malloc((n ? n : 1) * sizeof *frame);
    int64_t *step = malloc((n_snap ? n_snap : 1) * sizeof *step);
    double *time = malloc((n_snap ? n_snap : 1) * sizeof *time);
    bad = d < 0 || !frame || !step || !time;
    hsize_t mdims[3] = {1, n, 3};
    hid_t mspace = H5Screate_simple(3, mdims, NULL);
    for (uint64_t k = 0; k < n_snap && !bad; k++) {
        if (c->frame(c->frame_ctx, k, which, &step[k], &time[k], frame)) {
            bad = 1;
            break;
        }
        hsize_t start[3] = {k, 0, 0};
        H5Sselect_hyperslab(space, H5S_SELECT_SET, start, NULL, mdims, NULL);
        if (H5Dwrite(d, H5T_NATIVE_DOUBLE, mspace, space, H5P_DEFAULT, frame) < 0)
            bad = 1;
    }
    hsize_t fs = n_snap;
    if (!bad)
        bad = h5io_write(g, RF_STEP, H5T_NATIVE_INT64, 1, &fs, step, 0) ||
              h5io_write(g, RF_TIME, H5T_NATIVE_DOUBLE, 1, &fs, time, 0);
    if (!bad)
        bad = write_unit(g, RF_TIME, "s");
    if (d >= 0) {
        if (!bad && h5io_unit(d, rf_elements[which].unit))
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
static int write_frame_views(hid_t file, enum dem_runfile_element which, uint64_t n_snap,
                             size_t n)
{
    const char *name = rf_elements[which].name;
    hid_t x = H5Lexists(file, RF_XDMF, H5P_DEFAULT) > 0 ? H5Gopen2(file, RF_XDMF, H5P_DEFAULT)
                                                         : h5io_group(file, RF_XDMF);
    hid_t g = x >= 0 ? h5io_group(x, name) : -1;
    char src[96];
    snprintf(src, sizeof src, RF_ALL_PATH "/%s/" RF_VALUE, name);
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
    if (!bad && which == DEM_RUNFILE_POSITION && n) {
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

static int write_particles(hid_t file, const struct dem_runfile_content *c)
{
    const struct dem_particles_view *p = &c->particles;
    size_t n = p->n;
    hid_t parts = h5io_group(file, RF_PARTICLES);
    hid_t all = parts >= 0 ? h5io_group(parts, RF_ALL) : -1;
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
    bad = bad || h5io_write(all, RF_ID, H5T_NATIVE_UINT64, 1, &dn, p->id, 1) ||
          h5io_write(all, RF_SPECIES, H5T_NATIVE_INT32, 1, &dn, species, 1) ||
          h5io_write(all, RF_RADIUS, H5T_NATIVE_DOUBLE, 1, &dn, radius, 1) ||
          h5io_write(all, RF_MASS, H5T_NATIVE_DOUBLE, 1, &dn, p->mass, 1) ||
          h5io_write(all, RF_LAYER, H5T_NATIVE_INT32, 1, &dn, p->layer, 1) ||
          write_unit(all, RF_RADIUS, "cm") || write_unit(all, RF_MASS, "g");
    for (int e = 0; e < DEM_RUNFILE_N_ELEMENTS && !bad; e++)
        bad = write_frames(all, c, (enum dem_runfile_element)e);
    free(species);
    free(radius);
    H5Gclose(all);
    H5Gclose(parts);
    return bad ? -1 : 0;
}

/* /summary: one attribute per rf_summary row. */
static int write_summary(hid_t file, const struct dem_run_summary *s)
{
    hid_t g = h5io_group(file, RF_SUMMARY);
    if (g < 0)
        return -1;
    int bad = 0;
    for (size_t i = 0; i < RF_N_SUMMARY && !bad; i++) {
        const void *v = (const char *)s + rf_summary[i].offset;
        if (rf_summary[i].type == 's')
            bad = h5io_attr_string(g, rf_summary[i].name, v);
        else if (rf_summary[i].type == 'u')
            bad = h5io_attr(g, rf_summary[i].name, H5T_NATIVE_UINT64, v);
        else if (rf_summary[i].n == 1)
            bad = h5io_attr(g, rf_summary[i].name, H5T_NATIVE_DOUBLE, v);
        else
            bad = h5io_attr_array(g, rf_summary[i].name, H5T_NATIVE_DOUBLE, rf_summary[i].n, v);
    }
    H5Gclose(g);
    return bad ? -1 : 0;
}

/* /bed: which bed the run started from. */
static int write_bed(hid_t file, const struct dem_bed_record *b)
{
    hid_t g = h5io_group(file, RF_BED);
    int bad = g < 0 || h5io_attr_string(g, RF_BED_FILE, b->file) ||
              h5io_attr_string(g, RF_BED_MATERIAL, b->material) ||
              h5io_attr(g, RF_BED_SEED, H5T_NATIVE_UINT64, &b->seed) ||
              h5io_attr_string(g, RF_BED_HASH, b->hash);
    if (g >= 0)
        H5Gclose(g);
    return bad ? -1 : 0;
}

struct material_text {
    char *buf;
    size_t len, used;
};

static int material_cb(void *ctx, const struct dem_scene_key *k)
{
    struct material_text *m = ctx;
    if (strcmp(k->section, "material") && strcmp(k->section, "wall_material"))
        return 0;
    if (m->used < m->len)
        m->used += (size_t)snprintf(m->buf + m->used, m->len - m->used, "%s[%s] %s = %s",
                                    m->used ? "; " : "", k->section, k->key, k->value);
    return 0;
}

void dem_scene_material_text(const struct dem_scene *s, char *buf, size_t len)
{
    struct material_text m = {.buf = buf, .len = len};
    if (len)
        buf[0] = 0;
    dem_scene_each(s, material_cb, &m);
}

/* FNV-1a (64 bits) of a file's bytes as 16 hex digits; -1 if it cannot be read. */
static int hash_file(const char *path, char out[24])
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return -1;
    uint64_t h = 1469598103934665603ull;
    unsigned char buf[65536];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, fp)) > 0)
        for (size_t i = 0; i < got; i++)
            h = (h ^ buf[i]) * 1099511628211ull;
    int bad = ferror(fp);
    fclose(fp);
    snprintf(out, 24, "%016llx", (unsigned long long)h);
    return bad ? -1 : 0;
}

enum dem_status dem_bed_record_read(const char *bed_file, const char *material,
                                    struct dem_bed_record *rec, struct dem_error *err)
{
    memset(rec, 0, sizeof *rec);
    h5io_quiet();
    if (strlen(bed_file) >= sizeof rec->file) {
        return dem_error_set(err, DEM_ERR_INVALID, "%.200s...: bed file name too long", bed_file);
    }
    snprintf(rec->file, sizeof rec->file, "%s", bed_file);
    if (hash_file(bed_file, rec->hash)) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot read the bed file: %s", bed_file,
                             strerror(errno));
    }
    char e[200];
    hid_t f = H5Fopen(bed_file, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        return dem_error_set(err, DEM_ERR_FORMAT, "%s: not a readable HDF5 file (%s)", bed_file,
                             h5io_last_error(e));
    }
    /* a bed file (dem_bed_write) holds the scene it was poured with and its seed */
    char *text = h5io_read_string(f, "scene");
    int bad = !text || h5io_read_attr(f, "seed", H5T_NATIVE_UINT64, &rec->seed);
    H5Fclose(f);
    enum dem_status st = DEM_OK;
    struct dem_scene bs;
    struct dem_error msg = {0};
    if (bad) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: not a regolith bed file (no scene or seed)",
                      bed_file);
        st = DEM_ERR_FORMAT;
    } else if (material) {
        snprintf(rec->material, sizeof rec->material, "%s", material);
    } else if (dem_scene_load_string(&bs, text, bed_file, &msg)) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: the bed's own scene does not load: %.400s",
                      bed_file, msg.message);
        st = DEM_ERR_FORMAT;
    } else {
        dem_scene_material_text(&bs, rec->material, sizeof rec->material);
    }
    free(text);
    return st;
}

/* ---------------------------------------------------------------- XDMF sidecar ----- */

/* The container as a triangle mesh at rest (floor at z = 0), for the sidecar: cylinder and
 * box walls up to height h, the bowl's sphere (centre R above its lowest point) up to its rim
 * and the cylinder above the rim up to h, a floor alone as a square of side 2 h. Returns the
 * number of points; *nt the triangles. */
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
        /* above the rim the wall is a vertical cylinder of the rim's radius (wall.c), up to h */
        double z_rim = r + top, rho = r * sin(th_max);
        if (h > z_rim) {
            size_t rim0 = 1 + (XDMF_RINGS - 1) * XDMF_SEG, up0 = np;
            for (int k = 0; k < XDMF_SEG; k++) {
                double a = 2 * M_PI * k / XDMF_SEG;
                pt[np][0] = rho * cos(a);
                pt[np][1] = rho * sin(a);
                pt[np][2] = h;
                np++;
            }
            for (size_t k = 0; k < XDMF_SEG; k++) {
                size_t k1 = (k + 1) % XDMF_SEG;
                size_t t2[3] = {rim0 + k, rim0 + k1, up0 + k1}, t3[3] = {rim0 + k, up0 + k1, up0 + k};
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
            "Format=\"HDF\">%s:/" RF_XDMF "/%s/%llu</DataItem>\n",
            n, base, name, (unsigned long long)k);
}

/* text with XML's five special characters (& < > " ') replaced by their entities, for every
 * text the sidecar writes into an attribute or an element (malloc'd; NULL if out of memory). */
static char *xml_escaped(const char *text)
{
    char *out = malloc(6 * strlen(text) + 1), *o = out;
    for (const char *c = text; out && *c; c++) {
        const char *e = *c == '&'    ? "&amp;"
                        : *c == '<'  ? "&lt;"
                        : *c == '>'  ? "&gt;"
                        : *c == '"'  ? "&quot;"
                        : *c == '\'' ? "&apos;"
                                     : NULL;
        if (e)
            o += strlen(strcpy(o, e));
        else
            *o++ = *c;
    }
    if (out)
        *o = 0;
    return out;
}

/* The sidecar: two temporal collections, "bed" (the spheres as a Polyvertex grid with
 * radius, species, layer and velocity) and "container" (its walls as triangles, at each
 * snapshot's floor height container_z[k]). */
static int write_xdmf(const char *h5path, size_t n, const double *times, const double *cz,
                      uint64_t n_snap, const struct dem_scene *sc, double wall_h)
{
    char path[DEM_PATH_EXT_LEN];
    if (dem_format(path, DEM_PATH_LEN, "%s", h5path)) {
        errno = ENAMETOOLONG;
        return -1;
    }
    char *dot = strrchr(path, '.');
    if (dot && !strcmp(dot, ".h5"))
        *dot = 0;
    strcat(path, ".xdmf");
    const char *slash = strrchr(h5path, '/');
    char *base = xml_escaped(slash ? slash + 1 : h5path); /* the run file, as the views name it */
    enum { MAXP = 1 + XDMF_SEG * (XDMF_RINGS + 1) + 8, MAXT = 2 * XDMF_SEG * (XDMF_RINGS + 1) + 16 };
    double(*pt)[3] = malloc(MAXP * sizeof *pt);
    size_t(*tri)[3] = malloc(MAXT * sizeof *tri);
    FILE *f = pt && tri && base ? fopen(path, "w") : NULL;
    if (!f) {
        free(pt);
        free(tri);
        free(base);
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
                   "Format=\"HDF\">%s:/" RF_XDMF "/vertices</DataItem>\n    </Topology>\n",
                n, n, base);
        fprintf(f, "    <Geometry GeometryType=\"XYZ\">\n");
        xdmf_frame(f, base, rf_elements[DEM_RUNFILE_POSITION].name, k, n);
        fprintf(f, "    </Geometry>\n");
        const char *attrs[3][3] = {
            {RF_RADIUS, "Float", "8"}, {RF_SPECIES, "Int", "4"}, {RF_LAYER, "Int", "4"}};
        for (int a = 0; a < 3; a++)
            fprintf(f, "    <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                       "     <DataItem Dimensions=\"%zu\" NumberType=\"%s\" Precision=\"%s\" "
                       "Format=\"HDF\">%s:" RF_ALL_PATH "/%s</DataItem>\n    </Attribute>\n",
                    attrs[a][0], n, attrs[a][1], attrs[a][2], base, attrs[a][0]);
        fprintf(f, "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n");
        xdmf_frame(f, base, rf_elements[DEM_RUNFILE_VELOCITY].name, k, n);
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
    free(base);
    return fclose(f) ? -1 : 0;
}

/* The sidecar's frame times and container heights: every snapshot is taken with an
 * observation of the same step, whose container_z is the floor's offset. */
static int write_sidecar(const char *path, const struct dem_runfile_content *c,
                         const int64_t *fstep, const double *ftime)
{
    uint64_t n_snap = c->n_snapshots;
    double *cz = malloc((n_snap ? n_snap : 1) * sizeof *cz);
    if (!cz)
        return -1;
    size_t j = 0;
    for (uint64_t k = 0; k < n_snap; k++) {
        while (j + 1 < c->n_obs && (int64_t)c->obs[j].step < fstep[k])
            j++;
        cz[k] = c->n_obs ? c->obs[j].container_z : 0;
    }
    /* walls drawn a little above the bed's top, or the intruder's if that is higher */
    const struct dem_run_summary *sm = c->summary;
    double wall_h = fmax(1.5 * sm->bed_surface, sm->bed_surface + c->scene->intruder.diameter);
    int rc = write_xdmf(path, c->particles.n, ftime, cz, n_snap, c->scene, wall_h);
    free(cz);
    return rc;
}

enum dem_status dem_runfile_write(const char *path, const struct dem_runfile_content *c,
                                  struct dem_error *err)
{
    h5io_quiet();
    char tmp[DEM_PATH_EXT_LEN], e[200];
    if (strlen(path) >= DEM_PATH_LEN || dem_format(tmp, sizeof tmp, "%s.tmp", path))
        return dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", path);
    uint64_t n_snap = c->n_snapshots;
    int64_t *fstep = calloc(n_snap ? n_snap : 1, sizeof *fstep);
    double *ftime = calloc(n_snap ? n_snap : 1, sizeof *ftime);
    /* assembled in memory and written whole (h5io_mem_commit): a full disk is a clean error */
    hid_t f = fstep && ftime ? h5io_mem_create() : -1;
    if (f < 0) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot create the run file: %s", tmp,
                      fstep && ftime ? h5io_last_error(e) : "out of memory");
        free(fstep);
        free(ftime);
        return DEM_ERR_IO;
    }
    struct frame_tap tap = {.c = c, .step = fstep, .time = ftime};
    struct dem_runfile_content tapped = *c;
    tapped.frame = tap_frame;
    tapped.frame_ctx = &tap;
    int bad = write_h5md_header(f) || write_particles(f, &tapped) ||
              write_frame_views(f, DEM_RUNFILE_POSITION, n_snap, c->particles.n) ||
              write_frame_views(f, DEM_RUNFILE_VELOCITY, n_snap, c->particles.n) ||
              write_observables(f, c->obs, c->n_obs,
                                c->scene->stop.surface_rule == DEM_SURFACE_LOCAL) ||
              write_parameters(f, c->scene, c->derived) || write_summary(f, c->summary) ||
              (c->bed && write_bed(f, c->bed));
    enum dem_status st = DEM_OK;
    if (bad) {
        dem_error_set(err, DEM_ERR_IO, "%s: writing the run file failed: %s", tmp,
                      h5io_last_error(e));
        H5Fclose(f);
        st = DEM_ERR_IO;
    } else if (h5io_mem_commit(f, tmp, err)) {
        st = DEM_ERR_IO;
    } else if (rename(tmp, path)) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot rename the run file into place: %s", path,
                      strerror(errno));
        remove(tmp);
        st = DEM_ERR_IO;
    } else if (write_sidecar(path, c, fstep, ftime)) {
        dem_error_set(err, DEM_ERR_IO, "%s is written, but not its XDMF sidecar for ParaView: %s",
                      path, strerror(errno));
        st = DEM_ERR_IO;
    }
    free(fstep);
    free(ftime);
    return st;
}
