/* SPDX-License-Identifier: MIT
 * seismic: private declarations shared by the module's files (CSV reader, error helpers).
 * Not installed; users include only seismic/include/seismic.h. */
#ifndef SEISMIC_INTERNAL_H
#define SEISMIC_INTERNAL_H

#include <stddef.h>

#include "seismic.h"

#if defined(__GNUC__)
#define SEISMIC_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define SEISMIC_PRINTF(a, b)
#endif

#define SEISMIC_PI 3.14159265358979323846

/* seismic's spelling of dem_error_set (dem_error.h): the detail of a failure into err (if not
 * NULL), status returned. */
#define seismic_fail(err, status, ...)                                                             \
    ((enum seismic_status)dem_error_set((err), (int)(status), __VA_ARGS__))

/* snprintf that marks a truncated result with a trailing "..." (len >= 4). */
void seismic_format(char *buf, size_t len, const char *fmt, ...) SEISMIC_PRINTF(3, 4);

/* Copy src into dst of size len, truncating; returns 1 if truncated. */
int seismic_copy(char *dst, size_t len, const char *src);

/* Case-insensitive ASCII string equality. */
int seismic_streq_ci(const char *a, const char *b);

/* A CSV table read whole into memory: a header naming the columns, then rows. Fields may be
 * quoted with "..." ("" inside a quoted field is one quote). Blank lines and lines starting
 * with '#' are skipped. Each row remembers its line number for error messages. */
struct seismic_csv {
    char path[SEISMIC_TEXT_LEN];
    size_t n_cols;     /* columns in the header */
    char **header;     /* [n_cols] */
    size_t n_rows;
    size_t *row_line;  /* [n_rows] 1-based line of each row in the file */
    char ***rows;      /* [n_rows][n_cols] */
    size_t *col_of;    /* [n_expected] file column of each expected column, SIZE_MAX if absent */
    char *storage;     /* the file text, fields point into it */
};

/* Read `path`; the header must hold the names in `expected` (any order): the first n_required
 * are required, the rest optional (an absent one reads as ""). A missing required or an unknown
 * column is an error naming it. Every row must have n_cols fields. */
enum seismic_status seismic_csv_read(struct seismic_csv *csv, const char *path,
                                     const char *const *expected, size_t n_expected,
                                     size_t n_required, struct dem_error *err);
void seismic_csv_free(struct seismic_csv *csv);

/* The field of row r for expected column e (never NULL; "" when empty). */
const char *seismic_csv_get(const struct seismic_csv *csv, size_t r, size_t e);

/* Parse the field as a finite number. An empty field gives *present = 0 and SEISMIC_OK when
 * allow_empty, else an error. Errors read "FILE:LINE: column N (NAME): ...". */
enum seismic_status seismic_csv_number(const struct seismic_csv *csv, size_t r, size_t e,
                                       int allow_empty, double *value, int *present,
                                       struct dem_error *err);

/* Copy the field as text into dst (size len); an empty field is an error when required, a field
 * longer than len - 1 always is. */
enum seismic_status seismic_csv_text(const struct seismic_csv *csv, size_t r, size_t e, char *dst,
                                     size_t len, int required, struct dem_error *err);

/* Fail with "FILE:LINE: column N (NAME): <message>". */
enum seismic_status seismic_csv_fail(const struct seismic_csv *csv, size_t r, size_t e,
                                     struct dem_error *err, enum seismic_status status,
                                     const char *fmt, ...) SEISMIC_PRINTF(6, 7);

/* Parse a whole string as a finite double (no trailing junk). Returns 1 on success. */
int seismic_parse_double(const char *text, double *value);

#endif
