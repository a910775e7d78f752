/* Pairs of doubles, one lane per bar or string, for the loops that run two at a time (the
 * lean bar pass, the strings): GCC's and Clang's vector extension, whose + − × ÷ act lane
 * by lane as IEEE operations, so that each lane gives exactly the scalar code's result.
 * A scalar operand is broadcast. Without the extension (TSG_HAVE_V2 0) those loops run
 * one at a time. The same bits need the same rounding in both: the library compiles with
 * -ffp-contract=off (CMakeLists.txt), so that no a·b + c becomes one fused multiply-add in
 * one form and not the other (with contraction and FMA, e.g. -march=native, they differ
 * in the last bits). */
#ifndef TSG_V2_H
#define TSG_V2_H

#include <math.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define TSG_HAVE_V2 1

typedef double tsg_v2 __attribute__((vector_size(16)));

#if defined(__SSE2__)
#include <emmintrin.h>
static inline tsg_v2 v2_sqrt(tsg_v2 a) {
  return (tsg_v2)_mm_sqrt_pd((__m128d)a);
}
#else
static inline tsg_v2 v2_sqrt(tsg_v2 a) {
  tsg_v2 r = {sqrt(a[0]), sqrt(a[1])};
  return r;
}
#endif

/* p[0], p[1] */
static inline tsg_v2 v2_load(const double *p) {
  tsg_v2 r;
  memcpy(&r, p, sizeof r);
  return r;
}
/* {a[k], b[k]} */
static inline tsg_v2 v2_pair(const double *a, const double *b, int k) {
  tsg_v2 r = {a[k], b[k]};
  return r;
}
/* The three components of 3-vectors a and b as pairs. */
static inline void v2_pair3(const double *a, const double *b, tsg_v2 out[3]) {
  for (int k = 0; k < 3; k++)
    out[k] = v2_pair(a, b, k);
}
/* Lane j of the pairs v[0..2] into out[0..2]. */
static inline void v2_lane3(const tsg_v2 v[3], int j, double *out) {
  for (int k = 0; k < 3; k++)
    out[k] = v[k][j];
}
/* The 3-vector operations of vec3.h, lane by lane, in the same order of operations. */
static inline tsg_v2 v2_dot(const tsg_v2 *a, const tsg_v2 *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void v2_sub3(const tsg_v2 *a, const tsg_v2 *b, tsg_v2 *out) {
  for (int k = 0; k < 3; k++)
    out[k] = a[k] - b[k];
}
static inline void v2_add3(const tsg_v2 *a, const tsg_v2 *b, tsg_v2 *out) {
  for (int k = 0; k < 3; k++)
    out[k] = a[k] + b[k];
}
static inline void v2_scale3(const tsg_v2 *a, tsg_v2 s, tsg_v2 *out) {
  for (int k = 0; k < 3; k++)
    out[k] = s * a[k];
}
/* out += s a */
static inline void v2_axpy3(tsg_v2 s, const tsg_v2 *a, tsg_v2 *out) {
  for (int k = 0; k < 3; k++)
    out[k] += s * a[k];
}
static inline void v2_cross3(const tsg_v2 *a, const tsg_v2 *b, tsg_v2 *out) {
  const tsg_v2 x = a[1] * b[2] - a[2] * b[1];
  const tsg_v2 y = a[2] * b[0] - a[0] * b[2];
  const tsg_v2 z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}
/* H v with H = I − b bᵀ/‖b‖² */
static inline void v2_perp3(const tsg_v2 *b, tsg_v2 inv_l2, const tsg_v2 *v, tsg_v2 *out) {
  const tsg_v2 s = v2_dot(b, v) * inv_l2;
  for (int k = 0; k < 3; k++)
    out[k] = v[k] - s * b[k];
}
#else
#define TSG_HAVE_V2 0
#endif

#endif
