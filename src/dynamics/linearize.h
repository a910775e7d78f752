/* Linearisation of the equations of motion about a state at rest, and modal analysis
 * (docs/statics.md, beyond the paper). */
#ifndef TSG_LINEARIZE_H
#define TSG_LINEARIZE_H

#include "model/model_impl.h"

/// One mode of the linearised first-order system ẏ = J y, y = [δnc; δṅc].
typedef struct {
  double freq_hz; ///< damped natural frequency Im(λ)/2π
  double omega_n; ///< |λ|, rad/s
  double damping; ///< damping ratio −Re(λ)/|λ|
} tsgi_mode;

/// Modes of the model linearised at bar-end coordinates @p n (at rest) by central
/// differences of the reduced accelerations. The zero eigenvalues of the bar-length
/// directions (and rigid-body modes) are dropped. Modes with Im(λ) > 0 only, sorted by
/// frequency. @p modes must hold model->nr entries; *count receives the number found.
tsg_status tsgi_modes(const tsg_model *m, const double *n, tsgi_mode *modes, int *count);

/// Directional derivatives of the reduced accelerations q̈(q, q̇) at rest at bar-end
/// coordinates @p n, along the @p k columns of @p T (nr × k, column-major): Aq = ∂q̈/∂q T
/// and Av = ∂q̈/∂q̇ T (nr × k each), by central differences of the equations of motion
/// (added mass, fluid forces, string damping, joint friction and the ground included as
/// the model has them). Used by tsg_modes() (src/statics/modes.c).
tsg_status tsgi_linearize(const tsg_model *m, const double *n, const double *T, int k, double *Aq,
                          double *Av);

#endif
