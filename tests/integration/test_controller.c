/* Actuated strings: a controller that sets rest lengths from time and state, and step
 * changes of the rest lengths. */
#include <string.h>

#include "tsg_test.h"
#include "tsgflow.h"

static tsg_model *load_prism(void) {
  tsg_model *m = NULL;
  char err[512];
  CHECK_OK(tsg_model_load(TSG_SOURCE_DIR "/tests/cli/data/prism_water.yaml", &m, err, sizeof err));
  return m;
}

static int identity(double t, const double *xyz, const double *vel, double *l0, void *u) {
  (void)t, (void)xyz, (void)vel, (void)l0, (void)u;
  return 0;
}

typedef struct {
  double base; /* rest length of string 7 at t = 0 */
  double stop_at;
} wave_ctl;

/* string 7's rest length breathes by 0.1 % at 2 Hz */
static int breathe(double t, const double *xyz, const double *vel, double *l0, void *u) {
  const wave_ctl *c = u;
  (void)xyz, (void)vel;
  if (c->stop_at > 0 && t > c->stop_at) return -1;
  l0[6] = c->base * (1.0 + 1e-3 * sin(4.0 * 3.14159265358979 * t));
  return 0;
}

static void run_to(tsg_sim *s, double t_end, double *xyz) {
  for (int k = 1; k <= 50; k++)
    CHECK_OK(tsg_sim_advance(s, t_end * k / 50.0));
  tsg_sim_get_state(s, xyz, NULL);
}

static void identity_controller_changes_nothing(void) {
  tsg_model *m = load_prism();
  tsg_sim *a = NULL, *b = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &a, NULL, 0));
  CHECK_OK(tsg_sim_create(m, NULL, &b, NULL, 0));
  CHECK_OK(tsg_sim_set_controller(b, identity, NULL));
  double xa[18], xb[18];
  run_to(a, 0.5, xa);
  run_to(b, 0.5, xb);
  CHECK(memcmp(xa, xb, sizeof xa) == 0);
  tsg_sim_destroy(&a);
  tsg_sim_destroy(&b);
  tsg_model_destroy(&m);
}

static void breathing_string(void) {
  tsg_model *m = load_prism();
  double l0[9];
  tsg_model_get_rest_lengths(m, l0);
  wave_ctl c = {l0[6], -1};
  tsg_sim *s = NULL, *free_run = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
  CHECK_OK(tsg_sim_create(m, NULL, &free_run, NULL, 0));
  CHECK_OK(tsg_sim_set_controller(s, breathe, &c));
  double worst = 0, moved = 0;
  for (int k = 1; k <= 40; k++) {
    double t = 0.01 * k, xyz[18], vel[18], ten[9], x0[18];
    CHECK_OK(tsg_sim_advance(s, t));
    CHECK_OK(tsg_sim_advance(free_run, t));
    tsg_sim_get_state(s, xyz, vel);
    tsg_sim_get_state(free_run, x0, NULL);
    tsg_sim_get_tensions(s, ten);
    /* string 7 joins nodes 1 and 6: k (l − l0(t)) + µ l̇ while taut */
    double d[3], dv[3];
    for (int j = 0; j < 3; j++) {
      d[j] = xyz[15 + j] - xyz[j];
      dv[j] = vel[15 + j] - vel[j];
    }
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double ldot = (d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2]) / l;
    double lt = c.base * (1.0 + 1e-3 * sin(4.0 * 3.14159265358979 * t));
    double expect = 2000.0 * (l - lt) + 0.1 * ldot;
    worst = fmax(worst, fabs(ten[6] - (expect > 0 ? expect : 0)));
    moved = fmax(moved, fabs(xyz[17] - x0[17]));
  }
  MEASURE("actuated string: |T - (k (l - l0(t)) + mu ldot)| (N)", worst);
  MEASURE("actuated string: node 6 z, actuated minus free run (m)", moved);
  CHECK(worst < 1e-9);
  CHECK(moved > 1e-5); /* the actuation moves the structure */
  tsg_sim_destroy(&s);
  tsg_sim_destroy(&free_run);
  tsg_model_destroy(&m);
}

static void controller_stops_the_run(void) {
  tsg_model *m = load_prism();
  double l0[9];
  tsg_model_get_rest_lengths(m, l0);
  wave_ctl c = {l0[6], 0.05};
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
  tsg_sim_set_controller(s, breathe, &c);
  CHECK(tsg_sim_advance(s, 0.2) == TSG_ERR_SOLVER);
  CHECK(strstr(tsg_sim_error(s), "controller stopped the run") != NULL);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void step_change(void) {
  tsg_model *m = load_prism();
  double l0[9], l1[9], got[9];
  tsg_model_get_rest_lengths(m, l0);
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
  CHECK_OK(tsg_sim_advance(s, 0.1));
  memcpy(l1, l0, sizeof l0);
  for (int k = 6; k < 9; k++)
    l1[k] = l0[k] * (1.0 - 15.0 / 2000.0) / (1.0 - 8.660254037844387 / 2000.0);
  CHECK_OK(tsg_sim_set_rest_lengths(s, l1));
  tsg_sim_get_rest_lengths(s, got);
  CHECK(memcmp(got, l1, sizeof l1) == 0);
  CHECK_OK(tsg_sim_advance(s, 0.3));
  l1[0] = -1;
  CHECK(tsg_sim_set_rest_lengths(s, l1) == TSG_ERR_ARG);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(identity_controller_changes_nothing);
  RUN(breathing_string);
  RUN(controller_stops_the_run);
  RUN(step_change);
  return TSG_TEST_DONE();
}
