/// @file tsgflow.h
/// @brief Public C API of tsgflow: nonlinear dynamics of tensegrity structures in fluids.
///
/// The library implements the vector-form dynamics of class-1 and class-k tensegrity
/// structures of Chen, Chen, Majji and Skelton, "Tensegrity system dynamics in fluids"
/// (see docs/physics.md). All quantities are SI: metres, kilograms,
/// seconds, newtons. Node numbers in this API are 1-based, as in the paper and in model
/// files.
///
/// Conventions:
/// - calls that can fail return a ::tsg_status, and each says which in its @return list;
///   the getters of names, messages and versions return static strings, tsg_sim_time()
///   a number and the destroy calls nothing; the library never prints and never exits;
/// - thread model: see "Thread model" in the Simulation section;
/// - objects are opaque; whoever creates an object destroys it, and `destroy(&p)` sets
///   `p` to NULL (a NULL handle is accepted and ignored);
/// - creation parameters are plain structs filled by a `tsg_default_*()` function.
#ifndef TSGFLOW_H
#define TSGFLOW_H

#include <stddef.h>

#if defined(_WIN32) && defined(TSG_BUILD_SHARED)
#define TSG_API __declspec(dllexport)
#elif defined(__GNUC__) || defined(__clang__)
#define TSG_API __attribute__((visibility("default")))
#else
#define TSG_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/// Version of this header: MAJOR.MINOR.PATCH. The CMake project version is read from
/// these three lines (CMakeLists.txt), and tsg_version() returns the same string for the
/// library that was built (tests/io/test_version.c checks all three agree).
#define TSG_VERSION_MAJOR 0
#define TSG_VERSION_MINOR 1
#define TSG_VERSION_PATCH 0
#define TSG_VERSION_STR_(x) #x
#define TSG_VERSION_STR(x) TSG_VERSION_STR_(x)
/// Library version as a string "MAJOR.MINOR.PATCH".
#define TSG_VERSION_STRING                                                                         \
  TSG_VERSION_STR(TSG_VERSION_MAJOR)                                                               \
  "." TSG_VERSION_STR(TSG_VERSION_MINOR) "." TSG_VERSION_STR(TSG_VERSION_PATCH)

/// The one status table. X(name, value, message).
#define TSG_STATUS_LIST(X)                                                                         \
  X(TSG_OK, 0, "ok")                                                                               \
  X(TSG_ERR_ARG, 1, "invalid argument")                                                            \
  X(TSG_ERR_INPUT, 2, "invalid model")                                                             \
  X(TSG_ERR_NOMEM, 3, "out of memory")                                                             \
  X(TSG_ERR_IO, 4, "input/output error")                                                           \
  X(TSG_ERR_STATE, 5, "call not allowed in this state")                                            \
  X(TSG_ERR_SINGULAR, 6, "singular constraint system")                                             \
  X(TSG_ERR_SOLVER, 7, "integrator failure")                                                       \
  X(TSG_ERR_DIVERGED, 8, "simulation diverged")                                                    \
  X(TSG_ERR_INTERRUPTED, 9, "interrupted")                                                         \
  X(TSG_ERR_TOO_LARGE, 10, "model too large")                                                      \
  X(TSG_ERR_INTERNAL, 11, "internal error")

/// Status returned by every call.
typedef enum {
#define TSG_X_ENUM(name, value, msg) name = value,
  TSG_STATUS_LIST(TSG_X_ENUM)
#undef TSG_X_ENUM
} tsg_status;

/// Message of a status.
/// @return a static string; "unknown status" for a value not in the table (never NULL).
TSG_API const char *tsg_status_string(tsg_status status);

/// Library version string "MAJOR.MINOR.PATCH" of the library linked (never NULL); equal
/// to TSG_VERSION_STRING of the header it was built with.
/// @return a static string.
TSG_API const char *tsg_version(void);

/* ---- Locale-independent numbers (src/core/cnum.c) ---------------------------------- */
/* The library reads and writes numbers with '.' as the decimal point whatever the
 * process's or thread's locale (model files, checkpoints, outputs). These two calls give
 * clients (the CLI, bindings) the same: they switch the calling thread to the C numeric
 * locale for the call only (POSIX uselocale), so they are thread-safe. */

/// strtod() in the C locale: "0.25" is 0.25 under any locale, "0,25" stops at the comma.
/// @return the number read; *end (if @p end is not NULL) points after it (at @p s when
/// nothing was read, also when no locale object could be made: errno is then ENOMEM).
TSG_API double tsg_strtod(const char *s, char **end);
/// snprintf() in the C locale.
/// @return the number of characters the output needs (as snprintf), or < 0 on failure.
TSG_API int tsg_snprintf(char *buf, size_t size, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ------------------------------------------------------------------------------------ */
/* Model definition                                                                     */
/* ------------------------------------------------------------------------------------ */

/// A tensegrity model: built by tsg_model_add_*() calls or loaded from a file, then
/// finalised (validated). A finalised model is immutable and may be shared by several
/// simulations.
typedef struct tsg_model tsg_model;

/// A bar (rigid rod): nodes are 1-based, nodes[0] is the bar's base.
typedef struct {
  int nodes[2];    ///< 1-based node numbers of the two ends
  double mass;     ///< kg, > 0
  double diameter; ///< m, > 0 (used by the fluid forces and buoyancy)
} tsg_bar_def;

/// A point mass (a payload) at a node (docs/physics.md "Point masses"). At a bar end it
/// adds to that bar's mass matrix (the bar is then no longer uniform); at a joint of several
/// bars it is carried by the joint; on a node that is on no bar it makes a particle (three
/// coordinates of its own, held by strings).
typedef struct {
  int node;        ///< 1-based node number
  double mass;     ///< kg, > 0
  double diameter; ///< m, >= 0: in a fluid, a sphere of this diameter (buoyancy, pressure
                   ///< drag, added mass ca ρ V/2) while its centre is wetted; 0 (default): none
} tsg_mass_def;

/// How a string's rest length is given.
typedef enum {
  TSG_REST_LENGTH = 0,   ///< rest_value is the rest length l0 in m (> 0)
  TSG_FORCE_DENSITY = 1, ///< rest_value is γ in N/m at the initial geometry: l0 = l (1 - γ/k)
  TSG_PRESTRAIN = 2      ///< rest_value is the strain ε: l0 = l / (1 + ε)
} tsg_rest_kind;

/// A string (one-sided elastic cable).
typedef struct {
  int nodes[2];            ///< 1-based node numbers
  double stiffness;        ///< k, N/m, > 0
  double damping;          ///< µ, N·s/m, >= 0 (acts only while taut)
  tsg_rest_kind rest_kind; ///< meaning of rest_value
  double rest_value;       ///< see ::tsg_rest_kind
  double strain_limit;     ///< run fails if (l - l0)/l0 exceeds it; <= 0: no limit
  double diameter;         ///< m, >= 0: pressure drag and Taylor friction of a cylinder of
                           ///< this diameter in a fluid (0, the default: none)
} tsg_string_def;

/// Constraint kinds.
typedef enum {
  TSG_FIX = 0, ///< node (or some of its coordinates) fixed in space
  TSG_PIN = 1  ///< two bar ends joined by a universal joint
} tsg_constraint_kind;

/// Axes bits for TSG_FIX.
enum { TSG_AXIS_X = 1, TSG_AXIS_Y = 2, TSG_AXIS_Z = 4, TSG_AXES_ALL = 7 };

/// A constraint (eq. 43 and eq. 100-103 of the paper).
typedef struct {
  tsg_constraint_kind kind;
  int nodes[2];    ///< FIX: nodes[0]; PIN: both (1-based)
  unsigned axes;   ///< FIX: which coordinates are fixed (TSG_AXIS_* bits; 0 means all)
  int has_at;      ///< FIX: nonzero if `at` is given; it must equal the initial position
  double at[3];    ///< FIX: position, m
  double friction; ///< joint friction η, N·m·s, >= 0 (eq. 49-50)
} tsg_constraint_def;

/// Ground: a spring-damper on every node below `height` (paper §6.3), with Coulomb
/// friction when `friction` > 0 (issue #10 §3).
typedef struct {
  int enabled;          ///< nonzero to enable
  double height;        ///< m (z of the ground plane)
  double stiffness;     ///< kg, N/m (default 3000)
  double damping;       ///< cg, N·s/m (default 3)
  int clamp;            ///< nonzero (default): normal force clamped >= 0; 0: Kelvin-Voigt
  double friction;      ///< Coulomb coefficient µ >= 0: tangential force µ N (default 0)
  double slip_velocity; ///< m/s, > 0: regularisation of the Coulomb law (default 1e-3)
} tsg_ground_def;

/// Kinds of fluid velocity field u(x, t).
typedef enum {
  TSG_FLOW_UNIFORM = 0, ///< u = velocity
  TSG_FLOW_SHEAR = 1,   ///< u = velocity * (z - shear_z0)/shear_h clipped to [0, 1] (beyond)
  TSG_FLOW_WAVE = 2     ///< velocity + linear deep-water Airy wave along x (beyond)
} tsg_flow_kind;

/// Laws of the velocity-dependent added-mass force (docs/physics.md). With normal added
/// mass mA, ê = b/l and v relative to the fluid, vt = (v·ê) ê, vn = v − vt:
typedef enum {
  TSG_ADDED_MASS_CROSSFLOW = 0, ///< F = −mA an + mA (ω × vt), τ = −(mA l²/12) ω̇ (default)
  TSG_ADDED_MASS_KIRCHHOFF = 1, ///< crossflow + the axial term mA ((ω × ê)·vn) ê and the
                                ///< Munk moment −mA (vt × vn) (potential flow)
  TSG_ADDED_MASS_MORISON = 2,   ///< F = −mA an, no velocity coupling (segment-wise −m' an(s))
  TSG_ADDED_MASS_PAPER = 3      ///< the paper's: + c_coupling mA (ω × vt), c_coupling = 2
} tsg_added_mass_model;

/// Fluid surrounding the structure (paper §3). Disabled means vacuum.
typedef struct {
  int enabled;          ///< nonzero to enable
  double density;       ///< ρ, kg/m³
  double viscosity;     ///< µ, Pa·s (dynamic)
  double velocity[3];   ///< uniform fluid velocity, m/s (the paper's inlet velocity)
  double c_tangential;  ///< ct, Taylor friction coefficient (default 1)
  double c_pressure;    ///< cp, pressure-drag coefficient (default 1)
  double c_added_mass;  ///< ca, added-mass coefficient (default 1)
  double c_coupling;    ///< coefficient of the mA (ω × vt) term (used by added_mass_model paper;
                        ///< default +2, docs/physics.md)
  int buoyancy;         ///< beyond: nonzero adds ρ g V on each bar (default 0)
  int strip;            ///< beyond: nonzero integrates drag and Taylor friction along each
                        ///< bar (strip theory, 2 × 4 Gauss points) instead of the paper's
                        ///< centre-velocity forces and torque (default 0)
  tsg_flow_kind flow;   ///< velocity field kind (default uniform)
  double shear_z0;      ///< m, shear profile base
  double shear_height;  ///< m, shear profile height
  double wave_height;   ///< m, wave height H (crest to trough)
  double wave_period;   ///< s
  double wave_depth_z0; ///< m, z of the still water surface for the wave field
  tsg_added_mass_model added_mass_model; ///< default crossflow (c_coupling is used by paper)
  int has_surface; ///< nonzero: a free surface at z = surface (+ the wave elevation η(x, t)
                   ///< with flow wave), no fluid above it (docs/physics.md). 0 (default):
                   ///< the fluid fills space
  double surface;  ///< m, still-water level when has_surface
} tsg_fluid_def;

/// Integration methods.
typedef enum {
  TSG_METHOD_DP45 = 0,       ///< Dormand-Prince 5(4), explicit (ARKODE), the paper's ode45
  TSG_METHOD_VERNER65 = 1,   ///< Verner 6(5), explicit (ARKODE)
  TSG_METHOD_FEHLBERG78 = 2, ///< no longer offered (its error estimate cannot be trusted:
                             ///< docs/numerics.md); tsg_sim_create() refuses it
  TSG_METHOD_BDF = 3,        ///< variable-order BDF (CVODE), for stiff models
  TSG_METHOD_RK4 = 4,        ///< classical Runge-Kutta 4, fixed step (tsg_sim_step)
  TSG_METHOD_VERLET = 5,     ///< velocity Verlet with bar-length projection, fixed step,
                             ///< one right-hand side per step (long undamped runs)
  TSG_METHOD_AUTO = 6        ///< bdf or dp45 by the stiffness rule of docs/numerics.md,
                             ///< resolved by tsg_sim_create()
} tsg_method;

/// Linear solvers for the constrained equations of motion (eq. 61).
typedef enum {
  TSG_SOLVER_AUTO = 0,  ///< closed form without constraints, the sparse Schur solve with
                        ///< them (the fastest at every size, docs/numerics.md)
  TSG_SOLVER_LU = 1,    ///< A x = φ by an equilibrated, pivoted dense LU (LAPACK dgesvx)
  TSG_SOLVER_PI = 2,    ///< the paper's Π = A Aᵀ (eq. 62-63), Cholesky
  TSG_SOLVER_SPARSE = 3 ///< Schur complement P G Pᵀ by sparse LDLᵀ (symbolic analysis once)
} tsg_solver;

/* ---- Method and solver names (src/core/names.c: the one table) --------------------- */
/* The names used in model files (`simulation: {method: dp45, solver: sparse}`), on the
 * command line and in outputs. Values are consecutive from 0: list every name by calling
 * tsg_method_name(0), (1), ... until it returns NULL. */

/// Name of a method ("dp45", "verner65", "fehlberg78", "bdf").
/// @return a static string; NULL for a value that is not a tsg_method.
TSG_API const char *tsg_method_name(tsg_method method);
/// The method called @p name (exact, case-sensitive).
/// @return TSG_OK and *out set; TSG_ERR_ARG for a NULL pointer or an unknown name (*out
/// unchanged).
TSG_API tsg_status tsg_method_from_name(const char *name, tsg_method *out);
/// Name of a solver ("auto", "lu", "pi", "sparse").
/// @return a static string; NULL for a value that is not a tsg_solver.
TSG_API const char *tsg_solver_name(tsg_solver solver);
/// The solver called @p name (exact, case-sensitive).
/// @return TSG_OK and *out set; TSG_ERR_ARG for a NULL pointer or an unknown name (*out
/// unchanged).
TSG_API tsg_status tsg_solver_from_name(const char *name, tsg_solver *out);

/// Simulation options: filled by tsg_default_sim_options(), overridden by a model file's
/// `simulation:` block (tsg_model_sim_options()) and by the caller.
typedef struct {
  double t_end;      ///< s, > 0 (default 5)
  double output_dt;  ///< s, > 0 (default 0.01)
  tsg_method method; ///< default dp45
  double rtol;       ///< relative tolerance (default 1e-8)
  double atol;       ///< absolute tolerance (default 1e-10)
  tsg_solver solver; ///< default auto
  int project;       ///< nonzero: project onto bar lengths after each step
  long max_steps;    ///< per call of tsg_sim_advance (default 10^7)
  double min_step;   ///< s, a step below this fails the run (default 1e-14)
  double max_drift;  ///< m, a bar-length/constraint drift above this fails (default 1e-3)
  double fixed_step; ///< s, >= 0: largest step of rk4/verlet in tsg_sim_advance (0: 1e-3)
} tsg_sim_options;

/// Default simulation options.
TSG_API tsg_sim_options tsg_default_sim_options(void);
/// Default bar (mass 1 kg, diameter 0.01 m, nodes 0: to be set).
TSG_API tsg_bar_def tsg_default_bar(void);
/// Default string (k 1000 N/m, no damping, rest length = initial length).
TSG_API tsg_string_def tsg_default_string(void);
/// Default constraint (fix all axes, no friction).
TSG_API tsg_constraint_def tsg_default_constraint(void);
/// Default ground (disabled; height 0, kg 3000 N/m, cg 3 N·s/m, clamped).
TSG_API tsg_ground_def tsg_default_ground(void);
/// Default fluid (disabled; water: ρ 1000, µ 1e-3, ct = cp = ca = 1, coupling 2).
TSG_API tsg_fluid_def tsg_default_fluid(void);

/// Create an empty model. @p out receives the handle (owned by the caller).
TSG_API tsg_status tsg_model_create(tsg_model **out);
/// Destroy a model and set *model to NULL.
TSG_API void tsg_model_destroy(tsg_model **model);

/// Add a node at @p xyz (m). @p id (may be NULL) receives its 1-based number.
TSG_API tsg_status tsg_model_add_node(tsg_model *model, const double xyz[3], int *id);
/// Add a bar.
TSG_API tsg_status tsg_model_add_bar(tsg_model *model, const tsg_bar_def *bar);
/// Add a string.
TSG_API tsg_status tsg_model_add_string(tsg_model *model, const tsg_string_def *string);
/// Add a constraint.
TSG_API tsg_status tsg_model_add_constraint(tsg_model *model, const tsg_constraint_def *c);
/// Add a constant external force @p force (N) at 1-based @p node.
TSG_API tsg_status tsg_model_add_load(tsg_model *model, int node, const double force[3]);
/// Add a point mass (payload) at a node.
TSG_API tsg_status tsg_model_add_mass(tsg_model *model, const tsg_mass_def *mass);
/// Set the initial velocity (m/s) of 1-based @p node (default zero).
TSG_API tsg_status tsg_model_set_initial_velocity(tsg_model *model, int node, const double v[3]);
/// Set gravity (m/s², default zero).
TSG_API tsg_status tsg_model_set_gravity(tsg_model *model, const double g[3]);
/// Set the ground.
TSG_API tsg_status tsg_model_set_ground(tsg_model *model, const tsg_ground_def *ground);
/// Set the fluid.
TSG_API tsg_status tsg_model_set_fluid(tsg_model *model, const tsg_fluid_def *fluid);
/// Set the simulation options stored with the model.
TSG_API tsg_status tsg_model_set_sim_options(tsg_model *model, const tsg_sim_options *o);
/// Simulation options stored with the model (defaults if none were set).
TSG_API tsg_status tsg_model_sim_options(const tsg_model *model, tsg_sim_options *out);

/// Validate the model and build its internal form (bar-end nodes, pins for shared
/// nodes, constraint null space). On TSG_ERR_INPUT, tsg_model_error() says why and
/// tsg_model_error_site() names the offending item. Idempotent once it succeeded.
TSG_API tsg_status tsg_model_finalize(tsg_model *model);

/// Kinds of items an error can point at.
typedef enum {
  TSG_ITEM_NONE = 0,
  TSG_ITEM_NODE,
  TSG_ITEM_BAR,
  TSG_ITEM_STRING,
  TSG_ITEM_CONSTRAINT,
  TSG_ITEM_LOAD,
  TSG_ITEM_VELOCITY,
  TSG_ITEM_GRAVITY,
  TSG_ITEM_GROUND,
  TSG_ITEM_FLUID,
  TSG_ITEM_SIMULATION,
  TSG_ITEM_MASS ///< a point mass (tsg_model_add_mass)
} tsg_item_kind;

/// Where the last validation error is: item kind, its 0-based index in the order of
/// addition, and the field name ("nodes", "mass", ...; "" if the item as a whole).
/// Pointers may be NULL. The field string is static.
TSG_API tsg_status tsg_model_error_site(const tsg_model *model, tsg_item_kind *kind, int *index,
                                        const char **field);
/// Last error message of the model (never NULL; "" if none). Owned by the model.
TSG_API const char *tsg_model_error(const tsg_model *model);

/// Load a model from a YAML 1.2 or JSON file (format tsgflow/1, docs/model-format.md)
/// and finalise it. On failure *out is NULL and @p err (may be NULL) receives one line
/// "FILE:LINE:COL: error: message".
TSG_API tsg_status tsg_model_load(const char *path, tsg_model **out, char *err, size_t err_size);

/// Write a model to @p path as a tsgflow/1 YAML file that tsg_model_load() reads back to
/// the same model (strings keep the way their rest length was given). @p err (may be
/// NULL) receives a one-line message on failure.
TSG_API tsg_status tsg_model_save(const tsg_model *model, const char *path, char *err,
                                  size_t err_size);

/* ---- Saving with a name and a comment (src/io/save_api.c) -------------------------- */

/// What a written model file carries besides the model.
typedef struct {
  size_t size;         ///< sizeof(tsg_save_options), set by tsg_default_save_options()
  const char *name;    ///< written as `name: "..."`; NULL: none
  const char *comment; ///< written as `# ...` lines at the top (newlines split it); NULL: none
} tsg_save_options;
/// @return options with no name and no comment.
TSG_API tsg_save_options tsg_default_save_options(void);
/// tsg_model_save() with @p options (NULL: the defaults); the file is written atomically
/// (temporary file, fsync, rename), numbers in the C locale.
/// @return TSG_OK; TSG_ERR_ARG (NULL model or path, options not from
/// tsg_default_save_options()); TSG_ERR_IO (cannot write; @p err names the file and why);
/// TSG_ERR_NOMEM.
TSG_API tsg_status tsg_model_save_with(const tsg_model *model, const char *path,
                                       const tsg_save_options *options, char *err, size_t err_size);
/// The tsgflow/1 YAML text of @p model (as tsg_model_save_with() writes it) in a new
/// NUL-terminated buffer *text (free it with tsg_free()); *length (may be NULL) receives
/// its length without the NUL.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_NOMEM.
TSG_API tsg_status tsg_model_to_yaml(const tsg_model *model, const tsg_save_options *options,
                                     char **text, size_t *length);
/// Free memory the library handed over (tsg_model_to_yaml()); NULL is accepted.
TSG_API void tsg_free(void *p);

/// Model sizes after finalisation. Pointers may be NULL.
typedef struct {
  int nodes;           ///< nodes of the file / API (1-based numbering)
  int bars;            ///< bars
  int strings;         ///< strings
  int constraints;     ///< constraints given (fix/pin items, not counting implicit pins)
  int bar_end_nodes;   ///< 2 × bars
  int constraint_rows; ///< rows of P, including the pins that join shared nodes
  int dof;             ///< degrees of freedom = 5 × bars + 3 × particles − constraint rows
                       ///< (+ 1 per bar with both ends fixed: its spin is not counted)
  int coordinates;     ///< reduced coordinates nc = 6 × bars + 3 × particles − constraint rows
  int particles;       ///< nodes on no bar with a point mass (3 coordinates each)
} tsg_model_info;
/// Sizes of a finalised model.
TSG_API tsg_status tsg_model_get_info(const tsg_model *model, tsg_model_info *info);
/// Initial positions of the model's nodes (3 × nodes doubles, m).
TSG_API tsg_status tsg_model_get_nodes(const tsg_model *model, double *xyz);
/// Rest length of each string (m), as derived at finalisation.
TSG_API tsg_status tsg_model_get_rest_lengths(const tsg_model *model, double *l0);
/// Topology for plotting: bar node pairs (2 × bars, 1-based) and string node pairs
/// (2 × strings, 1-based). Pointers may be NULL.
TSG_API tsg_status tsg_model_get_topology(const tsg_model *model, int *bar_nodes,
                                          int *string_nodes);

/* ---- Model inspection (src/model/inspect.c) ---------------------------------------- */
/* Read back what a model holds, so that clients (the CLI, the plot library, bindings)
 * need nothing but this header. Item indices are 0-based in the order of addition, as in
 * tsg_model_error_site(); node numbers inside the returned structs stay 1-based. */

/// Copy bar @p index (0-based) as given into @p out.
/// @return TSG_OK; TSG_ERR_ARG if a pointer is NULL or @p index is out of range.
TSG_API tsg_status tsg_model_get_bar(const tsg_model *model, int index, tsg_bar_def *out);
/// Copy string @p index (0-based) as given into @p out (its rest length as it was given;
/// tsg_model_get_rest_lengths() has the derived rest lengths).
/// @return TSG_OK; TSG_ERR_ARG if a pointer is NULL or @p index is out of range.
TSG_API tsg_status tsg_model_get_string(const tsg_model *model, int index, tsg_string_def *out);
/// Copy constraint @p index (0-based; the given fix/pin items, not the implicit pins of
/// shared nodes) into @p out.
/// @return TSG_OK; TSG_ERR_ARG if a pointer is NULL or @p index is out of range.
TSG_API tsg_status tsg_model_get_constraint(const tsg_model *model, int index,
                                            tsg_constraint_def *out);
/// Gravity (m/s², 3 doubles).
/// @return TSG_OK; TSG_ERR_ARG if a pointer is NULL.
TSG_API tsg_status tsg_model_get_gravity(const tsg_model *model, double g[3]);
/// The ground as set (disabled if none).
/// @return TSG_OK; TSG_ERR_ARG if a pointer is NULL.
TSG_API tsg_status tsg_model_get_ground(const tsg_model *model, tsg_ground_def *out);
/// The fluid as set (disabled if none).
/// @return TSG_OK; TSG_ERR_ARG if a pointer is NULL.
TSG_API tsg_status tsg_model_get_fluid(const tsg_model *model, tsg_fluid_def *out);
/// z (m) of the model's free surface above the point @p xyz at time @p t: the still-water
/// level, plus the wave elevation under flow wave; NAN if the model has no free surface.
TSG_API double tsg_model_surface_z(const tsg_model *model, const double xyz[3], double t);
/// Per bar of a finalised model: the nominal length (m, from the initial geometry), the
/// mass mb (kg) and the added mass mA = ca ρ π (d/2)² l (kg, eq. 36; 0 without fluid,
/// docs/physics.md). Each array holds one double per bar; any may be NULL.
/// @return TSG_OK; TSG_ERR_ARG if @p model is NULL; TSG_ERR_STATE if it is not finalised.
TSG_API tsg_status tsg_model_get_bar_properties(const tsg_model *model, double *length,
                                                double *mass, double *added_mass);
/// The forces of a finalised model at rest in its initial geometry (all velocities zero,
/// t = 0): the tension of each string (N, >= 0; one per string) and, per bar, the largest
/// unbalanced generalised force at its two ends after the constraint forces (N; the bar's
/// mass matrix, eq. 66 with the added mass, times the accelerations at rest) and the
/// largest acceleration of its ends (m/s²), then the same for each particle (m a, a): the
/// two arrays have bars + particles entries (tsg_model_info). Zero residuals mean static
/// equilibrium. Any array may be NULL.
/// @return TSG_OK; TSG_ERR_ARG if @p model is NULL; TSG_ERR_STATE if it is not finalised;
/// TSG_ERR_SINGULAR if the constrained equations are singular (constraints redundant
/// with the bar lengths); TSG_ERR_NOMEM.
TSG_API tsg_status tsg_model_rest_forces(const tsg_model *model, double *tension,
                                         double *bar_residual, double *bar_acceleration);

/* ---- Loading with overrides (src/io/overrides.c, H8) -------------------------------- */
/* Parameter overrides `PATH=VALUE` (the `--set` of `tsgflow run`, the sweeps, Python's
 * Model.set; docs/model-format.md "Overrides"): PATH is keys separated by '.', a list
 * item by its number counted from 1, or '*' for every item (fluid.velocity,
 * strings.*.stiffness, bars.2.mass, simulation.t_end); VALUE is YAML flow text ([1, 0, 0],
 * 1e5, dp45, {density: 1000}). Each override replaces (or adds) that value in the model's
 * YAML before it is checked, so it is validated exactly as the file with the same
 * messages; an error in or caused by an override reads "--set PATH=VALUE: error: ...". */

/// Load a model from the file @p path, or from @p text (@p text_len bytes; then @p path,
/// which may be NULL, only names the text in messages), with @p n_overrides overrides
/// applied in order (a later one wins), and finalise it. On failure *out is NULL and
/// @p err (may be NULL) receives one line "FILE:LINE:COL: error: ..." or
/// "--set PATH=VALUE: error: ...".
/// @return TSG_OK; TSG_ERR_INPUT (also for a bad override); TSG_ERR_IO; TSG_ERR_ARG;
/// TSG_ERR_TOO_LARGE; TSG_ERR_NOMEM.
TSG_API tsg_status tsg_model_load_ex(const char *path, const char *text, size_t text_len,
                                     const char *const *overrides, int n_overrides, tsg_model **out,
                                     char *err, size_t err_size);

/* ------------------------------------------------------------------------------------ */
/* Simulation                                                                           */
/* ------------------------------------------------------------------------------------ */

/// A running simulation of a finalised model (the model must outlive it).
typedef struct tsg_sim tsg_sim;

/// Energies (J) and accumulated work (J) of a state. Works are done *on* the structure
/// since t = 0 and are negative for dissipation, so that
/// kinetic + strings + gravity + ground + loads − (all works) is constant.
typedef struct {
  double kinetic;       ///< bars' own kinetic energy (translation + rotation)
  double strings;       ///< elastic energy of taut strings
  double gravity;       ///< −Σ mb g·r
  double ground;        ///< ½ kg depth² of nodes below the ground
  double loads;         ///< potential of the constant loads, −Σ f·x
  double total;         ///< sum of the five above
  double work_damping;  ///< work of string dampers
  double work_fluid;    ///< work of all fluid forces (drag, added mass, buoyancy)
  double work_ground;   ///< work of ground damping (and clamping)
  double work_friction; ///< work of joint friction
  /* fluid books (issue #10 §6, H4): work_fluid = work_fluid_dissipation + work_fluid_exchange */
  double work_fluid_dissipation; ///< work of drag and Taylor friction on the velocity relative
                                 ///< to the fluid: <= 0 always (−dissipated)
  double work_fluid_exchange;    ///< the rest: added mass, buoyancy, Froude-Krylov, the current
  double fluid_kinetic;          ///< added-mass kinetic energy of the fluid (J), ½ mA‖vn‖² +
                                 ///< ½ (mA l²/12)‖ω‖² per bar, v relative to the fluid
} tsg_energy;

/// Counters and measured errors of a simulation.
typedef struct {
  long steps;                  ///< integrator steps taken
  long rhs_evals;              ///< right-hand-side evaluations
  long failed_steps;           ///< rejected steps (error test or convergence)
  double max_bar_length_error; ///< m, largest |‖b‖ − l| seen at output times and steps
  double max_constraint_error; ///< m, largest |P n − d| seen
  double first_ground_contact; ///< s, first time a node was below the ground; < 0 if never
  double last_step;            ///< s, last step size
  long events;      ///< non-smooth switches located and restarted at (slack/taut, contact, ...)
  long storm_steps; ///< steps with the string switches left to the error control (an event
                    ///< storm, docs/numerics.md §4.4), since creation or the last restore
} tsg_stats;

/// Thread model. A simulation is used by one thread at a time: separate handles may run
/// in separate threads at once (also on one shared finalised model, which they only
/// read); one handle must not be called from two threads at once. Functions taking a
/// `const tsg_sim *` do not write to the simulation. tsg_sim_interrupt() is the only call
/// that may come from another thread or a signal handler. A controller (see
/// ::tsg_controller_fn) must not call its own simulation: every such call is refused
/// (TSG_ERR_STATE) instead of recursing.
///
/// Statuses common to the calls below: TSG_ERR_ARG for a NULL handle or pointer that
/// must not be NULL, TSG_ERR_STATE for a call from inside the simulation's own
/// controller (or during tsg_sim_advance()).

/// Create a simulation at t = 0 from the model's initial state. @p options may be NULL
/// (the model's own options are used). On failure @p err (may be NULL) receives a
/// one-line message.
/// @return TSG_OK; TSG_ERR_ARG (NULL model/out, an invalid option: @p err names it);
/// TSG_ERR_STATE (model not finalised); TSG_ERR_SINGULAR (the constrained system cannot
/// be solved: constraints redundant with the bar lengths); TSG_ERR_TOO_LARGE (the dense
/// lu/pi solvers or bdf's dense Jacobian would need more memory than they allow: @p err
/// gives the estimate); TSG_ERR_SOLVER (integrator set-up); TSG_ERR_NOMEM.
TSG_API tsg_status tsg_sim_create(const tsg_model *model, const tsg_sim_options *options,
                                  tsg_sim **out, char *err, size_t err_size);
/// Destroy a simulation and set *sim to NULL (not from inside its own controller).
TSG_API void tsg_sim_destroy(tsg_sim **sim);
/// Advance to time @p t (s, >= current time). With the adaptive methods the state at
/// @p t comes from the integrator's dense output (no extra right-hand side, the steps do
/// not depend on the output times); rk4 and verlet take equal steps of at most
/// options.fixed_step that end at @p t. On failure the simulation keeps the last good
/// output state and tsg_sim_error() says when and why.
/// @return TSG_OK; TSG_ERR_ARG (@p t backwards or not finite); TSG_ERR_DIVERGED
/// (non-finite state, drift or strain beyond its limit); TSG_ERR_SOLVER (integrator
/// failure, step floor, max_steps, the controller stopped the run); TSG_ERR_INTERRUPTED
/// (tsg_sim_interrupt(): the state is consistent and advancing may continue);
/// TSG_ERR_STATE (re-entry). After DIVERGED or SOLVER every later advance returns the
/// same status.
TSG_API tsg_status tsg_sim_advance(tsg_sim *sim, double t);
/// One fixed step of @p dt seconds (s, > 0), for controllers running at a fixed rate.
/// With rk4 or verlet exactly one step of that method; with an adaptive method the same
/// as tsg_sim_advance(sim, tsg_sim_time(sim) + dt).
/// @return as tsg_sim_advance(); TSG_ERR_ARG for @p dt not a positive number.
TSG_API tsg_status tsg_sim_step(tsg_sim *sim, double dt);
/// Current simulated time (s).
/// @return the time of the output state; NaN for a NULL handle.
TSG_API double tsg_sim_time(const tsg_sim *sim);
/// Positions (m) and velocities (m/s) of the model's nodes at the current time, 3 ×
/// nodes each; either may be NULL.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_STATE.
TSG_API tsg_status tsg_sim_get_state(const tsg_sim *sim, double *xyz, double *vel);
/// Accelerations (m/s²) of the model's nodes at the current state, 3 × nodes: one
/// evaluation of the dynamics.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_STATE; TSG_ERR_SINGULAR.
TSG_API tsg_status tsg_sim_get_accelerations(tsg_sim *sim, double *acc);
/// Tension (N, >= 0) of each string at the current state, with the rest lengths in
/// force there (the controller's): no right-hand side, no controller call.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_STATE.
TSG_API tsg_status tsg_sim_get_tensions(const tsg_sim *sim, double *tension);
/// Energies and works at the current state: no right-hand side, no controller call.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_STATE.
TSG_API tsg_status tsg_sim_get_energy(const tsg_sim *sim, tsg_energy *energy);
/// Counters and errors so far.
/// @return TSG_OK; TSG_ERR_ARG.
TSG_API tsg_status tsg_sim_get_stats(const tsg_sim *sim, tsg_stats *stats);
/// Last error message of the simulation.
/// @return a string owned by the simulation (never NULL; "" if none).
TSG_API const char *tsg_sim_error(const tsg_sim *sim);
/// Replace the state at the current time with node positions @p xyz (m) and velocities
/// @p vel (m/s, NULL: zero), 3 × nodes each, e.g. for a controller or a restart. The
/// positions must keep every bar length and constraint (within 1e-9 of the model's
/// size); the velocities must not stretch a bar (the ends' velocity components along
/// the bar must agree within 1e-9 of the largest speed; round-off below that is projected
/// out) nor move a fixed coordinate or separate pinned ends. The accumulated works are
/// kept; the integrator restarts from the new state.
/// @return TSG_OK; TSG_ERR_ARG (non-finite values, a bar length, constraint or bar
/// stretching rate violated: tsg_sim_error() names the bar or node); TSG_ERR_STATE;
/// TSG_ERR_SOLVER.
TSG_API tsg_status tsg_sim_set_state(tsg_sim *sim, const double *xyz, const double *vel);
/// Save the state at the current (output) time to @p path (tsgflow-checkpoint/2: exact
/// numbers, a fingerprint of the model and the options, a checksum) through a new
/// temporary file beside it (never an existing file or link), fsync, and rename; an
/// existing @p path must be a regular file. The integrator then restarts from exactly
/// the saved state, so that a run resumed from the file with tsg_sim_restore()
/// continues bit for bit as this one.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_IO (cannot write, or @p path is a device, a
/// directory, a link...: tsg_sim_error() says which); TSG_ERR_STATE; TSG_ERR_NOMEM.
TSG_API tsg_status tsg_sim_save(tsg_sim *sim, const char *path);
/// Restore a state saved by tsg_sim_save() into a simulation created from the same model
/// and options. The whole file is validated first (every number finite and in range,
/// the time within [0, t_end], the fingerprint field by field, the checksum); on any
/// error the simulation is unchanged.
/// @return TSG_OK; TSG_ERR_IO (the file cannot be opened); TSG_ERR_INPUT (damaged, or
/// written for another model or other options: tsg_sim_error() gives
/// "checkpoint FILE:LINE: ..." naming the first field that differs); TSG_ERR_STATE;
/// TSG_ERR_NOMEM; TSG_ERR_SOLVER.
TSG_API tsg_status tsg_sim_restore(tsg_sim *sim, const char *path);
/// Constraint forces tc (N) of the current state, one per row of P (eq. 42, 61);
/// @p n receives the number of rows (tc may be NULL to ask for it). One evaluation of
/// the dynamics when @p tc is given.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_STATE; TSG_ERR_SINGULAR.
TSG_API tsg_status tsg_sim_get_constraint_forces(tsg_sim *sim, double *tc, int *n);
/// A controller of actuated strings: writes the strings' rest lengths (m, one per
/// string, prefilled with those set by tsg_sim_set_rest_lengths() or the model's) from
/// time @p t (s) and the state of the model's nodes (@p xyz in m, @p vel in m/s, 3 ×
/// nodes each); @p user is the pointer given to tsg_sim_set_controller() (the
/// controller's own state). It is called once per right-hand-side evaluation, once per
/// evaluation of the event functions (the string slack roots at the root finder's time
/// and state) and once per output state (by tsg_sim_advance(), so that the getters report
/// the lengths in force there); the getters never call it. Adaptive methods evaluate it at
/// trial states, so it should be a smooth function of its arguments. It must not call
/// its own simulation (such calls return TSG_ERR_STATE). Work done by actuation is not
/// in the energy audit. Return 0 for ok, > 0 for a recoverable failure (bdf retries with
/// a smaller step; the other methods cannot and stop), < 0 to stop the run
/// (tsg_sim_advance() then returns TSG_ERR_SOLVER and tsg_sim_error() says so).
typedef int (*tsg_controller_fn)(double t, const double *xyz, const double *vel,
                                 double *rest_lengths, void *user);
/// Install (or, with NULL, remove) a controller; @p user is passed through. The
/// integrator restarts at the current state (the right-hand side changed).
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_STATE; TSG_ERR_SOLVER.
TSG_API tsg_status tsg_sim_set_controller(tsg_sim *sim, tsg_controller_fn fn, void *user);
/// Set the strings' rest lengths (m, > 0, one per string) from the current time on: a
/// step change, saved in checkpoints. It allocates nothing (a control loop may call it
/// every tick). What the integrator keeps: dp45/verner65/fehlberg78 keep their step
/// size and restart their stages there (the right-hand side jumps, so no stage may
/// straddle the change); bdf keeps its step size but restarts at order 1 (its history
/// is of the old right-hand side); rk4 keeps everything; verlet re-evaluates the
/// acceleration once.
/// @return TSG_OK; TSG_ERR_ARG (a length not > 0: tsg_sim_error() names the string);
/// TSG_ERR_STATE; TSG_ERR_SOLVER.
TSG_API tsg_status tsg_sim_set_rest_lengths(tsg_sim *sim, const double *rest_lengths);
/// The strings' rest lengths in force at the current state (m): the controller's if one
/// is installed, else those set last, else the model's.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_STATE.
TSG_API tsg_status tsg_sim_get_rest_lengths(const tsg_sim *sim, double *rest_lengths);
/// Request the simulation to stop at its next step (safe from a signal handler or
/// another thread: a lock-free atomic flag): the current or next tsg_sim_advance() (or
/// tsg_sim_step()) returns TSG_ERR_INTERRUPTED with a consistent state; the request is
/// consumed then, so a later advance goes on.
TSG_API void tsg_sim_interrupt(tsg_sim *sim);

#ifdef __cplusplus
}
#endif
#include "tsgflow_generators.h" /* generators: prism, tower, icosahedron, T/D-bar, grid */
#include "tsgflow_output.h"     /* outputs: quantities, CSV, HDF5, VTK, summary */
#include "tsgflow_statics.h"    /* statics: prestress, equilibrium, form finding, modes */
#endif                          /* TSGFLOW_H */
