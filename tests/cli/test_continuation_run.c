/* `gearrotor run` on a sweep with continuation (tests/data/continuation-smoke.yaml: the seed system with
 * a 10 um transmission error, 5200-5500 rpm): the brute-force sweep jumps from the mesh-periodic
 * orbit between 5300 and 5400 rpm, and the continued orbit must lose stability by period doubling
 * inside that sweep step (issue 9: "a bifurcation point is detected within one sweep step", of the
 * type that explains the jump); the no_period_doubling criterion then fails the run (exit 1), and
 * the overlay's data and figure are written. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define OUT GR_TEST_OUT

static int run(const char *args) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "'%s' %s >/dev/null 2>&1", GR_CLI_PATH, args);
  const int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_period_doubling_inside_the_sweep_step(void **state) {
  (void)state;
  assert_int_equal(system("rm -rf " OUT), 0);
  assert_int_equal(
      run("run --quiet --jobs 2 -o " OUT " " GR_SOURCE_DIR "/tests/data/continuation-smoke.yaml"), 1);
  json_error_t jerr;
  json_t *s = json_load_file(OUT "/continuation-smoke/summary.json", 0, &jerr);
  assert_non_null(s);
  const json_t *sw = json_array_get(json_object_get(s, "sweeps"), 0);
  const json_t *c = json_object_get(sw, "continuation");
  assert_true(json_is_object(c));

  /* What the sweep shows after it: the half mesh frequency, the signature of a doubled mesh period. */
  const json_t *band = json_array_get(json_object_get(sw, "bands"), 0);
  assert_non_null(strstr(json_string_value(json_object_get(band, "dominant")), "0.5 f_m"));

  size_t n_pd = 0;
  double at = NAN, mu = NAN;
  size_t i;
  const json_t *b;
  json_array_foreach(json_object_get(c, "bifurcations"), i, b) {
    if (strcmp(json_string_value(json_object_get(b, "type")), "period-doubling") != 0)
      continue;
    if (!n_pd++) {
      at = json_number_value(json_object_get(b, "value"));
      mu = json_number_value(json_object_get(b, "multiplier_re"));
    }
  }
  assert_true(n_pd >= 1);
  assert_true(at > 5300 && at < 5400);
  /* The critical multiplier crosses -1 there (located to the bracket; within 1 % of -1). */
  assert_true(fabs(mu + 1) < 0.01);

  /* Below the bifurcation the orbit is stable and every multiplier is inside the unit circle. */
  const json_t *br = json_array_get(json_object_get(c, "branches"), 0);
  assert_true(json_integer_value(json_object_get(br, "stable_points")) >= 2);

  const json_t *crit = json_array_get(json_object_get(s, "criteria"), 0);
  assert_string_equal(json_string_value(json_object_get(crit, "kind")), "no_period_doubling");
  assert_false(json_is_true(json_object_get(crit, "passed")));

  struct stat st;
  assert_int_equal(stat(OUT "/continuation-smoke/data/sweep-speed-orbits.csv", &st), 0);
  assert_int_equal(stat(OUT "/continuation-smoke/fig/sweep-speed/bifurcation.svg", &st), 0);
  /* The overlay is in the figure: its legend names both branches and the bifurcation kind. */
  FILE *f = fopen(OUT "/continuation-smoke/fig/sweep-speed/bifurcation.svg", "r");
  assert_non_null(f);
  char *svg = NULL;
  size_t len = 0;
  assert_true(getdelim(&svg, &len, '\0', f) > 0);
  fclose(f);
  assert_non_null(strstr(svg, "stable periodic orbit"));
  assert_non_null(strstr(svg, "period doubling"));
  free(svg);
  json_decref(s);
  assert_int_equal(system("rm -rf " OUT), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_period_doubling_inside_the_sweep_step)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
