/* quicklook.c — a run's quick look page (see quicklook.h). */
#include "quicklook.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/err.h"
#include "report/page.h"
#include "report/text.h"

static void num(FILE *o, const char *what, double v, const char *fmt, const char *unit)
{
    fprintf(o, "<tr><th>%s</th><td>", what);
    if (isnan(v))
        fputs("&ndash;", o);
    else
        fprintf(o, fmt, v);
    fprintf(o, "</td><td>%s</td></tr>\n", unit);
}

/* each flag with what it means (report/text.h) */
static void flags(FILE *o, const char *list)
{
    fprintf(o, "<h2>Flags</h2>\n");
    if (!list || !*list) {
        fprintf(o, "<p class=\"noflags\">None: the reduction's checks found nothing.</p>\n");
        return;
    }
    fprintf(o, "<ul class=\"flags\">\n");
    for (const char *f = list; *f;) {
        size_t k = strcspn(f, ",");
        char one[160], says[512];
        snprintf(one, sizeof one, "%.*s", (int)(k < sizeof one ? k : sizeof one - 1), f);
        fputs("<li><code>", o);
        sl_page_esc(o, one);
        fputs("</code>: ", o);
        sl_page_esc(o, sl_flag_meaning(one, says, sizeof says));
        fputs(".</li>\n", o);
        f += k + (f[k] == ',');
    }
    fprintf(o, "</ul>\n");
}

static void channels(FILE *o, const struct sl_report_quicklook *q)
{
    fprintf(o, "<h2>Channels</h2>\n<p>As recorded, in each channel's unit; the noise is the "
               "rms about the mean, and the largest excursion from it, over the pre-event "
               "window the reduction took (");
    if (isnan(q->pre_event_s))
        fputs("none: not reduced", o);
    else
        fprintf(o, "%.2f s", q->pre_event_s);
    fprintf(o, ").</p>\n<table class=\"channels\"><tr><th>channel</th><th>role</th><th>unit</th>"
               "<th>min</th><th>max</th><th>noise rms</th><th>noise peak</th></tr>\n");
    for (size_t c = 0; c < q->nchan; c++) {
        const struct sl_report_ql_channel *ch = &q->ch[c];
        fputs("<tr><td>", o);
        sl_page_esc(o, ch->name);
        fputs("</td><td>", o);
        sl_page_esc(o, ch->role);
        fputs("</td><td>", o);
        sl_page_esc(o, ch->unit);
        fprintf(o, "</td><td>%.5g</td><td>%.5g</td>", ch->lo, ch->hi);
        if (isnan(ch->noise_rms))
            fputs("<td>&ndash;</td><td>&ndash;</td>", o);
        else
            fprintf(o, "<td>%.3g</td><td>%.3g</td>", ch->noise_rms, ch->noise_peak);
        fputs("</tr>\n", o);
    }
    fputs("</table>\n", o);
}

static int body(FILE *o, const void *ctx, const char *tmp, struct sl_err *err)
{
    const struct sl_report_quicklook *q = ctx;
    fprintf(o,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>shakelab quick look: run %lld</title><style>body{font-family:sans-serif;"
            "max-width:1000px;margin:1em auto;color:#111}table{border-collapse:collapse;"
            "font-size:12px;margin:0.5em 0}td,th{border:1px solid #bbb;padding:2px 5px;"
            "text-align:right}th{text-align:left}svg{max-width:100%%;height:auto}"
            ".flags li{margin:0.2em 0}</style></head><body>\n<h1>Run %lld: ",
            (long long)q->run_id, (long long)q->run_id);
    sl_page_esc(o, q->record_name && *q->record_name ? q->record_name : "no record named");
    fputs("</h1>\n<p>", o);
    sl_page_esc(o, q->status);
    fputs(", started ", o);
    sl_page_esc(o, q->started_at);
    fprintf(o, ", %zu frames at %g samples/s (%.1f s), surface ", q->frames, q->rate_hz,
            q->rate_hz > 0 ? (double)q->frames / q->rate_hz : 0.0);
    sl_page_esc(o, q->surface);
    if (q->label && *q->label) {
        fputs(", label ", o);
        sl_page_esc(o, q->label);
    }
    fputs(". File <code>", o);
    sl_page_esc(o, q->file_path);
    fputs("</code>.</p>\n", o);
    fprintf(o, "<h2>Reduction</h2>\n");
    if (!q->reduced)
        fprintf(o, "<p>Not reduced.</p>\n");
    fprintf(o, "<table class=\"reduction\"><tr><th></th><th>value</th><th>unit</th></tr>\n");
    num(o, "target HPGA", q->target_hpga_g, "%.3f", "g");
    num(o, "target k", q->target_k, "%.3f", "");
    num(o, "HPGA", q->hpga_g, "%.3f", "g");
    num(o, "VPGA", q->vpga_g, "%.3f", "g");
    num(o, "k", q->k, "%.3f", "");
    num(o, "peak sliding", q->peak_disp_in, "%.3f", "in");
    num(o, "at", q->peak_time_s, "%.2f", "s");
    num(o, "block acc. at the peak", q->acc_at_peak_g, "%.3f", "g");
    num(o, "residual", q->residual_in, "%.3f", "in");
    num(o, "time sliding", q->slide_time_s, "%.2f", "s");
    num(o, "mu_d identified", q->mu_d, "%.4f", "");
    num(o, "its scatter", q->mu_d_scatter, "%.4f", "");
    num(o, "model: peak sliding", q->model_peak_in, "%.3f", "in");
    num(o, "model: mu_d", q->model_mu_d, "%.4f", q->model_what ? q->model_what : "");
    fputs("</table>\n", o);
    flags(o, q->flags);
    channels(o, q);
    char path[4200], cap[512];
    snprintf(path, sizeof path, "%s/quicklook.svg", tmp);
    if (sl_plot_quicklook(path, &q->plot, err) < 0)
        return -1;
    snprintf(cap, sizeof cap,
             "Every channel as recorded on one time axis; beneath, the LVDT's relative "
             "displacement from its pre-event mean%s.",
             q->plot.model_in ? " and, dashed, the model driven by the table's own recorded "
                                "motion (the exact Coulomb solver)"
                              : "");
    if (sl_page_svg(o, path, cap, 0) < 0)
        return sl_err_set(err, "%s: no SVG drawn", path);
    fputs("</body></html>\n", o);
    return 0;
}

int sl_report_quicklook_write(const char *path, const struct sl_report_quicklook *q,
                              struct sl_err *err)
{
    return sl_page_write(path, body, q, err);
}
