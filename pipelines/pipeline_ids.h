/* SPDX-License-Identifier: MIT
 * Runs counted once (issue 24, item 3): the run ids read from tables or a manifest, each with
 * where it came from (a source index and a line), and the first id seen twice
 * (pipeline_ids.c). A run counted twice shrinks a point's se as if it were a new seed. */
#ifndef REGOLITH_PIPELINE_IDS_H
#define REGOLITH_PIPELINE_IDS_H

#include <stddef.h>

#include "dem_error.h"

struct pipeline_id_row {
    char id[64];
    const char *src; /* the caller's name of its source (kept as given, not copied) */
    size_t line, seq; /* seq: the order noted */
};

struct pipeline_ids {
    struct pipeline_id_row *row;
    size_t n, cap;
};

/* Note id from source src (a name that outlives s), line line. 0, or -1 out of memory. */
int pipeline_ids_add(struct pipeline_ids *s, const char *id, const char *src, size_t line);
/* The first id noted twice (sorting the rows): 1 with *a and *b its two rows in reading order,
 * or 0 when every id is noted once. */
int pipeline_ids_duplicate(struct pipeline_ids *s, const struct pipeline_id_row **a,
                           const struct pipeline_id_row **b);
/* pipeline_ids_duplicate as a check: 0, or -1 with "run ID is counted twice: SRC{suffix}:LINE
 * and SRC{suffix}:LINE (...); give each run once" in err. */
int pipeline_ids_check(struct pipeline_ids *s, const char *suffix, struct dem_error *err);
void pipeline_ids_free(struct pipeline_ids *s);

#endif
