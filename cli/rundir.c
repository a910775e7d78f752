/* Output-directory safety of `tsgflow run` (see rundir.h). */
#define _DEFAULT_SOURCE /* flock */
#include "rundir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio_ext.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "tsgflow_output.h"

#define LOCK_NAME "tsgflow.lock"
/* room kept in summary.json for the final summary when the disk fills up */
#define SUMMARY_RESERVE 8192

/* ---- messages --------------------------------------------------------------------- */

const char *cli_escaped(const char *s) {
  static char *buf[2];
  static size_t cap[2];
  static int which;
  which ^= 1;
  size_t need = 4 * strlen(s ? s : "") + 1;
  if (cap[which] < need) {
    char *nb = realloc(buf[which], need);
    if (!nb) return "?";
    buf[which] = nb;
    cap[which] = need;
  }
  char *o = buf[which];
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '\n')
      o += sprintf(o, "\\n");
    else if (c == '\t')
      o += sprintf(o, "\\t");
    else if (c == '\\')
      o += sprintf(o, "\\\\");
    else if (c < 0x20 || c == 0x7f)
      o += sprintf(o, "\\%03o", c);
    else
      *o++ = (char)c;
  }
  *o = 0;
  return buf[which];
}

void cli_print_escaped(FILE *f, const char *s) {
  fputs(cli_escaped(s), f);
}

/* ---- paths and identities ------------------------------------------------------------ */

char *cli_rundir_path(const cli_rundir *d, const char *name) {
  size_t a = strlen(d->dir), b = strlen(name);
  char *p = malloc(a + b + 2);
  if (!p) return NULL;
  memcpy(p, d->dir, a);
  size_t k = a;
  if (k == 0 || p[k - 1] != '/') p[k++] = '/';
  memcpy(p + k, name, b + 1);
  return p;
}

char *cli_rundir_keep(cli_rundir *d, const char *name) {
  char *p = cli_rundir_path(d, name);
  if (!p || d->n_kept == (int)(sizeof d->kept / sizeof *d->kept)) exit(EXIT_INTERNAL);
  d->kept[d->n_kept++] = p;
  return p;
}

int cli_same_file(const char *a, const char *b) {
  struct stat sa, sb;
  return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* FNV-1a 64 of a file's bytes, as "fnv1a64:HEX"; "" when unreadable */
static void file_hash(const char *path, char out[32]) {
  out[0] = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return;
  uint64_t h = 1469598103934665603ull;
  unsigned char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0)
    for (size_t i = 0; i < n; i++)
      h = (h ^ buf[i]) * 1099511628211ull;
  if (!ferror(f)) snprintf(out, 32, "fnv1a64:%016llx", (unsigned long long)h);
  fclose(f);
}

/* ---- the lock ---------------------------------------------------------------------- */

static int lock_busy(const cli_rundir *d, int fd) {
  char pid[32] = "";
  ssize_t n = pread(fd, pid, sizeof pid - 1, 0);
  pid[n > 0 ? n : 0] = 0;
  pid[strcspn(pid, "\n")] = 0;
  fprintf(stderr,
          "%s: error: another tsgflow run%s%s%s is writing to this directory (it holds %s); "
          "wait for it to end or choose another output directory\n",
          cli_escaped(d->dir), pid[0] ? " (pid " : "", pid, pid[0] ? ")" : "", LOCK_NAME);
  return EXIT_USAGE;
}

/* Take DIR/tsgflow.lock; the file is checked to be the one at the name after locking
   (a previous holder may have removed it meanwhile). */
static int take_lock(cli_rundir *d) {
  char *path = cli_rundir_path(d, LOCK_NAME);
  if (!path) return EXIT_INTERNAL;
  for (int tries = 0; tries < 10; tries++) {
    int fd = open(path, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      fprintf(stderr, "%s: error: cannot create the lock file: %s\n", cli_escaped(path),
              strerror(errno));
      free(path);
      return EXIT_USAGE;
    }
    if (flock(fd, LOCK_EX | LOCK_NB)) {
      int rc = errno == EWOULDBLOCK ? lock_busy(d, fd) : EXIT_USAGE;
      if (errno != EWOULDBLOCK)
        fprintf(stderr, "%s: error: cannot lock: %s\n", cli_escaped(path), strerror(errno));
      close(fd);
      free(path);
      return rc;
    }
    struct stat a, b;
    if (fstat(fd, &a) == 0 && lstat(path, &b) == 0 && a.st_ino == b.st_ino &&
        a.st_dev == b.st_dev) {
      char pid[32];
      int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
      if (ftruncate(fd, 0) || pwrite(fd, pid, (size_t)n, 0) != n) {
        /* a full disk: the lock holds all the same */
      }
      d->lock_fd = fd;
      free(path);
      return 0;
    }
    close(fd); /* removed by its previous holder: take the new one */
  }
  free(path);
  fprintf(stderr, "%s: error: cannot take the lock %s\n", cli_escaped(d->dir), LOCK_NAME);
  return EXIT_USAGE;
}

/* mkdir -p, for a path of any length */
static int mkdir_p(const char *dir) {
  char *buf = strdup(dir);
  if (!buf) return -1;
  int bad = 0;
  for (char *p = buf + 1; *p && !bad; p++)
    if (*p == '/') {
      *p = 0;
      bad = mkdir(buf, 0777) && errno != EEXIST;
      *p = '/';
    }
  if (!bad) bad = mkdir(buf, 0777) && errno != EEXIST;
  struct stat st;
  if (!bad && (stat(buf, &st) || !S_ISDIR(st.st_mode))) {
    if (!errno || errno == EEXIST) errno = ENOTDIR;
    bad = 1;
  }
  free(buf);
  return bad ? -1 : 0;
}

int cli_rundir_open(cli_rundir *d, const char *dir) {
  memset(d, 0, sizeof *d);
  d->dir = strdup(dir);
  d->lock_fd = -1;
  if (!d->dir) return EXIT_INTERNAL;
  if (mkdir_p(dir)) {
    fprintf(stderr, "%s: error: cannot create output directory: %s\n", cli_escaped(dir),
            strerror(errno));
    return EXIT_USAGE;
  }
  return take_lock(d);
}

void cli_rundir_close(cli_rundir *d) {
  if (d->lock_fd >= 0) {
    char *path = cli_rundir_path(d, LOCK_NAME);
    if (path) unlink(path); /* while still holding it: see take_lock() */
    free(path);
    close(d->lock_fd);
    d->lock_fd = -1;
  }
  while (d->n_kept > 0)
    free(d->kept[--d->n_kept]);
  free(d->dir);
  d->dir = NULL;
}

/* ---- which files are a run's outputs ---------------------------------------------- */

static const char *const fixed_outputs[] = {"summary.json", "trajectory.csv",  "model.yaml",
                                            "checkpoint",   "checkpoint.opts", "results.h5",
                                            "run.pvd"};
static const char *const output_exts[] = {".csv", ".png", ".svg", ".pdf", ".h5",  ".vtk",
                                          ".vtp", ".vtu", ".pvd", ".mp4", ".gif", ".webm"};

static int ends_with(const char *s, const char *e) {
  size_t a = strlen(s), b = strlen(e);
  return a >= b && !strcmp(s + a - b, e);
}

static int is_fixed_output(const char *name) {
  for (size_t i = 0; i < sizeof fixed_outputs / sizeof *fixed_outputs; i++)
    if (!strcmp(name, fixed_outputs[i])) return 1;
  return 0;
}

/* An output of a previous run: a fixed name, or in a directory that held a run (its
   summary.json says so), a file of an output type. */
static int is_output(const char *name, int was_run) {
  if (is_fixed_output(name)) return 1;
  if (!was_run || name[0] == '.') return 0;
  for (size_t i = 0; i < sizeof output_exts / sizeof *output_exts; i++)
    if (ends_with(name, output_exts[i])) return 1;
  return 0;
}

static int held_a_run(const cli_rundir *d) {
  char *path = cli_rundir_path(d, "summary.json");
  FILE *f = path ? fopen(path, "rb") : NULL;
  char head[256] = "";
  if (f) {
    size_t n = fread(head, 1, sizeof head - 1, f);
    head[n] = 0;
    fclose(f);
  }
  free(path);
  return strstr(head, "\"tsgflow-summary/") != NULL;
}

/* Call @p fn on every entry of DIR that is not a directory and for which @p want says
   yes; stops at the first nonzero result. */
static int each_file(const cli_rundir *d, int (*want)(const char *, int), int arg,
                     int (*fn)(const cli_rundir *, const char *, const char *, void *), void *ctx) {
  DIR *dp = opendir(d->dir);
  if (!dp) return 0;
  struct dirent *e;
  int rc = 0;
  while (!rc && (e = readdir(dp)) != NULL) {
    if (!want(e->d_name, arg)) continue;
    char *path = cli_rundir_path(d, e->d_name);
    struct stat sb;
    if (path && lstat(path, &sb) == 0 && !S_ISDIR(sb.st_mode)) rc = fn(d, e->d_name, path, ctx);
    free(path);
  }
  closedir(dp);
  return rc;
}

static int refuse_input(const cli_rundir *d, const char *name, const char *path, void *ctx) {
  const char *input = ctx;
  (void)d;
  if (!cli_same_file(path, input) || !strcmp(name, "model.yaml")) return 0;
  fprintf(stderr,
          "%s: error: this output of the run is the input file %s itself; choose another "
          "output directory\n",
          cli_escaped(path), cli_escaped(input));
  return EXIT_USAGE;
}

/* an output name taken by a directory cannot be replaced: say so before the run */
static int refuse_dirs(const cli_rundir *d) {
  for (size_t i = 0; i < sizeof fixed_outputs / sizeof *fixed_outputs; i++) {
    char *path = cli_rundir_path(d, fixed_outputs[i]);
    struct stat sb;
    int dir = path && lstat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
    if (dir) fprintf(stderr, "%s: error: cannot write: %s\n", cli_escaped(path), strerror(EISDIR));
    free(path);
    if (dir) return EXIT_USAGE;
  }
  return 0;
}

int cli_rundir_guard_input(const cli_rundir *d, const char *input) {
  int rc = refuse_dirs(d);
  return rc ? rc : each_file(d, is_output, held_a_run(d), refuse_input, (void *)input);
}

/* ---- starting a run ---------------------------------------------------------------- */

static int is_temp(const char *name, int unused) {
  (void)unused;
  return ends_with(name, ".tmp");
}

static int remove_file(const cli_rundir *d, const char *name, const char *path, void *ctx) {
  const char *keep = ctx;
  (void)d;
  (void)name;
  if (keep && cli_same_file(path, keep)) return 0; /* the input: never removed */
  if (unlink(path) && errno != ENOENT) {
    fprintf(stderr, "%s: error: cannot remove the previous run's output: %s\n", cli_escaped(path),
            strerror(errno));
    return EXIT_USAGE;
  }
  return 0;
}

/* DIR/vtk/ of a previous run: its frames, then the directory if empty */
static void remove_frames(const cli_rundir *d) {
  char *vtk = cli_rundir_path(d, "vtk");
  if (!vtk) return;
  cli_rundir sub = {.dir = vtk, .lock_fd = -1};
  struct stat sb;
  if (lstat(vtk, &sb) == 0 && S_ISDIR(sb.st_mode)) {
    each_file(&sub, is_output, 1, remove_file, NULL);
    rmdir(vtk);
  }
  free(vtk);
}

typedef struct {
  const char *model, *hash;
} running_info;

static int running_fill(FILE *f, void *ctx) {
  const running_info *r = ctx;
  char when[32] = "";
  time_t now = time(NULL);
  struct tm tmv;
  if (gmtime_r(&now, &tmv)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  fputs("{\n  \"format\": \"tsgflow-summary/1\",\n  \"status\": \"running\",\n"
        "  \"reason\": null,\n  \"model\": ",
        f);
  tsg_json_string(f, r->model);
  fputs(",\n  \"model_hash\": ", f);
  tsg_json_string(f, r->hash);
  fprintf(f, ",\n  \"pid\": %ld,\n  \"started\": \"%s\",\n  \"version\": \"%s\"\n}\n",
          (long)getpid(), when, tsg_version());
  /* padded with blanks to SUMMARY_RESERVE bytes: room for the final summary in place */
  long k = ftell(f);
  if (k >= 0 && k < SUMMARY_RESERVE - 1) fprintf(f, "%*s", (int)(SUMMARY_RESERVE - 1 - k), "");
  fputc('\n', f);
  return ferror(f) ? -1 : 0;
}

int cli_rundir_begin(cli_rundir *d, const char *model, int resume, char hash[32]) {
  file_hash(model, hash);
  int was_run = held_a_run(d);
  int rc = each_file(d, is_temp, 0, remove_file, NULL);
  if (!rc && !resume) {
    rc = each_file(d, is_output, was_run, remove_file, (void *)model);
    if (was_run) remove_frames(d);
  }
  if (rc) return rc;
  char *path = cli_rundir_path(d, "summary.json");
  running_info r = {model, hash};
  int e = path ? tsg_write_atomic(path, running_fill, &r) : ENOMEM;
  if (e)
    fprintf(stderr, "%s: error: cannot write: %s\n", cli_escaped(path ? path : d->dir),
            strerror(e));
  free(path);
  return e ? EXIT_USAGE : 0;
}

/* ---- files ------------------------------------------------------------------------- */

static int copy_fill(FILE *f, void *ctx) {
  FILE *in = fopen((const char *)ctx, "rb");
  if (!in) return -1;
  char buf[65536];
  size_t k;
  int bad = 0;
  while (!bad && (k = fread(buf, 1, sizeof buf, in)) > 0)
    bad = fwrite(buf, 1, k, f) != k;
  bad |= ferror(in);
  fclose(in);
  return bad ? -1 : 0;
}

int cli_rundir_copy_model(const cli_rundir *d, const char *model) {
  char *path = cli_rundir_path(d, "model.yaml");
  int e = !path                        ? ENOMEM
          : cli_same_file(path, model) ? 0
                                       : tsg_write_atomic(path, copy_fill, (void *)model);
  free(path);
  if (e) errno = e;
  return e ? -1 : 0;
}

FILE *cli_rundir_create(const cli_rundir *d, const char *name) {
  char *path = cli_rundir_path(d, name);
  if (!path) return NULL;
  struct stat sb;
  if (lstat(path, &sb) == 0 && !S_ISDIR(sb.st_mode) && unlink(path)) {
    free(path);
    return NULL;
  }
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  free(path);
  if (fd < 0) return NULL;
  FILE *f = fdopen(fd, "w");
  if (!f) close(fd);
  return f;
}

void cli_rundir_trim(FILE *f, long good) {
  /* drop what stdio still holds (the rest of a torn row), then cut the file */
  __fpurge(f);
  clearerr(f);
  int fd = fileno(f);
  if (good >= 0 && ftruncate(fd, good) == 0) (void)lseek(fd, good, SEEK_SET);
}
