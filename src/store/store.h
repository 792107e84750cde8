/* store.h — shakelab's store: one SQLite file holding the motions, the
 * campaigns and their predictions, the runs with their channels and
 * reductions, and the friction tests. The entities have their own headers
 * (motions.h, campaigns.h, runs.h, friction.h); this one opens, closes and
 * brackets transactions. Nothing outside src/store/ sees SQLite.
 *
 * Opening applies the embedded migrations (schema/NNN_*.sql) in order under
 * PRAGMA user_version; a store written by a newer shakelab is refused and
 * left untouched. Foreign keys are on, the journal is WAL, a busy timeout
 * waits for other writers. Every multi-row write is one transaction, so a
 * failure leaves nothing half-written.
 *
 * One convention for the whole store: a lookup returns 1 when it found what
 * it was asked for, 0 when there is none (the error is left untouched, the
 * caller says what was missing) and -1 on an error (message set, naming the
 * store's file). Every other function returns 0 or -1. What a function
 * hands back allocated has a _free beside it. */
#ifndef SL_STORE_H
#define SL_STORE_H

#include <stddef.h>

struct sl_err;
struct sl_store;

/* How a command uses the store:
 *  - SL_STORE_READ: the store must exist ("no store at PATH" otherwise) and
 *    is never created. A read-only file or filesystem is fine: nothing is
 *    written (an older schema it cannot upgrade is refused). A writable
 *    store of an older schema is brought up to date.
 *  - SL_STORE_WRITE: made when it does not exist; a read-only store is
 *    refused, saying so.
 * Either way, a file that is not a shakelab store (another application's
 * database, a file that is not SQLite) and a store of a schema this
 * shakelab does not know (newer, or negative) are refused and left byte for
 * byte as they were. */
enum sl_store_mode { SL_STORE_READ, SL_STORE_WRITE };
struct sl_store *sl_store_open(const char *path, enum sl_store_mode mode, struct sl_err *err);
void sl_store_close(struct sl_store *st);
/* 1 when the store was opened read-only (SL_STORE_READ on a file that
 * cannot be written): writes fail */
int sl_store_readonly(const struct sl_store *st);
/* the file's path, as given */
const char *sl_store_path(const struct sl_store *st);

/* The store's identity (32 hex digits, made with the store), in buf[33]:
 * its run files carry it. 0, or -1 (a store of schema < 5 has none until a
 * writing command upgrades it: "0000...") */
int sl_store_identity(struct sl_store *st, char *buf, struct sl_err *err);
/* A path kept in the store (a run's file) as a path to open: relative ones
 * are relative to the store's own folder (malloc'd, NULL out of memory). */
char *sl_store_resolve(const struct sl_store *st, const char *stored);

/* A write transaction around several calls (BEGIN IMMEDIATE): a call that
 * fails inside it leaves the rest for the caller to roll back. */
int sl_store_begin(struct sl_store *st, struct sl_err *err);
/* 1 while a transaction is open */
int sl_store_in_transaction(struct sl_store *st);
int sl_store_commit(struct sl_store *st, struct sl_err *err);
void sl_store_rollback(struct sl_store *st);

/* A table or view of the store whole, for an export: its columns' names
 * and declared types ("" where a view's column has none), and each row's
 * values as text (a REAL to 17 significant digits, so it reads back to the
 * same double; NULL for a NULL), rows in their first column's order. name
 * must be one of the store's tables or views. */
struct sl_store_table {
    size_t ncol, nrow;
    char **col, **type;
    char **cell; /* nrow x ncol */
};
int sl_store_table_read(struct sl_store *st, const char *name, struct sl_store_table *t,
                        struct sl_err *err);
void sl_store_table_free(struct sl_store_table *t);

#endif
