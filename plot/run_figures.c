/* The figures of a run: derived quantities (bar length and fixed-node errors) and the
 * set of PNG files that `tsgflow plot` writes. See tsgflow_plot.h. */
#include "plot_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- derived quantities ------------------------------------------------------------ */

/* Sizes of a finalised model (zeroed when it is not finalised). */
static tsg_model_info info_of(const tsg_model *m) {
  tsg_model_info info;
  memset(&info, 0, sizeof info);
  if (tsg_model_get_info(m, &info)) memset(&info, 0, sizeof info);
  return info;
}

/* Initial node positions (3 × nodes, malloc'ed), or NULL. */
static double *initial_nodes(const tsg_model *m, int n_nodes) {
  double *xyz = malloc(sizeof(double) * 3 * (size_t)n_nodes + 1);
  if (xyz && tsg_model_get_nodes(m, xyz)) {
    free(xyz);
    return NULL;
  }
  return xyz;
}

/* Merge fix constraint @p con into the table of fixed nodes (slot_of: node -> entry). */
static void add_fixed(const tsg_constraint_def *con, const double *xyz0, int *slot_of, int *n,
                      int *nodes, unsigned *axes, double *at, int cap) {
  const int node = con->nodes[0];
  const unsigned ax = con->axes ? con->axes & TSG_AXES_ALL : TSG_AXES_ALL;
  int slot = slot_of[node];
  if (slot < 0) {
    slot = slot_of[node] = (*n)++;
    if (slot < cap) {
      if (nodes) nodes[slot] = node;
      if (axes) axes[slot] = 0;
      if (at) memcpy(at + 3 * slot, xyz0 + 3 * (node - 1), 3 * sizeof(double));
    }
  }
  if (slot < cap) {
    if (axes) axes[slot] |= ax;
    if (at && con->has_at)
      for (int k = 0; k < 3; k++)
        if (ax & (1u << k)) at[3 * slot + k] = con->at[k];
  }
}

tsg_status tsg_plot_fixed_nodes(const tsg_model *m, int *nodes, unsigned *axes, double *at, int cap,
                                int *count) {
  if (!m || !count) return TSG_ERR_ARG;
  const tsg_model_info info = info_of(m);
  int *slot_of = malloc(sizeof(int) * (size_t)(info.nodes + 1)); /* node -> entry */
  double *xyz0 = initial_nodes(m, info.nodes);
  tsg_status st = slot_of && xyz0 ? TSG_OK : TSG_ERR_NOMEM;
  for (int i = 0; !st && i <= info.nodes; i++)
    slot_of[i] = -1;
  int n = 0;
  for (int c = 0; !st && c < info.constraints; c++) {
    tsg_constraint_def con;
    st = tsg_model_get_constraint(m, c, &con);
    if (st || con.kind != TSG_FIX) continue;
    if (con.nodes[0] < 1 || con.nodes[0] > info.nodes)
      st = TSG_ERR_INPUT;
    else
      add_fixed(&con, xyz0, slot_of, &n, nodes, axes, at, cap);
  }
  free(slot_of);
  free(xyz0);
  *count = n;
  return st;
}

tsg_status tsg_plot_bar_length_errors(const tsg_model *m, const tsg_trajectory *tr, double *out) {
  if (!m || !tr || !out) return TSG_ERR_ARG;
  const tsg_model_info info = info_of(m);
  if (info.nodes != tr->n_nodes) return TSG_ERR_INPUT;
  int *bars = malloc(sizeof(int) * 2 * (size_t)info.bars + 1);
  double *xyz0 = initial_nodes(m, info.nodes);
  tsg_status st = bars && xyz0 ? tsg_model_get_topology(m, bars, NULL) : TSG_ERR_NOMEM;
  for (int b = 0; !st && b < info.bars; b++) {
    const int i = bars[2 * b], j = bars[2 * b + 1];
    if (i < 1 || j < 1 || i > info.nodes || j > info.nodes) {
      st = TSG_ERR_INPUT;
      break;
    }
    double d[3];
    v3_sub(xyz0 + 3 * (j - 1), xyz0 + 3 * (i - 1), d);
    const double l0 = v3_norm(d);
    for (int k = 0; k < tr->n_rows; k++) {
      v3_sub(tsg_trajectory_pos(tr, k, j), tsg_trajectory_pos(tr, k, i), d);
      out[(size_t)b * (size_t)tr->n_rows + (size_t)k] = fabs(v3_norm(d) - l0);
    }
  }
  free(bars);
  free(xyz0);
  return st;
}

tsg_status tsg_plot_fixed_node_errors(const tsg_model *m, const tsg_trajectory *tr, double *out) {
  if (!m || !tr || !out) return TSG_ERR_ARG;
  if (info_of(m).nodes != tr->n_nodes) return TSG_ERR_INPUT;
  int nf = 0;
  tsg_status st = tsg_plot_fixed_nodes(m, NULL, NULL, NULL, 0, &nf);
  if (st || nf == 0) return st;
  int *nodes = malloc(sizeof(int) * (size_t)nf);
  unsigned *axes = malloc(sizeof(unsigned) * (size_t)nf);
  double *at = malloc(sizeof(double) * 3 * (size_t)nf);
  if (!nodes || !axes || !at) {
    st = TSG_ERR_NOMEM;
    goto done;
  }
  st = tsg_plot_fixed_nodes(m, nodes, axes, at, nf, &nf);
  if (st) goto done;
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < tr->n_rows; k++) {
      const double *p = tsg_trajectory_pos(tr, k, nodes[f]);
      double s = 0;
      for (int c = 0; c < 3; c++)
        if (axes[f] & (1u << c)) s += (p[c] - at[3 * f + c]) * (p[c] - at[3 * f + c]);
      out[(size_t)f * (size_t)tr->n_rows + (size_t)k] = sqrt(s);
    }
done:
  free(nodes);
  free(axes);
  free(at);
  return st;
}

/* ---- the figure set ----------------------------------------------------------------- */

static const char *const xyz_labels[3] = {"x (m)", "y (m)", "z (m)"};
static const char *const dxyz_labels[3] = {"x − x(0) (m)", "y − y(0) (m)", "z − z(0) (m)"};
static const char *const vel_labels[3] = {"v#dx#u (m/s)", "v#dy#u (m/s)", "v#dz#u (m/s)"};

static void note(tsg_run_plot_result *res, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void note(tsg_run_plot_result *res, const char *fmt, ...) {
  if (res->n_notes >= TSG_FIG_MAX) return;
  va_list ap;
  va_start(ap, fmt);
  tsgp_vsnprintf(res->notes[res->n_notes++], sizeof res->notes[0], fmt, ap);
  va_end(ap);
}

static tsg_status figure_path(const tsg_run_plot *req, const char *name, char *buf, char *err,
                              size_t err_size) {
  const size_t l = strlen(req->dir);
  const int slash = l > 0 && req->dir[l - 1] == '/';
  int w = snprintf(buf, TSG_FIG_PATH_MAX, "%s%s%s", req->dir, slash ? "" : "/", name);
  if (w < 0 || w >= TSG_FIG_PATH_MAX)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "output path too long: %s/%s", req->dir, name);
  return TSG_OK;
}

static void written(tsg_run_plot_result *res, const char *path) {
  if (res->n_written >= TSG_FIG_MAX) return;
  snprintf(res->written[res->n_written++], TSG_FIG_PATH_MAX, "%s", path);
}

/* Components (positions or velocities) of the chosen nodes: data[(s*3 + c)*n + k]. */
static double *node_series(const tsg_trajectory *tr, const int *nodes, int n_sel, int velocity) {
  const size_t n = (size_t)tr->n_rows;
  double *d = malloc(sizeof(double) * n * 3 * (size_t)n_sel);
  if (!d) return NULL;
  for (int s = 0; s < n_sel; s++)
    for (int c = 0; c < 3; c++)
      for (size_t k = 0; k < n; k++) {
        const double *p = velocity ? tsg_trajectory_vel(tr, (int)k, nodes[s])
                                   : tsg_trajectory_pos(tr, (int)k, nodes[s]);
        d[((size_t)s * 3 + (size_t)c) * n + k] = p[c];
      }
  return d;
}

/* Range of the finite values of one curve. */
static void curve_range(const double *y, int n, double *lo, double *hi, double *mag) {
  for (int k = 0; k < n; k++) {
    if (!isfinite(y[k])) continue;
    *lo = fmin(*lo, y[k]);
    *hi = fmax(*hi, y[k]);
    *mag = fmax(*mag, fabs(y[k]));
  }
}

static void subtract_initial(double *y, int n) {
  int k0 = 0;
  while (k0 < n && !isfinite(y[k0]))
    k0++;
  if (k0 == n) return;
  const double y0 = y[k0];
  for (int k = 0; k < n; k++)
    y[k] -= y0;
}

/* Small motions (every curve moves less than 2 % of the spread between the curves, as in
 * the paper's Ex. 1) would be flat lines at the nodes' positions: draw the displacements
 * from t = 0 instead, per coordinate, and say so in the axis label. Series layout of
 * node_series(); @p b (may be NULL) is a second run drawn on the same axes. */
static void small_motion(double *a, int n_a, double *b, int n_b, int n_sel, const char **ylabels) {
  for (int c = 0; c < 3; c++) {
    double lo = INFINITY, hi = -INFINITY, mag = 0, motion = 0;
    for (int r = 0; r < (b ? 2 : 1); r++)
      for (int s = 0; s < n_sel; s++) {
        const int n = r ? n_b : n_a;
        const double *y = (r ? b : a) + ((size_t)s * 3 + (size_t)c) * (size_t)n;
        double l = INFINITY, h = -INFINITY;
        curve_range(y, n, &l, &h, &mag);
        if (h >= l) {
          motion = fmax(motion, h - l);
          lo = fmin(lo, l);
          hi = fmax(hi, h);
        }
      }
    ylabels[c] = xyz_labels[c];
    if (!(hi > lo) || !(motion < 0.02 * (hi - lo)) || !(motion > 1e-9 * mag)) continue;
    ylabels[c] = dxyz_labels[c];
    for (int r = 0; r < (b ? 2 : 1); r++)
      for (int s = 0; s < n_sel; s++) {
        const int n = r ? n_b : n_a;
        subtract_initial((r ? b : a) + ((size_t)s * 3 + (size_t)c) * (size_t)n, n);
      }
  }
}

/* Row nearest to time t. */
static int nearest_row(const tsg_trajectory *tr, double t) {
  int best = 0;
  for (int k = 1; k < tr->n_rows; k++)
    if (fabs(tr->t[k] - t) < fabs(tr->t[best] - t)) best = k;
  return best;
}

static tsg_status draw_nodes(const tsg_run_plot *req, tsg_run_plot_result *res, const int *nodes,
                             int n_sel, const char *const *labels, char *err, size_t err_size) {
  const char *run = req->label ? req->label : "run";
  char path[TSG_FIG_PATH_MAX], title[256];
  for (int velocity = 0; velocity <= 1; velocity++) {
    tsg_status st =
        figure_path(req, velocity ? "velocities.png" : "coordinates.png", path, err, err_size);
    if (st) return st;
    double *d = node_series(req->run, nodes, n_sel, velocity);
    if (!d) return tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    snprintf(title, sizeof title, "%s of the nodes: %s", velocity ? "Velocities" : "Coordinates",
             run);
    const char *yl[3] = {vel_labels[0], vel_labels[1], vel_labels[2]};
    if (!velocity) small_motion(d, req->run->n_rows, NULL, 0, n_sel, yl);
    st = tsg_plot_series(path, title, yl, 3, req->run->t, req->run->n_rows, n_sel, d, labels, err,
                         err_size);
    free(d);
    if (st) return st;
    written(res, path);
  }
  return TSG_OK;
}

static tsg_status draw_overlays(const tsg_run_plot *req, tsg_run_plot_result *res, const int *nodes,
                                int n_sel, const char *const *labels, char *err, size_t err_size) {
  const char *ra = req->label ? req->label : "A", *rb = req->label2 ? req->label2 : "B";
  char path[TSG_FIG_PATH_MAX], title[256];
  for (int velocity = 0; velocity <= 1; velocity++) {
    tsg_status st = figure_path(
        req, velocity ? "overlay_velocities.png" : "overlay_coordinates.png", path, err, err_size);
    if (st) return st;
    double *a = node_series(req->run, nodes, n_sel, velocity);
    double *b = node_series(req->compare, nodes, n_sel, velocity);
    if (!a || !b) {
      free(a);
      free(b);
      return tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    }
    snprintf(title, sizeof title, "%s of the nodes: %s and %s",
             velocity ? "Velocities" : "Coordinates", ra, rb);
    const char *yl[3] = {vel_labels[0], vel_labels[1], vel_labels[2]};
    if (!velocity) small_motion(a, req->run->n_rows, b, req->compare->n_rows, n_sel, yl);
    tsg_overlay ov = {title,
                      yl,
                      3,
                      n_sel,
                      labels,
                      ra,
                      rb,
                      req->run->t,
                      req->run->n_rows,
                      a,
                      req->compare->t,
                      req->compare->n_rows,
                      b};
    st = tsg_plot_series_overlay(path, &ov, err, err_size);
    free(a);
    free(b);
    if (st) return st;
    written(res, path);
  }
  return TSG_OK;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* For more than TSGP_ENVELOPE_MEMBERS members, replace the n series of e (series-major,
 * n_t values each) by three envelopes over the members at each time: the max, the 90th
 * and the 50th percentile (nearest rank; non-finite values count as the largest), with
 * labels in text/labels. Returns the number of series now in e (n or 3), -1 without
 * memory. */
static int envelopes(tsg_run_plot_result *res, const char *fig, const char *what, double *e, int n,
                     int n_t, char *text, const char **labels) {
  if (n <= TSGP_ENVELOPE_MEMBERS) return n;
  double *row = malloc(sizeof(double) * (size_t)n), *env = malloc(sizeof(double) * 3 * (size_t)n_t);
  if (!row || !env) return free(row), free(env), -1;
  static const double q[3] = {1.0, 0.9, 0.5};
  for (int k = 0; k < n_t; k++) {
    for (int b = 0; b < n; b++) {
      const double v = e[(size_t)b * (size_t)n_t + (size_t)k];
      row[b] = isnan(v) ? INFINITY : v;
    }
    qsort(row, (size_t)n, sizeof *row, cmp_double);
    for (int j = 0; j < 3; j++)
      env[(size_t)j * (size_t)n_t + (size_t)k] = row[(int)ceil(q[j] * n) - 1];
  }
  memcpy(e, env, sizeof(double) * 3 * (size_t)n_t);
  free(row);
  free(env);
  tsg_snprintf(text, 64, "max over the %d %s", n, what);
  tsg_snprintf(text + 64, 64, "90th percentile");
  tsg_snprintf(text + 128, 64, "median");
  for (int j = 0; j < 3; j++)
    labels[j] = text + 64 * j;
  note(res,
       "%s: %d %s (more than %d): envelopes (max, 90th percentile, median) instead of one "
       "curve per member",
       fig, n, what, TSGP_ENVELOPE_MEMBERS);
  return 3;
}

static tsg_status draw_bar_errors(const tsg_run_plot *req, tsg_run_plot_result *res, char *err,
                                  size_t err_size) {
  const tsg_model *m = req->model;
  const tsg_trajectory *tr = req->run;
  char path[TSG_FIG_PATH_MAX], title[256];
  tsg_status st = figure_path(req, "bar_length_error.png", path, err, err_size);
  if (st) return st;
  const int nb = info_of(m).bars;
  if (nb < 1) {
    note(res, "bar_length_error.png: the model has no bars");
    return TSG_OK;
  }
  double *e = malloc(sizeof(double) * (size_t)nb * (size_t)tr->n_rows);
  char *text = malloc(64 * (size_t)nb);
  const char **labels = malloc(sizeof(char *) * (size_t)nb);
  int *bars = malloc(sizeof(int) * 2 * (size_t)nb);
  if (!e || !text || !labels || !bars || tsg_model_get_topology(m, bars, NULL)) {
    st = tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    goto done;
  }
  st = tsg_plot_bar_length_errors(m, tr, e);
  if (st) {
    st = tsgp_errf(err, err_size, st, "bar length errors: the model does not match the run");
    goto done;
  }
  for (int b = 0; b < nb; b++) {
    snprintf(text + 64 * b, 64, "bar %d (nodes %d-%d)", b + 1, bars[2 * b], bars[2 * b + 1]);
    labels[b] = text + 64 * b;
  }
  snprintf(title, sizeof title, "Bar length error: %s", req->label ? req->label : "run");
  const int ns = envelopes(res, "bar_length_error.png", "bars", e, nb, tr->n_rows, text, labels);
  if (ns < 0) {
    st = tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    goto done;
  }
  st = tsg_plot_log_series(path, title, "|‖n#dj#u - n#di#u‖ - l(0)| (m)", tr->t, tr->n_rows, ns, e,
                           labels, err, err_size);
  if (!st) written(res, path);
done:
  free(e);
  free(text);
  free(labels);
  free(bars);
  return st;
}

static tsg_status draw_fixed_errors(const tsg_run_plot *req, tsg_run_plot_result *res, char *err,
                                    size_t err_size) {
  const tsg_model *m = req->model;
  const tsg_trajectory *tr = req->run;
  char path[TSG_FIG_PATH_MAX], title[256];
  int nf = 0;
  tsg_status st = tsg_plot_fixed_nodes(m, NULL, NULL, NULL, 0, &nf);
  if (st) return tsgp_errf(err, err_size, st, "the model's fix constraints are invalid");
  if (nf == 0) {
    note(res, "fixed_node_error.png: the model has no fixed nodes");
    return TSG_OK;
  }
  st = figure_path(req, "fixed_node_error.png", path, err, err_size);
  if (st) return st;
  double *e = malloc(sizeof(double) * (size_t)nf * (size_t)tr->n_rows);
  int *nodes = malloc(sizeof(int) * (size_t)nf);
  unsigned *axes = malloc(sizeof(unsigned) * (size_t)nf);
  char *text = malloc(64 * (size_t)nf);
  const char **labels = malloc(sizeof(char *) * (size_t)nf);
  if (!e || !nodes || !axes || !text || !labels) {
    st = tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    goto done;
  }
  tsg_plot_fixed_nodes(m, nodes, axes, NULL, nf, &nf);
  st = tsg_plot_fixed_node_errors(m, tr, e);
  if (st) {
    st = tsgp_errf(err, err_size, st, "fixed-node errors: the model does not match the run");
    goto done;
  }
  for (int f = 0; f < nf; f++) {
    if (axes[f] == TSG_AXES_ALL) {
      snprintf(text + 64 * f, 64, "node %d", nodes[f]);
    } else {
      char ax[8] = "";
      int na = 0;
      for (int c = 0; c < 3; c++)
        if (axes[f] & (1u << c)) ax[na++] = "xyz"[c];
      snprintf(text + 64 * f, 64, "node %d (%s fixed)", nodes[f], ax);
    }
    labels[f] = text + 64 * f;
  }
  snprintf(title, sizeof title, "Fixed-node error: %s", req->label ? req->label : "run");
  const int ns =
      envelopes(res, "fixed_node_error.png", "fixed nodes", e, nf, tr->n_rows, text, labels);
  if (ns < 0) {
    st = tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    goto done;
  }
  st = tsg_plot_log_series(path, title, "‖n#di#u(t) - n#di#u(0)‖ (m)", tr->t, tr->n_rows, ns, e,
                           labels, err, err_size);
  if (!st) written(res, path);
done:
  free(e);
  free(nodes);
  free(axes);
  free(text);
  free(labels);
  return st;
}

static tsg_status draw_timelapse(const tsg_run_plot *req, tsg_run_plot_result *res,
                                 const double *times, int n_times, char *err, size_t err_size) {
  const tsg_model *m = req->model;
  const tsg_trajectory *tr = req->run;
  char path[TSG_FIG_PATH_MAX], title[256];
  tsg_status st = figure_path(req, "timelapse.png", path, err, err_size);
  if (st) return st;
  const size_t per = 3 * (size_t)tr->n_nodes;
  double *xyz = malloc(sizeof(double) * per * (size_t)n_times);
  const tsg_model_info info = info_of(m);
  tsg_ground_def ground = tsg_default_ground();
  tsg_fluid_def fluid = tsg_default_fluid();
  tsg_model_get_ground(m, &ground);
  tsg_model_get_fluid(m, &fluid);
  int *bars = malloc(sizeof(int) * 2 * (size_t)(info.bars + 1));
  int *strings = malloc(sizeof(int) * 2 * (size_t)(info.strings + 1));
  double ft[TSG_FIG_MAX_TIMES];
  if (!xyz || !bars || !strings) {
    st = tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    goto done;
  }
  for (int f = 0; f < n_times; f++) {
    const int k = nearest_row(tr, times[f]);
    ft[f] = tr->t[k];
    memcpy(xyz + per * (size_t)f, tsg_trajectory_pos(tr, k, 1), sizeof(double) * per);
  }
  tsg_model_get_topology(m, bars, strings);
  tsg_structure_views v;
  memset(&v, 0, sizeof v);
  v.n_nodes = tr->n_nodes;
  v.n_frames = n_times;
  v.times = ft;
  v.xyz = xyz;
  v.n_bars = info.bars;
  v.bar_nodes = bars;
  v.n_strings = info.strings;
  v.string_nodes = strings;
  v.has_ground = ground.enabled;
  v.ground_z = ground.height;
  v.has_flow = fluid.enabled;
  v.has_surface = fluid.enabled && fluid.has_surface;
  v.surface_z = fluid.surface;
  memcpy(v.flow, fluid.velocity, sizeof v.flow);
  snprintf(title, sizeof title, "Time-lapse: %s", req->label ? req->label : "run");
  st = tsg_plot_structure_3d(path, title, &v, err, err_size);
  if (!st) written(res, path);
done:
  free(xyz);
  free(bars);
  free(strings);
  return st;
}

tsg_status tsg_plot_run(const tsg_run_plot *req, tsg_run_plot_result *res, char *err,
                        size_t err_size) {
  if (!res) return tsgp_errf(err, err_size, TSG_ERR_ARG, "no result");
  memset(res, 0, sizeof *res);
  if (!req || !req->dir || !req->run || req->run->n_rows < 1 || req->run->n_nodes < 1)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "nothing to plot");
  const tsg_trajectory *tr = req->run;

  /* nodes */
  int nodes[TSG_FIG_MAX_NODES], n_sel = 0;
  if (req->n_nodes > TSG_FIG_MAX_NODES)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "at most %d nodes can be drawn",
                     TSG_FIG_MAX_NODES);
  if (req->n_nodes > 0) {
    if (!req->nodes) return tsgp_errf(err, err_size, TSG_ERR_ARG, "no node list");
    for (int i = 0; i < req->n_nodes; i++) {
      if (req->nodes[i] < 1 || req->nodes[i] > tr->n_nodes)
        return tsgp_errf(err, err_size, TSG_ERR_ARG,
                         "node %d does not exist (the run has %d nodes)", req->nodes[i],
                         tr->n_nodes);
      nodes[n_sel++] = req->nodes[i];
    }
  } else if (tr->n_nodes >= 6) {
    for (int i = 0; i < 3; i++)
      nodes[n_sel++] = 4 + i;
  } else {
    for (int i = 0; i < tr->n_nodes; i++)
      nodes[n_sel++] = i + 1;
  }
  char lab[TSG_FIG_MAX_NODES][32];
  const char *labels[TSG_FIG_MAX_NODES];
  for (int i = 0; i < n_sel; i++) {
    snprintf(lab[i], sizeof lab[i], "node %d", nodes[i]);
    labels[i] = lab[i];
  }

  /* times of the time-lapse views */
  const double t0 = tr->t[0], t1 = tr->t[tr->n_rows - 1];
  const double tol = tr->n_rows > 1 ? 0.5 * (t1 - t0) / (tr->n_rows - 1) + 1e-9 : 1e-9;
  double times[TSG_FIG_MAX_TIMES];
  int n_times = 0;
  if (req->n_times > TSG_FIG_MAX_TIMES)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "at most %d time-lapse times", TSG_FIG_MAX_TIMES);
  if (req->n_times > 0) {
    if (!req->times) return tsgp_errf(err, err_size, TSG_ERR_ARG, "no time list");
    for (int i = 0; i < req->n_times; i++) {
      if (!(req->times[i] >= t0 - tol && req->times[i] <= t1 + tol))
        return tsgp_errf(err, err_size, TSG_ERR_ARG,
                         "time %g s is outside the run (%.6g s to %.6g s)", req->times[i], t0, t1);
      times[n_times++] = req->times[i];
    }
  } else if (t0 <= tol && t1 >= 2.0 - tol) {
    for (int i = 0; i < 3; i++)
      times[n_times++] = i;
  } else {
    times[n_times++] = t0;
    if (t1 > t0) {
      times[n_times++] = 0.5 * (t0 + t1);
      times[n_times++] = t1;
    }
  }

  if (req->model && info_of(req->model).nodes != tr->n_nodes)
    return tsgp_errf(err, err_size, TSG_ERR_INPUT, "the model has %d nodes but the run has %d",
                     info_of(req->model).nodes, tr->n_nodes);
  if (req->compare && req->compare->n_nodes != tr->n_nodes)
    return tsgp_errf(err, err_size, TSG_ERR_INPUT, "the second run has %d nodes but the first %d",
                     req->compare->n_nodes, tr->n_nodes);

  tsg_status st = draw_nodes(req, res, nodes, n_sel, labels, err, err_size);
  if (!st && req->compare) st = draw_overlays(req, res, nodes, n_sel, labels, err, err_size);
  if (st) return st;
  if (!req->model) {
    note(res, "bar_length_error.png, fixed_node_error.png, timelapse.png: no model");
    return TSG_OK;
  }
  st = draw_bar_errors(req, res, err, err_size);
  if (!st) st = draw_fixed_errors(req, res, err, err_size);
  if (!st) st = draw_timelapse(req, res, times, n_times, err, err_size);
  return st;
}
