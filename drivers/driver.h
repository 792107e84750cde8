/* driver.h — the data-acquisition driver interface (one version, few operations).
 *
 * A driver turns a URI into a stream of frames: `comedi:/dev/comedi0`,
 * `replay:FILE`, `sim:OPTIONS`. The static table in drivers.c picks the driver
 * by the URI's prefix; comedi is there only when libcomedi was found. Every
 * driver file ends in one `const struct sl_driver`, its version field first;
 * an operation a driver lacks is NULL and the caller answers "not supported".
 *
 * Frames are raw: integer counts for integer sources (as they will be stored,
 * losslessly, in integer PCM), values as stored for float sources. The
 * channel map's calibration turns raw into units, outside the driver. */
#ifndef SL_DRIVER_H
#define SL_DRIVER_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

#define SL_DRIVER_VERSION 1

enum sl_raw_kind {
    SL_RAW_INT32 = 1, /* frames are int32_t */
    SL_RAW_DOUBLE = 2 /* frames are double */
};

/* What the channel map asks of one driver channel. */
struct sl_chan_req {
    int input; /* driver channel, from 0 */
    int range; /* comedi range index, -1 if not given */
    int aref;  /* comedi analog reference (AREF_*), -1 if not given */
};

/* What the driver delivers, filled in by open. */
struct sl_stream_info {
    double rate_hz;        /* frames per second */
    size_t nchan;          /* samples per frame, in the order requested */
    enum sl_raw_kind kind; /* type of a sample */
    int bits;              /* significant bits of an integer sample (PCM width) */
    uint64_t frames;       /* frames the source holds, 0 if unbounded */
    int realtime;          /* 1 if the source paces itself (hardware) */
};

struct sl_driver {
    int version;             /* SL_DRIVER_VERSION */
    const char *prefix;      /* the URI prefix before ':' */
    const char *description; /* one line for `record --driver list` */
    /* options: the URI after "prefix:". Returns a context or NULL. */
    void *(*open)(const char *options, const struct sl_chan_req *chans, size_t nchan,
                  double rate_hz, struct sl_stream_info *info, struct sl_err *err);
    int (*start)(void *ctx, struct sl_err *err);
    /* Up to max_frames frames into buf (int32_t or double, nchan interleaved).
     * Returns the frames read, 0 at the end of the source, -1 on error. */
    long (*read)(void *ctx, void *buf, size_t max_frames, struct sl_err *err);
    int (*stop)(void *ctx, struct sl_err *err);
    void (*close)(void *ctx);
};

#endif
