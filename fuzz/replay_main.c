/* A main() for the fuzz targets without libFuzzer: runs each input file given (or every
 * file of each directory given) once, for replaying a corpus under valgrind, which sees
 * what the sanitizers do not (reads of uninitialised memory). Built as
 * fuzz_loader_replay and fuzz_builder_replay against the uninstrumented library;
 * fuzz/run.sh runs them when FUZZ_VALGRIND=1. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    perror(path);
    return 1;
  }
  size_t cap = 1 << 16, len = 0;
  uint8_t *buf = malloc(cap);
  size_t got;
  while (buf && (got = fread(buf + len, 1, cap - len, f)) > 0) {
    len += got;
    if (len == cap) {
      uint8_t *nb = realloc(buf, cap *= 2);
      if (!nb) free(buf);
      buf = nb;
    }
  }
  fclose(f);
  if (!buf) return 1;
  LLVMFuzzerTestOneInput(buf, len);
  free(buf);
  return 0;
}

int main(int argc, char **argv) {
  int bad = 0, n = 0;
  for (int i = 1; i < argc; i++) {
    struct stat st;
    if (stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode)) {
      DIR *d = opendir(argv[i]);
      struct dirent *e;
      while (d && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char p[4096];
        snprintf(p, sizeof p, "%s/%s", argv[i], e->d_name);
        if (stat(p, &st) == 0 && S_ISREG(st.st_mode)) bad |= run_file(p), n++;
      }
      if (d) closedir(d);
    } else {
      bad |= run_file(argv[i]), n++;
    }
  }
  fprintf(stderr, "replayed %d inputs\n", n);
  return bad;
}
