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
#ifndef TSG_RUN_FIGURES_H
#define TSG_RUN_FIGURES_H

#include <stddef.h>

#include "plots/results_csv.h"
#include "tsgflow.h"

/// Longest path of a written figure.
#define TSGI_FIG_PATH_MAX 4096
/// Most figures (and notes) of one call.
#define TSGI_FIG_MAX 8
/// Most nodes drawn in the coordinate and velocity figures.
#define TSGI_FIG_MAX_NODES 10
/// Most views in the time-lapse figure.
#define TSGI_FIG_MAX_TIMES 6

/// What to draw.
typedef struct {
  const char *dir;                ///< output directory (must exist)
  const tsgi_trajectory *run;     ///< the run
  const char *label;              ///< name of the run in titles and legends (may be NULL)
  const tsg_model *model;         ///< finalised model of the run, or NULL
  const tsgi_trajectory *compare; ///< a second run for the overlays, or NULL
  const char *label2;             ///< name of the second run (may be NULL)
  const int *nodes;               ///< 1-based nodes of the coordinate figures
  int n_nodes;                    ///< 0: 4, 5, 6 if there are >= 6 nodes, else up to 6
  const double *times;            ///< times of the time-lapse views, s
  int n_times;                    ///< 0: 0, 1, 2 s (or start, middle, end if shorter)
} tsgi_run_plot;

/// What was drawn.
typedef struct {
  int n_written;                                 ///< figures written
  char written[TSGI_FIG_MAX][TSGI_FIG_PATH_MAX]; ///< their paths
  int n_notes;                                   ///< figures skipped
  char notes[TSGI_FIG_MAX][256];                 ///< "NAME.png: reason"
} tsgi_run_plot_result;

/// Draw the figures of a run into req->dir. TSG_ERR_ARG for bad nodes or times,
/// TSG_ERR_INPUT when the model or the second run does not match the run, TSG_ERR_IO when
/// a figure cannot be written; @p err (may be NULL) gets a one-line reason. Figures
/// written before a failure are listed in @p res.
tsg_status tsgi_plot_run(const tsgi_run_plot *req, tsgi_run_plot_result *res, char *err,
                         size_t err_size);

/// The nodes fixed by the model's `fix` constraints, in order of first appearance:
/// 1-based node, axes bits (TSG_AXIS_*; constraints on the same node are merged) and the
/// position it is fixed at (3 doubles: `at` if given, else its initial position). Arrays
/// (any may be NULL) hold @p cap entries; *count receives the number of fixed nodes, which
/// may exceed @p cap.
tsg_status tsgi_model_fixed_nodes(const tsg_model *model, int *nodes, unsigned *axes, double *at,
                                  int cap, int *count);

/// Bar length errors |‖n_j − n_i‖ − l(0)| (m) of every bar at every row of @p tr:
/// out[b * n_rows + k] for bar b. @p out holds bars × n_rows doubles.
tsg_status tsgi_bar_length_errors(const tsg_model *model, const tsgi_trajectory *tr, double *out);

/// Distances (m) of the fixed nodes from their fixed positions, over their fixed axes:
/// out[f * n_rows + k] for the f-th node of tsgi_model_fixed_nodes().
tsg_status tsgi_fixed_node_errors(const tsg_model *model, const tsgi_trajectory *tr, double *out);

#endif
