/* migrations.h — the schema migrations embedded from schema/NNN_*.sql.
 * sl_migrations[i] brings the store from user_version i to i + 1. */
#ifndef SL_MIGRATIONS_H
#define SL_MIGRATIONS_H

extern const char *const sl_migrations[];
extern const int sl_migrations_count;

#endif
