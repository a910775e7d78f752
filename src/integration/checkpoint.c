/* Checkpoints: tsg_sim_save() and tsg_sim_restore().
 *
 * A text file of exact hexadecimal floats:
 *   tsgflow-checkpoint/2
 *   fp NAME HASH        one line per field of the canonical model and of the options
 *   ny N / t T / counts / errors / root / l0 (rest lengths in force) / the state
 *   checksum HASH       FNV-1a 64 of every byte before this line
 *   end
 * Restoring parses and validates the whole file (every number finite and in range, the
 * time within the run, the fingerprint field by field, the checksum) before it changes
 * anything; a mismatch names the first field that differs. Saving writes a new file
 * beside the target (mkstemp: O_EXCL, never through a planted file), fsyncs it and
 * renames it over the target, which must be a regular file if it exists.
 *
 * To fingerprint a new model field, add one emit line to fp_model() (or to fp_options()
 * for an option that changes the computed steps). */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "integration/integrate_impl.h"

#define CKPT_MAGIC "tsgflow-checkpoint/2"
#define FNV_OFFSET 14695981039346656037ULL
#define FNV_PRIME 1099511628211ULL
#define FP_MAX 96

static uint64_t fnv(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t k = 0; k < n; k++)
    h = (h ^ b[k]) * FNV_PRIME;
  return h;
}

typedef struct {
  const char *name[FP_MAX];
  uint64_t hash[FP_MAX];
  int n;
} fp_list;

static void emit(fp_list *l, const char *name, const void *p, size_t bytes) {
  if (l->n < FP_MAX) {
    l->name[l->n] = name;
    l->hash[l->n++] = fnv(FNV_OFFSET, p, bytes);
  }
}
#define EMIT_D(l, name, p, n) emit(l, name, p, sizeof(double) * (size_t)(n))
#define EMIT_I(l, name, p, n) emit(l, name, p, sizeof(int) * (size_t)(n))

/* Strided fields of an array of structs, hashed field by field (no padding bytes). */
#define EMIT_FIELD(l, nm, arr, count, field)                                                       \
  do {                                                                                             \
    uint64_t h_ = FNV_OFFSET;                                                                      \
    for (int i_ = 0; i_ < (count); i_++)                                                           \
      h_ = fnv(h_, &(arr)[i_].field, sizeof(arr)[i_].field);                                       \
    if ((l)->n < FP_MAX) {                                                                         \
      (l)->name[(l)->n] = nm;                                                                      \
      (l)->hash[(l)->n++] = h_;                                                                    \
    }                                                                                              \
  } while (0)

static void fp_environment(const tsg_model *m, fp_list *l) {
  const tsg_ground_def *g = &m->ground;
  const tsg_fluid_def *fl = &m->fluid;
  EMIT_D(l, "gravity", m->gravity, 3);
  EMIT_I(l, "ground.enabled", &g->enabled, 1);
  EMIT_D(l, "ground.height", &g->height, 1);
  EMIT_D(l, "ground.stiffness", &g->stiffness, 1);
  EMIT_D(l, "ground.damping", &g->damping, 1);
  EMIT_I(l, "ground.clamp", &g->clamp, 1);
  EMIT_D(l, "ground.friction", &g->friction, 1);
  EMIT_D(l, "ground.slip_velocity", &g->slip_velocity, 1);
  EMIT_I(l, "fluid.enabled", &fl->enabled, 1);
  EMIT_D(l, "fluid.density", &fl->density, 1);
  EMIT_D(l, "fluid.viscosity", &fl->viscosity, 1);
  EMIT_D(l, "fluid.velocity", fl->velocity, 3);
  EMIT_D(l, "fluid.c_tangential", &fl->c_tangential, 1);
  EMIT_D(l, "fluid.c_pressure", &fl->c_pressure, 1);
  EMIT_D(l, "fluid.c_added_mass", &fl->c_added_mass, 1);
  EMIT_D(l, "fluid.c_coupling", &fl->c_coupling, 1);
  EMIT_I(l, "fluid.buoyancy", &fl->buoyancy, 1);
  EMIT_I(l, "fluid.strip", &fl->strip, 1);
  int flow = (int)fl->flow;
  EMIT_I(l, "fluid.flow", &flow, 1);
  EMIT_D(l, "fluid.shear_z0", &fl->shear_z0, 1);
  EMIT_D(l, "fluid.shear_height", &fl->shear_height, 1);
  EMIT_D(l, "fluid.wave_height", &fl->wave_height, 1);
  EMIT_D(l, "fluid.wave_period", &fl->wave_period, 1);
  EMIT_D(l, "fluid.wave_depth_z0", &fl->wave_depth_z0, 1);
  int amm = (int)fl->added_mass_model;
  EMIT_I(l, "fluid.added_mass_model", &amm, 1);
  EMIT_I(l, "fluid.has_surface", &fl->has_surface, 1);
  EMIT_D(l, "fluid.surface", &fl->surface, 1);
}

/* Every field of the finalised model that changes the dynamics. */
static void fp_model(const tsg_model *m, fp_list *l) {
  int sizes[5] = {m->n_nodes, m->nb, m->ns, m->np, m->nr};
  EMIT_I(l, "sizes", sizes, 5);
  EMIT_D(l, "nodes", m->node_xyz, 3 * m->n_nodes);
  EMIT_D(l, "initial_velocities", m->node_vel, 3 * m->n_nodes);
  EMIT_FIELD(l, "bars.nodes", m->bars, m->n_bars, nodes);
  EMIT_D(l, "bars.mass", m->mb, m->nb);
  EMIT_D(l, "bars.diameter", m->dia, m->nb);
  EMIT_D(l, "bars.added_mass", m->mA, m->nb);
  EMIT_D(l, "masses.at_nodal_points", m->end_mass, m->nn);
  EMIT_D(l, "masses.sphere_diameter", m->end_sphere, m->nn);
  EMIT_I(l, "strings.nodes", m->s_node, 2 * m->ns);
  EMIT_D(l, "strings.stiffness", m->s_k, m->ns);
  EMIT_D(l, "strings.damping", m->s_mu, m->ns);
  EMIT_D(l, "strings.rest_length", m->s_l0, m->ns);
  EMIT_D(l, "strings.strain_limit", m->s_strain_limit, m->ns);
  EMIT_FIELD(l, "strings.diameter", m->strings, m->n_strings, diameter);
  EMIT_FIELD(l, "constraints.plus", m->prow, m->np, plus);
  EMIT_FIELD(l, "constraints.minus", m->prow, m->np, minus);
  EMIT_FIELD(l, "constraints.value", m->prow, m->np, d);
  EMIT_FIELD(l, "friction.bars", m->fric, m->nfric, bar_a);
  EMIT_FIELD(l, "friction.other", m->fric, m->nfric, bar_b);
  EMIT_FIELD(l, "friction.eta", m->fric, m->nfric, eta);
  EMIT_D(l, "loads", m->w, m->ncoord);
  fp_environment(m, l);
}

/* Options that change the steps computed (t_end and max_steps do not). */
static void fp_options(const tsg_sim_options *o, fp_list *l) {
  int e[3] = {(int)o->method, (int)o->solver, o->project};
  emit(l, "simulation.method", &e[0], sizeof e[0]);
  emit(l, "simulation.solver", &e[1], sizeof e[1]);
  emit(l, "simulation.project", &e[2], sizeof e[2]);
  EMIT_D(l, "simulation.rtol", &o->rtol, 1);
  EMIT_D(l, "simulation.atol", &o->atol, 1);
  EMIT_D(l, "simulation.min_step", &o->min_step, 1);
  EMIT_D(l, "simulation.max_drift", &o->max_drift, 1);
  EMIT_D(l, "simulation.fixed_step", &o->fixed_step, 1);
}

static void fingerprint(const tsg_sim *s, fp_list *l) {
  l->n = 0;
  fp_model(s->m, l);
  fp_options(&s->o, l);
}

/* ---- save ------------------------------------------------------------------------ */

/* The whole text in memory, so that the checksum covers exactly what is written. */
typedef struct {
  char *p;
  size_t n, cap;
  int bad;
} buf;

static void bprintf(buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void bprintf(buf *b, const char *fmt, ...) {
  if (b->bad) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b->p + b->n, b->cap - b->n, fmt, ap);
    va_end(ap);
    if (k < 0) {
      b->bad = 1;
      return;
    }
    if ((size_t)k < b->cap - b->n) {
      b->n += (size_t)k;
      return;
    }
    size_t cap = 2 * b->cap + (size_t)k + 64;
    char *q = realloc(b->p, cap);
    if (!q) {
      b->bad = 1;
      return;
    }
    b->p = q;
    b->cap = cap;
  }
}

static void write_text(tsg_sim *s, buf *b) {
  fp_list l;
  fingerprint(s, &l);
  bprintf(b, "%s\n", CKPT_MAGIC);
  for (int i = 0; i < l.n; i++)
    bprintf(b, "fp %s %016" PRIx64 "\n", l.name[i], l.hash[i]);
  bprintf(b, "ny %d\nt %a\n", s->ny, s->t);
  tsg_stats st;
  tsg_sim_get_stats(s, &st); /* the integrator's counters, up to date */
  bprintf(b, "counts %ld %ld %ld %ld %ld\n", st.steps, s->rhs_evals, st.failed_steps,
          s->fixed_steps, s->events);
  bprintf(b, "errors %a %a %a\nroot %d\n", s->max_bar_err, s->max_con_err, s->first_contact,
          s->root_active);
  bprintf(b, "l0 %d\n", s->m->ns);
  for (int k = 0; k < s->m->ns; k++)
    bprintf(b, "%a\n", s->l0[k]);
  const double *y = N_VGetArrayPointer(s->yout);
  for (int k = 0; k < s->ny; k++)
    bprintf(b, "%a\n", y[k]);
  if (!b->bad) bprintf(b, "checksum %016" PRIx64 "\nend\n", fnv(FNV_OFFSET, b->p, b->n));
}

static int write_all(int fd, const char *p, size_t n) {
  while (n > 0) {
    ssize_t k = write(fd, p, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    p += k;
    n -= (size_t)k;
  }
  return 0;
}

/* Directory of path (for fsync after rename); "." if none. */
static void dir_of(const char *path, char *dir, size_t n) {
  const char *slash = strrchr(path, '/');
  if (!slash)
    snprintf(dir, n, ".");
  else if (slash == path)
    snprintf(dir, n, "/");
  else
    snprintf(dir, n, "%.*s", (int)(slash - path), path);
}

static tsg_status save_file(tsg_sim *s, const char *path, const buf *b) {
  struct stat st;
  if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
    tsgi_sim_fail(s, "refusing to write checkpoint %s: it exists and is not a regular file", path);
    return TSG_ERR_IO;
  }
  size_t len = strlen(path);
  char *tmp = malloc(len + 16);
  if (!tmp) return TSG_ERR_NOMEM;
  snprintf(tmp, len + 16, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(tmp); /* O_CREAT | O_EXCL: never an existing file or a planted link */
  if (fd < 0) {
    tsgi_sim_fail(s, "cannot write checkpoint %s: %s", path, strerror(errno));
    free(tmp);
    return TSG_ERR_IO;
  }
  int bad = write_all(fd, b->p, b->n) != 0;
  bad |= fsync(fd) != 0;
  bad |= close(fd) != 0;
  if (bad || rename(tmp, path)) {
    int e = errno;
    unlink(tmp);
    free(tmp);
    tsgi_sim_fail(s, "cannot write checkpoint %s: %s", path, strerror(e));
    return TSG_ERR_IO;
  }
  free(tmp);
  char dir[4096];
  dir_of(path, dir, sizeof dir);
  int dfd = open(dir, O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    (void)fsync(dfd); /* the rename itself durable; not all file systems allow it */
    close(dfd);
  }
  return TSG_OK;
}

tsg_status tsg_sim_save(tsg_sim *s, const char *path) {
  if (!s || !path || !path[0]) return TSG_ERR_ARG;
  if (s->busy) return TSG_ERR_STATE;
  buf b = {malloc(4096), 0, 4096, 0};
  if (!b.p) return TSG_ERR_NOMEM;
  write_text(s, &b);
  tsg_status st = b.bad ? TSG_ERR_NOMEM : save_file(s, path, &b);
  free(b.p);
  if (st) return st;
  /* restart from exactly what was saved, so that a resumed run takes the same steps */
  N_VScale(1.0, s->yout, s->y);
  s->tn = s->t;
  return tsgi_sim_restart(s, s->t);
}

/* ---- restore --------------------------------------------------------------------- */

typedef struct {
  char *p;   /* the file's text, NUL-terminated */
  char *cur; /* next line */
  int line;  /* number of the line last read */
  const char *path;
  char msg[400];
} reader;

static char *next_line(reader *r) {
  if (!*r->cur) return NULL;
  char *l = r->cur, *nl = strchr(l, '\n');
  if (nl) {
    *nl = 0;
    r->cur = nl + 1;
  } else {
    r->cur = l + strlen(l);
  }
  r->line++;
  return l;
}

static int bad(reader *r, const char *what) {
  snprintf(r->msg, sizeof r->msg, "checkpoint %s:%d: %s", r->path, r->line, what);
  return -1;
}

/* One hexadecimal (or decimal) double filling a whole line after an optional key. */
static int read_double(reader *r, const char *key, double *v) {
  char *l = next_line(r);
  if (!l) return bad(r, "the file ends early");
  size_t kl = strlen(key);
  if (kl && (strncmp(l, key, kl) || l[kl] != ' ')) return bad(r, "unexpected line");
  char *end;
  errno = 0;
  *v = strtod(l + (kl ? kl + 1 : 0), &end);
  if (end == l + (kl ? kl + 1 : 0) || *end) return bad(r, "not a number");
  if (!isfinite(*v)) return bad(r, "a value is not finite");
  return 0;
}

static int read_longs(reader *r, const char *key, long *v, int n) {
  char *l = next_line(r);
  size_t kl = strlen(key);
  if (!l || strncmp(l, key, kl) || l[kl] != ' ') return bad(r, "unexpected line");
  char *p = l + kl, *end;
  for (int i = 0; i < n; i++) {
    errno = 0;
    v[i] = strtol(p, &end, 10);
    if (end == p || errno || v[i] < 0) return bad(r, "a count is not a non-negative integer");
    p = end;
  }
  if (*p) return bad(r, "unexpected text at the end of the line");
  return 0;
}

static int read_doubles_line(reader *r, const char *key, double *v, int n) {
  char *l = next_line(r);
  size_t kl = strlen(key);
  if (!l || strncmp(l, key, kl) || l[kl] != ' ') return bad(r, "unexpected line");
  char *p = l + kl, *end;
  for (int i = 0; i < n; i++) {
    v[i] = strtod(p, &end);
    if (end == p) return bad(r, "not a number");
    if (!isfinite(v[i])) return bad(r, "a value is not finite");
    p = end;
  }
  if (*p) return bad(r, "unexpected text at the end of the line");
  return 0;
}

/* What a checkpoint holds, parsed and validated before the simulation is touched. */
typedef struct {
  double t, errs[3];
  long counts[5], root;
  double *l0, *y;
} ckpt;

static int check_fingerprint(reader *r, const tsg_sim *s) {
  fp_list l;
  fingerprint(s, &l);
  for (int i = 0; i < l.n; i++) {
    char *line = next_line(r), want[160];
    if (!line) return bad(r, "the file ends early");
    snprintf(want, sizeof want, "fp %s %016" PRIx64, l.name[i], l.hash[i]);
    if (strcmp(line, want)) {
      char pre[120];
      snprintf(pre, sizeof pre, "fp %s ", l.name[i]);
      snprintf(r->msg, sizeof r->msg,
               "checkpoint %s:%d: written for another model or other options: %s differs", r->path,
               r->line,
               strncmp(line, pre, strlen(pre)) ? (strncmp(line, "fp ", 3) ? "the format" : line + 3)
                                               : l.name[i]);
      return -1;
    }
  }
  return 0;
}

static int parse_body(reader *r, const tsg_sim *s, ckpt *c) {
  char *l = next_line(r);
  if (!l || strcmp(l, CKPT_MAGIC)) return bad(r, "not a tsgflow checkpoint (" CKPT_MAGIC ")");
  if (check_fingerprint(r, s)) return -1;
  long ny;
  if (read_longs(r, "ny", &ny, 1)) return -1;
  if (ny != s->ny) return bad(r, "the state has another size than this model's");
  if (read_double(r, "t", &c->t)) return -1;
  if (!(c->t >= 0 && c->t <= s->o.t_end * (1 + 1e-12)))
    return bad(r, "the time is outside the run [0, t_end]");
  if (read_longs(r, "counts", c->counts, 5)) return -1;
  if (c->counts[3] > c->counts[0]) return bad(r, "more fixed steps than steps");
  if (read_doubles_line(r, "errors", c->errs, 3)) return -1;
  if (!(c->errs[0] >= 0 && c->errs[1] >= 0)) return bad(r, "a recorded drift is negative");
  if (!(c->errs[2] == -1 || (c->errs[2] >= 0 && c->errs[2] <= c->t)))
    return bad(r, "the first ground contact is not -1 or within [0, t]");
  if (read_longs(r, "root", &c->root, 1)) return -1;
  if (c->root > 1) return bad(r, "root must be 0 or 1");
  long ns;
  if (read_longs(r, "l0", &ns, 1)) return -1;
  if (ns != s->m->ns) return bad(r, "another number of strings than this model's");
  for (int k = 0; k < s->m->ns; k++) {
    if (read_double(r, "", &c->l0[k])) return -1;
    if (!(c->l0[k] > 0)) return bad(r, "a rest length is not > 0");
  }
  for (int k = 0; k < s->ny; k++)
    if (read_double(r, "", &c->y[k])) return -1;
  return 0;
}

/* The checksum line (FNV-1a 64 of every byte before it), then "end" and nothing else.
 * locate_sum() cuts the text there so that only what the checksum covers is parsed;
 * verify_sum() compares after the fields were validated (better messages first). */
static int locate_sum(reader *r, size_t len, uint64_t *want, uint64_t *got) {
  char *cs = NULL;
  for (char *p = strstr(r->p, "\nchecksum "); p; p = strstr(p + 1, "\nchecksum "))
    cs = p + 1;
  if (!cs) return bad(r, "no checksum line (damaged or truncated)");
  char tail[8];
  int k = 0;
  if (sscanf(cs, "checksum %16" SCNx64 "\n%7s%n", got, tail, &k) != 2 || strcmp(tail, "end") ||
      (size_t)(cs - r->p) + (size_t)k + 1 != len || r->p[len - 1] != '\n')
    return bad(r, "the checksum line or the end is damaged");
  *want = fnv(FNV_OFFSET, r->p, (size_t)(cs - r->p)); /* before parsing cuts the lines */
  *cs = 0;
  return 0;
}

static int verify_sum(reader *r, uint64_t want, uint64_t got) {
  if (got == want) return 0;
  snprintf(r->msg, sizeof r->msg, "checkpoint %s: checksum mismatch: the file is damaged", r->path);
  return -1;
}

static char *slurp(const char *path, size_t limit, size_t *len, int *io, char *msg, size_t n) {
  int fd = open(path, O_RDONLY | O_NOFOLLOW | O_NONBLOCK);
  struct stat st;
  *io = fd < 0;
  if (fd < 0 || fstat(fd, &st) || !S_ISREG(st.st_mode)) {
    snprintf(msg, n, "cannot read checkpoint %s: %s", path,
             fd < 0 ? strerror(errno) : "not a regular file");
    if (fd >= 0) close(fd);
    return NULL;
  }
  if ((size_t)st.st_size > limit) {
    snprintf(msg, n, "checkpoint %s: %lld bytes, far more than a checkpoint of this model", path,
             (long long)st.st_size);
    close(fd);
    return NULL;
  }
  char *p = malloc((size_t)st.st_size + 1);
  size_t got = 0;
  while (p && got < (size_t)st.st_size) {
    ssize_t k = read(fd, p + got, (size_t)st.st_size - got);
    if (k <= 0) break;
    got += (size_t)k;
  }
  close(fd);
  if (!p || got != (size_t)st.st_size) {
    snprintf(msg, n, "cannot read checkpoint %s", path);
    free(p);
    return NULL;
  }
  p[got] = 0;
  if (strlen(p) != got) {
    snprintf(msg, n, "checkpoint %s: contains a NUL byte (damaged)", path);
    free(p);
    return NULL;
  }
  *len = got;
  return p;
}

static void apply(tsg_sim *s, const ckpt *c) {
  memcpy(N_VGetArrayPointer(s->y), c->y, sizeof(double) * (size_t)s->ny);
  memcpy(s->l0, c->l0, sizeof(double) * (size_t)s->m->ns);
  s->t = s->tn = c->t;
  N_VScale(1.0, s->y, s->yout);
  s->rhs_evals = c->counts[1];
  s->fixed_steps = c->counts[3];
  s->events = c->counts[4];
  s->max_bar_err = c->errs[0];
  s->max_con_err = c->errs[1];
  s->first_contact = c->errs[2];
  s->failed_status = TSG_OK;
  s->rhs_status = TSG_OK;
  s->ctrl_status = 0;
  atomic_store(&s->interrupt, 0);
  s->project_pending = 0;
  s->root_active = (int)c->root;
}

tsg_status tsg_sim_restore(tsg_sim *s, const char *path) {
  if (!s || !path) return TSG_ERR_ARG;
  if (s->busy) return TSG_ERR_STATE;
  size_t limit = (size_t)(s->ny + s->m->ns) * 32 + FP_MAX * 64 + 4096, len = 0;
  reader r = {0};
  r.path = path;
  int io = 0;
  r.p = slurp(path, 2 * limit, &len, &io, r.msg, sizeof r.msg);
  if (!r.p) {
    tsgi_sim_fail(s, "%s", r.msg);
    return io ? TSG_ERR_IO : TSG_ERR_INPUT;
  }
  r.cur = r.p;
  ckpt c = {0};
  c.l0 = malloc(sizeof(double) * ((size_t)s->m->ns + 1));
  c.y = malloc(sizeof(double) * (size_t)s->ny);
  int rc = !c.l0 || !c.y ? (snprintf(r.msg, sizeof r.msg, "out of memory"), -2) : 0;
  uint64_t want = 0, sum = 0;
  if (!rc) rc = locate_sum(&r, len, &want, &sum);
  if (!rc) rc = parse_body(&r, s, &c);
  if (!rc && *r.cur) rc = bad(&r, "unexpected text before the checksum");
  if (!rc) rc = verify_sum(&r, want, sum);
  if (!rc) {
    tsgi_expand(s->m, c.y, s->n, 0);
    int w;
    /* the saved state may be an interpolated output state a little beyond max_drift (the
       steps are what the limit holds); the run recorded its largest drift, errs[0] */
    const double drift_limit = fmax(s->o.max_drift, c.errs[0]) * (1 + 1e-9);
    if (tsgi_bar_drift(s->m, s->n, &w) > drift_limit)
      rc = bad(&r, "the saved positions do not keep the bar lengths");
  }
  free(r.p);
  if (rc) {
    tsgi_sim_fail(s, "%s", r.msg);
    free(c.l0);
    free(c.y);
    return rc == -2 ? TSG_ERR_NOMEM : TSG_ERR_INPUT;
  }
  apply(s, &c);
  free(c.l0);
  free(c.y);
  tsgi_sim_set_output(s, s->t);
  tsg_status st = tsgi_sim_restart(s, s->t);
  s->steps = c.counts[0]; /* the fresh integrator counts from zero; steps include fixed ones */
  s->steps_base = c.counts[0] - c.counts[3];
  s->failed_base = s->failed = c.counts[2];
  s->ev_strings_off = tsgi_event_storm(s, s->steps); /* from the saved counters */
  return st;
}
