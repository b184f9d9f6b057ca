/* The settledness check of a sweep point's record (gr__sweep_settled, src/study/sweep.c): a fixed point,
 * a transient that drifts, shrinks or spirals, and stationary chaos, whose halves the range rule alone
 * sometimes takes for a drift. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdbool.h>

#include "sweep_internal.h"

#define N 101

/* Samples of the fully chaotic logistic map from x0 (after 100 iterations of run-in). */
static void logistic(double x0, double *x) {
  for (int i = 0; i < 100; ++i)
    x0 = 4 * x0 * (1 - x0);
  for (size_t i = 0; i < N; ++i) {
    x[i] = x0;
    x0 = 4 * x0 * (1 - x0);
  }
}

/* The rule before the statistical one: half means within 5 %, half ranges within 20 % of the spread. */
static bool range_rule(const double *x, size_t n) {
  const size_t h = n / 2;
  double lo = INFINITY, hi = -INFINITY, l[2] = {INFINITY, INFINITY}, u[2] = {-INFINITY, -INFINITY},
         m[2] = {0, 0};
  for (size_t i = 0; i < n; ++i) {
    const int k = i >= h;
    lo = fmin(lo, x[i]);
    hi = fmax(hi, x[i]);
    l[k] = fmin(l[k], x[i]);
    u[k] = fmax(u[k], x[i]);
    m[k] += x[i];
  }
  m[0] /= (double)h;
  m[1] /= (double)(n - h);
  return fabs(m[1] - m[0]) <= 0.05 * (hi - lo) && fabs((u[0] - l[0]) - (u[1] - l[1])) <= 0.2 * (hi - lo);
}

static void test_settled(void **state) {
  (void)state;
  double x[N];
  /* A fixed point, to round-off: settled against 1 % of the motion. */
  for (size_t i = 0; i < N; ++i)
    x[i] = 42e-6 + 1e-20 * (double)(i % 3);
  assert_true(gr__sweep_settled(x, N, 1e-8));
  /* A monotone approach, an alternating one and a closing spiral: the mean moves, or the spread and the
   * steps shrink. */
  for (size_t i = 0; i < N; ++i)
    x[i] = 1.0 + 0.5 * pow(0.97, (double)i);
  assert_false(gr__sweep_settled(x, N, 1e-3));
  for (size_t i = 0; i < N; ++i)
    x[i] = 1.0 + pow(-0.98, (double)i);
  assert_false(gr__sweep_settled(x, N, 1e-3));
  for (size_t i = 0; i < N; ++i)
    x[i] = pow(0.985, (double)i) * cos(2.1 * (double)i);
  assert_false(gr__sweep_settled(x, N, 1e-3));
  /* Stationary chaos from 40 starts: every record settled, where the range rule alone turns some of
   * them away (the halves' ranges and means differ by chance). */
  size_t refused = 0;
  for (int s = 0; s < 40; ++s) {
    logistic(0.1 + 0.02 * s, x);
    refused += !range_rule(x, N);
    assert_true(gr__sweep_settled(x, N, 1e-3));
  }
  print_message("range rule alone refused %zu of 40 chaotic records\n", refused);
  assert_true(refused > 0);
  /* Chaos carried by a drift well beyond its sampling noise is not settled. */
  logistic(0.3, x);
  for (size_t i = 0; i < N; ++i)
    x[i] += 0.01 * (double)i;
  assert_false(gr__sweep_settled(x, N, 1e-3));
  /* Too few samples for the statistics: the range rule alone (a short spiral is caught by it). */
  for (size_t i = 0; i < 13; ++i)
    x[i] = pow(0.8, (double)i) * cos(2.1 * (double)i);
  assert_false(gr__sweep_settled(x, 13, 1e-3));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_settled)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
