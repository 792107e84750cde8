/* motions.h — motion sets into the store: SIMQKE motions generated against
 * a NEHRP 1997 target, or record files imported, all of a set or none. */
#ifndef SL_LAB_MOTIONS_H
#define SL_LAB_MOTIONS_H

#include <stddef.h>
#include <stdint.h>

#include "formats/record.h"
#include "model/err.h"

struct sl_nehrp;
struct sl_simqke_opts;
struct sl_store;

/* count SIMQKE motions with the seed on `threads` threads, named
 * simqke-0000 ..., stored as the set `name` */
int sl_lab_generate(struct sl_store *st, const char *name, uint64_t seed, size_t count,
                    const struct sl_simqke_opts *so, const struct sl_nehrp *target, int threads,
                    int64_t *set_id, struct sl_err *err);

/* count more SIMQKE motions for a generated set, from index first (its
 * count), with its seed and its own settings: the same motions a set made
 * with first + count motions holds */
int sl_lab_generate_more(struct sl_store *st, int64_t set_id, uint64_t seed, size_t first,
                         size_t count, int threads, struct sl_err *err);

/* Every file read before the store is touched (record.h's layouts; dt_s <= 0
 * not given; unit "g", "m/s2" or NULL, not given): records[n] (malloc'd),
 * or -1 naming the first file that is bad. */
int sl_lab_import_read(const char *const *paths, size_t n, double dt_s, const char *unit,
                       struct sl_record **records, struct sl_err *err);
void sl_lab_records_free(struct sl_record *records, size_t n);
/* ... then stored as the set `name`, each motion named by its file's name
 * (a file shakelab exported: by the name and source it keeps) */
int sl_lab_import(struct sl_store *st, const char *name, const char *unit, const char *const *paths,
                  const struct sl_record *records, size_t n, int64_t *set_id, struct sl_err *err);

/* The set's motions as DIR/NNN_NAME.txt (DIR made if need be; a '/' or a
 * control character of a name written '_'), in record.h's two-column
 * layout with each motion's name and source: *count files. */
int sl_lab_export(struct sl_store *st, const char *set, const char *dir, size_t *count,
                  struct sl_err *err);

#endif
