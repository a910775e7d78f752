/* Enums out of range, and finite values too extreme to simulate (issue #11).
 *
 * In a model with constraints, the constrained solve divides by the bar-end masses: a
 * bar's axial mass is its own mass mb, its transverse mass mb + mA with the added mass
 * mA. When the largest of these exceeds the smallest by more than TSGI_MASS_RATIO_LIMIT
 * the solvers see a numerically singular system; without this check that was reported
 * as "constraints redundant with the bar lengths", the wrong reason. A bar thicker than
 * long is not refused for that (strip theory is only inaccurate there); when it is the
 * cause of such a ratio (diameter 1e150), the message says so.
 */
#include "model/validate_extremes.h"

#include <math.h>

tsg_status tsgi_model_check_enums(tsg_model *m) {
  for (int i = 0; i < m->n_strings; i++) {
    unsigned k = (unsigned)m->strings[i].rest_kind;
    if (k > (unsigned)TSG_PRESTRAIN)
      return tsgi_model_fail(m, TSG_ITEM_STRING, i, "rest_kind",
                             "string %d: rest_kind must be TSG_REST_LENGTH, TSG_FORCE_DENSITY "
                             "or TSG_PRESTRAIN (0, 1 or 2), got %d",
                             i + 1, (int)m->strings[i].rest_kind);
  }
  if (m->fluid.enabled && (unsigned)m->fluid.flow > (unsigned)TSG_FLOW_WAVE)
    return tsgi_model_fail(m, TSG_ITEM_FLUID, 0, "flow",
                           "fluid: flow must be uniform, shear or wave (0, 1 or 2), got %d",
                           (int)m->fluid.flow);
  return TSG_OK;
}

static const char *const SINGULAR = "make the constrained equations of motion numerically "
                                    "singular";

/* A bar's added mass too large for its own (axial) mass: the message gives both and
 * what the added mass comes from (a density of 1e300, a mass of 1e-300, a diameter of
 * 1e150 alike); a bar thicker than long is named as such. */
static tsg_status fail_added(tsg_model *m, int i) {
  const double ratio = m->mA[i] / m->mb[i];
  if (m->dia[i] > m->L[i])
    return tsgi_model_fail(m, TSG_ITEM_BAR, i, "diameter",
                           "bar %d: diameter %g m is larger than the bar's length (%g m) by a "
                           "factor of %.3g; in the fluid (density %g kg/m^3) that gives it an "
                           "added mass of %g kg, %.3g times its mass of %g kg; mass ratios "
                           "beyond %g %s",
                           i + 1, m->dia[i], m->L[i], m->dia[i] / m->L[i], m->fluid.density,
                           m->mA[i], ratio, m->mb[i], TSGI_MASS_RATIO_LIMIT, SINGULAR);
  return tsgi_model_fail(m, TSG_ITEM_BAR, i, "mass",
                         "bar %d: its added mass in the fluid, %g kg (fluid density %g kg/m^3, "
                         "diameter %g m), is %.3g times its mass of %g kg; mass ratios beyond "
                         "%g %s",
                         i + 1, m->mA[i], m->fluid.density, m->dia[i], ratio, m->mb[i],
                         TSGI_MASS_RATIO_LIMIT, SINGULAR);
}

static const char *with_added(const tsg_model *m, int i) {
  return m->mA[i] > 0 ? " with its added mass" : "";
}

/* Bars lo (smallest axial mass) and hi (largest transverse mass): the one further from
 * the geometric mean of all bar masses is named. */
static tsg_status fail_ratio(tsg_model *m, int lo, int hi, double ratio) {
  double lg = 0;
  for (int i = 0; i < m->nb; i++)
    lg += log(m->mb[i]) / m->nb;
  const double thi = m->mb[hi] + m->mA[hi];
  if (fabs(log(m->mb[lo]) - lg) >= fabs(log(thi) - lg))
    return tsgi_model_fail(m, TSG_ITEM_BAR, lo, "mass",
                           "bar %d: mass %g kg is %.3g times smaller than the %g kg%s of bar "
                           "%d; mass ratios beyond %g %s",
                           lo + 1, m->mb[lo], ratio, thi, with_added(m, hi), hi + 1,
                           TSGI_MASS_RATIO_LIMIT, SINGULAR);
  return tsgi_model_fail(m, TSG_ITEM_BAR, hi, "mass",
                         "bar %d: mass %g kg%s is %.3g times the %g kg of bar %d; mass ratios "
                         "beyond %g %s",
                         hi + 1, thi, with_added(m, hi), ratio, m->mb[lo], lo + 1,
                         TSGI_MASS_RATIO_LIMIT, SINGULAR);
}

tsg_status tsgi_model_check_extremes(tsg_model *m) {
  for (int i = 0; i < m->nb; i++) /* an infinite added mass makes every solve NaN */
    if (!isfinite(m->mA[i])) return fail_added(m, i);
  if (m->np == 0) return TSG_OK; /* no constrained solve: each bar in closed form */
  for (int i = 0; i < m->nb; i++)
    if ((m->mb[i] + m->mA[i]) / m->mb[i] > TSGI_MASS_RATIO_LIMIT) return fail_added(m, i);
  int lo = 0, hi = 0;
  for (int i = 1; i < m->nb; i++) {
    if (m->mb[i] < m->mb[lo]) lo = i;
    if (m->mb[i] + m->mA[i] > m->mb[hi] + m->mA[hi]) hi = i;
  }
  double ratio = (m->mb[hi] + m->mA[hi]) / m->mb[lo];
  return ratio <= TSGI_MASS_RATIO_LIMIT ? TSG_OK : fail_ratio(m, lo, hi, ratio);
}
