/* results.h5: /time (T), one dataset per recorded quantity with time as its first,
 * extendible dimension (chunked along time, shuffled and deflated), /energy/<term>,
 * the 1-based member numbers (/nodes/id, /strings/id, /bars/id) and attributes (units,
 * the model's text, the version, the options). Every row is appended and flushed, so a
 * killed run leaves a file that reads back up to its last row.
 *
 * This file is the HDF5 module libtsgflow-hdf5.so (src/output/h5mod.h), not part of
 * libtsgflow: it calls nothing of the library (the quantity table and the version come in
 * tsgo_h5_ctx), so that it links HDF5 and libc only. */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/h5mod.h"

#define H5_CHUNK_BYTES ((size_t)16 * 1024) /* target size of a chunk */
#define H5_DEFLATE_MAX ((size_t)64 * 1024) /* rows above this are not compressed */

struct tsgo_h5 {
  const tsgo_h5_ctx *ctx;
  hid_t file;
  hid_t time;
  hid_t ds[TSGO_NQ];          /* quantity datasets (energy: unused) */
  hid_t energy[TSGO_NENERGY]; /* /energy/<term> */
  hsize_t rows;
  char path[4096];
};

static void h5_quiet(void) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* the library never prints */
}

static int put_string_attr(hid_t obj, const char *name, const char *text) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, strlen(text) + 1);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t e = a < 0 ? -1 : H5Awrite(a, type, text);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  return e < 0 ? -1 : 0;
}

/* An extendible dataset of doubles: T × dims[0] (× dims[1]). */
static hid_t make_series(hid_t file, const char *path, int rank, const hsize_t *dims,
                         const char *units) {
  hsize_t cur[3] = {0, 0, 0}, max[3] = {H5S_UNLIMITED, 0, 0}, chunk[3] = {1, 1, 1};
  size_t row_bytes = sizeof(double);
  for (int k = 0; k < rank; k++) {
    cur[k + 1] = max[k + 1] = chunk[k + 1] = dims[k];
    row_bytes *= dims[k] ? (size_t)dims[k] : 1;
  }
  size_t rows = H5_CHUNK_BYTES / row_bytes;
  chunk[0] = rows < 1 ? 1 : rows > 1024 ? 1024 : rows;
  hid_t space = H5Screate_simple(rank + 1, cur, max);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, rank + 1, chunk);
  /* deflate runs at some 50-100 MB/s: a row of 30,000 bars (2.9 MB) would cost several
     right-hand sides (bench/bench_output.c), so large rows are stored as they are */
  if (row_bytes <= H5_DEFLATE_MAX) {
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, 1);
  }
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t ds = H5Dcreate2(file, path, H5T_NATIVE_DOUBLE, space, lcpl, dcpl, H5P_DEFAULT);
  H5Pclose(lcpl);
  H5Pclose(dcpl);
  H5Sclose(space);
  if (ds >= 0 && put_string_attr(ds, "units", units)) {
    H5Dclose(ds);
    return -1;
  }
  return ds;
}

static int write_ids(hid_t file, const char *path, const int *idx, int n) {
  if (n <= 0) return 0;
  int *ids = malloc(sizeof(int) * (size_t)n);
  if (!ids) return -1;
  for (int k = 0; k < n; k++)
    ids[k] = idx[k] + 1;
  hsize_t dim = (hsize_t)n;
  hid_t space = H5Screate_simple(1, &dim, NULL);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t ds = H5Dcreate2(file, path, H5T_NATIVE_INT, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  herr_t e = ds < 0 ? -1 : H5Dwrite(ds, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids);
  if (ds >= 0) H5Dclose(ds);
  H5Pclose(lcpl);
  H5Sclose(space);
  free(ids);
  return e < 0 ? -1 : 0;
}

static int root_attrs(hid_t file, const tsgo_h5_ctx *ctx, const tsg_output_meta *meta) {
  const char *units = "time s, length m, velocity m/s, force N, energy J";
  return put_string_attr(file, "format", "tsgflow-results/1") ||
         put_string_attr(file, "tsgflow_version", ctx->version) ||
         put_string_attr(file, "units", units) ||
         put_string_attr(file, "model", meta && meta->model_text ? meta->model_text : "") ||
         put_string_attr(file, "options", meta && meta->options_text ? meta->options_text : "");
}

static int create_all(tsgo_h5 *h, const tsgo_rows *r, const tsg_output_meta *meta) {
  if (root_attrs(h->file, h->ctx, meta)) return -1;
  h->time = make_series(h->file, "/time", 0, NULL, "s");
  if (h->time < 0) return -1;
  for (int qi = 0; qi < TSGO_NQ; qi++) {
    const tsgo_quantity *q = &h->ctx->quantities[qi];
    if (!(r->q & q->bit) || !r->count[qi]) continue;
    if (q->member == 'e') {
      for (int k = 0; k < TSGO_NENERGY; k++) {
        char p[64];
        snprintf(p, sizeof p, "/energy/%s", h->ctx->energy_names[k]);
        if ((h->energy[k] = make_series(h->file, p, 0, NULL, "J")) < 0) return -1;
      }
      continue;
    }
    hsize_t dims[2] = {(hsize_t)(r->count[qi] / q->comp), 3};
    if ((h->ds[qi] = make_series(h->file, q->h5, q->comp == 3 ? 2 : 1, dims, q->units)) < 0)
      return -1;
  }
  unsigned nq = TSG_Q_POSITIONS | TSG_Q_VELOCITIES | TSG_Q_CONTACTS;
  unsigned bq = TSG_Q_BAR_FORCES | TSG_Q_FLUID_FORCES;
  if ((r->q & nq && write_ids(h->file, "/nodes/id", r->node, r->nn)) ||
      (r->q & TSG_Q_TENSIONS && write_ids(h->file, "/strings/id", r->str, r->ns)) ||
      (r->q & bq && write_ids(h->file, "/bars/id", r->bar, r->nb)))
    return -1;
  return 0;
}

/* Reopen for a resume: every series cut to @p keep rows. */
static int reopen_all(tsgo_h5 *h, const tsgo_rows *r, long keep) {
  h->time = H5Dopen2(h->file, "/time", H5P_DEFAULT);
  if (h->time < 0) return -1;
  hid_t sp = H5Dget_space(h->time);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(sp, &n, NULL);
  H5Sclose(sp);
  if ((long)n < keep) return -1;
  for (int qi = 0; qi < TSGO_NQ; qi++) {
    const tsgo_quantity *q = &h->ctx->quantities[qi];
    if (!(r->q & q->bit) || !r->count[qi]) continue;
    for (int k = 0; k < (q->member == 'e' ? TSGO_NENERGY : 1); k++) {
      char p[64];
      snprintf(p, sizeof p, "/energy/%s", h->ctx->energy_names[k]);
      hid_t ds = H5Dopen2(h->file, q->member == 'e' ? p : q->h5, H5P_DEFAULT);
      if (ds < 0) return -1;
      *(q->member == 'e' ? &h->energy[k] : &h->ds[qi]) = ds;
    }
  }
  h->rows = (hsize_t)keep;
  return 0;
}

static tsg_status h5_open(const tsgo_h5_ctx *ctx, tsgo_h5 **out, const tsgo_rows *r,
                          const char *dir, const tsg_output_meta *meta, char *err, size_t n) {
  tsgo_h5 *h = calloc(1, sizeof *h);
  if (!h) return TSG_ERR_NOMEM;
  *out = h;
  h->ctx = ctx;
  h->file = h->time = -1;
  for (int k = 0; k < TSGO_NQ; k++)
    h->ds[k] = -1;
  for (int k = 0; k < TSGO_NENERGY; k++)
    h->energy[k] = -1;
  h5_quiet();
  snprintf(h->path, sizeof h->path, "%s/results.h5", dir);
  long keep = meta ? meta->keep_rows : -1;
  if (keep >= 0) {
    h->file = H5Fopen(h->path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (h->file < 0 || reopen_all(h, r, keep)) {
      snprintf(err, n, "%s: cannot resume: not a results file with %ld rows", h->path, keep);
      return TSG_ERR_IO;
    }
  } else {
    /* the 1.8 file format: attributes above 64 KiB (a large model's text) go to dense
       storage; later formats would mark a killed writer's file as still open */
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
    remove(h->path); /* never through a link planted at the name */
    h->file = H5Fcreate(h->path, H5F_ACC_EXCL, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (h->file < 0 || create_all(h, r, meta)) {
      snprintf(err, n, "%s: cannot write the HDF5 file", h->path);
      return TSG_ERR_IO;
    }
  }
  return H5Fflush(h->file, H5F_SCOPE_LOCAL) < 0 ? TSG_ERR_IO : TSG_OK;
}

/* Append one row of @p count doubles (rank: the dataset's) at row h->rows. */
static int append(hid_t ds, hsize_t row, const double *v) {
  hid_t sp = H5Dget_space(ds);
  int rank = H5Sget_simple_extent_ndims(sp);
  hsize_t dims[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(sp, dims, NULL);
  H5Sclose(sp);
  dims[0] = row + 1;
  if (H5Dset_extent(ds, dims) < 0) return -1;
  hsize_t start[3] = {row, 0, 0}, count[3] = {1, dims[1], dims[2]};
  sp = H5Dget_space(ds);
  H5Sselect_hyperslab(sp, H5S_SELECT_SET, start, NULL, count, NULL);
  hid_t mem = H5Screate_simple(rank, count, NULL);
  herr_t e = H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem, sp, H5P_DEFAULT, v);
  H5Sclose(mem);
  H5Sclose(sp);
  return e < 0 ? -1 : 0;
}

static tsg_status h5_write(tsgo_h5 *h, const tsgo_rows *r, char *err, size_t n) {
  int bad = 0; /* /time last: a killed run's /time never runs ahead of the data */
  for (int qi = 0; qi < TSGO_NQ && !bad; qi++) {
    if (!(r->q & h->ctx->quantities[qi].bit) || !r->count[qi]) continue;
    if (h->ctx->quantities[qi].member == 'e')
      for (int k = 0; k < TSGO_NENERGY && !bad; k++)
        bad = append(h->energy[k], h->rows, r->val[qi] + k);
    else
      bad = append(h->ds[qi], h->rows, r->val[qi]);
  }
  if (!bad) bad = append(h->time, h->rows, &r->t);
  if (bad || H5Fflush(h->file, H5F_SCOPE_LOCAL) < 0) {
    snprintf(err, n, "%s: cannot write row %llu", h->path, (unsigned long long)h->rows + 1);
    return TSG_ERR_IO;
  }
  h->rows++;
  return TSG_OK;
}

static tsg_status h5_close(tsgo_h5 **ph) {
  tsgo_h5 *h = ph ? *ph : NULL;
  if (!h) return TSG_OK;
  for (int k = 0; k < TSGO_NQ; k++)
    if (h->ds[k] >= 0) H5Dclose(h->ds[k]);
  for (int k = 0; k < TSGO_NENERGY; k++)
    if (h->energy[k] >= 0) H5Dclose(h->energy[k]);
  if (h->time >= 0) H5Dclose(h->time);
  herr_t e = h->file >= 0 ? H5Fclose(h->file) : 0;
  free(h);
  *ph = NULL;
  return e < 0 ? TSG_ERR_IO : TSG_OK;
}

/* ---- reading results.h5 back (tsg_results_read) ---- */

static int fail(char *err, size_t n, const char *fmt, const char *path) {
  if (err && n) snprintf(err, n, fmt, path);
  return -1;
}

/* Read a whole dataset of doubles or ints; dims receives its extent (up to 3). */
static void *h5_read(hid_t f, const char *path, hid_t type, size_t elem, hsize_t dims[3]) {
  if (H5Lexists(f, path, H5P_DEFAULT) <= 0) return NULL;
  hid_t ds = H5Dopen2(f, path, H5P_DEFAULT);
  if (ds < 0) return NULL;
  hid_t sp = H5Dget_space(ds);
  dims[0] = dims[1] = dims[2] = 1;
  H5Sget_simple_extent_dims(sp, dims, NULL);
  H5Sclose(sp);
  size_t n = (size_t)(dims[0] * dims[1] * dims[2]);
  void *v = malloc(n * elem + 1);
  if (v && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0) {
    free(v);
    v = NULL;
  }
  H5Dclose(ds);
  return v;
}

static int h5_read_results(const char *path, tsg_results *r, char *err, size_t n) {
  h5_quiet();
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return fail(err, n, "%s: not a readable HDF5 file", path);
  hsize_t dt[3], dp[3], dv[3], di[3], ds[3], dsi[3];
  r->t = h5_read(f, "/time", H5T_NATIVE_DOUBLE, sizeof(double), dt);
  r->xyz = h5_read(f, "/nodes/position", H5T_NATIVE_DOUBLE, sizeof(double), dp);
  r->vel = h5_read(f, "/nodes/velocity", H5T_NATIVE_DOUBLE, sizeof(double), dv);
  r->node_ids = h5_read(f, "/nodes/id", H5T_NATIVE_INT, sizeof(int), di);
  r->tension = h5_read(f, "/strings/tension", H5T_NATIVE_DOUBLE, sizeof(double), ds);
  r->string_ids = h5_read(f, "/strings/id", H5T_NATIVE_INT, sizeof(int), dsi);
  H5Fclose(f);
  if (!r->t || !r->xyz || !r->node_ids || dp[0] < dt[0] || dp[1] != di[0])
    return fail(err, n, "%s: no /time, /nodes/position and /nodes/id that agree", path);
  r->rows = (int)dt[0]; /* /time is written last: a killed run's rows up to it are whole */
  r->nodes = (int)dp[1];
  if (r->vel && dv[1] != dp[1]) free(r->vel), r->vel = NULL;
  if (r->tension && r->string_ids && ds[1] == dsi[0] && ds[0] >= dt[0]) {
    r->strings = (int)ds[1];
  } else {
    free(r->tension), free(r->string_ids);
    r->tension = NULL, r->string_ids = NULL;
  }
  return 0;
}

/* ---- the module's entry ---- */

static const tsgo_h5_api h5_api = {TSGO_H5_ABI,        sizeof(tsgo_rows), sizeof(tsg_results),
                                   TSG_VERSION_STRING, h5_open,           h5_write,
                                   h5_close,           h5_read_results};

#ifdef TSGO_H5_BUILTIN
const tsgo_h5_api *tsgo_h5_builtin(void) __attribute__((visibility("hidden")));
const tsgo_h5_api *tsgo_h5_builtin(void) {
  return &h5_api;
}
#else
__attribute__((visibility("default"))) const tsgo_h5_api *tsgflow_hdf5_module(void);
const tsgo_h5_api *tsgflow_hdf5_module(void) {
  return &h5_api;
}
#endif
