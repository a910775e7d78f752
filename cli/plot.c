/* tsgflow plot: draw the figures of a run directory (see docs/plots.md). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "tsgflow.h"
#include "tsgflow_plot.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: tsgflow plot DIR [--nodes LIST] [--times LIST] [--model FILE]\n"
          "                        [--label NAME] [--compare DIR2 [--label2 NAME]]\n"
          "\n"
          "Draw the figures of a run: reads DIR/trajectory.csv (or DIR/results.h5 of an\n"
          "HDF5 run) and the run's model\n"
          "(DIR/model.yaml, written by `tsgflow run`, or --model FILE) and writes PNG\n"
          "files into DIR, listing them on stdout:\n"
          "  coordinates.png          x, y, z (m) of the chosen nodes against time (s)\n"
          "  velocities.png           their velocities (m/s) against time\n"
          "  bar_length_error.png     |‖n_j - n_i‖ - l(0)| (m) of every bar, log scale *\n"
          "  fixed_node_error.png     distance (m) of each fixed node from where it is\n"
          "                           fixed, log scale (only if the model fixes nodes) *\n"
          "  timelapse.png            3D views of the structure at the chosen times *\n"
          "  overlay_coordinates.png  with --compare: both runs on shared axes, DIR\n"
          "  overlay_velocities.png   solid and DIR2 dashed\n"
          "(* needs the model; without one these are skipped with a note on stderr)\n"
          "\n"
          "options:\n"
          "  --nodes LIST     comma-separated 1-based nodes, at most %d (default 4,5,6 if\n"
          "                   the model has at least 6 nodes, else all of them)\n"
          "  --times LIST     comma-separated times (s) of the time-lapse views, at most %d,\n"
          "                   each within the run; the nearest output time is drawn\n"
          "                   (default 0,1,2, or start, middle and end of a shorter run)\n"
          "  --model FILE     the run's model (default DIR/model.yaml)\n"
          "  --label NAME     name of the run in titles and legends (default: DIR's name)\n"
          "  --compare DIR2   a second run (same model size) for the overlay figures\n"
          "  --label2 NAME    name of the second run (default: DIR2's name)\n"
          "  -h, --help       this help\n"
          "\n"
          "trajectory.csv: header t, n1_x, n1_y, n1_z, ..., then n1_vx, n1_vy, n1_vz, ...;\n"
          "one row per output time. A partial last line (a run that failed) is dropped.\n"
          "\n"
          "exit status: 0 ok, 1 internal error, 2 bad arguments or unreadable input\n",
          TSG_FIG_MAX_NODES, TSG_FIG_MAX_TIMES);
}

static int usage_error(const char *fmt, const char *arg) {
  fprintf(stderr, "tsgflow plot: ");
  fprintf(stderr, fmt, arg);
  fprintf(stderr, " (try tsgflow plot --help)\n");
  return EXIT_USAGE;
}

/* Parse "4,5,6" into at most max ints >= 1. Returns the count or -1. */
static int parse_int_list(const char *s, int *out, int max) {
  int n = 0;
  const char *p = s;
  for (;;) {
    char *end;
    errno = 0;
    long v = strtol(p, &end, 10);
    if (end == p || errno || v < 1 || v > 1000000000L || n >= max) return -1;
    out[n++] = (int)v;
    if (*end == 0) return n;
    if (*end != ',') return -1;
    p = end + 1;
  }
}

/* Parse "0,1,2.5" into at most max finite doubles >= 0. Returns the count or -1. */
static int parse_double_list(const char *s, double *out, int max) {
  int n = 0;
  const char *p = s;
  for (;;) {
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    if (end == p || errno || !isfinite(v) || v < 0 || n >= max) return -1;
    out[n++] = v;
    if (*end == 0) return n;
    if (*end != ',') return -1;
    p = end + 1;
  }
}

/* Last component of a directory path (trailing slashes ignored), into buf. */
static const char *dir_name(const char *dir, char *buf, size_t size) {
  size_t l = strlen(dir);
  while (l > 1 && dir[l - 1] == '/')
    l--;
  size_t b = l;
  while (b > 0 && dir[b - 1] != '/')
    b--;
  snprintf(buf, size, "%.*s", (int)(l - b), dir + b);
  if (!buf[0] || !strcmp(buf, ".")) {
    char cwd[4096];
    if (getcwd(cwd, sizeof cwd)) return dir_name(cwd, buf, size);
    snprintf(buf, size, "run");
  }
  return buf;
}

static int is_dir(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* Read DIR/results.h5 (a run without trajectory.csv) into @p tr: the figures need every
 * node's positions and velocities, so a run that recorded a selection is refused. */
static int read_results_h5(const char *dir, tsg_trajectory *tr) {
  char err[512];
  tsg_results r;
  memset(&r, 0, sizeof r);
  tsg_status st = tsg_results_read(dir, &r, err, sizeof err);
  if (st) {
    fprintf(stderr, "tsgflow plot: %s\n", err);
    return cli_exit_for(st);
  }
  int all = r.vel != NULL && r.rows > 0;
  for (int i = 0; all && i < r.nodes; i++)
    all = r.node_ids[i] == i + 1;
  if (!all) {
    fprintf(stderr,
            "tsgflow plot: %s/results.h5: the figures need the positions and velocities of "
            "every node (record them with --quantities positions,velocities and no node "
            "selection)\n",
            dir);
    tsg_results_free(&r);
    return EXIT_USAGE;
  }
  memset(tr, 0, sizeof *tr);
  tr->n_nodes = r.nodes, tr->n_rows = r.rows;
  tr->t = r.t, tr->pos = r.xyz, tr->vel = r.vel; /* same layout, ownership moves */
  r.t = r.xyz = r.vel = NULL;
  tsg_results_free(&r);
  return EXIT_OK;
}

/* Read DIR/trajectory.csv (or DIR/results.h5 when the run wrote HDF5 only); prints the
 * error and returns an exit status on failure. */
static int read_run(const char *dir, tsg_trajectory *tr) {
  if (!is_dir(dir)) {
    fprintf(stderr, "tsgflow plot: %s: %s\n", dir,
            access(dir, F_OK) ? "no such directory" : "not a directory");
    return EXIT_USAGE;
  }
  char path[4096], err[512];
  if (snprintf(path, sizeof path, "%s/trajectory.csv", dir) >= (int)sizeof path) {
    fprintf(stderr, "tsgflow plot: %s: path too long\n", dir);
    return EXIT_USAGE;
  }
  if (access(path, F_OK) != 0) {
    char h5[4096];
    if (snprintf(h5, sizeof h5, "%s/results.h5", dir) < (int)sizeof h5 && access(h5, F_OK) == 0)
      return read_results_h5(dir, tr);
  }
  tsg_status st = tsg_trajectory_read(path, tr, err, sizeof err);
  if (st) {
    fprintf(stderr, "tsgflow plot: %s\n", err);
    return cli_exit_for(st);
  }
  if (tr->truncated)
    fprintf(stderr,
            "tsgflow plot: note: %s ends with a partial line (did the run fail?); "
            "it was dropped, %d rows up to t = %.6g s are drawn\n",
            path, tr->n_rows, tr->t[tr->n_rows - 1]);
  return EXIT_OK;
}

int cmd_plot(int argc, char **argv) {
  const char *dir = NULL, *model_path = NULL, *compare = NULL, *label = NULL, *label2 = NULL;
  int nodes[TSG_FIG_MAX_NODES], n_nodes = 0;
  double times[TSG_FIG_MAX_TIMES];
  int n_times = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      usage(stdout);
      return EXIT_OK;
    }
    static const char *const with_value[] = {"--nodes", "--times",  "--model",
                                             "--label", "--label2", "--compare"};
    const char *opt = NULL, *val = NULL;
    for (size_t k = 0; k < sizeof with_value / sizeof with_value[0] && !opt; k++) {
      const size_t l = strlen(with_value[k]);
      if (!strncmp(a, with_value[k], l) && (a[l] == 0 || a[l] == '=')) {
        opt = with_value[k];
        if (a[l] == '=')
          val = a + l + 1;
        else if (i + 1 < argc)
          val = argv[++i];
        else
          return usage_error("%s needs a value", opt);
      }
    }
    if (!opt) {
      if (a[0] == '-' && a[1]) return usage_error("unknown option '%s'", a);
      if (dir) return usage_error("more than one directory ('%s')", a);
      dir = a;
      continue;
    }
    if (!*val) return usage_error("%s needs a value", opt);
    if (!strcmp(opt, "--nodes")) {
      n_nodes = parse_int_list(val, nodes, TSG_FIG_MAX_NODES);
      if (n_nodes < 0)
        return usage_error("--nodes '%s': expected up to 10 comma-separated node numbers >= 1",
                           val);
    } else if (!strcmp(opt, "--times")) {
      n_times = parse_double_list(val, times, TSG_FIG_MAX_TIMES);
      if (n_times < 0)
        return usage_error("--times '%s': expected up to 6 comma-separated times >= 0 (s)", val);
    } else if (!strcmp(opt, "--model")) {
      model_path = val;
    } else if (!strcmp(opt, "--label")) {
      label = val;
    } else if (!strcmp(opt, "--label2")) {
      label2 = val;
    } else {
      compare = val;
    }
  }
  if (!dir) return usage_error("%s", "no run directory given");
  if (label2 && !compare) return usage_error("%s", "--label2 needs --compare");

  int rc = EXIT_OK;
  tsg_trajectory run, other;
  memset(&run, 0, sizeof run);
  memset(&other, 0, sizeof other);
  tsg_model *model = NULL;
  char name1[256], name2[256], err[1024], implicit[4096];

  rc = read_run(dir, &run);
  if (rc) goto done;
  if (compare) {
    rc = read_run(compare, &other);
    if (rc) goto done;
  }

  /* the model: --model FILE must be readable; DIR/model.yaml is optional */
  const int explicit_model = model_path != NULL;
  if (!explicit_model) {
    snprintf(implicit, sizeof implicit, "%s/model.yaml", dir);
    model_path = implicit;
  }
  if (access(model_path, R_OK)) {
    if (explicit_model) {
      fprintf(stderr, "tsgflow plot: cannot read %s: %s\n", model_path, strerror(errno));
      rc = EXIT_USAGE;
      goto done;
    }
    fprintf(stderr,
            "tsgflow plot: note: no %s; drawing only the figures that do not need "
            "the model (use --model FILE)\n",
            model_path);
    model_path = NULL;
  }
  if (model_path) {
    err[0] = 0;
    tsg_status st = tsg_model_load(model_path, &model, err, sizeof err);
    if (st) {
      if (explicit_model && st != TSG_ERR_IO) {
        fprintf(stderr, "tsgflow plot: %s\n", err[0] ? err : tsg_status_string(st));
        rc = cli_exit_for(st);
        goto done;
      }
      fprintf(stderr,
              "tsgflow plot: note: cannot load the model (%s); drawing only the figures "
              "that do not need it\n",
              err[0] ? err : tsg_status_string(st));
      model = NULL;
    }
  }

  tsg_run_plot req;
  memset(&req, 0, sizeof req);
  req.dir = dir;
  req.run = &run;
  req.label = label ? label : dir_name(dir, name1, sizeof name1);
  req.model = model;
  req.compare = compare ? &other : NULL;
  req.label2 = compare ? (label2 ? label2 : dir_name(compare, name2, sizeof name2)) : NULL;
  if (compare && !label2 && !label && !strcmp(req.label, req.label2)) {
    req.label = "A"; /* two runs with the same directory name */
    req.label2 = "B";
  }
  req.nodes = nodes;
  req.n_nodes = n_nodes;
  req.times = times;
  req.n_times = n_times;
  static tsg_run_plot_result res; /* large (paths): not on the stack */
  err[0] = 0;
  tsg_status st = tsg_plot_run(&req, &res, err, sizeof err);
  for (int i = 0; i < res.n_written; i++)
    printf("%s\n", res.written[i]);
  fflush(stdout);
  for (int i = 0; i < res.n_notes; i++)
    fprintf(stderr, "tsgflow plot: skipped %s\n", res.notes[i]);
  if (st) {
    fprintf(stderr, "tsgflow plot: %s\n", err[0] ? err : tsg_status_string(st));
    rc = cli_exit_for(st);
  }
done:
  tsg_model_destroy(&model);
  tsg_trajectory_free(&run);
  tsg_trajectory_free(&other);
  return rc;
}
