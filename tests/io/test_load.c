/* Tests of the model loader, tsg_model_load() (src/io/load_yaml.c):
 * - every .yaml file of examples/basic loads, with the sizes listed here;
 * - every tests/bad-input/ file fails with exactly the line of its NAME.err
 *   (see tests/bad-input/README.md);
 * - JSON and YAML twins of a model load to the same model;
 * - each key of the format reaches the right field of the model, and the complete
 *   examples of docs/model-format.md load;
 * - I/O errors, resource limits, NUL bytes and bad UTF-8, and every prefix of two
 *   examples (no crash, one error line, nothing leaked: run under ASan or valgrind).
 */
#include "model/model_impl.h"
#include "tsg_test.h"
#include "tsgflow.h"

#include <dirent.h>
#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define EXAMPLES TSG_SOURCE_DIR "/examples/basic"
#define BAD_INPUT TSG_SOURCE_DIR "/tests/bad-input"

static int has_suffix(const char *s, const char *suffix) {
  size_t n = strlen(s), k = strlen(suffix);
  return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* Sorted file names of a directory that end with one of two suffixes (NULL-terminated,
   free with free_names). */
static char **list_dir(const char *dir, const char *suffix1, const char *suffix2, int *count) {
  DIR *d = opendir(dir);
  char **names = NULL;
  int n = 0, cap = 0;
  *count = 0;
  if (!d) {
    fprintf(stderr, "cannot open %s: %s\n", dir, strerror(errno));
    return NULL;
  }
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!has_suffix(e->d_name, suffix1) && !(suffix2 && has_suffix(e->d_name, suffix2))) continue;
    if (n + 1 >= cap) {
      cap = cap ? 2 * cap : 64;
      names = realloc(names, sizeof *names * (size_t)cap);
    }
    names[n++] = strdup(e->d_name);
  }
  closedir(d);
  if (!names) return NULL;
  names[n] = NULL;
  for (int i = 1; i < n; i++) /* insertion sort: stable, small lists */
    for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
      char *t = names[j];
      names[j] = names[j - 1];
      names[j - 1] = t;
    }
  *count = n;
  return names;
}

static void free_names(char **names) {
  for (int i = 0; names && names[i]; i++)
    free(names[i]);
  free(names);
}

/* The first line of a file, without its newline ("" if unreadable). */
static void first_line(const char *path, char *buf, size_t size) {
  FILE *f = fopen(path, "r");
  buf[0] = 0;
  if (!f) return;
  if (fgets(buf, (int)size, f)) buf[strcspn(buf, "\r\n")] = 0;
  fclose(f);
}

static void write_file(const char *path, const char *data, size_t len) {
  FILE *f = fopen(path, "wb");
  CHECK(f != NULL);
  if (!f) return;
  CHECK(fwrite(data, 1, len, f) == len);
  fclose(f);
}

/* ---- (1) the examples load, with these sizes --------------------------------------- */

static const struct {
  const char *file;
  tsg_model_info info; /* nodes, bars, strings, constraints, bar ends, rows, dof, coords,
                          particles */
} example_sizes[] = {
    {"double-pendulum.yaml", {3, 2, 0, 1, 4, 6, 4, 6, 0}},
    {"features.yaml", {6, 3, 4, 3, 6, 8, 7, 10, 0}},
    {"moored-buoy.yaml", {3, 1, 1, 2, 2, 6, 3, 3, 1}},
    {"prism.yaml", {6, 3, 9, 3, 6, 9, 6, 9, 0}},
    {"single-bar.yaml", {2, 1, 0, 0, 2, 0, 5, 6, 0}},
};

static void test_examples_load(void) {
  int n = 0, checked = 0;
  char **names = list_dir(EXAMPLES, ".yaml", NULL, &n);
  CHECK(n >= 4);
  for (int i = 0; i < n; i++) {
    char path[1024], err[512] = "unset";
    snprintf(path, sizeof path, "%s/%s", EXAMPLES, names[i]);
    tsg_model *m = NULL;
    tsg_status st = tsg_model_load(path, &m, err, sizeof err);
    if (st) fprintf(stderr, "%s: %s\n", names[i], err);
    CHECK(st == TSG_OK && m != NULL && err[0] == 0);
    int known = 0;
    for (size_t k = 0; k < sizeof example_sizes / sizeof example_sizes[0]; k++) {
      if (strcmp(example_sizes[k].file, names[i])) continue;
      const tsg_model_info *want = &example_sizes[k].info;
      tsg_model_info got;
      memset(&got, 0, sizeof got);
      known = 1;
      CHECK_OK(tsg_model_get_info(m, &got));
      if (memcmp(&got, want, sizeof got))
        fprintf(stderr, "%s: sizes %d %d %d %d %d %d %d %d\n", names[i], got.nodes, got.bars,
                got.strings, got.constraints, got.bar_end_nodes, got.constraint_rows, got.dof,
                got.coordinates);
      CHECK(memcmp(&got, want, sizeof got) == 0);
      checked++;
    }
    if (!known) fprintf(stderr, "%s: add its sizes to example_sizes[]\n", names[i]);
    CHECK(known);
    tsg_model_destroy(&m);
  }
  CHECK(checked == (int)(sizeof example_sizes / sizeof example_sizes[0]));
  free_names(names);
}

/* ---- (2) every bad input gives exactly its expected line ---------------------------- */

/* The error line matches its expectation: exactly, or, for an expectation ending in ": ..."
 * (syntax errors, whose last part is libfyaml's wording), as a prefix up to the "..."
 * followed by a non-empty description (tests/bad-input/README.md). */
static int error_matches(const char *err, const char *expect) {
  const size_t n = strlen(expect);
  if (n >= 5 && !strcmp(expect + n - 5, ": ...")) {
    const size_t keep = n - 3; /* up to and including ": " */
    return !strncmp(err, expect, keep) && strlen(err) > keep;
  }
  return !strcmp(err, expect);
}

static void test_bad_inputs(void) {
  char cwd[4096];
  CHECK(getcwd(cwd, sizeof cwd) != NULL);
  /* README.md: FILE in the expected lines is the bare file name, so load from inside */
  CHECK(chdir(BAD_INPUT) == 0);
  int n = 0, nerr = 0;
  char **names = list_dir(".", ".yaml", ".json", &n);
  char **errs = list_dir(".", ".err", NULL, &nerr);
  CHECK(n >= 40);
  CHECK(nerr == n); /* one .err per input, and no orphan .err: stems are unique */
  for (int i = 0; i < n; i++) {
    char expect_path[512], expect[1024], err[1024];
    size_t stem = strlen(names[i]) - 5; /* .yaml or .json */
    snprintf(expect_path, sizeof expect_path, "%.*s.err", (int)stem, names[i]);
    first_line(expect_path, expect, sizeof expect);
    if (!expect[0]) fprintf(stderr, "%s: missing or empty %s\n", names[i], expect_path);
    CHECK(expect[0] != 0);
    tsg_model *m = (tsg_model *)&m; /* a failed load must set it to NULL */
    tsg_status st = tsg_model_load(names[i], &m, err, sizeof err);
    CHECK(st == TSG_ERR_INPUT);
    CHECK(m == NULL);
    if (st != TSG_OK) m = NULL; /* never destroy the sentinel */
    CHECK(strchr(err, '\n') == NULL);
    if (!error_matches(err, expect))
      fprintf(stderr, "%s:\n  got      %s\n  expected %s\n", names[i], err, expect);
    CHECK(error_matches(err, expect));
    tsg_model_destroy(&m);
  }
  free_names(names);
  free_names(errs);
  CHECK(chdir(cwd) == 0);
}

/* ---- (3) JSON and YAML twins give the same model ----------------------------------- */

/* Field-wise comparisons: these structs have padding, so memcmp would compare garbage. */
static int same_string(const tsg_string_def *a, const tsg_string_def *b) {
  return a->nodes[0] == b->nodes[0] && a->nodes[1] == b->nodes[1] && a->stiffness == b->stiffness &&
         a->damping == b->damping && a->rest_kind == b->rest_kind &&
         a->rest_value == b->rest_value && a->strain_limit == b->strain_limit;
}

static int same_constraint(const tsg_constraint_def *a, const tsg_constraint_def *b) {
  return a->kind == b->kind && a->nodes[0] == b->nodes[0] &&
         (a->kind != TSG_PIN || a->nodes[1] == b->nodes[1]) && a->axes == b->axes &&
         a->has_at == b->has_at && (!a->has_at || memcmp(a->at, b->at, sizeof a->at) == 0) &&
         a->friction == b->friction;
}

static int same_ground(const tsg_ground_def *a, const tsg_ground_def *b) {
  return a->enabled == b->enabled && a->height == b->height && a->stiffness == b->stiffness &&
         a->damping == b->damping && a->clamp == b->clamp;
}

static int same_fluid(const tsg_fluid_def *a, const tsg_fluid_def *b) {
  return a->enabled == b->enabled && a->density == b->density && a->viscosity == b->viscosity &&
         memcmp(a->velocity, b->velocity, sizeof a->velocity) == 0 &&
         a->c_tangential == b->c_tangential && a->c_pressure == b->c_pressure &&
         a->c_added_mass == b->c_added_mass && a->c_coupling == b->c_coupling &&
         a->buoyancy == b->buoyancy && a->flow == b->flow && a->shear_z0 == b->shear_z0 &&
         a->shear_height == b->shear_height && a->wave_height == b->wave_height &&
         a->wave_period == b->wave_period && a->wave_depth_z0 == b->wave_depth_z0;
}

static int same_sim(const tsg_sim_options *a, const tsg_sim_options *b) {
  return a->t_end == b->t_end && a->output_dt == b->output_dt && a->method == b->method &&
         a->rtol == b->rtol && a->atol == b->atol && a->solver == b->solver &&
         a->project == b->project && a->max_steps == b->max_steps && a->min_step == b->min_step &&
         a->max_drift == b->max_drift;
}

static void check_same_model(const tsg_model *a, const tsg_model *b, const char *name) {
  tsg_model_info ia, ib;
  CHECK_OK(tsg_model_get_info(a, &ia));
  CHECK_OK(tsg_model_get_info(b, &ib));
  CHECK(memcmp(&ia, &ib, sizeof ia) == 0);
  if (memcmp(&ia, &ib, sizeof ia)) {
    fprintf(stderr, "%s: the twins differ in size\n", name);
    return;
  }
  /* the public view */
  double *xa = calloc(3 * (size_t)ia.nodes + 1, sizeof(double));
  double *xb = calloc(3 * (size_t)ia.nodes + 1, sizeof(double));
  double *la = calloc((size_t)ia.strings + 1, sizeof(double));
  double *lb = calloc((size_t)ia.strings + 1, sizeof(double));
  int *ta = calloc(2 * (size_t)(ia.bars + ia.strings) + 1, sizeof(int));
  int *tb = calloc(2 * (size_t)(ia.bars + ia.strings) + 1, sizeof(int));
  CHECK_OK(tsg_model_get_nodes(a, xa));
  CHECK_OK(tsg_model_get_nodes(b, xb));
  CHECK(memcmp(xa, xb, sizeof(double) * 3 * (size_t)ia.nodes) == 0);
  CHECK_OK(tsg_model_get_rest_lengths(a, la));
  CHECK_OK(tsg_model_get_rest_lengths(b, lb));
  CHECK(memcmp(la, lb, sizeof(double) * (size_t)ia.strings) == 0);
  CHECK_OK(tsg_model_get_topology(a, ta, ta + 2 * ia.bars));
  CHECK_OK(tsg_model_get_topology(b, tb, tb + 2 * ia.bars));
  CHECK(memcmp(ta, tb, sizeof(int) * 2 * (size_t)(ia.bars + ia.strings)) == 0);
  tsg_sim_options oa, ob;
  CHECK_OK(tsg_model_sim_options(a, &oa));
  CHECK_OK(tsg_model_sim_options(b, &ob));
  CHECK(same_sim(&oa, &ob));
  /* everything the builder was given */
  CHECK(memcmp(a->node_vel, b->node_vel, sizeof(double) * 3 * (size_t)ia.nodes) == 0);
  CHECK(memcmp(a->bars, b->bars, sizeof *a->bars * (size_t)a->n_bars) == 0);
  for (int i = 0; i < a->n_strings; i++)
    CHECK(same_string(&a->strings[i], &b->strings[i]));
  for (int i = 0; i < a->n_cons; i++)
    CHECK(same_constraint(&a->cons[i], &b->cons[i]));
  CHECK(a->n_loads == b->n_loads);
  if (a->n_loads == b->n_loads && a->n_loads > 0) { /* memcmp(NULL, NULL, 0) is undefined */
    CHECK(memcmp(a->load_node, b->load_node, sizeof(int) * (size_t)a->n_loads) == 0);
    CHECK(memcmp(a->load_force, b->load_force, sizeof(double) * 3 * (size_t)a->n_loads) == 0);
  }
  CHECK(memcmp(a->gravity, b->gravity, sizeof a->gravity) == 0);
  CHECK(same_ground(&a->ground, &b->ground));
  CHECK(same_fluid(&a->fluid, &b->fluid));
  free(xa);
  free(xb);
  free(la);
  free(lb);
  free(ta);
  free(tb);
}

static void test_json_yaml_twins(void) {
  int n = 0, pairs = 0;
  char **names = list_dir(EXAMPLES, ".json", NULL, &n);
  for (int i = 0; i < n; i++) {
    char pj[1024], py[1024], err[512];
    snprintf(pj, sizeof pj, "%s/%s", EXAMPLES, names[i]);
    snprintf(py, sizeof py, "%s/%.*s.yaml", EXAMPLES, (int)(strlen(names[i]) - 5), names[i]);
    if (access(py, R_OK) != 0) continue;
    tsg_model *mj = NULL, *my = NULL;
    CHECK(tsg_model_load(pj, &mj, err, sizeof err) == TSG_OK);
    if (!mj) fprintf(stderr, "%s\n", err);
    CHECK(tsg_model_load(py, &my, err, sizeof err) == TSG_OK);
    if (mj && my) check_same_model(mj, my, names[i]);
    tsg_model_destroy(&mj);
    tsg_model_destroy(&my);
    pairs++;
  }
  CHECK(pairs >= 2);
  free_names(names);
}

/* ---- every key reaches the right field --------------------------------------------- */

static double dist(const double *a, const double *b) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

static void test_features_fields(void) {
  char err[512];
  tsg_model *m = NULL;
  CHECK(tsg_model_load(EXAMPLES "/features.yaml", &m, err, sizeof err) == TSG_OK);
  if (!m) {
    fprintf(stderr, "%s\n", err);
    return;
  }
  CHECK(m->n_nodes == 6 && m->n_bars == 3 && m->n_strings == 4 && m->n_cons == 3);
  CHECK(m->node_xyz[3 * 4 + 2] == 0.5 && m->node_xyz[3 * 5 + 0] == 0.5);
  CHECK(m->bars[2].nodes[0] == 5 && m->bars[2].nodes[1] == 6);
  CHECK(m->bars[2].mass == 0.8 && m->bars[2].diameter == 0.03);
  /* strings: the four ways of giving a rest length */
  CHECK(m->strings[0].rest_kind == TSG_REST_LENGTH && m->strings[0].rest_value == 1.2);
  CHECK(m->strings[1].rest_kind == TSG_PRESTRAIN && m->strings[1].rest_value == 0.01);
  CHECK(m->strings[1].damping == 0.5 && m->strings[1].strain_limit == 0.5);
  CHECK(m->strings[2].rest_kind == TSG_FORCE_DENSITY && m->strings[2].rest_value == 10);
  CHECK(m->strings[2].stiffness == 500 && m->strings[2].damping == 0);
  CHECK(m->strings[3].rest_kind == TSG_PRESTRAIN && m->strings[3].rest_value == 0);
  double l0[4];
  CHECK_OK(tsg_model_get_rest_lengths(m, l0));
  const double *x = m->node_xyz;
  CHECK_NEAR(l0[0], 1.2, 1e-15);
  CHECK_NEAR(l0[1], dist(x + 3, x + 12) / 1.01, 1e-15);
  CHECK_NEAR(l0[2], dist(x + 9, x + 15) * (1 - 10.0 / 500), 1e-15);
  CHECK_NEAR(l0[3], dist(x, x + 15), 1e-15);
  /* constraints */
  CHECK(m->cons[0].kind == TSG_FIX && m->cons[0].nodes[0] == 1 && m->cons[0].axes == TSG_AXES_ALL &&
        !m->cons[0].has_at);
  CHECK(m->cons[1].kind == TSG_PIN && m->cons[1].nodes[0] == 2 && m->cons[1].nodes[1] == 3 &&
        m->cons[1].friction == 0.001);
  CHECK(m->cons[2].kind == TSG_FIX && m->cons[2].nodes[0] == 5 &&
        m->cons[2].axes == (TSG_AXIS_X | TSG_AXIS_Y) && m->cons[2].has_at &&
        m->cons[2].at[2] == 0.5 && m->cons[2].friction == 0.1);
  /* loads, velocities, gravity */
  CHECK(m->n_loads == 1 && m->load_node[0] == 6 && m->load_force[2] == -1);
  CHECK(m->node_vel[15] == 0.1 && m->node_vel[16] == 0.1 && m->node_vel[17] == 0);
  CHECK(m->gravity[0] == 0 && m->gravity[2] == -9.81);
  /* ground */
  CHECK(m->ground.enabled && m->ground.height == -1 && m->ground.stiffness == 5000 &&
        m->ground.damping == 5 && m->ground.clamp == 0);
  /* fluid */
  const tsg_fluid_def *f = &m->fluid;
  CHECK(f->enabled && f->density == 1025 && f->viscosity == 1.07e-3 && f->velocity[0] == 0.5);
  CHECK(f->c_tangential == 1 && f->c_pressure == 1.1 && f->c_added_mass == 1 && f->c_coupling == 2);
  CHECK(f->buoyancy == 1 && f->flow == TSG_FLOW_SHEAR && f->shear_z0 == -1 && f->shear_height == 2);
  /* simulation */
  tsg_sim_options o;
  CHECK_OK(tsg_model_sim_options(m, &o));
  CHECK(o.t_end == 1 && o.output_dt == 0.02 && o.method == TSG_METHOD_VERNER65);
  CHECK(o.rtol == 1e-7 && o.atol == 1e-9 && o.solver == TSG_SOLVER_SPARSE && o.project == 1);
  CHECK(o.max_steps == 1000000 && o.min_step == 1e-12 && o.max_drift == 1e-4);
  tsg_model_destroy(&m);

  /* defaults: keys left out keep the documented defaults */
  CHECK(tsg_model_load(EXAMPLES "/single-bar.yaml", &m, err, sizeof err) == TSG_OK);
  if (m) {
    tsg_ground_def g = tsg_default_ground();
    g.enabled = 1;
    CHECK(same_ground(&m->ground, &g));
    CHECK(!m->fluid.enabled && m->n_cons == 0 && m->n_strings == 0);
    tsg_sim_options d = tsg_default_sim_options(), got;
    CHECK_OK(tsg_model_sim_options(m, &got));
    CHECK(same_sim(&d, &got));
  }
  tsg_model_destroy(&m);

  /* the mapping form of initial_velocities */
  CHECK(tsg_model_load(EXAMPLES "/double-pendulum.yaml", &m, err, sizeof err) == TSG_OK);
  if (m) {
    CHECK(m->node_vel[6] == 0 && m->node_vel[7] == 0.5 && m->node_vel[8] == 0);
    CHECK(m->node_vel[3] == 0 && m->node_vel[4] == 0);
    CHECK(m->sim.method == TSG_METHOD_BDF && m->sim.solver == TSG_SOLVER_LU);
    CHECK(m->cons[0].friction == 0.01);
  }
  tsg_model_destroy(&m);
}

/* The prism loaded from its file equals the prism built with the C API. */
static void test_same_as_api(void) {
  const double c = 0.21650635094610965;
  const double xyz[6][3] = {{0.25, 0, 0},     {-0.125, c, 0},  {-0.125, -c, 0},
                            {-c, 0.125, 0.5}, {0, -0.25, 0.5}, {c, 0.125, 0.5}};
  const int sn[9][2] = {{1, 2}, {2, 3}, {3, 1}, {4, 5}, {5, 6}, {6, 4}, {1, 6}, {2, 4}, {3, 5}};
  tsg_model *api = NULL, *file = NULL;
  char err[512];
  CHECK_OK(tsg_model_create(&api));
  for (int i = 0; i < 6; i++)
    CHECK_OK(tsg_model_add_node(api, xyz[i], NULL));
  for (int i = 0; i < 3; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = i + 1, b.nodes[1] = i + 4, b.mass = 0.5, b.diameter = 0.04;
    CHECK_OK(tsg_model_add_bar(api, &b));
  }
  for (int i = 0; i < 9; i++) {
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = sn[i][0], s.nodes[1] = sn[i][1], s.stiffness = 2000, s.damping = 0.1;
    s.rest_kind = TSG_FORCE_DENSITY, s.rest_value = 5 * sqrt(3.0);
    CHECK_OK(tsg_model_add_string(api, &s));
  }
  for (int i = 0; i < 3; i++) {
    tsg_constraint_def k = tsg_default_constraint();
    k.nodes[0] = i + 1;
    CHECK_OK(tsg_model_add_constraint(api, &k));
  }
  tsg_fluid_def f = tsg_default_fluid();
  f.enabled = 1;
  CHECK_OK(tsg_model_set_fluid(api, &f));
  CHECK_OK(tsg_model_finalize(api));
  CHECK(tsg_model_load(EXAMPLES "/prism.yaml", &file, err, sizeof err) == TSG_OK);
  if (file) check_same_model(api, file, "prism.yaml vs the C API");
  tsg_model_destroy(&api);
  tsg_model_destroy(&file);
}

/* ---- I/O errors, arguments and the error buffer ------------------------------------- */

static void test_io_errors(void) {
  char err[512], want[600];
  tsg_model *m = (tsg_model *)&m; /* a failed load must set it to NULL */
  CHECK(tsg_model_load("no/such/model.yaml", &m, err, sizeof err) == TSG_ERR_IO);
  CHECK(m == NULL);
  m = NULL;
  snprintf(want, sizeof want, "no/such/model.yaml: error: cannot open: %s", strerror(ENOENT));
  CHECK(strcmp(err, want) == 0);
  CHECK(tsg_model_load(EXAMPLES, &m, err, sizeof err) == TSG_ERR_IO);
  snprintf(want, sizeof want, "%s: error: cannot open: %s", EXAMPLES, strerror(EISDIR));
  CHECK(strcmp(err, want) == 0);
  /* arguments */
  CHECK(tsg_model_load(NULL, &m, err, sizeof err) == TSG_ERR_ARG);
  CHECK(tsg_model_load(EXAMPLES "/prism.yaml", NULL, err, sizeof err) == TSG_ERR_ARG);
  /* err may be NULL or tiny; a message is cut, never overrun */
  CHECK(tsg_model_load(BAD_INPUT "/bar-mass-negative.yaml", &m, NULL, 0) == TSG_ERR_INPUT);
  CHECK(m == NULL);
  char tiny[12];
  memset(tiny, 'x', sizeof tiny);
  CHECK(tsg_model_load("no/such/model.yaml", &m, tiny, 8) == TSG_ERR_IO);
  CHECK(strcmp(tiny, "no/such") == 0 && tiny[8] == 'x');
  /* success clears the buffer */
  strcpy(err, "stale");
  CHECK(tsg_model_load(EXAMPLES "/prism.yaml", &m, err, sizeof err) == TSG_OK);
  CHECK(err[0] == 0);
  tsg_model_destroy(&m);
}

/* ---- limits and raw bytes ----------------------------------------------------------- */

#define TMP_DIR TSG_BINARY_DIR "/tests"

static tsg_status load_text_keep(const char *name, const char *text, size_t len, char *err,
                                 size_t size, tsg_model **keep) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", TMP_DIR, name);
  write_file(path, text, len);
  tsg_model *m = NULL;
  tsg_status st = tsg_model_load(path, &m, err, size);
  CHECK((st == TSG_OK) == (m != NULL));
  if (keep)
    *keep = m;
  else
    tsg_model_destroy(&m);
  remove(path);
  /* keep only "LINE:COL: error: ..." or "error: ..." for comparisons */
  size_t k = strlen(path);
  if (!strncmp(err, path, k) && err[k] == ':') memmove(err, err + k + 1, strlen(err + k + 1) + 1);
  return st;
}

static tsg_status load_text(const char *name, const char *text, size_t len, char *err,
                            size_t size) {
  return load_text_keep(name, text, len, err, size, NULL);
}

static void test_depth_limit(void) {
  /* the top mapping is level 1: 63 brackets nest to 64 (allowed), 64 to 65 (refused) */
  const char *head = "format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0]]\n"
                     "bars: [{nodes: [1, 2], mass: 1, diameter: 0.01}]\ndescription: ";
  for (int levels = 63; levels <= 64; levels++) {
    char text[512], err[512];
    int k = snprintf(text, sizeof text, "%s", head);
    for (int i = 0; i < levels; i++)
      text[k++] = '[';
    for (int i = 0; i < levels; i++)
      text[k++] = ']';
    text[k++] = '\n';
    CHECK(load_text("depth.yaml", text, (size_t)k, err, sizeof err) == TSG_ERR_INPUT);
    if (levels == 63)
      CHECK(strcmp(err, "4:14: error: description must be text, got a list of 1 item") == 0);
    else
      CHECK(strcmp(err, "4:77: error: nesting deeper than 64 levels") == 0);
  }
}

static void test_size_limit(void) {
  char path[512], err[1024], want[1024];
  snprintf(path, sizeof path, "%s/big.yaml", TMP_DIR);
  FILE *f = fopen(path, "wb");
  CHECK(f != NULL);
  if (!f) return;
  /* a sparse file one byte over 64 MiB: refused before it is read */
  CHECK(fseek(f, 64L * 1024 * 1024, SEEK_SET) == 0);
  CHECK(fputc(' ', f) == ' ');
  fclose(f);
  tsg_model *m = NULL;
  CHECK(tsg_model_load(path, &m, err, sizeof err) == TSG_ERR_TOO_LARGE);
  CHECK(m == NULL);
  snprintf(want, sizeof want,
           "%s: error: the file is too large (67108865 bytes; the limit is 64 MiB)", path);
  CHECK(strcmp(err, want) == 0);
  remove(path);
}

static void test_raw_bytes(void) {
  char err[512];
  static const char nul[] = "format: tsgflow/1\nnodes: [[0, 0, 0]]\0bars: []\n";
  CHECK(load_text("nul.yaml", nul, sizeof nul - 1, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strcmp(err, "2:19: error: NUL byte in the file (a model file is text)") == 0);
  /* a Latin-1 e-acute; the column counts the UTF-8 e-acute before it as one */
  static const char latin1[] = "format: tsgflow/1\nname: \xc3\xa9t\xe9\n";
  CHECK(load_text("latin1.yaml", latin1, sizeof latin1 - 1, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strcmp(err, "2:9: error: invalid UTF-8 byte 0xe9 (a model file is UTF-8 text)") == 0);
  /* a UTF-8 byte order mark is fine */
  static const char bom[] = "\xef\xbb\xbf"
                            "format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0]]\n"
                            "bars: [{nodes: [1, 2], mass: 1, diameter: 0.01}]\n";
  CHECK(load_text("bom.yaml", bom, sizeof bom - 1, err, sizeof err) == TSG_OK);
  /* YAML 1.2, not 1.1: 0o17 is octal, 017 decimal, 0x1F hex; 1_000 and yes are text */
  static const char ints[] = "format: tsgflow/1\nnodes: [[0, 0, 0], [0o17, 0x1F, 017]]\n"
                             "bars: [{nodes: [0x1, 0o2], mass: +1., diameter: .5e-1}]\n";
  tsg_model *m = NULL;
  CHECK(load_text_keep("ints.yaml", ints, sizeof ints - 1, err, sizeof err, &m) == TSG_OK);
  if (m) {
    CHECK(m->node_xyz[3] == 15 && m->node_xyz[4] == 31 && m->node_xyz[5] == 17);
    CHECK(m->bars[0].nodes[1] == 2 && m->bars[0].mass == 1 && m->bars[0].diameter == 0.05);
  }
  tsg_model_destroy(&m);
  static const char under[] = "format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0]]\n"
                              "bars: [{nodes: [1, 2], mass: 1_000, diameter: 0.01}]\n";
  CHECK(load_text("under.yaml", under, sizeof under - 1, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strcmp(err, "3:30: error: bar 1: mass must be a number, got '1_000'") == 0);
  /* CR LF and lone CR line breaks: the same model as with LF, errors at the same place */
  static const char lf[] = "format: tsgflow/1\nname: \"two\n\n  lines\"\nnodes: [[0, 0, 0],\n"
                           "  [1, 0, 0]]\nbars: [{nodes: [1, 2], mass: 1, diameter: 0.01}]\n";
  static const char crlf[] = "format: tsgflow/1\r\nname: \"two\r\n\r\n  lines\"\r\nnodes: "
                             "[[0, 0, 0],\r\n  [1, 0, 0]]\r\nbars: [{nodes: [1, 2], mass: 1, "
                             "diameter: 0.01}]\r\n";
  static const char cr[] = "format: tsgflow/1\rname: \"two\r\r  lines\"\rnodes: [[0, 0, 0],\r"
                           "  [1, 0, 0]]\rbars: [{nodes: [1, 2], mass: 1, diameter: 0.01}]\r";
  tsg_model *ml = NULL, *mc = NULL, *mr = NULL;
  CHECK(load_text_keep("lf.yaml", lf, sizeof lf - 1, err, sizeof err, &ml) == TSG_OK);
  CHECK(load_text_keep("crlf.yaml", crlf, sizeof crlf - 1, err, sizeof err, &mc) == TSG_OK);
  CHECK(load_text_keep("cr.yaml", cr, sizeof cr - 1, err, sizeof err, &mr) == TSG_OK);
  if (ml && mc && mr) {
    CHECK_OK(tsg_model_finalize(ml));
    CHECK_OK(tsg_model_finalize(mc));
    CHECK_OK(tsg_model_finalize(mr));
    check_same_model(ml, mc, "crlf");
    check_same_model(ml, mr, "cr");
  }
  tsg_model_destroy(&ml);
  tsg_model_destroy(&mc);
  tsg_model_destroy(&mr);
  static const char bad_crlf[] = "format: tsgflow/1\r\nnodes: [[0, 0, 0], [1, 0, 0]]\r\n"
                                 "bars: [{nodes: [1, 2], mass: 1_000, diameter: 0.01}]\r\n";
  CHECK(load_text("bad_crlf.yaml", bad_crlf, sizeof bad_crlf - 1, err, sizeof err) ==
        TSG_ERR_INPUT);
  CHECK(strcmp(err, "3:30: error: bar 1: mass must be a number, got '1_000'") == 0);
}

/* The complete models shown in docs/model-format.md (its yaml blocks that start with
   the format line) load: the documentation cannot drift from the loader. */
static void test_doc_examples(void) {
  FILE *f = fopen(TSG_SOURCE_DIR "/docs/model-format.md", "r");
  CHECK(f != NULL);
  if (!f) return;
  static char block[1 << 14];
  char line[512];
  size_t len = 0;
  int in = 0, found = 0;
  while (fgets(line, sizeof line, f)) {
    if (!in && !strcmp(line, "```yaml\n")) {
      in = 1, len = 0;
    } else if (in && !strncmp(line, "```", 3)) {
      in = 0;
      if (strncmp(block, "format: tsgflow/1", 17)) continue;
      char err[512];
      tsg_model *m = NULL;
      CHECK(load_text_keep("doc.yaml", block, len, err, sizeof err, &m) == TSG_OK);
      if (!m) fprintf(stderr, "docs/model-format.md example %d: %s\n", found + 1, err);
      if (m && found == 0) { /* the first one is features.yaml with other comments */
        tsg_model_info info;
        CHECK_OK(tsg_model_get_info(m, &info));
        CHECK(info.nodes == 6 && info.bars == 3 && info.strings == 4 && info.constraints == 3);
        CHECK(m->fluid.flow == TSG_FLOW_SHEAR && m->sim.method == TSG_METHOD_VERNER65);
      }
      tsg_model_destroy(&m);
      found++;
    } else if (in && len + strlen(line) < sizeof block) {
      memcpy(block + len, line, strlen(line) + 1);
      len += strlen(line);
    }
  }
  fclose(f);
  CHECK(found >= 2);
}

/* Numbers read the same under a locale whose decimal point is a comma (skipped when no
   such locale is installed). */
static void test_locale(void) {
  static const char *const names[] = {"de_DE.UTF-8", "de_DE.utf8",  "fr_FR.UTF-8",
                                      "fr_FR.utf8",  "nl_NL.UTF-8", "ru_RU.UTF-8"};
  const char *old = setlocale(LC_NUMERIC, NULL);
  char saved[64];
  snprintf(saved, sizeof saved, "%s", old ? old : "C");
  const char *got = NULL;
  for (size_t i = 0; i < sizeof names / sizeof names[0] && !got; i++)
    got = setlocale(LC_NUMERIC, names[i]);
  if (!got || localeconv()->decimal_point[0] != ',') {
    fprintf(stderr, "test_locale: skipped, no locale with a decimal comma is installed\n");
    setlocale(LC_NUMERIC, saved);
    return;
  }
  char err[512];
  tsg_model *m = NULL;
  CHECK(tsg_model_load(EXAMPLES "/prism.yaml", &m, err, sizeof err) == TSG_OK);
  if (m) CHECK(m->node_xyz[3] == -0.125 && m->bars[0].mass == 0.5 && m->fluid.viscosity == 1e-3);
  tsg_model_destroy(&m);
  CHECK(tsg_model_load(BAD_INPUT "/pin-distant.yaml", &m, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "1.41421 m apart") != NULL); /* messages keep the '.' too */
  CHECK(localeconv()->decimal_point[0] == ',');  /* and the caller's locale is restored */
  setlocale(LC_NUMERIC, saved);
}

/* ---- never crash: every prefix of two examples ------------------------------------- */

static void prefixes(const char *src, const char *name) {
  FILE *f = fopen(src, "rb");
  CHECK(f != NULL);
  if (!f) return;
  static char data[1 << 16];
  size_t len = fread(data, 1, sizeof data, f);
  fclose(f);
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", TMP_DIR, name);
  int ok = 0, failed = 0;
  for (size_t k = 0; k <= len; k++) {
    char err[1024];
    write_file(path, data, k);
    tsg_model *m = NULL;
    tsg_status st = tsg_model_load(path, &m, err, sizeof err);
    if (st == TSG_OK) {
      ok++;
      CHECK(m != NULL);
    } else {
      failed++;
      CHECK(st == TSG_ERR_INPUT && m == NULL);
      CHECK(strncmp(err, path, strlen(path)) == 0 && err[strlen(path)] == ':');
      CHECK(strstr(err, ": error: ") != NULL && strchr(err, '\n') == NULL);
    }
    tsg_model_destroy(&m);
  }
  remove(path);
  CHECK(ok >= 1 && failed >= 100); /* the whole file loads; most prefixes do not */
}

static void test_prefixes(void) {
  prefixes(EXAMPLES "/prism.yaml", "prefix.yaml");
  prefixes(EXAMPLES "/features.json", "prefix.json");
}

int main(void) {
  RUN(test_examples_load);
  RUN(test_bad_inputs);
  RUN(test_json_yaml_twins);
  RUN(test_features_fields);
  RUN(test_same_as_api);
  RUN(test_io_errors);
  RUN(test_depth_limit);
  RUN(test_size_limit);
  RUN(test_raw_bytes);
  RUN(test_doc_examples);
  RUN(test_locale);
  RUN(test_prefixes);
  return TSG_TEST_DONE();
}
