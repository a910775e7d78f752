/* The model loader's YAML tree (load_yaml.c), shared with the --set overrides
 * (overrides.c), which splice their values into it before the schema walk. */
#ifndef TSG_YTREE_H
#define TSG_YTREE_H

#include <stddef.h>

#include "tsgflow.h"

enum { Y_SCALAR, Y_SEQ, Y_MAP };

typedef struct ynode {
  struct ynode *next; /* next sibling */
  union {
    struct ynode *first; /* collection: list items, or mapping keys and values alternating */
    const char *text;    /* scalar: its text, not NUL-terminated (in the input or the arena) */
  } u;
  unsigned len;        /* scalar: text length; collection: number of children */
  int line, col;       /* 1-based position of the node's first character */
  unsigned char kind;  /* Y_SCALAR, Y_SEQ or Y_MAP */
  unsigned char plain; /* scalar: plain style, so it may be a number, a boolean or null */
  unsigned char flow;  /* collection: flow style, [..] or {..} */
  unsigned char block; /* scalar: a block scalar (| or >), whose text is not kept */
} ynode;

/* Parsed overrides (overrides.c). */
typedef struct tsgi_overrides tsgi_overrides;

/* Apply the overrides to the tree of a loaded file, in their order (*root may be
   replaced). On failure the error names the override and is written to the buffer the
   overrides were parsed with. */
tsg_status tsgi_overrides_apply(tsgi_overrides *ov, ynode **root);

/* The loader (load_yaml.c): the model from the file @p path, or from @p text (then
   @p path only names it in messages), with overrides @p ov (NULL: none). */
tsg_status tsgi_model_load(const char *path, const char *text, size_t text_len, tsgi_overrides *ov,
                           tsg_model **out, char *err, size_t err_size);

#endif
