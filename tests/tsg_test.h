/* A tiny test runner: each test file defines test functions and a main() that calls
 * RUN(fn) for each, then returns TSG_TEST_DONE(). Checks print FILE:LINE on failure. */
#ifndef TSG_TEST_H
#define TSG_TEST_H
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int tsg_test_failures = 0, tsg_test_checks = 0, tsg_tests_run = 0, tsg_tests_failed = 0;

#define CHECK(cond)                                                                                \
  do {                                                                                             \
    tsg_test_checks++;                                                                             \
    if (!(cond)) {                                                                                 \
      tsg_test_failures++;                                                                         \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);                     \
    }                                                                                              \
  } while (0)

/* |a - b| <= tol, printing both values on failure */
#define CHECK_NEAR(a, b, tol)                                                                      \
  do {                                                                                             \
    double tsg_a_ = (a), tsg_b_ = (b), tsg_t_ = (tol);                                             \
    tsg_test_checks++;                                                                             \
    if (!(fabs(tsg_a_ - tsg_b_) <= tsg_t_)) {                                                      \
      tsg_test_failures++;                                                                         \
      fprintf(stderr, "%s:%d: %s = %.15g, expected %s = %.15g within %g (off by %.3g)\n",          \
              __FILE__, __LINE__, #a, tsg_a_, #b, tsg_b_, tsg_t_, fabs(tsg_a_ - tsg_b_));          \
    }                                                                                              \
  } while (0)

/* relative: |a - b| <= rel |b| */
#define CHECK_REL(a, b, rel) CHECK_NEAR(a, b, (rel)*fabs((double)(b)))

#define CHECK_OK(expr)                                                                             \
  do {                                                                                             \
    int tsg_s_ = (int)(expr);                                                                      \
    tsg_test_checks++;                                                                             \
    if (tsg_s_ != 0) {                                                                             \
      tsg_test_failures++;                                                                         \
      fprintf(stderr, "%s:%d: %s returned status %d\n", __FILE__, __LINE__, #expr, tsg_s_);        \
    }                                                                                              \
  } while (0)

#define RUN(fn)                                                                                    \
  do {                                                                                             \
    int tsg_before_ = tsg_test_failures;                                                           \
    fn();                                                                                          \
    tsg_tests_run++;                                                                               \
    if (tsg_test_failures != tsg_before_) tsg_tests_failed++;                                      \
    fprintf(stderr, "%s %s\n", tsg_test_failures == tsg_before_ ? "ok  " : "FAIL", #fn);           \
  } while (0)

#define TSG_TEST_DONE()                                                                            \
  (printf("%d passed, %d failed\n", tsg_tests_run - tsg_tests_failed, tsg_tests_failed),           \
   tsg_tests_failed ? 1 : 0)

/* Print a measured figure so that notes can quote it: "measure: name = value". */
#define MEASURE(name, value) fprintf(stderr, "measure: %s = %.10g\n", name, (double)(value))

#endif
