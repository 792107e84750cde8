/* runfile.h — a stored run's file opened for reading, with what converts
 * its samples exactly as they were converted while the run was recorded:
 * stored sample -> the driver's physical value (the file's runmeta lines)
 * -> the unit of the map stored in the file -> SI. The reduction and the
 * report read runs through here and nowhere else. */
#ifndef SL_LAB_RUNFILE_H
#define SL_LAB_RUNFILE_H

#include <stddef.h>
#include <stdint.h>

#include "formats/chanfile.h"
#include "formats/chanmap.h"
#include "reduce/reduce.h"

struct sl_err;
struct sl_store;

struct sl_lab_runfile {
    char *path;
    struct sl_reduce_targets targets; /* the run's targets and markers, from the store */
    struct sl_chanfile *f;
    struct sl_chanfile_info info;
    struct sl_chanmap *map; /* the map inside the file */
    struct sl_si_conv conv[SL_MAX_CHANNELS];
    size_t col[SL_MAX_CHANNELS]; /* map channel c is file channel col[c] */
};
/* Is the file at path run_id's own? Its metadata names the run and (in files
 * written since stores had an identity) this store, and its SHA-256 is the
 * one stored when the run ended (sha256 NULL or "": not checked). 0, or -1
 * saying whose it is. */
int sl_lab_runfile_own(struct sl_store *st, int64_t run_id, const char *path, const char *run_ini,
                       const char *sha256, struct sl_err *err);
/* The same check without a store: the identity of the store (ident) given. */
int sl_lab_runfile_is(int64_t run_id, const char *ident, const char *path, const char *run_ini,
                      const char *sha256, struct sl_err *err);
/* What the store says of a run's file, to open it where the store is not
 * at hand (a worker thread): its path, the store's identity, the SHA-256
 * (NULL or "": not checked) and the run's targets. */
struct sl_lab_runfile_ref {
    int64_t run_id;
    const char *path, *ident, *sha256;
    struct sl_reduce_targets targets;
};
int sl_lab_runfile_open_ref(const struct sl_lab_runfile_ref *ref, struct sl_lab_runfile *rf,
                            struct sl_err *err);
/* The run's file, positioned at its first frame; -1 with the reason when the
 * run is not in the store, has no file, the file is not one of shakelab's
 * or not the run's own (sl_lab_runfile_own). */
int sl_lab_runfile_open(struct sl_store *st, int64_t run_id, struct sl_lab_runfile *rf,
                        struct sl_err *err);
/* A file shakelab recorded, by its path, without a store (targets not
 * given): the map inside it and its conversions; -1 with the reason. */
int sl_lab_runfile_at(const char *path, struct sl_lab_runfile *rf, struct sl_err *err);
void sl_lab_runfile_close(struct sl_lab_runfile *rf);
/* the file reduced as `reduce` does, from its first frame to its last,
 * its table motion checked against drive (NULL: not checked; lab/drive.h)
 * and the model solved at its achieved input at fric (NULL: no friction
 * tests; lab/runmodel.h) */
struct sl_lab_drive;
struct sl_lab_friction_mu;
int sl_lab_runfile_reduce(struct sl_lab_runfile *rf, const struct sl_reduce_opts *o,
                          const struct sl_lab_drive *drive, const struct sl_lab_friction_mu *fric,
                          struct sl_reduction *out, struct sl_err *err);
/* room for `frames` raw frames of the file (malloc'd) */
void *sl_lab_runfile_buffer(const struct sl_lab_runfile *rf, size_t frames);

/* A run's channels whole, in SI, as the reduction sees them: ch[c].x points
 * into si; rate and the targets beside. */
struct sl_lab_series {
    struct sl_chanmap *map; /* the names the channels point to */
    double *si;
    struct sl_reduce_channel ch[SL_MAX_CHANNELS];
    size_t n, nchan;
    double rate_hz;
    struct sl_reduce_targets targets;
};
int sl_lab_series_load(struct sl_store *st, int64_t run_id, struct sl_lab_series *rs,
                       struct sl_err *err);
void sl_lab_series_free(struct sl_lab_series *rs);

#endif
