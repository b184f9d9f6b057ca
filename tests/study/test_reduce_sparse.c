/* The reduced model of a large model, on the seed system at 3 mm elements (1212 DOF):
 * - it is checked against the full model's frequencies from modal's sparse path (src/study/spec.c)
 *   instead of model's dense solve of the 2n state matrix. Both must choose the same reduced model:
 *   the same mode count, the same frequencies compared and the same largest error;
 * - its interior is solved in band storage (Lanczos for the fixed-interface modes), which must give
 *   the reduced model the dense interior solve gives for the same number of modes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "gearrotor/config.h"
#include "gearrotor/modal.h"
#include "gearrotor/model.h"
#include "gearrotor/study_spec.h"

static void load(gr_study_t *study) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load(GR_SOURCE_DIR "/examples/seed-baseline.yaml", study, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  for (size_t s = 0; s < study->system.n_shafts; ++s)
    study->system.shafts[s].element_length = 0.003;
}

static void test_same_reduced_model(void **state) {
  (void)state;
  gr_study_t study;
  load(&study);
  gr_error_t err;
  gr_error_init(&err);
  gr_model_t fast, dense;
  assert_int_equal(gr_study_build_model(&study, &fast, &err), GR_OK); /* sparse frequencies */
  assert_true(fast.n_dof >= 1000);
  assert_int_equal(gr_model_build(&study.system, &dense, &err), GR_OK);
  assert_int_equal(gr_model_reduce_study(&dense, study.solver.reduction, gr_study_check_speed(&study), &err),
                   GR_OK); /* dense frequencies */
  assert_non_null(fast.reduced);
  assert_non_null(dense.reduced);
  assert_int_equal(fast.reduced->n_modes, dense.reduced->n_modes);
  assert_int_equal(fast.reduced->n_checked, dense.reduced->n_checked);
  /* the errors are of 1e-3 order; the two solvers' frequencies agree to ~1e-10 */
  assert_true(fabs(fast.reduced->max_error - dense.reduced->max_error) <= 1e-8);
  assert_true(fabs(fast.reduced->max_error_at - dense.reduced->max_error_at) <=
              1e-6 * dense.reduced->max_error_at);
  gr_model_free(&fast);
  gr_model_free(&dense);
  gr_study_free(&study);
}

/* y = T P x: the projection onto the reduced space, which does not depend on how the space's
 * basis is chosen (signs, or the mix of a degenerate pair, of the fixed-interface modes). */
static void project_back(const gr_reduced_t *r, const double *x, double *q, double *y) {
  gr_reduced_project(r, x, q);
  gr_reduced_expand(r, q, y);
}

static void test_banded_interior_matches_dense(void **state) {
  (void)state;
  gr_study_t study;
  load(&study);
  gr_error_t err;
  gr_error_init(&err);
  gr_model_t model;
  assert_int_equal(gr_model_build(&study.system, &model, &err), GR_OK);
  const size_t n = model.n_dof;
  /* 52 modes: a whole number of the degenerate pairs (x and y bending of a round shaft), so both
   * paths span one space; an odd count would keep a different half of a pair. */
  const double speed = gr_study_check_speed(&study);
  /* the full model's frequencies once, from the sparse path as a study's build takes them */
  gr_model_t undamped = model;
  undamped.C = NULL;
  gr_modes_t modes;
  assert_int_equal(
      gr_modal_solve_lowest(&undamped, speed, 1, 1.05 * gr_reduce_forcing_limit(&model, speed), &modes, &err),
      GR_OK);
  double *f_full = malloc(modes.n_modes * sizeof *f_full);
  assert_non_null(f_full);
  for (size_t k = 0; k < modes.n_modes; ++k)
    f_full[k] = modes.modes[k].f_hz;
  gr_reduce_options_t opt = {.modes = 52, .speed = speed, .f_full = f_full, .n_f_full = modes.n_modes};
  gr_reduced_t *banded = NULL, *dense = NULL;
  assert_int_equal(gr_model_reduce(&model, &opt, &banded, &err), GR_OK);
  opt.dense = true;
  assert_int_equal(gr_model_reduce(&model, &opt, &dense, &err), GR_OK);
  assert_true(banded->banded);
  assert_false(dense->banded);
  assert_int_equal(banded->model.n_dof, dense->model.n_dof);
  assert_int_equal(banded->n_checked, dense->n_checked);
  /* the frequency errors are of 1e-3 order; Lanczos converges the modes to ~1e-12 */
  assert_true(fabs(banded->max_error - dense->max_error) <= 1e-8);
  assert_true(fabs(banded->f_highest - dense->f_highest) <= 1e-8 * dense->f_highest);
  double *x = malloc(n * sizeof *x), *yb = malloc(n * sizeof *yb), *yd = malloc(n * sizeof *yd);
  double *q = malloc(dense->model.n_dof * sizeof *q);
  assert_non_null(x);
  assert_non_null(yb);
  assert_non_null(yd);
  assert_non_null(q);
  /* a static deflection (the torque load's) and an arbitrary vector */
  for (int trial = 0; trial < 2; ++trial) {
    for (size_t i = 0; i < n; ++i)
      x[i] = trial == 0 ? model.f_torque[i] : sin(0.37 * (double)i + 1.0);
    project_back(banded, x, q, yb);
    project_back(dense, x, q, yd);
    double diff = 0, norm = 0;
    for (size_t i = 0; i < n; ++i) {
      diff = fmax(diff, fabs(yb[i] - yd[i]));
      norm = fmax(norm, fabs(yd[i]));
    }
    assert_true(norm > 0);
    assert_true(diff <= 1e-7 * norm);
  }
  GR_FREE_ALL(x, yb, yd, q, f_full);
  gr_modes_free(&modes);
  gr_reduced_free(banded);
  gr_reduced_free(dense);
  gr_model_free(&model);
  gr_study_free(&study);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_same_reduced_model),
                                     cmocka_unit_test(test_banded_interior_matches_dense)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
