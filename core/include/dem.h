/* SPDX-License-Identifier: MIT
 * regolith core: a soft-sphere discrete-element engine.
 *
 * The model is the linear spring-dashpot of Schwartz, Richardson & Michel (2012, Granular Matter
 * 14:363, "S12") as used by Matsumura et al. (2014, MNRAS, "M14"): normal spring and dashpot,
 * tangential spring with history and dashpot capped by Coulomb friction, constant-torque rolling
 * and twisting friction; walls use the same law with infinite mass and radius. Integration is a
 * kick-drift-kick leapfrog with S12's predicted velocities in the damping terms. Every equation is
 * written down, with references, at the top of the file that implements it.
 *
 * Units are CGS throughout: cm, g, s (forces in dyn, energies in erg, spins in rad/s).
 */
#ifndef REGOLITH_DEM_H
#define REGOLITH_DEM_H

#include <stddef.h>
#include <stdint.h>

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

/* The git revision this program was built from (`git describe --always --dirty`, "unknown"
 * outside a git checkout), as recorded in every run file's /provenance and sweep table. */
const char *dem_git_revision(void);

/* Length of every object's last-error buffer, including the terminating NUL. */
#define DEM_ERRLEN 512

/* ======================================================================= materials ===== */

#define DEM_MAX_MATERIALS 8

/* Contact parameters of one material kind. A pair of kinds uses the mean of the two kinds'
 * eps_n, eps_t, mu_s, mu_r, mu_t and the harmonic mean of their springs; a
 * particle-wall pair uses the wall material's eps and mu and the particle's springs. */
struct dem_material {
    double eps_n; /* normal coefficient of restitution, (0, 1]  [-] */
    double eps_t; /* tangential damping parameter, (0, 1] (S12: not a true restitution) [-] */
    double mu_s;  /* static (Coulomb) friction coefficient, >= 0 [-] */
    double mu_r;  /* rolling friction coefficient, >= 0; 0 skips the term [-] */
    double mu_t;  /* twisting friction coefficient, >= 0; 0 skips the term [-] */
    double k_n;   /* normal spring constant, > 0 [g s^-2] (walls: 0 = use the particle's) */
    double k_t;   /* tangential spring constant [g s^-2]; 0 = 2/7 k_n (PKDGRAV default) */
};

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
                      the world is big enough (>= 4 blocks of 256 pairs and of 128 particles
                      per thread). The results are the same bits on any count. Use threads
                      only on cores that are otherwise idle: a step is ~50 us and waits for
                      every thread at 4 barriers */
};

/* Fill a config with defaults: no walls, zero gravity, skin and fatal overlap automatic,
 * one material with eps_n = eps_t = 0.5, mu_s = 0.7, mu_r = 0.1 (M14), k_n = 0 (must be set). */
void dem_config_init(struct dem_config *cfg);

/* ======================================================================== particles ===== */

enum dem_tag {
    DEM_TAG_INTRUDER = 1u << 0,
};

struct dem_particle {
    double x[3];   /* position [cm] */
    double v[3];   /* velocity [cm/s] */
    double w[3];   /* spin [rad/s] */
    double radius; /* [cm] */
    double mass;   /* [g]; the moment of inertia is that of a solid sphere, 0.4 m r^2 */
    int material;  /* index into dem_config.materials */
    uint32_t tags; /* DEM_TAG_* bits */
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

/* ============================================================================ scene ===== */

/* A scene is one experiment as plain data (it owns nothing; copying is safe), CGS units, every
 * default made explicit by dem_scene_defaults(). It is read from an INI file by
 * dem_scene_load(); one descriptor table per section drives parsing, validation, the key
 * listing (dem_scene_keys) and the parameters written into every output (dem_scene_each). */

#define DEM_NAME_LEN 64
#define DEM_TEXT_LEN 1024

/* The surfacing test ([stop] surface_rule). MEDIAN: z_l > 2 median z_s (M14 sec. 3.1, D5; for
 * a flat floor and a level bed, 2 median z_s is the bed's depth). LOCAL: z_l > h_loc, the local
 * free-surface height above the intruder (for a curved floor, where 2 median z_s is not the
 * surface): among the small spheres whose centres lie within a horizontal distance r_l + d_s of
 * the intruder's centre, the third-highest top z_i + r_i (fewer than three: the lowest of
 * them; none: 0), heights above the floor (run.c, local_surface). */
enum dem_surface_rule {
    DEM_SURFACE_MEDIAN,
    DEM_SURFACE_LOCAL,
};

enum dem_container_kind {
    DEM_CONTAINER_CYLINDER, /* infinitely tall cylinder of `radius` with a floor */
    DEM_CONTAINER_BOX,      /* rectangular box size_x x size_y, infinitely tall, with a floor */
    DEM_CONTAINER_BOWL,     /* spherical bowl of bowl_radius, open above bowl_cap */
    DEM_CONTAINER_FLOOR,    /* a floor alone */
};

enum dem_scene_gravity_kind {
    DEM_SCENE_GRAVITY_VECTOR,        /* g = vector */
    DEM_SCENE_GRAVITY_BODY,          /* |g| = a named body's surface gravity, downwards */
    DEM_SCENE_GRAVITY_SCHEDULE,      /* segments "t ramp gx gy gz; ..." */
    DEM_SCENE_GRAVITY_JOLT_VERTICAL, /* M14 sec. 3.5 (a) */
    DEM_SCENE_GRAVITY_JOLT_RANDOM,   /* M14 sec. 3.5 (b) */
};

struct dem_scene {
    char name[DEM_NAME_LEN];      /* [scene] name */
    uint64_t seed;                /* [scene] seed of the pour and the jolts */
    struct {
        enum dem_container_kind kind;
        double radius;            /* cylinder radius [cm] (M14: 5) */
        double size_x, size_y;    /* box floor [cm] */
        double bowl_radius;       /* [cm] */
        double bowl_cap;          /* bowl rim height above its centre [cm] */
    } container;
    struct dem_material material;      /* [material] particles (k_n, k_t from [numerics]) */
    struct dem_material wall_material; /* [wall_material] */
    struct {
        uint64_t count;           /* small particles */
        double diameter;          /* mean diameter [cm] */
        double diameter_sigma;    /* Gaussian spread of the diameter [cm]; 0 = fixed */
        double density;           /* [g cm^-3] */
    } particles;
    struct {
        uint64_t count;           /* 0 or 1 */
        double diameter;          /* [cm] */
        double density;           /* [g cm^-3] */
    } intruder;
    struct {
        double z_min, z_max;      /* drop heights above the floor [cm] (M14: 10-130) */
        double rest_speed;        /* rms speed that counts as rest [cm/s]; 0 = auto */
        double max_time;          /* give up pouring after this [s]; 0 = auto */
        uint64_t n_layers;        /* initial layers for the mixing tags (M14: 11) */
    } pour;
    struct {
        double amplitude;         /* A [cm]; 0 = from amplitude_ratio */
        double omega;             /* [rad/s]; 0 = from omega_ratio */
        double amplitude_ratio;   /* A~ = A / d_s */
        double omega_ratio;       /* w~ = omega / sqrt(a_g / d_s) */
        double phase;             /* [rad] */
        double ramp_cycles;       /* amplitude ramps linearly over this many cycles */
    } shaking;
    struct {
        enum dem_scene_gravity_kind kind;
        double vector[3];         /* [cm s^-2] */
        char body[DEM_NAME_LEN];  /* a body of data/bodies.csv, resolved by the caller */
        double magnitude;         /* |g| for body and jolts [cm s^-2] */
        char schedule[DEM_TEXT_LEN];
        double on_min, on_max, break_min, break_max, ramp; /* jolts [s] */
    } gravity;
    struct {
        double k_n;               /* [g s^-2]; 0 = auto from v_max and overlap */
        double k_t;               /* [g s^-2]; 0 = 2/7 k_n */
        double dt;                /* [s]; 0 = auto from steps_per_contact */
        double v_max;             /* [cm/s] (M14: 200) */
        double overlap;           /* allowed overlap / small radius (M14: 0.01) */
        double steps_per_contact; /* (M14: 30) */
        double skin;              /* [cm]; 0 = 0.1 small radius */
        uint64_t threads;         /* 0 = all cores */
    } numerics;
    struct {
        uint64_t observe_every;    /* steps between observations; 0 = 100 per cycle */
        double snapshot_every;     /* cycles between snapshots; 0 = none */
        double checkpoint_minutes; /* wall-clock minutes between checkpoints; 0 = none */
    } output;
    struct {
        double cycles;            /* shaking cycles (M14: 150) */
        int on_surface;           /* stop once the intruder has surfaced */
        uint64_t persist;         /* surfacing must hold this many cycles in a row */
        double test_phase;        /* container phase of the once-per-cycle surfacing test [rad] */
        enum dem_surface_rule surface_rule; /* what "surfaced" means (DEM_SURFACE_MEDIAN) */
    } stop;
};

/* Fill a scene with the M14 default experiment (1800 x 1 cm + one 3 cm intruder, 10 cm
 * cylinder, eps 0.5, mu_s 0.7, mu_r 0.1, A = 1 cm, w~ = 3, 150 cycles, Earth gravity). */
void dem_scene_defaults(struct dem_scene *s);

/* Read an INI scene file over the defaults and validate it. Every problem is reported, one per
 * line, as "FILE:LINE: [section] key: message" in err (size errlen); returns DEM_ERR_INVALID
 * (or DEM_ERR_IO for an unreadable file). */
enum dem_status dem_scene_load(struct dem_scene *s, const char *path, char *err, size_t errlen);

/* The same from a string (name is used in messages). */
enum dem_status dem_scene_load_string(struct dem_scene *s, const char *text, const char *name,
                                      char *err, size_t errlen);

/* The same from n bytes in memory (what dem_scene_load reads from a file): NUL bytes and an HDF5
 * file's signature are refused. */
enum dem_status dem_scene_load_buffer(struct dem_scene *s, const char *data, size_t n,
                                      const char *name, char *err, size_t errlen);

/* inih's line buffer, INI_MAX_LINE of the library in use: a line of more than this - 2
 * characters (plus its newline) is an error (a longer comment is skipped whole), and every
 * "key = value" line dem_scene_format writes must fit. */
int dem_scene_max_line(void);

/* Cross-key validation of a filled scene (also done by dem_scene_load). */
enum dem_status dem_scene_validate(const struct dem_scene *s, const char *name, char *err,
                                   size_t errlen);

/* One key of a scene: its section, name, type, unit, default, range and doc, and its current
 * value formatted as INI text. */
struct dem_scene_key {
    const char *section, *key, *type, *unit, *range, *doc;
    char default_value[64];
    char value[DEM_TEXT_LEN];
    int defines_bed; /* a poured bed depends on it (container, particles, intruder, pour, springs) */
};

/* Call fn for every key in file order (sections as in the tables). Stops when fn returns
 * non-zero and returns that value. */
int dem_scene_each(const struct dem_scene *s, int (*fn)(void *ctx, const struct dem_scene_key *k),
                   void *ctx);

/* Write the scene as an INI file text into buf (size len, NUL-terminated); returns the length
 * needed. Loading it gives back the same scene. */
size_t dem_scene_format(const struct dem_scene *s, char *buf, size_t len);

/* The timestep check for a gravity magnitude the caller resolved (a named body): DEM_ERR_INVALID
 * with "NAME: [numerics] dt: ..." when dt is above the stability bound. */
enum dem_status dem_scene_check_numerics(const struct dem_scene *s, double a_g, const char *name,
                                         char *err, size_t errlen);

/* Derived quantities of a scene, given the gravity magnitude a_g [cm s^-2] the caller resolved
 * (vector, body or jolt magnitude). */
/* Bounds on what a scene may ask of the engine, checked by dem_scene_load and validate: steps
 * in one shaking cycle, steps of the pour, of the run or between snapshots, and cells of the
 * pour's placement grid. */
#define DEM_SCENE_MAX_STEPS_PER_CYCLE 1e9
#define DEM_SCENE_MAX_STEPS 1e13
#define DEM_POUR_MAX_CELLS (1 << 26)
/* The largest coordinate a bed may hold [cm] (10^4 km: anything beyond is a corrupt file). */
#define DEM_MAX_COORD 1e9

struct dem_scene_derived {
    double a_g;               /* [cm s^-2] */
    double amplitude, omega;  /* A [cm], omega [rad/s] */
    double k_n, k_t, dt;      /* [g s^-2], [s] */
    double period;            /* 2 pi / omega [s] */
    uint64_t observe_every;   /* steps */
};
enum dem_status dem_scene_derive(const struct dem_scene *s, double a_g,
                                 struct dem_scene_derived *d, char *err, size_t errlen);

/* The gravity magnitude of a scene that does not name a body (vector length, or magnitude for
 * jolts); NAN for a body, which the caller must resolve. */
double dem_scene_gravity_magnitude(const struct dem_scene *s);

/* Build the engine configuration (materials, walls, gravity) of a scene. */
enum dem_status dem_scene_config(const struct dem_scene *s, const struct dem_scene_derived *d,
                                 struct dem_config *cfg, char *err, size_t errlen);

/* ============================================================================ runs ===== */

/* Progress of a pour or a shaking run, handed to a callback every few hundred steps. */
struct dem_progress {
    const char *phase;      /* "pour" or "shake" */
    double time;            /* simulated time since the phase began [s] */
    double fraction;        /* of the planned length, 0..1 (pour: of max_time) */
    double cycle;           /* shaking cycles done */
    double rate;            /* particle-steps per wall-clock second */
    double eta;             /* wall-clock seconds left at the current rate (shake) */
    double intruder_z;      /* intruder height above the floor [cm] */
    double v_rms;           /* rms particle speed [cm/s] */
    double rise_cycle;      /* NAN until the intruder has surfaced */
    uint64_t step;          /* steps since the phase began */
};

/* Return non-zero to stop the run (it then checkpoints, if it can, and returns
 * DEM_INTERRUPTED). */
typedef int (*dem_progress_fn)(void *ctx, const struct dem_progress *p);

/* Pour a bed: the intruder on the floor at the centre, the small particles placed without
 * overlap at random between [pour] z_min and z_max (seeded), falling under gravity until the
 * rms speed is below rest_speed. a_g is the gravity magnitude [cm s^-2] (the caller resolves a
 * named body). The bed is then cut into [pour] layers initial layers. On success *out is a
 * started world at rest; free it with dem_world_free(). */
enum dem_status dem_pour(const struct dem_scene *s, double a_g, uint64_t seed,
                         dem_progress_fn fn, void *ctx, struct dem_world **out, char *err,
                         size_t errlen);

/* Bed depth measures of a world: 2 x the median height of the small particles above the
 * floor (M14's depth) and the height of the highest small-particle top [cm]. */
void dem_bed_depth(const struct dem_world *w, double *depth, double *surface);

/* Bed files (HDF5): the full state of a poured bed, with the scene that made it, its seed and
 * the gravity magnitude. dem_bed_read checks that the bed matches the scene (particles,
 * intruder, container, materials, numerics) and names the first key that differs. */
enum dem_status dem_bed_write(const char *path, const struct dem_world *w,
                              const struct dem_scene *s, double a_g, uint64_t seed, char *err,
                              size_t errlen);
enum dem_status dem_bed_read(const char *path, const struct dem_scene *s, double a_g,
                             struct dem_world **out, char *err, size_t errlen);

/* dem_bed_read from a file image in memory (HDF5's core driver; name is used in messages). */
enum dem_status dem_bed_read_image(const void *image, size_t len, const char *name,
                                   const struct dem_scene *s, double a_g, struct dem_world **out,
                                   char *err, size_t errlen);

/* The checks dem_bed_read makes of a loaded state: a finite clock >= 0; finite positions within
 * DEM_MAX_COORD, velocities, spins, masses and radii; layer tags in [-1, n_layers); no id used
 * twice. DEM_ERR_FORMAT with "state: ..." in err otherwise. */
enum dem_status dem_bed_check_state(const struct dem_world *w, uint64_t n_layers, char *err,
                                    size_t errlen);

/* Write the bed `in` (poured for scene s_in in gravity a_g_in) as a bed `out` for scene s_out in
 * gravity a_g_out: the same configuration with the time unit stretched by 1/r,
 * r = sqrt(a_g_out / a_g_in). Positions and contact-spring stretches are kept; velocities and
 * spins are multiplied by r, forces, torques, gravity and stored energy by r^2, times divided by
 * r. If s_out's k_n and k_t are r^2 times and its dt 1/r times those of s_in (M14's scaling at
 * fixed A~, w~), shaking `out` repeats a run of `in` in the new units up to round-off. With other
 * springs it is the same configuration, not a rest state of them: the overlaps still carry the
 * loads of a_g_in. s_out must otherwise describe the same bed (dem_bed_read checks `out`). */
enum dem_status dem_bed_rescale(const char *in, const struct dem_scene *s_in, double a_g_in,
                                const char *out, const struct dem_scene *s_out,
                                double a_g_out, char *err, size_t errlen);

/* One row of a run's time series (heights relative to the moving floor). */
struct dem_observation {
    uint64_t step;            /* steps since shaking began */
    double time;              /* [s] since shaking began */
    double cycle;             /* omega t / 2 pi */
    double phase;             /* container phase omega t + phase, in [0, 2 pi) [rad] */
    double container_z;       /* floor offset [cm] */
    double container_vz;      /* floor velocity [cm/s] */
    double intruder_z;        /* [cm]; NAN without an intruder */
    double median_small_z;    /* [cm] */
    double surfaced;          /* 1 when the scene's surfacing test holds (z_l > 2 median z_s,
                                 or z_l > local_surface_z), else 0 */
    double kinetic_energy;    /* [erg] */
    double max_overlap_ratio; /* overlap / smaller radius */
    double top_layer_z;       /* median height of the initial top layer [cm] */
    double bottom_layer_z;    /* median height of the initial bottom layer [cm] */
    double local_surface_z;   /* [cm] h_loc (enum dem_surface_rule); NAN unless the rule is LOCAL */
};

#define DEM_N_TEST_PHASES 4

struct dem_run_options {
    const char *output;         /* the run file (H5MD); written at the end, atomically */
    const char *checkpoint;     /* checkpoint path; NULL = "<output>.ckpt" */
    double checkpoint_minutes;  /* < 0 = the scene's value */
    uint64_t checkpoint_steps;  /* also checkpoint every this many steps; 0 = off */
    double cycles;              /* > 0 overrides [stop] cycles */
    uint64_t steps;             /* > 0: stop after this many steps instead */
    int threads;                /* > 0 overrides [numerics] threads */
    dem_progress_fn progress;
    void *ctx;
    uint64_t progress_every;    /* steps between progress calls; 0 = 2000 */
    const char *bed_file;       /* if set, recorded in the run file's /bed group (file): the bed
                                   the run started from */
    const char *bed_material;   /* /bed material: the [material] keys that bed was poured with */
};

struct dem_run_summary {
    double rise_cycle;                            /* at [stop] test_phase; NAN = not surfaced */
    double rise_cycle_phase[DEM_N_TEST_PHASES];   /* at test_phase + k pi/2 */
    double test_phase[DEM_N_TEST_PHASES];         /* [rad] */
    double bed_depth, bed_surface;                /* at shake start [cm] */
    double wall_seconds;                          /* shaking, over all sessions [s] */
    double particle_steps_per_second;
    uint64_t steps;
    double cycles;
    char stopped_by[32];                          /* "cycles", "steps", "surfaced" */
};

struct dem_run;

/* Create a shaking run from a poured bed (the run takes ownership of `bed`, a started world)
 * or resume one from its checkpoint (then s and bed are NULL). */
enum dem_status dem_run_create(struct dem_run **out, const struct dem_scene *s, double a_g,
                               struct dem_world *bed, const struct dem_run_options *o,
                               char *err, size_t errlen);
enum dem_status dem_run_resume(struct dem_run **out, const char *checkpoint,
                               const struct dem_run_options *o, char *err, size_t errlen);

/* Shake until a stop rule holds, then write the run file. DEM_INTERRUPTED when the progress
 * callback asked to stop (a checkpoint has been written); DEM_ERR_UNSTABLE and others with the
 * detail in err. */
enum dem_status dem_run_execute(struct dem_run *r, char *err, size_t errlen);

/* Write a checkpoint now (atomically: temporary file, flush, rename; the previous one is kept
 * as "<checkpoint>.prev"). */
enum dem_status dem_run_checkpoint(struct dem_run *r, char *err, size_t errlen);

void dem_run_get_summary(const struct dem_run *r, struct dem_run_summary *out);
const struct dem_world *dem_run_world(const struct dem_run *r);
const char *dem_run_checkpoint_path(const struct dem_run *r);
const char *dem_run_output_path(const struct dem_run *r);
void dem_run_free(struct dem_run *r);

/* Read the summary, the scene text (caller frees *scene_text; may be NULL) and sizes of a run
 * file written by dem_run_execute. */
struct dem_run_file_info {
    struct dem_run_summary summary;
    char program_version[32];
    uint64_t seed;
    uint64_t n_particles, n_snapshots, n_observations;
    double a_g;
};
enum dem_status dem_run_file_read(const char *path, struct dem_run_file_info *info,
                                  char **scene_text, char *err, size_t errlen);

/* Who made the files this process writes, recorded in run files (/h5md/author, /provenance),
 * checkpoints and beds: author NULL or "" = the login name ($USER, else the password entry);
 * command_line is the program's own command line as one string (may be NULL). The start time
 * is taken at the call. Process-wide; call it once before pouring or running. */
void dem_provenance_set(const char *author, const char *command_line);

/* ============================================================================ build ===== */

/* Computes a*b + c through volatile operands. With -ffp-contract=off the product is rounded
 * before the sum, so for a = 1 + 2^-30, b = 1 - 2^-30, c = -1 the result is exactly 0; a fused
 * multiply-add would give -2^-60. tests/core/test_build.c uses this to prove the build flag. */
double dem_build_fp_contract_probe(double a, double b, double c);

#ifdef __cplusplus
}
#endif

#endif
