/* tsgflow_generate: the generators of `tsgflow generate KIND` for Octave/MATLAB (MEX, over
 * the public API; the option table is genopts.c, shared with the Python module).
 *   text = tsgflow_generate(kind, opts)          % the model as tsgflow/1 YAML text
 *   tsgflow_generate(kind, opts, file)           % ... written to file (atomically)
 * opts (optional struct): the CLI's options with '-' written '_' (bar_mass, fluid =
 * 'water', flow_velocity = [1 0 0], ground = true, name = 'text', ...). */
#include <mex.h> /* Octave's (or MATLAB's) system header */
#include <stdio.h>
#include <string.h>

#include "genopts.h"
#include "tsgflow.h"

/* One option's value as the CLI's text. */
static void value_text(const char *name, const mxArray *v, char *buf, size_t n) {
  if (mxIsChar(v)) {
    char *s = mxArrayToString(v);
    snprintf(buf, n, "%s", s ? s : "");
    mxFree(s);
  } else if (mxIsLogical(v) && mxGetNumberOfElements(v) == 1) {
    snprintf(buf, n, "%s", mxIsLogicalScalarTrue(v) ? "on" : "off");
  } else if (mxIsNumeric(v) && !mxIsComplex(v) && mxGetNumberOfElements(v) >= 1 &&
             mxGetNumberOfElements(v) <= 3) {
    size_t used = 0, k = mxGetNumberOfElements(v);
    double *d = mxGetPr(v);
    buf[0] = 0;
    for (size_t i = 0; i < k && used < n; i++)
      used += (size_t)tsg_snprintf(buf + used, n - used, "%s%.17g", i ? "," : "", d[i]);
  } else {
    mexErrMsgIdAndTxt("tsgflow:opts",
                      "tsgflow_generate: opts.%s: a number, vector, logical "
                      "or string is needed",
                      name);
  }
}

static void apply(genopts *g, const mxArray *o, char *name, size_t name_n) {
  char err[512], buf[512];
  for (int i = 0; o && i < mxGetNumberOfFields(o); i++) {
    const char *f = mxGetFieldNameByNumber(o, i);
    value_text(f, mxGetFieldByNumber(o, 0, i), buf, sizeof buf);
    if (!strcmp(f, "name")) {
      snprintf(name, name_n, "%s", buf);
    } else if (!strcmp(f, "klass")) { /* 'class' is not a valid field name in MATLAB */
      if (genopts_set(g, "class", buf, err, sizeof err))
        mexErrMsgIdAndTxt("tsgflow:opts", "tsgflow_generate: %s", err);
    } else if (genopts_set(g, f, buf, err, sizeof err)) {
      mexErrMsgIdAndTxt("tsgflow:opts", "tsgflow_generate: %s", err);
    }
  }
}

static tsg_model *generate(const char *kind, const mxArray *o, tsg_save_options *so, char *name,
                           size_t name_n) {
  genopts g;
  char err[1024] = "";
  if (genopts_init(&g, kind, err, sizeof err))
    mexErrMsgIdAndTxt("tsgflow:opts", "tsgflow_generate: %s", err);
  apply(&g, o, name, name_n);
  tsg_model *m = NULL;
  tsg_status st = genopts_run(&g, &m, err, sizeof err);
  if (st) mexErrMsgIdAndTxt("tsgflow:model", "tsgflow_generate %s: %s", kind, err);
  if ((st = tsg_model_finalize(m)) != TSG_OK) {
    snprintf(err, sizeof err, "%s", tsg_model_error(m));
    tsg_model_destroy(&m);
    mexErrMsgIdAndTxt("tsgflow:model",
                      "tsgflow_generate %s: these values give an invalid "
                      "model: %s",
                      kind, err);
  }
  *so = tsg_default_save_options();
  so->name = name[0] ? name : NULL;
  return m;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[]) {
  if (nrhs < 1 || nrhs > 3 || !mxIsChar(prhs[0]) ||
      (nrhs > 1 && !mxIsStruct(prhs[1]) && !mxIsEmpty(prhs[1])) || (nrhs > 2 && !mxIsChar(prhs[2])))
    mexErrMsgIdAndTxt("tsgflow:usage", "usage: text = tsgflow_generate(kind, opts) or "
                                       "tsgflow_generate(kind, opts, file)");
  char *kind = mxArrayToString(prhs[0]), name[256] = "", err[1024];
  tsg_save_options so;
  tsg_model *m =
      generate(kind, nrhs > 1 && mxIsStruct(prhs[1]) ? prhs[1] : NULL, &so, name, sizeof name);
  mxFree(kind);
  tsg_status st;
  if (nrhs > 2) {
    char *path = mxArrayToString(prhs[2]);
    st = tsg_model_save_with(m, path, &so, err, sizeof err);
    mxFree(path);
    tsg_model_destroy(&m);
    if (st) mexErrMsgIdAndTxt("tsgflow:io", "tsgflow_generate: %s", err);
    if (nlhs > 0) plhs[0] = mxDuplicateArray(prhs[2]);
    return;
  }
  char *text = NULL;
  size_t len = 0;
  st = tsg_model_to_yaml(m, &so, &text, &len);
  tsg_model_destroy(&m);
  if (st) mexErrMsgIdAndTxt("tsgflow:io", "tsgflow_generate: %s", tsg_status_string(st));
  plhs[0] = mxCreateString(text);
  tsg_free(text);
}
