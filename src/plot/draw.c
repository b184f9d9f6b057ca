/* Rendering of a chart onto a cairo context in px: layout, axes, ticks, raster, series, labels, legend.
 * Both output passes (PNG under a 2x scale, SVG at 1x) call this with the same chart, and text metrics
 * are unhinted, so the two files have the same layout. */
#include "plot_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TICKS   256
#define PAD         10.0
#define TICK_LEN    4.0
#define MINOR_LEN   2.5
#define COORD_LIMIT 1e6  /* well inside cairo's 24.8 fixed-point range */
#define LEGEND_GAP  14.0 /* between the axes (or colour key) and an outside legend */

static const double ink[3] = {0.13, 0.13, 0.13};
static const double grey_text[3] = {0.35, 0.35, 0.35};

typedef struct {
  double v;
  int minor;
  char label[80];
  double w, h;
} tick_t;

typedef struct {
  tick_t t[MAX_TICKS];
  size_t n;
  int exp10;
  double max_w, max_h;
} ticks_t;

double gr__map(const gr__axis_t *a, double v, double p0, double p1) {
  double u;
  if (a->scale == GR_PLOT_LOG)
    u = (log10(v) - log10(a->lo)) / (log10(a->hi) - log10(a->lo));
  else
    u = (v - a->lo) / (a->hi - a->lo);
  const double p = p0 + u * (p1 - p0);
  return p < -COORD_LIMIT ? -COORD_LIMIT : p > COORD_LIMIT ? COORD_LIMIT : p;
}

static double px_x(const gr__draw_t *d, double v) {
  return gr__map(&d->chart->axis[0], v, d->plot.x0, d->plot.x1);
}
static double px_y(const gr__draw_t *d, double v) {
  return gr__map(&d->chart->axis[1], v, d->plot.y1, d->plot.y0);
}

static int valid(const gr__axis_t *a, double v) {
  return isfinite(v) && (a->scale != GR_PLOT_LOG || v > 0);
}

static void set_rgb(cairo_t *cr, const double rgb[3]) {
  cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
}

/* ---- ticks ------------------------------------------------------------------------------------- */

static void measure_ticks(gr__draw_t *d, ticks_t *t) {
  t->max_w = t->max_h = 0;
  for (size_t i = 0; i < t->n; i++) {
    t->t[i].w = t->t[i].h = 0;
    if (t->t[i].label[0])
      gr__text_size(d, t->t[i].label, GR__SIZE_TICK, 0, &t->t[i].w, &t->t[i].h);
    t->max_w = fmax(t->max_w, t->t[i].w);
    t->max_h = fmax(t->max_h, t->t[i].h);
  }
}

/* Label room a tick spacing must leave: label width along a horizontal axis, height along a vertical. */
static int labels_fit(const ticks_t *t, double length, double lo, double hi, gr_plot_scale_t scale,
                      int horizontal, double min_gap) {
  double prev = NAN, prev_size = 0;
  for (size_t i = 0; i < t->n; i++) {
    if (!t->t[i].label[0])
      continue;
    const double u = scale == GR_PLOT_LOG ? (log10(t->t[i].v) - log10(lo)) / (log10(hi) - log10(lo))
                                          : (t->t[i].v - lo) / (hi - lo);
    const double p = u * length, size = horizontal ? t->t[i].w : t->t[i].h;
    if (isfinite(prev) && (p - prev < 0.5 * (size + prev_size) + (horizontal ? 12 : 6) || p - prev < min_gap))
      return 0;
    prev = p;
    prev_size = size;
  }
  return 1;
}

static void linear_ticks(gr__draw_t *d, const gr__axis_t *a, double length, int horizontal, double min_gap,
                         ticks_t *t) {
  double v[MAX_TICKS];
  const size_t most = (size_t)fmin(16, fmax(2, floor(length / (horizontal ? 40 : 24)) + 1));
  for (size_t max_t = most; max_t >= 2; max_t--) {
    const size_t n = gr_plot_nice_ticks(a->lo, a->hi, max_t, GR_PLOT_LINEAR, v, NULL, MAX_TICKS);
    const double step = n >= 2 ? v[1] - v[0] : a->hi - a->lo;
    t->n = n;
    t->exp10 = gr__tick_exponent(a->lo, a->hi);
    for (size_t i = 0; i < n; i++) {
      t->t[i].v = v[i];
      t->t[i].minor = 0;
      gr__tick_label(v[i], step, t->exp10, GR_PLOT_LINEAR, 0, t->t[i].label, sizeof t->t[i].label);
    }
    measure_ticks(d, t);
    if (labels_fit(t, length, a->lo, a->hi, GR_PLOT_LINEAR, horizontal, min_gap))
      return;
  }
}

/* Keeps the labels of ticks whose mantissa is in keep (and decades every `every`) and unlabels the rest. */
static void thin_log_labels(ticks_t *t, const int *keep, int every) {
  for (size_t i = 0; i < t->n; i++) {
    const double e = floor(log10(t->t[i].v) + 1e-9);
    const int m = (int)lround(t->t[i].v / pow(10.0, e));
    int ok = 0;
    for (int k = 0; keep[k]; k++)
      ok |= keep[k] == m;
    if (m == 1 && ((long)e % every) != 0)
      ok = 0;
    if (!ok)
      t->t[i].label[0] = '\0';
  }
}

static void log_ticks(gr__draw_t *d, const gr__axis_t *a, double length, int horizontal, double min_gap,
                      ticks_t *t) {
  double v[MAX_TICKS];
  int minor[MAX_TICKS];
  const size_t n = gr_plot_nice_ticks(a->lo, a->hi, 0, GR_PLOT_LOG, v, minor, MAX_TICKS);
  const double decades = log10(a->hi) - log10(a->lo);
  int any_major = 0;
  for (size_t i = 0; i < n; i++)
    any_major |= !minor[i] && fabs(log10(v[i]) - round(log10(v[i]))) < 1e-9;
  const int short_range = !any_major || decades < 1.2;
  /* minor ticks only when a decade is long enough to show them apart */
  const int show_minor = length / decades >= 30;
  t->n = 0;
  t->exp10 = 0;
  for (size_t i = 0; i < n; i++) {
    if (minor[i] && !show_minor)
      continue;
    tick_t *k = &t->t[t->n++];
    k->v = v[i];
    k->minor = minor[i];
    k->label[0] = '\0';
    if (!minor[i])
      gr__tick_label(v[i], 0, 0, GR_PLOT_LOG, short_range, k->label, sizeof k->label);
  }
  measure_ticks(d, t);
  static const int k125[] = {1, 2, 5, 0}, k15[] = {1, 5, 0}, k1[] = {1, 0};
  if (short_range) {
    if (!labels_fit(t, length, a->lo, a->hi, GR_PLOT_LOG, horizontal, min_gap))
      thin_log_labels(t, k125, 1);
    if (!labels_fit(t, length, a->lo, a->hi, GR_PLOT_LOG, horizontal, min_gap))
      thin_log_labels(t, k15, 1);
    if (!labels_fit(t, length, a->lo, a->hi, GR_PLOT_LOG, horizontal, min_gap))
      thin_log_labels(t, k1, 1);
    return;
  }
  static const int every[] = {2, 3, 5, 10, 20};
  for (size_t i = 0; i < sizeof every / sizeof every[0]; i++) {
    if (labels_fit(t, length, a->lo, a->hi, GR_PLOT_LOG, horizontal, min_gap))
      return;
    thin_log_labels(t, k1, every[i]);
  }
}

/* min_gap: the least distance between labelled ticks, in px (a calm vertical axis wants more than the
 * text height). */
static void axis_ticks(gr__draw_t *d, const gr__axis_t *a, double length, int horizontal, double min_gap,
                       ticks_t *t) {
  if (a->scale == GR_PLOT_LOG)
    log_ticks(d, a, length, horizontal, min_gap, t);
  else
    linear_ticks(d, a, length, horizontal, min_gap, t);
}

/* ---- layout ------------------------------------------------------------------------------------ */

typedef struct {
  gr__rect_t plot;
  double title_y, strip_y0, strip_y1, x_label_y, y_label_x;
  double bar_x0, bar_x1, bar_label_x;
  ticks_t tx, ty, tc;
  int legend_outside; /* with entries to show */
  double legend_x, legend_y;
  gr__legend_t legend;
} layout_t;

static void text_h(gr__draw_t *d, const char *markup, double size, int bold, double *w, double *h) {
  *w = *h = 0;
  if (markup && *markup)
    gr__text_size(d, markup, size, bold, w, h);
}

/* Widens the shorter data range about its centre so one data unit is as long on both axes. */
static void equal_aspect(gr__axis_t *ax, gr__axis_t *ay, const double orig[4], double pw, double ph) {
  const double ux = (orig[1] - orig[0]) / pw, uy = (orig[3] - orig[2]) / ph, u = fmax(ux, uy);
  const double cx = 0.5 * (orig[0] + orig[1]), cy = 0.5 * (orig[2] + orig[3]);
  ax->lo = cx - 0.5 * u * pw;
  ax->hi = cx + 0.5 * u * pw;
  ay->lo = cy - 0.5 * u * ph;
  ay->hi = cy + 0.5 * u * ph;
}

static void compute_layout(gr__draw_t *d, layout_t *L) {
  gr_plot_chart_t *c = d->chart;
  const double W = c->width, H = c->height;
  double w, title_h, xl_h, yl_h, tick_h, strip_h = 0, cl_h;
  text_h(d, c->title, GR__SIZE_TITLE, 1, &w, &title_h);
  text_h(d, c->x_label, GR__SIZE_LABEL, 0, &w, &xl_h);
  text_h(d, c->y_label, GR__SIZE_LABEL, 0, &w, &yl_h);
  text_h(d, "0", GR__SIZE_TICK, 0, &w, &tick_h);
  text_h(d, c->colorbar.label, GR__SIZE_LABEL, 0, &w, &cl_h);
  if (c->n_bands)
    text_h(d, "Mg", GR__SIZE_SMALL, 0, &w, &strip_h), strip_h += 4;
  double top = PAD;
  L->title_y = top;
  if (title_h > 0)
    top += title_h + 6;
  L->strip_y0 = top;
  L->strip_y1 = top + strip_h;
  top += strip_h > 0 ? strip_h + 3 : 0.5 * tick_h;
  const double bottom = PAD + (xl_h > 0 ? xl_h + 4 : 0) + tick_h + TICK_LEN + 3;
  L->x_label_y = H - PAD;
  L->y_label_x = PAD;
  double left = PAD + (yl_h > 0 ? yl_h + 6 : 0) + 30 + TICK_LEN + 3;
  double right = PAD + 16;
  const double orig[4] = {c->axis[0].lo, c->axis[0].hi, c->axis[1].lo, c->axis[1].hi};
  L->legend_outside = 0;
  if (c->legend_outside) {
    gr__legend_collect(d, &L->legend, 1);
    L->legend_outside = L->legend.n > 0 || L->legend.dropped > 0;
  }
  double legend_w = 0;
  for (int iter = 0; iter < 3; iter++) {
    L->plot.x0 = round(left);
    L->plot.y0 = round(top);
    L->plot.x1 = round(W - right);
    L->plot.y1 = round(H - bottom);
    if (L->plot.x1 - L->plot.x0 < 20)
      L->plot.x1 = L->plot.x0 + 20;
    if (L->plot.y1 - L->plot.y0 < 20)
      L->plot.y1 = L->plot.y0 + 20;
    const double pw = L->plot.x1 - L->plot.x0, ph = L->plot.y1 - L->plot.y0;
    if (c->equal_aspect)
      equal_aspect(&c->axis[0], &c->axis[1], orig, pw, ph);
    axis_ticks(d, &c->axis[1], ph, 0, 32, &L->ty);
    axis_ticks(d, &c->axis[0], pw, 1, 60, &L->tx);
    left = PAD + (yl_h > 0 ? yl_h + 6 : 0) + L->ty.max_w + TICK_LEN + 3;
    const double last_tick_half = 0.5 * (L->tx.n ? L->tx.t[L->tx.n - 1].w : 0);
    right = PAD + fmax(6, last_tick_half);
    if (L->legend_outside) {
      /* the column may be at most 40 % of the figure; what does not fit is counted, not drawn */
      gr__legend_fit(d, &L->legend, ph, 0.4 * W);
      legend_w = L->legend.w;
      right = PAD + legend_w + fmax(LEGEND_GAP, last_tick_half + 6);
    }
    if (c->colorbar.present) {
      const gr__axis_t cb = {c->colorbar.scale, NAN, NAN, 1, c->colorbar.lo, c->colorbar.hi, 0, {0, 0}};
      axis_ticks(d, &cb, ph, 0, 45, &L->tc);
      right = PAD + (cl_h > 0 ? cl_h + 6 : 0) + L->tc.max_w + TICK_LEN + 3 + 12 + 14 +
              (L->legend_outside ? legend_w + LEGEND_GAP : 0);
    }
  }
  L->bar_x0 = L->plot.x1 + 14;
  L->bar_x1 = L->bar_x0 + 12;
  L->bar_label_x = W - PAD - (L->legend_outside ? legend_w + LEGEND_GAP : 0);
  L->legend_x = W - PAD - legend_w;
  L->legend_y = L->plot.y0;
}

/* ---- pieces ------------------------------------------------------------------------------------ */

static void draw_bands(gr__draw_t *d, const layout_t *L) {
  gr_plot_chart_t *c = d->chart;
  cairo_t *cr = d->cr;
  for (size_t i = 0; i < c->n_bands; i++) {
    const gr__band_t *b = &c->bands[i];
    const double a = fmax(px_x(d, b->from), d->plot.x0), z = fmin(px_x(d, b->to), d->plot.x1);
    if (!(z > a))
      continue;
    double rgb[3];
    gr__band_rgb(b->kind, 0, rgb);
    set_rgb(cr, rgb);
    cairo_rectangle(cr, a, d->plot.y0, z - a, d->plot.y1 - d->plot.y0);
    cairo_fill(cr);
    gr__band_rgb(b->kind, 1, rgb);
    set_rgb(cr, rgb);
    cairo_rectangle(cr, a, L->strip_y0, z - a, L->strip_y1 - L->strip_y0);
    cairo_fill(cr);
    /* a white seam tells adjacent bands of the same kind apart */
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, a, L->strip_y0);
    cairo_line_to(cr, a, L->strip_y1);
    cairo_stroke(cr);
    if (b->label) {
      double w, h;
      gr__text_size(d, b->label, GR__SIZE_SMALL, 0, &w, &h);
      if (w + 4 <= z - a)
        gr__text(d, b->label, 0.5 * (a + z), 0.5 * (L->strip_y0 + L->strip_y1), 0.5, 0.5, GR__SIZE_SMALL, 0,
                 0, ink);
    }
  }
}

/* Spans across the whole other axis; an edge is drawn only where the span really ends inside the axes. */
static void draw_spans(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  cairo_t *cr = d->cr;
  double fill[3], edge[3], alpha;
  gr__span_style(fill, &alpha, edge);
  for (size_t i = 0; i < c->n_spans; i++) {
    const gr__span_t *sp = &c->spans[i];
    const int vertical = sp->axis == GR_PLOT_AXIS_X;
    const gr__axis_t *a = &c->axis[sp->axis];
    const double p0 = vertical ? d->plot.x0 : d->plot.y1, p1 = vertical ? d->plot.x1 : d->plot.y0;
    const double lo = fmin(p0, p1), hi = fmax(p0, p1);
    double e[2];
    int inside[2];
    for (int k = 0; k < 2; k++) {
      const double v = k == 0 ? sp->from : sp->to;
      const double p = valid(a, v) ? round(gr__map(a, v, p0, p1)) : p0;
      inside[k] = p > lo && p < hi;
      e[k] = fmin(fmax(p, lo), hi);
    }
    const double a0 = fmin(e[0], e[1]), a1 = fmax(e[0], e[1]);
    if (!(a1 > a0))
      continue;
    cairo_set_source_rgba(cr, fill[0], fill[1], fill[2], alpha);
    if (vertical)
      cairo_rectangle(cr, a0, d->plot.y0, a1 - a0, d->plot.y1 - d->plot.y0);
    else
      cairo_rectangle(cr, d->plot.x0, a0, d->plot.x1 - d->plot.x0, a1 - a0);
    cairo_fill(cr);
    set_rgb(cr, edge);
    cairo_set_line_width(cr, 1);
    for (int k = 0; k < 2; k++) {
      if (!inside[k])
        continue;
      /* half-pixel offset: a crisp 1 px line on the pixel grid */
      if (vertical) {
        cairo_move_to(cr, e[k] + 0.5, d->plot.y0);
        cairo_line_to(cr, e[k] + 0.5, d->plot.y1);
      } else {
        cairo_move_to(cr, d->plot.x0, e[k] + 0.5);
        cairo_line_to(cr, d->plot.x1, e[k] + 0.5);
      }
    }
    cairo_stroke(cr);
  }
}

static void draw_grid(gr__draw_t *d, const layout_t *L) {
  cairo_t *cr = d->cr;
  cairo_set_line_width(cr, 1);
  for (int pass = 0; pass < 2; pass++) { /* minor first, majors over them */
    const double g = pass == 0 ? 0.95 : 0.88;
    cairo_set_source_rgb(cr, g, g, g);
    for (size_t i = 0; i < L->tx.n; i++)
      if (L->tx.t[i].minor == (pass == 0)) {
        const double x = round(px_x(d, L->tx.t[i].v));
        cairo_move_to(cr, x, d->plot.y0);
        cairo_line_to(cr, x, d->plot.y1);
      }
    for (size_t i = 0; i < L->ty.n; i++)
      if (L->ty.t[i].minor == (pass == 0)) {
        const double y = round(px_y(d, L->ty.t[i].v));
        cairo_move_to(cr, d->plot.x0, y);
        cairo_line_to(cr, d->plot.x1, y);
      }
    cairo_stroke(cr);
  }
}

/* Builds the raster for the current axes size (once: the SVG pass reuses the PNG pass's image). Returns
 * 1 in *changed when the colour key's range moved, so the layout must be redone. */
static gr_status build_raster(gr__draw_t *d, int *changed) {
  gr_plot_chart_t *c = d->chart;
  *changed = 0;
  if (!c->raster)
    return GR_OK;
  const int w = (int)(d->plot.x1 - d->plot.x0) * GR__PNG_SCALE,
            h = (int)(d->plot.y1 - d->plot.y0) * GR__PNG_SCALE;
  if (c->raster_image && (cairo_image_surface_get_width(c->raster_image) != w ||
                          cairo_image_surface_get_height(c->raster_image) != h)) {
    cairo_surface_destroy(c->raster_image);
    c->raster_image = NULL;
  }
  if (!c->raster_image) {
    cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(img);
      return gr_error_add(d->err, GR_E_NOMEM, "plot: cannot allocate a %d x %d raster", w, h);
    }
    cairo_surface_flush(img);
    double hi = NAN;
    gr_status st = c->raster(c->raster_ctx, &c->axis[0], &c->axis[1], w, h, cairo_image_surface_get_data(img),
                             cairo_image_surface_get_stride(img), &hi, d->err);
    cairo_surface_mark_dirty(img);
    if (st != GR_OK) {
      cairo_surface_destroy(img);
      return st;
    }
    c->raster_image = img;
    if (isfinite(hi) && c->colorbar.present && hi != c->colorbar.hi) {
      c->colorbar.hi = hi;
      *changed = 1;
    }
  }
  return GR_OK;
}

static void draw_raster(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  if (!c->raster_image)
    return;
  cairo_t *cr = d->cr;
  if (cairo_surface_get_type(cairo_get_target(cr)) == CAIRO_SURFACE_TYPE_SVG)
    gr__attach_png(c->raster_image);
  cairo_save(cr);
  cairo_translate(cr, d->plot.x0, d->plot.y0);
  cairo_scale(cr, 1.0 / GR__PNG_SCALE, 1.0 / GR__PNG_SCALE);
  cairo_set_source_surface(cr, c->raster_image, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
}

/* Column state of the envelope path: first, lowest, highest and last point of one half-pixel column. */
typedef struct {
  long col;
  double first, min, max, last, x0, x1;
  size_t i_min, i_max;
} column_t;

static void flush_column(cairo_t *cr, const column_t *c) {
  const double xm = 0.5 * (c->x0 + c->x1);
  cairo_line_to(cr, c->x0, c->first);
  cairo_line_to(cr, xm, c->i_min < c->i_max ? c->min : c->max);
  cairo_line_to(cr, xm, c->i_min < c->i_max ? c->max : c->min);
  cairo_line_to(cr, c->x1, c->last);
}

/* A long monotone series keeps per half-pixel column its first, lowest, highest and last points: the
 * envelope a rasteriser would draw anyway, at a bounded path size. */
static void envelope_path(gr__draw_t *d, const gr__series_t *s) {
  cairo_t *cr = d->cr;
  const gr__axis_t *ax = &d->chart->axis[0], *ay = &d->chart->axis[1];
  int open = 0;
  column_t c = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i <= s->n; i++) {
    const int ok = i < s->n && valid(ax, s->x[i]) && valid(ay, s->y[i]);
    const double x = ok ? px_x(d, s->x[i]) : 0, y = ok ? px_y(d, s->y[i]) : 0;
    const long k = ok ? (long)floor(2 * x) : 0;
    if (open && (!ok || k != c.col))
      flush_column(cr, &c);
    if (!ok) { /* a non-finite point breaks the line */
      open = 0;
      continue;
    }
    if (!open || k != c.col) {
      if (!open)
        cairo_move_to(cr, x, y);
      open = 1;
      c = (column_t){k, y, y, y, y, x, x, i, i};
      continue;
    }
    c.last = y;
    c.x1 = x;
    if (y < c.min)
      c.min = y, c.i_min = i;
    if (y > c.max)
      c.max = y, c.i_max = i;
  }
}

/* Other series drop vertices closer than a quarter pixel to the last one kept (the last vertex of each
 * run is always kept). */
static void thinned_path(gr__draw_t *d, const gr__series_t *s) {
  cairo_t *cr = d->cr;
  const gr__axis_t *ax = &d->chart->axis[0], *ay = &d->chart->axis[1];
  int open = 0;
  double kx = 0, ky = 0;
  for (size_t i = 0; i < s->n; i++) {
    if (!valid(ax, s->x[i]) || !valid(ay, s->y[i])) {
      open = 0;
      continue;
    }
    const double x = px_x(d, s->x[i]), y = px_y(d, s->y[i]);
    if (!open) {
      cairo_move_to(cr, x, y);
      open = 1;
      kx = x, ky = y;
      continue;
    }
    const int last = i + 1 >= s->n || !(valid(ax, s->x[i + 1]) && valid(ay, s->y[i + 1]));
    if (last || (x - kx) * (x - kx) + (y - ky) * (y - ky) >= 0.0625) {
      cairo_line_to(cr, x, y);
      kx = x, ky = y;
    }
  }
}

static void series_path(gr__draw_t *d, const gr__series_t *s) {
  const gr__axis_t *ax = &d->chart->axis[0], *ay = &d->chart->axis[1];
  size_t n_valid = 0;
  int monotone = 1;
  double last_x = -INFINITY;
  for (size_t i = 0; i < s->n; i++)
    if (valid(ax, s->x[i]) && valid(ay, s->y[i])) {
      n_valid++;
      monotone &= s->x[i] >= last_x;
      last_x = s->x[i];
    }
  if (monotone && (double)n_valid > 8 * (d->plot.x1 - d->plot.x0))
    envelope_path(d, s);
  else
    thinned_path(d, s);
}

/* Whether every valid point of the series falls within one pixel; (x, y) gets their centre. */
static int collapsed(const gr__draw_t *d, const gr__series_t *s, double *x, double *y) {
  const gr__axis_t *ax = &d->chart->axis[0], *ay = &d->chart->axis[1];
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (size_t i = 0; i < s->n; i++) {
    if (!valid(ax, s->x[i]) || !valid(ay, s->y[i]))
      continue;
    const double px = px_x(d, s->x[i]), py = px_y(d, s->y[i]);
    x0 = fmin(x0, px), x1 = fmax(x1, px), y0 = fmin(y0, py), y1 = fmax(y1, py);
    if (x1 - x0 > 1 || y1 - y0 > 1)
      return 0;
  }
  *x = 0.5 * (x0 + x1), *y = 0.5 * (y0 + y1);
  return x0 <= x1;
}

static void draw_series_line(gr__draw_t *d, const gr__series_t *s) {
  cairo_t *cr = d->cr;
  set_rgb(cr, s->rgb);
  double cx, cy;
  if (collapsed(d, s, &cx, &cy)) {
    /* the orbit or phase portrait of a fixed point: a line that short would vanish under its butt
     * caps, so it is drawn as a dot */
    cairo_new_sub_path(cr);
    cairo_arc(cr, cx, cy, fmax(1.75, s->line_width), 0, 2 * GR_PI);
    cairo_fill(cr);
    return;
  }
  cairo_set_line_width(cr, s->line_width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, s->dash == GR_PLOT_DASH_DOTTED ? CAIRO_LINE_CAP_ROUND : CAIRO_LINE_CAP_BUTT);
  gr__set_dash(cr, s->dash, s->line_width);
  series_path(d, s);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
}

/* Markers, at most one per half-pixel cell: a million coincident Poincaré points cost one marker. */
static void draw_series_markers(gr__draw_t *d, const gr__series_t *s) {
  cairo_t *cr = d->cr;
  const gr__axis_t *ax = &d->chart->axis[0], *ay = &d->chart->axis[1];
  const double m = s->marker_size;
  const double gx0 = d->plot.x0 - m, gy0 = d->plot.y0 - m;
  const size_t gw = (size_t)(2 * (d->plot.x1 - d->plot.x0 + 2 * m)) + 1;
  const size_t gh = (size_t)(2 * (d->plot.y1 - d->plot.y0 + 2 * m)) + 1;
  unsigned char *seen = calloc((gw * gh + 7) / 8, 1);
  set_rgb(cr, s->rgb);
  for (size_t i = 0; i < s->n; i++) {
    if (!valid(ax, s->x[i]) || !valid(ay, s->y[i]))
      continue;
    const double x = px_x(d, s->x[i]), y = px_y(d, s->y[i]);
    const double gx = 2 * (x - gx0), gy = 2 * (y - gy0);
    if (gx < 0 || gy < 0 || gx >= (double)gw || gy >= (double)gh)
      continue;
    const size_t cell = (size_t)gy * gw + (size_t)gx;
    if (seen) {
      if (seen[cell / 8] & (1u << (cell % 8)))
        continue;
      seen[cell / 8] |= (unsigned char)(1u << (cell % 8));
    }
    gr__marker_path(cr, s->marker, x, y, m);
  }
  free(seen);
  if (gr__marker_filled(s->marker)) {
    cairo_fill(cr);
  } else {
    cairo_set_line_width(cr, 1.3);
    cairo_stroke(cr);
  }
}

static void draw_series(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  for (size_t i = 0; i < c->n_series; i++) {
    const gr__series_t *s = &c->series[i];
    if (s->draw & GR_PLOT_DRAW_LINE)
      draw_series_line(d, s);
    if ((s->draw & GR_PLOT_DRAW_MARKERS) && s->marker != GR_PLOT_MARKER_NONE)
      draw_series_markers(d, s);
  }
}

/* A label in a box with a translucent backing, optionally with a leader line from the anchor. */
static void boxed_label(gr__draw_t *d, const char *markup, const gr__rect_t *box, double ax, double ay,
                        int leader, int dark) {
  cairo_t *cr = d->cr;
  if (leader) {
    const double bx = fmin(fmax(ax, box->x0), box->x1), by = fmin(fmax(ay, box->y0), box->y1);
    cairo_set_source_rgba(cr, dark ? 1 : 0.3, dark ? 1 : 0.3, dark ? 1 : 0.3, 0.9);
    cairo_set_line_width(cr, 0.8);
    cairo_move_to(cr, ax, ay);
    cairo_line_to(cr, bx, by);
    cairo_stroke(cr);
  }
  if (dark)
    cairo_set_source_rgba(cr, 0, 0, 0, 0.55);
  else
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_rectangle(cr, box->x0, box->y0, box->x1 - box->x0, box->y1 - box->y0);
  cairo_fill(cr);
  static const double white[3] = {1, 1, 1};
  gr__text(d, markup, box->x0 + 2, box->y0 + 1, 0, 0, GR__SIZE_SMALL, 0, 0, dark ? white : ink);
}

static void place_label(gr__draw_t *d, const char *markup, double ax, double ay, gr__place_t how, int dark) {
  double w, h;
  gr__text_size(d, markup, GR__SIZE_SMALL, 0, &w, &h);
  w += 4, h += 2;
  gr__rect_t box;
  gr__place(d, ax, ay, w, h, how, &box);
  const double dx = fmin(fmax(ax, box.x0), box.x1) - ax, dy = fmin(fmax(ay, box.y0), box.y1) - ay;
  boxed_label(d, markup, &box, ax, ay, dx * dx + dy * dy > 100, dark);
  gr__take(d, box);
}

static void draw_refs(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  cairo_t *cr = d->cr;
  for (size_t i = 0; i < c->n_refs; i++) {
    const gr__ref_t *r = &c->refs[i];
    const int vertical = r->axis == GR_PLOT_AXIS_X;
    if (!valid(&c->axis[r->axis], r->value))
      continue;
    const double p = vertical ? round(px_x(d, r->value)) : round(px_y(d, r->value));
    if ((vertical && (p < d->plot.x0 || p > d->plot.x1)) || (!vertical && (p < d->plot.y0 || p > d->plot.y1)))
      continue;
    if (r->emphasis) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1.6);
    } else {
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
      cairo_set_line_width(cr, 1);
      gr__set_dash(cr, GR_PLOT_DASH_DASHED, 0.8);
    }
    if (vertical) {
      cairo_move_to(cr, p, d->plot.y0);
      cairo_line_to(cr, p, d->plot.y1);
    } else {
      cairo_move_to(cr, d->plot.x0, p);
      cairo_line_to(cr, d->plot.x1, p);
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
  }
}

static void label_refs(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  for (size_t i = 0; i < c->n_refs; i++) {
    const gr__ref_t *r = &c->refs[i];
    if (!r->label || !valid(&c->axis[r->axis], r->value))
      continue;
    if (r->axis == GR_PLOT_AXIS_X) {
      const double p = round(px_x(d, r->value));
      if (p >= d->plot.x0 && p <= d->plot.x1)
        place_label(d, r->label, p, d->plot.y0 + 2, GR__PLACE_RAY_TOP, 0);
    } else {
      const double p = round(px_y(d, r->value));
      if (p >= d->plot.y0 && p <= d->plot.y1)
        place_label(d, r->label, d->plot.x1 - 2, p, GR__PLACE_RAY_RIGHT, 0);
    }
  }
}

/* Where y = slope x leaves the axes (linear axes): the top edge or the right edge. */
static int ray_exit(const gr__draw_t *d, double slope, double *x, double *y, int *top) {
  const gr__axis_t *ax = &d->chart->axis[0], *ay = &d->chart->axis[1];
  const double xt = ay->hi / slope;
  if (xt <= ax->hi) {
    *x = xt, *y = ay->hi, *top = 1;
  } else {
    *x = ax->hi, *y = slope * ax->hi, *top = 0;
  }
  return *x >= ax->lo && *y >= ay->lo;
}

static void draw_rays(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  cairo_t *cr = d->cr;
  if (c->axis[0].scale == GR_PLOT_LOG || c->axis[1].scale == GR_PLOT_LOG)
    return;
  for (size_t i = 0; i < c->n_rays; i++) {
    double ex, ey;
    int top;
    if (!ray_exit(d, c->rays[i].slope, &ex, &ey, &top))
      continue;
    const double x0 = fmax(c->axis[0].lo, 0);
    for (int pass = c->rays_light ? 0 : 1; pass < 2; pass++) {
      if (c->rays_light && pass == 0) { /* dark halo under a light line reads on any colour */
        cairo_set_source_rgba(cr, 0, 0, 0, 0.45);
        cairo_set_line_width(cr, 2.6);
      } else if (c->rays_light) {
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_set_line_width(cr, 1.1);
        gr__set_dash(cr, GR_PLOT_DASH_DASHED, 1);
      } else {
        cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
        cairo_set_line_width(cr, 1);
        gr__set_dash(cr, GR_PLOT_DASH_DASHDOT, 0.9);
      }
      cairo_move_to(cr, px_x(d, x0), px_y(d, c->rays[i].slope * x0));
      cairo_line_to(cr, px_x(d, ex), px_y(d, ey));
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
    }
  }
}

typedef struct {
  double key; /* place order: top exits left to right, then right exits bottom up */
  double x, y;
  int top;
  size_t index;
} ray_label_t;

static int cmp_ray_label(const void *a, const void *b) {
  const ray_label_t *p = a, *q = b;
  if (p->key != q->key)
    return p->key < q->key ? -1 : 1;
  return p->index < q->index ? -1 : p->index > q->index;
}

/* Labels in the order of their exits along the edges, so that rays leaving close together (the low
 * orders at the right edge) get stacked labels in the same order and their leader lines do not cross. */
static void label_rays(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  if (c->axis[0].scale == GR_PLOT_LOG || c->axis[1].scale == GR_PLOT_LOG || c->n_rays == 0)
    return;
  ray_label_t *r = gr_calloc(c->n_rays, sizeof *r, d->err);
  if (!r) {
    d->status = GR_E_NOMEM;
    return;
  }
  size_t n = 0;
  for (size_t i = 0; i < c->n_rays; i++) {
    double ex, ey;
    int top;
    if (!c->rays[i].label || !ray_exit(d, c->rays[i].slope, &ex, &ey, &top))
      continue;
    const double x = px_x(d, ex), y = px_y(d, ey);
    r[n++] = (ray_label_t){top ? x : COORD_LIMIT + (COORD_LIMIT - y), x, y, top, i};
  }
  qsort(r, n, sizeof *r, cmp_ray_label);
  for (size_t k = 0; k < n; k++)
    place_label(d, c->rays[r[k].index].label, r[k].x, r[k].y,
                r[k].top ? GR__PLACE_RAY_TOP : GR__PLACE_RAY_RIGHT, c->rays_light);
  free(r);
}

static void draw_notes(gr__draw_t *d) {
  gr_plot_chart_t *c = d->chart;
  cairo_t *cr = d->cr;
  for (size_t i = 0; i < c->n_notes; i++) {
    const gr__note_t *n = &c->notes[i];
    if (!valid(&c->axis[0], n->x) || !valid(&c->axis[1], n->y))
      continue;
    const double x = px_x(d, n->x), y = px_y(d, n->y);
    if (x < d->plot.x0 || x > d->plot.x1 || y < d->plot.y0 || y > d->plot.y1)
      continue;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.2);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, 3.2, 0, 2 * GR_PI);
    cairo_stroke(cr);
    gr__take(d, (gr__rect_t){x - 4, y - 4, x + 4, y + 4});
  }
  for (size_t i = 0; i < c->n_notes; i++) {
    const gr__note_t *n = &c->notes[i];
    if (!valid(&c->axis[0], n->x) || !valid(&c->axis[1], n->y))
      continue;
    const double x = px_x(d, n->x), y = px_y(d, n->y);
    if (x < d->plot.x0 || x > d->plot.x1 || y < d->plot.y0 || y > d->plot.y1)
      continue;
    place_label(d, n->markup, x, y - 3, GR__PLACE_ABOVE, 0);
  }
}

/* ---- marks ------------------------------------------------------------------------------------- */

static int mark_px(const gr__draw_t *d, const gr__mark_t *m, double *x, double *y) {
  const gr_plot_chart_t *c = d->chart;
  if (!valid(&c->axis[0], m->x) || !valid(&c->axis[1], m->y))
    return 0;
  *x = px_x(d, m->x), *y = px_y(d, m->y);
  return *x >= d->plot.x0 && *x <= d->plot.x1 && *y >= d->plot.y0 && *y <= d->plot.y1;
}

typedef struct {
  int priority;
  size_t index;
} mark_order_t;

static int cmp_mark_order(const void *a, const void *b) {
  const mark_order_t *p = a, *q = b;
  if (p->priority != q->priority)
    return p->priority < q->priority ? -1 : 1;
  return p->index < q->index ? -1 : p->index > q->index;
}

/* Mark indices by ascending priority, then as added; NULL when there are none or memory ran out. */
static mark_order_t *mark_order(gr__draw_t *d) {
  const gr_plot_chart_t *c = d->chart;
  if (!c->n_marks)
    return NULL;
  mark_order_t *o = gr_calloc(c->n_marks, sizeof *o, d->err);
  if (!o) {
    d->status = GR_E_NOMEM;
    return NULL;
  }
  for (size_t i = 0; i < c->n_marks; i++)
    o[i] = (mark_order_t){c->marks[i].priority, i};
  qsort(o, c->n_marks, sizeof *o, cmp_mark_order);
  return o;
}

/* The most important marks are drawn last, on top; every mark then keeps labels off itself. */
static void draw_marks(gr__draw_t *d, const mark_order_t *o) {
  const gr_plot_chart_t *c = d->chart;
  for (size_t k = c->n_marks; o && k-- > 0;) {
    const gr__mark_t *m = &c->marks[o[k].index];
    double x, y;
    if (!mark_px(d, m, &x, &y))
      continue;
    gr__styled_marker(d->cr, &m->style, x, y);
    const double r = 0.5 * m->style.size + 1;
    gr__take(d, (gr__rect_t){x - r, y - r, x + r, y + r});
  }
}

/* Labels in priority order; one with no free place is left out rather than drawn over another. */
static void label_marks(gr__draw_t *d, const mark_order_t *o) {
  const gr_plot_chart_t *c = d->chart;
  for (size_t k = 0; o && k < c->n_marks; k++) {
    const gr__mark_t *m = &c->marks[o[k].index];
    double x, y;
    if (!m->label || !mark_px(d, m, &x, &y))
      continue;
    double w, h;
    gr__text_size(d, m->label, GR__SIZE_SMALL, 0, &w, &h);
    w += 4, h += 2;
    gr__rect_t box;
    if (!gr__place(d, x, y - 0.5 * m->style.size, w, h, GR__PLACE_ABOVE, &box))
      continue;
    const double dx = fmin(fmax(x, box.x0), box.x1) - x, dy = fmin(fmax(y, box.y0), box.y1) - y;
    boxed_label(d, m->label, &box, x, y, dx * dx + dy * dy > 100, 0);
    gr__take(d, box);
  }
}

/* ---- axes, colour bar, titles ------------------------------------------------------------------ */

static void draw_frame_and_ticks(gr__draw_t *d, const layout_t *L) {
  cairo_t *cr = d->cr;
  const gr__rect_t *p = &d->plot;
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, p->x0, p->y0, p->x1 - p->x0, p->y1 - p->y0);
  cairo_stroke(cr);
  for (size_t i = 0; i < L->tx.n; i++) {
    const double x = round(px_x(d, L->tx.t[i].v));
    cairo_move_to(cr, x, p->y1);
    cairo_line_to(cr, x, p->y1 + (L->tx.t[i].minor ? MINOR_LEN : TICK_LEN));
  }
  for (size_t i = 0; i < L->ty.n; i++) {
    const double y = round(px_y(d, L->ty.t[i].v));
    cairo_move_to(cr, p->x0, y);
    cairo_line_to(cr, p->x0 - (L->ty.t[i].minor ? MINOR_LEN : TICK_LEN), y);
  }
  cairo_stroke(cr);
  for (size_t i = 0; i < L->tx.n; i++)
    gr__text(d, L->tx.t[i].label, round(px_x(d, L->tx.t[i].v)), p->y1 + TICK_LEN + 2, 0.5, 0, GR__SIZE_TICK,
             0, 0, ink);
  for (size_t i = 0; i < L->ty.n; i++)
    gr__text(d, L->ty.t[i].label, p->x0 - TICK_LEN - 3, round(px_y(d, L->ty.t[i].v)), 1, 0.5, GR__SIZE_TICK,
             0, 0, ink);
  char buf[64];
  if (L->tx.exp10) {
    snprintf(buf, sizeof buf,
             "\xc3\x97"
             "10<sup>%d</sup>",
             L->tx.exp10);
    gr__text(d, buf, p->x1, L->x_label_y, 1, 1, GR__SIZE_TICK, 0, 0, ink);
  }
  if (L->ty.exp10) {
    snprintf(buf, sizeof buf,
             "\xc3\x97"
             "10<sup>%d</sup>",
             L->ty.exp10);
    gr__text(d, buf, p->x0 - 2, p->y0 - 0.5 * L->ty.max_h - 1, 1, 1, GR__SIZE_TICK, 0, 0, ink);
  }
}

static void draw_colorbar(gr__draw_t *d, const layout_t *L) {
  const gr__colorbar_t *cb = &d->chart->colorbar;
  if (!cb->present)
    return;
  cairo_t *cr = d->cr;
  const double y0 = d->plot.y0, y1 = d->plot.y1;
  cairo_pattern_t *g = cairo_pattern_create_linear(0, y1, 0, y0);
  for (int k = 0; k <= 32; k++) {
    double rgb[3];
    gr_plot_colormap(cb->t_lo + (cb->t_hi - cb->t_lo) * k / 32.0, rgb);
    cairo_pattern_add_color_stop_rgb(g, k / 32.0, rgb[0], rgb[1], rgb[2]);
  }
  cairo_rectangle(cr, L->bar_x0, y0, L->bar_x1 - L->bar_x0, y1 - y0);
  cairo_set_source(cr, g);
  cairo_fill(cr);
  cairo_pattern_destroy(g);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, L->bar_x0, y0, L->bar_x1 - L->bar_x0, y1 - y0);
  cairo_stroke(cr);
  const gr__axis_t a = {cb->scale, NAN, NAN, 1, cb->lo, cb->hi, 0, {0, 0}};
  for (size_t i = 0; i < L->tc.n; i++) {
    const double y = round(gr__map(&a, L->tc.t[i].v, y1, y0));
    cairo_move_to(cr, L->bar_x1, y);
    cairo_line_to(cr, L->bar_x1 + (L->tc.t[i].minor ? MINOR_LEN : TICK_LEN), y);
  }
  cairo_stroke(cr);
  for (size_t i = 0; i < L->tc.n; i++)
    gr__text(d, L->tc.t[i].label, L->bar_x1 + TICK_LEN + 3, round(gr__map(&a, L->tc.t[i].v, y1, y0)), 0, 0.5,
             GR__SIZE_TICK, 0, 0, ink);
  if (cb->label)
    gr__text(d, cb->label, L->bar_label_x, 0.5 * (y0 + y1), 0.5, 1, GR__SIZE_LABEL, 0, -0.5 * GR_PI, ink);
}

static void draw_titles(gr__draw_t *d, const layout_t *L) {
  gr_plot_chart_t *c = d->chart;
  const gr__rect_t *p = &d->plot;
  if (c->title)
    gr__text(d, c->title, 0.5 * (p->x0 + p->x1), L->title_y, 0.5, 0, GR__SIZE_TITLE, 1, 0, ink);
  if (c->x_label)
    gr__text(d, c->x_label, 0.5 * (p->x0 + p->x1), L->x_label_y, 0.5, 1, GR__SIZE_LABEL, 0, 0, ink);
  if (c->y_label)
    gr__text(d, c->y_label, L->y_label_x, 0.5 * (p->y0 + p->y1), 0.5, 0, GR__SIZE_LABEL, 0, -0.5 * GR_PI,
             ink);
}

gr_status gr__chart_render(gr_plot_chart_t *chart, cairo_t *cr, gr_error_t *err) {
  for (size_t i = 0; i < chart->n_texts; i++)
    free(chart->texts[i].plain);
  chart->n_texts = 0;
  gr__draw_t d = {chart, cr, pango_cairo_create_context(cr), {0, 0, 0, 0}, NULL, 0, 0, err, GR_OK};
  /* Unhinted metrics: the layout must not depend on the device scale of the pass. */
  cairo_font_options_t *fo = cairo_font_options_create();
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(d.pango, fo);
  pango_cairo_context_set_resolution(d.pango, 96.0);
  cairo_font_options_destroy(fo);

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  gr__resolve_ranges(chart);
  layout_t *L = gr_calloc(1, sizeof *L, err);
  if (!L) {
    g_object_unref(d.pango);
    return GR_E_NOMEM;
  }
  gr_status st = GR_OK;
  for (int iter = 0, changed = 1; iter < 3 && changed && st == GR_OK; iter++) {
    compute_layout(&d, L);
    d.plot = L->plot;
    st = build_raster(&d, &changed);
  }
  chart->last_plot = d.plot;
  mark_order_t *marks = st == GR_OK ? mark_order(&d) : NULL;
  if (st == GR_OK && d.status != GR_OK)
    st = d.status;
  if (st == GR_OK) {
    draw_bands(&d, L);
    draw_spans(&d);
    draw_grid(&d, L);
    cairo_save(cr);
    cairo_rectangle(cr, d.plot.x0, d.plot.y0, d.plot.x1 - d.plot.x0, d.plot.y1 - d.plot.y0);
    cairo_clip(cr);
    draw_raster(&d);
    draw_refs(&d);
    draw_rays(&d);
    draw_series(&d);
    cairo_restore(cr);
    draw_marks(&d, marks);
    if (!gr__chart_has_data(chart)) {
      gr__text(&d, "<i>no data</i>", 0.5 * (d.plot.x0 + d.plot.x1), 0.5 * (d.plot.y0 + d.plot.y1), 0.5, 0.5,
               13, 0, 0, grey_text);
    }
    draw_frame_and_ticks(&d, L);
    draw_colorbar(&d, L);
    draw_titles(&d, L);
    if (L->legend_outside) {
      gr__legend_draw(&d, &L->legend, L->legend_x, L->legend_y);
    } else {
      gr__legend_collect(&d, &L->legend, 0);
      gr__legend_draw(&d, &L->legend, NAN, NAN);
    }
    label_refs(&d);
    label_rays(&d);
    draw_notes(&d);
    label_marks(&d, marks);
    st = d.status;
  }
  if (st == GR_OK && cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    st = gr_error_add(err, GR_E_INTERNAL, "plot: drawing failed: %s",
                      cairo_status_to_string(cairo_status(cr)));
  GR_FREE_ALL(marks, L, d.taken);
  g_object_unref(d.pango);
  return st;
}
