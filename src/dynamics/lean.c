/* The lean pass (lean.h): per bar i with b = n2 − n1, 1/l² = 1/‖b‖², ω = b × ḃ/l²,
 *   F_r = f1 + f2 + fR,  F_b = ½ H (f2 − f1) − (mb/12)(‖ḃ‖²/l²) b − (1/l²) b × τR,
 * r̈ = m⁻¹ F_r, b̈ = 12 m⁻¹ F_b (eq. 37-38), and the power of the added mass
 * −mA an·ṙ − (mA l²/12) θ̈·ω. lean_bar is one bar; lean_pair two, lane by lane. */
#include "dynamics/lean.h"

#include "core/v2.h"
#include "core/vec3.h"
#include "dynamics/bar_mass.h"

typedef struct {
  double fluid, diss, am;
} lean_sums;

/* ---- one bar -------------------------------------------------------------------------- */

/* fR, τR of bar i (coupling and buoyancy included) and their powers. */
static inline void lean_fluid(const tsgi_lean *L, int i, const double *b, double il2,
                              const double *om, const double *rd, double *fR, double *tf,
                              lean_sums *p) {
  const tsg_fluid_def *f = L->fluid;
  double v[3], vt[3], vn[3];
  v3_sub(rd, f->velocity, v);
  v3_scale(b, v3_dot(b, v) * il2, vt);
  v3_sub(v, vt, vn);
  tsgi_fluid_centre(L->fco + i, vt, vn, om, fR, tf);
  p->diss += v3_dot(fR, v) + v3_dot(tf, om);
  tsgi_fluid_coupling(f, om, b, il2, L->mA[i], vt, vn, fR, tf);
  if (f->buoyancy) v3_axpy(L->fco[i].buoy, L->gravity, fR);
  p->fluid += v3_dot(fR, rd) + v3_dot(tf, om);
}

/* Subtracts mA an·ṙ, then (mA l²/12) θ̈·ω, of bar i from *p. */
static inline void lean_added_mass_power(const tsgi_lean *L, int i, const double *b, double il2,
                                         const double *om, const double *rd, const double *acc,
                                         double *p) {
  double bdd[3], rdd[3], hr[3], t1[3];
  v3_sub(acc + 3, acc, bdd);
  for (int k = 0; k < 3; k++)
    rdd[k] = 0.5 * (acc[k] + acc[3 + k]);
  v3_perp(b, il2, rdd, hr);
  *p -= L->mA[i] * v3_dot(hr, rd);
  v3_cross(b, bdd, t1);
  *p -= L->mA12[i] * v3_dot(t1, om);
}

static void lean_bar(const tsgi_lean *L, int i, const double *n, const double *nd, const double *f,
                     double *acc, lean_sums *p) {
  const double *x = n + 6 * i, *v = nd + 6 * i, *f1 = f + 6 * i, *f2 = f1 + 3;
  double b[3], bd[3], om[3], rd[3], fR[3], tf[3], tau[3] = {0, 0, 0};
  v3_sub(x + 3, x, b);
  v3_sub(v + 3, v, bd);
  const double il2 = 1.0 / v3_dot(b, b);
  v3_cross(b, bd, om);
  v3_scale(om, il2, om);
  double Fr[3], Fb[3], df[3], bxt[3];
  v3_add(f1, f2, Fr);
  if (L->fco) {
    for (int k = 0; k < 3; k++)
      rd[k] = 0.5 * (v[k] + v[3 + k]);
    lean_fluid(L, i, b, il2, om, rd, fR, tf, p);
    v3_add(tau, tf, tau);
    v3_add(Fr, fR, Fr);
  }
  v3_sub(f2, f1, df);
  v3_perp(b, il2, df, Fb);
  v3_scale(Fb, 0.5, Fb);
  v3_cross(b, tau, bxt);
  v3_axpy(-L->mb12[i] * v3_dot(bd, bd) * il2, b, Fb);
  v3_axpy(-il2, bxt, Fb);
  tsgi_uniform_bar_accel(b, il2, L->inv_mt[i], L->inv_mb[i], Fr, Fb, acc + 6 * i);
  if (L->anchor && L->anchor[i] >= 0)
    tsgi_anchored_accel(b, il2, L->mb[i], L->mA[i], L->anchor[i], acc + 6 * i, L->react + 3 * i);
  if (L->fco && L->mA[i] != 0) lean_added_mass_power(L, i, b, il2, om, rd, acc + 6 * i, &p->am);
}

#if TSG_HAVE_V2
/* ---- two bars, lane by lane ----------------------------------------------------------- */

/* Lanes: bars i and i + 1. The geometry of both. */
typedef struct {
  tsg_v2 b[3], bd[3], om[3], rd[3], il2;
} pair_geometry;

static inline void pair_geometry_of(const double *x0, const double *x1, const double *v0,
                                    const double *v1, int fluid, pair_geometry *g) {
  tsg_v2 a[3], c[3];
  v2_pair3(x0, x1, a);
  v2_pair3(x0 + 3, x1 + 3, c);
  v2_sub3(c, a, g->b);
  v2_pair3(v0, v1, a);
  v2_pair3(v0 + 3, v1 + 3, c);
  v2_sub3(c, a, g->bd);
  g->il2 = 1.0 / v2_dot(g->b, g->b);
  v2_cross3(g->b, g->bd, g->om);
  v2_scale3(g->om, g->il2, g->om);
  if (fluid)
    for (int k = 0; k < 3; k++)
      g->rd[k] = 0.5 * (a[k] + c[k]);
}

/* The fluid constants of bars i, i + 1 as pairs. */
static inline tsgi_fluid_coef_v2 pair_coef(const tsgi_fluid_coef *c) {
  tsgi_fluid_coef_v2 r = {{c[0].drag, c[1].drag},
                          {c[0].taylor, c[1].taylor},
                          {c[0].taylor_arg, c[1].taylor_arg},
                          {c[0].torque, c[1].torque}};
  return r;
}

/* lean_fluid for both lanes; the powers are summed lane 0 first, as one at a time. */
static inline void pair_fluid(const tsgi_lean *L, int i, const pair_geometry *g, tsg_v2 *fR,
                              tsg_v2 *tf, lean_sums *p) {
  const tsg_fluid_def *f = L->fluid;
  tsg_v2 v[3], vt[3], vn[3];
  for (int k = 0; k < 3; k++)
    v[k] = g->rd[k] - f->velocity[k];
  v2_scale3(g->b, v2_dot(g->b, v) * g->il2, vt);
  v2_sub3(v, vt, vn);
  const tsgi_fluid_coef_v2 c = pair_coef(L->fco + i);
  tsgi_fluid_centre_v2(&c, vt, vn, g->om, fR, tf);
  const tsg_v2 diss = v2_dot(fR, v) + v2_dot(tf, g->om);
  p->diss += diss[0];
  p->diss += diss[1];
  tsgi_fluid_coupling_v2(f, g->om, g->b, g->il2, v2_load(L->mA + i), vt, vn, fR, tf);
  if (f->buoyancy) {
    const tsg_v2 buoy = {L->fco[i].buoy, L->fco[i + 1].buoy};
    for (int k = 0; k < 3; k++)
      fR[k] += buoy * L->gravity[k];
  }
  const tsg_v2 pf = v2_dot(fR, g->rd) + v2_dot(tf, g->om);
  p->fluid += pf[0];
  p->fluid += pf[1];
}

/* tsgi_uniform_bar_accel for both lanes, stored to acc + 6 i. */
static inline void pair_accel(const tsgi_lean *L, int i, const pair_geometry *g, const tsg_v2 *Fr,
                              const tsg_v2 *Fb, tsg_v2 *a1, tsg_v2 *a2, double *acc) {
  const tsg_v2 inv_mt = v2_load(L->inv_mt + i), inv_mb = v2_load(L->inv_mb + i);
  const tsg_v2 sr = v2_dot(g->b, Fr) * g->il2, sb = v2_dot(g->b, Fb) * g->il2;
  for (int k = 0; k < 3; k++) {
    const tsg_v2 pr = sr * g->b[k], pb = sb * g->b[k];
    const tsg_v2 rdd = inv_mt * (Fr[k] - pr) + inv_mb * pr;
    const tsg_v2 bdd = inv_mt * (Fb[k] - pb) + inv_mb * pb;
    a1[k] = rdd - 6.0 * bdd;
    a2[k] = rdd + 6.0 * bdd;
  }
  for (int j = 0; j < 2; j++) {
    v2_lane3(a1, j, acc + 6 * (i + j));
    v2_lane3(a2, j, acc + 6 * (i + j) + 3);
  }
}

/* lean_added_mass_power for both lanes (each only if its mA is not 0), lane 0 first. */
static inline void pair_added_mass_power(const tsgi_lean *L, int i, const pair_geometry *g,
                                         const tsg_v2 *a1, const tsg_v2 *a2, double *p) {
  tsg_v2 bdd[3], rdd[3], hr[3], t1[3];
  v2_sub3(a2, a1, bdd);
  for (int k = 0; k < 3; k++)
    rdd[k] = 0.5 * (a1[k] + a2[k]);
  v2_perp3(g->b, g->il2, rdd, hr);
  v2_cross3(g->b, bdd, t1);
  const tsg_v2 pa = v2_load(L->mA + i) * v2_dot(hr, g->rd);
  const tsg_v2 pb = v2_load(L->mA12 + i) * v2_dot(t1, g->om);
  for (int j = 0; j < 2; j++)
    if (L->mA[i + j] != 0) {
      *p -= pa[j];
      *p -= pb[j];
    }
}

/* The anchored bars of the pair: tsgi_anchored_accel on their stored accelerations. */
static void pair_anchor(const tsgi_lean *L, int i, const pair_geometry *g, double *acc) {
  for (int j = 0; j < 2; j++) {
    const int e = L->anchor[i + j];
    if (e < 0) continue;
    double b[3];
    v2_lane3(g->b, j, b);
    tsgi_anchored_accel(b, g->il2[j], L->mb[i + j], L->mA[i + j], e, acc + 6 * (i + j),
                        L->react + 3 * (i + j));
  }
}

static void lean_pair(const tsgi_lean *L, int i, const double *n, const double *nd, const double *f,
                      double *acc, lean_sums *p) {
  const double *f0 = f + 6 * i, *f1 = f0 + 6;
  pair_geometry g;
  pair_geometry_of(n + 6 * i, n + 6 * i + 6, nd + 6 * i, nd + 6 * i + 6, L->fco != NULL, &g);
  tsg_v2 fa[3], fb[3], Fr[3], Fb[3], df[3], bxt[3], tau[3] = {{0, 0}, {0, 0}, {0, 0}};
  v2_pair3(f0, f1, fa);
  v2_pair3(f0 + 3, f1 + 3, fb);
  v2_add3(fa, fb, Fr);
  if (L->fco) {
    tsg_v2 fR[3], tf[3];
    pair_fluid(L, i, &g, fR, tf, p);
    v2_add3(tau, tf, tau);
    v2_add3(Fr, fR, Fr);
  }
  v2_sub3(fb, fa, df);
  v2_perp3(g.b, g.il2, df, Fb);
  v2_scale3(Fb, (tsg_v2){0.5, 0.5}, Fb);
  v2_cross3(g.b, tau, bxt);
  v2_axpy3(-v2_load(L->mb12 + i) * v2_dot(g.bd, g.bd) * g.il2, g.b, Fb);
  v2_axpy3(-g.il2, bxt, Fb);
  tsg_v2 a1[3], a2[3];
  pair_accel(L, i, &g, Fr, Fb, a1, a2, acc);
  if (L->anchor && (L->anchor[i] >= 0 || L->anchor[i + 1] >= 0)) {
    pair_anchor(L, i, &g, acc);
    v2_pair3(acc + 6 * i, acc + 6 * i + 6, a1);
    v2_pair3(acc + 6 * i + 3, acc + 6 * i + 9, a2);
  }
  if (L->fco) pair_added_mass_power(L, i, &g, a1, a2, &p->am);
}
#endif

void tsgi_lean_pass(const tsgi_lean *L, const double *n, const double *nd, const double *f,
                    double *acc, tsgi_power *pw, int pairs) {
  lean_sums p = {pw->fluid, pw->fluid_dissipation, 0.0};
  int i = 0;
#if TSG_HAVE_V2
  if (pairs)
    for (; i + 1 < L->nb; i += 2)
      lean_pair(L, i, n, nd, f, acc, &p);
#else
  (void)pairs;
#endif
  for (; i < L->nb; i++)
    lean_bar(L, i, n, nd, f, acc, &p);
  pw->fluid = p.fluid + p.am;
  pw->fluid_dissipation = p.diss;
}
