/* SPDX-License-Identifier: MIT
 * scaling's status codes and error detail: the X-macro list in scaling.h gives both the enum and
 * the text, and scaling_fail_() writes a caller-supplied detail into a struct scaling_error. GSL's
 * default handler (print and abort) is switched off before any GSL call; its codes become
 * SCALING_ERR_GSL with gsl_strerror()'s text. */
#include <stdarg.h>
#include <stdio.h>

#include <gsl/gsl_errno.h>

#include "scaling_internal.h"

const char *scaling_status_str(enum scaling_status status)
{
    static const char *const text[] = {
#define X(name, t) t,
        SCALING_STATUS_LIST(X)
#undef X
    };
    if ((int)status < 0 || status >= SCALING_STATUS_COUNT)
        return "unknown status";
    return text[status];
}

enum scaling_status scaling_fail_(struct scaling_error *err, enum scaling_status status,
                                  const char *fmt, ...)
{
    if (err) {
        va_list ap;
        err->status = status;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return status;
}

enum scaling_status scaling_ok_(struct scaling_error *err)
{
    if (err) {
        err->status = SCALING_OK;
        err->message[0] = '\0';
    }
    return SCALING_OK;
}

void scaling_gsl_quiet_(void)
{
    gsl_set_error_handler_off();
}

enum scaling_status scaling_from_gsl_(struct scaling_error *err, int gsl_status, const char *what)
{
    enum scaling_status s = gsl_status == GSL_ENOMEM ? SCALING_ERR_NOMEM : SCALING_ERR_GSL;
    return scaling_fail_(err, s, "%s: GSL error %d (%s)", what, gsl_status,
                         gsl_strerror(gsl_status));
}
