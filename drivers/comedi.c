/* comedi.c — `comedi:/dev/comediN`: a streaming acquisition command.
 *
 * scan_begin TRIG_TIMER at the rate, convert TRIG_TIMER at the shortest the
 * board allows (so the channels of a scan are sampled together, not spread
 * over the scan period as comedi_get_cmd_generic_timed would), one
 * CR_PACK(chan, range, aref) per channel, comedi_command_test until it
 * settles, stop TRIG_NONE and comedi_cancel. Samples are sampl_t or lsampl_t
 * (SDF_LSAMPL); a read may end mid-sample or mid-scan and the rest is carried
 * over. The descriptor is non-blocking and polled. A buffer overrun (EPIPE)
 * fails the run with a clear message after every sample before it.
 *
 * Raw counts are delivered (less count_offset for 16-bit boards, so they fit
 * signed 16-bit PCM). Their physical conversion comes from a soft
 * calibration (comedi_get_softcal_converter) or from the range
 * (comedi_to_phys's linear map), and is written into the file. The soft
 * calibration is the file given as `comedi:/dev/comediN,cal=FILE` (as
 * comedi_soft_calibrate writes them; then it must cover every channel), else
 * for a board that is SDF_SOFT_CALIBRATED its default calibration file when
 * there is one. */
#include <comedilib.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "drivers/driver.h"
#include "formats/chanmap.h"
#include "model/err.h"

struct cdev {
    comedi_t *dev;
    int subdev, fd, lsampl;
    size_t nchan, sample_size;
    unsigned char carry[64 * 4 * 2]; /* a partial scan left from the last read */
    size_t ncarry;
    int32_t offset;
    comedi_cmd cmd;
    unsigned chanlist[SL_MAX_CHANNELS];
    int running;
    int dio_input; /* the trigger's DIO line is set to input */
    char path[256];
};

static const char *cerr(void)
{
    return comedi_strerror(comedi_errno());
}

static void cdev_close(void *ctx)
{
    struct cdev *d = ctx;
    if (!d)
        return;
    if (d->running)
        comedi_cancel(d->dev, (unsigned)d->subdev);
    comedi_close(d->dev);
    free(d);
}

/* DEVICE[,cal=FILE] */
static int parse_options(const char *options, char *path, size_t plen, char *calfile, size_t clen,
                         struct sl_err *err)
{
    size_t n = strcspn(options, ",");
    if (n >= plen)
        return sl_err_set(err, "comedi: the device name is too long");
    memcpy(path, options, n);
    path[n] = 0;
    calfile[0] = 0;
    for (const char *o = options + n; *o == ',';) {
        o++;
        size_t k = strcspn(o, ",");
        if (k > 4 && !strncmp(o, "cal=", 4)) {
            if (k - 4 >= clen)
                return sl_err_set(err, "comedi: cal=FILE: the path is longer than %zu bytes",
                                  clen - 1);
            memcpy(calfile, o + 4, k - 4);
            calfile[k - 4] = 0;
        } else {
            return sl_err_set(err, "comedi: unknown option '%.*s' (comedi:DEVICE[,cal=FILE])",
                              (int)k, o);
        }
        o += k;
    }
    if (*calfile && access(calfile, R_OK) != 0)
        return sl_err_set(err, "comedi: cal=%s: cannot read it: %s", calfile, strerror(errno));
    if (!*path)
        return sl_err_set(err, "comedi: give a device (comedi:/dev/comedi0)");
    if (access(path, F_OK) != 0)
        return sl_err_set(err, "comedi: %s: no such device", path);
    return 0;
}

/* the device and its streaming analog input */
static struct cdev *open_device(const char *path, struct sl_err *err)
{
    struct cdev *d = calloc(1, sizeof *d);
    if (!d)
        return sl_err_set(err, "out of memory"), NULL;
    snprintf(d->path, sizeof d->path, "%s", path);
    if (!(d->dev = comedi_open(path))) {
        sl_err_set(err, "comedi: %s: not a comedi device: %s", path, cerr());
        free(d);
        return NULL;
    }
    d->subdev = comedi_get_read_subdevice(d->dev);
    if (d->subdev < 0)
        d->subdev = comedi_find_subdevice_by_type(d->dev, COMEDI_SUBD_AI, 0);
    if (d->subdev < 0) {
        sl_err_set(err, "comedi: %s (%s) has no analog input that streams", path,
                   comedi_get_board_name(d->dev));
        cdev_close(d);
        return NULL;
    }
    d->lsampl = (comedi_get_subdevice_flags(d->dev, (unsigned)d->subdev) & SDF_LSAMPL) != 0;
    d->sample_size = d->lsampl ? sizeof(lsampl_t) : sizeof(sampl_t);
    return d;
}

/* the soft calibration: the file given (which must then cover every
 * channel), else a soft-calibrated board's default file when there is one
 * (NULL: none, or an error when err is set; calpath says which) */
static comedi_calibration_t *calibration(struct cdev *d, const char *calfile, char *calpath,
                                         size_t len, int *failed, struct sl_err *err)
{
    comedi_calibration_t *cal = NULL;
    calpath[0] = 0;
    *failed = 0;
    if (*calfile) {
        snprintf(calpath, len, "%s", calfile);
        if (!(cal = comedi_parse_calibration_file(calfile))) {
            sl_err_set(err, "comedi: cal=%s: not a comedi calibration file", calfile);
            *failed = 1;
        }
    } else if (comedi_get_subdevice_flags(d->dev, (unsigned)d->subdev) & SDF_SOFT_CALIBRATED) {
        char *cp = comedi_get_default_calibration_path(d->dev);
        if (cp && access(cp, R_OK) == 0 && (cal = comedi_parse_calibration_file(cp)))
            snprintf(calpath, len, "%s", cp);
        free(cp);
    }
    return cal;
}

/* Channel c's scan entry and its conversion, stored count -> volts: the soft
 * calibration's polynomial, else comedi_to_phys's linear map of the range. */
static int channel(struct cdev *d, const struct sl_channel *ch, size_t c, comedi_calibration_t *cal,
                   const char *calfile, const char *calpath, struct sl_stream_info *info,
                   size_t *at, lsampl_t *maxdata, struct sl_err *err)
{
    unsigned sd = (unsigned)d->subdev;
    int in = ch->input, range = ch->range >= 0 ? ch->range : 0;
    int nboard = comedi_get_n_channels(d->dev, sd);
    if (in >= nboard)
        return sl_err_set(err, "comedi: %s has %d channels; channel '%s' asks for input %d",
                          d->path, nboard, ch->name, in);
    if (range >= comedi_get_n_ranges(d->dev, sd, (unsigned)in))
        return sl_err_set(err, "comedi: channel '%s': range %d does not exist (the board has %d)",
                          ch->name, range, comedi_get_n_ranges(d->dev, sd, (unsigned)in));
    static const int arefs[] = {AREF_GROUND, AREF_COMMON, AREF_DIFF, AREF_OTHER};
    int aref = ch->aref >= 0 ? arefs[ch->aref] : AREF_GROUND;
    d->chanlist[c] = CR_PACK((unsigned)in, (unsigned)range, (unsigned)aref);
    *maxdata = comedi_get_maxdata(d->dev, sd, (unsigned)in);
    comedi_polynomial_t poly;
    int soft = cal && comedi_get_softcal_converter(sd, (unsigned)in, (unsigned)range,
                                                   COMEDI_TO_PHYSICAL, cal, &poly) == 0;
    if (soft && poly.order > 3)
        return sl_err_set(err,
                          "comedi: %s: input %d range %d: a polynomial of order %u (at most 3)",
                          calpath, in, range, poly.order);
    if (!soft && *calfile)
        return sl_err_set(err,
                          "comedi: cal=%s has no calibration of subdevice %u input %d range %d",
                          calfile, sd, in, range);
    if (soft) {
        for (unsigned k = 0; k <= poly.order; k++)
            info->phys[c][k] = poly.coefficients[k];
        info->phys_origin[c] = poly.expansion_origin;
    } else {
        comedi_range *r = comedi_get_range(d->dev, sd, (unsigned)in, (unsigned)range);
        if (!r)
            return sl_err_set(err, "comedi: channel '%s': no range %d: %s", ch->name, range,
                              cerr());
        /* comedi_to_phys: min + (max - min) * count / maxdata */
        info->phys[c][0] = r->min;
        info->phys[c][1] = (r->max - r->min) / *maxdata;
    }
    *at += (size_t)snprintf(info->calibration + *at, sizeof info->calibration - *at,
                            "comedi_range%d = %d\ncomedi_conversion%d = %s\n", in, range, in,
                            soft ? "soft calibration" : "range");
    if (SL_NEVER(*at >= sizeof info->calibration)) /* 64 short lines fit, by its size */
        return sl_err_set(err, "comedi: the conversion lines do not fit");
    return 0;
}

/* The streaming command: scans on a timer at the rate, conversions at the
 * shortest the board allows, tested until it settles and refused unless the
 * board grants the rate exactly. */
static int command(struct cdev *d, double rate, struct sl_err *err)
{
    comedi_cmd *cmd = &d->cmd;
    *cmd = (comedi_cmd){
        .subdev = (unsigned)d->subdev,
        .flags = TRIG_WAKE_EOS,
        .start_src = TRIG_NOW,
        .scan_begin_src = TRIG_TIMER,
        .scan_begin_arg = (unsigned)llround(1e9 / rate),
        .convert_src = TRIG_TIMER,
        .convert_arg = 1, /* the shortest the board allows: command_test raises it */
        .scan_end_src = TRIG_COUNT,
        .scan_end_arg = (unsigned)d->nchan,
        .stop_src = TRIG_NONE,
        .chanlist = d->chanlist,
        .chanlist_len = (unsigned)d->nchan,
    };
    /* 1-4: sources or arguments were adjusted; test again until it settles */
    int rc = 0;
    for (int pass = 0; pass < 8; pass++) {
        rc = comedi_command_test(d->dev, cmd);
        if (rc <= 0 || rc > 4)
            break;
    }
    if (rc < 0)
        return sl_err_set(err, "comedi: %s: the command is refused: %s", d->path, cerr());
    if (rc != 0)
        return sl_err_set(err, "comedi: %s cannot stream these channels this way (command test %d)",
                          d->path, rc);
    if (cmd->scan_begin_arg != (unsigned)llround(1e9 / rate))
        return sl_err_set(err, "comedi: %s cannot sample at %g samples/s; it grants %.9g samples/s",
                          d->path, rate, 1e9 / cmd->scan_begin_arg);
    return 0;
}

static void *cdev_open(const char *options, const struct sl_channel *ch, size_t nchan, double rate,
                       struct sl_stream_info *info, struct sl_err *err)
{
    char path[256], calfile[4096], calpath[4096];
    if (parse_options(options, path, sizeof path, calfile, sizeof calfile, err) < 0)
        return NULL;
    if (nchan > SL_MAX_CHANNELS)
        return sl_err_set(err, "comedi: at most %d channels", SL_MAX_CHANNELS), NULL;
    struct cdev *d = open_device(path, err);
    if (!d)
        return NULL;
    comedi_set_global_oor_behavior(COMEDI_OOR_NUMBER);
    int failed;
    comedi_calibration_t *cal = calibration(d, calfile, calpath, sizeof calpath, &failed, err);
    lsampl_t maxdata = 0, chan_max[SL_DRIVER_MAX_CHANNELS] = {0};
    size_t at = 0;
    memset(info, 0, sizeof *info);
    for (size_t c = 0; c < nchan && !failed; c++) {
        failed = channel(d, &ch[c], c, cal, calfile, calpath, info, &at, &maxdata, err) < 0;
        chan_max[c] = maxdata;
    }
    if (cal)
        comedi_cleanup_calibration(cal);
    d->nchan = nchan;
    if (failed || command(d, rate, err) < 0) {
        cdev_close(d);
        return NULL;
    }
    /* 16-bit boards: counts 0..65535 stored as signed 16-bit */
    d->offset = !d->lsampl && maxdata == 65535 ? 32768 : 0;
    for (size_t c = 0; c < nchan; c++) { /* the conversion applies to the stored value */
        info->phys_origin[c] -= d->offset;
        info->code_lo[c] = -d->offset; /* counts 0 and maxdata */
        info->code_hi[c] = (int32_t)((int64_t)chan_max[c] - d->offset);
    }
    d->fd = comedi_fileno(d->dev);
    fcntl(d->fd, F_SETFL, fcntl(d->fd, F_GETFL) | O_NONBLOCK);
    info->rate_hz = rate;
    info->nchan = nchan;
    info->kind = SL_RAW_INT32;
    info->bits = maxdata <= 65535 ? 16 : 32;
    info->realtime = 1;
    info->count_offset = d->offset;
    int flags = comedi_get_subdevice_flags(d->dev, (unsigned)d->subdev);
    at = strlen(info->calibration);
    snprintf(info->calibration + at, sizeof info->calibration - at,
             "comedi_board = %s\ncomedi_driver = %s\ncomedi_maxdata = %u\n"
             "comedi_convert_ns = %u\ncomedi_calibration_file = %s\n",
             comedi_get_board_name(d->dev), comedi_get_driver_name(d->dev), (unsigned)maxdata,
             d->cmd.convert_arg,
             *calpath ? calpath
             : flags & SDF_SOFT_CALIBRATED
                 ? "none (soft-calibrated board: run comedi_soft_calibrate)"
                 : "none");
    return d;
}

static int cdev_start(void *ctx, struct sl_err *err)
{
    struct cdev *d = ctx;
    if (comedi_command(d->dev, &d->cmd) < 0)
        return sl_err_set(err, "comedi: %s: cannot start: %s", d->path, cerr());
    d->running = 1;
    return 0;
}

static const char *subdevice_kind(int type)
{
    static const char *const names[] = {"unused",
                                        "analog input",
                                        "analog output",
                                        "digital input",
                                        "digital output",
                                        "digital I/O",
                                        "counter",
                                        "timer",
                                        "memory",
                                        "calibration",
                                        "processor",
                                        "serial",
                                        "PWM"};
    return type >= 0 && type < 13 ? names[type] : "unknown";
}

/* a digital line of a DI or DIO subdevice (a DIO line set to input once) */
static int cdev_dio_read(void *ctx, int subdev, int line, int *bit, struct sl_err *err)
{
    struct cdev *d = ctx;
    int n = comedi_get_n_subdevices(d->dev);
    if (subdev < 0 || subdev >= n)
        return sl_err_set(err, "comedi: %s has no subdevice %d (it has %d: 0-%d)", d->path, subdev,
                          n, n - 1);
    int type = comedi_get_subdevice_type(d->dev, (unsigned)subdev);
    if (type != COMEDI_SUBD_DI && type != COMEDI_SUBD_DIO)
        return sl_err_set(err,
                          "comedi: %s: subdevice %d is %s, not a digital input: it has no line "
                          "to poll (comedi_board_info lists the subdevices)",
                          d->path, subdev, subdevice_kind(type));
    int lines = comedi_get_n_channels(d->dev, (unsigned)subdev);
    if (line < 0 || line >= lines)
        return sl_err_set(err, "comedi: %s: subdevice %d has %d lines (0-%d), not line %d", d->path,
                          subdev, lines, lines - 1, line);
    if (type == COMEDI_SUBD_DIO && !d->dio_input &&
        comedi_dio_config(d->dev, (unsigned)subdev, (unsigned)line, COMEDI_INPUT) < 0)
        return sl_err_set(err, "comedi: %s: line %d/%d cannot be made an input: %s", d->path,
                          subdev, line, cerr());
    d->dio_input = 1;
    unsigned v;
    if (comedi_dio_read(d->dev, (unsigned)subdev, (unsigned)line, &v) < 0)
        return sl_err_set(err, "comedi: %s: cannot read line %d/%d: %s", d->path, subdev, line,
                          cerr());
    *bit = v != 0;
    return 0;
}

/* the same command, started by the board's external trigger line */
static int cdev_start_external(void *ctx, int line, struct sl_err *err)
{
    struct cdev *d = ctx;
    comedi_cmd c = d->cmd;
    c.start_src = TRIG_EXT;
    c.start_arg = (unsigned)line;
    int rc = comedi_command_test(d->dev, &c);
    if (rc < 0)
        return sl_err_set(err, "comedi: %s: the command is refused: %s", d->path, cerr());
    if (rc != 0 || c.start_src != TRIG_EXT || c.start_arg != (unsigned)line)
        return sl_err_set(err,
                          "comedi: %s: the board cannot start on an external trigger (its "
                          "command test %s); use --trigger dio:SUBDEVICE/LINE to poll a "
                          "digital line",
                          d->path,
                          c.start_src != TRIG_EXT ? "grants no TRIG_EXT start"
                                                  : "does not take that line as start_arg");
    d->cmd = c;
    return cdev_start(ctx, err);
}

static long cdev_read(void *ctx, void *out, size_t max, struct sl_err *err)
{
    struct cdev *d = ctx;
    size_t scan = d->nchan * d->sample_size;
    struct pollfd p = {.fd = d->fd, .events = POLLIN};
    int pr = poll(&p, 1, 200);
    if (pr < 0)
        return errno == EINTR ? 0 : sl_err_set(err, "comedi: poll: %s", strerror(errno));
    if (pr == 0)
        return 0;
    unsigned char buf[65536];
    size_t want = max * scan;
    if (want > sizeof buf - d->ncarry)
        want = (sizeof buf - d->ncarry) / scan * scan;
    memcpy(buf, d->carry, d->ncarry);
    ssize_t got = read(d->fd, buf + d->ncarry, want - d->ncarry);
    if (got < 0) {
        if (errno == EAGAIN || errno == EINTR)
            return 0;
        if (errno == EPIPE)
            return sl_err_set(err,
                              "comedi: %s: buffer overrun: the samples were not read "
                              "fast enough (the kernel buffer filled); every sample "
                              "before it is kept",
                              d->path);
        return sl_err_set(err, "comedi: %s: read: %s", d->path, strerror(errno));
    }
    if (got == 0)
        return sl_err_set(err, "comedi: %s: the acquisition stopped", d->path);
    size_t have = d->ncarry + (size_t)got, nscan = have / scan;
    int32_t *o = out;
    for (size_t i = 0; i < nscan * d->nchan; i++) {
        lsampl_t v;
        if (d->lsampl) {
            lsampl_t x;
            memcpy(&x, buf + i * 4, 4);
            v = x;
        } else {
            sampl_t x;
            memcpy(&x, buf + i * 2, 2);
            v = x;
        }
        o[i] = (int32_t)v - d->offset;
    }
    d->ncarry = have - nscan * scan; /* mid-sample or mid-scan: kept for the next read */
    memmove(d->carry, buf + nscan * scan, d->ncarry);
    return (long)nscan;
}

static int cdev_stop(void *ctx, struct sl_err *err)
{
    struct cdev *d = ctx;
    if (d->running && comedi_cancel(d->dev, (unsigned)d->subdev) < 0)
        return sl_err_set(err, "comedi: %s: cancel: %s", d->path, cerr());
    d->running = 0;
    return 0;
}

static double seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* the analogue output subdevice that streams, and its channels checked */
static int ao_subdevice(comedi_t *dev, const char *path, const struct sl_play *p,
                        struct sl_err *err)
{
    int sub = comedi_find_subdevice_by_type(dev, COMEDI_SUBD_AO, 0);
    if (sub < 0)
        return sl_err_set(err,
                          "comedi: %s (%s) has no analogue output subdevice: it cannot play a "
                          "drive signal",
                          path, comedi_get_board_name(dev));
    int flags = comedi_get_subdevice_flags(dev, (unsigned)sub);
    if (flags < 0 || !(flags & SDF_CMD_WRITE))
        return sl_err_set(err,
                          "comedi: %s: its analogue output (subdevice %d) takes no commands: it "
                          "cannot stream a drive signal",
                          path, sub);
    if (comedi_get_write_subdevice(dev) != sub &&
        comedi_set_write_subdevice(dev, (unsigned)sub) < 0)
        return sl_err_set(err, "comedi: %s: subdevice %d cannot be the write subdevice: %s", path,
                          sub, cerr());
    int n = comedi_get_n_channels(dev, (unsigned)sub);
    for (size_t c = 0; c < p->nchan; c++)
        if (p->chan[c] < 0 || p->chan[c] >= n)
            return sl_err_set(err, "comedi: %s: the analogue output has %d channels (0-%d), not %d",
                              path, n, n - 1, p->chan[c]);
    return sub;
}

/* every frame as the board's codes (range 0 of each channel), or -1 naming
 * the channel whose voltage leaves the range */
static void *ao_codes(comedi_t *dev, const char *path, int sub, int lsampl, const struct sl_play *p,
                      struct sl_err *err)
{
    size_t size = lsampl ? sizeof(lsampl_t) : sizeof(sampl_t);
    unsigned char *b = malloc(p->n * p->nchan * size);
    if (!b)
        return sl_err_set(err, "out of memory"), NULL;
    for (size_t c = 0; c < p->nchan; c++) {
        unsigned ch = (unsigned)p->chan[c];
        comedi_range *rg = comedi_get_range(dev, (unsigned)sub, ch, 0);
        lsampl_t maxdata = comedi_get_maxdata(dev, (unsigned)sub, ch);
        if (!rg) {
            free(b);
            return sl_err_set(err, "comedi: %s: output channel %u has no range 0: %s", path, ch,
                              cerr()),
                   NULL;
        }
        size_t lo = 0, hi = 0; /* the drive's extremes on this channel */
        for (size_t i = 1; i < p->n; i++) {
            lo = p->volts[i * p->nchan + c] < p->volts[lo * p->nchan + c] ? i : lo;
            hi = p->volts[i * p->nchan + c] > p->volts[hi * p->nchan + c] ? i : hi;
        }
        double vlo = p->volts[lo * p->nchan + c], vhi = p->volts[hi * p->nchan + c];
        if (!(vlo >= rg->min && vhi <= rg->max)) {
            free(b);
            return sl_err_set(err,
                              "comedi: %s: output channel %u: the drive reaches %.4g V at "
                              "frame %zu, beyond its range %g to %g V",
                              path, ch, vhi > rg->max ? vhi : vlo, vhi > rg->max ? hi : lo, rg->min,
                              rg->max),
                   NULL;
        }
        for (size_t i = 0; i < p->n; i++) {
            double v = p->volts[i * p->nchan + c];
            lsampl_t code = comedi_from_phys(v, rg, maxdata);
            if (lsampl)
                memcpy(b + (i * p->nchan + c) * size, &code, size);
            else {
                sampl_t x = (sampl_t)code;
                memcpy(b + (i * p->nchan + c) * size, &x, size);
            }
        }
    }
    return b;
}

/* bytes out to the board's buffer, all of them unless it fails: 0, or -1
 * with errno (EPIPE: the command ended, an underrun) */
static int ao_write(int fd, const unsigned char *b, size_t len, volatile sig_atomic_t *stop,
                    size_t *done)
{
    while (*done < len) {
        if (stop && *stop)
            return errno = EINTR, -1;
        struct pollfd pf = {.fd = fd, .events = POLLOUT};
        int pr = poll(&pf, 1, 100);
        if (pr < 0 && errno != EINTR)
            return -1;
        if (pr <= 0)
            continue;
        ssize_t w = write(fd, b + *done, len - *done);
        if (w < 0 && (errno == EAGAIN || errno == EINTR))
            continue;
        if (w < 0)
            return -1;
        if (w == 0)
            return errno = EPIPE, -1;
        *done += (size_t)w;
    }
    return 0;
}

/* a drive signal on the analogue output, armed, started, fed */
struct cplay {
    comedi_t *dev;
    int sub, fd, lsampl;
    size_t size, scan, total, done, n, nchan;
    int chan[SL_PLAY_MAX_CHANNELS];
    unsigned char *codes;
    double rate, t0;
    volatile sig_atomic_t *stop;
    int wr, started;
    char path[256];
};

static void cplay_close(void *ctx)
{
    struct cplay *c = ctx;
    if (!c)
        return;
    if (c->started >= 0)
        comedi_cancel(c->dev, (unsigned)c->sub);
    comedi_close(c->dev);
    free(c->codes);
    free(c);
}

/* the command given and the buffer's first part written: nothing plays yet */
static void *cplay_open(const char *options, const struct sl_play *p, struct sl_err *err)
{
    char path[256], calfile[4096];
    if (parse_options(options, path, sizeof path, calfile, sizeof calfile, err) < 0)
        return NULL;
    if (*calfile)
        return sl_err_set(err, "comedi: cal=FILE calibrates analog input, not the output"), NULL;
    if (SL_NEVER(p->nchan < 1 || p->nchan > SL_PLAY_MAX_CHANNELS || p->n < 1))
        return sl_err_set(err, "comedi: nothing to play"), NULL;
    struct cplay *c = calloc(1, sizeof *c);
    if (!c)
        return sl_err_set(err, "out of memory"), NULL;
    c->started = -1; /* no command yet */
    snprintf(c->path, sizeof c->path, "%s", path);
    if (!(c->dev = comedi_open(path))) {
        sl_err_set(err, "comedi: %s: not a comedi device: %s", path, cerr());
        free(c);
        return NULL;
    }
    c->sub = ao_subdevice(c->dev, path, p, err);
    c->lsampl = c->sub >= 0 && (comedi_get_subdevice_flags(c->dev, (unsigned)c->sub) & SDF_LSAMPL);
    c->size = c->lsampl ? sizeof(lsampl_t) : sizeof(sampl_t);
    c->nchan = p->nchan;
    c->n = p->n;
    c->scan = c->size * p->nchan;
    c->total = p->n * c->scan;
    c->stop = p->stop;
    memcpy(c->chan, p->chan, sizeof c->chan);
    if (c->sub < 0 || !(c->codes = ao_codes(c->dev, path, c->sub, c->lsampl, p, err))) {
        cplay_close(c);
        return NULL;
    }
    unsigned chanlist[SL_PLAY_MAX_CHANNELS];
    for (size_t k = 0; k < p->nchan; k++)
        chanlist[k] = CR_PACK((unsigned)p->chan[k], 0, AREF_GROUND);
    comedi_cmd cmd = {.subdev = (unsigned)c->sub,
                      .flags = CMDF_WRITE,
                      .start_src = TRIG_INT,
                      .start_arg = 0,
                      .scan_begin_src = TRIG_TIMER,
                      .scan_begin_arg = (unsigned)llround(1e9 / p->rate_hz),
                      .convert_src = TRIG_NOW,
                      .scan_end_src = TRIG_COUNT,
                      .scan_end_arg = (unsigned)p->nchan,
                      .stop_src = TRIG_COUNT,
                      .stop_arg = (unsigned)p->n,
                      .chanlist = chanlist,
                      .chanlist_len = (unsigned)p->nchan};
    unsigned asked = cmd.scan_begin_arg;
    int rc = comedi_command_test(c->dev, &cmd);
    if (rc > 0)
        rc = comedi_command_test(c->dev, &cmd);
    int fail = 0;
    if (rc != 0 || cmd.start_src != TRIG_INT || cmd.scan_begin_arg != asked)
        fail = sl_err_set(err,
                          "comedi: %s: the analogue output cannot play %zu channels at %g S/s "
                          "from an internal trigger (its command test %s%.4f S/s)",
                          path, p->nchan, p->rate_hz,
                          cmd.start_src != TRIG_INT ? "grants no TRIG_INT start; " : "grants ",
                          cmd.scan_begin_arg ? 1e9 / cmd.scan_begin_arg : 0.0);
    else if (comedi_command(c->dev, &cmd) < 0)
        fail = sl_err_set(err, "comedi: %s: the output command is refused: %s", path, cerr());
    if (fail) {
        cplay_close(c);
        return NULL;
    }
    c->started = 0;
    c->rate = 1e9 / cmd.scan_begin_arg;
    c->fd = comedi_fileno(c->dev);
    fcntl(c->fd, F_SETFL, fcntl(c->fd, F_GETFL) | O_NONBLOCK);
    int bufsz = comedi_get_buffer_size(c->dev, (unsigned)c->sub);
    size_t cap = bufsz > 0 ? (size_t)bufsz / c->scan * c->scan : 0;
    c->wr = ao_write(c->fd, c->codes, c->total < cap ? c->total : cap, c->stop, &c->done);
    if (c->wr < 0 && errno != EINTR) {
        sl_err_set(err, "comedi: %s: write: %s", path, strerror(errno));
        cplay_close(c);
        return NULL;
    }
    return c;
}

/* the internal trigger: the board begins to play */
static int cplay_start(void *ctx, struct sl_err *err)
{
    struct cplay *c = ctx;
    if (comedi_internal_trigger(c->dev, (unsigned)c->sub, 0) < 0)
        return sl_err_set(err, "comedi: %s: the internal trigger is refused: %s", c->path, cerr());
    c->t0 = seconds();
    c->started = 1;
    return 0;
}

/* the rest fed as the buffer drains, until the last frame is played or it
 * ran out, or a stop; what happened in r, each channel read back */
static int cplay_finish(void *ctx, struct sl_play_report *r, struct sl_err *err)
{
    struct cplay *c = ctx;
    memset(r, 0, sizeof *r);
    int bufsz = comedi_get_buffer_size(c->dev, (unsigned)c->sub);
    r->buffer_bytes = bufsz > 0 ? (size_t)bufsz : 0;
    r->rate_hz = c->rate;
    if (c->wr == 0)
        c->wr = ao_write(c->fd, c->codes, c->total, c->stop, &c->done);
    int e = c->wr < 0 ? errno : 0;
    double limit = c->t0 + (double)c->n / c->rate + 5.0; /* then until the last frame */
    while (c->wr == 0 && (comedi_get_subdevice_flags(c->dev, (unsigned)c->sub) & SDF_RUNNING) &&
           !(c->stop && *c->stop) && seconds() < limit)
        usleep(500);
    r->elapsed_s = seconds() - c->t0;
    int left = comedi_get_buffer_contents(c->dev, (unsigned)c->sub);
    size_t pending = left > 0 ? (size_t)left : 0;
    r->consumed = (c->done > pending ? c->done - pending : 0) / c->scan;
    r->stopped = e == EINTR || (c->stop && *c->stop);
    r->underrun = !r->stopped && (e == EPIPE || r->consumed < c->n);
    int fail = 0;
    if (c->wr < 0 && !r->stopped && e != EPIPE)
        fail = sl_err_set(err, "comedi: %s: write: %s", c->path, strerror(e));
    comedi_cancel(c->dev, (unsigned)c->sub);
    c->started = -1;
    for (size_t k = 0; k < c->nchan; k++) {
        size_t at = ((r->consumed ? r->consumed - 1 : 0) * c->nchan + k) * c->size;
        lsampl_t v = 0;
        if (c->lsampl) {
            memcpy(&v, c->codes + at, c->size);
        } else {
            sampl_t x;
            memcpy(&x, c->codes + at, c->size);
            v = x;
        }
        r->last_code[k] = r->consumed ? (long)v : -1;
        lsampl_t back;
        unsigned ch = (unsigned)c->chan[k];
        if (comedi_data_read(c->dev, (unsigned)c->sub, ch, 0, AREF_GROUND, &back) >= 0) {
            r->readback_code[k] = (long)back;
            r->readback_v[k] =
                comedi_to_phys(back, comedi_get_range(c->dev, (unsigned)c->sub, ch, 0),
                               comedi_get_maxdata(c->dev, (unsigned)c->sub, ch));
        } else {
            r->readback_code[k] = -1;
            r->readback_v[k] = NAN;
        }
    }
    return fail;
}

const struct sl_driver sl_driver_comedi = {
    .version = SL_DRIVER_VERSION,
    .prefix = "comedi",
    .description = "a comedi board (libcomedi): streaming analog input and output",
    .open = cdev_open,
    .start = cdev_start,
    .read = cdev_read,
    .stop = cdev_stop,
    .close = cdev_close,
    .dio_read = cdev_dio_read,
    .start_external = cdev_start_external,
    .play_open = cplay_open,
    .play_start = cplay_start,
    .play_finish = cplay_finish,
    .play_close = cplay_close,
};
