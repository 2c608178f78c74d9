/* SPDX-License-Identifier: MIT
 * A campaign that outlives a machine (issue 22 item 6): the rows of a sweep's table that were
 * committed (data/results/m14/campaign/NAME/summary.csv) stand for their runs on a fresh clone.
 *
 * `sweep run PLAN -o DIR --rows TABLE.csv` imports TABLE's rows into DIR: each row whose run_id
 * is a run of the plan, whose cycles_run is a number (the run finished) and whose seed and bed
 * agree with the plan's, and for which DIR has no run file yet, is written as DIR/state/ID.row
 * (the table's header line and the run's line, RFC 4180). Such a run counts as finished
 * (sp_job_finished), so the sweep runs only the others; `sweep collect` takes its columns from
 * the row (sw_row_read), so the table it writes has the imported rows unchanged, with the
 * regolith version and revision that made them, beside the rows of the runs made here.
 * TABLE must have exactly the columns `sweep collect` writes for this plan (the same plan and
 * the same version of the table): any other column set is refused, naming the column, since a
 * row of another version would put numbers under the wrong meaning. Rows of other runs (an
 * earlier form of the plan) are counted and left out. The CSV reader is seismic's (RFC 4180). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "seismic.h"

#include "sweep_dir.h"

/* Write one CSV line of n fields. */
static void put_line(FILE *f, char *const *fields, size_t n)
{
    for (size_t c = 0; c < n; c++) {
        if (c)
            fputc(',', f);
        sw_csv_put(f, fields[c]);
    }
    fputc('\n', f);
}

static int cmp_id(const void *a, const void *b)
{
    return strcmp(((const struct sw_mrun *const *)a)[0]->id, ((const struct sw_mrun *const *)b)[0]->id);
}

/* The manifest's run of id, by binary search over sorted (NULL if none). */
static const struct sw_mrun *find_run(const struct sw_mrun *const *sorted, size_t n, const char *id)
{
    struct sw_mrun key;
    snprintf(key.id, sizeof key.id, "%s", id);
    const struct sw_mrun *k = &key;
    const struct sw_mrun *const *hit = bsearch(&k, sorted, n, sizeof *sorted, cmp_id);
    return hit ? *hit : NULL;
}

/* Check row r against the plan's run and write DIR/state/ID.row. 1 written, 0 skipped (the run
 * file is here already), -1 with err. */
static int import_row(const struct sw_manifest *m, const struct seismic_csv *csv, size_t r,
                      const struct sw_mrun *run, struct dem_error *err)
{
    struct sw_paths ps;
    sw_paths(m->dir, run->id, 0, &ps);
    struct stat st;
    if (stat(ps.out, &st) == 0)
        return 0;
    char seed[32];
    snprintf(seed, sizeof seed, "%llu", (unsigned long long)run->seed);
    for (size_t c = 0; c < csv->n_cols; c++) {
        const char *want = !strcmp(csv->header[c], "seed")     ? seed
                           : !strcmp(csv->header[c], "bed_id") ? m->beds[run->bed].id
                           : !strcmp(csv->header[c], "plan")   ? m->name
                                                               : NULL;
        if (want && strcmp(csv->rows[r][c], want)) {
            dem_error_set(err, DEM_ERR_FORMAT,
                          "%s:%zu: run %s: %s is '%s', the plan's run has '%s' (a row of another "
                          "plan or bed)",
                          csv->path, csv->row_line[r], run->id, csv->header[c], csv->rows[r][c],
                          want);
            return -1;
        }
    }
    char path[SP_PATH + 16], tmp[SP_PATH + 24];
    if (sw_row_path(ps.out, &path)) {
        dem_error_set(err, DEM_ERR_INVALID, "%s: not a sweep run's path", ps.out);
        return -1;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write: %s", tmp, strerror(errno));
        return -1;
    }
    put_line(f, csv->header, csv->n_cols);
    put_line(f, csv->rows[r], csv->n_cols);
    if (fclose(f) || rename(tmp, path)) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 1;
}

int sw_rows_import(const struct sw_manifest *m, const char *table, size_t *n_imported,
                   size_t *n_other, struct dem_error *err)
{
    *n_imported = *n_other = 0;
    char **names = NULL;
    size_t n_names = 0;
    if (sw_table_header(m, &names, &n_names, err))
        return -1;
    struct seismic_csv csv;
    int rc = -1;
    const struct sw_mrun **sorted = malloc((m->n_runs ? m->n_runs : 1) * sizeof *sorted);
    unsigned char *seen = calloc(m->n_runs ? m->n_runs : 1, 1);
    if (seismic_csv_read(&csv, table, (const char *const *)names, n_names, n_names, err)) {
        dem_error_append(err, DEM_ERR_FORMAT,
                         " (--rows takes a summary.csv that `regolith sweep collect` wrote for "
                         "this plan with this version of regolith)");
        free(sorted);
        free(seen);
        sw_table_header_free(names, n_names);
        return -1;
    }
    if (!sorted || !seen) {
        dem_error_set(err, DEM_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < m->n_runs; i++)
        sorted[i] = &m->runs[i];
    qsort(sorted, m->n_runs, sizeof *sorted, cmp_id);
    size_t c_id = 0, c_cycles = 0;
    for (size_t c = 0; c < csv.n_cols; c++) {
        if (!strcmp(csv.header[c], "run_id"))
            c_id = c;
        if (!strcmp(csv.header[c], SW_COL_CYCLES_RUN))
            c_cycles = c;
    }
    for (size_t r = 0; r < csv.n_rows; r++) {
        const struct sw_mrun *run = find_run(sorted, m->n_runs, csv.rows[r][c_id]);
        double cycles;
        if (!run) {
            (*n_other)++;
            continue;
        }
        if (!seismic_parse_double(csv.rows[r][c_cycles], &cycles))
            continue; /* not finished when the table was written: run it */
        size_t i = (size_t)(run - m->runs);
        if (seen[i]) {
            dem_error_set(err, DEM_ERR_FORMAT, "%s:%zu: run %s has a row already", table,
                          csv.row_line[r], run->id);
            goto done;
        }
        seen[i] = 1;
        int w = import_row(m, &csv, r, run, err);
        if (w < 0)
            goto done;
        *n_imported += (size_t)w;
    }
    rc = 0;
done:
    seismic_csv_free(&csv);
    free(sorted);
    free(seen);
    sw_table_header_free(names, n_names);
    return rc;
}

int sw_row_read(const struct sw_manifest *m, const char *run_out, const char *const *cols,
                size_t n_cols, double *values, struct sw_row_origin *origin, struct dem_error *err)
{
    char path[SP_PATH + 16];
    char **names = NULL;
    size_t n_names = 0;
    if (sw_row_path(run_out, &path)) {
        dem_error_set(err, DEM_ERR_INVALID, "%s: not a sweep run's path", run_out);
        return -1;
    }
    if (sw_table_header(m, &names, &n_names, err))
        return -1;
    struct seismic_csv csv;
    int rc = -1;
    if (seismic_csv_read(&csv, path, (const char *const *)names, n_names, n_names, err))
        goto out;
    if (csv.n_rows != 1) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: %zu rows, not one", path, csv.n_rows);
        goto done;
    }
    for (size_t k = 0; k < n_cols; k++) {
        values[k] = NAN;
        for (size_t c = 0; c < csv.n_cols; c++)
            if (!strcmp(csv.header[c], cols[k]) && !seismic_parse_double(csv.rows[0][c], &values[k]))
                values[k] = NAN; /* "nan": not measured */
    }
    for (size_t c = 0; c < csv.n_cols; c++) {
        if (!strcmp(csv.header[c], "regolith_version"))
            snprintf(origin->version, sizeof origin->version, "%s", csv.rows[0][c]);
        if (!strcmp(csv.header[c], "git_revision"))
            snprintf(origin->revision, sizeof origin->revision, "%s", csv.rows[0][c]);
    }
    rc = 0;
done:
    seismic_csv_free(&csv);
out:
    sw_table_header_free(names, n_names);
    return rc;
}
