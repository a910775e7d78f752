/* A MuJoCo user's program, for whole-process timing against `tsgflow run`: load an MJCF
 * file, step it to T_END and write every site's position at each multiple of OUTPUT_DT to
 * a CSV file (time, then x y z per site), as tsgflow writes its trajectory.
 *
 *   mujoco_run MODEL.xml T_END OUTPUT_DT OUT.csv
 *
 * Fixed steps of the model's own timestep and integrator (bench/mujoco_compare.c writes
 * the paper's Ex. 1 with --write-ex1-mjcf). */
#include <mujoco/mujoco.h>

#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s MODEL.xml T_END OUTPUT_DT OUT.csv\n", argv[0]);
    return 2;
  }
  char err[1000] = "";
  mjModel *m = mj_loadXML(argv[1], NULL, err, sizeof err);
  if (!m) {
    fprintf(stderr, "mujoco_run: %s\n", err);
    return 2;
  }
  mjData *d = mj_makeData(m);
  FILE *out = fopen(argv[4], "w");
  if (!d || !out) return 1;
  const double t_end = atof(argv[2]), dt = atof(argv[3]), h = m->opt.timestep;
  const long rows = (long)(t_end / dt + 0.5);
  for (long k = 0; k <= rows; k++) {
    while (d->time < (double)k * dt - 0.5 * h)
      mj_step(m, d);
    mj_kinematics(m, d);
    fprintf(out, "%.9g", d->time);
    for (int s = 0; s < m->nsite; s++)
      fprintf(out, ",%.9g,%.9g,%.9g", d->site_xpos[3 * s], d->site_xpos[3 * s + 1],
              d->site_xpos[3 * s + 2]);
    fputc('\n', out);
  }
  int bad = fclose(out) != 0;
  mj_deleteData(d);
  mj_deleteModel(m);
  return bad;
}
