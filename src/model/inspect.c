/* Read-back of a model for the public API's clients (tsgflow.h, "Model inspection"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"
#include "dynamics/bar_mass.h"
#include "dynamics/dynamics.h"
#include "fluid/fluid.h"
#include "model/model_impl.h"

tsg_status tsg_model_get_bar(const tsg_model *model, int index, tsg_bar_def *out) {
  if (!model || !out || index < 0 || index >= model->n_bars) return TSG_ERR_ARG;
  *out = model->bars[index];
  return TSG_OK;
}

tsg_status tsg_model_get_string(const tsg_model *model, int index, tsg_string_def *out) {
  if (!model || !out || index < 0 || index >= model->n_strings) return TSG_ERR_ARG;
  *out = model->strings[index];
  return TSG_OK;
}

tsg_status tsg_model_get_constraint(const tsg_model *model, int index, tsg_constraint_def *out) {
  if (!model || !out || index < 0 || index >= model->n_cons) return TSG_ERR_ARG;
  *out = model->cons[index];
  return TSG_OK;
}

tsg_status tsg_model_get_gravity(const tsg_model *model, double g[3]) {
  if (!model || !g) return TSG_ERR_ARG;
  memcpy(g, model->gravity, sizeof model->gravity);
  return TSG_OK;
}

tsg_status tsg_model_get_ground(const tsg_model *model, tsg_ground_def *out) {
  if (!model || !out) return TSG_ERR_ARG;
  *out = model->ground;
  return TSG_OK;
}

tsg_status tsg_model_get_fluid(const tsg_model *model, tsg_fluid_def *out) {
  if (!model || !out) return TSG_ERR_ARG;
  *out = model->fluid;
  return TSG_OK;
}

tsg_status tsg_model_get_bar_properties(const tsg_model *model, double *length, double *mass,
                                        double *added_mass) {
  if (!model) return TSG_ERR_ARG;
  if (!model->finalized) return TSG_ERR_STATE;
  const size_t nb = (size_t)model->nb;
  if (length) memcpy(length, model->L, nb * sizeof(double));
  if (mass) memcpy(mass, model->mb, nb * sizeof(double));
  if (added_mass) memcpy(added_mass, model->mA, nb * sizeof(double));
  return TSG_OK;
}

/* Generalised force of bar i's two ends from their accelerations a (6 doubles): the bar's
 * mass matrix (eq. 66, [m/3 m/6; m/6 m/3] along the bar, with the added mass normal to
 * it) times a. Returns the larger norm of the two end forces. */
static double bar_end_force(const tsg_model *m, int i, const double *a) {
  const double *a1 = a, *a2 = a + 3;
  double b[3], g1[3], g2[3], f1[3], f2[3];
  v3_sub(m->n0 + 6 * i + 3, m->n0 + 6 * i, b);
  const double il2 = 1.0 / v3_dot(b, b);
  if (m->general_mass) { /* point masses, a free surface: bar_mass.h */
    tsgi_bar_mass M = tsgi_model_bar_mass(m, i, m->n0, 0.0, 1);
    tsgi_bar_mass_mul_nodal(&M, b, il2, a1, a2, f1, f2);
    return fmax(v3_norm(f1), v3_norm(f2));
  }
  for (int k = 0; k < 3; k++) {
    g1[k] = a1[k] / 3.0 + a2[k] / 6.0;
    g2[k] = a1[k] / 6.0 + a2[k] / 3.0;
  }
  v3_bar_mass_mul(b, il2, m->mb[i], m->mA[i], g1, f1);
  v3_bar_mass_mul(b, il2, m->mb[i], m->mA[i], g2, f2);
  return fmax(v3_norm(f1), v3_norm(f2));
}

tsg_status tsg_model_rest_forces(const tsg_model *model, double *tension, double *bar_residual,
                                 double *bar_acceleration) {
  if (!model) return TSG_ERR_ARG;
  if (!model->finalized) return TSG_ERR_STATE;
  const size_t nc = (size_t)model->ncoord;
  double *zero = calloc(nc + 1, sizeof(double)), *acc = malloc(sizeof(double) * (nc + 1));
  tsgi_dyn *d = NULL;
  tsg_status st = zero && acc ? tsgi_dyn_create(model, model->sim.solver, &d) : TSG_ERR_NOMEM;
  for (int s = 0; !st && tension && s < model->ns; s++)
    tension[s] = tsgi_string_tension(model, NULL, s, model->n0, zero);
  if (!st && (bar_residual || bar_acceleration))
    st = tsgi_dyn_eval(d, 0.0, model->n0, zero, acc, NULL);
  for (int i = 0; !st && i < model->nb; i++) {
    const double *a = acc + 6 * i;
    if (bar_residual) bar_residual[i] = bar_end_force(model, i, a);
    if (bar_acceleration) bar_acceleration[i] = fmax(v3_norm(a), v3_norm(a + 3));
  }
  for (int j = 0; !st && j < model->npart; j++) { /* particles after the bars */
    const int e = 2 * model->nb + j;
    const double a = v3_norm(acc + 3 * e);
    const double mass =
        model->end_mass[e] + tsgi_fluid_sphere_added_mass(model, 0.0, e, model->n0 + 3 * e);
    if (bar_residual) bar_residual[model->nb + j] = mass * a;
    if (bar_acceleration) bar_acceleration[model->nb + j] = a;
  }
  tsgi_dyn_destroy(&d);
  free(zero);
  free(acc);
  return st;
}

double tsg_model_surface_z(const tsg_model *model, const double xyz[3], double t) {
  if (!model || !xyz || !model->fluid.enabled || !model->fluid.has_surface) return NAN;
  return tsgi_fluid_surface_z(&model->fluid, model->gravity, xyz, t);
}
