/* Numbers do not depend on the locale (issue #9 §2): under a locale whose decimal point
 * is a comma (de_DE.UTF-8, which scripts/setup-deps generates), tsg_model_save() and
 * tsg_model_to_yaml() write '.', tsg_model_load() reads the file back to the same model,
 * tsg_strtod()/tsg_snprintf() read and write '.', the plot library reads a trajectory,
 * and the caller's locale is left as it was. Public API only.
 *
 * Without any comma locale the test cannot check anything: it says so loudly and exits
 * with 77, which ctest reports as "Skipped" (never as passed). */
#include "tsg_test.h"
#include "tsgflow.h"
#include "tsgflow_plot.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *comma_locale(void) {
  static const char *const names[] = {"de_DE.UTF-8", "de_DE.utf8",  "fr_FR.UTF-8",
                                      "fr_FR.utf8",  "nl_NL.UTF-8", "ru_RU.UTF-8"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (setlocale(LC_ALL, names[i]) && localeconv()->decimal_point[0] == ',') return names[i];
  setlocale(LC_ALL, "C");
  return NULL;
}

/* A prism whose numbers all have fractional parts: 0.25 m radii, 0.5 kg bars... */
static tsg_model *prism(void) {
  tsg_prism_def d = tsg_default_prism();
  d.common.water = 1;
  d.common.flow_velocity[0] = 0.75;
  d.common.sim.rtol = 2.5e-9;
  tsg_model *m = NULL;
  char err[256];
  CHECK_OK(tsg_generate_prism(&d, &m, err, sizeof err));
  if (m) CHECK_OK(tsg_model_finalize(m));
  return m;
}

static void test_numbers(void) {
  char buf[64];
  snprintf(buf, sizeof buf, "%g", 0.25);
  CHECK(!strcmp(buf, "0,25")); /* the locale is in effect for the C library */
  CHECK(tsg_snprintf(buf, sizeof buf, "%g", 0.25) == 4);
  CHECK(!strcmp(buf, "0.25"));
  char *end = NULL;
  CHECK(tsg_strtod("0.25", &end) == 0.25 && *end == 0);
  CHECK(tsg_strtod("0,25", &end) == 0.0 && *end == ','); /* a comma ends the number */
  CHECK(localeconv()->decimal_point[0] == ',');          /* and the locale is restored */
}

static void test_save_load(void) {
  tsg_model *m = prism();
  if (!m) return;
  char path[] = "locale_prism.yaml", err[512];
  CHECK_OK(tsg_model_save(m, path, err, sizeof err));
  FILE *f = fopen(path, "r");
  CHECK(f != NULL);
  static char text[1 << 16];
  size_t n = f ? fread(text, 1, sizeof text - 1, f) : 0;
  text[n] = 0;
  if (f) fclose(f);
  CHECK(strstr(text, "0.25") != NULL && strstr(text, "0,25") == NULL);
  CHECK(strstr(text, "0.75") != NULL && strstr(text, "2.5e-09") != NULL);
  tsg_model *back = NULL;
  CHECK_OK(tsg_model_load(path, &back, err, sizeof err));
  if (back) {
    tsg_model_info a, b;
    tsg_model_get_info(m, &a);
    tsg_model_get_info(back, &b);
    CHECK(a.nodes == b.nodes && a.bars == b.bars && a.strings == b.strings);
    double x[18], y[18], l0[9], l1[9];
    tsg_model_get_nodes(m, x);
    tsg_model_get_nodes(back, y);
    CHECK(memcmp(x, y, sizeof x) == 0); /* bit for bit */
    tsg_model_get_rest_lengths(m, l0);
    tsg_model_get_rest_lengths(back, l1);
    CHECK(memcmp(l0, l1, sizeof l0) == 0);
    tsg_fluid_def fa, fb;
    tsg_model_get_fluid(m, &fa);
    tsg_model_get_fluid(back, &fb);
    CHECK(fb.velocity[0] == 0.75 && fa.viscosity == fb.viscosity);
    tsg_sim_options oa, ob;
    tsg_model_sim_options(back, &ob);
    tsg_model_sim_options(m, &oa);
    CHECK(ob.rtol == 2.5e-9 && oa.rtol == ob.rtol);
  }
  char *yaml = NULL;
  size_t len = 0;
  CHECK_OK(tsg_model_to_yaml(m, NULL, &yaml, &len));
  CHECK(yaml && strlen(yaml) == len && strstr(yaml, "0.25") && !strstr(yaml, "0,25"));
  tsg_free(yaml);
  tsg_model_destroy(&back);
  tsg_model_destroy(&m);
  unlink(path);
}

static void test_trajectory(void) {
  const char *path = "locale_trajectory.csv";
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f) return;
  fputs("t,n1_x,n1_y,n1_z,n1_vx,n1_vy,n1_vz\n0,0.5,0.25,0,0,0,0\n0.01,0.5,0.25,0.125,0,0,0.5\n", f);
  fclose(f);
  tsg_trajectory tr;
  char err[256];
  CHECK_OK(tsg_trajectory_read(path, &tr, err, sizeof err));
  CHECK(tr.n_rows == 2 && tr.t[1] == 0.01 && tsg_trajectory_pos(&tr, 1, 1)[2] == 0.125);
  tsg_trajectory_free(&tr);
  unlink(path);
}

int main(void) {
  const char *loc = comma_locale();
  if (!loc) {
    fprintf(stderr, "\n*** test_locale: SKIPPED: no locale with a decimal comma exists on this "
                    "machine (scripts/setup-deps generates de_DE.UTF-8); the locale "
                    "independence of tsgflow is NOT checked ***\n\n");
    return 77;
  }
  fprintf(stderr, "test_locale: running under %s\n", loc);
  RUN(test_numbers);
  RUN(test_save_load);
  RUN(test_trajectory);
  setlocale(LC_ALL, "C");
  return TSG_TEST_DONE();
}
