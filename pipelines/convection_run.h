/* SPDX-License-Identifier: MIT
 * The convection pattern of a run file (convection_run.c): its snapshots read into scaling's
 * struct scaling_snapshots and measured by scaling_convection_measure; the lines `regolith info`
 * prints, the sweep table's columns, and `regolith scaling convection RUN.h5 [-o DIR]`. */
#ifndef REGOLITH_CONVECTION_RUN_H
#define REGOLITH_CONVECTION_RUN_H

#include <stddef.h>

#include "dem_error.h"
#include "scaling.h"

struct pc_convection {
    int have;                   /* measured (why says why not) */
    char why[512];
    struct scaling_convection c;
    size_t n_frames;
    double *cycle, *mixing;     /* [n_frames] each frame's cycle and mixing index */
    double container_radius;    /* [cm] R used for the bands */
    double first_cycle, final_cycle; /* [-] of the first and last snapshot */
    int from_summary;                /* 1: read from the run file's /summary/convection (then
                                        cycle, mixing and the rings are not filled) */
};

/* Read and measure (default options). Returns 0 (have = 1), or -1 with why set: no snapshots,
 * a container without an axis (floor), a file that does not read. Free with pc_convection_free. */
int pc_convection_of_run(const char *path, struct pc_convection *out);
void pc_convection_free(struct pc_convection *p);

/* The numbers a run file keeps in /summary/convection (what pc_convection_store wrote):
 * 0 and out filled (from_summary = 1), or -1 when the group is absent or incomplete. */
int pc_convection_of_summary(const char *path, struct pc_convection *out);

/* /summary/convection when the run file has it, else measured from its snapshots. */
int pc_convection_read(const char *path, struct pc_convection *out);

/* After a run: measure the finished run file (pc_convection_of_run) and keep the numbers in its
 * /summary/convection (dem_runfile_put_summary_group: the file is replaced atomically). Returns
 * 1 stored (out, if not NULL, filled), 0 nothing to measure (no two same-phase snapshots, a
 * floor alone: err says so), -1 the file could not be changed (err says why; it is unchanged).
 * err may be NULL. */
int pc_convection_store(const char *path, struct pc_convection *out, struct dem_error *err);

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
