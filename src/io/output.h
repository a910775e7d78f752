/* Results files of a run: trajectory.csv (rows at output times) and summary.json. */
#ifndef TSG_OUTPUT_H
#define TSG_OUTPUT_H

#include <stdio.h>

#include "tsgflow.h"

/// Header `t,n1_x,...,n{N}_z,n1_vx,...,n{N}_vz`.
void tsgi_csv_header(FILE *f, int nodes);
/// One row: t, positions (3N), velocities (3N), exact round-trip precision.
void tsgi_csv_row(FILE *f, double t, int nodes, const double *xyz, const double *vel);

/// What summary.json reports.
typedef struct {
  const char *status;           ///< "ok" or "failed" or "interrupted"
  const char *reason;           ///< NULL when ok
  const char *model;            ///< model file path
  const char *model_hash;       ///< identity of the model file ("fnv1a64:HEX"), NULL: none
  const char *const *overrides; ///< the run's --set PATH=VALUE overrides, in order (H8)
  int n_overrides;
  const char *method; ///< integration method name
  const char *solver; ///< constraint solver name
  tsg_sim_options options;
  tsg_model_info info;
  tsg_stats stats;
  double t_reached;    ///< last output time written (s)
  double wall_seconds; ///< wall-clock duration of the integration (s)
  tsg_energy e0, e1;   ///< initial and final energies
  int rows;            ///< rows written to trajectory.csv
  int n_slack;         ///< strings slack at the end
  const int *slack;    ///< their 1-based numbers
  int n_ever_slack;    ///< strings that went slack at some output time
  const int *ever_slack;
  const char *output_format; ///< "csv" or "hdf5" (NULL: no "output" entry)
  const char *output_q[16];  ///< names of the recorded quantities
  int n_output_q;
  int output_vtk;
} tsgi_summary;

/// Write summary.json atomically (temporary file then rename). When the disk is full (or
/// the file size limit reached) it is rewritten in place within the room the "running"
/// summary reserved. Returns 0 on success.
int tsgi_summary_write(const char *path, const tsgi_summary *s);

/// The one write-fsync-rename helper: @p fill writes the content (returns nonzero on
/// failure) into a new temporary file ".NAME.PID.N.tmp" in the same directory, created
/// with O_CREAT|O_EXCL|O_NOFOLLOW (never through a planted link, never into a device);
/// it is flushed, fsync'ed and renamed over @p path (replacing the entry, never writing
/// through it), and the directory is fsync'ed. Returns 0, or an errno value (the
/// temporary file is removed).
int tsgi_write_atomic(const char *path, int (*fill)(FILE *f, void *ctx), void *ctx);
/// The same, padded with trailing spaces to at least @p reserve bytes.
int tsgi_write_reserved(const char *path, int (*fill)(FILE *f, void *ctx), void *ctx, long reserve);
/// A JSON string literal (escaped; NULL as "").
void tsgi_json_string(FILE *f, const char *s);

/// Names of methods and solvers as used in files and on the command line.
const char *tsgi_method_name(tsg_method m);
const char *tsgi_solver_name(tsg_solver s);
/// Parse a name; returns 0 on success.
int tsgi_method_parse(const char *name, tsg_method *out);
int tsgi_solver_parse(const char *name, tsg_solver *out);

#endif
