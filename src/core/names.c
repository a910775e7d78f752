/* The one table of method and solver names (tsgflow.h). A new tsg_method or tsg_solver
 * value gets its name here and nowhere else. */
#include <string.h>

#include "tsgflow.h"

static const char *const method_names[] = {
    [TSG_METHOD_DP45] = "dp45",
    [TSG_METHOD_VERNER65] = "verner65",
    [TSG_METHOD_FEHLBERG78] = "fehlberg78",
    [TSG_METHOD_BDF] = "bdf",
    [TSG_METHOD_RK4] = "rk4",
    [TSG_METHOD_VERLET] = "verlet",
    [TSG_METHOD_AUTO] = "auto",
};

static const char *const solver_names[] = {
    [TSG_SOLVER_AUTO] = "auto",
    [TSG_SOLVER_LU] = "lu",
    [TSG_SOLVER_PI] = "pi",
    [TSG_SOLVER_SPARSE] = "sparse",
};

#define COUNT(a) (int)(sizeof(a) / sizeof((a)[0]))

static int find(const char *const *names, int n, const char *name) {
  for (int i = 0; name && i < n; i++)
    if (names[i] && !strcmp(names[i], name)) return i;
  return -1;
}

const char *tsg_method_name(tsg_method method) {
  const int i = (int)method;
  return i >= 0 && i < COUNT(method_names) ? method_names[i] : NULL;
}

tsg_status tsg_method_from_name(const char *name, tsg_method *out) {
  const int i = find(method_names, COUNT(method_names), name);
  if (i < 0 || !out) return TSG_ERR_ARG;
  *out = (tsg_method)i;
  return TSG_OK;
}

const char *tsg_solver_name(tsg_solver solver) {
  const int i = (int)solver;
  return i >= 0 && i < COUNT(solver_names) ? solver_names[i] : NULL;
}

tsg_status tsg_solver_from_name(const char *name, tsg_solver *out) {
  const int i = find(solver_names, COUNT(solver_names), name);
  if (i < 0 || !out) return TSG_ERR_ARG;
  *out = (tsg_solver)i;
  return TSG_OK;
}
