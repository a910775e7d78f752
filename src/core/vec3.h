/* Small inline helpers for 3-vectors (double[3]) used throughout the physics. */
#ifndef TSG_VEC3_H
#define TSG_VEC3_H

#include <math.h>

#define TSG_PI 3.14159265358979323846

static inline double v3_dot(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline double v3_norm(const double *a) {
  return sqrt(v3_dot(a, a));
}
static inline void v3_sub(const double *a, const double *b, double *out) {
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}
static inline void v3_add(const double *a, const double *b, double *out) {
  out[0] = a[0] + b[0];
  out[1] = a[1] + b[1];
  out[2] = a[2] + b[2];
}
static inline void v3_scale(const double *a, double s, double *out) {
  out[0] = s * a[0];
  out[1] = s * a[1];
  out[2] = s * a[2];
}
/* out += s a */
static inline void v3_axpy(double s, const double *a, double *out) {
  out[0] += s * a[0];
  out[1] += s * a[1];
  out[2] += s * a[2];
}
static inline void v3_cross(const double *a, const double *b, double *out) {
  double x = a[1] * b[2] - a[2] * b[1];
  double y = a[2] * b[0] - a[0] * b[2];
  double z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}
/* Projector H = I − b bᵀ/‖b‖² applied to v. */
static inline void v3_perp(const double *b, double inv_l2, const double *v, double *out) {
  double s = v3_dot(b, v) * inv_l2;
  out[0] = v[0] - s * b[0];
  out[1] = v[1] - s * b[1];
  out[2] = v[2] - s * b[2];
}
/* (mb I + mA H)⁻¹ v = H v/(mb + mA) + (I − H) v/mb  (docs/physics.md, H a projector). */
static inline void v3_bar_mass_solve(const double *b, double inv_l2, double mb, double mA,
                                     const double *v, double *out) {
  double s = v3_dot(b, v) * inv_l2;
  double a = 1.0 / (mb + mA), c = 1.0 / mb;
  for (int k = 0; k < 3; k++) {
    double par = s * b[k];
    out[k] = a * (v[k] - par) + c * par;
  }
}
/* (mb I + mA H) v */
static inline void v3_bar_mass_mul(const double *b, double inv_l2, double mb, double mA,
                                   const double *v, double *out) {
  double s = v3_dot(b, v) * inv_l2;
  for (int k = 0; k < 3; k++)
    out[k] = mb * v[k] + mA * (v[k] - s * b[k]);
}

#endif
