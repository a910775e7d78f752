/* VTK XML PolyData for ParaView: DIR/vtk/frame_NNNNN.vtp per row (points = nodes, lines =
 * bars then strings; cell data kind, tension, slack; point data velocity), the ground
 * and the still free surface as their own PolyData (vtk/ground.vtp, vtk/surface.vtp),
 * and DIR/run.pvd listing the frames with their times (rewritten after every frame). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/cnum.h"
#include "output/output_impl.h"

struct tsgo_vtk {
  char dir[4096];
  double *times, *ten;
  long n, cap;
  int ground, surface; /* static pieces written */
};

static int add_time(tsgo_vtk *v, double t) {
  if (v->n == v->cap) {
    long c = v->cap ? 2 * v->cap : 256;
    double *p = realloc(v->times, sizeof(double) * (size_t)c);
    if (!p) return -1;
    v->times = p, v->cap = c;
  }
  v->times[v->n++] = t;
  return 0;
}

/* A horizontal rectangle at height z around the initial nodes (padded by their extent,
   at least 1 m), as a PolyData of one polygon. */
static int write_plane(const char *path, const tsg_model *m, double z) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int i = 0; i < m->n_nodes; i++)
    for (int k = 0; k < 2; k++) {
      lo[k] = fmin(lo[k], m->node_xyz[3 * i + k]);
      hi[k] = fmax(hi[k], m->node_xyz[3 * i + k]);
    }
  double pad = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), 1.0);
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
             "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\"4\" "
             "NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"1\">\n"
             "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  double x0 = lo[0] - pad, x1 = hi[0] + pad, y0 = lo[1] - pad, y1 = hi[1] + pad;
  tsgo_fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", x0,
               y0, z, x1, y0, z, x1, y1, z, x0, y1, z);
  fprintf(f,
          "</DataArray></Points>\n<Polys>\n"
          "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>\n"
          "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4</DataArray>\n"
          "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  return fclose(f) ? -1 : 0;
}

/* Times of the frames of an earlier run.pvd (part 0), for a resume. */
static int read_pvd(tsgo_vtk *v, long keep) {
  char path[4200], line[4096];
  snprintf(path, sizeof path, "%s/run.pvd", v->dir);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  while (v->n < keep && fgets(line, sizeof line, f)) {
    const char *p = strstr(line, "timestep=\"");
    if (!p || !strstr(line, "part=\"0\"")) continue;
    if (add_time(v, tsgi_strtod(p + 10, NULL))) break;
  }
  fclose(f);
  return v->n == keep ? 0 : -1;
}

tsg_status tsgo_vtk_open(tsgo_vtk **out, const tsgo_rows *r, const char *dir, long keep, char *err,
                         size_t n) {
  tsgo_vtk *v = calloc(1, sizeof *v);
  if (!v) return TSG_ERR_NOMEM;
  *out = v;
  snprintf(v->dir, sizeof v->dir, "%s", dir);
  v->ten = malloc(sizeof(double) * (size_t)r->m->ns + 1);
  char path[4200];
  snprintf(path, sizeof path, "%s/vtk", dir);
  if (!v->ten || (mkdir(path, 0777) && errno != EEXIST)) {
    snprintf(err, n, "%s: cannot create: %s", path, strerror(errno));
    return TSG_ERR_IO;
  }
  if (keep >= 0 && read_pvd(v, keep)) {
    snprintf(err, n, "%s/run.pvd: cannot resume: fewer than %ld frames", dir, keep);
    return TSG_ERR_IO;
  }
  const tsg_model *m = r->m;
  if (m->ground.enabled) {
    snprintf(path, sizeof path, "%s/vtk/ground.vtp", dir);
    if (write_plane(path, m, m->ground.height)) goto fail;
    v->ground = 1;
  }
  if (m->fluid.has_surface) {
    snprintf(path, sizeof path, "%s/vtk/surface.vtp", dir);
    if (write_plane(path, m, m->fluid.surface)) goto fail;
    v->surface = 1;
  }
  return TSG_OK;
fail:
  snprintf(err, n, "%s: cannot write: %s", path, strerror(errno));
  return TSG_ERR_IO;
}

static void put_array(FILE *f, const char *type, const char *name, int comp) {
  fprintf(f, "<DataArray type=\"%s\" Name=\"%s\"", type, name);
  if (comp > 1) fprintf(f, " NumberOfComponents=\"%d\"", comp);
  fputs(" format=\"ascii\">\n", f);
}

static void frame_body(FILE *f, const tsgo_rows *r, const double *ten) {
  const tsg_model *m = r->m;
  int N = m->n_nodes, nb = m->n_bars, ns = m->ns;
  fprintf(f,
          "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
          "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\"%d\" "
          "NumberOfVerts=\"0\" NumberOfLines=\"%d\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
          N, nb + ns);
  fputs("<Points>\n", f);
  put_array(f, "Float64", "position", 3);
  for (int i = 0; i < N; i++)
    tsgo_fprintf(f, "%.17g %.17g %.17g\n", r->xyz[3 * i], r->xyz[3 * i + 1], r->xyz[3 * i + 2]);
  fputs("</DataArray>\n</Points>\n<PointData Vectors=\"velocity\">\n", f);
  put_array(f, "Float64", "velocity", 3);
  for (int i = 0; i < N; i++)
    tsgo_fprintf(f, "%.17g %.17g %.17g\n", r->vel[3 * i], r->vel[3 * i + 1], r->vel[3 * i + 2]);
  fputs("</DataArray>\n</PointData>\n<CellData Scalars=\"tension\">\n", f);
  put_array(f, "Int32", "kind", 1); /* 0 bar, 1 string */
  for (int c = 0; c < nb + ns; c++)
    fputs(c < nb ? "0\n" : "1\n", f);
  fputs("</DataArray>\n", f);
  put_array(f, "Float64", "tension", 1);
  for (int c = 0; c < nb + ns; c++)
    tsgo_fprintf(f, "%.17g\n", c < nb ? 0.0 : ten[c - nb]);
  fputs("</DataArray>\n", f);
  put_array(f, "Int32", "slack", 1);
  for (int c = 0; c < nb + ns; c++)
    fputs(c >= nb && ten[c - nb] == 0.0 ? "1\n" : "0\n", f);
  fputs("</DataArray>\n</CellData>\n<Lines>\n", f);
  put_array(f, "Int32", "connectivity", 1);
  for (int i = 0; i < nb; i++)
    fprintf(f, "%d %d\n", m->bars[i].nodes[0] - 1, m->bars[i].nodes[1] - 1);
  for (int s = 0; s < ns; s++)
    fprintf(f, "%d %d\n", m->strings[s].nodes[0] - 1, m->strings[s].nodes[1] - 1);
  fputs("</DataArray>\n", f);
  put_array(f, "Int32", "offsets", 1);
  for (int c = 1; c <= nb + ns; c++)
    fprintf(f, "%d\n", 2 * c);
  fputs("</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n", f);
}

static int write_pvd(const tsgo_vtk *v) {
  char path[4200], tmp[4300];
  snprintf(path, sizeof path, "%s/run.pvd", v->dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return -1;
  fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n<Collection>\n",
        f);
  for (long k = 0; k < v->n; k++)
    tsgo_fprintf(f, "<DataSet timestep=\"%.17g\" part=\"0\" file=\"vtk/frame_%05ld.vtp\"/>\n",
                 v->times[k], k);
  double t0 = v->n ? v->times[0] : 0.0;
  if (v->ground)
    tsgo_fprintf(f, "<DataSet timestep=\"%.17g\" part=\"1\" file=\"vtk/ground.vtp\"/>\n", t0);
  if (v->surface)
    tsgo_fprintf(f, "<DataSet timestep=\"%.17g\" part=\"2\" file=\"vtk/surface.vtp\"/>\n", t0);
  fputs("</Collection>\n</VTKFile>\n", f);
  if (fclose(f) || rename(tmp, path)) return -1;
  return 0;
}

tsg_status tsgo_vtk_write(tsgo_vtk *v, const tsgo_rows *r, tsg_sim *sim, char *err, size_t n) {
  char path[4200];
  snprintf(path, sizeof path, "%s/vtk/frame_%05ld.vtp", v->dir, v->n);
  if (r->m->ns) tsg_sim_get_tensions(sim, v->ten);
  FILE *f = fopen(path, "w");
  if (!f) goto fail;
  frame_body(f, r, v->ten);
  if (fclose(f) || add_time(v, r->t)) goto fail;
  /* the collection after every frame (every 100th past 1000 frames, and at the close) */
  if ((v->n <= 1000 || v->n % 100 == 0) && write_pvd(v)) {
    snprintf(path, sizeof path, "%s/run.pvd", v->dir);
    goto fail;
  }
  return TSG_OK;
fail:
  snprintf(err, n, "%s: cannot write: %s", path, strerror(errno));
  return TSG_ERR_IO;
}

tsg_status tsgo_vtk_close(tsgo_vtk **pv) {
  tsgo_vtk *v = pv ? *pv : NULL;
  if (!v) return TSG_OK;
  int bad = write_pvd(v);
  free(v->times);
  free(v->ten);
  free(v);
  *pv = NULL;
  return bad ? TSG_ERR_IO : TSG_OK;
}
