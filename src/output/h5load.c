/* Loading the HDF5 module libtsgflow-hdf5.so on first use (src/output/h5mod.h).
 *
 * Where it is looked for, first found wins:
 *   1. linked in (tsgo_h5_builtin, the object library tsgflow_hdf5_builtin): no loading;
 *   2. $TSGFLOW_HDF5_MODULE, a path: that file only;
 *   3. beside the object holding this code (libtsgflow.so, or the program linked with
 *      libtsgflow.a), then in TSG_H5_BIN_TO_LIB relative to it (bin/ to lib/ of an install);
 *   4. by name through the dynamic linker's search (LD_LIBRARY_PATH, RUNPATH, ld.so.cache);
 *   5. in the configured library directory TSG_H5_LIBDIR.
 * A module built from another version or another layout of tsgo_rows is skipped. The
 * module is never unloaded (HDF5 registers exit handlers). Nothing is printed: a failure
 * is one line in the caller's error buffer. */
#define _GNU_SOURCE /* dladdr1, struct link_map */
#include <dlfcn.h>
#include <limits.h>
#include <link.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/h5mod.h"

#ifndef TSG_H5_MODULE_FILE
#define TSG_H5_MODULE_FILE "libtsgflow-hdf5.so"
#endif
#ifndef TSG_H5_BIN_TO_LIB
#define TSG_H5_BIN_TO_LIB "../lib"
#endif

/* Defined only when tsgflow_hdf5_builtin is linked in (weak: NULL otherwise). */
const tsgo_h5_api *tsgo_h5_builtin(void) __attribute__((weak, visibility("hidden")));

static pthread_once_t h5_once = PTHREAD_ONCE_INIT;
static const tsgo_h5_api *h5_api;
static char h5_why[1024];       /* why the last candidate that exists was refused */
static char h5_where[PATH_MAX]; /* the directory of step 3 */
static const tsgo_h5_ctx h5_ctx = {tsgo_quantities, tsgo_energy_names, TSG_VERSION_STRING};

static int usable(const tsgo_h5_api *a) {
  return a && a->abi == TSGO_H5_ABI && a->rows_size == sizeof(tsgo_rows) &&
         a->results_size == sizeof(tsg_results) && a->version &&
         !strcmp(a->version, TSG_VERSION_STRING);
}

/* Load @p path; a failure is kept in h5_why if @p report or the file exists (a module that
   does not load, e.g. for a missing libhdf5, says more than the candidates not there). */
static int try_file(const char *path, int report) {
  void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char *e = dlerror();
    if (report || (strchr(path, '/') && access(path, F_OK) == 0))
      snprintf(h5_why, sizeof h5_why, "%s", e ? e : path);
    return 0;
  }
  void *sym = dlsym(h, TSGO_H5_ENTRY);
  tsgo_h5_entry_fn entry = NULL;
  if (sym) memcpy(&entry, &sym, sizeof entry);
  const tsgo_h5_api *a = entry ? entry() : NULL;
  if (!usable(a)) {
    snprintf(h5_why, sizeof h5_why, "%s: built for another version of tsgflow (%s)", path,
             a && a->version ? a->version : "no entry point");
    return 0; /* left loaded: unloading HDF5 is not safe */
  }
  h5_api = a;
  return 1;
}

static int try_in(const char *dir, const char *rel) {
  char path[PATH_MAX + 64];
  int k = snprintf(path, sizeof path, "%s%s%s/%s", dir, *rel ? "/" : "", rel, TSG_H5_MODULE_FILE);
  return k > 0 && (size_t)k < sizeof path && try_file(path, 0);
}

/* The directory of the file holding this code: the program itself when linked statically. */
static int own_dir(char *dir, size_t n) {
  Dl_info info;
  struct link_map *map = NULL;
  char buf[PATH_MAX];
  const char *file = NULL;
  if (dladdr1((void *)&h5_ctx, &info, (void **)&map, RTLD_DL_LINKMAP) && map && map->l_name &&
      map->l_name[0])
    file = map->l_name;
  else {
    ssize_t k = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (k <= 0) return 0;
    buf[k] = 0;
    file = buf;
  }
  char real[PATH_MAX];
  if (!realpath(file, real)) return 0;
  char *slash = strrchr(real, '/');
  if (!slash) return 0;
  *slash = 0;
  return snprintf(dir, n, "%s", real[0] ? real : "/") < (int)n;
}

static void load_once(void) {
  if (tsgo_h5_builtin && usable(tsgo_h5_builtin())) {
    h5_api = tsgo_h5_builtin();
    return;
  }
  const char *env = getenv("TSGFLOW_HDF5_MODULE");
  if (env && *env) {
    try_file(env, 1); /* that file only */
    return;
  }
  if (own_dir(h5_where, sizeof h5_where) &&
      (try_in(h5_where, "") || try_in(h5_where, TSG_H5_BIN_TO_LIB)))
    return;
  if (try_file(TSG_H5_MODULE_FILE, 0)) return;
#ifdef TSG_H5_LIBDIR
  if (try_in(TSG_H5_LIBDIR, "")) return;
#endif
}

/* The module, or NULL with the reason in @p err. */
static const tsgo_h5_api *module(char *err, size_t n) {
  pthread_once(&h5_once, load_once);
  if (!h5_api && err && n) {
    if (h5_why[0])
      snprintf(err, n, "HDF5 output needs the module %s: %s", TSG_H5_MODULE_FILE, h5_why);
    else
      snprintf(err, n,
               "HDF5 output needs the module %s: not found beside %s, in the library path"
#ifdef TSG_H5_LIBDIR
               " or in " TSG_H5_LIBDIR
#endif
               " (TSGFLOW_HDF5_MODULE may name it)",
               TSG_H5_MODULE_FILE, h5_where[0] ? h5_where : "the program");
  }
  return h5_api;
}

tsg_status tsgo_h5_open(tsgo_h5 **out, const tsgo_rows *r, const char *dir,
                        const tsg_output_meta *meta, char *err, size_t n) {
  *out = NULL;
  const tsgo_h5_api *a = module(err, n);
  return a ? a->open(&h5_ctx, out, r, dir, meta, err, n) : TSG_ERR_IO;
}

tsg_status tsgo_h5_write(tsgo_h5 *h, const tsgo_rows *r, char *err, size_t n) {
  return h5_api->write(h, r, err, n); /* h exists: the module is loaded */
}

tsg_status tsgo_h5_close(tsgo_h5 **h) {
  if (!h || !*h) return TSG_OK;
  return h5_api->close(h);
}

int tsgo_h5_read(const char *path, tsg_results *r, char *err, size_t n) {
  const tsgo_h5_api *a = module(err, n);
  return a ? a->read(path, r, err, n) : -1;
}
