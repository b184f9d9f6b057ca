/* The sparse path (shift-invert Arnoldi on a sparse LU, src/modal/sparse.c) and the projected one
 * (the model on its lowest undamped modes and their static corrections, src/modal/projected.c, what
 * a Campbell diagram solves) against the dense one (LAPACK on the whole state matrix) on the seed
 * paper's system meshed finely enough to be large: the same rigid-body count, the same lowest modes
 * (frequency, damping, whirl, kind, shape) at rest, where the lateral pairs are degenerate, and at
 * speed, and no mode missing below the highest one returned; and a Campbell diagram whose tracks at
 * every speed are the dense solver's modes. The dense path is the reference; its own accuracy is
 * checked against closed forms in test_modal.c. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "gearrotor/config.h"
#include "gearrotor/modal.h"
#include "gearrotor/study_spec.h"
#include "modal_internal.h"

#include <math.h>
#include <stdlib.h>

#define RPM (2.0 * GR_PI / 60.0)
enum { N_COMPARE = 24 };

/* Relative agreement of frequencies: both solvers are backward stable to ~1e-15; the gap is the
 * conditioning of the eigenvalues, which stays far below this on the seed system. */
#define FREQ_TOL 1e-9
#define ZETA_TOL 1e-9
#define MAC_MIN  (1.0 - 1e-8)
/* The projected path promises its eigenvalues to GR_PROJECTION_ERROR_MAX (relative, from its
 * refinement check); the shapes, a Ritz vector's error of first order in the basis truncation. */
#define PROJ_FREQ_TOL GR_PROJECTION_ERROR_MAX
#define PROJ_ZETA_TOL GR_PROJECTION_ERROR_MAX
#define PROJ_MAC_MIN  (1.0 - 1e-6)

static gr_model_t model;
static gr_study_t study;

static int setup(void **state) {
  (void)state;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_config_load(GR_SOURCE_DIR "/examples/seed-baseline.yaml", &study, &err) != GR_OK) {
    print_error("%s\n", err.text);
    return -1;
  }
  /* 7.5 mm elements: 41 nodes per 300 mm shaft, 500 DOF with the gears, above the sparse threshold */
  for (size_t s = 0; s < study.system.n_shafts; ++s)
    study.system.shafts[s].element_length = 0.0075;
  if (gr_study_build_model(&study, &model, &err) != GR_OK) {
    print_error("%s\n", err.text);
    return -1;
  }
  return model.n_dof >= GR_MODAL_SPARSE_MIN_DOF ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  gr_model_free(&model);
  gr_study_free(&study);
  return 0;
}

static void solve(double speed, size_t n_low, double f_max, gr__modal_path path, gr_modes_t *out) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr__modal_solve_as(&model, speed, n_low, f_max, path, out, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
}

static size_t count_rigid(const gr_modes_t *m) {
  size_t r = 0;
  for (size_t k = 0; k < m->n_modes; k++)
    r += m->modes[k].rigid;
  return r;
}

/* The share of shape v (n entries) inside the span of the dense shapes whose frequency lies within
 * CLUSTER_TOL of f: for a degenerate group (the two identical shafts have modes of one frequency)
 * any basis of the span is right, so a shape is compared with the span, not with one vector. */
#define CLUSTER_TOL 1e-6
static double span_share(const gr_modes_t *dense, double f, const double complex *v, size_t n) {
  double complex *q = calloc(n * 8, sizeof *q);
  assert_non_null(q);
  size_t m = 0;
  for (size_t k = 0; k < dense->n_modes && m < 8; k++) {
    if (dense->modes[k].rigid || fabs(dense->modes[k].f_hz - f) > CLUSTER_TOL * f)
      continue;
    double complex *u = q + m * n;
    for (size_t i = 0; i < n; i++)
      u[i] = dense->shapes[k * n + i];
    for (size_t p = 0; p < m; p++) { /* Gram-Schmidt against the earlier ones */
      double complex d = 0.0;
      for (size_t i = 0; i < n; i++)
        d += conj(q[p * n + i]) * u[i];
      for (size_t i = 0; i < n; i++)
        u[i] -= d * q[p * n + i];
    }
    double nn = 0.0;
    for (size_t i = 0; i < n; i++)
      nn += creal(u[i] * conj(u[i]));
    if (nn <= 1e-20)
      continue;
    for (size_t i = 0; i < n; i++)
      u[i] /= sqrt(nn);
    m++;
  }
  double vv = 0.0, pv = 0.0;
  for (size_t i = 0; i < n; i++)
    vv += creal(v[i] * conj(v[i]));
  for (size_t p = 0; p < m; p++) {
    double complex d = 0.0;
    for (size_t i = 0; i < n; i++)
      d += conj(q[p * n + i]) * v[i];
    pv += creal(d * conj(d));
  }
  free(q);
  return vv > 0.0 ? pv / vv : 0.0;
}

static void compare_path(double speed, bool shapes, gr__modal_path path) {
  const bool proj = path == GR__MODAL_PROJECTED;
  const double freq_tol = proj ? PROJ_FREQ_TOL : FREQ_TOL, zeta_tol = proj ? PROJ_ZETA_TOL : ZETA_TOL;
  const double mac_min = proj ? PROJ_MAC_MIN : MAC_MIN;
  gr_modes_t dense = {0}, sparse = {0};
  solve(speed, 0, 0.0, GR__MODAL_DENSE, &dense);
  solve(speed, N_COMPARE, 0.0, path, &sparse);
  /* the projection itself answered (a speed it did not hold well would have gone to the sparse path) */
  if (proj)
    assert_true(sparse.error_bound > 0.0 && sparse.error_bound <= GR_PROJECTION_ERROR_MAX);
  else
    assert_true(sparse.error_bound == 0.0);
  const size_t nr = count_rigid(&dense);
  assert_int_equal(count_rigid(&sparse), nr);
  assert_true(sparse.n_modes >= nr + N_COMPARE);
  assert_true(sparse.n_modes < dense.n_modes); /* a subset, not every mode */
  for (size_t k = nr; k < sparse.n_modes; k++) {
    const gr_mode_t *s = &sparse.modes[k], *d = &dense.modes[k];
    assert_int_equal(s->number, d->number);
    double rel = fabs(s->f_hz - d->f_hz) / d->f_hz;
    if (!(rel <= freq_tol))
      fail_msg("mode %zu at %.0f rpm: %.12g Hz sparse, %.12g Hz dense (relative %.2g)", s->number,
               speed / RPM, s->f_hz, d->f_hz, rel);
    if (!(fabs(s->zeta - d->zeta) <= zeta_tol))
      fail_msg("mode %zu at %.0f rpm: damping ratio %.12g, dense %.12g", s->number, speed / RPM, s->zeta,
               d->zeta);
    assert_int_equal(s->kind, d->kind);
    assert_int_equal(s->whirl, d->whirl);
    if (shapes) {
      double share = span_share(&dense, d->f_hz, sparse.shapes + k * model.n_dof, model.n_dof);
      if (!(share >= mac_min))
        fail_msg("mode %zu at %.0f rpm: %.12f of the shape in the dense modes' span", s->number, speed / RPM,
                 share);
    }
  }
  gr_modes_free(&dense);
  gr_modes_free(&sparse);
}

static void compare(double speed, bool shapes) {
  compare_path(speed, shapes, GR__MODAL_SPARSE);
}

/* Isotropic bearings make the lateral pairs degenerate at rest: the split into the most forward and
 * most backward combinations must come out alike whatever basis each solver returned. */
static void test_at_rest(void **state) {
  (void)state;
  compare(0.0, false);
}

static void test_at_speed(void **state) {
  (void)state;
  compare(6000 * RPM, true);
}

/* Flexible modes of `dense` at or below f. */
static size_t dense_below(const gr_modes_t *dense, double f) {
  size_t below = 0;
  for (size_t k = 0; k < dense->n_modes; k++)
    below += !dense->modes[k].rigid && dense->modes[k].f_hz <= f;
  return below;
}

/* A frequency request returns every mode up to it, and none is skipped below the highest returned.
 * Beyond about 12 kHz the seed system's roots crowd: Rayleigh beta = 1e-5 s sends those of every
 * high mode towards -1/beta (15.9 kHz), where they are overdamped and ill-conditioned (both solvers'
 * values there differ by 1e-4 while each has a backward error of 1e-15), so a request far beyond
 * (30 kHz) is compared up to 12 kHz only. */
static void test_frequency_request(void **state) {
  (void)state;
  gr_modes_t dense = {0}, sparse = {0};
  solve(5000 * RPM, 0, 0.0, GR__MODAL_DENSE, &dense);
  assert_true(isinf(dense.complete_hz));
  const double f_reach[2] = {8000.0, 30000.0}, f_sharp = 12000.0;
  for (int r = 0; r < 2; r++) {
    solve(5000 * RPM, 1, f_reach[r], GR__MODAL_SPARSE, &sparse);
    assert_true(sparse.complete_hz >= fmin(f_reach[r], f_sharp));
    size_t flexible = sparse.n_modes - count_rigid(&sparse);
    if (r == 0)
      assert_int_equal(flexible, dense_below(&dense, f_reach[r]));
    else
      assert_true(flexible >= dense_below(&dense, f_sharp) && sparse.complete_hz < 16000.0);
    const size_t nr = count_rigid(&dense);
    for (size_t k = nr; k < sparse.n_modes && dense.modes[k].f_hz <= f_sharp; k++) {
      double rel = fabs(sparse.modes[k].f_hz - dense.modes[k].f_hz) / dense.modes[k].f_hz;
      if (!(rel <= FREQ_TOL))
        fail_msg("request %.0f Hz, mode %zu: %.12g Hz sparse, %.12g Hz dense", f_reach[r], k,
                 sparse.modes[k].f_hz, dense.modes[k].f_hz);
    }
    gr_modes_free(&sparse);
  }
  gr_modes_free(&dense);
}

static void test_projected_at_rest(void **state) {
  (void)state;
  compare_path(0.0, false, GR__MODAL_PROJECTED);
}

static void test_projected_at_speed(void **state) {
  (void)state;
  compare_path(6000 * RPM, true, GR__MODAL_PROJECTED);
}

/* A frequency request on the projection returns every mode up to it, as the dense path has them. */
static void test_projected_frequency_request(void **state) {
  (void)state;
  gr_modes_t dense = {0}, proj = {0};
  solve(5000 * RPM, 0, 0.0, GR__MODAL_DENSE, &dense);
  solve(5000 * RPM, 1, 8000.0, GR__MODAL_PROJECTED, &proj);
  assert_true(proj.complete_hz >= 8000.0);
  assert_true(proj.error_bound > 0.0 && proj.error_bound <= GR_PROJECTION_ERROR_MAX);
  assert_int_equal(proj.n_modes - count_rigid(&proj), dense_below(&dense, 8000.0));
  for (size_t k = count_rigid(&dense); k < proj.n_modes; k++)
    assert_true(fabs(proj.modes[k].f_hz - dense.modes[k].f_hz) <= PROJ_FREQ_TOL * dense.modes[k].f_hz);
  gr_modes_free(&proj);
  gr_modes_free(&dense);
}

/* A Campbell diagram of the large model (solved on its projection): at every speed each tracked
 * frequency is one of the dense solver's, and at the first speed the tracks are the lowest modes
 * (later a mode from above may cross under a rising track: tracks follow shapes, not order). */
static void test_campbell_tracks_dense_modes(void **state) {
  (void)state;
  const double speeds[4] = {0.0, 2000 * RPM, 5000 * RPM, 8000 * RPM};
  gr_campbell_t c;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_campbell(&model, speeds, 4, 16, NULL, 0, &c, &err) != GR_OK)
    fail_msg("%s", err.text);
  assert_int_equal(c.n_tracks, 16);
  assert_true(c.basis_size > 16 && c.basis_size < model.n_dof / 4);
  assert_true(c.error_bound > 0.0 && c.error_bound <= GR_PROJECTION_ERROR_MAX);
  for (size_t s = 0; s < 4; s++) {
    gr_modes_t dense = {0};
    solve(speeds[s], 0, 0.0, GR__MODAL_DENSE, &dense);
    double top = 0.0;
    for (size_t t = 0; t < c.n_tracks; t++) {
      const double f = c.f_hz[t * c.n_speeds + s];
      assert_true(isfinite(f));
      top = fmax(top, f);
      double best = INFINITY;
      for (size_t k = 0; k < dense.n_modes; k++)
        if (!dense.modes[k].rigid)
          best = fmin(best, fabs(dense.modes[k].f_hz - f) / f);
      if (!(best <= PROJ_FREQ_TOL))
        fail_msg("track %zu at %.0f rpm: %.12g Hz is %.2g from every dense mode", t, speeds[s] / RPM, f,
                 best);
    }
    if (s == 0)
      assert_int_equal(dense_below(&dense, top * (1.0 + PROJ_FREQ_TOL)), c.n_tracks);
    gr_modes_free(&dense);
  }
  gr_campbell_free(&c);
}

/* The automatic choice: this model is large enough for the sparse path. */
static void test_auto_path(void **state) {
  (void)state;
  gr__modal_ctx_t ctx;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr__modal_ctx_init(&ctx, &model, &err), GR_OK);
  assert_non_null(ctx.sp);
  gr__modal_ctx_free(&ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_at_rest),
      cmocka_unit_test(test_at_speed),
      cmocka_unit_test(test_frequency_request),
      cmocka_unit_test(test_auto_path),
      cmocka_unit_test(test_projected_at_rest),
      cmocka_unit_test(test_projected_at_speed),
      cmocka_unit_test(test_projected_frequency_request),
      cmocka_unit_test(test_campbell_tracks_dense_modes),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
