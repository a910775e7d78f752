/* _tsgflow: errors, arrays and small conversions. */
#include <stddef.h>
#include <string.h>

#include "pytsg.h"

PyObject *pytsg_error, *pytsg_model_error, *pytsg_sim_error;

PyObject *pytsg_raise(tsg_status st, const char *msg) {
  PyObject *cls = pytsg_error;
  if (st == TSG_ERR_INPUT || st == TSG_ERR_IO || st == TSG_ERR_TOO_LARGE ||
      st == TSG_ERR_SINGULAR || st == TSG_ERR_ARG)
    cls = pytsg_model_error;
  else if (st == TSG_ERR_SOLVER || st == TSG_ERR_DIVERGED || st == TSG_ERR_INTERRUPTED)
    cls = pytsg_sim_error;
  else if (st == TSG_ERR_NOMEM)
    return PyErr_NoMemory();
  const char *text = msg && msg[0] ? msg : tsg_status_string(st);
  PyObject *exc = PyObject_CallFunction(cls, "s", text);
  if (!exc) return NULL;
  PyObject *code = PyLong_FromLong((long)st);
  if (code) PyObject_SetAttrString(exc, "status", code);
  Py_XDECREF(code);
  PyErr_SetObject(cls, exc);
  Py_DECREF(exc);
  return NULL;
}

PyObject *pytsg_array(int nd, const npy_intp *dims, const double *data) {
  PyObject *a = PyArray_ZEROS(nd, (npy_intp *)dims, NPY_DOUBLE, 0);
  if (!a || !data) return a;
  memcpy(PyArray_DATA((PyArrayObject *)a), data,
         (size_t)PyArray_SIZE((PyArrayObject *)a) * sizeof(double));
  return a;
}

PyArrayObject *pytsg_doubles(PyObject *obj, npy_intp n, const char *what) {
  PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY(obj, NPY_DOUBLE, 0, 0,
                                                      NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_FORCECAST);
  if (!a) return NULL;
  if (PyArray_SIZE(a) != n) {
    PyErr_Format(PyExc_ValueError, "%s: expected %zd numbers, got %zd", what, (Py_ssize_t)n,
                 (Py_ssize_t)PyArray_SIZE(a));
    Py_DECREF(a);
    return NULL;
  }
  return a;
}

/* The energy books: every term of tsg_energy, in its order. */
static const struct {
  const char *name;
  size_t off;
} energy_terms[] = {
#define E(f)                                                                                       \
  { #f, offsetof(tsg_energy, f) }
    E(kinetic),
    E(strings),
    E(gravity),
    E(ground),
    E(loads),
    E(total),
    E(work_damping),
    E(work_fluid),
    E(work_ground),
    E(work_friction),
    E(work_fluid_dissipation),
    E(work_fluid_exchange),
    E(fluid_kinetic)
#undef E
};

int pytsg_energy_terms(void) {
  return (int)(sizeof energy_terms / sizeof energy_terms[0]);
}

const char *pytsg_energy_name(int i) {
  return energy_terms[i].name;
}

double pytsg_energy_value(const tsg_energy *e, int i) {
  double v;
  memcpy(&v, (const char *)e + energy_terms[i].off, sizeof v);
  return v;
}

PyObject *pytsg_energy_dict(const tsg_energy *e) {
  PyObject *d = PyDict_New();
  for (int i = 0; d && i < pytsg_energy_terms(); i++) {
    PyObject *v = PyFloat_FromDouble(pytsg_energy_value(e, i));
    if (!v || PyDict_SetItemString(d, pytsg_energy_name(i), v)) Py_CLEAR(d);
    Py_XDECREF(v);
  }
  return d;
}

PyObject *pytsg_stats_dict(const tsg_stats *s) {
  return Py_BuildValue("{s:l,s:l,s:l,s:l,s:l,s:d,s:d,s:N,s:d}", "steps", s->steps, "rhs_evals",
                       s->rhs_evals, "failed_steps", s->failed_steps, "events", s->events,
                       "storm_steps", s->storm_steps, "max_bar_length_error",
                       s->max_bar_length_error, "max_constraint_error", s->max_constraint_error,
                       "first_ground_contact",
                       s->first_ground_contact >= 0 ? PyFloat_FromDouble(s->first_ground_contact)
                                                    : (Py_INCREF(Py_None), Py_None),
                       "last_step", s->last_step);
}

static int parse_name(PyObject *name, const char *what, const char *const *names, int count,
                      int *out) {
  if (!name || name == Py_None) return 0;
  const char *s = PyUnicode_Check(name) ? PyUnicode_AsUTF8(name) : NULL;
  if (!s) {
    PyErr_Format(PyExc_TypeError, "%s must be a string", what);
    return -1;
  }
  for (int i = 0; i < count; i++)
    if (!strcmp(s, names[i])) return *out = i, 0;
  PyErr_Format(PyExc_ValueError, "unknown %s '%s'", what, s);
  return -1;
}

/* the one method table (tsg_method_from_name): a name there that the library refuses
   (fehlberg78) is refused by tsg_sim_create with its reason */
int pytsg_method(PyObject *name, tsg_method *out) {
  if (!name || name == Py_None) return 0;
  const char *s = PyUnicode_Check(name) ? PyUnicode_AsUTF8(name) : NULL;
  if (!s) {
    PyErr_SetString(PyExc_TypeError, "method must be a string");
    return -1;
  }
  if (tsg_method_from_name(s, out) == TSG_OK) return 0;
  PyErr_Format(PyExc_ValueError, "unknown method '%s'", s);
  return -1;
}

int pytsg_solver(PyObject *name, tsg_solver *out) {
  static const char *const names[] = {"auto", "lu", "pi", "sparse"};
  int v = (int)*out;
  if (parse_name(name, "solver", names, 4, &v)) return -1;
  *out = (tsg_solver)v;
  return 0;
}
