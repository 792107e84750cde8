/* record.c — a run from the driver to the store (see record.h). */
#include "record.h"

#include <errno.h>
#include <pthread.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "drivers/driver.h"
#include "formats/chanmap.h"
#include "formats/hash.h"
#include "formats/runmeta.h"
#include "lab/drive.h"
#include "lab/quicklook.h"
#include "lab/runs.h"
#include "model/campaign.h"
#include "model/paper.h"
#include "lab/play.h"
#include "lab/runmodel.h"
#include "store/campaigns.h"
#include "store/runs.h"
#include "store/store.h"

int sl_lab_out_dir(const char *dir, struct sl_err *err)
{
    size_t len = strlen(dir);
    char *buf = malloc(len + 1);
    if (!buf)
        return sl_err_set(err, "out of memory");
    memcpy(buf, dir, len + 1);
    int rc = 0;
    for (char *p = buf + 1; *p && rc == 0; p++)
        if (*p == '/') {
            *p = 0;
            if (mkdir(buf, 0777) < 0 && errno != EEXIST)
                rc = -1;
            *p = '/';
        }
    if (rc == 0 && mkdir(buf, 0777) < 0 && errno != EEXIST)
        rc = -1;
    free(buf);
    if (rc < 0 || access(dir, W_OK) != 0)
        return sl_err_set(err, "%s: cannot write there: %s", dir, strerror(errno));
    return 0;
}

/* v matched over the paper's grid and the campaigns' */
static int match_one(struct sl_store *st, int k, const double *paper, size_t np, double *v,
                     int *changed, struct sl_err *err)
{
    if (isnan(*v))
        return 0;
    double *g;
    size_t ng;
    if (sl_store_campaign_grids(st, k, &g, &ng, err) < 0)
        return -1;
    double *all = malloc((ng + np) * sizeof *all);
    if (!all) {
        free(g);
        return sl_err_set(err, "out of memory");
    }
    memcpy(all, paper, np * sizeof *all);
    if (ng)
        memcpy(all + np, g, ng * sizeof *all);
    *changed = sl_grid_match(*v, all, np + ng, v);
    free(all);
    free(g);
    return 0;
}

int sl_lab_match_targets(struct sl_store *st, double *hpga_g, double *k, int *changed,
                         struct sl_err *err)
{
    int ch = 0, ck = 0;
    if (match_one(st, 0, sl_paper_hpga_g, sl_paper_nhpga, hpga_g, &ch, err) < 0 ||
        match_one(st, 1, sl_paper_k, sl_paper_nk, k, &ck, err) < 0)
        return -1;
    *changed = ch | ck << 1;
    return 0;
}

/* the acquisition's sink: each block through the reducer, converted as
 * the file will be read (the driver's conversion, then the map's) */
struct stream_reduce {
    const struct sl_chanmap *map;
    const struct sl_reduce_opts *o;
    struct sl_reducer *r;
    struct sl_si_conv conv[SL_MAX_CHANNELS];
    size_t col[SL_MAX_CHANNELS];
    int failed;
    struct sl_err *err;
    const struct sl_lab_drive *drive; /* the run's input, to check its table against */
    struct sl_lab_friction_mu fric;   /* the surface's, for the model at the achieved input */
    double rate_hz;
};

static void stream_reduce_block(void *user, const struct sl_stream_info *si, const void *frames,
                                size_t n)
{
    struct stream_reduce *s = user;
    if (s->failed)
        return;
    if (!s->r) {
        struct sl_reduce_channel ch[SL_MAX_CHANNELS];
        sl_reduce_channels(s->map, ch);
        for (size_t c = 0; c < s->map->n; c++) {
            sl_si_conv_init(&s->conv[c], &s->map->ch[c], si->phys[c], si->phys_origin[c]);
            sl_si_conv_codes(&s->conv[c], si->code_lo[c], si->code_hi[c]);
            s->col[c] = c;
        }
        if (!(s->r = sl_reducer_new(si->rate_hz, ch, s->map->n, s->o, s->err))) {
            s->failed = 1;
            return;
        }
        sl_reducer_keep_table_h(s->r); /* the spectrum check and the model at the input */
        s->rate_hz = si->rate_hz;
    }
    if (sl_reducer_feed_raw(s->r, s->conv, s->col, frames, si->kind == SL_RAW_INT32, si->nchan, n,
                            s->err) < 0)
        s->failed = 1;
}

/* the run's file, made inside the transaction that logs the run */
struct make_file {
    struct sl_acq *acq;
    struct sl_run_meta meta;
};

static int make_file(void *user, int64_t run_id, const char *path, struct sl_err *err)
{
    struct make_file *m = user;
    m->meta.run_id = run_id;
    char *run_ini = sl_runmeta_format(&m->meta);
    if (!run_ini)
        return sl_err_set(err, "out of memory");
    int rc = sl_acq_create(m->acq, path, run_ini, err);
    free(run_ini);
    return rc;
}

/* the run's end and its reduction, made as it streamed by, into the store */
static void log_end(struct sl_store *st, const struct sl_reduce_opts *ro, struct stream_reduce *sr,
                    const struct sl_reduce_targets *t, struct sl_lab_recorded *res)
{
    struct sl_err he;
    res->hashed = sl_sha256_file(res->path, res->sha256, &he) == 0;
    if (!res->hashed)
        res->sha256[0] = 0;
    /* a signal before the planned end (--duration, or the source's end)
     * stops the run short: it is kept, and counts nowhere */
    res->stopped_short = res->acq.stopped && res->acq.frames < res->acq.planned;
    int short_ = res->stopped_short;
    char why[128];
    snprintf(why, sizeof why, "stopped by a signal after %llu of %llu frames",
             (unsigned long long)res->acq.frames, (unsigned long long)res->acq.planned);
    const char *message = res->acq.failed    ? res->acq_err.msg
                          : short_           ? why
                          : res->acq.stopped ? "stopped by a signal"
                                             : NULL;
    const char *status = res->acq.failed ? "failed" : short_ ? "stopped" : "complete";
    res->logged = sl_store_run_end(st, res->run_id, status, res->acq.frames,
                                   res->hashed ? res->sha256 : NULL, message, &res->log_err) == 0;
    res->reducible = res->acq.frames >= 3;
    struct sl_reduction red;
    if (res->reducible && sr->r && !sr->failed &&
        sl_reducer_finish(sr->r, t, &red, &res->reduce_err) == 0) {
        size_t nh;
        const double *h = sl_reducer_table_h(sr->r, &nh);
        sl_lab_drive_judge(sr->drive, h, nh, sr->rate_hz, &red);
        res->reduced =
            sl_lab_run_model(sr->r, sr->rate_hz, &sr->fric, &red, &res->reduce_err) == 0 &&
            sl_lab_reduction_save(st, res->run_id, ro, &red, &res->reduce_err) == 0;
    }
}

/* the run's quick look beside its file, and how long it took */
static void quicklook(struct sl_store *st, struct sl_lab_recorded *res)
{
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    res->quicklook_path = sl_lab_quicklook_path(res->path);
    if (!res->quicklook_path) {
        sl_err_set(&res->quicklook_err, "out of memory");
        return;
    }
    res->quicklook_written =
        sl_lab_quicklook(st, res->run_id, res->quicklook_path, &res->quicklook_err) == 0;
    clock_gettime(CLOCK_MONOTONIC, &b);
    res->quicklook_ms =
        1e3 * (double)(b.tv_sec - a.tv_sec) + 1e-6 * (double)(b.tv_nsec - a.tv_nsec);
}

/* the drive played with the run: started with the acquisition, fed on a
 * thread of its own until its end, stopped when the run ends first */
struct player {
    struct sl_lab_play *pl;
    struct sl_lab_play_opts o;
    volatile sig_atomic_t stop;
    pthread_t thread;
    int started;
    struct sl_lab_recorded *res;
};

static void *player_feed(void *user)
{
    struct player *p = user;
    p->res->played = sl_lab_play_finish(p->pl, &p->res->play, &p->res->play_err) == 0;
    return NULL;
}

static int player_start(void *user, struct sl_err *err)
{
    struct player *p = user;
    if (sl_lab_play_start(p->pl, err) < 0)
        return -1;
    if (pthread_create(&p->thread, NULL, player_feed, p) != 0) {
        p->stop = 1; /* the board plays what its buffer holds, then stops */
        return sl_err_set(err, "cannot start the drive's feeder thread");
    }
    p->started = p->res->play_started = 1;
    return 0;
}

/* the run over: the drive stopped if it still plays, its thread joined */
static void player_end(struct player *p)
{
    if (!p->pl)
        return;
    if (p->started) {
        p->stop = 1;
        pthread_join(p->thread, NULL);
    } else {
        sl_err_set(&p->res->play_err, "the drive was never started");
    }
    sl_lab_play_close(p->pl);
    p->pl = NULL;
}

int sl_lab_record(struct sl_store *st, const struct sl_lab_record *r, struct sl_lab_recorded *res,
                  struct sl_err *err)
{
    memset(res, 0, sizeof *res);
    struct sl_reduce_opts ro;
    if (r->reduce)
        ro = *r->reduce;
    else
        sl_reduce_defaults(&ro);
    /* the source first: a driver that cannot be opened leaves nothing */
    /* the run's input, read before the source starts */
    struct sl_lab_drive *drive = malloc(sizeof *drive);
    if (!drive)
        return sl_err_set(err, "out of memory");
    if (sl_lab_drive_resolve(st, r->uri, r->record_name, r->target_hpga_g, r->plan_run_id, drive,
                             err) < 0) {
        free(drive);
        return -1;
    }
    struct stream_reduce sr = {.map = r->map, .o = &ro, .err = &res->reduce_err, .drive = drive};
    if (sl_lab_friction_mu(st, r->surface ? r->surface : "default", &sr.fric, err) < 0) {
        free(drive);
        return -1;
    }
    sl_err_set(&res->reduce_err, "nothing was recorded");
    struct sl_acq_opts ao = {.uri = r->uri,
                             .map = r->map,
                             .rate_hz = r->rate_hz,
                             .duration_s = r->duration_s,
                             .speed = r->speed,
                             .stop = r->stop,
                             .live = r->live,
                             .sink = stream_reduce_block,
                             .sink_user = &sr,
                             .trigger = r->trigger};
    /* a drive to play: read and armed (nothing plays yet) before the source */
    struct player *player = calloc(1, sizeof *player);
    if (!player) {
        free(drive);
        return sl_err_set(err, "out of memory");
    }
    player->res = res;
    if (r->play) {
        player->o = *r->play;
        player->o.stop = &player->stop;
        if (!(player->pl = sl_lab_play_open(&player->o, err))) {
            free(player);
            free(drive);
            return -1;
        }
        ao.on_start = player_start;
        ao.start_user = player;
        if (!(ao.duration_s > 0))
            ao.duration_s = sl_lab_play_duration(player->pl) + 1.0;
    }
    struct make_file mf = {.acq = sl_acq_open(&ao, err)};
    if (!mf.acq) {
        player_end(player);
        free(player);
        free(drive);
        return -1;
    }
    /* armed: until the trigger fires nothing is written and no run exists */
    int armed = sl_acq_arm(mf.acq, &res->armed, err);
    if (armed < 0 || !res->armed.fired) {
        const char *what = r->trigger ? r->trigger->text : "manual";
        if (armed == 0 && r->stop && *r->stop)
            sl_err_set(err, "stopped before the trigger (%s) fired: nothing was recorded", what);
        else if (armed == 0)
            sl_err_set(err, "the source ended before the trigger (%s) fired: nothing was recorded",
                       what);
        res->never_fired = armed == 0;
        sl_acq_close(mf.acq);
        player_end(player);
        free(player);
        free(drive);
        return -1;
    }
    int level = r->trigger && r->trigger->kind != SL_TRIGGER_MANUAL;
    struct sl_run_timing timing = {.clock = res->armed.clock,
                                   .trigger = r->trigger ? r->trigger->text : "manual",
                                   .trigger_frame = level ? (long long)res->armed.pre_frames : -1,
                                   .pre_trigger_s = level ? r->trigger->pre_s : NAN};
    sl_utc_iso(res->armed.first_utc, timing.first_frame_utc, sizeof timing.first_frame_utc);
    if (level)
        sl_utc_iso(res->armed.trigger_utc, timing.trigger_utc, sizeof timing.trigger_utc);
    char ident[33];
    char *map_text = sl_chanmap_format_alloc(r->map);
    if (!map_text || sl_store_identity(st, ident, err) < 0) {
        if (!map_text)
            sl_err_set(err, "out of memory");
        free(map_text);
        sl_acq_close(mf.acq);
        player_end(player);
        free(player);
        free(drive);
        return -1;
    }
    mf.meta = (struct sl_run_meta){.store = ident,
                                   .driver = r->uri,
                                   .rate_hz = r->rate_hz,
                                   .label = r->label,
                                   .record_name = r->record_name,
                                   .target_hpga_g = r->target_hpga_g,
                                   .target_k = r->target_k,
                                   .rep = r->rep,
                                   .source_run_id = r->source_run_id,
                                   .source_store = r->source_store,
                                   .source_sha256 = r->source_sha256,
                                   .timing = &timing};
    struct sl_run_new rn = {.label = r->label,
                            .record_name = r->record_name,
                            .target_hpga_g = r->target_hpga_g,
                            .target_k = r->target_k,
                            .rep = r->rep,
                            .surface = r->surface,
                            .driver_uri = r->uri,
                            .rate_hz = r->rate_hz,
                            .channel_map = map_text,
                            .out_dir = r->out_dir,
                            .source_run_id = r->source_run_id,
                            .source_store = r->source_store,
                            .source_sha256 = r->source_sha256,
                            .timing = &timing,
                            .plan_run_id = r->plan_run_id};
    /* the run is logged and its file made and locked in one transaction:
     * once the run is seen, its recorder holds its file */
    int rc = sl_store_run_begin(st, &rn, r->map, make_file, &mf, &res->run_id, &res->path, err);
    free(map_text);
    if (rc < 0) {
        sl_acq_close(mf.acq);
        player_end(player);
        free(player);
        free(drive);
        return -1;
    }
    sl_acq_record(mf.acq, &res->acq, &res->acq_err);
    sl_acq_close(mf.acq);
    player_end(player);
    free(player);
    struct sl_reduce_targets t = {r->target_hpga_g, r->target_k, NAN, NAN};
    log_end(st, &ro, &sr, &t, res);
    sl_reducer_free(sr.r);
    free(drive);
    if (r->quicklook && res->logged && res->acq.frames >= 2)
        quicklook(st, res);
    return 0;
}

void sl_lab_recorded_free(struct sl_lab_recorded *res)
{
    free(res->path);
    res->path = NULL;
    free(res->quicklook_path);
    res->quicklook_path = NULL;
}
