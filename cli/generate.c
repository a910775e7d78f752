/* tsgflow generate: placeholder until implemented. */
#include <stdio.h>

#include "cli.h"

int cmd_generate(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "tsgflow generate: not implemented yet\n");
  return EXIT_INTERNAL;
}
