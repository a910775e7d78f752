/* Output options: defaults, storage with a model, names of quantities and formats. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/output_impl.h"

const tsgo_quantity tsgo_quantities[TSGO_NQ] = {
    {TSG_Q_POSITIONS, "positions", "/nodes/position", "m", 'n', 3},
    {TSG_Q_VELOCITIES, "velocities", "/nodes/velocity", "m/s", 'n', 3},
    {TSG_Q_TENSIONS, "tensions", "/strings/tension", "N", 's', 1},
    {TSG_Q_BAR_FORCES, "bar_forces", "/bars/force", "N", 'b', 1},
    {TSG_Q_CONSTRAINT_FORCES, "constraint_forces", "/constraints/force", "N", 'c', 1},
    {TSG_Q_FLUID_FORCES, "fluid_forces", "/bars/fluid_force", "N", 'b', 3},
    {TSG_Q_ENERGY, "energy", "", "J", 'e', 1},
    {TSG_Q_CONTACTS, "contacts", "/nodes/contact_force", "N", 'n', 1}};

const char *const tsgo_energy_names[TSGO_NENERGY] = {
    "kinetic", "strings",      "gravity",    "ground",      "loads",
    "total",   "work_damping", "work_fluid", "work_ground", "work_friction"};

/* The block stored with a model: the options, then the three lists. */
typedef struct {
  tsg_output_options o;
  int lists[];
} spec;

tsg_output_options tsg_default_output_options(void) {
  tsg_output_options o;
  memset(&o, 0, sizeof o);
  o.size = sizeof o;
  o.dt = 0.01;
  o.format = TSG_FORMAT_AUTO;
  o.quantities = TSG_Q_DEFAULT;
  return o;
}

const tsg_output_options *tsgo_model_spec(const tsg_model *m) {
  return m && m->output ? &((const spec *)m->output)->o : NULL;
}

static tsg_status check_list(tsg_model *m, const char *field, const int *v, int n, int max) {
  if (n < 0 || (n > 0 && !v))
    return tsgi_model_fail(m, TSG_ITEM_NONE, 0, field, "output: the %s list is invalid", field);
  for (int i = 0; i < n; i++) {
    if (v[i] < 1)
      return tsgi_model_fail(m, TSG_ITEM_NONE, 0, field, "output: %s are numbered from 1, got %d",
                             field, v[i]);
    if (max >= 0 && v[i] > max)
      return tsgi_model_fail(m, TSG_ITEM_NONE, 0, field,
                             "output: %.*s %d does not exist (the model has %d)",
                             (int)strlen(field) - 1, field, v[i], max);
  }
  return TSG_OK;
}

tsg_status tsg_model_set_output_options(tsg_model *m, const tsg_output_options *o) {
  if (!m || !o || o->size != sizeof *o) return TSG_ERR_ARG;
  if (!(isfinite(o->dt) && o->dt > 0)) {
    char dt[64]; /* '.' whatever the locale */
    tsg_snprintf(dt, sizeof dt, "%g", o->dt);
    return tsgi_model_fail(m, TSG_ITEM_SIMULATION, 0, "output_dt",
                           "output_dt must be > 0 s, got %s", dt);
  }
  if (o->format < TSG_FORMAT_AUTO || o->format > TSG_FORMAT_HDF5)
    return tsgi_model_fail(m, TSG_ITEM_NONE, 0, "format", "output: unknown format %d",
                           (int)o->format);
  if (o->quantities & ~(unsigned)TSG_Q_ALL || !o->quantities)
    return tsgi_model_fail(m, TSG_ITEM_NONE, 0, "quantities",
                           "output: quantities must name at least one known quantity");
  int fin = m->finalized;
  if (check_list(m, "nodes", o->nodes, o->n_nodes, fin ? m->n_nodes : -1) ||
      check_list(m, "strings", o->strings, o->n_strings, fin ? m->n_strings : -1) ||
      check_list(m, "bars", o->bars, o->n_bars, fin ? m->n_bars : -1))
    return TSG_ERR_INPUT;
  size_t n = (size_t)o->n_nodes + (size_t)o->n_strings + (size_t)o->n_bars;
  spec *s = malloc(sizeof *s + n * sizeof(int) + 1);
  if (!s) return TSG_ERR_NOMEM;
  s->o = *o;
  int *p = s->lists;
  if (o->n_nodes) memcpy(p, o->nodes, sizeof(int) * (size_t)o->n_nodes);
  s->o.nodes = o->n_nodes ? p : NULL;
  p += o->n_nodes;
  if (o->n_strings) memcpy(p, o->strings, sizeof(int) * (size_t)o->n_strings);
  s->o.strings = o->n_strings ? p : NULL;
  p += o->n_strings;
  if (o->n_bars) memcpy(p, o->bars, sizeof(int) * (size_t)o->n_bars);
  s->o.bars = o->n_bars ? p : NULL;
  free(m->output);
  m->output = s;
  m->sim.output_dt = o->dt; /* the model's one output interval (simulation: output_dt) */
  return TSG_OK;
}

tsg_status tsg_model_output_options(const tsg_model *m, tsg_output_options *out) {
  if (!m || !out) return TSG_ERR_ARG;
  const tsg_output_options *s = tsgo_model_spec(m);
  *out = s ? *s : tsg_default_output_options();
  out->dt = m->sim.output_dt;
  return TSG_OK;
}

const char *tsg_quantity_name(unsigned q) {
  for (int i = 0; i < TSGO_NQ; i++)
    if (tsgo_quantities[i].bit == q) return tsgo_quantities[i].name;
  return NULL;
}

tsg_status tsg_quantities_parse(const char *list, unsigned *out, char *err, size_t n) {
  if (!list || !out) return TSG_ERR_ARG;
  unsigned q = 0;
  const char *p = list;
  for (;;) {
    size_t len = strcspn(p, ",");
    int found = 0;
    for (int i = 0; i < TSGO_NQ && !found; i++)
      if (strlen(tsgo_quantities[i].name) == len && !strncmp(p, tsgo_quantities[i].name, len))
        q |= tsgo_quantities[i].bit, found = 1;
    if (!found) {
      if (err && n)
        snprintf(err, n,
                 "unknown quantity '%.*s' (positions, velocities, tensions, bar_forces, "
                 "constraint_forces, fluid_forces, energy, contacts)",
                 (int)(len > 64 ? 64 : len), p);
      return TSG_ERR_INPUT;
    }
    if (!p[len]) break;
    p += len + 1;
  }
  *out = q;
  return TSG_OK;
}

static const char *const format_names[] = {"auto", "csv", "hdf5"};

const char *tsg_format_name(tsg_output_format f) {
  return f >= TSG_FORMAT_AUTO && f <= TSG_FORMAT_HDF5 ? format_names[f] : "?";
}

int tsg_format_parse(const char *name, tsg_output_format *out) {
  for (int i = 0; i < 3; i++)
    if (name && !strcmp(name, format_names[i])) {
      *out = (tsg_output_format)i;
      return 0;
    }
  return -1;
}

long tsg_output_columns(const tsg_model *m, const tsg_output_options *o) {
  if (!m || !o) return 0;
  long nodes = o->n_nodes > 0 ? o->n_nodes : m->n_nodes;
  long c = 1;
  if (o->quantities & TSG_Q_POSITIONS) c += 3 * nodes;
  if (o->quantities & TSG_Q_VELOCITIES) c += 3 * nodes;
  return c;
}

tsg_output_format tsg_output_resolve_format(const tsg_model *m, const tsg_output_options *o) {
  if (!o || o->format != TSG_FORMAT_AUTO) return o ? o->format : TSG_FORMAT_CSV;
  return tsg_output_columns(m, o) > TSG_OUTPUT_AUTO_COLUMNS ? TSG_FORMAT_HDF5 : TSG_FORMAT_CSV;
}

static void yaml_list(FILE *f, const char *key, const int *v, int n) {
  if (n <= 0) return;
  fprintf(f, ", %s: [", key);
  for (int i = 0; i < n; i++)
    fprintf(f, "%s%d", i ? ", " : "", v[i]);
  fputc(']', f);
}

void tsgo_write_yaml(FILE *f, const tsg_model *m) {
  const tsg_output_options *o = tsgo_model_spec(m);
  if (!o) return;
  fprintf(f, "output: {format: %s, quantities: [", tsg_format_name(o->format));
  int first = 1;
  for (int i = 0; i < TSGO_NQ; i++)
    if (o->quantities & tsgo_quantities[i].bit) {
      fprintf(f, "%s%s", first ? "" : ", ", tsgo_quantities[i].name);
      first = 0;
    }
  fputc(']', f);
  yaml_list(f, "nodes", o->nodes, o->n_nodes);
  yaml_list(f, "strings", o->strings, o->n_strings);
  yaml_list(f, "bars", o->bars, o->n_bars);
  if (o->vtk) fputs(", vtk: true", f);
  fputs("}\n", f);
}
