/* The fluid's energy books (issue #10 §6) and drag on strings (§4), against values computed
 * here from the states and the analytic formulas, not by the fluid code under test:
 * - ideal fluid: the reported fluid kinetic energy is ½ mA ‖vn‖² + ½ (mA l²/12) ‖ω‖², no
 *   dissipation, bars + fluid energy constant, the fluid's work is −ΔT_f;
 * - a bar in a current: the dissipation never decreases and stays >= 0 while the current
 *   does positive work on the bar;
 * - a string of diameter d across a uniform current gets cp ρ/2 l d U² (half at each end),
 *   a free surface is refused (not implemented). */
#include <string.h>

#include "tsg_test.h"
#include "tsgflow.h"

static const double PI = 3.14159265358979323846;

static tsg_model *one_bar(const double *x1, const double *x2, const double *v1, const double *v2,
                          const tsg_fluid_def *f) {
  tsg_model *m = NULL;
  tsg_model_create(&m);
  tsg_model_add_node(m, x1, NULL);
  tsg_model_add_node(m, x2, NULL);
  tsg_bar_def b = tsg_default_bar();
  b.nodes[0] = 1, b.nodes[1] = 2, b.mass = 0.5, b.diameter = 0.04;
  tsg_model_add_bar(m, &b);
  tsg_model_set_initial_velocity(m, 1, v1);
  tsg_model_set_initial_velocity(m, 2, v2);
  tsg_model_set_fluid(m, f);
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static void test_ideal_fluid_books(void) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1, f.c_pressure = 0, f.c_tangential = 0; /* crossflow, the default */
  const double L = 0.6, mA = 1000 * PI * 0.0004 * L;
  double x1[3] = {0, 0, 0}, x2[3] = {L, 0, 0}, v1[3] = {0.3, -0.5, 0.2}, v2[3] = {0.3, 0.7, -0.4};
  tsg_model *m = one_bar(x1, x2, v1, v2, &f);
  CHECK(m != NULL);
  if (!m) return;
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
  tsg_energy e0, e;
  tsg_sim_get_energy(s, &e0);
  /* by hand at t = 0: ṙ = (0.3, 0.1, −0.1), vn = (0, 0.1, −0.1), ḃ = (0, 1.2, −0.6) ⊥ b */
  double tf0 = 0.5 * mA * 0.02 + 0.5 * mA * L * L / 12.0 * (1.44 + 0.36) / (L * L);
  CHECK_REL(e0.fluid_kinetic, tf0, 1e-12);
  CHECK_OK(tsg_sim_advance(s, 2.0));
  tsg_sim_get_energy(s, &e);
  MEASURE("ideal fluid: bars + fluid energy change (J)",
          e.kinetic + e.fluid_kinetic - e0.kinetic - e0.fluid_kinetic);
  CHECK_NEAR(e.kinetic + e.fluid_kinetic, e0.kinetic + e0.fluid_kinetic, 1e-7 * e0.kinetic);
  CHECK_NEAR(e.work_fluid, -(e.fluid_kinetic - e0.fluid_kinetic), 1e-7 * e0.kinetic);
  CHECK(e.work_fluid_dissipation == 0.0);
  CHECK_NEAR(e.work_fluid_exchange, e.work_fluid, 1e-15);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void test_dissipation_in_a_current(void) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.velocity[1] = 2.0; /* across the bar */
  double x1[3] = {0, 0, 0}, x2[3] = {0.6, 0, 0}, z[3] = {0, 0, 0};
  tsg_model *m = one_bar(x1, x2, z, z, &f);
  CHECK(m != NULL);
  if (!m) return;
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
  double last = 0;
  int monotone = 1;
  tsg_energy e;
  for (int k = 1; k <= 20; k++) {
    CHECK_OK(tsg_sim_advance(s, 0.05 * k));
    tsg_sim_get_energy(s, &e);
    if (e.work_fluid_dissipation > last + 1e-12) monotone = 0;
    last = e.work_fluid_dissipation;
  }
  MEASURE("bar in a 2 m/s current: work of the fluid in 1 s (J)", e.work_fluid);
  MEASURE("bar in a 2 m/s current: dissipated by drag in 1 s (J)", -e.work_fluid_dissipation);
  CHECK(monotone);
  CHECK(e.work_fluid_dissipation < 0); /* the bar lags the current: drag dissipates */
  CHECK(e.work_fluid > 0);             /* while the current drives the bar */
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* Two free bars along x (the current's direction: no force on them at rest), joined at
 * their base nodes by a slack string along y of diameter d: the string's drag along x,
 * cp ρ/2 l d U², is shared by the two bars: each end node's bar accelerates along its axis
 * at F/(2 mb) (an axial force has no added mass and no moment). */
static double string_drag_accel(double *F) {
  const double U = 1.5, d = 0.003, l = 0.4, mb = 0.5;
  tsg_model *m = NULL;
  tsg_model_create(&m);
  double x[4][3] = {{0, 0, 0}, {0.6, 0, 0}, {0, l, 0}, {0.6, l, 0}};
  for (int k = 0; k < 4; k++)
    tsg_model_add_node(m, x[k], NULL);
  for (int i = 0; i < 2; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = 2 * i + 1, b.nodes[1] = 2 * i + 2, b.mass = mb, b.diameter = 0.04;
    tsg_model_add_bar(m, &b);
  }
  tsg_string_def s = tsg_default_string();
  s.nodes[0] = 1, s.nodes[1] = 3, s.rest_kind = TSG_REST_LENGTH, s.rest_value = 2 * l;
  s.diameter = d;
  tsg_model_add_string(m, &s);
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1, f.velocity[0] = U;
  tsg_model_set_fluid(m, &f);
  CHECK_OK(tsg_model_finalize(m));
  tsg_sim *sim = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &sim, NULL, 0));
  double acc[12] = {0};
  CHECK_OK(tsg_sim_get_accelerations(sim, acc));
  *F = 0.5 * 1000 * l * d * U * U; /* cp = 1 */
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&m);
  return acc[0] * 2 * mb; /* node 1 along x, times 2 mb: the string's whole drag */
}

static void test_string_drag(void) {
  double F, got = string_drag_accel(&F);
  MEASURE("string across a 1.5 m/s current: drag (N)", got);
  /* 1e-7: the bars' Taylor friction √(ρ µ d ‖vn‖) sees the rounding of vn = H v (~1e-16
     m/s) as ~1e-8 N */
  CHECK_REL(got, F, 1e-7);
  /* a wave whose still level is not the free surface's is refused, naming the field */
  tsg_model *m = NULL;
  tsg_model_create(&m);
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1, f.has_surface = 1, f.surface = 0;
  f.flow = TSG_FLOW_WAVE, f.wave_height = 0.1, f.wave_period = 2, f.wave_depth_z0 = 1;
  tsg_model_set_fluid(m, &f);
  double x1[3] = {0, 0, 0}, x2[3] = {1, 0, 0};
  tsg_model_add_node(m, x1, NULL);
  tsg_model_add_node(m, x2, NULL);
  tsg_bar_def b = tsg_default_bar();
  b.nodes[0] = 1, b.nodes[1] = 2;
  tsg_model_add_bar(m, &b);
  CHECK(tsg_model_finalize(m) == TSG_ERR_INPUT);
  const char *field = NULL;
  tsg_model_error_site(m, NULL, NULL, &field);
  CHECK(field && !strcmp(field, "surface"));
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_ideal_fluid_books);
  RUN(test_dissipation_in_a_current);
  RUN(test_string_drag);
  return TSG_TEST_DONE();
}
