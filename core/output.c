/* SPDX-License-Identifier: MIT
 * The run file: HDF5 laid out as H5MD 1.1 (core/README.md gives the layout), written once at
 * the end of a run to a temporary file, flushed and renamed; an XDMF sidecar lets ParaView open
 * the snapshots. Also reads a run file's summary back for `regolith info`.
 *
 *   /h5md                         version [1, 1], author, creator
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

#include "dem_internal.h"
#include "h5io.h"

static const char *const obs_names[] = {
    NULL,           "time_",         "cycle",           "phase",
    "container_z",  "container_vz",  "intruder_z",      "median_small_z",
    "surfaced",     "kinetic_energy", "max_overlap_ratio", "top_layer_z",
    "bottom_layer_z"};
static const char *const obs_units[] = {NULL,   "s",   "-",   "rad", "cm", "cm/s", "cm",
                                        "cm",   "-",   "erg", "-",   "cm", "cm"};

static int write_unit(hid_t parent, const char *name, const char *unit)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    int rc = h5io_attr_string(d, "unit", unit);
    H5Dclose(d);
    return rc;
}

/* /observables/<name>/{step, time, value} from the series. */
static int write_observables(hid_t file, const struct dem_observation *o, size_t n)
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
    for (int f = 2; f < 13 && !bad; f++) {
        for (size_t i = 0; i < n; i++) {
            const double row[13] = {0,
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
                                    o[i].bottom_layer_z};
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
    int version[2] = {1, 1};
    hid_t a = h5io_group(g, "author"), c = h5io_group(g, "creator");
    int bad = h5io_attr_array(g, "version", H5T_NATIVE_INT, 2, version) || a < 0 || c < 0 ||
              h5io_attr_string(a, "name", "regolith") ||
              h5io_attr_string(c, "name", "regolith") ||
              h5io_attr_string(c, "version", REGOLITH_VERSION);
    if (a >= 0)
        H5Gclose(a);
    if (c >= 0)
        H5Gclose(c);
    H5Gclose(g);
    return bad ? -1 : 0;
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
    if (d >= 0) {
        if (!bad && h5io_attr_string(d, "unit", unit))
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
    hid_t st = H5Tcopy(H5T_C_S1);
    H5Tset_size(st, 5);
    const char bnd[3][5] = {"none", "none", "none"};
    int bad = box < 0 || h5io_attr(box, "dimension", H5T_NATIVE_INT, &dim) ||
              h5io_attr_array(box, "boundary", st, 3, bnd);
    H5Tclose(st);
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
          write_frames(all, "velocity", "cm/s", spool, n_snap, n, 1, record) ||
          write_frames(all, "angular_velocity", "rad/s", spool, n_snap, n, 2, record);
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

static int write_xdmf(const char *h5path, size_t n, const double *times, uint64_t n_snap)
{
    char path[4200];
    snprintf(path, sizeof path, "%.4090s", h5path);
    char *dot = strrchr(path, '.');
    if (dot && !strcmp(dot, ".h5"))
        *dot = 0;
    strcat(path, ".xdmf");
    const char *base = strrchr(h5path, '/');
    base = base ? base + 1 : h5path;
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
               "  <Grid Name=\"bed\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (uint64_t k = 0; k < n_snap; k++) {
        fprintf(f, "   <Grid Name=\"frame%llu\" GridType=\"Uniform\">\n    <Time Value=\"%.9g\"/>\n",
                (unsigned long long)k, times[k]);
        fprintf(f, "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\"/>\n", n);
        fprintf(f, "    <Geometry GeometryType=\"XYZ\">\n"
                   "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"%zu 3\">\n"
                   "      <DataItem Dimensions=\"3 3\" Format=\"XML\">%llu 0 0 1 1 1 1 %zu 3</DataItem>\n"
                   "      <DataItem Dimensions=\"%llu %zu 3\" NumberType=\"Float\" Precision=\"8\" "
                   "Format=\"HDF\">%s:/particles/all/position/value</DataItem>\n"
                   "     </DataItem>\n    </Geometry>\n",
                n, (unsigned long long)k, n, (unsigned long long)n_snap, n, base);
        const char *attrs[3][3] = {{"radius", "Float", "8"}, {"species", "Int", "4"},
                                   {"layer", "Int", "4"}};
        for (int a = 0; a < 3; a++)
            fprintf(f, "    <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                       "     <DataItem Dimensions=\"%zu\" NumberType=\"%s\" Precision=\"%s\" "
                       "Format=\"HDF\">%s:/particles/all/%s</DataItem>\n    </Attribute>\n",
                    attrs[a][0], n, attrs[a][1], attrs[a][2], base, attrs[a][0]);
        fprintf(f, "   </Grid>\n");
    }
    fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
    return fclose(f) ? -1 : 0;
}

enum dem_status dem_run_write_output(struct dem_run *r, char *err, size_t len)
{
    h5io_quiet();
    const char *path = dem_run_output_path(r);
    char tmp[4200], e[200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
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
              write_observables(f, obs, n_obs) ||
              write_parameters(f, dem_run_scene(r), dem_run_derived(r)) ||
              write_summary(f, &sm);
    if (H5Fclose(f) < 0)
        bad = 1;
    int fd = open(tmp, O_RDONLY);
    if (fd >= 0) {
        if (fsync(fd))
            bad = 1;
        close(fd);
    }
    if (bad) {
        snprintf(err, len, "%s: writing the run file failed: %s", tmp, h5io_last_error(e));
        remove(tmp);
        return DEM_ERR_IO;
    }
    if (rename(tmp, path)) {
        snprintf(err, len, "%s: cannot rename the run file into place: %s", path,
                 strerror(errno));
        return DEM_ERR_IO;
    }
    double *times = malloc((n_snap ? n_snap : 1) * sizeof *times);
    if (times) {
        for (uint64_t k = 0; k < n_snap; k++) {
            double head[2] = {0, 0};
            if (fseek(spool, (long)(k * record), SEEK_SET) == 0 &&
                fread(head, sizeof head, 1, spool) == 1)
                times[k] = head[1];
        }
        if (write_xdmf(path, w->p.n, times, n_snap)) {
            free(times);
            snprintf(err, len, "%s: cannot write the XDMF sidecar", path);
            return DEM_ERR_IO;
        }
        free(times);
    }
    /* the run is safe in its file: the spool and checkpoints are no longer needed */
    remove(dem_run_spool_path(r));
    char ck[4200];
    snprintf(ck, sizeof ck, "%s", dem_run_checkpoint_path(r));
    remove(ck);
    strncat(ck, ".prev", sizeof ck - strlen(ck) - 1);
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
    hid_t t32 = H5Tcopy(H5T_C_S1);
    H5Tset_size(t32, 32);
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
        h5io_read_attr(sg, "stopped_by", t32, s->stopped_by) ||
        h5io_read_attr(pg, "program_version", t32, info->program_version) ||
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
    H5Tclose(t32);
    if (sg >= 0)
        H5Gclose(sg);
    if (pg >= 0)
        H5Gclose(pg);
    H5Fclose(f);
    return st;
}
