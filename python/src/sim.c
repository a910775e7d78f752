/* _tsgflow: simulate() and the Simulation type. The GIL is released while the C library
 * integrates and taken again for a Python controller. */
#include <math.h>
#include <string.h>
#include <time.h>

#include "pytsg.h"

/* ---- controllers written in Python -------------------------------------------------- */

typedef struct {
  PyObject *fn;            /* callable(t, positions, velocities) -> rest lengths */
  PyObject *et, *ev, *etb; /* the first exception it raised */
  int nodes, strings;
} pyctl;

static void ctl_clear(pyctl *c) {
  Py_CLEAR(c->fn);
  Py_CLEAR(c->et);
  Py_CLEAR(c->ev);
  Py_CLEAR(c->etb);
}

/* Re-raise what the controller raised; returns nonzero if it did. */
static int ctl_reraise(pyctl *c) {
  if (!c->et) return 0;
  PyErr_Restore(c->et, c->ev, c->etb);
  c->et = c->ev = c->etb = NULL;
  return 1;
}

static int ctl_call_locked(pyctl *c, double t, const double *xyz, const double *vel, double *rest) {
  npy_intp dims[2] = {c->nodes, 3};
  PyObject *p = pytsg_array(2, dims, xyz), *v = pytsg_array(2, dims, vel), *r = NULL;
  if (p && v) r = PyObject_CallFunction(c->fn, "dOO", t, p, v);
  Py_XDECREF(p);
  Py_XDECREF(v);
  if (!r) return -1;
  PyArrayObject *a = pytsg_doubles(r, c->strings, "controller: rest lengths");
  Py_DECREF(r);
  if (!a) return -1;
  memcpy(rest, PyArray_DATA(a), sizeof(double) * (size_t)c->strings);
  Py_DECREF(a);
  return 0;
}

static int ctl_trampoline(double t, const double *xyz, const double *vel, double *rest,
                          void *user) {
  pyctl *c = user;
  if (c->et) return -1; /* stop: an exception is pending */
  PyGILState_STATE g = PyGILState_Ensure();
  int rc = ctl_call_locked(c, t, xyz, vel, rest);
  if (rc) PyErr_Fetch(&c->et, &c->ev, &c->etb);
  PyGILState_Release(g);
  return rc;
}

static int ctl_set(pyctl *c, tsg_sim *sim, PyObject *fn) {
  if (fn && fn != Py_None && !PyCallable_Check(fn)) {
    PyErr_SetString(PyExc_TypeError, "controller must be callable(t, positions, velocities)");
    return -1;
  }
  Py_CLEAR(c->fn);
  if (!fn || fn == Py_None) return tsg_sim_set_controller(sim, NULL, NULL) ? -1 : 0;
  Py_INCREF(fn);
  c->fn = fn;
  return tsg_sim_set_controller(sim, ctl_trampoline, c) ? -1 : 0;
}

/* ---- options -------------------------------------------------------------------------- */

static int opt_double(PyObject *o, const char *name, double *out) {
  if (!o || o == Py_None) return 0;
  double x = PyFloat_AsDouble(o);
  if (x == -1.0 && PyErr_Occurred()) return -1;
  if (!(x > 0) || !isfinite(x)) {
    PyErr_Format(PyExc_ValueError, "%s must be a finite number > 0", name);
    return -1;
  }
  *out = x;
  return 0;
}

/* The model's options with the keyword overrides (None: the model's). */
static int sim_options(pytsg_model *pm, PyObject *t_end, PyObject *dt, PyObject *method,
                       PyObject *rtol, PyObject *atol, PyObject *solver, tsg_sim_options *o) {
  tsg_model_sim_options(pm->m, o);
  return opt_double(t_end, "t_end", &o->t_end) || opt_double(dt, "output_dt", &o->output_dt) ||
                 opt_double(rtol, "rtol", &o->rtol) || opt_double(atol, "atol", &o->atol) ||
                 pytsg_method(method, &o->method) || pytsg_solver(solver, &o->solver)
             ? -1
             : 0;
}

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- simulate() ----------------------------------------------------------------------- */

typedef struct {
  PyObject *time, *pos, *vel, *ten, *energy; /* arrays of T rows */
  double *t, *x, *v, *s, *e;
  long rows, cap;
} rows_buf;

static int rows_alloc(rows_buf *b, long T, int N, int S, int E) {
  npy_intp d1[1] = {T}, d3[3] = {T, N, 3}, ds[2] = {T, S}, de[2] = {T, E};
  b->time = pytsg_array(1, d1, NULL);
  b->pos = pytsg_array(3, d3, NULL);
  b->vel = pytsg_array(3, d3, NULL);
  b->ten = pytsg_array(2, ds, NULL);
  b->energy = pytsg_array(2, de, NULL);
  if (!b->time || !b->pos || !b->vel || !b->ten || !b->energy) return -1;
  b->t = PyArray_DATA((PyArrayObject *)b->time);
  b->x = PyArray_DATA((PyArrayObject *)b->pos);
  b->v = PyArray_DATA((PyArrayObject *)b->vel);
  b->s = PyArray_DATA((PyArrayObject *)b->ten);
  b->e = PyArray_DATA((PyArrayObject *)b->energy);
  b->rows = 0;
  b->cap = T;
  return 0;
}

static void rows_free(rows_buf *b) {
  Py_XDECREF(b->time);
  Py_XDECREF(b->pos);
  Py_XDECREF(b->vel);
  Py_XDECREF(b->ten);
  Py_XDECREF(b->energy);
}

/* Cut the arrays to the rows written (a failed run keeps them). */
static PyObject *rows_cut(PyObject *a, long rows) {
  PyObject *stop = PyLong_FromLong(rows), *idx = stop ? PySlice_New(NULL, stop, NULL) : NULL, *r;
  Py_XDECREF(stop);
  if (!idx) return NULL;
  r = PyObject_GetItem(a, idx);
  Py_DECREF(idx);
  return r;
}

static void record_row(tsg_sim *sim, rows_buf *b, double t, int N, int S) {
  long k = b->rows++;
  int E = pytsg_energy_terms();
  tsg_energy en;
  b->t[k] = t;
  tsg_sim_get_state(sim, b->x + (size_t)k * 3 * (size_t)N, b->v + (size_t)k * 3 * (size_t)N);
  tsg_sim_get_tensions(sim, b->s + (size_t)k * (size_t)S);
  tsg_sim_get_energy(sim, &en);
  for (int i = 0; i < E; i++)
    b->e[(size_t)k * (size_t)E + (size_t)i] = pytsg_energy_value(&en, i);
}

/* The output times of the CLI's run: k·dt up to t_end, t_end itself last. */
static double row_time(long k, long K, int extra, const tsg_sim_options *o) {
  double t = k <= K ? (double)k * o->output_dt : o->t_end;
  return k == K && !extra ? o->t_end : t;
}

/* Integrate row by row, the GIL released during each advance. */
static tsg_status run_rows(tsg_sim *sim, pyctl *ctl, rows_buf *b, const tsg_sim_options *o, long K,
                           int extra, const tsg_model_info *info) {
  for (long k = 0; k <= K + extra; k++) {
    double t = row_time(k, K, extra, o);
    tsg_status st;
    Py_BEGIN_ALLOW_THREADS st = tsg_sim_advance(sim, t);
    Py_END_ALLOW_THREADS if (st) return st;
    record_row(sim, b, t, info->nodes, info->strings);
    if (ctl->et) return TSG_ERR_SOLVER; /* raised by a getter's controller call */
    if (PyErr_CheckSignals()) return TSG_ERR_INTERRUPTED;
  }
  return TSG_OK;
}

static PyObject *sim_result(tsg_sim *sim, rows_buf *b, tsg_status st, const tsg_energy *e0,
                            double wall) {
  tsg_stats stats;
  tsg_energy e1;
  tsg_sim_get_stats(sim, &stats);
  tsg_sim_get_energy(sim, &e1);
  const char *status = st == TSG_OK ? "ok" : st == TSG_ERR_INTERRUPTED ? "interrupted" : "failed";
  return Py_BuildValue(
      "{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:s,s:s,s:d,s:d}", "time", rows_cut(b->time, b->rows),
      "positions", rows_cut(b->pos, b->rows), "velocities", rows_cut(b->vel, b->rows), "tensions",
      rows_cut(b->ten, b->rows), "energy", rows_cut(b->energy, b->rows), "stats",
      pytsg_stats_dict(&stats), "energy_initial", pytsg_energy_dict(e0), "energy_final",
      pytsg_energy_dict(&e1), "status", status, "reason", st ? tsg_sim_error(sim) : "",
      "wall_seconds", wall, "t_reached", b->rows ? b->t[b->rows - 1] : 0.0);
}

PyObject *pytsg_simulate(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  static char *kwlist[] = {"model", "t_end",  "output_dt",  "method", "rtol",
                           "atol",  "solver", "controller", NULL};
  PyObject *mo, *t_end = NULL, *dt = NULL, *method = NULL, *rtol = NULL, *atol = NULL;
  PyObject *solver = NULL, *fn = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O!|OOOOOOO", kwlist, &pytsg_model_type, &mo, &t_end,
                                   &dt, &method, &rtol, &atol, &solver, &fn))
    return NULL;
  pytsg_model *pm = (pytsg_model *)mo;
  tsg_sim_options o;
  if (sim_options(pm, t_end, dt, method, rtol, atol, solver, &o)) return NULL;
  tsg_sim *sim = NULL;
  char err[1024];
  tsg_status st = tsg_sim_create(pm->m, &o, &sim, err, sizeof err);
  if (st) return pytsg_raise(st, err);
  pyctl ctl = {NULL, NULL, NULL, NULL, pm->info.nodes, pm->info.strings};
  long K = (long)floor(o.t_end / o.output_dt + 1e-9);
  int extra = fabs((double)K * o.output_dt - o.t_end) > 1e-9 * o.t_end;
  rows_buf b;
  memset(&b, 0, sizeof b);
  PyObject *res = NULL;
  if (!ctl_set(&ctl, sim, fn) &&
      !rows_alloc(&b, K + 1 + extra, pm->info.nodes, pm->info.strings, pytsg_energy_terms())) {
    tsg_energy e0;
    tsg_sim_get_energy(sim, &e0);
    double w0 = wall_now();
    st = run_rows(sim, &ctl, &b, &o, K, extra, &pm->info);
    if (!ctl_reraise(&ctl) && !PyErr_Occurred())
      res = sim_result(sim, &b, st, &e0, wall_now() - w0);
  }
  rows_free(&b);
  tsg_sim_destroy(&sim);
  ctl_clear(&ctl);
  return res;
}

/* ---- Simulation ----------------------------------------------------------------------- */

typedef struct {
  PyObject_HEAD pytsg_model *model;
  tsg_sim *sim;
  pyctl ctl;
} pysim;

static int simobj_init(pysim *self, PyObject *args, PyObject *kw) {
  static char *kwlist[] = {"model",  "method",     "rtol",  "atol",
                           "solver", "controller", "t_end", NULL};
  PyObject *mo, *method = NULL, *rtol = NULL, *atol = NULL, *solver = NULL, *fn = NULL;
  PyObject *t_end = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O!|OOOOOO", kwlist, &pytsg_model_type, &mo, &method,
                                   &rtol, &atol, &solver, &fn, &t_end))
    return -1;
  if (self->sim) {
    PyErr_SetString(PyExc_RuntimeError, "Simulation already initialised");
    return -1;
  }
  pytsg_model *pm = (pytsg_model *)mo;
  tsg_sim_options o;
  if (sim_options(pm, t_end, NULL, method, rtol, atol, solver, &o)) return -1;
  char err[1024];
  tsg_status st = tsg_sim_create(pm->m, &o, &self->sim, err, sizeof err);
  if (st) return pytsg_raise(st, err), -1;
  Py_INCREF(pm);
  self->model = pm;
  self->ctl.nodes = pm->info.nodes;
  self->ctl.strings = pm->info.strings;
  return ctl_set(&self->ctl, self->sim, fn);
}

static void simobj_dealloc(pysim *self) {
  tsg_sim_destroy(&self->sim);
  ctl_clear(&self->ctl);
  Py_XDECREF(self->model);
  Py_TYPE(self)->tp_free((PyObject *)self);
}

static int ready(pysim *self) {
  if (self->sim) return 0;
  PyErr_SetString(PyExc_RuntimeError, "Simulation not initialised");
  return -1;
}

static PyObject *simobj_advance(pysim *self, PyObject *args) {
  double t;
  if (!PyArg_ParseTuple(args, "d", &t) || ready(self)) return NULL;
  tsg_status st;
  Py_BEGIN_ALLOW_THREADS st = tsg_sim_advance(self->sim, t);
  Py_END_ALLOW_THREADS if (ctl_reraise(&self->ctl)) return NULL;
  if (st) return pytsg_raise(st, tsg_sim_error(self->sim));
  return PyFloat_FromDouble(tsg_sim_time(self->sim));
}

static PyObject *simobj_state(pysim *self, void *closure) {
  (void)closure;
  if (ready(self)) return NULL;
  npy_intp dims[2] = {self->ctl.nodes, 3};
  PyObject *p = pytsg_array(2, dims, NULL), *v = pytsg_array(2, dims, NULL);
  if (!p || !v) {
    Py_XDECREF(p);
    Py_XDECREF(v);
    return NULL;
  }
  tsg_sim_get_state(self->sim, PyArray_DATA((PyArrayObject *)p), PyArray_DATA((PyArrayObject *)v));
  return Py_BuildValue("(NN)", p, v);
}

static PyObject *simobj_time(pysim *self, void *closure) {
  (void)closure;
  return ready(self) ? NULL : PyFloat_FromDouble(tsg_sim_time(self->sim));
}

/* A per-string getter that may call the controller. */
static PyObject *strings_get(pysim *self, tsg_status (*get)(const tsg_sim *, double *)) {
  if (ready(self)) return NULL;
  npy_intp dims[1] = {self->ctl.strings};
  PyObject *a = pytsg_array(1, dims, NULL);
  if (!a) return NULL;
  tsg_status st = get(self->sim, PyArray_DATA((PyArrayObject *)a));
  if (ctl_reraise(&self->ctl) || st) {
    Py_DECREF(a);
    return st && !PyErr_Occurred() ? pytsg_raise(st, tsg_sim_error(self->sim)) : NULL;
  }
  return a;
}

static PyObject *simobj_tensions(pysim *self, void *closure) {
  (void)closure;
  return strings_get(self, tsg_sim_get_tensions);
}

static PyObject *simobj_rest(pysim *self, void *closure) {
  (void)closure;
  return strings_get(self, tsg_sim_get_rest_lengths);
}

static PyObject *simobj_energy(pysim *self, void *closure) {
  (void)closure;
  if (ready(self)) return NULL;
  tsg_energy e;
  tsg_status st = tsg_sim_get_energy(self->sim, &e);
  if (ctl_reraise(&self->ctl)) return NULL;
  return st ? pytsg_raise(st, tsg_sim_error(self->sim)) : pytsg_energy_dict(&e);
}

static PyObject *simobj_stats(pysim *self, void *closure) {
  (void)closure;
  if (ready(self)) return NULL;
  tsg_stats s;
  tsg_sim_get_stats(self->sim, &s);
  return pytsg_stats_dict(&s);
}

static PyObject *simobj_set_rest(pysim *self, PyObject *arg) {
  if (ready(self)) return NULL;
  PyArrayObject *a = pytsg_doubles(arg, self->ctl.strings, "rest lengths");
  if (!a) return NULL;
  tsg_status st = tsg_sim_set_rest_lengths(self->sim, PyArray_DATA(a));
  Py_DECREF(a);
  if (st)
    return pytsg_raise(st, tsg_sim_error(self->sim)[0] ? tsg_sim_error(self->sim)
                                                       : "rest lengths must be > 0");
  Py_RETURN_NONE;
}

static PyObject *simobj_set_controller(pysim *self, PyObject *arg) {
  if (ready(self) || ctl_set(&self->ctl, self->sim, arg)) return NULL;
  Py_RETURN_NONE;
}

static PyObject *simobj_set_state(pysim *self, PyObject *args) {
  PyObject *po, *vo = Py_None;
  if (!PyArg_ParseTuple(args, "O|O", &po, &vo) || ready(self)) return NULL;
  npy_intp n = 3 * (npy_intp)self->ctl.nodes;
  PyArrayObject *p = pytsg_doubles(po, n, "positions"), *v = NULL;
  if (!p || (vo != Py_None && !(v = pytsg_doubles(vo, n, "velocities")))) {
    Py_XDECREF(p);
    return NULL;
  }
  tsg_status st = tsg_sim_set_state(self->sim, PyArray_DATA(p), v ? PyArray_DATA(v) : NULL);
  Py_DECREF(p);
  Py_XDECREF(v);
  if (st) return pytsg_raise(st, tsg_sim_error(self->sim));
  Py_RETURN_NONE;
}

static PyMethodDef simobj_methods[] = {
    {"advance", (PyCFunction)simobj_advance, METH_VARARGS,
     "advance(t): integrate to time t (s); returns the time reached"},
    {"set_rest_lengths", (PyCFunction)simobj_set_rest, METH_O,
     "set_rest_lengths(l0): the strings' rest lengths from now on (a step change)"},
    {"set_controller", (PyCFunction)simobj_set_controller, METH_O,
     "set_controller(fn or None): fn(t, positions, velocities) -> rest lengths"},
    {"set_state", (PyCFunction)simobj_set_state, METH_VARARGS,
     "set_state(positions, velocities=None)"},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef simobj_getset[] = {
    {"state", (getter)simobj_state, NULL, "(positions (N, 3), velocities (N, 3))", NULL},
    {"time", (getter)simobj_time, NULL, "current simulated time, s", NULL},
    {"tensions", (getter)simobj_tensions, NULL, "string tensions, N", NULL},
    {"rest_lengths", (getter)simobj_rest, NULL, "rest lengths in force, m", NULL},
    {"energy", (getter)simobj_energy, NULL, "energy books, J", NULL},
    {"stats", (getter)simobj_stats, NULL, "counters and errors", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

PyTypeObject pytsg_sim_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "tsgflow.Simulation",
    .tp_basicsize = sizeof(pysim),
    .tp_dealloc = (destructor)simobj_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "Simulation(model, method=None, rtol=None, atol=None, solver=None, "
              "controller=None, t_end=None): a simulation to step with advance(t)",
    .tp_methods = simobj_methods,
    .tp_getset = simobj_getset,
    .tp_init = (initproc)simobj_init,
    .tp_new = PyType_GenericNew,
};
