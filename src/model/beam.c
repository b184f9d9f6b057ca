/* Shaft beam element: bending in two planes (Euler-Bernoulli or Timoshenko), axial, torsion.
 *
 * Bending uses the interdependent interpolation element (IIE) shape functions (Friswell et al.,
 * Dynamics of Rotating Machines, 2010, sec. 5.4; Przemieniecki 1968). With the shear parameter
 * Phi = 12 EI / (kappa G A L^2) = 0 they reduce to the cubic Hermite functions of the
 * Euler-Bernoulli element, so one routine gives both theories. The matrices are integrated by
 * 4-point Gauss-Legendre quadrature, exact for these cubic-by-cubic products, instead of being
 * typed in entry by entry: the shape functions are the only thing to get right.
 *
 * In each bending plane the element works on (w, psi): w the deflection, psi the section rotation
 * (= dw/dz without shear). x-z plane: w = x, psi = theta_y. y-z plane: w = y, psi = -theta_x
 * (the rotation vector convention: dx/dz = theta_y, dy/dz = -theta_x).
 */
#include "gearrotor/model.h"

#include <math.h>
#include <string.h>

enum { NE = 12 };

typedef struct {
  double w[4];   /* deflection shape functions */
  double dw[4];  /* d/dz of w */
  double psi[4]; /* section-rotation shape functions */
  double dpsi[4];
} plane_shape_t;

static void iie_shape(double xi, double L, double phi, plane_shape_t *s) {
  const double d = 1.0 + phi;
  const double xi2 = xi * xi, xi3 = xi2 * xi;
  s->w[0] = (1 - 3 * xi2 + 2 * xi3 + phi * (1 - xi)) / d;
  s->w[1] = L * (xi - 2 * xi2 + xi3 + 0.5 * phi * (xi - xi2)) / d;
  s->w[2] = (3 * xi2 - 2 * xi3 + phi * xi) / d;
  s->w[3] = L * (-xi2 + xi3 - 0.5 * phi * (xi - xi2)) / d;
  s->dw[0] = (-6 * xi + 6 * xi2 - phi) / (d * L);
  s->dw[1] = (1 - 4 * xi + 3 * xi2 + 0.5 * phi * (1 - 2 * xi)) / d;
  s->dw[2] = (6 * xi - 6 * xi2 + phi) / (d * L);
  s->dw[3] = (-2 * xi + 3 * xi2 - 0.5 * phi * (1 - 2 * xi)) / d;
  s->psi[0] = 6 * (xi2 - xi) / (L * d);
  s->psi[1] = (1 - 4 * xi + 3 * xi2 + phi * (1 - xi)) / d;
  s->psi[2] = 6 * (xi - xi2) / (L * d);
  s->psi[3] = (3 * xi2 - 2 * xi + phi * xi) / d;
  s->dpsi[0] = 6 * (2 * xi - 1) / (L * L * d);
  s->dpsi[1] = (-4 + 6 * xi - phi) / (L * d);
  s->dpsi[2] = 6 * (1 - 2 * xi) / (L * L * d);
  s->dpsi[3] = (6 * xi - 2 + phi) / (L * d);
}

/* Shear coefficient of a hollow circular section (Cowper 1966, as used by Friswell et al.). */
static double shear_coefficient(double nu, double d_outer, double d_inner) {
  const double m = d_inner / d_outer;
  const double m2 = m * m;
  const double a = (1 + m2) * (1 + m2);
  return 6 * (1 + nu) * a / ((7 + 6 * nu) * a + (20 + 12 * nu) * m2);
}

/* Plane DOF -> element DOF index and sign: x-z uses (x, ry), y-z uses (y, -rx). */
static const int plane_index[2][4] = {{0, 4, 6, 10}, {1, 3, 7, 9}};
static const double plane_sign[2][4] = {{1, 1, 1, 1}, {1, -1, 1, -1}};

static void add(double *A, int i, int j, double v) {
  A[i + NE * j] += v;
}

void gr_beam_element(const gr_beam_props_t *p, double *Me, double *Ke, double *Ge) {
  const double L = p->length;
  const double ro = 0.5 * p->outer_diameter, ri = 0.5 * p->inner_diameter;
  const double A = GR_PI * (ro * ro - ri * ri);
  const double I = 0.25 * GR_PI * (pow(ro, 4) - pow(ri, 4)); /* diametral second moment */
  const double J = 2 * I;                                    /* polar second moment */
  const double E = p->youngs_modulus, G = p->shear_modulus, rho = p->density;
  double phi = 0;
  double kappa = 1;
  if (p->timoshenko) {
    const double nu = E / (2 * G) - 1;
    kappa = shear_coefficient(nu, p->outer_diameter, p->inner_diameter);
    phi = 12 * E * I / (kappa * G * A * L * L);
  }

  if (Me)
    memset(Me, 0, sizeof(double) * NE * NE);
  if (Ke)
    memset(Ke, 0, sizeof(double) * NE * NE);
  if (Ge)
    memset(Ge, 0, sizeof(double) * NE * NE);

  /* 4-point Gauss-Legendre on [0, 1]. */
  const double g1 = 0.5 * sqrt(3.0 / 7.0 - 2.0 / 7.0 * sqrt(6.0 / 5.0));
  const double g2 = 0.5 * sqrt(3.0 / 7.0 + 2.0 / 7.0 * sqrt(6.0 / 5.0));
  const double w1 = 0.5 * (18.0 + sqrt(30.0)) / 36.0, w2 = 0.5 * (18.0 - sqrt(30.0)) / 36.0;
  const double gx[4] = {0.5 - g2, 0.5 - g1, 0.5 + g1, 0.5 + g2};
  const double gw[4] = {w2, w1, w1, w2};

  for (int q = 0; q < 4; ++q) {
    plane_shape_t s;
    iie_shape(gx[q], L, phi, &s);
    const double dz = gw[q] * L;
    /* Section rotations as element row vectors: theta_y = psi_xz, theta_x = -psi_yz. */
    double n_rx[NE] = {0}, n_ry[NE] = {0};
    for (int a = 0; a < 4; ++a) {
      n_ry[plane_index[0][a]] += plane_sign[0][a] * s.psi[a];
      n_rx[plane_index[1][a]] -= plane_sign[1][a] * s.psi[a];
    }
    for (int plane = 0; plane < 2; ++plane) {
      for (int a = 0; a < 4; ++a) {
        const int ia = plane_index[plane][a];
        const double sa = plane_sign[plane][a];
        for (int b = 0; b < 4; ++b) {
          const int ib = plane_index[plane][b];
          const double sab = sa * plane_sign[plane][b];
          if (Me) {
            double m = rho * A * s.w[a] * s.w[b];
            if (p->rotary_inertia)
              m += rho * I * s.psi[a] * s.psi[b];
            add(Me, ia, ib, sab * m * dz);
          }
          if (Ke) {
            double k = E * I * s.dpsi[a] * s.dpsi[b];
            if (p->timoshenko)
              k += kappa * G * A * (s.dw[a] - s.psi[a]) * (s.dw[b] - s.psi[b]);
            add(Ke, ia, ib, sab * k * dz);
          }
        }
      }
    }
    /* Gyroscopic: the Lagrangian term Omega rho J theta_x' theta_y per unit length gives
     * G = rho J int (N_rx^T N_ry - N_ry^T N_rx) dz (skew), matching a disk's Ip [[0,1],[-1,0]]. */
    if (Ge) {
      for (int i = 0; i < NE; ++i)
        for (int j = 0; j < NE; ++j)
          add(Ge, i, j, rho * J * (n_rx[i] * n_ry[j] - n_ry[i] * n_rx[j]) * dz);
    }
  }

  /* Axial (z) and torsion (rz): linear shape functions, consistent mass. */
  const int ax[2] = {2, 8}, tor[2] = {5, 11};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      const double same = (a == b) ? 1.0 : -1.0;
      const double mass_factor = (a == b) ? 2.0 : 1.0;
      if (Ke) {
        add(Ke, ax[a], ax[b], same * E * A / L);
        add(Ke, tor[a], tor[b], same * G * J / L);
      }
      if (Me) {
        add(Me, ax[a], ax[b], mass_factor * rho * A * L / 6.0);
        add(Me, tor[a], tor[b], mass_factor * rho * J * L / 6.0);
      }
    }
  }
}
