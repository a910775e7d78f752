/* Modal analysis by a finite-difference Jacobian of the reduced equations of motion.
 *
 * About a state at rest the bar lengths obey d²(‖b‖²)/dt² = 0 exactly, so stretching
 * directions only add zero eigenvalues; the remaining eigenvalues of J are the modes of
 * the structure on its bar-length manifold. */
#include "dynamics/linearize.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"
#include "dynamics/dynamics.h"

static int cmp_mode(const void *a, const void *b) {
  double x = ((const tsgi_mode *)a)->freq_hz, y = ((const tsgi_mode *)b)->freq_hz;
  return x < y ? -1 : x > y;
}

tsg_status tsgi_modes(const tsg_model *m, const double *n, tsgi_mode *modes, int *count) {
  const int nr = m->nr, N = 2 * nr;
  const size_t nc = (size_t)m->ncoord;
  *count = 0;
  if (nr == 0) return TSG_OK;
  tsgi_dyn *d = NULL;
  tsg_status st = tsgi_dyn_create(m, TSG_SOLVER_AUTO, &d);
  if (st) return st;
  double *J = calloc((size_t)N * (size_t)N, sizeof(double));
  double *q = malloc(sizeof(double) * (size_t)N), *qp = malloc(sizeof(double) * (size_t)N);
  double *nf = malloc(sizeof(double) * nc), *vf = malloc(sizeof(double) * nc);
  double *a1 = malloc(sizeof(double) * (size_t)nr), *a2 = malloc(sizeof(double) * (size_t)nr);
  double *wr = malloc(sizeof(double) * (size_t)N), *wi = malloc(sizeof(double) * (size_t)N);
  if (!J || !q || !qp || !nf || !vf || !a1 || !a2 || !wr || !wi) st = TSG_ERR_NOMEM;
  double scale = 0;
  for (int i = 0; i < m->nb; i++)
    scale = fmax(scale, m->L[i]);
  if (!st) {
    tsgi_reduce(m, n, q);
    memset(q + nr, 0, sizeof(double) * (size_t)nr);
    for (int j = 0; j < N && !st; j++) {
      double h = j < nr ? 1e-6 * scale : 1e-6;
      for (int sgn = 0; sgn < 2 && !st; sgn++) {
        memcpy(qp, q, sizeof(double) * (size_t)N);
        qp[j] += sgn ? -h : h;
        tsgi_expand(m, qp, nf, 0);
        tsgi_expand(m, qp + nr, vf, 1);
        st = tsgi_dyn_eval(d, 0.0, nf, vf, NULL, sgn ? a2 : a1);
      }
      /* column j: d/dy_j of [q̇; q̈] */
      if (j >= nr) J[(size_t)j * (size_t)N + (size_t)(j - nr)] = 1.0;
      for (int i = 0; i < nr; i++)
        J[(size_t)j * (size_t)N + (size_t)(nr + i)] = (a1[i] - a2[i]) / (2 * h);
    }
  }
  if (!st) {
    lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', N, J, N, wr, wi, NULL, 1, NULL, 1);
    if (info) st = TSG_ERR_SINGULAR;
  }
  if (!st) {
    double big = 0;
    for (int k = 0; k < N; k++)
      big = fmax(big, hypot(wr[k], wi[k]));
    int c = 0;
    for (int k = 0; k < N; k++) {
      double mag = hypot(wr[k], wi[k]);
      if (wi[k] <= 1e-6 * big || mag < 1e-3 * big) continue; /* bar-length directions */
      modes[c].freq_hz = wi[k] / (2 * TSG_PI);
      modes[c].omega_n = mag;
      modes[c].damping = -wr[k] / mag;
      c++;
    }
    qsort(modes, (size_t)c, sizeof *modes, cmp_mode);
    *count = c;
  }
  free(J);
  free(q);
  free(qp);
  free(nf);
  free(vf);
  free(a1);
  free(a2);
  free(wr);
  free(wi);
  tsgi_dyn_destroy(&d);
  return st;
}

tsg_status tsgi_linearize(const tsg_model *m, const double *n, const double *T, int k, double *Aq,
                          double *Av) {
  const int nr = m->nr;
  const size_t nc = (size_t)m->ncoord;
  tsgi_dyn *d = NULL;
  tsg_status st = tsgi_dyn_create(m, TSG_SOLVER_AUTO, &d);
  if (st) return st;
  double *q = malloc(sizeof(double) * ((size_t)nr + 1)),
         *qp = malloc(sizeof(double) * ((size_t)nr + 1));
  double *nf = malloc(sizeof(double) * nc), *vf = calloc(nc, sizeof(double));
  double *a1 = malloc(sizeof(double) * ((size_t)nr + 1));
  double *a2 = malloc(sizeof(double) * ((size_t)nr + 1));
  if (!q || !qp || !nf || !vf || !a1 || !a2) st = TSG_ERR_NOMEM;
  double scale = 0;
  for (int i = 0; i < m->nb; i++)
    scale = fmax(scale, m->L[i]);
  if (!st) tsgi_reduce(m, n, q);
  for (int j = 0; j < k && !st; j++) {
    const double *t = T + (size_t)j * (size_t)nr;
    for (int kind = 0; kind < 2 && !st; kind++) { /* 0: positions, 1: velocities */
      double h = kind ? 1e-6 : 1e-6 * scale;
      for (int sgn = 0; sgn < 2 && !st; sgn++) {
        double e = sgn ? -h : h;
        for (int i = 0; i < nr; i++)
          qp[i] = kind ? e * t[i] : q[i] + e * t[i];
        if (kind) {
          memcpy(nf, n, sizeof(double) * nc);
          tsgi_expand(m, qp, vf, 1);
        } else {
          tsgi_expand(m, qp, nf, 0);
          memset(vf, 0, sizeof(double) * nc);
        }
        st = tsgi_dyn_eval(d, 0.0, nf, vf, NULL, sgn ? a2 : a1);
      }
      double *out = (kind ? Av : Aq) + (size_t)j * (size_t)nr;
      for (int i = 0; i < nr && !st; i++)
        out[i] = (a1[i] - a2[i]) / (2 * h);
    }
  }
  free(q);
  free(qp);
  free(nf);
  free(vf);
  free(a1);
  free(a2);
  tsgi_dyn_destroy(&d);
  return st;
}
