/* Settling of a transient from its Poincare samples (see analysis.h, "Settling of a transient"). */
#include "gearrotor/analysis.h"

#include <math.h>

gr_settle_options_t gr_settle_options_default(void) {
  /* Two blocks of 25 make the 50 samples by which a sweep's settledness check compares the halves of
   * its 100-sample record; tol_mean and tol_spread are a fifth and a quarter of that check's (0.05 and
   * 0.2 of the spread), so a transient ended here leaves a record that check accepts. */
  return (gr_settle_options_t){
      .block = 25, .min_samples = 50, .tol_mean = 0.01, .tol_spread = 0.05, .z = 3.0};
}

typedef struct {
  double mean, sd;
} moments_t;

/* Mean and standard deviation (n - 1) of x[i * stride], i in [first, first + count), or with steps of
 * the count - 1 steps |x[i] - x[i - 1]| inside that block. */
static moments_t moments(const double *x, size_t stride, size_t first, size_t count, bool steps) {
  double s = 0, ss = 0;
  if (steps) {
    ++first;
    --count;
  }
  for (size_t i = first; i < first + count; ++i) {
    const double v = steps ? fabs(x[i * stride] - x[(i - 1) * stride]) : x[i * stride];
    s += v;
    ss += v * v;
  }
  const double m = s / (double)count;
  const double var = (ss - s * m) / (double)(count - 1);
  return (moments_t){m, var > 0 ? sqrt(var) : 0.0};
}

/* The two blocks agree in mean and spread within the deterministic tolerance plus the noise allowance. */
static bool agree(moments_t a, moments_t b, size_t block, double scale, const gr_settle_options_t *o) {
  const double k = (double)block;
  const double se_mean = sqrt((a.sd * a.sd + b.sd * b.sd) / k);
  /* The standard error of a standard deviation estimated from k samples is about sd / sqrt(2 (k - 1)). */
  const double se_sd = sqrt((a.sd * a.sd + b.sd * b.sd) / (2 * (k - 1)));
  return fabs(a.mean - b.mean) <= o->tol_mean * scale + o->z * se_mean &&
         fabs(a.sd - b.sd) <= o->tol_spread * scale + o->z * se_sd;
}

bool gr_settle_stationary(const double *x, size_t n, size_t n_obs, const double *floor,
                          const gr_settle_options_t *opt) {
  const gr_settle_options_t o = opt ? *opt : gr_settle_options_default();
  const size_t b = o.block;
  if (!x || n_obs == 0 || b < 3 || n < o.min_samples || n < 2 * b)
    return false;
  const size_t first = n - 2 * b;
  for (size_t j = 0; j < n_obs; ++j) {
    const double *col = x + j;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = first; i < n; ++i) {
      if (!isfinite(col[i * n_obs]))
        return false;
      lo = fmin(lo, col[i * n_obs]);
      hi = fmax(hi, col[i * n_obs]);
    }
    const double fl = floor && isfinite(floor[j]) ? floor[j] : 0.0;
    const double scale = fmax(hi - lo, fl);
    for (int steps = 0; steps < 2; ++steps) {
      const moments_t a = moments(col, n_obs, first, b, steps), c = moments(col, n_obs, first + b, b, steps);
      if (!agree(a, c, b, scale, &o))
        return false;
    }
  }
  return true;
}
