/* `gearrotor ucs` as a user meets it: the JSON fields, the map at the bearings' own stiffness against
 * the as-built criticals it reports beside it, the figure, --help, and exit status 2 naming the option
 * for bad input (test_cli_forced.c's style). */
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

/* k = 1e6 ... 1e10 N/m, five values: the third is the seed bearings' 1e8 N/m, so the map's column there
 * is the machine as built (to 1e-9: the same eigenproblem, k = 1e8 from 1e6 (1e4)^(2/4) to rounding). */
static void test_ucs_json(void **state) {
  (void)state;
  run_t r = run_as("ucs " SEED COARSE " --from 1e6 --to 1e10 --points 5 --count 3 --json --fig '" GR_FIG_BASE
                   "-ucs'",
                   false);
  assert_int_equal(r.status, 0);
  json_error_t e;
  json_t *root = json_loads(r.out, 0, &e);
  if (!root)
    fail_msg("not JSON: %s\n%s", e.text, r.out);
  json_t *k = json_object_get(root, "k_n_per_m");
  assert_int_equal(json_array_size(k), 5);
  assert_true(fabs(json_number_value(json_array_get(k, 2)) - 1e8) <= 1e-6);
  json_t *b = json_object_get(root, "bearings");
  assert_int_equal(json_array_size(b), 4);
  assert_true(json_number_value(json_object_get(json_array_get(b, 0), "kxx")) == 1e8);
  assert_true(json_number_value(json_object_get(json_array_get(b, 3), "kyy")) == 1e8);
  json_t *shafts = json_object_get(root, "shafts");
  assert_int_equal(json_array_size(shafts), 2);
  for (size_t s = 0; s < 2; ++s) {
    json_t *sh = json_array_get(shafts, s);
    assert_non_null(json_object_get(sh, "shaft"));
    const double order = json_number_value(json_object_get(sh, "order"));
    assert_true(order == 1.0 || fabs(order - 0.8) < 1e-12); /* the seed pair: z1 / z2 = 0.8 */
    json_t *c = json_object_get(sh, "criticals"), *ab = json_object_get(sh, "at_bearings");
    assert_int_equal(json_array_size(c), 3);
    assert_int_equal(json_array_size(ab), 3);
    for (size_t j = 0; j < 3; ++j) {
      json_t *cj = json_array_get(c, j);
      assert_int_equal(json_integer_value(json_object_get(cj, "number")), (json_int_t)(j + 1));
      json_t *sp = json_object_get(cj, "speed_rpm");
      assert_int_equal(json_array_size(sp), 5);
      assert_int_equal(json_array_size(json_object_get(cj, "f_hz")), 5);
      assert_true(json_is_string(json_array_get(json_object_get(cj, "kind"), 2)));
      assert_true(json_is_string(json_array_get(json_object_get(cj, "whirl"), 2)));
      const double built = json_number_value(json_object_get(json_array_get(ab, j), "speed_rpm"));
      const double map = json_number_value(json_array_get(sp, 2));
      if (!(fabs(map - built) <= 1e-9 * built))
        fail_msg("shaft %zu critical %zu: map %.12g rpm at 1e8 N/m, as built %.12g rpm", s, j + 1, map,
                 built);
      /* f = order x speed */
      const double f = json_number_value(json_array_get(json_object_get(cj, "f_hz"), 2));
      assert_true(fabs(f - order * map / 60.0) <= 1e-9 * f);
    }
  }
  json_decref(root);
  free(r.out);
  struct stat st;
  assert_int_equal(stat(GR_FIG_BASE "-ucs.png", &st), 0);
  assert_true(st.st_size > 1000);
  assert_int_equal(stat(GR_FIG_BASE "-ucs.svg", &st), 0);
}

static void test_ucs_bad_options(void **state) {
  (void)state;
  const struct {
    const char *args, *names;
  } bad[] = {
      {"ucs " SEED " --points 1", "--points"}, {"ucs " SEED " --count 0", "--count"},
      {"ucs " SEED " --from -1", "--from"},    {"ucs " SEED " --from 0", "--from"},
      {"ucs " SEED " --to abc", "--to"},       {"ucs " SEED " --from 1e9 --to 1e6", "--to"},
      {"ucs " SEED " --bogus", "--bogus"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    run_t r = run_as(bad[i].args, true);
    if (r.status != 2 || !strstr(r.out, bad[i].names))
      fail_msg("'%s': exit %d (want 2) naming %s:\n%s", bad[i].args, r.status, bad[i].names, r.out);
    free(r.out);
  }
  run_t r = run_as("ucs --help", false);
  assert_int_equal(r.status, 0);
  assert_non_null(strstr(r.out, "  --set KEY=VALUE"));
  assert_non_null(strstr(r.out, "--points P"));
  free(r.out);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ucs_json),
      cmocka_unit_test(test_ucs_bad_options),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
