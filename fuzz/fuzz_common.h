/* Shared by the two fuzz targets: a scratch directory, contract checks that abort (so
 * that libFuzzer records the input), and a short, bounded simulation of a finalised
 * model that calls every tsg_sim_* entry point once.
 *
 * Bounds, so that one input stays well under a second even under ASan: at most
 * FUZZ_SIM_MAX_BARS bars are simulated, to at most FUZZ_T_END s, with at most
 * FUZZ_MAX_STEPS integrator steps per tsg_sim_advance() call. The findings referred to
 * (B1, S1, ...) are listed in docs/reliability.md.
 */
#ifndef TSG_FUZZ_COMMON_H
#define TSG_FUZZ_COMMON_H

#include "tsgflow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FUZZ_SIM_MAX_BARS 16
#define FUZZ_T_END 1e-3
#define FUZZ_MAX_STEPS 50L

/* A contract of the public API was broken: abort, so that libFuzzer keeps the input. */
#define FUZZ_ASSERT(cond)                                                                          \
  do {                                                                                             \
    if (!(cond)) {                                                                                 \
      fprintf(stderr, "%s:%d: fuzz contract violated: %s\n", __FILE__, __LINE__, #cond);           \
      abort();                                                                                     \
    }                                                                                              \
  } while (0)

/* Every status is one of the table's. */
#define FUZZ_STATUS(expr) fuzz_status_ok((expr), #expr, __FILE__, __LINE__)

static inline tsg_status fuzz_status_ok(tsg_status st, const char *what, const char *file,
                                        int line) {
  if ((int)st < (int)TSG_OK || (int)st > (int)TSG_ERR_INTERNAL) {
    fprintf(stderr, "%s:%d: %s returned an unknown status %d\n", file, line, what, (int)st);
    abort();
  }
  if (!tsg_status_string(st)) abort();
  return st;
}

/* A message of the library is one line of text. */
static inline void fuzz_check_message(const char *msg) {
  FUZZ_ASSERT(msg != NULL);
  FUZZ_ASSERT(strchr(msg, '\n') == NULL);
}

/* ---- the scratch directory ---------------------------------------------------------- */

static char fuzz_dir[4096];

static inline void fuzz_dir_remove(void) {
  static const char *const names[] = {"in.yaml", "in.json", "rt.yaml", "ckpt", "ckpt.tmp"};
  char p[4200];
  if (!fuzz_dir[0]) return;
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    snprintf(p, sizeof p, "%s/%s", fuzz_dir, names[k]);
    unlink(p);
  }
  rmdir(fuzz_dir);
  fuzz_dir[0] = 0;
}

/* Create the scratch directory once per process; removed at exit. */
static inline const char *fuzz_dir_get(void) {
  if (!fuzz_dir[0]) {
    const char *tmp = getenv("TMPDIR");
    snprintf(fuzz_dir, sizeof fuzz_dir, "%s/tsgfuzz.XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(fuzz_dir)) {
      perror("fuzz: mkdtemp");
      abort();
    }
    atexit(fuzz_dir_remove);
  }
  return fuzz_dir;
}

static inline void fuzz_path(char *out, size_t size, const char *name) {
  snprintf(out, size, "%s/%s", fuzz_dir_get(), name);
}

/* ---- a short simulation ------------------------------------------------------------- */

/* Clamp options so that a run is short: t_end, output_dt and max_steps, which bounds
   the steps of each tsg_sim_advance() call (finding S1: it did not, until b085009). */
static inline void fuzz_bound_options(tsg_sim_options *o) {
  if (o->t_end > FUZZ_T_END) o->t_end = FUZZ_T_END;
  if (o->output_dt > o->t_end) o->output_dt = o->t_end;
  if (o->max_steps > FUZZ_MAX_STEPS) o->max_steps = FUZZ_MAX_STEPS;
}

/* Query every state function of @p s; buffers sized from @p info. */
static inline void fuzz_query_sim(tsg_sim *s, const tsg_model_info *info) {
  size_t nn = 3 * (size_t)info->nodes + 1, ns = (size_t)info->strings + 1;
  double *xyz = calloc(nn, sizeof(double)), *vel = calloc(nn, sizeof(double));
  double *acc = calloc(nn, sizeof(double)), *ten = calloc(ns, sizeof(double));
  if (xyz && vel && acc && ten) {
    tsg_energy e;
    tsg_stats stats;
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_state(s, xyz, vel)) == TSG_OK);
    FUZZ_STATUS(tsg_sim_get_accelerations(s, acc));
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_tensions(s, ten)) == TSG_OK);
    for (int k = 0; k < info->strings; k++)
      FUZZ_ASSERT(!(ten[k] < 0));
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_energy(s, &e)) == TSG_OK);
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_stats(s, &stats)) == TSG_OK);
    int np = -1;
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_constraint_forces(s, NULL, &np)) == TSG_OK);
    FUZZ_ASSERT(np == info->constraint_rows);
    double *tc = calloc((size_t)np + 1, sizeof(double));
    if (tc) FUZZ_STATUS(tsg_sim_get_constraint_forces(s, tc, &np));
    free(tc);
    (void)tsg_sim_time(s);
    fuzz_check_message(tsg_sim_error(s));
  }
  free(xyz);
  free(vel);
  free(acc);
  free(ten);
}

/* A simulation that advanced without error has a finite state (finding S4: the
   interpolated output was not checked; seen with the infinite bars of B2). */
static inline void fuzz_check_finite_state(const tsg_sim *s, const tsg_model_info *info) {
  size_t nn = 3 * (size_t)info->nodes;
  double *xyz = calloc(nn + 1, sizeof(double)), *vel = calloc(nn + 1, sizeof(double));
  if (xyz && vel && !tsg_sim_get_state(s, xyz, vel))
    for (size_t k = 0; k < nn; k++)
      FUZZ_ASSERT(isfinite(xyz[k]) && isfinite(vel[k]));
  free(xyz);
  free(vel);
}

/* Create a simulation of finalised @p m with @p o (bounded here), advance it in two
   steps, query it, checkpoint it and restore the checkpoint into a second one. */
static inline void fuzz_simulate(const tsg_model *m, tsg_sim_options o) {
  tsg_model_info info;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(m, &info)) == TSG_OK);
  if (info.bars > FUZZ_SIM_MAX_BARS) return;
  fuzz_bound_options(&o);
  char err[512];
  tsg_sim *s = NULL;
  tsg_status st = FUZZ_STATUS(tsg_sim_create(m, &o, &s, err, sizeof err));
  if (st) {
    FUZZ_ASSERT(s == NULL);
    fuzz_check_message(err);
    return;
  }
  FUZZ_ASSERT(s != NULL);
  fuzz_query_sim(s, &info);
  st = FUZZ_STATUS(tsg_sim_advance(s, 0.5 * o.t_end));
  if (!st) st = FUZZ_STATUS(tsg_sim_advance(s, o.t_end));
  if (!st) fuzz_check_finite_state(s, &info);
  if (st) fuzz_check_message(tsg_sim_error(s));
  fuzz_query_sim(s, &info);
  FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_advance(s, -1.0)) != TSG_OK); /* backwards */
  if (!st) {
    char ck[4200];
    fuzz_path(ck, sizeof ck, "ckpt");
    if (FUZZ_STATUS(tsg_sim_save(s, ck)) == TSG_OK) {
      tsg_sim *r = NULL;
      if (FUZZ_STATUS(tsg_sim_create(m, &o, &r, err, sizeof err)) == TSG_OK) {
        FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_restore(r, ck)) == TSG_OK);
        FUZZ_ASSERT(tsg_sim_time(r) == tsg_sim_time(s));
        fuzz_query_sim(r, &info);
        tsg_sim_destroy(&r);
      }
    }
  }
  tsg_sim_destroy(&s);
  FUZZ_ASSERT(s == NULL);
}

#endif
