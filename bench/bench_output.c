/* The cost of one output row against one right-hand side (issue #13 §2): a chain of B
 * free bars joined by strings (B = 30000 by default, 60000 nodes), one row of positions
 * and velocities written to results.h5 (chunked, shuffled, deflated, flushed) and to
 * trajectory.csv, against one evaluation of the accelerations (tsg_sim_get_accelerations,
 * the right-hand side without the integrator). Public API only.
 * Usage: bench_output [BARS] [DIR]   (DIR must exist; default ".") */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "tsgflow.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static tsg_model *chain(int B) {
  tsg_model *m = NULL;
  tsg_model_create(&m);
  for (int i = 0; i < B; i++) {
    double a[3] = {0.5 * i, 0, 0}, b[3] = {0.5 * i + 0.1, 0.05, 1};
    tsg_model_add_node(m, a, NULL);
    tsg_model_add_node(m, b, NULL);
    tsg_bar_def bar = tsg_default_bar();
    bar.nodes[0] = 2 * i + 1, bar.nodes[1] = 2 * i + 2;
    tsg_model_add_bar(m, &bar);
    if (i) {
      tsg_string_def s = tsg_default_string();
      s.nodes[0] = 2 * i, s.nodes[1] = 2 * i + 1;
      tsg_model_add_string(m, &s);
    }
  }
  double g[3] = {0, 0, -9.81};
  tsg_model_set_gravity(m, g);
  return tsg_model_finalize(m) ? NULL : m;
}

/* Seconds per row of @p format, over @p rows rows. */
static double time_rows(tsg_model *m, tsg_sim *sim, tsg_output_format format, const char *dir,
                        int rows) {
  tsg_output_options o = tsg_default_output_options();
  o.format = format;
  tsg_output *w = NULL;
  char err[512];
  if (tsg_output_open(m, &o, dir, NULL, &w, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    exit(1);
  }
  double t0 = now();
  for (int k = 0; k < rows; k++)
    if (tsg_output_write(w, sim)) exit(1);
  double dt = (now() - t0) / rows;
  tsg_output_close(&w);
  return dt;
}

int main(int argc, char **argv) {
  int B = argc > 1 ? atoi(argv[1]) : 30000;
  const char *dir = argc > 2 ? argv[2] : ".";
  tsg_model *m = chain(B);
  tsg_sim *sim = NULL;
  if (!m || tsg_sim_create(m, NULL, &sim, NULL, 0)) return 1;
  double *acc = malloc(sizeof(double) * 6 * (size_t)B);
  int reps = 20;
  tsg_sim_get_accelerations(sim, acc); /* warm up */
  double t0 = now();
  for (int k = 0; k < reps; k++)
    tsg_sim_get_accelerations(sim, acc);
  double rhs = (now() - t0) / reps;
  double *xyz = malloc(sizeof(double) * 6 * (size_t)B),
         *vel = malloc(sizeof(double) * 6 * (size_t)B);
  t0 = now();
  for (int k = 0; k < reps; k++)
    tsg_sim_get_state(sim, xyz, vel);
  double state = (now() - t0) / reps;
  double h5 = time_rows(m, sim, TSG_FORMAT_HDF5, dir, reps);
  double csv = time_rows(m, sim, TSG_FORMAT_CSV, dir, 5);
  printf("bars %d, nodes %d: rhs %.2f ms; reading the state %.2f ms; HDF5 row %.2f ms (%.2f rhs), "
         "CSV row %.2f ms (%.2f rhs), both including the state\n",
         B, 2 * B, 1e3 * rhs, 1e3 * state, 1e3 * h5, h5 / rhs, 1e3 * csv, csv / rhs);
  free(xyz);
  free(vel);
  free(acc);
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&m);
  return 0;
}
