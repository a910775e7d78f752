/* bdf against dp45 on stiff towers (issue 12 item 4; docs/numerics.md §4.6).
 *
 *   bench_stiff [--bars N] [--kind tower2|tower1] [--k K] [--c C] [--t-end T]
 *               [--rtol R] [--atol A] [--method dp45|bdf|auto] [--dense|--sparse] [--ref RTOL]
 *               [--load F]
 *
 * Builds the benchmark tower of bench_common.h (in water, the pseudo-random loads of up
 * to --load N per component switched on at t = 0) with every string's stiffness K and
 * damping C, runs it to T with the method and prints one line: CPU time, steps, right-
 * hand sides, bdf's Jacobians (colours, pattern) and linear iterations, peak memory, and
 * with --ref the largest node-position difference at T against dp45 at rtol RTOL.
 * --dense forces bdf's dense difference-quotient Jacobian (the path before the sparse
 * preconditioner) whatever the size, --sparse the sparse preconditioner. One configuration per
 * process, so that the peak memory is that configuration's. Without arguments: the 300-bar tower, k
 * = 1e6 N/m, c = 10 N·s/m, 0.01 s, bdf. */
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>

#include "bench_common.h"
#include "integration/integrate_impl.h"

typedef struct {
  int bars;
  const char *kind;
  double k, c, t_end, rtol, atol, ref, load;
  const char *method;
  int dense;
} args;

static int parse(int argc, char **argv, args *a) {
  *a = (args){300, "tower2", 1e6, 10, 0.01, 1e-6, 1e-9, 0, LOAD_N, "bdf", 0};
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(o, "--dense") || !strcmp(o, "--sparse")) {
      a->dense = o[2] == 'd' ? 1 : -1;
      continue;
    }
    if (!v) return -1;
    i++;
    if (!strcmp(o, "--bars"))
      a->bars = atoi(v);
    else if (!strcmp(o, "--kind"))
      a->kind = v;
    else if (!strcmp(o, "--k"))
      a->k = atof(v);
    else if (!strcmp(o, "--c"))
      a->c = atof(v);
    else if (!strcmp(o, "--t-end"))
      a->t_end = atof(v);
    else if (!strcmp(o, "--rtol"))
      a->rtol = atof(v);
    else if (!strcmp(o, "--atol"))
      a->atol = atof(v);
    else if (!strcmp(o, "--ref"))
      a->ref = atof(v);
    else if (!strcmp(o, "--load"))
      a->load = atof(v);
    else if (!strcmp(o, "--method"))
      a->method = v;
    else
      return -1;
  }
  return 0;
}

static tsg_model *build(const args *a) {
  tsg_model *m = bench_model(a->kind, a->bars, 1);
  if (!m) return NULL;
  for (int s = 0; s < m->n_strings; s++) { /* the generator's prestress, new k and damping */
    m->strings[s].stiffness = a->k;
    m->strings[s].damping = a->c;
  }
  for (int k = 1; k <= m->n_nodes; k++) {
    double f[3];
    for (int c = 0; c < 3; c++)
      f[c] = a->load * bench_hash_unit(3u * (unsigned)k + (unsigned)c);
    tsg_model_add_load(m, k, f);
  }
  if (tsg_model_finalize(m)) {
    fprintf(stderr, "bench_stiff: %s\n", tsg_model_error(m));
    tsg_model_destroy(&m);
  }
  return m;
}

/* Run to t_end; node positions at t_end into x (3 n_nodes). */
static int run(const tsg_model *m, const tsg_sim_options *o, double *x, double *cpu, tsg_stats *st,
               long *lin, long *jacs, int *colors, long *nnz) {
  tsg_sim *s = NULL;
  char err[512];
  double c0 = bench_cpu();
  if (tsg_sim_create(m, o, &s, err, sizeof err)) {
    printf("refused: %s\n", err);
    return -1;
  }
  int rc = tsg_sim_advance(s, o->t_end);
  *cpu = bench_cpu() - c0;
  if (rc) printf("failed: %s\n", tsg_sim_error(s));
  tsg_sim_get_state(s, x, NULL);
  tsg_sim_get_stats(s, st);
  *lin = 0;
  if (s->mem && s->o.method == TSG_METHOD_BDF) CVodeGetNumLinIters(s->mem, lin);
  *jacs = s->stiff ? tsgi_stiff_jac_evals(s->stiff) : -1;
  *colors = s->stiff ? tsgi_stiff_colors(s->stiff) : 0;
  *nnz = s->stiff ? tsgi_stiff_nnz(s->stiff) : 0;
  tsg_sim_destroy(&s);
  return rc;
}

int main(int argc, char **argv) {
  args a;
  if (parse(argc, argv, &a)) {
    fprintf(stderr, "usage: see the comment at the top of bench/bench_stiff.c\n");
    return 2;
  }
  tsg_model *m = build(&a);
  if (!m) return 1;
  tsg_sim_options o = tsg_default_sim_options();
  o.t_end = a.t_end;
  o.rtol = a.rtol;
  o.atol = a.atol;
  if (tsg_method_from_name(a.method, &o.method)) {
    fprintf(stderr, "bench_stiff: unknown method %s\n", a.method);
    return 2;
  }
  const char *picked = "";
  if (o.method == TSG_METHOD_AUTO)
    picked = tsgi_auto_method(m, &o) == TSG_METHOD_BDF ? " (auto: bdf)" : " (auto: dp45)";
  if (a.dense) tsgi_bdf_dense_max_ny = a.dense > 0 ? 1 << 30 : 0;
  double *x = malloc(sizeof(double) * 3 * (size_t)m->n_nodes);
  double *xr = malloc(sizeof(double) * 3 * (size_t)m->n_nodes);
  double cpu = 0;
  tsg_stats st;
  long lin = 0, jacs = 0, nnz = 0;
  int colors = 0;
  int rc = run(m, &o, x, &cpu, &st, &lin, &jacs, &colors, &nnz);
  if (rc >= 0) {
    printf("%s %d bars (nr %d) k %g c %g t_end %g rtol %g: %s%s%s: cpu %.3f s, %ld steps, "
           "%ld rhs",
           a.kind, m->nb, m->nr, a.k, a.c, a.t_end, a.rtol, a.method, picked,
           a.dense > 0   ? " dense"
           : a.dense < 0 ? " sparse"
                         : "",
           cpu, st.steps, st.rhs_evals);
    if (jacs >= 0)
      printf(", %ld jacobians (%d colours, %ld nnz), %ld lin iters", jacs, colors, nnz, lin);
    printf(", peak %.0f MB", bench_maxrss_mb());
    if (a.ref > 0) {
      tsg_sim_options r = o;
      r.method = TSG_METHOD_DP45;
      r.rtol = a.ref;
      r.atol = a.atol * a.ref / a.rtol;
      double c2;
      tsg_stats s2;
      long l2, j2, n2;
      int k2;
      if (run(m, &r, xr, &c2, &s2, &l2, &j2, &k2, &n2) == 0)
        printf(", error %.2e m against dp45 rtol %g", bench_max_dist(x, xr, m->n_nodes), a.ref);
    }
    printf("\n");
  }
  free(x);
  free(xr);
  tsg_model_destroy(&m);
  return rc ? 1 : 0;
}
