/* The reference for the Python controller test (test_tsgflow.py): the same controller
 * written in C, run through the public API only. Usage: ctl_reference MODEL T_END DT;
 * prints one row per output time "t x1 y1 z1 ... vxN vyN vzN" with 17 digits.
 * The controller: the rest lengths of strings 7, 8, 9 (the prism's verticals) are
 * l0 (1 − 0.004 (1 − cos(2π t))), shortened only so that they stay taut; the others keep
 * theirs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tsgflow.h"

typedef struct {
  const double *l0;
  int strings;
} ctl_data;

static int gait(double t, const double *xyz, const double *vel, double *rest, void *user) {
  const ctl_data *c = user;
  (void)xyz, (void)vel;
  for (int i = 6; i < c->strings && i < 9; i++)
    rest[i] = c->l0[i] * (1.0 - 0.004 * (1.0 - cos(2.0 * 3.141592653589793 * t)));
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 4) return 2;
  char err[1024];
  tsg_model *m = NULL;
  if (tsg_model_load(argv[1], &m, err, sizeof err)) return fprintf(stderr, "%s\n", err), 2;
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  double *l0 = malloc(sizeof(double) * (size_t)info.strings + 1);
  double *x = malloc(sizeof(double) * 6 * (size_t)info.nodes);
  tsg_model_get_rest_lengths(m, l0);
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  o.t_end = atof(argv[2]);
  o.output_dt = atof(argv[3]);
  tsg_sim *sim = NULL;
  if (tsg_sim_create(m, &o, &sim, err, sizeof err)) return fprintf(stderr, "%s\n", err), 3;
  ctl_data c = {l0, info.strings};
  tsg_sim_set_controller(sim, gait, &c);
  long K = (long)floor(o.t_end / o.output_dt + 1e-9);
  for (long k = 0; k <= K; k++) {
    double t = k == K ? o.t_end : (double)k * o.output_dt;
    if (tsg_sim_advance(sim, t)) return fprintf(stderr, "%s\n", tsg_sim_error(sim)), 3;
    tsg_sim_get_state(sim, x, x + 3 * info.nodes);
    printf("%.17g", t);
    for (int i = 0; i < 6 * info.nodes; i++)
      printf(" %.17g", x[i]);
    printf("\n");
  }
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&m);
  free(l0);
  free(x);
  return 0;
}
