/* test_lab.c — the lab's compositions against their parts.
 *
 * A generated motion set, stored and read back, holds motion i exactly as
 * the generator makes motion i alone (sl_simqke_motion with its own index):
 * the set is the motions side by side, none shifted into the next. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "lab/motions.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "store/motions.h"
#include "store/store.h"

static void generated_set(const char *dir)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/lab.db", dir);
    unlink(path);
    struct sl_err e;
    struct sl_store *st = sl_store_open(path, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    if (!st)
        return;
    struct sl_nehrp target;
    struct sl_simqke_opts so;
    sl_simqke_defaults(&so);
    so.duration_s = 2.0; /* short motions: the check is of the layout, not SIMQKE */
    CHECK(sl_nehrp_init(&target, 'D', 1.5, 0.6, &e) == 0);
    enum { COUNT = 3 };
    const uint64_t seed = 41;
    int64_t id = -1;
    CHECK(sl_lab_generate(st, "g", seed, COUNT, &so, &target, 2, &id, &e) == 0);
    struct sl_motion_list ml = {0};
    CHECK(sl_store_motions_load(st, id, &ml, &e) == 0);
    CHECK(ml.count == COUNT);
    struct sl_simqke_plan *plan = sl_simqke_plan_new(&so, sl_nehrp_target_ms2, &target, &e);
    struct sl_simqke_work *w = plan ? sl_simqke_work_new(plan) : NULL;
    CHECK(w != NULL);
    size_t n = plan ? sl_simqke_nsamples(plan) : 0;
    double *one = malloc((n ? n : 1) * sizeof *one);
    for (size_t i = 0; w && one && i < ml.count; i++) {
        CHECK(ml.m[i].idx == (int)i && ml.m[i].n == n);
        CHECK(sl_simqke_motion(plan, w, seed, i, one, &e) == 0);
        /* bit for bit: the store keeps doubles as they are */
        CHECK(ml.m[i].n == n && memcmp(ml.m[i].acc_ms2, one, n * sizeof *one) == 0);
    }
    free(one);
    sl_simqke_work_free(w);
    sl_simqke_plan_free(plan);
    sl_motion_list_free(&ml);
    sl_store_close(st);
    unlink(path);
}

int main(void)
{
    char dir[] = "/tmp/test_lab.XXXXXX";
    if (!mkdtemp(dir))
        return 1;
    generated_set(dir);
    rmdir(dir);
    return check_done("lab");
}
