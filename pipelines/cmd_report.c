/* SPDX-License-Identifier: MIT
 * `regolith report BODY [BODY...]`: for each body, a self-contained folder DIR/<key>/ with
 * report.html, report.json and the PNG figures (M14 Fig. 13 and a rise-time chart), from the
 * seismic module's numbers (M14 §3.5: v_s = sqrt(2 η Q*_D), v ≳ sqrt(d_s a_g), v ≳ sqrt(A a_g),
 * v < v_esc, rise time = depth / rise speed). Tables are read from the data folder: --data DIR,
 * else $REGOLITH_DATA, else the source tree's data/, else the installed share/regolith.
 * Exit codes: 0 ok, 1 run error (cannot write), 2 usage or input error. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "commands.h"
#include "cli.h"
#include "pipeline_util.h"
#include "report.h"
#include "seismic.h"

#define MAX_BODIES 32

static void help(FILE *out)
{
    fputs(
        "usage: regolith report BODY [BODY...] [OPTIONS]\n"
        "\n"
        "Write an asteroid report per body: does impact shaking reach the Brazil-nut regime?\n"
        "(Matsumura et al. 2014, section 3.5). Each body gets DIR/<key>/ with report.html\n"
        "(opens offline), report.json (every number shown) and two PNG figures.\n"
        "\n"
        "bodies: a key or name from the data table (itokawa, eros, moon, ceres, sylvia, earth),\n"
        "        a key from --bodies FILE, or a body defined with --body.\n"
        "\n"
        "options:\n"
        "  -o, --output DIR        parent folder of the reports (default: results/reports)\n"
        "  --set NAME              disruption-threshold set (default: the first set of\n"
        "                          disruption_thresholds.csv with all constants; now the\n"
        "                          ba99-basalt stand-in for jutzi2010-porous)\n"
        "  --eta X                 seismic efficiency in (0, 1] (default 1e-4, M14)\n"
        "  --grain LEN             grain diameter d_s, repeatable (default 1cm 10cm 100cm)\n"
        "  --depth LEN             depth for the rise laws below, repeatable (default: M14's\n"
        "                          depth for the body, else 100m)\n"
        "  --rise-speed V          add a rise speed [cm/s], repeatable\n"
        "  --rise-fraction F       add rise speed = F x v_s (F in (0, 1]), repeatable\n"
        "  --rise-law C,BETA       add rise speed = C a_g^BETA [cm/s, a_g in cm/s^2], e.g. a\n"
        "                          fit from `regolith scaling`; repeatable\n"
        "  --body SPEC             define and report a body: name=..., a_m/b_m/c_m or radius_m\n"
        "                          (also _cm, _km), mass_kg (or mass_g) and/or density_g_cm3,\n"
        "                          optional rule=mean_semiaxes|volume_equivalent|given\n"
        "  --bodies FILE           more bodies, same columns as data/bodies.csv\n"
        "  --radius-rule RULE      override every body's radius rule (mean_semiaxes is M14's)\n"
        "  --data DIR              folder with bodies.csv, disruption_thresholds.csv,\n"
        "                          rise_estimates.csv\n"
        "  --list                  list the known bodies and disruption sets, then exit\n"
        "  -h, --help              this help\n"
        "\n"
        "LEN is a number with an optional unit cm, m or km (no unit: cm).\n"
        "\n"
        "examples:\n"
        "  regolith report itokawa eros\n"
        "  regolith report eros --set ba99-basalt --eta 3e-4 -o out\n"
        "  regolith report itokawa --rise-law 0.114,0.5 --depth 10m --depth 100m\n"
        "  regolith report --body name=Dimorphos,a_m=177,b_m=174,c_m=116,density_g_cm3=2.4\n"
        "\n"
        "exit codes: 0 ok, 1 run error (cannot write the report), 2 usage or input error\n",
        out);
}

struct args {
    const char *out_dir;
    const char *set_name;
    const char *data_dir;
    const char *bodies_file;
    const char *names[MAX_BODIES];
    size_t n_names;
    struct seismic_body user[MAX_BODIES];
    size_t n_user;
    int list;
    int have_rule;
    enum seismic_radius_rule rule;
    struct seismic_report_options opt;
};

__attribute__((format(printf, 1, 2))) static int usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "regolith report: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n(see regolith report --help)\n");
    va_end(ap);
    return EXIT_USAGE;
}

/* A finite number, the whole string (pipeline_parse_double); 1 on success. */
static int parse_number(const char *text, double *v)
{
    struct dem_error err = {0};
    return pipeline_parse_double("value", text, -DBL_MAX, DBL_MAX, v, &err) == 0;
}

/* A length with optional unit: "5.5km", "100m", "10cm", "250" (cm). */
static int parse_length(const char *text, double *cm)
{
    static const struct {
        const char *unit;
        double scale;
    } units[] = {{"km", 1e5}, {"cm", 1.0}, {"m", 100.0}};
    char num[128];
    size_t n = strlen(text);
    double scale = 1.0;
    for (size_t u = 0; u < sizeof units / sizeof units[0]; u++) {
        size_t k = strlen(units[u].unit);
        if (n > k && !strcmp(text + n - k, units[u].unit)) {
            scale = units[u].scale;
            n -= k;
            break;
        }
    }
    if (n >= sizeof num)
        return 0;
    memcpy(num, text, n);
    num[n] = 0;
    double v;
    if (!parse_number(num, &v) || !(v > 0) || !isfinite(v * scale))
        return 0;
    *cm = v * scale;
    return 1;
}

static int parse_args(int argc, char **argv, struct args *a)
{
    memset(a, 0, sizeof *a);
    a->out_dir = "results/reports";
    seismic_report_options_init(&a->opt);
    int grains_given = 0, c, rc = 0; /* the parser holds no memory: returning early is fine */
    const char *val;
    struct cli_parser cp;
    const struct cli_command *table = cli_find("report");
    cli_begin(&cp, "report", argc, argv);
    while (!rc && (c = cli_next(&cp, &val)) != CLI_END) {
        char name[64] = "";
        if (c == CLI_ERROR) {
            rc = EXIT_USAGE;
            break;
        }
        for (const struct cli_option *t = table->opts; t->name; t++)
            if (t->id == c)
                snprintf(name, sizeof name, "--%s", t->name);
#define NEEDS_VALUE()
        if (!strcmp(name, "-h") || !strcmp(name, "--help")) {
            help(stdout);
            return -1;
        } else if (!strcmp(name, "-o") || !strcmp(name, "--output")) {
            NEEDS_VALUE();
            if (!*val)
                return usage_error("--output needs a folder");
            a->out_dir = val;
        } else if (!strcmp(name, "--set")) {
            NEEDS_VALUE();
            a->set_name = val;
        } else if (!strcmp(name, "--data")) {
            NEEDS_VALUE();
            a->data_dir = val;
        } else if (!strcmp(name, "--bodies")) {
            NEEDS_VALUE();
            a->bodies_file = val;
        } else if (!strcmp(name, "--eta")) {
            NEEDS_VALUE();
            if (!parse_number(val, &a->opt.eta) || !(a->opt.eta > 0) || a->opt.eta > 1)
                return usage_error("--eta must be a number in (0, 1], got '%s'", val);
        } else if (!strcmp(name, "--grain")) {
            NEEDS_VALUE();
            if (!grains_given) {
                a->opt.n_grains = 0;
                grains_given = 1;
            }
            if (a->opt.n_grains == SEISMIC_MAX_GRAINS)
                return usage_error("too many --grain values");
            if (!parse_length(val, &a->opt.grains[a->opt.n_grains]))
                return usage_error("--grain must be a positive length such as 10cm or 1m, got "
                                   "'%s'",
                                   val);
            a->opt.n_grains++;
        } else if (!strcmp(name, "--depth")) {
            NEEDS_VALUE();
            if (a->opt.n_depths == SEISMIC_MAX_RISE)
                return usage_error("too many --depth values");
            if (!parse_length(val, &a->opt.depths[a->opt.n_depths]))
                return usage_error("--depth must be a positive length such as 100m or 5.5km, "
                                   "got '%s'",
                                   val);
            a->opt.n_depths++;
        } else if (!strcmp(name, "--rise-speed") || !strcmp(name, "--rise-fraction") ||
                   !strcmp(name, "--rise-law")) {
            NEEDS_VALUE();
            if (a->opt.n_laws == SEISMIC_MAX_RISE)
                return usage_error("too many rise laws");
            struct seismic_rise_law *law = &a->opt.laws[a->opt.n_laws];
            memset(law, 0, sizeof *law);
            if (!strcmp(name, "--rise-speed")) {
                law->kind = SEISMIC_RISE_GIVEN;
                if (!parse_number(val, &law->speed) || !(law->speed > 0))
                    return usage_error("--rise-speed must be a speed > 0 in cm/s, got '%s'",
                                       val);
            } else if (!strcmp(name, "--rise-fraction")) {
                law->kind = SEISMIC_RISE_FRACTION;
                if (!parse_number(val, &law->fraction) || !(law->fraction > 0) ||
                    law->fraction > 1)
                    return usage_error("--rise-fraction must be in (0, 1], got '%s'", val);
            } else {
                law->kind = SEISMIC_RISE_POWER;
                char buf[128];
                snprintf(buf, sizeof buf, "%s", val);
                char *comma = strchr(buf, ',');
                if (!comma)
                    return usage_error("--rise-law needs C,BETA (rise speed = C a_g^BETA), got "
                                       "'%s'",
                                       val);
                *comma = '\0';
                if (!parse_number(buf, &law->coeff) || !parse_number(comma + 1, &law->exponent) ||
                    !(law->coeff > 0))
                    return usage_error("--rise-law needs C > 0 and a number BETA, got '%s'",
                                       val);
            }
            a->opt.n_laws++;
        } else if (!strcmp(name, "--body")) {
            NEEDS_VALUE();
            if (a->n_user == MAX_BODIES)
                return usage_error("too many --body definitions");
            struct dem_error err = {0};
            if (seismic_body_parse(val, &a->user[a->n_user], &err) != SEISMIC_OK)
                return usage_error("--body: %s", err.message);
            a->n_user++;
        } else if (!strcmp(name, "--radius-rule")) {
            NEEDS_VALUE();
            struct dem_error err = {0};
            if (seismic_radius_rule_parse(val, &a->rule, &err) != SEISMIC_OK)
                return usage_error("--radius-rule: %s", err.message);
            a->have_rule = 1;
        } else if (!strcmp(name, "--list")) {
            a->list = 1;
        }
#undef NEEDS_VALUE
    }
    cli_end(&cp);
    if (rc)
        return rc;
    for (int i = optind; i < argc; i++) {
        if (a->n_names == MAX_BODIES)
            return usage_error("too many bodies (at most 32)");
        a->names[a->n_names++] = argv[i];
    }
    if (!a->list && a->n_names == 0 && a->n_user == 0)
        return usage_error("name at least one body, e.g. regolith report itokawa eros");
    return 0;
}

/* --data, else the data folder every command uses (pipeline_data_dir: $REGOLITH_DATA, the
 * source tree for a build tree's binary, the installed copy). */
static const char *find_data_dir(const char *given)
{
    return given ? given : pipeline_data_dir();
}

static void list_tables(const struct seismic_bodies *bodies,
                        const struct seismic_threshold_sets *sets)
{
    printf("bodies:\n");
    for (size_t i = 0; i < bodies->n_bodies; i++) {
        const struct seismic_body *b = &bodies->bodies[i];
        char v[32];
        seismic_format_speed(seismic_body_escape_speed(b), v, sizeof v);
        printf("  %-10s %-16s a_g = %-10.4g cm/s^2  v_esc = %-10s  R rule %s\n", b->key, b->name,
               seismic_body_gravity(b), v, seismic_radius_rule_name(b->rule));
    }
    printf("disruption-threshold sets:\n");
    for (size_t i = 0; i < sets->n_sets; i++) {
        const struct seismic_threshold_set *s = &sets->sets[i];
        printf("  %-20s %-12s %s%s%s\n", s->name, seismic_threshold_set_status(s),
               seismic_threshold_set_usable(s) ? "usable" : "no constants",
               s->stands_in_for[0] ? ", stand-in for " : "", s->stands_in_for);
    }
}

int cmd_report(int argc, char **argv)
{
    static struct args a;
    int rc = parse_args(argc, argv, &a);
    if (rc < 0)
        return EXIT_OK;
    if (rc)
        return rc;

    const char *data = find_data_dir(a.data_dir);
    char path[PIPELINE_PATH];
    struct dem_error err = {0};
    struct seismic_bodies bodies = {0};
    struct seismic_threshold_sets sets = {0};
    struct seismic_rise_cases cases = {0};
    int status = EXIT_OK;
    static struct seismic_report rep;

    snprintf(path, sizeof path, "%s/bodies.csv", data);
    if (seismic_bodies_load(&bodies, path, &err) != SEISMIC_OK)
        goto input_error;
    if (a.bodies_file && seismic_bodies_load(&bodies, a.bodies_file, &err) != SEISMIC_OK)
        goto input_error;
    for (size_t i = 0; i < a.n_user; i++)
        if (seismic_bodies_add(&bodies, &a.user[i], &err) != SEISMIC_OK)
            goto input_error;
    snprintf(path, sizeof path, "%s/disruption_thresholds.csv", data);
    if (seismic_threshold_sets_load(&sets, path, &err) != SEISMIC_OK)
        goto input_error;
    snprintf(path, sizeof path, "%s/rise_estimates.csv", data);
    if (seismic_rise_cases_load(&cases, path, &err) != SEISMIC_OK)
        goto input_error;
    if (a.list) {
        list_tables(&bodies, &sets);
        goto done;
    }
    const struct seismic_threshold_set *set = NULL;
    if (seismic_threshold_sets_find(&sets, a.set_name, &set, &err) != SEISMIC_OK)
        goto input_error;

    /* Resolve every body before writing anything. */
    const struct seismic_body *todo[2 * MAX_BODIES];
    size_t n_todo = 0;
    for (size_t i = 0; i < a.n_names; i++)
        if (seismic_bodies_find(&bodies, a.names[i], &todo[n_todo++], &err) != SEISMIC_OK)
            goto input_error;
    for (size_t i = 0; i < a.n_user; i++)
        if (seismic_bodies_find(&bodies, a.user[i].key, &todo[n_todo++], &err) != SEISMIC_OK)
            goto input_error;

    char command[2048] = "regolith";
    for (int i = 0; i < argc; i++) {
        size_t used = strlen(command);
        snprintf(command + used, sizeof command - used, " %s", argv[i]);
    }
    char stamp[32];
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
    struct report_meta meta = {
        .version = REGOLITH_VERSION,
        .command = command,
        .generated = stamp,
        .data_dir = data,
        .standin = set->stands_in_for[0] ? seismic_threshold_sets_get(&sets, set->stands_in_for)
                                         : NULL,
    };

    for (size_t k = 0; k < n_todo; k++) {
        struct seismic_body body = *todo[k];
        if (a.have_rule)
            body.rule = a.rule;
        if (seismic_report_compute(&body, set, &sets, &cases, &a.opt, &rep, &err) != SEISMIC_OK)
            goto input_error;
        char dir[3072];
        if (snprintf(dir, sizeof dir, "%s/%s", a.out_dir, body.key) >= (int)sizeof dir ||
            pipeline_make_dirs(dir) != 0) {
            fprintf(stderr, "regolith report: cannot create the folder '%s': %s\n", dir,
                    strerror(errno));
            status = EXIT_RUN_ERROR;
            goto done;
        }
        if (report_write_figures(&rep, dir, &err)) {
            fprintf(stderr, "regolith report: %s\n", dem_error_message(&err));
            status = EXIT_RUN_ERROR;
            goto done;
        }
        snprintf(path, sizeof path, "%s/%s", dir, REPORT_JSON);
        if (report_write_json(&rep, &meta, path, &err)) {
            fprintf(stderr, "regolith report: %s\n", dem_error_message(&err));
            status = EXIT_RUN_ERROR;
            goto done;
        }
        snprintf(path, sizeof path, "%s/%s", dir, REPORT_HTML);
        if (report_write_html(&rep, &meta, path, &err)) {
            fprintf(stderr, "regolith report: %s\n", dem_error_message(&err));
            status = EXIT_RUN_ERROR;
            goto done;
        }
        char v1[32];
        seismic_format_speed(rep.escape_speed, v1, sizeof v1);
        printf("%s: v_esc = %s, set %s (%s%s%s); wrote %s\n", body.key, v1, set->name,
               rep.set_status, set->stands_in_for[0] ? ", stand-in for " : "",
               set->stands_in_for, path);
    }
    goto done;

input_error:
    fprintf(stderr, "regolith report: %s\n", err.message);
    status = EXIT_USAGE;
done:
    seismic_bodies_free(&bodies);
    seismic_threshold_sets_free(&sets);
    seismic_rise_cases_free(&cases);
    return status;
}
