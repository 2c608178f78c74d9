/* SPDX-License-Identifier: MIT
 * The job pool of `regolith scaling`: every pour and shaking run of a plan is an independent
 * process, forked from the command and calling the core API (dem_pour, dem_bed_rescale,
 * dem_run_create/resume/execute) on one thread, n_workers at a time. A child reports its
 * progress as text lines on a pipe ("P fraction cycle"), writes anything else to its log file
 * (DIR/logs/<job>.log) and exits 0 (done), 1 (failed, "E message" on the pipe) or 3
 * (interrupted: it checkpointed). SIGINT/SIGTERM stop the pool: no new job starts, the running
 * ones are told to stop, checkpoint and exit, and the next invocation resumes them from their
 * checkpoints. A job counts as finished when its output reads back (sp_job_finished), so
 * finished runs are never redone.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dem_runfile.h"
#include "pipeline_util.h"
#include "pipeline_write.h"
#include "convection_run.h"
#include "scaling_pipeline.h"
#include "sweep_dir.h"

enum { CHILD_OK = 0, CHILD_FAILED = 1, CHILD_INTERRUPTED = 3 };

#define SP_TAG(p) ((p)->tag ? (p)->tag : "scaling")


static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* A job's derived scene, with the gravity resolved when the plan was made. */
static enum dem_status job_derived(const struct sp_job *job, struct dem_scene_derived *d,
                                   struct dem_error *err)
{
    return dem_scene_derive(&job->scene, job->a_g, d, err);
}

int sp_job_finished(const struct sp_job *job, struct dem_error *err)
{
    if (!exists(job->out_path)) /* a sweep run's committed row stands for it (sweep_rows.c) */
        return job->kind == SP_RUN && sw_row_exists(job->out_path);
    struct dem_error e = {0};
    if (job->kind == SP_POUR) {
        /* beds are written to a temporary name and renamed: one that exists is complete */
        struct dem_world *w = NULL;
        struct dem_scene_derived d;
        enum dem_status st = job_derived(job, &d, &e);
        if (!st)
            st = dem_bed_read(job->out_path, &job->scene, &d, &w, &e);
        dem_world_free(w);
        if (st == DEM_OK)
            return 1;
        dem_error_copy(err, &e);
        dem_error_append(err, st, " (give another --output folder or remove the file)");
        return -1;
    }
    struct dem_run_file_info info;
    char *text = NULL;
    if (dem_run_file_read(job->out_path, &info, &text, &e))
        return 0; /* unreadable: an interrupted write never renames into place, so redo it */
    if (info.failed) { /* the file of a run the engine stopped with an error: not done */
        free(text);
        return 0;
    }
    size_t need = dem_scene_format(&job->scene, NULL, 0);
    char *mine = malloc(need);
    int same = 0;
    if (mine) {
        dem_scene_format(&job->scene, mine, need);
        same = text && !strcmp(text, mine);
    }
    free(mine);
    free(text);
    if (!same) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s was made by another scene than this plan's %s (other options or "
                      "another version): give another --output folder or remove the file",
                      job->out_path, job->scene_path);
        return -1;
    }
    return 1;
}

/* ---------------------------------------------------------------- the child ----- */

struct child_ctx {
    int fd;
    double last;
};

static void say(int fd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(int fd, const char *fmt, ...)
{
    char line[640];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line - 1, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if ((size_t)n > sizeof line - 2)
        n = (int)sizeof line - 2;
    for (int i = 0; i < n; i++)
        if (line[i] == '\n')
            line[i] = ' ';
    line[n++] = '\n';
    if (fd < 0) { /* in-process (a Slurm task): the lines go to the log */
        if (line[0] == 'E')
            fprintf(stderr, "error: %.*s", n - 2, line + 2);
        return;
    }
    ssize_t off = 0;
    while (off < n) {
        ssize_t w = write(fd, line + off, (size_t)(n - off));
        if (w <= 0)
            return;
        off += w;
    }
}

static int child_progress(void *ctx, const struct dem_progress *p)
{
    struct child_ctx *c = ctx;
    if (pipeline_stop_requested())
        return 1;
    double t = pipeline_now();
    if (c->fd >= 0 && t - c->last > 0.5) {
        say(c->fd, "P %.6f %.4f", p->fraction, strcmp(p->phase, "pour") ? p->cycle : -1.0);
        c->last = t;
    }
    return 0;
}

static int child_pour(const struct sp_job *job, struct child_ctx *c)
{
    struct dem_error err = {0};
    struct dem_world *w = NULL;
    struct dem_scene_derived d;
    enum dem_status st = job_derived(job, &d, &err);
    if (!st)
        st = dem_pour(&job->scene, &d, job->scene.seed, child_progress, c, &w, &err);
    if (st == DEM_INTERRUPTED)
        return CHILD_INTERRUPTED;
    if (st) {
        say(c->fd, "E pouring: %.600s", err.message);
        return CHILD_FAILED;
    }
    st = dem_bed_write(job->out_path, w, &job->scene, &d, job->scene.seed, &err);
    dem_world_free(w);
    if (st) {
        say(c->fd, "E %.600s", err.message);
        return CHILD_FAILED;
    }
    return CHILD_OK;
}

static int child_run(const struct sp_job *job, const struct sp_job *pour, struct child_ctx *c)
{
    char ckpt[SP_PATH + 8];
    struct dem_error err = {0};
    snprintf(ckpt, sizeof ckpt, "%s.ckpt", job->out_path);
    /* the run file says which bed it started from and the material that bed was poured with */
    static char mat[2048];
    dem_scene_material_text(&pour->scene, mat, sizeof mat);
    struct dem_run_options ro = {.output = job->out_path, .checkpoint_minutes = -1,
                                 .threads = 1, .progress = child_progress, .ctx = c,
                                 .progress_every = 500, .bed_file = job->bed_path,
                                 .bed_material = mat};
    struct dem_run *run = NULL;
    enum dem_status st;
    if (exists(ckpt)) {
        st = dem_run_resume(&run, ckpt, &ro, &err);
        if (st) {
            say(c->fd, "E resuming from %s: %.600s", ckpt, err.message);
            return CHILD_FAILED;
        }
        fprintf(stderr, "resumed from %s\n", ckpt);
    } else {
        struct dem_scene_derived d, d_pour;
        if ((st = job_derived(job, &d, &err)) || (st = job_derived(pour, &d_pour, &err))) {
            say(c->fd, "E %.700s", err.message);
            return CHILD_FAILED;
        }
        if (job->rescale) {
            st = dem_bed_rescale(pour->out_path, &pour->scene, &d_pour, job->bed_path, &job->scene,
                                 &d, &err);
            if (st) {
                say(c->fd, "E rescaling the bed %s: %.600s", pour->out_path, err.message);
                return CHILD_FAILED;
            }
        }
        struct dem_world *bed = NULL;
        st = dem_bed_read(job->bed_path, &job->scene, &d, &bed, &err);
        if (st) {
            say(c->fd, "E %.700s", err.message);
            return CHILD_FAILED;
        }
        st = dem_run_create(&run, &job->scene, &d, bed, &ro, &err);
        if (st) {
            say(c->fd, "E %.700s", err.message);
            return CHILD_FAILED;
        }
    }
    st = dem_run_execute(run);
    if (st && st != DEM_INTERRUPTED)
        say(c->fd, "E %.700s", dem_run_error(run));
    dem_run_free(run);
    if (st == DEM_INTERRUPTED)
        return CHILD_INTERRUPTED;
    if (st)
        return CHILD_FAILED;
    /* the convection pattern into the run file's /summary (convection_run.c); a file that
     * cannot take it stays as it is, and collect measures its snapshots instead */
    pc_convection_store(job->out_path, NULL, NULL);
    remove(ckpt);
    char prev[SP_PATH + 16];
    snprintf(prev, sizeof prev, "%s.prev", ckpt);
    remove(prev);
    return CHILD_OK;
}

static void state_path(const struct sp_plan *plan, const struct sp_job *job, const char *ext,
                       char *out, size_t len)
{
    snprintf(out, len, "%s/%s.%s", plan->state_dir, job->name, ext);
}

/* A state file's text (never through a link at its name: pipeline_open_nofollow). */
static void write_state(const char *path, const char *text)
{
    int fd = pipeline_open_nofollow(path, 0);
    if (fd < 0)
        return;
    size_t n = strlen(text);
    if (write(fd, text, n) != (ssize_t)n)
        fprintf(stderr, "warning: %s: %s\n", path, strerror(errno));
    close(fd);
}

void sp_job_record(const struct sp_plan *plan, const struct sp_job *job, int failed)
{
    if (!plan->state_dir)
        return;
    char p[SP_PATH + 128], text[SP_PATH + 700];
    state_path(plan, job, "failed", p, sizeof p);
    if (!failed) {
        remove(p);
        return;
    }
    snprintf(text, sizeof text, "%s\n%s/logs/%s.log\n", job->message[0] ? job->message : "failed",
             plan->out_dir, job->name);
    write_state(p, text);
}

/* Is pid a live regolith process: not a dead one waiting to be reaped (a zombie), nor one that
 * reused a dead worker's pid? /proc/PID/stat is "PID (COMM) STATE ...". */
static int live_regolith(long pid)
{
    if (pid <= 0 || (kill((pid_t)pid, 0) && errno == ESRCH))
        return 0;
    char p[64], stat[512] = "";
    snprintf(p, sizeof p, "/proc/%ld/stat", pid);
    FILE *f = fopen(p, "r");
    if (!f)
        return 1; /* no /proc: trust kill */
    int got = fgets(stat, sizeof stat, f) != NULL;
    fclose(f);
    const char *lp = strchr(stat, '('), *rp = strrchr(stat, ')');
    if (!got || !lp || !rp || rp < lp)
        return 1;
    char state = rp[1] == ' ' ? rp[2] : '?';
    int named = rp - lp - 1 == 8 && !strncmp(lp + 1, "regolith", 8);
    return named && state != 'Z' && state != 'X';
}

long sp_job_busy(const struct sp_plan *plan, const struct sp_job *job)
{
    if (!plan->state_dir)
        return 0;
    char p[SP_PATH + 128], host[256] = "", me[256] = "";
    state_path(plan, job, "running", p, sizeof p);
    int fd = open(p, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0)
        return 0;
    char text[320];
    ssize_t got = read(fd, text, sizeof text - 1);
    close(fd);
    text[got > 0 ? got : 0] = '\0';
    long pid = 0;
    if (sscanf(text, "%255s %ld", host, &pid) != 2)
        return 0;
    gethostname(me, sizeof me - 1);
    if (strcmp(host, me) || pid == (long)getpid() || !live_regolith(pid))
        return 0; /* another host's mark cannot be checked; a dead one is stale */
    return pid;
}

static int run_job_here(struct sp_plan *plan, size_t k, int fd)
{
    const struct sp_job *job = &plan->jobs[k];
    char run_mark[SP_PATH + 128];
    if (plan->state_dir) {
        char host[256] = "", text[320];
        state_path(plan, job, "running", run_mark, sizeof run_mark);
        gethostname(host, sizeof host - 1);
        snprintf(text, sizeof text, "%s %ld\n", host, (long)getpid());
        write_state(run_mark, text);
    }
    struct child_ctx c = {.fd = fd, .last = 0};
    int rc = job->kind == SP_POUR ? child_pour(job, &c)
                                  : child_run(job, &plan->jobs[job->dep], &c);
    if (plan->state_dir)
        remove(run_mark);
    return rc;
}

int sp_job_execute(struct sp_plan *plan, size_t k)
{
    /* the message an in-process job gives comes through stderr (its log) */
    struct sp_job *job = &plan->jobs[k];
    job->message[0] = '\0';
    int rc = run_job_here(plan, k, -1);
    fflush(NULL);
    if (rc == CHILD_FAILED && !job->message[0])
        snprintf(job->message, sizeof job->message, "failed (see %s/logs/%s.log)",
                 plan->out_dir, job->name);
    return rc;
}

static void child_main(struct sp_plan *plan, size_t k, int fd)
{
    const struct sp_job *job = &plan->jobs[k];
    pipeline_stop_reset();
    char log[SP_PATH + 64];
    snprintf(log, sizeof log, "%s/logs/%s.log", plan->out_dir, job->name);
    int lf = pipeline_open_nofollow(log, 1);
    if (lf >= 0) {
        dup2(lf, 1);
        dup2(lf, 2);
        close(lf);
    }
    int rc = run_job_here(plan, k, fd);
    fflush(NULL);
    _exit(rc);
}

/* --------------------------------------------------------------- the parent ----- */

static int start_job(struct sp_plan *plan, size_t k)
{
    struct sp_job *job = &plan->jobs[k];
    int p[2];
    if (pipe(p)) {
        snprintf(job->message, sizeof job->message, "pipe: %s", strerror(errno));
        return -1;
    }
    fflush(NULL);
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(job->message, sizeof job->message, "fork: %s", strerror(errno));
        close(p[0]);
        close(p[1]);
        return -1;
    }
    if (pid == 0) {
        /* a worker dies with the pool: SIGTERM when the parent goes (SIGKILL included), so it
         * checkpoints and stops instead of running on as an orphan beside the next resume */
        if (prctl(PR_SET_PDEATHSIG, SIGTERM) || getppid() != parent)
            _exit(CHILD_INTERRUPTED);
        close(p[0]);
        /* the other jobs' pipes are the parent's business */
        for (size_t j = 0; j < plan->n_jobs; j++)
            if (plan->jobs[j].state == SP_RUNNING && plan->jobs[j].fd >= 0)
                close(plan->jobs[j].fd);
        child_main(plan, k, p[1]);
    }
    close(p[1]);
    char ckpt[SP_PATH + 8];
    snprintf(ckpt, sizeof ckpt, "%s.ckpt", job->out_path);
    job->resumed = job->kind == SP_RUN && exists(ckpt);
    job->attempts++;
    job->pid = pid;
    job->fd = p[0];
    job->n_buf = 0;
    job->state = SP_RUNNING;
    job->started = pipeline_now();
    job->fraction = 0;
    job->cycle = -1;
    if (!plan->quiet)
        fprintf(stderr, "%s: start %s%s\n", SP_TAG(plan), job->name,
                job->resumed ? " (resuming from its checkpoint)" : "");
    return 0;
}

static void read_lines(struct sp_job *job)
{
    for (;;) {
        ssize_t n = read(job->fd, job->buf + job->n_buf, sizeof job->buf - 1 - job->n_buf);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            close(job->fd);
            job->fd = -1;
            return;
        }
        job->n_buf += (size_t)n;
        job->buf[job->n_buf] = '\0';
        char *line = job->buf, *nl;
        while ((nl = strchr(line, '\n'))) {
            *nl = '\0';
            if (line[0] == 'P') {
                double f, c;
                if (sscanf(line + 1, "%lf %lf", &f, &c) == 2) {
                    job->fraction = f;
                    job->cycle = c;
                }
            } else if (line[0] == 'E') {
                snprintf(job->message, sizeof job->message, "%s", line + 2);
            }
            line = nl + 1;
        }
        size_t rest = job->n_buf - (size_t)(line - job->buf);
        memmove(job->buf, line, rest);
        job->n_buf = rest;
        if (job->n_buf == sizeof job->buf - 1)
            job->n_buf = 0; /* an over-long line: drop it */
        return;
    }
}

static void reap(struct sp_plan *plan, struct sp_job *job, int status, int *n_bad)
{
    job->ended = pipeline_now();
    job->pid = 0;
    int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == CHILD_OK) {
        job->state = SP_DONE;
        job->fraction = 1;
    } else if (code == CHILD_INTERRUPTED) {
        job->state = SP_QUEUED;
    } else {
        job->state = SP_FAILED;
        if (!job->message[0]) {
            if (WIFSIGNALED(status))
                snprintf(job->message, sizeof job->message, "killed by signal %d",
                         WTERMSIG(status));
            else
                snprintf(job->message, sizeof job->message, "exited with status %d", code);
        }
        if (job->attempts < 2 && !pipeline_stop_requested()) {
            /* a failed job is retried once (a node or file-system hiccup), then reported */
            fprintf(stderr, "%s: %s failed (%s); retrying it once\n", SP_TAG(plan), job->name,
                    job->message);
            job->state = SP_QUEUED;
            job->message[0] = '\0';
            return;
        }
        ++*n_bad;
    }
    sp_job_record(plan, job, job->state == SP_FAILED);
    if (plan->quiet && job->state != SP_FAILED)
        return;
    char t[32];
    pipeline_format_duration(job->ended - job->started, t, sizeof t);
    if (job->state == SP_DONE)
        fprintf(stderr, "%s: done  %s in %s -> %s\n", SP_TAG(plan), job->name, t, job->out_path);
    else if (job->state == SP_QUEUED)
        fprintf(stderr, "%s: stopped %s after %s (checkpointed; rerun to resume)\n", SP_TAG(plan),
                job->name, t);
    else
        fprintf(stderr, "%s: FAILED %s: %s (log: %s/logs/%s.log)\n", SP_TAG(plan), job->name,
                job->message, plan->out_dir, job->name);
}

static void status_line(const struct sp_plan *plan, double t0, double work0)
{
    size_t n_done = 0, n_run = 0, n_queue = 0, n_bad = 0;
    double remaining = 0, done_work = 0;
    char running[600] = "";
    size_t used = 0;
    for (size_t k = 0; k < plan->n_jobs; k++) {
        const struct sp_job *j = &plan->jobs[k];
        switch (j->state) {
        case SP_DONE:
            n_done++;
            if (!j->was_done)
                done_work += j->fraction * j->cost;
            break;
        case SP_RUNNING:
            n_run++;
            remaining += (1 - j->fraction) * j->cost;
            done_work += j->fraction * j->cost;
            if (used < sizeof running - 80) {
                if (j->cycle >= 0)
                    used += (size_t)snprintf(running + used, sizeof running - used,
                                             "%s%s %.0f%% cycle %.1f", used ? ", " : "",
                                             j->name, 100 * j->fraction, j->cycle);
                else
                    used += (size_t)snprintf(running + used, sizeof running - used,
                                             "%s%s %.0f%%", used ? ", " : "", j->name,
                                             100 * j->fraction);
            }
            break;
        case SP_QUEUED:
            n_queue++;
            remaining += j->cost;
            break;
        default:
            n_bad++;
        }
    }
    double el = pipeline_now() - t0, rate = el > 0 ? (done_work - work0) / el : 0;
    char eta[32], elapsed[32];
    pipeline_format_duration(rate > 0 ? remaining / rate : NAN, eta, sizeof eta);
    pipeline_format_duration(el, elapsed, sizeof elapsed);
    char failed[64] = "";
    if (n_bad)
        snprintf(failed, sizeof failed, ", %zu failed (see above)", n_bad);
    fprintf(stderr, "%s: %zu/%zu done, %zu running [%s], %zu queued%s; %s elapsed, ETA <= %s\n",
            SP_TAG(plan), n_done, plan->n_jobs, n_run, running, n_queue, failed, elapsed, eta);
}

int sp_pool_run(struct sp_plan *plan, int *interrupted)
{
    *interrupted = 0;
    pipeline_stop_reset();
    pipeline_catch_stop_signals();
    signal(SIGPIPE, SIG_IGN);
    char dir[SP_PATH + 16];
    snprintf(dir, sizeof dir, "%s/logs", plan->out_dir);
    mkdir(dir, 0777);
    int n_bad = 0, forwarded = 0;
    double t0 = pipeline_now(), last_status = t0;
    for (size_t k = 0; k < plan->n_jobs; k++) {
        plan->jobs[k].fd = -1;
        plan->jobs[k].pid = 0;
    }
    for (;;) {
        size_t n_running = 0, n_queued = 0;
        for (size_t k = 0; k < plan->n_jobs; k++) {
            struct sp_job *j = &plan->jobs[k];
            if (j->state == SP_QUEUED && j->dep >= 0 &&
                (plan->jobs[j->dep].state == SP_FAILED ||
                 plan->jobs[j->dep].state == SP_SKIPPED)) {
                j->state = SP_SKIPPED;
                snprintf(j->message, sizeof j->message, "its bed (%s) failed",
                         plan->jobs[j->dep].name);
                n_bad++;
            }
            n_running += j->state == SP_RUNNING;
            n_queued += j->state == SP_QUEUED;
        }
        /* the costliest ready job first (longest processing time first packs the pool) */
        while (!pipeline_stop_requested() && n_running < (size_t)plan->n_workers) {
            size_t k = plan->n_jobs;
            for (size_t i = 0; i < plan->n_jobs; i++) {
                const struct sp_job *c = &plan->jobs[i];
                if (c->state == SP_QUEUED && (c->dep < 0 || plan->jobs[c->dep].state == SP_DONE) &&
                    (k == plan->n_jobs || c->cost > plan->jobs[k].cost * (1 + 1e-9)))
                    k = i; /* ties (equal up to round-off) go in plan order */
            }
            if (k == plan->n_jobs)
                break;
            struct sp_job *j = &plan->jobs[k];
            long holder = sp_job_busy(plan, j);
            if (holder) { /* never two processes on one run */
                char host[256] = "";
                gethostname(host, sizeof host - 1);
                j->state = SP_SKIPPED;
                snprintf(j->message, sizeof j->message, "is being run by pid %ld on %.250s",
                         holder, host);
                n_bad++;
                fprintf(stderr, "%s: not starting %s: it %s (its %s/%s.running); rerun once "
                                "that process has ended\n",
                        SP_TAG(plan), j->name, j->message, plan->state_dir, j->name);
                continue;
            }
            if (start_job(plan, k)) {
                j->state = SP_FAILED;
                n_bad++;
                fprintf(stderr, "%s: cannot start %s: %s\n", SP_TAG(plan), j->name, j->message);
                continue;
            }
            n_running++;
        }
        if (n_running == 0 && (n_queued == 0 || pipeline_stop_requested()))
            break;
        if (n_running == 0) /* queued jobs whose pour failed are skipped on the next pass */
            continue;
        if (pipeline_stop_requested() && !forwarded) {
            for (size_t k = 0; k < plan->n_jobs; k++)
                if (plan->jobs[k].state == SP_RUNNING && plan->jobs[k].pid > 0)
                    kill(plan->jobs[k].pid, SIGTERM);
            forwarded = 1;
            fprintf(stderr, "%s: stopping: the running jobs checkpoint and exit\n", SP_TAG(plan));
        }
        struct pollfd pf[256];
        size_t idx[256], n_pf = 0;
        for (size_t k = 0; k < plan->n_jobs && n_pf < 256; k++)
            if (plan->jobs[k].state == SP_RUNNING && plan->jobs[k].fd >= 0) {
                pf[n_pf] = (struct pollfd){.fd = plan->jobs[k].fd, .events = POLLIN};
                idx[n_pf++] = k;
            }
        int r = poll(pf, n_pf, 1000);
        if (r > 0)
            for (size_t i = 0; i < n_pf; i++)
                if (pf[i].revents)
                    read_lines(&plan->jobs[idx[i]]);
        for (size_t k = 0; k < plan->n_jobs; k++) {
            struct sp_job *j = &plan->jobs[k];
            if (j->state != SP_RUNNING || j->fd >= 0)
                continue;
            int status;
            pid_t w;
            while ((w = waitpid(j->pid, &status, 0)) < 0 && errno == EINTR)
                ;
            reap(plan, j, w == j->pid ? status : -1, &n_bad);
        }
        double t = pipeline_now();
        if (!plan->quiet && t - last_status >= (isatty(2) ? 5.0 : 15.0)) {
            status_line(plan, t0, 0);
            last_status = t;
        }
    }
    *interrupted = pipeline_stop_requested() ? 1 : 0;
    return n_bad;
}

double sp_run_cost(const struct dem_scene *s, double a_g)
{
    struct dem_scene_derived d;
    struct dem_error err = {0};
    if (dem_scene_derive(s, a_g, &d, &err))
        return 0;
    return s->stop.cycles * d.period / d.dt * (double)(s->particles.count + s->intruder.count);
}

double sp_pour_cost(const struct dem_scene *s, double a_g)
{
    struct dem_scene_derived d;
    struct dem_error err = {0};
    if (dem_scene_derive(s, a_g, &d, &err))
        return 0;
    double t = s->pour.max_time > 0 ? s->pour.max_time : 10 * sqrt(2 * s->pour.z_max / a_g);
    return t / d.dt * (double)(s->particles.count + s->intruder.count);
}
