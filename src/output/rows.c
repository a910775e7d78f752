/* The values of one output row: every recorded quantity of the selected members, from
 * the simulation's state at its current time (public getters; no right-hand side except
 * the constraint solve that constraint forces need). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"
#include "dynamics/bar_mass.h"
#include "fluid/fluid.h"
#include "forces/forces.h"
#include "output/output_impl.h"

/* 0-based indices of a 1-based selection (NULL/0: all @p total members). */
static int select_members(const int *ids, int n, int total, const char *what, int **out, int *count,
                          char *err, size_t en) {
  int k = n > 0 ? n : total;
  *out = malloc(sizeof(int) * (size_t)k + 1);
  if (!*out) return snprintf(err, en, "out of memory"), -1;
  for (int i = 0; i < k; i++) {
    int id = n > 0 ? ids[i] : i + 1;
    if (id < 1 || id > total) {
      snprintf(err, en, "output: %s %d does not exist (the model has %d)", what, id, total);
      return -1;
    }
    (*out)[i] = id - 1;
  }
  *count = k;
  return 0;
}

static int alloc_scratch(tsgo_rows *r) {
  const tsg_model *m = r->m;
  size_t N = (size_t)m->n_nodes, S = (size_t)m->ns, C = (size_t)m->ncoord;
  r->xyz = malloc(sizeof(double) * 3 * N + 1);
  r->vel = malloc(sizeof(double) * 3 * N + 1);
  r->ten = malloc(sizeof(double) * S + 1);
  r->l0 = malloc(sizeof(double) * S + 1);
  r->tc = malloc(sizeof(double) * (size_t)r->np + 1);
  r->n = malloc(sizeof(double) * C + 1);
  r->nd = malloc(sizeof(double) * C + 1);
  r->f = malloc(sizeof(double) * C + 1);
  int ok = r->xyz && r->vel && r->ten && r->l0 && r->tc && r->n && r->nd && r->f;
  for (int i = 0; i < TSGO_NQ && ok; i++) {
    r->val[i] = malloc(sizeof(double) * (size_t)r->count[i] + 1);
    ok = r->val[i] != NULL;
  }
  return ok ? 0 : -1;
}

tsg_status tsgo_rows_init(tsgo_rows *r, const tsg_model *m, const tsg_output_options *o, char *err,
                          size_t en) {
  memset(r, 0, sizeof *r);
  r->m = m;
  r->q = o->quantities ? o->quantities : (unsigned)TSG_Q_DEFAULT;
  r->np = m->np;
  if (select_members(o->nodes, o->n_nodes, m->n_nodes, "node", &r->node, &r->nn, err, en) ||
      select_members(o->strings, o->n_strings, m->ns, "string", &r->str, &r->ns, err, en) ||
      select_members(o->bars, o->n_bars, m->nb, "bar", &r->bar, &r->nb, err, en)) {
    tsgo_rows_free(r);
    return TSG_ERR_INPUT;
  }
  for (int i = 0; i < TSGO_NQ; i++) {
    const tsgo_quantity *q = &tsgo_quantities[i];
    int members = q->member == 'n'   ? r->nn
                  : q->member == 's' ? r->ns
                  : q->member == 'b' ? r->nb
                  : q->member == 'c' ? r->np
                                     : TSGO_NENERGY;
    r->count[i] = (r->q & q->bit) ? members * q->comp : 0;
  }
  if (alloc_scratch(r)) {
    snprintf(err, en, "out of memory");
    tsgo_rows_free(r);
    return TSG_ERR_NOMEM;
  }
  return TSG_OK;
}

void tsgo_rows_free(tsgo_rows *r) {
  free(r->node);
  free(r->str);
  free(r->bar);
  for (int i = 0; i < TSGO_NQ; i++)
    free(r->val[i]);
  free(r->xyz);
  free(r->vel);
  free(r->ten);
  free(r->l0);
  free(r->tc);
  free(r->n);
  free(r->nd);
  free(r->f);
  memset(r, 0, sizeof *r);
}

int tsgo_member_id(const tsgo_rows *r, int qi, int k) {
  switch (tsgo_quantities[qi].member) {
  case 'n':
    return r->node[k] + 1;
  case 's':
    return r->str[k] + 1;
  case 'b':
    return r->bar[k] + 1;
  default:
    return k + 1;
  }
}

/* Bar-end coordinates and velocities from the file nodes (shared ends are equal). */
static void bar_ends(tsgo_rows *r) {
  const tsg_model *m = r->m;
  for (int e = 0; e < m->nn; e++) {
    int f = m->end_file_node[e];
    memcpy(r->n + 3 * e, r->xyz + 3 * f, 3 * sizeof(double));
    memcpy(r->nd + 3 * e, r->vel + 3 * f, 3 * sizeof(double));
  }
}

/* Nodal forces at the bar ends (eq. 42): w, strings, dampers, ground, and Pᵀ tc (the
   constraint forces in r->tc). */
static void end_forces(tsgo_rows *r, tsg_sim *sim) {
  const tsg_model *m = r->m;
  tsg_sim_get_rest_lengths(sim, r->l0);
  tsgi_nodal_forces(m, r->l0, r->n, r->nd, r->f, NULL);
  for (int k = 0; k < m->np; k++) {
    r->f[m->prow[k].plus] += r->tc[k];
    if (m->prow[k].minus >= 0) r->f[m->prow[k].minus] -= r->tc[k];
  }
}

static void bar_fluid(const tsgo_rows *r, tsg_sim *sim, int i, double fR[3], double *q);

/* Axial force of bar i, compression positive: the multiplier of the length constraint.
   Along the bar, a r̈_t + g b̈_t = ê·(f1 + f2 + fR) and g r̈_t + c b̈_t = ½ ê·(f2 − f1) + q + C
   with b̈_t = −‖ḃ‖²/l (bar_mass.h) and q = Σ s ê·F the axial share of fluid forces off
   the centre (a wetted segment, strip theory); for a uniform bar (g = 0, c = mb/12)
   C = −(½ b̂·(f2 − f1) + (mb/12) ‖ḃ‖²/l) − q (eq. 24 without the projector H). */
static double bar_compression(const tsgo_rows *r, tsg_sim *sim, int i) {
  const tsg_model *m = r->m;
  const double *n1 = r->n + 6 * i, *v1 = r->nd + 6 * i, *f1 = r->f + 6 * i;
  double b[3], bd[3], df[3];
  v3_sub(n1 + 3, n1, b);
  v3_sub(v1 + 3, v1, bd);
  v3_sub(f1 + 3, f1, df);
  double l = sqrt(v3_dot(b, b)), fR[3] = {0, 0, 0}, q = 0;
  if (m->fluid.enabled) bar_fluid(r, sim, i, fR, &q);
  if (!m->general_mass)
    return -(0.5 * v3_dot(b, df) / l + m->mb[i] / 12.0 * v3_dot(bd, bd) / l) - q;
  double me[2], Fr[3];
  for (int e = 0; e < 2; e++)
    me[e] = m->end_mass[2 * i + e] +
            tsgi_fluid_sphere_added_mass(m, tsg_sim_time(sim), 2 * i + e, n1 + 3 * e);
  const tsgi_bar_mass M = tsgi_bar_mass_rigid(m->mb[i], me[0], me[1]);
  v3_add(f1, f1 + 3, Fr);
  v3_add(Fr, fR, Fr);
  const double bdd = -v3_dot(bd, bd) / l, rdd = (v3_dot(b, Fr) / l - M.ax.g * bdd) / M.ax.a;
  return M.ax.g * rdd + M.ax.c * bdd - 0.5 * v3_dot(b, df) / l - q;
}

/* Fluid force fR on the centre of bar i (eq. 33): drag, friction, the ω×vt term and
   buoyancy; the added-mass reaction −mA H r̈ is part of the mass matrix, not of fR. */
static void bar_fluid(const tsgo_rows *r, tsg_sim *sim, int i, double fR[3], double *q) {
  const tsg_model *m = r->m;
  const double *n1 = r->n + 6 * i, *v1 = r->nd + 6 * i;
  double b[3], bd[3], c[3], cd[3], om[3], tau[3];
  v3_sub(n1 + 3, n1, b);
  v3_sub(v1 + 3, v1, bd);
  for (int k = 0; k < 3; k++) {
    c[k] = 0.5 * (n1[k] + n1[k + 3]);
    cd[k] = 0.5 * (v1[k] + v1[k + 3]);
  }
  double inv_l2 = 1.0 / v3_dot(b, b);
  v3_cross(b, bd, om);
  v3_scale(om, inv_l2, om);
  tsgi_fluid_bar_in in = {b, bd, c, cd, om, inv_l2, m->L[i], m->dia[i], m->mA[i], NULL, q};
  tsgi_fluid_bar(&m->fluid, m->gravity, tsg_sim_time(sim), &in, fR, tau);
}

/* Normal force of the ground on file node f (N, >= 0 when clamped). */
static double contact_force(const tsgo_rows *r, int f) {
  const tsg_ground_def *g = &r->m->ground;
  double depth = g->height - r->xyz[3 * f + 2];
  if (!g->enabled || !(depth > 0)) return 0.0;
  double fz = g->stiffness * depth - g->damping * r->vel[3 * f + 2];
  return g->clamp && fz < 0 ? 0.0 : fz;
}

static void fill_energy(double *v, const tsg_energy *e) {
  const double t[TSGO_NENERGY] = {e->kinetic,     e->strings,      e->gravity,      e->ground,
                                  e->loads,       e->total,        e->work_damping, e->work_fluid,
                                  e->work_ground, e->work_friction};
  memcpy(v, t, sizeof t);
}

static tsg_status fill_forces(tsgo_rows *r, tsg_sim *sim) {
  unsigned q = r->q;
  if (q & (TSG_Q_CONSTRAINT_FORCES | TSG_Q_BAR_FORCES) && r->np) {
    int np = 0; /* one constrained solve for both */
    tsg_status st = tsg_sim_get_constraint_forces(sim, r->tc, &np);
    if (st) return st;
    if (q & TSG_Q_CONSTRAINT_FORCES) memcpy(r->val[4], r->tc, sizeof(double) * (size_t)r->np);
  }
  if (q & TSG_Q_BAR_FORCES) {
    end_forces(r, sim);
    for (int k = 0; k < r->nb; k++)
      r->val[3][k] = bar_compression(r, sim, r->bar[k]);
  }
  if (q & TSG_Q_FLUID_FORCES)
    for (int k = 0; k < r->nb; k++) {
      double *fR = r->val[5] + 3 * k;
      if (r->m->fluid.enabled)
        bar_fluid(r, sim, r->bar[k], fR, NULL);
      else
        fR[0] = fR[1] = fR[2] = 0;
    }
  return TSG_OK;
}

tsg_status tsgo_rows_fill(tsgo_rows *r, tsg_sim *sim) {
  r->t = tsg_sim_time(sim);
  tsg_status st = tsg_sim_get_state(sim, r->xyz, r->vel);
  if (st) return st;
  bar_ends(r);
  for (int k = 0; k < r->nn; k++) {
    int f = r->node[k];
    if (r->q & TSG_Q_POSITIONS) memcpy(r->val[0] + 3 * k, r->xyz + 3 * f, 3 * sizeof(double));
    if (r->q & TSG_Q_VELOCITIES) memcpy(r->val[1] + 3 * k, r->vel + 3 * f, 3 * sizeof(double));
    if (r->q & TSG_Q_CONTACTS) r->val[7][k] = contact_force(r, f);
  }
  if (r->q & TSG_Q_TENSIONS && r->m->ns) {
    if ((st = tsg_sim_get_tensions(sim, r->ten))) return st;
    for (int k = 0; k < r->ns; k++)
      r->val[2][k] = r->ten[r->str[k]];
  }
  if (r->q & TSG_Q_ENERGY) {
    tsg_energy e;
    if ((st = tsg_sim_get_energy(sim, &e))) return st;
    fill_energy(r->val[6], &e);
  }
  return fill_forces(r, sim);
}
