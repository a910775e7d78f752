/* Serial N_Vector operations compiled with the library's flags.
 *
 * Debian's SUNDIALS 6.4.1 archives (libsundials-dev, shared and static) are compiled
 * without optimisation: every vector element is loaded from and stored to the stack
 * (~15 instructions per element, measured with callgrind). On the small states of a
 * tensegrity (2 nr + 5 doubles) the ERK integrator's vector operations then cost about
 * as much as the right-hand sides (Ex. 1 in water: 46 M of 112 M instructions per
 * process). tsgi_nvec_fast() replaces the hot entries of a serial vector's operation
 * table with these loops; clones (the integrators' work vectors) copy the table.
 *
 * Every operation does the arithmetic of nvector_serial.c element by element in the
 * same order, so results are bit-identical: N_VLinearSum keeps its special cases
 * (c (x + y) for a = b is not a x + b y), and N_VLinearCombination repeats what the
 * generic N_VLinearCombination does while the fused operation is unset, N_VScale of
 * X[0] then N_VLinearSum(c[i], X[i], 1, z, z), i.e. z = c0 X0, z += c_i X_i in turn
 * (SUNDIALS' own fused N_VLinearCombination_Serial differs for two vectors). */
#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>

#include "integration/nvec_fast.h"

#define LEN(v) NV_LENGTH_S(v)
#define DATA(v) NV_DATA_S(v)

static void fast_scale(double c, N_Vector x, N_Vector z) {
  const long n = (long)LEN(x);
  double *zd = DATA(z);
  const double *xd = DATA(x);
  for (long i = 0; i < n; i++)
    zd[i] = c * xd[i];
}

static void fast_linearsum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const long n = (long)LEN(x);
  const double *xd = DATA(x), *yd = DATA(y);
  double *zd = DATA(z);
  if ((b == 1.0 && z == y) || (a == 1.0 && z == x)) { /* axpy: z += c v */
    const double c = b == 1.0 && z == y ? a : b;
    const double *v = b == 1.0 && z == y ? xd : yd;
    for (long i = 0; i < n; i++)
      zd[i] += c * v[i];
    return;
  }
  if (a == 1.0 && b == 1.0) {
    for (long i = 0; i < n; i++)
      zd[i] = xd[i] + yd[i];
    return;
  }
  int t;
  if ((t = a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) { /* z = v2 - v1 */
    const double *v1 = t ? yd : xd, *v2 = t ? xd : yd;
    for (long i = 0; i < n; i++)
      zd[i] = v2[i] - v1[i];
    return;
  }
  if ((t = a == 1.0) || b == 1.0) { /* z = c v1 + v2 */
    const double c = t ? b : a, *v1 = t ? yd : xd, *v2 = t ? xd : yd;
    for (long i = 0; i < n; i++)
      zd[i] = c * v1[i] + v2[i];
    return;
  }
  if ((t = a == -1.0) || b == -1.0) { /* z = c v1 - v2 */
    const double c = t ? b : a, *v1 = t ? yd : xd, *v2 = t ? xd : yd;
    for (long i = 0; i < n; i++)
      zd[i] = c * v1[i] - v2[i];
    return;
  }
  if (a == b) {
    for (long i = 0; i < n; i++)
      zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (long i = 0; i < n; i++)
      zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (long i = 0; i < n; i++)
    zd[i] = a * xd[i] + b * yd[i];
}

/* Two lanes at a time (GCC and Clang vector extensions; each lane is IEEE arithmetic, the
 * same operations in the same order as the scalar loop). */
typedef double v2d __attribute__((vector_size(16)));
static inline v2d ld2(const double *p) {
  v2d v;
  memcpy(&v, p, sizeof v);
  return v;
}

/* z = t + a0 x0 + ... + a(m-1) x(m-1), 1 <= m <= 4, t = c0 y0 (init) or z, rounded after
 * each product and each sum as N_VScale and m axpys are. z is not among the x. */
#define LC_LOOP(EXPR)                                                                              \
  for (; i + 1 < n; i += 2) {                                                                      \
    const v2d t = init ? c0 * ld2(y0 + i) : ld2(z + i);                                            \
    const v2d r = EXPR;                                                                            \
    memcpy(z + i, &r, sizeof r);                                                                   \
  }
#define X2(k) (a##k * ld2(x##k + i))
static void lc_block(long n, double *z, int init, double c0, const double *y0, int m,
                     const double *a, const double *const *x) {
  const double *x0 = x[0], *x1 = m > 1 ? x[1] : NULL, *x2 = m > 2 ? x[2] : NULL,
               *x3 = m > 3 ? x[3] : NULL;
  const double a0 = a[0], a1 = m > 1 ? a[1] : 0, a2 = m > 2 ? a[2] : 0, a3 = m > 3 ? a[3] : 0;
  long i = 0;
  switch (m) {
  case 1:
    LC_LOOP(t + X2(0)) break;
  case 2:
    LC_LOOP(t + X2(0) + X2(1)) break;
  case 3:
    LC_LOOP(t + X2(0) + X2(1) + X2(2)) break;
  default:
    LC_LOOP(t + X2(0) + X2(1) + X2(2) + X2(3)) break;
  }
  for (; i < n; i++) { /* an odd last element */
    double r = init ? c0 * y0[i] : z[i];
    for (int k = 0; k < m; k++)
      r += a[k] * x[k][i];
    z[i] = r;
  }
}
#undef X2
#undef LC_LOOP

static int fast_linearcombination(int nvec, double *c, N_Vector *X, N_Vector z) {
  const long n = (long)LEN(z);
  double *zd = DATA(z);
  int alias = nvec < 2 || nvec > 64; /* or z among X[1..]: each axpy reads the sum so far */
  for (int k = 1; k < nvec && !alias; k++)
    alias = DATA(X[k]) == zd;
  if (alias) {
    fast_scale(c[0], X[0], z);
    for (int k = 1; k < nvec; k++) {
      const double ck = c[k], *xd = DATA(X[k]);
      for (long i = 0; i < n; i++)
        zd[i] += ck * xd[i];
    }
    return 0;
  }
  const double *x[64];
  for (int k = 1; k < nvec; k++)
    x[k] = DATA(X[k]);
  for (int k = 1; k < nvec; k += 4) {
    const int m = nvec - k < 4 ? nvec - k : 4;
    lc_block(n, zd, k == 1, c[0], DATA(X[0]), m, c + k, x + k);
  }
  return 0;
}

static double fast_wsqrsum(N_Vector x, N_Vector w) {
  const long n = (long)LEN(x);
  const double *xd = DATA(x), *wd = DATA(w);
  double sum = 0.0;
  for (long i = 0; i < n; i++) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

static double fast_wrmsnorm(N_Vector x, N_Vector w) {
  const double m = fast_wsqrsum(x, w) / (double)LEN(x);
  return m <= 0.0 ? 0.0 : sqrt(m);
}

static void fast_abs(N_Vector x, N_Vector z) {
  const long n = (long)LEN(x);
  const double *xd = DATA(x);
  double *zd = DATA(z);
  for (long i = 0; i < n; i++)
    zd[i] = fabs(xd[i]);
}

static void fast_inv(N_Vector x, N_Vector z) {
  const long n = (long)LEN(x);
  const double *xd = DATA(x);
  double *zd = DATA(z);
  for (long i = 0; i < n; i++)
    zd[i] = 1.0 / xd[i];
}

void tsgi_nvec_fast(N_Vector v) {
  if (!v || !v->ops || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return;
  v->ops->nvlinearsum = fast_linearsum;
  v->ops->nvscale = fast_scale;
  v->ops->nvwrmsnorm = fast_wrmsnorm;
  v->ops->nvwsqrsumlocal = fast_wsqrsum;
  v->ops->nvabs = fast_abs;
  v->ops->nvinv = fast_inv;
  v->ops->nvlinearcombination = fast_linearcombination;
}
