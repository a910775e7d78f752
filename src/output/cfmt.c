/* Numbers in output files with '.' as the decimal point whatever the caller's locale
 * (issue #9 §2): every number the output library writes goes through tsgo_fprintf. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/cnum.h"
#include "output/output_impl.h"

int tsgo_fprintf(FILE *f, const char *fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  int n = tsgi_vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n < 0) return -1;
  if ((size_t)n < sizeof buf) return fputs(buf, f) < 0 ? -1 : n;
  char *big = malloc((size_t)n + 1);
  if (!big) return -1;
  va_start(ap, fmt);
  tsgi_vsnprintf(big, (size_t)n + 1, fmt, ap);
  va_end(ap);
  int r = fputs(big, f) < 0 ? -1 : n;
  free(big);
  return r;
}
