/* The first-order form of M x'' + C x' + K x = f shared by all integrators, and its view as the
 * one ODE vocabulary of gearrotor/ode.h (for rk4). */
#include "solve_internal.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

bool gr__all_finite(const double *a, size_t n) {
  /* Summing and testing once is cheaper than n isfinite() calls, and any NaN or Inf entry makes
   * the sum non-finite (an overflow of finite entries is also a state worth refusing). */
  double s = 0.0;
  for (size_t i = 0; i < n; ++i)
    s += a[i] * 0.0;
  return s == 0.0;
}

long gr__substeps(double t, double t_next, double h) {
  /* The 1e-9 slack keeps an interval that is an exact multiple of h (up to round-off) from
   * gaining one extra sliver step. */
  double m = ceil((t_next - t) / h - 1e-9);
  return m < 1.0 ? 1 : (long)m;
}

void gr__stats_step(gr_solve_stats_t *stats, double h) {
  if (stats->steps == 0 || h < stats->h_min)
    stats->h_min = h;
  if (h > stats->h_max)
    stats->h_max = h;
  stats->h_last = h;
  stats->steps++;
}

void gr__ode_free(gr__ode_t *ode) {
  if (!ode)
    return;
  GR_FREE_ALL(ode->A, ode->Minv, ode->A_split, ode->A_imp, ode->f, ode->a_const, ode->nz, ode->Kt, ode->Ct);
  memset(ode, 0, sizeof *ode);
}

gr_status gr__ode_init(gr__ode_t *ode, const gr_ode2_t *sys, gr_error_t *err) {
  memset(ode, 0, sizeof *ode);
  size_t n = sys->n;
  ode->sys = sys;
  ode->n = n;
  ode->A = gr_calloc(2 * n * n, sizeof(double), err);
  ode->Minv = gr_calloc(n * n, sizeof(double), err);
  ode->f = gr_calloc(n, sizeof(double), err);
  ode->nz = gr_calloc(n, sizeof(size_t), err);
  double *L = gr_calloc(n * n, sizeof(double), err);
  if (sys->tangent) {
    ode->Kt = gr_calloc(n * n, sizeof(double), err);
    ode->Ct = gr_calloc(n * n, sizeof(double), err);
  }
  if (!ode->A || !ode->Minv || !ode->f || !ode->nz || !L || (sys->tangent && (!ode->Kt || !ode->Ct))) {
    free(L);
    gr__ode_free(ode);
    return GR_E_NOMEM;
  }
  memcpy(L, sys->M, n * n * sizeof(double));
  lapack_int N = (lapack_int)n;
  lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', N, L, N);
  if (info != 0) {
    free(L);
    gr__ode_free(ode);
    return gr_error_add(err, GR_E_INPUT,
                        "mass matrix is not positive definite (Cholesky failed at column %d): a DOF "
                        "without mass or a negative inertia",
                        (int)info);
  }
  /* A = -M^-1 [K | C]: one dpotrs with 2n right-hand sides. */
  if (sys->K)
    memcpy(ode->A, sys->K, n * n * sizeof(double));
  if (sys->C)
    memcpy(ode->A + n * n, sys->C, n * n * sizeof(double));
  for (size_t i = 0; i < n; ++i)
    ode->Minv[i * n + i] = 1.0;
  info = LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', N, (lapack_int)(2 * n), L, N, ode->A, N);
  if (info == 0)
    info = LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', N, N, L, N, ode->Minv, N);
  free(L);
  if (info != 0) {
    gr__ode_free(ode);
    return gr_error_add(err, GR_E_INTERNAL, "dpotrs failed (info %d)", (int)info);
  }
  for (size_t i = 0; i < 2 * n * n; ++i)
    ode->A[i] = -ode->A[i];
  if (sys->f_const) {
    if (!(ode->a_const = gr_calloc(n, sizeof(double), err))) {
      gr__ode_free(ode);
      return GR_E_NOMEM;
    }
    gr_ode_gemv(n, n, 1.0, ode->Minv, n, sys->f_const, 0.0, ode->a_const);
  }
  if (sys->K_split || sys->C_split) {
    ode->A_split = gr_calloc(2 * n * n, sizeof(double), err);
    ode->A_imp = gr_calloc(2 * n * n, sizeof(double), err);
    if (!ode->A_split || !ode->A_imp) {
      gr__ode_free(ode);
      return GR_E_NOMEM;
    }
    /* -M^-1 [K_split | C_split] as one product with the precomputed inverse. */
    for (int half = 0; half < 2; ++half) {
      const double *S = half == 0 ? sys->K_split : sys->C_split;
      if (S)
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)n, (int)n, -1.0, ode->Minv,
                    (int)n, S, (int)n, 0.0, ode->A_split + half * n * n, (int)n);
    }
    for (size_t i = 0; i < 2 * n * n; ++i)
      ode->A_imp[i] = ode->A[i] + ode->A_split[i];
  }
  return GR_OK;
}

void gr__ode_rhs_linear(gr__ode_t *ode, const double *y, double *ydot) {
  size_t n = ode->n;
  memcpy(ydot, y + n, n * sizeof(double));
  const double *A = ode->A_imp ? ode->A_imp : ode->A;
  cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)(2 * n), 1.0, A, (int)n, y, 1, 0.0, ydot + n, 1);
  ode->rhs_evals++;
}

/* out += M^-1 (f + f_const). Gear-model forces are sparse (mesh, bearings and unbalance touch a few
 * DOF; gravity and the torques, dense on a reduced model, come as f_const), so when at most half of f
 * is non-zero the product runs over those columns only. */
static void add_minv_f(const gr__ode_t *ode, const double *f, double *out) {
  size_t n = ode->n, nz = 0;
  if (ode->a_const)
    for (size_t i = 0; i < n; ++i)
      out[i] += ode->a_const[i];
  for (size_t i = 0; i < n; ++i)
    if (f[i] != 0.0)
      ode->nz[nz++] = i;
  if (2 * nz > n)
    gr_ode_gemv(n, n, 1.0, ode->Minv, n, f, 1.0, out);
  else
    gr_ode_gemv_cols(n, ode->Minv, n, ode->nz, nz, f, out);
}

void gr__ode_rhs_force(gr__ode_t *ode, double t, const double *y, double *ydot) {
  size_t n = ode->n;
  memset(ydot, 0, 2 * n * sizeof(double));
  if (!ode->sys->force) {
    if (ode->a_const)
      memcpy(ydot + n, ode->a_const, n * sizeof(double));
    return;
  }
  ode->sys->force(ode->sys->ctx, t, y, y + n, ode->f);
  ode->rhs_evals++;
  add_minv_f(ode, ode->f, ydot + n);
  if (ode->A_split) /* the split-off linear part belongs to the implicit side */
    cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)(2 * n), -1.0, ode->A_split, (int)n, y, 1, 1.0,
                ydot + n, 1);
}

void gr__ode_rhs(gr__ode_t *ode, double t, const double *y, double *ydot) {
  size_t n = ode->n;
  /* The whole right-hand side: the structural A, never the IMEX split A_imp. */
  memcpy(ydot, y + n, n * sizeof(double));
  gr_ode_gemv(n, 2 * n, 1.0, ode->A, n, y, 0.0, ydot + n);
  ode->rhs_evals++;
  if (ode->sys->force) {
    ode->sys->force(ode->sys->ctx, t, y, y + n, ode->f);
    add_minv_f(ode, ode->f, ydot + n);
  } else if (ode->a_const) {
    for (size_t i = 0; i < n; ++i)
      ydot[n + i] += ode->a_const[i];
  }
}

bool gr__ode_tangent(gr__ode_t *ode, double t, const double *x, const double *v) {
  if (!ode->sys->tangent)
    return false;
  size_t n = ode->n;
  memset(ode->Kt, 0, n * n * sizeof(double));
  memset(ode->Ct, 0, n * n * sizeof(double));
  ode->sys->tangent(ode->sys->ctx, t, x, v, ode->Kt, ode->Ct);
  ode->jac_evals++;
  return true;
}

/* J_block(:, j) -= M^-1 T(:, j) for the non-zero columns of T only: a nonlinear element touches a
 * few DOF, so this costs k n^2 instead of the n^3 of a full product. */
static void sub_minv_cols(const gr__ode_t *ode, const double *T, double *Jblock, size_t ld) {
  size_t n = ode->n;
  for (size_t j = 0; j < n; ++j) {
    const double *col = T + j * n;
    bool nz = false;
    for (size_t i = 0; i < n && !nz; ++i)
      nz = col[i] != 0.0;
    if (nz)
      cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)n, -1.0, ode->Minv, (int)n, col, 1, 1.0,
                  Jblock + j * ld, 1);
  }
}

void gr__ode_jacobian_implicit(gr__ode_t *ode, double *J, size_t ld) {
  size_t n = ode->n;
  const double *A = ode->A_imp ? ode->A_imp : ode->A;
  for (size_t j = 0; j < 2 * n; ++j) {
    double *col = J + j * ld;
    memset(col, 0, n * sizeof(double));
    if (j >= n)
      col[j - n] = 1.0;
    memcpy(col + n, A + j * n, n * sizeof(double));
  }
}

void gr__ode_jacobian(gr__ode_t *ode, double t, const double *y, bool with_tangent, double *J, size_t ld) {
  size_t n = ode->n;
  for (size_t j = 0; j < 2 * n; ++j) {
    double *col = J + j * ld;
    memset(col, 0, n * sizeof(double));
    if (j >= n)
      col[j - n] = 1.0;
    memcpy(col + n, ode->A + j * n, n * sizeof(double));
  }
  if (with_tangent && gr__ode_tangent(ode, t, y, y + n)) {
    sub_minv_cols(ode, ode->Kt, J + n, ld);
    sub_minv_cols(ode, ode->Ct, J + n * ld + n, ld);
  }
}

static gr_status first_order_rhs(double t, const double *y, double *ydot, void *ctx) {
  gr__ode_rhs(ctx, t, y, ydot);
  return GR_OK;
}

static void first_order_guard(double t, const double *y, double *g, void *ctx) {
  const gr__ode_t *ode = ctx;
  ode->sys->guard(ode->sys->ctx, t, y, y + ode->n, g);
}

gr_ode_t gr__ode_first_order(gr__ode_t *ode, bool events) {
  const gr_ode2_t *sys = ode->sys;
  const bool guarded = events && sys->guard && sys->n_guards > 0;
  return (gr_ode_t){.n = 2 * ode->n,
                    .rhs = first_order_rhs,
                    .guard = guarded ? first_order_guard : NULL,
                    .n_guards = guarded ? sys->n_guards : 0,
                    .ctx = ode};
}
