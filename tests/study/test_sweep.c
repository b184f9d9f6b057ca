/* Speed sweeps: order of the points, continuation, stroboscopic sampling at the least common
 * forcing period, labels, and determinism (the same sweep gives the same numbers bit for bit). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gearrotor/config.h"
#include "gearrotor/sweep.h"

static const double RPM = 2 * GR_PI / 60;

static void load(gr_study_t *study, gr_model_t *model, double driven_e) {
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/seed-baseline.yaml", study, &err), GR_OK);
  for (size_t s = 0; s < study->system.n_shafts; ++s)
    study->system.shafts[s].element_length = 0.1; /* 60 DOF: RK4 stable at 5e-6 s */
  study->system.gears[1].eccentricity = driven_e;
  assert_int_equal(gr_study_build_model(study, model, &err), GR_OK);
}

static void test_forcing_period(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  assert_true(gr_forcing_period_revs(&study.system, &model) == 1.0);
  gr_model_free(&model);
  gr_study_free(&study);
  /* Unbalance on the 50-tooth wheel: back in phase after 50 / gcd(40, 50) = 5 driver revolutions. */
  load(&study, &model, 20e-6);
  assert_true(gr_forcing_period_revs(&study.system, &model) == 5.0);
  gr_model_free(&model);
  gr_study_free(&study);
}

static void sweep(const gr_study_t *study, const gr_model_t *model, gr_sweep_direction dir, gr_sweep_t *out) {
  gr_sweep_request_t req = gr_sweep_request_default(study, 2500 * RPM, 3500 * RPM, 1000 * RPM);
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
  gr_status st = gr_sweep_run(study, model, NULL, &req, NULL, NULL, out, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

static void test_sweep_up_down(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  gr_sweep_t up, down, again;
  sweep(&study, &model, GR_SWEEP_UP, &up);
  sweep(&study, &model, GR_SWEEP_DOWN, &down);
  sweep(&study, &model, GR_SWEEP_UP, &again);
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
  gr_study_free(&study);
}

/* A record taken before the transient has died is not labelled: the sweep runs the point longer,
 * and if the stroboscopic points still drift it says "undetermined", never "quasi-periodic". */
static void test_unsettled_point(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  gr_sweep_request_t req = gr_sweep_request_default(&study, 3000 * RPM, 3000 * RPM, 100 * RPM);
  req.solver = gr_solver_options_default(GR_SOLVER_RK4);
  req.solver.step = 5e-6;
  req.transient_revs = 0;
  req.revs = 12;
  req.samples_per_rev = 8;
  gr_sweep_t sw;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &sw, &err), GR_OK);
  assert_int_equal(sw.points[0].status, GR_OK);
  assert_int_equal(sw.points[0].label, GR_STATE_UNDETERMINED);
  assert_non_null(strstr(sw.points[0].evidence, "not settled"));
  gr_sweep_free(&sw);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* Band tables merge equal neighbours in increasing value, whichever way the sweep ran; comparisons
 * split where either study changes state. */
static void fill(gr_sweep_point_t *p, double value, gr_state_label label, size_t period, double rms) {
  memset(p, 0, sizeof *p);
  p->value = value;
  p->label = label;
  p->period = period;
  p->rms = rms;
  p->n_peaks = 1;
  snprintf(p->peaks[0].name, sizeof p->peaks[0].name, "%s", label == GR_STATE_PERIODIC ? "f_m" : "f_vc");
}

static void test_bands_and_compare(void **state) {
  (void)state;
  gr_sweep_point_t a_pts[6], b_pts[6];
  const gr_state_label la[6] = {GR_STATE_PERIODIC,       GR_STATE_PERIODIC, GR_STATE_QUASI_PERIODIC,
                                GR_STATE_QUASI_PERIODIC, GR_STATE_PERIODIC, GR_STATE_PERIODIC};
  const size_t pa[6] = {1, 1, 0, 0, 1, 2};
  for (size_t i = 0; i < 6; ++i) {
    /* visited downward: values 6..1 */
    fill(&a_pts[5 - i], (double)(i + 1), la[i], pa[i], 1.0 + (double)i);
    fill(&b_pts[i], (double)(i + 1), i < 3 ? GR_STATE_PERIODIC : GR_STATE_CHAOTIC, i < 3 ? 1 : 0, 10.0);
  }
  a_pts[0].status = GR_OK;
  gr_sweep_t a = {.n_points = 6, .points = a_pts}, b = {.n_points = 6, .points = b_pts};
  gr_band_t *bands;
  size_t nb;
  assert_int_equal(gr_sweep_bands(&a, &bands, &nb, NULL), GR_OK);
  assert_int_equal(nb, 4); /* P1 1-2, QP 3-4, P1 5, P2 6 */
  assert_true(bands[0].from == 1 && bands[0].to == 2 && bands[0].label == GR_STATE_PERIODIC &&
              bands[0].period == 1);
  assert_true(bands[0].rms_min == 1 && bands[0].rms_max == 2);
  assert_string_equal(bands[0].dominant, "f_m");
  assert_true(bands[1].from == 3 && bands[1].to == 4 && bands[1].label == GR_STATE_QUASI_PERIODIC);
  assert_string_equal(bands[1].dominant, "f_vc");
  assert_true(bands[2].from == 5 && bands[2].to == 5 && bands[2].period == 1);
  assert_true(bands[3].period == 2 && bands[3].n_points == 1);
  free(bands);

  gr_band_compare_t *rows;
  size_t nr;
  assert_int_equal(gr_sweep_compare(&a, &b, &rows, &nr, NULL), GR_OK);
  /* a: P1 P1 QP | QP P1 P2;  b: P1 P1 P1 | C C C  ->  1-2, 3, 4, 5, 6 */
  assert_int_equal(nr, 5);
  assert_true(rows[0].from == 1 && rows[0].to == 2 && rows[0].label_b == GR_STATE_PERIODIC);
  assert_true(fabs(rows[0].rms_a - 1.5) < 1e-12 && rows[0].rms_b == 10.0);
  assert_true(rows[1].from == 3 && rows[1].label_a == GR_STATE_QUASI_PERIODIC &&
              rows[1].label_b == GR_STATE_PERIODIC);
  assert_true(rows[2].from == 4 && rows[2].label_b == GR_STATE_CHAOTIC);
  free(rows);

  b.n_points = 5; /* value 6 missing */
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_sweep_compare(&a, &b, &rows, &nr, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "no point at 6"));
}

static void test_forcing_frequencies(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  gr_base_freq_t f[8];
  const size_t n = gr_forcing_frequencies(&study.system, &model, 3000 * RPM, f, 8);
  assert_int_equal(n, 3);
  assert_string_equal(f[0].name, "f_r1");
  assert_true(fabs(f[0].freq - 50.0) < 1e-9);
  assert_string_equal(f[1].name, "f_r2");
  assert_true(fabs(f[1].freq - 40.0) < 1e-9); /* 50 Hz x 40/50 */
  assert_string_equal(f[2].name, "f_m");
  assert_true(fabs(f[2].freq - 2000.0) < 1e-9);
  assert_true(gr_forcing_is_periodic(&study.system, &model));
  /* 40 teeth need >= 200 samples per revolution to see 2 f_m: 64 is doubled to 256. */
  assert_int_equal(gr_sweep_samples_per_rev(&model, 64), 256);
  assert_int_equal(gr_sweep_samples_per_rev(&model, 512), 512);
  gr_model_free(&model);
  gr_study_free(&study);

  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/seed-ball-bearings.yaml", &study, &err), GR_OK);
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  assert_false(gr_forcing_is_periodic(&study.system, &model));
  const size_t nb = gr_forcing_frequencies(&study.system, &model, 3000 * RPM, f, 8);
  /* One ball passage per shaft speed: n_b f_cage at the driver's 50 Hz (the ball example prints
   * 189.5 Hz, issue 3's note) and 40/50 of it on the driven shaft. */
  assert_string_equal(f[nb - 2].name, "f_vc1");
  assert_string_equal(f[nb - 1].name, "f_vc2");
  print_message("f_vc at 3000 rpm: %.2f Hz, %.2f Hz\n", f[nb - 2].freq, f[nb - 1].freq);
  assert_true(fabs(f[nb - 2].freq - 189.5) < 0.1);
  assert_true(fabs(f[nb - 1].freq - 0.8 * f[nb - 2].freq) < 1e-9);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* A study key as the parameter: every point is built from the file with the value written in, and
 * continuation restarts where the parameter changes the model's DOF (a longer shaft, more elements). */
static void test_param_sweep(void **state) {
  (void)state;
  static const gr_config_override_t coarse[] = {{"shafts.driver.element_length", "100 mm"},
                                                {"shafts.driven.element_length", "100 mm"},
                                                {"solver.method", "rk4"},
                                                {"solver.step", "5e-6 s"}};
  gr_sweep_param_t param = {.fixed = coarse, .n_fixed = 4};
  param.study_path = GR_SOURCE_DIR "/examples/seed-baseline.yaml";
  snprintf(param.key, sizeof param.key, "meshes.mesh.damping_ratio");
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  gr_sweep_request_t req = gr_sweep_request_default(&study, 0.05, 0.15, 0.1);
  req.solver = gr_solver_options_default(GR_SOLVER_RK4);
  req.solver.step = 5e-6;
  req.transient_revs = 30;
  req.revs = 4;
  const gr_sweep_builder_t builder = {gr_sweep_param_build, &param};
  gr_sweep_t sw;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_sweep_run(&study, &model, &builder, &req, NULL, NULL, &sw, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  assert_int_equal(sw.n_points, 2);
  assert_true(fabs(sw.points[0].value - 0.05) < 1e-15 && fabs(sw.points[1].value - 0.15) < 1e-15);
  assert_true(fabs(sw.points[0].speed - 3000 * RPM) < 1e-9);
  assert_string_equal(sw.unit, "m");
  /* More mesh damping, less dynamic transmission error. */
  print_message("DTE rms: %.4g m at zeta 0.05, %.4g m at 0.15\n", sw.points[0].rms, sw.points[1].rms);
  assert_true(sw.points[1].rms < sw.points[0].rms);
  gr_sweep_free(&sw);

  /* The driver shaft from 300 to 400 mm: 3 then 4 elements, so the second point starts afresh. */
  snprintf(param.key, sizeof param.key, "shafts.driver.segments.0.length");
  snprintf(param.unit, sizeof param.unit, "mm");
  req.from = 300;
  req.to = 400;
  req.step = 100;
  assert_int_equal(gr_sweep_run(&study, &model, &builder, &req, NULL, NULL, &sw, &err), GR_OK);
  assert_int_equal(sw.points[0].status, GR_OK);
  assert_int_equal(sw.points[1].status, GR_OK);
  assert_true(sw.points[0].rms != sw.points[1].rms);
  gr_sweep_free(&sw);

  /* A value the schema refuses stops the sweep with the key and the value. */
  snprintf(param.key, sizeof param.key, "meshes.mesh.damping_ratio");
  snprintf(param.unit, sizeof param.unit, "%s", "");
  req.from = -0.5;
  req.to = -0.5;
  gr_error_init(&err);
  assert_int_equal(gr_sweep_run(&study, &model, &builder, &req, NULL, NULL, &sw, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "meshes.mesh.damping_ratio = -0.5"));
  gr_model_free(&model);
  gr_study_free(&study);
}

/* A section period asked for replaces the least common forcing period. */
static void test_section_period_asked_for(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  gr_sweep_request_t req = gr_sweep_request_default(&study, 3000 * RPM, 3000 * RPM, 100 * RPM);
  req.solver = gr_solver_options_default(GR_SOLVER_RK4);
  req.solver.step = 5e-6;
  req.transient_revs = 20;
  req.revs = 8;
  req.section_revs = 2;
  gr_sweep_t sw;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &sw, &err), GR_OK);
  assert_int_equal(sw.points[0].section, GR_SECTION_STROBE);
  assert_true(sw.points[0].section_period_revs == 2.0);
  assert_int_equal(sw.points[0].n_strobe, 5); /* 8 revolutions, every second one, both ends */
  assert_non_null(sw.points[0].strobe_rate);
  gr_sweep_free(&sw);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* The paper's speed sweep (coarse, 60 DOF) with te_um of first-harmonic transmission error. */
static void load_paper(gr_study_t *study, gr_model_t *model, double te) {
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", study, &err), GR_OK);
  /* The coarse mesh (100 mm elements, 60 DOF, RK4 at 5e-6 s) these tests were written for; the example
   * itself runs the fine model. */
  for (size_t s = 0; s < study->system.n_shafts; ++s)
    study->system.shafts[s].element_length = 0.1;
  study->solver.step = 5e-6;
  study->system.meshes[0].n_te = te > 0 ? 1 : 0;
  study->system.meshes[0].te_cos[0] = te;
  study->system.meshes[0].te_sin[0] = 0;
  assert_int_equal(gr_study_build_model(study, model, &err), GR_OK);
}

static void run_method(const gr_study_t *study, const gr_model_t *model, double from_rpm, double to_rpm,
                       double step_rpm, gr_sweep_method method, gr_sweep_t *out) {
  gr_sweep_request_t req = gr_sweep_request_default(study, from_rpm * RPM, to_rpm * RPM, step_rpm * RPM);
  req.method = method;
  req.revs = 20;
  req.samples_per_rev = 16;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_sweep_run(study, model, NULL, &req, NULL, NULL, out, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

/* Method AUTO stands a shot periodic orbit in for the transient: same label, and Poincare samples and
 * RMS within 1 % of the motion's peak-to-peak of what 200 simulated revolutions settle on (issue 7's
 * accuracy rule, bench/accuracy.sh). The continued second point must come from the orbit. */
static void test_orbit_path_agrees_with_simulation(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load_paper(&study, &model, 0);
  gr_sweep_t fast, ref;
  run_method(&study, &model, 3000, 3100, 100, GR_SWEEP_METHOD_AUTO, &fast);
  run_method(&study, &model, 3000, 3100, 100, GR_SWEEP_METHOD_SIMULATE, &ref);
  assert_true(fast.points[1].from_orbit);
  assert_non_null(strstr(fast.points[1].evidence, "orbit of 1 mesh period by shooting"));
  for (size_t k = 0; k < 2; ++k) {
    const gr_sweep_point_t *f = &fast.points[k], *r = &ref.points[k];
    print_message("%.0f rpm: auto %s | simulate %s\n", f->speed / RPM, f->evidence, r->evidence);
    assert_false(r->from_orbit);
    assert_int_equal(f->label, GR_STATE_PERIODIC);
    assert_int_equal(f->label, r->label);
    assert_int_equal(f->period, r->period);
    assert_int_equal(f->n_strobe, r->n_strobe);
    for (size_t i = 0; i < f->n_strobe; ++i)
      assert_true(fabs(f->strobe[i] - r->strobe[i]) <= 0.01 * r->peak_to_peak);
    assert_true(fabs(f->rms - r->rms) <= 0.01 * r->peak_to_peak);
    assert_true(fabs(f->peak_to_peak - r->peak_to_peak) <= 0.01 * r->peak_to_peak);
  }
  gr_sweep_free(&fast);
  gr_sweep_free(&ref);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* 20 um of unbalance on both gears: the forcing repeats every 5 revolutions, and the orbit comes from the
 * balanced orbit and its unbalance response, checked on its record (docs/sweeps.md). The same label, and
 * Poincare samples within 1e-3 of the peak-to-peak of what 200 simulated revolutions settle on, for a
 * chunk's first point (from the static equilibrium) and a continued one. */
static void test_unbalance_orbit_agrees_with_simulation(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  load_paper(&study, &model, 0);
  gr_model_free(&model);
  study.system.gears[0].eccentricity = 20e-6;
  study.system.gears[1].eccentricity = 20e-6;
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  gr_sweep_t fast, ref;
  run_method(&study, &model, 3000, 3500, 500, GR_SWEEP_METHOD_AUTO, &fast);
  run_method(&study, &model, 3000, 3500, 500, GR_SWEEP_METHOD_SIMULATE, &ref);
  for (size_t k = 0; k < 2; ++k) {
    const gr_sweep_point_t *f = &fast.points[k], *r = &ref.points[k];
    print_message("%.0f rpm: auto %s | simulate %s\n", f->speed / RPM, f->evidence, r->evidence);
    assert_true(f->from_orbit);
    assert_non_null(strstr(f->evidence, "balanced orbit + unbalance response"));
    assert_int_equal(f->label, GR_STATE_PERIODIC);
    assert_int_equal(f->label, r->label);
    assert_int_equal(f->period, r->period);
    assert_int_equal(f->n_strobe, r->n_strobe);
    for (size_t i = 0; i < f->n_strobe; ++i)
      assert_true(fabs(f->strobe[i] - r->strobe[i]) <= 1e-3 * r->peak_to_peak);
  }
  gr_sweep_free(&fast);
  gr_sweep_free(&ref);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* With 10 um of transmission error the mesh cycle has doubled at 6000 rpm (a multiplier through -1
 * near 5320 rpm, docs/paper-table3.md): the one-mesh-period orbit is unstable and the orbit of two
 * mesh periods is taken instead (still one sample a revolution: 40 teeth). At 8000 rpm the motion
 * is chaotic: no orbit attracts, and the point is simulated and labelled from its record. */
static void test_orbit_path_doubles_and_gives_way(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load_paper(&study, &model, 10e-6);
  gr_sweep_t doubled, chaos;
  run_method(&study, &model, 6000, 6000, 100, GR_SWEEP_METHOD_AUTO, &doubled);
  print_message("6000 rpm: %s\n", doubled.points[0].evidence);
  assert_true(doubled.points[0].from_orbit);
  assert_non_null(strstr(doubled.points[0].evidence, "orbit of 2 mesh periods"));
  assert_int_equal(doubled.points[0].label, GR_STATE_PERIODIC);
  assert_int_equal(doubled.points[0].period, 1);
  run_method(&study, &model, 8000, 8000, 100, GR_SWEEP_METHOD_AUTO, &chaos);
  print_message("8000 rpm: %s\n", chaos.points[0].evidence);
  assert_false(chaos.points[0].from_orbit);
  assert_non_null(strstr(chaos.points[0].evidence, "simulated ("));
  assert_int_not_equal(chaos.points[0].label, GR_STATE_PERIODIC);
  gr_sweep_free(&doubled);
  gr_sweep_free(&chaos);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* With 10 um of transmission error the teeth begin to separate near 4000 rpm: continued from the orbit at
 * 3500 rpm, Newton does not converge, and the point is shot again from the previous point's state run on
 * a short time response (the same trajectory as the simulation's), not simulated for its whole
 * transient. The same label, samples and RMS as 200 simulated revolutions, within 1 % of the
 * peak-to-peak, as in test_orbit_path_agrees_with_simulation. */
static void test_orbit_path_runs_in_where_newton_cannot_follow(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load_paper(&study, &model, 10e-6);
  gr_sweep_t fast, ref;
  run_method(&study, &model, 3500, 4000, 500, GR_SWEEP_METHOD_AUTO, &fast);
  run_method(&study, &model, 3500, 4000, 500, GR_SWEEP_METHOD_SIMULATE, &ref);
  print_message("4000 rpm: auto %s\n", fast.points[1].evidence);
  assert_true(fast.points[0].from_orbit);
  assert_true(fast.points[1].from_orbit);
  assert_non_null(strstr(fast.points[1].evidence, "from the previous point's state run on 2 revolutions"));
  for (size_t k = 0; k < 2; ++k) {
    const gr_sweep_point_t *f = &fast.points[k], *r = &ref.points[k];
    assert_int_equal(f->label, r->label);
    assert_int_equal(f->period, r->period);
    assert_int_equal(f->n_strobe, r->n_strobe);
    for (size_t i = 0; i < f->n_strobe; ++i)
      assert_true(fabs(f->strobe[i] - r->strobe[i]) <= 0.01 * r->peak_to_peak);
    assert_true(fabs(f->rms - r->rms) <= 0.01 * r->peak_to_peak);
  }
  gr_sweep_free(&fast);
  gr_sweep_free(&ref);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* Chunks start from the static equilibrium, so running them on two threads gives the same numbers
 * bit for bit as running them one after the other. */
static void test_threads_give_identical_results(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(&study, &model, 0);
  gr_sweep_request_t req = gr_sweep_request_default(&study, 2500 * RPM, 4500 * RPM, 500 * RPM);
  req.solver = gr_solver_options_default(GR_SOLVER_RK4);
  req.solver.step = 5e-6;
  req.transient_revs = 20;
  req.revs = 6;
  req.chunk_size = 2;
  gr_sweep_t one, two;
  gr_error_t err;
  gr_error_init(&err);
  req.jobs = 1;
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &one, &err), GR_OK);
  req.jobs = 2;
  /* The second run also spills each finished chunk's samples to its temporary file: what is read back
   * must be what the first run kept in memory, and nothing of it may stay in memory. */
  req.spill = true;
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &two, &err), GR_OK);
  assert_int_equal(one.n_points, 5);
  assert_int_equal(two.n_points, 5);
  assert_null(one.spill);
  assert_non_null(two.spill);
  for (size_t k = 0; k < 5; ++k) {
    const gr_sweep_point_t *a = &one.points[k], *b = &two.points[k];
    assert_null(b->strobe);
    assert_null(b->strobe_rate);
    assert_null(b->waterfall);
    const double *strobe, *rate, *waterfall;
    assert_int_equal(gr_sweep_point_samples(&two, k, &strobe, &rate, &waterfall, &err), GR_OK);
    assert_true(a->speed == b->speed);
    assert_true(a->rms == b->rms && a->mean == b->mean && a->peak_to_peak == b->peak_to_peak);
    assert_int_equal(a->n_strobe, b->n_strobe);
    assert_memory_equal(a->strobe, strobe, a->n_strobe * sizeof *a->strobe);
    assert_memory_equal(a->strobe_rate, rate, a->n_strobe * sizeof *a->strobe_rate);
    assert_memory_equal(a->waterfall, waterfall, one.waterfall_bins * sizeof *a->waterfall);
    assert_int_equal(a->label, b->label);
    assert_string_equal(a->evidence, b->evidence);
  }
  assert_string_equal(one.unit, two.unit);
  gr_sweep_free(&one);
  gr_sweep_free(&two);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* The seed system on a coarse mesh, loaded from the file with overrides, so that the sweep's origin
 * (what a journal is keyed by and other ranks rebuild from) describes exactly this system. */
static const gr_config_override_t coarse[] = {{"shafts.driver.element_length", "100 mm"},
                                              {"shafts.driven.element_length", "100 mm"},
                                              {"solver.method", "rk4"},
                                              {"solver.step", "5e-6 s"}};

static void load_origin(gr_sweep_param_t *origin, gr_study_t *study, gr_model_t *model) {
  memset(origin, 0, sizeof *origin);
  origin->study_path = GR_SOURCE_DIR "/examples/seed-baseline.yaml";
  origin->fixed = coarse;
  origin->n_fixed = 4;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load_overrides(origin->study_path, coarse, 4, study, &err), GR_OK);
  assert_int_equal(gr_study_build_model(study, model, &err), GR_OK);
}

/* Bit for bit the same points (a journalled chunk is the computed chunk, wall time included). */
static void assert_same_points(const gr_sweep_t *a, const gr_sweep_t *b) {
  assert_int_equal(a->n_points, b->n_points);
  assert_string_equal(a->unit, b->unit);
  assert_string_equal(a->rate_unit, b->rate_unit);
  assert_true(a->strobe_period_revs == b->strobe_period_revs);
  for (size_t k = 0; k < a->n_points; ++k) {
    const gr_sweep_point_t *p = &a->points[k], *q = &b->points[k];
    assert_memory_equal(&p->value, &q->value, sizeof p->value);
    assert_int_equal(p->status, q->status);
    assert_string_equal(p->message, q->message);
    const double x[] = {p->mean, p->rms,     p->peak_to_peak, p->min,
                        p->max,  p->lambda1, p->k01,          p->wall_seconds};
    const double y[] = {q->mean, q->rms,     q->peak_to_peak, q->min,
                        q->max,  q->lambda1, q->k01,          q->wall_seconds};
    assert_memory_equal(x, y, sizeof x);
    assert_int_equal(p->n_strobe, q->n_strobe);
    if (p->n_strobe)
      assert_memory_equal(p->strobe, q->strobe, p->n_strobe * sizeof *p->strobe);
    assert_int_equal(p->strobe_rate != NULL, q->strobe_rate != NULL);
    if (p->strobe_rate)
      assert_memory_equal(p->strobe_rate, q->strobe_rate, p->n_strobe * sizeof *p->strobe_rate);
    assert_int_equal(p->waterfall != NULL, q->waterfall != NULL);
    if (p->waterfall)
      assert_memory_equal(p->waterfall, q->waterfall, a->waterfall_bins * sizeof *p->waterfall);
    assert_int_equal(p->n_peaks, q->n_peaks);
    for (size_t i = 0; i < p->n_peaks; ++i) {
      assert_string_equal(p->peaks[i].name, q->peaks[i].name);
      assert_memory_equal(&p->peaks[i].freq, &q->peaks[i].freq, sizeof p->peaks[i].freq);
    }
    assert_int_equal(p->label, q->label);
    assert_int_equal(p->period, q->period);
    assert_string_equal(p->evidence, q->evidence);
  }
}

/* Cuts the first chunk file of the journal in half, as a crash in mid-write without the rename
 * could not, but a damaged disk could. */
static void damage_one_chunk(const char *dir) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  struct dirent *e;
  char path[1200] = "";
  while ((e = readdir(d)) != NULL)
    if (strstr(e->d_name, ".chunk") && !path[0])
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
  closedir(d);
  assert_true(path[0] != '\0');
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  const long len = ftell(f);
  fclose(f);
  assert_int_equal(truncate(path, len / 2), 0);
}

/* Changes one double of the first chunk's record in place: a file that still parses, with a value that
 * is wrong. Only the checksum can tell. */
static void flip_one_double(const char *dir) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  struct dirent *e;
  char path[1200] = "";
  while ((e = readdir(d)) != NULL)
    if (strstr(e->d_name, ".chunk") && !path[0])
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
  closedir(d);
  assert_true(path[0] != '\0');
  FILE *f = fopen(path, "r+b");
  assert_non_null(f);
  /* after the magic, the 64-byte key, j, count, status, message, units and period: well inside the
   * first point's numbers */
  assert_int_equal(fseek(f, 200, SEEK_SET), 0);
  const int c = fgetc(f);
  assert_int_equal(fseek(f, 200, SEEK_SET), 0);
  fputc(c ^ 0x01, f);
  fclose(f);
}

/* Every finished chunk is journalled; a resumed sweep reads them back bit for bit instead of computing
 * them, a damaged chunk is computed again, and a changed request never reuses another sweep's chunks. */
static void test_journal_resume(void **state) {
  (void)state;
  gr_sweep_param_t origin;
  gr_study_t study;
  gr_model_t model;
  load_origin(&origin, &study, &model);
  char dir[] = "/tmp/gr-test-journal-XXXXXX";
  assert_non_null(mkdtemp(dir));
  gr_sweep_request_t req = gr_sweep_request_default(&study, 2500 * RPM, 3500 * RPM, 500 * RPM);
  req.transient_revs = 20;
  req.revs = 6;
  req.chunk_size = 1;
  req.origin = &origin;
  req.journal = dir;
  gr_sweep_t first, again;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &first, &err), GR_OK);
  assert_int_equal(first.n_chunks, 3);
  assert_int_equal(first.resumed_chunks, 0);

  req.resume = true;
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &again, &err), GR_OK);
  assert_int_equal(again.resumed_chunks, 3);
  assert_same_points(&first, &again);
  gr_sweep_free(&again);

  damage_one_chunk(dir);
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &again, &err), GR_OK);
  assert_int_equal(again.resumed_chunks, 2);
  /* The recomputed chunk has its own wall time; everything else is the same. */
  for (size_t k = 0; k < 3; ++k)
    again.points[k].wall_seconds = first.points[k].wall_seconds;
  assert_same_points(&first, &again);
  gr_sweep_free(&again);

  flip_one_double(dir);
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &again, &err), GR_OK);
  assert_int_equal(again.resumed_chunks, 2);
  for (size_t k = 0; k < 3; ++k)
    again.points[k].wall_seconds = first.points[k].wall_seconds;
  assert_same_points(&first, &again);
  gr_sweep_free(&again);

  req.revs = 4; /* another sweep: none of the chunks is its own */
  req.to = req.from;
  assert_int_equal(gr_sweep_run(&study, &model, NULL, &req, NULL, NULL, &again, &err), GR_OK);
  assert_int_equal(again.resumed_chunks, 0);
  assert_true(again.points[0].rms != first.points[0].rms);
  gr_sweep_free(&again);

  gr_sweep_journal_remove(dir);
  assert_int_equal(access(dir, F_OK), -1);
  gr_sweep_free(&first);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* A point that diverges is marked failed with its value, the time and the solver's message, and the
 * sweep goes on: the next point starts from the static equilibrium, exactly as if it came first. */
static void test_failed_point_restarts_continuation(void **state) {
  (void)state;
  gr_sweep_param_t origin;
  gr_study_t study;
  gr_model_t model;
  load_origin(&origin, &study, &model);
  snprintf(origin.key, sizeof origin.key, "bearings.driver-left.contact_stiffness");
  snprintf(origin.unit, sizeof origin.unit, "N/m");
  const double values[] = {2e8, 1e14}; /* 1e14 N/m is far beyond what RK4 at 5e-6 s integrates */
  gr_sweep_request_t req = gr_sweep_request_default(&study, 0, 0, 0);
  req.values = values;
  req.n_values = 2;
  req.direction = GR_SWEEP_DOWN;
  req.transient_revs = 20;
  req.revs = 6;
  req.origin = &origin;
  const gr_sweep_builder_t builder = {gr_sweep_param_build, &origin};
  gr_sweep_t sw, alone;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_sweep_run(&study, &model, &builder, &req, NULL, NULL, &sw, &err), GR_OK);
  const gr_sweep_point_t *bad = &sw.points[0];
  assert_true(bad->value == 1e14);
  assert_int_not_equal(bad->status, GR_OK);
  print_message("%s\n", bad->message);
  assert_non_null(strstr(bad->message, "bearings.driver-left.contact_stiffness = 1e+14 N/m: "));
  assert_non_null(strstr(bad->message, "t = "));
  assert_non_null(strstr(bad->message, "rk4"));
  assert_int_equal(bad->n_strobe, 0);
  assert_true(isnan(bad->rms));
  assert_int_equal(sw.points[1].status, GR_OK);

  req.n_values = 1; /* 2e8 N/m alone, from the static equilibrium */
  assert_int_equal(gr_sweep_run(&study, &model, &builder, &req, NULL, NULL, &alone, &err), GR_OK);
  assert_true(alone.points[0].rms == sw.points[1].rms);
  assert_int_equal(alone.points[0].n_strobe, sw.points[1].n_strobe);
  assert_memory_equal(alone.points[0].strobe, sw.points[1].strobe, alone.points[0].n_strobe * sizeof(double));
  gr_sweep_free(&alone);
  gr_sweep_free(&sw);
  gr_model_free(&model);
  gr_study_free(&study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_forcing_period),
      cmocka_unit_test(test_sweep_up_down),
      cmocka_unit_test(test_unsettled_point),
      cmocka_unit_test(test_bands_and_compare),
      cmocka_unit_test(test_forcing_frequencies),
      cmocka_unit_test(test_threads_give_identical_results),
      cmocka_unit_test(test_section_period_asked_for),
      cmocka_unit_test(test_orbit_path_agrees_with_simulation),
      cmocka_unit_test(test_unbalance_orbit_agrees_with_simulation),
      cmocka_unit_test(test_orbit_path_doubles_and_gives_way),
      cmocka_unit_test(test_orbit_path_runs_in_where_newton_cannot_follow),
      cmocka_unit_test(test_param_sweep),
      cmocka_unit_test(test_journal_resume),
      cmocka_unit_test(test_failed_point_restarts_continuation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
