/* Locale-independent number reading and writing (cnum.h). */
#include "core/cnum.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

/* One C numeric locale object for the process, made on first use (thread-safe) and kept
 * to the end: a region costs two uselocale() calls, no allocation. */
static pthread_once_t c_once = PTHREAD_ONCE_INIT;
static locale_t c_locale = (locale_t)0;

static void make_c_locale(void) {
  c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
}

tsg_status tsgi_c_numeric_begin(tsgi_c_numeric *r) {
  pthread_once(&c_once, make_c_locale);
  r->c = c_locale;
  r->prev = (locale_t)0;
  if (!r->c) return TSG_ERR_NOMEM;
  r->prev = uselocale(r->c);
  return TSG_OK;
}

void tsgi_c_numeric_end(tsgi_c_numeric *r) {
  if (!r->c) return;
  uselocale(r->prev);
  r->c = (locale_t)0;
}

double tsgi_strtod(const char *s, char **end) {
  tsgi_c_numeric r;
  if (tsgi_c_numeric_begin(&r)) {
    if (end) *end = (char *)s; /* nothing read: the caller reports "not a number" */
    errno = ENOMEM;
    return 0.0;
  }
  double x = strtod(s, end);
  tsgi_c_numeric_end(&r);
  return x;
}

int tsgi_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap) {
  tsgi_c_numeric r;
  if (tsgi_c_numeric_begin(&r)) return -1;
  int n = vsnprintf(buf, size, fmt, ap);
  tsgi_c_numeric_end(&r);
  return n;
}

int tsg_snprintf(char *buf, size_t size, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = tsgi_vsnprintf(buf, size, fmt, ap);
  va_end(ap);
  return n;
}

double tsg_strtod(const char *s, char **end) {
  return tsgi_strtod(s, end);
}
