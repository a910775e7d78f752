/* tsgflow animate DIR [-o FILE.mp4|.gif] [--fps F] [--view iso|x|y|z]: a movie of a run,
 * PLplot frames (libtsgflow-plot) encoded by Debian's ffmpeg program. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "tsgflow.h"
#include "tsgflow_plot.h"

static int usage(FILE *f, int code) {
  fprintf(f, "usage: tsgflow animate DIR [-o FILE.mp4|FILE.gif] [--fps F] [--view iso|x|y|z]\n"
             "\n"
             "A movie of the run in DIR (results.h5 or trajectory.csv, model.yaml): one frame\n"
             "per output row, 800x800 pixels, encoded by ffmpeg. Default: DIR/run.mp4,\n"
             "25 frames per second, isometric view.\n");
  return code;
}

/* ffmpeg -framerate F -i PATTERN [...] OUT; 0 when it succeeded. */
static int encode(const char *pattern, double fps, const char *out) {
  char rate[32];
  snprintf(rate, sizeof rate, "%g", fps);
  int gif = strlen(out) > 4 && !strcmp(out + strlen(out) - 4, ".gif");
  const char *argv_mp4[] = {"ffmpeg", "-y",       "-loglevel", "error", "-framerate", rate, "-i",
                            pattern,  "-pix_fmt", "yuv420p",   "-c:v",  "libx264",    out,  NULL};
  const char *argv_gif[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate",
                            rate,     "-i", pattern,     out,     NULL};
  pid_t pid = fork();
  if (pid == 0) {
    execvp("ffmpeg", (char *const *)(gif ? argv_gif : argv_mp4));
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int cmd_animate(int argc, char **argv) {
  const char *dir = NULL, *out = NULL, *view = "iso";
  double fps = 25;
  for (int i = 1; i < argc; i++) {
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return usage(stdout, EXIT_OK);
    if (!strcmp(argv[i], "-o") && v)
      out = v, i++;
    else if (!strcmp(argv[i], "--fps") && v && (fps = strtod(v, NULL)) > 0)
      i++;
    else if (!strcmp(argv[i], "--view") && v && strchr("ixyz", v[0]) && strlen(v) <= 3)
      view = v, i++;
    else if (argv[i][0] != '-' && !dir)
      dir = argv[i];
    else {
      fprintf(stderr, "tsgflow animate: bad argument '%s'\n", argv[i]);
      return usage(stderr, EXIT_USAGE);
    }
  }
  if (!dir) return usage(stderr, EXIT_USAGE);
  char path[4096], frames[4200], pattern[4300], outbuf[4200], err[1024];
  snprintf(path, sizeof path, "%s/model.yaml", dir);
  tsg_model *m = NULL;
  tsg_results r;
  if (tsg_model_load(path, &m, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return EXIT_USAGE;
  }
  if (tsg_results_read(dir, &r, err, sizeof err)) {
    fprintf(stderr, "%s: error: %s\n", dir, err);
    tsg_model_destroy(&m);
    return EXIT_USAGE;
  }
  if (!out) snprintf(outbuf, sizeof outbuf, "%s/run.mp4", dir), out = outbuf;
  snprintf(frames, sizeof frames, "%s/.frames", dir);
  mkdir(frames, 0777);
  snprintf(pattern, sizeof pattern, "%s/frame_%%05d.png", frames);
  int code = EXIT_OK;
  if (tsg_plot_animation_frames(m, &r, pattern, view[0], 800, 800, err, sizeof err)) {
    fprintf(stderr, "%s: error: %s\n", dir, err);
    code = EXIT_INTERNAL;
  } else if (encode(pattern, fps, out)) {
    fprintf(stderr, "%s: error: ffmpeg could not encode the frames\n", out);
    code = EXIT_INTERNAL;
  } else {
    printf("wrote %s (%d frames, %g per second)\n", out, r.rows, fps);
  }
  for (int k = 0; k < r.rows; k++) { /* the frames are temporary */
    snprintf(path, sizeof path, pattern, k);
    remove(path);
  }
  rmdir(frames);
  tsg_results_free(&r);
  tsg_model_destroy(&m);
  return code;
}
