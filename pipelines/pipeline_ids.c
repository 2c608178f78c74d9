/* SPDX-License-Identifier: MIT
 * Run ids counted once (pipeline_ids.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"
#include "pipeline_ids.h"

int pipeline_ids_add(struct pipeline_ids *s, const char *id, const char *src, size_t line)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 256;
        struct pipeline_id_row *g = realloc(s->row, cap * sizeof *g);
        if (!g)
            return -1;
        s->row = g;
        s->cap = cap;
    }
    struct pipeline_id_row *w = &s->row[s->n++];
    snprintf(w->id, sizeof w->id, "%s", id);
    w->src = src;
    w->line = line;
    w->seq = s->n - 1;
    return 0;
}

/* by id, then in reading order (the row noted first) */
static int by_id(const void *a, const void *b)
{
    const struct pipeline_id_row *x = a, *y = b;
    int c = strcmp(x->id, y->id);
    return c ? c : (x->seq > y->seq) - (x->seq < y->seq);
}

int pipeline_ids_duplicate(struct pipeline_ids *s, const struct pipeline_id_row **a,
                           const struct pipeline_id_row **b)
{
    if (s->n > 1)
        qsort(s->row, s->n, sizeof *s->row, by_id);
    for (size_t i = 0; i + 1 < s->n; i++)
        if (!strcmp(s->row[i].id, s->row[i + 1].id)) {
            *a = &s->row[i];
            *b = &s->row[i + 1];
            return 1;
        }
    return 0;
}

int pipeline_ids_check(struct pipeline_ids *s, const char *suffix, struct dem_error *err)
{
    const struct pipeline_id_row *a, *b;
    if (!pipeline_ids_duplicate(s, &a, &b))
        return 0;
    dem_error_set(err, DEM_ERR_FORMAT,
                  "run %s is counted twice: %s%s:%zu and %s%s:%zu (the same folder twice, a "
                  "copy or a link?); give each run once",
                  a->id, a->src, suffix, a->line, b->src, suffix, b->line);
    return -1;
}

void pipeline_ids_free(struct pipeline_ids *s)
{
    free(s->row);
    s->row = NULL;
    s->n = s->cap = 0;
}
