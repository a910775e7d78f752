/* Ground friction (ground.friction µ, ground.slip_velocity v_s; docs/physics.md): a bar
 * sliding on the ground stops after v0²/(2 µ g); a prism under a horizontal load below
 * µ N creeps no faster than the regularisation's v_s F/(µ N); the friction's work is in
 * the energy audit (work_ground) and never positive. */
#include "forces/prism_model.h"
#include "tsg_test.h"
#include "tsgflow.h"

static const double G = 9.81;

/* A bar along y lying on the ground at its static depth, launched along x at v0. */
static tsg_model *sliding_bar(double mu, double v0, double vs) {
  const double mb = 1.0, L = 0.6;
  tsg_ground_def gr = tsg_default_ground();
  gr.enabled = 1;
  gr.friction = mu;
  gr.slip_velocity = vs;
  double z = -0.5 * mb * G / gr.stiffness; /* each end carries half the weight */
  tsg_model *m = NULL;
  tsg_model_create(&m);
  double x1[3] = {0, 0, z}, x2[3] = {0, L, z}, v[3] = {v0, 0, 0}, g[3] = {0, 0, -G};
  tsg_model_add_node(m, x1, NULL);
  tsg_model_add_node(m, x2, NULL);
  tsg_bar_def b = tsg_default_bar();
  b.nodes[0] = 1, b.nodes[1] = 2, b.mass = mb, b.diameter = 0.02;
  tsg_model_add_bar(m, &b);
  tsg_model_set_initial_velocity(m, 1, v);
  tsg_model_set_initial_velocity(m, 2, v);
  tsg_model_set_gravity(m, g);
  tsg_model_set_ground(m, &gr);
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static void test_sliding_bar_stops(void) {
  const double mu = 0.4, v0 = 2.0, vs = 1e-3;
  tsg_model *m = sliding_bar(mu, v0, vs);
  CHECK(m != NULL);
  if (!m) return;
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = 1.0;
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, &o, &s, NULL, 0));
  tsg_energy e0, e;
  tsg_sim_get_energy(s, &e0);
  double xyz[6], vel[6], wmax = -INFINITY;
  for (int k = 1; k <= 100; k++) {
    CHECK_OK(tsg_sim_advance(s, 0.01 * k));
    tsg_sim_get_energy(s, &e);
    wmax = fmax(wmax, e.work_ground - e0.work_ground);
  }
  tsg_sim_get_state(s, xyz, vel);
  double dist = 0.5 * (xyz[0] + xyz[3]), expect = v0 * v0 / (2 * mu * G);
  MEASURE("sliding bar: stop distance (m)", dist);
  MEASURE("sliding bar: v0²/(2 µ g) (m)", expect);
  CHECK_REL(dist, expect, 0.01);
  CHECK(fabs(vel[0]) < 1e-3 && fabs(vel[3]) < 1e-3);
  /* the audit: the kinetic energy went into the ground's work, which only dissipates */
  double balance = e.total - e.work_damping - e.work_fluid - e.work_ground - e.work_friction;
  double balance0 = e0.total - e0.work_damping - e0.work_fluid - e0.work_ground - e0.work_friction;
  MEASURE("sliding bar: energy balance error (J)", balance - balance0);
  CHECK_NEAR(balance, balance0, 1e-5 * e0.kinetic);
  CHECK(wmax <= 1e-12);
  CHECK_NEAR(e.work_ground - e0.work_ground, -0.5 * 1.0 * v0 * v0, 0.01 * 0.5 * v0 * v0);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* The paper's prism standing on the ground under gravity, a horizontal load F at a top node
 * well below µ N: after settling, the bottom nodes creep at most at v_s F/(µ N). */
static void test_no_creep_below_mu_n(void) {
  const double mu = 0.5, vs = 1e-3, F = 1.0;
  tsg_model *m = test_prism(0.0, 0.1);
  double g[3] = {0, 0, -G};
  tsg_model_set_gravity(m, g);
  tsg_ground_def gr = tsg_default_ground();
  gr.enabled = 1;
  gr.friction = mu;
  gr.slip_velocity = vs;
  tsg_model_set_ground(m, &gr);
  double load[3] = {F, 0, 0};
  tsg_model_add_load(m, 4, load);
  CHECK_OK(tsg_model_finalize(m));
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = 4.0;
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, &o, &s, NULL, 0));
  double xyz[18], x_a = 0, x_b = 0;
  const double N = 3 * 0.5 * G, v_creep = vs * F / (mu * N);
  CHECK_OK(tsg_sim_advance(s, 2.0));
  tsg_sim_get_state(s, xyz, NULL);
  for (int i = 0; i < 3; i++)
    x_a += xyz[3 * i] / 3;
  CHECK_OK(tsg_sim_advance(s, 4.0));
  tsg_sim_get_state(s, xyz, NULL);
  for (int i = 0; i < 3; i++)
    x_b += xyz[3 * i] / 3;
  MEASURE("prism under F < µN: bottom creep speed (m/s)", (x_b - x_a) / 2.0);
  MEASURE("regularisation bound v_s F/(µ N) (m/s)", v_creep);
  CHECK(x_b - x_a >= 0);
  CHECK(x_b - x_a <= 1.05 * v_creep * 2.0);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* Without friction the same load slides the prism away: the bound above is not vacuous. */
static void test_frictionless_slides(void) {
  tsg_model *m = test_prism(0.0, 0.1);
  double g[3] = {0, 0, -G};
  tsg_model_set_gravity(m, g);
  tsg_ground_def gr = tsg_default_ground();
  gr.enabled = 1;
  tsg_model_set_ground(m, &gr);
  double load[3] = {1.0, 0, 0};
  tsg_model_add_load(m, 4, load);
  CHECK_OK(tsg_model_finalize(m));
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
  double xyz[18];
  CHECK_OK(tsg_sim_advance(s, 1.0));
  tsg_sim_get_state(s, xyz, NULL);
  double x = (xyz[0] + xyz[3] + xyz[6]) / 3 - (0.25 - 0.125 - 0.125) / 3;
  MEASURE("frictionless prism: bottom drift in 1 s (m)", x);
  CHECK(x > 0.1); /* F t²/(2 m) = 1/3 m */
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_sliding_bar_stops);
  RUN(test_no_creep_below_mu_n);
  RUN(test_frictionless_slides);
  return TSG_TEST_DONE();
}
