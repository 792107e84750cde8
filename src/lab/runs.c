/* runs.c — runs after they were recorded (see runs.h). */
#include "runs.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "acq/acq.h"
#include "formats/chanfile.h"
#include "formats/hash.h"
#include "lab/drive.h"
#include "lab/quicklook.h"
#include "lab/runfile.h"
#include "lab/runmodel.h"
#include "model/paper.h"
#include "store/friction.h"
#include "store/runs.h"
#include "store/store.h"

/* the recorder of a run marked recording is gone: its file is not locked */
static int recorder_gone(const char *path)
{
    return !*path || sl_acq_lock_free(path) != 0;
}

int sl_lab_runs_refresh(struct sl_store *st, struct sl_err *err)
{
    if (sl_store_readonly(st))
        return 0;
    struct sl_run_ref *runs;
    size_t n;
    if (sl_store_runs_recording(st, &runs, &n, err) < 0)
        return -1;
    int rc = 0;
    for (size_t i = 0; i < n && rc == 0; i++)
        if (recorder_gone(runs[i].file_path))
            rc = sl_store_run_mark_interrupted(st, runs[i].run_id, err);
    sl_run_refs_free(runs, n);
    return rc;
}

/* each run's surface's mu_d from its friction tests (the report's scale),
 * where it has tests: what mu_d identified is compared with; and whether
 * its model at the achieved input was solved at another */
static int friction_mu_d(struct sl_store *st, struct sl_run_row *rows, size_t n, struct sl_err *err)
{
    for (size_t i = 0; i < n; i++) {
        size_t j = 0; /* an earlier run of the same surface has it already */
        while (j < i && strcmp(rows[j].surface, rows[i].surface))
            j++;
        if (j < i) {
            rows[i].mu_d_friction = rows[j].mu_d_friction;
        } else if (*rows[i].surface) {
            struct sl_lab_friction_mu f;
            if (sl_lab_friction_mu(st, rows[i].surface, &f, err) < 0)
                return -1;
            rows[i].mu_d_friction = f.mu_d;
        }
        double now = rows[i].mu_d_friction, was = rows[i].model[SL_MODEL_FRICTION].mu_d;
        rows[i].model_stale = *rows[i].model_vertical && !isnan(now) && !(was == now);
    }
    return 0;
}

int sl_lab_run_row(struct sl_store *st, int64_t run_id, struct sl_run_row *row, struct sl_err *err)
{
    int found = sl_lab_runs_refresh(st, err) < 0 ? -1 : sl_store_run_row(st, run_id, row, err);
    if (found == 1 && friction_mu_d(st, row, 1, err) < 0) {
        sl_run_row_free(row);
        return -1;
    }
    return found;
}

int sl_lab_runs_list(struct sl_store *st, struct sl_run_row **rows, size_t *n, struct sl_err *err)
{
    if (sl_lab_runs_refresh(st, err) < 0 || sl_store_runs_list(st, rows, n, err) < 0)
        return -1;
    if (friction_mu_d(st, *rows, *n, err) < 0) {
        sl_run_rows_free(*rows, *n);
        return -1;
    }
    for (size_t i = 0; i < *n; i++)
        if (!strcmp((*rows)[i].status, "recording") && recorder_gone((*rows)[i].file_path)) {
            char *s = strdup("interrupted");
            if (!s) {
                sl_run_rows_free(*rows, *n);
                return sl_err_set(err, "out of memory");
            }
            free((*rows)[i].status);
            (*rows)[i].status = s;
        }
    return 0;
}

int sl_lab_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
                          const struct sl_reduction *red, struct sl_err *err)
{
    char proc[1024];
    if (sl_reduce_processing_json(o, proc, sizeof proc) < 0)
        return sl_err_set(err, "reduce: the processing does not fit its record");
    return sl_store_reduction_save(st, run_id, red, proc, err);
}

/* one run to reduce: what the store says of it, read first; the work on
 * its file, which needs no store (a worker thread's); the result, stored
 * after, in the order the runs were given */
struct reduce_job {
    int64_t run_id;
    struct sl_run_info ri;
    struct sl_lab_drive drive;
    struct sl_lab_friction_mu fric; /* its surface's */
    struct sl_reduction red;
    struct sl_err err;
    int rc; /* 0: to do, then done; -1: failed, err says why */
};

static void job_prepare(struct sl_store *st, int64_t run_id, struct reduce_job *j)
{
    memset(&j->ri, 0, sizeof j->ri);
    j->run_id = run_id;
    int found = sl_store_run_get(st, run_id, &j->ri, &j->err);
    if (found == 0)
        sl_err_set(&j->err, "%s: no run %lld", sl_store_path(st), (long long)run_id);
    j->rc =
        found == 1 &&
                sl_lab_drive_resolve(st, j->ri.driver_uri, j->ri.record_name, j->ri.target_hpga_g,
                                     j->ri.plan_run_id, &j->drive, &j->err) == 0 &&
                sl_lab_friction_mu(st, j->ri.surface, &j->fric, &j->err) == 0
            ? 0
            : -1;
}

static void job_work(struct reduce_job *j, const char *ident, const struct sl_reduce_opts *o)
{
    if (j->rc < 0)
        return;
    struct sl_lab_runfile_ref ref = {.run_id = j->run_id,
                                     .path = j->ri.file_path,
                                     .ident = ident,
                                     .sha256 = j->ri.sha256,
                                     .targets = {j->ri.target_hpga_g, j->ri.target_k,
                                                 j->ri.marker_left_m, j->ri.marker_right_m}};
    struct sl_lab_runfile rf;
    if (sl_lab_runfile_open_ref(&ref, &rf, &j->err) < 0) {
        j->rc = -1;
        return;
    }
    j->rc = sl_lab_runfile_reduce(&rf, o, &j->drive, &j->fric, &j->red, &j->err);
    sl_lab_runfile_close(&rf);
}

/* the jobs of a batch shared among threads, each taking the next */
struct job_pool {
    struct reduce_job *jobs;
    size_t n, next;
    pthread_mutex_t lock;
    const char *ident;
    const struct sl_reduce_opts *o;
};

static void *job_worker(void *arg)
{
    struct job_pool *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        size_t i = p->next++;
        pthread_mutex_unlock(&p->lock);
        if (i >= p->n)
            return NULL;
        job_work(&p->jobs[i], p->ident, p->o);
    }
}

static void jobs_work(struct reduce_job *jobs, size_t n, const char *ident,
                      const struct sl_reduce_opts *o, int threads)
{
    struct job_pool p = {.jobs = jobs, .n = n, .ident = ident, .o = o};
    pthread_t tid[64];
    int started = 0;
    if (threads > 1 && n > 1 && pthread_mutex_init(&p.lock, NULL) == 0) {
        /* a thread that cannot start leaves its share to the others */
        while (started < threads - 1 && started < 64 && (size_t)started + 1 < n &&
               pthread_create(&tid[started], NULL, job_worker, &p) == 0)
            started++;
        job_worker(&p);
        for (int t = 0; t < started; t++)
            pthread_join(tid[t], NULL);
        pthread_mutex_destroy(&p.lock);
        return;
    }
    for (size_t i = 0; i < n; i++)
        job_work(&jobs[i], ident, o);
}

/* runs reduced a batch at a time: BATCH jobs hold their reductions */
enum { BATCH = 64 };

static int reduce_ids(struct sl_store *st, const int64_t *ids, size_t n,
                      const struct sl_reduce_opts *o, int threads,
                      void (*failed)(void *user, int64_t run_id, const char *msg), void *user,
                      size_t *done, size_t *bad, struct sl_err *err)
{
    char ident[33];
    if (sl_store_identity(st, ident, err) < 0)
        return -1;
    struct reduce_job *jobs = malloc((n < BATCH ? (n ? n : 1) : BATCH) * sizeof *jobs);
    if (!jobs)
        return sl_err_set(err, "out of memory");
    for (size_t at = 0; at < n; at += BATCH) {
        size_t m = n - at < BATCH ? n - at : BATCH;
        for (size_t i = 0; i < m; i++)
            job_prepare(st, ids[at + i], &jobs[i]);
        jobs_work(jobs, m, ident, o, threads);
        for (size_t i = 0; i < m; i++) {
            struct reduce_job *j = &jobs[i];
            if (j->rc == 0 && sl_lab_reduction_save(st, j->run_id, o, &j->red, &j->err) < 0)
                j->rc = -1;
            struct sl_err qe;
            if (j->rc == 0 && sl_lab_quicklook_refresh(st, j->run_id, j->ri.file_path, &qe) < 0 &&
                failed)
                failed(user, j->run_id, qe.msg); /* reduced: its stale page removed */
            if (j->rc < 0) {
                if (failed)
                    failed(user, j->run_id, j->err.msg);
                (*bad)++;
            } else {
                (*done)++;
            }
            sl_run_info_free(&j->ri);
        }
    }
    free(jobs);
    return 0;
}

int sl_lab_reduce(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
                  struct sl_err *err)
{
    char ident[33];
    if (sl_store_identity(st, ident, err) < 0)
        return -1;
    struct reduce_job *j = malloc(sizeof *j);
    if (!j)
        return sl_err_set(err, "out of memory");
    job_prepare(st, run_id, j);
    job_work(j, ident, o);
    int rc = j->rc == 0 ? sl_lab_reduction_save(st, run_id, o, &j->red, err) : -1;
    if (j->rc < 0)
        sl_err_set(err, "%s", j->err.msg);
    if (rc == 0 && sl_lab_quicklook_refresh(st, run_id, j->ri.file_path, err) < 0)
        rc = -1; /* reduced, but its stale quick look removed: err says so */
    sl_run_info_free(&j->ri);
    free(j);
    return rc;
}

int sl_lab_reduce_runs(struct sl_store *st, const int64_t *ids, size_t n,
                       const struct sl_reduce_opts *o, int threads,
                       void (*failed)(void *user, int64_t run_id, const char *msg), void *user,
                       size_t *done, struct sl_err *err)
{
    *done = 0;
    int64_t *all = NULL;
    if (!ids) {
        if (sl_store_runs_reducible(st, &all, &n, err) < 0)
            return -1;
        ids = all;
    }
    int rc = sl_store_begin(st, err);
    size_t bad = 0;
    if (rc == 0 && reduce_ids(st, ids, n, o, threads, failed, user, done, &bad, err) < 0) {
        sl_store_rollback(st);
        rc = -1;
        *done = 0;
    } else if (rc == 0 && bad) {
        sl_store_rollback(st);
        rc = sl_err_set(err, "%zu of %zu runs could not be reduced: nothing was stored", bad, n);
        *done = 0;
    } else if (rc == 0 && sl_store_commit(st, err) < 0) {
        sl_store_rollback(st);
        rc = -1;
    }
    free(all);
    return rc;
}

/* the processing the run was last reduced with (the defaults where it says
 * nothing, as an older reduction may), so that a change reduces it as
 * before */
static int processing_of(struct sl_store *st, int64_t run_id, struct sl_reduce_opts *o,
                         struct sl_err *err)
{
    sl_reduce_defaults(o);
    static const char *const paths[] = {
        "$.pre_event_s",    "$.onset_g",       "$.lowpass.cutoff_hz", "$.lowpass.order",
        "$.spike_fraction", "$.clip_fraction", "$.pre_noise_g",       "$.pre_noise_lvdt_m",
        "$.hpga_tolerance", "$.k_tolerance",   "$.marker_tolerance",  "$.slide_speed_ms"};
    enum { N = sizeof paths / sizeof paths[0] };
    double v[N];
    int found = sl_store_reduction_numbers(st, run_id, paths, N, v, err);
    if (found <= 0)
        return found;
    double *dst[N] = {
        &o->pre_event_s,    &o->onset_g,       &o->lowpass_hz,       NULL,
        &o->spike_fraction, &o->clip_fraction, &o->pre_noise_g,      &o->pre_noise_lvdt_m,
        &o->hpga_tolerance, &o->k_tolerance,   &o->marker_tolerance, &o->slide_speed_ms};
    for (size_t i = 0; i < N; i++)
        if (dst[i] && !isnan(v[i]))
            *dst[i] = v[i];
    if (!isnan(v[3]))
        o->lowpass_order = (int)v[3];
    if (isnan(v[2])) /* "lowpass": null */
        o->lowpass_hz = 0;
    return 1;
}

int sl_lab_run_change(struct sl_store *st, int64_t run_id, const struct sl_run_change *c, size_t n,
                      const char *why, struct sl_err *err)
{
    int reduce = 0;
    for (size_t i = 0; i < n; i++)
        reduce |= !strncmp(c[i].field, "target_", 7) || !strncmp(c[i].field, "marker_", 7);
    if (sl_store_begin(st, err) < 0)
        return -1;
    int found = sl_store_run_change(st, run_id, c, n, why, err);
    struct sl_run_info ri;
    if (found == 1 && reduce && sl_store_run_get(st, run_id, &ri, err) == 1) {
        /* a run with a file and finished: its deviations, flags and the
         * markers' check follow its targets and markers */
        int has_file = *ri.file_path && strcmp(ri.status, "recording");
        sl_run_info_free(&ri);
        struct sl_reduce_opts ro;
        if (has_file &&
            (processing_of(st, run_id, &ro, err) < 0 || sl_lab_reduce(st, run_id, &ro, err) < 0))
            found = -1;
    }
    if (found == 1 && sl_store_commit(st, err) < 0)
        found = -1;
    if (found != 1)
        sl_store_rollback(st); /* nothing is kept without its reduction */
    return found;
}

int sl_lab_run_delete(struct sl_store *st, int64_t run_id, int files, char **file,
                      struct sl_err *err)
{
    int found = sl_store_run_delete(st, run_id, file, err);
    if (found == 1 && files && **file && unlink(*file) < 0 && errno != ENOENT)
        return sl_err_set(err, "run %lld deleted from the store, but its file %s stays: %s",
                          (long long)run_id, *file, strerror(errno));
    return found;
}

int sl_lab_recover(struct sl_store *st, int64_t run_id, struct sl_lab_recovered *r,
                   struct sl_err *err)
{
    memset(r, 0, sizeof *r);
    if (sl_lab_runs_refresh(st, err) < 0)
        return -1;
    struct sl_run_info ri;
    int found = sl_store_run_get(st, run_id, &ri, err);
    if (found < 0)
        return -1;
    if (found == 0)
        return sl_err_set(err, "%s: no run %lld", sl_store_path(st), (long long)run_id);
    int rc = 0;
    if (!strcmp(ri.status, "recording"))
        rc = sl_err_set(err, "run %lld is still being recorded (its file is locked)",
                        (long long)run_id);
    else if (strcmp(ri.status, "interrupted"))
        rc = sl_err_set(err, "run %lld is %s, not interrupted: nothing to recover",
                        (long long)run_id, ri.status);
    r->path = ri.file_path;
    ri.file_path = NULL;
    sl_run_info_free(&ri);
    if (rc < 0)
        return -1;
    /* a run marked interrupted while its recorder was starting, by an older
     * shakelab: still held, it is not dead */
    if (sl_acq_lock_free(r->path) == 0)
        return sl_err_set(err, "run %lld is still being recorded (its file is locked)",
                          (long long)run_id);
    struct sl_chanfile_info info;
    struct sl_chanfile *f = sl_chanfile_open(r->path, &info, err);
    if (!f)
        return -1;
    r->frames = info.frames;
    int own = sl_lab_runfile_own(st, run_id, r->path, info.run_ini, NULL, err);
    sl_chanfile_close(f, NULL);
    sl_chanfile_info_free(&info);
    if (own < 0)
        return -1;
    if (sl_sha256_file(r->path, r->sha256, err) < 0 ||
        sl_store_run_end(st, run_id, "aborted", r->frames, r->sha256,
                         "recovered after the recorder died", err) < 0)
        return -1;
    struct sl_reduce_opts ro;
    sl_reduce_defaults(&ro);
    r->reducible = r->frames >= 3;
    r->reduced = r->reducible && sl_lab_reduce(st, run_id, &ro, &r->reduce_err) == 0;
    return 0;
}

void sl_lab_recovered_free(struct sl_lab_recovered *r)
{
    free(r->path);
    r->path = NULL;
}
