/* SPDX-License-Identifier: MIT
 * seismic: a small CSV reader for the module's data tables (bodies, disruption-threshold sets,
 * M14's rise-time estimates). RFC 4180 quoting ("..." with "" for a quote), one record per line
 * (a quoted field may not span lines), '#' comment lines and blank lines skipped, a header row
 * that must name exactly the expected columns. Every error names file, line and column. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "seismic_internal.h"

#define CSV_FIRST_CAP 4096 /* [bytes] first size of the line buffer; it grows as needed */

int seismic_parse_double(const char *text, double *value)
{
    char *end;
    const char *p = text;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p == '\0')
        return 0;
    errno = 0;
    double v = strtod(p, &end);
    if (end == p || errno == ERANGE)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0' || !isfinite(v))
        return 0;
    *value = v;
    return 1;
}

static enum seismic_status read_file(const char *path, char **text, struct dem_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return seismic_fail(err, SEISMIC_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = CSV_FIRST_CAP, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        fclose(f);
        return seismic_fail(err, SEISMIC_ERR_NOMEM, "%s: out of memory", path);
    }
    for (;;) {
        if (n + 1 >= cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                fclose(f);
                return seismic_fail(err, SEISMIC_ERR_NOMEM, "%s: out of memory", path);
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - 1 - n, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return seismic_fail(err, SEISMIC_ERR_IO, "%s: read error", path);
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        free(buf);
        return seismic_fail(err, SEISMIC_ERR_PARSE, "%s: contains a NUL byte (not a text file)",
                            path);
    }
    *text = buf;
    return SEISMIC_OK;
}

/* Split one line (NUL-terminated, modified in place) into fields. Returns the count, or -1 with
 * *bad_col set (1-based) when a quote is malformed. fields may be NULL to only count. */
static long split_line(char *line, char **fields, size_t cap, size_t *bad_col)
{
    size_t n = 0;
    char *r = line, *w = line;
    for (;;) {
        char *start = w;
        if (*r == '"') {
            r++;
            for (;;) {
                if (*r == '\0') {
                    *bad_col = n + 1;
                    return -1;
                }
                if (*r == '"') {
                    if (r[1] == '"') {
                        *w++ = '"';
                        r += 2;
                        continue;
                    }
                    r++;
                    break;
                }
                *w++ = *r++;
            }
            if (*r != ',' && *r != '\0') {
                *bad_col = n + 1;
                return -1;
            }
        } else {
            while (*r != ',' && *r != '\0') {
                if (*r == '"') {
                    *bad_col = n + 1;
                    return -1;
                }
                *w++ = *r++;
            }
        }
        int last = (*r == '\0');
        *w++ = '\0';
        if (fields && n < cap)
            fields[n] = start;
        n++;
        if (last)
            break;
        r++;
    }
    return (long)n;
}

void seismic_csv_free(struct seismic_csv *csv)
{
    if (!csv)
        return;
    if (csv->rows)
        for (size_t i = 0; i < csv->n_rows; i++)
            free(csv->rows[i]);
    free(csv->rows);
    free(csv->row_line);
    free(csv->header);
    free(csv->col_of);
    free(csv->storage);
    memset(csv, 0, sizeof *csv);
}

enum seismic_status seismic_csv_read(struct seismic_csv *csv, const char *path,
                                     const char *const *expected, size_t n_expected,
                                     size_t n_required, struct dem_error *err)
{
    enum seismic_status st;
    memset(csv, 0, sizeof *csv);
    seismic_copy(csv->path, sizeof csv->path, path);
    st = read_file(path, &csv->storage, err);
    if (st != SEISMIC_OK)
        return st;

    /* Count lines to size the row arrays. */
    size_t n_lines = 1;
    for (const char *p = csv->storage; *p; p++)
        n_lines += (*p == '\n');
    csv->rows = calloc(n_lines, sizeof *csv->rows);
    csv->row_line = calloc(n_lines, sizeof *csv->row_line);
    csv->col_of = calloc(n_expected ? n_expected : 1, sizeof *csv->col_of);
    if (!csv->rows || !csv->row_line || !csv->col_of) {
        st = seismic_fail(err, SEISMIC_ERR_NOMEM, "%s: out of memory", path);
        goto fail;
    }

    char *p = csv->storage;
    size_t line_no = 0;
    int have_header = 0;
    while (*p) {
        char *line = p;
        char *nl = strchr(p, '\n');
        if (nl) {
            *nl = '\0';
            p = nl + 1;
        } else {
            p += strlen(p);
        }
        line_no++;
        size_t len = strlen(line);
        if (len && line[len - 1] == '\r')
            line[--len] = '\0';
        if (line_no == 1 && (unsigned char)line[0] == 0xEF && (unsigned char)line[1] == 0xBB &&
            (unsigned char)line[2] == 0xBF)
            line += 3; /* UTF-8 byte-order mark */
        const char *q = line;
        while (*q == ' ' || *q == '\t')
            q++;
        if (*q == '\0' || *q == '#')
            continue;

        size_t bad_col = 0;
        size_t cap = 1; /* fields <= commas + 1 */
        for (const char *c = line; *c; c++)
            cap += (*c == ',');
        char **fields = calloc(cap, sizeof *fields);
        if (!fields) {
            st = seismic_fail(err, SEISMIC_ERR_NOMEM, "%s: out of memory", path);
            goto fail;
        }
        long nf = split_line(line, fields, cap, &bad_col);
        if (nf < 0) {
            free(fields);
            st = seismic_fail(err, SEISMIC_ERR_PARSE,
                              "%s:%zu: column %zu: malformed quotes (a quoted field must be "
                              "\"...\" with \"\" for a quote, on one line)",
                              path, line_no, bad_col);
            goto fail;
        }
        if (!have_header) {
            csv->header = fields;
            csv->n_cols = (size_t)nf;
            have_header = 1;
            /* Map expected columns; reject unknown or repeated ones. */
            for (size_t c = 0; c < csv->n_cols; c++) {
                size_t e;
                for (e = 0; e < n_expected; e++)
                    if (!strcmp(csv->header[c], expected[e]))
                        break;
                if (e == n_expected) {
                    char names[SEISMIC_ERR_LEN / 2] = "";
                    for (size_t k = 0; k < n_expected; k++) {
                        size_t used = strlen(names);
                        snprintf(names + used, sizeof names - used, "%s%s", k ? "," : "",
                                 expected[k]);
                    }
                    st = seismic_fail(err, SEISMIC_ERR_PARSE,
                                      "%s:%zu: column %zu: unknown column '%s' (the columns are: "
                                      "%s)",
                                      path, line_no, c + 1, csv->header[c], names);
                    goto fail;
                }
                for (size_t c2 = 0; c2 < c; c2++)
                    if (!strcmp(csv->header[c2], csv->header[c])) {
                        st = seismic_fail(err, SEISMIC_ERR_PARSE,
                                          "%s:%zu: column %zu: column '%s' appears twice", path,
                                          line_no, c + 1, csv->header[c]);
                        goto fail;
                    }
                csv->col_of[e] = c;
            }
            for (size_t e = 0; e < n_expected; e++) {
                size_t c;
                for (c = 0; c < csv->n_cols; c++)
                    if (!strcmp(csv->header[c], expected[e]))
                        break;
                if (c == csv->n_cols && e >= n_required) {
                    csv->col_of[e] = SIZE_MAX; /* optional column, absent: reads as "" */
                    continue;
                }
                if (c == csv->n_cols) {
                    st = seismic_fail(err, SEISMIC_ERR_PARSE,
                                      "%s:%zu: header lacks the column '%s'", path, line_no,
                                      expected[e]);
                    goto fail;
                }
            }
            continue;
        }
        if ((size_t)nf != csv->n_cols) {
            free(fields);
            st = seismic_fail(err, SEISMIC_ERR_PARSE,
                              "%s:%zu: column %zu: row has %ld fields, the header has %zu", path,
                              line_no, (size_t)nf < csv->n_cols ? (size_t)nf : csv->n_cols + 1,
                              nf, csv->n_cols);
            goto fail;
        }
        csv->rows[csv->n_rows] = fields;
        csv->row_line[csv->n_rows] = line_no;
        csv->n_rows++;
    }
    if (!have_header) {
        st = seismic_fail(err, SEISMIC_ERR_PARSE, "%s:1: empty file (no header row)", path);
        goto fail;
    }
    return SEISMIC_OK;
fail:
    seismic_csv_free(csv);
    return st;
}

const char *seismic_csv_get(const struct seismic_csv *csv, size_t r, size_t e)
{
    return csv->col_of[e] == SIZE_MAX ? "" : csv->rows[r][csv->col_of[e]];
}

enum seismic_status seismic_csv_fail(const struct seismic_csv *csv, size_t r, size_t e,
                                     struct dem_error *err, enum seismic_status status,
                                     const char *fmt, ...)
{
    if (err) {
        char detail[SEISMIC_ERR_LEN];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(detail, sizeof detail, fmt, ap);
        va_end(ap);
        size_t c = csv->col_of[e];
        int n = snprintf(err->message, sizeof err->message, "%s:%zu: column %zu (%s): %s",
                         csv->path, csv->row_line[r], c + 1, csv->header[c], detail);
        if (n >= (int)sizeof err->message) /* truncated: say so */
            memcpy(err->message + sizeof err->message - 4, "...", 4);
    }
    return status;
}

enum seismic_status seismic_csv_number(const struct seismic_csv *csv, size_t r, size_t e,
                                       int allow_empty, double *value, int *present,
                                       struct dem_error *err)
{
    const char *t = seismic_csv_get(csv, r, e);
    const char *q = t;
    while (*q == ' ' || *q == '\t')
        q++;
    if (*q == '\0') {
        if (present)
            *present = 0;
        *value = 0.0;
        if (allow_empty)
            return SEISMIC_OK;
        return seismic_csv_fail(csv, r, e, err, SEISMIC_ERR_PARSE, "a number is required");
    }
    if (!seismic_parse_double(t, value))
        return seismic_csv_fail(csv, r, e, err, SEISMIC_ERR_PARSE,
                                "expected a finite number, got '%s'", t);
    if (present)
        *present = 1;
    return SEISMIC_OK;
}

enum seismic_status seismic_csv_text(const struct seismic_csv *csv, size_t r, size_t e, char *dst,
                                     size_t len, int required, struct dem_error *err)
{
    const char *t = seismic_csv_get(csv, r, e);
    if (required && !*t)
        return seismic_csv_fail(csv, r, e, err, SEISMIC_ERR_PARSE, "a value is required");
    if (seismic_copy(dst, len, t))
        return seismic_csv_fail(csv, r, e, err, SEISMIC_ERR_PARSE,
                                "too long (at most %zu characters)", len - 1);
    return SEISMIC_OK;
}
