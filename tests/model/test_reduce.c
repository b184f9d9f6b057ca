/* The reduced model for time integration (src/model/reduce.c) on the seed system: its frequencies
 * against the full model's, the exactness of the boundary and of the projection, and the force
 * elements evaluated on reduced coordinates against the full ones. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cblas.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "gearrotor/config.h"
#include "gearrotor/forces.h"

static const double RPM = 2 * GR_PI / 60;

/* The coarse mesh (100 mm elements, 60 DOF, RK4 at 5e-6 s) the tests on examples/paper-speed-sweep.yaml
 * were written for; the example itself runs the fine model (25 mm). */
static void coarse_mesh(gr_study_t *study) {
  for (size_t s = 0; s < study->system.n_shafts; ++s)
    study->system.shafts[s].element_length = 0.1;
  study->solver.step = 5e-6;
}

static void load(const char *file, int reduction, gr_study_t *study, gr_model_t *model) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load(file, study, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  if (strstr(file, "paper-speed-sweep"))
    coarse_mesh(study);
  study->solver.reduction = reduction;
  st = gr_study_build_model(study, model, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

/* (a) The bound: undamped frequencies of (K, M) of the reduced model against the full model's, by a
 * different eigensolver than the one of the check (dsygvd without the gyroscopic term, which the
 * check includes), up to 3 x the mesh frequency at the top of the range (8000 rpm: 40 teeth ->
 * 5333 Hz, limit 16000 Hz). Tolerance: the 0.5 % of issue 7. */
static void check_frequencies(const char *file) {
  gr_study_t study;
  gr_model_t model;
  load(file, GR_REDUCTION_AUTO, &study, &model);
  const gr_reduced_t *r = model.reduced;
  assert_non_null(r);
  char text[256];
  gr_reduced_summary(r, text, sizeof text);
  print_message("%s: %zu DOF -> %s; highest reduced frequency %.0f Hz\n", file, model.n_dof, text,
                r->f_highest);
  assert_true(fabs(r->speed - 8000 * RPM) < 1e-9);
  assert_true(fabs(r->f_limit - 3 * 40 * 8000 / 60.0) < 1e-6);
  assert_true(r->max_error <= 0.005);
  assert_true(r->n_checked >= 10);
  assert_true(r->model.n_dof < model.n_dof);

  const size_t n = model.n_dof, nr = r->model.n_dof;
  double *wf = malloc(n * sizeof *wf), *wr = malloc(nr * sizeof *wr);
  fx_undamped(&model, wf);
  fx_undamped(&r->model, wr);
  const size_t rigid = fx_rigid_count(&model);
  size_t compared = 0;
  for (size_t j = rigid; j < n && wf[j] / (2 * GR_PI) <= r->f_limit; ++j, ++compared) {
    assert_true(j < nr);
    const double e = fabs(wr[j] - wf[j]) / wf[j];
    if (!(e <= 0.005))
      print_error("mode %zu: full %.2f Hz, reduced %.2f Hz (%.3f %%)\n", j, wf[j] / (2 * GR_PI),
                  wr[j] / (2 * GR_PI), 100 * e);
    assert_true(e <= 0.005);
  }
  assert_true(compared >= 10);
  free(wf);
  free(wr);
  gr_model_free(&model);
  gr_study_free(&study);
}

static void test_frequencies_coarse(void **state) {
  (void)state;
  check_frequencies(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml");
}

static void test_frequencies_fine(void **state) {
  (void)state;
  check_frequencies(GR_SOURCE_DIR "/examples/seed-baseline.yaml");
}

/* Boundary coordinates are the physical DOF (T has unit rows there), P T = I, and the force
 * elements on q give T^T f(T q): the remapped DOF indices reach the same DOF. */
static void test_projection_and_forces(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", GR_REDUCTION_AUTO, &study, &model);
  study.system.gears[0].eccentricity = 0; /* the loaded study has none; unbalance is checked below by hand */
  const gr_reduced_t *r = model.reduced;
  assert_non_null(r);
  const size_t n = model.n_dof, nr = r->model.n_dof;
  for (size_t g = 0; g < study.system.n_gears; ++g)
    for (int d = 0; d < GR_DOF_PER_NODE; ++d)
      assert_true(r->reduced_index[gr_dof_index(model.gear_node[g], (gr_dir)d)] < r->n_boundary);
  double *PT = calloc(nr * nr, sizeof *PT);
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nr, (int)nr, (int)n, 1.0, r->P, (int)nr, r->T,
              (int)n, 0.0, PT, (int)nr);
  for (size_t j = 0; j < nr; ++j)
    for (size_t i = 0; i < nr; ++i)
      assert_true(fabs(PT[i + nr * j] - (i == j)) < 1e-9);
  free(PT);

  /* A state with the mesh in contact and every bearing past its clearance. */
  double *q = calloc(2 * nr, sizeof *q), *x = calloc(2 * n, sizeof *x);
  double *f = calloc(n, sizeof *f), *fr = calloc(nr, sizeof *fr), *tf = calloc(nr, sizeof *tf);
  for (size_t i = 0; i < nr; ++i) {
    q[i] = 30e-6 * sin(1.0 + 0.7 * (double)i);
    q[nr + i] = 1e-3 * cos(0.3 * (double)i);
  }
  gr_reduced_expand(r, q, x);
  gr_reduced_expand(r, q + nr, x + n);
  for (size_t b = 0; b < model.n_bearings; ++b)
    assert_true(fabs(x[model.bearings[b].dof_x] - q[r->reduced_index[model.bearings[b].dof_x]]) < 1e-15);
  const gr_forces_options_t opt = gr_forces_options_default();
  gr_forces_t *ff = NULL, *fq = NULL;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_forces_create(&model, 5000 * RPM, &opt, &ff, &err), GR_OK);
  assert_int_equal(gr_forces_create(&r->model, 5000 * RPM, &opt, &fq, &err), GR_OK);
  gr_forces_eval(ff, 1e-3, x, x + n, f);
  gr_forces_eval(fq, 1e-3, q, q + nr, fr);
  cblas_dgemv(CblasColMajor, CblasTrans, (int)n, (int)nr, 1.0, r->T, (int)n, f, 1, 0.0, tf, 1);
  double scale = 0;
  for (size_t i = 0; i < nr; ++i)
    scale = fmax(scale, fabs(tf[i]));
  assert_true(scale > 1.0);
  for (size_t i = 0; i < nr; ++i)
    assert_true(fabs(fr[i] - tf[i]) <= 1e-9 * scale);
  gr_mesh_state_t a, b;
  gr_forces_mesh_state(ff, 0, 1e-3, x, x + n, &a);
  gr_forces_mesh_state(fq, 0, 1e-3, q, q + nr, &b);
  assert_true(fabs(a.force - b.force) <= 1e-9 * fabs(a.force));
  assert_int_equal(a.contact, b.contact);
  gr_forces_free(ff);
  gr_forces_free(fq);
  free(q);
  free(x);
  free(f);
  free(fr);
  free(tf);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* An unbalance sits on a whole node of the reduced model: node j's x, y at 6 j, 6 j + 1. */
static void test_unbalance_node(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", &study, &err), GR_OK);
  coarse_mesh(&study);
  study.solver.reduction = GR_REDUCTION_AUTO;
  study.system.gears[1].eccentricity = 20e-6;
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  const gr_reduced_t *r = model.reduced;
  assert_non_null(r);
  assert_int_equal(r->model.n_unbalance, 1);
  const size_t node = r->model.unbalance[0].node;
  assert_int_equal(r->boundary[gr_dof_index(node, GR_DIR_X)], gr_dof_index(model.gear_node[1], GR_DIR_X));
  assert_int_equal(r->boundary[gr_dof_index(node, GR_DIR_Y)], gr_dof_index(model.gear_node[1], GR_DIR_Y));
  gr_model_free(&model);
  gr_study_free(&study);
}

/* Too few modes for the bound is an error that names it; none builds no reduced model. */
static void test_too_few_modes(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", &study, &err), GR_OK);
  coarse_mesh(&study);
  study.solver.reduction = 1;
  gr_status st = gr_study_build_model(&study, &model, &err);
  assert_int_equal(st, GR_E_INPUT);
  assert_non_null(strstr(err.text, "more than the 0.5 % allowed"));
  gr_error_init(&err);
  study.solver.reduction = GR_REDUCTION_NONE;
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  assert_null(model.reduced);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* auto keeps the fewest fixed-interface modes that pass the check: one fewer, asked for explicitly,
 * fails it, and every count from there to a few more passes (the error falls as modes are added, which
 * is what lets auto bisect instead of adding one mode at a time). */
static void test_auto_keeps_fewest(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  load(GR_SOURCE_DIR "/examples/paper-unbalance.yaml", GR_REDUCTION_AUTO, &study, &model);
  assert_non_null(model.reduced);
  const size_t k = model.reduced->n_modes;
  const double error = model.reduced->max_error;
  print_message("auto: %zu modes, max error %.4f %%\n", k, 100 * error);
  assert_true(k > 1);
  gr_model_free(&model);
  gr_error_t err;
  gr_error_init(&err);
  study.solver.reduction = (int)k - 1;
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "more than the 0.5 % allowed"));
  double last = INFINITY;
  for (size_t j = k; j <= k + 4; ++j) {
    gr_error_init(&err);
    study.solver.reduction = (int)j;
    assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
    assert_non_null(model.reduced);
    assert_int_equal(model.reduced->n_modes, j);
    assert_true(model.reduced->max_error <= 0.005);
    if (j == k)
      assert_true(model.reduced->max_error == error);
    assert_true(model.reduced->max_error <= last * (1 + 1e-9));
    last = model.reduced->max_error;
    gr_model_free(&model);
  }
  gr_study_free(&study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_frequencies_coarse),    cmocka_unit_test(test_frequencies_fine),
      cmocka_unit_test(test_projection_and_forces), cmocka_unit_test(test_unbalance_node),
      cmocka_unit_test(test_too_few_modes),         cmocka_unit_test(test_auto_keeps_fewest),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
