/* The tsgflow command line: one function per subcommand, each returning the process
 * exit status (0 ok, 1 internal error, 2 bad input or usage, 3 the simulation failed). */
#ifndef TSG_CLI_H
#define TSG_CLI_H

#include "tsgflow.h"

enum { EXIT_OK = 0, EXIT_INTERNAL = 1, EXIT_USAGE = 2, EXIT_SIMFAIL = 3 };

int cmd_check(int argc, char **argv);    /* cli/check.c */
int cmd_run(int argc, char **argv);      /* cli/run.c */
int cmd_generate(int argc, char **argv); /* cli/generate.c */
int cmd_paper(int argc, char **argv);    /* cli/paper.c */
int cmd_plot(int argc, char **argv);     /* cli/plot.c */
int cmd_animate(int argc, char **argv);  /* cli/animate.c (H6) */
int cmd_sweep(int argc, char **argv);    /* cli/sweep.c (H8) */
int cmd_statics(int argc, char **argv);  /* cli/statics.c: prestress equilibrium formfind modes */

/* Map a library status to an exit status. */
int cli_exit_for(tsg_status status);

#endif
