/* The study runner (study.h): resume, warm-started chains, worker
 * processes and the warm-start files of unfinished chains. */
#include "base/alloc.h"
#include "base/clock.h"
#include "base/atomic.h"
#include "study/study_impl.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define WARM_MAGIC "hgvopt-warm-2\n"    /* with the scales */
#define WARM_MAGIC_1 "hgvopt-warm-1\n"  /* without: a warm start takes the vectors as they are */

void hgv_study_run_options_default(hgv_study_run_options *o)
{
    memset(o, 0, sizeof *o);
    o->jobs = 1;
    o->shard = o->nshards = 1;
}

/* ---- one process's share ---------------------------------------------------------- */

/* What a worker sends its parent: an event per point, then a summary. */
/* One write() each: atomic on a pipe while sizeof(wire) <= PIPE_BUF (4096, POSIX minimum 512). */
typedef struct {
    int summary; /* 0: ev is a point event; 1: the counters below are final */
    hgv_study_event ev;
    int kept, evaluated, implied, failed, stopped;
    hgv_status status; /* summary: how the worker ended */
    char message[512];
} wire;

typedef struct {
    const hgv_study *s;
    const hgv_problem *base;
    const char *out;
    const hgv_study_run_options *o;
    int worker, fd;      /* fd: pipe to the parent, -1: report through o->progress */
    int finished, total; /* direct mode: the event counters */
    int kept, evaluated, implied, failed, stopped;
} worker;

static void emit(worker *w, const hgv_study_record *rec, int kept)
{
    hgv_study_event ev = {
        rec->index,           ++w->finished,   w->total,         kept, w->worker, rec->status,
        rec->objective_value, rec->iterations, rec->total_time_s, rec->implied_by};
    if (w->fd >= 0) {
        wire m;
        memset(&m, 0, sizeof m);
        m.ev = ev;
        if (write(w->fd, &m, sizeof m) != (ssize_t)sizeof m) return; /* the parent is gone: keep working */
    } else if (w->o->progress) {
        w->o->progress(w->o->progress_ctx, &ev);
    }
}

static void point_file(char *buf, size_t size, const char *out, int i, const char *ext)
{
    snprintf(buf, size, "%s/points/%04d.%s", out, i, ext);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* A FIFO, device or socket where a point file goes is not the study's:
 * removed, so that the atomic writer renames the new file into place
 * (it would write into a device or FIFO in place, and block on a FIFO). */
static void clear_special(const char *path)
{
    struct stat st;
    if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode) && !S_ISLNK(st.st_mode))
        unlink(path);
}

/* ---- warm-start files: the raw NLP vectors, bit for bit ---------------------------- */

static hgv_status warm_write(const char *path, const hgv_colloc_result *r, hgv_error *err)
{
    hgv_study_text t;
    hgv_status st = hgv_study_text_open(&t, err);
    if (st) return st;
    int hdr[9] = {(int)r->method, r->nx,      r->nu,    r->npath, r->nend,
                  r->intervals,   r->npoints, r->nvars, r->ncons};
    size_t P = (size_t)r->npoints;
    fputs(WARM_MAGIC, t.f);
    fwrite(hdr, sizeof hdr, 1, t.f);
    fwrite(&r->tf, sizeof r->tf, 1, t.f);
    fwrite(r->tau, sizeof(double), P, t.f);
    fwrite(r->x, sizeof(double), P * (size_t)r->nx, t.f);
    fwrite(r->u, sizeof(double), P * (size_t)r->nu, t.f);
    fwrite(r->z, sizeof(double), (size_t)r->nvars, t.f);
    fwrite(r->lambda, sizeof(double), (size_t)r->ncons, t.f);
    fwrite(r->z_lo_mult, sizeof(double), (size_t)r->nvars, t.f);
    fwrite(r->z_hi_mult, sizeof(double), (size_t)r->nvars, t.f);
    int scaled = r->z_scale && r->g_scale;
    fwrite(&scaled, sizeof scaled, 1, t.f);
    if (scaled) {
        fwrite(r->z_scale, sizeof(double), (size_t)r->nvars, t.f);
        fwrite(r->g_scale, sizeof(double), (size_t)r->ncons, t.f);
        fwrite(&r->obj_scale, sizeof r->obj_scale, 1, t.f);
    }
    int npt = r->interval_point ? r->intervals + 1 : 0; /* each interval's first point (hp meshes) */
    fwrite(&npt, sizeof npt, 1, t.f);
    if (npt) fwrite(r->interval_point, sizeof(int), (size_t)npt, t.f);
    return hgv_study_text_commit(&t, path, err);
}

static int read_doubles(FILE *f, double **v, size_t n)
{
    *v = hgv_malloc(sizeof(double) * (n ? n : 1));
    return *v && fread(*v, sizeof(double), n, f) == n;
}

/* A result holding what a warm start needs (tau, x, u, z, multipliers). */
static hgv_status warm_read(const char *path, hgv_colloc_result *r, hgv_error *err)
{
    memset(r, 0, sizeof *r);
    FILE *f = hgv_atomic_open_read(path);
    char magic[sizeof WARM_MAGIC] = "";
    int hdr[9];
    int ok = f && fread(magic, 1, strlen(WARM_MAGIC), f) == strlen(WARM_MAGIC) &&
             (!strcmp(magic, WARM_MAGIC) || !strcmp(magic, WARM_MAGIC_1)) && fread(hdr, sizeof hdr, 1, f) == 1 &&
             fread(&r->tf, sizeof r->tf, 1, f) == 1 && hdr[1] > 0 && hdr[1] <= HGV_JET_MAX && hdr[2] >= 0 &&
             hdr[2] <= HGV_JET_MAX && hdr[6] > 0 && hdr[7] > 0 && hdr[8] >= 0;
    if (ok) {
        r->method = (hgv_method)hdr[0], r->nx = hdr[1], r->nu = hdr[2], r->npath = hdr[3], r->nend = hdr[4];
        r->intervals = hdr[5], r->npoints = hdr[6], r->nvars = hdr[7], r->ncons = hdr[8];
        size_t P = (size_t)r->npoints;
        ok = read_doubles(f, &r->tau, P) && read_doubles(f, &r->x, P * (size_t)r->nx) &&
             read_doubles(f, &r->u, P * (size_t)r->nu) && read_doubles(f, &r->z, (size_t)r->nvars) &&
             read_doubles(f, &r->lambda, (size_t)r->ncons) &&
             read_doubles(f, &r->z_lo_mult, (size_t)r->nvars) &&
             read_doubles(f, &r->z_hi_mult, (size_t)r->nvars);
        int scaled = 0;
        if (ok && !strcmp(magic, WARM_MAGIC))
            ok = fread(&scaled, sizeof scaled, 1, f) == 1 && (scaled == 0 || scaled == 1);
        if (ok && scaled)
            ok = read_doubles(f, &r->z_scale, (size_t)r->nvars) && read_doubles(f, &r->g_scale, (size_t)r->ncons) &&
                 fread(&r->obj_scale, sizeof r->obj_scale, 1, f) == 1;
        int npt = 0; /* absent in older files: uniform intervals */
        if (ok && fread(&npt, sizeof npt, 1, f) == 1 && npt) {
            r->interval_point = npt == r->intervals + 1 ? hgv_malloc(sizeof(int) * (size_t)npt) : NULL;
            ok = r->interval_point && fread(r->interval_point, sizeof(int), (size_t)npt, f) == (size_t)npt &&
                 r->interval_point[0] == 0 && r->interval_point[r->intervals] == r->npoints - 1;
            for (int k = 0; ok && k < r->intervals; k++) { /* each interval 1 .. 12 points (a Radau degree) */
                int d = r->interval_point[k + 1] - r->interval_point[k];
                ok = d >= 1 && d <= HGV_RADAU_MAX_DEGREE;
            }
        }
    }
    if (f) fclose(f);
    if (ok) return HGV_OK;
    hgv_colloc_result_free(r);
    return hgv_error_set(err, HGV_ERR_IO, "hgv_study_run", "cannot read the warm start %s", path);
}

/* ---- chains ---------------------------------------------------------------------------- */

typedef struct {
    hgv_colloc_result r; /* the chain's current starting solution */
    int index;           /* its point, -1: none (the problem's guess) */
    int pending;         /* a kept point whose warm file is the start, not loaded yet; -1 */
    int lost;            /* a kept converged point that starts the next one but has no warm file
                            (the chain had finished): replayed before the next solve; -1 */
    int infeasible;      /* the chain's last solved infeasible point, -1 */
    hgv_study_record start; /* the record of the start's point (present 0: none) */
} chain_state;

static void warm_drop(worker *w, int i)
{
    char path[1100];
    if (i < 0) return;
    point_file(path, sizeof path, w->out, i, "warm");
    remove(path);
}

/* A solved point whose solution starts the next one (an implied record was not solved). */
static int record_converged(const hgv_study_record *rec)
{
    return rec->present && rec->implied_by < 0 && (rec->status == HGV_OK || rec->status == HGV_ERR_RECHECK);
}

/* A kept point: its warm file, if any, supersedes the chain's start; a
 * converged one without it (a finished chain drops its warm files) is the
 * start too, to be rebuilt if a later point of the chain is redone. */
static void keep_point(worker *w, chain_state *c, int i, const hgv_study_record *rec)
{
    char path[1100];
    point_file(path, sizeof path, w->out, i, "warm");
    if (!exists(path) || !record_converged(rec)) { /* a warm file beside another record is stale */
        if (record_converged(rec)) c->lost = i;
        return;
    }
    warm_drop(w, c->pending >= 0 ? c->pending : c->index);
    hgv_colloc_result_free(&c->r);
    c->index = -1;
    c->pending = i;
    c->lost = -1;
}

static hgv_status load_pending(worker *w, chain_state *c, hgv_error *err)
{
    char path[1100];
    if (c->pending < 0) return HGV_OK;
    point_file(path, sizeof path, w->out, c->pending, "warm");
    hgv_status st = warm_read(path, &c->r, err);
    if (st == HGV_OK) c->index = c->pending;
    c->pending = -1;
    return st == HGV_ERR_NOMEM ? st : HGV_OK; /* an unreadable warm file: start from the guess */
}

/* Files of a solved point: warm file first (so a record never exists
 * without the warm start it implies), then the trajectory and record. */
static hgv_status save_point(worker *w, int i, const hgv_study_record *rec, const hgv_entry_solution *sol,
                             int converged, hgv_error *err)
{
    char path[1100];
    hgv_status st = HGV_OK;
    if (converged) {
        point_file(path, sizeof path, w->out, i, "warm");
        clear_special(path);
        st = warm_write(path, &sol->r, err);
    }
    if (st == HGV_OK && w->o->write_trajectories && sol->r.npoints > 0 && sol->path) {
        hgv_problem *q = hgv_malloc(sizeof *q);
        st = q ? hgv_study_point_problem(w->s, w->base, i, q, err) : HGV_ERR_NOMEM;
        point_file(path, sizeof path, w->out, i, "csv");
        clear_special(path);
        if (st == HGV_OK) st = hgv_entry_write_csv(path, q, sol, err);
        hgv_free(q);
    }
    point_file(path, sizeof path, w->out, i, "json");
    clear_special(path);
    if (st == HGV_OK) st = hgv_study_record_write(path, w->s, rec, err);
    return st;
}

/* 1 when study.infer lets a plain solve point expect infeasibility and
 * the point before i in its chain (first: the chain's first point) has a
 * record that says infeasible. */
static int after_infeasible(worker *w, int first, int i)
{
    char path[1100];
    hgv_study_record prev;
    hgv_error err;
    prev.present = 0;
    if (i <= first || w->s->infer == HGV_STUDY_INFER_SOLVE_ALL || w->s->points[i].action != HGV_STUDY_SOLVE)
        return 0; /* footprint slices walk inward: there the next one is likelier reachable */
    point_file(path, sizeof path, w->out, i - 1, "json");
    return hgv_study_record_valid(path, w->s, i - 1, &prev, &err) == HGV_OK && prev.present &&
           prev.status == HGV_ERR_INFEASIBLE;
}

static hgv_status eval_point(worker *w, int first, int i, const hgv_colloc_result *warm, hgv_study_record *rec,
                             hgv_entry_solution *sol, hgv_error *err)
{
    return w->o->eval ? w->o->eval(w->o->eval_ctx, w->s, w->base, i, warm, rec, sol, err)
                      : hgv_study_eval_after(w->s, w->base, i, warm, after_infeasible(w, first, i), rec, sol, err);
}

/* Rebuild the start c->lost: solve again, in memory, the chain's points from
 * the last start at hand (or the chain's first point) up to it, as the run
 * that wrote their records did (points whose record did not converge did
 * not move the start, and are skipped). Nothing is written. */
static hgv_status replay(worker *w, chain_state *c, int first, hgv_error *err)
{
    hgv_status st = load_pending(w, c, err);
    for (int k = c->index >= 0 ? c->index + 1 : first; st == HGV_OK && k <= c->lost; k++) {
        char path[1100];
        hgv_study_record rec;
        rec.present = 0;
        point_file(path, sizeof path, w->out, k, "json");
        st = hgv_study_record_valid(path, w->s, k, &rec, err);
        if (st || (rec.present && !record_converged(&rec))) continue;
        hgv_entry_solution sol;
        st = eval_point(w, first, k, c->index >= 0 ? &c->r : NULL, &rec, &sol, err);
        if (st == HGV_OK && sol.r.npoints > 0 && (rec.status == HGV_OK || rec.status == HGV_ERR_RECHECK)) {
            hgv_colloc_result_free(&c->r);
            c->r = sol.r;
            memset(&sol.r, 0, sizeof sol.r);
            c->index = k;
        }
        hgv_entry_solution_free(&sol);
    }
    c->lost = -1;
    return st;
}

static hgv_status solve_one(worker *w, chain_state *c, int first, int i, hgv_error *err)
{
    hgv_status st = c->lost >= 0 ? replay(w, c, first, err) : load_pending(w, c, err);
    hgv_study_record rec;
    hgv_entry_solution sol;
    const hgv_colloc_result *warm = c->index >= 0 ? &c->r : NULL; /* after the replay */
    if (st == HGV_OK) st = eval_point(w, first, i, warm, &rec, &sol, err);
    if (st) return st;
    rec.warm_from = c->index;
    rec.implied_by = -1; /* solved (a custom eval's record may not say) */
    if (rec.status == HGV_ERR_INFEASIBLE) c->infeasible = i;
    int converged = sol.r.npoints > 0 && (rec.status == HGV_OK || rec.status == HGV_ERR_RECHECK);
    st = save_point(w, i, &rec, &sol, converged, err);
    if (st == HGV_OK && converged) { /* this solution starts the next point */
        c->start = rec;
        warm_drop(w, c->index);
        hgv_colloc_result_free(&c->r);
        c->r = sol.r;
        memset(&sol.r, 0, sizeof sol.r);
        c->index = i;
    }
    hgv_entry_solution_free(&sol);
    w->evaluated++;
    w->failed += rec.status != HGV_OK;
    if (st == HGV_OK) emit(w, &rec, 0);
    return st;
}

/* Point i recorded without a solve when the chain implies it (study.h,
 * study.infer): infeasible as its last solved infeasible point, or the
 * optimum of its start's point, which i's limits do not cut. */
static int imply_one(worker *w, chain_state *c, int i, hgv_status *st, hgv_error *err)
{
    hgv_study_record rec;
    if (w->s->infer == HGV_STUDY_INFER_SOLVE_ALL || w->o->eval || w->o->write_trajectories) return 0;
    int infeasible = w->s->infer >= HGV_STUDY_INFER_INFEASIBLE && c->infeasible >= 0 &&
                     hgv_study_point_tighter(w->s, i, c->infeasible) &&
                     hgv_study_record_implied(w->s, w->base, i, c->infeasible, &rec);
    if (!infeasible && !(c->start.present && hgv_study_record_same(w->s, w->base, i, &c->start, &rec)))
        return 0;
    hgv_entry_solution none;
    memset(&none, 0, sizeof none); /* no solution: the record alone */
    warm_drop(w, i); /* a stale one (a killed run) must not make this record a start */
    *st = save_point(w, i, &rec, &none, 0, err);
    w->evaluated++;
    w->implied++;
    w->failed += rec.status != HGV_OK;
    if (*st == HGV_OK) emit(w, &rec, 0);
    return 1;
}

static hgv_status run_chain(worker *w, int first, int end, hgv_error *err)
{
    chain_state c;
    memset(&c, 0, sizeof c);
    c.index = c.pending = c.lost = c.infeasible = -1;
    hgv_status st = HGV_OK;
    int i;
    for (i = first; i < end && st == HGV_OK; i++) {
        char path[1100];
        hgv_study_record rec;
        rec.present = 0;
        point_file(path, sizeof path, w->out, i, "json");
        if (exists(path)) st = hgv_study_record_valid(path, w->s, i, &rec, err);
        if (st == HGV_OK && rec.present && rec.implied_by >= 0 &&
            (rec.implied_by < first || rec.implied_by >= i || w->o->write_trajectories))
            rec.present = 0; /* not a point before it in its chain; or a trajectory is wanted: solve it */
        if (st == HGV_OK && rec.present) {
            w->kept++;
            keep_point(w, &c, i, &rec);
            if (rec.status == HGV_ERR_INFEASIBLE) c.infeasible = rec.implied_by >= 0 ? rec.implied_by : i;
            if (record_converged(&rec)) c.start = rec;
            emit(w, &rec, 1);
        } else if (st == HGV_OK && w->o->stop_after > 0 && w->evaluated - w->implied >= w->o->stop_after) {
            w->stopped = 1;
            break;
        } else if (st == HGV_OK && imply_one(w, &c, i, &st, err)) {
            continue; /* c.infeasible stays the solved point that implies it */
        } else if (st == HGV_OK) {
            st = solve_one(w, &c, first, i, err);
        }
    }
    if (st == HGV_OK && i == end) warm_drop(w, c.pending >= 0 ? c.pending : c.index); /* chain done */
    hgv_colloc_result_free(&c.r);
    return st;
}

typedef struct {
    pid_t pid;
    int fd, done;
} job;

static hgv_status collect(worker *w, job *jobs, int n, hgv_error *err);

/* In a forked child: end with the parent, so that a run killed with -9
 * leaves no process behind that still writes records (and holds no lock). */
static void die_with_parent(pid_t parent)
{
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(1); /* it died before the prctl */
}

/* The summary of a process's share (counters since base) to its parent. */
static int send_summary(worker *w, const worker *base, hgv_status st, const hgv_error *err)
{
    wire m;
    memset(&m, 0, sizeof m);
    m.summary = 1;
    m.kept = w->kept - base->kept, m.evaluated = w->evaluated - base->evaluated;
    m.implied = w->implied - base->implied;
    m.failed = w->failed - base->failed, m.stopped = w->stopped;
    m.status = st;
    hgv_error_format(err, m.message, sizeof m.message);
    return write(w->fd, &m, sizeof m) == (ssize_t)sizeof m;
}

/* Chain [first, end) in a process of its own, forked from this one: every
 * chain then starts from the same process state whether the study runs
 * as one process, with -j or in shards (Ipopt / MUMPS / the BLAS leave
 * state behind that changes the last bits of later warm-started solves).
 * Without fork or pipe it runs here. */
static hgv_status run_chain_forked(worker *w, int first, int end, hgv_error *err)
{
    int fds[2];
    fflush(NULL); /* nothing buffered may be written twice */
    if (pipe(fds) != 0) return run_chain(w, first, end, err);
    pid_t parent = getpid(), pid = fork();
    if (pid == 0) {
        die_with_parent(parent);
        worker base = *w;
        close(fds[0]);
        if (w->fd >= 0) close(w->fd); /* events go to this process, which forwards them */
        w->fd = fds[1];
        hgv_error e;
        hgv_error_clear(&e);
        hgv_status st = run_chain(w, first, end, &e);
        int sent = send_summary(w, &base, st, &e);
        close(w->fd);
        _exit(sent && st == HGV_OK ? 0 : 1);
    }
    close(fds[1]);
    if (pid < 0) {
        close(fds[0]);
        return run_chain(w, first, end, err);
    }
    job j = {pid, fds[0], 0};
    return collect(w, &j, 1, err);
}

/* Points [first, end), chain by chain. */
static hgv_status run_range(worker *w, int first, int end, hgv_error *err)
{
    hgv_status st = HGV_OK;
    for (int i = first; i < end && st == HGV_OK && !w->stopped;) {
        int j = i + 1;
        while (j < end && !w->s->points[j].chain_start)
            j++;
        st = run_chain_forked(w, i, j, err);
        i = j;
    }
    return st;
}

/* ---- worker processes -------------------------------------------------------------------- */

static void child(worker *w, int first, int end)
{
    hgv_error err;
    hgv_error_clear(&err);
    worker base = *w;
    hgv_status st = run_range(w, first, end, &err);
    int sent = send_summary(w, &base, st, &err);
    close(w->fd);
    _exit(sent && st == HGV_OK ? 0 : 1);
}

_Static_assert(sizeof(wire) <= 4096, "a worker message must fit one atomic pipe write");

/* Read one message from job j; 0 at end of file. */
static int receive(worker *w, job *j, hgv_status *st, hgv_error *err)
{
    wire m;
    ssize_t n;
    do
        n = read(j->fd, &m, sizeof m); /* each message was one write() of <= PIPE_BUF bytes: read whole */
    while (n < 0 && errno == EINTR);
    if (n != (ssize_t)sizeof m) return 0;
    if (!m.summary) {
        m.ev.finished = ++w->finished;
        m.ev.total = w->total;
        if (w->fd >= 0) { /* a worker: on to its parent */
            if (write(w->fd, &m, sizeof m) != (ssize_t)sizeof m) return 1; /* the parent is gone */
        } else if (w->o->progress) {
            w->o->progress(w->o->progress_ctx, &m.ev);
        }
        return 1;
    }
    w->kept += m.kept, w->evaluated += m.evaluated, w->implied += m.implied, w->failed += m.failed;
    w->stopped |= m.stopped;
    if (m.status != HGV_OK && *st == HGV_OK)
        *st = hgv_error_set(err, m.status, "hgv_study_run", "%s", m.message);
    j->done = 1;
    return 1;
}

static hgv_status collect(worker *w, job *jobs, int n, hgv_error *err)
{
    hgv_status st = HGV_OK;
    struct pollfd pfd[64];
    for (int open = n; open > 0;) {
        int k = 0, map[64];
        for (int j = 0; j < n; j++)
            if (jobs[j].fd >= 0) pfd[k] = (struct pollfd){jobs[j].fd, POLLIN, 0}, map[k++] = j;
        if (poll(pfd, (nfds_t)k, -1) < 0 && errno != EINTR) break;
        for (int q = 0; q < k; q++) {
            job *j = &jobs[map[q]];
            if (!(pfd[q].revents & (POLLIN | POLLHUP | POLLERR)) || receive(w, j, &st, err)) continue;
            close(j->fd);
            j->fd = -1;
            open--;
        }
    }
    for (int j = 0; j < n; j++) {
        int ws = 0;
        waitpid(jobs[j].pid, &ws, 0);
        if (st == HGV_OK && (!jobs[j].done || !WIFEXITED(ws)))
            st = hgv_error_set(err, HGV_ERR_INTERNAL, "hgv_study_run", "worker process %d died (%s %d)", j,
                               WIFSIGNALED(ws) ? "signal" : "status",
                               WIFSIGNALED(ws) ? WTERMSIG(ws) : WEXITSTATUS(ws));
    }
    return st;
}

/* Chains [c0, c1) over n worker processes, contiguous runs of chains each. */
static hgv_status run_parallel(worker *w, int c0, int c1, int n, hgv_error *err)
{
    job jobs[64];
    int started = 0;
    hgv_status st = HGV_OK;
    fflush(NULL); /* nothing buffered may be written twice */
    for (int k = 0; k < n && st == HGV_OK; k++) {
        int first, end, fds[2];
        hgv_study_chains_points(w->s, c0 + (int)((long)k * (c1 - c0) / n),
                                c0 + (int)((long)(k + 1) * (c1 - c0) / n), &first, &end);
        if (pipe(fds) != 0) {
            st = hgv_error_set(err, HGV_ERR_IO, "hgv_study_run", "pipe: %s", strerror(errno));
            break;
        }
        pid_t parent = getpid(), pid = fork();
        if (pid == 0) {
            die_with_parent(parent);
            close(fds[0]);
            for (int j = 0; j < started; j++)
                close(jobs[j].fd);
            w->worker = k, w->fd = fds[1];
            child(w, first, end);
        }
        close(fds[1]);
        if (pid < 0) {
            close(fds[0]);
            st = hgv_error_set(err, HGV_ERR_INTERNAL, "hgv_study_run", "fork: %s", strerror(errno));
            break;
        }
        jobs[started++] = (job){pid, fds[0], 0};
    }
    hgv_status cst = collect(w, jobs, started, err);
    return st ? st : cst;
}

/* ---- the run ------------------------------------------------------------------------------- */

/* Create out/ and out/points/, and check that out holds no other study. */
static hgv_status prepare_dir(const hgv_study *s, const char *out, hgv_error *err)
{
    char path[1100];
    hgv_status st = hgv_report_make_dir(out, err);
    if (st == HGV_OK) st = hgv_study_path(path, sizeof path, out, "points", err);
    if (st == HGV_OK) st = hgv_report_make_dir(path, err);
    if (st == HGV_OK) st = hgv_study_check_dir(s, out, err);
    return st;
}

/* Claim chains [c0, c1) of out: a write lock on bytes [c0, c1) of
 * out/points/.lock (fcntl, so a process killed with -9 holds nothing),
 * held on *fd until the run ends. Shards of disjoint chains share a
 * directory; a second run of the same chains is refused. */
static hgv_status lock_chains(const char *out, int c0, int c1, int *fd, hgv_error *err)
{
    char path[1100];
    *fd = -1;
    hgv_status st = hgv_study_path(path, sizeof path, out, "points/.lock", err);
    if (st || c1 <= c0) return st;
    *fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (*fd < 0)
        return hgv_error_set(err, HGV_ERR_IO, "hgv_study_run", "cannot create %s: %s", path, strerror(errno));
    struct flock fl = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = c0, .l_len = c1 - c0};
    if (fcntl(*fd, F_SETLK, &fl) == 0) return HGV_OK;
    int e = errno;
    struct flock who = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = c0, .l_len = c1 - c0};
    long pid = fcntl(*fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK ? (long)who.l_pid : 0;
    close(*fd);
    *fd = -1;
    if (e != EACCES && e != EAGAIN)
        return hgv_error_set(err, HGV_ERR_IO, "hgv_study_run", "cannot lock %s: %s", path, strerror(e));
    return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_run",
                         "%s is in use: another hgvopt run (pid %ld) is working on these points; wait for it to "
                         "end, or use another --out",
                         out, pid);
}

static hgv_status check_options(const hgv_study *s, const hgv_study_run_options *o, hgv_error *err)
{
    if (o->jobs < 1 || o->jobs > 64)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_run", "jobs must be 1 .. 64, got %d", o->jobs);
    if (o->nshards < 1 || o->shard < 1 || o->shard > o->nshards)
        return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_run", "shard %d/%d: need 1 <= K <= N", o->shard,
                             o->nshards);
    if (s->npoints < 1) return hgv_error_set(err, HGV_ERR_INPUT, "hgv_study_run", "the study has no points");
    return HGV_OK;
}

/* Index of the chain that point i starts. */
static int chain_index(const hgv_study *s, int i)
{
    int c = 0;
    for (int k = 1; k <= i && k < s->npoints; k++)
        c += s->points[k].chain_start;
    return c;
}

hgv_status hgv_study_run(const hgv_study *s, const hgv_problem *base, const char *out,
                         const hgv_study_run_options *o, hgv_study_stats *stats, hgv_error *err)
{
    double t0 = hgv_clock_s();
    memset(stats, 0, sizeof *stats);
    hgv_status st = check_options(s, o, err);
    if (st == HGV_OK) st = prepare_dir(s, out, err);
    if (st) return st;
    int first, end, lock = -1;
    hgv_study_shard_range(s, o->shard, o->nshards, &first, &end);
    worker w = {s, base, out, o, 0, -1, 0, end - first, 0, 0, 0, 0, 0};
    int c0 = chain_index(s, first), c1 = first < end ? chain_index(s, end - 1) + 1 : c0;
    int n = o->jobs < c1 - c0 ? o->jobs : c1 - c0;
    st = lock_chains(out, c0, c1, &lock, err);
    if (st == HGV_OK) st = hgv_study_write_manifest(s, out, err);
    if (st == HGV_OK) { /* a killed run's temporaries (base/atomic.h) */
        char path[1100];
        hgv_atomic_clean_dir(out);
        if (hgv_study_path(path, sizeof path, out, "points", NULL) == HGV_OK) hgv_atomic_clean_dir(path);
    }
    if (st == HGV_OK && n <= 1)
        st = run_range(&w, first, end, err);
    else if (st == HGV_OK)
        st = run_parallel(&w, c0, c1, n, err);
    if (lock >= 0) close(lock);
    stats->total = s->npoints;
    stats->assigned = end - first;
    stats->kept = w.kept, stats->evaluated = w.evaluated, stats->implied = w.implied, stats->failed = w.failed,
    stats->stopped = w.stopped;
    stats->wall_s = hgv_clock_s() - t0;
    return st;
}
