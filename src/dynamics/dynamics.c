/* Equations of motion (paper §4) and the constrained solve.
 *
 * Design note. Per bar i with ends n1, n2, b = n2 − n1, r = (n1 + n2)/2, mass
 * m_i = mb I + mA H (eq. 36-38):
 *   m_i r̈        = F_r = f1 + f2 + fR                                     (eq. 38)
 *   (m_i/12) b̈   = F_b = ½ H (f2 − f1) − (mb/12)(‖ḃ‖²/l²) b − (1/l²) b × τR (eq. 37)
 * Stacked and multiplied by [Crᵀ Cbᵀ], this is M n̈ = φ + D Pᵀ tc with
 * φ = Crᵀ F_r + Cbᵀ F_b per bar (the paper's −Cṅ − Kn + Dw + z, eq. 61).
 * Without constraints each bar is solved in closed form,
 * m⁻¹ = H/(mb+mA) + (I−H)/mb. With constraints n = P†d + P⊥ nc (eq. 59) and
 *   [M P⊥, −D Pᵀ] [n̈c; tc] = φ                                             (eq. 61)
 * solved in one of three ways:
 *  - LU: the square A by LAPACK dgesvx (equilibrated, pivoted, with a condition estimate);
 *  - Π:  the paper's Π = A Aᵀ (eq. 62-63) by Cholesky, x = Aᵀ Π⁻¹ φ;
 *  - sparse: eliminating n̈ = M⁻¹φ + G Pᵀ tc with G = M⁻¹D (per bar, symmetric positive
 *    semi-definite), the condition P n̈ = 0 gives (P G Pᵀ) tc = −P M⁻¹ φ, an np×np sparse
 *    system factorised by KLU (symbolic analysis once, numeric factorisation per call).
 * All three give the same n̈ = P⊥ n̈c; the reduced accelerations are P⊥ᵀ n̈.
 * TSG_SOLVER_AUTO takes the sparse path for every constrained model: its cost is linear
 * in the number of bars and it is already ~18 times cheaper than the dense LU on the
 * 3-bar prism (docs/numerics.md, bench/). The dense paths stay for checks and for their
 * condition estimates.
 */
#include "dynamics/dynamics.h"

#include <klu.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"
#include "fluid/fluid.h"

struct tsgi_dyn {
  const tsg_model *m;
  const double *l0; /* string rest lengths (the model's, or an actuated copy) */
  tsg_solver solver;
  int nb, nc, nr, np;
  double *f, *omega, *tau, *tau_fluid, *fR, *Fr, *Fb, *acc, *fc;
  double *tc;
  tsgi_power power;
  double rcond;
  /* rows of P touching each bar (CSR) */
  int *bar_row_start, *bar_rows;
  /* dense paths */
  double *A, *AF, *phi, *x, *Rs, *Cs, *Pi;
  int *ipiv;
  /* sparse path */
  int nnz;
  int *Sp, *Si, *slot_start, *slots;
  signed char *row_loc; /* 2 per (bar, row) entry: local coordinate of plus / minus, or −1 */
  double *Sx, *rhs;
  klu_symbolic *sym;
  klu_numeric *num;
  klu_common common;
};

void tsgi_expand(const tsg_model *m, const double *q, double *n, int velocity) {
  for (int c = 0; c < m->ncoord; c++) {
    int k = m->coord_class[c];
    n[c] = k < 0 ? (velocity ? 0.0 : m->coord_fixed[c]) : q[k] * m->class_w[k];
  }
}

void tsgi_reduce(const tsg_model *m, const double *n, double *q, int velocity) {
  for (int k = 0; k < m->nr; k++) {
    double s = 0;
    for (int p = m->class_start[k]; p < m->class_start[k + 1]; p++)
      s += n[m->class_coords[p]];
    q[k] = s * m->class_w[k];
  }
  (void)velocity; /* free classes hold no fixed part: P†d vanishes on them */
}

tsg_solver tsgi_dyn_solver(const tsgi_dyn *d) {
  return d->solver;
}
const double *tsgi_dyn_tc(const tsgi_dyn *d) {
  return d->tc;
}
tsgi_power tsgi_dyn_power(const tsgi_dyn *d) {
  return d->power;
}
double tsgi_dyn_rcond(const tsgi_dyn *d) {
  return d->rcond;
}

void tsgi_dyn_destroy(tsgi_dyn **pd) {
  if (!pd || !*pd) return;
  tsgi_dyn *d = *pd;
  free(d->f);
  free(d->omega);
  free(d->tau);
  free(d->tau_fluid);
  free(d->fR);
  free(d->Fr);
  free(d->Fb);
  free(d->acc);
  free(d->fc);
  free(d->tc);
  free(d->bar_row_start);
  free(d->bar_rows);
  free(d->A);
  free(d->AF);
  free(d->phi);
  free(d->x);
  free(d->Rs);
  free(d->Cs);
  free(d->Pi);
  free(d->ipiv);
  free(d->Sp);
  free(d->Si);
  free(d->slot_start);
  free(d->slots);
  free(d->row_loc);
  free(d->Sx);
  free(d->rhs);
  if (d->num) klu_free_numeric(&d->num, &d->common);
  if (d->sym) klu_free_symbolic(&d->sym, &d->common);
  free(d);
  *pd = NULL;
}

/* Sparsity of S = P G Pᵀ: rows a, b interact when they touch a common bar. Built in time
 * linear in the number of (bar, row, row) triples: the rows of each column are gathered
 * bar by bar and sorted in place (a column holds a handful of rows), so the pattern is the
 * same sorted CSC a global sort of the pairs would give. */
static tsg_status build_sparse(tsgi_dyn *d) {
  const tsg_model *m = d->m;
  const int nb = d->nb, np = d->np;
  long npairs = 0;
  for (int i = 0; i < nb; i++) {
    long k = d->bar_row_start[i + 1] - d->bar_row_start[i];
    npairs += k * k;
  }
  if (npairs > 2147483647L) return TSG_ERR_TOO_LARGE;
  int nent = d->bar_row_start[nb];
  d->slot_start = malloc(sizeof(int) * ((size_t)nb + 1));
  d->slots = malloc(sizeof(int) * (size_t)(npairs + 1));
  d->row_loc = malloc(2 * ((size_t)nent + 1));
  d->Sp = calloc((size_t)np + 1, sizeof(int));
  d->rhs = malloc(sizeof(double) * ((size_t)np + 1));
  /* candidate rows of each column, with duplicates: column b gets, for every bar that row
     b touches, the rows touching that bar */
  int *cstart = calloc((size_t)np + 1, sizeof(int)), *cfill = NULL, *crow = NULL;
  if (!d->slot_start || !d->slots || !d->row_loc || !d->Sp || !d->rhs || !cstart) {
    free(cstart);
    return TSG_ERR_NOMEM;
  }
  for (int i = 0; i < nb; i++) {
    int k = d->bar_row_start[i + 1] - d->bar_row_start[i];
    for (int s = d->bar_row_start[i]; s < d->bar_row_start[i + 1]; s++)
      cstart[d->bar_rows[s] + 1] += k;
  }
  for (int b = 0; b < np; b++)
    cstart[b + 1] += cstart[b];
  cfill = malloc(sizeof(int) * ((size_t)np + 1));
  crow = malloc(sizeof(int) * (size_t)(npairs + 1));
  if (!cfill || !crow) {
    free(cstart);
    free(cfill);
    free(crow);
    return TSG_ERR_NOMEM;
  }
  memcpy(cfill, cstart, sizeof(int) * (size_t)np);
  for (int i = 0; i < nb; i++)
    for (int s = d->bar_row_start[i]; s < d->bar_row_start[i + 1]; s++) {
      int b = d->bar_rows[s];
      for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++)
        crow[cfill[b]++] = d->bar_rows[p];
    }
  /* sort each column's rows (insertion sort: few per column) and drop duplicates */
  long nnz = 0;
  for (int b = 0; b < np; b++) {
    int lo = cstart[b], hi = cstart[b + 1];
    for (int x = lo + 1; x < hi; x++) {
      int v = crow[x], y = x - 1;
      while (y >= lo && crow[y] > v) {
        crow[y + 1] = crow[y];
        y--;
      }
      crow[y + 1] = v;
    }
    for (int x = lo; x < hi; x++)
      if (x == lo || crow[x] != crow[x - 1]) crow[nnz++] = crow[x];
    d->Sp[b + 1] = (int)nnz;
  }
  free(cstart);
  free(cfill);
  d->nnz = (int)nnz;
  d->Si = malloc(sizeof(int) * (size_t)(nnz + 1));
  d->Sx = malloc(sizeof(double) * (size_t)(nnz + 1));
  if (!d->Si || !d->Sx) {
    free(crow);
    return TSG_ERR_NOMEM;
  }
  memcpy(d->Si, crow, sizeof(int) * (size_t)nnz);
  free(crow);
  /* slot of each (bar, a, b) entry, in the order the assembly loops visit them */
  long q = 0;
  for (int i = 0; i < nb; i++) {
    d->slot_start[i] = (int)q;
    for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++)
      for (int s = d->bar_row_start[i]; s < d->bar_row_start[i + 1]; s++) {
        int a = d->bar_rows[p], b = d->bar_rows[s];
        int lo = d->Sp[b], hi = d->Sp[b + 1] - 1;
        while (lo < hi) {
          int mid = (lo + hi) / 2;
          if (d->Si[mid] < a)
            lo = mid + 1;
          else
            hi = mid;
        }
        d->slots[q++] = lo;
      }
    /* where each row meets this bar: local coordinates of its +1 and −1 entries */
    for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++) {
      const tsg_prow *r = &m->prow[d->bar_rows[p]];
      int cp = r->plus, cm = r->minus;
      d->row_loc[2 * p] = (signed char)(cp >= 0 && cp / 6 == i ? cp - 6 * i : -1);
      d->row_loc[2 * p + 1] = (signed char)(cm >= 0 && cm / 6 == i ? cm - 6 * i : -1);
    }
  }
  d->slot_start[nb] = (int)q;
  klu_defaults(&d->common);
  d->sym = klu_analyze(np, d->Sp, d->Si, &d->common);
  if (!d->sym) return TSG_ERR_NOMEM;
  return TSG_OK;
}

tsg_status tsgi_dyn_create(const tsg_model *m, tsg_solver solver, tsgi_dyn **out) {
  if (!m || !out) return TSG_ERR_ARG;
  *out = NULL;
  if (!m->finalized) return TSG_ERR_STATE;
  tsgi_dyn *d = calloc(1, sizeof *d);
  if (!d) return TSG_ERR_NOMEM;
  d->m = m;
  d->l0 = m->s_l0;
  d->nb = m->nb;
  d->nc = m->ncoord;
  d->nr = m->nr;
  d->np = m->np;
  if (d->np == 0)
    solver = TSG_SOLVER_AUTO; /* closed form */
  else if (solver == TSG_SOLVER_AUTO)
    solver = TSG_SOLVER_SPARSE; /* fastest at every size */
  d->solver = solver;
  size_t nc = (size_t)d->nc, n3 = 3 * (size_t)d->nb;
  d->f = malloc(sizeof(double) * nc);
  d->acc = malloc(sizeof(double) * nc);
  d->fc = malloc(sizeof(double) * nc);
  d->omega = malloc(sizeof(double) * n3);
  d->tau = malloc(sizeof(double) * n3);
  d->tau_fluid = malloc(sizeof(double) * n3);
  d->fR = malloc(sizeof(double) * n3);
  d->Fr = malloc(sizeof(double) * n3);
  d->Fb = malloc(sizeof(double) * n3);
  d->tc = calloc((size_t)d->np + 1, sizeof(double));
  tsg_status st = TSG_OK;
  if (!d->f || !d->acc || !d->fc || !d->omega || !d->tau || !d->tau_fluid || !d->fR || !d->Fr ||
      !d->Fb || !d->tc)
    st = TSG_ERR_NOMEM;
  if (!st && d->np > 0) {
    /* rows touching each bar */
    d->bar_row_start = calloc((size_t)d->nb + 1, sizeof(int));
    d->bar_rows = malloc(sizeof(int) * 2 * ((size_t)d->np + 1));
    if (!d->bar_row_start || !d->bar_rows)
      st = TSG_ERR_NOMEM;
    else {
      for (int a = 0; a < d->np; a++) {
        int ba = m->prow[a].plus / 6, bm = m->prow[a].minus >= 0 ? m->prow[a].minus / 6 : -1;
        d->bar_row_start[ba + 1]++;
        if (bm >= 0 && bm != ba) d->bar_row_start[bm + 1]++;
      }
      for (int i = 0; i < d->nb; i++)
        d->bar_row_start[i + 1] += d->bar_row_start[i];
      int *fill = calloc((size_t)d->nb + 1, sizeof(int));
      if (!fill)
        st = TSG_ERR_NOMEM;
      else {
        for (int a = 0; a < d->np; a++) {
          int ba = m->prow[a].plus / 6, bm = m->prow[a].minus >= 0 ? m->prow[a].minus / 6 : -1;
          d->bar_rows[d->bar_row_start[ba] + fill[ba]++] = a;
          if (bm >= 0 && bm != ba) d->bar_rows[d->bar_row_start[bm] + fill[bm]++] = a;
        }
        free(fill);
      }
    }
  }
  if (!st && (solver == TSG_SOLVER_LU || solver == TSG_SOLVER_PI)) {
    double ncd = (double)nc;
    if (ncd * ncd * 8.0 * 3 > 4e9)
      st = TSG_ERR_TOO_LARGE; /* dense paths are for small models */
    else {
      d->A = malloc(sizeof(double) * nc * nc);
      d->AF = malloc(sizeof(double) * nc * nc);
      d->phi = malloc(sizeof(double) * nc);
      d->x = malloc(sizeof(double) * nc);
      d->Rs = malloc(sizeof(double) * nc);
      d->Cs = malloc(sizeof(double) * nc);
      d->ipiv = malloc(sizeof(int) * nc);
      if (solver == TSG_SOLVER_PI) d->Pi = malloc(sizeof(double) * nc * nc);
      if (!d->A || !d->AF || !d->phi || !d->x || !d->Rs || !d->Cs || !d->ipiv ||
          (solver == TSG_SOLVER_PI && !d->Pi))
        st = TSG_ERR_NOMEM;
    }
  }
  if (!st && solver == TSG_SOLVER_SPARSE) st = build_sparse(d);
  if (st) {
    tsgi_dyn_destroy(&d);
    return st;
  }
  *out = d;
  return TSG_OK;
}

/* Per-bar 3×3 blocks at the current geometry: m⁻¹ and 3 H/(mb+mA). */
static void bar_blocks(const double *b, double inv_l2, double mb, double mA, double Minv[9],
                       double H3[9]) {
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      double bb = b[r] * b[c] * inv_l2, h = (r == c) - bb;
      Minv[3 * r + c] = bb / mb + h / (mb + mA);
      H3[3 * r + c] = 3.0 * h / (mb + mA);
    }
}

/* Node accelerations of bar i from F_r and F_b (closed form of eq. 37-38). */
static void bar_accel(const double *b, double inv_l2, double mb, double mA, const double *Fr,
                      const double *Fb, double *acc6) {
  double rdd[3], bdd[3];
  v3_bar_mass_solve(b, inv_l2, mb, mA, Fr, rdd);
  v3_bar_mass_solve(b, inv_l2, mb, mA, Fb, bdd);
  for (int k = 0; k < 3; k++) {
    acc6[k] = rdd[k] - 6.0 * bdd[k];     /* n1 = r − b/2, b̈ = 12 m⁻¹ F_b */
    acc6[3 + k] = rdd[k] + 6.0 * bdd[k]; /* n2 = r + b/2 */
  }
}

/* Add the constraint nodal forces fc (6 per bar) of bar i through G = M⁻¹ D. */
static void bar_accel_from_forces(const double *b, double inv_l2, double mb, double mA,
                                  const double *f6, double *acc6) {
  double Fr[3], Fb[3], df[3];
  v3_add(f6, f6 + 3, Fr);
  v3_sub(f6 + 3, f6, df);
  v3_perp(b, inv_l2, df, Fb);
  v3_scale(Fb, 0.5, Fb);
  bar_accel(b, inv_l2, mb, mA, Fr, Fb, acc6);
}

/* Stage 1: forces and per-bar right-hand sides F_r, F_b; unconstrained accelerations. */
static void bar_stage(tsgi_dyn *d, double t, const double *n, const double *nd) {
  const tsg_model *m = d->m;
  const int nb = d->nb;
  memset(&d->power, 0, sizeof d->power);
  tsgi_nodal_forces(m, d->l0, n, nd, d->f, &d->power);
  for (int i = 0; i < nb; i++) {
    const double *n1 = n + 6 * i, *n2 = n1 + 3, *v1 = nd + 6 * i, *v2 = v1 + 3;
    double b[3], bd[3];
    v3_sub(n2, n1, b);
    v3_sub(v2, v1, bd);
    double inv_l2 = 1.0 / v3_dot(b, b);
    v3_cross(b, bd, d->omega + 3 * i);
    v3_scale(d->omega + 3 * i, inv_l2, d->omega + 3 * i); /* eq. 30 */
  }
  memset(d->tau, 0, sizeof(double) * 3 * (size_t)nb);
  if (m->nfric) tsgi_friction_torques(m, d->omega, d->tau, &d->power);
  for (int i = 0; i < nb; i++) {
    const double *n1 = n + 6 * i, *n2 = n1 + 3, *v1 = nd + 6 * i, *v2 = v1 + 3;
    const double *f1 = d->f + 6 * i, *f2 = f1 + 3;
    double b[3], bd[3], r[3], rd[3];
    v3_sub(n2, n1, b);
    v3_sub(v2, v1, bd);
    for (int k = 0; k < 3; k++) {
      r[k] = 0.5 * (n1[k] + n2[k]);
      rd[k] = 0.5 * (v1[k] + v2[k]);
    }
    double inv_l2 = 1.0 / v3_dot(b, b);
    double *fR = d->fR + 3 * i, *tf = d->tau_fluid + 3 * i, *tau = d->tau + 3 * i;
    if (m->fluid.enabled) {
      tsgi_fluid_bar_in in = {b, bd, r, rd, d->omega + 3 * i, inv_l2, m->L[i], m->dia[i], m->mA[i]};
      tsgi_fluid_bar(&m->fluid, m->gravity, t, &in, fR, tf);
      d->power.fluid += v3_dot(fR, rd) + v3_dot(tf, d->omega + 3 * i);
      v3_add(tau, tf, tau);
    } else {
      fR[0] = fR[1] = fR[2] = 0;
      tf[0] = tf[1] = tf[2] = 0;
    }
    double *Fr = d->Fr + 3 * i, *Fb = d->Fb + 3 * i, df[3], bxt[3];
    v3_add(f1, f2, Fr);
    v3_add(Fr, fR, Fr); /* eq. 38 */
    v3_sub(f2, f1, df);
    v3_perp(b, inv_l2, df, Fb);
    v3_scale(Fb, 0.5, Fb);
    v3_axpy(-(m->mb[i] / 12.0) * v3_dot(bd, bd) * inv_l2, b, Fb);
    v3_cross(b, tau, bxt);
    v3_axpy(-inv_l2, bxt, Fb); /* eq. 37 */
    bar_accel(b, inv_l2, m->mb[i], m->mA[i], Fr, Fb, d->acc + 6 * i);
  }
}

/* Fill the paper's A = [M P⊥, −D Pᵀ] (column-major) and φ = M n̈_free. */
static void build_dense(tsgi_dyn *d, const double *n) {
  const tsg_model *m = d->m;
  const int nc = d->nc, nr = d->nr, np = d->np;
  memset(d->A, 0, sizeof(double) * (size_t)nc * (size_t)nc);
  for (int i = 0; i < d->nb; i++) {
    double b[3];
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    double inv_l2 = 1.0 / v3_dot(b, b), mb = m->mb[i], mA = m->mA[i];
    double mi[9], Dl[9];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        double bb = b[r] * b[c] * inv_l2;
        mi[3 * r + c] = mb * (r == c) + mA * ((r == c) - bb);
        Dl[3 * r + c] = bb; /* Δ */
      }
    /* φ = M a (M per bar: [m/3 m/6; m/6 m/3], eq. 66) */
    const double *a = d->acc + 6 * i;
    for (int e = 0; e < 2; e++)
      for (int r = 0; r < 3; r++) {
        double s = 0;
        for (int c = 0; c < 3; c++)
          s +=
              mi[3 * r + c] * ((e == 0 ? a[c] : a[3 + c]) / 3.0 + (e == 0 ? a[3 + c] : a[c]) / 6.0);
        d->phi[6 * i + 3 * e + r] = s;
      }
    /* columns of M P⊥ for coordinates of this bar */
    for (int lc = 0; lc < 6; lc++) {
      int c = 6 * i + lc, q = m->coord_class[c];
      if (q < 0) continue;
      double w = m->class_w[q];
      int e = lc / 3, k = lc % 3;
      for (int e2 = 0; e2 < 2; e2++)
        for (int r = 0; r < 3; r++)
          d->A[(size_t)q * nc + (size_t)(6 * i + 3 * e2 + r)] +=
              w * (e2 == e ? 1.0 / 3.0 : 1.0 / 6.0) * mi[3 * r + k];
    }
    /* columns −D Pᵀ: D = I − ½[Δ −Δ; −Δ Δ] (eq. 68) */
    for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++) {
      int a2 = d->bar_rows[p];
      const tsg_prow *row = &m->prow[a2];
      for (int side = 0; side < 2; side++) {
        int c = side == 0 ? row->plus : row->minus;
        if (c < 0 || c / 6 != i) continue;
        double sg = side == 0 ? 1.0 : -1.0;
        int lc = c - 6 * i, e = lc / 3, k = lc % 3;
        for (int e2 = 0; e2 < 2; e2++)
          for (int r = 0; r < 3; r++) {
            double Dv =
                (e2 == e && r == k ? 1.0 : 0.0) - 0.5 * (e2 == e ? 1.0 : -1.0) * Dl[3 * r + k];
            d->A[(size_t)(nr + a2) * nc + (size_t)(6 * i + 3 * e2 + r)] -= sg * Dv;
          }
      }
    }
  }
  (void)np;
}

static tsg_status solve_dense(tsgi_dyn *d, const double *n, double *ndd, double *qdd) {
  const tsg_model *m = d->m;
  const int nc = d->nc, nr = d->nr;
  build_dense(d, n);
  lapack_int info;
  if (d->solver == TSG_SOLVER_LU) {
    char equed = 'N';
    double rcond = 0, ferr = 0, berr = 0, rpiv = 0;
    info = LAPACKE_dgesvx(LAPACK_COL_MAJOR, 'E', 'N', nc, 1, d->A, nc, d->AF, nc, d->ipiv, &equed,
                          d->Rs, d->Cs, d->phi, nc, d->x, nc, &rcond, &ferr, &berr, &rpiv);
    d->rcond = rcond;
    if (info != 0 && info != nc + 1) return TSG_ERR_SINGULAR;
    if (!(rcond > 1e-15)) return TSG_ERR_SINGULAR;
  } else {
    /* Π = A Aᵀ, then x = Aᵀ Π⁻¹ φ (eq. 62-63) */
    for (int j = 0; j < nc; j++)
      for (int i = 0; i <= j; i++) {
        double s = 0;
        for (int k = 0; k < nc; k++)
          s += d->A[(size_t)k * nc + i] * d->A[(size_t)k * nc + j];
        d->Pi[(size_t)j * nc + i] = d->Pi[(size_t)i * nc + j] = s;
      }
    double anorm = LAPACKE_dlansy(LAPACK_COL_MAJOR, '1', 'U', nc, d->Pi, nc);
    info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', nc, d->Pi, nc);
    if (info != 0) return TSG_ERR_SINGULAR;
    double rcond = 0;
    LAPACKE_dpocon(LAPACK_COL_MAJOR, 'U', nc, d->Pi, nc, anorm, &rcond);
    d->rcond = rcond;
    info = LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', nc, 1, d->Pi, nc, d->phi, nc);
    if (info != 0) return TSG_ERR_SINGULAR;
    for (int j = 0; j < nc; j++) {
      double s = 0;
      for (int k = 0; k < nc; k++)
        s += d->A[(size_t)j * nc + k] * d->phi[k];
      d->x[j] = s;
    }
  }
  if (qdd) memcpy(qdd, d->x, sizeof(double) * (size_t)nr);
  memcpy(d->tc, d->x + nr, sizeof(double) * (size_t)d->np);
  if (ndd) tsgi_expand(m, d->x, ndd, 1);
  return TSG_OK;
}

static tsg_status solve_sparse(tsgi_dyn *d, const double *n, double *ndd, double *qdd) {
  const tsg_model *m = d->m;
  const int np = d->np;
  memset(d->Sx, 0, sizeof(double) * (size_t)d->nnz);
  for (int i = 0; i < d->nb; i++) {
    double b[3];
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    double inv_l2 = 1.0 / v3_dot(b, b), Minv[9], H3[9], G[36];
    bar_blocks(b, inv_l2, m->mb[i], m->mA[i], Minv, H3);
    for (int e = 0; e < 2; e++)
      for (int e2 = 0; e2 < 2; e2++)
        for (int r = 0; r < 3; r++)
          for (int c = 0; c < 3; c++)
            G[6 * (3 * e + r) + 3 * e2 + c] =
                Minv[3 * r + c] + (e == e2 ? 1.0 : -1.0) * H3[3 * r + c];
    int s0 = d->bar_row_start[i], s1 = d->bar_row_start[i + 1], k = d->slot_start[i];
    for (int p = s0; p < s1; p++) {
      const signed char *la = d->row_loc + 2 * p;
      for (int s = s0; s < s1; s++, k++) {
        const signed char *lb = d->row_loc + 2 * s;
        double v = 0;
        for (int sa = 0; sa < 2; sa++) {
          if (la[sa] < 0) continue;
          for (int sb = 0; sb < 2; sb++) {
            if (lb[sb] < 0) continue;
            v += (sa ? -1.0 : 1.0) * (sb ? -1.0 : 1.0) * G[6 * la[sa] + lb[sb]];
          }
        }
        d->Sx[d->slots[k]] += v;
      }
    }
  }
  for (int a = 0; a < np; a++) {
    const tsg_prow *r = &m->prow[a];
    d->rhs[a] = -(d->acc[r->plus] - (r->minus >= 0 ? d->acc[r->minus] : 0.0));
  }
  if (d->num) {
    if (!klu_refactor(d->Sp, d->Si, d->Sx, d->sym, d->num, &d->common)) {
      klu_free_numeric(&d->num, &d->common);
    }
  }
  if (!d->num) d->num = klu_factor(d->Sp, d->Si, d->Sx, d->sym, &d->common);
  if (!d->num || d->common.status != KLU_OK) return TSG_ERR_SINGULAR;
  /* a numerically singular S (redundant constraints) has a tiny pivot rather than a zero
     one: the ratio of the smallest to the largest pivot tells (O(np), no solve) */
  if (!klu_rcond(d->sym, d->num, &d->common) || !(d->common.rcond > 1e-13)) return TSG_ERR_SINGULAR;
  if (!klu_solve(d->sym, d->num, np, 1, d->rhs, &d->common)) return TSG_ERR_SINGULAR;
  memcpy(d->tc, d->rhs, sizeof(double) * (size_t)np);
  memset(d->fc, 0, sizeof(double) * (size_t)d->nc);
  for (int a = 0; a < np; a++) {
    d->fc[m->prow[a].plus] += d->tc[a];
    if (m->prow[a].minus >= 0) d->fc[m->prow[a].minus] -= d->tc[a];
  }
  for (int i = 0; i < d->nb; i++) {
    double b[3], add[6];
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    double inv_l2 = 1.0 / v3_dot(b, b);
    bar_accel_from_forces(b, inv_l2, m->mb[i], m->mA[i], d->fc + 6 * i, add);
    for (int k = 0; k < 6; k++)
      d->acc[6 * i + k] += add[k];
  }
  if (ndd) memcpy(ndd, d->acc, sizeof(double) * (size_t)d->nc);
  if (qdd) tsgi_reduce(m, d->acc, qdd, 1);
  return TSG_OK;
}

/* Power of the added-mass forces, known once the accelerations are. */
static void added_mass_power(tsgi_dyn *d, const double *n, const double *nd, const double *acc) {
  const tsg_model *m = d->m;
  double p = 0;
  for (int i = 0; i < d->nb; i++) {
    if (m->mA[i] == 0) continue;
    double b[3], bd[3], bdd[3], rd[3], rdd[3], hr[3];
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    v3_sub(nd + 6 * i + 3, nd + 6 * i, bd);
    v3_sub(acc + 6 * i + 3, acc + 6 * i, bdd);
    for (int k = 0; k < 3; k++) {
      rd[k] = 0.5 * (nd[6 * i + k] + nd[6 * i + 3 + k]);
      rdd[k] = 0.5 * (acc[6 * i + k] + acc[6 * i + 3 + k]);
    }
    double inv_l2 = 1.0 / v3_dot(b, b);
    v3_perp(b, inv_l2, rdd, hr);
    p -= m->mA[i] * v3_dot(hr, rd); /* −mA an · ṙ */
    /* torque −(mA/12) l² θ̈ with θ̈ = b × b̈/l², power against ω = b × ḃ/l² */
    double t1[3], t2[3];
    v3_cross(b, bdd, t1);
    v3_cross(b, bd, t2);
    p -= (m->mA[i] / 12.0) * inv_l2 * v3_dot(t1, t2);
  }
  d->power.fluid += p;
}

tsg_status tsgi_dyn_eval(tsgi_dyn *d, double t, const double *n, const double *nd, double *ndd,
                         double *qdd) {
  bar_stage(d, t, n, nd);
  tsg_status st = TSG_OK;
  if (d->np == 0) {
    if (ndd) memcpy(ndd, d->acc, sizeof(double) * (size_t)d->nc);
    if (qdd) tsgi_reduce(d->m, d->acc, qdd, 1);
  } else if (d->solver == TSG_SOLVER_SPARSE) {
    st = solve_sparse(d, n, ndd, qdd);
  } else {
    st = solve_dense(d, n, ndd, qdd);
    if (!st) tsgi_expand(d->m, d->x, d->acc, 1);
  }
  if (!st && d->m->fluid.enabled) added_mass_power(d, n, nd, d->acc);
  return st;
}

void tsgi_dyn_set_rest_lengths(tsgi_dyn *d, const double *l0) {
  d->l0 = l0 ? l0 : d->m->s_l0;
}
