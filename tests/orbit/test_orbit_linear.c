/* Floquet multipliers of a linear system: for y' = A y + f cos(W t) the monodromy over T = 2 pi / W is
 * exp(A T), so the multipliers are exp(lambda_i T) of A's eigenvalues (issue 9 acceptance, 1e-8
 * relative), and the periodic orbit is the harmonic response Re[(iW - A)^-1 f] at t = 0. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "gearrotor/orbit.h"

/* A damped 2-DOF chain, first order: y = [x1, x2, v1, v2], M = I, K = [[2, -1], [-1, 2]],
 * C = 0.05 K + 0.02 I, force (1, 0.3) cos(W t). */
enum { N = 4 };
static const double W = 1.3;
static const int STEPS = 4000;

static void system_matrix(double *A) {
  static const double K[2][2] = {{2, -1}, {-1, 2}};
  memset(A, 0, N * N * sizeof *A);
  for (int i = 0; i < 2; ++i) {
    A[i + (i + 2) * N] = 1;
    for (int j = 0; j < 2; ++j) {
      A[i + 2 + j * N] = -K[i][j];
      A[i + 2 + (j + 2) * N] = -(0.05 * K[i][j] + (i == j ? 0.02 : 0));
    }
  }
}

static gr_status rhs(double t, const double *y, double *f, void *ctx) {
  const double *A = ctx;
  for (int i = 0; i < N; ++i) {
    f[i] = 0;
    for (int j = 0; j < N; ++j)
      f[i] += A[i + j * N] * y[j];
  }
  f[2] += cos(W * t);
  f[3] += 0.3 * cos(W * t);
  return GR_OK;
}

static gr_status jac(double t, const double *y, double *J, void *ctx) {
  (void)t;
  (void)y;
  memcpy(J, ctx, N * N * sizeof *J);
  return GR_OK;
}

static gr_status flow(void *ctx, double p, const double *y0, double *y1, double *mono, gr_error_t *err) {
  (void)p;
  const gr_ode_t ode = {.n = N, .rhs = rhs, .jac = jac, .ctx = ctx};
  memcpy(y1, y0, N * sizeof *y1);
  return gr_orbit_rk4_flow(&ode, 0, 2 * GR_PI / W, STEPS, y1, mono, err);
}

static void test_multipliers_are_exp_lambda_T(void **state) {
  (void)state;
  double A[N * N], a[N * N], wr[N], wi[N];
  system_matrix(A);
  memcpy(a, A, sizeof a);
  assert_int_equal(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', N, a, N, wr, wi, NULL, 1, NULL, 1), 0);
  const gr_orbit_problem_t pb = {.n = N, .flow = flow, .ctx = A};
  gr_error_t err;
  gr_error_init(&err);
  const double guess[N] = {0, 0, 0, 0};
  gr_orbit_point_t pt;
  assert_int_equal(gr_orbit_shoot(&pb, 1, 0.0, guess, NULL, &pt, &err), GR_OK);
  const double T = 2 * GR_PI / W;
  for (int i = 0; i < N; ++i) {
    const double complex want = cexp((wr[i] + I * wi[i]) * T);
    double best = INFINITY;
    for (int k = 0; k < N; ++k)
      best = fmin(best, cabs(pt.mu_re[k] + I * pt.mu_im[k] - want) / cabs(want));
    assert_true(best < 1e-8);
  }
  assert_true(pt.stable);
  assert_true(pt.max_abs_mu < 1);
  assert_true(pt.residual < 1e-9);
  /* The orbit is the harmonic response: (iW I - A) z = f, y(0) = Re z. */
  double complex Mz[N * N], z[N] = {0, 0, 1, 0.3};
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
      Mz[i + j * N] = (i == j ? I * W : 0) - A[i + j * N];
  lapack_int ipiv[N];
  assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, N, 1, Mz, N, ipiv, z, N), 0);
  for (int i = 0; i < N; ++i)
    assert_true(fabs(pt.y[i] - creal(z[i])) < 1e-8 * cabs(z[0]));
  gr_orbit_point_free(&pt);
}

/* Multipliers sorted by decreasing modulus, complex pairs kept. */
static void test_floquet_sorts_by_modulus(void **state) {
  (void)state;
  /* Block diagonal: a rotation-scaling pair 0.5 (cos 1, sin 1) and reals -0.9, 0.1. */
  const double M[16] = {0.5 * cos(1.0),
                        0.5 * sin(1.0),
                        0,
                        0,
                        -0.5 * sin(1.0),
                        0.5 * cos(1.0),
                        0,
                        0,
                        0,
                        0,
                        -0.9,
                        0,
                        0,
                        0,
                        0,
                        0.1};
  double re[4], im[4];
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_orbit_floquet(4, M, re, im, &err), GR_OK);
  assert_true(fabs(re[0] + 0.9) < 1e-14 && im[0] == 0);
  assert_true(fabs(hypot(re[1], im[1]) - 0.5) < 1e-14 && fabs(hypot(re[2], im[2]) - 0.5) < 1e-14);
  assert_true(fabs(im[1] + im[2]) < 1e-14 && fabs(im[1]) > 0.4);
  assert_true(fabs(re[3] - 0.1) < 1e-14);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_multipliers_are_exp_lambda_T),
      cmocka_unit_test(test_floquet_sorts_by_modulus),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
