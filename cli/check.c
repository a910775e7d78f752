/* tsgflow check: placeholder until implemented. */
#include <stdio.h>

#include "cli.h"

int cmd_check(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "tsgflow check: not implemented yet\n");
  return EXIT_INTERNAL;
}
