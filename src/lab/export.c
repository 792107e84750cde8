/* export.c — the store's runs in the forms others read (see export.h). */
#define _XOPEN_SOURCE 700 /* nftw */
#include "export.h"

#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "formats/chanmap.h"
#include "formats/hdf5.h"
#include "formats/json.h"
#include "formats/path.h"
#include "lab/campaign.h"
#include "lab/compare.h"
#include "lab/quicklook.h"
#include "lab/report.h"
#include "lab/runfile.h"
#include "lab/runs.h"
#include "model/err.h"
#include "model/units.h"
#include "report/text.h"
#include "store/runs.h"
#include "store/store.h"

int sl_export_format_parse(const char *s, enum sl_export_format *f)
{
    static const char *const names[] = {"csv", "designsafe", "hdf5"};
    for (int i = 0; i < 3; i++)
        if (!strcmp(s, names[i])) {
            *f = (enum sl_export_format)i;
            return 0;
        }
    return -1;
}

void sl_lab_export_columns(const struct sl_lab_series *rs, struct sl_export_column *c)
{
    for (size_t i = 0; i < rs->nchan; i++) {
        const struct sl_channel *ch = &rs->map->ch[i];
        c[i].unit = "V";
        c[i].per_si = 1.0;
        if (sl_role_is_accel(ch->role) || ch->unit == SL_UNIT_G || ch->unit == SL_UNIT_MS2) {
            c[i].unit = "g";
            c[i].per_si = 1.0 / SL_G;
        } else if (ch->role == SL_ROLE_LVDT || sl_unit_is_length(ch->unit)) {
            c[i].unit = "in";
            c[i].per_si = 1.0 / SL_M_PER_IN;
        }
        snprintf(c[i].name, sizeof c[i].name, "%s_%s", ch->name, c[i].unit);
    }
}

int sl_lab_series_csv(FILE *o, const struct sl_lab_series *rs)
{
    struct sl_export_column col[SL_MAX_CHANNELS];
    sl_lab_export_columns(rs, col);
    fputs("time_s", o);
    for (size_t c = 0; c < rs->nchan; c++) {
        fputc(',', o);
        sl_csv_text(o, col[c].name);
    }
    fputc('\n', o);
    for (size_t i = 0; i < rs->n; i++) {
        fprintf(o, "%.6f", (double)i / rs->rate_hz);
        for (size_t c = 0; c < rs->nchan; c++)
            fprintf(o, ",%.9g", rs->ch[c].x[i] * col[c].per_si);
        fputc('\n', o);
    }
    return ferror(o) ? -1 : 0;
}

/* --- what is written goes to a sibling of dest, renamed onto it at the end */

struct stage {
    const char *dest;
    char *tmp;
    int dir;
};

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)ftw;
    return flag == FTW_DP ? rmdir(path) : unlink(path);
}

static int empty_dir(const char *path)
{
    DIR *d = opendir(path);
    if (!d)
        return 0;
    struct dirent *e;
    int empty = 1;
    while (empty && (e = readdir(d)))
        empty = !strcmp(e->d_name, ".") || !strcmp(e->d_name, "..");
    closedir(d);
    return empty;
}

static int stage_begin(const char *dest, int dir, struct stage *s, struct sl_err *err)
{
    *s = (struct stage){.dest = dest, .dir = dir};
    struct stat sb;
    if (stat(dest, &sb) == 0) {
        if (dir && !(S_ISDIR(sb.st_mode) && empty_dir(dest)))
            return sl_err_set(err, "%s: exists and is not an empty folder: give a new one", dest);
        if (!dir && S_ISDIR(sb.st_mode))
            return sl_err_set(err, "%s: is a folder: give a file", dest);
    }
    size_t len = strlen(dest) + 16;
    if (!(s->tmp = malloc(len)))
        return sl_err_set(err, "out of memory");
    snprintf(s->tmp, len, "%s.part-XXXXXX", dest);
    int fd = -1;
    if (dir ? !mkdtemp(s->tmp) : (fd = mkstemp(s->tmp)) < 0) {
        int e = errno;
        free(s->tmp);
        s->tmp = NULL;
        return sl_err_set(err, "%s: cannot write beside it: %s", dest, strerror(e));
    }
    if (fd >= 0)
        close(fd);
    return 0;
}

static void stage_abort(struct stage *s)
{
    if (s->tmp)
        s->dir ? (void)nftw(s->tmp, rm_entry, 16, FTW_DEPTH | FTW_PHYS) : (void)unlink(s->tmp);
    free(s->tmp);
    s->tmp = NULL;
}

static int stage_commit(struct stage *s, struct sl_err *err)
{
    if (s->dir && empty_dir(s->dest))
        rmdir(s->dest);
    if (rename(s->tmp, s->dest) != 0) {
        sl_err_set(err, "%s: cannot put the export in place: %s", s->dest, strerror(errno));
        stage_abort(s);
        return -1;
    }
    if (s->dir)
        chmod(s->dest, 0777 & ~umask(umask(0)));
    free(s->tmp);
    s->tmp = NULL;
    return 0;
}

/* --- files */

static int make_dir(const char *dir, const char *name, char **out, struct sl_err *err)
{
    if (!(*out = sl_path_join(dir, name)))
        return sl_err_set(err, "out of memory");
    if (mkdir(*out, 0777) != 0 && errno != EEXIST)
        return sl_err_set(err, "%s: cannot make the folder: %s", *out, strerror(errno));
    return 0;
}

struct out {
    FILE *f;
    char *path;
};

static int out_open(struct out *o, const char *dir, const char *name, struct sl_err *err)
{
    o->f = NULL;
    if (!(o->path = sl_path_join(dir, name)))
        return sl_err_set(err, "out of memory");
    if (!(o->f = fopen(o->path, "w")))
        return sl_err_set(err, "%s: cannot write: %s", o->path, strerror(errno));
    return 0;
}

static int out_close(struct out *o, struct sl_export_summary *sum, struct sl_err *err)
{
    int rc = 0;
    if (o->f && (ferror(o->f) | (fclose(o->f) != 0)))
        rc = sl_err_set(err, "%s: write failed: %s", o->path, strerror(errno));
    else if (o->f)
        sum->files++;
    free(o->path);
    o->f = NULL;
    o->path = NULL;
    return rc;
}

static int copy_file(const char *from, const char *dir, const char *name,
                     struct sl_export_summary *sum, struct sl_err *err)
{
    FILE *in = fopen(from, "rb");
    if (!in)
        return sl_err_set(err, "%s: cannot read: %s", from, strerror(errno));
    struct out o;
    int rc = out_open(&o, dir, name, err);
    char buf[1 << 16];
    size_t got;
    while (rc == 0 && (got = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, got, o.f) != got)
            rc = sl_err_set(err, "%s: write failed: %s", o.path, strerror(errno));
    if (rc == 0 && ferror(in))
        rc = sl_err_set(err, "%s: read failed", from);
    fclose(in);
    if (out_close(&o, sum, err) < 0)
        rc = -1;
    return rc;
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

static void utc_now(char *buf, size_t len)
{
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* --- the runs, read once */

struct run_set {
    struct sl_run_row *rows;
    size_t n;
    char ident[33], when[32];
};

static double in_units(double si, double per)
{
    return isnan(si) ? NAN : si * per;
}

static int reduced(const struct sl_run_row *r)
{
    return r->reduced_at && *r->reduced_at;
}

static void model_json(struct sl_json *j, const char *key, const struct sl_reduction_model *m)
{
    if (isnan(m->mu_d)) {
        sl_json_str(j, key, NULL);
        return;
    }
    sl_json_object(j, key);
    sl_json_num(j, "mu_s", m->mu_s);
    sl_json_num(j, "mu_d", m->mu_d);
    sl_json_num(j, "peak_disp_in", m->peak_disp_m / SL_M_PER_IN);
    sl_json_num(j, "acc_at_peak_g", m->acc_at_peak_ms2 / SL_G);
    sl_json_num(j, "residual_disp_in", m->residual_disp_m / SL_M_PER_IN);
    sl_json_num(j, "slide_time_s", m->slide_time_s);
    sl_json_end(j);
}

/* a run's sidecar: what it is, its channels, its reduction and flags,
 * whether it counts, its model (rs NULL: a run without a file) */
static void run_json(FILE *o, const struct sl_run_row *r, const struct sl_lab_series *rs,
                     const char *csv, const char *wav)
{
    struct sl_json j;
    sl_json_start(&j, o);
    sl_json_object(&j, NULL);
    sl_json_str(&j, "format", "shakelab run 1");
    sl_json_object(&j, "run");
    sl_json_int(&j, "run_id", r->run_id);
    sl_json_str(&j, "label", r->label);
    sl_json_str(&j, "record_name", r->record_name);
    sl_json_str(&j, "status", r->status);
    sl_json_str(&j, "surface", r->surface);
    sl_json_num(&j, "target_hpga_g", r->target_hpga_g);
    sl_json_num(&j, "target_k", r->target_k);
    if (r->rep >= 0)
        sl_json_int(&j, "rep", r->rep);
    else
        sl_json_str(&j, "rep", NULL);
    sl_json_str(&j, "started_at", r->started_at);
    sl_json_str(&j, "first_frame_utc", *r->first_frame_utc ? r->first_frame_utc : NULL);
    sl_json_str(&j, "clock_source", *r->clock_source ? r->clock_source : NULL);
    sl_json_str(&j, "trigger", *r->trigger ? r->trigger : NULL);
    sl_json_num(&j, "rate_hz", r->rate_hz);
    sl_json_int(&j, "frames", r->frames);
    sl_json_str(&j, "driver_uri", r->driver_uri);
    sl_json_str(&j, "sha256", *r->sha256 ? r->sha256 : NULL);
    sl_json_str(&j, "message", *r->message ? r->message : NULL);
    sl_json_str(&j, "excluded_why", *r->excluded_why ? r->excluded_why : NULL);
    sl_json_str(&j, "plan", *r->plan ? r->plan : NULL);
    sl_json_num(&j, "marker_left_in", in_units(r->marker_left_m, 1 / SL_M_PER_IN));
    sl_json_num(&j, "marker_right_in", in_units(r->marker_right_m, 1 / SL_M_PER_IN));
    sl_json_end(&j);
    sl_json_object(&j, "files");
    sl_json_str(&j, "wav", wav);
    sl_json_str(&j, "csv", csv);
    sl_json_end(&j);
    sl_json_array(&j, "channels");
    struct sl_export_column col[SL_MAX_CHANNELS];
    if (rs)
        sl_lab_export_columns(rs, col);
    for (size_t c = 0; rs && c < rs->nchan; c++) {
        const struct sl_channel *ch = &rs->map->ch[c];
        sl_json_object(&j, NULL);
        sl_json_str(&j, "name", ch->name);
        sl_json_int(&j, "input", ch->input);
        sl_json_str(&j, "role", sl_role_name(ch->role));
        sl_json_str(&j, "unit", sl_unit_name(ch->unit));
        sl_json_str(&j, "column", col[c].name);
        sl_json_str(&j, "column_unit", col[c].unit);
        sl_json_num(&j, "column_per_si", col[c].per_si);
        if (ch->npoly) {
            sl_json_array(&j, "poly");
            for (int k = 0; k < ch->npoly; k++)
                sl_json_num(&j, NULL, ch->poly[k]);
            sl_json_end(&j);
        } else {
            sl_json_num(&j, "scale", ch->scale);
            sl_json_num(&j, "offset", ch->offset);
        }
        sl_json_num(&j, "full_scale", ch->full_scale > 0 ? ch->full_scale : NAN);
        sl_json_end(&j);
    }
    sl_json_end(&j);
    if (!reduced(r)) {
        sl_json_str(&j, "reduction", NULL);
    } else {
        sl_json_object(&j, "reduction");
        sl_json_str(&j, "reduced_at", r->reduced_at);
        sl_json_num(&j, "hpga_g", r->hpga_ms2 / SL_G);
        sl_json_num(&j, "vpga_g", r->vpga_ms2 / SL_G);
        sl_json_num(&j, "k", r->k);
        sl_json_num(&j, "k_peaks", r->k_peaks);
        sl_json_num(&j, "peak_disp_in", r->peak_disp_m / SL_M_PER_IN);
        sl_json_num(&j, "peak_disp_time_s", r->peak_disp_time_s);
        sl_json_num(&j, "acc_at_peak_g", r->acc_at_peak_ms2 / SL_G);
        sl_json_num(&j, "residual_disp_in", r->residual_disp_m / SL_M_PER_IN);
        sl_json_num(&j, "slide_time_s", r->slide_time_s);
        sl_json_num(&j, "mu_d_identified", r->mu_d);
        sl_json_num(&j, "mu_d_scatter", r->mu_d_scatter);
        sl_json_num(&j, "pre_event_s", r->pre_event_s);
        sl_json_num(&j, "noise_rms_g_table_h", r->noise_rms[SL_NOISE_TABLE_H] / SL_G);
        sl_json_num(&j, "noise_rms_g_table_v", r->noise_rms[SL_NOISE_TABLE_V] / SL_G);
        sl_json_num(&j, "noise_rms_g_block_h", r->noise_rms[SL_NOISE_BLOCK_H] / SL_G);
        sl_json_num(&j, "noise_rms_in_lvdt", r->noise_rms[SL_NOISE_LVDT] / SL_M_PER_IN);
        sl_json_num(&j, "spectrum_ratio_mean", r->spectrum_ratio[0]);
        sl_json_num(&j, "spectrum_ratio_min", r->spectrum_ratio[1]);
        sl_json_num(&j, "spectrum_ratio_max", r->spectrum_ratio[2]);
        sl_json_num(&j, "command_lag_ms", r->command_lag_ms);
        sl_json_num(&j, "command_peak_ratio", r->command_peak_ratio);
        sl_json_str(&j, "processing", r->processing);
        sl_json_end(&j);
    }
    sl_json_array(&j, "flags");
    for (const char *f = r->flags; f && *f;) {
        size_t k = strcspn(f, ",");
        char one[160], says[512];
        snprintf(one, sizeof one, "%.*s", (int)(k < sizeof one ? k : sizeof one - 1), f);
        sl_json_object(&j, NULL);
        sl_json_str(&j, "flag", one);
        sl_json_str(&j, "meaning", sl_flag_meaning(one, says, sizeof says));
        sl_json_end(&j);
        f += k + (f[k] == ',');
    }
    sl_json_end(&j);
    const char *why = *r->hard_reason ? r->hard_reason : r->flag_reason;
    sl_json_bool(&j, "counts", !*why);
    sl_json_str(&j, "not_counted_why", *why ? why : NULL);
    sl_json_object(&j, "model");
    model_json(&j, "friction", &r->model[SL_MODEL_FRICTION]);
    model_json(&j, "identified", &r->model[SL_MODEL_IDENTIFIED]);
    sl_json_str(&j, "vertical", *r->model_vertical ? r->model_vertical : NULL);
    sl_json_bool(&j, "friction_stale", r->model_stale);
    sl_json_end(&j);
    sl_json_end(&j);
    sl_json_finish(&j);
}

/* run-NNNNNN.csv and run-NNNNNN.json in dir (and the file itself and its
 * quick look, with copies) */
static int run_files(struct sl_store *st, const struct sl_run_row *r, const char *dir, int copies,
                     struct sl_export_summary *sum, struct sl_err *err)
{
    char stem[32], csv[40], json[40];
    snprintf(stem, sizeof stem, "run-%06lld", (long long)r->run_id);
    snprintf(csv, sizeof csv, "%s.csv", stem);
    snprintf(json, sizeof json, "%s.json", stem);
    struct sl_lab_series rs;
    int have = *r->file_path != 0;
    if (have && sl_lab_series_load(st, r->run_id, &rs, err) < 0)
        return -1;
    int rc = 0;
    struct out o = {0};
    char wav[40];
    snprintf(wav, sizeof wav, "%s.wav", stem);
    if (have) {
        rc = out_open(&o, dir, csv, err);
        if (rc == 0 && sl_lab_series_csv(o.f, &rs) < 0)
            rc = sl_err_set(err, "%s: write failed", o.path);
        if (out_close(&o, sum, err) < 0)
            rc = -1;
        sum->samples += rs.n * rs.nchan;
    }
    if (rc == 0 && copies && have) {
        char *file = sl_store_resolve(st, r->file_path),
             *ql = file ? sl_lab_quicklook_path(file) : NULL;
        rc = !file || !ql ? sl_err_set(err, "out of memory") : copy_file(file, dir, wav, sum, err);
        if (rc == 0 && access(ql, R_OK) == 0) {
            char qn[40];
            snprintf(qn, sizeof qn, "%s.html", stem);
            rc = copy_file(ql, dir, qn, sum, err);
        }
        free(file);
        free(ql);
    }
    if (rc == 0)
        rc = out_open(&o, dir, json, err);
    if (rc == 0)
        run_json(o.f, r, have ? &rs : NULL, have ? csv : NULL,
                 have ? (copies ? wav : base_name(r->file_path)) : NULL);
    if (o.path && out_close(&o, sum, err) < 0)
        rc = -1;
    if (have)
        sl_lab_series_free(&rs);
    sum->runs += rc == 0;
    return rc;
}

/* export.json: what was exported, and (no_report) why analysis/ has no report */
static int export_index(const struct run_set *rs, const char *dir, const char *format,
                        const char *no_report, struct sl_export_summary *sum, struct sl_err *err)
{
    struct out o;
    if (out_open(&o, dir, "export.json", err) < 0)
        return -1;
    struct sl_json j;
    sl_json_start(&j, o.f);
    sl_json_object(&j, NULL);
    sl_json_str(&j, "format", format);
    sl_json_str(&j, "software", "shakelab " SL_VERSION);
    sl_json_str(&j, "store_identity", rs->ident);
    sl_json_str(&j, "exported_at", rs->when);
    if (no_report)
        sl_json_str(&j, "report_not_written", no_report);
    sl_json_array(&j, "runs");
    for (size_t i = 0; i < rs->n; i++) {
        char stem[32];
        snprintf(stem, sizeof stem, "run-%06lld", (long long)rs->rows[i].run_id);
        sl_json_object(&j, NULL);
        sl_json_int(&j, "run_id", rs->rows[i].run_id);
        sl_json_str(&j, "stem", stem);
        sl_json_bool(&j, "samples", *rs->rows[i].file_path != 0);
        sl_json_end(&j);
    }
    sl_json_end(&j);
    sl_json_end(&j);
    sl_json_finish(&j);
    return out_close(&o, sum, err);
}

/* --- designsafe: the store's tables and views as CSV, and what each
 * column is */

/* a column's unit, by the store's naming: the suffix says it */
static const char *unit_of(const char *col)
{
    static const struct {
        const char *suffix, *unit;
    } u[] = {{"_g", "g"},     {"_in", "in"},  {"_ms2", "m/s2"}, {"_m", "m"},
             {"_s", "s"},     {"_hz", "Hz"},  {"_ms", "ms"},    {"_deg", "degree"},
             {"_utc", "UTC"}, {"_at", "UTC"}, {"_n", "N"},      {"_rad", "rad"}};
    size_t n = strlen(col);
    for (size_t i = 0; i < sizeof u / sizeof u[0]; i++) {
        size_t k = strlen(u[i].suffix);
        if (n > k && !strcmp(col + n - k, u[i].suffix))
            return u[i].unit;
    }
    if (!strcmp(col, "k") || !strncmp(col, "mu_", 3) || !strncmp(col, "k_", 2) ||
        strstr(col, "ratio") || !strcmp(col, "p") || !strncmp(col, "p_", 2) ||
        !strncmp(col, "exp_p", 5) || !strncmp(col, "model_p", 7))
        return "1";
    return "";
}

static void dict_row(struct out *d, const char *file, const char *col, const char *type,
                     const char *unit, const char *what)
{
    const char *v[5] = {file, col, type, unit, what};
    for (int i = 0; i < 5; i++) {
        if (i)
            fputc(',', d->f);
        sl_csv_text(d->f, v[i]);
    }
    fputc('\n', d->f);
}

/* a table or view of the store as name.csv in dir, and its columns in the
 * dictionary */
static int table_csv(struct sl_store *st, const char *name, const char *dir, const char *rel,
                     const char *what, struct out *d, struct sl_export_summary *sum,
                     struct sl_err *err)
{
    struct sl_store_table t;
    if (sl_store_table_read(st, name, &t, err) < 0)
        return -1;
    char file[96], relfile[160];
    snprintf(file, sizeof file, "%s.csv", name);
    snprintf(relfile, sizeof relfile, "%s/%s", rel, file);
    struct out o;
    int rc = out_open(&o, dir, file, err);
    for (size_t c = 0; rc == 0 && c < t.ncol; c++) {
        if (c)
            fputc(',', o.f);
        sl_csv_text(o.f, t.col[c]);
        char desc[512];
        snprintf(desc, sizeof desc, "%s: the store's %s.%s (schema/*.sql)", what, name, t.col[c]);
        dict_row(d, relfile, t.col[c], *t.type[c] ? t.type[c] : "as stored", unit_of(t.col[c]),
                 desc);
    }
    if (rc == 0)
        fputc('\n', o.f);
    for (size_t r = 0; rc == 0 && r < t.nrow; r++) {
        for (size_t c = 0; c < t.ncol; c++) {
            if (c)
                fputc(',', o.f);
            const char *v = t.cell[r * t.ncol + c];
            if (v)
                sl_csv_text(o.f, v);
        }
        fputc('\n', o.f);
    }
    if (out_close(&o, sum, err) < 0)
        rc = -1;
    sl_store_table_free(&t);
    return rc;
}

/* the sidecar's and the run CSV's fields, for the dictionary */
static void dict_runs(struct out *d)
{
    static const char *const f[][4] = {
        {"time_s", "REAL", "s", "time from the run file's first frame"},
        {"NAME_g", "REAL", "g", "an accelerometer channel (or any in g or m/s2) in g"},
        {"NAME_in", "REAL", "in", "the LVDT (or any length channel) in inches"},
        {"NAME_V", "REAL", "V", "any other channel in its SI unit"},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        dict_row(d, "events/run-NNNNNN/run-NNNNNN.csv", f[i][0], f[i][1], f[i][2], f[i][3]);
    static const char *const k[][4] = {
        {"run.*", "object", "",
         "the run as logged: run_id, label, record_name, status, surface, "
         "target_hpga_g, target_k, rep, started_at, first_frame_utc, "
         "clock_source, trigger, rate_hz, frames, driver_uri, sha256, "
         "message, excluded_why, plan, marker_left_in, marker_right_in"},
        {"files.wav, files.csv", "text", "",
         "the run's file (a WAV of libsndfile, its "
         "metadata inside) and its samples as CSV"},
        {"channels[]", "array", "",
         "each channel of the map: name, input, role, unit (the "
         "map's), column and column_unit (the CSV's), column_per_si "
         "(column = SI x it), scale and offset (value in unit = offset "
         "+ scale x raw) or poly (c0 + c1 raw + ...), full_scale"},
        {"reduction.*", "object", "",
         "the stored reduction in g, in and s: hpga_g, vpga_g, k "
         "(least squares), k_peaks, peak_disp_in, peak_disp_time_s, "
         "acc_at_peak_g, residual_disp_in, slide_time_s, "
         "mu_d_identified, mu_d_scatter, pre_event_s, noise floors, "
         "spectrum ratios, command lag, processing (JSON)"},
        {"flags[]", "array", "", "each flag the reduction raised, with what it means"},
        {"counts, not_counted_why", "bool, text", "",
         "whether the run counts in the "
         "comparison, and why not"},
        {"model.friction, model.identified", "object", "in, g, s",
         "the exact Coulomb model at the run's achieved input, at the surface's friction-test "
         "mu_d and at the run's identified mu_d: mu_s, mu_d, peak_disp_in, acc_at_peak_g, "
         "residual_disp_in, slide_time_s"},
    };
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++)
        dict_row(d, "events/run-NNNNNN/run-NNNNNN.json", k[i][0], k[i][1], k[i][2], k[i][3]);
}

static int readme(const char *dir, struct sl_export_summary *sum, struct sl_err *err)
{
    struct out o;
    if (out_open(&o, dir, "README.txt", err) < 0)
        return -1;
    fputs("A shaking-table campaign of unanchored equipment, exported by shakelab " SL_VERSION
          "\nin the layout of the NHERI DesignSafe data depot's experimental model.\n\n"
          "experiment/           the store's identity, the surfaces and the run plans\n"
          "model_configuration/  the specimen (a rigid block standing free on a surface)\n"
          "                      and each surface's friction tests and estimate\n"
          "sensor_information/   every run's channels with their calibrations\n"
          "events/               a folder per run: its file (WAV, its metadata inside),\n"
          "                      its samples as CSV in g and in, its sidecar JSON and its\n"
          "                      quick look; run.csv and reduction.csv list them all\n"
          "analysis/             the campaigns, the model's predictions, experiment\n"
          "                      beside model per cell and per run, and the report\n"
          "data_dictionary.csv   every file's every column: type, unit, meaning\n",
          o.f);
    return out_close(&o, sum, err);
}

static int designsafe(struct sl_store *st, const struct run_set *rs, const char *dir,
                      struct sl_export_summary *sum, struct sl_err *err)
{
    static const char *const sub[] = {"experiment", "model_configuration", "sensor_information",
                                      "events", "analysis"};
    char *d[5] = {0};
    int rc = 0;
    for (int i = 0; rc == 0 && i < 5; i++)
        rc = make_dir(dir, sub[i], &d[i], err);
    struct out dict = {0};
    if (rc == 0)
        rc = out_open(&dict, dir, "data_dictionary.csv", err);
    if (rc == 0) {
        fputs("file,column,type,unit,description\n", dict.f);
        rc = readme(dir, sum, err);
    }
    static const struct {
        int at;
        const char *name, *what;
    } tables[] = {
        {0, "surface", "a surface the block stands on"},
        {0, "plan", "a run plan"},
        {0, "plan_run_status", "each planned run and its attempts"},
        {1, "friction_test", "a friction test (pull: mu_s = F/N; tilt: mu_s = tan theta)"},
        {2, "channel", "a run's channel as recorded, with its calibration"},
        {3, "run", "a run as logged"},
        {3, "reduction", "a run's reduction, SI"},
        {3, "run_model", "the model at a run's achieved input, SI"},
        {4, "campaign", "an analytical campaign (SIMQKE motions, the exact solver)"},
        {4, "cell_prediction", "the model per HPGA/k cell"},
        {4, "cell_compare", "experiment beside model per cell and threshold"},
        {4, "run_compare", "each run against the model at its own input"},
    };
    for (size_t i = 0; rc == 0 && i < sizeof tables / sizeof tables[0]; i++)
        rc = table_csv(st, tables[i].name, d[tables[i].at], sub[tables[i].at], tables[i].what,
                       &dict, sum, err);
    if (rc == 0)
        dict_runs(&dict);
    for (size_t i = 0; rc == 0 && i < rs->n; i++) {
        char stem[32], *ev = NULL;
        snprintf(stem, sizeof stem, "run-%06lld", (long long)rs->rows[i].run_id);
        rc = make_dir(d[3], stem, &ev, err);
        if (rc == 0)
            rc = run_files(st, &rs->rows[i], ev, 1, sum, err);
        free(ev);
    }
    /* the report of the campaign compare chooses, as `shakelab report`
     * writes it; where none can be chosen, export.json says why */
    int64_t id = 0;
    struct sl_err why;
    char *rep = rc == 0 ? sl_path_join(d[4], "report.html") : NULL;
    int has = rc == 0 && sl_lab_campaign(st, NULL, NULL, &id, &why) == 0;
    if (rc == 0 && has) {
        rc = rep ? sl_lab_report(st, id, NULL, rep, err) : sl_err_set(err, "out of memory");
        sum->files += rc == 0;
    }
    free(rep);
    if (rc == 0)
        rc = export_index(rs, dir, "shakelab export designsafe 1", has ? NULL : why.msg, sum, err);
    if (out_close(&dict, sum, err) < 0)
        rc = -1;
    for (int i = 0; i < 5; i++)
        free(d[i]);
    return rc;
}

/* --- hdf5 */

static int h5_run(struct sl_store *st, struct sl_h5 *h, const struct sl_run_row *r,
                  struct sl_export_summary *sum, struct sl_err *err)
{
    char g[48];
    snprintf(g, sizeof g, "/runs/run-%06lld", (long long)r->run_id);
    if (sl_h5_group(h, g, err) < 0)
        return -1;
    const char *why = *r->hard_reason ? r->hard_reason : r->flag_reason;
    const struct {
        const char *name, *v;
    } txt[] = {
        {"label", r->label},           {"record_name", r->record_name},
        {"status", r->status},         {"surface", r->surface},
        {"started_at", r->started_at}, {"first_frame_utc", r->first_frame_utc},
        {"sha256", r->sha256},         {"flags", r->flags},
        {"not_counted_why", why},      {"file", *r->file_path ? base_name(r->file_path) : ""}};
    for (size_t i = 0; i < sizeof txt / sizeof txt[0]; i++)
        if (sl_h5_attr_text(h, g, txt[i].name, txt[i].v, err) < 0)
            return -1;
    if (sl_h5_attr_int(h, g, "run_id", r->run_id, err) < 0 ||
        sl_h5_attr_num(h, g, "target_hpga_g", r->target_hpga_g, err) < 0 ||
        sl_h5_attr_num(h, g, "target_k", r->target_k, err) < 0 ||
        sl_h5_attr_int(h, g, "rep", r->rep, err) < 0 ||
        sl_h5_attr_num(h, g, "rate_hz", r->rate_hz, err) < 0 ||
        sl_h5_attr_int(h, g, "frames", r->frames, err) < 0 ||
        sl_h5_attr_int(h, g, "counts", !*why, err) < 0)
        return -1;
    if (!*r->file_path)
        return 0;
    struct sl_lab_series rs;
    if (sl_lab_series_load(st, r->run_id, &rs, err) < 0)
        return -1;
    struct sl_export_column col[SL_MAX_CHANNELS];
    sl_lab_export_columns(&rs, col);
    double *v = malloc((rs.n ? rs.n : 1) * sizeof *v);
    int rc = v ? 0 : sl_err_set(err, "out of memory");
    for (size_t c = 0; rc == 0 && c < rs.nchan; c++) {
        const struct sl_channel *ch = &rs.map->ch[c];
        char name[64], path[160], poly[SL_MAX_POLY * 26 + 1] = "";
        snprintf(name, sizeof name, "%s", ch->name);
        for (char *p = name; *p; p++) /* '/' divides an HDF5 path */
            if (*p == '/')
                *p = '_';
        snprintf(path, sizeof path, "%s/%s", g, name);
        for (size_t i = 0; i < rs.n; i++)
            v[i] = rs.ch[c].x[i] * col[c].per_si;
        for (int k = 0, w = 0; k < ch->npoly && w < (int)sizeof poly; k++)
            w += snprintf(poly + w, sizeof poly - (size_t)w, "%s%.17g", k ? "," : "", ch->poly[k]);
        rc = sl_h5_doubles(h, path, v, rs.n, err) < 0 ||
                     sl_h5_attr_text(h, path, "name", ch->name, err) < 0 ||
                     sl_h5_attr_text(h, path, "unit", col[c].unit, err) < 0 ||
                     sl_h5_attr_text(h, path, "role", sl_role_name(ch->role), err) < 0 ||
                     sl_h5_attr_text(h, path, "map_unit", sl_unit_name(ch->unit), err) < 0 ||
                     sl_h5_attr_int(h, path, "input", ch->input, err) < 0 ||
                     sl_h5_attr_num(h, path, "scale", ch->npoly ? NAN : ch->scale, err) < 0 ||
                     sl_h5_attr_num(h, path, "offset", ch->npoly ? NAN : ch->offset, err) < 0 ||
                     sl_h5_attr_text(h, path, "poly", poly, err) < 0 ||
                     sl_h5_attr_num(h, path, "full_scale",
                                    ch->full_scale > 0 ? ch->full_scale : NAN, err) < 0 ||
                     sl_h5_attr_num(h, path, "per_si", col[c].per_si, err) < 0 ||
                     sl_h5_attr_num(h, path, "dt_s", 1.0 / rs.rate_hz, err) < 0
                 ? -1
                 : 0;
    }
    sum->samples += rs.n * rs.nchan;
    free(v);
    sl_lab_series_free(&rs);
    return rc;
}

/* the reductions as one table, a row per run (NAN where not reduced) */
static int h5_reductions(struct sl_h5 *h, const struct run_set *rs, struct sl_err *err)
{
    enum { ND = 12 };
    static const char *const dn[ND] = {"hpga_g",
                                       "vpga_g",
                                       "k",
                                       "peak_disp_in",
                                       "peak_disp_time_s",
                                       "acc_at_peak_g",
                                       "residual_disp_in",
                                       "slide_time_s",
                                       "mu_d_identified",
                                       "mu_d_scatter",
                                       "model_peak_disp_in_friction",
                                       "model_peak_disp_in_identified"};
    size_t n = rs->n ? rs->n : 1;
    double *d = malloc(ND * n * sizeof *d);
    int64_t *id = malloc(n * sizeof *id), *counts = malloc(n * sizeof *counts);
    const char **flags = malloc(n * sizeof *flags), **why = malloc(n * sizeof *why);
    int rc = d && id && counts && flags && why ? 0 : sl_err_set(err, "out of memory");
    for (size_t i = 0; rc == 0 && i < rs->n; i++) {
        const struct sl_run_row *r = &rs->rows[i];
        int red = reduced(r);
        const double v[ND] = {r->hpga_ms2 / SL_G,
                              r->vpga_ms2 / SL_G,
                              r->k,
                              r->peak_disp_m / SL_M_PER_IN,
                              r->peak_disp_time_s,
                              r->acc_at_peak_ms2 / SL_G,
                              r->residual_disp_m / SL_M_PER_IN,
                              r->slide_time_s,
                              r->mu_d,
                              r->mu_d_scatter,
                              r->model[SL_MODEL_FRICTION].peak_disp_m / SL_M_PER_IN,
                              r->model[SL_MODEL_IDENTIFIED].peak_disp_m / SL_M_PER_IN};
        for (int c = 0; c < ND; c++)
            d[c * n + i] = red ? v[c] : NAN;
        id[i] = r->run_id;
        why[i] = *r->hard_reason ? r->hard_reason : r->flag_reason;
        counts[i] = !*why[i];
        flags[i] = r->flags;
    }
    struct sl_h5_column col[ND + 4];
    col[0] = (struct sl_h5_column){"run_id", SL_H5_INT, NULL, id, NULL};
    for (int c = 0; c < ND; c++)
        col[1 + c] = (struct sl_h5_column){dn[c], SL_H5_DOUBLE, d ? d + c * n : NULL, NULL, NULL};
    col[ND + 1] = (struct sl_h5_column){"counts", SL_H5_INT, NULL, counts, NULL};
    col[ND + 2] = (struct sl_h5_column){"not_counted_why", SL_H5_TEXT, NULL, NULL, why};
    col[ND + 3] = (struct sl_h5_column){"flags", SL_H5_TEXT, NULL, NULL, flags};
    if (rc == 0)
        rc = sl_h5_table(h, "/reductions", col, ND + 4, rs->n, err);
    free(d);
    free(id);
    free(counts);
    free(flags);
    free(why);
    return rc;
}

static int hdf5(struct sl_store *st, const struct run_set *rs, const char *file,
                struct sl_export_summary *sum, struct sl_err *err)
{
    struct sl_h5 *h;
    if (sl_h5_create(file, &h, err) < 0)
        return -1;
    int rc = sl_h5_attr_text(h, "/", "format", "shakelab export hdf5 1", err) < 0 ||
                     sl_h5_attr_text(h, "/", "software", "shakelab " SL_VERSION, err) < 0 ||
                     sl_h5_attr_text(h, "/", "store_identity", rs->ident, err) < 0 ||
                     sl_h5_attr_text(h, "/", "exported_at", rs->when, err) < 0 ||
                     sl_h5_group(h, "/runs", err) < 0
                 ? -1
                 : 0;
    for (size_t i = 0; rc == 0 && i < rs->n; i++) {
        rc = h5_run(st, h, &rs->rows[i], sum, err);
        sum->runs += rc == 0;
    }
    if (rc == 0)
        rc = h5_reductions(h, rs, err);
    struct sl_err ce;
    if (sl_h5_close(h, &ce) < 0 && rc == 0) {
        *err = ce;
        rc = -1;
    }
    sum->files += rc == 0;
    return rc;
}

int sl_lab_export_runs(struct sl_store *st, enum sl_export_format f, const char *dest,
                       struct sl_export_summary *sum, struct sl_err *err)
{
    *sum = (struct sl_export_summary){0};
    struct run_set rs = {0};
    if (sl_store_identity(st, rs.ident, err) < 0 || sl_lab_runs_list(st, &rs.rows, &rs.n, err) < 0)
        return -1;
    utc_now(rs.when, sizeof rs.when);
    struct stage sg;
    int rc = stage_begin(dest, f != SL_EXPORT_HDF5, &sg, err);
    if (rc == 0) {
        if (f == SL_EXPORT_CSV) {
            for (size_t i = 0; rc == 0 && i < rs.n; i++)
                rc = run_files(st, &rs.rows[i], sg.tmp, 0, sum, err);
            if (rc == 0)
                rc = export_index(&rs, sg.tmp, "shakelab export csv 1", NULL, sum, err);
        } else if (f == SL_EXPORT_DESIGNSAFE) {
            rc = designsafe(st, &rs, sg.tmp, sum, err);
        } else {
            rc = hdf5(st, &rs, sg.tmp, sum, err);
        }
        if (rc == 0)
            rc = stage_commit(&sg, err);
        else
            stage_abort(&sg);
    }
    sl_run_rows_free(rs.rows, rs.n);
    return rc;
}
