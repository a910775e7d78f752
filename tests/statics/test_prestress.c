/* Self-stress analysis of twisted prisms (analytic answers):
 * - the 3-bar prism at twist 150°: one self-stress state with γ_vertical/γ_top = √3 and
 *   the bar force density −γ_vertical, one infinitesimal mechanism, 6 rigid-body modes;
 * - at twist 130°: no self-stress, no mechanism;
 * - the p-bar prism at 90° + 180°/p: one self-stress state for p = 3..8, feasible, and
 *   2p − 5 mechanisms (Maxwell/Calladine with b = 4p, r = 4p − 1, 6 rigid-body modes). */
#include <math.h>
#include <string.h>

#include "prism_util.h"
#include "tsg_test.h"
#include "tsgflow.h"
#include "tsgflow_generators.h"

static tsg_model *prism(int p, double twist_deg) {
  tsg_model *m = test_prism(p, twist_deg, 15.0, 0);
  if (m && tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static void test_prism3_150(void) {
  tsg_model *m = prism(3, 150);
  CHECK(m != NULL);
  if (!m) return;
  tsg_prestress_result r;
  char err[256] = "";
  CHECK_OK(tsg_prestress(m, NULL, NULL, &r, err, sizeof err));
  CHECK(r.members == 12);
  CHECK(r.dof == 18);
  CHECK(r.self_stress_states == 1);
  CHECK(r.mechanisms == 1);
  CHECK(r.rigid_body_modes == 6);
  CHECK(r.maxwell_ok);
  CHECK(r.feasible);
  /* generator order: 3 bottom, 3 top, 3 vertical strings, then 3 bars */
  const double *q = r.force_densities;
  for (int k = 0; k < 3; k++) {
    CHECK_REL(q[6 + k] / q[3 + k], sqrt(3.0), 1e-9);
    CHECK_REL(q[3 + k], q[k], 1e-9);
    CHECK_REL(q[9 + k], -q[6 + k], 1e-9);
  }
  /* scaled to the model's own prestress (λ = 15 N/m, γ_top = 5√3 N/m) */
  CHECK_REL(q[6], 15.0, 1e-9);
  CHECK_REL(q[3], 5 * sqrt(3.0), 1e-9);
  MEASURE("prism3 150 smallest singular value", r.singular_values[r.n_singular - 1]);
  MEASURE("prism3 150 gamma_v/gamma_top", q[6] / q[3]);
  tsg_prestress_result_free(&r);
  /* a target force: the largest member force becomes 100 N */
  tsg_prestress_options o = tsg_default_prestress_options();
  o.target_force = 100;
  CHECK_OK(tsg_prestress(m, NULL, &o, &r, NULL, 0));
  double L = 0.6952; /* bar length of the paper's prism, the longest member */
  CHECK_REL(-r.force_densities[9], 100 / L, 1e-3);
  tsg_prestress_result_free(&r);
  tsg_model_destroy(&m);
}

static void test_prism3_130(void) {
  tsg_model *m = prism(3, 130);
  CHECK(m != NULL);
  if (!m) return;
  tsg_prestress_result r;
  CHECK_OK(tsg_prestress(m, NULL, NULL, &r, NULL, 0));
  CHECK(r.self_stress_states == 0);
  CHECK(r.mechanisms == 0);
  CHECK(r.maxwell_ok);
  CHECK(!r.feasible);
  MEASURE("prism3 130 smallest singular value", r.singular_values[r.n_singular - 1]);
  tsg_prestress_result_free(&r);
  tsg_model_destroy(&m);
}

static void test_prism_p(void) {
  for (int p = 3; p <= 8; p++) {
    tsg_model *m = prism(p, 90.0 + 180.0 / p);
    CHECK(m != NULL);
    if (!m) continue;
    tsg_prestress_result r;
    CHECK_OK(tsg_prestress(m, NULL, NULL, &r, NULL, 0));
    CHECK(r.self_stress_states == 1);
    CHECK(r.mechanisms == 2 * p - 5); /* 6p − (4p − 1) − 6 */
    CHECK(r.feasible);
    CHECK(r.maxwell_ok);
    if (r.self_stress_states != 1) fprintf(stderr, "p = %d: s = %d\n", p, r.self_stress_states);
    tsg_prestress_result_free(&r);
    tsg_model_destroy(&m);
  }
}

/* The public generator's p-bar prisms (default twist 90° + 180°/p, unequal radii):
   one feasible self-stress state whose force densities are the generator's own. */
static void test_generated_prisms(void) {
  for (int p = 3; p <= 8; p++) {
    tsg_prism_def d = tsg_default_prism();
    d.bars = p;
    d.radius_top = 0.2;
    tsg_model *m = NULL;
    char err[256] = "";
    CHECK_OK(tsg_generate_prism(&d, &m, err, sizeof err));
    if (!m) continue;
    CHECK_OK(tsg_model_finalize(m));
    tsg_prestress_result r;
    CHECK_OK(tsg_prestress(m, NULL, NULL, &r, NULL, 0));
    CHECK(r.self_stress_states == 1);
    CHECK(r.feasible);
    double gb, gt, gv;
    CHECK_OK(tsg_prism_equilibrium(p, 0.25, 0.2, 15, &gb, &gt, &gv));
    if (r.self_stress_states == 1) {
      CHECK_REL(r.force_densities[0], gb, 1e-8);
      CHECK_REL(r.force_densities[p], gt, 1e-8);
      CHECK_REL(r.force_densities[2 * p], gv, 1e-8);
      CHECK_REL(r.force_densities[3 * p], -15, 1e-8);
    }
    tsg_prestress_result_free(&r);
    tsg_model_destroy(&m);
  }
}

/* Nodes 1..3 fixed (the paper's Ex. 1): the reactions add self-stress states among the
   bottom strings, and no rigid-body mode is left. */
static void test_prism3_fixed(void) {
  tsg_model *m = test_prism(3, 150, 15.0, 1);
  CHECK_OK(tsg_model_finalize(m));
  tsg_prestress_result r;
  CHECK_OK(tsg_prestress(m, NULL, NULL, &r, NULL, 0));
  CHECK(r.rigid_body_modes == 0);
  CHECK(r.dof == 9);
  CHECK(r.maxwell_ok);
  CHECK(r.self_stress_states == 12 - r.rank);
  CHECK(r.feasible);
  tsg_prestress_result_free(&r);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_prism3_150);
  RUN(test_prism3_130);
  RUN(test_prism_p);
  RUN(test_prism3_fixed);
  RUN(test_generated_prisms);
  return TSG_TEST_DONE();
}
