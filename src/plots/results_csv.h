/* Reader of a run's DIR/trajectory.csv (written by `tsgflow run`).
 *
 * The contract: a header `t`, then for each node i (1-based) `n{i}_x,n{i}_y,n{i}_z`, then
 * for each node `n{i}_vx,n{i}_vy,n{i}_vz`; one row per output time; numbers as %.17g, so
 * that they read back bit for bit. A run that failed may leave a partial last line: it is
 * dropped (and reported in `truncated`); a missing final newline is fine. Any other row
 * with a wrong number of fields, a field that is not a number, a header that does not
 * follow the contract or times that go backwards is an error naming the line.
 */
#ifndef TSG_RESULTS_CSV_H
#define TSG_RESULTS_CSV_H

#include <stddef.h>

#include "tsgflow.h"

/// A trajectory read from a CSV file. Arrays are owned by the struct.
typedef struct {
  int n_nodes;      ///< nodes of the model
  int n_rows;       ///< output times read
  double *t;        ///< n_rows times, s
  double *pos;      ///< n_rows × n_nodes × 3 positions, m: pos[(k * n_nodes + i) * 3 + c]
  double *vel;      ///< n_rows × n_nodes × 3 velocities, m/s, same layout
  int truncated;    ///< nonzero: a partial last line was dropped
  int unterminated; ///< nonzero: the last line had no newline (it was complete and kept)
} tsgi_trajectory;

/// Read @p path into @p out (zeroed first; free with tsgi_trajectory_free()). Fails with
/// TSG_ERR_IO if the file cannot be read and TSG_ERR_INPUT if it breaks the contract,
/// with "FILE:LINE: message" in @p err (may be NULL). A file with a header but no complete
/// row is an error too.
tsg_status tsgi_trajectory_read(const char *path, tsgi_trajectory *out, char *err, size_t err_size);

/// Free the arrays of @p tr and zero it (NULL is accepted).
void tsgi_trajectory_free(tsgi_trajectory *tr);

/// Position (3 doubles) of 1-based @p node at row @p k.
static inline const double *tsgi_trajectory_pos(const tsgi_trajectory *tr, int k, int node) {
  return tr->pos + ((size_t)k * (size_t)tr->n_nodes + (size_t)(node - 1)) * 3;
}
/// Velocity (3 doubles) of 1-based @p node at row @p k.
static inline const double *tsgi_trajectory_vel(const tsgi_trajectory *tr, int k, int node) {
  return tr->vel + ((size_t)k * (size_t)tr->n_nodes + (size_t)(node - 1)) * 3;
}

#endif
