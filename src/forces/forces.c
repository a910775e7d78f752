/* Strings, constant forces, ground and joint friction (paper eq. 42-50, §6.3). */
#include "forces/forces.h"

#include <math.h>
#include <string.h>

#include "core/v2.h"
#include "core/vec3.h"

/* Force density of a taut string, γ = k (1 − l0/l) (eq. 44), 0 when slack. */
static double string_gamma(const tsg_model *m, const double *l0, int s, double l) {
  return l > l0[s] ? m->s_k[s] * (1.0 - l0[s] / l) : 0.0;
}

double tsgi_string_tension(const tsg_model *m, const double *l0, int s, const double *n,
                           const double *nd) {
  if (!l0) l0 = m->s_l0;
  int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
  double sv[3], sd[3];
  v3_sub(n + 3 * b, n + 3 * a, sv);
  v3_sub(nd + 3 * b, nd + 3 * a, sd);
  double l = v3_norm(sv);
  if (!(l > l0[s])) return 0.0;
  double t = string_gamma(m, l0, s, l) * l + m->s_mu[s] * v3_dot(sd, sv) / l; /* eq. 46-48 */
  return t > 0 ? t : 0.0;
}

/* Regularised Coulomb friction of the ground (issue #10 §3): the tangential force µ N
 * against the sliding velocity vt, scaled by ‖vt‖/v_s below the slip velocity v_s (a
 * viscous law there, so a node held by less than µ N creeps at most at v_s F/(µ N)).
 * Writes ft[0..1], returns its power (<= 0). */
static double ground_friction(const tsg_ground_def *gr, double fn, const double *v, double *ft) {
  double vt = sqrt(v[0] * v[0] + v[1] * v[1]);
  double c = gr->friction * fn / (vt > gr->slip_velocity ? vt : gr->slip_velocity);
  ft[0] = -c * v[0];
  ft[1] = -c * v[1];
  return -c * vt * vt;
}

/* String s's force on its nodes: −(γ + ζ) s on b, the opposite on a (eq. 45), with
 * ζ = µ (ṡ·s)/l² (eq. 46-48); returns its damping power −ζ ṡ·s. Nothing when slack. */
static inline double string_force(const tsg_model *m, const double *l0, int s, const double *n,
                                  const double *nd, double *f) {
  int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
  double sv[3], sd[3];
  v3_sub(n + 3 * b, n + 3 * a, sv);
  double l2 = v3_dot(sv, sv), l = sqrt(l2);
  if (!(l > l0[s])) return 0.0; /* slack: no force, no damping */
  v3_sub(nd + 3 * b, nd + 3 * a, sd);
  double g = string_gamma(m, l0, s, l);
  double zeta = m->s_mu[s] * v3_dot(sd, sv) / l2;
  v3_axpy(-(g + zeta), sv, f + 3 * b);
  v3_axpy(g + zeta, sv, f + 3 * a);
  return zeta * v3_dot(sd, sv);
}

#if TSG_HAVE_V2
/* Strings s and s + 1 as string_force, lane by lane; the forces are added lane 0 first
 * (they may share nodes), and *p_damp takes lane 0's power first. */
static inline void string_pair(const tsg_model *m, const double *l0, int s, const double *n,
                               const double *nd, double *f, double *p_damp) {
  const int *nodes = m->s_node + 2 * s;
  tsg_v2 sv[3], sd[3];
  for (int k = 0; k < 3; k++) {
    sv[k] = v2_pair(n + 3 * nodes[1], n + 3 * nodes[3], k) -
            v2_pair(n + 3 * nodes[0], n + 3 * nodes[2], k);
    sd[k] = v2_pair(nd + 3 * nodes[1], nd + 3 * nodes[3], k) -
            v2_pair(nd + 3 * nodes[0], nd + 3 * nodes[2], k);
  }
  const tsg_v2 l2 = v2_dot(sv, sv), l = v2_sqrt(l2), r0 = v2_load(l0 + s);
  const tsg_v2 g = v2_load(m->s_k + s) * (1.0 - r0 / l);
  const tsg_v2 dsv = v2_dot(sd, sv), zeta = v2_load(m->s_mu + s) * dsv / l2, gz = g + zeta;
  for (int j = 0; j < 2; j++) {
    if (!(l[j] > r0[j])) continue;
    const int a = nodes[2 * j], b = nodes[2 * j + 1];
    for (int k = 0; k < 3; k++)
      f[3 * b + k] += -gz[j] * sv[k][j];
    for (int k = 0; k < 3; k++)
      f[3 * a + k] += gz[j] * sv[k][j];
    *p_damp -= zeta[j] * dsv[j];
  }
}
#endif

/* Every string's forces added to f, their damping power to *p_damp. */
static void string_forces(const tsg_model *m, const double *l0, const double *n, const double *nd,
                          double *f, double *p_damp) {
  int s = 0;
#if TSG_HAVE_V2
  for (; s + 1 < m->ns; s += 2)
    string_pair(m, l0, s, n, nd, f, p_damp);
#endif
  for (; s < m->ns; s++)
    *p_damp -= string_force(m, l0, s, n, nd, f);
}

void tsgi_nodal_forces(const tsg_model *m, const double *l0, const double *n, const double *nd,
                       double *f, tsgi_power *pw) {
  if (!l0) l0 = m->s_l0;
  memcpy(f, m->w, sizeof(double) * (size_t)m->ncoord);
  double p_damp = 0, p_ground = 0;
  string_forces(m, l0, n, nd, f, &p_damp);
  if (m->ground.enabled) {
    const tsg_ground_def *gr = &m->ground;
    for (int fn = 0; fn < m->n_nodes; fn++) {
      int s0 = m->fnode_start[fn], s1 = m->fnode_start[fn + 1];
      int e = m->fnode_ends[s0];
      double depth = n[3 * e + 2] - gr->height;
      if (depth >= 0) continue;
      double zd = nd[3 * e + 2];
      double spring = -gr->stiffness * depth;
      double fz = spring - gr->damping * zd;
      if (gr->clamp && fz < 0) fz = 0; /* the ground pushes, never pulls */
      p_ground += (fz - spring) * zd;
      double ft[3] = {0, 0, fz};
      if (gr->friction > 0 && fz > 0) p_ground += ground_friction(gr, fz, nd + 3 * e, ft);
      for (int p = s0; p < s1; p++)
        for (int k = 0; k < 3; k++)
          f[3 * m->fnode_ends[p] + k] += ft[k] / (double)(s1 - s0);
    }
  }
  if (pw) {
    pw->damping += p_damp;
    pw->ground += p_ground;
  }
}

void tsgi_friction_torques(const tsg_model *m, const double *omega, double *tau, tsgi_power *pw) {
  double p = 0;
  for (int k = 0; k < m->nfric; k++) {
    const tsg_friction *fr = &m->fric[k];
    double rel[3];
    const double *wa = omega + 3 * fr->bar_a;
    if (fr->bar_b >= 0)
      v3_sub(wa, omega + 3 * fr->bar_b, rel);
    else
      memcpy(rel, wa, sizeof rel);
    v3_axpy(-fr->eta, rel, tau + 3 * fr->bar_a);
    if (fr->bar_b >= 0) v3_axpy(fr->eta, rel, tau + 3 * fr->bar_b);
    p -= fr->eta * v3_dot(rel, rel);
  }
  if (pw) pw->friction += p;
}

void tsgi_potential_energy(const tsg_model *m, const double *l0, const double *n, double *strings,
                           double *gravity, double *ground, double *loads) {
  double es = 0, eg = 0, egr = 0, el = 0;
  for (int s = 0; s < m->ns; s++) {
    int a = m->s_node[2 * s], b = m->s_node[2 * s + 1];
    double sv[3];
    v3_sub(n + 3 * b, n + 3 * a, sv);
    double l = v3_norm(sv), ext = l - (l0 ? l0[s] : m->s_l0[s]);
    if (ext > 0) es += 0.5 * m->s_k[s] * ext * ext;
  }
  for (int i = 0; i < m->nb; i++) {
    double r[3];
    v3_add(n + 6 * i, n + 6 * i + 3, r);
    eg -= 0.5 * m->mb[i] * v3_dot(m->gravity, r);
  }
  for (int e = 0; e < m->nn; e++)
    if (m->end_mass[e] != 0) eg -= m->end_mass[e] * v3_dot(m->gravity, n + 3 * e);
  for (int l = 0; l < m->n_loads; l++) {
    int fn = m->load_node[l] - 1;
    el -= v3_dot(m->load_force + 3 * l, n + 3 * m->fnode_ends[m->fnode_start[fn]]);
  }
  if (m->ground.enabled)
    for (int fn = 0; fn < m->n_nodes; fn++) {
      double depth = n[3 * m->fnode_ends[m->fnode_start[fn]] + 2] - m->ground.height;
      if (depth < 0) egr += 0.5 * m->ground.stiffness * depth * depth;
    }
  *strings = es;
  *gravity = eg;
  *ground = egr;
  *loads = el;
}

double tsgi_ground_clearance(const tsg_model *m, const double *n) {
  if (!m->ground.enabled) return INFINITY;
  double z = INFINITY;
  for (int e = 0; e < m->nn; e++)
    z = fmin(z, n[3 * e + 2] - m->ground.height);
  return z;
}
