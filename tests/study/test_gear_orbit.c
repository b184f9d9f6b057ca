/* Periodic orbits of the gear model (coarse seed system, 60 DOF, no unbalance: the forcing period is
 * one mesh period): the least forcing period, and at 3000 rpm (period-1 in the baseline sweep,
 * docs/paper-table3.md) shooting from the simulated state converges with all Floquet multipliers
 * inside the unit circle; with 10 um of transmission error the period doubling the sweep shows near
 * 5400 rpm is located within its 100 rpm step (issue 9 acceptance). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gearrotor/config.h"
#include "gearrotor/gear_orbit.h"
#include "gearrotor/simulate.h"

static const double RPM = 2 * GR_PI / 60;

static void load(gr_study_t *study, gr_model_t *model, double wheel_e) {
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/seed-baseline.yaml", study, &err), GR_OK);
  for (size_t s = 0; s < study->system.n_shafts; ++s)
    study->system.shafts[s].element_length = 0.1; /* 60 DOF: RK4 stable at 5e-6 s */
  study->system.gears[1].eccentricity = wheel_e;
  assert_int_equal(gr_study_build_model(study, model, &err), GR_OK);
}

static void test_least_period(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  /* Mesh only: one mesh period, 1/40 of a driver revolution (the sweep's strobe stays 1 rev). */
  assert_true(fabs(gr_forcing_least_period_revs(&study.system, &model) - 1.0 / 40) < 1e-15);
  assert_true(gr_forcing_period_revs(&study.system, &model) == 1.0);
  assert_true(fabs(gr_forcing_coefficient_period_revs(&study.system, &model) - 1.0 / 40) < 1e-15);
  gr_model_free(&model);
  gr_study_free(&study);
  load(&study, &model, 20e-6);
  assert_true(gr_forcing_least_period_revs(&study.system, &model) == 5.0);
  /* The unbalance is additive: the linearised forces still repeat every mesh period. */
  assert_true(fabs(gr_forcing_coefficient_period_revs(&study.system, &model) - 1.0 / 40) < 1e-15);
  gr_model_free(&model);
  gr_study_free(&study);
}

static void test_period1_orbit_at_3000rpm(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  gr_error_t err;
  gr_error_init(&err);
  gr_gear_orbit_t *g = NULL;
  const gr_gear_orbit_opts_t o = gr_gear_orbit_opts_default();
  assert_int_equal(gr_gear_orbit_create(&study, &model, &o, &g, &err), GR_OK);
  const gr_orbit_problem_t *pb = gr_gear_orbit_problem(g);
  assert_int_equal(pb->n, 2 * model.n_dof);
  double *y = calloc(pb->n, sizeof *y);
  assert_int_equal(gr_gear_orbit_start(g, 3000 * RPM, 50, y, &err), GR_OK);
  gr_orbit_point_t pt;
  const int rc = gr_orbit_shoot(pb, 1, 3000 * RPM, y, NULL, &pt, &err);
  if (rc != GR_OK)
    fprintf(stderr, "%s\n", err.text);
  assert_int_equal(rc, GR_OK);
  double dmax = 0, ymax = 0;
  for (size_t i = 0; i < pb->n; ++i) {
    dmax = fmax(dmax, fabs(pt.y[i] - y[i]) / pb->scale[i]);
    ymax = fmax(ymax, fabs(pt.y[i]) / pb->scale[i]);
  }
  printf("3000 rpm: %zu Newton iterations, residual %.3g, max |mu| %.6f (mu1 %.6f%+.6fi), "
         "dte %.6g m, start off by %.3g (scaled)\n",
         pt.iterations, pt.residual, pt.max_abs_mu, pt.mu_re[0], pt.mu_im[0], pt.probes[0], dmax);
  assert_true(pt.residual < 1e-9);
  assert_true(pt.stable && pt.max_abs_mu < 1);
  free(y);
  gr_orbit_point_free(&pt);
  gr_gear_orbit_free(g);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* 20 um of unbalance on the wheel: a forcing period of 5 revolutions, 200 mesh periods. The adapter
 * offers the mesh period as the sub-period, shooting keeps the estimated monodromy, and the orbit is
 * the true map's: one more flow of the period from it returns to it. */
static void test_unbalance_orbit_from_subperiod_estimate(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 20e-6);
  gr_error_t err;
  gr_error_init(&err);
  gr_gear_orbit_t *g = NULL;
  const gr_gear_orbit_opts_t o = gr_gear_orbit_opts_default();
  assert_int_equal(gr_gear_orbit_create(&study, &model, &o, &g, &err), GR_OK);
  const gr_orbit_problem_t *pb = gr_gear_orbit_problem(g);
  assert_int_equal(pb->sub_periods, 200);
  assert_non_null(pb->sub_flow);
  double *y = calloc(pb->n, sizeof *y), *y1 = calloc(pb->n, sizeof *y1);
  assert_int_equal(gr_gear_orbit_start(g, 3000 * RPM, 2, y, &err), GR_OK);
  gr_orbit_point_t pt;
  assert_int_equal(gr_orbit_shoot(pb, 1, 3000 * RPM, y, NULL, &pt, &err), GR_OK);
  assert_true(pt.mono_estimated);
  assert_true(pt.contraction < 0.2);
  assert_true(pt.stable && pt.max_abs_mu > 0.3 && pt.max_abs_mu < 0.98);
  assert_int_equal(pb->flow(pb->ctx, 3000 * RPM, pt.y, y1, NULL, &err), GR_OK);
  double r = 0;
  for (size_t i = 0; i < pb->n; ++i)
    r = fmax(r, fabs(y1[i] - pt.y[i]) / pb->scale[i]);
  assert_true(r < 1e-9);
  free(y);
  free(y1);
  gr_orbit_point_free(&pt);
  gr_gear_orbit_free(g);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* 10 um of first-harmonic transmission error: the sweep (docs/paper-table3.md, 100 rpm steps) is
 * period-1 at 5300 rpm and locked to 0.5 f_m from 5400 rpm. Continuation must locate a period
 * doubling of the mesh-period orbit inside that step, with no other bifurcation before it. */
static void test_te_variant_period_doubling(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  const gr_config_override_t ov[] = {
      {"shafts.driver.element_length", "100 mm"},
      {"shafts.driven.element_length", "100 mm"},
      {"meshes.mesh.transmission_error", "{harmonics: [{cos: 10 um, sin: 0 um}]}"}};
  assert_int_equal(
      gr_config_load_overrides(GR_SOURCE_DIR "/examples/seed-baseline.yaml", ov, 3, &study, &err), GR_OK);
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  gr_gear_orbit_t *g = NULL;
  assert_int_equal(gr_gear_orbit_create(&study, &model, NULL, &g, &err), GR_OK);
  gr_orbit_problem_t pb = *gr_gear_orbit_problem(g);
  double *y = calloc(pb.n, sizeof *y);
  assert_int_equal(gr_gear_orbit_start(g, 5200 * RPM, 100, y, &err), GR_OK);
  pb.p_scale = 300 * RPM;
  gr_orbit_cont_opts_t o = gr_orbit_cont_opts_default(5200 * RPM, 5500 * RPM);
  o.ds = 50.0 / 300;
  o.switch_doubling = false;
  gr_orbit_diagram_t d;
  const int rc = gr_orbit_continue(&pb, y, &o, NULL, NULL, &d, &err);
  if (rc != GR_OK)
    fprintf(stderr, "%s\n", err.text);
  assert_int_equal(rc, GR_OK);
  assert_int_equal(d.n_bifs, 1);
  const gr_orbit_bif_t *b = &d.bifs[0];
  printf("TE 10 um: %s at %.1f rpm (mu %.4f), %zu points, %s\n", gr_bif_type_name(b->type), b->p / RPM,
         b->mu_re, d.n_points, d.stop_reason);
  assert_int_equal(b->type, GR_BIF_PERIOD_DOUBLING);
  assert_true(b->p > 5300 * RPM && b->p < 5400 * RPM);
  for (size_t i = 0; i < d.n_points; ++i)
    assert_true(d.points[i].stable == (d.points[i].p < b->p));
  gr_orbit_diagram_free(&d);
  free(y);
  gr_gear_orbit_free(g);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* The fine model (25 mm elements, 156 DOF) with RK4 at 2.5e-6 s: the full model's RK4 limit is far below
 * that step (1.7e-7 s), so the orbit runs on the reduced model (opts.reduced), in its coordinates. The
 * states given and returned stay physical: the orbit's physical state projects back onto itself, and
 * gr_simulate from it (the same reduced model and step) returns after one mesh period. */
static void test_reduced_model_orbit(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/seed-baseline.yaml", &study, &err), GR_OK);
  study.solver.kind = GR_SOLVER_RK4;
  study.solver.step = 2.5e-6;
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  assert_non_null(model.reduced);
  const size_t nr = model.reduced->model.n_dof, n = model.n_dof;
  gr_gear_orbit_opts_t o = gr_gear_orbit_opts_default();
  o.h = 2.5e-6;
  gr_gear_orbit_t *g = NULL;
  double *y = calloc(2 * n, sizeof *y);
  assert_int_equal(gr_gear_orbit_create(&study, &model, &o, &g, &err), GR_OK);
  assert_null(gr_gear_orbit_reduced(g));
  assert_int_equal(gr_gear_orbit_start(g, 3000 * RPM, 2, y, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "stability limit"));
  gr_gear_orbit_free(g);

  gr_error_init(&err);
  o.reduced = true;
  assert_int_equal(gr_gear_orbit_create(&study, &model, &o, &g, &err), GR_OK);
  assert_ptr_equal(gr_gear_orbit_reduced(g), model.reduced);
  const gr_orbit_problem_t *pb = gr_gear_orbit_problem(g);
  assert_int_equal(pb->n, 2 * nr);
  assert_int_equal(gr_gear_orbit_start(g, 3000 * RPM, 2, y, &err), GR_OK);
  gr_orbit_point_t pt;
  const int rc = gr_orbit_shoot(pb, 1, 3000 * RPM, y, NULL, &pt, &err);
  if (rc != GR_OK)
    fprintf(stderr, "%s\n", err.text);
  assert_int_equal(rc, GR_OK);
  assert_true(pt.residual < 1e-9);
  assert_true(pt.stable);

  double *x = calloc(n, sizeof *x), *v = calloc(n, sizeof *v), *y2 = calloc(pb->n, sizeof *y2);
  gr_gear_orbit_physical(g, pt.y, x, v);
  assert_int_equal(gr_gear_orbit_state_of(g, 3000 * RPM, x, v, y2, &err), GR_OK);
  for (size_t i = 0; i < pb->n; ++i)
    assert_true(fabs(y2[i] - pt.y[i]) <= 1e-9 * pb->scale[i]);

  gr_simulate_request_t req = gr_simulate_request_default(3000 * RPM, &study.solver, &study.simulate);
  req.x0 = x;
  req.v0 = v;
  req.transient_revs = 0;
  req.revs = 1.0 / 40;
  req.samples_per_rev = 40 * 32;
  gr_probe_t dte;
  assert_int_equal(gr_probe_lookup(&study.system, &model, "mesh.dte", &dte, &err), GR_OK);
  req.probes = &dte;
  req.n_probes = 1;
  gr_simulation_t sim;
  assert_int_equal(gr_simulate(&study.system, &model, &req, &sim, &err), GR_OK);
  assert_int_equal(sim.n_coordinates, nr);
  const double pp = gr_simulation_peak_to_peak(&sim, 0);
  const double back = fabs(sim.values[sim.n_samples - 1] - sim.values[0]);
  printf("fine model, reduced to %zu coordinates: %zu Newton steps, max |mu| %.4f, dte peak-to-peak %.4g m, "
         "returns to %.3g of it after one mesh period\n",
         nr, pt.iterations, pt.max_abs_mu, pp, back / pp);
  assert_true(pp > 1e-8);
  assert_true(back < 1e-4 * pp);
  gr_simulation_free(&sim);
  GR_FREE_ALL(x, v, y2, y);
  gr_orbit_point_free(&pt);
  gr_gear_orbit_free(g);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* 20 um of unbalance on both gears (forcing period 5 revolutions, 200 mesh periods): the guess from the
 * balanced orbit and its first-order unbalance response (flows of one mesh period, one monodromy) is
 * the orbit Newton finds on the whole period, seen by the probe, to 1e-5 of its peak-to-peak, and the
 * true flow of the period from it comes back to it; without unbalance there is nothing to guess. */
static void test_unbalance_guess(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 20e-6);
  study.system.gears[0].eccentricity = 20e-6;
  gr_model_free(&model);
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  gr_gear_orbit_opts_t o = gr_gear_orbit_opts_default();
  o.reduced = true;
  gr_gear_orbit_t *g = NULL;
  assert_int_equal(gr_gear_orbit_create(&study, &model, &o, &g, &err), GR_OK);
  const gr_orbit_problem_t *pb = gr_gear_orbit_problem(g);
  const size_t n = pb->n;
  double *ys = calloc(n, sizeof *ys), *yg = calloc(n, sizeof *yg), *y1 = calloc(n, sizeof *y1),
         *mono = calloc(n * n, sizeof *mono);
  assert_int_equal(gr_gear_orbit_static(g, 3000 * RPM, ys, &err), GR_OK);
  gr_gear_orbit_guess_t info;
  assert_int_equal(gr_gear_orbit_unbalance_guess(g, 3000 * RPM, ys, yg, mono, &info, &err), GR_OK);
  assert_int_equal(info.monodromies, 1);
  assert_true(info.residual <= 1e-11);
  gr_orbit_point_t pt;
  assert_int_equal(gr_orbit_shoot(pb, 1, 3000 * RPM, yg, NULL, &pt, &err), GR_OK);
  double pg = 0, po = 0;
  assert_int_equal(pb->probe(pb->ctx, 3000 * RPM, yg, &pg, &err), GR_OK);
  assert_int_equal(pb->probe(pb->ctx, 3000 * RPM, pt.y, &po, &err), GR_OK);
  /* The dte's peak-to-peak over the balanced orbit's mesh cycle is about 0.7 um at 3000 rpm. */
  assert_int_equal(pb->flow(pb->ctx, 3000 * RPM, yg, y1, NULL, &err), GR_OK);
  double back = 0;
  for (size_t i = 0; i < n; ++i)
    back = fmax(back, fabs(y1[i] - yg[i]) / pb->scale[i]);
  gr_orbit_point_t est;
  assert_int_equal(gr_orbit_point_make(pb, 1, 3000 * RPM, yg, mono, true, &est, &err), GR_OK);
  printf("unbalance guess: %zu flows, probe %.3g m off the shot orbit, period's flow returns to %.3g "
         "(scaled); max |mu| %.4f estimated, %.4f shot\n",
         info.flows, fabs(pg - po), back, est.max_abs_mu, pt.max_abs_mu);
  assert_true(fabs(pg - po) <= 1e-5 * 0.7e-6);
  assert_true(back <= 1e-3);
  assert_true(est.mono_estimated && est.stable);
  assert_true(fabs(est.max_abs_mu - pt.max_abs_mu) <= 0.01);
  gr_orbit_point_free(&est);
  gr_orbit_point_free(&pt);
  gr_gear_orbit_free(g);
  gr_model_free(&model);
  gr_study_free(&study);

  load(&study, &model, 0);
  assert_int_equal(gr_gear_orbit_create(&study, &model, &o, &g, &err), GR_OK);
  gr_error_init(&err);
  assert_int_equal(gr_gear_orbit_static(g, 3000 * RPM, ys, &err), GR_OK);
  assert_int_equal(gr_gear_orbit_unbalance_guess(g, 3000 * RPM, ys, yg, NULL, &info, &err), GR_E_INPUT);
  GR_FREE_ALL(ys, yg, y1, mono);
  gr_gear_orbit_free(g);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* Ball bearings: the forcing has no period, an explicit error. */
static void test_ball_bearings_refused(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/seed-ball-bearings.yaml", &study, &err), GR_OK);
  for (size_t s = 0; s < study.system.n_shafts; ++s)
    study.system.shafts[s].element_length = 0.1;
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  gr_gear_orbit_t *g = NULL;
  assert_int_equal(gr_gear_orbit_create(&study, &model, NULL, &g, &err), GR_E_INPUT);
  assert_null(g);
  assert_non_null(strstr(err.text, "not periodic"));
  gr_model_free(&model);
  gr_study_free(&study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_least_period),
      cmocka_unit_test(test_period1_orbit_at_3000rpm),
      cmocka_unit_test(test_unbalance_orbit_from_subperiod_estimate),
      cmocka_unit_test(test_te_variant_period_doubling),
      cmocka_unit_test(test_reduced_model_orbit),
      cmocka_unit_test(test_unbalance_guess),
      cmocka_unit_test(test_ball_bearings_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
