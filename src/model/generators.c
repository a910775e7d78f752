/* Generators of standard tensegrity models: prism, tower, icosahedron, T-bar, D-bar,
 * grid. docs/generators.md states every construction and its self-stress; in short:
 *
 * - prism: at the twist α = π/2 + π/p, the node balance of a p-bar prism with bar force
 *   density λ gives γ_vertical = λ, γ_bottom = λ r_t / (2 r_b sin(π/p)),
 *   γ_top = λ r_b / (2 r_t sin(π/p)) (p = 3, r_b = r_t: 5√3 and 15 for λ = 15).
 * - tower class 2: the stages' self-stresses superpose (a shared ring carries
 *   γ_top + γ_bottom); class 1: stage s+1 sits on stage s rotated by π/p, and the two
 *   p-gon rings at the joint become one 2p-gon whose force density gives the same
 *   radial pull, γ' = γ sin²(π/p) / sin²(π/2p).
 * - icosahedron: bars in three orthogonal parallel pairs spaced L/2 apart; every string
 *   at γ balances bars at 1.5 γ.
 * - T-bar / D-bar: a unit replacing a bar reproduces that bar's end forces exactly, so
 *   the self-stress of the coarser level survives every refinement.
 * - grid: self-equilibrated prisms joined by links at force density 0 by default.
 *
 * All generators are linear in the number of members: the model builder's arrays grow
 * geometrically and nothing searches over pairs of members.
 */
#include "model/generators.h"
#include "core/errbuf.h"
#include "core/vec3.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* ---- defaults ---------------------------------------------------------------------- */

tsg_generator_common tsg_default_generator_common(void) {
  tsg_generator_common c;
  memset(&c, 0, sizeof c);
  c.bar_mass = 0.5;
  c.bar_diameter = 0.04;
  c.stiffness = 2000.0;
  c.damping = 0.1;
  c.sim = tsg_default_sim_options();
  return c;
}

tsg_prism_def tsg_default_prism(void) {
  tsg_prism_def p;
  memset(&p, 0, sizeof p);
  p.size = sizeof p;
  p.common = tsg_default_generator_common();
  p.bars = 3;
  p.radius_bottom = 0.25;
  p.radius_top = 0.25;
  p.height = 0.5;
  p.twist_deg = NAN;
  p.lambda = 15.0;
  p.gamma_bottom = p.gamma_top = p.gamma_vertical = NAN;
  return p;
}

tsg_tower_def tsg_default_tower(void) {
  tsg_tower_def p;
  memset(&p, 0, sizeof p);
  p.size = sizeof p;
  p.common = tsg_default_generator_common();
  p.stages = 3;
  p.bars = 3;
  p.klass = 1;
  p.radius = 0.25;
  p.height = 0.5;
  p.lambda = 15.0;
  return p;
}

tsg_icosahedron_def tsg_default_icosahedron(void) {
  tsg_icosahedron_def p;
  memset(&p, 0, sizeof p);
  p.size = sizeof p;
  p.common = tsg_default_generator_common();
  p.bar_length = NAN;
  p.radius = NAN;
  p.gamma = 10.0;
  return p;
}

tsg_selfsim_def tsg_default_selfsim(void) {
  tsg_selfsim_def p;
  memset(&p, 0, sizeof p);
  p.size = sizeof p;
  p.common = tsg_default_generator_common();
  p.q = 2;
  p.length = 1.0;
  p.angle_deg = 15.0;
  p.gamma = 10.0;
  return p;
}

tsg_grid_def tsg_default_grid(void) {
  tsg_grid_def p;
  memset(&p, 0, sizeof p);
  p.size = sizeof p;
  p.common = tsg_default_generator_common();
  p.nx = 3;
  p.ny = 3;
  p.spacing = 1.0;
  p.bars = 3;
  p.radius = 0.25;
  p.height = 0.5;
  p.lambda = 15.0;
  p.gamma_link = 0.0;
  return p;
}

tsg_status tsg_prism_equilibrium(int p, double r_bottom, double r_top, double lambda,
                                 double *gamma_bottom, double *gamma_top, double *gamma_vertical) {
  if (p < 3 || !(r_bottom > 0) || !(r_top > 0)) return TSG_ERR_ARG;
  double s = sin(TSG_PI / p);
  if (gamma_bottom) *gamma_bottom = lambda * r_top / (2.0 * r_bottom * s);
  if (gamma_top) *gamma_top = lambda * r_bottom / (2.0 * r_top * s);
  if (gamma_vertical) *gamma_vertical = lambda;
  return TSG_OK;
}

/* ---- definitions of any size ------------------------------------------------------- */

/* The caller's definition @p def as this library reads it: @p own holds the defaults and
 * receives the first def->size bytes of @p def (a caller built against an older header
 * passes fewer fields; the rest keep their defaults). A size that was never set (not from
 * tsg_default_*()) or that is larger than this library knows is refused. */
static tsg_status take_def(const void *def, void *own, size_t own_size, const char *type, char *err,
                           size_t err_size) {
  size_t given;
  memcpy(&given, def, sizeof given); /* every definition starts with its size */
  const size_t smallest = sizeof(size_t) + sizeof(tsg_generator_common);
  if (given < smallest || given > own_size)
    return tsgi_errf(err, err_size, TSG_ERR_ARG,
                     "%s: size %zu is not a size this library knows (%zu); start from its "
                     "tsg_default_*() function",
                     type, given, own_size);
  memcpy(own, def, given);
  memcpy(own, &own_size, sizeof own_size);
  return TSG_OK;
}

/* ---- a small builder that remembers the first failure ------------------------------ */

typedef struct {
  tsg_model *m;
  const tsg_generator_common *c;
  tsg_status st;
  char *err;
  size_t err_size;
  int paper;         /* a model of the paper's study: added_mass_model paper (H4, issue #10) */
  double file_bytes; /* lower bound of the model file's size so far (file_bound()) */
  long items[3];     /* nodes, bars, strings added */
} builder;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static tsg_status
fail(builder *b, tsg_status st, const char *fmt, ...) {
  if (b->st) return b->st;
  b->st = st;
  if (b->err && b->err_size) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->err, b->err_size, fmt, ap);
    va_end(ap);
  }
  return st;
}

static void check_api(builder *b, tsg_status st) {
  if (st && !b->st)
    fail(b, st, "%s%s%s", tsg_status_string(st), tsg_model_error(b->m)[0] ? ": " : "",
         tsg_model_error(b->m));
}

static int positive(double x) {
  return isfinite(x) && x > 0;
}

/* Check the options every kind shares; start the model. */
static void begin(builder *b, const tsg_generator_common *c, char *err, size_t err_size) {
  memset(b, 0, sizeof *b);
  b->c = c;
  b->err = err;
  b->err_size = err_size;
  if (err && err_size) err[0] = 0;
  if (!positive(c->bar_mass))
    fail(b, TSG_ERR_ARG, "bar mass must be > 0 kg, got %g", c->bar_mass);
  else if (!positive(c->bar_diameter))
    fail(b, TSG_ERR_ARG, "bar diameter must be > 0 m, got %g", c->bar_diameter);
  else if (!positive(c->stiffness))
    fail(b, TSG_ERR_ARG, "string stiffness must be > 0 N/m, got %g", c->stiffness);
  else if (!(isfinite(c->damping) && c->damping >= 0))
    fail(b, TSG_ERR_ARG, "string damping must be >= 0 N*s/m, got %g", c->damping);
  else if (!isfinite(c->lift))
    fail(b, TSG_ERR_ARG, "lift must be a finite z in m");
  else if (!(isfinite(c->gravity)))
    fail(b, TSG_ERR_ARG, "gravity must be finite");
  else if (!(isfinite(c->flow_velocity[0]) && isfinite(c->flow_velocity[1]) &&
             isfinite(c->flow_velocity[2])))
    fail(b, TSG_ERR_ARG, "flow velocity must be finite");
  else if (!c->water &&
           (c->flow_velocity[0] != 0 || c->flow_velocity[1] != 0 || c->flow_velocity[2] != 0))
    fail(b, TSG_ERR_ARG, "a flow velocity needs water");
  else if (!c->water && c->buoyancy)
    fail(b, TSG_ERR_ARG, "buoyancy needs water");
  else if (!positive(c->sim.t_end))
    fail(b, TSG_ERR_ARG, "t_end must be > 0 s, got %g", c->sim.t_end);
  else if (!positive(c->sim.output_dt))
    fail(b, TSG_ERR_ARG, "output_dt must be > 0 s, got %g", c->sim.output_dt);
  else if (!(positive(c->sim.rtol) && c->sim.rtol < 1))
    fail(b, TSG_ERR_ARG, "rtol must be in (0, 1), got %g", c->sim.rtol);
  else if (!positive(c->sim.atol))
    fail(b, TSG_ERR_ARG, "atol must be > 0, got %g", c->sim.atol);
  if (!b->st) check_api(b, tsg_model_create(&b->m));
}

/* A generated model must load back: its file may have at most 64 MiB (the loader's
   limit, LOAD_MAX_BYTES). Each item adds the shortest line tsg_model_save() writes for
   it (a node "  - [0, 0, 0]" 14 bytes, a bar 40, a string 48), so the build stops with
   the reason as soon as the file would surely be too large (issue #11, H9). */
static void file_bound(builder *b, int kind) {
  static const double line[3] = {14, 40, 48};
  if (b->st) return;
  b->items[kind]++;
  b->file_bytes += line[kind];
  if (b->file_bytes <= 64.0 * 1024 * 1024) return;
  fail(b, TSG_ERR_TOO_LARGE,
       "the model's file would be larger than 64 MiB, the most a model file may have (the "
       "loader refuses it): its first %ld nodes, %ld bars and %ld strings already take at "
       "least %.0f MiB; choose fewer members",
       b->items[0], b->items[1], b->items[2], b->file_bytes / (1024.0 * 1024.0));
}

static int node(builder *b, double x, double y, double z) {
  int id = 0;
  if (!b->st) check_api(b, tsg_model_add_node(b->m, (const double[3]){x, y, z}, &id));
  file_bound(b, 0);
  return id;
}

static void bar(builder *b, int n1, int n2) {
  if (b->st) return;
  tsg_bar_def d = tsg_default_bar();
  d.nodes[0] = n1;
  d.nodes[1] = n2;
  d.mass = b->c->bar_mass;
  d.diameter = b->c->bar_diameter;
  check_api(b, tsg_model_add_bar(b->m, &d));
  file_bound(b, 1);
}

/* A string prestressed by force density gamma (N/m): l0 = l (1 − γ/k) must stay > 0. */
static void string_fd(builder *b, int n1, int n2, double gamma) {
  if (b->st) return;
  if (!(isfinite(gamma) && gamma >= 0)) {
    fail(b, TSG_ERR_ARG, "string force densities must be >= 0 N/m, got %g", gamma);
    return;
  }
  if (!(gamma < b->c->stiffness)) {
    fail(b, TSG_ERR_ARG,
         "force density %g N/m is not below the string stiffness %g N/m, so the rest length "
         "l (1 - gamma/k) would be <= 0",
         gamma, b->c->stiffness);
    return;
  }
  tsg_string_def s = tsg_default_string();
  s.nodes[0] = n1;
  s.nodes[1] = n2;
  s.stiffness = b->c->stiffness;
  s.damping = b->c->damping;
  s.rest_kind = TSG_FORCE_DENSITY;
  s.rest_value = gamma;
  check_api(b, tsg_model_add_string(b->m, &s));
  file_bound(b, 2);
}

static void fix(builder *b, int n) {
  if (b->st) return;
  tsg_constraint_def c = tsg_default_constraint();
  c.kind = TSG_FIX;
  c.nodes[0] = n;
  c.axes = TSG_AXES_ALL;
  check_api(b, tsg_model_add_constraint(b->m, &c));
}

/* Environment and simulation block; hand over the (unfinalised) model or clean up. */
static tsg_status finish(builder *b, tsg_model **out) {
  const tsg_generator_common *c = b->c;
  if (!b->st) {
    double g[3] = {0.0, 0.0, c->gravity == 0 ? 0.0 : -c->gravity};
    check_api(b, tsg_model_set_gravity(b->m, g));
  }
  if (!b->st && c->ground) {
    tsg_ground_def gd = tsg_default_ground();
    gd.enabled = 1;
    check_api(b, tsg_model_set_ground(b->m, &gd));
  }
  if (!b->st && c->water) {
    tsg_fluid_def f = tsg_default_fluid();
    f.enabled = 1;
    memcpy(f.velocity, c->flow_velocity, sizeof f.velocity);
    f.buoyancy = c->buoyancy;
    if (b->paper) f.added_mass_model = TSG_ADDED_MASS_PAPER; /* issue #10 §1 (H4) */
    check_api(b, tsg_model_set_fluid(b->m, &f));
  }
  if (!b->st) check_api(b, tsg_model_set_sim_options(b->m, &c->sim));
  if (b->st) {
    tsg_model_destroy(&b->m);
    *out = NULL;
    return b->st;
  }
  *out = b->m;
  return TSG_OK;
}

/* Size guard: counts of members must fit in an int with room to spare. */
#define TSGI_GEN_MAX_MEMBERS 50000000.0

static int too_large(builder *b, double members) {
  if (members <= TSGI_GEN_MAX_MEMBERS) return 0;
  fail(b, TSG_ERR_TOO_LARGE, "the model would have %.3g members (at most %.3g)", members,
       TSGI_GEN_MAX_MEMBERS);
  return 1;
}

/* ---- prism ------------------------------------------------------------------------- */

static double deg(double d) {
  return d * TSG_PI / 180.0;
}

/* The equilibrium twist 90° + 180°/p, converted from degrees so that it is the same
   double as an explicit twist of 150° for p = 3. */
static double equilibrium_twist(int p) {
  return deg(90.0 + 180.0 / p);
}

/* r (cos a, sin a), with the rounding noise of cos(π/2) and the like set to zero */
static void polar(double r, double a, double *x, double *y) {
  double c = cos(a), s = sin(a);
  *x = r * (fabs(c) < 1e-15 ? 0.0 : c);
  *y = r * (fabs(s) < 1e-15 ? 0.0 : s);
}

/* One p-bar prism centred on (cx, cy): bottom nodes at angles phase + 2π i/p and z0, top
   nodes twisted by `twist` at z0 + h; strings bottom ring (gb), top ring (gt), vertical
   (gv, bottom i to top i − 1). A ring force density < 0 leaves that ring out. Returns
   the number of the prism's first node. */
typedef struct {
  int p;
  double cx, cy, z0, rb, rt, h, phase, twist;
  double gb, gt, gv;
} prism_geom;

static int add_prism(builder *b, const prism_geom *g) {
  const int p = g->p;
  int first = 0;
  for (int i = 0; i < p; i++) {
    double x, y;
    polar(g->rb, g->phase + 2.0 * TSG_PI * i / p, &x, &y);
    int id = node(b, g->cx + x, g->cy + y, g->z0);
    if (i == 0) first = id;
  }
  for (int i = 0; i < p; i++) {
    double x, y;
    polar(g->rt, g->phase + g->twist + 2.0 * TSG_PI * i / p, &x, &y);
    node(b, g->cx + x, g->cy + y, g->z0 + g->h);
  }
  for (int i = 0; i < p; i++)
    bar(b, first + i, first + p + i);
  if (g->gb >= 0)
    for (int i = 0; i < p; i++)
      string_fd(b, first + i, first + (i + 1) % p, g->gb);
  if (g->gt >= 0)
    for (int i = 0; i < p; i++)
      string_fd(b, first + p + i, first + p + (i + 1) % p, g->gt);
  for (int i = 0; i < p; i++)
    string_fd(b, first + i, first + p + (i + p - 1) % p, g->gv);
  return first;
}

tsg_status tsg_generate_prism(const tsg_prism_def *def, tsg_model **out, char *err,
                              size_t err_size) {
  if (!def || !out) return TSG_ERR_ARG;
  *out = NULL;
  tsg_prism_def own = tsg_default_prism();
  tsg_status st = take_def(def, &own, sizeof own, "tsg_prism_def", err, err_size);
  if (st) return st;
  const tsg_prism_def *pp = &own;
  builder b;
  begin(&b, &pp->common, err, err_size);
  const int p = pp->bars;
  if (!b.st && p < 3) fail(&b, TSG_ERR_ARG, "a prism needs at least 3 bars, got %d", p);
  if (!b.st) too_large(&b, 5.0 * p);
  if (!b.st && !(positive(pp->radius_bottom) && positive(pp->radius_top)))
    fail(&b, TSG_ERR_ARG, "prism radii must be > 0 m");
  if (!b.st && !positive(pp->height)) fail(&b, TSG_ERR_ARG, "prism height must be > 0 m");
  if (!b.st && !isfinite(pp->lambda)) fail(&b, TSG_ERR_ARG, "bar force density must be finite");
  if (!b.st && !(isnan(pp->twist_deg) || isfinite(pp->twist_deg)))
    fail(&b, TSG_ERR_ARG, "twist must be finite");
  if (!b.st) {
    prism_geom g;
    memset(&g, 0, sizeof g);
    g.p = p;
    g.z0 = pp->common.lift;
    g.rb = pp->radius_bottom;
    g.rt = pp->radius_top;
    g.h = pp->height;
    g.twist = isnan(pp->twist_deg) ? equilibrium_twist(p) : deg(pp->twist_deg);
    tsg_prism_equilibrium(p, g.rb, g.rt, pp->lambda, &g.gb, &g.gt, &g.gv);
    if (!isnan(pp->gamma_bottom)) g.gb = pp->gamma_bottom;
    if (!isnan(pp->gamma_top)) g.gt = pp->gamma_top;
    if (!isnan(pp->gamma_vertical)) g.gv = pp->gamma_vertical;
    if (!(g.gb >= 0 && g.gt >= 0 && g.gv >= 0))
      fail(&b, TSG_ERR_ARG, "string force densities must be >= 0 N/m");
    int first = add_prism(&b, &g);
    b.paper = 1; /* the paper's prism keeps the paper's added-mass law */
    if (pp->fix_bottom)
      for (int i = 0; i < p; i++)
        fix(&b, first + i);
  }
  return finish(&b, out);
}

/* ---- tower ------------------------------------------------------------------------- */

tsg_status tsg_generate_tower(const tsg_tower_def *def, tsg_model **out, char *err,
                              size_t err_size) {
  if (!def || !out) return TSG_ERR_ARG;
  *out = NULL;
  tsg_tower_def own = tsg_default_tower();
  tsg_status st = take_def(def, &own, sizeof own, "tsg_tower_def", err, err_size);
  if (st) return st;
  const tsg_tower_def *tp = &own;
  builder b;
  begin(&b, &tp->common, err, err_size);
  const int p = tp->bars, N = tp->stages;
  if (!b.st && p < 3) fail(&b, TSG_ERR_ARG, "a tower stage needs at least 3 bars, got %d", p);
  if (!b.st && N < 1) fail(&b, TSG_ERR_ARG, "a tower needs at least 1 stage, got %d", N);
  if (!b.st && tp->klass != 1 && tp->klass != 2)
    fail(&b, TSG_ERR_ARG, "tower class must be 1 or 2, got %d", tp->klass);
  if (!b.st) too_large(&b, 6.0 * p * (double)N);
  if (!b.st && !positive(tp->radius)) fail(&b, TSG_ERR_ARG, "tower radius must be > 0 m");
  if (!b.st && !positive(tp->height)) fail(&b, TSG_ERR_ARG, "stage height must be > 0 m");
  if (!b.st && !(isfinite(tp->lambda) && tp->lambda >= 0))
    fail(&b, TSG_ERR_ARG, "bar force density must be >= 0 N/m");
  if (b.st) return finish(&b, out);

  const double r = tp->radius, h = tp->height, z0 = tp->common.lift;
  const double alpha = equilibrium_twist(p), phi = 2.0 * TSG_PI / p;
  double gring, gv;
  tsg_prism_equilibrium(p, r, r, tp->lambda, &gring, NULL, &gv);
  if (tp->klass == 2) {
    /* layers 0..N; layer l at angle offset α for odd l: stage s twists by +α (s odd) or
       −α (s even), so consecutive bars zigzag and every interior node joins two bars */
    for (int l = 0; l <= N; l++) {
      double off = (l % 2) ? alpha : 0.0;
      for (int i = 0; i < p; i++) {
        double x, y;
        polar(r, off + phi * i, &x, &y);
        node(&b, x, y, z0 + h * l);
      }
    }
    for (int s = 1; s <= N; s++)
      for (int i = 0; i < p; i++)
        bar(&b, (s - 1) * p + i + 1, s * p + i + 1);
    for (int l = 0; l <= N; l++) {
      double g = (l == 0 || l == N) ? gring : 2.0 * gring; /* superposed stage rings */
      for (int i = 0; i < p; i++)
        string_fd(&b, l * p + i + 1, l * p + (i + 1) % p + 1, g);
    }
    for (int s = 1; s <= N; s++) {
      int shift = (s % 2) ? p - 1 : 1; /* bottom i to top i − 1 (s odd) or i + 1 */
      for (int i = 0; i < p; i++)
        string_fd(&b, (s - 1) * p + i + 1, s * p + (i + shift) % p + 1, gv);
    }
  } else {
    /* class 1: stage s+1 starts in the plane where stage s ends, rotated by π/p against
       stage s's top ring; the two rings there are one 2p-gon (top i, bottom i, top i+1) */
    const double sp = sin(TSG_PI / p), s2p = sin(TSG_PI / (2 * p));
    const double gjoint = gring * sp * sp / (s2p * s2p);
    prism_geom g;
    memset(&g, 0, sizeof g);
    g.p = p;
    g.rb = g.rt = r;
    g.h = h;
    g.twist = alpha;
    g.gv = gv;
    for (int s = 1; s <= N && !b.st; s++) {
      g.z0 = z0 + h * (s - 1);
      g.phase = (s - 1) * (alpha + 0.5 * phi);
      g.gb = s == 1 ? gring : -1.0;
      g.gt = s == N ? gring : -1.0;
      add_prism(&b, &g);
    }
    for (int s = 1; s < N; s++) {
      int top = 2 * p * (s - 1) + p + 1, bot = 2 * p * s + 1;
      for (int i = 0; i < p; i++) {
        string_fd(&b, top + i, bot + i, gjoint);
        string_fd(&b, bot + i, top + (i + 1) % p, gjoint);
      }
    }
  }
  if (tp->fix_bottom)
    for (int i = 0; i < p; i++)
      fix(&b, i + 1);
  return finish(&b, out);
}

/* ---- icosahedron ------------------------------------------------------------------- */

tsg_status tsg_generate_icosahedron(const tsg_icosahedron_def *def, tsg_model **out, char *err,
                                    size_t err_size) {
  if (!def || !out) return TSG_ERR_ARG;
  *out = NULL;
  tsg_icosahedron_def own = tsg_default_icosahedron();
  tsg_status st = take_def(def, &own, sizeof own, "tsg_icosahedron_def", err, err_size);
  if (st) return st;
  const tsg_icosahedron_def *ip = &own;
  builder b;
  begin(&b, &ip->common, err, err_size);
  double L = 1.0;
  if (!b.st && !isnan(ip->bar_length) && !isnan(ip->radius))
    fail(&b, TSG_ERR_ARG, "give the bar length or the radius, not both");
  else if (!isnan(ip->radius))
    L = 4.0 * ip->radius / sqrt(5.0);
  else if (!isnan(ip->bar_length))
    L = ip->bar_length;
  if (!b.st && !positive(L)) fail(&b, TSG_ERR_ARG, "bar length and radius must be > 0 m");
  if (b.st) return finish(&b, out);
  /* three orthogonal pairs of parallel bars, spaced 2s = L/2 apart (the spacing at which
     equal string force densities balance); coordinates (±L/2, 0, ±s) and their cyclic
     permutations, centre at lift + L/2 so that the lowest nodes sit at z = lift */
  const double a = 0.5 * L, s = 0.25 * L, zc = ip->common.lift + a;
  static const int perm[3][3] = {{0, 1, 2}, {2, 0, 1}, {1, 2, 0}};
  double xyz[12][3];
  for (int k = 0; k < 3; k++)                             /* bar direction: x, y, z */
    for (int side = 0; side < 2; side++)                  /* offset −s, +s */
      for (int end = 0; end < 2; end++) {                 /* −L/2, +L/2 */
        double u[3] = {end ? a : -a, 0.0, side ? s : -s}; /* along, 0, offset */
        double *x = xyz[4 * k + 2 * side + end];
        for (int c = 0; c < 3; c++)
          x[c] = u[perm[k][c]];
      }
  for (int i = 0; i < 12; i++)
    node(&b, xyz[i][0], xyz[i][1], xyz[i][2] + zc);
  for (int i = 0; i < 6; i++)
    bar(&b, 2 * i + 1, 2 * i + 2);
  /* strings: the 24 node pairs at the string length √6 L / 4 */
  const double ls = sqrt(6.0) * 0.25 * L;
  int count = 0;
  for (int i = 0; i < 12; i++)
    for (int j = i + 1; j < 12; j++) {
      double d[3];
      v3_sub(xyz[i], xyz[j], d);
      if (fabs(v3_norm(d) - ls) < 1e-9 * L) {
        string_fd(&b, i + 1, j + 1, ip->gamma);
        count++;
      }
    }
  if (!b.st && count != 24) /* only when L's squares under- or overflow (L = 1e-300) */
    fail(&b, TSG_ERR_ARG,
         "icosahedron: bar length %g m is beyond what double precision resolves (found %d "
         "of the 24 strings)",
         L, count);
  return finish(&b, out);
}

/* ---- T-bar and D-bar --------------------------------------------------------------- */

/* Growing arrays of points and of bars for the self-similar refinement. */
typedef struct {
  double *x; /* 3 per point */
  int n, cap;
} pointbuf;

static int push_point(pointbuf *p, const double *x) {
  if (p->n == p->cap) {
    int nc = p->cap ? 2 * p->cap : 64;
    double *q = realloc(p->x, sizeof(double) * 3 * (size_t)nc);
    if (!q) return -1;
    p->x = q;
    p->cap = nc;
  }
  memcpy(p->x + 3 * p->n, x, 3 * sizeof(double));
  return p->n++;
}

/* Refine a bar list q times. Each unit replaces bar (a, b) of length l, axis u, lateral
   e = z × u (in the plane of the structure), w = (l/2) tan θ, m = (a + b)/2,
   c = m + w e, d = m − w e:
     T-bar: bars a-m, m-b, m-c, m-d; strings a-c, c-b, b-d, d-a.
     D-bar: bars a-c, c-b, a-d, d-b; string c-d.
   Strings are added to the model as they appear, bars only at the last level. */
static tsg_status gen_selfsim(const tsg_selfsim_def *def, int dbar, tsg_model **out, char *err,
                              size_t err_size) {
  if (!def || !out) return TSG_ERR_ARG;
  *out = NULL;
  tsg_selfsim_def own = tsg_default_selfsim();
  tsg_status st = take_def(def, &own, sizeof own, "tsg_selfsim_def", err, err_size);
  if (st) return st;
  const tsg_selfsim_def *sp = &own;
  builder b;
  begin(&b, &sp->common, err, err_size);
  const char *kind = dbar ? "D-bar" : "T-bar";
  if (!b.st && (sp->q < 1 || sp->q > 10))
    fail(&b, TSG_ERR_ARG, "%s complexity q must be in 1..10, got %d", kind, sp->q);
  if (!b.st && !positive(sp->length)) fail(&b, TSG_ERR_ARG, "%s length must be > 0 m", kind);
  if (!b.st && !(isfinite(sp->angle_deg) && sp->angle_deg > 0 && sp->angle_deg < 60))
    fail(&b, TSG_ERR_ARG, "%s angle must be in (0, 60) degrees, got %g", kind, sp->angle_deg);
  if (b.st) return finish(&b, out);

  const double t = tan(deg(sp->angle_deg)), z = sp->common.lift;
  size_t nbars = (size_t)1 << (2 * sp->q);
  pointbuf pts = {NULL, 0, 0};
  int *cur = malloc(sizeof(int) * 2 * nbars), *next = malloc(sizeof(int) * 2 * nbars);
  int ncur = 1;
  if (!cur || !next) fail(&b, TSG_ERR_NOMEM, "out of memory");
  if (!b.st && (push_point(&pts, (const double[3]){0.0, 0.0, z}) < 0 ||
                push_point(&pts, (const double[3]){sp->length, 0.0, z}) < 0))
    fail(&b, TSG_ERR_NOMEM, "out of memory");
  if (!b.st) {
    cur[0] = 0;
    cur[1] = 1;
    node(&b, 0.0, 0.0, z);
    node(&b, sp->length, 0.0, z);
    if (dbar) string_fd(&b, 1, 2, sp->gamma); /* stands in for the end load */
  }
  for (int level = 0; level < sp->q && !b.st; level++) {
    int nnext = 0;
    for (int k = 0; k < ncur && !b.st; k++) {
      int ia = cur[2 * k], ib = cur[2 * k + 1];
      const double *A = pts.x + 3 * ia, *B = pts.x + 3 * ib;
      double m[3], c[3], d[3], u[3];
      v3_sub(B, A, u);
      double l = v3_norm(u), w = 0.5 * l * t;
      double e[3] = {-u[1] / l, u[0] / l, 0.0};
      for (int j = 0; j < 3; j++) {
        m[j] = 0.5 * (A[j] + B[j]);
        c[j] = m[j] + w * e[j];
        d[j] = m[j] - w * e[j];
      }
      int im = dbar ? 0 : push_point(&pts, m);
      int ic = push_point(&pts, c), id = push_point(&pts, d);
      if (im < 0 || ic < 0 || id < 0) {
        fail(&b, TSG_ERR_NOMEM, "out of memory");
        break;
      }
      if (!dbar) node(&b, m[0], m[1], m[2]);
      node(&b, c[0], c[1], c[2]);
      node(&b, d[0], d[1], d[2]);
      int *o = next + 2 * nnext;
      if (dbar) {
        int pairs[8] = {ia, ic, ic, ib, ia, id, id, ib};
        memcpy(o, pairs, sizeof pairs);
        string_fd(&b, ic + 1, id + 1, sp->gamma);
      } else {
        int pairs[8] = {ia, im, im, ib, im, ic, im, id};
        memcpy(o, pairs, sizeof pairs);
        string_fd(&b, ia + 1, ic + 1, sp->gamma);
        string_fd(&b, ic + 1, ib + 1, sp->gamma);
        string_fd(&b, ib + 1, id + 1, sp->gamma);
        string_fd(&b, id + 1, ia + 1, sp->gamma);
      }
      nnext += 4;
    }
    int *tmp = cur;
    cur = next;
    next = tmp;
    ncur = nnext;
  }
  for (int k = 0; k < ncur && !b.st; k++)
    bar(&b, cur[2 * k] + 1, cur[2 * k + 1] + 1);
  free(pts.x);
  free(cur);
  free(next);
  return finish(&b, out);
}

tsg_status tsg_generate_tbar(const tsg_selfsim_def *p, tsg_model **out, char *err,
                             size_t err_size) {
  return gen_selfsim(p, 0, out, err, err_size);
}

tsg_status tsg_generate_dbar(const tsg_selfsim_def *p, tsg_model **out, char *err,
                             size_t err_size) {
  return gen_selfsim(p, 1, out, err, err_size);
}

/* ---- grid -------------------------------------------------------------------------- */

/* The closest pair (node i of prism A, node j of prism B = A shifted by `shift`) among p
   nodes xyz of a layer; ties go to the lowest numbers. */
static void closest_pair(const double *xyz, int p, const double *shift, int *bi, int *bj) {
  double best = INFINITY;
  *bi = *bj = 0;
  for (int i = 0; i < p; i++)
    for (int j = 0; j < p; j++) {
      double d[3];
      for (int k = 0; k < 3; k++)
        d[k] = xyz[3 * j + k] + shift[k] - xyz[3 * i + k];
      double dist = v3_norm(d);
      if (dist < best * (1.0 - 1e-12)) {
        best = dist;
        *bi = i;
        *bj = j;
      }
    }
}

tsg_status tsg_generate_grid(const tsg_grid_def *def, tsg_model **out, char *err, size_t err_size) {
  if (!def || !out) return TSG_ERR_ARG;
  *out = NULL;
  tsg_grid_def own = tsg_default_grid();
  tsg_status st = take_def(def, &own, sizeof own, "tsg_grid_def", err, err_size);
  if (st) return st;
  const tsg_grid_def *gp = &own;
  builder b;
  begin(&b, &gp->common, err, err_size);
  const int p = gp->bars, nx = gp->nx, ny = gp->ny;
  if (!b.st && p < 3) fail(&b, TSG_ERR_ARG, "a prism needs at least 3 bars, got %d", p);
  if (!b.st && (nx < 1 || ny < 1))
    fail(&b, TSG_ERR_ARG, "grid sizes must be >= 1, got %d x %d", nx, ny);
  if (!b.st) too_large(&b, 6.0 * p * (double)nx * (double)ny);
  if (!b.st && !positive(gp->radius)) fail(&b, TSG_ERR_ARG, "prism radius must be > 0 m");
  if (!b.st && !positive(gp->height)) fail(&b, TSG_ERR_ARG, "prism height must be > 0 m");
  if (!b.st && !(isfinite(gp->spacing) && gp->spacing > 2.0 * gp->radius))
    fail(&b, TSG_ERR_ARG, "spacing must exceed the prism diameter %g m, got %g", 2.0 * gp->radius,
         gp->spacing);
  if (!b.st && !(isfinite(gp->lambda) && gp->lambda >= 0))
    fail(&b, TSG_ERR_ARG, "bar force density must be >= 0 N/m");
  if (b.st) return finish(&b, out);

  prism_geom g;
  memset(&g, 0, sizeof g);
  g.p = p;
  g.rb = g.rt = gp->radius;
  g.h = gp->height;
  g.z0 = gp->common.lift;
  g.twist = equilibrium_twist(p);
  tsg_prism_equilibrium(p, g.rb, g.rt, gp->lambda, &g.gb, &g.gt, &g.gv);
  for (int iy = 0; iy < ny && !b.st; iy++)
    for (int ix = 0; ix < nx && !b.st; ix++) {
      g.cx = gp->spacing * ix;
      g.cy = gp->spacing * iy;
      add_prism(&b, &g);
    }
  if (b.st) return finish(&b, out);
  const int per = 2 * p;
  /* link pairs are the same for every neighbour pair: find them once on a prism at the
     origin (its 2p nodes as add_prism places them) */
  {
    double *q = malloc(sizeof(double) * 3 * (size_t)per);
    if (!q) {
      fail(&b, TSG_ERR_NOMEM, "out of memory");
      return finish(&b, out);
    }
    for (int i = 0; i < p; i++) {
      double a = 2.0 * TSG_PI * i / p;
      polar(g.rb, a, &q[3 * i], &q[3 * i + 1]);
      polar(g.rt, a + g.twist, &q[3 * (p + i)], &q[3 * (p + i) + 1]);
      q[3 * i + 2] = 0.0;
      q[3 * (p + i) + 2] = g.h;
    }
    int link[2][2][2]; /* direction (x, y), layer (bottom, top), (i, j) */
    for (int dir = 0; dir < 2; dir++) {
      double shift[3] = {dir == 0 ? gp->spacing : 0.0, dir == 1 ? gp->spacing : 0.0, 0.0};
      for (int layer = 0; layer < 2; layer++) {
        closest_pair(q + 3 * p * layer, p, shift, &link[dir][layer][0], &link[dir][layer][1]);
        link[dir][layer][0] += p * layer;
        link[dir][layer][1] += p * layer;
      }
    }
    free(q);
    for (int iy = 0; iy < ny; iy++)
      for (int ix = 0; ix < nx; ix++) {
        int a = per * (iy * nx + ix) + 1;
        for (int dir = 0; dir < 2; dir++) {
          if ((dir == 0 && ix + 1 >= nx) || (dir == 1 && iy + 1 >= ny)) continue;
          int nb = dir == 0 ? a + per : a + per * nx;
          for (int layer = 0; layer < 2; layer++)
            string_fd(&b, a + link[dir][layer][0], nb + link[dir][layer][1], gp->gamma_link);
        }
      }
  }
  if (gp->fix_bottom)
    for (int k = 0; k < nx * ny; k++)
      for (int i = 0; i < p; i++)
        fix(&b, per * k + i + 1);
  return finish(&b, out);
}
