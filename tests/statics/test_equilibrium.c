/* Static equilibrium (tsg_equilibrium):
 * - a bar hinged at node 1 and held against gravity by one string from its tip to a post
 *   above the hinge: the lever law about the hinge gives the string tension
 *   T = mb g ls / (2 h) for any angle, so k (ls − l0) = T fixes ls = l0 / (1 − mb g/(2 h k))
 *   and the angle sin θ = (l² + h² − ls²) / (2 l h);
 * - the paper's Ex. 1 (prism at 150°, nodes 1-3 fixed, every string at γ = 5√3 N/m): the
 *   state a long, heavily damped dynamic run settles to, within 1e-9 m;
 * - failures: a free body under gravity (a loaded rigid-body motion) and a string that must
 *   push; the rest-length update keeps the geometry. */
#include <math.h>
#include <string.h>

#include "prism_util.h"
#include "tsg_test.h"
#include "tsgflow.h"

static const double G = 9.81;

/* Hinged bar (nodes 1-2, 1 fixed) at angle theta0, post nodes 3 (fixed) - 4 (x, y fixed)
   from z = −0.5 to z = h above the hinge, string 2-4 with stiffness k, rest length l0. */
static tsg_model *lever(double l, double h, double mb, double k, double l0, double theta0) {
  tsg_model *m = NULL;
  tsg_model_create(&m);
  double x[4][3] = {{0, 0, 0}, {l * cos(theta0), 0, l * sin(theta0)}, {0, 0, -0.5}, {0, 0, h}};
  for (int i = 0; i < 4; i++)
    tsg_model_add_node(m, x[i], NULL);
  tsg_bar_def b = tsg_default_bar();
  b.nodes[0] = 1, b.nodes[1] = 2, b.mass = mb, b.diameter = 0.02;
  tsg_model_add_bar(m, &b);
  b.nodes[0] = 3, b.nodes[1] = 4;
  tsg_model_add_bar(m, &b);
  tsg_string_def s = tsg_default_string();
  s.nodes[0] = 2, s.nodes[1] = 4, s.stiffness = k, s.rest_kind = TSG_REST_LENGTH, s.rest_value = l0;
  tsg_model_add_string(m, &s);
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1;
  tsg_model_add_constraint(m, &c);
  c.nodes[0] = 3;
  tsg_model_add_constraint(m, &c);
  c.nodes[0] = 4, c.axes = TSG_AXIS_X | TSG_AXIS_Y;
  tsg_model_add_constraint(m, &c);
  double g[3] = {0, 0, -G};
  tsg_model_set_gravity(m, g);
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static void test_lever(void) {
  const double l = 1, h = 1, mb = 1, k = 1000, l0 = 1;
  tsg_model *m = lever(l, h, mb, k, l0, 20 * 3.14159265358979 / 180);
  CHECK(m != NULL);
  if (!m) return;
  tsg_equilibrium_result r;
  char err[512] = "";
  CHECK_OK(tsg_equilibrium(m, NULL, &r, err, sizeof err));
  if (err[0]) fprintf(stderr, "%s\n", err);
  double ls = l0 / (1 - mb * G / (2 * h * k));
  double st = (l * l + h * h - ls * ls) / (2 * l * h), ct = sqrt(1 - st * st);
  CHECK_NEAR(r.xyz[3], l * ct, 1e-10);
  CHECK_NEAR(r.xyz[4], 0, 1e-12);
  CHECK_NEAR(r.xyz[5], l * st, 1e-10);
  CHECK_NEAR(r.tensions[0], mb * G * ls / (2 * h), 1e-8);
  CHECK(r.slack == 0);
  MEASURE("lever angle (deg)", atan2(r.xyz[5], r.xyz[3]) * 180 / 3.14159265358979);
  MEASURE("lever angle error (m)", hypot(r.xyz[3] - l * ct, r.xyz[5] - l * st));
  MEASURE("lever iterations", r.iterations);
  tsg_equilibrium_result_free(&r);
  /* keep the given geometry instead: the rest length that holds it */
  tsg_equilibrium_options o = tsg_default_equilibrium_options();
  o.update_rest_lengths = 1;
  CHECK_OK(tsg_equilibrium(m, &o, &r, err, sizeof err));
  double th = 20 * 3.14159265358979 / 180;
  double ls0 = sqrt(l * l + h * h - 2 * l * h * sin(th));
  CHECK_NEAR(r.rest_lengths[0], ls0 - mb * G * ls0 / (2 * h) / k, 1e-10);
  CHECK_NEAR(r.max_move, 0, 0);
  tsg_equilibrium_result_free(&r);
  tsg_model_destroy(&m);
}

/* Started horizontal with the string slack (the tangent is singular there: gravity has no
   stiffness on a horizontal pendulum): pseudo-transient continuation brings the bar down
   until the string holds it at the lever-law angle below the horizontal. */
static void test_lever_slack_start(void) {
  const double l = 1, h = 0.5, mb = 1, k = 100, l0 = 1.2;
  tsg_model *m = lever(l, h, mb, k, l0, 0);
  CHECK(m != NULL);
  if (!m) return;
  tsg_equilibrium_result r;
  char err[512] = "";
  CHECK_OK(tsg_equilibrium(m, NULL, &r, err, sizeof err));
  if (err[0]) fprintf(stderr, "%s\n", err);
  double ls = l0 / (1 - mb * G / (2 * h * k));
  double st = (l * l + h * h - ls * ls) / (2 * l * h), ct = sqrt(1 - st * st);
  CHECK(st < 0);
  CHECK_NEAR(r.xyz[3], l * ct, 1e-9);
  CHECK_NEAR(r.xyz[5], l * st, 1e-9);
  CHECK(r.slack == 0);
  MEASURE("lever from slack start: angle (deg)",
          atan2(r.xyz[5], r.xyz[3]) * 180 / 3.14159265358979);
  MEASURE("lever from slack start: error (m)", hypot(r.xyz[3] - l * ct, r.xyz[5] - l * st));
  MEASURE("lever from slack start: iterations", r.iterations);
  tsg_equilibrium_result_free(&r);
  tsg_model_destroy(&m);
}

/* The string from the tip to a post BELOW the hinge cannot hold the bar up: it would have
   to push. */
static void test_string_pushes(void) {
  const double l = 1, h = -0.4;
  tsg_model *m = lever(l, h, 1, 1000, 1.2, 0.3);
  CHECK(m != NULL);
  if (!m) return;
  tsg_equilibrium_result r;
  tsg_equilibrium_options o = tsg_default_equilibrium_options();
  o.update_rest_lengths = 1;
  char err[512] = "";
  CHECK(tsg_equilibrium(m, &o, &r, err, sizeof err) == TSG_ERR_SOLVER);
  CHECK(strstr(err, "no equilibrium found") != NULL);
  CHECK(strstr(err, "push") != NULL);
  fprintf(stderr, "  (expected) %s\n", err);
  tsg_equilibrium_result_free(&r);
  tsg_model_destroy(&m);
}

/* A free prism under gravity: nothing holds it, the loads act along a rigid-body motion. */
static void test_free_fall(void) {
  tsg_model *m = test_prism(3, 150, 15, 0);
  double g[3] = {0, 0, -G};
  tsg_model_set_gravity(m, g);
  CHECK_OK(tsg_model_finalize(m));
  tsg_equilibrium_result r;
  char err[512] = "";
  tsg_equilibrium_options o = tsg_default_equilibrium_options();
  o.max_iterations = 20;
  CHECK(tsg_equilibrium(m, &o, &r, err, sizeof err) == TSG_ERR_SOLVER);
  CHECK(strstr(err, "no equilibrium found: residual") != NULL);
  CHECK(strstr(err, "mechanism") != NULL);
  fprintf(stderr, "  (expected) %s\n", err);
  tsg_equilibrium_result_free(&r);
  tsg_model_destroy(&m);
}

/* Ex. 1: equilibrium against a long, heavily damped run (joint friction at the fixed nodes
   and stiff string dampers; damping does not change the equilibrium). */
static void test_ex1_vs_dynamics(void) {
  const double g5 = 5 * sqrt(3.0);
  tsg_model *m = test_prism_gv(3, 150, 15, 1, g5);
  CHECK_OK(tsg_model_finalize(m));
  tsg_equilibrium_result r;
  char err[512] = "";
  CHECK_OK(tsg_equilibrium(m, NULL, &r, err, sizeof err));
  if (err[0]) fprintf(stderr, "%s\n", err);
  MEASURE("ex1 equilibrium max node move (m)", r.max_move);
  MEASURE("ex1 equilibrium residual (N)", r.residual);
  MEASURE("ex1 equilibrium iterations", r.iterations);
  CHECK(r.slack == 0);
  /* the damped twin */
  tsg_model *d = test_prism_gv(3, 150, 15, 0, g5);
  for (int i = 0; i < 3; i++) {
    tsg_constraint_def c = tsg_default_constraint();
    c.nodes[0] = i + 1;
    c.friction = 2.0;
    tsg_model_add_constraint(d, &c);
  }
  CHECK_OK(tsg_model_finalize(d));
  tsg_sim_options so = tsg_default_sim_options();
  so.method = TSG_METHOD_BDF;
  so.rtol = 1e-12; /* the bar lengths drift by ~rtol per second (no projection) */
  so.atol = 1e-15;
  so.t_end = 20;
  tsg_sim *sim = NULL;
  CHECK_OK(tsg_sim_create(d, &so, &sim, err, sizeof err));
  double xyz[18], vel[18];
  if (sim) {
    CHECK_OK(tsg_sim_advance(sim, so.t_end));
    tsg_sim_get_state(sim, xyz, vel);
    double dx = 0, vmax = 0;
    for (int i = 0; i < 18; i++) {
      dx = fmax(dx, fabs(xyz[i] - r.xyz[i]));
      vmax = fmax(vmax, fabs(vel[i]));
    }
    MEASURE("ex1 |equilibrium - damped run at 20 s| (m)", dx);
    MEASURE("ex1 damped run max speed at 20 s (m/s)", vmax);
    CHECK(dx < 1e-9);
  }
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&d);
  tsg_equilibrium_result_free(&r);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_lever);
  RUN(test_lever_slack_start);
  RUN(test_string_pushes);
  RUN(test_free_fall);
  RUN(test_ex1_vs_dynamics);
  return TSG_TEST_DONE();
}
