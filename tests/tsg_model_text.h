/* Test models written as YAML text, and simulations of them with their own options
 * (tsg_test.h's CHECKs report the failures). */
#ifndef TSG_MODEL_TEXT_H
#define TSG_MODEL_TEXT_H
#include <stdio.h>
#include <string.h>

#include "tsg_test.h"
#include "tsgflow.h"
#include "tsgflow_statics.h"

/* The model of @p text (named "test.yaml" in messages), or NULL with the error printed. */
static inline tsg_model *tsgt_load(const char *text) {
  tsg_model *m = NULL;
  char err[512] = "";
  if (tsg_model_load_ex("test.yaml", text, strlen(text), NULL, 0, &m, err, sizeof err))
    fprintf(stderr, "%s\n", err);
  CHECK(m != NULL);
  return m;
}

/* A simulation of @p m with the options of its simulation block, or NULL. */
static inline tsg_sim *tsgt_sim(const tsg_model *m) {
  tsg_sim_options o;
  tsg_sim *s = NULL;
  char err[256] = "";
  tsg_model_sim_options(m, &o);
  CHECK_OK(tsg_sim_create(m, &o, &s, err, sizeof err));
  if (!s) fprintf(stderr, "%s\n", err);
  return s;
}
/* The modes of @p m about its equilibrium into @p r; 0 when found (free r then). */
static inline int tsgt_modes(const tsg_model *m, tsg_modes_result *r) {
  tsg_modes_options o = tsg_default_modes_options();
  char err[256] = "";
  tsg_status st = tsg_modes(m, &o, r, err, sizeof err);
  CHECK_OK(st);
  if (st) fprintf(stderr, "%s\n", err);
  return st ? -1 : 0;
}
#endif
