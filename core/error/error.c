/* SPDX-License-Identifier: MIT
 * The one error mechanism (include/dem_error.h): a status and a message held by the object
 * that failed, or by the caller's struct dem_error. */
#include "dem_error.h"

#include <stdio.h>
#include <string.h>

static void notify(const struct dem_error *e)
{
    if (e->log)
        e->log(e->log_ctx, e->status, e->message);
}

/* vsnprintf at offset `at` of the message, recording a cut. */
static void put(struct dem_error *e, size_t at, const char *fmt, va_list ap)
{
    int n = vsnprintf(e->message + at, sizeof e->message - at, fmt, ap);
    if (n < 0) {
        e->message[at] = '\0';
        e->truncated = 1;
    } else if ((size_t)n >= sizeof e->message - at) {
        e->truncated = 1;
    }
}

void dem_error_clear(struct dem_error *e)
{
    if (!e)
        return;
    e->status = 0;
    e->truncated = 0;
    e->message[0] = '\0';
}

int dem_error_vset(struct dem_error *e, int status, const char *fmt, va_list ap)
{
    if (!e)
        return status;
    e->status = status;
    e->truncated = 0;
    put(e, 0, fmt, ap);
    notify(e);
    return status;
}

int dem_error_set(struct dem_error *e, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dem_error_vset(e, status, fmt, ap);
    va_end(ap);
    return status;
}

int dem_error_vappend(struct dem_error *e, int status, const char *fmt, va_list ap)
{
    if (!e)
        return status;
    e->status = status;
    size_t used = strlen(e->message);
    if (used + 1 >= sizeof e->message)
        e->truncated = 1;
    else
        put(e, used, fmt, ap);
    notify(e);
    return status;
}

int dem_error_append(struct dem_error *e, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dem_error_vappend(e, status, fmt, ap);
    va_end(ap);
    return status;
}

int dem_error_prefix(struct dem_error *e, const char *fmt, ...)
{
    if (!e)
        return 0;
    char head[DEM_ERROR_LEN];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(head, sizeof head, fmt, ap);
    va_end(ap);
    if (n < 0)
        return e->status;
    size_t hl = strlen(head), ml = strlen(e->message);
    if (hl + ml + 1 > sizeof e->message) {
        e->truncated = 1;
        ml = hl < sizeof e->message - 1 ? sizeof e->message - 1 - hl : 0;
        hl = hl < sizeof e->message - 1 ? hl : sizeof e->message - 1;
    }
    memmove(e->message + hl, e->message, ml);
    memcpy(e->message, head, hl);
    e->message[hl + ml] = '\0';
    notify(e);
    return e->status;
}

int dem_error_copy(struct dem_error *dst, const struct dem_error *src)
{
    if (!src)
        return 0;
    if (dst && dst != src) {
        dst->status = src->status;
        dst->truncated = src->truncated;
        memcpy(dst->message, src->message, strlen(src->message) + 1);
        notify(dst);
    }
    return src->status;
}

const char *dem_error_message(const struct dem_error *e)
{
    return e ? e->message : "";
}

int dem_format(char *buf, size_t len, const char *fmt, ...)
{
    if (!buf || !len)
        return -1;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, len, fmt, ap);
    va_end(ap);
    return n < 0 || (size_t)n >= len ? -1 : 0;
}
