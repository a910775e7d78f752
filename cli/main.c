/* tsgflow command line entry point: dispatch to subcommands.
 *
 * Built twice (root CMakeLists.txt, docs/benchmarks.md §4): tsgflow-full has every
 * command; tsgflow (TSG_CLI_LIGHT) has check, run, generate and sweep and hands every other
 * command to tsgflow-full beside it, so that a run never maps PLplot or OpenBLAS. */
#include "cli.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "tsgflow.h"

static void usage(FILE *f) {
  fprintf(f, "usage: tsgflow COMMAND [ARGS]\n"
             "\n"
             "Nonlinear dynamics of tensegrity structures in fluids (SI units).\n"
             "\n"
             "commands:\n"
             "  check MODEL                 validate a model and print its sizes, tensions and\n"
             "                              the static equilibrium residual of its initial state\n"
             "  run MODEL [-o DIR] [...]    simulate; writes DIR/trajectory.csv, DIR/summary.json\n"
             "  generate KIND [...]         write a model file (prism, tower, icosahedron, ...)\n"
             "  paper [-o DIR]              run the paper's numerical study with figures\n"
             "  plot DIR                    draw the figures of a run\n"
             "  sweep SWEEP.yaml -o DIR     run a parameter sweep (-j N workers, or mpirun)\n"
             "  prestress MODEL [--json F]  self-stress states, mechanisms, feasible prestress\n"
             "  equilibrium MODEL [-o OUT]  static equilibrium (Newton); writes the model there\n"
             "  modes MODEL [--json F]      frequencies, damping, shapes about the equilibrium\n"
             "  formfind MODEL [-o OUT]     geometry from force densities (force density method)\n"
             "\n"
             "  tsgflow COMMAND --help      options of a command\n"
             "  tsgflow --version           version\n"
             "\n"
             "exit status: 0 ok, 1 internal error, 2 bad input or usage, 3 simulation failed\n");
}

int cli_exit_for(tsg_status status) {
  switch (status) {
  case TSG_OK:
    return EXIT_OK;
  case TSG_ERR_ARG:
  case TSG_ERR_INPUT:
  case TSG_ERR_IO:
  case TSG_ERR_SINGULAR:
  case TSG_ERR_TOO_LARGE:
    return EXIT_USAGE;
  case TSG_ERR_SOLVER:
  case TSG_ERR_DIVERGED:
  case TSG_ERR_INTERRUPTED:
    return EXIT_SIMFAIL;
  default:
    return EXIT_INTERNAL;
  }
}

#ifdef TSG_CLI_LIGHT
/* Run the command argv[0] (argv[-1] is "tsgflow") in tsgflow-full beside this program. */
static int hand_over(int argc, char **argv) {
  (void)argc;
  char self[PATH_MAX], helper[PATH_MAX + 16];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    fprintf(stderr, "tsgflow %s: cannot locate this program (/proc/self/exe): %s\n", argv[0],
            strerror(errno));
    return EXIT_INTERNAL;
  }
  self[n] = 0;
  char *slash = strrchr(self, '/');
  if (slash) *slash = 0;
  snprintf(helper, sizeof helper, "%s/tsgflow-full", self);
  fflush(NULL);
  argv[-1] = helper;
  execv(helper, argv - 1);
  fprintf(stderr, "tsgflow %s: this command runs in %s: %s\n", argv[0], helper, strerror(errno));
  return EXIT_INTERNAL;
}
#define FULL(fn) hand_over
#else
#define FULL(fn) fn
#endif

int main(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return EXIT_USAGE;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    usage(stdout);
    return EXIT_OK;
  }
  if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) {
    printf("tsgflow %s\n", tsg_version());
    return EXIT_OK;
  }
  static const struct {
    const char *name;
    int (*fn)(int, char **);
  } cmds[] = {{"check", cmd_check},
              {"run", cmd_run},
              {"generate", cmd_generate},
              {"paper", FULL(cmd_paper)},
              {"plot", FULL(cmd_plot)},
              {"prestress", FULL(cmd_statics)}, /* statics: cli/statics.c */
              {"equilibrium", FULL(cmd_statics)},
              {"modes", FULL(cmd_statics)},
              {"formfind", FULL(cmd_statics)},
              {"sweep", cmd_sweep},            /* cli/sweep.c (H8) */
              {"animate", FULL(cmd_animate)}}; /* cli/animate.c (H6) */
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
    if (!strcmp(cmd, cmds[i].name)) return cmds[i].fn(argc - 1, argv + 1);
  fprintf(stderr, "tsgflow: unknown command '%s' (try tsgflow --help)\n", cmd);
  return EXIT_USAGE;
}
