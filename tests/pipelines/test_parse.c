/* SPDX-License-Identifier: MIT
 * The strict option parsers every command uses (pipelines/pipeline_util.c): the whole string
 * must be the number, with its sign, range and (for whole numbers) no detour through a double.
 * Each rejected case is one a command once took silently (issue 11, item 6): " -1" read as
 * 2^64 - 1, "" as 0, "1e30" cycles cast to a uint64, a value past the range with no message. */
#include <float.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>

#include "pipeline_util.h"
#include "test.h"

static int u64(const char *text, uint64_t min, uint64_t max, uint64_t *out, char *err)
{
    struct dem_error e = {0};
    int rc = pipeline_parse_u64("--opt", text, min, max, out, &e);
    snprintf(err, 256, "%.255s", e.message);
    return rc;
}

static int dbl(const char *text, double min, double max, double *out, char *err)
{
    struct dem_error e = {0};
    int rc = pipeline_parse_double("--opt", text, min, max, out, &e);
    snprintf(err, 256, "%.255s", e.message);
    return rc;
}

int main(void)
{
    char err[256];
    uint64_t u = 42;
    CHECK(u64("7", 0, 10, &u, err) == 0 && u == 7);
    CHECK(u64("0", 0, 10, &u, err) == 0 && u == 0);
    CHECK(u64("18446744073709551615", 0, UINT64_MAX, &u, err) == 0 && u == UINT64_MAX);
    /* 2^53 + 1 is not representable as a double: read as an integer it survives */
    CHECK(u64("9007199254740993", 0, UINT64_MAX, &u, err) == 0 && u == 9007199254740993ULL);
    const char *bad_u[] = {"", " 1", "1 ", " -1", "-1", "+1", "1.0", "1e3", "0x10", "1a", "abc",
                           "18446744073709551616", "99999999999999999999999", "\t5", NULL};
    for (int i = 0; bad_u[i]; i++) {
        u = 42;
        int rc = u64(bad_u[i], 0, UINT64_MAX, &u, err);
        CHECK(rc == -1);
        CHECK(u == 42);                      /* untouched on failure */
        CHECK(strstr(err, "--opt") != NULL); /* the message names the option */
        if (rc != -1)
            fprintf(stderr, "  accepted '%s'\n", bad_u[i]);
    }
    CHECK(u64("1025", 0, 1024, &u, err) == -1 && strstr(err, "out of range") &&
          strstr(err, "1024"));
    CHECK(u64("0", 1, 10, &u, err) == -1 && strstr(err, "out of range"));
    CHECK(u64("", 0, 10, &u, err) == -1 && strstr(err, "got ''"));
    CHECK(u64("18446744073709551616", 0, UINT64_MAX, &u, err) == -1 && strstr(err, "too large"));
    CHECK(u64(NULL, 0, 10, &u, err) == -1);

    double x = 42;
    CHECK(dbl("2.5", 0, 10, &x, err) == 0 && x == 2.5);
    CHECK(dbl("-2.5", -10, 10, &x, err) == 0 && x == -2.5);
    CHECK(dbl("+.5", 0, 10, &x, err) == 0 && x == 0.5);
    CHECK(dbl("5.", 0, 10, &x, err) == 0 && x == 5.0);
    CHECK(dbl("1e3", 0, 1e4, &x, err) == 0 && x == 1000);
    CHECK(dbl("1E-3", 0, 1, &x, err) == 0 && x == 1e-3);
    CHECK(dbl("0", 0, 1, &x, err) == 0 && x == 0);
    CHECK(dbl("1e-400", -1, 1, &x, err) == 0 && x == 0); /* underflow rounds to zero */
    const char *bad_d[] = {"", " 1", "1 ", ".", "-", "+", "e5", "1e", "1e+", "1.2.3", "--1",
                           "inf", "-inf", "nan", "infinity", "0x1p3", "1,5", "1e400", "-1e400",
                           "5 cm", "1f", "\n", NULL};
    for (int i = 0; bad_d[i]; i++) {
        x = 42;
        int rc = dbl(bad_d[i], -DBL_MAX, DBL_MAX, &x, err);
        CHECK(rc == -1);
        CHECK(x == 42);
        CHECK(strstr(err, "--opt") != NULL);
        if (rc != -1)
            fprintf(stderr, "  accepted '%s'\n", bad_d[i]);
    }
    CHECK(dbl("1e30", 0, 1e9, &x, err) == -1 && strstr(err, "out of range") &&
          strstr(err, "1e30"));
    CHECK(dbl("-1", 0, 1e9, &x, err) == -1 && strstr(err, "out of range"));
    CHECK(dbl("1e400", 0, 1e9, &x, err) == -1 && strstr(err, "too large"));
    CHECK(dbl("x", 0, 1e9, &x, err) == -1 && strstr(err, "got 'x'"));
    return test_exit();
}
