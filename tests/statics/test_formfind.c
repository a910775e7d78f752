/* Form finding (tsg_formfind):
 * - from the prism twisted 130° with the force densities of the 150° self-stress (strings
 *   as given, the bars' found as the super-stability threshold, −λ = −15 N/m): a geometry
 *   whose prestress has exactly one self-stress state, with those force densities, and the
 *   equilibrium twist 150° (the nearest affine image keeps the prism's axis);
 * - the same from all the force densities given explicitly;
 * - bad force densities: a bar density that leaves too small a null space collapses the
 *   form (TSG_ERR_SOLVER with a message); gravity on an unsupported structure cannot be
 *   balanced; a non-finite force density is TSG_ERR_ARG. */
#include <math.h>
#include <string.h>

#include "prism_util.h"
#include "tsg_test.h"
#include "tsgflow.h"

static const double PI = 3.14159265358979323846;

/* Twist of the top triangle relative to the bottom one, degrees (prism about the z axis
   after centring). */
static double twist_of(const double *xyz) {
  double c[3] = {0, 0, 0};
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 3; k++)
      c[k] += xyz[3 * i + k] / 6;
  double a0 = atan2(xyz[1] - c[1], xyz[0] - c[0]), a1 = atan2(xyz[10] - c[1], xyz[9] - c[0]);
  double t = (a1 - a0) * 180 / PI;
  while (t < 0)
    t += 360;
  return t;
}

static void check_form(const tsg_model *m, const tsg_formfind_result *f) {
  tsg_prestress_result p;
  CHECK_OK(tsg_prestress(m, f->xyz, NULL, &p, NULL, 0));
  CHECK(p.self_stress_states == 1);
  CHECK(p.feasible);
  /* proportional to the force densities used */
  double c = f->force_densities[0] / p.force_densities[0];
  for (int j = 0; j < 12; j++)
    CHECK_REL(p.force_densities[j] * c, f->force_densities[j], 1e-8);
  MEASURE("formfind smallest singular value", p.singular_values[p.n_singular - 1]);
  tsg_prestress_result_free(&p);
  double tw = twist_of(f->xyz);
  MEASURE("formfind twist (deg)", tw);
  CHECK_NEAR(tw, 150, 1e-8);
}

static void test_from_130(void) {
  tsg_model *m = test_prism(3, 130, 15, 0);
  CHECK_OK(tsg_model_finalize(m));
  tsg_formfind_result f;
  char err[512] = "";
  CHECK_OK(tsg_formfind(m, NULL, &f, err, sizeof err));
  if (err[0]) fprintf(stderr, "%s\n", err);
  if (f.xyz) {
    for (int i = 0; i < 3; i++)
      CHECK_REL(f.force_densities[9 + i], -15, 1e-12);
    CHECK(f.nullity == 12); /* 4 per axis */
    MEASURE("formfind bar force density (N/m)", f.force_densities[9]);
    MEASURE("formfind residual (N)", f.residual);
    check_form(m, &f);
    /* the written model reads back to the same geometry and force densities */
    const char *path = "formfind_prism.yaml";
    CHECK_OK(tsg_model_save_form(m, f.xyz, f.force_densities, path, err, sizeof err));
    tsg_model *back = NULL;
    CHECK_OK(tsg_model_load(path, &back, err, sizeof err));
    if (back) {
      tsg_prestress_result p;
      CHECK_OK(tsg_prestress(back, NULL, NULL, &p, NULL, 0));
      CHECK(p.self_stress_states == 1 && p.feasible);
      CHECK_REL(p.force_densities[6], 15, 1e-8); /* fitted to the file's own prestress */
      tsg_prestress_result_free(&p);
    }
    tsg_model_destroy(&back);
  }
  tsg_formfind_result_free(&f);
  tsg_model_destroy(&m);
}

static void test_given_densities(void) {
  tsg_model *m = test_prism(3, 130, 15, 0);
  CHECK_OK(tsg_model_finalize(m));
  double q[12];
  for (int k = 0; k < 6; k++)
    q[k] = 2 * 5 * sqrt(3.0); /* scale 2 of the 150° self-stress */
  for (int k = 6; k < 9; k++)
    q[k] = 30;
  for (int k = 9; k < 12; k++)
    q[k] = -30;
  tsg_formfind_options o = tsg_default_formfind_options();
  o.force_densities = q;
  tsg_formfind_result f;
  char err[512] = "";
  CHECK_OK(tsg_formfind(m, &o, &f, err, sizeof err));
  if (f.xyz) check_form(m, &f);
  tsg_formfind_result_free(&f);
  /* a bar compression too weak for a 3-D form: the form collapses */
  for (int k = 9; k < 12; k++)
    q[k] = -20;
  CHECK(tsg_formfind(m, &o, &f, err, sizeof err) == TSG_ERR_SOLVER);
  CHECK(strstr(err, "null space") != NULL);
  fprintf(stderr, "  (expected) %s\n", err);
  q[0] = NAN;
  CHECK(tsg_formfind(m, &o, &f, err, sizeof err) == TSG_ERR_ARG);
  tsg_model_destroy(&m);
}

static void test_gravity_unsupported(void) {
  tsg_model *m = test_prism(3, 130, 15, 0);
  double g[3] = {0, 0, -9.81};
  tsg_model_set_gravity(m, g);
  CHECK_OK(tsg_model_finalize(m));
  tsg_formfind_result f;
  char err[512] = "";
  CHECK(tsg_formfind(m, NULL, &f, err, sizeof err) == TSG_ERR_SOLVER);
  CHECK(strstr(err, "no geometry is in equilibrium") != NULL);
  fprintf(stderr, "  (expected) %s\n", err);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_from_130);
  RUN(test_given_densities);
  RUN(test_gravity_unsupported);
  return TSG_TEST_DONE();
}
