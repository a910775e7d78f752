/* Private helpers of libtsgflow-plot (the library includes tsgflow.h and this only). */
#ifndef TSG_PLOT_IMPL_H
#define TSG_PLOT_IMPL_H

#include <math.h>
#include <stddef.h>

#include "tsgflow_plot.h"

#define TSG_PI 3.14159265358979323846

/// Format a one-line message into @p err (may be NULL, or @p err_size 0); returns @p st.
tsg_status tsgp_errf(char *err, size_t err_size, tsg_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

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
