/* Dense output of dp45 without extra right-hand sides.
 *
 * ARKODE's Hermite interpolant of degree 4-5 evaluates the right-hand side at interior
 * points on every call of ERKStepGetDky (one evaluation per output row, measured), and
 * its degree-3 form loses an order. Dormand and Prince's method has its own continuous
 * extension of order 4 (Dormand & Prince 1986; Hairer, Nørsett & Wanner, Solving ODEs I,
 * §II.6, the dense output of DOPRI5) built from the step's seven stages, all of which the
 * integrator evaluates anyway. The right-hand side hands every derivative it computes to
 * tsgi_dense_capture(); after an accepted step the stages are recognised by their times
 * t_old + c_i h in the last evaluations (ARKODE reuses f(t_old) from the previous step,
 * the FSAL property, and evaluates stages 2-7 in order), and the interpolant's five
 * coefficient vectors are formed once per step. Whenever the stages cannot be recognised
 * (a root was returned inside a step, a restart whose first evaluation was missed) the
 * output falls back to ERKStepGetDky and is counted (tsgi_sim_dense_fallbacks); for dp45
 * that is ARKODE's cubic Hermite form, which the root search uses too (integrate.c). */
#include <arkode/arkode_erkstep.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>

#include "integration/integrate_impl.h"

/* Dormand-Prince 5(4): nodes of stages 2..7 and the dense-output weights (DOPRI5). */
static const double dp_c[6] = {0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0};
static const double dp_d1 = -12715105075.0 / 11282082432.0, dp_d3 = 87487479700.0 / 32700410799.0,
                    dp_d4 = -10690763975.0 / 1880347072.0, dp_d5 = 701980252875.0 / 199316789632.0,
                    dp_d6 = -1453857185.0 / 822651844.0, dp_d7 = 69997945.0 / 29380423.0;

tsg_status tsgi_dense_alloc(tsg_sim *s) {
  tsgi_dense *d = &s->dense;
  d->on = s->o.method == TSG_METHOD_DP45;
  if (!d->on) return TSG_OK;
  size_t ny = (size_t)s->ny;
  d->ring = malloc(sizeof(double) * ny * TSGI_RING);
  d->k1 = malloc(sizeof(double) * ny);
  d->yold = malloc(sizeof(double) * ny);
  d->rc = malloc(sizeof(double) * ny * 5);
  d->ynew = malloc(sizeof(double) * ny);
  if (!d->ring || !d->k1 || !d->yold || !d->rc || !d->ynew) return TSG_ERR_NOMEM;
  tsgi_dense_restart(s);
  return TSG_OK;
}

void tsgi_dense_free(tsg_sim *s) {
  tsgi_dense *d = &s->dense;
  free(d->ring);
  free(d->k1);
  free(d->yold);
  free(d->rc);
  free(d->ynew);
  d->ring = d->k1 = d->yold = d->rc = d->ynew = NULL;
}

void tsgi_dense_restart(tsg_sim *s) {
  s->dense.need_k1 = 1;
  s->dense.k1_t = -INFINITY;
  s->dense.valid = 0;
}

void tsgi_dense_capture(tsg_sim *s, double t, const double *y, const double *yd) {
  tsgi_dense *d = &s->dense;
  if (!d->on) return;
  size_t ny = (size_t)s->ny;
  int slot = (int)(d->calls % TSGI_RING);
  memcpy(d->ring + ny * (size_t)slot, yd, sizeof(double) * ny);
  d->ring_t[slot] = t;
  d->calls++;
  if (d->need_k1 && t == s->tn && !memcmp(y, N_VGetArrayPointer(s->y), sizeof(double) * ny)) {
    memcpy(d->k1, yd, sizeof(double) * ny);
    d->k1_t = t;
    d->need_k1 = 0;
  }
}

void tsgi_dense_before_step(tsg_sim *s) {
  if (s->dense.on) memcpy(s->dense.yold, N_VGetArrayPointer(s->y), sizeof(double) * (size_t)s->ny);
}

/* Ring slot of stage 7 of the step [t0, t0 + h], or -1. */
static int find_stages(const tsgi_dense *d, double t0, double h) {
  long last = d->calls - 1;
  double tol = 1e-12 * (fabs(t0) + fabs(h));
  for (long j = last; j >= 5 && j > last - TSGI_RING + 6; j--) {
    int ok = 1;
    for (int i = 0; i < 6 && ok; i++)
      ok = fabs(d->ring_t[(j - 5 + i) % TSGI_RING] - (t0 + dp_c[i] * h)) <= tol;
    if (ok) return (int)(j % TSGI_RING);
  }
  return -1;
}

/* y1 = y0 + h Σ b_i k_i with Dormand-Prince's fifth-order weights (b2 = b7 = 0). */
static void dp_solution(size_t ny, double h, const double *y0, const double *const *k, double *y1) {
  static const double b1 = 35.0 / 384.0, b3 = 500.0 / 1113.0, b4 = 125.0 / 192.0,
                      b5 = -2187.0 / 6784.0, b6 = 11.0 / 84.0;
  for (size_t c = 0; c < ny; c++)
    y1[c] = y0[c] + h * (b1 * k[1][c] + b3 * k[3][c] + b4 * k[4][c] + b5 * k[5][c] + b6 * k[6][c]);
}

static void dp_coefficients(tsgi_dense *d, size_t ny, double h, const double *y1,
                            const double *const *k) {
  const double *y0 = d->yold, *k1 = k[1];
  double *r = d->rc;
  for (size_t c = 0; c < ny; c++) {
    double ydiff = y1[c] - y0[c], bspl = h * k1[c] - ydiff;
    r[c] = ydiff;
    r[ny + c] = bspl;
    r[2 * ny + c] = ydiff - h * k[7][c] - bspl;
    r[3 * ny + c] = h * (dp_d1 * k1[c] + dp_d3 * k[3][c] + dp_d4 * k[4][c] + dp_d5 * k[5][c] +
                         dp_d6 * k[6][c] + dp_d7 * k[7][c]);
    r[4 * ny + c] = y0[c];
  }
}

/* The step from s->tn to t_new was accepted; outputs are valid up to t_valid: t_new, or
 * a root inside the step (ARKODE returned y(t_valid) in s->y; y(t_new) is rebuilt from
 * the stages). */
void tsgi_dense_after_step(tsg_sim *s, double t_new, double t_valid) {
  tsgi_dense *d = &s->dense;
  if (!d->on) return;
  const size_t ny = (size_t)s->ny;
  const double t0 = s->tn, h = t_new - t0;
  int j7 = find_stages(d, t0, h);
  d->valid = 0;
  if (j7 >= 0 && d->k1_t == t0) {
    const double *k[8] = {NULL, d->k1};
    for (int i = 2; i <= 7; i++)
      k[i] = d->ring + ny * (size_t)((j7 - 7 + i + TSGI_RING) % TSGI_RING);
    const double *y1 = N_VGetArrayPointer(s->y);
    if (t_valid != t_new) {
      dp_solution(ny, h, d->yold, k, d->ynew);
      y1 = d->ynew;
    }
    dp_coefficients(d, ny, h, y1, k);
    d->valid = 1;
    d->t_old = t0;
    d->t_new = t_valid;
    d->h = h;
  }
  if (j7 >= 0 && t_valid == t_new) { /* FSAL: stage 7 is f(t_new, y_new) */
    memcpy(d->k1, d->ring + ny * (size_t)j7, sizeof(double) * ny);
    d->k1_t = t_new;
    d->need_k1 = 0;
  } else { /* a restart follows (root), or the stages were missed */
    d->need_k1 = 1;
    d->k1_t = -INFINITY;
  }
}

/* y(t) from the last step's interpolant; non-zero if it does not cover t. */
int tsgi_dense_eval(const tsg_sim *s, double t, double *out) {
  const tsgi_dense *d = &s->dense;
  if (!d->on || !d->valid || !(t >= d->t_old && t <= d->t_new)) return -1;
  const size_t ny = (size_t)s->ny;
  const double h = d->h, th = (t - d->t_old) / h, th1 = 1.0 - th;
  const double *r = d->rc;
  for (size_t c = 0; c < ny; c++)
    out[c] = r[4 * ny + c] +
             th * (r[c] + th1 * (r[ny + c] + th * (r[2 * ny + c] + th1 * r[3 * ny + c])));
  return 0;
}

long tsgi_sim_dense_fallbacks(const tsg_sim *s) {
  return s ? s->dense.fallbacks : 0;
}
