/* Largest Lyapunov exponent from a scalar time series (Rosenstein, Collins & De Luca 1993). */
#include "gearrotor/analysis.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void gr_rosenstein_options_default(gr_rosenstein_options_t *o) {
  *o = (gr_rosenstein_options_t){
      .delay = 1, .dim = 3, .theiler = 0, .max_steps = 800, .max_ref = 2000, .fit_lo = 0, .fit_hi = 0};
}

void gr_rosenstein_free(gr_rosenstein_t *r) {
  if (!r)
    return;
  free(r->divergence);
  memset(r, 0, sizeof *r);
}

static double dist2(const double *x, size_t i, size_t j, size_t delay, size_t dim, double cap) {
  double s = 0;
  for (size_t k = 0; k < dim && s < cap; ++k) {
    double e = x[i + k * delay] - x[j + k * delay];
    s += e * e;
  }
  return s;
}

gr_status gr_lyapunov_rosenstein(const double *x, size_t n, double sample_rate,
                                 const gr_rosenstein_options_t *opt, gr_rosenstein_t *out, gr_error_t *err) {
  if (!x || !out || !opt)
    return gr_error_add(err, GR_E_INPUT, "gr_lyapunov_rosenstein: NULL argument");
  memset(out, 0, sizeof *out);
  gr_rosenstein_options_t o = *opt;
  if (o.delay < 1 || o.dim < 1 || o.max_steps < 4)
    return gr_error_add(err, GR_E_INPUT, "Rosenstein: delay %zu, dim %zu must be >= 1, max_steps %zu >= 4",
                        o.delay, o.dim, o.max_steps);
  if (!(sample_rate > 0) || !isfinite(sample_rate))
    return gr_error_add(err, GR_E_INPUT, "Rosenstein: sample rate %g must be positive", sample_rate);
  size_t theiler = o.theiler ? o.theiler : o.delay * o.dim;
  size_t m_all = gr_embed_count(n, o.delay, o.dim);
  if (m_all < o.max_steps + 2 * theiler + 20)
    return gr_error_add(err, GR_E_INPUT,
                        "Rosenstein: %zu delay vectors too few for %zu steps and Theiler window %zu", m_all,
                        o.max_steps, theiler);
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(x[i]))
      return gr_error_add(err, GR_E_NUMERIC, "Rosenstein: sample %zu is not finite", i);
  double mean = 0, var = 0;
  for (size_t i = 0; i < n; ++i)
    mean += x[i];
  mean /= (double)n;
  for (size_t i = 0; i < n; ++i)
    var += (x[i] - mean) * (x[i] - mean);
  double dup = 1e-20 * var / (double)n * (double)o.dim; /* (1e-10 rms)^2 per coordinate: duplicates */
  size_t m = m_all - o.max_steps;                       /* vectors that can be followed for max_steps */
  size_t ns = o.max_steps;
  double *sum = gr_calloc(ns, sizeof *sum, err), *cnt = gr_calloc(ns, sizeof *cnt, err);
  if (!sum || !cnt) {
    free(sum);
    free(cnt);
    return GR_E_NOMEM;
  }
  size_t stride = (o.max_ref && m > o.max_ref) ? (m + o.max_ref - 1) / o.max_ref : 1;
  for (size_t i = 0; i < m; i += stride) {
    double best = INFINITY;
    size_t jb = m;
    for (size_t j = 0; j < m; ++j) {
      if ((i > j ? i - j : j - i) <= theiler)
        continue;
      double s = dist2(x, i, j, o.delay, o.dim, best);
      if (s < best && s > dup) {
        best = s;
        jb = j;
      }
    }
    if (jb == m)
      continue;
    for (size_t t = 0; t < ns; ++t) {
      double s = dist2(x, i + t, jb + t, o.delay, o.dim, INFINITY);
      if (s > 0) {
        sum[t] += 0.5 * log(s);
        cnt[t] += 1;
      }
    }
  }
  out->divergence = gr_calloc(ns, sizeof *out->divergence, err);
  if (!out->divergence) {
    free(sum);
    free(cnt);
    return GR_E_NOMEM;
  }
  out->n_steps = ns;
  for (size_t t = 0; t < ns; ++t)
    out->divergence[t] = cnt[t] > 0 ? sum[t] / cnt[t] : NAN;
  free(sum);
  free(cnt);
  const double *y = out->divergence;
  for (size_t t = 0; t < ns; ++t)
    if (!isfinite(y[t])) {
      gr_rosenstein_free(out);
      return gr_error_add(err, GR_E_NUMERIC, "Rosenstein: no neighbour pairs at step %zu", t);
    }
  size_t lo = o.fit_lo, hi = o.fit_hi;
  if (hi == 0) {
    double ysat = 0;
    size_t q0 = ns - ns / 4;
    for (size_t t = q0; t < ns; ++t)
      ysat += y[t];
    ysat /= (double)(ns - q0);
    double delta = ysat - y[0];
    if (delta < 0.5) {
      lo = 0;
      hi = ns - 1;
    } else {
      lo = 0;
      while (lo < ns && y[lo] < y[0] + 0.3 * delta)
        ++lo;
      hi = lo;
      while (hi < ns && y[hi] < y[0] + 0.7 * delta)
        ++hi;
      if (hi >= ns)
        hi = ns - 1;
    }
  }
  if (hi >= ns || lo + 2 > hi) {
    gr_rosenstein_free(out);
    return gr_error_add(err, GR_E_INPUT, "Rosenstein: fit range %zu .. %zu not usable (curve of %zu steps)",
                        lo, hi, ns);
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0, c = 0;
  for (size_t t = lo; t <= hi; ++t) {
    double tx = (double)t;
    sx += tx;
    sy += y[t];
    sxx += tx * tx;
    sxy += tx * y[t];
    c += 1;
  }
  double slope = (c * sxy - sx * sy) / (c * sxx - sx * sx);
  out->lambda = slope * sample_rate;
  out->intercept = (sy - slope * sx) / c;
  out->fit_lo = lo;
  out->fit_hi = hi;
  return GR_OK;
}
