/* SPDX-License-Identifier: MIT
 * Run ids counted once (pipeline_ids.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pipeline_ids.h"

int pipeline_ids_add(struct pipeline_ids *s, const char *id, size_t src, size_t line)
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
    return 0;
}

/* by id, then in reading order (source, line) */
static int by_id(const void *a, const void *b)
{
    const struct pipeline_id_row *x = a, *y = b;
    int c = strcmp(x->id, y->id);
    if (c)
        return c;
    if (x->src != y->src)
        return x->src < y->src ? -1 : 1;
    return (x->line > y->line) - (x->line < y->line);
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

void pipeline_ids_free(struct pipeline_ids *s)
{
    free(s->row);
    s->row = NULL;
    s->n = s->cap = 0;
}
