/* Pieces shared by shooting (shoot.c) and continuation (continue.c). Unknowns are scaled:
 * u_i = y_i / (scale_i sqrt(n)) (i < n) and u_n = p / p_scale when the parameter is free, so that the
 * arclength weighs the RMS change of the state like the change of the parameter whatever n; the
 * residuals are R_i / scale_i (Newton's tolerance does not depend on n). */
#ifndef GR_ORBIT_INTERNAL_H
#define GR_ORBIT_INTERNAL_H

#include "gearrotor/orbit.h"

typedef struct {
  const gr_orbit_problem_t *pb;
  size_t n, periods;
  double *scale;  /* n (1 where the problem gives none) */
  double *uscale; /* n: scale sqrt(n), y = u uscale */
  double p_scale;
  gr_orbit_newton_t newton;
  /* workspace */
  double *y, *yN, *yp, *ym; /* n */
  double *mono, *m1, *m2;   /* n x n */
  double *dRdp;             /* n: dR/dp (unscaled) */
  double *J;                /* (n+1) x (n+1) scaled Jacobian of the last linearisation */
} gr__orbit_ws_t;

gr_status gr__orbit_ws_init(gr__orbit_ws_t *w, const gr_orbit_problem_t *pb, size_t periods,
                            const gr_orbit_newton_t *newton, gr_error_t *err);
void gr__orbit_ws_free(gr__orbit_ws_t *w);

/* P^N(y, p) into yN, with the monodromy into w->mono when want_mono. */
gr_status gr__orbit_map(gr__orbit_ws_t *w, double p, const double *y, double *yN, bool want_mono,
                        gr_error_t *err);

/* Newton (KINSOL, line search) on u (n scaled unknowns at fixed p when tan is NULL; else n + 1 with
 * the arclength equation tan . (u - upred) = 0). */
gr_status gr__orbit_correct(gr__orbit_ws_t *w, double *u, double p_fixed, const double *tan,
                            const double *upred, size_t *iterations, gr_error_t *err);

/* Monodromy and dR/dp at u (n + 1 scaled), the scaled Jacobian [M - I, dR/dp] into w->J's first n
 * rows, and the orbit point (multipliers, residual, probes) when pt is not NULL. */
gr_status gr__orbit_linearize(gr__orbit_ws_t *w, const double *u, gr_orbit_point_t *pt, gr_error_t *err);

/* Unit tangent (n + 1, scaled) of the branch from w->J, oriented along prev (n + 1). */
gr_status gr__orbit_tangent(gr__orbit_ws_t *w, const double *prev, double *tan, gr_error_t *err);

/* The real eigenvector of w->mono for the real multiplier nearest `target` (n entries, unit 2-norm
 * in scaled coordinates). */
gr_status gr__orbit_real_eigvec(gr__orbit_ws_t *w, double target, double *v, double *mu, gr_error_t *err);

#endif
