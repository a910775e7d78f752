/* Private entry points of the YAML writer (src/io/save_yaml.c, src/io/save_api.c); the
 * public ones are tsg_model_save(), tsg_model_save_with() and tsg_model_to_yaml(). The
 * generators, once declared here, are public: include/tsgflow_generators.h. */
#ifndef TSG_GENERATORS_H
#define TSG_GENERATORS_H

#include <stddef.h>
#include <stdio.h>

#include "tsgflow.h"

/* ---- the YAML writer (src/io/save_yaml.c) ---------------------------------------- */

/// What a written file carries besides the model: both may be NULL.
typedef struct {
  const char *name;    ///< written as `name: "..."`
  const char *comment; ///< written as `# ...` lines at the top
} tsgi_yaml_meta;

/// Write @p m (finalised or not) as tsgflow/1 YAML to an open stream, in the C numeric
/// locale whatever the caller's (src/io/save_api.c).
tsg_status tsgi_model_write_yaml(const tsg_model *m, const tsgi_yaml_meta *meta, FILE *f);
/// The writer itself (save_yaml.c): the caller has switched to the C numeric locale.
tsg_status tsgi_model_write_yaml_c(const tsg_model *m, const tsgi_yaml_meta *meta, FILE *f);
/// tsg_model_save() with a name and a comment, written atomically (temp file + rename).
tsg_status tsgi_model_save_yaml(const tsg_model *m, const tsgi_yaml_meta *meta, const char *path,
                                char *err, size_t err_size);

#endif
