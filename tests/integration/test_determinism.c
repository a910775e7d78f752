/* Determinism: the paper's prism (Ex. 2: three bars, nine strings, base fixed) in water
 * with a 3 m/s current, built through the public API and simulated for 1 s, gives the
 * same output states bit for bit
 *  - when run twice in the same process (no state left behind by a run),
 *  - from a second, separately built model (nothing depends on addresses),
 *  - when two simulations of one model are advanced in alternation (no state shared
 *    between simulations),
 * for the explicit and the implicit integrator and for the dense and sparse solvers.
 * A run is summarised by a 64-bit FNV-1a hash of the bytes of every output: time,
 * positions, velocities, accelerations, string tensions and energies, every 0.01 s.
 */
#include "tsg_test.h"
#include "tsgflow.h"

#include <stdint.h>
#include <string.h>

#define NODES 6
#define STRINGS 9
#define OUTPUTS 100 /* 0.01 s apart: 1 s */

static const double prism_nodes[NODES][3] = {{0.25, 0, 0},
                                             {-0.12499999999999994, 0.21650635094610968, 0},
                                             {-0.1250000000000001, -0.2165063509461096, 0},
                                             {-0.21650635094610968, 0.12499999999999999, 0.5},
                                             {0, -0.25, 0.5},
                                             {0.21650635094610976, 0.12499999999999982, 0.5}};
static const int prism_strings[STRINGS][2] = {{1, 2}, {2, 3}, {3, 1}, {4, 5}, {5, 6},
                                              {6, 4}, {1, 6}, {2, 4}, {3, 5}};

/* The model of examples/paper/ex2_water_3ms.yaml. */
static tsg_model *build_prism(void) {
  tsg_model *m = NULL;
  if (tsg_model_create(&m)) return NULL;
  int bad = 0;
  for (int i = 0; i < NODES; i++)
    bad |= tsg_model_add_node(m, prism_nodes[i], NULL) != TSG_OK;
  for (int i = 0; i < 3; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = i + 1;
    b.nodes[1] = i + 4;
    b.mass = 0.5;
    b.diameter = 0.04;
    bad |= tsg_model_add_bar(m, &b) != TSG_OK;
  }
  for (int i = 0; i < STRINGS; i++) {
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = prism_strings[i][0];
    s.nodes[1] = prism_strings[i][1];
    s.stiffness = 2000;
    s.damping = 0.1;
    s.rest_kind = TSG_FORCE_DENSITY;
    s.rest_value = 8.660254037844387;
    bad |= tsg_model_add_string(m, &s) != TSG_OK;
  }
  for (int i = 0; i < 3; i++) {
    tsg_constraint_def c = tsg_default_constraint();
    c.nodes[0] = i + 1;
    bad |= tsg_model_add_constraint(m, &c) != TSG_OK;
  }
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.density = 1000;
  f.viscosity = 1e-3;
  f.velocity[0] = 3.0;
  bad |= tsg_model_set_fluid(m, &f) != TSG_OK;
  bad |= tsg_model_finalize(m) != TSG_OK;
  if (bad) tsg_model_destroy(&m);
  return m;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t k = 0; k < n; k++)
    h = (h ^ b[k]) * 1099511628211ull;
  return h;
}

#define FNV_START 14695981039346656037ull

/* Hash the current output of @p s into @p h. */
static uint64_t hash_output(uint64_t h, tsg_sim *s) {
  double xyz[3 * NODES], vel[3 * NODES], acc[3 * NODES], ten[STRINGS], t = tsg_sim_time(s);
  tsg_energy e;
  memset(&e, 0, sizeof e);
  CHECK_OK(tsg_sim_get_state(s, xyz, vel));
  CHECK_OK(tsg_sim_get_accelerations(s, acc));
  CHECK_OK(tsg_sim_get_tensions(s, ten));
  CHECK_OK(tsg_sim_get_energy(s, &e));
  h = fnv(h, &t, sizeof t);
  h = fnv(h, xyz, sizeof xyz);
  h = fnv(h, vel, sizeof vel);
  h = fnv(h, acc, sizeof acc);
  h = fnv(h, ten, sizeof ten);
  h = fnv(h, &e, sizeof e);
  return h;
}

static tsg_sim_options options(tsg_method method, tsg_solver solver) {
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = 1.0;
  o.output_dt = 0.01;
  o.method = method;
  o.solver = solver;
  return o;
}

/* One run of 1 s: the hash of all outputs, and the step counts. */
static uint64_t run(const tsg_model *m, const tsg_sim_options *o, long *steps, long *rhs) {
  tsg_sim *s = NULL;
  char err[256];
  tsg_status st = tsg_sim_create(m, o, &s, err, sizeof err);
  CHECK_OK(st);
  if (st) {
    fprintf(stderr, "tsg_sim_create: %s\n", err);
    return 0;
  }
  uint64_t h = hash_output(FNV_START, s);
  for (int k = 1; k <= OUTPUTS; k++) {
    st = tsg_sim_advance(s, k == OUTPUTS ? o->t_end : k * o->output_dt);
    CHECK_OK(st);
    if (st) {
      fprintf(stderr, "tsg_sim_advance: %s\n", tsg_sim_error(s));
      break;
    }
    h = hash_output(h, s);
  }
  tsg_stats stats;
  CHECK_OK(tsg_sim_get_stats(s, &stats));
  *steps = stats.steps;
  *rhs = stats.rhs_evals;
  tsg_sim_destroy(&s);
  return h;
}

static void check_repeatable(tsg_method method, tsg_solver solver, const char *what) {
  tsg_model *m = build_prism(), *m2 = build_prism();
  CHECK(m != NULL && m2 != NULL);
  if (!m || !m2) {
    tsg_model_destroy(&m);
    tsg_model_destroy(&m2);
    return;
  }
  tsg_sim_options o = options(method, solver);
  long s1 = 0, s2 = 0, s3 = 0, r1 = 0, r2 = 0, r3 = 0;
  uint64_t h1 = run(m, &o, &s1, &r1);
  uint64_t h2 = run(m, &o, &s2, &r2);
  uint64_t h3 = run(m2, &o, &s3, &r3);
  fprintf(stderr, "%s: hash %016llx, %ld steps, %ld rhs evaluations\n", what,
          (unsigned long long)h1, s1, r1);
  CHECK(s1 > 10); /* it did simulate */
  CHECK(h1 == h2);
  CHECK(s1 == s2 && r1 == r2);
  CHECK(h1 == h3);
  CHECK(s1 == s3 && r1 == r3);
  tsg_model_destroy(&m);
  tsg_model_destroy(&m2);
}

static void dp45_sparse(void) {
  check_repeatable(TSG_METHOD_DP45, TSG_SOLVER_SPARSE, "dp45, sparse");
}

static void dp45_lu(void) {
  check_repeatable(TSG_METHOD_DP45, TSG_SOLVER_LU, "dp45, lu");
}

static void bdf_auto(void) {
  check_repeatable(TSG_METHOD_BDF, TSG_SOLVER_AUTO, "bdf, auto");
}

/* Two simulations of one model advanced in alternation give what one alone gives. */
static void interleaved(void) {
  tsg_model *m = build_prism();
  CHECK(m != NULL);
  if (!m) return;
  tsg_sim_options o = options(TSG_METHOD_DP45, TSG_SOLVER_AUTO);
  long steps, rhs;
  uint64_t alone = run(m, &o, &steps, &rhs);
  tsg_sim *a = NULL, *b = NULL;
  char err[256];
  CHECK_OK(tsg_sim_create(m, &o, &a, err, sizeof err));
  CHECK_OK(tsg_sim_create(m, &o, &b, err, sizeof err));
  if (a && b) {
    uint64_t ha = hash_output(FNV_START, a), hb = hash_output(FNV_START, b);
    for (int k = 1; k <= OUTPUTS; k++) {
      double t = k == OUTPUTS ? o.t_end : k * o.output_dt;
      CHECK_OK(tsg_sim_advance(a, t));
      CHECK_OK(tsg_sim_advance(b, t));
      ha = hash_output(ha, a);
      hb = hash_output(hb, b);
    }
    CHECK(ha == alone);
    CHECK(hb == alone);
  }
  tsg_sim_destroy(&a);
  tsg_sim_destroy(&b);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(dp45_sparse);
  RUN(dp45_lu);
  RUN(bdf_auto);
  RUN(interleaved);
  return TSG_TEST_DONE();
}
