/* Internals of the solve module: the analytic Jacobian against finite differences of the
 * right-hand side (the tangent path of CVODE), the substep rule, and the measured cost of one
 * right-hand side at the size of a gear model (n = 156, dense). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cblas.h>
#include <cmocka.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "solve_internal.h"

/* Deterministic pseudo-random numbers in [-1, 1). */
static double rnd(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

/* SPD matrix: B^T B + n I scaled. */
static void spd(double *A, size_t n, double scale, uint64_t *seed) {
  double *B = malloc(n * n * sizeof *B);
  for (size_t i = 0; i < n * n; ++i)
    B[i] = rnd(seed);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      double s = 0;
      for (size_t k = 0; k < n; ++k)
        s += B[i * n + k] * B[j * n + k];
      A[j * n + i] = scale * (s + (i == j ? (double)n : 0.0));
    }
  free(B);
}

/* A nonlinear force on two DOF: a cubic spring on x0 - x3 and a cubic damper on v1. */
typedef struct {
  double k3, c3;
} cubic_t;

static void cubic_force(void *ctx, double t, const double *x, const double *v, double *out) {
  const cubic_t *p = ctx;
  (void)t;
  memset(out, 0, 6 * sizeof *out);
  double d = x[0] - x[3];
  out[0] = -p->k3 * d * d * d + sin(t);
  out[3] = p->k3 * d * d * d;
  out[1] = -p->c3 * v[1] * v[1] * v[1];
}

static void cubic_tangent(void *ctx, double t, const double *x, const double *v, double *Kt, double *Ct) {
  const cubic_t *p = ctx;
  (void)t;
  size_t n = 6;
  double d = x[0] - x[3], k = 3 * p->k3 * d * d;
  Kt[0 * n + 0] += k, Kt[3 * n + 0] -= k, Kt[0 * n + 3] -= k, Kt[3 * n + 3] += k;
  Ct[1 * n + 1] += 3 * p->c3 * v[1] * v[1];
}

static void test_jacobian_fd(void **state) {
  (void)state;
  enum { N = 6 };
  uint64_t seed = 42;
  double M[N * N], K[N * N], C[N * N];
  spd(M, N, 0.1, &seed);
  spd(K, N, 100.0, &seed);
  for (size_t i = 0; i < N * N; ++i)
    C[i] = 0.5 * rnd(&seed); /* non-symmetric */
  cubic_t p = {.k3 = 5e3, .c3 = 7.0};
  gr_ode2_t sys = {.n = N, .M = M, .C = C, .K = K, .force = cubic_force, .tangent = cubic_tangent, .ctx = &p};
  gr__ode_t ode;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr__ode_init(&ode, &sys, &err), GR_OK);
  double y[2 * N], J[4 * N * N], yp[2 * N], ym[2 * N], fp[2 * N], fm[2 * N];
  for (size_t i = 0; i < 2 * N; ++i)
    y[i] = 0.3 * rnd(&seed);
  gr__ode_jacobian(&ode, 0.7, y, true, J, 2 * N);
  double worst = 0, jmax = 0;
  for (size_t j = 0; j < 2 * N; ++j) {
    double hj = 1e-6 * fmax(1.0, fabs(y[j]));
    memcpy(yp, y, sizeof yp);
    memcpy(ym, y, sizeof ym);
    yp[j] += hj;
    ym[j] -= hj;
    gr__ode_rhs(&ode, 0.7, yp, fp);
    gr__ode_rhs(&ode, 0.7, ym, fm);
    for (size_t i = 0; i < 2 * N; ++i) {
      double fd = (fp[i] - fm[i]) / (2 * hj);
      worst = fmax(worst, fabs(fd - J[j * 2 * N + i]));
      jmax = fmax(jmax, fabs(J[j * 2 * N + i]));
    }
  }
  print_message("Jacobian vs central differences: max abs diff %.3e (max entry %.3e)\n", worst, jmax);
  assert_true(worst < 1e-6 * jmax);
  /* Without the tangent the nonlinear entries are missing, and the check would fail. */
  gr__ode_jacobian(&ode, 0.7, y, false, J, 2 * N);
  gr__ode_rhs(&ode, 0.7, y, fp);
  memcpy(yp, y, sizeof yp);
  yp[0] += 1e-6;
  gr__ode_rhs(&ode, 0.7, yp, fm);
  double fd = (fm[N] - fp[N]) / 1e-6;
  assert_true(fabs(fd - J[N]) > 1e-3 * fabs(fd));
  gr__ode_free(&ode);
}

static void test_substeps(void **state) {
  (void)state;
  assert_int_equal(gr__substeps(0.0, 1e-3, 1e-5), 100);
  assert_int_equal(gr__substeps(0.1, 0.1 + 1e-3, 1e-5), 100); /* round-off in the interval */
  assert_int_equal(gr__substeps(0.0, 1.0001e-3, 1e-5), 101);
  assert_int_equal(gr__substeps(0.0, 1e-9, 1e-5), 1);
  double h = 1e-5, t = 0.0;
  for (int i = 0; i < 1000; ++i) {
    double t1 = 0.0123 * (i + 1);
    long m = gr__substeps(t, t1, h);
    assert_true((t1 - t) / (double)m <= h * (1 + 1e-9));
    assert_true((t1 - t) / (double)(m - 1) > h);
    t = t1;
  }
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void dense_force(void *ctx, double t, const double *x, const double *v, double *out) {
  (void)ctx, (void)x, (void)v;
  for (size_t i = 0; i < 156; ++i)
    out[i] = cos(t + (double)i);
}

/* What a gear model's force looks like: a mesh (12 DOF), four bearings (2 each), unbalance. */
static void sparse_force(void *ctx, double t, const double *x, const double *v, double *out) {
  (void)ctx, (void)x, (void)v;
  memset(out, 0, 156 * sizeof *out);
  for (size_t i = 0; i < 24; ++i)
    out[(i * 37) % 156] = cos(t + (double)i);
}

static double time_rhs(gr__ode_t *ode, const double *y, double *yd, int reps) {
  double t0 = now();
  for (int r = 0; r < reps; ++r)
    gr__ode_rhs(ode, 1e-6 * r, y, yd);
  return (now() - t0) / reps;
}

/* Not a benchmark with a pass mark (machines differ): it prints the cost so the report can quote
 * it, and times the M^-1 f by dgemv that the RHS uses against the dpotrs alternative. */
static void test_rhs_cost(void **state) {
  (void)state;
  enum { N = 156 };
  uint64_t seed = 7;
  double *M = malloc(N * N * sizeof *M), *K = malloc(N * N * sizeof *K), *C = malloc(N * N * sizeof *C);
  spd(M, N, 1e-3, &seed);
  spd(K, N, 1e6, &seed);
  for (size_t i = 0; i < N * N; ++i)
    C[i] = 1e-5 * K[i] + 1e-3 * rnd(&seed);
  gr_ode2_t sys = {.n = N, .M = M, .C = C, .K = K, .force = dense_force};
  gr_ode2_t sys_sparse = {.n = N, .M = M, .C = C, .K = K, .force = sparse_force};
  gr__ode_t ode, ode_sparse;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr__ode_init(&ode, &sys, &err), GR_OK);
  assert_int_equal(gr__ode_init(&ode_sparse, &sys_sparse, &err), GR_OK);
  double y[2 * N], yd[2 * N];
  for (size_t i = 0; i < 2 * N; ++i)
    y[i] = 1e-6 * rnd(&seed);
  const int reps = 4000;
  int threads = openblas_get_num_threads();
  double t_rhs_mt = time_rhs(&ode, y, yd, reps);
  /* gearrotor parallelises over operating points, so one BLAS thread per solve is the case that
   * matters; OpenBLAS's threaded dgemv is slower at this size anyway. */
  openblas_set_num_threads(1);
  double t_rhs = time_rhs(&ode, y, yd, reps);
  double t_sparse = time_rhs(&ode_sparse, y, yd, reps);
  double f[N];
  double t0 = now();
  for (int r = 0; r < reps; ++r)
    dense_force(NULL, 1e-6 * r, y, y + N, f);
  double t_force = (now() - t0) / reps;
  /* M^-1 f: dgemv with the stored inverse (what the RHS does) against dpotrs with the factor. */
  double *L = malloc(N * N * sizeof *L), out[N];
  memcpy(L, M, N * N * sizeof *L);
  assert_int_equal(LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', N, L, N), 0);
  t0 = now();
  for (int r = 0; r < reps; ++r)
    LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'L', N, 1, L, N, f, N);
  double t_potrs = (now() - t0) / reps;
  t0 = now();
  for (int r = 0; r < reps; ++r)
    cblas_dgemv(CblasColMajor, CblasNoTrans, N, N, 1.0, ode.Minv, N, f, 1, 0.0, out, 1);
  double t_gemv = (now() - t0) / reps;
  double h, w;
  t0 = now();
  assert_int_equal(gr_stability_limit(&sys, GR_SOLVER_RK4, &h, &w, &err), GR_OK);
  double t_eig = now() - t0;
  openblas_set_num_threads(threads);
  print_message("n = %d dense, 1 BLAS thread: RHS %.0f ns (force callback %.0f ns; %d threads: %.0f ns); "
                "sparse force (24 DOF): %.0f ns\n",
                N, 1e9 * t_rhs, 1e9 * t_force, threads, 1e9 * t_rhs_mt, 1e9 * t_sparse);
  print_message("M^-1 f: dgemv %.0f ns, dpotrs %.0f ns; stability limit (dgeev %d x %d) %.1f ms\n",
                1e9 * t_gemv, 1e9 * t_potrs, 2 * N, 2 * N, 1e3 * t_eig);
  assert_true(t_rhs > 0 && isfinite(h) && w > 0);
  free(L);
  free(M);
  free(K);
  free(C);
  gr__ode_free(&ode);
  gr__ode_free(&ode_sparse);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jacobian_fd),
      cmocka_unit_test(test_substeps),
      cmocka_unit_test(test_rhs_cost),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
