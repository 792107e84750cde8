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

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

struct sl_err;
struct sl_channel;

#define SL_DRIVER_VERSION 1
#define SL_DRIVER_MAX_CHANNELS 64

enum sl_raw_kind {
    SL_RAW_INT32 = 1, /* frames are int32_t */
    SL_RAW_DOUBLE = 2 /* frames are double */
};

/* The drive a source plays: a record file as formats/record.h reads it
 * (dt_s <= 0: the file's own; unit "" : g), scaled so its peak is hpga_g;
 * or (drive_file 1) a drive file (formats/drivefile.h) played as it is. */
struct sl_drive_input {
    char path[4096];
    double dt_s;
    char unit[16];
    double hpga_g;
    int drive_file;
};

/* What the driver delivers, filled in by open. */
struct sl_stream_info {
    double rate_hz;        /* frames per second */
    size_t nchan;          /* samples per frame, in the order requested */
    enum sl_raw_kind kind; /* type of a sample */
    int bits;              /* significant bits of an integer sample (PCM width) */
    uint64_t frames;       /* frames the source holds, 0 if unbounded */
    int realtime;          /* 1 if the source paces itself (hardware) */
    int32_t count_offset;  /* stored = count - count_offset (unsigned ADC counts) */
    /* per channel, stored sample -> physical value (V for comedi; identity
     * for replay and sim): sum of phys[c][k] (x - phys_origin[c])^k */
    double phys[SL_DRIVER_MAX_CHANNELS][4];
    double phys_origin[SL_DRIVER_MAX_CHANNELS];
    /* per channel, the converter's end codes as stored (integer samples):
     * a sample at either is saturated. lo == hi: not known */
    int32_t code_lo[SL_DRIVER_MAX_CHANNELS], code_hi[SL_DRIVER_MAX_CHANNELS];
    /* INI lines the driver adds about its conversion: two short lines for
     * each of 64 channels and a few of its own, a path among them */
    char calibration[16384];
};

/* The physical value of a stored sample of channel c. */
static inline double sl_stream_phys(const struct sl_stream_info *si, size_t c, double x)
{
    double u = x - si->phys_origin[c];
    return si->phys[c][0] + u * (si->phys[c][1] + u * (si->phys[c][2] + u * si->phys[c][3]));
}

/* Identity conversions for nchan channels (replay, sim). */
static inline void sl_stream_phys_identity(struct sl_stream_info *si)
{
    for (size_t c = 0; c < SL_DRIVER_MAX_CHANNELS; c++) {
        si->phys[c][0] = si->phys[c][2] = si->phys[c][3] = 0.0;
        si->phys[c][1] = 1.0;
        si->phys_origin[c] = 0.0;
    }
}

/* A drive signal played on a board's analogue output (sl_driver.play). */
#define SL_PLAY_MAX_CHANNELS 8
struct sl_play {
    size_t n, nchan;                /* frames, and channels a frame */
    const double *volts;            /* n x nchan, interleaved */
    int chan[SL_PLAY_MAX_CHANNELS]; /* the output channel of each */
    double rate_hz;
    volatile sig_atomic_t *stop; /* set (by a signal): stop at once; NULL: none */
};
/* What the board did: frames it took from its buffer, the time from the
 * start to the last, the rate it was asked, whether it ran out of samples
 * (an underrun: the drive was not fed fast enough) or was stopped, and per
 * channel the last code sent and the code read back by instruction after
 * the end (-1: the board reads none back). */
struct sl_play_report {
    size_t consumed, buffer_bytes;
    double elapsed_s, rate_hz;
    int underrun, stopped;
    long last_code[SL_PLAY_MAX_CHANNELS], readback_code[SL_PLAY_MAX_CHANNELS];
    double readback_v[SL_PLAY_MAX_CHANNELS];
};

struct sl_driver {
    int version;             /* SL_DRIVER_VERSION */
    const char *prefix;      /* the URI prefix before ':' */
    const char *description; /* one line for `record --driver list` */
    /* options: the URI after "prefix:"; chans: the channel map's channels
     * (input, comedi range and aref, calibration). Returns a context or NULL. */
    void *(*open)(const char *options, const struct sl_channel *chans, size_t nchan, double rate_hz,
                  struct sl_stream_info *info, struct sl_err *err);
    int (*start)(void *ctx, struct sl_err *err);
    /* Up to max_frames frames into buf (int32_t or double, nchan interleaved).
     * Returns the frames read, 0 at the end of the source, -1 on error. */
    long (*read)(void *ctx, void *buf, size_t max_frames, struct sl_err *err);
    int (*stop)(void *ctx, struct sl_err *err);
    void (*close)(void *ctx);
    /* The motion the source plays on the table, when it plays one (sim: its
     * motion= record): 1 with it in *in, 0 when the source plays none (a
     * NULL input: none), -1 when the options do not parse. */
    int (*input)(const char *options, struct sl_drive_input *in, struct sl_err *err);
    /* A digital line's state, for a trigger polled at the scan rate: 0 or 1
     * in *bit; -1 naming the subdevice or line when the board has none
     * (NULL: the source has no lines). */
    int (*dio_read)(void *ctx, int subdev, int line, int *bit, struct sl_err *err);
    /* start on the board's own external trigger line instead of at once
     * (comedi: start_src TRIG_EXT, the line as start_arg): -1, and nothing
     * started, when the board cannot (NULL: no external start) */
    int (*start_external)(void *ctx, int line, struct sl_err *err);
    /* A drive signal on the board's analogue output, as one asynchronous
     * command started by its internal trigger (NULL: the source has no
     * analogue output):
     *  - play_open: the command given and the buffer's first part written,
     *    nothing played yet; NULL when it cannot play (no analogue output,
     *    a rate, channel or voltage it refuses), nothing sent;
     *  - play_start: the internal trigger, the board begins;
     *  - play_finish: fed as the buffer drains until the last frame is
     *    played: 0 with what happened in *r (an underrun or a stop is 0 too,
     *    said in r), -1 on another failure;
     *  - play_close: stopped if still playing, and freed.
     * p need last only until play_open returns, but for p->stop, which
     * play_finish watches. */
    void *(*play_open)(const char *options, const struct sl_play *p, struct sl_err *err);
    int (*play_start)(void *pctx, struct sl_err *err);
    int (*play_finish)(void *pctx, struct sl_play_report *r, struct sl_err *err);
    void (*play_close)(void *pctx);
};

/* The drivers this build has, NULL-terminated; comedi only when built. */
const struct sl_driver *const *sl_drivers(void);
/* The driver for a URI "prefix:options" (options set past the colon), or NULL. */
const struct sl_driver *sl_driver_find(const char *uri, const char **options);
/* The motion a run's driver URI plays (sl_driver.input): 1, 0 when it plays
 * none or the driver is not in this build, -1 when its options do not parse. */
int sl_driver_input(const char *uri, struct sl_drive_input *in, struct sl_err *err);
#endif
