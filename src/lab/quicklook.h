/* quicklook.h — a run's quick look (report/quicklook.h) from the store and
 * the run's file: written by record beside each run file, and by
 * `runs show N --html FILE`. */
#ifndef SL_LAB_QUICKLOOK_H
#define SL_LAB_QUICKLOOK_H

#include <stdint.h>

struct sl_err;
struct sl_store;

/* where a run file's quick look goes: beside it, the name's extension
 * replaced by .html (malloc'd; NULL out of memory) */
char *sl_lab_quicklook_path(const char *run_file);

/* run_id's quick look written to path, whole or not at all: its row, its
 * reduction and flags, its file's channels, and the model re-solved at its
 * stored friction (the identified mu_d's, else the friction tests') on the
 * table's channels with the stored offsets taken off. -1 with the reason
 * (no such run, no file, the file not the run's own, a file not written). */
int sl_lab_quicklook(struct sl_store *st, int64_t run_id, const char *path, struct sl_err *err);

/* After run_id is reduced again: its quick look beside its file (file: the
 * run's file as opened) rewritten from the store as it is now, where one is
 * there, so that no page beside a run shows an old reduction. 1 rewritten,
 * 0 none there; -1 when it cannot be rewritten: then it is removed, and err
 * says why. */
int sl_lab_quicklook_refresh(struct sl_store *st, int64_t run_id, const char *file,
                             struct sl_err *err);

#endif
