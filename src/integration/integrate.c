/* Time integration of the reduced state with SUNDIALS (the public tsg_sim_* API).
 *
 * Design note. The state is y = [nc; ṅc; W], nc the reduced coordinates of eq. 59 and
 * W four accumulated works (string damping, fluid, ground, friction) for the energy
 * audit, integrated under error control with an absolute tolerance in joules.
 * The adaptive integrators run in one-step mode: after every step the state is checked
 * (finite, bar-length and constraint drift, string strain limits, step-size floor),
 * optionally projected back onto the bar lengths, and outputs are interpolated with the
 * integrator's dense output (dense.c for dp45, CVODE's Nordsieck history for bdf), so
 * the sampling never changes the steps taken and costs no right-hand side. The output
 * state is expanded once per output time (tsgi_sim_set_output) into full coordinates and
 * the rest lengths in force there, which the const getters only read. The fixed-step
 * methods are in fixed.c, checkpoints in checkpoint.c.
 */
#include "integration/integrate_impl.h"

#include "dynamics/bar_mass.h" /* kinetic energy of bars with point masses */
#include "fluid/fluid.h"       /* tsgi_fluid_kinetic_energy (fluid books) */

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/vec3.h"
#include "integration/nvec_fast.h"

/* Krylov vectors of bdf's SPGMR (restarts: none; CVODE's default tolerance 0.05) */
#define BDF_MAXL 20

void tsgi_sim_fail(tsg_sim *s, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(s->err, sizeof s->err, fmt, ap);
  va_end(ap);
}

/* A call from inside the simulation's own controller (or a nested advance). */
static tsg_status reentered(tsg_sim *s, const char *fn) {
  tsgi_sim_fail(s, "%s called while the simulation is advancing (from its own controller?)", fn);
  return TSG_ERR_STATE;
}

/* Integrator messages go into the simulation's error text, never to stderr. SUNDIALS 7
 * removed the per-integrator handlers (ERKStepSetErrHandlerFn, CVodeSetErrHandlerFn): its
 * handler belongs to the context instead, replacing the default one that prints
 * (SUNContext_ClearErrHandlers + SUNContext_PushErrHandler in tsg_sim_create). */
#if SUNDIALS_VERSION_MAJOR >= 7
static void err_handler(int line, const char *func, const char *file, const char *msg,
                        SUNErrCode code, void *data, SUNContext ctx) {
  tsg_sim *s = data;
  (void)line, (void)file, (void)code, (void)ctx;
  snprintf(s->solver_msg, sizeof s->solver_msg, "%s (%s)", msg, func);
}
#define TSG_SET_ERR_HANDLER(set_fn, mem, s) 0 /* the context's handler */
#define TSG_SUN_COMM_NULL SUN_COMM_NULL
#else
static void err_handler(int code, const char *module, const char *function, char *msg, void *data) {
  tsg_sim *s = data;
  (void)code;
  snprintf(s->solver_msg, sizeof s->solver_msg, "%s (%s, %s)", msg, function, module);
}
#define TSG_SET_ERR_HANDLER(set_fn, mem, s) set_fn(mem, err_handler, s)
#define TSG_SUN_COMM_NULL NULL
#endif

/* Bar-end values → file nodes (the first bar end of each; pinned ends coincide). */
static void to_file_nodes(const tsg_model *m, const double *full, double *out) {
  for (int f = 0; f < m->n_nodes; f++) {
    int e = m->fnode_ends[m->fnode_start[f]];
    memcpy(out + 3 * f, full + 3 * e, 3 * sizeof(double));
  }
}

/* Actuated strings: rest lengths @p out from the user's controller at (t, n, nd). */
int tsgi_sim_controller(tsg_sim *s, double t, const double *n, const double *nd, double *out) {
  const tsg_model *m = s->m;
  to_file_nodes(m, n, s->fxyz);
  to_file_nodes(m, nd, s->fvel);
  memcpy(out, s->l0, sizeof(double) * (size_t)m->ns);
  int was_busy = s->busy;
  s->busy = 1;
  s->ctrl_calls++;
  int rc = s->ctrl(t, s->fxyz, s->fvel, out, s->ctrl_user);
  s->busy = was_busy;
  if (rc) {
    s->ctrl_status = rc;
    return rc > 0 ? 1 : -1;
  }
  for (int k = 0; k < m->ns; k++)
    if (!(isfinite(out[k]) && out[k] > 0)) {
      s->ctrl_status = -(k + 1000000);
      return -1;
    }
  return 0;
}

static int nonfinite_at(tsg_sim *s, double t, int k) {
  const tsg_model *m = s->m;
  int c = m->class_coords[m->class_start[k % m->nr]];
  s->rhs_status = TSG_ERR_DIVERGED;
  s->bad_node = m->end_file_node[c / 3] + 1;
  s->bad_time = t;
  return -1;
}

/* ydot = f(t, y) for the reduced state: the controller once, then the dynamics. */
int tsgi_sim_rhs(double t, N_Vector yv, N_Vector ydv, void *data) {
  tsg_sim *s = data;
  const tsg_model *m = s->m;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydv);
  const int nr = m->nr;
  for (int k = 0; k < 2 * nr; k++)
    if (!isfinite(y[k])) return nonfinite_at(s, t, k);
  tsgi_expand(m, y, s->n, 0);
  tsgi_expand(m, y + nr, s->nd, 1);
  memcpy(yd, y + nr, sizeof(double) * (size_t)nr);
  if (s->ctrl) {
    int rc = tsgi_sim_controller(s, t, s->n, s->nd, s->l0_ctrl);
    if (rc) return rc;
  }
  tsg_status st = tsgi_dyn_eval(s->dyn, t, s->n, s->nd, NULL, yd + nr);
  s->rhs_evals++;
  if (st) {
    s->rhs_status = st;
    return -1;
  }
  for (int k = 0; k < nr; k++)
    if (!isfinite(yd[nr + k])) return nonfinite_at(s, t, k);
  tsgi_power p = tsgi_dyn_power(s->dyn);
  yd[2 * nr + 0] = p.damping;
  yd[2 * nr + 1] = p.fluid;
  yd[2 * nr + 2] = p.ground;
  yd[2 * nr + 3] = p.friction;
  yd[2 * nr + 4] = p.fluid_dissipation; /* fluid books (H4, issue #10 §6) */
  tsgi_dense_capture(s, t, y, yd);
  return 0;
}

static int is_erk(const tsg_sim *s) {
  return s->o.method == TSG_METHOD_DP45 || s->o.method == TSG_METHOD_VERNER65;
}

static int is_bdf(const tsg_sim *s) {
  return s->o.method == TSG_METHOD_BDF;
}

/* Absolute tolerances: atol for the state; for the works a tolerance in joules, atol (m)
   times a force scale (1 N plus the constant loads), so that kinks in their integrands
   (a node leaving a clamped ground) are resolved too; a slack string must not change it */
static void fill_atol(const tsg_sim *s, N_Vector atol) {
  double *a = N_VGetArrayPointer(atol);
  double fscale = 1.0;
  for (int c = 0; c < s->m->ncoord; c++)
    fscale += fabs(s->m->w[c]);
  for (int k = 0; k < s->ny; k++)
    a[k] = k < 2 * s->m->nr ? s->o.atol : s->o.atol * fscale;
}

/* Verner 6(5) as ARKODE_VERNER_8_5_6 plus a ninth stage (c = 1/2, zero weights).
 * ARKODE 5.4 (SUNDIALS 6.4) takes the 8-stage table for first-same-as-last because its
 * last node is c = 1 (7 right-hand sides per step, measured) and reuses that stage as
 * f(t_new, y_new), which it is not: the method then converges at order 3 (fixed steps on
 * a nonlinear oscillator: error ratio 8 per halving; ~4e-4 at h = 0.2 where dp45 has
 * 1e-6). With a last stage that is not at c = 1 it converges at order 6 (ratio 64),
 * at 9 right-hand sides per step instead of 8. Harmless where ARKODE is right. */
static ARKodeButcherTable verner65_table(void) {
  ARKodeButcherTable v = ARKodeButcherTable_LoadERK(ARKODE_VERNER_8_5_6);
  if (!v) return NULL;
  const int s = v->stages + 1;
  ARKodeButcherTable b = ARKodeButcherTable_Alloc(s, SUNTRUE);
  if (b) {
    b->q = v->q;
    b->p = v->p;
    for (int i = 0; i < s - 1; i++) {
      for (int j = 0; j < s - 1; j++)
        b->A[i][j] = v->A[i][j];
      b->c[i] = v->c[i];
      b->b[i] = v->b[i];
      b->d[i] = v->d[i];
    }
    b->A[s - 1][0] = 0.5;
    b->c[s - 1] = 0.5;
    b->b[s - 1] = b->d[s - 1] = 0.0;
  }
  ARKodeButcherTable_Free(v);
  return b;
}

static int erk_set_table(tsg_sim *s) {
  if (s->o.method == TSG_METHOD_VERNER65) {
    ARKodeButcherTable b = verner65_table();
    int flag = b ? ERKStepSetTable(s->mem, b) : -1;
    ARKodeButcherTable_Free(b);
    return flag;
  }
  return ERKStepSetTableNum(s->mem, ARKODE_DORMAND_PRINCE_7_4_5);
}

static int erk_init(tsg_sim *s, double t0, N_Vector atol) {
  s->mem = ERKStepCreate(tsgi_sim_rhs, t0, s->y, s->ctx);
  if (!s->mem) return -1;
  int flag = TSG_SET_ERR_HANDLER(ERKStepSetErrHandlerFn, s->mem, s);
  flag |= ERKStepSetUserData(s->mem, s);
  /* dp45's outputs come from its own dense output (dense.c); ARKODE's interpolant serves
   * the root search and the state at a root. Its degree-5 Hermite form costs two
   * right-hand sides per call at interior points, about 12 per located event, and near
   * the kink those points straddle it; the cubic form uses the step's ends only
   * (docs/numerics.md §4.4, event costs) */
  if (s->o.method == TSG_METHOD_DP45) flag |= ERKStepSetInterpolantDegree(s->mem, 3);
  flag |= erk_set_table(s);
  flag |= ERKStepSVtolerances(s->mem, s->o.rtol, atol);
  flag |= ERKStepSetMaxNumSteps(s->mem, s->o.max_steps);
  if (s->o.min_step > 0) flag |= ERKStepSetMinStep(s->mem, s->o.min_step);
  if (s->nroot > 0) {
    flag |= ERKStepRootInit(s->mem, s->nroot, tsgi_event_roots);
    flag |= ERKStepSetNoInactiveRootWarn(s->mem);
  }
  return flag;
}

/* bdf's linear solver: the dense difference-quotient Jacobian for small models, else
 * SPGMR with CVODE's products Jv and the sparse preconditioner of stiff.c. */
static int bdf_linear_solver(tsg_sim *s) {
  if (s->stiff) {
    s->LS = SUNLinSol_SPGMR(s->y, SUN_PREC_LEFT, BDF_MAXL, s->ctx);
    if (!s->LS) return -1;
    tsgi_stiff_restart(s->stiff);
    int flag = CVodeSetLinearSolver(s->mem, s->LS, NULL);
    return flag | CVodeSetPreconditioner(s->mem, tsgi_stiff_psetup, tsgi_stiff_psolve);
  }
  s->J = SUNDenseMatrix(s->ny, s->ny, s->ctx);
  s->LS = s->J ? SUNLinSol_Dense(s->y, s->J, s->ctx) : NULL;
  if (!s->LS) return -1;
  return CVodeSetLinearSolver(s->mem, s->LS, s->J); /* difference-quotient Jacobian */
}

static int bdf_init(tsg_sim *s, double t0, N_Vector atol) {
  s->mem = CVodeCreate(CV_BDF, s->ctx);
  if (!s->mem) return -1;
  int flag = TSG_SET_ERR_HANDLER(CVodeSetErrHandlerFn, s->mem, s);
  flag |= CVodeInit(s->mem, tsgi_sim_rhs, t0, s->y);
  flag |= CVodeSetUserData(s->mem, s);
  flag |= CVodeSVtolerances(s->mem, s->o.rtol, atol);
  flag |= CVodeSetMaxNumSteps(s->mem, s->o.max_steps);
  if (s->o.min_step > 0) flag |= CVodeSetMinStep(s->mem, s->o.min_step);
  if (bdf_linear_solver(s)) return -1;
  if (s->nroot > 0) {
    flag |= CVodeRootInit(s->mem, s->nroot, tsgi_event_roots);
    flag |= CVodeSetNoInactiveRootWarn(s->mem);
  }
  return flag;
}

static tsg_status integrator_init(tsg_sim *s, double t0) {
  tsgi_dense_restart(s);
  s->fixed_fsal = 0;
  if (tsgi_method_is_fixed(s->o.method)) return TSG_OK;
  N_Vector atol = N_VClone(s->y);
  if (!atol) return TSG_ERR_NOMEM;
  fill_atol(s, atol);
  s->ev_armed = 0;
  int flag = is_erk(s) ? erk_init(s, t0, atol) : bdf_init(s, t0, atol);
  N_VDestroy(atol);
  if (flag) {
    snprintf(s->err, sizeof s->err, "integrator set-up failed: %s",
             s->solver_msg[0] ? s->solver_msg : "out of memory");
    return s->mem ? TSG_ERR_SOLVER : TSG_ERR_NOMEM;
  }
  return TSG_OK;
}

static void integrator_free(tsg_sim *s) {
  if (s->mem) {
    if (is_erk(s))
      ERKStepFree(&s->mem);
    else
      CVodeFree(&s->mem);
  }
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->J) SUNMatDestroy(s->J);
  s->mem = NULL;
  s->LS = NULL;
  s->J = NULL;
}

/* One integrator step; returns its flag and the reached time. */
static int integrator_step(tsg_sim *s, double *tret) {
  double tout = s->o.t_end > s->tn ? s->o.t_end : s->tn + 1.0;
  if (is_erk(s)) return ERKStepEvolve(s->mem, tout, s->y, tret, ARK_ONE_STEP);
  return CVode(s->mem, tout, s->y, tret, CV_ONE_STEP);
}

/* The integrator's counters, read without writing the simulation. */
static void read_counts(const tsg_sim *s, long *steps, long *failed, double *h) {
  long nst = 0, netf = 0, ncf = 0;
  double hl = s->last_h;
  if (s->mem && is_erk(s)) {
    ERKStepGetNumSteps(s->mem, &nst);
    ERKStepGetNumErrTestFails(s->mem, &netf);
    ERKStepGetLastStep(s->mem, &hl);
  } else if (s->mem) {
    CVodeGetNumSteps(s->mem, &nst);
    CVodeGetNumErrTestFails(s->mem, &netf);
    CVodeGetNumNonlinSolvConvFails(s->mem, &ncf);
    CVodeGetLastStep(s->mem, &hl);
  }
  *steps = s->steps_base + nst + s->fixed_steps;
  *failed = s->failed_base + netf + ncf;
  *h = hl;
}

static void integrator_counts(tsg_sim *s) {
  read_counts(s, &s->steps, &s->failed, &s->last_h);
}

/* Restart the integrator at (t, y) after the state was changed in place (projection, a
 * step change of the rest lengths): no allocation. ERK keeps its step size; BDF keeps
 * the step size but restarts at order 1 (its history is of the old right-hand side). */
static tsg_status integrator_reset(tsg_sim *s, double t) {
  tsgi_dense_restart(s);
  s->ev_armed = 0; /* the string roots take their sides again at the restart point */
  s->fixed_fsal = 0;
  if (!s->mem) return TSG_OK;
  integrator_counts(s);
  int flag = 0;
  double h = 0; /* the step the integrator would try next */
  if (is_erk(s))
    ERKStepGetCurrentStep(s->mem, &h);
  else
    CVodeGetCurrentStep(s->mem, &h);
  if (is_erk(s)) {
    if (h > 0) flag |= ERKStepSetInitStep(s->mem, h);
    flag |= ERKStepReset(s->mem, t, s->y);
  } else {
    s->steps_base = s->steps - s->fixed_steps;
    s->failed_base = s->failed;
    if (h > 0) flag |= CVodeSetInitStep(s->mem, h);
    flag |= CVodeReInit(s->mem, t, s->y);
  }
  return flag ? TSG_ERR_SOLVER : TSG_OK;
}

/* Re-create the integrator at (t, y): a fresh integrator has no history, so a run that
 * restarts here and one resumed from a checkpoint of this state take the same steps. */
tsg_status tsgi_sim_restart(tsg_sim *s, double t) {
  integrator_counts(s);
  s->steps_base = s->steps - s->fixed_steps;
  s->failed_base = s->failed;
  s->ev_strings_off = tsgi_event_storm(s, s->steps);
  s->ev_armed = 0;
  integrator_free(s);
  return integrator_init(s, t);
}

/* Drift of bar lengths (max abs, m) and index of the worst bar. */
double tsgi_bar_drift(const tsg_model *m, const double *n, int *worst) {
  double e = 0;
  *worst = 0;
  for (int i = 0; i < m->nb; i++) {
    double b[3];
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    double d = fabs(v3_norm(b) - m->L[i]);
    if (!(d <= e)) {
      e = d;
      *worst = i;
    }
  }
  return e;
}

double tsgi_constraint_drift(const tsg_model *m, const double *n) {
  double e = 0;
  for (int a = 0; a < m->np; a++) {
    const tsg_prow *r = &m->prow[a];
    double v = n[r->plus] - (r->minus >= 0 ? n[r->minus] : 0.0) - r->d;
    e = fmax(e, fabs(v));
  }
  return e;
}

/* Bar i onto its length along its own axis, keeping its centre; the axial rate removed. */
static void project_bar(const tsg_model *m, int i, double *n, double *nd) {
  double *n1 = n + 6 * i, *n2 = n1 + 3, *v1 = nd + 6 * i, *v2 = v1 + 3;
  double b[3], bd[3], r[3], rd[3];
  v3_sub(n2, n1, b);
  v3_sub(v2, v1, bd);
  double l = v3_norm(b), scale = m->L[i] / l;
  double ax = v3_dot(b, bd) / (l * l);
  for (int k = 0; k < 3; k++) {
    r[k] = 0.5 * (n1[k] + n2[k]);
    rd[k] = 0.5 * (v1[k] + v2[k]);
    b[k] *= scale;
    bd[k] -= ax * b[k] / scale;
    n1[k] = r[k] - 0.5 * b[k];
    n2[k] = r[k] + 0.5 * b[k];
    v1[k] = rd[k] - 0.5 * bd[k];
    v2[k] = rd[k] + 0.5 * bd[k];
  }
}

/* Pull the integrator state back onto the bar lengths; pinned classes are re-averaged by
 * the reduction. */
void tsgi_sim_project(tsg_sim *s) {
  const tsg_model *m = s->m;
  double *y = N_VGetArrayPointer(s->y);
  for (int it = 0; it < 3; it++) {
    tsgi_expand(m, y, s->n, 0);
    tsgi_expand(m, y + m->nr, s->nd, 1);
    for (int i = 0; i < m->nb; i++)
      project_bar(m, i, s->n, s->nd);
    tsgi_reduce(m, s->n, y);
    tsgi_reduce(m, s->nd, y + m->nr);
  }
}

static tsg_status check_strains(tsg_sim *s, double t) {
  const tsg_model *m = s->m;
  const double *l0 = s->ctrl ? s->l0_ctrl : s->l0; /* as at the last evaluation */
  for (int k = 0; k < m->ns; k++) {
    if (!(m->s_strain_limit[k] > 0)) continue;
    double sv[3];
    v3_sub(s->n + 3 * m->s_node[2 * k + 1], s->n + 3 * m->s_node[2 * k], sv);
    double strain = (v3_norm(sv) - l0[k]) / l0[k];
    if (strain > m->s_strain_limit[k]) {
      tsgi_sim_fail(s,
                    "at t = %.9g s: string %d (nodes %d-%d) is stretched to strain %.4g, past "
                    "its limit %.4g",
                    t, k + 1, m->strings[k].nodes[0], m->strings[k].nodes[1], strain,
                    m->s_strain_limit[k]);
      return TSG_ERR_DIVERGED;
    }
  }
  return TSG_OK;
}

/* Checks after each step; returns non-OK with the message set. */
tsg_status tsgi_sim_check_step(tsg_sim *s, double t) {
  const tsg_model *m = s->m;
  const double *y = N_VGetArrayPointer(s->y);
  for (int k = 0; k < 2 * m->nr; k++)
    if (!isfinite(y[k])) {
      int c = m->class_coords[m->class_start[k % m->nr]];
      tsgi_sim_fail(s, "at t = %.9g s: the state of node %d became %s", t,
                    m->end_file_node[c / 3] + 1, isnan(y[k]) ? "NaN" : "infinite");
      return TSG_ERR_DIVERGED;
    }
  tsgi_expand(m, y, s->n, 0);
  int worst;
  double e = tsgi_bar_drift(m, s->n, &worst);
  double ce = tsgi_constraint_drift(m, s->n);
  if (e > s->max_bar_err) s->max_bar_err = e;
  if (ce > s->max_con_err) s->max_con_err = ce;
  if (e > s->o.max_drift) {
    tsgi_sim_fail(s,
                  "at t = %.9g s: the length of bar %d drifted by %.3g m (limit %.3g m); "
                  "tighten rtol/atol or use projection",
                  t, worst + 1, e, s->o.max_drift);
    return TSG_ERR_DIVERGED;
  }
  if (ce > s->o.max_drift) {
    tsgi_sim_fail(s, "at t = %.9g s: constraint drift %.3g m exceeds %.3g m", t, ce,
                  s->o.max_drift);
    return TSG_ERR_DIVERGED;
  }
  tsg_status st = check_strains(s, t);
  if (st) return st;
  if (s->first_contact < 0 && m->ground.enabled && tsgi_ground_clearance(m, s->n) < 0)
    s->first_contact = t; /* fallback if the root was not reported (e.g. started below) */
  return TSG_OK;
}

/* The output state yout at time t: full coordinates, rest lengths in force, drifts. One
 * controller call when there is a controller; no right-hand side. */
void tsgi_sim_set_output(tsg_sim *s, double t) {
  const tsg_model *m = s->m;
  const double *y = N_VGetArrayPointer(s->yout);
  s->t = t;
  tsgi_expand(m, y, s->n_out, 0);
  tsgi_expand(m, y + m->nr, s->nd_out, 1);
  memcpy(s->l0_out, s->l0, sizeof(double) * (size_t)m->ns);
  if (s->ctrl && tsgi_sim_controller(s, t, s->n_out, s->nd_out, s->l0_out))
    memcpy(s->l0_out, s->l0, sizeof(double) * (size_t)m->ns);
  int w;
  double e = tsgi_bar_drift(m, s->n_out, &w), ce = tsgi_constraint_drift(m, s->n_out);
  if (e > s->max_bar_err) s->max_bar_err = e;
  if (ce > s->max_con_err) s->max_con_err = ce;
}

/* ---- creation -------------------------------------------------------------------- */

void tsg_sim_destroy(tsg_sim **ps) {
  if (!ps || !*ps) return;
  tsg_sim *s = *ps;
  integrator_free(s);
  tsgi_stiff_destroy(&s->stiff);
  tsgi_fixed_free(s);
  tsgi_dense_free(s);
  if (s->y) N_VDestroy(s->y);
  if (s->yout) N_VDestroy(s->yout);
  if (s->ctx) SUNContext_Free(&s->ctx);
  tsgi_dyn_destroy(&s->dyn);
  free(s->root_info);
  double *arrays[] = {s->n,       s->nd,     s->ndd,     s->n_out, s->nd_out, s->l0,
                      s->l0_ctrl, s->l0_out, s->l0_root, s->fxyz,  s->fvel,   s->ev_side};
  for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
    free(arrays[k]);
  free(s);
  *ps = NULL;
}

static tsg_status alloc_arrays(tsg_sim *s) {
  const tsg_model *m = s->m;
  size_t nc = (size_t)m->ncoord, ns = (size_t)m->ns + 1, nn = 3 * ((size_t)m->n_nodes + 1);
  double **full[] = {&s->n, &s->nd, &s->ndd, &s->n_out, &s->nd_out};
  for (size_t k = 0; k < sizeof full / sizeof full[0]; k++)
    if (!(*full[k] = calloc(nc, sizeof(double)))) return TSG_ERR_NOMEM;
  double **str[] = {&s->l0, &s->l0_ctrl, &s->l0_out, &s->l0_root, &s->ev_side};
  for (size_t k = 0; k < sizeof str / sizeof str[0]; k++) {
    if (!(*str[k] = malloc(sizeof(double) * ns))) return TSG_ERR_NOMEM;
    memcpy(*str[k], m->s_l0, sizeof(double) * (size_t)m->ns);
  }
  s->fxyz = malloc(sizeof(double) * nn);
  s->fvel = malloc(sizeof(double) * nn);
  return s->fxyz && s->fvel ? TSG_OK : TSG_ERR_NOMEM;
}

static tsg_status create_dynamics(tsg_sim *s) {
  const tsg_model *m = s->m;
  tsg_status st = tsgi_dyn_create(m, s->o.solver, &s->dyn);
  if (!st) tsgi_dyn_set_rest_lengths(s->dyn, s->l0);
  if (st == TSG_ERR_TOO_LARGE) {
    double nc2 = (double)m->ncoord * (double)m->ncoord;
    snprintf(s->err, sizeof s->err,
             "the model is too large for the dense %s solver: its %d x %d matrices "
             "would need %.3g GB, more than the 4 GB the dense solvers allow; use "
             "solver: sparse or auto",
             s->o.solver == TSG_SOLVER_PI ? "pi" : "lu", m->ncoord, m->ncoord,
             nc2 * 8.0 * 3 / 1e9); /* as tsgi_dyn_create counts: A, its LU, Π */
  }
  return st;
}

/* bdf's Jacobian: dense up to tsgi_bdf_dense_max_ny state entries, else the sparse
 * preconditioner of stiff.c; either is refused up front when its memory estimate
 * exceeds tsgi_bdf_limit_bytes. */
static tsg_status bdf_setup(tsg_sim *s) {
  if (!is_bdf(s)) return TSG_OK;
  const double limit = tsgi_bdf_limit_bytes;
  double ny = (double)s->ny, bytes = 2.0 * ny * ny * sizeof(double);
  if (s->ny <= tsgi_bdf_dense_max_ny) {
    if (bytes <= limit) return TSG_OK;
    snprintf(s->err, sizeof s->err,
             "the model is too large for bdf: its dense %d x %d Jacobian (and CVODE's saved "
             "copy) would need %.3g GB, more than the %.3g GB bdf allows, and each Jacobian "
             "costs %d right-hand sides; use dp45",
             s->ny, s->ny, bytes / 1e9, limit / 1e9, s->ny);
    return TSG_ERR_TOO_LARGE;
  }
  double sparse = 0;
  tsg_status st = tsgi_stiff_create(s->m, &s->stiff, &sparse);
  sparse += (BDF_MAXL + 8.0) * ny * sizeof(double); /* SPGMR's vectors */
  if (!st && sparse > limit) {
    st = TSG_ERR_TOO_LARGE;
    tsgi_stiff_destroy(&s->stiff);
  }
  if (st == TSG_ERR_TOO_LARGE)
    snprintf(s->err, sizeof s->err,
             "the model is too large for bdf: its sparse %d x %d preconditioner, KLU's "
             "factors and the Krylov vectors would need %.3g GB (a dense Jacobian %.3g GB), "
             "more than the %.3g GB bdf allows; use dp45",
             s->m->nr, s->m->nr, sparse / 1e9, bytes / 1e9, limit / 1e9);
  return st;
}

/* Initial state (eq. 90) and a first evaluation: the constrained system must be solvable. */
static tsg_status initial_state(tsg_sim *s) {
  const tsg_model *m = s->m;
  double *y = N_VGetArrayPointer(s->y);
  tsgi_reduce(m, m->n0, y);
  tsgi_reduce(m, m->v0, y + m->nr);
  for (int k = 0; k < NAUDIT; k++)
    y[2 * m->nr + k] = 0;
  N_VScale(1.0, s->y, s->yout);
  tsgi_expand(m, y, s->n, 0);
  tsgi_expand(m, y + m->nr, s->nd, 1);
  tsg_status st = tsgi_dyn_eval(s->dyn, 0.0, s->n, s->nd, s->ndd, NULL);
  if (st == TSG_ERR_SINGULAR)
    snprintf(s->err, sizeof s->err,
             "the constrained equations of motion are singular at t = 0: the constraints "
             "are redundant with the bar lengths (e.g. one end of a bar fixed and the other held "
             "along the bar)");
  return st;
}

tsg_status tsg_sim_create(const tsg_model *m, const tsg_sim_options *opt, tsg_sim **out, char *err,
                          size_t err_size) {
  if (err && err_size) err[0] = 0;
  if (!m || !out) return TSG_ERR_ARG;
  *out = NULL;
  if (!m->finalized) return TSG_ERR_STATE;
  tsg_sim *s = calloc(1, sizeof *s);
  if (!s) return TSG_ERR_NOMEM;
  s->m = m;
  s->o = opt ? *opt : m->sim;
  s->first_contact = -1;
  s->ny = 2 * m->nr + NAUDIT;
  if (s->o.method == TSG_METHOD_AUTO) s->o.method = tsgi_auto_method(m, &s->o);
  char msg[256];
  const char *bad = tsgi_sim_options_check(&s->o, msg, sizeof msg);
  if (bad) {
    if (err && err_size) snprintf(err, err_size, "invalid simulation option %s: %s", bad, msg);
    free(s);
    return TSG_ERR_ARG;
  }
  if (s->o.method == TSG_METHOD_FEHLBERG78) {
    if (err && err_size)
      snprintf(err, err_size,
               "method fehlberg78 is no longer offered: its error estimate cannot be trusted "
               "(on a tensegrity thrown onto the ground it stopped at the step floor at rtol "
               "1e-8 and 1e-10 and was 2e-5 m off at 1e-12, where dp45 is 3e-11 m off; "
               "docs/numerics.md); use dp45 or verner65");
    free(s);
    return TSG_ERR_ARG;
  }
  tsg_status st = bdf_setup(s);
  if (!st) st = alloc_arrays(s);
  if (!st) st = create_dynamics(s);
  if (!st && SUNContext_Create(TSG_SUN_COMM_NULL, &s->ctx)) st = TSG_ERR_NOMEM;
#if SUNDIALS_VERSION_MAJOR >= 7
  if (!st &&
      (SUNContext_ClearErrHandlers(s->ctx) || SUNContext_PushErrHandler(s->ctx, err_handler, s)))
    st = TSG_ERR_NOMEM;
#endif
  if (!st) {
    s->y = N_VNew_Serial(s->ny, s->ctx);
    s->yout = N_VNew_Serial(s->ny, s->ctx);
    if (!s->y || !s->yout) st = TSG_ERR_NOMEM;
    tsgi_nvec_fast(s->y); /* the integrators' work vectors are clones of s->y */
    tsgi_nvec_fast(s->yout);
  }
  if (!st && tsgi_method_is_fixed(s->o.method)) st = tsgi_fixed_alloc(s);
  if (!st) st = tsgi_dense_alloc(s);
  if (!st) st = initial_state(s);
  if (!st) {
    s->nroot = tsgi_event_count(m);
    s->root_info = calloc((size_t)s->nroot + 1, sizeof(int));
    if (!s->root_info) st = TSG_ERR_NOMEM;
    s->root_active = s->nroot > 0;
    if (m->ground.enabled && !(tsgi_ground_clearance(m, s->n) > 0)) s->first_contact = 0.0;
  }
  if (!st) {
    st = integrator_init(s, 0.0);
  }
  if (!st) tsgi_sim_set_output(s, 0.0);
  if (st) {
    if (err && err_size) snprintf(err, err_size, "%s", s->err[0] ? s->err : tsg_status_string(st));
    tsg_sim_destroy(&s);
    return st;
  }
  *out = s;
  return TSG_OK;
}

/* ---- advancing ------------------------------------------------------------------- */

/* Words the failure of a step (or of a fixed step's right-hand side). */
static tsg_status step_failed(tsg_sim *s, int flag, double tret) {
  integrator_counts(s);
  if (s->ctrl_status <= -1000000)
    tsgi_sim_fail(s,
                  "at t = %.9g s: the controller gave string %d a rest length that is not "
                  "a positive number",
                  s->tn, -s->ctrl_status - 1000000 + 1);
  else if (s->ctrl_status < 0)
    tsgi_sim_fail(s, "at t = %.9g s: the controller stopped the run (it returned %d)", s->tn,
                  s->ctrl_status);
  else if (s->ctrl_status > 0 && !s->mem)
    tsgi_sim_fail(s,
                  "at t = %.9g s: the controller returned %d (recoverable), which a "
                  "fixed-step method cannot retry",
                  s->tn, s->ctrl_status);
  else if (s->rhs_status == TSG_ERR_SINGULAR)
    tsgi_sim_fail(s, "at t = %.9g s: the constrained system became singular", tret);
  else if (s->rhs_status == TSG_ERR_DIVERGED)
    tsgi_sim_fail(s,
                  "at t = %.9g s: the state or acceleration of node %d became non-finite "
                  "(NaN or Inf): the simulation diverged",
                  isfinite(s->bad_time) ? s->bad_time : s->tn, s->bad_node);
  else if (flag == ARK_ERR_FAILURE || flag == CV_ERR_FAILURE)
    tsgi_sim_fail(s,
                  "at t = %.9g s: the step size cannot shrink below its floor %.3g s "
                  "without failing the error test",
                  s->tn, s->o.min_step);
  else
    tsgi_sim_fail(s, "at t = %.9g s: the integrator failed (flag %d): %s", s->tn, flag,
                  s->solver_msg);
  s->failed_status = s->rhs_status ? TSG_ERR_DIVERGED : TSG_ERR_SOLVER;
  return s->failed_status;
}

/* A root was returned: which switches, and the first ground contact. */
static void on_root(tsg_sim *s, double tret) {
  if (is_erk(s))
    ERKStepGetRootInfo(s->mem, s->root_info);
  else
    CVodeGetRootInfo(s->mem, s->root_info);
  tsgi_event_record(s, tret, s->root_info);
}

static tsg_status restart_failed(tsg_sim *s, double t) {
  tsgi_sim_fail(s, "at t = %.9g s: integrator restart failed: %s", t, s->solver_msg);
  s->failed_status = TSG_ERR_SOLVER;
  return s->failed_status;
}

/* Whether the string roots start or stop resting (events.c, event storms). */
static int storm_changed(tsg_sim *s) {
  long steps, failed;
  double h;
  read_counts(s, &steps, &failed, &h);
  const int off = tsgi_event_storm(s, steps);
  if (off == s->ev_strings_off) return 0;
  s->ev_strings_off = off;
  return 1;
}

/* Adaptive steps until the integrator has reached t. */
static tsg_status adaptive_steps(tsg_sim *s, double t) {
  long taken = 0;
  while (s->tn < t) {
    if (++taken > s->o.max_steps) {
      tsgi_sim_fail(s, "at t = %.9g s: more than max_steps = %ld steps to reach t = %g s", s->tn,
                    s->o.max_steps, t);
      return TSG_ERR_SOLVER;
    }
    if (atomic_exchange(&s->interrupt, 0)) { /* reported once; advancing may go on */
      tsgi_sim_fail(s, "interrupted at t = %.9g s", s->tn);
      return TSG_ERR_INTERRUPTED;
    }
    double tret = s->tn;
    tsgi_dense_before_step(s);
    int flag = integrator_step(s, &tret);
    if (flag < 0) return step_failed(s, flag, tret);
    int root = flag == ARK_ROOT_RETURN || flag == CV_ROOT_RETURN;
    if (root) on_root(s, tret);
    if (is_erk(s)) {
      double tcur = tret; /* the step went on past a root: its end */
      if (root) ERKStepGetCurrentTime(s->mem, &tcur);
      tsgi_dense_after_step(s, tcur, root ? tret : tcur);
    }
    tsg_status st = tsgi_sim_check_step(s, tret);
    if (st) {
      s->failed_status = st;
      return st;
    }
    s->tn = tret;
    s->storm_steps += s->ev_strings_off;
    const int storm = storm_changed(s);
    if (root || storm) {
      /* restart at the switch: no step straddles it; outputs up to it come first (and
       * where the string roots rest or wake, their root functions change) */
      if (tret < t && integrator_reset(s, tret)) return restart_failed(s, tret);
      if (tret >= t) s->restart_pending = 1;
    } else if (s->o.project) {
      /* only steps end on the integrator's own history; a projection restarts it */
      if (tret < t) {
        tsgi_sim_project(s);
        if (integrator_reset(s, tret)) return restart_failed(s, tret);
      } else {
        s->project_pending = 1;
      }
    }
  }
  return TSG_OK;
}

/* yout = y(t) from the dense output of the last step. */
static tsg_status interpolate(tsg_sim *s, double t) {
  if (t == s->tn) {
    N_VScale(1.0, s->y, s->yout);
    return TSG_OK;
  }
  if (!tsgi_dense_eval(s, t, N_VGetArrayPointer(s->yout))) return TSG_OK;
  int flag;
  if (is_erk(s)) {
    if (s->dense.on) s->dense.fallbacks++;
    flag = ERKStepGetDky(s->mem, t, 0, s->yout);
  } else {
    flag = CVodeGetDky(s->mem, t, 0, s->yout);
  }
  if (flag) {
    tsgi_sim_fail(s, "at t = %.9g s: interpolation failed (flag %d)", t, flag);
    return TSG_ERR_SOLVER;
  }
  return TSG_OK;
}

static tsg_status advance_to(tsg_sim *s, double t) {
  tsg_status st;
  if (!s->mem) {
    st = tsgi_fixed_advance(s, t);
    if (st == TSG_ERR_SOLVER && (s->rhs_status || s->ctrl_status)) st = step_failed(s, 0, s->tn);
    if (st) {
      s->failed_status = st == TSG_ERR_INTERRUPTED ? TSG_OK : st;
      return st;
    }
    N_VScale(1.0, s->y, s->yout);
  } else {
    st = adaptive_steps(s, t);
    if (!st) st = interpolate(s, t);
    if (st) return st;
  }
  const double *yo = N_VGetArrayPointer(s->yout);
  for (int k = 0; k < 2 * s->m->nr; k++)
    if (!isfinite(yo[k])) {
      tsgi_sim_fail(s, "at t = %.9g s: the interpolated state is not finite", t);
      s->failed_status = TSG_ERR_DIVERGED;
      return s->failed_status;
    }
  tsgi_sim_set_output(s, t);
  if (s->project_pending) tsgi_sim_project(s);
  if (s->project_pending || s->restart_pending) {
    s->project_pending = s->restart_pending = 0;
    if (integrator_reset(s, s->tn)) return restart_failed(s, s->tn);
  }
  return TSG_OK;
}

tsg_status tsg_sim_advance(tsg_sim *s, double t) {
  if (!s) return TSG_ERR_ARG;
  if (s->busy) return reentered(s, "tsg_sim_advance");
  if (s->failed_status) return s->failed_status;
  if (!(t >= s->t) || !isfinite(t)) {
    tsgi_sim_fail(s, "cannot advance from t = %g s to %g s (backwards or not finite)", s->t, t);
    return TSG_ERR_ARG;
  }
  s->busy = 1;
  tsg_status st = advance_to(s, t);
  s->busy = 0;
  return st;
}

tsg_status tsg_sim_step(tsg_sim *s, double dt) {
  if (!s) return TSG_ERR_ARG;
  if (s->busy) return reentered(s, "tsg_sim_step");
  if (!(isfinite(dt) && dt > 0)) {
    tsgi_sim_fail(s, "tsg_sim_step: dt must be a positive number of seconds, got %g", dt);
    return TSG_ERR_ARG;
  }
  if (s->failed_status) return s->failed_status;
  if (!tsgi_method_is_fixed(s->o.method)) return tsg_sim_advance(s, s->t + dt);
  /* exactly one step of dt: the fixed step in force is dt for this call */
  double keep = s->o.fixed_step;
  s->o.fixed_step = dt * (1.0 + 1e-9);
  tsg_status st = tsg_sim_advance(s, s->t + dt);
  s->o.fixed_step = keep;
  return st;
}

/* ---- getters --------------------------------------------------------------------- */

double tsg_sim_time(const tsg_sim *s) {
  return s ? s->t : NAN;
}

const char *tsg_sim_error(const tsg_sim *s) {
  return s ? s->err : "no simulation";
}

void tsg_sim_interrupt(tsg_sim *s) {
  if (s) atomic_store(&s->interrupt, 1); /* lock-free: async-signal-safe */
}

tsg_status tsg_sim_get_state(const tsg_sim *s, double *xyz, double *vel) {
  if (!s) return TSG_ERR_ARG;
  if (s->busy) return TSG_ERR_STATE;
  if (xyz) to_file_nodes(s->m, s->n_out, xyz);
  if (vel) to_file_nodes(s->m, s->nd_out, vel);
  return TSG_OK;
}

/* One evaluation of the dynamics at the output state, with the rest lengths in force. */
static tsg_status eval_output(tsg_sim *s, double *ndd) {
  tsgi_dyn_set_rest_lengths(s->dyn, s->l0_out);
  tsg_status st = tsgi_dyn_eval(s->dyn, s->t, s->n_out, s->nd_out, ndd, NULL);
  tsgi_dyn_set_rest_lengths(s->dyn, s->ctrl ? s->l0_ctrl : s->l0);
  return st;
}

tsg_status tsg_sim_get_accelerations(tsg_sim *s, double *acc) {
  if (!s || !acc) return TSG_ERR_ARG;
  if (s->busy) return reentered(s, "tsg_sim_get_accelerations");
  tsg_status st = eval_output(s, s->ndd);
  if (st) return st;
  to_file_nodes(s->m, s->ndd, acc);
  return TSG_OK;
}

tsg_status tsg_sim_get_constraint_forces(tsg_sim *s, double *tc, int *n) {
  if (!s || !n) return TSG_ERR_ARG;
  if (s->busy) return reentered(s, "tsg_sim_get_constraint_forces");
  *n = s->m->np;
  if (!tc) return TSG_OK;
  tsg_status st = eval_output(s, NULL);
  if (st) return st;
  memcpy(tc, tsgi_dyn_tc(s->dyn), sizeof(double) * (size_t)s->m->np);
  return TSG_OK;
}

tsg_status tsg_sim_get_tensions(const tsg_sim *s, double *tension) {
  if (!s || !tension) return TSG_ERR_ARG;
  if (s->busy) return TSG_ERR_STATE;
  for (int k = 0; k < s->m->ns; k++)
    tension[k] = tsgi_string_tension(s->m, s->l0_out, k, s->n_out, s->nd_out);
  return TSG_OK;
}

tsg_status tsg_sim_get_energy(const tsg_sim *s, tsg_energy *e) {
  if (!s || !e) return TSG_ERR_ARG;
  if (s->busy) return TSG_ERR_STATE;
  const tsg_model *m = s->m;
  double ke = 0;
  for (int i = 0; i < m->nb; i++) {
    const double *v1 = s->nd_out + 6 * i, *v2 = v1 + 3;
    double rd[3], bd[3];
    for (int k = 0; k < 3; k++)
      rd[k] = 0.5 * (v1[k] + v2[k]);
    v3_sub(v2, v1, bd);
    if (m->general_mass) { /* point masses: bar_mass.h */
      const double *n1 = s->n_out + 6 * i;
      double b[3];
      v3_sub(n1 + 3, n1, b);
      tsgi_bar_mass M = tsgi_model_bar_mass(m, i, s->n_out, s->t, 0);
      ke += tsgi_bar_mass_energy(&M, b, 1.0 / v3_dot(b, b), rd, bd);
      continue;
    }
    ke += 0.5 * m->mb[i] * (v3_dot(rd, rd) + v3_dot(bd, bd) / 12.0);
  }
  for (int p = 2 * m->nb; p < m->nn; p++) /* particles */
    ke += 0.5 * m->end_mass[p] * v3_dot(s->nd_out + 3 * p, s->nd_out + 3 * p);
  memset(e, 0, sizeof *e);
  e->kinetic = ke;
  tsgi_potential_energy(m, s->l0_out, s->n_out, &e->strings, &e->gravity, &e->ground, &e->loads);
  e->total = e->kinetic + e->strings + e->gravity + e->ground + e->loads;
  const double *y = N_VGetArrayPointer(s->yout) + 2 * m->nr;
  e->work_damping = y[0];
  e->work_fluid = y[1];
  e->work_ground = y[2];
  e->work_friction = y[3];
  /* fluid books (H4, issue #10 §6): drag dissipation integrated, the rest by difference */
  e->work_fluid_dissipation = y[4];
  e->work_fluid_exchange = y[1] - y[4];
  e->fluid_kinetic = tsgi_fluid_kinetic_energy(m, s->t, s->n_out, s->nd_out);
  return TSG_OK;
}

tsg_status tsg_sim_get_stats(const tsg_sim *s, tsg_stats *st) {
  if (!s || !st) return TSG_ERR_ARG;
  read_counts(s, &st->steps, &st->failed_steps, &st->last_step);
  st->rhs_evals = s->rhs_evals;
  st->max_bar_length_error = s->max_bar_err;
  st->max_constraint_error = s->max_con_err;
  st->first_ground_contact = s->first_contact;
  st->events = s->events;
  st->storm_steps = s->storm_steps;
  return TSG_OK;
}

tsg_status tsg_sim_get_rest_lengths(const tsg_sim *s, double *l0) {
  if (!s || !l0) return TSG_ERR_ARG;
  if (s->busy) return TSG_ERR_STATE;
  memcpy(l0, s->l0_out, sizeof(double) * (size_t)s->m->ns);
  return TSG_OK;
}

/* ---- setters --------------------------------------------------------------------- */

/* File-node positions and velocities into bar-end coordinates (s->n, s->nd). */
static tsg_status gather_state(tsg_sim *s, const double *xyz, const double *vel) {
  const tsg_model *m = s->m;
  for (int k = 0; k < 3 * m->n_nodes; k++)
    if (!isfinite(xyz[k]) || (vel && !isfinite(vel[k]))) {
      tsgi_sim_fail(s, "tsg_sim_set_state: node %d: %s is not finite", k / 3 + 1,
                    isfinite(xyz[k]) ? "the velocity" : "the position");
      return TSG_ERR_ARG;
    }
  for (int e = 0; e < m->nn; e++) {
    int f = m->end_file_node[e];
    memcpy(s->n + 3 * e, xyz + 3 * f, 3 * sizeof(double));
    if (vel)
      memcpy(s->nd + 3 * e, vel + 3 * f, 3 * sizeof(double));
    else
      memset(s->nd + 3 * e, 0, 3 * sizeof(double));
  }
  return TSG_OK;
}

/* Velocities must keep every bar length: the axial rate b·ḃ/l of each bar is refused
 * beyond round-off (naming the bar) and projected out below it. Velocities of fixed
 * coordinates must vanish and pinned ends move together. */
static tsg_status check_velocities(tsg_sim *s) {
  const tsg_model *m = s->m;
  double vmax = 0;
  for (int c = 0; c < m->ncoord; c++)
    vmax = fmax(vmax, fabs(s->nd[c]));
  const double tol = 1e-9 * (vmax > 1.0 ? vmax : 1.0);
  for (int a = 0; a < m->np; a++) {
    const tsg_prow *r = &m->prow[a];
    double v = s->nd[r->plus] - (r->minus >= 0 ? s->nd[r->minus] : 0.0);
    if (fabs(v) > tol) {
      tsgi_sim_fail(s, "tsg_sim_set_state: the velocity of node %d violates %s (%.3g m/s)",
                    m->end_file_node[r->plus / 3] + 1,
                    r->minus >= 0 ? "a pin joining bar ends" : "a fixed coordinate", v);
      return TSG_ERR_ARG;
    }
  }
  for (int i = 0; i < m->nb; i++) {
    double b[3], bd[3];
    v3_sub(s->n + 6 * i + 3, s->n + 6 * i, b);
    v3_sub(s->nd + 6 * i + 3, s->nd + 6 * i, bd);
    double rate = v3_dot(b, bd) / v3_norm(b);
    if (fabs(rate) > tol) {
      tsgi_sim_fail(s,
                    "tsg_sim_set_state: the velocities would stretch bar %d (nodes %d-%d) at "
                    "%.3g m/s; its ends must move with equal velocity components along it",
                    i + 1, m->bars[i].nodes[0], m->bars[i].nodes[1], rate);
      return TSG_ERR_ARG;
    }
  }
  for (int i = 0; i < m->nb; i++)
    project_bar(m, i, s->n, s->nd); /* positions already within 1e-9: round-off only */
  return TSG_OK;
}

tsg_status tsg_sim_set_state(tsg_sim *s, const double *xyz, const double *vel) {
  if (!s || !xyz) return TSG_ERR_ARG;
  if (s->busy) return reentered(s, "tsg_sim_set_state");
  const tsg_model *m = s->m;
  tsg_status st = gather_state(s, xyz, vel);
  if (st) return st;
  int w;
  double scale = 0;
  for (int i = 0; i < m->nb; i++)
    scale = fmax(scale, m->L[i]);
  double e = tsgi_bar_drift(m, s->n, &w);
  if (e > 1e-9 * scale) {
    tsgi_sim_fail(s, "tsg_sim_set_state: bar %d would change length by %.3g m", w + 1, e);
    return TSG_ERR_ARG;
  }
  if (tsgi_constraint_drift(m, s->n) > 1e-9 * scale) {
    tsgi_sim_fail(s, "tsg_sim_set_state: the positions violate the constraints");
    return TSG_ERR_ARG;
  }
  st = check_velocities(s);
  if (st) return st;
  double *y = N_VGetArrayPointer(s->y);
  const double *yo = N_VGetArrayPointer(s->yout);
  memcpy(y + 2 * m->nr, yo + 2 * m->nr, sizeof(double) * NAUDIT); /* works so far */
  tsgi_reduce(m, s->n, y);
  tsgi_reduce(m, s->nd, y + m->nr);
  s->tn = s->t;
  N_VScale(1.0, s->y, s->yout);
  tsgi_sim_set_output(s, s->t);
  if (integrator_reset(s, s->t)) return TSG_ERR_SOLVER;
  return TSG_OK;
}

tsg_status tsg_sim_set_controller(tsg_sim *s, tsg_controller_fn fn, void *user) {
  if (!s) return TSG_ERR_ARG;
  if (s->busy) return reentered(s, "tsg_sim_set_controller");
  s->ctrl = fn;
  s->ctrl_user = user;
  s->ctrl_status = 0;
  tsgi_dyn_set_rest_lengths(s->dyn, fn ? s->l0_ctrl : s->l0);
  tsgi_sim_set_output(s, s->t); /* the controller's lengths at the current state */
  return s->tn == s->t ? integrator_reset(s, s->t) : TSG_OK;
}

tsg_status tsg_sim_set_rest_lengths(tsg_sim *s, const double *l0) {
  if (!s || !l0) return TSG_ERR_ARG;
  if (s->busy) return reentered(s, "tsg_sim_set_rest_lengths");
  for (int k = 0; k < s->m->ns; k++)
    if (!(isfinite(l0[k]) && l0[k] > 0)) {
      tsgi_sim_fail(s, "tsg_sim_set_rest_lengths: string %d: rest length must be > 0 m", k + 1);
      return TSG_ERR_ARG;
    }
  memcpy(s->l0, l0, sizeof(double) * (size_t)s->m->ns);
  /* a step change: continue from the current output state, no allocation */
  N_VScale(1.0, s->yout, s->y);
  s->tn = s->t;
  tsgi_sim_set_output(s, s->t);
  return integrator_reset(s, s->t);
}
