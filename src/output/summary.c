/* The public summary.json writer and atomic file replacement (both implemented in
 * src/io/output.c; these are their public entry points). */
#include <errno.h>
#include <string.h>

#include "io/output.h"
#include "output/output_impl.h"

tsg_status tsg_run_summary_write(const char *path, const tsg_run_summary *s) {
  if (!path || !s) return TSG_ERR_ARG;
  tsgi_summary t;
  memset(&t, 0, sizeof t);
  t.status = s->status;
  t.reason = s->reason;
  t.model = s->model;
  t.model_hash = s->model_hash;
  t.overrides = s->overrides;
  t.n_overrides = s->n_overrides;
  t.method = tsgi_method_name(s->options.method);
  t.solver = tsgi_solver_name(s->options.solver);
  t.options = s->options;
  t.options.output_dt = s->output_dt;
  t.info = s->info;
  t.stats = s->stats;
  t.t_reached = s->t_reached;
  t.wall_seconds = s->wall_seconds;
  t.e0 = s->e0;
  t.e1 = s->e1;
  t.rows = s->rows;
  t.n_slack = s->n_slack;
  t.slack = s->slack;
  t.n_ever_slack = s->n_ever_slack;
  t.ever_slack = s->ever_slack;
  if (s->output_format != TSG_FORMAT_AUTO) {
    t.output_format = tsg_format_name(s->output_format);
    for (int k = 0; k < TSGO_NQ && t.n_output_q < 16; k++)
      if (s->output_quantities & tsgo_quantities[k].bit)
        t.output_q[t.n_output_q++] = tsgo_quantities[k].name;
    t.output_vtk = s->output_vtk;
  }
  return tsgi_summary_write(path, &t) ? TSG_ERR_IO : TSG_OK;
}

void tsg_json_string(FILE *f, const char *s) {
  if (f) tsgi_json_string(f, s);
}

int tsg_write_atomic(const char *path, int (*fill)(FILE *f, void *ctx), void *ctx) {
  return path && fill ? tsgi_write_atomic(path, fill, ctx) : EINVAL;
}
