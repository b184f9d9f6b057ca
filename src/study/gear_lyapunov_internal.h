/* The first-order gear model of gear_lyapunov.c, shared with the periodic-orbit adapter
 * (gear_orbit.c): state y = [x; v / s], its right-hand side, Jacobian, switching functions and the
 * rigid-body deflation (include/gearrotor/gear_lyapunov.h describes them). */
#ifndef GR_GEAR_LYAPUNOV_INTERNAL_H
#define GR_GEAR_LYAPUNOV_INTERNAL_H

#include "gearrotor/gear_lyapunov.h"

typedef struct {
  size_t n; /* n_dof */
  const gr_model_t *model;
  const gr_forces_t *forces;
  double *Minv; /* n x n */
  double *A0;   /* M^-1 K_struct */
  double *B0;   /* M^-1 (C_struct + W G) */
  double *AB;   /* n x 2n: [-A0 / s, -B0], the right-hand side's linear part on y (gr__gl_jac_template) */
  /* The constant load (gravity, torques) when the forces object leaves it out (gr__gl_set_load), and
   * M^-1 of it over s; NULL: forces carries it. */
  double *f_const, *a_const;
  double *C; /* C_struct + W G */
  double *R; /* Phi Phi^T M (NULL: no deflation) */
  double sigma;
  double s;      /* velocity scale: y = [x; v / s] */
  double *J0;    /* 2n x 2n constant part of the Jacobian */
  size_t *cols;  /* DOF whose columns of Kt, Ct may be nonzero */
  size_t *fcols; /* n: work list of the force's non-zero entries (gr__gl_rhs) */
  size_t n_cols;
  double *Phi, *MPhi; /* rigid modes (n x n_rb, M-orthonormal) and M Phi, when deflating */
  size_t n_rb;
  double *MinvC, *sub, *prod; /* Minv[:, cols] (n x nc), a tangent block (nc x nc), their product */
  double *Kt, *Ct, *tmp;      /* n x n workspace */
  double *f, *w;              /* n workspace */
  double *Jbuf, *Tbuf;        /* 2n x 2n and n x 2n workspace of gr__gl_jac_prod */
  /* gr_gear_lyap_request_t.progress, called from the right-hand side at times t >= t_next (NULL:
   * none): t / t_rev revolutions of revs_total. */
  void (*progress)(void *user, double revs_done, double revs_total);
  void *progress_user;
  double t_rev, revs_total, t_next;
} gr__gl_ctx_t;

/* Calls c->progress when t has reached c->t_next, and sets the next time. */
void gr__gl_progress(gr__gl_ctx_t *c, double t);

/* The options of a forces object for the right-hand side: those given without gravity and the torques,
 * which gr__gl_set_load then adds as a constant (their M^-1 once, not at every step). */
gr_forces_options_t gr__gl_varying(const gr_forces_options_t *opt);
/* The constant load of the model as opt selects it (before gr__gl_jac_template). */
gr_status gr__gl_set_load(gr__gl_ctx_t *c, const gr_model_t *model, const gr_forces_options_t *opt,
                          gr_error_t *err);

/* Allocates the context and fills M^-1, C = C_struct + speed G and the constant blocks. */
gr_status gr__gl_build_ctx(const gr_model_t *model, const gr_forces_t *forces, double speed, gr__gl_ctx_t *c,
                           gr_error_t *err);
/* Rigid-body modes; sets the velocity scale c->s, and c->R (the projector) when deflating is
 * possible and asked for (the caller then sets c->sigma). */
gr_status gr__gl_rigid_projector(const gr_model_t *model, const double *C, bool deflate, gr__gl_ctx_t *c,
                                 size_t *n_rb_out, gr_error_t *err);
/* The constant part of the Jacobian (after s, R and sigma are set). */
void gr__gl_jac_template(gr__gl_ctx_t *c);
gr_status gr__gl_rhs(double t, const double *y, double *dy, void *vctx);
gr_status gr__gl_jac(double t, const double *y, double *J, void *vctx);
/* K = J(t, y) P for a 2n x k P, using J's block structure (gr_ode_t.jac_prod). */
gr_status gr__gl_jac_prod(double t, const double *y, size_t k, const double *P, double *K, void *vctx);
/* The contact guards of the forces (gr_forces_guards) on this state. */
void gr__gl_guard(double t, const double *y, double *g, void *vctx);
void gr__gl_ctx_free(gr__gl_ctx_t *c);

#endif
