/* Events: the switches where the right-hand side is not smooth, located by the
 * integrators' root finding (ARKODE ERKStepRootInit, CVODE CVodeRootInit) so that the
 * integrator restarts exactly there and no step straddles a kink.
 *
 * Root functions, in this order (docs/numerics.md §4.4):
 *   strings, one each:              l − l0            slack ↔ taut
 *   with a ground, per model node:  z − height        contact ↔ free
 *     with the clamp:               kg d − cg ż       the clamp engages ↔ releases
 *     with ground friction:         ‖vt‖ − v_s        regularised Coulomb: stick ↔ slip
 * (d = height − z the depth; the last two are +1 away from contact, so they only change
 * sign in contact or together with the contact switch). With a controller the string
 * roots use its rest lengths at (t, y) itself, one call per evaluation of the event
 * functions: with those of its last right-hand side (another time) g was not a function
 * of (t, y), and a string slackened by its controller was found slack again and again at
 * the restart point until max_steps (crawl's report, test_events.c).
 *
 * The string roots have a dead band of δ = max(atol, 1e-12 l0) about the switch (atol:
 * the absolute tolerance on the coordinates): a string taut at the integrator's (re)start
 * has the root l − l0 + δ, a slack one l − l0 − δ. A string that sits at its rest length
 * (a link of zero force density at rest) otherwise crosses l = l0 by round-off and
 * integration noise at every step, each crossing a root and a restart: a 99-bar grid
 * stalled at t = 0.06 s in such a storm. The kink is then restarted at most δ past it,
 * within the tolerance the run asked for.
 *
 * Event storms. Each located event costs a step (the one that crossed it is cut at the
 * root) and a search over every root function, and in a large net of strings that slacken
 * and tighten the events grow with the strings: a 3,000-bar grid took 8,823 steps in 1 s,
 * nearly each ended at a switch, where dp45 takes 540 without them, so the cost grew as
 * the square of the size. So when
 * the events located exceed one per TSGI_STORM_RATIO steps that ended on no root, plus
 * tsgi_event_grace, the string roots rest (g = 1, no search) and steps cross string kinks
 * under the error control alone, until the plain steps catch up; the ground's roots are
 * always located. The rule reads only the counters a checkpoint keeps, so a resumed run
 * decides the same. */
#include <math.h>
#include <nvector/nvector_serial.h>

#include "core/vec3.h"
#include "integration/integrate_impl.h"

int tsgi_event_count(const tsg_model *m) {
  int per_node = 0;
  if (m->ground.enabled) per_node = 1 + (m->ground.clamp != 0) + (m->ground.friction > 0);
  return m->ns + per_node * m->n_nodes;
}

static void node_roots(const tsg_model *m, const double *n, const double *nd, double *g) {
  const tsg_ground_def *gr = &m->ground;
  const int nn = m->n_nodes;
  double *contact = g, *clamp = g + nn, *slip = g + nn + (gr->clamp ? nn : 0);
  for (int f = 0; f < nn; f++) {
    int e = m->fnode_ends[m->fnode_start[f]];
    double z = n[3 * e + 2] - gr->height, zd = nd[3 * e + 2];
    contact[f] = z;
    double fz = -gr->stiffness * z - gr->damping * zd;
    if (gr->clamp) clamp[f] = z < 0 ? fz : 1.0;
    if (gr->friction > 0) {
      const double *v = nd + 3 * e;
      int sliding_in_contact = z < 0 && (!gr->clamp || fz > 0);
      slip[f] = sliding_in_contact ? sqrt(v[0] * v[0] + v[1] * v[1]) - gr->slip_velocity : 1.0;
    }
  }
}

int tsgi_event_roots(double t, N_Vector yv, double *g, void *data) {
  tsg_sim *s = data;
  const tsg_model *m = s->m;
  const double *y = N_VGetArrayPointer(yv);
  tsgi_expand(m, y, s->n, 0);
  if (m->ground.enabled || s->ctrl) tsgi_expand(m, y + m->nr, s->nd, 1); /* strings: no ż */
  const double *l0 = s->l0;
  if (s->ctrl && m->ns > 0) {
    s->root_ctrl_calls++;
    if (tsgi_sim_controller(s, t, s->n, s->nd, s->l0_root)) return -1;
    l0 = s->l0_root;
  }
  for (int k = 0; k < m->ns; k++) {
    if (s->ev_strings_off) { /* resting in a storm */
      g[k] = 1.0;
      continue;
    }
    double sv[3];
    v3_sub(s->n + 3 * m->s_node[2 * k + 1], s->n + 3 * m->s_node[2 * k], sv);
    const double ext = v3_norm(sv) - l0[k];
    if (!s->ev_armed) { /* the side at the (re)start, times the dead band δ */
      const double band = fmax(s->o.atol, 1e-12 * fabs(l0[k]));
      s->ev_side[k] = ext > 0 ? band : -band;
    }
    g[k] = ext + s->ev_side[k];
  }
  s->ev_armed = !s->ev_strings_off;
  if (m->ground.enabled) node_roots(m, s->n, s->nd, g + m->ns);
  return 0;
}

/* After a root: record the first ground contact (a contact root crossed downwards) and
 * count the events. @p info holds the integrator's GetRootInfo (+1/−1/0 per root). */
void tsgi_event_record(tsg_sim *s, double t, const int *info) {
  const tsg_model *m = s->m;
  s->events++;
  if (!m->ground.enabled || s->first_contact >= 0) return;
  for (int f = 0; f < m->n_nodes; f++)
    if (info[m->ns + f] < 0) {
      s->first_contact = t;
      return;
    }
}

long tsgi_event_grace = 20;

int tsgi_event_storm(const tsg_sim *s, long steps) {
  const double plain = (double)(steps - s->events); /* steps that ended on no root */
  return s->m->ns > 0 && (double)s->events > plain / TSGI_STORM_RATIO + (double)tsgi_event_grace;
}
