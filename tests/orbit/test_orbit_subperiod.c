/* Shooting with a sub-period estimate of the monodromy (gr_orbit_problem_t.sub_flow): on a linear
 * oscillator whose stiffness varies with period T / Q under an additive force of period T, the
 * discrete map's monodromy over T is exactly the sub-period's to the power Q, so the chord
 * iterations must give exact Newton's orbit and multipliers. A sub-flow of another system (a wrong
 * estimate) must be caught by its slow contraction and leave the answer to exact Newton. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "gearrotor/orbit.h"

/* y = [x1, x2, v1, v2]: M = I, K(t) = k(t) [[2, -1], [-1, 2]] with k(t) = 1 + 0.3 cos(Q W t),
 * C = 0.05 I + 0.02 K0, force (1, 0.3) cos(W t). */
enum { N = 4, Q = 5, SUB_STEPS = 400 };
static const double W = 1.3;

typedef struct {
  double damping; /* 0.05 for the system; another value for a wrong sub-flow */
  int flows, sub_flows;
} sys_t;

static double k_of(double t) {
  return 1 + 0.3 * cos(Q * W * t);
}

static void matrix(const sys_t *s, double t, double *A) {
  static const double K[2][2] = {{2, -1}, {-1, 2}};
  memset(A, 0, N * N * sizeof *A);
  for (int i = 0; i < 2; ++i) {
    A[i + (i + 2) * N] = 1;
    for (int j = 0; j < 2; ++j) {
      A[i + 2 + j * N] = -k_of(t) * K[i][j];
      A[i + 2 + (j + 2) * N] = -(0.02 * K[i][j] + (i == j ? s->damping : 0));
    }
  }
}

static gr_status rhs(double t, const double *y, double *f, void *ctx) {
  double A[N * N];
  matrix(ctx, t, A);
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
  (void)y;
  matrix(ctx, t, J);
  return GR_OK;
}

static gr_status flow(void *ctx, double p, const double *y0, double *y1, double *mono, gr_error_t *err) {
  (void)p;
  sys_t *s = ctx;
  s->flows += mono ? 0 : 1;
  const gr_ode_t ode = {.n = N, .rhs = rhs, .jac = jac, .ctx = ctx};
  memcpy(y1, y0, N * sizeof *y1);
  return gr_orbit_rk4_flow(&ode, 0, 2 * GR_PI / W, Q * SUB_STEPS, y1, mono, err);
}

static gr_status sub_flow_of(sys_t *s, const double *y0, double *y1, double *mono, gr_error_t *err) {
  s->sub_flows++;
  const gr_ode_t ode = {.n = N, .rhs = rhs, .jac = jac, .ctx = s};
  memcpy(y1, y0, N * sizeof *y1);
  return gr_orbit_rk4_flow(&ode, 0, 2 * GR_PI / W / Q, SUB_STEPS, y1, mono, err);
}

static gr_status sub_flow(void *ctx, double p, const double *y0, double *y1, double *mono, gr_error_t *err) {
  (void)p;
  return sub_flow_of(ctx, y0, y1, mono, err);
}

/* The sub-period of a system with five times the damping: a wrong estimate of the monodromy. */
static gr_status wrong_sub_flow(void *ctx, double p, const double *y0, double *y1, double *mono,
                                gr_error_t *err) {
  (void)p;
  sys_t *s = ctx, other = *s;
  other.damping = 5 * s->damping;
  const gr_status st = sub_flow_of(&other, y0, y1, mono, err);
  s->sub_flows += other.sub_flows - s->sub_flows;
  return st;
}

static void shoot(sys_t *s, gr_orbit_flow_fn sub, gr_orbit_point_t *pt) {
  const gr_orbit_problem_t pb = {.n = N, .flow = flow, .ctx = s, .sub_periods = sub ? Q : 0, .sub_flow = sub};
  gr_error_t err;
  gr_error_init(&err);
  const double guess[N] = {0, 0, 0, 0};
  assert_int_equal(gr_orbit_shoot(&pb, 1, 0.0, guess, NULL, pt, &err), GR_OK);
}

static double mu_distance(const gr_orbit_point_t *a, const gr_orbit_point_t *b) {
  double d = 0;
  for (size_t i = 0; i < a->n; ++i)
    d = fmax(d, hypot(a->mu_re[i] - b->mu_re[i], a->mu_im[i] - b->mu_im[i]));
  return d;
}

static void test_estimate_gives_exact_newtons_orbit(void **state) {
  (void)state;
  sys_t exact_sys = {.damping = 0.05}, sub_sys = {.damping = 0.05};
  gr_orbit_point_t exact, est;
  shoot(&exact_sys, NULL, &exact);
  shoot(&sub_sys, sub_flow, &est);
  assert_false(exact.mono_estimated);
  assert_true(est.mono_estimated);
  /* Linear: the chord on the exact monodromy converges in one step; the residual check is one
   * more flow, and no period-long monodromy is integrated. */
  assert_true(est.contraction < 1e-6);
  assert_true(sub_sys.sub_flows >= 1 && sub_sys.flows <= 4);
  assert_true(est.residual < 1e-9);
  double scale = 0;
  for (int i = 0; i < N; ++i)
    scale = fmax(scale, fabs(exact.y[i]));
  assert_true(scale > 0.1);
  for (int i = 0; i < N; ++i)
    assert_true(fabs(est.y[i] - exact.y[i]) < 1e-9 * scale);
  assert_true(mu_distance(&est, &exact) < 1e-9);
  assert_true(fabs(est.max_abs_mu - exact.max_abs_mu) < 1e-9);
  assert_true(est.stable && exact.stable);
  for (int i = 0; i < N * N; ++i)
    assert_true(fabs(est.mono[i] - exact.mono[i]) < 1e-9);
  gr_orbit_point_free(&exact);
  gr_orbit_point_free(&est);
}

static void test_wrong_estimate_falls_back_to_exact_newton(void **state) {
  (void)state;
  sys_t exact_sys = {.damping = 0.05}, wrong_sys = {.damping = 0.05};
  gr_orbit_point_t exact, pt;
  shoot(&exact_sys, NULL, &exact);
  shoot(&wrong_sys, wrong_sub_flow, &pt);
  assert_true(wrong_sys.sub_flows >= 1); /* the estimate was tried ... */
  assert_false(pt.mono_estimated);       /* ... and not kept */
  assert_true(mu_distance(&pt, &exact) < 1e-9);
  for (int i = 0; i < N; ++i)
    assert_true(fabs(pt.y[i] - exact.y[i]) < 1e-8);
  gr_orbit_point_free(&exact);
  gr_orbit_point_free(&pt);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_estimate_gives_exact_newtons_orbit),
      cmocka_unit_test(test_wrong_estimate_falls_back_to_exact_newton),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
