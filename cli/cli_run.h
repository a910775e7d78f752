/* The run driver shared by `tsgflow run` and `tsgflow paper`. */
#ifndef TSG_CLI_RUN_H
#define TSG_CLI_RUN_H

#include "tsgflow.h"

typedef struct {
  const char *model;                   /* model file */
  const char *outdir;                  /* output directory */
  double t_end, rtol, atol, output_dt; /* NAN: the model's own */
  int method, solver, project;         /* < 0: the model's own */
  int quiet, no_progress;
  double checkpoint_every;      /* simulated seconds between checkpoints; NAN or <= 0: none */
  int resume;                   /* nonzero: continue the run in outdir from its checkpoint */
  int output_format;            /* tsg_output_format; < 0: the model's */
  unsigned quantities;          /* TSG_Q_* bits; 0: the model's */
  int vtk;                      /* < 0: the model's; 1: write VTK frames */
  const char *const *overrides; /* --set PATH=VALUE, applied in order (H8) */
  int n_overrides;
} cli_run_args;

typedef struct {
  double wall_seconds, t_reached;
  tsg_stats stats;
  tsg_energy e0, e1;
} cli_run_result;

void cli_run_defaults(cli_run_args *a);
/* Run one model into a->outdir; returns the exit status. */
int cli_run_model(const cli_run_args *a, cli_run_result *res);

double cli_wall_now(void);
int cli_mkdir_p(const char *dir);

#endif
