/* Fixed-step methods for control loops: classical RK4 and a Störmer-Verlet scheme.
 *
 * Both work on the integrator's state y = [q; q̇; W] (reduced coordinates, their rates,
 * the accumulated works) with the same right-hand side as the adaptive methods.
 * - rk4: the classical 4-stage Runge-Kutta method, 4 right-hand sides per step, order 4.
 * - verlet: velocity Verlet (kick-drift-kick) with one right-hand side per step (the
 *   acceleration at the end of a step is reused at the start of the next). The new
 *   acceleration is evaluated at the new positions and the predicted velocity
 *   v_{n+1/2} + (h/2) a_n, so that velocity-dependent forces (damping, fluid, the bars'
 *   centripetal terms) keep the method second order. After every step the bar lengths
 *   are restored by projecting each bar onto its length along its own axis, keeping its
 *   centre (the mass-orthogonal projection for a uniform rod), and the axial rate is
 *   removed: a RATTLE-like Verlet. For conservative models (no damping, no fluid) it
 *   keeps the energy error bounded over long runs where rk4's error grows (bench).
 *   The works are integrated by the trapezoidal rule.
 * Neither has an error estimate: the step is the caller's (tsg_sim_step) or
 * `options.fixed_step` in tsg_sim_advance(). */
#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>

#include "integration/integrate_impl.h"

int tsgi_method_is_fixed(tsg_method m) {
  return m == TSG_METHOD_RK4 || m == TSG_METHOD_VERLET;
}

tsg_status tsgi_fixed_alloc(tsg_sim *s) {
  for (int k = 0; k < 5; k++) {
    s->fk[k] = N_VClone(s->y);
    if (!s->fk[k]) return TSG_ERR_NOMEM;
  }
  return TSG_OK;
}

void tsgi_fixed_free(tsg_sim *s) {
  for (int k = 0; k < 5; k++)
    if (s->fk[k]) {
      N_VDestroy(s->fk[k]);
      s->fk[k] = NULL;
    }
}

static int f(tsg_sim *s, double t, N_Vector y, N_Vector yd) {
  return tsgi_sim_rhs(t, y, yd, s);
}

static int rk4_step(tsg_sim *s, double h) {
  N_Vector y = s->y, k1 = s->fk[0], k2 = s->fk[1], k3 = s->fk[2], k4 = s->fk[3], yt = s->fk[4];
  const double t = s->tn;
  if (f(s, t, y, k1)) return -1;
  N_VLinearSum(1.0, y, 0.5 * h, k1, yt);
  if (f(s, t + 0.5 * h, yt, k2)) return -1;
  N_VLinearSum(1.0, y, 0.5 * h, k2, yt);
  if (f(s, t + 0.5 * h, yt, k3)) return -1;
  N_VLinearSum(1.0, y, h, k3, yt);
  if (f(s, t + h, yt, k4)) return -1;
  N_VLinearSum(1.0, k1, 2.0, k2, yt);
  N_VLinearSum(1.0, yt, 2.0, k3, yt);
  N_VLinearSum(1.0, yt, 1.0, k4, yt);
  N_VLinearSum(1.0, y, h / 6.0, yt, y);
  return 0;
}

/* fk[0] holds f(tn, yn) while s->fixed_fsal is set (kept from the previous step). */
static int verlet_step(tsg_sim *s, double h) {
  const int nr = s->m->nr;
  double *y = N_VGetArrayPointer(s->y), *a0 = N_VGetArrayPointer(s->fk[0]);
  double *a1 = N_VGetArrayPointer(s->fk[1]), *yp = N_VGetArrayPointer(s->fk[2]);
  double *vh = N_VGetArrayPointer(s->fk[3]);
  if (!s->fixed_fsal && f(s, s->tn, s->y, s->fk[0])) return -1;
  s->fixed_fsal = 1;
  for (int k = 0; k < nr; k++) {
    vh[k] = y[nr + k] + 0.5 * h * a0[nr + k];
    yp[k] = y[k] + h * vh[k];
    yp[nr + k] = vh[k] + 0.5 * h * a0[nr + k]; /* predicted v_{n+1} */
  }
  for (int k = 2 * nr; k < s->ny; k++)
    yp[k] = y[k];
  if (f(s, s->tn + h, s->fk[2], s->fk[1])) return -1;
  for (int k = 0; k < nr; k++) {
    y[k] = yp[k];
    y[nr + k] = vh[k] + 0.5 * h * a1[nr + k];
  }
  for (int k = 2 * nr; k < s->ny; k++)
    y[k] += 0.5 * h * (a0[k] + a1[k]);
  tsgi_sim_project(s);
  N_VScale(1.0, s->fk[1], s->fk[0]);
  return 0;
}

/* Advance the fixed-step method to t in equal steps no longer than options.fixed_step. */
tsg_status tsgi_fixed_advance(tsg_sim *s, double t) {
  double span = t - s->tn;
  if (span <= 0) return TSG_OK;
  double hmax = s->o.fixed_step > 0 ? s->o.fixed_step : 1e-3;
  double nsteps = ceil(span / hmax * (1.0 - 1e-12));
  if (nsteps < 1) nsteps = 1;
  if (nsteps > (double)s->o.max_steps) {
    tsgi_sim_fail(s, "at t = %.9g s: more than max_steps = %ld steps of %.3g s to reach t = %g s",
                  s->tn, s->o.max_steps, hmax, t);
    return TSG_ERR_SOLVER;
  }
  long n = (long)nsteps;
  double t0 = s->tn, h = span / (double)n;
  for (long k = 1; k <= n; k++) {
    if (atomic_exchange(&s->interrupt, 0)) { /* reported once; advancing may go on */
      tsgi_sim_fail(s, "interrupted at t = %.9g s", s->tn);
      return TSG_ERR_INTERRUPTED;
    }
    double tk = k == n ? t : t0 + (double)k * h;
    int rc = s->o.method == TSG_METHOD_RK4 ? rk4_step(s, tk - s->tn) : verlet_step(s, tk - s->tn);
    s->last_h = tk - s->tn;
    if (rc) return TSG_ERR_SOLVER; /* the caller words the right-hand side's failure */
    s->fixed_steps++;
    tsg_status st = tsgi_sim_check_step(s, tk);
    if (st) return st;
    s->tn = tk;
    if (s->o.project && s->o.method == TSG_METHOD_RK4) tsgi_sim_project(s);
  }
  return TSG_OK;
}
