/* The CLI's `tsgflow run` path for a fuzz target (issue #11): what cli/run.c does with a
 * loaded model, through the same public API (tsgflow.h, tsgflow_output.h), bounded.
 *
 * The model's own simulation and output options (its `output:` block: format, quantities,
 * member lists, vtk) are used as the CLI uses them, with t_end, max_steps and the bar
 * count bounded as in fuzz_simulate() and at most FUZZ_RUN_MAX_ROWS rows: the rows at
 * k · output_dt and t_end (the CLI's loop, the off-grid last row included), each
 * advanced to and written with tsg_output_write(); summary.json; the files closed; read
 * back with tsg_results_read(); then a resume (tsg_output_open() keeping rows) that
 * writes one more row. Everything goes to DIR/run/ in the scratch directory, emptied
 * after each input. TSG_FUZZ_TRACE=1 prints one line per run (rows, format, status).
 *
 * Contracts checked (a violation aborts): statuses from the table and one-line
 * messages; the output options of a loaded model open (its member numbers were checked
 * by the loader); the writer counts the rows written; summary.json is written whatever
 * the run's outcome (also with non-finite energies after a divergence); results read
 * back have the rows, times and positions written, bit for bit (CSV is %.17g); a resume
 * keeps the rows asked for.
 */
#ifndef TSG_FUZZ_RUN_H
#define TSG_FUZZ_RUN_H

#include "fuzz_common.h"
#include "tsgflow_output.h"

#include <dirent.h>
#include <stdint.h>
#include <sys/stat.h>

#define FUZZ_RUN_MAX_ROWS 8

/* Remove @p path and, for a directory, everything below it (the run directory holds
   files and vtk/). */
static inline void fuzz_rm_tree(const char *path) {
  struct stat st;
  if (lstat(path, &st)) return;
  if (S_ISDIR(st.st_mode)) {
    DIR *d = opendir(path);
    if (d) {
      struct dirent *e;
      char p[4400];
      while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        int n = snprintf(p, sizeof p, "%s/%s", path, e->d_name);
        if (n > 0 && (size_t)n < sizeof p) fuzz_rm_tree(p);
      }
      closedir(d);
    }
    rmdir(path);
  } else {
    unlink(path);
  }
}

/* The run directory, DIR/run, removed at exit too. */
static inline void fuzz_run_dir_remove(void) {
  char p[4200];
  if (!fuzz_dir[0]) return;
  fuzz_path(p, sizeof p, "run");
  fuzz_rm_tree(p);
}

/* The state of @p s as the last row recorded it, for the comparison with what is read
   back; NULL on allocation failure. */
static inline double *fuzz_state_copy(const tsg_sim *s, int nodes) {
  double *xyz = calloc(3 * (size_t)nodes + 1, sizeof(double));
  if (xyz) FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_state(s, xyz, NULL)) == TSG_OK);
  return xyz;
}

/* The results of @p dir: @p rows rows, the last at time @p t_last with the positions
   @p xyz (3 × model nodes) of the recorded nodes. */
static inline void fuzz_check_results(const char *dir, const tsg_output_options *out,
                                      const tsg_model_info *info, long rows, double t_last,
                                      const double *xyz) {
  tsg_results res;
  char err[1024];
  memset(&res, 0, sizeof res);
  tsg_status st = FUZZ_STATUS(tsg_results_read(dir, &res, err, sizeof err));
  if (st) {
    fuzz_check_message(err);
    /* results without positions are refused; with positions they must read */
    FUZZ_ASSERT(!(out->quantities & TSG_Q_POSITIONS) || rows == 0);
    return;
  }
  FUZZ_ASSERT(res.rows == rows);
  FUZZ_ASSERT(res.nodes == (out->n_nodes > 0 ? out->n_nodes : info->nodes));
  for (int i = 1; i < res.rows; i++)
    FUZZ_ASSERT(res.t[i] > res.t[i - 1]);
  if (res.rows > 0 && xyz) {
    FUZZ_ASSERT(!memcmp(&res.t[res.rows - 1], &t_last, sizeof t_last));
    const double *last = res.xyz + 3 * (size_t)(res.rows - 1) * (size_t)res.nodes;
    for (int j = 0; j < res.nodes; j++) {
      int node = res.node_ids[j];
      FUZZ_ASSERT(node >= 1 && node <= info->nodes);
      FUZZ_ASSERT(!memcmp(last + 3 * j, xyz + 3 * (node - 1), 3 * sizeof(double)));
    }
  }
  tsg_results_free(&res);
}

/* summary.json of the run, as cli/run.c writes it. */
static inline void fuzz_write_summary(const char *dir, const tsg_sim *s, const tsg_sim_options *o,
                                      double dt, const tsg_model_info *info, const tsg_energy *e0,
                                      tsg_status st, long rows, double t_done) {
  tsg_run_summary sum;
  memset(&sum, 0, sizeof sum);
  double *ten = calloc((size_t)info->strings + 1, sizeof(double));
  int *slack = calloc((size_t)info->strings + 1, sizeof(int));
  if (ten && slack) {
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_tensions(s, ten)) == TSG_OK);
    for (int k = 0; k < info->strings; k++)
      if (ten[k] == 0.0) slack[sum.n_slack++] = k + 1;
    sum.slack = slack;
    sum.n_ever_slack = sum.n_slack;
    sum.ever_slack = slack;
    sum.e0 = *e0;
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_energy(s, &sum.e1)) == TSG_OK);
    FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_stats(s, &sum.stats)) == TSG_OK);
    sum.status = st == TSG_OK ? "ok" : st == TSG_ERR_INTERRUPTED ? "interrupted" : "failed";
    sum.reason = st ? tsg_sim_error(s) : NULL;
    sum.model = "in.yaml";
    sum.options = *o;
    sum.output_dt = dt;
    sum.info = *info;
    sum.t_reached = t_done;
    sum.rows = (int)rows;
    char path[4400];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    FUZZ_ASSERT(FUZZ_STATUS(tsg_run_summary_write(path, &sum)) == TSG_OK);
  }
  free(ten);
  free(slack);
}

/* Resume into @p dir keeping @p keep of its rows, write one more from @p s. */
static inline void fuzz_resume(const tsg_model *m, const tsg_output_options *out, const char *dir,
                               long keep, tsg_sim *s) {
  tsg_output_meta meta = {NULL, NULL, keep};
  tsg_output *w = NULL;
  char err[4400];
  tsg_status st = FUZZ_STATUS(tsg_output_open(m, out, dir, &meta, &w, err, sizeof err));
  if (st) {
    fuzz_check_message(err);
    FUZZ_ASSERT(w == NULL);
    FUZZ_ASSERT(st == TSG_ERR_IO || st == TSG_ERR_NOMEM);
    return;
  }
  FUZZ_ASSERT(tsg_output_rows(w) == keep);
  if (FUZZ_STATUS(tsg_output_write(w, s)) == TSG_OK) FUZZ_ASSERT(tsg_output_rows(w) == keep + 1);
  fuzz_check_message(tsg_output_error(w));
  FUZZ_STATUS(tsg_output_close(&w));
  FUZZ_ASSERT(w == NULL);
}

/* `tsgflow run` of finalised @p m (loaded from @p text, @p size bytes), bounded. */
static inline void fuzz_run(const tsg_model *m, const uint8_t *text, size_t size) {
  tsg_model_info info;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(m, &info)) == TSG_OK);
  if (info.bars > FUZZ_SIM_MAX_BARS) return;
  tsg_sim_options o;
  tsg_output_options out;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_sim_options(m, &o)) == TSG_OK);
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_output_options(m, &out)) == TSG_OK);
  FUZZ_ASSERT(out.size == sizeof out);
  double dt = out.dt;
  /* what the CLI refuses before it starts (check_run_options) */
  if (!(o.t_end > 0) || !isfinite(o.t_end) || !(o.rtol > 0 && o.rtol < 1) || !(o.atol > 0) ||
      !(dt > 0))
    return;
  fuzz_bound_options(&o);
  /* the model's interval if it gives few rows (often one past t_end: the off-grid row),
     else (and for one input in three) 1 to FUZZ_RUN_MAX_ROWS intervals */
  if (o.t_end / dt > FUZZ_RUN_MAX_ROWS || size % 3 == 0)
    dt = o.t_end / (double)(1 + size % FUZZ_RUN_MAX_ROWS);
  out.dt = dt;
  o.output_dt = dt; /* as cli/run.c does */

  char dir[4200], err[4400];
  static int cleanup_registered;
  fuzz_path(dir, sizeof dir, "run");
  if (!cleanup_registered) { /* before fuzz_dir_remove() at exit (atexit is LIFO) */
    atexit(fuzz_run_dir_remove);
    cleanup_registered = 1;
  }
  fuzz_rm_tree(dir);
  if (mkdir(dir, 0700)) {
    perror("fuzz: mkdir run");
    abort();
  }
  tsg_sim *s = NULL;
  tsg_status st = FUZZ_STATUS(tsg_sim_create(m, &o, &s, err, sizeof err));
  if (st) {
    FUZZ_ASSERT(s == NULL);
    fuzz_check_message(err);
    fuzz_rm_tree(dir);
    return;
  }
  char *model_text = malloc(size + 1);
  if (model_text) {
    if (size) memcpy(model_text, text, size);
    model_text[size] = 0;
  }
  char opts[512];
  snprintf(opts, sizeof opts, "method %s\nrtol %.17g\nt_end %.17g\noutput_dt %.17g\nformat %s\n",
           tsg_method_name(o.method), o.rtol, o.t_end, dt, tsg_format_name(out.format));
  tsg_output_meta meta = {model_text, opts, -1};
  tsg_output *w = NULL;
  st = FUZZ_STATUS(tsg_output_open(m, &out, dir, &meta, &w, err, sizeof err));
  free(model_text);
  if (st) {
    fuzz_check_message(err);
    FUZZ_ASSERT(w == NULL);
    /* the loader checked the output block against the model: only the system may fail */
    FUZZ_ASSERT(st == TSG_ERR_IO || st == TSG_ERR_NOMEM);
    tsg_sim_destroy(&s);
    fuzz_rm_tree(dir);
    return;
  }
  FUZZ_ASSERT(tsg_output_rows(w) == 0);
  FUZZ_ASSERT(tsg_output_main_file(w) != NULL);
  tsg_output_format used = tsg_output_format_used(w);
  FUZZ_ASSERT(used == TSG_FORMAT_CSV || used == TSG_FORMAT_HDF5);
  tsg_energy e0;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_sim_get_energy(s, &e0)) == TSG_OK);

  /* the rows: cli/run.c integrate() */
  long K = (long)floor(o.t_end / dt + 1e-9), rows = 0;
  int extra = fabs((double)K * dt - o.t_end) > 1e-9 * o.t_end;
  double t_done = 0, *xyz = NULL;
  for (long k = 0; k <= K + extra; k++) {
    double t = k <= K ? (double)k * dt : o.t_end;
    if (k == K && !extra) t = o.t_end;
    if ((st = FUZZ_STATUS(tsg_sim_advance(s, t))) != TSG_OK) {
      fuzz_check_message(tsg_sim_error(s));
      break;
    }
    if ((st = FUZZ_STATUS(tsg_output_write(w, s))) != TSG_OK) {
      fuzz_check_message(tsg_output_error(w));
      break;
    }
    rows++;
    t_done = tsg_sim_time(s);
    FUZZ_ASSERT(tsg_output_rows(w) == rows);
  }
  if (getenv("TSG_FUZZ_TRACE"))
    fprintf(stderr, "fuzz_run: %ld rows to t = %g s, %s, quantities 0x%x, vtk %d: %s\n", rows,
            t_done, tsg_format_name(used), out.quantities, out.vtk, tsg_status_string(st));
  if (rows > 0 && st == TSG_OK) xyz = fuzz_state_copy(s, info.nodes);
  fuzz_write_summary(dir, s, &o, dt, &info, &e0, st, rows, t_done);
  tsg_status closed = FUZZ_STATUS(tsg_output_close(&w));
  FUZZ_ASSERT(w == NULL);
  if (st == TSG_OK) {
    FUZZ_ASSERT(closed == TSG_OK || closed == TSG_ERR_IO);
    if (closed == TSG_OK) fuzz_check_results(dir, &out, &info, rows, t_done, xyz);
    if (closed == TSG_OK && rows >= 2) fuzz_resume(m, &out, dir, rows - 1, s);
  }
  free(xyz);
  tsg_sim_destroy(&s);
  fuzz_rm_tree(dir);
}

#endif
