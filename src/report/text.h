/* text.h — strings from the user (labels, record names, file names) as
 * shakelab prints them: in CSV (RFC 4180: a field with a comma, a double
 * quote, CR or LF is quoted and its quotes doubled, so it never shifts a
 * column or starts a row) and in the terminal's tables (a control
 * character shown as '?', so it never breaks a row). */
#ifndef SL_REPORT_TEXT_H
#define SL_REPORT_TEXT_H

#include <stddef.h>
#include <stdio.h>

/* one CSV field (NULL: empty) */
void sl_csv_text(FILE *out, const char *s);
/* s with its control characters as '?', into buf (cut to len - 1 bytes) */
const char *sl_text_shown(const char *s, char *buf, size_t len);

/* what a reduction's flag (reduce.h; "clipped:CH" and the like) means,
 * in one sentence, into buf */
const char *sl_flag_meaning(const char *flag, char *buf, size_t len);

#endif
