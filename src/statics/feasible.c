/* A feasible self-stress as a linear programme (GLPK, the GNU Linear Programming Kit).
 *
 * Over the self-stress basis Q (members × s) find c maximising t with
 *   sign_j (Q c)_j − t ≥ 0   for every member j (sign +1 string, −1 bar),
 *   Σ_j sign_j (Q c)_j = b   (b members: the mean signed force density is 1).
 * The normalisation bounds the programme; the optimum t > 0 is a self-stress with every
 * string in tension and every bar in compression, the most uniform such one in the sense
 * of its smallest signed force density. */
#include <glpk.h>
#include <math.h>
#include <stdlib.h>

#include "statics/statics_impl.h"

/* GLPK prints through its terminal hook: the library never prints. */
static int quiet(void *info, const char *s) {
  (void)info;
  (void)s;
  return 1;
}

double tsgs_feasible_lp(const tsg_model *m, const double *Q, int s, double *q) {
  const int nm = tsgs_members(m);
  if (s <= 0 || nm <= 0) return NAN;
  glp_term_hook(quiet, NULL);
  glp_prob *lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_cols(lp, s + 1);
  for (int k = 1; k <= s; k++)
    glp_set_col_bnds(lp, k, GLP_FR, 0, 0);
  glp_set_col_bnds(lp, s + 1, GLP_FR, 0, 0);
  glp_set_obj_coef(lp, s + 1, 1.0);
  glp_add_rows(lp, nm + 1);
  int *ind = malloc(sizeof(int) * (size_t)(s + 2));
  double *val = malloc(sizeof(double) * (size_t)(s + 2)), *sum = calloc((size_t)s + 1, 8);
  double t = NAN;
  if (!ind || !val || !sum) goto done;
  for (int j = 0; j < nm; j++) {
    double sg = tsgs_is_string(m, j) ? 1.0 : -1.0;
    for (int k = 0; k < s; k++) {
      ind[k + 1] = k + 1;
      val[k + 1] = sg * Q[(size_t)k * (size_t)nm + (size_t)j];
      sum[k] += val[k + 1];
    }
    ind[s + 1] = s + 1;
    val[s + 1] = -1.0;
    glp_set_mat_row(lp, j + 1, s + 1, ind, val);
    glp_set_row_bnds(lp, j + 1, GLP_LO, 0, 0);
  }
  for (int k = 0; k < s; k++) {
    ind[k + 1] = k + 1;
    val[k + 1] = sum[k];
  }
  glp_set_mat_row(lp, nm + 1, s, ind, val);
  glp_set_row_bnds(lp, nm + 1, GLP_FX, nm, nm);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  if (glp_simplex(lp, &parm) == 0 && glp_get_status(lp) == GLP_OPT) {
    t = glp_get_col_prim(lp, s + 1);
    for (int j = 0; j < nm; j++) {
      double v = 0;
      for (int k = 0; k < s; k++)
        v += Q[(size_t)k * (size_t)nm + (size_t)j] * glp_get_col_prim(lp, k + 1);
      q[j] = v;
    }
  } else if (glp_get_status(lp) == GLP_NOFEAS) {
    t = -INFINITY; /* no combination has a positive mean signed force density */
  }
done:
  free(ind);
  free(val);
  free(sum);
  glp_delete_prob(lp);
  glp_term_hook(NULL, NULL);
  return t;
}
