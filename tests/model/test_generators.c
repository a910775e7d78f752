/* Generators (src/model/generators.c) and the YAML writer (src/io/save_yaml.c): sizes,
 * validity, self-equilibrium of the default prestress, scaling, the written file's keys,
 * the round trip through tsg_model_load, and the `tsgflow generate` command line. */
#include "core/vec3.h"
#include "model/generators.h"
#include "model/model_impl.h"
#include "tsg_test.h"

#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double dist(const double *a, const double *b) {
  double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

static const double *xyz_of(const tsg_model *m, int node) {
  return m->node_xyz + 3 * (node - 1);
}

/* ---- self-equilibrium -------------------------------------------------------------- */

/* Solve the dense n×n system A x = b in place (partial pivoting); 0 if singular. */
static int solve_dense(int n, double *A, double *b) {
  for (int c = 0; c < n; c++) {
    int piv = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(A[r * n + c]) > fabs(A[piv * n + c])) piv = r;
    if (!(fabs(A[piv * n + c]) > 1e-300)) return 0;
    if (piv != c) {
      for (int k = 0; k < n; k++) {
        double t = A[c * n + k];
        A[c * n + k] = A[piv * n + k];
        A[piv * n + k] = t;
      }
      double t = b[c];
      b[c] = b[piv];
      b[piv] = t;
    }
    for (int r = c + 1; r < n; r++) {
      double f = A[r * n + c] / A[c * n + c];
      if (f == 0) continue;
      for (int k = c; k < n; k++)
        A[r * n + k] -= f * A[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = n - 1; c >= 0; c--) {
    double s = b[c];
    for (int k = c + 1; k < n; k++)
      s -= A[c * n + k] * b[k];
    b[c] = s / A[c * n + c];
  }
  return 1;
}

/* The largest nodal force (N) left when the strings pull with their force densities γ
   (f_i = Σ γ (n_j − n_i)) and every bar pushes its ends apart with the force density λ
   that balances them best (least squares over all nodes: bars sharing a node are
   coupled). lambda (nb doubles, may be NULL) receives the bars' λ. Returns −1 if the
   bars' λ are not determined. */
static double equilibrium_residual(const tsg_model *m, double *lambda) {
  const int nn = m->n_nodes, nb = m->n_bars;
  double *F = calloc(3 * (size_t)nn, sizeof(double));
  double *A = calloc((size_t)nb * (size_t)nb, sizeof(double));
  double *rhs = calloc((size_t)nb, sizeof(double));
  double *G = calloc(6 * (size_t)nb, sizeof(double)); /* bar b: push at nodes[0], nodes[1] */
  double res = -1;
  if (!F || !A || !rhs || !G) goto done;
  for (int s = 0; s < m->n_strings; s++) {
    const tsg_string_def *sd = &m->strings[s];
    const double *a = xyz_of(m, sd->nodes[0]), *b = xyz_of(m, sd->nodes[1]);
    double g = sd->rest_value;
    if (sd->rest_kind == TSG_REST_LENGTH) g = sd->stiffness * (1.0 - sd->rest_value / dist(a, b));
    if (sd->rest_kind == TSG_PRESTRAIN) g = sd->stiffness * sd->rest_value / (1.0 + sd->rest_value);
    for (int k = 0; k < 3; k++) {
      F[3 * (sd->nodes[0] - 1) + k] += g * (b[k] - a[k]);
      F[3 * (sd->nodes[1] - 1) + k] += g * (a[k] - b[k]);
    }
  }
  for (int i = 0; i < nb; i++) {
    const double *a = xyz_of(m, m->bars[i].nodes[0]), *b = xyz_of(m, m->bars[i].nodes[1]);
    for (int k = 0; k < 3; k++) {
      G[6 * i + k] = a[k] - b[k];
      G[6 * i + 3 + k] = b[k] - a[k];
    }
  }
  /* normal equations GᵀG λ = −Gᵀ F; GᵀG couples bars with a common node (quadratic in
     the bars at one node, fine for test sizes) */
  for (int i = 0; i < nb; i++)
    for (int e = 0; e < 2; e++) {
      int ni = m->bars[i].nodes[e];
      for (int k = 0; k < 3; k++)
        rhs[i] -= G[6 * i + 3 * e + k] * F[3 * (ni - 1) + k];
      for (int j = 0; j < nb; j++)
        for (int f = 0; f < 2; f++)
          if (m->bars[j].nodes[f] == ni)
            for (int k = 0; k < 3; k++)
              A[i * nb + j] += G[6 * i + 3 * e + k] * G[6 * j + 3 * f + k];
    }
  if (!solve_dense(nb, A, rhs)) goto done;
  for (int i = 0; i < nb; i++)
    for (int e = 0; e < 2; e++)
      for (int k = 0; k < 3; k++)
        F[3 * (m->bars[i].nodes[e] - 1) + k] += rhs[i] * G[6 * i + 3 * e + k];
  res = 0;
  for (int n = 0; n < nn; n++)
    res = fmax(
        res, sqrt(F[3 * n] * F[3 * n] + F[3 * n + 1] * F[3 * n + 1] + F[3 * n + 2] * F[3 * n + 2]));
  if (lambda) memcpy(lambda, rhs, sizeof(double) * (size_t)nb);
done:
  free(F);
  free(A);
  free(rhs);
  free(G);
  return res;
}

/* Residual below 1e-9 N, every bar compressed, every string at γ >= 0. */
static void check_self_stress(const tsg_model *m, const char *what) {
  double *lam = malloc(sizeof(double) * (size_t)m->n_bars);
  double r = equilibrium_residual(m, lam);
  CHECK(r >= 0);
  CHECK(r < 1e-9);
  double lmin = INFINITY;
  for (int i = 0; i < m->n_bars; i++)
    lmin = fmin(lmin, lam[i]);
  CHECK(lmin > 0);
  for (int s = 0; s < m->n_strings; s++)
    CHECK(m->strings[s].rest_value >= 0);
  if (!(r >= 0 && r < 1e-9 && lmin > 0))
    fprintf(stderr, "  %s: residual %.3g N, smallest bar force density %.3g N/m\n", what, r, lmin);
  free(lam);
}

/* ---- prism ------------------------------------------------------------------------- */

static void test_prism_paper(void) {
  tsg_prism_def p = tsg_default_prism();
  tsg_model *m = NULL;
  CHECK_OK(tsg_generate_prism(&p, &m, NULL, 0));
  if (!m) return;
  CHECK(m->n_nodes == 6 && m->n_bars == 3 && m->n_strings == 9 && m->n_cons == 0);
  for (int i = 0; i < 3; i++) {
    double l = dist(xyz_of(m, m->bars[i].nodes[0]), xyz_of(m, m->bars[i].nodes[1]));
    CHECK_NEAR(l, 0.6952, 1e-4); /* paper Fig. 2 */
    CHECK(m->bars[i].nodes[0] == i + 1 && m->bars[i].nodes[1] == i + 4);
    CHECK_NEAR(xyz_of(m, i + 1)[2], 0.0, 0.0);
    CHECK_NEAR(xyz_of(m, i + 4)[2], 0.5, 0.0);
  }
  MEASURE("prism bar length (m)",
          dist(xyz_of(m, m->bars[0].nodes[0]), xyz_of(m, m->bars[0].nodes[1])));
  /* γ: 3 bottom, 3 top at 5√3, 3 vertical at 15 from each bottom node to the top node 30°
     away */
  for (int s = 0; s < 9; s++) {
    const tsg_string_def *sd = &m->strings[s];
    CHECK(sd->rest_kind == TSG_FORCE_DENSITY);
    CHECK(sd->stiffness == 2000.0 && sd->damping == 0.1);
    CHECK_NEAR(sd->rest_value, s < 6 ? 5.0 * sqrt(3.0) : 15.0, 1e-12);
    if (s >= 6) {
      const double *a = xyz_of(m, sd->nodes[0]), *b = xyz_of(m, sd->nodes[1]);
      CHECK(sd->nodes[0] <= 3 && sd->nodes[1] >= 4);
      double angle = atan2(b[1], b[0]) - atan2(a[1], a[0]);
      angle = fmod(angle + 4 * TSG_PI, 2 * TSG_PI);
      CHECK_NEAR(angle * 180 / TSG_PI, 30.0, 1e-9);
    }
  }
  CHECK(m->bars[0].mass == 0.5 && m->bars[0].diameter == 0.04);
  check_self_stress(m, "prism p = 3");
  double lam[3];
  equilibrium_residual(m, lam);
  for (int i = 0; i < 3; i++)
    CHECK_NEAR(lam[i], 15.0, 1e-9);
  CHECK_OK(tsg_model_finalize(m));
  tsg_model_info info;
  CHECK_OK(tsg_model_get_info(m, &info));
  CHECK(info.constraint_rows == 0);
  double l0[9];
  CHECK_OK(tsg_model_get_rest_lengths(m, l0));
  for (int s = 0; s < 9; s++) {
    const tsg_string_def *sd = &m->strings[s];
    double l = dist(xyz_of(m, sd->nodes[0]), xyz_of(m, sd->nodes[1]));
    CHECK_NEAR(l0[s], l * (1 - sd->rest_value / 2000.0), 1e-15);
  }
  tsg_model_destroy(&m);

  /* --fix-bottom: 9 constraint rows */
  p.fix_bottom = 1;
  CHECK_OK(tsg_generate_prism(&p, &m, NULL, 0));
  CHECK_OK(tsg_model_finalize(m));
  CHECK_OK(tsg_model_get_info(m, &info));
  CHECK(info.constraints == 3 && info.constraint_rows == 9);
  tsg_model_destroy(&m);
}

/* The closed-form force densities balance every p, also with unequal radii. */
static void test_prism_general_p(void) {
  for (int p = 3; p <= 12; p++)
    for (int unequal = 0; unequal < 2; unequal++) {
      tsg_prism_def pp = tsg_default_prism();
      pp.bars = p;
      if (unequal) pp.radius_bottom = 0.4, pp.radius_top = 0.15, pp.height = 0.8;
      tsg_model *m = NULL;
      CHECK_OK(tsg_generate_prism(&pp, &m, NULL, 0));
      if (!m) continue;
      CHECK(m->n_nodes == 2 * p && m->n_bars == p && m->n_strings == 3 * p);
      char what[64];
      snprintf(what, sizeof what, "prism p = %d%s", p, unequal ? " (unequal radii)" : "");
      check_self_stress(m, what);
      double *lam = malloc(sizeof(double) * (size_t)p);
      equilibrium_residual(m, lam);
      for (int i = 0; i < p; i++)
        CHECK_NEAR(lam[i], 15.0, 1e-9);
      free(lam);
      CHECK_OK(tsg_model_finalize(m));
      tsg_model_destroy(&m);
    }
  /* off the equilibrium twist the default set does not balance */
  tsg_prism_def pp = tsg_default_prism();
  pp.twist_deg = 120;
  tsg_model *m = NULL;
  CHECK_OK(tsg_generate_prism(&pp, &m, NULL, 0));
  if (m) CHECK(equilibrium_residual(m, NULL) > 1e-3);
  tsg_model_destroy(&m);
}

/* ---- every kind: sizes, validity, self-stress -------------------------------------- */

static void finalize_and_info(tsg_model *m, tsg_model_info *info) {
  memset(info, 0, sizeof *info);
  CHECK_OK(tsg_model_finalize(m));
  CHECK_OK(tsg_model_get_info(m, info));
  double *l0 = malloc(sizeof(double) * ((size_t)m->n_strings + 1));
  CHECK_OK(tsg_model_get_rest_lengths(m, l0));
  for (int s = 0; s < m->n_strings; s++)
    CHECK(l0[s] > 0);
  free(l0);
}

static void test_tower(void) {
  for (int klass = 1; klass <= 2; klass++)
    for (int p = 3; p <= 5; p++)
      for (int N = 1; N <= 4; N++) {
        tsg_tower_def tp = tsg_default_tower();
        tp.klass = klass;
        tp.bars = p;
        tp.stages = N;
        tsg_model *m = NULL;
        CHECK_OK(tsg_generate_tower(&tp, &m, NULL, 0));
        if (!m) continue;
        if (klass == 1) {
          CHECK(m->n_nodes == 2 * p * N && m->n_bars == p * N && m->n_strings == 3 * p * N);
        } else {
          CHECK(m->n_nodes == p * (N + 1) && m->n_bars == p * N);
          CHECK(m->n_strings == p * (2 * N + 1));
        }
        char what[64];
        snprintf(what, sizeof what, "tower class %d p = %d N = %d", klass, p, N);
        check_self_stress(m, what);
        tsg_model_info info;
        finalize_and_info(m, &info);
        /* class 2: every interior node joins two bars, three pin rows each */
        CHECK(info.constraint_rows == (klass == 2 ? 3 * p * (N - 1) : 0));
        if (klass == 2 && N > 1) CHECK(info.constraint_rows > 0);
        tsg_model_destroy(&m);
      }
  /* class 1 with fixed bottom: only the fixings */
  tsg_tower_def tp = tsg_default_tower();
  tp.fix_bottom = 1;
  tsg_model *m = NULL;
  tsg_model_info info;
  CHECK_OK(tsg_generate_tower(&tp, &m, NULL, 0));
  if (m) {
    finalize_and_info(m, &info);
    CHECK(info.constraint_rows == 9);
  }
  tsg_model_destroy(&m);
  /* class 2 alternates chirality: the two bars at an interior node lie mirrored */
  tp = tsg_default_tower();
  tp.klass = 2;
  tp.stages = 2;
  CHECK_OK(tsg_generate_tower(&tp, &m, NULL, 0));
  if (m) {
    const double *a = xyz_of(m, 1), *b = xyz_of(m, 4), *c = xyz_of(m, 7);
    CHECK_NEAR(a[0], c[0], 1e-15);
    CHECK_NEAR(a[1], c[1], 1e-15);
    CHECK_NEAR(b[2], 0.5, 1e-15);
  }
  tsg_model_destroy(&m);
}

static void test_icosahedron(void) {
  tsg_icosahedron_def ip = tsg_default_icosahedron();
  tsg_model *m = NULL;
  CHECK_OK(tsg_generate_icosahedron(&ip, &m, NULL, 0));
  if (!m) return;
  CHECK(m->n_nodes == 12 && m->n_bars == 6 && m->n_strings == 24);
  double zmin = INFINITY;
  for (int i = 1; i <= 12; i++)
    zmin = fmin(zmin, xyz_of(m, i)[2]);
  CHECK_NEAR(zmin, 0.0, 1e-15);
  for (int i = 0; i < 6; i++)
    CHECK_NEAR(dist(xyz_of(m, m->bars[i].nodes[0]), xyz_of(m, m->bars[i].nodes[1])), 1.0, 1e-15);
  int degree[13] = {0};
  for (int s = 0; s < 24; s++)
    degree[m->strings[s].nodes[0]]++, degree[m->strings[s].nodes[1]]++;
  for (int i = 1; i <= 12; i++)
    CHECK(degree[i] == 4);
  check_self_stress(m, "icosahedron");
  double lam[6];
  equilibrium_residual(m, lam);
  for (int i = 0; i < 6; i++)
    CHECK_NEAR(lam[i], 15.0, 1e-9); /* 1.5 γ */
  tsg_model_info info;
  finalize_and_info(m, &info);
  CHECK(info.constraint_rows == 0);
  tsg_model_destroy(&m);
  /* --radius instead of --bar-length */
  ip.radius = sqrt(5.0) / 4 * 2.0;
  CHECK_OK(tsg_generate_icosahedron(&ip, &m, NULL, 0));
  if (m) CHECK_NEAR(dist(xyz_of(m, 1), xyz_of(m, 2)), 2.0, 1e-12);
  tsg_model_destroy(&m);
}

static int ipow4(int q) {
  return 1 << (2 * q);
}

static void test_selfsimilar(void) {
  for (int dbar = 0; dbar < 2; dbar++)
    for (int q = 1; q <= 3; q++) {
      tsg_selfsim_def sp = tsg_default_selfsim();
      sp.q = q;
      tsg_model *m = NULL;
      CHECK_OK((dbar ? tsg_generate_dbar : tsg_generate_tbar)(&sp, &m, NULL, 0));
      if (!m) continue;
      int P = ipow4(q);
      CHECK(m->n_bars == P);
      if (dbar) {
        CHECK(m->n_nodes == 2 + 2 * (P - 1) / 3);
        CHECK(m->n_strings == 1 + (P - 1) / 3);
      } else {
        CHECK(m->n_nodes == P + 1);
        CHECK(m->n_strings == 4 * (P - 1) / 3);
      }
      for (int i = 1; i <= m->n_nodes; i++)
        CHECK(xyz_of(m, i)[2] == 0.0); /* planar */
      char what[64];
      snprintf(what, sizeof what, "%s q = %d", dbar ? "D-bar" : "T-bar", q);
      check_self_stress(m, what);
      tsg_model_info info;
      finalize_and_info(m, &info);
      CHECK(info.constraint_rows > 0); /* class k: bars share nodes */
      CHECK_NEAR(dist(xyz_of(m, 1), xyz_of(m, 2)), 1.0, 1e-15);
      tsg_model_destroy(&m);
    }
}

static void test_grid(void) {
  tsg_grid_def gp = tsg_default_grid();
  gp.nx = 3;
  gp.ny = 2;
  tsg_model *m = NULL;
  CHECK_OK(tsg_generate_grid(&gp, &m, NULL, 0));
  if (!m) return;
  int cells = 6, links = 2 * ((3 - 1) * 2 + 3 * (2 - 1));
  CHECK(m->n_nodes == 6 * cells && m->n_bars == 3 * cells && m->n_strings == 9 * cells + links);
  /* links join neighbouring prisms at their closest nodes: shorter than the spacing */
  for (int s = 9 * cells; s < m->n_strings; s++) {
    const tsg_string_def *sd = &m->strings[s];
    double l = dist(xyz_of(m, sd->nodes[0]), xyz_of(m, sd->nodes[1]));
    CHECK(l < gp.spacing && l > gp.spacing - 2 * gp.radius - 1e-12);
    CHECK(sd->rest_value == 0.0);
    CHECK((sd->nodes[0] - 1) / 6 != (sd->nodes[1] - 1) / 6);
  }
  check_self_stress(m, "grid 3 x 2");
  tsg_model_info info;
  finalize_and_info(m, &info);
  CHECK(info.constraint_rows == 0);
  tsg_model_destroy(&m);
  gp.fix_bottom = 1;
  CHECK_OK(tsg_generate_grid(&gp, &m, NULL, 0));
  if (m) {
    finalize_and_info(m, &info);
    CHECK(info.constraint_rows == 9 * cells);
  }
  tsg_model_destroy(&m);
}

/* ---- environment, bad parameters --------------------------------------------------- */

static void test_environment(void) {
  tsg_prism_def p = tsg_default_prism();
  p.common.lift = 1.0;
  p.common.gravity = 9.81;
  p.common.ground = 1;
  p.common.water = 1;
  p.common.flow_velocity[0] = 3;
  p.common.sim.t_end = 2;
  tsg_model *m = NULL;
  CHECK_OK(tsg_generate_prism(&p, &m, NULL, 0));
  if (!m) return;
  CHECK(xyz_of(m, 1)[2] == 1.0 && xyz_of(m, 4)[2] == 1.5);
  CHECK(m->gravity[0] == 0 && m->gravity[2] == -9.81);
  CHECK(m->ground.enabled && m->ground.stiffness == 3000 && m->ground.damping == 3 &&
        m->ground.clamp && m->ground.height == 0);
  CHECK(m->fluid.enabled && m->fluid.density == 1000 && m->fluid.viscosity == 1e-3 &&
        m->fluid.velocity[0] == 3 && m->fluid.c_added_mass == 1 && !m->fluid.buoyancy);
  CHECK(m->sim.t_end == 2);
  CHECK_OK(tsg_model_finalize(m));
  tsg_model_destroy(&m);
}

static void expect_arg_error(tsg_status st, tsg_model *m, const char *err) {
  CHECK(st == TSG_ERR_ARG);
  CHECK(m == NULL);
  CHECK(err[0] != 0 && !strchr(err, '\n'));
}

static void test_bad_parameters(void) {
  char err[256];
  tsg_model *m = (tsg_model *)&err; /* must come back NULL */
  tsg_status st;
  tsg_prism_def p = tsg_default_prism();
  p.bars = 2;
  st = tsg_generate_prism(&p, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  p = tsg_default_prism();
  p.gamma_vertical = 2000; /* = k: rest length 0 */
  st = tsg_generate_prism(&p, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  CHECK(strstr(err, "rest length") != NULL);
  p = tsg_default_prism();
  p.common.bar_mass = 0;
  st = tsg_generate_prism(&p, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  p = tsg_default_prism();
  p.common.flow_velocity[0] = 1; /* without water */
  st = tsg_generate_prism(&p, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  tsg_tower_def t = tsg_default_tower();
  t.klass = 3;
  st = tsg_generate_tower(&t, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  t = tsg_default_tower();
  t.stages = 0;
  st = tsg_generate_tower(&t, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  tsg_icosahedron_def ip = tsg_default_icosahedron();
  ip.radius = 1;
  ip.bar_length = 1;
  st = tsg_generate_icosahedron(&ip, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  tsg_selfsim_def sp = tsg_default_selfsim();
  sp.q = 0;
  st = tsg_generate_tbar(&sp, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  sp = tsg_default_selfsim();
  sp.angle_deg = 75;
  st = tsg_generate_dbar(&sp, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  tsg_grid_def gp = tsg_default_grid();
  gp.spacing = 0.4; /* < 2 r */
  st = tsg_generate_grid(&gp, &m, err, sizeof err);
  expect_arg_error(st, m, err);
  CHECK(tsg_generate_grid(NULL, &m, err, sizeof err) == TSG_ERR_ARG);
}

/* ≥ 30,000 bars in linear time (generation only: see the note in docs/generators.md
   about tsg_model_finalize at this size). */
static void test_scaling(void) {
  double t[2];
  for (int r = 0; r < 2; r++) {
    tsg_tower_def tp = tsg_default_tower();
    tp.stages = r ? 10000 : 5000;
    tsg_model *m = NULL;
    double t0 = now();
    CHECK_OK(tsg_generate_tower(&tp, &m, NULL, 0));
    t[r] = now() - t0;
    if (m) CHECK(m->n_bars == 3 * tp.stages);
    if (m && r) {
      FILE *f = fopen("/dev/null", "w");
      double t1 = now();
      CHECK_OK(tsgi_model_write_yaml(m, NULL, f));
      MEASURE("tower 30000 bars: write yaml (s)", now() - t1);
      fclose(f);
    }
    tsg_model_destroy(&m);
  }
  MEASURE("tower 15000 bars: generate (s)", t[0]);
  MEASURE("tower 30000 bars: generate (s)", t[1]);
  CHECK(t[1] < 2.0);
  tsg_grid_def gp = tsg_default_grid();
  gp.nx = gp.ny = 100;
  tsg_model *m = NULL;
  double t0 = now();
  CHECK_OK(tsg_generate_grid(&gp, &m, NULL, 0));
  double tg = now() - t0;
  MEASURE("grid 100 x 100 (30000 bars): generate (s)", tg);
  if (m) CHECK(m->n_bars == 30000 && m->n_strings == 90000 + 2 * 2 * 99 * 100);
  CHECK(tg < 2.0);
  tsg_model_destroy(&m);
  tsg_tower_def tp = tsg_default_tower();
  tp.klass = 2;
  tp.stages = 10000;
  t0 = now();
  CHECK_OK(tsg_generate_tower(&tp, &m, NULL, 0));
  MEASURE("tower class 2, 30000 bars: generate (s)", now() - t0);
  tsg_model_destroy(&m);
  tsg_selfsim_def sp = tsg_default_selfsim();
  sp.q = 8;
  t0 = now();
  CHECK_OK(tsg_generate_tbar(&sp, &m, NULL, 0));
  MEASURE("T-bar q = 8 (65536 bars): generate (s)", now() - t0);
  if (m) CHECK(m->n_bars == 65536);
  tsg_model_destroy(&m);
}

/* ---- the YAML writer --------------------------------------------------------------- */

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
  if (s) s[n] = 0;
  fclose(f);
  return s;
}

/* A model using every feature of the format (and valid, for the loader). */
static tsg_model *feature_model(void) {
  tsg_model *m = NULL;
  if (tsg_model_create(&m)) return NULL;
  const double x[6][3] = {{0, 0, 0},   {1, 0, 0},       {1, 0, 0},
                          {1, 1, 0.5}, {0.1, 0.2, 0.3}, {0.1, 0.2, 1.3}};
  for (int i = 0; i < 6; i++)
    tsg_model_add_node(m, x[i], NULL);
  const int bars[3][2] = {{1, 2}, {3, 4}, {5, 6}};
  for (int i = 0; i < 3; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = bars[i][0], b.nodes[1] = bars[i][1];
    b.mass = 0.3 + 0.1 * i;
    b.diameter = 0.01 * (i + 1);
    tsg_model_add_bar(m, &b);
  }
  tsg_string_def s = tsg_default_string();
  s.nodes[0] = 1, s.nodes[1] = 4, s.stiffness = 1500, s.damping = 0.2;
  s.rest_kind = TSG_REST_LENGTH, s.rest_value = 1.2;
  tsg_model_add_string(m, &s);
  s.nodes[0] = 2, s.nodes[1] = 6, s.rest_kind = TSG_PRESTRAIN, s.rest_value = 0.01;
  s.strain_limit = 0.5;
  tsg_model_add_string(m, &s);
  s.nodes[0] = 4, s.nodes[1] = 5, s.rest_kind = TSG_FORCE_DENSITY, s.rest_value = 1.0 / 3.0;
  s.strain_limit = 0, s.damping = 0;
  tsg_model_add_string(m, &s);
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1;
  tsg_model_add_constraint(m, &c);
  c.nodes[0] = 5, c.axes = TSG_AXIS_X | TSG_AXIS_Z, c.friction = 0.2;
  tsg_model_add_constraint(m, &c);
  c = tsg_default_constraint();
  c.kind = TSG_PIN, c.nodes[0] = 2, c.nodes[1] = 3, c.friction = 0.05;
  tsg_model_add_constraint(m, &c);
  c = tsg_default_constraint();
  c.nodes[0] = 6, c.axes = TSG_AXIS_Y, c.has_at = 1;
  memcpy(c.at, x[5], sizeof c.at);
  tsg_model_add_constraint(m, &c);
  tsg_model_add_load(m, 4, (const double[3]){0, 0, -1.5});
  tsg_model_set_initial_velocity(m, 4, (const double[3]){1, 0, 0});
  tsg_model_set_initial_velocity(m, 5, (const double[3]){0, 0.3, 0});
  tsg_model_set_initial_velocity(m, 6, (const double[3]){0.5, 0, 0});
  tsg_model_set_gravity(m, (const double[3]){0.1, 0, -9.81});
  tsg_ground_def g = tsg_default_ground();
  g.enabled = 1, g.height = -0.5, g.stiffness = 2500, g.damping = 2.5, g.clamp = 0;
  tsg_model_set_ground(m, &g);
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1, f.density = 1025, f.viscosity = 1.07e-3;
  f.velocity[0] = 0.3, f.velocity[1] = -0.1;
  f.c_tangential = 0.9, f.c_pressure = 1.1, f.c_added_mass = 0.95, f.c_coupling = -2;
  f.buoyancy = 1, f.flow = TSG_FLOW_SHEAR, f.shear_z0 = -1, f.shear_height = 2;
  f.added_mass_model = TSG_ADDED_MASS_PAPER;
  tsg_model_set_fluid(m, &f);
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = 2.5, o.output_dt = 0.005, o.method = TSG_METHOD_BDF, o.rtol = 1e-6, o.atol = 1e-9;
  o.solver = TSG_SOLVER_SPARSE, o.project = 1, o.max_steps = 12345, o.min_step = 1e-12;
  o.max_drift = 2e-3;
  tsg_model_set_sim_options(m, &o);
  return m;
}

static void tmp_path(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "%s/gen_test_%ld_%s", TSG_BINARY_DIR, (long)getpid(), name);
}

static void test_save_keys(void) {
  char path[512], err[256];
  tmp_path(path, sizeof path, "features.yaml");
  tsg_model *m = feature_model();
  CHECK(m != NULL);
  if (!m) return;
  CHECK_OK(tsg_model_finalize(m)); /* valid */
  CHECK_OK(tsg_model_save(m, path, err, sizeof err));
  char *s = slurp(path);
  CHECK(s != NULL);
  if (s) {
    static const char *const keys[] = {
        "format: tsgflow/1\n",
        "\nnodes:\n",
        "\nbars:\n",
        "\nstrings:\n",
        "\nconstraints:\n",
        "\ngravity: [0.1, 0, -9.81]\n",
        "\nground: {height: -0.5, stiffness: 2500, damping: 2.5, clamp: false}\n",
        "\nfluid: {density: 1025, viscosity: 0.00107, velocity: [0.3, -0.1, 0], "
        "coefficients: {tangential: 0.9, pressure: 1.1, added_mass: 0.95, coupling: -2}, "
        "buoyancy: true, flow: shear, shear: {z0: -1, height: 2}, added_mass_model: paper}\n",
        "\nloads:\n  - {node: 4, force: [0, 0, -1.5]}\n",
        "\ninitial_velocities:\n",
        "  - [1, 0, 0]\n",
        "\nsimulation: {t_end: 2.5, output_dt: 0.005, method: bdf, "
        "rtol: 1.0e-06, atol: 1.0e-09, solver: sparse, project: true, max_steps: 12345, "
        "min_step: 1.0e-12, max_drift: 0.002}\n",
        "  - {nodes: [1, 4], stiffness: 1500, damping: 0.2, rest_length: 1.2}\n",
        "  - {nodes: [2, 6], stiffness: 1500, damping: 0.2, prestrain: 0.01, "
        "strain_limit: 0.5}\n",
        "  - {nodes: [4, 5], stiffness: 1500, damping: 0, force_density: "
        "0.3333333333333333}\n",
        "  - {fix: 1}\n",
        "  - {fix: 5, axes: [x, z], friction: 0.2}\n",
        "  - {pin: [2, 3], friction: 0.05}\n",
        "  - {fix: 6, axes: [y], at: [0.1, 0.2, 1.3]}\n",
        "  - {nodes: [1, 2], mass: 0.3, diameter: 0.01}\n",
        "  - [0.1, 0.2, 0.3]\n"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
      int found = strstr(s, keys[k]) != NULL;
      CHECK(found);
      if (!found) fprintf(stderr, "  missing: %s", keys[k]);
    }
    free(s);
  }
  tsg_model_destroy(&m);

  /* a plain prism: no ground, fluid, loads, velocities or constraints */
  tsg_prism_def p = tsg_default_prism();
  CHECK_OK(tsg_generate_prism(&p, &m, NULL, 0));
  tsgi_yaml_meta meta = {"a \"quoted\" name", "line one\nline two"};
  CHECK_OK(tsgi_model_save_yaml(m, &meta, path, err, sizeof err)); /* over the old file */
  s = slurp(path);
  if (s) {
    CHECK(!strncmp(s, "# line one\n# line two\nformat: tsgflow/1\n", 40));
    CHECK(strstr(s, "\nname: \"a \\\"quoted\\\" name\"\n") != NULL);
    CHECK(!strstr(s, "ground:") && !strstr(s, "fluid:") && !strstr(s, "loads:"));
    CHECK(!strstr(s, "initial_velocities:") && !strstr(s, "constraints:"));
    CHECK(strstr(s, "force_density: 15}") != NULL);
    /* numbers read back exactly */
    const char *n2 = strstr(s, "nodes:\n  - [");
    n2 = n2 ? strstr(n2 + 12, "\n  - [") : NULL;
    if (n2) {
      char *e;
      double a = strtod(n2 + 6, &e), b = strtod(e + 1, &e), c = strtod(e + 1, &e);
      CHECK(a == xyz_of(m, 2)[0] && b == xyz_of(m, 2)[1] && c == xyz_of(m, 2)[2]);
    } else
      CHECK(n2 != NULL);
    free(s);
  }
  tsg_model_destroy(&m);
  remove(path);
}

static void test_save_errors(void) {
  char err[256], path[512];
  tsg_model *m = feature_model();
  CHECK(tsg_model_save(NULL, "x.yaml", err, sizeof err) == TSG_ERR_ARG);
  CHECK(tsg_model_save(m, NULL, err, sizeof err) == TSG_ERR_ARG);
  snprintf(path, sizeof path, "%s/no/such/dir/model.yaml", TSG_BINARY_DIR);
  CHECK(tsg_model_save(m, path, err, sizeof err) == TSG_ERR_IO);
  CHECK(strstr(err, path) == err && !strchr(err, '\n'));
  CHECK(tsg_model_save(m, path, NULL, 0) == TSG_ERR_IO);
  /* no temporary file is left behind */
  tmp_path(path, sizeof path, "atomic.yaml");
  CHECK_OK(tsg_model_save(m, path, err, sizeof err));
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "ls '%s'.tmp.* >/dev/null 2>&1", path);
  CHECK(system(cmd) != 0);
  remove(path);
  tsg_model_destroy(&m);
}

/* ---- round trip through the loader ------------------------------------------------- */

#define SAME(field) same &= (a->field == b->field)

static int same_model(const tsg_model *a, const tsg_model *b) {
  int same = 1;
  SAME(n_nodes);
  SAME(n_bars);
  SAME(n_strings);
  SAME(n_cons);
  SAME(n_loads);
  if (!same) return 0;
  for (int i = 0; i < 3 * a->n_nodes; i++) {
    SAME(node_xyz[i]);
    SAME(node_vel[i]);
  }
  for (int i = 0; i < a->n_bars; i++) {
    SAME(bars[i].nodes[0]);
    SAME(bars[i].nodes[1]);
    SAME(bars[i].mass);
    SAME(bars[i].diameter);
  }
  for (int i = 0; i < a->n_strings; i++) {
    SAME(strings[i].nodes[0]);
    SAME(strings[i].nodes[1]);
    SAME(strings[i].stiffness);
    SAME(strings[i].damping);
    SAME(strings[i].rest_kind);
    SAME(strings[i].rest_value);
    same &= (a->strings[i].strain_limit > 0 ? a->strings[i].strain_limit : 0) ==
            (b->strings[i].strain_limit > 0 ? b->strings[i].strain_limit : 0);
  }
  for (int i = 0; i < a->n_cons; i++) {
    const tsg_constraint_def *x = &a->cons[i], *y = &b->cons[i];
    same &= x->kind == y->kind && x->nodes[0] == y->nodes[0] && x->friction == y->friction;
    if (x->kind == TSG_PIN)
      same &= x->nodes[1] == y->nodes[1];
    else {
      same &= (x->axes ? x->axes : 7u) == (y->axes ? y->axes : 7u) && !x->has_at == !y->has_at;
      if (x->has_at && y->has_at)
        same &= x->at[0] == y->at[0] && x->at[1] == y->at[1] && x->at[2] == y->at[2];
    }
  }
  for (int i = 0; i < a->n_loads; i++) {
    SAME(load_node[i]);
    for (int k = 0; k < 3; k++)
      SAME(load_force[3 * i + k]);
  }
  for (int k = 0; k < 3; k++)
    SAME(gravity[k]);
  same &= !a->ground.enabled == !b->ground.enabled;
  if (a->ground.enabled) {
    SAME(ground.height);
    SAME(ground.stiffness);
    SAME(ground.damping);
    same &= !a->ground.clamp == !b->ground.clamp;
  }
  same &= !a->fluid.enabled == !b->fluid.enabled;
  if (a->fluid.enabled) {
    SAME(fluid.density);
    SAME(fluid.viscosity);
    for (int k = 0; k < 3; k++)
      SAME(fluid.velocity[k]);
    SAME(fluid.c_tangential);
    SAME(fluid.c_pressure);
    SAME(fluid.c_added_mass);
    SAME(fluid.c_coupling);
    SAME(fluid.added_mass_model);
    same &= !a->fluid.buoyancy == !b->fluid.buoyancy;
    SAME(fluid.flow);
    if (a->fluid.flow == TSG_FLOW_SHEAR) {
      SAME(fluid.shear_z0);
      SAME(fluid.shear_height);
    }
  }
  SAME(sim.t_end);
  SAME(sim.output_dt);
  SAME(sim.method);
  SAME(sim.rtol);
  SAME(sim.atol);
  SAME(sim.solver);
  same &= !a->sim.project == !b->sim.project;
  SAME(sim.max_steps);
  SAME(sim.min_step);
  SAME(sim.max_drift);
  return same;
}

/* 1: the loader works, 0: it is still the placeholder. */
static int loader_available(void) {
  char path[512], err[512];
  tmp_path(path, sizeof path, "probe.yaml");
  tsg_prism_def p = tsg_default_prism();
  tsg_model *m = NULL, *back = NULL;
  if (tsg_generate_prism(&p, &m, NULL, 0) || tsg_model_save(m, path, NULL, 0)) {
    tsg_model_destroy(&m);
    return 1; /* let the real test report the failure */
  }
  tsg_status st = tsg_model_load(path, &back, err, sizeof err);
  tsg_model_destroy(&m);
  tsg_model_destroy(&back);
  remove(path);
  return !(st == TSG_ERR_IO && strstr(err, "loader not built yet"));
}

static void round_trip(tsg_model *m, const char *what) {
  char path[512], err[512] = "";
  tmp_path(path, sizeof path, "roundtrip.yaml");
  CHECK_OK(tsg_model_save(m, path, err, sizeof err));
  tsg_model *back = NULL;
  tsg_status st = tsg_model_load(path, &back, err, sizeof err);
  CHECK_OK(st);
  if (st) fprintf(stderr, "  %s: %s\n", what, err);
  if (back) {
    int same = same_model(m, back);
    CHECK(same);
    if (!same) fprintf(stderr, "  %s: the loaded model differs from the saved one\n", what);
    if (m->finalized && back->finalized) {
      double *a = malloc(sizeof(double) * ((size_t)m->n_strings + 1));
      double *b = malloc(sizeof(double) * ((size_t)m->n_strings + 1));
      tsg_model_get_rest_lengths(m, a);
      tsg_model_get_rest_lengths(back, b);
      for (int s = 0; s < m->n_strings; s++)
        CHECK(a[s] == b[s]);
      free(a);
      free(b);
    }
  }
  tsg_model_destroy(&back);
  remove(path);
}

static void test_round_trip(void) {
  tsg_model *m = feature_model();
  if (m) {
    CHECK_OK(tsg_model_finalize(m));
    round_trip(m, "feature model");
  }
  tsg_model_destroy(&m);
  tsg_prism_def p = tsg_default_prism();
  p.common.water = 1, p.common.ground = 1, p.common.gravity = 9.81, p.common.lift = 1,
  p.fix_bottom = 1;
  if (!tsg_generate_prism(&p, &m, NULL, 0)) round_trip(m, "prism");
  tsg_model_destroy(&m);
  tsg_tower_def t = tsg_default_tower();
  t.klass = 2;
  if (!tsg_generate_tower(&t, &m, NULL, 0)) round_trip(m, "tower");
  tsg_model_destroy(&m);
  tsg_icosahedron_def ip = tsg_default_icosahedron();
  if (!tsg_generate_icosahedron(&ip, &m, NULL, 0)) round_trip(m, "icosahedron");
  tsg_model_destroy(&m);
  tsg_selfsim_def sp = tsg_default_selfsim();
  if (!tsg_generate_tbar(&sp, &m, NULL, 0)) round_trip(m, "tbar");
  tsg_model_destroy(&m);
  if (!tsg_generate_dbar(&sp, &m, NULL, 0)) round_trip(m, "dbar");
  tsg_model_destroy(&m);
  tsg_grid_def gp = tsg_default_grid();
  if (!tsg_generate_grid(&gp, &m, NULL, 0)) round_trip(m, "grid");
  tsg_model_destroy(&m);
}

/* ---- the command line -------------------------------------------------------------- */

static const char *cli_bin(void) {
  static char bin[512];
  snprintf(bin, sizeof bin, "%s/tsgflow", TSG_BINARY_DIR);
  return access(bin, X_OK) == 0 ? bin : NULL;
}

/* Exit status of `tsgflow ARGS`, stdout to out_path, stderr to err_path. */
static int run_cli(const char *args, const char *out_path, const char *err_path) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "'%s' %s >'%s' 2>'%s'", cli_bin(), args, out_path, err_path);
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static int count_lines(const char *s) {
  int n = 0;
  for (; s && *s; s++)
    n += *s == '\n';
  return n;
}

static void test_cli(void) {
  char out[512], err[512];
  tmp_path(out, sizeof out, "cli.out");
  tmp_path(err, sizeof err, "cli.err");
  static const struct {
    const char *args;
    int status;
  } cases[] = {
      {"generate prism --bars 2", 2},
      {"generate prism --nope", 2},
      {"generate prism --height", 2},
      {"generate prism --height abc", 2},
      {"generate prism --height -1", 2},
      {"generate prism --fluid oil", 2},
      {"generate prism --flow-velocity 1,2", 2},
      {"generate prism --flow-velocity 3,0,0", 2}, /* without water */
      {"generate prism --gamma-top 2500", 2},      /* >= k */
      {"generate prism --fix-bottom=1", 2},
      {"generate prism stray", 2},
      {"generate tower --class 3", 2},
      {"generate grid --spacing 0.3", 2},
      {"generate icosahedron --radius 1 --bar-length 1", 2},
      {"generate teapot", 2},
      {"generate", 2},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    int rc = run_cli(cases[i].args, out, err);
    char *e = slurp(err);
    CHECK(rc == cases[i].status);
    if (strcmp(cases[i].args, "generate")) CHECK(count_lines(e) == 1);
    if (rc != cases[i].status || (strcmp(cases[i].args, "generate") && count_lines(e) != 1))
      fprintf(stderr, "  tsgflow %s: exit %d, stderr: %s\n", cases[i].args, rc, e ? e : "");
    free(e);
  }
  /* --help of each kind: exit 0, every option with a default */
  static const char *const kinds[][12] = {
      {"prism", "--bars", "--radius-bottom", "--radius-top", "--height", "--twist",
       "--gamma-bottom", "--gamma-top", "--gamma-vertical", "--lift", "--fix-bottom", NULL},
      {"tower", "--stages", "--bars", "--class", "--radius", "--height", "--fix-bottom", NULL},
      {"icosahedron", "--radius", "--bar-length", "--gamma", NULL},
      {"tbar", "--q", "--length", "--angle", "--gamma", NULL},
      {"dbar", "--q", "--length", "--angle", "--gamma", NULL},
      {"grid", "--nx", "--ny", "--spacing", "--gamma-link", "--fix-bottom", NULL}};
  static const char *const common[] = {
      "--bar-mass", "--bar-diameter", "--stiffness",     "--damping",   "--gravity",
      "--ground",   "--fluid",        "--flow-velocity", "--t-end",     "--output-dt",
      "--rtol",     "--atol",         "--name",          "-o, --output"};
  for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
    char args[128];
    snprintf(args, sizeof args, "generate %s --help", kinds[k][0]);
    CHECK(run_cli(args, out, err) == 0);
    char *h = slurp(out);
    if (!h) continue;
    for (int j = 1; kinds[k][j]; j++)
      CHECK(strstr(h, kinds[k][j]) != NULL);
    for (size_t j = 0; j < sizeof common / sizeof common[0]; j++)
      CHECK(strstr(h, common[j]) != NULL);
    free(h);
    /* and the default model goes to standard output */
    snprintf(args, sizeof args, "generate %s", kinds[k][0]);
    CHECK(run_cli(args, out, err) == 0);
    h = slurp(out);
    CHECK(h && strstr(h, "\nformat: tsgflow/1\n") && strstr(h, "\nsimulation: {"));
    free(h);
  }
  remove(out);
  remove(err);
}

int main(void) {
  RUN(test_prism_paper);
  RUN(test_prism_general_p);
  RUN(test_tower);
  RUN(test_icosahedron);
  RUN(test_selfsimilar);
  RUN(test_grid);
  RUN(test_environment);
  RUN(test_bad_parameters);
  RUN(test_scaling);
  RUN(test_save_keys);
  RUN(test_save_errors);
  if (loader_available())
    RUN(test_round_trip);
  else
    printf("round trip skipped: loader missing\n");
  if (cli_bin())
    RUN(test_cli);
  else
    printf("command line checks skipped: %s/tsgflow not built\n", TSG_BINARY_DIR);
  return TSG_TEST_DONE();
}
