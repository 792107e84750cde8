/* plot.c — the report's figures through PLplot (see plot.h). */
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "model/fragility.h"

/* PLplot loads its devices as modules at run time: without the svg one it
 * would ask on the terminal for another, so its absence is an error here */
static int have_svg(void)
{
    enum { MAX = 128 };
    const char *menu_a[MAX], *dev_a[MAX], **menu = menu_a, **dev = dev_a;
    int n = MAX;
    plgDevs(&menu, &dev, &n);
    for (int i = 0; i < n && i < MAX; i++)
        if (dev[i] && !strcmp(dev[i], "svg"))
            return 1;
    return 0;
}

/* A new PLplot stream writing SVG to path, white page, w x h */
static int open_svg(const char *path, int w, int h, struct sl_err *err)
{
    if (!have_svg())
        return sl_err_set(err, "PLplot has no svg device (its drivers folder, or the one "
                               "PLPLOT_DRV_DIR names, lacks svg.so): no figure drawn");
    FILE *f = fopen(path, "w");
    if (!f)
        return sl_err_set(err, "%s: cannot write the plot: %s", path, strerror(errno));
    fclose(f);
    PLINT strm;
    plmkstrm(&strm);
    plsdev("svg");
    plsfnam(path);
    plscolbg(255, 255, 255);
    plspage(0, 0, w, h, 0, 0);
    plssub(1, 1);
    plinit();
    plscol0(1, 0, 0, 0);       /* black axes and labels */
    plscol0(2, 200, 40, 30);   /* experiment: red */
    plscol0(3, 30, 80, 200);   /* model: blue */
    plscol0(4, 20, 140, 60);   /* green */
    plscol0(5, 120, 120, 120); /* grey */
    plscol0(6, 200, 214, 240); /* the model's band: pale blue */
    plcol0(1);
    return 0;
}

/* a title as PLplot draws it literally: '#' starts PLplot's text escapes
 * ("#u" is a superscript), so each is doubled (malloc'd; NULL out of memory) */
static char *literal(const char *s)
{
    size_t n = 0;
    for (const char *c = s; *c; c++)
        n += *c == '#' ? 2 : 1;
    char *o = malloc(n + 1), *p = o;
    if (!o)
        return NULL;
    for (; *s; s++) {
        if (*s == '#')
            *p++ = '#';
        *p++ = *s;
    }
    *p = 0;
    return o;
}

/* pllab with a title from the user */
static int labels(const char *x, const char *y, const char *title, struct sl_err *err)
{
    char *t = literal(title);
    if (!t)
        return sl_err_set(err, "out of memory");
    pllab(x, y, t);
    free(t);
    return 0;
}

static const char *const open_circle = "\u25CB", *const filled_circle = "\u25CF";
static const double symbol_scale = 0.6; /* of the text height, in the plot and its legend */

/* a legend in a white, framed box at a corner inside the plot, in ncol
 * columns: each entry a line (style > 0), a filled box (style < 0), a
 * symbol (UTF-8, drawn with plstring as the points are), or a line and a
 * symbol */
struct legend_entry {
    const char *text;
    int color, line_style;
    const char *symbol;
};

static void legend(PLINT position, const struct legend_entry *e, int n, int ncol)
{
    enum { MAX = 8 };
    PLINT opt[MAX], tcol[MAX], lcol[MAX], lsty[MAX], scol[MAX], snum[MAX], bcol[MAX], bpat[MAX];
    PLFLT lw[MAX], ssc[MAX], bsc[MAX], blw[MAX];
    const char *text[MAX], *sym[MAX];
    n = n < MAX ? n : MAX;
    for (int i = 0; i < n; i++) {
        opt[i] = (e[i].line_style > 0 ? PL_LEGEND_LINE : 0) |
                 (e[i].line_style < 0 ? PL_LEGEND_COLOR_BOX : 0) |
                 (e[i].symbol ? PL_LEGEND_SYMBOL : 0);
        text[i] = e[i].text;
        tcol[i] = 1;
        lcol[i] = scol[i] = bcol[i] = e[i].color;
        lsty[i] = e[i].line_style > 0 ? e[i].line_style : 1;
        lw[i] = blw[i] = 1.0;
        bpat[i] = 0;
        bsc[i] = 0.8;
        ssc[i] = symbol_scale;
        snum[i] = 1;
        sym[i] = e[i].symbol ? e[i].symbol : "";
    }
    PLFLT w, h;
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             position | (position & PL_POSITION_OUTSIDE ? 0 : PL_POSITION_INSIDE), 0.02, 0.0, 0.05,
             0, 1, 1, (n + ncol - 1) / ncol, ncol, n, opt, 1.0, 0.75, 2.0, 0.0, tcol, text, bcol,
             bpat, bsc, blw, lcol, lsty, lw, scol, ssc, snum, sym);
}

/* a legend as one framed row across the current viewport, each entry's
 * sample (a line, a box, a symbol) left of its text: pllegend sizes its
 * columns by PLplot's own font metrics, which on the SVG device are about
 * twice the width Chromium draws, so a row of five spills off the page */
static void legend_row(const struct legend_entry *e, int n)
{
    plwind(0.0, n, 0.0, 1.0);
    plcol0(1);
    plbox("bc", 0.0, 0, "bc", 0.0, 0);
    for (int i = 0; i < n; i++) {
        PLFLT x[4] = {i + 0.04, i + 0.16, i + 0.16, i + 0.04}, y[4] = {0.5, 0.5, 0.75, 0.75};
        PLFLT mx = i + 0.1, my = 0.5;
        plcol0(e[i].color);
        if (e[i].line_style > 0) {
            pllsty(e[i].line_style);
            plline(2, x, y);
            pllsty(1);
        } else if (e[i].line_style < 0) {
            y[0] = y[1] = 0.25;
            plfill(4, x, y);
        }
        if (e[i].symbol) {
            plschr(0.0, symbol_scale);
            plstring(1, &mx, &my, e[i].symbol);
            plschr(0.0, 0.7);
        }
        plcol0(1);
        plptex(i + 0.19, 0.5, 1.0, 0.0, 0.0, e[i].text);
    }
}

static double lognormal_cdf(double x, double theta, double beta)
{
    return 0.5 * erfc(-log(x / theta) / (beta * sqrt(2.0)));
}

static void fit_curve(const struct sl_fragility *f, double x0, double x1, int color, int style)
{
    if (!f || f->status != SL_FIT_OK)
        return;
    enum { N = 200 };
    PLFLT x[N], y[N];
    for (int i = 0; i < N; i++) {
        x[i] = x0 + (x1 - x0) * i / (N - 1.0);
        y[i] = lognormal_cdf(x[i], f->theta, f->beta);
    }
    plcol0(color);
    pllsty(style);
    plline(N, x, y);
    pllsty(1);
}

/* the model fit's band, shaded, as one polygon: lo left to right, hi back */
static void band(const struct sl_plot_fragility_panel *p)
{
    size_t k = 0;
    PLFLT *x = malloc(2 * (p->nband ? p->nband : 1) * sizeof *x),
          *y = malloc(2 * (p->nband ? p->nband : 1) * sizeof *y);
    for (size_t i = 0; x && y && i < p->nband; i++)
        if (isfinite(p->band_lo[i]) && isfinite(p->band_hi[i])) {
            x[k] = p->band_x[i];
            y[k++] = p->band_lo[i];
        }
    for (size_t i = p->nband, m = k; x && y && m && i-- > 0;)
        if (isfinite(p->band_lo[i]) && isfinite(p->band_hi[i])) {
            x[k] = p->band_x[i];
            y[k++] = p->band_hi[i];
        }
    if (k >= 4) {
        plcol0(6);
        plfill((PLINT)k, x, y);
    }
    free(x);
    free(y);
}

static void fragility_panel(const struct sl_plot_fragility_panel *p, double x0, double x1)
{
    band(p);
    fit_curve(p->fit_model, fmax(x0, 0.01), x1, 3, 1);
    fit_curve(p->fit_exp, fmax(x0, 0.01), x1, 2, 2);
    const struct sl_plot_stripes *model = p->model, *exp = p->exp;
    plschr(0.0, symbol_scale);
    for (size_t i = 0; model && i < model->m; i++) {
        PLFLT px = model->x[i], py = model->n[i] ? (double)model->z[i] / model->n[i] : 0;
        plcol0(3);
        plstring(1, &px, &py, open_circle); /* the model's fractions */
    }
    for (size_t i = 0; exp && i < exp->m; i++) {
        double lo, hi;
        sl_wilson90(exp->z[i], exp->n[i], &lo, &hi);
        PLFLT px = exp->x[i], py = exp->n[i] ? (double)exp->z[i] / exp->n[i] : 0, pl = lo, ph = hi;
        plcol0(2);
        plerry(1, &px, &pl, &ph);
        plstring(1, &px, &py, filled_circle); /* the experiment's fractions */
    }
    plschr(0.0, 1.0);
}

int sl_plot_fragility(const char *path, const char *title,
                      const struct sl_plot_fragility_panel *panels, size_t n, struct sl_err *err)
{
    if (!n)
        return sl_err_set(err, "a fragility figure needs a panel");
    char *t = literal(title);
    if (!t)
        return sl_err_set(err, "out of memory");
    if (open_svg(path, 1200, 430, err) < 0) {
        free(t);
        return -1;
    }
    /* one x range for all: from a little below the first level, so that no
     * tick label stands on a panel's edge beside its neighbour's */
    double x0 = 0.15, x1 = 0.8;
    for (size_t j = 0; j < n; j++) {
        const struct sl_plot_stripes *st[2] = {panels[j].exp, panels[j].model};
        for (int s = 0; s < 2; s++)
            for (size_t i = 0; st[s] && i < st[s]->m; i++) {
                x0 = fmin(x0, floor(10 * st[s]->x[i] - 0.5) / 10);
                x1 = fmax(x1, st[s]->x[i] + 0.05);
            }
    }
    x0 = fmax(x0, 0.0);
    /* the panels side by side, one gap between each, on one y range */
    const double left = 0.06, right = 0.99, gap = 0.02;
    const double w = (right - left - gap * (double)(n - 1)) / (double)n;
    pladv(0);
    for (size_t j = 0; j < n; j++) {
        double a = left + (double)j * (w + gap);
        plschr(0.0, 0.9);
        plcol0(1);
        plvpor(a, a + w, 0.30, 0.82);
        plwind(x0, x1, -0.02, 1.02);
        plbox("bcnst", 0.2, 2, j == 0 ? "bcnstv" : "bcst", 0.2, 2);
        char *lab = literal(panels[j].label ? panels[j].label : "");
        if (lab)
            plmtex("t", 0.8, 0.5, 0.5, lab);
        free(lab);
        if (j == 0)
            plmtex("l", 3.6, 0.5, 0.5, "probability of exceeding");
        fragility_panel(&panels[j], x0, x1);
    }
    /* the figure's title and x label across all panels, its legend beneath */
    plcol0(1);
    plvpor(left, right, 0.30, 0.82);
    plwind(0.0, 1.0, 0.0, 1.0);
    plmtex("t", 3.4, 0.5, 0.5, t);
    plmtex("b", 2.8, 0.5, 0.5, "horizontal peak ground acceleration, g");
    free(t);
    plvpor(left, right, 0.03, 0.11);
    plschr(0.0, 0.7);
    plwind(0.0, 1.0, 0.0, 1.0);
    const struct legend_entry e[] = {
        {"runs, 90 % interval", 2, 0, filled_circle}, {"runs: lognormal fit", 2, 2, NULL},
        {"model: motions", 3, 0, open_circle},        {"model: lognormal fit", 3, 1, NULL},
        {"model fit, 90 % band", 6, -1, NULL},
    };
    legend_row(e, 5);
    plend1();
    return 0;
}

static void minmax(const double *v, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i])) {
            *lo = fmin(*lo, v[i]);
            *hi = fmax(*hi, v[i]);
        }
    if (!(*hi > *lo)) {
        *lo -= 1;
        *hi += 1;
    }
    double pad = 0.05 * (*hi - *lo);
    *lo -= pad;
    *hi += pad;
}

/* the largest 1, 2 or 5 x 10^k step that puts at least three ticks in
 * [lo, hi] */
static double tick_step(double lo, double hi)
{
    double step = pow(10.0, ceil(log10(hi - lo)));
    static const double f[] = {0.5, 0.4, 0.5}; /* 1 -> 0.5 -> 0.2 -> 0.1 ... */
    for (int i = 0; i < 60; i++) {
        if (floor(hi / step) - ceil(lo / step) + 1 >= 3)
            return step;
        step *= f[i % 3];
    }
    return step;
}

int sl_plot_history(const char *path, const struct sl_plot_history *h, struct sl_err *err)
{
    size_t n = h->n;
    if (n < 2)
        return sl_err_set(err, "a history needs 2 samples");
    if (open_svg(path, 800, 720, err) < 0)
        return -1;
    pladv(0);
    PLFLT *pt = malloc(n * sizeof *pt), *py = malloc(n * sizeof *py);
    char *title = literal(h->title);
    if (!pt || !py || !title) {
        free(pt);
        free(py);
        free(title);
        plend1();
        return sl_err_set(err, "out of memory");
    }
    const double *ys[3] = {h->table_g, h->block_g, h->disp_in};
    static const char *const lab[3] = {"table acc., g", "block acc., g",
                                       "relative displacement, in"};
    /* the panels' bottoms and tops, on one left edge and one time axis */
    static const double y0[3] = {0.705, 0.41, 0.115}, y1[3] = {0.92, 0.625, 0.33};
    plschr(0, 0.75);
    for (size_t i = 0; i < n; i++)
        pt[i] = h->t[i];
    for (int p = 0; p < 3; p++) {
        double lo, hi;
        minmax(ys[p], n, &lo, &hi);
        if (p == 1 && isfinite(h->mu_d)) { /* room for the friction level */
            lo = fmin(lo, -1.1 * h->mu_d);
            hi = fmax(hi, 1.1 * h->mu_d);
        }
        plcol0(1);
        plvpor(0.12, 0.96, y0[p], y1[p]);
        plwind(h->t[0], h->t[n - 1], lo, hi);
        plbox(p == 2 ? "bcnst" : "bcst", 0.0, 0, "bcnstv", tick_step(lo, hi), 0);
        plmtex("l", 4.5, 0.5, 0.5, lab[p]);
        if (p == 0)
            plmtex("t", 2.0, 0.5, 0.5, title);
        if (p == 2)
            plmtex("b", 3.2, 0.5, 0.5, "time, s");
        for (size_t i = 0; i < n; i++)
            py[i] = isfinite(ys[p][i]) ? ys[p][i] : 0;
        plcol0(p == 0 ? 5 : (p == 1 ? 2 : 3));
        plline((PLINT)n, pt, py);
        if (p == 1 && isfinite(h->mu_d)) {
            PLFLT lx[2] = {h->t[0], h->t[n - 1]}, ly[2];
            plcol0(1);
            pllsty(2);
            for (int s = -1; s <= 1; s += 2) {
                ly[0] = ly[1] = s * h->mu_d;
                plline(2, lx, ly);
            }
            pllsty(1);
            char txt[96];
            snprintf(txt, sizeof txt, "dashed: friction +/- mu_d g, mu_d %.3f (%s)", h->mu_d,
                     h->mu_d_what ? h->mu_d_what : "");
            plmtex("t", 0.6, 1.0, 1.0, txt);
        }
        if (p == 2) {
            size_t at = 0;
            for (size_t i = 1; i < n; i++)
                if (fabs(py[i]) > fabs(py[at]))
                    at = i;
            PLFLT px = pt[at], pk = py[at];
            plcol0(1);
            plpoin(1, &px, &pk, 9);
            char txt[96];
            snprintf(txt, sizeof txt, "peak %.2f in at %.1f s", fabs(pk), px);
            plmtex("t", 0.6, 1.0, 1.0, txt);
        }
    }
    free(pt);
    free(py);
    free(title);
    plend1();
    return 0;
}

/* y[0..n) at t as at most 2 w points: each of w columns' minimum and
 * maximum in their order in time (all n where n <= 2 w); the count */
static size_t envelope(const double *t, const double *y, size_t n, size_t w, PLFLT *px, PLFLT *py)
{
    size_t k = 0;
    if (n <= 2 * w) {
        for (size_t i = 0; i < n; i++) {
            px[k] = t[i];
            py[k++] = isfinite(y[i]) ? y[i] : 0;
        }
        return k;
    }
    for (size_t c = 0; c < w; c++) {
        size_t a = n * c / w, b = n * (c + 1) / w, lo = a, hi = a;
        for (size_t i = a; i < b; i++) {
            double v = isfinite(y[i]) ? y[i] : 0;
            if (v < (isfinite(y[lo]) ? y[lo] : 0))
                lo = i;
            if (v > (isfinite(y[hi]) ? y[hi] : 0))
                hi = i;
        }
        size_t f = lo < hi ? lo : hi, s = lo < hi ? hi : lo;
        px[k] = t[f];
        py[k++] = isfinite(y[f]) ? y[f] : 0;
        if (s != f) {
            px[k] = t[s];
            py[k++] = isfinite(y[s]) ? y[s] : 0;
        }
    }
    return k;
}

enum { QUICKLOOK_COLUMNS = 900 };

static double peak_abs(const double *y, size_t n)
{
    double p = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(y[i]))
            p = fmax(p, fabs(y[i]));
    return p;
}

int sl_plot_quicklook(const char *path, const struct sl_plot_quicklook *q, struct sl_err *err)
{
    size_t n = q->n, np = q->nchan + (q->disp_in ? 1 : 0);
    if (n < 2 || !np)
        return sl_err_set(err, "a quick look needs 2 samples and a channel");
    /* a row per channel; the displacement's twice as tall, set apart for its legend */
    const double row = 92, top = 60, bottom = 50, gap = 8, dgap = 30;
    const double hpx = top + bottom + row * (double)q->nchan + (q->disp_in ? 2 * row + dgap : 0);
    char *title = literal(q->title);
    PLFLT *px = malloc(2 * QUICKLOOK_COLUMNS * sizeof *px),
          *py = malloc(2 * QUICKLOOK_COLUMNS * sizeof *py);
    if (!title || !px || !py) {
        free(title);
        free(px);
        free(py);
        return sl_err_set(err, "out of memory");
    }
    if (open_svg(path, 1000, (int)hpx, err) < 0) {
        free(title);
        free(px);
        free(py);
        return -1;
    }
    pladv(0);
    plschr(0, 0.7);
    for (size_t p = 0; p < np; p++) {
        int disp = p == q->nchan;
        const double *ys[2] = {disp ? q->disp_in : q->ch[p].y, disp ? q->model_in : NULL};
        double lo = INFINITY, hi = -INFINITY;
        for (int s = 0; s < 2; s++) {
            if (!ys[s])
                continue;
            double a, b;
            minmax(ys[s], n, &a, &b);
            lo = fmin(lo, a);
            hi = fmax(hi, b);
        }
        double a = top + row * (double)p + (disp ? dgap : gap), b = top + row * (double)(p + 1);
        if (disp)
            b += row + dgap;
        double y1 = 1 - a / hpx, y0 = 1 - b / hpx;
        plcol0(1);
        plvpor(0.13, 0.97, y0, y1);
        plwind(q->t[0], q->t[n - 1], lo, hi);
        plbox(p + 1 == np ? "bcnst" : "bcst", 0.0, 0, "bcnstv", tick_step(lo, hi), 0);
        char *lab = literal(disp ? "relative displacement, in" : q->ch[p].label);
        if (lab)
            plmtex("l", 5.0, 0.5, 0.5, lab);
        free(lab);
        if (p == 0)
            plmtex("t", 2.0, 0.5, 0.5, title);
        if (p + 1 == np)
            plmtex("b", 3.2, 0.5, 0.5, "time, s");
        for (int s = 0; s < 2; s++) {
            if (!ys[s])
                continue;
            size_t k = envelope(q->t, ys[s], n, QUICKLOOK_COLUMNS, px, py);
            plcol0(disp ? (s ? 3 : 2) : 5);
            pllsty(s ? 2 : 1);
            plline((PLINT)k, px, py);
            pllsty(1);
        }
        if (disp) {
            char txt[256];
            int w = snprintf(txt, sizeof txt, "red: LVDT, peak %.2f in", peak_abs(q->disp_in, n));
            if (q->model_in && w > 0 && (size_t)w < sizeof txt)
                snprintf(txt + w, sizeof txt - (size_t)w, "; blue, dashed: %.120s, peak %.2f in",
                         q->model_label ? q->model_label : "model", peak_abs(q->model_in, n));
            plcol0(1);
            plmtex("t", 0.6, 1.0, 1.0, txt);
        }
    }
    free(title);
    free(px);
    free(py);
    plend1();
    return 0;
}

int sl_plot_spectrum(const char *path, const char *title, const double *T, const double *mean,
                     const double *target, size_t n, struct sl_err *err)
{
    if (open_svg(path, 800, 560, err) < 0)
        return -1;
    double hi = 0;
    for (size_t i = 0; i < n; i++)
        hi = fmax(hi, fmax(mean[i], target[i]));
    plenv(0.0, T[n - 1] * 1.02, 0.0, hi * 1.1, 0, 0);
    if (labels("period, s", "pseudo-acceleration, g (5 % damping)", title, err) < 0) {
        plend1();
        return -1;
    }
    PLFLT *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    if (!x || !y) {
        free(x);
        free(y);
        plend1();
        return sl_err_set(err, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        x[i] = T[i];
        y[i] = target[i];
    }
    plcol0(1);
    pllsty(2);
    plline((PLINT)n, x, y);
    pllsty(1);
    for (size_t i = 0; i < n; i++)
        y[i] = mean[i];
    plcol0(3);
    plline((PLINT)n, x, y);
    const struct legend_entry e[] = {{"mean of the motions", 3, 1, NULL},
                                     {"NEHRP 1997 design spectrum", 1, 2, NULL}};
    legend(PL_POSITION_RIGHT | PL_POSITION_TOP, e, 2, 1);
    free(x);
    free(y);
    plend1();
    return 0;
}
