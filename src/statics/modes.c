/* tsg_modes: linearisation about an equilibrium and modal analysis.
 *
 * The motion near a state at rest stays on the constraint manifold (bar lengths and
 * supports): with T an orthonormal basis of the null space of G P⊥ (the bar-length rows
 * in reduced coordinates, by SVD), δq = T z and, since the constrained accelerations keep
 * G δq̈ = 0 to first order at rest, z̈ = A z + B ż with A = Tᵀ ∂q̈/∂q T and
 * B = Tᵀ ∂q̈/∂q̇ T (directional central differences of the equations of motion,
 * src/dynamics/linearize.c). The eigenvalues μ = −ω² of A give the undamped natural
 * frequencies (frequency_hz = √(−μ)/2π) and the mode shapes; |μ| ≤ zero_tol max|μ| are
 * the zero (rigid-body, mechanism) modes, μ > 0 unstable ones. Damping (string dampers,
 * joint friction, the linear part of the drag about a current) enters through B: the
 * companion matrix [0 I; Y⁺AY Y⁺BY] on the stable modes Y gives eigenvalues λ, matched to
 * the modes by their largest component: damping ratio −Re λ/|λ| and damped frequency
 * Im λ/2π. Effective masses: (φᵀ M r_d)² / (φᵀ M φ), M the bar mass matrix (eq. 66, with
 * the added mass mA H in a fluid) and r_d a unit translation along d. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/errbuf.h"
#include "core/vec3.h"
#include "dynamics/bar_mass.h"
#include "dynamics/linearize.h"
#include "fluid/fluid.h"
#include "statics/statics_impl.h"

tsg_modes_options tsg_default_modes_options(void) {
  tsg_modes_options o = {0, 0, 1e-8};
  return o;
}

void tsg_modes_result_free(tsg_modes_result *r) {
  if (!r) return;
  for (int k = 0; k < r->count; k++)
    free(r->modes[k].shape);
  for (int k = 0; k < r->zero_count; k++)
    free(r->zero_modes[k].shape);
  for (int k = 0; k < r->unstable_count; k++)
    free(r->unstable[k].shape);
  free(r->modes);
  free(r->zero_modes);
  free(r->unstable);
  free(r->xyz);
  memset(r, 0, sizeof *r);
}

/* Tangent basis T (nr × dof) of the bar-length constraints; returns dof or −1. */
static int tangent_basis(const tsg_model *m, const double *n, double **Tout) {
  const int nr = m->nr, nb = m->nb;
  double *GP = calloc((size_t)nb * (size_t)nr + 1, sizeof(double)),
         *g = calloc((size_t)m->ncoord, 8);
  double *row = malloc(sizeof(double) * ((size_t)nr + 1));
  double *VT = malloc(sizeof(double) * ((size_t)nr * (size_t)nr + 1));
  double *sv = malloc(sizeof(double) * ((size_t)(nb < nr ? nb : nr) + 1));
  int dof = -1;
  if (!GP || !g || !row || !VT || !sv) goto done;
  for (int i = 0; i < nb; i++) {
    memset(g, 0, sizeof(double) * (size_t)m->ncoord);
    for (int k = 0; k < 3; k++) {
      double b = n[6 * i + 3 + k] - n[6 * i + k];
      g[6 * i + k] = -b;
      g[6 * i + 3 + k] = b;
    }
    tsgs_reduce(m, g, row);
    for (int j = 0; j < nr; j++)
      GP[(size_t)j * (size_t)nb + (size_t)i] = row[j];
  }
  int rank = 0;
  if (nb > 0 && nr > 0) {
    if (tsgs_svd(nb, nr, GP, sv, 'N', NULL, 'A', VT)) goto done;
    rank = tsgs_rank(sv, nb < nr ? nb : nr, 1e-10);
  } else {
    for (int j = 0; j < nr * nr; j++)
      VT[j] = (j % (nr + 1)) == 0;
  }
  dof = nr - rank;
  double *T = malloc(sizeof(double) * ((size_t)nr * (size_t)dof + 1));
  if (!T) {
    dof = -1;
    goto done;
  }
  for (int k = 0; k < dof; k++) /* rows rank.. of VT */
    for (int j = 0; j < nr; j++)
      T[(size_t)k * (size_t)nr + (size_t)j] = VT[(size_t)j * (size_t)nr + (size_t)(rank + k)];
  *Tout = T;
done:
  free(GP);
  free(g);
  free(row);
  free(VT);
  free(sv);
  return dof;
}

/* C = Aᵀ B for column-major A (r × p), B (r × q): C is p × q. */
static void atb(int r, int p, int q, const double *A, const double *B, double *C) {
  for (int j = 0; j < q; j++)
    for (int i = 0; i < p; i++) {
      double s = 0;
      for (int k = 0; k < r; k++)
        s += A[(size_t)i * (size_t)r + (size_t)k] * B[(size_t)j * (size_t)r + (size_t)k];
      C[(size_t)j * (size_t)p + (size_t)i] = s;
    }
}

/* Full-coordinate displacement of mode vector z (dof) through T. */
static void mode_full(const tsg_model *m, const double *T, int dof, const double *z, double *q,
                      double *full) {
  for (int i = 0; i < m->nr; i++) {
    double s = 0;
    for (int k = 0; k < dof; k++)
      s += T[(size_t)k * (size_t)m->nr + (size_t)i] * z[k];
    q[i] = s;
  }
  tsgs_expand(m, q, full, 1);
}

/* φᵀ M ψ with the bar mass matrix of eq. 66 (mA H in a fluid). */
static double mass_dot(const tsg_model *m, const double *n, const double *phi, const double *psi,
                       int fluid) {
  double s = 0;
  for (int i = 0; i < m->nb; i++) {
    double b[3], mp1[3], mp2[3];
    v3_sub(n + 6 * i + 3, n + 6 * i, b);
    double il2 = 1.0 / v3_dot(b, b), mA = fluid ? m->mA[i] : 0.0;
    const double *p1 = phi + 6 * i, *p2 = p1 + 3, *s1 = psi + 6 * i, *s2 = s1 + 3;
    double g1[3], g2[3];
    if (m->general_mass) { /* point masses, a free surface: bar_mass.h */
      tsgi_bar_mass M = tsgi_model_bar_mass(m, i, n, 0.0, fluid);
      tsgi_bar_mass_mul_nodal(&M, b, il2, s1, s2, mp1, mp2);
      s += v3_dot(p1, mp1) + v3_dot(p2, mp2);
      continue;
    }
    for (int k = 0; k < 3; k++) {
      g1[k] = s1[k] / 3.0 + s2[k] / 6.0;
      g2[k] = s1[k] / 6.0 + s2[k] / 3.0;
    }
    v3_bar_mass_mul(b, il2, m->mb[i], mA, g1, mp1);
    v3_bar_mass_mul(b, il2, m->mb[i], mA, g2, mp2);
    s += v3_dot(p1, mp1) + v3_dot(p2, mp2);
  }
  for (int e = 2 * m->nb; e < m->nn; e++) /* particles, with their spheres' added mass */
    s += (m->end_mass[e] + (fluid ? tsgi_fluid_sphere_added_mass(m, 0.0, e, n + 3 * e) : 0.0)) *
         v3_dot(phi + 3 * e, psi + 3 * e);
  return s;
}

typedef struct {
  const tsg_model *m; /* the model used (vacuum copy or as given) */
  const double *n;
  int fluid, dof;
  double *T, *A, *B;
  double *wr, *wi, *V; /* eigen of A */
} lin;

/* Fill one mode entry from eigenvector column c of V. */
static tsg_status make_mode(const lin *L, int c, double mu, tsg_mode *md) {
  const tsg_model *m = L->m;
  memset(md, 0, sizeof *md);
  double *q = malloc(sizeof(double) * ((size_t)m->nr + 1)),
         *full = malloc(sizeof(double) * (size_t)m->ncoord);
  double *rd = malloc(sizeof(double) * (size_t)m->ncoord);
  md->shape = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
  if (!q || !full || !rd || !md->shape) {
    free(q);
    free(full);
    free(rd);
    return TSG_ERR_NOMEM;
  }
  mode_full(m, L->T, L->dof, L->V + (size_t)c * (size_t)L->dof, q, full);
  double mm = mass_dot(m, L->n, full, full, L->fluid);
  for (int d = 0; d < 3; d++) {
    for (int e = 0; e < m->ncoord; e++)
      rd[e] = (e % 3) == d;
    double g = mass_dot(m, L->n, full, rd, L->fluid);
    md->effective_mass[d] = mm > 0 ? g * g / mm : 0.0;
  }
  tsgs_nodes_from_full(m, full, md->shape);
  for (int f = 0; f < m->n_nodes; f++) /* fixed or unattached nodes do not move */
    if (m->fnode_start[f] == m->fnode_start[f + 1])
      md->shape[3 * f] = md->shape[3 * f + 1] = md->shape[3 * f + 2] = 0;
  double big = 0, comp = 0;
  for (int f = 0; f < m->n_nodes; f++) {
    double nrm = v3_norm(md->shape + 3 * f);
    if (nrm > big) big = nrm;
  }
  for (int i = 0; i < 3 * m->n_nodes; i++)
    if (fabs(md->shape[i]) > fabs(comp)) comp = md->shape[i];
  double sc = big > 0 ? (comp < 0 ? -1.0 : 1.0) / big : 0.0;
  for (int i = 0; i < 3 * m->n_nodes; i++)
    md->shape[i] *= sc;
  md->frequency_hz = mu < 0 ? sqrt(-mu) / (2 * TSG_PI) : sqrt(mu) / (2 * TSG_PI);
  md->damped_frequency_hz = mu < 0 ? md->frequency_hz : 0.0;
  free(q);
  free(full);
  free(rd);
  return TSG_OK;
}

static int cmp_mode(const void *a, const void *b) {
  double x = ((const tsg_mode *)a)->frequency_hz, y = ((const tsg_mode *)b)->frequency_hz;
  return (x > y) - (x < y);
}

/* Damping ratios of the stable modes from the companion matrix on their subspace. */
static void damping(const lin *L, const int *idx, int r, tsg_mode *modes) {
  const int dof = L->dof;
  double bmax = 0;
  for (int i = 0; i < dof * dof; i++)
    bmax = fmax(bmax, fabs(L->B[i]));
  if (!(bmax > 0) || r == 0) return;
  int N = 2 * r;
  double *Y = malloc(sizeof(double) * (size_t)dof * (size_t)r),
         *AY = malloc(sizeof(double) * (size_t)dof * (size_t)r);
  double *BY = malloc(sizeof(double) * (size_t)dof * (size_t)r),
         *C = calloc((size_t)N * (size_t)N, sizeof(double));
  double *wr = malloc(sizeof(double) * (size_t)N), *wi = malloc(sizeof(double) * (size_t)N);
  double *VR = malloc(sizeof(double) * (size_t)N * (size_t)N),
         *sv = malloc(sizeof(double) * (size_t)dof);
  double *Yc = malloc(sizeof(double) * (size_t)dof * (size_t)r),
         *rhs = malloc(sizeof(double) * (size_t)dof * 2 * (size_t)r);
  if (!Y || !AY || !BY || !C || !wr || !wi || !VR || !sv || !Yc || !rhs) goto done;
  for (int k = 0; k < r; k++)
    memcpy(Y + (size_t)k * (size_t)dof, L->V + (size_t)idx[k] * (size_t)dof,
           sizeof(double) * (size_t)dof);
  for (int k = 0; k < r; k++)
    for (int i = 0; i < dof; i++) {
      double sa = 0, sb = 0;
      for (int j = 0; j < dof; j++) {
        sa += L->A[(size_t)j * (size_t)dof + (size_t)i] * Y[(size_t)k * (size_t)dof + (size_t)j];
        sb += L->B[(size_t)j * (size_t)dof + (size_t)i] * Y[(size_t)k * (size_t)dof + (size_t)j];
      }
      rhs[(size_t)k * (size_t)dof + (size_t)i] = sa;
      rhs[(size_t)(r + k) * (size_t)dof + (size_t)i] = sb;
    }
  memcpy(Yc, Y, sizeof(double) * (size_t)dof * (size_t)r);
  lapack_int rank;
  if (LAPACKE_dgelsd(LAPACK_COL_MAJOR, dof, r, 2 * r, Yc, dof, rhs, dof, sv, 1e-12, &rank))
    goto done;
  /* rhs rows 0..r−1 now hold [Y⁺AY, Y⁺BY] */
  for (int k = 0; k < r; k++) {
    C[(size_t)(r + k) * (size_t)N + (size_t)k] = 1.0; /* ż */
    for (int i = 0; i < r; i++) {
      C[(size_t)k * (size_t)N + (size_t)(r + i)] = rhs[(size_t)k * (size_t)dof + (size_t)i];
      C[(size_t)(r + k) * (size_t)N + (size_t)(r + i)] =
          rhs[(size_t)(r + k) * (size_t)dof + (size_t)i];
    }
  }
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', N, C, N, wr, wi, NULL, 1, VR, N)) goto done;
  /* defaults: the modal approximation ζ = −(Y⁺BY)_kk / (2ω_k), then the companion's
     eigenvalues, each matched to the not yet matched mode of its largest component */
  char *taken = calloc((size_t)r, 1);
  if (!taken) goto done;
  for (int k = 0; k < r; k++) {
    double w0 = 2 * TSG_PI * modes[k].frequency_hz,
           z = -rhs[(size_t)(r + k) * (size_t)dof + (size_t)k] / (2 * w0);
    modes[k].damping_ratio = z;
    modes[k].damped_frequency_hz = z < 1 ? modes[k].frequency_hz * sqrt(1 - z * z) : 0.0;
  }
  for (int e = 0; e < N; e++) {
    if (wi[e] < 0) continue;
    int best = -1;
    double bv = -1;
    for (int k = 0; k < r; k++) { /* z part of the eigenvector */
      if (wi[e] > 0 && taken[k]) continue;
      double re = VR[(size_t)e * (size_t)N + (size_t)k],
             im = wi[e] > 0 ? VR[(size_t)(e + 1) * (size_t)N + (size_t)k] : 0.0;
      if (hypot(re, im) > bv) bv = hypot(re, im), best = k;
    }
    if (best < 0 || (wi[e] == 0 && taken[best])) continue; /* the second of a real pair */
    double mag = hypot(wr[e], wi[e]), w0 = 2 * TSG_PI * modes[best].frequency_hz;
    taken[best] = 1;
    if (wi[e] > 0) {
      modes[best].damping_ratio = mag > 0 ? -wr[e] / mag : 0.0;
      modes[best].damped_frequency_hz = wi[e] / (2 * TSG_PI);
    } else if (w0 > 0) { /* overdamped: λ1 λ2 = ω0², ζ = −(λ1 + λ2)/(2ω0) */
      modes[best].damping_ratio = (w0 * w0 / -wr[e] - wr[e]) / (2 * w0);
      modes[best].damped_frequency_hz = 0.0;
    }
  }
  free(taken);
done:
  free(Y);
  free(AY);
  free(BY);
  free(C);
  free(wr);
  free(wi);
  free(VR);
  free(sv);
  free(Yc);
  free(rhs);
}

/* Eigen-decomposition of A, modes sorted into the three lists. */
static tsg_status classify(lin *L, double zero_tol, tsg_modes_result *r) {
  const int dof = L->dof;
  double *Ac = malloc(sizeof(double) * ((size_t)dof * (size_t)dof + 1));
  L->wr = malloc(sizeof(double) * ((size_t)dof + 1));
  L->wi = malloc(sizeof(double) * ((size_t)dof + 1));
  L->V = malloc(sizeof(double) * ((size_t)dof * (size_t)dof + 1));
  r->modes = calloc((size_t)dof + 1, sizeof(tsg_mode));
  r->zero_modes = calloc((size_t)dof + 1, sizeof(tsg_mode));
  r->unstable = calloc((size_t)dof + 1, sizeof(tsg_mode));
  int *idx = malloc(sizeof(int) * ((size_t)dof + 1));
  tsg_status st = TSG_OK;
  if (!Ac || !L->wr || !L->wi || !L->V || !r->modes || !r->zero_modes || !r->unstable || !idx)
    st = TSG_ERR_NOMEM;
  if (!st && dof > 0) {
    memcpy(Ac, L->A, sizeof(double) * (size_t)dof * (size_t)dof);
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', dof, Ac, dof, L->wr, L->wi, NULL, 1, L->V, dof))
      st = TSG_ERR_INTERNAL;
  }
  double mumax = 0;
  for (int j = 0; !st && j < dof; j++)
    mumax = fmax(mumax, hypot(L->wr[j], L->wi[j]));
  for (int j = 0; !st && j < dof; j++) {
    /* a conjugate pair with a tiny imaginary part is a double real eigenvalue split by
       rounding: its real and imaginary parts are two real shapes; a genuine pair (a
       non-conservative stiffness) is listed once */
    if (j > 0 && L->wi[j] != 0 && L->wi[j] == -L->wi[j - 1] &&
        fabs(L->wi[j]) > 1e-3 * fabs(L->wr[j]) && hypot(L->wr[j], L->wi[j]) > zero_tol * mumax)
      continue;
    double mu = L->wr[j];
    int zero = hypot(mu, L->wi[j]) <= zero_tol * mumax || mumax == 0;
    tsg_mode *md;
    if (zero)
      md = &r->zero_modes[r->zero_count++];
    else if (mu > 0)
      md = &r->unstable[r->unstable_count++];
    else {
      idx[r->count] = j;
      md = &r->modes[r->count++];
    }
    st = make_mode(L, j, mu, md);
    if (zero) md->frequency_hz = md->damped_frequency_hz = 0;
  }
  if (!st) damping(L, idx, r->count, r->modes);
  if (!st) {
    qsort(r->modes, (size_t)r->count, sizeof(tsg_mode), cmp_mode);
    qsort(r->unstable, (size_t)r->unstable_count, sizeof(tsg_mode), cmp_mode);
  }
  free(Ac);
  free(idx);
  return st;
}

/* The state to linearise about: the equilibrium of @p mm, or its nodes as given. */
static tsg_status modes_state(const tsg_model *mm, const tsg_modes_options *o, double *n,
                              tsg_modes_result *r, char *err, size_t err_size) {
  if (o->at_given_state) {
    memcpy(r->xyz, mm->node_xyz, sizeof(double) * 3 * (size_t)mm->n_nodes);
    tsgs_full_from_nodes(mm, NULL, n);
    r->residual = tsgs_static_residual(mm, n);
    return TSG_OK;
  }
  tsg_equilibrium_result e;
  tsg_status st = tsg_equilibrium(mm, NULL, &e, err, err_size);
  if (!st) {
    memcpy(r->xyz, e.xyz, sizeof(double) * 3 * (size_t)mm->n_nodes);
    tsgs_full_from_nodes(mm, e.xyz, n);
    r->residual = e.residual;
  }
  tsg_equilibrium_result_free(&e);
  return st;
}

tsg_status tsg_modes(const tsg_model *m, const tsg_modes_options *o, tsg_modes_result *r, char *err,
                     size_t err_size) {
  if (!m || !r) return tsgi_errf(err, err_size, TSG_ERR_ARG, "modes: no model or result");
  memset(r, 0, sizeof *r);
  if (!m->finalized) return tsgi_errf(err, err_size, TSG_ERR_STATE, "modes: model not finalised");
  tsg_modes_options opt = o ? *o : tsg_default_modes_options();
  if (!(opt.zero_tol > 0 && opt.zero_tol < 1))
    return tsgi_errf(err, err_size, TSG_ERR_ARG, "modes: zero_tol must be in (0, 1)");
  if ((double)m->nr * m->nr > 2e7)
    return tsgi_errf(err, err_size, TSG_ERR_TOO_LARGE,
                     "modes: %d coordinates are too many for the dense eigenproblem", m->nr);
  /* in vacuum: the same model without its fluid and added mass */
  tsg_model vac = *m;
  double *mA0 = calloc((size_t)m->nb + 1, sizeof(double));
  int fluid = m->fluid.enabled && !opt.vacuum;
  if (!fluid) {
    vac.fluid.enabled = 0;
    vac.mA = mA0;
  }
  const tsg_model *mm = fluid ? m : &vac;
  lin L = {mm, NULL, fluid, 0, NULL, NULL, NULL, NULL, NULL, NULL};
  double *n = malloc(sizeof(double) * (size_t)m->ncoord), *Aq = NULL, *Av = NULL;
  r->nodes = m->n_nodes;
  r->in_fluid = fluid;
  r->xyz = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
  tsg_status st = (!n || !mA0 || !r->xyz) ? TSG_ERR_NOMEM : TSG_OK;
  if (!st) st = modes_state(mm, &opt, n, r, err, err_size);
  if (st) goto done;
  L.n = n;
  L.dof = tangent_basis(mm, n, &L.T);
  if (L.dof < 0) st = TSG_ERR_NOMEM;
  size_t sz = (size_t)m->nr * (size_t)(L.dof > 0 ? L.dof : 0) + 1;
  if (!st) {
    Aq = malloc(sizeof(double) * sz);
    Av = malloc(sizeof(double) * sz);
    L.A = malloc(sizeof(double) * ((size_t)L.dof * (size_t)L.dof + 1));
    L.B = malloc(sizeof(double) * ((size_t)L.dof * (size_t)L.dof + 1));
    if (!Aq || !Av || !L.A || !L.B) st = TSG_ERR_NOMEM;
  }
  if (!st && L.dof > 0) st = tsgi_linearize(mm, n, L.T, L.dof, Aq, Av);
  if (!st && L.dof > 0) {
    atb(m->nr, L.dof, L.dof, L.T, Aq, L.A);
    atb(m->nr, L.dof, L.dof, L.T, Av, L.B);
  }
  if (!st) st = classify(&L, opt.zero_tol, r);
  if (st == TSG_ERR_SINGULAR)
    tsgi_errf(err, err_size, st, "modes: the constrained equations of motion are singular");
  else if (st)
    tsgi_errf(err, err_size, st, "modes: %s", tsg_status_string(st));
done:
  free(n);
  free(mA0);
  free(Aq);
  free(Av);
  free(L.T);
  free(L.A);
  free(L.B);
  free(L.wr);
  free(L.wi);
  free(L.V);
  if (st) tsg_modes_result_free(r);
  return st;
}
