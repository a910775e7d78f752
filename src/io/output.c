/* trajectory.csv and summary.json writers, and the method/solver name tables. */
#include "io/output.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const struct {
  tsg_solver s;
  const char *name;
} solver_names[] = {{TSG_SOLVER_AUTO, "auto"},
                    {TSG_SOLVER_LU, "lu"},
                    {TSG_SOLVER_PI, "pi"},
                    {TSG_SOLVER_SPARSE, "sparse"}};

/* Method names: the one table of src/core/names.c. */
const char *tsgi_method_name(tsg_method m) {
  const char *name = tsg_method_name(m);
  return name ? name : "?";
}

const char *tsgi_solver_name(tsg_solver s) {
  for (size_t i = 0; i < sizeof solver_names / sizeof solver_names[0]; i++)
    if (solver_names[i].s == s) return solver_names[i].name;
  return "?";
}

int tsgi_method_parse(const char *name, tsg_method *out) {
  return tsg_method_from_name(name, out) ? -1 : 0;
}

int tsgi_solver_parse(const char *name, tsg_solver *out) {
  for (size_t i = 0; i < sizeof solver_names / sizeof solver_names[0]; i++)
    if (!strcmp(solver_names[i].name, name)) {
      *out = solver_names[i].s;
      return 0;
    }
  return -1;
}

void tsgi_csv_header(FILE *f, int nodes) {
  fputs("t", f);
  for (int i = 1; i <= nodes; i++)
    fprintf(f, ",n%d_x,n%d_y,n%d_z", i, i, i);
  for (int i = 1; i <= nodes; i++)
    fprintf(f, ",n%d_vx,n%d_vy,n%d_vz", i, i, i);
  fputc('\n', f);
}

void tsgi_csv_row(FILE *f, double t, int nodes, const double *xyz, const double *vel) {
  fprintf(f, "%.17g", t);
  for (int k = 0; k < 3 * nodes; k++)
    fprintf(f, ",%.17g", xyz[k]);
  for (int k = 0; k < 3 * nodes; k++)
    fprintf(f, ",%.17g", vel[k]);
  fputc('\n', f);
}

/* ---- one write-fsync-rename helper ------------------------------------------------- */

/* A new temporary file beside @p path: ".BASE.PID.N.tmp", created exclusively and never
   through a symbolic link. Returns its descriptor and fills @p tmp, or -1 with errno. */
static int create_temp(const char *path, char *tmp, size_t size) {
  const char *slash = strrchr(path, '/');
  int dlen = slash ? (int)(slash - path + 1) : 0;
  const char *base = slash ? slash + 1 : path;
  static unsigned serial;
  for (int tries = 0; tries < 100; tries++) {
    int n = snprintf(tmp, size, "%.*s.%s.%ld.%u.tmp", dlen, path, base, (long)getpid(), serial++);
    if (n < 0 || (size_t)n >= size) {
      errno = ENAMETOOLONG;
      return -1;
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  return -1;
}

/* fsync the directory holding @p path, so that a rename survives a crash */
static void sync_dir(const char *path) {
  const char *slash = strrchr(path, '/');
  char *dir = slash ? strndup(path, (size_t)(slash - path) + 1) : strdup(".");
  if (!dir) return;
  int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)fsync(fd);
    close(fd);
  }
  free(dir);
}

int tsgi_write_atomic(const char *path, int (*fill)(FILE *f, void *ctx), void *ctx) {
  size_t size = strlen(path) + 64;
  char *tmp = malloc(size);
  if (!tmp) return ENOMEM;
  int fd = create_temp(path, tmp, size);
  if (fd < 0) {
    int e = errno;
    free(tmp);
    return e;
  }
  FILE *f = fdopen(fd, "w");
  if (!f) {
    int e = errno;
    close(fd);
    unlink(tmp);
    free(tmp);
    return e;
  }
  errno = 0;
  int e = fill(f, ctx) ? (errno ? errno : EIO) : 0;
  if (!e && (fflush(f) || ferror(f))) e = errno ? errno : EIO;
  if (!e && fsync(fd)) e = errno;
  if (fclose(f) && !e) e = errno ? errno : EIO;
  if (!e && rename(tmp, path)) e = errno;
  if (e)
    unlink(tmp);
  else
    sync_dir(path);
  free(tmp);
  return e;
}

/* JSON number, or null for non-finite values. */
static void jnum(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs("null", f);
}

void tsgi_json_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

static void jenergy(FILE *f, const char *key, const tsg_energy *e) {
  const struct {
    const char *name;
    double v;
  } items[] = {{"kinetic", e->kinetic},
               {"strings", e->strings},
               {"gravity", e->gravity},
               {"ground", e->ground},
               {"loads", e->loads},
               {"total", e->total},
               {"work_damping", e->work_damping},
               {"work_fluid", e->work_fluid},
               {"work_ground", e->work_ground},
               {"work_friction", e->work_friction},
               {"work_fluid_dissipation", e->work_fluid_dissipation}, /* H4, issue #10 §6 */
               {"work_fluid_exchange", e->work_fluid_exchange},
               {"fluid_kinetic", e->fluid_kinetic}};
  fprintf(f, "  \"%s\": {", key);
  for (size_t k = 0; k < sizeof items / sizeof items[0]; k++) {
    fprintf(f, "%s\"%s\": ", k ? ", " : "", items[k].name);
    jnum(f, items[k].v);
  }
  fputs("},\n", f);
}

static void jints(FILE *f, const int *v, int n) {
  fputc('[', f);
  for (int i = 0; i < n; i++)
    fprintf(f, "%s%d", i ? ", " : "", v[i]);
  fputc(']', f);
}

static int summary_fill(FILE *f, void *ctx) {
  const tsgi_summary *s = ctx;
  const tsg_energy *e0 = &s->e0, *e1 = &s->e1;
  double works = e1->work_damping + e1->work_fluid + e1->work_ground + e1->work_friction;
  fputs("{\n  \"format\": \"tsgflow-summary/1\",\n  \"status\": ", f);
  tsgi_json_string(f, s->status);
  fputs(",\n  \"reason\": ", f);
  if (s->reason)
    tsgi_json_string(f, s->reason);
  else
    fputs("null", f);
  fputs(",\n  \"model\": ", f);
  tsgi_json_string(f, s->model);
  fputs(",\n  \"overrides\": [", f); /* --set PATH=VALUE, in order (H8) */
  for (int i = 0; i < s->n_overrides; i++) {
    fputs(i ? ", " : "", f);
    tsgi_json_string(f, s->overrides[i]);
  }
  fputs("]", f);
  if (s->model_hash) {
    fputs(",\n  \"model_hash\": ", f);
    tsgi_json_string(f, s->model_hash);
  }
  fprintf(f, ",\n  \"version\": \"%s\",\n  \"method\": ", tsg_version());
  tsgi_json_string(f, s->method);
  fputs(",\n  \"solver\": ", f);
  tsgi_json_string(f, s->solver);
  fputs(",\n  \"rtol\": ", f);
  jnum(f, s->options.rtol);
  fputs(",\n  \"atol\": ", f);
  jnum(f, s->options.atol);
  fputs(",\n  \"output_dt\": ", f);
  jnum(f, s->options.output_dt);
  fputs(",\n  \"t_end\": ", f);
  jnum(f, s->options.t_end);
  fputs(",\n  \"t_reached\": ", f);
  jnum(f, s->t_reached);
  fprintf(f, ",\n  \"rows\": %d", s->rows);
  fprintf(f, ",\n  \"nodes\": %d,\n  \"bars\": %d,\n  \"strings\": %d,\n  \"dof\": %d",
          s->info.nodes, s->info.bars, s->info.strings, s->info.dof);
  fprintf(f, ",\n  \"steps\": %ld,\n  \"rhs_evals\": %ld,\n  \"failed_steps\": %ld", s->stats.steps,
          s->stats.rhs_evals, s->stats.failed_steps);
  fprintf(f, ",\n  \"events\": %ld,\n  \"storm_steps\": %ld", s->stats.events,
          s->stats.storm_steps);
  fputs(",\n  \"wall_seconds\": ", f);
  jnum(f, s->wall_seconds);
  fputs(",\n  \"max_bar_length_error\": ", f);
  jnum(f, s->stats.max_bar_length_error);
  fputs(",\n  \"max_constraint_error\": ", f);
  jnum(f, s->stats.max_constraint_error);
  fputs(",\n  \"first_ground_contact\": ", f);
  if (s->stats.first_ground_contact >= 0)
    jnum(f, s->stats.first_ground_contact);
  else
    fputs("null", f);
  fputs(",\n  \"initial_energy\": ", f);
  jnum(f, e0->total);
  fputs(",\n  \"final_energy\": ", f);
  jnum(f, e1->total);
  fputs(",\n  \"energy_balance_error\": ", f);
  jnum(f, e1->total - e0->total - works);
  fputs(",\n  \"slack_strings_at_end\": ", f);
  jints(f, s->slack, s->n_slack);
  fputs(",\n  \"strings_ever_slack\": ", f);
  jints(f, s->ever_slack, s->n_ever_slack);
  fputs(",\n", f);
  jenergy(f, "energy_initial", e0);
  jenergy(f, "energy_final", e1);
  if (s->output_format) {
    fprintf(f, "  \"output\": {\"format\": \"%s\", \"quantities\": [", s->output_format);
    for (int k = 0; k < s->n_output_q; k++)
      fprintf(f, "%s\"%s\"", k ? ", " : "", s->output_q[k]);
    fprintf(f, "], \"vtk\": %s},\n", s->output_vtk ? "true" : "false");
  }
  fputs("  \"units\": {\"time\": \"s\", \"length\": \"m\", \"energy\": \"J\"}\n}\n", f);
  return ferror(f) ? -1 : 0;
}

/* Rewrite @p path in place, within its present size (padded with spaces): when the disk
   is full a new file cannot be written, but the blocks of the old one are there. */
static int rewrite_in_place(const char *path, int (*fill)(FILE *, void *), void *ctx) {
  char *mem = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&mem, &n);
  if (!m) return -1;
  int bad = fill(m, ctx);
  bad |= fclose(m);
  int fd = bad ? -1 : open(path, O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
  struct stat sb;
  if (fd < 0 || fstat(fd, &sb) || !S_ISREG(sb.st_mode) || (size_t)sb.st_size < n) bad = 1;
  if (!bad) {
    char *pad = malloc((size_t)sb.st_size);
    bad = !pad;
    if (pad) {
      memset(pad, ' ', (size_t)sb.st_size);
      memcpy(pad, mem, n);
      pad[sb.st_size - 1] = '\n';
      bad = pwrite(fd, pad, (size_t)sb.st_size, 0) != (ssize_t)sb.st_size || fsync(fd);
      free(pad);
    }
  }
  if (fd >= 0) close(fd);
  free(mem);
  return bad ? -1 : 0;
}

int tsgi_summary_write(const char *path, const tsgi_summary *s) {
  int e = tsgi_write_atomic(path, summary_fill, (void *)s);
  if (e == ENOSPC || e == EFBIG || e == EDQUOT)
    return rewrite_in_place(path, summary_fill, (void *)s);
  return e ? -1 : 0;
}

/* fill, then pad with spaces to at least `reserve` bytes (trailing white space is valid
   JSON): the room a later rewrite_in_place() may use */
typedef struct {
  int (*fill)(FILE *, void *);
  void *ctx;
  long reserve;
} reserve_ctx;

static int reserve_fill(FILE *f, void *ctx) {
  const reserve_ctx *r = ctx;
  if (r->fill(f, r->ctx)) return -1;
  for (long k = ftell(f); k >= 0 && k < r->reserve - 1; k++)
    fputc(' ', f);
  fputc('\n', f);
  return ferror(f) ? -1 : 0;
}

int tsgi_write_reserved(const char *path, int (*fill)(FILE *f, void *ctx), void *ctx,
                        long reserve) {
  reserve_ctx r = {fill, ctx, reserve};
  return tsgi_write_atomic(path, reserve_fill, &r);
}
