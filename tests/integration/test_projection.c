/* Drift of the bar lengths with and without projection after each step, the landing of
 * the paper's Ex. 3 without fluid (the hardest of its runs for the drift). */
#include "tsg_test.h"
#include "tsgflow.h"

static double landing_drift(int project, double rtol, long *steps) {
  tsg_model *m = NULL;
  char err[512];
  CHECK_OK(
      tsg_model_load(TSG_SOURCE_DIR "/tests/cli/data/prism_landing.yaml", &m, err, sizeof err));
  if (!m) return INFINITY;
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  o.rtol = rtol;
  o.atol = 1e-10;
  o.project = project;
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, &o, &s, err, sizeof err));
  for (int k = 1; k <= 250 && s; k++)
    CHECK_OK(tsg_sim_advance(s, 0.01 * k));
  tsg_stats st = {0};
  if (s) tsg_sim_get_stats(s, &st);
  *steps = st.steps;
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
  return st.max_bar_length_error;
}

static void projection_reduces_drift(void) {
  long n0, n1;
  double free_drift = landing_drift(0, 1e-6, &n0);
  double proj_drift = landing_drift(1, 1e-6, &n1);
  MEASURE("landing 2.5 s rtol 1e-6: bar drift without projection (m)", free_drift);
  MEASURE("landing 2.5 s rtol 1e-6: bar drift with projection (m)", proj_drift);
  MEASURE("steps without / with", (double)n0 / (double)n1);
  CHECK(free_drift > 1e-7); /* the drift is real at this tolerance */
  CHECK(proj_drift < 1e-8); /* and projection removes it */
  CHECK(proj_drift < 0.01 * free_drift);
}

int main(void) {
  RUN(projection_reduces_drift);
  return TSG_TEST_DONE();
}
