/* Fluid forces on a bar, paper §3 (eq. 26-36), split into the acceleration-independent
 * parts fR, τR (eq. 33-35); the added mass mA H goes into the mass matrix (eq. 37-38). */
#ifndef TSG_FLUID_H
#define TSG_FLUID_H

#include "forces/forces.h"
#include "tsgflow.h"

/// Fluid velocity u(x, t) (m/s) and its local acceleration ∂u/∂t (m/s², may be NULL).
/// @p g is the gravity vector (used by the wave dispersion relation).
void tsgi_fluid_velocity(const tsg_fluid_def *f, const double g[3], const double x[3], double t,
                         double u[3], double dudt[3]);

/// A bar's wetted segment below a free surface: the fraction phi of its length, and the
/// mean sc of s and s2 of s² over it (x(s) = r + s b, s in [−½, ½]; 1, 0, 1/12 when the
/// whole bar is wetted, phi = 0 when it is dry).
typedef struct {
  double phi, sc, s2;
  double s_cross; ///< where the bar crosses the surface (when side != 0)
  int side;       ///< +1: wetted from the base n1 to s_cross; −1: from s_cross to n2; 0: no
                  ///< crossing
} tsgi_wet;

/// z of the free surface above (x, y) at time t: surface + the wave elevation η.
double tsgi_fluid_surface_z(const tsg_fluid_def *f, const double g[3], const double x[3], double t);

/// The wetted segment of the bar of centre r and vector b (a single crossing assumed).
void tsgi_fluid_wet(const tsg_fluid_def *f, const double g[3], double t, const double *r,
                    const double *b, tsgi_wet *w);

/// Per-bar inputs of the fluid model.
typedef struct {
  const double *b, *bd; ///< bar vector and its rate
  const double *r, *rd; ///< centre and its velocity
  const double *omega;  ///< b × ḃ / l²
  double inv_l2;        ///< 1/‖b‖²
  double L;             ///< nominal length (m)
  double d;             ///< diameter (m)
  double mA;            ///< added mass (kg)
  const tsgi_wet *wet;  ///< wetted segment (NULL: computed here when there is a surface)
  double *q_axial;      ///< out, may be NULL: Σ s ê·F over the fluid forces F at points s of
                        ///< the bar (N; their share of the axial equation of b, zero for
                        ///< forces at the centre), added to
} tsgi_fluid_bar_in;

/// fR (N) and τR (N·m) of one bar at time t (eq. 33-35), buoyancy and wave inertia
/// included when switched on.
void tsgi_fluid_bar(const tsg_fluid_def *f, const double g[3], double t,
                    const tsgi_fluid_bar_in *in, double fR[3], double tauR[3]);

/// As tsgi_fluid_bar(); adds to *p_diss (may be NULL) the power (W, <= 0) of the drag and
/// Taylor friction on the motion relative to the fluid.
void tsgi_fluid_bar_ex(const tsg_fluid_def *f, const double g[3], double t,
                       const tsgi_fluid_bar_in *in, double fR[3], double tauR[3], double *p_diss);

/// Added-mass kinetic energy of the fluid (J): Σ ½ mA ‖vn‖² + ½ (mA l²/12) ‖ω‖², v relative
/// to the fluid at each bar's centre (issue #10 §6).
double tsgi_fluid_kinetic_energy(const tsg_model *m, double t, const double *n, const double *nd);

/// Drag of strings with a diameter (issue #10 §4) added to the nodal forces f (6 nb), their
/// power to pw->fluid and pw->fluid_dissipation (pw may be NULL).
void tsgi_fluid_strings(const tsg_model *m, double t, const double *n, const double *nd, double *f,
                        tsgi_power *pw);

/// Buoyancy, pressure drag and wave inertia of the spheres of point masses (tsg_mass_def
/// diameter) added to the nodal forces f, their power to pw (may be NULL).
void tsgi_fluid_spheres(const tsg_model *m, double t, const double *n, const double *nd, double *f,
                        tsgi_power *pw);

/// Fluid force F (N) on the sphere at nodal point e at position x, velocity xd; adds the
/// drag's power to *p_diss (may be NULL). Returns 0 (and F = 0) when it has no wetted sphere.
int tsgi_fluid_sphere_force(const tsg_model *m, double t, int e, const double *x, const double *xd,
                            double F[3], double *p_diss);

/// Added mass (kg) of the sphere at bar-end node e at position x: ca ρ V/2 while wetted.
double tsgi_fluid_sphere_added_mass(const tsg_model *m, double t, int e, const double *x);

#endif
