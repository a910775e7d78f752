/* _tsgflow: the module, finalised models (CModel) and the statics. The Python package
 * tsgflow (python/tsgflow/__init__.py) builds the documented API on these. */
#define PYTSG_IMPORT_ARRAY
#include "pytsg.h"

#include <stdlib.h>
#include <string.h>

/* ---- CModel ------------------------------------------------------------------------ */

static void model_dealloc(pytsg_model *self) {
  tsg_model_destroy(&self->m);
  Py_TYPE(self)->tp_free((PyObject *)self);
}

PyObject *pytsg_model_wrap(tsg_model *m) {
  tsg_status st = tsg_model_finalize(m);
  if (st) {
    pytsg_raise(st, tsg_model_error(m));
    tsg_model_destroy(&m);
    return NULL;
  }
  pytsg_model *self = PyObject_New(pytsg_model, &pytsg_model_type);
  if (!self) {
    tsg_model_destroy(&m);
    return NULL;
  }
  self->m = m;
  tsg_model_get_info(m, &self->info);
  return (PyObject *)self;
}

static PyObject *model_nodes(pytsg_model *self, PyObject *unused) {
  (void)unused;
  npy_intp dims[2] = {self->info.nodes, 3};
  PyObject *a = pytsg_array(2, dims, NULL);
  if (a) tsg_model_get_nodes(self->m, PyArray_DATA((PyArrayObject *)a));
  return a;
}

static PyObject *model_rest_lengths(pytsg_model *self, PyObject *unused) {
  (void)unused;
  npy_intp dims[1] = {self->info.strings};
  PyObject *a = pytsg_array(1, dims, NULL);
  if (a) tsg_model_get_rest_lengths(self->m, PyArray_DATA((PyArrayObject *)a));
  return a;
}

/* (bars (B, 2), strings (S, 2)) as 1-based node numbers. */
static PyObject *model_topology(pytsg_model *self, PyObject *unused) {
  (void)unused;
  npy_intp db[2] = {self->info.bars, 2}, ds[2] = {self->info.strings, 2};
  PyObject *b = PyArray_ZEROS(2, db, NPY_INT, 0), *s = PyArray_ZEROS(2, ds, NPY_INT, 0);
  if (!b || !s) {
    Py_XDECREF(b);
    Py_XDECREF(s);
    return NULL;
  }
  tsg_model_get_topology(self->m, PyArray_DATA((PyArrayObject *)b),
                         PyArray_DATA((PyArrayObject *)s));
  return Py_BuildValue("(NN)", b, s);
}

static PyObject *model_info(pytsg_model *self, PyObject *unused) {
  (void)unused;
  const tsg_model_info *i = &self->info;
  return Py_BuildValue("{s:i,s:i,s:i,s:i,s:i,s:i,s:i,s:i}", "nodes", i->nodes, "bars", i->bars,
                       "strings", i->strings, "constraints", i->constraints, "constraint_rows",
                       i->constraint_rows, "dof", i->dof, "coordinates", i->coordinates,
                       "particles", i->particles);
}

/* The model's simulation block: a dict of t_end, output_dt, method, rtol, atol. */
static PyObject *model_sim_options(pytsg_model *self, PyObject *unused) {
  (void)unused;
  tsg_sim_options o;
  tsg_model_sim_options(self->m, &o);
  const char *method = tsg_method_name(o.method);
  return Py_BuildValue("{s:d,s:d,s:s,s:d,s:d}", "t_end", o.t_end, "output_dt", o.output_dt,
                       "method", method ? method : "?", "rtol", o.rtol, "atol", o.atol);
}

static PyObject *model_save(pytsg_model *self, PyObject *args) {
  const char *path;
  if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
  char err[1024];
  tsg_status st = tsg_model_save(self->m, path, err, sizeof err);
  if (st) return pytsg_raise(st, err);
  Py_RETURN_NONE;
}

static PyMethodDef model_methods[] = {
    {"nodes", (PyCFunction)model_nodes, METH_NOARGS, "initial node positions (N, 3), m"},
    {"rest_lengths", (PyCFunction)model_rest_lengths, METH_NOARGS, "string rest lengths, m"},
    {"topology", (PyCFunction)model_topology, METH_NOARGS, "(bar nodes, string nodes), 1-based"},
    {"info", (PyCFunction)model_info, METH_NOARGS, "sizes"},
    {"sim_options", (PyCFunction)model_sim_options, METH_NOARGS, "the simulation block"},
    {"save", (PyCFunction)model_save, METH_VARARGS, "write as tsgflow/1 YAML"},
    {NULL, NULL, 0, NULL}};

PyTypeObject pytsg_model_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_tsgflow.CModel",
    .tp_basicsize = sizeof(pytsg_model),
    .tp_dealloc = (destructor)model_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "a finalised tsgflow model (use tsgflow.Model)",
    .tp_methods = model_methods,
};

/* load(path, text, overrides) -> CModel; path or text may be None. */
static PyObject *py_load(PyObject *self, PyObject *args) {
  (void)self;
  const char *path = NULL, *text = NULL;
  Py_ssize_t text_len = 0;
  PyObject *seq = NULL;
  if (!PyArg_ParseTuple(args, "zz#|O", &path, &text, &text_len, &seq)) return NULL;
  PyObject *fast = seq && seq != Py_None ? PySequence_Fast(seq, "overrides must be a list") : NULL;
  if (seq && seq != Py_None && !fast) return NULL;
  Py_ssize_t n = fast ? PySequence_Fast_GET_SIZE(fast) : 0;
  const char **ov = calloc((size_t)n + 1, sizeof *ov);
  for (Py_ssize_t i = 0; ov && i < n; i++)
    if (!(ov[i] = PyUnicode_AsUTF8(PySequence_Fast_GET_ITEM(fast, i)))) {
      free(ov);
      Py_XDECREF(fast);
      return NULL;
    }
  tsg_model *m = NULL;
  char err[2048];
  tsg_status st =
      ov ? tsg_model_load_ex(path, text, (size_t)text_len, ov, (int)n, &m, err, sizeof err)
         : TSG_ERR_NOMEM;
  free(ov);
  Py_XDECREF(fast);
  if (st) return pytsg_raise(st, err);
  return pytsg_model_wrap(m);
}

static PyObject *py_version(PyObject *self, PyObject *unused) {
  (void)self, (void)unused;
  return PyUnicode_FromString(tsg_version());
}

static PyObject *py_energy_terms(PyObject *self, PyObject *unused) {
  (void)self, (void)unused;
  PyObject *l = PyList_New(pytsg_energy_terms());
  for (int i = 0; l && i < pytsg_energy_terms(); i++)
    PyList_SET_ITEM(l, i, PyUnicode_FromString(pytsg_energy_name(i)));
  return l;
}

/* every name of the one method table (tsg_method_name), in enum order */
static PyObject *py_methods(PyObject *self, PyObject *unused) {
  (void)self, (void)unused;
  PyObject *l = PyList_New(0);
  for (int i = 0; l && tsg_method_name((tsg_method)i); i++) {
    PyObject *s = PyUnicode_FromString(tsg_method_name((tsg_method)i));
    if (!s || PyList_Append(l, s)) Py_CLEAR(l);
    Py_XDECREF(s);
  }
  return l;
}

static PyMethodDef module_methods[] = {
    {"load", py_load, METH_VARARGS, "load(path, text, overrides) -> CModel"},
    {"version", py_version, METH_NOARGS, "library version"},
    {"energy_terms", py_energy_terms, METH_NOARGS, "names of the energy books"},
    {"simulate", (PyCFunction)(void (*)(void))pytsg_simulate, METH_VARARGS | METH_KEYWORDS,
     "simulate(model, ...) -> dict of arrays"},
    {"equilibrium", (PyCFunction)(void (*)(void))pytsg_equilibrium, METH_VARARGS | METH_KEYWORDS,
     "static equilibrium"},
    {"modes", (PyCFunction)(void (*)(void))pytsg_modes, METH_VARARGS | METH_KEYWORDS,
     "modal analysis"},
    {"prestress", (PyCFunction)(void (*)(void))pytsg_prestress, METH_VARARGS | METH_KEYWORDS,
     "self-stress analysis"},
    {"generate", pytsg_generate, METH_VARARGS, "generate(kind, {option: text}) -> (CModel, text)"},
    {"generators", pytsg_generators, METH_NOARGS, "[(kind, options, flags)]"},
    {"methods", py_methods, METH_NOARGS, "names of the integration methods"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {PyModuleDef_HEAD_INIT, .m_name = "_tsgflow",
                                        .m_doc = "C core of the tsgflow package", .m_size = -1,
                                        .m_methods = module_methods};

static int add_error(PyObject *mod, const char *name, PyObject *base, PyObject **out) {
  char full[64];
  snprintf(full, sizeof full, "tsgflow.%s", name);
  *out = PyErr_NewException(full, base, NULL);
  if (!*out) return -1;
  Py_INCREF(*out);
  return PyModule_AddObject(mod, name, *out);
}

PyMODINIT_FUNC PyInit__tsgflow(void);
PyMODINIT_FUNC PyInit__tsgflow(void) {
  import_array();
  if (PyType_Ready(&pytsg_model_type) || PyType_Ready(&pytsg_sim_type)) return NULL;
  PyObject *mod = PyModule_Create(&module_def);
  if (!mod) return NULL;
  PyObject *mbase = NULL, *sbase = NULL;
  if (add_error(mod, "Error", PyExc_Exception, &pytsg_error) ||
      !(mbase = Py_BuildValue("(OO)", pytsg_error, PyExc_ValueError)) ||
      add_error(mod, "ModelError", mbase, &pytsg_model_error) ||
      !(sbase = Py_BuildValue("(OO)", pytsg_error, PyExc_RuntimeError)) ||
      add_error(mod, "SimulationError", sbase, &pytsg_sim_error)) {
    Py_XDECREF(mbase);
    Py_XDECREF(sbase);
    Py_DECREF(mod);
    return NULL;
  }
  Py_DECREF(mbase);
  Py_DECREF(sbase);
  Py_INCREF(&pytsg_model_type);
  Py_INCREF(&pytsg_sim_type);
  if (PyModule_AddObject(mod, "CModel", (PyObject *)&pytsg_model_type) ||
      PyModule_AddObject(mod, "Simulation", (PyObject *)&pytsg_sim_type)) {
    Py_DECREF(mod);
    return NULL;
  }
  return mod;
}
