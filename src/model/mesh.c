/* Helical mesh kinematics: the one place the tooth-normal direction is derived.
 * The derivation, and how it relates to the paper's Delta-d expression, is in
 * docs/mesh-kinematics.md; the invariant tests in tests/model/test_mesh.c pin it. */
#include "gearrotor/model.h"

#include <math.h>

static void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

void gr_mesh_kinematics(const gr_gear_t *driver, const gr_gear_t *driven, double position_angle,
                        double driver_spin_sign, gr_mesh_link_t *link) {
  const double s1 = driver_spin_sign >= 0 ? 1.0 : -1.0;
  const double e_psi[3] = {cos(position_angle), sin(position_angle), 0};   /* centre 1 -> centre 2 */
  const double e_perp[3] = {-sin(position_angle), cos(position_angle), 0}; /* z x e_psi */
  const double alpha_t = driver->transverse_pressure_angle;
  const double beta_b = driver->base_helix_angle;

  /* Transverse line of action: along the driver's pitch-point velocity, tilted by alpha_t so that
   * a compressive tooth force pushes the centres apart. */
  double t[3];
  for (int i = 0; i < 3; ++i)
    t[i] = s1 * cos(alpha_t) * e_perp[i] + sin(alpha_t) * e_psi[i];

  /* The tooth normal is perpendicular to the helix line on the base cylinder. A right-hand helix
   * advances along +z while turning counter-clockwise, which puts the normal's axial component
   * at -sin(beta_b) for a driver spinning about +z; the sign flips with the hand and the spin. */
  double s_h = 0;
  if (driver->hand == GR_HAND_RIGHT)
    s_h = -s1;
  else if (driver->hand == GR_HAND_LEFT)
    s_h = s1;
  for (int i = 0; i < 3; ++i)
    link->normal[i] = cos(beta_b) * t[i];
  link->normal[2] += s_h * sin(beta_b);

  /* Lever arms from the gear centres to the pitch point. When the study gives base radii that
   * disagree with r_p cos(alpha_t) (the paper's Table 1 does), the arms are scaled so that the
   * torsional coefficient is exactly r_b cos(beta_b), the kinematic meaning of a base radius. */
  const double arm1 = driver->base_radius / cos(alpha_t);
  const double arm2 = driven->base_radius / cos(alpha_t);
  double r1[3], r2[3];
  for (int i = 0; i < 3; ++i) {
    r1[i] = arm1 * e_psi[i];
    r2[i] = -arm2 * e_psi[i];
    link->contact[i] = r1[i];
  }

  /* delta = n . [(u1 + th1 x r1) - (u2 + th2 x r2)] and n . (th x r) = th . (r x n). */
  double m1[3], m2[3];
  cross(r1, link->normal, m1);
  cross(r2, link->normal, m2);
  for (int i = 0; i < 3; ++i) {
    link->v[i] = link->normal[i];
    link->v[3 + i] = m1[i];
    link->v[6 + i] = -link->normal[i];
    link->v[9 + i] = -m2[i];
  }
}
