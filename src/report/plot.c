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

/* 90 % Wilson score interval of z successes in n trials */
static void wilson90(int z, int n, double *lo, double *hi)
{
    if (n <= 0) {
        *lo = 0;
        *hi = 1;
        return;
    }
    double zc = 1.6448536269514722, p = (double)z / n, d = 1 + zc * zc / n;
    double c = (p + zc * zc / (2.0 * n)) / d;
    double h = zc * sqrt(p * (1 - p) / n + zc * zc / (4.0 * n * n)) / d;
    *lo = fmax(0, c - h);
    *hi = fmin(1, c + h);
}

/* A new PLplot stream writing SVG to path, white page, 800 x 560 */
static int open_svg(const char *path, int rows, struct sl_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return sl_err_set(err, "%s: cannot write the plot: %s", path, strerror(errno));
    fclose(f);
    PLINT strm;
    plmkstrm(&strm);
    plsdev("svg");
    plsfnam(path);
    plscolbg(255, 255, 255);
    plspage(0, 0, 800, rows > 1 ? 720 : 560, 0, 0);
    plssub(1, rows);
    plinit();
    plscol0(1, 0, 0, 0);       /* black axes and labels */
    plscol0(2, 200, 40, 30);   /* experiment: red */
    plscol0(3, 30, 80, 200);   /* model: blue */
    plscol0(4, 20, 140, 60);   /* green */
    plscol0(5, 120, 120, 120); /* grey */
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

/* a legend in a white, framed box at a corner inside the plot: each entry a
 * line (style > 0), a symbol (UTF-8, drawn with plstring as the points
 * are), or both */
struct legend_entry {
    const char *text;
    int color, line_style;
    const char *symbol;
};

static void legend(PLINT position, const struct legend_entry *e, int n)
{
    enum { MAX = 8 };
    PLINT opt[MAX], tcol[MAX], lcol[MAX], lsty[MAX], scol[MAX], snum[MAX];
    PLFLT lw[MAX], ssc[MAX];
    const char *text[MAX], *sym[MAX];
    n = n < MAX ? n : MAX;
    for (int i = 0; i < n; i++) {
        opt[i] = (e[i].line_style > 0 ? PL_LEGEND_LINE : 0) | (e[i].symbol ? PL_LEGEND_SYMBOL : 0);
        text[i] = e[i].text;
        tcol[i] = 1;
        lcol[i] = scol[i] = e[i].color;
        lsty[i] = e[i].line_style > 0 ? e[i].line_style : 1;
        lw[i] = 1.0;
        ssc[i] = symbol_scale;
        snum[i] = 1;
        sym[i] = e[i].symbol ? e[i].symbol : "";
    }
    PLFLT w, h;
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             position | (position & PL_POSITION_OUTSIDE ? 0 : PL_POSITION_INSIDE), 0.02, 0.0, 0.06,
             0, 1, 1, 0, 0, n, opt, 1.0, 0.75, 2.0, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol,
             lsty, lw, scol, ssc, snum, sym);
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

int sl_plot_fragility(const char *path, const char *title, const struct sl_plot_stripes *exp,
                      const struct sl_fragility *fe, const struct sl_plot_stripes *model,
                      const struct sl_fragility *fm, struct sl_err *err)
{
    if (open_svg(path, 1, err) < 0)
        return -1;
    double x1 = 0.8;
    for (size_t i = 0; model && i < model->m; i++)
        x1 = fmax(x1, model->x[i] + 0.05);
    /* the plot on the left, its legend beside it */
    pladv(0);
    plvpor(0.11, 0.57, 0.12, 0.90);
    plwind(0.0, x1, -0.02, 1.02);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    if (labels("horizontal peak ground acceleration, g", "probability of exceeding", title, err) <
        0) {
        plend1();
        return -1;
    }
    fit_curve(fm, 0.01, x1, 3, 1);
    fit_curve(fe, 0.01, x1, 2, 2);
    for (size_t i = 0; model && i < model->m; i++) {
        PLFLT px = model->x[i], py = model->n[i] ? (double)model->z[i] / model->n[i] : 0;
        plcol0(3);
        plschr(0.0, symbol_scale);
        plstring(1, &px, &py, open_circle); /* the model's fractions */
        plschr(0.0, 1.0);
    }
    for (size_t i = 0; exp && i < exp->m; i++) {
        double lo, hi;
        wilson90(exp->z[i], exp->n[i], &lo, &hi);
        PLFLT px = exp->x[i], py = exp->n[i] ? (double)exp->z[i] / exp->n[i] : 0, pl = lo, ph = hi;
        plcol0(2);
        plerry(1, &px, &pl, &ph);
        plschr(0.0, symbol_scale);
        plstring(1, &px, &py, filled_circle); /* the experiment's fractions */
        plschr(0.0, 1.0);
    }
    const struct legend_entry e[] = {
        {"experiment: runs, 90 % interval", 2, 0, filled_circle},
        {"experiment: lognormal fit", 2, 2, NULL},
        {"model: motions", 3, 0, open_circle},
        {"model: lognormal fit", 3, 1, NULL},
    };
    legend(PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, e, 4);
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
    if (open_svg(path, 3, err) < 0)
        return -1;
    plssub(1, 1);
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

int sl_plot_spectrum(const char *path, const char *title, const double *T, const double *mean,
                     const double *target, size_t n, struct sl_err *err)
{
    if (open_svg(path, 1, err) < 0)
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
    legend(PL_POSITION_RIGHT | PL_POSITION_TOP, e, 2);
    free(x);
    free(y);
    plend1();
    return 0;
}
