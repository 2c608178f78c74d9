/* SPDX-License-Identifier: MIT
 * seismic: bodies (asteroids, moons, planets) as data, and what follows from their size and mass.
 *
 *   R  by rule: mean of the semi-axes (a+b+c)/6, volume-equivalent (abc)^(1/3)/2, or given
 *   a_g   = G M / R²                 surface gravity of a sphere of radius R
 *   v_esc = sqrt(2 G M / R)          (M14 §3.5: 16.5 cm/s Itokawa, 9.71 m/s Eros with the
 *                                     mean-semi-axis R; physics.md §10.5)
 *   V     = π a b c / 6 (ellipsoid with full axes a, b, c) or (4/3) π R³
 * Bodies come from data/bodies.csv (with sources), a user file of the same columns, or a
 * "key=value,..." specification given on the command line. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "seismic_internal.h"

static const char *const rule_names[] = {"mean_semiaxes", "volume_equivalent", "given"};

const char *seismic_radius_rule_name(enum seismic_radius_rule rule)
{
    if ((unsigned)rule < sizeof rule_names / sizeof rule_names[0])
        return rule_names[rule];
    return "unknown";
}

enum seismic_status seismic_radius_rule_parse(const char *text, enum seismic_radius_rule *rule,
                                              struct dem_error *err)
{
    for (unsigned i = 0; i < sizeof rule_names / sizeof rule_names[0]; i++)
        if (seismic_streq_ci(text, rule_names[i])) {
            *rule = (enum seismic_radius_rule)i;
            return SEISMIC_OK;
        }
    return seismic_fail(err, SEISMIC_ERR_PARSE,
                        "unknown radius rule '%s' (use mean_semiaxes, volume_equivalent or given)",
                        text);
}

static int is_status(const char *s)
{
    return !strcmp(s, "CONFIRMED") || !strcmp(s, "INFERRED") || !strcmp(s, "UNCONFIRMED");
}

static int has_axes(const struct seismic_body *b)
{
    return b->a > 0 && b->b > 0 && b->c > 0;
}

static int valid_key(const char *k)
{
    if (!*k)
        return 0;
    for (; *k; k++)
        if (!(islower((unsigned char)*k) || isdigit((unsigned char)*k) || *k == '-' ||
              *k == '_'))
            return 0;
    return 1;
}

enum seismic_status seismic_body_validate(const struct seismic_body *b, struct dem_error *err)
{
    const char *who = b->key[0] ? b->key : "body";
    if (!valid_key(b->key))
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "body key '%s' must be non-empty lower-case letters, digits, '-' "
                            "or '_'",
                            b->key);
    double ax[3] = {b->a, b->b, b->c};
    const char *axn[3] = {"a", "b", "c"};
    for (int i = 0; i < 3; i++)
        if (!isfinite(ax[i]) || ax[i] < 0)
            return seismic_fail(err, SEISMIC_ERR_INVALID,
                                "%s: axis %s must be a positive length in cm, got %g", who,
                                axn[i], ax[i]);
    int n_axes = (b->a > 0) + (b->b > 0) + (b->c > 0);
    if (n_axes != 0 && n_axes != 3)
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "%s: give all three axes a, b, c or none (got %d)", who, n_axes);
    if (!isfinite(b->radius) || b->radius < 0)
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "%s: radius must be a positive length in cm, got %g", who, b->radius);
    switch (b->rule) {
    case SEISMIC_RADIUS_MEAN_SEMIAXES:
    case SEISMIC_RADIUS_VOLUME_EQUIVALENT:
        if (!has_axes(b))
            return seismic_fail(err, SEISMIC_ERR_INVALID,
                                "%s: radius rule %s needs the three axes a, b, c", who,
                                seismic_radius_rule_name(b->rule));
        break;
    case SEISMIC_RADIUS_GIVEN:
        if (!(b->radius > 0))
            return seismic_fail(err, SEISMIC_ERR_INVALID,
                                "%s: radius rule 'given' needs a radius > 0", who);
        break;
    default:
        return seismic_fail(err, SEISMIC_ERR_INVALID, "%s: unknown radius rule", who);
    }
    if (!isfinite(b->mass) || !(b->mass > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID, "%s: mass must be > 0 g, got %g", who,
                            b->mass);
    if (!isfinite(b->density) || !(b->density > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "%s: density must be > 0 g/cm^3, got %g", who, b->density);
    if (b->status[0] && !is_status(b->status))
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "%s: status must be CONFIRMED, INFERRED or UNCONFIRMED, got '%s'",
                            who, b->status);
    return SEISMIC_OK;
}

double seismic_body_radius(const struct seismic_body *b)
{
    switch (b->rule) {
    case SEISMIC_RADIUS_MEAN_SEMIAXES:
        return (b->a + b->b + b->c) / 6.0;
    case SEISMIC_RADIUS_VOLUME_EQUIVALENT:
        return 0.5 * cbrt(b->a * b->b * b->c);
    case SEISMIC_RADIUS_GIVEN:
    default:
        return b->radius;
    }
}

double seismic_body_volume(const struct seismic_body *b)
{
    if (has_axes(b))
        return SEISMIC_PI * b->a * b->b * b->c / 6.0;
    return 4.0 / 3.0 * SEISMIC_PI * b->radius * b->radius * b->radius;
}

double seismic_body_gravity(const struct seismic_body *b)
{
    double r = seismic_body_radius(b);
    return SEISMIC_G_CGS * b->mass / (r * r);
}

double seismic_body_escape_speed(const struct seismic_body *b)
{
    return sqrt(2.0 * SEISMIC_G_CGS * b->mass / seismic_body_radius(b));
}

double seismic_body_shortest_semiaxis(const struct seismic_body *b)
{
    if (has_axes(b)) {
        double m = b->a < b->b ? b->a : b->b;
        return 0.5 * (m < b->c ? m : b->c);
    }
    return b->radius;
}

/* ---- tables ---- */

void seismic_bodies_free(struct seismic_bodies *t)
{
    if (!t)
        return;
    free(t->bodies);
    memset(t, 0, sizeof *t);
}

enum seismic_status seismic_bodies_add(struct seismic_bodies *t, const struct seismic_body *b,
                                       struct dem_error *err)
{
    enum seismic_status st = seismic_body_validate(b, err);
    if (st != SEISMIC_OK)
        return st;
    for (size_t i = 0; i < t->n_bodies; i++)
        if (seismic_streq_ci(t->bodies[i].key, b->key))
            return seismic_fail(err, SEISMIC_ERR_INVALID, "body '%s' is defined twice", b->key);
    if (t->n_bodies == t->cap_bodies) {
        size_t cap = t->cap_bodies ? 2 * t->cap_bodies : 8;
        struct seismic_body *nb = realloc(t->bodies, cap * sizeof *nb);
        if (!nb)
            return seismic_fail(err, SEISMIC_ERR_NOMEM, "out of memory");
        t->bodies = nb;
        t->cap_bodies = cap;
    }
    t->bodies[t->n_bodies++] = *b;
    return SEISMIC_OK;
}

enum {
    COL_KEY,
    COL_NAME,
    COL_A,
    COL_B,
    COL_C,
    COL_RADIUS,
    COL_RULE,
    COL_MASS,
    COL_DENSITY,
    COL_STATUS,
    COL_SOURCE,
    COL_NOTE, /* optional */
    N_COLS
};
static const char *const body_cols[N_COLS] = {
    "key",    "name",   "a_cm", "b_cm", "c_cm", "radius_cm", "radius_rule", "mass_g", "density_g_cm3",
    "status", "source", "note"};

enum seismic_status seismic_bodies_load(struct seismic_bodies *t, const char *path,
                                        struct dem_error *err)
{
    struct seismic_csv csv;
    enum seismic_status st = seismic_csv_read(&csv, path, body_cols, N_COLS, COL_NOTE, err);
    if (st != SEISMIC_OK)
        return st;
    size_t n0 = t->n_bodies;
    for (size_t r = 0; r < csv.n_rows; r++) {
        struct seismic_body b;
        memset(&b, 0, sizeof b);
        if ((st = seismic_csv_text(&csv, r, COL_KEY, b.key, sizeof b.key, 1, err)) ||
            (st = seismic_csv_text(&csv, r, COL_NAME, b.name, sizeof b.name, 1, err)) ||
            (st = seismic_csv_text(&csv, r, COL_STATUS, b.status, sizeof b.status, 1, err)) ||
            (st = seismic_csv_text(&csv, r, COL_SOURCE, b.source, sizeof b.source, 1, err)) ||
            (st = seismic_csv_text(&csv, r, COL_NOTE, b.note, sizeof b.note, 0, err)))
            goto fail;
        if (!valid_key(b.key)) {
            st = seismic_csv_fail(&csv, r, COL_KEY, err, SEISMIC_ERR_PARSE,
                                  "'%s' is not a key (lower-case letters, digits, '-', '_')",
                                  b.key);
            goto fail;
        }
        double *num[] = {&b.a, &b.b, &b.c, &b.radius, &b.mass, &b.density};
        size_t numcol[] = {COL_A, COL_B, COL_C, COL_RADIUS, COL_MASS, COL_DENSITY};
        for (size_t k = 0; k < 6; k++) {
            int present;
            st = seismic_csv_number(&csv, r, numcol[k], numcol[k] < COL_MASS, num[k], &present,
                                    err);
            if (st != SEISMIC_OK)
                goto fail;
            if (present && !(*num[k] > 0)) {
                st = seismic_csv_fail(&csv, r, numcol[k], err, SEISMIC_ERR_PARSE,
                                      "must be > 0, got %g", *num[k]);
                goto fail;
            }
        }
        struct dem_error rule_err = {0};
        if (seismic_radius_rule_parse(seismic_csv_get(&csv, r, COL_RULE), &b.rule, &rule_err)) {
            st =
                seismic_csv_fail(&csv, r, COL_RULE, err, SEISMIC_ERR_PARSE, "%s", rule_err.message);
            goto fail;
        }
        if (!is_status(b.status)) {
            st = seismic_csv_fail(&csv, r, COL_STATUS, err, SEISMIC_ERR_PARSE,
                                  "must be CONFIRMED, INFERRED or UNCONFIRMED, got '%s'",
                                  b.status);
            goto fail;
        }
        struct dem_error why = {0};
        st = seismic_bodies_add(t, &b, &why);
        if (st != SEISMIC_OK) {
            st = seismic_fail(err, st, "%s:%zu: %s", path, csv.row_line[r], why.message);
            goto fail;
        }
    }
    seismic_csv_free(&csv);
    return SEISMIC_OK;
fail:
    t->n_bodies = n0;
    seismic_csv_free(&csv);
    return st;
}

enum seismic_status seismic_bodies_find(const struct seismic_bodies *t, const char *name,
                                        const struct seismic_body **body, struct dem_error *err)
{
    for (size_t i = 0; i < t->n_bodies; i++)
        if (seismic_streq_ci(t->bodies[i].key, name) || seismic_streq_ci(t->bodies[i].name, name)) {
            *body = &t->bodies[i];
            return SEISMIC_OK;
        }
    char known[SEISMIC_ERR_LEN / 2] = "";
    for (size_t i = 0; i < t->n_bodies; i++) {
        size_t used = strlen(known);
        snprintf(known + used, sizeof known - used, "%s%s", i ? ", " : "", t->bodies[i].key);
    }
    return seismic_fail(err, SEISMIC_ERR_NOT_FOUND, "unknown body '%s' (known bodies: %s)", name,
                        t->n_bodies ? known : "none loaded");
}

/* ---- "key=value,..." specifications ---- */

struct unit_key {
    const char *key;
    int field; /* 0 a, 1 b, 2 c, 3 radius, 4 mass, 5 density */
    double scale; /* to CGS */
};

static const struct unit_key unit_keys[] = {
    {"a_cm", 0, 1.0},       {"a_m", 0, 1e2},        {"a_km", 0, 1e5},
    {"b_cm", 1, 1.0},       {"b_m", 1, 1e2},        {"b_km", 1, 1e5},
    {"c_cm", 2, 1.0},       {"c_m", 2, 1e2},        {"c_km", 2, 1e5},
    {"radius_cm", 3, 1.0},  {"radius_m", 3, 1e2},   {"radius_km", 3, 1e5},
    {"mass_g", 4, 1.0},     {"mass_kg", 4, 1e3},    {"density_g_cm3", 5, 1.0},
};

enum seismic_status seismic_body_parse(const char *spec, struct seismic_body *b,
                                       struct dem_error *err)
{
    memset(b, 0, sizeof *b);
    char buf[2048];
    if (seismic_copy(buf, sizeof buf, spec))
        return seismic_fail(err, SEISMIC_ERR_PARSE, "body specification too long");
    int seen[6] = {0}, have_rule = 0, have_name = 0;
    double *field[6] = {&b->a, &b->b, &b->c, &b->radius, &b->mass, &b->density};
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        while (*tok == ' ')
            tok++;
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok)
            return seismic_fail(err, SEISMIC_ERR_PARSE,
                                "body '%s': '%s' is not key=value (keys: name, a_m, b_m, c_m, "
                                "radius_m, mass_kg, density_g_cm3, rule; lengths also _cm or "
                                "_km, mass also mass_g)",
                                spec, tok);
        *eq = '\0';
        const char *key = tok, *val = eq + 1;
        if (!strcmp(key, "name")) {
            if (!*val || seismic_copy(b->name, sizeof b->name, val))
                return seismic_fail(err, SEISMIC_ERR_PARSE,
                                    "body name must be 1 to %zu characters",
                                    sizeof b->name - 1);
            have_name = 1;
            continue;
        }
        if (!strcmp(key, "rule")) {
            enum seismic_status st = seismic_radius_rule_parse(val, &b->rule, err);
            if (st != SEISMIC_OK)
                return st;
            have_rule = 1;
            continue;
        }
        size_t k;
        for (k = 0; k < sizeof unit_keys / sizeof unit_keys[0]; k++)
            if (!strcmp(key, unit_keys[k].key))
                break;
        if (k == sizeof unit_keys / sizeof unit_keys[0])
            return seismic_fail(err, SEISMIC_ERR_PARSE,
                                "body: unknown key '%s' (keys: name, a_m, b_m, c_m, radius_m, "
                                "mass_kg, density_g_cm3, rule; lengths also _cm or _km, mass "
                                "also mass_g)",
                                key);
        double v;
        if (!seismic_parse_double(val, &v))
            return seismic_fail(err, SEISMIC_ERR_PARSE, "body: %s: expected a number, got '%s'",
                                key, val);
        if (!(v > 0))
            return seismic_fail(err, SEISMIC_ERR_INVALID, "body: %s must be > 0, got %g", key, v);
        int f = unit_keys[k].field;
        if (seen[f])
            return seismic_fail(err, SEISMIC_ERR_PARSE, "body: '%s' given twice", key);
        seen[f] = 1;
        *field[f] = v * unit_keys[k].scale;
    }
    if (!have_name)
        return seismic_fail(err, SEISMIC_ERR_PARSE, "body '%s': name=... is required", spec);
    /* The key: the name in lower case, spaces as '-'. */
    size_t j = 0;
    for (const char *p = b->name; *p && j + 1 < sizeof b->key; p++) {
        unsigned char c = (unsigned char)*p;
        b->key[j++] = isalnum(c) ? (char)tolower(c) : (c == '_' ? '_' : '-');
    }
    b->key[j] = '\0';
    if (!have_rule)
        b->rule = (seen[0] || seen[1] || seen[2]) && !seen[3] ? SEISMIC_RADIUS_MEAN_SEMIAXES
                                                              : SEISMIC_RADIUS_GIVEN;
    int n_axes = seen[0] + seen[1] + seen[2];
    if (n_axes != 0 && n_axes != 3)
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "body '%s': give all three axes a, b, c or none", b->name);
    if (!n_axes && !seen[3])
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "body '%s': give a size: radius_m=... or a_m=...,b_m=...,c_m=...",
                            b->name);
    if (!seen[4] && !seen[5])
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "body '%s': give mass_kg=... or density_g_cm3=... (or both)",
                            b->name);
    double vol = seismic_body_volume(b);
    if (!seen[4])
        b->mass = b->density * vol;
    if (!seen[5])
        b->density = b->mass / vol;
    seismic_copy(b->status, sizeof b->status, "UNCONFIRMED");
    seismic_format(b->source, sizeof b->source, "user-defined on the command line: %s", spec);
    return seismic_body_validate(b, err);
}
