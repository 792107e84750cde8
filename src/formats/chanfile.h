/* chanfile.h — channel files: a run's raw samples through libsndfile.
 *
 * Written as WAV with the header rewritten on every write
 * (SFC_SET_UPDATE_HEADER_AUTO) so that a recorder killed at any instant
 * leaves a file that libsndfile and sox read up to the last sync. Integer
 * counts go to PCM_16 or PCM_32 losslessly, float sources to FLOAT or DOUBLE.
 * The run's metadata travels inside the file, ahead of the samples, in two
 * chunks of INI text: "slrn" (the run and how its samples were stored, whose
 * lines runmeta.h owns) and "slmp" (the channel map with its calibration,
 * chanmap.h's format), so a file replays without the store.
 *
 * Any file libsndfile reads (WAV, FLAC, W64, CAF, AIFF, ...) opens for
 * reading: raw integers for integer PCM, values as stored for float data. */
#ifndef SL_CHANFILE_H
#define SL_CHANFILE_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

enum sl_cf_kind {
    SL_CF_INT16 = 1,  /* PCM_16; frames given as int32_t in [-32768, 32767] */
    SL_CF_INT32 = 2,  /* PCM_32; frames given as int32_t */
    SL_CF_FLOAT = 3,  /* FLOAT; frames given as double */
    SL_CF_DOUBLE = 4, /* DOUBLE; frames given as double */
    SL_CF_INT24 = 5   /* PCM_24; frames given as int32_t in [-2^23, 2^23) */
};

struct sl_chanfile;

/* A new file: one that exists already is refused, untouched. */
struct sl_chanfile *sl_chanfile_create(const char *path, int nchan, double rate_hz,
                                       enum sl_cf_kind kind, const char *run_ini,
                                       const char *map_ini, const char *comment,
                                       struct sl_err *err);
/* frames: int32_t for the integer kinds, double for the float kinds; on a
 * failure *written (if not NULL) says how many frames did reach the file */
int sl_chanfile_write(struct sl_chanfile *f, const void *frames, size_t n, size_t *written,
                      struct sl_err *err);
/* data and header to the disk now */
int sl_chanfile_sync(struct sl_chanfile *f, struct sl_err *err);

struct sl_chanfile_info {
    int channels;
    double rate_hz;
    uint64_t frames;
    int is_int;           /* 1: read gives int32_t raw counts; 0: doubles as stored */
    int bits;             /* integer PCM width */
    enum sl_cf_kind kind; /* the kind to write a copy with */
    char format[64];
    char *run_ini; /* "slrn" chunk, malloc'd, or NULL */
    char *map_ini; /* "slmp" chunk, malloc'd, or NULL */
};

struct sl_chanfile *sl_chanfile_open(const char *path, struct sl_chanfile_info *info,
                                     struct sl_err *err);
/* Up to max frames; returns frames read, 0 at the end, -1 on error. */
long sl_chanfile_read(struct sl_chanfile *f, void *frames, size_t max, struct sl_err *err);
void sl_chanfile_info_free(struct sl_chanfile_info *info);
/* Closes a reader or a writer; a writer's close syncs first. */
int sl_chanfile_close(struct sl_chanfile *f, struct sl_err *err);

#endif
