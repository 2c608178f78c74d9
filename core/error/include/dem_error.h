/* SPDX-License-Identifier: MIT
 * regolith's one error mechanism (core/error, library regolith_error; libc only, so every
 * library may use it, seismic included).
 *
 * Every library keeps its own status codes (one X-macro list each: enum dem_status and
 * dem_status_str() in dem_engine.h, scaling_status, render_status, seismic_status); the detail
 * of a failure is always a struct dem_error:
 *   - an object that can fail holds one (the world, a run, a run-file reader, a render context)
 *     and hands its message out (dem_world_error(), dem_run_error(), ...);
 *   - a function with no object to hold it (a constructor, a loader, a file helper) takes a
 *     `struct dem_error *err` as its last argument (NULL: the caller wants the status only).
 * A fallible function returns its status and, on failure, sets the message here. The detail of
 * a third-party library (HDF5's error stack, GSL's gsl_strerror, libpng's message) is appended
 * to ours with dem_error_append() by the one file that speaks to that library (core/sim/h5io.c,
 * scaling/status.c, render/png.c). Nothing here prints, exits or uses a global.
 */
#ifndef REGOLITH_DEM_ERROR_H
#define REGOLITH_DEM_ERROR_H

#include <stdarg.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Room for one message, including its NUL: a scene loader's or a sweep plan's list of every
 * problem (one per line) fits; a longer message is cut and `truncated` set. */
#define DEM_ERROR_LEN 16384

/* Called with every message set or appended (status, the whole message so far). */
typedef void (*dem_error_log_fn)(void *ctx, int status, const char *message);

struct dem_error {
    int status;           /* the status last set (0 = ok, the value of every library's OK) */
    int truncated;        /* the message did not fit and was cut */
    dem_error_log_fn log; /* optional, with log_ctx; dem_error_clear() keeps both */
    void *log_ctx;
    char message[DEM_ERROR_LEN]; /* "" when there is no error */
};

/* status 0 and an empty message (keeps the log callback). e may be NULL. */
void dem_error_clear(struct dem_error *e);

/* Replace the message (printf format) and record status; returns status, so that a failing
 * function can `return dem_error_set(err, DEM_ERR_INVALID, "...", ...)`. e may be NULL. */
int dem_error_set(struct dem_error *e, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int dem_error_vset(struct dem_error *e, int status, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));

/* Add to the end of the message (the message so far is kept) and record status; returns it.
 * The scene loader adds one line per problem this way, and h5io.c, scaling/status.c and
 * render/png.c add the third-party library's text. */
int dem_error_append(struct dem_error *e, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int dem_error_vappend(struct dem_error *e, int status, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));

/* Put text (printf format) before the message, e.g. the file a helper's message is about;
 * the status is kept. Returns it. */
int dem_error_prefix(struct dem_error *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Copy src's status and message into dst (the message of an inner object, e.g. the world's,
 * handed to the caller's context); returns src's status. dst keeps its log callback. */
int dem_error_copy(struct dem_error *dst, const struct dem_error *src);

/* The message; "" for a NULL e. Never NULL. */
const char *dem_error_message(const struct dem_error *e);

/* Format into a caller's fixed buffer and say whether it fit: 0 when it did, -1 when the text
 * was cut (or the format failed). For paths and names built from input, where a cut text must
 * become an error and never a different file. */
int dem_format(char *buf, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#ifdef __cplusplus
}
#endif

#endif
