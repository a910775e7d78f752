/* tsgflow generate KIND [options] [-o FILE]: write a standard model as a tsgflow/1 YAML
 * file (docs/generators.md). Every kind's options come from one table that drives both
 * the parser and `--help`, so the help always lists every option with its unit and
 * default. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "tsgflow.h"

/* ---- option table ------------------------------------------------------------------ */

typedef enum { O_DOUBLE, O_INT, O_FLAG, O_VEC3, O_FLUID, O_METHOD, O_TEXT } otype;
typedef enum { R_ANY, R_POS, R_NONNEG } orange;

typedef struct {
  const char *name; /* without the leading "--" */
  otype type;
  void *ptr;
  const char *meta;    /* value placeholder in the help */
  const char *unit;    /* "" for none */
  const char *help;    /* one line */
  const char *def;     /* default text; NULL: the field's value */
  orange range;        /* doubles */
  int imin, imax;      /* ints */
  const char *section; /* starts a new help section when non-NULL */
} opt;

enum { MAX_OPTS = 48 };

typedef struct {
  int n;
  opt o[MAX_OPTS];
} optset;

static opt *add(optset *s, const char *name, otype type, void *ptr, const char *meta,
                const char *unit, const char *help) {
  opt *o = &s->o[s->n++];
  memset(o, 0, sizeof *o);
  o->name = name;
  o->type = type;
  o->ptr = ptr;
  o->meta = meta;
  o->unit = unit;
  o->help = help;
  o->range = R_ANY;
  o->imin = 0;
  o->imax = 1000000000;
  return o;
}

static opt *add_pos(optset *s, const char *name, double *ptr, const char *meta, const char *unit,
                    const char *help) {
  opt *o = add(s, name, O_DOUBLE, ptr, meta, unit, help);
  o->range = R_POS;
  return o;
}

static opt *add_int(optset *s, const char *name, int *ptr, const char *meta, int imin, int imax,
                    const char *help) {
  opt *o = add(s, name, O_INT, ptr, meta, "", help);
  o->imin = imin;
  o->imax = imax;
  return o;
}

/* "dp45, verner65, ... or bdf": every name of the method table (src/core/names.c). */
static const char *method_list(char *buf, size_t n) {
  size_t used = 0;
  buf[0] = 0;
  for (int i = 0; tsg_method_name((tsg_method)i) && used < n; i++) {
    const char *sep = i == 0 ? "" : tsg_method_name((tsg_method)(i + 1)) ? ", " : " or ";
    int w = snprintf(buf + used, n - used, "%s%s", sep, tsg_method_name((tsg_method)i));
    used += w > 0 ? (size_t)w : 0;
  }
  return buf;
}

/* Options every kind has. */
static void common_opts(optset *s, tsg_generator_common *c, const char **name) {
  opt *o = add_pos(s, "bar-mass", &c->bar_mass, "M", "kg", "mass of each bar");
  o->section = "members";
  add_pos(s, "bar-diameter", &c->bar_diameter, "D", "m", "diameter of each bar");
  add_pos(s, "stiffness", &c->stiffness, "K", "N/m", "string stiffness k");
  add(s, "damping", O_DOUBLE, &c->damping, "MU", "N*s/m", "string damping (acts while taut)")
      ->range = R_NONNEG;
  o = add(s, "lift", O_DOUBLE, &c->lift, "Z", "m", "z of the lowest nodes");
  o->section = "environment";
  add(s, "gravity", O_DOUBLE, &c->gravity, "G", "m/s^2", "gravity [0, 0, -G]")->range = R_NONNEG;
  add(s, "ground", O_FLAG, &c->ground, NULL, "",
      "ground at z = 0 (stiffness 3000 N/m, damping 3 N*s/m, clamped)")
      ->def = "off";
  add(s, "fluid", O_FLUID, &c->water, "F", "",
      "fluid around the structure: none, or water (rho 1000 kg/m^3, mu 1e-3 Pa*s, "
      "ct = cp = ca = 1, coupling 2)")
      ->def = "none";
  add(s, "flow-velocity", O_VEC3, c->flow_velocity, "VX,VY,VZ", "m/s",
      "uniform water velocity (needs --fluid water)");
  add(s, "buoyancy", O_FLAG, &c->buoyancy, NULL, "",
      "buoyancy rho g V on the bars (beyond the paper; needs --fluid water)")
      ->def = "off";
  o = add_pos(s, "t-end", &c->sim.t_end, "T", "s", "simulated time");
  o->section = "simulation block";
  add_pos(s, "output-dt", &c->sim.output_dt, "DT", "s", "output interval");
  static char methods[256];
  static char method_help[300];
  snprintf(method_help, sizeof method_help, "integration method: %s",
           method_list(methods, sizeof methods));
  add(s, "method", O_METHOD, &c->sim.method, "M", "", method_help)->def = "dp45";
  add_pos(s, "rtol", &c->sim.rtol, "R", "", "relative tolerance");
  add_pos(s, "atol", &c->sim.atol, "A", "", "absolute tolerance");
  o = add(s, "name", O_TEXT, name, "TEXT", "", "model name written to the file");
  o->section = "output";
  o->def = "none";
}

typedef union {
  tsg_prism_def prism;
  tsg_tower_def tower;
  tsg_icosahedron_def ico;
  tsg_selfsim_def ss;
  tsg_grid_def grid;
} params;

typedef struct {
  const char *name;
  const char *summary;
  const char *about; /* help paragraph */
} kind_info;

static const kind_info kinds[] = {
    {"prism", "p-bar twisted prism (the paper's 3-bar prism)",
     "A p-bar tensegrity prism: bottom nodes 1..p at angles 360*(i-1)/p and z = lift, top\n"
     "nodes p+1..2p at the same angles plus the twist and z = lift + height; bars bottom i\n"
     "to top i; strings: p bottom, p top, p vertical (bottom i to top i-1). The default\n"
     "force densities are the self-stress of the equilibrium twist 90 + 180/p degrees with\n"
     "bar force density lambda: vertical = lambda, bottom = lambda r_top/(2 r_bottom\n"
     "sin(180/p)), top = lambda r_bottom/(2 r_top sin(180/p)); for p = 3 and equal radii\n"
     "5*sqrt(3) = 8.66 N/m and 15 N/m with lambda = 15."},
    {"tower", "N stacked p-bar prisms, class 1 or 2",
     "A tower of N p-bar prism stages of one radius. Class 1: separate prisms, stage s+1\n"
     "standing on stage s's top plane rotated by 180/p degrees against it, the two rings\n"
     "there replaced by one zigzag ring of 2p strings. Class 2: consecutive stages share\n"
     "their rings' nodes and alternate their chirality (twist +alpha, -alpha, ...). Both\n"
     "are in self-equilibrium with bar force density lambda (docs/generators.md)."},
    {"icosahedron", "6-bar expanded octahedron (24 strings)",
     "The 6-bar 'icosahedron' tensegrity (expanded octahedron) of rolling robots: three\n"
     "orthogonal pairs of parallel bars L/2 apart, 24 strings of length sqrt(6) L/4, every\n"
     "string at force density gamma and every bar at 1.5 gamma: a self-stress. The lowest\n"
     "nodes are at z = lift."},
    {"tbar", "Skelton's self-similar T-bar of complexity q",
     "Skelton's T-bar: a bar is replaced by two half bars along its axis and two spreader\n"
     "bars from its midpoint, perpendicular to it in the plane z = lift, each (L/2)\n"
     "tan(angle) long, with four strings from the spreader tips to the ends; the q-th\n"
     "T-bar repeats this on every bar q times (4^q bars, 4^q + 1 nodes, 4(4^q - 1)/3\n"
     "strings, four bars meeting at each unit's midpoint). Every string at gamma is a\n"
     "self-stress."},
    {"dbar", "Skelton's self-similar D-bar of complexity q",
     "Skelton's D-bar: a bar is replaced by a diamond of four bars whose side nodes, at\n"
     "(L/2) tan(angle) from the axis in the plane z = lift, are joined by a string; the\n"
     "q-th D-bar repeats this on every bar q times (4^q bars). One string between the two\n"
     "end nodes stands in for the compressive load; then every string and every bar at\n"
     "force density gamma is a self-stress."},
    {"grid", "planar nx x ny net of prisms (a raft)",
     "A planar net of nx x ny p-bar prisms (each as `prism` with its defaults, axes\n"
     "spacing apart along x and y) joined to each neighbour by two strings, between the\n"
     "closest bottom nodes and between the closest top nodes. The links' force density\n"
     "defaults to 0 (taut at their rest length), which keeps every prism's self-stress."},
};
enum { N_KINDS = (int)(sizeof kinds / sizeof kinds[0]) };

/* Defaults and option table of a kind. */
static void setup(int k, params *P, optset *s, const char **name) {
  memset(P, 0, sizeof *P);
  s->n = 0;
  opt *o;
  switch (k) {
  case 0: {
    tsg_prism_def *p = &P->prism;
    *p = tsg_default_prism();
    add_int(s, "bars", &p->bars, "P", 3, 100000, "bars p (>= 3)");
    add_pos(s, "radius-bottom", &p->radius_bottom, "R", "m", "radius of the bottom nodes");
    add_pos(s, "radius-top", &p->radius_top, "R", "m", "radius of the top nodes");
    add_pos(s, "height", &p->height, "H", "m", "height");
    add(s, "twist", O_DOUBLE, &p->twist_deg, "DEG", "deg", "twist of the top nodes")->def =
        "90 + 180/p: 150 for p = 3";
    add(s, "lambda", O_DOUBLE, &p->lambda, "L", "N/m", "bar force density of the default prestress")
        ->range = R_NONNEG;
    o = add(s, "gamma-bottom", O_DOUBLE, &p->gamma_bottom, "G", "N/m",
            "force density of the bottom strings");
    o->range = R_NONNEG;
    o->def = "lambda r_top/(2 r_bottom sin(180/p)): 5*sqrt(3)";
    o = add(s, "gamma-top", O_DOUBLE, &p->gamma_top, "G", "N/m",
            "force density of the top strings");
    o->range = R_NONNEG;
    o->def = "lambda r_bottom/(2 r_top sin(180/p)): 5*sqrt(3)";
    o = add(s, "gamma-vertical", O_DOUBLE, &p->gamma_vertical, "G", "N/m",
            "force density of the vertical strings");
    o->range = R_NONNEG;
    o->def = "lambda: 15";
    add(s, "fix-bottom", O_FLAG, &p->fix_bottom, NULL, "", "fix nodes 1..p")->def = "off";
    common_opts(s, &p->common, name);
    break;
  }
  case 1: {
    tsg_tower_def *p = &P->tower;
    *p = tsg_default_tower();
    add_int(s, "stages", &p->stages, "N", 1, 10000000, "stages (prisms)");
    add_int(s, "bars", &p->bars, "P", 3, 100000, "bars per stage (>= 3)");
    add_int(s, "class", &p->klass, "1|2", 1, 2,
            "1: prisms joined by strings; 2: stages share nodes");
    add_pos(s, "radius", &p->radius, "R", "m", "radius of every ring");
    add_pos(s, "height", &p->height, "H", "m", "height of a stage");
    add(s, "lambda", O_DOUBLE, &p->lambda, "L", "N/m", "bar force density of the prestress")
        ->range = R_NONNEG;
    add(s, "fix-bottom", O_FLAG, &p->fix_bottom, NULL, "", "fix the p bottom nodes")->def = "off";
    common_opts(s, &p->common, name);
    break;
  }
  case 2: {
    tsg_icosahedron_def *p = &P->ico;
    *p = tsg_default_icosahedron();
    add_pos(s, "bar-length", &p->bar_length, "L", "m", "bar length")->def = "1";
    add_pos(s, "radius", &p->radius, "R", "m",
            "distance of the nodes from the centre, instead of --bar-length")
        ->def = "sqrt(5) L/4: 0.559";
    add(s, "gamma", O_DOUBLE, &p->gamma, "G", "N/m", "force density of every string")->range =
        R_NONNEG;
    common_opts(s, &p->common, name);
    break;
  }
  case 3:
  case 4: {
    tsg_selfsim_def *p = &P->ss;
    *p = tsg_default_selfsim();
    add_int(s, "q", &p->q, "Q", 1, 10, "complexity (4^q bars)");
    add_pos(s, "length", &p->length, "L", "m", "end-to-end length along x");
    add_pos(s, "angle", &p->angle_deg, "DEG", "deg",
            k == 3 ? "angle between a unit's strings and its axis (< 60)"
                   : "angle between a unit's bars and its axis (< 60)");
    add(s, "gamma", O_DOUBLE, &p->gamma, "G", "N/m", "force density of every string")->range =
        R_NONNEG;
    common_opts(s, &p->common, name);
    break;
  }
  default: {
    tsg_grid_def *p = &P->grid;
    *p = tsg_default_grid();
    add_int(s, "nx", &p->nx, "NX", 1, 100000, "prisms along x");
    add_int(s, "ny", &p->ny, "NY", 1, 100000, "prisms along y");
    add_pos(s, "spacing", &p->spacing, "S", "m", "distance of neighbouring prism axes (> 2 R)");
    add_int(s, "bars", &p->bars, "P", 3, 100000, "bars per prism (>= 3)");
    add_pos(s, "radius", &p->radius, "R", "m", "radius of the prisms' rings");
    add_pos(s, "height", &p->height, "H", "m", "height of the prisms");
    add(s, "lambda", O_DOUBLE, &p->lambda, "L", "N/m", "bar force density of the prestress")
        ->range = R_NONNEG;
    add(s, "gamma-link", O_DOUBLE, &p->gamma_link, "G", "N/m",
        "force density of the strings joining prisms")
        ->range = R_NONNEG;
    add(s, "fix-bottom", O_FLAG, &p->fix_bottom, NULL, "", "fix the bottom nodes of every prism")
        ->def = "off";
    common_opts(s, &p->common, name);
    break;
  }
  }
}

static tsg_status run_kind(int k, const params *P, tsg_model **m, char *err, size_t n) {
  switch (k) {
  case 0:
    return tsg_generate_prism(&P->prism, m, err, n);
  case 1:
    return tsg_generate_tower(&P->tower, m, err, n);
  case 2:
    return tsg_generate_icosahedron(&P->ico, m, err, n);
  case 3:
    return tsg_generate_tbar(&P->ss, m, err, n);
  case 4:
    return tsg_generate_dbar(&P->ss, m, err, n);
  default:
    return tsg_generate_grid(&P->grid, m, err, n);
  }
}

/* ---- help -------------------------------------------------------------------------- */

static void general_usage(FILE *f) {
  fprintf(f, "usage: tsgflow generate KIND [OPTIONS] [-o FILE]\n\n"
             "Write a standard tensegrity model as a tsgflow/1 YAML file (standard output\n"
             "without -o). Prestress is given as string force densities; the defaults are in\n"
             "self-equilibrium.\n\nkinds:\n");
  for (int k = 0; k < N_KINDS; k++)
    fprintf(f, "  %-13s %s\n", kinds[k].name, kinds[k].summary);
  fprintf(f, "\n  tsgflow generate KIND --help   options of a kind (units, defaults)\n");
}

static const char *current_value(const opt *o, char *buf, size_t n) {
  switch (o->type) {
  case O_DOUBLE:
    tsg_snprintf(buf, n, "%.10g", *(const double *)o->ptr);
    break;
  case O_INT:
    snprintf(buf, n, "%d", *(const int *)o->ptr);
    break;
  case O_VEC3: {
    const double *v = o->ptr;
    tsg_snprintf(buf, n, "%g,%g,%g", v[0], v[1], v[2]);
    break;
  }
  default:
    snprintf(buf, n, "-");
  }
  return buf;
}

static void kind_help(int k) {
  params P;
  optset s;
  const char *name = NULL;
  setup(k, &P, &s, &name);
  printf("usage: tsgflow generate %s [OPTIONS] [-o FILE]\n\n%s\n\n%s options:\n", kinds[k].name,
         kinds[k].about, kinds[k].name);
  for (int i = 0; i < s.n; i++) {
    const opt *o = &s.o[i];
    char left[64], val[64], tail[160];
    if (o->section) printf("\n%s:\n", o->section);
    snprintf(left, sizeof left, "--%s%s%s", o->name, o->meta ? " " : "", o->meta ? o->meta : "");
    snprintf(tail, sizeof tail, "(%s%sdefault %s)", o->unit, o->unit[0] ? ", " : "",
             o->def ? o->def : current_value(o, val, sizeof val));
    int used = printf("  %-24s %s", left, o->help);
    if (used + 1 + (int)strlen(tail) > 96)
      printf("\n  %-24s %s\n", "", tail);
    else
      printf(" %s\n", tail);
  }
  printf("  %-24s %s\n", "-o, --output FILE", "write FILE (atomically) instead of standard output");
  printf("  %-24s %s\n", "-h, --help", "this help");
}

/* ---- parsing ----------------------------------------------------------------------- */

static const char *kind_name; /* for messages */

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static int
usage_error(const char *fmt, ...);

static int usage_error(const char *fmt, ...) {
  va_list ap;
  fprintf(stderr, "tsgflow generate%s%s: ", kind_name ? " " : "", kind_name ? kind_name : "");
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
  return EXIT_USAGE;
}

static int parse_double(const char *s, double *out) {
  char *end;
  errno = 0;
  double x = tsg_strtod(s, &end);
  if (end == s || *end || errno == ERANGE || !isfinite(x)) return -1;
  *out = x;
  return 0;
}

static int set_value(const opt *o, const char *v) {
  switch (o->type) {
  case O_DOUBLE: {
    double x;
    if (parse_double(v, &x)) return usage_error("--%s: '%s' is not a number", o->name, v);
    if (o->range == R_POS && !(x > 0)) return usage_error("--%s must be > 0, got %s", o->name, v);
    if (o->range == R_NONNEG && !(x >= 0))
      return usage_error("--%s must be >= 0, got %s", o->name, v);
    *(double *)o->ptr = x;
    return 0;
  }
  case O_INT: {
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (end == v || *end || errno == ERANGE)
      return usage_error("--%s: '%s' is not a whole number", o->name, v);
    if (x < o->imin || x > o->imax)
      return usage_error("--%s must be in %d..%d, got %s", o->name, o->imin, o->imax, v);
    *(int *)o->ptr = (int)x;
    return 0;
  }
  case O_VEC3: {
    double *w = o->ptr, t[3];
    char buf[256];
    if (strlen(v) >= sizeof buf) return usage_error("--%s: value too long", o->name);
    strcpy(buf, v);
    char *p = buf;
    for (int i = 0; i < 3; i++) {
      char *c = strchr(p, ',');
      if ((i < 2) != (c != NULL))
        return usage_error("--%s needs three numbers VX,VY,VZ, got '%s'", o->name, v);
      if (c) *c = 0;
      if (parse_double(p, &t[i]))
        return usage_error("--%s needs three numbers VX,VY,VZ, got '%s'", o->name, v);
      p = c ? c + 1 : p;
    }
    memcpy(w, t, sizeof t);
    return 0;
  }
  case O_FLUID:
    if (!strcmp(v, "water"))
      *(int *)o->ptr = 1;
    else if (!strcmp(v, "none"))
      *(int *)o->ptr = 0;
    else
      return usage_error("--fluid must be water or none, got '%s'", v);
    return 0;
  case O_METHOD:
    if (tsg_method_from_name(v, (tsg_method *)o->ptr)) {
      char names[256];
      return usage_error("--method must be %s, got '%s'", method_list(names, sizeof names), v);
    }
    return 0;
  case O_TEXT:
    *(const char **)o->ptr = v;
    return 0;
  case O_FLAG:
    *(int *)o->ptr = 1;
    return 0;
  }
  return EXIT_INTERNAL;
}

/* The command line as a comment for the file: the arguments but -o FILE. */
static char *command_comment(int argc, char **argv) {
  size_t n = 32;
  for (int i = 0; i < argc; i++)
    n += 4 * strlen(argv[i]) + 4; /* worst case: every character a quote */
  char *s = malloc(n), *p = s;
  if (!s) return NULL;
  p += sprintf(p, "generated by: tsgflow");
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "-o") || !strcmp(argv[i], "--output")) {
      i++;
      continue;
    }
    if (!strncmp(argv[i], "--output=", 9)) continue;
    const char *a = argv[i];
    int plain = a[0] != 0;
    for (const char *c = a; *c; c++)
      if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.,=+/:", *c))
        plain = 0;
    *p++ = ' ';
    if (plain) {
      p += sprintf(p, "%s", a);
    } else {
      *p++ = '\'';
      for (const char *c = a; *c; c++) {
        if (*c == '\'') {
          p += sprintf(p, "'\\''");
        } else {
          *p++ = (*c == '\n' || *c == '\r') ? ' ' : *c;
        }
      }
      *p++ = '\'';
    }
  }
  *p = 0;
  return s;
}

/* Write the model to @p path (atomically) or to standard output. */
static tsg_status save_file(const tsg_model *m, const tsg_save_options *so, const char *path) {
  char err[512];
  tsg_status st = tsg_model_save_with(m, path, so, err, sizeof err);
  if (st) fprintf(stderr, "tsgflow generate %s: %s\n", kind_name, err);
  return st;
}

static tsg_status save_stdout(const tsg_model *m, const tsg_save_options *so) {
  char *text = NULL;
  size_t len = 0;
  tsg_status st = tsg_model_to_yaml(m, so, &text, &len);
  if (!st && (fwrite(text, 1, len, stdout) != len || fflush(stdout) != 0)) st = TSG_ERR_IO;
  if (st) fprintf(stderr, "tsgflow generate %s: cannot write to standard output\n", kind_name);
  tsg_free(text);
  return st;
}

/* The loader reads model files of at most 64 MiB: refuse to write one it would refuse
   (the generators stop early on a lower bound of the size; this is the exact check). */
static tsg_status check_file_size(const tsg_model *m, const tsg_save_options *so) {
  char *text = NULL;
  size_t len = 0;
  tsg_status st = tsg_model_to_yaml(m, so, &text, &len);
  tsg_free(text);
  if (!st && len > (size_t)64 * 1024 * 1024) {
    fprintf(stderr,
            "tsgflow generate %s: the model's file would have %zu bytes, more than the 64 MiB "
            "a model file may have (the loader refuses it); choose fewer members\n",
            kind_name, len);
    st = TSG_ERR_TOO_LARGE;
  } else if (st) {
    fprintf(stderr, "tsgflow generate %s: %s\n", kind_name, tsg_status_string(st));
  }
  return st;
}

int cmd_generate(int argc, char **argv) {
  /* argv[0] is "generate" */
  kind_name = NULL;
  if (argc < 2) {
    general_usage(stderr);
    return EXIT_USAGE;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    general_usage(stdout);
    return EXIT_OK;
  }
  int k = -1;
  for (int i = 0; i < N_KINDS; i++)
    if (!strcmp(argv[1], kinds[i].name)) k = i;
  if (k < 0) {
    fprintf(stderr,
            "tsgflow generate: unknown kind '%s' (prism, tower, icosahedron, tbar, dbar, grid)\n",
            argv[1]);
    return EXIT_USAGE;
  }
  kind_name = kinds[k].name;
  for (int i = 2; i < argc; i++)
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      kind_help(k);
      return EXIT_OK;
    }

  params P;
  optset s;
  const char *name = NULL, *path = NULL;
  setup(k, &P, &s, &name);
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
      if (i + 1 >= argc) return usage_error("%s needs a file name", a);
      path = argv[++i];
      continue;
    }
    if (!strncmp(a, "--output=", 9)) {
      path = a + 9;
      continue;
    }
    if (strncmp(a, "--", 2) || !a[2])
      return usage_error("unexpected argument '%s' (see tsgflow generate %s --help)", a, kind_name);
    const char *eq = strchr(a + 2, '=');
    size_t len = eq ? (size_t)(eq - (a + 2)) : strlen(a + 2);
    const opt *o = NULL;
    for (int j = 0; j < s.n && !o; j++)
      if (strlen(s.o[j].name) == len && !strncmp(s.o[j].name, a + 2, len)) o = &s.o[j];
    if (!o)
      return usage_error("unknown option '%.*s' (see tsgflow generate %s --help)", (int)len + 2, a,
                         kind_name);
    const char *v = NULL;
    if (o->type == O_FLAG) {
      if (eq) return usage_error("--%s takes no value", o->name);
    } else if (eq) {
      v = eq + 1;
    } else {
      if (i + 1 >= argc) return usage_error("--%s needs a value (%s)", o->name, o->meta);
      v = argv[++i];
    }
    int rc = set_value(o, v);
    if (rc) return rc;
  }
  if (path && !path[0]) return usage_error("-o needs a file name");

  char err[512];
  tsg_model *m = NULL;
  tsg_status st = run_kind(k, &P, &m, err, sizeof err);
  if (st) {
    fprintf(stderr, "tsgflow generate %s: %s\n", kind_name, err[0] ? err : tsg_status_string(st));
    return cli_exit_for(st);
  }
  /* finalising checks what the generators cannot (extreme values, geometry beyond double
     precision): the user's values are at fault, exit 2 (issue #11) */
  st = tsg_model_finalize(m);
  if (st) {
    fprintf(stderr, "tsgflow generate %s: these values give an invalid model: %s\n", kind_name,
            tsg_model_error(m));
    tsg_model_destroy(&m);
    return st == TSG_ERR_INPUT ? EXIT_USAGE : cli_exit_for(st);
  }
  char *comment = command_comment(argc, argv);
  tsg_save_options so = tsg_default_save_options();
  so.name = name;
  so.comment = comment;
  st = check_file_size(m, &so);
  if (!st) st = path ? save_file(m, &so, path) : save_stdout(m, &so);
  free(comment);
  tsg_model_destroy(&m);
  return cli_exit_for(st);
}
