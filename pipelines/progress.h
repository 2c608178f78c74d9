/* SPDX-License-Identifier: MIT
 * The progress of `regolith pour` and `regolith run` (progress.c), private to pipelines/. */
#ifndef REGOLITH_PROGRESS_H
#define REGOLITH_PROGRESS_H

#include <stdio.h>

#include "dem.h"

struct progress_ctx {
    int quiet, tty;
    double last_print, last_fraction;
    int printed;
    FILE *json; /* --progress-json: one JSON object per progress call, NULL = none */
};

/* --progress-json PATH ("-" is stderr; a file is created, replaced, and closed by
 * progress_json_close): 0, or EXIT_USAGE after a message naming the command. */
int progress_json_open(const char *cmd, const char *path, struct progress_ctx *c);
void progress_json_close(struct progress_ctx *c);

/* The command line as one string for the run file's /provenance, joined before getopt_long
 * permutes argv (kept until the next call; NULL when out of memory). */
char *progress_join_argv(int argc, char **argv);

/* The dem_progress callback (ctx is a struct progress_ctx): 1 asks the run to stop (SIGINT or
 * SIGTERM came). */
int progress_report(void *ctx, const struct dem_progress *p);
/* End the live line. */
void progress_done(struct progress_ctx *c);

#endif
