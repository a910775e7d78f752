/* _tsgflow.generate(kind, {option: text}) -> (CModel, YAML text): the generators of
 * `tsgflow generate KIND` (genopts.c holds their option table); "name" is the model name
 * written to the text, as the CLI's --name. */
#include <string.h>

#include "genopts.h"
#include "pytsg.h"

/* Apply every option of the dict (values already text, see tsgflow/_generate.py). */
static int apply(genopts *g, PyObject *opts, const char **name, char *err, size_t n) {
  PyObject *k, *v;
  Py_ssize_t pos = 0;
  while (PyDict_Next(opts, &pos, &k, &v)) {
    const char *ks = PyUnicode_AsUTF8(k), *vs = PyUnicode_AsUTF8(v);
    if (!ks || !vs) return -1;
    if (!strcmp(ks, "name")) {
      *name = vs;
      continue;
    }
    if (genopts_set(g, ks, vs, err, n)) {
      PyErr_Format(PyExc_ValueError, "tsgflow.generate(\"%s\"): %s", genopts_kind_name(g->kind),
                   err);
      return -1;
    }
  }
  return 0;
}

static PyObject *finish(tsg_model *m, const char *name) {
  tsg_save_options so = tsg_default_save_options();
  so.name = name;
  char *text = NULL;
  size_t len = 0;
  PyObject *c = pytsg_model_wrap(m); /* finalises m (or raises, freeing it) */
  if (!c) return NULL;
  tsg_status st = tsg_model_to_yaml(((pytsg_model *)c)->m, &so, &text, &len);
  if (st) {
    Py_DECREF(c);
    return pytsg_raise(st, NULL);
  }
  PyObject *r = Py_BuildValue("(Ns#)", c, text, (Py_ssize_t)len);
  tsg_free(text);
  return r;
}

PyObject *pytsg_generate(PyObject *self, PyObject *args) {
  (void)self;
  const char *kind, *name = NULL;
  PyObject *opts;
  if (!PyArg_ParseTuple(args, "sO!", &kind, &PyDict_Type, &opts)) return NULL;
  genopts g;
  char err[1024] = "";
  if (genopts_init(&g, kind, err, sizeof err)) {
    PyErr_Format(PyExc_ValueError, "tsgflow.generate: %s", err);
    return NULL;
  }
  if (apply(&g, opts, &name, err, sizeof err)) return NULL;
  tsg_model *m = NULL;
  tsg_status st = genopts_run(&g, &m, err, sizeof err);
  if (st) return pytsg_raise(st, err);
  return finish(m, name);
}

/* generators() -> [(kind, [option names], [flag names])] */
PyObject *pytsg_generators(PyObject *self, PyObject *unused) {
  (void)self, (void)unused;
  PyObject *l = PyList_New(0);
  genopts g;
  char err[128];
  for (int k = 0; l && genopts_kind_name(k); k++) {
    genopts_init(&g, genopts_kind_name(k), err, sizeof err);
    PyObject *names = PyList_New(0), *flags = PyList_New(0);
    for (int i = 0; names && flags && genopts_option_name(&g, i); i++) {
      const char *o = genopts_option_name(&g, i);
      PyObject *s = PyUnicode_FromString(o);
      if (!s || PyList_Append(genopts_is_flag(&g, o) ? flags : names, s)) Py_CLEAR(names);
      Py_XDECREF(s);
    }
    PyObject *t =
        names && flags ? Py_BuildValue("(sNN)", genopts_kind_name(k), names, flags) : NULL;
    if (!t) Py_XDECREF(names), Py_XDECREF(flags);
    if (!t || PyList_Append(l, t)) Py_CLEAR(l);
    Py_XDECREF(t);
  }
  return l;
}
