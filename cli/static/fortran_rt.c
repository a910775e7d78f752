/* The three symbols of the GNU Fortran run-time that Debian's reference LAPACK and BLAS
 * archives need when linked into the tsgflow program (root CMakeLists.txt, start-up block).
 *
 * Linking libgfortran for them would bring its whole run-time: its start-up (units,
 * environment, FPU set-up) and libquadmath, whose constructor registers printf hooks for
 * __float128, which sends every later printf of a number (the CSV output) down glibc's
 * slower positional path (docs/benchmarks.md §4). libgfortran stays on the link line after
 * this file, so a LAPACK routine needing more of it still links.
 *
 * xerbla_ also keeps LAPACK from printing and stopping the program on an illegal argument:
 * the routine returns with a negative INFO, which LAPACKE returns to the library. */
#include <stddef.h>
#include <string.h>

/* gfortran >= 8 passes character lengths as size_t. */
void _gfortran_concat_string(size_t dlen, char *dest, size_t len1, const char *s1, size_t len2,
                             const char *s2);
float _gfortran_etime(void *times);
void xerbla_(const char *name, const int *info, size_t name_len);

/* dest(1:dlen) = s1 // s2, truncated or padded with blanks (the Fortran assignment). */
void _gfortran_concat_string(size_t dlen, char *dest, size_t len1, const char *s1, size_t len2,
                             const char *s2) {
  if (len1 >= dlen) {
    memcpy(dest, s1, dlen);
    return;
  }
  memcpy(dest, s1, len1);
  dest += len1;
  dlen -= len1;
  if (len2 >= dlen) {
    memcpy(dest, s2, dlen);
    return;
  }
  memcpy(dest, s2, len2);
  memset(dest + len2, ' ', dlen - len2);
}

/* Elapsed CPU time, for LAPACK's timing routines SECOND and DSECND (never called here). */
float _gfortran_etime(void *times) {
  (void)times;
  return 0.0f;
}

void xerbla_(const char *name, const int *info, size_t name_len) {
  (void)name;
  (void)info;
  (void)name_len;
}
