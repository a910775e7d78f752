/* tsgflow plot: placeholder until implemented. */
#include <stdio.h>

#include "cli.h"

int cmd_plot(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "tsgflow plot: not implemented yet\n");
  return EXIT_INTERNAL;
}
