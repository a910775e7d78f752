/* tsgo_g17 (src/output/g17.c) against printf("%.17g"), byte for byte: random bit patterns
 * of every exponent, numbers spread over the fast range, powers of ten and their
 * neighbours, ties at the 17th digit, integers, and the fallbacks (zero, tiny, huge,
 * non-finite). TSG_G17_SAMPLES sets how many random numbers of each kind (default 20,000). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/output_impl.h"
#include "tsg_test.h"

static long mismatches;

static void check_one(double x) {
  char a[TSGO_G17_MAX], b[64];
  int n = tsgo_g17(a, x);
  int m = snprintf(b, sizeof b, "%.17g", x);
  tsg_test_checks++;
  if (n != m || strcmp(a, b)) {
    if (mismatches++ < 10)
      fprintf(stderr, "tsgo_g17(%a) = \"%s\" (%d), printf: \"%s\" (%d)\n", x, a, n, b, m);
    tsg_test_failures++;
  }
}

static uint64_t state = 0x9e3779b97f4a7c15ull;
static uint64_t next(void) { /* splitmix64 */
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

static double from_bits(uint64_t u) {
  double x;
  memcpy(&x, &u, sizeof x);
  return x;
}

static void test_special(void) {
  double v[] = {0.0,
                -0.0,
                1.0,
                -1.0,
                0.1,
                0.25,
                100,
                1e16,
                1e17,
                1e-16,
                1e-17,
                9.9999999999999998e16,
                1e-5,
                1e-4,
                9.99999999999999e-5,
                123456789012345678.0,
                0.5,
                1.5,
                2.5,
                1000000000000000.25,
                1000000000000000.75,
                4503599627370495.5,
                0.30000000000000004,
                5e-324,
                2.2250738585072014e-308,
                1.7976931348623157e308,
                INFINITY,
                -INFINITY,
                NAN};
  for (size_t i = 0; i < sizeof v / sizeof *v; i++)
    check_one(v[i]);
  for (int p = -20; p <= 20; p++) { /* powers of ten and their neighbours */
    double x = pow(10, p);
    check_one(x), check_one(nextafter(x, 0)), check_one(nextafter(x, INFINITY));
    check_one(-x);
  }
}

static long n_samples = 20000;

static void test_random(void) {
  for (long i = 0; i < n_samples; i++) {
    check_one(from_bits(next()));                /* any double */
    double u = (double)(next() >> 11) * 0x1p-53; /* [0, 1) */
    check_one(u);
    check_one(pow(10, -16 + 33 * u) * (next() & 1 ? 1 : -1)); /* the fast range */
    check_one((double)(int64_t)(next() >> (next() % 60)));    /* integers */
    /* ties: a 17-digit integer and a half, scaled by a power of two */
    double t = ((double)(next() % 90000000000000000ull) + 1e16 + 0.5) * 0x1p-4;
    check_one(ldexp(t, -(int)(next() % 40)));
  }
}

int main(void) {
  const char *s = getenv("TSG_G17_SAMPLES");
  if (s && *s) n_samples = atol(s);
  RUN(test_special);
  RUN(test_random);
  if (mismatches) fprintf(stderr, "%ld mismatches\n", mismatches);
  return TSG_TEST_DONE();
}
