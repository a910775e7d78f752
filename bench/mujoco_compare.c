/* tsgflow and MuJoCo side by side on the same tensegrity models, in one run.
 *
 *   mujoco_compare [--quick]
 *
 * The MuJoCo model is generated from the finalised tsgflow model as an MJCF string,
 * written to a temporary file and loaded with mj_loadXML:
 *  - each bar is a body with a capsule geom (diameter d, from end to end) and an explicit
 *    inertia: m L²/12 about the transverse axes as the paper's bar, and m d²/6 about its
 *    own axis, which MuJoCo needs positive (the paper's bar has no such degree of freedom)
 *    and which makes MuJoCo's fluid "inertia box" exactly L × d × d;
 *  - joints, two ways ("tree", the default, or "connect"):
 *      tree:    a bar whose base is a fixed node hangs from the world by a ball joint there;
 *               a bar whose base is another bar's top end is that bar's child with a ball
 *               joint (a class-2 tower is a set of chains); any other bar has a free joint;
 *               constraints are then exact (reduced coordinates);
 *      connect: every bar has a free joint; pins and fixed nodes are equality constraints
 *               "connect" (to the other bar or to the world), which MuJoCo solves softly;
 *  - strings are spatial tendons between sites at the nodes with the same stiffness,
 *    damping and rest length (springlength) — but a MuJoCo tendon is a two-sided spring:
 *    it pushes when shorter than its rest length, where a string goes slack;
 *  - the fluid is MuJoCo's own model (inertia box) with the same density and viscosity;
 *  - contacts are off, integrator RK4 with a fixed step.
 *
 * Reported: (1) the paper's Ex. 1 (prism, nodes 1-3 fixed) in vacuum and in water, 5 s:
 * each tool's wall time at 1e-6 m on nodes 4-6 against its own tight reference, and the
 * difference between the two tools; (2) class-2 towers under gravity in water as they
 * grow: wall time of both for the same simulated time, per-step costs, and the distance
 * between their top nodes at the end. */
#include <mujoco/mujoco.h>

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_common.h"
#include "core/vec3.h"

/* ---- a growable string ------------------------------------------------------------ */

typedef struct {
  char *s;
  size_t n, cap;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...) {
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) return;
    if (b->s && b->n + (size_t)k < b->cap) {
      b->n += (size_t)k;
      return;
    }
    size_t cap = b->cap ? 2 * b->cap : 65536;
    while (cap < b->n + (size_t)k + 1)
      cap *= 2;
    char *p = realloc(b->s, cap);
    if (!p) {
      fprintf(stderr, "mujoco_compare: out of memory\n");
      exit(1);
    }
    b->s = p;
    b->cap = cap;
  }
}

/* ---- MJCF from a tsgflow model -------------------------------------------------------- */

typedef struct {
  const tsg_model *m;
  int tree;      /* 1: ball-joint trees, 0: free joints + connect */
  int *parent;   /* bar → parent bar, −1 world (fixed base), −2 free */
  int *fixed;    /* file node → nonzero if fixed (all axes) */
  int *site_bar; /* file node → bar carrying its site (−1: world) */
  int *site_end; /* file node → 0 base, 1 top */
  sbuf x;
} mjcf;

static const double *end_xyz(const tsg_model *m, int bar, int end) {
  return m->n0 + 6 * bar + 3 * end;
}

static void emit_bar(mjcf *g, int i, const double *origin) {
  const tsg_model *m = g->m;
  const double *p = end_xyz(m, i, 0), *q = end_xyz(m, i, 1);
  double b[3], u[3];
  v3_sub(q, p, b);
  double L = v3_norm(b), mb = m->mb[i], d = m->dia[i];
  v3_scale(b, 1.0 / L, u);
  double It = mb * L * L / 12.0, Ia = mb * d * d / 6.0, I[3][3];
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      I[r][c] = It * ((r == c) - u[r] * u[c]) + Ia * u[r] * u[c];
  sbuf *x = &g->x;
  sb_printf(x, "<body name=\"b%d\" pos=\"%.17g %.17g %.17g\">\n", i, p[0] - origin[0],
            p[1] - origin[1], p[2] - origin[2]);
  if (g->parent[i] == -2)
    sb_printf(x, "<freejoint/>\n");
  else
    sb_printf(x, "<joint type=\"ball\" pos=\"0 0 0\"/>\n");
  sb_printf(x,
            "<inertial pos=\"%.17g %.17g %.17g\" mass=\"%.17g\" fullinertia=\"%.17g %.17g %.17g "
            "%.17g %.17g %.17g\"/>\n",
            0.5 * b[0], 0.5 * b[1], 0.5 * b[2], mb, I[0][0], I[1][1], I[2][2], I[0][1], I[0][2],
            I[1][2]);
  sb_printf(x,
            "<geom type=\"capsule\" size=\"%.17g\" fromto=\"0 0 0 %.17g %.17g %.17g\" "
            "contype=\"0\" conaffinity=\"0\"/>\n",
            0.5 * d, b[0], b[1], b[2]);
  for (int f = 0; f < m->n_nodes; f++)
    if (g->site_bar[f] == i) {
      const double *s = g->site_end[f] ? b : (const double[3]){0, 0, 0};
      sb_printf(x, "<site name=\"n%d\" pos=\"%.17g %.17g %.17g\"/>\n", f + 1, s[0], s[1], s[2]);
    }
  if (g->tree)
    for (int j = 0; j < m->nb; j++)
      if (g->parent[j] == i) emit_bar(g, j, p);
  sb_printf(x, "</body>\n");
}

/* MJCF of @p m (finalised). @p h: timestep; @p water: fluid on. NULL if a constraint kind
 * cannot be mapped. */
static char *make_mjcf(const tsg_model *m, int tree, double h, int water) {
  mjcf g;
  memset(&g, 0, sizeof g);
  g.m = m;
  g.tree = tree;
  g.parent = malloc(sizeof(int) * (size_t)m->nb);
  g.fixed = calloc((size_t)m->n_nodes, sizeof(int));
  g.site_bar = malloc(sizeof(int) * (size_t)m->n_nodes);
  g.site_end = malloc(sizeof(int) * (size_t)m->n_nodes);
  for (int c = 0; c < m->n_cons; c++) {
    const tsg_constraint_def *k = &m->cons[c];
    if (k->kind != TSG_FIX || (k->axes != 0 && k->axes != TSG_AXES_ALL) || k->friction > 0) {
      fprintf(stderr, "mujoco_compare: only fixed nodes (all axes) and shared nodes map\n");
      return NULL;
    }
    g.fixed[k->nodes[0] - 1] = 1;
  }
  /* parents: the base's fixing, else the bar whose top end is this bar's base */
  for (int i = 0; i < m->nb; i++) {
    int f = m->end_file_node[2 * i];
    g.parent[i] = -2;
    if (!tree) continue;
    if (g.fixed[f])
      g.parent[i] = -1;
    else
      for (int p = m->fnode_start[f]; p < m->fnode_start[f + 1]; p++) {
        int e = m->fnode_ends[p];
        if (e % 2 == 1 && e / 2 != i) {
          g.parent[i] = e / 2;
          break;
        }
      }
  }
  /* a site per node: on the top end of a bar ending there, else on a base */
  for (int f = 0; f < m->n_nodes; f++) {
    g.site_bar[f] = -1;
    g.site_end[f] = 0;
    if (tree && g.fixed[f]) continue; /* a world site */
    for (int p = m->fnode_start[f]; p < m->fnode_start[f + 1]; p++) {
      int e = m->fnode_ends[p];
      if (g.site_bar[f] < 0 || e % 2 == 1) {
        g.site_bar[f] = e / 2;
        g.site_end[f] = e % 2;
      }
      if (e % 2 == 1) break;
    }
  }
  sbuf *x = &g.x;
  sb_printf(x, "<mujoco model=\"tsgflow\">\n<compiler angle=\"radian\"/>\n");
  sb_printf(x, "<option timestep=\"%.17g\" integrator=\"RK4\" gravity=\"%.17g %.17g %.17g\"", h,
            m->gravity[0], m->gravity[1], m->gravity[2]);
  if (water)
    sb_printf(x, " density=\"%.17g\" viscosity=\"%.17g\" wind=\"%.17g %.17g %.17g\"",
              m->fluid.density, m->fluid.viscosity, m->fluid.velocity[0], m->fluid.velocity[1],
              m->fluid.velocity[2]);
  sb_printf(x, ">\n<flag contact=\"disable\"/>\n</option>\n");
  sb_printf(x, "<size njmax=\"%d\" nconmax=\"10\"/>\n", 6 * m->nb + 100);
  sb_printf(x, "<worldbody>\n");
  for (int f = 0; f < m->n_nodes; f++)
    if (g.site_bar[f] < 0)
      sb_printf(x, "<site name=\"n%d\" pos=\"%.17g %.17g %.17g\"/>\n", f + 1, m->node_xyz[3 * f],
                m->node_xyz[3 * f + 1], m->node_xyz[3 * f + 2]);
  const double zero[3] = {0, 0, 0};
  for (int i = 0; i < m->nb; i++)
    if (!tree || g.parent[i] < 0) emit_bar(&g, i, zero);
  sb_printf(x, "</worldbody>\n<tendon>\n");
  for (int s = 0; s < m->ns; s++) {
    int a = m->end_file_node[m->s_node[2 * s]], b = m->end_file_node[m->s_node[2 * s + 1]];
    sb_printf(x,
              "<spatial stiffness=\"%.17g\" damping=\"%.17g\" springlength=\"%.17g\">"
              "<site site=\"n%d\"/><site site=\"n%d\"/></spatial>\n",
              m->s_k[s], m->s_mu[s], m->s_l0[s], a + 1, b + 1);
  }
  sb_printf(x, "</tendon>\n");
  /* the constraints not made exact by the tree: pins between bar ends, fixed nodes */
  sbuf eq = {0};
  for (int f = 0; f < m->n_nodes; f++) {
    const double *xyz = m->node_xyz + 3 * f;
    int first = -1, first_end = 0;
    for (int p = m->fnode_start[f]; p < m->fnode_start[f + 1]; p++) {
      int e = m->fnode_ends[p], bar = e / 2;
      const double *o = end_xyz(m, bar, 0);
      int exact = tree && ((e % 2 == 0 && g.parent[bar] != -2) ||
                           (e % 2 == 1 && g.site_bar[f] == bar && !g.fixed[f]));
      if (g.fixed[f] && !exact)
        sb_printf(&eq, "<connect body1=\"b%d\" anchor=\"%.17g %.17g %.17g\"/>\n", bar,
                  xyz[0] - o[0], xyz[1] - o[1], xyz[2] - o[2]);
      if (g.fixed[f]) continue;
      if (first < 0) {
        first = bar;
        first_end = e % 2;
        continue;
      }
      /* a ball joint already joins a child's base to its parent's top end */
      if (tree &&
          ((e % 2 == 0 && g.parent[bar] == first) || (first_end == 0 && g.parent[first] == bar)))
        continue;
      sb_printf(&eq, "<connect body1=\"b%d\" body2=\"b%d\" anchor=\"%.17g %.17g %.17g\"/>\n", bar,
                first, xyz[0] - o[0], xyz[1] - o[1], xyz[2] - o[2]);
    }
  }
  if (eq.n) sb_printf(x, "<equality>\n%s</equality>\n", eq.s);
  sb_printf(x, "</mujoco>\n");
  free(eq.s);
  free(g.parent);
  free(g.fixed);
  free(g.site_bar);
  free(g.site_end);
  return x->s;
}

static mjModel *load_mjcf(const char *xml) {
  char path[] = "/tmp/tsgflow-mjcf-XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) return NULL;
  FILE *f = fdopen(fd, "w");
  fputs(xml, f);
  fclose(f);
  char err[1000] = "";
  mjModel *mm = mj_loadXML(path, NULL, err, sizeof err);
  remove(path);
  if (!mm) fprintf(stderr, "mujoco_compare: mj_loadXML: %s\n", err);
  return mm;
}

/* MuJoCo: step to each output time and record the sites of nodes lo..hi. Returns the
 * wall time (s) of the stepping; *nstep receives the number of steps. */
static double mj_trajectory(const mjModel *mm, const double *t, int nt, int lo, int hi, double *out,
                            long *nstep) {
  mjData *d = mj_makeData(mm);
  int *sid = malloc(sizeof(int) * (size_t)(hi - lo + 1));
  for (int k = lo; k <= hi; k++) {
    char name[32];
    snprintf(name, sizeof name, "n%d", k);
    sid[k - lo] = mj_name2id(mm, mjOBJ_SITE, name);
  }
  long steps = 0;
  const double h = mm->opt.timestep;
  double w0 = bench_now();
  for (int k = 0; k < nt; k++) {
    while (d->time < t[k] - 0.5 * h) {
      mj_step(mm, d);
      steps++;
    }
    mj_kinematics(mm, d);
    for (int j = 0; j <= hi - lo; j++)
      memcpy(out + 3 * ((size_t)k * (size_t)(hi - lo + 1) + (size_t)j), d->site_xpos + 3 * sid[j],
             3 * sizeof(double));
  }
  double w = bench_now() - w0;
  for (int i = 0; i < mm->nq; i++)
    if (!isfinite(d->qpos[i])) w = -1; /* diverged */
  *nstep = steps;
  free(sid);
  mj_deleteData(d);
  return w;
}

/* ---- (1) Ex. 1 ------------------------------------------------------------------------ */

static tsg_model *ex1_model(int water) {
  tsg_prism_def p = tsg_default_prism();
  p.common.water = water;
  p.fix_bottom = 1;
  p.gamma_bottom = p.gamma_top = p.gamma_vertical = 5.0 * sqrt(3.0); /* "to induce motion" */
  tsg_model *m = NULL;
  char err[256];
  if (tsg_generate_prism(&p, &m, err, sizeof err) || tsg_model_finalize(m)) {
    fprintf(stderr, "mujoco_compare: %s\n", err);
    return NULL;
  }
  return m;
}

#define NT 500

static void ex1(int water, int repeats, double target) {
  tsg_model *m = ex1_model(water);
  if (!m) return;
  double t[NT];
  for (int k = 0; k < NT; k++)
    t[k] = 0.01 * (k + 1);
  const long npts = 3L * NT;
  double *ref = malloc(sizeof(double) * 3 * npts), *run = malloc(sizeof(double) * 3 * npts);
  double *mref = malloc(sizeof(double) * 3 * npts), *mrun = malloc(sizeof(double) * 3 * npts);
  double *w = malloc(sizeof(double) * (size_t)repeats);
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  o.t_end = 5;
  o.max_steps = 100000000L;
  o.method = TSG_METHOD_DP45;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  long steps;
  bench_trajectory(m, &o, t, NT, 4, 6, ref, &steps);
  /* tsgflow: loosest dp45 rtol reaching the target */
  o.method = TSG_METHOD_DP45;
  double rt = -1, terr = NAN;
  long tsteps = 0;
  for (int k = 6; k <= 24 && rt < 0; k++) {
    o.rtol = pow(10.0, -0.5 * k);
    o.atol = o.rtol * 1e-2;
    if (bench_trajectory(m, &o, t, NT, 4, 6, run, &tsteps) < 0) continue;
    terr = bench_max_dist(ref, run, npts);
    if (terr <= target) rt = o.rtol;
  }
  o.rtol = rt;
  o.atol = rt * 1e-2;
  for (int r = 0; r < repeats; r++)
    w[r] = bench_trajectory(m, &o, t, NT, 4, 6, run, NULL);
  double twall = bench_median(w, repeats);
  /* MuJoCo: its own reference at h = 1e-5 s, then the largest h = 0.01/n reaching it */
  char *xml = make_mjcf(m, 1, 1e-5, water);
  mjModel *mm = xml ? load_mjcf(xml) : NULL;
  free(xml);
  if (!mm) return;
  long msteps = 0;
  double wref = mj_trajectory(mm, t, NT, 4, 6, mref, &msteps);
  double diff_ref = bench_max_dist(ref, mref, npts);
  mj_deleteModel(mm);
  printf("Ex. 1 %s: tsgflow reference (Dormand-Prince 5(4), rtol 1e-12) against MuJoCo's (RK4, h = "
         "1e-5 "
         "s, %.2f s wall): nodes 4-6 differ by up to %.3g m.\n",
         water ? "in water" : "in vacuum", wref, diff_ref);
  printf("MuJoCo timestep scan (RK4, against its own h = 1e-5 s run):\n\n```\n");
  double hbest = -1, merr = NAN, mwall = NAN;
  long mbest_steps = 0;
  const int ns[] = {5, 6, 7, 8, 10, 12, 14, 16, 20, 25, 32, 40, 50, 64, 80, 100, 128, 160};
  for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
    double h = 0.01 / ns[k];
    xml = make_mjcf(m, 1, h, water);
    mm = load_mjcf(xml);
    free(xml);
    if (!mm) break;
    double wk = mj_trajectory(mm, t, NT, 4, 6, mrun, &msteps);
    double e = wk < 0 ? INFINITY : bench_max_dist(mref, mrun, npts);
    printf("h = %-9.3g max error %-9.3g m  %7ld steps  %.4f s wall\n", h, e, msteps, wk);
    if (e <= target && hbest < 0) {
      hbest = h;
      merr = e;
      mbest_steps = msteps;
      for (int r = 0; r < repeats; r++)
        w[r] = mj_trajectory(mm, t, NT, 4, 6, mrun, &msteps);
      mwall = bench_median(w, repeats);
    }
    mj_deleteModel(mm);
    if (hbest > 0) break;
  }
  printf("```\n\n");
  printf(
      "| Ex. 1 %s, 5 s at %.0e m | setting | max error (m) | steps | wall, median of %d (ms) |\n",
      water ? "in water" : "in vacuum", target, repeats);
  printf("|---|---|---:|---:|---:|\n");
  printf("| tsgflow (dp45) | rtol %.3g, atol %.3g | %.3g | %ld | %.2f |\n", rt, rt * 1e-2, terr,
         tsteps, 1e3 * twall);
  if (hbest > 0)
    printf("| MuJoCo %s (RK4) | h = %.3g s | %.3g | %ld | %.2f |\n", mj_versionString(), hbest,
           merr, mbest_steps, 1e3 * mwall);
  else
    printf("| MuJoCo %s (RK4) | no h down to 6.25e-5 s reaches it | | | |\n", mj_versionString());
  printf("\n");
  free(ref);
  free(run);
  free(mref);
  free(mrun);
  free(w);
  tsg_model_destroy(&m);
}

/* ---- (2) towers ------------------------------------------------------------------------ */

static void towers(int quick) {
  const int sizes[] = {3, 30, 99, 300, 999};
  const double Ts[] = {1.0, 1.0, 0.3, 0.1, 0.02};
  const int nsz = quick ? 3 : 5;
  printf("Class-2 towers (3 bars a stage, bottom fixed) under gravity 9.81 m/s² in water; "
         "tsgflow dp45 at rtol 1e-6, atol 1e-8; MuJoCo RK4 at h = 1 ms, tree (ball joints) and "
         "free joints + connect (the tree needs one XML level per stage: MuJoCo's parser stops at "
         "a depth of about 100 stages); top node at the end of the simulated time T:\n\n");
  printf("| bars | T (s) | tsgflow wall (s) | tsgflow steps | tsgflow per step (µs) | MuJoCo tree "
         "wall (s) | per step (µs) | MuJoCo connect wall (s) | per step (µs) | top node "
         "tsgflow − tree (m) | tree − connect (m) | tsgflow − connect (m) |\n");
  printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < nsz; k++) {
    int bars = sizes[k];
    tsg_tower_def p = tsg_default_tower();
    p.common.water = 1;
    p.common.gravity = 9.81;
    p.klass = 2;
    p.fix_bottom = 1;
    p.stages = bars / 3;
    tsg_model *m = NULL;
    char err[256];
    if (tsg_generate_tower(&p, &m, err, sizeof err) || tsg_model_finalize(m)) {
      fprintf(stderr, "mujoco_compare: %s\n", err);
      return;
    }
    double T = Ts[k];
    int top = m->n_nodes - 2; /* a node of the top layer */
    double t[1] = {T}, xt[3] = {NAN, NAN, NAN}, xm[3] = {NAN, NAN, NAN}, xc[3] = {NAN, NAN, NAN};
    tsg_sim_options o;
    tsg_model_sim_options(m, &o);
    o.t_end = T;
    o.rtol = 1e-6;
    o.atol = 1e-8;
    o.max_steps = 100000000L;
    long ts = 0, ms = 0, cs = 0;
    double tw = bench_trajectory(m, &o, t, 1, top, top, xt, &ts);
    double mw = NAN, cw = NAN;
    for (int tree = 1; tree >= 0; tree--) {
      if (tree && p.stages > 90) continue; /* past the XML parser's nesting limit */
      char *xml = make_mjcf(m, tree, 1e-3, 1);
      mjModel *mm = xml ? load_mjcf(xml) : NULL;
      free(xml);
      if (!mm) continue;
      if (tree)
        mw = mj_trajectory(mm, t, 1, top, top, xm, &ms);
      else
        cw = mj_trajectory(mm, t, 1, top, top, xc, &cs);
      mj_deleteModel(mm);
    }
    char tree_w[32] = "—", tree_s[32] = "—", dtree[32] = "—", dtc[32] = "—";
    if (isfinite(mw)) {
      snprintf(tree_w, sizeof tree_w, "%.4f", mw);
      snprintf(tree_s, sizeof tree_s, "%.1f", 1e6 * mw / (double)ms);
      snprintf(dtree, sizeof dtree, "%.3g", bench_max_dist(xt, xm, 1));
      snprintf(dtc, sizeof dtc, "%.3g", bench_max_dist(xm, xc, 1));
    }
    printf("| %d | %g | %.4f | %ld | %.1f | %s | %s | %.4f | %.1f | %s | %s | %.3g |\n", m->nb, T,
           tw, ts, 1e6 * tw / (double)ts, tree_w, tree_s, cw, 1e6 * cw / (double)cs, dtree, dtc,
           bench_max_dist(xt, xc, 1));
    fflush(stdout);
    tsg_model_destroy(&m);
  }
  printf("\n");
}

/* The mapping checked where both tools model the same physics: a class-2 tower in vacuum
 * under gravity, tight settings in both (tsgflow rtol 1e-10, MuJoCo RK4 h = 1e-4 s). */
static void tower_vacuum_check(int bars, double T) {
  tsg_tower_def p = tsg_default_tower();
  p.common.gravity = 9.81;
  p.klass = 2;
  p.fix_bottom = 1;
  p.stages = bars / 3;
  tsg_model *m = NULL;
  char err[256];
  if (tsg_generate_tower(&p, &m, err, sizeof err) || tsg_model_finalize(m)) return;
  enum { NC = 100 };
  double t[NC];
  for (int k = 0; k < NC; k++)
    t[k] = T * (k + 1) / NC;
  const int lo = m->n_nodes - 2, hi = m->n_nodes;
  double *xt = calloc(3 * 3 * NC, sizeof(double)), *xm = calloc(3 * 3 * NC, sizeof(double));
  tsg_sim_options o;
  tsg_model_sim_options(m, &o);
  o.t_end = T;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.max_steps = 100000000L;
  long ts = 0, ms = 0;
  bench_trajectory(m, &o, t, NC, lo, hi, xt, &ts);
  /* strings that go slack: there a MuJoCo tendon pushes */
  int slack = 0;
  double first_slack = -1;
  {
    tsg_sim *sim = NULL;
    double *ten = malloc(sizeof(double) * (size_t)m->ns);
    if (!tsg_sim_create(m, &o, &sim, err, sizeof err))
      for (int k = 0; k < NC && !tsg_sim_advance(sim, t[k]); k++) {
        tsg_sim_get_tensions(sim, ten);
        int z = 0;
        for (int q = 0; q < m->ns; q++)
          z += ten[q] == 0;
        if (z && first_slack < 0) first_slack = t[k];
        if (z > slack) slack = z;
      }
    tsg_sim_destroy(&sim);
    free(ten);
  }
  char *xml = make_mjcf(m, 1, 1e-4, 0);
  mjModel *mm = xml ? load_mjcf(xml) : NULL;
  free(xml);
  if (mm) {
    mj_trajectory(mm, t, NC, lo, hi, xm, &ms);
    printf("Check of the mapping, in vacuum: a %d-bar class-2 tower under gravity, %g s, tsgflow "
           "(rtol 1e-10) and MuJoCo tree (RK4, h = 1e-4 s): top nodes differ by up to %.3g m "
           "(their motion: %.3g m); ",
           m->nb, T, bench_max_dist(xt, xm, 3L * NC),
           bench_max_dist(xt + 3 * 3 * (NC - 1), m->node_xyz + 3 * (lo - 1), 1));
    if (slack)
      printf("in tsgflow up to %d strings go slack, the first at t = %.2f s, where MuJoCo's "
             "two-sided tendons push.\n\n",
             slack, first_slack);
    else
      printf("no string goes slack.\n\n");
    mj_deleteModel(mm);
  }
  free(xt);
  free(xm);
  tsg_model_destroy(&m);
}

/* --write-ex1-mjcf FILE H: Ex. 1 in water as MJCF with timestep H, for mujoco_run. */
static int write_ex1_mjcf(const char *path, double h) {
  tsg_model *m = ex1_model(1);
  char *xml = m ? make_mjcf(m, 1, h, 1) : NULL;
  FILE *f = xml ? fopen(path, "w") : NULL;
  int ok = f && fputs(xml, f) >= 0;
  if (f && fclose(f)) ok = 0;
  free(xml);
  tsg_model_destroy(&m);
  return ok ? 0 : 1;
}

int main(int argc, char **argv) {
  if (argc == 4 && !strcmp(argv[1], "--write-ex1-mjcf"))
    return write_ex1_mjcf(argv[2], atof(argv[3]));
  int quick = argc > 1 && !strcmp(argv[1], "--quick");
  printf("MuJoCo %s; tsgflow %s. One process, one core.\n\n", mj_versionString(), tsg_version());
  ex1(0, quick ? 1 : 5, 1e-6);
  ex1(1, quick ? 1 : 5, 1e-6);
  tower_vacuum_check(6, 1.0);
  tower_vacuum_check(30, 1.0);
  towers(quick);
  return 0;
}
