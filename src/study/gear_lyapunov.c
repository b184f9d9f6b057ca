/* Lyapunov exponents of the gear model: the first-order system, its Jacobian, the switching
 * functions and the rigid-body deflation (include/gearrotor/gear_lyapunov.h). */
#include "gearrotor/gear_lyapunov.h"
#include "gear_lyapunov_internal.h"
#include "gearrotor/simulate.h"

#include "gearrotor/solve.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Eigenvalues of K phi = w^2 M phi below this fraction of the largest are rigid-body modes. */
static const double RIGID_TOL = 1e-10;

typedef gr__gl_ctx_t gl_ctx_t;

gr_gear_lyap_request_t gr_gear_lyap_request_default(void) {
  gr_gear_lyap_request_t r = {0};
  r.method = GR_GEAR_LYAP_TANGENT;
  r.forces = gr_forces_options_default();
  r.k = 1;
  r.h = 5e-6;
  r.tau_revs = 1;
  r.transient_revs = 0;
  r.revs = 20;
  r.deflate_rigid = true;
  return r;
}

void gr_gear_lyap_result_free(gr_gear_lyap_result_t *res) {
  if (!res)
    return;
  gr_lyap_result_free(&res->lyap);
  GR_FREE_ALL(res->x_final, res->exponents, res->v_final);
  memset(res, 0, sizeof *res);
}

/* With u = v / s: y' = [s u - sigma R x; M^-1 (f - C v - K_struct x) / s - sigma R u]. The scale s
 * (the lowest flexible natural frequency) keeps the Euclidean norm of a tangent vector of the
 * slowest mode nearly constant over its period, so finite-time estimates carry no log(omega) / T
 * bias from the metric; the exponents are those of [x; v] (a constant similarity). */
void gr__gl_progress(gl_ctx_t *c, double t) {
  if (!c->progress || t < c->t_next)
    return;
  c->progress(c->progress_user, t / c->t_rev, c->revs_total);
  c->t_next = t + c->revs_total * c->t_rev / 200; /* a few hundred calls, whatever the length */
}

gr_status gr__gl_rhs(double t, const double *y, double *dy, void *vctx) {
  gl_ctx_t *c = vctx;
  if (c->progress)
    gr__gl_progress(c, t);
  const size_t n = c->n;
  const double *x = y, *u = y + n;
  for (size_t i = 0; i < n; ++i)
    c->w[i] = c->s * u[i];
  gr_forces_eval(c->forces, t, x, c->w, c->f);
  /* u' = (M^-1 (f + f_const) - A0 x - B0 s u) / s: the linear part as one product with [-A0 / s, -B0]
   * on y, the constant load's part taken once (gr__gl_set_load), and f touching a few DOF. */
  gr_ode_gemv(n, 2 * n, 1.0, c->AB, n, y, 0.0, dy + n);
  double *a = dy + n;
  if (c->a_const)
    for (size_t i = 0; i < n; ++i)
      a[i] += c->a_const[i];
  size_t nz = 0;
  for (size_t j = 0; j < n; ++j)
    if (c->f[j] != 0.0) {
      c->fcols[nz++] = j;
      c->f[j] /= c->s;
    }
  if (2 * nz > n)
    gr_ode_gemv(n, n, 1.0, c->Minv, n, c->f, 1.0, a);
  else
    gr_ode_gemv_cols(n, c->Minv, n, c->fcols, nz, c->f, a);
  memcpy(dy, c->w, n * sizeof *dy);
  /* -sigma R y with R = Phi (M Phi)^T, low rank. */
  for (size_t q = 0; q < c->n_rb; ++q) {
    const double *phi = c->Phi + q * n, *mphi = c->MPhi + q * n;
    const double ax = -c->sigma * cblas_ddot((int)n, mphi, 1, x, 1);
    const double au = -c->sigma * cblas_ddot((int)n, mphi, 1, u, 1);
    cblas_daxpy((int)n, ax, phi, 1, dy, 1);
    cblas_daxpy((int)n, au, phi, 1, dy + n, 1);
  }
  return GR_OK;
}

/* J = [[-sigma R, s I], [-M^-1 (K_struct + Kt) / s, -M^-1 (C + Ct) - sigma R]], 2n x 2n column-major
 * (for s = 1, sigma = 0 the Jacobian of [x; v]). The constant part J0 is copied; Kt and Ct are
 * nonzero only in the columns of the mesh and bearing DOF (the forces depend on those alone), so
 * only those columns get a matrix-vector product M^-1 Kt[:, j]. No allocation. */
gr_status gr__gl_jac(double t, const double *y, double *J, void *vctx) {
  gl_ctx_t *c = vctx;
  const size_t n = c->n, N = 2 * n;
  const double *x = y, *u = y + n;
  for (size_t i = 0; i < n; ++i)
    c->w[i] = c->s * u[i];
  for (size_t q = 0; q < c->n_cols; ++q) {
    memset(c->Kt + c->cols[q] * n, 0, n * sizeof *c->Kt);
    memset(c->Ct + c->cols[q] * n, 0, n * sizeof *c->Ct);
  }
  gr_forces_tangent(c->forces, t, x, c->w, c->Kt, c->Ct);
  memcpy(J, c->J0, N * N * sizeof *J);
  /* Kt and Ct are nonzero only in rows and columns `cols`: M^-1 Kt[:, cols] = Minv[:, cols] Kt[cols, cols].
   */
  const size_t nc = c->n_cols;
  for (int pass = 0; pass < 2; ++pass) {
    const double *T = pass == 0 ? c->Kt : c->Ct;
    for (size_t q = 0; q < nc; ++q)
      for (size_t r = 0; r < nc; ++r)
        c->sub[r + q * nc] = T[c->cols[r] + c->cols[q] * n];
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)nc, (int)nc, 1.0, c->MinvC, (int)n,
                c->sub, (int)nc, 0.0, c->prod, (int)n);
    const double scale = pass == 0 ? 1.0 / c->s : 1.0;
    for (size_t q = 0; q < nc; ++q) {
      double *col = J + n + (c->cols[q] + (pass == 0 ? 0 : n)) * N;
      const double *pc = c->prod + q * n;
      for (size_t i = 0; i < n; ++i)
        col[i] -= scale * pc[i];
    }
  }
  return GR_OK;
}

gr_status gr__gl_jac_prod(double t, const double *y, size_t k, const double *P, double *K, void *vctx) {
  gl_ctx_t *c = vctx;
  const size_t n = c->n, N = 2 * n;
  const int ni = (int)n, Ni = (int)N, ki = (int)k;
  gr_status st = gr__gl_jac(t, y, c->Jbuf, vctx);
  if (st != GR_OK)
    return st;
  /* The acceleration rows are dense: [A B] P, half the work of the whole J P. */
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ni, ki, Ni, 1.0, c->Jbuf + n, Ni, P, Ni, 0.0, K + n,
              Ni);
  /* The displacement rows are s I on the scaled velocities, minus sigma R on the displacements, and
   * R = Phi (M Phi)^T has the rank of the rigid-body modes: two thin products instead of an n x n one. */
  for (size_t j = 0; j < k; ++j)
    for (size_t i = 0; i < n; ++i)
      K[i + j * N] = c->s * P[n + i + j * N];
  if (c->R && c->sigma != 0 && c->n_rb) {
    const int r = (int)c->n_rb;
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, r, ki, ni, 1.0, c->MPhi, ni, P, Ni, 0.0, c->Tbuf, r);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ni, ki, r, -c->sigma, c->Phi, ni, c->Tbuf, r, 1.0,
                K, Ni);
  }
  return GR_OK;
}

/* The constant part of the Jacobian, the right-hand side's linear operator and the list of
 * state-dependent columns. */
void gr__gl_jac_template(gl_ctx_t *c) {
  const size_t n = c->n, N = 2 * n;
  for (size_t i = 0; i < n * n; ++i) {
    c->AB[i] = -c->A0[i] / c->s;
    c->AB[n * n + i] = -c->B0[i];
  }
  if (c->f_const && c->a_const)
    gr_ode_gemv(n, n, 1.0 / c->s, c->Minv, n, c->f_const, 0.0, c->a_const);
  double *J = c->J0;
  for (size_t j = 0; j < n; ++j)
    for (size_t i = 0; i < n; ++i) {
      const double r = c->R ? c->sigma * c->R[i + j * n] : 0.0;
      J[i + j * N] = -r;
      J[i + (j + n) * N] = i == j ? c->s : 0.0;
      J[i + n + j * N] = -c->A0[i + j * n] / c->s;
      J[i + n + (j + n) * N] = -c->B0[i + j * n] - r;
    }
  bool *mark = (bool *)c->tmp; /* n flags fit in the n x n workspace */
  memset(mark, 0, n * sizeof *mark);
  for (size_t m = 0; m < c->model->n_meshes; ++m)
    for (int a = 0; a < 12; ++a)
      mark[c->model->meshes[m].dof[a]] = true;
  for (size_t b = 0; b < c->model->n_bearings; ++b) {
    mark[c->model->bearings[b].dof_x] = true;
    mark[c->model->bearings[b].dof_y] = true;
  }
  c->n_cols = 0;
  for (size_t j = 0; j < n; ++j)
    if (mark[j])
      c->cols[c->n_cols++] = j;
  for (size_t q = 0; q < c->n_cols; ++q)
    memcpy(c->MinvC + q * n, c->Minv + c->cols[q] * n, n * sizeof *c->MinvC);
}

void gr__gl_guard(double t, const double *y, double *g, void *vctx) {
  gl_ctx_t *c = vctx;
  const size_t n = c->n;
  for (size_t i = 0; i < n; ++i)
    c->w[i] = c->s * y[n + i];
  gr_forces_guards(c->forces, t, y, c->w, g);
}

void gr__gl_ctx_free(gl_ctx_t *c) {
  GR_FREE_ALL(c->f_const, c->a_const, c->fcols, c->Minv, c->A0, c->B0, c->AB, c->C, c->R, c->Phi, c->MPhi,
              c->Kt, c->Ct, c->tmp, c->f, c->w, c->J0, c->cols, c->MinvC, c->sub, c->prod, c->Jbuf, c->Tbuf);
}

gr_status gr__gl_set_load(gl_ctx_t *c, const gr_model_t *model, const gr_forces_options_t *opt,
                          gr_error_t *err) {
  const size_t n = c->n;
  if (!c->f_const && !(c->f_const = gr_calloc(n, sizeof *c->f_const, err)))
    return GR_E_NOMEM;
  if (!c->a_const && !(c->a_const = gr_calloc(n, sizeof *c->a_const, err)))
    return GR_E_NOMEM;
  for (size_t i = 0; i < n; ++i)
    c->f_const[i] = (opt->gravity && model->f_gravity ? model->f_gravity[i] : 0) +
                    (opt->torques && model->f_torque ? model->f_torque[i] : 0);
  return GR_OK;
}

gr_forces_options_t gr__gl_varying(const gr_forces_options_t *opt) {
  gr_forces_options_t o = *opt;
  o.gravity = o.torques = false;
  return o;
}

static void eval_force(void *ctx, double t, const double *x, const double *v, double *out) {
  gl_ctx_t *c = ctx;
  if (c->progress)
    gr__gl_progress(c, t);
  gr_forces_eval(c->forces, t, x, v, out);
}

static void eval_tangent(void *ctx, double t, const double *x, const double *v, double *Kt, double *Ct) {
  const gl_ctx_t *c = ctx;
  gr_forces_tangent(c->forces, t, x, v, Kt, Ct);
}

static int transient_out(void *user, size_t index, double t, const double *x, const double *v) {
  (void)user;
  (void)index;
  (void)t;
  (void)x;
  (void)v;
  return 0;
}

/* Rigid-body modes Phi (n x n_rb, M-orthonormal) of K phi = w^2 M phi; R = Phi Phi^T M when the
 * rigid subspace is invariant for the tangent dynamics (checked), else R stays NULL. */
gr_status gr__gl_rigid_projector(const gr_model_t *model, const double *C, bool deflate, gl_ctx_t *c,
                                 size_t *n_rb_out, gr_error_t *err) {
  const size_t n = model->n_dof;
  double *K = gr_calloc(n * n, sizeof *K, err), *M = gr_calloc(n * n, sizeof *M, err);
  double *w = gr_calloc(n, sizeof *w, err), *r = gr_calloc(n, sizeof *r, err);
  gr_status st = GR_OK;
  *n_rb_out = 0;
  if (!K || !M || !w || !r) {
    st = GR_E_NOMEM;
    goto done;
  }
  memcpy(K, model->K, n * n * sizeof *K);
  memcpy(M, model->M, n * n * sizeof *M);
  lapack_int info =
      LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', (lapack_int)n, K, (lapack_int)n, M, (lapack_int)n, w);
  if (info != 0) {
    st = gr_error_add(err, GR_E_NUMERIC, "gear lyapunov: rigid-body modes: dsygvd failed (info %d)",
                      (int)info);
    goto done;
  }
  size_t n_rb = 0;
  while (n_rb < n && fabs(w[n_rb]) < RIGID_TOL * fabs(w[n - 1]))
    ++n_rb;
  *n_rb_out = n_rb;
  c->s = n_rb < n && w[n_rb] > 0 ? sqrt(w[n_rb]) : 1.0;
  if (n_rb == 0 || !deflate)
    goto done;
  /* Invariance: C phi = alpha M phi (no gyroscopic or bearing-damper coupling) and no mesh
   * deflection along phi. Phi = first n_rb columns of K (eigenvectors). */
  double cnorm = 0, mnorm = 0;
  for (size_t i = 0; i < n * n; ++i) {
    cnorm = fmax(cnorm, fabs(C[i]));
    mnorm = fmax(mnorm, fabs(model->M[i]));
  }
  for (size_t q = 0; q < n_rb; ++q) {
    const double *phi = K + q * n;
    double pn = 0;
    for (size_t i = 0; i < n; ++i)
      pn = fmax(pn, fabs(phi[i]));
    cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)n, 1.0, C, (int)n, phi, 1, 0.0, r, 1);
    const double alpha = cblas_ddot((int)n, phi, 1, r, 1); /* phi^T M phi = 1 */
    cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)n, -alpha, model->M, (int)n, phi, 1, 1.0, r, 1);
    double res = 0;
    for (size_t i = 0; i < n; ++i)
      res = fmax(res, fabs(r[i]));
    if (res > 1e-8 * (cnorm + fabs(alpha) * mnorm) * pn)
      goto done; /* not invariant: no deflation */
    for (size_t m = 0; m < model->n_meshes; ++m) {
      double d = 0, s = 0;
      for (int a = 0; a < 12; ++a) {
        d += model->meshes[m].v[a] * phi[model->meshes[m].dof[a]];
        s += fabs(model->meshes[m].v[a]);
      }
      if (fabs(d) > 1e-8 * s * pn)
        goto done;
    }
  }
  /* R = Phi Phi^T M. */
  c->R = gr_calloc(n * n, sizeof *c->R, err);
  if (!c->R) {
    st = GR_E_NOMEM;
    goto done;
  }
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, (int)n, (int)n, (int)n_rb, 1.0, K, (int)n, K, (int)n,
              0.0, M, (int)n);
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)n, (int)n, 1.0, M, (int)n, model->M,
              (int)n, 0.0, c->R, (int)n);
  c->Phi = gr_calloc(n * n_rb, sizeof *c->Phi, err);
  c->MPhi = gr_calloc(n * n_rb, sizeof *c->MPhi, err);
  if (!c->Phi || !c->MPhi) {
    st = GR_E_NOMEM;
    goto done;
  }
  memcpy(c->Phi, K, n * n_rb * sizeof *c->Phi);
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)n_rb, (int)n, 1.0, model->M, (int)n,
              c->Phi, (int)n, 0.0, c->MPhi, (int)n);
  c->n_rb = n_rb;
done:
  GR_FREE_ALL(K, M, w, r);
  return st;
}

gr_status gr__gl_build_ctx(const gr_model_t *model, const gr_forces_t *forces, double speed, gl_ctx_t *c,
                           gr_error_t *err) {
  const size_t n = model->n_dof;
  memset(c, 0, sizeof *c);
  c->n = n;
  c->model = model;
  c->forces = forces;
  const size_t nn = n * n;
  c->Minv = gr_calloc(nn, sizeof(double), err);
  c->A0 = gr_calloc(nn, sizeof(double), err);
  c->B0 = gr_calloc(nn, sizeof(double), err);
  c->AB = gr_calloc(2 * nn, sizeof(double), err);
  c->C = gr_calloc(nn, sizeof(double), err);
  c->Kt = gr_calloc(nn, sizeof(double), err);
  c->Ct = gr_calloc(nn, sizeof(double), err);
  c->tmp = gr_calloc(nn, sizeof(double), err);
  c->f = gr_calloc(n, sizeof(double), err);
  c->w = gr_calloc(n, sizeof(double), err);
  c->J0 = gr_calloc(4 * nn, sizeof(double), err);
  c->cols = gr_calloc(n, sizeof(size_t), err);
  c->fcols = gr_calloc(n, sizeof(size_t), err);
  c->MinvC = gr_calloc(nn, sizeof(double), err);
  c->sub = gr_calloc(nn, sizeof(double), err);
  c->prod = gr_calloc(nn, sizeof(double), err);
  c->Jbuf = gr_calloc(4 * nn, sizeof(double), err);
  c->Tbuf = gr_calloc(2 * nn, sizeof(double), err);
  if (!c->Minv || !c->A0 || !c->B0 || !c->AB || !c->C || !c->Kt || !c->Ct || !c->tmp || !c->f || !c->w ||
      !c->J0 || !c->cols || !c->fcols || !c->MinvC || !c->sub || !c->prod || !c->Jbuf || !c->Tbuf)
    return GR_E_NOMEM;
  for (size_t i = 0; i < nn; ++i)
    c->C[i] = model->C_struct[i] + speed * model->G[i];
  /* M^-1 by Cholesky, once. */
  memcpy(c->Minv, model->M, nn * sizeof(double));
  lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', (lapack_int)n, c->Minv, (lapack_int)n);
  if (info == 0)
    info = LAPACKE_dpotri(LAPACK_COL_MAJOR, 'U', (lapack_int)n, c->Minv, (lapack_int)n);
  if (info != 0)
    return gr_error_add(err, GR_E_NUMERIC,
                        "gear lyapunov: the mass matrix is not positive definite (info %d)", (int)info);
  for (size_t j = 0; j < n; ++j)
    for (size_t i = j + 1; i < n; ++i)
      c->Minv[i + j * n] = c->Minv[j + i * n];
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)n, (int)n, 1.0, c->Minv, (int)n,
              model->K_struct, (int)n, 0.0, c->A0, (int)n);
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)n, (int)n, 1.0, c->Minv, (int)n, c->C,
              (int)n, 0.0, c->B0, (int)n);
  return GR_OK;
}

gr_status gr_gear_lyapunov(const gr_system_t *sys, const gr_model_t *model, double speed,
                           const gr_gear_lyap_request_t *req, gr_gear_lyap_result_t *res, gr_error_t *err) {
  (void)sys;
  memset(res, 0, sizeof *res);
  res->sum_physical = res->sum_rel_mismatch = NAN;
  const double rpm = speed * 60 / (2 * GR_PI);
  const size_t n = model->n_dof, N = 2 * n;
  const size_t k = req->k ? req->k : 1;
  const double h = req->h > 0 ? req->h : 5e-6;
  const double tau_revs = req->tau_revs > 0 ? req->tau_revs : 1.0;
  if (!(speed > 0) || !isfinite(speed))
    return gr_error_add(err, GR_E_INPUT, "gear lyapunov: the speed must be positive (got %g rpm)", rpm);
  if (k > N)
    return gr_error_add(err, GR_E_INPUT, "gear lyapunov: k = %zu exponents requested; the state has %zu", k,
                        N);
  if (!(req->revs > 0) || !(req->transient_revs >= 0) || !isfinite(req->revs) ||
      !isfinite(req->transient_revs))
    return gr_error_add(err, GR_E_INPUT,
                        "gear lyapunov: revs must be > 0 and transient_revs >= 0 (got %g, %g)", req->revs,
                        req->transient_revs);
  res->n_state = N;

  gr_status st = GR_OK;
  gr_forces_t *forces = NULL;
  gl_ctx_t c;
  memset(&c, 0, sizeof c);
  double *y0 = NULL, *Clin = NULL;
  struct timespec w0, w1;
  clock_gettime(CLOCK_MONOTONIC, &w0);

  if ((st = gr_forces_create(model, speed, &req->forces, &forces, err)) != GR_OK)
    goto done;
  if ((st = gr__gl_build_ctx(model, forces, speed, &c, err)) != GR_OK)
    goto done;

  /* Stability limit of the in-contact linearisation (the stiffest state of the clearance and
   * dead-zone laws): M, C_struct + W G + mesh damping, K = model K. */
  Clin = gr_calloc(n * n, sizeof *Clin, err);
  if (!Clin) {
    st = GR_E_NOMEM;
    goto done;
  }
  for (size_t i = 0; i < n * n; ++i)
    Clin[i] = c.C[i] + model->C[i] - model->C_struct[i];
  {
    const gr_ode2_t lin = {.n = n, .M = model->M, .C = Clin, .K = model->K};
    if ((st = gr_stability_limit(&lin, GR_SOLVER_RK4, &res->h_limit, &res->omega_max, err)) != GR_OK)
      goto done;
  }
  if (h > res->h_limit) {
    st = gr_error_add(
        err, GR_E_INPUT,
        "gear lyapunov at %.1f rpm: step %g s exceeds the RK4 stability limit %g s of this model "
        "(highest mode %g rad/s = %g Hz); use a step below %g s",
        rpm, h, res->h_limit, res->omega_max, res->omega_max / (2 * GR_PI), res->h_limit);
    goto done;
  }

  {
    if ((st = gr__gl_rigid_projector(model, c.C, req->deflate_rigid, &c, &res->n_rigid, err)) != GR_OK)
      goto done;
    res->velocity_scale = c.s;
    if (c.R) {
      /* Far below the slow flexible exponents, far inside the RK4 stability region. */
      c.sigma = fmin(1e4, 0.05 / h);
      res->deflated = true;
      res->sigma = c.sigma;
    }
  }

  gr__gl_jac_template(&c);
  y0 = gr_calloc(N, sizeof *y0, err);
  if (!y0) {
    st = GR_E_NOMEM;
    goto done;
  }
  if (req->x0 && req->v0) {
    memcpy(y0, req->x0, n * sizeof *y0);
    for (size_t i = 0; i < n; ++i)
      y0[n + i] = req->v0[i] / c.s;
  } else if ((st = gr_static_start(model, &req->forces, y0, err)) != GR_OK) {
    gr_error_add(err, st, "gear lyapunov at %.1f rpm: no static equilibrium to start from", rpm);
    goto done;
  }

  res->n_guards = gr_forces_guard_count(forces);
  if (res->n_guards > 64) {
    st = gr_error_add(err, GR_E_INPUT, "gear lyapunov: %zu switching functions; at most 64", res->n_guards);
    goto done;
  }
  const double t_rev = 2 * GR_PI / speed;
  c.progress = req->progress;
  c.progress_user = req->progress_user;
  c.t_rev = t_rev;
  c.revs_total = req->transient_revs + req->revs;
  /* The transient (state only) through the solve module's second-order RK4 at the same step: the
   * same physics as simulate, several times cheaper per step than the first-order form. */
  double t_start = 0;
  if (req->transient_revs > 0) {
    t_start = req->transient_revs * t_rev;
    for (size_t i = 0; i < n; ++i)
      y0[n + i] *= c.s;
    const gr_ode2_t ode2 = {.n = n,
                            .M = model->M,
                            .C = c.C,
                            .K = model->K_struct,
                            .force = eval_force,
                            .tangent = eval_tangent,
                            .ctx = &c};
    gr_solver_options_t so = gr_solver_options_default(GR_SOLVER_RK4);
    so.step = h;
    gr_solve_stats_t stats;
    if ((st = gr_integrate(&ode2, &so, 0.0, y0, y0 + n, &t_start, 1, transient_out, NULL, &stats, err)) !=
        GR_OK) {
      gr_error_add(err, st, "gear lyapunov at %.1f rpm: transient failed", rpm);
      goto done;
    }
    for (size_t i = 0; i < n; ++i)
      y0[n + i] /= c.s;
  }
  const gr_ode_t ode = {.n = N,
                        .rhs = gr__gl_rhs,
                        .jac = gr__gl_jac,
                        .guard = res->n_guards ? gr__gl_guard : NULL,
                        .n_guards = res->n_guards,
                        .ctx = &c};
  const gr_lyap_opts_t opt = {.k = k,
                              .t0 = t_start,
                              .h = h,
                              .tau = tau_revs * t_rev,
                              .t_transient = 0,
                              .t_total = req->revs * t_rev,
                              .n_checkpoints = req->n_checkpoints,
                              .d0 = req->d0};
  st = req->method == GR_GEAR_LYAP_TWO_TRAJECTORY
           ? gr_lyap_flow_two_trajectory(&ode, y0, &opt, &res->lyap, err)
           : gr_lyap_flow(&ode, y0, &opt, &res->lyap, err);
  if (st != GR_OK) {
    gr_error_add(err, st, "gear lyapunov: failed at the operating point %.1f rpm", rpm);
    goto done;
  }
  res->x_final = gr_calloc(n, sizeof *res->x_final, err);
  res->v_final = gr_calloc(n, sizeof *res->v_final, err);
  if (!res->x_final || !res->v_final) {
    st = GR_E_NOMEM;
    goto done;
  }
  for (size_t i = 0; i < n; ++i) {
    res->x_final[i] = res->lyap.y_final[i];
    res->v_final[i] = c.s * res->lyap.y_final[n + i];
  }
  /* Settled estimate: the log-growth after the first checkpoint at or beyond settle_revs, which
   * drops the tangent vectors' alignment transient (an O(1) log-growth offset, a C / T bias). */
  res->exponents = gr_calloc(k, sizeof *res->exponents, err);
  if (!res->exponents) {
    st = GR_E_NOMEM;
    goto done;
  }
  memcpy(res->exponents, res->lyap.exponents, k * sizeof *res->exponents);
  res->settle_time = 0;
  if (req->settle_revs > 0 && res->lyap.n_history >= 2) {
    const size_t last = res->lyap.n_history - 1;
    const double T = res->lyap.history_t[last];
    for (size_t cp = 0; cp < last; ++cp)
      if (res->lyap.history_t[cp] >= req->settle_revs * t_rev * (1 - 1e-9)) {
        const double tc = res->lyap.history_t[cp];
        for (size_t i = 0; i < k; ++i)
          res->exponents[i] =
              (T * res->lyap.history[last * k + i] - tc * res->lyap.history[cp * k + i]) / (T - tc);
        res->settle_time = tc;
        break;
      }
  }
  const double shift = res->deflated ? 2.0 * (double)res->n_rigid * res->sigma : 0.0;
  res->trace_physical = res->lyap.trace_mean + shift;
  if (k == N) {
    res->sum_physical = res->lyap.sum + shift;
    res->sum_rel_mismatch =
        fabs(res->sum_physical - res->trace_physical) / fmax(fabs(res->trace_physical), 1e-300);
  }
done:
  clock_gettime(CLOCK_MONOTONIC, &w1);
  res->wall_seconds = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
  gr_forces_free(forces);
  gr__gl_ctx_free(&c);
  free(y0);
  free(Clin);
  if (st != GR_OK)
    gr_gear_lyap_result_free(res);
  return st;
}
