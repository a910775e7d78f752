/* tsg_equilibrium: the static equilibrium of a model by a damped Newton method on the
 * reduced coordinates with bar-length multipliers (src/statics/newton.c), or, with
 * update_rest_lengths, the rest lengths that make the given geometry an equilibrium.
 *
 * Newton: x ← x + α dx with J dx = −R, the step limited to a fifth of the longest bar per
 * iteration, α halved until the merit Σ (R_q/F)² + Σ (R_λ/L)² decreases (Armijo, 1e-4).
 * A step that finds no descent switches to pseudo-transient continuation (a shift τ I on
 * the force rows, the step of an overdamped motion), which leaves Newton again as τ → 0.
 * Converged when every generalised force is below tolerance × F and every bar length is
 * within 1e-12 L, F the force scale of the model: the largest of the constant forces, the
 * initial string tensions and the force of a 0.1 % strain of the stiffest string. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/errbuf.h"
#include "core/vec3.h"
#include "forces/forces.h"
#include "statics/statics_impl.h"

tsg_equilibrium_options tsg_default_equilibrium_options(void) {
  tsg_equilibrium_options o = {100, 1e-10, 0};
  return o;
}

void tsg_equilibrium_result_free(tsg_equilibrium_result *r) {
  if (!r) return;
  free(r->xyz);
  free(r->rest_lengths);
  free(r->tensions);
  free(r->bar_forces);
  memset(r, 0, sizeof *r);
}

static double max_bar(const tsg_model *m) {
  double L = 0;
  for (int i = 0; i < m->nb; i++)
    L = fmax(L, m->L[i]);
  return L;
}

/* The force scale F of the tolerance. */
static double force_scale(const tsg_model *m, const double *l0, const double *n) {
  double F = 0, kmax = 0;
  size_t nc = (size_t)m->ncoord;
  double *f = malloc(sizeof(double) * nc);
  if (f) {
    tsgs_external_forces(m, n, 1, f);
    for (size_t c = 0; c < nc; c++)
      F = fmax(F, fabs(f[c]));
    free(f);
  }
  double *zero = calloc(nc, sizeof(double));
  for (int s = 0; s < m->ns && zero; s++) {
    F = fmax(F, tsgi_string_tension(m, l0, s, n, zero));
    kmax = fmax(kmax, m->s_k[s]);
  }
  free(zero);
  F = fmax(F, 1e-3 * kmax * max_bar(m));
  return F > 0 ? F : 1.0;
}

double tsgs_balance(const tsg_model *m, const double *n, const double *t0, double *t) {
  const int nm = tsgs_members(m), nr = m->nr;
  if ((double)nr * nm > 2e7) return -1;
  int ld = nr > nm ? nr : nm;
  double *A = malloc(sizeof(double) * ((size_t)nr * (size_t)nm + 1)),
         *len = malloc(sizeof(double) * (size_t)(nm + 1));
  double *A2 = malloc(sizeof(double) * ((size_t)nr * (size_t)nm + 1)),
         *r = calloc((size_t)ld + 1, sizeof(double));
  double *f = malloc(sizeof(double) * (size_t)m->ncoord),
         *fr = malloc(sizeof(double) * (size_t)(nr + 1));
  double *sv = malloc(sizeof(double) * (size_t)(ld + 1)), res = -1;
  if (!A || !len || !A2 || !r || !f || !fr || !sv || tsgs_eq_matrix(m, n, A, len)) goto done;
  tsgs_external_forces(m, n, 1, f);
  tsgs_reduce(m, f, fr);
  for (int i = 0; i < nr; i++) {
    double s = -fr[i];
    for (int j = 0; j < nm && t0; j++)
      s -= A[(size_t)j * (size_t)nr + (size_t)i] * t0[j];
    r[i] = s;
  }
  for (int j = 0; j < nm; j++) {
    double wj = tsgs_is_string(m, j) ? 1.0 : 1e3; /* W⁻¹: bars weigh 1e-3 */
    for (int i = 0; i < nr; i++)
      A2[(size_t)j * (size_t)nr + (size_t)i] = A[(size_t)j * (size_t)nr + (size_t)i] * wj;
  }
  lapack_int rank = 0;
  if (nr > 0 && LAPACKE_dgelsd(LAPACK_COL_MAJOR, nr, nm, 1, A2, nr, r, ld, sv, 1e-12, &rank))
    goto done;
  for (int j = 0; j < nm; j++)
    t[j] = (t0 ? t0[j] : 0.0) + (tsgs_is_string(m, j) ? 1.0 : 1e3) * (nr > 0 ? r[j] : 0.0);
  res = 0;
  for (int i = 0; i < nr; i++) {
    double s = fr[i];
    for (int j = 0; j < nm; j++)
      s += A[(size_t)j * (size_t)nr + (size_t)i] * t[j];
    res = fmax(res, fabs(s));
  }
done:
  free(A);
  free(len);
  free(A2);
  free(r);
  free(f);
  free(fr);
  free(sv);
  return res;
}

/* Initial multipliers: least squares of R_q(q0, λ) = 0 over λ. */
static void initial_lambda(tsgs_newton *w, const tsg_model *m, double *x) {
  const int nr = m->nr, nb = m->nb;
  memset(x + nr, 0, sizeof(double) * (size_t)nb);
  if ((double)nr * nb > 1e7 || nr == 0 || nb == 0) return;
  int ld = nr > nb ? nr : nb;
  double *R = malloc(sizeof(double) * (size_t)(nr + nb)),
         *n = malloc(sizeof(double) * (size_t)m->ncoord);
  double *G = calloc((size_t)nr * (size_t)nb, sizeof(double)),
         *g = malloc(sizeof(double) * (size_t)m->ncoord);
  double *rhs = calloc((size_t)ld, sizeof(double)), *sv = malloc(sizeof(double) * (size_t)ld);
  if (R && n && G && g && rhs && sv) {
    tsgs_newton_residual(w, x, R, n);
    for (int i = 0; i < nb; i++) {
      memset(g, 0, sizeof(double) * (size_t)m->ncoord);
      for (int k = 0; k < 3; k++) {
        double b = n[6 * i + 3 + k] - n[6 * i + k];
        g[6 * i + k] = -b;
        g[6 * i + 3 + k] = b;
      }
      tsgs_reduce(m, g, G + (size_t)i * (size_t)nr);
    }
    for (int i = 0; i < nr; i++)
      rhs[i] = -R[i];
    lapack_int rank = 0;
    if (!LAPACKE_dgelsd(LAPACK_COL_MAJOR, nr, nb, 1, G, nr, rhs, ld, sv, 1e-12, &rank))
      memcpy(x + nr, rhs, sizeof(double) * (size_t)nb);
  }
  free(R);
  free(n);
  free(G);
  free(g);
  free(rhs);
  free(sv);
}

double tsgs_static_residual(const tsg_model *m, const double *n) {
  tsgs_newton *w = NULL;
  int N = m->nr + m->nb;
  double *x = malloc(sizeof(double) * ((size_t)N + 1)),
         *R = malloc(sizeof(double) * ((size_t)N + 1));
  double res = NAN;
  if (x && R && !tsgs_newton_create(m, NULL, &w)) {
    tsgs_reduce(m, n, x);
    initial_lambda(w, m, x);
    tsgs_newton_residual(w, x, R, NULL);
    res = 0;
    for (int i = 0; i < m->nr; i++)
      res = fmax(res, fabs(R[i]));
  }
  tsgs_newton_destroy(&w);
  free(x);
  free(R);
  return res;
}

typedef struct {
  const tsg_model *m;
  tsgs_newton *w;
  int N, nr;
  double F, L;
  double *x, *R, *dx, *xt, *Rt;
} solver;

static double merit(const solver *s, const double *R) {
  double phi = 0;
  for (int i = 0; i < s->N; i++) {
    double v = R[i] / (i < s->nr ? s->F : s->L);
    phi += v * v;
  }
  return phi;
}

static int converged(const solver *s, const double *R, double tol, double *res) {
  double rq = 0, rl = 0;
  for (int i = 0; i < s->nr; i++)
    rq = fmax(rq, fabs(R[i]));
  for (int i = s->nr; i < s->N; i++)
    rl = fmax(rl, fabs(R[i]));
  *res = rq;
  return rq <= tol * s->F && rl <= 1e-12 * s->L;
}

/* One damped Newton iteration with shift tau (0: plain Newton); returns 0 ok, 1 stalled,
   or −status. */
static int iterate(solver *s, double tau, int *singular) {
  tsg_status st = tsgs_newton_step(s->w, s->x, s->R, tau, s->dx, singular);
  if (st) return -(int)st;
  double big = 0;
  for (int i = 0; i < s->nr; i++)
    big = fmax(big, fabs(s->dx[i]));
  double limit = 0.2 * s->L, alpha = big > limit ? limit / big : 1.0;
  double phi0 = merit(s, s->R);
  for (; alpha > 1e-10; alpha *= 0.5) {
    for (int i = 0; i < s->N; i++)
      s->xt[i] = s->x[i] + alpha * s->dx[i];
    tsgs_newton_residual(s->w, s->xt, s->Rt, NULL);
    if (merit(s, s->Rt) <= (1 - 1e-4 * alpha) * phi0) {
      memcpy(s->x, s->xt, sizeof(double) * (size_t)s->N);
      memcpy(s->R, s->Rt, sizeof(double) * (size_t)s->N);
      return 0;
    }
  }
  return 1;
}

/* One pseudo-transient continuation step with shift tau: taken without a line search (the
   shift keeps it short), limited to a fifth of the longest bar. */
static int ptc_step(solver *s, double tau, int *singular) {
  tsg_status st = tsgs_newton_step(s->w, s->x, s->R, tau, s->dx, singular);
  if (st) return -(int)st;
  double big = 0;
  for (int i = 0; i < s->nr; i++)
    big = fmax(big, fabs(s->dx[i]));
  double limit = 0.2 * s->L, alpha = big > limit ? limit / big : 1.0;
  for (int i = 0; i < s->N; i++)
    s->x[i] += alpha * s->dx[i];
  tsgs_newton_residual(s->w, s->x, s->R, NULL);
  return isfinite(merit(s, s->R)) ? 0 : 1;
}

/* Newton's iteration, falling back to pseudo-transient continuation when a step finds no
   descent (a singular or indefinite tangent: slack strings, a start far from the
   equilibrium): the shift τ starts where the step R/τ is a tenth of the longest bar and
   follows the residual (switched evolution relaxation, τ ← τ |R_new|/|R_old|); plain Newton
   resumes when τ falls below 1e-8 F/L. */
static int iterate_ptc(solver *s, double *tau, int *singular) {
  const double k0 = s->F / s->L;
  if (*tau == 0) {
    int rc = iterate(s, 0.0, singular);
    if (rc <= 0) return rc;
    double rq = 0;
    for (int i = 0; i < s->nr; i++)
      rq = fmax(rq, fabs(s->R[i]));
    *tau = fmax(rq / (0.1 * s->L), 1e-6 * k0);
  }
  double before = sqrt(merit(s, s->R));
  int sing = 0, rc = ptc_step(s, *tau, &sing);
  if (rc) return rc;
  *tau *= fmin(sqrt(merit(s, s->R)) / before, 10.0);
  if (*tau < 1e-8 * k0) *tau = 0;
  return 0;
}

/* Why Newton failed, at the last state n. */
static void diagnose(const tsg_model *m, const double *n, double F, int singular, char *why,
                     size_t nwhy) {
  const int nm = tsgs_members(m);
  double *t = malloc(sizeof(double) * (size_t)(nm + 1));
  double res = t ? tsgs_balance(m, n, NULL, t) : -1;
  if (res >= 0 && res <= 1e-6 * F) {
    int worst = -1;
    for (int s = 0; s < m->ns; s++)
      if (t[s] < -1e-9 * F && (worst < 0 || t[s] < t[worst])) worst = s;
    if (worst >= 0) {
      snprintf(why, nwhy,
               "string %d (nodes %d-%d) would have to push (tension %.3g N) to hold the loads",
               worst + 1, m->strings[worst].nodes[0], m->strings[worst].nodes[1], t[worst]);
      free(t);
      return;
    }
  }
  free(t);
  if (singular || (res > 1e-6 * F))
    snprintf(why, nwhy,
             "a mechanism: the loads push along a motion that no string or support resists "
             "(the tangent stiffness is singular)");
  else
    snprintf(why, nwhy, "the Newton iteration stalled (no descent along its step)");
}

static void fill_result(const tsg_model *m, const double *l0, const double *n, const double *x,
                        tsg_equilibrium_result *r) {
  double *zero = calloc((size_t)m->ncoord, sizeof(double));
  tsgs_nodes_from_full(m, n, r->xyz);
  r->slack = 0;
  for (int s = 0; s < m->ns; s++) {
    r->rest_lengths[s] = l0[s];
    r->tensions[s] = zero ? tsgi_string_tension(m, l0, s, n, zero) : NAN;
    r->slack += !(r->tensions[s] > 0);
  }
  for (int i = 0; i < m->nb; i++)
    r->bar_forces[i] = x[m->nr + i] * m->L[i];
  r->max_move = 0;
  for (int f = 0; f < m->n_nodes; f++) {
    double d[3];
    v3_sub(r->xyz + 3 * f, m->node_xyz + 3 * f, d);
    r->max_move = fmax(r->max_move, v3_norm(d));
  }
  free(zero);
}

static tsg_status newton_solve(const tsg_model *m, const tsg_equilibrium_options *o,
                               tsg_equilibrium_result *r, char *err, size_t err_size) {
  solver s = {m, NULL, m->nr + m->nb, m->nr, 0, max_bar(m), NULL, NULL, NULL, NULL, NULL};
  size_t N = (size_t)s.N + 1;
  s.x = malloc(sizeof(double) * N);
  s.R = malloc(sizeof(double) * N);
  s.dx = malloc(sizeof(double) * N);
  s.xt = malloc(sizeof(double) * N);
  s.Rt = malloc(sizeof(double) * N);
  double *n = malloc(sizeof(double) * (size_t)m->ncoord);
  tsg_status st = (!s.x || !s.R || !s.dx || !s.xt || !s.Rt || !n)
                      ? TSG_ERR_NOMEM
                      : tsgs_newton_create(m, NULL, &s.w);
  int it = 0, singular = 0, done = 0, stalled = 0;
  double res = 0;
  if (!st) {
    tsgs_reduce(m, m->n0, s.x);
    initial_lambda(s.w, m, s.x);
    s.F = force_scale(m, m->s_l0, m->n0);
    tsgs_newton_residual(s.w, s.x, s.R, NULL);
    double tau = 0;
    for (; !(done = converged(&s, s.R, o->tolerance, &res)) && it < o->max_iterations; it++) {
      int rc = iterate_ptc(&s, &tau, &singular);
      if (rc < 0) st = (tsg_status)(-rc);
      if (rc) {
        stalled = rc > 0;
        break;
      }
    }
  }
  if (!st) {
    tsgs_newton_residual(s.w, s.x, s.R, n);
    converged(&s, s.R, o->tolerance, &res);
    fill_result(m, m->s_l0, n, s.x, r);
    r->residual = res;
    r->force_scale = s.F;
    r->iterations = it;
    if (!done) {
      char why[256];
      diagnose(m, n, s.F, singular, why, sizeof why);
      st = tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                     "no equilibrium found: residual %.3g N after %d iterations%s: %s", res, it,
                     stalled ? " (line search failed)" : "", why);
    }
  } else if (st == TSG_ERR_TOO_LARGE) {
    tsgi_errf(err, err_size, st,
              "equilibrium: the tangent is singular and too large for the "
              "dense least-squares fallback");
  } else {
    tsgi_errf(err, err_size, st, "equilibrium: %s", tsg_status_string(st));
  }
  tsgs_newton_destroy(&s.w);
  free(s.x);
  free(s.R);
  free(s.dx);
  free(s.xt);
  free(s.Rt);
  free(n);
  return st;
}

/* Self-stress states of the given geometry (−1 if unknown); *feasible if one is. */
static int self_stress_states(const tsg_model *m, int *feasible) {
  tsg_prestress_result p;
  *feasible = 0;
  if (tsg_prestress(m, NULL, NULL, &p, NULL, 0)) return -1;
  int s = p.self_stress_states;
  *feasible = p.feasible;
  tsg_prestress_result_free(&p);
  return s;
}

/* Why string s cannot keep tension t (t below tol: rounding or a push) in the given
   geometry, and whether the cause is that the geometry has no (feasible) self-stress. */
static void rest_why(const tsg_model *m, int s, double t, double tol, char *why, size_t n) {
  int feasible, states = self_stress_states(m, &feasible);
  int k = fabs(t) <= tol
              ? snprintf(why, n,
                         "string %d (nodes %d-%d) would be slack (tension %.3g N: zero to "
                         "rounding, below %.3g N)",
                         s + 1, m->strings[s].nodes[0], m->strings[s].nodes[1], t, tol)
              : snprintf(why, n, "string %d (nodes %d-%d) would have to push (tension %.3g N)",
                         s + 1, m->strings[s].nodes[0], m->strings[s].nodes[1], t);
  size_t used = k > 0 && (size_t)k < n ? (size_t)k : n;
  if (states == 0)
    snprintf(why + used, n - used,
             ": no self-stress exists at this geometry (the equilibrium matrix has full column "
             "rank), so no rest lengths can prestress it (try tsgflow formfind)");
  else if (states > 0 && !feasible)
    snprintf(why + used, n - used,
             ": none of the %d self-stress states of this geometry has every string in tension "
             "and every bar in compression",
             states);
}

/* The rest lengths that hold the given geometry: member tensions balancing the loads,
   closest to the present ones; l0 = l − t/k. A tension at or below 1e-9 × the force scale
   of the model is a slack string (rounding of a zero tension), not a prestress. */
static tsg_status rest_update(const tsg_model *m, tsg_equilibrium_result *r, char *err,
                              size_t err_size) {
  const int nm = tsgs_members(m);
  double *t0 = calloc((size_t)nm + 1, sizeof(double)),
         *t = malloc(sizeof(double) * (size_t)(nm + 1));
  double *zero = calloc((size_t)m->ncoord, sizeof(double)),
         *x = calloc((size_t)(m->nr + m->nb) + 1, sizeof(double));
  tsg_status st = TSG_OK;
  if (!t0 || !t || !zero || !x) st = tsgi_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
  double F = st ? 1 : force_scale(m, m->s_l0, m->n0), res = -1;
  if (!st) {
    for (int s = 0; s < m->ns; s++)
      t0[s] = tsgi_string_tension(m, NULL, s, m->n0, zero);
    res = tsgs_balance(m, m->n0, t0, t);
    if (res < 0) st = tsgi_errf(err, err_size, TSG_ERR_TOO_LARGE, "equilibrium: model too large");
  }
  if (!st && res > 1e-9 * F)
    st = tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                   "no equilibrium found: residual %.3g N after 0 iterations: no member forces "
                   "balance the loads in the given geometry (a mechanism)",
                   res);
  for (int s = 0; s < m->ns && !st; s++) {
    int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    double d[3];
    v3_sub(m->n0 + 3 * b, m->n0 + 3 * a, d);
    double l0 = v3_norm(d) - t[s] / m->s_k[s];
    char why[512];
    if (!(t[s] > 1e-9 * F))
      rest_why(m, s, t[s], 1e-9 * F, why, sizeof why);
    else if (!(l0 > 0))
      snprintf(why, sizeof why,
               "string %d (nodes %d-%d) would need a negative rest length (tension %.3g N)", s + 1,
               m->strings[s].nodes[0], m->strings[s].nodes[1], t[s]);
    if (!(t[s] > 1e-9 * F) || !(l0 > 0))
      st = tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                     "no equilibrium found: residual %.3g N after 0 iterations: %s", res, why);
    r->rest_lengths[s] = l0;
  }
  if (!st) {
    for (int i = 0; i < m->nb; i++)
      x[m->nr + i] = -t[m->ns + i] / m->L[i];
    fill_result(m, r->rest_lengths, m->n0, x, r);
    r->residual = res;
    r->force_scale = F;
  }
  free(t0);
  free(t);
  free(zero);
  free(x);
  return st;
}

tsg_status tsg_equilibrium(const tsg_model *m, const tsg_equilibrium_options *o,
                           tsg_equilibrium_result *r, char *err, size_t err_size) {
  if (!m || !r) return tsgi_errf(err, err_size, TSG_ERR_ARG, "equilibrium: no model or result");
  memset(r, 0, sizeof *r);
  if (!m->finalized)
    return tsgi_errf(err, err_size, TSG_ERR_STATE, "equilibrium: model not finalised");
  tsg_equilibrium_options opt = o ? *o : tsg_default_equilibrium_options();
  if (opt.max_iterations < 1 || !(opt.tolerance > 0 && opt.tolerance < 1))
    return tsgi_errf(err, err_size, TSG_ERR_ARG,
                     "equilibrium: max_iterations must be >= 1 and tolerance in (0, 1)");
  if (m->fluid.enabled && m->fluid.flow == TSG_FLOW_WAVE)
    return tsgi_errf(err, err_size, TSG_ERR_INPUT,
                     "equilibrium: a wave field changes in time: the model has no static "
                     "equilibrium (use a uniform or sheared current)");
  r->nodes = m->n_nodes;
  r->strings = m->ns;
  r->bars = m->nb;
  r->xyz = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
  r->rest_lengths = malloc(sizeof(double) * ((size_t)m->ns + 1));
  r->tensions = malloc(sizeof(double) * ((size_t)m->ns + 1));
  r->bar_forces = malloc(sizeof(double) * ((size_t)m->nb + 1));
  if (!r->xyz || !r->rest_lengths || !r->tensions || !r->bar_forces) {
    tsg_equilibrium_result_free(r);
    return tsgi_errf(err, err_size, TSG_ERR_NOMEM, "equilibrium: out of memory");
  }
  return opt.update_rest_lengths ? rest_update(m, r, err, err_size)
                                 : newton_solve(m, &opt, r, err, err_size);
}
