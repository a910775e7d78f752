/* Event storms (events.c): a 300-bar grid of prisms whose strings slacken and tighten
 * under the benchmark's loads meets more string switches than dp45 takes steps. With the
 * grace set to 0 the string roots rest whenever the located events exceed one per
 * TSGI_STORM_RATIO steps that ended on no root: the rule holds, the run costs fewer right-hand
 * sides than one that locates every switch, it stays within the tolerance's reach of a tight
 * reference, and a run resumed from a checkpoint taken in the storm ends bit for bit where the
 * uninterrupted one does. */
#include <limits.h>
#include <stdio.h>
#include <unistd.h>

#include "../../bench/bench_common.h"
#include "integration/integrate_impl.h"
#include "tsg_test.h"

#define T_END 0.1

static tsg_model *storm_grid(void) {
  tsg_model *m = bench_model("grid", 300, 1);
  if (!m) return NULL;
  bench_add_loads(m);
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

/* Run @p m to t, the final node positions into xyz, the statistics into st. */
static int run(const tsg_model *m, double rtol, long grace, double t, double *xyz, tsg_stats *st) {
  const long grace0 = tsgi_event_grace;
  tsg_sim_options o = tsg_default_sim_options();
  o.method = TSG_METHOD_DP45;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  tsgi_event_grace = grace;
  tsg_sim *s = NULL;
  char err[256] = "";
  tsg_status rc = tsg_sim_create(m, &o, &s, err, sizeof err);
  CHECK_OK(rc);
  if (rc) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  rc = tsg_sim_advance(s, t);
  CHECK_OK(rc);
  if (!rc) rc = tsg_sim_get_state(s, xyz, NULL);
  tsg_sim_get_stats(s, st);
  tsg_sim_destroy(&s);
  tsgi_event_grace = grace0;
  return rc ? -1 : 0;
}

static double max_dist(const double *a, const double *b, int nodes) {
  double e = 0;
  for (int k = 0; k < 3 * nodes; k++)
    e = fmax(e, fabs(a[k] - b[k]));
  return e;
}

static void storm_rule_and_accuracy(void) {
  tsg_model *m = storm_grid();
  CHECK(m != NULL);
  if (!m) return;
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  const int nn = info.nodes;
  double *ref = calloc(3 * (size_t)nn, sizeof(double)),
         *all = calloc(3 * (size_t)nn, sizeof(double));
  double *storm = calloc(3 * (size_t)nn, sizeof(double));
  tsg_stats sr, sa, ss;
  if (ref && all && storm && !run(m, 1e-10, LONG_MAX, T_END, ref, &sr) &&
      !run(m, 1e-6, LONG_MAX, T_END, all, &sa) && !run(m, 1e-6, 0, T_END, storm, &ss)) {
    MEASURE("every switch located: events", (double)sa.events);
    MEASURE("every switch located: steps", (double)sa.steps);
    MEASURE("every switch located: right-hand sides", (double)sa.rhs_evals);
    MEASURE("storm rule: events", (double)ss.events);
    MEASURE("storm rule: steps", (double)ss.steps);
    MEASURE("storm rule: right-hand sides", (double)ss.rhs_evals);
    MEASURE("storm rule: steps with the string roots resting", (double)ss.storm_steps);
    CHECK(sa.events > sa.steps - sa.events); /* a storm indeed */
    CHECK(sa.storm_steps == 0 && ss.storm_steps > 0);
    CHECK((double)ss.events <= (double)(ss.steps - ss.events) / TSGI_STORM_RATIO + 1);
    CHECK(ss.rhs_evals < sa.rhs_evals);
    const double ea = max_dist(all, ref, nn), es = max_dist(storm, ref, nn);
    MEASURE("every switch located: max node error at 0.1 s (m)", ea);
    MEASURE("storm rule: max node error at 0.1 s (m)", es);
    CHECK(ea < 1e-5);
    CHECK(es < 1e-5);
  }
  free(ref);
  free(all);
  free(storm);
  tsg_model_destroy(&m);
}

static void storm_checkpoint(void) {
  tsg_model *m = storm_grid();
  CHECK(m != NULL);
  if (!m) return;
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  const size_t n3 = 3 * (size_t)info.nodes;
  double *a = calloc(n3, sizeof(double)), *b = calloc(n3, sizeof(double));
  char path[64];
  snprintf(path, sizeof path, "storm-%ld.ckpt", (long)getpid());
  tsg_sim_options o = tsg_default_sim_options();
  o.rtol = 1e-6;
  o.atol = 1e-8;
  const long grace0 = tsgi_event_grace;
  tsgi_event_grace = 0;
  tsg_sim *s1 = NULL, *s2 = NULL;
  CHECK_OK(tsg_sim_create(m, &o, &s1, NULL, 0));
  CHECK_OK(tsg_sim_create(m, &o, &s2, NULL, 0));
  if (s1 && s2 && a && b) {
    CHECK_OK(tsg_sim_advance(s1, 0.5 * T_END));
    CHECK(s1->ev_strings_off || s1->events > 0);
    CHECK_OK(tsg_sim_save(s1, path));
    CHECK_OK(tsg_sim_advance(s1, T_END));
    CHECK_OK(tsg_sim_restore(s2, path));
    CHECK_OK(tsg_sim_advance(s2, T_END));
    tsg_sim_get_state(s1, a, NULL);
    tsg_sim_get_state(s2, b, NULL);
    MEASURE("resumed in the storm: max node difference (m)", max_dist(a, b, info.nodes));
    CHECK(memcmp(a, b, sizeof(double) * n3) == 0);
  }
  tsgi_event_grace = grace0;
  remove(path);
  tsg_sim_destroy(&s1);
  tsg_sim_destroy(&s2);
  free(a);
  free(b);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(storm_rule_and_accuracy);
  RUN(storm_checkpoint);
  return TSG_TEST_DONE();
}
