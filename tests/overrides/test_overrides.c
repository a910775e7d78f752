/* tsg_model_load_ex(): --set overrides on files and texts, good and bad paths; errors
 * name the override or keep FILE:LINE:COL. Public API only. */
#include <string.h>

#include "tsg_test.h"
#include "tsgflow.h"

#define PRISM TSG_SOURCE_DIR "/examples/basic/prism.yaml"

static tsg_model *load(const char *path, const char *text, const char *const *ov, int n,
                       tsg_status want, char *err, size_t size) {
  tsg_model *m = NULL;
  tsg_status st = tsg_model_load_ex(path, text, text ? strlen(text) : 0, ov, n, &m, err, size);
  CHECK(st == want);
  if (st != want) fprintf(stderr, "  status %d, message: %s\n", (int)st, err);
  CHECK((m != NULL) == (want == TSG_OK));
  return m;
}

/* The override must fail with exactly @p msg. */
static void bad(const char *spec, const char *msg) {
  char err[1024];
  const char *ov[1] = {spec};
  tsg_model *m = load(PRISM, NULL, ov, 1, TSG_ERR_INPUT, err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(strcmp(err, msg) == 0);
  if (strcmp(err, msg)) fprintf(stderr, "  got      %s\n  expected %s\n", err, msg);
}

static void test_values_change(void) {
  char err[1024];
  const char *ov[] = {"fluid.velocity=[1, 0, 0]", "strings.*.stiffness=1e5",
                      "strings.2.damping=0.5", "bars.3.mass=0.75", "simulation.t_end=2"};
  tsg_model *m = load(PRISM, NULL, ov, 5, TSG_OK, err, sizeof err);
  if (!m) return;
  tsg_fluid_def f;
  tsg_string_def s;
  tsg_bar_def b;
  tsg_sim_options o;
  CHECK_OK(tsg_model_get_fluid(m, &f));
  CHECK(f.enabled && f.velocity[0] == 1.0 && f.velocity[1] == 0.0 && f.density == 1000.0);
  for (int i = 0; i < 9; i++) {
    CHECK_OK(tsg_model_get_string(m, i, &s));
    CHECK(s.stiffness == 1e5);
    CHECK(s.damping == (i == 1 ? 0.5 : 0.1)); /* the others keep the file's */
  }
  CHECK_OK(tsg_model_get_bar(m, 2, &b));
  CHECK(b.mass == 0.75);
  CHECK_OK(tsg_model_get_bar(m, 0, &b));
  CHECK(b.mass == 0.5);
  CHECK_OK(tsg_model_sim_options(m, &o));
  CHECK(o.t_end == 2.0 && o.output_dt == 0.01);
  tsg_model_destroy(&m);
}

static void test_later_wins_and_new_keys(void) {
  char err[1024];
  const char *ov[] = {"strings.*.stiffness=3000", "strings.1.stiffness=4000",
                      "fluid.coefficients={pressure: 0.5}", "gravity=[0, 0, -9.81]"};
  tsg_model *m = load(PRISM, NULL, ov, 4, TSG_OK, err, sizeof err);
  if (!m) return;
  tsg_string_def s;
  tsg_fluid_def f;
  double g[3];
  CHECK_OK(tsg_model_get_string(m, 0, &s));
  CHECK(s.stiffness == 4000);
  CHECK_OK(tsg_model_get_string(m, 1, &s));
  CHECK(s.stiffness == 3000);
  CHECK_OK(tsg_model_get_fluid(m, &f));
  CHECK(f.c_pressure == 0.5 && f.c_tangential == 1.0);
  CHECK_OK(tsg_model_get_gravity(m, g));
  CHECK(g[2] == -9.81);
  tsg_model_destroy(&m);
}

static const char *const text = "format: tsgflow/1\n"
                                "nodes: [[0, 0, 0], [1, 0, 0]]\n"
                                "bars: [{nodes: [1, 2], mass: 1, diameter: 0.01}]\n";

static void test_text_and_new_blocks(void) {
  char err[1024];
  const char *ov[] = {"simulation.method=bdf", "ground={height: -1}", "name=rod"};
  tsg_model *m = load(NULL, text, ov, 3, TSG_OK, err, sizeof err);
  if (!m) return;
  tsg_sim_options o;
  tsg_ground_def g;
  CHECK_OK(tsg_model_sim_options(m, &o));
  CHECK(o.method == TSG_METHOD_BDF);
  CHECK_OK(tsg_model_get_ground(m, &g));
  CHECK(g.enabled && g.height == -1.0);
  tsg_model_destroy(&m);
  /* no overrides: the text as it is; fluid.* on a model without fluid is refused */
  m = load("rod.yaml", text, NULL, 0, TSG_OK, err, sizeof err);
  tsg_model_destroy(&m);
  const char *f[] = {"fluid.velocity=[1,0,0]"};
  m = load("rod.yaml", text, f, 1, TSG_ERR_INPUT, err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(strcmp(err, "--set fluid.velocity=[1,0,0]: error: the model has no fluid block; set the "
                    "whole block, e.g. --set 'fluid={...}'") == 0);
  /* a text's own errors keep their position, under the given name */
  m = load("rod.yaml", "format: tsgflow/1\nnodes: [[0, 0, 0]]\nbars: 3\n", NULL, 0, TSG_ERR_INPUT,
           err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(strncmp(err, "rod.yaml:3:7: error: ", 21) == 0);
}

static void test_errors_name_the_override(void) {
  bad("fluid.velocty=[1,0,0]",
      "--set fluid.velocty=[1,0,0]: error: unknown key 'velocty' in fluid; did you mean "
      "'velocity'?");
  bad("fluid.velocity=[1,0]", "--set fluid.velocity=[1,0]: error: fluid: velocity must be a list "
                              "of 3 numbers [x, y, z], got a list of 2 items");
  bad("strings.*.stiffness=stiff", "--set strings.*.stiffness=stiff: error: string 1: stiffness "
                                   "must be a number, got 'stiff'");
  bad("strings.10.stiffness=1",
      "--set strings.10.stiffness=1: error: strings has 9 items: there is no item 10");
  bad("strings.first.stiffness=1", "--set strings.first.stiffness=1: error: strings is a list; "
                                   "give an item number (counted from 1) or *, not 'first'");
  bad("fluid.density.x=1", "--set fluid.density.x=1: error: fluid.density is a single value, not "
                           "a mapping or a list: set it as a whole");
  bad("fluid.velocity", "--set fluid.velocity: error: an override is PATH=VALUE, e.g. "
                        "fluid.velocity=[1,0,0]");
  bad("fluid..velocity=1", "--set fluid..velocity=1: error: '' in the path is not a key, an item "
                           "number or *; write PATH=VALUE with PATH like fluid.velocity or "
                           "strings.*.stiffness");
  bad("simulation.methd=bdf", "--set simulation.methd=bdf: error: unknown key 'methd' in "
                              "simulation; did you mean 'method'?");
  bad("simulation.method=dp54", "--set simulation.method=dp54: error: simulation: method: unknown "
                                "value 'dp54'; did you mean 'dp45'?");
  /* a YAML syntax error in the value */
  char err[1024];
  const char *ov[] = {"fluid.velocity=[1, 0"};
  tsg_model *m = load(PRISM, NULL, ov, 1, TSG_ERR_INPUT, err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(strncmp(err, "--set fluid.velocity=[1, 0: error: the value is not valid YAML", 62) == 0);
  /* a check of tsg_model_finalize() at an overridden value */
  const char *neg[] = {"strings.*.damping=0.2", "strings.4.stiffness=-5"};
  m = load(PRISM, NULL, neg, 2, TSG_ERR_INPUT, err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(strncmp(err, "--set strings.4.stiffness=-5: error: ", 37) == 0);
  CHECK(strstr(err, "stiffness") != NULL);
  fprintf(stderr, "  (finalize: %s)\n", err);
}

static void test_file_errors_keep_positions(void) {
  char err[1024];
  const char *ov[] = {"fluid.velocity=[1,0,0]"};
  tsg_model *m = load("no/such/file.yaml", NULL, ov, 1, TSG_ERR_IO, err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(strncmp(err, "no/such/file.yaml: error: cannot open", 37) == 0);
  /* an error of the file that the override does not touch keeps FILE:LINE:COL */
  m = load("bad.yaml",
           "format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0]]\n"
           "bars: [{nodes: [1, 2], mass: -1, diameter: 0.01}]\n",
           ov, 0, TSG_ERR_INPUT, err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(strncmp(err, "bad.yaml:3:", 11) == 0);
  const char *ok[] = {"bars.1.mass=2"}; /* and the override can repair it */
  m = load("bad.yaml",
           "format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0]]\n"
           "bars: [{nodes: [1, 2], mass: -1, diameter: 0.01}]\n",
           ok, 1, TSG_OK, err, sizeof err);
  tsg_model_destroy(&m);
  CHECK(tsg_model_load_ex(NULL, NULL, 0, NULL, 0, &m, err, sizeof err) == TSG_ERR_ARG);
}

int main(void) {
  RUN(test_values_change);
  RUN(test_later_wins_and_new_keys);
  RUN(test_text_and_new_blocks);
  RUN(test_errors_name_the_override);
  RUN(test_file_errors_keep_positions);
  return TSG_TEST_DONE();
}
