/* tsgflow paper: physics checks and the added-mass section of REPORT.md (issue #10 §1, §7).
 *
 * The checks can fail when the physics is wrong: the Ex. 1 period ratio water/vacuum is
 * compared with √((mb + mA)/mb) computed from the model (every bar turns about its fixed
 * end, so all its velocity is normal to it and the added mass scales the whole mass
 * matrix), and the headline figures with reference values stored here (measured with this
 * model at commit 2f1d3c6, tolerances stated beside them). The section then measures, with
 * its own runs of the paper's prism, the energy books of the four added-mass laws in an
 * ideal fluid and the headline figures under crossflow, kirchhoff and morison; the paper's
 * runs themselves are not changed. */
#include "paper_physics.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static const char *const law_names[] = {"crossflow", "kirchhoff", "morison", "paper"};

/* Stored references of the headline figures (paper runs, added_mass_model: paper). */
typedef struct {
  const char *what;
  double value, rel_tol;
  const char *unit;
} reference;

static const reference refs[] = {
    {"Ex. 1 dominant period without fluid", 0.0402, 0.01, "s"},
    {"Ex. 1 dominant period in water", 0.06663, 0.01, "s"},
    {"Ex. 3 first ground contact without fluid", 0.4515, 0.001, "s"},
    {"Ex. 3 first ground contact in water", 1.0924, 0.005, "s"},
    {"Ex. 2 x-drift of nodes 4-6 at 3 m/s", 0.1669, 0.02, "m"},
};

static void pp_check(int *passed, int *failed, FILE *f, int ok, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static void pp_check(int *passed, int *failed, FILE *f, int ok, const char *fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  ++*(ok ? passed : failed);
  fprintf(f, "- %s %s\n", ok ? "**pass**" : "**FAIL**", buf);
  fprintf(stderr, "%s %s\n", ok ? "ok  " : "FAIL", buf);
}

/* The paper's prism (as cli/paper.c builds it) under added-mass law @p law. Ideal: no
 * drag, no Taylor friction, no string damping, no fixed nodes, no gravity. */
static tsg_model *prism(int law, int water, double flow, int landing, int ideal) {
  tsg_prism_def p = paper_prism_base();
  if (ideal) p.common.damping = 0.0;
  p.common.water = water;
  p.common.flow_velocity[0] = flow;
  double gb, gt, gv;
  if (tsg_prism_equilibrium(3, 0.25, 0.25, 15.0, &gb, &gt, &gv)) return NULL;
  if (landing) {
    p.common.gravity = 9.81;
    p.common.ground = 1;
    p.common.lift = 1.0;
  } else if (!ideal) {
    p.gamma_vertical = gt;
    p.fix_bottom = 1;
  }
  tsg_model *m = NULL;
  if (tsg_generate_prism(&p, &m, NULL, 0)) return NULL;
  tsg_fluid_def fl;
  tsg_model_get_fluid(m, &fl);
  if (fl.enabled) {
    fl.added_mass_model = (tsg_added_mass_model)law;
    if (ideal) fl.c_pressure = fl.c_tangential = 0.0;
    tsg_model_set_fluid(m, &fl);
  }
  return m;
}

/* Tumbling, sliding initial velocities of the three bars (deterministic). */
static void tumble(tsg_model *m) {
  double x[18];
  tsg_model_get_nodes(m, x);
  static const double vr[3][3] = {{0.3, -0.2, 0.1}, {-0.1, 0.25, 0.2}, {0.15, 0.1, -0.3}};
  static const double w[3][3] = {{1.5, -0.7, 1.1}, {-0.9, 1.3, 0.6}, {0.8, 1.0, -1.4}};
  for (int i = 0; i < 3; i++) {
    const double *a = x + 3 * i, *b = x + 3 * (i + 3);
    double bv[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, bd[3], v1[3], v2[3];
    bd[0] = w[i][1] * bv[2] - w[i][2] * bv[1];
    bd[1] = w[i][2] * bv[0] - w[i][0] * bv[2];
    bd[2] = w[i][0] * bv[1] - w[i][1] * bv[0];
    for (int k = 0; k < 3; k++) {
      v1[k] = vr[i][k] - 0.5 * bd[k];
      v2[k] = vr[i][k] + 0.5 * bd[k];
    }
    tsg_model_set_initial_velocity(m, i + 1, v1);
    tsg_model_set_initial_velocity(m, i + 4, v2);
  }
}

/* Bars + strings + fluid kinetic energy at the start and the end of 6 s, and the largest
 * relative change on the way (every 0.05 s). */
static int ideal_books(int law, double *e0, double *e1, double *rel) {
  tsg_model *m = prism(law, 1, 0.0, 0, 1);
  if (!m) return 1;
  tumble(m);
  tsg_sim *s = NULL;
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = 6.0;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  int rc = tsg_model_finalize(m) || tsg_sim_create(m, &o, &s, NULL, 0);
  tsg_energy e;
  *rel = 0;
  if (!rc) {
    tsg_sim_get_energy(s, &e);
    *e0 = *e1 = e.total + e.fluid_kinetic;
  }
  for (int k = 1; !rc && k <= 120; k++) {
    rc = tsg_sim_advance(s, 0.05 * k) != TSG_OK;
    tsg_sim_get_energy(s, &e);
    *e1 = e.total + e.fluid_kinetic;
    *rel = fmax(*rel, fabs(*e1 - *e0) / *e0);
  }
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
  return rc;
}

/* Headline figures of one run, measured as cli/paper.c does: the period from up-crossings
 * of y5 about its mean over the second half (armed 2 % of the amplitude below it), the
 * x-drift of nodes 4-6 over the run, the first ground contact. */
typedef struct {
  double period, drift, contact;
} headline;

static void period_of(const double *t, const double *y, int K, double *period) {
  double mean = 0, amp = 0, tfirst = NAN, tlast = NAN;
  for (int k = K / 2; k < K; k++)
    mean += y[k];
  mean /= (double)(K - K / 2);
  for (int k = 0; k < K; k++)
    amp = fmax(amp, fabs(y[k] - mean));
  int n = 0, armed = 0;
  for (int k = 1; k < K; k++) {
    if (y[k - 1] < mean - 0.02 * amp) armed = 1;
    if (armed && y[k - 1] < mean && y[k] >= mean) {
      armed = 0;
      double tc = t[k - 1] + (t[k] - t[k - 1]) * (mean - y[k - 1]) / (y[k] - y[k - 1]);
      if (!n) tfirst = tc;
      tlast = tc;
      n++;
    }
  }
  *period = n >= 3 ? (tlast - tfirst) / (n - 1) : NAN;
}

/* Runs model @p m (which it takes over and destroys) and measures its headline figures. */
static int run_headline(tsg_model *m, double dt, headline *h) {
  h->period = h->drift = h->contact = NAN;
  tsg_sim *s = NULL;
  if (!m || tsg_model_finalize(m) || tsg_sim_create(m, NULL, &s, NULL, 0)) {
    tsg_model_destroy(&m);
    return 1;
  }
  const int K = (int)(5.0 / dt + 0.5) + 1;
  double *t = malloc(sizeof(double) * (size_t)K), *y = malloc(sizeof(double) * (size_t)K);
  double x[18], x0 = 0, x1 = 0;
  int rc = !t || !y;
  for (int k = 0; !rc && k < K; k++) {
    if (k) rc = tsg_sim_advance(s, dt * k) != TSG_OK;
    tsg_sim_get_state(s, x, NULL);
    t[k] = dt * k;
    y[k] = x[13]; /* y of node 5 */
    double mx = (x[9] + x[12] + x[15]) / 3.0;
    if (k == 0) x0 = mx;
    x1 = mx;
  }
  if (!rc) {
    tsg_stats st;
    tsg_sim_get_stats(s, &st);
    period_of(t, y, K, &h->period);
    h->drift = x1 - x0;
    h->contact = st.first_ground_contact;
  }
  free(t);
  free(y);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
  return rc;
}

static void reference_checks(FILE *f, const paper_physics_in *in, int *passed, int *failed) {
  /* one value per bar: the prism's three bars are alike, bar 1 stands for them */
  double mbs[3] = {NAN, NAN, NAN}, mAs[3] = {NAN, NAN, NAN};
  tsg_model_info info;
  if (!tsg_model_get_info(in->water, &info) && info.bars == 3)
    tsg_model_get_bar_properties(in->water, NULL, mbs, mAs);
  double mb = mbs[0], mA = mAs[0];
  double pred = sqrt((mb + mA) / mb);
  pp_check(passed, failed, f, fabs(in->ratio - pred) < 0.005 * pred,
           "Ex. 1 period ratio water/vacuum %.4f equals sqrt((mb + mA)/mb) = sqrt((%.4g + "
           "%.4g)/%.4g) = %.4f of the model within 0.5 %%",
           in->ratio, mb, mA, mb, pred);
  const double got[] = {in->period_vacuum, in->period_water, in->contact_vacuum, in->contact_water,
                        in->drift_3ms};
  for (size_t k = 0; k < sizeof refs / sizeof refs[0]; k++)
    pp_check(passed, failed, f, fabs(got[k] - refs[k].value) <= refs[k].rel_tol * refs[k].value,
             "%s %.5g %s matches the stored reference %.5g %s within %g %%", refs[k].what, got[k],
             refs[k].unit, refs[k].value, refs[k].unit, 100 * refs[k].rel_tol);
}

static void energy_section(FILE *f, int *passed, int *failed) {
  fprintf(f, "\n### Energy in an ideal fluid\n\nThe paper's prism, free, in water with cp = "
             "ct = 0, no string damping, no gravity, started tumbling and sliding (the same "
             "initial velocities for every law), 6 s at rtol 1e-10. Energy = bars' kinetic + "
             "strings + the fluid's added-mass kinetic energy ½ mA ‖vn‖² + ½ (mA l²/12) ‖ω‖².\n\n"
             "| added_mass_model | energy at 0 s (J) | at 6 s (J) | largest relative change |\n"
             "|---|---|---|---|\n");
  double rel[4] = {NAN, NAN, NAN, NAN};
  for (int law = 0; law < 4; law++) {
    double e0 = NAN, e1 = NAN;
    if (ideal_books(law, &e0, &e1, &rel[law])) rel[law] = NAN;
    fprintf(f, "| %s | %.6g | %.6g | %.3g |\n", law_names[law], e0, e1, rel[law]);
  }
  fprintf(f, "\n");
  for (int law = 0; law < 2; law++)
    pp_check(passed, failed, f, rel[law] < 1e-6,
             "%s conserves bars + fluid energy in an ideal fluid: largest change %.2g < 1e-6",
             law_names[law], rel[law]);
  pp_check(passed, failed, f, rel[3] > 1e-3,
           "the paper's coupling (+2 mA ω × vt) breaks the books: largest change %.3g", rel[3]);
}

static void laws_table(FILE *f, const paper_physics_in *in) {
  fprintf(f,
          "\n### Headline figures under each law\n\nThe water runs again under each "
          "added_mass_model (the runs without fluid do not depend on it: Ex. 1 without "
          "fluid has period %.4g s, Ex. 3 touches at %.4f s). The `paper` row is this "
          "section's own run of the paper's law, a check of its measurements.\n\n"
          "| added_mass_model | Ex. 1 period in water (s) | ratio water/vacuum | Ex. 2 "
          "drift at 3 m/s (mm) | Ex. 3 contact in water (s) |\n|---|---|---|---|---|\n",
          in->period_vacuum, in->contact_vacuum);
  const double dt = isnan(in->output_dt) || in->output_dt > 0.002 ? 0.002 : in->output_dt;
  static const int order[4] = {3, 0, 1, 2};
  for (int j = 0; j < 4; j++) {
    int law = order[j];
    headline h1, h2, h3;
    run_headline(prism(law, 1, 0.0, 0, 0), dt, &h1);
    run_headline(prism(law, 1, 3.0, 0, 0), dt, &h2);
    run_headline(prism(law, 1, 0.0, 1, 0), 0.01, &h3);
    fprintf(f, "| %s | %.5g | %.4f | %.4g | %.4f |\n", law_names[law], h1.period,
            h1.period / in->period_vacuum, 1e3 * h2.drift, h3.contact);
  }
  fprintf(f, "\nIn Ex. 1 every bar turns about its fixed end: its velocity is normal to it, "
             "ω × vt vanishes and all laws agree. Ex. 2 ends in a steady state (ω = 0): "
             "only kirchhoff's Munk moment −mA (vt × vn), which needs no rotation, moves it. "
             "The fall of Ex. 3 slides bars along their axes while they turn, where the laws "
             "differ by mA (ω × vt) per bar.\n");
}

void paper_physics(FILE *f, const paper_physics_in *in, int *passed, int *failed) {
  fprintf(f, "\n## Physics checks and added-mass laws\n\n");
  reference_checks(f, in, passed, failed);
  energy_section(f, passed, failed);
  laws_table(f, in);
}
