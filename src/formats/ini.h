/* ini.h — INI text through Debian's libinih, with its limits taken out.
 *
 * libinih reads a line into a 200-byte buffer (INI_MAX_LINE, fixed when the
 * library was built): a longer line was cut, its tail read as a line of its
 * own, and a long comment's tail parsed as a key. It also takes an indented
 * line for the continuation of the previous value. Here lines reach
 * libinih through a reader that
 *  - takes any line length: a line that does not fit libinih's buffer is
 *    parsed here (key = value, an inline comment after " ;" dropped, as
 *    libinih does) and libinih is handed an empty line in its place;
 *  - drops leading white space, so indentation is only indentation;
 *  - hands every comment line over whole, so nothing in it is read;
 * and counts lines itself, so every line number is the file's. */
#ifndef SL_INI_H
#define SL_INI_H

#include <stdarg.h>

/* where a key is: its section ("" before any header), which header that
 * was (1 for the first, 0 before any) and on which line, and its own line */
struct sl_ini_pos {
    const char *section;
    int section_no, section_line, line;
};
/* 0 stops nothing but marks the line as the error */
typedef int (*sl_ini_handler)(void *user, const struct sl_ini_pos *at, const char *key,
                              const char *value);

/* 0; the first line that is not INI or whose handler returned 0; -1 out of
 * memory */
int sl_ini_parse(const char *text, sl_ini_handler handler, void *user);

struct sl_err;
/* "FILE:LINE: " and the message into e: how the INI formats name a bad line */
void sl_ini_verror(struct sl_err *e, const char *file, int line, const char *fmt, va_list ap);
/* A text file whole (malloc'd, NUL-terminated), or NULL with err naming
 * the file: for the INI files the formats read from a path. */
char *sl_ini_read_file(const char *path, struct sl_err *err);

#endif
