/* tsgflow_run: the Octave/MATLAB MEX gateway of tsgflow (the same source builds with
 * `mkoctfile --mex` and MATLAB's `mex`), over the public C API only.
 *   r = tsgflow_run(model_file, opts)
 * opts (optional struct): t_end, output_dt, rtol, atol (numbers), method (string).
 * r: t (T×1), positions and velocities (T×N×3), tensions (T×S), energy (struct of T×1),
 * summary (struct: status, steps, rhs_evals, max_bar_length_error, t_end, ...).
 * Output times as `tsgflow run`: k·output_dt up to t_end, t_end last. */
#include <math.h>
#include <string.h>

#include "tsgflow.h"
#include <mex.h> /* Octave's (or MATLAB's) system header */

static double opt_num(const mxArray *o, const char *name, double dflt) {
  const mxArray *f = o ? mxGetField(o, 0, name) : NULL;
  return f && mxIsNumeric(f) && mxGetNumberOfElements(f) == 1 ? mxGetScalar(f) : dflt;
}

static void options(const mxArray *o, tsg_sim_options *s) {
  s->t_end = opt_num(o, "t_end", s->t_end);
  s->output_dt = opt_num(o, "output_dt", s->output_dt);
  s->rtol = opt_num(o, "rtol", s->rtol);
  s->atol = opt_num(o, "atol", s->atol);
  const mxArray *m = o ? mxGetField(o, 0, "method") : NULL;
  if (!m) return;
  /* the one method table (tsg_method_from_name); a name the library refuses (fehlberg78)
     is refused by tsg_sim_create with its reason */
  char *name = mxIsChar(m) ? mxArrayToString(m) : NULL;
  int found = name && tsg_method_from_name(name, &s->method) == TSG_OK;
  mxFree(name);
  if (!found) {
    char list[256] = "";
    for (int i = 0; tsg_method_name((tsg_method)i); i++)
      strncat(strncat(list, i ? ", " : "", 8), tsg_method_name((tsg_method)i), 32);
    mexErrMsgIdAndTxt("tsgflow:opts", "opts.method: one of %s", list);
  }
}

/* every field of tsg_energy, in its order */
static const char *energy_names[] = {"kinetic",
                                     "strings",
                                     "gravity",
                                     "ground",
                                     "loads",
                                     "total",
                                     "work_damping",
                                     "work_fluid",
                                     "work_ground",
                                     "work_friction",
                                     "work_fluid_dissipation",
                                     "work_fluid_exchange",
                                     "fluid_kinetic"};
enum { NE = (int)(sizeof energy_names / sizeof energy_names[0]) };

static void energy_row(const tsg_energy *en, double *ev) {
  const double v[NE] = {en->kinetic,
                        en->strings,
                        en->gravity,
                        en->ground,
                        en->loads,
                        en->total,
                        en->work_damping,
                        en->work_fluid,
                        en->work_ground,
                        en->work_friction,
                        en->work_fluid_dissipation,
                        en->work_fluid_exchange,
                        en->fluid_kinetic};
  memcpy(ev, v, sizeof v);
}

static mxArray *energy_struct(const double *e, long T) {
  mxArray *s = mxCreateStructMatrix(1, 1, NE, energy_names);
  for (int k = 0; k < NE; k++) {
    mxArray *a = mxCreateDoubleMatrix((mwSize)T, 1, mxREAL);
    double *p = mxGetPr(a);
    for (long t = 0; t < T; t++)
      p[t] = e[t * NE + k];
    mxSetField(s, 0, energy_names[k], a);
  }
  return s;
}

static mxArray *summary_struct(tsg_sim *sim, tsg_status st, const tsg_sim_options *o, long rows) {
  static const char *names[] = {"status",
                                "reason",
                                "t_end",
                                "output_dt",
                                "rows",
                                "steps",
                                "rhs_evals",
                                "max_bar_length_error",
                                "max_constraint_error"};
  tsg_stats s;
  tsg_sim_get_stats(sim, &s);
  mxArray *r = mxCreateStructMatrix(1, 1, 9, names);
  mxSetField(r, 0, "status", mxCreateString(st ? "failed" : "ok"));
  mxSetField(r, 0, "reason", mxCreateString(st ? tsg_sim_error(sim) : ""));
  mxSetField(r, 0, "t_end", mxCreateDoubleScalar(o->t_end));
  mxSetField(r, 0, "output_dt", mxCreateDoubleScalar(o->output_dt));
  mxSetField(r, 0, "rows", mxCreateDoubleScalar((double)rows));
  mxSetField(r, 0, "steps", mxCreateDoubleScalar((double)s.steps));
  mxSetField(r, 0, "rhs_evals", mxCreateDoubleScalar((double)s.rhs_evals));
  mxSetField(r, 0, "max_bar_length_error", mxCreateDoubleScalar(s.max_bar_length_error));
  mxSetField(r, 0, "max_constraint_error", mxCreateDoubleScalar(s.max_constraint_error));
  return r;
}

/* Copy row k of a (3N) state into the T×N×3 array. */
static void put_row(double *a, const double *x, long k, long T, int N) {
  for (int n = 0; n < N; n++)
    for (int c = 0; c < 3; c++)
      a[k + T * (n + (long)N * c)] = x[3 * n + c];
}

static mxArray *run(tsg_model *m, tsg_sim *sim, const tsg_sim_options *o) {
  tsg_model_info in;
  tsg_model_get_info(m, &in);
  long K = (long)floor(o->t_end / o->output_dt + 1e-9), T;
  int extra = fabs((double)K * o->output_dt - o->t_end) > 1e-9 * o->t_end;
  T = K + 1 + extra;
  mwSize d3[3] = {(mwSize)T, (mwSize)in.nodes, 3};
  mxArray *P = mxCreateNumericArray(3, d3, mxDOUBLE_CLASS, mxREAL);
  mxArray *V = mxCreateNumericArray(3, d3, mxDOUBLE_CLASS, mxREAL);
  mxArray *S = mxCreateDoubleMatrix((mwSize)T, (mwSize)in.strings, mxREAL);
  mxArray *tt = mxCreateDoubleMatrix((mwSize)T, 1, mxREAL);
  double *x = mxMalloc(sizeof(double) * (6 * (size_t)in.nodes + (size_t)in.strings + 1));
  double *e = mxMalloc(sizeof(double) * NE * (size_t)T);
  tsg_status st = TSG_OK;
  long k = 0;
  for (; k <= K + extra && !st; k++) {
    double t = k <= K ? (double)k * o->output_dt : o->t_end;
    if (k == K && !extra) t = o->t_end;
    if ((st = tsg_sim_advance(sim, t)) != TSG_OK) break;
    tsg_energy en;
    tsg_sim_get_state(sim, x, x + 3 * in.nodes);
    tsg_sim_get_tensions(sim, x + 6 * in.nodes);
    tsg_sim_get_energy(sim, &en);
    mxGetPr(tt)[k] = t;
    put_row(mxGetPr(P), x, k, T, in.nodes), put_row(mxGetPr(V), x + 3 * in.nodes, k, T, in.nodes);
    for (int s = 0; s < in.strings; s++)
      mxGetPr(S)[k + T * s] = x[6 * in.nodes + s];
    energy_row(&en, e + NE * k);
  }
  static const char *names[] = {"t", "positions", "velocities", "tensions", "energy", "summary"};
  mxArray *r = mxCreateStructMatrix(1, 1, 6, names);
  mxSetField(r, 0, "t", tt);
  mxSetField(r, 0, "positions", P);
  mxSetField(r, 0, "velocities", V);
  mxSetField(r, 0, "tensions", S);
  mxSetField(r, 0, "energy", energy_struct(e, T));
  mxSetField(r, 0, "summary", summary_struct(sim, st, o, k));
  mxFree(x);
  mxFree(e);
  return r;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[]) {
  (void)nlhs;
  if (nrhs < 1 || !mxIsChar(prhs[0]) || (nrhs > 1 && !mxIsStruct(prhs[1])))
    mexErrMsgIdAndTxt("tsgflow:usage", "usage: r = tsgflow_run(model_file, opts)");
  char *path = mxArrayToString(prhs[0]), err[1024];
  tsg_model *m = NULL;
  tsg_status st = tsg_model_load(path, &m, err, sizeof err);
  mxFree(path);
  if (st) mexErrMsgIdAndTxt("tsgflow:model", "%s", err);
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  options(nrhs > 1 ? prhs[1] : NULL, &o);
  tsg_sim *sim = NULL;
  st = tsg_sim_create(m, &o, &sim, err, sizeof err);
  if (st) {
    tsg_model_destroy(&m);
    mexErrMsgIdAndTxt("tsgflow:sim", "%s", err);
  }
  plhs[0] = run(m, sim, &o);
  tsg_sim_destroy(&sim);
  tsg_model_destroy(&m);
}
