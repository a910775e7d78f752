/* The output directory of a run, kept safe (docs/reliability.md, "Run directories"):
 *  - one writer at a time: DIR/tsgflow.lock holds the writer's pid under flock();
 *  - inputs are never written over: files are compared by device and inode, not name;
 *  - the directory says it is in progress: summary.json with "status": "running" and
 *    the model's identity is written first, and the previous run's outputs are removed;
 *  - files are replaced through temporary files in the same directory (O_EXCL,
 *    O_NOFOLLOW) and rename; stale temporary files of a killed run are removed. */
#ifndef TSG_CLI_RUNDIR_H
#define TSG_CLI_RUNDIR_H

#include <stdio.h>
#include <sys/types.h>

typedef struct {
  char *dir;      /* the directory as given (malloc'ed) */
  int lock_fd;    /* -1: not locked */
  char *kept[16]; /* paths of cli_rundir_keep(), freed by cli_rundir_close() */
  int n_kept;
} cli_rundir;

/* Create DIR (and its parents) and take its lock. Prints the one-line error and returns
   an exit status (2) on failure, 0 on success. */
int cli_rundir_open(cli_rundir *d, const char *dir);
/* Release the lock and free. */
void cli_rundir_close(cli_rundir *d);

/* DIR/NAME, malloc'ed (no length limit); NULL when out of memory. */
char *cli_rundir_path(const cli_rundir *d, const char *name);

/* The same, owned by @p d (freed by cli_rundir_close()); exits when out of memory. */
char *cli_rundir_keep(cli_rundir *d, const char *name);

/* Nonzero when paths @p a and @p b name the same file (device and inode, through links). */
int cli_same_file(const char *a, const char *b);

/* Refuse (message, exit status 2) when input file @p input is one of the files the run
   writes or removes in DIR, except DIR/model.yaml, which the run then leaves alone.
   Returns 0 when safe. */
int cli_rundir_guard_input(const cli_rundir *d, const char *input);

/* Start a run: remove stale temporary files, and unless @p resume the previous run's
   outputs (never a file that is @p model); then write summary.json with
   "status": "running", the model's path and identity (its FNV-1a hash, in @p hash),
   the pid and the start time. Prints the error and returns 2 on failure. */
int cli_rundir_begin(cli_rundir *d, const char *model, int resume, char hash[32]);

/* Copy the model file to DIR/model.yaml atomically, unless it is that file. 0 or -1. */
int cli_rundir_copy_model(const cli_rundir *d, const char *model);

/* Create DIR/NAME afresh for streaming (a trajectory): whatever is at that name (a link
   planted there, an old file) is unlinked first, and the new file is created with
   O_EXCL | O_NOFOLLOW. NULL with errno on failure. */
FILE *cli_rundir_create(const cli_rundir *d, const char *name);

/* After a failed write, cut @p f back to @p good bytes (the end of the last complete
   row), so that no torn row is left. */
void cli_rundir_trim(FILE *f, long good);

/* Write @p s with control characters escaped (\n, \e as \033...): a path in a one-line
   message. */
void cli_print_escaped(FILE *f, const char *s);
/* The same into a static buffer (for a "%s"). */
const char *cli_escaped(const char *s);

#endif
