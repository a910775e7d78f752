/* Reading a run's time series back: results.h5 if present (through the HDF5 module,
 * src/output/h5load.c), else trajectory.csv (and tensions.csv when it exists). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/cnum.h"
#include "output/output_impl.h"

static int fail(char *err, size_t n, const char *fmt, const char *path) {
  if (err && n) snprintf(err, n, fmt, path);
  return -1;
}

/* ---- CSV ---- */

/* Count the comma-separated fields of a line. */
static int fields(const char *s) {
  int k = 1;
  for (; *s && *s != '\n'; s++)
    k += *s == ',';
  return k;
}

/* The node numbers of the position columns of a trajectory.csv header; *has_vel is set if
   velocity columns follow. Returns the number of nodes or −1. */
static int header_nodes(const char *h, int *ids, int cols, int *has_vel) {
  int nodes = 0, pos = 0, vel = 0;
  const char *p = strchr(h, ',');
  while (p) {
    int id = 0;
    char a = 0, b = 0;
    if (sscanf(p + 1, "n%d_%c%c", &id, &a, &b) < 2) return -1;
    if (a == 'v')
      vel++;
    else if (pos++ % 3 == 0 && nodes < cols)
      ids[nodes++] = id;
    p = strchr(p + 1, ',');
  }
  *has_vel = vel == pos && vel > 0;
  return pos % 3 || (vel && vel != pos) ? -1 : nodes;
}

static int parse_row(char *line, double *t, double *v, int count) {
  char *end;
  *t = tsgi_strtod(line, &end);
  for (int k = 0; k < count; k++) {
    if (*end != ',') return -1;
    v[k] = tsgi_strtod(end + 1, &end);
  }
  return *end == '\n' || *end == 0 ? 0 : -1;
}

/* Read the rows of a CSV file of @p count values after t: T times and T × count values. */
static int csv_rows(FILE *f, int count, double **t, double **v, int *rows) {
  char *line = NULL;
  size_t cap = 0;
  int T = 0, capT = 64;
  *t = malloc(sizeof(double) * (size_t)capT);
  *v = malloc(sizeof(double) * (size_t)capT * (size_t)count + 1);
  int bad = !*t || !*v;
  while (!bad && getline(&line, &cap, f) > 0) {
    if (T == capT) {
      capT *= 2;
      double *a = realloc(*t, sizeof(double) * (size_t)capT);
      double *b = realloc(*v, sizeof(double) * (size_t)capT * (size_t)count + 1);
      if (a) *t = a;
      if (b) *v = b;
      if (!a || !b) break;
    }
    bad = parse_row(line, *t + T, *v + (size_t)T * (size_t)count, count);
    T += !bad;
  }
  free(line);
  *rows = T;
  return T > 0 ? 0 : -1;
}

static void read_tensions_csv(const char *dir, tsg_results *r) {
  char path[4200];
  snprintf(path, sizeof path, "%s/tensions.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return;
  char *h = NULL;
  size_t cap = 0;
  int T = 0;
  double *t = NULL;
  if (getline(&h, &cap, f) > 0) {
    int S = fields(h) - 1;
    int *ids = malloc(sizeof(int) * (size_t)S + 1);
    const char *p = strchr(h, ',');
    for (int k = 0; ids && p && k < S; k++, p = strchr(p + 1, ','))
      ids[k] = atoi(p + 2);
    if (ids && S > 0 && !csv_rows(f, S, &t, &r->tension, &T) && T == r->rows) {
      r->strings = S;
      r->string_ids = ids;
      ids = NULL;
    } else {
      free(r->tension);
      r->tension = NULL;
    }
    free(ids);
  }
  free(t);
  free(h);
  fclose(f);
}

static int read_csv(const char *dir, tsg_results *r, char *err, size_t n) {
  char path[4200];
  snprintf(path, sizeof path, "%s/trajectory.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return fail(err, n, "%s: no results.h5 and no trajectory.csv here", dir);
  char *h = NULL;
  size_t cap = 0;
  int ok = getline(&h, &cap, f) > 0, vel = 0, cols = ok ? fields(h) : 0;
  r->node_ids = malloc(sizeof(int) * (size_t)cols + 1);
  int N = ok && r->node_ids ? header_nodes(h, r->node_ids, cols, &vel) : -1;
  free(h);
  double *all = NULL;
  if (N <= 0 || csv_rows(f, (vel ? 6 : 3) * N, &r->t, &all, &r->rows)) {
    fclose(f);
    free(all);
    return fail(err, n, "%s: not a trajectory file with node positions", path);
  }
  fclose(f);
  r->nodes = N;
  size_t T = (size_t)r->rows, w = (size_t)(vel ? 6 : 3) * (size_t)N, half = 3 * (size_t)N;
  r->xyz = malloc(sizeof(double) * T * half + 1);
  r->vel = vel ? malloc(sizeof(double) * T * half + 1) : NULL;
  for (size_t k = 0; r->xyz && k < T; k++) {
    memcpy(r->xyz + k * half, all + k * w, sizeof(double) * half);
    if (r->vel) memcpy(r->vel + k * half, all + k * w + half, sizeof(double) * half);
  }
  free(all);
  read_tensions_csv(dir, r);
  return r->xyz ? 0 : fail(err, n, "%s: out of memory", path);
}

tsg_status tsg_results_read(const char *dir, tsg_results *r, char *err, size_t n) {
  if (!dir || !r) return TSG_ERR_ARG;
  memset(r, 0, sizeof *r);
  char path[4200];
  snprintf(path, sizeof path, "%s/results.h5", dir);
  int bad = access(path, R_OK) == 0 ? tsgo_h5_read(path, r, err, n) : read_csv(dir, r, err, n);
  if (bad) tsg_results_free(r);
  return bad ? TSG_ERR_IO : TSG_OK;
}

void tsg_results_free(tsg_results *r) {
  if (!r) return;
  free(r->t);
  free(r->xyz);
  free(r->vel);
  free(r->node_ids);
  free(r->tension);
  free(r->string_ids);
  memset(r, 0, sizeof *r);
}
