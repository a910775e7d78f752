/* Contracts of the simulation API (issue #9 §2, #11): checkpoint fingerprint and
 * validation, tsg_sim_set_state's velocity check, allocation-free rest-length changes,
 * the controller's call count and re-entry, tsg_sim_save's refusal of non-regular files,
 * bdf's up-front size refusal. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "integration/integrate_impl.h"
#include "tsg_test.h"
#include "tsgflow.h"

/* Allocation counting by interposing malloc & co. (glibc's __libc_* entry points); not
 * under AddressSanitizer, which owns malloc. */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define COUNT_ALLOCS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define COUNT_ALLOCS 0
#endif
#endif
#ifndef COUNT_ALLOCS
#if defined(__GLIBC__) || defined(__linux__)
#define COUNT_ALLOCS 1
#else
#define COUNT_ALLOCS 0
#endif
#endif

static long n_allocs = 0;
#if COUNT_ALLOCS
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
void *malloc(size_t n);
void *calloc(size_t a, size_t b);
void *realloc(void *p, size_t n);
void *malloc(size_t n) {
  n_allocs++;
  return __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
  n_allocs++;
  return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
  n_allocs++;
  return __libc_realloc(p, n);
}
#endif

#define PRISM TSG_SOURCE_DIR "/tests/cli/data/prism_water.yaml"

static tsg_model *load(const char *path) {
  tsg_model *m = NULL;
  char err[512];
  CHECK_OK(tsg_model_load(path, &m, err, sizeof err));
  return m;
}

static tsg_sim *sim_of(const tsg_model *m, const tsg_sim_options *o) {
  tsg_sim *s = NULL;
  char err[512];
  CHECK_OK(tsg_sim_create(m, o, &s, err, sizeof err));
  return s;
}

/* The prism with one change of a field the fingerprint reads (a finalised model's
 * private fields: what tsg_model_load would give for a file with that change). */
static tsg_model *prism_with(void (*edit)(tsg_model *)) {
  tsg_model *m = load(PRISM);
  if (m) edit(m);
  return m;
}

static void edit_cp(tsg_model *m) {
  m->fluid.c_pressure = 1.2;
}
static void edit_strip(tsg_model *m) {
  m->fluid.strip = 1;
}
static void edit_clamp(tsg_model *m) {
  m->ground.clamp = !m->ground.clamp;
}
static void edit_topology(tsg_model *m) {
  int t = m->s_node[0];
  m->s_node[0] = m->s_node[2];
  m->s_node[2] = t;
}
static void edit_flow(tsg_model *m) {
  m->fluid.flow = TSG_FLOW_SHEAR;
}

static void restore_names_the_field(void (*edit)(tsg_model *), const char *field) {
  tsg_model *a = load(PRISM), *b = prism_with(edit);
  tsg_sim *s = sim_of(a, NULL), *r = b ? sim_of(b, NULL) : NULL;
  if (!s || !r) return;
  CHECK_OK(tsg_sim_advance(s, 0.05));
  CHECK_OK(tsg_sim_save(s, "contracts.ckpt"));
  CHECK(tsg_sim_restore(r, "contracts.ckpt") == TSG_ERR_INPUT);
  if (!strstr(tsg_sim_error(r), field)) fprintf(stderr, "message: %s\n", tsg_sim_error(r));
  CHECK(strstr(tsg_sim_error(r), field) != NULL);
  CHECK(tsg_sim_time(r) == 0.0);
  remove("contracts.ckpt");
  tsg_sim_destroy(&s);
  tsg_sim_destroy(&r);
  tsg_model_destroy(&a);
  tsg_model_destroy(&b);
}

static void fingerprint_covers_the_model(void) {
  restore_names_the_field(edit_cp, "fluid.c_pressure");
  restore_names_the_field(edit_strip, "fluid.strip");
  restore_names_the_field(edit_clamp, "ground.clamp");
  restore_names_the_field(edit_topology, "strings.nodes");
  restore_names_the_field(edit_flow, "fluid.flow");
}

static void fingerprint_covers_the_options(void) {
  tsg_model *m = load(PRISM);
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  tsg_sim *s = sim_of(m, &o);
  o.rtol *= 2;
  tsg_sim *r = sim_of(m, &o);
  CHECK_OK(tsg_sim_advance(s, 0.02));
  CHECK_OK(tsg_sim_save(s, "contracts.ckpt"));
  CHECK(tsg_sim_restore(r, "contracts.ckpt") == TSG_ERR_INPUT);
  CHECK(strstr(tsg_sim_error(r), "simulation.rtol") != NULL);
  remove("contracts.ckpt");
  tsg_sim_destroy(&s);
  tsg_sim_destroy(&r);
  tsg_model_destroy(&m);
}

/* Damage one line of a saved checkpoint: replace the line starting with @p key. */
static void damage(const char *path, const char *key, const char *line) {
  FILE *f = fopen(path, "r");
  char buf[1 << 16];
  size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  if (f) fclose(f);
  buf[n] = 0;
  char *p = strstr(buf, key), *e = p ? strchr(p + 1, '\n') : NULL;
  CHECK(p && e);
  if (!p || !e) return;
  f = fopen(path, "w");
  fprintf(f, "%.*s%s%s", (int)(p - buf), buf, line, e);
  fclose(f);
}

static void damaged_checkpoints_change_nothing(void) {
  tsg_model *m = load(PRISM);
  tsg_sim *s = sim_of(m, NULL), *r = sim_of(m, NULL);
  CHECK_OK(tsg_sim_advance(s, 0.1));
  CHECK_OK(tsg_sim_advance(r, 0.03));
  double x0[18], x1[18];
  tsg_sim_get_state(r, x0, NULL);
  const char *bad_t[] = {"\nt nan", "\nt inf", "\nt -0x1p+0", "\nt 0x1p+1000", "\nt 1e300"};
  for (size_t k = 0; k < sizeof bad_t / sizeof bad_t[0]; k++) {
    CHECK_OK(tsg_sim_save(s, "contracts.ckpt"));
    damage("contracts.ckpt", "\nt ", bad_t[k]);
    CHECK(tsg_sim_restore(r, "contracts.ckpt") == TSG_ERR_INPUT);
  }
  /* one changed hex digit of the state: only the checksum sees it */
  CHECK_OK(tsg_sim_save(s, "contracts.ckpt"));
  FILE *f = fopen("contracts.ckpt", "r+");
  char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = 0;
  char *p = strstr(buf, "\nl0 ");
  p = p ? strstr(p + 4, "0x1.") : NULL;
  CHECK(p != NULL);
  if (p) {
    p[5] = p[5] == '3' ? '4' : '3';
    rewind(f);
    fwrite(buf, 1, n, f);
  }
  fclose(f);
  CHECK(tsg_sim_restore(r, "contracts.ckpt") == TSG_ERR_INPUT);
  CHECK(strstr(tsg_sim_error(r), "checksum") != NULL);
  CHECK(tsg_sim_restore(r, "no-such-checkpoint") == TSG_ERR_IO);
  /* and a good one restores (into a third simulation) */
  tsg_sim *g = sim_of(m, NULL);
  CHECK_OK(tsg_sim_save(s, "contracts.ckpt"));
  CHECK_OK(tsg_sim_restore(g, "contracts.ckpt"));
  CHECK(tsg_sim_time(g) == tsg_sim_time(s));
  tsg_stats sa, sb;
  tsg_sim_get_stats(s, &sa);
  tsg_sim_get_stats(g, &sb);
  CHECK(sa.steps == sb.steps && sa.rhs_evals == sb.rhs_evals && sa.events == sb.events);
  tsg_sim_destroy(&g);
  tsg_sim_get_state(r, x1, NULL);
  CHECK(memcmp(x0, x1, sizeof x0) == 0 && tsg_sim_time(r) == 0.03);
  CHECK_OK(tsg_sim_advance(r, 0.05)); /* still usable */
  remove("contracts.ckpt");
  tsg_sim_destroy(&s);
  tsg_sim_destroy(&r);
  tsg_model_destroy(&m);
}

/* A fixed-step run saved and resumed continues bit for bit, with the same counters. */
static void fixed_step_resume(void) {
  tsg_model *m = load(PRISM);
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  o.method = TSG_METHOD_RK4;
  o.fixed_step = 1e-3;
  tsg_sim *a = sim_of(m, &o), *b = sim_of(m, &o);
  for (int k = 0; k < 30; k++)
    CHECK_OK(tsg_sim_step(a, 1e-3));
  CHECK_OK(tsg_sim_save(a, "contracts.ckpt"));
  CHECK_OK(tsg_sim_restore(b, "contracts.ckpt"));
  for (int k = 0; k < 30; k++) {
    CHECK_OK(tsg_sim_step(a, 1e-3));
    CHECK_OK(tsg_sim_step(b, 1e-3));
  }
  double xa[18], xb[18];
  tsg_sim_get_state(a, xa, NULL);
  tsg_sim_get_state(b, xb, NULL);
  CHECK(memcmp(xa, xb, sizeof xa) == 0);
  tsg_stats sa, sb;
  tsg_sim_get_stats(a, &sa);
  tsg_sim_get_stats(b, &sb);
  CHECK(sa.steps == 60 && sb.steps == 60 && sa.rhs_evals == sb.rhs_evals);
  CHECK_NEAR(tsg_sim_time(a), 0.06, 1e-15);
  remove("contracts.ckpt");
  tsg_sim_destroy(&a);
  tsg_sim_destroy(&b);
  tsg_model_destroy(&m);
}

static void damaged_lines_are_named(void) {
  tsg_model *m = load(PRISM);
  tsg_sim *s = sim_of(m, NULL);
  CHECK_OK(tsg_sim_advance(s, 0.05));
  CHECK_OK(tsg_sim_save(s, "contracts.ckpt"));
  damage("contracts.ckpt", "\nt 0x", "\nt nan");
  CHECK(tsg_sim_restore(s, "contracts.ckpt") == TSG_ERR_INPUT);
  fprintf(stderr, "message: %s\n", tsg_sim_error(s));
  CHECK(strstr(tsg_sim_error(s), "contracts.ckpt:") != NULL);
  CHECK(strstr(tsg_sim_error(s), "not finite") != NULL);
  remove("contracts.ckpt");
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void save_refuses_non_regular_files(void) {
  tsg_model *m = load(PRISM);
  tsg_sim *s = sim_of(m, NULL);
  CHECK(tsg_sim_save(s, "/dev/null") == TSG_ERR_IO);
  struct stat st;
  CHECK(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));
  remove("contracts.link");
  remove("contracts.target");
  FILE *f = fopen("contracts.target", "w");
  fputs("precious\n", f);
  fclose(f);
  CHECK(symlink("contracts.target", "contracts.link") == 0);
  CHECK(tsg_sim_save(s, "contracts.link") == TSG_ERR_IO);
  char buf[32] = {0};
  f = fopen("contracts.target", "r");
  CHECK(f && fgets(buf, sizeof buf, f) && !strcmp(buf, "precious\n"));
  if (f) fclose(f);
  remove("contracts.link");
  remove("contracts.target");
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void set_state_refuses_stretching_velocities(void) {
  tsg_model *m = load(PRISM);
  tsg_sim *s = sim_of(m, NULL);
  double x[18], v[18] = {0};
  tsg_sim_get_state(s, x, NULL);
  v[3 * 4 + 2] = 0.1; /* node 5 (top of bar 2) moves up: along bar 2 */
  CHECK(tsg_sim_set_state(s, x, v) == TSG_ERR_ARG);
  CHECK(strstr(tsg_sim_error(s), "bar 2") != NULL);
  memset(v, 0, sizeof v);
  v[0] = 0.1; /* node 1 is fixed */
  CHECK(tsg_sim_set_state(s, x, v) == TSG_ERR_ARG);
  CHECK(strstr(tsg_sim_error(s), "node 1") != NULL);
  /* a velocity across bar 2 at its top is fine */
  memset(v, 0, sizeof v);
  double b[3] = {x[12] - x[3], x[13] - x[4], x[14] - x[5]}, c[3] = {-b[1], b[0], 0};
  for (int k = 0; k < 3; k++)
    v[12 + k] = 0.05 * c[k];
  CHECK_OK(tsg_sim_set_state(s, x, v));
  CHECK_OK(tsg_sim_advance(s, 0.1));
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void rest_lengths_cost_no_allocation(void) {
  tsg_model *m = load(PRISM);
  const tsg_method methods[] = {TSG_METHOD_DP45, TSG_METHOD_BDF, TSG_METHOD_RK4, TSG_METHOD_VERLET};
  const char *names[] = {"allocations for 20 changes: dp45", "... bdf", "... rk4", "... verlet"};
  for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++) {
    tsg_sim_options o;
    tsg_model_sim_options(m, &o);
    o.method = methods[k];
    o.fixed_step = 1e-3;
    tsg_sim *s = sim_of(m, &o);
    double l0[9];
    tsg_model_get_rest_lengths(m, l0);
    CHECK_OK(tsg_sim_advance(s, 0.01));
    long before = n_allocs;
    for (int tick = 1; tick <= 20; tick++) {
      l0[6] *= 1.0001;
      CHECK_OK(tsg_sim_set_rest_lengths(s, l0));
      CHECK_OK(tsg_sim_advance(s, 0.01 + 0.001 * tick));
    }
    long used = n_allocs - before;
    if (COUNT_ALLOCS) {
      MEASURE(names[k], used);
      CHECK(used == 0);
    }
    double got[9];
    tsg_sim_get_rest_lengths(s, got);
    CHECK(got[6] == l0[6]);
    tsg_sim_destroy(&s);
  }
  if (!COUNT_ALLOCS) fprintf(stderr, "note: allocation counting is off under a sanitizer\n");
  tsg_model_destroy(&m);
}

typedef struct {
  tsg_sim *self;
  long calls;
  tsg_status reentry[4];
  double base;
} ctl;

static int ctrl_fn(double t, const double *xyz, const double *vel, double *l0, void *user) {
  ctl *c = user;
  (void)xyz, (void)vel;
  c->calls++;
  if (c->self) {
    double ten[9], x[18];
    tsg_energy e;
    c->reentry[0] = tsg_sim_get_tensions(c->self, ten);
    c->reentry[1] = tsg_sim_advance(c->self, t + 1);
    c->reentry[2] = tsg_sim_get_energy(c->self, &e);
    c->reentry[3] = tsg_sim_get_state(c->self, x, NULL);
  }
  l0[6] = c->base * (1 + 1e-3 * t);
  return 0;
}

static void controller_once_per_rhs(void) {
  tsg_model *m = load(PRISM);
  tsg_sim *s = sim_of(m, NULL);
  double l0[9];
  tsg_model_get_rest_lengths(m, l0);
  ctl c = {NULL, 0, {0}, l0[6]};
  CHECK_OK(tsg_sim_set_controller(s, ctrl_fn, &c));
  tsg_stats st0;
  tsg_sim_get_stats(s, &st0);
  long c0 = c.calls, r0 = s->root_ctrl_calls;
  const int rows = 50;
  for (int k = 1; k <= rows; k++)
    CHECK_OK(tsg_sim_advance(s, 0.2 * k / rows));
  double ten[9], got[9];
  long before_get = c.calls;
  for (int k = 0; k < 10; k++)
    CHECK_OK(tsg_sim_get_tensions(s, ten));
  CHECK(c.calls == before_get); /* the getters never call it */
  tsg_stats st;
  tsg_sim_get_stats(s, &st);
  MEASURE("controller calls", c.calls - c0);
  MEASURE("rhs evaluations", st.rhs_evals - st0.rhs_evals);
  MEASURE("... of them by the event functions", s->root_ctrl_calls - r0);
  /* once per rhs, per output row and per evaluation of the event functions */
  CHECK(c.calls - c0 == (st.rhs_evals - st0.rhs_evals) + rows + (s->root_ctrl_calls - r0));
  CHECK_OK(tsg_sim_get_rest_lengths(s, got));
  CHECK_NEAR(got[6], l0[6] * (1 + 1e-3 * 0.2), 1e-15);
  /* re-entry is refused, not recursed into */
  c.self = s;
  CHECK_OK(tsg_sim_advance(s, 0.25));
  for (int k = 0; k < 4; k++)
    CHECK(c.reentry[k] == TSG_ERR_STATE);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

static void rows_cost_no_rhs(void) {
  tsg_model *m = load(PRISM);
  long rhs[2];
  for (int pass = 0; pass < 2; pass++) {
    tsg_sim *s = sim_of(m, NULL);
    int rows = pass ? 2000 : 10;
    double ten[9], x[18];
    tsg_energy e;
    for (int k = 1; k <= rows; k++) {
      CHECK_OK(tsg_sim_advance(s, 1.0 * k / rows));
      tsg_sim_get_state(s, x, NULL);
      tsg_sim_get_tensions(s, ten);
      tsg_sim_get_energy(s, &e);
    }
    tsg_stats st;
    tsg_sim_get_stats(s, &st);
    rhs[pass] = st.rhs_evals;
    CHECK(tsgi_sim_dense_fallbacks(s) == 0);
    tsg_sim_destroy(&s);
  }
  MEASURE("Ex. 1 1 s: rhs with 10 rows", rhs[0]);
  MEASURE("Ex. 1 1 s: rhs with 2000 rows", rhs[1]);
  CHECK(rhs[0] == rhs[1]);
  tsg_model_destroy(&m);
}

/* 700 free bars (nr = 4200): bdf without a dense Jacobian; the dense one refused. */
static void bdf_refused_up_front(void) {
  tsg_model *m = NULL;
  CHECK_OK(tsg_model_create(&m));
  for (int i = 0; i < 700; i++) {
    double a[3] = {i, 0, 0}, b[3] = {i, 0, 1};
    int ia, ib;
    tsg_model_add_node(m, a, &ia);
    tsg_model_add_node(m, b, &ib);
    tsg_bar_def bar = tsg_default_bar();
    bar.nodes[0] = ia, bar.nodes[1] = ib;
    tsg_model_add_bar(m, &bar);
  }
  CHECK_OK(tsg_model_finalize(m));
  tsg_sim_options o = tsg_default_sim_options();
  o.method = TSG_METHOD_BDF;
  tsg_sim *s = NULL;
  char err[512];
  /* 700 free bars: past the dense Jacobian's size, bdf takes the sparse preconditioner */
  CHECK_OK(tsg_sim_create(m, &o, &s, err, sizeof err));
  CHECK(s && s->stiff);
  tsg_sim_destroy(&s);
  /* the dense Jacobian of this model (2 x 8405^2 doubles, 1.13 GB) is refused up front */
  const int keep = tsgi_bdf_dense_max_ny;
  tsgi_bdf_dense_max_ny = 1 << 30;
  CHECK(tsg_sim_create(m, &o, &s, err, sizeof err) == TSG_ERR_TOO_LARGE);
  tsgi_bdf_dense_max_ny = keep;
  fprintf(stderr, "message: %s\n", err);
  CHECK(strstr(err, "GB") != NULL && s == NULL);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(fingerprint_covers_the_model);
  RUN(fingerprint_covers_the_options);
  RUN(damaged_checkpoints_change_nothing);
  RUN(damaged_lines_are_named);
  RUN(fixed_step_resume);
  RUN(save_refuses_non_regular_files);
  RUN(set_state_refuses_stretching_velocities);
  RUN(rest_lengths_cost_no_allocation);
  RUN(controller_once_per_rhs);
  RUN(rows_cost_no_rhs);
  RUN(bdf_refused_up_front);
  return TSG_TEST_DONE();
}
