/* Residual and constrained tangent of the static equilibrium, and the Newton step.
 *
 * Unknowns x = [q; λ]: the reduced coordinates q (n = P†d + P⊥ q, eq. 59) and one
 * multiplier per bar, λ_i, its axial force density (the bar pushes its ends apart with
 * −λ b on its base and +λ b on its other end; λ > 0 is compression). Equations:
 *   R_q = P⊥ᵀ (f(n) + Gᵀ λ) = 0          generalised forces (nr)
 *   R_λ = (‖b_i‖² − L_i²) / (2 L_i) = 0    bar lengths (nb)
 * with f the forces at rest (strings, gravity, loads, ground springs, fluid at rest). The
 * Jacobian is the saddle-point matrix
 *   [ P⊥ᵀ (∂f/∂n + Σ λ_i H_i) P⊥   P⊥ᵀ Gᵀ ]
 *   [ G P⊥ / L                     0      ],   H_i = [I −I; −I I] on bar i,
 * assembled sparse: analytic for strings (γ I + (k l0/l³) s sᵀ while taut, 0 when slack)
 * and the ground (−kg on z below it), by central differences per bar for the fluid. It is
 * factorised by KLU; a singular matrix (a mechanism, a free rigid-body motion) falls back
 * to a dense minimum-norm least-squares solve (LAPACK dgelsd), which leaves the unloaded
 * zero-stiffness directions alone. A shift τ > 0 subtracts τ I from the force block
 * (pseudo-transient continuation: the step of an overdamped motion with drag τ). */
#include <klu.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"
#include "fluid/fluid.h"
#include "statics/statics_impl.h"

typedef struct {
  int i, j;
  double v;
} trip;

struct tsgs_newton {
  const tsg_model *m;
  const double *l0;
  int nr, nb, N;
  double *n, *f;
  trip *t;
  long nt, cap;
  int *Ap, *Ai;
  double *Ax;
};

void tsgs_newton_destroy(tsgs_newton **pw) {
  if (!pw || !*pw) return;
  tsgs_newton *w = *pw;
  free(w->n);
  free(w->f);
  free(w->t);
  free(w->Ap);
  free(w->Ai);
  free(w->Ax);
  free(w);
  *pw = NULL;
}

tsg_status tsgs_newton_create(const tsg_model *m, const double *l0, tsgs_newton **out) {
  tsgs_newton *w = calloc(1, sizeof *w);
  if (!w) return TSG_ERR_NOMEM;
  w->m = m;
  w->l0 = l0 ? l0 : m->s_l0;
  w->nr = m->nr;
  w->nb = m->nb;
  w->N = m->nr + m->nb;
  size_t nc = (size_t)m->ncoord;
  /* entries: 36 per string, 36 + 12 + 12 per bar (fluid, H, G), 1 per ground node */
  w->cap = 36L * m->ns + 96L * m->nb + 9L * m->nn + m->n_nodes + 16;
  w->n = malloc(sizeof(double) * nc);
  w->f = malloc(sizeof(double) * nc);
  w->t = malloc(sizeof(trip) * (size_t)w->cap);
  w->Ap = malloc(sizeof(int) * ((size_t)w->N + 1));
  w->Ai = malloc(sizeof(int) * (size_t)w->cap);
  w->Ax = malloc(sizeof(double) * (size_t)w->cap);
  if (!w->n || !w->f || !w->t || !w->Ap || !w->Ai || !w->Ax) {
    tsgs_newton_destroy(&w);
    return TSG_ERR_NOMEM;
  }
  *out = w;
  return TSG_OK;
}

static void split(const tsgs_newton *w, const double *x, double *n) {
  tsgs_expand(w->m, x, n, 0);
}

void tsgs_newton_residual(tsgs_newton *w, const double *x, double *R, double *nout) {
  const tsg_model *m = w->m;
  double *n = w->n, *f = w->f;
  split(w, x, n);
  tsgs_rest_forces(m, w->l0, n, 1, f);
  for (int i = 0; i < m->nb; i++) {
    double b[3], lam = x[w->nr + i];
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    v3_axpy(-lam, b, f + 6 * i);
    v3_axpy(lam, b, f + 6 * i + 3);
    R[w->nr + i] = (v3_dot(b, b) - m->L[i] * m->L[i]) / (2.0 * m->L[i]);
  }
  tsgs_reduce(m, f, R);
  if (nout) memcpy(nout, n, sizeof(double) * (size_t)m->ncoord);
}

/* ---- assembly ---- */

static void push(tsgs_newton *w, int i, int j, double v) {
  if (v == 0 || w->nt >= w->cap) return;
  w->t[w->nt++] = (trip){i, j, v};
}

/* d f[c1] / d n[c2] = v, mapped to reduced rows and columns. The Jacobian of R_q is
   P⊥ᵀ (∂f/∂n) P⊥. */
static void add_nn(tsgs_newton *w, int c1, int c2, double v) {
  const tsg_model *m = w->m;
  int k1 = m->coord_class[c1], k2 = m->coord_class[c2];
  if (k1 < 0 || k2 < 0) return;
  push(w, k1, k2, m->class_w[k1] * m->class_w[k2] * v);
}

/* 3×3 block v at nodes (a, b): f[a] += B n[b] */
static void add_block(tsgs_newton *w, int a, int b, const double *B, double s) {
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      add_nn(w, 3 * a + r, 3 * b + c, s * B[3 * r + c]);
}

static void assemble_strings(tsgs_newton *w, const double *n) {
  const tsg_model *m = w->m;
  for (int s = 0; s < m->ns; s++) {
    int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    double sv[3];
    v3_sub(n + 3 * b, n + 3 * a, sv);
    double l = v3_norm(sv), l0 = w->l0[s];
    if (!(l > l0)) continue; /* slack: no stiffness */
    double g = m->s_k[s] * (1.0 - l0 / l), c = m->s_k[s] * l0 / (l * l * l), K[9];
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++)
        K[3 * r + q] = g * (r == q) + c * sv[r] * sv[q];
    /* f_b = −γ s: ∂f_b/∂n_b = −K, ∂f_b/∂n_a = K; f_a the opposite */
    add_block(w, b, b, K, -1);
    add_block(w, b, a, K, 1);
    add_block(w, a, a, K, -1);
    add_block(w, a, b, K, 1);
  }
}

static void assemble_ground(tsgs_newton *w, const double *n) {
  const tsg_model *m = w->m;
  if (!m->ground.enabled) return;
  for (int fn = 0; fn < m->n_nodes; fn++) {
    int s0 = m->fnode_start[fn], s1 = m->fnode_start[fn + 1];
    if (s0 == s1) continue;
    int e = m->fnode_ends[s0];
    if (n[3 * e + 2] - m->ground.height >= 0) continue;
    for (int p = s0; p < s1; p++)
      add_nn(w, 3 * m->fnode_ends[p] + 2, 3 * e + 2, -m->ground.stiffness / (double)(s1 - s0));
  }
}

/* Fluid forces on bars at rest depend on the orientation (drag of a current) and, in a
   sheared current, on the position: central differences per bar. */
static void assemble_fluid(tsgs_newton *w, const double *n) {
  const tsg_model *m = w->m;
  if (!m->fluid.enabled) return;
  for (int i = 0; i < m->nb; i++) {
    double n6[6], fp[6], fm[6], h = 1e-7 * m->L[i];
    memcpy(n6, n + 6 * i, sizeof n6);
    for (int c = 0; c < 6; c++) {
      double keep = n6[c];
      n6[c] = keep + h;
      tsgs_fluid_nodal(m, i, n6, fp);
      n6[c] = keep - h;
      tsgs_fluid_nodal(m, i, n6, fm);
      n6[c] = keep;
      for (int r = 0; r < 6; r++)
        add_nn(w, 6 * i + r, 6 * i + c, (fp[r] - fm[r]) / (2 * h));
    }
  }
  static const double z3[3] = {0, 0, 0};
  for (int e = 0; e < m->nn; e++) { /* the spheres of point masses: buoyancy of their cap */
    if (!(m->end_sphere[e] > 0)) continue;
    double x[3], fp[3], fm[3], h = 1e-7 * m->end_sphere[e];
    memcpy(x, n + 3 * e, sizeof x);
    for (int c = 0; c < 3; c++) {
      double keep = x[c];
      x[c] = keep + h;
      tsgi_fluid_sphere_force(m, 0.0, e, x, z3, fp, NULL);
      x[c] = keep - h;
      tsgi_fluid_sphere_force(m, 0.0, e, x, z3, fm, NULL);
      x[c] = keep;
      for (int r = 0; r < 3; r++)
        add_nn(w, 3 * e + r, 3 * e + c, (fp[r] - fm[r]) / (2 * h));
    }
  }
}

static void assemble_bars(tsgs_newton *w, const double *x, const double *n) {
  const tsg_model *m = w->m;
  static const double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < m->nb; i++) {
    double lam = x[w->nr + i], b[3];
    int a1 = 2 * i, a2 = 2 * i + 1;
    add_block(w, a1, a1, I3, lam); /* f1 = −λ (n2 − n1) */
    add_block(w, a1, a2, I3, -lam);
    add_block(w, a2, a1, I3, -lam);
    add_block(w, a2, a2, I3, lam);
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    for (int e = 0; e < 2; e++)
      for (int k = 0; k < 3; k++) {
        int c = 6 * i + 3 * e + k, q = m->coord_class[c];
        if (q < 0) continue;
        double g = (e ? 1.0 : -1.0) * b[k] * m->class_w[q];
        push(w, q, w->nr + i, g);           /* ∂R_q/∂λ_i = P⊥ᵀ G_iᵀ */
        push(w, w->nr + i, q, g / m->L[i]); /* ∂R_λi/∂q = G_i P⊥ / L */
      }
  }
}

static int cmp_trip(const void *pa, const void *pb) {
  const trip *a = pa, *b = pb;
  if (a->j != b->j) return a->j < b->j ? -1 : 1;
  return (a->i > b->i) - (a->i < b->i);
}

/* Triplets to CSC (duplicates summed); returns the number of entries. */
static int to_csc(tsgs_newton *w) {
  qsort(w->t, (size_t)w->nt, sizeof(trip), cmp_trip);
  int nz = 0;
  memset(w->Ap, 0, sizeof(int) * ((size_t)w->N + 1));
  for (long k = 0; k < w->nt; k++) {
    if (nz > 0 && w->Ai[nz - 1] == w->t[k].i && k > 0 && w->t[k - 1].j == w->t[k].j) {
      w->Ax[nz - 1] += w->t[k].v;
      continue;
    }
    w->Ai[nz] = w->t[k].i;
    w->Ax[nz] = w->t[k].v;
    w->Ap[w->t[k].j + 1]++;
    nz++;
  }
  for (int j = 0; j < w->N; j++)
    w->Ap[j + 1] += w->Ap[j];
  return nz;
}

static void assemble(tsgs_newton *w, const double *x) {
  w->nt = 0;
  split(w, x, w->n);
  assemble_strings(w, w->n);
  assemble_ground(w, w->n);
  assemble_fluid(w, w->n);
  assemble_bars(w, x, w->n);
}

/* Dense minimum-norm least squares of J dx = −R (J from the CSC arrays). */
static tsg_status dense_step(tsgs_newton *w, const double *R, double *dx) {
  const int N = w->N;
  if ((double)N * N > 2e7) return TSG_ERR_TOO_LARGE;
  double *J = calloc((size_t)N * (size_t)N, sizeof(double));
  double *b = malloc(sizeof(double) * (size_t)N), *sv = malloc(sizeof(double) * (size_t)N);
  tsg_status st = TSG_OK;
  if (!J || !b || !sv) st = TSG_ERR_NOMEM;
  if (!st) {
    for (int j = 0; j < N; j++)
      for (int p = w->Ap[j]; p < w->Ap[j + 1]; p++)
        J[(size_t)j * (size_t)N + (size_t)w->Ai[p]] = w->Ax[p];
    for (int i = 0; i < N; i++)
      b[i] = -R[i];
    lapack_int rank = 0;
    if (LAPACKE_dgelsd(LAPACK_COL_MAJOR, N, N, 1, J, N, b, N, sv, 1e-10, &rank))
      st = TSG_ERR_SINGULAR;
    else
      memcpy(dx, b, sizeof(double) * (size_t)N);
  }
  free(J);
  free(b);
  free(sv);
  return st;
}

tsg_status tsgs_newton_step(tsgs_newton *w, const double *x, const double *R, double shift,
                            double *dx, int *singular) {
  assemble(w, x);
  for (int k = 0; shift > 0 && k < w->nr; k++)
    push(w, k, k, -shift);
  to_csc(w);
  *singular = 0;
  klu_common c;
  klu_defaults(&c);
  klu_symbolic *sym = klu_analyze(w->N, w->Ap, w->Ai, &c);
  klu_numeric *num = sym ? klu_factor(w->Ap, w->Ai, w->Ax, sym, &c) : NULL;
  int ok = num && c.status == KLU_OK && klu_rcond(sym, num, &c) && c.rcond > 1e-12;
  if (ok) {
    for (int i = 0; i < w->N; i++)
      dx[i] = -R[i];
    ok = klu_solve(sym, num, w->N, 1, dx, &c);
  }
  if (num) klu_free_numeric(&num, &c);
  if (sym) klu_free_symbolic(&sym, &c);
  if (ok) return TSG_OK;
  *singular = 1;
  return dense_step(w, R, dx);
}
