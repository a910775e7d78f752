/* The lean pass (src/dynamics/lean.c) against the stages it replaces, and the strings
 * taken two at a time against the tension law.
 *
 * 1. The lean pass, one bar at a time and in pairs, must give the staged evaluation's
 *    accelerations, powers and (anchored bars) constraint forces bit for bit: both
 *    evaluate the same formulas in the same order, so any difference is a bug in the
 *    rewrite (a check of the rewrite, not of the physics, which the analytic tests check
 *    on the staged path). Models: free towers of odd and even bar counts (the pairs'
 *    tail), the expanded octahedron, a prism, a free grid, a tower with fluid forces on
 *    strings, and anchored bars (Ex. 1's
 *    prism, a tower and a grid on fixed nodes); every bar and string with its own mass,
 *    diameter, stiffness and damping; in vacuum and in water with a current, buoyancy and
 *    every added-mass law, one with the ground; at perturbed states where some strings are
 *    slack, half of them with actuated rest lengths.
 * 2. The nodal forces (strings in pairs) against Σ ±t s/l with each taut string's tension
 *    t = k (l − l0) + µ ṡ·s/l (another arrangement of eq. 44-48): within 1e-12 of the
 *    largest force. */
#include <string.h>

#include "dynamics/dynamics.h"
#include "forces/forces.h"
#include "tsg_test.h"
#include "tsgflow_generators.h"

static unsigned long rng = 424242;
static double urand(void) { /* deterministic, in [-1, 1] */
  rng = rng * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(rng >> 11) / 4503599627370496.0 - 1.0;
}

static int same_power(tsgi_power a, tsgi_power b) {
  return !memcmp(&a, &b, sizeof a);
}

/* Nodal forces from the tensions, compared with tsgi_nodal_forces. */
static double string_force_error(const tsg_model *m, const double *n, const double *nd,
                                 int *slack) {
  const size_t nc = (size_t)m->ncoord;
  double *f = calloc(nc, sizeof(double)), *g = malloc(sizeof(double) * nc);
  tsgi_power pw = {0};
  tsgi_nodal_forces(m, NULL, n, nd, g, &pw);
  memcpy(f, m->w, sizeof(double) * nc);
  for (int s = 0; s < m->ns; s++) {
    const int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    double sv[3], rate = 0;
    for (int k = 0; k < 3; k++) {
      sv[k] = n[3 * b + k] - n[3 * a + k];
      rate += (nd[3 * b + k] - nd[3 * a + k]) * sv[k];
    }
    const double l = sqrt(sv[0] * sv[0] + sv[1] * sv[1] + sv[2] * sv[2]);
    if (!(l > m->s_l0[s])) {
      (*slack)++;
      continue;
    }
    /* k (l − l0) + µ ṡ·s/l, unclamped: a fast-shortening string may push (docs/physics.md) */
    const double t = m->s_k[s] * (l - m->s_l0[s]) + m->s_mu[s] * rate / l;
    for (int k = 0; k < 3; k++) {
      f[3 * b + k] -= t * sv[k] / l;
      f[3 * a + k] += t * sv[k] / l;
    }
  }
  double scale = 0, err = 0;
  for (size_t k = 0; k < nc; k++) {
    scale = fmax(scale, fabs(f[k]));
    err = fmax(err, fabs(f[k] - g[k]));
  }
  free(f);
  free(g);
  return scale > 0 ? err / scale : err;
}

/* Every bar and string its own constants (a lane taking its neighbour's would show). */
static void vary_members(tsg_model *m) {
  for (int i = 0; i < m->n_bars; i++) {
    m->bars[i].mass *= 1.0 + 0.3 * urand();
    m->bars[i].diameter *= 1.0 + 0.3 * urand();
  }
  for (int s = 0; s < m->n_strings; s++) {
    m->strings[s].stiffness *= 1.0 + 0.3 * urand();
    m->strings[s].damping *= 1.0 + 0.3 * urand();
  }
}

static int slack_strings(const tsg_model *m, const double *n, const double *l0) {
  int count = 0;
  for (int s = 0; s < m->ns; s++) {
    const double *a = n + 3 * m->s_node[2 * s], *b = n + 3 * m->s_node[2 * s + 1];
    const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
    count += !(sqrt(dx * dx + dy * dy + dz * dz) > l0[s]);
  }
  return count;
}

/* One model: staged, one at a time, pairs; from the fourth state on with rest lengths of
 * an actuated copy (tsgi_dyn_set_rest_lengths). */
static void compare(const char *name, tsg_model *m) {
  if (m && !m->finalized) vary_members(m);
  const int built = m && tsg_model_finalize(m) == TSG_OK;
  CHECK(built);
  if (!built) return;
  tsgi_dyn *d[3] = {NULL, NULL, NULL};
  for (int k = 0; k < 3; k++) {
    CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_AUTO, &d[k]));
    const int applies = d[k] && tsgi_dyn_set_lean(d[k], k);
    if (!applies) fprintf(stderr, "%s: the lean pass does not apply\n", name);
    CHECK(applies);
    if (!applies) {
      for (int j = 0; j <= k; j++)
        tsgi_dyn_destroy(&d[j]);
      return;
    }
  }
  const size_t nc = (size_t)m->ncoord;
  double *n = malloc(sizeof(double) * nc), *nd = malloc(sizeof(double) * nc);
  double *a[3], *q[3], *tc[3];
  for (int k = 0; k < 3; k++) {
    a[k] = malloc(sizeof(double) * nc);
    q[k] = malloc(sizeof(double) * ((size_t)m->nr + 1));
    tc[k] = malloc(sizeof(double) * ((size_t)m->np + 1));
  }
  int equal = 1, slack = 0;
  double ferr = 0, *l0 = malloc(sizeof(double) * ((size_t)m->ns + 1));
  for (int s = 0; s < m->ns; s++)
    l0[s] = m->s_l0[s] * (1.0 + 0.01 * urand());
  for (int trial = 0; trial < 6; trial++) {
    if (trial == 3)
      for (int k = 0; k < 3; k++)
        tsgi_dyn_set_rest_lengths(d[k], l0);
    for (size_t c = 0; c < nc; c++) {
      n[c] = m->n0[c] + (trial ? 0.02 * urand() : 0.0); /* strings ~4 mm from slack */
      nd[c] = trial ? 0.5 * urand() : 0.0;
    }
    tsgi_power pw[3];
    for (int k = 0; k < 3; k++) {
      CHECK_OK(tsgi_dyn_eval(d[k], 0.1 * trial, n, nd, a[k], NULL));
      pw[k] = tsgi_dyn_power(d[k]);
      memcpy(tc[k], tsgi_dyn_tc(d[k]), sizeof(double) * (size_t)m->np);
      CHECK_OK(tsgi_dyn_eval(d[k], 0.1 * trial, n, nd, NULL, q[k])); /* the reduced output */
    }
    for (int k = 1; k < 3; k++) {
      equal = equal && !memcmp(a[0], a[k], sizeof(double) * nc);
      equal = equal && !memcmp(q[0], q[k], sizeof(double) * (size_t)m->nr);
      equal = equal && same_power(pw[0], pw[k]);
      equal = equal && !memcmp(tc[0], tc[k], sizeof(double) * (size_t)m->np);
    }
    if (trial < 3 && !m->ground.enabled) /* the reference has strings and loads only */
      ferr = fmax(ferr, string_force_error(m, n, nd, &slack));
    else
      slack += slack_strings(m, n, trial < 3 ? m->s_l0 : l0);
  }
  char label[200];
  snprintf(label, sizeof label, "%s (%d bars, %d strings): lean = staged, bit for bit", name, m->nb,
           m->ns);
  if (!equal) fprintf(stderr, "%s: differs\n", label);
  CHECK(equal);
  snprintf(label, sizeof label, "%s: nodal forces against the tensions (relative)", name);
  MEASURE(label, ferr);
  CHECK(ferr < 1e-12);
  CHECK(slack > 0); /* the perturbed states do slacken strings */
  free(n);
  free(nd);
  free(l0);
  for (int k = 0; k < 3; k++) {
    free(a[k]);
    free(q[k]);
    free(tc[k]);
    tsgi_dyn_destroy(&d[k]);
  }
}

static tsg_generator_common environment(int water, int buoyancy) {
  tsg_generator_common c = tsg_default_generator_common();
  c.gravity = 9.81;
  c.water = water;
  c.buoyancy = buoyancy;
  if (water) {
    c.flow_velocity[0] = 0.4;
    c.flow_velocity[1] = -0.2;
  }
  return c;
}

static void towers(void) {
  const tsg_added_mass_model laws[] = {TSG_ADDED_MASS_CROSSFLOW, TSG_ADDED_MASS_KIRCHHOFF,
                                       TSG_ADDED_MASS_MORISON, TSG_ADDED_MASS_PAPER};
  for (int stages = 3; stages <= 4; stages++) /* 9 and 12 bars */
    for (int env = 0; env < 5; env++) {
      tsg_tower_def tw = tsg_default_tower();
      tw.stages = stages;
      tw.common = environment(env > 0, env == 2);
      tsg_model *m = NULL;
      CHECK_OK(tsg_generate_tower(&tw, &m, NULL, 0));
      if (m && env > 0) {
        tsg_fluid_def f = m->fluid;
        f.added_mass_model = laws[env - 1];
        tsg_model_set_fluid(m, &f);
      }
      char name[80];
      snprintf(name, sizeof name, "tower, %d stages, %s", stages,
               env == 0   ? "vacuum"
               : env == 1 ? "crossflow"
               : env == 2 ? "kirchhoff, buoyancy"
               : env == 3 ? "morison"
                          : "paper");
      compare(name, m);
      tsg_model_destroy(&m);
    }
}

/* A 3 x 1 grid of prisms joined by strings, free or on its fixed bottom nodes. */
static void grid(int fix_bottom, int water, const char *name) {
  tsg_grid_def g = tsg_default_grid();
  g.nx = 3;
  g.ny = 1;
  g.gamma_link = 5;
  g.fix_bottom = fix_bottom;
  g.common = environment(water, 0);
  tsg_model *m = NULL;
  CHECK_OK(tsg_generate_grid(&g, &m, NULL, 0));
  compare(name, m);
  tsg_model_destroy(&m);
}

static void others(void) {
  tsg_model *m = NULL;
  tsg_icosahedron_def ic = tsg_default_icosahedron();
  ic.common = environment(1, 1);
  CHECK_OK(tsg_generate_icosahedron(&ic, &m, NULL, 0));
  compare("expanded octahedron in water", m);
  tsg_model_destroy(&m);
  tsg_prism_def p = tsg_default_prism();
  p.common = environment(1, 0);
  CHECK_OK(tsg_generate_prism(&p, &m, NULL, 0));
  compare("prism in water", m);
  tsg_model_destroy(&m);
  tsg_tower_def tw = tsg_default_tower();
  tw.common = environment(1, 0);
  CHECK_OK(tsg_generate_tower(&tw, &m, NULL, 0));
  for (int s = 0; m && s < m->n_strings; s += 2) /* every other string with a diameter (H4) */
    m->strings[s].diameter = 0.004;
  CHECK(m && tsg_model_finalize(m) == TSG_OK && m->n_sdrag > 0);
  compare("tower in water, strings with a diameter", m);
  tsg_model_destroy(&m);
  grid(0, 1, "grid 3 x 1, free, in water");
}

/* Anchored bars (one end fixed in x, y, z, no other row): the paper's prism of Ex. 1, a
 * class-1 tower and a grid with their bottom nodes fixed. */
static void anchored(void) {
  tsg_model *m = NULL;
  tsg_prism_def p = tsg_default_prism();
  p.fix_bottom = 1;
  p.common = environment(1, 1);
  CHECK_OK(tsg_generate_prism(&p, &m, NULL, 0));
  compare("prism, bottom fixed, in water", m);
  tsg_model_destroy(&m);
  tsg_tower_def tw = tsg_default_tower();
  tw.fix_bottom = 1;
  tw.common = environment(1, 0);
  tw.common.ground = 1; /* the perturbed states put some nodes below it */
  CHECK_OK(tsg_generate_tower(&tw, &m, NULL, 0));
  compare("tower, bottom fixed, in water, ground", m);
  tsg_model_destroy(&m);
  grid(1, 0, "grid 3 x 1, bottom fixed, in vacuum");
}

/* Where the lean pass does not apply (a class-2 tower's joints), tsgi_dyn_set_lean says so. */
static void not_lean(void) {
  tsg_tower_def tw = tsg_default_tower();
  tw.klass = 2;
  tsg_model *m = NULL;
  CHECK_OK(tsg_generate_tower(&tw, &m, NULL, 0));
  CHECK_OK(tsg_model_finalize(m));
  tsgi_dyn *d = NULL;
  CHECK_OK(tsgi_dyn_create(m, TSG_SOLVER_AUTO, &d));
  CHECK(d && tsgi_dyn_set_lean(d, 2) == 0);
  tsgi_dyn_destroy(&d);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(towers);
  RUN(others);
  RUN(anchored);
  RUN(not_lean);
  return TSG_TEST_DONE();
}
