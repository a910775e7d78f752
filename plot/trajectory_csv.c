/* Reader of trajectory.csv (see tsgflow_plot.h for the contract). */
#include "plot_impl.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void tsg_trajectory_free(tsg_trajectory *tr) {
  if (!tr) return;
  free(tr->t);
  free(tr->pos);
  free(tr->vel);
  memset(tr, 0, sizeof *tr);
}

/* Strip a trailing "\n" or "\r\n"; returns whether there was a newline. */
static int chomp(char *line, ssize_t *len) {
  int nl = 0;
  if (*len > 0 && line[*len - 1] == '\n') line[--*len] = 0, nl = 1;
  if (*len > 0 && line[*len - 1] == '\r') line[--*len] = 0;
  return nl;
}

static int blank(const char *s) {
  for (; *s; s++)
    if (*s != ' ' && *s != '\t') return 0;
  return 1;
}

static size_t count_fields(const char *line) {
  size_t n = 1;
  for (const char *p = line; *p; p++)
    n += *p == ',';
  return n;
}

/* Expected name of header column c (0-based) for n nodes. */
static void column_name(int c, int n, char *buf, size_t size) {
  static const char *const pos[3] = {"x", "y", "z"}, *const vel[3] = {"vx", "vy", "vz"};
  if (c == 0) {
    snprintf(buf, size, "t");
    return;
  }
  c -= 1;
  const int velocity = c >= 3 * n;
  if (velocity) c -= 3 * n;
  snprintf(buf, size, "n%d_%s", c / 3 + 1, velocity ? vel[c % 3] : pos[c % 3]);
}

static tsg_status read_header(const char *path, char *line, int *n_nodes, char *err,
                              size_t err_size) {
  const size_t cols = count_fields(line);
  if (cols < 7 || (cols - 1) % 6 != 0)
    return tsgp_errf(err, err_size, TSG_ERR_INPUT,
                     "%s:1: header has %zu columns; expected t and 6 per node (1 + 6n)", path,
                     cols);
  if (cols > 1 + 6 * (size_t)10000000)
    return tsgp_errf(err, err_size, TSG_ERR_INPUT, "%s:1: too many columns", path);
  const int n = (int)((cols - 1) / 6);
  char *save = NULL, want[48];
  int c = 0;
  for (char *tok = strtok_r(line, ",", &save); tok; tok = strtok_r(NULL, ",", &save), c++) {
    while (*tok == ' ')
      tok++;
    size_t l = strlen(tok);
    while (l && tok[l - 1] == ' ')
      tok[--l] = 0;
    column_name(c, n, want, sizeof want);
    if (strcmp(tok, want))
      return tsgp_errf(err, err_size, TSG_ERR_INPUT, "%s:1: column %d is '%.40s', expected '%s'",
                       path, c + 1, tok, want);
  }
  if (c != (int)cols) /* empty fields: strtok skipped them */
    return tsgp_errf(err, err_size, TSG_ERR_INPUT, "%s:1: empty column name in the header", path);
  *n_nodes = n;
  return TSG_OK;
}

/* Parse a row of @p cols numbers into @p v. Returns the number of fields parsed before
 * the first bad one, and *bad_field (0-based) or -1. Fields are parsed up to cols + 1 so
 * that rows with extra fields are noticed. */
static size_t parse_row(char *line, double *v, size_t cols, size_t *n_fields, long *bad) {
  *bad = -1;
  size_t k = 0;
  char *p = line;
  for (;;) {
    char *end = strchr(p, ',');
    if (end) *end = 0;
    if (k < cols) {
      char *q;
      errno = 0;
      double x = tsg_strtod(p, &q); /* '.' whatever the locale */
      while (*q == ' ' || *q == '\t')
        q++;
      if (q == p || *q || blank(p)) {
        if (*bad < 0) *bad = (long)k;
      } else {
        v[k] = x;
      }
    }
    k++;
    if (!end) break;
    p = end + 1;
  }
  *n_fields = k;
  return k;
}

static int grow(tsg_trajectory *tr, int *cap, size_t per_row) {
  if (tr->n_rows < *cap) return 1;
  const int nc = *cap ? 2 * *cap : 256;
  double *t = realloc(tr->t, sizeof(double) * (size_t)nc);
  if (!t) return 0;
  tr->t = t;
  double *p = realloc(tr->pos, sizeof(double) * per_row * (size_t)nc);
  if (!p) return 0;
  tr->pos = p;
  double *v = realloc(tr->vel, sizeof(double) * per_row * (size_t)nc);
  if (!v) return 0;
  tr->vel = v;
  *cap = nc;
  return 1;
}

tsg_status tsg_trajectory_read(const char *path, tsg_trajectory *out, char *err, size_t err_size) {
  if (!path || !out) return tsgp_errf(err, err_size, TSG_ERR_ARG, "no file or no output");
  memset(out, 0, sizeof *out);
  FILE *f = fopen(path, "r");
  if (!f) return tsgp_errf(err, err_size, TSG_ERR_IO, "cannot read %s: %s", path, strerror(errno));

  tsg_status st = TSG_OK;
  char *line = NULL, *next = NULL;
  size_t cap_line = 0, cap_next = 0;
  double *row = NULL;
  ssize_t len = getline(&line, &cap_line, f);
  long lineno = 1;
  if (len < 0) {
    st = tsgp_errf(err, err_size, ferror(f) ? TSG_ERR_IO : TSG_ERR_INPUT, "%s: %s", path,
                   ferror(f) ? strerror(errno) : "empty file");
    goto done;
  }
  chomp(line, &len);
  st = read_header(path, line, &out->n_nodes, err, err_size);
  if (st) goto done;

  const size_t per_row = 3 * (size_t)out->n_nodes, cols = 1 + 2 * per_row;
  row = malloc(sizeof(double) * cols);
  if (!row) {
    st = tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
    goto done;
  }
  int cap = 0;
  /* Read one line ahead so that the last line is known to be the last. */
  len = getline(&line, &cap_line, f);
  while (len >= 0) {
    lineno++;
    ssize_t next_len = getline(&next, &cap_next, f);
    const int last = next_len < 0;
    const int nl = chomp(line, &len);
    if (!blank(line)) {
      size_t nf;
      long bad;
      parse_row(line, row, cols, &nf, &bad);
      const int partial = last && !nl && (nf < cols || (bad >= 0 && (size_t)bad == nf - 1));
      if (partial) {
        out->truncated = 1;
        break;
      }
      if (nf != cols) {
        st = tsgp_errf(err, err_size, TSG_ERR_INPUT,
                       "%s:%ld: %zu fields, expected %zu (t and %d nodes)", path, lineno, nf, cols,
                       out->n_nodes);
        goto done;
      }
      if (bad >= 0) {
        char name[48];
        column_name((int)bad, out->n_nodes, name, sizeof name);
        st = tsgp_errf(err, err_size, TSG_ERR_INPUT, "%s:%ld: field %ld (%s) is not a number", path,
                       lineno, bad + 1, name);
        goto done;
      }
      if (!isfinite(row[0])) {
        st = tsgp_errf(err, err_size, TSG_ERR_INPUT, "%s:%ld: time is not finite", path, lineno);
        goto done;
      }
      if (out->n_rows > 0 && row[0] < out->t[out->n_rows - 1]) {
        st =
            tsgp_errf(err, err_size, TSG_ERR_INPUT, "%s:%ld: time %.17g goes back (previous %.17g)",
                      path, lineno, row[0], out->t[out->n_rows - 1]);
        goto done;
      }
      if (!grow(out, &cap, per_row)) {
        st = tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
        goto done;
      }
      out->t[out->n_rows] = row[0];
      memcpy(out->pos + per_row * (size_t)out->n_rows, row + 1, sizeof(double) * per_row);
      memcpy(out->vel + per_row * (size_t)out->n_rows, row + 1 + per_row, sizeof(double) * per_row);
      out->n_rows++;
      if (last && !nl) out->unterminated = 1;
    }
    /* swap the look-ahead in */
    char *tmp = line;
    line = next;
    next = tmp;
    size_t tc = cap_line;
    cap_line = cap_next;
    cap_next = tc;
    len = next_len;
  }
  if (ferror(f)) {
    st = tsgp_errf(err, err_size, TSG_ERR_IO, "%s: read error: %s", path, strerror(errno));
    goto done;
  }
  if (out->n_rows == 0)
    st = tsgp_errf(err, err_size, TSG_ERR_INPUT, "%s: no complete data row after the header", path);
done:
  free(line);
  free(next);
  free(row);
  fclose(f);
  if (st) tsg_trajectory_free(out);
  return st;
}
