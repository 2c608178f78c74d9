#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The dependency picture, checked: fails (exit 1, one line per problem) on

  1. an #include that goes up the layer diagram (LAYERS below),
  2. an include cycle between source files (a.h -> b.h -> a.h, however long),
  3. with --build DIR: a cycle between the .c files of one library through the symbols they
     use of each other (nm on the library's objects: rise.c calls series.c and series.c calls
     rise.c), except the pairs listed in KNOWN_CYCLES.

Usage: check_includes.py SOURCE_ROOT [--build BUILD_ROOT]
       check_includes.py --self-test      (builds bad trees in a temporary folder and checks
                                           that each is refused; exit 0 when all are)
Python 3 standard library only (and nm from binutils for --build).
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

# The layers, bottom first: folder, and the folders its files may include besides their own.
# core/error (regolith_error) is the error mechanism every library shares.
# core is two libraries: the engine (core/engine: the DEM physics, libm, GSL and OpenMP only)
# and the experiment on it (core/sim: scenes, pour, runs, beds, run files; HDF5 and inih).
LAYERS = {
    "core/error": [],  # the one error mechanism (dem_error.h): libc only, under everything
    "core/engine": ["core/error"],
    "core/sim": ["core/error", "core/engine"],
    "seismic": ["core/error"],  # needs nothing else of core
    "scaling": ["core/error", "core/engine", "core/sim"],
    "render": ["core/error", "core/engine", "core/sim"],
    "pipelines": ["core/error", "core/engine", "core/sim", "scaling", "seismic", "render"],
    "tests": None,  # None: may include anything
}

# Library headers a layer may not include (the engine knows nothing of HDF5 or scene files).
FORBIDDEN_SYSTEM = {
    "core/engine": re.compile(r"^(hdf5.*|H5.*|ini|INIReader)\.h$"),
}

# Symbol-level cycles known and being removed elsewhere. Delete a line when its fix lands; the
# check then keeps it fixed. (Issue 15 item 6's run.c <-> output.c is gone: run.c calls the
# run-file module, runfile.c, which calls nothing of run.c.)
KNOWN_CYCLES = []

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
SOURCE_EXT = (".c", ".h")


def layer_of(rel):
    """The longest folder of LAYERS that holds rel (core/engine/x.c -> core/engine)."""
    best = None
    for layer in LAYERS:
        if rel.startswith(layer + "/") and (best is None or len(layer) > len(best)):
            best = layer
    return best


def sources(root):
    out = []
    for top in LAYERS:
        base = os.path.join(root, top)
        for dirpath, dirnames, files in os.walk(base):
            dirnames[:] = [d for d in dirnames if not d.startswith(("build", "."))]
            for f in files:
                if f.endswith(SOURCE_EXT):
                    out.append(os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/"))
    return sorted(out)


def resolve(root, rel, name, by_base):
    """The project file an include names, or None (a system or generated header). Like the
    compiler: first next to the including file, then the project's headers by name (a module's
    include/ folder or its private folder), preferring the includer's own layer."""
    near = os.path.normpath(os.path.join(os.path.dirname(rel), name)).replace(os.sep, "/")
    if os.path.isfile(os.path.join(root, near)):
        return near
    cands = [c for c in by_base.get(os.path.basename(name), []) if c.endswith(name)]
    if not cands:
        return None
    own = [c for c in cands if layer_of(c) == layer_of(rel)]
    return sorted(own or cands)[0]


def include_graph(root):
    files = sources(root)
    by_base = {}
    for f in files:
        if f.endswith(".h"):
            by_base.setdefault(os.path.basename(f), []).append(f)
    graph = {}
    for f in files:
        with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
            text = fh.read()
        deps = []
        for kind, name in INCLUDE.findall(text):
            if kind == "<" and os.path.basename(name) not in by_base:
                continue  # a system header
            target = resolve(root, f, name, by_base)
            if target and target != f:
                deps.append(target)
        graph[f] = deps
    return graph


def cycles(graph):
    """Strongly connected components with more than one node (Tarjan, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(graph.get(start, [])))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(graph.get(w, []))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
    return out


def check_includes(root):
    problems = []
    graph = include_graph(root)
    for f in sources(root):
        banned = FORBIDDEN_SYSTEM.get(layer_of(f))
        if not banned:
            continue
        with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
            for _, name in INCLUDE.findall(fh.read()):
                if banned.match(os.path.basename(name)):
                    problems.append(f"{f}: includes {name}, which {layer_of(f)} may not use")
    for f, deps in sorted(graph.items()):
        la = layer_of(f)
        if la is None:
            continue
        allowed = LAYERS[la]
        if allowed is None:
            continue
        for d in deps:
            lb = layer_of(d)
            if lb != la and lb not in allowed:
                may = ", ".join(allowed) if allowed else "no other folder"
                problems.append(f"{f}: includes {d}, but {la} may include only {may}")
    for comp in cycles(graph):
        problems.append("include cycle: " + " <-> ".join(comp))
    return problems


def nm_symbols(obj):
    out = subprocess.run(["nm", "-P", obj], capture_output=True, text=True, check=True).stdout
    defined, used = set(), set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) < 2:
            continue
        name, kind = parts[0], parts[1]
        if kind == "U":
            used.add(name)
        elif kind in "TDBRCVW":
            defined.add(name)
    return defined, used


def check_symbols(root, build):
    """Within each library (a lib*.a.p folder of objects), .c -> .c edges by symbol use."""
    problems = []
    for dirpath, dirnames, files in os.walk(build):
        if not os.path.basename(dirpath).startswith("lib") or not dirpath.endswith(".a.p"):
            continue
        module = os.path.relpath(os.path.dirname(dirpath), build).replace(os.sep, "/")
        objs = {}
        for f in files:
            if f.endswith(".c.o"):
                src = module + "/" + f[:-2]
                if os.path.isfile(os.path.join(root, src)):
                    objs[src] = os.path.join(dirpath, f)
        syms = {src: nm_symbols(o) for src, o in objs.items()}
        owner = {}
        for src, (defined, _) in syms.items():
            for s in defined:
                owner.setdefault(s, src)
        graph = {src: sorted({owner[s] for s in used if s in owner and owner[s] != src})
                 for src, (_, used) in syms.items()}
        for comp in cycles(graph):
            if set(comp) in KNOWN_CYCLES:
                continue
            problems.append("symbol cycle in " + module + ": " + " <-> ".join(comp))
    return problems


def self_test():
    """Each bad tree must be refused, the good one accepted."""
    trees = {
        "good": {"core/sim/include/dem.h": '#include "dem_engine.h"\n',
                 "core/engine/include/dem_engine.h": "",
                 "core/engine/a.c": '#include "dem_engine.h"\n#include <math.h>\n',
                 "core/sim/b.c": '#include "dem.h"\n#include <hdf5.h>\n#include <ini.h>\n',
                 "pipelines/p.c": '#include "dem.h"\n#include "seismic.h"\n',
                 "seismic/include/seismic.h": "", "tests/t.c": '#include "../core/engine/a.c"\n'},
        "cycle": {"core/engine/a.h": '#include "b.h"\n', "core/engine/b.h": '#include "c.h"\n',
                  "core/engine/c.h": '#include "a.h"\n'},
        "upward": {"core/engine/a.c": '#include "commands.h"\n', "pipelines/commands.h": ""},
        "seismic_core": {"seismic/s.c": "#include <dem.h>\n", "core/sim/include/dem.h": ""},
        "library_pipelines": {"scaling/s.c": '#include "../pipelines/report.h"\n',
                              "pipelines/report.h": ""},
        "engine_sim": {"core/engine/world.c": '#include "dem_sim.h"\n',
                       "core/sim/include/dem_sim.h": ""},
        "engine_umbrella": {"core/engine/world.c": "#include <dem.h>\n",
                            "core/sim/include/dem.h": ""},
        "engine_hdf5": {"core/engine/world_state.c": "#include <hdf5.h>\n"},
        "engine_ini": {"core/engine/scene.c": '#include "ini.h"\n'},
    }
    failures = 0
    for name, files in trees.items():
        tmp = tempfile.mkdtemp(prefix="check_includes_")
        try:
            for rel, text in files.items():
                os.makedirs(os.path.join(tmp, os.path.dirname(rel)), exist_ok=True)
                with open(os.path.join(tmp, rel), "w") as fh:
                    fh.write(text)
            problems = check_includes(tmp)
        finally:
            shutil.rmtree(tmp)
        ok = (not problems) if name == "good" else bool(problems)
        print(f"self-test {name}: {'ok' if ok else 'WRONG'} ({'; '.join(problems) or 'clean'})")
        failures += not ok
    cc = shutil.which("cc")
    if cc and shutil.which("nm"):
        tmp = tempfile.mkdtemp(prefix="check_symbols_")
        try:
            os.makedirs(os.path.join(tmp, "src/scaling"))
            obj = os.path.join(tmp, "build/scaling/libx.a.p")
            os.makedirs(obj)
            code = {"rise.c": "int series(int);\nint rise(int n) { return n ? series(n - 1) : 0; }\n",
                    "series.c": "int rise(int);\nint series(int n) { return n ? rise(n - 1) : 1; }\n"}
            for f, text in code.items():
                with open(os.path.join(tmp, "src/scaling", f), "w") as fh:
                    fh.write(text)
                subprocess.run([cc, "-c", os.path.join(tmp, "src/scaling", f), "-o",
                                os.path.join(obj, f + ".o")], check=True)
            problems = check_symbols(os.path.join(tmp, "src"), os.path.join(tmp, "build"))
        finally:
            shutil.rmtree(tmp)
        ok = bool(problems)
        print(f"self-test symbol_cycle: {'ok' if ok else 'WRONG'} ({'; '.join(problems)})")
        failures += not ok
    else:
        print("self-test symbol_cycle: no cc or nm here, not run")
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) not in (2, 4) or (len(argv) == 4 and argv[2] != "--build"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = argv[1]
    problems = check_includes(root)
    n_files = len(sources(root))
    if len(argv) == 4:
        problems += check_symbols(root, argv[3])
    for p in problems:
        print(p)
    print(f"{n_files} files: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
