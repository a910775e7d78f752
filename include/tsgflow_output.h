/// @file tsgflow_output.h
/// @brief Results of a run: which quantities are recorded, at which interval, in which
/// files (CSV, HDF5, VTK for ParaView), and the run summary (summary.json).
///
/// A model carries output options (its `output:` block and the `output_dt` of its
/// `simulation:` block, docs/outputs.md); a ::tsg_output writer records rows of a
/// running ::tsg_sim into a directory. The writer only reads the simulation's state
/// through the public getters: a row costs no right-hand-side evaluation, except for
/// `constraint_forces` and `bar_forces` of models with constraints (one constrained solve
/// per row, which the documentation states). Units are SI; member numbers are 1-based.
#ifndef TSGFLOW_OUTPUT_H
#define TSGFLOW_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#include "tsgflow.h"

#ifdef __cplusplus
extern "C" {
#endif

/// File formats of the time series.
typedef enum {
  TSG_FORMAT_AUTO = 0, ///< CSV up to ::TSG_OUTPUT_AUTO_COLUMNS columns per row, else HDF5
  TSG_FORMAT_CSV = 1,  ///< trajectory.csv plus one QUANTITY.csv per other quantity
  TSG_FORMAT_HDF5 = 2  ///< results.h5
} tsg_output_format;

/// Rows wider than this (columns of trajectory.csv, the time included) make
/// ::TSG_FORMAT_AUTO choose HDF5.
#define TSG_OUTPUT_AUTO_COLUMNS 1000

/// Quantities (bits of tsg_output_options::quantities).
enum {
  TSG_Q_POSITIONS = 1u << 0,         ///< node positions, m
  TSG_Q_VELOCITIES = 1u << 1,        ///< node velocities, m/s
  TSG_Q_TENSIONS = 1u << 2,          ///< string tensions, N (>= 0, 0 when slack)
  TSG_Q_BAR_FORCES = 1u << 3,        ///< bar axial forces, N (compression positive)
  TSG_Q_CONSTRAINT_FORCES = 1u << 4, ///< constraint forces tc, N (one per row of P)
  TSG_Q_FLUID_FORCES = 1u << 5,      ///< fluid force fR on each bar's centre, N (3 each)
  TSG_Q_ENERGY = 1u << 6,            ///< every term of ::tsg_energy, J
  TSG_Q_CONTACTS = 1u << 7,          ///< ground normal force on each node, N (0: no contact)
  TSG_Q_DEFAULT = TSG_Q_POSITIONS | TSG_Q_VELOCITIES,
  TSG_Q_ALL = (1u << 8) - 1
};

/// What a run records. Filled by tsg_default_output_options(); the member lists are
/// 1-based numbers (NULL or count 0: every member). Lists passed to
/// tsg_model_set_output_options() are copied; those returned by
/// tsg_model_output_options() belong to the model.
typedef struct {
  size_t size;              ///< sizeof(tsg_output_options), set by the defaults
  double dt;                ///< output interval, s (> 0; default 0.01)
  tsg_output_format format; ///< default ::TSG_FORMAT_AUTO
  unsigned quantities;      ///< TSG_Q_* bits (default ::TSG_Q_DEFAULT)
  int vtk;                  ///< nonzero: also DIR/vtk/frame_NNNNN.vtp and DIR/run.pvd
  const int *nodes;         ///< selected nodes (positions, velocities, contacts)
  int n_nodes;
  const int *strings; ///< selected strings (tensions)
  int n_strings;
  const int *bars; ///< selected bars (bar_forces, fluid_forces)
  int n_bars;
} tsg_output_options;

/// Default output options (every member, positions and velocities, CSV or HDF5 by size,
/// dt 0.01 s, no VTK).
TSG_API tsg_output_options tsg_default_output_options(void);

/// Store output options with a model (copies the lists). Member numbers are checked
/// against a finalised model here, otherwise by tsg_output_open().
/// @return TSG_OK; TSG_ERR_ARG for a NULL pointer or a wrong size field; TSG_ERR_INPUT
/// for a bad value (tsg_model_error() names the field); TSG_ERR_NOMEM.
TSG_API tsg_status tsg_model_set_output_options(tsg_model *model, const tsg_output_options *o);
/// The output options stored with a model (the defaults if none were set; dt from the
/// model's output interval).
/// @return TSG_OK; TSG_ERR_ARG for a NULL pointer.
TSG_API tsg_status tsg_model_output_options(const tsg_model *model, tsg_output_options *out);

/// Name of one quantity bit ("positions", "tensions", ...); NULL if @p q is not one.
TSG_API const char *tsg_quantity_name(unsigned q);
/// Parse a comma-separated list of quantity names into bits.
/// @return TSG_OK; TSG_ERR_INPUT with a message in @p err (may be NULL) naming the
/// unknown entry.
TSG_API tsg_status tsg_quantities_parse(const char *list, unsigned *out, char *err,
                                        size_t err_size);
/// Name of a format ("auto", "csv", "hdf5"); parse one (0 on success).
TSG_API const char *tsg_format_name(tsg_output_format f);
TSG_API int tsg_format_parse(const char *name, tsg_output_format *out);

/// Columns of trajectory.csv (time included) that @p o gives for @p model.
TSG_API long tsg_output_columns(const tsg_model *model, const tsg_output_options *o);
/// The format a run writes: @p o's own, or for ::TSG_FORMAT_AUTO the one its size calls
/// for.
TSG_API tsg_output_format tsg_output_resolve_format(const tsg_model *model,
                                                    const tsg_output_options *o);

/// A writer of a run's rows.
typedef struct tsg_output tsg_output;

/// What the files record about the run besides the rows (HDF5 attributes).
typedef struct {
  const char *model_text;   ///< the model file's text (may be NULL)
  const char *options_text; ///< the run's options, one "key value" per line (may be NULL)
  long keep_rows;           ///< < 0: new files; >= 0: resume, keep that many rows
} tsg_output_meta;

/// Open the writer of @p model's rows in directory @p dir (which must exist) with
/// options @p o (NULL: the model's). On failure @p err (may be NULL) receives one line.
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_INPUT (a member number out of range); TSG_ERR_IO
/// (a file cannot be written, or too few rows to resume); TSG_ERR_NOMEM.
TSG_API tsg_status tsg_output_open(const tsg_model *model, const tsg_output_options *o,
                                   const char *dir, const tsg_output_meta *meta, tsg_output **out,
                                   char *err, size_t err_size);
/// Record one row: the state of @p sim at its current time, flushed to the files (a
/// killed run keeps every row written before).
/// @return TSG_OK; TSG_ERR_IO (tsg_output_error() says which file); an error of the
/// getters (TSG_ERR_SINGULAR from a constraint solve).
TSG_API tsg_status tsg_output_write(tsg_output *w, tsg_sim *sim);
/// Rows written so far (including the ones kept on resume).
TSG_API long tsg_output_rows(const tsg_output *w);
/// The format in use.
TSG_API tsg_output_format tsg_output_format_used(const tsg_output *w);
/// The main file written ("DIR/trajectory.csv" or "DIR/results.h5"); never NULL.
TSG_API const char *tsg_output_main_file(const tsg_output *w);
/// Last error message of the writer (never NULL).
TSG_API const char *tsg_output_error(const tsg_output *w);
/// Close the files and set *w to NULL.
/// @return TSG_OK; TSG_ERR_IO if the last write or the close failed.
TSG_API tsg_status tsg_output_close(tsg_output **w);

/* ---- reading results back ------------------------------------------------------- */

/// Time series of node positions (and velocities if recorded) of a run directory, read
/// from results.h5 if present, else from trajectory.csv.
typedef struct {
  int rows, nodes; ///< T and N
  double *t;       ///< T times (s)
  double *xyz;     ///< T × N × 3 positions (m)
  double *vel;     ///< T × N × 3 velocities (m/s), NULL if not recorded
  int *node_ids;   ///< N 1-based node numbers
  int strings;     ///< S strings with recorded tensions (0: none)
  double *tension; ///< T × S tensions (N), NULL if not recorded
  int *string_ids; ///< S 1-based string numbers
} tsg_results;

/// Read the results of run directory @p dir into @p r (free with tsg_results_free()).
/// @return TSG_OK; TSG_ERR_IO (no readable results) with a message in @p err.
TSG_API tsg_status tsg_results_read(const char *dir, tsg_results *r, char *err, size_t err_size);
/// Free what tsg_results_read() allocated.
TSG_API void tsg_results_free(tsg_results *r);

/* ---- the run summary (summary.json) --------------------------------------- */

/// What summary.json reports.
typedef struct {
  const char *status;           ///< "ok", "failed" or "interrupted"
  const char *reason;           ///< NULL when ok
  const char *model;            ///< model file path
  const char *model_hash;       ///< identity of the model file ("fnv1a64:HEX"), NULL: none
  const char *const *overrides; ///< the run's --set PATH=VALUE overrides, in order
  int n_overrides;
  tsg_sim_options options;
  double output_dt; ///< s
  tsg_model_info info;
  tsg_stats stats;
  double t_reached;    ///< last output time written (s)
  double wall_seconds; ///< wall-clock duration of the integration (s)
  tsg_energy e0, e1;   ///< initial and final energies
  int rows;            ///< rows written
  int n_slack;         ///< strings slack at the end
  const int *slack;    ///< their 1-based numbers
  int n_ever_slack;    ///< strings that went slack at some output time
  const int *ever_slack;
  tsg_output_format output_format; ///< the format written (TSG_FORMAT_AUTO: not reported)
  unsigned output_quantities;      ///< TSG_Q_* bits recorded
  int output_vtk;                  ///< nonzero: VTK frames were written too
} tsg_run_summary;

/// Write summary.json atomically (temporary file, then rename).
/// @return TSG_OK; TSG_ERR_ARG; TSG_ERR_IO.
TSG_API tsg_status tsg_run_summary_write(const char *path, const tsg_run_summary *s);

/// Replace @p path atomically: @p fill (returns nonzero on failure) writes the content
/// into a new temporary file in the same directory (O_EXCL, O_NOFOLLOW), which is
/// flushed, fsync'ed and renamed over @p path.
/// @return 0, or an errno value (the temporary file is removed).
TSG_API int tsg_write_atomic(const char *path, int (*fill)(FILE *f, void *ctx), void *ctx);

/// Write @p s (NULL: "") to @p f as a JSON string literal, escaped as summary.json's.
TSG_API void tsg_json_string(FILE *f, const char *s);

#ifdef __cplusplus
}
#endif
#endif /* TSGFLOW_OUTPUT_H */
