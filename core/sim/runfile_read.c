/* SPDX-License-Identifier: MIT
 * The run file's reader (the writer is runfile.c; the names are runfile_layout.h's): the
 * summary, the scene, /parameters values, observables by name, the per-particle data and
 * snapshot k, for `regolith info`, `render`, `sweep collect` and the scaling commands. Every
 * failure names the file and the dataset or attribute by its path in the file. Strings are
 * read variable-length or fixed-length (files written before issue 13), numbers converted
 * by HDF5 from any size of the same class as long as h5io's checks pass. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem_runfile.h"
#include "h5io.h"
#include "runfile_layout.h"

struct dem_runfile {
    char path[DEM_PATH_LEN];
    hid_t file;
    hid_t elem[DEM_RUNFILE_N_ELEMENTS]; /* open [F][N][3] datasets, -1 until first use */
    struct dem_error err[1];            /* the last failure (dem_runfile_error) */
};

/* "PATH: what (HDF5: detail)" into f->err; returns DEM_ERR_FORMAT. */
__attribute__((format(printf, 2, 3))) static enum dem_status fail(struct dem_runfile *f,
                                                                 const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dem_error_vset(f->err, DEM_ERR_FORMAT, fmt, ap);
    va_end(ap);
    dem_error_prefix(f->err, "%s: ", f->path);
    return h5io_append_detail(f->err);
}

/* Does an object exist at this absolute path? (H5Lexists needs every parent to exist.) */
static int exists(hid_t file, const char *path)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++)
        if (*p == '/' || *p == 0) {
            char c = *p;
            *p = 0;
            if (H5Lexists(file, buf, H5P_DEFAULT) <= 0)
                return 0;
            if (!c)
                return 1;
            *p = c;
        }
}

/* A whole 1-D dataset as mem_type into a new array; *n = 0: any length (set), else that. */
static void *read_1d(struct dem_runfile *f, const char *path, hid_t mem_type, size_t size,
                     size_t *n)
{
    if (!exists(f->file, path)) {
        fail(f, "missing dataset %s", path);
        return NULL;
    }
    hid_t ds = H5Dopen2(f->file, path, H5P_DEFAULT), sp = ds >= 0 ? H5Dget_space(ds) : -1;
    hsize_t dims[2] = {0, 0};
    int rank = sp >= 0 ? H5Sget_simple_extent_dims(sp, dims, NULL) : -1;
    if (sp >= 0)
        H5Sclose(sp);
    if (ds >= 0)
        H5Dclose(ds);
    void *buf = NULL;
    struct dem_error e = {0};
    if (rank != 1 || (*n && dims[0] != *n))
        fail(f, "%s must be 1-D of length %zu, has rank %d and length %llu", path, *n, rank,
             (unsigned long long)dims[0]);
    else if (!h5io_extent_ok(f->file, path, (unsigned long long)dims[0], size, &e))
        fail(f, "%s", e.message); /* a corrupt length, not allocated */
    else if (!(buf = malloc((dims[0] ? dims[0] : 1) * size)))
        fail(f, "out of memory reading %s", path);
    else if (h5io_read(f->file, path, mem_type, (size_t)dims[0], buf)) {
        fail(f, "cannot read %s", path);
        free(buf);
        buf = NULL;
    } else {
        *n = (size_t)dims[0];
    }
    return buf;
}

enum dem_status dem_runfile_open(struct dem_runfile **out, const char *path, struct dem_error *err)
{
    *out = NULL;
    h5io_quiet();
    if (access(path, R_OK) != 0) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    }
    struct dem_runfile *f = calloc(1, sizeof *f);
    if (!f) {
        return dem_error_set(err, DEM_ERR_NOMEM, "%s: out of memory", path);
    }
    if (dem_format(f->path, sizeof f->path, "%s", path)) {
        free(f);
        return dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", path);
    }
    for (int e = 0; e < DEM_RUNFILE_N_ELEMENTS; e++)
        f->elem[e] = -1;
    f->file = H5Fis_hdf5(path) > 0 ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
    if (f->file < 0) {
        fail(f, "not an HDF5 file");
        dem_error_copy(err, f->err);
        free(f);
        return DEM_ERR_FORMAT;
    }
    *out = f;
    return DEM_OK;
}

void dem_runfile_close(struct dem_runfile *f)
{
    if (!f)
        return;
    for (int e = 0; e < DEM_RUNFILE_N_ELEMENTS; e++)
        if (f->elem[e] >= 0)
            H5Dclose(f->elem[e]);
    H5Fclose(f->file);
    free(f);
}

const char *dem_runfile_error(const struct dem_runfile *f)
{
    return dem_error_message(f->err);
}

/* ------------------------------------------------------------ summary, scene ----- */

static int read_summary(hid_t g, struct dem_run_summary *s)
{
    for (size_t i = 0; i < RF_N_SUMMARY; i++) {
        void *v = (char *)s + rf_summary[i].offset;
        if (rf_summary[i].optional && H5Aexists(g, rf_summary[i].name) <= 0) {
            *(double *)v = NAN;
            continue;
        }
        int bad = rf_summary[i].type == 's'
                      ? h5io_read_attr_string(g, rf_summary[i].name, v, sizeof s->stopped_by)
                  : rf_summary[i].type == 'u'
                      ? h5io_read_attr(g, rf_summary[i].name, H5T_NATIVE_UINT64, v)
                      : h5io_read_attr_n(g, rf_summary[i].name, H5T_NATIVE_DOUBLE,
                                         rf_summary[i].n, v);
        if (bad)
            return -1;
    }
    return 0;
}

enum dem_status dem_runfile_info(struct dem_runfile *f, struct dem_run_file_info *info)
{
    memset(info, 0, sizeof *info);
    hid_t sg = exists(f->file, "/" RF_SUMMARY) ? H5Gopen2(f->file, RF_SUMMARY, H5P_DEFAULT) : -1;
    hid_t pg = exists(f->file, "/" RF_PARAMETERS) ? H5Gopen2(f->file, RF_PARAMETERS, H5P_DEFAULT)
                                                  : -1;
    enum dem_status st = DEM_OK;
    if (sg < 0 || pg < 0 || read_summary(sg, &info->summary) ||
        h5io_read_attr_string(pg, "program_version", info->program_version,
                              sizeof info->program_version) ||
        h5io_read_attr(pg, "seed", H5T_NATIVE_UINT64, &info->seed) ||
        h5io_read_attr(pg, "a_g", H5T_NATIVE_DOUBLE, &info->a_g)) {
        st = fail(f, "not a regolith run file (no /%s or /%s)", RF_SUMMARY, RF_PARAMETERS);
    } else {
        long long np = h5io_count(f->file, RF_ALL_PATH "/" RF_RADIUS);
        long long ns = h5io_count(f->file, RF_ALL_PATH "/position/" RF_STEP);
        char obs[96];
        snprintf(obs, sizeof obs, "/" RF_OBSERVABLES "/%s/" RF_STEP, dem_observables[0].name);
        long long no = h5io_count(f->file, obs);
        if (np < 0 || ns < 0 || no < 0)
            st = fail(f, "the particle or observable groups are missing");
        info->n_particles = np > 0 ? (uint64_t)np : 0;
        info->n_snapshots = ns > 0 ? (uint64_t)ns : 0;
        info->n_observations = no > 0 ? (uint64_t)no : 0;
        info->failed = !strncmp(info->summary.stopped_by, DEM_STOPPED_BY_ERROR,
                                strlen(DEM_STOPPED_BY_ERROR));
    }
    if (sg >= 0)
        H5Gclose(sg);
    if (pg >= 0)
        H5Gclose(pg);
    return st;
}

char *dem_runfile_scene_text(struct dem_runfile *f)
{
    return exists(f->file, "/" RF_PARAMETERS "/" RF_SCENE_INI)
               ? h5io_read_string(f->file, "/" RF_PARAMETERS "/" RF_SCENE_INI)
               : NULL;
}

enum dem_status dem_run_file_read(const char *path, struct dem_run_file_info *info,
                                  char **scene_text, struct dem_error *err)
{
    memset(info, 0, sizeof *info);
    if (scene_text)
        *scene_text = NULL;
    struct dem_runfile *f;
    enum dem_status st = dem_runfile_open(&f, path, err);
    if (st)
        return st == DEM_ERR_IO ? DEM_ERR_FORMAT : st;
    if ((st = dem_runfile_info(f, info)))
        dem_error_copy(err, f->err);
    else if (scene_text)
        *scene_text = dem_runfile_scene_text(f);
    dem_runfile_close(f);
    return st;
}

/* ---------------------------------------------------------------- parameters ----- */

static void attr_path(char *buf, size_t n, const char *section)
{
    snprintf(buf, n, "/" RF_PARAMETERS "/%s", section);
}

int dem_runfile_has_parameter(struct dem_runfile *f, const char *section, const char *key)
{
    char g[160];
    attr_path(g, sizeof g, section);
    return exists(f->file, g) && H5Aexists_by_name(f->file, g, key, H5P_DEFAULT) > 0;
}

enum dem_status dem_runfile_parameter(struct dem_runfile *f, const char *section,
                                      const char *key, double *value)
{
    char g[160];
    attr_path(g, sizeof g, section);
    if (!dem_runfile_has_parameter(f, section, key))
        return fail(f, "missing attribute %s of %s", key, g);
    hid_t gr = H5Gopen2(f->file, g, H5P_DEFAULT);
    int bad = gr < 0 || h5io_read_attr(gr, key, H5T_NATIVE_DOUBLE, value);
    if (gr >= 0)
        H5Gclose(gr);
    return bad ? fail(f, "attribute %s of %s is not a number", key, g) : DEM_OK;
}

enum dem_status dem_runfile_parameter_text(struct dem_runfile *f, const char *section,
                                           const char *key, char *buf, size_t cap)
{
    char g[160];
    attr_path(g, sizeof g, section);
    hid_t gr = dem_runfile_has_parameter(f, section, key) ? H5Gopen2(f->file, g, H5P_DEFAULT)
                                                          : -1;
    int bad = gr < 0 || h5io_read_attr_string(gr, key, buf, cap);
    if (gr >= 0)
        H5Gclose(gr);
    return bad ? fail(f, "missing or unreadable string attribute %s of %s", key, g) : DEM_OK;
}

/* --------------------------------------------------------------- observables ----- */

static void series_path(char *buf, size_t n, const char *name, const char *what)
{
    snprintf(buf, n, "/" RF_OBSERVABLES "/%s%s%s", name, what ? "/" : "", what ? what : "");
}

int dem_runfile_has_observable(struct dem_runfile *f, const char *name)
{
    char g[160];
    series_path(g, sizeof g, name, NULL);
    return exists(f->file, g);
}

void dem_runfile_series_free(struct dem_runfile_series *s)
{
    free(s->step);
    free(s->time);
    free(s->value);
    memset(s, 0, sizeof *s);
}

enum dem_status dem_runfile_observable(struct dem_runfile *f, const char *name,
                                       struct dem_runfile_series *s)
{
    memset(s, 0, sizeof *s);
    char p_step[160], p_time[160], p_value[160];
    series_path(p_step, sizeof p_step, name, RF_STEP);
    series_path(p_time, sizeof p_time, name, RF_TIME);
    series_path(p_value, sizeof p_value, name, RF_VALUE);
    size_t n = 0;
    if ((s->step = read_1d(f, p_step, H5T_NATIVE_INT64, sizeof *s->step, &n)) &&
        (s->time = read_1d(f, p_time, H5T_NATIVE_DOUBLE, sizeof *s->time, &n)) &&
        (s->value = read_1d(f, p_value, H5T_NATIVE_DOUBLE, sizeof *s->value, &n))) {
        s->n = n;
        return DEM_OK;
    }
    dem_runfile_series_free(s);
    return DEM_ERR_FORMAT;
}

/* ----------------------------------------------------------------- particles ----- */

void dem_runfile_particles_free(struct dem_runfile_particles *p)
{
    free(p->radius);
    free(p->species);
    free(p->layer);
    free(p->id);
    memset(p, 0, sizeof *p);
}

enum dem_status dem_runfile_read_particles(struct dem_runfile *f, struct dem_runfile_particles *p)
{
    memset(p, 0, sizeof *p);
    size_t n = 0;
    if (!(p->radius =
              read_1d(f, RF_ALL_PATH "/" RF_RADIUS, H5T_NATIVE_DOUBLE, sizeof(double), &n)) ||
        !(p->species =
              read_1d(f, RF_ALL_PATH "/" RF_SPECIES, H5T_NATIVE_INT32, sizeof(int32_t), &n)) ||
        (exists(f->file, RF_ALL_PATH "/" RF_LAYER) &&
         !(p->layer =
               read_1d(f, RF_ALL_PATH "/" RF_LAYER, H5T_NATIVE_INT32, sizeof(int32_t), &n))) ||
        (exists(f->file, RF_ALL_PATH "/" RF_ID) &&
         !(p->id = read_1d(f, RF_ALL_PATH "/" RF_ID, H5T_NATIVE_UINT64, sizeof(uint64_t), &n)))) {
        dem_runfile_particles_free(p);
        return DEM_ERR_FORMAT;
    }
    if (!p->layer) /* say what is missing, should a caller need the layers */
        fail(f, "missing dataset %s", RF_ALL_PATH "/" RF_LAYER);
    p->n = n;
    return DEM_OK;
}

static void element_path(char *buf, size_t n, enum dem_runfile_element which, const char *what)
{
    snprintf(buf, n, RF_ALL_PATH "/%s/%s", rf_elements[which].name, what);
}

enum dem_status dem_runfile_snapshots(struct dem_runfile *f, int64_t **step, double **time,
                                      size_t *n)
{
    char p_step[160], p_time[160], group[160];
    element_path(p_step, sizeof p_step, DEM_RUNFILE_POSITION, RF_STEP);
    element_path(p_time, sizeof p_time, DEM_RUNFILE_POSITION, RF_TIME);
    snprintf(group, sizeof group, RF_ALL_PATH "/%s", rf_elements[DEM_RUNFILE_POSITION].name);
    *n = 0;
    *time = NULL;
    if (!(*step = read_1d(f, p_step, H5T_NATIVE_INT64, sizeof **step, n)) ||
        !(*time = read_1d(f, p_time, H5T_NATIVE_DOUBLE, sizeof **time, n)) || *n == 0) {
        if (*step && *time && *n == 0)
            fail(f, "no snapshots in %s", group);
        free(*step);
        free(*time);
        *step = NULL;
        *time = NULL;
        *n = 0;
        return DEM_ERR_FORMAT;
    }
    return DEM_OK;
}

int dem_runfile_has_element(struct dem_runfile *f, enum dem_runfile_element which)
{
    char p[160];
    element_path(p, sizeof p, which, RF_VALUE);
    return exists(f->file, p);
}

/* Open an element's [F][N][3] dataset, checking its shape. */
static enum dem_status open_element(struct dem_runfile *f, enum dem_runfile_element which,
                                    size_t n_particles)
{
    char p[160];
    element_path(p, sizeof p, which, RF_VALUE);
    long long n_frames = -1;
    char p_step[160];
    element_path(p_step, sizeof p_step, DEM_RUNFILE_POSITION, RF_STEP);
    if (exists(f->file, p_step))
        n_frames = h5io_count(f->file, p_step);
    hid_t ds = exists(f->file, p) ? H5Dopen2(f->file, p, H5P_DEFAULT) : -1;
    if (ds < 0)
        return fail(f, "missing dataset %s", p);
    hid_t sp = H5Dget_space(ds), ft = H5Dget_type(ds);
    hsize_t d[3] = {0, 0, 0};
    int rank = H5Sget_simple_extent_ndims(sp);
    if (rank == 3)
        H5Sget_simple_extent_dims(sp, d, NULL);
    int is_float = ft >= 0 && H5Tget_class(ft) == H5T_FLOAT;
    H5Sclose(sp);
    if (ft >= 0)
        H5Tclose(ft);
    if (rank != 3 || (long long)d[0] != n_frames || d[1] != n_particles || d[2] != 3 ||
        !is_float) {
        H5Dclose(ds);
        return fail(f, "%s must be [%lld][%zu][3] (frames, particles, xyz) of numbers, is rank "
                       "%d [%llu][%llu][%llu]",
                    p, n_frames, n_particles, rank, (unsigned long long)d[0],
                    (unsigned long long)d[1], (unsigned long long)d[2]);
    }
    f->elem[which] = ds;
    return DEM_OK;
}

enum dem_status dem_runfile_snapshot(struct dem_runfile *f, enum dem_runfile_element which,
                                     size_t k, size_t n_particles, double (*rows)[3])
{
    enum dem_status st;
    if (f->elem[which] < 0 && (st = open_element(f, which, n_particles)))
        return st;
    hid_t ds = f->elem[which];
    hsize_t start[3] = {k, 0, 0}, count[3] = {1, n_particles, 3}, mdim[2] = {n_particles, 3};
    hid_t fs = H5Dget_space(ds), ms = H5Screate_simple(2, mdim, NULL);
    hsize_t d[3] = {0, 0, 0};
    H5Sget_simple_extent_dims(fs, d, NULL);
    herr_t e = k < d[0] && d[1] == n_particles
                   ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL)
                   : -1;
    if (e >= 0)
        e = H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, rows);
    H5Sclose(ms);
    H5Sclose(fs);
    if (e < 0)
        return fail(f, "cannot read snapshot %zu of %s", k, rf_elements[which].name);
    return DEM_OK;
}

/* ----------------------------------------------------------------------- bed ----- */

enum dem_status dem_runfile_bed(struct dem_runfile *f, struct dem_bed_record *rec)
{
    memset(rec, 0, sizeof *rec);
    if (!exists(f->file, "/" RF_BED))
        return fail(f, "no /%s group: the run did not start from a bed file", RF_BED);
    hid_t g = H5Gopen2(f->file, RF_BED, H5P_DEFAULT);
    int bad = g < 0 || h5io_read_attr_string(g, RF_BED_FILE, rec->file, sizeof rec->file) ||
              h5io_read_attr_string(g, RF_BED_MATERIAL, rec->material, sizeof rec->material);
    /* seed and hash since issue 12's last item; sweeps wrote file and material before */
    if (!bad && h5io_read_attr(g, RF_BED_SEED, H5T_NATIVE_UINT64, &rec->seed))
        rec->seed = 0;
    if (!bad && h5io_read_attr_string(g, RF_BED_HASH, rec->hash, sizeof rec->hash))
        rec->hash[0] = 0;
    if (g >= 0)
        H5Gclose(g);
    return bad ? fail(f, "/%s has no file or material attribute", RF_BED) : DEM_OK;
}

/* ----------------------------------------------------------------- file kind ----- */

enum dem_file_kind dem_file_kind(const char *path)
{
    h5io_quiet();
    if (H5Fis_hdf5(path) <= 0)
        return DEM_FILE_OTHER;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0)
        return DEM_FILE_OTHER;
    char kind[64] = "", creator[64] = "";
    enum dem_file_kind k = DEM_FILE_OTHER;
    /* beds and checkpoints say what they are in a root attribute (pour.c, run.c) */
    if (!h5io_read_attr_string(f, "kind", kind, sizeof kind) && !strcmp(kind, "regolith bed"))
        k = DEM_FILE_BED;
    else if (!strcmp(kind, "regolith checkpoint"))
        k = DEM_FILE_CHECKPOINT;
    else if (H5Lexists(f, RF_SUMMARY, H5P_DEFAULT) > 0 && exists(f, "/" RF_H5MD "/" RF_CREATOR)) {
        hid_t c = H5Gopen2(f, "/" RF_H5MD "/" RF_CREATOR, H5P_DEFAULT);
        if (c >= 0 && !h5io_read_attr_string(c, RF_NAME, creator, sizeof creator) &&
            !strcmp(creator, "regolith"))
            k = DEM_FILE_RUN;
        if (c >= 0)
            H5Gclose(c);
    }
    H5Fclose(f);
    return k;
}

enum dem_status dem_runfile_summary_group(struct dem_runfile *f, const char *group, size_t n,
                                          const char *const *names, double *values)
{
    char path[512];
    if (dem_format(path, sizeof path, "/" RF_SUMMARY "/%s", group) || !exists(f->file, path))
        return fail(f, "missing group /" RF_SUMMARY "/%.200s", group);
    hid_t g = H5Gopen2(f->file, path, H5P_DEFAULT);
    if (g < 0)
        return fail(f, "cannot open %s", path);
    enum dem_status st = DEM_OK;
    for (size_t i = 0; i < n && !st; i++)
        if (h5io_read_attr(g, names[i], H5T_NATIVE_DOUBLE, &values[i]))
            st = fail(f, "%s: missing or unreadable attribute %s", path, names[i]);
    H5Gclose(g);
    return st;
}
