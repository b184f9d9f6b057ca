/* Private to the modal module: a solve context that holds everything that does not depend on the
 * speed (M^-1 K, M^-1 C, M^-1 G, the rigid-body subspace) and the LAPACK workspaces, so a Campbell
 * sweep pays for the Cholesky factor, the rigid-body analysis and the allocations once. */
#ifndef GR_MODAL_INTERNAL_H
#define GR_MODAL_INTERNAL_H

#include "gearrotor/modal.h"

#include <lapacke.h>

/* A station is one node's pair of lateral DOF (x, y) or (rx, ry): the unit whose orbit is forward
 * or backward. */
typedef struct {
  size_t a, b;   /* DOF indices of the in-plane pair (x then y, or rx then ry) */
  double ma, mb; /* diagonal masses, so translations and tilts weigh in one unit (energy) */
  double sense;  /* +1 when the node's shaft spins about +z, -1 about -z */
} gr__station_t;

/* The union pattern of K, C, G, M (compressed columns) with each matrix's values on it. */
typedef struct {
  size_t n, nnz;
  int *colptr, *rowind;
  double *val[4]; /* K, C, G, M */
  double norm[4]; /* their Frobenius norms (backward errors) */
} gr__modal_sparse_t;

/* Per-thread part: the sparse LU of the shifted matrix and ARPACK's arrays. */
typedef struct {
  void *symbolic, *numeric; /* UMFPACK */
  double *pval;             /* the factored matrix's values on the pattern */
  int *wi;
  double *wd, *t1, *t2, *prod;
  size_t cap_dim, cap_ncv, cap_nev;
  double vscale; /* the state's velocity half is in units of this (rad/s) times displacement */
  double *v, *z, *workd, *workl, *workev, *resid, *dr, *di;
  int *select;
} gr__sparse_work_t;

/* What one shift-invert solve found: nu = dr + i di are eigenvalues of (A - s B)^-1 B, the columns of
 * z (dim rows) their vectors in ARPACK's layout (a pair's real and imaginary parts side by side).
 * Every state eigenvalue with |lambda - shift| < radius is among them. Points into the work arrays. */
typedef struct {
  size_t n, dim;
  double shift, radius;
  const double *dr, *di, *z;
} gr__sparse_result_t;

gr_status gr__sparse_init(gr__modal_sparse_t *sp, const gr_model_t *model, gr_error_t *err);
void gr__sparse_free(gr__modal_sparse_t *sp);
gr_status gr__sparse_work_init(gr__sparse_work_t *w, const gr__modal_sparse_t *sp, gr_error_t *err);
void gr__sparse_work_free(gr__sparse_work_t *w);
/* The null space of K relative to M (|w^2| <= rel_tol times the largest), M-orthonormal, n x n_rb. */
/* w_first: the lowest flexible undamped frequency seen (rad/s; 0 if none). */
gr_status gr__sparse_rigid(gr__modal_sparse_t *sp, gr__sparse_work_t *w, size_t max_rigid, double rel_tol,
                           size_t *n_rb, double **basis, double *w_first, gr_error_t *err);
/* The nev state eigenvalues nearest the real shift (rad/s, < 0) at one driver speed. */
gr_status gr__sparse_state_eigs(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double speed,
                                double shift, size_t nev, gr__sparse_result_t *res, gr_error_t *err);
/* Normwise backward error of (lambda, re + i im) for (lambda^2 M + lambda D + K) phi = 0 (Tisseur 2000). */
double gr__sparse_backward_error(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double speed,
                                 double complex lambda, const double *re, const double *im);
void gr__sparse_mass_times(const gr__modal_sparse_t *sp, const double complex *x, double complex *y);

typedef struct {
  const gr_model_t *model;
  bool shared;
  /* The sparse path: sp (owned unless shared) and this context's own LU and ARPACK arrays; vr then
   * holds the vectors found, ns rows by vr_cols. */
  gr__modal_sparse_t *sp;
  gr__sparse_work_t spw;
  double shift;   /* of the state problem, rad/s */
  size_t vr_cols; /* minv, rigid, stations and dir belong to another context */
  size_t n;       /* DOF */
  size_t ns;      /* state dimension 2n */

  double *minv; /* n x 3n: M^-1 K | M^-1 C | M^-1 G, column-major */
  double *A;    /* ns x ns state matrix, overwritten by LAPACK */
  double *H;    /* ns x ns: Hessenberg copy for inverse iteration */
  double *T;    /* ns x ns: copy destroyed by the QR iteration */
  double *vr;   /* ns x ns right eigenvectors */
  double *wr, *wi, *wr_copy;
  double *scale, *tau;
  double *work;
  lapack_int lwork;
  lapack_logical *select;
  lapack_int *ifail;

  double norm_k, norm_c, norm_g; /* Frobenius norms of M^-1 K, M^-1 C, M^-1 G (backward errors) */

  size_t n_rb;   /* dimension of the null space of K relative to M */
  double *rigid; /* n x n_rb M-orthonormal basis of that null space */

  gr__station_t *stations;
  size_t n_stations;
  gr_dir *dir; /* direction of every DOF */

  /* Per-call scratch, sized for every state eigenvalue. */
  size_t *order;
  double complex *mphi;
} gr__modal_ctx_t;

gr_status gr__modal_ctx_init(gr__modal_ctx_t *ctx, const gr_model_t *model, gr_error_t *err);
/* The path by size (AUTO), or forced: the tests compare both on one model. */
typedef enum { GR__MODAL_AUTO, GR__MODAL_DENSE, GR__MODAL_SPARSE } gr__modal_path;
gr_status gr__modal_ctx_init_as(gr__modal_ctx_t *ctx, const gr_model_t *model, gr__modal_path path,
                                gr_error_t *err);
gr_status gr__modal_solve_as(const gr_model_t *model, double speed, size_t n_low, double f_max_hz,
                             gr__modal_path path, gr_modes_t *out, gr_error_t *err);
void gr__modal_ctx_free(gr__modal_ctx_t *ctx);

/* Modes at one driver speed. On the sparse path (sp != NULL): the rigid modes, at least the n_low lowest
 * non-rigid ones (default GR_MODAL_SPARSE_DEFAULT_COUNT when 0), every one up to f_max_hz if that is > 0,
 * and every one up to GR_WN_RATIO times the n_low-th. Dense path: n_low == 0: every mode, through dgeev.
 * n_low > 0: the rigid modes, the n_low lowest non-rigid ones and a few more above them (see partial_eigen),
 * eigenvalues by Hessenberg QR and eigenvectors only for those by inverse iteration: what a Campbell sweep
 * needs. Falls back to dgeev if inverse iteration does not converge. */
gr_status gr__modal_ctx_solve(gr__modal_ctx_t *ctx, double speed, size_t n_low, double f_max_hz,
                              gr_modes_t *out, gr_error_t *err);
/* Modes asked of a large model without a count or frequency. */
#define GR_MODAL_SPARSE_DEFAULT_COUNT 30

/* Fills a non-rigid mode's numbers, energy shares, kind and whirl from its eigenvalue and shape;
 * normalises phi (largest entry 1). Uses ctx's scratch: one thread per context. */
void gr__modal_describe(gr__modal_ctx_t *ctx, double complex *phi, double complex lambda, gr_mode_t *m);

/* A context for another thread: shares src's speed-independent data (read-only), owns its own
 * workspaces. Free it with gr__modal_ctx_free as usual; src must outlive it. */
gr_status gr__modal_ctx_share(gr__modal_ctx_t *dst, const gr__modal_ctx_t *src, gr_error_t *err);

#endif
