/* SPDX-License-Identifier: MIT
 * regolith engine: a soft-sphere discrete-element engine (core/engine, library regolith_engine).
 *
 * The model is the linear spring-dashpot of Schwartz, Richardson & Michel (2012, Granular Matter
 * 14:363, "S12") as used by Matsumura et al. (2014, MNRAS, "M14"): normal spring and dashpot,
 * tangential spring with history and dashpot capped by Coulomb friction, constant-torque rolling
 * and twisting friction; walls use the same law with infinite mass and radius. Integration is a
 * kick-drift-kick leapfrog with S12's predicted velocities in the damping terms. Every equation is
 * written down, with references, at the top of the file that implements it.
 *
 * The engine knows particles, materials, walls, gravity and a world that steps them; nothing of
 * scenes, intruders, files or HDF5 (that is core/sim, dem_sim.h). It needs libm, GSL's random
 * number generators and OpenMP only.
 *
 * Units are CGS throughout: cm, g, s (forces in dyn, energies in erg, spins in rad/s).
 */
#ifndef REGOLITH_DEM_ENGINE_H
#define REGOLITH_DEM_ENGINE_H

#include <stddef.h>
#include <stdint.h>

#include "dem_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ===================================================================== status codes ===== */

#define DEM_STATUS_LIST(X)                                                              \
    X(DEM_OK, "ok")                                                                     \
    X(DEM_ERR_NOMEM, "out of memory")                                                   \
    X(DEM_ERR_INVALID, "invalid argument")                                              \
    X(DEM_ERR_STATE, "call not valid in the world's current state")                     \
    X(DEM_ERR_UNSTABLE, "simulation became unstable")                                   \
    X(DEM_ERR_IO, "input/output error")                                                 \
    X(DEM_ERR_FORMAT, "malformed or mismatched file")                                   \
    X(DEM_INTERRUPTED, "interrupted")

enum dem_status {
#define X(name, text) name,
    DEM_STATUS_LIST(X)
#undef X
};

/* A short, static description of a status code. */
const char *dem_status_str(enum dem_status status);

/* Every object's last error is a struct dem_error (dem_error.h). DEM_ERRLEN is the length of
 * an engine message where it is kept in fixed fields (a run summary's stopped_by), including
 * the terminating NUL. */
#define DEM_ERRLEN 512

/* ======================================================================= materials ===== */

#define DEM_MAX_MATERIALS 8

/* Contact parameters of one material kind. A pair of kinds uses the mean of the two kinds'
 * eps_n, eps_t, mu_s, mu_r, mu_t and the harmonic mean of their springs; a
 * particle-wall pair uses the wall material's eps and mu and the particle's springs unless the
 * wall has its own (dem_material_mix, dem_material_wall_mix). */
struct dem_material {
    double eps_n; /* normal coefficient of restitution, (0, 1]  [-] */
    double eps_t; /* tangential damping parameter, (0, 1] (S12: not a true restitution) [-] */
    double mu_s;  /* static (Coulomb) friction coefficient, >= 0 [-] */
    double mu_r;  /* rolling friction coefficient, >= 0; 0 skips the term [-] */
    double mu_t;  /* twisting friction coefficient, >= 0; 0 skips the term [-] */
    double k_n;   /* normal spring constant, > 0 [g s^-2] (walls: 0 = use the particle's) */
    double k_t;   /* tangential spring constant [g s^-2]; 0 = 2/7 k_n (PKDGRAV default) */
};

/* The material of a contact, the one mixing rule (the engine's pair tables, its stability
 * bound and the scene's dt check all use it): between particles of materials a and b, the
 * harmonic mean of their springs (k_t = 2/7 k_n where unset) and the mean of their eps_n, eps_t,
 * mu_s, mu_r, mu_t (a and b the same pointer: a's own values); k_t of the result is never 0. */
struct dem_material dem_material_mix(const struct dem_material *a, const struct dem_material *b);
/* Between a particle of material particle and a wall of material wall: the wall's eps and mu,
 * the wall's springs (k_t = 2/7 k_n where unset), or the particle's when the wall's k_n is 0. */
struct dem_material dem_material_wall_mix(const struct dem_material *particle,
                                          const struct dem_material *wall);

/* k_n and dt by M14's rule (S12 eqs. 4-5, PKDGRAV demparams): put the kinetic energy of a
 * particle of mass m at speed v_max into a spring compressed to overlap_frac * radius,
 * k_n = m (v_max / (overlap_frac r))^2, and dt = pi sqrt((m/2)/k_n) / steps_per_contact.
 * M14: r = 0.5 cm, rho = 2.7, v_max = 200 cm/s, 1 %, 30 steps -> 2.261947e9 g s^-2, 1.851201e-6 s.
 * Returns DEM_ERR_INVALID for non-positive inputs. */
enum dem_status dem_stiffness_rule(double radius, double density, double v_max,
                                   double overlap_frac, double steps_per_contact,
                                   double *k_n, double *dt);

/* The largest stable leapfrog dt for a damped linear spring k [g s^-2] (use max(k_n, 7/2 k_t))
 * on reduced mass mu [g] with restitution eps: 2 (sqrt(1 + xi^2) - xi) / sqrt(k/mu), where
 * xi = -ln eps / sqrt(pi^2 + ln^2 eps) is the damping ratio. */
double dem_stability_bound(double k_n, double k_t, double reduced_mass, double eps);

/* The damping coefficient C = -2 ln(eps) sqrt(k mu / (pi^2 + ln^2 eps)) (S12 eq. 15) for a
 * spring k [g s^-2] and reduced mass mu [g]; eps in (0, 1]. */
double dem_damping_coefficient(double eps, double k, double reduced_mass);

/* ============================================================================ walls ===== */

enum dem_wall_kind {
    DEM_WALL_PLANE,    /* infinite plane; particles on the side `normal` points to */
    DEM_WALL_CYLINDER, /* inner surface of an infinite cylinder along `normal` */
    DEM_WALL_BOWL,     /* inner surface of a sphere up to the rim plane (Q - point).normal = cap,
                          continued above it by a cylinder of the rim's radius
                          sqrt(radius^2 - cap^2) (cap >= radius: a closed sphere) */
};

enum dem_motion_kind {
    DEM_MOTION_STATIC,
    DEM_MOTION_SINE, /* offset = A(t) sin(omega t + phase) along `direction` */
};

struct dem_motion {
    enum dem_motion_kind kind;
    double amplitude;    /* A [cm] */
    double omega;        /* angular frequency [rad/s] */
    double phase;        /* [rad] */
    double direction[3]; /* unit vector; {0,0,1} for vertical shaking */
    double ramp_cycles;  /* A grows linearly from 0 to `amplitude` over this many cycles; 0 = none */
};

struct dem_wall {
    enum dem_wall_kind kind;
    double point[3];  /* plane: a point on it; cylinder: a point on the axis; bowl: centre [cm] */
    double normal[3]; /* plane: unit normal into the domain; cylinder: axis; bowl: cap axis (up) */
    double radius;    /* cylinder and bowl radius [cm] */
    double cap;       /* bowl: rim height above the centre along normal, > -radius [cm] */
    int material;     /* index into dem_config.materials */
    struct dem_motion motion;
};

/* Position offset [cm] and velocity [cm/s] of a motion law at time t [s]. */
void dem_motion_eval(const struct dem_motion *m, double t, double offset[3], double velocity[3]);

/* ========================================================================== gravity ===== */

#define DEM_GRAVITY_MAX_SEGMENTS 32

enum dem_gravity_kind {
    DEM_GRAVITY_CONSTANT,      /* g = vector */
    DEM_GRAVITY_SCHEDULE,      /* piecewise constant segments joined by smooth ramps */
    DEM_GRAVITY_JOLT_VERTICAL, /* M14 3.5 (a): flip to +z for a random on-time, then a break */
    DEM_GRAVITY_JOLT_RANDOM,   /* M14 3.5 (b): random vector in [-2g, 2g]^3, there and back */
};

struct dem_gravity_segment {
    double t_start; /* the segment starts at this time [s] */
    double ramp;    /* smooth (cubic smoothstep) transition from the previous vector [s] */
    double g[3];    /* acceleration [cm s^-2] */
};

struct dem_gravity {
    enum dem_gravity_kind kind;
    double g[3]; /* constant: the vector; jolts: the resting vector (e.g. {0,0,-g}) [cm s^-2] */
    size_t n_segments;
    struct dem_gravity_segment segments[DEM_GRAVITY_MAX_SEGMENTS]; /* schedule, by t_start */
    double on_min, on_max;       /* jolt duration range [s] (M14: 0.1 - 0.3) */
    double break_min, break_max; /* break between jolts [s] (M14 (a) 0.3 - 0.4, (b) 0.3 - 0.4) */
    double ramp;                 /* vertical jolts: smooth flip time [s]; 0 = instantaneous */
    uint64_t seed;               /* jolt random sequence */
};

/* ===================================================================== configuration ===== */

#define DEM_MAX_WALLS 16

struct dem_config {
    double dt;            /* timestep [s] */
    double skin;          /* neighbour-list skin [cm]; the list is rebuilt once particles moved
                             more than skin/2 relative to their common motion (a bed in flight
                             needs no rebuild); 0 = 0.1 x the smallest radius */
    double overlap_fatal; /* overlap / smaller radius that stops the run; 0 = 0.5 (PKDGRAV) */
    size_t n_materials;
    struct dem_material materials[DEM_MAX_MATERIALS];
    size_t n_walls;
    struct dem_wall walls[DEM_MAX_WALLS];
    struct dem_gravity gravity;
    int n_threads; /* OpenMP threads; 0 = one, or, if OMP_NUM_THREADS is set, that many when
                      the world is big enough (>= 4 blocks of 128 particles per thread). Each
                      thread steps a slab of the bed. The results are the same bits on any
                      count. Use threads only on cores that are otherwise idle: a step is
                      ~30-50 us and waits for every thread at a barrier (two under jolts) */
};

/* Fill a config with defaults: no walls, zero gravity, skin and fatal overlap automatic,
 * one material with eps_n = eps_t = 0.5, mu_s = 0.7, mu_r = 0.1 (M14), k_n = 0 (must be set). */
void dem_config_init(struct dem_config *cfg);

/* ======================================================================== particles ===== */

struct dem_particle {
    double x[3];   /* position [cm] */
    double v[3];   /* velocity [cm/s] */
    double w[3];   /* spin [rad/s] */
    double radius; /* [cm] */
    double mass;   /* [g]; the moment of inertia is that of a solid sphere, 0.4 m r^2 */
    int material;  /* index into dem_config.materials */
    uint32_t tags; /* the caller's bits, kept and never read by the engine (sim: DEM_TAG_*) */
    int32_t layer; /* initial layer (0 = bottom), -1 = none */
};

/* Read-only view of the particles, valid until the next call that changes the world.
 * Rows are 4 doubles: x = {x, y, z, radius}, v = {vx, vy, vz, 0}, w = {wx, wy, wz, 0}.
 * v and w are at the same time as x (full step). */
struct dem_particles_view {
    size_t n;
    const double (*x)[4];
    const double (*v)[4];
    const double (*w)[4];
    const double *mass;
    const uint64_t *id;
    const uint32_t *tags;
    const int32_t *layer;
    const int32_t *material;
};

/* ============================================================================ world ===== */

struct dem_world;

/* Allocate an empty world for up to `capacity` particles. Returns NULL when out of memory. */
struct dem_world *dem_world_create(size_t capacity);

/* Release a world and everything it owns. dem_world_free(NULL) is a no-op. */
void dem_world_free(struct dem_world *w);

/* The last error's detail, e.g. "walls[2]: radius must be > 0, got -1". Never NULL. */
const char *dem_world_error(const struct dem_world *w);

/* Validate and copy a configuration. Must precede dem_world_start(). */
enum dem_status dem_world_configure(struct dem_world *w, const struct dem_config *cfg);

/* Append one particle (before dem_world_start). Its id is the number of particles before it. */
enum dem_status dem_world_add_particle(struct dem_world *w, const struct dem_particle *p);

/* Check stability (dt against the stiffest, lightest pair), build the neighbour list and
 * evaluate the forces at t = time. Returns DEM_ERR_INVALID, naming both numbers, when dt is
 * above the stability bound. After this, only stepping and observing are allowed. */
enum dem_status dem_world_start(struct dem_world *w, double time);

/* Advance one step of dt. DEM_ERR_UNSTABLE (naming the particle, step and overlap) when a
 * position or velocity is not finite or an overlap exceeds the fatal limit. */
enum dem_status dem_world_step(struct dem_world *w);

/* Advance n steps, stopping at the first error. */
enum dem_status dem_world_advance(struct dem_world *w, uint64_t n_steps);

/* Set the world's clock to `time` [s] (e.g. 0 when shaking starts from a poured bed): wall
 * motions and the gravity law are evaluated from the new time on, jolts restart with a break. */
enum dem_status dem_world_reset_time(struct dem_world *w, double time);

/* Replace the gravity law from now on (e.g. to switch from pouring to a jolt protocol). */
enum dem_status dem_world_set_gravity(struct dem_world *w, const struct dem_gravity *g);

/* Replace wall i's motion law from now on (e.g. start shaking a poured bed at t0). */
enum dem_status dem_world_set_wall_motion(struct dem_world *w, size_t i,
                                          const struct dem_motion *m);

struct dem_particles_view dem_world_particles(const struct dem_world *w);
double dem_world_time(const struct dem_world *w);       /* [s] */
uint64_t dem_world_step_count(const struct dem_world *w); /* steps taken */
double dem_world_dt(const struct dem_world *w);         /* [s] */
const struct dem_config *dem_world_config(const struct dem_world *w);

/* Gravity [cm s^-2] and wall i's offset [cm] and velocity [cm/s] at the world's time. */
void dem_world_gravity(const struct dem_world *w, double g[3]);
void dem_world_wall_state(const struct dem_world *w, size_t i, double offset[3], double vel[3]);

/* The instruction set the contact kernels use: "portable" (SSE2), "avx2" or "avx512", chosen
 * at run time from the CPU (environment variable REGOLITH_ISA=portable|avx2|avx512 forces
 * one). Every choice gives the same bits. */
const char *dem_world_isa(const struct dem_world *w);

/* ====================================================================== diagnostics ===== */

struct dem_diagnostics {
    double kinetic_energy;    /* translational + rotational [erg] */
    double elastic_energy;    /* in the contact springs at the last force evaluation [erg] */
    double momentum[3];       /* total linear momentum [g cm/s] */
    double max_overlap_ratio; /* largest overlap / smaller radius at the last force evaluation */
    size_t n_contacts;        /* particle-particle contacts touching at the last evaluation */
    size_t n_wall_contacts;   /* particle-wall contacts touching at the last evaluation */
    size_t n_pairs;           /* neighbour-list pairs */
    uint64_t n_rebuilds;      /* neighbour-list rebuilds so far */
    double wall_force[DEM_MAX_WALLS][3]; /* total force the particles exert on each wall [dyn] */
};

void dem_world_diagnostics(const struct dem_world *w, struct dem_diagnostics *d);

/* ==================================================================== neighbour list ===== */

/* Pairs (i < j, sorted by i then j) whose surfaces are closer than `skin`:
 * |x_i - x_j| < r_i + r_j + skin. The cell-grid search and the O(N^2) test oracle. The caller
 * frees *pairs with free(). Rows are {x, y, z, radius}. */
enum dem_status dem_neighbor_pairs(size_t n, const double (*x)[4], double skin,
                                   uint32_t (**pairs)[2], size_t *n_pairs);
enum dem_status dem_neighbor_pairs_brute(size_t n, const double (*x)[4], double skin,
                                         uint32_t (**pairs)[2], size_t *n_pairs);
/* ============================================================================ build ===== */

/* Computes a*b + c through volatile operands. With -ffp-contract=off the product is rounded
 * before the sum, so for a = 1 + 2^-30, b = 1 - 2^-30, c = -1 the result is exactly 0; a fused
 * multiply-add would give -2^-60. tests/core/test_build.c uses this to prove the build flag. */
double dem_build_fp_contract_probe(double a, double b, double c);

#ifdef __cplusplus
}
#endif

#endif
