/* The loader's pre-scan (see prescan.h): a small YAML tokenizer that knows only what
 * the bounds need — where quoted scalars, comments, block scalar bodies and plain
 * scalars are (text, never rewritten, never counted) and where flow collections open and
 * close — in one pass, O(1) work per byte.
 *
 * Why. libfyaml 0.7.12 needs quadratic time for a run of blanks after a closing bracket
 * or a closing quote (64 KiB of spaces after a `]`: 4-5 s, 128 KiB: 86 s), and its
 * scanner allocates for every open flow level before the parser's depth check (4 MiB of
 * `[`: 1.4 GB). Those runs are rewritten here so libfyaml never sees them, and deep
 * nesting is refused here, wherever it starts (after an anchor, an alias, a tag, a
 * quoted scalar, a lone CR). */
#include "io/prescan.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* blanks after a closing bracket or quote followed by other text: longer runs refused */
#define RUN_MAX 16
/* escapes in one double-quoted scalar */
#define ESCAPES_MAX 10000

typedef struct {
  char *b;
  size_t len, i;
  int line, col;       /* of b[i] */
  int depth;           /* flow depth */
  int at_line, at_col; /* where depth passed the parser's limit */
  int limit;           /* the parser's limit (for the message) */
  int indent, line_start;
  int block_indent; /* >= 0: inside a block scalar's body, of a key at this indent */
  int at_tok;       /* a node may start here */
  int plain;        /* inside a plain scalar */
  int after_close;  /* the last token was a closing bracket or quote */
  int after_colon;  /* the last token was ':' inside a flow collection or after a closing
                       bracket or quote, '-' or '?', or an anchor, tag or alias: blanks
                       there are slow too */
  int ended;        /* a "..." line was seen */
  tsgi_prescan_result *r;
} scan;

static int refuse(scan *s, int line, int col, const char *msg) {
  s->r->line = line;
  s->r->col = col;
  snprintf(s->r->message, sizeof s->r->message, "%s", msg);
  return 1;
}

static int is_blank(char c) {
  return c == ' ' || c == '\t';
}
static int is_break(char c) {
  return c == '\n' || c == '\r';
}
static int blank_or_end(const scan *s, size_t k) {
  return k >= s->len || is_blank(s->b[k]) || is_break(s->b[k]);
}
static int is_flow_ind(char c) {
  return c == ',' || c == '[' || c == ']' || c == '{' || c == '}';
}

/* step over b[i] (not a line break), counting columns in code points */
static void step(scan *s) {
  if (((unsigned char)s->b[s->i] & 0xC0) != 0x80) s->col++;
  s->i++;
}

static void newline(scan *s) {
  if (s->b[s->i] == '\r' && s->i + 1 < s->len && s->b[s->i + 1] == '\n') s->i++;
  s->i++;
  s->line++;
  s->col = 1;
  s->indent = 0;
  s->line_start = 1;
  s->at_tok = 1;
  s->plain = 0;
  s->after_close = 0;
  s->after_colon = 0;
}

static void skip_to_eol(scan *s) {
  while (s->i < s->len && !is_break(s->b[s->i]))
    step(s);
}

/* a quoted scalar from its opening quote to after its closing one; libfyaml needs about
   70 bytes per escape of a double-quoted scalar while it unescapes it */
static int quoted(scan *s) {
  char q = s->b[s->i];
  int line = s->line, col = s->col;
  long escapes = 0;
  step(s);
  while (s->i < s->len) {
    char c = s->b[s->i];
    if (is_break(c)) {
      newline(s);
      s->line_start = 0; /* inside the scalar: no indentation, no directives */
      continue;
    }
    if (q == '"' && c == '\\' && s->i + 1 < s->len && !is_break(s->b[s->i + 1])) {
      if (++escapes > ESCAPES_MAX)
        return refuse(s, line, col,
                      "more than 10000 escapes (\\) in one double-quoted scalar (the YAML "
                      "parser needs memory for each); use a single-quoted or plain scalar");
      step(s);
    } else if (c == q) {
      if (q == '\'' && s->i + 1 < s->len && s->b[s->i + 1] == '\'') {
        step(s);
      } else {
        step(s);
        break;
      }
    }
    step(s);
  }
  s->at_tok = 0;
  s->plain = 0;
  s->after_close = 1;
  return 0;
}

static int open_flow(scan *s) {
  if (++s->depth == s->limit + 1) s->at_line = s->line, s->at_col = s->col;
  if (s->depth > TSGI_PRESCAN_MAX_DEPTH) {
    char msg[64];
    snprintf(msg, sizeof msg, "nesting deeper than %d levels", s->limit);
    return refuse(s, s->at_line, s->at_col, msg);
  }
  step(s);
  s->at_tok = 1;
  s->plain = 0;
  s->after_close = 0;
  return 0;
}

/* Blanks b[i..] where libfyaml needs time quadratic in their number: after a closing
 * bracket or quote (@p closed), after ':' in a flow collection, after '-' and '?',
 * after an anchor, a tag or an alias (measured: docs/reliability.md). Closing brackets and
 * commas behind them move in front (swapping the first blank and the indicator keeps
 * every other byte in place); a run that ends the line becomes a comment; a longer run
 * before other text is refused. */
static int slow_blanks(scan *s, int closed) {
  for (;;) {
    size_t a = s->i, e = a;
    while (e < s->len && is_blank(s->b[e]))
      e++;
    char c = e < s->len ? s->b[e] : '\n';
    if (e - a >= 2 && closed && s->depth > 0 && (c == ']' || c == '}' || c == ',')) {
      s->b[e] = s->b[a];
      s->b[a] = c;
      step(s); /* over the indicator, now at a */
      if (c != ',') {
        s->depth--;
        continue; /* still after a closing bracket */
      }
      s->after_close = 0;
      s->at_tok = 1;
      return 0;
    }
    if (e - a >= 2 && (is_break(c) || c == '#'))
      memset(s->b + a + 1, '#', e - a - 1); /* one blank, then a comment */
    else if (e - a > RUN_MAX)
      return refuse(s, s->line, s->col,
                    "more than 16 blanks in a row after an indicator, a closing bracket or "
                    "quote (the YAML parser needs time quadratic in their number); remove "
                    "the extra blanks");
    while (s->i < e)
      step(s);
    s->after_close = 0;
    return 0;
  }
}

/* "|" or ">" where a node may start: a block scalar when only indicators and a comment
   follow on the line */
static void maybe_block_scalar(scan *s) {
  size_t k = s->i + 1;
  while (k < s->len && s->b[k] && strchr("+-0123456789", s->b[k]))
    k++;
  while (k < s->len && is_blank(s->b[k]))
    k++;
  if (k >= s->len || is_break(s->b[k]) || s->b[k] == '#') s->block_indent = s->indent;
  skip_to_eol(s);
}

/* a line starting with '%': only %YAML and %TAG exist, and only before a document */
static int directive(scan *s) {
  const char *p = s->b + s->i;
  size_t n = s->len - s->i;
  int known = (n >= 5 && !strncmp(p, "%YAML", 5) && blank_or_end(s, s->i + 5)) ||
              (n >= 4 && !strncmp(p, "%TAG", 4) && blank_or_end(s, s->i + 4));
  if (s->ended)
    return refuse(s, s->line, s->col,
                  "a YAML directive after the end of the document ('...'); a model file holds "
                  "one document");
  if (!known) {
    char msg[96];
    size_t w = 0;
    while (w < n && w < 24 && !is_blank(p[w]) && !is_break(p[w]))
      w++;
    snprintf(msg, sizeof msg, "unknown YAML directive '%.*s' (only %%YAML and %%TAG exist)", (int)w,
             p);
    return refuse(s, s->line, s->col, msg);
  }
  skip_to_eol(s);
  return 0;
}

/* the start of a line (after its indentation); nonzero when handled */
static int line_begin(scan *s, int *err) {
  char c = s->b[s->i];
  s->line_start = 0;
  if (s->block_indent >= 0 && s->indent > s->block_indent) { /* block scalar text */
    skip_to_eol(s);
    return 1;
  }
  s->block_indent = -1;
  if (s->indent > 0 || s->depth > 0) return 0;
  if (c == '%') {
    *err = directive(s);
    return 1;
  }
  size_t n = s->len - s->i;
  if (n >= 3 && (!strncmp(s->b + s->i, "...", 3) || !strncmp(s->b + s->i, "---", 3)) &&
      blank_or_end(s, s->i + 3)) {
    s->ended = c == '.';
    step(s), step(s), step(s);
    return 1;
  }
  return 0;
}

/* one significant character outside text */
static int token(scan *s) {
  char c = s->b[s->i];
  int was_tok = s->at_tok && !s->plain, closed = s->after_close;
  if (c == '#' && (s->i == 0 || is_blank(s->b[s->i - 1]) || is_break(s->b[s->i - 1]))) {
    skip_to_eol(s);
    return 0;
  }
  if ((c == '\'' || c == '"') && was_tok) return quoted(s);
  if ((c == '[' || c == '{') && (s->depth > 0 || was_tok)) return open_flow(s);
  if ((c == ']' || c == '}') && s->depth > 0) {
    s->depth--;
    step(s);
    s->plain = s->at_tok = 0;
    s->after_close = 1;
    return 0;
  }
  s->after_close = 0;
  if (c == ',' && s->depth > 0) {
    s->plain = 0;
    s->at_tok = 1;
  } else if (c == ':' && (blank_or_end(s, s->i + 1) || closed ||
                          (s->depth > 0 && s->i + 1 < s->len && is_flow_ind(s->b[s->i + 1])))) {
    /* a value indicator (also "key":value, JSON-like, right after a quote) */
    s->plain = 0;
    s->at_tok = 1;
    s->after_colon = s->depth > 0 || closed;
    step(s);
    return 0;
  } else if ((c == '-' || c == '?') && was_tok && blank_or_end(s, s->i + 1)) {
    s->at_tok = 1; /* a block entry or a complex key: a node may follow */
    s->after_colon = 1;
  } else if ((c == '&' || c == '!' || c == '*') && was_tok) {
    /* an anchor, a tag or an alias: a node may follow (more than YAML allows after an
       alias, so that nothing after one escapes the depth count) */
    while (s->i < s->len && !blank_or_end(s, s->i) && !(s->depth > 0 && is_flow_ind(s->b[s->i])))
      step(s);
    s->at_tok = 1;
    s->after_colon = 1;
    return 0;
  } else if ((c == '|' || c == '>') && was_tok && s->depth == 0) {
    maybe_block_scalar(s);
    return 0;
  } else if (was_tok) {
    s->plain = 1; /* a plain scalar: brackets and quotes in it are text (in block context) */
    s->at_tok = 0;
  }
  step(s);
  return 0;
}

int tsgi_prescan(char *buf, size_t len, int depth_limit, tsgi_prescan_result *r) {
  scan s;
  memset(&s, 0, sizeof s);
  memset(r, 0, sizeof *r);
  s.b = buf;
  s.len = len;
  s.line = s.col = 1;
  s.limit = depth_limit;
  s.line_start = s.at_tok = 1;
  s.block_indent = -1;
  s.r = r;
  int err = 0;
  while (!err && s.i < s.len) {
    char c = s.b[s.i];
    if (is_break(c)) {
      newline(&s);
    } else if (s.line_start && c == ' ') {
      s.indent++;
      step(&s);
    } else if (s.line_start && line_begin(&s, &err)) {
      continue;
    } else if (is_blank(c)) {
      if (s.after_close || s.after_colon)
        err = slow_blanks(&s, s.after_close);
      else
        step(&s);
      s.after_colon = 0;
    } else {
      s.after_colon = 0;
      err = token(&s);
    }
  }
  return err;
}

const char *tsgi_open_error(int e) {
  return e == ENODEV ? "not a regular file (a FIFO or a socket is no model file)" : strerror(e);
}

FILE *tsgi_open_input(const char *path) {
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return NULL;
  struct stat sb;
  if (fstat(fd, &sb) || !(S_ISREG(sb.st_mode) || S_ISCHR(sb.st_mode) || S_ISDIR(sb.st_mode))) {
    close(fd);
    errno = ENODEV; /* tsgi_open_error() */
    return NULL;
  }
  int fl = fcntl(fd, F_GETFL);
  if (fl >= 0) (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK); /* a device reads as usual */
  FILE *f = fdopen(fd, "rb");
  if (!f) close(fd);
  return f;
}
