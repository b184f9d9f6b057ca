/* Damping ratios below the eigensolver's accuracy are exactly 0 (gr_mode_t.zeta_accuracy, docs/model.md
 * "Damping ratios and their accuracy"): the undamped Friswell rotor (docs/validation.md §1.3) has no
 * damping, so every zeta and log decrement must be 0, not +-1e-13 round-off read as (in)stability; a
 * damped study's zetas are the unchanged -Re(lambda) / |lambda|. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>

#include "gearrotor/config.h"
#include "gearrotor/modal.h"
#include "gearrotor/model.h"
#include "gearrotor/study_spec.h"
#include "modal_internal.h"

static const double RPM = 2 * GR_PI / 60;

static void build(const char *rel, gr_model_t *model) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", GR_SOURCE_DIR, rel);
  gr_study_t study;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load(path, &study, &err);
  if (st == GR_OK)
    st = gr_study_build_model_for(&study, false, model, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  gr_study_free(&study);
}

static double raw_zeta(const gr_mode_t *m) {
  return m->wn_rad_s > 0 ? -creal(m->lambda) / m->wn_rad_s : 0.0;
}

/* Friswell 5.9.1 is undamped (no bearing damping, no Rayleigh terms): at rest and at 4000 rpm (gyroscopic),
 * on the dense and on the sparse (shift-invert) path, every zeta and log decrement is exactly 0, every
 * flexible mode states a positive accuracy, and the round-off zeta lies within it. The accuracy is far
 * below any damping a rotor has (1e-9 here). */
static void test_undamped_is_zero(void **state) {
  (void)state;
  gr_model_t model;
  build("examples/friswell-5.9.1.yaml", &model);
  const gr__modal_path paths[2] = {GR__MODAL_DENSE, GR__MODAL_SPARSE};
  const double speeds[2] = {0.0, 4000 * RPM};
  for (int p = 0; p < 2; ++p)
    for (int s = 0; s < 2; ++s) {
      gr_modes_t modes;
      gr_error_t err;
      gr_error_init(&err);
      assert_int_equal(gr__modal_solve_as(&model, speeds[s], p == 1 ? 8 : 0, 0.0, paths[p], &modes, &err),
                       GR_OK);
      size_t flexible = 0;
      for (size_t k = 0; k < modes.n_modes; ++k) {
        const gr_mode_t *m = &modes.modes[k];
        if (!(m->zeta == 0.0) || !(m->log_dec == 0.0))
          fail_msg("path %d, %.0f rpm, mode %zu (%.2f rad/s): zeta %.3g, log dec %.3g, accuracy %.3g", p,
                   speeds[s] / RPM, m->index, m->wn_rad_s, m->zeta, m->log_dec, m->zeta_accuracy);
        if (m->rigid)
          continue;
        flexible++;
        assert_true(m->zeta_accuracy > 0.0 && m->zeta_accuracy < 1e-9);
        assert_true(fabs(raw_zeta(m)) <= m->zeta_accuracy);
      }
      assert_true(flexible >= 8);
      gr_modes_free(&modes);
    }
  gr_model_free(&model);
}

/* seed-baseline (Rayleigh alpha 0.1, beta 1e-5, mesh damping) at 3000 rpm: every flexible zeta is the
 * -Re(lambda) / |lambda| it was before zeta_accuracy existed, bit for bit, and the lowest twelve match
 * the values `gearrotor modes --json` printed before the change (10 digits) to 1e-9 relative; the
 * accuracy is at least 1e5 times smaller than each. */
static void test_damped_unchanged(void **state) {
  (void)state;
  static const double before[12] = {0.004518475912, 0.00535799182, 0.005552610689, 0.005718583794,
                                    0.01958063259,  0.01984359359, 0.02516786388,  0.02651912515,
                                    0.02584568492,  0.02835681146, 0.07134331599,  0.07249103506};
  gr_model_t model;
  build("examples/seed-baseline.yaml", &model);
  gr_modes_t modes;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_modal_solve(&model, 3000 * RPM, &modes, &err), GR_OK);
  size_t j = 0;
  for (size_t k = 0; k < modes.n_modes; ++k) {
    const gr_mode_t *m = &modes.modes[k];
    if (m->rigid)
      continue;
    assert_true(m->zeta == raw_zeta(m));
    if (fabs(m->zeta) < 1.0)
      assert_true(m->log_dec == 2 * GR_PI * m->zeta / sqrt(1 - m->zeta * m->zeta));
    if (j < 12) {
      if (!(fabs(m->zeta - before[j]) <= 1e-9 * before[j]))
        fail_msg("mode %zu: zeta %.12g, before %.12g", m->number, m->zeta, before[j]);
      assert_true(m->zeta_accuracy > 0.0 && m->zeta_accuracy < 1e-5 * m->zeta);
    }
    j++;
  }
  assert_true(j >= 12);
  gr_modes_free(&modes);
  gr_model_free(&model);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_undamped_is_zero),
      cmocka_unit_test(test_damped_unchanged),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
