/* The public writer: one row of every recorded quantity into the chosen files. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/output_impl.h"

struct tsg_output {
  tsgo_rows rows;
  tsg_output_format format;
  tsgo_csv *csv;
  tsgo_h5 *h5;
  tsgo_vtk *vtk;
  long n;
  tsg_status failed;
  char main[4200];
  char err[4400];
};

static tsg_status open_files(tsg_output *w, const tsg_output_options *o, const char *dir,
                             const tsg_output_meta *meta) {
  long keep = meta ? meta->keep_rows : -1;
  tsg_status st = TSG_OK;
  if (w->format == TSG_FORMAT_HDF5) {
    snprintf(w->main, sizeof w->main, "%s/results.h5", dir);
    st = tsgo_h5_open(&w->h5, &w->rows, dir, meta, w->err, sizeof w->err);
  } else {
    snprintf(w->main, sizeof w->main, "%s/trajectory.csv", dir);
    st = tsgo_csv_open(&w->csv, &w->rows, dir, keep, w->err, sizeof w->err);
  }
  if (!st && o->vtk) st = tsgo_vtk_open(&w->vtk, &w->rows, dir, keep, w->err, sizeof w->err);
  w->n = keep > 0 ? keep : 0;
  return st;
}

tsg_status tsg_output_open(const tsg_model *m, const tsg_output_options *o, const char *dir,
                           const tsg_output_meta *meta, tsg_output **out, char *err,
                           size_t err_size) {
  if (out) *out = NULL;
  if (!m || !dir || !out || !m->finalized || (o && o->size != sizeof *o)) return TSG_ERR_ARG;
  tsg_output_options mo;
  if (!o) {
    tsg_model_output_options(m, &mo);
    o = &mo;
  }
  tsg_output *w = calloc(1, sizeof *w);
  if (!w) return TSG_ERR_NOMEM;
  w->format = tsg_output_resolve_format(m, o);
  tsg_status st = tsgo_rows_init(&w->rows, m, o, w->err, sizeof w->err);
  if (!st) st = open_files(w, o, dir, meta);
  if (st) {
    if (err && err_size) snprintf(err, err_size, "%s", w->err);
    tsg_output_close(&w);
    return st;
  }
  *out = w;
  return TSG_OK;
}

tsg_status tsg_output_write(tsg_output *w, tsg_sim *sim) {
  if (!w || !sim) return TSG_ERR_ARG;
  if (w->failed) return w->failed;
  tsg_status st = tsgo_rows_fill(&w->rows, sim);
  if (st) {
    tsg_snprintf(w->err, sizeof w->err, "cannot compute the outputs at t = %.9g s: %s",
                 tsg_sim_time(sim), tsg_sim_error(sim));
    return st;
  }
  if (w->csv) st = tsgo_csv_write(w->csv, &w->rows, w->err, sizeof w->err);
  if (!st && w->h5) st = tsgo_h5_write(w->h5, &w->rows, w->err, sizeof w->err);
  if (!st && w->vtk) st = tsgo_vtk_write(w->vtk, &w->rows, sim, w->err, sizeof w->err);
  if (st) return w->failed = st;
  w->n++;
  return TSG_OK;
}

long tsg_output_rows(const tsg_output *w) {
  return w ? w->n : 0;
}

tsg_output_format tsg_output_format_used(const tsg_output *w) {
  return w ? w->format : TSG_FORMAT_AUTO;
}

const char *tsg_output_main_file(const tsg_output *w) {
  return w ? w->main : "";
}

const char *tsg_output_error(const tsg_output *w) {
  return w ? w->err : "";
}

tsg_status tsg_output_close(tsg_output **pw) {
  tsg_output *w = pw ? *pw : NULL;
  if (!w) return TSG_OK;
  tsg_status a = tsgo_csv_close(&w->csv), b = tsgo_h5_close(&w->h5), c = tsgo_vtk_close(&w->vtk);
  tsg_status st = w->failed ? w->failed : a ? a : b ? b : c;
  tsgo_rows_free(&w->rows);
  free(w);
  *pw = NULL;
  return st;
}
