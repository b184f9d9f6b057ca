/* Test series for the analysis tests: Lorenz (own RK4), Henon, logistic. Header-only, static. */
#ifndef GR_TEST_SERIES_FIXTURES_H
#define GR_TEST_SERIES_FIXTURES_H

#include <stddef.h>

static inline void lorenz_rhs(const double *s, double *d) {
  d[0] = 10.0 * (s[1] - s[0]);
  d[1] = s[0] * (28.0 - s[2]) - s[1];
  d[2] = s[0] * s[1] - (8.0 / 3.0) * s[2];
}

/* n states (x, y, z) row-major, RK4 at dt, after `transient` discarded steps from (1, 1, 1). */
static inline void lorenz_series(double *out, size_t n, double dt, size_t transient) {
  double s[3] = {1, 1, 1};
  for (size_t i = 0; i < transient + n; ++i) {
    if (i >= transient)
      for (int k = 0; k < 3; ++k)
        out[(i - transient) * 3 + k] = s[k];
    double k1[3], k2[3], k3[3], k4[3], t[3];
    lorenz_rhs(s, k1);
    for (int k = 0; k < 3; ++k)
      t[k] = s[k] + 0.5 * dt * k1[k];
    lorenz_rhs(t, k2);
    for (int k = 0; k < 3; ++k)
      t[k] = s[k] + 0.5 * dt * k2[k];
    lorenz_rhs(t, k3);
    for (int k = 0; k < 3; ++k)
      t[k] = s[k] + dt * k3[k];
    lorenz_rhs(t, k4);
    for (int k = 0; k < 3; ++k)
      s[k] += dt / 6.0 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
  }
}

/* Henon map a = 1.4, b = 0.3, n points (x, y) after 1000 discarded iterates. */
static inline void henon_series(double *out, size_t n) {
  double x = 0.1, y = 0.1;
  for (size_t i = 0; i < 1000 + n; ++i) {
    double xn = 1 - 1.4 * x * x + y;
    y = 0.3 * x;
    x = xn;
    if (i >= 1000) {
      out[(i - 1000) * 2] = x;
      out[(i - 1000) * 2 + 1] = y;
    }
  }
}

static inline void logistic_series(double *out, size_t n, double r, double x0, size_t transient) {
  double x = x0;
  for (size_t i = 0; i < transient + n; ++i) {
    x = r * x * (1 - x);
    if (i >= transient)
      out[i - transient] = x;
  }
}

#endif
