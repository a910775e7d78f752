/* Outputs (src/output/): quantities against analytic values, CSV and HDF5 of one run
 * agreeing to the last printed digit, member selection, resume and the options of a
 * model. */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tsg_test.h"
#include "tsgflow.h"

static void make_dir(const char *d) {
  mkdir(d, 0777);
}

/* A bar of mass m hanging from a fixed node under gravity g: the bar carries tension
   m g / 2 on average (compression −m g / 2); the constraint holds the weight. */
static tsg_model *hanging_bar(double m, double g, double L) {
  tsg_model *mod = NULL;
  tsg_model_create(&mod);
  double a[3] = {0, 0, 0}, b[3] = {0, 0, -L}, gv[3] = {0, 0, -g};
  tsg_model_add_node(mod, a, NULL);
  tsg_model_add_node(mod, b, NULL);
  tsg_bar_def bar = tsg_default_bar();
  bar.nodes[0] = 1, bar.nodes[1] = 2, bar.mass = m;
  tsg_model_add_bar(mod, &bar);
  tsg_constraint_def c = tsg_default_constraint();
  c.kind = TSG_FIX, c.nodes[0] = 1;
  tsg_model_add_constraint(mod, &c);
  tsg_model_set_gravity(mod, gv);
  tsg_model_finalize(mod);
  return mod;
}

static FILE *open_in(const char *dir, const char *name) {
  char p[512];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return fopen(p, "r");
}

static void test_hanging_bar_forces(void) {
  const double m = 2.0, g = 9.81;
  tsg_model *mod = hanging_bar(m, g, 1.5);
  tsg_sim *sim = NULL;
  CHECK_OK(tsg_sim_create(mod, NULL, &sim, NULL, 0));
  tsg_output_options o = tsg_default_output_options();
  o.format = TSG_FORMAT_CSV;
  o.quantities = TSG_Q_BAR_FORCES | TSG_Q_CONSTRAINT_FORCES | TSG_Q_ENERGY;
  make_dir("out_hanging");
  tsg_output *w = NULL;
  CHECK_OK(tsg_output_open(mod, &o, "out_hanging", NULL, &w, NULL, 0));
  CHECK_OK(tsg_output_write(w, sim));
  CHECK_OK(tsg_output_close(&w));
  FILE *f = open_in("out_hanging", "bar_forces.csv");
  CHECK(f != NULL);
  if (!f) return;
  char head[64];
  double t = -1, c = 0;
  CHECK(fscanf(f, "%63s %lf,%lf", head, &t, &c) == 3);
  fclose(f);
  CHECK(!strcmp(head, "t,b1"));
  CHECK_NEAR(t, 0.0, 0.0);
  CHECK_NEAR(c, -m * g / 2, 1e-12);
  /* constraint forces: the three rows of the fixed node hold the weight (z row: m g) */
  f = open_in("out_hanging", "constraint_forces.csv");
  double tc[3] = {0, 0, 0};
  CHECK(f && fscanf(f, "%63s %lf,%lf,%lf,%lf", head, &t, tc, tc + 1, tc + 2) == 5);
  if (f) fclose(f);
  CHECK(!strcmp(head, "t,c1,c2,c3"));
  CHECK_NEAR(fabs(tc[2]), m * g, 1e-9);
  CHECK_NEAR(tc[0], 0.0, 1e-12);
  f = open_in("out_hanging", "energy.csv");
  char eh[256] = "";
  CHECK(f && fgets(eh, sizeof eh, f));
  if (f) fclose(f);
  CHECK(!strcmp(eh, "t,kinetic,strings,gravity,ground,loads,total,work_damping,work_fluid,"
                    "work_ground,work_friction\n"));
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&mod);
}

static tsg_model *prism(void) {
  tsg_model *m = NULL;
  char err[512] = "";
  tsg_status st =
      tsg_model_load(TSG_SOURCE_DIR "/tests/cli/data/prism_water.yaml", &m, err, sizeof err);
  if (st) fprintf(stderr, "%s\n", err);
  return m;
}

/* Run 0.2 s with rows every 0.02 s into two directories, CSV and HDF5. */
static void run_both(tsg_model *m, const tsg_output_options *base) {
  tsg_sim_options so;
  tsg_model_sim_options(m, &so);
  so.t_end = 0.2;
  tsg_sim *sim = NULL;
  CHECK_OK(tsg_sim_create(m, &so, &sim, NULL, 0));
  tsg_output_options oc = *base, oh = *base;
  oc.format = TSG_FORMAT_CSV;
  oh.format = TSG_FORMAT_HDF5;
  make_dir("out_csv");
  make_dir("out_h5");
  tsg_output *wc = NULL, *wh = NULL;
  tsg_output_meta meta = {"format: tsgflow/1\n", "method dp45\n", -1};
  CHECK_OK(tsg_output_open(m, &oc, "out_csv", &meta, &wc, NULL, 0));
  CHECK_OK(tsg_output_open(m, &oh, "out_h5", &meta, &wh, NULL, 0));
  for (int k = 0; k <= 10; k++) {
    CHECK_OK(tsg_sim_advance(sim, k * 0.02));
    CHECK_OK(tsg_output_write(wc, sim));
    CHECK_OK(tsg_output_write(wh, sim));
  }
  CHECK(tsg_output_rows(wh) == 11);
  CHECK_OK(tsg_output_close(&wc));
  CHECK_OK(tsg_output_close(&wh));
  tsg_sim_destroy(&sim);
}

static void test_csv_and_hdf5_agree(void) {
  tsg_model *m = prism();
  CHECK(m != NULL);
  if (!m) return;
  tsg_output_options o = tsg_default_output_options();
  o.quantities = TSG_Q_ALL;
  run_both(m, &o);
  tsg_results a, b;
  char err[512] = "";
  CHECK_OK(tsg_results_read("out_csv", &a, err, sizeof err));
  CHECK_OK(tsg_results_read("out_h5", &b, err, sizeof err));
  CHECK(a.rows == 11 && b.rows == 11 && a.nodes == 6 && b.nodes == 6);
  CHECK(a.strings == 9 && b.strings == 9);
  int same = a.rows == b.rows && a.nodes == b.nodes && a.vel && b.vel;
  for (int k = 0; same && k < a.rows * a.nodes * 3; k++)
    same = a.xyz[k] == b.xyz[k] && a.vel[k] == b.vel[k];
  for (int k = 0; same && k < a.rows; k++)
    same = a.t[k] == b.t[k];
  for (int k = 0; same && k < a.rows * a.strings; k++)
    same = a.tension[k] == b.tension[k];
  CHECK(same); /* %.17g reads back to the same double */
  /* the prism swings: its first and last rows differ */
  CHECK(a.rows == 11 && a.xyz[3 * 3 + 0] != a.xyz[10 * 18 + 3 * 3 + 0]);
  tsg_results_free(&a);
  tsg_results_free(&b);
  tsg_model_destroy(&m);
}

/* The HDF5 layout: datasets, their shapes, the units and the root attributes. */
static void test_hdf5_layout(void) {
  hid_t f = H5Fopen("out_h5/results.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(f >= 0);
  if (f < 0) return;
  const struct {
    const char *path;
    int rank;
    hsize_t d1, d2;
  } want[] = {{"/time", 1, 0, 0},
              {"/nodes/position", 3, 6, 3},
              {"/nodes/velocity", 3, 6, 3},
              {"/strings/tension", 2, 9, 0},
              {"/bars/force", 2, 3, 0},
              {"/bars/fluid_force", 3, 3, 3},
              {"/energy/total", 1, 0, 0},
              {"/energy/work_fluid", 1, 0, 0},
              {"/constraints/force", 2, 9, 0},
              {"/nodes/contact_force", 2, 6, 0}};
  for (size_t i = 0; i < sizeof want / sizeof *want; i++) {
    hid_t ds = H5Dopen2(f, want[i].path, H5P_DEFAULT);
    CHECK(ds >= 0);
    if (ds < 0) {
      fprintf(stderr, "missing %s\n", want[i].path);
      continue;
    }
    hid_t sp = H5Dget_space(ds);
    hsize_t d[3] = {0, 0, 0};
    CHECK(H5Sget_simple_extent_ndims(sp) == want[i].rank);
    H5Sget_simple_extent_dims(sp, d, NULL);
    CHECK(d[0] == 11);
    if (want[i].rank > 1) CHECK(d[1] == want[i].d1);
    if (want[i].rank > 2) CHECK(d[2] == want[i].d2);
    CHECK(H5Aexists(ds, "units") > 0);
    H5Sclose(sp);
    H5Dclose(ds);
  }
  CHECK(H5Aexists(f, "model") > 0 && H5Aexists(f, "tsgflow_version") > 0);
  CHECK(H5Aexists(f, "options") > 0 && H5Aexists(f, "units") > 0);
  H5Fclose(f);
}

/* Selected members only, with their numbers in the header; bad numbers are refused. */
static void test_selection(void) {
  tsg_model *m = prism();
  if (!m) return;
  int nodes[] = {4, 6}, strings[] = {9};
  tsg_output_options o = tsg_default_output_options();
  o.format = TSG_FORMAT_CSV;
  o.quantities = TSG_Q_POSITIONS | TSG_Q_TENSIONS;
  o.nodes = nodes, o.n_nodes = 2, o.strings = strings, o.n_strings = 1;
  CHECK(tsg_output_columns(m, &o) == 7);
  make_dir("out_sel");
  tsg_sim *sim = NULL;
  CHECK_OK(tsg_sim_create(m, NULL, &sim, NULL, 0));
  tsg_output *w = NULL;
  CHECK_OK(tsg_output_open(m, &o, "out_sel", NULL, &w, NULL, 0));
  CHECK_OK(tsg_output_write(w, sim));
  CHECK_OK(tsg_output_close(&w));
  char line[512] = "";
  FILE *f = open_in("out_sel", "trajectory.csv");
  CHECK(f && fgets(line, sizeof line, f));
  if (f) fclose(f);
  CHECK(!strcmp(line, "t,n4_x,n4_y,n4_z,n6_x,n6_y,n6_z\n"));
  f = open_in("out_sel", "tensions.csv");
  CHECK(f && fgets(line, sizeof line, f));
  if (f) fclose(f);
  CHECK(!strcmp(line, "t,s9\n"));
  int bad[] = {7};
  o.nodes = bad, o.n_nodes = 1;
  char err[256] = "";
  CHECK(tsg_output_open(m, &o, "out_sel", NULL, &w, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "node 7 does not exist") != NULL);
  CHECK(tsg_model_set_output_options(m, &o) == TSG_ERR_INPUT);
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&m);
}

static void test_names_and_auto_format(void) {
  unsigned q = 0;
  char err[256] = "";
  CHECK_OK(tsg_quantities_parse("positions,tensions,energy", &q, err, sizeof err));
  CHECK(q == (TSG_Q_POSITIONS | TSG_Q_TENSIONS | TSG_Q_ENERGY));
  CHECK(tsg_quantities_parse("positions,tension", &q, err, sizeof err) == TSG_ERR_INPUT);
  CHECK(strstr(err, "'tension'") != NULL);
  for (unsigned b = 1; b & TSG_Q_ALL; b <<= 1) {
    unsigned back = 0;
    CHECK(tsg_quantity_name(b) && !tsg_quantities_parse(tsg_quantity_name(b), &back, NULL, 0));
    CHECK(back == b);
  }
  tsg_model *m = prism();
  if (!m) return;
  tsg_output_options o;
  CHECK_OK(tsg_model_output_options(m, &o));
  CHECK(o.format == TSG_FORMAT_AUTO && o.quantities == TSG_Q_DEFAULT && o.dt == 0.01);
  CHECK(tsg_output_resolve_format(m, &o) == TSG_FORMAT_CSV); /* 37 columns */
  o.quantities = TSG_Q_POSITIONS;
  CHECK(tsg_output_columns(m, &o) == 19);
  tsg_model_destroy(&m);
  /* 167 nodes: 1 + 6 × 167 = 1003 columns, above the limit */
  tsg_model *big = NULL;
  tsg_model_create(&big);
  for (int i = 0; i < 167; i++) {
    double x[3] = {i, 0, 0};
    tsg_model_add_node(big, x, NULL);
  }
  o = tsg_default_output_options();
  CHECK(tsg_output_resolve_format(big, &o) == TSG_FORMAT_HDF5);
  o.format = TSG_FORMAT_CSV;
  CHECK(tsg_output_resolve_format(big, &o) == TSG_FORMAT_CSV);
  tsg_model_destroy(&big);
}

/* Resume keeps the first rows of every file and appends after them. */
static void test_resume_keeps_rows(void) {
  tsg_model *m = prism();
  if (!m) return;
  tsg_output_options o = tsg_default_output_options();
  o.quantities = TSG_Q_POSITIONS | TSG_Q_ENERGY;
  for (int fmt = 1; fmt <= 2; fmt++) {
    o.format = (tsg_output_format)fmt;
    const char *dir = fmt == 1 ? "out_res_csv" : "out_res_h5";
    make_dir(dir);
    tsg_sim *sim = NULL;
    CHECK_OK(tsg_sim_create(m, NULL, &sim, NULL, 0));
    tsg_output *w = NULL;
    CHECK_OK(tsg_output_open(m, &o, dir, NULL, &w, NULL, 0));
    for (int k = 0; k < 5; k++) {
      CHECK_OK(tsg_sim_advance(sim, 0.01 * k));
      CHECK_OK(tsg_output_write(w, sim));
    }
    tsg_output_close(&w);
    tsg_output_meta meta = {NULL, NULL, 3};
    CHECK_OK(tsg_output_open(m, &o, dir, &meta, &w, NULL, 0));
    CHECK(tsg_output_rows(w) == 3);
    CHECK_OK(tsg_output_write(w, sim)); /* t = 0.04 again as row 4 */
    tsg_output_close(&w);
    tsg_results r;
    CHECK_OK(tsg_results_read(dir, &r, NULL, 0));
    CHECK(r.rows == 4);
    if (r.rows == 4) CHECK_NEAR(r.t[3], 0.04, 1e-15);
    tsg_results_free(&r);
    meta.keep_rows = 10;
    CHECK(tsg_output_open(m, &o, dir, &meta, &w, NULL, 0) == TSG_ERR_IO);
    tsg_sim_destroy(&sim);
  }
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(test_hanging_bar_forces);
  RUN(test_csv_and_hdf5_agree);
  RUN(test_hdf5_layout);
  RUN(test_selection);
  RUN(test_names_and_auto_format);
  RUN(test_resume_keeps_rows);
  return TSG_TEST_DONE();
}
