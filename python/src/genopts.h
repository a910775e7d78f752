/* The options of `tsgflow generate KIND` for the bindings (Python tsgflow.generate, Octave
 * tsgflow_generate): the same names, types and ranges as cli/generate.c's table, over the
 * public generators (include/tsgflow_generators.h) only. Values are given as text, as on
 * the command line; option names may use '_' for '-'. Plain C: no Python, no MEX. */
#ifndef TSG_GENOPTS_H
#define TSG_GENOPTS_H

#include <stddef.h>

#include "tsgflow.h"

typedef struct {
  int kind; /* index into genopts_kind_name() */
  union {
    tsg_prism_def prism;
    tsg_tower_def tower;
    tsg_icosahedron_def ico;
    tsg_selfsim_def ss;
    tsg_grid_def grid;
  } def;
} genopts;

/* Name of kind k (prism, tower, icosahedron, tbar, dbar, grid); NULL past the last. */
const char *genopts_kind_name(int k);
/* Defaults of the kind named @p kind; -1 (message in err) if unknown. */
int genopts_init(genopts *g, const char *kind, char *err, size_t n);
/* Name of option i of g's kind (CLI spelling, e.g. "bar-mass"); NULL past the last. */
const char *genopts_option_name(const genopts *g, int i);
/* Nonzero if option @p name is a flag (value on/off, true/false, 1/0). */
int genopts_is_flag(const genopts *g, const char *name);
/* Set option @p name from @p value (as the CLI's); -1 with a message naming it. */
int genopts_set(genopts *g, const char *name, const char *value, char *err, size_t n);
/* Generate the (not yet finalised) model. */
tsg_status genopts_run(const genopts *g, tsg_model **out, char *err, size_t n);

#endif
