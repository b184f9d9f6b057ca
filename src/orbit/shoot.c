/* Shooting for periodic orbits with KINSOL, and their Floquet multipliers
 * (include/gearrotor/orbit.h). */
#include "orbit_internal.h"

#include <cblas.h>
#include <kinsol/kinsol.h>
#include <lapacke.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

void gr_orbit_point_free(gr_orbit_point_t *pt) {
  if (!pt)
    return;
  GR_FREE_ALL(pt->y, pt->mu_re, pt->mu_im, pt->probes, pt->mono);
  memset(pt, 0, sizeof *pt);
}

void gr__orbit_ws_free(gr__orbit_ws_t *w) {
  if (!w)
    return;
  GR_FREE_ALL(w->scale, w->uscale, w->y, w->yN, w->yp, w->ym, w->mono, w->m1, w->m2, w->dRdp, w->J);
  memset(w, 0, sizeof *w);
}

gr_status gr__orbit_ws_init(gr__orbit_ws_t *w, const gr_orbit_problem_t *pb, size_t periods,
                            const gr_orbit_newton_t *newton, gr_error_t *err) {
  memset(w, 0, sizeof *w);
  if (!pb || !pb->flow || pb->n == 0 || (pb->n_probes && !pb->probe))
    return gr_error_add(err, GR_E_INPUT,
                        "orbit: the problem needs a flow, n >= 1 and a probe callback "
                        "when it names probes");
  const size_t n = pb->n;
  w->pb = pb;
  w->n = n;
  w->periods = periods ? periods : 1;
  w->p_scale = pb->p_scale > 0 ? pb->p_scale : 1.0;
  w->newton.tol = newton && newton->tol > 0 ? newton->tol : 1e-9;
  w->newton.max_iter = newton && newton->max_iter ? newton->max_iter : 20;
  w->newton.dp = newton && newton->dp > 0 ? newton->dp : 1e-6;
  w->newton.mono_guess = newton ? newton->mono_guess : NULL;
  const size_t n1 = n + 1;
  if (!(w->scale = gr_calloc(n, sizeof(double), err)) || !(w->uscale = gr_calloc(n, sizeof(double), err)) ||
      !(w->y = gr_calloc(n, sizeof(double), err)) || !(w->yN = gr_calloc(n, sizeof(double), err)) ||
      !(w->yp = gr_calloc(n, sizeof(double), err)) || !(w->ym = gr_calloc(n, sizeof(double), err)) ||
      !(w->mono = gr_calloc(n * n, sizeof(double), err)) ||
      !(w->m1 = gr_calloc(n * n, sizeof(double), err)) || !(w->m2 = gr_calloc(n * n, sizeof(double), err)) ||
      !(w->dRdp = gr_calloc(n, sizeof(double), err)) || !(w->J = gr_calloc(n1 * n1, sizeof(double), err))) {
    gr__orbit_ws_free(w);
    return GR_E_NOMEM;
  }
  for (size_t i = 0; i < n; ++i) {
    const double s = pb->scale ? pb->scale[i] : 1.0;
    if (!(s > 0) || !isfinite(s)) {
      gr__orbit_ws_free(w);
      return gr_error_add(err, GR_E_INPUT, "orbit: state scale %zu is %g; scales must be positive", i, s);
    }
    w->scale[i] = s;
    w->uscale[i] = s * sqrt((double)n);
  }
  return GR_OK;
}

gr_status gr__orbit_map(gr__orbit_ws_t *w, double p, const double *y, double *yN, bool want_mono,
                        gr_error_t *err) {
  const size_t n = w->n;
  const int ni = (int)n;
  memcpy(w->y, y, n * sizeof *y);
  for (size_t k = 0; k < w->periods; ++k) {
    double *mk = k == 0 ? w->mono : w->m1;
    gr_status st = w->pb->flow(w->pb->ctx, p, w->y, yN, want_mono ? mk : NULL, err);
    if (st != GR_OK)
      return st;
    if (want_mono && k > 0) {
      /* M <- M_k M: the chain rule over the periods. */
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ni, ni, ni, 1.0, w->m1, ni, w->mono, ni, 0.0,
                  w->m2, ni);
      memcpy(w->mono, w->m2, n * n * sizeof *w->m2);
    }
    memcpy(w->y, yN, n * sizeof *yN);
  }
  return GR_OK;
}

/* ---- KINSOL callbacks ---- */

/* Chord iterations between refreshes of a guessed Jacobian. */
#define CHORD_SETUP_CALLS 10

typedef struct {
  gr__orbit_ws_t *w;
  double p_fixed;
  const double *tan, *upred;
  double *ybuf; /* n: unscaled state of the iterate */
  gr_error_t *err;
  gr_status fail;
  const double *mono_guess; /* served at the first setup instead of a flow (NULL: none or used) */
} kin_user_t;

static void unscale(const gr__orbit_ws_t *w, const double *u, double *y) {
  for (size_t i = 0; i < w->n; ++i)
    y[i] = u[i] * w->uscale[i];
}

/* A failed flow is recoverable for KINSOL's line search (a shorter step may stay finite) when it is
 * numerical; anything else stops the solve. */
static int flow_failed(kin_user_t *k, gr_status st) {
  k->fail = st;
  return st == GR_E_NUMERIC ? 1 : -1;
}

static int kin_residual(N_Vector uv, N_Vector fv, void *user) {
  kin_user_t *k = user;
  gr__orbit_ws_t *w = k->w;
  const double *u = N_VGetArrayPointer(uv);
  double *f = N_VGetArrayPointer(fv);
  const size_t n = w->n;
  const double p = k->tan ? u[n] * w->p_scale : k->p_fixed;
  unscale(w, u, k->ybuf);
  gr_status st = gr__orbit_map(w, p, k->ybuf, w->yN, false, k->err);
  if (st != GR_OK)
    return flow_failed(k, st);
  for (size_t i = 0; i < n; ++i)
    f[i] = (w->yN[i] - k->ybuf[i]) / w->scale[i];
  if (k->tan) {
    double s = 0;
    for (size_t i = 0; i <= n; ++i)
      s += k->tan[i] * (u[i] - k->upred[i]);
    f[n] = s;
  }
  return 0;
}

/* dR/dp by central differences of the N-period map (flows that give no parameter derivative). */
static gr_status param_derivative(gr__orbit_ws_t *w, double p, const double *y, gr_error_t *err) {
  const double h = w->newton.dp * w->p_scale;
  gr_status st = gr__orbit_map(w, p + h, y, w->yp, false, err);
  if (st == GR_OK)
    st = gr__orbit_map(w, p - h, y, w->ym, false, err);
  if (st != GR_OK)
    return st;
  for (size_t i = 0; i < w->n; ++i)
    w->dRdp[i] = (w->yp[i] - w->ym[i]) / (2 * h);
  return GR_OK;
}

/* Scaled [M - I, dR/dp] into the first n rows of J (leading dimension ld). */
static void fill_jacobian(const gr__orbit_ws_t *w, double *J, size_t ld, bool with_p) {
  const size_t n = w->n;
  for (size_t j = 0; j < n; ++j)
    for (size_t i = 0; i < n; ++i)
      J[i + j * ld] = (w->mono[i + j * n] - (i == j ? 1.0 : 0.0)) * w->uscale[j] / w->scale[i];
  if (with_p)
    for (size_t i = 0; i < n; ++i)
      J[i + n * ld] = w->dRdp[i] * w->p_scale / w->scale[i];
}

static int kin_jac(N_Vector uv, N_Vector fv, SUNMatrix Jm, void *user, N_Vector t1, N_Vector t2) {
  (void)fv;
  (void)t1;
  (void)t2;
  kin_user_t *k = user;
  gr__orbit_ws_t *w = k->w;
  const double *u = N_VGetArrayPointer(uv);
  const size_t n = w->n;
  const double p = k->tan ? u[n] * w->p_scale : k->p_fixed;
  unscale(w, u, k->ybuf);
  gr_status st = GR_OK;
  if (k->mono_guess) {
    memcpy(w->mono, k->mono_guess, n * n * sizeof *w->mono);
    k->mono_guess = NULL;
  } else {
    st = gr__orbit_map(w, p, k->ybuf, w->yN, true, k->err);
  }
  if (st == GR_OK && k->tan)
    st = param_derivative(w, p, k->ybuf, k->err);
  if (st != GR_OK)
    return flow_failed(k, st);
  double *J = SUNDenseMatrix_Data(Jm);
  const size_t ld = (size_t)SUNDenseMatrix_Rows(Jm); /* column-major, leading dimension = rows */
  fill_jacobian(w, J, ld, k->tan != NULL);
  if (k->tan)
    for (size_t j = 0; j <= n; ++j)
      J[n + j * ld] = k->tan[j];
  return 0;
}

static void kin_quiet(int code, const char *module, const char *function, char *msg, void *data) {
  (void)code;
  (void)module;
  (void)function;
  (void)msg;
  (void)data;
}

gr_status gr__orbit_correct(gr__orbit_ws_t *w, double *u, double p_fixed, const double *tan,
                            const double *upred, size_t *iterations, gr_error_t *err) {
  const size_t m = w->n + (tan ? 1 : 0);
  SUNContext sunctx = NULL;
  N_Vector uv = NULL, ones = NULL;
  SUNMatrix J = NULL;
  SUNLinearSolver LS = NULL;
  void *kin = NULL;
  gr_status st = GR_OK;
  kin_user_t k = {.w = w,
                  .p_fixed = p_fixed,
                  .tan = tan,
                  .upred = upred,
                  .err = err,
                  .fail = GR_OK,
                  .mono_guess = tan ? NULL : w->newton.mono_guess};
  k.ybuf = gr_calloc(w->n, sizeof(double), err);
  *iterations = 0;
  if (!k.ybuf)
    return GR_E_NOMEM;
  if (SUNContext_Create(NULL, &sunctx) != 0 || !(uv = N_VNew_Serial((sunindextype)m, sunctx)) ||
      !(ones = N_VNew_Serial((sunindextype)m, sunctx)) ||
      !(J = SUNDenseMatrix((sunindextype)m, (sunindextype)m, sunctx)) ||
      !(LS = SUNLinSol_Dense(uv, J, sunctx)) || !(kin = KINCreate(sunctx))) {
    st = gr_error_add(err, GR_E_NOMEM, "orbit: KINSOL could not be set up (%zu unknowns)", m);
    goto done;
  }
  memcpy(N_VGetArrayPointer(uv), u, m * sizeof *u);
  N_VConst(1.0, ones);
  /* Exact Newton: the monodromy is refreshed at every iterate (KINSetMaxSetupCalls 1), as the orbit's
   * Jacobian changes along the line search's path far more than the cost of recomputing it. Given a
   * nearby orbit's monodromy, chord iterations instead: one flow each, against one with n tangent
   * columns; KINSOL refreshes the Jacobian when they stall. */
  if (KINInit(kin, kin_residual, uv) != KIN_SUCCESS || KINSetUserData(kin, &k) != KIN_SUCCESS ||
      KINSetLinearSolver(kin, LS, J) != KIN_SUCCESS || KINSetJacFn(kin, kin_jac) != KIN_SUCCESS ||
      KINSetMaxSetupCalls(kin, k.mono_guess ? CHORD_SETUP_CALLS : 1) != KIN_SUCCESS ||
      KINSetFuncNormTol(kin, w->newton.tol) != KIN_SUCCESS ||
      KINSetScaledStepTol(kin, 1e-15) != KIN_SUCCESS ||
      KINSetNumMaxIters(kin, (long)w->newton.max_iter) != KIN_SUCCESS ||
      KINSetErrHandlerFn(kin, kin_quiet, NULL) != KIN_SUCCESS) {
    st = gr_error_add(err, GR_E_NUMERIC, "orbit: KINSOL rejected its options");
    goto done;
  }
  const int flag = KINSol(kin, uv, KIN_LINESEARCH, ones, ones);
  long nni = 0;
  KINGetNumNonlinSolvIters(kin, &nni);
  *iterations = (size_t)nni;
  if (flag < 0) {
    double fnorm = NAN;
    KINGetFuncNorm(kin, &fnorm);
    /* SUNDIALS 6 returns the flag's name in a malloc'd string. */
    char *name = KINGetReturnFlagName(flag);
    st = gr_error_add(err, k.fail != GR_OK ? k.fail : GR_E_NUMERIC,
                      "orbit: Newton did not converge (KINSOL %s after %ld iterations, scaled residual %.3g)",
                      name ? name : "failure", nni, fnorm);
    free(name);
    goto done;
  }
  memcpy(u, N_VGetArrayPointer(uv), m * sizeof *u);
done:
  KINFree(&kin);
  if (LS)
    SUNLinSolFree(LS);
  if (J)
    SUNMatDestroy(J);
  if (uv)
    N_VDestroy(uv);
  if (ones)
    N_VDestroy(ones);
  if (sunctx)
    SUNContext_Free(&sunctx);
  free(k.ybuf);
  return st;
}

static int by_modulus(const void *a, const void *b) {
  const double *x = a, *y = b;
  const double ma = hypot(x[0], x[1]), mb = hypot(y[0], y[1]);
  if (ma != mb)
    return ma > mb ? -1 : 1;
  if (x[0] != y[0])
    return x[0] > y[0] ? -1 : 1;
  return x[1] > y[1] ? -1 : (x[1] < y[1] ? 1 : 0);
}

gr_status gr_orbit_floquet(size_t n, const double *mono, double *mu_re, double *mu_im, gr_error_t *err) {
  double *a = gr_calloc(n * n, sizeof *a, err), *pairs = gr_calloc(2 * n, sizeof *pairs, err);
  if (!a || !pairs) {
    free(a);
    free(pairs);
    return GR_E_NOMEM;
  }
  memcpy(a, mono, n * n * sizeof *a);
  const lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, a, (lapack_int)n, mu_re,
                                        mu_im, NULL, 1, NULL, 1);
  gr_status st = GR_OK;
  if (info != 0) {
    st = gr_error_add(err, GR_E_NUMERIC, "orbit: Floquet multipliers: dgeev failed (info %d)", (int)info);
  } else {
    for (size_t i = 0; i < n; ++i) {
      pairs[2 * i] = mu_re[i];
      pairs[2 * i + 1] = mu_im[i];
    }
    qsort(pairs, n, 2 * sizeof *pairs, by_modulus);
    for (size_t i = 0; i < n; ++i) {
      mu_re[i] = pairs[2 * i];
      mu_im[i] = pairs[2 * i + 1];
    }
  }
  free(a);
  free(pairs);
  return st;
}

gr_status gr__orbit_real_eigvec(gr__orbit_ws_t *w, double target, double *v, double *mu, gr_error_t *err) {
  const size_t n = w->n;
  double *a = gr_calloc(n * n, sizeof *a, err), *vr = gr_calloc(n * n, sizeof *vr, err);
  double *wr = gr_calloc(n, sizeof *wr, err), *wi = gr_calloc(n, sizeof *wi, err);
  gr_status st = GR_OK;
  if (!a || !vr || !wr || !wi) {
    st = GR_E_NOMEM;
    goto done;
  }
  /* In scaled coordinates, so that the vector's size means the same as the arclength's. */
  for (size_t j = 0; j < n; ++j)
    for (size_t i = 0; i < n; ++i)
      a[i + j * n] = w->mono[i + j * n] * w->uscale[j] / w->uscale[i];
  const lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)n, a, (lapack_int)n, wr, wi,
                                        NULL, 1, vr, (lapack_int)n);
  if (info != 0) {
    st = gr_error_add(err, GR_E_NUMERIC, "orbit: eigenvectors of the monodromy: dgeev failed (info %d)",
                      (int)info);
    goto done;
  }
  size_t best = n;
  for (size_t i = 0; i < n; ++i)
    if (wi[i] == 0 && (best == n || fabs(wr[i] - target) < fabs(wr[best] - target)))
      best = i;
  if (best == n) {
    st = gr_error_add(err, GR_E_NUMERIC, "orbit: the monodromy has no real multiplier near %g", target);
    goto done;
  }
  const double nrm = cblas_dnrm2((int)n, vr + best * n, 1);
  for (size_t i = 0; i < n; ++i)
    v[i] = vr[i + best * n] / nrm;
  *mu = wr[best];
done:
  GR_FREE_ALL(a, vr, wr, wi);
  return st;
}

/* The multipliers of w->mono, the probes at y and the stability of a point whose orbit and monodromy
 * are set; frees the point on failure. */
static gr_status point_finish(gr__orbit_ws_t *w, double p, const double *y, gr_orbit_point_t *pt,
                              gr_error_t *err) {
  gr_status st = gr_orbit_floquet(pt->n, w->mono, pt->mu_re, pt->mu_im, err);
  if (st == GR_OK && pt->n_probes)
    st = w->pb->probe(w->pb->ctx, p, y, pt->probes, err);
  if (st != GR_OK) {
    gr_orbit_point_free(pt);
    return st;
  }
  pt->max_abs_mu = hypot(pt->mu_re[0], pt->mu_im[0]);
  pt->stable = pt->max_abs_mu < 1;
  return GR_OK;
}

gr_status gr__orbit_linearize(gr__orbit_ws_t *w, const double *u, gr_orbit_point_t *pt, gr_error_t *err) {
  const size_t n = w->n, n1 = n + 1;
  const double p = u[n] * w->p_scale;
  double *y = gr_calloc(n, sizeof *y, err);
  if (!y)
    return GR_E_NOMEM;
  unscale(w, u, y);
  gr_status st = gr__orbit_map(w, p, y, w->yN, true, err);
  if (st == GR_OK)
    st = param_derivative(w, p, y, err);
  if (st != GR_OK) {
    free(y);
    return st;
  }
  memset(w->J, 0, n1 * n1 * sizeof *w->J);
  fill_jacobian(w, w->J, n1, true);
  if (!pt) {
    free(y);
    return GR_OK;
  }
  memset(pt, 0, sizeof *pt);
  pt->p = p;
  pt->periods = w->periods;
  pt->n = n;
  pt->y = y;
  pt->n_probes = w->pb->n_probes;
  if (!(pt->mu_re = gr_calloc(n, sizeof(double), err)) || !(pt->mu_im = gr_calloc(n, sizeof(double), err)) ||
      (pt->n_probes && !(pt->probes = gr_calloc(pt->n_probes, sizeof(double), err)))) {
    gr_orbit_point_free(pt);
    return GR_E_NOMEM;
  }
  double r = 0;
  for (size_t i = 0; i < n; ++i)
    r = fmax(r, fabs(w->yN[i] - y[i]) / w->scale[i]);
  pt->residual = r;
  return point_finish(w, p, y, pt, err);
}

gr_status gr__orbit_tangent(gr__orbit_ws_t *w, const double *prev, double *tan, gr_error_t *err) {
  const size_t n = w->n, n1 = n + 1;
  double *A = gr_calloc(n1 * n1, sizeof *A, err);
  lapack_int *ipiv = gr_calloc(n1, sizeof *ipiv, err);
  if (!A || !ipiv) {
    free(A);
    free(ipiv);
    return GR_E_NOMEM;
  }
  /* [J; prev^T] t = e_{n+1}: t spans the null space of J with prev . t = 1 > 0 (the orientation). */
  memcpy(A, w->J, n1 * n1 * sizeof *A);
  for (size_t j = 0; j < n1; ++j) {
    A[n + j * n1] = prev[j];
    tan[j] = j == n ? 1.0 : 0.0;
  }
  const lapack_int info =
      LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n1, 1, A, (lapack_int)n1, ipiv, tan, (lapack_int)n1);
  free(A);
  free(ipiv);
  if (info != 0)
    return gr_error_add(err, GR_E_NUMERIC,
                        "orbit: the branch tangent is undefined (singular bordered system, "
                        "info %d): a branch point",
                        (int)info);
  const double nrm = cblas_dnrm2((int)n1, tan, 1);
  for (size_t j = 0; j < n1; ++j)
    tan[j] /= nrm;
  return GR_OK;
}

/* ---- Chord iterations on a sub-period estimate of the monodromy ----
 * Why: the exact monodromy over a long forcing period carries n tangent columns through every step
 * of it. For an unbalanced wheel of 50 teeth driven by 40 (5 driver revolutions, 200 mesh periods,
 * 20000 RK4 steps at 3000 rpm on the 60-DOF coarse model) one monodromy was 14 s, and exact Newton
 * needs two of them (one iterate, one at the orbit for its multipliers): 28 s of a 29 s sweep point,
 * while one flow of the state alone is about 1/60 of a monodromy. When the Jacobian along the orbit
 * repeats with a sub-period (the mesh stiffness; the unbalance is an additive force), the
 * sub-period's monodromy Phi, 1/200 of the cost, estimates the period's as M~ = Phi^q. The chord
 * iterations y <- y - (M~ - I)^-1 R(y) cost one state flow each, and their residuals shrink at the
 * rate ||(M~ - I)^-1 (M - M~)||, which they measure: a fast contraction says that M~ is right along
 * the deviations the orbit has. The residual is always the true map's, so the orbit found is the
 * same as exact Newton's to the tolerance; only the multipliers are the estimate's. */

/* Chord iterations before giving up on the estimate, and the largest ratio of successive residuals
 * accepted: slower means M~ misses part of the true Jacobian (a contact that opens in some sub-periods
 * and not in others), and then exact Newton takes over from the last iterate. */
#define SUB_MAX_ITER        10
#define SUB_MAX_CONTRACTION 0.2
/* An estimated multiplier this near the unit circle does not decide stability: the exact monodromy
 * is computed at the orbit instead. */
#define SUB_MU_MARGIN 0.02

/* M~ = Phi^(sub_periods periods) into w->mono, Phi the sub-period monodromy at y (by squaring). */
static gr_status sub_monodromy(gr__orbit_ws_t *w, double p, const double *y, gr_error_t *err) {
  const size_t n = w->n;
  const int ni = (int)n;
  gr_status st = w->pb->sub_flow(w->pb->ctx, p, y, w->yp, w->m1, err);
  if (st != GR_OK)
    return st;
  size_t e = w->pb->sub_periods * w->periods;
  memset(w->mono, 0, n * n * sizeof *w->mono);
  for (size_t i = 0; i < n; ++i)
    w->mono[i + i * n] = 1.0;
  while (e) {
    if (e & 1) {
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ni, ni, ni, 1.0, w->m1, ni, w->mono, ni, 0.0,
                  w->m2, ni);
      memcpy(w->mono, w->m2, n * n * sizeof *w->m2);
    }
    e >>= 1;
    if (e) {
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ni, ni, ni, 1.0, w->m1, ni, w->m1, ni, 0.0,
                  w->m2, ni);
      memcpy(w->m1, w->m2, n * n * sizeof *w->m2);
    }
  }
  for (size_t i = 0; i < n * n; ++i)
    if (!isfinite(w->mono[i]))
      return gr_error_add(err, GR_E_NUMERIC, "orbit: the sub-period monodromy's power is not finite");
  return GR_OK;
}

/* The orbit point at y (the map's residual res there) with w->mono as its monodromy. */
static gr_status sub_point(gr__orbit_ws_t *w, double p, const double *y, double res, gr_orbit_point_t *pt,
                           gr_error_t *err) {
  const size_t n = w->n;
  memset(pt, 0, sizeof *pt);
  pt->p = p;
  pt->periods = w->periods;
  pt->n = n;
  pt->n_probes = w->pb->n_probes;
  pt->residual = res;
  pt->mono_estimated = true;
  if (!(pt->y = gr_calloc(n, sizeof(double), err)) || !(pt->mu_re = gr_calloc(n, sizeof(double), err)) ||
      !(pt->mu_im = gr_calloc(n, sizeof(double), err)) ||
      !(pt->mono = gr_calloc(n * n, sizeof(double), err)) ||
      (pt->n_probes && !(pt->probes = gr_calloc(pt->n_probes, sizeof(double), err)))) {
    gr_orbit_point_free(pt);
    return GR_E_NOMEM;
  }
  memcpy(pt->y, y, n * sizeof *y);
  memcpy(pt->mono, w->mono, n * n * sizeof *pt->mono);
  return point_finish(w, p, y, pt, err);
}

/* Chord iterations from y (n, updated to the last iterate). *found says whether they converged to
 * an orbit whose estimated multipliers decide its stability; then *out is that orbit. Numerical
 * failures leave *found false (exact Newton is tried next); only GR_E_NOMEM is returned. */
static gr_status shoot_sub(gr__orbit_ws_t *w, double p, double *y, gr_orbit_point_t *out, bool *found) {
  const size_t n = w->n;
  *found = false;
  gr_error_t quiet; /* the reasons of a fallback are not errors of the shooting */
  gr_error_init(&quiet);
  double *A = gr_calloc(n * n, sizeof *A, &quiet), *r = gr_calloc(n, sizeof *r, &quiet);
  lapack_int *ipiv = gr_calloc(n, sizeof *ipiv, &quiet);
  gr_status st = A && r && ipiv ? sub_monodromy(w, p, y, &quiet) : GR_E_NOMEM;
  bool converged = false;
  double prev = INFINITY, res = INFINITY, contraction = 0;
  size_t it = 0;
  if (st == GR_OK) {
    for (size_t i = 0; i < n * n; ++i)
      A[i] = w->mono[i] - (i % (n + 1) == 0 ? 1.0 : 0.0);
    if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, A, (lapack_int)n, ipiv) != 0)
      st = GR_E_NUMERIC;
  }
  for (; st == GR_OK && it <= SUB_MAX_ITER; ++it) {
    if ((st = gr__orbit_map(w, p, y, w->yN, false, &quiet)) != GR_OK)
      break;
    res = 0;
    for (size_t i = 0; i < n; ++i) {
      r[i] = y[i] - w->yN[i]; /* -R(y) */
      res = fmax(res, fabs(r[i]) / w->scale[i]);
    }
    if (!isfinite(res))
      break;
    if (it > 0)
      contraction = fmax(contraction, res / prev);
    if (res <= w->newton.tol) {
      converged = true;
      break;
    }
    if (it > 0 && res > SUB_MAX_CONTRACTION * prev)
      break;
    if (it == 1) {
      /* The start may be far from the orbit (a short time response from the static equilibrium): the
       * estimate is taken again at the first iterate, nearer the orbit's own Jacobian. */
      if ((st = sub_monodromy(w, p, y, &quiet)) != GR_OK)
        break;
      for (size_t i = 0; i < n * n; ++i)
        A[i] = w->mono[i] - (i % (n + 1) == 0 ? 1.0 : 0.0);
      if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, A, (lapack_int)n, ipiv) != 0)
        break;
    }
    prev = res;
    if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', (lapack_int)n, 1, A, (lapack_int)n, ipiv, r, (lapack_int)n) !=
        0)
      break;
    for (size_t i = 0; i < n; ++i)
      y[i] += r[i];
  }
  /* The estimate at the orbit itself, not at the start, gives its multipliers. */
  if (st == GR_OK && converged && (st = sub_monodromy(w, p, y, &quiet)) == GR_OK &&
      (st = sub_point(w, p, y, res, out, &quiet)) == GR_OK) {
    out->iterations = it;
    out->contraction = contraction;
    *found = fabs(out->max_abs_mu - 1.0) > SUB_MU_MARGIN;
    if (!*found)
      gr_orbit_point_free(out);
  }
  GR_FREE_ALL(A, r, ipiv);
  return st == GR_E_NOMEM ? GR_E_NOMEM : GR_OK;
}

gr_status gr_orbit_point_make(const gr_orbit_problem_t *pb, size_t periods, double p, const double *y,
                              const double *mono, bool estimated, gr_orbit_point_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  const size_t n = pb->n;
  out->p = p;
  out->periods = periods ? periods : 1;
  out->n = n;
  out->n_probes = pb->n_probes;
  out->residual = NAN;
  out->mono_estimated = estimated;
  if (!(out->y = gr_calloc(n, sizeof(double), err)) || !(out->mu_re = gr_calloc(n, sizeof(double), err)) ||
      !(out->mu_im = gr_calloc(n, sizeof(double), err)) ||
      !(out->mono = gr_calloc(n * n, sizeof(double), err)) ||
      (out->n_probes && !(out->probes = gr_calloc(out->n_probes, sizeof(double), err)))) {
    gr_orbit_point_free(out);
    return GR_E_NOMEM;
  }
  memcpy(out->y, y, n * sizeof *y);
  memcpy(out->mono, mono, n * n * sizeof *mono);
  gr_status st = gr_orbit_floquet(n, mono, out->mu_re, out->mu_im, err);
  if (st == GR_OK && out->n_probes)
    st = pb->probe(pb->ctx, p, y, out->probes, err);
  if (st != GR_OK) {
    gr_orbit_point_free(out);
    return st;
  }
  out->max_abs_mu = hypot(out->mu_re[0], out->mu_im[0]);
  out->stable = out->max_abs_mu < 1;
  return GR_OK;
}

gr_status gr_orbit_shoot(const gr_orbit_problem_t *pb, size_t periods, double p, const double *y_guess,
                         const gr_orbit_newton_t *newton, gr_orbit_point_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  gr__orbit_ws_t w;
  gr_status st = gr__orbit_ws_init(&w, pb, periods, newton, err);
  if (st != GR_OK)
    return st;
  double *u = gr_calloc(pb->n + 1, sizeof *u, err);
  double *y = gr_calloc(pb->n, sizeof *y, err);
  if (!u || !y) {
    GR_FREE_ALL(u, y);
    gr__orbit_ws_free(&w);
    return GR_E_NOMEM;
  }
  memcpy(y, y_guess, pb->n * sizeof *y);
  if (pb->sub_periods > 1 && pb->sub_flow) {
    bool found = false;
    if ((st = shoot_sub(&w, p, y, out, &found)) != GR_OK || found) {
      if (st != GR_OK)
        gr_error_add(err, st, "orbit: out of memory shooting the %zu-period orbit", w.periods);
      GR_FREE_ALL(u, y);
      gr__orbit_ws_free(&w);
      return st;
    }
  }
  /* Exact Newton, from the chord iterations' last iterate when they ran. */
  for (size_t i = 0; i < pb->n; ++i)
    u[i] = y[i] / w.uscale[i];
  free(y);
  u[pb->n] = p / w.p_scale;
  size_t iters = 0;
  st = gr__orbit_correct(&w, u, p, NULL, NULL, &iters, err);
  if (st == GR_OK)
    st = gr__orbit_linearize(&w, u, out, err);
  if (st == GR_OK && !(out->mono = gr_calloc(pb->n * pb->n, sizeof *out->mono, err))) {
    gr_orbit_point_free(out);
    st = GR_E_NOMEM;
  }
  if (st == GR_OK) {
    memcpy(out->mono, w.mono, pb->n * pb->n * sizeof *out->mono);
    out->iterations = iters;
  } else
    gr_error_add(err, st, "orbit: shooting for the %zu-period orbit at p = %.9g failed", w.periods, p);
  free(u);
  gr__orbit_ws_free(&w);
  return st;
}
