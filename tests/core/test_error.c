/* SPDX-License-Identifier: MIT
 * The one error mechanism (core/error/include/dem_error.h): set replaces, append adds, prefix
 * goes before, a message too long is cut and says so, copy hands an object's message on, the
 * log callback sees every message, NULL is a valid "status only" target; dem_format reports a
 * cut path. And the objects use it: a world's and a run file reader's message; a path too long
 * for DEM_PATH_LEN is an error. */
#include <string.h>

#include "dem.h"
#include "dem_runfile.h"
#include "test.h"

struct log_seen {
    int calls, status;
    char last[64];
};

static void on_log(void *ctx, int status, const char *message)
{
    struct log_seen *l = ctx;
    l->calls++;
    l->status = status;
    snprintf(l->last, sizeof l->last, "%.60s", message);
}

int main(void)
{
    struct dem_error e = {0};
    CHECK(dem_error_set(&e, DEM_ERR_INVALID, "walls[%d]: radius must be > 0, got %g", 2, -1.0) ==
          DEM_ERR_INVALID);
    CHECK(!strcmp(e.message, "walls[2]: radius must be > 0, got -1") &&
          e.status == DEM_ERR_INVALID && !e.truncated);
    CHECK(dem_error_append(&e, DEM_ERR_IO, "; %s", "and more") == DEM_ERR_IO);
    CHECK(!strcmp(e.message, "walls[2]: radius must be > 0, got -1; and more") &&
          e.status == DEM_ERR_IO);
    CHECK(dem_error_prefix(&e, "%s: ", "scene.ini") == DEM_ERR_IO);
    CHECK(!strncmp(e.message, "scene.ini: walls[2]", 19));
    struct dem_error c = {0};
    CHECK(dem_error_copy(&c, &e) == DEM_ERR_IO && !strcmp(c.message, e.message));
    dem_error_clear(&e);
    CHECK(e.status == 0 && e.message[0] == '\0' && !strcmp(dem_error_message(&e), ""));

    /* a list of problems, one line each, cut when it no longer fits */
    int lines = 0;
    while (!e.truncated && lines < 100000) {
        dem_error_append(&e, DEM_ERR_INVALID, "scene.ini:%d: [walls] radius: must be > 0\n",
                         lines + 1);
        lines++;
    }
    CHECK(e.truncated && strlen(e.message) == sizeof e.message - 1);
    MEASURE("problem lines that fit in one message", lines - 1, "");
    CHECK(lines > 300); /* a scene's whole list of problems fits */

    /* NULL: the caller wants the status only */
    CHECK(dem_error_set(NULL, 5, "x") == 5 && dem_error_append(NULL, 6, "y") == 6);
    CHECK(!strcmp(dem_error_message(NULL), ""));

    /* the log callback sees every message; clear keeps it */
    struct log_seen seen = {0};
    struct dem_error l = {.log = on_log, .log_ctx = &seen};
    dem_error_set(&l, 3, "first");
    dem_error_append(&l, 4, ", second");
    dem_error_clear(&l);
    dem_error_set(&l, 7, "third");
    CHECK(seen.calls == 3 && seen.status == 7 && !strcmp(seen.last, "third"));

    /* dem_format: a path that does not fit is an error, never a shorter path */
    char buf[8];
    CHECK(dem_format(buf, sizeof buf, "%s", "1234567") == 0);
    CHECK(dem_format(buf, sizeof buf, "%s", "12345678") == -1);

    /* the objects: a world keeps its own message */
    struct dem_world *w = dem_world_create(1);
    struct dem_config cfg = {0};
    CHECK(w && dem_world_configure(w, &cfg) != DEM_OK && strlen(dem_world_error(w)) > 0);
    printf("world: %s\n", dem_world_error(w));
    dem_world_free(w);
    /* a missing run file: the caller's context names it */
    struct dem_runfile *f = NULL;
    CHECK(dem_runfile_open(&f, "/nonexistent/run.h5", &e) == DEM_ERR_IO && !f &&
          strstr(e.message, "/nonexistent/run.h5") && e.status == DEM_ERR_IO);
    printf("runfile: %s\n", e.message);
    /* a path longer than DEM_PATH_LEN is refused, never cut into another file's name */
    static char long_path[DEM_PATH_LEN + 100];
    memset(long_path, 'a', sizeof long_path - 1);
    CHECK(dem_runfile_open(&f, long_path, &e) != DEM_OK && !f);
    long_path[0] = '/';
    struct dem_scene sc;
    dem_scene_defaults(&sc);
    struct dem_scene_derived d;
    CHECK(dem_scene_derive(&sc, 981, &d, &e) == DEM_OK);
    struct dem_world *w2 = dem_world_create(1);
    CHECK(dem_bed_write(long_path, w2, &sc, &d, 1, &e) == DEM_ERR_INVALID &&
          strstr(e.message, "path too long"));
    dem_world_free(w2);
    return test_exit();
}
