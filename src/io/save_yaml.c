/* The model writer: a tsg_model (finalised or not) as a tsgflow/1 YAML file that the
 * loader reads back to the same model.
 *
 * Every number is written in the shortest form that strtod() reads back to the same
 * double (at most 17 significant digits), with a '.' in the mantissa of exponent forms
 * ("1.0e-08") so that YAML 1.1 readers also see floats. Strings keep the way their rest
 * length was given (rest_length / force_density / prestrain). Optional blocks (ground,
 * fluid, loads, initial velocities, constraints) are written only when they say
 * something. Files are written to a temporary file next to the target, then renamed
 * over it, so a reader never sees half a file.
 */
#include "model/generators.h"
#include "model/model_impl.h"
#include "output/output_impl.h" /* tsgo_write_yaml: the output: block */

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Shortest round-tripping text of x (buf holds >= 32 chars). */
static const char *num(char *buf, double x) {
  if (isnan(x)) return ".nan";
  if (isinf(x)) return x > 0 ? ".inf" : "-.inf";
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, 32, "%.*g", prec, x);
    if (strtod(buf, NULL) == x) break;
  }
  char *e = strchr(buf, 'e');
  if (e && !memchr(buf, '.', (size_t)(e - buf))) { /* 1e-08 -> 1.0e-08 */
    memmove(e + 2, e, strlen(e) + 1);
    e[0] = '.';
    e[1] = '0';
  }
  return buf;
}

static void put_vec3(FILE *f, const double *v) {
  char a[40], b[40], c[40];
  fprintf(f, "[%s, %s, %s]", num(a, v[0]), num(b, v[1]), num(c, v[2]));
}

/* A YAML double-quoted scalar. */
static void put_quoted(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\')
      fprintf(f, "\\%c", *p);
    else if (*p < 0x20 || *p == 0x7f)
      fprintf(f, "\\x%02x", *p);
    else
      fputc(*p, f);
  }
  fputc('"', f);
}

/* The names of the one table (src/core/names.c); an unknown value writes the default. */
static const char *method_name(tsg_method m) {
  return tsg_method_name(m) ? tsg_method_name(m) : "dp45";
}

static const char *solver_name(tsg_solver s) {
  return tsg_solver_name(s) ? tsg_solver_name(s) : "auto";
}

static const char *rest_key(tsg_rest_kind k) {
  return k == TSG_REST_LENGTH     ? "rest_length"
         : k == TSG_FORCE_DENSITY ? "force_density"
                                  : "prestrain";
}

static void write_constraint(FILE *f, const tsg_constraint_def *c) {
  char a[40];
  if (c->kind == TSG_PIN) {
    fprintf(f, "  - {pin: [%d, %d], friction: %s}\n", c->nodes[0], c->nodes[1],
            num(a, c->friction));
    return;
  }
  unsigned ax = c->axes ? c->axes : (unsigned)TSG_AXES_ALL;
  fprintf(f, "  - {fix: %d", c->nodes[0]);
  if (ax != (unsigned)TSG_AXES_ALL) {
    const char *sep = "";
    fputs(", axes: [", f);
    for (int k = 0; k < 3; k++)
      if ((ax >> k) & 1u) {
        fprintf(f, "%s%c", sep, "xyz"[k]);
        sep = ", ";
      }
    fputc(']', f);
  }
  if (c->has_at) {
    fputs(", at: ", f);
    put_vec3(f, c->at);
  }
  if (c->friction != 0) fprintf(f, ", friction: %s", num(a, c->friction));
  fputs("}\n", f);
}

static void write_fluid(FILE *f, const tsg_fluid_def *fl) {
  char a[40], b[40], c[40], d[40];
  fprintf(f, "fluid: {density: %s, viscosity: %s, velocity: ", num(a, fl->density),
          num(b, fl->viscosity));
  put_vec3(f, fl->velocity);
  fprintf(f, ", coefficients: {tangential: %s, pressure: %s, added_mass: %s, coupling: %s}",
          num(a, fl->c_tangential), num(b, fl->c_pressure), num(c, fl->c_added_mass),
          num(d, fl->c_coupling));
  fprintf(f, ", buoyancy: %s", fl->buoyancy ? "true" : "false");
  if (fl->strip) fputs(", strip: true", f);
  if (fl->flow == TSG_FLOW_SHEAR)
    fprintf(f, ", flow: shear, shear: {z0: %s, height: %s}", num(a, fl->shear_z0),
            num(b, fl->shear_height));
  else if (fl->flow == TSG_FLOW_WAVE)
    fprintf(f, ", flow: wave, wave: {height: %s, period: %s, surface: %s}", num(a, fl->wave_height),
            num(b, fl->wave_period), num(c, fl->wave_depth_z0));
  static const char *const amodel[] = {"crossflow", "kirchhoff", "morison", "paper"};
  unsigned am = (unsigned)fl->added_mass_model;
  fprintf(f, ", added_mass_model: %s", amodel[am <= TSG_ADDED_MASS_PAPER ? am : 0]);
  if (fl->has_surface) fprintf(f, ", surface: %s", num(a, fl->surface));
  fputs("}\n", f);
}

static void write_simulation(FILE *f, const tsg_sim_options *o) {
  const tsg_sim_options d = tsg_default_sim_options();
  char a[40], b[40], c[40], e[40];
  fprintf(f, "simulation: {t_end: %s, output_dt: %s, method: %s, rtol: %s, atol: %s",
          num(a, o->t_end), num(b, o->output_dt), method_name(o->method), num(c, o->rtol),
          num(e, o->atol));
  /* the rest only when they differ from the defaults */
  if (o->solver != d.solver) fprintf(f, ", solver: %s", solver_name(o->solver));
  if (o->project != d.project) fprintf(f, ", project: %s", o->project ? "true" : "false");
  if (o->max_steps != d.max_steps) fprintf(f, ", max_steps: %ld", o->max_steps);
  if (o->min_step != d.min_step) fprintf(f, ", min_step: %s", num(a, o->min_step));
  if (o->max_drift != d.max_drift) fprintf(f, ", max_drift: %s", num(a, o->max_drift));
  fputs("}\n", f);
}

tsg_status tsgi_model_write_yaml_c(const tsg_model *m, const tsgi_yaml_meta *meta, FILE *f) {
  if (!m || !f) return TSG_ERR_ARG;
  char a[40], b[40], c[40], d[40];
  if (meta && meta->comment) {
    const char *s = meta->comment;
    while (*s) {
      size_t n = strcspn(s, "\n");
      fprintf(f, "# %.*s\n", (int)n, s);
      s += n + (s[n] == '\n');
    }
  }
  fputs("format: tsgflow/1\n", f);
  if (meta && meta->name) {
    fputs("name: ", f);
    put_quoted(f, meta->name);
    fputc('\n', f);
  }
  fprintf(f, "# %d nodes, %d bars, %d strings\n", m->n_nodes, m->n_bars, m->n_strings);
  fputs(m->n_nodes ? "nodes:\n" : "nodes: []\n", f);
  for (int i = 0; i < m->n_nodes; i++) {
    fputs("  - ", f);
    put_vec3(f, m->node_xyz + 3 * i);
    fputc('\n', f);
  }
  fputs(m->n_bars ? "bars:\n" : "bars: []\n", f);
  for (int i = 0; i < m->n_bars; i++) {
    const tsg_bar_def *bd = &m->bars[i];
    fprintf(f, "  - {nodes: [%d, %d], mass: %s, diameter: %s}\n", bd->nodes[0], bd->nodes[1],
            num(a, bd->mass), num(b, bd->diameter));
  }
  fputs(m->n_strings ? "strings:\n" : "strings: []\n", f);
  for (int i = 0; i < m->n_strings; i++) {
    const tsg_string_def *s = &m->strings[i];
    fprintf(f, "  - {nodes: [%d, %d], stiffness: %s, damping: %s, %s: %s", s->nodes[0], s->nodes[1],
            num(a, s->stiffness), num(b, s->damping), rest_key(s->rest_kind),
            num(c, s->rest_value));
    if (s->strain_limit > 0) fprintf(f, ", strain_limit: %s", num(d, s->strain_limit));
    if (s->diameter > 0) fprintf(f, ", diameter: %s", num(d, s->diameter));
    fputs("}\n", f);
  }
  if (m->n_cons) fputs("constraints:\n", f);
  for (int i = 0; i < m->n_cons; i++)
    write_constraint(f, &m->cons[i]);
  fputs("gravity: ", f);
  put_vec3(f, m->gravity);
  fputc('\n', f);
  if (m->ground.enabled) {
    fprintf(f, "ground: {height: %s, stiffness: %s, damping: %s, clamp: %s",
            num(a, m->ground.height), num(b, m->ground.stiffness), num(c, m->ground.damping),
            m->ground.clamp ? "true" : "false");
    if (m->ground.friction != 0)
      fprintf(f, ", friction: %s, slip_velocity: %s", num(a, m->ground.friction),
              num(b, m->ground.slip_velocity));
    fputs("}\n", f);
  }
  if (m->fluid.enabled) write_fluid(f, &m->fluid);
  if (m->n_loads) fputs("loads:\n", f);
  for (int i = 0; i < m->n_loads; i++) {
    fprintf(f, "  - {node: %d, force: ", m->load_node[i]);
    put_vec3(f, m->load_force + 3 * i);
    fputs("}\n", f);
  }
  if (m->n_masses) fputs("masses:\n", f);
  for (int i = 0; i < m->n_masses; i++) {
    char ms[40], ds[40];
    fprintf(f, "  - {node: %d, mass: %s", m->masses[i].node, num(ms, m->masses[i].mass));
    if (m->masses[i].diameter > 0) fprintf(f, ", diameter: %s", num(ds, m->masses[i].diameter));
    fputs("}\n", f);
  }
  int moving = 0;
  for (int i = 0; i < 3 * m->n_nodes && !moving; i++)
    moving = m->node_vel[i] != 0.0;
  if (moving) {
    fputs("initial_velocities:\n", f);
    for (int i = 0; i < m->n_nodes; i++) {
      fputs("  - ", f);
      put_vec3(f, m->node_vel + 3 * i);
      fputc('\n', f);
    }
  }
  write_simulation(f, &m->sim);
  tsgo_write_yaml(f, m);
  return ferror(f) ? TSG_ERR_IO : TSG_OK;
}

static tsg_status io_fail(char *err, size_t err_size, const char *path, const char *what, int e) {
  if (err && err_size) snprintf(err, err_size, "%s: error: %s: %s", path, what, strerror(e));
  return TSG_ERR_IO;
}

tsg_status tsgi_model_save_yaml(const tsg_model *m, const tsgi_yaml_meta *meta, const char *path,
                                char *err, size_t err_size) {
  if (err && err_size) err[0] = 0;
  if (!m || !path || !path[0]) {
    if (err && err_size) snprintf(err, err_size, "tsg_model_save: no model or no path");
    return TSG_ERR_ARG;
  }
  size_t n = strlen(path);
  char *tmp = malloc(n + 16);
  if (!tmp) return TSG_ERR_NOMEM;
  snprintf(tmp, n + 16, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    tsg_status st = io_fail(err, err_size, path, "cannot create a temporary file", errno);
    free(tmp);
    return st;
  }
  /* mkstemp makes the file 0600; a model file is as readable as any other */
  struct stat sb;
  fchmod(fd, stat(path, &sb) == 0 ? (sb.st_mode & 07777) : 0644);
  FILE *f = fdopen(fd, "w");
  if (!f) {
    int e = errno;
    close(fd);
    unlink(tmp);
    free(tmp);
    return io_fail(err, err_size, path, "cannot write", e);
  }
  tsg_status st = tsgi_model_write_yaml(m, meta, f);
  int e = st ? EIO : 0;
  if (fflush(f) != 0 && !e) e = errno;
  if (!e && fsync(fd) != 0) e = errno;
  if (fclose(f) != 0 && !e) e = errno;
  if (!e && rename(tmp, path) != 0) e = errno;
  if (e) {
    unlink(tmp);
    free(tmp);
    return io_fail(err, err_size, path, "cannot write", e);
  }
  free(tmp);
  return TSG_OK;
}

tsg_status tsg_model_save(const tsg_model *model, const char *path, char *err, size_t err_size) {
  return tsgi_model_save_yaml(model, NULL, path, err, err_size);
}
