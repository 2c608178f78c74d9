/* SPDX-License-Identifier: MIT
 * The `regolith` sub-commands. Each lives in pipelines/cmd_<name>.c and exports one entry point
 * `int cmd_<name>(int argc, char **argv)` (argv[0] is the sub-command's name) returning the
 * process exit code: 0 ok, 1 run error, 2 usage or scene error.
 * To add a command: write its file, add it to pipelines/meson.build and one X(...) line below. */
#ifndef REGOLITH_COMMANDS_H
#define REGOLITH_COMMANDS_H

enum { EXIT_OK = 0, EXIT_RUN_ERROR = 1, EXIT_USAGE = 2 };

/* X(name, one-line summary) */
#define REGOLITH_COMMANDS(X)                                                            \
    X(run, "shake a bed (pouring it first) and write an HDF5 run file")                      \
    X(pour, "pour a bed and write it to a bed file")                                         \
    X(info, "print what a run file holds: parameters, bed depth, rise cycle, run time")       \
    X(scene, "list every scene key (--keys) or check a scene file (--check)")                 \
    X(render, "render snapshots of a run as PNG frames or a movie (OSMesa, offscreen)")      \
    X(export, "write a run's snapshots as LAMMPS dump (OVITO) or VTK (ParaView) files")          \
    X(report, "write asteroid reports: impact shaking vs the Brazil-nut thresholds")         \
    X(scaling, "check M14's scaling laws: six gravities (gravity), the critical speed (critical-speed)") \
    X(sweep, "sweep scene keys over a plan: local cores or a Slurm job array, one table") \
    X(version, "print the program version")

#define X(name, summary) int cmd_##name(int argc, char **argv);
REGOLITH_COMMANDS(X)
#undef X

#endif
