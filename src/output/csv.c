/* CSV results: trajectory.csv (t, positions, velocities of the selected nodes) and one
 * QUANTITY.csv per other quantity (t, one named column per member, component or term).
 * Every value with 17 significant digits, so that it reads back to the same double. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdio_ext.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/output_impl.h"

#define NFILES (TSGO_NQ - 1) /* positions and velocities share trajectory.csv */

struct tsgo_csv {
  FILE *f[NFILES];
  long good[NFILES]; /* end of the last complete row */
  char path[NFILES][4096];
};

static void header_traj(FILE *f, const tsgo_rows *r) {
  static const char *const ax[3] = {"x", "y", "z"};
  fputs("t", f);
  for (int qi = 0; qi < 2; qi++)
    for (int k = 0; k < r->count[qi] / 3; k++)
      for (int j = 0; j < 3; j++)
        fprintf(f, ",n%d_%s%s", r->node[k] + 1, qi ? "v" : "", ax[j]);
  fputc('\n', f);
}

static void header_quantity(FILE *f, const tsgo_rows *r, int qi) {
  const tsgo_quantity *q = &tsgo_quantities[qi];
  static const char *const ax[3] = {"_fx", "_fy", "_fz"};
  fputs("t", f);
  if (q->member == 'e') {
    for (int k = 0; k < TSGO_NENERGY; k++)
      fprintf(f, ",%s", tsgo_energy_names[k]);
  } else {
    int members = r->count[qi] / q->comp;
    for (int k = 0; k < members; k++)
      for (int j = 0; j < q->comp; j++)
        fprintf(f, ",%c%d%s", q->member == 'n' ? 'n' : q->member, tsgo_member_id(r, qi, k),
                q->comp == 3       ? ax[j]
                : q->member == 'n' ? "_fz"
                                   : "");
  }
  fputc('\n', f);
}

/* A new file at @p path: whatever is there (an old file, a planted link) is unlinked
   first, and the file is created with O_EXCL | O_NOFOLLOW. */
static FILE *create_new(const char *path) {
  if (unlink(path) && errno != ENOENT) return NULL;
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0666);
  FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
  if (fd >= 0 && !f) close(fd);
  return f;
}

/* Keep the header and the first @p rows rows; position the file at their end. */
static FILE *keep_rows(const char *path, long rows) {
  FILE *f = fopen(path, "r+");
  if (!f) return NULL;
  long lines = 0, pos = 0;
  int c;
  while (lines < rows + 1 && (c = fgetc(f)) != EOF) {
    pos++;
    if (c == '\n') lines++;
  }
  if (lines < rows + 1 || ftruncate(fileno(f), pos) || fseek(f, pos, SEEK_SET)) {
    fclose(f);
    return NULL;
  }
  return f;
}

static int wanted(const tsgo_rows *r, int s) {
  return s == 0 ? (r->q & (TSG_Q_POSITIONS | TSG_Q_VELOCITIES)) != 0
                : (r->q & tsgo_quantities[s + 1].bit) != 0;
}

tsg_status tsgo_csv_open(tsgo_csv **out, const tsgo_rows *r, const char *dir, long keep, char *err,
                         size_t n) {
  tsgo_csv *c = calloc(1, sizeof *c);
  if (!c) return TSG_ERR_NOMEM;
  *out = c;
  for (int s = 0; s < NFILES; s++) {
    if (!wanted(r, s)) continue;
    const char *name = s ? tsgo_quantities[s + 1].name : "trajectory";
    snprintf(c->path[s], sizeof c->path[s], "%s/%s.csv", dir, name);
    c->f[s] = keep >= 0 ? keep_rows(c->path[s], keep) : create_new(c->path[s]);
    if (!c->f[s]) {
      if (keep >= 0)
        snprintf(err, n, "%s: cannot resume: it has fewer than %ld rows", c->path[s], keep);
      else
        snprintf(err, n, "%s: cannot write: %s", c->path[s], strerror(errno));
      return TSG_ERR_IO;
    }
    if (keep >= 0) {
      c->good[s] = ftell(c->f[s]);
      continue;
    }
    if (s == 0)
      header_traj(c->f[s], r);
    else
      header_quantity(c->f[s], r, s + 1);
    if (fflush(c->f[s])) {
      snprintf(err, n, "%s: cannot write: %s", c->path[s], strerror(errno));
      return TSG_ERR_IO;
    }
    c->good[s] = ftell(c->f[s]);
  }
  return TSG_OK;
}

/* After a failed write: drop what stdio still holds and cut file s back to its last
   complete row, so that no torn row is left. */
static void cut_back(tsgo_csv *c, int s) {
  FILE *f = c->f[s];
  __fpurge(f);
  clearerr(f);
  if (ftruncate(fileno(f), c->good[s]) == 0) (void)lseek(fileno(f), c->good[s], SEEK_SET);
}

/* ",%.17g" per value, through tsgo_g17 (printf's conversion costs ten times more), in
   blocks of 4 KiB */
static void put_values(FILE *f, const double *v, int count) {
  char buf[4096];
  size_t n = 0;
  for (int k = 0; k < count; k++) {
    if (n > sizeof buf - TSGO_G17_MAX - 1) {
      fwrite(buf, 1, n, f);
      n = 0;
    }
    buf[n++] = ',';
    n += (size_t)tsgo_g17(buf + n, v[k]);
  }
  if (n) fwrite(buf, 1, n, f);
}

tsg_status tsgo_csv_write(tsgo_csv *c, const tsgo_rows *r, char *err, size_t n) {
  for (int s = 0; s < NFILES; s++) {
    FILE *f = c->f[s];
    if (!f) continue;
    char t[TSGO_G17_MAX];
    fwrite(t, 1, (size_t)tsgo_g17(t, r->t), f);
    if (s == 0) {
      put_values(f, r->val[0], r->count[0]);
      put_values(f, r->val[1], r->count[1]);
    } else {
      put_values(f, r->val[s + 1], r->count[s + 1]);
    }
    fputc('\n', f);
    if (fflush(f) || ferror(f)) {
      int e = errno;
      cut_back(c, s);
      snprintf(err, n, "%s: cannot write: %s", c->path[s], strerror(e));
      return TSG_ERR_IO;
    }
    c->good[s] = ftell(f);
  }
  return TSG_OK;
}

tsg_status tsgo_csv_close(tsgo_csv **pc) {
  tsgo_csv *c = pc ? *pc : NULL;
  if (!c) return TSG_OK;
  int bad = 0;
  for (int s = 0; s < NFILES; s++)
    if (c->f[s]) bad |= fclose(c->f[s]) != 0;
  free(c);
  *pc = NULL;
  return bad ? TSG_ERR_IO : TSG_OK;
}
