/* SPDX-License-Identifier: MIT
 * render/status.c: names of render's status codes (from the X-macro list in render.h) and the
 * message helper every file of render/ uses to fill its error buffers. */
#include <stdarg.h>
#include <stdio.h>

#include "render_internal.h"

const char *render_status_str(enum render_status status)
{
    switch (status) {
#define X(code, text)                                                                   \
    case code:                                                                          \
        return text;
        RENDER_STATUS_LIST(X)
#undef X
    }
    return "unknown status";
}

void render_set_msg(char *buf, size_t cap, const char *fmt, ...)
{
    if (!buf || !cap)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, cap, fmt, ap);
    va_end(ap);
}
