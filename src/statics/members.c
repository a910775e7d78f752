/* Members, the equilibrium matrix in reduced coordinates, rigid-body modes and the
 * forces of a structure at rest (src/statics/statics_impl.h). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"
#include "fluid/fluid.h"
#include "forces/forces.h"
#include "statics/statics_impl.h"

int tsgs_members(const tsg_model *m) {
  return m->ns + m->nb;
}

int tsgs_is_string(const tsg_model *m, int j) {
  return j < m->ns;
}

void tsgs_member_ends(const tsg_model *m, int j, int *a, int *b) {
  if (j < m->ns) {
    *a = m->s_node[2 * j];
    *b = m->s_node[2 * j + 1];
  } else {
    *a = 2 * (j - m->ns);
    *b = *a + 1;
  }
}

void tsgs_full_from_nodes(const tsg_model *m, const double *xyz, double *n) {
  if (!xyz) xyz = m->node_xyz;
  for (int e = 0; e < m->nn; e++)
    memcpy(n + 3 * e, xyz + 3 * m->end_file_node[e], 3 * sizeof(double));
}

void tsgs_nodes_from_full(const tsg_model *m, const double *n, double *xyz) {
  for (int f = 0; f < m->n_nodes; f++) {
    if (m->fnode_start[f] == m->fnode_start[f + 1]) {
      memcpy(xyz + 3 * f, m->node_xyz + 3 * f, 3 * sizeof(double));
      continue;
    }
    memcpy(xyz + 3 * f, n + 3 * m->fnode_ends[m->fnode_start[f]], 3 * sizeof(double));
  }
}

/* Add v at full coordinate c to column col (nr rows) through P⊥ᵀ. */
static void add_reduced(const tsg_model *m, double *col, int c, double v) {
  int k = m->coord_class[c];
  if (k >= 0) col[k] += m->class_w[k] * v;
}

void tsgs_reduce(const tsg_model *m, const double *n, double *q) {
  for (int k = 0; k < m->nr; k++) {
    double s = 0;
    for (int p = m->class_start[k]; p < m->class_start[k + 1]; p++)
      s += n[m->class_coords[p]];
    q[k] = s * m->class_w[k];
  }
}

void tsgs_expand(const tsg_model *m, const double *q, double *n, int velocity) {
  for (int c = 0; c < m->ncoord; c++) {
    int k = m->coord_class[c];
    n[c] = k < 0 ? (velocity ? 0.0 : m->coord_fixed[c]) : q[k] * m->class_w[k];
  }
}

int tsgs_eq_matrix(const tsg_model *m, const double *n, double *A, double *len) {
  const int nm = tsgs_members(m), nr = m->nr;
  memset(A, 0, sizeof(double) * (size_t)nr * (size_t)nm);
  for (int j = 0; j < nm; j++) {
    int a, b;
    tsgs_member_ends(m, j, &a, &b);
    double u[3];
    v3_sub(n + 3 * b, n + 3 * a, u);
    double l = v3_norm(u);
    len[j] = l;
    if (!(l > 0)) return -1;
    double *col = A + (size_t)j * (size_t)nr;
    for (int k = 0; k < 3; k++) {
      add_reduced(m, col, 3 * b + k, -u[k] / l);
      add_reduced(m, col, 3 * a + k, u[k] / l);
    }
  }
  return 0;
}

int tsgs_svd(int rows, int cols, double *A, double *sv, char jobu, double *U, char jobvt,
             double *VT) {
  if (rows == 0 || cols == 0) return 0;
  int mn = rows < cols ? rows : cols;
  double *super = malloc(sizeof(double) * (size_t)(mn + 1)), dummy = 0;
  if (!super) return -1;
  int ldu = rows, ldvt = jobvt == 'A' ? cols : mn;
  lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, jobu, jobvt, rows, cols, A, rows, sv,
                                   U ? U : &dummy, ldu, VT ? VT : &dummy, ldvt, super);
  free(super);
  return (int)info;
}

int tsgs_rank(const double *sv, int n, double tol) {
  if (n == 0 || !(sv[0] > 0)) return 0;
  int r = 0;
  for (int i = 0; i < n; i++)
    if (sv[i] > tol * sv[0]) r++;
  return r;
}

/* Rigid motions of all bar ends: 3 translations and 3 rotations about the centroid. */
static void rigid_full(const tsg_model *m, const double *n, double *Uf) {
  const int nc = m->ncoord, ne = m->nn;
  double c[3] = {0, 0, 0};
  for (int e = 0; e < ne; e++)
    v3_axpy(1.0 / ne, n + 3 * e, c);
  for (int e = 0; e < ne; e++) {
    double r[3];
    v3_sub(n + 3 * e, c, r);
    for (int d = 0; d < 3; d++) {
      double ax[3] = {0, 0, 0}, w[3];
      ax[d] = 1;
      v3_cross(ax, r, w);
      for (int k = 0; k < 3; k++) {
        Uf[(size_t)d * (size_t)nc + (size_t)(3 * e + k)] = (k == d);
        Uf[(size_t)(3 + d) * (size_t)nc + (size_t)(3 * e + k)] = w[k];
      }
    }
  }
}

int tsgs_rigid_modes(const tsg_model *m, const double *n, double *R) {
  const int nc = m->ncoord, nr = m->nr;
  int nfix = 0;
  for (int c = 0; c < nc; c++)
    nfix += m->coord_class[c] < 0;
  double *Uf = malloc(sizeof(double) * 6 * (size_t)nc);
  double *Fx = malloc(sizeof(double) * 6 * ((size_t)nfix + 1));
  double *Rr = malloc(sizeof(double) * 6 * ((size_t)nr + 1));
  double *sv = malloc(sizeof(double) * 6);
  double *VT = malloc(sizeof(double) * 36), *Nk = malloc(sizeof(double) * 36);
  int count = -1;
  if (!Uf || !Fx || !Rr || !sv || !VT || !Nk) goto done;
  rigid_full(m, n, Uf);
  /* motions that leave the fixed coordinates at rest: null space of the fixed rows */
  int kn = 6;
  if (nfix > 0) {
    for (int d = 0; d < 6; d++) {
      int r = 0;
      for (int c = 0; c < nc; c++)
        if (m->coord_class[c] < 0)
          Fx[(size_t)d * (size_t)nfix + (size_t)r++] = Uf[(size_t)d * (size_t)nc + (size_t)c];
    }
    double svf[6] = {0};
    int info = tsgs_svd(nfix, 6, Fx, svf, 'N', NULL, 'A', VT);
    if (info) goto done;
    double scale = 1.0;
    for (int e = 0; e < m->nn; e++)
      scale = fmax(scale, v3_norm(n + 3 * e));
    int rk = 0;
    for (int i = 0; i < (nfix < 6 ? nfix : 6); i++)
      if (svf[i] > 1e-9 * scale) rk++;
    kn = 6 - rk;
    for (int k = 0; k < kn; k++) /* rows rk.. of VT are the null space */
      for (int d = 0; d < 6; d++)
        Nk[6 * k + d] = VT[(size_t)d * 6 + (size_t)(rk + k)];
  } else {
    for (int k = 0; k < 36; k++)
      Nk[k] = (k % 7) == 0;
  }
  /* reduced rigid motions R = P⊥ᵀ U N, orthonormalised by SVD */
  double *full = malloc(sizeof(double) * (size_t)nc);
  if (!full) goto done;
  for (int k = 0; k < kn; k++) {
    for (int c = 0; c < nc; c++) {
      double s = 0;
      for (int d = 0; d < 6; d++)
        s += Uf[(size_t)d * (size_t)nc + (size_t)c] * Nk[6 * k + d];
      full[c] = s;
    }
    tsgs_reduce(m, full, Rr + (size_t)k * (size_t)nr);
  }
  free(full);
  if (kn == 0 || nr == 0) {
    count = 0;
    goto done;
  }
  double *Ufull = malloc(sizeof(double) * (size_t)nr * 6);
  if (!Ufull) goto done;
  if (tsgs_svd(nr, kn, Rr, sv, 'S', Ufull, 'N', NULL)) {
    free(Ufull);
    goto done;
  }
  count = tsgs_rank(sv, kn < nr ? kn : nr, 1e-9);
  memcpy(R, Ufull, sizeof(double) * (size_t)nr * (size_t)count);
  free(Ufull);
done:
  free(Uf);
  free(Fx);
  free(Rr);
  free(sv);
  free(VT);
  free(Nk);
  return count;
}

void tsgs_fluid_nodal(const tsg_model *m, int i, const double *n6, double *f6) {
  const double *n1 = n6, *n2 = n6 + 3;
  double b[3], r[3], z3[3] = {0, 0, 0}, fR[3], tR[3], t[3], q = 0;
  v3_sub(n2, n1, b);
  v3_add(n1, n2, r);
  v3_scale(r, 0.5, r);
  double il2 = 1.0 / v3_dot(b, b);
  tsgi_fluid_bar_in in = {b, z3, r, z3, z3, il2, m->L[i], m->dia[i], m->mA[i], NULL, &q};
  tsgi_fluid_bar(&m->fluid, m->gravity, 0.0, &in, fR, tR);
  v3_cross(tR, b, t);           /* a torque τ⊥ is the couple ±(τ × b)/l² at the ends */
  for (int k = 0; k < 3; k++) { /* forces off the centre: their axial share ±q ê (q = Σ s ê·F) */
    f6[k] = 0.5 * fR[k] - t[k] * il2 - q * b[k] * sqrt(il2);
    f6[3 + k] = 0.5 * fR[k] + t[k] * il2 + q * b[k] * sqrt(il2);
  }
}

void tsgs_external_forces(const tsg_model *m, const double *n, int fluid, double *f) {
  const size_t nc = (size_t)m->ncoord;
  double *zero = calloc(nc, sizeof(double));
  double *l0 = malloc(sizeof(double) * ((size_t)m->ns + 1));
  if (!zero || !l0) {
    memcpy(f, m->w, sizeof(double) * nc);
    free(zero);
    free(l0);
    return;
  }
  for (int s = 0; s < m->ns; s++)
    l0[s] = INFINITY; /* every string slack: no string force */
  tsgi_nodal_forces(m, l0, n, zero, f, NULL);
  if (fluid && m->fluid.enabled)
    for (int i = 0; i < m->nb; i++) {
      double f6[6];
      tsgs_fluid_nodal(m, i, n + 6 * i, f6);
      for (int k = 0; k < 6; k++)
        f[6 * i + k] += f6[k];
    }
  if (fluid && m->fluid.enabled) tsgi_fluid_spheres(m, 0.0, n, zero, f, NULL);
  free(zero);
  free(l0);
}

void tsgs_rest_forces(const tsg_model *m, const double *l0, const double *n, int fluid, double *f) {
  if (!l0) l0 = m->s_l0;
  tsgs_external_forces(m, n, fluid, f);
  for (int s = 0; s < m->ns; s++) {
    int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    double sv[3];
    v3_sub(n + 3 * b, n + 3 * a, sv);
    double l = v3_norm(sv);
    if (!(l > l0[s])) continue;
    double g = m->s_k[s] * (1.0 - l0[s] / l);
    v3_axpy(-g, sv, f + 3 * b);
    v3_axpy(g, sv, f + 3 * a);
  }
}
