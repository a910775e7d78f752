/* tsgflow paper: the numerical study of the paper (§6), with figures and REPORT.md.
 *
 * The six models are built by the prism generator (the same ones ship in examples/paper/),
 * run one after the other, drawn, and measured. The measurements are computed from the
 * trajectories; nothing is tuned to the paper's words. With --check the physics the study
 * must show is asserted (the exit status is 1 when a check fails). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_run.h"
#include "paper_physics.h"
#include "tsgflow.h"
#include "tsgflow_plot.h"

static const double PI = 3.14159265358979323846;

/* |b - a| of two points (3 doubles each). */
static double dist3(const double *a, const double *b) {
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

typedef struct {
  const char *name;  /* directory and example file name */
  const char *title; /* what it is */
  int example;       /* 1, 2, 3 */
  int water;
  double flow;       /* m/s along x */
  int landing;       /* Ex. 3 */
  int partner;       /* index of the run it is compared with (-1: none) */
  const char *label; /* short name in figure titles and legends */
} paper_case;

static const paper_case cases[] = {
    {"ex1_free_vacuum", "Ex. 1 free oscillation, no fluid", 1, 0, 0.0, 0, -1, "Ex. 1 no fluid"},
    {"ex1_free_water", "Ex. 1 free oscillation in still water", 1, 1, 0.0, 0, 0, "Ex. 1 water"},
    {"ex2_water_still", "Ex. 2 water at rest", 2, 1, 0.0, 0, -1, "Ex. 2 still water"},
    {"ex2_water_3ms", "Ex. 2 water at 3 m/s along x", 2, 1, 3.0, 0, 2, "Ex. 2 3 m/s"},
    {"ex3_landing_vacuum", "Ex. 3 landing from 1 m, no fluid", 3, 0, 0.0, 1, -1, "Ex. 3 no fluid"},
    {"ex3_landing_water", "Ex. 3 landing from 1 m in water", 3, 1, 0.0, 1, 4, "Ex. 3 water"},
};
#define NCASES (int)(sizeof cases / sizeof cases[0])

tsg_prism_def paper_prism_base(void) {
  tsg_prism_def p = tsg_default_prism();
  p.bars = 3;
  p.radius_bottom = p.radius_top = 0.25;
  p.height = 0.5;
  p.twist_deg = 150.0;
  p.common.bar_mass = 0.5;
  p.common.bar_diameter = 0.04;
  p.common.stiffness = 2000.0;
  p.common.damping = 0.1;
  p.common.sim.t_end = 5.0;
  return p;
}

/* The paper's prism (its §6) for one case. */
static tsg_status paper_model(const paper_case *c, tsg_model **out, char *err, size_t n) {
  tsg_prism_def p = paper_prism_base();
  p.common.water = c->water;
  p.common.flow_velocity[0] = c->flow;
  p.common.sim.output_dt = 0.01;
  /* the generator's self-stress for λ = 15 N/m: 5√3 N/m top and bottom, 15 N/m vertical */
  double gb, gt, gv;
  tsg_status st = tsg_prism_equilibrium(3, 0.25, 0.25, 15.0, &gb, &gt, &gv);
  if (st) return st;
  if (c->landing) {
    p.common.gravity = 9.81;
    p.common.ground = 1;
    p.common.lift = 1.0;
  } else {
    p.gamma_vertical = gt; /* 5√3 "to induce motion": vertical strings under-tensioned */
    p.fix_bottom = 1;
  }
  return tsg_generate_prism(&p, out, err, n);
}

/* ---- measurements from a trajectory ------------------------------------------------ */

typedef struct {
  double period;      /* s, dominant period of the top nodes (NAN if none) */
  double amp0;        /* m, largest deviation from the final position */
  double amp_first;   /* m, peak-to-peak of the signal in the first second */
  double amp_last;    /* m, peak-to-peak in the last second */
  double decay_1pct;  /* s, time after which the deviation stays below 1 % (NAN: never) */
  double drift_x;     /* m, mean x of nodes 4-6 at the end minus at the start */
  double rebound;     /* m, highest the lowest node gets after the first contact */
  double settled_top; /* m, mean z of nodes 4-6 at the end */
  double settled_low; /* m, lowest node z at the end */
  double max_bar_err; /* m, from the trajectory */
  int ever_slack[16]; /* strings slack at some output time */
  int n_ever_slack;
  int slack_end[16];
  int n_slack_end;
  const char *signal; /* which coordinate gave the period */
  int signal_index;   /* 0..8: x4, y4, z4, x5, ... */
} measures;

/* A coordinate of nodes 4-6 as a series: @p force (0..8), or the one with the largest
 * spread when force < 0. Returns its index. */
static int pick_signal(const tsg_trajectory *tr, double *s, const char **name, int force) {
  static const char *names[9] = {"x4", "y4", "z4", "x5", "y5", "z5", "x6", "y6", "z6"};
  double best = -1;
  int bi = force >= 0 ? force : 0;
  for (int j = 0; j < 9 && force < 0; j++) {
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < tr->n_rows; k++) {
      double v = tsg_trajectory_pos(tr, k, 4 + j / 3)[j % 3];
      lo = fmin(lo, v);
      hi = fmax(hi, v);
    }
    if (hi - lo > best) best = hi - lo, bi = j;
  }
  for (int k = 0; k < tr->n_rows; k++)
    s[k] = tsg_trajectory_pos(tr, k, 4 + bi / 3)[bi % 3];
  *name = names[bi];
  return bi;
}

/* The largest bar-length error and the strings slack at some output time and at the end,
 * from the trajectory (a string is slack when no longer than its rest length). */
static void bar_and_slack(const tsg_model *m, const tsg_trajectory *tr, measures *out) {
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  const int nb = info.bars, ns = info.strings, K = tr->n_rows;
  int *bars = malloc(sizeof(int) * 2 * (size_t)nb + 1);
  int *strings = malloc(sizeof(int) * 2 * (size_t)ns + 1);
  double *L = malloc(sizeof(double) * (size_t)nb + 1),
         *l0 = malloc(sizeof(double) * (size_t)ns + 1);
  char *ever = calloc((size_t)ns + 1, 1);
  if (bars && strings && L && l0 && ever && !tsg_model_get_topology(m, bars, strings) &&
      !tsg_model_get_bar_properties(m, L, NULL, NULL) && !tsg_model_get_rest_lengths(m, l0)) {
    for (int k = 0; k < K; k++) {
      for (int b = 0; b < nb; b++) {
        const double l = dist3(tsg_trajectory_pos(tr, k, bars[2 * b]),
                               tsg_trajectory_pos(tr, k, bars[2 * b + 1]));
        out->max_bar_err = fmax(out->max_bar_err, fabs(l - L[b]));
      }
      for (int q = 0; q < ns; q++) {
        const int slack = dist3(tsg_trajectory_pos(tr, k, strings[2 * q]),
                                tsg_trajectory_pos(tr, k, strings[2 * q + 1])) <= l0[q];
        if (slack) ever[q] = 1;
        if (k == K - 1 && slack && out->n_slack_end < 16)
          out->slack_end[out->n_slack_end++] = q + 1;
      }
    }
    for (int q = 0; q < ns; q++)
      if (ever[q] && out->n_ever_slack < 16) out->ever_slack[out->n_ever_slack++] = q + 1;
  }
  free(bars);
  free(strings);
  free(L);
  free(l0);
  free(ever);
}

/* Measures of one run; @p signal forces the coordinate of the period (< 0: choose), so
 * that a pair of runs is compared on the same coordinate. */
static void measure_run(const tsg_model *m, const tsg_trajectory *tr, double contact, int signal,
                        measures *out) {
  memset(out, 0, sizeof *out);
  const int K = tr->n_rows;
  double *s = malloc(sizeof(double) * (size_t)K + 1);
  if (!s || K < 2) {
    free(s);
    out->period = out->decay_1pct = NAN;
    return;
  }
  out->signal_index = pick_signal(tr, s, &out->signal, signal);
  /* period: up-crossings of the mean of the second half (the motion's centre), each
     counted only after the signal went 2 % of its amplitude below the mean, so that
     noise about a settled state adds none */
  double mean = 0, amp = 0;
  for (int k = K / 2; k < K; k++)
    mean += s[k];
  mean /= (double)(K - K / 2);
  for (int k = 0; k < K; k++)
    amp = fmax(amp, fabs(s[k] - mean));
  double tfirst = NAN, tlast = NAN;
  int ncross = 0, armed = 0;
  for (int k = 1; k < K; k++) {
    if (s[k - 1] < mean - 0.02 * amp) armed = 1;
    if (armed && s[k - 1] < mean && s[k] >= mean) {
      armed = 0;
      double tc = tr->t[k - 1] + (tr->t[k] - tr->t[k - 1]) * (mean - s[k - 1]) / (s[k] - s[k - 1]);
      if (!ncross) tfirst = tc;
      tlast = tc;
      ncross++;
    }
  }
  out->period = ncross >= 3 ? (tlast - tfirst) / (ncross - 1) : NAN;
  /* decay: deviation from the final value */
  double fin = s[K - 1], a0 = 0;
  for (int k = 0; k < K; k++)
    a0 = fmax(a0, fabs(s[k] - fin));
  out->amp0 = a0;
  double lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
  double tend = tr->t[K - 1];
  for (int k = 0; k < K; k++) {
    if (tr->t[k] <= 1.0) lo1 = fmin(lo1, s[k]), hi1 = fmax(hi1, s[k]);
    if (tr->t[k] >= tend - 1.0) lo2 = fmin(lo2, s[k]), hi2 = fmax(hi2, s[k]);
  }
  out->amp_first = hi1 - lo1;
  out->amp_last = hi2 - lo2;
  out->decay_1pct = NAN;
  for (int k = K - 1; k >= 0; k--)
    if (fabs(s[k] - fin) > 0.01 * a0) {
      out->decay_1pct =
          k < K - 1 - K / 10 ? tr->t[k + 1] : NAN; /* must settle well before the end */
      break;
    }
  double x0 = 0, x1 = 0, ztop = 0;
  for (int i = 4; i <= 6; i++) {
    x0 += tsg_trajectory_pos(tr, 0, i)[0] / 3;
    x1 += tsg_trajectory_pos(tr, K - 1, i)[0] / 3;
    ztop += tsg_trajectory_pos(tr, K - 1, i)[2] / 3;
  }
  out->drift_x = x1 - x0;
  out->settled_top = ztop;
  double low_end = INFINITY;
  for (int i = 1; i <= tr->n_nodes; i++)
    low_end = fmin(low_end, tsg_trajectory_pos(tr, K - 1, i)[2]);
  out->settled_low = low_end;
  out->rebound = NAN;
  if (contact >= 0) {
    /* after the first contact: the lowest node's highest point once it has left the
       ground again */
    double best = -INFINITY;
    int left = 0;
    for (int k = 0; k < K; k++) {
      if (tr->t[k] <= contact + 0.05) continue;
      double low = INFINITY;
      for (int i = 1; i <= tr->n_nodes; i++)
        low = fmin(low, tsg_trajectory_pos(tr, k, i)[2]);
      if (low > 0) left = 1;
      if (left) best = fmax(best, low);
    }
    out->rebound = left ? best : 0.0;
  }
  bar_and_slack(m, tr, out);
  free(s);
}

/* ---- equilibrium and modes of Ex. 1 -------------------------------------------------- */

/* Frequencies (Hz) and damping ratios of the vacuum and water models, each linearised
 * about its static equilibrium (tsg_modes(), which finds it with tsg_equilibrium()); in
 * still water without buoyancy both equilibria are the same state. */
typedef struct {
  int ok;
  int n;
  double f_vac[32], f_wat[32], z_vac[32], z_wat[32];
  double eq_shift; /* m, largest node distance from the initial geometry to the equilibrium */
} modal;

static void equilibrium_modes(const tsg_model *vac, const tsg_model *wat, modal *md) {
  memset(md, 0, sizeof *md);
  tsg_modes_result rv, rw;
  memset(&rv, 0, sizeof rv);
  memset(&rw, 0, sizeof rw);
  char err[512];
  tsg_model_info info;
  tsg_model_get_info(vac, &info);
  double *xyz0 = malloc(sizeof(double) * 3 * (size_t)info.nodes);
  if (xyz0 && !tsg_model_get_nodes(vac, xyz0) && !tsg_modes(vac, NULL, &rv, err, sizeof err) &&
      !tsg_modes(wat, NULL, &rw, err, sizeof err) && rv.count == rw.count && rv.count > 0) {
    for (int i = 0; i < info.nodes; i++)
      md->eq_shift = fmax(md->eq_shift, dist3(xyz0 + 3 * i, rv.xyz + 3 * i));
    md->ok = 1;
    md->n = rv.count < 32 ? rv.count : 32;
    for (int k = 0; k < md->n; k++) {
      md->f_vac[k] = rv.modes[k].frequency_hz;
      md->f_wat[k] = rw.modes[k].frequency_hz;
      md->z_vac[k] = rv.modes[k].damping_ratio;
      md->z_wat[k] = rw.modes[k].damping_ratio;
    }
  }
  free(xyz0);
  tsg_modes_result_free(&rv);
  tsg_modes_result_free(&rw);
}

/* ---- the report --------------------------------------------------------------------- */

typedef struct {
  int passed, failed;
  FILE *log;
} checks;

static void check(checks *c, int ok, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void check(checks *c, int ok, const char *fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (ok)
    c->passed++;
  else
    c->failed++;
  fprintf(c->log, "- %s %s\n", ok ? "**pass**" : "**FAIL**", buf);
  fprintf(stderr, "%s %s\n", ok ? "ok  " : "FAIL", buf);
}

static void fmt_num(char *buf, size_t n, double v, const char *unit) {
  if (isnan(v))
    snprintf(buf, n, "—");
  else
    snprintf(buf, n, "%.4g %s", v, unit);
}

static void fmt_list(char *buf, size_t n, const int *v, int k) {
  size_t used = 0;
  buf[0] = 0;
  if (!k) snprintf(buf, n, "none");
  for (int i = 0; i < k && used < n; i++)
    used += (size_t)snprintf(buf + used, n - used, "%s%d", i ? ", " : "", v[i]);
}

static void paper_usage(FILE *f) {
  fprintf(f, "usage: tsgflow paper [-o DIR] [--output-dt DT] [--check] [--no-plots] [--movies]\n"
             "\n"
             "Run the numerical study of Chen, Chen, Majji & Skelton, 'Tensegrity system\n"
             "dynamics in fluids' (§6): Ex. 1 free oscillation without and with water, Ex. 2\n"
             "water at rest and at 3 m/s along x, Ex. 3 landing from 1 m without and with\n"
             "water. Writes DIR/<run>/{model.yaml,trajectory.csv,summary.json,*.png} and\n"
             "DIR/REPORT.md (default DIR: out/paper).\n"
             "  --output-dt DT  output interval, s (default 0.01; Ex. 1 and 2 are sampled at\n"
             "                  2 ms at least, their periods being 40-70 ms)\n"
             "  --check         assert the physics the study must show; exit 1 if not\n"
             "  --no-plots      skip the figures\n"
             "  --movies        also a movie of each run, DIR/<run>/run.mp4 (tsgflow animate;\n"
             "                  about a minute of CPU per 1000 frames)\n");
}

/* ---- the study, step by step -------------------------------------------------------- */

typedef struct {
  const char *dir;     /* output directory */
  double output_dt;    /* --output-dt, NAN: the models' own */
  int do_check, plots; /* --check, not --no-plots */
  int movies;          /* --movies */
  tsg_model *models[NCASES];
  tsg_trajectory traj[NCASES];
  cli_run_result res[NCASES];
  measures meas[NCASES];
  modal md;
  tsg_sim_options sim; /* the models' simulation block (all alike) */
  double bar_length;   /* m, of the prism's bars */
  double mb, mA;       /* kg, bar mass and added mass in water */
  double wall_total;   /* s */
} paper_study;

/* What the sections of the report find and the checks assert. */
typedef struct {
  double ratio, pred; /* Ex. 1 period ratio water/vacuum: measured, from the modes */
  double cv, cw, tff; /* Ex. 3 first contacts without/with water, free-fall time */
} findings;

static int parse_args(int argc, char **argv, paper_study *S) {
  S->dir = "out/paper";
  S->output_dt = NAN;
  S->plots = 1;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      paper_usage(stdout);
      return -1;
    } else if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--output")) && i + 1 < argc) {
      S->dir = argv[++i];
    } else if (!strcmp(argv[i], "--output-dt") && i + 1 < argc) {
      char *end;
      S->output_dt = tsg_strtod(argv[++i], &end);
      if (*end || !(S->output_dt > 0)) {
        fprintf(stderr, "tsgflow paper: --output-dt needs a positive number\n");
        return EXIT_USAGE;
      }
    } else if (!strcmp(argv[i], "--check")) {
      S->do_check = 1;
    } else if (!strcmp(argv[i], "--no-plots")) {
      S->plots = 0;
    } else if (!strcmp(argv[i], "--movies")) {
      S->movies = 1;
    } else {
      fprintf(stderr, "tsgflow paper: unknown argument '%s' (try --help)\n", argv[i]);
      return EXIT_USAGE;
    }
  }
  return EXIT_OK;
}

/* Build, save and run case @p c into DIR/<name>/, read its trajectory back and measure
 * it. Returns the exit status. */
static int run_case(paper_study *S, int c) {
  char err[1024], path[8192], sub[4096];
  snprintf(sub, sizeof sub, "%s/%s", S->dir, cases[c].name);
  if (cli_mkdir_p(sub)) {
    fprintf(stderr, "%s: error: cannot create directory\n", sub);
    return EXIT_USAGE;
  }
  snprintf(path, sizeof path, "%s/model.yaml", sub);
  tsg_save_options so = tsg_default_save_options();
  so.name = cases[c].name;
  so.comment = cases[c].title;
  err[0] = 0;
  if (paper_model(&cases[c], &S->models[c], err, sizeof err) || tsg_model_finalize(S->models[c]) ||
      tsg_model_save_with(S->models[c], path, &so, err, sizeof err)) {
    fprintf(stderr, "tsgflow paper: %s: %s\n", cases[c].name,
            err[0] ? err : tsg_model_error(S->models[c]));
    return EXIT_INTERNAL;
  }
  cli_run_args a;
  cli_run_defaults(&a);
  a.model = path;
  a.outdir = sub;
  a.output_dt = S->output_dt;
  /* the oscillations of Ex. 1 and 2 have periods of 40-70 ms: sample them at 2 ms at
     least, so that the measured periods are not aliased whatever --output-dt says */
  if (!cases[c].landing) {
    tsg_sim_options o;
    tsg_model_sim_options(S->models[c], &o);
    double dt = isnan(S->output_dt) ? o.output_dt : S->output_dt;
    a.output_dt = dt < 0.002 ? dt : 0.002;
  }
  a.quiet = 1;
  a.no_progress = 1;
  fprintf(stderr, "tsgflow paper: [%d/%d] %s ... ", c + 1, NCASES, cases[c].title);
  int rc = cli_run_model(&a, &S->res[c]);
  fprintf(stderr, "%s, %.2f s wall\n", rc ? "FAILED" : "done", S->res[c].wall_seconds);
  if (rc) return rc;
  snprintf(path, sizeof path, "%s/trajectory.csv", sub);
  if (tsg_trajectory_read(path, &S->traj[c], err, sizeof err)) {
    fprintf(stderr, "tsgflow paper: %s\n", err);
    return EXIT_INTERNAL;
  }
  /* a pair is measured on the coordinate its first run chose */
  int partner = cases[c].partner;
  measure_run(S->models[c], &S->traj[c], S->res[c].stats.first_ground_contact,
              partner >= 0 ? S->meas[partner].signal_index : -1, &S->meas[c]);
  return EXIT_OK;
}

/* The figures of every run (tsg_plot_run), beside its files. */
static int draw_figures(paper_study *S) {
  char err[1024], sub[4096];
  int code = EXIT_OK;
  for (int c = 0; c < NCASES; c++) {
    snprintf(sub, sizeof sub, "%s/%s", S->dir, cases[c].name);
    tsg_run_plot req;
    memset(&req, 0, sizeof req);
    req.dir = sub;
    req.run = &S->traj[c];
    req.label = cases[c].label;
    req.model = S->models[c];
    if (cases[c].partner >= 0) {
      req.compare = &S->traj[cases[c].partner];
      req.label2 = cases[cases[c].partner].label;
    }
    static tsg_run_plot_result pr; /* large: keep it off the stack */
    if (tsg_plot_run(&req, &pr, err, sizeof err)) {
      fprintf(stderr, "tsgflow paper: figures of %s: %s\n", cases[c].name, err);
      code = EXIT_INTERNAL;
    }
  }
  return code;
}

static void report_runs(const paper_study *S, FILE *f) {
  fprintf(f, "# The paper's numerical study, as tsgflow computes it\n\n");
  fprintf(f,
          "Chen, Chen, Majji & Skelton, *Tensegrity system dynamics in fluids*, §6. "
          "The 3-bar prism of the paper's §6: radius 0.25 m, height 0.5 m, twist 150° "
          "(bar length %.4f m), bars 0.5 kg of diameter 0.04 m, strings k = 2000 N/m, "
          "µ = 0.1 N·s/m, water ρ = 1000 kg/m³, µ = 1.0e-3 Pa·s, ct = cp = ca = 1; "
          "dp45 (ode45's pair), rtol %g, atol %g, output every %g s (Ex. 1 and 2 "
          "every 2 ms at most, to resolve their periods). "
          "Whole study: %.2f s wall on this machine.\n\n",
          S->bar_length, S->sim.rtol, S->sim.atol,
          isnan(S->output_dt) ? S->sim.output_dt : S->output_dt, S->wall_total);
  fprintf(f, "Every figure lives beside its run: `coordinates.png`, `velocities.png` (nodes "
             "4, 5, 6), `bar_length_error.png`, `fixed_node_error.png`, `timelapse.png` "
             "(T = 0, 1, 2 s) and, for the second run of each pair, "
             "`overlay_coordinates.png` and `overlay_velocities.png`.\n\n");
  fprintf(f, "## All runs\n\n| run | steps | rhs evals | wall (s) | max bar-length error "
             "(m) | max constraint error (m) | energy start → end (J) |\n"
             "|---|---|---|---|---|---|---|\n");
  for (int c = 0; c < NCASES; c++)
    fprintf(f, "| %s | %ld | %ld | %.3f | %.2e | %.2e | %.5g → %.5g |\n", cases[c].name,
            S->res[c].stats.steps, S->res[c].stats.rhs_evals, S->res[c].wall_seconds,
            S->res[c].stats.max_bar_length_error, S->res[c].stats.max_constraint_error,
            S->res[c].e0.total, S->res[c].e1.total);
}

static void report_ex1_table(const paper_study *S, FILE *f) {
  char b1[64], b2[64];
  const measures *v = &S->meas[0], *w = &S->meas[1];
  fprintf(f, "\n## Example 1: free oscillation, nodes 1–3 fixed\n\n");
  fprintf(f, "All nine strings start at γ = 5√3 N/m, so the vertical strings are "
             "under-tensioned with respect to self-equilibrium (γ_v = 15 N/m) and the top "
             "moves to a new equilibrium.\n\n");
  fprintf(f, "| quantity | no fluid | in water | paper |\n|---|---|---|---|\n");
  fmt_num(b1, sizeof b1, v->period, "s");
  fmt_num(b2, sizeof b2, w->period, "s");
  fprintf(f, "| dominant period (%s, %s) | %s | %s | not stated |\n", v->signal, w->signal, b1, b2);
  fprintf(f,
          "| amplitude (largest deviation from the final position) | %.3g mm | %.3g mm | "
          "not stated |\n",
          1e3 * v->amp0, 1e3 * w->amp0);
  fprintf(f,
          "| peak-to-peak in the first second → in the last second | %.3g → %.3g mm "
          "(%.0f %% left) | %.3g → %.3g mm (%.0f %% left) | |\n",
          1e3 * v->amp_first, 1e3 * v->amp_last, 100 * v->amp_last / v->amp_first,
          1e3 * w->amp_first, 1e3 * w->amp_last, 100 * w->amp_last / w->amp_first);
  fmt_num(b1, sizeof b1, v->decay_1pct, "s");
  fmt_num(b2, sizeof b2, w->decay_1pct, "s");
  fprintf(f,
          "| decay to 1 %% of the initial amplitude | %s | %s | \"quickly damped\" in "
          "water |\n",
          isnan(v->decay_1pct) ? "not within 5 s" : b1,
          isnan(w->decay_1pct) ? "not within 5 s" : b2);
  fprintf(f, "| max bar-length error | %.2e m | %.2e m | Fig. 3 |\n",
          S->res[0].stats.max_bar_length_error, S->res[1].stats.max_bar_length_error);
  fprintf(f, "| max fixed-node error | %.2e m | %.2e m | Fig. 4 |\n\n",
          S->res[0].stats.max_constraint_error, S->res[1].stats.max_constraint_error);
  fprintf(f,
          "The fixed-node error is exactly zero: fixed coordinates are not integrated "
          "at all but restored from P†d (eq. 59), so the paper's Fig. 4 round-off "
          "(about 1e-15 m) does not arise. The bar-length error grows with the "
          "integration error (dp45 at rtol %g, the paper's Fig. 3 plots the same "
          "quantity); `--project` removes it "
          "(tests/integration/test_projection.c).\n\n",
          S->sim.rtol);
}

/* The modes of Ex. 1 against the measured period ratio; returns the dominant mode. */
static int report_ex1_modes(const paper_study *S, FILE *f, findings *F) {
  const measures *v = &S->meas[0], *w = &S->meas[1];
  const double ratio = w->period / v->period;
  double pred = NAN, fv = NAN, fw = NAN;
  int mode = -1;
  if (S->md.ok && !isnan(v->period)) {
    double best = INFINITY;
    for (int k = 0; k < S->md.n; k++)
      if (fabs(S->md.f_vac[k] - 1.0 / v->period) < best)
        best = fabs(S->md.f_vac[k] - 1.0 / v->period), mode = k;
    fv = S->md.f_vac[mode];
    fw = S->md.f_wat[mode];
    pred = fv / fw;
  }
  fprintf(f,
          "Period ratio water/vacuum: measured **%.4f**. Linearisation about the "
          "equilibrium (found by tsg_equilibrium, %.3g mm from the initial "
          "geometry; modes by tsg_modes from the linearised reduced equations):\n\n",
          ratio, 1e3 * S->md.eq_shift);
  if (S->md.ok) {
    fprintf(f, "| mode | f no fluid (Hz) | ζ no fluid | f water (Hz) | ζ water | ratio |\n"
               "|---|---|---|---|---|---|\n");
    for (int k = 0; k < S->md.n; k++)
      fprintf(f, "| %d%s | %.4f | %.2e | %.4f | %.2e | %.4f |\n", k + 1,
              k == mode ? " (dominant)" : "", S->md.f_vac[k], S->md.z_vac[k], S->md.f_wat[k],
              S->md.z_wat[k], S->md.f_vac[k] / S->md.f_wat[k]);
    fprintf(f,
            "\nThe dominant measured motion is mode %d: predicted ratio **%.4f**, "
            "measured %.4f (%.2f %% apart). Water lengthens the period only through the "
            "added mass; at rest the quadratic drag has no linear part.\n\n",
            mode + 1, pred, ratio, 100 * fabs(ratio - pred) / pred);
  }

  F->ratio = ratio;
  F->pred = pred;
  (void)fv;
  (void)fw;
  return mode;
}

static void report_ex1(const paper_study *S, FILE *f, findings *F) {
  report_ex1_table(S, f);
  const int mode = report_ex1_modes(S, f, F);
  const measures *v = &S->meas[0], *w = &S->meas[1];
  double mb = S->mb, mA = S->mA;
  fprintf(f,
          "With nodes 1–3 fixed every bar turns about its fixed end, so all its "
          "velocity is normal to it and the added mass scales the whole mass matrix: "
          "every mode's period grows by √((mb + mA)/mb) = √((%.3g + %.4g)/%.3g) = "
          "%.4f, which is what both the modes and the measurement show.\n\n",
          mb, mA, mb, sqrt((mb + mA) / mb));
  fprintf(f,
          "The paper shows a free periodic oscillation without fluid and a fast decay "
          "in water. With its stated parameters the motion is sub-millimetre (%.3g mm) "
          "and slow (peak node speeds of a few cm/s), where the quadratic pressure "
          "drag ∝ ‖vn‖² is tiny; the damping of both runs comes mostly from the string "
          "dampers (µ = 0.1 N·s/m). In water the same dampers act on a heavier, slower "
          "structure, so the damping ratio falls (ζ of the dominant mode %.2e → %.2e) "
          "and the water run keeps more of its motion after 5 s (%.0f %% against "
          "%.0f %%): the model does not reproduce the paper's \"quickly damped to its "
          "equilibrium\" with these parameters, and tsgflow reports what the model "
          "gives rather than tuning it. A larger motion (e.g. a stronger initial "
          "imbalance) makes the quadratic drag dominate.\n\n",
          1e3 * v->amp0, mode >= 0 ? S->md.z_vac[mode] : NAN, mode >= 0 ? S->md.z_wat[mode] : NAN,
          100 * w->amp_last / w->amp_first, 100 * v->amp_last / v->amp_first);
}

static void report_ex2(const paper_study *S, FILE *f) {
  char b1[64], b2[64];
  const measures *s0 = &S->meas[2], *s3 = &S->meas[3];
  char sl0[128], sl3[128], sle[128];
  fmt_list(sl0, sizeof sl0, s0->ever_slack, s0->n_ever_slack);
  fmt_list(sl3, sizeof sl3, s3->ever_slack, s3->n_ever_slack);
  fmt_list(sle, sizeof sle, s3->slack_end, s3->n_slack_end);
  fprintf(f, "## Example 2: water at rest and at 3 m/s along x\n\n");
  fprintf(f, "| quantity | water at rest | 3 m/s along x | paper |\n|---|---|---|---|\n");
  fprintf(f,
          "| x-drift of nodes 4–6 at 5 s | %.4g mm | %.4g mm | \"moves towards the "
          "x-direction\" |\n",
          1e3 * s0->drift_x, 1e3 * s3->drift_x);
  fmt_num(b1, sizeof b1, s0->decay_1pct, "s");
  fmt_num(b2, sizeof b2, s3->decay_1pct, "s");
  fprintf(f, "| settles to 1 %% | %s | %s | \"quickly damped\" |\n",
          isnan(s0->decay_1pct) ? "not within 5 s" : b1,
          isnan(s3->decay_1pct) ? "not within 5 s" : b2);
  fprintf(f, "| strings slack at some time | %s | %s | not stated |\n", sl0, sl3);
  fprintf(f, "| strings slack at 5 s | — | %s | |\n\n", sle);
  fprintf(f,
          "Strings are numbered as in the model file: 1–3 bottom triangle, 4–6 top "
          "triangle, 7–9 vertical. The 3 m/s current pushes the bars downstream "
          "(drag ½ρcp d l ‖vn‖² ≈ %.0f N on a bar broadside), the top shifts along +x "
          "until the strings balance the drag, and strings on the upstream side "
          "unload.\n\n",
          0.5 * 1000 * 0.04 * S->bar_length * 9.0);
}

static void report_ex3(const paper_study *S, FILE *f, findings *F) {
  char b1[64], b2[64];
  const measures *lv = &S->meas[4], *lw = &S->meas[5];
  double cv = S->res[4].stats.first_ground_contact, cw = S->res[5].stats.first_ground_contact;
  fprintf(f, "## Example 3: landing from 1 m\n\n");
  fprintf(f, "| quantity | no fluid | in water | paper |\n|---|---|---|---|\n");
  fmt_num(b1, sizeof b1, cv, "s");
  fmt_num(b2, sizeof b2, cw, "s");
  fprintf(f, "| first ground contact | %s | %s | about 0.52 s / 0.84 s |\n", b1, b2);
  fmt_num(b1, sizeof b1, lv->rebound, "m");
  fmt_num(b2, sizeof b2, lw->rebound, "m");
  fprintf(f, "| peak rebound of the lowest node | %s | %s | \"big bouncing\" / damped |\n", b1, b2);
  fprintf(f, "| settled height, mean z of nodes 4–6 at 5 s | %.4g m | %.4g m | |\n",
          lv->settled_top, lw->settled_top);
  fprintf(f, "| lowest node at 5 s | %.4g m | %.4g m | |\n\n", lv->settled_low, lw->settled_low);
  double tff = sqrt(2.0 / 9.81);
  fprintf(f,
          "Free fall from 1 m takes √(2·1/9.81) = %.4f s. The prism starts in "
          "self-equilibrium and gravity acts uniformly on it, so without fluid it falls "
          "rigidly and its bottom nodes touch at %.4f s (%.2g ms from free fall). The "
          "paper's 0.52 s cannot come from a 1 m drop under 9.81 m/s² in vacuum; it "
          "would need a drop of %.2f m. In water the drag, the Taylor friction and the "
          "added mass (mA = ρπ(d/2)²l = %.3f kg per bar against mb = 0.5 kg) slow the "
          "fall: contact at %.4f s against the paper's 0.84 s. The paper's model, and "
          "this run, have no buoyancy: each bar displaces %.3f L, i.e. %.3f kg of "
          "water, so real bars of 0.5 kg would %s.\n\n",
          tff, cv, 1e3 * fabs(cv - tff), 0.5 * 9.81 * 0.52 * 0.52, S->mA, cw,
          1e3 * PI * 0.02 * 0.02 * S->bar_length, 1000 * PI * 0.02 * 0.02 * S->bar_length,
          1000 * PI * 0.02 * 0.02 * S->bar_length > 0.5 ? "float" : "sink");
  F->cv = cv;
  F->cw = cw;
  F->tff = tff;
}

static void report_checks(const paper_study *S, const findings *F, checks *ck, FILE *f) {
  const measures *s0 = &S->meas[2], *s3 = &S->meas[3];
  const double cv = F->cv, cw = F->cw, tff = F->tff, ratio = F->ratio, pred = F->pred;
  fprintf(f, "## Checks\n\n");
  check(ck, fabs(cv - tff) < 1e-3,
        "Ex. 3 without fluid touches the ground at the free-fall time: %.5f s vs %.5f s "
        "(within 1 ms)",
        cv, tff);
  check(ck, cw > cv + 1e-3, "Ex. 3 in water touches later than without: %.4f s > %.4f s", cw, cv);
  check(ck, !isnan(ratio) && ratio > 1.0,
        "Ex. 1 period is longer in water than without fluid: ratio %.4f > 1", ratio);
  check(ck, !isnan(pred) && fabs(ratio - pred) < 0.02 * pred,
        "Ex. 1 measured period ratio %.4f matches the linearisation's %.4f within 2 %%", ratio,
        pred);
  check(ck, s3->drift_x > 0 && s3->drift_x > 10 * fabs(s0->drift_x),
        "Ex. 2 at 3 m/s the top nodes drift along +x: %.4g mm (still water: %.3g mm)",
        1e3 * s3->drift_x, 1e3 * s0->drift_x);
  double worst = 0;
  for (int c = 0; c < NCASES; c++)
    worst = fmax(worst, fmax(S->res[c].stats.max_bar_length_error, S->meas[c].max_bar_err));
  check(ck, worst < 1e-6, "bar-length error below 1e-6 m in every run: %.2e m", worst);
}

/* DIR/REPORT.md: the runs, the three examples, the checks. Returns the exit status. */
static int write_report(paper_study *S) {
  char path[8192];
  snprintf(path, sizeof path, "%s/REPORT.md", S->dir);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "%s: error: cannot write\n", path);
    return EXIT_USAGE;
  }
  checks ck = {0, 0, f};
  findings F;
  memset(&F, 0, sizeof F);
  report_runs(S, f);
  report_ex1(S, f, &F);
  report_ex2(S, f);
  report_ex3(S, f, &F);
  report_checks(S, &F, &ck, f);
  paper_physics(f, /* H4: issue #10 §1, §7 */
                &(paper_physics_in){S->models[1], S->meas[0].period, S->meas[1].period, F.ratio,
                                    F.cv, F.cw, S->meas[3].drift_x, S->output_dt},
                &ck.passed, &ck.failed);
  fprintf(f, "\n%d passed, %d failed\n", ck.passed, ck.failed);
  fclose(f);
  printf("tsgflow paper: %d runs, figures and %s in %.2f s wall; checks: %d passed, %d "
         "failed\n",
         NCASES, path, S->wall_total, ck.passed, ck.failed);
  return S->do_check && ck.failed ? EXIT_INTERNAL : EXIT_OK;
}

/* The figures of the report that come from the models themselves. */
static void model_constants(paper_study *S) {
  /* the prism's three bars are alike: bar 1 stands for them (the getter fills one value
     per bar, hence the arrays) */
  double L[3] = {NAN, NAN, NAN}, mb[3] = {NAN, NAN, NAN}, mA[3] = {NAN, NAN, NAN};
  tsg_model_info info;
  if (tsg_model_get_info(S->models[0], &info) || info.bars != 3 ||
      tsg_model_get_info(S->models[1], &info) || info.bars != 3)
    return;
  tsg_model_get_bar_properties(S->models[0], L, NULL, NULL);
  tsg_model_get_bar_properties(S->models[1], NULL, mb, mA);
  S->bar_length = L[0];
  S->mb = mb[0];
  S->mA = mA[0];
  tsg_model_sim_options(S->models[0], &S->sim);
}

/* A movie of each run (tsgflow animate DIR/<run>), with --movies. */
static int write_movies(const paper_study *S) {
  for (int c = 0; c < NCASES; c++) {
    char sub[4096];
    snprintf(sub, sizeof sub, "%s/%s", S->dir, cases[c].name);
    char name[] = "animate";
    char *av[] = {name, sub, NULL};
    int rc = cmd_animate(2, av);
    if (rc) return rc;
  }
  return EXIT_OK;
}

int cmd_paper(int argc, char **argv) {
  static paper_study S; /* large: keep it off the stack */
  memset(&S, 0, sizeof S);
  int code = parse_args(argc, argv, &S);
  if (code) return code < 0 ? EXIT_OK : code;
  if (cli_mkdir_p(S.dir)) {
    fprintf(stderr, "%s: error: cannot create the output directory\n", S.dir);
    return EXIT_USAGE;
  }
  double w_start = cli_wall_now();
  for (int c = 0; c < NCASES && code == EXIT_OK; c++)
    code = run_case(&S, c);
  if (code == EXIT_OK) model_constants(&S);
  if (code == EXIT_OK && S.plots) code = draw_figures(&S);
  if (code == EXIT_OK && S.movies) code = write_movies(&S);
  if (code == EXIT_OK) equilibrium_modes(S.models[0], S.models[1], &S.md);
  S.wall_total = cli_wall_now() - w_start;
  if (code == EXIT_OK) code = write_report(&S);
  for (int c = 0; c < NCASES; c++) {
    tsg_trajectory_free(&S.traj[c]);
    tsg_model_destroy(&S.models[c]);
  }
  return code;
}
