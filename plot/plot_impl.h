/* Private helpers of libtsgflow-plot (the library includes tsgflow.h and this only). */
#ifndef TSG_PLOT_IMPL_H
#define TSG_PLOT_IMPL_H

#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>

#include "tsgflow_plot.h"

#define TSG_PI 3.14159265358979323846

/// Format a one-line message into @p err (may be NULL, or @p err_size 0); returns @p st.
tsg_status tsgp_errf(char *err, size_t err_size, tsg_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/// A region run in the C numeric locale (this thread only, POSIX uselocale): PLplot's tick
/// labels and the numbers the library formats get '.' whatever the caller's locale.
typedef struct {
  locale_t prev; ///< the thread's locale before
  int on;        ///< 1 while switched
} tsgp_c_numeric;
void tsgp_c_numeric_begin(tsgp_c_numeric *r);
void tsgp_c_numeric_end(tsgp_c_numeric *r);
/// vsnprintf() in the C numeric locale.
int tsgp_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap);

/// Smallest span of a linear axis relative to the magnitude of its values: with PLplot's
/// 7-digit tick labels, a narrower range (e.g. z of a planar model, or 1000 + 1e-9) would
/// give equal or overlapping tick labels.
#define TSGP_MIN_SPAN 1e-3
/// Widen [lo, hi] about its centre to at least TSGP_MIN_SPAN · max(|lo|, |hi|) (1 if both 0).
void tsgp_min_span(double *lo, double *hi);

/// More members than this: per-member figures (bar-length and fixed-node errors) draw
/// envelopes over the members (max, 90th percentile, median) instead of one curve each.
#define TSGP_ENVELOPE_MEMBERS 50

static inline double v3_norm(const double *a) {
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}
static inline void v3_sub(const double *a, const double *b, double *out) {
  for (int k = 0; k < 3; k++)
    out[k] = a[k] - b[k];
}
static inline void v3_scale(const double *a, double s, double *out) {
  for (int k = 0; k < 3; k++)
    out[k] = a[k] * s;
}

#endif
