/* bdf on large models: a matrix-free Newton-Krylov solve with a sparse preconditioner.
 *
 * Design note. CVODE's Newton iteration solves (I − γJ) x = r with J = ∂f/∂y of the
 * reduced state y = [q; v; W]. With pins (class k ≥ 2) the reduced accelerations depend
 * on every coordinate of a chain through the constraint forces tc = S⁻¹(…): the inverse
 * of the sparse Schur complement is dense, and so is J (measured on class-2 towers: 57 %
 * of the entries of ∂q̈/∂(q, v) above 1e-12 of the largest at 150 bars, 94 % at 30;
 * docs/numerics.md §4.6). So the linear solve is SPGMR (SUNDIALS) with CVODE's
 * difference-quotient products Jv (one right-hand side each, exact up to rounding), and
 * only the preconditioner is sparse: the Jacobian of the same model *without* its
 * constraint rows (each bar by its closed form, the string, ground, fluid and friction
 * forces unchanged; for class 1 this IS the Jacobian). Its pattern is known from the
 * topology: the acceleration of bar i depends on the coordinates of i, of the bars its
 * strings reach and of its friction partners; in reduced coordinates a class spans the
 * bars that share it. Its entries are finite differences over colour groups of columns
 * that share no row (greedy distance-2 colouring, once): 2 × colours evaluations per
 * Jacobian instead of 2 nr + 5. With A = ∂q̈/∂q, B = ∂q̈/∂v (q̇ = v) the block system
 * [[I, −γI], [−γA, I − γB]] z = r is reduced to (I − γB − γ²A) z_v = r_v + γ A r_q,
 * z_q = r_q + γ z_v (the works rows get z = r), factorised by KLU (analysis once,
 * klu_refactor after). CVODE keeps the Jacobian for up to 50 steps (jok) and re-forms
 * the matrix with the new γ in between. */
#include "integration/integrate_impl.h"

#include <klu.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>

struct tsgi_stiff {
  tsg_model mfree; /* shallow copy of the model without its constraint rows */
  tsgi_dyn *dyn;   /* dynamics of mfree */
  int nr;
  int *colptr, *rowind; /* pattern of A and B, CSC nr × nr, sorted, with the diagonal */
  int *diag;            /* slot of each column's diagonal */
  double *Ax, *Bx, *Px; /* A, B and I − γB − γ²A */
  int ncolor;
  int *color_start, *color_cols; /* columns of each colour (CSR) */
  double *n, *nd, *acc0, *acc1, *keep, *zv, *h;
  klu_symbolic *sym;
  klu_numeric *num;
  klu_common com;
  double gamma; /* of the last factorisation */
  int have_j;
  long jac_evals, rhs_evals, factorizations;
};

double tsgi_bdf_limit_bytes = 1e9;
int tsgi_bdf_dense_max_ny = 80;

void tsgi_stiff_destroy(tsgi_stiff **pk) {
  if (!pk || !*pk) return;
  tsgi_stiff *k = *pk;
  if (k->num) klu_free_numeric(&k->num, &k->com);
  if (k->sym) klu_free_symbolic(&k->sym, &k->com);
  tsgi_dyn_destroy(&k->dyn);
  void *bufs[] = {k->colptr, k->rowind,      k->diag,       k->Ax, k->Bx,
                  k->Px,     k->color_start, k->color_cols, k->n,  k->nd,
                  k->acc0,   k->acc1,        k->keep,       k->zv, k->h};
  for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++)
    free(bufs[i]);
  free(k);
  *pk = NULL;
}

/* Bodies: bar i is body i (6 coordinates from 6i), particle j body nb + j (3 coordinates
 * from 6 nb + 3j; model_impl.h). */
static int node_body(const tsg_model *m, int e) {
  return e < 2 * m->nb ? e / 2 : m->nb + (e - 2 * m->nb);
}
static int coord_body(const tsg_model *m, int c) {
  return c < 6 * m->nb ? c / 6 : m->nb + (c - 6 * m->nb) / 3;
}
static int body_base(const tsg_model *m, int i) {
  return i < m->nb ? 6 * i : 6 * m->nb + 3 * (i - m->nb);
}

/* Bodies each body's accelerations depend on (itself, string neighbours, friction
 * partners), CSR over bodies; sorted and without repeats. */
static tsg_status bar_neighbours(const tsg_model *m, int **pstart, int **plist) {
  const int nb = m->nb + m->npart;
  int *cnt = calloc((size_t)nb + 1, sizeof(int));
  if (!cnt) return TSG_ERR_NOMEM;
  for (int s = 0; s < m->ns; s++) {
    cnt[node_body(m, m->s_node[2 * s])]++;
    cnt[node_body(m, m->s_node[2 * s + 1])]++;
  }
  for (int f = 0; f < m->nfric; f++)
    if (m->fric[f].bar_b >= 0) cnt[m->fric[f].bar_a]++, cnt[m->fric[f].bar_b]++;
  int *start = malloc(sizeof(int) * ((size_t)nb + 1));
  long total = 0;
  for (int i = 0; i < nb; i++)
    total += cnt[i] + 1;
  int *list = malloc(sizeof(int) * (size_t)(total > 0 ? total : 1));
  if (!start || !list) {
    free(cnt), free(start), free(list);
    return TSG_ERR_NOMEM;
  }
  start[0] = 0;
  for (int i = 0; i < nb; i++)
    start[i + 1] = start[i] + cnt[i] + 1;
  for (int i = 0; i < nb; i++) {
    list[start[i]] = i;
    cnt[i] = 1; /* fill position */
  }
#define PUT(a, b) (list[start[a] + cnt[a]++] = (b))
  for (int s = 0; s < m->ns; s++) {
    int a = node_body(m, m->s_node[2 * s]), b = node_body(m, m->s_node[2 * s + 1]);
    PUT(a, b);
    PUT(b, a);
  }
  for (int f = 0; f < m->nfric; f++)
    if (m->fric[f].bar_b >= 0) {
      PUT(m->fric[f].bar_a, m->fric[f].bar_b);
      PUT(m->fric[f].bar_b, m->fric[f].bar_a);
    }
#undef PUT
  free(cnt);
  *pstart = start;
  *plist = list;
  return TSG_OK;
}

static int cmp_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return x < y ? -1 : x > y;
}

/* Rows of column j (reduced class j): the classes of every coordinate of the bars in the
 * neighbourhoods of the bars class j touches. mark[] is a stamp array (nr). Returns the
 * count, rows written to out (may be NULL: count only). */
static int column_rows(const tsg_model *m, const int *nstart, const int *nlist, int j, int *mark,
                       int *out) {
  int cnt = 0;
  for (int p = m->class_start[j]; p < m->class_start[j + 1]; p++) {
    int bar = coord_body(m, m->class_coords[p]);
    for (int q = nstart[bar]; q < nstart[bar + 1]; q++) {
      int nbar = nlist[q], base = body_base(m, nbar), nlc = nbar < m->nb ? 6 : 3;
      for (int lc = 0; lc < nlc; lc++) {
        int r = m->coord_class[base + lc];
        if (r < 0 || mark[r] == j) continue;
        mark[r] = j;
        if (out) out[cnt] = r;
        cnt++;
      }
    }
  }
  return cnt;
}

static tsg_status build_pattern(tsgi_stiff *k, const tsg_model *m, double *bytes) {
  const int nr = m->nr;
  int *nstart = NULL, *nlist = NULL;
  tsg_status st = bar_neighbours(m, &nstart, &nlist);
  if (st) return st;
  int *mark = malloc(sizeof(int) * (size_t)nr);
  k->colptr = malloc(sizeof(int) * ((size_t)nr + 1));
  if (!mark || !k->colptr) {
    st = TSG_ERR_NOMEM;
    goto done;
  }
  for (int r = 0; r < nr; r++)
    mark[r] = -1;
  k->colptr[0] = 0;
  for (int j = 0; j < nr; j++)
    k->colptr[j + 1] = k->colptr[j] + column_rows(m, nstart, nlist, j, mark, NULL);
  const size_t nnz = (size_t)k->colptr[nr];
  /* A, B, P values, row indices; KLU's factors come on top (checked after analysis) */
  *bytes = (double)nnz * (3 * sizeof(double) + sizeof(int));
  if (*bytes > tsgi_bdf_limit_bytes) {
    st = TSG_ERR_TOO_LARGE;
    goto done;
  }
  k->rowind = malloc(sizeof(int) * nnz);
  k->Ax = calloc(nnz, sizeof(double));
  k->Bx = calloc(nnz, sizeof(double));
  k->Px = calloc(nnz, sizeof(double));
  k->diag = malloc(sizeof(int) * (size_t)nr);
  if (!k->rowind || !k->Ax || !k->Bx || !k->Px || !k->diag) {
    st = TSG_ERR_NOMEM;
    goto done;
  }
  for (int r = 0; r < nr; r++)
    mark[r] = -1;
  for (int j = 0; j < nr; j++) {
    int *rows = k->rowind + k->colptr[j];
    int c = column_rows(m, nstart, nlist, j, mark, rows);
    qsort(rows, (size_t)c, sizeof(int), cmp_int);
    k->diag[j] = -1;
    for (int p = 0; p < c; p++)
      if (rows[p] == j) k->diag[j] = k->colptr[j] + p;
    if (k->diag[j] < 0) { /* cannot happen: a class touches its own bar */
      st = TSG_ERR_STATE;
      goto done;
    }
  }
done:
  free(nstart);
  free(nlist);
  free(mark);
  return st;
}

/* Greedy colouring: columns of one colour share no row. The pattern is structurally
 * symmetric (the dependence between bars is), so the columns that share a row with
 * column j are the columns listed in the rows of column j. */
static tsg_status build_colors(tsgi_stiff *k) {
  const int nr = k->nr;
  int *color = malloc(sizeof(int) * (size_t)nr);
  int *forbid = malloc(sizeof(int) * ((size_t)nr + 1));
  if (!color || !forbid) {
    free(color), free(forbid);
    return TSG_ERR_NOMEM;
  }
  for (int c = 0; c <= nr; c++)
    forbid[c] = -1;
  int ncolor = 0;
  for (int j = 0; j < nr; j++) {
    for (int p = k->colptr[j]; p < k->colptr[j + 1]; p++) {
      int r = k->rowind[p];
      for (int q = k->colptr[r]; q < k->colptr[r + 1]; q++) {
        int j2 = k->rowind[q];
        if (j2 < j) forbid[color[j2]] = j;
      }
    }
    int c = 0;
    while (forbid[c] == j)
      c++;
    color[j] = c;
    if (c + 1 > ncolor) ncolor = c + 1;
  }
  free(forbid);
  k->ncolor = ncolor;
  k->color_start = calloc((size_t)ncolor + 1, sizeof(int));
  k->color_cols = malloc(sizeof(int) * (size_t)nr);
  if (!k->color_start || !k->color_cols) {
    free(color);
    return TSG_ERR_NOMEM;
  }
  for (int j = 0; j < nr; j++)
    k->color_start[color[j] + 1]++;
  for (int c = 0; c < ncolor; c++)
    k->color_start[c + 1] += k->color_start[c];
  int *fill = malloc(sizeof(int) * (size_t)ncolor);
  if (!fill) {
    free(color);
    return TSG_ERR_NOMEM;
  }
  memcpy(fill, k->color_start, sizeof(int) * (size_t)ncolor);
  for (int j = 0; j < nr; j++)
    k->color_cols[fill[color[j]]++] = j;
  free(fill);
  free(color);
  return TSG_OK;
}

tsg_status tsgi_stiff_create(const tsg_model *m, tsgi_stiff **out, double *bytes) {
  *out = NULL;
  *bytes = 0;
  tsgi_stiff *k = calloc(1, sizeof *k);
  if (!k) return TSG_ERR_NOMEM;
  k->mfree = *m;
  k->mfree.np = 0; /* the bars by their closed form: no constraint solve */
  k->nr = m->nr;
  tsg_status st = build_pattern(k, m, bytes);
  if (!st) st = build_colors(k);
  if (!st) st = tsgi_dyn_create(&k->mfree, TSG_SOLVER_AUTO, &k->dyn);
  const size_t nc = (size_t)m->ncoord, nr = (size_t)m->nr;
  if (!st) {
    k->n = malloc(sizeof(double) * nc);
    k->nd = malloc(sizeof(double) * nc);
    k->keep = malloc(sizeof(double) * nc);
    k->acc0 = malloc(sizeof(double) * nr);
    k->acc1 = malloc(sizeof(double) * nr);
    k->zv = malloc(sizeof(double) * nr);
    k->h = malloc(sizeof(double) * nr);
    if (!k->n || !k->nd || !k->keep || !k->acc0 || !k->acc1 || !k->zv || !k->h) st = TSG_ERR_NOMEM;
  }
  if (!st) {
    klu_defaults(&k->com);
    k->sym = klu_analyze(k->nr, k->colptr, k->rowind, &k->com);
    if (!k->sym) st = k->com.status == KLU_OUT_OF_MEMORY ? TSG_ERR_NOMEM : TSG_ERR_STATE;
  }
  if (!st) {
    /* KLU's factors (its estimate of L and U) and their indices */
    *bytes += (k->sym->lnz + k->sym->unz) * (double)(sizeof(double) + sizeof(int));
    if (*bytes > tsgi_bdf_limit_bytes) st = TSG_ERR_TOO_LARGE;
  }
  if (st) {
    tsgi_stiff_destroy(&k);
    return st;
  }
  *out = k;
  return TSG_OK;
}

int tsgi_stiff_colors(const tsgi_stiff *k) {
  return k ? k->ncolor : 0;
}
long tsgi_stiff_nnz(const tsgi_stiff *k) {
  return k ? k->colptr[k->nr] : 0;
}
long tsgi_stiff_jac_evals(const tsgi_stiff *k) {
  return k ? k->jac_evals : 0;
}

double tsgi_stiff_entry(const tsgi_stiff *k, int row, int col, int velocity) {
  const double *vals = velocity ? k->Bx : k->Ax;
  for (int q = k->colptr[col]; q < k->colptr[col + 1]; q++)
    if (k->rowind[q] == row) return vals[q];
  return 0.0;
}

/* Reduced accelerations of the model without constraints at (t, n, nd). */
static int free_accel(tsg_sim *s, tsgi_stiff *k, double t, double *acc) {
  tsg_status st = tsgi_dyn_eval(k->dyn, t, k->n, k->nd, NULL, acc);
  k->rhs_evals++;
  s->rhs_evals++;
  if (st) return 1; /* recoverable: CVODE retries with a smaller step */
  for (int i = 0; i < k->nr; i++)
    if (!isfinite(acc[i])) return 1;
  return 0;
}

/* A = ∂q̈/∂q (velocity 0) and B = ∂q̈/∂v (velocity 1) over the colour groups. */
static int jacobian_block(tsg_sim *s, tsgi_stiff *k, double t, const double *yv, int velocity) {
  const tsg_model *m = s->m;
  double *x = velocity ? k->nd : k->n, *vals = velocity ? k->Bx : k->Ax;
  const double *y = yv + (velocity ? k->nr : 0);
  const double sq = 1.4901161193847656e-08; /* √ε */
  for (int c = 0; c < k->ncolor; c++) {
    for (int p = k->color_start[c]; p < k->color_start[c + 1]; p++) {
      int j = k->color_cols[p];
      double h = sq * fmax(fabs(y[j]), velocity ? 1e-2 : 1e-1);
      k->h[j] = h;
      for (int a = m->class_start[j]; a < m->class_start[j + 1]; a++) {
        int co = m->class_coords[a];
        k->keep[co] = x[co];
        x[co] += h * m->class_w[j];
      }
    }
    if (free_accel(s, k, t, k->acc1)) return 1;
    for (int p = k->color_start[c]; p < k->color_start[c + 1]; p++) {
      int j = k->color_cols[p];
      for (int a = m->class_start[j]; a < m->class_start[j + 1]; a++) {
        int co = m->class_coords[a];
        x[co] = k->keep[co];
      }
      const double ih = 1.0 / k->h[j];
      for (int q = k->colptr[j]; q < k->colptr[j + 1]; q++) {
        int r = k->rowind[q];
        vals[q] = (k->acc1[r] - k->acc0[r]) * ih;
      }
    }
  }
  return 0;
}

int tsgi_stiff_psetup(double t, N_Vector yv, N_Vector fy, int jok, int *jcur, double gamma,
                      void *data) {
  tsg_sim *s = data;
  tsgi_stiff *k = s->stiff;
  (void)fy;
  *jcur = 0;
  if (!jok || !k->have_j) {
    const tsg_model *m = s->m;
    const double *y = N_VGetArrayPointer(yv);
    tsgi_expand(m, y, k->n, 0);
    tsgi_expand(m, y + m->nr, k->nd, 1);
    tsgi_dyn_set_rest_lengths(k->dyn, s->ctrl ? s->l0_ctrl : s->l0);
    if (free_accel(s, k, t, k->acc0)) return 1;
    if (jacobian_block(s, k, t, y, 0) || jacobian_block(s, k, t, y, 1)) return 1;
    k->have_j = 1;
    k->jac_evals++;
    *jcur = 1;
  }
  const long nnz = k->colptr[k->nr];
  const double g2 = gamma * gamma;
  for (long q = 0; q < nnz; q++)
    k->Px[q] = -gamma * k->Bx[q] - g2 * k->Ax[q];
  for (int j = 0; j < k->nr; j++)
    k->Px[k->diag[j]] += 1.0;
  k->gamma = gamma;
  k->factorizations++;
  if (k->num && klu_refactor(k->colptr, k->rowind, k->Px, k->sym, k->num, &k->com) &&
      klu_rcond(k->sym, k->num, &k->com) && k->com.rcond > 1e-12)
    return 0;
  if (k->num) klu_free_numeric(&k->num, &k->com); /* new pivots */
  k->num = klu_factor(k->colptr, k->rowind, k->Px, k->sym, &k->com);
  return k->num ? 0 : 1;
}

int tsgi_stiff_psolve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv, double gamma,
                      double delta, int lr, void *data) {
  tsg_sim *s = data;
  tsgi_stiff *k = s->stiff;
  (void)t, (void)yv, (void)fy, (void)gamma, (void)delta, (void)lr;
  const int nr = k->nr;
  const double *r = N_VGetArrayPointer(rv);
  double *z = N_VGetArrayPointer(zv);
  const double g = k->gamma; /* the matrix factorised */
  memcpy(k->zv, r + nr, sizeof(double) * (size_t)nr);
  for (int j = 0; j < nr; j++) { /* + γ A r_q */
    const double rq = g * r[j];
    if (rq == 0) continue;
    for (int q = k->colptr[j]; q < k->colptr[j + 1]; q++)
      k->zv[k->rowind[q]] += k->Ax[q] * rq;
  }
  if (!klu_solve(k->sym, k->num, nr, 1, k->zv, &k->com)) return 1;
  for (int j = 0; j < nr; j++)
    z[j] = r[j] + g * k->zv[j];
  memcpy(z + nr, k->zv, sizeof(double) * (size_t)nr);
  for (int i = 2 * nr; i < s->ny; i++)
    z[i] = r[i];
  return 0;
}

void tsgi_stiff_restart(tsgi_stiff *k) {
  if (k) k->have_j = 0;
}

/* Mass a string end moves against: a quarter of each bar at its file node (a force
 * across a free rod's end), with its added mass, plus point masses there; INFINITY for a
 * fixed node. */
static double node_mass(const tsg_model *m, int end) {
  const int f = m->end_file_node[end];
  double mass = 0;
  int fixed = 1;
  for (int p = m->fnode_start[f]; p < m->fnode_start[f + 1]; p++) {
    int e = m->fnode_ends[p];
    if (e < 2 * m->nb) mass += 0.25 * (m->mb[e / 2] + m->mA[e / 2]);
    mass += m->end_mass[e];
    for (int c = 0; c < 3; c++)
      if (m->coord_class[3 * e + c] >= 0) fixed = 0;
  }
  return fixed ? INFINITY : mass;
}

tsgi_stiffness tsgi_stiffness_of(const tsg_model *m) {
  tsgi_stiffness r = {0, 0, 0, -1};
  for (int s = 0; s < m->ns; s++) {
    const double m1 = node_mass(m, m->s_node[2 * s]), m2 = node_mass(m, m->s_node[2 * s + 1]);
    const double mu = isinf(m1) ? m2 : isinf(m2) ? m1 : m1 * m2 / (m1 + m2);
    const double k = m->s_k[s], c = m->s_mu[s];
    if (!(mu > 0) || isinf(mu)) continue;
    const double w = sqrt(k / mu), z = c / (2.0 * sqrt(k * mu));
    /* roots of μ x'' + c x' + k x: |fast| and the rate an integrator must follow */
    const double fast = z >= 1 ? w * (z + sqrt(z * z - 1)) : w;
    const double slow = z >= 1 ? w * (z - sqrt(z * z - 1)) : w;
    if (fast > r.fast) r.fast = fast, r.zeta = z, r.string = s;
    if (slow > r.follow) r.follow = slow;
  }
  return r;
}

/* bdf when dp45 would be held by stability: the fastest string mode asks dp45 for more
 * than TSGI_AUTO_STEPS steps per simulated second (its real stability bound is about
 * 3.3/|λ|), and every string mode bdf has to follow (the oscillation of an underdamped
 * string, the slow root of an overdamped one) is TSGI_AUTO_RATIO times slower than that
 * fastest root: measured on 300-bar class-2 towers (docs/numerics.md §4.6). */
tsg_method tsgi_auto_method(const tsg_model *m, const tsg_sim_options *o) {
  (void)o;
  tsgi_stiffness r = tsgi_stiffness_of(m);
  const int stiff = r.fast / 3.3 >= TSGI_AUTO_STEPS && r.fast >= TSGI_AUTO_RATIO * r.follow;
  return stiff ? TSG_METHOD_BDF : TSG_METHOD_DP45;
}
