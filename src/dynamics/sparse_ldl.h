/* Sparse LDLᵀ of a symmetric positive definite matrix whose pattern is fixed: the
 * symbolic analysis (AMD ordering from SuiteSparse, elimination tree, the pattern of L
 * and the position of every entry) is done once; each numeric factorisation then walks
 * precomputed index lists, allocates nothing and divides once per row. Used for the
 * Schur complement S = P G Pᵀ of the constrained solve (dynamics.c). */
#ifndef TSG_SPARSE_LDL_H
#define TSG_SPARSE_LDL_H

#include "tsgflow.h"

typedef struct tsgi_ldl tsgi_ldl;

/// Symbolic analysis of the n × n pattern given by its upper triangle by columns: column j
/// holds rows Ai[Ap[j]..Ap[j+1]) with every row ≤ j, sorted, no duplicates, the diagonal
/// present. When the rows come in triples with whole 3×3 blocks (whole-node constraints)
/// the analysis and the factorisation work on those blocks.
/// @return TSG_OK; TSG_ERR_NOMEM; TSG_ERR_TOO_LARGE if L would overflow an int.
tsg_status tsgi_ldl_analyze(int n, const int *Ap, const int *Ai, tsgi_ldl **out);
void tsgi_ldl_destroy(tsgi_ldl **f);

/// Where entry (i, j) of the matrix (either triangle) lives in tsgi_ldl_values(); −1 if
/// it is not in the pattern. For the set-up, not for the numeric phase (a binary search).
int tsgi_ldl_slot(const tsgi_ldl *f, int i, int j);
/// The matrix values (tsgi_ldl_nnz() of them, in the factor's internal order), to be
/// filled through the slots before each tsgi_ldl_factor().
double *tsgi_ldl_values(tsgi_ldl *f);
int tsgi_ldl_nnz(const tsgi_ldl *f);

/// Numeric factorisation of the values. @return TSG_OK, or TSG_ERR_SINGULAR when a pivot
/// (of the scalar LDLᵀ, also inside 3×3 blocks) is not positive or the smallest is below
/// 1e-13 times the largest (the matrix is singular or indefinite to working precision).
tsg_status tsgi_ldl_factor(tsgi_ldl *f);
/// Solve S x = b in place (x holds b on entry), with the last factorisation.
void tsgi_ldl_solve(tsgi_ldl *f, double *x);
/// Entries of L (strictly lower), for the documentation of the fill.
long tsgi_ldl_factor_nnz(const tsgi_ldl *f);

#endif
