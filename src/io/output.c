/* trajectory.csv and summary.json writers, and the method/solver name tables. */
#include "io/output.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const struct {
  tsg_method m;
  const char *name;
} method_names[] = {{TSG_METHOD_DP45, "dp45"},
                    {TSG_METHOD_VERNER65, "verner65"},
                    {TSG_METHOD_FEHLBERG78, "fehlberg78"},
                    {TSG_METHOD_BDF, "bdf"}};

static const struct {
  tsg_solver s;
  const char *name;
} solver_names[] = {{TSG_SOLVER_AUTO, "auto"},
                    {TSG_SOLVER_LU, "lu"},
                    {TSG_SOLVER_PI, "pi"},
                    {TSG_SOLVER_SPARSE, "sparse"}};

const char *tsgi_method_name(tsg_method m) {
  for (size_t i = 0; i < sizeof method_names / sizeof method_names[0]; i++)
    if (method_names[i].m == m) return method_names[i].name;
  return "?";
}

const char *tsgi_solver_name(tsg_solver s) {
  for (size_t i = 0; i < sizeof solver_names / sizeof solver_names[0]; i++)
    if (solver_names[i].s == s) return solver_names[i].name;
  return "?";
}

int tsgi_method_parse(const char *name, tsg_method *out) {
  for (size_t i = 0; i < sizeof method_names / sizeof method_names[0]; i++)
    if (!strcmp(method_names[i].name, name)) {
      *out = method_names[i].m;
      return 0;
    }
  return -1;
}

int tsgi_solver_parse(const char *name, tsg_solver *out) {
  for (size_t i = 0; i < sizeof solver_names / sizeof solver_names[0]; i++)
    if (!strcmp(solver_names[i].name, name)) {
      *out = solver_names[i].s;
      return 0;
    }
  return -1;
}

void tsgi_csv_header(FILE *f, int nodes) {
  fputs("t", f);
  for (int i = 1; i <= nodes; i++)
    fprintf(f, ",n%d_x,n%d_y,n%d_z", i, i, i);
  for (int i = 1; i <= nodes; i++)
    fprintf(f, ",n%d_vx,n%d_vy,n%d_vz", i, i, i);
  fputc('\n', f);
}

void tsgi_csv_row(FILE *f, double t, int nodes, const double *xyz, const double *vel) {
  fprintf(f, "%.17g", t);
  for (int k = 0; k < 3 * nodes; k++)
    fprintf(f, ",%.17g", xyz[k]);
  for (int k = 0; k < 3 * nodes; k++)
    fprintf(f, ",%.17g", vel[k]);
  fputc('\n', f);
}

/* JSON number, or null for non-finite values. */
static void jnum(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs("null", f);
}

static void jstr(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

static void jenergy(FILE *f, const char *key, const tsg_energy *e) {
  const struct {
    const char *name;
    double v;
  } items[] = {{"kinetic", e->kinetic},
               {"strings", e->strings},
               {"gravity", e->gravity},
               {"ground", e->ground},
               {"loads", e->loads},
               {"total", e->total},
               {"work_damping", e->work_damping},
               {"work_fluid", e->work_fluid},
               {"work_ground", e->work_ground},
               {"work_friction", e->work_friction}};
  fprintf(f, "  \"%s\": {", key);
  for (size_t k = 0; k < sizeof items / sizeof items[0]; k++) {
    fprintf(f, "%s\"%s\": ", k ? ", " : "", items[k].name);
    jnum(f, items[k].v);
  }
  fputs("},\n", f);
}

static void jints(FILE *f, const int *v, int n) {
  fputc('[', f);
  for (int i = 0; i < n; i++)
    fprintf(f, "%s%d", i ? ", " : "", v[i]);
  fputc(']', f);
}

int tsgi_summary_write(const char *path, const tsgi_summary *s) {
  char tmp[4096];
  if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp) return -1;
  FILE *f = fopen(tmp, "w");
  if (!f) return -1;
  const tsg_energy *e0 = &s->e0, *e1 = &s->e1;
  double works = e1->work_damping + e1->work_fluid + e1->work_ground + e1->work_friction;
  fputs("{\n  \"format\": \"tsgflow-summary/1\",\n  \"status\": ", f);
  jstr(f, s->status);
  fputs(",\n  \"reason\": ", f);
  if (s->reason)
    jstr(f, s->reason);
  else
    fputs("null", f);
  fputs(",\n  \"model\": ", f);
  jstr(f, s->model);
  fprintf(f, ",\n  \"version\": \"%s\",\n  \"method\": ", tsg_version());
  jstr(f, s->method);
  fputs(",\n  \"solver\": ", f);
  jstr(f, s->solver);
  fputs(",\n  \"rtol\": ", f);
  jnum(f, s->options.rtol);
  fputs(",\n  \"atol\": ", f);
  jnum(f, s->options.atol);
  fputs(",\n  \"output_dt\": ", f);
  jnum(f, s->options.output_dt);
  fputs(",\n  \"t_end\": ", f);
  jnum(f, s->options.t_end);
  fputs(",\n  \"t_reached\": ", f);
  jnum(f, s->t_reached);
  fprintf(f, ",\n  \"rows\": %d", s->rows);
  fprintf(f, ",\n  \"nodes\": %d,\n  \"bars\": %d,\n  \"strings\": %d,\n  \"dof\": %d",
          s->info.nodes, s->info.bars, s->info.strings, s->info.dof);
  fprintf(f, ",\n  \"steps\": %ld,\n  \"rhs_evals\": %ld,\n  \"failed_steps\": %ld", s->stats.steps,
          s->stats.rhs_evals, s->stats.failed_steps);
  fputs(",\n  \"wall_seconds\": ", f);
  jnum(f, s->wall_seconds);
  fputs(",\n  \"max_bar_length_error\": ", f);
  jnum(f, s->stats.max_bar_length_error);
  fputs(",\n  \"max_constraint_error\": ", f);
  jnum(f, s->stats.max_constraint_error);
  fputs(",\n  \"first_ground_contact\": ", f);
  if (s->stats.first_ground_contact >= 0)
    jnum(f, s->stats.first_ground_contact);
  else
    fputs("null", f);
  fputs(",\n  \"initial_energy\": ", f);
  jnum(f, e0->total);
  fputs(",\n  \"final_energy\": ", f);
  jnum(f, e1->total);
  fputs(",\n  \"energy_balance_error\": ", f);
  jnum(f, e1->total - e0->total - works);
  fputs(",\n  \"slack_strings_at_end\": ", f);
  jints(f, s->slack, s->n_slack);
  fputs(",\n  \"strings_ever_slack\": ", f);
  jints(f, s->ever_slack, s->n_ever_slack);
  fputs(",\n", f);
  jenergy(f, "energy_initial", e0);
  jenergy(f, "energy_final", e1);
  fputs("  \"units\": {\"time\": \"s\", \"length\": \"m\", \"energy\": \"J\"}\n}\n", f);
  int bad = ferror(f);
  bad |= fflush(f);
  bad |= fclose(f);
  if (bad || rename(tmp, path)) {
    remove(tmp);
    return -1;
  }
  return 0;
}
