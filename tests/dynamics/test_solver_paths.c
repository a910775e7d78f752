/* The three constrained solvers (dense LU, the paper's Π, sparse Schur with its LDLᵀ and
 * the closed form of anchored bars) give the same accelerations and constraint forces on
 * every generator's output, at the initial state and at perturbed states that keep the
 * constraints, in water with a current. */
#include <string.h>

#include "dynamics/dynamics.h"
#include "model/generators.h"
#include "tsg_model_text.h"
#include "tsg_test.h"

static unsigned long rng = 12345;
static double urand(void) { /* deterministic, in [-1, 1] */
  rng = rng * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(rng >> 11) / 4503599627370496.0 - 1.0;
}

/* Compare LU, Π and sparse on one model; fixes node 1 if the model has no constraint. */
static void compare(const char *name, tsg_model *m) {
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.velocity[0] = 0.7;
  f.velocity[1] = -0.3;
  tsg_model_set_fluid(m, &f);
  tsg_model_info info;
  CHECK_OK(tsg_model_finalize(m));
  tsg_model_get_info(m, &info);
  if (info.constraint_rows == 0) {
    fprintf(stderr, "%s: no constraints, skipped by design\n", name);
    return;
  }
  tsgi_dyn *lu = NULL, *pi = NULL, *sp = NULL;
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_LU, &lu));
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_PI, &pi));
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_SPARSE, &sp));
  size_t nc = (size_t)info.bar_end_nodes * 3, nr = (size_t)info.coordinates;
  double *q = malloc(sizeof(double) * nr), *qd = malloc(sizeof(double) * nr);
  double *n = malloc(sizeof(double) * nc), *nd = malloc(sizeof(double) * nc);
  double *a1 = malloc(sizeof(double) * nc), *a2 = malloc(sizeof(double) * nc),
         *a3 = malloc(sizeof(double) * nc);
  double worst_pi = 0, worst_sp = 0, worst_tc = 0;
  for (int trial = 0; trial < 4 && lu && pi && sp; trial++) {
    tsgi_reduce(m, m->n0, q);
    for (size_t k = 0; k < nr; k++) {
      q[k] += trial ? 1e-3 * urand() : 0.0; /* small: bar lengths change by ~1e-3 */
      qd[k] = trial ? 0.2 * urand() : 0.0;
    }
    tsgi_expand(m, q, n, 0);
    tsgi_expand(m, qd, nd, 1);
    double t = 0.1 * trial;
    CHECK_OK(tsgi_dyn_eval(lu, t, n, nd, a1, NULL));
    CHECK_OK(tsgi_dyn_eval(pi, t, n, nd, a2, NULL));
    CHECK_OK(tsgi_dyn_eval(sp, t, n, nd, a3, NULL));
    double scale = 0, dpi = 0, dsp = 0;
    for (size_t k = 0; k < nc; k++) {
      scale = fmax(scale, fabs(a1[k]));
      dpi = fmax(dpi, fabs(a2[k] - a1[k]));
      dsp = fmax(dsp, fabs(a3[k] - a1[k]));
    }
    if (scale > 0) {
      worst_pi = fmax(worst_pi, dpi / scale);
      worst_sp = fmax(worst_sp, dsp / scale);
    }
    const double *t1 = tsgi_dyn_tc(lu), *t3 = tsgi_dyn_tc(sp); /* the same rows of P */
    double tscale = 0, dtc = 0;
    for (int a = 0; a < info.constraint_rows; a++) {
      tscale = fmax(tscale, fabs(t1[a]));
      dtc = fmax(dtc, fabs(t3[a] - t1[a]));
    }
    if (tscale > 0) worst_tc = fmax(worst_tc, dtc / tscale);
  }
  char label[160];
  snprintf(label, sizeof label, "%s (%d bars): max |a_pi - a_lu| / max |a|", name, info.bars);
  MEASURE(label, worst_pi);
  snprintf(label, sizeof label, "%s (%d bars): max |a_sparse - a_lu| / max |a|", name, info.bars);
  MEASURE(label, worst_sp);
  snprintf(label, sizeof label, "%s (%d bars): max |tc_sparse - tc_lu| / max |tc|", name,
           info.bars);
  MEASURE(label, worst_tc);
  CHECK(worst_pi < 1e-9);
  CHECK(worst_sp < 1e-10);
  CHECK(worst_tc < 1e-9);
  free(q);
  free(qd);
  free(n);
  free(nd);
  free(a1);
  free(a2);
  free(a3);
  tsgi_dyn_destroy(&lu);
  tsgi_dyn_destroy(&pi);
  tsgi_dyn_destroy(&sp);
}

/* Generators' models, with a fixed node added where a kind has none. */
static tsg_model *with_fix(tsg_model *m) {
  if (!m) return NULL;
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1;
  tsg_model_add_constraint(m, &c);
  return m;
}

static void all_generators(void) {
  tsg_model *m = NULL;
  tsg_prism_def p = tsg_default_prism();
  p.fix_bottom = 1;
  p.bars = 5;
  tsg_generate_prism(&p, &m, NULL, 0);
  compare("prism p=5, bottom fixed", m);
  tsg_model_destroy(&m);
  for (int klass = 1; klass <= 2; klass++) {
    tsg_tower_def tw = tsg_default_tower();
    tw.stages = 4;
    tw.klass = klass;
    tw.fix_bottom = 1;
    tsg_generate_tower(&tw, &m, NULL, 0);
    compare(klass == 1 ? "tower class 1" : "tower class 2", m);
    tsg_model_destroy(&m);
  }
  tsg_icosahedron_def ic = tsg_default_icosahedron();
  tsg_generate_icosahedron(&ic, &m, NULL, 0);
  compare("icosahedron, node 1 fixed", with_fix(m));
  tsg_model_destroy(&m);
  tsg_selfsim_def ss = tsg_default_selfsim();
  ss.q = 2;
  tsg_generate_tbar(&ss, &m, NULL, 0);
  compare("T-bar q=2, node 1 fixed", with_fix(m));
  tsg_model_destroy(&m);
  tsg_generate_dbar(&ss, &m, NULL, 0);
  compare("D-bar q=2, node 1 fixed", with_fix(m));
  tsg_model_destroy(&m);
  tsg_grid_def g = tsg_default_grid();
  g.nx = 2;
  g.ny = 2;
  g.fix_bottom = 1;
  tsg_generate_grid(&g, &m, NULL, 0);
  compare("grid 2x2", m);
  tsg_model_destroy(&m);
}

/* Anchored bars (one end fixed, closed form) beside bars in S: bar 1 hangs from node 1;
 * bars 2 and 3 share node 4 (a class-2 joint) and bar 2 is fixed at node 3; bar 4 has one
 * end fixed in x and y only (two rows: not anchored). */
static void anchored_and_schur(void) {
  static const char text[] = "format: tsgflow/1\n"
                             "nodes: [[0,0,0], [0.1,0.2,1], [1,0,0], [1.1,0.1,0.9], [0.6,0.9,1.4],"
                             " [2,0,0], [2.2,0.3,1]]\n"
                             "bars:\n"
                             "  - {nodes: [1, 2], mass: 0.5, diameter: 0.04}\n"
                             "  - {nodes: [3, 4], mass: 0.7, diameter: 0.03}\n"
                             "  - {nodes: [4, 5], mass: 0.4, diameter: 0.05}\n"
                             "  - {nodes: [6, 7], mass: 0.6, diameter: 0.04}\n"
                             "strings:\n"
                             "  - {nodes: [2, 5], stiffness: 900, rest_length: 0.5}\n"
                             "  - {nodes: [2, 7], stiffness: 700, rest_length: 1.5}\n"
                             "  - {nodes: [5, 7], stiffness: 800, rest_length: 1.2}\n"
                             "constraints:\n"
                             "  - {fix: 1}\n"
                             "  - {fix: 3}\n"
                             "  - {fix: 6, axes: [x, y]}\n"
                             "gravity: [0, 0, -9.81]\n";
  tsg_model *m = tsgt_load(text);
  if (m) compare("anchored bar beside a class-2 joint", m);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(all_generators);
  RUN(anchored_and_schur);
  return TSG_TEST_DONE();
}
