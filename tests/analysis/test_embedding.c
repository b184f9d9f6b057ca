/* Delay embedding: vectors, mutual-information delay, false nearest neighbours. */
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

static void test_embed_vectors(void **state) {
  (void)state;
  double x[10] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, *y;
  size_t m;
  assert_int_equal(gr_embed_count(10, 3, 3), 4);
  assert_int_equal(gr_embed(x, 10, 3, 3, &y, &m, NULL), GR_OK);
  assert_int_equal(m, 4);
  assert_true(y[0] == 0 && y[1] == 3 && y[2] == 6 && y[9] == 3 && y[11] == 9);
  free(y);
  assert_int_equal(gr_embed(x, 10, 5, 3, &y, &m, NULL), GR_E_INPUT);
  assert_null(y);
}

/* A sine of period P samples: first MI minimum at P/4 (within one sample). */
static void test_mi_delay_sine(void **state) {
  (void)state;
  double periods[4] = {40, 64.3, 100, 157.1};
  for (int c = 0; c < 4; ++c) {
    size_t n = 8000;
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; ++i)
      x[i] = sin(2 * GR_PI * (double)i / periods[c]);
    size_t tau;
    assert_int_equal(gr_embedding_delay(x, n, (size_t)periods[c], 16, &tau, NULL, NULL), GR_OK);
    printf("sine period %.1f: MI delay %zu (P/4 = %.2f)\n", periods[c], tau, periods[c] / 4);
    assert_true(fabs((double)tau - periods[c] / 4) <= 1.0);
    free(x);
  }
}

/* Lorenz x(t) at dt = 0.01: MI delay in the usual 0.1-0.2 time units; FNN dimension 3. */
static void test_fnn_lorenz(void **state) {
  (void)state;
  size_t n = 6000;
  double *s = malloc(3 * n * sizeof *s), *x = malloc(n * sizeof *x);
  lorenz_series(s, n, 0.01, 1000);
  for (size_t i = 0; i < n; ++i)
    x[i] = s[3 * i];
  size_t tau;
  assert_int_equal(gr_embedding_delay(x, n, 60, 0, &tau, NULL, NULL), GR_OK);
  printf("Lorenz MI delay %zu samples\n", tau);
  assert_true(tau >= 8 && tau <= 20);
  gr_fnn_options_t o;
  gr_fnn_options_default(&o);
  o.max_dim = 5;
  o.theiler = 0;
  size_t dim;
  double frac[5];
  assert_int_equal(gr_embedding_fnn(x, n, tau, &o, &dim, frac, NULL), GR_OK);
  printf("Lorenz FNN fractions: %.4f %.4f %.4f %.4f %.4f -> dim %zu\n", frac[0], frac[1], frac[2], frac[3],
         frac[4], dim);
  assert_int_equal(dim, 3);
  assert_true(frac[0] > 0.3);
  /* A sine embeds in 2. */
  for (size_t i = 0; i < n; ++i)
    x[i] = sin(2 * GR_PI * (double)i / 97.3); /* repeats exactly every 973 samples */
  assert_int_equal(gr_embedding_fnn(x, n, 24, &o, &dim, NULL, NULL), GR_OK);
  assert_int_equal(dim, 2);
  free(s);
  free(x);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_embed_vectors),
      cmocka_unit_test(test_mi_delay_sine),
      cmocka_unit_test(test_fnn_lorenz),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
