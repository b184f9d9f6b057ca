/* Test systems shared by the Lyapunov and classification tests (header-only, static functions). */
#ifndef GR_TEST_LYAP_SYSTEMS_H
#define GR_TEST_LYAP_SYSTEMS_H

#include <math.h>

#include "gearrotor/core.h"
#include "gearrotor/lyapunov.h"

/* Double-well Duffing x'' + c x' - x + x^3 = gamma cos(w t), state (x, v). */
typedef struct {
  double c, gamma, w;
} duffing_t;

static gr_status duffing_rhs(double t, const double *y, double *f, void *ctx) {
  const duffing_t *p = ctx;
  f[0] = y[1];
  f[1] = y[0] - y[0] * y[0] * y[0] - p->c * y[1] + p->gamma * cos(p->w * t);
  return GR_OK;
}

static gr_status duffing_jac(double t, const double *y, double *j, void *ctx) {
  const duffing_t *p = ctx;
  (void)t;
  j[0] = 0.0;
  j[1] = 1.0 - 3.0 * y[0] * y[0];
  j[2] = 1.0;
  j[3] = -p->c;
  return GR_OK;
}

static gr_ode_t duffing_ode(duffing_t *p) {
  gr_ode_t o = {.n = 2, .rhs = duffing_rhs, .jac = duffing_jac, .ctx = p};
  return o;
}

#endif
