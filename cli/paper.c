/* tsgflow paper: placeholder until implemented. */
#include <stdio.h>

#include "cli.h"

int cmd_paper(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "tsgflow paper: not implemented yet\n");
  return EXIT_INTERNAL;
}
