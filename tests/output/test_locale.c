/* Output files do not depend on the locale (issue #9 §2, issue #13): one run written under
 * the C locale and the same run written under a locale whose decimal point is a comma
 * (de_DE.UTF-8, which scripts/setup-deps generates) give byte-identical CSV files, VTK
 * frames and run.pvd, with '.' as the decimal point, and tsg_results_read() reads them back
 * to the same doubles under either locale.
 *
 * Without any comma locale the test cannot check anything: it says so loudly and exits 77
 * (ctest: "Skipped", never passed); under CI (CI set in the environment) it fails. */
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "tsg_test.h"
#include "tsgflow.h"

static const char *comma_locale(void) {
  static const char *const names[] = {"de_DE.UTF-8", "de_DE.utf8",  "fr_FR.UTF-8",
                                      "fr_FR.utf8",  "nl_NL.UTF-8", "ru_RU.UTF-8"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (setlocale(LC_ALL, names[i]) && localeconv()->decimal_point[0] == ',') return names[i];
  setlocale(LC_ALL, "C");
  return NULL;
}

/* Run the prism in water for 0.1 s, every quantity as CSV plus the VTK series, into dir. */
static void run_into(const char *dir) {
  tsg_model *m = NULL;
  char err[512] = "";
  CHECK_OK(tsg_model_load(TSG_SOURCE_DIR "/tests/cli/data/prism_water.yaml", &m, err, sizeof err));
  if (!m) return;
  tsg_sim_options so;
  tsg_model_sim_options(m, &so);
  so.t_end = 0.1;
  tsg_sim *sim = NULL;
  CHECK_OK(tsg_sim_create(m, &so, &sim, NULL, 0));
  tsg_output_options o = tsg_default_output_options();
  o.format = TSG_FORMAT_CSV;
  o.quantities = TSG_Q_ALL;
  o.vtk = 1;
  mkdir(dir, 0777);
  tsg_output *w = NULL;
  CHECK_OK(tsg_output_open(m, &o, dir, NULL, &w, err, sizeof err));
  for (int k = 0; w && sim && k <= 5; k++) {
    CHECK_OK(tsg_sim_advance(sim, k * 0.02));
    CHECK_OK(tsg_output_write(w, sim));
  }
  CHECK_OK(tsg_output_close(&w));
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&m);
}

/* The whole text of DIR/NAME (NULL if unreadable); *n its length. */
static char *slurp(const char *dir, const char *name, long *n) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *n = ftell(f);
  rewind(f);
  char *s = calloc((size_t)*n + 1, 1);
  if (s && fread(s, 1, (size_t)*n, f) != (size_t)*n) s[0] = 0;
  fclose(f);
  return s;
}

static void same_file(const char *name) {
  long na = 0, nb = 0;
  char *a = slurp("out_locale_c", name, &na), *b = slurp("out_locale_comma", name, &nb);
  CHECK(a != NULL && b != NULL);
  if (a && b) {
    CHECK(na > 0 && na == nb && memcmp(a, b, (size_t)na) == 0);
    CHECK(strchr(a, '.') != NULL); /* it has decimal points at all */
    if (na != nb || memcmp(a, b, (size_t)na)) fprintf(stderr, "  %s differs\n", name);
  }
  free(a);
  free(b);
}

static const char *loc; /* the comma locale found */

static void test_files_identical(void) {
  setlocale(LC_ALL, "C");
  run_into("out_locale_c");
  CHECK(setlocale(LC_ALL, loc) != NULL);
  run_into("out_locale_comma");
  static const char *const files[] = {
      "trajectory.csv", "tensions.csv", "bar_forces.csv",      "fluid_forces.csv",   "energy.csv",
      "contacts.csv",   "run.pvd",      "vtk/frame_00000.vtp", "vtk/frame_00005.vtp"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
    same_file(files[i]);
  /* A number with a comma would split a CSV cell: the header and a row count alike. */
  long n = 0;
  char *s = slurp("out_locale_comma", "energy.csv", &n);
  if (s) {
    char *row = strchr(s, '\n');
    int ch = 0, cr = 0;
    for (char *p = s; p < row; p++)
      ch += *p == ',';
    for (char *p = row + 1; *p && *p != '\n'; p++)
      cr += *p == ',';
    CHECK(row && ch == cr && ch == 10);
  }
  free(s);
  CHECK(localeconv()->decimal_point[0] == ','); /* the caller's locale is left as it was */
}

static void test_read_back(void) {
  tsg_results a, b;
  char err[256];
  setlocale(LC_ALL, "C");
  CHECK_OK(tsg_results_read("out_locale_c", &a, err, sizeof err));
  setlocale(LC_ALL, loc);
  CHECK_OK(tsg_results_read("out_locale_comma", &b, err, sizeof err));
  CHECK(a.rows == 6 && b.rows == 6 && a.nodes == b.nodes && a.strings == b.strings);
  int same = a.rows == b.rows && a.nodes == b.nodes;
  for (int k = 0; same && k < a.rows * a.nodes * 3; k++)
    same = a.xyz[k] == b.xyz[k] && a.vel[k] == b.vel[k];
  for (int k = 0; same && k < a.rows * a.strings; k++)
    same = a.tension[k] == b.tension[k];
  CHECK(same && b.t[1] == 0.02);
  tsg_results_free(&a);
  tsg_results_free(&b);
}

int main(void) {
  loc = comma_locale();
  if (!loc) {
    fprintf(stderr, "\n*** output_test_locale: no locale with a decimal comma exists on this "
                    "machine (scripts/setup-deps generates de_DE.UTF-8); the locale "
                    "independence of the output files is NOT checked ***\n\n");
    return getenv("CI") ? 1 : 77;
  }
  fprintf(stderr, "output_test_locale: running under %s\n", loc);
  RUN(test_files_identical);
  RUN(test_read_back);
  setlocale(LC_ALL, "C");
  return TSG_TEST_DONE();
}
