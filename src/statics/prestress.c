/* Self-stress analysis (tsg_prestress): the equilibrium matrix, its SVD, the counts of
 * self-stress states and mechanisms (Pellegrino and Calladine), a feasible self-stress by
 * linear programming, and its scaling.
 *
 * With A the nr × b equilibrium matrix of unit-direction columns (tension coefficients,
 * src/statics/statics_impl.h) and r its numerical rank: s = b − r self-stress states
 * (the null space of A, from the right singular vectors) and m = nr − r − k infinitesimal
 * mechanisms, k the rigid-body motions the supports allow (the left null space of A holds
 * the mechanisms and the rigid-body motions). Maxwell's rule as extended by Calladine,
 * b − (nr − k) = s − m, is checked. The tension-coefficient basis is turned into force
 * densities q = t / l and orthonormalised (QR). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/errbuf.h"
#include "forces/forces.h"
#include "statics/statics_impl.h"

tsg_prestress_options tsg_default_prestress_options(void) {
  tsg_prestress_options o = {1e-9, 0.0};
  return o;
}

void tsg_prestress_result_free(tsg_prestress_result *r) {
  if (!r) return;
  free(r->force_densities);
  free(r->basis);
  free(r->singular_values);
  memset(r, 0, sizeof *r);
}

/* Orthonormalise the s columns of Q (nm × s) in place by QR. */
static int orthonormalise(int nm, int s, double *Q) {
  if (s == 0) return 0;
  double *tau = malloc(sizeof(double) * (size_t)s);
  if (!tau) return -1;
  int info = (int)LAPACKE_dgeqrf(LAPACK_COL_MAJOR, nm, s, Q, nm, tau);
  if (!info) info = (int)LAPACKE_dorgqr(LAPACK_COL_MAJOR, nm, s, s, Q, nm, tau);
  free(tau);
  return info;
}

/* Scale q: to a target largest force, or to fit the model's own string force densities,
   or to a largest |q| of 1 N/m. */
static void scale_stress(const tsg_model *m, const double *len, double target, double *q) {
  const int nm = tsgs_members(m);
  double qmax = 0, fmax_ = 0;
  for (int j = 0; j < nm; j++) {
    qmax = fmax(qmax, fabs(q[j]));
    fmax_ = fmax(fmax_, fabs(q[j]) * len[j]);
  }
  if (!(qmax > 0)) return;
  double c = 1.0 / qmax;
  if (target > 0) {
    c = target / fmax_;
  } else {
    double num = 0, den = 0; /* least-squares fit of the strings' γ = k (1 − l0/l) */
    for (int s = 0; s < m->ns; s++) {
      double g = len[s] > m->s_l0[s] ? m->s_k[s] * (1.0 - m->s_l0[s] / len[s]) : 0.0;
      num += g * q[s];
      den += q[s] * q[s];
    }
    if (num > 0 && den > 0) c = num / den;
  }
  for (int j = 0; j < nm; j++)
    q[j] *= c;
}

/* Null space of A (nr × nm, destroyed): rank, singular values, basis in force densities. */
static tsg_status null_space(const tsg_model *m, double *A, const double *len, double tol,
                             tsg_prestress_result *r) {
  const int nm = tsgs_members(m), nr = m->nr, mn = nr < nm ? nr : nm;
  double *VT = malloc(sizeof(double) * (size_t)nm * (size_t)nm);
  r->singular_values = malloc(sizeof(double) * ((size_t)mn + 1));
  if (!VT || !r->singular_values) {
    free(VT);
    return TSG_ERR_NOMEM;
  }
  if (tsgs_svd(nr, nm, A, r->singular_values, 'N', NULL, 'A', VT)) {
    free(VT);
    return TSG_ERR_INTERNAL;
  }
  r->n_singular = mn;
  r->rank = tsgs_rank(r->singular_values, mn, tol);
  int s = nm - r->rank;
  r->self_stress_states = s;
  r->basis = malloc(sizeof(double) * ((size_t)nm * (size_t)s + 1));
  if (!r->basis) {
    free(VT);
    return TSG_ERR_NOMEM;
  }
  for (int k = 0; k < s; k++) /* rows rank.. of VT, as force densities */
    for (int j = 0; j < nm; j++)
      r->basis[(size_t)k * (size_t)nm + (size_t)j] =
          VT[(size_t)j * (size_t)nm + (size_t)(r->rank + k)] / len[j];
  free(VT);
  return orthonormalise(nm, s, r->basis) ? TSG_ERR_INTERNAL : TSG_OK;
}

/* The best self-stress: the LP optimum, or the first basis vector signed for strings. */
static void best_stress(const tsg_model *m, tsg_prestress_result *r) {
  const int nm = tsgs_members(m), s = r->self_stress_states;
  r->feasible = 0;
  r->margin = -INFINITY;
  if (s == 0) return;
  double t = tsgs_feasible_lp(m, r->basis, s, r->force_densities);
  if (!isfinite(t)) {
    double sg = 0;
    for (int j = 0; j < nm; j++)
      sg += (tsgs_is_string(m, j) ? 1.0 : -1.0) * r->basis[j];
    for (int j = 0; j < nm; j++)
      r->force_densities[j] = (sg < 0 ? -1.0 : 1.0) * r->basis[j];
  }
  double qmax = 0, mn = INFINITY;
  for (int j = 0; j < nm; j++) {
    qmax = fmax(qmax, fabs(r->force_densities[j]));
    mn = fmin(mn, (tsgs_is_string(m, j) ? 1.0 : -1.0) * r->force_densities[j]);
  }
  r->margin = qmax > 0 ? mn / qmax : -INFINITY;
  r->feasible = r->margin > 1e-9;
}

tsg_status tsg_prestress(const tsg_model *m, const double *xyz, const tsg_prestress_options *o,
                         tsg_prestress_result *r, char *err, size_t err_size) {
  if (!m || !r) return tsgi_errf(err, err_size, TSG_ERR_ARG, "prestress: no model or result");
  memset(r, 0, sizeof *r);
  if (!m->finalized)
    return tsgi_errf(err, err_size, TSG_ERR_STATE, "prestress: model not finalised");
  tsg_prestress_options opt = o ? *o : tsg_default_prestress_options();
  if (!(opt.rank_tol > 0 && opt.rank_tol < 1) || !(opt.target_force >= 0) ||
      !isfinite(opt.target_force))
    return tsgi_errf(err, err_size, TSG_ERR_ARG,
                     "prestress: rank_tol must be in (0, 1) and target_force >= 0");
  const int nm = tsgs_members(m), nr = m->nr;
  if ((double)nr * nm > 4e7 || (double)nm * nm > 4e7)
    return tsgi_errf(err, err_size, TSG_ERR_TOO_LARGE,
                     "prestress: %d members and %d coordinates are too many for a dense SVD", nm,
                     nr);
  r->members = nm;
  r->dof = nr;
  size_t nc = (size_t)m->ncoord;
  double *n = malloc(sizeof(double) * nc),
         *A = malloc(sizeof(double) * ((size_t)nr * (size_t)nm + 1));
  double *len = malloc(sizeof(double) * ((size_t)nm + 1)),
         *R = malloc(sizeof(double) * 6 * (nc + 1));
  r->force_densities = calloc((size_t)nm + 1, sizeof(double));
  tsg_status st = TSG_OK;
  if (!n || !A || !len || !R || !r->force_densities) st = TSG_ERR_NOMEM;
  if (!st) {
    tsgs_full_from_nodes(m, xyz, n);
    if (tsgs_eq_matrix(m, n, A, len))
      st = tsgi_errf(err, err_size, TSG_ERR_INPUT, "prestress: a member has zero length");
  }
  if (!st) st = null_space(m, A, len, opt.rank_tol, r);
  if (!st) {
    r->rigid_body_modes = tsgs_rigid_modes(m, n, R);
    if (r->rigid_body_modes < 0) st = TSG_ERR_NOMEM;
  }
  if (!st) {
    r->mechanisms = nr - r->rank - r->rigid_body_modes;
    r->maxwell_ok = r->mechanisms >= 0 &&
                    nm - (nr - r->rigid_body_modes) == r->self_stress_states - r->mechanisms;
    best_stress(m, r);
    scale_stress(m, len, opt.target_force, r->force_densities);
  }
  if (st == TSG_ERR_NOMEM) tsgi_errf(err, err_size, st, "prestress: out of memory");
  if (st == TSG_ERR_INTERNAL) tsgi_errf(err, err_size, st, "prestress: the SVD failed");
  free(n);
  free(A);
  free(len);
  free(R);
  if (st) tsg_prestress_result_free(r);
  return st;
}
