/* The YAML 1.2 / JSON model loader: tsg_model_load() (format tsgflow/1, see
 * docs/model-format.md).
 *
 * Design note. libfyaml's event parser feeds a small tree of our own (ynode) that keeps
 * a 1-based line and column for every scalar, list and mapping. A tree of our own,
 * rather than libfyaml's document API, because libfyaml 0.7 has no public start mark for
 * the collection nodes of a document, and because building it ourselves lets us enforce
 * the depth limit while parsing, refuse aliases (no "billion laughs") and report
 * duplicate keys with both positions. Every tree node comes from one arena, so every
 * error path frees with one call.
 *
 * The tree is then walked once against the schema. The walk only checks what the file
 * format itself defines (keys, types, list lengths, finite numbers, whole node numbers)
 * and builds the model through the public builder calls; every semantic check lives in
 * tsg_model_finalize() (model.c), shared with C API users. When finalize fails, its
 * error site (item kind, index, field) is mapped back to a tree node for the position.
 *
 * Errors: the first one wins and becomes the single line
 * "FILE:LINE:COL: error: MESSAGE" in the caller's buffer.
 */
#include "core/cnum.h"
#include "io/prescan.h"
#include "tsgflow.h"
#include "ytree.h"

#include <errno.h>
#include <libfyaml.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Resource limits (docs/model-format.md, "Limits"). */
#define LOAD_MAX_BYTES ((size_t)64 * 1024 * 1024)
#define LOAD_MAX_DEPTH 64
#define LOAD_MAX_ITEMS 10000000
#define ARENA_CHUNK ((size_t)64 * 1024)

/* ---- the tree --------------------------------------------------------------------- */

/* enum Y_SCALAR...Y_MAP and struct ynode: ytree.h (shared with the --set overrides) */

typedef struct chunk {
  struct chunk *next;
  size_t used, size;
  unsigned char data[];
} chunk;

/* ---- the loader's state ------------------------------------------------------------ */

typedef struct {
  const char *path;
  char *err;
  size_t err_size;
  tsg_status st; /* first failure, TSG_OK while none */
  chunk *chunks; /* arena */
  ynode *root;
  tsg_model *m;
  int n_nodes;
  double string_diameter; /* top-level string_diameter: default of strings' diameter */
  /* the item being read, for messages: "bar" and 3 give "bar 3" (index 0: no number) */
  const char *item;
  int index;
  /* the first message libfyaml printed through its output callback (fallback only) */
  char fy_msg[256];
  char got_buf[96];   /* describe() */
  char subj_buf[160]; /* subject_buf() */
} loader;

static void *arena_alloc(loader *L, size_t n) {
  n = (n + 7u) & ~(size_t)7u; /* keep every node 8-byte aligned */
  chunk *c = L->chunks;
  if (!c || c->size - c->used < n) {
    size_t sz = n > ARENA_CHUNK ? n : ARENA_CHUNK;
    c = malloc(sizeof *c + sz);
    if (!c) return NULL;
    c->next = L->chunks;
    c->used = 0;
    c->size = sz;
    L->chunks = c;
  }
  void *p = c->data + c->used;
  c->used += n;
  return p;
}

static void arena_free(loader *L) {
  while (L->chunks) {
    chunk *c = L->chunks;
    L->chunks = c->next;
    free(c);
  }
}

/* ---- errors ------------------------------------------------------------------------ */

/* Make a message one printable line: control characters become spaces. */
static void one_line(char *s) {
  for (; *s; s++)
    if ((unsigned char)*s < 0x20 || *s == 0x7f) *s = ' ';
}

static tsg_status vfail_at(loader *L, tsg_status st, int line, int col, const char *fmt,
                           va_list ap) {
  if (L->st) return L->st; /* the first error wins */
  L->st = st;
  if (!L->err || !L->err_size) return st;
  char msg[640];
  vsnprintf(msg, sizeof msg, fmt, ap);
  one_line(msg);
  if (line > 0)
    snprintf(L->err, L->err_size, "%s:%d:%d: error: %s", L->path, line, col > 0 ? col : 1, msg);
  else
    snprintf(L->err, L->err_size, "%s: error: %s", L->path, msg);
  return st;
}

/* An error at a position (line <= 0: about the whole file, no position). */
static tsg_status fail_pos(loader *L, tsg_status st, int line, int col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static tsg_status fail_pos(loader *L, tsg_status st, int line, int col, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail_at(L, st, line, col, fmt, ap);
  va_end(ap);
  return L->st;
}

/* An input error at a tree node (NULL: line 1, column 1). Returns nonzero. */
static int fail(loader *L, const ynode *n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static int fail(loader *L, const ynode *n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail_at(L, TSG_ERR_INPUT, n ? n->line : 1, n ? n->col : 1, fmt, ap);
  va_end(ap);
  return 1;
}

/* The current item, plus a field: "bar 3: mass", "gravity", "fluid: coefficients". */
static const char *subject(const loader *L, const char *field, char *buf, size_t size) {
  int k = 0;
  if (L->index > 0)
    k = snprintf(buf, size, "%s %d", L->item, L->index);
  else
    k = snprintf(buf, size, "%s", L->item ? L->item : "the model");
  if (field && k >= 0 && (size_t)k < size) snprintf(buf + k, size - (size_t)k, ": %s", field);
  return buf;
}

/* Copy user text for a message: printable, at most 40 bytes (cut at a UTF-8 boundary). */
static void clip_text(const char *s, size_t len, char *out, size_t size) {
  size_t max = size - 4 < 40 ? size - 4 : 40, n = len < max ? len : max;
  if (n < len)
    while (n > 0 && ((unsigned char)s[n] & 0xC0) == 0x80)
      n--;
  memcpy(out, s, n);
  out[n] = 0;
  for (size_t i = 0; i < n; i++)
    if ((unsigned char)out[i] < 0x20 || out[i] == 0x7f) out[i] = '?';
  if (n < len) strcat(out, "...");
}

static int is_null(const ynode *n);
static int numeric_text(const ynode *n);

/* What a value is, for "..., got X" (valid until the next call). */
static const char *describe(loader *L, const ynode *n) {
  char t[48];
  if (!n) return "nothing";
  if (n->kind == Y_SEQ) {
    snprintf(L->got_buf, sizeof L->got_buf, "a list of %u item%s", n->len, n->len == 1 ? "" : "s");
  } else if (n->kind == Y_MAP) {
    snprintf(L->got_buf, sizeof L->got_buf, "a mapping");
  } else if (n->block) {
    snprintf(L->got_buf, sizeof L->got_buf, "a block of text (| or >)");
  } else if (n->plain && n->len == 0) {
    snprintf(L->got_buf, sizeof L->got_buf, "an empty value");
  } else if (is_null(n)) {
    snprintf(L->got_buf, sizeof L->got_buf, "null");
  } else {
    clip_text(n->u.text, n->len, t, sizeof t);
    if (!n->plain)
      snprintf(L->got_buf, sizeof L->got_buf, "the string \"%s\"", t);
    else if (numeric_text(n))
      snprintf(L->got_buf, sizeof L->got_buf, "%s", t);
    else
      snprintf(L->got_buf, sizeof L->got_buf, "'%s'", t);
  }
  return L->got_buf;
}

/* ---- scalars: the YAML 1.2 core schema ------------------------------------------- */

static int text_is(const ynode *n, const char *s) {
  return n->kind == Y_SCALAR && n->len == strlen(s) && memcmp(n->u.text, s, n->len) == 0;
}

static int is_null(const ynode *n) {
  return n->kind == Y_SCALAR && n->plain &&
         (n->len == 0 || text_is(n, "~") || text_is(n, "null") || text_is(n, "Null") ||
          text_is(n, "NULL"));
}

static int is_digit(char c) {
  return c >= '0' && c <= '9';
}

/* [-+]? [0-9]+  |  0o[0-7]+  |  0x[0-9a-fA-F]+ */
static int int_syntax(const char *s, size_t n) {
  size_t i = 0;
  if (n > 2 && s[0] == '0' && (s[1] == 'o' || s[1] == 'x')) {
    for (i = 2; i < n; i++) {
      char c = s[i];
      int ok = s[1] == 'o' ? (c >= '0' && c <= '7')
                           : (is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'));
      if (!ok) return 0;
    }
    return 1;
  }
  if (i < n && (s[i] == '-' || s[i] == '+')) i++;
  if (i == n) return 0;
  for (; i < n; i++)
    if (!is_digit(s[i])) return 0;
  return 1;
}

/* [-+]? ( \. [0-9]+ | [0-9]+ ( \. [0-9]* )? ) ( [eE] [-+]? [0-9]+ )? */
static int float_syntax(const char *s, size_t n) {
  size_t i = 0, d = 0;
  if (i < n && (s[i] == '-' || s[i] == '+')) i++;
  while (i < n && is_digit(s[i]))
    i++, d++;
  if (i < n && s[i] == '.') {
    i++;
    while (i < n && is_digit(s[i]))
      i++, d++;
  }
  if (d == 0) return 0;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    i++;
    if (i < n && (s[i] == '-' || s[i] == '+')) i++;
    if (i == n) return 0;
    while (i < n && is_digit(s[i]))
      i++;
  }
  return i == n;
}

/* .inf, -.Inf, .NAN, ...: numbers of the core schema that a model must not hold */
static int nonfinite_syntax(const char *s, size_t n) {
  size_t i = 0;
  if (n > 0 && (s[0] == '-' || s[0] == '+')) i = 1;
  const char *r = s + i;
  size_t m = n - i;
  if (m == 4 && (!memcmp(r, ".inf", 4) || !memcmp(r, ".Inf", 4) || !memcmp(r, ".INF", 4))) return 1;
  return i == 0 && n == 4 &&
         (!memcmp(s, ".nan", 4) || !memcmp(s, ".NaN", 4) || !memcmp(s, ".NAN", 4));
}

static int numeric_text(const ynode *n) {
  return n->kind == Y_SCALAR && n->plain &&
         (int_syntax(n->u.text, n->len) || float_syntax(n->u.text, n->len) ||
          nonfinite_syntax(n->u.text, n->len));
}

/* A NUL-terminated copy of a scalar for strtod/strtoll: in buf when it fits, else
   malloc'ed (a valid number may have any number of digits, e.g. 0.000...01); the
   caller frees it when it is not buf. NULL when out of memory. */
static char *number_text(const ynode *n, char *buf, size_t size) {
  char *s = n->len < size ? buf : malloc(n->len + 1);
  if (!s) return NULL;
  memcpy(s, n->u.text, n->len);
  s[n->len] = 0;
  return s;
}

/* Integer value of int syntax; 0 on success, -1 when out of the long long range. */
static int int_value(const ynode *n, long long *out) {
  char buf[128], *s = number_text(n, buf, sizeof buf);
  if (!s) return -1;
  errno = 0;
  long long v = 0;
  if (n->len > 2 && s[0] == '0' && (s[1] == 'o' || s[1] == 'x')) {
    unsigned long long u = strtoull(s + 2, NULL, s[1] == 'o' ? 8 : 16);
    if (u > (unsigned long long)LLONG_MAX) errno = ERANGE;
    v = (long long)(u & (unsigned long long)LLONG_MAX);
  } else {
    v = strtoll(s, NULL, 10);
  }
  int bad = errno != 0;
  if (s != buf) free(s);
  if (bad) return -1;
  *out = v;
  return 0;
}

static const char *subject_buf(loader *L, const char *field) {
  return subject(L, field, L->subj_buf, sizeof L->subj_buf);
}

enum { NUM_OK, NUM_NONFINITE, NUM_NOT_NUMBER, NUM_RANGE };

/* The value of a number of the core schema (int or float syntax), or why not. */
static int num_value(const ynode *v, double *out) {
  if (v->kind != Y_SCALAR || !v->plain) return NUM_NOT_NUMBER;
  if (nonfinite_syntax(v->u.text, v->len)) return NUM_NONFINITE;
  int is_int = int_syntax(v->u.text, v->len);
  if (!is_int && !float_syntax(v->u.text, v->len)) return NUM_NOT_NUMBER;
  double x;
  if (is_int && v->len > 2 && v->u.text[0] == '0' && (v->u.text[1] == 'o' || v->u.text[1] == 'x')) {
    long long i;
    if (int_value(v, &i)) return NUM_RANGE;
    x = (double)i;
  } else {
    char buf[128], *t = number_text(v, buf, sizeof buf);
    if (!t) return NUM_RANGE;
    x = strtod(t, NULL); /* the C numeric locale is in effect (tsg_model_load) */
    if (t != buf) free(t);
  }
  if (!isfinite(x)) return NUM_RANGE;
  *out = x;
  return NUM_OK;
}

/* Messages are composed only on failure: a model may have millions of numbers. */
static int num_error(loader *L, const ynode *v, const char *field, int axis, int code) {
  char f[64];
  if (axis >= 0) {
    snprintf(f, sizeof f, "%s%s%c", field ? field : "", field ? " " : "", "xyz"[axis]);
    field = f;
  }
  const char *who = subject_buf(L, field);
  if (code == NUM_NONFINITE)
    return fail(L, v, "%s must be a finite number, got %s", who, describe(L, v));
  if (code == NUM_RANGE)
    return fail(L, v, "%s must be a finite number, got %s (out of range)", who, describe(L, v));
  return fail(L, v, "%s must be a number, got %s", who, describe(L, v));
}

static int get_num(loader *L, const ynode *v, const char *field, double *out) {
  int code = num_value(v, out);
  return code ? num_error(L, v, field, -1, code) : 0;
}

/* A whole number in [lo, hi]; `what` completes "must be ..." ("a whole node number"). */
static int get_int(loader *L, const ynode *v, const char *field, const char *what, long long lo,
                   long long hi, long long *out) {
  if (v->kind != Y_SCALAR || !v->plain || !int_syntax(v->u.text, v->len))
    return fail(L, v, "%s must be %s, got %s", subject_buf(L, field), what, describe(L, v));
  long long x;
  if (int_value(v, &x) || x < lo || x > hi)
    return fail(L, v, "%s: %s is out of range", subject_buf(L, field), describe(L, v));
  *out = x;
  return 0;
}

static int get_node_ref(loader *L, const ynode *v, const char *field, int *out) {
  long long x = 0;
  if (get_int(L, v, field, "a whole node number (counted from 1)", INT_MIN, INT_MAX, &x)) return 1;
  *out = (int)x;
  return 0;
}

/* [i, j]: two node numbers. */
static int get_pair(loader *L, const ynode *v, const char *field, int out[2]) {
  if (v->kind != Y_SEQ || v->len != 2)
    return fail(L, v, "%s must be a list of 2 node numbers [i, j], got %s", subject_buf(L, field),
                describe(L, v));
  const ynode *e = v->u.first;
  for (int k = 0; k < 2; k++, e = e->next) {
    long long x = 0;
    if (get_int(L, e, field, "a list of whole node numbers (counted from 1)", INT_MIN, INT_MAX, &x))
      return 1;
    out[k] = (int)x;
  }
  return 0;
}

/* [x, y, z] */
static int get_vec3(loader *L, const ynode *v, const char *field, double out[3]) {
  if (v->kind != Y_SEQ || v->len != 3)
    return fail(L, v, "%s must be a list of 3 numbers [x, y, z], got %s", subject_buf(L, field),
                describe(L, v));
  const ynode *e = v->u.first;
  for (int k = 0; k < 3; k++, e = e->next) {
    int code = num_value(e, &out[k]);
    if (code) return num_error(L, e, field, k, code);
  }
  return 0;
}

static int get_bool(loader *L, const ynode *v, const char *field, int *out) {
  if (v->kind == Y_SCALAR && v->plain) {
    if (text_is(v, "true") || text_is(v, "True") || text_is(v, "TRUE")) return *out = 1, 0;
    if (text_is(v, "false") || text_is(v, "False") || text_is(v, "FALSE")) return *out = 0, 0;
  }
  return fail(L, v, "%s must be true or false, got %s", subject_buf(L, field), describe(L, v));
}

/* ---- did you mean ----------------------------------------------------------------- */

static char lower(char c) {
  return c >= 'A' && c <= 'Z' ? (char)(c - 'A' + 'a') : c;
}

/* Optimal string alignment distance (a transposition counts 1), case-insensitive. */
static int edit_distance(const char *a, size_t na, const char *b) {
  enum { MAXB = 32 };
  size_t nb = strlen(b);
  if (nb >= MAXB || na > 64) return INT_MAX;
  int r0[MAXB + 1], r1[MAXB + 1], r2[MAXB + 1]; /* rows i-2, i-1, i */
  for (size_t j = 0; j <= nb; j++)
    r1[j] = (int)j, r0[j] = 0;
  for (size_t i = 1; i <= na; i++) {
    r2[0] = (int)i;
    for (size_t j = 1; j <= nb; j++) {
      int cost = lower(a[i - 1]) != lower(b[j - 1]);
      int d = r1[j] + 1;
      if (r2[j - 1] + 1 < d) d = r2[j - 1] + 1;
      if (r1[j - 1] + cost < d) d = r1[j - 1] + cost;
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1]) && r0[j - 2] + 1 < d)
        d = r0[j - 2] + 1;
      r2[j] = d;
    }
    memcpy(r0, r1, (nb + 1) * sizeof *r0);
    memcpy(r1, r2, (nb + 1) * sizeof *r1);
  }
  return r1[nb];
}

/* The closest name within a third of its length (1 or 2 edits), or NULL. */
static const char *suggest(const char *s, size_t n, const char *const *names, int count) {
  const char *best = NULL;
  int bd = INT_MAX;
  for (int i = 0; i < count; i++) {
    int len = (int)strlen(names[i]), thr = len / 3;
    if (thr < 1) thr = 1;
    if (thr > 2) thr = 2;
    int d = edit_distance(s, n, names[i]);
    if (d <= thr && d < bd) bd = d, best = names[i];
  }
  return best;
}

static void join_names(const char *const *names, int count, char *buf, size_t size) {
  buf[0] = 0;
  for (int i = 0; i < count; i++) {
    size_t k = strlen(buf);
    snprintf(buf + k, size - k, "%s%s", i == 0 ? "" : i == count - 1 ? " or " : ", ", names[i]);
  }
}

/* One of `names` (method: dp45, ...). */
static int get_enum(loader *L, const ynode *v, const char *field, const char *const *names,
                    int count, int *out) {
  char list[160], t[48];
  join_names(names, count, list, sizeof list);
  if (v->kind != Y_SCALAR || is_null(v))
    return fail(L, v, "%s must be one of %s, got %s", subject_buf(L, field), list, describe(L, v));
  for (int i = 0; i < count; i++)
    if (text_is(v, names[i])) return *out = i, 0;
  clip_text(v->u.text, v->len, t, sizeof t);
  const char *s = suggest(v->u.text, v->len, names, count);
  if (s)
    return fail(L, v, "%s: unknown value '%s'; did you mean '%s'?", subject_buf(L, field), t, s);
  return fail(L, v, "%s: unknown value '%s'; expected %s", subject_buf(L, field), t, list);
}

/* ---- mappings ---------------------------------------------------------------------- */

/* Value of the first key `name` in a mapping, or NULL. */
static const ynode *map_get(const ynode *map, const char *name) {
  if (!map || map->kind != Y_MAP) return NULL;
  for (const ynode *k = map->u.first; k && k->next; k = k->next->next)
    if (text_is(k, name)) return k->next;
  return NULL;
}

static const ynode *seq_nth(const ynode *seq, long i) {
  if (!seq || seq->kind != Y_SEQ || i < 0) return NULL;
  const ynode *e = seq->u.first;
  while (e && i-- > 0)
    e = e->next;
  return e;
}

/* Check a mapping's keys against `names` (at most 16): unknown keys (with a suggestion),
   duplicates, keys that are not text. vals[k] (and keys[k], may be NULL) receive the
   value (key) node of names[k], or NULL when absent. `field` names the mapping inside
   the current item (NULL: the item itself). */
static int map_keys(loader *L, const ynode *map, const char *field, const char *const *names,
                    int count, const ynode **vals, const ynode **keys) {
  const ynode *kn[16]; /* the largest mapping, the top level, has 13 keys */
  for (int i = 0; i < count; i++)
    vals[i] = NULL, kn[i] = NULL;
  for (const ynode *k = map->u.first; k && k->next; k = k->next->next) {
    if (k->kind != Y_SCALAR || is_null(k))
      return fail(L, k, "keys must be names, got %s", describe(L, k));
    int idx = -1;
    for (int i = 0; i < count && idx < 0; i++)
      if (text_is(k, names[i])) idx = i;
    if (idx >= 0 && !vals[idx]) {
      vals[idx] = k->next;
      kn[idx] = k;
      continue;
    }
    /* an error: compose the message */
    char in[160], t[48], list[256];
    int top = !L->item && !field;
    const char *kw = top ? "top-level " : "", *sep = top ? "" : " in ";
    in[0] = 0;
    if (!top) subject(L, field, in, sizeof in);
    clip_text(k->u.text, k->len, t, sizeof t);
    if (idx >= 0)
      return fail(L, k, "duplicate %skey '%s'%s%s (first given at line %d)", kw, t, sep, in,
                  kn[idx]->line);
    const char *s = suggest(k->u.text, k->len, names, count);
    if (s) return fail(L, k, "unknown %skey '%s'%s%s; did you mean '%s'?", kw, t, sep, in, s);
    join_names(names, count, list, sizeof list);
    return fail(L, k, "unknown %skey '%s'%s%s; expected %s", kw, t, sep, in, list);
  }
  if (keys)
    for (int i = 0; i < count; i++)
      keys[i] = kn[i];
  return 0;
}

static int need_map(loader *L, const ynode *v, const char *field, const char *shape) {
  if (v->kind == Y_MAP) return 0;
  return fail(L, v, "%s must be a mapping %s, got %s", subject_buf(L, field), shape,
              describe(L, v));
}

static int require(loader *L, const ynode *item, const ynode *v, const char *key) {
  if (v) return 0;
  return fail(L, item, "%s: missing required key '%s'", subject_buf(L, NULL), key);
}

/* Report a failed builder call at node n. */
static int builder_fail(loader *L, tsg_status st, const ynode *n) {
  if (st == TSG_ERR_INPUT) return fail(L, n, "%s", tsg_model_error(L->m));
  if (st == TSG_ERR_NOMEM) return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory"), 1;
  return fail_pos(L, st, n ? n->line : 1, n ? n->col : 1, "%s", tsg_status_string(st)), 1;
}

static int need_list(loader *L, const ynode *v, const char *what) {
  if (v->kind != Y_SEQ)
    return fail(L, v, "%s must be a list of %s, got %s", subject_buf(L, NULL), what,
                describe(L, v));
  if (v->len > LOAD_MAX_ITEMS) {
    fail_pos(L, TSG_ERR_TOO_LARGE, v->line, v->col, "%s has %u entries, more than the limit of %d",
             subject_buf(L, NULL), v->len, LOAD_MAX_ITEMS);
    return 1;
  }
  return 0;
}

/* ---- the schema ------------------------------------------------------------------- */

static const char *const top_names[] = {
    "format",      "name",   "description",     "nodes",  "bars",  "strings",
    "constraints", "loads",  "gravity",         "ground", "fluid", "initial_velocities",
    "simulation",  "output", "string_diameter", "masses"};
enum {
  T_FORMAT,
  T_NAME,
  T_DESCRIPTION,
  T_NODES,
  T_BARS,
  T_STRINGS,
  T_CONSTRAINTS,
  T_LOADS,
  T_GRAVITY,
  T_GROUND,
  T_FLUID,
  T_VELOCITIES,
  T_SIMULATION,
  T_OUTPUT,
  T_STRING_DIAMETER,
  T_MASSES,
  T_COUNT
};

static int load_nodes(loader *L, const ynode *v) {
  L->item = "nodes", L->index = 0;
  if (need_list(L, v, "[x, y, z] coordinates")) return 1;
  L->item = "node";
  int i = 0;
  for (const ynode *e = v->u.first; e; e = e->next, i++) {
    double x[3];
    L->index = i + 1;
    if (get_vec3(L, e, NULL, x)) return 1;
    tsg_status st = tsg_model_add_node(L->m, x, NULL);
    if (st) return builder_fail(L, st, e);
  }
  L->n_nodes = i;
  return 0;
}

static const char *const bar_names[] = {"nodes", "mass", "diameter"};
enum { B_NODES, B_MASS, B_DIAMETER, B_COUNT };

static int load_bars(loader *L, const ynode *v) {
  L->item = "bars", L->index = 0;
  if (need_list(L, v, "bars {nodes: [i, j], mass: kg, diameter: m}")) return 1;
  L->item = "bar";
  int i = 0;
  for (const ynode *e = v->u.first; e; e = e->next, i++) {
    const ynode *f[B_COUNT];
    tsg_bar_def b = tsg_default_bar();
    L->index = i + 1;
    if (need_map(L, e, NULL, "{nodes: [i, j], mass: kg, diameter: m}") ||
        map_keys(L, e, NULL, bar_names, B_COUNT, f, NULL) || require(L, e, f[B_NODES], "nodes") ||
        require(L, e, f[B_MASS], "mass") || require(L, e, f[B_DIAMETER], "diameter") ||
        get_pair(L, f[B_NODES], "nodes", b.nodes) || get_num(L, f[B_MASS], "mass", &b.mass) ||
        get_num(L, f[B_DIAMETER], "diameter", &b.diameter))
      return 1;
    tsg_status st = tsg_model_add_bar(L->m, &b);
    if (st) return builder_fail(L, st, e);
  }
  return 0;
}

static const char *const string_names[] = {"nodes",        "stiffness",     "damping",
                                           "rest_length",  "force_density", "prestrain",
                                           "strain_limit", "diameter"};
enum { S_NODES, S_STIFFNESS, S_DAMPING, S_REST, S_FDENS, S_PRESTRAIN, S_LIMIT, S_DIA, S_COUNT };

/* The later of two nodes in the file. */
static const ynode *later(const ynode *a, const ynode *b) {
  if (!a) return b;
  if (!b) return a;
  return (b->line > a->line || (b->line == a->line && b->col > a->col)) ? b : a;
}

static int load_strings(loader *L, const ynode *v) {
  L->item = "strings", L->index = 0;
  if (need_list(L, v, "strings {nodes: [i, j], stiffness: N/m, ...}")) return 1;
  L->item = "string";
  int i = 0;
  for (const ynode *e = v->u.first; e; e = e->next, i++) {
    const ynode *f[S_COUNT] = {0}, *k[S_COUNT] = {0};
    tsg_string_def s = tsg_default_string();
    s.diameter = L->string_diameter;
    L->index = i + 1;
    if (need_map(L, e, NULL, "{nodes: [i, j], stiffness: N/m, ...}") ||
        map_keys(L, e, NULL, string_names, S_COUNT, f, k) || require(L, e, f[S_NODES], "nodes") ||
        require(L, e, f[S_STIFFNESS], "stiffness") || get_pair(L, f[S_NODES], "nodes", s.nodes) ||
        get_num(L, f[S_STIFFNESS], "stiffness", &s.stiffness) ||
        (f[S_DAMPING] && get_num(L, f[S_DAMPING], "damping", &s.damping)) ||
        (f[S_LIMIT] && get_num(L, f[S_LIMIT], "strain_limit", &s.strain_limit)) ||
        (f[S_DIA] && get_num(L, f[S_DIA], "diameter", &s.diameter)))
      return 1;
    /* at most one way of giving the rest length; none: prestrain 0 (the default) */
    const ynode *given[3];
    int ng = 0, rest = -1;
    for (int q = S_REST; q <= S_PRESTRAIN; q++)
      if (k[q]) given[ng++] = k[q], rest = q;
    if (ng > 1) {
      for (int a = 1; a < ng; a++) /* sort by position: point at the second one in the file */
        for (int b = a; b > 0 && later(given[b - 1], given[b]) == given[b - 1]; b--) {
          const ynode *x = given[b];
          given[b] = given[b - 1];
          given[b - 1] = x;
        }
      char a[48], b[48];
      clip_text(given[0]->u.text, given[0]->len, a, sizeof a);
      clip_text(given[1]->u.text, given[1]->len, b, sizeof b);
      return fail(L, given[1],
                  "%s: give only one of rest_length, force_density and prestrain (%s and %s are "
                  "both given)",
                  subject_buf(L, NULL), a, b);
    }
    if (rest >= 0) {
      s.rest_kind = rest == S_REST    ? TSG_REST_LENGTH
                    : rest == S_FDENS ? TSG_FORCE_DENSITY
                                      : TSG_PRESTRAIN;
      if (get_num(L, f[rest], string_names[rest], &s.rest_value)) return 1;
    }
    tsg_status st = tsg_model_add_string(L->m, &s);
    if (st) return builder_fail(L, st, e);
  }
  return 0;
}

static const char *const cons_names[] = {"fix", "pin", "at", "axes", "friction"};
enum { C_FIX, C_PIN, C_AT, C_AXES, C_FRICTION, C_COUNT };

static int get_axes(loader *L, const ynode *v, unsigned *axes) {
  static const char *const axis_names[] = {"x", "y", "z"};
  if (v->kind != Y_SEQ || v->len == 0)
    return fail(L, v, "%s must be a non-empty list of axes such as [x, z], got %s",
                subject_buf(L, "axes"), describe(L, v));
  *axes = 0;
  for (const ynode *e = v->u.first; e; e = e->next) {
    char t[48];
    int a = -1;
    if (e->kind != Y_SCALAR)
      return fail(L, e, "%s must list the axes x, y, z, got %s", subject_buf(L, "axes"),
                  describe(L, e));
    for (int k = 0; k < 3; k++)
      if (text_is(e, axis_names[k])) a = k;
    clip_text(e->u.text, e->len, t, sizeof t);
    if (a < 0)
      return fail(L, e, "%s: unknown axis '%s'; expected x, y or z", subject_buf(L, "axes"), t);
    if (*axes & (1u << a)) return fail(L, e, "%s names %s twice", subject_buf(L, "axes"), t);
    *axes |= 1u << a;
  }
  return 0;
}

static int load_constraints(loader *L, const ynode *v) {
  L->item = "constraints", L->index = 0;
  if (need_list(L, v, "constraints {fix: i} or {pin: [i, j]}")) return 1;
  L->item = "constraint";
  int i = 0;
  for (const ynode *e = v->u.first; e; e = e->next, i++) {
    const ynode *f[C_COUNT] = {0}, *k[C_COUNT] = {0};
    tsg_constraint_def c = tsg_default_constraint();
    L->index = i + 1;
    if (need_map(L, e, NULL, "{fix: i, ...} or {pin: [i, j], ...}") ||
        map_keys(L, e, NULL, cons_names, C_COUNT, f, k))
      return 1;
    if (f[C_FIX] && f[C_PIN])
      return fail(L, later(k[C_FIX], k[C_PIN]), "%s: give either fix or pin, not both",
                  subject_buf(L, NULL));
    if (!f[C_FIX] && !f[C_PIN])
      return fail(L, e, "%s needs 'fix: NODE' or 'pin: [NODE, NODE]'", subject_buf(L, NULL));
    if (f[C_FIX]) {
      c.kind = TSG_FIX;
      if (get_node_ref(L, f[C_FIX], "fix", &c.nodes[0])) return 1;
      if (f[C_AT]) {
        if (get_vec3(L, f[C_AT], "at", c.at)) return 1;
        c.has_at = 1;
      }
      if (f[C_AXES] && get_axes(L, f[C_AXES], &c.axes)) return 1;
    } else {
      c.kind = TSG_PIN;
      if (get_pair(L, f[C_PIN], "pin", c.nodes)) return 1;
      for (int x = C_AT; x <= C_AXES; x++)
        if (k[x])
          return fail(L, k[x], "%s: '%s' applies to fix constraints only", subject_buf(L, NULL),
                      cons_names[x]);
    }
    if (f[C_FRICTION] && get_num(L, f[C_FRICTION], "friction", &c.friction)) return 1;
    tsg_status st = tsg_model_add_constraint(L->m, &c);
    if (st) return builder_fail(L, st, e);
  }
  return 0;
}

static const char *const load_names[] = {"node", "force"};

static int load_loads(loader *L, const ynode *v) {
  L->item = "loads", L->index = 0;
  if (need_list(L, v, "loads {node: i, force: [fx, fy, fz]}")) return 1;
  L->item = "load";
  int i = 0;
  for (const ynode *e = v->u.first; e; e = e->next, i++) {
    const ynode *f[2];
    int node = 0;
    double force[3];
    L->index = i + 1;
    if (need_map(L, e, NULL, "{node: i, force: [fx, fy, fz]}") ||
        map_keys(L, e, NULL, load_names, 2, f, NULL) || require(L, e, f[0], "node") ||
        require(L, e, f[1], "force") || get_node_ref(L, f[0], "node", &node) ||
        get_vec3(L, f[1], "force", force))
      return 1;
    tsg_status st = tsg_model_add_load(L->m, node, force);
    if (st) return builder_fail(L, st, e);
  }
  return 0;
}

static const char *const mass_names[] = {"node", "mass", "diameter"};

static int load_masses(loader *L, const ynode *v) {
  L->item = "masses", L->index = 0;
  if (need_list(L, v, "masses {node: i, mass: kg, diameter: m}")) return 1;
  L->item = "mass";
  int i = 0;
  for (const ynode *e = v->u.first; e; e = e->next, i++) {
    const ynode *f[3];
    tsg_mass_def pm = {0, 0.0, 0.0};
    L->index = i + 1;
    if (need_map(L, e, NULL, "{node: i, mass: kg, diameter: m}") ||
        map_keys(L, e, NULL, mass_names, 3, f, NULL) || require(L, e, f[0], "node") ||
        require(L, e, f[1], "mass") || get_node_ref(L, f[0], "node", &pm.node) ||
        get_num(L, f[1], "mass", &pm.mass) || (f[2] && get_num(L, f[2], "diameter", &pm.diameter)))
      return 1;
    tsg_status st = tsg_model_add_mass(L->m, &pm);
    if (st) return builder_fail(L, st, e);
  }
  return 0;
}

static const char *const vel_names[] = {"node", "velocity"};

/* Either one [vx, vy, vz] per node, or {node: i, velocity: [vx, vy, vz]} entries. */
static int load_velocities(loader *L, const ynode *v) {
  L->item = "initial_velocities", L->index = 0;
  if (need_list(L, v, "[vx, vy, vz] (one per node) or {node: i, velocity: [vx, vy, vz]}")) return 1;
  if (!v->u.first) return 0;
  if (v->u.first->kind == Y_SCALAR)
    return fail(L, v->u.first,
                "initial_velocities entries must be lists [vx, vy, vz] or mappings {node: i, "
                "velocity: [vx, vy, vz]}, got %s",
                describe(L, v->u.first));
  int mapping_form = v->u.first->kind == Y_MAP;
  if (!mapping_form && v->len != (unsigned)L->n_nodes)
    return fail(L, v,
                "initial_velocities lists %u velocities, but the model has %d nodes (give one per "
                "node, or entries {node: i, velocity: [vx, vy, vz]})",
                v->len, L->n_nodes);
  int *seen = NULL; /* mapping form: line of the entry that gave node i's velocity */
  if (mapping_form) {
    seen = arena_alloc(L, sizeof(int) * ((size_t)L->n_nodes + 1));
    if (!seen) return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory"), 1;
    memset(seen, 0, sizeof(int) * ((size_t)L->n_nodes + 1));
  }
  L->item = "initial velocity";
  int i = 0;
  for (const ynode *e = v->u.first; e; e = e->next, i++) {
    double vel[3];
    int node = i + 1;
    const ynode *at = e;
    L->index = i + 1;
    if (mapping_form) {
      const ynode *f[2];
      if (need_map(L, e, NULL, "{node: i, velocity: [vx, vy, vz]} like the first entry") ||
          map_keys(L, e, NULL, vel_names, 2, f, NULL) || require(L, e, f[0], "node") ||
          require(L, e, f[1], "velocity") || get_node_ref(L, f[0], "node", &node) ||
          get_vec3(L, f[1], "velocity", vel))
        return 1;
      at = f[0];
      if (node >= 1 && node <= L->n_nodes) {
        if (seen[node])
          return fail(L, f[0], "initial velocity of node %d is given twice (first at line %d)",
                      node, seen[node]);
        seen[node] = f[0]->line;
      }
    } else {
      if (e->kind != Y_SEQ)
        return fail(L, e, "%s must be a list [vx, vy, vz] like the first one, got %s",
                    subject_buf(L, NULL), describe(L, e));
      if (get_vec3(L, e, NULL, vel)) return 1;
    }
    tsg_status st = tsg_model_set_initial_velocity(L->m, node, vel);
    if (st) return builder_fail(L, st, at);
  }
  return 0;
}

static const char *const ground_names[] = {"height", "stiffness", "damping",
                                           "clamp",  "friction",  "slip_velocity"};

static int load_ground(loader *L, const ynode *v) {
  L->item = "ground", L->index = 0;
  if (is_null(v)) return 0; /* ground: null = no ground */
  const ynode *f[6];
  tsg_ground_def g = tsg_default_ground();
  g.enabled = 1;
  if (need_map(L, v, NULL, "{height, stiffness, damping, clamp} or null") ||
      map_keys(L, v, NULL, ground_names, 6, f, NULL) ||
      (f[0] && get_num(L, f[0], "height", &g.height)) ||
      (f[1] && get_num(L, f[1], "stiffness", &g.stiffness)) ||
      (f[2] && get_num(L, f[2], "damping", &g.damping)) ||
      (f[3] && get_bool(L, f[3], "clamp", &g.clamp)) ||
      (f[4] && get_num(L, f[4], "friction", &g.friction)) ||
      (f[5] && get_num(L, f[5], "slip_velocity", &g.slip_velocity)))
    return 1;
  tsg_status st = tsg_model_set_ground(L->m, &g);
  return st ? builder_fail(L, st, v) : 0;
}

static const char *const fluid_names[] = {
    "density", "viscosity", "velocity", "coefficients",     "buoyancy", "flow",
    "shear",   "wave",      "strip",    "added_mass_model", "surface"};
enum {
  F_DENSITY,
  F_VISCOSITY,
  F_VELOCITY,
  F_COEF,
  F_BUOYANCY,
  F_FLOW,
  F_SHEAR,
  F_WAVE,
  F_STRIP,
  F_AMODEL,
  F_SURFACE,
  F_COUNT
};
static const char *const amodel_names[] = {"crossflow", "kirchhoff", "morison", "paper"};
static const char *const coef_names[] = {"tangential", "pressure", "added_mass", "coupling"};
static const char *const flow_names[] = {"uniform", "shear", "wave"};
static const char *const shear_names[] = {"z0", "height"};
static const char *const wave_names[] = {"height", "period", "surface"};

static int load_fluid(loader *L, const ynode *v) {
  L->item = "fluid", L->index = 0;
  if (is_null(v) || text_is(v, "none")) return 0; /* vacuum */
  const ynode *f[F_COUNT] = {0}, *k[F_COUNT] = {0}, *c[4] = {0}, *s[2] = {0}, *w[3] = {0};
  tsg_fluid_def d = tsg_default_fluid();
  int flow = TSG_FLOW_UNIFORM, amodel = (int)d.added_mass_model;
  d.enabled = 1;
  if (need_map(L, v, NULL, "{density, viscosity, velocity, ...} or none") ||
      map_keys(L, v, NULL, fluid_names, F_COUNT, f, k) ||
      (f[F_DENSITY] && get_num(L, f[F_DENSITY], "density", &d.density)) ||
      (f[F_VISCOSITY] && get_num(L, f[F_VISCOSITY], "viscosity", &d.viscosity)) ||
      (f[F_VELOCITY] && get_vec3(L, f[F_VELOCITY], "velocity", d.velocity)) ||
      (f[F_BUOYANCY] && get_bool(L, f[F_BUOYANCY], "buoyancy", &d.buoyancy)) ||
      (f[F_STRIP] && get_bool(L, f[F_STRIP], "strip", &d.strip)) ||
      (f[F_FLOW] && get_enum(L, f[F_FLOW], "flow", flow_names, 3, &flow)) ||
      (f[F_AMODEL] && get_enum(L, f[F_AMODEL], "added_mass_model", amodel_names, 4, &amodel)) ||
      (f[F_SURFACE] && get_num(L, f[F_SURFACE], "surface", &d.surface)))
    return 1;
  d.flow = (tsg_flow_kind)flow;
  d.added_mass_model = (tsg_added_mass_model)amodel;
  d.has_surface = f[F_SURFACE] != NULL;
  if (f[F_COEF]) {
    double *dst[4] = {&d.c_tangential, &d.c_pressure, &d.c_added_mass, &d.c_coupling};
    if (need_map(L, f[F_COEF], "coefficients", "{tangential, pressure, added_mass, coupling}") ||
        map_keys(L, f[F_COEF], "coefficients", coef_names, 4, c, NULL))
      return 1;
    for (int i = 0; i < 4; i++)
      if (c[i] && get_num(L, c[i], coef_names[i], dst[i])) return 1;
  }
  /* a shear or wave block for another flow kind is a mistake, not something to ignore */
  if (f[F_SHEAR]) {
    if (flow != TSG_FLOW_SHEAR)
      return fail(L, k[F_SHEAR], "fluid: 'shear' is given, but flow is %s (add flow: shear)",
                  flow_names[flow]);
    if (need_map(L, f[F_SHEAR], "shear", "{z0: m, height: m}") ||
        map_keys(L, f[F_SHEAR], "shear", shear_names, 2, s, NULL) ||
        (s[0] && get_num(L, s[0], "shear: z0", &d.shear_z0)) ||
        (s[1] && get_num(L, s[1], "shear: height", &d.shear_height)))
      return 1;
  }
  if (f[F_WAVE]) {
    if (flow != TSG_FLOW_WAVE)
      return fail(L, k[F_WAVE], "fluid: 'wave' is given, but flow is %s (add flow: wave)",
                  flow_names[flow]);
    if (need_map(L, f[F_WAVE], "wave", "{height: m, period: s, surface: m}") ||
        map_keys(L, f[F_WAVE], "wave", wave_names, 3, w, NULL) ||
        (w[0] && get_num(L, w[0], "wave: height", &d.wave_height)) ||
        (w[1] && get_num(L, w[1], "wave: period", &d.wave_period)) ||
        (w[2] && get_num(L, w[2], "wave: surface", &d.wave_depth_z0)))
      return 1;
    if (d.has_surface && !w[2]) d.wave_depth_z0 = d.surface; /* one still-water level */
  }
  if (d.has_surface && !f[F_BUOYANCY]) d.buoyancy = 1; /* a free surface floats what it wets */
  tsg_status st = tsg_model_set_fluid(L->m, &d);
  return st ? builder_fail(L, st, v) : 0;
}

static const char *const sim_names[] = {"t_end",    "output_dt", "method",  "rtol",
                                        "atol",     "solver",    "project", "max_steps",
                                        "min_step", "max_drift"};
enum { O_TEND, O_DT, O_METHOD, O_RTOL, O_ATOL, O_SOLVER, O_PROJECT, O_STEPS, O_MIN, O_DRIFT, O_N };
/* The method and solver names of the one table (src/core/names.c); at most 16 of each. */
static int method_names(const char **names) {
  int n = 0;
  while (n < 16 && tsg_method_name((tsg_method)n))
    names[n] = tsg_method_name((tsg_method)n), n++;
  return n;
}
static int solver_names(const char **names) {
  int n = 0;
  while (n < 16 && tsg_solver_name((tsg_solver)n))
    names[n] = tsg_solver_name((tsg_solver)n), n++;
  return n;
}

static int load_simulation(loader *L, const ynode *v) {
  L->item = "simulation", L->index = 0;
  const char *mnames[16], *snames[16];
  const int nm = method_names(mnames), nsv = solver_names(snames);
  const ynode *f[O_N];
  tsg_sim_options o = tsg_default_sim_options();
  int method = (int)o.method, solver = (int)o.solver;
  long long steps = o.max_steps;
  if (need_map(L, v, NULL, "{t_end, output_dt, method, ...}") ||
      map_keys(L, v, NULL, sim_names, O_N, f, NULL) ||
      (f[O_TEND] && get_num(L, f[O_TEND], "t_end", &o.t_end)) ||
      (f[O_DT] && get_num(L, f[O_DT], "output_dt", &o.output_dt)) ||
      (f[O_METHOD] && get_enum(L, f[O_METHOD], "method", mnames, nm, &method)) ||
      (f[O_RTOL] && get_num(L, f[O_RTOL], "rtol", &o.rtol)) ||
      (f[O_ATOL] && get_num(L, f[O_ATOL], "atol", &o.atol)) ||
      (f[O_SOLVER] && get_enum(L, f[O_SOLVER], "solver", snames, nsv, &solver)) ||
      (f[O_PROJECT] && get_bool(L, f[O_PROJECT], "project", &o.project)) ||
      (f[O_STEPS] &&
       get_int(L, f[O_STEPS], "max_steps", "a whole number", LONG_MIN, LONG_MAX, &steps)) ||
      (f[O_MIN] && get_num(L, f[O_MIN], "min_step", &o.min_step)) ||
      (f[O_DRIFT] && get_num(L, f[O_DRIFT], "max_drift", &o.max_drift)))
    return 1;
  o.method = (tsg_method)method;
  o.solver = (tsg_solver)solver;
  o.max_steps = (long)steps;
  tsg_status st = tsg_model_set_sim_options(L->m, &o);
  return st ? builder_fail(L, st, v) : 0;
}

/* output: {format, quantities, nodes, strings, bars, vtk} (docs/outputs.md; H6) */
static const char *const output_names[] = {"format",  "quantities", "nodes",
                                           "strings", "bars",       "vtk"};
enum { U_FORMAT, U_QUANT, U_NODES, U_STRINGS, U_BARS, U_VTK, U_N };
static const char *const format_names[] = {"auto", "csv", "hdf5"};
static const char *const quantity_names[] = {"positions",  "velocities",        "tensions",
                                             "bar_forces", "constraint_forces", "fluid_forces",
                                             "energy",     "contacts"};

/* A list of 1-based member numbers up to @p max (arena memory). */
static int get_members(loader *L, const ynode *v, const char *field, int max, const int **out,
                       int *n) {
  if (v->kind != Y_SEQ)
    return fail(L, v, "%s must be a list of 1-based numbers, got %s", subject_buf(L, field),
                describe(L, v));
  int *ids = arena_alloc(L, sizeof(int) * v->len + 1), k = 0;
  if (!ids) return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory"), 1;
  for (const ynode *e = v->u.first; e; e = e->next) {
    long long x = 0;
    if (get_int(L, e, field, "a 1-based number", 1, max, &x)) return 1;
    ids[k++] = (int)x;
  }
  *out = ids, *n = k;
  return 0;
}

static int get_quantities(loader *L, const ynode *v, unsigned *q) {
  int one = v->kind == Y_SCALAR, idx = 0;
  if (!one && v->kind != Y_SEQ)
    return fail(L, v, "output: quantities must be a list of names, got %s", describe(L, v));
  *q = 0;
  for (const ynode *e = one ? v : v->u.first; e; e = one ? NULL : e->next) {
    if (get_enum(L, e, "quantities", quantity_names, 8, &idx)) return 1;
    *q |= 1u << idx;
  }
  return 0;
}

static int load_output(loader *L, const ynode *v, int bars, int strings) {
  L->item = "output", L->index = 0;
  const ynode *f[U_N];
  tsg_output_options o;
  tsg_model_output_options(L->m, &o);
  int format = (int)o.format;
  if (need_map(L, v, NULL, "{format, quantities, nodes, vtk, ...}") ||
      map_keys(L, v, NULL, output_names, U_N, f, NULL) ||
      (f[U_FORMAT] && get_enum(L, f[U_FORMAT], "format", format_names, 3, &format)) ||
      (f[U_QUANT] && get_quantities(L, f[U_QUANT], &o.quantities)) ||
      (f[U_NODES] && get_members(L, f[U_NODES], "nodes", L->n_nodes, &o.nodes, &o.n_nodes)) ||
      (f[U_STRINGS] &&
       get_members(L, f[U_STRINGS], "strings", strings, &o.strings, &o.n_strings)) ||
      (f[U_BARS] && get_members(L, f[U_BARS], "bars", bars, &o.bars, &o.n_bars)) ||
      (f[U_VTK] && get_bool(L, f[U_VTK], "vtk", &o.vtk)))
    return 1;
  o.format = (tsg_output_format)format;
  tsg_status st = tsg_model_set_output_options(L->m, &o);
  return st ? builder_fail(L, st, v) : 0;
}

static int load_text(loader *L, const ynode *v, const char *key) {
  L->item = key, L->index = 0;
  if (v->kind == Y_SCALAR) return 0;
  return fail(L, v, "%s must be text, got %s", key, describe(L, v));
}

static int load_root(loader *L) {
  const ynode *r = L->root, *f[T_COUNT];
  L->item = NULL, L->index = 0;
  if (!r || (r->kind == Y_SCALAR && is_null(r)))
    return fail(L, r, "the file holds no model (it should start with 'format: tsgflow/1')");
  if (r->kind != Y_MAP)
    return fail(L, r, "the top level must be a mapping of keys (format, nodes, bars, ...), got %s",
                describe(L, r));
  /* the format first: a file of another kind or version gets that message, not a list of
     unknown keys */
  const ynode *fmt = map_get(r, "format");
  if (!fmt) return fail(L, r, "missing required key 'format' (expected format: tsgflow/1)");
  if (!text_is(fmt, "tsgflow/1")) {
    if (fmt->kind == Y_SCALAR && fmt->len > 8 && !memcmp(fmt->u.text, "tsgflow/", 8))
      return fail(L, fmt, "unsupported format version %s; this tsgflow reads tsgflow/1",
                  describe(L, fmt));
    return fail(L, fmt, "unknown format %s; expected tsgflow/1", describe(L, fmt));
  }
  if (map_keys(L, r, NULL, top_names, T_COUNT, f, NULL)) return 1;
  if (!f[T_NODES]) return fail(L, r, "missing required key 'nodes' (the list of node coordinates)");
  if (!f[T_BARS]) return fail(L, r, "missing required key 'bars' (the list of bars)");
  if ((f[T_NAME] && load_text(L, f[T_NAME], "name")) ||
      (f[T_DESCRIPTION] && load_text(L, f[T_DESCRIPTION], "description")) ||
      (f[T_STRING_DIAMETER] &&
       (L->item = NULL, L->index = 0,
        get_num(L, f[T_STRING_DIAMETER], "string_diameter", &L->string_diameter))) ||
      load_nodes(L, f[T_NODES]) || load_bars(L, f[T_BARS]) ||
      (f[T_STRINGS] && load_strings(L, f[T_STRINGS])) ||
      (f[T_CONSTRAINTS] && load_constraints(L, f[T_CONSTRAINTS])) ||
      (f[T_LOADS] && load_loads(L, f[T_LOADS])) || (f[T_MASSES] && load_masses(L, f[T_MASSES])) ||
      (f[T_VELOCITIES] && load_velocities(L, f[T_VELOCITIES])) ||
      (f[T_GROUND] && load_ground(L, f[T_GROUND])) || (f[T_FLUID] && load_fluid(L, f[T_FLUID])) ||
      (f[T_SIMULATION] && load_simulation(L, f[T_SIMULATION])) ||
      (f[T_OUTPUT] &&
       load_output(L, f[T_OUTPUT], (int)f[T_BARS]->len, f[T_STRINGS] ? (int)f[T_STRINGS]->len : 0)))
    return 1;
  if (f[T_GRAVITY]) {
    double g[3];
    L->item = "gravity", L->index = 0;
    if (get_vec3(L, f[T_GRAVITY], NULL, g)) return 1;
    tsg_status st = tsg_model_set_gravity(L->m, g);
    if (st) return builder_fail(L, st, f[T_GRAVITY]);
  }
  return 0;
}

/* ---- where a finalize error is in the file ---------------------------------------- */

/* For a "nodes" field: the element of [i, j] that is out of range, else the list. */
static const ynode *bad_ref(const loader *L, const ynode *list) {
  if (!list || list->kind != Y_SEQ) return list;
  for (const ynode *e = list->u.first; e; e = e->next) {
    long long x;
    if (e->kind == Y_SCALAR && int_syntax(e->u.text, e->len) && !int_value(e, &x) &&
        (x < 1 || x > L->n_nodes))
      return e;
  }
  return list;
}

/* The initial_velocities entry for node index+1 (the last one that names it). */
static const ynode *velocity_entry(const ynode *vs, int index) {
  if (!vs || vs->kind != Y_SEQ || !vs->u.first) return vs;
  if (vs->u.first->kind != Y_MAP) return seq_nth(vs, index);
  const ynode *found = vs;
  for (const ynode *e = vs->u.first; e; e = e->next) {
    const ynode *n = map_get(e, "node");
    long long x;
    if (n && n->kind == Y_SCALAR && int_syntax(n->u.text, n->len) && !int_value(n, &x) &&
        x == (long long)index + 1)
      found = e;
  }
  return found;
}

static const ynode *error_site(const loader *L) {
  tsg_item_kind kind = TSG_ITEM_NONE;
  int index = -1;
  const char *field = "";
  const ynode *r = L->root, *sec = NULL, *item = NULL, *v = NULL;
  tsg_model_error_site(L->m, &kind, &index, &field);
  if (!field) field = "";
  switch (kind) {
  case TSG_ITEM_NODE:
    sec = map_get(r, "nodes");
    return seq_nth(sec, index) ? seq_nth(sec, index) : sec;
  case TSG_ITEM_BAR:
  case TSG_ITEM_STRING:
  case TSG_ITEM_CONSTRAINT:
  case TSG_ITEM_LOAD:
    sec = map_get(r, kind == TSG_ITEM_BAR      ? "bars"
                     : kind == TSG_ITEM_STRING ? "strings"
                     : kind == TSG_ITEM_LOAD   ? "loads"
                                               : "constraints");
    item = seq_nth(sec, index);
    if (!item) return sec;
    if (!strcmp(field, "nodes")) {
      /* model.c names node references "nodes" for every kind of item */
      if (kind == TSG_ITEM_CONSTRAINT)
        v = map_get(item, "pin") ? map_get(item, "pin") : map_get(item, "fix");
      else if (kind == TSG_ITEM_LOAD)
        v = map_get(item, "node");
      else
        v = map_get(item, "nodes");
      return v ? bad_ref(L, v) : item;
    }
    if (kind == TSG_ITEM_CONSTRAINT && !strcmp(field, "pin") && !map_get(item, "pin"))
      field = "fix";
    v = field[0] ? map_get(item, field) : NULL;
    return v ? v : item;
  case TSG_ITEM_MASS:
    item = seq_nth(map_get(r, "masses"), index);
    v = item && field[0] ? map_get(item, field) : NULL;
    return v ? v : item ? item : map_get(r, "masses");
  case TSG_ITEM_VELOCITY:
    return velocity_entry(map_get(r, "initial_velocities"), index);
  case TSG_ITEM_GRAVITY:
    return map_get(r, "gravity");
  case TSG_ITEM_GROUND:
  case TSG_ITEM_SIMULATION:
    sec = map_get(r, kind == TSG_ITEM_GROUND ? "ground" : "simulation");
    v = field[0] ? map_get(sec, field) : NULL;
    return v ? v : sec;
  case TSG_ITEM_FLUID:
    sec = map_get(r, "fluid");
    if (!field[0]) return sec;
    if ((v = map_get(sec, field)) != NULL) return v;
    if ((v = map_get(map_get(sec, "coefficients"), field)) != NULL) return v;
    if ((!strcmp(field, "shear") || !strcmp(field, "wave")) && (v = map_get(sec, "flow")) != NULL)
      return v;
    return sec;
  default:
    return NULL;
  }
}

/* ---- reading and parsing ---------------------------------------------------------- */

static tsg_status read_all(loader *L, char **out, size_t *out_len) {
  FILE *f = tsgi_open_input(L->path); /* never blocks on a FIFO: src/io/prescan.c */
  if (!f) return fail_pos(L, TSG_ERR_IO, 0, 0, "cannot open: %s", tsgi_open_error(errno));
  struct stat sb;
  size_t cap = 4096, len = 0;
  if (fstat(fileno(f), &sb) == 0) {
    if (S_ISDIR(sb.st_mode)) {
      fclose(f);
      return fail_pos(L, TSG_ERR_IO, 0, 0, "cannot open: %s", strerror(EISDIR));
    }
    if (S_ISREG(sb.st_mode)) {
      if ((unsigned long long)sb.st_size > LOAD_MAX_BYTES) {
        fclose(f);
        return fail_pos(L, TSG_ERR_TOO_LARGE, 0, 0,
                        "the file is too large (%lld bytes; the limit is 64 MiB)",
                        (long long)sb.st_size);
      }
      cap = (size_t)sb.st_size + 1;
    }
  }
  char *buf = malloc(cap);
  if (!buf) {
    fclose(f);
    return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory");
  }
  for (;;) {
    if (len == cap) { /* not a regular file, or it grew: read on, up to the limit */
      size_t nc = cap * 2 > LOAD_MAX_BYTES + 1 ? LOAD_MAX_BYTES + 1 : cap * 2;
      char *nb = nc > cap ? realloc(buf, nc) : NULL;
      if (!nb) {
        free(buf);
        fclose(f);
        if (nc <= cap)
          return fail_pos(L, TSG_ERR_TOO_LARGE, 0, 0,
                          "the file is too large (the limit is 64 MiB)");
        return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory");
      }
      buf = nb;
      cap = nc;
    }
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (got == 0) break;
  }
  int rerr = ferror(f) ? errno : 0;
  fclose(f);
  if (rerr) {
    free(buf);
    return fail_pos(L, TSG_ERR_IO, 0, 0, "cannot read: %s", strerror(rerr));
  }
  if (len > LOAD_MAX_BYTES) {
    free(buf);
    return fail_pos(L, TSG_ERR_TOO_LARGE, 0, 0, "the file is too large (the limit is 64 MiB)");
  }
  if (len == cap) {
    char *nb = realloc(buf, len + 1);
    if (!nb) {
      free(buf);
      return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory");
    }
    buf = nb;
  }
  buf[len] = 0; /* libfyaml's scalar text formatting may look one byte past the end */
  *out = buf;
  *out_len = len;
  return TSG_OK;
}

/* libfyaml stops silently at a NUL byte and skips some malformed UTF-8: check first, so
   that no part of a file is ignored. Positions count code points, as libfyaml does. */
static int check_text(loader *L, const char *buf, size_t len) {
  int line = 1, col = 1;
  size_t i = 0;
  while (i < len) {
    unsigned char c = (unsigned char)buf[i];
    size_t n = c < 0x80             ? 1
               : (c & 0xE0) == 0xC0 ? 2
               : (c & 0xF0) == 0xE0 ? 3
               : (c & 0xF8) == 0xF0 ? 4
                                    : 0;
    int ok = n > 0 && i + n <= len;
    for (size_t k = 1; ok && k < n; k++)
      ok = ((unsigned char)buf[i + k] & 0xC0) == 0x80;
    if (ok && n > 1) { /* no overlong forms, surrogates or code points beyond U+10FFFF */
      unsigned long cp = c & (0x7Fu >> n);
      for (size_t k = 1; k < n; k++)
        cp = (cp << 6) | ((unsigned char)buf[i + k] & 0x3Fu);
      ok = !(cp < (n == 2   ? 0x80ul
                   : n == 3 ? 0x800ul
                            : 0x10000ul)) &&
           !(cp >= 0xD800ul && cp <= 0xDFFFul) && cp <= 0x10FFFFul;
    }
    if (!ok) {
      fail_pos(L, TSG_ERR_INPUT, line, col,
               "invalid UTF-8 byte 0x%02x (a model file is UTF-8 text)", c);
      return 1;
    }
    if (c == 0) {
      fail_pos(L, TSG_ERR_INPUT, line, col, "NUL byte in the file (a model file is text)");
      return 1;
    }
    if (c == '\n')
      line++, col = 1;
    else
      col++;
    i += n;
  }
  return 0;
}

static void diag_output(struct fy_diag *diag, void *user, const char *buf, size_t len) {
  loader *L = user;
  (void)diag;
  if (L->fy_msg[0] || len == 0) return;
  size_t n = len < sizeof L->fy_msg - 1 ? len : sizeof L->fy_msg - 1;
  memcpy(L->fy_msg, buf, n);
  L->fy_msg[n] = 0;
  while (n > 0 && (L->fy_msg[n - 1] == '\n' || L->fy_msg[n - 1] == ' '))
    L->fy_msg[--n] = 0;
}

typedef struct {
  ynode *node, *last;
} frame;

/* Build the tree from libfyaml events. */
/* The text of a single-quoted scalar, from the source buffer into the arena: '' is one
 * quote, and line breaks fold as YAML 1.2 says (trailing and leading white space of the
 * lines dropped, one break is a space, n breaks are n − 1 newlines). libfyaml 0.7.12
 * leaks memory and mangles the text when it unescapes such a scalar itself (fuzz
 * finding L1, tests/bad-input/bar-mass-quoted-escapes*.yaml). NULL if the start mark is
 * not at a quote (libfyaml's own text is used then). */
static const char *single_quoted_text(loader *L, struct fy_token *tok, const char *buf, size_t len,
                                      size_t *tl) {
  const struct fy_mark *a = fy_token_start_mark(tok);
  if (!a || a->input_pos >= len) return NULL;
  /* libfyaml's start mark is after the opening quote for 0.7.12, at it for others; its
     end mark is unreliable after many escapes: the closing quote is found here, the
     first ' that is not doubled */
  size_t s = a->input_pos, e;
  if (!(s > 0 && buf[s - 1] == '\'')) {
    if (buf[s] != '\'') return NULL;
    s++;
  }
  for (e = s; e < len; e++)
    if (buf[e] == '\'') {
      if (e + 1 < len && buf[e + 1] == '\'')
        e++;
      else
        break;
    }
  if (e >= len) return NULL;
  char *out = arena_alloc(L, e - s + 1);
  if (!out) return NULL;
  size_t k = 0;
  for (size_t i = s; i < e; i++) {
    char c = buf[i];
    if (c == '\n') { /* breaks_to_lf left no CR */
      while (k > 0 && (out[k - 1] == ' ' || out[k - 1] == '\t'))
        k--;
      int breaks = 0;
      while (i < e && (buf[i] == '\n' || buf[i] == ' ' || buf[i] == '\t')) {
        if (buf[i] == '\n') breaks++;
        i++;
      }
      if (breaks == 1)
        out[k++] = ' ';
      else
        for (int j = 1; j < breaks; j++)
          out[k++] = '\n';
      i--; /* the loop's i++ */
      continue;
    }
    out[k++] = c;
    if (c == '\'' && i + 1 < e && buf[i + 1] == '\'') i++;
  }
  out[k] = 0;
  *tl = k;
  return out;
}

/* Line breaks to LF in place (CR LF and a lone CR are breaks in YAML 1.2 and in JSON's
 * white space, and scalars read every break as LF): lines and the columns of every token
 * stay. libfyaml 0.7.12 leaks a buffer on a double-quoted scalar over many CR LF breaks
 * (a fuzz finding, fuzz/corpus/loader/crlf-quoted-leak.yaml); it never sees a CR. buf
 * has len + 1 bytes. Returns the new length. */
static size_t breaks_to_lf(char *buf, size_t len) {
  size_t k = 0;
  for (size_t i = 0; i < len; i++) {
    if (buf[i] == '\r') {
      buf[k++] = '\n';
      if (i + 1 < len && buf[i + 1] == '\n') i++;
    } else {
      buf[k++] = buf[i];
    }
  }
  buf[k] = 0; /* as after reading (libfyaml may look one byte past the end) */
  return k;
}

static int parse_tree(loader *L, const char *buf, size_t len, int json) {
  len = breaks_to_lf((char *)buf, len); /* buf is the loader's copy */
  tsgi_prescan_result pre;              /* bounded loading: src/io/prescan.c */
  if (tsgi_prescan((char *)buf, len, LOAD_MAX_DEPTH, &pre))
    return fail_pos(L, TSG_ERR_INPUT, pre.line, pre.col, "%s", pre.message), 1;
  struct fy_diag_cfg dc;
  fy_diag_cfg_default(&dc);
  dc.fp = NULL; /* never stderr: messages go to diag_output, errors are collected */
  dc.output_fn = diag_output;
  dc.user = L;
  dc.level = FYET_ERROR;
  dc.colorize = false;
  dc.show_source = dc.show_position = dc.show_type = dc.show_module = false;
  struct fy_diag *diag = fy_diag_create(&dc);
  if (!diag) return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory"), 1;
  fy_diag_set_collect_errors(diag, true);

  struct fy_parse_cfg pc;
  memset(&pc, 0, sizeof pc);
  pc.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2 |
                                       (json ? FYPCF_JSON_FORCE : FYPCF_JSON_NONE));
  pc.diag = diag;
  struct fy_parser *fyp = fy_parser_create(&pc);
  if (!fyp || fy_parser_set_string(fyp, buf, len) != 0) {
    if (fyp) fy_parser_destroy(fyp);
    fy_diag_destroy(diag);
    return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory"), 1;
  }

  frame stack[LOAD_MAX_DEPTH];
  int depth = 0, docs = 0, line = 1, col = 1;
  struct fy_event *ev;
  while (!L->st && (ev = fy_parser_parse(fyp)) != NULL) {
    const struct fy_mark *mk = fy_event_start_mark(ev);
    if (mk) line = mk->line + 1, col = mk->column + 1; /* else: an empty value, use the key's */
    enum fy_event_type t = ev->type;
    if (t == FYET_DOCUMENT_START && ++docs > 1) {
      fail_pos(L, TSG_ERR_INPUT, line, col, "a second YAML document; a model file holds one");
    } else if (t == FYET_ALIAS) {
      /* the alias token starts at its name, right after the '*' */
      fail_pos(L, TSG_ERR_INPUT, line, col > 1 ? col - 1 : col,
               "YAML aliases (*name) are not supported");
    } else if (t == FYET_SCALAR || t == FYET_SEQUENCE_START || t == FYET_MAPPING_START) {
      struct fy_token *tag = fy_event_get_tag_token(ev);
      if (tag) {
        const struct fy_mark *tm = fy_token_start_mark(tag);
        fail_pos(L, TSG_ERR_INPUT, tm ? tm->line + 1 : line, tm ? tm->column + 1 : col,
                 "YAML tags (such as !!str) are not supported");
      } else if (t != FYET_SCALAR && depth == LOAD_MAX_DEPTH) {
        fail_pos(L, TSG_ERR_INPUT, line, col, "nesting deeper than %d levels", LOAD_MAX_DEPTH);
      } else {
        ynode *n = arena_alloc(L, sizeof *n);
        if (!n) {
          fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory");
          fy_parser_event_free(fyp, ev);
          break;
        }
        n->next = NULL;
        n->len = 0;
        n->line = line;
        n->col = col;
        n->plain = n->flow = n->block = 0;
        if (t == FYET_SCALAR) {
          struct fy_token *tok = fy_event_get_token(ev);
          enum fy_scalar_style style = tok ? fy_token_scalar_style(tok) : FYSS_PLAIN;
          size_t tl = 0;
          /* the text of a block scalar is never needed (only name and description may be
             one), and libfyaml 0.7.12 can read uninitialised memory while formatting it
             (libfyaml issues #350, #371, #385): do not ask for it */
          n->block = style == FYSS_LITERAL || style == FYSS_FOLDED;
          const char *tx = NULL;
          if (tok && style == FYSS_SINGLE_QUOTED) tx = single_quoted_text(L, tok, buf, len, &tl);
          if (!tx && tok && !n->block) tx = fy_token_get_text(tok, &tl);
          if (!tx) tl = 0;
          uintptr_t a = (uintptr_t)tx, b0 = (uintptr_t)buf;
          if (tl > 0 && !(a >= b0 && a - b0 <= len && tl <= len - (a - b0))) {
            /* processed text (escapes, folding) lives in the token: copy it */
            char *copy = arena_alloc(L, tl);
            if (!copy) {
              fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory");
              fy_parser_event_free(fyp, ev);
              break;
            }
            memcpy(copy, tx, tl);
            tx = copy;
          }
          n->kind = Y_SCALAR;
          n->u.text = tl ? tx : "";
          n->len = (unsigned)tl;
          n->plain = style == FYSS_PLAIN;
          /* libfyaml marks a quoted scalar after its opening quote: point at the quote */
          if ((style == FYSS_SINGLE_QUOTED || style == FYSS_DOUBLE_QUOTED) && n->col > 1) n->col--;
        } else {
          n->kind = t == FYET_SEQUENCE_START ? Y_SEQ : Y_MAP;
          n->u.first = NULL;
          n->flow = fy_event_get_node_style(ev) == FYNS_FLOW;
        }
        if (depth == 0) {
          L->root = n;
        } else {
          frame *p = &stack[depth - 1];
          if (p->last)
            p->last->next = n;
          else
            p->node->u.first = n;
          p->last = n;
          p->node->len++;
        }
        if (t != FYET_SCALAR) stack[depth++] = (frame){n, NULL};
      }
    } else if ((t == FYET_SEQUENCE_END || t == FYET_MAPPING_END) && depth > 0) {
      depth--;
    }
    fy_parser_event_free(fyp, ev);
  }
  if (!L->st && (fy_parser_get_stream_error(fyp) || fy_diag_got_error(diag))) {
    /* a syntax error: the first one libfyaml collected, with its position */
    void *it = NULL;
    struct fy_diag_error *de;
    while ((de = fy_diag_errors_iterate(diag, &it)) != NULL)
      if (de->type >= FYET_ERROR) break;
    const char *msg = de && de->msg ? de->msg : L->fy_msg[0] ? L->fy_msg : "invalid YAML";
    int el = de && de->line > 0 ? de->line : line, ec = de && de->column > 0 ? de->column : col;
    /* an unclosed bracket is reported where the input ends: say where it opened */
    const ynode *open = NULL;
    for (int d = depth - 1; d >= 0 && !open; d--)
      if (stack[d].node->flow) open = stack[d].node;
    /* tsgflow's words first, libfyaml's (which change between its versions) after the
       colon: the .err files of tests/bad-input match only the part before it */
    const char *lang = json ? "JSON" : "YAML";
    if (open)
      fail_pos(L, TSG_ERR_INPUT, el, ec,
               "%s syntax error inside the %s opened at line %d, "
               "column %d: %s",
               lang, open->kind == Y_SEQ ? "[" : "{", open->line, open->col, msg);
    else
      fail_pos(L, TSG_ERR_INPUT, el, ec, "%s syntax error: %s", lang, msg);
  }
  fy_parser_destroy(fyp);
  fy_diag_destroy(diag);
  return L->st != TSG_OK;
}

static int ends_with_json(const char *path) {
  size_t n = strlen(path);
  if (n < 5) return 0;
  const char *e = path + n - 5;
  return e[0] == '.' && lower(e[1]) == 'j' && lower(e[2]) == 's' && lower(e[3]) == 'o' &&
         lower(e[4]) == 'n';
}

/* A NUL-terminated copy of a caller's text (tsg_model_load_ex), within the size limit. */
static tsg_status copy_text(loader *L, const char *text, size_t n, char **out, size_t *out_len) {
  if (n > LOAD_MAX_BYTES)
    return fail_pos(L, TSG_ERR_TOO_LARGE, 0, 0, "the text is too large (the limit is 64 MiB)");
  if (!(*out = malloc(n + 1))) return fail_pos(L, TSG_ERR_NOMEM, 0, 0, "out of memory");
  memcpy(*out, text, n);
  (*out)[n] = 0;
  *out_len = n;
  return TSG_OK;
}

tsg_status tsg_model_load(const char *path, tsg_model **out, char *err, size_t err_size) {
  return tsgi_model_load(path, NULL, 0, NULL, out, err, err_size);
}

tsg_status tsgi_model_load(const char *path, const char *text, size_t text_len, tsgi_overrides *ov,
                           tsg_model **out, char *err, size_t err_size) {
  if (err && err_size) err[0] = 0;
  if (out) *out = NULL;
  if (!path || !out) {
    if (err && err_size) snprintf(err, err_size, "error: tsg_model_load: NULL argument");
    return TSG_ERR_ARG;
  }
  loader L;
  memset(&L, 0, sizeof L);
  L.path = path;
  L.err = err;
  L.err_size = err_size;

  char *buf = NULL;
  size_t len = 0;
  if (text ? copy_text(&L, text, text_len, &buf, &len) : read_all(&L, &buf, &len)) return L.st;

  /* numbers are read with strtod: make its decimal point '.', whatever the caller's
     locale (per thread, so other threads are not affected; src/core/cnum.h) */
  tsgi_c_numeric cloc;
  if (tsgi_c_numeric_begin(&cloc)) fail_pos(&L, TSG_ERR_NOMEM, 0, 0, "out of memory");

  /* --set overrides (overrides.c) change the tree before the schema walk checks it */
  if (!L.st && !check_text(&L, buf, len) && !parse_tree(&L, buf, len, ends_with_json(path)) &&
      !(ov && (L.st = tsgi_overrides_apply(ov, &L.root)) != TSG_OK)) {
    tsg_status st = tsg_model_create(&L.m);
    if (st)
      fail_pos(&L, st, 0, 0, "%s", st == TSG_ERR_NOMEM ? "out of memory" : tsg_status_string(st));
    else if (!load_root(&L)) {
      st = tsg_model_finalize(L.m);
      if (st == TSG_ERR_INPUT) {
        const ynode *n = error_site(&L);
        fail_pos(&L, st, n ? n->line : 1, n ? n->col : 1, "%s", tsg_model_error(L.m));
      } else if (st) {
        fail_pos(&L, st, 0, 0, "%s",
                 tsg_model_error(L.m)[0] ? tsg_model_error(L.m) : tsg_status_string(st));
      }
    }
  }

  tsgi_c_numeric_end(&cloc);
  free(buf);
  arena_free(&L);
  if (L.st) {
    tsg_model_destroy(&L.m);
    return L.st;
  }
  *out = L.m;
  return TSG_OK;
}
