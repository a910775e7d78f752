/* Sparse LDLᵀ with a fixed symbolic analysis (see sparse_ldl.h).
 *
 * Design note. The matrix is permuted once by SuiteSparse's AMD (fill-reducing) and kept
 * as its upper triangle by columns in the permuted order. The symbolic phase computes the
 * elimination tree (Liu's algorithm with path compression), the pattern of every row of L
 * (the reach of the row's entries in the tree, sorted: a parent's index exceeds its
 * child's, so ascending order is topological) and, for each (row k, column j) of that
 * pattern, the position of l_kj in L's columns. The numeric phase is then the up-looking
 * LDLᵀ of SuiteSparse's LDL (T. Davis, ACM TOMS 31, 2005) without its per-call
 * pattern search: row k scatters column k of the matrix, and for each j of its pattern
 *   y_j ← y_j,  y_i −= l_ij y_j (i below j in column j, rows < k),  l_kj = y_j / d_j,
 *   d_k −= l_kj y_j,
 * with 1/d_j stored once per row, so the factorisation divides n times. */
#include "dynamics/sparse_ldl.h"

#include <amd.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

struct tsgi_ldl {
  int n;                /* order of the (block) matrix the analysis runs on */
  int bs;               /* 1, or 3: rows in triples with a common pattern, 3×3 blocks */
  int *perm, *pinv;     /* perm[new] = old, pinv[old] = new */
  int *Ap, *Ai;         /* permuted upper triangle by columns */
  double *Ax;           /* its values */
  int *Lp, *Li;         /* L strictly lower, by columns */
  double *Lx;           /* its values */
  int *Rp, *Rj, *Rs;    /* row patterns of L: column and position in Li/Lx */
  double *D, *invD, *y; /* pivots, their inverses, work (kept zero between rows) */
};

void tsgi_ldl_destroy(tsgi_ldl **pf) {
  if (!pf || !*pf) return;
  tsgi_ldl *f = *pf;
  free(f->perm);
  free(f->pinv);
  free(f->Ap);
  free(f->Ai);
  free(f->Ax);
  free(f->Lp);
  free(f->Li);
  free(f->Lx);
  free(f->Rp);
  free(f->Rj);
  free(f->Rs);
  free(f->D);
  free(f->invD);
  free(f->y);
  free(f);
  *pf = NULL;
}

static void sort_ints(int *v, int len) {
  for (int x = 1; x < len; x++) {
    int t = v[x], y = x - 1;
    while (y >= 0 && v[y] > t) {
      v[y + 1] = v[y];
      y--;
    }
    v[y + 1] = t;
  }
}

/* The permuted upper triangle of the given pattern, columns sorted. */
static tsg_status permute_pattern(tsgi_ldl *f, const int *Ap, const int *Ai) {
  const int n = f->n, nnz = Ap[n];
  f->Ap = calloc((size_t)n + 1, sizeof(int));
  f->Ai = malloc(sizeof(int) * ((size_t)nnz + 1));
  f->Ax = calloc((size_t)nnz * (size_t)(f->bs * f->bs) + 1, sizeof(double));
  int *fill = malloc(sizeof(int) * ((size_t)n + 1));
  if (!f->Ap || !f->Ai || !f->Ax || !fill) {
    free(fill);
    return TSG_ERR_NOMEM;
  }
  for (int j = 0; j < n; j++)
    for (int p = Ap[j]; p < Ap[j + 1]; p++) {
      int a = f->pinv[Ai[p]], b = f->pinv[j];
      f->Ap[(a > b ? a : b) + 1]++;
    }
  for (int k = 0; k < n; k++)
    f->Ap[k + 1] += f->Ap[k];
  memcpy(fill, f->Ap, sizeof(int) * (size_t)n);
  for (int j = 0; j < n; j++)
    for (int p = Ap[j]; p < Ap[j + 1]; p++) {
      int a = f->pinv[Ai[p]], b = f->pinv[j];
      f->Ai[fill[a > b ? a : b]++] = a < b ? a : b;
    }
  for (int k = 0; k < n; k++)
    sort_ints(f->Ai + f->Ap[k], f->Ap[k + 1] - f->Ap[k]);
  free(fill);
  return TSG_OK;
}

/* Elimination tree of the permuted matrix (parent −1 at a root). */
static void etree(const tsgi_ldl *f, int *parent, int *anc) {
  for (int k = 0; k < f->n; k++) {
    parent[k] = anc[k] = -1;
    for (int p = f->Ap[k]; p < f->Ap[k + 1]; p++)
      for (int i = f->Ai[p]; i >= 0 && i < k;) {
        int next = anc[i];
        anc[i] = k;
        if (next < 0) parent[i] = k;
        i = next;
      }
  }
}

/* Row patterns of L (pass 1 with Rj NULL: sizes in Rp only). */
static void row_patterns(const tsgi_ldl *f, const int *parent, int *flag, int *Rp, int *Rj) {
  long q = 0;
  for (int k = 0; k < f->n; k++) {
    long q0 = q;
    flag[k] = k;
    for (int p = f->Ap[k]; p < f->Ap[k + 1]; p++)
      for (int i = f->Ai[p]; i < k && flag[i] != k; i = parent[i]) {
        flag[i] = k;
        if (Rj) Rj[q] = i;
        q++;
      }
    if (Rj)
      sort_ints(Rj + q0, (int)(q - q0));
    else
      Rp[k + 1] = (int)(q - q0);
  }
}

/* Rp, Rj, Rs and L's column pointers and row indices. */
static tsg_status symbolic(tsgi_ldl *f) {
  const int n = f->n;
  int *parent = calloc((size_t)n + 1, sizeof(int));
  int *work = calloc((size_t)n + 1, sizeof(int));
  f->Rp = calloc((size_t)n + 1, sizeof(int));
  f->Lp = calloc((size_t)n + 1, sizeof(int));
  if (!parent || !work || !f->Rp || !f->Lp) {
    free(parent);
    free(work);
    return TSG_ERR_NOMEM;
  }
  etree(f, parent, work);
  row_patterns(f, parent, work, f->Rp, NULL);
  long total = 0;
  for (int k = 0; k < n; k++)
    total += f->Rp[k + 1];
  tsg_status st = total > INT_MAX - 1 ? TSG_ERR_TOO_LARGE : TSG_OK;
  if (!st) {
    for (int k = 0; k < n; k++)
      f->Rp[k + 1] += f->Rp[k];
    f->Rj = malloc(sizeof(int) * ((size_t)total + 1));
    f->Rs = malloc(sizeof(int) * ((size_t)total + 1));
    f->Li = malloc(sizeof(int) * ((size_t)total + 1));
    f->Lx = calloc((size_t)total * (size_t)(f->bs * f->bs) + 1, sizeof(double));
    if (!f->Rj || !f->Rs || !f->Li || !f->Lx) st = TSG_ERR_NOMEM;
  }
  if (!st) {
    row_patterns(f, parent, work, f->Rp, f->Rj);
    for (int q = 0; q < (int)total; q++)
      f->Lp[f->Rj[q] + 1]++; /* column counts */
    for (int j = 0; j < n; j++)
      f->Lp[j + 1] += f->Lp[j];
    memcpy(work, f->Lp, sizeof(int) * (size_t)n);
    for (int k = 0; k < n; k++) /* rows in ascending order fill each column in order */
      for (int q = f->Rp[k]; q < f->Rp[k + 1]; q++) {
        int s = work[f->Rj[q]]++;
        f->Li[s] = k;
        f->Rs[q] = s;
      }
  }
  free(parent);
  free(work);
  return st;
}

/* Whether the rows come in triples 3J..3J+2 whose 3×3 blocks are all in the pattern or
 * all out of it (whole-node pins and fixes); then the pattern of the blocks in Bp, Bi
 * (allocated even on failure: the caller frees them). */
static int block_pattern(int n, const int *Ap, const int *Ai, int **Bp, int **Bi) {
  if (n == 0 || n % 3) return 0;
  *Bp = calloc((size_t)n / 3 + 1, sizeof(int));
  *Bi = malloc(sizeof(int) * ((size_t)Ap[n] + 1));
  if (!*Bp || !*Bi) return 0;
  int nz = 0;
  for (int J = 0; J < n / 3; J++) {
    const int *c0 = Ai + Ap[3 * J], off = Ap[3 * J + 1] - Ap[3 * J] - 1; /* rows above */
    if (off < 0 || off % 3 || c0[off] != 3 * J) return 0;
    for (int t = 0; t < off; t += 3) {
      if (c0[t] % 3 || c0[t + 1] != c0[t] + 1 || c0[t + 2] != c0[t] + 2) return 0;
      (*Bi)[nz++] = c0[t] / 3;
    }
    (*Bi)[nz++] = J;
    for (int c = 1; c < 3; c++) { /* the other two columns: the same blocks */
      const int *cc = Ai + Ap[3 * J + c];
      if (Ap[3 * J + c + 1] - Ap[3 * J + c] != off + c + 1) return 0;
      for (int t = 0; t < off; t++)
        if (cc[t] != c0[t]) return 0;
      for (int e = 0; e <= c; e++)
        if (cc[off + e] != 3 * J + e) return 0;
    }
    (*Bp)[J + 1] = nz;
  }
  return 1;
}

tsg_status tsgi_ldl_analyze(int n, const int *Ap, const int *Ai, tsgi_ldl **out) {
  if (!out || n < 0 || !Ap || !Ai) return TSG_ERR_ARG;
  *out = NULL;
  tsgi_ldl *f = calloc(1, sizeof *f);
  if (!f) return TSG_ERR_NOMEM;
  int *Bp = NULL, *Bi = NULL;
  f->bs = 1;
  if (block_pattern(n, Ap, Ai, &Bp, &Bi)) {
    f->bs = 3;
    n /= 3;
    Ap = Bp;
    Ai = Bi;
  }
  f->n = n;
  size_t sn = (size_t)n * (size_t)(f->bs * f->bs) + 1;
  f->perm = malloc(sizeof(int) * sn);
  f->pinv = malloc(sizeof(int) * sn);
  f->D = calloc(sn, sizeof(double));
  f->invD = calloc(sn, sizeof(double));
  f->y = calloc(sn, sizeof(double));
  tsg_status st = TSG_OK;
  if (!f->perm || !f->pinv || !f->D || !f->invD || !f->y) st = TSG_ERR_NOMEM;
  if (!st && n > 0) {
    int rc = amd_order(n, Ap, Ai, f->perm, NULL, NULL);
    if (rc == AMD_OUT_OF_MEMORY) st = TSG_ERR_NOMEM;
    if (rc != AMD_OK && rc != AMD_OK_BUT_JUMBLED && !st) st = TSG_ERR_ARG;
  }
  if (!st) {
    for (int k = 0; k < n; k++)
      f->pinv[f->perm[k]] = k;
    st = permute_pattern(f, Ap, Ai);
  }
  if (!st) st = symbolic(f);
  free(Bp);
  free(Bi);
  if (st) {
    tsgi_ldl_destroy(&f);
    return st;
  }
  *out = f;
  return TSG_OK;
}

int tsgi_ldl_slot(const tsgi_ldl *f, int i, int j) {
  const int bs = f->bs;
  int a = f->pinv[i / bs], b = f->pinv[j / bs], ri = i % bs, rj = j % bs;
  if (a > b || (a == b && ri > rj)) { /* the upper triangle holds it */
    int t = ri;
    ri = rj;
    rj = t;
  }
  int col = a > b ? a : b, row = a < b ? a : b;
  int lo = f->Ap[col], hi = f->Ap[col + 1] - 1;
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    if (f->Ai[mid] < row)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo <= hi && f->Ai[lo] == row ? bs * bs * lo + bs * ri + rj : -1;
}

double *tsgi_ldl_values(tsgi_ldl *f) {
  return f->Ax;
}
int tsgi_ldl_nnz(const tsgi_ldl *f) {
  return f->bs * f->bs * f->Ap[f->n];
}
long tsgi_ldl_factor_nnz(const tsgi_ldl *f) { /* scalar entries, the diagonal blocks' too */
  return f->bs == 1 ? f->Lp[f->n] : 9L * f->Lp[f->n] + 3L * f->n;
}

/* Row k of L and the pivot d_k; y is zero on entry and on return. */
static double factor_row(tsgi_ldl *f, int k) {
  double *y = f->y;
  for (int p = f->Ap[k]; p < f->Ap[k + 1]; p++)
    y[f->Ai[p]] = f->Ax[p];
  double d = y[k];
  y[k] = 0;
  for (int q = f->Rp[k]; q < f->Rp[k + 1]; q++) {
    const int j = f->Rj[q], s = f->Rs[q];
    const double yj = y[j];
    y[j] = 0;
    for (int p = f->Lp[j]; p < s; p++)
      y[f->Li[p]] -= f->Lx[p] * yj;
    const double l = yj * f->invD[j];
    d -= l * yj;
    f->Lx[s] = l;
  }
  return d;
}

static tsg_status factor_scalar(tsgi_ldl *f) {
  double dmin = 0, dmax = 0;
  for (int k = 0; k < f->n; k++) {
    double d = factor_row(f, k);
    if (!(d > 0)) { /* not positive definite (or NaN): stop before dividing by it */
      for (int p = f->Ap[k]; p < f->Ap[k + 1]; p++)
        f->y[f->Ai[p]] = 0;
      return TSG_ERR_SINGULAR;
    }
    f->D[k] = d;
    f->invD[k] = 1.0 / d;
    if (k == 0 || d < dmin) dmin = d;
    if (d > dmax) dmax = d;
  }
  return dmin > 1e-13 * dmax ? TSG_OK : TSG_ERR_SINGULAR;
}

static void solve_scalar(tsgi_ldl *f, double *x) {
  const int n = f->n;
  double *w = f->y; /* zero between uses */
  for (int k = 0; k < n; k++)
    w[k] = x[f->perm[k]];
  for (int j = 0; j < n; j++) { /* L w = b */
    const double wj = w[j];
    for (int p = f->Lp[j]; p < f->Lp[j + 1]; p++)
      w[f->Li[p]] -= f->Lx[p] * wj;
  }
  for (int j = n - 1; j >= 0; j--) { /* D Lᵀ x = w */
    double s = w[j] * f->invD[j];
    for (int p = f->Lp[j]; p < f->Lp[j + 1]; p++)
      s -= f->Lx[p] * w[f->Li[p]];
    w[j] = s;
  }
  for (int k = 0; k < n; k++) {
    x[f->perm[k]] = w[k];
    w[k] = 0;
  }
}

/* ---- 3×3 blocks ---------------------------------------------------------------------- */

/* C −= A B (3×3, row-major); C −= Aᵀ B; C = Aᵀ B. */
static inline void mm3_sub(const double *A, const double *B, double *C) {
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      C[3 * r + c] -= A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c];
}
static inline void mtm3(const double *A, const double *B, double *C) {
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      C[3 * r + c] = A[r] * B[c] + A[3 + r] * B[3 + c] + A[6 + r] * B[6 + c];
}

/* Inverse of the symmetric 3×3 pivot block D (upper part used), by its LDLᵀ pivots
 * p1, p2, p3 (those of the scalar factorisation) and cofactors over det = p1 p2 p3: one
 * division for the inverse. Returns the smallest pivot and the largest in *pmax (a pivot
 * ≤ 0 returns it at once). */
static double inv_pivot3(const double *D, double *Di, double *pmax) {
  const double a = D[0], b = D[1], c = D[2], e = D[4], g = D[5], h = D[8];
  const double p1 = a, m2 = a * e - b * b; /* leading minors */
  const double c00 = e * h - g * g, c01 = c * g - b * h, c02 = b * g - c * e;
  const double det = a * c00 + b * c01 + c * c02;
  if (!(p1 > 0) || !(m2 > 0) || !(det > 0)) return 0.0;
  const double p2 = m2 / p1, p3 = det / m2, id = 1.0 / det;
  Di[0] = c00 * id;
  Di[1] = Di[3] = c01 * id;
  Di[2] = Di[6] = c02 * id;
  Di[4] = (a * h - c * c) * id;
  Di[5] = Di[7] = (b * c - a * g) * id;
  Di[8] = m2 * id;
  double lo = p1 < p2 ? p1 : p2, hi = p1 > p2 ? p1 : p2;
  *pmax = hi > p3 ? hi : p3;
  return lo < p3 ? lo : p3;
}

/* Block row k of L and the pivot block D_k (into f->D); y is zero on entry and return. */
static void factor_row3(tsgi_ldl *f, int k) {
  double *y = f->y, *Dk = f->D + 9 * k;
  for (int p = f->Ap[k]; p < f->Ap[k + 1]; p++)
    memcpy(y + 9 * f->Ai[p], f->Ax + 9 * p, 9 * sizeof(double));
  memcpy(Dk, y + 9 * k, 9 * sizeof(double));
  memset(y + 9 * k, 0, 9 * sizeof(double));
  for (int q = f->Rp[k]; q < f->Rp[k + 1]; q++) {
    const int j = f->Rj[q], s = f->Rs[q];
    double yj[9], *Ls = f->Lx + 9 * s;
    memcpy(yj, y + 9 * j, sizeof yj);
    memset(y + 9 * j, 0, sizeof yj);
    for (int p = f->Lp[j]; p < s; p++)
      mm3_sub(f->Lx + 9 * p, yj, y + 9 * f->Li[p]);
    mtm3(yj, f->invD + 9 * j, Ls); /* L_kj = y_jᵀ D_j⁻¹ */
    mm3_sub(Ls, yj, Dk);           /* D_k −= L_kj y_j */
  }
}

static tsg_status factor_block3(tsgi_ldl *f) {
  double pmin = 0, pmax = 0;
  for (int k = 0; k < f->n; k++) {
    factor_row3(f, k);
    double hi = 0, lo = inv_pivot3(f->D + 9 * k, f->invD + 9 * k, &hi);
    if (!(lo > 0)) return TSG_ERR_SINGULAR;
    if (k == 0 || lo < pmin) pmin = lo;
    if (hi > pmax) pmax = hi;
  }
  return pmin > 1e-13 * pmax ? TSG_OK : TSG_ERR_SINGULAR;
}

/* v −= A u, v −= Aᵀ u (3×3 times 3-vector). */
static inline void mv3_sub(const double *A, const double *u, double *v) {
  for (int r = 0; r < 3; r++)
    v[r] -= A[3 * r] * u[0] + A[3 * r + 1] * u[1] + A[3 * r + 2] * u[2];
}
static inline void mtv3_sub(const double *A, const double *u, double *v) {
  for (int r = 0; r < 3; r++)
    v[r] -= A[r] * u[0] + A[3 + r] * u[1] + A[6 + r] * u[2];
}

static void solve_block3(tsgi_ldl *f, double *x) {
  const int n = f->n;
  double *w = f->y; /* zero between uses */
  for (int k = 0; k < n; k++)
    memcpy(w + 3 * k, x + 3 * f->perm[k], 3 * sizeof(double));
  for (int j = 0; j < n; j++) /* L w = b */
    for (int p = f->Lp[j]; p < f->Lp[j + 1]; p++)
      mv3_sub(f->Lx + 9 * p, w + 3 * j, w + 3 * f->Li[p]);
  for (int j = n - 1; j >= 0; j--) { /* D Lᵀ x = w */
    const double *Di = f->invD + 9 * j, *wj = w + 3 * j;
    double s[3];
    for (int r = 0; r < 3; r++)
      s[r] = Di[3 * r] * wj[0] + Di[3 * r + 1] * wj[1] + Di[3 * r + 2] * wj[2];
    for (int p = f->Lp[j]; p < f->Lp[j + 1]; p++)
      mtv3_sub(f->Lx + 9 * p, w + 3 * f->Li[p], s);
    memcpy(w + 3 * j, s, sizeof s);
  }
  for (int k = 0; k < n; k++) {
    memcpy(x + 3 * f->perm[k], w + 3 * k, 3 * sizeof(double));
    memset(w + 3 * k, 0, 3 * sizeof(double));
  }
}

tsg_status tsgi_ldl_factor(tsgi_ldl *f) {
  return f->bs == 3 ? factor_block3(f) : factor_scalar(f);
}

void tsgi_ldl_solve(tsgi_ldl *f, double *x) {
  if (f->bs == 3)
    solve_block3(f, x);
  else
    solve_scalar(f, x);
}
