/* tsgflow_modes: modal analysis for Octave/MATLAB (MEX over tsg_modes,
 * include/tsgflow_statics.h), the figures of `tsgflow modes MODEL --json F`.
 *   md = tsgflow_modes(model_file, opts)
 * opts (optional struct): at_given_state, vacuum (logical), zero_tol.
 * md: modes, zero_modes, unstable (structs: frequency_hz, damped_frequency_hz,
 * damping_ratio (K × 1), effective_mass (K × 3, kg), shapes (K × N × 3)), positions
 * (N × 3), residual (N), in_fluid. */
#include <string.h>

#include "oct_common.h"

static mxArray *mode_set(const tsg_mode *md, int K, int N) {
  static const char *names[] = {"frequency_hz", "damped_frequency_hz", "damping_ratio",
                                "effective_mass", "shapes"};
  mxArray *f = mxCreateDoubleMatrix((mwSize)K, 1, mxREAL);
  mxArray *fd = mxCreateDoubleMatrix((mwSize)K, 1, mxREAL);
  mxArray *z = mxCreateDoubleMatrix((mwSize)K, 1, mxREAL);
  mxArray *em = mxCreateDoubleMatrix((mwSize)K, 3, mxREAL);
  mwSize d3[3] = {(mwSize)K, (mwSize)N, 3};
  mxArray *sh = mxCreateNumericArray(3, d3, mxDOUBLE_CLASS, mxREAL);
  for (int i = 0; i < K; i++) {
    mxGetPr(f)[i] = md[i].frequency_hz;
    mxGetPr(fd)[i] = md[i].damped_frequency_hz;
    mxGetPr(z)[i] = md[i].damping_ratio;
    for (int c = 0; c < 3; c++)
      mxGetPr(em)[i + (size_t)K * c] = md[i].effective_mass[c];
    for (int n = 0; n < N; n++)
      for (int c = 0; c < 3; c++)
        mxGetPr(sh)[i + (size_t)K * (n + (size_t)N * c)] = md[i].shape[3 * n + c];
  }
  mxArray *s = mxCreateStructMatrix(1, 1, 5, names);
  mxSetField(s, 0, "frequency_hz", f);
  mxSetField(s, 0, "damped_frequency_hz", fd);
  mxSetField(s, 0, "damping_ratio", z);
  mxSetField(s, 0, "effective_mass", em);
  mxSetField(s, 0, "shapes", sh);
  return s;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[]) {
  (void)nlhs;
  if (nrhs < 1 || nrhs > 2 || (nrhs > 1 && !mxIsStruct(prhs[1])))
    mexErrMsgIdAndTxt("tsgflow:usage", "usage: md = tsgflow_modes(model_file, opts)");
  const mxArray *o = nrhs > 1 ? prhs[1] : NULL;
  tsg_modes_options mo = tsg_default_modes_options();
  mo.at_given_state = oct_num(o, "at_given_state", mo.at_given_state) != 0;
  mo.vacuum = oct_num(o, "vacuum", mo.vacuum) != 0;
  mo.zero_tol = oct_num(o, "zero_tol", mo.zero_tol);
  tsg_model *m = oct_load(prhs[0], "tsgflow_modes");
  tsg_modes_result r;
  memset(&r, 0, sizeof r);
  char err[1024] = "";
  tsg_status st = tsg_modes(m, &mo, &r, err, sizeof err);
  tsg_model_destroy(&m);
  if (st) {
    tsg_modes_result_free(&r);
    mexErrMsgIdAndTxt("tsgflow:modes", "%s", err[0] ? err : tsg_status_string(st));
  }
  static const char *names[] = {"modes",     "zero_modes", "unstable",
                                "positions", "residual",   "in_fluid"};
  mxArray *s = mxCreateStructMatrix(1, 1, 6, names);
  mxSetField(s, 0, "modes", mode_set(r.modes, r.count, r.nodes));
  mxSetField(s, 0, "zero_modes", mode_set(r.zero_modes, r.zero_count, r.nodes));
  mxSetField(s, 0, "unstable", mode_set(r.unstable, r.unstable_count, r.nodes));
  mxSetField(s, 0, "positions", oct_nodes(r.nodes, r.xyz));
  mxSetField(s, 0, "residual", mxCreateDoubleScalar(r.residual));
  mxSetField(s, 0, "in_fluid", mxCreateLogicalScalar(r.in_fluid != 0));
  tsg_modes_result_free(&r);
  plhs[0] = s;
}
