/* Small systems with known solutions for the solve tests. */
#ifndef GR_TEST_SOLVE_FIXTURES_H
#define GR_TEST_SOLVE_FIXTURES_H

#include "gearrotor/solve.h"

#include <stdbool.h>
#include <stddef.h>

#define FX_MAX_N 8

/* A linear system with harmonic forcing F cos(W t) (amplitude vector F) and its exact solution. */
typedef struct {
  size_t n;
  double M[FX_MAX_N * FX_MAX_N], C[FX_MAX_N * FX_MAX_N], K[FX_MAX_N * FX_MAX_N];
  double F[FX_MAX_N];
  double W;
  double x0[FX_MAX_N], v0[FX_MAX_N];
  /* Modal data for the exact solution (proportional damping C = alpha M + beta K). */
  double alpha, beta;
  double phi[FX_MAX_N * FX_MAX_N]; /* M-orthonormal mode shapes, column r = mode r */
  double w[FX_MAX_N];              /* undamped natural frequencies, rad/s */
} fx_linear_t;

/* m x'' + c x' + k x = F cos(W t), x(0) = x0, v(0) = v0 (underdamped or undamped). */
void fx_sdof_exact(double m, double c, double k, double F, double W, double x0, double v0, double t,
                   double *x, double *v);

/* Chain of n masses m_i joined by springs k_i (k_0 to ground), C = alpha M + beta K. Computes the modes. */
void fx_chain(fx_linear_t *s, size_t n, const double *m, const double *k, double alpha, double beta);
/* Exact state at t (modal superposition). */
void fx_exact(const fx_linear_t *s, double t, double *x, double *v);
/* The gr_ode2_t of s (force = F cos(W t) when W or F nonzero). */
gr_ode2_t fx_ode(const fx_linear_t *s);
void fx_harmonic_force(void *ctx, double t, const double *x, const double *v, double *out);

/* Output recorder: compares with an exact solution (when exact != NULL) and checks the times. */
typedef struct {
  const double *t_out;
  size_t n_out;
  size_t calls;
  bool times_ok;
  size_t stop_at; /* return nonzero at this index (SIZE_MAX = never) */
  void (*exact)(const void *ctx, double t, double *x, double *v);
  const void *exact_ctx;
  size_t n;
  double err_x, err_v;     /* max abs error */
  double scale_x, scale_v; /* max abs of the exact solution */
  double last_x[FX_MAX_N], last_v[FX_MAX_N];
} fx_rec_t;

void fx_rec_init(fx_rec_t *r, const double *t_out, size_t n_out, size_t n);
int fx_rec_out(void *user, size_t index, double t, const double *x, const double *v);
void fx_exact_linear(const void *ctx, double t, double *x, double *v);

/* Runs a solver and asserts GR_OK (prints the error otherwise). */
void fx_run(const gr_ode2_t *ode, const gr_solver_options_t *opt, const double *x0, const double *v0,
            const double *t_out, size_t n_out, fx_rec_t *rec, gr_solve_stats_t *stats);

/* Relative error of the recorded run: max(err_x / scale_x, err_v / scale_v). */
double fx_rel_error(const fx_rec_t *r);

#endif
