/// @file tsgflow_plot.h
/// @brief libtsgflow-plot: figures of tsgflow runs as PNG files (PLplot, "pngcairo").
///
/// A second library beside libtsgflow: the core library never links PLplot (PLplot can
/// call exit(), and its start-up of cairo, pango and fontconfig would cost every run).
/// This library stands on the public API of tsgflow.h only; link it (tsgflow::plot, or
/// `pkg-config tsgflow-plot`) only where figures are drawn.
/*
 * Design note. The drawing functions take plain in-memory arrays and know nothing of
 * models or simulations; plot/run_figures.c turns a run's trajectory and model into
 * those arrays. Each call opens its own PLplot stream (plmkstrm), draws one page and ends
 * that stream (plend1), restoring the caller's current stream, so figures can be drawn in
 * any order. The output file is opened here (fopen) and handed to PLplot (plsfile): PLplot
 * itself would retry and then exit() on a file it cannot open. PLplot's own error
 * messages are captured with plsError() and returned in @p err, never printed; the
 * written file is checked for the PNG signature afterwards.
 *
 * Limits: PLplot keeps global state, so these functions are not thread-safe; PLplot still
 * calls exit() when it runs out of memory (a documented PLplot limitation).
 *
 * Conventions: times in s, positions in m, velocities in m/s. Non-finite values break a
 * curve (the line is interrupted), log-scale values are floored at TSG_PLOT_LOG_FLOOR.
 * Every drawing function returns TSG_OK, TSG_ERR_ARG (bad arguments), TSG_ERR_NOMEM or
 * TSG_ERR_IO (file or PLplot failure) and writes a one-line reason into @p err (may be
 * NULL) on failure.
 */
#ifndef TSGFLOW_PLOT_H
#define TSGFLOW_PLOT_H

#include <stddef.h>

#include "tsgflow.h"

#if defined(__GNUC__) || defined(__clang__)
#define TSG_PLOT_API __attribute__((visibility("default")))
#else
#define TSG_PLOT_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------ */
/* Drawing primitives (plot/plots.c)                                                    */
/* ------------------------------------------------------------------------------------ */

/// Smallest value drawn on a logarithmic axis (zeros and smaller values are floored).
#define TSG_PLOT_LOG_FLOOR 1e-17
/// Number of distinct curve colours before they repeat.
#define TSG_PLOT_NCOLORS 10
/// Colour index of black (axes ink), e.g. for legend entries that only show a line style.
#define TSG_PLOT_INK (-1)
/// Legend entries shown per panel; further curves are summarised as "... and N more".
#define TSG_PLOT_MAX_LEGEND 12

/// One curve of a panel.
typedef struct {
  const char *label; ///< legend text; NULL or "" keeps the curve out of the legend
  const double *t;   ///< n abscissae (usually time, s), increasing
  const double *y;   ///< n ordinates
  int n;             ///< number of points (>= 1)
  int color;         ///< colour index, modulo TSG_PLOT_NCOLORS, or TSG_PLOT_INK
  int dashed;        ///< nonzero: dashed line
} tsg_curve;

/// One panel (axes) of a figure; panels are stacked vertically and share the x range.
/// The legend lists the labelled curves, or the @p legend entries if given (their data
/// are not used: only label, colour and dash); a panel whose legend equals the previous
/// panel's shows none.
typedef struct {
  const char *ylabel;      ///< y axis label with its unit, e.g. "x (m)"
  const tsg_curve *curves; ///< n_curves curves
  int n_curves;            ///< >= 1
  int log_y;               ///< nonzero: logarithmic y axis
  const tsg_curve *legend; ///< NULL, or n_legend legend entries replacing the curves'
  int n_legend;
} tsg_panel;

/// A whole figure.
typedef struct {
  const char *title;       ///< page title (may be NULL)
  const char *subtitle;    ///< smaller line under the title (may be NULL)
  const char *xlabel;      ///< x axis label under the bottom panel; NULL: "time t (s)"
  const tsg_panel *panels; ///< n_panels panels, top to bottom
  int n_panels;            ///< 1 .. 8
  int width, height;       ///< pixels; 0: 1200 × 900
} tsg_figure;

/// Draw a figure of stacked panels into the PNG file @p path.
/// @return TSG_OK; TSG_ERR_ARG (bad arguments), TSG_ERR_NOMEM, TSG_ERR_IO (file or PLplot
/// failure), with a one-line reason in @p err.
TSG_PLOT_API tsg_status tsg_plot_figure(const char *path, const tsg_figure *fig, char *err,
                                        size_t err_size);

/// Several series against time, one panel per component (e.g. x, y, z of nodes 4, 5, 6).
/// @p data holds n_series × n_panels × n_t values: series s, panel p, time k at
/// data[(s * n_panels + p) * n_t + k]. @p labels has n_series legend texts (may be NULL).
/// @return TSG_OK; TSG_ERR_ARG (bad arguments), TSG_ERR_NOMEM, TSG_ERR_IO (file or PLplot
/// failure), with a one-line reason in @p err.
TSG_PLOT_API tsg_status tsg_plot_series(const char *path, const char *title,
                                        const char *const *ylabels, int n_panels, const double *t,
                                        int n_t, int n_series, const double *data,
                                        const char *const *labels, char *err, size_t err_size);

/// One run of several series drawn against another on shared axes: run A solid, run B
/// dashed, the same colour per series. Layouts of data_a / data_b as in tsg_plot_series
/// (each with its own times). @p run_a, @p run_b name the runs in the legend.
typedef struct {
  const char *title;
  const char *const *ylabels; ///< n_panels labels
  int n_panels;
  int n_series;
  const char *const *labels; ///< n_series series names (e.g. "node 4"); may be NULL
  const char *run_a, *run_b; ///< run names (e.g. "with fluid", "without fluid")
  const double *t_a;         ///< n_a times of run A
  int n_a;
  const double *data_a;
  const double *t_b; ///< n_b times of run B
  int n_b;
  const double *data_b;
} tsg_overlay;
/// Draw an overlay of two runs into the PNG file @p path.
/// @return TSG_OK; TSG_ERR_ARG (bad arguments), TSG_ERR_NOMEM, TSG_ERR_IO (file or PLplot
/// failure), with a one-line reason in @p err.
TSG_PLOT_API tsg_status tsg_plot_series_overlay(const char *path, const tsg_overlay *ov, char *err,
                                                size_t err_size);

/// Several series on one logarithmic panel (errors): series s at data[s * n_t + k].
/// @return TSG_OK; TSG_ERR_ARG (bad arguments), TSG_ERR_NOMEM, TSG_ERR_IO (file or PLplot
/// failure), with a one-line reason in @p err.
TSG_PLOT_API tsg_status tsg_plot_log_series(const char *path, const char *title, const char *ylabel,
                                            const double *t, int n_t, int n_series,
                                            const double *data, const char *const *labels,
                                            char *err, size_t err_size);

/// Views of a structure at several times, drawn side by side with the same axes.
typedef struct {
  int n_nodes;             ///< nodes (1-based numbers in the pair arrays)
  int n_frames;            ///< 1 .. 6
  const double *times;     ///< n_frames times, s (frame titles)
  const double *xyz;       ///< n_frames × n_nodes × 3 positions, m
  int n_bars;              ///< bars
  const int *bar_nodes;    ///< 2 × n_bars node numbers (1-based)
  int n_strings;           ///< strings
  const int *string_nodes; ///< 2 × n_strings node numbers (1-based)
  int has_ground;          ///< nonzero: draw the ground plane at z = ground_z
  double ground_z;         ///< m
  int has_flow;            ///< nonzero: draw the fluid velocity as an arrow
  double flow[3];          ///< fluid velocity, m/s
  int width, height;       ///< pixels; 0: 1800 × 600
  int has_surface;         ///< nonzero: draw the still-water level of a free surface
  double surface_z;        ///< m
} tsg_structure_views;

/// Time-lapse 3D views: bars thick black, strings thin red, ground grey, flow blue.
/// @return TSG_OK; TSG_ERR_ARG (bad arguments), TSG_ERR_NOMEM, TSG_ERR_IO (file or PLplot
/// failure), with a one-line reason in @p err.
TSG_PLOT_API tsg_status tsg_plot_structure_3d(const char *path, const char *title,
                                              const tsg_structure_views *views, char *err,
                                              size_t err_size);

/* ------------------------------------------------------------------------------------ */
/* A run's trajectory.csv (plot/trajectory_csv.c)                                       */
/* ------------------------------------------------------------------------------------ */

/* Reader of a run's DIR/trajectory.csv (written by `tsgflow run`).
 *
 * The contract: a header `t`, then for each node i (1-based) `n{i}_x,n{i}_y,n{i}_z`, then
 * for each node `n{i}_vx,n{i}_vy,n{i}_vz`; one row per output time; numbers as %.17g, so
 * that they read back bit for bit. A run that failed may leave a partial last line: it is
 * dropped (and reported in `truncated`); a missing final newline is fine. Any other row
 * with a wrong number of fields, a field that is not a number, a header that does not
 * follow the contract or times that go backwards is an error naming the line.
 */
/// A trajectory read from a CSV file. Arrays are owned by the struct.
typedef struct {
  int n_nodes;      ///< nodes of the model
  int n_rows;       ///< output times read
  double *t;        ///< n_rows times, s
  double *pos;      ///< n_rows × n_nodes × 3 positions, m: pos[(k * n_nodes + i) * 3 + c]
  double *vel;      ///< n_rows × n_nodes × 3 velocities, m/s, same layout
  int truncated;    ///< nonzero: a partial last line was dropped
  int unterminated; ///< nonzero: the last line had no newline (it was complete and kept)
} tsg_trajectory;

/// Read @p path into @p out (zeroed first; free with tsg_trajectory_free()). Fails with
/// TSG_ERR_IO if the file cannot be read and TSG_ERR_INPUT if it breaks the contract,
/// with "FILE:LINE: message" in @p err (may be NULL). A file with a header but no complete
/// row is an error too.
/// @return TSG_OK; TSG_ERR_ARG (NULL pointer), TSG_ERR_IO, TSG_ERR_INPUT, TSG_ERR_NOMEM.
TSG_PLOT_API tsg_status tsg_trajectory_read(const char *path, tsg_trajectory *out, char *err,
                                            size_t err_size);

/// Free the arrays of @p tr and zero it (NULL is accepted).
TSG_PLOT_API void tsg_trajectory_free(tsg_trajectory *tr);

/// Position (3 doubles) of 1-based @p node at row @p k.
static inline const double *tsg_trajectory_pos(const tsg_trajectory *tr, int k, int node) {
  return tr->pos + ((size_t)k * (size_t)tr->n_nodes + (size_t)(node - 1)) * 3;
}
/// Velocity (3 doubles) of 1-based @p node at row @p k.
static inline const double *tsg_trajectory_vel(const tsg_trajectory *tr, int k, int node) {
  return tr->vel + ((size_t)k * (size_t)tr->n_nodes + (size_t)(node - 1)) * 3;
}

/* ------------------------------------------------------------------------------------ */
/* The figures of a run (plot/run_figures.c)                                            */
/* ------------------------------------------------------------------------------------ */

/* The figures of a run (what `tsgflow plot` draws), from its trajectory and its model.
 *
 * Figures that need the model (bar length error, fixed-node error, time-lapse) are
 * skipped when no model is given, and the result says which and why; so are figures
 * that do not apply (no fixed nodes). The quantities follow the paper's figures:
 * - bar length error of bar (i, j): |‖n_j(t) − n_i(t)‖ − l(0)|, with l(0) the bar length
 *   of the model's initial geometry (Fig. 3);
 * - fixed-node error of a node fixed by `fix` constraints: the distance, over its fixed
 *   axes, from the position it is fixed at (`at`, or its initial position) (Fig. 4).
 */
/// Longest path of a written figure.
#define TSG_FIG_PATH_MAX 4096
/// Most figures (and notes) of one call.
#define TSG_FIG_MAX 8
/// Most nodes drawn in the coordinate and velocity figures.
#define TSG_FIG_MAX_NODES 10
/// Most views in the time-lapse figure.
#define TSG_FIG_MAX_TIMES 6

/// What to draw.
typedef struct {
  const char *dir;               ///< output directory (must exist)
  const tsg_trajectory *run;     ///< the run
  const char *label;             ///< name of the run in titles and legends (may be NULL)
  const tsg_model *model;        ///< finalised model of the run, or NULL
  const tsg_trajectory *compare; ///< a second run for the overlays, or NULL
  const char *label2;            ///< name of the second run (may be NULL)
  const int *nodes;              ///< 1-based nodes of the coordinate figures
  int n_nodes;                   ///< 0: 4, 5, 6 if there are >= 6 nodes, else up to 6
  const double *times;           ///< times of the time-lapse views, s
  int n_times;                   ///< 0: 0, 1, 2 s (or start, middle, end if shorter)
} tsg_run_plot;

/// What was drawn.
typedef struct {
  int n_written;                               ///< figures written
  char written[TSG_FIG_MAX][TSG_FIG_PATH_MAX]; ///< their paths
  int n_notes;                                 ///< figures skipped
  char notes[TSG_FIG_MAX][256];                ///< "NAME.png: reason"
} tsg_run_plot_result;

/// Draw the figures of a run into req->dir. TSG_ERR_ARG for bad nodes or times,
/// TSG_ERR_INPUT when the model or the second run does not match the run, TSG_ERR_IO when
/// a figure cannot be written; @p err (may be NULL) gets a one-line reason. Figures
/// written before a failure are listed in @p res.
/// @return TSG_OK, TSG_ERR_ARG, TSG_ERR_INPUT, TSG_ERR_IO, TSG_ERR_NOMEM.
TSG_PLOT_API tsg_status tsg_plot_run(const tsg_run_plot *req, tsg_run_plot_result *res, char *err,
                                     size_t err_size);

/// The nodes fixed by the model's `fix` constraints, in order of first appearance:
/// 1-based node, axes bits (TSG_AXIS_*; constraints on the same node are merged) and the
/// position it is fixed at (3 doubles: `at` if given, else its initial position). Arrays
/// (any may be NULL) hold @p cap entries; *count receives the number of fixed nodes, which
/// may exceed @p cap.
/// @return TSG_OK; TSG_ERR_ARG (NULL model or count); TSG_ERR_INPUT (a fix constraint names
/// no node of the model); TSG_ERR_NOMEM.
TSG_PLOT_API tsg_status tsg_plot_fixed_nodes(const tsg_model *model, int *nodes, unsigned *axes,
                                             double *at, int cap, int *count);

/// Bar length errors |‖n_j − n_i‖ − l(0)| (m) of every bar at every row of @p tr:
/// out[b * n_rows + k] for bar b. @p out holds bars × n_rows doubles.
/// @return TSG_OK; TSG_ERR_ARG (NULL pointer); TSG_ERR_INPUT (the model does not match the
/// run); TSG_ERR_NOMEM.
TSG_PLOT_API tsg_status tsg_plot_bar_length_errors(const tsg_model *model, const tsg_trajectory *tr,
                                                   double *out);

/// Distances (m) of the fixed nodes from their fixed positions, over their fixed axes:
/// out[f * n_rows + k] for the f-th node of tsg_plot_fixed_nodes().
/// @return as tsg_plot_bar_length_errors().
TSG_PLOT_API tsg_status tsg_plot_fixed_node_errors(const tsg_model *model, const tsg_trajectory *tr,
                                                   double *out);

/* ---- Animation frames (H6, issue #13 §4: plot/animate.c) ---------------------------- */
/// Draw one PNG per row of @p r (tsg_results_read()) of model @p m into the files named by
/// the printf pattern @p pattern (one %d for the 0-based row), @p width × @p height pixels,
/// in view @p view ('x', 'y', 'z' along that axis, 'i' isometric) with limits that frame
/// the whole motion: bars thick, strings coloured by tension, slack strings dashed, the
/// ground, the time on each frame.
/// @return TSG_OK; TSG_ERR_ARG (message in @p err).
TSG_PLOT_API tsg_status tsg_plot_animation_frames(const tsg_model *m, const tsg_results *r,
                                                  const char *pattern, char view, int width,
                                                  int height, char *err, size_t err_size);

#ifdef __cplusplus
}
#endif
#endif /* TSGFLOW_PLOT_H */
