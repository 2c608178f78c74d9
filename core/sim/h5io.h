/* SPDX-License-Identifier: MIT
 * Private HDF5 helpers of the core (see h5io.c). Functions return 0 on success, -1 on an
 * HDF5 failure whose description h5io_last_error() gives. */
#ifndef REGOLITH_H5IO_H
#define REGOLITH_H5IO_H

#include <stdlib.h>

#include <hdf5.h>

#include "dem_error.h"

void h5io_quiet(void);
const char *h5io_last_error(char buf[200]);
/* HDF5's own message for the last failure, appended to e as " (HDF5: ...)" (nothing when HDF5
 * has none), and HDF5's error stack cleared: the one place HDF5's text joins ours. Returns
 * e's status. */
int h5io_append_detail(struct dem_error *e);
hid_t h5io_group(hid_t parent, const char *name);
int h5io_write(hid_t parent, const char *name, hid_t type, int rank, const hsize_t *dims,
               const void *data, int compress);
int h5io_write_string(hid_t parent, const char *name, const char *text);
/* strings are written variable-length UTF-8; the readers take fixed-length ones too */
char *h5io_read_string(hid_t parent, const char *name); /* caller frees */
/* the same; err (if not NULL) says why a string's size was refused (H5IO_MAX_STRING below) */
char *h5io_read_string_e(hid_t parent, const char *name, struct dem_error *err);
int h5io_attr(hid_t obj, const char *name, hid_t type, const void *value);
int h5io_attr_array(hid_t obj, const char *name, hid_t type, hsize_t n, const void *value);
int h5io_attr_string(hid_t obj, const char *name, const char *text);
/* n strings as a 1-D attribute (n == 0: one scalar string) */
int h5io_attr_strings(hid_t obj, const char *name, hsize_t n, const char *const *texts);
/* -1 if missing, not a string, or longer than cap - 1 */
int h5io_read_attr_string(hid_t obj, const char *name, char *buf, size_t cap);
int h5io_read_attr(hid_t obj, const char *name, hid_t type, void *value);
int h5io_read_attr(hid_t obj, const char *name, hid_t type, void *value); /* one element */
int h5io_read_attr_n(hid_t obj, const char *name, hid_t type, size_t n_expected, void *value);
int h5io_read(hid_t parent, const char *name, hid_t type, size_t n_expected, void *data);
long long h5io_count(hid_t parent, const char *name);

/* Bounds on sizes read from a file (issue 24 item 8), so that a corrupt size is refused before
 * anything is allocated: a string at most H5IO_MAX_STRING bytes and the file's size (the
 * string readers above return NULL, with HDF5's last error saying which); a dataset read whole
 * at most H5IO_MAX_BYTES, and what its stored bytes hold (times H5IO_MAX_RATIO, deflate's
 * largest ratio, when filtered). */
#define H5IO_MAX_STRING ((size_t)1 << 24)       /* 16 MiB: a scene text is a few kB */
#define H5IO_MAX_BYTES ((unsigned long long)1 << 34) /* 16 GiB */
#define H5IO_MAX_RATIO 1032.0
/* Can dataset name of parent hold n elements of size bytes? 1 yes, else 0 with the limit
 * exceeded in err. */
int h5io_extent_ok(hid_t parent, const char *name, unsigned long long n, size_t size,
                   struct dem_error *err);

/* The "unit" attribute of an H5MD element's dataset: an ASCII unit string of the H5MD units
 * module ("cm s-1"), variable-length (see h5io.c). */
int h5io_unit(hid_t obj, const char *unit);
/* The author set by dem_provenance_set (or the login name), and a /provenance group in `file`
 * with author, command_line, host, start_time, end_time (ISO 8601 UTC), program_version and
 * git_revision. */
const char *h5io_author(void);
int h5io_provenance(hid_t file);

/* Files written whole: h5io_mem_create() opens an HDF5 file held in memory (the core driver,
 * no backing store); h5io_mem_commit() closes it (every object in it must be closed) and writes
 * its image to `path` with plain write() calls, then fsyncs it. HDF5 itself never writes to
 * disk, so a full disk or a file-size limit is an ordinary write error here, never a
 * half-flushed HDF5 file left open to crash the library at exit. On failure the partial file
 * is removed and err says why, for a full disk as "no space left on device writing PATH (needs
 * ~N MB, M MB free)". f is closed in every case. */
hid_t h5io_mem_create(void);
int h5io_mem_commit(hid_t f, const char *path, struct dem_error *err);

/* The folder of a file path into dir: "a/b.h5" -> "a", "/b.h5" -> "/", "b.h5" -> ".". */
void h5io_dir_of(const char *path, char *dir, size_t n);

#endif
