/* Fixed-step methods for control loops (issue #12 §5): error of rk4 and verlet on the
 * paper's Ex. 1 (in water, and in vacuum for the long undamped energy test) against a
 * tight dp45 reference, and the CPU cost per step. Public API only.
 *   bench_fixed_step [SOURCE_DIR]   prints one line per method and step. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "tsgflow.h"

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
  double xyz[18];
  double energy_drift; /* max |E(t) − E(0) − works| over the run, J */
  double cpu;          /* s */
  long steps, rhs;
} result;

static const char *method_name(tsg_method m) {
  return m == TSG_METHOD_DP45       ? "dp45"
         : m == TSG_METHOD_VERNER65 ? "verner65"
         : m == TSG_METHOD_BDF      ? "bdf"
         : m == TSG_METHOD_RK4      ? "rk4"
                                    : "verlet";
}

static int run(const tsg_model *m, tsg_method method, double rtol, double h, double t_end,
               result *r) {
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  o.method = method;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.fixed_step = h;
  o.t_end = t_end;
  tsg_sim *s = NULL;
  char err[512];
  if (tsg_sim_create(m, &o, &s, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  tsg_energy e0, e;
  tsg_sim_get_energy(s, &e0);
  double t0 = cpu_now();
  r->energy_drift = 0;
  int rows = (int)lround(t_end / 0.01);
  for (int k = 1; k <= rows; k++) {
    if (tsg_sim_advance(s, t_end * k / rows)) {
      fprintf(stderr, "%s\n", tsg_sim_error(s));
      tsg_sim_destroy(&s);
      return 1;
    }
    tsg_sim_get_energy(s, &e);
    double works = e.work_damping + e.work_fluid + e.work_ground + e.work_friction;
    r->energy_drift = fmax(r->energy_drift, fabs(e.total - works - e0.total));
  }
  r->cpu = cpu_now() - t0;
  tsg_sim_get_state(s, r->xyz, NULL);
  tsg_stats st;
  tsg_sim_get_stats(s, &st);
  r->steps = st.steps;
  r->rhs = st.rhs_evals;
  tsg_sim_destroy(&s);
  return 0;
}

static double max_diff(const double *a, const double *b) {
  double e = 0;
  for (int k = 0; k < 18; k++)
    e = fmax(e, fabs(a[k] - b[k]));
  return e;
}

/* `name` is the model's path in the source tree: the record names no machine's directories. */
static int study(const char *path, const char *name, double t_end) {
  tsg_model *m = NULL;
  char err[512];
  if (tsg_model_load(path, &m, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  result ref, r;
  if (run(m, TSG_METHOD_DP45, 1e-12, 0, t_end, &ref)) return 1;
  printf("%s, %g s; reference dp45 rtol 1e-12\n", name, t_end);
  printf("%-8s %10s %8s %10s %12s %12s %12s\n", "method", "h|rtol", "steps", "rhs", "err_pos_m",
         "energy_J", "us/step");
  const double rtols[] = {1e-6, 1e-8};
  for (int k = 0; k < 2; k++) {
    if (run(m, TSG_METHOD_DP45, rtols[k], 0, t_end, &r)) return 1;
    printf("%-8s %10.0e %8ld %10ld %12.3e %12.3e %12.3f\n", "dp45", rtols[k], r.steps, r.rhs,
           max_diff(r.xyz, ref.xyz), r.energy_drift, 1e6 * r.cpu / (double)r.steps);
  }
  const double hs[] = {2e-3, 1e-3, 5e-4, 2.5e-4};
  const tsg_method fixed[] = {TSG_METHOD_RK4, TSG_METHOD_VERLET};
  for (int f = 0; f < 2; f++)
    for (int k = 0; k < 4; k++) {
      if (run(m, fixed[f], 1e-8, hs[k], t_end, &r)) {
        printf("%-8s %10.1e  failed\n", method_name(fixed[f]), hs[k]);
        continue;
      }
      printf("%-8s %10.1e %8ld %10ld %12.3e %12.3e %12.3f\n", method_name(fixed[f]), hs[k], r.steps,
             r.rhs, max_diff(r.xyz, ref.xyz), r.energy_drift, 1e6 * r.cpu / (double)r.steps);
    }
  tsg_model_destroy(&m);
  return 0;
}

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : TSG_SOURCE_DIR;
  const char *water = "examples/paper/ex1_free_water.yaml";
  const char *vacuum = "examples/paper/ex1_free_vacuum.yaml";
  char a[4096], b[4096];
  snprintf(a, sizeof a, "%s/%s", src, water);
  snprintf(b, sizeof b, "%s/%s", src, vacuum);
  return study(a, water, 5.0) || study(b, vacuum, 20.0);
}
