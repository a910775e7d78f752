/* Nodal forces of paper §3 (eq. 42-50): one-sided damped strings, constant external
 * forces (gravity, loads), the ground, and joint-friction torques. */
#ifndef TSG_FORCES_H
#define TSG_FORCES_H

#include "model/model_impl.h"

/// Powers (W) of the non-conservative forces, for the energy audit.
typedef struct {
  double damping;           ///< string dampers
  double ground;            ///< ground damping and clamping
  double friction;          ///< joint friction
  double fluid;             ///< fluid forces (filled by the dynamics)
  double fluid_dissipation; ///< of which drag and Taylor friction on the relative motion (<= 0)
} tsgi_power;

/// Nodal forces f (6 nb) at bar-end coordinates n, velocities nd: constant w, strings
/// with damping while taut, ground. @p l0 holds the strings' rest lengths (NULL: the
/// model's; actuated strings pass their own). Adds the powers to *pw (may be NULL).
void tsgi_nodal_forces(const tsg_model *m, const double *l0, const double *n, const double *nd,
                       double *f, tsgi_power *pw);

/// Tension of string s (N, >= 0, damping included while taut); l0 as above.
double tsgi_string_tension(const tsg_model *m, const double *l0, int s, const double *n,
                           const double *nd);

/// Joint-friction torques (eq. 49-50) added to tau (3 nb) from angular velocities omega
/// (3 nb). Adds the power to *pw (may be NULL).
void tsgi_friction_torques(const tsg_model *m, const double *omega, double *tau, tsgi_power *pw);

/// Potential energies: strings, gravity (−Σ w·x over gravity only), ground, loads.
void tsgi_potential_energy(const tsg_model *m, const double *l0, const double *n, double *strings,
                           double *gravity, double *ground, double *loads);

/// Height of the lowest model node above the ground (m); +inf without ground.
double tsgi_ground_clearance(const tsg_model *m, const double *n);

#endif
