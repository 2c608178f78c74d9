/* SPDX-License-Identifier: MIT
 * Writing the pipelines' own files safely (pipeline_write.c; issue 24, items 5 and 6): a write
 * never goes through a symbolic link planted at its name, a table appears whole or not at all
 * (a temporary file beside it, fsync, rename), and a failed write says whether the disk is full.
 * Run, bed and checkpoint files are core's (core/sim), written the same way there. */
#ifndef REGOLITH_PIPELINE_WRITE_H
#define REGOLITH_PIPELINE_WRITE_H

#include <stddef.h>
#include <stdio.h>

#include "dem_error.h"

/* Open path for writing (append: at its end, else truncated) without following a link: a
 * symbolic link there is removed and a file made in its place, so what it pointed to is never
 * written. A descriptor, or -1 (errno set). */
int pipeline_open_nofollow(const char *path, int append);

/* Start writing path through its temporary file PATH.tmp: any stale file or link of that name
 * is removed, the new one created exclusively. NULL with err set. */
FILE *pipeline_tmp_open(const char *path, struct dem_error *err);
/* Finish it: flush, fsync, close, rename PATH.tmp onto path (and fsync the folder). On any
 * failure the temporary file is removed and err says why (pipeline_write_error). 0, or -1. */
int pipeline_tmp_commit(FILE *f, const char *path, struct dem_error *err);
/* The two halves of pipeline_tmp_commit, for files that appear together: flush, fsync and close
 * (PATH.tmp removed on failure); rename PATH.tmp onto path. 0, or -1 with err. */
int pipeline_tmp_close(FILE *f, const char *path, struct dem_error *err);
int pipeline_tmp_rename(const char *path, struct dem_error *err);
/* Drop it (an error before the end): close f and remove PATH.tmp. */
void pipeline_tmp_abort(FILE *f, const char *path);
/* n bytes as the whole of PATH.tmp, closed and synced but not renamed (pipeline_tmp_rename). 0,
 * or -1 with err (nothing left behind). */
int pipeline_write_tmp(const char *path, const void *data, size_t n, struct dem_error *err);

/* err for a write of path that failed with errno e: "no space left on device writing PATH",
 * "disk quota exceeded ...", "file size limit exceeded ... (see ulimit -f)", else "writing
 * PATH failed: strerror". The caller's hint to free space belongs only after the first three
 * (pipeline_errno_is_space). */
void pipeline_write_error(struct dem_error *err, const char *path, int e);
int pipeline_errno_is_space(int e);

#endif
