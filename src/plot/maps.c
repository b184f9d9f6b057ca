/* State and value maps over a speed x parameter grid: cells painted as one raster (a 600 x 50 map is
 * 30 000 cells, too many for vector shapes in the SVG), contour lines drawn over it as series. */
#include "plot_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- contours ------------------------------------------------------------------------------------ */

/* Where the level crosses the edge from corner value a at p to b at q (a and b on opposite sides). */
static double cross(double p, double q, double a, double b, double level) {
  return p + (q - p) * (level - a) / (b - a);
}

size_t gr_plot_contour(const double *x, size_t nx, const double *y, size_t ny, const double *value,
                       double level, double *xy, size_t cap) {
  size_t n = 0;
  if (!x || !y || !value || nx < 2 || ny < 2 || !isfinite(level))
    return 0;
  for (size_t j = 0; j + 1 < ny; ++j)
    for (size_t i = 0; i + 1 < nx; ++i) {
      /* corners counter-clockwise from the lower left: (i, j), (i+1, j), (i+1, j+1), (i, j+1) */
      const double v[4] = {value[j * nx + i], value[j * nx + i + 1], value[(j + 1) * nx + i + 1],
                           value[(j + 1) * nx + i]};
      const double cx[4] = {x[i], x[i + 1], x[i + 1], x[i]}, cy[4] = {y[j], y[j], y[j + 1], y[j + 1]};
      if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]) || !isfinite(v[3]))
        continue;
      int above[4], n_above = 0;
      for (int k = 0; k < 4; ++k)
        n_above += above[k] = v[k] >= level;
      if (n_above == 0 || n_above == 4)
        continue;
      /* the crossing on each edge k (corner k to k + 1) */
      double ex[4], ey[4];
      int crossed[4];
      for (int k = 0; k < 4; ++k) {
        const int m = (k + 1) % 4;
        crossed[k] = above[k] != above[m];
        if (crossed[k]) {
          ex[k] = cross(cx[k], cx[m], v[k], v[m], level);
          ey[k] = cross(cy[k], cy[m], v[k], v[m], level);
        }
      }
      int edges[4], n_edges = 0;
      for (int k = 0; k < 4; ++k)
        if (crossed[k])
          edges[n_edges++] = k;
      int pairs[2][2], n_pairs = 0;
      if (n_edges == 2) {
        pairs[n_pairs][0] = edges[0], pairs[n_pairs++][1] = edges[1];
      } else { /* a saddle: the centre's side says which corners the level separates */
        const bool centre_above = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
        /* corners 0 and 2 alike: join the edges around each corner that differs from the centre */
        const int first = above[0] == centre_above ? 1 : 0;
        pairs[0][0] = (first + 3) % 4, pairs[0][1] = first;
        pairs[1][0] = (first + 1) % 4, pairs[1][1] = (first + 2) % 4;
        n_pairs = 2;
      }
      for (int p = 0; p < n_pairs; ++p) {
        if (n >= cap)
          return n;
        const int a = pairs[p][0], b = pairs[p][1];
        xy[4 * n] = ex[a], xy[4 * n + 1] = ey[a], xy[4 * n + 2] = ex[b], xy[4 * n + 3] = ey[b];
        ++n;
      }
    }
  return n;
}

/* ---- the cell raster ----------------------------------------------------------------------------- */

typedef struct {
  const double *x, *y;
  size_t nx, ny;
  const uint32_t *argb; /* per cell, 0 = nothing (transparent) */
} cells_t;

static double unmap_linear(const gr__axis_t *a, double p, double p0, double p1) {
  return a->lo + (p - p0) / (p1 - p0) * (a->hi - a->lo);
}

/* The cell whose span (half-way to each neighbour, half a gap beyond the ends) holds s, or -1. */
static long cell_of(const double *v, size_t n, double s) {
  if (n == 1)
    return 0;
  size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const size_t m = (lo + hi) / 2;
    if (v[m] <= s)
      lo = m;
    else
      hi = m;
  }
  if (s < v[0] - 0.5 * (v[1] - v[0]) || s > v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]))
    return -1;
  return s - v[lo] <= v[hi] - s ? (long)lo : (long)hi;
}

static gr_status cells_raster(const void *ctx, const gr__axis_t *ax, const gr__axis_t *ay, int w, int h,
                              unsigned char *data, int stride, double *colorbar_hi, gr_error_t *err) {
  const cells_t *c = ctx;
  (void)colorbar_hi;
  long *col = gr_calloc((size_t)w, sizeof *col, err);
  if (!col)
    return GR_E_NOMEM;
  for (int px = 0; px < w; ++px)
    col[px] = cell_of(c->x, c->nx, unmap_linear(ax, px + 0.5, 0, w));
  for (int py = 0; py < h; ++py) {
    const long row = cell_of(c->y, c->ny, unmap_linear(ay, py + 0.5, h, 0));
    uint32_t *line = (uint32_t *)(void *)(data + (size_t)py * (size_t)stride);
    for (int px = 0; px < w; ++px)
      line[px] = row >= 0 && col[px] >= 0 ? c->argb[(size_t)row * c->nx + (size_t)col[px]] : 0;
  }
  free(col);
  return GR_OK;
}

static uint32_t argb_of(const double rgb[3]) {
  uint32_t v = 0xff000000u;
  for (int k = 0; k < 3; ++k)
    v |= (uint32_t)lround(fmin(1, fmax(0, rgb[k])) * 255.0) << (16 - 8 * k);
  return v;
}

/* The span of cell centres v widened by half a gap at either end (one value: 5 % or 1 either side). */
static void extent(const double *v, size_t n, double *lo, double *hi) {
  if (n == 1) {
    const double pad = fmax(1, 0.05 * fabs(v[0]));
    *lo = v[0] - pad, *hi = v[0] + pad;
    return;
  }
  *lo = v[0] - 0.5 * (v[1] - v[0]);
  *hi = v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]);
}

static bool grid_ok(const double *v, size_t n) {
  if (!v || !n)
    return false;
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(v[i]) || (i && !(v[i] > v[i - 1])))
      return false;
  return true;
}

static gr_status map_chart(const double *x, size_t nx, const double *y, size_t ny,
                           const gr_plot_options_t *opt, const char *base, gr_plot_chart_t **c, double ext[4],
                           gr_error_t *err) {
  *c = NULL;
  const char *b = base ? base : "";
  if (!grid_ok(x, nx) || !grid_ok(y, ny))
    return gr_error_add(err, GR_E_INPUT, "plot %s: a map needs finite ascending x and y (%zu x %zu)", b, nx,
                        ny);
  gr_status st = gr__check_options(opt, base, err);
  if (st == GR_OK)
    st = gr_plot_chart_create(opt, c, err);
  if (st != GR_OK)
    return st;
  extent(x, nx, &ext[0], &ext[1]);
  extent(y, ny, &ext[2], &ext[3]);
  st = gr_plot_chart_axis(*c, GR_PLOT_AXIS_X, GR_PLOT_LINEAR, ext[0], ext[1], err);
  if (st == GR_OK)
    st = gr_plot_chart_axis(*c, GR_PLOT_AXIS_Y, GR_PLOT_LINEAR, ext[2], ext[3], err);
  gr__chart_legend_outside(*c);
  if (st != GR_OK) {
    gr_plot_chart_free(*c);
    *c = NULL;
  }
  return st;
}

/* The contour lines of one level as one series (segments separated by NaN) and its label. */
static gr_status add_contour(gr_plot_chart_t *c, const double *x, size_t nx, const double *y, size_t ny,
                             const double *value, double level, double width, const char *label,
                             const char *legend, gr_error_t *err) {
  const size_t cap = 2 * (nx - 1) * (ny - 1);
  double *xy = gr_calloc(4 * cap + 1, sizeof *xy, err), *px = gr_calloc(3 * cap + 1, sizeof *px, err),
         *py = gr_calloc(3 * cap + 1, sizeof *py, err);
  gr_status st = xy && px && py ? GR_OK : GR_E_NOMEM;
  const size_t n = st == GR_OK ? gr_plot_contour(x, nx, y, ny, value, level, xy, cap) : 0;
  for (size_t k = 0; k < n; ++k) {
    px[3 * k] = xy[4 * k], py[3 * k] = xy[4 * k + 1];
    px[3 * k + 1] = xy[4 * k + 2], py[3 * k + 1] = xy[4 * k + 3];
    px[3 * k + 2] = py[3 * k + 2] = NAN;
  }
  if (st == GR_OK && n) {
    const gr_plot_series_t s = {.x = px,
                                .y = py,
                                .n = 3 * n,
                                .label = legend,
                                .draw = GR_PLOT_DRAW_LINE,
                                .color = 6,
                                .dash = GR_PLOT_DASH_SOLID,
                                .line_width = width};
    st = gr_plot_chart_add_series(c, &s, err);
    /* the label at the segment nearest the middle of the map, where it is least likely to crowd */
    if (st == GR_OK && label) {
      const double mx = 0.5 * (x[0] + x[nx - 1]), my = 0.5 * (y[0] + y[ny - 1]);
      size_t best = 0;
      double best_d = INFINITY;
      for (size_t k = 0; k < n; ++k) {
        const double dx = (0.5 * (xy[4 * k] + xy[4 * k + 2]) - mx) / (x[nx - 1] - x[0]),
                     dy = (0.5 * (xy[4 * k + 1] + xy[4 * k + 3]) - my) / (y[ny - 1] - y[0]);
        if (dx * dx + dy * dy < best_d)
          best_d = dx * dx + dy * dy, best = k;
      }
      st = gr_plot_chart_add_label(c, 0.5 * (xy[4 * best] + xy[4 * best + 2]),
                                   0.5 * (xy[4 * best + 1] + xy[4 * best + 3]), label, err);
    }
  }
  GR_FREE_ALL(xy, px, py);
  return st;
}

/* ---- 11. state map ------------------------------------------------------------------------------- */

typedef enum { K_P1, K_P2, K_P4, K_PN, K_QP, K_CHAOS, K_OTHER, K_FAILED, K_COUNT } kind_t;

static kind_t kind_of(int state, size_t period) {
  switch (state) {
  case GR_PLOT_STATE_PERIODIC:
    return period <= 1 ? K_P1 : period == 2 ? K_P2 : period == 4 ? K_P4 : K_PN;
  case GR_PLOT_STATE_QUASI_PERIODIC:
    return K_QP;
  case GR_PLOT_STATE_CHAOTIC:
    return K_CHAOS;
  case GR_PLOT_STATE_OTHER:
    return K_OTHER;
  default:
    return K_FAILED;
  }
}

/* Period-doubling reads as ever darker blue; the aperiodic kinds take the hues of the sweep bands. */
static void kind_rgb(kind_t k, double rgb[3]) {
  static const struct {
    int palette; /* -1: grey */
    double mix;
  } shades[K_COUNT] = {
      [K_P1] = {5, 0.40}, [K_P2] = {0, 0.55},    [K_P4] = {0, 0.85},     [K_PN] = {2, 0.65},
      [K_QP] = {4, 0.55}, [K_CHAOS] = {1, 1.00}, [K_OTHER] = {-1, 0.20}, [K_FAILED] = {-1, 0.75}};
  double base[3] = {0, 0, 0};
  if (shades[k].palette >= 0)
    gr_plot_palette(shades[k].palette, base);
  for (int c = 0; c < 3; ++c)
    rgb[c] = 1.0 - shades[k].mix * (1.0 - base[c]);
}

static const char *const kind_names[K_COUNT] = {
    [K_P1] = "period-1",       [K_P2] = "period-2",   [K_P4] = "period-4",        [K_PN] = "period-N, other",
    [K_QP] = "quasi-periodic", [K_CHAOS] = "chaotic", [K_OTHER] = "undetermined", [K_FAILED] = "failed"};

static gr_status state_keys(gr_plot_chart_t *c, const bool *present, gr_error_t *err) {
  gr_status st = GR_OK;
  for (int k = 0; st == GR_OK && k < K_COUNT; ++k) {
    if (!present[k])
      continue;
    gr__key_style_t key;
    memset(&key, 0, sizeof key);
    key.marker.shape = GR_PLOT_MARKER_SQUARE;
    key.marker.size = 11;
    key.marker.filled = 1;
    kind_rgb((kind_t)k, key.marker.fill);
    key.marker.stroke[0] = key.marker.stroke[1] = key.marker.stroke[2] = 0.45;
    key.marker.stroke_width = 0.75;
    st = gr__chart_add_key(c, &key, kind_names[k], err);
  }
  return st;
}

/* The smallest and largest finite value of v (INFINITY and -INFINITY when there is none). */
static void finite_range(const double *v, size_t n, double *lo, double *hi) {
  *lo = INFINITY, *hi = -INFINITY;
  for (size_t i = 0; i < n; ++i)
    if (isfinite(v[i]))
      *lo = fmin(*lo, v[i]), *hi = fmax(*hi, v[i]);
}

/* Writes a map's chart once everything is on it, and frees the chart and its cell colours. */
static gr_status finish_map(gr_plot_chart_t *c, gr_status st, uint32_t *argb, const char *base,
                            gr_error_t *err) {
  if (st == GR_OK)
    st = gr_plot_chart_write(c, base, err);
  gr_plot_chart_free(c);
  free(argb);
  return st;
}

/* Up to 5 nice levels strictly inside the finite range of v. */
static size_t auto_levels(const double *v, size_t n, double *levels) {
  double lo, hi;
  finite_range(v, n, &lo, &hi);
  if (!(hi > lo))
    return 0;
  double ticks[16];
  int minor[16];
  const size_t nt = gr_plot_nice_ticks(lo, hi, 6, GR_PLOT_LINEAR, ticks, minor, 16);
  size_t m = 0;
  for (size_t i = 0; i < nt && m < 5; ++i)
    if (ticks[i] > lo && ticks[i] < hi)
      levels[m++] = ticks[i];
  return m;
}

/* A cross at every flagged point, as one marker series. */
static gr_status add_flags(gr_plot_chart_t *c, const gr_plot_state_map_t *data, gr_error_t *err) {
  const size_t n = data->nx * data->ny;
  double *px = gr_calloc(n, sizeof *px, err), *py = gr_calloc(n, sizeof *py, err);
  gr_status st = px && py ? GR_OK : GR_E_NOMEM;
  size_t m = 0;
  for (size_t i = 0; st == GR_OK && i < n; ++i)
    if (data->flag[i]) {
      px[m] = data->x[i % data->nx];
      py[m++] = data->y[i / data->nx];
    }
  if (st == GR_OK && m) {
    /* small enough for a dense map, visible on every cell colour */
    const double size = fmin(9, fmax(4, 0.5 * 900.0 / (double)data->nx));
    const gr_plot_series_t s = {.x = px,
                                .y = py,
                                .n = m,
                                .label = data->flag_label,
                                .draw = GR_PLOT_DRAW_MARKERS,
                                .color = 6,
                                .marker = GR_PLOT_MARKER_CROSS,
                                .marker_size = size,
                                .line_width = 1.0};
    st = gr_plot_chart_add_series(c, &s, err);
  }
  GR_FREE_ALL(px, py);
  return st;
}

gr_status gr_plot_state_map(const gr_plot_state_map_t *data, const gr_plot_options_t *opt, const char *base,
                            gr_error_t *err) {
  if (!data || !data->state)
    return gr_error_add(err, GR_E_INPUT, "plot %s: state map data is NULL", base ? base : "");
  gr_plot_chart_t *c = NULL;
  double ext[4];
  gr_status st = map_chart(data->x, data->nx, data->y, data->ny, opt, base, &c, ext, err);
  if (st != GR_OK)
    return st;
  const size_t n = data->nx * data->ny;
  uint32_t *argb = gr_calloc(n, sizeof *argb, err);
  bool present[K_COUNT] = {false};
  if (!argb)
    st = GR_E_NOMEM;
  for (size_t i = 0; st == GR_OK && i < n; ++i) {
    const kind_t k = kind_of(data->state[i], data->period ? data->period[i] : 1);
    double rgb[3];
    kind_rgb(k, rgb);
    argb[i] = argb_of(rgb);
    present[k] = true;
  }
  const cells_t cells = {data->x, data->y, data->nx, data->ny, argb};
  if (st == GR_OK) {
    gr__chart_raster(c, cells_raster, &cells, ext[0], ext[1], ext[2], ext[3], 1);
    st = state_keys(c, present, err);
  }
  double auto_lv[5];
  const double *levels = data->levels;
  size_t n_levels = data->n_levels;
  if (data->contour && !n_levels) {
    n_levels = auto_levels(data->contour, n, auto_lv);
    levels = auto_lv;
  }
  for (size_t l = 0; st == GR_OK && data->contour && data->nx > 1 && data->ny > 1 && l < n_levels; ++l) {
    char label[64];
    snprintf(label, sizeof label, "%.3g%s%s", levels[l], data->contour_unit ? " " : "",
             data->contour_unit ? data->contour_unit : "");
    st = add_contour(c, data->x, data->nx, data->y, data->ny, data->contour, levels[l], 1.0, label,
                     l == 0 ? "RMS contours" : NULL, err);
  }
  if (st == GR_OK && data->flag)
    st = add_flags(c, data, err);
  return finish_map(c, st, argb, base, err);
}

/* ---- 12. value map ------------------------------------------------------------------------------- */

gr_status gr_plot_value_map(const gr_plot_value_map_t *data, const gr_plot_options_t *opt, const char *base,
                            gr_error_t *err) {
  if (!data || !data->value)
    return gr_error_add(err, GR_E_INPUT, "plot %s: value map data is NULL", base ? base : "");
  gr_plot_chart_t *c = NULL;
  double ext[4];
  gr_status st = map_chart(data->x, data->nx, data->y, data->ny, opt, base, &c, ext, err);
  if (st != GR_OK)
    return st;
  const size_t n = data->nx * data->ny;
  double lo, hi;
  finite_range(data->value, n, &lo, &hi);
  if (!(hi > lo)) { /* one value or none: a key of unit width around it */
    const double mid = isfinite(lo) ? lo : 0;
    lo = mid - 0.5, hi = mid + 0.5;
  }
  uint32_t *argb = gr_calloc(n, sizeof *argb, err);
  if (!argb)
    st = GR_E_NOMEM;
  for (size_t i = 0; st == GR_OK && i < n; ++i)
    argb[i] = isfinite(data->value[i]) ? gr__colormap_argb((data->value[i] - lo) / (hi - lo)) : 0;
  const cells_t cells = {data->x, data->y, data->nx, data->ny, argb};
  if (st == GR_OK) {
    gr__chart_raster(c, cells_raster, &cells, ext[0], ext[1], ext[2], ext[3], 1);
    st = gr__chart_colorbar(c, lo, hi, GR_PLOT_LINEAR, 0, 1, data->value_label ? data->value_label : "", err);
  }
  if (st == GR_OK && data->zero_label && data->nx > 1 && data->ny > 1 && lo < 0 && hi > 0)
    st = add_contour(c, data->x, data->nx, data->y, data->ny, data->value, 0.0, 2.5, NULL, data->zero_label,
                     err);
  return finish_map(c, st, argb, base, err);
}
