/* Accuracy of every integrator against exact solutions (single oscillators, a 3-DOF chain with
 * harmonic forcing, a gyroscopic rotor), convergence orders, and energy behaviour. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixtures.h"

static const gr_solver_kind ALL[] = {GR_SOLVER_RK4, GR_SOLVER_ARKODE_ERK, GR_SOLVER_ARKODE_IMEX,
                                     GR_SOLVER_CVODE_BDF, GR_SOLVER_NEWMARK};

#define T_END 2.0
#define N_OUT 200

static void uniform_times(double *t, size_t count, double t_end) {
  for (size_t i = 0; i < count; ++i)
    t[i] = t_end * (double)(i + 1) / (double)count;
}

/* Fixed steps and the error bound each method is held to. Over a run of length T, the phase error
 * of a mode at w is w T (w h)^4 / 120 for RK4 (arg R(iy) = y - y^5/120 + ...) and
 * w T (w h)^2 / 12 for average-acceleration Newmark (its period elongation); the bound is twice
 * that for the fastest mode. The adaptive one-step methods are held to 100 x rtol of the solution
 * scale. CVODE's BDF gets 1000 x rtol: its local error control lets the global error of an
 * undamped oscillation grow cycle by cycle (measured 150-350 x rtol over these ~6 cycles), which
 * is the known behaviour of BDF on conservative problems, not a defect of the wrapper. */
#define RK4_H     2e-4
#define NEWMARK_H 1e-4
#define RTOL      1e-9

static double bound(gr_solver_kind kind, double wmax, double t_end) {
  switch (kind) {
  case GR_SOLVER_RK4:
    return 2.0 * wmax * t_end * pow(wmax * RK4_H, 4) / 120.0 + 1e-12;
  case GR_SOLVER_NEWMARK:
    return 2.0 * wmax * t_end * pow(wmax * NEWMARK_H, 2) / 12.0 + 1e-12;
  case GR_SOLVER_CVODE_BDF:
    return 1000.0 * RTOL;
  default:
    return 100.0 * RTOL;
  }
}

static gr_solver_options_t options(gr_solver_kind kind) {
  gr_solver_options_t o = gr_solver_options_default(kind);
  if (kind == GR_SOLVER_RK4)
    o.step = RK4_H;
  else if (kind == GR_SOLVER_NEWMARK)
    o.step = NEWMARK_H;
  o.rtol = RTOL;
  o.atol = 1e-15;
  return o;
}

static void check_all(const fx_linear_t *s, const char *label) {
  gr_ode2_t ode = fx_ode(s);
  double t_out[N_OUT];
  uniform_times(t_out, N_OUT, T_END);
  double wmax = 0;
  for (size_t r = 0; r < s->n; ++r)
    wmax = fmax(wmax, s->w[r]);
  for (size_t k = 0; k < sizeof ALL / sizeof ALL[0]; ++k) {
    gr_solver_options_t o = options(ALL[k]);
    fx_rec_t rec;
    fx_rec_init(&rec, t_out, N_OUT, s->n);
    rec.exact = fx_exact_linear;
    rec.exact_ctx = s;
    gr_solve_stats_t stats;
    fx_run(&ode, &o, s->x0, s->v0, t_out, N_OUT, &rec, &stats);
    double e = fx_rel_error(&rec), b = bound(ALL[k], wmax, T_END);
    print_message("%-12s %-11s rel error %.3e (bound %.3e), %ld steps, %ld rhs\n", label,
                  gr_solver_name(ALL[k]), e, b, stats.steps, stats.rhs_evals);
    assert_int_equal(rec.calls, N_OUT);
    assert_true(e <= b);
    assert_true(stats.steps > 0);
  }
}

static void sdof(fx_linear_t *s, double m, double c, double k, double F, double W) {
  double mm[1] = {m}, kk[1] = {k};
  fx_chain(s, 1, mm, kk, 0.0, 0.0);
  s->C[0] = c;
  s->alpha = c / m; /* modal damping of the exact solution: alpha + beta w^2 with beta = 0 */
  s->F[0] = F;
  s->W = W;
  s->x0[0] = 1e-3;
  s->v0[0] = -0.02;
}

static void test_undamped_oscillator(void **state) {
  (void)state;
  fx_linear_t s;
  sdof(&s, 2.0, 0.0, 800.0, 0.0, 0.0); /* w = 20 rad/s */
  check_all(&s, "undamped");
}

static void test_damped_forced_oscillator(void **state) {
  (void)state;
  fx_linear_t s;
  sdof(&s, 2.0, 4.0, 800.0, 3.0, 13.0); /* zeta = 0.05, forced below resonance */
  check_all(&s, "damped");
}

static void test_chain_forced(void **state) {
  (void)state;
  fx_linear_t s;
  double m[3] = {1.0, 2.0, 1.5}, k[3] = {500.0, 300.0, 400.0};
  fx_chain(&s, 3, m, k, 0.4, 2e-4);
  s.F[0] = 2.0;
  s.F[2] = -1.0;
  s.W = 17.0;
  s.x0[1] = 2e-3;
  s.v0[2] = 0.05;
  check_all(&s, "3-dof chain");
}

/* Isotropic rotor with gyroscopic coupling: x'' + g y' + w^2 x = 0, y'' - g x' + w^2 y = 0.
 * With z = x + i y: z'' - i g z' + w^2 z = 0, z = a e^{i l1 t} + b e^{i l2 t},
 * l1,2 = (g +- sqrt(g^2 + 4 w^2)) / 2 (forward and backward whirl). C is skew: this checks the
 * non-symmetric damping path. */
typedef struct {
  double w, g;
  double complex_a[2], complex_b[2];
} gyro_t;

static void gyro_exact(const void *ctx, double t, double *x, double *v) {
  const gyro_t *p = ctx;
  double s = sqrt(p->g * p->g + 4 * p->w * p->w), l1 = (p->g + s) / 2, l2 = (p->g - s) / 2;
  /* z = a e^{i l1 t} + b e^{i l2 t} with complex a, b */
  double ar = p->complex_a[0], ai = p->complex_a[1], br = p->complex_b[0], bi = p->complex_b[1];
  double c1 = cos(l1 * t), s1 = sin(l1 * t), c2 = cos(l2 * t), s2 = sin(l2 * t);
  double zr = ar * c1 - ai * s1 + br * c2 - bi * s2;
  double zi = ar * s1 + ai * c1 + br * s2 + bi * c2;
  /* z' = i l1 a e^{..} + i l2 b e^{..} */
  double dzr = -l1 * (ar * s1 + ai * c1) - l2 * (br * s2 + bi * c2);
  double dzi = l1 * (ar * c1 - ai * s1) + l2 * (br * c2 - bi * s2);
  x[0] = zr, x[1] = zi, v[0] = dzr, v[1] = dzi;
}

static void test_gyroscopic_rotor(void **state) {
  (void)state;
  gyro_t p = {.w = 30.0, .g = 12.0, .complex_a = {1e-3, 0.0}, .complex_b = {0.0, 5e-4}};
  double M[4] = {1, 0, 0, 1}, K[4] = {900, 0, 0, 900};
  /* C(0,1) = g (x equation has +g y'), C(1,0) = -g; column-major */
  double C[4] = {0, -p.g, p.g, 0};
  gr_ode2_t ode = {.n = 2, .M = M, .C = C, .K = K};
  double x0[2], v0[2];
  gyro_exact(&p, 0.0, x0, v0);
  double t_out[N_OUT];
  uniform_times(t_out, N_OUT, T_END);
  double s = sqrt(p.g * p.g + 4 * p.w * p.w), wmax = (p.g + s) / 2;
  for (size_t k = 0; k < sizeof ALL / sizeof ALL[0]; ++k) {
    gr_solver_options_t o = options(ALL[k]);
    fx_rec_t rec;
    fx_rec_init(&rec, t_out, N_OUT, 2);
    rec.exact = gyro_exact;
    rec.exact_ctx = &p;
    gr_solve_stats_t stats;
    fx_run(&ode, &o, x0, v0, t_out, N_OUT, &rec, &stats);
    double e = fx_rel_error(&rec), b = bound(ALL[k], wmax, T_END);
    print_message("gyroscopic   %-11s rel error %.3e (bound %.3e)\n", gr_solver_name(ALL[k]), e, b);
    assert_true(e <= b);
  }
}

/* Error of a fixed-step run of the damped forced oscillator at step h (final state). */
static double fixed_step_error(gr_solver_kind kind, double h) {
  fx_linear_t s;
  sdof(&s, 1.0, 1.0, 100.0, 2.0, 7.0); /* w = 10 rad/s, zeta = 0.05 */
  gr_ode2_t ode = fx_ode(&s);
  double t_out[20];
  uniform_times(t_out, 20, T_END);
  gr_solver_options_t o = gr_solver_options_default(kind);
  o.step = h;
  fx_rec_t rec;
  fx_rec_init(&rec, t_out, 20, 1);
  rec.exact = fx_exact_linear;
  rec.exact_ctx = &s;
  gr_solve_stats_t stats;
  fx_run(&ode, &o, s.x0, s.v0, t_out, 20, &rec, &stats);
  return rec.err_x;
}

static void check_order(gr_solver_kind kind, double h, double expected_ratio) {
  double e1 = fixed_step_error(kind, h), e2 = fixed_step_error(kind, h / 2),
         e3 = fixed_step_error(kind, h / 4);
  double r1 = e1 / e2, r2 = e2 / e3;
  print_message("%s errors %.3e %.3e %.3e, ratios %.2f %.2f (expected %.0f)\n", gr_solver_name(kind), e1, e2,
                e3, r1, r2, expected_ratio);
  assert_true(fabs(r1 / expected_ratio - 1.0) < 0.2);
  assert_true(fabs(r2 / expected_ratio - 1.0) < 0.2);
}

static void test_rk4_fourth_order(void **state) {
  (void)state;
  check_order(GR_SOLVER_RK4, 0.01, 16.0);
}

static void test_newmark_second_order(void **state) {
  (void)state;
  check_order(GR_SOLVER_NEWMARK, 0.01, 4.0);
}

/* A conservative chain: no damping, no forcing. */
typedef struct {
  fx_linear_t s;
  double e0;
  double max_dev; /* max |E - E0| / E0 over the outputs */
} energy_t;

static double energy(const fx_linear_t *s, const double *x, const double *v) {
  size_t n = s->n;
  double e = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      e += 0.5 * (v[i] * s->M[j * n + i] * v[j] + x[i] * s->K[j * n + i] * x[j]);
  return e;
}

static int energy_out(void *user, size_t index, double t, const double *x, const double *v) {
  (void)index, (void)t;
  energy_t *p = user;
  p->max_dev = fmax(p->max_dev, fabs(energy(&p->s, x, v) - p->e0) / p->e0);
  return 0;
}

static double energy_drift(gr_solver_kind kind, double h, double t_end, size_t n_out) {
  energy_t p;
  double m[5] = {1, 1, 2, 1, 1}, k[5] = {1e4, 2e4, 1e4, 3e4, 1e4};
  fx_chain(&p.s, 5, m, k, 0.0, 0.0);
  for (size_t i = 0; i < 5; ++i) {
    p.s.x0[i] = 1e-3 * (double)(i % 2 ? 1 : -1) * (1.0 + 0.1 * (double)i);
    p.s.v0[i] = 0.01 * (double)i;
  }
  p.e0 = energy(&p.s, p.s.x0, p.s.v0);
  p.max_dev = 0;
  gr_ode2_t ode = fx_ode(&p.s);
  double t_out[100];
  assert_true(n_out <= 100);
  uniform_times(t_out, n_out, t_end);
  gr_solver_options_t o = gr_solver_options_default(kind);
  o.step = h;
  double x[5], v[5];
  memcpy(x, p.s.x0, sizeof x);
  memcpy(v, p.s.v0, sizeof v);
  gr_error_t err;
  gr_error_init(&err);
  gr_solve_stats_t stats;
  gr_status st = gr_integrate(&ode, &o, 0.0, x, v, t_out, n_out, energy_out, &p, &stats, &err);
  assert_int_equal(st, GR_OK);
  return p.max_dev;
}

static void test_newmark_energy(void **state) {
  (void)state;
  /* 10^4 steps at w_max h ~ 0.3: average acceleration conserves this energy exactly in exact
   * arithmetic, so only round-off remains. */
  double dev = energy_drift(GR_SOLVER_NEWMARK, 1e-3, 10.0, 100);
  print_message("newmark energy deviation over 1e4 steps: %.3e\n", dev);
  assert_true(dev < 1e-12);
}

static void test_rk4_energy_order(void **state) {
  (void)state;
  /* RK4 multiplies each mode's energy by |R(i w h)|^2 = 1 - (w h)^6 / 72 + (w h)^8 / 576 per step, so
   * over a fixed time the drift is ~ T/h * h^6 ~ h^5: halving h divides it by 32 (up to the
   * (w h)^2 / 8 correction, < 1 % here). */
  double d1 = energy_drift(GR_SOLVER_RK4, 1e-3, 1.0, 10), d2 = energy_drift(GR_SOLVER_RK4, 5e-4, 1.0, 10);
  double ratio = d1 / d2;
  print_message("rk4 energy drift %.3e (h) %.3e (h/2), ratio %.2f (expected 32)\n", d1, d2, ratio);
  assert_true(d1 > 1e-8); /* well above round-off, so the ratio is meaningful */
  assert_true(fabs(ratio / 32.0 - 1.0) < 0.1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_undamped_oscillator), cmocka_unit_test(test_damped_forced_oscillator),
      cmocka_unit_test(test_chain_forced),        cmocka_unit_test(test_gyroscopic_rotor),
      cmocka_unit_test(test_rk4_fourth_order),    cmocka_unit_test(test_newmark_second_order),
      cmocka_unit_test(test_newmark_energy),      cmocka_unit_test(test_rk4_energy_order),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
