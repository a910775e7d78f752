/* libFuzzer target: bytes as a program of C API builder calls.
 *
 * Each input is read as a sequence of operations (one byte each, then its arguments):
 * add nodes with arbitrary doubles (NaN, Inf, huge, tiny, raw bit patterns), bars,
 * strings, constraints, loads and initial velocities with arbitrary node numbers and
 * values, set gravity, ground, fluid and simulation options, finalise (more than once,
 * also adding items after a failed finalisation), query the model, save it, and create
 * simulations that are advanced a little, queried, have their state replaced,
 * checkpointed, restored and interrupted. Every status is checked against the table and
 * against what the API promises (fuzz_common.h); nothing may crash or leak.
 *
 * Sizes are bounded (FUZZ_MAX_*) so that one input stays fast; so are simulations.
 */
#include "fuzz_common.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* TSG_FUZZ_TRACE=1 prints the operations of each input (to read a reproducer). */
static int trace = -1;
#define TRACE(...)                                                                                 \
  do {                                                                                             \
    if (trace) fprintf(stderr, __VA_ARGS__);                                                       \
  } while (0)

#define FUZZ_MAX_OPS 256
#define FUZZ_MAX_NODES 48
#define FUZZ_MAX_BARS 24
#define FUZZ_MAX_STRINGS 48
#define FUZZ_MAX_CONS 32
#define FUZZ_MAX_LOADS 16
#define FUZZ_MAX_SIM_OPS 16

typedef struct {
  const uint8_t *p;
  size_t n;
} reader;

static unsigned rd_u8(reader *r) {
  if (!r->n) return 0;
  r->n--;
  return *r->p++;
}

static uint32_t rd_u32(reader *r) {
  uint32_t v = 0;
  for (int k = 0; k < 4; k++)
    v = v << 8 | rd_u8(r);
  return v;
}

/* A double: mostly from a table of values that matter (signs, zeros, specials, scales),
   sometimes a small integer multiple of 1/8, sometimes a raw bit pattern. */
static double rd_double(reader *r) {
  static const double table[] = {
      0.0,      -0.0, 1.0,   -1.0,     0.5,       2.0,    0.25,   0.1,     0.01,     1e-3,
      1e-6,     1e-9, 1e-12, 1e-300,   1e300,     1e306,  -1e306, DBL_MAX, -DBL_MAX, DBL_MIN,
      4.9e-324, NAN,  -NAN,  INFINITY, -INFINITY, 1000.0, 9.81,   -9.81,   0.04,     3000.0};
  unsigned mode = rd_u8(r);
  if (mode < 0x80) return table[mode % (sizeof table / sizeof table[0])];
  if (mode < 0xF0) return (double)(int8_t)rd_u8(r) / 8.0;
  uint64_t bits = (uint64_t)rd_u32(r) << 32;
  bits |= rd_u32(r);
  double x;
  memcpy(&x, &bits, sizeof x);
  return x;
}

static void rd_vec3(reader *r, double v[3]) {
  for (int k = 0; k < 3; k++)
    v[k] = rd_double(r);
}

/* A 1-based node number: mostly near the valid range, sometimes any int. */
static int rd_node(reader *r, int count) {
  unsigned b = rd_u8(r);
  if (b == 0xFF) return (int)rd_u32(r);
  return (int)(b % (unsigned)(count + 3)) - 1; /* -1 .. count + 1 */
}

/* An enum value: mostly valid, sometimes out of range (only where the API checks it). */
static int rd_enum(reader *r, int count, int allow_invalid) {
  unsigned b = rd_u8(r);
  if (allow_invalid && b >= 0xF8) return (int)b - 0xFC; /* -4 .. 3 */
  return (int)(b % (unsigned)count);
}

typedef struct {
  tsg_model *m;
  int nodes, bars, strings, cons, loads;
  int finalized;
  int exotic; /* an out-of-range enum was given: no file round trip */
} state;

static void op_add_node(state *S, reader *r) {
  double xyz[3];
  rd_vec3(r, xyz);
  if (S->nodes >= FUZZ_MAX_NODES) return;
  int id = 0;
  tsg_status st = FUZZ_STATUS(tsg_model_add_node(S->m, xyz, &id));
  if (S->finalized) {
    FUZZ_ASSERT(st == TSG_ERR_STATE);
    return;
  }
  if (!st) FUZZ_ASSERT(id == ++S->nodes);
}

static void op_add_bar(state *S, reader *r) {
  tsg_bar_def b = tsg_default_bar();
  b.nodes[0] = rd_node(r, S->nodes);
  b.nodes[1] = rd_node(r, S->nodes);
  if (rd_u8(r) & 1) b.mass = rd_double(r);
  if (rd_u8(r) & 1) b.diameter = rd_double(r);
  if (S->bars >= FUZZ_MAX_BARS) return;
  if (!FUZZ_STATUS(tsg_model_add_bar(S->m, &b))) S->bars++;
}

static void op_add_string(state *S, reader *r) {
  tsg_string_def s = tsg_default_string();
  s.nodes[0] = rd_node(r, S->nodes);
  s.nodes[1] = rd_node(r, S->nodes);
  unsigned f = rd_u8(r);
  if (f & 1) s.stiffness = rd_double(r);
  if (f & 2) s.damping = rd_double(r);
  if (f & 4) {
    s.rest_kind = (tsg_rest_kind)rd_enum(r, 3, 1);
    if ((int)s.rest_kind < 0 || (int)s.rest_kind > 2) S->exotic = 1;
  }
  if (f & 8) s.rest_value = rd_double(r);
  if (f & 16) s.strain_limit = rd_double(r);
  if (S->strings >= FUZZ_MAX_STRINGS) return;
  if (!FUZZ_STATUS(tsg_model_add_string(S->m, &s))) S->strings++;
}

static void op_add_constraint(state *S, reader *r) {
  tsg_constraint_def c = tsg_default_constraint();
  c.kind = (tsg_constraint_kind)rd_enum(r, 2, 1); /* finalize checks the kind */
  c.nodes[0] = rd_node(r, S->nodes);
  c.nodes[1] = rd_node(r, S->nodes);
  unsigned f = rd_u8(r);
  if (f & 1) c.axes = rd_u8(r) & (f & 2 ? 0xFFu : 7u);
  if (f & 4) {
    c.has_at = 1;
    rd_vec3(r, c.at);
  }
  if (f & 8) c.friction = rd_double(r);
  if (S->cons >= FUZZ_MAX_CONS) return;
  if (!FUZZ_STATUS(tsg_model_add_constraint(S->m, &c))) S->cons++;
}

static void op_add_load(state *S, reader *r) {
  int node = rd_node(r, S->nodes);
  double f[3];
  rd_vec3(r, f);
  if (S->loads >= FUZZ_MAX_LOADS) return;
  if (!FUZZ_STATUS(tsg_model_add_load(S->m, node, f))) S->loads++;
}

/* A point mass: at a bar end, on a node on no bar (a particle), or on no node at all. */
static void op_add_mass(state *S, reader *r) {
  tsg_mass_def pm = {rd_node(r, S->nodes), rd_double(r), 0.0};
  if (rd_u8(r) & 1) pm.diameter = rd_double(r);
  if (S->loads >= FUZZ_MAX_LOADS) return;
  if (!FUZZ_STATUS(tsg_model_add_mass(S->m, &pm))) S->loads++;
}

static void op_velocity(state *S, reader *r) {
  int node = rd_node(r, S->nodes);
  double v[3];
  rd_vec3(r, v);
  tsg_status st = FUZZ_STATUS(tsg_model_set_initial_velocity(S->m, node, v));
  if (!S->finalized && (node < 1 || node > S->nodes)) {
    FUZZ_ASSERT(st == TSG_ERR_INPUT);
    fuzz_check_message(tsg_model_error(S->m));
  }
}

static void op_gravity(state *S, reader *r) {
  double g[3];
  rd_vec3(r, g);
  FUZZ_STATUS(tsg_model_set_gravity(S->m, g));
}

static void op_ground(state *S, reader *r) {
  tsg_ground_def g = tsg_default_ground();
  unsigned f = rd_u8(r);
  g.enabled = (f & 1) != 0;
  g.clamp = (f & 2) != 0;
  if (f & 4) g.height = rd_double(r);
  if (f & 8) g.stiffness = rd_double(r);
  if (f & 16) g.damping = rd_double(r);
  FUZZ_STATUS(tsg_model_set_ground(S->m, &g));
}

static void op_fluid(state *S, reader *r) {
  tsg_fluid_def fl = tsg_default_fluid();
  unsigned f = rd_u8(r), f2 = rd_u8(r);
  fl.enabled = (f & 1) != 0;
  fl.buoyancy = (f & 2) != 0;
  if (f & 4) fl.density = rd_double(r);
  if (f & 8) fl.viscosity = rd_double(r);
  if (f & 16) rd_vec3(r, fl.velocity);
  if (f & 32) fl.c_tangential = rd_double(r);
  if (f & 64) fl.c_pressure = rd_double(r);
  if (f & 128) fl.c_added_mass = rd_double(r);
  if (f2 & 1) fl.c_coupling = rd_double(r);
  if (f2 & 2) fl.flow = (tsg_flow_kind)rd_enum(r, 3, 0);
  if (f2 & 4) fl.shear_z0 = rd_double(r);
  if (f2 & 8) fl.shear_height = rd_double(r);
  if (f2 & 16) fl.wave_height = rd_double(r);
  if (f2 & 32) fl.wave_period = rd_double(r);
  if (f2 & 64) fl.wave_depth_z0 = rd_double(r);
  if (f2 & 128) fl.strip = 1;
  unsigned f3 = rd_u8(r); /* a free surface, with its level and the wave's still level */
  fl.has_surface = (f3 & 1) != 0;
  if (f3 & 2) fl.surface = rd_double(r);
  if (f3 & 4) fl.wave_depth_z0 = fl.surface;
  if (f3 & 8) fl.added_mass_model = (tsg_added_mass_model)rd_enum(r, 4, 0);
  FUZZ_STATUS(tsg_model_set_fluid(S->m, &fl));
}

/* Options: the numbers anything, method and solver also out of range (@p allow_invalid;
   both tsg_model_finalize() and tsg_sim_create() must refuse them, finding S2). */
static void rd_options(reader *r, tsg_sim_options *o, int allow_invalid) {
  unsigned f = rd_u8(r);
  if (f & 1) o->t_end = rd_double(r);
  if (f & 2) o->output_dt = rd_double(r);
  if (f & 4) o->method = (tsg_method)rd_enum(r, 4, allow_invalid);
  if (f & 8) o->rtol = rd_double(r);
  if (f & 16) o->atol = rd_double(r);
  if (f & 32) o->solver = (tsg_solver)rd_enum(r, 4, allow_invalid);
  if (f & 64) o->project = rd_u8(r) & 1;
  if (f & 128) {
    unsigned g = rd_u8(r);
    if (g & 1) o->max_steps = (long)(int32_t)rd_u32(r);
    if (g & 2) o->min_step = rd_double(r);
    if (g & 4) o->max_drift = rd_double(r);
  }
}

static void op_sim_options(state *S, reader *r) {
  tsg_sim_options o;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_sim_options(S->m, &o)) == TSG_OK);
  rd_options(r, &o, 1);
  FUZZ_STATUS(tsg_model_set_sim_options(S->m, &o));
}

static void op_finalize(state *S) {
  tsg_status st = FUZZ_STATUS(tsg_model_finalize(S->m));
  TRACE("finalize (%d nodes, %d bars, %d strings, %d constraints): %s %s\n", S->nodes, S->bars,
        S->strings, S->cons, tsg_status_string(st), tsg_model_error(S->m));
  tsg_item_kind kind = TSG_ITEM_NONE;
  int index = -2;
  const char *field = NULL;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_error_site(S->m, &kind, &index, &field)) == TSG_OK);
  FUZZ_ASSERT(field != NULL);
  fuzz_check_message(tsg_model_error(S->m));
  if (st == TSG_OK) {
    S->finalized = 1;
    return;
  }
  FUZZ_ASSERT(!S->finalized);
  FUZZ_ASSERT(st == TSG_ERR_INPUT || st == TSG_ERR_NOMEM);
  if (st == TSG_ERR_INPUT) {
    FUZZ_ASSERT(tsg_model_error(S->m)[0] != 0);
    FUZZ_ASSERT((int)kind >= (int)TSG_ITEM_NONE && (int)kind <= (int)TSG_ITEM_MASS);
  }
  tsg_model_info info;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(S->m, &info)) == TSG_ERR_STATE);
}

/* Queries that work before and after finalisation. */
static void op_query(state *S) {
  double *xyz = calloc(3 * (size_t)S->nodes + 1, sizeof(double));
  double *l0 = calloc((size_t)S->strings + 1, sizeof(double));
  int *bn = calloc(2 * (size_t)S->bars + 1, sizeof(int));
  int *sn = calloc(2 * (size_t)S->strings + 1, sizeof(int));
  if (xyz && l0 && bn && sn) {
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_nodes(S->m, xyz)) == TSG_OK); /* B1: also empty */
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_topology(S->m, bn, sn)) == TSG_OK);
    tsg_status st = FUZZ_STATUS(tsg_model_get_rest_lengths(S->m, l0));
    FUZZ_ASSERT(S->finalized ? st == TSG_OK : st == TSG_ERR_STATE);
    tsg_model_info info;
    st = FUZZ_STATUS(tsg_model_get_info(S->m, &info));
    FUZZ_ASSERT(S->finalized ? st == TSG_OK : st == TSG_ERR_STATE);
    if (!st) {
      FUZZ_ASSERT(info.nodes == S->nodes && info.bars == S->bars && info.strings == S->strings);
      FUZZ_ASSERT(info.constraint_rows >= 0 && info.coordinates >= 0);
      FUZZ_ASSERT(info.coordinates == 6 * info.bars + 3 * info.particles - info.constraint_rows);
      for (int k = 0; k < S->strings; k++)
        FUZZ_ASSERT(l0[k] > 0 && isfinite(l0[k]));
    }
  }
  free(xyz);
  free(l0);
  free(bn);
  free(sn);
}

/* Save a finalised model and load it back: the same sizes. */
static void op_save(state *S) {
  if (!S->finalized || S->exotic) return;
  char path[4200], err[1024];
  fuzz_path(path, sizeof path, "rt.yaml");
  tsg_status st = FUZZ_STATUS(tsg_model_save(S->m, path, err, sizeof err));
  if (st) {
    fprintf(stderr, "fuzz_builder: tsg_model_save failed: %s\n", err);
    FUZZ_ASSERT(0 && "tsg_model_save of a finalised model failed");
  }
  tsg_model *m2 = NULL;
  st = FUZZ_STATUS(tsg_model_load(path, &m2, err, sizeof err));
  if (st) {
    fprintf(stderr, "fuzz_builder: the saved model does not load back: %s\n", err);
    FUZZ_ASSERT(0 && "round trip: a finalised model, saved, does not load back");
  }
  tsg_model_info a, b;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(S->m, &a)) == TSG_OK);
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(m2, &b)) == TSG_OK);
  FUZZ_ASSERT(a.nodes == b.nodes && a.bars == b.bars && a.strings == b.strings &&
              a.constraint_rows == b.constraint_rows && a.coordinates == b.coordinates);
  tsg_model_destroy(&m2);
}

/* A valid three-bar prism with fixed base, so that programs reach the dynamics fast. */
static void op_prism(state *S, reader *r) {
  if (S->finalized || S->nodes + 6 > FUZZ_MAX_NODES || S->bars + 3 > FUZZ_MAX_BARS ||
      S->strings + 9 > FUZZ_MAX_STRINGS || S->cons + 3 > FUZZ_MAX_CONS)
    return;
  double scale = 0.25 + (double)(rd_u8(r) % 8) / 8.0, tw = (double)(rd_u8(r) % 16) * 0.1;
  int base = S->nodes;
  for (int k = 0; k < 6; k++) {
    double a = 2.0943951023931953 * (k % 3) + (k >= 3 ? tw : 0);
    double xyz[3] = {scale * cos(a), scale * sin(a), k >= 3 ? 2 * scale : 0};
    if (FUZZ_STATUS(tsg_model_add_node(S->m, xyz, NULL))) return;
    S->nodes++;
  }
  for (int k = 0; k < 3; k++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = base + 1 + k;
    b.nodes[1] = base + 4 + (k + 1) % 3;
    if (!FUZZ_STATUS(tsg_model_add_bar(S->m, &b))) S->bars++;
  }
  static const int sp[9][2] = {{1, 2}, {2, 3}, {3, 1}, {4, 5}, {5, 6},
                               {6, 4}, {1, 4}, {2, 5}, {3, 6}};
  for (int k = 0; k < 9; k++) {
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = base + sp[k][0];
    s.nodes[1] = base + sp[k][1];
    s.damping = 0.1;
    s.rest_value = 0.01;
    if (!FUZZ_STATUS(tsg_model_add_string(S->m, &s))) S->strings++;
  }
  for (int k = 0; k < 3; k++) {
    tsg_constraint_def c = tsg_default_constraint();
    c.nodes[0] = base + 1 + k;
    if (!FUZZ_STATUS(tsg_model_add_constraint(S->m, &c))) S->cons++;
  }
}

/* A controller of the actuated strings driven by fuzz bytes: it scales the rest lengths
   (by any double: NaN, negative, huge), or fails recoverably or fatally, or leaves them. */
typedef struct {
  unsigned mode;
  double scale;
  long calls;
} fuzz_controller;

static int controller(double t, const double *xyz, const double *vel, double *l0, void *user) {
  fuzz_controller *c = user;
  (void)xyz;
  (void)vel;
  c->calls++;
  switch (c->mode % 5) {
  case 0:
    return 0;
  case 1: /* smooth in time */
    l0[0] *= 1.0 + c->scale * t;
    return 0;
  case 2:
    l0[0] *= c->scale; /* a rest length that may be invalid */
    return 0;
  case 3:
    return c->calls > 3 ? 1 : 0; /* recoverable failure */
  default:
    return c->calls > 3 ? -7 : 0; /* stop */
  }
}

/* A simulation of the finalised model, driven by the next bytes. */
static void op_sim(state *S, reader *r) {
  tsg_sim_options o;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_sim_options(S->m, &o)) == TSG_OK);
  unsigned f = rd_u8(r);
  if (f & 1) rd_options(r, &o, 1);
  int use_null = (f & 2) != 0; /* NULL options: the model's own */
  tsg_sim *s = NULL;
  char err[512];
  if (!S->finalized) {
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_create(S->m, &o, &s, err, sizeof err)) == TSG_ERR_STATE);
    FUZZ_ASSERT(s == NULL);
    return;
  }
  tsg_model_info info;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(S->m, &info)) == TSG_OK);
  if (info.bars > FUZZ_SIM_MAX_BARS) return;
  if (use_null) {
    /* the model's options, bounded: sim_create with NULL would take them unbounded */
    FUZZ_STATUS(tsg_model_sim_options(S->m, &o));
  }
  fuzz_bound_options(&o);
  tsg_status st = FUZZ_STATUS(tsg_sim_create(S->m, &o, &s, err, sizeof err));
  TRACE("sim_create (method %d, solver %d, t_end %g, rtol %g): %s %s\n", (int)o.method,
        (int)o.solver, o.t_end, o.rtol, tsg_status_string(st), err);
  fuzz_check_message(err);
  if (st) {
    FUZZ_ASSERT(s == NULL);
    return;
  }
  size_t nn = 3 * (size_t)info.nodes;
  double *xyz = calloc(nn + 1, sizeof(double)), *vel = calloc(nn + 1, sizeof(double));
  double *l0 = calloc((size_t)info.strings + 1, sizeof(double));
  fuzz_controller ctl = {0, 0.0, 0};
  int nops = (int)(rd_u8(r) % FUZZ_MAX_SIM_OPS) + 1;
  for (int k = 0; k < nops && xyz && vel && l0; k++) {
    unsigned op = rd_u8(r) % 10;
    TRACE("  sim op %u\n", op);
    switch (op) {
    case 0: { /* advance, possibly backwards or past t_end */
      double t = (2.0 * o.t_end) * (double)rd_u8(r) / 255.0;
      double before = tsg_sim_time(s);
      st = FUZZ_STATUS(tsg_sim_advance(s, t));
      TRACE("  advance to %g: %s %s\n", t, tsg_status_string(st), st ? tsg_sim_error(s) : "");
      if (st) fuzz_check_message(tsg_sim_error(s));
      if (t < before) FUZZ_ASSERT(st != TSG_OK);
      if (!st) FUZZ_ASSERT(tsg_sim_time(s) == t);
      if (!st) fuzz_check_finite_state(s, &info);
      break;
    }
    case 1:
      fuzz_query_sim(s, &info);
      break;
    case 2: { /* replace the state: the current one, perhaps with one value changed */
      FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_state(s, xyz, vel)) == TSG_OK);
      unsigned g = rd_u8(r);
      if (g & 1) xyz[rd_u8(r) % nn] += rd_double(r);
      if (g & 2) vel[rd_u8(r) % nn] = rd_double(r);
      st = FUZZ_STATUS(tsg_sim_set_state(s, xyz, g & 4 ? NULL : vel));
      if (st) fuzz_check_message(tsg_sim_error(s));
      break;
    }
    case 3: { /* checkpoint and restore into the same simulation */
      char ck[4200];
      fuzz_path(ck, sizeof ck, "ckpt");
      if (FUZZ_STATUS(tsg_sim_save(s, ck)) == TSG_OK) FUZZ_STATUS(tsg_sim_restore(s, ck));
      break;
    }
    case 4: { /* restore something that is not a checkpoint */
      char ck[4200];
      fuzz_path(ck, sizeof ck, "rt.yaml");
      FILE *fp = fopen(ck, "w");
      if (fp) {
        fprintf(fp, "tsgflow-checkpoint/1\nfingerprint %u\n", rd_u8(r));
        fclose(fp);
      }
      FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_restore(s, ck)) != TSG_OK);
      break;
    }
    case 5: /* interrupt: the next advance that has to take a step stops (one that is
               served from the integrator's last step still succeeds) */
      tsg_sim_interrupt(s);
      st = FUZZ_STATUS(tsg_sim_advance(s, tsg_sim_time(s) + o.t_end));
      if (st) fuzz_check_message(tsg_sim_error(s));
      break;
    case 7: /* a step change of the rest lengths: the current ones, one of them changed */
      FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_rest_lengths(s, l0)) == TSG_OK);
      for (int j = 0; j < info.strings; j++)
        FUZZ_ASSERT(l0[j] > 0);
      if (info.strings > 0) l0[rd_u8(r) % (unsigned)info.strings] = rd_double(r);
      st = FUZZ_STATUS(tsg_sim_set_rest_lengths(s, l0));
      if (st) fuzz_check_message(tsg_sim_error(s));
      break;
    case 8: /* install or remove the controller */
      if (info.strings == 0) break;
      ctl.mode = rd_u8(r);
      ctl.scale = rd_double(r);
      ctl.calls = 0;
      FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_set_controller(s, ctl.mode & 0x80 ? NULL : controller,
                                                     &ctl)) == TSG_OK);
      break;
    default: {
      tsg_stats stats;
      FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_stats(s, &stats)) == TSG_OK);
      FUZZ_ASSERT(stats.steps >= 0 && stats.rhs_evals >= 0);
      break;
    }
    }
  }
  free(xyz);
  free(vel);
  free(l0);
  tsg_sim_destroy(&s);
  FUZZ_ASSERT(s == NULL);
}

/* NULL handles and arguments are refused, never dereferenced. */
static void op_nulls(state *S) {
  double v[3] = {0, 0, 0};
  tsg_bar_def b = tsg_default_bar();
  FUZZ_ASSERT(tsg_model_add_node(NULL, v, NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_model_add_bar(NULL, &b) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_model_finalize(NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_model_create(NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_model_get_info(NULL, NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_sim_advance(NULL, 1.0) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_sim_get_state(NULL, NULL, NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_model_load(NULL, NULL, NULL, 0) == TSG_ERR_ARG);
  FUZZ_STATUS(tsg_model_add_node(S->m, NULL, NULL));
  FUZZ_STATUS(tsg_model_add_bar(S->m, NULL));
  FUZZ_STATUS(tsg_model_add_string(S->m, NULL));
  FUZZ_STATUS(tsg_model_add_constraint(S->m, NULL));
  FUZZ_STATUS(tsg_model_add_load(S->m, 1, NULL));
  FUZZ_STATUS(tsg_model_set_initial_velocity(S->m, 1, NULL));
  FUZZ_STATUS(tsg_model_set_gravity(S->m, NULL));
  FUZZ_STATUS(tsg_model_set_ground(S->m, NULL));
  FUZZ_STATUS(tsg_model_set_fluid(S->m, NULL));
  FUZZ_STATUS(tsg_model_set_sim_options(S->m, NULL));
  FUZZ_STATUS(tsg_model_sim_options(S->m, NULL));
  FUZZ_STATUS(tsg_model_get_nodes(S->m, NULL));
  FUZZ_STATUS(tsg_model_get_rest_lengths(S->m, NULL));
  FUZZ_STATUS(tsg_model_error_site(S->m, NULL, NULL, NULL));
  tsg_sim *s = NULL;
  FUZZ_ASSERT(tsg_sim_create(S->m, NULL, NULL, NULL, 0) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_sim_create(NULL, NULL, &s, NULL, 0) == TSG_ERR_ARG && s == NULL);
  tsg_sim_destroy(NULL);
  tsg_sim_destroy(&s);
  tsg_model_destroy(NULL);
  tsg_sim_interrupt(NULL);
  FUZZ_ASSERT(tsg_sim_set_controller(NULL, NULL, NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_sim_set_rest_lengths(NULL, NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_sim_get_rest_lengths(NULL, NULL) == TSG_ERR_ARG);
  FUZZ_ASSERT(tsg_version() != NULL && tsg_status_string((tsg_status)99) != NULL);
  fuzz_check_message(tsg_sim_error(NULL));
  fuzz_check_message(tsg_model_error(NULL));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  reader r = {data, size};
  if (trace < 0) trace = getenv("TSG_FUZZ_TRACE") != NULL;
  state S;
  memset(&S, 0, sizeof S);
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_create(&S.m)) == TSG_OK && S.m != NULL);
  for (int k = 0; k < FUZZ_MAX_OPS && r.n > 0; k++) {
    unsigned op = rd_u8(&r) % 16;
    TRACE("op %u\n", op);
    switch (op) {
    case 0:
    case 1:
      op_add_node(&S, &r);
      break;
    case 2:
      op_add_bar(&S, &r);
      break;
    case 3:
      op_add_string(&S, &r);
      break;
    case 4:
      op_add_constraint(&S, &r);
      break;
    case 5:
      if (rd_u8(&r) & 1)
        op_add_load(&S, &r);
      else
        op_add_mass(&S, &r);
      break;
    case 6:
      op_velocity(&S, &r);
      break;
    case 7:
      op_gravity(&S, &r);
      break;
    case 8:
      op_ground(&S, &r);
      break;
    case 9:
      op_fluid(&S, &r);
      break;
    case 10:
      op_sim_options(&S, &r);
      break;
    case 11:
      op_finalize(&S);
      break;
    case 12:
      op_query(&S);
      break;
    case 13:
      op_prism(&S, &r);
      break;
    case 14:
      op_sim(&S, &r);
      break;
    default:
      if (rd_u8(&r) & 1)
        op_save(&S);
      else
        op_nulls(&S);
      break;
    }
  }
  /* the end of the program: finalise and run once more if it never did */
  if (!S.finalized) op_finalize(&S);
  if (S.finalized) {
    tsg_sim_options o;
    FUZZ_STATUS(tsg_model_sim_options(S.m, &o));
    fuzz_simulate(S.m, o);
  }
  tsg_model_destroy(&S.m);
  FUZZ_ASSERT(S.m == NULL);
  return 0;
}
