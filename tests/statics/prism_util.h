/* A p-bar twisted prism built through the public builder API, for the statics tests (the
 * same layout as the generator: bottom nodes 1..p at angles 2π(i−1)/p on z = 0, top nodes
 * p+1..2p twisted by `twist`, strings bottom ring, top ring, vertical (bottom i to top
 * i − 1), bars bottom i to top i; bars 0.5 kg, 0.04 m; strings k 2000 N/m, µ 0.1 N·s/m,
 * given as the force densities of the equilibrium prism with bar force density λ). */
#ifndef TSG_STATICS_PRISM_UTIL_H
#define TSG_STATICS_PRISM_UTIL_H

#include <math.h>

#include "tsgflow.h"

/* gamma_v < 0: the equilibrium value λ */
static tsg_model *test_prism_gv(int p, double twist_deg, double lambda, int fix_bottom,
                                double gamma_v) {
  const double pi = 3.14159265358979323846, r = 0.25, h = 0.5;
  tsg_model *m = NULL;
  if (tsg_model_create(&m)) return NULL;
  for (int k = 0; k < 2 * p; k++) {
    double a = 2.0 * pi * (k % p) / p + (k >= p ? twist_deg * pi / 180.0 : 0.0);
    double x[3] = {r * cos(a), r * sin(a), k >= p ? h : 0.0};
    tsg_model_add_node(m, x, NULL);
  }
  double g_ring = lambda / (2.0 * sin(pi / p)), g_v = gamma_v < 0 ? lambda : gamma_v;
  for (int ring = 0; ring < 2; ring++)
    for (int i = 0; i < p; i++) {
      tsg_string_def s = tsg_default_string();
      s.nodes[0] = ring * p + i + 1;
      s.nodes[1] = ring * p + (i + 1) % p + 1;
      s.stiffness = 2000;
      s.damping = 0.1;
      s.rest_kind = TSG_FORCE_DENSITY;
      s.rest_value = g_ring;
      tsg_model_add_string(m, &s);
    }
  for (int i = 0; i < p; i++) {
    tsg_string_def s = tsg_default_string();
    s.nodes[0] = i + 1;
    s.nodes[1] = p + (i + p - 1) % p + 1;
    s.stiffness = 2000;
    s.damping = 0.1;
    s.rest_kind = TSG_FORCE_DENSITY;
    s.rest_value = g_v;
    tsg_model_add_string(m, &s);
  }
  for (int i = 0; i < p; i++) {
    tsg_bar_def b = tsg_default_bar();
    b.nodes[0] = i + 1;
    b.nodes[1] = p + i + 1;
    b.mass = 0.5;
    b.diameter = 0.04;
    tsg_model_add_bar(m, &b);
  }
  for (int i = 0; fix_bottom && i < p; i++) {
    tsg_constraint_def c = tsg_default_constraint();
    c.nodes[0] = i + 1;
    tsg_model_add_constraint(m, &c);
  }
  return m;
}

static tsg_model *test_prism(int p, double twist_deg, double lambda, int fix_bottom) {
  return test_prism_gv(p, twist_deg, lambda, fix_bottom, -1);
}

#endif
