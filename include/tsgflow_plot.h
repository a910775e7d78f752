/* Figures as PNG files (PLplot with its cairo driver, "pngcairo").
 *
 * Design note. The drawing functions take plain in-memory arrays and know nothing of
 * models or simulations; src/plots/run_figures.c turns a run's trajectory and model into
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
 * curve (the line is interrupted), log-scale values are floored at TSGI_PLOT_LOG_FLOOR.
 * Every function returns TSG_OK, TSG_ERR_ARG (bad arguments), TSG_ERR_NOMEM or
 * TSG_ERR_IO (file or PLplot failure) and writes a one-line reason into @p err (may be
 * NULL) on failure.
 */
#ifndef TSG_PLOTS_H
#define TSG_PLOTS_H

#include <stddef.h>

#include "tsgflow.h"

/// Smallest value drawn on a logarithmic axis (zeros and smaller values are floored).
#define TSGI_PLOT_LOG_FLOOR 1e-17
/// Number of distinct curve colours before they repeat.
#define TSGI_PLOT_NCOLORS 10
/// Colour index of black (axes ink), e.g. for legend entries that only show a line style.
#define TSGI_PLOT_INK (-1)
/// Legend entries shown per panel; further curves are summarised as "... and N more".
#define TSGI_PLOT_MAX_LEGEND 12

/// One curve of a panel.
typedef struct {
  const char *label; ///< legend text; NULL or "" keeps the curve out of the legend
  const double *t;   ///< n abscissae (usually time, s), increasing
  const double *y;   ///< n ordinates
  int n;             ///< number of points (>= 1)
  int color;         ///< colour index, modulo TSGI_PLOT_NCOLORS, or TSGI_PLOT_INK
  int dashed;        ///< nonzero: dashed line
} tsgi_curve;

/// One panel (axes) of a figure; panels are stacked vertically and share the x range.
/// The legend lists the labelled curves, or the @p legend entries if given (their data
/// are not used: only label, colour and dash); a panel whose legend equals the previous
/// panel's shows none.
typedef struct {
  const char *ylabel;       ///< y axis label with its unit, e.g. "x (m)"
  const tsgi_curve *curves; ///< n_curves curves
  int n_curves;             ///< >= 1
  int log_y;                ///< nonzero: logarithmic y axis
  const tsgi_curve *legend; ///< NULL, or n_legend legend entries replacing the curves'
  int n_legend;
} tsgi_panel;

/// A whole figure.
typedef struct {
  const char *title;        ///< page title (may be NULL)
  const char *subtitle;     ///< smaller line under the title (may be NULL)
  const char *xlabel;       ///< x axis label under the bottom panel; NULL: "time t (s)"
  const tsgi_panel *panels; ///< n_panels panels, top to bottom
  int n_panels;             ///< 1 .. 8
  int width, height;        ///< pixels; 0: 1200 × 900
} tsgi_figure;

/// Draw a figure of stacked panels into the PNG file @p path.
tsg_status tsgi_plot_figure(const char *path, const tsgi_figure *fig, char *err, size_t err_size);

/// Several series against time, one panel per component (e.g. x, y, z of nodes 4, 5, 6).
/// @p data holds n_series × n_panels × n_t values: series s, panel p, time k at
/// data[(s * n_panels + p) * n_t + k]. @p labels has n_series legend texts (may be NULL).
tsg_status tsgi_plot_series(const char *path, const char *title, const char *const *ylabels,
                            int n_panels, const double *t, int n_t, int n_series,
                            const double *data, const char *const *labels, char *err,
                            size_t err_size);

/// One run of several series drawn against another on shared axes: run A solid, run B
/// dashed, the same colour per series. Layouts of data_a / data_b as in tsgi_plot_series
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
} tsgi_overlay;
tsg_status tsgi_plot_series_overlay(const char *path, const tsgi_overlay *ov, char *err,
                                    size_t err_size);

/// Several series on one logarithmic panel (errors): series s at data[s * n_t + k].
tsg_status tsgi_plot_log_series(const char *path, const char *title, const char *ylabel,
                                const double *t, int n_t, int n_series, const double *data,
                                const char *const *labels, char *err, size_t err_size);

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
} tsgi_structure_views;

/// Time-lapse 3D views: bars thick black, strings thin red, ground grey, flow blue.
tsg_status tsgi_plot_structure_3d(const char *path, const char *title,
                                  const tsgi_structure_views *views, char *err, size_t err_size);

#endif
