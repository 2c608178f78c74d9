/* SPDX-License-Identifier: MIT
 * scaling's status codes: the X-macro list in scaling.h gives both the enum and the text; the
 * detail goes into the caller's struct dem_error (core/error's dem_error.h). GSL's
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

void scaling_gsl_quiet_(void)
{
    gsl_set_error_handler_off();
}

enum scaling_status scaling_from_gsl_(struct dem_error *err, int gsl_status, const char *what)
{
    enum scaling_status s = gsl_status == GSL_ENOMEM ? SCALING_ERR_NOMEM : SCALING_ERR_GSL;
    return scaling_fail_(err, s, "%s: GSL error %d (%s)", what, gsl_status,
                         gsl_strerror(gsl_status));
}
