/* Writing a model with new node positions and rest lengths (equilibrium) or force
 * densities (form finding): a shallow copy of the model "as given" with three arrays
 * replaced, written by the ordinary writer, so every other setting is kept as it is. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/errbuf.h"
#include "statics/statics_impl.h"

static tsg_status save_copy(const tsg_model *m, const double *xyz, const double *values,
                            tsg_rest_kind kind, const char *path, char *err, size_t err_size) {
  if (!m || !path) return tsgi_errf(err, err_size, TSG_ERR_ARG, "save: no model or path");
  for (int i = 0; xyz && i < 3 * m->n_nodes; i++)
    if (!isfinite(xyz[i]))
      return tsgi_errf(err, err_size, TSG_ERR_ARG, "save: node %d is not finite", i / 3 + 1);
  tsg_model tmp = *m;
  double *nodes = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
  tsg_string_def *strings = malloc(sizeof(tsg_string_def) * ((size_t)m->n_strings + 1));
  tsg_constraint_def *cons = malloc(sizeof(tsg_constraint_def) * ((size_t)m->n_cons + 1));
  tsg_status st = TSG_OK;
  if (!nodes || !strings || !cons) {
    st = tsgi_errf(err, err_size, TSG_ERR_NOMEM, "save: out of memory");
    goto done;
  }
  memcpy(nodes, xyz ? xyz : m->node_xyz, sizeof(double) * 3 * (size_t)m->n_nodes);
  if (m->n_strings) memcpy(strings, m->strings, sizeof(tsg_string_def) * (size_t)m->n_strings);
  if (m->n_cons) memcpy(cons, m->cons, sizeof(tsg_constraint_def) * (size_t)m->n_cons);
  for (int s = 0; values && s < m->n_strings; s++) {
    strings[s].rest_kind = kind;
    strings[s].rest_value = values[s];
  }
  for (int c = 0; c < m->n_cons; c++)
    if (cons[c].kind == TSG_FIX && cons[c].has_at)
      memcpy(cons[c].at, nodes + 3 * (cons[c].nodes[0] - 1), sizeof cons[c].at);
  tmp.node_xyz = nodes;
  tmp.strings = strings;
  tmp.cons = cons;
  st = tsg_model_save(&tmp, path, err, err_size);
done:
  free(nodes);
  free(strings);
  free(cons);
  return st;
}

tsg_status tsg_model_save_state(const tsg_model *m, const double *xyz, const double *rest_lengths,
                                const char *path, char *err, size_t err_size) {
  return save_copy(m, xyz, rest_lengths, TSG_REST_LENGTH, path, err, err_size);
}

tsg_status tsg_model_save_form(const tsg_model *m, const double *xyz, const double *q,
                               const char *path, char *err, size_t err_size) {
  return save_copy(m, xyz, q, TSG_FORCE_DENSITY, path, err, err_size);
}
