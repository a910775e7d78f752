/* The interface between libtsgflow and its HDF5 module libtsgflow-hdf5.so.
 *
 * libtsgflow does not link HDF5 (libhdf5 maps some 40 shared libraries, libcurl, OpenSSL,
 * GnuTLS, Kerberos, LDAP among them: milliseconds of start-up in every process that links
 * libtsgflow, docs/benchmarks.md §4). The HDF5 writer and reader (src/output/hdf5.c) are
 * built as a module instead, loaded by src/output/h5load.c on the first use of results.h5
 * (tsg_output_open with format hdf5, tsg_results_read of a directory with results.h5).
 * The module links HDF5 and libc only: whatever it needs of libtsgflow comes through
 * tsgo_h5_ctx, so the library is never loaded twice (a CLI linked with libtsgflow.a).
 *
 * The same source compiled with TSGO_H5_BUILTIN (CMake target tsgflow_hdf5_builtin, an
 * object library) defines tsgo_h5_builtin() instead: a program linking it (tests, fuzzers)
 * uses HDF5 directly and loads nothing. */
#ifndef TSG_H5MOD_H
#define TSG_H5MOD_H

#include "output/output_impl.h"

/* Raised whenever tsgo_h5_api, tsgo_h5_ctx or tsgo_rows change. */
#define TSGO_H5_ABI 1
/* The one symbol the module exports. */
#define TSGO_H5_ENTRY "tsgflow_hdf5_module"

/* What the module takes from the library. */
typedef struct {
  const tsgo_quantity *quantities; /* TSGO_NQ entries */
  const char *const *energy_names; /* TSGO_NENERGY entries */
  const char *version;             /* tsg_version() */
} tsgo_h5_ctx;

typedef struct {
  int abi;             /* TSGO_H5_ABI */
  size_t rows_size;    /* sizeof(tsgo_rows) */
  size_t results_size; /* sizeof(tsg_results) */
  const char *version; /* TSG_VERSION_STRING the module was built with */
  tsg_status (*open)(const tsgo_h5_ctx *ctx, tsgo_h5 **out, const tsgo_rows *r, const char *dir,
                     const tsg_output_meta *meta, char *err, size_t n);
  tsg_status (*write)(tsgo_h5 *h, const tsgo_rows *r, char *err, size_t n);
  tsg_status (*close)(tsgo_h5 **h);
  /* Read results.h5 at @p path into @p r (arrays from malloc); 0 or −1 with a message. */
  int (*read)(const char *path, tsg_results *r, char *err, size_t n);
} tsgo_h5_api;

typedef const tsgo_h5_api *(*tsgo_h5_entry_fn)(void);

#endif
