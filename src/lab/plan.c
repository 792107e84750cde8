/* plan.c — run plans made, imported, checked and exported (see plan.h). */
#include "plan.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "formats/csv.h"
#include "model/err.h"
#include "model/units.h"
#include "report/tables.h"
#include "report/text.h"
#include "store/motions.h"
#include "store/plans.h"
#include "store/store.h"

/* a record's motion, once: its id and the range of its samples over its peak */
struct known {
    char *ref;
    int64_t motion_id;
    double lo, hi; /* min and max of a / max|a| */
    char name[128];
};
struct cache {
    struct known *k;
    size_t n;
};

static void cache_free(struct cache *c)
{
    for (size_t i = 0; i < c->n; i++)
        free(c->k[i].ref);
    free(c->k);
}

/* the record's motion: 1, 0 with why in err (no such motion), -1 */
static int lookup(struct sl_store *st, struct cache *c, const char *ref, const struct known **out,
                  struct sl_err *err)
{
    for (size_t i = 0; i < c->n; i++)
        if (!strcmp(c->k[i].ref, ref))
            return *out = &c->k[i], 1;
    struct sl_motion m;
    int64_t id;
    int found = sl_store_motion_ref(st, ref, &id, &m, err);
    if (found <= 0)
        return found;
    double top = 0.0, lo = 0.0, hi = 0.0;
    for (size_t i = 0; i < m.n; i++) {
        top = fabs(m.acc_ms2[i]) > top ? fabs(m.acc_ms2[i]) : top;
        lo = m.acc_ms2[i] < lo ? m.acc_ms2[i] : lo;
        hi = m.acc_ms2[i] > hi ? m.acc_ms2[i] : hi;
    }
    struct known *nk = realloc(c->k, (c->n + 1) * sizeof *nk);
    int rc = nk ? 1 : sl_err_set(err, "out of memory");
    if (nk) {
        c->k = nk;
        struct known *k = &c->k[c->n];
        *k = (struct known){.ref = strdup(ref),
                            .motion_id = id,
                            .lo = top > 0 ? lo / top : 0,
                            .hi = top > 0 ? hi / top : 0};
        snprintf(k->name, sizeof k->name, "%s", m.name ? m.name : ref);
        if (!k->ref)
            rc = sl_err_set(err, "out of memory");
        else
            *out = &c->k[c->n++];
    }
    free(m.name);
    free(m.source);
    free(m.acc_ms2);
    return rc;
}

/* a number as the command line takes it: a decimal or p/q */
static int number(const char *s, double *v)
{
    char *end;
    double x = strtod(s, &end);
    if (end != s && *end == '/' && end[1]) {
        char *qend;
        double q = strtod(end + 1, &qend);
        x = *qend || q == 0 ? NAN : x / q;
        end = qend;
    }
    *v = x;
    return end != s && !*end && isfinite(x) ? 0 : -1;
}

/* One planned run checked: 0, or -1 with why (the caller adds where). */
static int check(const struct known *m, double hpga, double k, long rep, char *why, size_t len)
{
    if (!(hpga > 0))
        return snprintf(why, len, "the HPGA must be above 0 (got %g)", hpga), -1;
    if (!(k > -10 && k < 10))
        return snprintf(why, len, "k %g is outside (-10, 10)", k), -1;
    /* the normal force g + k a stays positive over the scaled motion */
    double worst = fmin(1.0 + k * hpga * m->lo, 1.0 + k * hpga * m->hi);
    if (!(worst > 0))
        return snprintf(why, len,
                        "k %g at HPGA %g g lifts the block off the floor: the vertical reaches "
                        "%.3g g against the record's %s (g + k a must stay above 0)",
                        k, hpga, worst - 1.0, m->name),
               -1;
    if (rep < 1)
        return snprintf(why, len, "rep must be a whole number from 1 (got %ld)", rep), -1;
    return 0;
}

/* the rows into the store, after none of them repeats another */
static int save(struct sl_store *st, const char *name, struct sl_plan *p, const size_t *line,
                const char *where, struct sl_lab_plan_made *made, struct sl_err *err)
{
    for (size_t i = 0; i < p->n; i++)
        for (size_t j = 0; j < i; j++) {
            const struct sl_plan_row *a = &p->row[i], *b = &p->row[j];
            if (!strcmp(a->record, b->record) && a->hpga_g == b->hpga_g && a->k == b->k &&
                a->rep == b->rep) {
                made->bad = 1;
                if (line)
                    return sl_err_set(err,
                                      "%s:%zu: the planned run repeats line %zu (%s, %g g, "
                                      "k %g, rep %ld)",
                                      where, line[i], line[j], a->record, a->hpga_g, a->k, a->rep);
                return sl_err_set(err, "%s: the planned run %s, %g g, k %g, rep %ld comes twice",
                                  where, a->record, a->hpga_g, a->k, a->rep);
            }
        }
    int64_t id;
    if (sl_store_plan_save(st, name, p, &id, err) < 0) {
        made->bad = strstr(err->msg, "exists already") != NULL;
        return -1;
    }
    made->runs = p->n;
    return 0;
}

static int add_row(struct sl_plan *p, size_t *cap, const char *record, int64_t motion_id,
                   double hpga, double k, long rep, struct sl_err *err)
{
    if (p->n == *cap) {
        *cap = *cap ? 2 * *cap : 64;
        struct sl_plan_row *nr = realloc(p->row, *cap * sizeof *nr);
        if (!nr)
            return sl_err_set(err, "out of memory");
        p->row = nr;
    }
    struct sl_plan_row *r = &p->row[p->n];
    *r = (struct sl_plan_row){
        .record = strdup(record), .motion_id = motion_id, .hpga_g = hpga, .k = k, .rep = rep};
    if (!r->record)
        return sl_err_set(err, "out of memory");
    p->n++;
    return 0;
}

/* each --records entry as its motions' records: SET/MOTION as it is, SET
 * as itself when it holds one motion, else as SET/MOTION for each */
static int expand(struct sl_store *st, const char *const *records, size_t nrec, char ***out,
                  size_t *n, struct sl_err *err)
{
    *out = NULL;
    *n = 0;
    for (size_t i = 0; i < nrec; i++) {
        int64_t set_id;
        int found = sl_store_set_find(st, records[i], &set_id, NULL, err);
        if (found < 0)
            return -1;
        struct sl_motion_list ml = {0};
        if (found && sl_store_motions_load(st, set_id, &ml, err) < 0)
            return -1;
        size_t add = found && ml.count > 1 ? ml.count : 1;
        char **nr = realloc(*out, (*n + add) * sizeof *nr);
        if (!nr) {
            sl_motion_list_free(&ml);
            return sl_err_set(err, "out of memory");
        }
        *out = nr;
        for (size_t m = 0; m < add; m++) {
            size_t len = strlen(records[i]) + (add > 1 ? strlen(ml.m[m].name) + 2 : 1);
            char *r = malloc(len);
            if (r)
                snprintf(r, len, "%s%s%s", records[i], add > 1 ? "/" : "",
                         add > 1 ? ml.m[m].name : "");
            (*out)[(*n)++] = r;
        }
        sl_motion_list_free(&ml);
    }
    for (size_t i = 0; i < *n; i++)
        if (!(*out)[i])
            return sl_err_set(err, "out of memory");
    return 0;
}

int sl_lab_plan_create(struct sl_store *st, const struct sl_lab_plan_new *q,
                       struct sl_lab_plan_made *made, struct sl_err *err)
{
    memset(made, 0, sizeof *made);
    char **rec = NULL;
    size_t nrec = 0, cap = 0;
    struct sl_plan p = {0};
    struct cache c = {0};
    int rc = expand(st, q->records, q->nrec, &rec, &nrec, err);
    /* the cells: given, or the cross product with reps for each record */
    size_t ncells = q->cells ? q->ncells : q->nh * q->nk;
    for (size_t cell = 0; rc == 0 && cell < ncells; cell++) {
        double h = q->cells ? q->cells[cell].hpga_g : q->hpga_g[cell / q->nk];
        double k = q->cells ? q->cells[cell].k : q->k[cell % q->nk];
        long runs = q->cells ? q->cells[cell].runs : q->reps * (long)nrec;
        for (long r = 0; rc == 0 && r < runs && nrec; r++) {
            const char *ref = rec[r % (long)nrec];
            const struct known *m;
            char why[400];
            struct sl_err e;
            int found = lookup(st, &c, ref, &m, &e);
            if (found <= 0) {
                made->bad = found == 0;
                rc = sl_err_set(err, "%s%s", found == 0 ? "--records: " : "", e.msg);
            } else if (check(m, h, k, r / (long)nrec + 1, why, sizeof why) < 0) {
                made->bad = 1;
                rc = sl_err_set(err, "%s, %g g, k %g: %s", ref, h, k, why);
            } else {
                rc = add_row(&p, &cap, ref, m->motion_id, h, k, r / (long)nrec + 1, err);
            }
        }
    }
    if (rc == 0 && p.n == 0) {
        made->bad = 1;
        rc = sl_err_set(err, "plan '%s' would hold no runs", q->name);
    }
    if (rc == 0)
        rc = save(st, q->name, &p, NULL, q->name, made, err);
    if (rc == 0) {
        made->cells = ncells;
        made->records = nrec;
    }
    for (size_t i = 0; i < nrec; i++)
        free(rec[i]);
    free(rec);
    cache_free(&c);
    sl_plan_free(&p);
    return rc;
}

int sl_lab_plan_import(struct sl_store *st, const char *name, const char *path,
                       struct sl_lab_plan_made *made, struct sl_err *err)
{
    memset(made, 0, sizeof *made);
    struct sl_csv csv;
    if (sl_csv_read(path, &csv, err) < 0) {
        made->bad = 1;
        return -1;
    }
    const char *need[] = {"record", "hpga_g", "k", "rep"};
    long col[4];
    int rc = 0;
    for (int i = 0; i < 4 && rc == 0; i++)
        if ((col[i] = sl_csv_column(&csv, need[i])) < 0)
            rc = sl_err_set(err, "%s:1: no column '%s' (the header names record, hpga_g, k, rep)",
                            path, need[i]);
    struct sl_plan p = {0};
    struct cache c = {0};
    size_t cap = 0, *line = NULL;
    /* the other columns: notes */
    for (size_t f = 0; rc == 0 && f < csv.row[0].n; f++) {
        int known = 0;
        for (int i = 0; i < 4; i++)
            known |= col[i] == (long)f;
        if (known)
            continue;
        char **nc = realloc(p.col, (p.ncols + 1) * sizeof *nc);
        if (!nc || !(nc[p.ncols] = strdup(csv.row[0].field[f]))) {
            p.col = nc ? nc : p.col;
            rc = sl_err_set(err, "out of memory");
            break;
        }
        p.col = nc;
        p.ncols++;
    }
    if (rc == 0 && !(line = calloc(csv.n ? csv.n : 1, sizeof *line)))
        rc = sl_err_set(err, "out of memory");
    made->bad = rc != 0;
    for (size_t r = 1; rc == 0 && r < csv.n; r++) {
        const struct sl_csv_row *row = &csv.row[r];
        if (row->n != csv.row[0].n) {
            made->bad = 1;
            rc = sl_err_set(err, "%s:%zu: %zu fields, the header has %zu", path, row->line, row->n,
                            csv.row[0].n);
            break;
        }
        double h, k, rep;
        const struct known *m;
        char why[400];
        const char *ref = row->field[col[0]];
        struct sl_err e;
        int found = lookup(st, &c, ref, &m, &e);
        if (found < 0) {
            rc = sl_err_set(err, "%s", e.msg);
            break;
        }
        made->bad = 1;
        if (found == 0)
            rc = sl_err_set(err, "%s:%zu: record '%s': %s", path, row->line, ref, e.msg);
        else if (number(row->field[col[1]], &h) < 0)
            rc = sl_err_set(err, "%s:%zu: hpga_g '%s' is not a number", path, row->line,
                            row->field[col[1]]);
        else if (number(row->field[col[2]], &k) < 0)
            rc = sl_err_set(err, "%s:%zu: k '%s' is not a number", path, row->line,
                            row->field[col[2]]);
        else if (number(row->field[col[3]], &rep) < 0 || rep != floor(rep) || fabs(rep) > 1e9)
            rc = sl_err_set(err, "%s:%zu: rep '%s' is not a whole number", path, row->line,
                            row->field[col[3]]);
        else if (check(m, h, k, (long)rep, why, sizeof why) < 0)
            rc = sl_err_set(err, "%s:%zu: %s", path, row->line, why);
        if (rc < 0)
            break;
        made->bad = 0;
        line[p.n] = row->line;
        if ((rc = add_row(&p, &cap, ref, m->motion_id, h, k, (long)rep, err)) < 0)
            break;
        struct sl_plan_row *pr = &p.row[p.n - 1];
        if (p.ncols && !(pr->notes = calloc(p.ncols, sizeof *pr->notes)))
            rc = sl_err_set(err, "out of memory");
        for (size_t f = 0, nc = 0; rc == 0 && f < row->n; f++) {
            int known = 0;
            for (int i = 0; i < 4; i++)
                known |= col[i] == (long)f;
            if (!known && !(pr->notes[nc++] = strdup(row->field[f])))
                rc = sl_err_set(err, "out of memory");
        }
    }
    if (rc == 0 && p.n == 0) {
        made->bad = 1;
        rc = sl_err_set(err, "%s: no planned runs below the header", path);
    }
    if (rc == 0)
        rc = save(st, name, &p, line, path, made, err);
    free(line);
    cache_free(&c);
    sl_plan_free(&p);
    sl_csv_free(&csv);
    return rc;
}

int sl_lab_plan_cells_read(const char *path, struct sl_lab_plan_cell **cells, size_t *n,
                           struct sl_err *err)
{
    *cells = NULL;
    *n = 0;
    struct sl_csv csv;
    if (sl_csv_read(path, &csv, err) < 0)
        return -1;
    const char *need[] = {"hpga_g", "k", "runs"};
    long col[3];
    int rc = 0;
    for (int i = 0; i < 3 && rc == 0; i++)
        if ((col[i] = sl_csv_column(&csv, need[i])) < 0)
            rc = sl_err_set(err, "%s:1: no column '%s' (the header names hpga_g, k, runs)", path,
                            need[i]);
    if (rc == 0 && csv.n > 1 && !(*cells = calloc(csv.n - 1, sizeof **cells)))
        rc = sl_err_set(err, "out of memory");
    for (size_t r = 1; rc == 0 && r < csv.n; r++) {
        const struct sl_csv_row *row = &csv.row[r];
        double v[3];
        for (int i = 0; i < 3 && rc == 0; i++)
            if ((size_t)col[i] >= row->n || number(row->field[col[i]], &v[i]) < 0)
                rc = sl_err_set(err, "%s:%zu: %s is not a number", path, row->line, need[i]);
        if (rc == 0 && (v[2] != floor(v[2]) || v[2] < 1 || v[2] > 1e6))
            rc = sl_err_set(err, "%s:%zu: runs must be a whole number from 1", path, row->line);
        if (rc == 0)
            (*cells)[(*n)++] = (struct sl_lab_plan_cell){v[0], v[1], (long)v[2]};
    }
    if (rc == 0 && *n == 0)
        rc = sl_err_set(err, "%s: no cells below the header", path);
    if (rc < 0) {
        free(*cells);
        *cells = NULL;
        *n = 0;
    }
    sl_csv_free(&csv);
    return rc;
}

int sl_lab_plan_export(struct sl_store *st, const char *name, FILE *out, struct sl_err *err)
{
    struct sl_plan p;
    int found = sl_store_plan_load(st, name, &p, err);
    if (found <= 0)
        return found;
    fputs("record,hpga_g,k,rep", out);
    for (size_t c = 0; c < p.ncols; c++) {
        putc(',', out);
        sl_csv_text(out, p.col[c]);
    }
    putc('\n', out);
    for (size_t i = 0; i < p.n; i++) {
        const struct sl_plan_row *r = &p.row[i];
        char kb[32];
        double back;
        /* k as the report writes it (1/3), where that reads back exactly */
        const char *kl = sl_report_k_label(r->k, kb, sizeof kb);
        char kn[40];
        if (number(kl, &back) < 0 || back != r->k) {
            snprintf(kn, sizeof kn, "%.17g", r->k);
            kl = kn;
        }
        char hb[40];
        snprintf(hb, sizeof hb, "%.15g", r->hpga_g); /* the shortest that reads back */
        if (strtod(hb, NULL) != r->hpga_g)
            snprintf(hb, sizeof hb, "%.17g", r->hpga_g);
        sl_csv_text(out, r->record);
        fprintf(out, ",%s,%s,%ld", hb, kl, r->rep);
        for (size_t c = 0; c < p.ncols; c++) {
            putc(',', out);
            sl_csv_text(out, r->notes ? r->notes[c] : "");
        }
        putc('\n', out);
    }
    sl_plan_free(&p);
    return 1;
}

void sl_lab_plan_status_free(struct sl_lab_plan_status *s)
{
    for (size_t i = 0; s->cell && i < s->ncells; i++)
        free(s->cell[i].record);
    free(s->cell);
    sl_plan_states_free(s->run, s->nruns);
    memset(s, 0, sizeof *s);
}

int sl_lab_plan_status(struct sl_store *st, const char *name, struct sl_lab_plan_status *out,
                       struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    int found = sl_store_plan_status(st, name, &out->run, &out->nruns, err);
    if (found <= 0)
        return found;
    if (out->nruns && !(out->cell = calloc(out->nruns, sizeof *out->cell)))
        return sl_lab_plan_status_free(out), sl_err_set(err, "out of memory");
    for (size_t i = 0; i < out->nruns; i++) {
        const struct sl_plan_run_state *r = &out->run[i];
        size_t c = 0;
        while (c < out->ncells && !(out->cell[c].hpga_g == r->hpga_g && out->cell[c].k == r->k &&
                                    !strcmp(out->cell[c].record, r->record)))
            c++;
        struct sl_lab_plan_cell_status *cs = &out->cell[c];
        if (c == out->ncells) {
            *cs = (struct sl_lab_plan_cell_status){.record = strdup(r->record),
                                                   .hpga_g = r->hpga_g,
                                                   .k = r->k,
                                                   .hpga_achieved_g = 0.0,
                                                   .k_achieved = 0.0};
            out->ncells++;
            if (!cs->record)
                return sl_lab_plan_status_free(out), sl_err_set(err, "out of memory");
        }
        cs->planned++;
        cs->recorded += r->attempts > 0;
        cs->flagged += *r->last_flags != 0;
        if (r->accepted_run_id) {
            cs->accepted++;
            cs->hpga_achieved_g += r->hpga_achieved_g;
            cs->k_achieved += r->k_achieved;
        } else if (r->attempts > 0) {
            cs->to_repeat++;
        }
    }
    for (size_t c = 0; c < out->ncells; c++) {
        struct sl_lab_plan_cell_status *cs = &out->cell[c];
        cs->hpga_achieved_g = cs->accepted ? cs->hpga_achieved_g / cs->accepted : NAN;
        cs->k_achieved = cs->accepted ? cs->k_achieved / cs->accepted : NAN;
    }
    return 1;
}
