/* Solver names and defaults, the RK4 stability limit and guard, the output-time contract, early
 * stop, non-finite detection and input validation, for every integrator. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"

static const gr_solver_kind ALL[] = {GR_SOLVER_RK4, GR_SOLVER_ARKODE_ERK, GR_SOLVER_ARKODE_IMEX,
                                     GR_SOLVER_CVODE_BDF, GR_SOLVER_NEWMARK};
#define N_ALL (sizeof ALL / sizeof ALL[0])

static void test_names(void **state) {
  (void)state;
  const char *names[] = {"rk4", "arkode-erk", "arkode-imex", "cvode-bdf", "newmark"};
  for (size_t i = 0; i < N_ALL; ++i) {
    assert_string_equal(gr_solver_name(ALL[i]), names[i]);
    gr_solver_kind k = (gr_solver_kind)99;
    assert_true(gr_solver_parse(names[i], &k));
    assert_int_equal(k, ALL[i]);
  }
  assert_false(gr_solver_parse("RK4", NULL));
  assert_false(gr_solver_parse("euler", NULL));
  assert_false(gr_solver_parse(NULL, NULL));
  gr_solver_options_t o = gr_solver_options_default(GR_SOLVER_RK4);
  assert_true(o.step == 1e-5 && o.rtol == 1e-6 && o.atol == 1e-12 && !o.allow_unstable_step);
  assert_true(gr_solver_options_default(GR_SOLVER_NEWMARK).step == 1e-5);
  assert_true(gr_solver_options_default(GR_SOLVER_CVODE_BDF).step == 0.0);
}

/* RK4's stability boundary on the negative real axis. R is positive on the real axis, so the
 * boundary is R(-x) = +1, i.e. (after dividing by x) x^3 - 4 x^2 + 12 x - 24 = 0. */
static double rk4_real_bound(void) {
  double x = 2.8;
  for (int i = 0; i < 50; ++i)
    x -= (x * x * x - 4 * x * x + 12 * x - 24) / (3 * x * x - 8 * x + 12);
  return x;
}

static void test_stability_limit_values(void **state) {
  (void)state;
  gr_error_t err;
  gr_error_init(&err);
  /* Overdamped: lambda = (-c +- sqrt(c^2 - 4 m k)) / 2m, both real; the fast one limits. */
  double m = 1.0, c = 1000.0, k = 1e4;
  gr_ode2_t od = {.n = 1, .M = &m, .C = &c, .K = &k};
  double h = 0, w = 0;
  assert_int_equal(gr_stability_limit(&od, GR_SOLVER_RK4, &h, &w, &err), GR_OK);
  double lfast = (c + sqrt(c * c - 4 * m * k)) / (2 * m);
  double xr = rk4_real_bound();
  assert_true(fabs(xr - 2.785293563) < 1e-8);
  assert_true(fabs(w / lfast - 1) < 1e-12);
  assert_true(fabs(h / (xr / lfast) - 1) < 1e-6);
  /* Undamped: lambda = +-i w, boundary 2 sqrt(2). */
  double k2 = 1e6, c0 = 0;
  gr_ode2_t ou = {.n = 1, .M = &m, .C = &c0, .K = &k2};
  assert_int_equal(gr_stability_limit(&ou, GR_SOLVER_RK4, &h, &w, &err), GR_OK);
  assert_true(fabs(w / 1000.0 - 1) < 1e-12);
  assert_true(fabs(h / (2 * sqrt(2.0) / 1000.0) - 1) < 1e-6);
  /* ERK reports the RK4 figure; implicit methods have none. */
  double he = 0;
  assert_int_equal(gr_stability_limit(&ou, GR_SOLVER_ARKODE_ERK, &he, NULL, &err), GR_OK);
  assert_true(he == h);
  assert_int_equal(gr_stability_limit(&ou, GR_SOLVER_NEWMARK, &he, &w, &err), GR_OK);
  assert_true(isinf(he) && fabs(w / 1000.0 - 1) < 1e-12);
  /* A rigid-body mode (K = 0) does not limit the step. */
  double k0 = 0;
  gr_ode2_t ofree = {.n = 1, .M = &m, .C = &c0, .K = &k0};
  assert_int_equal(gr_stability_limit(&ofree, GR_SOLVER_RK4, &he, &w, &err), GR_OK);
  assert_true(isinf(he) && w == 0.0);
}

/* The tangent of a contact spring at x = 0 enters the limit (the tangent callback at t = x = v = 0). */
static void stiff_tangent(void *ctx, double t, const double *x, const double *v, double *Kt, double *Ct) {
  (void)ctx, (void)t, (void)x, (void)v, (void)Ct;
  Kt[0] += 3e6; /* k + 3e6 = 4e6: w = 2000 rad/s */
}

static void test_stability_limit_tangent(void **state) {
  (void)state;
  double m = 1.0, c = 0.0, k = 1e6, h = 0, w = 0;
  gr_ode2_t o = {.n = 1, .M = &m, .C = &c, .K = &k, .tangent = stiff_tangent};
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_stability_limit(&o, GR_SOLVER_RK4, &h, &w, &err), GR_OK);
  assert_true(fabs(w / 2000.0 - 1) < 1e-12);
  assert_true(fabs(h / (2 * sqrt(2.0) / 2000.0) - 1) < 1e-6);
}

/* Stiff 2-DOF: a 1 g mass on a 1e9 N/m spring beside a 1 kg one; highest mode ~ 1e6 rad/s. */
typedef struct {
  double M[4], C[4], K[4];
} two_t;

static gr_ode2_t stiff2(two_t *s) {
  memset(s, 0, sizeof *s);
  s->M[0] = 1e-3, s->M[3] = 1.0;
  double k1 = 1e9, k2 = 1e5;
  s->K[0] = k1, s->K[1] = -k1, s->K[2] = -k1, s->K[3] = k1 + k2;
  return (gr_ode2_t){.n = 2, .M = s->M, .C = s->C, .K = s->K};
}

static void test_stability_guard(void **state) {
  (void)state;
  two_t s;
  gr_ode2_t o = stiff2(&s);
  double limit = 0, w = 0;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_stability_limit(&o, GR_SOLVER_RK4, &limit, &w, &err), GR_OK);
  assert_true(limit < 1e-5 && limit > 1e-7);
  gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_RK4);
  double x[2] = {1e-6, 0}, v[2] = {0, 0}, t_out[1] = {1e-3};
  gr_solve_stats_t stats;
  gr_status st = gr_integrate(&o, &opt, 0.0, x, v, t_out, 1, NULL, NULL, &stats, &err);
  assert_int_equal(st, GR_E_INPUT);
  char lim[64];
  snprintf(lim, sizeof lim, "stability limit %g s", limit);
  print_message("%s\n", err.text);
  assert_non_null(strstr(err.text, lim));
  assert_non_null(strstr(err.text, "rk4: step 1e-05 s exceeds"));
  assert_non_null(strstr(err.text, "newmark, arkode-imex, cvode-bdf"));
  assert_true(stats.stability_limit == limit && stats.omega_max == w);
  /* The implicit solvers take the same step without complaint. */
  opt = gr_solver_options_default(GR_SOLVER_NEWMARK);
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, t_out, 1, NULL, NULL, &stats, &err), GR_OK);
}

typedef struct {
  const two_t *s;
  double e0, e_max, e_last;
} en_t;

static double energy2(const two_t *s, const double *x, const double *v) {
  double e = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      e += 0.5 * (v[i] * s->M[j * 2 + i] * v[j] + x[i] * s->K[j * 2 + i] * x[j]);
  return e;
}

static int en_out(void *user, size_t index, double t, const double *x, const double *v) {
  (void)index, (void)t;
  en_t *p = user;
  p->e_last = energy2(p->s, x, v);
  p->e_max = fmax(p->e_max, p->e_last);
  return 0;
}

/* With every |R(h lambda)| <= 1 the RK4 map is a contraction in the energy norm (the modes are
 * M-orthogonal and each is multiplied by R), so the energy never grows; beyond the limit the top
 * mode grows by |R|^2 ~ 1.14 per step at 1.01 x the limit. */
static void test_stability_margin(void **state) {
  (void)state;
  two_t s;
  gr_ode2_t o = stiff2(&s);
  double limit = 0;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_stability_limit(&o, GR_SOLVER_RK4, &limit, NULL, &err), GR_OK);
  const double factors[2] = {0.99, 1.01};
  for (int f = 0; f < 2; ++f) {
    double h = factors[f] * limit;
    enum { STEPS = 400 };
    double t_out[STEPS];
    for (size_t i = 0; i < STEPS; ++i)
      t_out[i] = h * (double)(i + 1);
    double x[2] = {1e-6, 2e-7}, v[2] = {0, 0};
    en_t p = {.s = &s, .e0 = energy2(&s, x, v)};
    p.e_max = p.e0;
    gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_RK4);
    opt.step = h;
    opt.allow_unstable_step = true;
    gr_solve_stats_t stats;
    gr_error_init(&err);
    gr_status st = gr_integrate(&o, &opt, 0.0, x, v, t_out, STEPS, en_out, &p, &stats, &err);
    print_message("h = %.4f x limit: status %d, E_max/E0 = %.3e, E_end/E0 = %.3e, %ld steps\n", factors[f],
                  st, p.e_max / p.e0, p.e_last / p.e0, stats.steps);
    if (f == 0) {
      assert_int_equal(st, GR_OK);
      assert_int_equal(stats.steps, STEPS);
      assert_true(p.e_max <= p.e0 * (1 + 1e-12));
    } else {
      assert_true(st == GR_E_NUMERIC || p.e_last > 1e6 * p.e0);
    }
  }
  /* Without allow_unstable_step the same 1.01 x step is refused. */
  gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_RK4);
  opt.step = 1.01 * limit;
  double x[2] = {1e-6, 0}, v[2] = {0, 0}, t_out[1] = {1e-5};
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, t_out, 1, NULL, NULL, NULL, &err), GR_E_INPUT);
}

/* A 1-DOF forced oscillator used for the output-contract tests. */
static fx_linear_t osc(void) {
  fx_linear_t s;
  double m[1] = {1.0}, k[1] = {400.0};
  fx_chain(&s, 1, m, k, 0.5, 0.0);
  s.F[0] = 1.0;
  s.W = 7.0;
  s.x0[0] = 1e-3;
  return s;
}

static void test_output_times(void **state) {
  (void)state;
  fx_linear_t s = osc();
  gr_ode2_t o = fx_ode(&s);
  /* Irregular times, a duplicate, a sliver interval, and the start time itself. */
  const double t_out[] = {0.0, 0.013, 0.05, 0.0500001, 0.2, 0.2, 0.37, 1.0 / 3.0 + 0.1};
  size_t n_out = sizeof t_out / sizeof t_out[0];
  for (size_t k = 0; k < N_ALL; ++k) {
    gr_solver_options_t opt = gr_solver_options_default(ALL[k]);
    opt.step = ALL[k] == GR_SOLVER_RK4 || ALL[k] == GR_SOLVER_NEWMARK ? 1e-4 : 0.0;
    opt.rtol = 1e-8;
    fx_rec_t rec;
    fx_rec_init(&rec, t_out, n_out, 1);
    rec.exact = fx_exact_linear;
    rec.exact_ctx = &s;
    gr_solve_stats_t stats;
    fx_run(&o, &opt, s.x0, s.v0, t_out, n_out, &rec, &stats);
    assert_int_equal(rec.calls, n_out);
    assert_false(stats.stopped);
    assert_true(rec.err_x / rec.scale_x < 1e-4);
    assert_true(stats.h_min > 0 && stats.h_min <= stats.h_max && stats.h_last > 0);

    /* Early stop: the callback returns nonzero at index 3. */
    fx_rec_init(&rec, t_out, n_out, 1);
    rec.stop_at = 3;
    double x[1] = {s.x0[0]}, v[1] = {s.v0[0]};
    gr_error_t err;
    gr_error_init(&err);
    assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, t_out, n_out, fx_rec_out, &rec, &stats, &err), GR_OK);
    assert_int_equal(rec.calls, 4);
    assert_true(rec.times_ok);
    assert_true(stats.stopped);
    /* x, v hold the state at the stop */
    assert_true(x[0] == rec.last_x[0] && v[0] == rec.last_v[0]);
  }
}

static void test_final_state_in_place(void **state) {
  (void)state;
  fx_linear_t s = osc();
  gr_ode2_t o = fx_ode(&s);
  const double t_out[] = {0.25, 0.5};
  for (size_t k = 0; k < N_ALL; ++k) {
    gr_solver_options_t opt = gr_solver_options_default(ALL[k]);
    opt.rtol = 1e-10;
    opt.atol = 1e-14;
    double x[1] = {s.x0[0]}, v[1] = {s.v0[0]}, xe, ve;
    gr_error_t err;
    gr_error_init(&err);
    assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, t_out, 2, NULL, NULL, NULL, &err), GR_OK);
    fx_exact(&s, 0.5, &xe, &ve);
    assert_true(fabs(x[0] - xe) < 1e-6 * 1e-3);
  }
}

static void nan_force(void *ctx, double t, const double *x, const double *v, double *out) {
  (void)ctx, (void)x, (void)v;
  out[0] = t > 0.5 ? NAN : cos(3.0 * t);
}

static void test_non_finite(void **state) {
  (void)state;
  double m = 1.0, c = 0.1, k = 100.0;
  gr_ode2_t o = {.n = 1, .M = &m, .C = &c, .K = &k, .force = nan_force};
  double t_out[10];
  for (int i = 0; i < 10; ++i)
    t_out[i] = 0.1 * (i + 1);
  for (size_t kk = 0; kk < N_ALL; ++kk) {
    gr_solver_options_t opt = gr_solver_options_default(ALL[kk]);
    opt.step = 1e-4;
    double x[1] = {1e-3}, v[1] = {0};
    gr_error_t err;
    gr_error_init(&err);
    fx_rec_t rec;
    fx_rec_init(&rec, t_out, 10, 1);
    gr_status st = gr_integrate(&o, &opt, 0.0, x, v, t_out, 10, fx_rec_out, &rec, NULL, &err);
    print_message("%-11s %s\n", gr_solver_name(ALL[kk]), err.text);
    assert_int_equal(st, GR_E_NUMERIC);
    assert_non_null(strstr(err.text, "non-finite state at t = "));
    assert_non_null(strstr(err.text, gr_solver_name(ALL[kk])));
    double t_bad = strtod(strstr(err.text, "t = ") + 4, NULL);
    assert_true(t_bad > 0.5 && t_bad < 0.6);
    assert_int_equal(rec.calls, 5); /* outputs up to 0.5 were delivered */
    assert_true(isfinite(x[0]) && isfinite(v[0]));
  }
}

static void test_bad_input(void **state) {
  (void)state;
  double m = 1.0, c = 0.0, k = 1.0, mneg = -1.0;
  gr_ode2_t o = {.n = 1, .M = &m, .C = &c, .K = &k};
  gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_NEWMARK);
  double x[1] = {0}, v[1] = {0};
  const double back[2] = {0.2, 0.1};
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, back, 2, NULL, NULL, NULL, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "ascend"));
  const double before[1] = {-1.0};
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, before, 1, NULL, NULL, NULL, &err), GR_E_INPUT);
  gr_ode2_t bad = {.n = 1, .M = &mneg, .C = &c, .K = &k};
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&bad, &opt, 0.0, x, v, back, 1, NULL, NULL, NULL, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "positive definite"));
  gr_ode2_t empty = {.n = 0};
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&empty, &opt, 0.0, x, v, back, 1, NULL, NULL, NULL, &err), GR_E_INPUT);
  gr_solver_options_t unknown = opt;
  unknown.kind = (gr_solver_kind)42;
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &unknown, 0.0, x, v, back, 1, NULL, NULL, NULL, &err), GR_E_INPUT);
  x[0] = NAN;
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, back, 1, NULL, NULL, NULL, &err), GR_E_NUMERIC);
  /* No output times: nothing to do, state unchanged. */
  x[0] = 1.0;
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, NULL, 0, NULL, NULL, NULL, &err), GR_OK);
  assert_true(x[0] == 1.0);
}

/* max_steps bounds the work of one output interval of an adaptive solver. */
static void test_max_steps(void **state) {
  (void)state;
  fx_linear_t s = osc();
  gr_ode2_t o = fx_ode(&s);
  gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_ARKODE_ERK);
  opt.rtol = 1e-10;
  opt.max_steps = 5;
  double x[1] = {1e-3}, v[1] = {0}, t_out[1] = {1.0};
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, t_out, 1, NULL, NULL, NULL, &err), GR_E_NUMERIC);
  assert_non_null(strstr(err.text, "max_steps"));
}

/* A constant part of the force given as gr_ode2_t.f_const (its M^-1 taken once) is the same equation as
 * that part inside the force callback: every integrator gives the same state. */
typedef struct {
  const fx_linear_t *s;
  const double *p; /* the constant load, or NULL */
} const_load_t;

static void harmonic_plus_load(void *ctx, double t, const double *x, const double *v, double *out) {
  const const_load_t *c = ctx;
  fx_harmonic_force((void *)c->s, t, x, v, out);
  if (c->p)
    for (size_t i = 0; i < c->s->n; ++i)
      out[i] += c->p[i];
}

static void test_constant_force(void **state) {
  (void)state;
  fx_linear_t s;
  const double m[3] = {1.0, 2.0, 1.5}, k[3] = {4e4, 3e4, 2e4};
  fx_chain(&s, 3, m, k, 0.5, 1e-4);
  s.F[0] = 10.0;
  s.W = 37.0;
  const double load[3] = {-9.81, 0.0, 5.0};
  const_load_t inside = {&s, load}, apart = {&s, NULL};
  gr_ode2_t a = fx_ode(&s), b = fx_ode(&s);
  a.force = b.force = harmonic_plus_load;
  a.ctx = &inside;
  b.ctx = &apart;
  b.f_const = load;
  const double t_out[3] = {0.1, 0.2, 0.3};
  for (size_t i = 0; i < N_ALL; ++i) {
    gr_solver_options_t opt = gr_solver_options_default(ALL[i]);
    opt.step = 1e-4;
    opt.rtol = 1e-10;
    opt.atol = 1e-14;
    double xa[3] = {0}, va[3] = {0}, xb[3] = {0}, vb[3] = {0};
    gr_error_t err;
    gr_error_init(&err);
    assert_int_equal(gr_integrate(&a, &opt, 0.0, xa, va, t_out, 3, NULL, NULL, NULL, &err), GR_OK);
    assert_int_equal(gr_integrate(&b, &opt, 0.0, xb, vb, t_out, 3, NULL, NULL, NULL, &err), GR_OK);
    double scale = 0, d = 0;
    for (size_t j = 0; j < 3; ++j) {
      scale = fmax(scale, fabs(xa[j]));
      d = fmax(d, fabs(xa[j] - xb[j]));
    }
    print_message("%s: constant load apart differs by %.3g of %.3g m\n", gr_solver_name(ALL[i]), d, scale);
    assert_true(scale > 1e-5);
    assert_true(d <= 1e-8 * scale);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_names),
      cmocka_unit_test(test_stability_limit_values),
      cmocka_unit_test(test_stability_limit_tangent),
      cmocka_unit_test(test_stability_guard),
      cmocka_unit_test(test_stability_margin),
      cmocka_unit_test(test_output_times),
      cmocka_unit_test(test_final_state_in_place),
      cmocka_unit_test(test_non_finite),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_max_steps),
      cmocka_unit_test(test_constant_force),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
