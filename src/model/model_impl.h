/* Private layout of a tsg_model.
 *
 * Design note. The user describes "file nodes" (1-based in the API); a file node may
 * be shared by several bars (class-k). Internally, as in the paper, every node is the
 * end of exactly one bar: bar i owns bar-end nodes 2i (its base, n1) and 2i+1 (n2), so
 * the full coordinate vector n has 6·nb entries and bar i's coordinates are n[6i..6i+5].
 * A node on no bar that carries a point mass is a particle: nodal point 2 nb + j, with
 * coordinates n[6 nb + 3j..+2] after the bars' (nn = 2 nb + npart points, 3 nn coordinates).
 * A file node on k bars becomes k bar-end nodes joined by k−1 pins.
 *
 * All constraints of the format (fix a node, fix some coordinates of a node, pin two
 * nodes) are equalities between coordinates or fixings of coordinates. They therefore
 * partition the 6·nb coordinates into classes: a fixed class holds coordinates with a
 * prescribed value; a free class of k coordinates that must stay equal is one reduced
 * coordinate with null-space column entries 1/√k. That gives P⊥ orthonormal and sparse,
 * and n = P†d + P⊥ nc exactly (eq. 59). The explicit rows of P are kept as well, for
 * the paper's A = [M P⊥, −D Pᵀ] and for the Schur complement solve.
 */
#ifndef TSG_MODEL_IMPL_H
#define TSG_MODEL_IMPL_H

#include "tsgflow.h"

/// One row of P: +1 at coordinate `plus`, −1 at `minus` (−1 if none), value d.
typedef struct {
  int plus;
  int minus;
  double d;
  int source; ///< index of the user constraint, or −1 for an implicit pin
} tsg_prow;

/// A friction pair (eq. 49-50): bars a and b (b < 0: against the ground/fixed point).
typedef struct {
  int bar_a;
  int bar_b;
  double eta;
} tsg_friction;

struct tsg_model {
  /* ---- as given ---- */
  int n_nodes, cap_nodes;
  double *node_xyz; /* 3 per file node */
  double *node_vel; /* 3 per file node */
  int n_bars, cap_bars;
  tsg_bar_def *bars;
  int n_strings, cap_strings;
  tsg_string_def *strings;
  int n_cons, cap_cons;
  tsg_constraint_def *cons;
  int n_loads, cap_loads;
  int *load_node;
  double *load_force;
  int n_masses, cap_masses;
  tsg_mass_def *masses;
  double gravity[3];
  tsg_ground_def ground;
  tsg_fluid_def fluid;
  tsg_sim_options sim;
  int sim_set;
  void *output; /* output options (src/output/options.c): one malloc'ed block */

  /* ---- last error ---- */
  char err[512];
  tsg_item_kind err_kind;
  int err_index;
  const char *err_field;

  /* ---- derived by tsg_model_finalize ---- */
  int finalized;
  int nb;             /* bars */
  int ncoord;         /* 3 nn */
  int nn;             /* nodal points: the 2 nb bar ends, then one per particle */
  int npart;          /* particles: nodes on no bar with a point mass (nn = 2 nb + npart) */
  double *L;          /* nominal bar lengths */
  double *mb;         /* bar masses */
  double *dia;        /* bar diameters */
  double *mA;         /* added masses (0 without fluid) */
  double *end_mass;   /* nn: point mass at each nodal point (kg, 0: none; a particle's mass) */
  double *end_sphere; /* nn: diameter of its sphere in a fluid (m, 0: none) */
  int general_mass;   /* some bar is not uniform or not wholly wetted (bar_mass.h) */
  int *end_file_node; /* 2 nb: file node (0-based) of each bar-end node */
  int *fnode_start;   /* n_nodes+1: CSR of bar-end nodes per file node */
  int *fnode_ends;    /* 2 nb */
  int ns;
  int *s_node; /* 2 ns: bar-end nodes of each string */
  double *s_k, *s_mu, *s_l0, *s_strain_limit;
  int n_sdrag, *s_drag; /* the strings with a diameter (fluid drag, issue #10 §4), in order */
  double *w;            /* 6 nb: constant external forces (gravity + loads) at bar ends */
  /* constraints */
  int np; /* rows of P */
  tsg_prow *prow;
  int nr;              /* reduced coordinates (columns of P⊥) */
  int *coord_class;    /* ncoord: reduced index, or −1 when fixed */
  double *coord_fixed; /* ncoord: value of fixed coordinates (0 otherwise) = P†d */
  double *class_w;     /* nr: 1/√k */
  int *class_start;    /* nr+1: CSR of coordinates per class */
  int *class_coords;
  int nfric;
  tsg_friction *fric;
  double *n0; /* ncoord: initial bar-end coordinates */
  double *v0; /* ncoord: initial bar-end velocities */
};

/* Nonzero when all six coordinates of bar i are fixed (a pile, an anchor): its fixing rows
   and its length constraint are redundant by one. */
static inline int tsgi_bar_fully_fixed(const tsg_model *m, int i) {
  for (int k = 0; k < 6; k++)
    if (m->coord_class[6 * i + k] >= 0) return 0;
  return 1;
}

/* Set the model's error (printf-like). Returns TSG_ERR_INPUT. */
tsg_status tsgi_model_fail(tsg_model *m, tsg_item_kind kind, int index, const char *field,
                           const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Check simulation options; NULL if they are valid, else the name of the first bad
   field with a message in msg. Shared by finalisation and tsg_sim_create(). */
const char *tsgi_sim_options_check(const tsg_sim_options *o, char *msg, size_t n);

#endif
