/* The sparse LDLᵀ of the constrained solve (src/dynamics/sparse_ldl.c) against dense
 * arithmetic: random symmetric positive definite matrices on a scalar pattern and on a
 * 3×3-block pattern (the whole-node constraints' case) are solved to a residual below
 * 1e-13 of the right-hand side, refactorised with new values on the same analysis, and
 * singular or indefinite matrices are refused (test_solver_paths checks the sparse path
 * against LU and Π on every generator's models). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dynamics/sparse_ldl.h"
#include "tsg_test.h"

static unsigned rng = 12345u;
static double urand(void) {
  rng = rng * 1664525u + 1013904223u;
  return (double)(rng >> 8) / 16777216.0 * 2.0 - 1.0;
}

/* Dense symmetric A (n × n, row-major) with the pattern "i, j couple if |i − j| ≤ band,
 * or both are multiples of stride" (scalar), or of blocks coupling that way (bs 3). */
static int coupled(int i, int j, int band, int stride) {
  return abs(i - j) <= band || (i % stride == 0 && j % stride == 0);
}

/* Random SPD values on the pattern: diagonally dominant. */
static void fill_spd(double *A, int n, int bs, int band, int stride) {
  memset(A, 0, sizeof(double) * (size_t)n * (size_t)n);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < i; j++)
      if (coupled(i / bs, j / bs, band, stride)) A[i * n + j] = A[j * n + i] = urand();
  for (int i = 0; i < n; i++) {
    double s = 1.0;
    for (int j = 0; j < n; j++)
      s += i != j ? fabs(A[i * n + j]) : 0.0;
    A[i * n + i] = s;
  }
}

/* Upper-triangle pattern by columns, sorted. */
static void upper_pattern(int n, int bs, int band, int stride, int *Ap, int *Ai) {
  int nz = 0;
  for (int j = 0; j < n; j++) {
    Ap[j] = nz;
    for (int i = 0; i <= j; i++)
      if (coupled(i / bs, j / bs, band, stride)) Ai[nz++] = i;
  }
  Ap[n] = nz;
}

static double solve_residual(tsgi_ldl *f, const double *A, int n, const int *Ap, const int *Ai) {
  double *Sx = tsgi_ldl_values(f);
  for (int j = 0; j < n; j++)
    for (int p = Ap[j]; p < Ap[j + 1]; p++)
      Sx[tsgi_ldl_slot(f, Ai[p], j)] = A[Ai[p] * n + j];
  if (tsgi_ldl_factor(f)) return INFINITY;
  double *b = malloc(sizeof(double) * (size_t)n), *x = malloc(sizeof(double) * (size_t)n);
  double bn = 0, rn = 0;
  for (int i = 0; i < n; i++)
    x[i] = b[i] = urand();
  tsgi_ldl_solve(f, x);
  for (int i = 0; i < n; i++) {
    double r = -b[i];
    for (int j = 0; j < n; j++)
      r += A[i * n + j] * x[j];
    rn = fmax(rn, fabs(r));
    bn = fmax(bn, fabs(b[i]));
  }
  free(b);
  free(x);
  return rn / bn;
}

static void check_pattern(const char *name, int n, int bs, int band, int stride) {
  int *Ap = malloc(sizeof(int) * ((size_t)n + 1)),
      *Ai = malloc(sizeof(int) * (size_t)n * (size_t)n);
  double *A = malloc(sizeof(double) * (size_t)n * (size_t)n);
  upper_pattern(n, bs, band, stride, Ap, Ai);
  tsgi_ldl *f = NULL;
  CHECK_OK(tsgi_ldl_analyze(n, Ap, Ai, &f));
  for (int trial = 0; f && trial < 3; trial++) { /* new values, same analysis */
    fill_spd(A, n, bs, band, stride);
    double res = solve_residual(f, A, n, Ap, Ai);
    char buf[128];
    snprintf(buf, sizeof buf, "%s, trial %d: max residual / max |b|", name, trial);
    MEASURE(buf, res);
    CHECK(res < 1e-13);
  }
  if (f) MEASURE("entries of L", (double)tsgi_ldl_factor_nnz(f));
  if (f && n > 3 * bs * (band + 1) && (n - 1) % stride) /* outside the pattern: no slot */
    CHECK(tsgi_ldl_slot(f, 0, n - 1) == -1);
  tsgi_ldl_destroy(&f);
  free(Ap);
  free(Ai);
  free(A);
}

static void test_scalar_pattern(void) {
  check_pattern("scalar n=1", 1, 1, 0, 1000);
  check_pattern("scalar n=40 band 2 stride 7", 40, 1, 2, 7);
  check_pattern("scalar n=41 band 1 stride 5", 41, 1, 1, 5); /* not a multiple of 3 */
}

static void test_block_pattern(void) {
  check_pattern("blocks n=3", 3, 3, 0, 1000);
  check_pattern("blocks n=60 band 1 stride 4", 60, 3, 1, 4);
  check_pattern("blocks n=90 band 2 stride 6", 90, 3, 2, 6);
}

/* Singular (rank-deficient) and indefinite matrices are refused, scalar and blocks. */
static void test_refusals(void) {
  for (int bs = 1; bs <= 3; bs += 2) {
    const int n = 6;
    int Ap[7], Ai[36];
    upper_pattern(n, bs, 5, 1000, Ap, Ai); /* dense */
    double A[36], v[6] = {1, 2, -1, 0.5, 3, -2}, w[6] = {0, 1, 1, -1, 2, 1};
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++)
        A[i * n + j] = v[i] * v[j] + w[i] * w[j]; /* rank 2 */
    tsgi_ldl *f = NULL;
    CHECK_OK(tsgi_ldl_analyze(n, Ap, Ai, &f));
    if (!f) continue;
    CHECK(!isfinite(solve_residual(f, A, n, Ap, Ai)));
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++)
        A[i * n + j] = (i == j) * (i == 4 ? -1.0 : 1.0); /* indefinite */
    CHECK(!isfinite(solve_residual(f, A, n, Ap, Ai)));
    for (int i = 0; i < n; i++)
      A[i * n + i] = 1.0; /* and a good one again on the same analysis */
    CHECK(solve_residual(f, A, n, Ap, Ai) < 1e-15);
    tsgi_ldl_destroy(&f);
  }
}

int main(void) {
  RUN(test_scalar_pattern);
  RUN(test_block_pattern);
  RUN(test_refusals);
  return TSG_TEST_DONE();
}
