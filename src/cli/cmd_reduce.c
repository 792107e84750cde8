/* cmd_reduce.c — `shakelab reduce RUN...|--all`: runs to their numbers.
 * Each run's file is streamed through the reducer that record runs live. */
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "formats/chanfile.h"
#include "formats/chanmap.h"
#include "model/err.h"
#include "model/units.h"
#include "reduce/reduce.h"
#include "store/runs.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab reduce RUN... | --all [--lowpass HZ] [--lowpass-order N]\n"
    "                       [--pre-event S] [--spike-fraction F]\n"
    "\n"
    "Reduces runs again from their files (record reduces each run as it streams\n"
    "in, to the same numbers): HPGA, VPGA and k from the table accelerometers,\n"
    "the LVDT's peak (zeroed on the pre-event window, never high-passed), the\n"
    "block's acceleration at that instant, the residual, the time sliding, mu_d\n"
    "identified from the block accelerometer while sliding, and quality flags.\n"
    "Accelerometer offsets come from the pre-event window; --lowpass adds a\n"
    "zero-phase Butterworth (off by default).\n"
    "The processing is stored with each result.\n";

void run_series_free(struct run_series *rs)
{
    free(rs->map);
    free(rs->si);
    memset(rs, 0, sizeof *rs);
}

/* A run's file open for reading, with what converts its samples as they
 * were recorded: stored sample -> the driver's physical value (physN in
 * the file) -> the map's unit -> SI. */
struct run_file {
    char path[4096];
    double meta[4]; /* target HPGA, target k, markers */
    struct sl_chanfile *f;
    struct sl_chanfile_info info;
    struct sl_chanmap *map;
    struct sl_si_conv conv[SL_MAX_CHANNELS];
    size_t col[SL_MAX_CHANNELS];
};

static void run_file_close(struct run_file *rf)
{
    sl_chanfile_close(rf->f, NULL);
    sl_chanfile_info_free(&rf->info);
    free(rf->map);
    rf->f = NULL;
    rf->map = NULL;
}

static int run_file_open(struct sl_store *st, int64_t run_id, struct run_file *rf, struct sl_err *e)
{
    memset(rf, 0, sizeof *rf);
    struct sl_run_info ri;
    int found = sl_store_run_get(st, run_id, &ri, e);
    if (found < 0)
        return -1;
    if (found == 0)
        return sl_err_set(e, "%s: no run %lld", sl_store_path(st), (long long)run_id);
    snprintf(rf->path, sizeof rf->path, "%s", ri.file_path);
    rf->meta[0] = ri.target_hpga_g;
    rf->meta[1] = ri.target_k;
    rf->meta[2] = ri.marker_left_m;
    rf->meta[3] = ri.marker_right_m;
    sl_run_info_free(&ri);
    if (!*rf->path)
        return sl_err_set(e, "run %lld has no file", (long long)run_id);
    if (!(rf->f = sl_chanfile_open(rf->path, &rf->info, e)))
        return -1;
    if (!(rf->map = malloc(sizeof *rf->map))) {
        sl_err_set(e, "out of memory");
        goto fail;
    }
    if (!rf->info.map_ini) {
        sl_err_set(e, "%s: no channel map inside (not recorded by shakelab)", rf->path);
        goto fail;
    }
    if (sl_chanmap_parse(rf->info.map_ini, rf->path, rf->map, e) < 0)
        goto fail;
    for (size_t c = 0; c < rf->map->n; c++) {
        const struct sl_channel *q = &rf->map->ch[c];
        if (q->input >= rf->info.channels) {
            sl_err_set(e, "%s: channel '%s' is input %d of %d", rf->path, q->name, q->input,
                       rf->info.channels);
            goto fail;
        }
        double p[5] = {0, 1, 0, 0, 0}; /* phys c0..c3, origin */
        char key[32], v[256];
        snprintf(key, sizeof key, "phys%d", q->input);
        if (sl_ini_get(rf->info.run_ini, "run", key, v, sizeof v) == 0)
            sscanf(v, "%lf %lf %lf %lf @ %lf", &p[0], &p[1], &p[2], &p[3], &p[4]);
        sl_si_conv_init(&rf->conv[c], q, p, p[4]);
        rf->col[c] = (size_t)q->input;
    }
    return 0;
fail:
    run_file_close(rf);
    return -1;
}

/* reading a run's file in chunks of raw frames */
static void *chunk_buffer(const struct run_file *rf, size_t chunk)
{
    return malloc(chunk * (size_t)rf->info.channels *
                  (rf->info.is_int ? sizeof(int32_t) : sizeof(double)));
}

int run_series_load(struct sl_store *st, int64_t run_id, struct run_series *rs, struct sl_err *e)
{
    memset(rs, 0, sizeof *rs);
    struct run_file rf;
    if (run_file_open(st, run_id, &rf, e) < 0)
        return -1;
    size_t n = (size_t)rf.info.frames, nc = (size_t)rf.info.channels, chunk = 8192;
    size_t nmap = rf.map->n;
    void *raw = chunk_buffer(&rf, chunk);
    double *si = malloc((n ? n : 1) * (nmap ? nmap : 1) * sizeof *si);
    int rc = -1;
    if (!raw || !si) {
        sl_err_set(e, "out of memory");
        goto out;
    }
    size_t done = 0;
    while (done < n) {
        long got = sl_chanfile_read(rf.f, raw, n - done < chunk ? n - done : chunk, e);
        if (got < 0)
            goto out;
        if (got == 0)
            break;
        for (size_t c = 0; c < nmap; c++) {
            const void *src = rf.info.is_int ? (const void *)((int32_t *)raw + rf.col[c])
                                             : (const void *)((double *)raw + rf.col[c]);
            sl_si_conv_apply(&rf.conv[c], src, rf.info.is_int, nc, (size_t)got, si + c * n + done);
        }
        done += (size_t)got;
    }
    for (size_t c = 0; c < nmap; c++) { /* channels laid out done apart */
        if (done != n && c > 0)
            memmove(si + c * done, si + c * n, done * sizeof(double));
        const struct sl_channel *q = &rf.map->ch[c];
        rs->ch[c] = (struct sl_reduce_channel){
            q->name, q->role, q->full_scale > 0 ? sl_unit_to_si(q->unit, q->full_scale) : 0.0,
            si + c * done};
    }
    rs->si = si;
    si = NULL;
    rs->map = rf.map; /* the names the channels point to */
    rf.map = NULL;
    rs->n = done;
    rs->nchan = nmap;
    rs->rate_hz = rf.info.rate_hz;
    memcpy(rs->meta, rf.meta, sizeof rs->meta);
    rc = 0;
out:
    run_file_close(&rf);
    free(raw);
    free(si);
    return rc;
}

void reduce_channels(const struct sl_chanmap *map, struct sl_reduce_channel *ch)
{
    for (size_t c = 0; c < map->n; c++) {
        const struct sl_channel *q = &map->ch[c];
        ch[c] = (struct sl_reduce_channel){
            q->name, q->role, q->full_scale > 0 ? sl_unit_to_si(q->unit, q->full_scale) : 0.0,
            NULL};
    }
}

int reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
                   const struct sl_reduction *red, struct sl_err *e)
{
    char proc[1024];
    if (sl_reduce_processing_json(o, proc, sizeof proc) < 0)
        return sl_err_set(e, "reduce: the processing does not fit its record");
    return sl_store_reduction_save(st, run_id, red, proc, e);
}

/* the file streamed through the reducer, chunk by chunk */
int reduce_run(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
               struct sl_err *e)
{
    struct run_file rf;
    if (run_file_open(st, run_id, &rf, e) < 0)
        return -1;
    size_t chunk = 4096;
    struct sl_reduce_channel ch[SL_MAX_CHANNELS];
    reduce_channels(rf.map, ch);
    void *raw = chunk_buffer(&rf, chunk);
    struct sl_reducer *r = raw ? sl_reducer_new(rf.info.rate_hz, ch, rf.map->n, o, e) : NULL;
    int rc = -1;
    if (!raw) {
        sl_err_set(e, "out of memory");
        goto out;
    }
    if (!r)
        goto out;
    long got;
    while ((got = sl_chanfile_read(rf.f, raw, chunk, e)) > 0)
        if (sl_reducer_feed_raw(r, rf.conv, rf.col, raw, rf.info.is_int, (size_t)rf.info.channels,
                                (size_t)got, e) < 0)
            goto out;
    if (got < 0)
        goto out;
    struct sl_reduce_targets t = {rf.meta[0], rf.meta[1], rf.meta[2], rf.meta[3]};
    struct sl_reduction red;
    if (sl_reducer_finish(r, &t, &red, e) == 0 && reduction_save(st, run_id, o, &red, e) == 0)
        rc = 0;
out:
    sl_reducer_free(r);
    free(raw);
    run_file_close(&rf);
    return rc;
}

int cmd_reduce(const struct cli *c, int argc, char **argv)
{
    enum { O_ALL = 256, O_LP, O_LPO, O_PRE, O_SPIKE };
    static const struct option opts[] = {
        {"all", 0, 0, O_ALL},
        {"lowpass", 1, 0, O_LP},
        {"lowpass-order", 1, 0, O_LPO},
        {"pre-event", 1, 0, O_PRE},
        {"spike-fraction", 1, 0, O_SPIKE},
        {"help", 0, 0, 'h'},
        {0, 0, 0, 0},
    };
    struct sl_reduce_opts ro;
    sl_reduce_defaults(&ro);
    int all = 0, o;
    long order = ro.lowpass_order;
    struct sl_err e;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case O_ALL:
            all = 1;
            break;
        case O_LP:
            bad = cli_double(optarg, "--lowpass", &ro.lowpass_hz, &e);
            break;
        case O_LPO:
            bad = cli_int(optarg, "--lowpass-order", 2, 8, &order, &e);
            break;
        case O_PRE:
            bad = cli_double(optarg, "--pre-event", &ro.pre_event_s, &e);
            break;
        case O_SPIKE:
            bad = cli_double(optarg, "--spike-fraction", &ro.spike_fraction, &e);
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("reduce", "bad option");
        }
        if (bad)
            return cli_usage("reduce", "%s", e.msg);
    }
    ro.lowpass_order = (int)order;
    if (ro.lowpass_hz < 0 || ro.pre_event_s < 0 || !(ro.spike_fraction > 0) || order % 2)
        return cli_usage("reduce", "bad processing option (lowpass >= 0, an even order, "
                                   "pre-event >= 0, spike fraction > 0)");
    if (all == (optind < argc))
        return cli_usage("reduce", "give RUN ids or --all");
    struct sl_store *st = cli_open_store(c, "reduce");
    if (!st)
        return CLI_FAIL;
    int64_t *ids = NULL;
    size_t nids = 0;
    int rc = CLI_OK;
    if (all) {
        if (sl_store_runs_reducible(st, &ids, &nids, &e) < 0) {
            rc = cli_fail("reduce", &e);
            goto out;
        }
    } else {
        ids = calloc((size_t)(argc - optind), sizeof *ids);
        for (int i = optind; ids && i < argc; i++) {
            long v;
            if (cli_int(argv[i], "RUN", 1, 1L << 53, &v, &e) < 0) {
                free(ids);
                sl_store_close(st);
                return cli_usage("reduce", "%s", e.msg);
            }
            ids[nids++] = v;
        }
    }
    /* all the reductions of one call in one transaction */
    if (sl_store_begin(st, &e) < 0) {
        rc = cli_fail("reduce", &e);
        goto out;
    }
    size_t done = 0;
    for (size_t i = 0; i < nids; i++) {
        if (reduce_run(st, ids[i], &ro, &e) < 0) {
            fprintf(stderr, "shakelab: reduce: run %lld: %s\n", (long long)ids[i], e.msg);
            rc = CLI_FAIL;
            continue;
        }
        done++;
    }
    if (sl_store_commit(st, &e) < 0) {
        sl_store_rollback(st);
        rc = cli_fail("reduce", &e);
        goto out;
    }
    printf("%zu run%s reduced\n", done, done == 1 ? "" : "s");
out:
    free(ids);
    sl_store_close(st);
    return rc;
}
