/* A large model projected onto its lowest undamped modes, for the many speeds of a Campbell diagram.
 *
 * The sparse path solves the full state problem at every speed; asked for every mode up to the
 * excitations' reach it meets the crowd of overdamped roots that Rayleigh beta K makes near 1/beta
 * and grows its Arnoldi space to hundreds of vectors, whose dense work (ncv^3 per restart) took
 * minutes per speed at 1212 DOF. The modes below a reach, though, are a physical set of a few dozen
 * that does not grow with the mesh. So the model is projected once onto its undamped,
 * non-rotating modes up to GR_PROJECTION_RATIO times that reach (the rigid-body subspace first),
 *   M_r = I,  K_r = V^T K V,  C_r = V^T C V,  G_r = V^T G V,
 * and each speed solves the 2m state problem of (M_r, C_r + W G_r, K_r) densely: the damping and
 * gyroscopic coupling that the undamped basis does not diagonalise is kept whole within it. A Ritz
 * approximation, so every kept pair is checked on the full model (modal.c: an estimated relative
 * eigenvalue error from its residual) and a speed whose pairs miss the bound is solved by the sparse
 * path instead. */
#include "modal_internal.h"

#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Static corrections are made for the modes up to this multiple of the reach wanted (the modes
 * reported, with room for a backward mode falling into it at speed). */
#define GR_WN_AUG 1.5
/* Share of a static correction that must lie outside the basis for it to be kept. */
#define GR_PROJECTION_DROP 1e-6

void gr__projection_free(gr__projection_t *p) {
  if (!p)
    return;
  GR_FREE_ALL(p->basis, p->fine.K, p->fine.C, p->fine.G, p->check.K, p->check.C, p->check.G);
  memset(p, 0, sizeof *p);
}

/* Orthonormalises the columns of v (n x m) in the M inner product, in order, by classical Gram-Schmidt
 * done twice (round-off); a column with nothing left of it is dropped. Returns the columns kept. */
static size_t m_orthonormalise(const gr__modal_sparse_t *sp, double *v, size_t n, size_t m, double *mv,
                               double *a) {
  static const double coef_m[4] = {0.0, 0.0, 0.0, 1.0};
  size_t kept = 0;
  for (size_t c = 0; c < m; c++) {
    double *x = v + n * kept;
    if (kept != c)
      memcpy(x, v + n * c, n * sizeof *x);
    gr__sparse_matvec(sp, coef_m, x, mv);
    const double norm0 = sqrt(fmax(cblas_ddot((int)n, x, 1, mv, 1), 0.0));
    for (int pass = 0; pass < 2 && kept > 0; pass++) {
      cblas_dgemv(CblasColMajor, CblasTrans, (int)n, (int)kept, 1.0, v, (int)n, mv, 1, 0.0, a, 1);
      cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)kept, -1.0, v, (int)n, a, 1, 1.0, x, 1);
      gr__sparse_matvec(sp, coef_m, x, mv);
    }
    const double norm = sqrt(fmax(cblas_ddot((int)n, x, 1, mv, 1), 0.0));
    if (!(norm > 1e-8 * norm0))
      continue;
    cblas_dscal((int)n, 1.0 / norm, x, 1);
    kept++;
  }
  return kept;
}

/* The same for the `extra` columns that follow column `from` of v, against the `kept` columns already
 * orthonormal; their columns are moved up behind those. A static correction is dropped when less than
 * GR_PROJECTION_DROP of it lies outside the basis: the rest would be round-off. */
static size_t m_orthonormalise_more(const gr__modal_sparse_t *sp, double *v, size_t n, size_t kept,
                                    size_t from, size_t extra, double *mv, double *a) {
  static const double coef_m[4] = {0.0, 0.0, 0.0, 1.0};
  size_t added = 0;
  for (size_t c = 0; c < extra; c++) {
    double *x = v + n * (kept + added);
    memmove(x, v + n * (from + c), n * sizeof *x);
    gr__sparse_matvec(sp, coef_m, x, mv);
    const double norm0 = sqrt(fmax(cblas_ddot((int)n, x, 1, mv, 1), 0.0));
    const size_t have = kept + added;
    for (int pass = 0; pass < 2; pass++) {
      cblas_dgemv(CblasColMajor, CblasTrans, (int)n, (int)have, 1.0, v, (int)n, mv, 1, 0.0, a, 1);
      cblas_dgemv(CblasColMajor, CblasNoTrans, (int)n, (int)have, -1.0, v, (int)n, a, 1, 1.0, x, 1);
      gr__sparse_matvec(sp, coef_m, x, mv);
    }
    const double norm = sqrt(fmax(cblas_ddot((int)n, x, 1, mv, 1), 0.0));
    if (!(norm > GR_PROJECTION_DROP * norm0))
      continue;
    cblas_dscal((int)n, 1.0 / norm, x, 1);
    added++;
  }
  return added;
}

/* out (m x m) = V^T X V for X = sum coef K, C, G, M; w: n x m scratch. */
static void project(const gr__modal_sparse_t *sp, const double coef[4], const double *v, size_t n, size_t m,
                    double *w, double *out) {
  for (size_t c = 0; c < m; c++)
    gr__sparse_matvec(sp, coef, v + n * c, w + n * c);
  cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)m, (int)m, (int)n, 1.0, v, (int)n, w, (int)n, 0.0,
              out, (int)m);
}

/* One projection: basis = [rigid, vec columns n_rb .. count, the static corrections aug (n x n_aug)],
 * M-orthonormalised, and V^T K V, V^T C V, V^T G V. The basis is kept in *basis_out when asked for. */
static gr_status reduce_on(gr__modal_ctx_t *ctx, const double *vec, size_t count, const double *aug,
                           size_t n_aug, gr__projected_set_t *set, double **basis_out, gr_error_t *err) {
  const size_t n = ctx->n, n_rb = ctx->n_rb, m0 = count + n_aug;
  double *v = gr_calloc(n * m0, sizeof *v, err);
  double *mv = gr_calloc(n, sizeof *mv, err), *a = gr_calloc(m0, sizeof *a, err);
  gr_status st = GR_OK;
  if (!v || !mv || !a) {
    st = GR_E_NOMEM;
    goto done;
  }
  memcpy(v, ctx->rigid, n * n_rb * sizeof *v);
  memcpy(v + n * n_rb, vec + n * n_rb, n * (count - n_rb) * sizeof *v);
  memcpy(v + n * count, aug, n * n_aug * sizeof *v);
  const size_t m_modes = m_orthonormalise(ctx->sp, v, n, count, mv, a);
  const size_t m = m_modes + m_orthonormalise_more(ctx->sp, v, n, m_modes, count, n_aug, mv, a);
  set->m = m;
  set->m_modes = m_modes;
  double *w = gr_calloc(n * m, sizeof *w, err);
  set->K = gr_calloc(m * m, sizeof *set->K, err);
  set->C = gr_calloc(m * m, sizeof *set->C, err);
  set->G = gr_calloc(m * m, sizeof *set->G, err);
  if (!w || !set->K || !set->C || !set->G) {
    free(w);
    st = GR_E_NOMEM;
    goto done;
  }
  static const double ck[4] = {1, 0, 0, 0}, cc[4] = {0, 1, 0, 0}, cg[4] = {0, 0, 1, 0};
  project(ctx->sp, ck, v, n, m, w, set->K);
  project(ctx->sp, cc, v, n, m, w, set->C);
  project(ctx->sp, cg, v, n, m, w, set->G);
  free(w);
  if (basis_out) {
    *basis_out = v;
    v = NULL;
  }
done:
  GR_FREE_ALL(v, mv, a);
  return st;
}

gr_status gr__projection_build(gr__modal_ctx_t *ctx, size_t n_low, double w_need, gr__projection_t *p,
                               gr_error_t *err) {
  memset(p, 0, sizeof *p);
  if (!ctx->sp)
    return gr_error_add(err, GR_E_INTERNAL, "modal: a projection needs the sparse path's matrices");
  const size_t n = ctx->n, n_rb = ctx->n_rb;
  size_t max_count = n / 2 < GR_PROJECTION_MAX_MODES ? n / 2 : GR_PROJECTION_MAX_MODES;
  size_t count = 0;
  double *vec = NULL, *w2 = NULL, *aug = NULL;
  gr_status st = gr__sparse_undamped(ctx->sp, &ctx->spw, n_rb + n_low + GR_PROJECTION_SPARE,
                                     GR_PROJECTION_RATIO, w_need, max_count, &count, &vec, &w2, err);
  if (st != GR_OK)
    return st;
  if (count <= n_rb) {
    GR_FREE_ALL(vec, w2);
    return gr_error_add(err, GR_E_NUMERIC, "modal: the projection found no flexible undamped mode");
  }
  /* Beside the undamped modes, for each of the lowest n_low + spare and every one up to GR_WN_AUG
   * times the reach wanted, the static response to its
   * damping and gyroscopic forces, (K - s M)^-1 C phi and (K - s M)^-1 G phi: the first-order share
   * of the modes above the basis in its damped, spinning shape. Without them the localised dampers
   * (bearings, the mesh) couple into the missing modes and the projected frequencies converge slowly
   * (1e-3 at 12 kHz on the seed system with the basis to 70 kHz). */
  size_t n_aug = n_low + GR_PROJECTION_SPARE;
  const double w_aug =
      fmax(w_need, sqrt(fmax(w2[n_rb + n_aug - 1 < count ? n_rb + n_aug - 1 : count - 1], 0.0)));
  while (n_rb + n_aug < count && sqrt(fmax(w2[n_rb + n_aug], 0.0)) <= GR_WN_AUG * w_aug)
    n_aug++;
  if (n_aug > count - n_rb)
    n_aug = count - n_rb;
  if (!(aug = gr_calloc(n * 2 * n_aug, sizeof *aug, err))) {
    st = GR_E_NOMEM;
    goto done;
  }
  static const double c_damp[4] = {0, 1, 0, 0}, c_gyro[4] = {0, 0, 1, 0};
  for (size_t i = 0; i < n_aug; i++) {
    gr__sparse_matvec(ctx->sp, c_damp, vec + n * (n_rb + i), aug + n * (2 * i));
    gr__sparse_matvec(ctx->sp, c_gyro, vec + n * (n_rb + i), aug + n * (2 * i + 1));
  }
  if ((st = gr__sparse_static(ctx->sp, &ctx->spw, aug, 2 * n_aug, err)) != GR_OK)
    goto done;
  p->n = n;
  p->n_rb = n_rb;
  p->w_top = sqrt(fmax(w2[count - 1], 0.0));
  p->w_reach = p->w_top / GR_PROJECTION_RATIO;
  if ((st = reduce_on(ctx, vec, count, aug, 2 * n_aug, &p->fine, &p->basis, err)) != GR_OK)
    goto done;
  /* The refinement check's basis: the undamped modes to GR_PROJECTION_CHECK of the top, the same
   * static corrections. */
  size_t count_check = n_rb;
  while (count_check < count && sqrt(fmax(w2[count_check], 0.0)) <= GR_PROJECTION_CHECK * p->w_top)
    count_check++;
  st = reduce_on(ctx, vec, count_check, aug, 2 * n_aug, &p->check, NULL, err);
done:
  GR_FREE_ALL(vec, w2, aug);
  if (st != GR_OK)
    gr__projection_free(p);
  return st;
}
