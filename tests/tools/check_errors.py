#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""One error convention, checked (issue 15 item 7): fails (exit 1, one line per problem) when a
header of core/, scaling/, seismic/, render/ or pipelines/ declares a function that takes a
caller's message buffer, `char *err, size_t len` or any spelling of it (char *msg / *message /
*error / *errbuf followed by a size_t, a `char err[N]` parameter, a `size_t errlen`), or
re-declares one of the four retired error types or helpers. A fallible function returns its
status and puts the detail in a struct dem_error (core/error/include/dem_error.h): an object's
own, or the caller's as the last argument.

Usage: check_errors.py SOURCE_ROOT
       check_errors.py --self-test   (checks that bad headers are refused and good ones pass)
Python 3 standard library only."""
import os
import re
import sys
import tempfile

FOLDERS = ("core", "scaling", "seismic", "render", "pipelines")
NAME = r"(?:err\w*|e|msg\w*|message|error\w*|errbuf)"
RULES = [
    (re.compile(r"\bchar\s*\*\s*" + NAME + r"\s*,\s*size_t\b"),
     "takes a caller's message buffer (char *, size_t): take a struct dem_error * instead"),
    (re.compile(r"[(,]\s*char\s+" + NAME + r"\s*\[[^\]]*\]\s*[,)]"),
     "takes a message array parameter: take a struct dem_error * instead"),
    (re.compile(r"\bsize_t\s+errlen\b"), "takes an error-buffer length: take a struct dem_error *"),
    (re.compile(r"\bstruct\s+(scaling_error|seismic_err)\b"),
     "names a retired error type: use struct dem_error"),
    (re.compile(r"\b(render_set_msg|seismic_fail_msg)\s*\("),
     "declares a retired message helper: use dem_error_set"),
]
COMMENT = re.compile(r"/\*.*?\*/|//[^\n]*", re.S)


def headers(root):
    for top in FOLDERS:
        for dirpath, dirnames, files in os.walk(os.path.join(root, top)):
            dirnames[:] = [d for d in dirnames if not d.startswith(("build", "."))]
            for f in sorted(files):
                if f.endswith(".h"):
                    yield os.path.join(dirpath, f)


def check(root):
    problems = []
    for path in headers(root):
        with open(path, encoding="utf-8", errors="replace") as fh:
            text = fh.read()
        code = COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
        for rx, why in RULES:
            for m in rx.finditer(code):
                line = code.count("\n", 0, m.start()) + 1
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                problems.append(f"{rel}:{line}: {why}")
    return problems


def self_test():
    bad = {
        "core/sim/include/a.h": "int f(const char *p, char *err, size_t len);\n",
        "pipelines/b.h": "int g(int x,\n      char *msg,\n      size_t cap);\n",
        "render/c.h": "void h(char err[512]);\n",
        "scaling/d.h": "int k(struct scaling_error *e);\n",
        "seismic/e.h": "int m(const char *t, char *errbuf, size_t n);\n",
    }
    good = {
        "core/sim/include/a.h": "/* was: char *err, size_t len */\n"
                                "int f(const char *p, struct dem_error *err);\n"
                                "size_t fmt(char *buf, size_t len);\n",
    }
    ok = True
    for name, files, want in (("bad", bad, len(bad)), ("good", good, 0)):
        with tempfile.TemporaryDirectory() as d:
            for rel, text in files.items():
                os.makedirs(os.path.join(d, os.path.dirname(rel)), exist_ok=True)
                with open(os.path.join(d, rel), "w") as fh:
                    fh.write(text)
            got = check(d)
            print(f"self-test {name}: {len(got)} problem(s), want {want}")
            for p in got:
                print("  " + p)
            ok = ok and len(got) == want
    return 0 if ok else 1


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    problems = check(argv[1])
    for p in problems:
        print(p)
    n = sum(1 for _ in headers(argv[1]))
    print(f"{n} headers: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
