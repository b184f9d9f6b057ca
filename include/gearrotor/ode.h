/* gearrotor ode: what an ODE with switches is, and the one fixed-step RK4 that integrates it.
 *
 * The system is first order, y' = F(t, y), with optional switching functions (guards) g_i(t, y)
 * whose sign changes mark where F switches its law (teeth meeting or separating, a clearance taken
 * up). Every callback takes the context last; those that can fail return a gr_status. The time
 * response (solve/, a second-order M x'' + C x' + K x = f seen as y = [x; v]), the Lyapunov
 * exponents (analysis/) and the periodic orbits (orbit/) all integrate with the stepper below, so
 * they agree on how a switch is found and crossed. This module knows nothing of gears, models or
 * study files.
 *
 * Why event location. F is continuous across a switch but its slope jumps there (a kink). A
 * classical RK4 step across a kink has a local error O(h^2) instead of O(h^5): its quadrature of F
 * is Simpson's rule over the kink, so the global error of a contact problem falls like h^2 however
 * smooth the rest is. The stepper therefore checks the guards at the ends of each trial step; when
 * one changed sign, the earliest crossing is bracketed by Illinois regula falsi on state-only trial
 * steps (to 1e-12 of the step, widened to a few rounding units of t where that would not move t),
 * the step is taken to just before it, a sliver of the bracket's width crosses it, and the rest of
 * the step follows (and may split again, up to 64 pieces; chattering contact then takes the rest
 * plainly). The kink falls in the sliver, and the pieces end on the grid point the plain step
 * would: the step grid and any output times stay as without guards. A step whose guards do not
 * change sign is the plain step, to the last bit.
 *
 * Rules of the guards. A guard at exactly 0 has switched already (the force laws count the kink as
 * the loaded side), so leaving 0 back to where it came from is no event. A guard that changes sign
 * twice within one step goes unseen: keep h below the dwell time of a contact.
 *
 * Variational equations. The stepper can carry k tangent vectors Q (n x k) with the state,
 * Q' = J(t, y) Q, with the tangent stages at the state's own stage points, K_i = J(t_i, y_i)
 * (Q + c_i h K_{i-1}): Q is then the exact derivative of the discrete map, which is what Newton
 * on a shooting residual needs to converge quadratically. Stopping just before a switch rather
 * than past it matters here: a step ending past it would weigh the Jacobian of the other side (a
 * jump in stiffness) by h / 6 in its last stage, an O(h) error of Q per switch. For the same reason
 * the rest of the step never starts on the switch itself when Q is carried: where a trial lands
 * exactly on it, a sliver of the tolerance's width still crosses it (the Jacobian on the switch is
 * that of the side the law counts the kink to). F is assumed
 * continuous across a switching surface, so the saltation matrix is the identity and the tangent
 * vectors pass unchanged; a force law with a jump in F itself would need a saltation matrix, which
 * is not applied.
 *
 * No allocation after gr_ode_rk4_init: the stepper's work arrays are sized once.
 */
#ifndef GEARROTOR_ODE_H
#define GEARROTOR_ODE_H

#include "gearrotor/core.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Right-hand side: f = F(t, y), n entries. Return GR_OK or an error status (details through ctx). */
typedef gr_status (*gr_ode_rhs_fn)(double t, const double *y, double *f, void *ctx);
/* Jacobian dF/dy at (t, y): n x n column-major, jac[i + j n] = dF_i / dy_j. */
typedef gr_status (*gr_ode_jac_fn)(double t, const double *y, double *jac, void *ctx);
/* K = (dF/dy at (t, y)) P for an n x k block P, both column-major with leading dimension n: for a
 * Jacobian whose structure makes the product cheaper than jac and a dense product (the gear model's
 * monodromy). */
typedef gr_status (*gr_ode_jac_prod_fn)(double t, const double *y, size_t k, const double *P, double *K,
                                        void *ctx);
/* Switching functions g[0..n_guards-1] at (t, y). Nothing to return: a guard is a few operations on
 * the state with no failure to report, and it runs dozens of times per located switch. */
typedef void (*gr_ode_guard_fn)(double t, const double *y, double *g, void *ctx);

/* A first-order system with its Jacobian and optional switching functions. */
typedef struct {
  size_t n;                    /* state dimension, >= 1 */
  gr_ode_rhs_fn rhs;           /* required */
  gr_ode_jac_fn jac;           /* for tangent vectors (unless jac_prod) and the trace of J */
  gr_ode_jac_prod_fn jac_prod; /* optional (NULL): J P without forming the dense product */
  gr_ode_guard_fn guard;       /* optional (NULL): no switches, no event location */
  size_t n_guards;             /* number of switching functions when guard != NULL */
  void *ctx;                   /* passed to every callback */
} gr_ode_t;

/* The fixed-step classical RK4 with event location. The fields below "counters" may be read; the
 * rest is the stepper's own. */
typedef struct {
  const gr_ode_t *ode;
  size_t n, k; /* state dimension, tangent vectors the work arrays hold (0: state only) */
  bool events; /* the ODE has guards: steps are split at their sign changes */
  /* counters */
  long pieces; /* RK4 steps taken: a plain step counts 1, a split one each of its pieces */
  long splits; /* switches located (each split a step) */
  /* work arrays, one allocation */
  double *work;
  double *f[4], *ys, *yt, *ybest, *ylo; /* stages, stage state, trial ends (n each) */
  double *K[4], *Qs, *Qt;               /* tangent stages, stage and trial tangent (n x k each) */
  double *J;                            /* n x n Jacobian (tangent or trace with jac) */
  double *g0, *g1, *gm;                 /* guards at the piece start, the trial end, a trial point */
  bool g0_valid;                        /* g0 holds the guards of the current state */
} gr_ode_rk4_t;

/* Sizes the work arrays of a stepper for ode carrying k <= n tangent vectors (0: state only; k > 0
 * needs jac or jac_prod). ode must outlive the stepper. */
gr_status gr_ode_rk4_init(gr_ode_rk4_t *w, const gr_ode_t *ode, size_t k, gr_error_t *err);
void gr_ode_rk4_free(gr_ode_rk4_t *w);
/* The state was changed outside the stepper (a perturbed trajectory pulled back, a new start):
 * the guards at the next step's start are evaluated afresh instead of taken from the last step. */
void gr_ode_rk4_restart(gr_ode_rk4_t *w);

/* One grid step from (ta, y) of length h ending on tb (given, not ta + h, so that a step lands
 * exactly on its grid point), split at guard crossings; y (n) is updated in place. Q (n x w->k,
 * column-major) is propagated with the variational equations when not NULL. trace, when not NULL,
 * gets the RK4 quadrature of tr J over the step added (needs ode->jac; for the sum rule of the
 * Lyapunov spectrum). Fails only when a callback does (the error names the time). */
gr_status gr_ode_rk4_step(gr_ode_rk4_t *w, double ta, double h, double tb, double *y, double *Q,
                          double *trace, gr_error_t *err);

/* From t0 to t1 (>= t0) in n_steps equal steps, y in place; when mono is not NULL (needs jac or
 * jac_prod) it is set to dy(t1)/dy(t0), n x n column-major: the derivative of the discrete map. A
 * non-finite state stops the run with GR_E_NUMERIC naming the time. */
gr_status gr_ode_rk4_flow(const gr_ode_t *ode, double t0, double t1, size_t n_steps, double *y, double *mono,
                          gr_error_t *err);

/* State-only gr_ode_rk4_flow. */
gr_status gr_ode_rk4_advance(const gr_ode_t *ode, double t0, double t1, size_t n_steps, double *y,
                             gr_error_t *err);

/* y = alpha A x + beta y for a column-major m x n matrix A (leading dimension lda) and vectors x (n)
 * and y (m) that do not overlap A or each other; beta 0 ignores y's contents. The product of the small
 * dense right-hand sides stepped here millions of times, faster than a BLAS call at their sizes
 * (src/ode/gemv.c says why and by how much); the sums may round differently from BLAS's. */
void gr_ode_gemv(size_t m, size_t n, double alpha, const double *A, size_t lda, const double *x, double beta,
                 double *y);
/* y += sum over k < n_cols of A[:, cols[k]] x[cols[k]]: the product with a vector that is zero outside
 * cols (a force on a few DOF), same rules. */
void gr_ode_gemv_cols(size_t m, const double *A, size_t lda, const size_t *cols, size_t n_cols,
                      const double *x, double *y);

#ifdef __cplusplus
}
#endif
#endif
