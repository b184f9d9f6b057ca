/* Harmonic torque and force excitations (issue 20 item 2; docs/validation.md 1.10, 2.4):
 * (a) a harmonic force of constant amplitude on a linear rotor (Friswell 5.9.1, Rayleigh damped) gives a
 *     steady amplitude equal to the linear FRF (gr_frf) at its frequency;
 * (b) drive torque ripple of order 3 shows a spectral peak at 3 f_r1, named by gr_forcing_frequencies;
 * (c) the forcing period: orders 1 and 1.5 give 2 revolutions; a fixed frequency is periodic only at
 *     speeds where it is commensurate;
 * and a sweep with a fixed frequency: stroboscopic where it is commensurate, maxima elsewhere.
 * (e), the orbits, are in test_harmonic_orbit.c. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gearrotor/analysis.h"
#include "gearrotor/config.h"
#include "gearrotor/gear_orbit.h"
#include "gearrotor/modal.h"
#include "gearrotor/orbit.h"
#include "gearrotor/simulate.h"
#include "gearrotor/sweep.h"
#include "harmonic_fixture.h"

/* One excitation on the study (owned by the system from here). */
static void add_excitation(gr_study_t *study, const char *name, size_t shaft, double position, int dir,
                           double amplitude, double phase, double order, double frequency) {
  gr_system_t *sys = &study->system;
  sys->excitations = realloc(sys->excitations, (sys->n_excitations + 1) * sizeof *sys->excitations);
  assert_non_null(sys->excitations);
  gr_node_excitation_t *e = &sys->excitations[sys->n_excitations++];
  memset(e, 0, sizeof *e);
  snprintf(e->name, sizeof e->name, "%s", name);
  e->shaft = shaft;
  e->position = position;
  e->direction = dir;
  e->harmonic =
      (gr_harmonic_t){.amplitude = amplitude, .phase = phase, .order = order, .frequency = frequency};
}

/* Complex amplitude of a probe at angular frequency w over samples [first, first + n). */
static double complex fourier(const gr_simulation_t *sim, size_t probe, double w, size_t first, size_t n) {
  double complex s = 0;
  for (size_t k = first; k < first + n; ++k)
    s += sim->values[k * sim->n_probes + probe] * cexp(-I * w * sim->t[k]);
  return 2.0 * s / (double)n;
}

/* (a) 200 N at 30 Hz (fixed) in y at disk1 of the Friswell rotor at 4000 rpm (66.7 Hz): 9 cycles in
 * 20 revolutions. The rotor is linear (isotropic linear bearings), so the steady response is
 * Re(H(w) F e^{i phase} e^{i w t}) exactly, with H the FRF of the same model. */
static void test_force_matches_frf(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(GR_SOURCE_DIR "/examples/friswell-5.9.1.yaml", &study);
  study.system.options.rayleigh_alpha = 10; /* 1/s: the transient decays as e^{-5 t} */
  study.system.options.rayleigh_beta = 1e-5;
  const double F = 200, phase = 0.4, f_hz = 30;
  add_excitation(&study, "push", 0, 0.5, GR_DIR_Y, F, phase, 0, f_hz);
  build(&study, &model);
  assert_int_equal(model.n_harmonic, 1);
  const double W = study.operating.speed;
  const size_t node = model.disk_node[0], dof_in = gr_dof_index(node, GR_DIR_Y);
  const size_t dof_out[2] = {dof_in, gr_dof_index(model.disk_node[1], GR_DIR_Y)};

  gr_simulate_request_t req = gr_simulate_request_default(W, &study.solver, &study.simulate);
  req.forces = gr_forces_options_default();
  req.forces.gravity = false;
  req.full_model = true; /* gr_frf works on the full model */
  req.solver = gr_solver_options_default(GR_SOLVER_NEWMARK);
  req.solver.step = 1.0 / (64 * f_hz * 20); /* 1280 steps per forcing cycle */
  req.transient_revs = 200;                 /* 3 s: e^{-15} */
  req.revs = 20;
  req.samples_per_rev = 45; /* 100 samples per forcing cycle */
  gr_probe_t probes[2] = {{.kind = GR_PROBE_DOF, .index = dof_out[0], .name = "disk1.y", .unit = "m"},
                          {.kind = GR_PROBE_DOF, .index = dof_out[1], .name = "disk2.y", .unit = "m"}};
  req.probes = probes;
  req.n_probes = 2;
  gr_simulation_t sim;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_simulate(&study.system, &model, &req, &sim, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  const double w = 2 * GR_PI * f_hz;
  for (int p = 0; p < 2; ++p) {
    gr_frf_t frf;
    const double f1[1] = {f_hz};
    st = gr_frf(&model, W, dof_in, dof_out[p], f1, 1, &frf, &err);
    if (st != GR_OK)
      print_error("%s\n", err.text);
    assert_int_equal(st, GR_OK);
    const double complex want = frf.H[0] * F * cexp(I * phase);
    const double complex got = fourier(&sim, (size_t)p, w, 0, sim.n_samples - 1);
    const double rel_amp = fabs(cabs(got) - cabs(want)) / cabs(want);
    const double rel = cabs(got - want) / cabs(want);
    print_message("%s: amplitude %.6e m, F |H| %.6e m: amplitude error %.2e, complex %.2e\n", probes[p].name,
                  cabs(got), cabs(want), rel_amp, rel);
    assert_true(rel_amp < 1e-3);
    assert_true(rel < 2e-3);
    gr_frf_free(&frf);
  }
  gr_simulation_free(&sim);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* (c) periods. */
static void test_forcing_period(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load_seed(&study);
  add_drive_ripple(&study, 5, 0, 1, 0);
  add_drive_ripple(&study, 3, 0, 1.5, 0);
  build(&study, &model);
  assert_int_equal(model.n_harmonic, 2);
  const gr_system_t *sys = &study.system;
  assert_true(gr_forcing_period_revs(sys, &model) == 2.0);
  assert_true(gr_forcing_is_periodic(sys, &model));
  assert_true(gr_forcing_is_periodic_at(sys, &model, 3000 * RPM));
  assert_true(gr_forcing_period_revs_at(sys, &model, 3000 * RPM) == 2.0);
  /* The mesh (1/40 rev) and the orders 1, 3/2: the least common period is 2 revolutions. */
  assert_true(fabs(gr_forcing_least_period_revs(sys, &model) - 2.0) < 1e-12);
  gr_model_free(&model);
  gr_study_free(&study);

  /* Order 0.5 on the driven shaft (spin 40/50 of the driver): driver order 0.4 = 2/5, 5 revolutions. */
  load_seed(&study);
  add_excitation(&study, "rock", 1, 0.15, GR_DIR_RZ, 1, 0, 0.5, 0);
  build(&study, &model);
  assert_true(gr_forcing_period_revs(&study.system, &model) == 5.0);
  gr_model_free(&model);
  gr_study_free(&study);

  /* A fixed 75 Hz excitation: at 3000 rpm (50 Hz) it is 3/2 of the driver, period 2 revolutions; at
   * 3100 rpm 75 / 51.67 = 45/31, beyond the denominator 16: not periodic; without a speed, never. */
  load_seed(&study);
  add_excitation(&study, "hum", 0, 0.15, GR_DIR_X, 10, 0, 0, 75);
  build(&study, &model);
  sys = &study.system;
  assert_true(gr_forcing_has_fixed_frequency(&model));
  assert_false(gr_forcing_is_periodic(sys, &model));
  assert_true(gr_forcing_is_periodic_at(sys, &model, 3000 * RPM));
  assert_true(gr_forcing_period_revs_at(sys, &model, 3000 * RPM) == 2.0);
  assert_false(gr_forcing_is_periodic_at(sys, &model, 3100 * RPM));
  assert_true(gr_forcing_period_revs_at(sys, &model, 3100 * RPM) == 0.0);
  /* The orbit adapter refuses it (its period in revolutions changes with speed). */
  gr_gear_orbit_t *g = NULL;
  gr_error_t err;
  gr_error_init(&err);
  const gr_gear_orbit_opts_t o = gr_gear_orbit_opts_default();
  assert_int_equal(gr_gear_orbit_create(&study, &model, &o, &g, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "fixed frequency"));
  assert_null(g);
  /* The line is named after the excitation. */
  gr_base_freq_t bases[16];
  const size_t n = gr_forcing_frequencies(sys, &model, 3000 * RPM, bases, 16);
  bool found = false;
  for (size_t i = 0; i < n; ++i)
    found = found || (!strcmp(bases[i].name, "hum") && fabs(bases[i].freq - 75) < 1e-12);
  assert_true(found);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* (b) drive torque ripple of order 3 (20 N m) at 3000 rpm: the pinion's torsion shows a peak at
 * 3 f_r1 = 150 Hz, and the spectrum names it from gr_forcing_frequencies' line "drive1". */
static void test_ripple_spectral_peak(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load_seed(&study);
  study.system.meshes[0].backlash = 0; /* keep the teeth in contact: a clean linear-ish response */
  add_drive_ripple(&study, 20, 0, 3, 0);
  build(&study, &model);
  const double W = 3000 * RPM, fr = W / (2 * GR_PI);
  gr_base_freq_t bases[16];
  const size_t nb = gr_forcing_frequencies(&study.system, &model, W, bases, 16);
  size_t line = nb;
  for (size_t i = 0; i < nb; ++i)
    if (!strcmp(bases[i].name, "drive1"))
      line = i;
  assert_true(line < nb);
  assert_true(fabs(bases[line].freq - 3 * fr) < 1e-9);

  gr_simulate_request_t req = gr_simulate_request_default(W, &study.solver, &study.simulate);
  req.transient_revs = 10;
  req.revs = 16;
  req.samples_per_rev = 256;
  gr_probe_t probe;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_probe_lookup(&study.system, &model, "mesh.dte", &probe, &err), GR_OK);
  req.probes = &probe;
  req.n_probes = 1;
  gr_simulation_t sim;
  gr_status st = gr_simulate(&study.system, &model, &req, &sim, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  const size_t n = sim.n_samples - 1; /* 16 whole revolutions */
  gr_spectrum_plan_t *plan = NULL;
  assert_int_equal(gr_spectrum_plan_create(n, GR_WINDOW_RECT, &plan, &err), GR_OK);
  gr_spectrum_t spec = {0};
  assert_int_equal(gr_spectrum_compute(plan, sim.values, req.samples_per_rev * fr, true, &spec, &err), GR_OK);
  gr_peak_options_t po;
  gr_peak_options_default(&po);
  po.rel_threshold = 1e-9; /* the mesh lines are far larger */
  gr_peak_t *peaks = NULL;
  size_t n_peaks = 0;
  assert_int_equal(gr_spectrum_find_peaks(&spec, &po, &peaks, &n_peaks, &err), GR_OK);
  /* Only the ripple line's name, so the peak's name says which base it is. */
  gr_naming_options_t no;
  gr_naming_options_default(&no);
  assert_int_equal(gr_spectrum_name_peaks(&spec, peaks, n_peaks, &bases[line], 1, &no, &err), GR_OK);
  bool found = false;
  double amp = 0;
  for (size_t i = 0; i < n_peaks; ++i)
    if (fabs(peaks[i].freq - 3 * fr) < spec.df && !strcmp(peaks[i].name, "drive1")) {
      found = true;
      amp = peaks[i].amp;
    }
  /* Without the ripple that bin is below the noise of the mesh response; with it, a peak. */
  const size_t bin = (size_t)lround(3 * fr / spec.df);
  print_message("3 f_r1 = %.3f Hz: peak %s, amplitude %.4e m (bins beside: %.3e, %.3e m)\n", 3 * fr,
                found ? "drive1" : "(none)", amp, spec.amp[bin - 2], spec.amp[bin + 2]);
  assert_true(found);
  assert_true(amp > 10 * spec.amp[bin - 2] && amp > 10 * spec.amp[bin + 2]);
  free(peaks);
  gr_spectrum_free(&spec);
  gr_spectrum_plan_destroy(plan);
  gr_simulation_free(&sim);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* The worked example of docs/study-format.md, through the study format (as --set gives it): its
 * lines at 3000 rpm, its periods, and the ripple's direction along the mean torques. */
static void test_worked_example(void **state) {
  (void)state;
  const gr_config_override_t ov[] = {
      {"shafts.driver.element_length", "100 mm"},
      {"shafts.driven.element_length", "100 mm"},
      {"drive.harmonics", "[{amplitude: 5 N*m, phase: 30 deg, order: 2}]"},
      {"load", "{harmonics: [{amplitude: 2 N*m, frequency: 50 Hz}]}"},
      {"excitations", "[{name: rattle, gear: wheel, direction: y, amplitude: 200 N, order: 1}, "
                      "{name: tilt, shaft: driven, position: 100 mm, direction: theta_x, amplitude: 3 N*m, "
                      "order: 0.5}]"}};
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st =
      gr_config_load_overrides(GR_SOURCE_DIR "/examples/seed-baseline.yaml", ov, 5, &study, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  assert_int_equal(study.system.drive.n_harmonics, 1);
  assert_true(fabs(study.system.drive.harmonics[0].phase - 30 * GR_PI / 180) < 1e-15);
  assert_int_equal(study.system.n_excitations, 2);
  build(&study, &model);
  assert_int_equal(model.n_harmonic, 4);
  const gr_system_t *sys = &study.system;
  const double W = 3000 * RPM;
  gr_base_freq_t bases[16];
  const size_t n = gr_forcing_frequencies(sys, &model, W, bases, 16);
  const char *names[4] = {"drive1", "load1", "rattle", "tilt"};
  const double want[4] = {100, 50, 40, 20};
  for (int k = 0; k < 4; ++k) {
    bool found = false;
    for (size_t i = 0; i < n; ++i)
      found = found || (!strcmp(bases[i].name, names[k]) && fabs(bases[i].freq - want[k]) < 1e-9);
    assert_true(found);
  }
  assert_true(gr_forcing_period_revs_at(sys, &model, W) == 5.0);
  assert_false(gr_forcing_is_periodic_at(sys, &model, 3100 * RPM));
  assert_false(gr_forcing_is_periodic(sys, &model));
  assert_true(gr_forcing_period_revs(sys, &model) == 5.0); /* the orders alone */
  /* The ripple acts along the mean torque: the same sign as the static torque load at its DOF. */
  for (int k = 0; k < 2; ++k) {
    const gr_harmonic_load_t *h = &model.harmonic[k];
    assert_int_equal(h->dir, GR_DIR_RZ);
    const double mean = model.f_torque[gr_dof_index(h->node, GR_DIR_RZ)];
    assert_true(mean != 0 && h->amplitude * mean > 0);
  }
  /* The excitations sit at the wheel's node and at the node placed at 100 mm on the driven shaft. */
  assert_int_equal(model.harmonic[2].node, model.gear_node[1]);
  assert_int_equal(model.harmonic[3].node, gr_model_node_at(&model, 1, 0.1));
  assert_true(fabs(model.nodes[model.harmonic[3].node].position - 0.1) < 1e-12);
  assert_int_equal(model.harmonic[3].dir, GR_DIR_RX);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* A sweep with a fixed 75 Hz excitation: at 3000 rpm it is commensurate (3/2 of the driver) and the
 * point takes stroboscopic sections every 2 revolutions; at 3100 rpm it is not, and the point takes
 * its sections at the probe's maxima, as with ball passage. Shooting is refused (fixed frequency) and
 * the points are simulated. */
static void test_sweep_sections_with_fixed_frequency(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load_seed(&study);
  add_excitation(&study, "hum", 0, 0.15, GR_DIR_Y, 50, 0, 0, 75);
  build(&study, &model);
  gr_sweep_request_t req = gr_sweep_request_default(&study, 3000 * RPM, 3100 * RPM, 100 * RPM);
  req.solver = gr_solver_options_default(GR_SOLVER_RK4);
  req.solver.step = 5e-6;
  req.transient_revs = 8;
  req.revs = 8;
  req.samples_per_rev = 8;
  gr_sweep_t sw;
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &sw, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  assert_int_equal(sw.n_points, 2);
  print_message("3000 rpm: %s every %g rev (%s); 3100 rpm: %s (%s)\n",
                gr_section_kind_name(sw.points[0].section), sw.points[0].section_period_revs,
                sw.points[0].evidence, gr_section_kind_name(sw.points[1].section), sw.points[1].evidence);
  assert_int_equal(sw.points[0].status, GR_OK);
  assert_int_equal(sw.points[0].section, GR_SECTION_STROBE);
  assert_true(sw.points[0].section_period_revs == 2.0);
  /* the sweep's header says what its first point strobes at, not the period without the 75 Hz (1) */
  assert_true(sw.strobe_period_revs == 2.0);
  assert_true(gr_forcing_strobe_revs(&study.system, &model, 3100 * RPM) ==
              gr_forcing_period_revs(&study.system, &model));
  assert_false(sw.points[0].from_orbit); /* shooting refused the fixed frequency: simulated */
  /* The spectrum names the 75 Hz line after the excitation. */
  bool named = false;
  for (size_t i = 0; i < sw.points[0].n_peaks; ++i)
    named =
        named || (!strcmp(sw.points[0].peaks[i].name, "hum") && fabs(sw.points[0].peaks[i].freq - 75) < 2);
  assert_true(named);
  assert_int_equal(sw.points[1].status, GR_OK);
  assert_int_equal(sw.points[1].section, GR_SECTION_MAXIMA);
  gr_sweep_free(&sw);
  gr_model_free(&model);
  gr_study_free(&study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_force_matches_frf),
      cmocka_unit_test(test_forcing_period),
      cmocka_unit_test(test_ripple_spectral_peak),
      cmocka_unit_test(test_worked_example),
      cmocka_unit_test(test_sweep_sections_with_fixed_frequency),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
