/* Rasters painted as images: the bifurcation density (points binned into the device pixel grid) and the
 * waterfall (speed x frequency, colour = dB). A million points cost a pass over an array, not a
 * million vector shapes in the SVG. */
#include "plot_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

size_t gr_plot_density_bin(const double *x, const double *y, size_t n, double x0, double x1, double y0,
                           double y1, size_t nx, size_t ny, unsigned *counts) {
  if (!x || !y || !counts || nx == 0 || ny == 0 || !(x1 > x0) || !(y1 > y0) || !isfinite(x1 - x0) ||
      !isfinite(y1 - y0))
    return 0;
  const double sx = (double)nx / (x1 - x0), sy = (double)ny / (y1 - y0);
  size_t binned = 0;
  for (size_t i = 0; i < n; i++) {
    /* v counts rows from the bottom so that bins are half-open [y0 + j dy, y0 + (j + 1) dy) like x */
    const double u = (x[i] - x0) * sx, v = (y[i] - y0) * sy;
    /* the comparisons are false for NaN, so non-finite points drop out here */
    if (!(u >= 0 && u <= (double)nx && v >= 0 && v <= (double)ny))
      continue;
    size_t col = (size_t)u, up = (size_t)v;
    if (col >= nx)
      col = nx - 1;
    if (up >= ny)
      up = ny - 1;
    counts[(ny - 1 - up) * nx + col]++;
    binned++;
  }
  return binned;
}

static int cmp_size(const void *a, const void *b) {
  const size_t x = *(const size_t *)a, y = *(const size_t *)b;
  return (x > y) - (x < y);
}

static void copy_column(unsigned *counts, size_t nx, size_t ny, size_t from, size_t to) {
  for (size_t r = 0; r < ny; r++)
    counts[r * nx + to] = counts[r * nx + from];
}

void gr__density_spread(unsigned *counts, size_t nx, size_t ny) {
  size_t *occ = malloc(nx * sizeof *occ);
  size_t *gaps = malloc(nx * sizeof *gaps);
  if (!occ || !gaps) { /* spreading is cosmetic: without memory the raster is drawn unspread */
    free(occ);
    free(gaps);
    return;
  }
  size_t n_occ = 0;
  for (size_t c = 0; c < nx; c++) {
    int any = 0;
    for (size_t r = 0; r < ny && !any; r++)
      any = counts[r * nx + c] != 0;
    if (any)
      occ[n_occ++] = c;
  }
  if (n_occ >= 2) {
    for (size_t i = 0; i + 1 < n_occ; i++)
      gaps[i] = occ[i + 1] - occ[i];
    qsort(gaps, n_occ - 1, sizeof *gaps, cmp_size);
    const size_t median = gaps[(n_occ - 1) / 2];
    if (median > 1) {
      for (size_t i = 0; i + 1 < n_occ; i++) {
        const size_t a = occ[i], b = occ[i + 1];
        if (b - a > 4 * median)
          continue;
        const size_t mid = a + (b - a) / 2;
        for (size_t c = a + 1; c < b; c++)
          copy_column(counts, nx, ny, c <= mid ? a : b, c);
      }
      const size_t half = median / 2;
      for (size_t k = 1; k <= half && occ[0] >= k; k++)
        copy_column(counts, nx, ny, occ[0], occ[0] - k);
      for (size_t k = 1; k <= half && occ[n_occ - 1] + k < nx; k++)
        copy_column(counts, nx, ny, occ[n_occ - 1], occ[n_occ - 1] + k);
    }
  }
  /* one device row down: a branch reads as a 1 px line at report size, not a hairline */
  for (size_t r = ny; r-- > 1;)
    for (size_t c = 0; c < nx; c++)
      if (counts[(r - 1) * nx + c] > counts[r * nx + c])
        counts[r * nx + c] = counts[(r - 1) * nx + c];
  free(occ);
  free(gaps);
}

static void put_pixel(unsigned char *data, int stride, int x, int y, uint32_t argb) {
  memcpy(data + (size_t)y * (size_t)stride + 4 * (size_t)x, &argb, 4);
}

gr_status gr__bifurcation_raster(const void *ctx, const gr__axis_t *ax, const gr__axis_t *ay, int w, int h,
                                 unsigned char *data, int stride, double *colorbar_hi, gr_error_t *err) {
  const gr_plot_bifurcation_t *b = ctx;
  const size_t nx = (size_t)w, ny = (size_t)h;
  unsigned *counts = gr_calloc(nx * ny, sizeof *counts, err);
  if (!counts)
    return GR_E_NOMEM;
  gr_plot_density_bin(b->x, b->y, b->n, ax->lo, ax->hi, ay->lo, ay->hi, nx, ny, counts);
  gr__density_spread(counts, nx, ny);
  unsigned max = 0;
  for (size_t i = 0; i < nx * ny; i++)
    max = counts[i] > max ? counts[i] : max;
  /* the key runs from 1 to at least 10 so a sparse cloud is not painted as "dense" */
  const double hi = max > 10 ? (double)max : 10.0, lhi = log(hi);
  uint32_t lut[256];
  for (int k = 0; k < 256; k++)
    lut[k] =
        gr__colormap_argb(GR__DENSITY_T_SPARSE + (GR__DENSITY_T_DENSE - GR__DENSITY_T_SPARSE) * k / 255.0);
  /* The colour of each count below LEVELS_CACHED, worked out once: most pixels hold small counts. */
  enum { LEVELS_CACHED = 4096 };
  uint32_t by_count[LEVELS_CACHED];
  by_count[0] = 0u;
  for (unsigned c = 1; c < LEVELS_CACHED; c++)
    by_count[c] = lut[(int)lround(255.0 * fmin(1.0, log((double)c) / lhi))];
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      const unsigned c = counts[(size_t)y * nx + (size_t)x];
      const uint32_t v = c < LEVELS_CACHED ? by_count[c] : lut[(int)lround(255.0 * log((double)c) / lhi)];
      put_pixel(data, stride, x, y, v);
    }
  free(counts);
  *colorbar_hi = hi;
  return GR_OK;
}

/* Inverse of gr__map on a linear axis: the data value at pixel position p of [p0, p1]. */
static double unmap(const gr__axis_t *a, double p, double p0, double p1) {
  return a->lo + (p - p0) / (p1 - p0) * (a->hi - a->lo);
}

/* Index of the spectrum whose speed cell (half-way to each neighbour; half a gap beyond the ends)
 * holds speed s, or -1. */
static long speed_cell(const gr_plot_waterfall_t *wf, double s) {
  const size_t n = wf->n_speed;
  if (n == 1)
    return 0;
  size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const size_t m = (lo + hi) / 2;
    if (wf->speed[m] <= s)
      lo = m;
    else
      hi = m;
  }
  long k = s - wf->speed[lo] <= wf->speed[hi] - s ? (long)lo : (long)hi;
  if (s < wf->speed[0] - 0.5 * (wf->speed[1] - wf->speed[0]) ||
      s > wf->speed[n - 1] + 0.5 * (wf->speed[n - 1] - wf->speed[n - 2]))
    k = -1;
  return k;
}

/* One spectrum resampled onto the pixel rows, peak-preserving: the largest amplitude of the bins in a
 * row, or linear interpolation where bins are wider than rows. NaN = nothing to show. */
static void spectrum_rows(const gr_plot_waterfall_t *wf, const double *amp, const gr__axis_t *ay, int h,
                          double *rows) {
  const double *f = wf->frequency;
  const size_t nf = wf->n_freq;
  size_t j = 0;
  for (int r = h - 1; r >= 0; r--) {
    const double f_lo = unmap(ay, r + 1, h, 0), f_hi = unmap(ay, r, h, 0), f_mid = 0.5 * (f_lo + f_hi);
    while (j < nf && f[j] < f_lo)
      j++;
    double best = NAN;
    for (size_t k = j; k < nf && f[k] < f_hi; k++)
      if (isfinite(amp[k]) && !(best >= amp[k]))
        best = amp[k];
    if (isnan(best) && j > 0 && j < nf && f[j] > f[j - 1]) {
      const double u = (f_mid - f[j - 1]) / (f[j] - f[j - 1]);
      best = (1 - u) * amp[j - 1] + u * amp[j];
    }
    rows[r] = best;
  }
}

gr_status gr__waterfall_raster(const void *ctx, const gr__axis_t *ax, const gr__axis_t *ay, int w, int h,
                               unsigned char *data, int stride, double *colorbar_hi, gr_error_t *err) {
  const gr__waterfall_ctx_t *c = ctx;
  const gr_plot_waterfall_t *wf = c->data;
  (void)colorbar_hi;
  double *rows = gr_calloc((size_t)h, sizeof *rows, err);
  uint32_t *column = gr_calloc((size_t)h, sizeof *column, err);
  if (!rows || !column) {
    free(rows);
    free(column);
    return GR_E_NOMEM;
  }
  uint32_t lut[256];
  for (int k = 0; k < 256; k++)
    lut[k] = gr__colormap_argb(k / 255.0);
  /* A speed cell spans many pixel columns (all of them for one speed): its colours are worked out once,
   * where the cell starts, and copied to the rest. */
  long current = -2;
  for (int x = 0; x < w; x++) {
    const long k = speed_cell(wf, unmap(ax, x + 0.5, 0, w));
    if (k != current) {
      if (k >= 0)
        spectrum_rows(wf, wf->amplitude + (size_t)k * wf->n_freq, ay, h, rows);
      for (int y = 0; y < h; y++) {
        uint32_t v = 0;
        if (k >= 0 && !isnan(rows[y])) {
          const double db = rows[y] > 0 ? 20.0 * log10(rows[y] / c->max_amplitude) : -INFINITY;
          const double t = fmin(1, fmax(0, (db + c->range_db) / c->range_db));
          v = lut[(int)lround(255.0 * t)];
        }
        column[y] = v;
      }
      current = k;
    }
    for (int y = 0; y < h; y++)
      put_pixel(data, stride, x, y, column[y]);
  }
  free(rows);
  free(column);
  return GR_OK;
}
