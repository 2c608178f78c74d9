/* SPDX-License-Identifier: MIT
 * Private declarations of the regolith engine: the world's layout and the functions the
 * engine's files share (core/sim reads the layout too: pour, beds, checkpoints). Nothing here is
 * part of the public API (core/engine/include/dem_engine.h). */
#ifndef REGOLITH_DEM_INTERNAL_H
#define REGOLITH_DEM_INTERNAL_H

#include <stdarg.h>
#include <stdbool.h>

#include <gsl/gsl_rng.h>

#include "dem_engine.h"

#define DEM_ALIGN 64

/* Mixed, converted contact parameters of one pair of material kinds (or particle kind x wall
 * kind): what the kernels see. The dashpots depend on the pair's reduced mass mu, so the table
 * holds the factors: C_n = cn_fac sqrt(mu), C_t = ct_fac sqrt(mu). */
struct dem_pair_params {
    double k_n, k_t;
    double cn_fac, ct_fac;
    double mu_s, mu_r, mu_t;
};

/* Tangential-spring history of one contact (S12 eq. 7): the spring S, the normal when S was
 * last carried, and the force evaluation that last saw the contact touching. A contact whose
 * stamp is not the previous evaluation's is new: its spring starts from zero. */
/* (64 bytes: the kernels move it as two rows of 4 doubles; see the assert below) */
struct dem_tangent_hist {
    double s[3];
    double n_old[3];
    double claim; /* end of the time interval this contact's last kick already covered,
                     relative to the next evaluation [s] (see contact.c: event quadrature) */
    int64_t stamp;
};
_Static_assert(sizeof(struct dem_tangent_hist) == 64, "history rows: s, n_old, claim, stamp");

/* Per-particle arrays are rows of 4 doubles (32 bytes), 64-byte aligned. */
struct dem_particles {
    size_t n, cap;
    double (*x)[4];  /* x, y, z, radius */
    double (*v)[4];  /* velocity (half step inside a step, full step between steps) */
    double (*w)[4];  /* spin */
    double (*vp)[4]; /* predicted velocity at the force evaluation time */
    double (*wp)[4]; /* predicted spin */
    double (*f)[4];  /* force [dyn] */
    double (*t)[4];  /* torque [dyn cm] */
    double (*x0)[4]; /* positions at the last neighbour-list rebuild */
    double *m, *inv_m, *inv_i;
    uint64_t *id;
    uint32_t *tags;
    int32_t *layer;
    int32_t *material;
};

/* Verlet list: pairs (i < j) sorted by i then j, with the history of each. */
struct dem_neighbor_cache;
struct dem_pairlist {
    size_t n, cap;
    uint32_t (*ij)[2];
    struct dem_tangent_hist *hist;
    struct dem_neighbor_cache *cache; /* neighbor.c's buffers, kept between rebuilds */
};

/* Gravity law state that evolves (jolts draw their sequence from the RNG as time passes). */
struct dem_gravity_state {
    struct dem_gravity law;
    gsl_rng *rng;
    double seg_t0;    /* current jolt segment start [s] */
    double seg_t1;    /* current jolt segment end [s] */
    int seg_on;       /* 1 during a jolt, 0 during a break */
    double target[3]; /* random jolt's target vector */
};

/* Derived from the pair list at each rebuild (contact.c): where each particle's pairs are, the
 * per-contact force buffer and the per-block results. Not state: dem_pairlist_reindex()
 * recomputes it from w->pairs (call it after replacing w->pairs, e.g. loading a checkpoint;
 * the step also notices a changed pair pointer or count). */
struct dem_block_result;
struct dem_kernels;
struct dem_contact_index {
    const uint32_t (*ij)[2]; /* the pair list this index was built for */
    size_t n_pairs, n;
    size_t nb_pairs, nb_parts; /* blocks of work */
    uint32_t *cpair;           /* per contact row: its pair (see struct dem_kernel_args) */
    double (*cf)[4], (*cti)[4], (*ctj)[4];
    struct dem_block_result *pres, *qres; /* per pair block, per particle block */
    double (*dbox)[6]; /* per particle block: box of the displacements since the rebuild */
    size_t cap_dbox, cap_cpair, cap_cf, cap_cti, cap_ctj, cap_pres, cap_qres;
    /* wall candidates (contact.c, wall_candidates): for a cylinder wall wi that can move only
     * along its axis (axis cand_ax[wi] = 0, 1 or 2; cand_m[wi] > 0), the particles that were
     * within cand_m[wi] of touching it at the rebuild positions x0, block by block: block b's
     * are cand[wi * n + cand_off[wi * (nb_parts + 1) + b] ...] up to the next block's offset */
    uint32_t *cand, *cand_off;
    size_t cap_cand, cap_cand_off;
    double cand_m[DEM_MAX_WALLS];
    int cand_ax[DEM_MAX_WALLS];
};

struct dem_world {
    struct dem_error err[1]; /* the last error (an array, so w->err is the pointer) */
    struct dem_config cfg;
    bool configured, started;
    struct dem_particles p;
    struct dem_pairlist pairs;
    struct dem_tangent_hist *wall_hist; /* [n_walls][cap] */
    struct dem_pair_params pp[DEM_MAX_MATERIALS][DEM_MAX_MATERIALS];
    struct dem_pair_params pw[DEM_MAX_MATERIALS][DEM_MAX_WALLS];
    double skin;
    double fatal;
    /* written by the step's master thread: kept off the lines the other threads read (a line
     * written on one core and read on another costs ~0.5 us on the project machine) */
    char pad0_[64];
    struct dem_gravity_state grav;
    double g_now[3]; /* gravity at the time of the last force evaluation */
    double wall_off[DEM_MAX_WALLS][3], wall_vel[DEM_MAX_WALLS][3];
    double time;
    uint64_t step;   /* steps taken; the force evaluation after step k carries stamp k */
    bool first_eval; /* the evaluation in dem_world_start: contacts there are not onsets */
    uint64_t n_rebuilds;
    /* results of the last force evaluation */
    double max_overlap;                    /* overlap / smaller radius */
    uint32_t max_overlap_i, max_overlap_j; /* j = UINT32_MAX for a wall (then wall index below) */
    int max_overlap_wall;
    size_t n_contacts, n_wall_contacts;
    double wall_force[DEM_MAX_WALLS][3];
    char pad1_[64];
    struct dem_contact_index index;
    const struct dem_kernels *kern; /* instruction set of the contact kernels */
    struct dem_kernel_args *args;   /* the kernels' arguments, kept between steps */
    struct dem_team_prof *prof;     /* team.c: per-thread phase seconds, or NULL (not profiled) */
    struct dem_domains *dom;        /* domain.c: the team's copies of the bed, or NULL */
};

/* world.c */
enum dem_status dem_world_prepare(struct dem_world *w); /* pair tables, skin, wall history */
/* step.c: one force evaluation at the current positions, no kick (dem_world_start) */
enum dem_status dem_world_evaluate(struct dem_world *w);
void dem_world_advance_fields(struct dem_world *w);     /* walls and gravity at w->time (contact.c) */

/* world_state.c: the state as plain arrays, for the files that store it (core/sim's
 * world_state_h5.c); the file's head gives the order of the restore calls. Histories are rows
 * of 7 doubles (s, n_old, claim) and a stamp; pairs first, then walls x particles. */
void dem_world_pack_pair_hist(const struct dem_world *w, double *rows, int64_t *stamps);
void dem_world_pack_wall_hist(const struct dem_world *w, double *rows, int64_t *stamps);
void dem_world_gravity_segment(const struct dem_world *w, double seg[6]); /* t0, t1, on, target */
enum dem_status dem_world_restore_check(const struct dem_world *w, long long n,
                                        struct dem_error *err);
enum dem_status dem_world_restore_particles(struct dem_world *w, struct dem_error *err);
enum dem_status dem_world_restore_pairs_alloc(struct dem_world *w, size_t n_pairs);
enum dem_status dem_world_restore_pairs(struct dem_world *w, const double *rows,
                                        const int64_t *stamps, struct dem_error *err);
void dem_world_restore_wall_hist(struct dem_world *w, const double *rows, const int64_t *stamps);
enum dem_status dem_world_restore_clock(struct dem_world *w, uint64_t step, uint64_t n_rebuilds,
                                        const double seg[6], struct dem_error *err);
enum dem_status dem_world_restore_finish(struct dem_world *w, struct dem_error *err);

/* status.c */
/* The engine's spelling of dem_error_set (dem_error.h): the message into e, the status back as
 * an enum dem_status. */
#define dem_set_error(e, s, ...) ((enum dem_status)dem_error_set((e), (int)(s), __VA_ARGS__))
void *dem_alloc_aligned(size_t bytes);
/* p holding at least need items of size bytes (realloc, 1.5x; contents kept); on failure p is
 * returned unchanged and *fail set */
void *dem_grow(void *p, size_t *cap, size_t need, size_t size, int *fail);
void dem_particles_free(struct dem_particles *p); /* every row array (the struct itself stays) */
double dem_monotonic_seconds(void); /* CLOCK_MONOTONIC [s] */

/* material.c */
enum dem_status dem_material_validate(const struct dem_material *m, int is_wall, size_t index,
                                      struct dem_error *err);
/* the kernels' parameters of a mixed material (dem_material_mix, dem_material_wall_mix) */
void dem_pair_params_of(const struct dem_material *m, struct dem_pair_params *out);

/* gravity.c */
enum dem_status dem_gravity_validate(const struct dem_gravity *g, struct dem_error *err);
enum dem_status dem_gravity_state_init(struct dem_gravity_state *s, const struct dem_gravity *g,
                                       double t0);
void dem_gravity_state_free(struct dem_gravity_state *s);
/* g(t) [cm s^-2]; advances the jolt sequence, so t must not decrease between calls. */
void dem_gravity_state_eval(struct dem_gravity_state *s, double t, double g[3]);

/* wall.c */
enum dem_status dem_wall_validate(const struct dem_wall *wl, size_t index, size_t n_materials,
                                  struct dem_error *err);

/* neighbor.c */
enum dem_status dem_pairlist_rebuild(struct dem_world *w);
/* the same in three parts, for a team: _begin on one thread, then _slab(w, q) for q = 0 ..
 * nt - 1 side by side, then _end on one thread (the list is the same bits for any nt) */
enum dem_status dem_pairlist_search_begin(struct dem_world *w, int nt);
void dem_pairlist_search_slab(struct dem_world *w, int q);
enum dem_status dem_pairlist_search_end(struct dem_world *w);
void dem_pairlist_free(struct dem_pairlist *pl); /* the list, its histories and the cache */

/* team.c: how many threads take a world's steps (the step: step.c), and the profile. */
#define DEM_MAX_THREADS 256 /* a step's team at most */
/* Where a thread's steps' time goes (wall seconds, CLOCK_MONOTONIC, summed over the profiled
 * steps; one 64-byte row per thread; step.c's hooks between phases): its pairs, the copies
 * of its ghosts' and export rows (a team), its particles (walls, kick, drift), the clock and
 * fields, the rebuilds (a team's with the write-back, the copies built again and their
 * waits), and the waits at the step's two barriers (after the pairs, after the particles).
 * Filled only when w->prof is set (dem_team_profile), for diagnosis; never changes a result. */
#define DEM_TEAM_PROF_MAX 8
struct dem_team_prof {
    double pairs, ghosts, parts, fields, rebuild, wait_pairs, wait_parts, steps;
};
_Static_assert(sizeof(struct dem_team_prof) == 64, "one cache line per thread");
/* Turn the profile on (a zeroed row per thread, up to DEM_TEAM_PROF_MAX) or off (NULL rows). */
enum dem_status dem_team_profile(struct dem_world *w, int on);
double dem_team_prof_clock(void); /* the profile's clock [s] (monotonic) */
int dem_team_size(const struct dem_world *w); /* threads for the next steps (>= 1) */

/* domain.c: a team's copies of the bed (domain.h) */
struct dem_domains;
void dem_domains_free(struct dem_domains *d);

/* contact.c: one force evaluation is dem_forces_prepare, then every pair block (with
 * args->scatter they add their contacts into f and t; else they write contact rows, which
 * tests/core/test_golden.c reads), then every particle block, in the order step.c gives, then
 * (on the world's own rows) dem_forces_combine. */
struct dem_kernel_args;
struct dem_block_result;
enum dem_status dem_pairlist_reindex(struct dem_world *w);
void dem_contact_index_free(struct dem_contact_index *x);
enum dem_status dem_forces_prepare(struct dem_world *w, struct dem_kernel_args *a, int kick);
void dem_forces_fields(const struct dem_world *w, struct dem_kernel_args *a);
void dem_wall_candidates(const struct dem_world *w, const double (*x0)[4], size_t n,
                         uint32_t *cand, uint32_t *cand_off, double *cand_m, int *cand_ax);
void dem_forces_fields_at(const struct dem_world *w, struct dem_kernel_args *a, const double g[3],
                          const double (*off)[3], const double (*vel)[3]);
int dem_forces_combine(struct dem_world *w, const struct dem_block_result *pres, size_t n_pres);
double dem_contacts_elastic_energy(const struct dem_world *w);

#endif
