/* A bar's mass matrix from the model (bar_mass.h): the rigid bar with its point masses,
 * and in a fluid the added masses of the bar's wetted segment and of wetted spheres. */
#include "dynamics/bar_mass.h"

#include "fluid/fluid.h"
#include "model/model_impl.h"

tsgi_bar_mass tsgi_model_bar_mass(const tsg_model *m, int i, const double *n, double t,
                                  int with_fluid) {
  const double *n1 = n + 6 * i;
  double me[2];
  with_fluid = with_fluid && m->fluid.enabled;
  for (int e = 0; e < 2; e++)
    me[e] = m->end_mass[2 * i + e] +
            (with_fluid ? tsgi_fluid_sphere_added_mass(m, t, 2 * i + e, n1 + 3 * e) : 0.0);
  tsgi_bar_mass M = tsgi_bar_mass_rigid(m->mb[i], me[0], me[1]);
  if (!with_fluid) return M;
  tsgi_wet w = {1.0, 0.0, 1.0 / 12.0, 0.0, 0};
  if (m->fluid.has_surface) {
    double b[3], r[3];
    for (int k = 0; k < 3; k++) {
      b[k] = n1[3 + k] - n1[k];
      r[k] = 0.5 * (n1[k] + n1[3 + k]);
    }
    tsgi_fluid_wet(&m->fluid, m->gravity, t, r, b, &w);
  }
  tsgi_bar_mass_add_fluid(&M, m->mA[i] * w.phi, w.sc, w.s2);
  return M;
}
