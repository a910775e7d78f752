/* The mass of one bar in its centre/vector coordinates (r, b), x(s) = r + s b, s in [−½, ½].
 *
 * Design note. A rigid line body's kinetic energy is T = ½ ∫ ‖ṙ + s ḃ‖² dm; with point
 * masses m1, m2 at its ends (s = ∓½) and a uniform bar mb this is ½ [ṙ; ḃ]ᵀ M [ṙ; ḃ] with
 *   M = [[a, g], [g, c]] ⊗ I,  a = mb + m1 + m2,  g = (m2 − m1)/2,  c = mb/12 + (m1 + m2)/4.
 * The fluid's normal added mass m' per metre over a wetted segment of the bar adds only
 * normal to it (H = I − ê êᵀ):  [[mA_w, mA_w sc], [mA_w sc, mA_w s2]] ⊗ H, with mA_w the
 * wetted added mass, sc the mean of s and s2 the mean of s² over the wetted segment (0 and
 * 1/12 for a bar wholly under water: the paper's mb I + mA H and (mb/12) I + (mA/12) H).
 * Every block is a combination of ê êᵀ and H, so M splits into a 2×2 matrix along the
 * bar ("axial") and one in the plane normal to it ("normal"): products, solves and
 * energies are 2×2 algebra in each.
 */
#ifndef TSG_BAR_MASS_H
#define TSG_BAR_MASS_H

#include "core/vec3.h"

/// [[a, g], [g, c]]: the (r, r), (r, b) and (b, b) coefficients in one direction.
typedef struct {
  double a, g, c;
} tsgi_mass2;

/// A bar's mass: along the bar and normal to it.
typedef struct {
  tsgi_mass2 ax, nr;
} tsgi_bar_mass;

/// Rigid mass of a uniform bar mb with point masses m1 (base) and m2 (top) at its ends.
static inline tsgi_bar_mass tsgi_bar_mass_rigid(double mb, double m1, double m2) {
  tsgi_mass2 r = {mb + m1 + m2, 0.5 * (m2 - m1), mb / 12.0 + 0.25 * (m1 + m2)};
  tsgi_bar_mass M = {r, r};
  return M;
}

/// Adds the normal added mass mA_w of a wetted segment (mean s: sc, mean s²: s2).
static inline void tsgi_bar_mass_add_fluid(tsgi_bar_mass *M, double mA_w, double sc, double s2) {
  M->nr.a += mA_w;
  M->nr.g += mA_w * sc;
  M->nr.c += mA_w * s2;
}

/// (Fr, Fb) = M (x, y) for bar vector b (1/‖b‖² = il2).
static inline void tsgi_bar_mass_mul(const tsgi_bar_mass *M, const double *b, double il2,
                                     const double *x, const double *y, double *Fr, double *Fb) {
  const double sx = v3_dot(b, x) * il2, sy = v3_dot(b, y) * il2;
  for (int k = 0; k < 3; k++) {
    double xa = sx * b[k], ya = sy * b[k], xn = x[k] - xa, yn = y[k] - ya;
    Fr[k] = M->ax.a * xa + M->ax.g * ya + M->nr.a * xn + M->nr.g * yn;
    Fb[k] = M->ax.g * xa + M->ax.c * ya + M->nr.g * xn + M->nr.c * yn;
  }
}

/// ½ [ṙ; ḃ]ᵀ M [ṙ; ḃ].
static inline double tsgi_bar_mass_energy(const tsgi_bar_mass *M, const double *b, double il2,
                                          const double *rd, const double *bd) {
  double Fr[3], Fb[3];
  tsgi_bar_mass_mul(M, b, il2, rd, bd, Fr, Fb);
  return 0.5 * (v3_dot(Fr, rd) + v3_dot(Fb, bd));
}

/// Nodal product: (f1, f2) = M_nodal (v1, v2), M in the bar-end coordinates n1 = r − b/2,
/// n2 = r + b/2 (generalised forces f1 = ½ Fr − Fb, f2 = ½ Fr + Fb).
static inline void tsgi_bar_mass_mul_nodal(const tsgi_bar_mass *M, const double *b, double il2,
                                           const double *v1, const double *v2, double *f1,
                                           double *f2) {
  double rd[3], bd[3], Fr[3], Fb[3];
  for (int k = 0; k < 3; k++) {
    rd[k] = 0.5 * (v1[k] + v2[k]);
    bd[k] = v2[k] - v1[k];
  }
  tsgi_bar_mass_mul(M, b, il2, rd, bd, Fr, Fb);
  for (int k = 0; k < 3; k++) {
    f1[k] = 0.5 * Fr[k] - Fb[k];
    f2[k] = 0.5 * Fr[k] + Fb[k];
  }
}

typedef struct tsg_model tsg_model;

/// Bar i's mass at the bar-end positions n (6 nb) and time t: rigid with its point masses;
/// with_fluid adds the added masses (the bar's wetted segment, wetted spheres).
tsgi_bar_mass tsgi_model_bar_mass(const tsg_model *m, int i, const double *n, double t,
                                  int with_fluid);

/// Node accelerations [n̈1; n̈2] of a uniform bar (vector b, 1/‖b‖² = il2, 1/(mb + mA) =
/// inv_mt, 1/mb = inv_mb) from F_r and F_b: m⁻¹ = H/(mb + mA) + (I − H)/mb, r̈ = m⁻¹ F_r,
/// b̈ = 12 m⁻¹ F_b (closed form of eq. 37-38), n1,2 = r ∓ b/2.
static inline void tsgi_uniform_bar_accel(const double *b, double il2, double inv_mt, double inv_mb,
                                          const double *Fr, const double *Fb, double *acc6) {
  const double sr = v3_dot(b, Fr) * il2, sb = v3_dot(b, Fb) * il2;
  for (int k = 0; k < 3; k++) {
    const double pr = sr * b[k], pb = sb * b[k];
    const double rdd = inv_mt * (Fr[k] - pr) + inv_mb * pr;
    const double bdd = inv_mt * (Fb[k] - pb) + inv_mb * pb;
    acc6[k] = rdd - 6.0 * bdd;
    acc6[3 + k] = rdd + 6.0 * bdd;
  }
}

/// An anchored bar: a uniform bar (mass mb, added mass mA, vector b, 1/‖b‖² = il2) whose
/// end e (0 or 1) is fixed in x, y and z and which has no other constraint. Its block of
/// P G Pᵀ is G_ee = H/mb + 4 (I − H)/(mb + mA), of inverse mb H + ¼ (mb + mA)(I − H)
/// (docs/numerics.md §2). From the unconstrained accelerations acc6 (n̈1; n̈2), writes the
/// reaction at the fixed end (react: the forces of its x, y, z rows, −G_ee⁻¹ n̈_e), and
/// moves the free end by −H n̈_e + ½ (I − H) n̈_e; the fixed end's acceleration is zero.
static inline void tsgi_anchored_accel(const double *b, double il2, double mb, double mA, int e,
                                       double *acc6, double react[3]) {
  double *ae = acc6 + 3 * e, *ao = acc6 + 3 * (1 - e), ax[3], an[3];
  const double s = v3_dot(b, ae) * il2, mq = 0.25 * (mb + mA);
  for (int k = 0; k < 3; k++) {
    ax[k] = s * b[k];      /* along the bar */
    an[k] = ae[k] - ax[k]; /* normal to it */
    react[k] = -(mb * ax[k] + mq * an[k]);
  }
  for (int k = 0; k < 3; k++) {
    ao[k] += 0.5 * an[k] - ax[k];
    ae[k] = 0.0;
  }
}

#endif
