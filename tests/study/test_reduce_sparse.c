/* The reduced model of a large model is checked against the full model's frequencies from modal's
 * sparse path (src/study/spec.c) instead of model's dense solve of the 2n state matrix. Both must
 * choose the same reduced model: the same mode count, the same frequencies compared and the same
 * largest error, on the seed system at 3 mm elements (1212 DOF). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>

#include "gearrotor/config.h"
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

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_same_reduced_model)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
