/* replay.c — a recorded file as a run's source (see replay.h). */
#include "replay.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "formats/chanfile.h"
#include "formats/hash.h"
#include "formats/runmeta.h"

/* the first way map b differs from map a, in words (into why); 0 none */
static int differ(const struct sl_chanmap *a, const struct sl_chanmap *b, char *why, size_t len)
{
    if (a->n != b->n) {
        snprintf(why, len, "it has %zu channels, the file %zu", b->n, a->n);
        return 1;
    }
    for (size_t c = 0; c < a->n; c++) {
        const struct sl_channel *x = &a->ch[c], *y = &b->ch[c];
        if (strcmp(x->name, y->name))
            snprintf(why, len, "file channel %zu is '%s' in it, '%s' in the file", c, y->name,
                     x->name);
        else if (x->input != y->input)
            snprintf(why, len, "channel '%s' is input %d, in the file %d", x->name, y->input,
                     x->input);
        else if (x->role != y->role)
            snprintf(why, len, "channel '%s' is %s, in the file %s", x->name, sl_role_name(y->role),
                     sl_role_name(x->role));
        else if (x->unit != y->unit)
            snprintf(why, len, "channel '%s' is in %s, in the file in %s", x->name,
                     sl_unit_name(y->unit), sl_unit_name(x->unit));
        else if (x->npoly != y->npoly ||
                 (!x->npoly && (x->scale != y->scale || x->offset != y->offset)) ||
                 memcmp(x->poly, y->poly, (size_t)x->npoly * sizeof x->poly[0]))
            snprintf(why, len, "channel '%s' converts its counts otherwise than the file's",
                     x->name);
        else if (x->full_scale != y->full_scale || x->range != y->range || x->aref != y->aref)
            snprintf(why, len, "channel '%s' has another full scale, range or reference", x->name);
        else
            continue;
        return 1;
    }
    return 0;
}

static double number(const char *ini, const char *key, double dflt)
{
    char v[64];
    return sl_runmeta_get(ini, key, v, sizeof v) == 0 ? strtod(v, NULL) : dflt;
}

int sl_lab_replay_source(const char *path, const struct sl_chanmap *given,
                         struct sl_lab_source *src, struct sl_err *err)
{
    memset(src, 0, sizeof *src);
    src->target_hpga_g = src->target_k = NAN;
    src->rep = -1;
    struct sl_chanfile_info info;
    struct sl_chanfile *f = sl_chanfile_open(path, &info, err);
    if (!f)
        return -1;
    sl_chanfile_close(f, NULL);
    int rc = 0;
    if (!info.map_ini || !info.run_ini) { /* not shakelab's: the map given */
        if (!given)
            rc = sl_err_set(err, "%s carries no channel map: give one with --channels", path);
        else
            src->map = *given;
        goto out;
    }
    if (sl_chanmap_parse(info.map_ini, path, &src->map, err) < 0) {
        rc = -1;
        goto out;
    }
    if (given) {
        /* the map as recorded: the stored one with the driver's inputs */
        struct sl_chanmap recorded = src->map;
        for (size_t c = 0; c < recorded.n; c++) {
            char key[48], v[32];
            snprintf(key, sizeof key, "driver_input%zu", c);
            if (sl_runmeta_get(info.run_ini, key, v, sizeof v) == 0)
                recorded.ch[c].input = atoi(v);
        }
        recorded.rate_hz = given->rate_hz;
        struct sl_chanmap stored = src->map;
        stored.rate_hz = given->rate_hz;
        char why[256];
        if (differ(&recorded, given, why, sizeof why) && differ(&stored, given, why, sizeof why)) {
            differ(&recorded, given, why, sizeof why);
            rc = sl_err_set(err,
                            "the map given disagrees with the one %s was recorded with: %s (give "
                            "no --channels to replay it through its own)",
                            path, why);
            goto out;
        }
    }
    src->shakelab = 1;
    char *name = sl_runmeta_text(info.run_ini, "record_name");
    src->record_name = name && *name ? name : NULL;
    if (!src->record_name)
        free(name);
    src->target_hpga_g = number(info.run_ini, "target_hpga_g", NAN);
    src->target_k = number(info.run_ini, "target_k", NAN);
    src->rep = (long)number(info.run_ini, "rep", -1);
    src->run_id = (int64_t)number(info.run_ini, "run_id", 0);
    src->store = sl_runmeta_text(info.run_ini, "store");
    rc = sl_sha256_file(path, src->sha256, err);
out:
    sl_chanfile_info_free(&info);
    if (rc < 0)
        sl_lab_source_free(src);
    return rc;
}

void sl_lab_source_free(struct sl_lab_source *src)
{
    free(src->record_name);
    free(src->store);
    src->record_name = src->store = NULL;
}
