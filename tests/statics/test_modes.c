/* Modes (tsg_modes), analytic answers:
 * - a bar hinged at one end hanging under gravity (a physical pendulum, two directions):
 *   f = √(3g/(2l))/(2π) in vacuum;
 * - the same bar in an ideal fluid (no drag, no friction, no buoyancy): the added mass mA
 *   acts on the normal motion and the rotation, f = √(3 mb g/(2 l (mb + mA)))/(2π);
 * - the paper's Ex. 1 (bars pivoting about fixed bases: all motion normal to the bars):
 *   every water frequency is the vacuum one over √((mb + mA)/mb);
 * - a free prism has 6 rigid-body zero modes plus its mechanism (prestress-stiffened). */
#include <math.h>
#include <string.h>

#include "prism_util.h"
#include "tsg_test.h"
#include "tsgflow.h"

static const double G = 9.81, PI = 3.14159265358979323846;

static tsg_model *pendulum(double l, double mb, double d, int fluid) {
  tsg_model *m = NULL;
  tsg_model_create(&m);
  double a[3] = {0, 0, 0}, b[3] = {0.01 * l, 0, -l * sqrt(1 - 1e-4)};
  tsg_model_add_node(m, a, NULL);
  tsg_model_add_node(m, b, NULL);
  tsg_bar_def bar = tsg_default_bar();
  bar.nodes[0] = 1, bar.nodes[1] = 2, bar.mass = mb, bar.diameter = d;
  tsg_model_add_bar(m, &bar);
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1;
  tsg_model_add_constraint(m, &c);
  double g[3] = {0, 0, -G};
  tsg_model_set_gravity(m, g);
  if (fluid) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    f.c_pressure = 0;
    f.c_tangential = 0;
    f.buoyancy = 0;
    tsg_model_set_fluid(m, &f);
  }
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static void test_pendulum_vacuum(void) {
  const double l = 1.2, mb = 0.8;
  tsg_model *m = pendulum(l, mb, 0.02, 0);
  CHECK(m != NULL);
  if (!m) return;
  tsg_modes_result r;
  char err[512] = "";
  CHECK_OK(tsg_modes(m, NULL, &r, err, sizeof err));
  double f = sqrt(3 * G / (2 * l)) / (2 * PI);
  CHECK(r.count == 2);
  CHECK(r.zero_count == 0);
  for (int k = 0; k < r.count; k++) {
    CHECK_REL(r.modes[k].frequency_hz, f, 1e-7);
    CHECK_NEAR(r.modes[k].damping_ratio, 0, 1e-9);
  }
  /* the equilibrium hangs straight down */
  CHECK_NEAR(r.xyz[3], 0, 1e-12);
  CHECK_NEAR(r.xyz[5], -l, 1e-12);
  /* shapes: the tip moves horizontally, the hinge not at all; effective masses sum to the
     bar's horizontal participation (3/4 mb per direction for a rod pivoting at its end) */
  double mx = 0;
  for (int k = 0; k < r.count; k++) {
    CHECK_NEAR(r.modes[k].shape[0], 0, 0);
    CHECK_NEAR(fabs(r.modes[k].shape[5]), 0, 1e-6);
    mx += r.modes[k].effective_mass[0];
  }
  CHECK_REL(mx, 0.75 * mb, 1e-6);
  if (r.count) MEASURE("pendulum vacuum f (Hz)", r.modes[0].frequency_hz);
  MEASURE("pendulum vacuum f analytic (Hz)", f);
  tsg_modes_result_free(&r);
  tsg_model_destroy(&m);
}

static void test_pendulum_fluid(void) {
  const double l = 1.2, mb = 0.8, d = 0.05;
  tsg_model *m = pendulum(l, mb, d, 1);
  CHECK(m != NULL);
  if (!m) return;
  tsg_modes_result r;
  char err[512] = "";
  CHECK_OK(tsg_modes(m, NULL, &r, err, sizeof err));
  double mA = 1000 * PI * d * d / 4 * l;
  double f = sqrt(3 * mb * G / (2 * l * (mb + mA))) / (2 * PI);
  CHECK(r.in_fluid);
  CHECK(r.count == 2);
  for (int k = 0; k < r.count; k++)
    CHECK_REL(r.modes[k].frequency_hz, f, 1e-7);
  if (r.count) MEASURE("pendulum ideal fluid f (Hz)", r.modes[0].frequency_hz);
  MEASURE("pendulum ideal fluid f analytic (Hz)", f);
  tsg_modes_result_free(&r);
  /* the vacuum option of the same model */
  tsg_modes_options o = tsg_default_modes_options();
  o.vacuum = 1;
  CHECK_OK(tsg_modes(m, &o, &r, err, sizeof err));
  CHECK(!r.in_fluid);
  if (r.count) CHECK_REL(r.modes[0].frequency_hz, sqrt(3 * G / (2 * l)) / (2 * PI), 1e-7);
  tsg_modes_result_free(&r);
  tsg_model_destroy(&m);
}

static tsg_model *ex1(int water) {
  tsg_model *m = test_prism_gv(3, 150, 15, 1, 5 * sqrt(3.0));
  if (water) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    tsg_model_set_fluid(m, &f);
  }
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static void test_ex1_ratio(void) {
  tsg_model *v = ex1(0), *w = ex1(1);
  CHECK(v && w);
  if (!v || !w) return;
  tsg_modes_result rv, rw;
  char err[512] = "";
  CHECK_OK(tsg_modes(v, NULL, &rv, err, sizeof err));
  CHECK_OK(tsg_modes(w, NULL, &rw, err, sizeof err));
  double mb = 0.5, mA = 1000 * PI * 0.02 * 0.02 * 0.6952, ratio = sqrt((mb + mA) / mb);
  double L = 0; /* the bar length of the prism, exactly */
  {
    double xyz[18];
    tsg_model_get_nodes(v, xyz);
    L = sqrt(pow(xyz[9] - xyz[0], 2) + pow(xyz[10] - xyz[1], 2) + pow(xyz[11] - xyz[2], 2));
    mA = 1000 * PI * 0.02 * 0.02 * L;
    ratio = sqrt((mb + mA) / mb);
  }
  CHECK(rv.count == 6);
  CHECK(rw.count == rv.count);
  double worst = 0;
  for (int k = 0; k < rv.count && k < rw.count; k++) {
    double q = rv.modes[k].frequency_hz / rw.modes[k].frequency_hz;
    worst = fmax(worst, fabs(q / ratio - 1));
    CHECK_REL(q, ratio, 1e-6);
    CHECK(rv.modes[k].damping_ratio > 0); /* string dampers */
  }
  MEASURE("ex1 lowest vacuum f (Hz)", rv.modes[0].frequency_hz);
  MEASURE("ex1 lowest water f (Hz)", rw.modes[0].frequency_hz);
  MEASURE("ex1 highest vacuum f (Hz)", rv.modes[rv.count - 1].frequency_hz);
  MEASURE("ex1 worst |ratio/sqrt((mb+mA)/mb) - 1|", worst);
  MEASURE("ex1 lowest vacuum damping ratio", rv.modes[0].damping_ratio);
  tsg_modes_result_free(&rv);
  tsg_modes_result_free(&rw);
  tsg_model_destroy(&v);
  tsg_model_destroy(&w);
}

static void test_free_prism(void) {
  tsg_model *m = test_prism(3, 150, 15, 0);
  CHECK_OK(tsg_model_finalize(m));
  tsg_modes_result r;
  tsg_modes_options o = tsg_default_modes_options();
  o.at_given_state = 1;
  char err[512] = "";
  CHECK_OK(tsg_modes(m, &o, &r, err, sizeof err));
  CHECK(r.count + r.zero_count + r.unstable_count == 15); /* 5 per bar */
  CHECK(r.zero_count == 6);
  CHECK(r.unstable_count == 0);
  CHECK(r.residual < 1e-10);
  MEASURE("free prism zero modes", r.zero_count);
  MEASURE("free prism lowest f (Hz)", r.count ? r.modes[0].frequency_hz : 0);
  tsg_modes_result_free(&r);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_pendulum_vacuum);
  RUN(test_pendulum_fluid);
  RUN(test_ex1_ratio);
  RUN(test_free_prism);
  return TSG_TEST_DONE();
}
