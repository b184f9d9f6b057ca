/* ISO 6336-1:2019 method B dynamic factor K_v (6.4) of the seed pair against the hand calculation of
 * docs/kv-iso6336.md, and the standard's structure: the ranges meet at N = 1.15 and 1.5 (eq. (22)),
 * K_v -> 1 at low speed (eq. (13)), N_S's two cases (eq. (11), (12)). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gearrotor/config.h"
#include "gearrotor/model.h"
#include "gearrotor/study_spec.h"

/* |a - b| <= rel |b|: the doc quotes five or more significant digits, so 1e-4 relative is within
 * its last digit. */
#define REL(a, b, rel)                                                                                       \
  do {                                                                                                       \
    const double a_ = (a), b_ = (b);                                                                         \
    if (!(fabs(a_ - b_) <= (rel)*fabs(b_))) {                                                                \
      print_error("%s = %.9g, expected %.9g (relative %.3g)\n", #a, a_, b_, (double)(rel));                  \
      fail();                                                                                                \
    }                                                                                                        \
  } while (0)

static const double RPM = GR_PI / 30.0; /* rad/s per rpm */

typedef struct {
  gr_study_t study;
  const gr_gear_t *g1, *g2;
  double torque;
  gr_kv_options_t opt;
} seed_t;

static int setup(void **state) {
  static seed_t s;
  memset(&s, 0, sizeof s);
  char path[1024];
  snprintf(path, sizeof path, "%s/examples/seed-baseline.yaml", GR_SOURCE_DIR);
  gr_error_t err;
  gr_error_init(&err);
  if (gr_config_load(path, &s.study, &err) != GR_OK) {
    print_error("%s\n", err.text);
    return -1;
  }
  const gr_mesh_t *m = &s.study.system.meshes[0];
  s.g1 = &s.study.system.gears[m->gear1];
  s.g2 = &s.study.system.gears[m->gear2];
  s.torque = s.study.system.drive.torque; /* the drive is on the pinion's shaft */
  if (gr_kv_options_default(s.g1, s.g2, 6, &s.opt, &err) != GR_OK)
    return -1;
  *state = &s;
  return 0;
}

static int teardown(void **state) {
  seed_t *s = *state;
  gr_study_free(&s->study);
  return 0;
}

static gr_kv_iso6336_t kv_at(const seed_t *s, double rpm, const gr_kv_options_t *opt) {
  gr_kv_iso6336_t kv;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_kv_iso6336(s->g1, s->g2, s->torque, rpm * RPM, opt, &kv, &err), GR_OK);
  return kv;
}

/* docs/kv-iso6336.md, every intermediate value to 1e-4 relative (the doc's digits). */
static void test_seed_hand_calculation(void **state) {
  const seed_t *s = *state;
  assert_true(s->torque == 50.0);
  /* the defaults: ISO 1328-1:2013 grade 6, case-hardened running-in, no tip relief, K_A = 1 */
  REL(s->opt.application_factor, 1.0, 1e-15);
  REL(s->opt.f_pb, 9.0, 1e-12);
  REL(s->opt.f_falpha, 9.4, 1e-12);
  REL(s->opt.y_p, 0.675, 1e-12);
  REL(s->opt.y_f, 0.705, 1e-12);
  assert_true(s->opt.tip_relief == 0.0);

  gr_kv_iso6336_t kv = kv_at(s, 1000, &s->opt);
  REL(kv.tangential_force, 783.077, 1e-4);
  REL(kv.line_load, 39.1539, 1e-4);
  REL(kv.mesh.c_prime, 10.5701, 1e-4);
  REL(kv.mesh.c_gamma_alpha, 15.2079, 1e-4);
  REL(s->g1->polar_inertia, 3.80099e-3, 1e-4);
  REL(s->g2->polar_inertia, 6.89073e-3, 1e-4);
  REL(kv.mass_per_width[0], 0.0536096, 1e-4);
  REL(kv.mass_per_width[1], 0.0622001, 1e-4);
  REL(kv.reduced_mass, 0.0287931, 1e-4);
  REL(kv.resonance_rpm, 5486.58, 1e-4);
  REL(kv.resonance_speed, 5486.58 * RPM, 1e-4);
  REL(kv.n_s, 0.719006, 1e-4);
  REL(kv.total_contact_ratio, 2.31081, 1e-4);
  const double cv[7] = {0.32, 0.283468, 0.127862, 0.521880, 0.47, 0.210227, 0.978564};
  for (int i = 0; i < 7; ++i)
    REL(kv.c_v[i], cv[i], 1e-4);
  REL(kv.f_pb_eff, 8.325, 1e-12);
  REL(kv.f_f_eff, 8.695, 1e-12);
  REL(kv.b_p, 2.24744, 1e-4);
  REL(kv.b_f, 2.34733, 1e-4);
  REL(kv.b_k, 1.0, 1e-15);
  REL(kv.k_sub, 1.51243, 1e-4);
  REL(kv.kv_resonance, 2.90645, 1e-4);
  REL(kv.kv_supercritical, 2.52833, 1e-4);

  /* K_v at the four speeds of the doc's table */
  REL(kv.resonance_ratio, 0.182263, 1e-4);
  assert_string_equal(kv.range, "subcritical");
  REL(kv.kv, 1.27566, 1e-4);
  kv = kv_at(s, 3000, &s->opt);
  assert_string_equal(kv.range, "subcritical");
  REL(kv.resonance_ratio, 0.546789, 1e-4);
  REL(kv.kv, 1.82698, 1e-4);
  kv = kv_at(s, 6000, &s->opt);
  assert_string_equal(kv.range, "main resonance");
  REL(kv.resonance_ratio, 1.09358, 1e-4);
  REL(kv.kv, 2.90645, 1e-4);
  kv = kv_at(s, 9000, &s->opt);
  assert_string_equal(kv.range, "supercritical");
  REL(kv.resonance_ratio, 1.64037, 1e-4);
  REL(kv.kv, 2.52833, 1e-4);
  /* the direction of rotation does not matter */
  gr_kv_iso6336_t neg;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_kv_iso6336(s->g1, s->g2, -s->torque, -9000 * RPM, &s->opt, &neg, &err), GR_OK);
  REL(neg.kv, kv.kv, 1e-15);
}

/* eq. (22): the intermediate range is the straight line from K_v(1.15) (main resonance, eq. (20)) to
 * K_v(1.5) (supercritical, eq. (21)), so K_v is continuous there: within 1e-9 of each end 1e-9 away
 * in N (the line's slope is about 1 per unit N). */
static void test_range_continuity(void **state) {
  const seed_t *s = *state;
  const double nE = kv_at(s, 1000, &s->opt).resonance_rpm;
  const double h = 1e-9;
  gr_kv_iso6336_t a = kv_at(s, 1.15 * nE * (1 - h), &s->opt), b = kv_at(s, 1.15 * nE * (1 + h), &s->opt);
  assert_string_equal(a.range, "main resonance");
  assert_string_equal(b.range, "intermediate");
  assert_true(fabs(a.kv - b.kv) <= 1e-8);
  a = kv_at(s, 1.5 * nE * (1 - h), &s->opt);
  b = kv_at(s, 1.5 * nE * (1 + h), &s->opt);
  assert_string_equal(a.range, "intermediate");
  assert_string_equal(b.range, "supercritical");
  assert_true(fabs(a.kv - b.kv) <= 1e-8);
  /* At N_S the standard's subcritical line N K + 1 does not meet K_v,res: ISO's own jump, kept. */
  a = kv_at(s, a.n_s * nE, &s->opt);
  assert_string_equal(a.range, "subcritical");
  REL(a.kv, 1 + a.n_s * a.k_sub, 1e-12);
}

/* eq. (13): K_v = N K + 1 -> 1 as n1 -> 0 (N K at 10 rpm: 1.8e-3 x 1.51). */
static void test_low_speed(void **state) {
  const seed_t *s = *state;
  gr_kv_iso6336_t kv = kv_at(s, 10, &s->opt);
  assert_string_equal(kv.range, "subcritical");
  assert_true(kv.kv > 1.0 && kv.kv - 1.0 < 3e-3);
  kv = kv_at(s, 0, &s->opt);
  REL(kv.kv, 1.0, 1e-15);
}

/* eq. (11), (12): N_S = 0.5 + 0.35 sqrt(F_t K_A / b / 100) below 100 N/mm, 0.85 from it. K_A scales
 * the line load: K_A = 2 gives 78.3 N/mm, K_A = 3 gives 117.5 N/mm. */
static void test_ns_cases(void **state) {
  const seed_t *s = *state;
  gr_kv_options_t opt = s->opt;
  opt.application_factor = 2.0;
  gr_kv_iso6336_t kv = kv_at(s, 1000, &opt);
  REL(kv.line_load, 2 * 39.1539, 1e-4);
  REL(kv.n_s, 0.5 + 0.35 * sqrt(kv.line_load / 100), 1e-14);
  opt.application_factor = 3.0;
  kv = kv_at(s, 1000, &opt);
  assert_true(kv.line_load > 100);
  REL(kv.n_s, 0.85, 1e-15);
  /* at exactly 100 N/mm both formulas give 0.85 */
  opt.application_factor = 100.0 / 39.15385919941285;
  kv = kv_at(s, 1000, &opt);
  REL(kv.n_s, 0.85, 1e-9);
}

/* Bad input is GR_E_INPUT, not a number. */
static void test_bad_input(void **state) {
  const seed_t *s = *state;
  gr_kv_iso6336_t kv;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_kv_iso6336(s->g1, s->g2, 0.0, 100, &s->opt, &kv, &err), GR_E_INPUT);
  gr_kv_options_t opt = s->opt;
  opt.f_pb = -1;
  assert_int_equal(gr_kv_iso6336(s->g1, s->g2, 50, 100, &opt, &kv, &err), GR_E_INPUT);
  assert_int_equal(gr_kv_options_default(s->g1, s->g2, 0, &opt, &err), GR_E_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_seed_hand_calculation),
      cmocka_unit_test(test_range_continuity),
      cmocka_unit_test(test_low_speed),
      cmocka_unit_test(test_ns_cases),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
