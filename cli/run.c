/* tsgflow run: simulate a model file and record its outputs (trajectory.csv or
 * results.h5, the other quantities, VTK frames) and summary.json. The run is a sequence
 * of steps on one run_ctx: load and options, the run directory and the simulation, the
 * checkpoint of a resume, the output files, the integration loop, the summary. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_run.h"
#include "rundir.h"
#include "tsgflow.h"

static tsg_sim *volatile active_sim;
static volatile sig_atomic_t stop_signal; /* checked between output rows too */

static void on_signal(int sig) {
  stop_signal = sig;
  tsg_sim *s = active_sim;
  if (s) tsg_sim_interrupt(s);
}

double cli_wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_mkdir_p(const char *dir) {
  char buf[4096];
  if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf) return -1;
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = 0;
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  if (mkdir(buf, 0777) && errno != EEXIST) return -1;
  struct stat st;
  return stat(buf, &st) == 0 && S_ISDIR(st.st_mode) ? 0 : -1;
}

static void progress(double t, double t_end, double wall, int done) {
  int width = 30, fill = (int)(width * (t / t_end) + 0.5);
  if (fill > width) fill = width;
  double eta = t > 0 ? wall * (t_end - t) / t : 0;
  fprintf(stderr, "\r[");
  for (int i = 0; i < width; i++)
    fputc(i < fill ? '#' : '.', stderr);
  fprintf(stderr, "] %3.0f%%  t = %.3f / %.3f s  wall %.1f s  eta %.1f s ", 100.0 * t / t_end, t,
          t_end, wall, eta);
  if (done) fputc('\n', stderr);
  fflush(stderr);
}

void cli_run_defaults(cli_run_args *a) {
  memset(a, 0, sizeof *a);
  a->t_end = a->rtol = a->atol = a->output_dt = NAN;
  a->output_format = -1;
  a->vtk = -1;
  a->method = -1;
  a->solver = -1;
  a->project = -1;
  a->checkpoint_every = NAN;
}

/* The options of a run with checkpoints, kept beside the checkpoint so that --resume
 * continues with the same ones: "key value" lines. */
typedef struct {
  tsg_sim_options o;
  double dt; /* output interval */
  double every;
  long row; /* index of the output row at the checkpoint time */
} run_resume;

typedef struct {
  const run_resume *r;
  const char *ever;
  int ns;
} resume_file;

static int resume_fill(FILE *f, void *ctx) {
  const resume_file *rf = ctx;
  const run_resume *r = rf->r;
  fprintf(f,
          "t_end %a\noutput_dt %a\nrtol %a\natol %a\nmethod %d\nsolver %d\nproject %d\n"
          "max_steps %ld\nmin_step %a\nmax_drift %a\nevery %a\nrow %ld\never",
          r->o.t_end, r->dt, r->o.rtol, r->o.atol, (int)r->o.method, (int)r->o.solver, r->o.project,
          r->o.max_steps, r->o.min_step, r->o.max_drift, r->every, r->row);
  for (int k = 0; k < rf->ns; k++)
    fprintf(f, " %d", rf->ever[k]);
  fputc('\n', f);
  return ferror(f) ? -1 : 0;
}

static int write_resume(const cli_rundir *d, const run_resume *r, const char *ever, int ns) {
  char *path = cli_rundir_path(d, "checkpoint.opts");
  resume_file rf = {r, ever, ns};
  int e = path ? tsg_write_atomic(path, resume_fill, &rf) : ENOMEM;
  free(path);
  return e ? -1 : 0;
}

static int read_resume(const char *dir, run_resume *r, char *ever, int ns) {
  char path[4096];
  snprintf(path, sizeof path, "%s/checkpoint.opts", dir);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  int method = 0, solver = 0, ok;
  ok = fscanf(f,
              " t_end %la output_dt %la rtol %la atol %la method %d solver %d project %d "
              "max_steps %ld min_step %la max_drift %la every %la row %ld ever",
              &r->o.t_end, &r->dt, &r->o.rtol, &r->o.atol, &method, &solver, &r->o.project,
              &r->o.max_steps, &r->o.min_step, &r->o.max_drift, &r->every, &r->row) == 12;
  for (int k = 0; k < ns && ok; k++) {
    int v = 0;
    ok = fscanf(f, "%d", &v) == 1;
    ever[k] = (char)v;
  }
  fclose(f);
  r->o.method = (tsg_method)method;
  r->o.solver = (tsg_solver)solver;
  return ok ? 0 : -1;
}

/* Everything one run holds, passed from step to step. */
typedef struct {
  const cli_run_args *a;
  cli_rundir *rd;
  tsg_model *m;
  tsg_sim *sim;
  tsg_output *w;
  tsg_sim_options o;
  tsg_output_options out;
  tsg_output_format fmt_used; /* the format the writer chose */
  double dt;                  /* output interval, s */
  tsg_model_info info;
  run_resume rr;
  char *ever; /* per string: slack at some output row */
  char hash[32];
  char *ckpt;      /* DIR/checkpoint */
  char main[4200]; /* DIR/trajectory.csv or DIR/results.h5 */
  tsg_energy e0;
  /* the integration */
  tsg_status st;
  char reason[4400];
  long rows;
  double t_done, wall;
} run_ctx;

/* --resume continues with the checkpoint's options: --t-end may move the end (past the
   checkpoint, checked once its time is known); the options that would change the
   integration (and so the continuation of the saved run) are refused. */
static int resume_options(const cli_run_args *a, run_ctx *c) {
  tsg_sim_options *o = &c->o;
  const struct {
    const char *name;
    int given;
    double now, saved;
  } fixed[] = {{"--rtol", !isnan(a->rtol), a->rtol, o->rtol},
               {"--atol", !isnan(a->atol), a->atol, o->atol},
               {"--output-dt", !isnan(a->output_dt), a->output_dt, c->dt},
               {"--method", a->method >= 0, a->method, (double)o->method},
               {"--solver", a->solver >= 0, a->solver, (double)o->solver},
               {"--project", a->project >= 0, a->project, (double)o->project}};
  for (size_t i = 0; i < sizeof fixed / sizeof *fixed; i++)
    if (fixed[i].given && fixed[i].now != fixed[i].saved) {
      fprintf(stderr,
              "tsgflow run: %s cannot change on --resume (the run continues with the options "
              "it was started with, %s/checkpoint.opts); only --t-end may\n",
              fixed[i].name, cli_escaped(a->outdir));
      return -1;
    }
  if (!isnan(a->t_end)) o->t_end = a->t_end;
  return 0;
}

/* Options a run can keep: positive, and a row count that fits (output_dt 1e-300 would
   ask for 1e300 rows). */
#define RUN_MAX_ROWS 100000000.0
static int check_run_options(const tsg_sim_options *o, double dt) {
  if (!(o->t_end > 0) || !(o->rtol > 0 && o->rtol < 1) || !(o->atol > 0) || !(dt > 0) ||
      !isfinite(o->t_end)) {
    fprintf(stderr, "tsgflow run: t-end, rtol (< 1), atol and output-dt must be > 0\n");
    return -1;
  }
  double rows = o->t_end / dt;
  if (!(rows <= RUN_MAX_ROWS)) {
    fprintf(stderr,
            "tsgflow run: output-dt %g s gives %.3g output rows up to t-end %g s, more than "
            "the limit of %.0f; choose a larger output-dt\n",
            dt, rows, o->t_end, RUN_MAX_ROWS);
    return -1;
  }
  return 0;
}

/* Step 1: the model (with --set overrides) and the options: the model's, then the
   command line's. */
static int load_model(run_ctx *c) {
  const cli_run_args *a = c->a;
  char err[1024];
  tsg_status st =
      tsg_model_load_ex(a->model, NULL, 0, a->overrides, a->n_overrides, &c->m, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s\n", err);
    return cli_exit_for(st);
  }
  tsg_sim_options *o = &c->o;
  tsg_model_sim_options(c->m, o);
  tsg_model_output_options(c->m, &c->out);
  c->dt = c->out.dt;
  if (!isnan(a->t_end)) o->t_end = a->t_end;
  if (!isnan(a->rtol)) o->rtol = a->rtol;
  if (!isnan(a->atol)) o->atol = a->atol;
  if (!isnan(a->output_dt)) c->dt = a->output_dt;
  if (a->method >= 0) o->method = (tsg_method)a->method;
  if (a->solver >= 0) o->solver = (tsg_solver)a->solver;
  if (a->project >= 0) o->project = a->project;
  if (a->output_format >= 0) c->out.format = (tsg_output_format)a->output_format;
  if (a->quantities) c->out.quantities = a->quantities;
  if (a->vtk >= 0) c->out.vtk = a->vtk;
  tsg_model_get_info(c->m, &c->info);
  c->ever = calloc((size_t)c->info.strings + 1, 1);
  if (!c->ever) return EXIT_INTERNAL;
  c->rr.every = a->checkpoint_every > 0 ? a->checkpoint_every : 0;
  if (a->resume) return 0;
  return check_run_options(o, c->dt) ? EXIT_USAGE : 0;
}

/* Step 2 (--resume): the options the run was started with, from checkpoint.opts. */
static int resume_setup(run_ctx *c) {
  const cli_run_args *a = c->a;
  c->rr.o = c->o;
  if (read_resume(a->outdir, &c->rr, c->ever, c->info.strings)) {
    fprintf(stderr, "%s: error: no usable checkpoint to resume from (checkpoint.opts)\n",
            a->outdir);
    return EXIT_USAGE;
  }
  c->o = c->rr.o;
  c->dt = c->rr.dt;
  if (resume_options(a, c) || check_run_options(&c->o, c->dt)) return EXIT_USAGE;
  return 0;
}

/* Step 3: the run directory (locked, never over an input) and the simulation; a model
   the solver refuses (too large, singular) leaves no files behind. */
static int open_run(run_ctx *c) {
  const cli_run_args *a = c->a;
  int rc = cli_rundir_open(c->rd, a->outdir);
  if (!rc && !a->resume) rc = cli_rundir_guard_input(c->rd, a->model);
  if (rc) return rc;
  signal(SIGXFSZ, SIG_IGN); /* a file size limit: EFBIG, reported like a full disk */
  c->ckpt = cli_rundir_keep(c->rd, "checkpoint");
  char err[1024];
  c->o.output_dt = c->dt; /* until the interval leaves tsg_sim_options (H2) */
  tsg_status st = tsg_sim_create(c->m, &c->o, &c->sim, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s: error: %s\n", a->model, err);
    return cli_exit_for(st);
  }
  if (a->resume) return 0;
  if ((rc = cli_rundir_begin(c->rd, a->model, 0, c->hash)) != 0) return rc;
  /* with --set, the copy is the model as overridden (what --resume reloads) */
  char *path = cli_rundir_keep(c->rd, "model.yaml");
  if (a->n_overrides ? tsg_model_save(c->m, path, NULL, 0) != TSG_OK
                     : cli_rundir_copy_model(c->rd, a->model)) {
    fprintf(stderr, "%s: error: cannot write a copy of the model\n", path);
    return EXIT_USAGE;
  }
  return 0;
}

/* Step 4 (--resume): the saved state, before any output file is touched. */
static int restore(run_ctx *c) {
  const char *ckpt = c->ckpt;
  tsg_status st = tsg_sim_restore(c->sim, ckpt);
  if (st) {
    fprintf(stderr, "%s: error: %s\n", cli_escaped(ckpt), tsg_sim_error(c->sim));
    return st == TSG_ERR_INPUT || st == TSG_ERR_IO ? EXIT_USAGE : cli_exit_for(st);
  }
  double t = tsg_sim_time(c->sim);
  if (!(t >= 0 && t < c->o.t_end)) {
    fprintf(stderr,
            "%s: error: the checkpoint is at t = %g s, not within the run (0 to t-end %g s)\n",
            cli_escaped(ckpt), t, c->o.t_end);
    return EXIT_USAGE;
  }
  /* the row of the saved state, from its time: the options file may be one behind */
  c->rr.row = lround(t / c->dt);
  return cli_rundir_begin(c->rd, c->a->model, 1, c->hash);
}

/* The model's text and the options, for the attributes of results.h5. */
static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 65536, n = 0, k;
  char *s = malloc(cap + 1);
  while (s && (k = fread(s + n, 1, cap - n, f)) > 0)
    if ((n += k) == cap) {
      char *t = realloc(s, 2 * cap + 1);
      if (!t) break;
      s = t, cap *= 2;
    }
  fclose(f);
  if (s) s[n] = 0;
  return s;
}

/* Step 5: the output files (cut back to the checkpoint's row on --resume). */
static int open_outputs(run_ctx *c) {
  const cli_run_args *a = c->a;
  char opts[1024], err[4400];
  snprintf(opts, sizeof opts,
           "method %s\nsolver %s\nrtol %.17g\natol %.17g\nt_end %.17g\noutput_dt %.17g\n"
           "project %d\nformat %s\n",
           tsg_method_name(c->o.method), tsg_solver_name(c->o.solver), c->o.rtol, c->o.atol,
           c->o.t_end, c->dt, c->o.project, tsg_format_name(c->out.format));
  char *text = read_text(a->model);
  tsg_output_meta meta = {text, opts, a->resume ? c->rr.row + 1 : -1};
  c->out.dt = c->dt;
  tsg_status st = tsg_output_open(c->m, &c->out, a->outdir, &meta, &c->w, err, sizeof err);
  free(text);
  if (st) {
    fprintf(stderr, "%s: error: %s\n", a->model, err);
    return st == TSG_ERR_NOMEM ? EXIT_INTERNAL : EXIT_USAGE;
  }
  snprintf(c->main, sizeof c->main, "%s", tsg_output_main_file(c->w));
  long cols = tsg_output_columns(c->m, &c->out);
  if (!a->quiet && c->out.format == TSG_FORMAT_AUTO &&
      tsg_output_format_used(c->w) == TSG_FORMAT_HDF5)
    printf("tsgflow run: %ld columns per row is more than %d: writing %s instead of "
           "trajectory.csv (--output-format csv keeps CSV)\n",
           cols, TSG_OUTPUT_AUTO_COLUMNS, tsg_output_main_file(c->w));
  c->rows = tsg_output_rows(c->w);
  c->fmt_used = tsg_output_format_used(c->w);
  return 0;
}

static void print_header(const run_ctx *c) {
  const tsg_model_info *i = &c->info;
  if (c->a->quiet) return;
#define PLURAL(n) ((n) == 1 ? "" : "s")
  printf("tsgflow run: %s: %d bar%s, %d string%s, %d node%s, %d constraint row%s, %d dof; "
         "%s, rtol %g, atol %g, to t = %g s\n",
         c->a->model, i->bars, PLURAL(i->bars), i->strings, PLURAL(i->strings), i->nodes,
         PLURAL(i->nodes), i->constraint_rows, PLURAL(i->constraint_rows), i->dof,
         tsg_method_name(c->o.method), c->o.rtol, c->o.atol, c->o.t_end);
#undef PLURAL
  fflush(stdout);
}

/* One output row at time t: the files, the strings ever slack, a checkpoint when due. */
static int record_row(run_ctx *c, double *ten, long k, int last, double *next_ckpt) {
  double t = tsg_sim_time(c->sim);
  if ((c->st = tsg_output_write(c->w, c->sim)) != TSG_OK) {
    snprintf(c->reason, sizeof c->reason, "at t = %.9g s: %s", t, tsg_output_error(c->w));
    const char *e = tsg_output_error(c->w), *sep = strstr(e, ": cannot ");
    if (c->st == TSG_ERR_IO && sep) /* "FILE: error: cannot write: why" */
      fprintf(stderr, "%.*s: error:%s\n", (int)(sep - e), e, sep + 1);
    else if (c->st == TSG_ERR_IO)
      fprintf(stderr, "%s: error: %s\n", c->a->model, e);
    return -1;
  }
  c->rows++;
  c->t_done = t;
  tsg_sim_get_tensions(c->sim, ten);
  for (int s = 0; s < c->info.strings; s++)
    if (ten[s] == 0.0) c->ever[s] = 1;
  if (c->rr.every > 0 && t >= *next_ckpt - 1e-9 * c->dt && !last) {
    c->rr.o = c->o;
    c->rr.dt = c->dt;
    c->rr.row = k;
    /* the state first, then the options: a kill between the two leaves options that
       --resume corrects from the state's own time */
    if (tsg_sim_save(c->sim, c->ckpt) || write_resume(c->rd, &c->rr, c->ever, c->info.strings)) {
      snprintf(c->reason, sizeof c->reason, "%s: cannot write the checkpoint", c->a->outdir);
      fprintf(stderr, "%s: error: cannot write the checkpoint\n", c->a->outdir);
      c->st = TSG_ERR_IO;
      return -1;
    }
    *next_ckpt += c->rr.every;
  }
  return 0;
}

/* Step 6: advance from output time to output time (rows from the integrator's dense
   output), recording each; SIGINT/SIGTERM stop between steps or rows. */
static void integrate(run_ctx *c, double *ten) {
  const tsg_sim_options *o = &c->o;
  active_sim = c->sim;
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  int show = !c->a->quiet && !c->a->no_progress && isatty(2), drew = 0;
  double w0 = cli_wall_now(), last_draw = w0;
  long K = (long)floor(o->t_end / c->dt + 1e-9);
  int extra = fabs((double)K * c->dt - o->t_end) > 1e-9 * o->t_end; /* t_end off grid */
  c->t_done = c->a->resume ? tsg_sim_time(c->sim) : 0;
  double next_ckpt = c->t_done + c->rr.every;
  for (long k = c->rows; k <= K + extra; k++) {
    double t = k <= K ? (double)k * c->dt : o->t_end;
    if (k == K && !extra) t = o->t_end;
    if (stop_signal) { /* also between rows that need no integrator step */
      snprintf(c->reason, sizeof c->reason, "interrupted by signal %d at t = %.9g s",
               (int)stop_signal, c->t_done);
      c->st = TSG_ERR_INTERRUPTED;
      break;
    }
    if ((c->st = tsg_sim_advance(c->sim, t)) != TSG_OK) break;
    if (record_row(c, ten, k, k == K + extra, &next_ckpt)) break;
    double now = cli_wall_now();
    if (show && now - w0 > 1.0 && now - last_draw > 0.1) {
      progress(t, o->t_end, now - w0, 0);
      last_draw = now;
      drew = 1;
    }
  }
  c->wall = cli_wall_now() - w0;
  if (drew) progress(c->t_done, o->t_end, c->wall, 1);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  active_sim = NULL;
}

/* After an interrupt: a checkpoint at the last row written. */
static void checkpoint_on_stop(run_ctx *c) {
  if (c->st != TSG_ERR_INTERRUPTED || c->rows <= 0) return;
  c->rr.o = c->o;
  c->rr.dt = c->dt;
  c->rr.row = c->rows - 1;
  if (!tsg_sim_save(c->sim, c->ckpt) && !write_resume(c->rd, &c->rr, c->ever, c->info.strings))
    fprintf(stderr, "%s: checkpoint written at t = %g s; continue with tsgflow run --resume %s\n",
            c->a->model, c->t_done, c->a->outdir);
}

/* Step 7: summary.json. Returns 0 when it was written. */
static int write_summary(run_ctx *c, tsg_run_summary *sum, double *ten, int *slack, int *everl) {
  const cli_run_args *a = c->a;
  memset(sum, 0, sizeof *sum);
  sum->e0 = c->e0;
  tsg_sim_get_energy(c->sim, &sum->e1);
  tsg_sim_get_stats(c->sim, &sum->stats);
  tsg_sim_get_tensions(c->sim, ten);
  for (int s = 0; s < c->info.strings; s++) {
    if (ten[s] == 0.0) slack[sum->n_slack++] = s + 1;
    if (c->ever[s]) everl[sum->n_ever_slack++] = s + 1;
  }
  sum->slack = slack;
  sum->ever_slack = everl;
  sum->status = c->st == TSG_OK ? "ok" : c->st == TSG_ERR_INTERRUPTED ? "interrupted" : "failed";
  sum->reason = c->reason[0] ? c->reason : c->st ? tsg_sim_error(c->sim) : NULL;
  sum->model = a->model;
  sum->model_hash = c->hash[0] ? c->hash : NULL;
  sum->overrides = a->overrides;
  sum->n_overrides = a->n_overrides;
  sum->options = c->o;
  sum->output_dt = c->dt;
  sum->info = c->info;
  sum->t_reached = c->t_done;
  sum->wall_seconds = c->wall;
  sum->rows = (int)c->rows;
  sum->output_format = c->fmt_used;
  sum->output_quantities = c->out.quantities;
  sum->output_vtk = c->out.vtk;
  return tsg_run_summary_write(cli_rundir_keep(c->rd, "summary.json"), sum) == TSG_OK ? 0 : -1;
}

static void print_report(const run_ctx *c, const tsg_run_summary *sum) {
  const tsg_energy *e0 = &sum->e0, *e1 = &sum->e1;
  printf("simulated %g s in %.3f s wall: %ld steps, %ld rhs evaluations\n", c->o.t_end, c->wall,
         sum->stats.steps, sum->stats.rhs_evals);
  printf("max bar-length error %.3g m, max constraint error %.3g m\n",
         sum->stats.max_bar_length_error, sum->stats.max_constraint_error);
  if (sum->stats.storm_steps > 0)
    printf("event storm: string slack/taut switches were left to the error control in %ld of "
           "%ld steps (%ld switches located; docs/numerics.md 4.4)\n",
           sum->stats.storm_steps, sum->stats.steps, sum->stats.events);
  if (sum->stats.first_ground_contact >= 0)
    printf("first ground contact at t = %.6f s\n", sum->stats.first_ground_contact);
  double works = e1->work_damping + e1->work_fluid + e1->work_ground + e1->work_friction;
  /* fluid books (H4, issue #10 §6): only drag dissipates; the rest of the fluid's work is an
     exchange (added mass, buoyancy, waves, the current) that may have either sign */
  printf("energy: initial %.6g J, final %.6g J, dissipated by dampers %.3g J, fluid drag %.3g J, "
         "ground %.3g J, friction %.3g J; exchanged with the fluid %.3g J, fluid kinetic energy "
         "%.3g J (balance error %.2g J)\n",
         e0->total, e1->total, 0.0 - e1->work_damping, 0.0 - e1->work_fluid_dissipation,
         0.0 - e1->work_ground, 0.0 - e1->work_friction, e1->work_fluid_exchange, e1->fluid_kinetic,
         e1->total - e0->total - works);
  printf("wrote %s (%ld rows) and %s/summary.json\n", c->main, c->rows, c->a->outdir);
}

/* Steps 6-7 and the exit status. */
static int run_and_report(run_ctx *c, cli_run_result *res) {
  size_t S = (size_t)c->info.strings;
  double *ten = malloc(sizeof(double) * S + 1);
  int *slack = malloc(sizeof(int) * S + 1), *everl = malloc(sizeof(int) * S + 1);
  if (!ten || !slack || !everl) {
    fprintf(stderr, "tsgflow run: out of memory\n");
    exit(EXIT_INTERNAL);
  }
  print_header(c);
  integrate(c, ten);
  tsg_status closed = tsg_output_close(&c->w) ? TSG_ERR_IO : TSG_OK;
  if (closed && !c->st) {
    c->st = TSG_ERR_IO;
    snprintf(c->reason, sizeof c->reason, "%s: cannot close the output files", c->a->outdir);
  }
  checkpoint_on_stop(c);
  tsg_run_summary sum;
  int wrote = write_summary(c, &sum, ten, slack, everl) == 0;
  res->wall_seconds = c->wall;
  res->stats = sum.stats;
  res->e0 = sum.e0;
  res->e1 = sum.e1;
  res->t_reached = c->t_done;
  int code = EXIT_OK;
  if (c->st) {
    if (c->st != TSG_ERR_IO)
      fprintf(stderr, "%s: error: simulation %s: %s\n", c->a->model,
              c->st == TSG_ERR_INTERRUPTED ? "interrupted" : "failed", sum.reason);
    fprintf(stderr, "%s: kept %ld rows up to t = %g s in %s\n", c->a->model, c->rows, c->t_done,
            c->main);
    code = EXIT_SIMFAIL;
  } else if (!c->a->quiet) {
    print_report(c, &sum);
  }
  if (!wrote) {
    fprintf(stderr, "%s: error: cannot write summary.json\n", c->a->outdir);
    if (!code) code = EXIT_INTERNAL;
  }
  free(ten);
  free(slack);
  free(everl);
  return code;
}

int cli_run_model(const cli_run_args *a, cli_run_result *res) {
  memset(res, 0, sizeof *res);
  cli_rundir rd;
  memset(&rd, 0, sizeof rd);
  rd.lock_fd = -1;
  run_ctx c;
  memset(&c, 0, sizeof c);
  c.a = a;
  c.rd = &rd;
  int code = load_model(&c);
  if (!code && a->resume) code = resume_setup(&c);
  if (!code) code = open_run(&c);
  if (!code) tsg_sim_get_energy(c.sim, &c.e0); /* at t = 0, also when resuming */
  if (!code && a->resume) code = restore(&c);
  if (!code) code = open_outputs(&c);
  if (!code) code = run_and_report(&c, res);
  tsg_output_close(&c.w);
  free(c.ever);
  tsg_sim_destroy(&c.sim);
  tsg_model_destroy(&c.m);
  cli_rundir_close(&rd);
  return code;
}

static void run_usage(FILE *f) {
  fprintf(f, "usage: tsgflow run MODEL [options]\n"
             "\n"
             "Simulate MODEL (a tsgflow/1 YAML or JSON file) and write DIR/trajectory.csv\n"
             "(positions and velocities of every node at each output time; DIR/results.h5\n"
             "with --output-format hdf5 or above 1000 columns), one DIR/QUANTITY.csv per\n"
             "other recorded quantity, and DIR/summary.json (counters, errors, energies);\n"
             "DIR/model.yaml is a copy of MODEL. Options override the model's `simulation:`\n"
             "and `output:` blocks (docs/outputs.md).\n"
             "\n"
             "  -o, --output DIR     output directory (default: out/<model name>)\n"
             "  --t-end T            end time, s\n"
             "  --output-dt DT       output interval, s\n"
             "  --rtol R             relative tolerance\n"
             "  --atol A             absolute tolerance (m and m/s)\n"
             "  --method M           dp45 (default), verner65, fehlberg78, bdf\n"
             "  --solver S           constraint solver: auto, lu, pi (the paper's), sparse\n"
             "  --project            project onto the bar lengths after every step\n"
             "  --checkpoint-every S write DIR/checkpoint every S simulated seconds (the\n"
             "                       integrator restarts there, so a resumed run is identical)\n"
             "  --resume DIR         continue the run in DIR from its last checkpoint,\n"
             "                       appending to its trajectory.csv\n"
             "  --set PATH=VALUE     override a value of the model, e.g. --set\n"
             "                       fluid.velocity=[1,0,0] --set strings.*.stiffness=1e5\n"
             "                       (docs/model-format.md, \"Overrides\"); repeatable\n"
             "  --output-format F    csv, hdf5 or auto (default: the model's output: block,\n"
             "                       else csv up to 1000 columns per row, hdf5 above)\n"
             "  --quantities LIST    what to record, comma-separated: positions, velocities,\n"
             "                       tensions, bar_forces, constraint_forces, fluid_forces,\n"
             "                       energy, contacts (default: positions,velocities)\n"
             "  --vtk                also write DIR/vtk/frame_NNNNN.vtp and DIR/run.pvd\n"
             "                       (ParaView)\n"
             "  --quiet              print nothing but errors\n"
             "  --no-progress        no progress bar\n"
             "\n"
             "SIGINT/SIGTERM stop the run cleanly: outputs are flushed and a checkpoint is\n"
             "written at the last output row.\n"
             "\n"
             "exit status: 0 ok, 2 bad input or usage, 3 the simulation failed or was\n"
             "interrupted (the rows written so far are kept and summary.json says why)\n");
}

static int parse_double(const char *opt, const char *v, double *out) {
  char *end;
  errno = 0;
  double x = v ? strtod(v, &end) : 0;
  if (!v || errno || end == v || *end || !isfinite(x)) {
    fprintf(stderr, "tsgflow run: %s needs a number, got '%s'\n", opt, v ? v : "");
    return -1;
  }
  *out = x;
  return 0;
}

int cmd_run(int argc, char **argv) {
  cli_run_args a;
  cli_run_defaults(&a);
  static char outbuf[4096];
  for (int i = 1; i < argc; i++) {
    const char *s = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(s, "-h") || !strcmp(s, "--help")) {
      run_usage(stdout);
      return EXIT_OK;
    } else if (!strcmp(s, "-o") || !strcmp(s, "--output")) {
      if (!v) {
        fprintf(stderr, "tsgflow run: %s needs a directory\n", s);
        return EXIT_USAGE;
      }
      a.outdir = v;
      i++;
    } else if (!strcmp(s, "--t-end")) {
      if (parse_double(s, v, &a.t_end)) return EXIT_USAGE;
      i++;
    } else if (!strcmp(s, "--output-dt")) {
      if (parse_double(s, v, &a.output_dt)) return EXIT_USAGE;
      i++;
    } else if (!strcmp(s, "--rtol")) {
      if (parse_double(s, v, &a.rtol)) return EXIT_USAGE;
      i++;
    } else if (!strcmp(s, "--atol")) {
      if (parse_double(s, v, &a.atol)) return EXIT_USAGE;
      i++;
    } else if (!strcmp(s, "--method")) {
      tsg_method mm;
      if (!v || tsg_method_from_name(v, &mm)) {
        fprintf(stderr, "tsgflow run: unknown method '%s' (dp45, verner65, fehlberg78, bdf)\n",
                v ? v : "");
        return EXIT_USAGE;
      }
      a.method = (int)mm;
      i++;
    } else if (!strcmp(s, "--solver")) {
      tsg_solver ss;
      if (!v || tsg_solver_from_name(v, &ss)) {
        fprintf(stderr, "tsgflow run: unknown solver '%s' (auto, lu, pi, sparse)\n", v ? v : "");
        return EXIT_USAGE;
      }
      a.solver = (int)ss;
      i++;
    } else if (!strcmp(s, "--project")) {
      a.project = 1;
    } else if (!strcmp(s, "--quiet")) {
      a.quiet = 1;
    } else if (!strcmp(s, "--checkpoint-every")) {
      if (parse_double(s, v, &a.checkpoint_every)) return EXIT_USAGE;
      if (!(a.checkpoint_every > 0)) {
        fprintf(stderr, "tsgflow run: --checkpoint-every needs a positive time in s\n");
        return EXIT_USAGE;
      }
      i++;
    } else if (!strcmp(s, "--resume")) {
      if (!v) {
        fprintf(stderr, "tsgflow run: --resume needs the directory of the run\n");
        return EXIT_USAGE;
      }
      a.resume = 1;
      a.outdir = v;
      i++;
    } else if (!strcmp(s, "--set")) { /* H8: overrides, kept in argv's order */
      static const char *sets[256];
      if (!v || a.n_overrides == 256) {
        fprintf(stderr, "tsgflow run: --set needs PATH=VALUE (at most 256 of them)\n");
        return EXIT_USAGE;
      }
      sets[a.n_overrides++] = v;
      a.overrides = sets;
      i++;
    } else if (!strcmp(s, "--output-format")) {
      tsg_output_format f;
      if (!v || tsg_format_parse(v, &f)) {
        fprintf(stderr, "tsgflow run: unknown output format '%s' (csv, hdf5, auto)\n", v ? v : "");
        return EXIT_USAGE;
      }
      a.output_format = (int)f;
      i++;
    } else if (!strcmp(s, "--quantities")) {
      char qerr[256];
      if (!v || tsg_quantities_parse(v, &a.quantities, qerr, sizeof qerr)) {
        fprintf(stderr, "tsgflow run: --quantities: %s\n", v ? qerr : "needs a list");
        return EXIT_USAGE;
      }
      i++;
    } else if (!strcmp(s, "--vtk")) {
      a.vtk = 1;
    } else if (!strcmp(s, "--no-progress")) {
      a.no_progress = 1;
    } else if (s[0] == '-' && s[1]) {
      fprintf(stderr, "tsgflow run: unknown option '%s' (try tsgflow run --help)\n", s);
      return EXIT_USAGE;
    } else if (!a.model) {
      a.model = s;
    } else {
      fprintf(stderr, "tsgflow run: more than one model given ('%s')\n", s);
      return EXIT_USAGE;
    }
  }
  if (a.resume) {
    if (a.n_overrides) {
      fprintf(stderr, "tsgflow run: --set and --resume: DIR/model.yaml holds the overrides\n");
      return EXIT_USAGE;
    }
    if (a.model) {
      fprintf(stderr, "tsgflow run: --resume takes the run's directory, not a model\n");
      return EXIT_USAGE;
    }
    snprintf(outbuf, sizeof outbuf, "%s/model.yaml", a.outdir);
    a.model = outbuf;
    cli_run_result r;
    return cli_run_model(&a, &r);
  }
  if (!a.model) {
    run_usage(stderr);
    return EXIT_USAGE;
  }
  if (!a.outdir) {
    const char *base = strrchr(a.model, '/');
    base = base ? base + 1 : a.model;
    snprintf(outbuf, sizeof outbuf, "out/%s", base);
    char *dot = strrchr(outbuf, '.');
    if (dot && dot > outbuf + 4) *dot = 0;
    a.outdir = outbuf;
  }
  cli_run_result r;
  return cli_run_model(&a, &r);
}
