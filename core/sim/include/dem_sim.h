/* SPDX-License-Identifier: MIT
 * regolith sim: the Brazil-nut experiment on the engine (core/sim, library regolith_sim).
 *
 * A scene (an INI file read with inih) describes one experiment of M14; from it the sim pours
 * a bed, shakes it, watches the intruder rise and writes beds, checkpoints and the run file
 * (HDF5, H5MD 1.1). The engine it drives is dem_engine.h.
 *
 * Units are CGS throughout: cm, g, s.
 */
#ifndef REGOLITH_DEM_SIM_H
#define REGOLITH_DEM_SIM_H

#include <limits.h>
#include <stddef.h>
#include <stdint.h>

#include "dem_engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The particle tag bits the experiment sets (struct dem_particle.tags). */
enum dem_tag {
    DEM_TAG_INTRUDER = 1u << 0,
};

/* The git revision this program was built from (`git describe --always --dirty`, "unknown"
 * outside a git checkout), as recorded in every run file's /provenance and sweep table. */
const char *dem_git_revision(void);

/* ============================================================================ scene ===== */

/* A scene is one experiment as plain data (it owns nothing; copying is safe), CGS units, every
 * default made explicit by dem_scene_defaults(). It is read from an INI file by
 * dem_scene_load(); one descriptor table per section drives parsing, validation, the key
 * listing (dem_scene_keys) and the parameters written into every output (dem_scene_each). */

#define DEM_NAME_LEN 64
#define DEM_TEXT_LEN 1024

/* Room for a file path with its NUL (PATH_MAX), and for one with the sim's suffixes appended
 * (".tmp", ".ckpt.prev", ".snapshots", ".xdmf"). A path that does not fit is refused
 * ("path too long"), never cut into another file's name. */
#define DEM_PATH_LEN PATH_MAX
#define DEM_PATH_EXT_LEN (DEM_PATH_LEN + 64)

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

/* Errors: a function that fails returns its status with the detail in a struct dem_error
 * (dem_error.h): an object's own (dem_run_error, dem_runfile_error, dem_world_error) or, where
 * there is no object, the caller's `err`, the last argument (NULL: status only). */

/* Read an INI scene file over the defaults and validate it. Every problem is reported, one per
 * line, as "FILE:LINE: [section] key: message" in err (the scene loader's load context collects
 * them all); returns DEM_ERR_INVALID (or DEM_ERR_IO for an unreadable file). */
enum dem_status dem_scene_load(struct dem_scene *s, const char *path, struct dem_error *err);

/* The same from a string (name is used in messages). */
enum dem_status dem_scene_load_string(struct dem_scene *s, const char *text, const char *name,
                                      struct dem_error *err);

/* The same from n bytes in memory (what dem_scene_load reads from a file): NUL bytes and an HDF5
 * file's signature are refused. */
enum dem_status dem_scene_load_buffer(struct dem_scene *s, const char *data, size_t n,
                                      const char *name, struct dem_error *err);

/* inih's line buffer, INI_MAX_LINE of the library in use: a line of more than this - 2
 * characters (plus its newline) is an error (a longer comment is skipped whole), and every
 * "key = value" line dem_scene_format writes must fit. */
int dem_scene_max_line(void);

/* Cross-key validation of a filled scene (also done by dem_scene_load). */
enum dem_status dem_scene_validate(const struct dem_scene *s, const char *name,
                                   struct dem_error *err);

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
                                         struct dem_error *err);

/* Bounds on what a scene may ask of the engine, checked by dem_scene_load and validate: steps
 * in one shaking cycle, steps of the pour, of the run or between snapshots, and cells of the
 * pour's placement grid. */
#define DEM_SCENE_MAX_STEPS_PER_CYCLE 1e9
#define DEM_SCENE_MAX_STEPS 1e13
#define DEM_POUR_MAX_CELLS (1 << 26)
/* The largest coordinate a bed may hold [cm] (10^4 km: anything beyond is a corrupt file). */
#define DEM_MAX_COORD 1e9

/* Derived quantities of a scene, with the gravity magnitude the caller resolved (vector, body
 * or jolt magnitude): a_g enters here, through dem_scene_derive, and everything after (pour,
 * beds, runs) reads it from the derived scene. */
struct dem_scene_derived {
    double a_g;               /* surface gravity magnitude [cm s^-2] */
    double amplitude, omega;  /* A [cm], omega [rad/s] */
    double k_n, k_t, dt;      /* [g s^-2], [s] */
    double period;            /* 2 pi / omega [s] */
    uint64_t observe_every;   /* steps */
};
enum dem_status dem_scene_derive(const struct dem_scene *s, double a_g, struct dem_scene_derived *d,
                                 struct dem_error *err);

/* The gravity magnitude of a scene that does not name a body (vector length, or magnitude for
 * jolts); NAN for a body, which the caller must resolve. */
double dem_scene_gravity_magnitude(const struct dem_scene *s);

/* Build the engine configuration (materials, walls, gravity) of a scene. */
enum dem_status dem_scene_config(const struct dem_scene *s, const struct dem_scene_derived *d,
                                 struct dem_config *cfg, struct dem_error *err);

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
 * overlap at random between [pour] z_min and z_max (seeded), falling under gravity d->a_g
 * until the rms speed is below rest_speed (d = dem_scene_derive of s). The bed is then cut
 * into [pour] layers initial layers. On success *out is a started world at rest; free it with
 * dem_world_free(). */
enum dem_status dem_pour(const struct dem_scene *s, const struct dem_scene_derived *d,
                         uint64_t seed, dem_progress_fn fn, void *ctx, struct dem_world **out,
                         struct dem_error *err);

/* Bed depth measures of a world: 2 x the median height of the small particles above the
 * floor (M14's depth) and the height of the highest small-particle top [cm]. */
void dem_bed_depth(const struct dem_world *w, double *depth, double *surface);

/* Bed files (HDF5): the full state of a poured bed, with the scene that made it, its seed and
 * the gravity magnitude (d->a_g; d = dem_scene_derive of s). dem_bed_read checks that the bed
 * matches the scene (particles, intruder, container, materials, numerics, gravity) and names
 * the first key that differs. */
enum dem_status dem_bed_write(const char *path, const struct dem_world *w,
                              const struct dem_scene *s, const struct dem_scene_derived *d,
                              uint64_t seed, struct dem_error *err);
enum dem_status dem_bed_read(const char *path, const struct dem_scene *s,
                             const struct dem_scene_derived *d, struct dem_world **out,
                             struct dem_error *err);

/* dem_bed_read from a file image in memory (HDF5's core driver; name is used in messages). */
enum dem_status dem_bed_read_image(const void *image, size_t len, const char *name,
                                   const struct dem_scene *s, const struct dem_scene_derived *d,
                                   struct dem_world **out, struct dem_error *err);

/* The checks dem_bed_read makes of a loaded state: a finite clock >= 0; finite positions within
 * DEM_MAX_COORD, velocities, spins, masses and radii; layer tags in [-1, n_layers); no id used
 * twice. DEM_ERR_FORMAT with "state: ..." in err otherwise. */
enum dem_status dem_bed_check_state(const struct dem_world *w, uint64_t n_layers,
                                    struct dem_error *err);

/* Write the bed `in` (poured for scene s_in in gravity a_g_in = d_in->a_g) as a bed `out` for
 * scene s_out in gravity a_g_out = d_out->a_g: the same configuration with the time unit stretched
 * by 1/r, r = sqrt(a_g_out / a_g_in). Positions and contact-spring stretches are kept; velocities
 * and spins are multiplied by r, forces, torques, gravity and stored energy by r^2, times divided
 * by r. If s_out's k_n and k_t are r^2 times and its dt 1/r times those of s_in (M14's scaling at
 * fixed A~, w~), shaking `out` repeats a run of `in` in the new units up to round-off. With other
 * springs it is the same configuration, not a rest state of them: the overlaps still carry the
 * loads of a_g_in. s_out must otherwise describe the same bed (dem_bed_read checks `out`). */
enum dem_status dem_bed_rescale(const char *in, const struct dem_scene *s_in,
                                const struct dem_scene_derived *d_in, const char *out,
                                const struct dem_scene *s_out,
                                const struct dem_scene_derived *d_out, struct dem_error *err);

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
    const char *bed_file;       /* the bed file the run starts from, recorded in the run file's
                                   /bed group (dem_bed_record_read; kept across --resume) */
    const char *bed_material;   /* /bed material: the [material] keys that bed was poured with;
                                   NULL = those of the bed file's own scene */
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
    char stopped_by[DEM_ERRLEN + 8];              /* "cycles", "steps", "surfaced", or
                                                     "error: " and the engine's message */
    /* The rise detector's measures (dem_rise.h, struct dem_rise_result; rise_cycle and
     * rise_cycle_phase above are its too): NAN in run files written before it */
    double rise_time, rise_speed, threshold_at_rise;      /* [s], [cm/s], [cm] */
    double rise_cycle_persist, rise_cycle_median;         /* [-] */
    double frac_above_after, frac_at_surface;             /* [-] */
    double max_ratio, final_ratio, n_tests, n_sparse;     /* [-] */
    double t_end, z_l_mean_last_half;                     /* [s], [cm] */
};
/* stopped_by of a run that stopped on an engine error (DEM_ERR_UNSTABLE: a fatal overlap, a
 * non-finite particle): its run file holds what it had up to the error */
#define DEM_STOPPED_BY_ERROR "error: "

struct dem_run;

/* Create a shaking run of scene s (d = dem_scene_derive of s, with its gravity) from a poured
 * bed (the run takes ownership of `bed`, a started world), or resume one from its checkpoint
 * (which holds its scene and gravity). Failures of create and resume go to err (there is no
 * run yet); those of a run, to the run (dem_run_error). */
enum dem_status dem_run_create(struct dem_run **out, const struct dem_scene *s,
                               const struct dem_scene_derived *d, struct dem_world *bed,
                               const struct dem_run_options *o, struct dem_error *err);
enum dem_status dem_run_resume(struct dem_run **out, const char *checkpoint,
                               const struct dem_run_options *o, struct dem_error *err);

/* Shake until a stop rule holds, then write the run file. DEM_INTERRUPTED when the progress
 * callback asked to stop (a checkpoint has been written); DEM_ERR_UNSTABLE and others with the
 * detail in dem_run_error(r). A run the engine stops with an error (DEM_ERR_UNSTABLE: a fatal
 * overlap, a non-finite particle) still writes its run file, with everything up to the error (the
 * state at the error as the last observation and snapshot; /summary stopped_by = "error: " and the
 * message), keeps its last checkpoint (and the snapshot spool that goes with it) and returns
 * the error, saying so in its message. */
enum dem_status dem_run_execute(struct dem_run *r);

/* Write a checkpoint now (atomically: temporary file, flush, rename; the previous one is kept
 * as "<checkpoint>.prev"). */
enum dem_status dem_run_checkpoint(struct dem_run *r);

/* The last error of dem_run_execute or dem_run_checkpoint ("" when none). Never NULL. */
const char *dem_run_error(const struct dem_run *r);

void dem_run_get_summary(const struct dem_run *r, struct dem_run_summary *out);
const struct dem_world *dem_run_world(const struct dem_run *r);
/* The run's time series so far (n observations; valid until the run records more or is freed). */
const struct dem_observation *dem_run_observations(const struct dem_run *r, size_t *n);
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
    int failed; /* the run stopped on an engine error (summary.stopped_by says which) */
};
enum dem_status dem_run_file_read(const char *path, struct dem_run_file_info *info,
                                  char **scene_text, struct dem_error *err);

/* Who made the files this process writes, recorded in run files (/h5md/author, /provenance),
 * checkpoints and beds: author NULL or "" = the login name ($USER, else the password entry);
 * command_line is the program's own command line as one string (may be NULL). The start time
 * is taken at the call. Process-wide; call it once before pouring or running. */
void dem_provenance_set(const char *author, const char *command_line);

#ifdef __cplusplus
}
#endif

#endif
