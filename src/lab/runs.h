/* runs.h — runs after they were recorded: reduced again from their files
 * (reduce, runs set), finalised after their recorder died (recover), and
 * the run log kept honest about runs whose recorder is gone. */
#ifndef SL_LAB_RUNS_H
#define SL_LAB_RUNS_H

#include <stddef.h>
#include <stdint.h>

#include "model/err.h"
#include "reduce/reduce.h"

struct sl_store;

/* Runs still marked recording whose recorder no longer holds their file
 * (acq.h's lock) are marked interrupted (nothing, on a read-only store). */
int sl_lab_runs_refresh(struct sl_store *st, struct sl_err *err);

/* The run log (store/runs.h), refreshed first; on a read-only store the
 * runs whose recorder is gone are shown interrupted without storing it. */
struct sl_run_row;
int sl_lab_runs_list(struct sl_store *st, struct sl_run_row **rows, size_t *n, struct sl_err *err);
/* one run's row as the list gives it: 1, 0 when there is no such run */
int sl_lab_run_row(struct sl_store *st, int64_t run_id, struct sl_run_row *row, struct sl_err *err);

/* A reduction into the store, with the processing that made it. */
int sl_lab_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
                          const struct sl_reduction *red, struct sl_err *err);
/* One run reduced again: its file streamed through the reducer that
 * record runs live, chunk by chunk, and the reduction stored. */
int sl_lab_reduce(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
                  struct sl_err *err);
/* Runs reduced again in one transaction: the n given, or (ids NULL) every
 * run that has a file and is not being recorded, their files read and
 * reduced on `threads` threads (the store read before and written after,
 * on this one, in the runs' order: the same results on any number). Each
 * run that cannot be reduced is passed to failed(); then nothing is stored
 * and -1 says how many failed. *done counts the runs reduced. */
int sl_lab_reduce_runs(struct sl_store *st, const int64_t *ids, size_t n,
                       const struct sl_reduce_opts *o, int threads,
                       void (*failed)(void *user, int64_t run_id, const char *msg), void *user,
                       size_t *done, struct sl_err *err);

/* Changes to a run with their history (store/runs.h), and, when its targets
 * or markers change, the run reduced again with the processing it was
 * reduced with (reduce's options, as stored with its reduction), in one
 * transaction: when the reduction fails nothing is kept. 1 done, 0 no such
 * run, -1. */
struct sl_run_change;
int sl_lab_run_change(struct sl_store *st, int64_t run_id, const struct sl_run_change *c, size_t n,
                      const char *why, struct sl_err *err);
/* A failed or aborted run deleted from the store; with files its file too.
 * *file (malloc'd) names it. 1, 0 no such run, -1. */
int sl_lab_run_delete(struct sl_store *st, int64_t run_id, int files, char **file,
                      struct sl_err *err);

/* An interrupted run finalised: the frames its file holds counted, the
 * file hashed, the run marked aborted, and what it holds reduced. */
struct sl_lab_recovered {
    uint64_t frames;
    char *path; /* malloc'd */
    char sha256[65];
    int reducible, reduced; /* as in record.h */
    struct sl_err reduce_err;
};
/* -1 with the reason when there is no such run, it is still being
 * recorded, or it is not interrupted. Free r either way. */
int sl_lab_recover(struct sl_store *st, int64_t run_id, struct sl_lab_recovered *r,
                   struct sl_err *err);
void sl_lab_recovered_free(struct sl_lab_recovered *r);

#endif
