/* Point masses at bar ends (issue #10 §5), checked against closed forms that do not use
 * the code's mass algebra: the compound pendulum's period, a free bar turning about its
 * centre of mass, energy conservation, and the refusals. */
#include <string.h>

#include "tsg_test.h"
#include "tsgflow.h"

static tsg_model *load_text(const char *text) {
  tsg_model *m = NULL;
  char err[512] = "";
  tsg_status st =
      tsg_model_load_ex("payload.yaml", text, strlen(text), NULL, 0, &m, err, sizeof err);
  if (st) fprintf(stderr, "%s\n", err);
  return m;
}

/* Period of a bar pinned at node 1 with mass M at node 2, released at a small angle:
 * T = 2π √(I / (g (mb L/2 + M L))), I = mb L²/3 + M L². */
static double pendulum_period(const char *solver) {
  const double L = 1.2, mb = 0.7, M = 2.3, g = 9.81, th = 0.01;
  char text[1024];
  snprintf(text, sizeof text,
           "format: tsgflow/1\nnodes: [[0, 0, 0], [%.17g, 0, %.17g]]\n"
           "bars: [{nodes: [1, 2], mass: %g, diameter: 0.02}]\n"
           "masses: [{node: 2, mass: %g}]\n"
           "constraints: [{fix: 1}]\n"
           "gravity: [0, 0, -%g]\n"
           "simulation: {t_end: 12, rtol: 1e-10, atol: 1e-12, solver: %s}\n",
           L * sin(th), -L * cos(th), mb, M, g, solver);
  tsg_model *m = load_text(text);
  CHECK(m != NULL);
  if (!m) return 0;
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  tsg_sim *s = NULL;
  char err[256];
  CHECK_OK(tsg_sim_create(m, &o, &s, err, sizeof err));
  double prev = 0, tprev = 0, xyz[6], tfirst = 0, tlast = 0;
  int nz = 0;
  for (int k = 0; k <= 12000 && s; k++) {
    double t = k * 0.001;
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, xyz, NULL);
    if (k > 0 && prev > 0 && xyz[3] <= 0) {
      double tc = tprev + (t - tprev) * prev / (prev - xyz[3]);
      if (nz++ == 0) tfirst = tc;
      tlast = tc;
    }
    prev = xyz[3];
    tprev = t;
  }
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
  double I = mb * L * L / 3 + M * L * L,
         T0 = 2 * 3.14159265358979 * sqrt(I / (g * (mb * L / 2 + M * L)));
  double T = (tlast - tfirst) / (nz - 1);
  MEASURE("compound pendulum period (s)", T);
  MEASURE("analytic (s)", T0);
  return T / T0;
}

static void test_compound_pendulum(void) {
  const char *solvers[] = {"sparse", "lu", "pi"};
  for (int k = 0; k < 3; k++)
    CHECK_REL(pendulum_period(solvers[k]), 1.0, 1e-4);
}

/* A free bar with unequal end masses, spinning and drifting in vacuum: its centre of mass
 * moves uniformly (not its geometric centre) and its energy is conserved. */
static void test_free_bar_centre_of_mass(void) {
  const double m1 = 0.5, m2 = 3.0, mb = 1.0;
  const char *text = "format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0]]\n"
                     "bars: [{nodes: [1, 2], mass: 1, diameter: 0.02}]\n"
                     "masses: [{node: 1, mass: 0.5}, {node: 2, mass: 3}]\n"
                     "initial_velocities: [[0.1, -2, 0.3], [0.1, 3, 0.3]]\n"
                     "simulation: {t_end: 5, rtol: 1e-11, atol: 1e-12}\n";
  tsg_model *m = load_text(text);
  CHECK(m != NULL);
  if (!m) return;
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  tsg_sim *s = NULL;
  char err[256];
  CHECK_OK(tsg_sim_create(m, &o, &s, err, sizeof err));
  tsg_energy e0, e1;
  tsg_sim_get_energy(s, &e0);
  const double mt = mb + m1 + m2, w1 = (m1 + 0.5 * mb) / mt, w2 = (m2 + 0.5 * mb) / mt;
  double x0[6], v0[6], worst = 0;
  tsg_sim_get_state(s, x0, v0);
  for (int k = 1; k <= 50; k++) {
    double t = 0.1 * k, x[6];
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, x, NULL);
    for (int c = 0; c < 3; c++) {
      double com = w1 * x[c] + w2 * x[3 + c], com0 = w1 * x0[c] + w2 * x0[3 + c];
      double vcm = w1 * v0[c] + w2 * v0[3 + c];
      worst = fmax(worst, fabs(com - (com0 + vcm * t)));
    }
  }
  tsg_sim_get_energy(s, &e1);
  MEASURE("centre-of-mass drift from uniform motion (m)", worst);
  MEASURE("kinetic energy (J)", e0.kinetic);
  MEASURE("relative energy change", (e1.total - e0.total) / e0.total);
  CHECK(worst < 1e-8);
  CHECK_REL(e1.total, e0.total, 1e-8);
  /* kinetic energy from the closed form: ½ Σ m v² at the ends, ½ mb (‖ṙ‖² + ‖ḃ‖²/12) */
  double ke = 0.5 * (m1 * (v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]) +
                     m2 * (v0[3] * v0[3] + v0[4] * v0[4] + v0[5] * v0[5]));
  double rd2 = 0, bd2 = 0;
  for (int c = 0; c < 3; c++) {
    double rd = 0.5 * (v0[c] + v0[3 + c]), bd = v0[3 + c] - v0[c];
    rd2 += rd * rd, bd2 += bd * bd;
  }
  ke += 0.5 * mb * (rd2 + bd2 / 12);
  CHECK_REL(e0.kinetic, ke, 1e-13);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void expect_refused(const char *text, const char *field, const char *what) {
  tsg_model *m = NULL;
  char err[512] = "";
  tsg_status st =
      tsg_model_load_ex("payload.yaml", text, strlen(text), NULL, 0, &m, err, sizeof err);
  CHECK(st == TSG_ERR_INPUT && !m);
  CHECK(strstr(err, "payload.yaml:") == err && strstr(err, what));
  if (!strstr(err, what)) fprintf(stderr, "got: %s (wanted %s, field %s)\n", err, what, field);
  tsg_model_destroy(&m);
}

static void test_refusals(void) {
  const char *base = "format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0], [0, 0, 1]]\n"
                     "bars: [{nodes: [1, 2], mass: 1, diameter: 0.02}]\n";
  char text[512];
  snprintf(text, sizeof text, "%smasses: [{node: 3, mass: 1}]\n", base);
  expect_refused(text, "node", "node 3 is on no bar");
  snprintf(text, sizeof text, "%smasses: [{node: 1, mass: -1}]\n", base);
  expect_refused(text, "mass", "mass must be a positive number");
  snprintf(text, sizeof text, "%smasses: [{node: 4, mass: 1}]\n", base);
  expect_refused(text, "node", "4");
  snprintf(text, sizeof text, "%smasses: [{node: 1, mass: 1, colour: red}]\n", base);
  expect_refused(text, "colour", "colour");
}

int main(void) {
  RUN(test_compound_pendulum);
  RUN(test_free_bar_centre_of_mass);
  RUN(test_refusals);
  return TSG_TEST_DONE();
}
