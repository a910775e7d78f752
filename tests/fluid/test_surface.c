/* A free surface (issue #10 §2) against closed forms that do not call the fluid code:
 * the heave of a vertical floating bar (draft m/(ρA), period 2π√(m/(ρ g A))), the
 * angle of a bar hinged under water, and the Morison inertia force and overturning moment
 * of a fixed pile in a linear wave (the last one calls the fluid function and compares it
 * with the integrals). */
#include <string.h>

#include "fluid/fluid.h"
#include "tsg_model_text.h"
#include "tsg_test.h"
#include "tsgflow.h"
#include "tsgflow_statics.h"

#define PI 3.14159265358979323846

/* A vertical bar from z1, free to heave only (x and y of both ends fixed), under a free
 * surface at z = 0. */
static void heave_model(char *text, size_t n, double z1, double L, double mb, double d, double g,
                        double rho) {
  snprintf(text, n,
           "format: tsgflow/1\n"
           "nodes: [[0, 0, %.17g], [0, 0, %.17g]]\n"
           "bars: [{nodes: [1, 2], mass: %g, diameter: %g}]\n"
           "constraints: [{fix: 1, axes: [x, y]}, {fix: 2, axes: [x, y]}]\n"
           "gravity: [0, 0, -%g]\n"
           "fluid: {density: %g, viscosity: 1e-3, surface: 0}\n"
           "simulation: {t_end: 20, rtol: 1e-10, atol: 1e-12}\n",
           z1, z1 + L, mb, d, g, rho);
}

/* A vertical bar, free to heave only (x, y of both ends fixed), started 5 cm below its
 * equilibrium: it oscillates about the draft m/(ρA) with the period 2π√(m/(ρ g A)); no
 * axial added mass, and no drag on a purely axial motion (vn = 0). */
static void test_heave(void) {
  const double L = 2.0, d = 0.1, mb = 5.0, rho = 1000, g = 9.81, A = PI * d * d / 4;
  const double draft = mb / (rho * A), z1 = -draft - 0.05;
  char text[1024];
  heave_model(text, sizeof text, z1, L, mb, d, g, rho);
  tsg_model *m = tsgt_load(text);
  if (!m) return;
  tsg_sim *s = tsgt_sim(m);
  double x[6], prev = -0.05, tprev = 0, tfirst = 0, tlast = 0, zmin = 1e9, zmax = -1e9;
  int nz = 0;
  tsg_energy e0, e;
  tsg_sim_get_energy(s, &e0);
  double drift = 0;
  for (int k = 1; k <= 20000 && s; k++) {
    double t = k * 1e-3;
    CHECK_OK(tsg_sim_advance(s, t));
    tsg_sim_get_state(s, x, NULL);
    double y = x[2] + draft; /* displacement from the analytic equilibrium */
    zmin = fmin(zmin, y), zmax = fmax(zmax, y);
    if (prev < 0 && y >= 0) {
      double tc = tprev + (t - tprev) * (-prev) / (y - prev);
      if (nz++ == 0) tfirst = tc;
      tlast = tc;
    }
    prev = y, tprev = t;
    tsg_sim_get_energy(s, &e);
    drift = fmax(drift, fabs((e.total - e.work_fluid) - (e0.total - e0.work_fluid)));
  }
  double T = (tlast - tfirst) / (nz - 1), T0 = 2 * PI * sqrt(mb / (rho * g * A));
  MEASURE("heave period (s)", T);
  MEASURE("analytic 2 pi sqrt(m/(rho g A)) (s)", T0);
  MEASURE("oscillation centre - analytic draft (m)", 0.5 * (zmin + zmax));
  MEASURE("energy books: max |change of total - fluid work| (J)", drift);
  CHECK_REL(T, T0, 1e-4);
  CHECK_NEAR(0.5 * (zmin + zmax), 0.0, 1e-5);
  CHECK_NEAR(zmax - zmin, 0.1, 1e-4); /* undamped */
  CHECK(drift < 1e-6);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* A bar hinged at a node h under water floats at the angle θ where its wetted length
 * l_w = h / sin θ makes the buoyancy moment ρ g A l_w (l_w/2) cos θ balance the weight's
 * m g (L/2) cos θ: l_w = √(m L/(ρ A)). Friction in the hinge (linear in ω, where the
 * quadratic drag alone would let it creep for minutes) settles it there. */
static void test_hinged_bar(void) {
  const double L = 2.0, d = 0.1, mb = 3.0, rho = 1000, h = 0.5, A = PI * d * d / 4;
  const double lw = sqrt(mb * L / (rho * A)), th = asin(h / lw), th0 = 60 * PI / 180;
  char text[1024];
  snprintf(text, sizeof text,
           "format: tsgflow/1\n"
           "nodes: [[0, 0, %.17g], [%.17g, 0, %.17g]]\n"
           "bars: [{nodes: [1, 2], mass: %g, diameter: %g}]\n"
           "constraints: [{fix: 1, friction: 5}]\n"
           "gravity: [0, 0, -9.81]\n"
           "fluid: {density: %g, viscosity: 1e-3, surface: 0}\n"
           "simulation: {t_end: 60, rtol: 1e-9, atol: 1e-11}\n",
           -h, L * cos(th0), -h + L * sin(th0), mb, d, rho);
  tsg_model *m = tsgt_load(text);
  if (!m) return;
  tsg_sim *s = tsgt_sim(m);
  CHECK_OK(tsg_sim_advance(s, 60));
  double x[6];
  tsg_sim_get_state(s, x, NULL);
  double got = atan2(x[5] - x[2], hypot(x[3] - x[0], x[4] - x[1]));
  MEASURE("floating angle (deg)", got * 180 / PI);
  MEASURE("analytic asin(h / sqrt(m L/(rho A))) (deg)", th * 180 / PI);
  CHECK_NEAR(got, th, 1e-7);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* A fixed vertical pile from z = −hp through the surface in a deep-water wave, at the
 * phase where η = 0 and the horizontal acceleration peaks: Morison's inertia force
 * F = ρ A (1 + ca) a ω² ∫ e^{kz} dz and its moment about the pile's foot, against the
 * fluid's force (drag off) on the bar. */
static void test_pile(void) {
  const double d = 0.5, hp = 8.0, H = 1.0, Tw = 5.0, g = 9.81, rho = 1025, ca = 1.0;
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1, f.density = rho, f.c_pressure = 0, f.c_tangential = 0, f.c_added_mass = ca;
  f.flow = TSG_FLOW_WAVE, f.wave_height = H, f.wave_period = Tw;
  f.has_surface = 1, f.surface = 0, f.wave_depth_z0 = 0;
  const double G[3] = {0, 0, -g}, w = 2 * PI / Tw, k = w * w / g, a = H / 2, A = PI * d * d / 4;
  const double L = hp + 2.0; /* 2 m above the still level */
  double b[3] = {0, 0, L}, r[3] = {0, 0, -hp + L / 2}, z3[3] = {0, 0, 0};
  for (int strip = 0; strip < 2; strip++) {
    f.strip = strip;
    double t = 0.75 * Tw; /* k x − ω t = −3π/2: sin = 1, η = a cos = 0 */
    tsgi_fluid_bar_in in = {b, z3, r, z3, z3, 1 / (L * L), L, d, ca * rho * A * L, NULL, NULL};
    double fR[3], tau[3];
    tsgi_fluid_bar(&f, G, t, &in, fR, tau);
    double c = rho * A * (1 + ca) * a * w * w;
    double F = c * (1 - exp(-k * hp)) / k;
    double M = c * (hp / k - (1 - exp(-k * hp)) / (k * k)); /* ∫ (z + hp) e^{kz} dz */
    /* moment about the foot: τ + (r − foot) × fR, its y component */
    double My = tau[1] + (r[2] + hp) * fR[0];
    MEASURE(strip ? "pile force, strip (N)" : "pile force, lumped (N)", fR[0]);
    MEASURE("Morison integral (N)", F);
    MEASURE(strip ? "pile moment, strip (N m)" : "pile moment, lumped (N m)", My);
    MEASURE("Morison moment integral (N m)", M);
    CHECK_REL(fR[0], F, 0.01);
    CHECK_REL(My, M, 0.01);
    CHECK_NEAR(fR[1], 0, 1e-9 * F);
  }
}

/* The same pile as a model with both ends fixed (its six fixings and its length are
 * redundant; a fully fixed bar is allowed): the constraint forces hold the wave's
 * inertia force, and their moment about the foot is the overturning moment. With every
 * solver. */
static void test_pile_reactions(void) {
  const double d = 0.5, hp = 8.0, H = 1.0, Tw = 5.0, g = 9.81, rho = 1025, PI2 = 2 * PI;
  const char *solvers[] = {"sparse", "lu", "pi"};
  for (int sv = 0; sv < 3; sv++) {
    char text[1024];
    snprintf(text, sizeof text,
             "format: tsgflow/1\n"
             "nodes: [[0, 0, %g], [0, 0, 2]]\n"
             "bars: [{nodes: [1, 2], mass: 100, diameter: %g}]\n"
             "constraints: [{fix: 1}, {fix: 2}]\n"
             "gravity: [0, 0, -%g]\n"
             "fluid: {density: %g, surface: 0, flow: wave, wave: {height: %g, period: %g},\n"
             "        coefficients: {pressure: 0, tangential: 0}}\n"
             "simulation: {t_end: 4, solver: %s}\n",
             -hp, d, g, rho, H, Tw, solvers[sv]);
    tsg_model *m = tsgt_load(text);
    if (!m) return;
    tsg_sim *s = tsgt_sim(m);
    CHECK_OK(tsg_sim_advance(s, 0.75 * Tw));
    double tc[6];
    int n = 0;
    CHECK_OK(tsg_sim_get_constraint_forces(s, tc, &n));
    CHECK(n == 6);
    const double w = PI2 / Tw, k = w * w / g, a = H / 2, A = PI * d * d / 4;
    const double c = rho * A * 2 * a * w * w, F = c * (1 - exp(-k * hp)) / k;
    const double M = c * (hp / k - (1 - exp(-k * hp)) / (k * k));
    const double Fx = -(tc[0] + tc[3]), My = -(hp + 2) * tc[3]; /* reactions at the ends */
    MEASURE("pile from its reactions: force (N)", Fx);
    MEASURE("pile from its reactions: moment about the foot (N m)", My);
    CHECK_REL(Fx, F, 0.01);
    CHECK_REL(My, M, 0.01);
    /* vertical: weight less the buoyancy of the wetted 8 m (and the axial Froude-Krylov
       force, zero at this phase: a_z ∝ cos = 0) */
    CHECK_REL(-(tc[2] + tc[5]), -100 * g + rho * g * A * hp, 1e-6);
    tsg_sim_destroy(&s);
    tsg_model_destroy(&m);
  }
}

static int equilibrium_of(const char *text, tsg_equilibrium_result *r) {
  tsg_model *m = tsgt_load(text);
  if (!m) return -1;
  tsg_equilibrium_options o = tsg_default_equilibrium_options();
  char err[256] = "";
  tsg_status st = tsg_equilibrium(m, &o, r, err, sizeof err);
  CHECK_OK(st);
  if (st) fprintf(stderr, "%s\n", err);
  tsg_model_destroy(&m);
  return st ? -1 : 0;
}

/* The axial force of a bar floating upright at half its length: the buoyancy ρ g A l/2
 * acts at s = −¼, so the bar carries mb g/4 (the mean of its internal force, compression
 * from the buoyancy below, tension from the weight above). And a buoy (a sphere on a
 * particle held in x and y) floats at the draft h where its cap π h² (3R − h)/3 displaces
 * its mass. */
static void test_floating_statics(void) {
  const double d = 0.1, L = 2, A = PI * d * d / 4, mb = 1000 * A * L / 2, g = 9.81;
  char text[1024];
  snprintf(text, sizeof text,
           "format: tsgflow/1\n"
           "nodes: [[0, 0, -0.9], [0, 0, 1.1]]\n"
           "bars: [{nodes: [1, 2], mass: %.17g, diameter: %g}]\n"
           "constraints: [{fix: 1, axes: [x, y]}, {fix: 2, axes: [x, y]}]\n"
           "gravity: [0, 0, -%g]\n"
           "fluid: {surface: 0}\n",
           mb, d, g);
  tsg_equilibrium_result r;
  if (!equilibrium_of(text, &r)) {
    MEASURE("half-draft bar: lower end z (m)", r.xyz[2]);
    MEASURE("half-draft bar: axial force (N)", r.bar_forces[0]);
    MEASURE("analytic mb g/4 (N)", mb * g / 4);
    CHECK_NEAR(r.xyz[2], -1.0, 1e-9);
    CHECK_REL(r.bar_forces[0], mb * g / 4, 1e-9);
    tsg_equilibrium_result_free(&r);
  }
  const double D = 0.3, R = D / 2, mass = 5;
  snprintf(text, sizeof text,
           "format: tsgflow/1\n"
           "nodes: [[0, 0, -3], [1, 0, -3], [2, 0, 0]]\n"
           "bars: [{nodes: [1, 2], mass: 1, diameter: 0.02}]\n"
           "masses: [{node: 3, mass: %g, diameter: %g}]\n"
           "constraints: [{fix: 1}, {fix: 2}, {fix: 3, axes: [x, y]}]\n"
           "gravity: [0, 0, -%g]\n"
           "fluid: {surface: 0}\n",
           mass, D, g);
  double lo = 0, hi = D; /* the draft by bisection on the cap volume */
  for (int it = 0; it < 200; it++) {
    double h = 0.5 * (lo + hi);
    if (PI * h * h * (3 * R - h) / 3 * 1000 > mass)
      hi = h;
    else
      lo = h;
  }
  const double zc = R - 0.5 * (lo + hi); /* the centre above the surface */
  if (!equilibrium_of(text, &r)) {
    MEASURE("buoy: centre above the surface (m)", r.xyz[8]);
    MEASURE("analytic from the cap volume (m)", zc);
    CHECK_NEAR(r.xyz[8], zc, 1e-9);
    tsg_equilibrium_result_free(&r);
  }
}

/* In an ideal fluid (no drag, no buoyancy, no gravity) a bar tumbling through the surface
 * keeps bars + fluid kinetic energy: the force of the changing wetted length (the sections
 * entering and leaving the water) balances what the wetted added mass gains and loses. */
static void test_ideal_crossing_books(void) {
  const char *text = "format: tsgflow/1\n"
                     "nodes: [[-0.6, 0, -0.5], [0.6, 0.2, 0.4]]\n"
                     "bars: [{nodes: [1, 2], mass: 2, diameter: 0.1}]\n"
                     "initial_velocities: [[0.3, 0.2, -0.9], [-1.15, 0.8, 0.9]]\n"
                     "fluid: {surface: 0, buoyancy: false,\n"
                     "        coefficients: {pressure: 0, tangential: 0}}\n"
                     "simulation: {t_end: 3, rtol: 1e-11, atol: 1e-13}\n";
  tsg_model *m = tsgt_load(text);
  if (!m) return;
  tsg_sim *s = tsgt_sim(m);
  if (!s) {
    tsg_model_destroy(&m);
    return;
  }
  tsg_energy e;
  tsg_sim_get_energy(s, &e);
  const double E0 = e.kinetic + e.fluid_kinetic;
  double worst = 0, wmin = 1, wmax = 0, x[6];
  for (int k = 1; k <= 300; k++) {
    CHECK_OK(tsg_sim_advance(s, 0.01 * k));
    tsg_sim_get_energy(s, &e);
    tsg_sim_get_state(s, x, NULL);
    double zlo = fmin(x[2], x[5]), zhi = fmax(x[2], x[5]);
    double wet = zhi > zlo ? fmax(0, fmin(1, -zlo / (zhi - zlo))) : (zlo < 0);
    wmin = fmin(wmin, wet), wmax = fmax(wmax, wet);
    worst = fmax(worst, fabs(e.kinetic + e.fluid_kinetic - E0));
  }
  MEASURE("ideal fluid, bar through the surface: energy (J)", E0);
  MEASURE("largest change of bar + fluid kinetic energy (J)", worst);
  MEASURE("wetted fraction seen: min", wmin);
  MEASURE("wetted fraction seen: max", wmax);
  CHECK(wmax - wmin > 0.3); /* the wetted length did change */
  CHECK(worst < 1e-7 * E0);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

/* Above the surface there is no fluid: a bar wholly in the air gets no force, and the
 * buoyancy of a bar that is half wetted is half the full one, at the wetted centroid. */
static void test_dry_and_half(void) {
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1, f.buoyancy = 1, f.has_surface = 1, f.surface = 0;
  const double G[3] = {0, 0, -9.81}, d = 0.1, L = 2, A = PI * d * d / 4;
  double b[3] = {L, 0, 0}, r[3] = {0, 0, 5}, v[3] = {0.3, 0.2, -1}, om[3] = {0, 0, 0};
  tsgi_fluid_bar_in in = {b, om, r, v, om, 1 / (L * L), L, d, 1000 * A * L, NULL, NULL};
  double fR[3], tau[3];
  tsgi_fluid_bar(&f, G, 0, &in, fR, tau);
  CHECK(fR[0] == 0 && fR[1] == 0 && fR[2] == 0 && tau[0] == 0 && tau[1] == 0 && tau[2] == 0);
  double b2[3] = {0, 0, L}, r2[3] = {0, 0, 0}, z3[3] = {0, 0, 0};
  tsgi_fluid_bar_in in2 = {b2, z3, r2, z3, z3, 1 / (L * L), L, d, 1000 * A * L, NULL, NULL};
  tsgi_fluid_bar(&f, G, 0, &in2, fR, tau);
  CHECK_REL(fR[2], 1000 * 9.81 * A * L / 2, 1e-12);
  /* tilted: the buoyancy acts at the wetted centroid, a torque about the bar's centre */
  double b3[3] = {L * 0.8, 0, L * 0.6};
  in2.b = b3;
  tsgi_fluid_bar(&f, G, 0, &in2, fR, tau);
  double arm = -0.25 * L * 0.8; /* x of the wetted centroid from the centre */
  CHECK_REL(fR[2], 1000 * 9.81 * A * L / 2, 1e-12);
  CHECK_REL(tau[1], -arm * fR[2], 1e-12); /* τ_y = z·F_x − x·F_z */
}

/* Statics on the same floating bar, by another path (Newton on the static residual and the
 * linearisation): the equilibrium is at the draft and the heave mode has the frequency
 * √(ρ g A/m)/2π. */
static void test_heave_statics(void) {
  const double L = 2.0, d = 0.1, mb = 5.0, rho = 1000, g = 9.81, A = PI * d * d / 4;
  const double draft = mb / (rho * A), z1 = -draft - 0.3;
  char text[1024];
  heave_model(text, sizeof text, z1, L, mb, d, g, rho);
  tsg_model *m = tsgt_load(text);
  if (!m) return;
  tsg_modes_result r;
  if (!tsgt_modes(m, &r)) {
    MEASURE("statics: equilibrium z of the lower end + draft (m)", r.xyz[2] + draft);
    CHECK_NEAR(r.xyz[2], -draft, 1e-9);
    CHECK(r.count >= 1);
    if (r.count >= 1) {
      double f0 = sqrt(rho * g * A / mb) / (2 * PI);
      MEASURE("statics: heave mode (Hz)", r.modes[0].frequency_hz);
      MEASURE("analytic (Hz)", f0);
      CHECK_REL(r.modes[0].frequency_hz, f0, 1e-6);
    }
    tsg_modes_result_free(&r);
  }
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_heave);
  RUN(test_heave_statics);
  RUN(test_hinged_bar);
  RUN(test_pile);
  RUN(test_pile_reactions);
  RUN(test_floating_statics);
  RUN(test_ideal_crossing_books);
  RUN(test_dry_and_half);
  return TSG_TEST_DONE();
}
