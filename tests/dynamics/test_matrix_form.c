/* Cross-check of the vector-form accelerations (tsgi_dyn_eval, paper §4) against the
 * independent matrix form (tsgi_matrix_form_accel, paper §5) on models built through the
 * public API, at random states that respect the bar lengths and the constraints; plus
 * hand-derived accelerations of single bars (eq. 88). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dynamics/dynamics.h"
#include "dynamics/matrix_form.h"
#include "tsg_test.h"
#include "tsgflow.h"

#define PI 3.14159265358979323846

/* ---- random numbers (xorshift64*, fixed seed) ---- */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double urand(void) { /* uniform in [-1, 1) */
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  uint64_t r = rng_state * 0x2545F4914F6CDD1Dull;
  return 2.0 * ((double)(r >> 11) / 9007199254740992.0) - 1.0;
}

/* ---- small dense solve (Gaussian elimination, partial pivoting), A is k×k row-major ---- */
static int gauss(int k, double *A, double *x) {
  for (int c = 0; c < k; c++) {
    int p = c;
    for (int r = c + 1; r < k; r++)
      if (fabs(A[r * k + c]) > fabs(A[p * k + c])) p = r;
    if (!(fabs(A[p * k + c]) > 0)) return -1;
    if (p != c) {
      for (int j = 0; j < k; j++) {
        double t = A[c * k + j];
        A[c * k + j] = A[p * k + j];
        A[p * k + j] = t;
      }
      double t = x[c];
      x[c] = x[p];
      x[p] = t;
    }
    for (int r = c + 1; r < k; r++) {
      double f = A[r * k + c] / A[c * k + c];
      for (int j = c; j < k; j++)
        A[r * k + j] -= f * A[c * k + j];
      x[r] -= f * x[c];
    }
  }
  for (int c = k - 1; c >= 0; c--) {
    double s = x[c];
    for (int j = c + 1; j < k; j++)
      s -= A[c * k + j] * x[j];
    x[c] = s / A[c * k + c];
  }
  return 0;
}

/* Jacobian J (nb × nr) of c_i = ½‖b_i‖² with respect to the reduced coordinates. */
static void bar_jacobian(const tsg_model *m, const double *n, double *J) {
  memset(J, 0, sizeof(double) * (size_t)m->nb * (size_t)m->nr);
  for (int i = 0; i < m->nb; i++)
    for (int e = 0; e < 2; e++)
      for (int k = 0; k < 3; k++) {
        int c = 6 * i + 3 * e + k, q = m->coord_class[c];
        if (q < 0) continue;
        double b = n[6 * i + 3 + k] - n[6 * i + k];
        J[i * m->nr + q] += (e ? 1.0 : -1.0) * b * m->class_w[q];
      }
}

/* v ← v − Jᵀ (J Jᵀ)⁻¹ (J v − c): Gauss-Newton step (c ≠ NULL) or projection (c = NULL). */
static int jt_solve(const tsg_model *m, const double *J, const double *cvals, double *v) {
  const int nb = m->nb, nr = m->nr;
  double *A = malloc(sizeof(double) * (size_t)(nb * nb)), *y = malloc(sizeof(double) * (size_t)nb);
  for (int i = 0; i < nb; i++) {
    double s = 0;
    for (int q = 0; q < nr; q++)
      s += J[i * nr + q] * v[q];
    y[i] = cvals ? cvals[i] : s;
    for (int j = 0; j < nb; j++) {
      double a = 0;
      for (int q = 0; q < nr; q++)
        a += J[i * nr + q] * J[j * nr + q];
      A[i * nb + j] = a;
    }
  }
  int rc = gauss(nb, A, y);
  if (!rc)
    for (int q = 0; q < nr; q++)
      for (int i = 0; i < nb; i++)
        v[q] -= J[i * nr + q] * y[i];
  free(A);
  free(y);
  return rc;
}

/* A random state near the initial one: positions perturbed by about @p amp (m) and moved
 * back onto the bar lengths; velocities of size about @p vamp (m/s) with ḃ ⊥ b; both in
 * the constraint manifold (built in reduced coordinates, n = P†d + P⊥ q). */
static int random_state(const tsg_model *m, double amp, double vamp, double *n, double *nd) {
  const int nr = m->nr, nb = m->nb;
  double *q = malloc(sizeof(double) * (size_t)nr), *qd = malloc(sizeof(double) * (size_t)nr);
  double *J = malloc(sizeof(double) * (size_t)(nb * nr)), *c = malloc(sizeof(double) * (size_t)nb);
  tsgi_reduce(m, m->n0, q);
  for (int k = 0; k < nr; k++)
    q[k] += amp * urand();
  int rc = -1;
  for (int it = 0; it < 100; it++) {
    tsgi_expand(m, q, n, 0);
    double worst = 0;
    for (int i = 0; i < nb; i++) {
      double l2 = 0;
      for (int k = 0; k < 3; k++)
        l2 += pow(n[6 * i + 3 + k] - n[6 * i + k], 2);
      c[i] = 0.5 * (l2 - m->L[i] * m->L[i]);
      worst = fmax(worst, fabs(sqrt(l2) - m->L[i]));
    }
    if (worst < 1e-14) {
      rc = 0;
      break;
    }
    bar_jacobian(m, n, J);
    if (jt_solve(m, J, c, q)) break;
  }
  tsgi_expand(m, q, n, 0);
  for (int k = 0; k < nr; k++)
    qd[k] = vamp * urand();
  bar_jacobian(m, n, J);
  if (!rc) rc = jt_solve(m, J, NULL, qd);
  tsgi_expand(m, qd, nd, 1);
  free(q);
  free(qd);
  free(J);
  free(c);
  return rc;
}

/* ---- models ---- */
typedef struct {
  int fix_bottom;        /* fix nodes 1-3 */
  double fix_friction;   /* η of those fixes */
  int fluid;             /* water */
  double flow[3];        /* fluid velocity */
  int wave;              /* Airy wave field and buoyancy */
  double gravity;        /* m/s² downwards */
  int ground;            /* ground at z = 0 */
  double ground_damping; /* cg if > 0 (default 3 N s/m) */
  int slack;             /* vertical strings with rest length 1.3 l, top ones 1.01 l */
  double gamma_vertical;
} prism_opts;

/* The paper's 3-bar prism (MODEL.md §5): nodes 1-3 bottom, 4-6 top, bar i: i -> i+3. */
static tsg_model *prism(const prism_opts *o) {
  tsg_model *m = NULL;
  CHECK_OK(tsg_model_create(&m));
  double x[6][3];
  for (int i = 0; i < 3; i++) {
    double a = 2.0 * PI * i / 3.0, at = a + 150.0 * PI / 180.0;
    x[i][0] = 0.25 * cos(a), x[i][1] = 0.25 * sin(a), x[i][2] = 0.0;
    x[i + 3][0] = 0.25 * cos(at), x[i + 3][1] = 0.25 * sin(at), x[i + 3][2] = 0.5;
  }
  for (int i = 0; i < 6; i++)
    CHECK_OK(tsg_model_add_node(m, x[i], NULL));
  for (int i = 0; i < 3; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = i + 1, b.nodes[1] = i + 4, b.mass = 0.5, b.diameter = 0.04;
    CHECK_OK(tsg_model_add_bar(m, &b));
  }
  const double g0 = 5.0 * sqrt(3.0);
  for (int kind = 0; kind < 3; kind++)
    for (int i = 0; i < 3; i++) {
      tsg_string_def s = tsg_default_string();
      s.stiffness = 2000, s.damping = 0.1, s.rest_kind = TSG_FORCE_DENSITY, s.rest_value = g0;
      if (kind == 0)
        s.nodes[0] = i + 1, s.nodes[1] = (i + 1) % 3 + 1; /* bottom */
      else if (kind == 1)
        s.nodes[0] = i + 4, s.nodes[1] = (i + 1) % 3 + 4; /* top */
      else
        s.nodes[0] = i + 1, s.nodes[1] = (i + 2) % 3 + 4; /* vertical */
      if (kind == 2 && o->gamma_vertical > 0) s.rest_value = o->gamma_vertical;
      if (o->slack && kind >= 1) {
        s.rest_kind = TSG_PRESTRAIN;
        s.rest_value = kind == 2 ? 1.0 / 1.3 - 1.0 : 1.0 / 1.01 - 1.0; /* l0 = 1.3 l, 1.01 l */
      }
      CHECK_OK(tsg_model_add_string(m, &s));
    }
  if (o->fix_bottom)
    for (int i = 0; i < 3; i++) {
      tsg_constraint_def c = tsg_default_constraint();
      c.nodes[0] = i + 1, c.friction = o->fix_friction;
      CHECK_OK(tsg_model_add_constraint(m, &c));
    }
  if (o->fluid) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    memcpy(f.velocity, o->flow, sizeof f.velocity);
    if (o->wave) {
      f.flow = TSG_FLOW_WAVE, f.wave_height = 0.3, f.wave_period = 2.0, f.wave_depth_z0 = 0.8;
      f.buoyancy = 1;
    }
    CHECK_OK(tsg_model_set_fluid(m, &f));
  }
  if (o->gravity > 0) {
    double g[3] = {0, 0, -o->gravity};
    CHECK_OK(tsg_model_set_gravity(m, g));
  }
  if (o->ground) {
    tsg_ground_def gr = tsg_default_ground();
    gr.enabled = 1;
    if (o->ground_damping > 0) gr.damping = o->ground_damping;
    CHECK_OK(tsg_model_set_ground(m, &gr));
  }
  CHECK_OK(tsg_model_finalize(m));
  return m;
}

/* Class-2 chain: bars 1-2 and 2-3 share node 2, node 1 fixed (with joint friction),
 * a string 1-3, gravity and a load at node 3. */
static tsg_model *chain(int fluid) {
  tsg_model *m = NULL;
  CHECK_OK(tsg_model_create(&m));
  double x[3][3] = {{0, 0, 0}, {0.6, 0.2, 0.3}, {1.1, -0.2, 0.6}};
  for (int i = 0; i < 3; i++)
    CHECK_OK(tsg_model_add_node(m, x[i], NULL));
  for (int i = 0; i < 2; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = i + 1, b.nodes[1] = i + 2, b.mass = 0.7 + 0.4 * i, b.diameter = 0.05;
    CHECK_OK(tsg_model_add_bar(m, &b));
  }
  tsg_string_def s = tsg_default_string();
  s.nodes[0] = 1, s.nodes[1] = 3, s.stiffness = 500, s.damping = 0.2;
  s.rest_kind = TSG_PRESTRAIN, s.rest_value = 0.2;
  CHECK_OK(tsg_model_add_string(m, &s));
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1, c.friction = 0.03;
  CHECK_OK(tsg_model_add_constraint(m, &c));
  double g[3] = {0, 0, -9.81}, load[3] = {1.0, 0.5, 0.0};
  CHECK_OK(tsg_model_set_gravity(m, g));
  CHECK_OK(tsg_model_add_load(m, 3, load));
  if (fluid) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1, f.velocity[0] = 0.5, f.velocity[2] = 0.2;
    CHECK_OK(tsg_model_set_fluid(m, &f));
  }
  CHECK_OK(tsg_model_finalize(m));
  return m;
}

/* Three bars: 1-2, 3-4, 4-5 (node 4 shared), an explicit pin 2-3 with friction, node 1
 * fixed with friction, damped strings; in a current with buoyancy and gravity. With
 * @p fix_shared the shared node 4 is fixed too, with friction (on both its bars). */
static tsg_model *pinned(int fix_shared) {
  tsg_model *m = NULL;
  CHECK_OK(tsg_model_create(&m));
  double x[5][3] = {{0, 0, 0}, {0.5, 0, 0.4}, {0.5, 0, 0.4}, {0.9, 0.4, 0.5}, {0.2, 0.6, 0.9}};
  for (int i = 0; i < 5; i++)
    CHECK_OK(tsg_model_add_node(m, x[i], NULL));
  int bn[3][2] = {{1, 2}, {3, 4}, {4, 5}};
  for (int i = 0; i < 3; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = bn[i][0], b.nodes[1] = bn[i][1], b.mass = 0.4 + 0.3 * i, b.diameter = 0.03;
    CHECK_OK(tsg_model_add_bar(m, &b));
  }
  int sn[3][2] = {{1, 4}, {1, 5}, {2, 5}};
  for (int i = 0; i < 3; i++) {
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = sn[i][0], s.nodes[1] = sn[i][1], s.stiffness = 800, s.damping = 0.5;
    s.rest_kind = TSG_PRESTRAIN, s.rest_value = 0.05;
    CHECK_OK(tsg_model_add_string(m, &s));
  }
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1, c.friction = 0.02;
  CHECK_OK(tsg_model_add_constraint(m, &c));
  c = tsg_default_constraint();
  c.kind = TSG_PIN, c.nodes[0] = 2, c.nodes[1] = 3, c.friction = 0.05;
  CHECK_OK(tsg_model_add_constraint(m, &c));
  if (fix_shared) {
    c = tsg_default_constraint();
    c.nodes[0] = 4, c.friction = 0.04;
    CHECK_OK(tsg_model_add_constraint(m, &c));
  }
  double g[3] = {0, 0, -9.81};
  CHECK_OK(tsg_model_set_gravity(m, g));
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1, f.velocity[1] = 1.0, f.buoyancy = 1;
  CHECK_OK(tsg_model_set_fluid(m, &f));
  CHECK_OK(tsg_model_finalize(m));
  return m;
}

static double max_abs(const double *a, int k) {
  double s = 0;
  for (int i = 0; i < k; i++)
    s = fmax(s, fabs(a[i]));
  return s;
}
static double max_diff(const double *a, const double *b, int k) {
  double s = 0;
  for (int i = 0; i < k; i++)
    s = fmax(s, fabs(a[i] - b[i]));
  return s;
}

/* Compare both forms at the initial state and nstates − 1 random states; print the worst
 * relative difference. */
static void compare(const char *name, tsg_model *m, int nstates, double amp, double vamp) {
  if (!m) return;
  const int nc = m->ncoord;
  double *n = malloc(sizeof(double) * (size_t)nc), *nd = malloc(sizeof(double) * (size_t)nc);
  double *a_mf = malloc(sizeof(double) * (size_t)nc), *a_lu = malloc(sizeof(double) * (size_t)nc);
  double *a_o = malloc(sizeof(double) * (size_t)nc);
  tsgi_dyn *lu = NULL, *sp = NULL, *pi = NULL;
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_LU, &lu));
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_SPARSE, &sp));
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_PI, &pi));
  double worst = 0, worst_sp = 0, worst_pi = 0, worst_con = 0, worst_len = 0, acc_scale = 0;
  int below = 0, slack = 0, clamped = 0, n_equil = 0;
  for (int s = 0; s < nstates; s++) {
    if (s == 0) { /* the model's own initial state */
      memcpy(n, m->n0, sizeof(double) * (size_t)nc);
      memcpy(nd, m->v0, sizeof(double) * (size_t)nc);
    } else
      CHECK(random_state(m, amp, vamp, n, nd) == 0);
    double t = 0.5 * (urand() + 1.0);
    CHECK_OK(tsgi_matrix_form_accel(m, t, n, nd, a_mf));
    CHECK_OK(tsgi_dyn_eval(lu, t, n, nd, a_lu, NULL));
    /* scale: max |n̈|; in a state of equilibrium (n̈ = 0 up to round-off, max |n̈| below
       1e-9 (largest nodal force)/(lightest bar)) that force scale instead, so as not to
       divide round-off by round-off */
    tsgi_nodal_forces(m, NULL, n, nd, a_o, NULL);
    double mmin = INFINITY;
    for (int i = 0; i < m->nb; i++)
      mmin = fmin(mmin, m->mb[i]);
    double sc = max_abs(a_lu, nc), fsc = max_abs(a_o, nc) / mmin;
    if (sc < 1e-9 * fsc) {
      sc = fsc;
      n_equil++;
    }
    acc_scale = fmax(acc_scale, max_abs(a_lu, nc));
    double rel = max_diff(a_mf, a_lu, nc) / sc;
    worst = fmax(worst, rel);
    CHECK(rel <= 1e-12);
    if (rel > 1e-12) fprintf(stderr, "  %s state %d: relative difference %.3g\n", name, s, rel);
    CHECK_OK(tsgi_dyn_eval(sp, t, n, nd, a_o, NULL));
    worst_sp = fmax(worst_sp, max_diff(a_mf, a_o, nc) / sc);
    CHECK_OK(tsgi_dyn_eval(pi, t, n, nd, a_o, NULL));
    worst_pi = fmax(worst_pi, max_diff(a_mf, a_o, nc) / sc);
    /* the matrix form's own consistency: P n̈ = 0 and bᵀ b̈ + ‖ḃ‖² = 0 */
    for (int r = 0; r < m->np; r++) {
      const tsg_prow *pr = &m->prow[r];
      double v = a_mf[pr->plus] - (pr->minus >= 0 ? a_mf[pr->minus] : 0.0);
      worst_con = fmax(worst_con, fabs(v) / sc);
    }
    for (int i = 0; i < m->nb; i++) {
      double bb = 0, bd2 = 0;
      for (int k = 0; k < 3; k++) {
        double b = n[6 * i + 3 + k] - n[6 * i + k], bd = nd[6 * i + 3 + k] - nd[6 * i + k];
        bb += b * (a_mf[6 * i + 3 + k] - a_mf[6 * i + k]);
        bd2 += bd * bd;
      }
      worst_len = fmax(worst_len, fabs(bb + bd2) / (sc * m->L[i]));
    }
    /* what the states exercise */
    if (m->ground.enabled)
      for (int e = 0; e < 2 * m->nb; e++)
        if (n[3 * e + 2] < m->ground.height) {
          below++;
          double fz = -m->ground.stiffness * (n[3 * e + 2] - m->ground.height) -
                      m->ground.damping * nd[3 * e + 2];
          if (fz < 0) clamped++;
        }
    for (int k = 0; k < m->ns; k++) {
      const double *pa = n + 3 * m->s_node[2 * k], *pb = n + 3 * m->s_node[2 * k + 1];
      double l = sqrt(pow(pa[0] - pb[0], 2) + pow(pa[1] - pb[1], 2) + pow(pa[2] - pb[2], 2));
      if (!(l > m->s_l0[k])) slack++;
    }
  }
  char buf[160];
  snprintf(buf, sizeof buf, "%s: matrix form vs LU, max rel diff", name);
  MEASURE(buf, worst);
  snprintf(buf, sizeof buf, "%s: matrix form vs sparse, max rel diff", name);
  MEASURE(buf, worst_sp);
  snprintf(buf, sizeof buf, "%s: matrix form vs Pi, max rel diff", name);
  MEASURE(buf, worst_pi);
  snprintf(buf, sizeof buf, "%s: matrix form |P ndd| / max|ndd|", name);
  MEASURE(buf, worst_con);
  snprintf(buf, sizeof buf, "%s: matrix form |b.bdd + |bd|^2| / (max|ndd| l)", name);
  MEASURE(buf, worst_len);
  snprintf(buf, sizeof buf, "%s: max |ndd| (m/s^2)", name);
  MEASURE(buf, acc_scale);
  if (m->ground.enabled) {
    snprintf(buf, sizeof buf, "%s: bar-end nodes below ground (of %d)", name, nstates * 2 * m->nb);
    MEASURE(buf, below);
    snprintf(buf, sizeof buf, "%s: of which ground force clamped", name);
    MEASURE(buf, clamped);
  }
  snprintf(buf, sizeof buf, "%s: slack strings (of %d)", name, nstates * m->ns);
  MEASURE(buf, slack);
  if (n_equil) {
    snprintf(buf, sizeof buf, "%s: states in equilibrium, scaled by force/mass", name);
    MEASURE(buf, n_equil);
  }
  CHECK(worst_con <= 1e-12);
  CHECK(worst_len <= 1e-12);
  tsgi_dyn_destroy(&lu);
  tsgi_dyn_destroy(&sp);
  tsgi_dyn_destroy(&pi);
  free(n);
  free(nd);
  free(a_mf);
  free(a_lu);
  free(a_o);
}

/* ---- the cross-checks ---- */
static void prism_fixed_vacuum(void) {
  prism_opts o = {0};
  o.fix_bottom = 1;
  tsg_model *m = prism(&o);
  compare("prism fixed, vacuum", m, 20, 0.05, 1.0);
  tsg_model_destroy(&m);
}

static void prism_fixed_water_flow(void) {
  prism_opts o = {0};
  o.fix_bottom = 1, o.fluid = 1, o.flow[0] = 3.0;
  tsg_model *m = prism(&o);
  compare("prism fixed, water, flow [3,0,0]", m, 20, 0.05, 1.0);
  tsg_model_destroy(&m);
}

static void prism_fixed_water_friction(void) {
  prism_opts o = {0};
  o.fix_bottom = 1, o.fix_friction = 0.02, o.fluid = 1, o.flow[1] = -1.0;
  tsg_model *m = prism(&o);
  compare("prism fixed with joint friction, water, flow [0,-1,0]", m, 20, 0.05, 1.0);
  tsg_model_destroy(&m);
}

static void prism_free_ground(void) {
  prism_opts o = {0};
  o.gravity = 9.81, o.ground = 1, o.gamma_vertical = 15.0;
  tsg_model *m = prism(&o);
  compare("free prism, gravity, ground", m, 30, 0.05, 1.0);
  tsg_model_destroy(&m);
  /* a strongly damped ground and fast nodes: the clamp of the ground force is active */
  o.ground_damping = 100.0;
  m = prism(&o);
  compare("free prism, gravity, ground cg = 100", m, 30, 0.05, 3.0);
  tsg_model_destroy(&m);
}

static void prism_free_ground_water_wave(void) {
  prism_opts o = {0};
  o.gravity = 9.81, o.ground = 1, o.gamma_vertical = 15.0, o.fluid = 1, o.wave = 1;
  o.flow[0] = 0.5;
  tsg_model *m = prism(&o);
  compare("free prism, gravity, ground, water wave + buoyancy", m, 30, 0.05, 1.0);
  tsg_model_destroy(&m);
}

static void chain_class2(void) {
  tsg_model *m = chain(0);
  compare("class-2 chain, vacuum", m, 20, 0.1, 1.0);
  tsg_model_destroy(&m);
  m = chain(1);
  compare("class-2 chain, water, flow [0.5,0,0.2]", m, 20, 0.1, 1.0);
  tsg_model_destroy(&m);
}

static void pinned_friction(void) {
  tsg_model *m = pinned(0);
  compare("pin + shared node + friction, water, flow [0,1,0]", m, 20, 0.1, 1.0);
  tsg_model_destroy(&m);
  m = pinned(1);
  compare("pin + fixed shared node + friction, water, flow [0,1,0]", m, 20, 0.1, 1.0);
  tsg_model_destroy(&m);
}

static void prism_slack(void) {
  prism_opts o = {0};
  o.fix_bottom = 1, o.slack = 1, o.fluid = 1;
  tsg_model *m = prism(&o);
  compare("prism fixed, slack strings, still water", m, 20, 0.05, 1.0);
  tsg_model_destroy(&m);
  prism_opts o2 = {0};
  o2.slack = 1, o2.gravity = 9.81;
  m = prism(&o2);
  compare("free prism, slack strings, vacuum", m, 20, 0.05, 1.0);
  tsg_model_destroy(&m);
}

/* ---- hand-derived accelerations of a single bar (eq. 88, eq. 37-38) ---- */
static tsg_model *one_bar(int fixed_base, int fluid, const double load1[3], const double load2[3],
                          double *mA) {
  tsg_model *m = NULL;
  CHECK_OK(tsg_model_create(&m));
  double a[3] = {0, 0, 0}, b[3] = {1.2, 0, 0};
  CHECK_OK(tsg_model_add_node(m, a, NULL));
  CHECK_OK(tsg_model_add_node(m, b, NULL));
  tsg_bar_def bar = tsg_default_bar();
  bar.nodes[0] = 1, bar.nodes[1] = 2, bar.mass = 2.0, bar.diameter = 0.05;
  CHECK_OK(tsg_model_add_bar(m, &bar));
  if (load1) CHECK_OK(tsg_model_add_load(m, 1, load1));
  if (load2) CHECK_OK(tsg_model_add_load(m, 2, load2));
  if (fixed_base) {
    tsg_constraint_def c = tsg_default_constraint();
    c.nodes[0] = 1;
    CHECK_OK(tsg_model_add_constraint(m, &c));
  }
  if (fluid) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    CHECK_OK(tsg_model_set_fluid(m, &f));
  }
  CHECK_OK(tsg_model_finalize(m));
  *mA = fluid ? 1000.0 * PI * 0.025 * 0.025 * 1.2 : 0.0; /* eq. 36, ca = 1 */
  return m;
}

/* Both forms at the initial state (at rest) against the expected accelerations. */
static void check_one_bar(const char *name, tsg_model *m, const double expect[6]) {
  double n[6], nd[6] = {0}, a_mf[6], a_lu[6];
  memcpy(n, m->n0, sizeof n);
  tsgi_dyn *d = NULL;
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_LU, &d));
  CHECK_OK(tsgi_dyn_eval(d, 0.0, n, nd, a_lu, NULL));
  CHECK_OK(tsgi_matrix_form_accel(m, 0.0, n, nd, a_mf));
  double sc = max_abs(expect, 6), e_mf = max_diff(a_mf, expect, 6) / sc,
         e_lu = max_diff(a_lu, expect, 6) / sc;
  char buf[160];
  snprintf(buf, sizeof buf, "%s: matrix form vs hand, rel", name);
  MEASURE(buf, e_mf);
  snprintf(buf, sizeof buf, "%s: vector form vs hand, rel", name);
  MEASURE(buf, e_lu);
  CHECK(e_mf <= 1e-13);
  CHECK(e_lu <= 1e-13);
  tsgi_dyn_destroy(&d);
}

static void hand_single_bar(void) {
  const double F = 3.0, mb = 2.0;
  double mA = 0;
  for (int fluid = 0; fluid < 2; fluid++) {
    /* free bar along x, force F e_y at node 1: a1 = 4F/m, a2 = −2F/m (eq. 88), with
       m = mb + mA for a normal force in a fluid at rest (added mass H) */
    double f1[3] = {0, F, 0};
    tsg_model *m = one_bar(0, fluid, f1, NULL, &mA);
    double me = mb + mA, ex[6] = {0, 4 * F / me, 0, 0, -2 * F / me, 0};
    check_one_bar(fluid ? "free bar, normal end force, water" : "free bar, normal end force", m,
                  ex);
    tsg_model_destroy(&m);
    /* axial force: no added mass along the bar, a1 = a2 = F/mb */
    double fa[3] = {F, 0, 0};
    m = one_bar(0, fluid, fa, NULL, &mA);
    double ex2[6] = {F / mb, 0, 0, F / mb, 0, 0};
    check_one_bar(fluid ? "free bar, axial end force, water" : "free bar, axial end force", m, ex2);
    tsg_model_destroy(&m);
    /* base fixed, normal force F e_z at the tip: I = (mb + mA) l²/3 about the base, a2 = 3F/m */
    double f2[3] = {0, 0, F};
    m = one_bar(1, fluid, NULL, f2, &mA);
    me = mb + mA;
    double ex3[6] = {0, 0, 0, 0, 0, 3 * F / me};
    check_one_bar(fluid ? "pinned bar, tip normal force, water" : "pinned bar, tip normal force", m,
                  ex3);
    tsg_model_destroy(&m);
  }
}

/* A fix of single axes cannot be written as N P = D (eq. 100-103). */
static void rejects_axis_fix(void) {
  tsg_model *m = NULL;
  CHECK_OK(tsg_model_create(&m));
  double a[3] = {0, 0, 0}, b[3] = {1, 0, 0};
  CHECK_OK(tsg_model_add_node(m, a, NULL));
  CHECK_OK(tsg_model_add_node(m, b, NULL));
  tsg_bar_def bar = tsg_default_bar();
  bar.nodes[0] = 1, bar.nodes[1] = 2;
  CHECK_OK(tsg_model_add_bar(m, &bar));
  tsg_constraint_def c = tsg_default_constraint();
  c.nodes[0] = 1, c.axes = TSG_AXIS_X | TSG_AXIS_Y;
  CHECK_OK(tsg_model_add_constraint(m, &c));
  CHECK_OK(tsg_model_finalize(m));
  double n[6], nd[6] = {0}, ndd[6];
  memcpy(n, m->n0, sizeof n);
  CHECK(tsgi_matrix_form_accel(m, 0.0, n, nd, ndd) == TSG_ERR_ARG);
  CHECK(tsgi_matrix_form_accel(NULL, 0.0, n, nd, ndd) == TSG_ERR_ARG);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(hand_single_bar);
  RUN(prism_fixed_vacuum);
  RUN(prism_fixed_water_flow);
  RUN(prism_fixed_water_friction);
  RUN(prism_free_ground);
  RUN(prism_free_ground_water_wave);
  RUN(chain_class2);
  RUN(pinned_friction);
  RUN(prism_slack);
  RUN(rejects_axis_fix);
  return TSG_TEST_DONE();
}
