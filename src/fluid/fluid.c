/* Fluid forces on bars (paper §3; readings in docs/physics.md).
 *
 * v = ṙ − u(r, t) is the velocity relative to the fluid; vt its part along the bar and
 * vn = H v the normal part. Eq. 33-35:
 *   fR = −cp (ρ/2) l d ‖vn‖ vn + c_c mA (ω × vt) − 2.7 ct l √(ρ µ d ‖vn‖) vt
 *   τR = −(1/12) cp ρ d l³ ‖vn‖ ω
 * with c_c = 1 (crossflow, the default; kirchhoff adds an axial force and the Munk
 * moment), 0 (morison) or the paper's coefficients.coupling = +2 (paper).
 */
#include "fluid/fluid.h"

#include <math.h>
#include <string.h>

#include "core/vec3.h"
#include "model/model_impl.h"

void tsgi_fluid_velocity(const tsg_fluid_def *f, const double g[3], const double x[3], double t,
                         double u[3], double dudt[3]) {
  memcpy(u, f->velocity, 3 * sizeof(double));
  if (dudt) dudt[0] = dudt[1] = dudt[2] = 0;
  switch (f->flow) {
  case TSG_FLOW_UNIFORM:
    break;
  case TSG_FLOW_SHEAR: {
    double s = (x[2] - f->shear_z0) / f->shear_height;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    v3_scale(f->velocity, s, u);
    break;
  }
  case TSG_FLOW_WAVE: {
    /* linear deep-water Airy wave travelling along +x: ω² = k g */
    double gg = v3_norm(g);
    if (!(gg > 0)) gg = 9.81;
    double w = 2.0 * TSG_PI / f->wave_period, k = w * w / gg, a = 0.5 * f->wave_height;
    double zr = x[2] - f->wave_depth_z0;
    double decay = exp(k * (zr < 0 ? zr : 0)); /* above the still surface: no growth */
    double ph = k * x[0] - w * t;
    u[0] += a * w * decay * cos(ph);
    u[2] += a * w * decay * sin(ph);
    if (dudt) {
      dudt[0] = a * w * w * decay * sin(ph);
      dudt[2] = -a * w * w * decay * cos(ph);
    }
    break;
  }
  }
}

/* Gauss-Legendre points and weights on [0, 1], 4 points: each half of a bar is
 * integrated separately, so |s|-type kinks at the centre cost no accuracy. */
static const double gauss4_x[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                   0.9305681557970263};
static const double gauss4_w[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                   0.1739274225687269};

/* Strip theory (beyond the paper): drag and Taylor friction per unit length from the
 * local relative velocity at points along the bar, integrated to a force at the centre
 * and a torque about it. */
static void strip_forces(const tsg_fluid_def *f, const double g[3], double t,
                         const tsgi_fluid_bar_in *in, double fR[3], double tauR[3],
                         double *p_diss) {
  const double rho = f->density, mu = f->viscosity, d = in->d, l = in->L;
  fR[0] = fR[1] = fR[2] = 0;
  tauR[0] = tauR[1] = tauR[2] = 0;
  for (int half = 0; half < 2; half++)
    for (int q = 0; q < 4; q++) {
      double s = half ? 0.5 * gauss4_x[q] : -0.5 * gauss4_x[q]; /* in [−½, ½] */
      double w = 0.5 * gauss4_w[q] * l;                         /* metres of bar */
      double x[3], xd[3], u[3], v[3], vt[3], vn[3], fl[3], arm[3], m[3];
      for (int k = 0; k < 3; k++) {
        x[k] = in->r[k] + s * in->b[k];
        xd[k] = in->rd[k] + s * in->bd[k];
      }
      tsgi_fluid_velocity(f, g, x, t, u, NULL);
      v3_sub(xd, u, v);
      v3_scale(in->b, v3_dot(in->b, v) * in->inv_l2, vt);
      v3_sub(v, vt, vn);
      double vnn = v3_norm(vn);
      v3_scale(vn, -f->c_pressure * 0.5 * rho * d * vnn, fl);
      v3_axpy(-2.7 * f->c_tangential * sqrt(rho * mu * d * vnn), vt, fl);
      v3_axpy(w, fl, fR);
      *p_diss += w * v3_dot(fl, v); /* on the local relative velocity: <= 0 */
      v3_scale(in->b, s, arm);
      v3_cross(arm, fl, m);
      v3_axpy(w, m, tauR);
    }
}

/* The paper's model (eq. 27-29): drag, Taylor friction and torque from the velocity of
 * the bar's centre. */
static void centre_forces(const tsg_fluid_def *f, const double *vt, const double *vn,
                          const tsgi_fluid_bar_in *in, double fR[3], double tauR[3]) {
  const double rho = f->density, mu = f->viscosity, l = in->L, d = in->d;
  double vn_norm = v3_norm(vn);
  v3_scale(vn, -f->c_pressure * 0.5 * rho * l * d * vn_norm, fR);                   /* eq. 28 */
  v3_axpy(-2.7 * f->c_tangential * l * sqrt(rho * mu * d * vn_norm), vt, fR);       /* eq. 27 */
  v3_scale(in->omega, -f->c_pressure * rho * d * l * l * l * vn_norm / 12.0, tauR); /* eq. 29 */
}

/* The velocity-dependent added-mass terms of f->added_mass_model (docs/physics.md); the
 * −mA an and −(mA l²/12) ω̇ parts are in the mass matrix. All laws but paper and morison
 * do exactly the work −dT_f/dt with T_f = ½ mA ‖vn‖² + ½ (mA l²/12) ‖ω‖². */
static void added_mass_coupling(const tsg_fluid_def *f, const tsgi_fluid_bar_in *in,
                                const double *vt, const double *vn, double fR[3], double tauR[3]) {
  double c = f->added_mass_model == TSG_ADDED_MASS_PAPER     ? f->c_coupling
             : f->added_mass_model == TSG_ADDED_MASS_MORISON ? 0.0
                                                             : 1.0;
  if (c == 0.0) return;
  double wxvt[3];
  v3_cross(in->omega, vt, wxvt);
  v3_axpy(c * in->mA, wxvt, fR); /* the fluid's normal momentum turning with the bar */
  if (f->added_mass_model != TSG_ADDED_MASS_KIRCHHOFF) return;
  double wxb[3], munk[3];
  v3_cross(in->omega, in->b, wxb);                           /* l (ω × ê) */
  v3_axpy(in->mA * v3_dot(wxb, vn) * in->inv_l2, in->b, fR); /* mA ((ω × ê)·vn) ê */
  v3_cross(vt, vn, munk);
  v3_axpy(-in->mA, munk, tauR); /* Munk moment −mA (vt × vn) */
}

void tsgi_fluid_bar(const tsg_fluid_def *f, const double g[3], double t,
                    const tsgi_fluid_bar_in *in, double fR[3], double tauR[3]) {
  tsgi_fluid_bar_ex(f, g, t, in, fR, tauR, NULL);
}

void tsgi_fluid_bar_ex(const tsg_fluid_def *f, const double g[3], double t,
                       const tsgi_fluid_bar_in *in, double fR[3], double tauR[3], double *p_diss) {
  double u[3], dudt[3], v[3], vt[3], vn[3], pd = 0;
  tsgi_fluid_velocity(f, g, in->r, t, u, dudt);
  v3_sub(in->rd, u, v);
  v3_scale(in->b, v3_dot(in->b, v) * in->inv_l2, vt);
  v3_sub(v, vt, vn);
  if (f->strip) {
    strip_forces(f, g, t, in, fR, tauR, &pd);
  } else {
    centre_forces(f, vt, vn, in, fR, tauR);
    pd = v3_dot(fR, v) + v3_dot(tauR, in->omega); /* drag on the relative motion: <= 0 */
  }
  if (p_diss) *p_diss += pd;
  added_mass_coupling(f, in, vt, vn, fR, tauR);
  const double volume = TSG_PI * 0.25 * in->d * in->d * in->L;
  if (f->buoyancy) v3_axpy(-f->density * volume, g, fR); /* beyond: ρ g V, up against gravity */
  if (f->flow == TSG_FLOW_WAVE) {
    /* beyond: inertia of an accelerating fluid, Froude-Krylov + added mass, normal part */
    double an[3];
    v3_perp(in->b, in->inv_l2, dudt, an);
    v3_axpy(f->density * volume + in->mA, an, fR);
  }
}

double tsgi_fluid_kinetic_energy(const tsg_model *m, double t, const double *n, const double *nd) {
  if (!m->fluid.enabled) return 0.0;
  double e = 0;
  for (int i = 0; i < m->nb; i++) {
    const double *n1 = n + 6 * i, *v1 = nd + 6 * i;
    double b[3], bd[3], r[3], rd[3], u[3], v[3], vn[3], w[3];
    for (int k = 0; k < 3; k++) {
      b[k] = n1[3 + k] - n1[k];
      bd[k] = v1[3 + k] - v1[k];
      r[k] = 0.5 * (n1[k] + n1[3 + k]);
      rd[k] = 0.5 * (v1[k] + v1[3 + k]);
    }
    double il2 = 1.0 / v3_dot(b, b);
    tsgi_fluid_velocity(&m->fluid, m->gravity, r, t, u, NULL);
    v3_sub(rd, u, v);
    v3_perp(b, il2, v, vn);
    v3_cross(b, bd, w);
    e += 0.5 * m->mA[i] * (v3_dot(vn, vn) + il2 * v3_dot(w, w) / 12.0); /* ‖ω‖² l² = ‖b×ḃ‖²/l² */
  }
  return e;
}

/* Pressure drag and Taylor friction of a string of diameter d (a cylinder, eq. 27-28 with
 * the string's length), from the relative velocity of its midpoint, half to each end; none
 * when the midpoint is above a free surface. Strings are massless: no added mass. */
void tsgi_fluid_strings(const tsg_model *m, double t, const double *n, const double *nd, double *f,
                        tsgi_power *pw) {
  const tsg_fluid_def *fl = &m->fluid;
  const double rho = fl->density, mu = fl->viscosity;
  for (int s = 0; s < m->ns; s++) {
    double d = m->strings[s].diameter;
    if (!(d > 0)) continue;
    int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    double x[3], xd[3], sv[3], u[3], v[3], vt[3], vn[3], F[3];
    for (int k = 0; k < 3; k++) {
      x[k] = 0.5 * (n[3 * a + k] + n[3 * b + k]);
      xd[k] = 0.5 * (nd[3 * a + k] + nd[3 * b + k]);
      sv[k] = n[3 * b + k] - n[3 * a + k];
    }
    if (fl->has_surface && x[2] > fl->surface) continue;
    double l2 = v3_dot(sv, sv), l = sqrt(l2);
    tsgi_fluid_velocity(fl, m->gravity, x, t, u, NULL);
    v3_sub(xd, u, v);
    v3_scale(sv, v3_dot(sv, v) / l2, vt);
    v3_sub(v, vt, vn);
    double vnn = v3_norm(vn);
    v3_scale(vn, -fl->c_pressure * 0.5 * rho * l * d * vnn, F);
    v3_axpy(-2.7 * fl->c_tangential * l * sqrt(rho * mu * d * vnn), vt, F);
    v3_axpy(0.5, F, f + 3 * a);
    v3_axpy(0.5, F, f + 3 * b);
    if (pw) {
      pw->fluid += v3_dot(F, xd);
      pw->fluid_dissipation += v3_dot(F, v);
    }
  }
}
