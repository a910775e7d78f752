/* The loader's pre-scan (src/io/prescan.c): one linear pass over a model file before
 * libfyaml sees it, so that every file within the size limit loads or is refused in time
 * and memory linear in its size (docs/reliability.md, "Bounded loading"). */
#ifndef TSG_IO_PRESCAN_H
#define TSG_IO_PRESCAN_H

#include <stddef.h>
#include <stdio.h>

/* Flow nesting refused by the pre-scan (the parser's own limit is 64 levels). */
#define TSGI_PRESCAN_MAX_DEPTH 1000

typedef struct {
  int line, col;     /* 1-based position of the refusal */
  char message[192]; /* "" when the file may be parsed */
} tsgi_prescan_result;

/* Scan @p buf (@p len bytes, UTF-8 checked) and rewrite in place, without changing its
 * meaning, line numbers or the column of any token start, the white space libfyaml
 * 0.7 takes quadratic time on: a run of blanks after a closing bracket or quote moves
 * behind the indicators that follow it (`]   ,` becomes `],   `), and a run that ends
 * the line becomes a comment (`]    ` becomes `] ###`). Refuses (nonzero, @p r set) flow
 * nesting deeper than TSGI_PRESCAN_MAX_DEPTH, and a long run of blanks after a closing
 * bracket or quote followed by other text (invalid YAML). @p depth_limit is the depth
 * named in the message. */
int tsgi_prescan(char *buf, size_t len, int depth_limit, tsgi_prescan_result *r);

/* Open a model file for reading without blocking (O_NONBLOCK: a FIFO with no writer
 * would block open() and read()); regular files, directories (refused by the caller) and
 * character devices (read up to the size limit) are opened, a FIFO or a socket fails
 * with errno ENODEV. NULL with errno on failure; tsgi_open_error() says why. */
FILE *tsgi_open_input(const char *path);
const char *tsgi_open_error(int e);

#endif
