/* Issue #11 (H9), through the public API: out-of-range enums are refused by
 * tsg_model_finalize() naming the field; a velocity for node INT_MIN is refused without
 * overflow; the pi solver refuses a constraint redundant with a bar length as lu and
 * sparse do; extreme masses name the bar and the field. */
#include "tsg_test.h"
#include "tsgflow.h"

#include <limits.h>
#include <string.h>

/* One 1 m bar along x, node 1 fixed; `fix2x` also fixes x of node 2 (redundant with
   the bar length). */
static tsg_model *bar_model(int fix2x, double mass2) {
  tsg_model *m = NULL;
  tsg_model_create(&m);
  const double x[3][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  for (int i = 0; i < 3; i++)
    tsg_model_add_node(m, x[i], NULL);
  tsg_bar_def b = tsg_default_bar();
  b.nodes[0] = 1;
  b.nodes[1] = 2;
  b.mass = 1;
  b.diameter = 0.02;
  tsg_model_add_bar(m, &b);
  b.nodes[0] = 2;
  b.nodes[1] = 3;
  b.mass = mass2;
  tsg_model_add_bar(m, &b);
  tsg_constraint_def c = tsg_default_constraint();
  c.kind = TSG_FIX;
  c.nodes[0] = 1;
  tsg_model_add_constraint(m, &c);
  if (fix2x) {
    c.nodes[0] = 2;
    c.axes = TSG_AXIS_X;
    tsg_model_add_constraint(m, &c);
  }
  return m;
}

static void check_site(tsg_model *m, tsg_item_kind kind, int index, const char *field) {
  tsg_item_kind k;
  int i;
  const char *f;
  tsg_model_error_site(m, &k, &i, &f);
  CHECK(k == kind && i == index && !strcmp(f, field));
  if (!(k == kind && i == index && !strcmp(f, field)))
    fprintf(stderr, "  site %d %d '%s': %s\n", (int)k, i, f, tsg_model_error(m));
}

static void enums_refused(void) {
  const int bad[] = {3, -1, 1000};
  for (int j = 0; j < 3; j++) {
    tsg_model *m = bar_model(0, 1);
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = 1;
    s.nodes[1] = 3;
    s.stiffness = 100;
    s.rest_kind = (tsg_rest_kind)bad[j];
    s.rest_value = 0.5;
    tsg_model_add_string(m, &s);
    CHECK(tsg_model_finalize(m) == TSG_ERR_INPUT);
    check_site(m, TSG_ITEM_STRING, 0, "rest_kind");
    CHECK(strstr(tsg_model_error(m), "string 1: rest_kind") != NULL);
    tsg_model_destroy(&m);

    m = bar_model(0, 1);
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    f.flow = (tsg_flow_kind)bad[j];
    tsg_model_set_fluid(m, &f);
    CHECK(tsg_model_finalize(m) == TSG_ERR_INPUT);
    check_site(m, TSG_ITEM_FLUID, 0, "flow");
    tsg_model_destroy(&m);
  }
}

static void velocity_node_int_min(void) {
  tsg_model *m = bar_model(0, 1);
  const double v[3] = {0, 0, 1};
  const int nodes[] = {INT_MIN, -1, 0, 4, INT_MAX};
  for (int j = 0; j < 5; j++) {
    CHECK(tsg_model_set_initial_velocity(m, nodes[j], v) == TSG_ERR_INPUT);
    tsg_item_kind k;
    int i;
    tsg_model_error_site(m, &k, &i, NULL);
    CHECK(k == TSG_ITEM_VELOCITY && i == (nodes[j] >= 1 ? nodes[j] - 1 : -1));
  }
  CHECK_OK(tsg_model_finalize(m));
  tsg_model_destroy(&m);
}

/* every dense and sparse solver refuses the redundant fix as singular at t = 0 */
static void pi_refuses_redundant(void) {
  const tsg_solver solvers[] = {TSG_SOLVER_LU, TSG_SOLVER_PI, TSG_SOLVER_SPARSE};
  for (int redundant = 0; redundant < 2; redundant++)
    for (int j = 0; j < 3; j++) {
      tsg_model *m = bar_model(redundant, 1);
      CHECK_OK(tsg_model_finalize(m));
      tsg_sim_options o = tsg_default_sim_options();
      o.solver = solvers[j];
      o.t_end = 0.01;
      tsg_sim *s = NULL;
      tsg_status st = tsg_sim_create(m, &o, &s, NULL, 0);
      CHECK(st == (redundant ? TSG_ERR_SINGULAR : TSG_OK));
      if (st != (redundant ? TSG_ERR_SINGULAR : TSG_OK))
        fprintf(stderr, "  solver %d redundant %d: status %d\n", (int)solvers[j], redundant,
                (int)st);
      tsg_sim_destroy(&s);
      tsg_model_destroy(&m);
    }
}

static void extreme_masses(void) {
  tsg_model *m = bar_model(0, 1e-300);
  CHECK(tsg_model_finalize(m) == TSG_ERR_INPUT);
  check_site(m, TSG_ITEM_BAR, 1, "mass");
  CHECK(strstr(tsg_model_error(m), "bar 2: mass 1e-300 kg is 1e+300 times smaller") != NULL);
  tsg_model_destroy(&m);
  m = bar_model(0, 1e-11); /* ratio 1e11: within the limit */
  CHECK_OK(tsg_model_finalize(m));
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(enums_refused);
  RUN(velocity_node_int_min);
  RUN(pi_refuses_redundant);
  RUN(extreme_masses);
  return TSG_TEST_DONE();
}
