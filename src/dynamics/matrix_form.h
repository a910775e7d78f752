/* The equations of motion in the paper's matrix form (§5, eq. 91-99), written
 * independently of the vector form of src/dynamics/dynamics.c to cross-check it. */
#ifndef TSG_MATRIX_FORM_H
#define TSG_MATRIX_FORM_H

#include "model/model_impl.h"

/// Accelerations ndd (6 nb) at time t, bar-end coordinates n and velocities nd (6 nb each,
/// bar i's base at 6i, its other end at 6i+3), from the matrix form N̈ M + N K = W + Ω Pᵀ
/// with the constraint force Ω Pᵀ of whole-node constraints N P = D solved by Lagrange
/// multipliers. Slow (dense, allocates): a check, not a right-hand side for integration.
/// Returns TSG_ERR_ARG for NULL arguments or when a constraint fixes only some axes of a
/// node (that cannot be written as N P = D, paper eq. 100-103), TSG_ERR_STATE for a model
/// that is not finalised, TSG_ERR_SINGULAR when the multiplier system is singular.
tsg_status tsgi_matrix_form_accel(const tsg_model *m, double t, const double *n, const double *nd,
                                  double *ndd);

#endif
