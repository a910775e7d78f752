/* The equations of motion of paper §4 (eq. 37-38 per bar, eq. 51-64 for the structure):
 * given time, bar-end coordinates and velocities, the accelerations and constraint
 * forces. */
#ifndef TSG_DYNAMICS_H
#define TSG_DYNAMICS_H

#include "forces/forces.h"
#include "model/model_impl.h"

typedef struct tsgi_dyn tsgi_dyn;

/// Workspace for one model; @p solver TSG_SOLVER_AUTO picks the closed form without
/// constraints and the sparse Schur solve with them. Sized once: tsgi_dyn_eval()
/// allocates nothing, on every path (closed form, sparse, LU, Π).
tsg_status tsgi_dyn_create(const tsg_model *m, tsg_solver solver, tsgi_dyn **out);
void tsgi_dyn_destroy(tsgi_dyn **d);

/// The solver actually used (never TSG_SOLVER_AUTO; TSG_SOLVER_AUTO itself means the
/// closed form of an unconstrained model).
tsg_solver tsgi_dyn_solver(const tsgi_dyn *d);

/// Accelerations at (t, n, nd): ndd (6 nb, may be NULL) and the reduced accelerations
/// qdd = P⊥ᵀ ndd (nr, may be NULL); neither may overlap n or nd (the lean pass writes ndd
/// bar by bar while it reads them). Returns TSG_ERR_SINGULAR if the constrained system
/// cannot be solved.
tsg_status tsgi_dyn_eval(tsgi_dyn *d, double t, const double *n, const double *nd, double *ndd,
                         double *qdd);

/// Use @p l0 (ns rest lengths, owned by the caller; NULL: the model's) from now on.
void tsgi_dyn_set_rest_lengths(tsgi_dyn *d, const double *l0);

/// Constraint forces tc (np) and powers of the last evaluation.
const double *tsgi_dyn_tc(const tsgi_dyn *d);
tsgi_power tsgi_dyn_power(const tsgi_dyn *d);

/// For tests: where the lean pass applies (dynamics/lean.h), mode 0 evaluates with the
/// stages instead, 1 with the lean pass one bar at a time, 2 in pairs (the default).
/// Returns 0, changing nothing, where it does not apply.
int tsgi_dyn_set_lean(tsgi_dyn *d, int mode);

/// Entries of the sparse path's factor L (strictly lower; 0 on the other paths): its fill.
long tsgi_dyn_factor_nnz(const tsgi_dyn *d);

/// Reciprocal condition estimate of the last dense solve (LU: of the equilibrated A;
/// Π: of Π), or 0 if none.
double tsgi_dyn_rcond(const tsgi_dyn *d);

/// Full coordinates from reduced ones: n = P†d + P⊥ q (eq. 59); with @p velocity the
/// fixed part is zero.
void tsgi_expand(const tsg_model *m, const double *q, double *n, int velocity);
/// Reduced coordinates from full ones: q = P⊥ᵀ (n − P†d) (eq. 90), for positions and
/// velocities alike (P⊥ᵀ P†d = 0: the fixed part lives on the fixed coordinates).
void tsgi_reduce(const tsg_model *m, const double *n, double *q);

#endif
