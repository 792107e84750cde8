/* sim.c — the simulated rig: `sim:motion=FILE,dt=S,hpga=G,k=K,mu_s=M,mu_d=M
 * [,noise=G][,seed=N][,adc_bits=16,adc_volts=10][,pre=1][,post=2][,unit=g]
 * [,line=S][,cmd_lag=S][,cmd_gain=G]`, or `sim:drive=FILE,mu_s=M,mu_d=M...`.
 *
 * The table follows the motion (resampled to the rate, linearly) scaled so
 * its peak is HPGA, the vertical k times the horizontal. With drive=FILE it
 * plays a drive file (formats/drivefile.h) as it is, horizontal and
 * vertical channels both (resampled linearly), and the block's k is the
 * file's, the vertical being k times the horizontal; the block follows
 * the exact solver. Each mapped channel gets the raw value that the map's
 * calibration turns into its role's quantity: table, floor and block
 * accelerations in the channel's unit, the LVDT's relative displacement,
 * clipped at its full scale. Accelerometers get seeded Gaussian noise (noise
 * in g); with adc_bits the raw values are integer counts of that width, V
 * channels clipped at +-adc_volts. pre and post seconds of rest frame the
 * motion. With line=S the rig has a controller's digital line, 0/0, high
 * from S seconds into the source on. Its controller's channels: command_*
 * leads the table by cmd_lag s and is 1/cmd_gain of it, feedback_* is the
 * table, each an acceleration or (in a length unit) the displacement from
 * rest; the vertical ones k times the horizontal. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "drivers/driver.h"
#include "formats/chanmap.h"
#include "formats/drivefile.h"
#include "formats/record.h"
#include "model/err.h"
#include "model/prng.h"
#include "model/solver.h"
#include "model/units.h"

struct sim {
    size_t nchan, frames, pos;
    int is_int;
    void *data;    /* frames x nchan, int32_t or double */
    double rate;   /* frames a second */
    double line_s; /* digital line 0/0 high from this time on (NAN: no line) */
};

struct sim_opts {
    char *copy;                        /* the options, cut into their values */
    const char *motion, *unit, *drive; /* point into copy */
    double dt, hpga, k, mu_s, mu_d, noise, adc_volts, pre, post, seed, adc_bits, line;
    double cmd_lag, cmd_gain; /* the controller: its command leads the table by
                                 cmd_lag s, and the table is cmd_gain times it */
};

static int parse_opts(const char *s, struct sim_opts *o, struct sl_err *err)
{
    *o = (struct sim_opts){.motion = "",
                           .drive = "",
                           .unit = NULL,
                           .dt = -1,
                           .hpga = NAN,
                           .k = 0,
                           .mu_s = NAN,
                           .mu_d = NAN,
                           .noise = 0,
                           .adc_volts = 10,
                           .pre = 1,
                           .post = 2,
                           .seed = 1,
                           .line = NAN,
                           .cmd_gain = 1};
    const struct {
        const char *name;
        double *v;
    } numbers[] = {
        {"dt", &o->dt},           {"hpga", &o->hpga},         {"k", &o->k},
        {"mu_s", &o->mu_s},       {"mu_d", &o->mu_d},         {"noise", &o->noise},
        {"seed", &o->seed},       {"adc_bits", &o->adc_bits}, {"adc_volts", &o->adc_volts},
        {"pre", &o->pre},         {"post", &o->post},         {"line", &o->line},
        {"cmd_lag", &o->cmd_lag}, {"cmd_gain", &o->cmd_gain}};
    if (!(o->copy = strdup(s)))
        return sl_err_set(err, "out of memory");
    char *save = NULL;
    for (char *kv = strtok_r(o->copy, ",", &save); kv; kv = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(kv, '=');
        if (!eq)
            return sl_err_set(err, "sim: option '%s' is not key=value", kv);
        *eq = 0;
        const char *k = kv, *v = eq + 1;
        if (!strcmp(k, "motion")) {
            o->motion = v;
            continue;
        }
        if (!strcmp(k, "unit")) {
            o->unit = v;
            continue;
        }
        if (!strcmp(k, "drive")) {
            o->drive = v;
            continue;
        }
        double *dst = NULL;
        for (size_t i = 0; i < sizeof numbers / sizeof numbers[0]; i++)
            if (!strcmp(k, numbers[i].name))
                dst = numbers[i].v;
        if (!dst)
            return sl_err_set(err, "sim: unknown option '%s'", k);
        /* a number as the command line takes it: a decimal or p/q */
        char *end;
        double x = strtod(v, &end);
        if (*v && *end == '/' && end[1]) {
            char *qend;
            double q = strtod(end + 1, &qend);
            x = *qend || q == 0 ? NAN : x / q;
            end = qend;
        }
        if (!*v || *end || !isfinite(x))
            return sl_err_set(err, "sim: %s: '%s' is not a number", k, v);
        *dst = x;
    }
    if (o->seed != floor(o->seed) || !(fabs(o->seed) < 9007199254740992.0) ||
        o->adc_bits != floor(o->adc_bits))
        return sl_err_set(err, "sim: seed and adc_bits are whole numbers");
    if (*o->drive && (*o->motion || !isnan(o->hpga) || o->k != 0 || o->unit || o->dt != -1))
        return sl_err_set(err, "sim: drive=FILE plays the drive file as it is: it takes no "
                               "motion, hpga, k, unit or dt");
    if (!*o->motion && !*o->drive)
        return sl_err_set(err, "sim: motion=FILE (or drive=FILE) is required");
    if (*o->motion && !(o->hpga > 0))
        return sl_err_set(err, "sim: hpga=G (> 0) is required");
    if (isnan(o->mu_d))
        return sl_err_set(err, "sim: mu_d=M is required");
    if (isnan(o->mu_s))
        o->mu_s = o->mu_d;
    if (!(o->noise >= 0) || !(o->pre >= 0) || !(o->post >= 0))
        return sl_err_set(err, "sim: noise, pre and post must be >= 0");
    if (o->adc_bits && (o->adc_bits < 8 || o->adc_bits > 24))
        return sl_err_set(err, "sim: adc_bits must be 8-24 (got %g)", o->adc_bits);
    if (!(o->adc_volts > 0))
        return sl_err_set(err, "sim: adc_volts must be > 0");
    if (!(o->cmd_gain > 0) || !(fabs(o->cmd_lag) <= 0.5))
        return sl_err_set(err, "sim: cmd_gain must be > 0 and |cmd_lag| <= 0.5 s");
    return 0;
}

static double gauss(struct sl_prng *r)
{
    double u1 = sl_prng_uniform(r), u2 = sl_prng_uniform(r);
    return sqrt(-2.0 * log(1.0 - u1)) * cos(2.0 * SL_PI * u2);
}

/* the raw value RAW that the channel's calibration turns into U: exact for
 * a line, else Newton's iteration on the polynomial from the linear guess;
 * -1 when it does not converge */
static int raw_for(const struct sl_channel *q, double u, double *raw)
{
    double c0 = q->npoly ? q->poly[0] : q->offset, c1 = q->npoly ? q->poly[1] : q->scale;
    double x = (u - c0) / c1;
    for (int it = 0; q->npoly > 2 && it < 100; it++) {
        double v = 0.0, d = 0.0;
        for (int i = q->npoly - 1; i >= 0; i--) {
            d = d * x + v;
            v = v * x + q->poly[i];
        }
        double step = (v - u) / d;
        if (!isfinite(step))
            return -1;
        x -= step;
        if (fabs(step) <= 1e-12 * (1.0 + fabs(x)))
            return *raw = x, 0;
    }
    *raw = x;
    return q->npoly > 2 ? -1 : 0;
}

/* x (n samples dt apart, lasting dur) at time t, linear between samples;
 * 0 before it starts (t < 0) and after it ends */
static double at_time(const double *x, size_t n, double dt, double t, double dur)
{
    if (t < 0.0 || t > dur + 1e-12)
        return 0.0;
    double u = t / dt;
    size_t j = (size_t)floor(u);
    double f = u - j;
    return j + 1 < n ? x[j] + f * (x[j + 1] - x[j]) : x[n - 1];
}

/* the block's solver takes the vertical as k times the horizontal: a drive
 * file whose vertical channel is not is refused */
static int vertical_check(const struct sl_drive_loaded *d, struct sl_err *err)
{
    double peak = 0.0, off = 0.0;
    for (size_t i = 0; i < d->s.n; i++) {
        peak = fmax(peak, fabs(d->s.acc_h_ms2[i]));
        off = fmax(off, fabs(d->s.acc_v_ms2[i] - d->k * d->s.acc_h_ms2[i]));
    }
    if (!(fabs(d->k) < SL_K_MAX) || !(off <= 1e-9 * peak))
        return sl_err_set(err,
                          "sim: the drive file's vertical channel is not k = %g times its "
                          "horizontal (off by up to %g g): the rig's block needs it to be",
                          d->k, off / SL_G);
    return 0;
}

/* the rig's samples for the options (the channels' raw values) */
static void *rig(const struct sim_opts *op, const struct sl_channel *ch, size_t nchan, double rate,
                 struct sl_stream_info *info, struct sl_err *err)
{
    struct sim_opts o = *op;
    struct sl_slide_params sp = {.mu_s = o.mu_s, .mu_d = o.mu_d, .k = o.k, .g = SL_G};
    if (sl_slide_params_check(&sp, err) < 0)
        return NULL;
    for (size_t c = 0; c < nchan; c++)
        if (ch[c].npoly == 1 || (ch[c].npoly ? ch[c].poly[1] : ch[c].scale) == 0)
            return sl_err_set(err,
                              "sim: channel '%s': the rig needs a calibration with a "
                              "non-zero linear term",
                              ch[c].name),
                   NULL;
    struct sl_record rec = {0};
    struct sl_drive_loaded dl = {0};
    if (*o.drive) {
        if (sl_drivefile_read(o.drive, &dl, err) < 0 || vertical_check(&dl, err) < 0) {
            sl_drive_loaded_free(&dl);
            return NULL;
        }
        sp.k = o.k = dl.k;
        rec.dt_s = 1.0 / dl.s.rate_hz;
        rec.n = dl.s.n;
        rec.acc_ms2 = dl.s.acc_h_ms2;
    } else if (sl_record_read(o.motion, o.dt, o.unit, &rec, err) < 0) {
        return NULL;
    }
    double peak = 0;
    for (size_t i = 0; i < rec.n; i++)
        peak = fabs(rec.acc_ms2[i]) > peak ? fabs(rec.acc_ms2[i]) : peak;
    struct sim *s = calloc(1, sizeof *s);
    double h = 1.0 / rate, dur = (rec.n - 1) * rec.dt_s;
    size_t npre = (size_t)llround(o.pre * rate), nmot = (size_t)floor(dur * rate + 1e-9) + 1;
    size_t n = npre + nmot + (size_t)llround(o.post * rate);
    double *ag = malloc(n * sizeof *ag), *xb = malloc(n * sizeof *xb);
    double *ab = malloc(n * sizeof *ab), *dg = NULL, *cmd = NULL;
    double *av = malloc(n * sizeof *av);
    if (!s || !ag || !xb || !ab || !av || !(peak > 0)) {
        if (!(peak > 0))
            sl_err_set(err, "sim: %s is all zero", *o.drive ? o.drive : o.motion);
        else
            sl_err_set(err, "out of memory");
        goto fail;
    }
    /* the table: the record resampled to the rate, scaled to HPGA (a
     * drive file as it is, its vertical channel too) */
    double scale = *o.drive ? 1.0 : sl_scale_to(peak, o.hpga * SL_G);
    for (size_t i = 0; i < n; i++) {
        double t = ((double)i - (double)npre) * h;
        ag[i] = scale * at_time(rec.acc_ms2, rec.n, rec.dt_s, i >= npre ? t : -1.0, dur);
        av[i] = *o.drive ? at_time(dl.s.acc_v_ms2, rec.n, rec.dt_s, i >= npre ? t : -1.0, dur)
                         : o.k * ag[i];
    }
    /* the block: the exact solver on that table motion */
    struct sl_slide_history hist = {.x_m = xb, .abs_acc_ms2 = ab};
    struct sl_slide_result res;
    if (sl_slide(ag, n, h, 1.0, &sp, &res, &hist, err) < 0)
        goto fail;
    /* the controller: the table's displacement from rest (exact for an
     * acceleration linear between samples), and its command, cmd_lag s
     * ahead and 1 / cmd_gain of it, in acceleration and displacement */
    dg = malloc(n * sizeof *dg);
    cmd = malloc(2 * n * sizeof *cmd);
    if (!dg || !cmd) {
        sl_err_set(err, "out of memory");
        goto fail;
    }
    double vel = 0.0;
    dg[0] = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        dg[i + 1] = dg[i] + vel * h + (2.0 * ag[i] + ag[i + 1]) * h * h / 6.0;
        vel += 0.5 * (ag[i] + ag[i + 1]) * h;
    }
    for (size_t i = 0; i < n; i++) {
        double u = (double)i + o.cmd_lag * rate;
        long j = (long)floor(u);
        double f = u - (double)j;
        for (int q = 0; q < 2; q++) {
            const double *y = q ? dg : ag;
            double a = j < 0 ? y[0] : (size_t)j + 1 < n ? y[j] + f * (y[j + 1] - y[j]) : y[n - 1];
            cmd[q * n + i] = a / o.cmd_gain;
        }
    }
    s->nchan = nchan;
    s->frames = n;
    s->is_int = o.adc_bits > 0;
    s->data = malloc(n * nchan * (s->is_int ? sizeof(int32_t) : sizeof(double)));
    if (!s->data) {
        sl_err_set(err, "out of memory");
        goto fail;
    }
    struct sl_prng r;
    sl_prng_seed(&r, (uint64_t)o.seed, 0x51a1);
    double cmax = o.adc_bits ? ldexp(1.0, (int)o.adc_bits - 1) : 0;
    for (size_t i = 0; i < n; i++)
        for (size_t c = 0; c < nchan; c++) {
            const struct sl_channel *q = &ch[c];
            double si;
            switch (q->role) {
            case SL_ROLE_TABLE_H:
            case SL_ROLE_FLOOR_H:
                si = ag[i];
                break;
            case SL_ROLE_TABLE_V:
            case SL_ROLE_FLOOR_V:
            case SL_ROLE_BLOCK_V:
                si = av[i];
                break;
            case SL_ROLE_BLOCK_H:
                si = ab[i];
                break;
            case SL_ROLE_LVDT:
                si = xb[i];
                break;
            case SL_ROLE_COMMAND_H:
            case SL_ROLE_COMMAND_V:
                si = cmd[(sl_unit_is_length(q->unit) ? n : 0) + i];
                si *= q->role == SL_ROLE_COMMAND_V ? o.k : 1.0;
                break;
            case SL_ROLE_FEEDBACK_H:
            case SL_ROLE_FEEDBACK_V:
                si = sl_unit_is_length(q->unit) ? dg[i] : ag[i];
                si *= q->role == SL_ROLE_FEEDBACK_V ? o.k : 1.0;
                break;
            default:
                si = 0.0;
                break;
            }
            if (sl_role_is_accel(q->role) && o.noise > 0)
                si += o.noise * SL_G * gauss(&r);
            double u = sl_unit_from_si(q->unit, si);
            if (q->role == SL_ROLE_LVDT && q->full_scale > 0)
                u = fmax(-q->full_scale, fmin(q->full_scale, u)); /* the stroke */
            if (q->unit == SL_UNIT_V)
                u = fmax(-o.adc_volts, fmin(o.adc_volts, u));
            double raw;
            if (raw_for(q, u, &raw) < 0) {
                sl_err_set(err, "sim: channel '%s': its calibration gives %g %s for no raw value",
                           q->name, u, sl_unit_name(q->unit));
                goto fail;
            }
            if (s->is_int) {
                raw = fmax(-cmax, fmin(cmax - 1, round(raw)));
                ((int32_t *)s->data)[i * nchan + c] = (int32_t)raw;
            } else {
                ((double *)s->data)[i * nchan + c] = raw;
            }
        }
    free(ag);
    free(av);
    free(xb);
    free(ab);
    free(dg);
    free(cmd);
    if (*o.drive)
        sl_drive_loaded_free(&dl);
    else
        sl_record_free(&rec);
    s->rate = rate;
    s->line_s = o.line;
    *info = (struct sl_stream_info){.rate_hz = rate,
                                    .nchan = nchan,
                                    .kind = s->is_int ? SL_RAW_INT32 : SL_RAW_DOUBLE,
                                    .bits = s->is_int ? (int)o.adc_bits : 0,
                                    .frames = n};
    sl_stream_phys_identity(info);
    for (size_t c = 0; s->is_int && c < nchan; c++) { /* the ADC's end codes */
        info->code_lo[c] = (int32_t)-cmax;
        info->code_hi[c] = (int32_t)(cmax - 1);
    }
    snprintf(info->calibration, sizeof info->calibration,
             "sim_peak_disp_m = %.17g\nsim_residual_disp_m = %.17g\nsim_slide_time_s = %.17g\n",
             res.peak_disp_m, res.residual_disp_m, res.slide_time_s);
    return s;
fail:
    free(ag);
    free(av);
    free(xb);
    free(ab);
    free(dg);
    free(cmd);
    if (s)
        free(s->data);
    free(s);
    if (*o.drive)
        sl_drive_loaded_free(&dl);
    else
        sl_record_free(&rec);
    return NULL;
}

static void *sim_open(const char *options, const struct sl_channel *ch, size_t nchan, double rate,
                      struct sl_stream_info *info, struct sl_err *err)
{
    struct sim_opts o;
    void *s = parse_opts(options, &o, err) < 0 ? NULL : rig(&o, ch, nchan, rate, info, err);
    free(o.copy);
    return s;
}

static long sim_read(void *ctx, void *buf, size_t max, struct sl_err *err)
{
    (void)err;
    struct sim *s = ctx;
    size_t n = s->frames - s->pos < max ? s->frames - s->pos : max;
    size_t sz = s->is_int ? sizeof(int32_t) : sizeof(double);
    memcpy(buf, (char *)s->data + s->pos * s->nchan * sz, n * s->nchan * sz);
    s->pos += n;
    return (long)n;
}

/* the simulated controller's "test running" line, 0/0: high from line=S
 * seconds of the source, as of the last frame read */
static int sim_dio_read(void *ctx, int subdev, int line, int *bit, struct sl_err *err)
{
    struct sim *s = ctx;
    if (isnan(s->line_s))
        return sl_err_set(err, "sim: no digital line (give line=S in the sim address)");
    if (subdev != 0 || line != 0)
        return sl_err_set(err, "sim: the one digital line is 0/0 (not %d/%d)", subdev, line);
    *bit = s->pos > 0 && (double)(s->pos - 1) >= s->line_s * s->rate - 1e-9;
    return 0;
}

static void sim_close(void *ctx)
{
    struct sim *s = ctx;
    if (s)
        free(s->data);
    free(s);
}

static int sim_input(const char *options, struct sl_drive_input *in, struct sl_err *err)
{
    struct sim_opts o;
    int rc = parse_opts(options, &o, err);
    if (rc == 0) {
        in->drive_file = *o.drive != 0;
        int np = snprintf(in->path, sizeof in->path, "%s", *o.drive ? o.drive : o.motion);
        int nu = snprintf(in->unit, sizeof in->unit, "%s", o.unit ? o.unit : "");
        in->dt_s = o.dt;
        in->hpga_g = o.hpga;
        rc = np < (int)sizeof in->path && nu < (int)sizeof in->unit
                 ? 1
                 : sl_err_set(err, "sim: the motion's path or unit is too long");
    }
    free(o.copy);
    return rc;
}

const struct sl_driver sl_driver_sim = {
    .version = SL_DRIVER_VERSION,
    .prefix = "sim",
    .description = "simulated rig: a record on the table, the block by the exact solver",
    .open = sim_open,
    .read = sim_read,
    .close = sim_close,
    .input = sim_input,
    .dio_read = sim_dio_read,
};
