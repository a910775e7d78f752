/* Parameter overrides: tsg_model_load_ex() loads a model with `PATH=VALUE` overrides
 * (`tsgflow run --set`, the sweeps, Python's Model.set), docs/model-format.md
 * "Overrides".
 *
 * Design note. An override is applied to the loader's YAML tree (ytree.h) after the
 * file is parsed and before the schema walk, so that an overridden value is checked by
 * exactly the code that checks the file, with the same messages. The value is YAML flow
 * text, parsed here into tree nodes of its own. Those nodes carry line numbers from
 * OV_LINE0 up (override i: OV_LINE0 + i), far beyond any file's last line (files are at
 * most 64 MiB); an error the loader reports at such a line is rewritten to name the
 * override: "--set PATH=VALUE: error: MESSAGE".
 *
 * Path syntax: keys separated by '.', a list item by its number counted from 1, '*' for
 * every item of a list. The last key may be new; missing mappings along the way are
 * created, except the top-level `fluid` and `ground` (their absence means vacuum and no
 * ground, not the defaults of an empty block).
 */
#include <libfyaml.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tsgflow.h"
#include "ytree.h"

#define OV_LINE0 1000000000
#define OV_MAX_SEGS 32
#define OV_MAX_DEPTH 64

typedef struct ov_block {
  struct ov_block *next;
  unsigned char data[];
} ov_block;

typedef struct {
  const char *spec; /* PATH=VALUE as given */
  char *path;       /* a copy of PATH, its '.' replaced by NULs */
  const char *seg[OV_MAX_SEGS];
  int nseg;
  ynode *value;
} ov_item;

struct tsgi_overrides {
  ov_item *items;
  int n;
  ov_block *blocks;
  char *err;
  size_t err_size;
  const ov_item *cur; /* the override being applied, for messages */
};

static void *ov_alloc(tsgi_overrides *ov, size_t n) {
  ov_block *b = malloc(sizeof *b + n + 8);
  if (!b) return NULL;
  b->next = ov->blocks;
  ov->blocks = b;
  return b->data;
}

static void ov_free(tsgi_overrides *ov) {
  while (ov->blocks) {
    ov_block *b = ov->blocks;
    ov->blocks = b->next;
    free(b);
  }
  free(ov->items);
}

/* An error about override @p it; returns TSG_ERR_INPUT. */
static tsg_status ov_fail(tsgi_overrides *ov, const ov_item *it, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static tsg_status ov_fail(tsgi_overrides *ov, const ov_item *it, const char *fmt, ...) {
  if (!ov->err || !ov->err_size) return TSG_ERR_INPUT;
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  snprintf(ov->err, ov->err_size, "--set %s: error: %s", it->spec, msg);
  for (char *s = ov->err; *s; s++)
    if ((unsigned char)*s < 0x20) *s = ' ';
  return TSG_ERR_INPUT;
}

/* ---- the value: YAML flow text into tree nodes ------------------------------------- */

static ynode *new_node(tsgi_overrides *ov, int kind, int line, int col) {
  ynode *n = ov_alloc(ov, sizeof *n);
  if (!n) return NULL;
  memset(n, 0, sizeof *n);
  n->kind = (unsigned char)kind;
  n->line = line;
  n->col = col;
  return n;
}

static void add_child(ynode *parent, ynode *last, ynode *n) {
  if (last)
    last->next = n;
  else
    parent->u.first = n;
  parent->len++;
}

/* One parser event into the tree; returns a message on failure, NULL if fine. */
static const char *value_event(tsgi_overrides *ov, struct fy_event *ev, int line, ynode **root,
                               ynode **stack, ynode **last, int *depth) {
  enum fy_event_type t = ev->type;
  if (t == FYET_SEQUENCE_END || t == FYET_MAPPING_END) {
    if (*depth > 0) (*depth)--;
    return NULL;
  }
  if (t == FYET_ALIAS) return "YAML aliases (*name) are not supported";
  if (t != FYET_SCALAR && t != FYET_SEQUENCE_START && t != FYET_MAPPING_START) return NULL;
  if (fy_event_get_tag_token(ev)) return "YAML tags (such as !!str) are not supported";
  if (t != FYET_SCALAR && *depth == OV_MAX_DEPTH) return "nesting too deep";
  const struct fy_mark *mk = fy_event_start_mark(ev);
  int col = mk ? mk->column + 1 : 1;
  ynode *n = new_node(ov,
                      t == FYET_SCALAR           ? Y_SCALAR
                      : t == FYET_SEQUENCE_START ? Y_SEQ
                                                 : Y_MAP,
                      line, col);
  if (!n) return "out of memory";
  if (t == FYET_SCALAR) {
    struct fy_token *tok = fy_event_get_token(ev);
    enum fy_scalar_style style = tok ? fy_token_scalar_style(tok) : FYSS_PLAIN;
    size_t tl = 0;
    const char *tx = tok ? fy_token_get_text(tok, &tl) : NULL;
    char *copy = ov_alloc(ov, tl + 1);
    if (!copy) return "out of memory";
    if (tx && tl) memcpy(copy, tx, tl);
    copy[tl] = 0;
    n->u.text = copy;
    n->len = (unsigned)tl;
    n->plain = style == FYSS_PLAIN;
    n->block = style == FYSS_LITERAL || style == FYSS_FOLDED;
  } else {
    n->flow = fy_event_get_node_style(ev) == FYNS_FLOW;
  }
  if (*depth == 0) {
    if (*root) return "more than one value";
    *root = n;
  } else {
    add_child(stack[*depth - 1], last[*depth - 1], n);
    last[*depth - 1] = n;
  }
  if (t != FYET_SCALAR) {
    stack[*depth] = n;
    last[*depth] = NULL;
    (*depth)++;
  }
  return NULL;
}

static const char *first_diag_error(struct fy_diag *diag) {
  void *it = NULL;
  struct fy_diag_error *de;
  while ((de = fy_diag_errors_iterate(diag, &it)) != NULL)
    if (de->type >= FYET_ERROR && de->msg) return de->msg;
  return NULL;
}

/* The events of one parse into the tree; a message on failure. */
static const char *value_events(tsgi_overrides *ov, struct fy_parser *fyp, int line, ynode **out) {
  ynode *stack[OV_MAX_DEPTH], *last[OV_MAX_DEPTH];
  int depth = 0, docs = 0;
  const char *msg = NULL;
  struct fy_event *ev;
  while (!msg && (ev = fy_parser_parse(fyp)) != NULL) {
    if (ev->type == FYET_DOCUMENT_START && ++docs > 1) msg = "more than one YAML document";
    if (!msg) msg = value_event(ov, ev, line, out, stack, last, &depth);
    fy_parser_event_free(fyp, ev);
  }
  return msg;
}

/* Parse the YAML flow text of override @p it into it->value. */
static tsg_status parse_value(tsgi_overrides *ov, ov_item *it, const char *text, int line) {
  struct fy_diag_cfg dc;
  fy_diag_cfg_default(&dc);
  dc.fp = NULL;
  dc.output_fn = NULL;
  dc.level = FYET_ERROR;
  dc.colorize = false;
  struct fy_diag *diag = fy_diag_create(&dc);
  if (!diag) return TSG_ERR_NOMEM;
  fy_diag_set_collect_errors(diag, true);
  struct fy_parse_cfg pc;
  memset(&pc, 0, sizeof pc);
  pc.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2 | FYPCF_JSON_NONE);
  pc.diag = diag;
  struct fy_parser *fyp = fy_parser_create(&pc);
  size_t len = strlen(text);
  char *buf = ov_alloc(ov, len + 1); /* the parser may look one byte past the end */
  tsg_status st = TSG_OK;
  if (!fyp || !buf) {
    st = TSG_ERR_NOMEM;
  } else {
    memcpy(buf, text, len + 1);
    const char *msg = "out of memory";
    if (fy_parser_set_string(fyp, buf, len) == 0) msg = value_events(ov, fyp, line, &it->value);
    if (!msg && (fy_parser_get_stream_error(fyp) || fy_diag_got_error(diag)))
      msg = first_diag_error(diag) ? first_diag_error(diag) : "invalid YAML";
    if (msg) st = ov_fail(ov, it, "the value is not valid YAML: %s", msg);
  }
  if (fyp) fy_parser_destroy(fyp);
  fy_diag_destroy(diag);
  if (!st && !it->value) { /* an empty value is null, as in a file */
    it->value = new_node(ov, Y_SCALAR, line, 1);
    if (!it->value) return TSG_ERR_NOMEM;
    it->value->u.text = "";
    it->value->plain = 1;
  }
  return st;
}

/* ---- the path ---------------------------------------------------------------------- */

static int is_index(const char *s) {
  if (!*s || *s == '0') return 0;
  for (; *s; s++)
    if (*s < '0' || *s > '9') return 0;
  return 1;
}

static int is_key(const char *s) {
  if (!*s) return 0;
  for (; *s; s++)
    if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
          *s == '_' || *s == '-'))
      return 0;
  return 1;
}

static tsg_status parse_path(tsgi_overrides *ov, ov_item *it, const char *path, size_t len) {
  it->path = ov_alloc(ov, len + 1);
  if (!it->path) return TSG_ERR_NOMEM;
  memcpy(it->path, path, len);
  it->path[len] = 0;
  it->nseg = 0;
  for (char *s = it->path;;) {
    char *dot = strchr(s, '.');
    if (dot) *dot = 0;
    if (it->nseg == OV_MAX_SEGS) return ov_fail(ov, it, "the path has too many parts");
    if (!is_key(s) && strcmp(s, "*"))
      return ov_fail(ov, it,
                     "'%s' in the path is not a key, an item number or *; write PATH=VALUE "
                     "with PATH like fluid.velocity or strings.*.stiffness",
                     s);
    it->seg[it->nseg++] = s;
    if (!dot) break;
    s = dot + 1;
  }
  return TSG_OK;
}

/* ---- applying ---------------------------------------------------------------------- */

static ynode *clone(tsgi_overrides *ov, const ynode *v) {
  ynode *n = new_node(ov, v->kind, v->line, v->col);
  if (!n) return NULL;
  *n = *v;
  n->next = NULL;
  if (v->kind == Y_SCALAR) return n;
  n->u.first = NULL;
  n->len = 0;
  ynode *last = NULL;
  for (const ynode *c = v->u.first; c; c = c->next) {
    ynode *k = clone(ov, c);
    if (!k) return NULL;
    add_child(n, last, k);
    last = k;
  }
  return n;
}

static int text_eq(const ynode *n, const char *s) {
  return n->kind == Y_SCALAR && n->len == strlen(s) && memcmp(n->u.text, s, n->len) == 0;
}

/* "fluid.velocity" for the first @p k segments, for messages. */
static const char *where(const ov_item *it, int k, char *buf, size_t size) {
  buf[0] = 0;
  for (int i = 0; i < k; i++) {
    size_t m = strlen(buf);
    snprintf(buf + m, size - m, "%s%s", i ? "." : "", it->seg[i]);
  }
  if (!k) snprintf(buf, size, "the model");
  return buf;
}

static const char *kind_name(const ynode *n) {
  return n->kind == Y_SEQ ? "a list" : n->kind == Y_MAP ? "a mapping" : "a single value";
}

static tsg_status apply_at(tsgi_overrides *ov, ynode *n, int k, ynode **slot);

/* A new key (and, before the last segment, a new mapping under it) in mapping @p map. */
static tsg_status add_key(tsgi_overrides *ov, ynode *map, int k) {
  const ov_item *it = ov->cur;
  char w[256];
  if (k == 0 && k + 1 < it->nseg && (!strcmp(it->seg[0], "fluid") || !strcmp(it->seg[0], "ground")))
    return ov_fail(ov, it, "the model has no %s block; set the whole block, e.g. --set '%s={...}'",
                   it->seg[0], it->seg[0]);
  if (is_index(it->seg[k]) || !strcmp(it->seg[k], "*"))
    return ov_fail(ov, it, "%s is a mapping; '%s' is not one of its keys",
                   where(it, k, w, sizeof w), it->seg[k]);
  ynode *key = new_node(ov, Y_SCALAR, it->value->line, 1);
  int more = k + 1 < it->nseg;
  ynode *val = more ? new_node(ov, Y_MAP, it->value->line, 1) : clone(ov, it->value);
  if (!key || !val) return TSG_ERR_NOMEM;
  key->u.text = it->seg[k];
  key->len = (unsigned)strlen(it->seg[k]);
  key->plain = 1;
  ynode *last = map->u.first;
  while (last && last->next)
    last = last->next;
  add_child(map, last, key);
  add_child(map, key, val);
  return more ? apply_at(ov, val, k + 1, &key->next) : TSG_OK;
}

static tsg_status apply_map(tsgi_overrides *ov, ynode *map, int k) {
  for (ynode *key = map->u.first; key && key->next; key = key->next->next)
    if (text_eq(key, ov->cur->seg[k])) return apply_at(ov, key->next, k + 1, &key->next);
  return add_key(ov, map, k);
}

static tsg_status apply_seq(tsgi_overrides *ov, ynode *seq, int k) {
  const ov_item *it = ov->cur;
  char w[256];
  int all = !strcmp(it->seg[k], "*");
  if (!all && !is_index(it->seg[k]))
    return ov_fail(ov, it, "%s is a list; give an item number (counted from 1) or *, not '%s'",
                   where(it, k, w, sizeof w), it->seg[k]);
  long want = all ? 0 : strtol(it->seg[k], NULL, 10), i = 1;
  if (all && seq->len == 0)
    return ov_fail(ov, it, "%s is an empty list: '*' matches nothing", where(it, k, w, sizeof w));
  if (!all && (want < 1 || want > (long)seq->len))
    return ov_fail(ov, it, "%s has %u item%s: there is no item %s", where(it, k, w, sizeof w),
                   seq->len, seq->len == 1 ? "" : "s", it->seg[k]);
  ynode **slot = &seq->u.first;
  for (ynode *e = seq->u.first; e; i++) {
    ynode *next = e->next;
    if (all || i == want) {
      tsg_status st = apply_at(ov, e, k + 1, slot);
      if (st) return st;
    }
    slot = &(*slot)->next;
    e = next;
  }
  return TSG_OK;
}

/* Apply the current override from segment @p k on, at node @p n held in @p slot. */
static tsg_status apply_at(tsgi_overrides *ov, ynode *n, int k, ynode **slot) {
  const ov_item *it = ov->cur;
  if (k == it->nseg) { /* replace n, keeping its place among its siblings */
    ynode *v = clone(ov, it->value);
    if (!v) return TSG_ERR_NOMEM;
    v->next = n->next;
    *slot = v;
    return TSG_OK;
  }
  if (n->kind == Y_MAP) return apply_map(ov, n, k);
  if (n->kind == Y_SEQ) return apply_seq(ov, n, k);
  char w[256];
  return ov_fail(ov, it, "%s is %s, not a mapping or a list: set it as a whole",
                 where(it, k, w, sizeof w), kind_name(n));
}

tsg_status tsgi_overrides_apply(tsgi_overrides *ov, ynode **root) {
  if (!*root || (*root)->kind != Y_MAP) return TSG_OK; /* the loader says what is wrong */
  for (int i = 0; i < ov->n; i++) {
    ov->cur = &ov->items[i];
    tsg_status st = apply_map(ov, *root, 0);
    if (st) return st;
  }
  return TSG_OK;
}

/* ---- the entry point --------------------------------------------------------------- */

static tsg_status parse_all(tsgi_overrides *ov, const char *const *specs, int n) {
  ov->items = calloc((size_t)n + 1, sizeof *ov->items);
  if (!ov->items) return TSG_ERR_NOMEM;
  ov->n = n;
  for (int i = 0; i < n; i++) {
    ov_item *it = &ov->items[i];
    it->spec = specs[i] ? specs[i] : "";
    const char *eq = strchr(it->spec, '=');
    if (!eq || eq == it->spec)
      return ov_fail(ov, it, "an override is PATH=VALUE, e.g. fluid.velocity=[1,0,0]");
    tsg_status st = parse_path(ov, it, it->spec, (size_t)(eq - it->spec));
    if (!st) st = parse_value(ov, it, eq + 1, OV_LINE0 + i);
    if (st) return st;
  }
  return TSG_OK;
}

/* An error the loader placed at an override's line: "--set SPEC: error: ...". */
static void rename_error(const tsgi_overrides *ov, const char *path, char *err, size_t size) {
  size_t pl = strlen(path);
  if (!err || strncmp(err, path, pl) || err[pl] != ':') return;
  char *end;
  long line = strtol(err + pl + 1, &end, 10);
  if (line < OV_LINE0 || line - OV_LINE0 >= ov->n || *end != ':') return;
  const char *msg = strstr(end, ": error: ");
  if (!msg) return;
  char buf[2048];
  snprintf(buf, sizeof buf, "--set %s%s", ov->items[line - OV_LINE0].spec, msg);
  snprintf(err, size, "%s", buf);
}

tsg_status tsg_model_load_ex(const char *path, const char *text, size_t text_len,
                             const char *const *overrides, int n_overrides, tsg_model **out,
                             char *err, size_t err_size) {
  if (err && err_size) err[0] = 0;
  if (out) *out = NULL;
  if (!out || (!path && !text) || n_overrides < 0 || (n_overrides > 0 && !overrides)) {
    if (err && err_size) snprintf(err, err_size, "error: tsg_model_load_ex: invalid argument");
    return TSG_ERR_ARG;
  }
  const char *name = path ? path : "<text>";
  if (n_overrides == 0) return tsgi_model_load(name, text, text_len, NULL, out, err, err_size);
  tsgi_overrides ov;
  memset(&ov, 0, sizeof ov);
  ov.err = err;
  ov.err_size = err_size;
  tsg_status st = parse_all(&ov, overrides, n_overrides);
  if (st == TSG_ERR_NOMEM && err && err_size) snprintf(err, err_size, "error: out of memory");
  if (!st) {
    st = tsgi_model_load(name, text, text_len, &ov, out, err, err_size);
    if (st) rename_error(&ov, name, err, err_size);
  }
  ov_free(&ov);
  return st;
}
