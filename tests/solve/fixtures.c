#include "fixtures.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void fx_sdof_exact(double m, double c, double k, double F, double W, double x0, double v0, double t,
                   double *x, double *v) {
  /* Steady state X = F / (k - m W^2 + i c W), x_p = Re(X e^{iWt}). */
  double dr = k - m * W * W, di = c * W, den = dr * dr + di * di;
  double Xr = F * dr / den, Xi = -F * di / den;
  double cw = cos(W * t), sw = sin(W * t);
  double xp = Xr * cw - Xi * sw, vp = -W * (Xr * sw + Xi * cw);
  /* Transient from the remaining initial conditions. */
  double wn = sqrt(k / m), zeta = c / (2.0 * sqrt(k * m)), sigma = zeta * wn,
         wd = wn * sqrt(1.0 - zeta * zeta);
  double A = x0 - Xr, B = ((v0 + W * Xi) + sigma * A) / wd;
  double e = exp(-sigma * t), cd = cos(wd * t), sd = sin(wd * t);
  *x = xp + e * (A * cd + B * sd);
  *v = vp + e * ((-sigma * A + wd * B) * cd + (-sigma * B - wd * A) * sd);
}

void fx_chain(fx_linear_t *s, size_t n, const double *m, const double *k, double alpha, double beta) {
  memset(s, 0, sizeof *s);
  s->n = n;
  s->alpha = alpha;
  s->beta = beta;
  for (size_t i = 0; i < n; ++i) {
    s->M[i * n + i] = m[i];
    s->K[i * n + i] += k[i];
    if (i > 0) {
      s->K[(i - 1) * n + (i - 1)] += k[i];
      s->K[i * n + (i - 1)] -= k[i];
      s->K[(i - 1) * n + i] -= k[i];
    }
  }
  for (size_t i = 0; i < n * n; ++i)
    s->C[i] = alpha * s->M[i] + beta * s->K[i];
  double Mw[FX_MAX_N * FX_MAX_N];
  memcpy(s->phi, s->K, sizeof s->phi);
  memcpy(Mw, s->M, sizeof Mw);
  double lam[FX_MAX_N];
  lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', (lapack_int)n, s->phi, (lapack_int)n, Mw,
                                  (lapack_int)n, lam);
  assert_int_equal(info, 0);
  for (size_t r = 0; r < n; ++r)
    s->w[r] = sqrt(lam[r]);
}

void fx_exact(const fx_linear_t *s, double t, double *x, double *v) {
  size_t n = s->n;
  memset(x, 0, n * sizeof *x);
  memset(v, 0, n * sizeof *v);
  for (size_t r = 0; r < n; ++r) {
    const double *p = s->phi + r * n;
    /* q0 = phi^T M x0 and the modal force phi^T F (phi is M-orthonormal). */
    double q0 = 0, qd0 = 0, fr = 0;
    for (size_t i = 0; i < n; ++i) {
      double mx = 0, mv = 0;
      for (size_t j = 0; j < n; ++j) {
        mx += s->M[j * n + i] * s->x0[j];
        mv += s->M[j * n + i] * s->v0[j];
      }
      q0 += p[i] * mx;
      qd0 += p[i] * mv;
      fr += p[i] * s->F[i];
    }
    double wr2 = s->w[r] * s->w[r];
    double q, qd;
    fx_sdof_exact(1.0, s->alpha + s->beta * wr2, wr2, fr, s->W, q0, qd0, t, &q, &qd);
    for (size_t i = 0; i < n; ++i) {
      x[i] += p[i] * q;
      v[i] += p[i] * qd;
    }
  }
}

void fx_harmonic_force(void *ctx, double t, const double *x, const double *v, double *out) {
  (void)x, (void)v;
  const fx_linear_t *s = ctx;
  double c = cos(s->W * t);
  for (size_t i = 0; i < s->n; ++i)
    out[i] = s->F[i] * c;
}

gr_ode2_t fx_ode(const fx_linear_t *s) {
  bool forced = false;
  for (size_t i = 0; i < s->n; ++i)
    forced |= s->F[i] != 0.0;
  return (gr_ode2_t){.n = s->n,
                     .M = s->M,
                     .C = s->C,
                     .K = s->K,
                     .force = forced ? fx_harmonic_force : NULL,
                     .ctx = (void *)s};
}

void fx_exact_linear(const void *ctx, double t, double *x, double *v) {
  fx_exact(ctx, t, x, v);
}

void fx_rec_init(fx_rec_t *r, const double *t_out, size_t n_out, size_t n) {
  memset(r, 0, sizeof *r);
  r->t_out = t_out;
  r->n_out = n_out;
  r->n = n;
  r->times_ok = true;
  r->stop_at = SIZE_MAX;
}

int fx_rec_out(void *user, size_t index, double t, const double *x, const double *v) {
  fx_rec_t *r = user;
  if (index != r->calls || index >= r->n_out || fabs(t - r->t_out[index]) > 1e-15 * fabs(r->t_out[index]))
    r->times_ok = false;
  r->calls++;
  memcpy(r->last_x, x, r->n * sizeof *x);
  memcpy(r->last_v, v, r->n * sizeof *v);
  if (r->exact) {
    double xe[FX_MAX_N], ve[FX_MAX_N];
    r->exact(r->exact_ctx, t, xe, ve);
    for (size_t i = 0; i < r->n; ++i) {
      r->err_x = fmax(r->err_x, fabs(x[i] - xe[i]));
      r->err_v = fmax(r->err_v, fabs(v[i] - ve[i]));
      r->scale_x = fmax(r->scale_x, fabs(xe[i]));
      r->scale_v = fmax(r->scale_v, fabs(ve[i]));
    }
  }
  return index == r->stop_at;
}

void fx_run(const gr_ode2_t *ode, const gr_solver_options_t *opt, const double *x0, const double *v0,
            const double *t_out, size_t n_out, fx_rec_t *rec, gr_solve_stats_t *stats) {
  double x[FX_MAX_N], v[FX_MAX_N];
  memcpy(x, x0, ode->n * sizeof *x);
  memcpy(v, v0, ode->n * sizeof *v);
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_integrate(ode, opt, 0.0, x, v, t_out, n_out, fx_rec_out, rec, stats, &err);
  if (st != GR_OK)
    print_error("%s: %s\n", gr_solver_name(opt->kind), err.text);
  assert_int_equal(st, GR_OK);
  assert_true(rec->times_ok);
}

double fx_rel_error(const fx_rec_t *r) {
  return fmax(r->err_x / r->scale_x, r->err_v / r->scale_v);
}
