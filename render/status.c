/* SPDX-License-Identifier: MIT
 * render/status.c: names of render's status codes (from the X-macro list in render.h); the
 * messages go into struct dem_error (core/error's dem_error.h). */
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
