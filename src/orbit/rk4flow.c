/* Classical RK4 with its variational equations (gr_orbit_rk4_flow, include/gearrotor/orbit.h). The
 * tangent stages use the Jacobian at the state's own stage points, K_i = J(t_i, y_i) (Phi + c_i h
 * K_{i-1}): then Phi is the derivative of the discrete map, and Newton on it converges quadratically
 * to the discrete orbit whatever the step. */
#include "gearrotor/orbit.h"

#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const gr_ode_t *ode;
  size_t n;
  double *k[4], *ys;    /* state stages, stage point */
  double *K[4], *Ps;    /* tangent stages (n x n), stage tangent */
  double *J;            /* n x n */
  double *yt, *Pt;      /* trial end of step */
  double *g0, *g1, *gm; /* guards */
} rk_t;

static void rk_free(rk_t *w) {
  for (int i = 0; i < 4; ++i) {
    free(w->k[i]);
    free(w->K[i]);
  }
  free(w->ys);
  free(w->Ps);
  free(w->J);
  free(w->yt);
  free(w->Pt);
  free(w->g0);
  free(w->g1);
  free(w->gm);
}

static gr_status rk_init(rk_t *w, const gr_ode_t *ode, bool tangent, gr_error_t *err) {
  memset(w, 0, sizeof *w);
  w->ode = ode;
  w->n = ode->n;
  const size_t n = ode->n, nn = tangent ? n * n : 1, ng = ode->n_guards ? ode->n_guards : 1;
  bool ok = true;
  for (int i = 0; i < 4; ++i) {
    ok = ok && (w->k[i] = gr_calloc(n, sizeof(double), err)) != NULL;
    ok = ok && (w->K[i] = gr_calloc(nn, sizeof(double), err)) != NULL;
  }
  ok = ok && (w->ys = gr_calloc(n, sizeof(double), err)) && (w->Ps = gr_calloc(nn, sizeof(double), err)) &&
       (w->J = gr_calloc(nn, sizeof(double), err)) && (w->yt = gr_calloc(n, sizeof(double), err)) &&
       (w->Pt = gr_calloc(nn, sizeof(double), err)) && (w->g0 = gr_calloc(ng, sizeof(double), err)) &&
       (w->g1 = gr_calloc(ng, sizeof(double), err)) && (w->gm = gr_calloc(ng, sizeof(double), err));
  if (!ok) {
    rk_free(w);
    return GR_E_NOMEM;
  }
  return GR_OK;
}

/* One RK4 step of length h from (t, y[, P]) into (yo[, Po]); P NULL: state only. */
static gr_status rk_step(rk_t *w, double t, double h, const double *y, const double *P, double *yo,
                         double *Po) {
  static const double c[4] = {0.0, 0.5, 0.5, 1.0};
  static const double b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
  const size_t n = w->n;
  const int ni = (int)n;
  gr_status st;
  for (int s = 0; s < 4; ++s) {
    const double ts = t + c[s] * h;
    memcpy(w->ys, y, n * sizeof *y);
    if (s > 0)
      cblas_daxpy(ni, c[s] * h, w->k[s - 1], 1, w->ys, 1);
    if ((st = w->ode->rhs(ts, w->ys, w->k[s], w->ode->ctx)) != GR_OK)
      return st;
    if (!P)
      continue;
    memcpy(w->Ps, P, n * n * sizeof *P);
    if (s > 0)
      cblas_daxpy(ni * ni, c[s] * h, w->K[s - 1], 1, w->Ps, 1);
    if (w->ode->jac_prod) {
      if ((st = w->ode->jac_prod(ts, w->ys, w->Ps, w->K[s], w->ode->ctx)) != GR_OK)
        return st;
      continue;
    }
    if ((st = w->ode->jac(ts, w->ys, w->J, w->ode->ctx)) != GR_OK)
      return st;
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ni, ni, ni, 1.0, w->J, ni, w->Ps, ni, 0.0, w->K[s],
                ni);
  }
  memcpy(yo, y, n * sizeof *y);
  for (int s = 0; s < 4; ++s)
    cblas_daxpy(ni, b[s] * h, w->k[s], 1, yo, 1);
  if (P) {
    memcpy(Po, P, n * n * sizeof *P);
    for (int s = 0; s < 4; ++s)
      cblas_daxpy(ni * ni, b[s] * h, w->K[s], 1, Po, 1);
  }
  return GR_OK;
}

static bool crossed(double a, double b) {
  return (a < 0 && b >= 0) || (a > 0 && b <= 0);
}

/* Fraction theta of the step h at which guard i first changes sign, bracketed by Illinois regula
 * falsi on state-only trial steps to 1e-12; returns the lower end (just before the switch) unless
 * that is the start of the step, then the upper one. A step that ended just past the switch would
 * evaluate its last tangent stage with the Jacobian of the other side (a jump in stiffness) at the
 * full weight h / 6: an O(h) error of the monodromy per switch. Stopping just before it leaves that
 * to a step of ~1e-12 h. */
static gr_status locate(rk_t *w, double t, double h, const double *y, size_t i, double ga, double gb,
                        double *theta) {
  double lo = 0, hi = 1;
  int side = 0;
  for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
    double m = hi - gb * (hi - lo) / (gb - ga);
    if (!(m > lo && m < hi))
      m = 0.5 * (lo + hi);
    gr_status st = rk_step(w, t, m * h, y, NULL, w->yt, NULL);
    if (st != GR_OK)
      return st;
    w->ode->guard(t + m * h, w->yt, w->gm, w->ode->ctx);
    const double gm = w->gm[i];
    if (crossed(ga, gm)) {
      hi = m;
      gb = gm;
      if (side == -1)
        ga *= 0.5;
      side = -1;
    } else {
      lo = m;
      ga = gm;
      if (side == 1)
        gb *= 0.5;
      side = 1;
    }
  }
  *theta = lo > 0 ? lo : hi;
  return GR_OK;
}

/* The step from t of at most h, split at the earliest guard crossing; *taken is its length. */
static gr_status guarded_step(rk_t *w, double t, double h, double *y, double *P, double *taken) {
  const gr_ode_t *ode = w->ode;
  const size_t n = w->n;
  gr_status st = rk_step(w, t, h, y, P, w->yt, w->Pt);
  if (st != GR_OK)
    return st;
  double theta = 1;
  if (ode->guard && ode->n_guards) {
    ode->guard(t, y, w->g0, ode->ctx);
    ode->guard(t + h, w->yt, w->g1, ode->ctx);
    bool split = false;
    for (size_t i = 0; i < ode->n_guards; ++i) {
      if (!crossed(w->g0[i], w->g1[i]))
        continue;
      double th;
      if ((st = locate(w, t, h, y, i, w->g0[i], w->g1[i], &th)) != GR_OK)
        return st;
      theta = fmin(theta, th);
      split = true;
    }
    /* locate used the trial buffers: the (shortened) step is taken again with the tangent. */
    if (split && (st = rk_step(w, t, theta * h, y, P, w->yt, w->Pt)) != GR_OK)
      return st;
  }
  memcpy(y, w->yt, n * sizeof *y);
  if (P)
    memcpy(P, w->Pt, n * n * sizeof *P);
  *taken = theta * h;
  return GR_OK;
}

gr_status gr_orbit_rk4_flow(const gr_ode_t *ode, double t0, double t1, size_t n_steps, double *y,
                            double *mono, gr_error_t *err) {
  if (!ode || !ode->rhs || ode->n == 0 || n_steps == 0 || !(t1 > t0) || (mono && !ode->jac && !ode->jac_prod))
    return gr_error_add(err, GR_E_INPUT,
                        "orbit rk4: needs an ODE with rhs (and jac for the monodromy), "
                        "t1 > t0 and n_steps >= 1");
  rk_t w;
  gr_status st = rk_init(&w, ode, mono != NULL, err);
  if (st != GR_OK)
    return st;
  const size_t n = ode->n;
  if (mono) {
    memset(mono, 0, n * n * sizeof *mono);
    for (size_t i = 0; i < n; ++i)
      mono[i + i * n] = 1;
  }
  const double h = (t1 - t0) / (double)n_steps;
  for (size_t k = 0; k < n_steps && st == GR_OK; ++k) {
    const double ta = t0 + (double)k * h, tb = k + 1 == n_steps ? t1 : t0 + (double)(k + 1) * h;
    double t = ta;
    /* Splits shorten a step; the rest of it is taken (and may split again) until tb. */
    for (int pieces = 0; t < tb && st == GR_OK; ++pieces) {
      double taken = 0;
      const double rest = tb - t;
      if (pieces > 64 || rest <= 1e-13 * h) {
        if (rest > 0)
          st = rk_step(&w, t, rest, y, mono, w.yt, w.Pt);
        if (st == GR_OK && rest > 0) {
          memcpy(y, w.yt, n * sizeof *y);
          if (mono)
            memcpy(mono, w.Pt, n * n * sizeof *mono);
        }
        break;
      }
      st = guarded_step(&w, t, rest, y, mono, &taken);
      t += taken;
    }
    if (st == GR_OK)
      for (size_t i = 0; i < n; ++i)
        if (!isfinite(y[i])) {
          st = gr_error_add(err, GR_E_NUMERIC, "orbit rk4: the state is not finite at t = %.9g", tb);
          break;
        }
  }
  if (st != GR_OK && st != GR_E_NUMERIC)
    gr_error_add(err, st, "orbit rk4: the right-hand side failed between t = %.9g and %.9g", t0, t1);
  rk_free(&w);
  return st;
}
