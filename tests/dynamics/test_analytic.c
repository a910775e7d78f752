/* Analytic physics tests: every expected value below is derived from mechanics and from
 * the model of MODEL.md §2-3 (paper eq. 24-50), not from the implementation. Models are
 * built through the public API only. Each test states its tolerance and prints the
 * measured error with MEASURE() so that the figures can be quoted.
 *
 *  1. compound pendulum (bar pinned at one end): T = 2π√(2l/(3g)) · (2/π) K(sin(θ0/2))
 *  2. broadside coasting in still fluid: v = v0 / (1 + c v0 t / (mb + mA))
 *  3. broadside terminal velocity: v = vT tanh(c vT t / (mb + mA)), vT = √((mb − ρV) g / c)
 *  4. bar on strings in an ideal fluid: T = 2π√((mb + mA)/k_eff)
 *  7. double compound pendulum (class-2 chain) against a reduced-coordinate Lagrangian
 * 10. landing on the ground: first contact √(2h/g), Kelvin-Voigt contact solution, clamp
 * 11. joint friction at a fixed node: ω = ω0 exp(−η t / (mb l²/3))
 */
#include <string.h>

#include "tsg_test.h"
#include "tsgflow.h"

#define PI 3.14159265358979323846

/* ---- small builders ---------------------------------------------------------------- */

static int node(tsg_model *m, double x, double y, double z) {
  double p[3] = {x, y, z};
  int id = 0;
  CHECK_OK(tsg_model_add_node(m, p, &id));
  return id;
}

static void bar(tsg_model *m, int a, int b, double mass, double dia) {
  tsg_bar_def d = tsg_default_bar();
  d.nodes[0] = a;
  d.nodes[1] = b;
  d.mass = mass;
  d.diameter = dia;
  CHECK_OK(tsg_model_add_bar(m, &d));
}

static void string_rest(tsg_model *m, int a, int b, double k, double mu, double l0) {
  tsg_string_def s = tsg_default_string();
  s.nodes[0] = a;
  s.nodes[1] = b;
  s.stiffness = k;
  s.damping = mu;
  s.rest_kind = TSG_REST_LENGTH;
  s.rest_value = l0;
  CHECK_OK(tsg_model_add_string(m, &s));
}

static void fix(tsg_model *m, int n, double friction) {
  tsg_constraint_def c = tsg_default_constraint();
  c.kind = TSG_FIX;
  c.nodes[0] = n;
  c.axes = TSG_AXES_ALL;
  c.friction = friction;
  CHECK_OK(tsg_model_add_constraint(m, &c));
}

static void velocity(tsg_model *m, int n, double vx, double vy, double vz) {
  double v[3] = {vx, vy, vz};
  CHECK_OK(tsg_model_set_initial_velocity(m, n, v));
}

static void gravity(tsg_model *m, double g) {
  double gv[3] = {0, 0, -g};
  CHECK_OK(tsg_model_set_gravity(m, gv));
}

static tsg_sim *start(tsg_model *m, double t_end, double rtol, double atol) {
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = t_end;
  o.rtol = rtol;
  o.atol = atol;
  tsg_sim *s = NULL;
  char err[256];
  tsg_status st = tsg_model_finalize(m);
  if (st) fprintf(stderr, "finalize: %s\n", tsg_model_error(m));
  CHECK_OK(st);
  if (st) return NULL;
  st = tsg_sim_create(m, &o, &s, err, sizeof err);
  if (st) fprintf(stderr, "sim_create: %s\n", err);
  CHECK_OK(st);
  return st ? NULL : s;
}

/* Root in [t0, t1] of the cubic Hermite interpolant of (x, ẋ) samples (bisection). */
static double hermite_root(double t0, double x0, double v0, double t1, double x1, double v1) {
  double h = t1 - t0, lo = 0, hi = 1;
  for (int it = 0; it < 80; it++) {
    double s = 0.5 * (lo + hi), s2 = s * s, s3 = s2 * s;
    double x = (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * x1 +
               (s3 - s2) * h * v1;
    if ((x > 0) == (x0 > 0))
      lo = s;
    else
      hi = s;
  }
  return t0 + 0.5 * (lo + hi) * h;
}

/* Period of coordinate `comp` of node `nd` (1-based) about the level x_eq, from all sign
 * changes of x − x_eq sampled every dt up to t_end (half a period between crossings);
 * models of up to 16 nodes. */
static double measure_period(tsg_sim *s, int nd, int comp, double x_eq, double dt, double t_end,
                             int *ncross) {
  double xyz[3 * 16], vel[3 * 16];
  double tp = 0, xp = 0, vp = 0, tfirst = 0, tlast = 0;
  int n = 0;
  long steps = (long)(t_end / dt + 0.5);
  for (long k = 0; k <= steps; k++) {
    double t = (double)k * dt;
    if (tsg_sim_advance(s, t)) {
      CHECK(0 && "advance failed");
      fprintf(stderr, "  %s\n", tsg_sim_error(s));
      break;
    }
    tsg_sim_get_state(s, xyz, vel);
    double x = xyz[3 * (nd - 1) + comp] - x_eq, v = vel[3 * (nd - 1) + comp];
    if (k > 0 && ((xp < 0 && x >= 0) || (xp > 0 && x <= 0))) {
      double tc = hermite_root(tp, xp, vp, t, x, v);
      if (n == 0) tfirst = tc;
      tlast = tc;
      n++;
    }
    tp = t;
    xp = x;
    vp = v;
  }
  *ncross = n;
  return n > 1 ? 2.0 * (tlast - tfirst) / (double)(n - 1) : 0.0;
}

/* Complete elliptic integral of the first kind K(k) by the arithmetic-geometric mean. */
static double ellipk(double k) {
  double a = 1, b = sqrt(1 - k * k);
  for (int i = 0; i < 40; i++) {
    double an = 0.5 * (a + b);
    b = sqrt(a * b);
    a = an;
  }
  return PI / (2 * a);
}

/* ---- 1. compound pendulum ------------------------------------------------------------ */

/* A uniform rod of length l pinned at one end: J = m l²/3 about the pivot, restoring
 * torque m g (l/2) sin θ, so θ̈ = −(3g/2l) sin θ: small-amplitude period T0 = 2π√(2l/3g)
 * and at amplitude θ0 exactly T = T0 (2/π) K(sin(θ0/2)). */
static double pendulum_period(double th0, double l, double g, double *bar_err) {
  tsg_model *m = NULL;
  tsg_model_create(&m);
  int a = node(m, 0, 0, 0), b = node(m, l * sin(th0), 0, -l * cos(th0));
  bar(m, a, b, 1.3, 0.02);
  fix(m, a, 0);
  gravity(m, g);
  tsg_sim *s = start(m, 12, 1e-11, 1e-13);
  double T = 0;
  if (s) {
    int n = 0;
    T = measure_period(s, b, 0, 0.0, 0.005, 12, &n);
    CHECK(n >= 8);
    tsg_stats st;
    tsg_sim_get_stats(s, &st);
    *bar_err = st.max_bar_length_error;
  }
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
  return T;
}

static void test_pendulum_period(void) {
  const double l = 0.8, g = 9.81, T0 = 2 * PI * sqrt(2 * l / (3 * g));
  double bar_err = 0;
  /* tiny amplitude against the small-amplitude formula: tolerance 0.1 % (the finite-
     amplitude correction at θ0 = 0.01 is θ0²/16 = 6e-6) */
  double T_small = pendulum_period(0.01, l, g, &bar_err);
  MEASURE("pendulum: rel. error of T (theta0 0.01) vs 2 pi sqrt(2l/3g)", fabs(T_small / T0 - 1));
  CHECK_REL(T_small, T0, 1e-3);
  /* regression guard: the same run against the exact (elliptic) period */
  double T_small_exact = T0 * (2 / PI) * ellipk(sin(0.01 / 2));
  MEASURE("pendulum: rel. error of T (theta0 0.01) vs elliptic period",
          fabs(T_small / T_small_exact - 1));
  CHECK_REL(T_small, T_small_exact, 1e-7);
  /* finite amplitude θ0 = 0.6 against the exact elliptic period: tolerance 1e-6 */
  double th0 = 0.6, T_exact = T0 * (2 / PI) * ellipk(sin(th0 / 2));
  double T_big = pendulum_period(th0, l, g, &bar_err);
  MEASURE("pendulum: rel. error of T (theta0 0.6) vs elliptic period", fabs(T_big / T_exact - 1));
  MEASURE("pendulum: max bar length error (m)", bar_err);
  CHECK_REL(T_big, T_exact, 1e-6);
  CHECK(bar_err < 1e-8);
}

/* ---- 2. broadside coasting in still fluid -------------------------------------------- */

/* A bar along x moving along z through still fluid, no gravity: vt = 0 and ω = 0, so the
 * only fluid forces are the pressure drag −cp (ρ/2) l d |v| v and the added mass −mA an.
 * (mb + mA) v̇ = −c v² with c = ½ ρ cp d l gives v = v0/(1 + c v0 t/m_eff) and
 * z = (m_eff/c) ln(1 + c v0 t/m_eff). */
static void test_broadside_coasting(void) {
  const double l = 1.2, d = 0.05, mb = 2.0, rho = 1000, v0 = 1.5;
  tsg_model *m = NULL;
  tsg_model_create(&m);
  int a = node(m, 0, 0, 0), b = node(m, l, 0, 0);
  bar(m, a, b, mb, d);
  velocity(m, a, 0, 0, v0);
  velocity(m, b, 0, 0, v0);
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.density = rho;
  f.viscosity = 0; /* no tangential friction (vt = 0 anyway) */
  f.c_pressure = 1;
  f.c_added_mass = 1;
  CHECK_OK(tsg_model_set_fluid(m, &f));
  const double c = 0.5 * rho * 1.0 * d * l, mA = 1.0 * rho * PI * (d / 2) * (d / 2) * l;
  const double meff = mb + mA;
  tsg_sim *s = start(m, 3, 1e-10, 1e-12);
  double ev = 0, ez = 0, exy = 0;
  for (int k = 1; s && k <= 60; k++) {
    double t = 0.05 * k, xyz[6], vel[6];
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, xyz, vel);
    double v = v0 / (1 + c * v0 * t / meff), z = (meff / c) * log(1 + c * v0 * t / meff);
    for (int e = 0; e < 2; e++) {
      ev = fmax(ev, fabs(vel[3 * e + 2] / v - 1));
      ez = fmax(ez, fabs(xyz[3 * e + 2] - z) / z);
      exy = fmax(exy, fabs(vel[3 * e]) + fabs(vel[3 * e + 1]));
    }
  }
  MEASURE("coasting: max rel. error of v(t)", ev);
  MEASURE("coasting: max rel. error of z(t)", ez);
  MEASURE("coasting: max |vx|+|vy| (m/s)", exy);
  CHECK(ev < 1e-3); /* stated tolerance 0.1 % */
  CHECK(ez < 1e-3);
  CHECK(ev < 1e-7); /* regression guards, ~1000x the measured error */
  CHECK(ez < 1e-7);
  CHECK(exy < 1e-12);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* ---- 3. broadside terminal velocity -------------------------------------------------- */

/* A horizontal bar falling from rest: m_eff v̇ = W − c v² with W = (mb − ρV) g (buoyancy
 * on) or mb g (off), so v = vT tanh(t/τ), vT = √(W/c), τ = m_eff/(c vT). */
static void terminal(int buoyancy) {
  const double l = 1.0, d = 0.05, mb = 4.0, rho = 1000, g = 9.81;
  tsg_model *m = NULL;
  tsg_model_create(&m);
  int a = node(m, 0, 0, 0), b = node(m, l, 0, 0);
  bar(m, a, b, mb, d);
  gravity(m, g);
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.density = rho;
  f.viscosity = 1e-3; /* irrelevant: vt = 0 */
  f.buoyancy = buoyancy;
  CHECK_OK(tsg_model_set_fluid(m, &f));
  const double c = 0.5 * rho * d * l, V = PI * (d / 2) * (d / 2) * l, mA = rho * V;
  const double W = (buoyancy ? mb - rho * V : mb) * g, vT = sqrt(W / c);
  const double tau = (mb + mA) / (c * vT);
  const double t_end = 12 * tau;
  tsg_sim *s = start(m, t_end, 1e-10, 1e-12);
  double etraj = 0, xyz[6], vel[6];
  for (int k = 1; s && k <= 120; k++) {
    double t = t_end * k / 120.0;
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, xyz, vel);
    double v = -vT * tanh(t / tau);
    etraj = fmax(etraj, fabs(vel[2] - v) / vT);
  }
  double v_end = -vel[2];
  char name[128];
  snprintf(name, sizeof name, "terminal (buoyancy %d): rel. error of v at 12 tau vs vT", buoyancy);
  MEASURE(name, fabs(v_end / vT - 1));
  snprintf(name, sizeof name, "terminal (buoyancy %d): max error of v(t) vs tanh law / vT",
           buoyancy);
  MEASURE(name, etraj);
  CHECK_REL(v_end, vT, 1e-3); /* stated tolerance 0.1 % */
  CHECK(etraj < 1e-3);
  CHECK_REL(v_end, vT, 1e-7); /* regression guards */
  CHECK(etraj < 1e-7);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void test_terminal_velocity(void) {
  terminal(0);
  terminal(1);
}

/* ---- 4. bar on strings, ideal fluid -------------------------------------------------- */

/* A bar along x (ends at x = 0 and x = l) held by four strings along ±y from its ends to
 * anchors at (0 or l, ±a, 0). Each anchor is the fixed end of an auxiliary vertical bar
 * whose other end is free and carries nothing (so it stays at rest). The strings are
 * pretensioned (rest length l0 < a) and the bar moves along y only, so each string stays
 * along y: exactly linear, k_eff = 4k (the geometric stiffness T/a acts on x and z only).
 * Ideal fluid (µ = 0, cp = 0, ca = 1): only the added mass −mA an acts, so
 * T = 2π√((mb + mA)/(4k)); without fluid T = 2π√(mb/(4k)). */
static void spring_bar(int fluid, double *T, double *T_expected) {
  const double l = 1.0, d = 0.06, mb = 1.5, k = 800, a = 0.5, l0 = 0.4, v0 = 0.3, rho = 1000;
  tsg_model *m = NULL;
  tsg_model_create(&m);
  int n1 = node(m, 0, 0, 0), n2 = node(m, l, 0, 0);
  bar(m, n1, n2, mb, d);
  velocity(m, n1, 0, v0, 0);
  velocity(m, n2, 0, v0, 0);
  const double ax[4] = {0, 0, l, l}, ay[4] = {a, -a, a, -a};
  for (int i = 0; i < 4; i++) {
    int p = node(m, ax[i], ay[i], 0), q = node(m, ax[i], ay[i], 0.3);
    bar(m, p, q, 0.2, 0.01);
    fix(m, p, 0);
    string_rest(m, p, i < 2 ? n1 : n2, k, 0, l0);
  }
  double mA = 0;
  if (fluid) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    f.density = rho;
    f.viscosity = 0;
    f.c_pressure = 0;
    f.c_added_mass = 1;
    CHECK_OK(tsg_model_set_fluid(m, &f));
    mA = rho * PI * (d / 2) * (d / 2) * l;
  }
  *T_expected = 2 * PI * sqrt((mb + mA) / (4 * k));
  tsg_sim *s = start(m, 2.0, 1e-11, 1e-13);
  int n = 0;
  *T = s ? measure_period(s, n1, 1, 0.0, 0.001, 2.0, &n) : 0;
  CHECK(n >= 10);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void test_spring_bar_ideal_fluid(void) {
  double T, Te;
  spring_bar(1, &T, &Te);
  MEASURE("spring bar in ideal fluid: period (s)", T);
  MEASURE("spring bar in ideal fluid: rel. error vs 2 pi sqrt((mb+mA)/k_eff)", fabs(T / Te - 1));
  CHECK_REL(T, Te, 1e-3); /* stated tolerance 0.1 % */
  CHECK_REL(T, Te, 1e-9); /* regression guard */
  spring_bar(0, &T, &Te);
  MEASURE("spring bar without fluid: period (s)", T);
  MEASURE("spring bar without fluid: rel. error vs 2 pi sqrt(mb/k_eff)", fabs(T / Te - 1));
  CHECK_REL(T, Te, 1e-3);
  CHECK_REL(T, Te, 1e-9);
}

/* ---- 7. double compound pendulum ----------------------------------------------------- */

/* Two uniform rods (m1, l1), (m2, l2) in the xz plane, angles θ1, θ2 from the downward
 * vertical, rod 1 pivoted at the origin, rod 2 hinged at rod 1's tip. Lagrangian:
 *   T = ½ (m1 l1²/3 + m2 l1²) θ̇1² + ½ (m2 l2²/3) θ̇2² + ½ m2 l1 l2 cos(θ1−θ2) θ̇1 θ̇2
 *   V = −(m1/2 + m2) g l1 cos θ1 − m2 g (l2/2) cos θ2
 * which gives M(θ) θ̈ = rhs with
 *   M = [m1 l1²/3 + m2 l1², m2 l1 l2/2 c; m2 l1 l2/2 c, m2 l2²/3],  c = cos(θ1−θ2)
 *   rhs1 = −m2 (l1 l2/2) sin(θ1−θ2) θ̇2² − (m1/2 + m2) g l1 sin θ1
 *   rhs2 = +m2 (l1 l2/2) sin(θ1−θ2) θ̇1² − m2 g (l2/2) sin θ2 */
typedef struct {
  double m1, l1, m2, l2, g;
} dp_par;

static void dp_rhs(const dp_par *p, const double y[4], double dy[4]) {
  double th1 = y[0], th2 = y[1], w1 = y[2], w2 = y[3], s = sin(th1 - th2), c = cos(th1 - th2);
  double M11 = p->m1 * p->l1 * p->l1 / 3 + p->m2 * p->l1 * p->l1;
  double M12 = p->m2 * p->l1 * p->l2 / 2 * c, M22 = p->m2 * p->l2 * p->l2 / 3;
  double r1 =
      -p->m2 * p->l1 * p->l2 / 2 * s * w2 * w2 - (p->m1 / 2 + p->m2) * p->g * p->l1 * sin(th1);
  double r2 = p->m2 * p->l1 * p->l2 / 2 * s * w1 * w1 - p->m2 * p->g * p->l2 / 2 * sin(th2);
  double det = M11 * M22 - M12 * M12;
  dy[0] = w1;
  dy[1] = w2;
  dy[2] = (M22 * r1 - M12 * r2) / det;
  dy[3] = (M11 * r2 - M12 * r1) / det;
}

static void dp_rk4(const dp_par *p, double y[4], double h) {
  double k1[4], k2[4], k3[4], k4[4], t[4];
  dp_rhs(p, y, k1);
  for (int i = 0; i < 4; i++)
    t[i] = y[i] + 0.5 * h * k1[i];
  dp_rhs(p, t, k2);
  for (int i = 0; i < 4; i++)
    t[i] = y[i] + 0.5 * h * k2[i];
  dp_rhs(p, t, k3);
  for (int i = 0; i < 4; i++)
    t[i] = y[i] + h * k3[i];
  dp_rhs(p, t, k4);
  for (int i = 0; i < 4; i++)
    y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

static void test_double_pendulum(void) {
  const dp_par p = {1.0, 1.0, 0.6, 0.7, 9.81};
  double y[4] = {0.5, -0.4, 0.8, -1.2}; /* θ1, θ2, θ̇1, θ̇2 */
  double yh[4];
  memcpy(yh, y, sizeof y);
  tsg_model *m = NULL;
  tsg_model_create(&m);
  double x2 = p.l1 * sin(y[0]), z2 = -p.l1 * cos(y[0]);
  double x3 = x2 + p.l2 * sin(y[1]), z3 = z2 - p.l2 * cos(y[1]);
  int n1 = node(m, 0, 0, 0), n2 = node(m, x2, 0, z2), n3 = node(m, x3, 0, z3);
  bar(m, n1, n2, p.m1, 0.02);
  bar(m, n2, n3, p.m2, 0.02); /* shares node 2: a class-2 joint */
  fix(m, n1, 0);
  gravity(m, p.g);
  double vx2 = p.l1 * y[2] * cos(y[0]), vz2 = p.l1 * y[2] * sin(y[0]);
  velocity(m, n2, vx2, 0, vz2);
  velocity(m, n3, vx2 + p.l2 * y[3] * cos(y[1]), 0, vz2 + p.l2 * y[3] * sin(y[1]));
  tsg_sim *s = start(m, 2.0, 1e-11, 1e-13);
  double emax = 0, eref = 0;
  const int nsub = 100;
  const double dt = 0.01, h = dt / nsub;
  for (int k = 1; s && k <= 200; k++) {
    for (int j = 0; j < nsub; j++)
      dp_rk4(&p, y, h);
    for (int j = 0; j < 2 * nsub; j++)
      dp_rk4(&p, yh, h / 2);
    CHECK_OK(tsg_sim_advance(s, k * dt));
    double xyz[9];
    tsg_sim_get_state(s, xyz, NULL);
    double px2 = p.l1 * sin(y[0]), pz2 = -p.l1 * cos(y[0]);
    double px3 = px2 + p.l2 * sin(y[1]), pz3 = pz2 - p.l2 * cos(y[1]);
    double e = fmax(fmax(fabs(xyz[3] - px2), fabs(xyz[5] - pz2)),
                    fmax(fabs(xyz[6] - px3), fabs(xyz[8] - pz3)));
    e = fmax(e, fmax(fabs(xyz[4]), fabs(xyz[7])));
    emax = fmax(emax, e);
    eref = fmax(eref, fmax(fabs(y[0] - yh[0]), fabs(y[1] - yh[1])));
  }
  MEASURE("double pendulum: max node position error over 2 s (m)", emax);
  MEASURE("double pendulum: RK4 reference self-error, h vs h/2 (rad)", eref);
  CHECK(emax < 1e-6);
  CHECK(eref < 1e-10);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* ---- 10. ground contact -------------------------------------------------------------- */

/* A horizontal bar released at height h: free fall until t_c = √(2h/g). While both ends
 * are below the ground (Kelvin-Voigt, no clamp) each end obeys
 *   (mb/2) z̈ = −(mb/2) g − kg z − cg ż,
 * i.e. z̈ + 2ζωn ż + ωn² z = −g with ωn² = 2kg/mb, ζωn = cg/mb, starting from z = 0,
 * ż = −g t_c. With the clamp the normal force never pulls, so z̈ ≥ −g at all times. */
static tsg_model *drop_model(double h, double mb, double kg, double cg, int clamp) {
  tsg_model *m = NULL;
  tsg_model_create(&m);
  int a = node(m, 0, 0, h), b = node(m, 0.9, 0, h);
  bar(m, a, b, mb, 0.02);
  gravity(m, 9.81);
  tsg_ground_def gr = tsg_default_ground();
  gr.enabled = 1;
  gr.height = 0;
  gr.stiffness = kg;
  gr.damping = cg;
  gr.clamp = clamp;
  CHECK_OK(tsg_model_set_ground(m, &gr));
  return m;
}

static void test_ground(void) {
  const double h = 0.5, g = 9.81, mb = 1.0, kg = 3000, cg = 30;
  const double tc = sqrt(2 * h / g);
  /* Kelvin-Voigt: contact time and the contact phase */
  tsg_model *m = drop_model(h, mb, kg, cg, 0);
  tsg_sim *s = start(m, 1.2, 1e-10, 1e-12);
  const double wn = sqrt(2 * kg / mb), zw = cg / mb, wd = sqrt(wn * wn - zw * zw);
  const double zeq = -g / (wn * wn), A = -zeq, B = (-g * tc + zw * A) / wd;
  double econtact = 0, amin_kv = 0, ebal_kv = 0, e0_kv = 0;
  int ncontact = 0, in_first = 1;
  for (int k = 0; s && k <= 1200; k++) {
    double t = 0.001 * k, xyz[6], acc[6];
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, xyz, NULL);
    CHECK_OK(tsg_sim_get_accelerations(s, acc));
    amin_kv = fmin(amin_kv, fmin(acc[2], acc[5]));
    tsg_energy e;
    tsg_sim_get_energy(s, &e);
    if (k == 0) e0_kv = e.total;
    ebal_kv =
        fmax(ebal_kv, fabs(e.total - e0_kv -
                           (e.work_damping + e.work_fluid + e.work_ground + e.work_friction)));
    if (in_first && t > tc + 1e-3) {
      double tt = t - tc, z = zeq + exp(-zw * tt) * (A * cos(wd * tt) + B * sin(wd * tt));
      if (z < -1e-4 && xyz[2] < -1e-4) { /* well inside the first contact */
        econtact = fmax(econtact, fmax(fabs(xyz[2] - z), fabs(xyz[5] - z)));
        ncontact++;
      } else if (ncontact > 0)
        in_first = 0;
    }
  }
  tsg_stats st;
  if (s) {
    tsg_sim_get_stats(s, &st);
    MEASURE("ground: first contact error vs sqrt(2h/g) (s)", fabs(st.first_ground_contact - tc));
    CHECK_NEAR(st.first_ground_contact, tc, 1e-6);
  }
  MEASURE("ground (Kelvin-Voigt): max contact-phase z error (m)", econtact);
  MEASURE("ground (Kelvin-Voigt): min node z acceleration + g (m/s^2)", amin_kv + g);
  MEASURE("ground (Kelvin-Voigt): energy balance residual / (mb g h)", ebal_kv / (mb * g * h));
  CHECK(ebal_kv < 1e-6 * mb * g * h);
  CHECK(ncontact > 20);
  CHECK(econtact < 1e-6);
  CHECK(amin_kv < -g - 1.0); /* the unclamped damper does pull near the exit */
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);

  /* clamped: same contact time, never pulls, and the energy audit closes */
  m = drop_model(h, mb, kg, cg, 1);
  s = start(m, 1.2, 1e-10, 1e-12);
  double amin = 0, ebal = 0, e0 = 0;
  for (int k = 0; s && k <= 1200; k++) {
    double t = 0.001 * k, acc[6];
    CHECK_OK(tsg_sim_advance(s, t));
    CHECK_OK(tsg_sim_get_accelerations(s, acc));
    amin = fmin(amin, fmin(acc[2], acc[5]));
    tsg_energy e;
    tsg_sim_get_energy(s, &e);
    if (k == 0) e0 = e.total;
    ebal = fmax(ebal, fabs(e.total - e0 -
                           (e.work_damping + e.work_fluid + e.work_ground + e.work_friction)));
  }
  if (s) {
    tsg_sim_get_stats(s, &st);
    MEASURE("ground (clamped): first contact error (s)", fabs(st.first_ground_contact - tc));
    CHECK_NEAR(st.first_ground_contact, tc, 1e-6);
  }
  MEASURE("ground (clamped): min node z acceleration + g (m/s^2, must be >= 0)", amin + g);
  MEASURE("ground (clamped): energy balance residual / (mb g h)", ebal / (mb * g * h));
  CHECK(amin >= -g - 1e-12);
  /* With the clamp the node moves below the ground at zero force near the exit, where the
     audit integrand (fz − spring) ż = kg z ż has a kink. The audit used to miss it by
     ~0.5 % of mgh; it now closes like Kelvin-Voigt's (measured 1.8e-9 mgh at rtol 1e-10),
     and this check holds it to 1e-6 mgh. */
  if (!(ebal < 1e-6 * mb * g * h))
    fprintf(stderr,
            "DISCREPANCY: clamped ground energy audit: |E - E0 - W| = %.3g J, expected "
            "< %.3g J (1e-6 m g h); Kelvin-Voigt closes to 1e-10 J\n",
            ebal, 1e-6 * mb * g * h);
  CHECK(ebal < 1e-6 * mb * g * h);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* ---- 11. joint friction -------------------------------------------------------------- */

/* A bar of mass mb, length l, its base fixed with joint friction η, spinning in the xy
 * plane without gravity. The friction couple −η ω (eq. 49-50) is the only moment about
 * the fixed end (the reaction there has no moment about it), so J ω̇ = −η ω with
 * J = mb l²/3: ω(t) = ω0 exp(−η t/J), and the kinetic energy ½ J ω² is lost to
 * work_friction. */
static void test_joint_friction(void) {
  const double mb = 1.2, l = 0.9, eta = 0.08, w0 = 2.5, J = mb * l * l / 3;
  tsg_model *m = NULL;
  tsg_model_create(&m);
  int a = node(m, 0, 0, 0), b = node(m, l, 0, 0);
  bar(m, a, b, mb, 0.02);
  fix(m, a, eta);
  velocity(m, b, 0, w0 * l, 0);
  tsg_sim *s = start(m, 4.0, 1e-10, 1e-12);
  double ew = 0, ebal = 0;
  for (int k = 1; s && k <= 40; k++) {
    double t = 0.1 * k, xyz[6], vel[6];
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, xyz, vel);
    double bx = xyz[3] - xyz[0], by = xyz[4] - xyz[1];
    double vx = vel[3] - vel[0], vy = vel[4] - vel[1];
    double w = (bx * vy - by * vx) / (bx * bx + by * by);
    double we = w0 * exp(-eta * t / J);
    ew = fmax(ew, fabs(w / we - 1));
    tsg_energy e;
    tsg_sim_get_energy(s, &e);
    ebal = fmax(ebal, fabs(e.kinetic - e.work_friction - 0.5 * J * w0 * w0));
  }
  MEASURE("joint friction: max rel. error of omega(t) vs exp law", ew);
  MEASURE("joint friction: energy balance residual / KE0", ebal / (0.5 * J * w0 * w0));
  CHECK(ew < 5e-3); /* stated tolerance 0.5 % */
  CHECK(ew < 1e-7); /* regression guard */
  CHECK(ebal < 1e-6 * 0.5 * J * w0 * w0);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_pendulum_period);
  RUN(test_broadside_coasting);
  RUN(test_terminal_velocity);
  RUN(test_spring_bar_ideal_fluid);
  RUN(test_double_pendulum);
  RUN(test_ground);
  RUN(test_joint_friction);
  return TSG_TEST_DONE();
}
