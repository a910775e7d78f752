/* The paper's centre-force fluid model of one bar (eq. 27-29) and the added-mass coupling
 * of each law, as inline functions of per-bar coefficients: fluid.c calls them for every
 * bar, and the dynamics' lean pass (dynamics.c) with coefficients computed once per model.
 * Both therefore compute the same numbers in the same order. */
#ifndef TSG_FLUID_CENTRE_H
#define TSG_FLUID_CENTRE_H

#include "core/vec3.h"
#include "tsgflow.h"

/* Constants of one bar of length L and diameter d in fluid f: the factors of ‖vn‖ vn
 * (drag, eq. 28), of √(taylor_arg ‖vn‖) vt (Taylor friction, eq. 27), of ‖vn‖ ω / 12
 * (rotation drag, eq. 29), and −ρ V, the factor of g in the buoyancy. */
typedef struct {
  double drag, taylor, taylor_arg, torque, buoy;
} tsgi_fluid_coef;

/* −ρ V of a bar of length L and diameter d: its buoyancy is −ρ V g. */
static inline double tsgi_fluid_buoyancy_factor(const tsg_fluid_def *f, double L, double d) {
  const double volume = TSG_PI * 0.25 * d * d * L;
  return -f->density * volume;
}

static inline tsgi_fluid_coef tsgi_fluid_coef_of(const tsg_fluid_def *f, double L, double d) {
  const double rho = f->density, mu = f->viscosity;
  tsgi_fluid_coef c;
  c.drag = -f->c_pressure * 0.5 * rho * L * d;
  c.taylor = -2.7 * f->c_tangential * L;
  c.taylor_arg = rho * mu * d;
  c.torque = -f->c_pressure * rho * d * L * L * L;
  c.buoy = tsgi_fluid_buoyancy_factor(f, L, d);
  return c;
}

/* Drag, Taylor friction and rotation drag from the centre's relative velocity vt + vn. */
static inline void tsgi_fluid_centre(const tsgi_fluid_coef *c, const double *vt, const double *vn,
                                     const double *omega, double fR[3], double tauR[3]) {
  const double vn_norm = v3_norm(vn);
  v3_scale(vn, c->drag * vn_norm, fR);                        /* eq. 28 */
  v3_axpy(c->taylor * sqrt(c->taylor_arg * vn_norm), vt, fR); /* eq. 27 */
  v3_scale(omega, c->torque * vn_norm / 12.0, tauR);          /* eq. 29 */
}

/* Factor of mA (ω × vt) in the force of law f->added_mass_model. */
static inline double tsgi_fluid_coupling_factor(const tsg_fluid_def *f) {
  return f->added_mass_model == TSG_ADDED_MASS_PAPER     ? f->c_coupling
         : f->added_mass_model == TSG_ADDED_MASS_MORISON ? 0.0
                                                         : 1.0;
}

/* The velocity-dependent added-mass terms (docs/physics.md); the −mA an and −(mA l²/12) ω̇
 * parts are in the mass matrix. All laws but paper and morison do exactly the work −dT_f/dt
 * with T_f = ½ mA ‖vn‖² + ½ (mA l²/12) ‖ω‖². b is the bar vector, inv_l2 = 1/‖b‖². */
static inline void tsgi_fluid_coupling(const tsg_fluid_def *f, const double *omega, const double *b,
                                       double inv_l2, double mA, const double *vt, const double *vn,
                                       double fR[3], double tauR[3]) {
  const double c = tsgi_fluid_coupling_factor(f);
  if (c == 0.0) return;
  double wxvt[3];
  v3_cross(omega, vt, wxvt);
  v3_axpy(c * mA, wxvt, fR); /* the fluid's normal momentum turning with the bar */
  if (f->added_mass_model != TSG_ADDED_MASS_KIRCHHOFF) return;
  double wxb[3], munk[3];
  v3_cross(omega, b, wxb);                       /* l (ω × ê) */
  v3_axpy(mA * v3_dot(wxb, vn) * inv_l2, b, fR); /* mA ((ω × ê)·vn) ê */
  v3_cross(vt, vn, munk);
  v3_axpy(-mA, munk, tauR); /* Munk moment −mA (vt × vn) */
}

#include "core/v2.h"
#if TSG_HAVE_V2
/* Two bars at a time, lane by lane in the operations above (the lean pass's pairs). */
typedef struct {
  tsg_v2 drag, taylor, taylor_arg, torque;
} tsgi_fluid_coef_v2;

static inline void tsgi_fluid_centre_v2(const tsgi_fluid_coef_v2 *c, const tsg_v2 *vt,
                                        const tsg_v2 *vn, const tsg_v2 *omega, tsg_v2 fR[3],
                                        tsg_v2 tauR[3]) {
  const tsg_v2 vn_norm = v2_sqrt(v2_dot(vn, vn));
  v2_scale3(vn, c->drag * vn_norm, fR);
  v2_axpy3(c->taylor * v2_sqrt(c->taylor_arg * vn_norm), vt, fR);
  v2_scale3(omega, c->torque * vn_norm / 12.0, tauR);
}

static inline void tsgi_fluid_coupling_v2(const tsg_fluid_def *f, const tsg_v2 *omega,
                                          const tsg_v2 *b, tsg_v2 inv_l2, tsg_v2 mA,
                                          const tsg_v2 *vt, const tsg_v2 *vn, tsg_v2 fR[3],
                                          tsg_v2 tauR[3]) {
  const double c = tsgi_fluid_coupling_factor(f);
  if (c == 0.0) return;
  tsg_v2 wxvt[3];
  v2_cross3(omega, vt, wxvt);
  v2_axpy3(c * mA, wxvt, fR);
  if (f->added_mass_model != TSG_ADDED_MASS_KIRCHHOFF) return;
  tsg_v2 wxb[3], munk[3];
  v2_cross3(omega, b, wxb);
  v2_axpy3(mA * v2_dot(wxb, vn) * inv_l2, b, fR);
  v2_cross3(vt, vn, munk);
  v2_axpy3(-mA, munk, tauR);
}
#endif

#endif
