/* SPDX-License-Identifier: MIT
 * The sweep's text helpers (pipelines/sweep_text.c, issue 24 items 4 and 7): a CSV field is
 * quoted per RFC 4180 exactly when it holds a comma, quote, CR or LF, with "" for a quote; an
 * #SBATCH value is double-quoted with " and \ escaped and, for a file name, % doubled; a
 * terminal view escapes every control byte, \ and non-ASCII byte and stops at its limit. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep.h"
#include "test.h"

static const char *csv(const char *s)
{
    static char buf[256];
    memset(buf, 0, sizeof buf);
    FILE *f = fmemopen(buf, sizeof buf, "w");
    CHECK(f && !sw_csv_put(f, s));
    fclose(f);
    return buf;
}

static const char *esc(const char *s, size_t max)
{
    static char buf[256];
    memset(buf, 0, sizeof buf);
    FILE *f = fmemopen(buf, sizeof buf, "w");
    CHECK(f && !sw_text_escape(f, s, max));
    fclose(f);
    return buf;
}

int main(void)
{
    CHECK(!strcmp(csv("plain"), "plain"));
    CHECK(!strcmp(csv(""), ""));
    CHECK(!strcmp(csv("a,b"), "\"a,b\""));
    CHECK(!strcmp(csv("say \"x\""), "\"say \"\"x\"\"\""));
    CHECK(!strcmp(csv("two\nlines"), "\"two\nlines\""));
    CHECK(!strcmp(csv("cr\r"), "\"cr\r\""));

    char *q = sw_sbatch_arg("a b\"c\\d%e", 1);
    CHECK(q && !strcmp(q, "\"a b\\\"c\\\\d%%e\""));
    free(q);
    q = sw_sbatch_arg("50%", 0);
    CHECK(q && !strcmp(q, "\"50%\""));
    free(q);

    CHECK(sw_text_bad("ok name", NULL) == NULL);
    const char *t = "a\tb";
    CHECK(sw_text_bad(t, NULL) == t + 1);
    t = "a\"b";
    CHECK(sw_text_bad(t, NULL) == NULL && sw_text_bad(t, "\"") == t + 1);
    CHECK(sw_text_bad("del\x7f", NULL) != NULL);

    CHECK(!strcmp(esc("x\033[2J\\\xff", 100), "x\\x1b[2J\\x5c\\xff"));
    CHECK(!strcmp(esc("abcdef", 3), "abc..."));
    return test_exit();
}
