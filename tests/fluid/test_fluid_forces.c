/* The fluid forces of one bar (paper eq. 27-36, MODEL.md §2) against hand-computed
 * values, and their effect on the accelerations of a free bar. */
#include "fluid/fluid.h"
#include "tsg_test.h"
#include "tsgflow.h"

static const double PI = 3.14159265358979323846;

/* A bar along x of length L, diameter d: its inputs for tsgi_fluid_bar. */
typedef struct {
  double b[3], bd[3], r[3], rd[3], omega[3];
  tsgi_fluid_bar_in in;
} bar_state;

static void bar_along_x(bar_state *s, double L, double d, double mA, const double v[3],
                        const double w[3]) {
  for (int k = 0; k < 3; k++) {
    s->b[k] = k == 0 ? L : 0;
    s->r[k] = 0;
    s->rd[k] = v[k];
    s->omega[k] = w[k];
  }
  /* ḃ = ω × b */
  s->bd[0] = w[1] * s->b[2] - w[2] * s->b[1];
  s->bd[1] = w[2] * s->b[0] - w[0] * s->b[2];
  s->bd[2] = w[0] * s->b[1] - w[1] * s->b[0];
  s->in =
      (tsgi_fluid_bar_in){s->b, s->bd, s->r, s->rd, s->omega, 1.0 / (L * L), L, d, mA, NULL, NULL};
}

static void test_drag_and_taylor(void) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  const double L = 0.8, d = 0.05, vx = 0.7, vy = -1.3, g[3] = {0, 0, -9.81};
  const double mA = f.c_added_mass * f.density * PI * 0.25 * d * d * L;
  bar_state s;
  double v[3] = {vx, vy, 0}, w[3] = {0, 0, 0}, fR[3], tau[3];
  bar_along_x(&s, L, d, mA, v, w);
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fR, tau);
  /* eq. 28: −cp ρ/2 l d |vn| vn along y; eq. 27: −2.7 ct l √(ρ µ d |vn|) vt along x */
  double fy = -0.5 * f.density * L * d * fabs(vy) * vy;
  double fx = -2.7 * L * sqrt(f.density * f.viscosity * d * fabs(vy)) * vx;
  MEASURE("Taylor friction (N)", fR[0]);
  CHECK_REL(fR[0], fx, 1e-14);
  CHECK_REL(fR[1], fy, 1e-14);
  CHECK_NEAR(fR[2], 0.0, 1e-15);
  CHECK_NEAR(tau[0] + tau[1] + tau[2], 0.0, 1e-15);
  /* the same relative velocity from a moving fluid around a bar at rest */
  tsg_fluid_def f2 = f;
  f2.velocity[0] = -vx;
  f2.velocity[1] = -vy;
  double zero[3] = {0, 0, 0}, fR2[3], tau2[3];
  bar_along_x(&s, L, d, mA, zero, w);
  tsgi_fluid_bar(&f2, g, 0.0, &s.in, fR2, tau2);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(fR2[k], fR[k], 1e-13);
  /* no normal velocity: the paper's Taylor friction vanishes with ‖vn‖ */
  double axial[3] = {1.5, 0, 0};
  bar_along_x(&s, L, d, mA, axial, w);
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fR, tau);
  CHECK(fR[0] == 0.0 && fR[1] == 0.0 && fR[2] == 0.0);
}

static void test_coupling_and_torque(void) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.added_mass_model = TSG_ADDED_MASS_PAPER; /* the paper's coupling coefficient */
  f.viscosity = 0;                           /* no Taylor friction */
  const double L = 1.2, d = 0.04, g[3] = {0, 0, 0};
  const double mA = f.density * PI * 0.25 * d * d * L;
  bar_state s;
  double v[3] = {0.9, 0, 0}, w[3] = {0, 0, 2.5}, fR[3], tau[3];
  bar_along_x(&s, L, d, mA, v, w);
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fR, tau);
  /* vn = 0: no drag; +2 mA (ω × vt) = 2 mA (2.5 ẑ × 0.9 x̂) = 2 mA 2.25 ŷ */
  CHECK_REL(fR[1], 2.0 * mA * 2.5 * 0.9, 1e-14);
  CHECK_NEAR(fR[0], 0.0, 1e-15);
  /* the sign and coefficient switch */
  f.c_coupling = -1.0;
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fR, tau);
  CHECK_REL(fR[1], -1.0 * mA * 2.5 * 0.9, 1e-14);
  /* eq. 29: τR = −(1/12) cp ρ d l³ ‖vn‖ ω with a normal velocity */
  f.c_coupling = 2.0;
  double v2[3] = {0, 0.6, 0.8}; /* ‖vn‖ = 1 */
  bar_along_x(&s, L, d, mA, v2, w);
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fR, tau);
  CHECK_REL(tau[2], -f.density * d * L * L * L * 1.0 * 2.5 / 12.0, 1e-14);
  CHECK_NEAR(tau[0], 0.0, 1e-15);
}

static void test_buoyancy_and_fields(void) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  f.buoyancy = 1;
  const double L = 0.5, d = 0.1, g[3] = {0, 0, -9.81};
  bar_state s;
  double zero[3] = {0, 0, 0}, fR[3], tau[3];
  bar_along_x(&s, L, d, 0.0, zero, zero);
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fR, tau);
  CHECK_REL(fR[2], f.density * 9.81 * PI * 0.25 * d * d * L, 1e-14);
  /* shear profile: linear from z0 to z0 + h, clipped */
  f.flow = TSG_FLOW_SHEAR;
  f.velocity[0] = 2.0;
  f.shear_z0 = -1.0;
  f.shear_height = 4.0;
  double u[3], x[3] = {0, 0, 1.0};
  tsgi_fluid_velocity(&f, g, x, 0.0, u, NULL);
  CHECK_REL(u[0], 1.0, 1e-15);
  x[2] = 10;
  tsgi_fluid_velocity(&f, g, x, 0.0, u, NULL);
  CHECK_REL(u[0], 2.0, 1e-15);
  x[2] = -3;
  tsgi_fluid_velocity(&f, g, x, 0.0, u, NULL);
  CHECK(u[0] == 0.0);
  /* deep-water Airy wave: orbital speed a ω e^{kz}, dispersion ω² = g k */
  f.flow = TSG_FLOW_WAVE;
  f.velocity[0] = 0;
  f.wave_height = 2.0;
  f.wave_period = 8.0;
  f.wave_depth_z0 = 0;
  double om = 2 * PI / 8.0, k = om * om / 9.81, dudt[3];
  double xs[3] = {0, 0, -5.0};
  tsgi_fluid_velocity(&f, g, xs, 0.0, u, dudt);
  CHECK_REL(u[0], 1.0 * om * exp(-5.0 * k), 1e-14);
  CHECK_NEAR(u[2], 0.0, 1e-15);
  CHECK_REL(dudt[2], -1.0 * om * om * exp(-5.0 * k), 1e-14);
}

/* A free bar in still water, moving obliquely: its initial centre acceleration is
 * (mb I + mA H)⁻¹ fR (eq. 38). */
static void test_free_bar_acceleration(void) {
  tsg_model *m;
  tsg_model_create(&m);
  const double L = 1.0, d = 0.05, mb = 2.0;
  double a[3] = {0, 0, 0}, b[3] = {L, 0, 0};
  tsg_model_add_node(m, a, NULL);
  tsg_model_add_node(m, b, NULL);
  tsg_bar_def bar = tsg_default_bar();
  bar.nodes[0] = 1;
  bar.nodes[1] = 2;
  bar.mass = mb;
  bar.diameter = d;
  tsg_model_add_bar(m, &bar);
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  tsg_model_set_fluid(m, &f);
  double v[3] = {0.4, 0.3, 0};
  tsg_model_set_initial_velocity(m, 1, v);
  tsg_model_set_initial_velocity(m, 2, v);
  CHECK_OK(tsg_model_finalize(m));
  tsg_sim *s;
  CHECK_OK(tsg_sim_create(m, NULL, &s, NULL, 0));
  double acc[6];
  CHECK_OK(tsg_sim_get_accelerations(s, acc));
  double mA = f.density * PI * 0.25 * d * d * L;
  double fx = -2.7 * L * sqrt(f.density * f.viscosity * d * 0.3) * 0.4;
  double fy = -0.5 * f.density * L * d * 0.3 * 0.3;
  CHECK_REL(acc[0], fx / mb, 1e-12);
  CHECK_REL(acc[3], fx / mb, 1e-12);
  CHECK_REL(acc[1], fy / (mb + mA), 1e-12);
  CHECK_REL(acc[4], fy / (mb + mA), 1e-12);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* Strip theory: the paper's forces for a translating bar, a drag torque for a spinning
 * one: τ = −cp ρ d ‖ω‖ ω l⁴ / 64 from ∫ x (cp ρ/2) d (ω x)² dx over the bar. */
static void test_strip_theory(void) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  const double L = 0.9, d = 0.03, g[3] = {0, 0, 0};
  const double mA = f.density * PI * 0.25 * d * d * L;
  bar_state s;
  double v[3] = {0.5, -0.8, 0.3}, zero[3] = {0, 0, 0}, fp[3], tp[3], fs[3], ts[3];
  bar_along_x(&s, L, d, mA, v, zero);
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fp, tp);
  f.strip = 1;
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fs, ts);
  for (int k = 0; k < 3; k++) {
    CHECK_NEAR(fs[k], fp[k], 1e-13 * fabs(fp[1]));
    CHECK_NEAR(ts[k], 0.0, 1e-15);
  }
  double w[3] = {0, 0, 3.0};
  bar_along_x(&s, L, d, mA, zero, w);
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fs, ts);
  double expect = -f.c_pressure * f.density * d * 3.0 * 3.0 * L * L * L * L / 64.0;
  MEASURE("strip theory torque of a spinning bar (N m)", ts[2]);
  CHECK_REL(ts[2], expect, 1e-12);
  CHECK_NEAR(fs[0] + fs[1] + fs[2], 0.0, 1e-14);
  /* the paper's model has no torque there (vn = 0 at the centre) */
  f.strip = 0;
  tsgi_fluid_bar(&f, g, 0.0, &s.in, fp, tp);
  CHECK(tp[2] == 0.0);
}

int main(void) {
  RUN(test_drag_and_taylor);
  RUN(test_coupling_and_torque);
  RUN(test_buoyancy_and_fields);
  RUN(test_free_bar_acceleration);
  RUN(test_strip_theory);
  return TSG_TEST_DONE();
}
