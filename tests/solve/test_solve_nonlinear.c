/* The nonlinear path: a backlash (dead-zone) coupling with its tangent, the kind of force the
 * gear mesh and clearance bearings produce. All integrators must agree on an impact oscillator. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gearrotor/solve.h"

/* Two masses on ground springs, coupled through a dead zone of half-width b and stiffness kc on
 * their relative displacement d = x1 - x2, mass 1 driven harmonically:
 *   f1 = -kc dz(d) + F cos(W t),  f2 = +kc dz(d),  dz(d) = d - b sgn(d) for |d| > b, else 0.
 * The amplitude (~0.05 m) is far beyond b, so the gap closes and opens every cycle. */
typedef struct {
  double kc, b, F, W;
  long tangent_calls;
} impact_t;

static double dead_zone(double d, double b) {
  return d > b ? d - b : (d < -b ? d + b : 0.0);
}

static void impact_force(void *ctx, double t, const double *x, const double *v, double *out) {
  (void)v;
  const impact_t *p = ctx;
  double fc = p->kc * dead_zone(x[0] - x[1], p->b);
  out[0] = -fc + p->F * cos(p->W * t);
  out[1] = fc;
}

static void impact_tangent(void *ctx, double t, const double *x, const double *v, double *Kt, double *Ct) {
  (void)t, (void)v, (void)Ct;
  impact_t *p = ctx;
  p->tangent_calls++;
  if (fabs(x[0] - x[1]) > p->b) {
    /* -df/dx = kc [1 -1; -1 1] (column-major) */
    Kt[0] += p->kc, Kt[1] -= p->kc, Kt[2] -= p->kc, Kt[3] += p->kc;
  }
}

typedef struct {
  double x[400][2];
  size_t count;
} traj_t;

static int traj_out(void *user, size_t index, double t, const double *x, const double *v) {
  (void)t, (void)v;
  traj_t *tr = user;
  tr->x[index][0] = x[0];
  tr->x[index][1] = x[1];
  tr->count = index + 1;
  return 0;
}

static void run(gr_solver_kind kind, impact_t *p, traj_t *tr, gr_solve_stats_t *stats) {
  static const double M[4] = {1.0, 0.0, 0.0, 2.0}, K[4] = {400.0, 0.0, 0.0, 900.0},
                      C[4] = {0.2, 0.0, 0.0, 0.3};
  gr_ode2_t o = {.n = 2,
                 .M = M,
                 .C = C,
                 .K = K,
                 .force = impact_force,
                 .tangent = impact_tangent,
                 .ctx = p,
                 .nonlinear_dofs = 2};
  double t_out[400];
  for (size_t i = 0; i < 400; ++i)
    t_out[i] = 1.0 * (double)(i + 1) / 400.0;
  gr_solver_options_t opt = gr_solver_options_default(kind);
  opt.step = 1e-5;
  opt.rtol = 1e-11;
  opt.atol = 1e-15;
  double x[2] = {0.0, 0.0}, v[2] = {0.0, 0.0};
  gr_error_t err;
  gr_error_init(&err);
  memset(tr, 0, sizeof *tr);
  gr_status st = gr_integrate(&o, &opt, 0.0, x, v, t_out, 400, traj_out, tr, stats, &err);
  if (st != GR_OK)
    print_error("%s: %s\n", gr_solver_name(kind), err.text);
  assert_int_equal(st, GR_OK);
  assert_int_equal(tr->count, 400);
}

static void test_impact_agreement(void **state) {
  (void)state;
  static const gr_solver_kind kinds[] = {GR_SOLVER_RK4, GR_SOLVER_NEWMARK, GR_SOLVER_CVODE_BDF,
                                         GR_SOLVER_ARKODE_ERK, GR_SOLVER_ARKODE_IMEX};
  static traj_t tr[5];
  gr_solve_stats_t stats[5];
  impact_t p[5];
  for (int k = 0; k < 5; ++k) {
    p[k] = (impact_t){.kc = 1e4, .b = 1e-3, .F = 10.0, .W = 15.0};
    run(kinds[k], &p[k], &tr[k], &stats[k]);
  }
  /* Reference: RK4 at h = 1e-5 (w_max h ~ 1.3e-3, far inside its accuracy range). */
  double scale = 0;
  size_t contacts = 0;
  for (size_t i = 0; i < 400; ++i) {
    scale = fmax(scale, fmax(fabs(tr[0].x[i][0]), fabs(tr[0].x[i][1])));
    contacts += fabs(tr[0].x[i][0] - tr[0].x[i][1]) > 1e-3;
  }
  assert_true(scale > 0.02);
  assert_true(contacts > 40 && contacts < 360); /* the gap really opens and closes */
  for (int k = 1; k < 5; ++k) {
    double e = 0;
    for (size_t i = 0; i < 400; ++i)
      for (int j = 0; j < 2; ++j)
        e = fmax(e, fabs(tr[k].x[i][j] - tr[0].x[i][j]));
    print_message("%-11s vs rk4: rel diff %.3e; %ld steps, %ld rhs, %ld jac, %ld newton, %ld lin setups, "
                  "%ld rejected\n",
                  gr_solver_name(kinds[k]), e / scale, stats[k].steps, stats[k].rhs_evals, stats[k].jac_evals,
                  stats[k].newton_iters, stats[k].lin_setups, stats[k].rejected);
    assert_true(e / scale < 1e-4);
  }
  /* The tangent path was used: CVODE's Jacobian and Newmark's iteration matrix called it. */
  assert_true(p[1].tangent_calls > 0 && p[2].tangent_calls > 0);
  assert_true(stats[2].jac_evals > 0);
  /* Newmark reuses its factorization between contact changes (a few per impact, not per step),
   * and the exact tangent keeps Newton at about two iterations per step. */
  assert_true(stats[1].lin_setups < stats[1].steps / 100);
  assert_true((double)stats[1].newton_iters < 2.5 * (double)stats[1].steps);
}

/* With a large step the tangent matters for Newton: at h = 2e-3 the contact stiffness is not
 * small against M / (beta h^2) = 1e6, and Newmark must still converge (refactorizing on contact). */
static void test_newmark_large_step(void **state) {
  (void)state;
  static const double M[4] = {1.0, 0.0, 0.0, 2.0}, K[4] = {400.0, 0.0, 0.0, 900.0},
                      C[4] = {0.2, 0.0, 0.0, 0.3};
  impact_t p = {.kc = 1e6, .b = 1e-3, .F = 10.0, .W = 15.0};
  gr_ode2_t o = {.n = 2, .M = M, .C = C, .K = K, .force = impact_force, .tangent = impact_tangent, .ctx = &p};
  double t_out[1] = {1.0}, x[2] = {0, 0}, v[2] = {0, 0};
  gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_NEWMARK);
  opt.step = 2e-3;
  gr_solve_stats_t stats;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, x, v, t_out, 1, NULL, NULL, &stats, &err), GR_OK);
  print_message("newmark h = 2e-3, kc = 1e6: %ld steps, %ld newton, %ld lin setups\n", stats.steps,
                stats.newton_iters, stats.lin_setups);
  assert_true(stats.lin_setups > 1);
  assert_true((double)stats.newton_iters < 4.0 * (double)stats.steps);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_impact_agreement),
      cmocka_unit_test(test_newmark_large_step),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
