/* SPDX-License-Identifier: MIT
 * Private layout of the domains (domain.c: a slab's rows, ghosts, pairs and results) that the
 * step (step.c) runs its phases on. One thread is the team of one domain, the world's own
 * rows (dem_domain_alias: no copy, no ghosts); a team of nt threads has one copy per thread. */
#ifndef REGOLITH_DOMAIN_H
#define REGOLITH_DOMAIN_H

#include "contact_batch.h"

/* One thread's summary of a step, on its own two cache lines: the box of its particles'
 * displacements since the rebuild, the largest overlap ratio (particles i, j in world rows;
 * j = UINT32_MAX and wall >= 0 for a wall) and the non-finite flag. */
struct dom_sum {
    double box[6];
    double max_overlap;
    uint32_t max_i, max_j;
    int max_wall, bad;
    double pad_[7];
};
_Static_assert(sizeof(struct dom_sum) == 128, "two cache lines per thread");

/* One thread's rows: [0, n_own) its particles, [n_own, n_rows) the ghosts. A copy owns its
 * arrays; the alias (the team of one) points into the world's and its contact index's. */
struct dem_domain {
    int alias; /* 1: the world's own rows (no ghosts, no exports, no write-back) */
    struct dem_particles p;
    size_t n_own, n_rows, cap_rows;
    uint32_t *gid;   /* [cap_rows] the world row of each row (NULL for the alias: the same) */
    uint32_t *src;   /* [cap_rows] a ghost's row in its owner's copy, then in its export rows */
    uint16_t *src_t; /* [cap_rows] a ghost's owner */
    /* the rows other threads hold as ghosts, and their copies (x, w, v_pred, w_pred) that
     * the owner writes after each drift and the others read: the working rows stay on
     * their core (a row another core has read must be won back before it is written) */
    uint32_t *exp_row;   /* [cap_rows] own rows exported, in export order */
    uint32_t *exp_of;    /* [cap_rows] own row -> export index, UINT32_MAX if none */
    double (*exp)[4][4]; /* two sets of cap_rows, by stamp parity */
    size_t n_exp;
    uint32_t *map; /* [world rows] the row here, UINT32_MAX if none */
    size_t cap_map;
    uint32_t (*ij)[2];
    struct dem_tangent_hist *hist;
    uint32_t *gk; /* [cap_pairs] the world's list index of each pair */
    uint8_t *wb;  /* [cap_pairs] 1: this thread writes the pair's history back (owns i) */
    size_t np, cap_pairs;
    struct dem_tangent_hist *wall_hist; /* [n_walls][cap_rows] own rows only */
    struct dem_block_result *pres;      /* [pair blocks] the results of the last pairs phase */
    struct dem_block_result *qres;      /* [particle blocks] those of the last particles phase */
    double (*dbox)[6];                  /* [particle blocks] displacement boxes since the rebuild */
    size_t cap_blocks, cap_pres;
    /* the wall candidates of its own rows (contact.c, dem_wall_candidates) */
    uint32_t *cand, *cand_off;
    double cand_m[DEM_MAX_WALLS];
    int cand_ax[DEM_MAX_WALLS];
    struct dem_kernel_args a;
    double time;  /* this thread's clock (its own fields under a gravity without jolts) */
    double clock; /* the profile hooks' last reading (step.c) */
    int timed;    /* the hooks read the clock: a team (the balance) or a profiled world */
    double busy;  /* seconds of pairs and particles since the last split (the balance) */
    char pad_[64];
};

struct dem_domains {
    struct dem_domain *d; /* [cap_t] a team's copies */
    int cap_t;
    uint16_t *owner; /* [cap] per world row: its thread */
    uint32_t *row;   /* [cap] per world row: its row in its thread's copy */
    uint32_t *order; /* [cap] world rows by height, thread by thread */
    uint32_t *bin;   /* [cap] scratch: each row's height bin */
    size_t cap;
    size_t off[DEM_MAX_THREADS + 1]; /* thread t owns order[off[t] .. off[t+1]) */
    double share[DEM_MAX_THREADS];   /* the balance: thread t's share of the particles */
    int share_nt;                    /* the team the shares are for (0: none yet) */
    struct dom_sum *sum;             /* [2][cap_t], by stamp parity */
    struct dem_domain one;           /* the team of one: the world's own rows */
    struct dom_sum one_sum[2];
};

/* domain.c */
struct dem_domains *dem_domains_get(struct dem_world *w);         /* w->dom, created if needed */
enum dem_status dem_domains_reserve(struct dem_world *w, int nt); /* copies for nt threads */
void dem_domains_split(struct dem_world *w, int nt); /* one thread: the slabs, balanced */
void dem_domain_alias(struct dem_world *w, struct dem_domain *d); /* the team of one */
void dem_domain_build(struct dem_world *w, int t);                /* thread t's copy */
void dem_domain_exports(struct dem_domains *D, int t, int nt);    /* after every build */
void dem_domain_write_back(struct dem_world *w, int t);
void dem_domain_import(struct dem_domains *D, int t, int64_t stamp);
void dem_domain_export(struct dem_domain *d, int64_t stamp);
void dem_domain_fields(struct dem_world *w, struct dem_domain *d, int local, double time);
void dem_dom_box_empty(double box[6]);
void dem_dom_box_grow(double box[6], const double b[6]);
void dem_dom_sum_result(struct dom_sum *s, const struct dem_domain *d,
                        const struct dem_block_result *r);
int dem_domains_stop_report(struct dem_world *w, const struct dom_sum *s, int nt);

#endif
