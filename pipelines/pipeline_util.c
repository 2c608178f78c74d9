/* SPDX-License-Identifier: MIT
 * Shared helpers of the sub-commands: the data directory and a scene's gravity magnitude, with
 * named bodies resolved through the seismic module (a_g = G M / R^2 with the body's radius
 * rule; physics.md sec. 10.5). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pipeline_util.h"
#include "seismic.h"

const char *pipeline_data_dir(void)
{
    const char *env = getenv("REGOLITH_DATA");
    return env && env[0] ? env : SEISMIC_DATA_DIR;
}

int pipeline_gravity(const struct dem_scene *s, double *a_g, char *err, size_t len)
{
    if (s->gravity.kind != DEM_SCENE_GRAVITY_BODY) {
        *a_g = dem_scene_gravity_magnitude(s);
        if (!(*a_g > 0) || !isfinite(*a_g)) {
            snprintf(err, len, "[gravity]: the gravity magnitude must be > 0");
            return -1;
        }
        return 0;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/bodies.csv", pipeline_data_dir());
    struct seismic_bodies table = {0};
    struct seismic_err e;
    const struct seismic_body *b;
    if (seismic_bodies_load(&table, path, &e) ||
        seismic_bodies_find(&table, s->gravity.body, &b, &e)) {
        snprintf(err, len, "[gravity] body: %s", e.msg);
        seismic_bodies_free(&table);
        return -1;
    }
    *a_g = seismic_body_gravity(b);
    seismic_bodies_free(&table);
    return 0;
}

static volatile sig_atomic_t stop_flag;

static void on_stop(int sig)
{
    (void)sig;
    stop_flag = 1;
}

void pipeline_catch_stop_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int pipeline_stop_requested(void)
{
    return stop_flag;
}

void pipeline_stop_reset(void)
{
    stop_flag = 0;
}

double pipeline_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void pipeline_format_duration(double s, char *buf, size_t n)
{
    if (!isfinite(s) || s < 0)
        snprintf(buf, n, "--");
    else if (s < 120)
        snprintf(buf, n, "%.0f s", s);
    else if (s < 7200)
        snprintf(buf, n, "%.1f min", s / 60);
    else
        snprintf(buf, n, "%.1f h", s / 3600);
}

int pipeline_parse_u64(const char *option, const char *text, uint64_t min, uint64_t max,
                       uint64_t *out, char *err, size_t len)
{
    const char *t = text ? text : "";
    /* digits only: strtoull itself would skip blanks and take "-1" as 2^64 - 1 */
    size_t nd = strspn(t, "0123456789");
    char *end = NULL;
    errno = 0;
    unsigned long long x = nd ? strtoull(t, &end, 10) : 0;
    if (!nd || t[nd] || end != t + nd || errno == ERANGE) {
        if (nd && !t[nd])
            snprintf(err, len, "%s: %s is too large (at most %" PRIu64 ")", option, t, max);
        else
            snprintf(err, len,
                     "%s: expects a whole number from %" PRIu64 " to %" PRIu64 ", got '%s'",
                     option, min, max, t);
        return -1;
    }
    if (x < min || x > max) {
        snprintf(err, len, "%s: %llu is out of range (%" PRIu64 " to %" PRIu64 ")", option, x, min,
                 max);
        return -1;
    }
    *out = (uint64_t)x;
    return 0;
}

int pipeline_parse_double(const char *option, const char *text, double min, double max,
                          double *out, char *err, size_t len)
{
    const char *t = text ? text : "";
    /* a decimal number: optional sign, digits with at most one point (at least one digit),
     * optional exponent; no blanks, no hex, no inf or nan (strtod takes all of those) */
    const char *c = t + (t[0] == '-' || t[0] == '+');
    size_t mant = strspn(c, "0123456789"), frac = 0;
    if (c[mant] == '.')
        frac = 1 + strspn(c + mant + 1, "0123456789");
    int ok = mant + (frac ? frac - 1 : 0) > 0;
    const char *e = c + mant + frac;
    if (ok && (*e == 'e' || *e == 'E')) {
        const char *d = e + 1 + (e[1] == '-' || e[1] == '+');
        size_t nd = strspn(d, "0123456789");
        ok = nd > 0;
        e = d + nd;
    }
    ok = ok && !*e;
    char *end = NULL;
    errno = 0;
    double x = ok ? strtod(t, &end) : 0.0;
    if (!ok || *end || !isfinite(x) || (errno == ERANGE && fabs(x) > 1)) {
        if (ok)
            snprintf(err, len, "%s: %s is too large (%g to %g)", option, t, min, max);
        else
            snprintf(err, len, "%s: expects a number from %g to %g, got '%s'", option, min, max,
                     t);
        return -1;
    }
    if (!(x >= min && x <= max)) {
        snprintf(err, len, "%s: %s is out of range (%g to %g)", option, t, min, max);
        return -1;
    }
    *out = x;
    return 0;
}
