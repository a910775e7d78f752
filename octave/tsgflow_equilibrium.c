/* tsgflow_equilibrium: static equilibrium for Octave/MATLAB (MEX over tsg_equilibrium,
 * include/tsgflow_statics.h), the figures of `tsgflow equilibrium`.
 *   e = tsgflow_equilibrium(model_file, opts)
 * opts (optional struct): max_iterations, tolerance, update_rest_lengths.
 * e: positions (N × 3, m), rest_lengths, tensions (S × 1), bar_forces (B × 1, compression
 * > 0), residual, force_scale (N), max_move (m), iterations, slack. */
#include <string.h>

#include "oct_common.h"

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[]) {
  (void)nlhs;
  if (nrhs < 1 || nrhs > 2 || (nrhs > 1 && !mxIsStruct(prhs[1])))
    mexErrMsgIdAndTxt("tsgflow:usage", "usage: e = tsgflow_equilibrium(model_file, opts)");
  const mxArray *o = nrhs > 1 ? prhs[1] : NULL;
  tsg_equilibrium_options eo = tsg_default_equilibrium_options();
  eo.max_iterations = (int)oct_num(o, "max_iterations", eo.max_iterations);
  eo.tolerance = oct_num(o, "tolerance", eo.tolerance);
  eo.update_rest_lengths = oct_num(o, "update_rest_lengths", eo.update_rest_lengths) != 0;
  tsg_model *m = oct_load(prhs[0], "tsgflow_equilibrium");
  tsg_equilibrium_result r;
  memset(&r, 0, sizeof r);
  char err[1024] = "";
  tsg_status st = tsg_equilibrium(m, &eo, &r, err, sizeof err);
  tsg_model_destroy(&m);
  if (st) {
    tsg_equilibrium_result_free(&r);
    mexErrMsgIdAndTxt("tsgflow:equilibrium", "%s", err[0] ? err : tsg_status_string(st));
  }
  static const char *names[] = {"positions",  "rest_lengths", "tensions",
                                "bar_forces", "residual",     "force_scale",
                                "max_move",   "iterations",   "slack"};
  mxArray *e = mxCreateStructMatrix(1, 1, 9, names);
  mxSetField(e, 0, "positions", oct_nodes(r.nodes, r.xyz));
  mxSetField(e, 0, "rest_lengths", oct_column(r.strings, r.rest_lengths));
  mxSetField(e, 0, "tensions", oct_column(r.strings, r.tensions));
  mxSetField(e, 0, "bar_forces", oct_column(r.bars, r.bar_forces));
  mxSetField(e, 0, "residual", mxCreateDoubleScalar(r.residual));
  mxSetField(e, 0, "force_scale", mxCreateDoubleScalar(r.force_scale));
  mxSetField(e, 0, "max_move", mxCreateDoubleScalar(r.max_move));
  mxSetField(e, 0, "iterations", mxCreateDoubleScalar(r.iterations));
  mxSetField(e, 0, "slack", mxCreateDoubleScalar(r.slack));
  tsg_equilibrium_result_free(&r);
  plhs[0] = e;
}
