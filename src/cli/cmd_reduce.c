/* cmd_reduce.c — `shakelab reduce RUN...|--all`: runs to their numbers.
 * reduce_run() is also what `record` calls when a run ends. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "formats/chanfile.h"
#include "formats/chanmap.h"
#include "model/err.h"
#include "model/units.h"
#include "reduce/reduce.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab reduce RUN... | --all [--lowpass HZ] [--lowpass-order N]\n"
    "                       [--pre-event S] [--spike-fraction F]\n"
    "\n"
    "Reduces runs again (record reduces each run when it ends): HPGA, VPGA and k\n"
    "from the table accelerometers, the LVDT's peak (zeroed on the pre-event\n"
    "window, never high-passed), the block's acceleration at that instant, the\n"
    "residual, the time sliding, mu_d identified from the block accelerometer\n"
    "while sliding, and quality flags. Accelerometer offsets come from the\n"
    "pre-event window; --lowpass adds a zero-phase Butterworth (off by default).\n"
    "The processing is stored with each result.\n";

void run_series_free(struct run_series *rs)
{
    free(rs->map);
    free(rs->si);
    memset(rs, 0, sizeof *rs);
}

/* The run's file, converted as it was recorded: stored sample -> the
 * driver's physical value (physN in the file) -> the map's unit -> SI. */
int run_series_load(struct sl_store *st, long long run_id, struct run_series *rs, struct sl_err *e)
{
    memset(rs, 0, sizeof *rs);
    sqlite3 *db = sl_store_db(st);
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(db,
                           "SELECT file_path, target_hpga_g, target_k, marker_left_m, "
                           "marker_right_m FROM run WHERE run_id = ?",
                           -1, &s, NULL) != SQLITE_OK)
        return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    sqlite3_bind_int64(s, 1, run_id);
    if (sqlite3_step(s) != SQLITE_ROW) {
        sqlite3_finalize(s);
        return sl_err_set(e, "%s: no run %lld", sl_store_path(st), run_id);
    }
    char path[4096] = "";
    if (sqlite3_column_text(s, 0))
        snprintf(path, sizeof path, "%s", sqlite3_column_text(s, 0));
    for (int i = 0; i < 4; i++)
        rs->meta[i] =
            sqlite3_column_type(s, i + 1) == SQLITE_NULL ? NAN : sqlite3_column_double(s, i + 1);
    sqlite3_finalize(s);
    if (!*path)
        return sl_err_set(e, "run %lld has no file", run_id);
    struct sl_chanfile_info info;
    struct sl_chanfile *f = sl_chanfile_open(path, &info, e);
    if (!f)
        return -1;
    int rc = -1;
    rs->map = malloc(sizeof *rs->map);
    size_t n = (size_t)info.frames, nc = (size_t)info.channels, chunk = 8192;
    void *raw = malloc(chunk * nc * (info.is_int ? sizeof(int32_t) : sizeof(double)));
    struct sl_chanmap *map = rs->map;
    if (!map || !raw) {
        sl_err_set(e, "out of memory");
        goto out;
    }
    if (!info.map_ini || sl_chanmap_parse(info.map_ini, path, map, e) < 0) {
        if (!info.map_ini)
            sl_err_set(e, "%s: no channel map inside (not recorded by shakelab)", path);
        goto out;
    }
    if (!(rs->si = malloc((n ? n : 1) * map->n * sizeof(double)))) {
        sl_err_set(e, "out of memory");
        goto out;
    }
    /* per channel: stored sample -> physical (physN) -> unit -> SI; folded into
     * one linear map when every step is linear */
    double conv[SL_MAX_CHANNELS][6]; /* phys c0..c3, origin, then a flag */
    for (size_t c = 0; c < map->n; c++) {
        const struct sl_channel *q = &map->ch[c];
        if (q->input >= (int)nc) {
            sl_err_set(e, "%s: channel '%s' is input %d of %zu", path, q->name, q->input, nc);
            goto out;
        }
        double *p = conv[c];
        p[0] = 0, p[1] = 1, p[2] = 0, p[3] = 0, p[4] = 0;
        char key[32], v[256];
        snprintf(key, sizeof key, "phys%d", q->input);
        if (sl_ini_get(info.run_ini, "run", key, v, sizeof v) == 0)
            sscanf(v, "%lf %lf %lf %lf @ %lf", &p[0], &p[1], &p[2], &p[3], &p[4]);
        p[5] = p[2] == 0 && p[3] == 0 && q->npoly <= 2;
        rs->ch[c] = (struct sl_reduce_channel){
            q->name, q->role, q->full_scale > 0 ? sl_unit_to_si(q->unit, q->full_scale) : 0.0,
            rs->si + c * n};
    }
    size_t done = 0;
    while (done < n) {
        long got = sl_chanfile_read(f, raw, n - done < chunk ? n - done : chunk, e);
        if (got < 0)
            goto out;
        if (got == 0)
            break;
        for (size_t c = 0; c < map->n; c++) {
            const struct sl_channel *q = &map->ch[c];
            const double *p = conv[c];
            double *out = rs->ch[c].x + done;
            size_t in = (size_t)q->input;
            if (p[5]) {
                /* linear all the way: si = A + B x */
                double c0 = q->npoly ? q->poly[0] : q->offset;
                double c1 = q->npoly == 2 ? q->poly[1] : (q->npoly ? 0.0 : q->scale);
                double s1 = sl_unit_to_si(q->unit, 1.0);
                double B = s1 * c1 * p[1], A = s1 * (c0 + c1 * (p[0] - p[1] * p[4]));
                if (info.is_int)
                    for (long i = 0; i < got; i++)
                        out[i] = A + B * ((int32_t *)raw)[(size_t)i * nc + in];
                else
                    for (long i = 0; i < got; i++)
                        out[i] = A + B * ((double *)raw)[(size_t)i * nc + in];
                continue;
            }
            for (long i = 0; i < got; i++) {
                double x = info.is_int ? (double)((int32_t *)raw)[(size_t)i * nc + in]
                                       : ((double *)raw)[(size_t)i * nc + in];
                double u = x - p[4], phys = p[0] + u * (p[1] + u * (p[2] + u * p[3]));
                out[i] = sl_unit_to_si(q->unit, sl_chan_value(q, phys));
            }
        }
        done += (size_t)got;
    }
    for (size_t c = 1; c < map->n; c++) /* channels laid out done apart */
        if (done != n) {
            memmove(rs->si + c * done, rs->ch[c].x, done * sizeof(double));
            rs->ch[c].x = rs->si + c * done;
        }
    rs->n = done;
    rs->nchan = map->n;
    rs->rate_hz = info.rate_hz;
    rc = 0;
out:
    sl_chanfile_close(f, NULL);
    sl_chanfile_info_free(&info);
    free(raw);
    if (rc < 0)
        run_series_free(rs);
    return rc;
}

int reduce_run(struct sl_store *st, long long run_id, const struct sl_reduce_opts *o,
               struct sl_err *e)
{
    struct run_series rs;
    if (run_series_load(st, run_id, &rs, e) < 0)
        return -1;
    struct sl_reduce_input in = {rs.rate_hz, rs.n,       rs.ch,      rs.nchan,
                                 rs.meta[0], rs.meta[1], rs.meta[2], rs.meta[3]};
    struct sl_reduction red;
    char proc[1024];
    int rc = -1;
    if (sl_reduce(&in, o, &red, e) == 0 && sl_reduce_processing_json(o, proc, sizeof proc) == 0 &&
        sl_store_reduction_save(st, run_id, &red, proc, e) == 0)
        rc = 0;
    run_series_free(&rs);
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
    long long *ids = NULL;
    size_t nids = 0;
    int rc = CLI_OK;
    if (all) {
        sqlite3_stmt *s;
        if (sqlite3_prepare_v2(sl_store_db(st),
                               "SELECT run_id FROM run WHERE file_path IS NOT NULL AND status "
                               "!= 'recording' ORDER BY run_id",
                               -1, &s, NULL) == SQLITE_OK) {
            size_t cap = 0;
            while (sqlite3_step(s) == SQLITE_ROW) {
                if (nids == cap) {
                    cap = cap ? 2 * cap : 256;
                    long long *ni = realloc(ids, cap * sizeof *ni);
                    if (!ni)
                        break;
                    ids = ni;
                }
                ids[nids++] = sqlite3_column_int64(s, 0);
            }
            sqlite3_finalize(s);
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
            fprintf(stderr, "shakelab: reduce: run %lld: %s\n", ids[i], e.msg);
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
