/* The LAPACK dense SUNLinearSolver (gr__sunlinsol_lapack_dense): the reduced (Schur complement)
 * path on the structured Newton matrix I - gamma J of a first-order system, the whole-matrix path
 * on anything else, and the failure codes SUNDIALS relies on. Each solution is checked against the
 * matrix it was given and against SUNDIALS' own SUNLinSol_Dense. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "solve_internal.h"

static double rnd(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

typedef struct {
  SUNContext ctx;
} fixture_t;

static int setup(void **state) {
  fixture_t *fx = calloc(1, sizeof *fx);
  assert_int_equal(SUNContext_Create(NULL, &fx->ctx), 0);
  *state = fx;
  return 0;
}

static int teardown(void **state) {
  fixture_t *fx = *state;
  SUNContext_Free(&fx->ctx);
  free(fx);
  return 0;
}

/* I - gamma J with J = [[0, I], [Jx, Jv]], formed as SUNDIALS forms it (scale, then add I). */
static void newton_matrix(SUNMatrix A, size_t n, double gamma, double kscale, uint64_t *seed) {
  size_t m = 2 * n;
  double *a = SUNDenseMatrix_Data(A);
  memset(a, 0, m * m * sizeof *a);
  for (size_t i = 0; i < n; ++i)
    a[(n + i) * m + i] = 1.0;
  for (size_t j = 0; j < m; ++j)
    for (size_t i = n; i < m; ++i)
      a[j * m + i] = (j < n ? kscale : sqrt(kscale)) * rnd(seed);
  assert_int_equal(SUNMatScaleAddI(-gamma, A), 0);
}

/* max |A x - b| / (|A| |x| + |b|) over the rows. */
static double residual(const double *a, size_t m, const double *x, const double *b) {
  double worst = 0.0;
  for (size_t i = 0; i < m; ++i) {
    double r = -b[i], s = fabs(b[i]);
    for (size_t j = 0; j < m; ++j) {
      r += a[j * m + i] * x[j];
      s += fabs(a[j * m + i] * x[j]);
    }
    worst = fmax(worst, fabs(r) / s);
  }
  return worst;
}

/* Factors and solves A x = b with both solvers; returns the relative difference of the solutions
 * and checks the residual of ours. */
static double solve_both(fixture_t *fx, SUNMatrix A, uint64_t *seed, int *flag_ours, bool *kept) {
  sunindextype m = SUNDenseMatrix_Rows(A);
  N_Vector b = N_VNew_Serial(m, fx->ctx), x = N_VNew_Serial(m, fx->ctx), xr = N_VNew_Serial(m, fx->ctx);
  for (sunindextype i = 0; i < m; ++i)
    NV_Ith_S(b, i) = rnd(seed);
  SUNMatrix A0 = SUNMatClone(A), A1 = SUNMatClone(A);
  SUNMatCopy(A, A0);
  SUNMatCopy(A, A1);
  SUNLinearSolver ours = gr__sunlinsol_lapack_dense(b, A, fx->ctx);
  SUNLinearSolver ref = SUNLinSol_Dense(b, A1, fx->ctx);
  assert_non_null(ours);
  assert_int_equal(SUNLinSolGetType(ours), SUNLINEARSOLVER_DIRECT);
  assert_int_equal(SUNLinSolInitialize(ours), SUNLS_SUCCESS);
  assert_int_equal(SUNLinSolInitialize(ref), SUNLS_SUCCESS);
  *flag_ours = SUNLinSolSetup(ours, A);
  /* The reduced path factors a copy and leaves A as it was; the whole LU overwrites A. */
  *kept = memcmp(SUNDenseMatrix_Data(A), SUNDenseMatrix_Data(A0), (size_t)(m * m) * sizeof(double)) == 0;
  double diff = NAN;
  if (*flag_ours == SUNLS_SUCCESS) {
    /* Two right-hand sides on one factorization, the second solved in place (x aliases b). */
    assert_int_equal(SUNLinSolSolve(ours, A, x, b, 0.0), SUNLS_SUCCESS);
    assert_true(residual(SUNDenseMatrix_Data(A0), (size_t)m, N_VGetArrayPointer(x), N_VGetArrayPointer(b)) <
                1e-12);
    assert_int_equal(SUNLinSolSetup(ref, A1), SUNLS_SUCCESS);
    assert_int_equal(SUNLinSolSolve(ref, A1, xr, b, 0.0), SUNLS_SUCCESS);
    diff = 0.0;
    double xmax = 0.0;
    for (sunindextype i = 0; i < m; ++i) {
      diff = fmax(diff, fabs(NV_Ith_S(x, i) - NV_Ith_S(xr, i)));
      xmax = fmax(xmax, fabs(NV_Ith_S(xr, i)));
    }
    diff /= xmax;
    N_VScale(1.0, b, xr);
    assert_int_equal(SUNLinSolSolve(ours, A, xr, xr, 0.0), SUNLS_SUCCESS);
    for (sunindextype i = 0; i < m; ++i)
      assert_true(NV_Ith_S(xr, i) == NV_Ith_S(x, i));
  }
  long lrw = -1, liw = -1;
  assert_int_equal(SUNLinSolSpace(ours, &lrw, &liw), SUNLS_SUCCESS);
  assert_true(lrw >= 0 && liw >= m);
  SUNLinSolFree(ours);
  SUNLinSolFree(ref);
  SUNMatDestroy(A0);
  SUNMatDestroy(A1);
  N_VDestroy(b);
  N_VDestroy(x);
  N_VDestroy(xr);
  return diff;
}

/* The structured Newton matrix at small, moderate and large gamma^2 |Jx| (the stiff regime where
 * the reduced matrix is dominated by gamma^2 Jx), and gamma = 0. */
static void test_structured(void **state) {
  fixture_t *fx = *state;
  uint64_t seed = 11;
  const double gammas[] = {1e-7, 1e-5, 1e-3, 0.0};
  for (size_t n = 1; n <= 40; n += 13)
    for (size_t g = 0; g < sizeof gammas / sizeof gammas[0]; ++g) {
      SUNMatrix A = SUNDenseMatrix((sunindextype)(2 * n), (sunindextype)(2 * n), fx->ctx);
      newton_matrix(A, n, gammas[g], 1e10, &seed);
      int flag;
      bool kept;
      double diff = solve_both(fx, A, &seed, &flag, &kept);
      assert_int_equal(flag, SUNLS_SUCCESS);
      assert_true(kept);
      print_message("2n = %zu, gamma = %g: |x - x_dense| / |x| = %.2e\n", 2 * n, gammas[g], diff);
      assert_true(diff < 1e-9);
      SUNMatDestroy(A);
    }
}

/* Not the structure (a general matrix, a perturbed top block, an odd size): the whole LU. */
static void test_general(void **state) {
  fixture_t *fx = *state;
  uint64_t seed = 5;
  const size_t sizes[] = {1, 7, 24};
  for (size_t s = 0; s < 3; ++s) {
    size_t m = sizes[s];
    SUNMatrix A = SUNDenseMatrix((sunindextype)m, (sunindextype)m, fx->ctx);
    double *a = SUNDenseMatrix_Data(A);
    for (size_t i = 0; i < m * m; ++i)
      a[i] = rnd(&seed);
    int flag;
    bool kept;
    assert_true(solve_both(fx, A, &seed, &flag, &kept) < 1e-9);
    assert_int_equal(flag, SUNLS_SUCCESS);
    assert_true(!kept || m == 1);
    SUNMatDestroy(A);
  }
  /* Almost the structure: a difference-quotient velocity row that is not exactly -gamma. */
  SUNMatrix A = SUNDenseMatrix(20, 20, fx->ctx);
  newton_matrix(A, 10, 1e-4, 1e8, &seed);
  SUNDenseMatrix_Data(A)[12 * 20 + 2] *= 1.0 + 1e-9;
  int flag;
  bool kept;
  assert_true(solve_both(fx, A, &seed, &flag, &kept) < 1e-9);
  assert_int_equal(flag, SUNLS_SUCCESS);
  assert_false(kept);
  SUNMatDestroy(A);
}

/* A singular matrix is a recoverable failure (positive), on both paths; a mismatched matrix or
 * vector is refused at creation. */
static void test_failures(void **state) {
  fixture_t *fx = *state;
  uint64_t seed = 3;
  SUNMatrix A = SUNDenseMatrix(8, 8, fx->ctx);
  newton_matrix(A, 4, 1e-3, 1.0, &seed);
  double *a = SUNDenseMatrix_Data(A);
  for (size_t j = 0; j < 8; ++j) /* reduced matrix row 0 = 0: S = A22 + gamma A21 */
    a[j * 8 + 4] = 0.0;
  int flag;
  bool kept;
  solve_both(fx, A, &seed, &flag, &kept);
  assert_int_equal(flag, SUNLS_LUFACT_FAIL);
  SUNMatZero(A);
  solve_both(fx, A, &seed, &flag, &kept);
  assert_int_equal(flag, SUNLS_LUFACT_FAIL);
  N_Vector y = N_VNew_Serial(6, fx->ctx);
  assert_null(gr__sunlinsol_lapack_dense(y, A, fx->ctx));
  SUNMatrix R = SUNDenseMatrix(6, 5, fx->ctx);
  assert_null(gr__sunlinsol_lapack_dense(y, R, fx->ctx));
  SUNMatDestroy(R);
  N_VDestroy(y);
  SUNMatDestroy(A);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_structured, setup, teardown),
      cmocka_unit_test_setup_teardown(test_general, setup, teardown),
      cmocka_unit_test_setup_teardown(test_failures, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
