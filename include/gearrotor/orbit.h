/* gearrotor orbit: periodic orbits of periodically forced ODEs, their Floquet multipliers, their
 * continuation in a parameter and their bifurcations. Knows nothing of gears (like analysis): the
 * system is a flow callback over one forcing period. docs/continuation.md has the formulas.
 *
 * Shooting. With P(y, p) the flow over one forcing period at parameter p, a periodic orbit of N
 * periods is a root of  R(y) = P^N(y, p) - y  (y the Poincare point at t = 0). KINSOL's Newton with
 * line search solves it; its Jacobian is the monodromy matrix minus I, M = prod_k dP/dy along the
 * orbit (the variational equations integrated with the state by the flow callback).
 *
 * Continuation. Pseudo-arclength in (y, p) scaled by the problem's state and parameter scales: the
 * corrector solves [R(y, p); t . (u - u_pred)] = 0 with KINSOL (dR/dp by central differences), the
 * tangent t is the null vector of [M - I, dR/dp] oriented along the previous one, so folds in p are
 * passed. The step grows after easy corrections and shrinks after hard or failed ones.
 *
 * Floquet and bifurcations. The multipliers mu are the eigenvalues of M (LAPACK dgeev). Between two
 * continuation points a change in the number of real multipliers above +1 is a fold, below -1 a
 * period doubling, and of complex multipliers outside the unit circle a Neimark-Sacker bifurcation;
 * each is located by the Illinois secant on the critical multiplier's distance to the circle along
 * the branch. From a period doubling the doubled branch (2N periods) starts along the -1 eigenvector.
 */
#ifndef GEARROTOR_ORBIT_H
#define GEARROTOR_ORBIT_H

#include "gearrotor/core.h"
#include "gearrotor/ode.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One forcing period at parameter p from state y0 (n entries) at t = 0: y1 = P(y0, p), and when mono
 * is not NULL the monodromy dP/dy0 (n x n, column-major). y1 may not alias y0. */
typedef gr_status (*gr_orbit_flow_fn)(void *ctx, double p, const double *y0, double *y1, double *mono,
                                      gr_error_t *err);
/* Scalars recorded per orbit point (e.g. a probe at the Poincare point): values[0..n_probes-1]. */
typedef gr_status (*gr_orbit_probe_fn)(void *ctx, double p, const double *y, double *values, gr_error_t *err);

typedef struct {
  size_t n;                /* state dimension */
  gr_orbit_flow_fn flow;   /* required */
  gr_orbit_probe_fn probe; /* optional */
  size_t n_probes;         /* scalars probe writes (0 with probe NULL) */
  void *ctx;
  const double *scale; /* n typical magnitudes of the state (NULL: 1): Newton's and arclength's metric */
  double p_scale;      /* typical magnitude of a parameter change (0: 1) */
  /* Optional (0 / NULL: none). When the flow's Jacobian along a trajectory repeats, nearly, every
   * 1/sub_periods of the forcing period (a parametric excitation, such as a mesh stiffness, whose
   * period divides that of an additive forcing, such as an unbalance), sub_flow is the flow over one
   * such sub-period from t = 0 with its monodromy. gr_orbit_shoot then estimates the period's
   * monodromy as the sub-period's raised to the power sub_periods (shoot.c says when it is used). */
  size_t sub_periods;
  gr_orbit_flow_fn sub_flow;
} gr_orbit_problem_t;

typedef struct {
  double tol;      /* scaled residual max |R_i| / scale_i to reach (0: 1e-9) */
  size_t max_iter; /* Newton iterations (0: 20) */
  double dp;       /* central-difference step of dR/dp, in p_scale units (0: 1e-6) */
  /* The monodromy of a nearby orbit (n x n, column-major, the same number of periods), e.g. the last
   * point's of a sweep: Newton's first Jacobian, kept while it converges (chord iterations, each a
   * flow without variational equations) and refreshed when it stalls. NULL: exact Newton. Shooting
   * only (not the continuation's corrector). */
  const double *mono_guess;
} gr_orbit_newton_t;

/* One periodic orbit: its Poincare point, multipliers and probe values. */
typedef struct {
  double p;
  size_t periods;        /* N forcing periods */
  size_t branch;         /* index into the branch list of a continuation */
  size_t n;              /* state dimension */
  double *y;             /* n: the Poincare point */
  double *mu_re, *mu_im; /* n multipliers, by decreasing modulus */
  double max_abs_mu;
  bool stable;       /* max |mu| < 1 */
  double residual;   /* scaled max-norm of R at the solution */
  size_t iterations; /* Newton iterations it took */
  double *probes;    /* n_probes values (NULL when none) */
  size_t n_probes;
  double *mono; /* n x n monodromy at the orbit, column-major: from gr_orbit_shoot only (else NULL) */
  /* mono and the multipliers are the sub-period estimate (gr_orbit_problem_t.sub_flow), not the
   * period's variational equations; contraction is then the largest ratio of successive residuals
   * of the chord iterations that found y (how well the estimate predicts the map). */
  bool mono_estimated;
  double contraction;
} gr_orbit_point_t;

void gr_orbit_point_free(gr_orbit_point_t *pt);

/* Multipliers of a monodromy matrix (n x n, column-major; not changed), by decreasing modulus. */
gr_status gr_orbit_floquet(size_t n, const double *mono, double *mu_re, double *mu_im, gr_error_t *err);

/* The orbit of `periods` forcing periods at parameter p, Newton from y_guess. With a sub-period flow
 * (gr_orbit_problem_t.sub_flow), chord iterations on its estimated monodromy first (out->mono_estimated);
 * exact Newton (KINSOL) from their last iterate when they do not contract fast enough. */
gr_status gr_orbit_shoot(const gr_orbit_problem_t *pb, size_t periods, double p, const double *y_guess,
                         const gr_orbit_newton_t *newton, gr_orbit_point_t *out, gr_error_t *err);

/* The orbit point of a state y (n entries) found otherwise than by gr_orbit_shoot, with a monodromy mono
 * (n x n, column-major) of `periods` forcing periods at p: its multipliers, the probes at y and the
 * stability, without a flow. estimated sets mono_estimated; residual is NaN and iterations 0, for the
 * caller to fill. */
gr_status gr_orbit_point_make(const gr_orbit_problem_t *pb, size_t periods, double p, const double *y,
                              const double *mono, bool estimated, gr_orbit_point_t *out, gr_error_t *err);

typedef enum { GR_BIF_FOLD = 0, GR_BIF_PERIOD_DOUBLING = 1, GR_BIF_NEIMARK_SACKER = 2 } gr_bif_type;

const char *gr_bif_type_name(gr_bif_type type); /* "fold", "period-doubling", "neimark-sacker" */

typedef struct {
  gr_bif_type type;
  double p;            /* located parameter */
  double mu_re, mu_im; /* the critical multiplier there */
  size_t branch;       /* branch it lies on */
  size_t after_point;  /* index (in the continuation's points) of the point before it */
  bool refined;        /* the location met the tolerance */
  double p_lo, p_hi;   /* bracket of the location */
  size_t n;
  double *y; /* n: the orbit at the bifurcation */
  double *v; /* n: the critical real eigenvector (fold, period doubling), else NULL */
} gr_orbit_bif_t;

typedef struct {
  size_t periods;
  size_t parent_bif;   /* bifurcation it was switched from, or SIZE_MAX for the primary branch */
  size_t first, count; /* its points in the continuation's list */
} gr_orbit_branch_t;

typedef struct {
  double p_from, p_to;   /* continue from p_from towards p_to (either order) */
  size_t periods;        /* N of the primary branch (0: 1) */
  double ds;             /* first step, scaled arclength (0: 2 % of |p_to - p_from| / p_scale) */
  double ds_min, ds_max; /* (0: ds / 64, 8 ds) */
  size_t max_points;     /* per branch (0: 200) */
  gr_orbit_newton_t newton;
  double refine_tol;    /* bifurcation located to this bracket in p (0: 1e-6 |p_to - p_from|) */
  size_t refine_iter;   /* (0: 30) */
  bool switch_doubling; /* follow the period-doubled branch from each period doubling */
  size_t max_branches;  /* primary included (0: 4) */
  double switch_amp;    /* displacement along the -1 eigenvector, scaled arclength (0: ds) */
} gr_orbit_cont_opts_t;

gr_orbit_cont_opts_t gr_orbit_cont_opts_default(double p_from, double p_to);

typedef struct {
  size_t n_points;
  gr_orbit_point_t *points; /* branch after branch, each in continuation order */
  size_t n_bifs;
  gr_orbit_bif_t *bifs; /* in the order found */
  size_t n_branches;
  gr_orbit_branch_t *branches;
  size_t n_steps, n_failed_steps; /* corrector calls, failed ones */
  char stop_reason[160];          /* why the primary branch stopped */
} gr_orbit_diagram_t;

void gr_orbit_diagram_free(gr_orbit_diagram_t *d);

/* Called after each accepted point; nonzero stops the continuation. */
typedef int (*gr_orbit_progress_fn)(void *user, const gr_orbit_point_t *pt, const gr_orbit_diagram_t *d);

/* Shoots the orbit at p_from from y_guess, then continues it to p_to, locating bifurcations and
 * (switch_doubling) following the doubled branches. A failure after the first point ends that
 * branch (stop_reason) but not the call: what was found is returned with GR_OK. */
gr_status gr_orbit_continue(const gr_orbit_problem_t *pb, const double *y_guess,
                            const gr_orbit_cont_opts_t *opt, gr_orbit_progress_fn progress, void *user,
                            gr_orbit_diagram_t *out, gr_error_t *err);

/* Fixed-step classical RK4 of a gr_ode_t from t0 to t1 (> t0) in n_steps steps, with its variational
 * equations when mono is not NULL (n x n, set to dy(t1)/dy(t0)): gr_ode_rk4_flow (gearrotor/ode.h),
 * whose tangent stages reuse the state's, so mono is the exact derivative of the discrete map, and
 * whose steps are split at sign changes of the ODE's guards, where F is assumed continuous. y in
 * place; failures are worded as the orbit's. */
gr_status gr_orbit_rk4_flow(const gr_ode_t *ode, double t0, double t1, size_t n_steps, double *y,
                            double *mono, gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
