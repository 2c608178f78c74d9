/* SPDX-License-Identifier: MIT
 * `regolith sweep status DIR` (done / running / failed / pending, each failure's last error line
 * and log; exit 0 only when every run is done) and `regolith sweep collect DIR` (the table,
 * sw_collect). The rest of `regolith sweep` is cmd_sweep.c. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "pipeline_util.h"
#include "sweep_dir.h"

/* DIR, the one positional word of status and collect: NULL after a usage error (rc set). */
static const char *dir_argument(const char *sub, int argc, char **argv, int *rc)
{
    char table[32];
    snprintf(table, sizeof table, "sweep %s", sub);
    struct cli_parser cp;
    cli_begin(&cp, table, argc, argv);
    const char *v;
    for (int c; (c = cli_next(&cp, &v)) != CLI_END;) {
        *rc = c == 'h' ? (sweep_help(stdout), EXIT_OK) : EXIT_USAGE;
        return NULL;
    }
    if (argc - optind != 1) {
        *rc = sweep_usage_error("%s: give DIR%s", sub, argc - optind > 1 ? " (one folder)" : "");
        return NULL;
    }
    return argv[optind];
}

int sweep_cmd_status(int argc, char **argv)
{
    int rc = EXIT_USAGE;
    const char *dir = dir_argument("status", argc, argv, &rc);
    if (!dir)
        return rc;
    struct sw_manifest m;
    struct dem_error err = {0};
    if (sw_manifest_read(dir, &m, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        return EXIT_USAGE;
    }
    static struct sp_plan plan;
    memset(&plan, 0, sizeof plan);
    plan.out_dir = dir;
    if (sw_plan_jobs(&m, 0, m.n_runs, 1, &plan, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        free(plan.jobs);
        sw_manifest_free(&m);
        return EXIT_RUN_ERROR;
    }
    size_t n[2][4] = {{0}}; /* [bed/run][done, running, failed, pending] */
    for (size_t k = 0; k < plan.n_jobs; k++) {
        struct sp_job *j = &plan.jobs[k];
        int r = j->kind == SP_RUN;
        char p[SP_PATH + 64];
        int f = sp_job_finished(j, &err);
        if (f < 0)
            printf("%s: %s\n", j->name, dem_error_message(&err));
        if (f == 1) {
            n[r][0]++;
            continue;
        }
        snprintf(p, sizeof p, "%s/state/%s.failed", dir, j->name);
        FILE *ff = fopen(p, "r");
        if (ff) {
            char msg[600] = "", log[SP_PATH] = "";
            if (fgets(msg, sizeof msg, ff))
                msg[strcspn(msg, "\n")] = '\0';
            if (fgets(log, sizeof log, ff))
                log[strcspn(log, "\n")] = '\0';
            fclose(ff);
            /* the file is the run's, but may hold anything: never its raw bytes on a terminal */
            printf("failed  %s %s: ", r ? "run" : "bed", j->name);
            sw_text_escape(stdout, msg, 300);
            printf(" (log ");
            sw_text_escape(stdout, log, 300);
            printf(")\n");
            n[r][2]++;
            continue;
        }
        snprintf(p, sizeof p, "%s/state/%s.running", dir, j->name);
        FILE *fr = fopen(p, "r");
        if (fr) {
            char host[256] = "";
            long pid = 0;
            if (fscanf(fr, "%255s %ld", host, &pid) != 2)
                host[0] = '\0';
            fclose(fr);
            char me[256] = "";
            gethostname(me, sizeof me - 1);
            if (!strcmp(host, me) && pid > 0 && kill((pid_t)pid, 0) && errno == ESRCH) {
                n[r][3]++; /* a stale mark: its process is gone */
                continue;
            }
            printf("running %s %s on %s (pid %ld)\n", r ? "run" : "bed", j->name, host, pid);
            n[r][1]++;
            continue;
        }
        n[r][3]++;
    }
    printf("sweep %s in %s: runs %zu done, %zu running, %zu failed, %zu pending (of %zu); beds "
           "%zu done, %zu running, %zu failed, %zu pending (of %zu)\n",
           m.name, dir, n[1][0], n[1][1], n[1][2], n[1][3], m.n_runs, n[0][0], n[0][1], n[0][2],
           n[0][3], m.n_beds);
    int all = n[1][0] == m.n_runs;
    free(plan.jobs);
    sw_manifest_free(&m);
    return all ? EXIT_OK : EXIT_RUN_ERROR;
}

int sweep_cmd_collect(int argc, char **argv)
{
    int rc0 = EXIT_USAGE;
    const char *dir = dir_argument("collect", argc, argv, &rc0);
    if (!dir)
        return rc0;
    struct sw_manifest m;
    struct dem_error err = {0};
    if (sw_manifest_read(dir, &m, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        return EXIT_USAGE;
    }
    size_t missing = 0;
    int rc = sw_collect(&m, &missing, &err);
    if (rc)
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
    else
        printf("%s/summary.csv, %s/summary.h5, %s/points.csv: %zu runs (%zu without a readable "
               "run file), %zu points\n",
               dir, dir, dir, m.n_runs, missing, m.n_points);
    sw_manifest_free(&m);
    return rc ? EXIT_RUN_ERROR : missing ? EXIT_RUN_ERROR : EXIT_OK;
}

