/* Locale-independent numbers: the library reads and writes numbers with '.' as the
 * decimal point whatever the caller's locale (setlocale(LC_ALL, "de_DE.UTF-8") must not
 * make tsg_model_save() write "0,25"). The C numeric locale is switched on for the
 * calling thread only (POSIX uselocale), so other threads keep theirs. */
#ifndef TSG_CNUM_H
#define TSG_CNUM_H

#include <locale.h>
#include <stdarg.h>
#include <stddef.h>

#include "tsgflow.h"

/// A region of code run in the C numeric locale (this thread only).
typedef struct {
  locale_t c;    ///< the process's C locale object (0 if none could be made)
  locale_t prev; ///< the thread's locale before
} tsgi_c_numeric;

/// Switch this thread to the C numeric locale; pair with tsgi_c_numeric_end().
/// Returns TSG_OK, or TSG_ERR_NOMEM if no locale object could be made (nothing changed).
tsg_status tsgi_c_numeric_begin(tsgi_c_numeric *r);
/// Restore the thread's locale (a region whose begin failed is accepted).
void tsgi_c_numeric_end(tsgi_c_numeric *r);

/// strtod() in the C locale.
double tsgi_strtod(const char *s, char **end);
/// vsnprintf() in the C locale. Returns vsnprintf's count (< 0 on failure).
int tsgi_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap);

#endif
