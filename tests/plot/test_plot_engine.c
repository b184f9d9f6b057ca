/* The plot engine's building blocks: nice ticks, tick labels, density binning and spreading, the colour
 * map and palette, greedy label placement and the equal-aspect layout. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "gearrotor/plot.h"
#include "plot_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void expect_ticks(const double *got, size_t n, const double *want, size_t n_want) {
  assert_int_equal(n, n_want);
  for (size_t i = 0; i < n; i++)
    if (got[i] != want[i]) /* exact: ticks are decimal values computed to the nearest double */
      fail_msg("tick %zu: got %.17g, want %.17g", i, got[i], want[i]);
}

static void test_ticks_linear(void **state) {
  (void)state;
  double t[64];
  const double a[] = {0, 1, 2, 3, 4, 5, 6, 7};
  expect_ticks(t, gr_plot_nice_ticks(0, 7.3, 8, GR_PLOT_LINEAR, t, NULL, 64), a, 8);
  const double b[] = {0, 2, 4, 6};
  expect_ticks(t, gr_plot_nice_ticks(0, 7.3, 5, GR_PLOT_LINEAR, t, NULL, 64), b, 4);
  const double c[] = {2000, 3000, 4000, 5000, 6000, 7000, 8000};
  expect_ticks(t, gr_plot_nice_ticks(2000, 8000, 8, GR_PLOT_LINEAR, t, NULL, 64), c, 7);
  const double c2[] = {2000, 4000, 6000, 8000};
  expect_ticks(t, gr_plot_nice_ticks(2000, 8000, 5, GR_PLOT_LINEAR, t, NULL, 64), c2, 4);
  const double d[] = {-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3};
  expect_ticks(t, gr_plot_nice_ticks(-0.35, 0.35, 8, GR_PLOT_LINEAR, t, NULL, 64), d, 7);
  const double e[] = {1.2e-6, 1.4e-6, 1.6e-6, 1.8e-6};
  expect_ticks(t, gr_plot_nice_ticks(1.13e-6, 1.85e-6, 5, GR_PLOT_LINEAR, t, NULL, 64), e, 4);
  /* bad ranges give no ticks instead of looping */
  assert_int_equal(gr_plot_nice_ticks(1, 1, 5, GR_PLOT_LINEAR, t, NULL, 64), 0);
  assert_int_equal(gr_plot_nice_ticks(NAN, 1, 5, GR_PLOT_LINEAR, t, NULL, 64), 0);
  assert_int_equal(gr_plot_nice_ticks(0, 1, 5, GR_PLOT_LOG, t, NULL, 64), 0);
}

static void test_ticks_log(void **state) {
  (void)state;
  double t[64];
  int minor[64];
  const size_t n = gr_plot_nice_ticks(1e-3, 3e-1, 0, GR_PLOT_LOG, t, minor, 64);
  const double want[] = {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3, 8e-3, 9e-3, 1e-2, 2e-2,
                         3e-2, 4e-2, 5e-2, 6e-2, 7e-2, 8e-2, 9e-2, 1e-1, 2e-1, 3e-1};
  expect_ticks(t, n, want, sizeof want / sizeof want[0]);
  for (size_t i = 0; i < n; i++)
    assert_int_equal(minor[i], !(i == 0 || i == 9 || i == 18)); /* majors at the decades */
  /* less than two decades: every tick is labelled (major) */
  const size_t m = gr_plot_nice_ticks(2, 50, 0, GR_PLOT_LOG, t, minor, 64);
  const double w2[] = {2, 3, 4, 5, 6, 7, 8, 9, 10, 20, 30, 40, 50};
  expect_ticks(t, m, w2, sizeof w2 / sizeof w2[0]);
  for (size_t i = 0; i < m; i++)
    assert_int_equal(minor[i], 0);
}

static void test_tick_labels(void **state) {
  (void)state;
  char b[80];
  gr__tick_label(-2, 1, 0, GR_PLOT_LINEAR, 0, b, sizeof b);
  assert_string_equal(b, "\xe2\x88\x92"
                         "2"); /* U+2212, not a hyphen */
  gr__tick_label(0.5, 0.1, 0, GR_PLOT_LINEAR, 0, b, sizeof b);
  assert_string_equal(b, "0.5");
  gr__tick_label(2000, 500, 0, GR_PLOT_LINEAR, 0, b, sizeof b);
  assert_string_equal(b, "2000");
  gr__tick_label(-1e-17, 0.2, 0, GR_PLOT_LINEAR, 0, b, sizeof b);
  assert_string_equal(b, "0.0");
  gr__tick_label(1e-3, 0, 0, GR_PLOT_LOG, 0, b, sizeof b);
  assert_string_equal(b, "10<sup>\xe2\x88\x92"
                         "3</sup>");
  gr__tick_label(20, 0, 0, GR_PLOT_LOG, 1, b, sizeof b);
  assert_string_equal(b, "20");
  /* large values: a common power of ten (engineering) is factored out */
  assert_int_equal(gr__tick_exponent(0, 2.5e5), 3);
  assert_int_equal(gr__tick_exponent(0, 8000), 0);
  assert_int_equal(gr__tick_exponent(-3e-5, 3e-5), -6);
  gr__tick_label(250000, 50000, 3, GR_PLOT_LINEAR, 0, b, sizeof b);
  assert_string_equal(b, "250");
}

static void test_density_bin(void **state) {
  (void)state;
  /* 4 x 2 grid over [0, 4) x [0, 2): row 0 is the top (y in [1, 2]) */
  const double x[] = {0.5, 0.5, 3.5, 4.0, 1.2, 2.9, NAN, 1.0, -0.1, 2.0, INFINITY, 1.5};
  const double y[] = {0.5, 1.5, 0.2, 2.0, 1.0, 0.0, 1.0, NAN, 1.0, 2.1, 1.0, 0.99};
  unsigned counts[8] = {0};
  const size_t binned = gr_plot_density_bin(x, y, 12, 0, 4, 0, 2, 4, 2, counts);
  /* (0.5,0.5) -> r1 c0; (0.5,1.5) -> r0 c0; (3.5,0.2) -> r1 c3; (4,2) edges -> r0 c3;
   * (1.2,1.0) -> r0 c1 (y = 1 is the lower edge of the top row); (2.9,0) -> r1 c2; (1.5,0.99) -> r1 c1;
   * NaN, inf and outside points are dropped */
  const unsigned want[8] = {1, 1, 0, 1, 1, 1, 1, 1};
  assert_int_equal(binned, 7);
  assert_memory_equal(counts, want, sizeof want);
  /* counts accumulate across calls */
  gr_plot_density_bin(x, y, 1, 0, 4, 0, 2, 4, 2, counts);
  assert_int_equal(counts[4], 2);
  /* a degenerate grid bins nothing */
  assert_int_equal(gr_plot_density_bin(x, y, 12, 0, 0, 0, 2, 4, 2, counts), 0);
}

static void test_density_spread(void **state) {
  (void)state;
  /* 13 columns x 3 rows; occupied columns 2, 6, 10 (median gap 4): each spreads half-way to its
   * neighbours and half a gap beyond the ends; each count also reaches one row down. */
  unsigned c[3 * 13] = {0};
  c[0 * 13 + 2] = 5;
  c[0 * 13 + 6] = 7;
  c[1 * 13 + 10] = 3;
  gr__density_spread(c, 13, 3);
  const unsigned row0[13] = {5, 5, 5, 5, 5, 7, 7, 7, 7, 0, 0, 0, 0};
  const unsigned row1[13] = {5, 5, 5, 5, 5, 7, 7, 7, 7, 3, 3, 3, 3};
  const unsigned row2[13] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 3, 3, 3, 3};
  assert_memory_equal(c, row0, sizeof row0);
  assert_memory_equal(c + 13, row1, sizeof row1);
  assert_memory_equal(c + 26, row2, sizeof row2);
}

static double luminance(const double rgb[3]) {
  double l = 0;
  const double k[3] = {0.2126, 0.7152, 0.0722};
  for (int c = 0; c < 3; c++) {
    const double v = rgb[c] <= 0.04045 ? rgb[c] / 12.92 : pow((rgb[c] + 0.055) / 1.055, 2.4);
    l += k[c] * v;
  }
  return l;
}

static void test_colormap_palette(void **state) {
  (void)state;
  double rgb[3];
  gr_plot_colormap(0, rgb);
  assert_int_equal(lround(rgb[0] * 255), 0x44);
  assert_int_equal(lround(rgb[1] * 255), 0x01);
  assert_int_equal(lround(rgb[2] * 255), 0x54);
  gr_plot_colormap(1, rgb);
  assert_int_equal(lround(rgb[0] * 255), 0xfd);
  assert_int_equal(lround(rgb[1] * 255), 0xe7);
  assert_int_equal(lround(rgb[2] * 255), 0x25);
  gr_plot_colormap(NAN, rgb); /* clamped, not garbage */
  assert_int_equal(lround(rgb[0] * 255), 0x44);
  /* greyscale-monotonic: luminance strictly rises along the map */
  double prev = -1;
  for (int i = 0; i <= 200; i++) {
    gr_plot_colormap(i / 200.0, rgb);
    const double l = luminance(rgb);
    assert_true(l > prev);
    prev = l;
  }
  gr_plot_palette(0, rgb); /* Okabe-Ito blue */
  assert_int_equal(lround(rgb[0] * 255), 0);
  assert_int_equal(lround(rgb[1] * 255), 114);
  assert_int_equal(lround(rgb[2] * 255), 178);
  double again[3];
  gr_plot_palette(8, again);
  assert_memory_equal(rgb, again, sizeof rgb);
  /* band shades get darker from periodic to chaotic (they stay ordered in greyscale) */
  double p[3], q[3], c[3];
  gr__band_rgb(GR_PLOT_STATE_PERIODIC, 0, p);
  gr__band_rgb(GR_PLOT_STATE_QUASI_PERIODIC, 0, q);
  gr__band_rgb(GR_PLOT_STATE_CHAOTIC, 0, c);
  assert_true(luminance(p) > luminance(q));
  assert_true(luminance(q) > luminance(c));
}

/* Six labels anchored at one point: all placed inside the axes without overlapping one another. */
static void test_label_placement(void **state) {
  (void)state;
  gr__draw_t d;
  memset(&d, 0, sizeof d);
  d.plot = (gr__rect_t){50, 20, 750, 450};
  gr__rect_t boxes[6];
  for (int i = 0; i < 6; i++) {
    assert_int_equal(gr__place(&d, 400, 200, 60, 14, GR__PLACE_ABOVE, &boxes[i]), 1);
    gr__take(&d, boxes[i]);
  }
  for (int i = 0; i < 6; i++) {
    assert_true(boxes[i].x0 >= d.plot.x0 && boxes[i].x1 <= d.plot.x1);
    assert_true(boxes[i].y0 >= d.plot.y0 && boxes[i].y1 <= d.plot.y1);
    for (int j = 0; j < i; j++)
      assert_false(gr__rect_overlap(&boxes[i], &boxes[j]));
  }
  /* the first label goes right above the anchor, centred */
  assert_true(fabs(0.5 * (boxes[0].x0 + boxes[0].x1) - 400) < 1e-9);
  assert_true(boxes[0].y1 <= 200);
  /* near the top edge the label moves below or beside the anchor instead of leaving the axes */
  gr__rect_t b;
  assert_int_equal(gr__place(&d, 100, 22, 60, 14, GR__PLACE_ABOVE, &b), 1);
  assert_true(b.y0 >= d.plot.y0);
  free(d.taken);
}

/* Orbit layout: after rendering, one data unit spans the same pixels on both axes. */
static void test_equal_aspect(void **state) {
  (void)state;
  const double x[4] = {-1, 1, 1, -1}, y[4] = {-0.2, -0.2, 0.2, 0.2};
  gr_plot_options_t o = gr_plot_options_default();
  o.width = 500;
  o.height = 500;
  gr_plot_chart_t *c;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_plot_chart_create(&o, &c, &err), GR_OK);
  gr_plot_chart_equal_aspect(c);
  gr_plot_series_t s = {x, y, 4, NULL, GR_PLOT_DRAW_LINE, 0, 0, 0, 0, 0};
  assert_int_equal(gr_plot_chart_add_series(c, &s, &err), GR_OK);
  cairo_surface_t *surf = cairo_recording_surface_create(CAIRO_CONTENT_COLOR, NULL);
  cairo_t *cr = cairo_create(surf);
  assert_int_equal(gr__chart_render(c, cr, &err), GR_OK);
  const double ux = (c->axis[0].hi - c->axis[0].lo) / (c->last_plot.x1 - c->last_plot.x0);
  const double uy = (c->axis[1].hi - c->axis[1].lo) / (c->last_plot.y1 - c->last_plot.y0);
  assert_true(fabs(ux / uy - 1) < 1e-9);
  assert_true(c->axis[0].lo <= -1 && c->axis[0].hi >= 1); /* the data still fit */
  assert_true(c->axis[1].lo <= -0.2 && c->axis[1].hi >= 0.2);
  /* the text layer records what was drawn */
  assert_true(c->n_texts > 4);
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  gr_plot_chart_free(c);
  gr_plot_chart_free(NULL); /* destructors accept NULL */
}

/* Automatic ranges: a non-negative series keeps 0 at the axis; padding elsewhere; tight x axes. */
static void test_auto_range(void **state) {
  (void)state;
  const double x[3] = {0, 5, 10}, y[3] = {0.1, 4, 2};
  gr_plot_options_t o = gr_plot_options_default();
  gr_plot_chart_t *c;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_plot_chart_create(&o, &c, &err), GR_OK);
  gr_plot_series_t s = {x, y, 3, NULL, 0, -1, 0, 0, 0, 0};
  assert_int_equal(gr_plot_chart_add_series(c, &s, &err), GR_OK);
  gr__chart_tight(c, GR_PLOT_AXIS_X);
  gr__resolve_ranges(c);
  assert_true(c->axis[0].lo == 0 && c->axis[0].hi == 10);
  assert_true(c->axis[1].lo == 0);
  assert_true(c->axis[1].hi > 4 && c->axis[1].hi < 4.5);
  assert_int_equal(gr_plot_chart_axis(c, GR_PLOT_AXIS_Y, GR_PLOT_LOG, -1, 10, &err), GR_E_INPUT);
  gr_plot_chart_free(c);
}

typedef struct {
  const unsigned char *data;
  unsigned long n, at;
} mem_reader_t;

static cairo_status_t mem_read(void *closure, unsigned char *out, unsigned int length) {
  mem_reader_t *r = closure;
  if (r->at + length > r->n)
    return CAIRO_STATUS_READ_ERROR;
  memcpy(out, r->data + r->at, length);
  r->at += length;
  return CAIRO_STATUS_SUCCESS;
}

/* The PNG attached for cairo's SVG surface decodes to the raster it was made from: transparent,
 * opaque and (within the rounding of premultiplied alpha) half-transparent pixels, at full size. */
static void test_attached_png_round_trip(void **state) {
  (void)state;
  const int w = 37, h = 5;
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  unsigned char *px = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t v;
      switch ((x + y) % 3) {
      case 0:
        v = 0u;
        break;
      case 1:
        v = 0xff000000u | (uint32_t)(x * 7) << 16 | (uint32_t)(y * 50) << 8 | 0x40u;
        break;
      default:
        v = 0x80000000u | 0x40u << 16 | 0x20u << 8 | 0x10u; /* premultiplied: a = 128 */
      }
      memcpy(px + (size_t)y * (size_t)stride + 4 * (size_t)x, &v, 4);
    }
  cairo_surface_mark_dirty(img);
  gr__attach_png(img);
  const unsigned char *png = NULL;
  unsigned long n = 0;
  cairo_surface_get_mime_data(img, CAIRO_MIME_TYPE_PNG, &png, &n);
  assert_non_null(png);
  assert_memory_equal(png, "\x89PNG", 4);
  mem_reader_t r = {png, n, 0};
  cairo_surface_t *back = cairo_image_surface_create_from_png_stream(mem_read, &r);
  assert_int_equal(cairo_surface_status(back), CAIRO_STATUS_SUCCESS);
  assert_int_equal(r.at, n);
  assert_int_equal(cairo_image_surface_get_width(back), w);
  assert_int_equal(cairo_image_surface_get_height(back), h);
  assert_int_equal(cairo_image_surface_get_format(back), CAIRO_FORMAT_ARGB32);
  const unsigned char *bx = cairo_image_surface_get_data(back);
  const int bstride = cairo_image_surface_get_stride(back);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t a, b;
      memcpy(&a, px + (size_t)y * (size_t)stride + 4 * (size_t)x, 4);
      memcpy(&b, bx + (size_t)y * (size_t)bstride + 4 * (size_t)x, 4);
      for (int k = 0; k < 32; k += 8) {
        const int ca = (int)(a >> k & 0xffu), cb = (int)(b >> k & 0xffu);
        assert_true(abs(ca - cb) <= ((a >> 24) == 0x80u ? 1 : 0));
      }
    }
  /* attached once: a second call keeps the first encoding */
  gr__attach_png(img);
  const unsigned char *again = NULL;
  cairo_surface_get_mime_data(img, CAIRO_MIME_TYPE_PNG, &again, &n);
  assert_ptr_equal(again, png);
  cairo_surface_destroy(back);
  cairo_surface_destroy(img);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ticks_linear),    cmocka_unit_test(test_ticks_log),
      cmocka_unit_test(test_tick_labels),     cmocka_unit_test(test_density_bin),
      cmocka_unit_test(test_density_spread),  cmocka_unit_test(test_colormap_palette),
      cmocka_unit_test(test_label_placement), cmocka_unit_test(test_equal_aspect),
      cmocka_unit_test(test_auto_range),      cmocka_unit_test(test_attached_png_round_trip),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
