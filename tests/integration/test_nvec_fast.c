/* The optimised serial vector operations (src/integration/nvec_fast.c) give SUNDIALS'
 * results bit for bit: each operation on random vectors (lengths 0-41, odd and even),
 * with the coefficients N_VLinearSum treats apart (1, -1, a = b, a = -b, 0) and with
 * the output vector among the inputs, against a plain N_VNew_Serial vector, whose
 * N_VLinearCombination is SUNDIALS' generic one (N_VScale, then N_VLinearSum per term). */
#include "tsg_test.h"

#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdint.h>
#include <string.h>
#include <sundials/sundials_context.h>

#include "integration/nvec_fast.h"

#if SUNDIALS_VERSION_MAJOR >= 7
#define COMM_NULL SUN_COMM_NULL
#else
#define COMM_NULL NULL
#endif

#define NV 9

static uint64_t rng = 0x9e3779b97f4a7c15u;
static double rnd(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return ((double)(rng >> 11) / 9007199254740992.0 - 0.5) * 4.0;
}

typedef struct {
  N_Vector v[NV]; /* plain SUNDIALS vectors */
  N_Vector f[NV]; /* the same values, optimised operations */
} pair;

static void fill(pair *p, long n) {
  for (int k = 0; k < NV; k++) {
    double *a = N_VGetArrayPointer(p->v[k]), *b = N_VGetArrayPointer(p->f[k]);
    for (long i = 0; i < n; i++)
      a[i] = b[i] = rnd();
    if (n > 2) a[1] = b[1] = -0.0;
  }
}

static int same(const pair *p, long n) {
  for (int k = 0; k < NV; k++)
    if (n && memcmp(N_VGetArrayPointer(p->v[k]), N_VGetArrayPointer(p->f[k]),
                    sizeof(double) * (size_t)n))
      return 0;
  return 1;
}

static int bits_equal(double a, double b) {
  return !memcmp(&a, &b, sizeof a);
}

static void ops_are_bit_identical(void) {
  SUNContext ctx = NULL;
  CHECK(SUNContext_Create(COMM_NULL, &ctx) == 0);
  static const double special[] = {1.0, -1.0, 0.0, 0.5, -0.5, 3.25};
  for (long n = 0; n <= 41; n++) {
    pair p;
    for (int k = 0; k < NV; k++) {
      p.v[k] = N_VNew_Serial(n, ctx);
      N_Vector proto = N_VNew_Serial(n, ctx);
      tsgi_nvec_fast(proto);
      p.f[k] = N_VClone(proto); /* clones carry the optimised table */
      N_VDestroy(proto);
    }
    CHECK(p.f[0]->ops->nvlinearcombination != NULL);
    CHECK(p.v[0]->ops->nvlinearcombination == NULL);
    /* linear sums: every pair of special coefficients, every aliasing of z */
    for (int ia = 0; ia < 6; ia++)
      for (int ib = 0; ib < 6; ib++)
        for (int al = 0; al < 3; al++) {
          fill(&p, n);
          double a = special[ia], b = special[ib];
          int z = al == 0 ? 2 : al == 1 ? 0 : 1;
          N_VLinearSum(a, p.v[0], b, p.v[1], p.v[z]);
          N_VLinearSum(a, p.f[0], b, p.f[1], p.f[z]);
          CHECK(same(&p, n));
        }
    /* scale (in place and not), abs, inv, norms */
    for (int ic = 0; ic < 6; ic++) {
      fill(&p, n);
      N_VScale(special[ic], p.v[0], p.v[1]);
      N_VScale(special[ic], p.f[0], p.f[1]);
      N_VScale(special[ic], p.v[2], p.v[2]);
      N_VScale(special[ic], p.f[2], p.f[2]);
      CHECK(same(&p, n));
    }
    fill(&p, n);
    N_VAbs(p.v[0], p.v[1]);
    N_VAbs(p.f[0], p.f[1]);
    N_VInv(p.v[2], p.v[3]);
    N_VInv(p.f[2], p.f[3]);
    CHECK(same(&p, n));
    if (n > 0) {
      CHECK(bits_equal(N_VWrmsNorm(p.v[4], p.v[5]), N_VWrmsNorm(p.f[4], p.f[5])));
      CHECK(bits_equal(N_VWSqrSumLocal(p.v[4], p.v[5]), N_VWSqrSumLocal(p.f[4], p.f[5])));
    }
    /* linear combinations of 1-8 vectors, z apart, z = X[0], z = X[j] (j > 0) */
    for (int nvec = 1; nvec <= 8; nvec++)
      for (int al = 0; al < 3; al++)
        for (int ic = 0; ic < 6; ic++) {
          fill(&p, n);
          double c[8];
          N_Vector Xv[8], Xf[8];
          for (int k = 0; k < nvec; k++) {
            c[k] = k == 0 ? special[ic] : k % 3 == 0 ? special[(ic + k) % 6] : rnd();
            Xv[k] = p.v[k];
            Xf[k] = p.f[k];
          }
          int z = al == 0 ? 8 : al == 1 ? 0 : nvec - 1;
          CHECK(N_VLinearCombination(nvec, c, Xv, p.v[z]) == 0);
          CHECK(N_VLinearCombination(nvec, c, Xf, p.f[z]) == 0);
          CHECK(same(&p, n));
        }
    for (int k = 0; k < NV; k++) {
      N_VDestroy(p.v[k]);
      N_VDestroy(p.f[k]);
    }
  }
  SUNContext_Free(&ctx);
}

int main(void) {
  RUN(ops_are_bit_identical);
  return TSG_TEST_DONE();
}
