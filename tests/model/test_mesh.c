/* Invariants of the helical mesh kinematics (docs/mesh-kinematics.md). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "fixtures.h"
#include "gearrotor/model.h"

static const double DEG = GR_PI / 180.0;

static void pair(gr_system_t *sys, double helix, gr_mesh_link_t *link, double psi, double spin) {
  fx_init(sys);
  size_t s1 = fx_shaft(sys, "a", 0.3, 0.02, 0, 2), s2 = fx_shaft(sys, "b", 0.3, 0.02, 0, 2);
  size_t g1 = fx_gear(sys, "g1", s1, 0.15, 40, 0.003, helix, GR_HAND_RIGHT, 1.8);
  size_t g2 = fx_gear(sys, "g2", s2, 0.15, 50, 0.003, helix, GR_HAND_LEFT, 2.1);
  memset(link, 0, sizeof *link);
  gr_mesh_kinematics(&sys->gears[g1], &sys->gears[g2], psi, spin, link);
}

static double delta(const gr_mesh_link_t *l, const double q1[6], const double q2[6]) {
  double d = 0;
  for (int i = 0; i < 6; ++i)
    d += l->v[i] * q1[i] + l->v[6 + i] * q2[i];
  return d;
}

static void test_unit_normal(void **state) {
  (void)state;
  gr_system_t sys;
  gr_mesh_link_t l;
  pair(&sys, 20 * DEG, &l, 37 * DEG, 1);
  assert_true(fabs(hypot(l.normal[0], hypot(l.normal[1], l.normal[2])) - 1) < 1e-14);
  /* Axial share is sin(beta_b); transverse share cos(beta_b). */
  assert_true(fabs(fabs(l.normal[2]) - sin(sys.gears[0].base_helix_angle)) < 1e-14);
  gr_system_free(&sys);
}

/* Both gears translating together, in any direction, do not deflect the teeth. */
static void test_common_translation(void **state) {
  (void)state;
  gr_system_t sys;
  gr_mesh_link_t l;
  pair(&sys, 20 * DEG, &l, 10 * DEG, 1);
  const double q[6] = {1e-4, -2e-4, 3e-4, 0, 0, 0};
  assert_true(fabs(delta(&l, q, q)) < 1e-18);
  gr_system_free(&sys);
}

/* A small rigid rotation of the whole gearbox (both centres move as points of one body, both gears
 * rotate by the same vector) does not deflect the teeth either: P is one material point of both. */
static void test_rigid_rotation_of_the_pair(void **state) {
  (void)state;
  gr_system_t sys;
  gr_mesh_link_t l;
  const double psi = 25 * DEG;
  pair(&sys, 20 * DEG, &l, psi, 1);
  const double a = sys.gears[0].pitch_radius + sys.gears[1].pitch_radius;
  const double O2[3] = {a * cos(psi), a * sin(psi), 0};
  const double th[3] = {2e-4, -1e-4, 3e-4};
  /* u(O) = th x O for gear centres, O1 at the origin. */
  const double u2[3] = {th[1] * O2[2] - th[2] * O2[1], th[2] * O2[0] - th[0] * O2[2],
                        th[0] * O2[1] - th[1] * O2[0]};
  const double q1[6] = {0, 0, 0, th[0], th[1], th[2]};
  const double q2[6] = {u2[0], u2[1], u2[2], th[0], th[1], th[2]};
  assert_true(fabs(delta(&l, q1, q2)) < 1e-16);
  gr_system_free(&sys);
}

/* Rotations in the gear ratio, r_b1 theta_1 = -r_b2 theta_2, roll the teeth without deflection. */
static void test_counter_rotation(void **state) {
  (void)state;
  gr_system_t sys;
  gr_mesh_link_t l;
  pair(&sys, 20 * DEG, &l, 0, 1);
  const double th1 = 1e-3, th2 = -sys.gears[0].base_radius * th1 / sys.gears[1].base_radius;
  const double q1[6] = {0, 0, 0, 0, 0, th1}, q2[6] = {0, 0, 0, 0, 0, th2};
  assert_true(fabs(delta(&l, q1, q2)) < 1e-18);
  /* The torsional coefficients are r_b cos(beta_b) (driver) and r_b cos(beta_b) (driven, same sign). */
  const double cb = cos(sys.gears[0].base_helix_angle);
  assert_true(fabs(l.v[5] - sys.gears[0].base_radius * cb) < 1e-15);
  assert_true(fabs(l.v[11] - sys.gears[1].base_radius * cb) < 1e-15);
  gr_system_free(&sys);
}

/* beta = 0: the normal lies in the transverse plane along the line of action, no axial or
 * tilt coupling: the spur-gear form  delta = t.(u1 - u2) + r_b1 th1z + r_b2 th2z. */
static void test_spur_limit(void **state) {
  (void)state;
  gr_system_t sys;
  gr_mesh_link_t l;
  const double psi = 30 * DEG;
  pair(&sys, 0, &l, psi, 1);
  const double at = 20 * DEG;
  const double t[3] = {-sin(psi) * cos(at) + cos(psi) * sin(at), cos(psi) * cos(at) + sin(psi) * sin(at), 0};
  const double spur[12] = {t[0],  t[1],  0, 0, 0, sys.gears[0].base_radius,
                           -t[0], -t[1], 0, 0, 0, sys.gears[1].base_radius};
  for (int i = 0; i < 12; ++i)
    assert_true(fabs(l.v[i] - spur[i]) < 1e-15);
  gr_system_free(&sys);
}

/* The mesh force F n acts as -F n on gear 1 and +F n on gear 2 at P: forces balance and the
 * moments about gear 1's centre balance once gear 2's force is carried over from O2. */
static void test_force_and_moment_balance(void **state) {
  (void)state;
  gr_system_t sys;
  gr_mesh_link_t l;
  const double psi = 40 * DEG;
  pair(&sys, 20 * DEG, &l, psi, 1);
  const double a = sys.gears[0].pitch_radius + sys.gears[1].pitch_radius;
  const double O2[3] = {a * cos(psi), a * sin(psi), 0};
  /* Generalised forces f = -F v with F = 1 N. */
  double f1[6], f2[6];
  for (int i = 0; i < 6; ++i) {
    f1[i] = -l.v[i];
    f2[i] = -l.v[6 + i];
  }
  for (int i = 0; i < 3; ++i)
    assert_true(fabs(f1[i] + f2[i]) < 1e-15);
  const double m_from_f2[3] = {O2[1] * f2[2] - O2[2] * f2[1], O2[2] * f2[0] - O2[0] * f2[2],
                               O2[0] * f2[1] - O2[1] * f2[0]};
  for (int i = 0; i < 3; ++i)
    assert_true(fabs(f1[3 + i] + f2[3 + i] + m_from_f2[i]) < 1e-15);
  /* Power flow: the force on the driver opposes its spin (+z); on the driven gear it drives its
   * spin (-z): both torques about z are negative. */
  assert_true(f1[5] < 0 && f2[5] < 0);
  /* Compression pushes the centres apart: the force on gear 2 points away from gear 1. */
  assert_true(f2[0] * cos(psi) + f2[1] * sin(psi) > 0);
  gr_system_free(&sys);
}

/* Hand and spin: a right-hand driver spinning +z is pushed towards +z; reversing the hand or the
 * spin reverses the thrust, and the transverse part is unchanged by the hand. */
static void test_thrust_direction(void **state) {
  (void)state;
  gr_system_t sys;
  gr_mesh_link_t l, r;
  pair(&sys, 20 * DEG, &l, 0, 1);
  assert_true(-l.v[2] > 0);
  sys.gears[0].hand = GR_HAND_LEFT;
  gr_mesh_kinematics(&sys.gears[0], &sys.gears[1], 0, 1, &r);
  assert_true(fabs(r.v[2] + l.v[2]) < 1e-15);
  assert_true(fabs(r.v[0] - l.v[0]) < 1e-15 && fabs(r.v[1] - l.v[1]) < 1e-15);
  sys.gears[0].hand = GR_HAND_RIGHT;
  gr_mesh_kinematics(&sys.gears[0], &sys.gears[1], 0, -1, &r);
  assert_true(fabs(r.v[2] + l.v[2]) < 1e-15);
  gr_system_free(&sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_unit_normal),
      cmocka_unit_test(test_common_translation),
      cmocka_unit_test(test_rigid_rotation_of_the_pair),
      cmocka_unit_test(test_counter_rotation),
      cmocka_unit_test(test_spur_limit),
      cmocka_unit_test(test_force_and_moment_balance),
      cmocka_unit_test(test_thrust_direction),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
