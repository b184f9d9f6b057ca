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

typedef struct {
  const gr_model_t *model;
  bool shared; /* minv, rigid, stations and dir belong to another context */
  size_t n;    /* DOF */
  size_t ns;   /* state dimension 2n */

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
void gr__modal_ctx_free(gr__modal_ctx_t *ctx);

/* Modes at one driver speed. n_low == 0: every mode, through dgeev. n_low > 0: the rigid modes,
 * the n_low lowest non-rigid ones and a few more above them (see partial_eigen), eigenvalues by
 * Hessenberg QR and eigenvectors only for those by inverse iteration: what a Campbell sweep needs.
 * Falls back to dgeev if inverse iteration does not converge. */
gr_status gr__modal_ctx_solve(gr__modal_ctx_t *ctx, double speed, size_t n_low, gr_modes_t *out,
                              gr_error_t *err);

/* Fills a non-rigid mode's numbers, energy shares, kind and whirl from its eigenvalue and shape;
 * normalises phi (largest entry 1). Uses ctx's scratch: one thread per context. */
void gr__modal_describe(gr__modal_ctx_t *ctx, double complex *phi, double complex lambda, gr_mode_t *m);

/* A context for another thread: shares src's speed-independent data (read-only), owns its own
 * workspaces. Free it with gr__modal_ctx_free as usual; src must outlive it. */
gr_status gr__modal_ctx_share(gr__modal_ctx_t *dst, const gr__modal_ctx_t *src, gr_error_t *err);

#endif
