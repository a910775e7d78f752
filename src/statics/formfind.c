/* tsg_formfind: the force density method (Schek) with the eigen-decomposition treatment
 * of the rank deficiency of tensegrity force-density matrices.
 *
 * Unknowns are the coordinate classes of the model (a joint's x, y or z; pins and shared
 * nodes make one class, supported coordinates keep their values). With force densities
 * q (strings then bars), the equilibrium of every free class c reads
 *   Σ_j q_j (x_c − x_other(j)) = w_c        (w: the constant loads and gravity)
 * that is D X = r, D symmetric (the force-density matrix, one block per axis). For a
 * free-standing tensegrity D is singular by construction: a 3-D equilibrium needs a null
 * space of dimension at least 4 per axis (the constant vector and the three coordinates:
 * every affine image of an equilibrium is one). D is diagonalised (LAPACK dsyev); the
 * eigenvalues below zero_tol × the largest are its null space, and the geometry returned
 * is the member of the solution set X0 − D⁺(D X0 − r) closest to the given geometry X0
 * (its orthogonal projection): for a free tensegrity, the affine image of the form that
 * best fits the given one. When the bars' force densities are not given, one common bar
 * force density is found by bisection as the super-stability threshold: the largest
 * compression at which the force-density matrix of the free joints stops being positive
 * semi-definite (its second-smallest eigenvalue, after the constant vector, reaches 0). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/errbuf.h"
#include "core/vec3.h"
#include "statics/statics_impl.h"

tsg_formfind_options tsg_default_formfind_options(void) {
  tsg_formfind_options o = {NULL, 0.0, 1e-9};
  return o;
}

void tsg_formfind_result_free(tsg_formfind_result *r) {
  if (!r) return;
  free(r->xyz);
  free(r->force_densities);
  memset(r, 0, sizeof *r);
}

/* Eigenvalues (ascending) and, if vec, eigenvectors of the symmetric n × n A (destroyed). */
static int sym_eig(int n, double *A, double *ev, int vec) {
  if (n == 0) return 0;
  return (int)LAPACKE_dsyev(LAPACK_COL_MAJOR, vec ? 'V' : 'N', 'U', n, A, n, ev);
}

/* The force-density matrix over all classes, free or not (supports ignored) for one axis k:
   "joints" J (classes of axis k; a supported coordinate is a class of its own here). */
typedef struct {
  int nj;     /* joints */
  int *joint; /* per bar-end node: joint index */
} joints;

static int make_joints(const tsg_model *m, joints *J) {
  const int ne = m->nn;
  J->joint = malloc(sizeof(int) * ((size_t)ne + 1));
  int *map = malloc(sizeof(int) * ((size_t)m->nr + (size_t)ne + 1));
  if (!J->joint || !map) {
    free(map);
    return -1;
  }
  for (int k = 0; k < m->nr + ne; k++)
    map[k] = -1;
  J->nj = 0;
  for (int e = 0; e < ne; e++) { /* the x coordinate's class, or a class of its own */
    int c = m->coord_class[3 * e],
        key = c >= 0 ? c : m->nr + m->fnode_ends[m->fnode_start[m->end_file_node[e]]];
    if (map[key] < 0) map[key] = J->nj++;
    J->joint[e] = map[key];
  }
  free(map);
  return 0;
}

static void free_dmat(const tsg_model *m, const joints *J, const double *q, double *D) {
  const int nj = J->nj;
  memset(D, 0, sizeof(double) * (size_t)nj * (size_t)nj);
  for (int j = 0; j < tsgs_members(m); j++) {
    int a, b;
    tsgs_member_ends(m, j, &a, &b);
    int ja = J->joint[a], jb = J->joint[b];
    if (ja == jb) continue;
    D[(size_t)ja * (size_t)nj + (size_t)ja] += q[j];
    D[(size_t)jb * (size_t)nj + (size_t)jb] += q[j];
    D[(size_t)ja * (size_t)nj + (size_t)jb] -= q[j];
    D[(size_t)jb * (size_t)nj + (size_t)ja] -= q[j];
  }
}

/* Second-smallest eigenvalue of the free force-density matrix with bar density qb,
   relative to the largest |eigenvalue|. */
static double lambda2(const tsg_model *m, const joints *J, double *q, double qb, double *D,
                      double *ev) {
  for (int i = 0; i < m->nb; i++)
    q[m->ns + i] = qb;
  free_dmat(m, J, q, D);
  if (sym_eig(J->nj, D, ev, 0)) return NAN;
  double big = fmax(fabs(ev[0]), fabs(ev[J->nj - 1]));
  return J->nj > 1 && big > 0 ? ev[1] / big : NAN;
}

/* Common bar force density at the super-stability threshold, by bisection. */
static tsg_status find_bar_density(const tsg_model *m, double *q, char *err, size_t err_size) {
  joints J = {0, NULL};
  double *D = NULL, *ev = NULL;
  tsg_status st = TSG_OK;
  if (make_joints(m, &J)) st = TSG_ERR_NOMEM;
  if (!st) {
    D = malloc(sizeof(double) * ((size_t)J.nj * (size_t)J.nj + 1));
    ev = malloc(sizeof(double) * ((size_t)J.nj + 1));
    if (!D || !ev) st = TSG_ERR_NOMEM;
  }
  double smax = 0;
  for (int s = 0; s < m->ns; s++)
    smax = fmax(smax, fabs(q[s]));
  if (!st && !(smax > 0))
    st = tsgi_errf(err, err_size, TSG_ERR_ARG,
                   "formfind: the strings carry no force density to find the bars' from");
  double lo = 0, hi = 0; /* lambda2(hi) < 0 <= lambda2(lo) */
  if (!st && !(lambda2(m, &J, q, 0.0, D, ev) > 0))
    st = tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                   "formfind: the strings alone do not connect the joints (their force-density "
                   "matrix is singular beyond the constant vector): give the bars' force "
                   "densities");
  for (hi = -smax; !st && !(lambda2(m, &J, q, hi, D, ev) < 0); hi *= 2)
    if (hi < -1e12 * smax)
      st = tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                     "formfind: no bar compression makes the force-density matrix singular");
  for (int it = 0; it < 200 && !st && (lo - hi) > 1e-15 * fabs(hi); it++) {
    double mid = 0.5 * (lo + hi);
    if (lambda2(m, &J, q, mid, D, ev) < 0)
      hi = mid;
    else
      lo = mid;
  }
  if (!st)
    for (int i = 0; i < m->nb; i++)
      q[m->ns + i] = lo;
  if (st == TSG_ERR_NOMEM) tsgi_errf(err, err_size, st, "formfind: out of memory");
  free(J.joint);
  free(D);
  free(ev);
  return st;
}

/* D over the free classes and the right-hand side r (fixed neighbours, loads). */
static void class_system(const tsg_model *m, const double *q, double *D, double *r) {
  const int nr = m->nr;
  memset(D, 0, sizeof(double) * (size_t)nr * (size_t)nr);
  memset(r, 0, sizeof(double) * (size_t)nr);
  for (int c = 0; c < m->ncoord; c++)
    if (m->coord_class[c] >= 0) r[m->coord_class[c]] += m->w[c];
  for (int j = 0; j < tsgs_members(m); j++) {
    int a, b;
    tsgs_member_ends(m, j, &a, &b);
    for (int k = 0; k < 3; k++) {
      int ca = m->coord_class[3 * a + k], cb = m->coord_class[3 * b + k];
      if (ca >= 0 && ca == cb) continue;
      const int end[2][2] = {{ca, cb}, {cb, ca}};
      const double fixed[2] = {m->coord_fixed[3 * b + k], m->coord_fixed[3 * a + k]};
      for (int s = 0; s < 2; s++) {
        int self = end[s][0], other = end[s][1];
        if (self < 0) continue;
        D[(size_t)self * (size_t)nr + (size_t)self] += q[j];
        if (other >= 0)
          D[(size_t)other * (size_t)nr + (size_t)self] -= q[j];
        else
          r[self] += q[j] * fixed[s];
      }
    }
  }
}

/* Root of class c in the union-find forest up (path halving). */
static int uf_find(int *up, int c) {
  while (up[c] != c)
    c = up[c] = up[up[c]];
  return c;
}

/* Joins the free classes linked by members of nonzero force density (up: nr roots);
   touched[c] is set when such a member acts on class c. */
static void class_links(const tsg_model *m, const double *q, int *up, char *touched) {
  for (int c = 0; c < m->nr; c++)
    up[c] = c, touched[c] = 0;
  for (int j = 0; j < tsgs_members(m); j++) {
    if (q[j] == 0) continue;
    int a, b;
    tsgs_member_ends(m, j, &a, &b);
    for (int k = 0; k < 3; k++) {
      int ca = m->coord_class[3 * a + k], cb = m->coord_class[3 * b + k];
      if (ca >= 0) touched[ca] = 1;
      if (cb >= 0) touched[cb] = 1;
      if (ca >= 0 && cb >= 0) up[uf_find(up, ca)] = uf_find(up, cb);
    }
  }
}

/* The force densities must determine the form: not all zero, every free coordinate acted
   on by a member of nonzero force density, and a null space of the force-density matrix
   no larger than a 3-D form's (4 per connected part and axis: the constant and the three
   coordinates, whose affine images are all equilibria). @p nullity < 0: not known yet. */
static tsg_status check_determined(const tsg_model *m, const double *q, int nullity, char *err,
                                   size_t err_size) {
  const int nm = tsgs_members(m), nr = m->nr;
  int nonzero = 0;
  for (int j = 0; j < nm; j++)
    nonzero += q[j] != 0;
  if (!nonzero && nr)
    return tsgi_errf(err, err_size, TSG_ERR_ARG,
                     "formfind: every force density is zero: the force-density matrix is zero "
                     "and determines no geometry");
  int *up = malloc(sizeof(int) * ((size_t)nr + 1));
  char *touched = malloc((size_t)nr + 1);
  tsg_status st =
      (!up || !touched) ? tsgi_errf(err, err_size, TSG_ERR_NOMEM, "out of memory") : TSG_OK;
  if (!st) class_links(m, q, up, touched);
  int parts = 0;
  for (int c = 0; c < nr && !st; c++) {
    int cc = m->class_coords[m->class_start[c]];
    if (!touched[c])
      st = tsgi_errf(err, err_size, TSG_ERR_ARG,
                     "formfind: no member of nonzero force density acts on node %d along %c: "
                     "the force-density matrix is singular there and the form undetermined",
                     m->end_file_node[cc / 3] + 1, "xyz"[cc % 3]);
    parts += uf_find(up, c) == c;
  }
  if (!st && nullity > 4 * parts)
    st = tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                   "formfind: the force-density matrix is singular beyond the rank deficiency of "
                   "a 3-D form (nullity %d over the three axes, at most %d expected: 4 per axis "
                   "and connected part): these force densities do not determine the form",
                   nullity, 4 * parts);
  free(up);
  free(touched);
  return st;
}

/* Class values X (nr) of the model's geometry: the common value of each class. */
static void class_values(const tsg_model *m, double *X) {
  for (int k = 0; k < m->nr; k++)
    X[k] = m->n0[m->class_coords[m->class_start[k]]];
}

typedef struct {
  int nullity;
  double residual;
} ff_info;

/* X ← X − D⁺ (D X − r) through the eigen-decomposition of D. */
static tsg_status project(const tsg_model *m, double *D, const double *r, double *X, double tol,
                          ff_info *fi) {
  const int nr = m->nr;
  double *D0 = malloc(sizeof(double) * ((size_t)nr * (size_t)nr + 1)),
         *ev = malloc(sizeof(double) * ((size_t)nr + 1));
  double *res = malloc(sizeof(double) * ((size_t)nr + 1));
  tsg_status st = (!D0 || !ev || !res) ? TSG_ERR_NOMEM : TSG_OK;
  if (!st) {
    memcpy(D0, D, sizeof(double) * (size_t)nr * (size_t)nr);
    for (int i = 0; i < nr; i++) {
      double s = -r[i];
      for (int j = 0; j < nr; j++)
        s += D0[(size_t)j * (size_t)nr + (size_t)i] * X[j];
      res[i] = s;
    }
    if (sym_eig(nr, D, ev, 1)) st = TSG_ERR_INTERNAL;
  }
  if (!st) {
    double big = nr ? fmax(fabs(ev[0]), fabs(ev[nr - 1])) : 0;
    fi->nullity = 0;
    for (int k = 0; k < nr; k++) {
      const double *v = D + (size_t)k * (size_t)nr;
      if (!(fabs(ev[k]) > tol * big)) {
        fi->nullity++;
        continue;
      }
      double c = 0;
      for (int i = 0; i < nr; i++)
        c += v[i] * res[i];
      c /= ev[k];
      for (int i = 0; i < nr; i++)
        X[i] -= c * v[i];
    }
    fi->residual = 0;
    for (int i = 0; i < nr; i++) {
      double s = -r[i];
      for (int j = 0; j < nr; j++)
        s += D0[(size_t)j * (size_t)nr + (size_t)i] * X[j];
      fi->residual = fmax(fi->residual, fabs(s));
    }
  }
  free(D0);
  free(ev);
  free(res);
  return st;
}

/* The geometry must stay three-dimensional with members of nonzero length. */
static tsg_status check_form(const tsg_model *m, const double *n, const ff_info *fi, char *err,
                             size_t err_size) {
  double scale = 0;
  for (int i = 0; i < m->nb; i++)
    scale = fmax(scale, m->L[i]);
  for (int j = 0; j < tsgs_members(m); j++) {
    int a, b;
    tsgs_member_ends(m, j, &a, &b);
    double d[3];
    v3_sub(n + 3 * b, n + 3 * a, d);
    if (!(v3_norm(d) > 1e-9 * scale))
      return tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                       "formfind: the force densities collapse %s %d to zero length: the "
                       "force-density matrix has too small a null space (nullity %d over the "
                       "three axes; a free 3-D tensegrity needs 4 per axis)",
                       tsgs_is_string(m, j) ? "string" : "bar",
                       tsgs_is_string(m, j) ? j + 1 : j - m->ns + 1, fi->nullity);
  }
  return TSG_OK;
}

static tsg_status init_q(const tsg_model *m, const tsg_formfind_options *o, double *q, char *err,
                         size_t err_size) {
  const int nm = tsgs_members(m);
  if (o->force_densities) {
    memcpy(q, o->force_densities, sizeof(double) * (size_t)nm);
    for (int j = 0; j < nm; j++)
      if (!isfinite(q[j]))
        return tsgi_errf(err, err_size, TSG_ERR_ARG, "formfind: force density %d is not finite",
                         j + 1);
    return TSG_OK;
  }
  for (int s = 0; s < m->ns; s++) {
    int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    double d[3];
    v3_sub(m->n0 + 3 * b, m->n0 + 3 * a, d);
    double l = v3_norm(d);
    q[s] = l > m->s_l0[s] ? m->s_k[s] * (1.0 - m->s_l0[s] / l) : 0.0;
  }
  if (o->bar_force_density < 0) {
    for (int i = 0; i < m->nb; i++)
      q[m->ns + i] = o->bar_force_density;
    return TSG_OK;
  }
  return find_bar_density(m, q, err, err_size);
}

tsg_status tsg_formfind(const tsg_model *m, const tsg_formfind_options *o, tsg_formfind_result *r,
                        char *err, size_t err_size) {
  if (!m || !r) return tsgi_errf(err, err_size, TSG_ERR_ARG, "formfind: no model or result");
  memset(r, 0, sizeof *r);
  if (!m->finalized)
    return tsgi_errf(err, err_size, TSG_ERR_STATE, "formfind: model not finalised");
  tsg_formfind_options opt = o ? *o : tsg_default_formfind_options();
  if (!(opt.zero_tol > 0 && opt.zero_tol < 1) || !(opt.bar_force_density <= 0))
    return tsgi_errf(err, err_size, TSG_ERR_ARG,
                     "formfind: zero_tol must be in (0, 1) and bar_force_density <= 0");
  const int nm = tsgs_members(m), nr = m->nr;
  if ((double)nr * nr > 2e7)
    return tsgi_errf(err, err_size, TSG_ERR_TOO_LARGE,
                     "formfind: %d coordinates are too many for the dense eigenproblem", nr);
  r->nodes = m->n_nodes;
  r->members = nm;
  r->xyz = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
  r->force_densities = malloc(sizeof(double) * ((size_t)nm + 1));
  double *D = malloc(sizeof(double) * ((size_t)nr * (size_t)nr + 1)),
         *rhs = malloc(sizeof(double) * ((size_t)nr + 1));
  double *X = malloc(sizeof(double) * ((size_t)nr + 1)),
         *n = malloc(sizeof(double) * (size_t)m->ncoord);
  tsg_status st = (!r->xyz || !r->force_densities || !D || !rhs || !X || !n)
                      ? tsgi_errf(err, err_size, TSG_ERR_NOMEM, "formfind: out of memory")
                      : TSG_OK;
  if (!st) st = init_q(m, &opt, r->force_densities, err, err_size);
  if (!st) st = check_determined(m, r->force_densities, -1, err, err_size);
  ff_info fi = {0, 0};
  if (!st) {
    class_system(m, r->force_densities, D, rhs);
    class_values(m, X);
    st = project(m, D, rhs, X, opt.zero_tol, &fi);
    if (st) tsgi_errf(err, err_size, st, "formfind: the eigen-decomposition failed");
  }
  if (!st) st = check_determined(m, r->force_densities, fi.nullity, err, err_size);
  double fscale = 0;
  for (int j = 0; !st && j < nm; j++)
    fscale = fmax(fscale, fabs(r->force_densities[j]) * (j < m->ns ? 1.0 : m->L[j - m->ns]));
  if (!st && fi.residual > 1e-8 * fmax(fscale, 1e-300))
    st = tsgi_errf(err, err_size, TSG_ERR_SOLVER,
                   "formfind: no geometry is in equilibrium with these force densities and "
                   "loads (residual %.3g N: the loads act along the force-density matrix's "
                   "null space, e.g. gravity on an unsupported structure)",
                   fi.residual);
  if (!st) {
    tsgs_expand(m, X, n, 0);
    for (int c = 0; c < m->ncoord; c++) /* class values, not P⊥ q weights */
      if (m->coord_class[c] >= 0) n[c] = X[m->coord_class[c]];
    st = check_form(m, n, &fi, err, err_size);
  }
  if (!st) {
    tsgs_nodes_from_full(m, n, r->xyz);
    r->nullity = fi.nullity;
    r->residual = fi.residual;
  }
  free(D);
  free(rhs);
  free(X);
  free(n);
  if (st) tsg_formfind_result_free(r);
  return st;
}
