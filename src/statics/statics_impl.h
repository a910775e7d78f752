/* Shared internals of the statics (src/statics/): members, the equilibrium matrix in
 * reduced coordinates, rigid-body modes, dense linear algebra helpers.
 *
 * Members are the strings (in the model's order) followed by the bars. Member j joins
 * bar-end nodes a and b (a string's two ends; a bar's base and its other end). Its
 * column of the equilibrium matrix is the nodal force of a unit tension (tension
 * coefficient t = q l): −u at b and +u at a, u = (x_b − x_a)/l, reduced by P⊥ᵀ (so
 * joints sum the forces of the bar ends they join and fixed coordinates take reactions).
 */
#ifndef TSG_STATICS_IMPL_H
#define TSG_STATICS_IMPL_H

#include <stddef.h>

#include "model/model_impl.h"
#include "tsgflow_statics.h"

/// Number of members (strings + bars).
int tsgs_members(const tsg_model *m);
/// Bar-end nodes a, b of member j.
void tsgs_member_ends(const tsg_model *m, int j, int *a, int *b);
/// True if member j is a string.
int tsgs_is_string(const tsg_model *m, int j);

/// Bar-end coordinates n (6 nb) from model-node positions xyz (3 per node; NULL: model's).
void tsgs_full_from_nodes(const tsg_model *m, const double *xyz, double *n);
/// Model-node positions (3 per node) from bar-end coordinates (the first end of each node).
void tsgs_nodes_from_full(const tsg_model *m, const double *n, double *xyz);

/// Reduced coordinates q = P⊥ᵀ n (nr) of full ones (positions or velocities alike).
void tsgs_reduce(const tsg_model *m, const double *n, double *q);
/// Full coordinates n = P†d + P⊥ q (with @p velocity: P⊥ q).
void tsgs_expand(const tsg_model *m, const double *q, double *n, int velocity);

/// Equilibrium matrix at n: column-major nr × members of unit-direction columns; len
/// (members) receives the member lengths. Returns 0, or −1 if a member has zero length.
int tsgs_eq_matrix(const tsg_model *m, const double *n, double *A, double *len);

/// Rigid-body motions the supports allow, in reduced coordinates: R (nr × 6, column-major,
/// orthonormal columns); returns their number (0..6), or −1 when out of memory.
int tsgs_rigid_modes(const tsg_model *m, const double *n, double *R);

/// Singular values of the column-major rows × cols matrix A (destroyed) by LAPACK dgesvd,
/// with U and VT as its jobu/jobvt ask ('N', 'S', 'A'). Returns 0 or the LAPACK info.
int tsgs_svd(int rows, int cols, double *A, double *sv, char jobu, double *U, char jobvt,
             double *VT);

/// Numerical rank: singular values above tol × the largest.
int tsgs_rank(const double *sv, int n, double tol);

/// Feasible self-stress by linear programming (GLPK): maximise t subject to
/// sign_j (Q c)_j ≥ t, Σ sign_j (Q c)_j = members, over the basis Q (members × s,
/// column-major). Writes q = Q c (members) and returns t, or NAN if the LP failed.
double tsgs_feasible_lp(const tsg_model *m, const double *Q, int s, double *q);

/// Nodal forces (6) of the fluid on bar i at rest, its ends at n6 (6), at t = 0.
void tsgs_fluid_nodal(const tsg_model *m, int i, const double *n6, double *f6);

/// Free external forces at rest at n (6 nb): gravity, loads, ground springs, fluid forces
/// of bars at rest in the model's flow (t = 0), without strings. @p fluid 0 skips the fluid.
void tsgs_external_forces(const tsg_model *m, const double *n, int fluid, double *f);

/// All forces at rest at n (6 nb): external forces plus strings with rest lengths l0.
void tsgs_rest_forces(const tsg_model *m, const double *l0, const double *n, int fluid, double *f);

/// The Newton solver of the equilibrium (src/statics/newton.c): unknowns x = [q; λ]
/// (reduced coordinates, bar-length multipliers), rest lengths l0.
typedef struct tsgs_newton tsgs_newton;
tsg_status tsgs_newton_create(const tsg_model *m, const double *l0, tsgs_newton **out);
void tsgs_newton_destroy(tsgs_newton **w);
/// Residual R(x) (nr + nb): generalised forces P⊥ᵀ(f + Gᵀλ) and bar-length errors
/// (‖b‖² − L²)/(2L); fills the full coordinates n (6 nb) if not NULL.
void tsgs_newton_residual(tsgs_newton *w, const double *x, double *R, double *n);
/// Solve (J(x) − shift I_q) dx = −R (sparse KLU; a dense minimum-norm least-squares solve
/// when singular; the shift, N/m, acts on the force rows only). *singular is set when the
/// matrix was singular. Returns TSG_ERR_NOMEM/TOO_LARGE.
tsg_status tsgs_newton_step(tsgs_newton *w, const double *x, const double *R, double shift,
                            double *dx, int *singular);

/// Member tensions t (members; bars: tension, so −compression) balancing the external
/// forces at n in least squares, closest to t0 (NULL: 0) with bar weight 1e-3; returns
/// the largest residual force (N), or −1 on failure (out of memory, too large).
double tsgs_balance(const tsg_model *m, const double *n, const double *t0, double *t);

/// Largest generalised force (N) at rest at n with the bar forces that balance it best
/// (least squares): the static residual of a state.
double tsgs_static_residual(const tsg_model *m, const double *n);

#endif
