/* An actuated prism crawls on a ground with Coulomb friction (issue #10 §3,
 * docs/physics.md "Ground friction"), and does not without it.
 *
 * The gait is this test's own: the controller of examples/python/prism_gait.py (a
 * travelling wave on the three vertical strings, 0.4 % deep) does not crawl on this
 * ground (1.6 mm of centroid motion in three 1 Hz cycles; deeper and faster it turns on
 * the spot). Here a controller (tsg_sim_set_controller) shortens the two bottom strings
 * at node 1 (strings 1 and 3: 1-2 and 3-1) by 10 % in 0.04 s, gives the length back in
 * 0.6 s and holds 0.36 s. What the run shows (cycle 2, traced at 10-30 ms): the quick
 * contraction is over before friction (µ g ≈ 5 m/s²) can act, so the centroid does not
 * move (0.5 mm) while node 1 and nodes 2-3 fly at each other (node 1 −2.6 cm, nodes 2-3
 * +1.9 cm); it throws the prism up (all three feet leave the soft ground for about
 * 30 ms) and sets it rocking, so that node 1 carries little or nothing for much of the
 * release. The release then pushes node 1 out along +x while nodes 2-3 stick: the
 * friction on them carries the centroid forward (+3.4 cm in that release). Node 1 lies
 * on +x; the prism's twist deflects the crawl about 22° towards −y. With the contraction
 * as slow as the release (0.32 s each) there is no hop, every foot stays loaded (node 1
 * between 2.2 and 7.5 N) and the centroid swings ±2 cm to end an eighth as far.
 *
 * Gravity and the ground's normal force are vertical, so friction is the only horizontal
 * external force: with µ = 0 the same gait must leave the centroid where it is (the feet
 * still slide to and fro), and with µ > 0 the friction's work (in work_ground) can only
 * decrease. Actuation work is not in the energy audit (tsgflow.h), so the books are
 * checked while the controller holds the rest lengths: there E − ΣW stays constant. */
#include <string.h>

#include "forces/prism_model.h"
#include "tsg_test.h"
#include "tsgflow.h"

static const double PI = 3.14159265358979323846;

enum { CYCLES = 4 };

typedef struct {
  double l0[9];                          /* the model's rest lengths */
  double depth;                          /* fraction the actuated strings are shortened by */
  double settle, t_fast, t_slow, t_hold; /* s */
} gait;

static double gait_period(const gait *g) {
  return g->t_fast + g->t_slow + g->t_hold;
}

/* A smooth step from 0 (u <= 0) to 1 (u >= 1). */
static double smooth_step(double u) {
  return u <= 0 ? 0 : u >= 1 ? 1 : 0.5 - 0.5 * cos(PI * u);
}

/* The contraction, 0 to 1, at time t: quick up, slow down, hold at 0. */
static double contraction(const gait *g, double t) {
  if (t < g->settle) return 0;
  double u = fmod(t - g->settle, gait_period(g));
  if (u < g->t_fast) return smooth_step(u / g->t_fast);
  return 1 - smooth_step((u - g->t_fast) / g->t_slow);
}

static int crawl_controller(double t, const double *xyz, const double *vel, double *l0,
                            void *user) {
  const gait *g = user;
  (void)xyz, (void)vel;
  double c = 1 - g->depth * contraction(g, t);
  l0[0] = g->l0[0] * c; /* string 1: nodes 1-2 */
  l0[2] = g->l0[2] * c; /* string 3: nodes 3-1 */
  return 0;
}

static void centroid(const double *xyz, double c[3]) {
  c[0] = c[1] = c[2] = 0;
  for (int i = 0; i < 6; i++) /* six bar ends of equal bars: the centre of mass */
    for (int k = 0; k < 3; k++)
      c[k] += xyz[3 * i + k] / 6;
}

static double balance(const tsg_energy *e) {
  return e->total - e->work_damping - e->work_fluid - e->work_ground - e->work_friction;
}

typedef struct {
  double dx, dy;     /* centroid displacement over the cycles, m */
  double foot;       /* largest distance node 1 went from where it started, m */
  double w_ground;   /* work_ground over the cycles, J */
  double w_rise;     /* largest increase of work_ground between samples, J */
  double hold_drift; /* largest change of E − ΣW over a hold, J */
  double e_scale;    /* largest |energy term| seen, J */
  long steps;
} crawl_result;

/* The prism standing on the ground (µ, default slip velocity), the gait for CYCLES cycles
   after settling. */
static int crawl(double mu, double t_fast, double t_slow, crawl_result *r) {
  memset(r, 0, sizeof *r);
  tsg_model *m = test_prism(0.0, 5.0);
  double g3[3] = {0, 0, -9.81};
  tsg_model_set_gravity(m, g3);
  tsg_ground_def gr = tsg_default_ground();
  gr.enabled = 1;
  gr.friction = mu;
  tsg_model_set_ground(m, &gr);
  CHECK_OK(tsg_model_finalize(m));
  gait g = {{0}, 0.10, 0.3, t_fast, t_slow, 0.36};
  tsg_model_get_rest_lengths(m, g.l0);
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = g.settle + CYCLES * gait_period(&g);
  o.max_steps = 100000; /* per advance (about 200 needed): a stalled run fails in a second */
  tsg_sim *s = NULL;
  char err[256];
  tsg_status st = tsg_sim_create(m, &o, &s, err, sizeof err);
  CHECK_OK(st);
  if (st) {
    tsg_model_destroy(&m);
    return -1;
  }
  CHECK_OK(tsg_sim_set_controller(s, crawl_controller, &g));
  double xyz[18], c0[3], c1[3], n0[3];
  tsg_energy e, e_prev, e_hold;
  CHECK_OK(tsg_sim_advance(s, g.settle));
  tsg_sim_get_state(s, xyz, NULL);
  centroid(xyz, c0);
  memcpy(n0, xyz, sizeof n0);
  tsg_sim_get_energy(s, &e_prev);
  e = e_hold = e_prev;
  const double w0 = e_prev.work_ground;
  for (int c = 0; c < CYCLES && !st; c++) {
    double tc = g.settle + c * gait_period(&g), t_move = g.t_fast + g.t_slow;
    for (int k = 1; k <= 60 && !st; k++) { /* the contraction, the release, the hold */
      double t = k <= 40 ? tc + t_move * k / 40.0 : tc + t_move + g.t_hold * (k - 40) / 20.0;
      CHECK_OK(st = tsg_sim_advance(s, t));
      tsg_sim_get_state(s, xyz, NULL);
      tsg_sim_get_energy(s, &e);
      r->w_rise = fmax(r->w_rise, e.work_ground - e_prev.work_ground);
      r->e_scale = fmax(r->e_scale, fmax(fabs(e.strings), fabs(e.gravity)));
      r->foot = fmax(r->foot, hypot(xyz[0] - n0[0], xyz[1] - n0[1]));
      if (k == 40) e_hold = e; /* the hold begins: from here E − ΣW is constant */
      if (k > 40) r->hold_drift = fmax(r->hold_drift, fabs(balance(&e) - balance(&e_hold)));
      e_prev = e;
    }
  }
  centroid(xyz, c1);
  r->dx = c1[0] - c0[0];
  r->dy = c1[1] - c0[1];
  r->w_ground = e.work_ground - w0;
  tsg_stats stats;
  tsg_sim_get_stats(s, &stats);
  r->steps = stats.steps;
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
  return st ? -1 : 0;
}

/* µ = 0.5: the prism crawls towards +x, and friction only dissipates. */
static void test_crawls_with_friction(void) {
  crawl_result r;
  if (crawl(0.5, 0.04, 0.6, &r)) return;
  const double weight = 1.5 * 9.81;
  MEASURE("µ 0.5: centroid displacement along x after 4 cycles (m)", r.dx);
  MEASURE("µ 0.5: centroid displacement along y after 4 cycles (m)", r.dy);
  MEASURE("µ 0.5: work of the ground (friction and damping) (J)", r.w_ground);
  MEASURE("µ 0.5: cost of transport −W_ground / (M g Δx)", -r.w_ground / (weight * r.dx));
  MEASURE("µ 0.5: largest rise of work_ground between samples (J)", r.w_rise);
  MEASURE("µ 0.5: largest drift of E - sum W over a hold (J)", r.hold_drift);
  MEASURE("µ 0.5: integrator steps", r.steps);
  CHECK(r.dx > 0.08);       /* 11 cm: about 2.8 cm a cycle */
  CHECK(fabs(r.dy) < r.dx); /* heading along +x (about 22° off), not turning */
  CHECK(r.w_ground < -0.1); /* the crawl is paid for by friction */
  CHECK(r.w_rise <= 1e-9);  /* and friction never does positive work */
  CHECK(r.hold_drift <= 1e-6 * r.e_scale);
}

/* µ = 0, the same gait: the feet slide but the centroid stays (no horizontal impulse). */
static void test_frictionless_stays(void) {
  crawl_result r;
  if (crawl(0.0, 0.04, 0.6, &r)) return;
  double moved = hypot(r.dx, r.dy);
  MEASURE("µ 0: centroid displacement after 4 cycles (m)", moved);
  MEASURE("µ 0: node 1's largest excursion (m)", r.foot);
  MEASURE("µ 0: largest drift of E - sum W over a hold (J)", r.hold_drift);
  CHECK(moved < 1e-6);
  CHECK(r.foot > 0.005); /* the gait does move the feet */
  CHECK(r.w_rise <= 1e-9);
  CHECK(r.hold_drift <= 1e-6 * r.e_scale);
}

/* The crawl comes from the gait's asymmetry in time: the contraction as slow as the
   release (0.32 s each) goes an eighth as far. */
static void test_symmetric_gait_barely_moves(void) {
  crawl_result r;
  if (crawl(0.5, 0.32, 0.32, &r)) return;
  MEASURE("µ 0.5, symmetric timing: centroid displacement along x (m)", r.dx);
  MEASURE("µ 0.5, symmetric timing: centroid displacement along y (m)", r.dy);
  CHECK(hypot(r.dx, r.dy) < 0.03);
}

int main(void) {
  RUN(test_crawls_with_friction);
  RUN(test_frictionless_stays);
  RUN(test_symmetric_gait_barely_moves);
  return TSG_TEST_DONE();
}
