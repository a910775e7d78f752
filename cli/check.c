/* tsgflow check: validate a model and report its sizes, tensions and static residual. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "core/vec3.h"
#include "dynamics/dynamics.h"
#include "model/model_impl.h"
#include "tsgflow.h"

static void check_usage(FILE *f) {
  fprintf(f, "usage: tsgflow check MODEL [--tensions]\n"
             "\n"
             "Validate MODEL and print its bars, strings, nodes, constraints and degrees of\n"
             "freedom, the string tensions of the initial state and its static equilibrium\n"
             "residual (the unbalanced generalised force at rest, after constraint forces).\n"
             "  --tensions   list every string's tension (default: a summary)\n"
             "exit status: 0 valid, 2 invalid (one line FILE:LINE:COL: error: ...)\n");
}

int cmd_check(int argc, char **argv) {
  const char *path = NULL;
  int all = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      check_usage(stdout);
      return EXIT_OK;
    } else if (!strcmp(argv[i], "--tensions")) {
      all = 1;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      fprintf(stderr, "tsgflow check: unknown option '%s'\n", argv[i]);
      return EXIT_USAGE;
    } else if (!path) {
      path = argv[i];
    } else {
      fprintf(stderr, "tsgflow check: more than one model given ('%s')\n", argv[i]);
      return EXIT_USAGE;
    }
  }
  if (!path) {
    check_usage(stderr);
    return EXIT_USAGE;
  }
  char err[1024];
  tsg_model *m = NULL;
  tsg_status st = tsg_model_load(path, &m, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s\n", err);
    return cli_exit_for(st);
  }
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  int shared = info.bar_end_nodes - info.nodes;
  printf("%s: valid tsgflow/1 model\n", path);
  printf("  nodes        %d (%d bar ends%s)\n", info.nodes, info.bar_end_nodes,
         shared ? ", shared nodes make it class-k" : ", class-1");
  printf("  bars         %d\n", info.bars);
  printf("  strings      %d\n", info.strings);
  printf("  constraints  %d given, %d rows of P (%d from shared nodes)\n", info.constraints,
         info.constraint_rows, 3 * shared);
  printf("  dof          %d (5 per bar minus constraint rows); %d reduced coordinates\n", info.dof,
         info.coordinates);
  printf("  fluid        %s\n", m->fluid.enabled ? "on" : "none (vacuum)");
  if (m->fluid.enabled)
    printf("               density %g kg/m^3, viscosity %g Pa*s, velocity [%g, %g, %g] m/s\n",
           m->fluid.density, m->fluid.viscosity, m->fluid.velocity[0], m->fluid.velocity[1],
           m->fluid.velocity[2]);
  printf("  gravity      [%g, %g, %g] m/s^2\n", m->gravity[0], m->gravity[1], m->gravity[2]);
  printf("  ground       %s\n", m->ground.enabled ? "on" : "none");
  /* tensions and residual at rest in the initial geometry */
  tsgi_dyn *d = NULL;
  st = tsgi_dyn_create(m, m->sim.solver, &d);
  size_t nc = (size_t)m->ncoord;
  double *zero = calloc(nc, sizeof(double)), *acc = malloc(sizeof(double) * nc);
  if (st || !zero || !acc) {
    fprintf(stderr, "%s: error: cannot set up the equations of motion (%s)\n", path,
            tsg_status_string(st ? st : TSG_ERR_NOMEM));
    free(zero);
    free(acc);
    tsgi_dyn_destroy(&d);
    tsg_model_destroy(&m);
    return st ? cli_exit_for(st) : EXIT_INTERNAL;
  }
  int code = EXIT_OK;
  double tmin = INFINITY, tmax = 0;
  int nslack = 0;
  for (int s = 0; s < m->ns; s++) {
    double t = tsgi_string_tension(m, NULL, s, m->n0, zero);
    if (t == 0) nslack++;
    tmin = fmin(tmin, t);
    tmax = fmax(tmax, t);
    if (all)
      printf("  string %-5d nodes %d-%d  tension %.6g N  rest length %.6g m\n", s + 1,
             m->strings[s].nodes[0], m->strings[s].nodes[1], t, m->s_l0[s]);
  }
  if (m->ns) printf("  tensions     %.6g .. %.6g N, %d slack\n", tmin, tmax, nslack);
  st = tsgi_dyn_eval(d, 0.0, m->n0, zero, acc, NULL);
  if (st) {
    fprintf(stderr,
            "%s: error: the constrained equations of motion are singular: the "
            "constraints are redundant with the bar lengths\n",
            path);
    code = EXIT_USAGE;
  } else {
    double amax = 0, fmax_ = 0;
    int worst = 0;
    for (int i = 0; i < m->nb; i++) {
      const double *a1 = acc + 6 * i, *a2 = a1 + 3;
      double b[3], g1[3], g2[3], f1[3], f2[3];
      v3_sub(m->n0 + 6 * i + 3, m->n0 + 6 * i, b);
      double il2 = 1.0 / v3_dot(b, b);
      for (int k = 0; k < 3; k++) {
        g1[k] = a1[k] / 3.0 + a2[k] / 6.0; /* M = [m/3 m/6; m/6 m/3] (eq. 66) */
        g2[k] = a1[k] / 6.0 + a2[k] / 3.0;
      }
      v3_bar_mass_mul(b, il2, m->mb[i], m->mA[i], g1, f1);
      v3_bar_mass_mul(b, il2, m->mb[i], m->mA[i], g2, f2);
      double fm = fmax(v3_norm(f1), v3_norm(f2));
      if (fm > fmax_) fmax_ = fm, worst = i;
      amax = fmax(amax, fmax(v3_norm(a1), v3_norm(a2)));
    }
    printf("  equilibrium  residual %.3g N (largest at bar %d), max acceleration %.3g m/s^2"
           " at rest\n",
           fmax_, worst + 1, amax);
    if (fmax_ > 1e-6 * fmax(1.0, tmax)) /* statics hint (H7): far from equilibrium */
      printf("  the model is not in equilibrium (residual %.3g N): try `tsgflow equilibrium`\n",
             fmax_);
  }
  free(zero);
  free(acc);
  tsgi_dyn_destroy(&d);
  tsg_model_destroy(&m);
  return code;
}
