/* SPDX-License-Identifier: MIT
 * Sweep plans: one descriptor table of plan keys ([plan] and [axis NAME] sections, read with
 * inih like the scenes), every problem reported at once as "FILE:LINE: [section] key: message",
 * and the expansion into runs. A run's scene is the base scene's INI text with the axis keys'
 * lines replaced, loaded back through the scene's own parser and validation (so a bad value
 * is reported exactly as `regolith run` would report it); its id is a hash of the formatted
 * scene (which holds the seed), so the same plan gives the same ids and a value added to an
 * axis adds runs without renaming the others. A run's bed is the base scene with only the
 * bed-defining axis keys (the scene descriptor table's flag, dem_scene_key.defines_bed) and the
 * gravity keys applied, poured once per seed and shared by every run that differs from it only
 * in material, shaking, stop or output keys. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "pipeline_util.h"
#include "sweep.h"

/* ------------------------------------------------------------------ the table ----- */

/* pipeline_parse_* messages start with "OPTION: "; the plan's error already names the key */
static const char *unkeyed(const char *e, const char *key)
{
    size_t n = strlen(key);
    return !strncmp(e, key, n) && e[n] == ':' && e[n + 1] == ' ' ? e + n + 2 : e;
}

enum sw_key_id {
    PK_NAME, PK_SCENE, PK_COMBINE, PK_SEEDS, PK_CYCLES, PK_STOP, PK_PERSIST, PK_CKPT, PK_SNAP, PK_RATE,
    PK_BEDS,
    AK_KEYS, AK_VALUES, N_PK
};

struct plan_key {
    const char *section, *key, *type, *def, *doc;
};

static const struct plan_key plan_keys[N_PK] = {
    [PK_NAME] = {"plan", "name", "string", "(required)",
                 "name of the sweep, written into every run's scene and the table"},
    [PK_SCENE] = {"plan", "scene", "path", "(required)",
                  "the base scene: a path relative to the plan file, or NAME for "
                  "data/scenes/NAME.ini"},
    [PK_COMBINE] = {"plan", "combine", "choice", "product",
                    "product (every combination of the axes) or zip (the i-th values together; "
                    "axes of equal length)"},
    [PK_SEEDS] = {"plan", "seeds", "seeds", "the scene's",
                  "seeds of every point: A..B, or a comma list (one bed per bed and seed)"},
    [PK_CYCLES] = {"plan", "cycles", "number", "the scene's", "[stop] cycles of every run"},
    [PK_STOP] = {"plan", "stop", "choice", "the scene's",
                 "cycles (run them all) or surfaced (stop once the intruder has surfaced)"},
    [PK_PERSIST] = {"plan", "persist", "integer", "the scene's",
                    "[stop] persist of every run: cycles in a row the surfacing test must hold"},
    [PK_CKPT] = {"plan", "checkpoint_minutes", "number", "5",
                 "[output] checkpoint_minutes of every run (0: only on SIGINT/SIGTERM)"},
    [PK_SNAP] = {"plan", "snapshots", "number", "0",
                 "[output] snapshot_every of every run, in cycles (0: no snapshots; the "
                 "convection measure needs them)"},
    [PK_RATE] = {"plan", "rate", "number", "5.2e7",
                 "particle-steps per CPU-second for `sweep plan`'s estimate (recorded: the "
                 "default run on one core)"},
    [PK_BEDS] = {"plan", "beds", "choice", "poured",
                 "poured (one pour per seed and bed-defining values) or rescaled (pour at the "
                 "base scene's gravity and springs, then dem_bed_rescale to each run's: M14's "
                 "scaling in other units)"},
    [AK_KEYS] = {"axis NAME", "keys", "list", "(required)",
                 "scene keys SECTION.KEY moved together (tied), e.g. material.eps_n, "
                 "material.eps_t"},
    [AK_VALUES] = {"axis NAME", "values", "list", "(required)",
                   "a comma list (numbers or words) or a range FIRST:LAST:STEP"},
};

void sw_print_keys(void)
{
    printf("%-10s %-20s %-8s %-12s %s\n", "section", "key", "type", "default", "meaning");
    for (int i = 0; i < N_PK; i++)
        printf("%-10s %-20s %-8s %-12s %s\n", plan_keys[i].section, plan_keys[i].key,
               plan_keys[i].type, plan_keys[i].def, plan_keys[i].doc);
}

/* ------------------------------------------------------------------ parsing ----- */

struct scene_key_row {
    char section[32], key[32];
    int bed, resc;
};

/* A [plan] value, an axis' value list (its lines joined) and its key list [characters, with
 * the NUL]; a longer one is an error naming the key. A scene line the plan rewrites ("key =
 * value", "seed = N") is cut to SW_REPL_LEN - 1 characters. */
#define SW_VALUES_LEN 4096
#define SW_KEYS_LEN 512
#define SW_REPL_LEN 256

struct load_ctx {
    struct sw_plan *p;
    const char *file;
    struct dem_error *err; /* every problem, one line each */
    int n_errors;
    int line[N_PK];                        /* [plan] keys: line given */
    int axis_keys_line[SW_MAX_AXES], axis_values_line[SW_MAX_AXES];
    char axis_keys[SW_MAX_AXES][SW_KEYS_LEN], axis_values[SW_MAX_AXES][SW_VALUES_LEN];
    struct scene_key_row rows[256];
    size_t n_rows;
};

__attribute__((format(printf, 5, 6))) static void add_error(struct load_ctx *c, int line,
                                                             const char *section,
                                                             const char *key, const char *fmt,
                                                             ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    dem_error_append(c->err, DEM_ERR_INVALID, "%s:%d: [%s]%s%s: %s\n", c->file, line, section,
                     key ? " " : "", key ? key : "", msg);
    c->n_errors++;
}

static int row_cb(void *ctx, const struct dem_scene_key *k)
{
    struct load_ctx *c = ctx;
    if (c->n_rows < sizeof c->rows / sizeof c->rows[0]) {
        struct scene_key_row *r = &c->rows[c->n_rows++];
        snprintf(r->section, sizeof r->section, "%s", k->section);
        snprintf(r->key, sizeof r->key, "%s", k->key);
        r->bed = k->defines_bed || !strcmp(k->section, "gravity");
        r->resc = !strcmp(k->section, "gravity") ||
                  (!strcmp(k->section, "numerics") &&
                   (!strcmp(k->key, "k_n") || !strcmp(k->key, "k_t") || !strcmp(k->key, "dt")));
    }
    return 0;
}

/* The next comma-separated field of *s (an empty one too, so that "0.5,,0.7" is refused), or
 * NULL after the last. */
static char *next_field(char **s)
{
    char *f = *s;
    if (!f)
        return NULL;
    char *e = strchr(f, ',');
    if (e)
        *e = '\0';
    *s = e ? e + 1 : NULL;
    return f;
}

/* Names and values become manifest fields, table columns and cells and file names: no control
 * characters (a TAB shifts the manifest) and no quotes (CSV). 0 ok, else 1 with the message in
 * msg. */
static int bad_text(const char *s, const char *also, char *msg, size_t len)
{
    const char *b = sw_text_bad(s, also);
    if (!b)
        return 0;
    char ch[8];
    sw_text_char(*b, ch);
    snprintf(msg, len, "%s at character %zu is not allowed here (no control characters%s)", ch,
             (size_t)(b - s) + 1, also && strchr(also, '"') ? " or quotes" : "");
    return 1;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

static void section_start(struct load_ctx *c, const char *section, int line)
{
    struct sw_plan *p = c->p;
    if (!strncmp(section, "axis ", 5)) {
        const char *an = section + 5;
        for (size_t a = 0; a < p->n_axes; a++)
            if (!strcmp(p->axes[a].name, an)) {
                add_error(c, line, section, NULL, "axis given twice (first on line %d)",
                          p->axes[a].line);
                return;
            }
        if (p->n_axes == SW_MAX_AXES) {
            add_error(c, line, section, NULL, "at most %d axes", SW_MAX_AXES);
            return;
        }
        char why[160];
        if (!*an || strlen(an) >= sizeof p->axes[0].name) {
            add_error(c, line, section, NULL, "an axis needs a name of 1-63 characters");
            return;
        }
        if (bad_text(an, "\"'", why, sizeof why)) {
            add_error(c, line, "axis ?", NULL, "the axis name: %s", why);
            return;
        }
        struct sw_axis *ax = &p->axes[p->n_axes++];
        snprintf(ax->name, sizeof ax->name, "%s", an);
        ax->line = line;
    } else if (strcmp(section, "plan")) {
        add_error(c, line, section, NULL,
                  "unknown section (a plan has [plan] and [axis NAME]; see `regolith sweep "
                  "--keys`)");
    }
}

static int continued_line; /* the current line is an indented continuation */

static int handler(void *user, const char *section, const char *name, const char *value,
                   int line)
{
    struct load_ctx *c = user;
    struct sw_plan *p = c->p;
    if (!name)
        return 1;
    if (!section[0]) {
        add_error(c, line, "", name, "key outside any section");
        return 1;
    }
    if (strcmp(section, "plan") && strncmp(section, "axis ", 5))
        return 1; /* reported with the section header */
    if (!strcmp(section, "plan")) {
        int k = -1;
        for (int i = 0; i < AK_KEYS; i++)
            if (!strcmp(plan_keys[i].key, name))
                k = i;
        if (k < 0) {
            add_error(c, line, section, name, "unknown key (see `regolith sweep --keys`)");
            return 1;
        }
        if (c->line[k]) {
            add_error(c, line, section, name, "given twice (first on line %d)", c->line[k]);
            return 1;
        }
        c->line[k] = line;
        struct dem_error e = {0};
        switch (k) {
        case PK_NAME:
            if (!*value || strlen(value) >= sizeof p->name || strpbrk(value, "/ \t,") ||
                sw_text_bad(value, "\"'"))
                add_error(c, line, section, name,
                          "expects a name of 1-63 characters without '/', ',', quotes, blanks or "
                          "control characters, got '%s'",
                          sw_text_bad(value, NULL) ? "(unprintable)" : value);
            else
                snprintf(p->name, sizeof p->name, "%s", value);
            break;
        case PK_SCENE:
            if (!*value) {
                add_error(c, line, section, name, "expects a scene file");
            } else if (!strchr(value, '/') && !strstr(value, ".ini")) {
                snprintf(p->scene_path, sizeof p->scene_path, "%s/scenes/%s.ini",
                         pipeline_data_dir(), value);
            } else if (value[0] == '/') {
                snprintf(p->scene_path, sizeof p->scene_path, "%s", value);
            } else {
                const char *slash = strrchr(c->file, '/');
                int dl = slash ? (int)(slash - c->file) : 1;
                snprintf(p->scene_path, sizeof p->scene_path, "%.*s/%s", dl,
                         slash ? c->file : ".", value);
            }
            break;
        case PK_COMBINE:
            if (!strcmp(value, "product"))
                p->zip = 0;
            else if (!strcmp(value, "zip"))
                p->zip = 1;
            else
                add_error(c, line, section, name, "expects product or zip, got '%s'", value);
            break;
        case PK_SEEDS: {
            char buf[SW_VALUES_LEN];
            if (dem_format(buf, sizeof buf, "%s", value)) {
                add_error(c, line, section, name, "longer than %d characters", SW_VALUES_LEN - 1);
                break;
            }
            char *dots = strstr(buf, "..");
            uint64_t a, b;
            free(p->seeds);
            p->seeds = NULL;
            p->n_seeds = 0;
            if (dots) {
                *dots = '\0';
                if (pipeline_parse_u64("seeds", trim(buf), 0, UINT64_MAX, &a, &e) ||
                    pipeline_parse_u64("seeds", trim(dots + 2), 0, UINT64_MAX, &b, &e) || b < a ||
                    b - a >= 1000000) {
                    add_error(c, line, section, name,
                              "expects A..B with whole numbers A <= B (at most 10^6 seeds), got "
                              "'%s'",
                              value);
                    break;
                }
                p->n_seeds = (size_t)(b - a + 1);
                p->seeds = malloc(p->n_seeds * sizeof *p->seeds);
                for (size_t i = 0; p->seeds && i < p->n_seeds; i++)
                    p->seeds[i] = a + i;
            } else {
                size_t cap = 1;
                for (const char *q = buf; *q; q++)
                    cap += *q == ',';
                p->seeds = malloc(cap * sizeof *p->seeds);
                for (char *rest = buf, *t = next_field(&rest); t && p->seeds;
                     t = next_field(&rest)) {
                    if (pipeline_parse_u64("seeds", trim(t), 0, UINT64_MAX, &a, &e)) {
                        add_error(c, line, section, name, "%s", unkeyed(e.message, name));
                        break;
                    }
                    for (size_t i = 0; i < p->n_seeds; i++)
                        if (p->seeds[i] == a) {
                            add_error(c, line, section, name, "seed %llu given twice",
                                      (unsigned long long)a);
                            break;
                        }
                    p->seeds[p->n_seeds++] = a;
                }
            }
            if (!p->seeds)
                add_error(c, line, section, name, "out of memory");
            else if (!p->n_seeds)
                add_error(c, line, section, name, "expects at least one seed");
            break;
        }
        case PK_CYCLES:
            if (pipeline_parse_double("cycles", value, 1e-9, 1e9, &p->cycles, &e))
                add_error(c, line, section, name, "%s", unkeyed(e.message, name));
            break;
        case PK_STOP:
            if (!strcmp(value, "surfaced"))
                p->on_surface = 1;
            else if (!strcmp(value, "cycles"))
                p->on_surface = 0;
            else
                add_error(c, line, section, name, "expects cycles or surfaced, got '%s'", value);
            break;
        case PK_CKPT:
            if (pipeline_parse_double("checkpoint_minutes", value, 0, 1e9, &p->checkpoint_minutes,
                                      &e))
                add_error(c, line, section, name, "%s", unkeyed(e.message, name));
            break;
        case PK_BEDS:
            if (!strcmp(value, "poured"))
                p->rescaled = 0;
            else if (!strcmp(value, "rescaled"))
                p->rescaled = 1;
            else
                add_error(c, line, section, name, "expects poured or rescaled, got '%s'", value);
            break;
        case PK_PERSIST: {
            uint64_t n;
            if (pipeline_parse_u64("persist", value, 1, 1000000, &n, &e))
                add_error(c, line, section, name, "%s", unkeyed(e.message, name));
            else
                p->persist = (int)n;
            break;
        }
        case PK_SNAP:
            if (pipeline_parse_double("snapshots", value, 0, 1e9, &p->snapshot_every, &e))
                add_error(c, line, section, name, "%s", unkeyed(e.message, name));
            break;
        case PK_RATE:
            if (pipeline_parse_double("rate", value, 1, 1e15, &p->rate, &e))
                add_error(c, line, section, name, "%s", unkeyed(e.message, name));
            break;
        }
        return 1;
    }
    /* keys of a refused [axis ...] header (a bad name, too many axes) belong to no axis */
    if (!strncmp(section, "axis ", 5) && p->n_axes &&
        !strcmp(p->axes[p->n_axes - 1].name, section + 5)) {
        size_t a = p->n_axes - 1;
        if (!strcmp(name, "keys")) {
            if (c->axis_keys_line[a]) {
                add_error(c, line, section, name, "given twice (first on line %d)",
                          c->axis_keys_line[a]);
                return 1;
            }
            c->axis_keys_line[a] = line;
            snprintf(c->axis_keys[a], sizeof c->axis_keys[a], "%s", value);
        } else if (!strcmp(name, "values")) {
            if (c->axis_values_line[a] && continued_line) {
                size_t u = strlen(c->axis_values[a]);
                if (u + strlen(value) + 3 >= sizeof c->axis_values[a])
                    add_error(c, line, section, name, "longer than %zu characters",
                              sizeof c->axis_values[a] - 1);
                else
                    snprintf(c->axis_values[a] + u, sizeof c->axis_values[a] - u, "%s%s",
                             u && c->axis_values[a][u - 1] != ',' ? ", " : " ", value);
                return 1;
            }
            if (c->axis_values_line[a]) {
                add_error(c, line, section, name, "given twice (first on line %d)",
                          c->axis_values_line[a]);
                return 1;
            }
            c->axis_values_line[a] = line;
            p->axes[a].line = line;
            if (strlen(value) >= sizeof c->axis_values[a])
                add_error(c, line, section, name, "longer than %zu characters",
                          sizeof c->axis_values[a] - 1);
            snprintf(c->axis_values[a], sizeof c->axis_values[a], "%s", value);
        } else {
            add_error(c, line, section, name,
                      "unknown key (an axis has keys and values; see `regolith sweep --keys`)");
        }
    }
    /* keys of unknown sections were reported with the section */
    return 1;
}

/* inih's handler without line numbers: count them with a reader */
struct reader {
    FILE *f;
    int line;
    int cont; /* the line starts with a blank: inih continues the previous key with it */
    struct load_ctx *c;
};

/* One line of at most num - 1 bytes with its newline, read byte by byte so that a NUL byte is
 * seen (fgets would hide the rest of its line and the line check below would then swallow the
 * next one); NULL at the end. *nul: the line held a NUL byte. */
static char *get_line(char *str, int num, FILE *f, int *nul, int *too_long)
{
    int n = 0, ch = EOF;
    *nul = *too_long = 0;
    while (n < num - 1 && (ch = getc(f)) != EOF) {
        *nul |= ch == '\0';
        str[n++] = ch ? (char)ch : ' ';
        if (ch == '\n')
            break;
    }
    str[n] = '\0';
    if (n == num - 1 && str[n - 1] != '\n' && (ch = getc(f)) != EOF && ch != '\n') {
        *too_long = 1; /* drop the rest of the line */
        while ((ch = getc(f)) != EOF && ch != '\n')
            ;
    }
    return n || ch != EOF ? str : NULL;
}

static char *read_line(char *str, int num, void *stream)
{
    struct reader *r = stream;
    int nul, too_long;
    char *s = get_line(str, num, r->f, &nul, &too_long);
    if (s) {
        r->line++;
        if (nul || too_long) {
            if (nul)
                add_error(r->c, r->line, "?", NULL, "a NUL byte: a plan is text");
            else
                add_error(r->c, r->line, "?", NULL,
                          "line longer than %d characters: continue a list on indented lines",
                          num - 2);
            s[0] = '\0';
            return s;
        }
        r->cont = s[0] == ' ' || s[0] == '\t';
        continued_line = r->cont;
        const char *q = s;
        while (*q == ' ' || *q == '\t')
            q++;
        const char *e = *q == '[' ? strchr(q, ']') : NULL;
        if (e) { /* a section header: axes are made here, so an empty one is seen too */
            char sec[128];
            snprintf(sec, sizeof sec, "%.*s", (int)(e - q - 1), q + 1);
            section_start(r->c, sec, r->line);
        }
    }
    return s;
}

static struct reader *the_reader;

static int handler0(void *user, const char *section, const char *name, const char *value)
{
    return handler(user, section, name, value, the_reader->line);
}

static void parse_axis(struct load_ctx *c, size_t a)
{
    struct sw_axis *ax = &c->p->axes[a];
    char sec[80];
    snprintf(sec, sizeof sec, "axis %s", ax->name);
    if (!c->axis_keys_line[a])
        add_error(c, ax->line, sec, "keys", "missing: the scene keys this axis sets");
    if (!c->axis_values_line[a])
        add_error(c, ax->line, sec, "values", "missing: a list or a range FIRST:LAST:STEP");
    if (!c->axis_keys_line[a] || !c->axis_values_line[a])
        return;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", c->axis_keys[a]);
    for (char *rest = buf, *t = next_field(&rest); t; t = next_field(&rest)) {
        t = trim(t);
        char *dot = strchr(t, '.');
        if (!dot) {
            add_error(c, c->axis_keys_line[a], sec, "keys", "'%s' is not SECTION.KEY", t);
            continue;
        }
        *dot = '\0';
        const char *s = t, *k = dot + 1;
        int found = -1;
        for (size_t i = 0; i < c->n_rows; i++)
            if (!strcmp(c->rows[i].section, s) && !strcmp(c->rows[i].key, k))
                found = (int)i;
        if (found < 0) {
            add_error(c, c->axis_keys_line[a], sec, "keys",
                      "'%s.%s' is not a scene key (see `regolith scene --keys`)", s, k);
            continue;
        }
        if (!strcmp(s, "scene")) {
            add_error(c, c->axis_keys_line[a], sec, "keys",
                      "'%s.%s' cannot be an axis (seeds are [plan] seeds; the name is the "
                      "plan's)",
                      s, k);
            continue;
        }
        if (!strcmp(s, "numerics") && !strcmp(k, "threads")) {
            add_error(c, c->axis_keys_line[a], sec, "keys",
                      "'numerics.threads' cannot be an axis (results are identical on any "
                      "count; each run uses one)");
            continue;
        }
        for (size_t b = 0; b <= a; b++)
            for (size_t i = 0; i < c->p->axes[b].n_keys; i++)
                if (!strcmp(c->p->axes[b].section[i], s) && !strcmp(c->p->axes[b].key[i], k))
                    add_error(c, c->axis_keys_line[a], sec, "keys",
                              "'%s.%s' is already set by axis '%s'", s, k, c->p->axes[b].name);
        if (ax->n_keys == SW_MAX_TIED) {
            add_error(c, c->axis_keys_line[a], sec, "keys", "at most %d tied keys", SW_MAX_TIED);
            break;
        }
        snprintf(ax->section[ax->n_keys], 32, "%s", s);
        snprintf(ax->key[ax->n_keys], 32, "%s", k);
        ax->bed[ax->n_keys] = c->rows[found].bed;
        ax->resc[ax->n_keys] = c->rows[found].resc;
        ax->n_keys++;
    }
    /* values: a range or a list */
    const char *v = c->axis_values[a];
    int line = c->axis_values_line[a];
    char vb[SW_VALUES_LEN]; /* v is an axis_values entry: it fits */
    snprintf(vb, sizeof vb, "%s", v);
    char *c1 = strchr(vb, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (c1 && c2 && !strchr(c2 + 1, ':') && !strchr(vb, ',')) {
        *c1 = *c2 = '\0';
        double lo, hi, st;
        struct dem_error e = {0};
        if (pipeline_parse_double("first", trim(vb), -1e300, 1e300, &lo, &e) ||
            pipeline_parse_double("last", trim(c1 + 1), -1e300, 1e300, &hi, &e) ||
            pipeline_parse_double("step", trim(c2 + 1), 1e-300, 1e300, &st, &e)) {
            add_error(c, line, sec, "values", "range FIRST:LAST:STEP: %s", e.message);
            return;
        }
        double n = floor((hi - lo) / st + 1e-9) + 1;
        if (!(hi >= lo) || n > 1e6) {
            add_error(c, line, sec, "values",
                      "range %s needs FIRST <= LAST and at most 10^6 values", v);
            return;
        }
        ax->n_values = (size_t)n;
        ax->values = calloc(ax->n_values, sizeof *ax->values);
        if (!ax->values) {
            add_error(c, line, sec, "values", "out of memory");
            return;
        }
        /* 12 significant digits: 0.1 + 2 x 0.1 is written (and runs) as 0.3, as if typed */
        for (size_t i = 0; i < ax->n_values; i++)
            snprintf(ax->values[i], SW_VALUE, "%.12g", lo + (double)i * st);
        return;
    }
    size_t cap = 1;
    for (const char *q = vb; *q; q++)
        cap += *q == ',';
    ax->values = calloc(cap, sizeof *ax->values);
    if (!ax->values) {
        add_error(c, line, sec, "values", "out of memory");
        return;
    }
    for (char *rest = vb, *t = next_field(&rest); t; t = next_field(&rest)) {
        t = trim(t);
        char why[160];
        if (!*t || strlen(t) >= SW_VALUE) {
            add_error(c, line, sec, "values", "a value must have 1-%d characters (\"\" is the "
                      "empty text)", SW_VALUE - 1);
            continue;
        }
        if (!strcmp(t, "\"\""))
            t[0] = '\0'; /* the empty text, e.g. [gravity] body when kind = vector */
        else if (bad_text(t, "\"", why, sizeof why)) {
            add_error(c, line, sec, "values", "value %zu: %s", ax->n_values + 1, why);
            continue;
        }
        for (size_t i = 0; i < ax->n_values && !c->p->zip; i++)
            if (!strcmp(ax->values[i], t))
                add_error(c, line, sec, "values", "'%s' given twice", t);
        snprintf(ax->values[ax->n_values++], SW_VALUE, "%s", t);
    }
    if (!ax->n_values)
        add_error(c, line, sec, "values", "the axis is empty");
}

/* An axis of a ratio the base scene replaces by its dimensional key ([shaking] amplitude in
 * cm, omega in rad/s) cannot apply: each run would give both (issue 24 item 9). */
static int ratio_axes(struct load_ctx *c, const struct sw_plan *p)
{
    int bad = 0;
    for (size_t a = 0; a < p->n_axes; a++)
        for (size_t k = 0; k < p->axes[a].n_keys; k++) {
            const char *key = p->axes[a].key[k];
            int amp = !strcmp(key, "amplitude_ratio") && p->base.shaking.amplitude > 0;
            int om = !strcmp(key, "omega_ratio") && p->base.shaking.omega > 0;
            if (strcmp(p->axes[a].section[k], "shaking") || (!amp && !om))
                continue;
            char sec[80];
            snprintf(sec, sizeof sec, "axis %s", p->axes[a].name);
            add_error(c, c->axis_keys_line[a], sec, "keys",
                      "'shaking.%s' cannot apply: the base scene %s sets [shaking] %s = %g %s, "
                      "which replaces the ratio (sweep shaking.%s instead)",
                      key, p->scene_path, amp ? "amplitude" : "omega",
                      amp ? p->base.shaking.amplitude : p->base.shaking.omega,
                      amp ? "cm" : "rad/s", amp ? "amplitude" : "omega");
            bad = 1;
        }
    return bad;
}

int sw_plan_load(struct sw_plan *p, const char *path, int test_size, struct dem_error *err)
{
    memset(p, 0, sizeof *p);
    dem_error_clear(err);
    p->on_surface = -1;
    p->checkpoint_minutes = 5;
    p->rate = SW_RATE_RECORDED;
    p->test_size = test_size;
    snprintf(p->path, sizeof p->path, "%s", path);
    FILE *f = fopen(path, "r");
    if (!f) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot read the plan: %s\n", path, strerror(errno));
        return -2;
    }
    static struct load_ctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.file = path;
    c.err = err;
    struct dem_scene d;
    dem_scene_defaults(&d);
    dem_scene_each(&d, row_cb, &c);
    struct reader r = {.f = f, .c = &c};
    the_reader = &r;
    int rc = ini_parse_stream(read_line, &r, handler0, &c);
    fclose(f);
    if (rc > 0)
        add_error(&c, rc, "?", NULL, "syntax error (expected [section] or key = value)");
    if (!c.line[PK_NAME])
        add_error(&c, 1, "plan", "name", "missing: the sweep's name");
    if (!c.line[PK_SCENE])
        add_error(&c, 1, "plan", "scene", "missing: the base scene");
    for (size_t a = 0; a < p->n_axes; a++)
        parse_axis(&c, a);
    if (!p->n_axes)
        add_error(&c, 1, "plan", NULL, "no [axis NAME] section: nothing to sweep");
    if (p->zip)
        for (size_t a = 1; a < p->n_axes; a++)
            if (p->axes[a].n_values && p->axes[0].n_values &&
                p->axes[a].n_values != p->axes[0].n_values) {
                char sec[80];
                snprintf(sec, sizeof sec, "axis %s", p->axes[a].name);
                add_error(&c, p->axes[a].line, sec, "values",
                          "combine = zip needs axes of equal length: %zu values, axis '%s' has "
                          "%zu",
                          p->axes[a].n_values, p->axes[0].name, p->axes[0].n_values);
            }
    if (c.n_errors)
        return -1;
    /* the base scene */
    struct dem_error serr = {0};
    if (dem_scene_load(&p->base, p->scene_path, &serr)) {
        add_error(&c, c.line[PK_SCENE], "plan", "scene", "the base scene does not load:\n%s",
                  serr.message);
        return -1;
    }
    if (test_size) {
        /* the tiny bed of `regolith scaling --test-size`: 120 spheres in a 6 cm cylinder */
        p->base.particles.count = 120;
        p->base.container.kind = DEM_CONTAINER_CYLINDER;
        p->base.container.radius = 3;
        p->base.pour.z_min = 5;
        p->base.pour.z_max = 25;
        if (!(p->cycles > 0 && p->cycles <= 30)) /* a few cycles unless the plan asks for few */
            p->cycles = 3;
    }
    if (ratio_axes(&c, p))
        return -1;
    snprintf(p->base.name, sizeof p->base.name, "%s", p->name);
    p->base.numerics.threads = 1;
    p->base.output.snapshot_every = p->snapshot_every;
    if (p->persist > 0)
        p->base.stop.persist = p->persist;
    p->base.output.checkpoint_minutes = p->checkpoint_minutes;
    if (p->cycles > 0)
        p->base.stop.cycles = p->cycles;
    if (p->on_surface >= 0)
        p->base.stop.on_surface = p->on_surface;
    if (!p->n_seeds) {
        p->seeds = malloc(sizeof *p->seeds);
        if (!p->seeds)
            return -1;
        p->seeds[0] = p->base.seed;
        p->n_seeds = 1;
    }
    p->n_points = 1;
    for (size_t a = 0; a < p->n_axes; a++) {
        if (p->zip) {
            p->n_points = p->axes[a].n_values;
        } else {
            if (p->n_points > 100000000 / p->axes[a].n_values) {
                add_error(&c, p->axes[a].line, "plan", NULL, "more than 10^8 points");
                return -1;
            }
            p->n_points *= p->axes[a].n_values;
        }
    }
    if ((double)p->n_points * (double)p->n_seeds > SW_MAX_RUNS) {
        add_error(&c, c.line[PK_SEEDS] ? c.line[PK_SEEDS] : p->axes[0].line, "plan", NULL,
                  "%.0f runs (%zu points x %zu seeds): more than the %d a plan may have (the "
                  "expansion holds every run's scene, %zu bytes each)",
                  (double)p->n_points * (double)p->n_seeds, p->n_points, p->n_seeds,
                  SW_MAX_RUNS, sizeof(struct sw_run));
        return -1;
    }
    return 0;
}

void sw_plan_free(struct sw_plan *p)
{
    for (size_t a = 0; a < p->n_axes; a++)
        free(p->axes[a].values);
    free(p->seeds);
    p->seeds = NULL;
    p->n_axes = 0;
}

size_t sw_point_value(const struct sw_plan *p, size_t point, size_t a)
{
    if (p->zip)
        return point;
    /* the last axis varies fastest */
    for (size_t b = p->n_axes; b-- > a + 1;)
        point /= p->axes[b].n_values;
    return point % p->axes[a].n_values;
}

/* ------------------------------------------------------------------ expansion ----- */

/* splitmix64's finaliser: every input bit reaches the 48 bits kept */
static uint64_t mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

void sw_hash_id(const char *text, char prefix, char out[SW_ID])
{
    uint64_t h = 1469598103934665603ull;
    for (const unsigned char *q = (const unsigned char *)text; *q; q++) {
        h ^= *q;
        h *= 1099511628211ull;
    }
    snprintf(out, SW_ID, "%c%012llx", prefix, (unsigned long long)(mix(h) >> 16));
}

/* The base scene text as lines, and where each axis key's line is. */
struct template {
    char *text;
    char **line;
    size_t n_lines;
    size_t *end, n_sections; /* the line of each section's header; end[n_sections] = n_lines */
    size_t at[SW_MAX_AXES][SW_MAX_TIED];
};

/* A key the formatter leaves out at its default (stop.surface_rule): an empty line at the end
 * of its section, which the axis' values replace (issue 24 item 9). 0, or -1 if the scene has
 * no such section. */
static int add_line(const struct sw_plan *p, struct template *t, size_t a, size_t k)
{
    static char empty[1];
    size_t at = 0;
    for (size_t i = 0; i < t->n_sections && !at; i++) {
        char sec[64] = "";
        sscanf(t->line[t->end[i]], "[%63[^]]", sec);
        if (!strcmp(sec, p->axes[a].section[k]))
            at = t->end[i + 1]; /* the next section's header, or the end */
    }
    if (!at)
        return -1;
    memmove(t->line + at + 1, t->line + at, (t->n_lines - at) * sizeof *t->line);
    t->line[at] = empty;
    t->n_lines++;
    for (size_t i = 0; i <= t->n_sections; i++)
        t->end[i] += t->end[i] >= at;
    for (size_t b = 0; b < SW_MAX_AXES; b++)
        for (size_t j = 0; j < SW_MAX_TIED; j++)
            if (t->at[b][j] > at)
                t->at[b][j]++;
    t->at[a][k] = at + 1;
    return 0;
}

static int make_template(const struct sw_plan *p, struct template *t)
{
    memset(t, 0, sizeof *t);
    size_t need = dem_scene_format(&p->base, NULL, 0);
    t->text = malloc(need);
    if (!t->text)
        return -1;
    dem_scene_format(&p->base, t->text, need);
    size_t cap = 1 + SW_MAX_AXES * SW_MAX_TIED; /* and the lines add_line inserts */
    for (const char *q = t->text; *q; q++)
        cap += *q == '\n';
    t->line = calloc(cap, sizeof *t->line);
    t->end = calloc(cap + 1, sizeof *t->end);
    if (!t->end)
        return -1;
    if (!t->line)
        return -1;
    char sec[64] = "";
    for (char *save = NULL, *l = strtok_r(t->text, "\n", &save); l;
         l = strtok_r(NULL, "\n", &save)) {
        t->line[t->n_lines] = l;
        if (l[0] == '[')
            t->end[t->n_sections++] = t->n_lines;
        if (l[0] == '[')
            sscanf(l, "[%63[^]]", sec);
        for (size_t a = 0; a < p->n_axes; a++)
            for (size_t k = 0; k < p->axes[a].n_keys; k++) {
                size_t kl = strlen(p->axes[a].key[k]);
                if (!strcmp(sec, p->axes[a].section[k]) && !strncmp(l, p->axes[a].key[k], kl) &&
                    (l[kl] == ' ' || l[kl] == '='))
                    t->at[a][k] = t->n_lines + 1;
            }
        t->n_lines++;
    }
    t->end[t->n_sections] = t->n_lines;
    for (size_t a = 0; a < p->n_axes; a++)
        for (size_t k = 0; k < p->axes[a].n_keys; k++)
            if (!t->at[a][k] && add_line(p, t, a, k))
                return -1;
    return 0;
}

static void free_template(struct template *t)
{
    free(t->end);
    free(t->text);
    free(t->line);
}

/* The text of the base scene with the axis values of point applied (only the bed's keys if
 * bed_only), and seed. */
static char *scene_text(const struct sw_plan *p, const struct template *t, size_t point,
                        uint64_t seed, int bed_only)
{
    /* each line is the template's, or a replacement of at most SW_REPL_LEN - 1 characters */
    size_t cap = 1;
    for (size_t i = 0; i < t->n_lines; i++) {
        size_t n = strlen(t->line[i]);
        cap += (n > SW_REPL_LEN ? n : SW_REPL_LEN) + 1;
    }
    char *out = malloc(cap);
    if (!out)
        return NULL;
    size_t used = 0;
    for (size_t i = 0; i < t->n_lines; i++) {
        const char *l = t->line[i];
        char repl[SW_REPL_LEN];
        if (!strncmp(l, "seed ", 5) || !strncmp(l, "seed=", 5)) {
            snprintf(repl, sizeof repl, "seed = %llu", (unsigned long long)seed);
            l = repl;
        }
        for (size_t a = 0; a < p->n_axes; a++)
            for (size_t k = 0; k < p->axes[a].n_keys; k++)
                if (t->at[a][k] == i + 1 &&
                    (!bed_only || (p->axes[a].bed[k] && !(p->rescaled && p->axes[a].resc[k])))) {
                    snprintf(repl, sizeof repl, "%s = %s", p->axes[a].key[k],
                             p->axes[a].values[sw_point_value(p, point, a)]);
                    l = repl;
                }
        used += (size_t)snprintf(out + used, cap - used, "%s\n", l);
    }
    return out;
}

/* A scene error "NAME:LINE: [sec] key: msg" without its NAME:LINE: (the generated text's) */
static const char *strip_where(const char *e)
{
    const char *b = strstr(e, ": [");
    return b ? b + 2 : e;
}

/* The axis a scene error names ("... [section] key: ..." on its first line), else the first:
 * its values line is where the plan went wrong. */
static size_t culprit_axis(const struct sw_plan *p, const char *msg)
{
    const char *b = strstr(msg, "[");
    for (size_t a = 0; b && a < p->n_axes; a++)
        for (size_t k = 0; k < p->axes[a].n_keys; k++) {
            char want[72];
            snprintf(want, sizeof want, "[%s] %s", p->axes[a].section[k], p->axes[a].key[k]);
            if (!strncmp(b, want, strlen(want)))
                return a;
        }
    return 0;
}

static void values_text(const struct sw_plan *p, size_t point, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t a = 0; a < p->n_axes; a++)
        for (size_t k = 0; k < p->axes[a].n_keys && used < len; k++)
            used += (size_t)snprintf(buf + used, len - used, "%s%s.%s = %s", used ? ", " : "",
                                     p->axes[a].section[k], p->axes[a].key[k],
                                     p->axes[a].values[sw_point_value(p, point, a)]);
}

/* beds: a small open-addressing table id -> index */
struct bed_table {
    size_t cap;
    long *slot;
};

static uint64_t id_hash(const char *id)
{
    return strtoull(id + 1, NULL, 16);
}

long sw_expand(const struct sw_plan *p, struct sw_expansion *x, struct dem_error *err)
{
    memset(x, 0, sizeof *x);
    dem_error_clear(err);
    struct template t;
    if (make_template(p, &t)) {
        free_template(&t);
        return -1;
    }
    size_t n = p->n_points * p->n_seeds;
    x->runs = calloc(n ? n : 1, sizeof *x->runs);
    size_t cap_beds = 64; /* beds grow: most plans share a few */
    x->beds = calloc(cap_beds, sizeof *x->beds);
    struct bed_table bt = {.cap = 64};
    while (bt.cap < 2 * n)
        bt.cap *= 2;
    bt.slot = malloc(bt.cap * sizeof *bt.slot);
    if (!x->runs || !x->beds || !bt.slot) {
        free(bt.slot);
        free_template(&t);
        sw_expansion_free(x);
        return -1;
    }
    for (size_t i = 0; i < bt.cap; i++)
        bt.slot[i] = -1;
    long n_bad = 0;
    static struct dem_error e; /* one point's problems (static: sw_expand is not re-entered) */
    /* the bed of a point depends only on its bed keys: points with the same bed values share
     * one bed scene per seed */
    /* a point's scene is loaded and validated once; its seeds only change [scene] seed */
    static struct dem_scene ps, bs;
    for (size_t pt = 0; pt < p->n_points; pt++) {
        char *text = scene_text(p, &t, pt, p->seeds[0], 0);
        if (!text)
            goto nomem;
        dem_error_clear(&e);
        enum dem_status st = dem_scene_load_string(&ps, text, p->name, &e);
        free(text);
        double a_g = 0;
        if (!st && pipeline_gravity(&ps, &a_g, &e))
            st = dem_error_append(&e, DEM_ERR_INVALID, "\n");
        if (!st && dem_scene_check_numerics(&ps, a_g, p->name, &e))
            st = DEM_ERR_INVALID;
        if (st) {
            char vals[1024];
            values_text(p, pt, vals, sizeof vals);
            size_t ca = culprit_axis(p, e.message);
            dem_error_append(err, DEM_ERR_INVALID,
                             "%s:%d: [axis %s] values: point %zu (%s) fails the scene's "
                             "validation:\n",
                             p->path, p->axes[ca].line, p->axes[ca].name, pt + 1, vals);
            for (char *save = NULL, *l = strtok_r(e.message, "\n", &save); l;
                 l = strtok_r(NULL, "\n", &save))
                dem_error_append(err, DEM_ERR_INVALID, "  %s\n", strip_where(l));
            n_bad++;
            continue;
        }
        /* its bed: the base scene with the bed keys of this point only */
        char *btext = scene_text(p, &t, pt, 0, 1); /* seed-free: the seed enters the id below */
        if (!btext)
            goto nomem;
        int bed_loaded = 0;
        double shake = sp_run_cost(&ps, a_g);
        /* the point's formatted scene once; a seed's text differs only in its seed line, so
         * the id hashes the text around that line with the seed's digits in it, exactly the
         * text dem_scene_format gives for that seed (the [scene] seed line is "seed = %llu") */
        size_t need = dem_scene_format(&ps, NULL, 0);
        char *canon = malloc(need);
        if (!canon) {
            free(btext);
            goto nomem;
        }
        dem_scene_format(&ps, canon, need);
        char *sl = strstr(canon, "\nseed = ");
        char *se = sl ? strchr(sl + 1, '\n') : NULL;
        if (!se) {
            free(canon);
            free(btext);
            goto nomem;
        }
        size_t pre = (size_t)(sl - canon) + strlen("\nseed = ");
        uint64_t h_pre = 1469598103934665603ull;
        for (size_t i = 0; i < pre; i++)
            h_pre = (h_pre ^ (unsigned char)canon[i]) * 1099511628211ull;
        for (size_t si = 0; si < p->n_seeds; si++) {
            struct sw_run *r = &x->runs[x->n_runs];
            r->scene = ps;
            r->scene.seed = p->seeds[si];
            r->a_g = a_g;
            char digits[32];
            snprintf(digits, sizeof digits, "%llu", (unsigned long long)p->seeds[si]);
            uint64_t h = h_pre;
            for (const unsigned char *q = (const unsigned char *)digits; *q; q++)
                h = (h ^ *q) * 1099511628211ull;
            for (const unsigned char *q = (const unsigned char *)se; *q; q++)
                h = (h ^ *q) * 1099511628211ull;
            snprintf(r->id, sizeof r->id, "r%012llx", (unsigned long long)(mix(h) >> 16));
            r->point = pt;
            r->seed_index = si;
            r->seed = p->seeds[si];
            r->cost = shake;
            /* the bed id: a hash of the bed scene's text and the seed */
            char bid[SW_ID], sb[48];
            snprintf(sb, sizeof sb, "%llu", (unsigned long long)p->seeds[si]);
            uint64_t h0 = 1469598103934665603ull;
            for (const unsigned char *q = (const unsigned char *)btext; *q; q++)
                h0 = (h0 ^ *q) * 1099511628211ull;
            for (const unsigned char *q = (const unsigned char *)sb; *q; q++)
                h0 = (h0 ^ *q) * 1099511628211ull;
            snprintf(bid, sizeof bid, "b%012llx", (unsigned long long)(mix(h0) >> 16));
            size_t s = (size_t)(id_hash(bid) & (bt.cap - 1));
            while (bt.slot[s] >= 0 && strcmp(x->beds[bt.slot[s]].id, bid))
                s = (s + 1) & (bt.cap - 1);
            if (bt.slot[s] < 0 && x->n_beds == cap_beds) {
                void *q = realloc(x->beds, 2 * cap_beds * sizeof *x->beds);
                if (!q) {
                    free(canon);
                    free(btext);
                    goto nomem;
                }
                x->beds = q;
                cap_beds *= 2;
            }
            if (bt.slot[s] < 0) {
                struct sw_bed *b = &x->beds[x->n_beds];
                if (!bed_loaded) {
                    /* the bed keys alone, valid since the point's whole scene is */
                    if (dem_scene_load_string(&bs, btext, p->name, &e) ||
                        pipeline_gravity(&bs, &b->a_g, &e)) {
                        char vals[1024];
                        values_text(p, pt, vals, sizeof vals);
                        size_t ca = culprit_axis(p, e.message);
                        dem_error_append(err, DEM_ERR_INVALID,
                                         "%s:%d: [axis %s] values: point %zu (%s): its bed's scene "
                                         "fails: %s\n",
                                         p->path, p->axes[ca].line, p->axes[ca].name, pt + 1, vals,
                                         strip_where(e.message));
                        n_bad++;
                        break;
                    }
                    bed_loaded = 1;
                }
                b->scene = bs;
                b->scene.seed = p->seeds[si];
                pipeline_gravity(&b->scene, &b->a_g, NULL);
                snprintf(b->id, sizeof b->id, "%s", bid);
                b->seed = p->seeds[si];
                b->cost = sp_pour_cost(&b->scene, b->a_g);
                x->bed_cost += b->cost;
                bt.slot[s] = (long)x->n_beds++;
            }
            r->bed = (size_t)bt.slot[s];
            {
                const struct dem_scene *bsc = &x->beds[r->bed].scene;
                r->rescale = p->rescaled &&
                             (r->a_g != x->beds[r->bed].a_g ||
                              r->scene.gravity.kind != bsc->gravity.kind ||
                              r->scene.numerics.k_n != bsc->numerics.k_n ||
                              r->scene.numerics.k_t != bsc->numerics.k_t ||
                              r->scene.numerics.dt != bsc->numerics.dt);
            }
            x->run_cost += r->cost;
            x->n_runs++;
        }
        free(canon);
        free(btext);
    }
    free(bt.slot);
    free_template(&t);
    return n_bad;
nomem:
    free(bt.slot);
    free_template(&t);
    sw_expansion_free(x);
    return -1;
}

void sw_expansion_free(struct sw_expansion *x)
{
    free(x->runs);
    free(x->beds);
    x->runs = NULL;
    x->beds = NULL;
}
