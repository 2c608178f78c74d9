/* SPDX-License-Identifier: MIT
 * The sweep's text helpers (pipelines/sweep_text.c, issue 24 items 4 and 7): a CSV field is
 * quoted per RFC 4180 exactly when it holds a comma, quote, CR or LF, with "" for a quote; an
 * #SBATCH value is double-quoted with " and \ escaped and, for a file name, % doubled; a
 * terminal view escapes every control byte, \ and non-ASCII byte and stops at its limit. */
#include <stdio.h>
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

int main(void)
{
    CHECK(!strcmp(csv("plain"), "plain"));
    CHECK(!strcmp(csv(""), ""));
    CHECK(!strcmp(csv("a,b"), "\"a,b\""));
    CHECK(!strcmp(csv("say \"x\""), "\"say \"\"x\"\"\""));
    CHECK(!strcmp(csv("two\nlines"), "\"two\nlines\""));
    CHECK(!strcmp(csv("cr\r"), "\"cr\r\""));

    char q[64];
    CHECK(!sw_sbatch_arg("a b\"c\\d%e", 1, q, sizeof q));
    CHECK(!strcmp(q, "\"a b\\\"c\\\\d%%e\""));
    CHECK(!sw_sbatch_arg("50%", 0, q, sizeof q));
    CHECK(!strcmp(q, "\"50%\""));
    CHECK(sw_sbatch_arg("too long for it", 0, q, 8) == -1);

    CHECK(sw_text_bad("ok name", NULL) == NULL);
    const char *t = "a\tb";
    CHECK(sw_text_bad(t, NULL) == t + 1);
    t = "a\"b";
    CHECK(sw_text_bad(t, NULL) == NULL && sw_text_bad(t, "\"") == t + 1);
    CHECK(sw_text_bad("del\x7f", NULL) != NULL);

    char e[64];
    sw_text_escape("x\033[2J\\\xff", 100, e, sizeof e);
    CHECK(!strcmp(e, "x\\x1b[2J\\x5c\\xff"));
    sw_text_escape("abcdef", 3, e, sizeof e);
    CHECK(!strcmp(e, "abc..."));
    return test_exit();
}
