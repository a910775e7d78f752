/* Animation frames (issue #13 §4): one PNG per output row of a run, drawn with PLplot in
 * a fixed projection whose limits frame the whole motion: bars thick, strings coloured by
 * tension (slack strings dashed), the ground, the time on each frame. */
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <string.h>

#include "plot_impl.h"

/* The 2-D coordinates of a point in a view: x, y, z look along that axis; iso along
   (1, 1, 1) with z up. */
static void project(const double *p, char view, double *u, double *v) {
  if (view == 'x')
    *u = p[1], *v = p[2];
  else if (view == 'y')
    *u = p[0], *v = p[2];
  else if (view == 'z')
    *u = p[0], *v = p[1];
  else
    *u = (p[0] - p[1]) * 0.70710678118654752,
    *v = p[2] + 0.40824829046386302 * (p[0] + p[1]) * -0.5;
}

/* Limits that frame every row (and a free surface's still level in the side views), with
 * 5 % margin and at least 1 cm, equal scales. */
static void frame_limits(const tsg_model *m, const tsg_results *r, char view, double lim[4]) {
  lim[0] = lim[2] = INFINITY, lim[1] = lim[3] = -INFINITY;
  for (long k = 0; k < (long)r->rows * r->nodes; k++) {
    double u, v;
    project(r->xyz + 3 * k, view, &u, &v);
    lim[0] = fmin(lim[0], u), lim[1] = fmax(lim[1], u);
    lim[2] = fmin(lim[2], v), lim[3] = fmax(lim[3], v);
  }
  tsg_fluid_def fl;
  tsg_model_get_fluid(m, &fl);
  if (fl.enabled && fl.has_surface && (view == 'x' || view == 'y')) {
    const double a = fl.flow == TSG_FLOW_WAVE ? 0.5 * fl.wave_height : 0.0;
    lim[2] = fmin(lim[2], fl.surface - a), lim[3] = fmax(lim[3], fl.surface + a);
  }
  double cu = 0.5 * (lim[0] + lim[1]), cv = 0.5 * (lim[2] + lim[3]);
  double h = fmax(0.5 * fmax(lim[1] - lim[0], lim[3] - lim[2]) * 1.05, 0.01);
  lim[0] = cu - h, lim[1] = cu + h, lim[2] = cv - h, lim[3] = cv + h;
}

/* Index of 1-based node id in the recorded nodes, or -1. */
static int node_index(const tsg_results *r, int id) {
  if (id >= 1 && id <= r->nodes && r->node_ids[id - 1] == id) return id - 1;
  for (int i = 0; i < r->nodes; i++)
    if (r->node_ids[i] == id) return i;
  return -1;
}

static void draw_member(const tsg_results *r, int k, const int *nodes, char view) {
  int a = node_index(r, nodes[0]), b = node_index(r, nodes[1]);
  if (a < 0 || b < 0) return;
  const double *x = r->xyz + 3 * (size_t)k * (size_t)r->nodes;
  PLFLT u[2], v[2];
  double uu, vv;
  project(x + 3 * a, view, &uu, &vv), u[0] = uu, v[0] = vv;
  project(x + 3 * b, view, &uu, &vv), u[1] = uu, v[1] = vv;
  plline(2, u, v);
}

/* A free surface in the side views: z = Z + η(x, t) sampled across the frame, in blue. */
static void draw_surface(const tsg_model *m, double t, char view, const double lim[4]) {
  double p[3] = {0, 0, 0};
  if (view != 'x' && view != 'y') return;
  if (!isfinite(tsg_model_surface_z(m, p, t))) return;
  enum { NS = 97 };
  PLFLT u[NS], v[NS];
  for (int i = 0; i < NS; i++) {
    u[i] = lim[0] + (lim[1] - lim[0]) * i / (NS - 1);
    p[view == 'y' ? 0 : 1] = u[i];
    v[i] = tsg_model_surface_z(m, p, t);
  }
  plcol0(9), plwidth(2), plline(NS, u, v);
}

/* Nodes on no bar (particles) as filled dots. */
static void draw_particles(const tsg_model *m, const tsg_results *r, int k, char view) {
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  if (!info.particles) return;
  const double *x = r->xyz + 3 * (size_t)k * (size_t)r->nodes;
  for (int i = 0; i < r->nodes; i++) {
    int on_bar = 0;
    for (int b = 0; b < info.bars && !on_bar; b++) {
      tsg_bar_def bd;
      tsg_model_get_bar(m, b, &bd);
      on_bar = bd.nodes[0] == r->node_ids[i] || bd.nodes[1] == r->node_ids[i];
    }
    if (on_bar) continue;
    double uu, vv;
    project(x + 3 * i, view, &uu, &vv);
    PLFLT u = uu, v = vv;
    plcol0(15), plssym(0.0, 2.0), plpoin(1, &u, &v, 17), plssym(0.0, 1.0);
  }
}

static void draw_frame(const tsg_model *m, const tsg_results *r, int k, char view,
                       const double lim[4], double tmax) {
  tsg_model_info info;
  tsg_model_get_info(m, &info);
  pladv(0);
  plvpas(0.08, 0.92, 0.1, 0.9, 1.0);
  plwind(lim[0], lim[1], lim[2], lim[3]);
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  tsg_ground_def g;
  tsg_model_get_ground(m, &g);
  if (g.enabled && view != 'z') { /* the ground as a line at its height */
    PLFLT u[2] = {lim[0], lim[1]}, v[2] = {g.height, g.height};
    plcol0(3), plwidth(2), plline(2, u, v);
  }
  draw_surface(m, r->t[k], view, lim);
  for (int s = 0; s < info.strings; s++) {
    tsg_string_def sd;
    tsg_model_get_string(m, s, &sd);
    double t =
        r->tension && s < r->strings ? r->tension[(size_t)k * (size_t)r->strings + (size_t)s] : 1.0;
    pllsty(t == 0.0 ? 2 : 1);
    plwidth(1);
    plcol1(tmax > 0 ? fmin(t / tmax, 1.0) : 0.5);
    draw_member(r, k, sd.nodes, view);
  }
  pllsty(1);
  plwidth(4);
  plcol0(1);
  for (int b = 0; b < info.bars; b++) {
    tsg_bar_def bd;
    tsg_model_get_bar(m, b, &bd);
    draw_member(r, k, bd.nodes, view);
  }
  draw_particles(m, r, k, view);
  char label[64];
  tsg_snprintf(label, sizeof label, "t = %.3f s", r->t[k]);
  plcol0(15);
  plmtex("t", 1.5, 0.0, 0.0, label);
}

tsg_status tsg_plot_animation_frames(const tsg_model *m, const tsg_results *r, const char *pattern,
                                     char view, int width, int height, char *err, size_t n) {
  if (!m || !r || !pattern || r->rows < 1) return tsgp_errf(err, n, TSG_ERR_ARG, "no rows");
  double lim[4], tmax = 0;
  frame_limits(m, r, view, lim);
  for (long i = 0; r->tension && i < (long)r->rows * r->strings; i++)
    tmax = fmax(tmax, r->tension[i]);
  char geo[64];
  snprintf(geo, sizeof geo, "%dx%d", width, height);
  for (int k = 0; k < r->rows; k++) {
    char path[4096];
    snprintf(path, sizeof path, pattern, k);
    plsdev("pngcairo");
    plsfnam(path);
    plsetopt("geometry", geo);
    plscolbg(255, 255, 255);
    plscol0(15, 0, 0, 0);
    plinit();
    draw_frame(m, r, k, view, lim, tmax);
    plend1();
  }
  plend();
  return TSG_OK;
}
