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
 *    semi-definite), the condition P n̈ = 0 gives (P G Pᵀ) tc = −P M⁻¹ φ, an np×np
 *    symmetric positive definite system (for independent constraints) factorised as
 *    L D Lᵀ (sparse_ldl.c: AMD ordering and symbolic analysis once; per call a numeric
 *    factorisation that divides once per row). S is assembled in place: each bar adds its
 *    12 × 12 block of G, as four 3×3 blocks, through precomputed (slot, entry) terms into
 *    the upper triangle. An anchored bar (a uniform bar with one end fixed in all three
 *    axes and no other row) touches only its own three rows, a diagonal block of S with
 *    a closed inverse: those rows stay out of S and are solved in anchored_solve.
 * All three give the same n̈ = P⊥ n̈c; the reduced accelerations are P⊥ᵀ n̈.
 * TSG_SOLVER_AUTO takes the sparse path for every constrained model (linear in the
 * number of bars, and the cheapest from 3 bars on; docs/benchmarks.md). The dense paths
 * stay for checks and for their condition estimates.
 *
 * One evaluation is a sequence of stages (tsgi_dyn_eval): geometry (b, ḃ, 1/l², ω per
 * bar, computed once) → string forces (with the constant loads and the ground, forces.c)
 * → fluid (fR, τR per bar) → external torques (joint friction) → per-bar right-hand sides
 * and unconstrained accelerations → constrained solve → powers. The commonest models
 * (uniform bars, no rows of P but anchored bars', no joint friction, a uniform flow
 * without surface or strips) take the lean pass instead after the strings (lean.c): every
 * per-bar stage in one pass, two bars at a time, to the same bits. Every buffer is allocated
 * by tsgi_dyn_create; an evaluation allocates nothing. Divisions by constants (bar masses)
 * are done once there too.
 */
#include "dynamics/dynamics.h"

#include <dlfcn.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"
#include "dynamics/bar_mass.h"
#include "dynamics/lean.h"
#include "dynamics/sparse_ldl.h"
#include "fluid/fluid.h"

/* Dense paths (LU, Π): the paper's A and LAPACK's work arrays. */
typedef struct {
  double *A, *AF, *phi, *x, *Rs, *Cs, *Pi, *work;
  lapack_int *ipiv, *iwork;
} dense_ws;

/* Sparse path: S = P G Pᵀ and the terms that assemble it. An anchored bar (one end fixed
 * in all three axes, no other row on the bar) is solved in closed form and its three rows
 * stay out of S: S is over the other nsp rows. */
typedef struct {
  signed char *anchor;      /* nb: the fixed end (0 or 1) of an anchored bar, else −1 */
  int nsp;                  /* rows in S */
  int *row_of;              /* nsp: the row of P of each row of S */
  int *brow_start, *brows;  /* rows of S touching each body (CSR by body) */
  double *rhs;              /* nsp: right-hand side, then solution, of S tc = −P M⁻¹ φ */
  tsgi_ldl *ldl;            /* NULL when every constrained bar is anchored */
  int *term_start;          /* nb + 1: the assembly terms of each bar */
  int *term_split;          /* nb: bar i's terms before it store (first visit), after add */
  int *term_slot;           /* value slot of each term */
  unsigned char *term_code; /* entry of the bar's signed G blocks (bar_G_blocks) */
} sparse_ws;

struct tsgi_dyn {
  const tsg_model *m;
  const double *l0; /* string rest lengths (the model's, or an actuated copy) */
  tsg_solver solver;
  int nb, nc, nr, np;
  int nbody; /* bars, then particles (each particle a body of 3 coordinates) */
  double *inv_mb, *inv_mt, *mb12, *mA12; /* per bar: 1/mb, 1/(mb + mA), mb/12, mA/12 */
  double *b, *bd, *inv_l2, *omega;       /* geometry of the evaluation, per bar */
  int general;      /* per-bar mass matrices (bar_mass.h): point masses or a free surface */
  tsgi_bar_mass *M; /* general: each bar's mass at this evaluation */
  double *minv;     /* general: 1/a and g along the bar, the normal inverse p, q, s (5 per bar) */
  tsgi_wet *wet;    /* general: each bar's wetted segment */
  double *pinv;     /* general: 1/(m + sphere added mass) of each particle */
  unsigned char *fixed_bar; /* bars whose six coordinates are all fixed (a pile, an anchor) */
  double *f, *tau, *fR, *Fr, *Fb, *acc, *fc, *tc; /* stage outputs */
  int lean;             /* 0: the stages; 1: the lean pass one bar at a time; 2: in pairs */
  tsgi_lean ln;         /* the lean pass's inputs (lean.h) */
  tsgi_fluid_coef *fco; /* lean, in a fluid: each bar's fluid constants */
  double *react;        /* lean with anchored bars: their reactions (3 per bar) */
  tsgi_power power;
  double rcond;
  int *bar_row_start, *bar_rows; /* rows of P touching each bar (CSR) */
  dense_ws dn;
  sparse_ws sp;
};

void tsgi_expand(const tsg_model *m, const double *q, double *n, int velocity) {
  for (int c = 0; c < m->ncoord; c++) {
    int k = m->coord_class[c];
    n[c] = k < 0 ? (velocity ? 0.0 : m->coord_fixed[c]) : q[k] * m->class_w[k];
  }
}

/* Free classes hold no fixed part (P†d vanishes on them): positions and velocities
   reduce alike. */
void tsgi_reduce(const tsg_model *m, const double *n, double *q) {
  for (int k = 0; k < m->nr; k++) {
    double s = 0;
    for (int p = m->class_start[k]; p < m->class_start[k + 1]; p++)
      s += n[m->class_coords[p]];
    q[k] = s * m->class_w[k];
  }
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
long tsgi_dyn_factor_nnz(const tsgi_dyn *d) {
  return d->sp.ldl ? tsgi_ldl_factor_nnz(d->sp.ldl) : 0;
}
double tsgi_dyn_rcond(const tsgi_dyn *d) {
  return d->rcond;
}

void tsgi_dyn_destroy(tsgi_dyn **pd) {
  if (!pd || !*pd) return;
  tsgi_dyn *d = *pd;
  double *bufs[] = {d->inv_mb, d->mb12,  d->mA12,  d->inv_mt, d->b,     d->bd,
                    d->inv_l2, d->omega, d->f,     d->tau,    d->fR,    d->Fr,
                    d->Fb,     d->acc,   d->fc,    d->tc,     d->dn.A,  d->dn.AF,
                    d->dn.phi, d->dn.x,  d->dn.Rs, d->dn.Cs,  d->dn.Pi, d->dn.work};
  for (size_t k = 0; k < sizeof bufs / sizeof bufs[0]; k++)
    free(bufs[k]);
  free(d->M);
  free(d->minv);
  free(d->wet);
  free(d->pinv);
  free(d->fixed_bar);
  free(d->fco);
  free(d->react);
  free(d->bar_row_start);
  free(d->bar_rows);
  free(d->dn.ipiv);
  free(d->dn.iwork);
  free(d->sp.term_start);
  free(d->sp.term_split);
  free(d->sp.term_slot);
  free(d->sp.term_code);
  free(d->sp.anchor);
  free(d->sp.row_of);
  free(d->sp.brow_start);
  free(d->sp.brows);
  free(d->sp.rhs);
  tsgi_ldl_destroy(&d->sp.ldl);
  free(d);
  *pd = NULL;
}

/* ---- set-up ------------------------------------------------------------------------- */

/* OpenBLAS runs its dense kernels single-threaded unless TSG_BLAS_THREADS asks for more
 * (or OPENBLAS_NUM_THREADS is set): the dense solves here are small, and a second BLAS
 * thread only spins beside the integrator. Looked up at run time, so another BLAS works
 * unchanged. */
static void blas_threads_once(void) {
  static int done = 0;
  if (done || getenv("OPENBLAS_NUM_THREADS")) return;
  done = 1;
  const char *want = getenv("TSG_BLAS_THREADS");
  int n = want ? atoi(want) : 1;
  void *self = dlopen(NULL, RTLD_LAZY);
  void *sym = self ? dlsym(self, "openblas_set_num_threads") : NULL;
  if (sym && n >= 1) {
    void (*set)(int);
    memcpy(&set, &sym, sizeof set);
    set(n);
  }
  if (self) dlclose(self);
}

/* Body of coordinate c: bar c/6, or particle j = (c − 6 nb)/3 as body nb + j. */
static inline int body_of(const tsgi_dyn *d, int c) {
  return c < 6 * d->nb ? c / 6 : d->nb + (c - 6 * d->nb) / 3;
}

/* First coordinate of body i. */
static inline int body_base(const tsgi_dyn *d, int i) {
  return i < d->nb ? 6 * i : 6 * d->nb + 3 * (i - d->nb);
}

/* Rows of P touching each body (CSR by body). */
static tsg_status build_bar_rows(tsgi_dyn *d) {
  const tsg_model *m = d->m;
  d->bar_row_start = calloc((size_t)d->nbody + 1, sizeof(int));
  d->bar_rows = malloc(sizeof(int) * 2 * ((size_t)d->np + 1));
  int *fill = calloc((size_t)d->nbody + 1, sizeof(int));
  if (!d->bar_row_start || !d->bar_rows || !fill) {
    free(fill);
    return TSG_ERR_NOMEM;
  }
  for (int pass = 0; pass < 2; pass++) {
    for (int a = 0; a < d->np; a++) {
      int ba = body_of(d, m->prow[a].plus);
      int bm = m->prow[a].minus >= 0 ? body_of(d, m->prow[a].minus) : -1;
      if (pass == 0) {
        d->bar_row_start[ba + 1]++;
        if (bm >= 0 && bm != ba) d->bar_row_start[bm + 1]++;
      } else {
        d->bar_rows[d->bar_row_start[ba] + fill[ba]++] = a;
        if (bm >= 0 && bm != ba) d->bar_rows[d->bar_row_start[bm] + fill[bm]++] = a;
      }
    }
    if (pass == 0)
      for (int i = 0; i < d->nbody; i++)
        d->bar_row_start[i + 1] += d->bar_row_start[i];
  }
  free(fill);
  return TSG_OK;
}

/* Upper triangle of the pattern of S = P G Pᵀ by columns: rows a ≤ b interact when they
 * touch a common bar. Linear in the number of (bar, row, row) triples: each column's
 * rows are gathered bar by bar, sorted in place (a handful per column), duplicates
 * dropped. */
static tsg_status schur_pattern(const tsgi_dyn *d, int **Sp_out, int **Si_out) {
  const int nb = d->nbody, np = d->sp.nsp; /* every body, bars and particles */
  const int *rs = d->sp.brow_start, *rows = d->sp.brows;
  long npairs = 0;
  for (int i = 0; i < nb; i++)
    npairs += (long)(rs[i + 1] - rs[i]) * (rs[i + 1] - rs[i]);
  if (npairs > 2147483647L) return TSG_ERR_TOO_LARGE;
  int *Sp = calloc((size_t)np + 1, sizeof(int)), *fill = malloc(sizeof(int) * ((size_t)np + 1));
  int *Si = malloc(sizeof(int) * (size_t)(npairs + 1));
  if (!Sp || !fill || !Si) {
    free(Sp);
    free(fill);
    free(Si);
    return TSG_ERR_NOMEM;
  }
  for (int i = 0; i < nb; i++)
    for (int s = rs[i]; s < rs[i + 1]; s++)
      for (int p = rs[i]; p < rs[i + 1]; p++)
        if (rows[p] <= rows[s]) Sp[rows[s] + 1]++;
  for (int b = 0; b < np; b++)
    Sp[b + 1] += Sp[b];
  memcpy(fill, Sp, sizeof(int) * (size_t)np);
  for (int i = 0; i < nb; i++)
    for (int s = rs[i]; s < rs[i + 1]; s++)
      for (int p = rs[i]; p < rs[i + 1]; p++)
        if (rows[p] <= rows[s]) Si[fill[rows[s]]++] = rows[p];
  int nnz = 0, lo = 0;
  for (int b = 0; b < np; b++) {
    const int hi = Sp[b + 1];           /* column b's candidates are [lo, hi), compacted to nnz */
    for (int x = lo + 1; x < hi; x++) { /* insertion sort */
      int v = Si[x], y = x - 1;
      for (; y >= lo && Si[y] > v; y--)
        Si[y + 1] = Si[y];
      Si[y + 1] = v;
    }
    for (int x = lo; x < hi; x++)
      if (x == lo || Si[x] != Si[x - 1]) Si[nnz++] = Si[x];
    Sp[b + 1] = nnz;
    lo = hi;
  }
  free(fill);
  *Sp_out = Sp;
  *Si_out = Si;
  return TSG_OK;
}

/* Local coordinate (0..5 on a bar, 0..2 on a particle) of coordinate c on body i, or −1. */
static int local_coord(const tsgi_dyn *d, int c, int i) {
  return c >= 0 && body_of(d, c) == i ? c - body_base(d, i) : -1;
}

/* The terms of bar i's contribution to S (count only, with slot NULL). Entry (a, b) of S
 * gets, for each pair of signed coordinates (±, la) of row a and (±, lb) of row b on the
 * bar, ± G[la][lb]; the code names that entry among the bar's 72 signed block entries. */
static int bar_terms(const tsgi_dyn *d, int i, int *slot, unsigned char *code) {
  const int *rows = d->sp.brows, *rs = d->sp.brow_start, *row_of = d->sp.row_of;
  int q = 0;
  for (int s = rs[i]; s < rs[i + 1]; s++)
    for (int p = rs[i]; p < rs[i + 1]; p++) {
      if (rows[p] > rows[s]) continue; /* the upper triangle: each pair once */
      const tsg_prow *ra = &d->m->prow[row_of[rows[p]]], *rb = &d->m->prow[row_of[rows[s]]];
      const int la[2] = {local_coord(d, ra->plus, i), local_coord(d, ra->minus, i)};
      const int lb[2] = {local_coord(d, rb->plus, i), local_coord(d, rb->minus, i)};
      int where = slot ? tsgi_ldl_slot(d->sp.ldl, rows[p], rows[s]) : 0;
      for (int sa = 0; sa < 2; sa++)
        for (int sb = 0; sb < 2; sb++) {
          if (la[sa] < 0 || lb[sb] < 0) continue;
          if (slot) {
            int blk = 2 * (la[sa] / 3) + lb[sb] / 3, rc = 3 * (la[sa] % 3) + lb[sb] % 3;
            slot[q] = where;
            code[q] = (unsigned char)(9 * blk + rc + (sa != sb ? 36 : 0));
          }
          q++;
        }
    }
  return q;
}

/* Order each bar's terms: first those that visit their slot first (in bar order), which
 * store, then the others, which add; S needs no clearing before assembly. */
static tsg_status split_terms(tsgi_dyn *d) {
  sparse_ws *w = &d->sp;
  const int nnz = tsgi_ldl_nnz(w->ldl);
  char *seen = calloc((size_t)nnz + 1, 1);
  w->term_split = malloc(sizeof(int) * ((size_t)d->nbody + 1));
  if (!seen || !w->term_split) {
    free(seen);
    return TSG_ERR_NOMEM;
  }
  for (int i = 0; i < d->nbody; i++) {
    int lo = w->term_start[i], hi = w->term_start[i + 1], k = lo;
    for (int t = lo; t < hi; t++) {
      if (seen[w->term_slot[t]]) continue;
      seen[w->term_slot[t]] = 1;
      int sl = w->term_slot[t]; /* move term t to position k, keeping the others in order */
      unsigned char cd = w->term_code[t];
      memmove(w->term_slot + k + 1, w->term_slot + k, sizeof(int) * (size_t)(t - k));
      memmove(w->term_code + k + 1, w->term_code + k, (size_t)(t - k));
      w->term_slot[k] = sl;
      w->term_code[k++] = cd;
    }
    w->term_split[i] = k;
  }
  free(seen);
  return TSG_OK;
}

/* The fixed end of bar i if it is anchored (its only rows fix one end's three axes, and its
 * mass is the uniform bar's, whose end compliance has the closed inverse of
 * tsgi_anchored_accel), else −1. */
static int anchored_end(const tsgi_dyn *d, int i) {
  const int lo = d->bar_row_start[i], hi = d->bar_row_start[i + 1];
  if (d->general || d->fixed_bar[i] || hi - lo != 3) return -1;
  const int e = (d->m->prow[d->bar_rows[lo]].plus - 6 * i) / 3;
  unsigned axes = 0;
  for (int p = lo; p < hi; p++) {
    const tsg_prow *r = &d->m->prow[d->bar_rows[p]];
    const int lc = r->plus - 6 * i - 3 * e;
    if (r->minus >= 0 || lc < 0 || lc > 2) return -1;
    axes |= 1u << lc;
  }
  return axes == 7u ? e : -1;
}

/* Which rows go into S: every row but the anchored bars'; S's rows by body (CSR). */
static tsg_status sparse_rows(tsgi_dyn *d) {
  sparse_ws *w = &d->sp;
  const int nbody = d->nbody, np = d->np;
  int *srow = calloc((size_t)np + 1, sizeof(int)); /* 0: in S, −1: an anchored bar's */
  w->anchor = malloc((size_t)d->nb + 1);
  w->row_of = malloc(sizeof(int) * ((size_t)np + 1));
  w->rhs = calloc((size_t)np + 1, sizeof(double));
  w->brow_start = calloc((size_t)nbody + 1, sizeof(int));
  w->brows = malloc(sizeof(int) * 2 * ((size_t)np + 1));
  if (!srow || !w->anchor || !w->row_of || !w->rhs || !w->brow_start || !w->brows) {
    free(srow);
    return TSG_ERR_NOMEM;
  }
  for (int i = 0; i < d->nb; i++) {
    w->anchor[i] = (signed char)anchored_end(d, i);
    if (w->anchor[i] >= 0)
      for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++)
        srow[d->bar_rows[p]] = -1;
  }
  w->nsp = 0;
  for (int a = 0; a < np; a++)
    if (srow[a] == 0) w->row_of[w->nsp] = a, srow[a] = w->nsp++;
  int q = 0;
  for (int i = 0; i < nbody; i++) {
    for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++)
      if (srow[d->bar_rows[p]] >= 0) w->brows[q++] = srow[d->bar_rows[p]];
    w->brow_start[i + 1] = q;
  }
  free(srow);
  return TSG_OK;
}

static tsg_status build_sparse(tsgi_dyn *d) {
  tsg_status st = sparse_rows(d);
  if (st) return st;
  sparse_ws *w = &d->sp;
  w->term_start = calloc((size_t)d->nbody + 1, sizeof(int));
  if (!w->term_start) return TSG_ERR_NOMEM;
  if (w->nsp == 0) return TSG_OK; /* every constrained bar anchored: no S */
  int *Sp = NULL, *Si = NULL;
  st = schur_pattern(d, &Sp, &Si);
  if (!st) st = tsgi_ldl_analyze(w->nsp, Sp, Si, &w->ldl);
  free(Sp);
  free(Si);
  if (st) return st;
  long nt = 0;
  for (int i = 0; i < d->nbody; i++) {
    w->term_start[i] = (int)nt;
    nt += bar_terms(d, i, NULL, NULL);
    if (nt > 2147483647L) return TSG_ERR_TOO_LARGE;
  }
  w->term_start[d->nbody] = (int)nt;
  w->term_slot = malloc(sizeof(int) * (size_t)(nt + 1));
  w->term_code = malloc((size_t)nt + 1);
  if (!w->term_slot || !w->term_code) return TSG_ERR_NOMEM;
  for (int i = 0; i < d->nbody; i++)
    bar_terms(d, i, w->term_slot + w->term_start[i], w->term_code + w->term_start[i]);
  for (long t = 0; t < nt; t++)
    if (w->term_slot[t] < 0) return TSG_ERR_STATE; /* not in the pattern: cannot happen */
  return split_terms(d);
}

static tsg_status build_dense(tsgi_dyn *d) {
  size_t nc = (size_t)d->nc;
  double ncd = (double)nc;
  if (ncd * ncd * 8.0 * 3 > 4e9) return TSG_ERR_TOO_LARGE; /* dense paths are for small models */
  dense_ws *w = &d->dn;
  w->A = malloc(sizeof(double) * nc * nc);
  w->AF = malloc(sizeof(double) * nc * nc);
  w->phi = malloc(sizeof(double) * nc);
  w->x = malloc(sizeof(double) * nc);
  w->Rs = malloc(sizeof(double) * nc);
  w->Cs = malloc(sizeof(double) * nc);
  w->work = malloc(sizeof(double) * 4 * nc);
  w->ipiv = malloc(sizeof(lapack_int) * nc);
  w->iwork = malloc(sizeof(lapack_int) * nc);
  if (d->solver == TSG_SOLVER_PI) w->Pi = malloc(sizeof(double) * nc * nc);
  if (!w->A || !w->AF || !w->phi || !w->x || !w->Rs || !w->Cs || !w->work || !w->ipiv ||
      !w->iwork || (d->solver == TSG_SOLVER_PI && !w->Pi))
    return TSG_ERR_NOMEM;
  return TSG_OK;
}

/* Per-bar buffers and the constants 1/mb, 1/(mb + mA), mb/12, mA/12. */
static tsg_status alloc_bars(tsgi_dyn *d) {
  const size_t nc = (size_t)d->nc, n3 = 3 * (size_t)d->nb, nb = (size_t)d->nb + 1;
  double **six[] = {&d->f, &d->acc, &d->fc};
  double **three[] = {&d->b, &d->bd, &d->omega, &d->tau, &d->fR, &d->Fr, &d->Fb};
  double **one[] = {&d->inv_mb, &d->inv_mt, &d->mb12, &d->mA12, &d->inv_l2};
  for (size_t k = 0; k < sizeof six / sizeof six[0]; k++)
    if (!(*six[k] = calloc(nc + 1, sizeof(double)))) return TSG_ERR_NOMEM;
  for (size_t k = 0; k < sizeof three / sizeof three[0]; k++)
    if (!(*three[k] = calloc(n3 + 1, sizeof(double)))) return TSG_ERR_NOMEM;
  for (size_t k = 0; k < sizeof one / sizeof one[0]; k++)
    if (!(*one[k] = calloc(nb, sizeof(double)))) return TSG_ERR_NOMEM;
  if (!(d->tc = calloc((size_t)d->np + 1, sizeof(double)))) return TSG_ERR_NOMEM;
  for (int i = 0; i < d->nb; i++) {
    d->inv_mb[i] = 1.0 / d->m->mb[i];
    d->inv_mt[i] = 1.0 / (d->m->mb[i] + d->m->mA[i]);
    d->mb12[i] = d->m->mb[i] / 12.0;
    d->mA12[i] = d->m->mA[i] / 12.0;
  }
  if (!(d->fixed_bar = calloc(nb, 1))) return TSG_ERR_NOMEM;
  for (int i = 0; i < d->nb; i++)
    d->fixed_bar[i] = (unsigned char)tsgi_bar_fully_fixed(d->m, i);
  d->general = d->m->general_mass;
  if (!d->general) return TSG_OK;
  d->M = calloc(nb, sizeof *d->M);
  d->minv = calloc(5 * nb, sizeof(double));
  d->wet = calloc(nb, sizeof *d->wet);
  d->pinv = calloc((size_t)d->m->npart + 1, sizeof(double));
  if (!d->M || !d->minv || !d->wet || !d->pinv) return TSG_ERR_NOMEM;
  for (int i = 0; i < d->nb; i++)
    d->wet[i] = (tsgi_wet){1.0, 0.0, 1.0 / 12.0, 0.0, 0};
  return TSG_OK;
}

/* The lean pass (lean.h) serves uniform bars without joint friction, in vacuum or in a
 * uniform flow without a surface or strips, whose only rows of P are anchored bars' (on the
 * sparse path, where every row is an anchored bar's S is empty); in a fluid it takes each
 * bar's constants here. */
static tsg_status lean_setup(tsgi_dyn *d) {
  const tsg_model *m = d->m;
  const tsg_fluid_def *f = &m->fluid;
  const int uniform = !f->has_surface && !f->strip && f->flow == TSG_FLOW_UNIFORM;
  const int rows = d->np == 0 || (d->solver == TSG_SOLVER_SPARSE && d->sp.nsp == 0);
  d->lean = !d->general && rows && m->nfric == 0 && (!f->enabled || uniform) ? 2 : 0;
  if (!d->lean) return TSG_OK;
  if (f->enabled) {
    if (!(d->fco = malloc(sizeof *d->fco * ((size_t)d->nb + 1)))) return TSG_ERR_NOMEM;
    for (int i = 0; i < d->nb; i++)
      d->fco[i] = tsgi_fluid_coef_of(f, m->L[i], m->dia[i]);
  }
  d->ln = (tsgi_lean){d->nb, d->inv_mt, d->inv_mb, d->mb12,    d->mA12, m->mb,
                      m->mA, d->fco,    f,         m->gravity, NULL,    NULL};
  if (d->np > 0) {
    if (!(d->react = calloc(3 * (size_t)d->nb, sizeof(double)))) return TSG_ERR_NOMEM;
    d->ln.anchor = d->sp.anchor;
    d->ln.react = d->react;
  }
  return TSG_OK;
}

int tsgi_dyn_set_lean(tsgi_dyn *d, int mode) {
  if (!d->ln.inv_mt) return 0;
  d->lean = mode < 0 ? 0 : mode > 2 ? 2 : mode;
  return 1;
}

tsg_status tsgi_dyn_create(const tsg_model *m, tsg_solver solver, tsgi_dyn **out) {
  if (!m || !out) return TSG_ERR_ARG;
  *out = NULL;
  if (!m->finalized) return TSG_ERR_STATE;
  blas_threads_once();
  tsgi_dyn *d = calloc(1, sizeof *d);
  if (!d) return TSG_ERR_NOMEM;
  d->m = m;
  d->l0 = m->s_l0;
  d->nb = m->nb;
  d->nbody = m->nb + m->npart;
  d->nc = m->ncoord;
  d->nr = m->nr;
  d->np = m->np;
  if (d->np == 0)
    solver = TSG_SOLVER_AUTO; /* closed form */
  else if (solver == TSG_SOLVER_AUTO)
    solver = TSG_SOLVER_SPARSE; /* fastest at every size */
  d->solver = solver;
  tsg_status st = alloc_bars(d);
  if (!st && d->np > 0) st = build_bar_rows(d);
  if (!st && (solver == TSG_SOLVER_LU || solver == TSG_SOLVER_PI)) st = build_dense(d);
  if (!st && solver == TSG_SOLVER_SPARSE) st = build_sparse(d);
  if (!st) st = lean_setup(d);
  if (st) {
    tsgi_dyn_destroy(&d);
    return st;
  }
  *out = d;
  return TSG_OK;
}

/* ---- per-bar mass algebra ------------------------------------------------------------ */

/* Node accelerations of uniform bar i from F_r and F_b. */
static void bar_accel(const tsgi_dyn *d, int i, const double *Fr, const double *Fb, double *acc6) {
  tsgi_uniform_bar_accel(d->b + 3 * i, d->inv_l2[i], d->inv_mt[i], d->inv_mb[i], Fr, Fb, acc6);
}

/* A bar with all six coordinates fixed: its six fixing rows and its length constraint are
 * redundant, and G (which moves no end apart along the bar) would make S singular. Such a
 * bar does not move whatever G is, so it takes the unconstrained M⁻¹ instead: G plus, along
 * the bar, the nodal inverse of [[a, g], [g, c]] less its constrained part (1/a)[[1, 1],
 * [1, 1]]. Its reactions then split the axial load by the bar's mass (the split is
 * statically indeterminate). */
static void fixed_bar_compliance(const tsgi_dyn *d, int i, double G[36]) {
  const double *b = d->b + 3 * i, il2 = d->inv_l2[i];
  double a = d->m->mb[i], g = 0, c = a / 12.0;
  if (d->general) a = d->M[i].ax.a, g = d->M[i].ax.g, c = d->M[i].ax.c;
  const double det = a * c - g * g, q = 0.25 * a;
  const double d11 = (q + g + c) / det - 1 / a, d12 = -(q - c) / det - 1 / a;
  const double d22 = (q - g + c) / det - 1 / a;
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++) {
      double bb = b[r] * b[k] * il2;
      G[3 * r + k] += d11 * bb;
      G[9 + 3 * r + k] += d12 * bb;
      G[18 + 3 * r + k] += d12 * bb;
      G[27 + 3 * r + k] += d22 * bb;
    }
}

/* G = M⁻¹ D of bar i as its four 3×3 blocks (n1 n1, n1 n2, n2 n1, n2 n2; row-major, 36
 * values; the assembly takes codes 36.. as their negatives): with bb = b bᵀ/l², h = I − bb,
 * a = 1/(mb + mA), c = 1/mb, G_same = c bb + 4 a h and G_other = c bb − 2 a h. */
static void bar_G_blocks(const tsgi_dyn *d, int i, double G[36]) {
  const double *b = d->b + 3 * i;
  const double il2 = d->inv_l2[i], a = d->inv_mt[i], c = d->inv_mb[i];
  for (int r = 0; r < 3; r++)
    for (int k = r; k < 3; k++) {
      double bb = b[r] * b[k] * il2, h = (r == k) - bb;
      double same = c * bb + 4.0 * a * h, other = c * bb - 2.0 * a * h;
      G[3 * r + k] = G[3 * k + r] = G[27 + 3 * r + k] = G[27 + 3 * k + r] = same;
      G[9 + 3 * r + k] = G[9 + 3 * k + r] = G[18 + 3 * r + k] = G[18 + 3 * k + r] = other;
    }
  if (d->fixed_bar[i]) fixed_bar_compliance(d, i, G);
}

/* ---- general bars (bar_mass.h): point masses, partial wetting ---------------------- */

/* Bar i's mass at this evaluation and its inverse: the rigid mass with the point masses
 * (and the added mass of their spheres while wetted), plus the wetted added mass. */
static void bar_mass_update(tsgi_dyn *d, int i, const double sphere_mA[2]) {
  const tsg_model *m = d->m;
  const tsgi_wet *w = d->wet + i;
  tsgi_bar_mass *M = d->M + i;
  *M = tsgi_bar_mass_rigid(m->mb[i], m->end_mass[2 * i] + sphere_mA[0],
                           m->end_mass[2 * i + 1] + sphere_mA[1]);
  tsgi_bar_mass_add_fluid(M, m->mA[i] * w->phi, w->sc, w->s2);
  double *mi = d->minv + 5 * i, det = M->nr.a * M->nr.c - M->nr.g * M->nr.g;
  mi[0] = 1.0 / M->ax.a;
  mi[1] = M->ax.g;
  mi[2] = M->nr.c / det;
  mi[3] = -M->nr.g / det;
  mi[4] = M->nr.a / det;
}

/* Node accelerations of a general bar from the force Fr on its centre, the normal
 * generalised force Qn on b and b̈'s part along b, bdd_ax b (−‖ḃ‖²/l² b, or 0 for
 * constraint forces): along b, a r̈ + g b̈ = Fr; normal to it, the 2×2 inverse. */
static void bar_accel_general(const tsgi_dyn *d, int i, const double *Fr, const double *Qn,
                              double bdd_ax, double *acc6) {
  const double *b = d->b + 3 * i, *mi = d->minv + 5 * i;
  const double sr = v3_dot(b, Fr) * d->inv_l2[i], rax = (sr - mi[1] * bdd_ax) * mi[0];
  for (int k = 0; k < 3; k++) {
    double frn = Fr[k] - sr * b[k];
    double rdd = rax * b[k] + mi[2] * frn + mi[3] * Qn[k];
    double bdd = bdd_ax * b[k] + mi[3] * frn + mi[4] * Qn[k];
    acc6[k] = rdd - 0.5 * bdd;
    acc6[3 + k] = rdd + 0.5 * bdd;
  }
}

/* G blocks of a general bar (layout of bar_G_blocks): with c = 1/a along the bar and the
 * normal inverse [[p, q], [q, s]], G11 = c bb + (p − q + s/4) h, G12 = G21 = c bb +
 * (p − s/4) h, G22 = c bb + (p + q + s/4) h. */
static void bar_G_blocks_general(const tsgi_dyn *d, int i, double G[36]) {
  const double *b = d->b + 3 * i, *mi = d->minv + 5 * i, il2 = d->inv_l2[i], c = mi[0];
  const double g11 = mi[2] - mi[3] + 0.25 * mi[4], g12 = mi[2] - 0.25 * mi[4];
  const double g22 = mi[2] + mi[3] + 0.25 * mi[4];
  for (int r = 0; r < 3; r++)
    for (int k = r; k < 3; k++) {
      double bb = b[r] * b[k] * il2, h = (r == k) - bb;
      G[3 * r + k] = G[3 * k + r] = c * bb + g11 * h;
      G[9 + 3 * r + k] = G[9 + 3 * k + r] = G[18 + 3 * r + k] = G[18 + 3 * k + r] =
          c * bb + g12 * h;
      G[27 + 3 * r + k] = G[27 + 3 * k + r] = c * bb + g22 * h;
    }
  if (d->fixed_bar[i]) fixed_bar_compliance(d, i, G);
}

/* G of particle j: (1/m) I as the first block (a particle's local coordinates are 0..2). */
static void particle_G_blocks(const tsgi_dyn *d, int j, double G[36]) {
  memset(G, 0, 36 * sizeof(double));
  for (int k = 0; k < 3; k++)
    G[4 * k] = d->pinv[j];
}

/* Accelerations of the particles: their nodal forces f (with the constraint forces when
 * add is set, added to acc) over their mass. */
static void particle_accel(tsgi_dyn *d, const double *f, int add) {
  for (int j = 0; j < d->m->npart; j++) {
    const int c = 6 * d->nb + 3 * j;
    for (int k = 0; k < 3; k++)
      d->acc[c + k] = (add ? d->acc[c + k] : 0.0) + d->pinv[j] * f[c + k];
  }
}

/* Accelerations G f6 of bar i from the constraint nodal forces f6, added to acc6. */
static void bar_accel_add_constraint(const tsgi_dyn *d, int i, const double *f6, double *acc6) {
  const double *b = d->b + 3 * i;
  double Fr[3], Fb[3], df[3], add[6];
  v3_add(f6, f6 + 3, Fr);
  v3_sub(f6 + 3, f6, df);
  v3_perp(b, d->inv_l2[i], df, Fb);
  v3_scale(Fb, 0.5, Fb);
  if (d->general)
    bar_accel_general(d, i, Fr, Fb, 0.0, add);
  else
    bar_accel(d, i, Fr, Fb, add);
  for (int k = 0; k < 6; k++)
    acc6[k] += add[k];
}

/* ---- stages of one evaluation ------------------------------------------------------- */

/* Geometry: b, ḃ, 1/l² and ω = b × ḃ / l² (eq. 30) of every bar. */
static void stage_geometry(tsgi_dyn *d, const double *n, const double *nd) {
  for (int i = 0; i < d->nb; i++) {
    double *b = d->b + 3 * i, *bd = d->bd + 3 * i, *om = d->omega + 3 * i;
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    v3_sub(nd + 6 * i + 3, nd + 6 * i, bd);
    d->inv_l2[i] = 1.0 / v3_dot(b, b);
    v3_cross(b, bd, om);
    v3_scale(om, d->inv_l2[i], om);
  }
}

/* Nodal forces: strings, constant loads and the ground (forces.c). */
static void stage_string_forces(tsgi_dyn *d, const double *n, const double *nd) {
  memset(&d->power, 0, sizeof d->power);
  tsgi_nodal_forces(d->m, d->l0, n, nd, d->f, &d->power);
  if (!d->lean) memset(d->tau, 0, sizeof(double) * 3 * (size_t)d->nb);
}

/* Fluid force fR at each bar's centre and torque τR (eq. 33-35), with their power; the
 * strings with a diameter (H4) first, as in the lean pass, so that both sum the powers in
 * one order. */
static void stage_fluid(tsgi_dyn *d, double t, const double *n, const double *nd) {
  const tsg_model *m = d->m;
  tsgi_fluid_strings(m, t, n, nd, d->f, &d->power);
  for (int i = 0; i < d->nb; i++) {
    double r[3], rd[3], tf[3], *fR = d->fR + 3 * i, *om = d->omega + 3 * i;
    for (int k = 0; k < 3; k++) {
      r[k] = 0.5 * (n[6 * i + k] + n[6 * i + 3 + k]);
      rd[k] = 0.5 * (nd[6 * i + k] + nd[6 * i + 3 + k]);
    }
    tsgi_fluid_bar_in in = {d->b + 3 * i, d->bd + 3 * i, r,        rd,   om,  d->inv_l2[i],
                            m->L[i],      m->dia[i],     m->mA[i], NULL, NULL};
    if (d->general && m->fluid.has_surface) {
      tsgi_fluid_wet(&m->fluid, m->gravity, t, r, d->b + 3 * i, d->wet + i);
      in.wet = d->wet + i;
    }
    tsgi_fluid_bar_ex(&m->fluid, m->gravity, t, &in, fR, tf, &d->power.fluid_dissipation);
    d->power.fluid += v3_dot(fR, rd) + v3_dot(tf, om);
    v3_add(d->tau + 3 * i, tf, d->tau + 3 * i);
  }
  if (d->general) tsgi_fluid_spheres(m, t, n, nd, d->f, &d->power);
}

/* General bars: each bar's mass at this evaluation (the wetted segments are known), and
 * each particle's. */
static void stage_mass(tsgi_dyn *d, double t, const double *n) {
  const tsg_model *m = d->m;
  for (int i = 0; i < d->nb; i++) {
    double smA[2];
    for (int e = 0; e < 2; e++)
      smA[e] = tsgi_fluid_sphere_added_mass(m, t, 2 * i + e, n + 6 * i + 3 * e);
    bar_mass_update(d, i, smA);
  }
  for (int j = 0; j < m->npart; j++) {
    const int e = 2 * d->nb + j;
    d->pinv[j] = 1.0 / (m->end_mass[e] + tsgi_fluid_sphere_added_mass(m, t, e, n + 3 * e));
  }
}

/* External torques on the bars: joint friction (eq. 49-50). */
static void stage_external_torques(tsgi_dyn *d) {
  if (d->m->nfric) tsgi_friction_torques(d->m, d->omega, d->tau, &d->power);
}

/* Per-bar right-hand sides F_r, F_b (eq. 37-38) and the unconstrained accelerations. */
static void stage_bar_rhs(tsgi_dyn *d) {
  const tsg_model *m = d->m;
  const int fluid = m->fluid.enabled;
  for (int i = 0; i < d->nb; i++) {
    const double *f1 = d->f + 6 * i, *f2 = f1 + 3, *b = d->b + 3 * i, *bd = d->bd + 3 * i;
    const double il2 = d->inv_l2[i];
    double *Fr = d->Fr + 3 * i, *Fb = d->Fb + 3 * i, df[3], bxt[3];
    v3_add(f1, f2, Fr);
    if (fluid) v3_add(Fr, d->fR + 3 * i, Fr); /* eq. 38 */
    v3_sub(f2, f1, df);
    v3_perp(b, il2, df, Fb);
    v3_scale(Fb, 0.5, Fb);
    v3_cross(b, d->tau + 3 * i, bxt);
    if (d->general) {
      v3_axpy(-il2, bxt, Fb);
      bar_accel_general(d, i, Fr, Fb, -v3_dot(bd, bd) * il2, d->acc + 6 * i);
      continue;
    }
    v3_axpy(-d->mb12[i] * v3_dot(bd, bd) * il2, b, Fb);
    v3_axpy(-il2, bxt, Fb); /* eq. 37 */
    bar_accel(d, i, Fr, Fb, d->acc + 6 * i);
  }
  if (d->general) particle_accel(d, d->f, 0);
}

/* ---- dense solves ------------------------------------------------------------------- */

/* Bar i's columns of M P⊥ in the paper's A (M per bar: [m/3 m/6; m/6 m/3], eq. 66). */
static void dense_mass_columns(tsgi_dyn *d, int i, const double mi[9]) {
  const tsg_model *m = d->m;
  const size_t nc = (size_t)d->nc;
  for (int lc = 0; lc < 6; lc++) {
    int q = m->coord_class[6 * i + lc];
    if (q < 0) continue;
    double w = m->class_w[q];
    int e = lc / 3, k = lc % 3;
    for (int e2 = 0; e2 < 2; e2++)
      for (int r = 0; r < 3; r++)
        d->dn.A[(size_t)q * nc + (size_t)(6 * i + 3 * e2 + r)] +=
            w * (e2 == e ? 1.0 / 3.0 : 1.0 / 6.0) * mi[3 * r + k];
  }
}

/* Bar i's entries of the columns −D Pᵀ: D = I − ½[Δ −Δ; −Δ Δ] (eq. 68). */
static void dense_constraint_columns(tsgi_dyn *d, int i, const double Dl[9]) {
  const tsg_model *m = d->m;
  const size_t nc = (size_t)d->nc;
  for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++) {
    int a2 = d->bar_rows[p];
    const tsg_prow *row = &m->prow[a2];
    for (int side = 0; side < 2; side++) {
      int lc = local_coord(d, side == 0 ? row->plus : row->minus, i);
      if (lc < 0) continue;
      double sg = side == 0 ? 1.0 : -1.0;
      int e = lc / 3, k = lc % 3;
      for (int e2 = 0; e2 < 2; e2++)
        for (int r = 0; r < 3; r++) {
          double Dv =
              (e2 == e && r == k ? 1.0 : 0.0) - 0.5 * (e2 == e ? 1.0 : -1.0) * Dl[3 * r + k];
          d->dn.A[(size_t)(d->nr + a2) * nc + (size_t)(6 * i + 3 * e2 + r)] -= sg * Dv;
        }
    }
  }
}

/* A general bar's nodal mass Mn and M G (its D: n̈ = n̈_free + G Pᵀ tc), 6×6 row-major. */
static void dense_general_blocks(const tsgi_dyn *d, int i, double Mn[36], double MG[36]) {
  const double *b = d->b + 3 * i, il2 = d->inv_l2[i];
  double G[36];
  for (int c = 0; c < 6; c++) {
    double e[6] = {0, 0, 0, 0, 0, 0}, f[6];
    e[c] = 1.0;
    tsgi_bar_mass_mul_nodal(d->M + i, b, il2, e, e + 3, f, f + 3);
    for (int r = 0; r < 6; r++)
      Mn[6 * r + c] = f[r];
  }
  bar_G_blocks_general(d, i, G);
  for (int r = 0; r < 6; r++)
    for (int c = 0; c < 6; c++) {
      if (d->fixed_bar[i]) { /* G = M⁻¹ (fixed_bar_compliance) */
        MG[6 * r + c] = r == c;
        continue;
      }
      double sum = 0;
      for (int j = 0; j < 6; j++)
        sum += Mn[6 * r + j] * G[9 * (2 * (j / 3) + c / 3) + 3 * (j % 3) + c % 3];
      MG[6 * r + c] = sum;
    }
}

/* A general bar's columns of A and its rows of φ (dense_mass_columns and
 * dense_constraint_columns with the bar's own Mn and M G). */
static void dense_assemble_general(tsgi_dyn *d, int i) {
  const tsg_model *m = d->m;
  const size_t nc = (size_t)d->nc;
  double Mn[36], MG[36];
  dense_general_blocks(d, i, Mn, MG);
  for (int r = 0; r < 6; r++) {
    double sum = 0;
    for (int c = 0; c < 6; c++)
      sum += Mn[6 * r + c] * d->acc[6 * i + c];
    d->dn.phi[6 * i + r] = sum;
  }
  for (int lc = 0; lc < 6; lc++) {
    int q = m->coord_class[6 * i + lc];
    if (q < 0) continue;
    for (int r = 0; r < 6; r++)
      d->dn.A[(size_t)q * nc + (size_t)(6 * i + r)] += m->class_w[q] * Mn[6 * r + lc];
  }
  for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++) {
    const tsg_prow *row = &m->prow[d->bar_rows[p]];
    for (int side = 0; side < 2; side++) {
      int lc = local_coord(d, side == 0 ? row->plus : row->minus, i);
      if (lc < 0) continue;
      for (int r = 0; r < 6; r++)
        d->dn.A[(size_t)(d->nr + d->bar_rows[p]) * nc + (size_t)(6 * i + r)] -=
            (side == 0 ? 1.0 : -1.0) * MG[6 * r + lc];
    }
  }
}

/* Particle j's columns of A and rows of φ: its mass m I, and D = I. */
static void dense_assemble_particle(tsgi_dyn *d, int j) {
  const tsg_model *m = d->m;
  const size_t nc = (size_t)d->nc;
  const int base = 6 * d->nb + 3 * j, body = d->nb + j;
  const double mass = 1.0 / d->pinv[j];
  for (int k = 0; k < 3; k++) {
    d->dn.phi[base + k] = mass * d->acc[base + k];
    int q = m->coord_class[base + k];
    if (q >= 0) d->dn.A[(size_t)q * nc + (size_t)(base + k)] += m->class_w[q] * mass;
  }
  for (int p = d->bar_row_start[body]; p < d->bar_row_start[body + 1]; p++) {
    const tsg_prow *row = &m->prow[d->bar_rows[p]];
    for (int side = 0; side < 2; side++) {
      int lc = local_coord(d, side == 0 ? row->plus : row->minus, body);
      if (lc >= 0)
        d->dn.A[(size_t)(d->nr + d->bar_rows[p]) * nc + (size_t)(base + lc)] -=
            side == 0 ? 1.0 : -1.0;
    }
  }
}

/* Fill the paper's A = [M P⊥, −D Pᵀ] (column-major) and φ = M n̈_free. */
static void dense_assemble(tsgi_dyn *d) {
  const tsg_model *m = d->m;
  memset(d->dn.A, 0, sizeof(double) * (size_t)d->nc * (size_t)d->nc);
  for (int i = 0; i < d->nb; i++) {
    if (d->general) {
      dense_assemble_general(d, i);
      continue;
    }
    const double *b = d->b + 3 * i, il2 = d->inv_l2[i], mb = m->mb[i], mA = m->mA[i];
    double mi[9], Dl[9];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        double bb = b[r] * b[c] * il2;
        mi[3 * r + c] = mb * (r == c) + mA * ((r == c) - bb);
        Dl[3 * r + c] = bb; /* Δ */
      }
    const double *a = d->acc + 6 * i;
    for (int e = 0; e < 2; e++)
      for (int r = 0; r < 3; r++) {
        double s = 0;
        for (int c = 0; c < 3; c++)
          s +=
              mi[3 * r + c] * ((e == 0 ? a[c] : a[3 + c]) / 3.0 + (e == 0 ? a[3 + c] : a[c]) / 6.0);
        d->dn.phi[6 * i + 3 * e + r] = s;
      }
    dense_mass_columns(d, i, mi);
    if (d->fixed_bar[i]) memset(Dl, 0, sizeof Dl); /* D = I: see fixed_bar_compliance */
    dense_constraint_columns(d, i, Dl);
  }
  for (int p = 0; p < m->npart; p++)
    dense_assemble_particle(d, p);
}

/* x = A⁻¹ φ by LAPACK's expert driver (equilibration, condition estimate). */
static tsg_status dense_lu(tsgi_dyn *d) {
  dense_ws *w = &d->dn;
  const lapack_int nc = d->nc;
  char equed = 'N';
  double rcond = 0, ferr = 0, berr = 0;
  lapack_int info = LAPACKE_dgesvx_work(LAPACK_COL_MAJOR, 'E', 'N', nc, 1, w->A, nc, w->AF, nc,
                                        w->ipiv, &equed, w->Rs, w->Cs, w->phi, nc, w->x, nc, &rcond,
                                        &ferr, &berr, w->work, w->iwork);
  d->rcond = rcond;
  if (info != 0 && info != nc + 1) return TSG_ERR_SINGULAR;
  return rcond > 1e-15 ? TSG_OK : TSG_ERR_SINGULAR;
}

/* Π = A Aᵀ, then x = Aᵀ Π⁻¹ φ (eq. 62-63), Π by Cholesky. */
static tsg_status dense_pi(tsgi_dyn *d) {
  dense_ws *w = &d->dn;
  const int nc = d->nc;
  const size_t un = (size_t)nc;
  for (size_t j = 0; j < un; j++)
    for (size_t i = 0; i <= j; i++) {
      double s = 0;
      for (size_t k = 0; k < un; k++)
        s += w->A[k * un + i] * w->A[k * un + j];
      w->Pi[j * un + i] = w->Pi[i * un + j] = s;
    }
  double anorm = LAPACKE_dlansy_work(LAPACK_COL_MAJOR, '1', 'U', nc, w->Pi, nc, w->work);
  if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', nc, w->Pi, nc) != 0) return TSG_ERR_SINGULAR;
  double rcond = 0;
  LAPACKE_dpocon_work(LAPACK_COL_MAJOR, 'U', nc, w->Pi, nc, anorm, &rcond, w->work, w->iwork);
  d->rcond = rcond;
  /* Π squares A's condition: a redundant constraint leaves rcond at rounding level
   * (~2e-16, measured) instead of failing dpotrf; refuse as the sparse pivots do (H9) */
  if (!(rcond > 1e-13)) return TSG_ERR_SINGULAR;
  if (LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'U', nc, 1, w->Pi, nc, w->phi, nc) != 0)
    return TSG_ERR_SINGULAR;
  for (size_t j = 0; j < un; j++) {
    double s = 0;
    for (size_t k = 0; k < un; k++)
      s += w->A[j * un + k] * w->phi[k];
    w->x[j] = s;
  }
  return TSG_OK;
}

static tsg_status solve_dense(tsgi_dyn *d, double *ndd, double *qdd) {
  dense_assemble(d);
  tsg_status st = d->solver == TSG_SOLVER_LU ? dense_lu(d) : dense_pi(d);
  if (st) return st;
  if (qdd) memcpy(qdd, d->dn.x, sizeof(double) * (size_t)d->nr);
  memcpy(d->tc, d->dn.x + d->nr, sizeof(double) * (size_t)d->np);
  tsgi_expand(d->m, d->dn.x, d->acc, 1);
  if (ndd) memcpy(ndd, d->acc, sizeof(double) * (size_t)d->nc);
  return TSG_OK;
}

/* ---- sparse solve ------------------------------------------------------------------- */

/* S = P G Pᵀ in place: each bar stores or adds its signed G entries through its terms
 * (every entry of S's pattern is visited, the first visit stores). */
static void schur_assemble(tsgi_dyn *d) {
  const sparse_ws *w = &d->sp;
  double *Sx = tsgi_ldl_values(w->ldl);
  for (int i = 0; i < d->nbody; i++) {
    double G[36];
    if (i >= d->nb)
      particle_G_blocks(d, i - d->nb, G);
    else if (d->general)
      bar_G_blocks_general(d, i, G);
    else
      bar_G_blocks(d, i, G);
    int t = w->term_start[i];
    for (; t < w->term_split[i]; t++) {
      const unsigned c = w->term_code[t]; /* codes 36.. are the negated entries */
      Sx[w->term_slot[t]] = c < 36 ? G[c] : -G[c - 36];
    }
    for (; t < w->term_start[i + 1]; t++) {
      const unsigned c = w->term_code[t];
      Sx[w->term_slot[t]] += c < 36 ? G[c] : -G[c - 36];
    }
  }
}

/* The constraint forces of anchored bar i's rows from the reaction at its fixed end e. */
static void anchored_rows(tsgi_dyn *d, int i, int e, const double react[3]) {
  for (int p = d->bar_row_start[i]; p < d->bar_row_start[i + 1]; p++) {
    const int a = d->bar_rows[p];
    d->tc[a] = react[d->m->prow[a].plus - 6 * i - 3 * e];
  }
}

/* Anchored bar i with end e fixed: the reaction stops that end (tsgi_anchored_accel, the
 * closed inverse of its block of S); its rows of tc are the reaction's components. */
static void anchored_solve(tsgi_dyn *d, int i, int e) {
  double react[3];
  tsgi_anchored_accel(d->b + 3 * i, d->inv_l2[i], d->m->mb[i], d->m->mA[i], e, d->acc + 6 * i,
                      react);
  anchored_rows(d, i, e, react);
}

/* The rows in S: tc = S⁻¹ (−P M⁻¹ φ), then the accelerations of the bodies they touch. */
static tsg_status solve_schur(tsgi_dyn *d) {
  const tsg_model *m = d->m;
  sparse_ws *w = &d->sp;
  schur_assemble(d);
  for (int s = 0; s < w->nsp; s++) {
    const tsg_prow *r = &m->prow[w->row_of[s]];
    w->rhs[s] = -(d->acc[r->plus] - (r->minus >= 0 ? d->acc[r->minus] : 0.0));
  }
  if (tsgi_ldl_factor(w->ldl)) return TSG_ERR_SINGULAR;
  tsgi_ldl_solve(w->ldl, w->rhs);
  memset(d->fc, 0, sizeof(double) * (size_t)d->nc);
  for (int s = 0; s < w->nsp; s++) {
    const tsg_prow *r = &m->prow[w->row_of[s]];
    d->tc[w->row_of[s]] = w->rhs[s];
    d->fc[r->plus] += w->rhs[s];
    if (r->minus >= 0) d->fc[r->minus] -= w->rhs[s];
  }
  for (int i = 0; i < d->nb; i++)
    if (w->brow_start[i + 1] > w->brow_start[i])
      bar_accel_add_constraint(d, i, d->fc + 6 * i, d->acc + 6 * i);
  particle_accel(d, d->fc, 1);
  return TSG_OK;
}

static tsg_status solve_sparse(tsgi_dyn *d, double *ndd, double *qdd) {
  for (int i = 0; i < d->nb; i++)
    if (d->sp.anchor[i] >= 0) anchored_solve(d, i, d->sp.anchor[i]);
  if (d->sp.nsp > 0) {
    tsg_status st = solve_schur(d);
    if (st) return st;
  }
  if (ndd) memcpy(ndd, d->acc, sizeof(double) * (size_t)d->nc);
  if (qdd) tsgi_reduce(d->m, d->acc, qdd);
  return TSG_OK;
}

/* Power −[ṙ; ḃ]ᵀ M_f [r̈; b̈] of a general bar's added masses M_f (the bar's and its
 * spheres'): its mass now less its rigid mass. */
static double general_added_mass_power(const tsgi_dyn *d, int i, const double *nd) {
  const tsg_model *m = d->m;
  const double *acc = d->acc + 6 * i, *v = nd + 6 * i;
  tsgi_bar_mass Mf = d->M[i];
  const tsgi_bar_mass R = tsgi_bar_mass_rigid(m->mb[i], m->end_mass[2 * i], m->end_mass[2 * i + 1]);
  Mf.ax.a -= R.ax.a, Mf.ax.g -= R.ax.g, Mf.ax.c -= R.ax.c;
  Mf.nr.a -= R.nr.a, Mf.nr.g -= R.nr.g, Mf.nr.c -= R.nr.c;
  double rd[3], bd[3], rdd[3], bdd[3], Fr[3], Fb[3];
  for (int k = 0; k < 3; k++) {
    rd[k] = 0.5 * (v[k] + v[3 + k]);
    bd[k] = v[3 + k] - v[k];
    rdd[k] = 0.5 * (acc[k] + acc[3 + k]);
    bdd[k] = acc[3 + k] - acc[k];
  }
  tsgi_bar_mass_mul(&Mf, d->b + 3 * i, d->inv_l2[i], rdd, bdd, Fr, Fb);
  return -(v3_dot(Fr, rd) + v3_dot(Fb, bd));
}

/* Power of the added-mass forces, known once the accelerations are. */
static void stage_added_mass_power(tsgi_dyn *d, const double *nd) {
  const tsg_model *m = d->m;
  const double *acc = d->acc;
  double p = 0;
  if (d->general) {
    for (int i = 0; i < d->nb; i++)
      p += general_added_mass_power(d, i, nd);
    for (int j = 0; j < m->npart; j++) { /* a particle's sphere: −mS a·v */
      const int c = 6 * d->nb + 3 * j;
      p -= (1.0 / d->pinv[j] - m->end_mass[2 * d->nb + j]) * v3_dot(acc + c, nd + c);
    }
    d->power.fluid += p;
    return;
  }
  for (int i = 0; i < d->nb; i++) {
    if (m->mA[i] == 0) continue;
    const double *b = d->b + 3 * i, il2 = d->inv_l2[i];
    double bdd[3], rd[3], rdd[3], hr[3];
    v3_sub(acc + 6 * i + 3, acc + 6 * i, bdd);
    for (int k = 0; k < 3; k++) {
      rd[k] = 0.5 * (nd[6 * i + k] + nd[6 * i + 3 + k]);
      rdd[k] = 0.5 * (acc[6 * i + k] + acc[6 * i + 3 + k]);
    }
    v3_perp(b, il2, rdd, hr);
    p -= m->mA[i] * v3_dot(hr, rd); /* −mA an · ṙ */
    /* torque −(mA/12) l² θ̈ with θ̈ = b × b̈/l², power against ω = b × ḃ/l² */
    double t1[3];
    v3_cross(b, bdd, t1);
    p -= d->mA12[i] * v3_dot(t1, d->omega + 3 * i);
  }
  d->power.fluid += p;
}

static tsg_status stage_solve(tsgi_dyn *d, double *ndd, double *qdd) {
  if (d->np == 0) {
    if (ndd) memcpy(ndd, d->acc, sizeof(double) * (size_t)d->nc);
    if (qdd) tsgi_reduce(d->m, d->acc, qdd);
    return TSG_OK;
  }
  return d->solver == TSG_SOLVER_SPARSE ? solve_sparse(d, ndd, qdd) : solve_dense(d, ndd, qdd);
}

/* The lean path: the strings (with the drag of those with a diameter), then the lean pass,
 * which writes the accelerations straight into ndd when asked for, and the anchored bars'
 * constraint forces. */
static tsg_status eval_lean(tsgi_dyn *d, double t, const double *n, const double *nd, double *ndd,
                            double *qdd) {
  stage_string_forces(d, n, nd);
  if (d->m->fluid.enabled) tsgi_fluid_strings(d->m, t, n, nd, d->f, &d->power);
  double *acc = ndd ? ndd : d->acc;
  tsgi_lean_pass(&d->ln, n, nd, d->f, acc, &d->power, d->lean == 2);
  if (d->ln.anchor)
    for (int i = 0; i < d->nb; i++)
      if (d->sp.anchor[i] >= 0) anchored_rows(d, i, d->sp.anchor[i], d->react + 3 * i);
  if (qdd) tsgi_reduce(d->m, acc, qdd);
  return TSG_OK;
}

tsg_status tsgi_dyn_eval(tsgi_dyn *d, double t, const double *n, const double *nd, double *ndd,
                         double *qdd) {
  if (d->lean) return eval_lean(d, t, n, nd, ndd, qdd);
  const int fluid = d->m->fluid.enabled;
  stage_geometry(d, n, nd);
  stage_string_forces(d, n, nd);
  if (fluid) stage_fluid(d, t, n, nd);
  if (d->general) stage_mass(d, t, n);
  stage_external_torques(d);
  stage_bar_rhs(d);
  tsg_status st = stage_solve(d, ndd, qdd);
  if (!st && fluid) stage_added_mass_power(d, nd);
  return st;
}

void tsgi_dyn_set_rest_lengths(tsgi_dyn *d, const double *l0) {
  d->l0 = l0 ? l0 : d->m->s_l0;
}
