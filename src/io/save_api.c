/* The public saving calls with options (tsgflow.h, "Saving with a name and a comment"),
 * and the C numeric locale around every YAML write (save_yaml.c writes, this file makes
 * sure it writes '.' decimal points whatever the caller's locale). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/cnum.h"
#include "model/generators.h"

tsg_status tsgi_model_write_yaml(const tsg_model *m, const tsgi_yaml_meta *meta, FILE *f) {
  tsgi_c_numeric r;
  tsg_status st = tsgi_c_numeric_begin(&r);
  if (st) return st;
  st = tsgi_model_write_yaml_c(m, meta, f);
  tsgi_c_numeric_end(&r);
  return st;
}

tsg_save_options tsg_default_save_options(void) {
  tsg_save_options o;
  memset(&o, 0, sizeof o);
  o.size = sizeof o;
  return o;
}

/* The caller's options as this library reads them (see tsg_generate_prism() for the
 * size rule); NULL: the defaults. */
static int take_options(const tsg_save_options *in, tsgi_yaml_meta *meta) {
  tsg_save_options o = tsg_default_save_options();
  if (in) {
    if (in->size < offsetof(tsg_save_options, comment) + sizeof(o.comment) || in->size > sizeof o)
      return -1;
    memcpy(&o, in, in->size);
  }
  meta->name = o.name;
  meta->comment = o.comment;
  return 0;
}

tsg_status tsg_model_save_with(const tsg_model *model, const char *path,
                               const tsg_save_options *options, char *err, size_t err_size) {
  tsgi_yaml_meta meta;
  if (take_options(options, &meta)) {
    if (err && err_size)
      snprintf(err, err_size, "tsg_model_save_with: options not from tsg_default_save_options()");
    return TSG_ERR_ARG;
  }
  return tsgi_model_save_yaml(model, &meta, path, err, err_size);
}

tsg_status tsg_model_to_yaml(const tsg_model *model, const tsg_save_options *options, char **text,
                             size_t *length) {
  tsgi_yaml_meta meta;
  if (!model || !text || take_options(options, &meta)) return TSG_ERR_ARG;
  *text = NULL;
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) return TSG_ERR_NOMEM;
  tsg_status st = tsgi_model_write_yaml(model, &meta, f);
  if (fclose(f) != 0 && !st) st = TSG_ERR_NOMEM;
  if (st) {
    free(buf);
    return st;
  }
  *text = buf;
  if (length) *length = len;
  return TSG_OK;
}

void tsg_free(void *p) {
  free(p);
}
