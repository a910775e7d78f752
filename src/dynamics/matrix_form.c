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

tsg_status tsgi_matrix_form_accel(const tsg_model *m, double t, const double *n, const double *nd,
                                  double *ndd) {
  if (!m || !n || !nd || !ndd) return TSG_ERR_ARG;
  if (!m->finalized) return TSG_ERR_STATE;
  const int nb = m->nb, nn = 2 * nb, ns = m->ns, nf = m->nfric;
  if (nb <= 0) return TSG_ERR_ARG;
  /* whole-node constraints: implicit pins of shared file nodes, user pins and fixes */
  int nc = 0;
  for (int f = 0; f < m->n_nodes; f++) {
    int k = m->fnode_start[f + 1] - m->fnode_start[f];
    if (k > 1) nc += k - 1;
  }
  for (int i = 0; i < m->n_cons; i++) {
    const tsg_constraint_def *c = &m->cons[i];
    unsigned ax = c->axes ? c->axes : TSG_AXES_ALL;
    if (c->kind == TSG_FIX && (ax & TSG_AXES_ALL) != TSG_AXES_ALL) return TSG_ERR_ARG;
    nc++;
  }
  const size_t s3b = 3 * (size_t)nb, s3n = 3 * (size_t)nn, snc = (size_t)nc;
  const size_t dim = 3 * snc;
  size_t total = 2 * (size_t)nb * nn + (size_t)ns * nn + (size_t)nn * snc + (size_t)nb * nf +
                 11 * s3n + 18 * s3b + 3 * (size_t)nb + 9 * (size_t)nb + 3 * (size_t)ns +
                 3 * (size_t)ns + (size_t)ns + 3 * (size_t)nf + (size_t)nf + (size_t)nn * nn +
                 (size_t)ns * nn + dim * dim + dim + 3 * snc + 3 * snc + 16;
  double *mem = calloc(total, sizeof(double));
  lapack_int *ipiv = malloc(sizeof(lapack_int) * (dim + 1));
  if (!mem || !ipiv) {
    free(mem);
    free(ipiv);
    return TSG_ERR_NOMEM;
  }
  double *cur = mem;
#define TAKE(len) (cur += (len), cur - (len))
  double *Cb = TAKE((size_t)nb * nn), *Cr = TAKE((size_t)nb * nn), *Cs = TAKE((size_t)ns * nn);
  double *P = TAKE((size_t)nn * snc), *Q = TAKE((size_t)nb * nf);
  double *N = TAKE(s3n), *Nd = TAKE(s3n), *F0 = TAKE(s3n), *F = TAKE(s3n), *Ndd0 = TAKE(s3n);
  double *Ndd = TAKE(s3n), *G = TAKE(s3n), *LG = TAKE(s3n), *big = TAKE(s3n);
  double *B = TAKE(s3b), *Bd = TAKE(s3b), *R = TAKE(s3b), *Rd = TAKE(s3b), *Th = TAKE(s3b);
  double *FR = TAKE(s3b), *TauR = TAKE(s3b), *Tq = TAKE(s3b), *T = TAKE(s3b);
  double *l2 = TAKE((size_t)nb), *mbv = TAKE((size_t)nb), *Minv = TAKE(9 * (size_t)nb);
  double *S = TAKE(3 * (size_t)ns), *Sd = TAKE(3 * (size_t)ns), *gz = TAKE((size_t)ns);
  double *Rel = TAKE(3 * (size_t)nf), *eta = TAKE((size_t)nf);
  double *CsG = TAKE((size_t)nn * nn), *GCs = TAKE((size_t)ns * nn);
  double *Sys = TAKE(dim * dim), *rhs = TAKE(dim), *NP = TAKE(3 * snc), *Om = TAKE(3 * snc);
  mf_ctx w = {nb,   nn,   Cb,   Cr,   B,    Bd,   l2,   mbv,  Minv,
              NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL};
  w.FCb = TAKE(s3b);
  w.X = TAKE(s3b);
  w.PhiCb = TAKE(s3b);
  w.PhiCr = TAKE(s3b);
  w.Bdd = TAKE(s3b);
  w.Rdd = TAKE(s3b);
  w.lam = TAKE((size_t)nb);
  w.Phi = TAKE(s3n);
  w.tmp = TAKE(s3n);
#undef TAKE
  tsg_status st = TSG_OK;
  /* node column of bar-end node e (bar e/2, end e%2) in the paper's order */
#define COL(e) (((e) % 2) * nb + (e) / 2)

  /* connectivity: Cb = [−I I], Cr = ½[I I], Cs, P, Q */
  for (int i = 0; i < nb; i++) {
    Cb[i * nn + i] = -1.0;
    Cb[i * nn + nb + i] = 1.0;
    Cr[i * nn + i] = Cr[i * nn + nb + i] = 0.5;
  }
  for (int s = 0; s < ns; s++) {
    Cs[s * nn + COL(m->s_node[2 * s])] -= 1.0;
    Cs[s * nn + COL(m->s_node[2 * s + 1])] += 1.0;
  }
  {
    int j = 0;
    for (int f = 0; f < m->n_nodes; f++) {
      int s0 = m->fnode_start[f], s1 = m->fnode_start[f + 1];
      for (int p = s0 + 1; p < s1; p++, j++) {
        P[COL(m->fnode_ends[p]) * nc + j] = 1.0;
        P[COL(m->fnode_ends[s0]) * nc + j] = -1.0;
      }
    }
    for (int i = 0; i < m->n_cons; i++, j++) {
      const tsg_constraint_def *c = &m->cons[i];
      int a = m->fnode_ends[m->fnode_start[c->nodes[0] - 1]];
      P[COL(a) * nc + j] = 1.0;
      if (c->kind == TSG_PIN)
        P[COL(m->fnode_ends[m->fnode_start[c->nodes[1] - 1]]) * nc + j] -= 1.0;
    }
  }
  for (int k = 0; k < nf; k++) {
    Q[m->fric[k].bar_a * nf + k] += 1.0;
    if (m->fric[k].bar_b >= 0) Q[m->fric[k].bar_b * nf + k] -= 1.0;
  }

  /* node matrices and bar quantities: B = N Cbᵀ, R = N Crᵀ */
  for (int e = 0; e < nn; e++)
    for (int k = 0; k < 3; k++) {
      N[k * nn + COL(e)] = n[3 * e + k];
      Nd[k * nn + COL(e)] = nd[3 * e + k];
      F0[k * nn + COL(e)] = m->w[3 * e + k]; /* W: gravity and loads */
    }
  mm(N, 3, nn, 0, Cb, nb, nn, 1, B);
  mm(Nd, 3, nn, 0, Cb, nb, nn, 1, Bd);
  mm(N, 3, nn, 0, Cr, nb, nn, 1, R);
  mm(Nd, 3, nn, 0, Cr, nb, nn, 1, Rd);
  for (int i = 0; i < nb; i++) {
    double b[3], bd[3];
    get_col(B, nb, i, b);
    get_col(Bd, nb, i, bd);
    l2[i] = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    mbv[i] = m->mb[i];
    double mi[9];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++)
        mi[3 * r + c] = m->mb[i] * (r == c) + m->mA[i] * ((r == c) - b[r] * b[c] / l2[i]);
    if (!(fabs(inv3(mi, Minv + 9 * i)) > 0)) st = TSG_ERR_SINGULAR;
    /* Θ̇ column i: ω = b̂ ḃ / l² (eq. 30) */
    Th[0 * nb + i] = (b[1] * bd[2] - b[2] * bd[1]) / l2[i];
    Th[1 * nb + i] = (b[2] * bd[0] - b[0] * bd[2]) / l2[i];
    Th[2 * nb + i] = (b[0] * bd[1] - b[1] * bd[0]) / l2[i];
  }

  /* strings: F0 −= N Csᵀ ⌊γ + ζ⌋ Cs (eq. 44-48), one-sided */
  if (ns > 0) {
    mm(N, 3, nn, 0, Cs, ns, nn, 1, S);
    mm(Nd, 3, nn, 0, Cs, ns, nn, 1, Sd);
    for (int s = 0; s < ns; s++) {
      double ls2 = 0, sds = 0;
      for (int k = 0; k < 3; k++) {
        ls2 += S[k * ns + s] * S[k * ns + s];
        sds += S[k * ns + s] * Sd[k * ns + s];
      }
      double ls = sqrt(ls2);
      gz[s] = ls > m->s_l0[s] ? m->s_k[s] * (1.0 - m->s_l0[s] / ls) + m->s_mu[s] * sds / ls2 : 0.0;
    }
    memcpy(GCs, Cs, sizeof(double) * (size_t)ns * nn); /* ⌊γ + ζ⌋ Cs */
    for (int s = 0; s < ns; s++)
      for (int c = 0; c < nn; c++)
        GCs[s * nn + c] *= gz[s];
    mm(Cs, ns, nn, 1, GCs, ns, nn, 0, CsG); /* Csᵀ ⌊γ + ζ⌋ Cs */
    mm(N, 3, nn, 0, CsG, nn, nn, 0, big);
    for (int p = 0; p < 3 * nn; p++)
      F0[p] -= big[p];
  }

  /* ground (paper §6.3): per file node, from its first bar end, shared by its ends */
  if (m->ground.enabled) {
    const tsg_ground_def *gr = &m->ground;
    for (int f = 0; f < m->n_nodes; f++) {
      int s0 = m->fnode_start[f], s1 = m->fnode_start[f + 1];
      if (s1 <= s0) continue;
      int c0 = COL(m->fnode_ends[s0]);
      double depth = N[2 * nn + c0] - gr->height;
      if (!(depth < 0)) continue;
      double fz = -gr->stiffness * depth - gr->damping * Nd[2 * nn + c0];
      if (gr->clamp && fz < 0) fz = 0;
      for (int p = s0; p < s1; p++)
        F0[2 * nn + COL(m->fnode_ends[p])] += fz / (double)(s1 - s0);
    }
  }

  /* fluid F_R, τR per bar (shared fluid model) */
  if (m->fluid.enabled)
    for (int i = 0; i < nb; i++) {
      double b[3], bd[3], r[3], rd[3], om[3], fr[3], tr[3];
      get_col(B, nb, i, b);
      get_col(Bd, nb, i, bd);
      get_col(R, nb, i, r);
      get_col(Rd, nb, i, rd);
      get_col(Th, nb, i, om);
      tsgi_fluid_bar_in in = {b, bd, r, rd, om, 1.0 / l2[i], m->L[i], m->dia[i], m->mA[i]};
      tsgi_fluid_bar(&m->fluid, m->gravity, t, &in, fr, tr);
      for (int k = 0; k < 3; k++) {
        FR[k * nb + i] = fr[k];
        TauR[k * nb + i] = tr[k];
      }
    }

  /* joint friction τd = −Θ̇ Q ⌊η⌋ Qᵀ (eq. 49-50), τ = τR + τd */
  memcpy(Tq, TauR, sizeof(double) * s3b);
  if (nf > 0) {
    for (int k = 0; k < nf; k++)
      eta[k] = m->fric[k].eta;
    mm(Th, 3, nb, 0, Q, nb, nf, 0, Rel); /* relative angular velocities */
    scale_cols(Rel, 3, nf, eta);
    mm(Rel, 3, nf, 0, Q, nb, nf, 1, T); /* T as scratch: Θ̇ Q ⌊η⌋ Qᵀ */
    for (size_t p = 0; p < s3b; p++)
      Tq[p] -= T[p];
  }
  /* T: columns −b̂_i τ_i / l_i² */
  for (int i = 0; i < nb; i++) {
    double b[3], tq[3];
    get_col(B, nb, i, b);
    get_col(Tq, nb, i, tq);
    T[0 * nb + i] = -(b[1] * tq[2] - b[2] * tq[1]) / l2[i];
    T[1 * nb + i] = -(b[2] * tq[0] - b[0] * tq[2]) / l2[i];
    T[2 * nb + i] = -(b[0] * tq[1] - b[1] * tq[0]) / l2[i];
  }

  if (!st) {
    const double *FRp = m->fluid.enabled ? FR : NULL;
    accel(&w, F0, FRp, T, 1, Ndd0);
    memcpy(F, F0, sizeof(double) * s3n);
    if (nc > 0) {
      /* Lagrange multipliers: 𝓛(Ω Pᵀ) P = −N̈₀ P */
      for (int k = 0; k < nc; k++)
        for (int a = 0; a < 3; a++) {
          memset(G, 0, sizeof(double) * s3n);
          for (int c = 0; c < nn; c++)
            G[a * nn + c] = P[c * nc + k]; /* e_a p_kᵀ */
          accel(&w, G, NULL, NULL, 0, LG);
          mm(LG, 3, nn, 0, P, nn, nc, 0, NP);
          size_t col = (size_t)a + 3 * (size_t)k;
          for (int a2 = 0; a2 < 3; a2++)
            for (int k2 = 0; k2 < nc; k2++)
              Sys[col * dim + (size_t)a2 + 3 * (size_t)k2] = NP[a2 * nc + k2];
        }
      mm(Ndd0, 3, nn, 0, P, nn, nc, 0, NP);
      for (int a = 0; a < 3; a++)
        for (int k = 0; k < nc; k++)
          rhs[a + 3 * k] = -NP[a * nc + k];
      double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', (lapack_int)dim, (lapack_int)dim, Sys,
                                    (lapack_int)dim);
      lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, (lapack_int)dim, (lapack_int)dim, Sys,
                                       (lapack_int)dim, ipiv);
      double rcond = 0;
      if (info == 0)
        LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', (lapack_int)dim, Sys, (lapack_int)dim, anorm, &rcond);
      if (info != 0 || !(rcond > DBL_EPSILON))
        st = TSG_ERR_SINGULAR;
      else if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', (lapack_int)dim, 1, Sys, (lapack_int)dim, ipiv,
                              rhs, (lapack_int)dim) != 0)
        st = TSG_ERR_SINGULAR;
      if (!st) {
        for (int a = 0; a < 3; a++)
          for (int k = 0; k < nc; k++)
            Om[a * nc + k] = rhs[a + 3 * k];
        mm(Om, 3, nc, 0, P, nn, nc, 1, big); /* constraint force Ω Pᵀ (eq. 99) */
        add_to(F, big, 3 * nn);
      }
    }
    if (!st) {
      accel(&w, F, FRp, T, 1, Ndd);
      for (int e = 0; e < nn; e++)
        for (int k = 0; k < 3; k++)
          ndd[3 * e + k] = Ndd[k * nn + COL(e)];
    }
  }
#undef COL
  free(mem);
  free(ipiv);
  return st;
}
