/* The memory a study needs, estimated before its model is built, and what gr_study_check refuses once
 * the model is there. The figures are the measured ones (bench/bench_memory_estimate.sh): the model's
 * stages grow as n^2 doubles of its DOF n. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gearrotor/config.h"
#include "gearrotor/modal.h"
#include "gearrotor/model.h"
#include "gearrotor/study.h"

static const char *const BASE = GR_SOURCE_DIR "/tests/cli/hostile/base.yaml";

static void load(const char *key, const char *value, gr_study_t *study) {
  gr_config_override_t ov[2] = {{key, value}, {"shafts.driven.element_length", value}};
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st =
      key ? gr_config_load_overrides(BASE, ov, 2, study, &err) : gr_config_load(BASE, study, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

static void estimate(const gr_study_t *study, int jobs, gr_study_memory_t *m) {
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_study_memory(study, jobs, m, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

/* Every stage includes the libraries; the modes are the model plus a modal solve, which on a model this
 * large is the sparse path's: Arnoldi vectors and a sparse LU, linear in n, so the model's own dense
 * matrices (6 n^2 doubles) dominate. */
static void test_stages(void **state) {
  (void)state;
  gr_study_t study;
  load("shafts.driver.element_length", "1.2 mm", &study);
  gr_study_memory_t m;
  estimate(&study, 1, &m);
  assert_int_equal(m.size.n_dof, 3012);
  const double n2 = 3012.0 * 3012.0 * 8;
  assert_true(fabs(m.modes - (m.libraries + gr_model_bytes(3012) + gr_modal_solve_bytes(3012))) < 1e3);
  assert_true(gr_modal_solve_bytes(3012) < 0.5 * gr_model_bytes(3012));
  assert_true(m.modes - m.libraries > 6 * n2);
  assert_true(m.peak >= m.build && m.peak >= m.modes);
  assert_true(m.campbell > m.modes); /* the base has a Campbell diagram: one solve's arrays per worker */
  assert_true(m.sweeps > 0);
  assert_true(m.peak >= m.campbell);
  gr_study_free(&study);
}

/* Below 400 DOF (dense eigensolver) the model's stages scale as n^2: twice the DOF, four times the
 * memory beyond the libraries. Above, the modal solve's part grows as n. */
static void test_scaling(void **state) {
  (void)state;
  gr_study_t a, b;
  load("shafts.driver.element_length", "25 mm", &a);
  load("shafts.driver.element_length", "12.5 mm", &b);
  gr_study_memory_t ma, mb;
  estimate(&a, 1, &ma);
  estimate(&b, 1, &mb);
  assert_true(mb.size.n_dof < 400);
  const double ra = (double)mb.size.n_dof / (double)ma.size.n_dof;
  const double rm = (mb.modes - mb.libraries) / (ma.modes - ma.libraries);
  assert_true(fabs(rm - ra * ra) < 1e-9 * ra * ra);
  assert_true(fabs(gr_modal_solve_bytes(2000) / gr_modal_solve_bytes(1000) - 2.0) < 1e-12);
  gr_study_free(&a);
  gr_study_free(&b);
}

/* The coarse base: small, and the sweeps' workers raise what the sweeps need. */
static void test_jobs(void **state) {
  (void)state;
  gr_study_t study;
  load(NULL, NULL, &study);
  gr_study_memory_t one, four;
  estimate(&study, 1, &one);
  estimate(&study, 4, &four);
  assert_int_equal(one.size.n_dof, 60);
  assert_true(four.sweeps > one.sweeps);
  assert_true(one.peak < 200e6);
  assert_int_equal(one.sweep_points, 3 + 3); /* the base's and the variant's */
  gr_study_free(&study);
}

/* The budget's line when the budget is the study's; else the element_length line whose model the
 * machine cannot hold. */
static void test_check_memory(void **state) {
  (void)state;
  gr_study_t study;
  load("shafts.driver.element_length", "1.2 mm", &study);
  gr_study_memory_t m;
  estimate(&study, 1, &m);
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_study_check_memory(&study, &m, m.peak, "this study", &err), GR_OK);
  /* More than any machine has: the element_length that makes the model this large is named. */
  assert_int_equal(gr_study_check_memory(&study, &m, 1e18, "this study", &err), GR_E_INPUT);
  assert_non_null(
      strstr(err.text, "shafts[0].element_length: 1.2 mm: makes a model of 502 nodes (3012 DOF)"));
  assert_non_null(strstr(err.text, "use a longer element_length"));
  /* A budget of the study's own. */
  study.budget.memory = 400e6;
  study.budget.memory_src = (gr_source_t){.file = "study.yaml", .line = 7, .column = 11};
  gr_error_init(&err);
  assert_int_equal(gr_study_check_memory(&study, &m, m.peak, "this study", &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "study.yaml:7:11: error: budget.memory: 400 MB: this study needs about"));
  assert_true(gr_study_machine_memory() > 0);
  gr_study_free(&study);
}

/* A variant, and a sweep's point, whose model exceeds the limit stop the estimate at their line. */
static void test_variant_too_large(void **state) {
  (void)state;
  gr_config_override_t ov = {"variants.longer.set", "{shafts.driver.element_length: 0.1 mm}"};
  gr_study_t study;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load_overrides(BASE, &ov, 1, &study, &err), GR_OK);
  gr_study_memory_t m;
  assert_int_equal(gr_study_memory(&study, 1, &m, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "variants[0] 'longer': its changes make the model too large"));
  gr_study_free(&study);
}

/* After the build: a sweep probe the model does not record, and rk4 beyond its stability limit at a
 * snapshot speed. */
static void test_study_check(void **state) {
  (void)state;
  static const struct {
    const char *key, *value, *want;
  } cases[] = {
      {"analyses.sweeps.speed.probe", "pinion.xx", "did you mean 'pinion.x'?"},
      {"analyses.sweeps.speed.probe", "mesh.dte_rat", "did you mean 'mesh.dte_rate'?"},
      {"solver.step", "1e-5 s", "exceeds the stability limit"},
      {"solver.step", "5e-6 s", NULL},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    gr_config_override_t ov = {cases[k].key, cases[k].value};
    gr_study_t study;
    gr_model_t model;
    gr_error_t err;
    gr_error_init(&err);
    assert_int_equal(gr_config_load_overrides(BASE, &ov, 1, &study, &err), GR_OK);
    assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
    const gr_status st = gr_study_check(&study, &model, &err);
    if (cases[k].want) {
      assert_int_equal(st, GR_E_INPUT);
      if (!strstr(err.text, cases[k].want))
        print_error("%s\n", err.text);
      assert_non_null(strstr(err.text, cases[k].want));
      assert_non_null(strstr(err.text, "base.yaml:"));
    } else {
      assert_int_equal(st, GR_OK);
    }
    gr_model_free(&model);
    gr_study_free(&study);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stages),
      cmocka_unit_test(test_scaling),
      cmocka_unit_test(test_jobs),
      cmocka_unit_test(test_check_memory),
      cmocka_unit_test(test_variant_too_large),
      cmocka_unit_test(test_study_check),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
