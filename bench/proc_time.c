/* Whole-process timing, paired: run each of several commands in turn, N rounds, and report
 * per command the median and the minimum of the wall time (fork to exit, CLOCK_MONOTONIC)
 * and of the CPU time the process and its threads used (user + system, RUSAGE_CHILDREN).
 * Paired rounds (A B C A B C ...) let a shared machine's load fall on all commands alike.
 *
 *   proc_time [--rounds N] [--csv] -- NAME1 CMD1 ARGS... -- NAME2 CMD2 ARGS... [-- ...]
 *
 * Output, one line per command: name, rounds, wall median and min (ms), CPU median and min
 * (ms); with --csv as "proc,NAME,N,wall_med_ms,wall_min_ms,cpu_med_ms,cpu_min_ms". A
 * command that exits non-zero stops the program with exit status 1. Standard output of the
 * commands goes to /dev/null. */
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double children_cpu(void) {
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

enum { MAX_CMDS = 8 };

typedef struct {
  const char *name;
  char **argv;
  double *wall, *cpu;
} proc_cmd;

/* Run argv once; wall and CPU seconds in *wall, *cpu. Returns the exit status (or −1). */
static int run_once(char **argv, double *wall, double *cpu) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid;
  double c0 = children_cpu(), w0 = now();
  int rc = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  *wall = now() - w0;
  *cpu = children_cpu() - c0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static double min_of(const double *v, int n) {
  double m = v[0];
  for (int k = 1; k < n; k++)
    m = v[k] < m ? v[k] : m;
  return m;
}

/* Split argv at "--" into commands: the word after each "--" is the name. */
static int parse_cmds(int argc, char **argv, int first, proc_cmd *cmd) {
  int nc = 0;
  for (int i = first; i < argc; i++) {
    if (strcmp(argv[i], "--") != 0) continue;
    argv[i] = NULL; /* ends the previous command's argv */
    if (i + 2 >= argc || nc == MAX_CMDS) return -1;
    cmd[nc].name = argv[i + 1];
    cmd[nc].argv = argv + i + 2;
    nc++;
  }
  return nc;
}

int main(int argc, char **argv) {
  int rounds = 21, csv = 0, i = 1;
  for (; i < argc && strcmp(argv[i], "--") != 0; i++) {
    if (!strcmp(argv[i], "--rounds") && i + 1 < argc)
      rounds = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--csv"))
      csv = 1;
  }
  proc_cmd cmd[MAX_CMDS];
  int nc = parse_cmds(argc, argv, i, cmd);
  if (nc <= 0 || rounds < 1) {
    fprintf(stderr, "usage: %s [--rounds N] [--csv] -- NAME CMD ARGS... [-- NAME CMD ...]\n",
            argv[0]);
    return 2;
  }
  for (int c = 0; c < nc; c++) {
    cmd[c].wall = malloc(sizeof(double) * (size_t)rounds);
    cmd[c].cpu = malloc(sizeof(double) * (size_t)rounds);
    if (!cmd[c].wall || !cmd[c].cpu) return 1;
  }
  for (int r = 0; r < rounds; r++)
    for (int c = 0; c < nc; c++)
      if (run_once(cmd[c].argv, &cmd[c].wall[r], &cmd[c].cpu[r]) != 0) {
        fprintf(stderr, "proc_time: %s (%s) failed\n", cmd[c].name, cmd[c].argv[0]);
        return 1;
      }
  for (int c = 0; c < nc; c++) {
    double wmin = min_of(cmd[c].wall, rounds), cmin = min_of(cmd[c].cpu, rounds);
    double wmed = median(cmd[c].wall, rounds), cmed = median(cmd[c].cpu, rounds);
    if (csv)
      printf("proc,%s,%d,%.3f,%.3f,%.3f,%.3f\n", cmd[c].name, rounds, 1e3 * wmed, 1e3 * wmin,
             1e3 * cmed, 1e3 * cmin);
    else
      printf("%-24s %3d runs: wall median %7.2f ms (min %7.2f), CPU median %7.2f ms (min %7.2f)\n",
             cmd[c].name, rounds, 1e3 * wmed, 1e3 * wmin, 1e3 * cmed, 1e3 * cmin);
    free(cmd[c].wall);
    free(cmd[c].cpu);
  }
  return 0;
}
