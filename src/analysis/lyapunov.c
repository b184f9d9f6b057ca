/* Lyapunov exponents: tangent method for flows (fixed-step RK4 on the augmented system, Householder
 * QR at every renormalisation time), two-trajectory (Benettin) lambda1, tangent method for maps.
 * See include/gearrotor/lyapunov.h for the method, the choices and the discontinuity handling. */
#include "gearrotor/lyapunov.h"
#include "lyapunov_internal.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define GUARD_MAX       64
#define SMALL_GEMM      32
#define ROOT_ITER_MAX   100
#define ROOT_REL_TOL    1e-12
#define DEFAULT_CHECKPT 8

/* Workspace of one integrator (state dimension n, up to k tangent vectors). */
typedef struct {
  const gr_ode_t *ode;
  size_t n, kmax;
  double *y0, *ys, *ya, *f;  /* n each: step start, stage state, accumulator, rhs */
  double *q0, *qs, *qa, *kq; /* n kmax each */
  double *jac;               /* n n */
  double *ytr;               /* n: trial state for root finding */
  size_t n_steps, n_splits;
  gr_error_t *err;
} integ_t;

static void integ_free(integ_t *w) {
  free(w->y0);
  free(w->q0);
  free(w->jac);
  memset(w, 0, sizeof *w);
}

static gr_status integ_init(integ_t *w, const gr_ode_t *ode, size_t kmax, gr_error_t *err) {
  memset(w, 0, sizeof *w);
  w->ode = ode;
  w->n = ode->n;
  w->kmax = kmax;
  w->err = err;
  size_t n = ode->n;
  w->y0 = gr_calloc(5 * n, sizeof(double), err);
  w->q0 = gr_calloc(4 * n * (kmax ? kmax : 1), sizeof(double), err);
  w->jac = gr_calloc(n * n, sizeof(double), err);
  if (!w->y0 || !w->q0 || !w->jac) {
    integ_free(w);
    return GR_E_NOMEM;
  }
  w->ys = w->y0 + n;
  w->ya = w->ys + n;
  w->f = w->ya + n;
  w->ytr = w->f + n;
  size_t nk = n * (kmax ? kmax : 1);
  w->qs = w->q0 + nk;
  w->qa = w->qs + nk;
  w->kq = w->qa + nk;
  return GR_OK;
}

/* kq = jac q (n x n times n x k, column-major). */
static void matmul(size_t n, size_t k, const double *jac, const double *q, double *kq) {
  if (n > SMALL_GEMM) {
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)k, (int)n, 1.0, jac, (int)n, q,
                (int)n, 0.0, kq, (int)n);
    return;
  }
  for (size_t c = 0; c < k; c++) {
    double *out = kq + c * n;
    const double *qc = q + c * n;
    for (size_t i = 0; i < n; i++)
      out[i] = 0.0;
    for (size_t j = 0; j < n; j++) {
      const double qj = qc[j];
      const double *col = jac + j * n;
      for (size_t i = 0; i < n; i++)
        out[i] += col[i] * qj;
    }
  }
}

/* Evaluates one RK4 stage at (t, ys, qs): f, and (k > 0) kq = J qs; returns tr J in *tr. */
static gr_status stage(integ_t *w, double t, size_t k, double *tr) {
  const gr_ode_t *o = w->ode;
  gr_status st = o->rhs(t, w->ys, w->f, o->ctx);
  if (st != GR_OK)
    return gr_error_add(w->err, st, "lyapunov: right-hand side failed at t = %.17g", t);
  if (k > 0 || tr) {
    st = o->jac(t, w->ys, w->jac, o->ctx);
    if (st != GR_OK)
      return gr_error_add(w->err, st, "lyapunov: Jacobian failed at t = %.17g", t);
    if (tr) {
      double s = 0.0;
      for (size_t i = 0; i < w->n; i++)
        s += w->jac[i + i * w->n];
      *tr = s;
    }
    if (k > 0)
      matmul(w->n, k, w->jac, w->qs, w->kq);
  }
  return GR_OK;
}

/* One classical RK4 step of length h from (t, yin, qin) to (yout, qout); yout may alias yin and qout
 * qin. k = 0: state only. trint (may be NULL): += RK4 quadrature of tr J over the step. */
static gr_status rk4(integ_t *w, double t, double h, const double *yin, double *yout, const double *qin,
                     double *qout, size_t k, double *trint) {
  const size_t n = w->n, nk = n * k;
  const double c[4] = {0.5, 0.5, 1.0, 0.0}, wt[4] = {1.0, 2.0, 2.0, 1.0}, ts[4] = {0.0, 0.5, 0.5, 1.0};
  memcpy(w->y0, yin, n * sizeof(double));
  memcpy(w->ys, yin, n * sizeof(double));
  if (k) {
    memcpy(w->q0, qin, nk * sizeof(double));
    memcpy(w->qs, qin, nk * sizeof(double));
  }
  double tracc = 0.0;
  for (int s = 0; s < 4; s++) {
    double tr = 0.0;
    gr_status st = stage(w, t + ts[s] * h, k, trint ? &tr : NULL);
    if (st != GR_OK)
      return st;
    tracc += wt[s] * tr;
    if (s == 0) {
      memcpy(w->ya, w->f, n * sizeof(double));
      if (k)
        memcpy(w->qa, w->kq, nk * sizeof(double));
    } else {
      for (size_t i = 0; i < n; i++)
        w->ya[i] += wt[s] * w->f[i];
      for (size_t i = 0; i < nk; i++)
        w->qa[i] += wt[s] * w->kq[i];
    }
    if (s < 3) {
      const double a = c[s] * h;
      for (size_t i = 0; i < n; i++)
        w->ys[i] = w->y0[i] + a * w->f[i];
      for (size_t i = 0; i < nk; i++)
        w->qs[i] = w->q0[i] + a * w->kq[i];
    }
  }
  const double h6 = h / 6.0;
  for (size_t i = 0; i < n; i++)
    yout[i] = w->y0[i] + h6 * w->ya[i];
  for (size_t i = 0; i < nk; i++)
    qout[i] = w->q0[i] + h6 * w->qa[i];
  if (trint)
    *trint += h6 * tracc;
  w->n_steps++;
  return GR_OK;
}

static int sgn(double g) {
  return g < 0.0 ? -1 : 1;
}

/* Guard i along the state-only RK4 trial step of length s from (t, y). */
static gr_status guard_at(integ_t *w, double t, const double *y, double s, size_t i, double *gi) {
  double g[GUARD_MAX];
  gr_status st = rk4(w, t, s, y, w->ytr, NULL, NULL, 0, NULL);
  w->n_steps--; /* trial steps are not counted as steps */
  if (st != GR_OK)
    return st;
  w->ode->guard(t + s, w->ytr, g, w->ode->ctx);
  *gi = g[i];
  return GR_OK;
}

/* Illinois regula falsi for a sign change of guard i in (0, s]; returns in *root a point just past
 * the crossing (on the new-sign side), within ROOT_REL_TOL s of it. */
static gr_status locate(integ_t *w, double t, const double *y, double s, size_t i, double g_lo, double g_hi,
                        double *root) {
  double lo = 0.0, hi = s, flo = g_lo, fhi = g_hi;
  int side = 0;
  const int shi = sgn(fhi);
  for (int it = 0; it < ROOT_ITER_MAX && hi - lo > ROOT_REL_TOL * s; it++) {
    double c = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(c > lo && c < hi))
      c = 0.5 * (lo + hi);
    double fc;
    gr_status st = guard_at(w, t, y, c, i, &fc);
    if (st != GR_OK)
      return st;
    if (sgn(fc) == shi) {
      hi = c;
      fhi = fc;
      if (side == 1)
        flo *= 0.5;
      side = 1;
    } else {
      lo = c;
      flo = fc;
      if (side == -1)
        fhi *= 0.5;
      side = -1;
    }
  }
  *root = hi;
  return GR_OK;
}

/* Advances (t, y, q) to t_end, splitting at discontinuities reported by the event callbacks. */
static gr_status advance(integ_t *w, double t, double t_end, double *y, double *q, size_t k, double *trint) {
  const gr_ode_t *o = w->ode;
  double g0[GUARD_MAX], g1[GUARD_MAX];
  int guard_iter = 0;
  while (t < t_end) {
    double s_end = t_end;
    int split = 0;
    if (o->next_event) {
      double te = o->next_event(t, t_end, o->ctx);
      if (te > t && te < t_end) {
        s_end = te;
        split = 1;
      }
    }
    if (o->guard && o->n_guards > 0) {
      const double s = s_end - t;
      o->guard(t, y, g0, o->ctx);
      gr_status st = rk4(w, t, s, y, w->ytr, NULL, NULL, 0, NULL);
      w->n_steps--;
      if (st != GR_OK)
        return st;
      o->guard(s_end, w->ytr, g1, o->ctx);
      double best = s;
      int found = 0;
      for (size_t i = 0; i < o->n_guards; i++) {
        if (sgn(g0[i]) == sgn(g1[i]))
          continue;
        double r;
        st = locate(w, t, y, s, i, g0[i], g1[i], &r);
        if (st != GR_OK)
          return st;
        /* a root at the step start means the state sits on the surface (rounding put it a hair on
         * the old side after the previous split): nothing to split */
        if (r <= 1e-9 * s)
          continue;
        if (r < best) {
          best = r;
          found = 1;
        }
      }
      if (found && best < s) {
        s_end = t + best;
        split = 1;
      }
      if (++guard_iter > 1000000)
        return gr_error_add(w->err, GR_E_NUMERIC, "lyapunov: event splitting does not advance at t = %.17g",
                            t);
    }
    gr_status st = rk4(w, t, s_end - t, y, y, q, q, k, trint);
    if (st != GR_OK)
      return st;
    w->n_splits += (size_t)split;
    t = s_end;
  }
  return GR_OK;
}

static int finite_all(const double *v, size_t m) {
  for (size_t i = 0; i < m; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

void gr_lyap_result_free(gr_lyap_result_t *res) {
  if (!res)
    return;
  free(res->exponents);
  free(res->history_t);
  free(res->history);
  free(res->y_final);
  memset(res, 0, sizeof *res);
}

static gr_status result_alloc(gr_lyap_result_t *res, size_t n, size_t k, size_t ncp, gr_error_t *err) {
  memset(res, 0, sizeof *res);
  res->n = n;
  res->k = k;
  res->exponents = gr_calloc(k, sizeof(double), err);
  res->history_t = gr_calloc(ncp, sizeof(double), err);
  res->history = gr_calloc(ncp * k, sizeof(double), err);
  res->y_final = gr_calloc(n, sizeof(double), err);
  res->trace_mean = NAN;
  res->sum_rel_mismatch = NAN;
  if (!res->exponents || !res->history_t || !res->history || !res->y_final) {
    gr_lyap_result_free(res);
    return GR_E_NOMEM;
  }
  return GR_OK;
}

/* QR of the tangent block; the error is worded with the flow's time. */
static gr_status qr_step(gr__lyap_qr_t *qr, size_t n, size_t k, double *a, double *sumlog, gr_error_t *err,
                         double t) {
  double r = 0.0;
  const int rc = gr__lyap_qr_step(qr, n, k, a, sumlog, &r);
  if (rc == GR__QR_FACTOR)
    return gr_error_add(err, GR_E_NUMERIC, "lyapunov: QR failed at t = %.17g", t);
  if (rc == GR__QR_FORM)
    return gr_error_add(err, GR_E_NUMERIC, "lyapunov: forming Q failed at t = %.17g", t);
  if (rc > 0)
    return gr_error_add(err, GR_E_NUMERIC,
                        "lyapunov: tangent vector %d collapsed or diverged (|R_ii| = %g) at t = %.17g", rc, r,
                        t);
  return GR_OK;
}

static gr_status initial_tangents(gr__lyap_qr_t *qr, size_t n, size_t k, double *q, gr_error_t *err) {
  gr__lyap_initial_block(q, n, k);
  return qr_step(qr, n, k, q, NULL, err, 0.0);
}

/* Renormalisation schedule shared by both flow estimators: n_int intervals of tau, each of m equal
 * steps h_eff <= h, so every renormalisation time is landed on exactly; ncp checkpoints. */
static void schedule(const gr_lyap_opts_t *opt, size_t *n_int, size_t *ncp, size_t *m, double *h_eff) {
  *n_int = (size_t)fmax(1.0, floor(opt->t_total / opt->tau + 0.5));
  *ncp = opt->n_checkpoints ? opt->n_checkpoints : DEFAULT_CHECKPT;
  if (*ncp > *n_int)
    *ncp = *n_int;
  *m = (size_t)ceil(opt->tau / opt->h * (1.0 - 1e-12));
  if (*m < 1)
    *m = 1;
  *h_eff = opt->tau / (double)*m;
}

static gr_status check_flow_args(const gr_ode_t *ode, const double *y0, const gr_lyap_opts_t *opt,
                                 gr_lyap_result_t *res, int need_jac, gr_error_t *err) {
  if (!ode || !y0 || !opt || !res || !ode->rhs || ode->n == 0)
    return gr_error_add(err, GR_E_INPUT,
                        "lyapunov: missing ODE, right-hand side, initial state, options or result");
  if (need_jac && !ode->jac)
    return gr_error_add(err, GR_E_INPUT, "lyapunov: the tangent method needs the Jacobian callback");
  if (need_jac && (opt->k < 1 || opt->k > ode->n))
    return gr_error_add(err, GR_E_INPUT, "lyapunov: k = %zu exponents asked; allowed 1..n = %zu", opt->k,
                        ode->n);
  if (!(opt->h > 0.0) || !(opt->tau > 0.0) || !(opt->t_total >= opt->tau) || !(opt->t_transient >= 0.0) ||
      !isfinite(opt->t0) || !isfinite(opt->t_total) || !isfinite(opt->t_transient))
    return gr_error_add(
        err, GR_E_INPUT,
        "lyapunov: need h > 0 (got %g), tau > 0 (got %g), t_total >= tau (got %g), t_transient >= 0 "
        "(got %g)",
        opt->h, opt->tau, opt->t_total, opt->t_transient);
  if (ode->guard && ode->n_guards > GUARD_MAX)
    return gr_error_add(err, GR_E_INPUT, "lyapunov: n_guards = %zu; at most %d switching functions",
                        ode->n_guards, GUARD_MAX);
  if (!finite_all(y0, ode->n))
    return gr_error_add(err, GR_E_INPUT, "lyapunov: the initial state is not finite");
  return GR_OK;
}

/* Transient (state only) from t0 to t0 + t_transient in steps of at most h. */
static gr_status transient(integ_t *w, const gr_lyap_opts_t *opt, double *y) {
  if (!(opt->t_transient > 0.0))
    return GR_OK;
  size_t m = (size_t)ceil(opt->t_transient / opt->h * (1.0 - 1e-12));
  if (m < 1)
    m = 1;
  double ht = opt->t_transient / (double)m;
  for (size_t j = 0; j < m; j++) {
    double ta = opt->t0 + (double)j * ht, tb = (j + 1 == m) ? opt->t0 + opt->t_transient : ta + ht;
    gr_status st = advance(w, ta, tb, y, NULL, 0, NULL);
    if (st != GR_OK)
      return st;
  }
  if (!finite_all(y, w->n))
    return gr_error_add(w->err, GR_E_NUMERIC,
                        "lyapunov: state not finite at the end of the transient, t = %.17g",
                        opt->t0 + opt->t_transient);
  return GR_OK;
}

gr_status gr_ode_rk4_advance(const gr_ode_t *ode, double t0, double t1, size_t n_steps, double *y,
                             gr_error_t *err) {
  if (!ode || !ode->rhs || !y || ode->n == 0 || n_steps == 0 || !(t1 >= t0))
    return gr_error_add(err, GR_E_INPUT,
                        "gr_ode_rk4_advance: need an ODE, a state, n_steps >= 1 and t1 >= t0");
  integ_t w;
  gr_status st = integ_init(&w, ode, 0, err);
  if (st != GR_OK)
    return st;
  const double h = (t1 - t0) / (double)n_steps;
  for (size_t j = 0; j < n_steps && st == GR_OK; j++) {
    double ta = t0 + (double)j * h, tb = (j + 1 == n_steps) ? t1 : ta + h;
    st = advance(&w, ta, tb, y, NULL, 0, NULL);
  }
  if (st == GR_OK && !finite_all(y, ode->n))
    st = gr_error_add(err, GR_E_NUMERIC, "gr_ode_rk4_advance: state not finite at t = %.17g", t1);
  integ_free(&w);
  return st;
}

gr_status gr_lyap_flow(const gr_ode_t *ode, const double *y0, const gr_lyap_opts_t *opt,
                       gr_lyap_result_t *res, gr_error_t *err) {
  gr_status st = check_flow_args(ode, y0, opt, res, 1, err);
  if (st != GR_OK)
    return st;
  const size_t n = ode->n, k = opt->k;
  size_t n_int, ncp, m;
  double h_eff;
  schedule(opt, &n_int, &ncp, &m, &h_eff);

  integ_t w;
  gr__lyap_qr_t qr = {0};
  double *y = NULL, *q = NULL, *sumlog = NULL;
  if ((st = integ_init(&w, ode, k, err)) != GR_OK)
    return st;
  if ((st = result_alloc(res, n, k, ncp, err)) != GR_OK) {
    integ_free(&w);
    return st;
  }
  y = gr_calloc(n, sizeof(double), err);
  q = gr_calloc(n * k, sizeof(double), err);
  sumlog = gr_calloc(k, sizeof(double), err);
  if (!y || !q || !sumlog) {
    st = GR_E_NOMEM;
    goto done;
  }
  if ((st = gr__lyap_qr_init(&qr, n, k, q, err)) != GR_OK)
    goto done;
  memcpy(y, y0, n * sizeof(double));
  if ((st = transient(&w, opt, y)) != GR_OK)
    goto done;
  if ((st = initial_tangents(&qr, n, k, q, err)) != GR_OK)
    goto done;

  const double t_start = opt->t0 + opt->t_transient;
  double trint = 0.0;
  size_t cp = 0;
  for (size_t i = 0; i < n_int; i++) {
    const double ta = t_start + (double)i * opt->tau, tb = t_start + (double)(i + 1) * opt->tau;
    for (size_t j = 0; j < m; j++) {
      double s0 = ta + (double)j * h_eff, s1 = (j + 1 == m) ? tb : ta + (double)(j + 1) * h_eff;
      if ((st = advance(&w, s0, s1, y, q, k, &trint)) != GR_OK)
        goto done;
    }
    if (!finite_all(y, n)) {
      st = gr_error_add(err, GR_E_NUMERIC, "lyapunov: state not finite at t = %.17g", tb);
      goto done;
    }
    if ((st = qr_step(&qr, n, k, q, sumlog, err, tb)) != GR_OK)
      goto done;
    res->n_renorm++;
    /* checkpoint c is at interval round((c + 1) n_int / ncp) */
    while (cp < ncp && i + 1 == (size_t)(((double)(cp + 1) * (double)n_int) / (double)ncp + 0.5)) {
      const double el = (double)(i + 1) * opt->tau;
      res->history_t[cp] = el;
      for (size_t e = 0; e < k; e++)
        res->history[cp * k + e] = sumlog[e] / el;
      cp++;
    }
  }
  const double T = (double)n_int * opt->tau;
  res->n_history = cp;
  res->sum = 0.0;
  for (size_t e = 0; e < k; e++) {
    res->exponents[e] = sumlog[e] / T;
    res->sum += res->exponents[e];
  }
  res->trace_mean = trint / T;
  if (k == n)
    res->sum_rel_mismatch = fabs(res->sum - res->trace_mean) / fmax(fabs(res->trace_mean), 1e-300);
  memcpy(res->y_final, y, n * sizeof(double));
  res->t_final = t_start + T;
  res->h_eff = h_eff;
  res->n_steps = w.n_steps;
  res->n_splits = w.n_splits;
done:
  if (st != GR_OK)
    gr_lyap_result_free(res);
  gr__lyap_qr_free(&qr);
  free(y);
  free(q);
  free(sumlog);
  integ_free(&w);
  return st;
}

gr_status gr_lyap_flow_two_trajectory(const gr_ode_t *ode, const double *y0, const gr_lyap_opts_t *opt,
                                      gr_lyap_result_t *res, gr_error_t *err) {
  gr_status st = check_flow_args(ode, y0, opt, res, 0, err);
  if (st != GR_OK)
    return st;
  const size_t n = ode->n;
  const double d0 = opt->d0 > 0.0 ? opt->d0 : 1e-8;
  size_t n_int, ncp, m;
  double h_eff;
  schedule(opt, &n_int, &ncp, &m, &h_eff);
  integ_t w;
  double *y1 = NULL, *y2 = NULL;
  if ((st = integ_init(&w, ode, 0, err)) != GR_OK)
    return st;
  if ((st = result_alloc(res, n, 1, ncp, err)) != GR_OK) {
    integ_free(&w);
    return st;
  }
  y1 = gr_calloc(n, sizeof(double), err);
  y2 = gr_calloc(n, sizeof(double), err);
  if (!y1 || !y2) {
    st = GR_E_NOMEM;
    goto done;
  }
  memcpy(y1, y0, n * sizeof(double));
  if ((st = transient(&w, opt, y1)) != GR_OK)
    goto done;
  for (size_t i = 0; i < n; i++)
    y2[i] = y1[i] + d0 / sqrt((double)n);
  const double t_start = opt->t0 + opt->t_transient;
  double sumlog = 0.0;
  size_t cp = 0;
  for (size_t i = 0; i < n_int; i++) {
    const double ta = t_start + (double)i * opt->tau, tb = t_start + (double)(i + 1) * opt->tau;
    for (size_t j = 0; j < m; j++) {
      double s0 = ta + (double)j * h_eff, s1 = (j + 1 == m) ? tb : ta + (double)(j + 1) * h_eff;
      if ((st = advance(&w, s0, s1, y1, NULL, 0, NULL)) != GR_OK ||
          (st = advance(&w, s0, s1, y2, NULL, 0, NULL)) != GR_OK)
        goto done;
    }
    double d = 0.0;
    for (size_t e = 0; e < n; e++)
      d += (y2[e] - y1[e]) * (y2[e] - y1[e]);
    d = sqrt(d);
    if (!(d > 0.0) || !isfinite(d) || !finite_all(y1, n)) {
      st = gr_error_add(err, GR_E_NUMERIC, "lyapunov (two-trajectory): separation %g not usable at t = %.17g",
                        d, tb);
      goto done;
    }
    sumlog += log(d / d0);
    for (size_t e = 0; e < n; e++)
      y2[e] = y1[e] + (d0 / d) * (y2[e] - y1[e]);
    res->n_renorm++;
    while (cp < ncp && i + 1 == (size_t)(((double)(cp + 1) * (double)n_int) / (double)ncp + 0.5)) {
      const double el = (double)(i + 1) * opt->tau;
      res->history_t[cp] = el;
      res->history[cp] = sumlog / el;
      cp++;
    }
  }
  const double T = (double)n_int * opt->tau;
  res->n_history = cp;
  res->exponents[0] = sumlog / T;
  res->sum = res->exponents[0];
  memcpy(res->y_final, y1, n * sizeof(double));
  res->t_final = t_start + T;
  res->h_eff = h_eff;
  res->n_steps = w.n_steps;
  res->n_splits = w.n_splits;
done:
  if (st != GR_OK)
    gr_lyap_result_free(res);
  free(y1);
  free(y2);
  integ_free(&w);
  return st;
}
