/* State and value maps (issue 20): the marching-squares contours against an analytic field, the saddle
 * rule, and the figures' legends naming exactly the states present. With GR_PLOT_LOOK_DIR=/some/folder
 * the figures are kept there to be looked at. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "gearrotor/plot.h"
#include "plot_fixtures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The circle r = 1 as the level 1 of r^2 on a 0.1 grid: linear interpolation of r^2 along a cell edge
 * puts each crossing within h^2 / (8 r) of the circle (the quadratic's error over an interval of
 * length h), 1.25e-3 here; the polyline's length is 2 pi within the chord error of the same order. */
static void test_contour_circle(void **state) {
  (void)state;
  enum { NX = 41, NY = 31 };
  double x[NX], y[NY], v[NX * NY];
  for (int i = 0; i < NX; ++i)
    x[i] = -2.0 + 0.1 * i;
  for (int j = 0; j < NY; ++j)
    y[j] = -1.5 + 0.1 * j;
  for (int j = 0; j < NY; ++j)
    for (int i = 0; i < NX; ++i)
      v[j * NX + i] = x[i] * x[i] + y[j] * y[j];
  static double xy[4 * 2 * NX * NY];
  const size_t n = gr_plot_contour(x, NX, y, NY, v, 1.0, xy, 2 * (NX - 1) * (NY - 1));
  assert_true(n > 40);
  double length = 0, worst = 0;
  for (size_t k = 0; k < n; ++k) {
    for (int e = 0; e < 2; ++e)
      worst = fmax(worst, fabs(hypot(xy[4 * k + 2 * e], xy[4 * k + 2 * e + 1]) - 1.0));
    length += hypot(xy[4 * k + 2] - xy[4 * k], xy[4 * k + 3] - xy[4 * k + 1]);
  }
  if (!(worst < 1.25e-3))
    fail_msg("a crossing is %.3g off the circle", worst);
  if (!(fabs(length - 2 * 3.14159265358979323846) < 5e-3 * 2 * 3.14159265358979323846))
    fail_msg("contour length %.6f, circle %.6f", length, 2 * 3.14159265358979323846);
  /* a level outside the field, and a cell with a NaN corner, give no segment */
  assert_int_equal(gr_plot_contour(x, NX, y, NY, v, -1.0, xy, 100), 0);
  const double xs[2] = {0, 1}, ys[2] = {0, 1}, gap[4] = {0, 1, NAN, 2};
  assert_int_equal(gr_plot_contour(xs, 2, ys, 2, gap, 0.5, xy, 100), 0);
}

/* A saddle cell, corners (0,0), (1,0), (1,1), (0,1) = 1, 0, 1, 0: at level 0.4 the centre (mean 0.5)
 * is above, so the two low corners are cut off, one segment each, crossing each edge 0.4 from the
 * corner. At level 0.6 the centre is below and the two high corners are cut off alike. */
static void test_contour_saddle(void **state) {
  (void)state;
  const double x[2] = {0, 1}, y[2] = {0, 1};
  const double v[4] = {1, 0, 0, 1}; /* row-major [y][x]: (0,0) 1, (1,0) 0, (0,1) 0, (1,1) 1 */
  double xy[16];
  for (int pass = 0; pass < 2; ++pass) {
    const double level = pass ? 0.6 : 0.4;
    const size_t n = gr_plot_contour(x, 2, y, 2, v, level, xy, 4);
    assert_int_equal(n, 2);
    /* each segment cuts off one corner: both its ends are within 1 of that corner in the max norm, and
     * the corner's value is on the minority side (below at 0.4, above at 0.6) */
    for (size_t k = 0; k < n; ++k) {
      const double mx = 0.5 * (xy[4 * k] + xy[4 * k + 2]), my = 0.5 * (xy[4 * k + 1] + xy[4 * k + 3]);
      const int cx = mx > 0.5, cy = my > 0.5;
      const double corner = v[cy * 2 + cx];
      assert_true(pass ? corner > level : corner < level);
      for (int e = 0; e < 2; ++e) {
        const double ex = xy[4 * k + 2 * e], ey = xy[4 * k + 2 * e + 1];
        /* on an edge of the cell, at the interpolated crossing */
        const bool on_x_edge = fabs(ey - cy) < 1e-12, on_y_edge = fabs(ex - cx) < 1e-12;
        assert_true(on_x_edge || on_y_edge);
        const double along = on_x_edge ? fabs(ex - cx) : fabs(ey - cy);
        assert_true(fabs(along - 0.4) < 1e-12);
      }
    }
  }
}

static size_t svg_texts(const char *name, char *buf, size_t cap, const char **texts, size_t max) {
  char svg[1100];
  snprintf(svg, sizeof svg, "%s.svg", fx_path(name));
  static double x[512], y[512];
  return fx_svg_texts(svg, buf, cap, texts, x, y, max < 512 ? max : 512);
}

static bool has_text(const char *const *texts, size_t n, const char *want) {
  for (size_t i = 0; i < n; ++i)
    if (!strcmp(texts[i], want))
      return true;
  return false;
}

/* The legend lists the kinds present, period-2 and period-4 apart from period-1, and the crosses. */
static void test_state_map_legend(void **state) {
  (void)state;
  const double x[4] = {2000, 3000, 4000, 5000}, y[3] = {0, 5, 10};
  const int st[12] = {1, 1, 1, 1, 1, 1, 1, 3, 1, 1, -1, 2};
  const size_t period[12] = {1, 1, 1, 1, 1, 2, 4, 0, 1, 1, 0, 0};
  const double rms[12] = {1, 2, 3, 4, 2, 3, 4, 5, 3, 4, NAN, 6};
  const unsigned char apart[12] = {0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1};
  const gr_plot_state_map_t data = {.x = x,
                                    .y = y,
                                    .nx = 4,
                                    .ny = 3,
                                    .state = st,
                                    .period = period,
                                    .contour = rms,
                                    .contour_unit = "µm",
                                    .flag = apart,
                                    .flag_label = "teeth separate"};
  gr_plot_options_t o = gr_plot_options_default();
  o.x_label = "speed (rpm)";
  o.y_label = "TE (µm)";
  o.legend_outside = true;
  gr_error_t err;
  gr_error_init(&err);
  gr_status s = gr_plot_state_map(&data, &o, fx_path("state-map"), &err);
  if (s != GR_OK)
    fail_msg("%s", err.text);
  unsigned w = 0, h = 0;
  char png[1100];
  snprintf(png, sizeof png, "%s.png", fx_path("state-map"));
  assert_true(fx_png_size(png, &w, &h));
  assert_int_equal(w, 1600);
  static char buf[1 << 16];
  const char *texts[256];
  const size_t n = svg_texts("state-map", buf, sizeof buf, texts, 256);
  static const char *const present[] = {"period-1",       "period-2", "period-4",       "chaotic",
                                        "quasi-periodic", "failed",   "teeth separate", "RMS contours"};
  for (size_t i = 0; i < sizeof present / sizeof present[0]; ++i)
    if (!has_text(texts, n, present[i]))
      fail_msg("the legend lacks '%s'", present[i]);
  assert_false(has_text(texts, n, "undetermined"));
  assert_false(has_text(texts, n, "period-N, other"));
  /* A grid that is not ascending is refused, and no file is left. */
  const double bad_x[4] = {2000, 3000, 3000, 5000};
  gr_plot_state_map_t bad = data;
  bad.x = bad_x;
  assert_int_equal(gr_plot_state_map(&bad, &o, fx_path("bad-map"), &err), GR_E_INPUT);
  assert_int_equal(fx_count_files("bad-map"), 0);
}

/* The zero contour of lambda1 is drawn (and in the legend) only where lambda1 changes sign. */
static void test_value_map_zero(void **state) {
  (void)state;
  const double x[3] = {1, 2, 3}, y[2] = {0, 1};
  const double crossing[6] = {-1, -0.5, 0.5, -1, 0.2, 1}, negative[6] = {-1, -2, -3, -1, -2, -3};
  gr_plot_options_t o = gr_plot_options_default();
  o.legend_outside = true;
  gr_error_t err;
  gr_error_init(&err);
  static char buf[1 << 16];
  const char *texts[256];
  for (int pass = 0; pass < 2; ++pass) {
    const gr_plot_value_map_t data = {.x = x,
                                      .y = y,
                                      .nx = 3,
                                      .ny = 2,
                                      .value = pass ? negative : crossing,
                                      .value_label = "lambda1 (1/s)",
                                      .zero_label = "lambda1 = 0"};
    const char *name = pass ? "value-negative" : "value-crossing";
    if (gr_plot_value_map(&data, &o, fx_path(name), &err) != GR_OK)
      fail_msg("%s", err.text);
    const size_t n = svg_texts(name, buf, sizeof buf, texts, 256);
    assert_true(has_text(texts, n, "lambda1 (1/s)"));
    assert_int_equal(has_text(texts, n, "lambda1 = 0"), !pass);
  }
}

static int teardown(void **state) {
  (void)state;
  fx_cleanup();
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_contour_circle),
      cmocka_unit_test(test_contour_saddle),
      cmocka_unit_test(test_state_map_legend),
      cmocka_unit_test(test_value_map_zero),
  };
  return cmocka_run_group_tests(tests, NULL, teardown);
}
