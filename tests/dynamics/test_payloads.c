/* Point masses at bar ends (issue #10 §5), checked against closed forms that do not use
 * the code's mass algebra: the compound pendulum's period, a free bar turning about its
 * centre of mass, energy conservation, and the refusals. */
#include <string.h>

#include "tsg_model_text.h"
#include "tsg_test.h"
#include "tsgflow.h"
#include "tsgflow_statics.h"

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
  tsg_model *m = tsgt_load(text);
  if (!m) return 0;
  tsg_sim *s = tsgt_sim(m);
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
  tsg_model *m = tsgt_load(text);
  if (!m) return;
  tsg_sim *s = tsgt_sim(m);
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

/* A particle (a node on no bar, with a mass) hung by a string of stiffness k from the fixed
 * end of a bar standing upright: it settles m g/k below the string's rest length and bobs with the
 * period 2π√(m/k) (started 4 cm from there, less than the static stretch: the string stays taut),
 * whatever the solver; its energy is kept. */
static const char *hung_particle = "format: tsgflow/1\n"
                                   "nodes: [[0, 0, 0], [0, 0, 1], [0, 0, -1.1]]\n"
                                   "bars: [{nodes: [1, 2], mass: 1, diameter: 0.02}]\n"
                                   "strings: [{nodes: [1, 3], stiffness: 400, rest_length: 1}]\n"
                                   "masses: [{node: 3, mass: 2.5}]\n"
                                   "constraints: [{fix: 1}, {fix: 2, axes: [x, y]}]\n"
                                   "gravity: [0, 0, -9.81]\n";

static double particle_period(const char *solver, double *centre, double *energy_change) {
  char text[1024];
  snprintf(text, sizeof text, "%ssimulation: {t_end: 10, rtol: 1e-10, atol: 1e-12, solver: %s}\n",
           hung_particle, solver);
  tsg_model *m = tsgt_load(text);
  if (!m) return 0;
  tsg_sim *s = tsgt_sim(m);
  const double zeq = -1.0 - 2.5 * 9.81 / 400;
  double x[9], prev = 0, tprev = 0, tfirst = 0, tlast = 0, zmin = 1e9, zmax = -1e9;
  int nz = 0;
  tsg_energy e0, e1;
  tsg_sim_get_energy(s, &e0);
  for (int k = 1; k <= 10000 && s; k++) {
    double t = k * 1e-3;
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, x, NULL);
    double y = x[8] - zeq;
    zmin = fmin(zmin, y), zmax = fmax(zmax, y);
    if (k > 1 && prev < 0 && y >= 0) {
      double tc = tprev + (t - tprev) * (-prev) / (y - prev);
      if (nz++ == 0) tfirst = tc;
      tlast = tc;
    }
    prev = y, tprev = t;
  }
  tsg_sim_get_energy(s, &e1);
  *centre = 0.5 * (zmin + zmax);
  *energy_change = e1.total - e0.total;
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
  return (tlast - tfirst) / (nz - 1);
}

static void test_particle_on_a_string(void) {
  const char *solvers[] = {"sparse", "lu", "pi"};
  const double T0 = 2 * 3.14159265358979 * sqrt(2.5 / 400);
  for (int k = 0; k < 3; k++) {
    double centre = 1, de = 1, T = particle_period(solvers[k], &centre, &de);
    MEASURE("particle on a string: period (s)", T);
    MEASURE("analytic 2 pi sqrt(m/k) (s)", T0);
    MEASURE("oscillation centre - (l0 + m g/k) (m)", centre);
    MEASURE("energy change (J)", de);
    CHECK_REL(T, T0, 1e-6);
    CHECK_NEAR(centre, 0.0, 1e-7);
    CHECK_NEAR(de, 0.0, 1e-7);
  }
}

/* The same by statics: equilibrium m g/k below the rest length, one mode at √(k/m)/2π
 * along the string (the two swinging ones at √(g/l)/2π with l the string's length). */
static void test_particle_statics(void) {
  tsg_model *m = tsgt_load(hung_particle);
  if (!m) return;
  tsg_modes_result r;
  if (!tsgt_modes(m, &r)) {
    const double stretch = 2.5 * 9.81 / 400, l = 1.0 + stretch, PI = 3.14159265358979;
    MEASURE("statics: particle z + l0 + m g/k (m)", r.xyz[8] + l);
    CHECK_NEAR(r.xyz[8], -l, 1e-9);
    CHECK(r.count == 3);
    if (r.count == 3) {
      MEASURE("statics: pendulum modes (Hz)", r.modes[0].frequency_hz);
      MEASURE("statics: bobbing mode (Hz)", r.modes[2].frequency_hz);
      CHECK_REL(r.modes[0].frequency_hz, sqrt(9.81 / l) / (2 * PI), 1e-6);
      CHECK_REL(r.modes[1].frequency_hz, sqrt(9.81 / l) / (2 * PI), 1e-6);
      CHECK_REL(r.modes[2].frequency_hz, sqrt(400 / 2.5) / (2 * PI), 1e-6);
    }
    tsg_modes_result_free(&r);
  }
  tsg_model_destroy(&m);
}

/* A buoy (a particle with a sphere) moored under water by a string to a fixed bar: the
 * string holds its net buoyancy (ρ V − m) g, so it stretches by that over k (string damping
 * settles it; the anchor bar hangs below node 1, its other end held in x and y). */
static void test_moored_buoy(void) {
  const double d = 0.4, mass = 10, rho = 1000, k = 2000, PI = 3.14159265358979;
  const double V = PI * d * d * d / 6, net = (rho * V - mass) * 9.81;
  char text[1024];
  snprintf(text, sizeof text,
           "format: tsgflow/1\n"
           "nodes: [[0, 0, -10], [0, 0, -11], [0, 0, -8]]\n"
           "bars: [{nodes: [1, 2], mass: 1, diameter: 0.02}]\n"
           "strings: [{nodes: [1, 3], stiffness: %g, rest_length: 2, damping: 50}]\n"
           "masses: [{node: 3, mass: %g, diameter: %g}]\n"
           "constraints: [{fix: 1}, {fix: 2, axes: [x, y]}]\n"
           "gravity: [0, 0, -9.81]\n"
           "fluid: {density: %g, buoyancy: true}\n"
           "simulation: {t_end: 30, rtol: 1e-10, atol: 1e-12}\n",
           k, mass, d, rho);
  tsg_model *m = tsgt_load(text);
  if (!m) return;
  tsg_sim *s = tsgt_sim(m);
  CHECK_OK(tsg_sim_advance(s, 30));
  double x[9];
  tsg_sim_get_state(s, x, NULL);
  MEASURE("moored buoy: stretch (m)", x[8] + 8);
  MEASURE("analytic (rho V - m) g/k (m)", net / k);
  CHECK_REL(x[8] + 8, net / k, 1e-6);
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
  expect_refused(base, "", "node 3 is on no bar and has no mass");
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
  RUN(test_particle_on_a_string);
  RUN(test_particle_statics);
  RUN(test_moored_buoy);
  RUN(test_refusals);
  return TSG_TEST_DONE();
}
