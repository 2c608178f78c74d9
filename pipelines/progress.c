/* SPDX-License-Identifier: MIT
 * The progress of `regolith pour` and `regolith run` (progress.h): the live line or a line every
 * 5 % on stderr, one JSON object per report for --progress-json, and the command line as the
 * run file's /provenance records it. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "commands.h"
#include "pipeline_util.h"
#include "progress.h"

/* --progress-json: {"phase", "step", "time" [s], "cycle", "fraction", "rate"
 * [particle-steps/s], "eta" [s], "intruder_z" [cm], "v_rms" [cm/s], "rise_cycle"}; numbers
 * that are not known yet (eta while pouring, rise_cycle before surfacing) are null. */
static void json_line(FILE *f, const struct dem_progress *p)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "phase", p->phase);
    cJSON_AddNumberToObject(o, "step", (double)p->step);
    const char *names[] = {"time", "cycle", "fraction", "rate", "eta", "intruder_z", "v_rms",
                           "rise_cycle"};
    const double v[] = {p->time, p->cycle,      p->fraction, p->rate,
                        p->eta,  p->intruder_z, p->v_rms,    p->rise_cycle};
    for (size_t i = 0; i < sizeof v / sizeof *v; i++) {
        if (isfinite(v[i]))
            cJSON_AddNumberToObject(o, names[i], v[i]);
        else
            cJSON_AddNullToObject(o, names[i]);
    }
    char *text = cJSON_PrintUnformatted(o);
    if (text) {
        fprintf(f, "%s\n", text);
        fflush(f);
    }
    free(text);
    cJSON_Delete(o);
}

/* Options shared by pour and run (--author, --progress-json): 0, or EXIT_USAGE after a
 * message. "-" is stderr; a file is created (replaced) and closed by progress_json_close. */
int progress_json_open(const char *cmd, const char *path, struct progress_ctx *c)
{
    static FILE *file; /* reachable until exit, also on the early returns of a command */
    if (!path)
        return 0;
    c->json = file = strcmp(path, "-") ? fopen(path, "w") : stderr;
    if (!c->json) {
        fprintf(stderr, "regolith %s: --progress-json %s: cannot create: %s\n", cmd, path,
                strerror(errno));
        return EXIT_USAGE;
    }
    return 0;
}

void progress_json_close(struct progress_ctx *c)
{
    if (c->json && c->json != stderr)
        fclose(c->json);
    c->json = NULL;
}

/* The command line as one string for the run file's /provenance, joined before getopt_long
 * permutes argv (kept until the next call, so the early returns of a command need not free
 * it; NULL when out of memory). */
char *progress_join_argv(int argc, char **argv)
{
    static char *kept;
    free(kept);
    size_t n = 16;
    for (int i = 0; i < argc; i++)
        n += strlen(argv[i]) + 3;
    char *line = malloc(n);
    if (line) {
        snprintf(line, n, "regolith");
        for (int i = 0; i < argc; i++) {
            /* an argument with a blank is quoted, as a shell would need it */
            int q = argv[i][strcspn(argv[i], " \t")] != 0 && !strchr(argv[i], '\'');
            strcat(line, q ? " '" : " ");
            strcat(line, argv[i]);
            if (q)
                strcat(line, "'");
        }
    }
    return kept = line;
}

int progress_report(void *ctx, const struct dem_progress *p)
{
    struct progress_ctx *c = ctx;
    if (pipeline_stop_requested())
        return 1;
    if (c->json)
        json_line(c->json, p);
    if (c->quiet)
        return 0;
    double now = pipeline_now();
    char line[256], eta[32];
    pipeline_format_duration(p->eta, eta, sizeof eta);
    if (!strcmp(p->phase, "pour"))
        snprintf(line, sizeof line, "pour: t = %.3f s, rms speed %.3g cm/s, %.3g particle-steps/s",
                 p->time, p->v_rms, p->rate);
    else {
        char rise[48] = "";
        if (isfinite(p->rise_cycle))
            snprintf(rise, sizeof rise, ", surfaced at cycle %.2f", p->rise_cycle);
        snprintf(line, sizeof line,
                 "shake: cycle %.2f (%.1f %%), t = %.3f s, intruder %.2f cm, %.3g particle-steps/s, "
                 "ETA %s%s",
                 p->cycle, 100 * p->fraction, p->time, p->intruder_z, p->rate, eta, rise);
    }
    if (c->tty) {
        if (now - c->last_print > 0.5) {
            fprintf(stderr, "\r%-120s", line);
            fflush(stderr);
            c->last_print = now;
            c->printed = 1;
        }
    } else if (p->fraction - c->last_fraction >= 0.05 || (!c->printed && p->fraction == 0)) {
        fprintf(stderr, "%s\n", line);
        c->last_fraction = p->fraction;
        c->printed = 1;
    }
    return 0;
}

void progress_done(struct progress_ctx *c)
{
    if (c->tty && c->printed && !c->quiet)
        fprintf(stderr, "\n");
    c->printed = 0;
}

