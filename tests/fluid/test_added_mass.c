/* The added-mass laws (fluid.added_mass_model, docs/physics.md) in an ideal fluid
 * (cp = ct = 0, no damping, no gravity): crossflow and kirchhoff conserve bars + fluid
 * kinetic energy on random tumbling, sliding motions of a free bar and a free prism,
 * kirchhoff also the impulse and the angular impulse; a bar translating at an angle to its
 * axis keeps its orientation under crossflow and starts turning broadside under kirchhoff
 * with the Munk moment's angular acceleration; paper and morison break the books.
 * The fluid's kinetic energy and impulses are computed here from the states alone
 * (T_f = ½ mA ‖vn‖² + ½ (mA l²/12) ‖ω‖²), not by the fluid code under test. */
#include "forces/prism_model.h"
#include "tsg_test.h"
#include "tsgflow.h"

#include <string.h>

static const double PI = 3.14159265358979323846;
static const double RHO = 1000.0;

static unsigned long long rng_state = 88172645463325252ULL;
static double urand(void) { /* xorshift64, in [-1, 1] */
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return 2.0 * (double)(rng_state >> 11) / 9007199254740992.0 - 1.0;
}

static void cross(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static tsg_fluid_def ideal_fluid(tsg_added_mass_model law) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.c_pressure = 0;
  f.c_tangential = 0;
  f.viscosity = 0;
  f.added_mass_model = law;
  return f;
}

/* Random velocities of bar (x1 → x2): ṙ random, ω ⊥ b random, node velocities ṙ ∓ ω×b/2. */
static void random_bar_velocity(tsg_model *m, int n1, int n2, const double *x1, const double *x2,
                                double vscale, double wscale) {
  double b[3], rd[3], w[3], bd[3], v1[3], v2[3];
  for (int k = 0; k < 3; k++) {
    b[k] = x2[k] - x1[k];
    rd[k] = vscale * urand();
    w[k] = wscale * urand();
  }
  cross(w, b, bd);
  for (int k = 0; k < 3; k++) {
    v1[k] = rd[k] - 0.5 * bd[k];
    v2[k] = rd[k] + 0.5 * bd[k];
  }
  tsg_model_set_initial_velocity(m, n1, v1);
  tsg_model_set_initial_velocity(m, n2, v2);
}

typedef struct {
  int nb, nn;
  int bars[64];
  double mb[32], mA[32];
  double xyz[192], vel[192];
} probe;

static void probe_init(probe *p, const tsg_model *m, double ca) {
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  p->nb = info.bars;
  p->nn = info.nodes;
  tsg_model_get_topology(m, p->bars, NULL);
  double len[32];
  tsg_model_get_bar_properties(m, len, p->mb, NULL);
  for (int i = 0; i < p->nb; i++) {
    tsg_bar_def bd;
    tsg_model_get_bar(m, i, &bd);
    p->mA[i] = ca * RHO * PI * 0.25 * bd.diameter * bd.diameter * len[i];
  }
}

/* Per bar: b, ṙ, ḃ, r from the node states. */
static void bar_kin(const probe *p, int i, double *b, double *r, double *rd, double *bd) {
  const double *x1 = p->xyz + 3 * (p->bars[2 * i] - 1), *x2 = p->xyz + 3 * (p->bars[2 * i + 1] - 1);
  const double *v1 = p->vel + 3 * (p->bars[2 * i] - 1), *v2 = p->vel + 3 * (p->bars[2 * i + 1] - 1);
  for (int k = 0; k < 3; k++) {
    b[k] = x2[k] - x1[k];
    r[k] = 0.5 * (x1[k] + x2[k]);
    rd[k] = 0.5 * (v1[k] + v2[k]);
    bd[k] = v2[k] - v1[k];
  }
}

/* Fluid kinetic energy, impulse and angular impulse (bars + fluid) of the current state. */
static void books(probe *p, tsg_sim *s, double *Tf, double P[3], double H[3]) {
  tsg_sim_get_state(s, p->xyz, p->vel);
  *Tf = 0;
  for (int k = 0; k < 3; k++)
    P[k] = H[k] = 0;
  for (int i = 0; i < p->nb; i++) {
    double b[3], r[3], rd[3], bd[3], w[3], vn[3], pi[3], rxp[3];
    bar_kin(p, i, b, r, rd, bd);
    double l2 = dot(b, b), a = dot(b, rd) / l2;
    cross(b, bd, w);
    for (int k = 0; k < 3; k++) {
      w[k] /= l2;
      vn[k] = rd[k] - a * b[k];
    }
    *Tf += 0.5 * p->mA[i] * dot(vn, vn) + 0.5 * p->mA[i] * l2 / 12.0 * dot(w, w);
    for (int k = 0; k < 3; k++)
      pi[k] = p->mb[i] * rd[k] + p->mA[i] * vn[k];
    cross(r, pi, rxp);
    for (int k = 0; k < 3; k++) {
      P[k] += pi[k];
      H[k] += rxp[k] + (p->mb[i] + p->mA[i]) * l2 / 12.0 * w[k];
    }
  }
}

typedef struct {
  double e0, de_max, dP_max, dH_max, P0n, H0n;
} audit;

/* Run to t_end, sampling the books every 0.05 s. */
static void run_audit(tsg_model *m, double ca, double t_end, audit *out) {
  tsg_sim_options o = tsg_default_sim_options();
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.t_end = t_end;
  tsg_sim *s = NULL;
  CHECK_OK(tsg_sim_create(m, &o, &s, NULL, 0));
  if (!s) return;
  probe *p = calloc(1, sizeof *p);
  probe_init(p, m, ca);
  tsg_energy e;
  double Tf, P0[3], H0[3], P[3], H[3];
  tsg_sim_get_energy(s, &e);
  books(p, s, &Tf, P0, H0);
  memset(out, 0, sizeof *out);
  out->e0 = e.total + Tf;
  out->P0n = sqrt(dot(P0, P0));
  out->H0n = sqrt(dot(H0, H0));
  for (int j = 1; j <= (int)(t_end / 0.05 + 0.5); j++) {
    if (tsg_sim_advance(s, 0.05 * j)) {
      CHECK(0 && "advance failed");
      break;
    }
    tsg_sim_get_energy(s, &e);
    books(p, s, &Tf, P, H);
    double dP[3], dH[3];
    for (int k = 0; k < 3; k++) {
      dP[k] = P[k] - P0[k];
      dH[k] = H[k] - H0[k];
    }
    out->de_max = fmax(out->de_max, fabs(e.total + Tf - out->e0));
    out->dP_max = fmax(out->dP_max, sqrt(dot(dP, dP)));
    out->dH_max = fmax(out->dH_max, sqrt(dot(dH, dH)));
  }
  free(p);
  tsg_sim_destroy(&s);
}

/* One free bar, tumbling and sliding. */
static tsg_model *free_bar(tsg_added_mass_model law, unsigned long long seed) {
  rng_state = seed;
  tsg_model *m = NULL;
  tsg_model_create(&m);
  double x1[3] = {0, 0, 0}, x2[3] = {0.6, 0.3, -0.2};
  tsg_model_add_node(m, x1, NULL);
  tsg_model_add_node(m, x2, NULL);
  tsg_bar_def b = tsg_default_bar();
  b.nodes[0] = 1, b.nodes[1] = 2, b.mass = 0.5, b.diameter = 0.04;
  tsg_model_add_bar(m, &b);
  random_bar_velocity(m, 1, 2, x1, x2, 0.8, 3.0);
  tsg_fluid_def f = ideal_fluid(law);
  tsg_model_set_fluid(m, &f);
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

/* The paper's prism, free, undamped, strings at the generator's self-stress, random motion. */
static tsg_model *free_prism(tsg_added_mass_model law, unsigned long long seed) {
  rng_state = seed;
  tsg_model *m = test_prism(0.0, 0.0);
  if (!m) return NULL;
  double xyz[18];
  tsg_model_get_nodes(m, xyz);
  for (int i = 0; i < 3; i++)
    random_bar_velocity(m, i + 1, i + 4, xyz + 3 * i, xyz + 3 * (i + 3), 0.5, 2.0);
  tsg_fluid_def f = ideal_fluid(law);
  tsg_model_set_fluid(m, &f);
  if (tsg_model_finalize(m)) tsg_model_destroy(&m);
  return m;
}

static const char *const law_name[] = {"crossflow", "kirchhoff", "morison", "paper"};

static void check_law(tsg_model *(*make)(tsg_added_mass_model, unsigned long long),
                      const char *what, double t_end) {
  for (int law = 0; law < 4; law++)
    for (unsigned long long seed = 1; seed <= 2; seed++) {
      tsg_model *m = make((tsg_added_mass_model)law, 0x9E3779B97F4A7C15ULL * seed);
      CHECK(m != NULL);
      if (!m) continue;
      audit a = {0, 0, 0, 0, 1, 1};
      run_audit(m, 1.0, t_end, &a);
      char name[96];
      snprintf(name, sizeof name, "%s %s seed %llu: max |ΔE|/E", what, law_name[law], seed);
      MEASURE(name, a.de_max / a.e0);
      if (law <= TSG_ADDED_MASS_KIRCHHOFF) {
        CHECK(a.de_max <= 1e-6 * a.e0);
      } else {
        CHECK(a.de_max >= 1e-3 * a.e0); /* the books are broken, well above the tolerance */
      }
      if (law == TSG_ADDED_MASS_KIRCHHOFF) {
        snprintf(name, sizeof name, "%s kirchhoff seed %llu: max |ΔP|/|P0|", what, seed);
        MEASURE(name, a.dP_max / a.P0n);
        snprintf(name, sizeof name, "%s kirchhoff seed %llu: max |ΔH|/|H0|", what, seed);
        MEASURE(name, a.dH_max / a.H0n);
        CHECK(a.dP_max <= 1e-6 * a.P0n);
        CHECK(a.dH_max <= 1e-6 * a.H0n);
      }
      tsg_model_destroy(&m);
    }
}

static void test_energy_free_bar(void) {
  check_law(free_bar, "free bar", 3.0);
}

static void test_energy_free_prism(void) {
  check_law(free_prism, "free prism", 2.0);
}

/* A bar along x translating at velocity U at angle α to its axis, ω = 0. */
static void test_translating_bar(void) {
  const double L = 0.8, d = 0.05, mb = 0.7, U = 1.3, alpha = 0.6;
  const double mA = RHO * PI * 0.25 * d * d * L;
  for (int law = 0; law < 2; law++) {
    tsg_model *m = NULL;
    tsg_model_create(&m);
    double x1[3] = {-0.5 * L, 0, 0}, x2[3] = {0.5 * L, 0, 0},
           v[3] = {U * cos(alpha), U * sin(alpha), 0};
    tsg_model_add_node(m, x1, NULL);
    tsg_model_add_node(m, x2, NULL);
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = 1, b.nodes[1] = 2, b.mass = mb, b.diameter = d;
    tsg_model_add_bar(m, &b);
    tsg_model_set_initial_velocity(m, 1, v);
    tsg_model_set_initial_velocity(m, 2, v);
    tsg_fluid_def f = ideal_fluid((tsg_added_mass_model)law);
    tsg_model_set_fluid(m, &f);
    CHECK_OK(tsg_model_finalize(m));
    tsg_sim *s = NULL;
    CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
    double acc[6], xyz[6];
    CHECK_OK(tsg_sim_get_accelerations(s, acc));
    /* angular acceleration about z: (b × b̈)_z / l² */
    double wdot = (L * (acc[4] - acc[1])) / (L * L);
    double expect = law == TSG_ADDED_MASS_KIRCHHOFF
                        ? -mA * U * U * sin(alpha) * cos(alpha) / ((mb + mA) * L * L / 12.0)
                        : 0.0;
    MEASURE(law ? "kirchhoff: angular acceleration (rad/s²)" : "crossflow: angular acceleration",
            wdot);
    CHECK_NEAR(wdot, expect, 1e-9 * (1 + fabs(expect)));
    CHECK_OK(tsg_sim_advance(s, 0.5));
    tsg_sim_get_state(s, xyz, NULL);
    double angle = atan2(xyz[4] - xyz[1], xyz[3] - xyz[0]);
    if (law == TSG_ADDED_MASS_CROSSFLOW)
      CHECK_NEAR(angle, 0.0, 1e-9); /* keeps its orientation */
    else
      CHECK(angle < -1e-3); /* turned broadside: away from the velocity's direction (+α) */
    tsg_sim_destroy(&s);
    tsg_model_destroy(&m);
  }
}

int main(void) {
  RUN(test_translating_bar);
  RUN(test_energy_free_bar);
  RUN(test_energy_free_prism);
  return TSG_TEST_DONE();
}
