/* tsgflow sweep SWEEP.yaml -o DIR [-j N]: one `tsgflow run` per case of a parameter sweep
 * (format tsgflow-sweep/1, docs/sweeps.md), in local worker processes or, started under
 * mpirun, spread over the MPI ranks by the helper tsgflow-mpi (this file compiled with
 * TSG_SWEEP_MPI). Each case runs as a child process `tsgflow run MODEL -o DIR/cases/NNNN
 * --set ...`, so that a case that fails or crashes never takes the sweep down; its exit
 * status goes to DIR/cases/NNNN/exit_status once it has finished, which is what a rerun
 * skips. DIR/sweep.csv is rewritten (atomically) after every finished case. */
#include <errno.h>
#include <fcntl.h>
#include <libfyaml.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef TSG_SWEEP_MPI
#include <mpi.h>
#endif

#include "tsgflow.h"

#define SW_MAX_PARAMS 32

typedef struct {
  char *path;  /* the --set path, as written */
  int n;       /* its values */
  char **vals; /* each as YAML flow text */
} sw_param;

typedef struct {
  const char *file;       /* the sweep file */
  char model[PATH_MAX];   /* the base model, relative to the sweep file */
  const char *out;        /* DIR */
  char run_bin[PATH_MAX]; /* the tsgflow executable that runs a case */
  int grid;
  sw_param p[SW_MAX_PARAMS];
  int np;
  char **sim; /* "simulation.KEY=VALUE" for every case */
  int nsim;
  long ncases;
} sweep;

enum { SW_OK = 0, SW_USAGE = 2, SW_INTERNAL = 1 };

/* ---- reading the sweep file ------------------------------------------------------- */

static int sw_fail(const sweep *s, const char *what, const char *msg) {
  fprintf(stderr, "%s: error: %s%s%s\n", s->file, what ? what : "", what ? ": " : "", msg);
  return SW_USAGE;
}

static char *flow_text(struct fy_node *n) {
  return fy_emit_node_to_string(
      n, (enum fy_emitter_cfg_flags)(FYECF_MODE_FLOW_ONELINE | FYECF_NO_ENDING_NEWLINE));
}

static int scalar_is(struct fy_node *n, const char *s) {
  const char *t = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  return t && !strcmp(t, s);
}

/* parameters: {PATH: [v1, v2, ...], ...} */
static int read_params(sweep *s, struct fy_node *map) {
  if (!map || !fy_node_is_mapping(map) || fy_node_mapping_item_count(map) == 0)
    return sw_fail(s, "parameters", "must be a mapping of --set paths to lists of values");
  void *it = NULL;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(map, &it)) != NULL) {
    struct fy_node *k = fy_node_pair_key(pr), *v = fy_node_pair_value(pr);
    const char *key = k && fy_node_is_scalar(k) ? fy_node_get_scalar0(k) : NULL;
    if (!key) return sw_fail(s, "parameters", "keys must be --set paths such as fluid.velocity");
    if (s->np == SW_MAX_PARAMS) return sw_fail(s, "parameters", "more than 32 parameters");
    if (!v || !fy_node_is_sequence(v) || fy_node_sequence_item_count(v) == 0) {
      char m[512];
      snprintf(m, sizeof m, "'%s' must be a non-empty list of values", key);
      return sw_fail(s, "parameters", m);
    }
    sw_param *p = &s->p[s->np++];
    p->path = strdup(key);
    p->n = fy_node_sequence_item_count(v);
    p->vals = calloc((size_t)p->n, sizeof *p->vals);
    if (!p->path || !p->vals) return SW_INTERNAL;
    for (int i = 0; i < p->n; i++)
      if (!(p->vals[i] = flow_text(fy_node_sequence_get_by_index(v, i)))) return SW_INTERNAL;
  }
  return SW_OK;
}

/* simulation: {t_end: 2, ...} as simulation.KEY=VALUE overrides */
static int read_sim(sweep *s, struct fy_node *map) {
  if (!map) return SW_OK;
  if (!fy_node_is_mapping(map)) return sw_fail(s, "simulation", "must be a mapping {t_end: ...}");
  s->sim = calloc((size_t)fy_node_mapping_item_count(map) + 1, sizeof *s->sim);
  if (!s->sim) return SW_INTERNAL;
  void *it = NULL;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(map, &it)) != NULL) {
    const char *key = fy_node_get_scalar0(fy_node_pair_key(pr));
    char *val = flow_text(fy_node_pair_value(pr));
    size_t n = (key ? strlen(key) : 0) + (val ? strlen(val) : 0) + 16;
    char *ov = malloc(n);
    if (!key || !val || !ov) return free(val), free(ov), SW_INTERNAL;
    snprintf(ov, n, "simulation.%s=%s", key, val);
    free(val);
    s->sim[s->nsim++] = ov;
  }
  return SW_OK;
}

static int count_cases(sweep *s) {
  s->ncases = 1;
  for (int j = 0; j < s->np; j++) {
    if (s->grid) {
      s->ncases *= s->p[j].n;
      if (s->ncases > 1000000) return sw_fail(s, "parameters", "more than 1,000,000 cases");
    } else if (s->p[j].n != s->p[0].n) {
      char m[512];
      snprintf(m, sizeof m, "mode list zips the lists, but '%s' has %d values and '%s' has %d",
               s->p[0].path, s->p[0].n, s->p[j].path, s->p[j].n);
      return sw_fail(s, "parameters", m);
    }
  }
  if (!s->grid) s->ncases = s->p[0].n;
  return SW_OK;
}

static int read_body(sweep *s, struct fy_node *r) {
  static const char *const keys[] = {"format", "model", "mode", "parameters", "simulation"};
  void *it = NULL;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(r, &it)) != NULL) {
    const char *k = fy_node_get_scalar0(fy_node_pair_key(pr));
    int ok = 0;
    for (int i = 0; i < 5 && k; i++)
      ok |= !strcmp(k, keys[i]);
    if (!ok) {
      char m[256];
      snprintf(m, sizeof m,
               "unknown key '%s'; expected format, model, mode, parameters or "
               "simulation",
               k ? k : "?");
      return sw_fail(s, NULL, m);
    }
  }
  if (!scalar_is(fy_node_mapping_lookup_by_string(r, "format", FY_NT), "tsgflow-sweep/1"))
    return sw_fail(s, "format", "expected format: tsgflow-sweep/1");
  struct fy_node *model = fy_node_mapping_lookup_by_string(r, "model", FY_NT);
  const char *mp = model && fy_node_is_scalar(model) ? fy_node_get_scalar0(model) : NULL;
  if (!mp || !mp[0]) return sw_fail(s, "model", "missing: the base model file");
  const char *slash = strrchr(s->file, '/');
  if (mp[0] == '/' || !slash)
    snprintf(s->model, sizeof s->model, "%s", mp);
  else
    snprintf(s->model, sizeof s->model, "%.*s/%s", (int)(slash - s->file), s->file, mp);
  struct fy_node *mode = fy_node_mapping_lookup_by_string(r, "mode", FY_NT);
  s->grid = !mode || scalar_is(mode, "grid");
  if (mode && !s->grid && !scalar_is(mode, "list"))
    return sw_fail(s, "mode", "must be grid (every combination) or list (zipped)");
  int rc = read_params(s, fy_node_mapping_lookup_by_string(r, "parameters", FY_NT));
  if (!rc) rc = read_sim(s, fy_node_mapping_lookup_by_string(r, "simulation", FY_NT));
  return rc ? rc : count_cases(s);
}

static int read_sweep(sweep *s) {
  struct fy_parse_cfg cfg;
  memset(&cfg, 0, sizeof cfg);
  cfg.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2);
  struct fy_document *d = fy_document_build_from_file(&cfg, s->file);
  if (!d) return sw_fail(s, NULL, "cannot read it as YAML (missing, unreadable or bad syntax)");
  struct fy_node *r = fy_document_root(d);
  int rc = r && fy_node_is_mapping(r) ? read_body(s, r)
                                      : sw_fail(s, NULL, "the top level must be a mapping");
  fy_document_destroy(d);
  return rc;
}

/* ---- cases -------------------------------------------------------------------------- */

/* Value index of parameter j in case c: grid with the last parameter varying fastest. */
static int value_index(const sweep *s, long c, int j) {
  if (!s->grid) return (int)c;
  for (int k = s->np - 1; k > j; k--)
    c /= s->p[k].n;
  return (int)(c % s->p[j].n);
}

/* The case's overrides: the simulation block first, then the parameters. */
static char **case_overrides(const sweep *s, long c, int *n) {
  char **ov = calloc((size_t)(s->nsim + s->np) + 1, sizeof *ov);
  if (!ov) return NULL;
  *n = 0;
  for (int i = 0; i < s->nsim; i++)
    ov[(*n)++] = strdup(s->sim[i]);
  for (int j = 0; j < s->np; j++) {
    const char *v = s->p[j].vals[value_index(s, c, j)];
    size_t len = strlen(s->p[j].path) + strlen(v) + 2;
    if ((ov[*n] = malloc(len)) != NULL) snprintf(ov[*n], len, "%s=%s", s->p[j].path, v);
    (*n)++;
  }
  return ov;
}

static void free_list(char **l, int n) {
  for (int i = 0; l && i < n; i++)
    free(l[i]);
  free(l);
}

static void case_dir(const sweep *s, long c, char *buf, size_t size) {
  snprintf(buf, size, "%s/cases/%04ld", s->out, c);
}

static int mkdirs(const char *path) {
  char b[PATH_MAX];
  snprintf(b, sizeof b, "%s", path);
  for (char *p = b + 1; *p; p++)
    if (*p == '/') {
      *p = 0;
      if (mkdir(b, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(b, 0777) && errno != EEXIST ? -1 : 0;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, len = 0;
  char *b = malloc(cap);
  size_t k;
  while (b && (k = fread(b + len, 1, cap - len - 1, f)) > 0)
    if ((len += k) + 1 == cap) {
      char *nb = realloc(b, cap *= 2);
      if (!nb) free(b);
      b = nb;
    }
  fclose(f);
  if (b) b[len] = 0;
  return b;
}

/* case.txt: the case's overrides, one a line; a rerun checks it is the same case. */
static int check_case_file(const sweep *s, const char *dir, char **ov, int n) {
  char path[PATH_MAX + 32], want[65536] = "";
  snprintf(path, sizeof path, "%s/case.txt", dir);
  for (int i = 0; i < n; i++) {
    size_t k = strlen(want);
    snprintf(want + k, sizeof want - k, "%s\n", ov[i]);
  }
  char *have = slurp(path);
  if (have) {
    int same = !strcmp(have, want);
    free(have);
    if (!same) {
      fprintf(stderr, "%s: error: %s holds another case (the sweep file changed?); use a new -o\n",
              s->file, dir);
      return SW_USAGE;
    }
    return SW_OK;
  }
  FILE *f = fopen(path, "w");
  if (!f || fputs(want, f) < 0 || fclose(f)) return SW_INTERNAL;
  return SW_OK;
}

/* Start case c as a child process; its pid, or -1. */
static pid_t start_case(const sweep *s, long c) {
  char dir[PATH_MAX], log[PATH_MAX + 32];
  int n = 0;
  char **ov = case_overrides(s, c, &n);
  case_dir(s, c, dir, sizeof dir);
  if (!ov || mkdirs(dir) || check_case_file(s, dir, ov, n)) return free_list(ov, n), -1;
  const char **argv = calloc((size_t)(2 * n + 10), sizeof *argv);
  int a = 0;
  argv[a++] = s->run_bin, argv[a++] = "run", argv[a++] = s->model, argv[a++] = "-o";
  argv[a++] = dir, argv[a++] = "--quiet", argv[a++] = "--no-progress";
  for (int i = 0; i < n; i++)
    argv[a++] = "--set", argv[a++] = ov[i];
  snprintf(log, sizeof log, "%s/../%04ld.log", dir, c);
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    /* a case dies with its sweep (or rank): a rerun never races an orphan in its dir */
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    execv(s->run_bin, (char *const *)argv);
    _exit(127);
  }
  free(argv);
  free_list(ov, n);
  return pid;
}

/* The exit status recorded for a finished case, or -1 if it has not finished. */
static int case_done(const sweep *s, long c) {
  char dir[PATH_MAX], path[PATH_MAX + 16];
  case_dir(s, c, dir, sizeof dir);
  snprintf(path, sizeof path, "%s/exit_status", dir);
  FILE *f = fopen(path, "r");
  int code = -1;
  if (f && fscanf(f, "%d", &code) != 1) code = -1;
  if (f) fclose(f);
  return code;
}

/* Record a finished case (not one interrupted by a signal: a rerun repeats it). */
static void record_case(const sweep *s, long c, int wstatus) {
  char dir[PATH_MAX], path[PATH_MAX + 16], *sum;
  int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
  case_dir(s, c, dir, sizeof dir);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  if (WIFSIGNALED(wstatus) && (WTERMSIG(wstatus) == SIGINT || WTERMSIG(wstatus) == SIGTERM)) return;
  if (code == 3 && (sum = slurp(path)) != NULL) {
    int interrupted = strstr(sum, "\"status\": \"interrupted\"") != NULL;
    free(sum);
    if (interrupted) return;
  }
  snprintf(path, sizeof path, "%s/exit_status", dir);
  FILE *f = fopen(path, "w");
  if (f) fprintf(f, "%d\n", code), fclose(f);
}

/* ---- sweep.csv -------------------------------------------------------------------- */

static const char *const figures[] = {"t_end",
                                      "t_reached",
                                      "rows",
                                      "steps",
                                      "rhs_evals",
                                      "failed_steps",
                                      "max_bar_length_error",
                                      "max_constraint_error",
                                      "first_ground_contact",
                                      "initial_energy",
                                      "final_energy",
                                      "energy_balance_error"};
enum { N_FIGURES = sizeof figures / sizeof figures[0] };

/* The JSON text of a top-level number in summary.json ("" for null or absent). */
static void json_figure(const char *json, const char *key, FILE *out) {
  char pat[96];
  snprintf(pat, sizeof pat, "\"%s\": ", key);
  const char *p = json ? strstr(json, pat) : NULL;
  if (!p) return;
  p += strlen(pat);
  size_t n = strspn(p, "0123456789+-.eE");
  fwrite(p, 1, n, out);
}

/* Mean final position of all nodes from the last row of trajectory.csv. */
static int final_mean(const char *dir, double mean[3]) {
  char path[PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/trajectory.csv", dir);
  char *t = slurp(path);
  if (!t) return -1;
  char *end = t + strlen(t);
  while (end > t && (end[-1] == '\n' || end[-1] == '\r'))
    *--end = 0;
  char *last = strrchr(t, '\n'), *head = t;
  int nodes = 0, col = 0, ok = last != NULL;
  for (char *h = head; ok && *h && *h != '\n'; h++)
    if (*h == '_' && h[1] == 'x' && (h[2] == ',' || h[2] == '\n')) nodes++;
  mean[0] = mean[1] = mean[2] = 0;
  for (char *p = last ? last + 1 : t; ok && *p && col <= 3 * nodes; col++) {
    double v = strtod(p, &p);
    if (col >= 1) mean[(col - 1) % 3] += v / nodes;
    if (*p == ',') p++;
  }
  free(t);
  return ok && nodes > 0 && col > 3 * nodes ? 0 : -1;
}

static void csv_field(FILE *f, const char *v) {
  if (!strpbrk(v, ",\"\n")) {
    fputs(v, f);
    return;
  }
  fputc('"', f);
  for (; *v; v++) {
    if (*v == '"') fputc('"', f);
    fputc(*v, f);
  }
  fputc('"', f);
}

/* ok (exit 0), failed (3: the simulation failed), error (2: bad input), crashed (else) */
static const char *status_name(int code) {
  return code == 0 ? "ok" : code == 3 ? "failed" : code == 2 ? "error" : "crashed";
}

static void csv_row(FILE *f, const sweep *s, long c, int code) {
  char dir[PATH_MAX], path[PATH_MAX + 16];
  case_dir(s, c, dir, sizeof dir);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  char *sum = slurp(path);
  fprintf(f, "%ld,%s", c, status_name(code));
  for (int j = 0; j < s->np; j++) {
    fputc(',', f);
    csv_field(f, s->p[j].vals[value_index(s, c, j)]);
  }
  for (int k = 0; k < N_FIGURES; k++) {
    fputc(',', f);
    json_figure(sum, figures[k], f);
  }
  double m[3];
  if (final_mean(dir, m) == 0)
    fprintf(f, ",%.17g,%.17g,%.17g\n", m[0], m[1], m[2]);
  else
    fputs(",,,\n", f);
  free(sum);
}

/* Rewrite DIR/sweep.csv from every finished case, atomically. */
static int write_csv(const sweep *s) {
  char path[PATH_MAX], tmp[PATH_MAX + 16];
  snprintf(path, sizeof path, "%s/sweep.csv", s->out);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return -1;
  fputs("case,status", f);
  for (int j = 0; j < s->np; j++) {
    fputc(',', f);
    csv_field(f, s->p[j].path);
  }
  for (int k = 0; k < N_FIGURES; k++)
    fprintf(f, ",%s", figures[k]);
  fputs(",mean_x,mean_y,mean_z\n", f);
  for (long c = 0; c < s->ncases; c++) {
    int code = case_done(s, c);
    if (code >= 0) csv_row(f, s, c, code);
  }
  if (fclose(f)) return -1;
  return rename(tmp, path);
}

/* ---- local workers ------------------------------------------------------------------ */

static void finish(const sweep *s, long c, int wstatus, long *done) {
  record_case(s, c, wstatus);
  (*done)++;
  if (write_csv(s)) fprintf(stderr, "%s: error: cannot write sweep.csv\n", s->out);
}

static long next_pending(const sweep *s, long from) {
  while (from < s->ncases && case_done(s, from) >= 0)
    from++;
  return from;
}

static int run_local(const sweep *s, int jobs) {
  pid_t *pids = calloc((size_t)jobs, sizeof *pids);
  long *cases = calloc((size_t)jobs, sizeof *cases), next = next_pending(s, 0), done = 0;
  int running = 0, rc = SW_OK;
  if (!pids || !cases) return SW_INTERNAL;
  while (next < s->ncases || running > 0) {
    while (running < jobs && next < s->ncases) {
      pid_t p = start_case(s, next);
      if (p < 0) {
        rc = SW_USAGE;
        next = s->ncases;
        break;
      }
      for (int i = 0; i < jobs; i++)
        if (!pids[i]) {
          pids[i] = p, cases[i] = next;
          break;
        }
      running++;
      next = next_pending(s, next + 1);
    }
    int ws;
    pid_t p = wait(&ws);
    if (p < 0) break;
    for (int i = 0; i < jobs; i++)
      if (pids[i] == p) {
        finish(s, cases[i], ws, &done);
        pids[i] = 0;
        running--;
      }
  }
  free(pids);
  free(cases);
  return rc;
}

/* ---- MPI: rank 0 hands out cases one at a time (dynamic load balancing) --------------- */

#ifdef TSG_SWEEP_MPI
enum { TAG_READY = 1, TAG_CASE = 2 };

/* A worker: ask for a case (reporting the last one), run it, until told -1. */
static void mpi_worker(const sweep *s) {
  long msg[2] = {-1, 0}, c;
  for (;;) {
    MPI_Send(msg, 2, MPI_LONG, 0, TAG_READY, MPI_COMM_WORLD);
    MPI_Recv(&c, 1, MPI_LONG, 0, TAG_CASE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (c < 0) return;
    int ws = 0;
    pid_t p = start_case(s, c);
    if (p < 0 || waitpid(p, &ws, 0) < 0) ws = 1 << 8;
    msg[0] = c, msg[1] = ws;
  }
}

/* Rank 0: serve the workers and run cases itself in one local child. */
static int mpi_master(const sweep *s, int size) {
  long next = next_pending(s, 0), own = -1, done = 0;
  pid_t own_pid = 0;
  int stopped = 0;
  while (stopped < size - 1 || own_pid) {
    int flag = 0, busy = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_READY, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      long msg[2], c;
      MPI_Recv(msg, 2, MPI_LONG, st.MPI_SOURCE, TAG_READY, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (msg[0] >= 0) finish(s, msg[0], (int)msg[1], &done);
      c = next < s->ncases ? next : -1;
      if (c >= 0) next = next_pending(s, next + 1);
      stopped += c < 0;
      MPI_Send(&c, 1, MPI_LONG, st.MPI_SOURCE, TAG_CASE, MPI_COMM_WORLD);
      busy = 1;
    }
    int ws;
    if (own_pid && waitpid(own_pid, &ws, WNOHANG) == own_pid) {
      finish(s, own, ws, &done);
      own_pid = 0, busy = 1;
    }
    if (!own_pid && next < s->ncases) {
      own = next;
      next = next_pending(s, next + 1);
      own_pid = start_case(s, own);
      if (own_pid < 0) own_pid = 0;
      busy = 1;
    }
    if (!busy) {
      struct timespec ts = {0, 2000000};
      nanosleep(&ts, NULL);
    }
  }
  return SW_OK;
}
#endif

/* ---- the command -------------------------------------------------------------------- */

static void sweep_usage(FILE *f) {
  fprintf(f, "usage: tsgflow sweep SWEEP.yaml -o DIR [-j N]\n"
             "\n"
             "Run every case of a parameter sweep (format tsgflow-sweep/1, docs/sweeps.md):\n"
             "DIR/cases/NNNN/ as `tsgflow run` writes it, DIR/sweep.csv with one row per\n"
             "finished case. A rerun skips the finished cases. Under mpirun the cases are\n"
             "spread over the ranks (the helper tsgflow-mpi).\n"
             "\n"
             "  -o, --output DIR   output directory (required)\n"
             "  -j, --jobs N       local worker processes (default 1)\n"
             "\n"
             "exit status: 0 every case ok, 3 some case failed, 2 bad input or usage\n");
}

/* Locate the tsgflow executable that runs the cases (this one, or beside tsgflow-mpi). */
static int find_run_bin(sweep *s) {
  const char *env = getenv("TSG_SWEEP_RUN_BIN");
  char self[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (env && env[0]) return snprintf(s->run_bin, sizeof s->run_bin, "%s", env), 0;
  if (n <= 0) return -1;
  self[n] = 0;
#ifdef TSG_SWEEP_MPI
  char *slash = strrchr(self, '/');
  snprintf(s->run_bin, sizeof s->run_bin, "%.*s/tsgflow", (int)(slash - self), self);
#else
  snprintf(s->run_bin, sizeof s->run_bin, "%s", self);
#endif
  return access(s->run_bin, X_OK);
}

static int parse_args(sweep *s, int *jobs, int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) return sweep_usage(stdout), -1;
    if ((!strcmp(a, "-o") || !strcmp(a, "--output")) && v) {
      s->out = v, i++;
    } else if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && v) {
      char *e;
      long j = strtol(v, &e, 10);
      if (*e || j < 1 || j > 4096) {
        fprintf(stderr, "tsgflow sweep: -j needs a number of processes >= 1, got '%s'\n", v);
        return SW_USAGE;
      }
      *jobs = (int)j, i++;
    } else if (a[0] != '-' && !s->file) {
      s->file = a;
    } else {
      fprintf(stderr, "tsgflow sweep: unexpected argument '%s' (try tsgflow sweep --help)\n", a);
      return SW_USAGE;
    }
  }
  if (!s->file || !s->out) return sweep_usage(stderr), SW_USAGE;
  return 0;
}

static int sweep_status(const sweep *s) {
  int worst = SW_OK;
  for (long c = 0; c < s->ncases; c++) {
    int code = case_done(s, c);
    if (code != 0 && worst != SW_USAGE) worst = code == 2 ? SW_USAGE : 3;
  }
  long done = 0;
  for (long c = 0; c < s->ncases; c++)
    done += case_done(s, c) >= 0;
  printf("tsgflow sweep: %ld of %ld cases finished; %s/sweep.csv\n", done, s->ncases, s->out);
  return done < s->ncases ? 3 : worst;
}

/* Read the sweep, prepare DIR; 0 or an exit status (-1: help was printed). */
static int sweep_setup(sweep *s, int *jobs, int argc, char **argv) {
  int rc = parse_args(s, jobs, argc, argv);
  if (rc) return rc;
  if ((rc = read_sweep(s)) != 0) return rc;
  char err[1024];
  tsg_model *m = NULL;
  tsg_status st = tsg_model_load(s->model, &m, err, sizeof err);
  tsg_model_destroy(&m);
  if (st) return fprintf(stderr, "%s\n", err), SW_USAGE;
  if (find_run_bin(s)) return fprintf(stderr, "tsgflow sweep: cannot find tsgflow\n"), 1;
  char cases[PATH_MAX];
  snprintf(cases, sizeof cases, "%s/cases", s->out);
  if (mkdirs(cases)) {
    fprintf(stderr, "%s: error: cannot create: %s\n", cases, strerror(errno));
    return SW_USAGE;
  }
  return 0;
}

static void sweep_free(sweep *s) {
  for (int j = 0; j < s->np; j++) {
    free(s->p[j].path);
    for (int i = 0; i < s->p[j].n; i++)
      free(s->p[j].vals[i]);
    free(s->p[j].vals);
  }
  free_list(s->sim, s->nsim);
}

#ifndef TSG_SWEEP_MPI
int cmd_sweep(int argc, char **argv);

/* Under mpirun, hand over to tsgflow-mpi beside this executable. */
static int mpi_handover(char **argv) {
  const char *size = getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) size = getenv("PMI_SIZE");
  if (!size || atoi(size) <= 1) return 0;
  char self[PATH_MAX], helper[PATH_MAX + 16];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return 0;
  self[n] = 0;
  setenv("TSG_SWEEP_RUN_BIN", self, 1);
  *strrchr(self, '/') = 0;
  snprintf(helper, sizeof helper, "%s/tsgflow-mpi", self);
  argv[-1] = helper; /* argv[-1] is "tsgflow": tsgflow-mpi gets sweep's arguments */
  execv(helper, argv - 1);
  fprintf(stderr,
          "tsgflow sweep: started under mpirun, but %s is missing (this tsgflow was "
          "built without MPI): run it without mpirun and use -j N\n",
          helper);
  return SW_USAGE;
}

int cmd_sweep(int argc, char **argv) {
  int rc = mpi_handover(argv);
  if (rc) return rc;
  sweep s;
  int jobs = 1;
  memset(&s, 0, sizeof s);
  rc = sweep_setup(&s, &jobs, argc, argv);
  if (!rc) rc = run_local(&s, jobs);
  if (!rc) rc = sweep_status(&s);
  sweep_free(&s);
  return rc < 0 ? 0 : rc;
}
#else
int main(int argc, char **argv) {
  prctl(PR_SET_PDEATHSIG, SIGKILL); /* a rank dies with mpirun (SIGKILL leaves no cleanup) */
  MPI_Init(&argc, &argv);
  int rank, size, rc, jobs = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  sweep s;
  memset(&s, 0, sizeof s);
  /* argv[0] is tsgflow-mpi and argv[1] "sweep" (from tsgflow) or the sweep file */
  int skip = argc > 1 && !strcmp(argv[1], "sweep");
  rc = sweep_setup(&s, &jobs, argc - skip, argv + skip);
  if (!rc && rank == 0 && size > 1) rc = mpi_master(&s, size);
  if (!rc && rank > 0) mpi_worker(&s);
  if (!rc && size == 1) rc = run_local(&s, jobs);
  MPI_Barrier(MPI_COMM_WORLD);
  if (!rc && rank == 0) rc = sweep_status(&s);
  sweep_free(&s);
  MPI_Finalize();
  return rc < 0 ? 0 : rc;
}
#endif
