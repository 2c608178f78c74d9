/* SPDX-License-Identifier: MIT
 * Scenes: one experiment described as INI sections (read with inih), as plain data.
 *
 * One descriptor table lists every key with its section, type, offset in struct dem_scene,
 * unit, default, range and documentation. The same table fills the defaults, parses and
 * range-checks the file, lists the keys (`regolith scene --keys`) and formats the scene back
 * to INI text for the /parameters group of every output, so documentation and code cannot
 * drift apart. Unknown sections and keys are errors; every problem is reported at once as
 * "FILE:LINE: [section] key: message".
 *
 * Derived numbers: A = A~ d_s and omega = w~ sqrt(a_g / d_s) (M14 eq. 1) unless given directly;
 * k_n = m (v_max / (f r))^2 and dt = pi sqrt((m/2)/k_n) / N (S12 eqs. 4-5, physics.md sec. 7).
 */
#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "sim_internal.h"

enum key_type { K_DOUBLE, K_AUTO, K_U64, K_BOOL, K_STRING, K_ENUM, K_VEC3 };

enum { LO_OPEN = 1, HI_OPEN = 2, BED = 4 }; /* BED: the key defines a poured bed */

struct key_desc {
    const char *section, *key;
    enum key_type type;
    size_t offset, size;
    const char *unit, *def;
    double lo, hi;
    int flags;
    const char *const *names; /* K_ENUM: NULL-terminated */
    const char *doc;
};

static const char *const container_names[] = {"cylinder", "box", "bowl", "floor", NULL};
static const char *const surface_rule_names[] = {"median", "local", NULL};
static const char *const gravity_names[] = {"vector", "body", "schedule", "jolt-vertical",
                                            "jolt-random", NULL};

#define OFF(f) offsetof(struct dem_scene, f)
#define SZ(f) sizeof(((struct dem_scene *)0)->f)
#define INF INFINITY
#define D(sec, k, f, unit, def, lo, hi, fl, doc)                                        \
    {sec, k, K_DOUBLE, OFF(f), SZ(f), unit, def, lo, hi, fl, NULL, doc}
#define A(sec, k, f, unit, lo, hi, fl, doc)                                             \
    {sec, k, K_AUTO, OFF(f), SZ(f), unit, "auto", lo, hi, fl, NULL, doc}
#define U(sec, k, f, def, lo, hi, doc) {sec, k, K_U64, OFF(f), SZ(f), "-", def, lo, hi, 0, NULL, doc}
#define UB(sec, k, f, def, lo, hi, doc)                                                 \
    {sec, k, K_U64, OFF(f), SZ(f), "-", def, lo, hi, BED, NULL, doc}
#define B(sec, k, f, def, doc) {sec, k, K_BOOL, OFF(f), SZ(f), "-", def, 0, 1, 0, NULL, doc}
#define S(sec, k, f, def, doc) {sec, k, K_STRING, OFF(f), SZ(f), "-", def, 0, 0, 0, NULL, doc}
#define E(sec, k, f, def, names, doc)                                                   \
    {sec, k, K_ENUM, OFF(f), SZ(f), "-", def, 0, 0, 0, names, doc}
#define EB(sec, k, f, def, names, doc)                                                  \
    {sec, k, K_ENUM, OFF(f), SZ(f), "-", def, 0, 0, BED, names, doc}
#define V(sec, k, f, unit, def, doc) {sec, k, K_VEC3, OFF(f), SZ(f), unit, def, -INF, INF, 0, NULL, doc}
#define MAT(sec, m)                                                                     \
    D(sec, "eps_n", m.eps_n, "-", "0.5", 0, 1, LO_OPEN, "normal coefficient of restitution"), \
    D(sec, "eps_t", m.eps_t, "-", "0.5", 0, 1, LO_OPEN,                                 \
      "tangential damping parameter (S12: not a true restitution)"),                    \
    D(sec, "mu_s", m.mu_s, "-", "0.7", 0, INF, 0, "static (Coulomb) friction"),         \
    D(sec, "mu_r", m.mu_r, "-", "0.1", 0, INF, 0, "rolling friction (0 skips the term)"), \
    D(sec, "mu_t", m.mu_t, "-", "0", 0, INF, 0, "twisting friction (0 skips the term)")

static const struct key_desc keys[] = {
    S("scene", "name", name, "default", "name of the experiment, written into every output"),
    U("scene", "seed", seed, "1", 0, 1.8e19, "random seed of the pour and of gravity jolts"),

    EB("container", "kind", container.kind, "cylinder", container_names,
      "cylinder, box, bowl or floor; all have a floor at z = 0 (the bowl: its lowest point) and "
      "are infinitely tall (the bowl continues above its rim as a cylinder of the rim's radius)"),
    D("container", "radius", container.radius, "cm", "5", 0, INF, LO_OPEN | BED,
      "cylinder radius (M14: 10 cm across)"),
    D("container", "size_x", container.size_x, "cm", "12", 0, INF, LO_OPEN | BED,
      "box floor, x"),
    D("container", "size_y", container.size_y, "cm", "12", 0, INF, LO_OPEN | BED,
      "box floor, y"),
    D("container", "bowl_radius", container.bowl_radius, "cm", "20", 0, INF, LO_OPEN | BED,
      "bowl: radius of the spherical cap (its lowest point is the floor)"),
    D("container", "bowl_cap", container.bowl_cap, "cm", "0", -INF, INF, BED,
      "bowl: rim height above the sphere's centre (0 = hemisphere); above the rim the wall is "
      "a vertical cylinder of the rim's radius"),

    MAT("material", material),
    MAT("wall_material", wall_material),

    UB("particles", "count", particles.count, "1800", 1, 1e7, "number of small particles"),
    D("particles", "diameter", particles.diameter, "cm", "1", 0, INF, LO_OPEN | BED,
      "mean small-particle diameter d_s"),
    D("particles", "diameter_sigma", particles.diameter_sigma, "cm", "0", 0, INF, BED,
      "standard deviation of a Gaussian diameter distribution (0 = all equal)"),
    D("particles", "density", particles.density, "g cm^-3", "2.7", 0, INF, LO_OPEN | BED,
      "particle density (M14: aluminium)"),

    UB("intruder", "count", intruder.count, "1", 0, 1, "0 or 1 intruder, starting on the floor"),
    D("intruder", "diameter", intruder.diameter, "cm", "3", 0, INF, LO_OPEN | BED,
      "intruder diameter d_l (M14: 3 d_s)"),
    D("intruder", "density", intruder.density, "g cm^-3", "2.7", 0, INF, LO_OPEN | BED,
      "intruder density"),

    D("pour", "z_min", pour.z_min, "cm", "10", 0, INF, BED, "lowest drop height above the floor"),
    D("pour", "z_max", pour.z_max, "cm", "130", 0, INF, LO_OPEN | BED, "highest drop height"),
    A("pour", "rest_speed", pour.rest_speed, "cm/s", 0, INF, LO_OPEN | BED,
      "rms speed below which the bed counts as at rest (auto = 0.01 sqrt(a_g d_s))"),
    A("pour", "max_time", pour.max_time, "s", 0, INF, LO_OPEN | BED,
      "give up pouring after this time (auto = 10 free-fall times from z_max)"),
    UB("pour", "layers", pour.n_layers, "11", 1, 1000,
      "initial layers the bed is cut into for the mixing tags (M14: 11)"),

    A("shaking", "amplitude", shaking.amplitude, "cm", 0, INF, 0,
      "A; give either this or amplitude_ratio"),
    A("shaking", "omega", shaking.omega, "rad/s", 0, INF, LO_OPEN,
      "angular frequency; give either this or omega_ratio"),
    D("shaking", "amplitude_ratio", shaking.amplitude_ratio, "-", "1", 0, INF, 0,
      "A~ = A / d_s (M14 default 1)"),
    D("shaking", "omega_ratio", shaking.omega_ratio, "-", "3", 0, INF, LO_OPEN,
      "w~ = omega / sqrt(a_g / d_s) (M14 default 3)"),
    D("shaking", "phase", shaking.phase, "rad", "0", -INF, INF, 0,
      "z = A sin(omega t + phase)"),
    D("shaking", "ramp_cycles", shaking.ramp_cycles, "cycles", "0", 0, INF, 0,
      "the amplitude grows linearly from 0 over this many cycles"),

    E("gravity", "kind", gravity.kind, "vector", gravity_names,
      "vector, body (a named body's surface gravity), schedule, jolt-vertical or jolt-random"),
    V("gravity", "vector", gravity.vector, "cm s^-2", "0 0 -980", "kind = vector: g"),
    S("gravity", "body", gravity.body, "", "kind = body: a body of data/bodies.csv"),
    D("gravity", "magnitude", gravity.magnitude, "cm s^-2", "980", 0, INF, LO_OPEN,
      "kind = jolt-*: |g| at rest, pointing down"),
    S("gravity", "schedule", gravity.schedule, "",
      "kind = schedule: segments 't ramp gx gy gz' separated by ';' (cubic ramps)"),
    D("gravity", "on_min", gravity.on_min, "s", "0.1", 0, INF, LO_OPEN, "jolt duration, min"),
    D("gravity", "on_max", gravity.on_max, "s", "0.3", 0, INF, LO_OPEN, "jolt duration, max"),
    D("gravity", "break_min", gravity.break_min, "s", "0.3", 0, INF, LO_OPEN,
      "break between jolts, min"),
    D("gravity", "break_max", gravity.break_max, "s", "0.4", 0, INF, LO_OPEN,
      "break between jolts, max"),
    D("gravity", "ramp", gravity.ramp, "s", "0", 0, INF, 0,
      "jolt-vertical: smooth flip time (0 = instantaneous)"),

    A("numerics", "k_n", numerics.k_n, "g s^-2", 0, INF, LO_OPEN | BED,
      "normal spring (auto = m (v_max / (overlap r))^2)"),
    A("numerics", "k_t", numerics.k_t, "g s^-2", 0, INF, LO_OPEN | BED,
      "tangential spring (auto = 2/7 k_n)"),
    A("numerics", "dt", numerics.dt, "s", 0, INF, LO_OPEN | BED,
      "timestep (auto = pi sqrt((m/2)/k_n) / steps_per_contact)"),
    D("numerics", "v_max", numerics.v_max, "cm/s", "200", 0, INF, LO_OPEN | BED,
      "largest expected speed, for auto k_n (M14: 200)"),
    D("numerics", "overlap", numerics.overlap, "-", "0.01", 0, 1, LO_OPEN | BED,
      "allowed overlap / small radius, for auto k_n (M14: 0.01)"),
    D("numerics", "steps_per_contact", numerics.steps_per_contact, "-", "30", 1, INF, BED,
      "steps per undamped small-small contact, for auto dt (M14: 30)"),
    A("numerics", "skin", numerics.skin, "cm", 0, INF, LO_OPEN,
      "neighbour-list skin (auto = 0.1 small radius)"),
    U("numerics", "threads", numerics.threads, "0", 0, 1024,
      "threads (0 = all cores); results are identical on any count"),

    U("output", "observe_every", output.observe_every, "0", 0, 1e12,
      "steps between observations (0 = 100 per cycle)"),
    D("output", "snapshot_every", output.snapshot_every, "cycles", "1", 0, INF, 0,
      "cycles between particle snapshots (0 = none)"),
    D("output", "checkpoint_minutes", output.checkpoint_minutes, "min", "10", 0, INF, 0,
      "wall-clock minutes between checkpoints (0 = only on SIGINT/SIGTERM)"),

    D("stop", "cycles", stop.cycles, "cycles", "150", 0, INF, LO_OPEN,
      "length of the shaking run (M14: 150)"),
    B("stop", "on_surface", stop.on_surface, "false",
      "stop as soon as the intruder has surfaced (the surface_rule test)"),
    U("stop", "persist", stop.persist, "1", 1, 1e6,
      "cycles in a row the surfacing test must hold"),
    D("stop", "test_phase", stop.test_phase, "rad", "4.71238898038469", -INF, INF, 0,
      "container phase of the once-per-cycle surfacing test (3 pi/2: floor at its lowest)"),
    E("stop", "surface_rule", stop.surface_rule, "median", surface_rule_names,
      "surfaced means: median = z_l > 2 median z_s (M14); local = z_l above the local free "
      "surface, the third-highest small-sphere top within r_l + d_s of the intruder's axis "
      "(curved floors: bowl)"),
};

#define N_KEYS (sizeof keys / sizeof keys[0])

/* ------------------------------------------------------------------ value handling ----- */

static int parse_double(const char *v, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(v, &end);
    if (end == v || errno == ERANGE || (x != 0 && !isnormal(x))) /* denormals do not read back */
        return -1;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end)
        return -1;
    *out = x;
    return 0;
}

/* A whole number: decimal digits read exactly as an integer (a seed of 2^53 + 1 survives), or
 * failing that a number such as 1e4 that a double holds exactly (at most 2^53). */
static int parse_u64(const char *v, uint64_t *out)
{
    const char *p = v;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p >= '0' && *p <= '9') {
        char *end;
        errno = 0;
        unsigned long long u = strtoull(p, &end, 10);
        while (*end == ' ' || *end == '\t')
            end++;
        if (!*end) {
            if (errno == ERANGE)
                return -1;
            *out = u;
            return 0;
        }
    }
    double x;
    if (parse_double(v, &x) || x != floor(x) || !(x >= 0) || x > 9007199254740992.0)
        return -1;
    *out = (uint64_t)x;
    return 0;
}

/* inih's line buffer (INI_MAX_LINE of the library in use, which Debian builds with fixed
 * options): the size it passes to the reader, probed once. */
static char *probe_reader(char *str, int num, void *stream)
{
    (void)str;
    *(int *)stream = num;
    return NULL;
}

static int probe_handler(void *user, const char *section, const char *name, const char *value)
{
    (void)user, (void)section, (void)name, (void)value;
    return 1;
}

int dem_scene_max_line(void)
{
    static int max_line;
    if (!max_line) {
        int num = 0;
        ini_parse_stream(probe_reader, &num, probe_handler, NULL);
        max_line = num > 2 ? num : 200;
    }
    return max_line;
}

/* A string value must read back unchanged from the "key = value" line dem_scene_format writes:
 * inih strips blanks around it, takes ';' after a blank as an inline comment, and reads at
 * most dem_scene_max_line() - 1 characters of a line. */
static int check_string(const struct key_desc *k, const char *v, char *msg, size_t len)
{
    size_t n = strlen(v);
    if (n && (isspace((unsigned char)v[0]) || isspace((unsigned char)v[n - 1]))) {
        snprintf(msg, len, "must not begin or end with a blank");
        return -1;
    }
    if (v[0] == ';') {
        snprintf(msg, len, "must not begin with ';' (it would read back as a comment), got '%.60s'",
                 v);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)v[i];
        if (ch < 0x20 || ch == 0x7f) {
            snprintf(msg, len, "contains a control character (byte %u at column %zu)", ch,
                     i + 1);
            return -1;
        }
        if (ch == ';' && i > 0 && isspace((unsigned char)v[i - 1])) {
            snprintf(msg, len, "' ;' at column %zu would read back as a comment", i);
            return -1;
        }
    }
    size_t line = strlen(k->key) + 3 + n + 1; /* "key = value\n" */
    if (line > (size_t)dem_scene_max_line() - 1) {
        snprintf(msg, len, "too long: the line 'key = value' must fit in %d characters, this one "
                 "has %zu", dem_scene_max_line() - 1, line - 1);
        return -1;
    }
    return 0;
}

/* Parse v into the scene field of key k; on error write a message into msg. */
static int parse_value(const struct key_desc *k, const char *v, struct dem_scene *s, char *msg,
                       size_t len)
{
    char *f = (char *)s + k->offset;
    switch (k->type) {
    case K_AUTO:
        if (!strcmp(v, "auto")) {
            *(double *)f = 0;
            return 0;
        }
        /* fall through */
    case K_DOUBLE: {
        double x;
        if (parse_double(v, &x) || !isfinite(x)) {
            snprintf(msg, len, "expected a number%s [%s], got '%s'",
                     k->type == K_AUTO ? " or 'auto'" : "", k->unit, v);
            return -1;
        }
        int lo_ok = (k->flags & LO_OPEN) ? x > k->lo : x >= k->lo;
        int hi_ok = (k->flags & HI_OPEN) ? x < k->hi : x <= k->hi;
        if (!lo_ok || !hi_ok) {
            snprintf(msg, len, "value %g [%s] out of range %s%g, %g%s", x, k->unit,
                     (k->flags & LO_OPEN) ? "(" : "[", k->lo, k->hi,
                     (k->flags & HI_OPEN) || isinf(k->hi) ? ")" : "]");
            return -1;
        }
        *(double *)f = x;
        return 0;
    }
    case K_U64: {
        uint64_t u;
        if (parse_u64(v, &u)) {
            snprintf(msg, len, "expected a whole number, got '%s'", v);
            return -1;
        }
        if (u < (uint64_t)k->lo || u > (uint64_t)k->hi) {
            snprintf(msg, len, "value %llu out of range [%g, %g]", (unsigned long long)u,
                     k->lo, k->hi);
            return -1;
        }
        *(uint64_t *)f = u;
        return 0;
    }
    case K_BOOL:
        if (!strcmp(v, "true") || !strcmp(v, "yes") || !strcmp(v, "1"))
            *(int *)f = 1;
        else if (!strcmp(v, "false") || !strcmp(v, "no") || !strcmp(v, "0"))
            *(int *)f = 0;
        else {
            snprintf(msg, len, "expected true or false, got '%s'", v);
            return -1;
        }
        return 0;
    case K_STRING:
        if (strlen(v) >= k->size) {
            snprintf(msg, len, "longer than %zu characters", k->size - 1);
            return -1;
        }
        if (check_string(k, v, msg, len))
            return -1;
        memcpy(f, v, strlen(v) + 1);
        return 0;
    case K_ENUM:
        for (int i = 0; k->names[i]; i++)
            if (!strcmp(v, k->names[i])) {
                *(int *)f = i;
                return 0;
            }
        {
            char opts[256] = "";
            for (int i = 0; k->names[i]; i++) {
                strncat(opts, i ? ", " : "", sizeof opts - strlen(opts) - 1);
                strncat(opts, k->names[i], sizeof opts - strlen(opts) - 1);
            }
            snprintf(msg, len, "'%s' is not one of %s", v, opts);
        }
        return -1;
    case K_VEC3: {
        double a[3];
        char tail;
        if (sscanf(v, "%lf %lf %lf %c", &a[0], &a[1], &a[2], &tail) != 3 || !isfinite(a[0]) ||
            !isfinite(a[1]) || !isfinite(a[2]) || (a[0] != 0 && !isnormal(a[0])) ||
            (a[1] != 0 && !isnormal(a[1])) || (a[2] != 0 && !isnormal(a[2]))) {
            snprintf(msg, len, "expected three numbers 'x y z' [%s], got '%s'", k->unit, v);
            return -1;
        }
        memcpy(f, a, sizeof a);
        return 0;
    }
    }
    return -1;
}

static void format_value(const struct key_desc *k, const struct dem_scene *s, char *out,
                         size_t len)
{
    const char *f = (const char *)s + k->offset;
    switch (k->type) {
    case K_AUTO:
        if (*(const double *)f == 0 && !signbit(*(const double *)f)) { /* "-0" reads back */
            snprintf(out, len, "auto");
            return;
        }
        /* fall through */
    case K_DOUBLE:
        snprintf(out, len, "%.17g", *(const double *)f);
        return;
    case K_U64:
        snprintf(out, len, "%llu", (unsigned long long)*(const uint64_t *)f);
        return;
    case K_BOOL:
        snprintf(out, len, "%s", *(const int *)f ? "true" : "false");
        return;
    case K_STRING:
        snprintf(out, len, "%s", f);
        return;
    case K_ENUM:
        snprintf(out, len, "%s", k->names[*(const int *)f]);
        return;
    case K_VEC3: {
        const double *a = (const double *)f;
        snprintf(out, len, "%.17g %.17g %.17g", a[0], a[1], a[2]);
        return;
    }
    }
}

static const char *type_name(enum key_type t)
{
    static const char *const n[] = {"number", "number|auto", "integer", "bool",
                                    "string", "choice", "vector"};
    return n[t];
}

static void range_text(const struct key_desc *k, char *out, size_t len)
{
    if (k->type == K_ENUM) {
        out[0] = 0;
        for (int i = 0; k->names[i]; i++) {
            strncat(out, i ? "|" : "", len - strlen(out) - 1);
            strncat(out, k->names[i], len - strlen(out) - 1);
        }
    } else if (k->type == K_DOUBLE || k->type == K_AUTO || k->type == K_U64) {
        snprintf(out, len, "%s%g, %g%s", (k->flags & LO_OPEN) ? "(" : "[", k->lo, k->hi,
                 (k->flags & HI_OPEN) || isinf(k->hi) ? ")" : "]");
    } else if (k->type == K_BOOL) {
        snprintf(out, len, "true|false");
    } else {
        snprintf(out, len, "-");
    }
}

void dem_scene_defaults(struct dem_scene *s)
{
    memset(s, 0, sizeof *s);
    char msg[DEM_ERRLEN];
    for (size_t i = 0; i < N_KEYS; i++) {
        int rc = parse_value(&keys[i], keys[i].def, s, msg, sizeof msg);
        (void)rc;
        assert(rc == 0);
    }
}

int dem_scene_each(const struct dem_scene *s, int (*fn)(void *ctx, const struct dem_scene_key *k),
                   void *ctx)
{
    static char ranges[N_KEYS][256];
    for (size_t i = 0; i < N_KEYS; i++) {
        const struct key_desc *k = &keys[i];
        struct dem_scene_key out = {.section = k->section, .key = k->key,
                                    .type = type_name(k->type), .unit = k->unit,
                                    .doc = k->doc, .defines_bed = (k->flags & BED) != 0};
        range_text(k, ranges[i], sizeof ranges[i]);
        out.range = ranges[i];
        snprintf(out.default_value, sizeof out.default_value, "%s", k->def);
        format_value(k, s, out.value, sizeof out.value);
        int rc = fn(ctx, &out);
        if (rc)
            return rc;
    }
    return 0;
}

size_t dem_scene_format(const struct dem_scene *s, char *buf, size_t len)
{
    size_t used = 0;
    const char *sec = NULL;
    char v[DEM_TEXT_LEN];
    for (size_t i = 0; i < N_KEYS; i++) {
        const struct key_desc *k = &keys[i];
        int n;
        /* a dimensional amplitude or frequency replaces its ratio: write only the one in force */
        if ((k->offset == OFF(shaking.amplitude_ratio) && s->shaking.amplitude > 0) ||
            (k->offset == OFF(shaking.omega_ratio) && s->shaking.omega > 0))
            continue;
        /* written only when not the default, so every scene text (and sweep run id) from
         * before the key existed stays the same */
        if (k->offset == OFF(stop.surface_rule) && s->stop.surface_rule == DEM_SURFACE_MEDIAN)
            continue;
        if (!sec || strcmp(sec, k->section)) {
            n = snprintf(buf ? buf + (used < len ? used : len) : NULL,
                         buf && used < len ? len - used : 0, "%s[%s]\n", sec ? "\n" : "",
                         k->section);
            used += (size_t)n;
            sec = k->section;
        }
        format_value(k, s, v, sizeof v);
        n = snprintf(buf ? buf + (used < len ? used : len) : NULL,
                     buf && used < len ? len - used : 0, "%s = %s\n", k->key, v);
        used += (size_t)n;
    }
    if (buf && len)
        buf[used < len ? used : len - 1] = 0;
    return used + 1;
}

/* --------------------------------------------------------------------- loading ----- */

struct load_ctx {
    struct dem_scene *s;
    const char *name;
    struct dem_error *err; /* every problem, one line each "FILE:LINE: [section] key: ..." */
    int n_errors;
    int line;
    int key_line[N_KEYS];
    const char *text; /* string reader */
};

static void add_error(struct load_ctx *c, int line, const char *section, const char *key,
                      const char *fmt, ...) __attribute__((format(printf, 5, 6)));

static void add_error(struct load_ctx *c, int line, const char *section, const char *key,
                      const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    char where[64] = "";
    if (line > 0)
        snprintf(where, sizeof where, "%d:", line);
    dem_error_append(c->err, DEM_ERR_INVALID, "%s:%s [%s]%s%s: %s\n", c->name, where, section,
                     key ? " " : "", key ? key : "", msg);
    c->n_errors++;
}

static int find_key(const char *section, const char *key)
{
    for (size_t i = 0; i < N_KEYS; i++)
        if (!strcmp(keys[i].section, section) && !strcmp(keys[i].key, key))
            return (int)i;
    return -1;
}

static int known_section(const char *section)
{
    for (size_t i = 0; i < N_KEYS; i++)
        if (!strcmp(keys[i].section, section))
            return 1;
    return 0;
}

/* For an unknown key: "; did you mean radius?" (the key of the same section nearest by edit
 * distance, within a third of its length, at least 2) or "; radius belongs in [intruder]" (the
 * same name in another section); "" when nothing is near. Plain Levenshtein distance. */
static void suggest_key(const char *section, const char *name, char *out, size_t cap)
{
    size_t ln = strlen(name);
    int best = -1, bd = 1 << 30;
    out[0] = 0;
    if (ln > 63)
        return;
    for (size_t i = 0; i < N_KEYS; i++) {
        if (strcmp(keys[i].section, section)) {
            if (!strcmp(keys[i].key, name) && best < 0) {
                snprintf(out, cap, "; %s belongs in [%s]", name, keys[i].section);
                return;
            }
            continue;
        }
        const char *k = keys[i].key;
        size_t lk = strlen(k);
        if (lk > 63)
            continue;
        int d[64][64];
        for (size_t a = 0; a <= ln; a++)
            d[a][0] = (int)a;
        for (size_t b = 0; b <= lk; b++)
            d[0][b] = (int)b;
        for (size_t a = 1; a <= ln; a++)
            for (size_t b = 1; b <= lk; b++) {
                int sub = d[a - 1][b - 1] + (name[a - 1] != k[b - 1]);
                int del = d[a - 1][b] + 1, ins = d[a][b - 1] + 1;
                d[a][b] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
            }
        if (d[ln][lk] < bd)
            bd = d[ln][lk], best = (int)i;
    }
    int limit = (int)strlen(best >= 0 ? keys[best].key : "") / 3;
    if (best >= 0 && bd <= (limit > 2 ? limit : 2))
        snprintf(out, cap, "; did you mean %s?", keys[best].key);
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    struct load_ctx *c = user;
    if (!name)
        return 1; /* a section header alone */
    if (!section[0]) {
        add_error(c, c->line, "", name, "key outside any section");
        return 1;
    }
    if (!known_section(section)) {
        add_error(c, c->line, section, NULL, "unknown section");
        return 1;
    }
    int k = find_key(section, name);
    if (k < 0) {
        char hint[128];
        suggest_key(section, name, hint, sizeof hint);
        add_error(c, c->line, section, name, "unknown key%s (see `regolith scene --keys`)", hint);
        return 1;
    }
    if (c->key_line[k]) {
        add_error(c, c->line, section, name, "given twice (first on line %d)", c->key_line[k]);
        return 1;
    }
    c->key_line[k] = c->line;
    char msg[512];
    if (parse_value(&keys[k], value, c->s, msg, sizeof msg))
        add_error(c, c->line, section, name, "%s", msg);
    return 1;
}

/* A line longer than inih's buffer: a comment is skipped whole, anything else is an error
 * (inih would read the rest of the line as a line of its own). */
static void long_line(struct load_ctx *c, const char *text, size_t n, int num)
{
    const char *p = text;
    while (p < text + n && (*p == ' ' || *p == '\t'))
        p++;
    if (p < text + n && (*p == '#' || *p == ';'))
        return;
    dem_error_append(c->err, DEM_ERR_INVALID,
                     "%s:%d: the line is %zu characters long; at most %d fit (write it shorter)\n",
                     c->name, c->line, n - (text[n - 1] == '\n'), num - 2);
    c->n_errors++;
}

static char *reader_string(char *str, int num, void *stream)
{
    struct load_ctx *c = stream;
    if (!*c->text)
        return NULL;
    const char *nl = strchr(c->text, '\n');
    size_t n = nl ? (size_t)(nl - c->text) + 1 : strlen(c->text);
    if (n > (size_t)num - 1) { /* inih would split it and read its tail as a line of its own */
        c->line++;
        long_line(c, c->text, n, num);
        c->text += n;
        str[0] = '\n';
        str[1] = 0;
        return str;
    }
    memcpy(str, c->text, n);
    str[n] = 0;
    c->text += n;
    c->line++;
    return str;
}

static int line_of(const struct load_ctx *c, const char *section, const char *key)
{
    int k = find_key(section, key);
    return k >= 0 ? c->key_line[k] : 0;
}

static int was_set(const struct load_ctx *c, const char *section, const char *key)
{
    return line_of(c, section, key) > 0;
}

static void cross_checks(struct load_ctx *c);
static int derived_checks(struct load_ctx *c, double a_g);
static void size_checks(struct load_ctx *c);

static enum dem_status finish_load(struct load_ctx *c, int rc)
{
    if (rc > 0)
        add_error(c, rc, "?", NULL, "syntax error (expected [section] or key = value)");
    if (!c->n_errors) {
        if (c->s->shaking.amplitude > 0 && was_set(c, "shaking", "amplitude_ratio"))
            add_error(c, line_of(c, "shaking", "amplitude"), "shaking", "amplitude",
                      "give either amplitude or amplitude_ratio, not both");
        if (c->s->shaking.omega > 0 && was_set(c, "shaking", "omega_ratio"))
            add_error(c, line_of(c, "shaking", "omega"), "shaking", "omega",
                      "give either omega or omega_ratio, not both");
        cross_checks(c);
    }
    return c->n_errors ? DEM_ERR_INVALID : DEM_OK;
}

static enum dem_status read_scene_file(const char *path, char **out, size_t *n,
                                       struct dem_error *err);
static int has_content(const char *buf, size_t n);

enum dem_status dem_scene_load(struct dem_scene *s, const char *path, struct dem_error *err)
{
    dem_error_clear(err);
    dem_scene_defaults(s);
    char *buf = NULL;
    size_t n = 0;
    enum dem_status st = read_scene_file(path, &buf, &n, err);
    if (st)
        return st;
    if (!has_content(buf, n)) {
        free(buf);
        return dem_error_set(
            err, DEM_ERR_INVALID, "%s: %s: not a scene (see data/scenes/default.ini)\n", path,
            n ? "no section or key in it, only blanks and comments" : "the file is empty");
    }
    st = dem_scene_load_buffer(s, buf, n, path, err);
    free(buf);
    return st;
}

enum dem_status dem_scene_load_string(struct dem_scene *s, const char *text, const char *name,
                                      struct dem_error *err)
{
    struct load_ctx c = {.s = s, .name = name, .err = err, .text = text};
    dem_error_clear(err);
    dem_scene_defaults(s);
    int rc = ini_parse_stream(reader_string, &c, handler, &c);
    return finish_load(&c, rc);
}

#define SCENE_MAX_BYTES (1 << 20)

/* The whole of a scene file in memory (at most SCENE_MAX_BYTES), so that its bytes can be
 * checked before inih sees them; refuses what is not a regular file's or a pipe's text. */
static enum dem_status read_scene_file(const char *path, char **out, size_t *n,
                                       struct dem_error *err)
{
    *out = NULL;
    *n = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot read: %s\n", path, strerror(errno));
    }
    char *buf = malloc(SCENE_MAX_BYTES + 1);
    if (!buf) {
        fclose(f);
        return dem_error_set(err, DEM_ERR_NOMEM, "%s: out of memory\n", path);
    }
    size_t got = fread(buf, 1, SCENE_MAX_BYTES + 1, f);
    int bad = ferror(f), e = errno;
    fclose(f);
    if (bad) {
        free(buf);
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot read: %s\n", path,
                             e == EISDIR ? "it is a directory, not a scene file" : strerror(e));
    }
    if (got > SCENE_MAX_BYTES) {
        free(buf);
        return dem_error_set(err, DEM_ERR_INVALID, "%s: larger than %d bytes: not a scene file\n",
                             path, SCENE_MAX_BYTES);
    }
    *out = buf;
    *n = got;
    return DEM_OK;
}

/* Is there a line that is neither blank nor a comment? */
static int has_content(const char *buf, size_t n)
{
    int start = 1;
    for (size_t i = 0; i < n; i++) {
        char ch = buf[i];
        if (ch == '\n') {
            start = 1;
        } else if (start && !isspace((unsigned char)ch)) {
            if (ch != '#' && ch != ';')
                return 1;
            start = 0;
        }
    }
    return 0;
}

enum dem_status dem_scene_load_buffer(struct dem_scene *s, const char *data, size_t n,
                                      const char *name, struct dem_error *err)
{
    dem_error_clear(err);
    dem_scene_defaults(s);
    static const char hdf5_sig[8] = {'\211', 'H', 'D', 'F', '\r', '\n', '\032', '\n'};
    if (n >= 8 && !memcmp(data, hdf5_sig, 8)) {
        return dem_error_set(
            err, DEM_ERR_INVALID,
            "%s: this is an HDF5 file (a run or bed file), not a scene: give a scene and "
            "use --bed BED or --resume RUN\n",
            name);
    }
    const char *nul = memchr(data, 0, n);
    if (nul) {
        int line = 1;
        for (const char *p = data; p < nul; p++)
            line += *p == '\n';
        return dem_error_set(err, DEM_ERR_INVALID,
                             "%s:%d: a NUL byte (at byte %zu): not a text scene file\n", name, line,
                             (size_t)(nul - data) + 1);
    }
    char *text = malloc(n + 1);
    if (!text) {
        return dem_error_set(err, DEM_ERR_NOMEM, "%s: out of memory\n", name);
    }
    memcpy(text, data, n);
    text[n] = 0;
    enum dem_status st = dem_scene_load_string(s, text, name, err);
    free(text);
    return st;
}

/* ------------------------------------------------------------------- validation ----- */

static int parse_schedule(const char *text, struct dem_gravity *g, char *msg, size_t len)
{
    g->kind = DEM_GRAVITY_SCHEDULE;
    g->n_segments = 0;
    const char *p = text;
    while (*p) {
        while (*p == ' ' || *p == ';')
            p++;
        if (!*p)
            break;
        if (g->n_segments == DEM_GRAVITY_MAX_SEGMENTS) {
            snprintf(msg, len, "more than %d segments", DEM_GRAVITY_MAX_SEGMENTS);
            return -1;
        }
        struct dem_gravity_segment *sg = &g->segments[g->n_segments];
        int used = 0;
        if (sscanf(p, "%lf %lf %lf %lf %lf%n", &sg->t_start, &sg->ramp, &sg->g[0], &sg->g[1],
                   &sg->g[2], &used) != 5) {
            snprintf(msg, len,
                     "segment %zu: expected 't ramp gx gy gz' [s s cm s^-2 x3], got '%.40s'",
                     g->n_segments + 1, p);
            return -1;
        }
        if (!isfinite(sg->t_start) || !isfinite(sg->ramp) || !isfinite(sg->g[0]) ||
            !isfinite(sg->g[1]) || !isfinite(sg->g[2])) {
            snprintf(msg, len, "segment %zu: every number must be finite, got '%.*s'",
                     g->n_segments + 1, used, p);
            return -1;
        }
        p += used;
        while (*p == ' ')
            p++;
        if (*p && *p != ';') {
            snprintf(msg, len, "segment %zu: unexpected '%.20s'", g->n_segments + 1, p);
            return -1;
        }
        g->n_segments++;
    }
    if (!g->n_segments) {
        snprintf(msg, len, "no segments (expected 't ramp gx gy gz; ...')");
        return -1;
    }
    struct dem_error e = {0};
    if (dem_gravity_validate(g, &e)) {
        snprintf(msg, len, "%.400s", e.message);
        return -1;
    }
    return 0;
}

double dem_scene_gravity_magnitude(const struct dem_scene *s)
{
    switch (s->gravity.kind) {
    case DEM_SCENE_GRAVITY_VECTOR: {
        const double *v = s->gravity.vector;
        return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    case DEM_SCENE_GRAVITY_SCHEDULE: {
        struct dem_gravity g = {0}; /* parse_schedule fills the segments, validate reads g too */
        char msg[DEM_ERRLEN];
        if (parse_schedule(s->gravity.schedule, &g, msg, sizeof msg))
            return NAN;
        const double *v = g.segments[0].g;
        return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    case DEM_SCENE_GRAVITY_JOLT_VERTICAL:
    case DEM_SCENE_GRAVITY_JOLT_RANDOM:
        return s->gravity.magnitude;
    case DEM_SCENE_GRAVITY_BODY:
        return NAN;
    }
    return NAN;
}

static double small_mass(const struct dem_scene *s)
{
    double r = 0.5 * s->particles.diameter;
    return 4.0 / 3.0 * M_PI * r * r * r * s->particles.density;
}

enum dem_status dem_scene_derive(const struct dem_scene *s, double a_g, struct dem_scene_derived *d,
                                 struct dem_error *err)
{
    memset(d, 0, sizeof *d);
    if (!(a_g > 0)) {
        return dem_error_set(err, DEM_ERR_INVALID,
                             "[gravity]: the gravity magnitude must be > 0, got %g cm s^-2\n", a_g);
    }
    double ds = s->particles.diameter;
    d->a_g = a_g;
    d->amplitude = s->shaking.amplitude > 0 ? s->shaking.amplitude
                                            : s->shaking.amplitude_ratio * ds;
    d->omega = s->shaking.omega > 0 ? s->shaking.omega : s->shaking.omega_ratio * sqrt(a_g / ds);
    d->period = 2 * M_PI / d->omega;
    double k, dt;
    dem_stiffness_rule(0.5 * ds, s->particles.density, s->numerics.v_max, s->numerics.overlap,
                       s->numerics.steps_per_contact, &k, &dt);
    d->k_n = s->numerics.k_n > 0 ? s->numerics.k_n : k;
    d->k_t = s->numerics.k_t > 0 ? s->numerics.k_t : 2.0 / 7.0 * d->k_n;
    d->dt = s->numerics.dt > 0
                ? s->numerics.dt
                : M_PI * sqrt(0.5 * small_mass(s) / d->k_n) / s->numerics.steps_per_contact;
    if (!(isfinite(d->k_n) && d->k_n > 0 && isfinite(d->k_t) && d->k_t > 0 &&
          isfinite(d->dt) && d->dt > 0 && isfinite(d->omega) && d->omega > 0 &&
          isfinite(d->period) && d->period > 0 && isfinite(d->amplitude) &&
          d->period / d->dt <= DEM_SCENE_MAX_STEPS_PER_CYCLE)) {
        return dem_error_set(
            err, DEM_ERR_INVALID,
            "the derived numbers are out of range (k_n = %g g s^-2, k_t = %g g s^-2, "
            "dt = %g s, omega = %g rad/s, A = %g cm); see `regolith scene --check`\n",
            d->k_n, d->k_t, d->dt, d->omega, d->amplitude);
    }
    d->observe_every = s->output.observe_every;
    if (!d->observe_every) {
        double n = floor(d->period / d->dt / 100);
        d->observe_every = n < 1 ? 1 : (uint64_t)n;
    }
    return DEM_OK;
}

enum dem_status dem_scene_derived_check(const struct dem_scene *s,
                                        const struct dem_scene_derived *d, struct dem_error *err)
{
    struct dem_scene_derived own;
    enum dem_status st = dem_scene_derive(s, d->a_g, &own, err);
    if (st)
        return st;
    const char *field = own.amplitude != d->amplitude           ? "amplitude"
                        : own.omega != d->omega                 ? "omega"
                        : own.k_n != d->k_n                     ? "k_n"
                        : own.k_t != d->k_t                     ? "k_t"
                        : own.dt != d->dt                       ? "dt"
                        : own.period != d->period               ? "period"
                        : own.observe_every != d->observe_every ? "observe_every"
                                                                : NULL;
    if (field)
        return dem_error_set(err, DEM_ERR_INVALID,
                             "the derived scene does not belong to scene '%s' (%s differs): "
                             "derive it from the scene with dem_scene_derive",
                             s->name, field);
    return DEM_OK;
}

static double pour_area(const struct dem_scene *s)
{
    switch (s->container.kind) {
    case DEM_CONTAINER_CYLINDER:
        return M_PI * s->container.radius * s->container.radius;
    case DEM_CONTAINER_BOX:
        return s->container.size_x * s->container.size_y;
    case DEM_CONTAINER_BOWL: {
        double r = s->container.bowl_radius;
        return M_PI * r * r;
    }
    case DEM_CONTAINER_FLOOR:
        return INFINITY;
    }
    return 0;
}

/* The key a derived timestep comes from: dt if given, else k_n if given, else the auto rule's
 * inputs (v_max, overlap and steps_per_contact as given, else the particle diameter). */
static const char *dt_culprit(const struct load_ctx *c)
{
    const struct dem_scene *s = c->s;
    if (s->numerics.dt > 0)
        return "dt";
    if (s->numerics.k_n > 0)
        return "k_n";
    static const char *const rule[] = {"steps_per_contact", "v_max", "overlap", NULL};
    for (int i = 0; rule[i]; i++)
        if (was_set(c, "numerics", rule[i]))
            return rule[i];
    return NULL;
}

static void add_culprit_error(struct load_ctx *c, const char *section, const char *key,
                              const char *what)
{
    if (!key) {
        section = "particles";
        key = "diameter";
    }
    add_error(c, line_of(c, section, key), section, key, "%s", what);
}

/* The derived numbers (masses, k_n, k_t, dt, the shaking, the steps a cycle, the pour and the
 * run take) checked like inputs, naming the key they come from. Returns the number of errors. */
static int derived_checks(struct load_ctx *c, double a_g)
{
    const struct dem_scene *s = c->s;
    int before = c->n_errors;
    char m[400];
    if (!isfinite(a_g) || !(a_g > 0)) {
        add_error(c, line_of(c, "gravity", "kind"), "gravity", NULL,
                  "the gravity magnitude is %g cm s^-2: it must be finite and > 0", a_g);
        return c->n_errors - before;
    }
    double ms = small_mass(s);
    if (!(isnormal(ms) && ms > 0)) {
        snprintf(m, sizeof m, "a small particle's mass is %g g (diameter %g cm, density %g g cm^-3): "
                 "it must be a finite, normal number", ms, s->particles.diameter,
                 s->particles.density);
        add_culprit_error(c, "particles",
                          was_set(c, "particles", "density") &&
                                  !was_set(c, "particles", "diameter") ? "density" : "diameter",
                          m);
        return c->n_errors - before;
    }
    if (s->intruder.count) {
        double r = 0.5 * s->intruder.diameter;
        double mi = 4.0 / 3.0 * M_PI * r * r * r * s->intruder.density;
        if (!(isnormal(mi) && mi > 0)) {
            snprintf(m, sizeof m, "the intruder's mass is %g g: it must be a finite, normal number",
                     mi);
            add_culprit_error(c, "intruder", "diameter", m);
            return c->n_errors - before;
        }
    }
    struct dem_scene_derived d;
    enum dem_status st = dem_scene_derive(s, a_g, &d, NULL);
    (void)st; /* the fields are checked one by one below */
    if (!(isfinite(d.k_n) && d.k_n > 0)) {
        snprintf(m, sizeof m, "k_n = %g g s^-2 (derived): it must be finite and > 0", d.k_n);
        add_culprit_error(c, "numerics", s->numerics.k_n > 0 ? "k_n" : dt_culprit(c), m);
    } else if (!(isfinite(d.k_t) && d.k_t > 0)) {
        snprintf(m, sizeof m, "k_t = %g g s^-2 (derived): it must be finite and > 0", d.k_t);
        add_culprit_error(c, "numerics", s->numerics.k_t > 0 ? "k_t" : "k_n", m);
    } else if (!(isfinite(d.dt) && d.dt > 0)) {
        snprintf(m, sizeof m, "dt = %g s (derived): it must be finite and > 0", d.dt);
        add_culprit_error(c, "numerics", dt_culprit(c), m);
    } else if (!(isfinite(d.omega) && d.omega > 0 && isfinite(d.period) && d.period > 0)) {
        snprintf(m, sizeof m, "omega = %g rad/s (derived): it must be finite and > 0", d.omega);
        add_culprit_error(c, "shaking", s->shaking.omega > 0 ? "omega" : "omega_ratio", m);
    } else if (!isfinite(d.amplitude)) {
        snprintf(m, sizeof m, "A = %g cm (derived): it must be finite", d.amplitude);
        add_culprit_error(c, "shaking", s->shaking.amplitude > 0 ? "amplitude" : "amplitude_ratio",
                          m);
    }
    if (c->n_errors > before)
        return c->n_errors - before;
    double per_cycle = d.period / d.dt;
    if (!(per_cycle <= DEM_SCENE_MAX_STEPS_PER_CYCLE)) {
        snprintf(m, sizeof m, "a shaking cycle would take %.3g steps (period %g s, dt %g s); at "
                 "most %.0e", per_cycle, d.period, d.dt, DEM_SCENE_MAX_STEPS_PER_CYCLE);
        const char *k = dt_culprit(c);
        add_culprit_error(c, k ? "numerics" : "shaking", k ? k : (s->shaking.omega > 0 ? "omega"
                                                                  : "omega_ratio"), m);
        return c->n_errors - before;
    }
    double t_max = s->pour.max_time > 0 ? s->pour.max_time
                                        : 10 * sqrt(2 * s->pour.z_max / a_g);
    if (!(t_max / d.dt <= DEM_SCENE_MAX_STEPS)) {
        snprintf(m, sizeof m, "the pour could take %.3g steps (max_time %g s, dt %g s); at most "
                 "%.0e", t_max / d.dt, t_max, d.dt, DEM_SCENE_MAX_STEPS);
        if (s->pour.max_time > 0)
            add_culprit_error(c, "pour", "max_time", m);
        else if (dt_culprit(c))
            add_culprit_error(c, "numerics", dt_culprit(c), m);
        else
            add_culprit_error(c, "pour", "z_max", m);
    }
    if (!(s->stop.cycles * per_cycle <= DEM_SCENE_MAX_STEPS)) {
        snprintf(m, sizeof m, "%g cycles would take %.3g steps; at most %.0e", s->stop.cycles,
                 s->stop.cycles * per_cycle, DEM_SCENE_MAX_STEPS);
        add_culprit_error(c, "stop", "cycles", m);
    }
    if (!(s->output.snapshot_every * per_cycle <= DEM_SCENE_MAX_STEPS)) {
        snprintf(m, sizeof m, "%g cycles between snapshots would be %.3g steps; at most %.0e",
                 s->output.snapshot_every, s->output.snapshot_every * per_cycle,
                 DEM_SCENE_MAX_STEPS);
        add_culprit_error(c, "output", "snapshot_every", m);
    }
    if (!(s->shaking.ramp_cycles * per_cycle <= DEM_SCENE_MAX_STEPS)) {
        snprintf(m, sizeof m, "a ramp of %g cycles would be %.3g steps; at most %.0e",
                 s->shaking.ramp_cycles, s->shaking.ramp_cycles * per_cycle, DEM_SCENE_MAX_STEPS);
        add_culprit_error(c, "shaking", "ramp_cycles", m);
    }
    return c->n_errors - before;
}

/* Sizes the grids must index: the neighbour skin against the particle size (a skin of many
 * diameters puts far-away pairs in the list, all of them at its extreme), and the pour's
 * placement grid (cells of the largest diameter over the footprint and z_max), which must
 * stay below DEM_POUR_MAX_CELLS. */
static void size_checks(struct load_ctx *c)
{
    const struct dem_scene *s = c->s;
    double ds = s->particles.diameter, dmax = ds + 4 * s->particles.diameter_sigma;
    double dl = s->intruder.count ? s->intruder.diameter : 0;
    double cell = fmax(dmax, dl);
    if (s->gravity.kind == DEM_SCENE_GRAVITY_VECTOR && !isfinite(dem_scene_gravity_magnitude(s)))
        add_error(c, line_of(c, "gravity", "vector"), "gravity", "vector",
                  "its magnitude overflows (%g cm s^-2)", dem_scene_gravity_magnitude(s));
    if (s->gravity.kind == DEM_SCENE_GRAVITY_SCHEDULE) {
        /* the bed is poured in the first segment's gravity (dem_pour) */
        struct dem_gravity g = {0};
        char msg[DEM_ERRLEN];
        double a_g = dem_scene_gravity_magnitude(s);
        if (!parse_schedule(s->gravity.schedule, &g, msg, sizeof msg) &&
            !(isfinite(a_g) && a_g > 0))
            add_error(c, line_of(c, "gravity", "schedule"), "gravity", "schedule",
                      "the first segment's gravity (%g cm s^-2) must be finite and > 0: the bed "
                      "is poured in it", a_g);
    }
    if (s->numerics.skin > ds)
        add_error(c, line_of(c, "numerics", "skin"), "numerics", "skin",
                  "%g cm is larger than the small particles' diameter (%g cm); the neighbour "
                  "list would hold distant pairs (auto = 0.1 small radius)",
                  s->numerics.skin, ds);
    const char *kx = "radius", *ky = "radius";
    double hx = s->container.radius, hy = hx;
    if (s->container.kind == DEM_CONTAINER_BOWL) {
        kx = ky = "bowl_radius";
        hx = hy = s->container.bowl_radius;
    } else if (s->container.kind == DEM_CONTAINER_BOX || s->container.kind == DEM_CONTAINER_FLOOR) {
        kx = "size_x";
        ky = "size_y";
        hx = 0.5 * s->container.size_x;
        hy = 0.5 * s->container.size_y;
    }
    double n[3] = {ceil(2 * hx / cell) + 1, ceil(2 * hy / cell) + 1,
                   ceil((s->pour.z_max + cell) / cell) + 1};
    double total = n[0] * n[1] * n[2];
    if (!(total <= DEM_POUR_MAX_CELLS)) {
        int k = n[0] >= n[1] && n[0] >= n[2] ? 0 : (n[1] >= n[2] ? 1 : 2);
        const char *sec = k < 2 ? "container" : "pour", *key = k == 0 ? kx : (k == 1 ? ky : "z_max");
        add_error(c, line_of(c, sec, key), sec, key,
                  "too large for %g cm particles: the pour's grid would need %.3g cells "
                  "(%.3g x %.3g x %.3g); at most %.3g",
                  cell, total, n[0], n[1], n[2], (double)DEM_POUR_MAX_CELLS);
    }
}

/* Is the scene's dt below the stability bound of its stiffest, lightest pair in gravity a_g? */
static void check_dt(struct load_ctx *c, double a_g)
{
    const struct dem_scene *s = c->s;
    double ds = s->particles.diameter;
    struct dem_scene_derived d;
    if (derived_checks(c, a_g) || dem_scene_derive(s, a_g, &d, NULL) != DEM_OK)
        return;
    double m_min = small_mass(s) *
                   pow(fmax(ds - 4 * s->particles.diameter_sigma, 0.5 * ds) / ds, 3);
    /* the contacts as the run configures them (the walls use the particles' springs), mixed by
     * the engine's rule; the particle pair's springs and reduced mass with the lower eps of the
     * two contacts: a bound at or below the engine's own (dem_world_start's, per pair) */
    struct dem_material mp = s->material, mw = s->wall_material;
    mp.k_n = d.k_n;
    mp.k_t = d.k_t;
    mw.k_n = mw.k_t = 0;
    const struct dem_material pp = dem_material_mix(&mp, &mp), pw = dem_material_wall_mix(&mp, &mw);
    double eps = fmin(pp.eps_n, pw.eps_n);
    double bound = dem_stability_bound(pp.k_n, pp.k_t, 0.5 * m_min, eps);
    if (d.dt > bound)
        add_error(c, line_of(c, "numerics", "dt"), "numerics",
                  was_set(c, "numerics", "dt") || s->numerics.dt > 0 ? "dt" : "steps_per_contact",
                  "dt = %.6g s is above the stability bound %.6g s of the stiffest, lightest pair "
                  "(k = %.6g g s^-2)",
                  d.dt, bound, fmax(pp.k_n, 3.5 * pp.k_t));
}

enum dem_status dem_scene_check_numerics(const struct dem_scene *s, double a_g, const char *name,
                                         struct dem_error *err)
{
    struct load_ctx c = {.s = (struct dem_scene *)s, .name = name, .err = err};
    dem_error_clear(err);
    check_dt(&c, a_g);
    return c.n_errors ? DEM_ERR_INVALID : DEM_OK;
}

static void cross_checks(struct load_ctx *c)
{
    const struct dem_scene *s = c->s;
    size_checks(c);
    double ds = s->particles.diameter, dmax = ds + 4 * s->particles.diameter_sigma;
    double dl = s->intruder.count ? s->intruder.diameter : 0;
    double dbig = fmax(dmax, dl);
    if (s->particles.diameter_sigma > 0.25 * ds)
        add_error(c, line_of(c, "particles", "diameter_sigma"), "particles", "diameter_sigma",
                  "must be at most a quarter of the diameter (%g cm), got %g cm", 0.25 * ds,
                  s->particles.diameter_sigma);
    switch (s->container.kind) {
    case DEM_CONTAINER_CYLINDER:
        if (dbig >= 2 * s->container.radius)
            add_error(c, line_of(c, "container", "radius"), "container", "radius",
                      "a %g cm particle cannot fit a cylinder of radius %g cm", dbig,
                      s->container.radius);
        break;
    case DEM_CONTAINER_BOX:
        if (dbig >= fmin(s->container.size_x, s->container.size_y))
            add_error(c, line_of(c, "container", "size_x"), "container", "size_x",
                      "a %g cm particle cannot fit a %g x %g cm box", dbig, s->container.size_x,
                      s->container.size_y);
        break;
    case DEM_CONTAINER_BOWL:
        if (dbig >= s->container.bowl_radius)
            add_error(c, line_of(c, "container", "bowl_radius"), "container", "bowl_radius",
                      "a %g cm particle cannot fit a bowl of radius %g cm", dbig,
                      s->container.bowl_radius);
        if (s->container.bowl_cap <= -s->container.bowl_radius + dbig)
            add_error(c, line_of(c, "container", "bowl_cap"), "container", "bowl_cap",
                      "the bowl is too shallow for a %g cm particle", dbig);
        break;
    case DEM_CONTAINER_FLOOR:
        break;
    }
    if (s->pour.z_max <= s->pour.z_min)
        add_error(c, line_of(c, "pour", "z_max"), "pour", "z_max",
                  "must be above z_min (%g cm), got %g cm", s->pour.z_min, s->pour.z_max);
    else if (s->pour.z_min < dl + 0.5 * dmax)
        add_error(c, line_of(c, "pour", "z_min"), "pour", "z_min",
                  "must leave room above the %g cm intruder on the floor: at least %g cm, got "
                  "%g cm",
                  dl, dl + 0.5 * dmax, s->pour.z_min);
    else {
        /* random sequential placement jams near 30 % of space; demand <= 25 % */
        double area = pour_area(s);
        double vol = (double)s->particles.count * M_PI / 6 * dmax * dmax * dmax;
        double region = area * (s->pour.z_max - s->pour.z_min);
        if (vol > 0.25 * region)
            add_error(c, line_of(c, "particles", "count"), "particles", "count",
                      "%llu particles of %g cm cannot be placed without overlap in the pour "
                      "region (they fill %.0f %% of it; at most 25 %%): raise [pour] z_max",
                      (unsigned long long)s->particles.count, ds, 100 * vol / region);
    }
    if (s->gravity.kind == DEM_SCENE_GRAVITY_BODY && !s->gravity.body[0])
        add_error(c, line_of(c, "gravity", "kind"), "gravity", "body",
                  "kind = body needs a body name");
    if (s->gravity.kind == DEM_SCENE_GRAVITY_SCHEDULE) {
        struct dem_gravity g = {0};
        char msg[DEM_ERRLEN];
        if (parse_schedule(s->gravity.schedule, &g, msg, sizeof msg))
            add_error(c, line_of(c, "gravity", "schedule"), "gravity", "schedule", "%s", msg);
    }
    if (s->gravity.kind == DEM_SCENE_GRAVITY_JOLT_VERTICAL ||
        s->gravity.kind == DEM_SCENE_GRAVITY_JOLT_RANDOM) {
        if (s->gravity.on_max < s->gravity.on_min)
            add_error(c, line_of(c, "gravity", "on_max"), "gravity", "on_max",
                      "must be >= on_min (%g s)", s->gravity.on_min);
        if (s->gravity.break_max < s->gravity.break_min)
            add_error(c, line_of(c, "gravity", "break_max"), "gravity", "break_max",
                      "must be >= break_min (%g s)", s->gravity.break_min);
        if (s->gravity.kind == DEM_SCENE_GRAVITY_JOLT_VERTICAL &&
            2 * s->gravity.ramp > s->gravity.on_min)
            add_error(c, line_of(c, "gravity", "ramp"), "gravity", "ramp",
                      "the flip ramp (%g s) must fit twice in on_min (%g s)", s->gravity.ramp,
                      s->gravity.on_min);
    }
    if (s->gravity.kind == DEM_SCENE_GRAVITY_VECTOR && dem_scene_gravity_magnitude(s) == 0)
        add_error(c, line_of(c, "gravity", "vector"), "gravity", "vector",
                  "zero gravity cannot pour a bed");
    /* timestep stability (only when a_g is known here; a body is checked by the caller) */
    double a_g = dem_scene_gravity_magnitude(s);
    if (isfinite(a_g) && a_g > 0)
        check_dt(c, a_g);
}

enum dem_status dem_scene_validate(const struct dem_scene *s, const char *name,
                                   struct dem_error *err)
{
    struct load_ctx c = {.s = (struct dem_scene *)s, .name = name, .err = err};
    dem_error_clear(err);
    char msg[512];
    char v[DEM_TEXT_LEN];
    for (size_t i = 0; i < N_KEYS; i++) {
        struct dem_scene tmp = *s;
        format_value(&keys[i], s, v, sizeof v);
        if (parse_value(&keys[i], v, &tmp, msg, sizeof msg))
            add_error(&c, 0, keys[i].section, keys[i].key, "%s", msg);
    }
    if (!c.n_errors)
        cross_checks(&c);
    return c.n_errors ? DEM_ERR_INVALID : DEM_OK;
}

/* -------------------------------------------------------------- engine config ----- */

enum dem_status dem_scene_config(const struct dem_scene *s, const struct dem_scene_derived *d,
                                 struct dem_config *cfg, struct dem_error *err)
{
    dem_config_init(cfg);
    cfg->dt = d->dt;
    cfg->skin = s->numerics.skin;
    cfg->n_threads = (int)s->numerics.threads;
    cfg->n_materials = 2;
    cfg->materials[0] = s->material;
    cfg->materials[0].k_n = d->k_n;
    cfg->materials[0].k_t = d->k_t;
    cfg->materials[1] = s->wall_material;
    cfg->materials[1].k_n = 0; /* walls use the particles' springs */
    cfg->materials[1].k_t = 0;
    struct dem_motion still = {.kind = DEM_MOTION_STATIC, .direction = {0, 0, 1}};
    struct dem_wall floor = {.kind = DEM_WALL_PLANE, .normal = {0, 0, 1}, .material = 1,
                             .motion = still};
    size_t n = 0;
    switch (s->container.kind) {
    case DEM_CONTAINER_CYLINDER:
        cfg->walls[n++] = floor;
        cfg->walls[n++] = (struct dem_wall){.kind = DEM_WALL_CYLINDER, .normal = {0, 0, 1},
                                            .radius = s->container.radius, .material = 1,
                                            .motion = still};
        break;
    case DEM_CONTAINER_BOX: {
        cfg->walls[n++] = floor;
        double hx = 0.5 * s->container.size_x, hy = 0.5 * s->container.size_y;
        const double side[4][6] = {{-hx, 0, 0, 1, 0, 0}, {hx, 0, 0, -1, 0, 0},
                                   {0, -hy, 0, 0, 1, 0}, {0, hy, 0, 0, -1, 0}};
        for (int i = 0; i < 4; i++)
            cfg->walls[n++] = (struct dem_wall){
                .kind = DEM_WALL_PLANE, .point = {side[i][0], side[i][1], side[i][2]},
                .normal = {side[i][3], side[i][4], side[i][5]}, .material = 1, .motion = still};
        break;
    }
    case DEM_CONTAINER_BOWL:
        cfg->walls[n++] = (struct dem_wall){.kind = DEM_WALL_BOWL,
                                            .point = {0, 0, s->container.bowl_radius},
                                            .normal = {0, 0, 1},
                                            .radius = s->container.bowl_radius,
                                            .cap = s->container.bowl_cap, .material = 1,
                                            .motion = still};
        break;
    case DEM_CONTAINER_FLOOR:
        cfg->walls[n++] = floor;
        break;
    }
    cfg->n_walls = n;
    struct dem_gravity *g = &cfg->gravity;
    memset(g, 0, sizeof *g);
    g->seed = s->seed;
    switch (s->gravity.kind) {
    case DEM_SCENE_GRAVITY_VECTOR:
        g->kind = DEM_GRAVITY_CONSTANT;
        memcpy(g->g, s->gravity.vector, sizeof g->g);
        break;
    case DEM_SCENE_GRAVITY_BODY:
        g->kind = DEM_GRAVITY_CONSTANT;
        g->g[2] = -d->a_g;
        break;
    case DEM_SCENE_GRAVITY_SCHEDULE: {
        char msg[DEM_ERRLEN];
        if (parse_schedule(s->gravity.schedule, g, msg, sizeof msg)) {
            return dem_error_set(err, DEM_ERR_INVALID, "[gravity] schedule: %s\n", msg);
        }
        break;
    }
    case DEM_SCENE_GRAVITY_JOLT_VERTICAL:
    case DEM_SCENE_GRAVITY_JOLT_RANDOM:
        g->kind = s->gravity.kind == DEM_SCENE_GRAVITY_JOLT_VERTICAL ? DEM_GRAVITY_JOLT_VERTICAL
                                                                      : DEM_GRAVITY_JOLT_RANDOM;
        g->g[2] = -s->gravity.magnitude;
        g->on_min = s->gravity.on_min;
        g->on_max = s->gravity.on_max;
        g->break_min = s->gravity.break_min;
        g->break_max = s->gravity.break_max;
        g->ramp = s->gravity.ramp;
        break;
    }
    return DEM_OK;
}
