/* tsgflow run: simulate a model file, write trajectory.csv and summary.json. */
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
#include "io/output.h"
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
  a->method = -1;
  a->solver = -1;
  a->project = -1;
  a->checkpoint_every = NAN;
}

/* The options of a run with checkpoints, kept beside the checkpoint so that --resume
 * continues with the same ones: "key value" lines. */
typedef struct {
  tsg_sim_options o;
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
          r->o.t_end, r->o.output_dt, r->o.rtol, r->o.atol, (int)r->o.method, (int)r->o.solver,
          r->o.project, r->o.max_steps, r->o.min_step, r->o.max_drift, r->every, r->row);
  for (int k = 0; k < rf->ns; k++)
    fprintf(f, " %d", rf->ever[k]);
  fputc('\n', f);
  return ferror(f) ? -1 : 0;
}

static int write_resume(const cli_rundir *d, const run_resume *r, const char *ever, int ns) {
  char *path = cli_rundir_path(d, "checkpoint.opts");
  resume_file rf = {r, ever, ns};
  int e = path ? tsgi_write_atomic(path, resume_fill, &rf) : ENOMEM;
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
              &r->o.t_end, &r->o.output_dt, &r->o.rtol, &r->o.atol, &method, &solver, &r->o.project,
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

/* Keep the header and the first @p rows rows of a CSV file; reopen it for appending. */
static FILE *truncate_rows(const char *path, long rows) {
  FILE *f = fopen(path, "r+");
  if (!f) return NULL;
  long lines = 0, pos = 0;
  int c;
  while (lines < rows + 1 && (c = fgetc(f)) != EOF) {
    pos++;
    if (c == '\n') lines++;
  }
  if (lines < rows + 1 || ftruncate(fileno(f), pos) || fseek(f, pos, SEEK_SET)) {
    fclose(f);
    return NULL;
  }
  return f;
}

/* --resume continues with the checkpoint's options: --t-end may move the end (past the
   checkpoint, checked once its time is known); the options that would change the
   integration (and so the continuation of the saved run) are refused. */
static int resume_options(const cli_run_args *a, tsg_sim_options *o) {
  const struct {
    const char *name;
    int given;
    double now, saved;
  } fixed[] = {{"--rtol", !isnan(a->rtol), a->rtol, o->rtol},
               {"--atol", !isnan(a->atol), a->atol, o->atol},
               {"--output-dt", !isnan(a->output_dt), a->output_dt, o->output_dt},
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
static int check_run_options(const tsg_sim_options *o) {
  if (!(o->t_end > 0) || !(o->rtol > 0 && o->rtol < 1) || !(o->atol > 0) || !(o->output_dt > 0) ||
      !isfinite(o->t_end)) {
    fprintf(stderr, "tsgflow run: t-end, rtol (< 1), atol and output-dt must be > 0\n");
    return -1;
  }
  double rows = o->t_end / o->output_dt;
  if (!(rows <= RUN_MAX_ROWS)) {
    fprintf(stderr,
            "tsgflow run: output-dt %g s gives %.3g output rows up to t-end %g s, more than "
            "the limit of %.0f; choose a larger output-dt\n",
            o->output_dt, rows, o->t_end, RUN_MAX_ROWS);
    return -1;
  }
  return 0;
}

static int run_model(const cli_run_args *a, cli_run_result *res, cli_rundir *rd);

int cli_run_model(const cli_run_args *a, cli_run_result *res) {
  cli_rundir rd = {.dir = NULL, .lock_fd = -1};
  int code = run_model(a, res, &rd);
  cli_rundir_close(&rd);
  return code;
}

static int run_model(const cli_run_args *a, cli_run_result *res, cli_rundir *rd) {
  memset(res, 0, sizeof *res);
  char err[1024];
  tsg_model *m = NULL;
  tsg_status st =
      tsg_model_load(a->model, &m, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s\n", err);
    return cli_exit_for(st);
  }
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  if (!isnan(a->t_end)) o.t_end = a->t_end;
  if (!isnan(a->rtol)) o.rtol = a->rtol;
  if (!isnan(a->atol)) o.atol = a->atol;
  if (!isnan(a->output_dt)) o.output_dt = a->output_dt;
  if (a->method >= 0) o.method = (tsg_method)a->method;
  if (a->solver >= 0) o.solver = (tsg_solver)a->solver;
  if (a->project >= 0) o.project = a->project;
  if (!a->resume && check_run_options(&o)) {
    tsg_model_destroy(&m);
    return EXIT_USAGE;
  }
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  char *ever = calloc((size_t)info.strings + 1, 1);
  run_resume rr;
  memset(&rr, 0, sizeof rr);
  rr.every = a->checkpoint_every > 0 ? a->checkpoint_every : 0;
  if (!ever) {
    tsg_model_destroy(&m);
    return EXIT_INTERNAL;
  }
  if (a->resume) {
    rr.o = o;
    if (read_resume(a->outdir, &rr, ever, info.strings)) {
      fprintf(stderr, "%s: error: no usable checkpoint to resume from (checkpoint.opts)\n",
              a->outdir);
      free(ever);
      tsg_model_destroy(&m);
      return EXIT_USAGE;
    }
    o = rr.o;
    if (resume_options(a, &o) || check_run_options(&o)) {
      free(ever);
      tsg_model_destroy(&m);
      return EXIT_USAGE;
    }
  }
  /* outputs must be writable before the run starts; one writer; never over an input */
  char *path = NULL, *csvpath = NULL, *ckpt = NULL;
  int rc = cli_rundir_open(rd, a->outdir);
  if (!rc && !a->resume) rc = cli_rundir_guard_input(rd, a->model);
  if (rc) {
    free(ever);
    tsg_model_destroy(&m);
    return rc;
  }
  signal(SIGXFSZ, SIG_IGN); /* a file size limit: EFBIG, reported like a full disk */
  /* a model the solver refuses (too large, singular) leaves no files behind */
  tsg_sim *sim = NULL;
  st = tsg_sim_create(m, &o, &sim, err, sizeof err);
  if (st) {
    fprintf(stderr, "%s: error: %s\n", a->model, err);
    free(ever);
    tsg_model_destroy(&m);
    return cli_exit_for(st);
  }
  char hash[32];
  csvpath = cli_rundir_keep(rd, "trajectory.csv");
  path = cli_rundir_keep(rd, "model.yaml");
  ckpt = cli_rundir_keep(rd, "checkpoint");
  if (!csvpath || !path || !ckpt) exit(EXIT_INTERNAL);
  if (!a->resume && (rc = cli_rundir_begin(rd, a->model, 0, hash)) != 0) {
    free(ever);
    tsg_sim_destroy(&sim);
    tsg_model_destroy(&m);
    return rc;
  }
  /* when resuming, the rows after the checkpoint are cut once its time is known */
  FILE *csv = a->resume ? fopen(csvpath, "r+") : cli_rundir_create(rd, "trajectory.csv");
  if (!csv) {
    fprintf(stderr, "%s: error: cannot %s: %s\n", csvpath, a->resume ? "reopen" : "write",
            strerror(errno));
    free(ever);
    tsg_sim_destroy(&sim);
    tsg_model_destroy(&m);
    return EXIT_USAGE;
  }
  /* with --set, the copy is the model as overridden (what --resume reloads) */
  if (a->n_overrides ? tsg_model_save(m, path, NULL, 0) != TSG_OK
                     : cli_rundir_copy_model(rd, a->model)) {
    fprintf(stderr, "%s: error: cannot write a copy of the model\n", path);
    fclose(csv);
    free(ever);
    tsg_sim_destroy(&sim);
    tsg_model_destroy(&m);
    return EXIT_USAGE;
  }
  tsgi_summary sum;
  memset(&sum, 0, sizeof sum);
  tsg_sim_get_energy(sim, &sum.e0); /* at t = 0, also when resuming */
  if (a->resume && tsg_sim_restore(sim, ckpt)) {
    fprintf(stderr, "%s: error: %s\n", ckpt, tsg_sim_error(sim));
    fclose(csv);
    free(ever);
    tsg_sim_destroy(&sim);
    tsg_model_destroy(&m);
    return EXIT_USAGE;
  }
  if (a->resume && !(tsg_sim_time(sim) >= 0 && tsg_sim_time(sim) < o.t_end)) {
    fprintf(stderr,
            "%s: error: the checkpoint is at t = %g s, not within the run (0 to t-end %g s)\n",
            cli_escaped(ckpt), tsg_sim_time(sim), o.t_end);
    fclose(csv);
    free(ever);
    tsg_sim_destroy(&sim);
    tsg_model_destroy(&m);
    return EXIT_USAGE;
  }
  if (a->resume && (rc = cli_rundir_begin(rd, a->model, 1, hash)) != 0) {
    fclose(csv);
    free(ever);
    tsg_sim_destroy(&sim);
    tsg_model_destroy(&m);
    return rc;
  }
  if (a->resume) {
    /* the row of the saved state, from its time: the options file may be one behind */
    rr.row = lround(tsg_sim_time(sim) / o.output_dt);
    fclose(csv);
    csv = truncate_rows(csvpath, rr.row + 1);
    if (!csv) {
      fprintf(stderr, "%s: error: too few rows to resume at t = %g s\n", csvpath,
              tsg_sim_time(sim));
      free(ever);
      tsg_sim_destroy(&sim);
      tsg_model_destroy(&m);
      return EXIT_USAGE;
    }
  }
  if (!a->quiet)
    printf("tsgflow run: %s: %d bars, %d strings, %d nodes, %d constraint rows, %d dof; "
           "%s, rtol %g, atol %g, to t = %g s\n",
           a->model, info.bars, info.strings, info.nodes, info.constraint_rows, info.dof,
           tsgi_method_name(o.method), o.rtol, o.atol, o.t_end);
  fflush(stdout);
  int N = info.nodes;
  double *xyz = malloc(sizeof(double) * 3 * (size_t)N + 1);
  double *vel = malloc(sizeof(double) * 3 * (size_t)N + 1);
  double *ten = malloc(sizeof(double) * (size_t)info.strings + 1);
  int *slack = malloc(sizeof(int) * (size_t)info.strings + 1);
  int *everl = malloc(sizeof(int) * (size_t)info.strings + 1);
  if (!xyz || !vel || !ten || !slack || !everl) {
    fprintf(stderr, "tsgflow run: out of memory\n");
    exit(EXIT_INTERNAL);
  }
  if (!a->resume) tsgi_csv_header(csv, N);
  active_sim = sim;
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  int show = !a->quiet && !a->no_progress && isatty(2);
  double w0 = cli_wall_now(), last_draw = w0;
  long K = (long)floor(o.t_end / o.output_dt + 1e-9);
  int extra = fabs((double)K * o.output_dt - o.t_end) > 1e-9 * o.t_end; /* t_end off grid */
  tsg_status run_st = TSG_OK;
  char io_reason[4200] = "";
  long k0 = a->resume ? rr.row + 1 : 0;
  int rows = (int)k0, drew = 0;
  double t_done = a->resume ? tsg_sim_time(sim) : 0;
  double next_ckpt = t_done + rr.every;
  long good = ftell(csv); /* end of the last complete row */
  for (long k = k0; k <= K + extra; k++) {
    double t = k <= K ? (double)k * o.output_dt : o.t_end;
    if (k == K && !extra) t = o.t_end;
    if (stop_signal) { /* also between rows that need no integrator step */
      snprintf(io_reason, sizeof io_reason, "interrupted by signal %d at t = %.9g s",
               (int)stop_signal, t_done);
      run_st = TSG_ERR_INTERRUPTED;
      break;
    }
    run_st = tsg_sim_advance(sim, t);
    if (run_st) break;
    tsg_sim_get_state(sim, xyz, vel);
    tsgi_csv_row(csv, t, N, xyz, vel);
    if (fflush(csv) || ferror(csv)) {
      int e = errno;
      cli_rundir_trim(csv, good); /* no torn row */
      snprintf(io_reason, sizeof io_reason, "at t = %.9g s: %s: cannot write: %s", t,
               cli_escaped(csvpath), strerror(e));
      fprintf(stderr, "%s: error: cannot write: %s\n", cli_escaped(csvpath), strerror(e));
      run_st = TSG_ERR_IO;
      break;
    }
    good = ftell(csv);
    rows++;
    t_done = t;
    tsg_sim_get_tensions(sim, ten);
    for (int s = 0; s < info.strings; s++)
      if (ten[s] == 0.0) ever[s] = 1;
    if (rr.every > 0 && t >= next_ckpt - 1e-9 * o.output_dt && k < K + extra) {
      rr.o = o;
      rr.row = k;
      /* the state first, then the options: a kill between the two leaves options that
         --resume corrects from the state's own time */
      if (tsg_sim_save(sim, ckpt) || write_resume(rd, &rr, ever, info.strings)) {
        snprintf(io_reason, sizeof io_reason, "%s: cannot write the checkpoint", a->outdir);
        fprintf(stderr, "%s: error: cannot write the checkpoint\n", a->outdir);
        run_st = TSG_ERR_IO;
        break;
      }
      next_ckpt += rr.every;
    }
    double now = cli_wall_now();
    if (show && now - w0 > 1.0 && now - last_draw > 0.1) {
      progress(t, o.t_end, now - w0, 0);
      last_draw = now;
      drew = 1;
    }
  }
  double wall = cli_wall_now() - w0;
  if (drew) progress(t_done, o.t_end, wall, 1);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  active_sim = NULL;
  fclose(csv);
  if (run_st == TSG_ERR_INTERRUPTED && rows > 0) {
    /* stop cleanly: a checkpoint at the last row written */
    rr.o = o;
    rr.row = rows - 1;
    if (!tsg_sim_save(sim, ckpt) && !write_resume(rd, &rr, ever, info.strings))
      fprintf(stderr, "%s: checkpoint written at t = %g s; continue with tsgflow run --resume %s\n",
              a->model, t_done, a->outdir);
  }
  tsg_sim_get_energy(sim, &sum.e1);
  tsg_sim_get_stats(sim, &sum.stats);
  tsg_sim_get_tensions(sim, ten);
  for (int s = 0; s < info.strings; s++) {
    if (ten[s] == 0.0) slack[sum.n_slack++] = s + 1;
    if (ever[s]) everl[sum.n_ever_slack++] = s + 1;
  }
  sum.slack = slack;
  sum.ever_slack = everl;
  sum.status = run_st == TSG_OK ? "ok" : run_st == TSG_ERR_INTERRUPTED ? "interrupted" : "failed";
  const char *reason = io_reason[0] ? io_reason : run_st ? tsg_sim_error(sim) : NULL;
  sum.reason = reason;
  sum.model = a->model;
  sum.model_hash = hash[0] ? hash : NULL;
  sum.method = tsgi_method_name(o.method);
  sum.solver = tsgi_solver_name(o.solver);
  sum.options = o;
  sum.info = info;
  sum.t_reached = t_done;
  sum.wall_seconds = wall;
  sum.rows = rows;
  int wrote = tsgi_summary_write(cli_rundir_keep(rd, "summary.json"), &sum) == 0;
  res->wall_seconds = wall;
  res->stats = sum.stats;
  res->e0 = sum.e0;
  res->e1 = sum.e1;
  res->t_reached = t_done;
  int code = EXIT_OK;
  if (run_st) {
    if (run_st != TSG_ERR_IO)
      fprintf(stderr, "%s: error: simulation %s: %s\n", a->model,
              run_st == TSG_ERR_INTERRUPTED ? "interrupted" : "failed", reason);
    fprintf(stderr, "%s: kept %d rows up to t = %g s in %s\n", a->model, rows, t_done, csvpath);
    code = EXIT_SIMFAIL;
  } else if (!a->quiet) {
    printf("simulated %g s in %.3f s wall: %ld steps, %ld rhs evaluations\n", o.t_end, wall,
           sum.stats.steps, sum.stats.rhs_evals);
    printf("max bar-length error %.3g m, max constraint error %.3g m\n",
           sum.stats.max_bar_length_error, sum.stats.max_constraint_error);
    if (sum.stats.first_ground_contact >= 0)
      printf("first ground contact at t = %.6f s\n", sum.stats.first_ground_contact);
    double works =
        sum.e1.work_damping + sum.e1.work_fluid + sum.e1.work_ground + sum.e1.work_friction;
    printf("energy: initial %.6g J, final %.6g J, dissipated by dampers %.3g J, fluid %.3g J, "
           "ground %.3g J, friction %.3g J (balance error %.2g J)\n",
           sum.e0.total, sum.e1.total, 0.0 - sum.e1.work_damping, 0.0 - sum.e1.work_fluid,
           0.0 - sum.e1.work_ground, 0.0 - sum.e1.work_friction,
           sum.e1.total - sum.e0.total - works);
    printf("wrote %s (%d rows) and %s/summary.json\n", csvpath, rows, a->outdir);
  }
  if (!wrote) {
    fprintf(stderr, "%s: error: cannot write summary.json\n", a->outdir);
    if (!code) code = EXIT_INTERNAL;
  }
  free(xyz);
  free(vel);
  free(ten);
  free(ever);
  free(slack);
  free(everl);
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&m);
  return code;
}

static void run_usage(FILE *f) {
  fprintf(f, "usage: tsgflow run MODEL [options]\n"
             "\n"
             "Simulate MODEL (a tsgflow/1 YAML or JSON file) and write DIR/trajectory.csv\n"
             "(positions and velocities of every node at each output time) and\n"
             "DIR/summary.json (counters, errors, energies); DIR/model.yaml is a copy of MODEL.\n"
             "Options override the model's `simulation:` block.\n"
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
      if (!v || tsgi_method_parse(v, &mm)) {
        fprintf(stderr, "tsgflow run: unknown method '%s' (dp45, verner65, fehlberg78, bdf)\n",
                v ? v : "");
        return EXIT_USAGE;
      }
      a.method = (int)mm;
      i++;
    } else if (!strcmp(s, "--solver")) {
      tsg_solver ss;
      if (!v || tsgi_solver_parse(v, &ss)) {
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
