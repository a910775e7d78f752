/// @file tsgflow_generators.h
/// @brief Generators of standard tensegrity models (docs/generators.md), part of
/// libtsgflow; included by tsgflow.h.
///
/// Each generator builds a tsg_model through the public builder API from a definition
/// struct filled by its tsg_default_*() function, and returns it *not yet finalised*, so
/// that the caller may still add loads, constraints or initial velocities;
/// tsg_model_finalize() then succeeds for every definition the generator accepted. It is
/// a buildable model (tsg_model_finalize() is the caller's next call).
///
/// Prestress is given as string force densities γ (N/m): rest lengths l0 = l (1 − γ/k)
/// follow at finalisation, and a γ not below the stiffness k is refused. The default
/// force densities are a self-stress of the generated geometry: every node is in
/// equilibrium with the strings in tension and the bars in compression. Every generator
/// runs in time linear in the number of members.
///
/// Definition structs start with a `size` field that tsg_default_*() sets to the size of
/// the struct the caller was compiled with; the library reads only that many bytes and
/// takes its own defaults for fields added by a later release. Always start from
/// tsg_default_*(): a struct whose `size` is not set is refused (TSG_ERR_ARG). Fields
/// whose default is derived from others are NAN in the default struct.
#ifndef TSGFLOW_GENERATORS_H
#define TSGFLOW_GENERATORS_H

#include "tsgflow.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Members, environment and simulation block, the same for every kind.
typedef struct {
  double bar_mass;         ///< kg per bar (0.5)
  double bar_diameter;     ///< m (0.04)
  double stiffness;        ///< string stiffness k, N/m (2000)
  double damping;          ///< string damping µ, N·s/m (0.1)
  double lift;             ///< m, z of the lowest nodes (0)
  double gravity;          ///< m/s², gravity is [0, 0, −gravity] (0)
  int ground;              ///< nonzero: ground at z = 0, kg 3000 N/m, cg 3 N·s/m, clamped
  int water;               ///< nonzero: water (ρ 1000 kg/m³, µ 1e-3 Pa·s, ct = cp = ca = 1)
  double flow_velocity[3]; ///< m/s, uniform water velocity (0; needs water)
  int buoyancy;            ///< nonzero: buoyancy on the bars (beyond the paper; needs water)
  tsg_sim_options sim;     ///< the model's simulation block (tsg_default_sim_options())
} tsg_generator_common;

/// p-bar twisted prism: bottom nodes 1..p at angles 2π(i−1)/p, top nodes p+1..2p at the
/// same angles plus the twist; bars bottom i to top i; p bottom, p top and p vertical
/// strings (bottom i to top i−1).
typedef struct {
  size_t size;                 ///< sizeof(tsg_prism_def), set by tsg_default_prism()
  tsg_generator_common common; ///< members, environment, simulation
  int bars;                    ///< p >= 3 (3)
  double radius_bottom;        ///< m (0.25)
  double radius_top;           ///< m (0.25)
  double height;               ///< m (0.5)
  double twist_deg;            ///< degrees, top i's angle minus bottom i's (NAN: 90 + 180/p)
  double lambda;               ///< N/m, bar force density of the default prestress (15)
  double gamma_bottom;         ///< N/m (NAN: λ r_top / (2 r_bottom sin(π/p)))
  double gamma_top;            ///< N/m (NAN: λ r_bottom / (2 r_top sin(π/p)))
  double gamma_vertical;       ///< N/m (NAN: λ)
  int fix_bottom;              ///< nonzero: fix nodes 1..p
} tsg_prism_def;

/// Tower of N stacked p-bar prisms, class 1 (separate prisms joined by a zigzag ring of
/// strings) or class 2 (stages share their rings' nodes).
typedef struct {
  size_t size;                 ///< sizeof(tsg_tower_def), set by tsg_default_tower()
  tsg_generator_common common; ///< members, environment, simulation
  int stages;                  ///< N >= 1 (3)
  int bars;                    ///< p >= 3 bars per stage (3)
  int klass;                   ///< 1 or 2 (1)
  double radius;               ///< m (0.25)
  double height;               ///< m per stage (0.5)
  double lambda;               ///< N/m, bar force density (15)
  int fix_bottom;              ///< nonzero: fix the p bottom nodes
} tsg_tower_def;

/// 6-bar expanded octahedron ("icosahedron" tensegrity): three orthogonal pairs of
/// parallel bars L/2 apart, 24 strings.
typedef struct {
  size_t size;                 ///< sizeof(tsg_icosahedron_def), set by tsg_default_icosahedron()
  tsg_generator_common common; ///< members, environment, simulation
  double bar_length;           ///< m (NAN: 1, or from radius)
  double radius;               ///< m, node distance from the centre = √5 L / 4 (NAN: from L)
  double gamma;                ///< N/m, force density of the 24 strings (10); bars carry 1.5 γ
} tsg_icosahedron_def;

/// Skelton's self-similar T-bar and D-bar of complexity q (4^q bars).
typedef struct {
  size_t size;                 ///< sizeof(tsg_selfsim_def), set by tsg_default_selfsim()
  tsg_generator_common common; ///< members, environment, simulation
  int q;                       ///< complexity, 1..10 (2)
  double length;               ///< m, end-to-end length along x (1)
  double angle_deg; ///< degrees, angle of a unit's strings (T) or bars (D) to its axis (15)
  double gamma;     ///< N/m, force density of every string (10)
} tsg_selfsim_def;

/// Planar nx × ny net of p-bar prisms side by side, neighbours joined by two strings.
typedef struct {
  size_t size;                 ///< sizeof(tsg_grid_def), set by tsg_default_grid()
  tsg_generator_common common; ///< members, environment, simulation
  int nx, ny;                  ///< prisms along x and y (3, 3)
  double spacing;              ///< m, distance between neighbouring prism axes (1)
  int bars;                    ///< p >= 3 bars per prism (3)
  double radius;               ///< m (0.25)
  double height;               ///< m (0.5)
  double lambda;               ///< N/m (15)
  double gamma_link;           ///< N/m, force density of the strings joining prisms (0)
  int fix_bottom;              ///< nonzero: fix the bottom nodes of every prism
} tsg_grid_def;

/// Default members, environment (none) and simulation block of every kind.
/// @return the defaults (bar 0.5 kg of 0.04 m, k 2000 N/m, µ 0.1 N·s/m, no fluid).
TSG_API tsg_generator_common tsg_default_generator_common(void);
/// @return the paper's 3-bar prism: r 0.25 m, h 0.5 m, twist 150°, λ 15 N/m.
TSG_API tsg_prism_def tsg_default_prism(void);
/// @return a class-1 tower of 3 stages of 3-bar prisms, r 0.25 m, h 0.5 m, λ 15 N/m.
TSG_API tsg_tower_def tsg_default_tower(void);
/// @return the expanded octahedron of bar length 1 m, γ 10 N/m.
TSG_API tsg_icosahedron_def tsg_default_icosahedron(void);
/// @return a T-bar / D-bar of complexity 2, length 1 m, angle 15°, γ 10 N/m.
TSG_API tsg_selfsim_def tsg_default_selfsim(void);
/// @return a 3 × 3 grid of the default prism, 1 m apart, links at γ 0.
TSG_API tsg_grid_def tsg_default_grid(void);

/// Self-equilibrium force densities (N/m) of the p-bar prism at its equilibrium twist
/// 90° + 180°/p with bar force density @p lambda: γ_bottom = λ r_top / (2 r_bottom
/// sin(π/p)), γ_top = λ r_bottom / (2 r_top sin(π/p)), γ_vertical = λ. Output pointers
/// may be NULL.
/// @return TSG_OK; TSG_ERR_ARG if p < 3 or a radius is not > 0.
TSG_API tsg_status tsg_prism_equilibrium(int p, double r_bottom, double r_top, double lambda,
                                         double *gamma_bottom, double *gamma_top,
                                         double *gamma_vertical);

/// Generate a model. On success *out is a new, not yet finalised model owned by the
/// caller (destroy it with tsg_model_destroy()); on failure *out is NULL and @p err
/// (may be NULL) receives one line naming the bad field.
/// @return TSG_OK; TSG_ERR_ARG for a NULL pointer, an unset `size` or a bad parameter;
/// TSG_ERR_TOO_LARGE for more than 5e7 members or a model whose file would exceed the
/// loader's 64 MiB (every generator; stopped as soon as that is certain); TSG_ERR_NOMEM.
TSG_API tsg_status tsg_generate_prism(const tsg_prism_def *def, tsg_model **out, char *err,
                                      size_t err_size);
/// Generate a tower; as tsg_generate_prism().
/// @return TSG_OK, TSG_ERR_ARG, TSG_ERR_NOMEM.
TSG_API tsg_status tsg_generate_tower(const tsg_tower_def *def, tsg_model **out, char *err,
                                      size_t err_size);
/// Generate the expanded octahedron; as tsg_generate_prism().
/// @return TSG_OK, TSG_ERR_ARG, TSG_ERR_NOMEM.
TSG_API tsg_status tsg_generate_icosahedron(const tsg_icosahedron_def *def, tsg_model **out,
                                            char *err, size_t err_size);
/// Generate Skelton's T-bar; as tsg_generate_prism().
/// @return TSG_OK, TSG_ERR_ARG, TSG_ERR_NOMEM.
TSG_API tsg_status tsg_generate_tbar(const tsg_selfsim_def *def, tsg_model **out, char *err,
                                     size_t err_size);
/// Generate Skelton's D-bar; as tsg_generate_prism().
/// @return TSG_OK, TSG_ERR_ARG, TSG_ERR_NOMEM.
TSG_API tsg_status tsg_generate_dbar(const tsg_selfsim_def *def, tsg_model **out, char *err,
                                     size_t err_size);
/// Generate a grid of prisms; as tsg_generate_prism().
/// @return TSG_OK, TSG_ERR_ARG, TSG_ERR_NOMEM.
TSG_API tsg_status tsg_generate_grid(const tsg_grid_def *def, tsg_model **out, char *err,
                                     size_t err_size);

#ifdef __cplusplus
}
#endif
#endif /* TSGFLOW_GENERATORS_H */
