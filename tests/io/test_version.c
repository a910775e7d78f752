/* The version is one number: TSG_VERSION_MAJOR/MINOR/PATCH of tsgflow.h, the string
 * macro built from them, tsg_version() of the library linked, and the CMake project
 * version (passed in as TSG_PROJECT_VERSION) all agree. */
#include "tsg_test.h"
#include "tsgflow.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

static void test_agree(void) {
  char built[64];
  snprintf(built, sizeof built, "%d.%d.%d", TSG_VERSION_MAJOR, TSG_VERSION_MINOR,
           TSG_VERSION_PATCH);
  CHECK(!strcmp(built, TSG_VERSION_STRING));
  CHECK(!strcmp(tsg_version(), TSG_VERSION_STRING));
  CHECK(!strcmp(tsg_version(), TSG_PROJECT_VERSION));
  if (strcmp(tsg_version(), TSG_PROJECT_VERSION))
    fprintf(stderr, "tsg_version() %s, CMake project %s\n", tsg_version(), TSG_PROJECT_VERSION);
}

static void test_names(void) {
  /* the one table: every value has a name that maps back to it */
  int nm = 0, ns = 0;
  for (int i = 0; tsg_method_name((tsg_method)i); i++, nm++) {
    tsg_method m = (tsg_method)-1;
    CHECK_OK(tsg_method_from_name(tsg_method_name((tsg_method)i), &m));
    CHECK((int)m == i);
  }
  for (int i = 0; tsg_solver_name((tsg_solver)i); i++, ns++) {
    tsg_solver s = (tsg_solver)-1;
    CHECK_OK(tsg_solver_from_name(tsg_solver_name((tsg_solver)i), &s));
    CHECK((int)s == i);
  }
  CHECK(nm >= 4 && ns >= 4);
  CHECK(!strcmp(tsg_method_name(TSG_METHOD_BDF), "bdf"));
  CHECK(!strcmp(tsg_solver_name(TSG_SOLVER_SPARSE), "sparse"));
  tsg_method m = TSG_METHOD_DP45;
  CHECK(tsg_method_from_name("RK45", &m) == TSG_ERR_ARG && m == TSG_METHOD_DP45);
  CHECK(tsg_method_from_name(NULL, &m) == TSG_ERR_ARG);
  CHECK(tsg_method_name((tsg_method)99) == NULL && tsg_solver_name((tsg_solver)-1) == NULL);
}

static void test_definition_sizes(void) {
  /* a definition whose size was never set is refused with a message; one from an older
     header (smaller size) takes this library's defaults for the rest */
  tsg_prism_def d = tsg_default_prism();
  CHECK(d.size == sizeof d);
  tsg_model *m = NULL;
  char err[256] = "";
  tsg_prism_def zero;
  memset(&zero, 0, sizeof zero);
  CHECK(tsg_generate_prism(&zero, &m, err, sizeof err) == TSG_ERR_ARG && m == NULL);
  CHECK(strstr(err, "tsg_default_") != NULL);
  d.size = offsetof(tsg_prism_def, fix_bottom); /* an "older" caller without fix_bottom */
  d.fix_bottom = 1;                             /* beyond its size: not read */
  CHECK_OK(tsg_generate_prism(&d, &m, err, sizeof err));
  if (m) {
    CHECK_OK(tsg_model_finalize(m));
    tsg_model_info info;
    tsg_model_get_info(m, &info);
    CHECK(info.constraints == 0);
  }
  tsg_model_destroy(&m);
  d.size = sizeof d + 8; /* a newer caller than this library: refused */
  CHECK(tsg_generate_prism(&d, &m, err, sizeof err) == TSG_ERR_ARG);
  tsg_save_options so = tsg_default_save_options();
  CHECK(so.size == sizeof so && so.name == NULL && so.comment == NULL);
}

int main(void) {
  RUN(test_agree);
  RUN(test_names);
  RUN(test_definition_sizes);
  return TSG_TEST_DONE();
}
