/* SPDX-License-Identifier: MIT
 * seismic: human-readable quantities for the report (3 significant digits, a unit chosen by
 * magnitude: cm/s or m/s or km/s, cm or m or km, s or min or h or d or yr). Inputs in CGS. */
#include <math.h>
#include <stdio.h>

#include "seismic_internal.h"

void seismic_format_speed(double v, char *buf, size_t len)
{
    double a = fabs(v);
    if (a >= 1e5)
        snprintf(buf, len, "%.3g km/s", v / 1e5);
    else if (a >= 100.0)
        snprintf(buf, len, "%.3g m/s", v / 100.0);
    else
        snprintf(buf, len, "%.3g cm/s", v);
}

void seismic_format_length(double x, char *buf, size_t len)
{
    double a = fabs(x);
    if (a >= 1e8)
        snprintf(buf, len, "%.0f km", x / 1e5);
    else if (a >= 1e5)
        snprintf(buf, len, "%.3g km", x / 1e5);
    else if (a >= 100.0)
        snprintf(buf, len, "%.3g m", x / 100.0);
    else
        snprintf(buf, len, "%.3g cm", x);
}

void seismic_format_time(double t, char *buf, size_t len)
{
    double a = fabs(t);
    if (a < 60.0)
        snprintf(buf, len, "%.3g s", t);
    else if (a < 7200.0)
        snprintf(buf, len, "%.3g min", t / 60.0);
    else if (a < 48.0 * 3600.0)
        snprintf(buf, len, "%.3g h", t / 3600.0);
    else if (a < 365.25 * 86400.0)
        snprintf(buf, len, "%.3g d", t / 86400.0);
    else
        snprintf(buf, len, "%.3g yr", t / (365.25 * 86400.0));
}
