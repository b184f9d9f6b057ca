/* Frames from the OSMesa renderer: the golden image of a small scene, sRGB encoding, row order,
 * the overlay and PNG round trips, and the first-use load of libOSMesa when it fails.
 *
 * The golden image is tests/render/golden/small_iso.png. After an intended change of the picture,
 * regenerate it with
 *   GR_UPDATE_GOLDEN=1 ctest --test-dir BUILD -R test_render_frame
 * and look at it before committing. llvmpipe's rasterisation may differ slightly between Mesa versions
 * and CPUs (antialiased edges, rounding of the lighting), so the comparison has a tolerance: mean
 * absolute channel difference below 1.5 levels and fewer than 1.5 % of the pixels off by more than 24. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "backend.h"
#include "gearrotor/config.h"
#include "gearrotor/render.h"
#include "small_scene.h"

enum { W = 160, H = 120 };

typedef struct {
  gr_study_t study;
  gr_model_t model;
  gr_render_scene_t *scene;
  gr_renderer_t *renderer;
  double *x;
} fixture_t;

static int setup(void **state) {
  fixture_t *f = calloc(1, sizeof *f);
  gr_error_t err;
  gr_error_init(&err);
  if (gr_config_load_string(SMALL_STUDY, sizeof SMALL_STUDY - 1, "small.yaml", &f->study, &err) != GR_OK ||
      gr_study_build_model(&f->study, &f->model, &err) != GR_OK ||
      gr_render_scene_build(&f->study.system, &f->model, NULL, &f->scene, &err) != GR_OK ||
      gr_renderer_create(W, H, &f->renderer, &err) != GR_OK) {
    fprintf(stderr, "%s\n", err.text);
    return -1;
  }
  /* A first bending shape in x with its slopes, plus a twist growing along the shaft. */
  f->x = calloc(f->model.n_dof, sizeof *f->x);
  const double L = 0.12;
  for (size_t n = 0; n < f->model.n_nodes; ++n) {
    const double z = f->model.nodes[n].position;
    f->x[6 * n + 0] = 1e-4 * sin(GR_PI * z / L);
    f->x[6 * n + 4] = 1e-4 * GR_PI / L * cos(GR_PI * z / L);
    f->x[6 * n + 5] = 2e-3 * z / L;
  }
  *state = f;
  return 0;
}

static int teardown(void **state) {
  fixture_t *f = *state;
  free(f->x);
  gr_renderer_free(f->renderer);
  gr_render_scene_free(f->scene);
  gr_model_free(&f->model);
  gr_study_free(&f->study);
  free(f);
  return 0;
}

static unsigned char *draw(fixture_t *f, const double *x, const gr_render_frame_options_t *o) {
  unsigned char *rgba = malloc((size_t)W * H * 4);
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_renderer_draw(f->renderer, f->scene, x, o, rgba, &err);
  if (st != GR_OK)
    fprintf(stderr, "%s\n", err.text);
  assert_int_equal(st, GR_OK);
  return rgba;
}

/* A pixel that is not the background #f3f4f6 (viridis yellow is close to it in red alone). */
static bool is_part(const unsigned char *p) {
  return abs(p[0] - 0xf3) + abs(p[1] - 0xf4) + abs(p[2] - 0xf6) > 36;
}

static void test_golden_image(void **state) {
  fixture_t *f = *state;
  const gr_render_frame_options_t o = {.view = GR_VIEW_ISO, .scale = 80, .no_overlay = true};
  unsigned char *rgba = draw(f, f->x, &o);
  const char *golden = GR_TEST_DATA "/golden/small_iso.png";
  const char *update = getenv("GR_UPDATE_GOLDEN");
  gr_error_t err;
  gr_error_init(&err);
  if (update && strcmp(update, "1") == 0) {
    assert_int_equal(gr_render_write_png(golden, W, H, rgba, &err), GR_OK);
    fprintf(stderr, "golden image rewritten: %s\n", golden);
    free(rgba);
    return;
  }
  int gw = 0, gh = 0;
  unsigned char *ref = NULL;
  if (gr_render_read_png(golden, &gw, &gh, &ref, &err) != GR_OK)
    fail_msg("%s (regenerate with GR_UPDATE_GOLDEN=1)", err.text);
  assert_int_equal(gw, W);
  assert_int_equal(gh, H);
  double sum = 0;
  size_t bad = 0;
  for (size_t i = 0; i < (size_t)W * H; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = abs((int)rgba[4 * i + c] - (int)ref[4 * i + c]);
      sum += d;
      worst = d > worst ? d : worst;
    }
    bad += worst > 24;
  }
  const double mean = sum / (3.0 * W * H), bad_fraction = (double)bad / (W * H);
  if (mean > 1.5 || bad_fraction > 0.015) {
    gr_render_write_png("small_iso_actual.png", W, H, rgba, &err);
    fail_msg("frame differs from %s: mean |diff| %.2f levels, %.2f %% of pixels off by > 24 "
             "(written small_iso_actual.png)",
             golden, mean, 100 * bad_fraction);
  }
  /* The picture is not blank: a good share of it is the part, not the background. */
  size_t part = 0;
  for (size_t i = 0; i < (size_t)W * H; ++i)
    part += is_part(rgba + 4 * i);
  assert_true(part > (size_t)W * H / 20);
  free(ref);
  free(rgba);
}

/* The background is cleared in linear light and encoded to sRGB once: the pixel is the #f3f4f6 it was
 * meant to be (encoded twice it would be about 250, never encoded about 228). */
static void test_srgb_encoded_once(void **state) {
  fixture_t *f = *state;
  const gr_render_frame_options_t o = {.view = GR_VIEW_ISO, .scale = 0, .no_overlay = true};
  unsigned char *rgba = draw(f, f->x, &o);
  const unsigned char *corner = rgba + 4 * (2 * W + 2);
  assert_true(abs(corner[0] - 0xf3) <= 1);
  assert_true(abs(corner[1] - 0xf4) <= 1);
  assert_true(abs(corner[2] - 0xf6) <= 1);
  assert_int_equal(corner[3], 255);
  free(rgba);
}

/* Centroid row of the pixels that are not background. */
static double centroid_row(const unsigned char *rgba) {
  double sum = 0, count = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (is_part(rgba + 4 * (y * W + x))) {
        sum += y;
        count += 1;
      }
  return count > 0 ? sum / count : -1;
}

/* Frames are top-down: in the front view x points up, so moving the shaft along +x moves the picture
 * towards row 0. */
static void test_rows_top_down(void **state) {
  fixture_t *f = *state;
  double *x = calloc(f->model.n_dof, sizeof *x);
  gr_render_frame_options_t o = {.view = GR_VIEW_FRONT, .scale = 0, .no_overlay = true, .no_ghost = true};
  unsigned char *still = draw(f, x, &o);
  for (size_t n = 0; n < f->model.n_nodes; ++n)
    x[6 * n] = 1e-3;
  o.scale = 10; /* 10 mm up, within the camera's margin */
  o.color_max = 1e-3;
  unsigned char *moved = draw(f, x, &o);
  assert_true(centroid_row(still) > 0);
  assert_true(centroid_row(moved) < centroid_row(still) - 3);
  free(x);
  free(still);
  free(moved);
}

/* The overlay changes the title band where a title is given and the legend shows viridis from bottom
 * to top; the 3D picture elsewhere is the same. */
static void test_overlay(void **state) {
  fixture_t *f = *state;
  gr_error_t err;
  gr_error_init(&err);
  gr_renderer_t *big = NULL;
  assert_int_equal(gr_renderer_create(480, 270, &big, &err), GR_OK);
  const size_t n = (size_t)480 * 270 * 4;
  unsigned char *plain = malloc(n), *titled = malloc(n);
  gr_render_frame_options_t o = {.view = GR_VIEW_ISO, .scale = 80};
  assert_int_equal(gr_renderer_draw(big, f->scene, f->x, &o, plain, &err), GR_OK);
  o.title = "Mode 3  WWWWWWWW";
  o.caption = "123.4 Hz, forward whirl";
  assert_int_equal(gr_renderer_draw(big, f->scene, f->x, &o, titled, &err), GR_OK);
  size_t title_changed = 0, elsewhere_changed = 0;
  for (int y = 0; y < 270; ++y)
    for (int x = 0; x < 480; ++x) {
      const size_t i = 4 * ((size_t)y * 480 + x);
      const bool diff = memcmp(plain + i, titled + i, 4) != 0;
      if (y < 40 && x < 300)
        title_changed += diff;
      else if (y > 60)
        elsewhere_changed += diff;
    }
  assert_true(title_changed > 100);
  assert_int_equal(elsewhere_changed, 0);
  /* Legend bar: x from 0.855 W, rows 0.26 H (top, yellow) to 0.80 H (bottom, purple). */
  const unsigned char *top = plain + 4 * ((size_t)(0.27 * 270) * 480 + (size_t)(0.865 * 480));
  const unsigned char *bottom = plain + 4 * ((size_t)(0.79 * 270) * 480 + (size_t)(0.865 * 480));
  assert_true(top[0] > 0xe0 && top[1] > 0xd0 && top[2] < 0x60);
  assert_true(bottom[0] < 0x60 && bottom[1] < 0x30 && bottom[2] > 0x40);
  free(plain);
  free(titled);
  gr_renderer_free(big);
}

static void test_png_round_trip(void **state) {
  fixture_t *f = *state;
  const gr_render_frame_options_t o = {.view = GR_VIEW_SIDE, .scale = 50};
  unsigned char *rgba = draw(f, f->x, &o);
  char path[] = "/tmp/gr-render-png-XXXXXX";
  const int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_render_write_png(path, W, H, rgba, &err), GR_OK);
  char tmp[64];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  assert_int_not_equal(access(tmp, F_OK), 0); /* renamed into place */
  int w = 0, h = 0;
  unsigned char *back = NULL;
  assert_int_equal(gr_render_read_png(path, &w, &h, &back, &err), GR_OK);
  assert_int_equal(w, W);
  assert_int_equal(h, H);
  assert_memory_equal(back, rgba, (size_t)W * H * 4);
  remove(path);
  assert_int_equal(gr_render_write_png("/nonexistent-dir/x.png", W, H, rgba, &err), GR_E_IO);
  free(back);
  free(rgba);
}

static void test_bad_size(void **state) {
  (void)state;
  gr_renderer_t *r = NULL;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_renderer_create(8, 100000, &r, &err), GR_E_INPUT);
  assert_null(r);
  assert_non_null(strstr(err.text, "16 to 8192"));
  gr_renderer_free(NULL);
}

/* libOSMesa is opened at the first context, not linked: a library that is missing, or one that lacks the
 * entry points, is GR_E_IO naming it, dlerror's reason and the Debian package, and nothing crashes. */
static void test_osmesa_missing(void **state) {
  (void)state;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr__osmesa_load("libOSMesa-gearrotor-missing.so.0", &err), GR_E_IO);
  print_message("%s\n", err.text);
  assert_non_null(strstr(err.text, "render: cannot load libOSMesa-gearrotor-missing.so.0 ("));
  assert_non_null(strstr(err.text, "cannot open shared object file")); /* dlerror's */
  assert_non_null(strstr(err.text, "'libosmesa6'"));
  gr_error_init(&err);
  assert_int_equal(gr__osmesa_load("libc.so.6", &err), GR_E_IO);
  print_message("%s\n", err.text);
  assert_non_null(strstr(err.text, "libc.so.6 has no OSMesaCreateContextAttribs"));
  assert_non_null(strstr(err.text, "'libosmesa6'"));
  /* The real one loads (the other tests render through it). */
  assert_int_equal(gr__osmesa_load(GR_TEST_OSMESA_SONAME, &err), GR_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_golden_image, setup, teardown),
      cmocka_unit_test_setup_teardown(test_srgb_encoded_once, setup, teardown),
      cmocka_unit_test_setup_teardown(test_rows_top_down, setup, teardown),
      cmocka_unit_test_setup_teardown(test_overlay, setup, teardown),
      cmocka_unit_test_setup_teardown(test_png_round_trip, setup, teardown),
      cmocka_unit_test(test_bad_size),
      cmocka_unit_test(test_osmesa_missing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
