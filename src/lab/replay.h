/* replay.h — a recorded file as the source of a run (the replay driver).
 *
 * A file shakelab wrote carries the channel map it was recorded with, its
 * channels in map order (file channel c is the map's channel c, whatever
 * the driver's input was; runmeta's driver_inputN says which). So it
 * replays through that stored map: a map given beside it must agree with
 * it (as stored, or as recorded, with the driver's inputs), channel by
 * channel in order, input, role, unit and conversion; the first difference
 * is named. The run it was keeps its metadata (record name, targets, rep)
 * unless the new run is given its own, and the new run records where it
 * came from: that run, its store, its file's SHA-256.
 * Any other file (sox's, say) needs a map, as before. */
#ifndef SL_LAB_REPLAY_H
#define SL_LAB_REPLAY_H

#include <stdint.h>

#include "formats/chanmap.h"
#include "model/err.h"

struct sl_lab_source {
    int shakelab;          /* a file shakelab wrote: the rest is set */
    struct sl_chanmap map; /* the map to replay it through */
    char *record_name;     /* NULL: none */
    double target_hpga_g, target_k;
    long rep;
    int64_t run_id;  /* the run it was */
    char *store;     /* that run's store */
    char sha256[65]; /* the file's */
};

/* given: the map given with --channels, or NULL. -1 when a file of
 * shakelab's disagrees with the given map, or another file comes without
 * one. */
int sl_lab_replay_source(const char *path, const struct sl_chanmap *given,
                         struct sl_lab_source *src, struct sl_err *err);
void sl_lab_source_free(struct sl_lab_source *src);

#endif
