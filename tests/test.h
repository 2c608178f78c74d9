/* SPDX-License-Identifier: MIT
 * Minimal test helpers for regolith's tests: one line per failure, a non-zero exit if any.
 * CHECK(cond), CHECK_REL(got, want, rtol), CHECK_ABS(got, want, atol); MEASURE() prints a
 * measured figure so the test log documents the error it found, not only pass/fail.
 * A test's main() ends with `return test_exit();`. Exit code 77 tells meson "skipped". */
#ifndef REGOLITH_TEST_H
#define REGOLITH_TEST_H

#include <math.h>
#include <stdio.h>

static int test_n_checks;
static int test_n_failures;

static inline void test_fail_(const char *file, int line, const char *what)
{
    test_n_failures++;
    fprintf(stderr, "%s:%d: FAIL: %s\n", file, line, what);
}

#define CHECK(cond)                                                                     \
    do {                                                                                \
        test_n_checks++;                                                                \
        if (!(cond))                                                                    \
            test_fail_(__FILE__, __LINE__, #cond);                                      \
    } while (0)

#define CHECK_REL(got, want, rtol)                                                      \
    do {                                                                                \
        double g_ = (got), w_ = (want), t_ = (rtol);                                    \
        test_n_checks++;                                                                \
        if (!(fabs(g_ - w_) <= t_ * fabs(w_))) {                                        \
            char b_[512];                                                               \
            snprintf(b_, sizeof b_, "%s = %.10g, want %s = %.10g (rel err %.3g > %.3g)", \
                     #got, g_, #want, w_, w_ != 0 ? fabs(g_ - w_) / fabs(w_) : INFINITY, \
                     t_);                                                               \
            test_fail_(__FILE__, __LINE__, b_);                                         \
        }                                                                               \
    } while (0)

#define CHECK_ABS(got, want, atol)                                                      \
    do {                                                                                \
        double g_ = (got), w_ = (want), t_ = (atol);                                    \
        test_n_checks++;                                                                \
        if (!(fabs(g_ - w_) <= t_)) {                                                   \
            char b_[512];                                                               \
            snprintf(b_, sizeof b_, "%s = %.10g, want %s = %.10g (abs err %.3g > %.3g)", \
                     #got, g_, #want, w_, fabs(g_ - w_), t_);                           \
            test_fail_(__FILE__, __LINE__, b_);                                         \
        }                                                                               \
    } while (0)

/* Print a measured figure: "measure: <name> = <value> <unit>". */
#define MEASURE(name, value, unit) printf("measure: %s = %.7g %s\n", (name), (double)(value), (unit))

static inline int test_exit(void)
{
    printf("%d checks, %d failed\n", test_n_checks, test_n_failures);
    return test_n_failures ? 1 : (test_n_checks ? 0 : 1);
}

#endif
