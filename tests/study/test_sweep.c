/* Speed sweeps: order of the points, continuation, stroboscopic sampling at the least common
 * forcing period, labels, and determinism (the same sweep gives the same numbers bit for bit). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "gearrotor/config.h"
#include "gearrotor/sweep.h"

static const double RPM = 2 * GR_PI / 60;

static void load(gr_system_t *sys, gr_model_t *model, double driven_e) {
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/seed-baseline.yaml", sys, &err), GR_OK);
  for (size_t s = 0; s < sys->n_shafts; ++s)
    sys->shafts[s].element_length = 0.1; /* 60 DOF: RK4 stable at 5e-6 s */
  sys->gears[1].eccentricity = driven_e;
  assert_int_equal(gr_model_build(sys, model, &err), GR_OK);
}

static void test_forcing_period(void **state) {
  (void)state;
  gr_system_t sys;
  gr_model_t model;
  load(&sys, &model, 0);
  assert_true(gr_forcing_period_revs(&sys, &model) == 1.0);
  gr_model_free(&model);
  gr_system_free(&sys);
  /* Unbalance on the 50-tooth wheel: back in phase after 50 / gcd(40, 50) = 5 driver revolutions. */
  load(&sys, &model, 20e-6);
  assert_true(gr_forcing_period_revs(&sys, &model) == 5.0);
  gr_model_free(&model);
  gr_system_free(&sys);
}

static void sweep(const gr_system_t *sys, const gr_model_t *model, gr_sweep_direction dir, gr_sweep_t *out) {
  gr_sweep_request_t req = gr_sweep_request_default(sys, 2500 * RPM, 3500 * RPM, 1000 * RPM);
  req.direction = dir;
  req.solver = gr_solver_options_default(GR_SOLVER_RK4);
  req.solver.step = 5e-6;
  /* The lightly damped lateral modes (zeta ~ 0.5 %) need ~200 revolutions to settle after the
   * static start or a speed step; with fewer the stroboscopic points still drift and the honest
   * label is "undetermined". */
  req.transient_revs = 200;
  req.revs = 20;
  req.samples_per_rev = 16;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_sweep_run(sys, model, &req, NULL, NULL, out, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

static void test_sweep_up_down(void **state) {
  (void)state;
  gr_system_t sys;
  gr_model_t model;
  load(&sys, &model, 0);
  gr_sweep_t up, down, again;
  sweep(&sys, &model, GR_SWEEP_UP, &up);
  sweep(&sys, &model, GR_SWEEP_DOWN, &down);
  sweep(&sys, &model, GR_SWEEP_UP, &again);
  assert_int_equal(up.n_points, 2);
  assert_string_equal(up.probe, "mesh.dte");
  for (size_t k = 0; k < 2; ++k) {
    const gr_sweep_point_t *u = &up.points[k], *d = &down.points[1 - k];
    print_message("%.0f rpm: up %s, down %s\n", u->speed / RPM, u->evidence, d->evidence);
    assert_true(fabs(u->speed - (2500 + 1000 * (double)k) * RPM) < 1e-9);
    assert_true(fabs(d->speed - u->speed) < 1e-9);
    assert_int_equal(u->status, GR_OK);
    assert_int_equal(u->n_strobe, 21); /* 20 revolutions, one sample per revolution, both ends */
    /* Only the mesh forces this balanced system: period-1 at every speed, whichever way. */
    assert_int_equal(u->label, GR_STATE_PERIODIC);
    assert_int_equal(u->period, 1);
    assert_int_equal(d->label, GR_STATE_PERIODIC);
    /* Up and down reach the same periodic orbit (no coexisting attractor here). */
    assert_true(fabs(u->rms - d->rms) < 1e-3 * u->rms);
    /* Deterministic to the bit. */
    assert_memory_equal(u->strobe, again.points[k].strobe, u->n_strobe * sizeof(double));
    assert_true(u->rms == again.points[k].rms);
  }
  gr_sweep_free(&up);
  gr_sweep_free(&down);
  gr_sweep_free(&again);
  gr_model_free(&model);
  gr_system_free(&sys);
}

/* A record taken before the transient has died is not labelled: the sweep runs the point longer,
 * and if the stroboscopic points still drift it says "undetermined", never "quasi-periodic". */
static void test_unsettled_point(void **state) {
  (void)state;
  gr_system_t sys;
  gr_model_t model;
  load(&sys, &model, 0);
  gr_sweep_request_t req = gr_sweep_request_default(&sys, 3000 * RPM, 3000 * RPM, 100 * RPM);
  req.solver = gr_solver_options_default(GR_SOLVER_RK4);
  req.solver.step = 5e-6;
  req.transient_revs = 0;
  req.revs = 12;
  req.samples_per_rev = 8;
  gr_sweep_t sw;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_sweep_run(&sys, &model, &req, NULL, NULL, &sw, &err), GR_OK);
  assert_int_equal(sw.points[0].status, GR_OK);
  assert_int_equal(sw.points[0].label, GR_STATE_UNDETERMINED);
  assert_non_null(strstr(sw.points[0].evidence, "not settled"));
  gr_sweep_free(&sw);
  gr_model_free(&model);
  gr_system_free(&sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_forcing_period),
      cmocka_unit_test(test_sweep_up_down),
      cmocka_unit_test(test_unsettled_point),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
