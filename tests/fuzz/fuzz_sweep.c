/* SPDX-License-Identifier: MIT
 * Fuzz harness: a sweep plan (sw_plan_load, then sw_expand when it is small) or, when the
 * bytes start with the manifest's first line, a sweep folder's manifest DIR/sweep.tsv
 * (sw_manifest_read) (issue 24 item 8). The plan is handed over as an in-memory file (memfd);
 * the manifest is written into one temporary folder, made once and removed at exit. Oracle
 * besides the sanitizers: what loads holds no text that breaks a table (no control characters
 * or quotes in names and values), and a manifest's ids name no path and its indices are in
 * range. */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "sweep_dir.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MANIFEST_HEAD "# regolith sweep manifest"

static void check(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "fuzz_sweep: oracle failed: %s\n", what);
        abort();
    }
}

static int id_ok(const char *id, char prefix)
{
    return id[0] == prefix && strlen(id) == 13 && strspn(id + 1, "0123456789abcdef") == 12;
}

static void plan_case(const char *path)
{
    static struct sw_plan p;
    static struct dem_error err;
    if (sw_plan_load(&p, path, 1, &err) == 0) {
        check(!sw_text_bad(p.name, "\"'/, "), "a plan name with a control character or quote");
        for (size_t a = 0; a < p.n_axes; a++) {
            check(!sw_text_bad(p.axes[a].name, "\"'"), "an axis name that breaks a table");
            for (size_t v = 0; v < p.axes[a].n_values; v++)
                check(!sw_text_bad(p.axes[a].values[v], "\""), "a value that breaks a table");
        }
        check(p.n_points * p.n_seeds <= SW_MAX_RUNS, "more runs than the cap");
        struct sw_expansion x;
        long bad = p.n_points * p.n_seeds <= 64 ? sw_expand(&p, &x, &err) : -1;
        for (size_t i = 0; bad == 0 && i < x.n_runs; i++)
            check(id_ok(x.runs[i].id, 'r') && x.runs[i].bed < x.n_beds, "a bad run");
        if (bad >= 0)
            sw_expansion_free(&x);
    }
    sw_plan_free(&p);
}

static char dir[64];

static void remove_dir(void)
{
    char path[96];
    snprintf(path, sizeof path, "%s/sweep.tsv", dir);
    remove(path);
    rmdir(dir);
}

static void manifest_case(const uint8_t *data, size_t size)
{
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/regolith-fuzz-sweep.XXXXXX");
        if (!mkdtemp(dir))
            return;
        atexit(remove_dir);
    }
    char path[96];
    snprintf(path, sizeof path, "%s/sweep.tsv", dir);
    FILE *f = fopen(path, "wb");
    if (!f)
        return;
    fwrite(data, 1, size, f);
    fclose(f);
    static struct sw_manifest m;
    struct dem_error err = {0};
    if (sw_manifest_read(dir, &m, &err) == 0) {
        check(!sw_text_bad(m.name, "\"'/,"), "a plan name that breaks a table");
        for (size_t b = 0; b < m.n_beds; b++)
            check(id_ok(m.beds[b].id, 'b'), "a bed id that is not one");
        for (size_t i = 0; i < m.n_runs; i++) {
            const struct sw_mrun *r = &m.runs[i];
            check(id_ok(r->id, 'r'), "a run id that is not one");
            check(r->bed < m.n_beds && r->point <= i && r->seed_index <= i,
                  "an index out of range");
            check(r->point < m.n_points && r->seed_index < m.n_seeds, "counts that miss a run");
            for (size_t a = 0; a < m.n_axes; a++)
                check(!sw_text_bad(r->values[a], "\""), "a value that breaks a table");
        }
        sw_manifest_free(&m);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size >= strlen(MANIFEST_HEAD) && !memcmp(data, MANIFEST_HEAD, strlen(MANIFEST_HEAD))) {
        manifest_case(data, size);
        return 0;
    }
    int fd = memfd_create("fuzz-plan.ini", 0);
    if (fd < 0)
        return 0;
    size_t off = 0;
    while (off < size) {
        ssize_t n = write(fd, data + off, size - off);
        if (n <= 0)
            break;
        off += (size_t)n;
    }
    char path[64];
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    plan_case(path);
    close(fd);
    return 0;
}
