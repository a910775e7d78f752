/* The lean pass: the per-bar stages of one evaluation (geometry, fluid, right-hand sides,
 * closed-form accelerations, added-mass power) in one pass, for the commonest models:
 * uniform bars, no rows of P but those of anchored bars, no joint friction, vacuum or a
 * uniform flow without free surface or strips. Bars go two at a time (core/v2.h), each lane doing
 * the scalar code's operations, so the results are the staged path's to the bit (tests/dynamics/
 * test_lean.c). */
#ifndef TSG_LEAN_H
#define TSG_LEAN_H

#include "fluid/fluid_centre.h"
#include "forces/forces.h"

/// What the pass reads besides the state: per bar 1/(mb + mA), 1/mb, mb/12, mA/12, mb, mA
/// and, in a fluid, the fluid constants (fco NULL in vacuum). Where bars are anchored
/// (bar_mass.h, tsgi_anchored_accel; the model's only rows), anchor gives each bar's fixed
/// end (or −1) and the pass writes each anchored bar's reaction to react (3 per bar);
/// anchor NULL: none.
typedef struct {
  int nb;
  const double *inv_mt, *inv_mb, *mb12, *mA12, *mb, *mA;
  const tsgi_fluid_coef *fco;
  const tsg_fluid_def *fluid;
  const double *gravity;
  const signed char *anchor;
  double *react;
} tsgi_lean;

/// Node accelerations acc (6 nb) from positions n, velocities nd and nodal forces f
/// (6 nb); adds the fluid's power and dissipation to *pw. @p pairs 0 runs the bars one at
/// a time (the check of the pairs).
void tsgi_lean_pass(const tsgi_lean *L, const double *n, const double *nd, const double *f,
                    double *acc, tsgi_power *pw, int pairs);

#endif
