/* The lowest modes of a large model without forming the 2n x 2n state matrix.
 *
 * The finite-element matrices are sparse (a shaft element couples two nodes, a mesh or bearing two
 * more), but dense LAPACK on the state matrix costs (2n)^3 whatever the sparsity: 20 s at 1212 DOF,
 * more than a minute at 2700. The modes a review needs are the lowest few dozen, so:
 *
 * - State problem  A z = lambda B z,  A = [[0, I], [-K, -D]],  B = [[I, 0], [0, M]],  D = C + W G.
 *   Shift-invert with a real shift s:  OP = (A - s B)^-1 B  has the eigenvalues nu = 1 / (lambda - s)
 *   and the same vectors, so the eigenvalues nearest s are the largest nu, which Arnoldi finds first
 *   (ARPACK dnaupd, regular mode on OP). Eliminating the velocity half of (A - s B) [x; y] = [a; b]
 *   gives one n x n solve:  P x = -b - (D + s M) a,  y = a + s x,  P = K + s D + s^2 M,
 *   factored once per speed by UMFPACK (sparse LU with a fill-reducing order).
 * - s = minus half the lowest undamped flexible frequency: left of the origin, where the rigid-body
 *   modes sit, so P is regular though K alone is singular (free torsion); and far enough from them
 *   that their nu (1/|s|) does not dwarf the wanted ones (see GR_SPARSE_TOL). Every eigenvalue with
 *   |lambda| <= radius - |s| is then in the set.
 * - Rigid-body subspace: the null space of K relative to M, from the symmetric problem
 *   K phi = w^2 M phi in shift-invert mode (ARPACK dsaupd, mode 3, M inner product), so the vectors
 *   come M-orthonormal as the dense path's dsygvd gives them.
 * - ARPACK is not re-entrant: gr_arpack_lock (core.h) serialises its use across threads (Campbell
 *   workers, the reduced model's build). The sparse LU and everything else stay per context.
 * - Start vectors are fixed (gr_arpack_start_vector), so a result does not depend on which thread
 *   solved which speed before.
 */
#include "modal_internal.h"

#include <arpack.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <umfpack.h>

#define GR_TWO_PI 6.283185307179586476925286766559

/* The shift of the symmetric problem, (2 pi this)^2 (rad/s)^2 below zero. */
#define GR_SPARSE_SHIFT_HZ 0.1
/* Arnoldi's convergence test is |residual| <= tol |nu|, but the residual cannot fall below about
 * eps |OP|, which is the largest |nu|: a wanted mode at omega_k with the rigid modes at the shift s
 * is limited to eps omega_k / |s|. 1e-12 leaves a factor of ~4000 in that ratio with s at half the
 * first flexible frequency; the eigenvalues then agree with dense LAPACK to about 1e-12. */
#define GR_SPARSE_TOL 1e-10
/* Only the rigid-body count and vectors are used, and those are the dominant ones (converged to
 * rounding first); the few flexible modes asked beside them need not be as sharp. */
#define GR_SPARSE_RIGID_TOL 1e-9
/* Arnoldi restarts allowed. A request converges in one or two (ncv = 2 nev + 1) below the frequency
 * where the eigenvalues crowd: Rayleigh damping beta K sends the roots of every high mode towards
 * lambda = -1/beta (1/(2 pi beta) = 15.9 kHz for the seed paper's 1e-5 s), thousands of them in a small
 * disc that no Krylov space of modest size resolves. Restarts do not get past that, so the eigenvalues
 * near and beyond it are left out (the result's radius says how far the set is complete). */
#define GR_SPARSE_MAX_RESTARTS 4
/* Eigenvalues requested beyond those needed, so pairs at the edge of the set complete. */
#define GR_SPARSE_NEV_MARGIN 8
/* The undamped modes a projection is built on need not be sharp: the projected problem is verified
 * mode by mode. */
#define GR_SPARSE_UNDAMPED_TOL 1e-10
/* Rigid-body modes a shaft can have (6 DOF per node) plus room to see the first flexible one. */
#define GR_SPARSE_RIGID_EXTRA 4

/* The union pattern of K, C, G and M in compressed columns, with each matrix's values on it. */
static gr_status build_pattern(gr__modal_sparse_t *sp, const gr_model_t *model, gr_error_t *err) {
  size_t n = model->n_dof, nnz = 0;
  const double *mats[4] = {model->K, model->C, model->G, model->M};
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      bool any = false;
      for (int m = 0; m < 4 && !any; m++)
        any = mats[m] && mats[m][i + j * n] != 0.0;
      nnz += any;
    }
  if (nnz > (size_t)INT32_MAX)
    return gr_error_add(err, GR_E_INPUT, "modal: %zu nonzeros is beyond the sparse solver's index range",
                        nnz);
  sp->n = n;
  sp->nnz = nnz;
  sp->colptr = gr_calloc(n + 1, sizeof *sp->colptr, err);
  sp->rowind = gr_calloc(nnz ? nnz : 1, sizeof *sp->rowind, err);
  for (int m = 0; m < 4; m++)
    sp->val[m] = gr_calloc(nnz ? nnz : 1, sizeof(double), err);
  if (!sp->colptr || !sp->rowind || !sp->val[0] || !sp->val[1] || !sp->val[2] || !sp->val[3])
    return GR_E_NOMEM;
  size_t k = 0;
  for (size_t j = 0; j < n; j++) {
    sp->colptr[j] = (int)k;
    for (size_t i = 0; i < n; i++) {
      bool any = false;
      for (int m = 0; m < 4 && !any; m++)
        any = mats[m] && mats[m][i + j * n] != 0.0;
      if (!any)
        continue;
      sp->rowind[k] = (int)i;
      for (int m = 0; m < 4; m++)
        sp->val[m][k] = mats[m] ? mats[m][i + j * n] : 0.0;
      k++;
    }
  }
  sp->colptr[n] = (int)k;
  for (int m = 0; m < 4; m++) {
    double s = 0.0;
    for (size_t q = 0; q < nnz; q++)
      s += sp->val[m][q] * sp->val[m][q];
    sp->norm[m] = sqrt(s);
  }
  return GR_OK;
}

/* y = (sum_m coef[m] X_m) x for real x, X_m in the order K, C, G, M. */
static void sp_matvec(const gr__modal_sparse_t *sp, const double coef[4], const double *x, double *y) {
  memset(y, 0, sp->n * sizeof *y);
  for (size_t j = 0; j < sp->n; j++) {
    const double xj = x[j];
    if (xj == 0.0)
      continue;
    for (int q = sp->colptr[j]; q < sp->colptr[j + 1]; q++) {
      double a = 0.0;
      for (int m = 0; m < 4; m++)
        a += coef[m] * sp->val[m][q];
      y[sp->rowind[q]] += a * xj;
    }
  }
}

void gr__sparse_mass_times(const gr__modal_sparse_t *sp, const double complex *x, double complex *y) {
  for (size_t i = 0; i < sp->n; i++)
    y[i] = 0.0;
  const double *mv = sp->val[3];
  for (size_t j = 0; j < sp->n; j++) {
    const double complex xj = x[j];
    if (xj == 0.0)
      continue;
    for (int q = sp->colptr[j]; q < sp->colptr[j + 1]; q++)
      y[sp->rowind[q]] += mv[q] * xj;
  }
}

/* Factors sum_m coef[m] X_m into w->numeric; UMFPACK's symbolic analysis is done once per worker. */
static gr_status factor(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, const double coef[4],
                        bool *singular, gr_error_t *err) {
  *singular = false;
  for (size_t q = 0; q < sp->nnz; q++) {
    double a = 0.0;
    for (int m = 0; m < 4; m++)
      a += coef[m] * sp->val[m][q];
    w->pval[q] = a;
  }
  int n = (int)sp->n;
  int status;
  if (!w->symbolic) {
    status = umfpack_di_symbolic(n, n, sp->colptr, sp->rowind, w->pval, &w->symbolic, NULL, NULL);
    if (status != UMFPACK_OK) {
      w->symbolic = NULL;
      return status == UMFPACK_ERROR_out_of_memory
                 ? GR_E_NOMEM
                 : gr_error_add(err, GR_E_NUMERIC, "modal: sparse LU analysis failed (UMFPACK status %d)",
                                status);
    }
  }
  if (w->numeric) {
    umfpack_di_free_numeric(&w->numeric);
    w->numeric = NULL;
  }
  status = umfpack_di_numeric(sp->colptr, sp->rowind, w->pval, w->symbolic, &w->numeric, NULL, NULL);
  if (status == UMFPACK_WARNING_singular_matrix) {
    *singular = true;
    return GR_OK;
  }
  if (status != UMFPACK_OK)
    return status == UMFPACK_ERROR_out_of_memory
               ? GR_E_NOMEM
               : gr_error_add(err, GR_E_NUMERIC, "modal: sparse LU failed (UMFPACK status %d)", status);
  return GR_OK;
}

static void solve(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double *x, const double *b) {
  umfpack_di_wsolve(UMFPACK_A, sp->colptr, sp->rowind, w->pval, x, b, w->numeric, NULL, NULL, w->wi, w->wd);
}

void gr__sparse_free(gr__modal_sparse_t *sp) {
  if (!sp)
    return;
  free(sp->colptr);
  free(sp->rowind);
  for (int m = 0; m < 4; m++)
    free(sp->val[m]);
  memset(sp, 0, sizeof *sp);
}

void gr__sparse_work_free(gr__sparse_work_t *w) {
  if (!w)
    return;
  if (w->numeric)
    umfpack_di_free_numeric(&w->numeric);
  if (w->symbolic)
    umfpack_di_free_symbolic(&w->symbolic);
  GR_FREE_ALL(w->pval, w->wi, w->wd, w->t1, w->t2, w->prod, w->v, w->z, w->workd, w->workl, w->workev,
              w->resid, w->dr, w->di, w->select);
  memset(w, 0, sizeof *w);
}

gr_status gr__sparse_work_init(gr__sparse_work_t *w, const gr__modal_sparse_t *sp, gr_error_t *err) {
  memset(w, 0, sizeof *w);
  size_t n = sp->n;
  w->pval = gr_calloc(sp->nnz ? sp->nnz : 1, sizeof *w->pval, err);
  w->wi = gr_calloc(n, sizeof *w->wi, err);
  w->wd = gr_calloc(5 * n, sizeof *w->wd, err);
  w->t1 = gr_calloc(n, sizeof *w->t1, err);
  w->t2 = gr_calloc(n, sizeof *w->t2, err);
  w->prod = gr_calloc(6 * n, sizeof *w->prod, err);
  if (!w->pval || !w->wi || !w->wd || !w->t1 || !w->t2 || !w->prod) {
    gr__sparse_work_free(w);
    return GR_E_NOMEM;
  }
  return GR_OK;
}

/* ARPACK's arrays for a problem of dimension dim with nev wanted and ncv Lanczos/Arnoldi vectors;
 * kept between calls and grown when a larger request comes. */
static gr_status arpack_arrays(gr__sparse_work_t *w, size_t dim, size_t nev, size_t ncv, gr_error_t *err) {
  size_t lworkl = 3 * ncv * ncv + 6 * ncv;
  if (w->cap_dim == dim && w->cap_ncv >= ncv && w->cap_nev >= nev)
    return GR_OK;
  GR_FREE_ALL(w->v, w->z, w->workd, w->workl, w->workev, w->resid, w->dr, w->di, w->select);
  w->v = gr_calloc(dim * ncv, sizeof(double), err);
  w->z = gr_calloc(dim * (nev + 1), sizeof(double), err);
  w->workd = gr_calloc(3 * dim, sizeof(double), err);
  w->workl = gr_calloc(lworkl, sizeof(double), err);
  w->workev = gr_calloc(3 * ncv, sizeof(double), err);
  w->resid = gr_calloc(dim, sizeof(double), err);
  w->dr = gr_calloc(nev + 1, sizeof(double), err);
  w->di = gr_calloc(nev + 1, sizeof(double), err);
  w->select = gr_calloc(ncv, sizeof(int), err);
  w->cap_dim = w->cap_ncv = w->cap_nev = 0;
  if (!w->v || !w->z || !w->workd || !w->workl || !w->workev || !w->resid || !w->dr || !w->di || !w->select)
    return GR_E_NOMEM;
  w->cap_dim = dim;
  w->cap_ncv = ncv;
  w->cap_nev = nev;
  return GR_OK;
}

static size_t pick_ncv(size_t nev, size_t dim) {
  size_t ncv = 2 * nev + 1;
  if (ncv < nev + 20)
    ncv = nev + 20;
  return ncv < dim ? ncv : dim;
}

void gr__sparse_matvec(const gr__modal_sparse_t *sp, const double coef[4], const double *x, double *y) {
  sp_matvec(sp, coef, x, y);
}

/* The largest K_jj / M_jj: a Rayleigh lower bound of the largest w^2 (unit vectors), within a small
 * factor of it. */
static double rayleigh_top(const gr__modal_sparse_t *sp) {
  double wmax = 0.0;
  for (size_t j = 0; j < sp->n; j++)
    for (int q = sp->colptr[j]; q < sp->colptr[j + 1]; q++)
      if ((size_t)sp->rowind[q] == j && sp->val[3][q] > 0.0)
        wmax = fmax(wmax, fabs(sp->val[0][q]) / sp->val[3][q]);
  return wmax;
}

/* The nev lowest eigenpairs of K phi = w^2 M phi by shift-invert Lanczos (ARPACK dsaupd, mode 3, M
 * inner product) at the small negative shift, so K - s M is regular though K has rigid-body modes:
 * w^2 ascending in w->dr[0 .. *nconv), M-orthonormal vectors in the columns of w->z. */
static gr_status symmetric_lowest(gr__modal_sparse_t *sp, gr__sparse_work_t *w, size_t nev, double tol,
                                  a_int *nconv_out, gr_error_t *err) {
  const size_t n = sp->n;
  *nconv_out = 0;
  const double shift = -(GR_TWO_PI * GR_SPARSE_SHIFT_HZ) * (GR_TWO_PI * GR_SPARSE_SHIFT_HZ);
  size_t ncv = pick_ncv(nev, n);
  gr_status st = arpack_arrays(w, n, nev, ncv, err);
  if (st != GR_OK)
    return st;
  bool singular;
  const double coef_p[4] = {1.0, 0.0, 0.0, -shift}, coef_m[4] = {0.0, 0.0, 0.0, 1.0};
  if ((st = factor(sp, w, coef_p, &singular, err)) != GR_OK)
    return st;
  if (singular)
    return gr_error_add(err, GR_E_NUMERIC, "modal: K - s M is singular at s = %g (rad/s)^2", shift);
  gr_arpack_start_vector(w->resid, n);
  a_int ido = 0, info = 1, iparam[11] = {0}, ipntr[14] = {0};
  iparam[0] = 1;
  iparam[2] = GR_SPARSE_MAX_RESTARTS;
  iparam[6] = 3;
  const a_int lworkl = (a_int)(ncv * ncv + 8 * ncv);
  gr_arpack_lock();
  for (;;) {
    dsaupd_c(&ido, "G", (a_int)n, "LM", (a_int)nev, tol, w->resid, (a_int)ncv, w->v, (a_int)n, iparam, ipntr,
             w->workd, w->workl, lworkl, &info);
    double *x = w->workd + ipntr[0] - 1, *y = w->workd + ipntr[1] - 1;
    if (ido == -1) {
      sp_matvec(sp, coef_m, x, w->t1);
      solve(sp, w, y, w->t1);
    } else if (ido == 1) {
      solve(sp, w, y, w->workd + ipntr[2] - 1);
    } else if (ido == 2) {
      sp_matvec(sp, coef_m, x, y);
    } else {
      break;
    }
  }
  a_int nconv = iparam[4];
  if (info >= 0 && nconv > 0) {
    a_int info2 = 0;
    dseupd_c(1, "A", w->select, w->dr, w->z, (a_int)n, shift, "G", (a_int)n, "LM", (a_int)nev, tol, w->resid,
             (a_int)ncv, w->v, (a_int)n, iparam, ipntr, w->workd, w->workl, lworkl, &info2);
    if (info2 != 0)
      info = info2;
  }
  gr_arpack_unlock();
  if (info < 0 || nconv < (a_int)nev)
    return gr_error_add(err, GR_E_NUMERIC,
                        "modal: the undamped modes (Lanczos) did not converge (ARPACK info %d, %d of %zu)",
                        (int)info, (int)nconv, nev);
  *nconv_out = nconv;
  return GR_OK;
}

gr_status gr__sparse_rigid(gr__modal_sparse_t *sp, gr__sparse_work_t *w, size_t max_rigid, double rel_tol,
                           size_t *n_rb, double **basis, double *w_first, gr_error_t *err) {
  *n_rb = 0;
  *basis = NULL;
  *w_first = 0.0;
  size_t n = sp->n;
  /* The largest w^2 sets the relative floor of the dense path; the floor sits decades from both
   * rounding and real modes (see modal.c). */
  const double tol = rel_tol * rayleigh_top(sp);
  size_t nev = max_rigid + GR_SPARSE_RIGID_EXTRA;
  if (nev + 2 >= n)
    nev = n - 3; /* the caller keeps small models on the dense path; this only guards the index range */
  a_int nconv = 0;
  gr_status st = symmetric_lowest(sp, w, nev, GR_SPARSE_RIGID_TOL, &nconv, err);
  if (st != GR_OK)
    return st;
  size_t count = 0;
  for (a_int k = 0; k < nconv; k++) {
    count += fabs(w->dr[k]) <= tol;
    if (fabs(w->dr[k]) > tol && (*w_first == 0.0 || sqrt(fabs(w->dr[k])) < *w_first))
      *w_first = sqrt(fabs(w->dr[k]));
  }
  if (count >= nev)
    return gr_error_add(err, GR_E_NUMERIC,
                        "modal: all %zu lowest modes come out as rigid-body modes (w^2 <= %.3g): the "
                        "stiffness and mass matrices span more decades than the solver resolves",
                        nev, tol);
  if (count == 0)
    return GR_OK;
  double *b = gr_calloc(n * count, sizeof *b, err);
  if (!b)
    return GR_E_NOMEM;
  /* dseupd returns ascending values: the rigid ones come first, in the order the dense path has. */
  size_t r = 0;
  for (a_int k = 0; k < nconv && r < count; k++)
    if (fabs(w->dr[k]) <= tol)
      memcpy(b + n * r++, w->z + (size_t)k * n, n * sizeof *b);
  *n_rb = count;
  *basis = b;
  return GR_OK;
}

gr_status gr__sparse_static(gr__modal_sparse_t *sp, gr__sparse_work_t *w, double *b, size_t k,
                            gr_error_t *err) {
  const double shift = -(GR_TWO_PI * GR_SPARSE_SHIFT_HZ) * (GR_TWO_PI * GR_SPARSE_SHIFT_HZ);
  const double coef_p[4] = {1.0, 0.0, 0.0, -shift};
  bool singular;
  gr_status st = factor(sp, w, coef_p, &singular, err);
  if (st != GR_OK)
    return st;
  if (singular)
    return gr_error_add(err, GR_E_NUMERIC, "modal: K - s M is singular at s = %g (rad/s)^2", shift);
  for (size_t c = 0; c < k; c++) {
    memcpy(w->t1, b + sp->n * c, sp->n * sizeof *w->t1);
    solve(sp, w, b + sp->n * c, w->t1);
  }
  return GR_OK;
}

gr_status gr__sparse_undamped(gr__modal_sparse_t *sp, gr__sparse_work_t *w, size_t min_count, double ratio,
                              double w_need, size_t max_count, size_t *count, double **vectors, double **w2,
                              gr_error_t *err) {
  *count = 0;
  *vectors = *w2 = NULL;
  const size_t n = sp->n;
  if (max_count + 3 > n)
    max_count = n - 3;
  size_t nev = min_count + GR_SPARSE_NEV_MARGIN;
  for (;;) {
    if (nev > max_count)
      nev = max_count;
    a_int nconv = 0;
    gr_status st = symmetric_lowest(sp, w, nev, GR_SPARSE_UNDAMPED_TOL, &nconv, err);
    if (st != GR_OK)
      return st;
    size_t got = (size_t)nconv;
    const size_t k_min = min_count < got ? min_count : got;
    const double w_want = fmax(w_need, k_min > 0 ? sqrt(fmax(w->dr[k_min - 1], 0.0)) : 0.0);
    const double w_top = sqrt(fmax(w->dr[got - 1], 0.0));
    if (w_top >= ratio * w_want || nev >= max_count) {
      /* what a larger step brought beyond the reach asked for only costs the projected solves */
      while (got > k_min + 1 && sqrt(fmax(w->dr[got - 2], 0.0)) >= ratio * w_want)
        got--;
      double *v = gr_calloc(n * got, sizeof *v, err), *e = gr_calloc(got, sizeof *e, err);
      if (!v || !e) {
        GR_FREE_ALL(v, e);
        return GR_E_NOMEM;
      }
      memcpy(v, w->z, n * got * sizeof *v);
      memcpy(e, w->dr, got * sizeof *e);
      *count = got;
      *vectors = v;
      *w2 = e;
      return GR_OK;
    }
    /* The modes are spread about evenly in w at the top of a shaft model's spectrum: grow by the
     * ratio still missing, at least by half. */
    size_t grow = (size_t)((double)nev * fmax(0.5, 1.2 * (ratio * w_want / fmax(w_top, 1e-300) - 1.0)));
    nev += grow > 8 ? grow : 8;
  }
}

/* z <- OP z for the state problem: [x; y] = (A - s B)^-1 B [a; b0]. */
static void state_op(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double s, double speed,
                     const double *in, double *out) {
  size_t n = sp->n;
  const double *a = in, *b0 = in + n;
  const double vs = w->vscale;
  /* rhs = -M b0 - (C + W G + s M) a, b0 in velocity units vs */
  const double c_m[4] = {0.0, 0.0, 0.0, vs}, c_d[4] = {0.0, 1.0, speed, s};
  sp_matvec(sp, c_m, b0, w->t1);
  sp_matvec(sp, c_d, a, w->t2);
  for (size_t i = 0; i < n; i++)
    w->t1[i] = -w->t1[i] - w->t2[i];
  double *x = out, *y = out + n;
  solve(sp, w, x, w->t1);
  for (size_t i = 0; i < n; i++)
    y[i] = (a[i] + s * x[i]) / vs;
}

/* One Arnoldi run for the nev state eigenvalues nearest the shift s, P already factored. */
static gr_status state_arnoldi(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double speed, double s,
                               size_t nev, a_int *info_out, a_int *nconv_out, double *nu_open_out,
                               gr_error_t *err) {
  const size_t dim = 2 * sp->n, ncv = pick_ncv(nev, dim);
  gr_status st = arpack_arrays(w, dim, nev, ncv, err);
  if (st != GR_OK)
    return st;
  gr_arpack_start_vector(w->resid, dim);
  /* Velocities in units of |s| times displacements: both halves of a state vector then weigh alike
   * for the modes near the shift, which keeps OP closer to normal (measured on the seed system at
   * 500 DOF: frequencies agree with dense LAPACK to 1e-10 instead of 2e-9). */
  w->vscale = fabs(s);
  a_int ido = 0, info = 1, iparam[11] = {0}, ipntr[14] = {0};
  iparam[0] = 1;
  iparam[2] = GR_SPARSE_MAX_RESTARTS;
  iparam[6] = 1;
  const a_int lworkl = (a_int)(3 * ncv * ncv + 6 * ncv);
  gr_arpack_lock();
  for (;;) {
    dnaupd_c(&ido, "I", (a_int)dim, "LM", (a_int)nev, GR_SPARSE_TOL, w->resid, (a_int)ncv, w->v, (a_int)dim,
             iparam, ipntr, w->workd, w->workl, lworkl, &info);
    if (ido != -1 && ido != 1)
      break;
    state_op(sp, w, s, speed, w->workd + ipntr[0] - 1, w->workd + ipntr[1] - 1);
  }
  a_int nconv = iparam[4];
  /* The largest |nu| among the Ritz values that did not converge: every eigenvalue beyond it is in. */
  double nu_open = 0.0;
  if (info >= 0) {
    const double *rr = w->workl + ipntr[5] - 1, *ri = w->workl + ipntr[6] - 1,
                 *bound = w->workl + ipntr[7] - 1;
    for (size_t k = 0; k < ncv; k++) {
      const double a = hypot(rr[k], ri[k]);
      if (!(bound[k] <= GR_SPARSE_TOL * a))
        nu_open = fmax(nu_open, a);
    }
  }
  *nu_open_out = nu_open;
  if (info >= 0 && nconv > 0) {
    a_int info2 = 0;
    dneupd_c(1, "A", w->select, w->dr, w->di, w->z, (a_int)dim, 0.0, 0.0, w->workev, "I", (a_int)dim, "LM",
             (a_int)nev, GR_SPARSE_TOL, w->resid, (a_int)ncv, w->v, (a_int)dim, iparam, ipntr, w->workd,
             w->workl, lworkl, &info2);
    if (info2 != 0)
      info = info2;
  }
  gr_arpack_unlock();
  *info_out = info;
  *nconv_out = nconv;
  return GR_OK;
}

gr_status gr__sparse_state_eigs(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double speed,
                                double shift, size_t nev, gr__sparse_result_t *res, gr_error_t *err) {
  memset(res, 0, sizeof *res);
  size_t n = sp->n, dim = 2 * n;
  gr_status st = GR_OK;
  /* A shift that happens to be an eigenvalue (an overdamped root, say) is moved. */
  double s = shift;
  bool singular = true;
  for (int tries = 0; tries < 4 && singular; tries++) {
    const double coef[4] = {1.0, s, s * speed, s * s};
    if ((st = factor(sp, w, coef, &singular, err)) != GR_OK)
      return st;
    if (singular)
      s *= 3.7;
  }
  if (singular)
    return gr_error_add(err, GR_E_NUMERIC,
                        "modal: K + s D + s^2 M is singular for every shift tried at %.6g rpm",
                        speed * 60.0 / GR_TWO_PI);
  a_int info = 1, nconv = 0;
  double nu_open = 0.0;
  if (nev + 3 > dim)
    nev = dim - 3; /* at most every mode but one: the radius below says how far the set is complete */
  if ((st = state_arnoldi(sp, w, speed, s, nev, &info, &nconv, &nu_open, err)) != GR_OK)
    return st;
  if (info < 0 || nconv == 0)
    return gr_error_add(
        err, GR_E_NUMERIC,
        "modal: the Arnoldi iteration failed at %.6g rpm (ARPACK info %d, %d of %zu eigenvalues)",
        speed * 60.0 / GR_TWO_PI, (int)info, (int)nconv, nev);
  /* Every eigenvalue with |nu| above both the smallest converged one and every unconverged Ritz
   * value is in the set: |lambda - s| < radius. A partial result (the highest of the wanted set short
   * of the tolerance, info 1) is used for what it covers; the caller asks for more if that is short. */
  double nu_min = INFINITY;
  for (a_int k = 0; k < nconv; k++)
    nu_min = fmin(nu_min, hypot(w->dr[k], w->di[k]));
  const double nu_thr = fmax(nu_min, nu_open);
  res->shift = s;
  res->radius = nu_thr > 0.0 ? 1.0 / nu_thr : INFINITY;
  res->n = (size_t)nconv;
  res->dr = w->dr;
  res->di = w->di;
  res->z = w->z;
  res->dim = dim;
  return GR_OK;
}

double gr__sparse_backward_error(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double speed,
                                 double complex lambda, const double *re, const double *im) {
  const size_t n = sp->n;
  /* r = (K + lambda D + lambda^2 M) phi with phi = re + i im, from the six real products */
  const double lr = creal(lambda), li = cimag(lambda);
  const double l2r = lr * lr - li * li, l2i = 2.0 * lr * li;
  const double ck[4] = {1.0, 0.0, 0.0, 0.0}, cd[4] = {0.0, 1.0, speed, 0.0}, cm[4] = {0.0, 0.0, 0.0, 1.0};
  double *kr = w->prod, *dr = kr + n, *mr = dr + n, *ki = mr + n, *di = ki + n, *mi = di + n;
  sp_matvec(sp, ck, re, kr);
  sp_matvec(sp, cd, re, dr);
  sp_matvec(sp, cm, re, mr);
  if (im) {
    sp_matvec(sp, ck, im, ki);
    sp_matvec(sp, cd, im, di);
    sp_matvec(sp, cm, im, mi);
  } else {
    memset(ki, 0, 3 * n * sizeof *ki);
  }
  double rr = 0.0, pp = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double r_re = kr[i] + lr * dr[i] - li * di[i] + l2r * mr[i] - l2i * mi[i];
    const double r_im = ki[i] + lr * di[i] + li * dr[i] + l2r * mi[i] + l2i * mr[i];
    rr += r_re * r_re + r_im * r_im;
    pp += re[i] * re[i] + (im ? im[i] * im[i] : 0.0);
  }
  const double al = cabs(lambda);
  const double scale =
      (al * al * sp->norm[3] + al * (sp->norm[1] + fabs(speed) * sp->norm[2]) + sp->norm[0]) * sqrt(pp);
  const double eta = scale > 0.0 ? sqrt(rr) / scale : (rr > 0.0 ? INFINITY : 0.0);
  return isnan(eta) ? INFINITY : eta;
}

gr_status gr__sparse_init(gr__modal_sparse_t *sp, const gr_model_t *model, gr_error_t *err) {
  memset(sp, 0, sizeof *sp);
  gr_status st = build_pattern(sp, model, err);
  if (st != GR_OK)
    gr__sparse_free(sp);
  return st;
}
