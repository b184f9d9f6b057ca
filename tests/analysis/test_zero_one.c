/* 0-1 test for chaos: logistic r = 4 chaotic, period-8 and quasi-periodic regular. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "gearrotor/analysis.h"
#include "series_fixtures.h"

#define N 2500

static void test_logistic_chaotic(void **state) {
  (void)state;
  double *x = malloc(N * sizeof *x), k, k2;
  logistic_series(x, N, 4.0, 0.3, 1000);
  assert_int_equal(gr_zero_one_test(x, N, NULL, &k, NULL, NULL), GR_OK);
  printf("logistic r = 4: K = %.4f\n", k);
  assert_true(k > 0.9);
  assert_int_equal(gr_zero_one_test(x, N, NULL, &k2, NULL, NULL), GR_OK);
  assert_true(k == k2); /* deterministic */
  logistic_series(x, N, 3.9, 0.3, 1000);
  assert_int_equal(gr_zero_one_test(x, N, NULL, &k, NULL, NULL), GR_OK);
  printf("logistic r = 3.9: K = %.4f\n", k);
  assert_true(k > 0.8);
  free(x);
}

static void test_logistic_periodic(void **state) {
  (void)state;
  double *x = malloc(N * sizeof *x), k;
  logistic_series(x, N, 3.55, 0.3, 5000);
  assert_true(fabs(x[8] - x[0]) < 1e-9 && fabs(x[4] - x[0]) > 1e-3); /* period 8 */
  assert_int_equal(gr_zero_one_test(x, N, NULL, &k, NULL, NULL), GR_OK);
  printf("logistic r = 3.55 (period 8): K = %.4f\n", k);
  assert_true(k < 0.1);
  logistic_series(x, N, 3.2, 0.3, 5000); /* period 2 */
  assert_int_equal(gr_zero_one_test(x, N, NULL, &k, NULL, NULL), GR_OK);
  printf("logistic r = 3.2 (period 2): K = %.4f\n", k);
  assert_true(k < 0.1);
  free(x);
}

/* Two incommensurate tones strobed once per period of one of them: a quasi-periodic sequence. */
static void test_quasi_periodic(void **state) {
  (void)state;
  double *x = malloc(N * sizeof *x), k;
  double w2 = sqrt(2.0) * 1.3, w3 = (sqrt(5.0) - 1) / 2;
  for (size_t j = 0; j < N; ++j) /* tone 1 (period 1) strobed: constant; tones 2, 3 incommensurate */
    x[j] = cos(2 * GR_PI * (double)j) + 0.8 * sin(2 * GR_PI * w2 * (double)j) +
           0.5 * cos(2 * GR_PI * w3 * (double)j + 0.3);
  assert_int_equal(gr_zero_one_test(x, N, NULL, &k, NULL, NULL), GR_OK);
  printf("quasi-periodic: K = %.4f\n", k);
  assert_true(k < 0.2);
  free(x);
}

static void test_bad_input(void **state) {
  (void)state;
  double x[50] = {0}, k;
  assert_int_equal(gr_zero_one_test(x, 50, NULL, &k, NULL, NULL), GR_E_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_logistic_chaotic),
      cmocka_unit_test(test_logistic_periodic),
      cmocka_unit_test(test_quasi_periodic),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
