/* Invariant tests: conservation laws, energy audits, agreement of the three solver paths
 * and the one-sidedness of strings. Expected values come from mechanics (MODEL.md §2-4),
 * not from the implementation; models are built through the public API only.
 *
 *  5. energy conservation (prism, no dissipation); momentum and angular momentum of a
 *     free prism and of a free friction-jointed chain
 *  6. energy audit with dissipation: E(t) − E(0) − Σ works = 0 (water, landing)
 *  8. LU, Π and sparse solves give the same accelerations
 *  9. slack strings carry exactly nothing; dampers act only while taut
 */
#include <string.h>

#include "tsg_test.h"
#include "tsgflow.h"

#define PI 3.14159265358979323846
#define MAXN 16
#define MAXB 8
#define MAXS 16
#define MAXC 8

/* ---- a model description that can be rebuilt at another state ----------------------- */

typedef struct {
  int nn;
  double x[MAXN][3], v[MAXN][3];
  int nb;
  tsg_bar_def bar[MAXB];
  int ns;
  tsg_string_def str[MAXS];
  int nc;
  tsg_constraint_def con[MAXC];
  double g[3];
  tsg_fluid_def fluid;
  tsg_ground_def ground;
} spec;

static void spec_init(spec *s) {
  memset(s, 0, sizeof *s);
  s->fluid = tsg_default_fluid();
  s->ground = tsg_default_ground();
}

static int spec_node(spec *s, double x, double y, double z) {
  s->x[s->nn][0] = x;
  s->x[s->nn][1] = y;
  s->x[s->nn][2] = z;
  return ++s->nn;
}

static void spec_bar(spec *s, int a, int b, double mass, double dia) {
  tsg_bar_def d = tsg_default_bar();
  d.nodes[0] = a;
  d.nodes[1] = b;
  d.mass = mass;
  d.diameter = dia;
  s->bar[s->nb++] = d;
}

static void spec_string(spec *s, int a, int b, double k, double mu, tsg_rest_kind kind,
                        double value) {
  tsg_string_def d = tsg_default_string();
  d.nodes[0] = a;
  d.nodes[1] = b;
  d.stiffness = k;
  d.damping = mu;
  d.rest_kind = kind;
  d.rest_value = value;
  s->str[s->ns++] = d;
}

static void spec_fix(spec *s, int n, unsigned axes) {
  tsg_constraint_def c = tsg_default_constraint();
  c.kind = TSG_FIX;
  c.nodes[0] = n;
  c.axes = axes;
  s->con[s->nc++] = c;
}

static void spec_pin(spec *s, int a, int b, double friction) {
  tsg_constraint_def c = tsg_default_constraint();
  c.kind = TSG_PIN;
  c.nodes[0] = a;
  c.nodes[1] = b;
  c.friction = friction;
  s->con[s->nc++] = c;
}

static void spec_water(spec *s) {
  s->fluid = tsg_default_fluid();
  s->fluid.enabled = 1;
  s->fluid.density = 1000;
  s->fluid.viscosity = 1.0e-3;
}

static tsg_model *build(const spec *s) {
  tsg_model *m = NULL;
  CHECK_OK(tsg_model_create(&m));
  for (int i = 0; i < s->nn; i++)
    CHECK_OK(tsg_model_add_node(m, s->x[i], NULL));
  for (int i = 0; i < s->nn; i++)
    if (s->v[i][0] != 0 || s->v[i][1] != 0 || s->v[i][2] != 0)
      CHECK_OK(tsg_model_set_initial_velocity(m, i + 1, s->v[i]));
  for (int i = 0; i < s->nb; i++)
    CHECK_OK(tsg_model_add_bar(m, &s->bar[i]));
  for (int i = 0; i < s->ns; i++)
    CHECK_OK(tsg_model_add_string(m, &s->str[i]));
  for (int i = 0; i < s->nc; i++)
    CHECK_OK(tsg_model_add_constraint(m, &s->con[i]));
  CHECK_OK(tsg_model_set_gravity(m, s->g));
  CHECK_OK(tsg_model_set_fluid(m, &s->fluid));
  CHECK_OK(tsg_model_set_ground(m, &s->ground));
  tsg_status st = tsg_model_finalize(m);
  if (st) fprintf(stderr, "finalize: %s\n", tsg_model_error(m));
  CHECK_OK(st);
  if (st) tsg_model_destroy(&m);
  return m;
}

static tsg_sim *start(const tsg_model *m, double t_end, double rtol, double atol,
                      tsg_solver solver) {
  if (!m) return NULL;
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = t_end;
  o.rtol = rtol;
  o.atol = atol;
  o.solver = solver;
  tsg_sim *s = NULL;
  char err[256];
  tsg_status st = tsg_sim_create(m, &o, &s, err, sizeof err);
  if (st) fprintf(stderr, "sim_create: %s\n", err);
  CHECK_OK(st);
  return st ? NULL : s;
}

static int advance(tsg_sim *s, double t) {
  tsg_status st = tsg_sim_advance(s, t);
  if (st) fprintf(stderr, "advance to %g: %s\n", t, tsg_sim_error(s));
  CHECK_OK(st);
  return st == TSG_OK;
}

/* The paper's 3-bar prism (MODEL.md §5): r = 0.25 m, h = 0.5 m, twist 150°, nodes 1-3
 * bottom at 0/120/240°, 4-6 top at +150°, bars i → i+3, strings bottom 1-2 2-3 3-1, top
 * 4-5 5-6 6-4, vertical i → the top node 30° away (1-6, 2-4, 3-5); bars 0.5 kg, d 0.04. */
typedef struct {
  int fix_bottom, water, ground; /* ground: 0 none, 1 clamped (default), 2 Kelvin-Voigt */
  double z0, g, gamma_v, gamma_tb, mu;
} prism_opts;

static void prism(spec *s, const prism_opts *o) {
  spec_init(s);
  const double r = 0.25, h = 0.5, tw = 150 * PI / 180;
  for (int i = 0; i < 3; i++)
    spec_node(s, r * cos(2 * PI * i / 3), r * sin(2 * PI * i / 3), o->z0);
  for (int i = 0; i < 3; i++)
    spec_node(s, r * cos(2 * PI * i / 3 + tw), r * sin(2 * PI * i / 3 + tw), o->z0 + h);
  for (int i = 0; i < 3; i++)
    spec_bar(s, i + 1, i + 4, 0.5, 0.04);
  const int sn[9][2] = {{1, 2}, {2, 3}, {3, 1}, {4, 5}, {5, 6}, {6, 4}, {1, 6}, {2, 4}, {3, 5}};
  for (int k = 0; k < 9; k++)
    spec_string(s, sn[k][0], sn[k][1], 2000, o->mu, TSG_FORCE_DENSITY,
                k < 6 ? o->gamma_tb : o->gamma_v);
  if (o->fix_bottom)
    for (int i = 1; i <= 3; i++)
      spec_fix(s, i, TSG_AXES_ALL);
  s->g[2] = -o->g;
  if (o->water) spec_water(s);
  if (o->ground) {
    s->ground.enabled = 1;
    s->ground.height = 0;
    s->ground.clamp = o->ground == 1;
  }
}

/* Per-bar kinematics from file-node states (bars given by their 1-based node pairs). */
static void momenta(const spec *sp, const double *x, const double *v, double P[3], double L[3]) {
  P[0] = P[1] = P[2] = L[0] = L[1] = L[2] = 0;
  for (int i = 0; i < sp->nb; i++) {
    const double *x1 = x + 3 * (sp->bar[i].nodes[0] - 1), *x2 = x + 3 * (sp->bar[i].nodes[1] - 1);
    const double *v1 = v + 3 * (sp->bar[i].nodes[0] - 1), *v2 = v + 3 * (sp->bar[i].nodes[1] - 1);
    double mb = sp->bar[i].mass, r[3], rd[3], b[3], bd[3];
    for (int k = 0; k < 3; k++) {
      r[k] = 0.5 * (x1[k] + x2[k]);
      rd[k] = 0.5 * (v1[k] + v2[k]);
      b[k] = x2[k] - x1[k];
      bd[k] = v2[k] - v1[k];
      P[k] += mb * rd[k];
    }
    L[0] += mb * (r[1] * rd[2] - r[2] * rd[1]) + mb / 12 * (b[1] * bd[2] - b[2] * bd[1]);
    L[1] += mb * (r[2] * rd[0] - r[0] * rd[2]) + mb / 12 * (b[2] * bd[0] - b[0] * bd[2]);
    L[2] += mb * (r[0] * rd[1] - r[1] * rd[0]) + mb / 12 * (b[0] * bd[1] - b[1] * bd[0]);
  }
}

static double norm3(const double *a) {
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static double dist3(const double *a, const double *b) {
  double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return norm3(d);
}

static double works(const tsg_energy *e) {
  return e->work_damping + e->work_fluid + e->work_ground + e->work_friction;
}

/* ---- 5. conservation ----------------------------------------------------------------- */

/* Prism of Ex. 1 without fluid, damping or ground (bottom fixed, all γ = 5√3): only
 * conservative forces act, so tsg_energy.total is constant. rtol 1e-10; tolerance 1e-6
 * relative to E(0); also reported relative to the largest kinetic energy (the energy of
 * the oscillation itself, much smaller than the prestress energy). */
static void test_energy_conservation(void) {
  spec sp;
  prism_opts o = {1, 0, 0, 0.0, 0.0, 5 * sqrt(3.0), 5 * sqrt(3.0), 0.0};
  prism(&sp, &o);
  tsg_model *m = build(&sp);
  tsg_sim *s = start(m, 5.0, 1e-10, 1e-12, TSG_SOLVER_AUTO);
  double e0 = 0, de = 0, kmax = 0;
  for (int k = 0; s && k <= 500; k++) {
    if (!advance(s, 0.01 * k)) break;
    tsg_energy e;
    tsg_sim_get_energy(s, &e);
    if (k == 0) e0 = e.total;
    de = fmax(de, fabs(e.total - e0));
    kmax = fmax(kmax, e.kinetic);
  }
  MEASURE("prism energy: E(0) (J)", e0);
  MEASURE("prism energy: max kinetic energy (J)", kmax);
  MEASURE("prism energy: max |E - E0| / |E0| over 5 s", de / fabs(e0));
  MEASURE("prism energy: max |E - E0| / max KE over 5 s", de / kmax);
  CHECK(kmax > 0);
  CHECK(de < 1e-6 * fabs(e0));
  CHECK(de < 1e-5 * kmax);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* A free prism (no constraints, no gravity, no fluid, string dampers on: internal forces
 * only) with a rigid initial motion v = v0 + ω × (x − c), deformed because the vertical
 * strings start under-tensioned. String forces act along the strings, in equal and
 * opposite pairs: Σ mb ṙ and Σ (mb r × ṙ + (mb/12) b × ḃ) are conserved. Tolerance 1e-9
 * relative to |P0|, |L0|. */
static void test_free_prism_momentum(void) {
  spec sp;
  prism_opts o = {0, 0, 0, 0.0, 0.0, 5 * sqrt(3.0), 5 * sqrt(3.0), 0.1};
  prism(&sp, &o);
  const double v0[3] = {0.3, -0.2, 0.15}, w[3] = {0.6, 1.1, -0.8}, c[3] = {0.05, -0.02, 0.25};
  for (int i = 0; i < sp.nn; i++) {
    double d[3] = {sp.x[i][0] - c[0], sp.x[i][1] - c[1], sp.x[i][2] - c[2]};
    sp.v[i][0] = v0[0] + w[1] * d[2] - w[2] * d[1];
    sp.v[i][1] = v0[1] + w[2] * d[0] - w[0] * d[2];
    sp.v[i][2] = v0[2] + w[0] * d[1] - w[1] * d[0];
  }
  tsg_model *m = build(&sp);
  tsg_sim *s = start(m, 3.0, 1e-10, 1e-12, TSG_SOLVER_AUTO);
  double P0[3], L0[3], eP = 0, eL = 0, e0 = 0, ebal = 0, x[18], v[18];
  for (int k = 0; s && k <= 300; k++) {
    if (!advance(s, 0.01 * k)) break;
    tsg_sim_get_state(s, x, v);
    double P[3], L[3];
    momenta(&sp, x, v, P, L);
    if (k == 0) memcpy(P0, P, sizeof P), memcpy(L0, L, sizeof L);
    double dP[3] = {P[0] - P0[0], P[1] - P0[1], P[2] - P0[2]};
    double dL[3] = {L[0] - L0[0], L[1] - L0[1], L[2] - L0[2]};
    eP = fmax(eP, norm3(dP) / norm3(P0));
    eL = fmax(eL, norm3(dL) / norm3(L0));
    tsg_energy e;
    tsg_sim_get_energy(s, &e);
    if (k == 0) e0 = e.total;
    ebal = fmax(ebal, fabs(e.total - e0 - works(&e)) / fabs(e0));
  }
  MEASURE("free prism: max |P - P0| / |P0| over 3 s", eP);
  MEASURE("free prism: max |L - L0| / |L0| over 3 s", eL);
  MEASURE("free prism: energy audit residual / E0", ebal);
  CHECK(eP < 1e-9);
  CHECK(eL < 1e-9);
  CHECK(ebal < 1e-6);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* Two free bars in the xy plane joined by an explicit pin with joint friction η: the
 * friction couples ∓η (ω1 − ω2) are equal and opposite and (planar motion) perpendicular
 * to both bars, and the pin forces are equal and opposite at one point, so P and L are
 * conserved while the kinetic energy decays by exactly −work_friction. */
static void test_friction_chain_momentum(void) {
  spec sp;
  spec_init(&sp);
  int n1 = spec_node(&sp, 0, 0, 0), n2 = spec_node(&sp, 1, 0, 0);
  int n3 = spec_node(&sp, 1, 0, 0), n4 = spec_node(&sp, 1, 0.8, 0);
  spec_bar(&sp, n1, n2, 1.0, 0.02);
  spec_bar(&sp, n3, n4, 0.7, 0.02);
  spec_pin(&sp, n2, n3, 0.05);
  const double c[3] = {0.1, -0.2, 0.3};
  for (int i = 0; i < 4; i++)
    memcpy(sp.v[i], c, sizeof c);
  sp.v[0][1] += 0.9; /* bar 1 turns about z */
  sp.v[3][0] += 0.7; /* bar 2 turns the other way */
  tsg_model *m = build(&sp);
  tsg_sim *s = start(m, 3.0, 1e-10, 1e-12, TSG_SOLVER_AUTO);
  double P0[3], L0[3], eP = 0, eL = 0, ke0 = 0, ebal = 0, wf = 0, x[12], v[12];
  for (int k = 0; s && k <= 300; k++) {
    if (!advance(s, 0.01 * k)) break;
    tsg_sim_get_state(s, x, v);
    double P[3], L[3];
    momenta(&sp, x, v, P, L);
    if (k == 0) memcpy(P0, P, sizeof P), memcpy(L0, L, sizeof L);
    double dP[3] = {P[0] - P0[0], P[1] - P0[1], P[2] - P0[2]};
    double dL[3] = {L[0] - L0[0], L[1] - L0[1], L[2] - L0[2]};
    eP = fmax(eP, norm3(dP) / norm3(P0));
    eL = fmax(eL, norm3(dL) / norm3(L0));
    tsg_energy e;
    tsg_sim_get_energy(s, &e);
    if (k == 0) ke0 = e.kinetic;
    ebal = fmax(ebal, fabs(e.kinetic - ke0 - e.work_friction) / ke0);
    wf = e.work_friction;
  }
  MEASURE("friction chain: max |P - P0| / |P0|", eP);
  MEASURE("friction chain: max |L - L0| / |L0|", eL);
  MEASURE("friction chain: work_friction after 3 s / KE0", wf / ke0);
  MEASURE("friction chain: energy audit residual / KE0", ebal);
  CHECK(eP < 1e-9);
  CHECK(eL < 1e-9);
  CHECK(wf < -1e-3 * ke0); /* the joint did dissipate */
  CHECK(ebal < 1e-6);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* ---- 6. energy audit with dissipation ------------------------------------------------- */

/* E(t) − E(0) − (work_damping + work_fluid + work_ground + work_friction) must vanish
 * (the works are done on the structure). Tolerance 1e-6 · E_scale with
 * E_scale = max(|E0|, max KE, max |Σ works|). */
static void audit(const char *name, const prism_opts *o, double t_end, int expect_contact) {
  spec sp;
  prism(&sp, o);
  tsg_model *m = build(&sp);
  tsg_sim *s = start(m, t_end, 1e-10, 1e-12, TSG_SOLVER_AUTO);
  double e0 = 0, res = 0, kmax = 0, wmax = 0;
  int nsteps = (int)(t_end / 0.005 + 0.5);
  tsg_energy e;
  memset(&e, 0, sizeof e);
  for (int k = 0; s && k <= nsteps; k++) {
    if (!advance(s, 0.005 * k)) break;
    tsg_sim_get_energy(s, &e);
    if (k == 0) e0 = e.total;
    res = fmax(res, fabs(e.total - e0 - works(&e)));
    kmax = fmax(kmax, e.kinetic);
    wmax = fmax(wmax, fabs(works(&e)));
  }
  double scale = fmax(fabs(e0), fmax(kmax, wmax));
  char buf[160];
  snprintf(buf, sizeof buf, "%s: E_scale (J)", name);
  MEASURE(buf, scale);
  snprintf(buf, sizeof buf, "%s: total work done on the structure (J)", name);
  MEASURE(buf, works(&e));
  snprintf(buf, sizeof buf, "%s: work fluid / damping / ground (J)", name);
  fprintf(stderr, "measure: %s = %.6g / %.6g / %.6g\n", buf, e.work_fluid, e.work_damping,
          e.work_ground);
  snprintf(buf, sizeof buf, "%s: max |E - E0 - W| / E_scale", name);
  MEASURE(buf, res / scale);
  if (s && expect_contact) {
    tsg_stats st;
    tsg_sim_get_stats(s, &st);
    snprintf(buf, sizeof buf, "%s: first ground contact (s)", name);
    MEASURE(buf, st.first_ground_contact);
    CHECK(st.first_ground_contact > 0);
  }
  if (!(res < 1e-6 * scale))
    fprintf(stderr, "DISCREPANCY: %s: energy audit residual %.3g J > 1e-6 E_scale = %.3g J\n", name,
            res, 1e-6 * scale);
  CHECK(res < 1e-6 * scale);
  CHECK(works(&e) < 0); /* dissipation only */
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void test_energy_audit(void) {
  const double g5 = 5 * sqrt(3.0);
  /* Ex. 1 in water: bottom fixed, string dampers µ = 0.1, no gravity */
  prism_opts ex1 = {1, 1, 0, 0.0, 0.0, g5, g5, 0.1};
  audit("audit prism ex1 in water", &ex1, 3.0, 0);
  /* Ex. 3: free prism dropped with its bottom 1 m above the ground, with and without
     water, on a Kelvin-Voigt ground and on the default clamped one */
  prism_opts ex3 = {0, 1, 2, 1.0, 9.81, 15.0, g5, 0.1};
  audit("audit prism landing in water (Kelvin-Voigt)", &ex3, 2.0, 1);
  ex3.water = 0;
  audit("audit prism landing in air (Kelvin-Voigt)", &ex3, 1.5, 1);
  /* the clamped ground (a node may sit below it at zero force): the audit closes as
     tightly as on the Kelvin-Voigt ground (measured 7.5e-10 and 7.8e-10 E_scale) */
  ex3.ground = 1;
  audit("audit prism landing in air (clamped)", &ex3, 1.5, 1);
  ex3.water = 1;
  audit("audit prism landing in water (clamped)", &ex3, 2.0, 1);
}

/* ---- 8. solver paths ------------------------------------------------------------------ */

static double max_abs(const double *a, int n) {
  double s = 0;
  for (int i = 0; i < n; i++)
    s = fmax(s, fabs(a[i]));
  return s;
}

static double max_diff(const double *a, const double *b, int n) {
  double s = 0;
  for (int i = 0; i < n; i++)
    s = fmax(s, fabs(a[i] - b[i]));
  return s;
}

/* Accelerations of the three solvers at the model's initial state; returns the relative
 * differences LU-Π and LU-sparse. */
static void compare_solvers(const spec *sp, double *d_pi, double *d_sp) {
  tsg_model *m = build(sp);
  const tsg_solver solv[3] = {TSG_SOLVER_LU, TSG_SOLVER_PI, TSG_SOLVER_SPARSE};
  double acc[3][3 * MAXN];
  for (int k = 0; k < 3; k++) {
    tsg_sim *s = start(m, 1.0, 1e-10, 1e-12, solv[k]);
    memset(acc[k], 0, sizeof acc[k]);
    if (s) CHECK_OK(tsg_sim_get_accelerations(s, acc[k]));
    tsg_sim_destroy(&s);
  }
  int n = 3 * sp->nn;
  double scale = max_abs(acc[0], n);
  CHECK(scale > 0);
  *d_pi = max_diff(acc[0], acc[1], n) / scale;
  *d_sp = max_diff(acc[0], acc[2], n) / scale;
  tsg_model_destroy(&m);
}

/* The same model restarted at the state an LU run reaches at t: node positions and
 * velocities from tsg_sim_get_state, string rest lengths given explicitly. */
static void spec_at_time(const spec *sp, double t, spec *out, double *traj_pi, double *traj_sp) {
  tsg_model *m = build(sp);
  const tsg_solver solv[3] = {TSG_SOLVER_LU, TSG_SOLVER_PI, TSG_SOLVER_SPARSE};
  double x[3][3 * MAXN], v[3][3 * MAXN];
  for (int k = 0; k < 3; k++) {
    tsg_sim *s = start(m, t, 1e-10, 1e-12, solv[k]);
    if (s && advance(s, t)) tsg_sim_get_state(s, x[k], v[k]);
    tsg_sim_destroy(&s);
  }
  int n = 3 * sp->nn;
  *traj_pi = max_diff(x[0], x[1], n);
  *traj_sp = max_diff(x[0], x[2], n);
  *out = *sp;
  for (int i = 0; i < sp->nn; i++)
    for (int k = 0; k < 3; k++) {
      out->x[i][k] = x[0][3 * i + k];
      out->v[i][k] = v[0][3 * i + k];
    }
  double l0[MAXS];
  if (m) tsg_model_get_rest_lengths(m, l0);
  for (int i = 0; i < sp->ns; i++) {
    out->str[i].rest_kind = TSG_REST_LENGTH;
    out->str[i].rest_value = l0[i];
  }
  tsg_model_destroy(&m);
}

static void solver_case(const char *name, const spec *sp) {
  double dpi, dsp, tpi, tsp;
  char buf[160];
  compare_solvers(sp, &dpi, &dsp);
  snprintf(buf, sizeof buf, "%s, t = 0: max |a_LU - a_Pi| / max |a|", name);
  MEASURE(buf, dpi);
  snprintf(buf, sizeof buf, "%s, t = 0: max |a_LU - a_sparse| / max |a|", name);
  MEASURE(buf, dsp);
  CHECK(dpi < 1e-9);
  CHECK(dsp < 1e-10);
  spec later;
  spec_at_time(sp, 0.5, &later, &tpi, &tsp);
  compare_solvers(&later, &dpi, &dsp);
  snprintf(buf, sizeof buf, "%s, t = 0.5 s: max |a_LU - a_Pi| / max |a|", name);
  MEASURE(buf, dpi);
  snprintf(buf, sizeof buf, "%s, t = 0.5 s: max |a_LU - a_sparse| / max |a|", name);
  MEASURE(buf, dsp);
  snprintf(buf, sizeof buf, "%s: 0.5 s trajectories, max |x_LU - x_Pi| (m)", name);
  MEASURE(buf, tpi);
  snprintf(buf, sizeof buf, "%s: 0.5 s trajectories, max |x_LU - x_sparse| (m)", name);
  MEASURE(buf, tsp);
  CHECK(dpi < 1e-9);
  CHECK(dsp < 1e-10);
  CHECK(tpi < 1e-7);
  CHECK(tsp < 1e-7);
}

static void test_solver_paths(void) {
  const double g5 = 5 * sqrt(3.0);
  spec sp;
  /* the paper's Ex. 1 prism in water, bottom nodes fixed */
  prism_opts ex1 = {1, 1, 0, 0.0, 0.0, g5, g5, 0.1};
  prism(&sp, &ex1);
  solver_case("solvers prism ex1", &sp);
  /* class-2: a double pendulum in water sharing node 2, with gravity */
  spec_init(&sp);
  int n1 = spec_node(&sp, 0, 0, 0), n2 = spec_node(&sp, 0.6, 0.1, -0.7);
  int n3 = spec_node(&sp, 1.2, -0.2, -0.9);
  spec_bar(&sp, n1, n2, 1.0, 0.03);
  spec_bar(&sp, n2, n3, 0.6, 0.03);
  spec_fix(&sp, n1, TSG_AXES_ALL);
  sp.g[2] = -9.81;
  spec_water(&sp);
  solver_case("solvers class-2 chain", &sp);
  /* class-2 prism: two top nodes shared by pairs of bars (node 4 on bars 1 and 2),
     single-axis fixes (eq. 100-103) on the bottom, in water */
  spec_init(&sp);
  const double r = 0.25;
  for (int i = 0; i < 3; i++)
    spec_node(&sp, r * cos(2 * PI * i / 3), r * sin(2 * PI * i / 3), 0);
  for (int i = 0; i < 3; i++)
    spec_node(&sp, r * cos(2 * PI * i / 3 + 2.6), r * sin(2 * PI * i / 3 + 2.6), 0.5);
  spec_bar(&sp, 1, 4, 0.5, 0.04);
  spec_bar(&sp, 2, 5, 0.5, 0.04);
  spec_bar(&sp, 3, 6, 0.5, 0.04);
  spec_bar(&sp, 4, 2, 0.4, 0.03); /* node 4 shared by bars 1 and 4, node 2 by bars 2, 4 */
  const int sn[7][2] = {{1, 2}, {2, 3}, {3, 1}, {4, 5}, {5, 6}, {6, 4}, {3, 5}};
  for (int k = 0; k < 7; k++)
    spec_string(&sp, sn[k][0], sn[k][1], 2000, 0.1, TSG_PRESTRAIN, 0.01);
  spec_fix(&sp, 1, TSG_AXES_ALL);
  spec_fix(&sp, 2, TSG_AXIS_Z);
  spec_fix(&sp, 3, TSG_AXIS_Y | TSG_AXIS_Z);
  sp.g[2] = -9.81;
  spec_water(&sp);
  solver_case("solvers class-2 prism", &sp);
}

/* ---- 9. slack strings ----------------------------------------------------------------- */

/* A string whose rest length exceeds its length is slack: zero tension (exactly 0.0, its
 * damper included), and the model behaves bit for bit as if it were absent. The prism of
 * Ex. 1 in water with node 4 given a velocity perpendicular to bar 1 (node 1 fixed), plus
 * a damped string 4-2 with l0 = 1.3 l inserted among the others. */
static void test_slack_string(void) {
  const double g5 = 5 * sqrt(3.0);
  prism_opts ex1 = {1, 1, 0, 0.0, 0.0, g5, g5, 0.1};
  spec base;
  prism(&base, &ex1);
  double b[3], u[3] = {0, 0, 1}, p[3];
  for (int k = 0; k < 3; k++)
    b[k] = base.x[3][k] - base.x[0][k];
  p[0] = b[1] * u[2] - b[2] * u[1];
  p[1] = b[2] * u[0] - b[0] * u[2];
  p[2] = b[0] * u[1] - b[1] * u[0];
  double pn = norm3(p);
  for (int k = 0; k < 3; k++)
    base.v[3][k] = 0.05 * p[k] / pn;
  spec slack = base;
  /* insert after the three bottom strings */
  for (int i = slack.ns; i > 3; i--)
    slack.str[i] = slack.str[i - 1];
  slack.ns++;
  double l42 = dist3(base.x[3], base.x[1]);
  tsg_string_def sd = tsg_default_string();
  sd.nodes[0] = 4;
  sd.nodes[1] = 2;
  sd.stiffness = 2000;
  sd.damping = 5.0;
  sd.rest_kind = TSG_REST_LENGTH;
  sd.rest_value = 1.3 * l42;
  slack.str[3] = sd;
  tsg_model *ma = build(&slack), *mb = build(&base);
  tsg_sim *sa = start(ma, 0.5, 1e-10, 1e-12, TSG_SOLVER_AUTO);
  tsg_sim *sb = start(mb, 0.5, 1e-10, 1e-12, TSG_SOLVER_AUTO);
  int all_zero = 1, acc_same = 1, state_same = 1, ten_same = 1, nsamples = 0;
  double rate_max = 0;
  for (int k = 0; sa && sb && k <= 50; k++) {
    double t = 0.01 * k;
    if (!advance(sa, t) || !advance(sb, t)) break;
    double xa[18], va[18], xb[18], vb[18], aa[18], ab[18], ta[10], tb[9];
    tsg_sim_get_state(sa, xa, va);
    tsg_sim_get_state(sb, xb, vb);
    CHECK_OK(tsg_sim_get_accelerations(sa, aa));
    CHECK_OK(tsg_sim_get_accelerations(sb, ab));
    CHECK_OK(tsg_sim_get_tensions(sa, ta));
    CHECK_OK(tsg_sim_get_tensions(sb, tb));
    if (ta[3] != 0.0) all_zero = 0;
    if (memcmp(aa, ab, sizeof aa)) acc_same = 0;
    if (memcmp(xa, xb, sizeof xa) || memcmp(va, vb, sizeof va)) state_same = 0;
    for (int i = 0; i < 9; i++)
      if (ta[i < 3 ? i : i + 1] != tb[i]) ten_same = 0;
    /* the slack string's ends do move apart or together: its damper would act if taut */
    double s[3], sdot[3];
    for (int c = 0; c < 3; c++) {
      s[c] = xa[3 + c] - xa[9 + c];
      sdot[c] = va[3 + c] - va[9 + c];
    }
    rate_max = fmax(rate_max, fabs(s[0] * sdot[0] + s[1] * sdot[1] + s[2] * sdot[2]) / norm3(s));
    CHECK(norm3(s) < sd.rest_value);
    nsamples++;
  }
  MEASURE("slack: samples compared", nsamples);
  MEASURE("slack: max |dl/dt| of the slack string (m/s)", rate_max);
  MEASURE("slack: tension exactly 0 at all samples (1 = yes)", all_zero);
  MEASURE("slack: accelerations bit-identical to the model without it (1 = yes)", acc_same);
  MEASURE("slack: trajectories bit-identical (1 = yes)", state_same);
  CHECK(nsamples == 51);
  CHECK(rate_max > 1e-3);
  CHECK(all_zero);
  CHECK(acc_same);
  CHECK(state_same);
  CHECK(ten_same);
  tsg_sim_destroy(&sa);
  tsg_sim_destroy(&sb);
  tsg_model_destroy(&ma);
  tsg_model_destroy(&mb);
}

/* A bar (mass mb, along x) flies away along −y from two anchors (fixed ends of auxiliary
 * bars) at (0,0,0) and (1,0,0), each joined to one end of the bar by a string (k, µ,
 * rest length l0) that starts slack at length s0 < l0. MODEL.md §3: no force while slack;
 * while taut the force along the string is k (l − l0) + µ l̇ (eq. 44-48). So
 *   slack:  the bar coasts at −v0 until t1 = (l0 − s0)/v0;
 *   taut:   x = l − l0 obeys x'' + (2µ/mb) x' + (2k/mb) x = 0 from x = 0, x' = v0:
 *           x = (v0/ωd) e^{−µ τ/mb} sin(ωd τ), until t2 = t1 + π/ωd, where the string
 *           goes slack again at l̇ = −v0 e^{−µ π/(mb ωd)};
 *   slack:  coasting back, work_damping = ½ mb (v_out² − v0²), constant.
 * (The damper may make k x + µ ẋ negative just before t2; the model applies it as is; the
 * reported tension is clamped at 0 as tsg_sim_get_tensions documents.) */
static void test_damper_only_while_taut(void) {
  const double mb = 1.0, k = 100, mu = 1.0, l0 = 0.6, s0 = 0.5, v0 = 1.0;
  spec sp;
  spec_init(&sp);
  int n1 = spec_node(&sp, 0, -s0, 0), n2 = spec_node(&sp, 1, -s0, 0);
  spec_bar(&sp, n1, n2, mb, 0.02);
  sp.v[0][1] = sp.v[1][1] = -v0;
  for (int i = 0; i < 2; i++) {
    int a = spec_node(&sp, i, 0, 0), b = spec_node(&sp, i, 0, 0.5);
    spec_bar(&sp, a, b, 0.3, 0.02);
    spec_fix(&sp, a, TSG_AXES_ALL);
    spec_string(&sp, a, i == 0 ? n1 : n2, k, mu, TSG_REST_LENGTH, l0);
  }
  const double wd = sqrt(2 * k / mb - (mu / mb) * (mu / mb));
  const double t1 = (l0 - s0) / v0, t2 = t1 + PI / wd, vout = v0 * exp(-mu / mb * PI / wd);
  const double wdamp = 0.5 * mb * (vout * vout - v0 * v0);
  tsg_model *m = build(&sp);
  tsg_sim *s = start(m, 0.8, 1e-10, 1e-12, TSG_SOLVER_AUTO);
  double epos = 0, eten = 0, ew_slack = 0, ev_slack = 0, wd_end = 0;
  int slack1_zero = 1, n_neg = 0;
  for (int j = 0; s && j <= 800; j++) {
    double t = 0.001 * j, x[18], v[18], ten[2];
    if (!advance(s, t)) break;
    tsg_sim_get_state(s, x, v);
    CHECK_OK(tsg_sim_get_tensions(s, ten));
    tsg_energy e;
    tsg_sim_get_energy(s, &e);
    double l = -x[1], ldot = -v[1], l_exp, ld_exp;
    if (t <= t1) {
      l_exp = s0 + v0 * t;
      ld_exp = v0;
    } else if (t <= t2) {
      double tau = t - t1, ex = exp(-mu / mb * tau);
      l_exp = l0 + v0 / wd * ex * sin(wd * tau);
      ld_exp = v0 * ex * (cos(wd * tau) - mu / (mb * wd) * sin(wd * tau));
    } else {
      l_exp = l0 - vout * (t - t2);
      ld_exp = -vout;
    }
    epos = fmax(epos, fmax(fabs(l - l_exp), fabs(-x[4] - l_exp)));
    /* reported tension: 0 while slack, max(0, k (l − l0) + µ l̇) while taut */
    for (int i = 0; i < 2; i++) {
      double li = -x[3 * i + 1], lid = -v[3 * i + 1];
      double te = li > l0 ? fmax(0.0, k * (li - l0) + mu * lid) : 0.0;
      eten = fmax(eten, fabs(ten[i] - te));
      if (li < l0 && ten[i] != 0.0) slack1_zero = 0;
      if (li > l0 && k * (li - l0) + mu * lid < 0) n_neg++;
    }
    /* first slack phase: no damper work at all, and the coasting speed unchanged (to the
       rounding of the integrator's interpolation) */
    if (t < t1 - 1e-3 && (e.work_damping != 0.0 || fabs(v[1] + v0) > 1e-14 * v0)) slack1_zero = 0;
    if (t > t2 + 1e-3) {
      ew_slack = fmax(ew_slack, fabs(e.work_damping - wdamp) / fabs(wdamp));
      ev_slack = fmax(ev_slack, fabs(ldot - ld_exp) / vout);
    }
    wd_end = e.work_damping;
  }
  MEASURE("damper: max |l - l_exact| over the bounce (m)", epos);
  MEASURE("damper: max |T - max(0, k(l-l0) + mu dl/dt)| (N)", eten);
  MEASURE("damper: rel. error of the exit speed", ev_slack);
  MEASURE("damper: rel. error of work_damping after the bounce", ew_slack);
  MEASURE("damper: work_damping (J)", wd_end);
  MEASURE("damper: samples where the taut damped string pushes", n_neg);
  CHECK(slack1_zero);
  CHECK(epos < 1e-6);
  CHECK(eten < 1e-6);
  CHECK(ev_slack < 1e-6);
  CHECK(ew_slack < 1e-6);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_energy_conservation);
  RUN(test_free_prism_momentum);
  RUN(test_friction_chain_momentum);
  RUN(test_energy_audit);
  RUN(test_solver_paths);
  RUN(test_slack_string);
  RUN(test_damper_only_while_taut);
  return TSG_TEST_DONE();
}
