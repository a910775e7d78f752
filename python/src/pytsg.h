/* The CPython extension _tsgflow over the public C API (include/tsgflow.h): shared
 * declarations of its three files (module.c: module, models, statics; sim.c: simulate
 * and the Simulation type; util.c: errors and arrays). */
#ifndef PYTSG_H
#define PYTSG_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL tsgflow_ARRAY_API
#ifndef PYTSG_IMPORT_ARRAY
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include "tsgflow.h"

/* A finalised model (Python type _tsgflow.CModel). */
typedef struct {
  PyObject_HEAD tsg_model *m;
  tsg_model_info info;
} pytsg_model;

extern PyTypeObject pytsg_model_type;
extern PyTypeObject pytsg_sim_type;
extern PyObject *pytsg_error, *pytsg_model_error, *pytsg_sim_error;

/* Raise the exception for a status with a message (model errors: ModelError). */
PyObject *pytsg_raise(tsg_status st, const char *msg);
/* A new CModel owning @p m (finalised here); NULL with an exception on failure. */
PyObject *pytsg_model_wrap(tsg_model *m);
/* A new float64 array of the given shape, copied from @p data (may be NULL: zeros). */
PyObject *pytsg_array(int nd, const npy_intp *dims, const double *data);
/* A C-contiguous float64 copy of @p obj with @p n elements; NULL with TypeError/ValueError. */
PyArrayObject *pytsg_doubles(PyObject *obj, npy_intp n, const char *what);
/* The energy books as a dict of floats. */
PyObject *pytsg_energy_dict(const tsg_energy *e);
/* Number of energy terms and the name and value of term i. */
int pytsg_energy_terms(void);
const char *pytsg_energy_name(int i);
double pytsg_energy_value(const tsg_energy *e, int i);
/* Counters as a dict. */
PyObject *pytsg_stats_dict(const tsg_stats *s);
/* Parse a method or solver name (NULL/None: keep *out); -1 with ValueError. */
int pytsg_method(PyObject *name, tsg_method *out);
int pytsg_solver(PyObject *name, tsg_solver *out);

/* sim.c */
PyObject *pytsg_simulate(PyObject *self, PyObject *args, PyObject *kw);
/* module.c: the statics */
PyObject *pytsg_equilibrium(PyObject *self, PyObject *args, PyObject *kw);
PyObject *pytsg_modes(PyObject *self, PyObject *args, PyObject *kw);
PyObject *pytsg_prestress(PyObject *self, PyObject *args, PyObject *kw);
/* generate.c: the generators */
PyObject *pytsg_generate(PyObject *self, PyObject *args);
PyObject *pytsg_generators(PyObject *self, PyObject *unused);

#endif
