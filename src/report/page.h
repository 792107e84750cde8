/* page.h — what the report's HTML pages share (the campaign report, a
 * run's quick look): text escaped for HTML, a PLplot SVG inlined as a
 * figure with ids of its own, and a page written whole or not at all. */
#ifndef SL_REPORT_PAGE_H
#define SL_REPORT_PAGE_H

#include <stdio.h>

struct sl_err;

/* s as HTML text (NULL: nothing) */
void sl_page_esc(FILE *o, const char *s);
/* the SVG file at path inline as figure n with its caption, its ids and
 * the references to them prefixed fN- so that no two figures share one;
 * the file is removed. -1 when it holds no SVG. */
int sl_page_svg(FILE *o, const char *path, const char *caption, int n);
/* a page written by body into a file beside path, renamed onto path when
 * body returns 0 and removed otherwise; body gets a temporary folder for
 * its figures (removed after) */
typedef int (*sl_page_body)(FILE *o, const void *ctx, const char *tmp_dir, struct sl_err *err);
int sl_page_write(const char *path, sl_page_body body, const void *ctx, struct sl_err *err);

#endif
