/* oct_common.h: shared by the Octave/MATLAB statics gateways (tsgflow_modes.c,
 * tsgflow_equilibrium.c): loading the model argument and reading options. Static functions only
 * (each MEX file is one translation unit). */
#ifndef TSGFLOW_OCT_COMMON_H
#define TSGFLOW_OCT_COMMON_H

#include <mex.h> /* Octave's (or MATLAB's) system header */

#include "tsgflow.h"

/* A finalised model from a file name; raises tsgflow:model with the library's message. */
static tsg_model *oct_load(const mxArray *a, const char *fn) {
  if (!mxIsChar(a)) mexErrMsgIdAndTxt("tsgflow:usage", "%s: the model must be a file name", fn);
  char *path = mxArrayToString(a), err[1024];
  tsg_model *m = NULL;
  tsg_status st = tsg_model_load(path, &m, err, sizeof err);
  mxFree(path);
  if (st) mexErrMsgIdAndTxt("tsgflow:model", "%s", err);
  return m;
}

static double oct_num(const mxArray *o, const char *name, double dflt) {
  const mxArray *f = o ? mxGetField(o, 0, name) : NULL;
  if (!f) return dflt;
  if (!(mxIsNumeric(f) || mxIsLogical(f)) || mxGetNumberOfElements(f) != 1)
    mexErrMsgIdAndTxt("tsgflow:opts", "opts.%s must be a number", name);
  return mxGetScalar(f);
}

static mxArray *oct_column(int n, const double *d) {
  mxArray *a = mxCreateDoubleMatrix((mwSize)n, 1, mxREAL);
  if (n > 0) memcpy(mxGetPr(a), d, sizeof(double) * (size_t)n);
  return a;
}

/* 3 × n (x, y, z of node 1, ...) as an n × 3 matrix. */
static mxArray *oct_nodes(int n, const double *xyz) {
  mxArray *a = mxCreateDoubleMatrix((mwSize)n, 3, mxREAL);
  double *p = mxGetPr(a);
  for (int i = 0; i < n; i++)
    for (int c = 0; c < 3; c++)
      p[i + (size_t)n * c] = xyz[3 * i + c];
  return a;
}

#endif
