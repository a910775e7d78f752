/* Numbers with '.' as the decimal point whatever the caller's locale (issue #9 §2): the
 * figure sessions (PLplot formats its tick labels with the C library) and every message
 * of the plot library run in the C numeric locale, for the calling thread only. */
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>

#include "plot_impl.h"

static pthread_once_t c_once = PTHREAD_ONCE_INIT;
static locale_t c_locale = (locale_t)0;

static void make_c_locale(void) {
  c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
}

void tsgp_c_numeric_begin(tsgp_c_numeric *r) {
  pthread_once(&c_once, make_c_locale);
  r->on = c_locale != (locale_t)0;
  r->prev = r->on ? uselocale(c_locale) : (locale_t)0;
}

void tsgp_c_numeric_end(tsgp_c_numeric *r) {
  if (r->on) uselocale(r->prev);
  r->on = 0;
}

int tsgp_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap) {
  tsgp_c_numeric r;
  tsgp_c_numeric_begin(&r);
  int n = vsnprintf(buf, size, fmt, ap);
  tsgp_c_numeric_end(&r);
  return n;
}
