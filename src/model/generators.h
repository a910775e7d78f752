/* Generators of standard tensegrity models (docs/generators.md), and the YAML writer's
 * internal entry points that the generators' command line needs.
 *
 * Each generator fills a tsg_model through the public builder API from a parameter
 * struct (defaults from tsgi_default_*()) and returns it not yet finalised, so that the
 * caller may add loads, constraints or velocities; tsg_model_finalize() then succeeds
 * for every valid parameter set (tests/model/test_generators.c). Prestress is given
 * as string force densities γ (rest lengths l0 = l (1 − γ/k) follow at finalisation);
 * the default force densities are a self-stress of the generated geometry: every node is
 * in equilibrium with the strings in tension and the bars in compression. All
 * generators run in time linear in the number of members.
 *
 * Parameters that default to a derived value are NAN in the default struct.
 */
#ifndef TSG_GENERATORS_H
#define TSG_GENERATORS_H

#include <stddef.h>
#include <stdio.h>

#include "tsgflow.h"

/// Options every kind has: members, environment, simulation block.
typedef struct {
  double bar_mass;         ///< kg per bar (0.5)
  double bar_diameter;     ///< m (0.04)
  double stiffness;        ///< string stiffness k, N/m (2000)
  double damping;          ///< string damping µ, N·s/m (0.1)
  double lift;             ///< m, z of the lowest nodes (0)
  double gravity;          ///< m/s², gravity is [0, 0, −gravity] (0)
  int ground;              ///< nonzero: ground at z = 0, kg 3000 N/m, cg 3 N·s/m, clamped
  int water;               ///< nonzero: water (ρ 1000 kg/m³, µ 1e-3 Pa·s, ct = cp = ca = 1)
  double flow_velocity[3]; ///< m/s, uniform water velocity (0)
  int buoyancy;            ///< nonzero: buoyancy on the bars (beyond the paper)
  tsg_sim_options sim;     ///< simulation block (tsg_default_sim_options())
} tsgi_gen_common;

/// p-bar twisted prism.
typedef struct {
  tsgi_gen_common c;
  int bars;              ///< p >= 3 (3)
  double radius_bottom;  ///< m (0.25)
  double radius_top;     ///< m (0.25)
  double height;         ///< m (0.5)
  double twist_deg;      ///< degrees, top node i's angle minus bottom node i's (NAN: 90 + 180/p)
  double lambda;         ///< N/m, bar force density of the default prestress (15)
  double gamma_bottom;   ///< N/m (NAN: λ r_top / (2 r_bottom sin(π/p)))
  double gamma_top;      ///< N/m (NAN: λ r_bottom / (2 r_top sin(π/p)))
  double gamma_vertical; ///< N/m (NAN: λ)
  int fix_bottom;        ///< fix nodes 1..p
} tsgi_prism_params;

/// Tower of stacked p-bar prisms.
typedef struct {
  tsgi_gen_common c;
  int stages;    ///< N >= 1 (3)
  int bars;      ///< p >= 3 bars per stage (3)
  int klass;     ///< 1: separate prisms joined by strings; 2: stages share nodes (1)
  double radius; ///< m (0.25)
  double height; ///< m per stage (0.5)
  double lambda; ///< N/m, bar force density (15)
  int fix_bottom;
} tsgi_tower_params;

/// 6-bar expanded octahedron ("icosahedron" tensegrity).
typedef struct {
  tsgi_gen_common c;
  double bar_length; ///< m (NAN: 1, or from radius)
  double radius;     ///< m, node distance from the centre = √5 L / 4 (NAN: from bar_length)
  double gamma;      ///< N/m, force density of the 24 strings (10); bars carry 1.5 γ
} tsgi_icosahedron_params;

/// Skelton's self-similar T-bar and D-bar of complexity q.
typedef struct {
  tsgi_gen_common c;
  int q;            ///< complexity, 1..10 (2): 4^q bars
  double length;    ///< m, end-to-end length (1)
  double angle_deg; ///< degrees, angle between a unit's strings (T) or bars (D) and its axis (15)
  double gamma;     ///< N/m, force density of every string (10)
} tsgi_selfsim_params;

/// Planar net of prisms side by side joined by strings.
typedef struct {
  tsgi_gen_common c;
  int nx, ny;        ///< prisms along x and y (3, 3)
  double spacing;    ///< m, distance between neighbouring prism axes (1)
  int bars;          ///< p >= 3 bars per prism (3)
  double radius;     ///< m (0.25)
  double height;     ///< m (0.5)
  double lambda;     ///< N/m (15)
  double gamma_link; ///< N/m, force density of the strings joining prisms (0)
  int fix_bottom;    ///< fix the bottom nodes of every prism
} tsgi_grid_params;

tsgi_gen_common tsgi_default_gen_common(void);
tsgi_prism_params tsgi_default_prism(void);
tsgi_tower_params tsgi_default_tower(void);
tsgi_icosahedron_params tsgi_default_icosahedron(void);
tsgi_selfsim_params tsgi_default_selfsim(void);
tsgi_grid_params tsgi_default_grid(void);

/// Self-equilibrium force densities of the p-bar prism at the equilibrium twist
/// 90° + 180°/p with bar force density λ (docs/generators.md).
void tsgi_prism_equilibrium(int p, double r_bottom, double r_top, double lambda,
                            double *gamma_bottom, double *gamma_top, double *gamma_vertical);

/// Generators: on success *out is a model (not finalised) owned by the caller; on failure
/// *out is NULL, TSG_ERR_ARG (bad parameter) or TSG_ERR_NOMEM is returned and @p err
/// (may be NULL) receives one line.
tsg_status tsgi_gen_prism(const tsgi_prism_params *p, tsg_model **out, char *err, size_t err_size);
tsg_status tsgi_gen_tower(const tsgi_tower_params *p, tsg_model **out, char *err, size_t err_size);
tsg_status tsgi_gen_icosahedron(const tsgi_icosahedron_params *p, tsg_model **out, char *err,
                                size_t err_size);
tsg_status tsgi_gen_tbar(const tsgi_selfsim_params *p, tsg_model **out, char *err, size_t err_size);
tsg_status tsgi_gen_dbar(const tsgi_selfsim_params *p, tsg_model **out, char *err, size_t err_size);
tsg_status tsgi_gen_grid(const tsgi_grid_params *p, tsg_model **out, char *err, size_t err_size);

/* ---- the YAML writer (src/io/save_yaml.c) ---------------------------------------- */

/// What a written file carries besides the model: both may be NULL.
typedef struct {
  const char *name;    ///< written as `name: "..."`
  const char *comment; ///< written as `# ...` lines at the top
} tsgi_yaml_meta;

/// Write @p m (finalised or not) as tsgflow/1 YAML to an open stream.
tsg_status tsgi_model_write_yaml(const tsg_model *m, const tsgi_yaml_meta *meta, FILE *f);
/// tsg_model_save() with a name and a comment, written atomically (temp file + rename).
tsg_status tsgi_model_save_yaml(const tsg_model *m, const tsgi_yaml_meta *meta, const char *path,
                                char *err, size_t err_size);

#endif
