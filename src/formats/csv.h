/* csv.h — CSV files read (RFC 4180): fields separated by commas, a field
 * in double quotes may hold commas, newlines and doubled quotes; lines end
 * in LF or CRLF; blank lines are skipped. Each row keeps the line it
 * starts on, for messages. */
#ifndef SL_CSV_H
#define SL_CSV_H

#include <stddef.h>

struct sl_err;

struct sl_csv_row {
    size_t line; /* 1-based, where the row starts */
    size_t n;
    char **field;
};
struct sl_csv {
    size_t n;
    struct sl_csv_row *row;
};
/* the whole file (at most 64 MiB): -1 naming the file and line of a quote
 * left open, or that it cannot be read */
int sl_csv_read(const char *path, struct sl_csv *out, struct sl_err *err);
void sl_csv_free(struct sl_csv *c);
/* the column of that header name in row 0, or -1 */
long sl_csv_column(const struct sl_csv *c, const char *name);

#endif
