/* Time responses on the reduced model (model->reduced, src/model/reduce.c) against the full model, on
 * the paper's coarse study (examples/paper-speed-sweep.yaml, RK4 at its 5e-6 s). */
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
#include "gearrotor/simulate.h"

static const double RPM = 2 * GR_PI / 60;

static void load(gr_study_t *study, gr_model_t *model) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", study, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  /* The coarse mesh (100 mm elements, 60 DOF, RK4 at 5e-6 s) this test was written for; the example
   * itself runs the fine model. */
  for (size_t s = 0; s < study->system.n_shafts; ++s)
    study->system.shafts[s].element_length = 0.1;
  study->solver.step = 5e-6;
  study->solver.reduction = GR_REDUCTION_AUTO;
  study->system.gears[0].eccentricity = 20e-6; /* an unbalance drives the lateral DOF at the shaft speed */
  st = gr_study_build_model(study, model, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  assert_non_null(model->reduced);
}

static void run(const gr_study_t *study, const gr_model_t *model, gr_simulate_request_t *req, bool full,
                gr_simulation_t *sim) {
  gr_error_t err;
  gr_error_init(&err);
  req->full_model = full;
  gr_status st = gr_simulate(&study->system, model, req, sim, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  assert_int_equal(sim->n_coordinates, full ? model->n_dof : model->reduced->model.n_dof);
}

/* Largest sample difference of a probe between two runs, relative to its peak-to-peak. */
static double max_rel_diff(const gr_simulation_t *a, const gr_simulation_t *b, size_t p) {
  double d = 0;
  for (size_t k = 0; k < a->n_samples; ++k)
    d = fmax(d, fabs(a->values[k * a->n_probes + p] - b->values[k * b->n_probes + p]));
  return d / gr_simulation_peak_to_peak(a, p);
}

/* (b) Linear response (linear mesh at k0 and in-contact bearings, no backlash, clearance or
 * stiffness variation; unbalance, gravity and torques on) at 3000 rpm: every gear DOF (boundary,
 * read directly) and an interior DOF (mid-span of the driven shaft, recovered as T q) agree sample by
 * sample within 0.5 % of their peak-to-peak. The bound follows from the 0.5 % frequency check: the
 * response is dominated by modes far below the 16 kHz limit, where the reduced model is exact to
 * ~1e-4 (test_reduce), so 0.5 % leaves a wide margin against a wrong remap (tens of %). */
static void test_linear_response(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model);
  gr_simulate_request_t req =
      gr_simulate_request_default(study.operating.speed, &study.solver, &study.simulate);
  req.speed = 3000 * RPM;
  req.forces.mesh_nonlinear = req.forces.mesh_time_varying = req.forces.bearings_nonlinear = false;
  req.transient_revs = 30;
  req.revs = 5;
  req.samples_per_rev = 64;
  gr_probe_t probes[13];
  gr_probe_t *def = NULL;
  size_t n_def = 0;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_probes_default(&study.system, &model, &def, &n_def, &err), GR_OK);
  memcpy(probes, def, 12 * sizeof *probes); /* the two gears' six DOF */
  free(def);
  const size_t mid = gr_model_node_at(&model, 1, 0.075);
  probes[12] =
      (gr_probe_t){.kind = GR_PROBE_DOF, .index = gr_dof_index(mid, GR_DIR_Y), .name = "driven@75mm.y"};
  assert_true(model.reduced->reduced_index[probes[12].index] == SIZE_MAX);
  req.probes = probes;
  req.n_probes = 13;
  gr_simulation_t full, red;
  run(&study, &model, &req, true, &full);
  run(&study, &model, &req, false, &red);
  for (size_t p = 0; p < 13; ++p) {
    const double d = max_rel_diff(&full, &red, p);
    if (!(d <= 0.005))
      print_error("%s: max difference %.3g of the peak-to-peak\n", probes[p].name, d);
    assert_true(d <= 0.005);
  }
  /* The final states are physical (continuation): the interior DOF too. */
  for (size_t i = 0; i < model.n_dof; ++i)
    assert_true(fabs(full.x_final[i] - red.x_final[i]) <= 1e-2 * fabs(full.x_final[i]) + 1e-9);
  gr_simulation_free(&full);
  gr_simulation_free(&red);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* (c) A nonlinear sweep point (backlash, bearing clearance, time-varying mesh stiffness; the study
 * as it stands at 3100 rpm, one of the paper's Figure 2 speeds): the RMS of mesh.dte and the
 * stroboscopic samples (one per revolution) agree within 1 % of the probe's spread (peak-to-peak
 * over the record; the strobe samples of a periodic state have no spread of their own). */
static void test_nonlinear_point(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model);
  gr_simulate_request_t req =
      gr_simulate_request_default(study.operating.speed, &study.solver, &study.simulate);
  req.speed = 3100 * RPM;
  req.transient_revs = 60;
  req.revs = 10;
  req.samples_per_rev = 64;
  gr_probe_t probe;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_probe_lookup(&study.system, &model, "mesh.dte", &probe, &err), GR_OK);
  req.probes = &probe;
  req.n_probes = 1;
  gr_simulation_t full, red;
  run(&study, &model, &req, true, &full);
  run(&study, &model, &req, false, &red);
  const double spread = gr_simulation_peak_to_peak(&full, 0);
  assert_true(spread > 0);
  const double r_full = gr_simulation_rms(&full, 0), r_red = gr_simulation_rms(&red, 0);
  print_message("mesh.dte rms full %.6e, reduced %.6e, spread %.6e\n", r_full, r_red, spread);
  assert_true(fabs(r_full - r_red) <= 0.01 * spread);
  for (size_t k = 0; k < full.n_samples; k += 64)
    assert_true(fabs(full.values[k] - red.values[k]) <= 0.01 * spread);
  gr_simulation_free(&full);
  gr_simulation_free(&red);
  gr_model_free(&model);
  gr_study_free(&study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_linear_response),
      cmocka_unit_test(test_nonlinear_point),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
