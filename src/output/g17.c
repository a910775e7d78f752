/* printf("%.17g") of a double, byte for byte, without printf (the CSV rows: issue #12 §1).
 *
 * glibc converts through multi-precision arithmetic, about 2,000 instructions a number
 * (and tsgo_fprintf adds a locale switch and the parsing of the format): 55 M of the 160 M
 * instructions of the paper's Ex. 1 as a process. Here, for 1e-16 <= |x| < 1e17 (where
 * the numbers of a trajectory are), the 17 significant digits are computed exactly in
 * 128-bit integers: x = m 2^e, and x 10^q = m 5^q 2^(e+q) with m 5^q < 2^128 for q <= 32,
 * rounded half to even as glibc rounds in the default rounding mode. Everything else
 * (zero, |x| < 1e-16, |x| >= 1e17, non-finite) goes to snprintf in the C locale.
 * tests/output/test_g17.c compares both on millions of doubles. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "output/output_impl.h"

__extension__ typedef unsigned __int128 u128; /* GCC and clang on 64-bit targets */

static const uint64_t P10_16 = 10000000000000000ull, P10_17 = 100000000000000000ull;

/* 5^0 .. 5^27 (5^27 < 2^63) */
static const uint64_t POW5[28] = {1ull,
                                  5ull,
                                  25ull,
                                  125ull,
                                  625ull,
                                  3125ull,
                                  15625ull,
                                  78125ull,
                                  390625ull,
                                  1953125ull,
                                  9765625ull,
                                  48828125ull,
                                  244140625ull,
                                  1220703125ull,
                                  6103515625ull,
                                  30517578125ull,
                                  152587890625ull,
                                  762939453125ull,
                                  3814697265625ull,
                                  19073486328125ull,
                                  95367431640625ull,
                                  476837158203125ull,
                                  2384185791015625ull,
                                  11920928955078125ull,
                                  59604644775390625ull,
                                  298023223876953125ull,
                                  1490116119384765625ull,
                                  7450580596923828125ull};

/* floor and rounded value of m 5^q 2^s (s = e + q), or 0 if out of reach */
static int scaled(uint64_t m, int q, int s, uint64_t *trunc, uint64_t *round) {
  u128 n = (u128)m * POW5[q < 27 ? q : 27];
  for (int k = 27; k < q; k++)
    n *= 5;
  if (s >= 0) {
    if (s > 10 || n >> (64 - s)) return 0; /* never for the range above */
    *trunc = *round = (uint64_t)(n << s);
    return 1;
  }
  int r = -s;
  if (r >= 127) return 0;
  u128 t = n >> r, rem = n - (t << r), half = (u128)1 << (r - 1);
  if (t >> 64) return 0;
  *trunc = (uint64_t)t;
  *round = (uint64_t)t + (rem > half || (rem == half && (t & 1)));
  return 1;
}

/* Write digits d[0..16] of the value d0.d1...d16 10^X as %g with precision 17 does. */
static int format_g(char *out, const char *d, int X) {
  char *o = out;
  int last = 16; /* the last significant digit kept: trailing zeros go */
  while (last > 0 && d[last] == '0')
    last--;
  if (X >= -4 && X < 17) {
    if (X >= 0) {
      for (int i = 0; i <= X; i++)
        *o++ = d[i];
      if (last > X) {
        *o++ = '.';
        for (int i = X + 1; i <= last; i++)
          *o++ = d[i];
      }
    } else {
      *o++ = '0';
      *o++ = '.';
      for (int i = 0; i < -X - 1; i++)
        *o++ = '0';
      for (int i = 0; i <= last; i++)
        *o++ = d[i];
    }
  } else {
    *o++ = d[0];
    if (last > 0) {
      *o++ = '.';
      for (int i = 1; i <= last; i++)
        *o++ = d[i];
    }
    *o++ = 'e';
    *o++ = X < 0 ? '-' : '+';
    int a = X < 0 ? -X : X;
    if (a >= 100) *o++ = (char)('0' + a / 100);
    *o++ = (char)('0' + a / 10 % 10);
    *o++ = (char)('0' + a % 10);
  }
  *o = 0;
  return (int)(o - out);
}

/* snprintf in the C locale; "" (length 0) if it fails */
static int by_printf(char *out, double x) {
  int n = tsg_snprintf(out, TSGO_G17_MAX, "%.17g", x);
  if (n < 0 || n >= TSGO_G17_MAX) {
    out[0] = 0;
    return 0;
  }
  return n;
}

int tsgo_g17(char *out, double x) {
  double ax = fabs(x);
  if (ax == 0) return (int)(stpcpy(out, signbit(x) ? "-0" : "0") - out);
  if (!(ax >= 1e-16 && ax < 1e17)) return by_printf(out, x); /* tiny, huge, NaN */
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  int be = (int)((bits >> 52) & 0x7ff);
  uint64_t m = (bits & ((1ull << 52) - 1)) | (1ull << 52);
  int e = be - 1075; /* x = m 2^e, a normal number here */
  /* k = floor(log10 x), estimated from the binary exponent (log10 2 = 0.30103), then
     corrected by the exact digits below */
  int k = (int)floor((be - 1023) * 0.30102999566398120);
  uint64_t t = 0, r = 0;
  for (int tries = 0; tries < 3; tries++) {
    int q = 16 - k;
    if (q < 0 || q > 32 || !scaled(m, q, e + q, &t, &r)) break;
    if (t >= P10_17)
      k++;
    else if (t < P10_16)
      k--;
    else
      break;
  }
  if (t < P10_16 || t >= P10_17) return by_printf(out, x);
  if (r == P10_17) { /* rounded up to the next power of ten */
    r = P10_16;
    k++;
  }
  char d[17];
  for (int i = 16; i >= 0; i--) {
    d[i] = (char)('0' + r % 10);
    r /= 10;
  }
  char *o = out;
  if (x < 0) *o++ = '-';
  return (int)(o - out) + format_g(o, d, k);
}
