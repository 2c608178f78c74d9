/* SPDX-License-Identifier: MIT
 * `regolith sweep run --slurm`: two job arrays written as sbatch scripts, DIR/beds.sbatch (one
 * task per bed: `regolith sweep task DIR INDEX --bed`) and DIR/sweep.sbatch (one task per run or
 * per K runs: `regolith sweep task DIR INDEX --chunk K`), each `--requeue`able and exec'ing
 * regolith so that Slurm's SIGTERM reaches it and checkpoints the run. The pours are submitted
 * first and the runs with --dependency=afterok on them; if the second submission fails the
 * first job is cancelled, so nothing is left half-submitted. */
#define _GNU_SOURCE
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "commands.h"
#include "pipeline_util.h"
#include "sweep_dir.h"

/* Run argv, capture its stdout (and stderr) into out; returns the exit status, -1 when it
 * could not start. */
static int run_capture(char *const argv[], char *out, size_t len)
{
    int pfd[2];
    if (pipe(pfd))
        return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        close(pfd[0]);
        close(pfd[1]);
        return -1;
    }
    if (pid == 0) {
        dup2(pfd[1], 1);
        dup2(pfd[1], 2);
        close(pfd[0]);
        close(pfd[1]);
        execvp(argv[0], argv);
        _exit(127);
    }
    close(pfd[1]);
    size_t used = 0;
    for (;;) {
        ssize_t n = read(pfd[0], out + used, len - 1 - used);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        used += (size_t)n;
        if (used == len - 1)
            break;
    }
    while (used && (out[used - 1] == '\n' || out[used - 1] == ' '))
        used--;
    out[used] = '\0';
    for (char *q = out; *q; q++)
        if (*q == '\n')
            *q = ' ';
    close(pfd[0]);
    int st;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int in_path(const char *prog)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char buf[PIPELINE_MSG];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *save = NULL, *d = strtok_r(buf, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
        char f[PIPELINE_PATH_EXT];
        snprintf(f, sizeof f, "%s/%s", d, prog);
        if (access(f, X_OK) == 0)
            return 1;
    }
    return 0;
}

static void shell_quote(const char *s, char *out, size_t len)
{
    size_t u = 0;
    if (u + 1 < len)
        out[u++] = '\'';
    for (; *s && u + 5 < len; s++) {
        if (*s == '\'') {
            memcpy(out + u, "'\\''", 4);
            u += 4;
        } else {
            out[u++] = *s;
        }
    }
    if (u + 1 < len)
        out[u++] = '\'';
    out[u] = '\0';
}


/* Every value that reaches a script is one line of it: a newline or other control character
 * would start a line of its own (a command, issue 24 item 7). 0, or -1 with a message. */
static int refuse_control(const char *dir, const char *name, const struct sw_slurm *so)
{
    const char *what[4 + 32], *val[4 + 32];
    size_t n = 0;
    what[n] = "the output folder", val[n++] = dir;
    what[n] = "the plan name", val[n++] = name;
    what[n] = "--partition", val[n++] = so->partition;
    what[n] = "--time", val[n++] = so->time;
    for (size_t i = 0; i < so->n_extra && n < sizeof val / sizeof val[0]; i++)
        what[n] = "--sbatch-arg", val[n++] = so->extra[i];
    for (size_t i = 0; i < n; i++) {
        const char *b = val[i] ? sw_text_bad(val[i], NULL) : NULL;
        if (b) {
            char ch[8];
            sw_text_char(*b, ch);
            fprintf(stderr, "regolith sweep: %s has a %s at character %zu: it would become a "
                            "line of the Slurm script; nothing was submitted\n",
                    what[i], ch, (size_t)(b - val[i]) + 1);
            return -1;
        }
    }
    return 0;
}

/* "#SBATCH --OPTION=VALUE" with the value quoted for sbatch (sw_sbatch_arg); tail is appended
 * inside the quotes unescaped (the log name's %A_%a patterns). */
static size_t sbatch_line(char *text, size_t len, const char *option, const char *value,
                          const char *tail)
{
    char *q = sw_sbatch_arg(value, tail != NULL);
    if (!q)
        return len; /* out of memory: the caller's check fails */
    q[strlen(q) - 1] = '\0';
    size_t n = (size_t)snprintf(text, len, "#SBATCH --%s=%s%s\"\n", option, q, tail ? tail : "");
    free(q);
    return n;
}

static int write_sbatch(const char *path, const char *job, size_t n_tasks,
                        const struct sw_slurm *so, const char *dir, const char *command,
                        char *text, size_t len)
{
    size_t u = 0;
#define OUT(...) u += (size_t)snprintf(text + u, u < len ? len - u : 0, __VA_ARGS__)
    OUT("#!/bin/bash\n");
    OUT("# written by regolith sweep run --slurm; each task resumes from its checkpoint after a\n"
        "# requeue (SIGTERM, which Slurm sends before the kill, checkpoints the run)\n");
#define LINE(opt, val, tail) u += sbatch_line(text + u, u < len ? len - u : 0, opt, val, tail)
    LINE("job-name", job, NULL);
    if (so->array_max)
        OUT("#SBATCH --array=0-%zu%%%llu\n", n_tasks - 1, (unsigned long long)so->array_max);
    else
        OUT("#SBATCH --array=0-%zu\n", n_tasks - 1);
    OUT("#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --requeue\n");
    LINE("output", dir, "/logs/slurm-%A_%a.out");
    if (so->partition)
        LINE("partition", so->partition, NULL);
    if (so->time)
        LINE("time", so->time, NULL);
    for (size_t i = 0; i < so->n_extra; i++)
        OUT("#SBATCH %s\n", so->extra[i]);
    OUT("exec %s\n", command);
#undef OUT
#undef LINE
    if (u >= len)
        return -1;
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    int bad = fputs(text, f) < 0;
    bad |= fclose(f) != 0;
    chmod(path, 0755);
    return bad ? -1 : 0;
}

int sw_submit_slurm(const char *dir, const struct sw_manifest *m, const struct sw_slurm *so)
{
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0)
        return fprintf(stderr, "regolith sweep: cannot find this program's path\n"),
               EXIT_RUN_ERROR;
    self[n] = '\0';
    char adir[PATH_MAX];
    if (!realpath(dir, adir))
        return fprintf(stderr, "regolith sweep: %s: %s\n", dir, strerror(errno)), EXIT_RUN_ERROR;
    if (refuse_control(adir, m->name, so))
        return EXIT_USAGE;
    char qself[PATH_MAX * 2], qdir[PATH_MAX * 2];
    shell_quote(self, qself, sizeof qself);
    shell_quote(adir, qdir, sizeof qdir);
    size_t k = so->chunk ? so->chunk : 1;
    size_t n_tasks = (m->n_runs + k - 1) / k;
    char cmd_beds[5 * PATH_MAX], cmd_runs[5 * PATH_MAX];
    snprintf(cmd_beds, sizeof cmd_beds, "%s sweep task %s \"$SLURM_ARRAY_TASK_ID\" --bed", qself,
             qdir);
    snprintf(cmd_runs, sizeof cmd_runs, "%s sweep task %s \"$SLURM_ARRAY_TASK_ID\" --chunk %zu",
             qself, qdir, k);
    char beds_path[PATH_MAX + 32], runs_path[PATH_MAX + 32], job[96];
    snprintf(beds_path, sizeof beds_path, "%s/beds.sbatch", adir);
    snprintf(runs_path, sizeof runs_path, "%s/sweep.sbatch", adir);
    static char t1[16384], t2[16384];
    snprintf(job, sizeof job, "%.60s-beds", m->name);
    if (write_sbatch(beds_path, job, m->n_beds, so, adir, cmd_beds, t1, sizeof t1))
        return fprintf(stderr, "regolith sweep: cannot write %s\n", beds_path), EXIT_RUN_ERROR;
    snprintf(job, sizeof job, "%.60s", m->name);
    if (write_sbatch(runs_path, job, n_tasks, so, adir, cmd_runs, t2, sizeof t2))
        return fprintf(stderr, "regolith sweep: cannot write %s\n", runs_path), EXIT_RUN_ERROR;
    if (so->dry) {
        printf("# %s (%zu pours; submitted first)\n%s\n", beds_path, m->n_beds, t1);
        printf("# %s (%zu runs in %zu tasks; submitted with --dependency=afterok:BEDS_JOB)\n%s",
               runs_path, m->n_runs, n_tasks, t2);
        return EXIT_OK;
    }
    if (!in_path("sbatch")) {
        fprintf(stderr, "regolith sweep: sbatch is not on PATH: is this a Slurm login node? "
                        "(nothing was submitted; the scripts are %s and %s, and `regolith sweep "
                        "run ... -j N` runs the plan on local cores)\n",
                beds_path, runs_path);
        return EXIT_RUN_ERROR;
    }
    char out[2 * PIPELINE_MSG];
    char *a1[] = {"sbatch", "--parsable", beds_path, NULL};
    int rc = run_capture(a1, out, sizeof out);
    long id1 = rc == 0 ? strtol(out, NULL, 10) : 0;
    if (rc != 0 || id1 <= 0) {
        fprintf(stderr, "regolith sweep: sbatch refused %s (exit %d): %s (nothing was submitted)\n",
                beds_path, rc, out);
        return EXIT_RUN_ERROR;
    }
    char dep[64];
    snprintf(dep, sizeof dep, "--dependency=afterok:%ld", id1);
    char *a2[] = {"sbatch", "--parsable", dep, runs_path, NULL};
    rc = run_capture(a2, out, sizeof out);
    long id2 = rc == 0 ? strtol(out, NULL, 10) : 0;
    if (rc != 0 || id2 <= 0) {
        char sid[32], o2[PIPELINE_MSG];
        snprintf(sid, sizeof sid, "%ld", id1);
        char *a3[] = {"scancel", sid, NULL};
        int rc3 = run_capture(a3, o2, sizeof o2);
        fprintf(stderr, "regolith sweep: sbatch refused %s (exit %d): %s; %s\n", runs_path, rc, out,
                rc3 == 0 ? "the beds job was cancelled: nothing is left submitted"
                         : "and cancelling the beds job failed: scancel it by hand");
        return EXIT_RUN_ERROR;
    }
    char jf[PATH_MAX + 32];
    snprintf(jf, sizeof jf, "%s/slurm-jobs.txt", adir);
    FILE *f = fopen(jf, "a");
    if (f) {
        fprintf(f, "%ld beds\n%ld runs\n", id1, id2);
        fclose(f);
    }
    fprintf(stderr, "regolith sweep: submitted %zu pours as job %ld and %zu runs (%zu tasks) as "
                    "job %ld (after the pours); follow with `squeue -j %ld,%ld` and `regolith "
                    "sweep status %s`\n",
            m->n_beds, id1, m->n_runs, n_tasks, id2, id1, id2, dir);
    printf("%ld\n", id2);
    return EXIT_OK;
}

