/// @file tsgflow_statics.h
/// @brief Statics and design of tensegrity models: self-stress (prestress) analysis, static
/// equilibrium, form finding by the force density method, and modal analysis about an
/// equilibrium (docs/statics.md).
///
/// Conventions as in tsgflow.h: every call returns a ::tsg_status, never prints, never exits;
/// on failure @p err (may be NULL) receives one line saying why. Node numbers are 1-based in
/// the files, arrays of node positions hold 3 doubles per model node (m). Member arrays
/// ("force densities") list the strings first, in the model's order, then the bars. A force
/// density q (N/m) gives the member force q·l: q > 0 is tension, q < 0 compression.
#ifndef TSGFLOW_STATICS_H
#define TSGFLOW_STATICS_H

#include "tsgflow.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------ */
/* Prestress: equilibrium matrix, self-stress states, mechanisms, feasibility            */
/* ------------------------------------------------------------------------------------ */

/// Options of tsg_prestress().
typedef struct {
  double rank_tol;     ///< singular values below rank_tol × the largest count as zero (1e-9)
  double target_force; ///< N, > 0: scale the force densities so that the largest member force
                       ///< |q l| equals it; 0 (default): fit the model's own string force
                       ///< densities when they are a prestress, else the largest |q| is 1 N/m
} tsg_prestress_options;

/// Result of tsg_prestress(); free with tsg_prestress_result_free().
typedef struct {
  int members;             ///< b = strings + bars
  int dof;                 ///< free coordinates (3 per joint, minus fixed coordinates)
  int rank;                ///< r = rank of the equilibrium matrix
  int rigid_body_modes;    ///< rigid-body motions the supports allow (6 for a free body)
  int self_stress_states;  ///< s = b − r
  int mechanisms;          ///< m = dof − r − rigid_body_modes (infinitesimal mechanisms)
  int maxwell_ok;          ///< nonzero if b − (dof − rigid) = s − m (Maxwell/Calladine) holds
  int feasible;            ///< nonzero if some self-stress has every string in tension and
                           ///< every bar in compression
  double margin;           ///< min over members of sign·q / max |q| of the best self-stress
  double *force_densities; ///< members: the feasible (else the best) self-stress, N/m
  double *basis;           ///< members × s, column-major: orthonormal basis (force densities)
  double *singular_values; ///< min(dof, members) singular values of the scaled matrix
  int n_singular;          ///< their number
} tsg_prestress_result;

/// Default options.
TSG_API tsg_prestress_options tsg_default_prestress_options(void);
/// Self-stress analysis of a finalised model at node positions @p xyz (NULL: the model's).
/// Pins and shared nodes make joints; fixed coordinates take reactions. TSG_ERR_TOO_LARGE
/// for models whose dense SVD would not fit (dof × members > 4e7).
TSG_API tsg_status tsg_prestress(const tsg_model *model, const double *xyz,
                                 const tsg_prestress_options *options, tsg_prestress_result *out,
                                 char *err, size_t err_size);
/// Free the arrays of a result (the struct itself is the caller's) and zero it.
TSG_API void tsg_prestress_result_free(tsg_prestress_result *r);

/* ------------------------------------------------------------------------------------ */
/* Static equilibrium                                                                    */
/* ------------------------------------------------------------------------------------ */

/// Options of tsg_equilibrium().
typedef struct {
  int max_iterations;      ///< Newton iterations (100)
  double tolerance;        ///< converged when the residual force is below tolerance × the
                           ///< force scale of the model (1e-10)
  int update_rest_lengths; ///< nonzero: keep the geometry and find the rest lengths that make
                           ///< it an equilibrium (closest to the model's own prestress)
} tsg_equilibrium_options;

/// Result of tsg_equilibrium(); free with tsg_equilibrium_result_free().
typedef struct {
  int nodes, strings, bars; ///< sizes of the arrays below
  double *xyz;              ///< 3 × nodes: equilibrium positions, m
  double *rest_lengths;     ///< strings: rest lengths, m (changed only by update_rest_lengths)
  double *tensions;         ///< strings: tension, N (0 when slack)
  double *bar_forces;       ///< bars: axial force, N, compression > 0
  double residual;          ///< N: largest unbalanced generalised force at the end
  double force_scale;       ///< N: the scale the tolerance is relative to
  double max_move;          ///< m: largest node displacement from the given state
  int iterations;           ///< Newton iterations taken
  int slack;                ///< slack strings at the end
} tsg_equilibrium_result;

/// Default options.
TSG_API tsg_equilibrium_options tsg_default_equilibrium_options(void);
/// Static equilibrium of the model as given (gravity, loads, buoyancy, the drag of a steady
/// current on bars at rest, the ground, constraints) by a damped Newton method on the
/// reduced coordinates with bar-length multipliers (docs/statics.md). On failure returns
/// TSG_ERR_SOLVER with "no equilibrium found: residual R after N iterations: why" in @p err
/// (the best state found is still in @p out), TSG_ERR_INPUT for a model that has no static
/// problem (a wave field).
TSG_API tsg_status tsg_equilibrium(const tsg_model *model, const tsg_equilibrium_options *options,
                                   tsg_equilibrium_result *out, char *err, size_t err_size);
/// Free the arrays of a result and zero it.
TSG_API void tsg_equilibrium_result_free(tsg_equilibrium_result *r);

/// Write @p model to @p path (tsgflow/1 YAML) with node positions @p xyz (NULL: the model's)
/// and string rest lengths @p rest_lengths (NULL: as the model gives them; else every string
/// is written with its rest length), fixed positions moved with their nodes. Atomic
/// (temporary file and rename); the caller makes sure @p path is not its input.
TSG_API tsg_status tsg_model_save_state(const tsg_model *model, const double *xyz,
                                        const double *rest_lengths, const char *path, char *err,
                                        size_t err_size);
/// As tsg_model_save_state(), but strings are written as force densities @p q (N/m, one per
/// string), so that rest lengths follow from the new geometry (form finding).
TSG_API tsg_status tsg_model_save_form(const tsg_model *model, const double *xyz, const double *q,
                                       const char *path, char *err, size_t err_size);

/* ------------------------------------------------------------------------------------ */
/* Form finding                                                                          */
/* ------------------------------------------------------------------------------------ */

/// Options of tsg_formfind().
typedef struct {
  const double *force_densities; ///< members (strings then bars), N/m; NULL: the strings' own
                                 ///< force densities at the given geometry and one common bar
                                 ///< force density found as the super-stability threshold
  double bar_force_density;      ///< N/m, < 0: used for every bar when force_densities is NULL
                                 ///< (0 default: found)
  double zero_tol;               ///< eigenvalues below zero_tol × the largest count as zero (1e-9)
} tsg_formfind_options;

/// Result of tsg_formfind(); free with tsg_formfind_result_free().
typedef struct {
  int nodes, members;
  double *xyz;             ///< 3 × nodes: the geometry found, m
  double *force_densities; ///< members: the force densities used, N/m
  int nullity;             ///< zero eigenvalues of the force-density matrix (no supports)
  double residual;         ///< N: largest nodal force imbalance of the result
} tsg_formfind_result;

/// Default options.
TSG_API tsg_formfind_options tsg_default_formfind_options(void);
/// Force density method: the geometry in equilibrium with the given force densities,
/// closest (least squares) to the model's geometry among all such geometries; supported
/// coordinates keep their values. TSG_ERR_SOLVER with a message when the force densities
/// admit no non-degenerate three-dimensional equilibrium (a force-density matrix of too
/// small a nullity), TSG_ERR_ARG for bad force densities.
TSG_API tsg_status tsg_formfind(const tsg_model *model, const tsg_formfind_options *options,
                                tsg_formfind_result *out, char *err, size_t err_size);
/// Free the arrays of a result and zero it.
TSG_API void tsg_formfind_result_free(tsg_formfind_result *r);

/* ------------------------------------------------------------------------------------ */
/* Modes                                                                                 */
/* ------------------------------------------------------------------------------------ */

/// Options of tsg_modes().
typedef struct {
  int at_given_state; ///< nonzero: linearise about the model's nodes as given (no equilibrium)
  int vacuum;         ///< nonzero: ignore the model's fluid
  double zero_tol;    ///< |ω²| below zero_tol × the largest |ω²| is a zero mode (1e-8)
} tsg_modes_options;

/// One mode.
typedef struct {
  double frequency_hz;        ///< undamped natural frequency |λ|/2π (0 for zero modes)
  double damped_frequency_hz; ///< Im λ / 2π
  double damping_ratio;       ///< −Re λ / |λ|
  double effective_mass[3];   ///< kg, along x, y, z (modal participation)
  double *shape;              ///< 3 × nodes, largest node displacement 1 (points into the
                              ///< result's storage)
} tsg_mode;

/// Result of tsg_modes(); free with tsg_modes_result_free().
typedef struct {
  int nodes;
  int count; ///< modes with f > 0, sorted by frequency
  tsg_mode *modes;
  int zero_count; ///< rigid-body and mechanism modes (f ≈ 0)
  tsg_mode *zero_modes;
  int unstable_count; ///< modes with ω² < 0 (the state is not a stable equilibrium)
  tsg_mode *unstable; ///< their frequency_hz is the growth rate √(−ω²)/2π
  double *xyz;        ///< 3 × nodes: the state linearised about
  double residual;    ///< N: static residual of that state
  int in_fluid;       ///< nonzero if the fluid was included
} tsg_modes_result;

/// Default options.
TSG_API tsg_modes_options tsg_default_modes_options(void);
/// Linearisation about the static equilibrium (found first by tsg_equilibrium(), unless
/// at_given_state) and modal analysis: the constrained tangent space of the bar lengths and
/// supports, the mass including the added mass of the fluid, the linear part of string
/// damping, joint friction and drag about a current (docs/statics.md).
TSG_API tsg_status tsg_modes(const tsg_model *model, const tsg_modes_options *options,
                             tsg_modes_result *out, char *err, size_t err_size);
/// Free the arrays of a result and zero it.
TSG_API void tsg_modes_result_free(tsg_modes_result *r);

#ifdef __cplusplus
}
#endif
#endif /* TSGFLOW_STATICS_H */
