/* tsgflow prestress / equilibrium / formfind / modes: the statics of a model
 * (include/tsgflow_statics.h, docs/statics.md). Public headers only. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "tsgflow.h"
#include "tsgflow_plot.h"

/* ---- shared helpers ------------------------------------------------------------------ */

/* A number as JSON (shortest round-trip form, "null" when not finite). */
static void put_num(FILE *f, double x) {
  if (!isfinite(x)) {
    fputs("null", f);
    return;
  }
  char buf[40];
  for (int prec = 15; prec <= 17; prec++) {
    tsg_snprintf(buf, sizeof buf, "%.*g", prec, x); /* C locale: JSON numbers */
    if (tsg_strtod(buf, NULL) == x) break;
  }
  fputs(buf, f);
}

static void put_array(FILE *f, const double *v, int n) {
  fputc('[', f);
  for (int i = 0; i < n; i++) {
    if (i) fputs(", ", f);
    put_num(f, v[i]);
  }
  fputc(']', f);
}

/* Nonzero if both paths name the same existing file. */
static int same_file(const char *a, const char *b) {
  struct stat sa, sb;
  if (stat(a, &sa) || stat(b, &sb)) return 0;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* Refuse an output path that is the input model (never overwrite an input). */
static int check_output(const char *cmd, const char *model, const char *out) {
  if (out && same_file(model, out)) {
    fprintf(stderr, "tsgflow %s: error: the output '%s' is the input model: give another file\n",
            cmd, out);
    return EXIT_USAGE;
  }
  return EXIT_OK;
}

/* Open a JSON output ("-" is stdout). */
static FILE *open_json(const char *cmd, const char *path) {
  if (!strcmp(path, "-")) return stdout;
  FILE *f = fopen(path, "w");
  if (!f) fprintf(stderr, "tsgflow %s: error: cannot write '%s': %s\n", cmd, path, strerror(errno));
  return f;
}

static int close_json(const char *cmd, const char *path, FILE *f) {
  if (f == stdout) return fflush(f) ? EXIT_INTERNAL : EXIT_OK;
  if (ferror(f) | fclose(f)) {
    fprintf(stderr, "tsgflow %s: error: writing '%s' failed\n", cmd, path);
    return EXIT_USAGE;
  }
  return EXIT_OK;
}

static tsg_model *load(const char *path, int *code) {
  char err[1024];
  tsg_model *m = NULL;
  tsg_status st = tsg_model_load(path, &m, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s\n", err);
    *code = cli_exit_for(st);
  }
  return m;
}

/* A positive finite number from an option's argument. */
static int parse_pos(const char *cmd, const char *opt, const char *s, double *out) {
  char *end = NULL;
  double v = tsg_strtod(s, &end);
  if (!end || end == s || *end || !isfinite(v) || !(v > 0)) {
    fprintf(stderr, "tsgflow %s: error: %s needs a positive number, got '%s'\n", cmd, opt, s);
    return 0;
  }
  *out = v;
  return 1;
}

typedef struct {
  const char *model, *json, *out, *dir;
  FILE *report; /* the human report: stdout, or stderr when the JSON goes to stdout */
  double number;
  int flag, flag2;
} statics_args;

/* Nonzero if option @p s is one of the space-separated words of @p own. */
static int is_own(const char *own, const char *s) {
  size_t n = strlen(s);
  for (const char *p = strstr(own, s); p; p = strstr(p + 1, s))
    if ((p == own || p[-1] == ' ') && (p[n] == ' ' || !p[n])) return 1;
  return 0;
}

/* Parse MODEL and the options of a statics command; @p own lists (space-separated) the
   options the command accepts besides -h/--help. Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, const char *cmd, const char *own,
                      void (*usage)(FILE *), statics_args *a) {
  memset(a, 0, sizeof *a);
  a->report = stdout;
  for (int i = 1; i < argc; i++) {
    const char *s = argv[i];
    int has_value = i + 1 < argc;
    if (s[0] == '-' && s[1] && !is_own(own, s) && strcmp(s, "-h") && strcmp(s, "--help")) {
      fprintf(stderr, "tsgflow %s: error: unknown option '%s'\n", cmd, s);
      return EXIT_USAGE;
    } else if (!strcmp(s, "-h") || !strcmp(s, "--help")) {
      usage(stdout);
      return EXIT_OK;
    } else if (!strcmp(s, "--json") && has_value) {
      a->json = argv[++i];
    } else if (!strcmp(s, "-o") && has_value) {
      a->out = argv[++i];
    } else if ((!strcmp(s, "--target-force") || !strcmp(s, "--bar-force-density")) && has_value) {
      if (!parse_pos(cmd, s, argv[++i], &a->number)) return EXIT_USAGE;
    } else if (!strcmp(s, "--force-densities") && has_value) {
      a->dir = argv[++i];
    } else if (!strcmp(s, "--update-rest-lengths") || !strcmp(s, "--at-given-state")) {
      a->flag = 1;
    } else if (!strcmp(s, "--vacuum")) {
      a->flag2 = 1;
    } else if (s[0] == '-' && s[1]) {
      fprintf(stderr, "tsgflow %s: error: option '%s' needs a value\n", cmd, s);
      return EXIT_USAGE;
    } else if (!a->model) {
      a->model = s;
    } else {
      fprintf(stderr, "tsgflow %s: error: more than one model given ('%s')\n", cmd, s);
      return EXIT_USAGE;
    }
  }
  if (!a->model) {
    usage(stderr);
    return EXIT_USAGE;
  }
  if (a->json && !strcmp(a->json, "-")) a->report = stderr; /* stdout: JSON only */
  return -1;
}

/* ---- prestress ----------------------------------------------------------------------- */

static void prestress_usage(FILE *f) {
  fprintf(f, "usage: tsgflow prestress MODEL [--json FILE] [--target-force F]\n"
             "\n"
             "The equilibrium matrix of MODEL's geometry: the number of independent self-stress\n"
             "states s and of infinitesimal mechanisms m (rigid-body modes removed, Maxwell/\n"
             "Calladine's b - (dof - rigid) = s - m checked), a basis of the self-stress states\n"
             "by SVD, and a feasible self-stress (every string in tension, every bar in\n"
             "compression) found by linear programming.\n"
             "  --json FILE       write {\"self_stress_states\", \"mechanisms\", \"feasible\",\n"
             "                    \"force_densities\": [strings..., bars...], ...} (- for stdout)\n"
             "  --target-force F  scale the self-stress so that the largest member force is F N\n"
             "                    (default: fitted to the model's own string prestress)\n"
             "exit status: 0 a feasible self-stress exists, 2 bad input, 3 no feasible\n"
             "self-stress (the JSON is written all the same)\n");
}

static void prestress_json(FILE *f, const tsg_prestress_result *r) {
  fprintf(f, "{\"self_stress_states\": %d, \"mechanisms\": %d, \"feasible\": %s,\n",
          r->self_stress_states, r->mechanisms, r->feasible ? "true" : "false");
  fputs(" \"force_densities\": ", f);
  put_array(f, r->force_densities, r->self_stress_states ? r->members : 0);
  fprintf(f, ",\n \"members\": %d, \"dof\": %d, \"rank\": %d, \"rigid_body_modes\": %d,\n",
          r->members, r->dof, r->rank, r->rigid_body_modes);
  fprintf(f,
          " \"maxwell_calladine\": {\"b_minus_dof_plus_rigid\": %d, \"s_minus_m\": %d, "
          "\"ok\": %s},\n",
          r->members - r->dof + r->rigid_body_modes, r->self_stress_states - r->mechanisms,
          r->maxwell_ok ? "true" : "false");
  fputs(" \"margin\": ", f);
  put_num(f, r->margin);
  fputs(",\n \"singular_values\": ", f);
  put_array(f, r->singular_values, r->n_singular);
  fputs(",\n \"basis\": [", f);
  for (int k = 0; k < r->self_stress_states; k++) {
    if (k) fputs(", ", f);
    put_array(f, r->basis + (size_t)k * (size_t)r->members, r->members);
  }
  fputs("]}\n", f);
}

static void prestress_print(FILE *o, const char *path, const tsg_model *m,
                            const tsg_prestress_result *r) {
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  fprintf(o, "%s: equilibrium matrix %d x %d (free coordinates x members), rank %d\n", path, r->dof,
          r->members, r->rank);
  fprintf(o, "  self-stress states  %d\n", r->self_stress_states);
  fprintf(o, "  mechanisms          %d infinitesimal (%d rigid-body modes removed)\n",
          r->mechanisms, r->rigid_body_modes);
  fprintf(o, "  Maxwell/Calladine   b - (dof - rigid) = %d - %d = %d, s - m = %d: %s\n", r->members,
          r->dof - r->rigid_body_modes, r->members - r->dof + r->rigid_body_modes,
          r->self_stress_states - r->mechanisms, r->maxwell_ok ? "ok" : "MISMATCH");
  fprintf(o, "  feasible            %s\n",
          r->feasible ? "yes: every string in tension, every bar in compression" : "no");
  if (!r->self_stress_states) return;
  int *sn = malloc(sizeof(int) * 2 * ((size_t)info.strings + 1));
  int *bn = malloc(sizeof(int) * 2 * ((size_t)info.bars + 1));
  if (!sn || !bn) {
    free(sn);
    free(bn);
    return;
  }
  tsg_model_get_topology(m, bn, sn);
  fprintf(o, "  force densities (N/m)%s:\n", r->feasible ? "" : " of the best self-stress found");
  for (int j = 0; j < r->members; j++) {
    int isb = j >= info.strings, k = isb ? j - info.strings : j;
    const int *nd = isb ? bn + 2 * k : sn + 2 * k;
    fprintf(o, "    %-6s %-4d nodes %d-%d  q = %.6g\n", isb ? "bar" : "string", k + 1, nd[0], nd[1],
            r->force_densities[j]);
  }
  free(sn);
  free(bn);
}

static int cmd_prestress(int argc, char **argv) {
  statics_args a;
  int code = parse_args(argc, argv, "prestress", "--json --target-force", prestress_usage, &a);
  if (code >= 0) return code;
  tsg_model *m = load(a.model, &code);
  if (!m) return code;
  tsg_prestress_options o = tsg_default_prestress_options();
  o.target_force = a.number;
  tsg_prestress_result r;
  char err[512];
  tsg_status st = tsg_prestress(m, NULL, &o, &r, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s: error: %s\n", a.model, err);
    tsg_model_destroy(&m);
    return cli_exit_for(st);
  }
  prestress_print(a.report, a.model, m, &r);
  code = EXIT_OK;
  if (a.json) {
    code = check_output("prestress", a.model, a.json);
    FILE *f = code ? NULL : open_json("prestress", a.json);
    if (f) {
      prestress_json(f, &r);
      code = close_json("prestress", a.json, f);
    } else if (!code) {
      code = EXIT_USAGE;
    }
  }
  if (!code && !r.self_stress_states) {
    fprintf(stderr,
            "%s: no self-stress state: the equilibrium matrix has full column rank %d, so this "
            "geometry cannot be prestressed (try tsgflow formfind)\n",
            a.model, r.rank);
    code = EXIT_SIMFAIL;
  } else if (!code && !r.feasible) {
    fprintf(stderr,
            "%s: no feasible self-stress: none of the %d self-stress states has every string "
            "in tension and every bar in compression\n",
            a.model, r.self_stress_states);
    code = EXIT_SIMFAIL;
  }
  tsg_prestress_result_free(&r);
  tsg_model_destroy(&m);
  return code;
}

/* ---- equilibrium --------------------------------------------------------------------- */

static void equilibrium_usage(FILE *f) {
  fprintf(f, "usage: tsgflow equilibrium MODEL [-o OUT.yaml] [--update-rest-lengths]\n"
             "\n"
             "The static equilibrium of MODEL as given (gravity, loads, buoyancy, the drag of a\n"
             "steady current, the ground, constraints) by Newton's method on the reduced\n"
             "coordinates with the constrained tangent stiffness (sparse, KLU), slack strings\n"
             "and a line search. Prints the residual, the largest node move, the string\n"
             "tensions and bar compressions, and writes the model with the equilibrium nodes\n"
             "(rest lengths explicit) to OUT.yaml (default: MODEL's name + .equilibrium.yaml).\n"
             "  --update-rest-lengths  keep the given geometry; write the rest lengths that make\n"
             "                         it an equilibrium (closest to the model's prestress)\n"
             "exit status: 0 found, 2 bad input, 3 no equilibrium found (and why)\n");
}

/* MODEL.yaml -> MODEL.equilibrium.yaml (or .form.yaml) */
static char *default_output(const char *model, const char *tag) {
  size_t n = strlen(model);
  const char *dot = strrchr(model, '.'), *slash = strrchr(model, '/');
  if (!dot || (slash && dot < slash)) dot = model + n;
  size_t stem = (size_t)(dot - model);
  char *out = malloc(stem + strlen(tag) + 8);
  if (out) snprintf(out, stem + strlen(tag) + 8, "%.*s.%s.yaml", (int)stem, model, tag);
  return out;
}

static void equilibrium_print(const char *path, const tsg_model *m,
                              const tsg_equilibrium_result *r) {
  printf("%s: static equilibrium after %d Newton iterations\n", path, r->iterations);
  printf("  residual        %.3g N (force scale %.3g N)\n", r->residual, r->force_scale);
  printf("  max node move   %.6g m\n", r->max_move);
  int *sn = malloc(sizeof(int) * 2 * ((size_t)r->strings + 1));
  int *bn = malloc(sizeof(int) * 2 * ((size_t)r->bars + 1));
  if (sn && bn) {
    tsg_model_get_topology(m, bn, sn);
    printf("  strings         %d, %d slack\n", r->strings, r->slack);
    for (int s = 0; s < r->strings; s++)
      printf("    string %-4d nodes %d-%d  tension %.6g N  rest length %.9g m\n", s + 1, sn[2 * s],
             sn[2 * s + 1], r->tensions[s], r->rest_lengths[s]);
    for (int i = 0; i < r->bars; i++)
      printf("    bar %-7d nodes %d-%d  compression %.6g N\n", i + 1, bn[2 * i], bn[2 * i + 1],
             r->bar_forces[i]);
  }
  free(sn);
  free(bn);
}

static int cmd_equilibrium(int argc, char **argv) {
  statics_args a;
  int code =
      parse_args(argc, argv, "equilibrium", "-o --update-rest-lengths", equilibrium_usage, &a);
  if (code >= 0) return code;
  char *out = a.out ? NULL : default_output(a.model, "equilibrium");
  const char *path = a.out ? a.out : out;
  if (!path) return EXIT_INTERNAL;
  if ((code = check_output("equilibrium", a.model, path))) {
    free(out);
    return code;
  }
  tsg_model *m = load(a.model, &code);
  if (!m) {
    free(out);
    return code;
  }
  tsg_equilibrium_options o = tsg_default_equilibrium_options();
  o.update_rest_lengths = a.flag;
  tsg_equilibrium_result r;
  char err[1024];
  tsg_status st = tsg_equilibrium(m, &o, &r, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s: error: %s\n", a.model, err);
    if (st == TSG_ERR_SOLVER) fprintf(stderr, "%s: nothing written\n", a.model);
    code = cli_exit_for(st);
  } else {
    equilibrium_print(a.model, m, &r);
    st = tsg_model_save_state(m, r.xyz, r.rest_lengths, path, err, sizeof err);
    if (st) {
      fprintf(stderr, "tsgflow equilibrium: error: %s\n", err);
      code = cli_exit_for(st);
    } else {
      printf("  written         %s\n", path);
    }
  }
  tsg_equilibrium_result_free(&r);
  tsg_model_destroy(&m);
  free(out);
  return code;
}

/* ---- modes --------------------------------------------------------------------------- */

static void modes_usage(FILE *f) {
  fprintf(
      f,
      "usage: tsgflow modes MODEL [--json FILE] [-o DIR] [--at-given-state] [--vacuum]\n"
      "\n"
      "Linearise MODEL about its static equilibrium (found first, or the nodes as given\n"
      "with --at-given-state) and print its modes: undamped natural frequencies (Hz),\n"
      "damping ratios (string dampers, joint friction, the linear part of the drag about\n"
      "a current) and effective masses, in the model's fluid (added mass) and, when it\n"
      "has one, in vacuum too. Rigid-body and mechanism modes (f = 0) are listed apart.\n"
      "  --json FILE  {\"modes\": [{\"frequency_hz\", \"damping_ratio\", \"shape\": [[dx,dy,dz]\n"
      "               per node], ...}], \"zero_modes\": [...], ...} (- for stdout)\n"
      "  -o DIR       mode-shape figures DIR/mode_NN.png (each over half a period)\n"
      "  --vacuum     ignore the model's fluid\n"
      "exit status: 0 ok, 2 bad input, 3 no equilibrium found\n");
}

static void mode_json(FILE *f, const tsg_mode *md, int nodes) {
  fputs("{\"frequency_hz\": ", f);
  put_num(f, md->frequency_hz);
  fputs(", \"damping_ratio\": ", f);
  put_num(f, md->damping_ratio);
  fputs(", \"damped_frequency_hz\": ", f);
  put_num(f, md->damped_frequency_hz);
  fputs(", \"effective_mass\": ", f);
  put_array(f, md->effective_mass, 3);
  fputs(", \"shape\": [", f);
  for (int i = 0; i < nodes; i++) {
    if (i) fputs(", ", f);
    put_array(f, md->shape + 3 * i, 3);
  }
  fputs("]}", f);
}

static void mode_list_json(FILE *f, const char *key, const tsg_mode *md, int n, int nodes) {
  fprintf(f, "\"%s\": [", key);
  for (int k = 0; k < n; k++) {
    fputs(k ? ",\n  " : "\n  ", f);
    mode_json(f, md + k, nodes);
  }
  fputs("]", f);
}

static void modes_result_json(FILE *f, const tsg_modes_result *r) {
  mode_list_json(f, "modes", r->modes, r->count, r->nodes);
  fputs(",\n ", f);
  mode_list_json(f, "zero_modes", r->zero_modes, r->zero_count, r->nodes);
  fputs(",\n ", f);
  mode_list_json(f, "unstable_modes", r->unstable, r->unstable_count, r->nodes);
  fputs(",\n \"static_residual\": ", f);
  put_num(f, r->residual);
}

static void modes_json(FILE *f, const tsg_modes_result *r, const tsg_modes_result *vac) {
  fprintf(f, "{\"medium\": \"%s\",\n ", r->in_fluid ? "fluid" : "vacuum");
  modes_result_json(f, r);
  fputs(",\n \"state\": [", f);
  for (int i = 0; i < r->nodes; i++) {
    if (i) fputs(", ", f);
    put_array(f, r->xyz + 3 * i, 3);
  }
  fputs("]", f);
  if (vac) {
    fputs(",\n \"vacuum\": {", f);
    modes_result_json(f, vac);
    fputs("}", f);
  }
  fputs("}\n", f);
}

static void modes_print(FILE *o, const char *path, const char *medium, int given,
                        const tsg_modes_result *r) {
  fprintf(o, "%s: modes %s about %s (static residual %.3g N)\n", path, medium,
          given ? "the given state" : "the static equilibrium", r->residual);
  fprintf(o, "  %d modes, %d zero (rigid-body or mechanism), %d unstable\n", r->count,
          r->zero_count, r->unstable_count);
  fprintf(o, "    mode  frequency (Hz)  damping ratio  effective mass x, y, z (kg)\n");
  for (int k = 0; k < r->count; k++) {
    const tsg_mode *md = &r->modes[k];
    fprintf(o, "    %-4d  %-14.8g  %-13.4g  %.4g, %.4g, %.4g\n", k + 1, md->frequency_hz,
            md->damping_ratio, md->effective_mass[0], md->effective_mass[1], md->effective_mass[2]);
  }
  for (int k = 0; k < r->unstable_count; k++)
    fprintf(o, "    unstable: growth rate %.6g 1/s\n",
            2 * 3.14159265358979 * r->unstable[k].frequency_hz);
}

/* One figure per mode: the structure at 0, T/4 and T/2 of the mode's period. */
static int modes_figures(const char *dir, const tsg_model *m, const tsg_modes_result *r) {
  if (mkdir(dir, 0777) && errno != EEXIST) {
    fprintf(stderr, "tsgflow modes: error: cannot create '%s': %s\n", dir, strerror(errno));
    return EXIT_USAGE;
  }
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  int N = r->nodes;
  int *bn = malloc(sizeof(int) * 2 * ((size_t)info.bars + 1));
  int *sn = malloc(sizeof(int) * 2 * ((size_t)info.strings + 1));
  double *xyz = malloc(sizeof(double) * 9 * ((size_t)N + 1));
  size_t plen = strlen(dir) + 32;
  char *png = malloc(plen);
  int code = (!bn || !sn || !xyz || !png) ? EXIT_INTERNAL : EXIT_OK;
  double size = 0;
  for (int i = 0; i < N && !code; i++)
    for (int j = 0; j < N; j++) {
      double d[3] = {r->xyz[3 * i] - r->xyz[3 * j], r->xyz[3 * i + 1] - r->xyz[3 * j + 1],
                     r->xyz[3 * i + 2] - r->xyz[3 * j + 2]};
      size = fmax(size, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    }
  if (!code) tsg_model_get_topology(m, bn, sn);
  for (int k = 0; k < r->count && !code; k++) {
    const tsg_mode *md = &r->modes[k];
    double amp = 0.1 * size, T = 1.0 / md->frequency_hz, times[3] = {0, T / 4, T / 2};
    for (int f = 0; f < 3; f++)
      for (int i = 0; i < 3 * N; i++)
        xyz[(size_t)f * 3 * (size_t)N + (size_t)i] =
            r->xyz[i] + amp * cos(2 * 3.14159265358979 * times[f] / T) * md->shape[i];
    tsg_structure_views v = {N, 3,         times, xyz, info.bars, bn, info.strings, sn, 0, 0,
                             0, {0, 0, 0}, 0,     0,   0,         0};
    char title[160], err[512];
    snprintf(title, sizeof title, "mode %d: %.5g Hz, damping ratio %.2g, amplitude %.2g m", k + 1,
             md->frequency_hz, md->damping_ratio, amp);
    snprintf(png, plen, "%s/mode_%02d.png", dir, k + 1);
    if (tsg_plot_structure_3d(png, title, &v, err, sizeof err)) {
      fprintf(stderr, "tsgflow modes: error: %s\n", err);
      code = EXIT_USAGE;
    }
  }
  free(bn);
  free(sn);
  free(xyz);
  free(png);
  return code;
}

static int cmd_modes(int argc, char **argv) {
  statics_args a;
  int code =
      parse_args(argc, argv, "modes", "--json -o --at-given-state --vacuum", modes_usage, &a);
  if (code >= 0) return code;
  code = EXIT_OK;
  if (a.json && (code = check_output("modes", a.model, a.json))) return code;
  tsg_model *m = load(a.model, &code);
  if (!m) return code;
  tsg_modes_options o = tsg_default_modes_options();
  o.at_given_state = a.flag;
  o.vacuum = a.flag2;
  tsg_modes_result r, vac;
  memset(&vac, 0, sizeof vac);
  char err[1024];
  tsg_status st = tsg_modes(m, &o, &r, err, sizeof err);
  int both = !st && r.in_fluid;
  if (both) {
    o.vacuum = 1;
    st = tsg_modes(m, &o, &vac, err, sizeof err);
    if (st) tsg_modes_result_free(&r);
  }
  if (st) {
    fprintf(stderr, "%s: error: %s\n", a.model, err);
    tsg_model_destroy(&m);
    return cli_exit_for(st);
  }
  modes_print(a.report, a.model, r.in_fluid ? "in the fluid" : "in vacuum", a.flag, &r);
  if (both) modes_print(a.report, a.model, "in vacuum", a.flag, &vac);
  if (a.json) {
    FILE *f = open_json("modes", a.json);
    if (f) {
      modes_json(f, &r, both ? &vac : NULL);
      code = close_json("modes", a.json, f);
    } else {
      code = EXIT_USAGE;
    }
  }
  if (!code && a.out) code = modes_figures(a.out, m, &r);
  tsg_modes_result_free(&r);
  tsg_modes_result_free(&vac);
  tsg_model_destroy(&m);
  return code;
}

/* ---- formfind ------------------------------------------------------------------------ */

static void formfind_usage(FILE *f) {
  fprintf(f,
          "usage: tsgflow formfind MODEL [-o OUT.yaml] [--force-densities FILE]\n"
          "                        [--bar-force-density Q]\n"
          "\n"
          "The geometry in equilibrium with given force densities by the force density\n"
          "method; the rank deficiency of the force-density matrix is treated by its\n"
          "eigen-decomposition: of all the geometries in equilibrium (for a free tensegrity,\n"
          "the affine images of one), the one closest to MODEL's is written, supported\n"
          "coordinates kept, strings as force densities (rest lengths follow from them).\n"
          "Force densities: the strings' own (as MODEL gives them) and one bar force\n"
          "density found as the super-stability threshold, unless\n"
          "  --force-densities FILE  a JSON file with \"force_densities\": [strings..., bars...]\n"
          "                          (the output of tsgflow prestress --json), or numbers\n"
          "  --bar-force-density Q   every bar at -Q N/m (compression Q > 0)\n"
          "exit status: 0 ok, 2 bad input, 3 no 3-D geometry for these force densities\n");
}

/* Numbers of FILE: after "force_densities" and its '[' if the key is there, else all. */
static double *read_densities(const char *path, int want, char *msg, size_t n) {
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(msg, n, "%s: error: cannot read: %s", path, strerror(errno));
    return NULL;
  }
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap + 1);
  while (buf && (len += fread(buf + len, 1, cap - len, f)) == cap) {
    char *nb = realloc(buf, 2 * cap + 1);
    if (!nb) break;
    buf = nb, cap *= 2;
  }
  fclose(f);
  double *q = malloc(sizeof(double) * ((size_t)want + 1));
  if (!buf || !q) {
    free(buf);
    free(q);
    snprintf(msg, n, "%s: error: out of memory", path);
    return NULL;
  }
  buf[len] = 0;
  char *p = strstr(buf, "\"force_densities\""), *end = NULL;
  if (p) p = strchr(p, '[');
  p = p ? p + 1 : buf;
  int k = 0;
  for (; k < want; k++) {
    while (*p && strchr(" \t\r\n,", *p))
      p++;
    double v = tsg_strtod(p, &end);
    if (end == p || !isfinite(v)) break;
    q[k] = v, p = end;
  }
  while (*p && strchr(" \t\r\n,", *p))
    p++;
  int more = 0;
  if (*p && *p != ']') {
    tsg_strtod(p, &end);
    more = end != p;
  }
  free(buf);
  if (k < want || more) {
    snprintf(msg, n, "%s: error: expected %d finite force densities (strings then bars), %s", path,
             want, k < want ? "found fewer" : "found more");
    free(q);
    return NULL;
  }
  return q;
}

static int cmd_formfind(int argc, char **argv) {
  statics_args a;
  int code = parse_args(argc, argv, "formfind", "-o --force-densities --bar-force-density",
                        formfind_usage, &a);
  if (code >= 0) return code;
  char *out = a.out ? NULL : default_output(a.model, "form");
  const char *path = a.out ? a.out : out;
  if (!path) return EXIT_INTERNAL;
  if ((code = check_output("formfind", a.model, path)) ||
      (a.dir && (code = check_output("formfind", path, a.dir)))) {
    free(out);
    return code;
  }
  tsg_model *m = load(a.model, &code);
  if (!m) {
    free(out);
    return code;
  }
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  tsg_formfind_options o = tsg_default_formfind_options();
  o.bar_force_density = -a.number;
  char err[1024];
  double *q = a.dir ? read_densities(a.dir, info.strings + info.bars, err, sizeof err) : NULL;
  tsg_formfind_result r;
  memset(&r, 0, sizeof r);
  tsg_status st = TSG_OK;
  if (a.dir && !q) {
    fprintf(stderr, "%s\n", err);
    code = EXIT_USAGE;
  } else {
    o.force_densities = q;
    st = tsg_formfind(m, &o, &r, err, sizeof err);
    if (st) {
      fprintf(stderr, "%s: error: %s\n", a.model, err);
      code = cli_exit_for(st);
    }
  }
  if (!code) {
    printf("%s: form found by the force density method\n", a.model);
    printf("  null space      %d (over the three axes)\n", r.nullity);
    printf("  residual        %.3g N\n", r.residual);
    if (info.bars) printf("  bar 1 density   %.9g N/m\n", r.force_densities[info.strings]);
    st = tsg_model_save_form(m, r.xyz, r.force_densities, path, err, sizeof err);
    if (st) {
      fprintf(stderr, "tsgflow formfind: error: %s\n", err);
      code = cli_exit_for(st);
    } else {
      printf("  written         %s (check it with tsgflow prestress)\n", path);
    }
  }
  tsg_formfind_result_free(&r);
  free(q);
  tsg_model_destroy(&m);
  free(out);
  return code;
}

/* ---- dispatch ------------------------------------------------------------------------ */

int cmd_statics(int argc, char **argv) {
  if (!strcmp(argv[0], "prestress")) return cmd_prestress(argc, argv);
  if (!strcmp(argv[0], "equilibrium")) return cmd_equilibrium(argc, argv);
  if (!strcmp(argv[0], "modes")) return cmd_modes(argc, argv);
  if (!strcmp(argv[0], "formfind")) return cmd_formfind(argc, argv);
  fprintf(stderr, "tsgflow: unknown statics command '%s'\n", argv[0]);
  return EXIT_USAGE;
}
