#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""One error convention, checked (issue 15 item 7): fails (exit 1, one line per problem) when a
header of core/, scaling/, seismic/, render/ or pipelines/ declares a function that takes a
caller's message buffer, `char *err, size_t len` or any spelling of it (char *msg / *message /
*error / *errbuf followed by a size_t, a `char err[N]` parameter, a `size_t errlen`), or
re-declares one of the four retired error types or helpers. In pipelines/*.h any name is
refused (`char *why, size_t len`, `char *reason, size_t cap`): a non-const `char *` parameter
directly followed by a `size_t` one, except in the few functions whose text output that buffer is
(TEXT_OUT: a formatted duration, a found path), which are not errors. A fallible function returns its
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
NAME = r"(?:err\w*|e|msg\w*|message|error\w*|errbuf|why\w*)"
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

# pipelines/*.h: a caller's buffer under any name (issue 15 item 7's last piece); the names the
# rules above already refuse are left to them, so one declaration is one problem.
PIPELINE_BUFFER = re.compile(r"\b(const\s+)?char\s*\*\s*(\w+)\s*,\s*size_t\s+\w+")
# The functions of pipelines/*.h whose char * and size_t are the text they produce, not an error
# message (each is void or returns what it wrote); add one here only for such output.
TEXT_OUT = {"cli_subcommands", "pipeline_find_scene", "pipeline_format_duration",
            "pipeline_format_shortest"}
PIPELINE_WHY = "takes a caller's message buffer (char *, size_t): take a struct dem_error * instead"


def function_of(code, pos):
    """The name of the function whose declaration holds code[pos]."""
    start = max(code.rfind(c, 0, pos) for c in ";{}#")
    names = re.findall(r"(\w+)\s*\(", code[start + 1:pos])
    return names[0] if names else ""


def pipeline_buffers(code):
    for m in PIPELINE_BUFFER.finditer(code):
        if m.group(1) or re.fullmatch(NAME, m.group(2)):
            continue
        if function_of(code, m.start()) in TEXT_OUT:
            continue
        yield m.start()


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
        rel = os.path.relpath(path, root).replace(os.sep, "/")
        found = [(m.start(), why) for rx, why in RULES for m in rx.finditer(code)]
        if re.fullmatch(r"pipelines/[^/]+\.h", rel):
            found += [(pos, PIPELINE_WHY) for pos in pipeline_buffers(code)]
        for pos, why in sorted(found):
            line = code.count("\n", 0, pos) + 1
            problems.append(f"{rel}:{line}: {why}")
    return problems


def self_test():
    bad = {
        "core/sim/include/a.h": "int f(const char *p, char *err, size_t len);\n",
        "pipelines/b.h": "int g(int x,\n      char *msg,\n      size_t cap);\n",
        "render/c.h": "void h(char err[512]);\n",
        "scaling/d.h": "int k(struct scaling_error *e);\n",
        "seismic/e.h": "int m(const char *t, char *errbuf, size_t n);\n",
        "pipelines/f.h": "int n(const char *path, char *why, size_t len);\n",
        "pipelines/g.h": "int q(const struct s *p,\n      char *reason,\n      size_t cap);\n"
                         "void pipeline_format_duration(double s, char *buf, size_t n);\n",
    }
    good = {
        "core/sim/include/a.h": "/* was: char *err, size_t len */\n"
                                "int f(const char *p, struct dem_error *err);\n"
                                "size_t fmt(char *buf, size_t len);\n",
        "pipelines/h.h": "/* was: char *why, size_t len */\n"
                         "int n(const char *path, struct dem_error *err);\n"
                         "void pipeline_format_duration(double s, char *buf, size_t n);\n"
                         "int put(long g, const char *base, size_t stride, size_t n);\n"
                         "long find(const struct t *t, const char *id, size_t hint);\n",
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
            if name == "bad":  # each bad header refused, once
                ok = ok and sorted(p.split(":")[0] for p in got) == sorted(files)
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
