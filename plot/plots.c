/* PNG figures with PLplot (pngcairo): stacked time-series panels, log-scale errors and
 * time-lapse 3D views of a structure. See tsgflow_plot.h for the design note. */
#include "plot_impl.h"

#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- colours ------------------------------------------------------------------------ */

/* cmap0 of every figure: background, ink, greys, ten curve colours, the flow blue. */
enum {
  COL_BG = 0,
  COL_INK = 1,
  COL_GRID = 2,
  COL_GREY = 3,
  COL_GROUND = 4,
  COL_CURVE0 = 5, /* .. COL_CURVE0 + TSG_PLOT_NCOLORS - 1 */
  COL_FLOW = COL_CURVE0 + TSG_PLOT_NCOLORS,
  COL_STRING = COL_CURVE0 + 3, /* the red of the curve colours */
  NCOL = COL_FLOW + 1
};

static const PLINT palette[NCOL][3] = {
    {255, 255, 255}, /* background */
    {0, 0, 0},       /* ink */
    {225, 225, 225}, /* grid */
    {140, 140, 140}, /* grey */
    {232, 232, 228}, /* ground fill */
    {31, 119, 180},  /* blue */
    {255, 127, 14},  /* orange */
    {44, 160, 44},   /* green */
    {214, 39, 40},   /* red */
    {148, 103, 189}, /* purple */
    {140, 86, 75},   /* brown */
    {227, 119, 194}, /* pink */
    {127, 127, 127}, /* grey */
    {188, 189, 34},  /* olive */
    {23, 190, 207},  /* cyan */
    {0, 80, 220},    /* flow arrow */
};

static PLINT curve_colour(int c) {
  if (c == TSG_PLOT_INK) return COL_INK;
  int k = c % TSG_PLOT_NCOLORS;
  if (k < 0) k += TSG_PLOT_NCOLORS;
  return COL_CURVE0 + k;
}

enum { STYLE_SOLID = 1, STYLE_DASHED = 3 };
#define CURVE_WIDTH 2.0
#define AXIS_WIDTH 1.0

/* ---- errors ------------------------------------------------------------------------- */

tsg_status tsgp_errf(char *err, size_t err_size, tsg_status st, const char *fmt, ...) {
  if (err && err_size) {
    va_list ap;
    va_start(ap, fmt);
    tsgp_vsnprintf(err, err_size, fmt, ap);
    va_end(ap);
  }
  return st;
}

/* ---- one PLplot session per figure -------------------------------------------------- */

/* Height in pixels of the default character of the figure being drawn (PLplot scales its
 * fonts with the page size); layout lengths are multiples of it. Set by session_begin. */
static double char_px = 21.0;
#define CH(k) ((k)*char_px)

typedef struct {
  PLINT prev_stream;
  PLINT errcode;      /* set by PLplot's plabort() */
  char errmsg[2048];  /* PLplot writes its abort messages here instead of stderr */
  int width, height;  /* page size, pixels */
  tsgp_c_numeric num; /* PLplot's tick labels with '.' whatever the locale */
} session;

static int have_pngcairo(void) {
  static const char *menu[256], *names[256];
  const char **pm = menu, **pn = names;
  int n = (int)(sizeof names / sizeof names[0]);
  plgFileDevs(&pm, &pn, &n);
  for (int i = 0; i < n; i++)
    if (pn[i] && !strcmp(pn[i], "pngcairo")) return 1;
  return 0;
}

/* Open @p path, start a fresh PLplot stream drawing into it, set the palette. */
static tsg_status session_begin(session *s, const char *path, int width, int height, char *err,
                                size_t err_size) {
  memset(s, 0, sizeof *s);
  tsgp_c_numeric_begin(&s->num);
  s->width = width;
  s->height = height;
  if (!have_pngcairo())
    return tsgp_c_numeric_end(&s->num),
           tsgp_errf(err, err_size, TSG_ERR_IO, "PLplot's pngcairo driver is not available");
  FILE *f = fopen(path, "wb");
  if (!f)
    return tsgp_c_numeric_end(&s->num),
           tsgp_errf(err, err_size, TSG_ERR_IO, "cannot write %s: %s", path, strerror(errno));
  plgstrm(&s->prev_stream);
  PLINT strm;
  plmkstrm(&strm);
  plsError(&s->errcode, s->errmsg);
  plsdev("pngcairo");
  plsfile(f); /* PLplot owns and closes f from here on */
  plspage(0.0, 0.0, width, height, 0, 0);
  PLINT r[NCOL], g[NCOL], b[NCOL];
  for (int i = 0; i < NCOL; i++) {
    r[i] = palette[i][0];
    g[i] = palette[i][1];
    b[i] = palette[i][2];
  }
  plscmap0n(NCOL);
  plscmap0(r, g, b, NCOL);
  plinit();
  if (s->errcode) {
    plend1();
    plsstrm(s->prev_stream);
    tsgp_c_numeric_end(&s->num);
    return tsgp_errf(err, err_size, TSG_ERR_IO, "PLplot: %s", s->errmsg);
  }
  pladv(0);
  plfont(1);
  PLFLT def_mm, ht_mm, x0, x1, y0, y1;
  plgchr(&def_mm, &ht_mm);
  plgspa(&x0, &x1, &y0, &y1);
  if (def_mm > 0 && x1 > x0) char_px = def_mm * width / (x1 - x0);
  return TSG_OK;
}

/* End the stream (PLplot writes and closes the file) and check what was written. */
static tsg_status session_end(session *s, const char *path, char *err, size_t err_size) {
  plend1();
  plsstrm(s->prev_stream);
  tsgp_c_numeric_end(&s->num);
  if (s->errcode) {
    size_t n = strlen(s->errmsg);
    while (n && (s->errmsg[n - 1] == '\n' || s->errmsg[n - 1] == ' '))
      s->errmsg[--n] = 0;
    const char *m = s->errmsg;
    while (*m == '\n')
      m++;
    return tsgp_errf(err, err_size, TSG_ERR_IO, "PLplot: %s", m);
  }
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  unsigned char head[8];
  FILE *f = fopen(path, "rb");
  size_t got = f ? fread(head, 1, sizeof head, f) : 0;
  if (f) fclose(f);
  if (got != sizeof head || memcmp(head, sig, sizeof sig))
    return tsgp_errf(err, err_size, TSG_ERR_IO, "%s: PLplot did not write a PNG file", path);
  return TSG_OK;
}

/* Viewport and window covering the whole page, in normalised coordinates. */
static void page_coordinates(void) {
  plvpor(0.0, 1.0, 0.0, 1.0);
  plwind(0.0, 1.0, 0.0, 1.0);
}

static double text_px(const char *s, double scale);

/* Centre x (page fraction) of a text @p w wide, moved so that it stays on the page. */
static double keep_on_page(double x, double w) {
  if (w >= 0.98) return 0.5;
  if (x - 0.5 * w < 0.01) return 0.01 + 0.5 * w;
  if (x + 0.5 * w > 0.99) return 0.99 - 0.5 * w;
  return x;
}

/* Title (and subtitle) centred at x (page fraction) near the top of the page. */
static void page_title(const char *title, const char *subtitle, double x, int width, int height) {
  page_coordinates();
  plcol0(COL_INK);
  const double line = CH(1.43) / height; /* about one title line, as a page fraction */
  if (title && *title) {
    plschr(0.0, 1.25);
    plptex(keep_on_page(x, text_px(title, 1.25) / width), 1.0 - 1.2 * line, 1.0, 0.0, 0.5, title);
  }
  if (subtitle && *subtitle) {
    plschr(0.0, 0.9);
    plptex(keep_on_page(x, text_px(subtitle, 0.9) / width), 1.0 - 2.4 * line, 1.0, 0.0, 0.5,
           subtitle);
  }
  plschr(0.0, 1.0);
}

/* Rough width of a text in pixels at character scale @p scale (pngcairo's sans font has
 * 0.65 to 0.7 character heights per character on average; the larger figure is used),
 * to make room for legends and titles. */
static double text_px(const char *s, double scale) {
  int n = 0;
  for (; s && *s; s++)
    n += ((unsigned char)*s & 0xC0) != 0x80; /* UTF-8 characters */
  return 0.72 * char_px * scale * n;
}

/* ---- curves ------------------------------------------------------------------------- */

static double log_value(double y) {
  if (!isfinite(y) && !(y > 0)) return NAN; /* NaN, -inf */
  if (y < TSG_PLOT_LOG_FLOOR) y = TSG_PLOT_LOG_FLOOR;
  return log10(y);
}

/* Draw a curve as polylines between non-finite values. */
static tsg_status draw_curve(const tsg_curve *c, int log_y) {
  PLFLT *x = malloc(sizeof(PLFLT) * (size_t)c->n), *y = malloc(sizeof(PLFLT) * (size_t)c->n);
  if (!x || !y) {
    free(x);
    free(y);
    return TSG_ERR_NOMEM;
  }
  int m = 0;
  for (int k = 0; k <= c->n; k++) {
    double yk = k < c->n ? (log_y ? log_value(c->y[k]) : c->y[k]) : NAN;
    double tk = k < c->n ? c->t[k] : NAN;
    if (isfinite(yk) && isfinite(tk)) {
      x[m] = tk;
      y[m] = yk;
      m++;
      continue;
    }
    if (m == 1) plpoin(1, x, y, 1);
    if (m > 1) plline(m, x, y);
    m = 0;
  }
  free(x);
  free(y);
  return TSG_OK;
}

/* Range of finite values; returns 0 if there is none. */
static int finite_range(const double *v, int n, int log_y, double *lo, double *hi) {
  int any = 0;
  for (int k = 0; k < n; k++) {
    double a = log_y ? log_value(v[k]) : v[k];
    if (!isfinite(a)) continue;
    if (!any || a < *lo) *lo = a;
    if (!any || a > *hi) *hi = a;
    any = 1;
  }
  return any;
}

static void panel_y_range(const tsg_panel *p, double *lo, double *hi) {
  int any = 0;
  for (int c = 0; c < p->n_curves; c++) {
    double a = 0, b = 0;
    if (!finite_range(p->curves[c].y, p->curves[c].n, p->log_y, &a, &b)) continue;
    if (!any || a < *lo) *lo = a;
    if (!any || b > *hi) *hi = b;
    any = 1;
  }
  if (!any) {
    *lo = p->log_y ? -17.0 : 0.0;
    *hi = p->log_y ? -16.0 : 1.0;
    return;
  }
  if (p->log_y) {
    *lo = floor(*lo);
    *hi = ceil(*hi);
    if (*hi <= *lo) *hi = *lo + 1.0;
    return;
  }
  double span = *hi - *lo, mag = fmax(fabs(*lo), fabs(*hi));
  if (span <= 1e-12 * mag || span == 0.0) {
    double d = mag > 0 ? 0.05 * mag : 1.0; /* a flat curve: open a band around it */
    *lo -= d;
    *hi += d;
  } else {
    tsgp_min_span(lo, hi);
    span = *hi - *lo;
    *lo -= 0.05 * span;
    *hi += 0.05 * span;
  }
}

void tsgp_min_span(double *lo, double *hi) {
  const double mag = fmax(fabs(*lo), fabs(*hi));
  const double min = mag > 0 ? TSGP_MIN_SPAN * mag : 1.0;
  if (!(*hi - *lo < min)) return;
  const double c = 0.5 * (*lo + *hi);
  *lo = c - 0.5 * min;
  *hi = c + 0.5 * min;
}

/* The entries a panel's legend shows: its own list, or its curves. */
static const tsg_curve *legend_entries(const tsg_panel *p, int *n) {
  if (p->legend && p->n_legend > 0) {
    *n = p->n_legend;
    return p->legend;
  }
  *n = p->n_curves;
  return p->curves;
}

static int labelled(const tsg_curve *c) {
  return c->label && c->label[0];
}

/* Are the legends of two panels the same (then the second shows none)? */
static int same_legend(const tsg_panel *a, const tsg_panel *b) {
  int na, nb;
  const tsg_curve *ea = legend_entries(a, &na), *eb = legend_entries(b, &nb);
  if (na != nb) return 0;
  for (int c = 0; c < na; c++) {
    const tsg_curve *x = &ea[c], *y = &eb[c];
    const char *lx = x->label ? x->label : "", *ly = y->label ? y->label : "";
    if (strcmp(lx, ly) || x->color != y->color || !x->dashed != !y->dashed) return 0;
  }
  return 1;
}

static int panel_has_legend(const tsg_panel *p) {
  int n;
  const tsg_curve *e = legend_entries(p, &n);
  for (int c = 0; c < n; c++)
    if (labelled(&e[c])) return 1;
  return 0;
}

#define LEGEND_SCALE 0.85
#define LEGEND_SAMPLE_CH 2.4 /* length of the line samples, character heights */

/* Width in pixels of a panel's legend box (estimated). */
static double legend_px(const tsg_panel *p) {
  int n, shown = 0;
  const tsg_curve *e = legend_entries(p, &n);
  double w = 0;
  for (int c = 0; c < n && shown < TSG_PLOT_MAX_LEGEND; c++)
    if (labelled(&e[c])) {
      w = fmax(w, text_px(e[c].label, LEGEND_SCALE));
      shown++;
    }
  w = fmax(w, text_px("... and 99 more", LEGEND_SCALE));
  return w + CH(LEGEND_SAMPLE_CH + 2.9);
}

/* Legend outside the viewport, on its right, vertically centred. */
static void draw_legend(const tsg_panel *p, double vp_width_px) {
  enum { MAXL = TSG_PLOT_MAX_LEGEND };
  PLINT opt[MAXL], tcol[MAXL], lcol[MAXL], lsty[MAXL];
  PLFLT lwid[MAXL];
  const char *text[MAXL];
  char more[64];
  int n = 0, count = 0, ne;
  const tsg_curve *e = legend_entries(p, &ne);
  for (int c = 0; c < ne; c++)
    count += labelled(&e[c]);
  const int shown = count > MAXL ? MAXL - 1 : count;
  for (int c = 0; c < ne && n < shown; c++) {
    const tsg_curve *cv = &e[c];
    if (!labelled(cv)) continue;
    opt[n] = PL_LEGEND_LINE;
    tcol[n] = COL_INK;
    lcol[n] = curve_colour(cv->color);
    lsty[n] = cv->dashed ? STYLE_DASHED : STYLE_SOLID;
    lwid[n] = CURVE_WIDTH;
    text[n] = cv->label;
    n++;
  }
  if (count > shown) {
    snprintf(more, sizeof more, "... and %d more", count - shown);
    opt[n] = PL_LEGEND_NONE;
    tcol[n] = COL_INK;
    lcol[n] = COL_INK;
    lsty[n] = STYLE_SOLID;
    lwid[n] = 1.0;
    text[n] = more;
    n++;
  }
  if (!n) return;
  PLFLT w, h;
  plschr(0.0, LEGEND_SCALE);
  pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.015, 0.0,
           CH(LEGEND_SAMPLE_CH) / vp_width_px, COL_BG, COL_GREY, STYLE_SOLID, 0, 0, n, opt, 0.8,
           1.0, 1.7, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty, lwid, NULL, NULL, NULL,
           NULL);
  plschr(0.0, 1.0);
}

/* Tick labels "10^n" of a linear axis of log10 values (PLplot custom labels). */
static void decade_label(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data) {
  (void)axis;
  (void)data;
  snprintf(label, (size_t)length, "10#u%d#d", (int)lround(value));
}

static tsg_status check_curve(const tsg_curve *c, char *err, size_t err_size) {
  if (!c->t || !c->y || c->n < 1)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "a curve has no points");
  return TSG_OK;
}

tsg_status tsg_plot_figure(const char *path, const tsg_figure *fig, char *err, size_t err_size) {
  if (!path || !fig || !fig->panels || fig->n_panels < 1 || fig->n_panels > 8)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "invalid figure");
  const int width = fig->width > 0 ? fig->width : 1200;
  const int height = fig->height > 0 ? fig->height : 900;
  double tlo = 0, thi = 0, legend_w = 0;
  int any_t = 0;
  for (int p = 0; p < fig->n_panels; p++) {
    const tsg_panel *pan = &fig->panels[p];
    if (!pan->curves || pan->n_curves < 1)
      return tsgp_errf(err, err_size, TSG_ERR_ARG, "panel %d has no curves", p + 1);
    for (int c = 0; c < pan->n_curves; c++) {
      tsg_status st = check_curve(&pan->curves[c], err, err_size);
      if (st) return st;
      double a = 0, b = 0;
      if (!finite_range(pan->curves[c].t, pan->curves[c].n, 0, &a, &b)) continue;
      if (!any_t || a < tlo) tlo = a;
      if (!any_t || b > thi) thi = b;
      any_t = 1;
    }
  }
  if (!any_t) tlo = 0, thi = 1;
  if (thi <= tlo) tlo -= 0.5, thi += 0.5;
  tsgp_min_span(&tlo, &thi); /* t from 1000 s to 1000.000001 s: ticks would collapse */

  session s;
  tsg_status st = session_begin(&s, path, width, height, err, err_size);
  if (st) return st;
  for (int p = 0; p < fig->n_panels; p++)
    if (panel_has_legend(&fig->panels[p])) legend_w = fmax(legend_w, legend_px(&fig->panels[p]));

  /* Layout (page fractions): title band on top, x label band at the bottom, y labels on
   * the left, legends on the right (as wide as their longest text). */
  const double left = CH(7.1) / width;
  double right = 1.0 - CH(0.7) / width;
  if (legend_w > 0) right = fmin(0.85, fmax(0.6, 1.0 - (legend_w + CH(1.4)) / width));
  const int has_sub = fig->subtitle && fig->subtitle[0];
  const double top = 1.0 - CH(has_sub ? 5.0 : 3.35) / height, bottom = CH(3.6) / height;
  const double gap = fig->n_panels > 1 ? CH(1.9) / height : 0.0;
  const double ph = (top - bottom - gap * (fig->n_panels - 1)) / fig->n_panels;
  for (int p = 0; p < fig->n_panels && !st; p++) {
    const tsg_panel *pan = &fig->panels[p];
    const double y1 = top - p * (ph + gap), y0 = y1 - ph;
    double ylo = 0, yhi = 1;
    panel_y_range(pan, &ylo, &yhi);
    plvpor(left, right, y0, y1);
    plwind(tlo, thi, ylo, yhi);
    /* grid first, under everything */
    plwidth(AXIS_WIDTH);
    plcol0(COL_GRID);
    pllsty(STYLE_SOLID);
    const int wide_log = pan->log_y && yhi - ylo > 9.0;
    plbox("g", 0.0, 0,
          wide_log     ? "g"
          : pan->log_y ? "gl"
                       : "g",
          wide_log ? ceil((yhi - ylo) / 9.0) : 0.0, 0);
    for (int c = 0; c < pan->n_curves && !st; c++) {
      const tsg_curve *cv = &pan->curves[c];
      plcol0(curve_colour(cv->color));
      pllsty(cv->dashed ? STYLE_DASHED : STYLE_SOLID);
      plwidth(CURVE_WIDTH);
      st = draw_curve(cv, pan->log_y);
    }
    pllsty(STYLE_SOLID);
    plwidth(AXIS_WIDTH);
    plcol0(COL_INK);
    plschr(0.0, 0.9);
    const int last = p == fig->n_panels - 1;
    plsyax(7, 0); /* up to 7 digits per y tick label before PLplot factors out 10^n */
    /* Log axes: PLplot labels every decade; over a wide range, label every few decades
     * on a linear axis of log10 values with our own "10^n" labels. */
    const double decades = fmax(1.0, ceil((yhi - ylo) / 9.0));
    if (pan->log_y && decades > 1.0) {
      plslabelfunc(decade_label, NULL);
      plbox(last ? "bcnst" : "bcst", 0.0, 0, "bcnostv", decades, (int)decades);
      plslabelfunc(NULL, NULL);
    } else {
      plbox(last ? "bcnst" : "bcst", 0.0, 0, pan->log_y ? "bcnstlv" : "bcnstv", 0.0, 0);
    }
    plschr(0.0, 1.0);
    if (pan->ylabel) plmtex("l", 6.3, 0.5, 0.5, pan->ylabel);
    if (last) plmtex("b", 2.6, 0.5, 0.5, fig->xlabel ? fig->xlabel : "time t (s)");
    if (panel_has_legend(pan) && (p == 0 || !same_legend(pan, &fig->panels[p - 1])))
      draw_legend(pan, (right - left) * width);
  }
  if (!st) page_title(fig->title, fig->subtitle, 0.5 * (left + right), width, height);
  tsg_status st_end = session_end(&s, path, err, err_size);
  if (st) return tsgp_errf(err, err_size, st, "%s", tsg_status_string(st));
  return st_end;
}

/* ---- convenience front-ends -------------------------------------------------------- */

tsg_status tsg_plot_series(const char *path, const char *title, const char *const *ylabels,
                           int n_panels, const double *t, int n_t, int n_series, const double *data,
                           const char *const *labels, char *err, size_t err_size) {
  if (!path || !t || !data || n_t < 1 || n_series < 1 || n_panels < 1 || n_panels > 8)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "invalid series");
  tsg_curve *curves = calloc((size_t)n_panels * (size_t)n_series, sizeof *curves);
  tsg_panel panels[8];
  if (!curves) return tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
  for (int p = 0; p < n_panels; p++) {
    for (int s = 0; s < n_series; s++) {
      tsg_curve *c = &curves[p * n_series + s];
      c->label = labels ? labels[s] : NULL;
      c->t = t;
      c->y = data + ((size_t)s * (size_t)n_panels + (size_t)p) * (size_t)n_t;
      c->n = n_t;
      c->color = s;
    }
    panels[p].ylabel = ylabels ? ylabels[p] : NULL;
    panels[p].curves = &curves[p * n_series];
    panels[p].n_curves = n_series;
    panels[p].log_y = 0;
    panels[p].legend = NULL;
    panels[p].n_legend = 0;
  }
  tsg_figure fig = {title, NULL, NULL, panels, n_panels, 0, 0};
  tsg_status st = tsg_plot_figure(path, &fig, err, err_size);
  free(curves);
  return st;
}

tsg_status tsg_plot_series_overlay(const char *path, const tsg_overlay *ov, char *err,
                                   size_t err_size) {
  if (!path || !ov || !ov->t_a || !ov->t_b || !ov->data_a || !ov->data_b || ov->n_a < 1 ||
      ov->n_b < 1 || ov->n_series < 1 || ov->n_panels < 1 || ov->n_panels > 8)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "invalid overlay");
  const int ns = ov->n_series, np = ov->n_panels;
  tsg_curve *curves = calloc((size_t)np * (size_t)ns * 2, sizeof *curves);
  tsg_curve *legend = calloc((size_t)ns + 2, sizeof *legend);
  tsg_panel panels[8];
  if (!curves || !legend) {
    free(curves);
    free(legend);
    return tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
  }
  const char *ra = ov->run_a ? ov->run_a : "A", *rb = ov->run_b ? ov->run_b : "B";
  /* the legend: one colour per series, then the line style of each run */
  for (int s = 0; s < ns; s++) {
    legend[s].label = ov->labels ? ov->labels[s] : NULL;
    legend[s].color = s;
  }
  legend[ns].label = ra;
  legend[ns].color = TSG_PLOT_INK;
  legend[ns + 1].label = rb;
  legend[ns + 1].color = TSG_PLOT_INK;
  legend[ns + 1].dashed = 1;
  for (int p = 0; p < np; p++) {
    for (int s = 0; s < ns; s++) {
      for (int r = 0; r < 2; r++) {
        tsg_curve *c = &curves[(p * ns + s) * 2 + r];
        const size_t off = ((size_t)s * (size_t)np + (size_t)p);
        c->t = r ? ov->t_b : ov->t_a;
        c->n = r ? ov->n_b : ov->n_a;
        c->y = r ? ov->data_b + off * (size_t)ov->n_b : ov->data_a + off * (size_t)ov->n_a;
        c->color = s;
        c->dashed = r;
      }
    }
    panels[p].ylabel = ov->ylabels ? ov->ylabels[p] : NULL;
    panels[p].curves = &curves[p * ns * 2];
    panels[p].n_curves = ns * 2;
    panels[p].log_y = 0;
    panels[p].legend = legend;
    panels[p].n_legend = ns + 2;
  }
  char sub[256];
  snprintf(sub, sizeof sub, "solid: %s;  dashed: %s", ra, rb);
  tsg_figure fig = {ov->title, sub, NULL, panels, np, 0, 0};
  tsg_status st = tsg_plot_figure(path, &fig, err, err_size);
  free(curves);
  free(legend);
  return st;
}

tsg_status tsg_plot_log_series(const char *path, const char *title, const char *ylabel,
                               const double *t, int n_t, int n_series, const double *data,
                               const char *const *labels, char *err, size_t err_size) {
  if (!path || !t || !data || n_t < 1 || n_series < 1)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "invalid series");
  tsg_curve *curves = calloc((size_t)n_series, sizeof *curves);
  if (!curves) return tsgp_errf(err, err_size, TSG_ERR_NOMEM, "out of memory");
  for (int s = 0; s < n_series; s++) {
    curves[s].label = labels ? labels[s] : NULL;
    curves[s].t = t;
    curves[s].y = data + (size_t)s * (size_t)n_t;
    curves[s].n = n_t;
    curves[s].color = s;
  }
  tsg_panel panel = {ylabel, curves, n_series, 1, NULL, 0};
  char sub[128];
  tsg_snprintf(sub, sizeof sub, "logarithmic scale; values below %.0e are drawn at %.0e",
               TSG_PLOT_LOG_FLOOR, TSG_PLOT_LOG_FLOOR);
  tsg_figure fig = {title, sub, NULL, &panel, 1, 0, 0};
  tsg_status st = tsg_plot_figure(path, &fig, err, err_size);
  free(curves);
  return st;
}

/* ---- time-lapse 3D views ----------------------------------------------------------- */

/* Viewing direction of every frame (degrees): x to the right and away, y to the left and
 * away, z up. */
#define VIEW_ALT 22.0
#define VIEW_AZ 35.0

typedef struct {
  double lo[3], hi[3]; /* axes ranges, m */
  double bx, by, bz;   /* world box of plw3d, proportional to the ranges */
  double ca, sa, cl, sl;
  int ground; /* the ground plane is drawn (it is not far below the structure) */
} view3d;

/* The 2D world coordinates of a 3D point after plw3d (PLplot's own transform, plwind.c). */
static void project(const view3d *v, const double p[3], double *x2, double *y2) {
  const double xp = v->bx * ((p[0] - v->lo[0]) / (v->hi[0] - v->lo[0]) - 0.5);
  const double yp = v->by * ((p[1] - v->lo[1]) / (v->hi[1] - v->lo[1]) - 0.5);
  const double zp = v->bz * (p[2] - v->lo[2]) / (v->hi[2] - v->lo[2]);
  *x2 = xp * v->ca - yp * v->sa;
  *y2 = (xp * v->sa + yp * v->ca) * v->sl + zp * v->cl;
}

static void segment3(const double *a, const double *b) {
  PLFLT x[2] = {a[0], b[0]}, y[2] = {a[1], b[1]}, z[2] = {a[2], b[2]};
  plline3(2, x, y, z);
}

static int finite3p(const double *p) {
  return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}

static void format_velocity(char *buf, size_t n, const double u[3]) {
  const double speed = v3_norm(u);
  int axis = -1;
  for (int c = 0; c < 3; c++)
    if (fabs(u[c]) >= speed * (1 - 1e-12) && speed > 0) axis = c;
  if (speed == 0)
    snprintf(buf, n, "fluid at rest");
  else if (axis >= 0)
    tsg_snprintf(buf, n, "u = %.3g m/s along %s%c", speed, u[axis] < 0 ? "-" : "+", "xyz"[axis]);
  else
    tsg_snprintf(buf, n, "u = (%.3g, %.3g, %.3g) m/s", u[0], u[1], u[2]);
}

static tsg_status check_views(const tsg_structure_views *v, char *err, size_t err_size) {
  if (!v || v->n_nodes < 1 || v->n_frames < 1 || v->n_frames > 6 || !v->times || !v->xyz)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "invalid structure views");
  if ((v->n_bars > 0 && !v->bar_nodes) || (v->n_strings > 0 && !v->string_nodes) || v->n_bars < 0 ||
      v->n_strings < 0)
    return tsgp_errf(err, err_size, TSG_ERR_ARG, "invalid structure topology");
  for (int i = 0; i < 2 * v->n_bars; i++)
    if (v->bar_nodes[i] < 1 || v->bar_nodes[i] > v->n_nodes)
      return tsgp_errf(err, err_size, TSG_ERR_ARG, "bar %d: node %d out of range 1..%d", i / 2 + 1,
                       v->bar_nodes[i], v->n_nodes);
  for (int i = 0; i < 2 * v->n_strings; i++)
    if (v->string_nodes[i] < 1 || v->string_nodes[i] > v->n_nodes)
      return tsgp_errf(err, err_size, TSG_ERR_ARG, "string %d: node %d out of range 1..%d",
                       i / 2 + 1, v->string_nodes[i], v->n_nodes);
  return TSG_OK;
}

/* Axes ranges common to all frames: the data with a margin, the ground, room for the
 * flow arrow on top; equal scales on the three axes. */
static void views_box(const tsg_structure_views *v, view3d *b) {
  int any = 0;
  for (size_t k = 0; k < (size_t)v->n_frames * (size_t)v->n_nodes; k++) {
    const double *p = v->xyz + 3 * k;
    if (!finite3p(p)) continue;
    for (int c = 0; c < 3; c++) {
      if (!any || p[c] < b->lo[c]) b->lo[c] = p[c];
      if (!any || p[c] > b->hi[c]) b->hi[c] = p[c];
    }
    any = 1;
  }
  if (!any)
    for (int c = 0; c < 3; c++)
      b->lo[c] = -0.5, b->hi[c] = 0.5;
  double r = 0;
  for (int c = 0; c < 3; c++)
    r = fmax(r, b->hi[c] - b->lo[c]);
  /* a ground far below the structure would shrink it to a dot: leave it out of view */
  b->ground = v->has_ground && isfinite(v->ground_z) && v->ground_z >= b->lo[2] - 2.0 * r;
  if (b->ground) {
    if (v->ground_z < b->lo[2]) b->lo[2] = v->ground_z;
    if (v->ground_z > b->hi[2]) b->hi[2] = v->ground_z;
  }
  r = 0;
  for (int c = 0; c < 3; c++)
    r = fmax(r, b->hi[c] - b->lo[c]);
  if (r <= 0) r = 1.0;
  for (int c = 0; c < 3; c++) {
    const double lo = (c == 2 && b->ground) ? 0.0 : 0.08 * r; /* the ground is the floor */
    b->lo[c] -= lo;
    b->hi[c] += 0.08 * r;
    const double minspan = 0.25 * r, span = b->hi[c] - b->lo[c];
    if (span < minspan) {
      b->lo[c] -= 0.5 * (minspan - span);
      b->hi[c] += 0.5 * (minspan - span);
    }
  }
  if (v->has_flow && v3_norm(v->flow) > 0) b->hi[2] += 0.15 * r; /* room for the arrow */
  double m = 0;
  for (int c = 0; c < 3; c++)
    m = fmax(m, b->hi[c] - b->lo[c]);
  b->bx = (b->hi[0] - b->lo[0]) / m;
  b->by = (b->hi[1] - b->lo[1]) / m;
  b->bz = (b->hi[2] - b->lo[2]) / m;
  b->ca = cos(VIEW_AZ * TSG_PI / 180);
  b->sa = sin(VIEW_AZ * TSG_PI / 180);
  b->cl = cos(VIEW_ALT * TSG_PI / 180);
  b->sl = sin(VIEW_ALT * TSG_PI / 180);
}

/* The 2D window around the projected box, with room for the axis labels, matching the
 * viewport's aspect ratio so that the three axes keep equal scales on the page. */
static void views_window(const view3d *b, double vp_aspect, double w[4]) {
  const double hw = 0.5 * (b->bx * fabs(b->ca) + b->by * fabs(b->sa));
  const double depth = 0.5 * (b->bx * fabs(b->sa) + b->by * fabs(b->ca)) * b->sl;
  double ylo = -depth, yhi = b->bz * b->cl + depth;
  double ww = 2 * hw * 1.45, wh = (yhi - ylo) * 1.3;
  if (ww / wh < vp_aspect)
    ww = wh * vp_aspect;
  else
    wh = ww / vp_aspect;
  const double yc = 0.5 * (ylo + yhi) - 0.06 * wh; /* the labels below need more room */
  w[0] = -0.5 * ww;
  w[1] = 0.5 * ww;
  w[2] = yc - 0.5 * wh;
  w[3] = yc + 0.5 * wh;
}

static void draw_ground(const view3d *b, double z) {
  PLFLT x[4] = {b->lo[0], b->hi[0], b->hi[0], b->lo[0]};
  PLFLT y[4] = {b->lo[1], b->lo[1], b->hi[1], b->hi[1]};
  PLFLT zz[4] = {z, z, z, z};
  plcol0(COL_GROUND);
  plfill3(4, x, y, zz);
  plcol0(COL_GRID);
  plwidth(1.0);
  const int n = 8;
  for (int i = 0; i <= n; i++) {
    const double fx = b->lo[0] + (b->hi[0] - b->lo[0]) * i / n;
    const double fy = b->lo[1] + (b->hi[1] - b->lo[1]) * i / n;
    double a[3] = {fx, b->lo[1], z}, c[3] = {fx, b->hi[1], z};
    segment3(a, c);
    double d[3] = {b->lo[0], fy, z}, e[3] = {b->hi[0], fy, z};
    segment3(d, e);
  }
}

/* The still-water level of a free surface: the outline of the plane z across the box and a
 * few lines along it, in the flow's blue. */
static void draw_surface(const view3d *b, double z) {
  plcol0(COL_FLOW);
  plwidth(1.5);
  const double c[4][3] = {{b->lo[0], b->lo[1], z},
                          {b->hi[0], b->lo[1], z},
                          {b->hi[0], b->hi[1], z},
                          {b->lo[0], b->hi[1], z}};
  for (int i = 0; i < 4; i++)
    segment3(c[i], c[(i + 1) % 4]);
  plwidth(0.8);
  for (int i = 1; i < 4; i++) {
    const double fy = b->lo[1] + (b->hi[1] - b->lo[1]) * i / 4;
    double a[3] = {b->lo[0], fy, z}, e[3] = {b->hi[0], fy, z};
    segment3(a, e);
  }
  plwidth(1.0);
}

/* Nodes on no bar (particles: payloads held by strings) as filled dots. */
static void draw_particles(const tsg_structure_views *v, const double *xyz) {
  for (int i = 0; i < v->n_nodes; i++) {
    int on_bar = 0;
    for (int k = 0; k < 2 * v->n_bars && !on_bar; k++)
      on_bar = v->bar_nodes[k] == i + 1;
    if (on_bar || !finite3p(xyz + 3 * i)) continue;
    PLFLT x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    plssym(0.0, 1.6);
    plpoin3(1, &x, &y, &z, 17);
    plssym(0.0, 1.0);
  }
}

/* The fluid velocity: an arrow across the top of the box, its value written above. */
static void draw_flow(const view3d *b, const double u[3], const char *text, double label_dy) {
  const double speed = v3_norm(u);
  const double span = fmax(b->hi[0] - b->lo[0], b->hi[1] - b->lo[1]);
  double c[3] = {0.5 * (b->lo[0] + b->hi[0]), 0.5 * (b->lo[1] + b->hi[1]),
                 b->hi[2] - 0.05 * (b->hi[2] - b->lo[2])};
  plcol0(COL_FLOW);
  if (speed > 0) {
    double d[3];
    v3_scale(u, 1.0 / speed, d);
    const double len = 0.5 * span;
    double tail[3], head[3];
    for (int k = 0; k < 3; k++) {
      tail[k] = c[k] - 0.5 * len * d[k];
      head[k] = c[k] + 0.5 * len * d[k];
    }
    /* a perpendicular in the horizontal plane (or x for a vertical flow) */
    double p[3] = {-d[1], d[0], 0.0};
    double pn = v3_norm(p);
    if (pn < 1e-9) p[0] = 1.0, p[1] = 0.0, pn = 1.0;
    v3_scale(p, 1.0 / pn, p);
    plwidth(3.0);
    segment3(tail, head);
    const double hl = 0.2 * len;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      double w[3];
      for (int k = 0; k < 3; k++)
        w[k] = head[k] - hl * d[k] + sgn * 0.45 * hl * p[k];
      segment3(head, w);
    }
  }
  if (speed > 0) { /* still fluid: no arrow, the key says so */
    double x2, y2;
    project(b, c, &x2, &y2);
    plschr(0.0, 0.8);
    plptex(x2, y2 + label_dy, 1.0, 0.0, 0.5, text); /* centred above the arrow */
    plschr(0.0, 1.0);
  }
  plwidth(1.0);
}

/* A round tick step (1, 2 or 5 × 10^n) giving about @p n intervals over @p span. */
static double nice_step(double span, double n) {
  const double raw = span / n, e = pow(10.0, floor(log10(raw))), f = raw / e;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * e;
}

/* One legend entry of the time-lapse figure at x (page fraction); returns the next x.
 * @p box: 0 a line sample, 1 a filled box, 2 no sample (the text in @p colour). */
static double key_entry(double x, double y, int colour, double line_width, int box,
                        const char *text, int page_width, int page_height) {
  const double sample = CH(1.7) / page_width;
  plcol0(colour);
  if (box == 2) {
    plptex(x, y, 1.0, 0.0, 0.0, text);
    plcol0(COL_INK);
    return x + (text_px(text, 0.9) + CH(1.7)) / page_width;
  }
  if (box) {
    PLFLT bx[4] = {x, x + sample, x + sample, x},
          by[4] = {y - CH(0.45) / page_height, y - CH(0.45) / page_height,
                   y + CH(0.45) / page_height, y + CH(0.45) / page_height};
    plfill(4, bx, by);
    plcol0(COL_GREY);
    plwidth(1.0);
    plline(4, bx, by);
  } else {
    PLFLT lx[2] = {x, x + sample}, ly[2] = {y, y};
    plwidth(line_width);
    plline(2, lx, ly);
  }
  plwidth(1.0);
  plcol0(COL_INK);
  plptex(x + sample + CH(0.33) / page_width, y, 1.0, 0.0, 0.0, text);
  return x + sample + (CH(0.33) + text_px(text, 0.9) + CH(1.7)) / page_width;
}

tsg_status tsg_plot_structure_3d(const char *path, const char *title, const tsg_structure_views *v,
                                 char *err, size_t err_size) {
  if (!path) return tsgp_errf(err, err_size, TSG_ERR_ARG, "no output path");
  tsg_status st = check_views(v, err, err_size);
  if (st) return st;
  view3d b;
  memset(&b, 0, sizeof b);
  views_box(v, &b);
  char flow_text[128] = "";
  if (v->has_flow) format_velocity(flow_text, sizeof flow_text, v->flow);
  const int width = v->width > 0 ? v->width : 1800, height = v->height > 0 ? v->height : 600;
  const int nf = v->n_frames;
  session s;
  st = session_begin(&s, path, width, height, err, err_size);
  if (st) return st;
  const double vy0 = CH(2.9) / height, vy1 = 1.0 - CH(3.3) / height;
  const double frame_w = 1.0 / nf - 0.01, aspect = frame_w * width / ((vy1 - vy0) * height);
  double w[4];
  views_window(&b, aspect, w);
  /* tick steps: labels about 3 character heights apart along each projected axis; an axis
   * too short on the page for two labels (a flat or far-moving model) gets about one */
  const double px_per_unit = frame_w * width / (w[1] - w[0]);
  const double axis_px[3] = {b.bx * hypot(b.ca, b.sa * b.sl) * px_per_unit,
                             b.by * hypot(b.sa, b.ca * b.sl) * px_per_unit,
                             b.bz * b.cl * px_per_unit};
  double step[3];
  for (int c = 0; c < 3; c++)
    step[c] = nice_step(b.hi[c] - b.lo[c], fmin(5.0, fmax(1.0, axis_px[c] / CH(2.9))));

  for (int f = 0; f < nf; f++) {
    const double vx0 = (double)f / nf + 0.005, vx1 = vx0 + frame_w;
    plvpor(vx0, vx1, vy0, vy1);
    plwind(w[0], w[1], w[2], w[3]);
    plw3d(b.bx, b.by, b.bz, b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2], VIEW_ALT,
          VIEW_AZ);
    if (b.ground) draw_ground(&b, v->ground_z);
    if (v->has_surface && v->surface_z >= b.lo[2] && v->surface_z <= b.hi[2])
      draw_surface(&b, v->surface_z);
    plcol0(COL_INK);
    plwidth(AXIS_WIDTH);
    plschr(0.0, 0.75);
    plsxax(6, 0);
    plsyax(6, 0);
    plszax(6, 0);
    plbox3("bnstu", "x (m)", step[0], 2, "bnstu", "y (m)", step[1], 2, "bnstu", "z (m)", step[2],
           2);
    plschr(0.0, 1.0);
    const double *xyz = v->xyz + (size_t)f * (size_t)v->n_nodes * 3;
    plcol0(COL_STRING);
    plwidth(1.3);
    for (int i = 0; i < v->n_strings; i++) {
      const double *a = xyz + 3 * (v->string_nodes[2 * i] - 1);
      const double *c = xyz + 3 * (v->string_nodes[2 * i + 1] - 1);
      if (finite3p(a) && finite3p(c)) segment3(a, c);
    }
    plcol0(COL_INK);
    plwidth(5.0);
    for (int i = 0; i < v->n_bars; i++) {
      const double *a = xyz + 3 * (v->bar_nodes[2 * i] - 1);
      const double *c = xyz + 3 * (v->bar_nodes[2 * i + 1] - 1);
      if (finite3p(a) && finite3p(c)) segment3(a, c);
    }
    draw_particles(v, xyz);
    plwidth(1.0);
    if (f == 0 && v->n_nodes <= 40) {
      /* node numbers in the first view, to find the nodes of the other figures */
      plcol0(COL_GREY);
      plschr(0.0, 0.7);
      for (int i = 0; i < v->n_nodes; i++) {
        double x2, y2;
        if (!finite3p(xyz + 3 * i)) continue;
        project(&b, xyz + 3 * i, &x2, &y2);
        char num[16];
        snprintf(num, sizeof num, "%d", i + 1);
        plptex(x2 + 0.012 * (w[1] - w[0]), y2 + 0.015 * (w[3] - w[2]), 1.0, 0.0, 0.0, num);
      }
      plschr(0.0, 1.0);
    }
    if (v->has_flow) draw_flow(&b, v->flow, flow_text, 0.075 * (w[3] - w[2]));
    char ft[64];
    tsg_snprintf(ft, sizeof ft, "t = %.4g s", v->times[f]);
    plcol0(COL_INK);
    plschr(0.0, 1.05);
    plmtex("t", -0.5, 0.5, 0.5, ft);
    plschr(0.0, 1.0);
  }
  page_title(title, NULL, 0.5, width, height);
  /* the key, in one row centred along the bottom of the page */
  char flow_entry[160];
  const int still = v->has_flow && v3_norm(v->flow) == 0;
  if (still)
    snprintf(flow_entry, sizeof flow_entry, "fluid at rest");
  else
    snprintf(flow_entry, sizeof flow_entry, "fluid velocity (%s)", flow_text);
  char ground_entry[96] = "ground";
  if (v->has_ground && !b.ground)
    tsg_snprintf(ground_entry, sizeof ground_entry, "ground at z = %.3g m (below the view)",
                 v->ground_z);
  char surface_entry[96] = "";
  if (v->has_surface)
    tsg_snprintf(surface_entry, sizeof surface_entry, "still water at z = %.3g m", v->surface_z);
  const char *texts[5] = {"bar", "string", ground_entry, flow_entry, surface_entry};
  const int shown[5] = {1, 1, v->has_ground, v->has_flow, v->has_surface};
  double total = 0;
  for (int k = 0; k < 5; k++)
    if (shown[k]) total += (CH(2.0) + text_px(texts[k], 0.9) + CH(1.7)) / width;
  double x = 0.5 * (1.0 - total + CH(1.7) / width);
  const double y = CH(1.17) / height;
  plschr(0.0, 0.9);
  x = key_entry(x, y, COL_INK, 5.0, 0, texts[0], width, height);
  x = key_entry(x, y, COL_STRING, 1.3, 0, texts[1], width, height);
  if (shown[2])
    x = key_entry(x, y, b.ground ? COL_GROUND : COL_GREY, 1.0, b.ground ? 1 : 2, texts[2], width,
                  height);
  if (shown[3]) x = key_entry(x, y, COL_FLOW, 3.0, still ? 2 : 0, texts[3], width, height);
  if (shown[4]) x = key_entry(x, y, COL_FLOW, 1.5, 0, texts[4], width, height);
  plschr(0.0, 1.0);
  return session_end(&s, path, err, err_size);
}
