/* gr_settle_stationary: a transient that has settled ends, one that still drifts, shrinks or spirals
 * does not, whatever its size against the scatter of a chaotic or quasi-periodic sequence. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "gearrotor/analysis.h"

enum { N = 1000 };

/* The first n at a block end (from the run-in on) where the sequence reads settled; 0: never up to n_max. */
static size_t first_settled(const double *x, size_t n_max, size_t n_obs, const double *floor) {
  const gr_settle_options_t o = gr_settle_options_default();
  for (size_t n = o.min_samples; n <= n_max; n += o.block)
    if (gr_settle_stationary(x, n, n_obs, floor, &o))
      return n;
  return 0;
}

/* The logistic map at r = 4: chaotic, samples in [0, 1], standard deviation 0.35. */
static void logistic(double *x, size_t n, double x0) {
  x[0] = x0;
  for (size_t i = 1; i < n; ++i)
    x[i] = 4 * x[i - 1] * (1 - x[i - 1]);
}

static void test_defaults(void **state) {
  (void)state;
  const gr_settle_options_t o = gr_settle_options_default();
  assert_int_equal(o.block, 25);
  assert_int_equal(o.min_samples, 50);
  assert_true(o.tol_mean > 0 && o.tol_spread > o.tol_mean && o.z > 0);
}

/* A constant sequence is settled, but not before the run-in, and never without data. */
static void test_run_in(void **state) {
  (void)state;
  static double x[N];
  for (size_t i = 0; i < N; ++i)
    x[i] = 42.0;
  const gr_settle_options_t o = gr_settle_options_default();
  assert_false(gr_settle_stationary(x, o.min_samples - 1, 1, NULL, &o));
  assert_true(gr_settle_stationary(x, o.min_samples, 1, NULL, &o));
  assert_true(gr_settle_stationary(x, o.min_samples, 1, NULL, NULL)); /* NULL: the defaults */
  assert_false(gr_settle_stationary(NULL, N, 1, NULL, &o));
  x[N - 1] = NAN;
  assert_false(gr_settle_stationary(x, N, 1, NULL, &o));
}

/* A fast monotone approach to a fixed point (mu = 0.8 a period) settles early: after 75 samples the
 * remaining deviation 0.8^50 = 1.4e-5 of the start is far below the floor of 1e-2. */
static void test_fast_decay_settles(void **state) {
  (void)state;
  static double x[N];
  for (size_t i = 0; i < N; ++i)
    x[i] = 3.0 + pow(0.8, (double)i);
  const double floor = 0.01;
  const size_t n = first_settled(x, N, 1, &floor);
  assert_true(n >= 50 && n <= 100);
}

/* A slow monotone approach (mu = 0.99) still drifts after hundreds of periods: never settled, even
 * when its drift per block is tiny against a chaotic sequence's scatter. */
static void test_slow_decay_drifts(void **state) {
  (void)state;
  static double x[N];
  for (size_t i = 0; i < N; ++i)
    x[i] = 3.0 + pow(0.99, (double)i);
  const double floor = 0.01;
  /* Deviation 0.99^300 = 0.05, more than the floor: still drifting at 300. */
  assert_int_equal(first_settled(x, 300, 1, &floor), 0);
  /* Without a floor the scale is the drift itself: never settled. */
  assert_int_equal(first_settled(x, N, 1, NULL), 0);
}

/* An alternating approach (mu = -0.97, a flip) keeps its mean; its steps and spread shrink. */
static void test_alternating_decay_drifts(void **state) {
  (void)state;
  static double x[N];
  for (size_t i = 0; i < N; ++i)
    x[i] = 3.0 + pow(-0.97, (double)i);
  assert_int_equal(first_settled(x, 300, 1, NULL), 0);
}

/* A spiral approach (complex multiplier 0.97 e^{2i}) in two coordinates. */
static void test_spiral_decay_drifts(void **state) {
  (void)state;
  static double x[2 * N];
  for (size_t i = 0; i < N; ++i) {
    x[2 * i] = pow(0.97, (double)i) * cos(2.0 * (double)i);
    x[2 * i + 1] = pow(0.97, (double)i) * sin(2.0 * (double)i);
  }
  assert_int_equal(first_settled(x, 300, 2, NULL), 0);
}

/* A chaotic sequence is settled from the run-in on at nearly every block end: its blocks differ only
 * by sampling noise. */
static void test_chaos_settles(void **state) {
  (void)state;
  static double x[N];
  logistic(x, N, 0.1234567);
  const gr_settle_options_t o = gr_settle_options_default();
  assert_int_equal(first_settled(x, N, 1, NULL), o.min_samples);
  size_t pass = 0, checks = 0;
  for (size_t n = o.min_samples; n <= N; n += o.block, ++checks)
    pass += gr_settle_stationary(x, n, 1, NULL, &o);
  assert_true(pass * 10 >= checks * 9);
}

/* The same chaos with a drift of its mean: not settled. The drift is 0.04 a sample, 1 a block, 2.9
 * standard deviations of the samples (10 standard errors of the difference of two block means; a
 * drift of 1.4 standard deviations a block was found settled once in 40 checks, by chance). */
static void test_chaos_with_drift(void **state) {
  (void)state;
  static double x[N];
  logistic(x, N, 0.1234567);
  for (size_t i = 0; i < N; ++i)
    x[i] += 0.04 * (double)i;
  assert_int_equal(first_settled(x, N, 1, NULL), 0);
}

/* Chaos whose scatter still grows from nothing (a transient leaving an unstable orbit, scatter
 * 1 - e^(-i/25) of the attractor's): not settled while it doubles from block to block. */
static void test_chaos_growing(void **state) {
  (void)state;
  static double x[N];
  logistic(x, N, 0.1234567);
  for (size_t i = 0; i < N; ++i)
    x[i] = 0.5 + (x[i] - 0.5) * (1 - exp(-(double)i / 25.0));
  assert_false(gr_settle_stationary(x, 50, 1, NULL, NULL));
  /* Once grown, settled. */
  assert_true(first_settled(x, N, 1, NULL) > 50 && first_settled(x, N, 1, NULL) <= 200);
}

/* A quasi-periodic sequence (an irrational rotation) is settled. */
static void test_quasi_periodic_settles(void **state) {
  (void)state;
  static double x[N];
  const double w = 2 * 3.14159265358979 * 0.6180339887;
  for (size_t i = 0; i < N; ++i)
    x[i] = cos(w * (double)i);
  assert_true(first_settled(x, N, 1, NULL) == 50);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_run_in),
      cmocka_unit_test(test_fast_decay_settles),
      cmocka_unit_test(test_slow_decay_drifts),
      cmocka_unit_test(test_alternating_decay_drifts),
      cmocka_unit_test(test_spiral_decay_drifts),
      cmocka_unit_test(test_chaos_settles),
      cmocka_unit_test(test_chaos_with_drift),
      cmocka_unit_test(test_chaos_growing),
      cmocka_unit_test(test_quasi_periodic_settles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
