/* SPDX-License-Identifier: MIT
 * Helpers the sub-commands share: resolving a scene's gravity (a named body comes from the
 * seismic module's body table, data/bodies.csv) and the data directory. */
#ifndef REGOLITH_PIPELINE_UTIL_H
#define REGOLITH_PIPELINE_UTIL_H

#include <limits.h>
#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#include "dem.h"

/* Buffer sizes: a file name (PATH_MAX), one with room for a suffix or a file name beside it
 * (".ckpt.prev", "/scenes/NAME.ini"), and a message or a line of text. */
#define PIPELINE_PATH PATH_MAX
#define PIPELINE_PATH_EXT (PIPELINE_PATH + 104)
#define PIPELINE_MSG 4096

/* The data directory: $REGOLITH_DATA; else, for the binary of a build tree, the source tree's
 * data/; else the installed one: <executable's folder>/../share/regolith (a moved or DESTDIR
 * prefix), then <prefix>/share/regolith as configured. The first that holds bodies.csv. */
const char *pipeline_data_dir(void);

/* A scene file: NAME itself when it exists or names a folder; else NAME or NAME.ini in the
 * scenes/ folder of the data folders above, in that order (first found, written into buf);
 * else NAME (so the error names what the user typed). */
const char *pipeline_find_scene(const char *name, char *buf, size_t cap);

/* When name (a path; what: "scene" or "plan") does not exist: 1 and a message in err naming
 * where it was looked for (with searched set, NAME.ini in every data folder's subdir, as
 * pipeline_find_scene looks) and the nearest .ini name found there (edit distance, as the scene
 * loader suggests keys), "scene 'quik' not found: no such file, nor .../scenes/quik.ini; did
 * you mean quick? ...". 0 when name exists (its loader reports anything else). */
int pipeline_explain_missing(const char *what, const char *name, const char *subdir,
                             int searched, struct dem_error *err);

/* Print the scenes of the first data folder that has any, each with its first comment line.
 * Returns -1 (after a message on stderr) when none is found. */
int pipeline_list_scenes(FILE *out);

/* The gravity magnitude a_g [cm s^-2] of a scene; a body is looked up in bodies.csv.
 * Returns 0, or -1 with a message (naming the known bodies for an unknown one). */
int pipeline_gravity(const struct dem_scene *s, double *a_g, struct dem_error *err);

/* SIGINT and SIGTERM set a flag the long-running commands poll (they then checkpoint and stop);
 * reset clears it (a forked worker starts clean). */
void pipeline_catch_stop_signals(void);
int pipeline_stop_requested(void);
void pipeline_stop_reset(void);

/* Monotonic wall clock [s], and a duration for progress lines ("42 s", "3.5 min", "1.2 h";
 * "--" when unknown). */
double pipeline_now(void);
void pipeline_format_duration(double seconds, char *buf, size_t n);

/* Strict option values, for every command: the whole string must be the number (no blanks, no
 * trailing text, no sign on a whole number), finite, and within [min, max].  On failure writes
 * "OPTION: expects ..., got 'TEXT'" into err and returns -1; 0 on success (out untouched on failure).
 * Whole numbers are read as integers (never through a double), so 2^53 + 1 survives. */
int pipeline_parse_u64(const char *option, const char *text, uint64_t min, uint64_t max,
                       uint64_t *out, struct dem_error *err);
int pipeline_parse_double(const char *option, const char *text, double min, double max, double *out,
                          struct dem_error *err);

/* The shortest decimal text that reads back (strtod) to exactly x: "0.7" for the double nearest
 * 0.7, never "0.69999999999999996". For scene values shown to people; files keep %.17g. */
void pipeline_format_shortest(double x, char *buf, size_t n);

/* A scene text (dem_scene_format's "key = value" lines) with every plain number rewritten by
 * pipeline_format_shortest, for printing; returns a new string (NULL if out of memory). */
char *pipeline_scene_text_for_people(const char *text);

/* What an existing path holds, so a command never replaces a file it did not write. */
enum pipeline_file_kind {
    PIPELINE_FILE_NONE,        /* nothing there */
    PIPELINE_FILE_RUN,         /* a regolith run file (H5MD with /summary, creator regolith) */
    PIPELINE_FILE_BED,         /* a regolith bed file */
    PIPELINE_FILE_CHECKPOINT,  /* a regolith checkpoint */
    PIPELINE_FILE_OTHER,       /* any other regular file */
    PIPELINE_FILE_NOT_REGULAR  /* a folder, device, FIFO, ... */
};
enum pipeline_file_kind pipeline_file_kind(const char *path);
const char *pipeline_file_kind_name(enum pipeline_file_kind k);

/* 1 when a and b exist and are the same file (same device and inode: hard links and symlinks
 * included). */
int pipeline_same_file(const char *a, const char *b);

/* The first of n_inputs paths (NULL entries skipped) that path would overwrite: the same file
 * (pipeline_same_file: through any link), or the same name once both folders are resolved (so
 * an output not written yet is caught too). Its index, or -1. */
long pipeline_input_of(const char *path, const char *const *inputs, size_t n_inputs);
/* pipeline_input_of as a check: 0, or -1 with "OPTION PATH: is the input IN; ..." in err. */
int pipeline_check_not_input(const char *option, const char *path, const char *const *inputs,
                             size_t n_inputs, struct dem_error *err);

/* Check an output path before any work starts: not empty, not a folder, in an existing folder
 * that can be written, never the same file as one of the inputs (n_inputs paths, NULL entries
 * skipped), and an existing file there only replaced when it is of kind `replaceable` or
 * `force` is set. Returns 0, or -1 with "OPTION PATH: why" in err. */
int pipeline_check_output(const char *option, const char *path, enum pipeline_file_kind replaceable,
                          int force, const char *const *inputs, size_t n_inputs,
                          struct dem_error *err);

/* mkdir -p: path and every missing parent (0777 before the umask). 0 when path is a folder
 * afterwards, -1 otherwise (errno from the failing mkdir, or ENOTDIR / ENAMETOOLONG). */
int pipeline_make_dirs(const char *path);

/* Load and check a scene by name (pipeline_find_scene) and derive it, with its gravity resolved
 * (d->a_g [cm s^-2], a body's from data/bodies.csv): 0, or EXIT_USAGE after printing every
 * problem. */
int pipeline_load_scene(const char *name, struct dem_scene *s, struct dem_scene_derived *d);

/* Strict option values (pipeline_parse_*), a message prefixed with "regolith CMD: " on stderr:
 * 0, or -1. pipeline_opt_double takes [min, max], or (0, max] when positive is set. */
int pipeline_opt_u64(const char *cmd, const char *opt, const char *v, uint64_t min,
                     uint64_t max, uint64_t *out);
int pipeline_opt_double(const char *cmd, const char *opt, const char *v, double min,
                        double max, int positive, double *out);

/* "bed: N particles at rest after T s; depth ..." on stdout (and where it was written). */
void pipeline_print_bed(const struct dem_world *w, const char *path);
/* The folder of path: what comes before its last '/' ("/" for a file in the root, "." for a
 * bare name), cut at PIPELINE_PATH. */
void pipeline_folder_of(const char *path, char (*dir)[PIPELINE_PATH]);

#endif
