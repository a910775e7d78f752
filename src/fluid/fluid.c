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
#include "fluid/fluid_centre.h"
#include "model/model_impl.h"

/* Linear deep-water Airy wave travelling along +x: angular frequency, wave number
 * (ω² = k g) and amplitude. */
static void wave_params(const tsg_fluid_def *f, const double g[3], double *w, double *k,
                        double *a) {
  double gg = v3_norm(g);
  if (!(gg > 0)) gg = 9.81;
  *w = 2.0 * TSG_PI / f->wave_period;
  *k = *w * *w / gg;
  *a = 0.5 * f->wave_height;
}

double tsgi_fluid_surface_z(const tsg_fluid_def *f, const double g[3], const double x[3],
                            double t) {
  if (f->flow != TSG_FLOW_WAVE) return f->surface;
  double w, k, a;
  wave_params(f, g, &w, &k, &a);
  return f->surface + a * cos(k * x[0] - w * t); /* η, in phase with u_x at the crest */
}

/* Height above the free surface of the point s of the bar. */
static double height_at(const tsg_fluid_def *f, const double g[3], double t, const double *r,
                        const double *b, double s) {
  double x[3];
  for (int k = 0; k < 3; k++)
    x[k] = r[k] + s * b[k];
  return x[2] - tsgi_fluid_surface_z(f, g, x, t);
}

/* The crossing point of a bar whose ends are on either side of the surface: regula falsi
 * with the Illinois modification (exact in one step on a flat surface). */
static double crossing(const tsg_fluid_def *f, const double g[3], double t, const double *r,
                       const double *b, double h_lo, double h_hi) {
  double lo = -0.5, hi = 0.5, s = 0.0, tol = 1e-13 * (fabs(h_lo) + fabs(h_hi));
  int side = 0;
  for (int it = 0; it < 60; it++) {
    s = (lo * h_hi - hi * h_lo) / (h_hi - h_lo);
    double h = height_at(f, g, t, r, b, s);
    if (fabs(h) <= tol || hi - lo < 1e-14) break;
    if ((h > 0) == (h_hi > 0)) {
      hi = s, h_hi = h;
      if (side == -1) h_lo *= 0.5;
      side = -1;
    } else {
      lo = s, h_lo = h;
      if (side == 1) h_hi *= 0.5;
      side = 1;
    }
  }
  return s;
}

void tsgi_fluid_wet(const tsg_fluid_def *f, const double g[3], double t, const double *r,
                    const double *b, tsgi_wet *w) {
  const double h1 = height_at(f, g, t, r, b, -0.5), h2 = height_at(f, g, t, r, b, 0.5);
  double sa = -0.5, sb = 0.5;
  if (h1 > 0 && h2 > 0) {
    *w = (tsgi_wet){0.0, 0.0, 0.0, 0.0, 0}; /* dry */
    return;
  }
  w->side = 0;
  if (h1 > 0 || h2 > 0) {
    double s = crossing(f, g, t, r, b, h1, h2);
    w->s_cross = s;
    w->side = h1 <= 0 ? 1 : -1;
    if (h1 <= 0)
      sb = s; /* the base end n1 is wetted */
    else
      sa = s;
  }
  w->phi = sb - sa;
  w->sc = 0.5 * (sa + sb);
  w->s2 = w->sc * w->sc + w->phi * w->phi / 12.0;
}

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
    double w, k, a;
    wave_params(f, g, &w, &k, &a);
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

/* The wetted segment [sc − phi/2, sc + phi/2] is integrated as two halves about its centre
 * sc, 4 Gauss points each: point (half, q) is at s, weighing w metres of bar. */
static void seg_point(const tsgi_wet *wt, double l, int half, int q, double *s, double *w) {
  const double h = 0.5 * wt->phi;
  *s = half ? wt->sc + h * gauss4_x[q] : wt->sc - h * gauss4_x[q];
  *w = h * gauss4_w[q] * l;
}

static const tsgi_wet whole_bar = {1.0, 0.0, 1.0 / 12.0, 0.0, 0};

/* Strip theory (beyond the paper): drag and Taylor friction per unit length from the
 * local relative velocity at points along the (wetted) bar, integrated to a force at the
 * centre and a torque about it. */
static void strip_forces(const tsg_fluid_def *f, const double g[3], double t,
                         const tsgi_fluid_bar_in *in, const tsgi_wet *wt, double fR[3],
                         double tauR[3], double *p_diss) {
  const double rho = f->density, mu = f->viscosity, d = in->d, l = in->L;
  fR[0] = fR[1] = fR[2] = 0;
  tauR[0] = tauR[1] = tauR[2] = 0;
  for (int half = 0; half < 2; half++)
    for (int q = 0; q < 4; q++) {
      double s, w; /* s in [−½, ½], w metres of bar */
      seg_point(wt, l, half, q, &s, &w);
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
      if (in->q_axial) *in->q_axial += w * s * v3_dot(in->b, fl) * sqrt(in->inv_l2);
      *p_diss += w * v3_dot(fl, v); /* on the local relative velocity: <= 0 */
      v3_scale(in->b, s, arm);
      v3_cross(arm, fl, m);
      v3_axpy(w, m, tauR);
    }
}

/* Wave inertia (beyond the paper), strip theory over the wetted segment: per metre the
 * Froude-Krylov force ρ A ∂u/∂t (along the bar too) and the added-mass force m' H ∂u/∂t,
 * added to the force at the centre and the torque about it. */
static void wave_inertia(const tsg_fluid_def *f, const double g[3], double t,
                         const tsgi_fluid_bar_in *in, const tsgi_wet *wt, double fR[3],
                         double tauR[3]) {
  const double rhoA = f->density * TSG_PI * 0.25 * in->d * in->d, mpl = in->mA / in->L;
  for (int half = 0; half < 2; half++)
    for (int q = 0; q < 4; q++) {
      double s, w, x[3], u[3], dudt[3], an[3], fl[3], arm[3], m[3];
      seg_point(wt, in->L, half, q, &s, &w);
      for (int k = 0; k < 3; k++)
        x[k] = in->r[k] + s * in->b[k];
      tsgi_fluid_velocity(f, g, x, t, u, dudt);
      v3_perp(in->b, in->inv_l2, dudt, an);
      v3_scale(dudt, w * rhoA, fl);
      v3_axpy(w * mpl, an, fl);
      v3_add(fR, fl, fR);
      if (in->q_axial) *in->q_axial += s * v3_dot(in->b, fl) * sqrt(in->inv_l2);
      v3_scale(in->b, s, arm);
      v3_cross(arm, fl, m);
      v3_add(tauR, m, tauR);
    }
}

/* Drag, Taylor friction and the rotation drag of the wetted segment lumped at its centre
 * (eq. 27-29 with its length lw); the torque is about the bar's centre. */
static void wetted_centre_forces(const tsg_fluid_def *f, const tsgi_fluid_bar_in *in,
                                 const double *arm, double lw, const double *v, double F[3],
                                 double T[3], double *p_diss) {
  const double rho = f->density, mu = f->viscosity, d = in->d;
  double vt[3], vn[3], rot[3], m[3];
  v3_scale(in->b, v3_dot(in->b, v) * in->inv_l2, vt);
  v3_sub(v, vt, vn);
  double vnn = v3_norm(vn);
  v3_scale(vn, -f->c_pressure * 0.5 * rho * lw * d * vnn, F);
  v3_axpy(-2.7 * f->c_tangential * lw * sqrt(rho * mu * d * vnn), vt, F);
  v3_scale(in->omega, -f->c_pressure * rho * d * lw * lw * lw * vnn / 12.0, rot);
  *p_diss += v3_dot(F, v) + v3_dot(rot, in->omega); /* <= 0 */
  v3_cross(arm, F, m);
  v3_add(m, rot, T);
}

/* The added-mass force of a changing wetted length (docs/physics.md): with the fluid's
 * kinetic energy T_f = ½ q̇ᵀ M_f(q) q̇ over the wetted part, Lagrange's −d/dt(∂T_f/∂q̇) +
 * ∂T_f/∂q beyond what the mass matrix and the cross-flow terms hold at a fixed wetted
 * length is, with the crossing point s* (σ = +1 wetted below it, −1 above), its rate ṡ*,
 * m' = mA/l and u* the relative normal velocity of the section there, a force at s*:
 *   F* = −σ m' l (ṡ* u* + ½ ‖u*‖² ∇h/h_s),   h(s) = z(s) − ζ(x(s), t),
 * ∇h = (−∂ζ/∂x, 0, 1) and h_s = ∂h/∂s. Its power is −½ σ m' l ṡ* ‖u*‖² in still water: minus
 * the kinetic energy given to (or taken back from) the section entering (leaving) the
 * water, so that bars + fluid keep their energy in an ideal fluid. */
static void wetting_force(const tsg_fluid_def *f, const double g[3], double t,
                          const tsgi_fluid_bar_in *in, const tsgi_wet *w, double fR[3],
                          double tauR[3]) {
  const double s = w->s_cross, mpl = in->mA; /* m' l */
  double x[3], xd[3], u[3], vr[3], un[3], grad[3] = {0, 0, 1}, zt = 0;
  for (int k = 0; k < 3; k++) {
    x[k] = in->r[k] + s * in->b[k];
    xd[k] = in->rd[k] + s * in->bd[k];
  }
  if (f->flow == TSG_FLOW_WAVE) { /* ζ = Z + a cos(kx − ωt) */
    double om, kw, a;
    wave_params(f, g, &om, &kw, &a);
    const double sn = sin(kw * x[0] - om * t);
    grad[0] = a * kw * sn; /* −∂ζ/∂x */
    zt = a * om * sn;      /* ∂ζ/∂t */
  }
  const double hs = v3_dot(grad, in->b);
  if (!(fabs(hs) > 1e-12 * sqrt(1.0 / in->inv_l2))) return; /* lying along the surface */
  const double sdot = -(v3_dot(grad, xd) - zt) / hs;
  tsgi_fluid_velocity(f, g, x, t, u, NULL);
  v3_sub(xd, u, vr);
  v3_perp(in->b, in->inv_l2, vr, un);
  double F[3], arm[3], m[3];
  v3_scale(un, -w->side * mpl * sdot, F);
  v3_axpy(-w->side * mpl * 0.5 * v3_dot(un, un) / hs, grad, F);
  v3_add(fR, F, fR);
  v3_scale(in->b, s, arm);
  v3_cross(arm, F, m);
  v3_add(tauR, m, tauR);
  if (in->q_axial) *in->q_axial += s * v3_dot(in->b, F) * sqrt(in->inv_l2);
}

/* A bar under a free surface (docs/physics.md): every fluid force acts on the wetted
 * segment only, at its centre (or integrated over it in strip theory). */
static void wetted_bar(const tsg_fluid_def *f, const double g[3], double t,
                       const tsgi_fluid_bar_in *in, double fR[3], double tauR[3], double *p_diss) {
  tsgi_wet wl;
  const tsgi_wet *w = in->wet;
  if (!w) {
    tsgi_fluid_wet(f, g, t, in->r, in->b, &wl);
    w = &wl;
  }
  fR[0] = fR[1] = fR[2] = tauR[0] = tauR[1] = tauR[2] = 0;
  if (!(w->phi > 0)) return; /* dry */
  const double lw = w->phi * in->L;
  double arm[3], xc[3], u[3], v[3], vt[3], vn[3], Fa[3] = {0, 0, 0}, Ta[3] = {0, 0, 0}, m[3];
  double pd = 0;
  v3_scale(in->b, w->sc, arm);
  v3_add(in->r, arm, xc);
  for (int k = 0; k < 3; k++)
    v[k] = in->rd[k] + w->sc * in->bd[k];
  tsgi_fluid_velocity(f, g, xc, t, u, NULL);
  v3_sub(v, u, v); /* relative velocity of the wetted centre */
  if (f->strip)
    strip_forces(f, g, t, in, w, fR, tauR, &pd);
  else
    wetted_centre_forces(f, in, arm, lw, v, fR, tauR, &pd);
  if (p_diss) *p_diss += pd;
  v3_scale(in->b, v3_dot(in->b, v) * in->inv_l2, vt);
  v3_sub(v, vt, vn);
  tsgi_fluid_coupling(f, in->omega, in->b, in->inv_l2, in->mA * w->phi, vt, vn, Fa, Ta);
  if (f->buoyancy) v3_axpy(-f->density * TSG_PI * 0.25 * in->d * in->d * lw, g, Fa);
  v3_add(fR, Fa, fR);
  if (in->q_axial && !f->strip) /* the lumped forces act at the wetted centre */
    *in->q_axial += w->sc * v3_dot(in->b, fR) * sqrt(in->inv_l2);
  else if (in->q_axial)
    *in->q_axial += w->sc * v3_dot(in->b, Fa) * sqrt(in->inv_l2);
  v3_cross(arm, Fa, m);
  v3_add(tauR, m, tauR);
  v3_add(tauR, Ta, tauR);
  if (f->flow == TSG_FLOW_WAVE) wave_inertia(f, g, t, in, w, fR, tauR);
  if (w->side && in->mA > 0) wetting_force(f, g, t, in, w, fR, tauR);
}

void tsgi_fluid_bar(const tsg_fluid_def *f, const double g[3], double t,
                    const tsgi_fluid_bar_in *in, double fR[3], double tauR[3]) {
  tsgi_fluid_bar_ex(f, g, t, in, fR, tauR, NULL);
}

void tsgi_fluid_bar_ex(const tsg_fluid_def *f, const double g[3], double t,
                       const tsgi_fluid_bar_in *in, double fR[3], double tauR[3], double *p_diss) {
  if (f->has_surface) {
    wetted_bar(f, g, t, in, fR, tauR, p_diss);
    return;
  }
  double u[3], v[3], vt[3], vn[3], pd = 0;
  tsgi_fluid_velocity(f, g, in->r, t, u, NULL);
  v3_sub(in->rd, u, v);
  v3_scale(in->b, v3_dot(in->b, v) * in->inv_l2, vt);
  v3_sub(v, vt, vn);
  if (f->strip) {
    strip_forces(f, g, t, in, &whole_bar, fR, tauR, &pd);
  } else {
    const tsgi_fluid_coef c = tsgi_fluid_coef_of(f, in->L, in->d);
    tsgi_fluid_centre(&c, vt, vn, in->omega, fR, tauR);
    pd = v3_dot(fR, v) + v3_dot(tauR, in->omega); /* drag on the relative motion: <= 0 */
  }
  if (p_diss) *p_diss += pd;
  tsgi_fluid_coupling(f, in->omega, in->b, in->inv_l2, in->mA, vt, vn, fR, tauR);
  if (f->buoyancy) v3_axpy(tsgi_fluid_buoyancy_factor(f, in->L, in->d), g, fR); /* ρ g V, up */
  if (f->flow == TSG_FLOW_WAVE) wave_inertia(f, g, t, in, &whole_bar, fR, tauR);
}

/* ½ ∫ m' ‖H u_rel(s)‖² ds over bar i's wetted segment: ½ mA_w (‖H v_c‖² + (phi²/12) ‖ḃ‖²)
 * with v_c the relative velocity of the segment's centre. */
static double wetted_kinetic_energy(const tsg_model *m, int i, double t, const double *b,
                                    const double *bd, const double *r, const double *rd,
                                    double il2) {
  tsgi_wet w;
  tsgi_fluid_wet(&m->fluid, m->gravity, t, r, b, &w);
  if (!(w.phi > 0)) return 0.0;
  double xc[3], vc[3], u[3], vn[3];
  for (int k = 0; k < 3; k++) {
    xc[k] = r[k] + w.sc * b[k];
    vc[k] = rd[k] + w.sc * bd[k];
  }
  tsgi_fluid_velocity(&m->fluid, m->gravity, xc, t, u, NULL);
  v3_sub(vc, u, vc);
  v3_perp(b, il2, vc, vn);
  return 0.5 * m->mA[i] * w.phi * (v3_dot(vn, vn) + w.phi * w.phi * v3_dot(bd, bd) / 12.0);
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
    if (m->fluid.has_surface) {
      e += wetted_kinetic_energy(m, i, t, b, bd, r, rd, il2);
      continue;
    }
    tsgi_fluid_velocity(&m->fluid, m->gravity, r, t, u, NULL);
    v3_sub(rd, u, v);
    v3_perp(b, il2, v, vn);
    v3_cross(b, bd, w);
    e += 0.5 * m->mA[i] * (v3_dot(vn, vn) + il2 * v3_dot(w, w) / 12.0); /* ‖ω‖² l² = ‖b×ḃ‖²/l² */
  }
  for (int k = 0; k < m->nn; k++) { /* the spheres of point masses */
    double ms = tsgi_fluid_sphere_added_mass(m, t, k, n + 3 * k), u[3], v[3];
    if (ms == 0) continue;
    tsgi_fluid_velocity(&m->fluid, m->gravity, n + 3 * k, t, u, NULL);
    v3_sub(nd + 3 * k, u, v);
    e += 0.5 * ms * v3_dot(v, v);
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
  for (int j = 0; j < m->n_sdrag; j++) {
    const int s = m->s_drag[j], a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    const double d = m->strings[s].diameter;
    double x[3], xd[3], sv[3], u[3], v[3], vt[3], vn[3], F[3];
    for (int k = 0; k < 3; k++) {
      x[k] = 0.5 * (n[3 * a + k] + n[3 * b + k]);
      xd[k] = 0.5 * (nd[3 * a + k] + nd[3 * b + k]);
      sv[k] = n[3 * b + k] - n[3 * a + k];
    }
    if (fl->has_surface && x[2] > tsgi_fluid_surface_z(fl, m->gravity, x, t)) continue;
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

/* Immersed volume of the sphere of the point mass at nodal point e (0 if it has none):
 * under a free surface the cap of depth h below it, π h² (3R − h)/3, so that buoyancy and
 * added mass grow continuously as it goes under. */
static double wetted_sphere(const tsg_model *m, double t, int e, const double *x) {
  const double d = m->end_sphere[e], R = 0.5 * d;
  if (!(d > 0) || !m->fluid.enabled) return 0.0;
  if (!m->fluid.has_surface) return TSG_PI * d * d * d / 6.0;
  double h = tsgi_fluid_surface_z(&m->fluid, m->gravity, x, t) - (x[2] - R);
  h = h < 0 ? 0 : h > d ? d : h;
  return TSG_PI * h * h * (3 * R - h) / 3.0;
}

double tsgi_fluid_sphere_added_mass(const tsg_model *m, double t, int e, const double *x) {
  return 0.5 * m->fluid.c_added_mass * m->fluid.density * wetted_sphere(m, t, e, x);
}

/* A sphere of diameter d, V its immersed volume: buoyancy ρ g V (when buoyancy is on),
 * pressure drag cp 0.47 ½ ρ (π d²/4) ‖v‖ v (V/V_sphere) on the relative velocity (0.47:
 * a sphere's drag coefficient at moderate Reynolds numbers, cp scaling it like the bars'),
 * and in a wave the Froude-Krylov and added-mass inertia (ρ V + ca ρ V/2) ∂u/∂t. */
int tsgi_fluid_sphere_force(const tsg_model *m, double t, int e, const double *x, const double *xd,
                            double F[3], double *p_diss) {
  const tsg_fluid_def *fl = &m->fluid;
  const double V = wetted_sphere(m, t, e, x);
  F[0] = F[1] = F[2] = 0;
  if (V == 0) return 0;
  const double d = m->end_sphere[e], rho = fl->density;
  double u[3], dudt[3], v[3];
  tsgi_fluid_velocity(fl, m->gravity, x, t, u, dudt);
  v3_sub(xd, u, v);
  const double frac = V / (TSG_PI * d * d * d / 6.0);
  v3_scale(v, -fl->c_pressure * 0.47 * 0.5 * rho * 0.25 * TSG_PI * d * d * v3_norm(v) * frac, F);
  if (p_diss) *p_diss += v3_dot(F, v);
  if (fl->buoyancy) v3_axpy(-rho * V, m->gravity, F);
  if (fl->flow == TSG_FLOW_WAVE)
    v3_axpy(rho * V + tsgi_fluid_sphere_added_mass(m, t, e, x), dudt, F);
  return 1;
}

void tsgi_fluid_spheres(const tsg_model *m, double t, const double *n, const double *nd, double *f,
                        tsgi_power *pw) {
  for (int e = 0; e < m->nn; e++) {
    double F[3];
    if (!(m->end_sphere[e] > 0) || !tsgi_fluid_sphere_force(m, t, e, n + 3 * e, nd + 3 * e, F,
                                                            pw ? &pw->fluid_dissipation : NULL))
      continue;
    v3_add(f + 3 * e, F, f + 3 * e);
    if (pw) pw->fluid += v3_dot(F, nd + 3 * e);
  }
}
