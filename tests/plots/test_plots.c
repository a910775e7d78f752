/* Figures and the trajectory reader: a rigidly rotating 3-bar prism (the paper's
 * geometry) is written to trajectory.csv, read back bit for bit, and every figure is
 * drawn from it; the PNG files are checked for their signature, size and content (a figure
 * with curves is larger than the same figure without). The `tsgflow plot` command is run
 * on the same directory. Files go to the test's working directory (build tree). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tsg_test.h"
#include "tsgflow.h"
#include "tsgflow_plot.h"

#define PI 3.14159265358979323846
#define OMEGA 0.7 /* rad/s, rotation about the vertical axis through the prism's centre */
#define NROWS 301 /* 0 .. 3 s every 0.01 s */

/* ---- the prism (MODEL.md §5): bottom 1-3, top 4-6, radius 0.25, height 0.5, 150° ---- */

static tsg_model *prism_model(int with_fluid, int with_ground, int fixed, double z0) {
  tsg_model *m = NULL;
  if (tsg_model_create(&m)) return NULL;
  for (int layer = 0; layer < 2; layer++)
    for (int i = 0; i < 3; i++) {
      const double a = 2 * PI * i / 3 + (layer ? 150.0 * PI / 180 : 0.0);
      const double p[3] = {0.25 * cos(a), 0.25 * sin(a), z0 + 0.5 * layer};
      tsg_model_add_node(m, p, NULL);
    }
  for (int i = 0; i < 3; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = i + 1;
    b.nodes[1] = i + 4;
    b.mass = 0.5;
    b.diameter = 0.04;
    tsg_model_add_bar(m, &b);
  }
  for (int i = 0; i < 3; i++) {
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = i + 1, s.nodes[1] = (i + 1) % 3 + 1; /* bottom */
    tsg_model_add_string(m, &s);
    s.nodes[0] = i + 4, s.nodes[1] = (i + 1) % 3 + 4; /* top */
    tsg_model_add_string(m, &s);
    s.nodes[0] = i + 1, s.nodes[1] = (i + 2) % 3 + 4; /* vertical */
    tsg_model_add_string(m, &s);
  }
  for (int i = 0; i < 3 && fixed; i++) {
    tsg_constraint_def c = tsg_default_constraint();
    c.kind = TSG_FIX;
    c.nodes[0] = i + 1;
    if (i == 2) c.axes = TSG_AXIS_Z; /* node 3: only its height is fixed */
    tsg_model_add_constraint(m, &c);
  }
  if (with_fluid) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    f.velocity[0] = 3.0;
    tsg_model_set_fluid(m, &f);
  }
  if (with_ground) {
    tsg_ground_def g = tsg_default_ground();
    g.enabled = 1;
    g.height = 0.0;
    tsg_model_set_ground(m, &g);
  }
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static tsg_model *prism(int with_fluid, int with_ground) {
  return prism_model(with_fluid, with_ground, 1, 0.0);
}

/* Rigid rotation by OMEGA t about the z axis; a second run spins the other way. */
static void rotating_state(const double *p0, int n, double t, double omega, double *xyz,
                           double *vel) {
  const double c = cos(omega * t), s = sin(omega * t);
  for (int i = 0; i < n; i++) {
    const double *p = p0 + 3 * i;
    xyz[3 * i] = c * p[0] - s * p[1];
    xyz[3 * i + 1] = s * p[0] + c * p[1];
    xyz[3 * i + 2] = p[2];
    vel[3 * i] = -omega * xyz[3 * i + 1];
    vel[3 * i + 1] = omega * xyz[3 * i];
    vel[3 * i + 2] = 0.0;
  }
}

/* A small vibration of the top nodes (sub-millimetre, like the paper's Ex. 1). */
static void vibrating_state(const double *p0, int n, double t, double *xyz, double *vel) {
  for (int i = 0; i < 3 * n; i++) {
    const double a = i >= 9 ? 2e-4 * exp(-0.5 * t) : 0.0, w = 6.0 + 0.1 * i;
    xyz[i] = p0[i] + a * sin(w * t + i);
    vel[i] = a * (w * cos(w * t + i) - 0.5 * sin(w * t + i));
  }
}

/* Free fall of the whole prism until its bottom reaches z = 0, then at rest. */
static void falling_state(const double *p0, int n, double t, double *xyz, double *vel) {
  const double g = 9.81, z0 = p0[2], tc = sqrt(2 * z0 / g);
  const double drop = t < tc ? 0.5 * g * t * t : z0, v = t < tc ? -g * t : 0.0;
  for (int i = 0; i < n; i++) {
    xyz[3 * i] = p0[3 * i];
    xyz[3 * i + 1] = p0[3 * i + 1];
    xyz[3 * i + 2] = p0[3 * i + 2] - drop;
    vel[3 * i] = vel[3 * i + 1] = 0.0;
    vel[3 * i + 2] = v;
  }
}

enum { ROTATE, VIBRATE, FALL };

/* Write DIR/trajectory.csv as `tsgflow run` does (%.17g); keep the values in *ref. */
static int write_motion(const char *dir, const tsg_model *m, int motion, double omega,
                        tsg_trajectory *ref) {
  mkdir(dir, 0777);
  char path[512];
  snprintf(path, sizeof path, "%s/trajectory.csv", dir);
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  double p0[18];
  tsg_model_get_nodes(m, p0);
  const int n = 6;
  memset(ref, 0, sizeof *ref);
  ref->n_nodes = n;
  ref->n_rows = NROWS;
  ref->t = malloc(sizeof(double) * NROWS);
  ref->pos = malloc(sizeof(double) * NROWS * 3 * n);
  ref->vel = malloc(sizeof(double) * NROWS * 3 * n);
  fputs("t", f);
  for (int i = 1; i <= n; i++)
    fprintf(f, ",n%d_x,n%d_y,n%d_z", i, i, i);
  for (int i = 1; i <= n; i++)
    fprintf(f, ",n%d_vx,n%d_vy,n%d_vz", i, i, i);
  fputc('\n', f);
  for (int k = 0; k < NROWS; k++) {
    const double t = 0.01 * k;
    double *x = ref->pos + 3 * n * k, *v = ref->vel + 3 * n * k;
    ref->t[k] = t;
    if (motion == VIBRATE)
      vibrating_state(p0, n, t, x, v);
    else if (motion == FALL)
      falling_state(p0, n, t, x, v);
    else
      rotating_state(p0, n, t, omega, x, v);
    fprintf(f, "%.17g", t);
    for (int c = 0; c < 3 * n; c++)
      fprintf(f, ",%.17g", x[c]);
    for (int c = 0; c < 3 * n; c++)
      fprintf(f, ",%.17g", v[c]);
    fputc('\n', f);
  }
  return fclose(f);
}

static int write_run(const char *dir, const tsg_model *m, double omega, tsg_trajectory *ref) {
  return write_motion(dir, m, ROTATE, omega, ref);
}

/* ---- PNG checks -------------------------------------------------------------------- */

static long file_size(const char *path) {
  struct stat sb;
  return stat(path, &sb) ? -1 : (long)sb.st_size;
}

/* Signature, IHDR size, at least min_bytes. */
static int png_ok(const char *path, int width, int height, long min_bytes) {
  unsigned char h[24];
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "%s: missing\n", path);
    return 0;
  }
  size_t got = fread(h, 1, sizeof h, f);
  fclose(f);
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (got != sizeof h || memcmp(h, sig, 8) || memcmp(h + 12, "IHDR", 4)) {
    fprintf(stderr, "%s: not a PNG file\n", path);
    return 0;
  }
  const uint32_t w = (uint32_t)h[16] << 24 | (uint32_t)h[17] << 16 | (uint32_t)h[18] << 8 | h[19];
  const uint32_t hh = (uint32_t)h[20] << 24 | (uint32_t)h[21] << 16 | (uint32_t)h[22] << 8 | h[23];
  const long size = file_size(path);
  if ((int)w != width || (int)hh != height || size < min_bytes) {
    fprintf(stderr, "%s: %ux%u, %ld bytes; expected %dx%d, >= %ld bytes\n", path, w, hh, size,
            width, height, min_bytes);
    return 0;
  }
  return 1;
}

/* ---- tests --------------------------------------------------------------------------- */

static void test_csv_roundtrip(void) {
  tsg_model *m = prism(1, 1);
  CHECK(m != NULL);
  if (!m) return;
  tsg_trajectory ref, tr;
  CHECK(write_run("prism_run", m, OMEGA, &ref) == 0);
  char err[512] = "";
  CHECK_OK(tsg_trajectory_read("prism_run/trajectory.csv", &tr, err, sizeof err));
  CHECK(tr.n_nodes == 6 && tr.n_rows == NROWS && !tr.truncated && !tr.unterminated);
  if (tr.n_rows == NROWS) {
    CHECK(!memcmp(tr.t, ref.t, sizeof(double) * NROWS));
    CHECK(!memcmp(tr.pos, ref.pos, sizeof(double) * NROWS * 18));
    CHECK(!memcmp(tr.vel, ref.vel, sizeof(double) * NROWS * 18));
    CHECK(tsg_trajectory_pos(&tr, 100, 4)[1] == ref.pos[100 * 18 + 3 * 3 + 1]);
  }
  tsg_trajectory_free(&tr);
  tsg_trajectory_free(&ref);
  tsg_model_destroy(&m);
}

static int write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fputs(text, f);
  return fclose(f);
}

#define HDR1 "t,n1_x,n1_y,n1_z,n1_vx,n1_vy,n1_vz\n"

static void test_csv_truncated(void) {
  tsg_trajectory tr;
  char err[512] = "";
  /* a run that died in the middle of a line */
  write_text("trunc.csv", HDR1 "0,1,2,3,4,5,6\n0.5,1.5,2.5,3.5,4.5,5.5,6.5\n1,1.25,2.2");
  CHECK_OK(tsg_trajectory_read("trunc.csv", &tr, err, sizeof err));
  CHECK(tr.n_rows == 2 && tr.truncated && tr.n_nodes == 1);
  if (tr.n_rows == 2) CHECK(tr.t[1] == 0.5 && tr.pos[5] == 3.5 && tr.vel[5] == 6.5);
  tsg_trajectory_free(&tr);
  /* ... or in the middle of the last number: "6.5e" */
  write_text("trunc2.csv", HDR1 "0,1,2,3,4,5,6\n0.5,1.5,2.5,3.5,4.5,5.5,6.5e");
  CHECK_OK(tsg_trajectory_read("trunc2.csv", &tr, err, sizeof err));
  CHECK(tr.n_rows == 1 && tr.truncated);
  tsg_trajectory_free(&tr);
  /* a complete last line without its newline is kept */
  write_text("nonl.csv", HDR1 "0,1,2,3,4,5,6\n0.5,1.5,2.5,3.5,4.5,5.5,6.5");
  CHECK_OK(tsg_trajectory_read("nonl.csv", &tr, err, sizeof err));
  CHECK(tr.n_rows == 2 && !tr.truncated && tr.unterminated);
  tsg_trajectory_free(&tr);
  /* CRLF line ends */
  write_text("crlf.csv", "t,n1_x,n1_y,n1_z,n1_vx,n1_vy,n1_vz\r\n0,1,2,3,4,5,6\r\n");
  CHECK_OK(tsg_trajectory_read("crlf.csv", &tr, err, sizeof err));
  CHECK(tr.n_rows == 1 && tr.vel[2] == 6);
  tsg_trajectory_free(&tr);
}

static void test_csv_errors(void) {
  tsg_trajectory tr;
  char err[512] = "";
  /* a short row in the middle is an error that names the line */
  write_text("short.csv", HDR1 "0,1,2,3,4,5,6\n0.5,1,2,3\n1,1,2,3,4,5,6\n");
  CHECK(tsg_trajectory_read("short.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "short.csv:3:") && strstr(err, "4 fields, expected 7"));
  CHECK(tr.n_rows == 0 && tr.t == NULL);
  /* a short last line that does end with a newline was not cut by a crash */
  write_text("short2.csv", HDR1 "0,1,2,3,4,5,6\n0.5,1,2,3\n");
  CHECK(tsg_trajectory_read("short2.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  /* a long row */
  write_text("long.csv", HDR1 "0,1,2,3,4,5,6,7\n");
  CHECK(tsg_trajectory_read("long.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "8 fields, expected 7") != NULL);
  /* header: wrong count, wrong name */
  write_text("hdr.csv", "t,n1_x,n1_y,n1_z\n0,1,2,3\n");
  CHECK(tsg_trajectory_read("hdr.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "hdr.csv:1:") != NULL);
  write_text("hdr2.csv", "t,n1_x,n1_y,n1_z,n1_vx,n1_vz,n1_vy\n0,1,2,3,4,5,6\n");
  CHECK(tsg_trajectory_read("hdr2.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "column 6 is 'n1_vz', expected 'n1_vy'") != NULL);
  /* not a number */
  write_text("nan.csv", HDR1 "0,1,2,x,4,5,6\n1,1,2,3,4,5,6\n");
  CHECK(tsg_trajectory_read("nan.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "nan.csv:2: field 4 (n1_z)") != NULL);
  /* time going back */
  write_text("back.csv", HDR1 "1,1,2,3,4,5,6\n0.5,1,2,3,4,5,6\n");
  CHECK(tsg_trajectory_read("back.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  /* header only, empty file, missing file */
  write_text("empty.csv", HDR1);
  CHECK(tsg_trajectory_read("empty.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  write_text("empty2.csv", "");
  CHECK(tsg_trajectory_read("empty2.csv", &tr, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(tsg_trajectory_read("no/such/file.csv", &tr, err, sizeof err) == TSG_ERR_IO);
  CHECK(strstr(err, "no/such/file.csv") != NULL);
  /* a run that diverged writes nan: read as such */
  write_text("diverged.csv", HDR1 "0,1,2,3,4,5,6\n1,nan,-nan,inf,4,5,6\n");
  CHECK_OK(tsg_trajectory_read("diverged.csv", &tr, err, sizeof err));
  CHECK(tr.n_rows == 2 && isnan(tr.pos[3]) && isinf(tr.pos[5]));
  tsg_trajectory_free(&tr);
}

/* The derived quantities against their closed forms for the rigid rotation. */
static void test_errors_closed_form(void) {
  tsg_model *m = prism(0, 0);
  CHECK(m != NULL);
  if (!m) return;
  tsg_trajectory ref;
  write_run("prism_errors", m, OMEGA, &ref);
  int nodes[4], n = 0;
  unsigned axes[4];
  double at[12];
  CHECK_OK(tsg_plot_fixed_nodes(m, nodes, axes, at, 4, &n));
  CHECK(n == 3 && nodes[0] == 1 && nodes[2] == 3 && axes[0] == TSG_AXES_ALL &&
        axes[2] == TSG_AXIS_Z);
  double *be = malloc(sizeof(double) * 3 * NROWS), *fe = malloc(sizeof(double) * 3 * NROWS);
  CHECK_OK(tsg_plot_bar_length_errors(m, &ref, be));
  CHECK_OK(tsg_plot_fixed_node_errors(m, &ref, fe));
  double max_be = 0, max_fe = 0;
  for (int k = 0; k < NROWS; k++) {
    for (int b = 0; b < 3; b++)
      max_be = fmax(max_be, be[b * NROWS + k]);
    /* a point at radius 0.25 turned by OMEGA t moved by 2 r sin(OMEGA t / 2) */
    const double chord = 2 * 0.25 * sin(0.5 * OMEGA * ref.t[k]);
    max_fe = fmax(max_fe, fabs(fe[k] - chord));
    max_fe = fmax(max_fe, fabs(fe[NROWS + k] - chord));
    max_fe = fmax(max_fe, fabs(fe[2 * NROWS + k])); /* node 3: only z fixed, z unchanged */
  }
  CHECK(max_be < 1e-14);
  CHECK(max_fe < 1e-14);
  MEASURE("max bar length error of the rigid rotation (m)", max_be);
  free(be);
  free(fe);
  tsg_trajectory_free(&ref);
  tsg_model_destroy(&m);
}

/* Every figure of a run through tsg_plot_run(), then the overlays of two runs. */
static void test_run_figures(void) {
  tsg_model *m = prism(1, 1);
  CHECK(m != NULL);
  if (!m) return;
  tsg_trajectory ref, ref2, tr, tr2;
  write_run("prism_run", m, OMEGA, &ref);
  write_run("prism_run2", m, -0.5 * OMEGA, &ref2);
  char err[512] = "";
  CHECK_OK(tsg_trajectory_read("prism_run/trajectory.csv", &tr, err, sizeof err));
  CHECK_OK(tsg_trajectory_read("prism_run2/trajectory.csv", &tr2, err, sizeof err));
  tsg_run_plot req;
  memset(&req, 0, sizeof req);
  req.dir = "prism_run";
  req.run = &tr;
  req.label = "spinning, with fluid";
  req.model = m;
  req.compare = &tr2;
  req.label2 = "spinning back";
  static tsg_run_plot_result res;
  tsg_status st = tsg_plot_run(&req, &res, err, sizeof err);
  CHECK_OK(st);
  if (st) fprintf(stderr, "%s\n", err);
  CHECK(res.n_written == 7 && res.n_notes == 0);
  static const struct {
    const char *name;
    int w, h;
  } figs[] = {{"coordinates.png", 1200, 900},       {"velocities.png", 1200, 900},
              {"bar_length_error.png", 1200, 900},  {"fixed_node_error.png", 1200, 900},
              {"timelapse.png", 1800, 600},         {"overlay_coordinates.png", 1200, 900},
              {"overlay_velocities.png", 1200, 900}};
  for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++) {
    char path[256];
    snprintf(path, sizeof path, "prism_run/%s", figs[i].name);
    CHECK(png_ok(path, figs[i].w, figs[i].h, 8000));
    int listed = 0;
    for (int k = 0; k < res.n_written; k++)
      listed |= !strcmp(res.written[k], path);
    CHECK(listed);
  }

  /* bad requests */
  int bad_nodes[1] = {7};
  req.nodes = bad_nodes;
  req.n_nodes = 1;
  CHECK(tsg_plot_run(&req, &res, err, sizeof err) == TSG_ERR_ARG);
  CHECK(strstr(err, "node 7") != NULL);
  req.n_nodes = 0;
  double bad_times[1] = {10.0};
  req.times = bad_times;
  req.n_times = 1;
  CHECK(tsg_plot_run(&req, &res, err, sizeof err) == TSG_ERR_ARG);
  req.n_times = 0;
  req.dir = "no/such/dir";
  CHECK(tsg_plot_run(&req, &res, err, sizeof err) == TSG_ERR_IO);
  CHECK(strstr(err, "no/such/dir/coordinates.png") != NULL);

  /* without a model: only the node figures, and a note */
  req.dir = "prism_run2";
  req.model = NULL;
  req.compare = NULL;
  CHECK_OK(tsg_plot_run(&req, &res, err, sizeof err));
  CHECK(res.n_written == 2 && res.n_notes == 1);

  tsg_trajectory_free(&tr);
  tsg_trajectory_free(&tr2);
  tsg_trajectory_free(&ref);
  tsg_trajectory_free(&ref2);
  tsg_model_destroy(&m);
}

/* A sub-millimetre vibration (coordinates drawn as displacements) and a fall onto the
 * ground without fixed nodes (no fixed-node figure, a note instead). */
static void test_other_runs(void) {
  tsg_model *m = prism_model(1, 0, 1, 0.0);
  tsg_trajectory ref, tr;
  char err[512] = "";
  static tsg_run_plot_result res;
  write_motion("prism_small", m, VIBRATE, 0.0, &ref);
  CHECK_OK(tsg_trajectory_read("prism_small/trajectory.csv", &tr, err, sizeof err));
  tsg_run_plot req;
  memset(&req, 0, sizeof req);
  req.dir = "prism_small";
  req.run = &tr;
  req.label = "small vibration";
  req.model = m;
  CHECK_OK(tsg_plot_run(&req, &res, err, sizeof err));
  CHECK(res.n_written == 5 && png_ok("prism_small/coordinates.png", 1200, 900, 8000));
  tsg_trajectory_free(&tr);
  tsg_trajectory_free(&ref);
  tsg_model_destroy(&m);

  m = prism_model(0, 1, 0, 1.0);
  write_motion("prism_fall", m, FALL, 0.0, &ref);
  CHECK_OK(tsg_trajectory_read("prism_fall/trajectory.csv", &tr, err, sizeof err));
  req.dir = "prism_fall";
  req.run = &tr;
  req.label = "falling onto the ground";
  req.model = m;
  double times[4] = {0.0, 0.3, 0.45, 1.0};
  req.times = times;
  req.n_times = 4;
  CHECK_OK(tsg_plot_run(&req, &res, err, sizeof err));
  CHECK(res.n_written == 4 && res.n_notes == 1);
  CHECK(strstr(res.notes[0], "fixed_node_error.png: the model has no fixed nodes") != NULL);
  CHECK(png_ok("prism_fall/timelapse.png", 1800, 600, 8000));
  tsg_trajectory_free(&tr);
  tsg_trajectory_free(&ref);
  tsg_model_destroy(&m);
}

/* The drawing functions directly: content makes the file larger; errors are returned. */
static void test_drawing(void) {
  enum { N = 200 };
  double t[N], data[2 * 3 * N], empty[2 * 3 * N];
  for (int k = 0; k < N; k++) {
    t[k] = 0.025 * k;
    for (int s = 0; s < 2; s++)
      for (int p = 0; p < 3; p++) {
        data[(s * 3 + p) * N + k] = sin(t[k] * (1 + s) + p) * pow(10.0, -p);
        empty[(s * 3 + p) * N + k] = NAN;
      }
  }
  const char *yl[3] = {"x (m)", "y (m)", "z (m)"}, *lab[2] = {"node 4", "node 5"};
  char err[512] = "";
  CHECK_OK(tsg_plot_series("series.png", "Series", yl, 3, t, N, 2, data, lab, err, sizeof err));
  CHECK_OK(
      tsg_plot_series("series_empty.png", "Series", yl, 3, t, N, 2, empty, lab, err, sizeof err));
  CHECK(png_ok("series.png", 1200, 900, 8000) && png_ok("series_empty.png", 1200, 900, 3000));
  const long with = file_size("series.png"), without = file_size("series_empty.png");
  CHECK(with > without + 8000);
  MEASURE("series.png bytes with curves", with);
  MEASURE("series.png bytes without curves", without);

  /* log scale with zeros (floored at 1e-17) and a run that went non-finite */
  double e[2 * N];
  for (int k = 0; k < N; k++) {
    e[k] = k % 10 == 0 ? 0.0 : 1e-15 * k;
    e[N + k] = k > 150 ? NAN : 1e-9 * exp(0.05 * k);
  }
  const char *el[2] = {"bar 1", "bar 2"};
  CHECK_OK(tsg_plot_log_series("log.png", "Errors", "error (m)", t, N, 2, e, el, err, sizeof err));
  CHECK(png_ok("log.png", 1200, 900, 8000));

  /* more curves than the legend shows */
  double many[20 * N];
  const char *ml[20];
  char mt[20][16];
  for (int s = 0; s < 20; s++) {
    snprintf(mt[s], sizeof mt[s], "bar %d", s + 1);
    ml[s] = mt[s];
    for (int k = 0; k < N; k++)
      many[s * N + k] = 1e-16 * (s + 1) * (1 + k);
  }
  CHECK_OK(tsg_plot_log_series("log_many.png", "Twenty bars", "error (m)", t, N, 20, many, ml, err,
                               sizeof err));
  CHECK(png_ok("log_many.png", 1200, 900, 8000));

  /* a structure without ground or flow, one frame */
  tsg_model *m = prism(0, 0);
  double xyz[18];
  int bars[6], strings[18];
  tsg_model_get_nodes(m, xyz);
  tsg_model_get_topology(m, bars, strings);
  const double t0 = 0.0;
  tsg_structure_views v;
  memset(&v, 0, sizeof v);
  v.n_nodes = 6;
  v.n_frames = 1;
  v.times = &t0;
  v.xyz = xyz;
  v.n_bars = 3;
  v.bar_nodes = bars;
  v.n_strings = 9;
  v.string_nodes = strings;
  v.width = 700;
  v.height = 600;
  CHECK_OK(tsg_plot_structure_3d("structure.png", "Prism", &v, err, sizeof err));
  CHECK(png_ok("structure.png", 700, 600, 8000));
  /* a ground far below is left out of the view (and named in the key) */
  v.has_ground = 1;
  v.ground_z = -50.0;
  CHECK_OK(tsg_plot_structure_3d("structure_deep.png", "Prism", &v, err, sizeof err));
  CHECK(png_ok("structure_deep.png", 700, 600, 8000));
  v.has_ground = 0;
  /* bad topology is an argument error, not a crash */
  bars[1] = 9;
  CHECK(tsg_plot_structure_3d("structure_bad.png", "Prism", &v, err, sizeof err) == TSG_ERR_ARG);
  CHECK(strstr(err, "bar 1") != NULL);
  tsg_model_destroy(&m);

  /* an unwritable path is an error, not an exit() inside PLplot */
  CHECK(tsg_plot_series("no/such/dir/x.png", "x", yl, 3, t, N, 2, data, lab, err, sizeof err) ==
        TSG_ERR_IO);
  CHECK(strstr(err, "cannot write no/such/dir/x.png") != NULL);
  CHECK(tsg_plot_series("x.png", "x", yl, 3, t, 0, 2, data, lab, err, sizeof err) == TSG_ERR_ARG);
}

/* ---- the command line ---------------------------------------------------------------- */

static int run_cli(const char *args) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "%s/tsgflow plot %s >cli_out.txt 2>cli_err.txt", TSG_BINARY_DIR, args);
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static int file_contains(const char *path, const char *text) {
  static char buf[65536];
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = 0;
  return strstr(buf, text) != NULL;
}

static void test_cli(void) {
  char bin[1024];
  snprintf(bin, sizeof bin, "%s/tsgflow", TSG_BINARY_DIR);
  if (access(bin, X_OK)) {
    fprintf(stderr, "skipping the command line test: no %s\n", bin);
    return;
  }
  tsg_model *m = prism(1, 1);
  tsg_trajectory ref, ref2;
  write_run("cli_run", m, OMEGA, &ref);
  write_run("cli_run2", m, -OMEGA, &ref2);
  CHECK(run_cli("--help") == 0);
  CHECK(file_contains("cli_out.txt", "--compare DIR2"));
  CHECK(run_cli("cli_run --nodes 4,5,6 --compare cli_run2 --label A --label2 B") == 0);
  CHECK(file_contains("cli_out.txt", "cli_run/coordinates.png"));
  CHECK(file_contains("cli_out.txt", "cli_run/overlay_velocities.png"));
  CHECK(png_ok("cli_run/overlay_coordinates.png", 1200, 900, 8000));
  CHECK(png_ok("cli_run/velocities.png", 1200, 900, 8000));
  /* no model.yaml beside the run: a note, the node figures only */
  CHECK(file_contains("cli_err.txt", "model.yaml"));
  /* bad arguments and missing input: exit 2 with one line */
  CHECK(run_cli("") == 2);
  CHECK(run_cli("no_such_dir") == 2);
  CHECK(file_contains("cli_err.txt", "no_such_dir: no such directory"));
  CHECK(run_cli("cli_run --nodes 0") == 2);
  CHECK(run_cli("cli_run --nodes 4,x") == 2);
  CHECK(run_cli("cli_run --nodes 12") == 2);
  CHECK(file_contains("cli_err.txt", "node 12 does not exist"));
  CHECK(run_cli("cli_run --times 1,-1") == 2);
  CHECK(run_cli("cli_run --times 9") == 2);
  CHECK(run_cli("cli_run --frobnicate") == 2);
  CHECK(run_cli("cli_run --label2 B") == 2);
  CHECK(run_cli("cli_run --model no_such_model.yaml") == 2);
  CHECK(run_cli("cli_run --compare no_such_dir") == 2);
  mkdir("cli_empty", 0777);
  CHECK(run_cli("cli_empty") == 2);
  CHECK(file_contains("cli_err.txt", "cli_empty/trajectory.csv"));
  tsg_trajectory_free(&ref);
  tsg_trajectory_free(&ref2);
  tsg_model_destroy(&m);
}

/* Issue #13 §5: a large, flat, far-moving model. A 5 × 4 grid of prisms (60 bars, 5 m ×
 * 4 m × 0.5 m) drifting 50 m along x in 1 s with sub-micrometre bar-length errors: the
 * bar-length figure draws envelopes over the 60 bars (a note says so), the time-lapse
 * frames the whole motion, and an axis of values 1000 + 1e-9 sin t is drawn. */
static void test_large_flat_moving(void) {
  tsg_grid_def d = tsg_default_grid();
  d.nx = 5;
  d.ny = 4;
  tsg_model *m = NULL;
  char err[512] = "";
  CHECK_OK(tsg_generate_grid(&d, &m, err, sizeof err));
  if (m) CHECK_OK(tsg_model_finalize(m));
  tsg_model_info info;
  if (!m || tsg_model_get_info(m, &info)) return;
  CHECK(info.bars == 60);
  const int n = info.nodes, rows = 21;
  double *p0 = malloc(sizeof(double) * 3 * (size_t)n);
  tsg_model_get_nodes(m, p0);
  mkdir("grid_run", 0777);
  FILE *f = fopen("grid_run/trajectory.csv", "w");
  CHECK(f != NULL && p0 != NULL);
  if (!f || !p0) return;
  fputs("t", f);
  for (int i = 1; i <= n; i++)
    fprintf(f, ",n%d_x,n%d_y,n%d_z", i, i, i);
  for (int i = 1; i <= n; i++)
    fprintf(f, ",n%d_vx,n%d_vy,n%d_vz", i, i, i);
  fputc('\n', f);
  for (int k = 0; k < rows; k++) {
    const double t = 0.05 * k;
    fprintf(f, "%.17g", t);
    for (int i = 0; i < n; i++)
      for (int c = 0; c < 3; c++)
        fprintf(f, ",%.17g", p0[3 * i + c] + (c == 0 ? 50.0 * t : 0.0) + 1e-7 * t * sin(i + c));
    for (int i = 0; i < 3 * n; i++)
      fprintf(f, ",%.17g", i % 3 == 0 ? 50.0 : 0.0);
    fputc('\n', f);
  }
  fclose(f);
  tsg_trajectory tr;
  CHECK_OK(tsg_trajectory_read("grid_run/trajectory.csv", &tr, err, sizeof err));
  tsg_run_plot req;
  memset(&req, 0, sizeof req);
  req.dir = "grid_run";
  req.run = &tr;
  req.label = "grid drifting 50 m";
  req.model = m;
  static tsg_run_plot_result res;
  tsg_status st = tsg_plot_run(&req, &res, err, sizeof err);
  CHECK_OK(st);
  if (st) fprintf(stderr, "%s\n", err);
  int envelope = 0;
  for (int k = 0; k < res.n_notes; k++)
    envelope |= strstr(res.notes[k], "bar_length_error.png: 60 bars") != NULL &&
                strstr(res.notes[k], "envelopes") != NULL;
  CHECK(envelope);
  CHECK(png_ok("grid_run/bar_length_error.png", 1200, 900, 8000));
  CHECK(png_ok("grid_run/timelapse.png", 1800, 600, 8000));
  CHECK(png_ok("grid_run/coordinates.png", 1200, 900, 8000));

  double t[50], y[50];
  for (int k = 0; k < 50; k++)
    t[k] = 0.1 * k, y[k] = 1000.0 + 1e-9 * sin(t[k]);
  const char *yl[1] = {"y (m)"};
  CHECK_OK(tsg_plot_series("grid_run/narrow.png", "1000 m + 1 nm", yl, 1, t, 50, 1, y, NULL, err,
                           sizeof err));
  CHECK(png_ok("grid_run/narrow.png", 1200, 900, 8000));
  tsg_trajectory_free(&tr);
  free(p0);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_csv_roundtrip);
  RUN(test_csv_truncated);
  RUN(test_csv_errors);
  RUN(test_errors_closed_form);
  RUN(test_run_figures);
  RUN(test_other_runs);
  RUN(test_drawing);
  RUN(test_large_flat_moving);
  RUN(test_cli);
  return TSG_TEST_DONE();
}
