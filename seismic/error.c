/* SPDX-License-Identifier: MIT
 * seismic: status codes (one X-macro list makes the enum and its strings; the detail goes into
 * a struct dem_error, core/error's dem_error.h) and small string utilities shared by the
 * module. */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "seismic_internal.h"

const char *seismic_status_str(enum seismic_status status)
{
    switch (status) {
#define X(code, text)                                                                          \
    case code:                                                                                 \
        return text;
        SEISMIC_STATUS_LIST(X)
#undef X
    }
    return "unknown status";
}

void seismic_format(char *buf, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, len, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n >= len && len >= 4)
        memcpy(buf + len - 4, "...", 4);
}

int seismic_copy(char *dst, size_t len, const char *src)
{
    size_t n = strlen(src);
    if (len == 0)
        return 1;
    if (n >= len) {
        memcpy(dst, src, len - 1);
        dst[len - 1] = '\0';
        return 1;
    }
    memcpy(dst, src, n + 1);
    return 0;
}

int seismic_streq_ci(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return 0;
    return *a == *b;
}
