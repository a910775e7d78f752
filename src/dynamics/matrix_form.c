/* The paper's matrix form (§5, eq. 91-99) with the added mass, as an independent check of
 * the vector form in dynamics.c. Dense, allocating, written for clarity, not speed.
 *
 * Notation (paper §5). The nodes are the columns of N (3 × 2β) in the paper's order:
 * column j < β is the base of bar j, column β + j its other end, so that Cb = [−Iβ Iβ],
 * Cr = ½[Iβ Iβ], B = N Cbᵀ, R = N Crᵀ, ½ CbᵀCb + 2 CrᵀCr = I and N = ½ B Cb + 2 R Cr
 * (eq. 96). Strings: Cs (α × 2β, −1/+1 at the two nodes of each string), S = N Csᵀ.
 * Nodal forces are 3 × 2β matrices, per-bar vectors 3 × β matrices, and ⌊x⌋ is the
 * diagonal matrix of a vector x.
 *
 * Paper, scalar bar masses m̂ (eq. 91-97):
 *   (1/12) B̈ m̂ − B λ̂ = ½ F Cbᵀ + T,        R̈ m̂ = 2 F Crᵀ + F_R,
 *   −λ̂ = ⌊ḂᵀḂ⌋ m̂ l̂⁻²/12 + ⌊Bᵀ F Cbᵀ⌋ l̂⁻²/2,   F = W − N Csᵀ ⌊γ + ζ⌋ Cs,
 * i.e. N̈ M + N K = W + T Cb + F_R Cr, M = (1/12) Cbᵀ m̂ Cb + Crᵀ m̂ Cr,
 * K = Csᵀ ⌊γ + ζ⌋ Cs − Cbᵀ λ̂ Cb, where T (3 × β) has the columns −b̂_i τ_i / l_i² of the
 * torques τ = τR + τd (fluid torque plus joint friction) and F_R the fluid forces.
 *
 * Generalisation to the added mass. In a fluid bar i's mass is the 3×3 matrix
 * m_i = mb_i I + mA_i H_i, H_i = I − b_i b_iᵀ/l_i² (eq. 37-38), acting on the left of r̈_i
 * and b̈_i. A right multiplication by a diagonal m̂ cannot express that, so "X m̂" (X = B̈
 * or R̈, 3 × β) is replaced by the block operator 𝔪(X) whose column i is m_i X_i (for
 * scalar masses 𝔪(X) = X m̂ exactly):
 *   (1/12) 𝔪(B̈) − B λ̂ = ½ F Cbᵀ + T,        𝔪(R̈) = 2 F Crᵀ + F_R.          (91', 92')
 * λ keeps the paper's formula (93) with m̂ the bars' own masses mb: λ_i is the multiplier
 * of the length constraint b_iᵀ b̈_i = −‖ḃ_i‖², and b_iᵀ (91') loses the added mass since
 * H_i b_i = 0 (and b_iᵀ T_i = 0). Assembled with (96):
 *   𝓜(N̈) + N K = W + Ω Pᵀ + T Cb + F_R Cr,                                         (97')
 *   𝓜(N̈) := (1/12) 𝔪(N̈ Cbᵀ) Cb + 𝔪(N̈ Crᵀ) Cr,
 * with λ computed from F including the constraint force Ω Pᵀ (the paper's "W replaced by
 * W + Ω Pᵀ", eq. 99). To solve (97') for N̈, right-multiply it by Cbᵀ and by Crᵀ
 * (Cb Cbᵀ = 2I, Cr Crᵀ = ½I, Cb Crᵀ = 0): with Φ = W + Ω Pᵀ − N K + T Cb + F_R Cr,
 *   B̈ = 6 𝔪⁻¹(Φ Cbᵀ),   R̈ = 2 𝔪⁻¹(Φ Crᵀ),   N̈ = ½ B̈ Cb + 2 R̈ Cr,
 * where 𝔪⁻¹ inverts each 3×3 m_i numerically (cofactors; not the closed form of vec3.h).
 *
 * Constraints (eq. 98-99): N P = D, P (2β × c) with one column per whole-node
 * constraint: +1 at the node for a fix, +1/−1 for a pin, including the pins that join the
 * bar ends of a shared file node. N̈ is affine in Ω: N̈ = N̈₀ + 𝓛(Ω Pᵀ), 𝓛 the map above
 * without the velocity term of λ, fluid forces and torques. N̈ P = 0 (D is constant)
 * gives the 3c × 3c Lagrange-multiplier system
 *   [vec(𝓛(e_a p_kᵀ) P)]_(a,k) vec(Ω) = −vec(N̈₀ P),
 * assembled column by column and solved by LAPACK dgesv; then N̈ is evaluated again with
 * W + Ω Pᵀ. Joint friction (eq. 50) in matrix form: τd = −Θ̇ Q ⌊η⌋ Qᵀ, Θ̇ = [ω_1 … ω_β]
 * (ω_i = b̂_i ḃ_i / l_i²) and Q (β × pairs) with +1/−1 at the two bars of each friction
 * pair of m->fric (one +1 for a bar rubbing on a fixed node).
 */
#include "dynamics/matrix_form.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fluid/fluid.h"

/* C = op(A) op(B), all row-major; A is ar × ac, B is br × bc, ta/tb transpose. */
static void mm(const double *A, int ar, int ac, int ta, const double *B, int br, int bc, int tb,
               double *C) {
  const int r = ta ? ac : ar, k = ta ? ar : ac, c = tb ? br : bc;
  for (int i = 0; i < r; i++)
    for (int j = 0; j < c; j++) {
      double s = 0;
      for (int p = 0; p < k; p++)
        s += (ta ? A[p * ac + i] : A[i * ac + p]) * (tb ? B[j * bc + p] : B[p * bc + j]);
      C[i * c + j] = s;
    }
}

/* X ⌊d⌋: scale column j of the rows × cols matrix X by d[j]. */
static void scale_cols(double *X, int rows, int cols, const double *d) {
  for (int i = 0; i < rows; i++)
    for (int j = 0; j < cols; j++)
      X[i * cols + j] *= d[j];
}

static void add_to(double *X, const double *Y, int len) {
  for (int i = 0; i < len; i++)
    X[i] += Y[i];
}

/* Column j of a 3 × cols matrix. */
static void get_col(const double *X, int cols, int j, double v[3]) {
  for (int k = 0; k < 3; k++)
    v[k] = X[k * cols + j];
}

/* 3×3 inverse by cofactors (row-major); returns the determinant. */
static double inv3(const double a[9], double out[9]) {
  double c00 = a[4] * a[8] - a[5] * a[7], c01 = a[5] * a[6] - a[3] * a[8],
         c02 = a[3] * a[7] - a[4] * a[6];
  double det = a[0] * c00 + a[1] * c01 + a[2] * c02;
  out[0] = c00 / det;
  out[1] = (a[2] * a[7] - a[1] * a[8]) / det;
  out[2] = (a[1] * a[5] - a[2] * a[4]) / det;
  out[3] = c01 / det;
  out[4] = (a[0] * a[8] - a[2] * a[6]) / det;
  out[5] = (a[2] * a[3] - a[0] * a[5]) / det;
  out[6] = c02 / det;
  out[7] = (a[1] * a[6] - a[0] * a[7]) / det;
  out[8] = (a[0] * a[4] - a[1] * a[3]) / det;
  return det;
}

typedef struct {
  int nb, nn;
  const double *Cb, *Cr; /* β × 2β */
  const double *B, *Bd;  /* 3 × β */
  const double *l2, *mb; /* β */
  const double *Minv;    /* 9 β: m_i⁻¹ */
  double *FCb, *X, *PhiCb, *PhiCr, *Bdd, *Rdd, *lam, *Phi, *tmp;
} mf_ctx;

/* N̈ (3 × 2β) from the nodal forces F (strings, loads, ground, constraints), the fluid
 * forces F_R and the torque term T (both may be NULL); @p vel includes the ‖ḃ‖² part of λ. */
static void accel(const mf_ctx *w, const double *F, const double *FR, const double *T, int vel,
                  double *Ndd) {
  const int nb = w->nb, nn = w->nn;
  /* −λ̂ = ⌊ḂᵀḂ⌋ m̂ l̂⁻²/12 + ⌊Bᵀ F Cbᵀ⌋ l̂⁻²/2 (eq. 93), m̂ the bars' own masses */
  mm(F, 3, nn, 0, w->Cb, nb, nn, 1, w->FCb);
  for (int i = 0; i < nb; i++) {
    double bf = 0, bdbd = 0;
    for (int k = 0; k < 3; k++) {
      bf += w->B[k * nb + i] * w->FCb[k * nb + i];
      bdbd += w->Bd[k * nb + i] * w->Bd[k * nb + i];
    }
    w->lam[i] = -((vel ? bdbd * w->mb[i] / 12.0 : 0.0) + 0.5 * bf) / w->l2[i];
  }
  /* Φ = F − N K + T Cb + F_R Cr with the strings already in F: Φ = F + (B λ̂ + T) Cb + F_R Cr */
  memcpy(w->Phi, F, sizeof(double) * 3 * (size_t)nn);
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < nb; i++)
      w->X[k * nb + i] = w->B[k * nb + i] * w->lam[i] + (T ? T[k * nb + i] : 0.0);
  mm(w->X, 3, nb, 0, w->Cb, nb, nn, 0, w->tmp);
  add_to(w->Phi, w->tmp, 3 * nn);
  if (FR) {
    mm(FR, 3, nb, 0, w->Cr, nb, nn, 0, w->tmp);
    add_to(w->Phi, w->tmp, 3 * nn);
  }
  /* B̈ = 6 𝔪⁻¹(Φ Cbᵀ), R̈ = 2 𝔪⁻¹(Φ Crᵀ) */
  mm(w->Phi, 3, nn, 0, w->Cb, nb, nn, 1, w->PhiCb);
  mm(w->Phi, 3, nn, 0, w->Cr, nb, nn, 1, w->PhiCr);
  for (int i = 0; i < nb; i++) {
    const double *mi = w->Minv + 9 * i;
    for (int r = 0; r < 3; r++) {
      double sb = 0, sr = 0;
      for (int c = 0; c < 3; c++) {
        sb += mi[3 * r + c] * w->PhiCb[c * nb + i];
        sr += mi[3 * r + c] * w->PhiCr[c * nb + i];
      }
      w->Bdd[r * nb + i] = 6.0 * sb;
      w->Rdd[r * nb + i] = 2.0 * sr;
    }
  }
  /* N̈ = ½ B̈ Cb + 2 R̈ Cr (eq. 96) */
  mm(w->Bdd, 3, nb, 0, w->Cb, nb, nn, 0, Ndd);
  mm(w->Rdd, 3, nb, 0, w->Cr, nb, nn, 0, w->tmp);
  for (int p = 0; p < 3 * nn; p++)
    Ndd[p] = 0.5 * Ndd[p] + 2.0 * w->tmp[p];
}

/* Every matrix of one evaluation (one allocation, freed by mf_free). */
typedef struct {
  const tsg_model *m;
  int nb, nn, ns, nf, nc; /* bars, bar-end nodes, strings, friction pairs, constraints */
  double *mem;
  lapack_int *ipiv;
  double *Cb, *Cr, *Cs, *P, *Q; /* connectivity */
  double *N, *Nd, *F0, *F, *Ndd0, *Ndd, *G, *LG, *big;
  double *B, *Bd, *R, *Rd, *Th, *FR, *TauR, *Tq, *T;
  double *l2, *mbv, *Minv;
  double *S, *Sd, *gz, *Rel, *eta, *CsG, *GCs; /* strings and friction */
  double *Sys, *rhs, *NP, *Om;                 /* Lagrange multipliers */
  mf_ctx w;
} mf_work;

/* node column of bar-end node e (bar e/2, end e%2) in the paper's order */
#define COL(e) (((e) % 2) * nb + (e) / 2)

/* Whole-node constraints: implicit pins of shared file nodes, user pins and fixes; −1 if
 * a fix holds only some axes (not of the form N P = D). */
static int mf_count_constraints(const tsg_model *m) {
  int nc = 0;
  for (int f = 0; f < m->n_nodes; f++) {
    int k = m->fnode_start[f + 1] - m->fnode_start[f];
    if (k > 1) nc += k - 1;
  }
  for (int i = 0; i < m->n_cons; i++) {
    const tsg_constraint_def *c = &m->cons[i];
    unsigned ax = c->axes ? c->axes : TSG_AXES_ALL;
    if (c->kind == TSG_FIX && (ax & TSG_AXES_ALL) != TSG_AXES_ALL) return -1;
    nc++;
  }
  return nc;
}

static void mf_free(mf_work *k) {
  free(k->mem);
  free(k->ipiv);
}

/* Carve every matrix out of one zeroed block. */
static tsg_status mf_alloc(mf_work *k) {
  const int nb = k->nb, nn = k->nn, ns = k->ns, nf = k->nf;
  const size_t s3b = 3 * (size_t)nb, s3n = 3 * (size_t)nn, snc = (size_t)k->nc;
  const size_t dim = 3 * snc;
  size_t total = 2 * (size_t)nb * (size_t)nn + (size_t)ns * (size_t)nn + (size_t)nn * snc +
                 (size_t)nb * (size_t)nf + 11 * s3n + 18 * s3b + 3 * (size_t)nb + 9 * (size_t)nb +
                 3 * (size_t)ns + 3 * (size_t)ns + (size_t)ns + 3 * (size_t)nf + (size_t)nf +
                 (size_t)nn * (size_t)nn + (size_t)ns * (size_t)nn + dim * dim + dim + 3 * snc +
                 3 * snc + 16;
  k->mem = calloc(total, sizeof(double));
  k->ipiv = malloc(sizeof(lapack_int) * (dim + 1));
  if (!k->mem || !k->ipiv) return TSG_ERR_NOMEM;
  double *cur = k->mem;
#define TAKE(len) (cur += (len), cur - (len))
  k->Cb = TAKE((size_t)nb * (size_t)nn), k->Cr = TAKE((size_t)nb * (size_t)nn),
  k->Cs = TAKE((size_t)ns * (size_t)nn);
  k->P = TAKE((size_t)nn * snc), k->Q = TAKE((size_t)nb * (size_t)nf);
  k->N = TAKE(s3n), k->Nd = TAKE(s3n), k->F0 = TAKE(s3n), k->F = TAKE(s3n);
  k->Ndd0 = TAKE(s3n), k->Ndd = TAKE(s3n), k->G = TAKE(s3n), k->LG = TAKE(s3n);
  k->big = TAKE(s3n);
  k->B = TAKE(s3b), k->Bd = TAKE(s3b), k->R = TAKE(s3b), k->Rd = TAKE(s3b), k->Th = TAKE(s3b);
  k->FR = TAKE(s3b), k->TauR = TAKE(s3b), k->Tq = TAKE(s3b), k->T = TAKE(s3b);
  k->l2 = TAKE((size_t)nb), k->mbv = TAKE((size_t)nb), k->Minv = TAKE(9 * (size_t)nb);
  k->S = TAKE(3 * (size_t)ns), k->Sd = TAKE(3 * (size_t)ns), k->gz = TAKE((size_t)ns);
  k->Rel = TAKE(3 * (size_t)nf), k->eta = TAKE((size_t)nf);
  k->CsG = TAKE((size_t)nn * (size_t)nn), k->GCs = TAKE((size_t)ns * (size_t)nn);
  k->Sys = TAKE(dim * dim), k->rhs = TAKE(dim), k->NP = TAKE(3 * snc), k->Om = TAKE(3 * snc);
  mf_ctx w = {nb,   nn,   k->Cb, k->Cr, k->B, k->Bd, k->l2, k->mbv, k->Minv,
              NULL, NULL, NULL,  NULL,  NULL, NULL,  NULL,  NULL,   NULL};
  w.FCb = TAKE(s3b), w.X = TAKE(s3b), w.PhiCb = TAKE(s3b), w.PhiCr = TAKE(s3b);
  w.Bdd = TAKE(s3b), w.Rdd = TAKE(s3b), w.lam = TAKE((size_t)nb);
  w.Phi = TAKE(s3n), w.tmp = TAKE(s3n);
#undef TAKE
  k->w = w;
  return TSG_OK;
}

/* Connectivity: Cb = [−I I], Cr = ½[I I], Cs, P (eq. 98) and Q (friction pairs). */
static void mf_connectivity(mf_work *k) {
  const tsg_model *m = k->m;
  const int nb = k->nb, nn = k->nn, nc = k->nc;
  for (int i = 0; i < nb; i++) {
    k->Cb[i * nn + i] = -1.0;
    k->Cb[i * nn + nb + i] = 1.0;
    k->Cr[i * nn + i] = k->Cr[i * nn + nb + i] = 0.5;
  }
  for (int s = 0; s < k->ns; s++) {
    k->Cs[s * nn + COL(m->s_node[2 * s])] -= 1.0;
    k->Cs[s * nn + COL(m->s_node[2 * s + 1])] += 1.0;
  }
  int j = 0;
  for (int f = 0; f < m->n_nodes; f++) {
    int s0 = m->fnode_start[f], s1 = m->fnode_start[f + 1];
    for (int p = s0 + 1; p < s1; p++, j++) {
      k->P[COL(m->fnode_ends[p]) * nc + j] = 1.0;
      k->P[COL(m->fnode_ends[s0]) * nc + j] = -1.0;
    }
  }
  for (int i = 0; i < m->n_cons; i++, j++) {
    const tsg_constraint_def *c = &m->cons[i];
    int a = m->fnode_ends[m->fnode_start[c->nodes[0] - 1]];
    k->P[COL(a) * nc + j] = 1.0;
    if (c->kind == TSG_PIN)
      k->P[COL(m->fnode_ends[m->fnode_start[c->nodes[1] - 1]]) * nc + j] -= 1.0;
  }
  for (int q = 0; q < k->nf; q++) {
    k->Q[m->fric[q].bar_a * k->nf + q] += 1.0;
    if (m->fric[q].bar_b >= 0) k->Q[m->fric[q].bar_b * k->nf + q] -= 1.0;
  }
}

/* N, Ṅ, W; B = N Cbᵀ, R = N Crᵀ and their rates; l², the inverse bar masses and Θ̇. */
static tsg_status mf_bar_quantities(mf_work *k, const double *n, const double *nd) {
  const tsg_model *m = k->m;
  const int nb = k->nb, nn = k->nn;
  for (int e = 0; e < nn; e++)
    for (int c = 0; c < 3; c++) {
      k->N[c * nn + COL(e)] = n[3 * e + c];
      k->Nd[c * nn + COL(e)] = nd[3 * e + c];
      k->F0[c * nn + COL(e)] = m->w[3 * e + c]; /* W: gravity and loads */
    }
  mm(k->N, 3, nn, 0, k->Cb, nb, nn, 1, k->B);
  mm(k->Nd, 3, nn, 0, k->Cb, nb, nn, 1, k->Bd);
  mm(k->N, 3, nn, 0, k->Cr, nb, nn, 1, k->R);
  mm(k->Nd, 3, nn, 0, k->Cr, nb, nn, 1, k->Rd);
  tsg_status st = TSG_OK;
  for (int i = 0; i < nb; i++) {
    double b[3], bd[3], mi[9];
    get_col(k->B, nb, i, b);
    get_col(k->Bd, nb, i, bd);
    const double l2 = k->l2[i] = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    k->mbv[i] = m->mb[i];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++)
        mi[3 * r + c] = m->mb[i] * (r == c) + m->mA[i] * ((r == c) - b[r] * b[c] / l2);
    if (!(fabs(inv3(mi, k->Minv + 9 * i)) > 0)) st = TSG_ERR_SINGULAR;
    /* Θ̇ column i: ω = b̂ ḃ / l² (eq. 30) */
    k->Th[0 * nb + i] = (b[1] * bd[2] - b[2] * bd[1]) / l2;
    k->Th[1 * nb + i] = (b[2] * bd[0] - b[0] * bd[2]) / l2;
    k->Th[2 * nb + i] = (b[0] * bd[1] - b[1] * bd[0]) / l2;
  }
  return st;
}

/* Strings: F0 −= N Csᵀ ⌊γ + ζ⌋ Cs (eq. 44-48), one-sided. */
static void mf_strings(mf_work *k) {
  const tsg_model *m = k->m;
  const int nn = k->nn, ns = k->ns;
  if (ns == 0) return;
  mm(k->N, 3, nn, 0, k->Cs, ns, nn, 1, k->S);
  mm(k->Nd, 3, nn, 0, k->Cs, ns, nn, 1, k->Sd);
  for (int s = 0; s < ns; s++) {
    double ls2 = 0, sds = 0;
    for (int c = 0; c < 3; c++) {
      ls2 += k->S[c * ns + s] * k->S[c * ns + s];
      sds += k->S[c * ns + s] * k->Sd[c * ns + s];
    }
    double ls = sqrt(ls2);
    k->gz[s] = ls > m->s_l0[s] ? m->s_k[s] * (1.0 - m->s_l0[s] / ls) + m->s_mu[s] * sds / ls2 : 0.0;
  }
  memcpy(k->GCs, k->Cs, sizeof(double) * (size_t)ns * (size_t)nn); /* ⌊γ + ζ⌋ Cs */
  for (int s = 0; s < ns; s++)
    for (int c = 0; c < nn; c++)
      k->GCs[s * nn + c] *= k->gz[s];
  mm(k->Cs, ns, nn, 1, k->GCs, ns, nn, 0, k->CsG); /* Csᵀ ⌊γ + ζ⌋ Cs */
  mm(k->N, 3, nn, 0, k->CsG, nn, nn, 0, k->big);
  for (int p = 0; p < 3 * nn; p++)
    k->F0[p] -= k->big[p];
}

/* Ground (paper §6.3): per file node, from its first bar end, shared by its ends. */
static void mf_ground(mf_work *k) {
  const tsg_model *m = k->m;
  const int nb = k->nb, nn = k->nn;
  if (!m->ground.enabled) return;
  const tsg_ground_def *gr = &m->ground;
  for (int f = 0; f < m->n_nodes; f++) {
    int s0 = m->fnode_start[f], s1 = m->fnode_start[f + 1];
    if (s1 <= s0) continue;
    int c0 = COL(m->fnode_ends[s0]);
    double depth = k->N[2 * nn + c0] - gr->height;
    if (!(depth < 0)) continue;
    double fz = -gr->stiffness * depth - gr->damping * k->Nd[2 * nn + c0];
    if (gr->clamp && fz < 0) fz = 0;
    for (int p = s0; p < s1; p++)
      k->F0[2 * nn + COL(m->fnode_ends[p])] += fz / (double)(s1 - s0);
  }
}

/* Fluid F_R, τR per bar (the shared fluid model). */
static void mf_fluid(mf_work *k, double t) {
  const tsg_model *m = k->m;
  const int nb = k->nb;
  if (!m->fluid.enabled) return;
  for (int i = 0; i < nb; i++) {
    double b[3], bd[3], r[3], rd[3], om[3], fr[3], tr[3];
    get_col(k->B, nb, i, b);
    get_col(k->Bd, nb, i, bd);
    get_col(k->R, nb, i, r);
    get_col(k->Rd, nb, i, rd);
    get_col(k->Th, nb, i, om);
    tsgi_fluid_bar_in in = {b,       bd,        r,        rd,   om,  1.0 / k->l2[i],
                            m->L[i], m->dia[i], m->mA[i], NULL, NULL};
    tsgi_fluid_bar(&m->fluid, m->gravity, t, &in, fr, tr);
    for (int c = 0; c < 3; c++) {
      k->FR[c * nb + i] = fr[c];
      k->TauR[c * nb + i] = tr[c];
    }
  }
}

/* Joint friction τd = −Θ̇ Q ⌊η⌋ Qᵀ (eq. 49-50), τ = τR + τd, and T with the columns
 * −b̂_i τ_i / l_i². */
static void mf_torques(mf_work *k) {
  const tsg_model *m = k->m;
  const int nb = k->nb, nf = k->nf;
  const size_t s3b = 3 * (size_t)nb;
  memcpy(k->Tq, k->TauR, sizeof(double) * s3b);
  if (nf > 0) {
    for (int q = 0; q < nf; q++)
      k->eta[q] = m->fric[q].eta;
    mm(k->Th, 3, nb, 0, k->Q, nb, nf, 0, k->Rel); /* relative angular velocities */
    scale_cols(k->Rel, 3, nf, k->eta);
    mm(k->Rel, 3, nf, 0, k->Q, nb, nf, 1, k->T); /* T as scratch: Θ̇ Q ⌊η⌋ Qᵀ */
    for (size_t p = 0; p < s3b; p++)
      k->Tq[p] -= k->T[p];
  }
  for (int i = 0; i < nb; i++) {
    double b[3], tq[3];
    get_col(k->B, nb, i, b);
    get_col(k->Tq, nb, i, tq);
    k->T[0 * nb + i] = -(b[1] * tq[2] - b[2] * tq[1]) / k->l2[i];
    k->T[1 * nb + i] = -(b[2] * tq[0] - b[0] * tq[2]) / k->l2[i];
    k->T[2 * nb + i] = -(b[0] * tq[1] - b[1] * tq[0]) / k->l2[i];
  }
}

/* The 3c × 3c system 𝓛(Ω Pᵀ) P = −N̈₀ P, column (a, k) from the unit load e_a p_kᵀ. */
static void mf_multiplier_system(mf_work *k) {
  const int nn = k->nn, nc = k->nc;
  const size_t s3n = 3 * (size_t)nn, dim = 3 * (size_t)nc;
  for (int q = 0; q < nc; q++)
    for (int a = 0; a < 3; a++) {
      memset(k->G, 0, sizeof(double) * s3n);
      for (int c = 0; c < nn; c++)
        k->G[a * nn + c] = k->P[c * nc + q]; /* e_a p_qᵀ */
      accel(&k->w, k->G, NULL, NULL, 0, k->LG);
      mm(k->LG, 3, nn, 0, k->P, nn, nc, 0, k->NP);
      size_t col = (size_t)a + 3 * (size_t)q;
      for (int a2 = 0; a2 < 3; a2++)
        for (int q2 = 0; q2 < nc; q2++)
          k->Sys[col * dim + (size_t)a2 + 3 * (size_t)q2] = k->NP[a2 * nc + q2];
    }
  mm(k->Ndd0, 3, nn, 0, k->P, nn, nc, 0, k->NP);
  for (int a = 0; a < 3; a++)
    for (int q = 0; q < nc; q++)
      k->rhs[a + 3 * q] = -k->NP[a * nc + q];
}

/* Lagrange multipliers Ω (LAPACK LU with a condition check) and F += Ω Pᵀ (eq. 99). */
static tsg_status mf_multipliers(mf_work *k) {
  const int nn = k->nn, nc = k->nc;
  const lapack_int dim = 3 * nc;
  mf_multiplier_system(k);
  double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', dim, dim, k->Sys, dim);
  lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, dim, dim, k->Sys, dim, k->ipiv);
  double rcond = 0;
  if (info == 0) LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', dim, k->Sys, dim, anorm, &rcond);
  if (info != 0 || !(rcond > DBL_EPSILON)) return TSG_ERR_SINGULAR;
  if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', dim, 1, k->Sys, dim, k->ipiv, k->rhs, dim) != 0)
    return TSG_ERR_SINGULAR;
  for (int a = 0; a < 3; a++)
    for (int q = 0; q < nc; q++)
      k->Om[a * nc + q] = k->rhs[a + 3 * q];
  mm(k->Om, 3, nc, 0, k->P, nn, nc, 1, k->big); /* constraint force Ω Pᵀ (eq. 99) */
  add_to(k->F, k->big, 3 * nn);
  return TSG_OK;
}

tsg_status tsgi_matrix_form_accel(const tsg_model *m, double t, const double *n, const double *nd,
                                  double *ndd) {
  if (!m || !n || !nd || !ndd) return TSG_ERR_ARG;
  if (!m->finalized) return TSG_ERR_STATE;
  if (m->nb <= 0 || m->general_mass) return TSG_ERR_ARG; /* the paper's uniform bars only */
  mf_work k = {.m = m, .nb = m->nb, .nn = 2 * m->nb, .ns = m->ns, .nf = m->nfric};
  if ((k.nc = mf_count_constraints(m)) < 0) return TSG_ERR_ARG;
  tsg_status st = mf_alloc(&k);
  if (!st) {
    mf_connectivity(&k);
    st = mf_bar_quantities(&k, n, nd);
  }
  if (!st) {
    mf_strings(&k);
    mf_ground(&k);
    mf_fluid(&k, t);
    mf_torques(&k);
    const double *FRp = m->fluid.enabled ? k.FR : NULL;
    accel(&k.w, k.F0, FRp, k.T, 1, k.Ndd0);
    memcpy(k.F, k.F0, sizeof(double) * 3 * (size_t)k.nn);
    if (k.nc > 0) st = mf_multipliers(&k);
    if (!st) accel(&k.w, k.F, FRp, k.T, 1, k.Ndd);
  }
  if (!st) {
    const int nb = k.nb;
    for (int e = 0; e < k.nn; e++)
      for (int c = 0; c < 3; c++)
        ndd[3 * e + c] = k.Ndd[c * k.nn + COL(e)];
  }
  mf_free(&k);
  return st;
}
#undef COL
