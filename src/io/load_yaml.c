/* Placeholder: the YAML/JSON model loader (libfyaml) replaces this file. */
#include <stdio.h>

#include "tsgflow.h"

tsg_status tsg_model_load(const char *path, tsg_model **out, char *err, size_t err_size) {
  if (out) *out = NULL;
  if (err && err_size) snprintf(err, err_size, "%s:1:1: error: loader not built yet", path ? path : "?");
  return TSG_ERR_IO;
}
