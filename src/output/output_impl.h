/* Private parts of the output library (src/output/): the quantity table, the per-row
 * values and the three file writers. */
#ifndef TSG_OUTPUT_IMPL_H
#define TSG_OUTPUT_IMPL_H

#include <stdio.h>

#include "model/model_impl.h"
#include "tsgflow_output.h"

#define TSGO_NQ 8       /* quantities */
#define TSGO_NENERGY 10 /* terms of tsg_energy */

/* One quantity: its name, how many members and components a row holds. */
typedef struct {
  unsigned bit;
  const char *name;  /* as in files and on the command line */
  const char *h5;    /* HDF5 dataset path ("" for energy: one dataset per term) */
  const char *units; /* SI unit of every value */
  char member;       /* 'n' node, 's' string, 'b' bar, 'c' constraint row, 'e' energy term */
  int comp;          /* values per member: 3 for vectors, else 1 */
} tsgo_quantity;

/* fprintf() in the C numeric locale (core/cnum.h): '.' as the decimal point whatever the
 * caller's locale. Returns the count written, < 0 on failure. */
int tsgo_fprintf(FILE *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* printf("%.17g", x) into @p out (TSGO_G17_MAX bytes), '.' whatever the locale, without
 * printf for most numbers (src/output/g17.c). Returns the length. */
#define TSGO_G17_MAX 32
int tsgo_g17(char *out, double x);

extern const tsgo_quantity tsgo_quantities[TSGO_NQ];
extern const char *const tsgo_energy_names[TSGO_NENERGY];

/* The members a run records and the values of one row. */
typedef struct {
  const tsg_model *m;
  unsigned q;            /* quantity bits */
  int nn, ns, nb;        /* selected nodes, strings, bars */
  int *node, *str, *bar; /* 0-based indices of the selection */
  int np;                /* constraint rows */
  double t;
  double *val[TSGO_NQ]; /* values of each quantity in this row */
  int count[TSGO_NQ];   /* values per row of each quantity */
  /* scratch */
  double *xyz, *vel, *ten, *l0, *tc, *n, *nd, *f;
} tsgo_rows;

tsg_status tsgo_rows_init(tsgo_rows *r, const tsg_model *m, const tsg_output_options *o, char *err,
                          size_t n);
void tsgo_rows_free(tsgo_rows *r);
/* Fill the values of every recorded quantity from the simulation's current state. */
tsg_status tsgo_rows_fill(tsgo_rows *r, tsg_sim *sim);
/* 1-based number of member k of quantity qi (row of P for constraint forces). */
int tsgo_member_id(const tsgo_rows *r, int qi, int k);

/* ---- CSV: trajectory.csv and QUANTITY.csv --------------------------------------- */
typedef struct tsgo_csv tsgo_csv;
tsg_status tsgo_csv_open(tsgo_csv **out, const tsgo_rows *r, const char *dir, long keep, char *err,
                         size_t n);
tsg_status tsgo_csv_write(tsgo_csv *c, const tsgo_rows *r, char *err, size_t n);
tsg_status tsgo_csv_close(tsgo_csv **c);

/* ---- HDF5: results.h5 ---------------------------------------------------------- */
/* These four load the HDF5 module on first use (src/output/h5load.c, h5mod.h). */
typedef struct tsgo_h5 tsgo_h5;
tsg_status tsgo_h5_open(tsgo_h5 **out, const tsgo_rows *r, const char *dir,
                        const tsg_output_meta *meta, char *err, size_t n);
tsg_status tsgo_h5_write(tsgo_h5 *h, const tsgo_rows *r, char *err, size_t n);
tsg_status tsgo_h5_close(tsgo_h5 **h);
/* Read results.h5 at @p path (tsg_results_read): 0, or −1 with a message in @p err. */
int tsgo_h5_read(const char *path, tsg_results *r, char *err, size_t n);

/* ---- VTK: vtk/frame_NNNNN.vtp and run.pvd ---------------------------------------- */
typedef struct tsgo_vtk tsgo_vtk;
tsg_status tsgo_vtk_open(tsgo_vtk **out, const tsgo_rows *r, const char *dir, long keep, char *err,
                         size_t n);
tsg_status tsgo_vtk_write(tsgo_vtk *v, const tsgo_rows *r, tsg_sim *sim, char *err, size_t n);
tsg_status tsgo_vtk_close(tsgo_vtk **v);

/* The model's `output:` block as YAML (nothing when the options are the defaults). */
void tsgo_write_yaml(FILE *f, const tsg_model *m);

/* The model's output options (NULL if none were set). */
const tsg_output_options *tsgo_model_spec(const tsg_model *m);

#endif
