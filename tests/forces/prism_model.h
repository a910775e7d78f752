/* The paper's 3-bar prism (MODEL.md §5 of the project, docs/physics.md) built with the
 * public builder API alone, for the physics tests: radii 0.25 m, height 0.5 m, twist 150°,
 * bars 0.5 kg of diameter 0.04 m, strings k = 2000 N/m at the self-stress with bar force
 * density 15 N/m (5√3 N/m top and bottom, 15 N/m vertical). Returned not finalised. */
#ifndef TSG_TEST_PRISM_MODEL_H
#define TSG_TEST_PRISM_MODEL_H
#include <math.h>

#include "tsgflow.h"

static inline tsg_model *test_prism(double z0, double string_damping) {
  const double pi = 3.14159265358979323846, twist = 150.0 * pi / 180.0;
  tsg_model *m = NULL;
  if (tsg_model_create(&m)) return NULL;
  for (int top = 0; top < 2; top++)
    for (int i = 0; i < 3; i++) {
      double a = 2 * pi * i / 3 + (top ? twist : 0);
      double x[3] = {0.25 * cos(a), 0.25 * sin(a), z0 + 0.5 * top};
      tsg_model_add_node(m, x, NULL);
    }
  for (int i = 0; i < 3; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = i + 1, b.nodes[1] = i + 4, b.mass = 0.5, b.diameter = 0.04;
    tsg_model_add_bar(m, &b);
  }
  static const int sn[9][2] = {{1, 2}, {2, 3}, {3, 1}, {4, 5}, {5, 6},
                               {6, 4}, {1, 6}, {2, 4}, {3, 5}};
  for (int k = 0; k < 9; k++) {
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = sn[k][0], s.nodes[1] = sn[k][1];
    s.stiffness = 2000, s.damping = string_damping;
    s.rest_kind = TSG_FORCE_DENSITY;
    s.rest_value = k < 6 ? 5.0 * sqrt(3.0) : 15.0;
    tsg_model_add_string(m, &s);
  }
  return m;
}

#endif
