/* db.h — private to src/store/: the SQLite connection behind struct
 * sl_store and the helpers every entity file uses. Nothing outside
 * src/store/ includes it, so nothing outside sees SQLite. */
#ifndef SL_STORE_DB_H
#define SL_STORE_DB_H

#include <sqlite3.h>
#include <stddef.h>
#include <stdint.h>

struct sl_err;

struct sl_store {
    sqlite3 *db;
    char *path;
    int readonly;
    int lock_fd;                   /* the store file again, for turns.c's locks; -1 */
    int waiting;                   /* holds the "waiting for the write lock" lock */
    double busy_since, turn_since; /* monotonic seconds */
    double turn_s;                 /* SL_DB_TURN_S; a test may shorten it */
};

/* Turns (turns.c): a command waits at most SL_DB_BUSY_S for the write lock;
 * a long writer keeps it at most about SL_DB_TURN_S at a time and lets
 * waiting commands in between (waiting for them at most SL_DB_YIELD_S). */
#define SL_DB_BUSY_S 5.0
#define SL_DB_TURN_S 0.25
#define SL_DB_YIELD_S 1.0
int sl_db_locks_open(struct sl_store *st, struct sl_err *err);
void sl_db_locks_close(struct sl_store *st);
/* the busy handler (sqlite3_busy_handler's signature): polls every 1 ms,
 * saying it waits; sl_db_unwait says it no longer does */
int sl_db_busy(void *st, int count);
void sl_db_unwait(struct sl_store *st);
/* a transaction's turn: sl_store_begin starts it; over after st->turn_s.
 * Between two turns (after a commit) sl_db_yield waits while commands wait
 * for the write lock, at most SL_DB_YIELD_S. */
void sl_db_turn_begun(struct sl_store *st);
int sl_db_turn_over(const struct sl_store *st);
void sl_db_yield(struct sl_store *st);
/* The lock of a campaign being written: 1 taken, 0 another writer holds it
 * (it is alive), -1 error. Released with the store or by the kernel when
 * the process dies. */
int sl_db_hold_campaign(struct sl_store *st, int64_t id, struct sl_err *err);
void sl_db_release_campaign(struct sl_store *st, int64_t id);

/* PRAGMA application_id of a shakelab store ("SKLB"), set by migration 005 */
#define SL_DB_APPLICATION_ID 0x534b4c42

/* the store's folder (malloc'd) */
char *sl_db_dir(const struct sl_store *st);

/* "PATH: what: sqlite's message"; returns -1 */
int sl_db_err(struct sl_store *st, struct sl_err *err, const char *what);
int sl_db_exec(struct sl_store *st, const char *sql, struct sl_err *err);
int sl_db_prepare(struct sl_store *st, const char *sql, sqlite3_stmt **s, struct sl_err *err);
/* steps a statement that returns no rows, then resets it; 0 or -1 */
int sl_db_step_done(struct sl_store *st, sqlite3_stmt *s, struct sl_err *err, const char *what);

/* NAN binds and reads as NULL, NULL text as NULL */
void sl_db_bind_opt_double(sqlite3_stmt *s, int i, double v);
void sl_db_bind_opt_text(sqlite3_stmt *s, int i, const char *v);
double sl_db_col_opt_double(sqlite3_stmt *s, int col);
/* a text column copied (malloc'd, "" for NULL); *oom set when out of memory */
char *sl_db_col_strdup(sqlite3_stmt *s, int col, int *oom);

/* "[a,b,c]" with each value printed to round-trip (malloc'd) */
char *sl_db_json_array(const double *v, size_t n);
/* a JSON array of numbers read back (malloc'd); 0, or -1 saying what is
 * not (without the store's path: the caller names what it was reading) */
int sl_db_json_doubles(struct sl_store *st, const char *json, double **v, size_t *n,
                       struct sl_err *err);

#endif
