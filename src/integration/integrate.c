/* Time integration of the reduced state with SUNDIALS (the public tsg_sim_* API).
 *
 * Design note. The state is y = [nc; ṅc; W], nc the reduced coordinates of eq. 59 and
 * W four accumulated works (string damping, fluid, ground, friction) for the energy
 * audit, integrated under error control with an absolute tolerance in joules.
 * The integrator runs in one-step mode: after every step the state is checked (finite,
 * bar-length and constraint drift, string strain limits, step-size floor), optionally
 * projected back onto the bar lengths, and outputs are interpolated with the
 * integrator's dense output, so the sampling never changes the steps taken. First
 * ground contact is located by the integrator's root finding on the lowest node.
 */
#include "integration/integrate_impl.h"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <unistd.h>

#include "core/vec3.h"

#define NAUDIT 4

static void sim_fail(tsg_sim *s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sim_fail(tsg_sim *s, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(s->err, sizeof s->err, fmt, ap);
  va_end(ap);
}

/* Integrator messages go into the simulation's error text, never to stderr. */
static void err_handler(int code, const char *module, const char *function, char *msg, void *data) {
  tsg_sim *s = data;
  (void)code;
  snprintf(s->solver_msg, sizeof s->solver_msg, "%s (%s, %s)", msg, function, module);
}

static void to_file_nodes(const tsg_model *m, const double *full, double *out);

/* Actuated strings: rest lengths from the user's controller at (t, s->n, s->nd). */
static int run_controller(tsg_sim *s, double t) {
  const tsg_model *m = s->m;
  to_file_nodes(m, s->n, s->fxyz);
  to_file_nodes(m, s->nd, s->fvel);
  memcpy(s->l0_ctrl, s->l0, sizeof(double) * (size_t)m->ns);
  int rc = s->ctrl(t, s->fxyz, s->fvel, s->l0_ctrl, s->ctrl_user);
  if (rc) {
    s->ctrl_status = rc;
    return rc > 0 ? 1 : -1;
  }
  for (int k = 0; k < m->ns; k++)
    if (!(isfinite(s->l0_ctrl[k]) && s->l0_ctrl[k] > 0)) {
      s->ctrl_status = -(k + 1000000);
      return -1;
    }
  return 0;
}

/* ydot = f(t, y) for the reduced state. */
static int rhs(double t, N_Vector yv, N_Vector ydv, void *data) {
  tsg_sim *s = data;
  const tsg_model *m = s->m;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydv);
  const int nr = m->nr;
  for (int k = 0; k < 2 * nr; k++)
    if (!isfinite(y[k])) {
      int c = m->class_coords[m->class_start[k % nr]];
      s->rhs_status = TSG_ERR_DIVERGED;
      s->bad_node = m->end_file_node[c / 3] + 1;
      s->bad_time = t;
      return -1;
    }
  tsgi_expand(m, y, s->n, 0);
  tsgi_expand(m, y + nr, s->nd, 1);
  memcpy(yd, y + nr, sizeof(double) * (size_t)nr);
  if (s->ctrl) {
    int rc = run_controller(s, t);
    if (rc) return rc;
  }
  tsg_status st = tsgi_dyn_eval(s->dyn, t, s->n, s->nd, NULL, yd + nr);
  s->rhs_evals++;
  if (st) {
    s->rhs_status = st;
    return -1;
  }
  for (int k = 0; k < nr; k++)
    if (!isfinite(yd[nr + k])) {
      int c = m->class_coords[m->class_start[k]];
      s->rhs_status = TSG_ERR_DIVERGED;
      s->bad_node = m->end_file_node[c / 3] + 1;
      s->bad_time = t;
      return -1;
    }
  tsgi_power p = tsgi_dyn_power(s->dyn);
  yd[2 * nr + 0] = p.damping;
  yd[2 * nr + 1] = p.fluid;
  yd[2 * nr + 2] = p.ground;
  yd[2 * nr + 3] = p.friction;
  return 0;
}

/* Root function: clearance of the lowest node above the ground. */
static int ground_root(double t, N_Vector yv, double *g, void *data) {
  tsg_sim *s = data;
  (void)t;
  tsgi_expand(s->m, N_VGetArrayPointer(yv), s->n, 0);
  g[0] = tsgi_ground_clearance(s->m, s->n);
  return 0;
}

static int is_erk(const tsg_sim *s) {
  return s->o.method != TSG_METHOD_BDF;
}

static tsg_status integrator_init(tsg_sim *s, double t0) {
  const int ny = 2 * s->m->nr + NAUDIT;
  N_Vector atol = N_VNew_Serial(ny, s->ctx);
  if (!atol) return TSG_ERR_NOMEM;
  double *a = N_VGetArrayPointer(atol);
  /* works: a tolerance in joules, atol (m) times a force scale (1 N plus the constant
     loads), so that kinks in their integrands (a node leaving a clamped ground) are
     resolved too; a slack string must not change it */
  double fscale = 1.0;
  for (int c = 0; c < s->m->ncoord; c++)
    fscale += fabs(s->m->w[c]);
  for (int k = 0; k < ny; k++)
    a[k] = k < 2 * s->m->nr ? s->o.atol : s->o.atol * fscale;
  int flag = 0;
  if (is_erk(s)) {
    s->mem = ERKStepCreate(rhs, t0, s->y, s->ctx);
    if (!s->mem) {
      N_VDestroy(atol);
      return TSG_ERR_NOMEM;
    }
    ARKODE_ERKTableID tab = s->o.method == TSG_METHOD_VERNER65     ? ARKODE_VERNER_8_5_6
                            : s->o.method == TSG_METHOD_FEHLBERG78 ? ARKODE_FEHLBERG_13_7_8
                                                                   : ARKODE_DORMAND_PRINCE_7_4_5;
    flag |= ERKStepSetErrHandlerFn(s->mem, err_handler, s);
    flag |= ERKStepSetUserData(s->mem, s);
    flag |= ERKStepSetTableNum(s->mem, tab);
    flag |= ERKStepSVtolerances(s->mem, s->o.rtol, atol);
    flag |= ERKStepSetMaxNumSteps(s->mem, s->o.max_steps);
    if (s->o.min_step > 0) flag |= ERKStepSetMinStep(s->mem, s->o.min_step);
    if (s->root_active) {
      int dir = -1;
      flag |= ERKStepRootInit(s->mem, 1, ground_root);
      flag |= ERKStepSetRootDirection(s->mem, &dir);
      flag |= ERKStepSetNoInactiveRootWarn(s->mem);
    }
  } else {
    s->mem = CVodeCreate(CV_BDF, s->ctx);
    if (!s->mem) {
      N_VDestroy(atol);
      return TSG_ERR_NOMEM;
    }
    flag |= CVodeSetErrHandlerFn(s->mem, err_handler, s);
    flag |= CVodeInit(s->mem, rhs, t0, s->y);
    flag |= CVodeSetUserData(s->mem, s);
    flag |= CVodeSVtolerances(s->mem, s->o.rtol, atol);
    flag |= CVodeSetMaxNumSteps(s->mem, s->o.max_steps);
    if (s->o.min_step > 0) flag |= CVodeSetMinStep(s->mem, s->o.min_step);
    s->J = SUNDenseMatrix(ny, ny, s->ctx);
    s->LS = s->J ? SUNLinSol_Dense(s->y, s->J, s->ctx) : NULL;
    if (!s->LS)
      flag = -1;
    else
      flag |= CVodeSetLinearSolver(s->mem, s->LS, s->J); /* difference-quotient Jacobian */
    if (s->root_active) {
      int dir = -1;
      flag |= CVodeRootInit(s->mem, 1, ground_root);
      flag |= CVodeSetRootDirection(s->mem, &dir);
      flag |= CVodeSetNoInactiveRootWarn(s->mem);
    }
  }
  N_VDestroy(atol);
  if (flag) {
    snprintf(s->err, sizeof s->err, "integrator set-up failed: %s", s->solver_msg);
    return TSG_ERR_SOLVER;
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

static int integrator_dky(tsg_sim *s, double t, N_Vector out) {
  if (is_erk(s)) return ERKStepGetDky(s->mem, t, 0, out);
  return CVodeGetDky(s->mem, t, 0, out);
}

static void integrator_counts(tsg_sim *s) {
  long nst = 0, netf = 0, ncf = 0;
  double h = 0;
  if (is_erk(s)) {
    ERKStepGetNumSteps(s->mem, &nst);
    ERKStepGetNumErrTestFails(s->mem, &netf);
    ERKStepGetLastStep(s->mem, &h);
  } else {
    CVodeGetNumSteps(s->mem, &nst);
    CVodeGetNumErrTestFails(s->mem, &netf);
    CVodeGetNumNonlinSolvConvFails(s->mem, &ncf);
    CVodeGetLastStep(s->mem, &h);
  }
  s->steps = s->steps_base + nst;
  s->failed = s->failed_base + netf + ncf;
  s->last_h = h;
}

/* Restart the integrator at (t, y) after the state was changed by a projection. */
static tsg_status integrator_reset(tsg_sim *s, double t) {
  integrator_counts(s);
  int flag;
  if (is_erk(s))
    flag = ERKStepReset(s->mem, t, s->y);
  else {
    s->steps_base = s->steps;
    s->failed_base = s->failed;
    flag = CVodeReInit(s->mem, t, s->y);
  }
  return flag ? TSG_ERR_SOLVER : TSG_OK;
}

/* Re-create the integrator at (t, y): a fresh integrator has no history, so a run that
 * restarts here and one resumed from a checkpoint of this state take the same steps. */
static tsg_status integrator_restart(tsg_sim *s, double t) {
  integrator_counts(s);
  s->steps_base = s->steps;
  s->failed_base = s->failed;
  integrator_free(s);
  return integrator_init(s, t);
}

/* Drift of bar lengths (max abs, m) and index of the worst bar. */
static double bar_drift(const tsg_model *m, const double *n, int *worst) {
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

static double constraint_drift(const tsg_model *m, const double *n) {
  double e = 0;
  for (int a = 0; a < m->np; a++) {
    const tsg_prow *r = &m->prow[a];
    double v = n[r->plus] - (r->minus >= 0 ? n[r->minus] : 0.0) - r->d;
    e = fmax(e, fabs(v));
  }
  return e;
}

/* Pull the state back onto the bar lengths, keeping each bar's centre, and remove the
 * axial relative velocity; pinned classes are re-averaged by the reduction. */
static void project_state(tsg_sim *s) {
  const tsg_model *m = s->m;
  double *y = N_VGetArrayPointer(s->y);
  for (int it = 0; it < 3; it++) {
    tsgi_expand(m, y, s->n, 0);
    tsgi_expand(m, y + m->nr, s->nd, 1);
    for (int i = 0; i < m->nb; i++) {
      double *n1 = s->n + 6 * i, *n2 = n1 + 3, *v1 = s->nd + 6 * i, *v2 = v1 + 3;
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
    tsgi_reduce(m, s->n, y);
    tsgi_reduce(m, s->nd, y + m->nr);
  }
}

/* Checks after each step; returns non-OK with the message set. */
static tsg_status check_step(tsg_sim *s, double t) {
  const tsg_model *m = s->m;
  const double *y = N_VGetArrayPointer(s->y);
  for (int k = 0; k < 2 * m->nr; k++)
    if (!isfinite(y[k])) {
      int c = m->class_coords[m->class_start[k % m->nr]];
      sim_fail(s, "at t = %.9g s: the state of node %d became %s", t, m->end_file_node[c / 3] + 1,
               isnan(y[k]) ? "NaN" : "infinite");
      return TSG_ERR_DIVERGED;
    }
  tsgi_expand(m, y, s->n, 0);
  int worst;
  double e = bar_drift(m, s->n, &worst);
  double ce = constraint_drift(m, s->n);
  if (e > s->max_bar_err) s->max_bar_err = e;
  if (ce > s->max_con_err) s->max_con_err = ce;
  if (e > s->o.max_drift) {
    sim_fail(s,
             "at t = %.9g s: the length of bar %d drifted by %.3g m (limit %.3g m); tighten "
             "rtol/atol or use projection",
             t, worst + 1, e, s->o.max_drift);
    return TSG_ERR_DIVERGED;
  }
  if (ce > s->o.max_drift) {
    sim_fail(s, "at t = %.9g s: constraint drift %.3g m exceeds %.3g m", t, ce, s->o.max_drift);
    return TSG_ERR_DIVERGED;
  }
  for (int k = 0; k < m->ns; k++) {
    if (!(m->s_strain_limit[k] > 0)) continue;
    double sv[3];
    v3_sub(s->n + 3 * m->s_node[2 * k + 1], s->n + 3 * m->s_node[2 * k], sv);
    const double *l0 = s->ctrl ? s->l0_ctrl : s->l0; /* as at the last evaluation */
    double strain = (v3_norm(sv) - l0[k]) / l0[k];
    if (strain > m->s_strain_limit[k]) {
      sim_fail(s,
               "at t = %.9g s: string %d (nodes %d-%d) is stretched to strain %.4g, past "
               "its limit %.4g",
               t, k + 1, m->strings[k].nodes[0], m->strings[k].nodes[1], strain,
               m->s_strain_limit[k]);
      return TSG_ERR_DIVERGED;
    }
  }
  if (s->first_contact < 0 && m->ground.enabled && tsgi_ground_clearance(m, s->n) < 0)
    s->first_contact = t; /* fallback if the root was not reported (e.g. started below) */
  return TSG_OK;
}

/* ---- public API ----------------------------------------------------------------- */

void tsg_sim_destroy(tsg_sim **ps) {
  if (!ps || !*ps) return;
  tsg_sim *s = *ps;
  integrator_free(s);
  if (s->y) N_VDestroy(s->y);
  if (s->yout) N_VDestroy(s->yout);
  if (s->ctx) SUNContext_Free(&s->ctx);
  tsgi_dyn_destroy(&s->dyn);
  free(s->n);
  free(s->nd);
  free(s->ndd);
  free(s->l0);
  free(s->l0_ctrl);
  free(s->fxyz);
  free(s->fvel);
  free(s);
  *ps = NULL;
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
  char msg[256];
  const char *bad = tsgi_sim_options_check(&s->o, msg, sizeof msg);
  if (bad) {
    if (err && err_size) snprintf(err, err_size, "invalid simulation option %s: %s", bad, msg);
    free(s);
    return TSG_ERR_ARG;
  }
  size_t nc = (size_t)m->ncoord;
  s->n = malloc(sizeof(double) * nc);
  s->nd = malloc(sizeof(double) * nc);
  s->ndd = malloc(sizeof(double) * nc);
  s->l0 = malloc(sizeof(double) * ((size_t)m->ns + 1));
  s->l0_ctrl = malloc(sizeof(double) * ((size_t)m->ns + 1));
  s->fxyz = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
  s->fvel = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
  tsg_status st = (s->n && s->nd && s->ndd && s->l0 && s->l0_ctrl && s->fxyz && s->fvel)
                      ? TSG_OK
                      : TSG_ERR_NOMEM;
  if (!st) {
    memcpy(s->l0, m->s_l0, sizeof(double) * (size_t)m->ns);
    memcpy(s->l0_ctrl, m->s_l0, sizeof(double) * (size_t)m->ns);
  }
  if (!st) {
    st = tsgi_dyn_create(m, s->o.solver, &s->dyn);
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
  }
  if (!st && SUNContext_Create(NULL, &s->ctx)) st = TSG_ERR_NOMEM;
  const int ny = 2 * m->nr + NAUDIT;
  if (!st) {
    s->y = N_VNew_Serial(ny, s->ctx);
    s->yout = N_VNew_Serial(ny, s->ctx);
    if (!s->y || !s->yout) st = TSG_ERR_NOMEM;
  }
  if (!st) {
    double *y = N_VGetArrayPointer(s->y);
    tsgi_reduce(m, m->n0, y); /* eq. 90 */
    tsgi_reduce(m, m->v0, y + m->nr);
    for (int k = 0; k < NAUDIT; k++)
      y[2 * m->nr + k] = 0;
    N_VScale(1.0, s->y, s->yout);
    /* the constrained system must be solvable at the start */
    tsgi_expand(m, y, s->n, 0);
    tsgi_expand(m, y + m->nr, s->nd, 1);
    st = tsgi_dyn_eval(s->dyn, 0.0, s->n, s->nd, s->ndd, NULL);
    if (st == TSG_ERR_SINGULAR)
      snprintf(s->err, sizeof s->err,
               "the constrained equations of motion are singular at t = 0: the constraints "
               "are redundant with the bar lengths (e.g. both ends of a bar fixed)");
  }
  if (!st) {
    s->root_active = m->ground.enabled && tsgi_ground_clearance(m, s->n) > 0;
    if (m->ground.enabled && !s->root_active) s->first_contact = 0.0;
    st = integrator_init(s, 0.0);
  }
  if (!st) {
    int w;
    s->max_bar_err = bar_drift(m, s->n, &w);
    s->max_con_err = constraint_drift(m, s->n);
  }
  if (st) {
    if (err && err_size) snprintf(err, err_size, "%s", s->err[0] ? s->err : tsg_status_string(st));
    tsg_sim_destroy(&s);
    return st;
  }
  *out = s;
  return TSG_OK;
}

tsg_status tsg_sim_advance(tsg_sim *s, double t) {
  if (!s) return TSG_ERR_ARG;
  if (s->failed_status) return s->failed_status;
  if (!(t >= s->t)) {
    sim_fail(s, "cannot advance backwards from t = %g s to %g s", s->t, t);
    return TSG_ERR_ARG;
  }
  long taken = 0;
  while (s->tn < t) {
    if (++taken > s->o.max_steps) {
      sim_fail(s, "at t = %.9g s: more than max_steps = %ld steps to reach t = %g s", s->tn,
               s->o.max_steps, t);
      return TSG_ERR_SOLVER;
    }
    if (s->interrupt) {
      sim_fail(s, "interrupted at t = %.9g s", s->tn);
      return TSG_ERR_INTERRUPTED;
    }
    double tret = s->tn;
    int flag = integrator_step(s, &tret);
    if (flag < 0) {
      integrator_counts(s);
      if (s->ctrl_status <= -1000000)
        sim_fail(s,
                 "at t = %.9g s: the controller gave string %d a rest length that is not "
                 "a positive number",
                 s->tn, -s->ctrl_status - 1000000 + 1);
      else if (s->ctrl_status < 0)
        sim_fail(s, "at t = %.9g s: the controller stopped the run (it returned %d)", s->tn,
                 s->ctrl_status);
      else if (s->rhs_status == TSG_ERR_SINGULAR)
        sim_fail(s, "at t = %.9g s: the constrained system became singular", tret);
      else if (s->rhs_status == TSG_ERR_DIVERGED)
        sim_fail(s,
                 "at t = %.9g s: the state or acceleration of node %d became non-finite "
                 "(NaN or Inf): the simulation diverged",
                 isfinite(s->bad_time) ? s->bad_time : s->tn, s->bad_node);
      else if (flag == ARK_ERR_FAILURE || flag == CV_ERR_FAILURE)
        sim_fail(s,
                 "at t = %.9g s: the step size cannot shrink below its floor %.3g s "
                 "without failing the error test",
                 s->tn, s->o.min_step);
      else
        sim_fail(s, "at t = %.9g s: the integrator failed (flag %d): %s", s->tn, flag,
                 s->solver_msg);
      s->failed_status = s->rhs_status ? TSG_ERR_DIVERGED : TSG_ERR_SOLVER;
      return s->failed_status;
    }
    if (flag == ARK_ROOT_RETURN || flag == CV_ROOT_RETURN) {
      if (s->first_contact < 0) s->first_contact = tret;
      /* one contact time is all we report: stop looking for roots */
      if (is_erk(s))
        ERKStepRootInit(s->mem, 0, NULL);
      else
        CVodeRootInit(s->mem, 0, NULL);
      s->root_active = 0;
    }
    tsg_status st = check_step(s, tret);
    if (st) {
      s->failed_status = st;
      return st;
    }
    s->tn = tret;
    if (s->o.project && flag != ARK_ROOT_RETURN && flag != CV_ROOT_RETURN) {
      /* only steps end on the integrator's own history; a projection restarts it */
      if (tret < t) {
        project_state(s);
        if (integrator_reset(s, tret)) {
          sim_fail(s, "at t = %.9g s: integrator restart after projection failed", tret);
          s->failed_status = TSG_ERR_SOLVER;
          return s->failed_status;
        }
      } else {
        s->project_pending = 1;
      }
    }
  }
  if (t == s->tn)
    N_VScale(1.0, s->y, s->yout); /* e.g. t = 0 before any step */
  else {
    int flag = integrator_dky(s, t, s->yout);
    if (flag) {
      sim_fail(s, "at t = %.9g s: interpolation failed (flag %d)", t, flag);
      return TSG_ERR_SOLVER;
    }
  }
  /* the interpolated output must be finite and within the drift bounds too */
  {
    const double *yo = N_VGetArrayPointer(s->yout);
    for (int k = 0; k < 2 * s->m->nr; k++)
      if (!isfinite(yo[k])) {
        sim_fail(s, "at t = %.9g s: the interpolated state is not finite", t);
        s->failed_status = TSG_ERR_DIVERGED;
        return s->failed_status;
      }
  }
  s->t = t;
  tsgi_expand(s->m, N_VGetArrayPointer(s->yout), s->n, 0);
  int w;
  double e = bar_drift(s->m, s->n, &w), ce = constraint_drift(s->m, s->n);
  if (e > s->max_bar_err) s->max_bar_err = e;
  if (ce > s->max_con_err) s->max_con_err = ce;
  if (s->project_pending) {
    project_state(s);
    if (integrator_reset(s, s->tn)) return TSG_ERR_SOLVER;
    s->project_pending = 0;
  }
  return TSG_OK;
}

double tsg_sim_time(const tsg_sim *s) {
  return s ? s->t : NAN;
}

const char *tsg_sim_error(const tsg_sim *s) {
  return s ? s->err : "no simulation";
}

void tsg_sim_interrupt(tsg_sim *s) {
  if (s) s->interrupt = 1;
}

/* Rest lengths at the output state: the controller's (evaluated there) or those set. */
static const double *active_l0(tsg_sim *s) {
  if (!s->ctrl) return s->l0;
  if (run_controller(s, s->t)) return s->l0;
  return s->l0_ctrl;
}

/* Full coordinates and velocities of the output state into s->n, s->nd. */
static void output_full(tsg_sim *s) {
  const double *y = N_VGetArrayPointer(s->yout);
  tsgi_expand(s->m, y, s->n, 0);
  tsgi_expand(s->m, y + s->m->nr, s->nd, 1);
}

/* Bar-end values → file nodes (the first bar end of each; pinned ends coincide). */
static void to_file_nodes(const tsg_model *m, const double *full, double *out) {
  for (int f = 0; f < m->n_nodes; f++) {
    int e = m->fnode_ends[m->fnode_start[f]];
    memcpy(out + 3 * f, full + 3 * e, 3 * sizeof(double));
  }
}

tsg_status tsg_sim_get_state(const tsg_sim *cs, double *xyz, double *vel) {
  if (!cs) return TSG_ERR_ARG;
  tsg_sim *s = (tsg_sim *)cs; /* scratch buffers only */
  output_full(s);
  if (xyz) to_file_nodes(s->m, s->n, xyz);
  if (vel) to_file_nodes(s->m, s->nd, vel);
  return TSG_OK;
}

tsg_status tsg_sim_get_accelerations(tsg_sim *s, double *acc) {
  if (!s || !acc) return TSG_ERR_ARG;
  output_full(s);
  (void)active_l0(s); /* a controller sets the rest lengths of this state */
  tsg_status st = tsgi_dyn_eval(s->dyn, s->t, s->n, s->nd, s->ndd, NULL);
  if (st) return st;
  to_file_nodes(s->m, s->ndd, acc);
  return TSG_OK;
}

tsg_status tsg_sim_get_tensions(tsg_sim *s, double *tension) {
  if (!s || !tension) return TSG_ERR_ARG;
  output_full(s);
  for (int k = 0; k < s->m->ns; k++)
    tension[k] = tsgi_string_tension(s->m, active_l0(s), k, s->n, s->nd);
  return TSG_OK;
}

tsg_status tsg_sim_get_energy(tsg_sim *s, tsg_energy *e) {
  if (!s || !e) return TSG_ERR_ARG;
  const tsg_model *m = s->m;
  output_full(s);
  double ke = 0;
  for (int i = 0; i < m->nb; i++) {
    const double *v1 = s->nd + 6 * i, *v2 = v1 + 3;
    double rd[3], bd[3];
    for (int k = 0; k < 3; k++)
      rd[k] = 0.5 * (v1[k] + v2[k]);
    v3_sub(v2, v1, bd);
    ke += 0.5 * m->mb[i] * (v3_dot(rd, rd) + v3_dot(bd, bd) / 12.0);
  }
  memset(e, 0, sizeof *e);
  e->kinetic = ke;
  tsgi_potential_energy(m, active_l0(s), s->n, &e->strings, &e->gravity, &e->ground, &e->loads);
  e->total = e->kinetic + e->strings + e->gravity + e->ground + e->loads;
  const double *y = N_VGetArrayPointer(s->yout) + 2 * m->nr;
  e->work_damping = y[0];
  e->work_fluid = y[1];
  e->work_ground = y[2];
  e->work_friction = y[3];
  return TSG_OK;
}

tsg_status tsg_sim_get_stats(const tsg_sim *cs, tsg_stats *st) {
  if (!cs || !st) return TSG_ERR_ARG;
  tsg_sim *s = (tsg_sim *)cs;
  integrator_counts(s);
  st->steps = s->steps;
  st->rhs_evals = s->rhs_evals;
  st->failed_steps = s->failed;
  st->max_bar_length_error = s->max_bar_err;
  st->max_constraint_error = s->max_con_err;
  st->first_ground_contact = s->first_contact;
  st->last_step = s->last_h;
  return TSG_OK;
}

tsg_status tsg_sim_set_state(tsg_sim *s, const double *xyz, const double *vel) {
  if (!s || !xyz) return TSG_ERR_ARG;
  const tsg_model *m = s->m;
  for (int e = 0; e < 2 * m->nb; e++) {
    int f = m->end_file_node[e];
    memcpy(s->n + 3 * e, xyz + 3 * f, 3 * sizeof(double));
    if (vel)
      memcpy(s->nd + 3 * e, vel + 3 * f, 3 * sizeof(double));
    else
      memset(s->nd + 3 * e, 0, 3 * sizeof(double));
  }
  for (int k = 0; k < 3 * m->n_nodes; k++)
    if (!isfinite(xyz[k]) || (vel && !isfinite(vel[k]))) {
      sim_fail(s, "tsg_sim_set_state: non-finite value");
      return TSG_ERR_ARG;
    }
  int w;
  double scale = 0;
  for (int i = 0; i < m->nb; i++)
    scale = fmax(scale, m->L[i]);
  double e = bar_drift(m, s->n, &w);
  if (e > 1e-9 * scale) {
    sim_fail(s, "tsg_sim_set_state: bar %d would change length by %.3g m", w + 1, e);
    return TSG_ERR_ARG;
  }
  if (constraint_drift(m, s->n) > 1e-9 * scale) {
    sim_fail(s, "tsg_sim_set_state: the positions violate the constraints");
    return TSG_ERR_ARG;
  }
  double *y = N_VGetArrayPointer(s->y);
  tsgi_reduce(m, s->n, y);
  tsgi_reduce(m, s->nd, y + m->nr);
  s->tn = s->t;
  N_VScale(1.0, s->y, s->yout);
  if (integrator_reset(s, s->t)) return TSG_ERR_SOLVER;
  return TSG_OK;
}

tsg_status tsg_sim_get_constraint_forces(tsg_sim *s, double *tc, int *n) {
  if (!s || !n) return TSG_ERR_ARG;
  *n = s->m->np;
  if (!tc) return TSG_OK;
  output_full(s);
  (void)active_l0(s);
  tsg_status st = tsgi_dyn_eval(s->dyn, s->t, s->n, s->nd, NULL, NULL);
  if (st) return st;
  memcpy(tc, tsgi_dyn_tc(s->dyn), sizeof(double) * (size_t)s->m->np);
  return TSG_OK;
}

/* ---- checkpoints ----------------------------------------------------------------
 * A text file of hexadecimal floats (exact), the model's sizes as a fingerprint, and
 * the counters. Saving restarts the integrator from the saved state so that the saving
 * run and a resumed run compute the same steps from there on. */

#define CKPT_MAGIC "tsgflow-checkpoint/1"

static unsigned long hash_doubles(unsigned long h, const double *v, int n) {
  for (int i = 0; i < n; i++) {
    unsigned char b[sizeof(double)];
    memcpy(b, v + i, sizeof b);
    for (size_t k = 0; k < sizeof b; k++)
      h = (h ^ b[k]) * 1099511628211UL;
  }
  return h;
}

/* The model a checkpoint belongs to: geometry, members, environment. */
static unsigned long model_fingerprint(const tsg_model *m) {
  unsigned long h = 1469598103UL;
  h = hash_doubles(h, m->n0, m->ncoord);
  h = hash_doubles(h, m->mb, m->nb);
  h = hash_doubles(h, m->dia, m->nb);
  h = hash_doubles(h, m->mA, m->nb);
  h = hash_doubles(h, m->s_k, m->ns);
  h = hash_doubles(h, m->s_mu, m->ns);
  h = hash_doubles(h, m->s_l0, m->ns);
  h = hash_doubles(h, m->w, m->ncoord);
  double env[8] = {m->fluid.enabled ? m->fluid.density : 0,
                   m->fluid.viscosity,
                   m->fluid.velocity[0],
                   m->fluid.velocity[1],
                   m->fluid.velocity[2],
                   m->ground.enabled ? m->ground.stiffness : 0,
                   m->ground.damping,
                   m->ground.height};
  h = hash_doubles(h, env, 8);
  return h ^ (unsigned long)m->nr ^ ((unsigned long)m->ns << 20);
}

tsg_status tsg_sim_save(tsg_sim *s, const char *path) {
  if (!s || !path) return TSG_ERR_ARG;
  char tmp[4096];
  if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp) return TSG_ERR_ARG;
  FILE *f = fopen(tmp, "w");
  if (!f) {
    sim_fail(s, "cannot write checkpoint %s", tmp);
    return TSG_ERR_IO;
  }
  integrator_counts(s);
  const int ny = 2 * s->m->nr + NAUDIT;
  const double *y = N_VGetArrayPointer(s->yout);
  fprintf(f, "%s\nfingerprint %lu\nny %d\nt %a\n", CKPT_MAGIC, model_fingerprint(s->m), ny, s->t);
  fprintf(f, "counts %ld %ld %ld\nerrors %a %a %a\nroot %d\n", s->steps, s->rhs_evals, s->failed,
          s->max_bar_err, s->max_con_err, s->first_contact, s->root_active);
  for (int k = 0; k < ny; k++)
    fprintf(f, "%a\n", y[k]);
  fputs("end\n", f);
  int bad = ferror(f) != 0;
  bad |= fflush(f) != 0;
  bad |= fsync(fileno(f)) != 0;
  bad |= fclose(f) != 0;
  if (bad || rename(tmp, path)) {
    remove(tmp);
    sim_fail(s, "cannot write checkpoint %s", path);
    return TSG_ERR_IO;
  }
  /* restart from exactly what was saved */
  N_VScale(1.0, s->yout, s->y);
  s->tn = s->t;
  return integrator_restart(s, s->t);
}

tsg_status tsg_sim_restore(tsg_sim *s, const char *path) {
  if (!s || !path) return TSG_ERR_ARG;
  FILE *f = fopen(path, "r");
  if (!f) {
    sim_fail(s, "cannot read checkpoint %s", path);
    return TSG_ERR_IO;
  }
  char magic[64] = {0};
  unsigned long fp = 0;
  int ny = 0, root = 0;
  double t = 0, e1 = 0, e2 = 0, e3 = 0;
  long c1 = 0, c2 = 0, c3 = 0;
  tsg_status st = TSG_OK;
  if (fscanf(f, "%63s fingerprint %lu ny %d t %la counts %ld %ld %ld errors %la %la %la root %d",
             magic, &fp, &ny, &t, &c1, &c2, &c3, &e1, &e2, &e3, &root) != 11 ||
      strcmp(magic, CKPT_MAGIC))
    st = TSG_ERR_INPUT;
  else if (fp != model_fingerprint(s->m) || ny != 2 * s->m->nr + NAUDIT)
    st = TSG_ERR_INPUT;
  double *y = N_VGetArrayPointer(s->y);
  for (int k = 0; k < ny && !st; k++)
    if (fscanf(f, "%la", &y[k]) != 1 || !isfinite(y[k])) st = TSG_ERR_INPUT;
  char end[8] = {0};
  if (!st && (fscanf(f, "%7s", end) != 1 || strcmp(end, "end"))) st = TSG_ERR_INPUT;
  fclose(f);
  if (st) {
    sim_fail(s, "%s is not a checkpoint of this model (or is damaged)", path);
    return st;
  }
  s->t = s->tn = t;
  N_VScale(1.0, s->y, s->yout);
  s->rhs_evals = c2;
  s->max_bar_err = e1;
  s->max_con_err = e2;
  s->first_contact = e3;
  s->failed_status = TSG_OK;
  s->rhs_status = TSG_OK;
  s->ctrl_status = 0;
  s->interrupt = 0;
  s->project_pending = 0;
  s->root_active = root;
  integrator_free(s);
  tsg_status rs = integrator_init(s, t);
  s->steps_base = c1; /* the fresh integrator counts from zero */
  s->failed_base = c3;
  return rs;
}

tsg_status tsg_sim_set_controller(tsg_sim *s, tsg_controller_fn fn, void *user) {
  if (!s) return TSG_ERR_ARG;
  s->ctrl = fn;
  s->ctrl_user = user;
  s->ctrl_status = 0;
  tsgi_dyn_set_rest_lengths(s->dyn, fn ? s->l0_ctrl : s->l0);
  return TSG_OK;
}

tsg_status tsg_sim_set_rest_lengths(tsg_sim *s, const double *l0) {
  if (!s || !l0) return TSG_ERR_ARG;
  for (int k = 0; k < s->m->ns; k++)
    if (!(isfinite(l0[k]) && l0[k] > 0)) {
      sim_fail(s, "tsg_sim_set_rest_lengths: string %d: rest length must be > 0 m", k + 1);
      return TSG_ERR_ARG;
    }
  memcpy(s->l0, l0, sizeof(double) * (size_t)s->m->ns);
  /* a step change: restart from the current output state */
  N_VScale(1.0, s->yout, s->y);
  s->tn = s->t;
  return integrator_restart(s, s->t);
}

tsg_status tsg_sim_get_rest_lengths(const tsg_sim *s, double *l0) {
  if (!s || !l0) return TSG_ERR_ARG;
  memcpy(l0, s->l0, sizeof(double) * (size_t)s->m->ns);
  return TSG_OK;
}
