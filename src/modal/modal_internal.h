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
/* Undamped modes K phi = w^2 M phi from the lowest: at least min_count, and every one up to ratio
 * times the larger of w_need (rad/s) and the min_count-th (at most max_count in all). Rigid-body modes
 * come first; *vectors (n x *count, M-orthonormal) and *w2 (ascending) are the caller's to free. */
gr_status gr__sparse_undamped(gr__modal_sparse_t *sp, gr__sparse_work_t *w, size_t min_count, double ratio,
                              double w_need, size_t max_count, size_t *count, double **vectors, double **w2,
                              gr_error_t *err);
/* b (n x k) := (K - s M)^-1 b at the small negative shift of the undamped search (the static response,
 * regular though K has rigid-body modes). */
gr_status gr__sparse_static(gr__modal_sparse_t *sp, gr__sparse_work_t *w, double *b, size_t k,
                            gr_error_t *err);
/* Peak bytes of one sparse-path solve of a model of n_dof DOF. */
double gr__sparse_solve_bytes(size_t n_dof);
/* y = sum_m coef[m] X_m x over K, C, G, M (coef in that order). */
void gr__sparse_matvec(const gr__modal_sparse_t *sp, const double coef[4], const double *x, double *y);
/* The nev state eigenvalues nearest the real shift (rad/s, < 0) at one driver speed. */
gr_status gr__sparse_state_eigs(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double speed,
                                double shift, size_t nev, gr__sparse_result_t *res, gr_error_t *err);
/* Normwise backward error of (lambda, re + i im) for (lambda^2 M + lambda D + K) phi = 0 (Tisseur 2000). */
double gr__sparse_backward_error(const gr__modal_sparse_t *sp, gr__sparse_work_t *w, double speed,
                                 double complex lambda, const double *re, const double *im);
void gr__sparse_mass_times(const gr__modal_sparse_t *sp, const double complex *x, double complex *y);

/* A model's matrices on an M-orthonormal basis of m vectors (the projected mass is the identity):
 * the rigid-body subspace, undamped modes (m_modes with it), then static corrections. */
typedef struct {
  size_t m, m_modes;
  double *K, *C, *G; /* m x m: basis^T X basis */
} gr__projected_set_t;

/* A large model projected onto its lowest undamped modes (src/modal/projected.c): what the many
 * speeds of a Campbell diagram solve instead of the full state problem. */
typedef struct {
  size_t n, n_rb;            /* the model's DOF; rigid-body modes, first in the basis */
  gr__projected_set_t fine;  /* the projection solved */
  double *basis;             /* n x fine.m, its basis: what eigenvectors expand with */
  gr__projected_set_t check; /* the same on the undamped modes to GR_PROJECTION_CHECK of the top */
  double w_top;              /* highest undamped frequency in the basis, rad/s */
  double w_reach;            /* modes are reported up to here: w_top / GR_PROJECTION_RATIO */
} gr__projection_t;

/* The basis reaches this multiple of the highest frequency wanted. */
#define GR_PROJECTION_RATIO 4.0
/* The refinement check solves again on the basis cut to this share of its top frequency. */
#define GR_PROJECTION_CHECK (2.0 / 3.0)
/* Undamped modes beyond the count asked for, so pairs at its top are whole. */
#define GR_PROJECTION_SPARE 8
/* A basis larger than this makes each speed's dense solve (2m)^3 too dear to gain on the sparse path. */
#define GR_PROJECTION_MAX_MODES 600
/* A projected pair is kept when its estimated relative eigenvalue error is at most this; a speed with
 * one beyond is solved by the sparse path. Far below any grid step or model accuracy. */
#define GR_PROJECTION_ERROR_MAX 1e-6

typedef struct {
  const gr_model_t *model;
  bool shared;
  /* When set (a Campbell diagram of a large model), speeds are solved on this projection; not owned.
   * The p* arrays are this context's workspace for it. */
  const gr__projection_t *proj;
  double *pA, *pvr, *pwr, *pwi;
  size_t p_dim;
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
  /* The last solve's eigenvalue accuracy scale (modal.c, zeta_accuracy): the 1-norm of the (balanced)
   * state matrix a dense QR worked on, or, after a shift-invert solve, its shift and the largest
   * |1 / (lambda - shift)| found. */
  double acc_norm;
  bool acc_shift_invert;
  double acc_shift, acc_theta;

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
/* PROJECTED: a large model's modes from its projection (built for this one solve, gr__projection_build),
 * a small one's by the dense path: the many-speed solves of a Campbell diagram, one speed at a time. */
typedef enum { GR__MODAL_AUTO, GR__MODAL_DENSE, GR__MODAL_SPARSE, GR__MODAL_PROJECTED } gr__modal_path;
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

/* The projection of ctx's model (sparse path) for modes up to the larger of w_need (rad/s) and the
 * n_low-th flexible undamped one, GR_PROJECTION_RATIO beyond. Free with gr__projection_free. */
gr_status gr__projection_build(gr__modal_ctx_t *ctx, size_t n_low, double w_need, gr__projection_t *p,
                               gr_error_t *err);
void gr__projection_free(gr__projection_t *p);
/* Fills a non-rigid mode's numbers, energy shares, kind and whirl from its eigenvalue and shape;
 * normalises phi (largest entry 1). Uses ctx's scratch: one thread per context. */
/* A degenerate pair's two shapes rotated into the most backward (p0) and most forward (p1) combinations,
 * as gr_modal_solve does for its modes (the undamped critical-speed map's roots without gyroscopics). */
void gr__modal_split_pair(const gr__modal_ctx_t *ctx, double complex *p0, double complex *p1);
/* The mass-weighted share of a shape's orbits that whirls forward, in [0, 1]: what a synchronous (forward)
 * force such as unbalance can reach. 0 for a circular backward mode, about 1/2 for a planar one. */
double gr__modal_forward_fraction(const gr__modal_ctx_t *ctx, const double complex *phi);
void gr__modal_describe(gr__modal_ctx_t *ctx, double complex *phi, double complex lambda, gr_mode_t *m);

/* A context for another thread: shares src's speed-independent data (read-only), owns its own
 * workspaces. Free it with gr__modal_ctx_free as usual; src must outlive it. */
gr_status gr__modal_ctx_share(gr__modal_ctx_t *dst, const gr__modal_ctx_t *src, gr_error_t *err);

#endif
