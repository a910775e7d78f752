#include "tsg_test.h"
#include "tsgflow.h"
static void pendulum(void) {
  tsg_model *m;
  tsg_model_create(&m);
  double l = 1.0, th = 0.01, g = 9.81;
  double a[3] = {0, 0, 0}, b[3] = {l * sin(th), 0, -l * cos(th)};
  tsg_model_add_node(m, a, NULL);
  tsg_model_add_node(m, b, NULL);
  tsg_bar_def bar = tsg_default_bar();
  bar.nodes[0] = 1;
  bar.nodes[1] = 2;
  bar.mass = 1;
  tsg_model_add_bar(m, &bar);
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1;
  tsg_model_add_constraint(m, &c);
  double gv[3] = {0, 0, -g};
  tsg_model_set_gravity(m, gv);
  CHECK_OK(tsg_model_finalize(m));
  tsg_sim_options o = tsg_default_sim_options();
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.t_end = 20;
  tsg_sim *s;
  char err[256];
  CHECK_OK(tsg_sim_create(m, &o, &s, err, sizeof err));
  double T0 = 2 * 3.14159265358979 * sqrt(2 * l / (3 * g));
  double prev = 0, tprev = 0, xyz[6];
  int nz = 0;
  double tfirst = 0, tlast = 0;
  for (int k = 0; k <= 20000; k++) {
    double t = k * 0.001;
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, xyz, NULL);
    double x = xyz[3];
    if (k > 0 && prev > 0 && x <= 0) {
      double tc = tprev + (t - tprev) * prev / (prev - x);
      if (nz == 0) tfirst = tc;
      tlast = tc;
      nz++;
    }
    prev = x;
    tprev = t;
  }
  double T = (tlast - tfirst) / (nz - 1);
  MEASURE("pendulum period", T);
  MEASURE("analytic", T0);
  CHECK_REL(T, T0, 1e-3);
  tsg_stats st;
  tsg_sim_get_stats(s, &st);
  MEASURE("bar err", st.max_bar_length_error);
  MEASURE("steps", st.steps);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}
int main(void) {
  RUN(pendulum);
  return TSG_TEST_DONE();
}
