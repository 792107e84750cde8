/* escape.h — text values in line-oriented files (INI values, '#' header
 * lines) that read back exactly as written: control characters, '%', ';',
 * '#' and a space at either end are written as %XX (upper-case hex), so a
 * value never ends its line, starts a comment or loses its edges. */
#ifndef SL_ESCAPE_H
#define SL_ESCAPE_H

/* s escaped (malloc'd; NULL out of memory; NULL s is "") */
char *sl_escape(const char *s);
/* %XX sequences decoded in place; any other '%' is kept */
void sl_unescape(char *s);

#endif
