/* One-line error messages into a caller's buffer. */
#include "core/errbuf.h"

#include <stdarg.h>
#include <stdio.h>

tsg_status tsgi_errf(char *err, size_t err_size, tsg_status st, const char *fmt, ...) {
  if (err && err_size) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, err_size, fmt, ap);
    va_end(ap);
  }
  return st;
}
