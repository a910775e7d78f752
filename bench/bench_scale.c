/* Cost against model size: one benchmark model (bench_common.h) per run, so that the
 * peak memory (getrusage ru_maxrss) is this model's alone.
 *
 *   bench_scale KIND BARS [--solver auto|lu|pi|sparse] [--sim-time T] [--warmup W]
 *               [--rtol R] [--atol A] [--vacuum] [--no-sim] [--header]
 *
 * prints one CSV row (--header: the column names first):
 *   rhs_us        median over repeats of the time of one tsgi_dyn_eval() (the right-hand
 *                 side: forces, fluid, constrained solve), at the initial geometry with
 *                 pseudo-random velocities;
 *   wall_per_s    wall time per simulated second of tsg_sim_advance() at rtol (dp45),
 *                 measured over [W, W + T] after a warm-up to W and scaled by 1/T;
 *   maxrss_mb     peak resident memory of the process;
 *   failed_steps, events  rejected steps and located switches in [W, W + T].
 * T defaults to min(1, max(0.01, 300/BARS)) s: short intervals for the big models. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "dynamics/dynamics.h"

static const char *solver_name(tsg_solver s) {
  switch (s) {
  case TSG_SOLVER_AUTO:
    return "closed";
  case TSG_SOLVER_LU:
    return "lu";
  case TSG_SOLVER_PI:
    return "pi";
  case TSG_SOLVER_SPARSE:
    return "sparse";
  }
  return "?";
}

/* Median time (s) of one right-hand-side evaluation: CPU time of this thread (robust
 * on a shared machine), and the wall time in *wall. @p min_rep: seconds per repeat. */
static double time_rhs(const tsg_model *m, tsg_solver solver, tsg_solver *used, double min_rep,
                       double *wall) {
  tsgi_dyn *d = NULL;
  if (tsgi_dyn_create(m, solver, &d)) return NAN;
  *used = tsgi_dyn_solver(d);
  size_t nc = (size_t)m->ncoord;
  double *n = malloc(sizeof(double) * nc), *nd = malloc(sizeof(double) * nc);
  double *ndd = malloc(sizeof(double) * nc), *qd = malloc(sizeof(double) * ((size_t)m->nr + 1));
  double result = NAN;
  if (n && nd && ndd && qd) {
    memcpy(n, m->n0, sizeof(double) * nc);
    for (int k = 0; k < m->nr; k++)
      qd[k] = 0.05 * bench_hash_unit(7u * (unsigned)k + 1u);
    tsgi_expand(m, qd, nd, 1);
    /* calibrate: repeats of at least 20 ms */
    long reps = 1;
    for (;;) {
      double t0 = bench_cpu();
      for (long r = 0; r < reps; r++)
        tsgi_dyn_eval(d, 0.0, n, nd, ndd, NULL);
      double dt = bench_cpu() - t0;
      if (dt > min_rep || reps > (1L << 24)) break;
      reps *= 2;
    }
    enum { NREP = 9 };
    double per[NREP], perw[NREP];
    for (int k = 0; k < NREP; k++) {
      double t0 = bench_cpu(), w0 = bench_now();
      for (long r = 0; r < reps; r++)
        tsgi_dyn_eval(d, 0.0, n, nd, ndd, NULL);
      per[k] = (bench_cpu() - t0) / (double)reps;
      perw[k] = (bench_now() - w0) / (double)reps;
    }
    result = bench_median(per, NREP);
    *wall = bench_median(perw, NREP);
  }
  free(n);
  free(nd);
  free(ndd);
  free(qd);
  tsgi_dyn_destroy(&d);
  return result;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr,
            "usage: %s KIND BARS [--solver S] [--sim-time T] [--warmup W] [--rtol R] "
            "[--atol A] [--vacuum] [--no-sim] [--header]\n",
            argv[0]);
    return 2;
  }
  const char *kind = argv[1];
  int bars = atoi(argv[2]);
  tsg_solver solver = TSG_SOLVER_AUTO;
  double T = -1, warm = 0.01, rtol = 1e-6, atol = 1e-8, min_rep = 0.02;
  int water = 1, sim = 1, header = 0;
  for (int i = 3; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : "";
    if (!strcmp(a, "--solver")) {
      solver = !strcmp(v, "lu")       ? TSG_SOLVER_LU
               : !strcmp(v, "pi")     ? TSG_SOLVER_PI
               : !strcmp(v, "sparse") ? TSG_SOLVER_SPARSE
                                      : TSG_SOLVER_AUTO;
      i++;
    } else if (!strcmp(a, "--sim-time"))
      T = atof(argv[++i]);
    else if (!strcmp(a, "--warmup"))
      warm = atof(argv[++i]);
    else if (!strcmp(a, "--rtol"))
      rtol = atof(argv[++i]);
    else if (!strcmp(a, "--atol"))
      atol = atof(argv[++i]);
    else if (!strcmp(a, "--rhs-repeat"))
      min_rep = atof(argv[++i]);
    else if (!strcmp(a, "--vacuum"))
      water = 0;
    else if (!strcmp(a, "--no-sim"))
      sim = 0;
    else if (!strcmp(a, "--header"))
      header = 1;
    else {
      fprintf(stderr, "%s: unknown option %s\n", argv[0], a);
      return 2;
    }
  }
  if (T < 0) T = fmin(1.0, fmax(0.01, 300.0 / (double)bars));

  double t0 = bench_now();
  tsg_model *m = bench_model(kind, bars, water);
  if (!m) return 1;
  bench_add_loads(m);
  if (tsg_model_finalize(m)) {
    fprintf(stderr, "bench: %s\n", tsg_model_error(m));
    return 1;
  }
  double t_model = bench_now() - t0;

  tsg_solver used = solver;
  double rhs_wall = NAN, rhs = time_rhs(m, solver, &used, min_rep, &rhs_wall);

  double create = NAN, wall = NAN, cpu = NAN;
  long steps = 0, evals = 0, failed = 0, events = 0;
  if (sim) {
    tsg_sim_options o = tsg_default_sim_options();
    o.rtol = rtol;
    o.atol = atol;
    o.solver = solver;
    o.t_end = warm + T;
    o.max_steps = 100000000L;
    tsg_sim *s = NULL;
    char err[512];
    double c0 = bench_now();
    if (tsg_sim_create(m, &o, &s, err, sizeof err)) {
      fprintf(stderr, "bench: %s\n", err);
      return 1;
    }
    create = bench_now() - c0;
    tsg_stats st0, st1;
    if (warm > 0 && tsg_sim_advance(s, warm)) {
      fprintf(stderr, "bench: %s\n", tsg_sim_error(s));
      return 1;
    }
    tsg_sim_get_stats(s, &st0);
    double w0 = bench_now(), c1 = bench_cpu();
    if (tsg_sim_advance(s, warm + T)) {
      fprintf(stderr, "bench: %s\n", tsg_sim_error(s));
      return 1;
    }
    wall = bench_now() - w0;
    cpu = bench_cpu() - c1;
    tsg_sim_get_stats(s, &st1);
    steps = st1.steps - st0.steps;
    evals = st1.rhs_evals - st0.rhs_evals;
    failed = st1.failed_steps - st0.failed_steps;
    events = st1.events - st0.events;
    tsg_sim_destroy(&s);
  }
  if (header)
    printf("kind,bars,strings,rows,solver,model_s,rhs_us,rhs_wall_us,sim_create_s,warmup_s,"
           "sim_time_s,sim_wall_s,sim_cpu_s,steps,rhs_evals,wall_per_sim_s,cpu_per_sim_s,"
           "maxrss_mb,failed_steps,events\n");
  printf("%s,%d,%d,%d,%s,%.4f,%.4f,%.4f,%.4f,%g,%g,%.4f,%.4f,%ld,%ld,%.5g,%.5g,%.1f,%ld,%ld\n",
         kind, m->nb, m->ns, m->np, solver_name(used), t_model, rhs * 1e6, rhs_wall * 1e6, create,
         warm, T, wall, cpu, steps, evals, wall / T, cpu / T, bench_maxrss_mb(), failed, events);
  tsg_model_destroy(&m);
  return 0;
}
