/* _tsgflow: equilibrium, modes and prestress (include/tsgflow_statics.h). */
#include "pytsg.h"

static int model_arg(PyObject *obj, pytsg_model **out) {
  if (!PyObject_TypeCheck(obj, &pytsg_model_type)) {
    PyErr_SetString(PyExc_TypeError, "expected a tsgflow model");
    return -1;
  }
  *out = (pytsg_model *)obj;
  return 0;
}

static PyObject *vec(npy_intp n, const double *d) {
  npy_intp dims[1] = {n};
  return pytsg_array(1, dims, d);
}

static PyObject *nodes3(npy_intp n, const double *d) {
  npy_intp dims[2] = {n, 3};
  return pytsg_array(2, dims, d);
}

PyObject *pytsg_equilibrium(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  static char *kwlist[] = {"model", "max_iterations", "tolerance", "update_rest_lengths", NULL};
  PyObject *mo;
  pytsg_model *pm;
  tsg_equilibrium_options o = tsg_default_equilibrium_options();
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|idp", kwlist, &mo, &o.max_iterations, &o.tolerance,
                                   &o.update_rest_lengths) ||
      model_arg(mo, &pm))
    return NULL;
  tsg_equilibrium_result r = {0};
  char err[1024] = "";
  tsg_status st;
  Py_BEGIN_ALLOW_THREADS st = tsg_equilibrium(pm->m, &o, &r, err, sizeof err);
  Py_END_ALLOW_THREADS if (st) {
    tsg_equilibrium_result_free(&r);
    return pytsg_raise(st, err);
  }
  PyObject *d = Py_BuildValue(
      "{s:N,s:N,s:N,s:N,s:d,s:d,s:d,s:i,s:i}", "positions", nodes3(r.nodes, r.xyz), "rest_lengths",
      vec(r.strings, r.rest_lengths), "tensions", vec(r.strings, r.tensions), "bar_forces",
      vec(r.bars, r.bar_forces), "residual", r.residual, "force_scale", r.force_scale, "max_move",
      r.max_move, "iterations", r.iterations, "slack", r.slack);
  tsg_equilibrium_result_free(&r);
  return d;
}

/* frequencies, damped frequencies, damping ratios, effective masses and shapes of modes */
static PyObject *mode_set(const tsg_mode *m, int count, int nodes) {
  npy_intp d1[1] = {count}, d2[2] = {count, 3}, d3[3] = {count, nodes, 3};
  PyObject *f = pytsg_array(1, d1, NULL), *fd = pytsg_array(1, d1, NULL);
  PyObject *z = pytsg_array(1, d1, NULL), *em = pytsg_array(2, d2, NULL);
  PyObject *sh = pytsg_array(3, d3, NULL);
  if (!f || !fd || !z || !em || !sh) {
    Py_XDECREF(f), Py_XDECREF(fd), Py_XDECREF(z), Py_XDECREF(em), Py_XDECREF(sh);
    return NULL;
  }
  double *pf = PyArray_DATA((PyArrayObject *)f), *pd = PyArray_DATA((PyArrayObject *)fd);
  double *pz = PyArray_DATA((PyArrayObject *)z), *pe = PyArray_DATA((PyArrayObject *)em);
  double *ps = PyArray_DATA((PyArrayObject *)sh);
  for (int i = 0; i < count; i++) {
    pf[i] = m[i].frequency_hz;
    pd[i] = m[i].damped_frequency_hz;
    pz[i] = m[i].damping_ratio;
    for (int k = 0; k < 3; k++)
      pe[3 * i + k] = m[i].effective_mass[k];
    for (int k = 0; k < 3 * nodes; k++)
      ps[(size_t)3 * (size_t)nodes * (size_t)i + (size_t)k] = m[i].shape[k];
  }
  return Py_BuildValue("{s:N,s:N,s:N,s:N,s:N}", "frequency_hz", f, "damped_frequency_hz", fd,
                       "damping_ratio", z, "effective_mass", em, "shapes", sh);
}

PyObject *pytsg_modes(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  static char *kwlist[] = {"model", "at_given_state", "vacuum", "zero_tol", NULL};
  PyObject *mo;
  pytsg_model *pm;
  tsg_modes_options o = tsg_default_modes_options();
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|ppd", kwlist, &mo, &o.at_given_state, &o.vacuum,
                                   &o.zero_tol) ||
      model_arg(mo, &pm))
    return NULL;
  tsg_modes_result r = {0};
  char err[1024] = "";
  tsg_status st;
  Py_BEGIN_ALLOW_THREADS st = tsg_modes(pm->m, &o, &r, err, sizeof err);
  Py_END_ALLOW_THREADS if (st) {
    tsg_modes_result_free(&r);
    return pytsg_raise(st, err);
  }
  PyObject *d = Py_BuildValue(
      "{s:N,s:N,s:N,s:N,s:d,s:O}", "modes", mode_set(r.modes, r.count, r.nodes), "zero_modes",
      mode_set(r.zero_modes, r.zero_count, r.nodes), "unstable",
      mode_set(r.unstable, r.unstable_count, r.nodes), "positions", nodes3(r.nodes, r.xyz),
      "residual", r.residual, "in_fluid", r.in_fluid ? Py_True : Py_False);
  tsg_modes_result_free(&r);
  return d;
}

PyObject *pytsg_prestress(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  static char *kwlist[] = {"model", "positions", "target_force", "rank_tol", NULL};
  PyObject *mo, *pos = Py_None;
  pytsg_model *pm;
  tsg_prestress_options o = tsg_default_prestress_options();
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|Odd", kwlist, &mo, &pos, &o.target_force,
                                   &o.rank_tol) ||
      model_arg(mo, &pm))
    return NULL;
  PyArrayObject *xa = NULL;
  if (pos != Py_None && !(xa = pytsg_doubles(pos, 3 * (npy_intp)pm->info.nodes, "positions")))
    return NULL;
  tsg_prestress_result r = {0};
  char err[1024] = "";
  tsg_status st;
  const double *xyz = xa ? PyArray_DATA(xa) : NULL;
  Py_BEGIN_ALLOW_THREADS st = tsg_prestress(pm->m, xyz, &o, &r, err, sizeof err);
  Py_END_ALLOW_THREADS Py_XDECREF(xa);
  if (st) {
    tsg_prestress_result_free(&r);
    return pytsg_raise(st, err);
  }
  npy_intp db[2] = {r.self_stress_states, r.members}; /* column-major members × s */
  PyObject *basis = pytsg_array(2, db, r.basis);
  PyObject *d = Py_BuildValue(
      "{s:i,s:i,s:i,s:i,s:i,s:i,s:O,s:O,s:d,s:N,s:N,s:N}", "members", r.members, "dof", r.dof,
      "rank", r.rank, "rigid_body_modes", r.rigid_body_modes, "self_stress_states",
      r.self_stress_states, "mechanisms", r.mechanisms, "maxwell_ok",
      r.maxwell_ok ? Py_True : Py_False, "feasible", r.feasible ? Py_True : Py_False, "margin",
      r.margin, "force_densities", vec(r.members, r.force_densities), "basis",
      basis ? PyArray_Transpose((PyArrayObject *)basis, NULL) : NULL, "singular_values",
      vec(r.n_singular, r.singular_values));
  Py_XDECREF(basis);
  tsg_prestress_result_free(&r);
  return d;
}
