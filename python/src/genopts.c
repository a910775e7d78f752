/* The options of `tsgflow generate KIND` for the bindings (genopts.h). The table follows
 * cli/generate.c: one row per option, the field's offset in the definition struct. */
#include "genopts.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { T_DOUBLE, T_POS, T_NONNEG, T_INT, T_FLAG, T_VEC3, T_FLUID, T_METHOD } gtype;

typedef struct {
  const char *name;
  gtype type;
  size_t off;     /* in the kind's definition struct */
  int imin, imax; /* T_INT */
} gopt;

#define C(f) offsetof(tsg_generator_common, f)
/* the options every kind has, at offsets inside tsg_generator_common */
static const gopt common_opts[] = {
    {"bar-mass", T_POS, C(bar_mass), 0, 0},
    {"bar-diameter", T_POS, C(bar_diameter), 0, 0},
    {"stiffness", T_POS, C(stiffness), 0, 0},
    {"damping", T_NONNEG, C(damping), 0, 0},
    {"lift", T_DOUBLE, C(lift), 0, 0},
    {"gravity", T_NONNEG, C(gravity), 0, 0},
    {"ground", T_FLAG, C(ground), 0, 0},
    {"fluid", T_FLUID, C(water), 0, 0},
    {"flow-velocity", T_VEC3, C(flow_velocity), 0, 0},
    {"buoyancy", T_FLAG, C(buoyancy), 0, 0},
    {"t-end", T_POS, C(sim) + offsetof(tsg_sim_options, t_end), 0, 0},
    {"output-dt", T_POS, C(sim) + offsetof(tsg_sim_options, output_dt), 0, 0},
    {"method", T_METHOD, C(sim) + offsetof(tsg_sim_options, method), 0, 0},
    {"rtol", T_POS, C(sim) + offsetof(tsg_sim_options, rtol), 0, 0},
    {"atol", T_POS, C(sim) + offsetof(tsg_sim_options, atol), 0, 0},
    {NULL, T_DOUBLE, 0, 0, 0}};
#undef C

#define P(f) offsetof(tsg_prism_def, f)
static const gopt prism_opts[] = {{"bars", T_INT, P(bars), 3, 100000},
                                  {"radius-bottom", T_POS, P(radius_bottom), 0, 0},
                                  {"radius-top", T_POS, P(radius_top), 0, 0},
                                  {"height", T_POS, P(height), 0, 0},
                                  {"twist", T_DOUBLE, P(twist_deg), 0, 0},
                                  {"lambda", T_NONNEG, P(lambda), 0, 0},
                                  {"gamma-bottom", T_NONNEG, P(gamma_bottom), 0, 0},
                                  {"gamma-top", T_NONNEG, P(gamma_top), 0, 0},
                                  {"gamma-vertical", T_NONNEG, P(gamma_vertical), 0, 0},
                                  {"fix-bottom", T_FLAG, P(fix_bottom), 0, 0},
                                  {NULL, T_DOUBLE, 0, 0, 0}};
#undef P
#define W(f) offsetof(tsg_tower_def, f)
static const gopt tower_opts[] = {{"stages", T_INT, W(stages), 1, 10000000},
                                  {"bars", T_INT, W(bars), 3, 100000},
                                  {"class", T_INT, W(klass), 1, 2},
                                  {"radius", T_POS, W(radius), 0, 0},
                                  {"height", T_POS, W(height), 0, 0},
                                  {"lambda", T_NONNEG, W(lambda), 0, 0},
                                  {"fix-bottom", T_FLAG, W(fix_bottom), 0, 0},
                                  {NULL, T_DOUBLE, 0, 0, 0}};
#undef W
#define I(f) offsetof(tsg_icosahedron_def, f)
static const gopt ico_opts[] = {{"bar-length", T_POS, I(bar_length), 0, 0},
                                {"radius", T_POS, I(radius), 0, 0},
                                {"gamma", T_NONNEG, I(gamma), 0, 0},
                                {NULL, T_DOUBLE, 0, 0, 0}};
#undef I
#define S(f) offsetof(tsg_selfsim_def, f)
static const gopt ss_opts[] = {{"q", T_INT, S(q), 1, 10},
                               {"length", T_POS, S(length), 0, 0},
                               {"angle", T_POS, S(angle_deg), 0, 0},
                               {"gamma", T_NONNEG, S(gamma), 0, 0},
                               {NULL, T_DOUBLE, 0, 0, 0}};
#undef S
#define G(f) offsetof(tsg_grid_def, f)
static const gopt grid_opts[] = {{"nx", T_INT, G(nx), 1, 100000},
                                 {"ny", T_INT, G(ny), 1, 100000},
                                 {"spacing", T_POS, G(spacing), 0, 0},
                                 {"bars", T_INT, G(bars), 3, 100000},
                                 {"radius", T_POS, G(radius), 0, 0},
                                 {"height", T_POS, G(height), 0, 0},
                                 {"lambda", T_NONNEG, G(lambda), 0, 0},
                                 {"gamma-link", T_NONNEG, G(gamma_link), 0, 0},
                                 {"fix-bottom", T_FLAG, G(fix_bottom), 0, 0},
                                 {NULL, T_DOUBLE, 0, 0, 0}};
#undef G

static const struct {
  const char *name;
  const gopt *opts;
  size_t common; /* offset of the tsg_generator_common field */
} kinds[] = {
    {"prism", prism_opts, offsetof(tsg_prism_def, common)},
    {"tower", tower_opts, offsetof(tsg_tower_def, common)},
    {"icosahedron", ico_opts, offsetof(tsg_icosahedron_def, common)},
    {"tbar", ss_opts, offsetof(tsg_selfsim_def, common)},
    {"dbar", ss_opts, offsetof(tsg_selfsim_def, common)},
    {"grid", grid_opts, offsetof(tsg_grid_def, common)},
};
enum { N_KINDS = (int)(sizeof kinds / sizeof kinds[0]) };

const char *genopts_kind_name(int k) {
  return k >= 0 && k < N_KINDS ? kinds[k].name : NULL;
}

int genopts_init(genopts *g, const char *kind, char *err, size_t n) {
  memset(g, 0, sizeof *g);
  g->kind = -1;
  for (int k = 0; k < N_KINDS; k++)
    if (kind && !strcmp(kind, kinds[k].name)) g->kind = k;
  switch (g->kind) {
  case 0:
    g->def.prism = tsg_default_prism();
    break;
  case 1:
    g->def.tower = tsg_default_tower();
    break;
  case 2:
    g->def.ico = tsg_default_icosahedron();
    break;
  case 3:
  case 4:
    g->def.ss = tsg_default_selfsim();
    break;
  case 5:
    g->def.grid = tsg_default_grid();
    break;
  default:
    snprintf(err, n, "unknown kind '%s' (prism, tower, icosahedron, tbar, dbar, grid)",
             kind ? kind : "");
    return -1;
  }
  return 0;
}

static int count(const gopt *o) {
  int i = 0;
  while (o[i].name)
    i++;
  return i;
}

const char *genopts_option_name(const genopts *g, int i) {
  const gopt *own = kinds[g->kind].opts;
  int n = count(own);
  if (i < 0) return NULL;
  return i < n ? own[i].name : i - n < count(common_opts) ? common_opts[i - n].name : NULL;
}

/* The option named @p name ('_' taken as '-') and the address of its field. */
static const gopt *find(const genopts *g, const char *name, void **field) {
  char canon[64];
  size_t len = strlen(name);
  if (len >= sizeof canon) return NULL;
  for (size_t i = 0; i <= len; i++)
    canon[i] = name[i] == '_' ? '-' : name[i];
  char *base = (char *)&g->def;
  for (const gopt *o = kinds[g->kind].opts; o->name; o++)
    if (!strcmp(o->name, canon)) return *field = base + o->off, o;
  for (const gopt *o = common_opts; o->name; o++)
    if (!strcmp(o->name, canon)) return *field = base + kinds[g->kind].common + o->off, o;
  return NULL;
}

int genopts_is_flag(const genopts *g, const char *name) {
  void *f;
  const gopt *o = find(g, name, &f);
  return o && o->type == T_FLAG;
}

static int number(const char *s, double *out) {
  char *end;
  errno = 0;
  double x = tsg_strtod(s, &end);
  if (end == s || *end || errno == ERANGE || !isfinite(x)) return -1;
  *out = x;
  return 0;
}

static int set_vec3(double *w, const char *v) {
  double t[3];
  char buf[256];
  if (strlen(v) >= sizeof buf) return -1;
  strcpy(buf, v);
  char *p = buf;
  for (int i = 0; i < 3; i++) {
    char *c = strchr(p, ',');
    if ((i < 2) != (c != NULL)) return -1;
    if (c) *c = 0;
    if (number(p, &t[i])) return -1;
    p = c ? c + 1 : p;
  }
  memcpy(w, t, sizeof t);
  return 0;
}

static int set_flag(int *f, const char *v) {
  if (!strcmp(v, "on") || !strcmp(v, "true") || !strcmp(v, "1")) return *f = 1, 0;
  if (!strcmp(v, "off") || !strcmp(v, "false") || !strcmp(v, "0")) return *f = 0, 0;
  return -1;
}

static int set_int(const gopt *o, int *f, const char *v, char *err, size_t n) {
  char *end;
  errno = 0;
  long x = strtol(v, &end, 10);
  if (end == v || *end || errno == ERANGE)
    return snprintf(err, n, "%s: '%s' is not a whole number", o->name, v), -1;
  if (x < o->imin || x > o->imax)
    return snprintf(err, n, "%s must be in %d..%d, got %s", o->name, o->imin, o->imax, v), -1;
  *f = (int)x;
  return 0;
}

static int set_double(const gopt *o, double *f, const char *v, char *err, size_t n) {
  double x;
  if (number(v, &x)) return snprintf(err, n, "%s: '%s' is not a number", o->name, v), -1;
  if (o->type == T_POS && !(x > 0))
    return snprintf(err, n, "%s must be > 0, got %s", o->name, v), -1;
  if (o->type == T_NONNEG && !(x >= 0))
    return snprintf(err, n, "%s must be >= 0, got %s", o->name, v), -1;
  *f = x;
  return 0;
}

int genopts_set(genopts *g, const char *name, const char *v, char *err, size_t n) {
  void *f = NULL;
  const gopt *o = find(g, name, &f);
  if (!o)
    return snprintf(err, n, "unknown option '%s' of %s (see tsgflow generate %s --help)", name,
                    kinds[g->kind].name, kinds[g->kind].name),
           -1;
  switch (o->type) {
  case T_INT:
    return set_int(o, f, v, err, n);
  case T_FLAG:
    if (set_flag(f, v)) return snprintf(err, n, "%s is a flag (on/off), got '%s'", o->name, v), -1;
    return 0;
  case T_VEC3:
    if (set_vec3(f, v))
      return snprintf(err, n, "%s needs three numbers VX,VY,VZ, got '%s'", o->name, v), -1;
    return 0;
  case T_FLUID:
    if (strcmp(v, "water") && strcmp(v, "none"))
      return snprintf(err, n, "fluid must be water or none, got '%s'", v), -1;
    *(int *)f = !strcmp(v, "water");
    return 0;
  case T_METHOD:
    if (tsg_method_from_name(v, f)) return snprintf(err, n, "unknown method '%s'", v), -1;
    return 0;
  default:
    return set_double(o, f, v, err, n);
  }
}

tsg_status genopts_run(const genopts *g, tsg_model **out, char *err, size_t n) {
  switch (g->kind) {
  case 0:
    return tsg_generate_prism(&g->def.prism, out, err, n);
  case 1:
    return tsg_generate_tower(&g->def.tower, out, err, n);
  case 2:
    return tsg_generate_icosahedron(&g->def.ico, out, err, n);
  case 3:
    return tsg_generate_tbar(&g->def.ss, out, err, n);
  case 4:
    return tsg_generate_dbar(&g->def.ss, out, err, n);
  default:
    return tsg_generate_grid(&g->def.grid, out, err, n);
  }
}
