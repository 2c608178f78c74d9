/* SPDX-License-Identifier: MIT
 * The convection pattern of a run file (convection_run.c): its snapshots read into scaling's
 * struct scaling_snapshots and measured by scaling_convection_measure; the lines `regolith info`
 * prints, the sweep table's columns, and `regolith scaling convection RUN.h5 [-o DIR]`. */
#ifndef REGOLITH_CONVECTION_RUN_H
#define REGOLITH_CONVECTION_RUN_H

#include <stddef.h>

#include "scaling.h"

struct pc_convection {
    int have;                   /* measured (why says why not) */
    char why[512];
    struct scaling_convection c;
    size_t n_frames;
    double *cycle, *mixing;     /* [n_frames] each frame's cycle and mixing index */
    double container_radius;    /* [cm] R used for the bands */
};

/* Read and measure (default options). Returns 0 (have = 1), or -1 with why set: no snapshots,
 * a container without an axis (floor), a file that does not read. Free with pc_convection_free. */
int pc_convection_of_run(const char *path, struct pc_convection *out);
void pc_convection_free(struct pc_convection *p);

/* For `regolith info`: the numbers as text lines (stdout), or as a "convection" member of a
 * cJSON object (void * to keep cJSON out of this header). */
void pc_convection_print(const char *path);
void pc_convection_json(const char *path, void *cjson_object);

/* regolith scaling convection RUN.h5 [-o DIR]: print, write DIR/convection.png */
int cmd_scaling_convection(int argc, char **argv);

/* regolith scaling critical-speed --from DIR ... -o FIG.png (scaling_critical.c): M14 Fig. 9
 * refitted from collected sweep tables; argv[0] is "critical-speed" */
int cmd_scaling_critical_from(int argc, char **argv);

#endif
