/* Model builder, validation and the derived internal form (see model_impl.h).
 *
 * Both the file loader and C API users go through the same tsg_model_add_*() calls and
 * the same tsg_model_finalize(), so there is one validation. Errors name the item and
 * field (tsg_model_error_site) so that the loader can point at the file's line.
 */
#include "core/vec3.h"
#include "model/model_impl.h"
#include "model/validate_extremes.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

tsg_status tsgi_model_fail(tsg_model *m, tsg_item_kind kind, int index, const char *field,
                           const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(m->err, sizeof m->err, fmt, ap);
  va_end(ap);
  m->err_kind = kind;
  m->err_index = index;
  m->err_field = field ? field : "";
  return TSG_ERR_INPUT;
}

/* ---- defaults ---------------------------------------------------------------------- */

tsg_sim_options tsg_default_sim_options(void) {
  tsg_sim_options o;
  memset(&o, 0, sizeof o);
  o.t_end = 5.0;
  o.output_dt = 0.01;
  o.method = TSG_METHOD_DP45;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.solver = TSG_SOLVER_AUTO;
  o.project = 0;
  o.max_steps = 10000000L;
  o.min_step = 1e-14;
  o.max_drift = 1e-3;
  return o;
}

tsg_bar_def tsg_default_bar(void) {
  tsg_bar_def b;
  memset(&b, 0, sizeof b);
  b.mass = 1.0;
  b.diameter = 0.01;
  return b;
}

tsg_string_def tsg_default_string(void) {
  tsg_string_def s;
  memset(&s, 0, sizeof s);
  s.stiffness = 1000.0;
  s.damping = 0.0;
  s.rest_kind = TSG_PRESTRAIN;
  s.rest_value = 0.0;
  s.strain_limit = 0.0;
  return s;
}

tsg_constraint_def tsg_default_constraint(void) {
  tsg_constraint_def c;
  memset(&c, 0, sizeof c);
  c.kind = TSG_FIX;
  c.axes = TSG_AXES_ALL;
  return c;
}

tsg_ground_def tsg_default_ground(void) {
  tsg_ground_def g;
  memset(&g, 0, sizeof g);
  g.enabled = 0;
  g.height = 0.0;
  g.stiffness = 3000.0;
  g.damping = 3.0;
  g.clamp = 1;
  g.friction = 0.0;
  g.slip_velocity = 1e-3;
  return g;
}

tsg_fluid_def tsg_default_fluid(void) {
  tsg_fluid_def f;
  memset(&f, 0, sizeof f);
  f.enabled = 0;
  f.density = 1000.0;
  f.viscosity = 1.0e-3;
  f.c_tangential = 1.0;
  f.c_pressure = 1.0;
  f.c_added_mass = 1.0;
  f.c_coupling = 2.0;
  f.buoyancy = 0;
  f.flow = TSG_FLOW_UNIFORM;
  f.shear_height = 1.0;
  f.wave_period = 1.0;
  f.added_mass_model = TSG_ADDED_MASS_CROSSFLOW;
  f.has_surface = 0;
  f.surface = 0.0;
  return f;
}

/* ---- creation ---------------------------------------------------------------------- */

tsg_status tsg_model_create(tsg_model **out) {
  if (!out) return TSG_ERR_ARG;
  *out = NULL;
  tsg_model *m = calloc(1, sizeof *m);
  if (!m) return TSG_ERR_NOMEM;
  m->ground = tsg_default_ground();
  m->fluid = tsg_default_fluid();
  m->sim = tsg_default_sim_options();
  *out = m;
  return TSG_OK;
}

static void free_derived(tsg_model *m) {
  free(m->L);
  free(m->mb);
  free(m->dia);
  free(m->mA);
  free(m->end_mass);
  free(m->end_sphere);
  free(m->end_file_node);
  free(m->fnode_start);
  free(m->fnode_ends);
  free(m->s_node);
  free(m->s_k);
  free(m->s_mu);
  free(m->s_l0);
  free(m->s_strain_limit);
  free(m->s_drag);
  free(m->w);
  free(m->prow);
  free(m->coord_class);
  free(m->coord_fixed);
  free(m->class_w);
  free(m->class_start);
  free(m->class_coords);
  free(m->fric);
  free(m->n0);
  free(m->v0);
  m->L = m->mb = m->dia = m->mA = m->end_mass = m->end_sphere = NULL;
  m->end_file_node = m->fnode_start = m->fnode_ends = m->s_node = NULL;
  m->s_k = m->s_mu = m->s_l0 = m->s_strain_limit = m->w = NULL;
  m->s_drag = NULL;
  m->n_sdrag = 0;
  m->prow = NULL;
  m->coord_class = m->class_start = m->class_coords = NULL;
  m->coord_fixed = m->class_w = NULL;
  m->fric = NULL;
  m->n0 = m->v0 = NULL;
}

void tsg_model_destroy(tsg_model **model) {
  if (!model || !*model) return;
  tsg_model *m = *model;
  free_derived(m);
  free(m->node_xyz);
  free(m->node_vel);
  free(m->bars);
  free(m->strings);
  free(m->cons);
  free(m->load_node);
  free(m->masses);
  free(m->load_force);
  free(m->output); /* output options: one block (src/output/) */
  free(m);
  *model = NULL;
}

/* Grow an array to hold one more element. */
static int grow(void **p, int *cap, int n, size_t elem) {
  if (n < *cap) return 0;
  int nc = *cap ? 2 * *cap : 16;
  if (nc < n + 1) nc = n + 1;
  void *q = realloc(*p, (size_t)nc * elem);
  if (!q) return -1;
  *p = q;
  *cap = nc;
  return 0;
}

static int finite3(const double v[3]) {
  return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

#define CHECK_OPEN(m)                                                                              \
  do {                                                                                             \
    if (!(m)) return TSG_ERR_ARG;                                                                  \
    if ((m)->finalized) return TSG_ERR_STATE;                                                      \
  } while (0)

tsg_status tsg_model_add_node(tsg_model *m, const double xyz[3], int *id) {
  CHECK_OPEN(m);
  if (!xyz) return TSG_ERR_ARG;
  int cap = m->cap_nodes;
  if (grow((void **)&m->node_xyz, &cap, m->n_nodes, 3 * sizeof(double))) return TSG_ERR_NOMEM;
  cap = m->cap_nodes;
  if (grow((void **)&m->node_vel, &cap, m->n_nodes, 3 * sizeof(double))) return TSG_ERR_NOMEM;
  m->cap_nodes = cap;
  memcpy(m->node_xyz + 3 * m->n_nodes, xyz, 3 * sizeof(double));
  memset(m->node_vel + 3 * m->n_nodes, 0, 3 * sizeof(double));
  m->n_nodes++;
  if (id) *id = m->n_nodes;
  return TSG_OK;
}

tsg_status tsg_model_add_bar(tsg_model *m, const tsg_bar_def *bar) {
  CHECK_OPEN(m);
  if (!bar) return TSG_ERR_ARG;
  if (grow((void **)&m->bars, &m->cap_bars, m->n_bars, sizeof *bar)) return TSG_ERR_NOMEM;
  m->bars[m->n_bars++] = *bar;
  return TSG_OK;
}

tsg_status tsg_model_add_string(tsg_model *m, const tsg_string_def *s) {
  CHECK_OPEN(m);
  if (!s) return TSG_ERR_ARG;
  if (grow((void **)&m->strings, &m->cap_strings, m->n_strings, sizeof *s)) return TSG_ERR_NOMEM;
  m->strings[m->n_strings++] = *s;
  return TSG_OK;
}

tsg_status tsg_model_add_constraint(tsg_model *m, const tsg_constraint_def *c) {
  CHECK_OPEN(m);
  if (!c) return TSG_ERR_ARG;
  if (grow((void **)&m->cons, &m->cap_cons, m->n_cons, sizeof *c)) return TSG_ERR_NOMEM;
  m->cons[m->n_cons++] = *c;
  return TSG_OK;
}

tsg_status tsg_model_add_load(tsg_model *m, int node, const double force[3]) {
  CHECK_OPEN(m);
  if (!force) return TSG_ERR_ARG;
  int cap = m->cap_loads;
  if (grow((void **)&m->load_node, &cap, m->n_loads, sizeof(int))) return TSG_ERR_NOMEM;
  cap = m->cap_loads;
  if (grow((void **)&m->load_force, &cap, m->n_loads, 3 * sizeof(double))) return TSG_ERR_NOMEM;
  m->cap_loads = cap;
  m->load_node[m->n_loads] = node;
  memcpy(m->load_force + 3 * m->n_loads, force, 3 * sizeof(double));
  m->n_loads++;
  return TSG_OK;
}

tsg_status tsg_model_add_mass(tsg_model *m, const tsg_mass_def *pm) {
  CHECK_OPEN(m);
  if (!pm) return TSG_ERR_ARG;
  if (grow((void **)&m->masses, &m->cap_masses, m->n_masses, sizeof *pm)) return TSG_ERR_NOMEM;
  m->masses[m->n_masses++] = *pm;
  return TSG_OK;
}

tsg_status tsg_model_set_initial_velocity(tsg_model *m, int node, const double v[3]) {
  CHECK_OPEN(m);
  if (!v) return TSG_ERR_ARG;
  if (node < 1 || node > m->n_nodes)
    return tsgi_model_fail(m, TSG_ITEM_VELOCITY, node >= 1 ? node - 1 : -1, "",
                           "initial velocity for node %d, but the model has %d nodes", node,
                           m->n_nodes);
  memcpy(m->node_vel + 3 * (node - 1), v, 3 * sizeof(double));
  return TSG_OK;
}

tsg_status tsg_model_set_gravity(tsg_model *m, const double g[3]) {
  CHECK_OPEN(m);
  if (!g) return TSG_ERR_ARG;
  memcpy(m->gravity, g, sizeof m->gravity);
  return TSG_OK;
}

tsg_status tsg_model_set_ground(tsg_model *m, const tsg_ground_def *g) {
  CHECK_OPEN(m);
  if (!g) return TSG_ERR_ARG;
  m->ground = *g;
  return TSG_OK;
}

tsg_status tsg_model_set_fluid(tsg_model *m, const tsg_fluid_def *f) {
  CHECK_OPEN(m);
  if (!f) return TSG_ERR_ARG;
  m->fluid = *f;
  return TSG_OK;
}

tsg_status tsg_model_set_sim_options(tsg_model *m, const tsg_sim_options *o) {
  CHECK_OPEN(m);
  if (!o) return TSG_ERR_ARG;
  m->sim = *o;
  m->sim_set = 1;
  return TSG_OK;
}

tsg_status tsg_model_sim_options(const tsg_model *m, tsg_sim_options *out) {
  if (!m || !out) return TSG_ERR_ARG;
  *out = m->sim;
  return TSG_OK;
}

const char *tsg_model_error(const tsg_model *m) {
  return m ? m->err : "no model";
}

tsg_status tsg_model_error_site(const tsg_model *m, tsg_item_kind *kind, int *index,
                                const char **field) {
  if (!m) return TSG_ERR_ARG;
  if (kind) *kind = m->err_kind;
  if (index) *index = m->err_index;
  if (field) *field = m->err_field ? m->err_field : "";
  return TSG_OK;
}

/* ---- validation of single items ---------------------------------------------------- */

static double dist3(const double *a, const double *b) {
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/* A length scale for tolerances: the largest extent of the node cloud (>= 1e-3 m). */
static double model_scale(const tsg_model *m) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < m->n_nodes; i++)
    for (int k = 0; k < 3; k++) {
      double x = m->node_xyz[3 * i + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
  double s = 1e-3;
  for (int k = 0; k < 3 && m->n_nodes > 0; k++)
    if (hi[k] - lo[k] > s) s = hi[k] - lo[k];
  return s;
}

static tsg_status check_node_ref(tsg_model *m, tsg_item_kind kind, int idx, const char *what,
                                 int node) {
  if (node < 1 || node > m->n_nodes)
    return tsgi_model_fail(m, kind, idx, "nodes",
                           "%s %d refers to node %d, but the model has %d nodes (numbered from 1)",
                           what, idx + 1, node, m->n_nodes);
  return TSG_OK;
}

/* Point masses (issue #10 §5); a node on no bar with a mass is a particle (on[node] = 2). */
static tsg_status check_masses(tsg_model *m, char *on) {
  for (int i = 0; i < m->n_masses; i++) {
    const tsg_mass_def *pm = &m->masses[i];
    if (pm->node < 1 || pm->node > m->n_nodes)
      return tsgi_model_fail(m, TSG_ITEM_MASS, i, "node",
                             "mass %d is at node %d, but the model has %d nodes (numbered from 1)",
                             i + 1, pm->node, m->n_nodes);
    if (!isfinite(pm->mass) || pm->mass <= 0)
      return tsgi_model_fail(m, TSG_ITEM_MASS, i, "mass",
                             "mass %d: mass must be a positive number of kg, got %g", i + 1,
                             pm->mass);
    if (!isfinite(pm->diameter) || pm->diameter < 0)
      return tsgi_model_fail(m, TSG_ITEM_MASS, i, "diameter",
                             "mass %d: diameter must be >= 0 m, got %g", i + 1, pm->diameter);
    if (!on[pm->node]) on[pm->node] = 2;
  }
  return TSG_OK;
}

/* A bar's node pair in order, for finding duplicates by sorting. */
typedef struct {
  int lo, hi, bar;
} bar_pair;

static int cmp_bar_pair(const void *pa, const void *pb) {
  const bar_pair *x = pa, *y = pb;
  if (x->lo != y->lo) return x->lo < y->lo ? -1 : 1;
  if (x->hi != y->hi) return x->hi < y->hi ? -1 : 1;
  return x->bar < y->bar ? -1 : x->bar > y->bar;
}

const char *tsgi_sim_options_check(const tsg_sim_options *o, char *msg, size_t n) {
#define BAD(field, ...)                                                                            \
  do {                                                                                             \
    snprintf(msg, n, __VA_ARGS__);                                                                 \
    return field;                                                                                  \
  } while (0)
  if (!(isfinite(o->t_end) && o->t_end > 0)) BAD("t_end", "t_end must be > 0 s, got %g", o->t_end);
  if (!(isfinite(o->output_dt) && o->output_dt > 0))
    BAD("output_dt", "output_dt must be > 0 s, got %g", o->output_dt);
  if (!(isfinite(o->rtol) && o->rtol > 0 && o->rtol < 1))
    BAD("rtol", "rtol must be in (0, 1), got %g", o->rtol);
  if (!(isfinite(o->atol) && o->atol > 0)) BAD("atol", "atol must be > 0, got %g", o->atol);
  if (o->max_steps <= 0) BAD("max_steps", "max_steps must be > 0, got %ld", o->max_steps);
  if (!(isfinite(o->min_step) && o->min_step >= 0))
    BAD("min_step", "min_step must be >= 0 s, got %g", o->min_step);
  if (!(isfinite(o->max_drift) && o->max_drift > 0))
    BAD("max_drift", "max_drift must be > 0 m, got %g", o->max_drift);
  if ((int)o->method < TSG_METHOD_DP45 || (int)o->method > TSG_METHOD_AUTO)
    BAD("method", "unknown method %d", (int)o->method);
  if (!(isfinite(o->fixed_step) && o->fixed_step >= 0))
    BAD("fixed_step", "fixed_step must be >= 0 s, got %g", o->fixed_step);
  if ((int)o->solver < TSG_SOLVER_AUTO || (int)o->solver > TSG_SOLVER_SPARSE)
    BAD("solver", "unknown solver %d", (int)o->solver);
#undef BAD
  return NULL;
}

static tsg_status validate_items(tsg_model *m) {
  tsg_status st;
  const double scale = model_scale(m); /* once: it visits every node */
  if (m->n_bars == 0) return tsgi_model_fail(m, TSG_ITEM_BAR, -1, "", "the model has no bars");
  for (int i = 0; i < m->n_nodes; i++)
    if (!finite3(m->node_xyz + 3 * i))
      return tsgi_model_fail(m, TSG_ITEM_NODE, i, "", "node %d has a non-finite coordinate", i + 1);
  for (int i = 0; i < m->n_nodes; i++)
    if (!finite3(m->node_vel + 3 * i))
      return tsgi_model_fail(m, TSG_ITEM_VELOCITY, i, "",
                             "initial velocity of node %d is not finite", i + 1);
  for (int i = 0; i < m->n_bars; i++) {
    const tsg_bar_def *b = &m->bars[i];
    for (int e = 0; e < 2; e++)
      if ((st = check_node_ref(m, TSG_ITEM_BAR, i, "bar", b->nodes[e]))) return st;
    if (b->nodes[0] == b->nodes[1])
      return tsgi_model_fail(m, TSG_ITEM_BAR, i, "nodes",
                             "bar %d joins node %d to itself (zero length)", i + 1, b->nodes[0]);
    if (!isfinite(b->mass) || b->mass <= 0)
      return tsgi_model_fail(m, TSG_ITEM_BAR, i, "mass",
                             "bar %d: mass must be a positive number of kg, got %g", i + 1,
                             b->mass);
    if (!isfinite(b->diameter) || b->diameter <= 0)
      return tsgi_model_fail(m, TSG_ITEM_BAR, i, "diameter",
                             "bar %d: diameter must be a positive number of m, got %g", i + 1,
                             b->diameter);
    double l = dist3(m->node_xyz + 3 * (b->nodes[0] - 1), m->node_xyz + 3 * (b->nodes[1] - 1));
    if (!isfinite(l))
      return tsgi_model_fail(m, TSG_ITEM_BAR, i, "nodes",
                             "bar %d: the distance between nodes %d and %d is not a finite "
                             "number (coordinates too large)",
                             i + 1, b->nodes[0], b->nodes[1]);
    if (!(l > 1e-9 * scale))
      return tsgi_model_fail(m, TSG_ITEM_BAR, i, "nodes",
                             "bar %d has zero length: nodes %d and %d are at the same place", i + 1,
                             b->nodes[0], b->nodes[1]);
  }
  /* duplicated bars: sort the bars by their (smaller, larger) node pair */
  {
    bar_pair *ord = malloc(sizeof(bar_pair) * ((size_t)m->n_bars + 1));
    if (!ord) return TSG_ERR_NOMEM;
    for (int i = 0; i < m->n_bars; i++) {
      int a = m->bars[i].nodes[0], b = m->bars[i].nodes[1];
      ord[i] = (bar_pair){a < b ? a : b, a < b ? b : a, i};
    }
    qsort(ord, (size_t)m->n_bars, sizeof *ord, cmp_bar_pair);
    st = TSG_OK;
    for (int p = 1; p < m->n_bars; p++)
      if (ord[p].lo == ord[p - 1].lo && ord[p].hi == ord[p - 1].hi) {
        int i = ord[p].bar, j = ord[p - 1].bar; /* j < i: sorted by index within a pair */
        st = tsgi_model_fail(m, TSG_ITEM_BAR, i, "nodes",
                             "bar %d duplicates bar %d (both join nodes %d and %d)", i + 1, j + 1,
                             m->bars[i].nodes[0], m->bars[i].nodes[1]);
        break;
      }
    free(ord);
    if (st) return st;
  }
  /* every node must be the end of a bar */
  {
    char *on = calloc((size_t)m->n_nodes + 1, 1);
    if (!on) return TSG_ERR_NOMEM;
    for (int i = 0; i < m->n_bars; i++)
      on[m->bars[i].nodes[0]] = on[m->bars[i].nodes[1]] = 1;
    st = check_masses(m, on);
    int bad = 0;
    for (int i = 1; i <= m->n_nodes && !st; i++)
      if (!on[i]) {
        bad = i;
        break;
      }
    free(on);
    if (st) return st;
    if (bad)
      return tsgi_model_fail(m, TSG_ITEM_NODE, bad - 1, "",
                             "node %d is on no bar and has no mass (every node must be the end "
                             "of a bar, or a particle with a mass under masses:)",
                             bad);
  }
  for (int i = 0; i < m->n_strings; i++) {
    const tsg_string_def *s = &m->strings[i];
    for (int e = 0; e < 2; e++)
      if ((st = check_node_ref(m, TSG_ITEM_STRING, i, "string", s->nodes[e]))) return st;
    if (s->nodes[0] == s->nodes[1])
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "nodes", "string %d joins node %d to itself",
                             i + 1, s->nodes[0]);
    if (!isfinite(s->stiffness) || s->stiffness <= 0)
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "stiffness",
                             "string %d: stiffness must be a positive number of N/m, got %g", i + 1,
                             s->stiffness);
    if (!isfinite(s->damping) || s->damping < 0)
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "damping",
                             "string %d: damping must be >= 0 N*s/m, got %g", i + 1, s->damping);
    if (!isfinite(s->strain_limit))
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "strain_limit",
                             "string %d: strain_limit is not finite", i + 1);
    if (!isfinite(s->diameter) || s->diameter < 0)
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "diameter",
                             "string %d: diameter must be >= 0 m, got %g", i + 1, s->diameter);
    double l = dist3(m->node_xyz + 3 * (s->nodes[0] - 1), m->node_xyz + 3 * (s->nodes[1] - 1));
    if (!isfinite(l))
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "nodes",
                             "string %d: the distance between nodes %d and %d is not a finite "
                             "number (coordinates too large)",
                             i + 1, s->nodes[0], s->nodes[1]);
    const char *field = s->rest_kind == TSG_REST_LENGTH     ? "rest_length"
                        : s->rest_kind == TSG_FORCE_DENSITY ? "force_density"
                                                            : "prestrain";
    if (!isfinite(s->rest_value))
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, field, "string %d: %s is not finite", i + 1,
                             field);
    if (s->rest_kind != TSG_REST_LENGTH && !(l > 1e-9 * scale))
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "nodes",
                             "string %d has zero initial length, so its %s cannot give a rest "
                             "length",
                             i + 1, field);
    double l0 = s->rest_kind == TSG_REST_LENGTH     ? s->rest_value
                : s->rest_kind == TSG_FORCE_DENSITY ? l * (1.0 - s->rest_value / s->stiffness)
                                                    : l / (1.0 + s->rest_value);
    if (s->rest_kind == TSG_PRESTRAIN && s->rest_value <= -1.0) l0 = -1;
    if (!(l0 > 0))
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, field,
                             "string %d: %s %g gives a rest length <= 0 (%g m)", i + 1, field,
                             s->rest_value, l0);
    if (!isfinite(l0))
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, field,
                             "string %d: %s %g gives a rest length that is not finite (%g m)",
                             i + 1, field, s->rest_value, l0);
  }
  for (int i = 0; i < m->n_cons; i++) {
    const tsg_constraint_def *c = &m->cons[i];
    if (c->kind != TSG_FIX && c->kind != TSG_PIN)
      return tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "", "constraint %d: unknown kind", i + 1);
    int nn = c->kind == TSG_PIN ? 2 : 1;
    for (int e = 0; e < nn; e++)
      if ((st = check_node_ref(m, TSG_ITEM_CONSTRAINT, i, "constraint", c->nodes[e]))) return st;
    if (!isfinite(c->friction) || c->friction < 0)
      return tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "friction",
                             "constraint %d: friction must be >= 0 N*m*s, got %g", i + 1,
                             c->friction);
    if (c->kind == TSG_PIN) {
      if (c->nodes[0] == c->nodes[1])
        return tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "pin",
                               "constraint %d pins node %d to itself", i + 1, c->nodes[0]);
      double dd = dist3(m->node_xyz + 3 * (c->nodes[0] - 1), m->node_xyz + 3 * (c->nodes[1] - 1));
      if (dd > 1e-9 * scale)
        return tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "pin",
                               "constraint %d pins nodes %d and %d, which are %g m apart "
                               "(a pin needs coincident nodes)",
                               i + 1, c->nodes[0], c->nodes[1], dd);
    } else {
      if (c->axes & ~(unsigned)TSG_AXES_ALL)
        return tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "axes",
                               "constraint %d: axes must be among x, y, z", i + 1);
      if (c->has_at) {
        if (!finite3(c->at))
          return tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "at",
                                 "constraint %d: `at` is not finite", i + 1);
        unsigned ax = c->axes ? c->axes : TSG_AXES_ALL;
        const double *x = m->node_xyz + 3 * (c->nodes[0] - 1);
        for (int k = 0; k < 3; k++)
          if ((ax >> k) & 1u)
            if (fabs(x[k] - c->at[k]) > 1e-9 * scale)
              return tsgi_model_fail(
                  m, TSG_ITEM_CONSTRAINT, i, "at",
                  "constraint %d fixes node %d at %c = %g m, but the node starts at %g m "
                  "(contradictory constraint)",
                  i + 1, c->nodes[0], "xyz"[k], c -> at[k], x[k]);
      }
    }
  }
  for (int i = 0; i < m->n_loads; i++) {
    if ((st = check_node_ref(m, TSG_ITEM_LOAD, i, "load", m->load_node[i]))) return st;
    if (!finite3(m->load_force + 3 * i))
      return tsgi_model_fail(m, TSG_ITEM_LOAD, i, "force", "load %d: force is not finite", i + 1);
  }
  if (!finite3(m->gravity))
    return tsgi_model_fail(m, TSG_ITEM_GRAVITY, 0, "", "gravity is not finite");
  if (m->ground.enabled) {
    const tsg_ground_def *g = &m->ground;
    if (!isfinite(g->height))
      return tsgi_model_fail(m, TSG_ITEM_GROUND, 0, "height", "ground: height is not finite");
    if (!isfinite(g->stiffness) || g->stiffness <= 0)
      return tsgi_model_fail(m, TSG_ITEM_GROUND, 0, "stiffness",
                             "ground: stiffness must be > 0 N/m, got %g", g->stiffness);
    if (!isfinite(g->damping) || g->damping < 0)
      return tsgi_model_fail(m, TSG_ITEM_GROUND, 0, "damping",
                             "ground: damping must be >= 0 N*s/m, got %g", g->damping);
    if (!isfinite(g->friction) || g->friction < 0)
      return tsgi_model_fail(m, TSG_ITEM_GROUND, 0, "friction",
                             "ground: friction must be >= 0, got %g", g->friction);
    if (!isfinite(g->slip_velocity) || g->slip_velocity <= 0)
      return tsgi_model_fail(m, TSG_ITEM_GROUND, 0, "slip_velocity",
                             "ground: slip_velocity must be > 0 m/s, got %g", g->slip_velocity);
  }
  if (m->fluid.enabled) {
    const tsg_fluid_def *f = &m->fluid;
    struct {
      double v;
      const char *name;
      int strict;
    } chk[] = {{f->density, "density", 1},
               {f->viscosity, "viscosity", 0},
               {f->c_tangential, "tangential", 0},
               {f->c_pressure, "pressure", 0},
               {f->c_added_mass, "added_mass", 0}};
    for (size_t k = 0; k < sizeof chk / sizeof chk[0]; k++)
      if (!isfinite(chk[k].v) || chk[k].v < 0 || (chk[k].strict && chk[k].v == 0))
        return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, chk[k].name, "fluid: %s must be %s, got %g",
                               chk[k].name, chk[k].strict ? "> 0" : ">= 0", chk[k].v);
    if (!isfinite(f->c_coupling))
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "coupling", "fluid: coupling is not finite");
    if (!finite3(f->velocity))
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "velocity", "fluid: velocity is not finite");
    if ((unsigned)f->added_mass_model > TSG_ADDED_MASS_PAPER)
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "added_mass_model",
                             "fluid: added_mass_model must be crossflow, kirchhoff, morison or "
                             "paper, got %d",
                             (int)f->added_mass_model);
    if (f->has_surface && !isfinite(f->surface))
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "surface", "fluid: surface is not finite");
    if (f->has_surface && (m->gravity[0] != 0 || m->gravity[1] != 0 || m->gravity[2] > 0))
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "surface",
                             "fluid: a free surface is a level z = surface: gravity must point "
                             "along -z (or be zero), got [%g, %g, %g]",
                             m->gravity[0], m->gravity[1], m->gravity[2]);
    if (f->has_surface && f->flow == TSG_FLOW_WAVE && f->wave_depth_z0 != f->surface)
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "surface",
                             "fluid: wave: surface (%g m) differs from fluid: surface (%g m); both "
                             "are the still-water level: give it once",
                             f->wave_depth_z0, f->surface);
    if (f->flow == TSG_FLOW_SHEAR &&
        !(f->shear_height > 0 && isfinite(f->shear_height) && isfinite(f->shear_z0)))
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "shear",
                             "fluid: a shear profile needs a finite z0 and a finite height > 0");
    if (f->flow == TSG_FLOW_WAVE &&
        !(f->wave_period > 0 && isfinite(f->wave_period) && isfinite(f->wave_height) &&
          f->wave_height >= 0 && isfinite(f->wave_depth_z0)))
      return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "wave",
                             "fluid: a wave needs a finite period > 0 and a finite height >= 0");
  }
  {
    char msg[256];
    const char *field = tsgi_sim_options_check(&m->sim, msg, sizeof msg);
    if (field) return tsgi_model_fail(m, TSG_ITEM_SIMULATION, 0, field, "simulation: %s", msg);
  }
  return TSG_OK;
}

/* ---- union-find over coordinates --------------------------------------------------- */

static int uf_find(int *parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

/* Each point mass goes to the first bar-end node of its file node (the bar ends of a
 * joint move together, so where it sits among them does not matter). */
static void place_masses(tsg_model *m) {
  for (int i = 0; i < m->n_masses; i++) {
    const tsg_mass_def *pm = &m->masses[i];
    int e = m->fnode_ends[m->fnode_start[pm->node - 1]];
    m->end_mass[e] += pm->mass;
    double d = m->end_sphere[e]; /* several spheres at one node: one of their volume */
    m->end_sphere[e] = cbrt(d * d * d + pm->diameter * pm->diameter * pm->diameter);
  }
  m->general_mass = m->n_masses > 0 || (m->fluid.enabled && m->fluid.has_surface);
}

/* Build bar-end nodes, strings, P rows, coordinate classes. */
/* Particles: file nodes on no bar (validate_items let through only those with a mass). */
static int count_particles(const tsg_model *m, char *on_bar) {
  for (int i = 0; i < m->n_bars; i++)
    on_bar[m->bars[i].nodes[0] - 1] = on_bar[m->bars[i].nodes[1] - 1] = 1;
  int np = 0;
  for (int f = 0; f < m->n_nodes; f++)
    np += !on_bar[f];
  return np;
}

/* Nodal point e = 2 nb + j of the j-th particle: its file node, position and velocity. */
static void place_particles(tsg_model *m, const char *on_bar) {
  int e = 2 * m->nb;
  for (int f = 0; f < m->n_nodes; f++) {
    if (on_bar[f]) continue;
    m->end_file_node[e] = f;
    memcpy(m->n0 + 3 * e, m->node_xyz + 3 * f, 3 * sizeof(double));
    memcpy(m->v0 + 3 * e, m->node_vel + 3 * f, 3 * sizeof(double));
    m->fnode_start[f + 1]++;
    e++;
  }
}

static tsg_status build_derived(tsg_model *m) {
  char *on_bar = calloc((size_t)m->n_nodes + 1, 1);
  if (!on_bar) return TSG_ERR_NOMEM;
  const int nb = m->n_bars, npart = count_particles(m, on_bar), nn = 2 * nb + npart;
  const int nc = 3 * nn, NF = m->n_nodes;
  m->nb = nb;
  m->nn = nn;
  m->npart = npart;
  m->ncoord = nc;
  m->L = malloc(sizeof(double) * (size_t)nb);
  m->mb = malloc(sizeof(double) * (size_t)nb);
  m->dia = malloc(sizeof(double) * (size_t)nb);
  m->mA = calloc((size_t)nb, sizeof(double));
  m->end_mass = calloc((size_t)nn + 1, sizeof(double));
  m->end_sphere = calloc((size_t)nn + 1, sizeof(double));
  m->end_file_node = malloc(sizeof(int) * (size_t)nn);
  m->fnode_start = calloc((size_t)NF + 1, sizeof(int));
  m->fnode_ends = malloc(sizeof(int) * (size_t)nn);
  m->n0 = malloc(sizeof(double) * (size_t)nc);
  m->v0 = malloc(sizeof(double) * (size_t)nc);
  m->w = calloc((size_t)nc, sizeof(double));
  if (!m->L || !m->mb || !m->dia || !m->mA || !m->end_mass || !m->end_sphere || !m->end_file_node ||
      !m->fnode_start || !m->fnode_ends || !m->n0 || !m->v0 || !m->w) {
    free(on_bar);
    return TSG_ERR_NOMEM;
  }
  place_particles(m, on_bar);
  free(on_bar);
  for (int i = 0; i < nb; i++) {
    const tsg_bar_def *b = &m->bars[i];
    for (int e = 0; e < 2; e++) {
      int fn = b->nodes[e] - 1;
      m->end_file_node[2 * i + e] = fn;
      memcpy(m->n0 + 6 * i + 3 * e, m->node_xyz + 3 * fn, 3 * sizeof(double));
      memcpy(m->v0 + 6 * i + 3 * e, m->node_vel + 3 * fn, 3 * sizeof(double));
      m->fnode_start[fn + 1]++;
    }
    m->L[i] = dist3(m->n0 + 6 * i, m->n0 + 6 * i + 3);
    m->mb[i] = b->mass;
    m->dia[i] = b->diameter;
    if (m->fluid.enabled) {
      double r = 0.5 * b->diameter;
      m->mA[i] = m->fluid.c_added_mass * m->fluid.density * TSG_PI * r * r * m->L[i]; /* eq. 36 */
    }
  }
  for (int f = 0; f < NF; f++)
    m->fnode_start[f + 1] += m->fnode_start[f];
  {
    int *fill = calloc((size_t)NF, sizeof(int));
    if (!fill) return TSG_ERR_NOMEM;
    for (int e = 0; e < nn; e++) {
      int f = m->end_file_node[e];
      m->fnode_ends[m->fnode_start[f] + fill[f]++] = e;
    }
    free(fill);
  }
  place_masses(m);
  /* initial velocities must not stretch bars */
  for (int i = 0; i < nb; i++) {
    double bv[3], bb[3], dot = 0;
    for (int k = 0; k < 3; k++) {
      bb[k] = m->n0[6 * i + 3 + k] - m->n0[6 * i + k];
      bv[k] = m->v0[6 * i + 3 + k] - m->v0[6 * i + k];
      dot += bb[k] * bv[k];
    }
    double rate = dot / m->L[i];
    double vs = 0;
    for (int k = 0; k < 6; k++)
      vs = fmax(vs, fabs(m->v0[6 * i + k]));
    if (fabs(rate) > 1e-9 * fmax(vs, 1.0))
      return tsgi_model_fail(m, TSG_ITEM_VELOCITY, m->bars[i].nodes[1] - 1, "",
                             "initial velocities of nodes %d and %d change the length of bar %d "
                             "at %g m/s (bars are rigid)",
                             m->bars[i].nodes[0], m->bars[i].nodes[1], i + 1, rate);
  }
  /* strings */
  m->ns = m->n_strings;
  size_t ns = (size_t)m->ns + 1;
  m->s_node = malloc(sizeof(int) * 2 * ns);
  m->s_k = malloc(sizeof(double) * ns);
  m->s_mu = malloc(sizeof(double) * ns);
  m->s_l0 = malloc(sizeof(double) * ns);
  m->s_strain_limit = malloc(sizeof(double) * ns);
  m->s_drag = malloc(sizeof(int) * ns);
  if (!m->s_node || !m->s_k || !m->s_mu || !m->s_l0 || !m->s_strain_limit || !m->s_drag)
    return TSG_ERR_NOMEM;
  m->n_sdrag = 0;
  for (int i = 0; i < m->ns; i++) {
    const tsg_string_def *s = &m->strings[i];
    for (int e = 0; e < 2; e++)
      m->s_node[2 * i + e] = m->fnode_ends[m->fnode_start[s->nodes[e] - 1]];
    double l = dist3(m->node_xyz + 3 * (s->nodes[0] - 1), m->node_xyz + 3 * (s->nodes[1] - 1));
    m->s_k[i] = s->stiffness;
    m->s_mu[i] = s->damping;
    m->s_strain_limit[i] = s->strain_limit;
    if (s->diameter > 0) m->s_drag[m->n_sdrag++] = i;
    m->s_l0[i] = s->rest_kind == TSG_REST_LENGTH     ? s->rest_value
                 : s->rest_kind == TSG_FORCE_DENSITY ? l * (1.0 - s->rest_value / s->stiffness)
                                                     : l / (1.0 + s->rest_value);
  }
  /* constant external forces: half of each bar's weight at each end, loads split among
     the bar ends of their file node */
  for (int i = 0; i < nb; i++)
    for (int e = 0; e < 2; e++)
      for (int k = 0; k < 3; k++)
        m->w[6 * i + 3 * e + k] += (0.5 * m->mb[i] + m->end_mass[2 * i + e]) * m->gravity[k];
  for (int e = 2 * nb; e < nn; e++) /* particles */
    for (int k = 0; k < 3; k++)
      m->w[3 * e + k] += m->end_mass[e] * m->gravity[k];
  for (int l = 0; l < m->n_loads; l++) {
    int f = m->load_node[l] - 1, s0 = m->fnode_start[f], s1 = m->fnode_start[f + 1];
    for (int p = s0; p < s1; p++)
      for (int k = 0; k < 3; k++)
        m->w[3 * m->fnode_ends[p] + k] += m->load_force[3 * l + k] / (double)(s1 - s0);
  }
  /* ---- P rows ---- */
  int maxrows = 3 * nn + 3 * m->n_cons;
  m->prow = malloc(sizeof(tsg_prow) * (size_t)(maxrows + 1));
  m->fric = malloc(sizeof(tsg_friction) * (size_t)(nn + m->n_cons + 1));
  int *parent = malloc(sizeof(int) * (size_t)nc);
  int *fixed_by = malloc(sizeof(int) * (size_t)nc); /* per root: constraint that fixed it */
  if (!m->prow || !m->fric || !parent || !fixed_by) {
    free(parent);
    free(fixed_by);
    return TSG_ERR_NOMEM;
  }
  for (int c = 0; c < nc; c++)
    parent[c] = c, fixed_by[c] = -2;
  m->np = 0;
  m->nfric = 0;
  tsg_status st = TSG_OK;
  /* implicit pins of shared file nodes: each further end to the first end */
  for (int f = 0; f < NF && !st; f++)
    for (int p = m->fnode_start[f] + 1; p < m->fnode_start[f + 1]; p++) {
      int a = m->fnode_ends[m->fnode_start[f]], b = m->fnode_ends[p];
      for (int k = 0; k < 3; k++) {
        int ra = uf_find(parent, 3 * a + k), rb = uf_find(parent, 3 * b + k);
        if (ra == rb) {
          st = tsgi_model_fail(m, TSG_ITEM_NODE, f, "",
                               "node %d: bars sharing it are already joined (redundant)", f + 1);
          break;
        }
        parent[rb] = ra;
        m->prow[m->np++] = (tsg_prow){3 * b + k, 3 * a + k, 0.0, -1};
      }
    }
  for (int i = 0; i < m->n_cons && !st; i++) {
    const tsg_constraint_def *c = &m->cons[i];
    int a = m->fnode_ends[m->fnode_start[c->nodes[0] - 1]];
    int b_any = c->kind == TSG_PIN ? m->fnode_ends[m->fnode_start[c->nodes[1] - 1]] : a;
    if (c->friction > 0 && (a >= 2 * nb || b_any >= 2 * nb)) {
      st = tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "friction",
                           "constraint %d: joint friction acts on bars; node %d is a particle",
                           i + 1, a >= 2 * nb ? c->nodes[0] : c->nodes[1]);
      break;
    }
    if (c->kind == TSG_PIN) {
      int b = m->fnode_ends[m->fnode_start[c->nodes[1] - 1]];
      for (int k = 0; k < 3 && !st; k++) {
        int ra = uf_find(parent, 3 * a + k), rb = uf_find(parent, 3 * b + k);
        if (ra == rb) {
          st = tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "pin",
                               "constraint %d: nodes %d and %d are already joined by other "
                               "constraints (redundant constraint)",
                               i + 1, c->nodes[0], c->nodes[1]);
          break;
        }
        /* joining two fixed classes would be redundant too */
        if (fixed_by[ra] != -2 && fixed_by[rb] != -2) {
          st = tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "pin",
                               "constraint %d pins nodes %d and %d whose %c coordinates are "
                               "both fixed already (redundant constraint)",
                               i + 1, c->nodes[0], c->nodes[1], "xyz"[k]);
          break;
        }
        parent[rb] = ra;
        if (fixed_by[rb] != -2) fixed_by[ra] = fixed_by[rb];
        m->prow[m->np++] = (tsg_prow){3 * a + k, 3 * b + k, 0.0, i};
      }
      if (c->friction > 0) m->fric[m->nfric++] = (tsg_friction){a / 2, b / 2, c->friction};
    } else {
      unsigned ax = c->axes ? c->axes : TSG_AXES_ALL;
      for (int k = 0; k < 3 && !st; k++) {
        if (!((ax >> k) & 1u)) continue;
        int r = uf_find(parent, 3 * a + k);
        if (fixed_by[r] != -2) {
          st = tsgi_model_fail(m, TSG_ITEM_CONSTRAINT, i, "fix",
                               "constraint %d fixes the %c coordinate of node %d, which "
                               "constraint %d already fixes (redundant constraint)",
                               i + 1, "xyz"[k], c -> nodes[0], fixed_by[r] + 1);
          break;
        }
        fixed_by[r] = i;
        m->prow[m->np++] = (tsg_prow){3 * a + k, -1, m->n0[3 * a + k], i};
      }
      if (c->friction > 0) {
        int f = c->nodes[0] - 1;
        for (int p = m->fnode_start[f]; p < m->fnode_start[f + 1]; p++)
          m->fric[m->nfric++] = (tsg_friction){m->fnode_ends[p] / 2, -1, c->friction};
      }
    }
  }
  /* fixed velocity must be zero */
  if (!st)
    for (int c = 0; c < nc; c++) {
      int r = uf_find(parent, c);
      if (fixed_by[r] != -2 && m->v0[c] != 0.0) {
        int fn = m->end_file_node[c / 3];
        st = tsgi_model_fail(m, TSG_ITEM_VELOCITY, fn, "",
                             "node %d has an initial velocity along %c, but constraint %d "
                             "fixes that coordinate",
                             fn + 1, "xyz"[c % 3], fixed_by[r] + 1);
        break;
      }
    }
  /* classes */
  if (!st) {
    m->coord_class = malloc(sizeof(int) * (size_t)nc);
    m->coord_fixed = calloc((size_t)nc, sizeof(double));
    m->class_start = calloc((size_t)nc + 2, sizeof(int));
    m->class_coords = malloc(sizeof(int) * (size_t)nc);
    m->class_w = malloc(sizeof(double) * (size_t)nc + 1);
    int *root_class = malloc(sizeof(int) * (size_t)nc);
    if (!m->coord_class || !m->coord_fixed || !m->class_start || !m->class_coords || !m->class_w ||
        !root_class) {
      free(root_class);
      st = TSG_ERR_NOMEM;
    } else {
      for (int c = 0; c < nc; c++)
        root_class[c] = -1;
      int nr = 0;
      for (int c = 0; c < nc; c++) {
        int r = uf_find(parent, c);
        if (fixed_by[r] != -2) {
          m->coord_class[c] = -1;
          m->coord_fixed[c] = m->n0[c];
          continue;
        }
        if (root_class[r] < 0) root_class[r] = nr++;
        m->coord_class[c] = root_class[r];
        m->class_start[root_class[r] + 1]++;
      }
      m->nr = nr;
      for (int q = 0; q < nr; q++)
        m->class_start[q + 1] += m->class_start[q];
      int *fill = calloc((size_t)nr + 1, sizeof(int));
      if (!fill)
        st = TSG_ERR_NOMEM;
      else {
        for (int c = 0; c < nc; c++) {
          int q = m->coord_class[c];
          if (q >= 0) m->class_coords[m->class_start[q] + fill[q]++] = c;
        }
        for (int q = 0; q < nr; q++)
          m->class_w[q] = 1.0 / sqrt((double)(m->class_start[q + 1] - m->class_start[q]));
        free(fill);
      }
      free(root_class);
    }
  }
  free(parent);
  free(fixed_by);
  return st;
}

tsg_status tsg_model_finalize(tsg_model *m) {
  if (!m) return TSG_ERR_ARG;
  if (m->finalized) return TSG_OK;
  m->err[0] = 0;
  m->err_kind = TSG_ITEM_NONE;
  m->err_index = -1;
  m->err_field = "";
  tsg_status st = tsgi_model_check_enums(m); /* src/model/validate_extremes.c */
  if (!st) st = validate_items(m);
  if (!st) st = build_derived(m);
  if (!st) st = tsgi_model_check_extremes(m);
  if (st) {
    free_derived(m);
    if (st == TSG_ERR_NOMEM && !m->err[0]) snprintf(m->err, sizeof m->err, "out of memory");
    return st;
  }
  m->finalized = 1;
  return TSG_OK;
}

tsg_status tsg_model_get_info(const tsg_model *m, tsg_model_info *info) {
  if (!m || !info) return TSG_ERR_ARG;
  if (!m->finalized) return TSG_ERR_STATE;
  info->nodes = m->n_nodes;
  info->bars = m->nb;
  info->strings = m->ns;
  info->constraints = m->n_cons;
  info->bar_end_nodes = 2 * m->nb;
  info->constraint_rows = m->np;
  int fixed_bars = 0; /* both ends fixed: six rows, but five degrees of freedom taken */
  for (int i = 0; i < m->nb; i++)
    fixed_bars += tsgi_bar_fully_fixed(m, i);
  info->dof = 5 * m->nb + 3 * m->npart - m->np + fixed_bars;
  info->particles = m->npart;
  info->coordinates = m->nr;
  return TSG_OK;
}

tsg_status tsg_model_get_nodes(const tsg_model *m, double *xyz) {
  if (!m || !xyz) return TSG_ERR_ARG;
  if (m->n_nodes) memcpy(xyz, m->node_xyz, sizeof(double) * 3 * (size_t)m->n_nodes);
  return TSG_OK;
}

tsg_status tsg_model_get_rest_lengths(const tsg_model *m, double *l0) {
  if (!m || !l0) return TSG_ERR_ARG;
  if (!m->finalized) return TSG_ERR_STATE;
  memcpy(l0, m->s_l0, sizeof(double) * (size_t)m->ns);
  return TSG_OK;
}

tsg_status tsg_model_get_topology(const tsg_model *m, int *bar_nodes, int *string_nodes) {
  if (!m) return TSG_ERR_ARG;
  if (bar_nodes)
    for (int i = 0; i < m->n_bars; i++) {
      bar_nodes[2 * i] = m->bars[i].nodes[0];
      bar_nodes[2 * i + 1] = m->bars[i].nodes[1];
    }
  if (string_nodes)
    for (int i = 0; i < m->n_strings; i++) {
      string_nodes[2 * i] = m->strings[i].nodes[0];
      string_nodes[2 * i + 1] = m->strings[i].nodes[1];
    }
  return TSG_OK;
}
