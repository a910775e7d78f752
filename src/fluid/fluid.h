/* Fluid forces on a bar, paper §3 (eq. 26-36), split into the acceleration-independent
 * parts fR, τR (eq. 33-35); the added mass mA H goes into the mass matrix (eq. 37-38). */
#ifndef TSG_FLUID_H
#define TSG_FLUID_H

#include "tsgflow.h"

/// Fluid velocity u(x, t) (m/s) and its local acceleration ∂u/∂t (m/s², may be NULL).
/// @p g is the gravity vector (used by the wave dispersion relation).
void tsgi_fluid_velocity(const tsg_fluid_def *f, const double g[3], const double x[3], double t,
                         double u[3], double dudt[3]);

/// Per-bar inputs of the fluid model.
typedef struct {
  const double *b, *bd; ///< bar vector and its rate
  const double *r, *rd; ///< centre and its velocity
  const double *omega;  ///< b × ḃ / l²
  double inv_l2;        ///< 1/‖b‖²
  double L;             ///< nominal length (m)
  double d;             ///< diameter (m)
  double mA;            ///< added mass (kg)
} tsgi_fluid_bar_in;

/// fR (N) and τR (N·m) of one bar at time t (eq. 33-35), buoyancy and wave inertia
/// included when switched on.
void tsgi_fluid_bar(const tsg_fluid_def *f, const double g[3], double t,
                    const tsgi_fluid_bar_in *in, double fR[3], double tauR[3]);

#endif
