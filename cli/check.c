/* tsgflow check: validate a model and report its sizes, tensions and static residual. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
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

/* Sizes, fluid, gravity and ground of a valid model. */
static void print_summary(const char *path, const tsg_model *m) {
  tsg_model_info info;
  tsg_fluid_def fl;
  tsg_ground_def gr;
  double g[3];
  tsg_model_get_info(m, &info);
  tsg_model_get_fluid(m, &fl);
  tsg_model_get_ground(m, &gr);
  tsg_model_get_gravity(m, g);
  int shared = info.bar_end_nodes - (info.nodes - info.particles);
  printf("%s: valid tsgflow/1 model\n", path);
  printf("  nodes        %d (%d bar ends%s", info.nodes, info.bar_end_nodes,
         shared ? ", shared nodes make it class-k" : ", class-1");
  if (info.particles) printf("; %d particles", info.particles);
  printf(")\n");
  printf("  bars         %d\n", info.bars);
  printf("  strings      %d\n", info.strings);
  printf("  constraints  %d given, %d rows of P (%d from shared nodes)\n", info.constraints,
         info.constraint_rows, 3 * shared);
  printf("  dof          %d (5 per bar, 3 per particle, minus constraint rows); %d reduced "
         "coordinates\n",
         info.dof, info.coordinates);
  printf("  fluid        %s\n", fl.enabled ? "on" : "none (vacuum)");
  if (fl.enabled)
    printf("               density %g kg/m^3, viscosity %g Pa*s, velocity [%g, %g, %g] m/s\n",
           fl.density, fl.viscosity, fl.velocity[0], fl.velocity[1], fl.velocity[2]);
  if (fl.enabled && fl.has_surface)
    printf("               free surface at z = %g m%s, buoyancy %s\n", fl.surface,
           fl.flow == TSG_FLOW_WAVE ? " (+ the wave)" : "", fl.buoyancy ? "on" : "off");
  printf("  gravity      [%g, %g, %g] m/s^2\n", g[0], g[1], g[2]);
  printf("  ground       %s\n", gr.enabled ? "on" : "none");
}

/* The string tensions at rest: every string with --tensions, else a summary. */
static void print_tensions(const tsg_model *m, int ns, const double *t, const double *l0, int all) {
  double tmin = INFINITY, tmax = 0;
  int nslack = 0;
  for (int s = 0; s < ns; s++) {
    tsg_string_def sd;
    tsg_model_get_string(m, s, &sd);
    if (t[s] == 0) nslack++;
    tmin = fmin(tmin, t[s]);
    tmax = fmax(tmax, t[s]);
    if (all)
      printf("  string %-5d nodes %d-%d  tension %.6g N  rest length %.6g m\n", s + 1, sd.nodes[0],
             sd.nodes[1], t[s], l0[s]);
  }
  if (ns) printf("  tensions     %.6g .. %.6g N, %d slack\n", tmin, tmax, nslack);
}

/* Tensions and the static residual at rest in the initial geometry. */
static int print_rest_forces(const char *path, const tsg_model *m, int all) {
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  const size_t ns = (size_t)info.strings + 1, nb = (size_t)(info.bars + info.particles) + 1;
  double *t = malloc(sizeof(double) * ns), *l0 = malloc(sizeof(double) * ns);
  double *res = malloc(sizeof(double) * nb), *acc = malloc(sizeof(double) * nb);
  tsg_status st = t && l0 && res && acc ? tsg_model_get_rest_lengths(m, l0) : TSG_ERR_NOMEM;
  if (!st) st = tsg_model_rest_forces(m, t, NULL, NULL); /* tensions even if singular */
  if (!st) print_tensions(m, info.strings, t, l0, all);
  if (!st) st = tsg_model_rest_forces(m, NULL, res, acc);
  int code = EXIT_OK;
  if (st == TSG_ERR_SINGULAR) {
    fprintf(stderr,
            "%s: error: the constrained equations of motion are singular: the "
            "constraints are redundant with the bar lengths\n",
            path);
    code = EXIT_USAGE;
  } else if (st) {
    fprintf(stderr, "%s: error: cannot set up the equations of motion (%s)\n", path,
            tsg_status_string(st));
    code = cli_exit_for(st);
  } else {
    double amax = 0, fmax_ = 0;
    int worst = 0;
    for (int i = 0; i < info.bars + info.particles; i++) {
      if (res[i] > fmax_) fmax_ = res[i], worst = i;
      amax = fmax(amax, acc[i]);
    }
    printf("  equilibrium  residual %.3g N (largest at %s %d), max acceleration %.3g m/s^2"
           " at rest\n",
           fmax_, worst < info.bars ? "bar" : "particle",
           worst < info.bars ? worst + 1 : worst - info.bars + 1, amax);
    double scale = 1.0; /* statics hint (H7): far from equilibrium relative to the tensions */
    for (int s = 0; s < info.strings; s++)
      scale = fmax(scale, t[s]);
    if (fmax_ > 1e-6 * scale)
      printf("  the model is not in equilibrium (residual %.3g N): try `tsgflow equilibrium`\n",
             fmax_);
  }
  free(t);
  free(l0);
  free(res);
  free(acc);
  return code;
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
  print_summary(path, m);
  int code = print_rest_forces(path, m, all);
  tsg_model_destroy(&m);
  return code;
}
