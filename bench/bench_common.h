/* Shared helpers of the benchmarks: clocks, medians, peak memory, and the benchmark
 * models built from the generators of src/model/generators.h.
 *
 * Models (kind names as on the command line):
 *   tower1  class-1 tower of 3-bar prisms joined by strings, nothing fixed: no
 *           constraints, the per-bar closed form;
 *   tower2  class-2 tower of 3-bar stages sharing nodes (every interior node pins two
 *           bars), bottom nodes fixed: 3 constraint rows per bar, the sparse path;
 *   grid    a square-ish net of 3-bar prisms side by side joined by strings, every
 *           prism's bottom nodes fixed (class 1; the Schur complement is block diagonal).
 * All in water (ρ 1000 kg/m³, µ 1e-3 Pa·s), no gravity, the generators' self-stress, and
 * a deterministic pseudo-random constant load of up to LOAD_N newtons per component on
 * every node, so that every string and every bar moves from t = 0. */
#ifndef TSG_BENCH_COMMON_H
#define TSG_BENCH_COMMON_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "model/generators.h"
#include "model/model_impl.h"
#include "tsgflow.h"

#define LOAD_N 0.5

static inline double bench_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU time of the calling thread, s: what the code costs, whatever else the machine runs. */
static inline double bench_cpu(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int bench_cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Median of v[0..n-1] (sorts v). */
static inline double bench_median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Peak resident set size of this process so far, MB. */
static inline double bench_maxrss_mb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_maxrss / 1024.0; /* Linux: kilobytes */
}

/* Deterministic uniform number in [-1, 1] from an integer (a hash, no state). */
static inline double bench_hash_unit(unsigned k) {
  k ^= k >> 16;
  k *= 0x7feb352dU;
  k ^= k >> 15;
  k *= 0x846ca68bU;
  k ^= k >> 16;
  return 2.0 * ((double)k / 4294967295.0) - 1.0;
}

/* Largest divisor of n not above √n. */
static inline int bench_divisor(int n) {
  int best = 1;
  for (int k = 1; (long)k * k <= n; k++)
    if (n % k == 0) best = k;
  return best;
}

/* The benchmark model KIND with about BARS bars (a multiple of 3), not finalised.
 * @p water: 0 for vacuum. Returns NULL (and prints why) on failure. */
static inline tsg_model *bench_model(const char *kind, int bars, int water) {
  tsg_model *m = NULL;
  char err[256] = "";
  tsg_status st = TSG_ERR_ARG;
  if (bars < 3) bars = 3;
  if (!strcmp(kind, "tower1") || !strcmp(kind, "tower2")) {
    tsg_tower_def p = tsg_default_tower();
    p.common.water = water;
    p.stages = bars / 3;
    p.klass = kind[5] == '1' ? 1 : 2;
    p.fix_bottom = p.klass == 2;
    st = tsg_generate_tower(&p, &m, err, sizeof err);
  } else if (!strcmp(kind, "grid")) {
    tsg_grid_def p = tsg_default_grid();
    p.common.water = water;
    int prisms = bars / 3;
    p.nx = bench_divisor(prisms);
    p.ny = prisms / p.nx;
    p.fix_bottom = 1;
    st = tsg_generate_grid(&p, &m, err, sizeof err);
  } else if (!strcmp(kind, "prism")) {
    tsg_prism_def p = tsg_default_prism();
    p.common.water = water;
    p.fix_bottom = 1;
    st = tsg_generate_prism(&p, &m, err, sizeof err);
  } else {
    snprintf(err, sizeof err, "unknown model kind '%s' (tower1, tower2, grid, prism)", kind);
  }
  if (st || !m) {
    fprintf(stderr, "bench: cannot build %s with %d bars: %s\n", kind, bars, err);
    tsg_model_destroy(&m);
    return NULL;
  }
  return m;
}

/* Add the pseudo-random loads on every node of @p m (before finalisation). */
static inline void bench_add_loads(tsg_model *m) {
  for (int k = 1; k <= m->n_nodes; k++) {
    double f[3];
    for (int c = 0; c < 3; c++)
      f[c] = LOAD_N * bench_hash_unit(3u * (unsigned)k + (unsigned)c);
    tsg_model_add_load(m, k, f);
  }
}

/* Simulate @p m with options @p o to each of the @p nt times t[k] and store the positions
 * of the 1-based nodes node_lo..node_hi at those times in out (nt × 3 × count). Returns
 * the wall time in seconds (< 0 on failure, with the reason on stderr); *steps may be
 * NULL. */
static inline double bench_trajectory(const tsg_model *m, const tsg_sim_options *o, const double *t,
                                      int nt, int node_lo, int node_hi, double *out, long *steps) {
  tsg_sim *s = NULL;
  char err[512];
  double *x = malloc(sizeof(double) * 3 * (size_t)m->n_nodes);
  if (!x) return -1;
  double w0 = bench_now();
  if (tsg_sim_create(m, o, &s, err, sizeof err)) {
    fprintf(stderr, "bench: %s\n", err);
    free(x);
    return -1;
  }
  const int cnt = node_hi - node_lo + 1;
  for (int k = 0; k < nt; k++) {
    if (tsg_sim_advance(s, t[k])) {
      fprintf(stderr, "bench: %s\n", tsg_sim_error(s));
      tsg_sim_destroy(&s);
      free(x);
      return -1;
    }
    tsg_sim_get_state(s, x, NULL);
    memcpy(out + (size_t)k * 3 * (size_t)cnt, x + 3 * (node_lo - 1),
           sizeof(double) * 3 * (size_t)cnt);
  }
  double wall = bench_now() - w0;
  if (steps) {
    tsg_stats st;
    tsg_sim_get_stats(s, &st);
    *steps = st.steps;
  }
  tsg_sim_destroy(&s);
  free(x);
  return wall;
}

/* Largest distance (m) between two trajectories of @p npts points each. */
static inline double bench_max_dist(const double *a, const double *b, long npts) {
  double e = 0;
  for (long k = 0; k < npts; k++) {
    double d0 = a[3 * k] - b[3 * k], d1 = a[3 * k + 1] - b[3 * k + 1],
           d2 = a[3 * k + 2] - b[3 * k + 2];
    e = fmax(e, sqrt(d0 * d0 + d1 * d1 + d2 * d2));
  }
  return e;
}

#endif
