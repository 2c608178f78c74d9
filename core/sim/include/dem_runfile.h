/* SPDX-License-Identifier: MIT
 * regolith core: the run file, its one writer and reader (core/runfile.c, core/runfile_read.c).
 *
 * A run file is HDF5 laid out as H5MD 1.1 (core/README.md gives the layout): /h5md,
 * /provenance, /particles/all (snapshots of position, velocity and angular velocity, and the
 * per-particle id, species, radius, mass, layer), /observables/<name>/{step,time,value},
 * /parameters (the scene), /summary, /bed (which bed the run started from) and /xdmf (views
 * for the ParaView sidecar). Only these two files know where anything is in it; every other
 * part of regolith writes and reads run files through this header.
 *
 * Units are CGS: lengths in cm, times in s, masses in g.
 */
#ifndef REGOLITH_DEM_RUNFILE_H
#define REGOLITH_DEM_RUNFILE_H

#include <stddef.h>
#include <stdint.h>

#include "dem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ===================================================================== observables ===== */

/* One time series of /observables: its name (the group), its unit in the H5MD units module's
 * grammar (NULL: dimensionless, no unit attribute) and where it is in struct dem_observation
 * (a double). dem_observables lists them in the order of the struct's fields (after step and
 * time), which is also the order of a checkpoint's series rows. */
struct dem_observable_desc {
    const char *name;
    const char *unit;
    size_t offset;
};
#define DEM_N_OBSERVABLES 11
extern const struct dem_observable_desc dem_observables[DEM_N_OBSERVABLES];
/* The run file's layout as JSON: every group, dataset and attribute name, the observables and
 * their units (runfile_layout.c). Written into buf (len, NUL-terminated); returns the length
 * needed. `regolith info --layout` prints it; the Python package reads it (layout.json). */
size_t dem_runfile_layout_json(char *buf, size_t len);
/* local_surface_z, the struct's last field: in a run file only with [stop] surface_rule = local */
extern const struct dem_observable_desc dem_observable_local_surface;

/* The descriptor of an observable by name; NULL if there is none. */
const struct dem_observable_desc *dem_observable_find(const char *name);

/* An observation's value of one observable. */
double dem_observable_value(const struct dem_observable_desc *d, const struct dem_observation *o);

/* ============================================================================ beds ===== */

/* Which bed a run started from, written as the run file's /bed group: the bed file as given,
 * the seed it was poured with, the [material] and [wall_material] keys of the scene it was
 * poured with ("[material] eps_n = 0.5; ..."), and a hash of the file's bytes (FNV-1a, 64 bits,
 * as 16 hex digits) that tells two beds of the same name apart. */
struct dem_bed_record {
    char file[DEM_PATH_LEN];
    char material[2048];
    uint64_t seed;
    char hash[24];
};

/* Fill a record from a bed file written by dem_bed_write. material, if not NULL, replaces the
 * material read from the bed's own scene (a bed rescaled from another one keeps the material
 * that one was poured with). DEM_ERR_IO / DEM_ERR_FORMAT with the reason in err. */
enum dem_status dem_bed_record_read(const char *bed_file, const char *material,
                                    struct dem_bed_record *rec, struct dem_error *err);

/* The [material] and [wall_material] keys of a scene as one line, "[material] eps_n = 0.5; ...",
 * into buf (NUL-terminated, cut at len - 1). */
void dem_scene_material_text(const struct dem_scene *s, char *buf, size_t len);

/* ======================================================================== writing ===== */

/* The three time-dependent elements of /particles/all, in the order a snapshot holds them. */
enum dem_runfile_element {
    DEM_RUNFILE_POSITION,         /* [cm], lab frame */
    DEM_RUNFILE_VELOCITY,         /* [cm s^-1] */
    DEM_RUNFILE_ANGULAR_VELOCITY, /* [rad s^-1] */
};
#define DEM_RUNFILE_N_ELEMENTS 3

/* Snapshot k's step and time, and one element's [n][3] rows. Returns 0, or -1 when it cannot
 * be read (the write then fails). */
typedef int (*dem_runfile_frame_fn)(void *ctx, uint64_t k, enum dem_runfile_element which,
                                    int64_t *step, double *time, double (*rows)[3]);

/* Everything a run file holds. Borrowed: nothing here is freed by the writer. */
struct dem_runfile_content {
    const struct dem_scene *scene;           /* /parameters */
    const struct dem_scene_derived *derived; /* the numbers in force where the scene says auto */
    struct dem_particles_view particles;     /* id, tags (species), x[i][3] (radius), mass, layer */
    const struct dem_observation *obs;       /* /observables, n_obs rows */
    size_t n_obs;
    uint64_t n_snapshots;                    /* snapshots, read through frame(frame_ctx, ...) */
    dem_runfile_frame_fn frame;
    void *frame_ctx;
    const struct dem_run_summary *summary;   /* /summary */
    const struct dem_bed_record *bed;        /* /bed; NULL = none */
};

/* Write a run file: assembled in memory, written whole to "<path>.tmp", flushed and renamed to
 * path, then the XDMF sidecar "<stem>.xdmf" beside it. A full disk is an ordinary
 * DEM_ERR_IO with the sizes in err, leaving no partial file. */
enum dem_status dem_runfile_write(const char *path, const struct dem_runfile_content *c,
                                  struct dem_error *err);

/* Add (or replace) the group /summary/GROUP of a finished run file: one double attribute per
 * names[i] = values[i] (i < n) and, if note is not NULL, a text attribute "note". For numbers
 * a caller measured from the file (core does not interpret them). Atomic: the file is copied to
 * "<path>.tmp", changed there, flushed and renamed over path; on an error path is untouched.
 * Returns DEM_OK, DEM_ERR_INVALID (no path or group, a '/' in group) or DEM_ERR_IO. */
enum dem_status dem_runfile_put_summary_group(const char *path, const char *group, size_t n,
                                              const char *const *names, const double *values,
                                              const char *note, struct dem_error *err);

/* ======================================================================== reading ===== */

struct dem_runfile;
/* The double attributes names[i] (i < n) of /summary/GROUP (dem_runfile_put_summary_group)
 * into values; DEM_ERR_FORMAT naming the first missing one (dem_runfile_error). */
enum dem_status dem_runfile_summary_group(struct dem_runfile *f, const char *group, size_t n,
                                          const char *const *names, double *values);

struct dem_runfile;

/* Open a run file for reading (any file of the layout: only what a reader asks for must be
 * there). DEM_ERR_IO when it cannot be read, DEM_ERR_FORMAT when it is not HDF5; the reason,
 * naming the file, in err. */
enum dem_status dem_runfile_open(struct dem_runfile **out, const char *path, struct dem_error *err);
void dem_runfile_close(struct dem_runfile *f);

/* The last failure's message, "PATH: what (HDF5: detail)", naming the missing or malformed
 * dataset or attribute by its path in the file. */
const char *dem_runfile_error(const struct dem_runfile *f);

/* The summary, version, seed, gravity and sizes (what `regolith info` shows). */
enum dem_status dem_runfile_info(struct dem_runfile *f, struct dem_run_file_info *info);

/* The validated scene as INI text (/parameters/scene_ini); caller frees. NULL if absent. */
char *dem_runfile_scene_text(struct dem_runfile *f);

/* A /parameters value: one attribute of a scene section (dem_scene_key's section and key, or
 * container floor_z). has: 1 when present. A number: DEM_ERR_FORMAT if it is missing or not a
 * number; a string: if missing, not a string or longer than cap - 1. */
int dem_runfile_has_parameter(struct dem_runfile *f, const char *section, const char *key);
enum dem_status dem_runfile_parameter(struct dem_runfile *f, const char *section,
                                      const char *key, double *value);
enum dem_status dem_runfile_parameter_text(struct dem_runfile *f, const char *section,
                                           const char *key, char *buf, size_t cap);

/* One observable's series (malloc'd arrays of n; free with dem_runfile_series_free). */
struct dem_runfile_series {
    size_t n;
    int64_t *step;
    double *time;  /* [s] */
    double *value; /* in the observable's unit */
};
int dem_runfile_has_observable(struct dem_runfile *f, const char *name);
enum dem_status dem_runfile_observable(struct dem_runfile *f, const char *name,
                                       struct dem_runfile_series *s);
void dem_runfile_series_free(struct dem_runfile_series *s);

/* The per-particle data (malloc'd arrays of n; layer and id NULL when the file has none; free
 * with dem_runfile_particles_free). species: 0 small, 1 intruder; radius [cm]; id: the stable
 * particle id of /particles/all/id (row i of every snapshot is particle id[i]). */
struct dem_runfile_particles {
    size_t n;
    double *radius;
    int32_t *species;
    int32_t *layer;
    uint64_t *id;
};
enum dem_status dem_runfile_read_particles(struct dem_runfile *f, struct dem_runfile_particles *p);
void dem_runfile_particles_free(struct dem_runfile_particles *p);

/* The snapshots' steps and times (malloc'd, *n of each; free both). No snapshot is an error. */
enum dem_status dem_runfile_snapshots(struct dem_runfile *f, int64_t **step, double **time,
                                      size_t *n);
/* Snapshot k of one element into rows [n_particles][3]. The element's dataset is checked
 * against n_particles and the snapshot count on first use. has: 1 when the element is there. */
int dem_runfile_has_element(struct dem_runfile *f, enum dem_runfile_element which);
enum dem_status dem_runfile_snapshot(struct dem_runfile *f, enum dem_runfile_element which,
                                     size_t k, size_t n_particles, double (*rows)[3]);

/* Which of core's files an HDF5 file is: a run file (/summary and /h5md/creator "regolith"), a
 * bed (dem_bed_write) or a checkpoint (dem_run_checkpoint); DEM_FILE_OTHER for anything else,
 * an unreadable file or one that is not HDF5. */
enum dem_file_kind { DEM_FILE_OTHER, DEM_FILE_RUN, DEM_FILE_BED, DEM_FILE_CHECKPOINT };
enum dem_file_kind dem_file_kind(const char *path);

/* The run's /bed record; DEM_ERR_FORMAT when the run did not start from a bed file. */
enum dem_status dem_runfile_bed(struct dem_runfile *f, struct dem_bed_record *rec);

#ifdef __cplusplus
}
#endif

#endif
