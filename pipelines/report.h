/* SPDX-License-Identifier: MIT
 * The writers of `regolith report`: figures (PLplot, pngcairo), report.json (cJSON) and
 * report.html, each from one computed struct seismic_report. Private to pipelines/: the report
 * command is split over cmd_report.c (command line) and report_*.c (one file per output) to keep
 * each under the style guide's length. All return 0 on success, or non-zero with the reason in
 * err (struct dem_error, the caller's; NULL: the status only). */
#ifndef REGOLITH_REPORT_H
#define REGOLITH_REPORT_H

#include <stddef.h>
#include <stdio.h>

#include "dem_error.h"
#include "seismic.h"

/* File names inside a body's report folder. */
#define REPORT_FIG13 "fig13_critical_speed.png"
#define REPORT_FIGRISE "rise_time.png"
#define REPORT_JSON "report.json"
#define REPORT_HTML "report.html"

/* Where and how a report was made, printed in every output. */
struct report_meta {
    const char *version;    /* program version */
    const char *command;    /* the command line */
    const char *generated;  /* UTC time stamp, ISO 8601 */
    const char *data_dir;   /* folder the tables were read from */
    const struct seismic_threshold_set *standin; /* the set `set` stands in for, or NULL */
};

/* M14 Fig. 13 for the body and the rise-time chart, as PNG files in dir. */
int report_write_figures(const struct seismic_report *rep, const char *dir, struct dem_error *err);

int report_write_json(const struct seismic_report *rep, const struct report_meta *meta,
                      const char *path, struct dem_error *err);

/* The page style (CSS) and the figure-check script of report.html, shared with the summary page
 * of `regolith scaling` so both look alike. */
extern const char report_html_style[];
extern const char report_html_script[];

int report_write_html(const struct seismic_report *rep, const struct report_meta *meta,
                      const char *path, struct dem_error *err);

/* Write text to an HTML page with &, <, >, " escaped. */
void report_html_escape(FILE *f, const char *s);

#endif
