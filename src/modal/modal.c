/* Complex modes of  M X'' + (C + Omega G) X' + K X = 0  through the first-order form
 *   x = [X; X'],  x' = A x,  A = [[0, I], [-M^-1 K, -M^-1 (C + Omega G)]].
 *
 * Decisions:
 * - Rigid-body count: eigenvalues w^2 of K phi = w^2 M phi (dsygvd) with |w^2| <= 1e-10 max|w^2|.
 *   The relative floor sits far above the rounding level of dsygvd (~1e-16 max|w^2| times a modest
 *   growth factor) and far below any real mode: with a 1e6 rad/s top mode (fine axial elements) it
 *   is 10 rad/s, below any flexible mode a gear rotor has. A relative rule also covers K == 0.
 * - Those 2 n_rb state eigenvalues of smallest |lambda| are the rigid-body ones (0 and -alpha with
 *   Rayleigh alpha M, or a near-zero Jordan pair without damping); they are dropped and replaced by
 *   n_rb rigid modes whose shapes are the M-orthonormal null-space vectors (real and clean, where
 *   the state-space vectors of a Jordan pair are ill-conditioned).
 * - Whirl: see classify_whirl; degenerate pairs are first rotated within their eigenspace into the
 *   most forward and most backward combinations (split_degenerate_pair).
 */
#include "modal_internal.h"

#include <cblas.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GR_TWO_PI 6.283185307179586476925286766559

/* glibc defines C11's CMPLX only for GCC >= 4.7, which clang (claiming GCC 4.2) is not. */
#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

/* Kinetic-energy share that makes a mode lateral, axial or torsional rather than coupled. */
#define GR_KIND_SHARE_MIN 0.8
/* Null space of K relative to M: |w^2| <= this times the largest |w^2| (see the top comment). */
#define GR_RIGID_REL_TOL 1e-10
/* Below this lateral share a mode has no meaningful orbit. */
#define GR_WHIRL_LATERAL_MIN 0.05
/* A station votes on the whirl only if its mass-weighted squared amplitude is at least this
 * fraction of the largest station's (amplitude ~3 % of the largest), so rounding noise on nodes
 * that hardly move cannot make a mode mixed. */
#define GR_WHIRL_STATION_MIN 1e-3
/* (r+^2 - r-^2) / (r+^2 + r-^2) within this of 0 is a planar orbit (minor/major axis < 5e-4):
 * it votes for neither direction. */
#define GR_WHIRL_PLANAR_TOL 1e-3
/* Two complex eigenvalues this close (relative) span one eigenspace. */
#define GR_DEGENERATE_TOL 1e-8
/* Largest accepted backward error of a computed eigenpair (see backward_error). Measured: at most
 * 4e-15 over 0-8000 rpm on every example study, 5e-13 on the hand-built test models. A wrong
 * eigenvalue gives about |lambda_wrong^2 - lambda_true^2| / (|lambda|^2 + ||M^-1 K||), 7e-2 in the
 * case that prompted the check: under valgrind, which emulates x87 at 64-bit precision, OpenBLAS's
 * x87 dnrm2 kernel underflows on entries below ~1e-154, so dhseqr on the balanced state matrix of
 * the gyroscopic disk returned 1023.87 rad/s instead of 739.28 at 487.5 rad/s (and dhsein failed to
 * converge there). The unbalanced retry is exact. */
#define GR_BACKWARD_ERROR_MAX 1e-9
/* The backward error assumed for the damping-ratio accuracy (zeta_accuracy): 64 machine epsilons,
 * 1.4e-14, above the largest measured above (4e-15 on every example study) with room for larger
 * models; far below GR_BACKWARD_ERROR_MAX, which only catches faulty arithmetic. */
#define GR_ZETA_ETA (64.0 * DBL_EPSILON)
/* Partial solves (Campbell): candidates beyond the n_low lowest non-rigid modes. */
#define GR_EXTRA_MODES 4
/* Damping ratio from which a root counts as overdamped (see sparse_eigen). */
#define GR_SPARSE_OVERDAMPED_ZETA 0.9
/* The most eigenvalues a request grows to for a frequency reach (see sparse_eigen). */
#define GR_SPARSE_NEV_MAX 240
#define GR_WN_RATIO       1.5

const char *gr_whirl_name(gr_whirl whirl) {
  static const char *const names[] = {[GR_WHIRL_FORWARD] = "forward",
                                      [GR_WHIRL_BACKWARD] = "backward",
                                      [GR_WHIRL_MIXED] = "mixed",
                                      [GR_WHIRL_NONE] = "none"};
  return GR_ENUM_NAME(names, whirl, "unknown");
}

const char *gr_mode_kind_name(gr_mode_kind k) {
  static const char *const names[] = {[GR_KIND_LATERAL] = "lateral",
                                      [GR_KIND_TORSIONAL] = "torsional",
                                      [GR_KIND_AXIAL] = "axial",
                                      [GR_KIND_COUPLED] = "coupled",
                                      [GR_KIND_RIGID] = "rigid"};
  return GR_ENUM_NAME(names, k, "unknown");
}

static double rpm(double speed) {
  return speed * 60.0 / GR_TWO_PI;
}

void gr__modal_ctx_free(gr__modal_ctx_t *ctx) {
  if (!ctx)
    return;
  if (!ctx->shared) {
    GR_FREE_ALL(ctx->minv, ctx->rigid, ctx->stations, ctx->dir);
    if (ctx->sp) {
      gr__sparse_free(ctx->sp);
      free(ctx->sp);
    }
  }
  gr__sparse_work_free(&ctx->spw);
  GR_FREE_ALL(ctx->A, ctx->H, ctx->T, ctx->vr, ctx->wr, ctx->wi, ctx->wr_copy, ctx->scale, ctx->tau,
              ctx->work, ctx->select, ctx->ifail, ctx->order, ctx->mphi, ctx->pA, ctx->pvr, ctx->pwr,
              ctx->pwi);
  memset(ctx, 0, sizeof *ctx);
}

static gr_dir dof_dir(const gr_model_t *model, size_t i) {
  return model->dofs ? model->dofs[i].dir : (gr_dir)(i % GR_DOF_PER_NODE);
}

static size_t dof_node(const gr_model_t *model, size_t i) {
  return model->dofs ? model->dofs[i].node : i / GR_DOF_PER_NODE;
}

static double node_sense(const gr_model_t *model, size_t node) {
  if (!model->nodes || !model->spin_ratio || node >= model->n_nodes)
    return 1.0;
  size_t shaft = model->nodes[node].shaft;
  if (shaft >= model->n_shafts)
    return 1.0;
  return model->spin_ratio[shaft] < 0.0 ? -1.0 : 1.0;
}

static gr_status build_stations(gr__modal_ctx_t *ctx, gr_error_t *err) {
  const gr_model_t *model = ctx->model;
  size_t n = ctx->n, n_nodes = 0;
  for (size_t i = 0; i < n; i++) {
    size_t node = dof_node(model, i);
    if (node + 1 > n_nodes)
      n_nodes = node + 1;
  }
  size_t *map = gr_calloc(n_nodes * GR_DOF_PER_NODE, sizeof *map, err);
  ctx->stations = gr_calloc(2 * n_nodes, sizeof *ctx->stations, err);
  if (!map || !ctx->stations) {
    free(map);
    return GR_E_NOMEM;
  }
  for (size_t k = 0; k < n_nodes * GR_DOF_PER_NODE; k++)
    map[k] = SIZE_MAX;
  for (size_t i = 0; i < n; i++) {
    gr_dir d = dof_dir(model, i);
    if ((int)d >= 0 && (int)d < GR_DOF_PER_NODE)
      map[dof_node(model, i) * GR_DOF_PER_NODE + (size_t)d] = i;
  }
  const gr_dir pairs[2][2] = {{GR_DIR_X, GR_DIR_Y}, {GR_DIR_RX, GR_DIR_RY}};
  for (size_t node = 0; node < n_nodes; node++) {
    for (int p = 0; p < 2; p++) {
      size_t a = map[node * GR_DOF_PER_NODE + pairs[p][0]], b = map[node * GR_DOF_PER_NODE + pairs[p][1]];
      if (a == SIZE_MAX || b == SIZE_MAX)
        continue;
      gr__station_t *s = &ctx->stations[ctx->n_stations++];
      s->a = a;
      s->b = b;
      s->ma = model->M[a + a * n];
      s->mb = model->M[b + b * n];
      s->sense = node_sense(model, node);
    }
  }
  free(map);
  return GR_OK;
}

static gr_status rigid_subspace(gr__modal_ctx_t *ctx, gr_error_t *err) {
  const gr_model_t *model = ctx->model;
  size_t n = ctx->n;
  lapack_int ln = (lapack_int)n;
  double *k = gr_calloc(n * n, sizeof *k, err), *m = gr_calloc(n * n, sizeof *m, err);
  double *w = gr_calloc(n, sizeof *w, err);
  gr_status st = GR_OK;
  double *work = NULL;
  lapack_int *iwork = NULL;
  if (!k || !m || !w) {
    st = GR_E_NOMEM;
    goto done;
  }
  memcpy(k, model->K, n * n * sizeof *k);
  memcpy(m, model->M, n * n * sizeof *m);
  double qwork = 0.0;
  lapack_int qiwork = 0;
  lapack_int info =
      LAPACKE_dsygvd_work(LAPACK_COL_MAJOR, 1, 'V', 'L', ln, k, ln, m, ln, w, &qwork, -1, &qiwork, -1);
  if (info == 0) {
    lapack_int lwork = (lapack_int)qwork + 1;
    work = gr_calloc((size_t)lwork, sizeof *work, err);
    iwork = gr_calloc((size_t)qiwork, sizeof *iwork, err);
    if (!work || !iwork) {
      st = GR_E_NOMEM;
      goto done;
    }
    info =
        LAPACKE_dsygvd_work(LAPACK_COL_MAJOR, 1, 'V', 'L', ln, k, ln, m, ln, w, work, lwork, iwork, qiwork);
  }
  if (info != 0) {
    st = gr_error_add(err, GR_E_NUMERIC,
                      "modal: the undamped eigenproblem K phi = w^2 M phi failed (LAPACK dsygvd info %d)",
                      (int)info);
    goto done;
  }
  double wmax = 0.0;
  for (size_t i = 0; i < n; i++)
    wmax = fmax(wmax, fabs(w[i]));
  double tol = GR_RIGID_REL_TOL * wmax;
  /* w is ascending, so the |w^2| <= tol set is one contiguous run. */
  size_t first = n, count = 0;
  for (size_t i = 0; i < n; i++) {
    if (fabs(w[i]) <= tol) {
      if (first == n)
        first = i;
      count++;
    }
  }
  /* A rigid body has 6 rigid-body modes, so a model of k shafts has at most 6 k: more means the relative
   * floor sits above real modes, because the largest eigenvalue is decades beyond the physics (a
   * stiffness of 1e300 N/m once gave 59 "rigid-body modes" of 60 DOF). */
  const size_t shafts = model->n_shafts; /* 0: a hand-made model, which may be all rigid (K = 0) */
  if (shafts > 0 && count > GR_DOF_PER_NODE * shafts) {
    st =
        gr_error_add(err, GR_E_NUMERIC,
                     "modal: %zu of %zu DOF come out as rigid-body modes (w^2 <= %.0e of the largest, %.3g "
                     "rad^2/s^2), more than %zu shaft(s) can have: the stiffness and mass matrices span more "
                     "decades than the eigenvalue solver resolves; a stiffness or mass of the study is "
                     "implausible",
                     count, n, GR_RIGID_REL_TOL, wmax, shafts);
    goto done;
  }
  ctx->n_rb = count;
  if (count > 0) {
    ctx->rigid = gr_calloc(n * count, sizeof *ctx->rigid, err);
    if (!ctx->rigid) {
      st = GR_E_NOMEM;
      goto done;
    }
    memcpy(ctx->rigid, k + first * n, n * count * sizeof *k);
  }
done:
  GR_FREE_ALL(k, m, w, work, iwork);
  return st;
}

static lapack_int query(lapack_int info, double q) {
  return info == 0 ? (lapack_int)q + 1 : 1;
}

static lapack_int lmax(lapack_int a, lapack_int b) {
  return a > b ? a : b;
}

/* The speed-dependent part: state matrix, eigenvectors and LAPACK workspaces. */
static gr_status alloc_workspace(gr__modal_ctx_t *ctx, gr_error_t *err) {
  size_t n = ctx->n, ns = ctx->ns;
  lapack_int lns = (lapack_int)ns;
  ctx->A = gr_calloc(ns * ns, sizeof(double), err);
  ctx->H = gr_calloc(ns * ns, sizeof(double), err);
  ctx->T = gr_calloc(ns * ns, sizeof(double), err);
  ctx->vr = gr_calloc(ns * ns, sizeof(double), err);
  ctx->wr = gr_calloc(ns, sizeof(double), err);
  ctx->wi = gr_calloc(ns, sizeof(double), err);
  ctx->wr_copy = gr_calloc(ns, sizeof(double), err);
  ctx->scale = gr_calloc(ns, sizeof(double), err);
  ctx->tau = gr_calloc(ns, sizeof(double), err);
  ctx->select = gr_calloc(ns, sizeof(lapack_logical), err);
  ctx->ifail = gr_calloc(ns, sizeof(lapack_int), err);
  ctx->order = gr_calloc(ns, sizeof(size_t), err);
  ctx->mphi = gr_calloc(n, sizeof(double complex), err);
  if (!ctx->A || !ctx->H || !ctx->T || !ctx->vr || !ctx->wr || !ctx->wi || !ctx->wr_copy || !ctx->scale ||
      !ctx->tau || !ctx->select || !ctx->ifail || !ctx->order || !ctx->mphi)
    return GR_E_NOMEM;
  /* One workspace, sized for the largest of the routines both paths call (dhsein: (ns + 2) ns). */
  double q = 0.0;
  lapack_int lwork = (lns + 2) * lns;
  lwork = lmax(lwork, query(LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', lns, ctx->A, lns, ctx->wr, ctx->wi,
                                               NULL, 1, ctx->vr, lns, &q, -1),
                            q));
  double abnrm = 0.0;
  lapack_int ilo = 1, ihi = lns;
  lwork =
      lmax(lwork, query(LAPACKE_dgeevx_work(LAPACK_COL_MAJOR, 'B', 'N', 'V', 'N', lns, ctx->A, lns, ctx->wr,
                                            ctx->wi, NULL, 1, ctx->vr, lns, &ilo, &ihi, ctx->scale, &abnrm,
                                            ctx->wr_copy, ctx->tau, &q, -1, ctx->ifail),
                        q));
  lwork = lmax(lwork,
               query(LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, lns, 1, lns, ctx->A, lns, ctx->tau, &q, -1), q));
  lwork = lmax(lwork, query(LAPACKE_dhseqr_work(LAPACK_COL_MAJOR, 'E', 'N', lns, 1, lns, ctx->T, lns, ctx->wr,
                                                ctx->wi, NULL, 1, &q, -1),
                            q));
  lwork = lmax(lwork, query(LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'L', 'N', lns, lns, 1, lns, ctx->A, lns,
                                                ctx->tau, ctx->vr, lns, &q, -1),
                            q));
  ctx->lwork = lwork;
  ctx->work = gr_calloc((size_t)lwork, sizeof(double), err);
  return ctx->work ? GR_OK : GR_E_NOMEM;
}

/* The speed-independent part of the sparse path: the matrices' pattern, the rigid-body subspace, the
 * stations; no n x n work. */
static gr_status sparse_init(gr__modal_ctx_t *ctx, gr_error_t *err) {
  const gr_model_t *model = ctx->model;
  size_t n = ctx->n;
  gr_status st = GR_OK;
  ctx->dir = gr_calloc(n, sizeof(gr_dir), err);
  ctx->sp = gr_calloc(1, sizeof *ctx->sp, err);
  ctx->mphi = gr_calloc(n, sizeof(double complex), err);
  if (!ctx->dir || !ctx->sp || !ctx->mphi) {
    st = GR_E_NOMEM;
    goto fail;
  }
  for (size_t i = 0; i < n; i++)
    ctx->dir[i] = dof_dir(model, i);
  if ((st = gr__sparse_init(ctx->sp, model, err)) != GR_OK ||
      (st = gr__sparse_work_init(&ctx->spw, ctx->sp, err)) != GR_OK)
    goto fail;
  const size_t max_rigid = GR_DOF_PER_NODE * model->n_shafts;
  double w_first = 0.0;
  if ((st = gr__sparse_rigid(ctx->sp, &ctx->spw, max_rigid, GR_RIGID_REL_TOL, &ctx->n_rb, &ctx->rigid,
                             &w_first, err)) != GR_OK)
    goto fail;
  ctx->shift = w_first > 0.0 ? -0.5 * w_first : -1.0;
  if (ctx->n_rb > max_rigid) {
    st =
        gr_error_add(err, GR_E_NUMERIC,
                     "modal: %zu of %zu DOF come out as rigid-body modes, more than %zu shaft(s) can have: a "
                     "stiffness or mass of the study is implausible",
                     ctx->n_rb, n, model->n_shafts);
    goto fail;
  }
  if ((st = build_stations(ctx, err)) != GR_OK)
    goto fail;
  return GR_OK;
fail:
  gr__modal_ctx_free(ctx);
  return st;
}

gr_status gr__modal_ctx_init(gr__modal_ctx_t *ctx, const gr_model_t *model, gr_error_t *err) {
  return gr__modal_ctx_init_as(ctx, model, GR__MODAL_AUTO, err);
}

gr_status gr__modal_ctx_init_as(gr__modal_ctx_t *ctx, const gr_model_t *model, gr__modal_path path,
                                gr_error_t *err) {
  memset(ctx, 0, sizeof *ctx);
  if (!model || model->n_dof == 0 || !model->M || !model->K)
    return gr_error_add(err, GR_E_INPUT, "modal: the model has no DOF or no mass or stiffness matrix");
  size_t n = model->n_dof;
  if (n > 20000) /* keeps (ns + 2) ns inside a 32-bit lapack_int */
    return gr_error_add(err, GR_E_INPUT, "modal: %zu DOF is too many for a dense eigenproblem", n);
  ctx->model = model;
  ctx->n = n;
  ctx->ns = 2 * n;
  /* A hand-made model (no shafts) may be all rigid, which only the dense path's full solve resolves. */
  if (path == GR__MODAL_SPARSE ||
      (path == GR__MODAL_AUTO && n >= GR_MODAL_SPARSE_MIN_DOF && model->n_shafts > 0))
    return sparse_init(ctx, err);
  lapack_int ln = (lapack_int)n;

  ctx->minv = gr_calloc(3 * n * n, sizeof(double), err);
  ctx->dir = gr_calloc(n, sizeof(gr_dir), err);
  double *chol = gr_calloc(n * n, sizeof(double), err);
  gr_status st = GR_OK;
  if (!ctx->minv || !ctx->dir || !chol) {
    st = GR_E_NOMEM;
    goto fail;
  }
  for (size_t i = 0; i < n; i++)
    ctx->dir[i] = dof_dir(model, i);

  /* One Cholesky factor serves M^-1 K, M^-1 C and M^-1 G; they do not depend on the speed, so a
   * Campbell sweep only rescales the last block. */
  memcpy(chol, model->M, n * n * sizeof(double));
  lapack_int info = LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', ln, chol, ln);
  if (info != 0) {
    st = gr_error_add(err, GR_E_NUMERIC,
                      "modal: the mass matrix is not positive definite (LAPACK dpotrf info %d: leading minor "
                      "%d)",
                      (int)info, (int)info);
    goto fail;
  }
  memcpy(ctx->minv, model->K, n * n * sizeof(double));
  if (model->C)
    memcpy(ctx->minv + n * n, model->C, n * n * sizeof(double));
  if (model->G)
    memcpy(ctx->minv + 2 * n * n, model->G, n * n * sizeof(double));
  info = LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'L', ln, 3 * ln, chol, ln, ctx->minv, ln);
  if (info != 0) {
    st = gr_error_add(err, GR_E_NUMERIC, "modal: solving with the mass matrix failed (LAPACK dpotrs info %d)",
                      (int)info);
    goto fail;
  }
  free(chol);
  chol = NULL;
  double *norms[3] = {&ctx->norm_k, &ctx->norm_c, &ctx->norm_g};
  for (size_t b = 0; b < 3; b++) {
    double sum = 0.0;
    for (size_t i = 0; i < n * n; i++)
      sum += ctx->minv[b * n * n + i] * ctx->minv[b * n * n + i];
    *norms[b] = sqrt(sum);
  }

  st = rigid_subspace(ctx, err);
  if (st == GR_OK)
    st = build_stations(ctx, err);
  if (st == GR_OK)
    st = alloc_workspace(ctx, err);
  if (st != GR_OK)
    goto fail;
  return GR_OK;
fail:
  free(chol);
  gr__modal_ctx_free(ctx);
  return st;
}

gr_status gr__modal_ctx_share(gr__modal_ctx_t *dst, const gr__modal_ctx_t *src, gr_error_t *err) {
  memset(dst, 0, sizeof *dst);
  dst->model = src->model;
  dst->shared = true;
  dst->n = src->n;
  dst->ns = src->ns;
  dst->minv = src->minv;
  dst->norm_k = src->norm_k;
  dst->norm_c = src->norm_c;
  dst->norm_g = src->norm_g;
  dst->n_rb = src->n_rb;
  dst->rigid = src->rigid;
  dst->stations = src->stations;
  dst->n_stations = src->n_stations;
  dst->dir = src->dir;
  dst->sp = src->sp;
  dst->shift = src->shift;
  gr_status st = GR_OK;
  if (src->sp) {
    st = gr__sparse_work_init(&dst->spw, src->sp, err);
    if (st == GR_OK && !(dst->mphi = gr_calloc(dst->n, sizeof(double complex), err)))
      st = GR_E_NOMEM;
  } else {
    st = alloc_workspace(dst, err);
  }
  if (st != GR_OK)
    gr__modal_ctx_free(dst);
  return st;
}

static void build_state(gr__modal_ctx_t *ctx, double speed) {
  size_t n = ctx->n, ns = ctx->ns;
  double *A = ctx->A;
  const double *mk = ctx->minv, *mc = ctx->minv + n * n, *mg = ctx->minv + 2 * n * n;
  memset(A, 0, ns * ns * sizeof *A);
  for (size_t j = 0; j < n; j++) {
    A[j + (n + j) * ns] = 1.0;
    double *lower_left = A + n + j * ns, *lower_right = A + n + (n + j) * ns;
    for (size_t i = 0; i < n; i++) {
      lower_left[i] = -mk[i + j * n];
      lower_right[i] = -(mc[i + j * n] + speed * mg[i + j * n]);
    }
  }
}

/* One eigenvalue (of a conjugate pair: the one with Im > 0) and where its vector is. */
typedef struct {
  double complex lambda;
  double wn;
  size_t j;        /* index in wr/wi */
  size_t col;      /* first column in vr */
  bool complex_;   /* vector in columns col (real part) and col + 1 (imaginary part) */
  size_t n_states; /* 1 for a real eigenvalue, 2 for a pair */
} cand_t;

static int cmp_cand(const void *pa, const void *pb) {
  const cand_t *a = pa, *b = pb;
  if (a->wn != b->wn)
    return a->wn < b->wn ? -1 : 1;
  if (cimag(a->lambda) != cimag(b->lambda))
    return cimag(a->lambda) < cimag(b->lambda) ? -1 : 1;
  if (creal(a->lambda) != creal(b->lambda))
    return creal(a->lambda) > creal(b->lambda) ? -1 : 1;
  return a->j < b->j ? -1 : (a->j > b->j);
}

/* Candidates sorted by |lambda|, then the 2 n_rb state eigenvalues nearest zero dropped. Returns
 * the index of the first non-rigid candidate. A conjugate pair straddling the boundary is dropped
 * whole: half a pair cannot be a mode. */
static size_t gather(const gr__modal_ctx_t *ctx, cand_t *cand, size_t *n_cand) {
  size_t m = 0;
  for (size_t j = 0; j < ctx->ns; j++) {
    if (ctx->wi[j] < 0.0)
      continue;
    cand_t *c = &cand[m++];
    c->lambda = CMPLX(ctx->wr[j], ctx->wi[j]);
    c->wn = cabs(c->lambda);
    c->j = j;
    c->col = j;
    c->complex_ = ctx->wi[j] > 0.0;
    c->n_states = c->complex_ ? 2 : 1;
  }
  qsort(cand, m, sizeof *cand, cmp_cand);
  size_t removed = 0, k = 0;
  while (removed < 2 * ctx->n_rb && k < m)
    removed += cand[k++].n_states;
  *n_cand = m;
  return k;
}

static void mass_times(const gr__modal_ctx_t *ctx, const double complex *phi, double complex *out) {
  if (ctx->sp) {
    gr__sparse_mass_times(ctx->sp, phi, out);
    return;
  }
  size_t n = ctx->n;
  const double *M = ctx->model->M;
  for (size_t i = 0; i < n; i++)
    out[i] = 0.0;
  for (size_t j = 0; j < n; j++) {
    double complex pj = phi[j];
    if (pj == 0.0)
      continue;
    const double *col = M + j * n;
    for (size_t i = 0; i < n; i++)
      out[i] += col[i] * pj;
  }
}

static void normalise(double complex *phi, size_t n) {
  size_t imax = 0;
  double amax = -1.0;
  for (size_t i = 0; i < n; i++) {
    double a = cabs(phi[i]);
    if (a > amax) {
      amax = a;
      imax = i;
    }
  }
  if (!(amax > 0.0))
    return;
  double complex s = phi[imax];
  for (size_t i = 0; i < n; i++)
    phi[i] /= s;
  phi[imax] = 1.0; /* exactly, not (s / s) rounded */
}

static void energy_shares(gr__modal_ctx_t *ctx, const double complex *phi, gr_mode_t *mode) {
  mass_times(ctx, phi, ctx->mphi);
  double lat = 0.0, ax = 0.0, tor = 0.0;
  for (size_t i = 0; i < ctx->n; i++) {
    double e = creal(conj(phi[i]) * ctx->mphi[i]);
    switch (ctx->dir[i]) {
    case GR_DIR_Z:
      ax += e;
      break;
    case GR_DIR_RZ:
      tor += e;
      break;
    default:
      lat += e;
      break;
    }
  }
  /* Consistent mass couples DOF within a group only, so group sums are >= 0 up to rounding. */
  lat = fmax(lat, 0.0);
  ax = fmax(ax, 0.0);
  tor = fmax(tor, 0.0);
  double total = lat + ax + tor;
  if (total > 0.0) {
    mode->share_lateral = lat / total;
    mode->share_axial = ax / total;
    mode->share_torsional = tor / total;
  }
  if (mode->share_lateral >= GR_KIND_SHARE_MIN)
    mode->kind = GR_KIND_LATERAL;
  else if (mode->share_axial >= GR_KIND_SHARE_MIN)
    mode->kind = GR_KIND_AXIAL;
  else if (mode->share_torsional >= GR_KIND_SHARE_MIN)
    mode->kind = GR_KIND_TORSIONAL;
  else
    mode->kind = GR_KIND_COUPLED;
}

/* Squared forward and backward orbit radii (times 4) of a station, in the frame of its shaft's own
 * spin. With x = Re(ux e^{iwt}), x + iy = (ux + i uy)/2 e^{iwt} + conj(ux - i uy)/2 e^{-iwt}; tilts
 * (rx, ry) rotate with the slope (ry, -rx), so the same formula applies. */
static void station_radii(const gr__station_t *s, const double complex *phi, double *fw, double *bw) {
  double complex a = phi[s->a], b = phi[s->b];
  double p = creal(a + I * b) * creal(a + I * b) + cimag(a + I * b) * cimag(a + I * b);
  double m = creal(a - I * b) * creal(a - I * b) + cimag(a - I * b) * cimag(a - I * b);
  if (s->sense < 0.0) {
    *fw = m;
    *bw = p;
  } else {
    *fw = p;
    *bw = m;
  }
}

static double station_weight(const gr__station_t *s, const double complex *phi) {
  double a = cabs(phi[s->a]), b = cabs(phi[s->b]);
  return s->ma * a * a + s->mb * b * b;
}

double gr__modal_forward_fraction(const gr__modal_ctx_t *ctx, const double complex *phi) {
  double fw = 0.0, total = 0.0;
  for (size_t s = 0; s < ctx->n_stations; s++) {
    double f, b;
    station_radii(&ctx->stations[s], phi, &f, &b);
    fw += ctx->stations[s].ma * f;
    total += ctx->stations[s].ma * (f + b);
  }
  return total > 0.0 ? fw / total : 0.0;
}

/* FORWARD when every significant station whirls forward, BACKWARD when every one whirls backward,
 * MIXED when both occur, NONE when the lateral share is negligible or every significant orbit is
 * planar (a degenerate pair that could not be split). */
static gr_whirl classify_whirl(const gr__modal_ctx_t *ctx, const double complex *phi, double share_lateral) {
  if (share_lateral < GR_WHIRL_LATERAL_MIN || ctx->n_stations == 0)
    return GR_WHIRL_NONE;
  double wmax = 0.0;
  for (size_t s = 0; s < ctx->n_stations; s++)
    wmax = fmax(wmax, station_weight(&ctx->stations[s], phi));
  if (!(wmax > 0.0))
    return GR_WHIRL_NONE;
  bool fwd = false, bwd = false;
  for (size_t s = 0; s < ctx->n_stations; s++) {
    const gr__station_t *st = &ctx->stations[s];
    if (station_weight(st, phi) < GR_WHIRL_STATION_MIN * wmax)
      continue;
    double f, b;
    station_radii(st, phi, &f, &b);
    if (!(f + b > 0.0))
      continue;
    double d = (f - b) / (f + b);
    if (d > GR_WHIRL_PLANAR_TOL)
      fwd = true;
    else if (d < -GR_WHIRL_PLANAR_TOL)
      bwd = true;
  }
  if (fwd && bwd)
    return GR_WHIRL_MIXED;
  if (fwd)
    return GR_WHIRL_FORWARD;
  if (bwd)
    return GR_WHIRL_BACKWARD;
  return GR_WHIRL_NONE;
}

/* At a speed where a pair is degenerate (isotropic supports at rest) LAPACK returns an arbitrary
 * basis of the 2-D eigenspace, often two planar orbits. Any basis is correct, so pick the one that
 * separates the whirl directions: the extremes of the forward fraction F(v) / (F(v) + B(v)), a
 * 2x2 generalised Hermitian eigenproblem. The forward-most combination goes to the higher
 * frequency, as in the limit of a small positive speed for spin about +z. This also keeps MAC
 * tracking out of a speed-0 start well defined. */
static void split_degenerate_pair(const gr__modal_ctx_t *ctx, double complex *p0, double complex *p1) {
  double complex F[2][2] = {{0}}, S[2][2] = {{0}};
  const double complex *v[2] = {p0, p1};
  for (size_t s = 0; s < ctx->n_stations; s++) {
    const gr__station_t *st = &ctx->stations[s];
    double w = 0.5 * (st->ma + st->mb);
    double complex f[2], b[2];
    for (int k = 0; k < 2; k++) {
      double complex a = v[k][st->a], c = v[k][st->b];
      f[k] = st->sense < 0.0 ? a - I * c : a + I * c;
      b[k] = st->sense < 0.0 ? a + I * c : a - I * c;
    }
    for (int r = 0; r < 2; r++)
      for (int c = 0; c < 2; c++) {
        F[r][c] += w * conj(f[r]) * f[c];
        S[r][c] += w * (conj(f[r]) * f[c] + conj(b[r]) * b[c]);
      }
  }
  double complex detS = S[0][0] * S[1][1] - S[0][1] * S[1][0];
  double trS = creal(S[0][0] + S[1][1]);
  if (!(trS > 0.0) || cabs(detS) <= 1e-12 * trS * trS)
    return; /* no lateral content, or the two vectors are (nearly) parallel */
  /* X = S^-1 F */
  double complex X[2][2];
  X[0][0] = (S[1][1] * F[0][0] - S[0][1] * F[1][0]) / detS;
  X[0][1] = (S[1][1] * F[0][1] - S[0][1] * F[1][1]) / detS;
  X[1][0] = (-S[1][0] * F[0][0] + S[0][0] * F[1][0]) / detS;
  X[1][1] = (-S[1][0] * F[0][1] + S[0][0] * F[1][1]) / detS;
  double complex tr = X[0][0] + X[1][1], det = X[0][0] * X[1][1] - X[0][1] * X[1][0];
  double complex disc = csqrt(tr * tr / 4.0 - det);
  double complex mu[2] = {tr / 2.0 - disc, tr / 2.0 + disc};
  if (cabs(mu[1] - mu[0]) < 1e-6)
    return; /* every combination whirls alike: nothing to separate */
  if (creal(mu[0]) > creal(mu[1])) {
    double complex t = mu[0];
    mu[0] = mu[1];
    mu[1] = t;
  }
  double complex c[2][2];
  for (int k = 0; k < 2; k++) {
    double complex u0 = X[0][1], u1 = mu[k] - X[0][0];
    double complex w0 = mu[k] - X[1][1], w1 = X[1][0];
    if (cabs(u0) + cabs(u1) >= cabs(w0) + cabs(w1)) {
      c[k][0] = u0;
      c[k][1] = u1;
    } else {
      c[k][0] = w0;
      c[k][1] = w1;
    }
  }
  for (size_t i = 0; i < ctx->n; i++) {
    double complex a = p0[i], b = p1[i];
    p0[i] = c[0][0] * a + c[0][1] * b; /* backward-most: the lower frequency */
    p1[i] = c[1][0] * a + c[1][1] * b;
  }
}

/* Accuracy of a computed damping ratio (gr_mode_t.zeta_accuracy; docs/model.md, "Damping ratios and
 * their accuracy"). The eigenvalues come from backward-stable solvers: a dense QR (dhseqr, dgeevx,
 * dgeev) returns the exact eigenvalues of A + E with ||E|| ~ eps ||A|| for the (balanced) state matrix A
 * it works on, so, for an eigenvalue of condition number 1/s, |d lambda| <= eps ||A|| / s (LAPACK
 * Users' Guide, 4.8: the bound EERRBD = EPSMCH ABNRM / RCONDE). Shift-invert Arnoldi finds the
 * eigenvalues theta = 1 / (lambda - sigma) of (A - sigma I)^-1 to about eps ||(A - sigma I)^-1||, which
 * is at least theta_max = the largest |theta| found, so |d lambda| = |d theta| / |theta|^2 ~
 * eps theta_max |lambda - sigma|^2. The condition numbers are not computed (that needs the left
 * eigenvectors, doubling the cost); s = 1 is assumed and GR_ZETA_ETA = 64 eps stands in for eps, as
 * margin for it and for the solvers' growth factors. zeta = -Re(lambda) / |lambda| then moves by at
 * most |d lambda| / |lambda|:
 *   dense and projected paths:  zeta_accuracy = 64 eps ||A||_1 / |lambda|,
 *   sparse path:                zeta_accuracy = 64 eps theta_max |lambda - sigma|^2 / |lambda|.
 * The projected path takes the norm of its unbalanced projected state matrix (dgeev balances inside;
 * the balanced norm is smaller, so this is the larger bound), and its projection error
 * (gr_modes_t.error_bound) is reported apart, not folded in. Observed on friswell-5.9.1 (undamped, at
 * 4000 rpm): a round-off |zeta| of 2.4e-13 at most, where this bound is 1.3e-11. */
static double zeta_accuracy(const gr__modal_ctx_t *ctx, double complex lambda) {
  const double al = cabs(lambda);
  if (!(al > 0.0))
    return 0.0;
  if (ctx->acc_shift_invert) {
    const double d = cabs(lambda - ctx->acc_shift);
    return GR_ZETA_ETA * ctx->acc_theta * d * d / al;
  }
  return GR_ZETA_ETA * ctx->acc_norm / al;
}

/* m->zeta_accuracy is set before: a |zeta| within it is reported as exactly 0. */
static void fill_mode_numbers(gr_mode_t *m, double complex lambda) {
  m->lambda = lambda;
  m->wn_rad_s = cabs(lambda);
  m->wd_rad_s = fabs(cimag(lambda));
  m->f_hz = m->wn_rad_s / GR_TWO_PI;
  m->zeta = m->wn_rad_s > 0.0 ? -creal(lambda) / m->wn_rad_s : 0.0;
  if (fabs(m->zeta) <= m->zeta_accuracy)
    m->zeta = 0.0; /* below what the eigensolver resolves: no sign to read */
  if (fabs(m->zeta) >= 1.0)
    m->log_dec = copysign(INFINITY, m->zeta); /* overdamped, or a statically unstable real root */
  else
    m->log_dec = GR_TWO_PI * m->zeta / sqrt(1.0 - m->zeta * m->zeta);
}

/* Eigenvalues by Hessenberg QR, eigenvectors of the lowest non-rigid ones only by inverse
 * iteration. Returns 1 (not an error) when inverse iteration fails, so the caller falls back. */
static int partial_eigen(gr__modal_ctx_t *ctx, double speed, size_t n_low, char balance, cand_t *cand,
                         size_t *first, size_t *count, gr_error_t *err, gr_status *st) {
  size_t ns = ctx->ns;
  lapack_int lns = (lapack_int)ns, ilo = 1, ihi = lns, info;
  *st = GR_OK;
  build_state(ctx, speed);
  info = LAPACKE_dgebal_work(LAPACK_COL_MAJOR, balance, lns, ctx->A, lns, &ilo, &ihi, ctx->scale);
  ctx->acc_shift_invert = false;
  ctx->acc_norm = LAPACKE_dlange_work(LAPACK_COL_MAJOR, '1', lns, lns, ctx->A, lns, NULL);
  if (info == 0)
    info = LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, lns, ilo, ihi, ctx->A, lns, ctx->tau, ctx->work, ctx->lwork);
  if (info != 0) {
    *st = gr_error_add(err, GR_E_NUMERIC, "modal: Hessenberg reduction failed at %.6g rpm (LAPACK info %d)",
                       rpm(speed), (int)info);
    return 0;
  }
  for (size_t j = 0; j < ns; j++) {
    for (size_t i = 0; i < ns; i++)
      ctx->H[i + j * ns] = i <= j + 1 ? ctx->A[i + j * ns] : 0.0;
  }
  memcpy(ctx->T, ctx->H, ns * ns * sizeof(double));
  info = LAPACKE_dhseqr_work(LAPACK_COL_MAJOR, 'E', 'N', lns, ilo, ihi, ctx->T, lns, ctx->wr, ctx->wi, NULL,
                             1, ctx->work, ctx->lwork);
  if (info != 0) {
    *st = gr_error_add(err, GR_E_NUMERIC, "modal: QR iteration failed at %.6g rpm (LAPACK dhseqr info %d)",
                       rpm(speed), (int)info);
    return 0;
  }
  size_t m_all;
  size_t k0 = gather(ctx, cand, &m_all);
  /* The n_low lowest, a margin of GR_EXTRA_MODES more, and every mode up to GR_WN_RATIO times the
   * n_low-th: a tracked mode that modes from above overtake between two speeds (falling backward
   * branches) stays among the candidates. */
  size_t k1 = k0 + n_low < m_all ? k0 + n_low : m_all;
  double wn_limit = k1 > k0 ? GR_WN_RATIO * cand[k1 - 1].wn : 0.0;
  while (k1 < m_all && (k1 - k0 < n_low + GR_EXTRA_MODES || cand[k1].wn <= wn_limit))
    k1++;
  memset(ctx->select, 0, ns * sizeof *ctx->select);
  for (size_t k = k0; k < k1; k++)
    ctx->select[cand[k].j] = 1;
  /* dhsein fills columns in eigenvalue order, one per real and two per complex eigenvalue. */
  size_t *col_of = ctx->order, cols = 0;
  for (size_t j = 0; j < ns; j++) {
    if (ctx->select[j]) {
      col_of[j] = cols;
      cols += ctx->wi[j] > 0.0 ? 2 : 1;
    }
  }
  if (cols > 0) {
    memcpy(ctx->wr_copy, ctx->wr, ns * sizeof(double)); /* dhsein perturbs close eigenvalues */
    lapack_int m_out = 0;
    info = LAPACKE_dhsein_work(LAPACK_COL_MAJOR, 'R', 'N', 'N', ctx->select, lns, ctx->H, lns, ctx->wr_copy,
                               ctx->wi, NULL, 1, ctx->vr, lns, (lapack_int)cols, &m_out, ctx->work,
                               ctx->ifail, ctx->ifail);
    if (info != 0 || (size_t)m_out != cols)
      return 1;
    info = LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'L', 'N', lns, (lapack_int)cols, ilo, ihi, ctx->A, lns,
                               ctx->tau, ctx->vr, lns, ctx->work, ctx->lwork);
    if (info == 0)
      info = LAPACKE_dgebak_work(LAPACK_COL_MAJOR, balance, 'R', lns, ilo, ihi, ctx->scale, (lapack_int)cols,
                                 ctx->vr, lns);
    if (info != 0)
      return 1;
  }
  for (size_t k = k0; k < k1; k++)
    cand[k].col = col_of[cand[k].j];
  *first = k0;
  *count = k1 - k0;
  return 0;
}

/* Every eigenpair through dgeevx (balance 'B' is what dgeev does). */
static gr_status full_eigen(gr__modal_ctx_t *ctx, double speed, char balance, cand_t *cand, size_t *first,
                            size_t *count, gr_error_t *err) {
  lapack_int lns = (lapack_int)ctx->ns, ilo = 1, ihi = lns;
  double abnrm = 0.0;
  build_state(ctx, speed);
  /* sense 'N': the condition-number arrays and iwork are not referenced */
  lapack_int info = LAPACKE_dgeevx_work(LAPACK_COL_MAJOR, balance, 'N', 'V', 'N', lns, ctx->A, lns, ctx->wr,
                                        ctx->wi, NULL, 1, ctx->vr, lns, &ilo, &ihi, ctx->scale, &abnrm,
                                        ctx->wr_copy, ctx->tau, ctx->work, ctx->lwork, ctx->ifail);
  if (info != 0)
    return gr_error_add(err, GR_E_NUMERIC,
                        "modal: eigenvalue solve failed at %.6g rpm (LAPACK dgeev info %d)", rpm(speed),
                        (int)info);
  ctx->acc_shift_invert = false;
  ctx->acc_norm = abnrm; /* the balanced matrix's 1-norm */
  size_t m_all;
  size_t k0 = gather(ctx, cand, &m_all);
  *first = k0;
  *count = m_all - k0;
  return GR_OK;
}

/* Room for cols vectors of the state dimension in ctx->vr (the sparse path's own buffer). */
static gr_status sparse_vectors(gr__modal_ctx_t *ctx, size_t cols, gr_error_t *err) {
  if (ctx->vr && ctx->vr_cols >= cols)
    return GR_OK;
  free(ctx->vr);
  ctx->vr_cols = 0;
  if (!(ctx->vr = gr_calloc(ctx->ns * cols, sizeof(double), err)))
    return GR_E_NOMEM;
  ctx->vr_cols = cols;
  return GR_OK;
}

/* The candidates of one shift-invert solve, with Im(lambda) >= 0, their vectors copied into ctx->vr.
 * ARPACK stores a pair nu, conj(nu) (Im nu > 0 first) as one vector's real and imaginary parts;
 * lambda = s + 1/nu then has Im < 0, so its conjugate, the one kept, takes the conjugate vector. */
static size_t sparse_candidates(gr__modal_ctx_t *ctx, const gr__sparse_result_t *res, cand_t *cand) {
  size_t ns = ctx->ns, m = 0, cols = 0;
  for (size_t j = 0; j < res->n; j++) {
    const double dr = res->dr[j], di = res->di[j];
    const double *zj = res->z + j * res->dim;
    if (di == 0.0) {
      if (dr == 0.0)
        continue;
      cand_t *c = &cand[m++];
      c->lambda = res->shift + 1.0 / dr;
      c->complex_ = false;
      c->n_states = 1;
      c->col = cols;
      memcpy(ctx->vr + cols * ns, zj, ns * sizeof(double));
      cols += 1;
    } else if (di > 0.0 && j + 1 < res->n && res->di[j + 1] == -di) {
      const double complex lambda = conj(res->shift + 1.0 / CMPLX(dr, di));
      cand_t *c = &cand[m++];
      c->lambda = lambda;
      c->complex_ = true;
      c->n_states = 2;
      c->col = cols;
      memcpy(ctx->vr + cols * ns, zj, ns * sizeof(double));
      for (size_t i = 0; i < ns; i++)
        ctx->vr[(cols + 1) * ns + i] = -zj[res->dim + i];
      cols += 2;
      j++;
    }
    /* else half of a pair cut at the end of the set: not a mode */
  }
  for (size_t k = 0; k < m; k++) {
    cand[k].wn = cabs(cand[k].lambda);
    cand[k].j = k;
  }
  qsort(cand, m, sizeof *cand, cmp_cand);
  return m;
}

static double sparse_worst_error(gr__modal_ctx_t *ctx, double speed, const cand_t *cand, size_t count) {
  double worst = 0.0;
  for (size_t k = 0; k < count; k++) {
    const double *re = ctx->vr + cand[k].col * ctx->ns, *im = cand[k].complex_ ? re + ctx->ns : NULL;
    worst = fmax(worst, gr__sparse_backward_error(ctx->sp, &ctx->spw, speed, cand[k].lambda, re, im));
  }
  return worst;
}

/* Of candidates sorted by |lambda|: the first non-rigid one (the 2 n_rb states nearest zero dropped)
 * and the radius the set is vouched for, `complete` capped where overdamped roots begin: the crowd
 * that Rayleigh beta K (or a strong damper) makes, whose eigenvalues are ill-conditioned, so a
 * solver's set there need not be the nearest ones. */
static size_t first_flexible(const gr__modal_ctx_t *ctx, const cand_t *cand, size_t m, double *complete) {
  size_t removed = 0, k0 = 0;
  while (removed < 2 * ctx->n_rb && k0 < m)
    removed += cand[k0++].n_states;
  for (size_t k = k0; k < m; k++)
    if (cand[k].wn > 0.0 && -creal(cand[k].lambda) >= GR_SPARSE_OVERDAMPED_ZETA * cand[k].wn) {
      *complete = fmin(*complete, cand[k].wn);
      break;
    }
  return k0;
}

/* The sparse path's candidates: the rigid modes dropped, then at least `want` + GR_EXTRA_MODES modes,
 * every one up to GR_WN_RATIO times the want-th (as partial_eigen keeps) and up to wn_need, all from
 * within the radius where the set is known complete. The request grows until that holds. */
static gr_status sparse_eigen(gr__modal_ctx_t *ctx, double speed, size_t want, double wn_need, cand_t *cand,
                              size_t *first, size_t *count, double *complete_wn, gr_error_t *err) {
  /* Arnoldi's own dense work grows as ncv^3 per restart: past a few hundred eigenvalues it costs more
   * than the sparse solves, so a request grows to the count asked for (with room for the pairs and the
   * ratio above it) and no further; beyond, the set is reported as complete to where it reaches. */
  size_t cap = 2 * ctx->n_rb + 4 * (want + GR_EXTRA_MODES) + 16;
  if (cap < GR_SPARSE_NEV_MAX)
    cap = GR_SPARSE_NEV_MAX;
  if (cap > ctx->ns - 3)
    cap = ctx->ns - 3;
  size_t nev = 2 * ctx->n_rb + 2 * (want + GR_EXTRA_MODES) + 8;
  double last_complete = 0.0;
  for (int round = 0;; round++) {
    if (nev > cap)
      nev = cap;
    gr__sparse_result_t res;
    gr_status st = sparse_vectors(ctx, nev + 1, err);
    if (st == GR_OK)
      st = gr__sparse_state_eigs(ctx->sp, &ctx->spw, speed, ctx->shift, nev, &res, err);
    if (st != GR_OK)
      return st;
    size_t m = sparse_candidates(ctx, &res, cand);
    ctx->acc_shift_invert = true;
    ctx->acc_shift = res.shift;
    ctx->acc_theta = 0.0;
    for (size_t j = 0; j < res.n; j++)
      ctx->acc_theta = fmax(ctx->acc_theta, cabs(CMPLX(res.dr[j], res.di[j])));
    double complete = res.radius - fabs(res.shift);
    const size_t k0 = first_flexible(ctx, cand, m, &complete);
    size_t m_ok = k0;
    while (m_ok < m && cand[m_ok].wn < complete)
      m_ok++;
    size_t k1 = k0 + want < m_ok ? k0 + want : m_ok;
    double wn_limit = fmax(k1 > k0 ? GR_WN_RATIO * cand[k1 - 1].wn : 0.0, wn_need);
    bool enough = k1 - k0 >= want && m_ok - k0 >= want + GR_EXTRA_MODES && wn_limit < complete;
    /* A larger request that reaches no further has met the crowd of roots: more would not help. */
    bool stalled = round > 0 && complete <= 1.01 * last_complete;
    last_complete = fmax(last_complete, complete);
    if (enough || stalled || nev >= cap || round >= 4) {
      *complete_wn = complete;
      while (k1 < m_ok && (k1 - k0 < want + GR_EXTRA_MODES || cand[k1].wn <= wn_limit))
        k1++;
      *first = k0;
      *count = k1 - k0;
      return GR_OK;
    }
    /* Grow the request by what the shortfall suggests, at least by half. */
    size_t grow = nev / 2;
    if (wn_limit >= complete && complete > 0.0)
      grow = (size_t)fmax((double)grow, (double)nev * (wn_limit / complete - 1.0) * 1.2);
    nev += grow;
  }
}

/* A (2m x 2m) = [[0, I], [-K, -(C + speed G)]]: the state matrix of a projected set (mass I). */
static void projected_state(const gr__projected_set_t *set, double speed, double *A) {
  const size_t m = set->m, d = 2 * m;
  memset(A, 0, d * d * sizeof *A);
  for (size_t j = 0; j < m; j++) {
    A[j + d * (m + j)] = 1.0;
    for (size_t i = 0; i < m; i++) {
      A[m + i + d * j] = -set->K[i + m * j];
      A[m + i + d * (m + j)] = -(set->C[i + m * j] + speed * set->G[i + m * j]);
    }
  }
}

/* The projected path's candidates (ctx->proj): the 2m state problem of the projection by dgeev, then
 * the same selection as sparse_eigen within the projection's reach, each kept vector expanded to the
 * model's DOF in ctx->vr. *worst: the largest estimated relative eigenvalue error among those kept
 * (a first-order estimate from each pair's residual on the full model would not do: a Ritz pair's
 * residual lies outside the basis, and its eigenvalue error is of second order in it). */
static gr_status projected_eigen(gr__modal_ctx_t *ctx, double speed, size_t want, double wn_need,
                                 cand_t *cand, size_t *first, size_t *count, double *complete_wn,
                                 double *worst, gr_error_t *err) {
  const gr__projection_t *p = ctx->proj;
  const gr__projected_set_t *f = &p->fine, *chk = &p->check;
  const size_t m = f->m, d = 2 * m, n = ctx->n, ns = ctx->ns;
  /* one square array serves both solves (the check's eigenvalues behind its matrix) */
  const size_t side = d > 2 * chk->m + 2 ? d : 2 * chk->m + 2;
  if (ctx->p_dim != side) {
    GR_FREE_ALL(ctx->pA, ctx->pvr, ctx->pwr, ctx->pwi);
    ctx->p_dim = 0;
    ctx->pA = gr_calloc(side * side, sizeof(double), err);
    ctx->pvr = gr_calloc(d * d, sizeof(double), err);
    ctx->pwr = gr_calloc(d, sizeof(double), err);
    ctx->pwi = gr_calloc(d, sizeof(double), err);
    if (!ctx->pA || !ctx->pvr || !ctx->pwr || !ctx->pwi)
      return GR_E_NOMEM;
    ctx->p_dim = side;
  }
  double *A = ctx->pA, *vr = ctx->pvr, *wr = ctx->pwr, *wi = ctx->pwi;
  projected_state(f, speed, A);
  ctx->acc_shift_invert = false;
  ctx->acc_norm =
      LAPACKE_dlange_work(LAPACK_COL_MAJOR, '1', (lapack_int)d, (lapack_int)d, A, (lapack_int)d, NULL);
  lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)d, A, (lapack_int)d, wr, wi, NULL,
                                  1, vr, (lapack_int)d);
  if (info != 0)
    return gr_error_add(err, GR_E_NUMERIC,
                        "modal: the projected eigenproblem at %.6g rpm did not converge (dgeev info %d)",
                        rpm(speed), (int)info);
  size_t n_cand = 0;
  for (size_t j = 0; j < d; j++) {
    if (wi[j] < 0.0)
      continue;
    cand_t *c = &cand[n_cand++];
    c->lambda = CMPLX(wr[j], wi[j]);
    c->wn = cabs(c->lambda);
    c->j = j;
    c->col = j;
    c->complex_ = wi[j] > 0.0;
    c->n_states = c->complex_ ? 2 : 1;
  }
  qsort(cand, n_cand, sizeof *cand, cmp_cand);
  double complete = p->w_reach;
  const size_t k0 = first_flexible(ctx, cand, n_cand, &complete);
  size_t m_ok = k0;
  while (m_ok < n_cand && cand[m_ok].wn < complete)
    m_ok++;
  size_t k1 = k0 + want < m_ok ? k0 + want : m_ok;
  const double wn_limit = fmax(k1 > k0 ? GR_WN_RATIO * cand[k1 - 1].wn : 0.0, wn_need);
  while (k1 < m_ok && (k1 - k0 < want + GR_EXTRA_MODES || cand[k1].wn <= wn_limit))
    k1++;
  /* The refinement check: the same problem on the basis cut to GR_PROJECTION_CHECK of its reach,
   * eigenvalues only. A kept eigenvalue's error
   * is taken as its distance to the nearest of those, an overestimate where the error falls with the
   * basis's reach, as a Ritz value's does once the basis holds the mode. */
  const size_t dc = 2 * chk->m;
  projected_state(chk, speed, A);
  double *cr = A + dc * dc, *ci = cr + dc;
  info =
      LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)dc, A, (lapack_int)dc, cr, ci, NULL, 1, NULL, 1);
  if (info != 0)
    return gr_error_add(err, GR_E_NUMERIC,
                        "modal: the projected eigenproblem at %.6g rpm did not converge (dgeev info %d)",
                        rpm(speed), (int)info);
  *worst = 0.0;
  for (size_t k = k0; k < k1; k++) {
    double e = INFINITY;
    for (size_t j = 0; j < dc; j++)
      e = fmin(e, cabs(CMPLX(cr[j], ci[j]) - cand[k].lambda) / cand[k].wn);
    if (!(e <= *worst))
      *worst = e;
  }
  gr_status st = sparse_vectors(ctx, 2 * (k1 - k0) + 1, err);
  if (st != GR_OK)
    return st;
  size_t cols = 0;
  for (size_t k = k0; k < k1; k++) {
    cand_t *c = &cand[k];
    double *re = ctx->vr + cols * ns, *im = c->complex_ ? re + ns : NULL;
    cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)m, 1.0, p->basis, (int)n, vr + d * c->col, 1, 0.0,
                re, 1);
    if (im)
      cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)m, 1.0, p->basis, (int)n, vr + d * (c->col + 1),
                  1, 0.0, im, 1);
    c->col = cols;
    cols += c->n_states;
  }
  *first = k0;
  *count = k1 - k0;
  *complete_wn = complete;
  return GR_OK;
}

/* Largest normwise backward error of the computed pairs as roots of the quadratic problem
 *   (lambda^2 + lambda (M^-1 C + W M^-1 G) + M^-1 K) phi = 0,
 *   eta = ||residual|| / ((|lambda|^2 + |lambda| ||M^-1 C + W M^-1 G|| + ||M^-1 K||) ||phi||)
 * (Tisseur 2000), phi the displacement half of the state vector, Frobenius norms (the damping one
 * bounded by the triangle inequality). Independent of any balancing, so one scale for all paths. */
static double backward_error(gr__modal_ctx_t *ctx, double speed, const cand_t *cand, size_t count) {
  size_t n = ctx->n, ns = ctx->ns;
  const double *mk = ctx->minv, *mc = ctx->minv + n * n, *mg = ctx->minv + 2 * n * n;
  double complex *r = ctx->mphi;
  double worst = 0.0;
  for (size_t k = 0; k < count; k++) {
    const cand_t *c = &cand[k];
    const double *re = ctx->vr + c->col * ns, *im = c->complex_ ? re + ns : NULL;
    double complex l = c->lambda;
    double pp = 0.0;
    for (size_t i = 0; i < n; i++) {
      double complex p = im ? CMPLX(re[i], im[i]) : re[i];
      r[i] = l * l * p;
      pp += creal(p) * creal(p) + cimag(p) * cimag(p);
    }
    for (size_t j = 0; j < n; j++) {
      double complex p = im ? CMPLX(re[j], im[j]) : re[j];
      if (p == 0.0)
        continue;
      double complex lp = l * p;
      const double *ck = mk + j * n, *cc = mc + j * n, *cg = mg + j * n;
      for (size_t i = 0; i < n; i++)
        r[i] += ck[i] * p + (cc[i] + speed * cg[i]) * lp;
    }
    double rr = 0.0;
    for (size_t i = 0; i < n; i++)
      rr += creal(r[i]) * creal(r[i]) + cimag(r[i]) * cimag(r[i]);
    double al = cabs(l);
    double scale = (al * al + al * (ctx->norm_c + fabs(speed) * ctx->norm_g) + ctx->norm_k) * sqrt(pp);
    double eta = scale > 0.0 ? sqrt(rr) / scale : (rr > 0.0 ? INFINITY : 0.0);
    if (!(eta <= worst)) /* NaN counts as the worst */
      worst = isnan(eta) ? INFINITY : eta;
  }
  return worst;
}

gr_status gr__modal_ctx_solve(gr__modal_ctx_t *ctx, double speed, size_t n_low, double f_max_hz,
                              gr_modes_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  if (!isfinite(speed))
    return gr_error_add(err, GR_E_INPUT, "modal: speed %g rad/s is not finite", speed);
  size_t n = ctx->n, ns = ctx->ns;
  cand_t *cand = gr_calloc(ns, sizeof *cand, err);
  if (!cand)
    return GR_E_NOMEM;
  size_t first = 0, count = 0;
  gr_status st = GR_OK;
  /* Balanced first (the accurate path); every pair is checked, and a solve whose pairs are not
   * eigenpairs of the model is redone without scaling (permutations only), then by dgeevx the same
   * two ways; if none passes, the last is kept (no error: the check guards against faulty
   * arithmetic, not against the model). */
  static const char balance[2] = {'B', 'P'};
  bool verified = false;
  double complete_wn = INFINITY, error_bound = 0.0;
  if (ctx->proj) {
    const size_t want = n_low ? n_low : (f_max_hz > 0.0 ? 1 : GR_MODAL_SPARSE_DEFAULT_COUNT);
    double worst = INFINITY;
    st = projected_eigen(ctx, speed, want, GR_TWO_PI * fmax(f_max_hz, 0.0), cand, &first, &count,
                         &complete_wn, &worst, err);
    /* Not accurate enough at this speed (a mode the basis does not hold well): the sparse path's. */
    verified = st == GR_OK && worst <= GR_PROJECTION_ERROR_MAX;
    if (verified)
      error_bound = worst;
  }
  if (ctx->sp && !verified && st == GR_OK) {
    const size_t want = n_low ? n_low : (f_max_hz > 0.0 ? 1 : GR_MODAL_SPARSE_DEFAULT_COUNT);
    st = sparse_eigen(ctx, speed, want, GR_TWO_PI * fmax(f_max_hz, 0.0), cand, &first, &count, &complete_wn,
                      err);
    double worst = st == GR_OK ? sparse_worst_error(ctx, speed, cand + first, count) : 0.0;
    if (st == GR_OK && !(worst <= GR_BACKWARD_ERROR_MAX))
      st = gr_error_add(err, GR_E_NUMERIC,
                        "modal: the sparse eigensolver's modes at %.6g rpm are not accurate (backward error "
                        "%.2g, more than %.0e)",
                        rpm(speed), worst, GR_BACKWARD_ERROR_MAX);
    verified = true;
  }
  for (size_t a = 0; n_low > 0 && a < 2 && !verified && st == GR_OK; a++)
    if (partial_eigen(ctx, speed, n_low, balance[a], cand, &first, &count, err, &st) == 0 && st == GR_OK)
      verified = backward_error(ctx, speed, cand + first, count) <= GR_BACKWARD_ERROR_MAX;
  for (size_t a = 0; !verified && a < 2 && st == GR_OK; a++) {
    st = full_eigen(ctx, speed, balance[a], cand, &first, &count, err);
    if (st == GR_OK)
      verified = backward_error(ctx, speed, cand + first, count) <= GR_BACKWARD_ERROR_MAX;
  }
  if (st != GR_OK) {
    free(cand);
    return st;
  }
  size_t n_modes = ctx->n_rb + count;
  out->speed = speed;
  out->n_dof = n;
  out->complete_hz = complete_wn / GR_TWO_PI;
  out->error_bound = error_bound;
  out->n_modes = n_modes;
  out->modes = gr_calloc(n_modes, sizeof *out->modes, err);
  out->shapes = gr_calloc(n * n_modes, sizeof *out->shapes, err);
  if (!out->modes || !out->shapes) {
    free(cand);
    gr_modes_free(out);
    return GR_E_NOMEM;
  }
  for (size_t r = 0; r < ctx->n_rb; r++) {
    double complex *phi = out->shapes + r * n;
    for (size_t i = 0; i < n; i++)
      phi[i] = ctx->rigid[i + r * n];
  }
  for (size_t k = 0; k < count; k++) {
    const cand_t *c = &cand[first + k];
    double complex *phi = out->shapes + (ctx->n_rb + k) * n;
    const double *re = ctx->vr + c->col * ns, *im = c->complex_ ? re + ns : NULL;
    for (size_t i = 0; i < n; i++)
      phi[i] = im ? CMPLX(re[i], im[i]) : re[i];
  }
  for (size_t k = 0; k + 1 < count; k++) {
    const cand_t *a = &cand[first + k], *b = &cand[first + k + 1];
    if (a->complex_ && b->complex_ && cabs(a->lambda - b->lambda) <= GR_DEGENERATE_TOL * a->wn) {
      split_degenerate_pair(ctx, out->shapes + (ctx->n_rb + k) * n, out->shapes + (ctx->n_rb + k + 1) * n);
      k++;
    }
  }
  for (size_t k = 0; k < n_modes; k++) {
    gr_mode_t *m = &out->modes[k];
    double complex *phi = out->shapes + k * n;
    normalise(phi, n);
    m->index = k + 1;
    m->number = k < ctx->n_rb ? 0 : k - ctx->n_rb + 1;
    energy_shares(ctx, phi, m);
    if (k < ctx->n_rb) {
      m->zeta_accuracy = 0.0;
      fill_mode_numbers(m, 0.0);
      m->rigid = true;
      m->kind = GR_KIND_RIGID;
      m->whirl = GR_WHIRL_NONE;
      m->log_dec = 0.0;
    } else {
      m->zeta_accuracy = zeta_accuracy(ctx, cand[first + k - ctx->n_rb].lambda);
      fill_mode_numbers(m, cand[first + k - ctx->n_rb].lambda);
      m->whirl = classify_whirl(ctx, phi, m->share_lateral);
    }
  }
  free(cand);
  return GR_OK;
}

void gr__modal_split_pair(const gr__modal_ctx_t *ctx, double complex *p0, double complex *p1) {
  split_degenerate_pair(ctx, p0, p1);
}

/* m keeps the zeta_accuracy of the solve that found lambda. */
void gr__modal_describe(gr__modal_ctx_t *ctx, double complex *phi, double complex lambda, gr_mode_t *m) {
  normalise(phi, ctx->n);
  m->rigid = false;
  m->share_lateral = m->share_axial = m->share_torsional = 0.0;
  energy_shares(ctx, phi, m);
  fill_mode_numbers(m, lambda);
  m->whirl = classify_whirl(ctx, phi, m->share_lateral);
}

gr_status gr_modal_solve(const gr_model_t *model, double speed, gr_modes_t *out, gr_error_t *err) {
  return gr_modal_solve_lowest(model, speed, 0, 0.0, out, err);
}

gr_status gr_modal_solve_lowest(const gr_model_t *model, double speed, size_t n_low, double f_max_hz,
                                gr_modes_t *out, gr_error_t *err) {
  return gr__modal_solve_as(model, speed, n_low, f_max_hz, GR__MODAL_AUTO, out, err);
}

gr_status gr__modal_solve_as(const gr_model_t *model, double speed, size_t n_low, double f_max_hz,
                             gr__modal_path path, gr_modes_t *out, gr_error_t *err) {
  if (!out)
    return gr_error_add(err, GR_E_INPUT, "modal: no output given");
  memset(out, 0, sizeof *out);
  gr__modal_ctx_t ctx;
  gr_status st = gr__modal_ctx_init_as(&ctx, model, path == GR__MODAL_PROJECTED ? GR__MODAL_AUTO : path, err);
  if (st != GR_OK)
    return st;
  gr__projection_t proj = {0};
  if (path == GR__MODAL_PROJECTED && ctx.sp) {
    st = gr__projection_build(&ctx, n_low, GR_TWO_PI * fmax(f_max_hz, 0.0), &proj, err);
    ctx.proj = &proj;
  }
  /* The dense path computes every mode anyway (n_low 0): small models keep them all. */
  if (st == GR_OK)
    st = gr__modal_ctx_solve(&ctx, speed, ctx.sp ? n_low : 0, f_max_hz, out, err);
  gr__modal_ctx_free(&ctx);
  gr__projection_free(&proj);
  return st;
}

/* What gr_modal_solve touches, in n^2 doubles: M^-1 [K C G] (3), the state matrix (2n)^2 (4) and its
 * eigenvectors (4), and the n x n complex shapes returned (2); the Hessenberg and Schur copies of the
 * partial path stay untouched (calloc'd pages are not resident until written). Measured 13.5 over
 * 1000 to 2000 DOF (bench/bench_memory_estimate.sh). */
double gr__sparse_solve_bytes(size_t n_dof) {
  /* Arnoldi vectors (2n x ncv, twice) and the pattern and LU */
  return (double)n_dof * sizeof(double) * (4.0 * (2.0 * GR_SPARSE_NEV_MAX + 1.0) + 200.0);
}

double gr_modal_solve_bytes(size_t n_dof) {
  if (n_dof >= GR_MODAL_SPARSE_MIN_DOF)
    return gr__sparse_solve_bytes(n_dof);
  const double n2 = (double)n_dof * (double)n_dof * sizeof(double);
  return 13.5 * n2;
}

void gr_modes_free(gr_modes_t *modes) {
  if (!modes)
    return;
  free(modes->modes);
  free(modes->shapes);
  memset(modes, 0, sizeof *modes);
}

double gr_mac(const double complex *a, const double complex *b, size_t n) {
  double complex ab = 0.0;
  double aa = 0.0, bb = 0.0;
  for (size_t i = 0; i < n; i++) {
    ab += conj(a[i]) * b[i];
    aa += creal(a[i]) * creal(a[i]) + cimag(a[i]) * cimag(a[i]);
    bb += creal(b[i]) * creal(b[i]) + cimag(b[i]) * cimag(b[i]);
  }
  if (!(aa > 0.0) || !(bb > 0.0))
    return 0.0;
  double num = creal(ab) * creal(ab) + cimag(ab) * cimag(ab);
  return num / (aa * bb);
}

void gr_mode_label(const gr_mode_t *mode, char *buf, size_t len) {
  if (mode->rigid || mode->number == 0)
    snprintf(buf, len, "R%zu", mode->index);
  else
    snprintf(buf, len, "%zu", mode->number);
}

const gr_mode_t *gr_modes_find(const gr_modes_t *modes, size_t number) {
  for (size_t k = 0; number > 0 && k < modes->n_modes; k++)
    if (modes->modes[k].number == number)
      return &modes->modes[k];
  return NULL;
}

double gr_mode_mesh_energy(const gr_model_t *model, const gr_modes_t *modes, size_t k) {
  if (k >= modes->n_modes || modes->modes[k].rigid || !model->n_meshes || modes->n_dof != model->n_dof)
    return NAN;
  const size_t n = model->n_dof;
  const double complex *phi = modes->shapes + k * n;
  double total = 0.0;
  for (size_t j = 0; j < n; j++) {
    double complex kp = 0.0;
    for (size_t i = 0; i < n; i++)
      kp += model->K[i + j * n] * phi[i];
    total += creal(conj(phi[j]) * kp);
  }
  double mesh = 0.0;
  for (size_t m = 0; m < model->n_meshes; m++) {
    const gr_mesh_link_t *l = &model->meshes[m];
    double complex d = 0.0;
    for (int i = 0; i < 12; i++)
      d += l->v[i] * phi[l->dof[i]];
    mesh += l->stiffness * (creal(d) * creal(d) + cimag(d) * cimag(d));
  }
  return total > 0.0 ? fmin(1.0, mesh / total) : NAN;
}
