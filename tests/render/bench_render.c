/* SPDX-License-Identifier: MIT
 * Frame-rate benchmark of `regolith render` on the 1801-sphere bed of M14's default setup:
 * 1800 spheres of 1 cm and one 3 cm intruder in a 10 cm cylinder (bed.h5, about 22 cm deep),
 * F snapshots in which the intruder climbs from the floor to the surface while the container
 * shakes. It writes the run file (with core's writer, runfile.h), then runs the command at 1024 x 1024 with
 * --timing, which splits the time per frame into reading (HDF5 hyperslab), drawing (cull, OpenGL
 * on llvmpipe, caption) and PNG encoding. Not a test: it prints figures and fails only if a run
 * fails. Usage: bench_render REGOLITH_EXE WORK_DIR [FRAMES]   (default 40 frames) */
#define _XOPEN_SOURCE 700 /* realpath */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "bed.h"
#include "runfile.h"

#define NS 1800

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_render REGOLITH_EXE WORK_DIR [FRAMES]\n");
        return 2;
    }
    char exe[PATH_MAX], work[PATH_MAX];
    if (!realpath(argv[1], exe) || !realpath(argv[2], work)) {
        fprintf(stderr, "bench_render: cannot resolve %s or %s\n", argv[1], argv[2]);
        return 2;
    }
    size_t f = argc > 3 ? (size_t)atol(argv[3]) : 40;
    if (f < 2)
        f = 2;
    static double x0[(NS + 1) * 3], r[NS + 1];
    static int32_t species[NS + 1], layer[NS + 1];
    size_t n = bed_generate(NS, 0.5, 1.5, 5.0, 10, x0, r, species, layer);
    if (n != NS + 1) {
        fprintf(stderr, "bench_render: bed generation failed\n");
        return 1;
    }
    double top = 0;
    for (size_t i = 0; i < n; i++)
        top = fmax(top, x0[3 * i + 2] + r[i]);
    double *pos = malloc(f * n * 3 * sizeof *pos), *vel = malloc(f * n * 3 * sizeof *vel);
    for (size_t k = 0; k < f; k++)
        for (size_t i = 0; i < n; i++) {
            double *p = pos + (k * n + i) * 3, *v = vel + (k * n + i) * 3;
            double ph = 0.7 * (double)k + 0.013 * (double)i;
            p[0] = x0[3 * i] + 0.02 * sin(ph);
            p[1] = x0[3 * i + 1] + 0.02 * cos(ph);
            p[2] = x0[3 * i + 2] + 0.03 * sin(1.3 * ph);
            v[0] = 2.0 * cos(ph), v[1] = -2.0 * sin(ph), v[2] = 3.0 * cos(1.3 * ph);
            if (species[i] == 1) /* the intruder climbs to the surface */
                p[2] = x0[3 * i + 2] + (top - 3.0) * (double)k / (double)(f - 1), v[2] = 5.0;
        }
    struct runfile_spec spec = {
        .n = n, .n_frames = f, .obs_per_frame = 10, .steps_per_obs = 100, .dt = 2e-5,
        .pos = pos, .vel = vel, .radius = r, .species = species, .layer = layer,
        .container_radius = 5.0, .floor_z = 0.0, .amplitude = 0.5,
        .omega = 2.0 * acos(-1.0) * 5.0, .vlen_strings = 1, .omit = OMIT_NONE,
    };
    char path[PATH_MAX + 32], cmd[4 * PATH_MAX];
    snprintf(path, sizeof path, "%s/bench.h5", work);
    if (runfile_write(path, &spec)) {
        fprintf(stderr, "bench_render: cannot write %s\n", path);
        return 1;
    }
    printf("bed: %zu spheres (1800 x 1 cm + one 3 cm intruder), cylinder 10 cm, %.1f cm deep, "
           "%zu snapshots\n", n, top, f);
    static const char *runs[][2] = {
        {"section, colour by kind", "--color kind"},
        {"section, colour by speed", "--color speed"},
        {"perspective, colour by layer", "--view perspective --color layer"},
    };
    int rc = 0;
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        printf("\n%s (1024 x 1024):\n", runs[i][0]);
        fflush(stdout);
        snprintf(cmd, sizeof cmd,
                 "'%s' render '%s' --all -o '%s/bench_frames' --width 1024 --height 1024 %s "
                 "--timing --quiet", exe, path, work, runs[i][1]);
        int st = system(cmd);
        if (!WIFEXITED(st) || WEXITSTATUS(st)) {
            fprintf(stderr, "bench_render: failed: %s\n", cmd);
            rc = 1;
        }
    }
    free(pos);
    free(vel);
    return rc;
}
