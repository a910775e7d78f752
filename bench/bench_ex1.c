/* The paper's Ex. 1 in water (tests/cli/data/prism_water.yaml): wall time for 5 simulated
 * seconds at a top-node accuracy of 1e-6 m.
 *
 *   bench_ex1 [--model FILE] [--target M] [--repeats N] [--methods dp45,verner65,...]
 *
 * A reference run (Dormand-Prince 5(4), rtol 1e-12, atol 1e-14) gives nodes 4–6 every 0.01 s;
 * a second one with Dormand–Prince at the same tolerances bounds the reference's own
 * error. Then, per method, rtol runs over 10^(-k/2) from 1e-3 down (atol = rtol/100, the
 * model file's ratio) until the largest distance of nodes 4–6 from the reference at the
 * output times is at most the target; the wall time of that loosest rtol is the median of
 * N runs (the whole tsg_sim_create + tsg_sim_advance, outputs included).
 *
 * Prints CSV rows "scan,method,rtol,atol,max_err_m,steps,wall_s" for every run of the
 * scan and one "ex1,method,rtol,atol,max_err_m,steps,wall_median_s,repeats" per method. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "dynamics/dynamics.h"

#define NT 500 /* output times 0.01 .. 5 s */
#define NODE_LO 4
#define NODE_HI 6

static const struct {
  const char *name;
  tsg_method method;
} methods[] = {{"dp45", TSG_METHOD_DP45}, {"verner65", TSG_METHOD_VERNER65}};

int main(int argc, char **argv) {
  const char *path = TSG_SOURCE_DIR "/tests/cli/data/prism_water.yaml";
  const char *which = "dp45,verner65";
  double target = 1e-6;
  int repeats = 7;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--model") && i + 1 < argc)
      path = argv[++i];
    else if (!strcmp(argv[i], "--target") && i + 1 < argc)
      target = atof(argv[++i]);
    else if (!strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--methods") && i + 1 < argc)
      which = argv[++i];
    else {
      fprintf(stderr, "usage: %s [--model FILE] [--target M] [--repeats N] [--methods LIST]\n",
              argv[0]);
      return 2;
    }
  }
  if (repeats < 1) repeats = 1;
  tsg_model *m = NULL;
  char err[512];
  if (tsg_model_load(path, &m, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  double t[NT];
  for (int k = 0; k < NT; k++)
    t[k] = 0.01 * (k + 1);
  const long npts = (long)NT * (NODE_HI - NODE_LO + 1);
  double *ref = malloc(sizeof(double) * 3 * (size_t)npts);
  double *chk = malloc(sizeof(double) * 3 * (size_t)npts);
  double *run = malloc(sizeof(double) * 3 * (size_t)npts);
  if (!ref || !chk || !run) return 1;

  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  o.t_end = t[NT - 1];
  o.max_steps = 100000000L;
  o.method = TSG_METHOD_DP45;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  long steps = 0;
  double wref = bench_trajectory(m, &o, t, NT, NODE_LO, NODE_HI, ref, &steps);
  if (wref < 0) return 1;
  /* the check: verner65 (order 6) at the same tolerances */
  o.method = TSG_METHOD_VERNER65;
  if (bench_trajectory(m, &o, t, NT, NODE_LO, NODE_HI, chk, NULL) < 0) return 1;
  double amp = 0;
  for (long k = 0; k < npts; k++)
    amp = fmax(amp, bench_max_dist(ref + 3 * k, ref + 3 * (k % 3), 1));
  printf("reference,dp45,1e-12,1e-14,%.3g,%ld,%.4f\n", bench_max_dist(ref, chk, npts), steps, wref);
  printf("motion,nodes %d-%d,largest distance from their t = 0.01 s positions %.4g m\n", NODE_LO,
         NODE_HI, amp);

  /* conditioning of the dense paths at t = 0: LU of the equilibrated A, Cholesky of Π */
  {
    const tsg_solver sv[2] = {TSG_SOLVER_LU, TSG_SOLVER_PI};
    double rc[2] = {NAN, NAN};
    for (int k = 0; k < 2; k++) {
      tsgi_dyn *d = NULL;
      if (tsgi_dyn_create(m, sv[k], &d)) continue;
      double *ndd = malloc(sizeof(double) * (size_t)m->ncoord);
      if (ndd && !tsgi_dyn_eval(d, 0.0, m->n0, m->v0, ndd, NULL)) rc[k] = tsgi_dyn_rcond(d);
      free(ndd);
      tsgi_dyn_destroy(&d);
    }
    printf("rcond,A (equilibrated LU) %.3g,Pi (Cholesky) %.3g,cond A %.3g,cond Pi %.3g\n", rc[0],
           rc[1], 1.0 / rc[0], 1.0 / rc[1]);
  }
  for (size_t mi = 0; mi < sizeof methods / sizeof methods[0]; mi++) {
    if (!strstr(which, methods[mi].name)) continue;
    double found = -1, found_err = NAN;
    long found_steps = 0;
    for (int k = 6; k <= 24 && found < 0; k++) {
      o.method = methods[mi].method;
      o.rtol = pow(10.0, -0.5 * k);
      o.atol = o.rtol * 1e-2;
      double w = bench_trajectory(m, &o, t, NT, NODE_LO, NODE_HI, run, &steps);
      if (w < 0) continue; /* too loose to finish: tighter */
      double e = bench_max_dist(ref, run, npts);
      printf("scan,%s,%.3g,%.3g,%.3g,%ld,%.5f\n", methods[mi].name, o.rtol, o.atol, e, steps, w);
      if (e <= target) {
        found = o.rtol;
        found_err = e;
        found_steps = steps;
      }
    }
    if (found < 0) {
      printf("ex1,%s,none,,,,,\n", methods[mi].name);
      continue;
    }
    o.rtol = found;
    o.atol = found * 1e-2;
    double *w = malloc(sizeof(double) * (size_t)repeats);
    for (int r = 0; r < repeats; r++)
      w[r] = bench_trajectory(m, &o, t, NT, NODE_LO, NODE_HI, run, NULL);
    printf("ex1,%s,%.3g,%.3g,%.3g,%ld,%.5f,%d\n", methods[mi].name, found, found * 1e-2, found_err,
           found_steps, bench_median(w, repeats), repeats);
    free(w);
  }
  free(ref);
  free(chk);
  free(run);
  tsg_model_destroy(&m);
  return 0;
}
