/* `gearrotor response` and `gearrotor frf` as a user meets them: JSON fields, the numbers they carry
 * against the library's invariants, and exit status 2 for bad options (test_cli.c's style). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <jansson.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "cli_run.h"

#define SEED   "'" GR_SOURCE_DIR "/examples/seed-baseline.yaml'"
#define COARSE " --set shafts.driver.element_length=50mm --set shafts.driven.element_length=50mm"

static json_t *parse(const run_t *r) {
  json_error_t e;
  json_t *root = json_loads(r->out, 0, &e);
  if (!root)
    fail_msg("not JSON: %s\n%s", e.text, r->out);
  return root;
}

static void test_response_json(void **state) {
  (void)state;
  run_t r =
      run("response " SEED COARSE " --set gears.pinion.eccentricity=20um --set gears.wheel.eccentricity=20um"
          " --from 6000 --to 10000 --step 20 --probe pinion.x --probe wheel.y --json --fig '" GR_FIG_BASE
          "-response'");
  assert_int_equal(r.status, 0);
  json_t *root = parse(&r);
  assert_int_equal(json_array_size(json_object_get(root, "speeds_rpm")), 201);
  json_t *comps = json_object_get(root, "components");
  assert_int_equal(json_array_size(comps), 2); /* the two shafts: two frequencies */
  json_t *probes = json_object_get(root, "probes");
  assert_int_equal(json_array_size(probes), 2);
  json_t *p0 = json_array_get(probes, 0);
  assert_string_equal(json_string_value(json_object_get(p0, "name")), "pinion.x");
  assert_string_equal(json_string_value(json_object_get(p0, "unit")), "m");
  assert_int_equal(json_array_size(json_object_get(p0, "peak")), 201);
  json_t *mx = json_object_get(p0, "max");
  const double at = json_real_value(json_object_get(mx, "speed_rpm"));
  assert_true(json_real_value(json_object_get(mx, "amplitude")) > 0);
  assert_true(at > 6000 && at < 10000);
  json_t *c0 = json_array_get(json_object_get(p0, "components"), 0);
  assert_int_equal(json_array_size(json_object_get(c0, "phase_deg")), 201);
  assert_int_equal(json_array_size(json_object_get(c0, "whirl")), 201);
  /* the driver's unbalance crosses the first mode (144 Hz, 8660 rpm) inside the range: its AF is
   * determined and about 1/(2 zeta) of that mode (zeta 0.0045: 110) */
  json_t *peaks = json_object_get(c0, "peaks");
  assert_true(json_array_size(peaks) >= 1);
  json_t *pk = json_array_get(peaks, 0);
  assert_true(json_is_true(json_object_get(pk, "determined")));
  const double af = json_real_value(json_object_get(pk, "af"));
  assert_true(af > 80 && af < 140);
  json_decref(root);
  free(r.out);
  struct stat sb;
  assert_int_equal(stat(GR_FIG_BASE "-response.png", &sb), 0);
  assert_true(sb.st_size > 0);
  remove(GR_FIG_BASE "-response.png");
  remove(GR_FIG_BASE "-response.svg");
}

static void test_frf_json(void **state) {
  (void)state;
  run_t r =
      run("frf " SEED COARSE " --speed 3000 --in pinion.x --out wheel.x --from 100 --to 200 --points 101"
          " --grid linear --kind mobility --json --fig '" GR_FIG_BASE "-frf'");
  assert_int_equal(r.status, 0);
  json_t *root = parse(&r);
  assert_string_equal(json_string_value(json_object_get(root, "kind")), "mobility");
  assert_string_equal(json_string_value(json_object_get(root, "unit")), "(m/s)/N");
  assert_string_equal(json_string_value(json_object_get(root, "in")), "pinion.x");
  json_t *f = json_object_get(root, "f_hz");
  assert_int_equal(json_array_size(f), 101);
  assert_true(fabs(json_real_value(json_array_get(f, 1)) - 101.0) < 1e-9);
  assert_int_equal(json_array_size(json_object_get(root, "magnitude")), 101);
  json_t *modes = json_object_get(root, "modes");
  assert_true(json_array_size(modes) >= 1);
  /* the first mode (144.3 Hz) and a peak of the curve within one grid step (1 Hz) of it */
  const double fd = json_real_value(json_object_get(json_array_get(modes, 0), "fd_hz"));
  json_t *peaks = json_object_get(root, "peaks");
  bool near = false;
  for (size_t k = 0; k < json_array_size(peaks); ++k)
    near |= fabs(json_real_value(json_object_get(json_array_get(peaks, k), "f_hz")) - fd) <= 1.0;
  assert_true(near);
  json_decref(root);
  free(r.out);
  /* --fig: the magnitude and the phase, PNG and SVG */
  const char *files[] = {GR_FIG_BASE "-frf.png", GR_FIG_BASE "-frf.svg", GR_FIG_BASE "-frf-phase.png",
                         GR_FIG_BASE "-frf-phase.svg"};
  for (size_t k = 0; k < 4; ++k) {
    struct stat sb;
    if (stat(files[k], &sb) != 0 || sb.st_size == 0)
      fail_msg("--fig did not write %s", files[k]);
    remove(files[k]);
  }
}

/* --grade: a test unbalance e = G / each shaft's top speed, the same as the study's
 * analyses.response.unbalance {grade: G2.5} (examples/quick-review.yaml) and as those eccentricities
 * set on the gears; G6.3 scales it by 6.3 / 2.5. */
#define QUICK "'" GR_SOURCE_DIR "/examples/quick-review.yaml' --from 0 --to 9600 --step 100 --json"
static double peak_at(const json_t *root, size_t probe, size_t speed) {
  return json_real_value(
      json_array_get(json_object_get(json_array_get(json_object_get(root, "probes"), probe), "peak"), speed));
}
static void test_response_grade(void **state) {
  (void)state;
  run_t a = run("response " QUICK), b = run("response " QUICK " --grade G2.5"),
        c = run("response " QUICK " --grade G6.3");
  /* e = 2.5 mm/s / (8000 rpm) and 2.5 mm/s / (6400 rpm) as the machine's, without the test unbalance */
  run_t d = run("response " QUICK " --set 'analyses.response={to: 9600 rpm}'"
                " --set gears.pinion.eccentricity=2.9841551829730379um"
                " --set gears.wheel.eccentricity=3.7301939787162972um");
  assert_int_equal(a.status, 0);
  assert_int_equal(b.status, 0);
  assert_int_equal(c.status, 0);
  assert_int_equal(d.status, 0);
  json_t *ja = parse(&a), *jb = parse(&b), *jc = parse(&c), *jd = parse(&d);
  assert_string_equal(
      json_string_value(json_object_get(ja, "unbalance")),
      "test unbalance, ISO 21940-11 G 2.5 at 8000 rpm: pinion e = 2.98 um, wheel e = 3.73 um");
  assert_string_equal(json_string_value(json_object_get(jc, "unbalance")),
                      "test unbalance, ISO 21940-11 G 6.3 at 8000 rpm: pinion e = 7.52 um, wheel e = 9.4 um");
  assert_non_null(
      strstr(json_string_value(json_object_get(jd, "unbalance")), "the machine's eccentricities"));
  for (size_t p = 0; p < 2; ++p)
    for (size_t s = 1; s < 97; ++s) {
      const double v = peak_at(ja, p, s);
      assert_true(v > 0);
      assert_true(fabs(peak_at(jb, p, s) - v) <= 1e-12 * v);
      /* the JSON holds 10 digits */
      assert_true(fabs(peak_at(jc, p, s) - v * 6.3 / 2.5) <= 2e-9 * v);
      assert_true(fabs(peak_at(jd, p, s) - v) <= 2e-9 * v);
    }
  json_decref(ja);
  json_decref(jb);
  json_decref(jc);
  json_decref(jd);
  free(a.out);
  free(b.out);
  free(c.out);
  free(d.out);
  run_t bad = run("response " QUICK " --grade G3");
  assert_int_equal(bad.status, 2);
  free(bad.out);
  run_t h = run("response --help");
  assert_non_null(strstr(h.out, "--grade"));
  assert_non_null(strstr(h.out, "test unbalance"));
  free(h.out);
}

static void test_bad_options(void **state) {
  (void)state;
  const char *bad[] = {
      "response " SEED " --from 100",                   /* --to missing */
      "response " SEED " --from 5000 --to 1000",        /* empty range */
      "response " SEED " --to 1000 --probe mesh.dte",   /* not a DOF */
      "response " SEED " --to 1000 --step -5",          /* negative step */
      "frf " SEED " --out pinion.x",                    /* --in missing */
      "frf " SEED " --in pinion.x --kind impedance",    /* unknown kind */
      "frf " SEED " --in pinion.x --grid octave",       /* unknown grid */
      "frf " SEED " --in pinion.x --from 0",            /* 0 Hz on a log grid */
      "frf " SEED " --in pinion.x --points 1",          /* too few points */
      "frf " SEED " --in pinion.x --from 500 --to 100", /* empty range */
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    run_t r = run(bad[i]);
    if (r.status != 2)
      fail_msg("'%s': exit %d, want 2", bad[i], r.status);
    free(r.out);
  }
  run_t h = run("response --help");
  assert_int_equal(h.status, 0);
  assert_non_null(strstr(h.out, "API 684"));
  assert_non_null(strstr(h.out, "--probe"));
  free(h.out);
  h = run("frf --help");
  assert_int_equal(h.status, 0);
  assert_non_null(strstr(h.out, "receptance"));
  free(h.out);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_response_json),
      cmocka_unit_test(test_response_grade),
      cmocka_unit_test(test_frf_json),
      cmocka_unit_test(test_bad_options),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
