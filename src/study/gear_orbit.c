/* Periodic orbits of the gear model: the flow over one forcing period with its monodromy, for the
 * orbit module (include/gearrotor/gear_orbit.h). */
#include "gearrotor/gear_orbit.h"
#include "gear_lyapunov_internal.h"
#include "gearrotor/simulate.h"
#include "gearrotor/solve.h"

#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct gr_gear_orbit {
  const gr_study_t *study;
  const gr_model_t *model;
  gr_gear_orbit_opts_t o;
  /* The model's reduced model when the flow runs on it (opts.reduced), else NULL: the full model. */
  const gr_reduced_t *red;
  size_t n_dof; /* coordinates the flow carries: the reduced model's, or the full model's DOF */
  double period_revs;
  double s0; /* velocity scale fixed at the first build, so the state means the same at every p */
  gr_probe_t probe;
  gr_orbit_problem_t pb;
  double *scale; /* 2 n_dof */
  /* The model at the cached parameter value. */
  bool have;
  double p;
  bool built; /* cstudy and cmodel are the builder's */
  gr_study_t cstudy;
  gr_model_t cmodel;
  const gr_study_t *cur_study;
  const gr_model_t *cur_model;
  double speed;
  gr_forces_t *forces;
  gr__gl_ctx_t c;
  size_t n_guards;
};

gr_gear_orbit_opts_t gr_gear_orbit_opts_default(void) {
  gr_gear_orbit_opts_t o;
  memset(&o, 0, sizeof o);
  o.h = 5e-6;
  o.forces = gr_forces_options_default();
  return o;
}

static void release(gr_gear_orbit_t *g) {
  gr__gl_ctx_free(&g->c);
  memset(&g->c, 0, sizeof g->c);
  gr_forces_free(g->forces);
  g->forces = NULL;
  if (g->built) {
    gr_model_free(&g->cmodel);
    gr_study_free(&g->cstudy);
    g->built = false;
  }
  g->have = false;
}

void gr_gear_orbit_free(gr_gear_orbit_t *g) {
  if (!g)
    return;
  release(g);
  free(g->scale);
  free(g);
}

/* The RK4 limit of the in-contact linearisation, as gr_gear_lyapunov checks it. */
static gr_status check_step(const gr_gear_orbit_t *g, gr_error_t *err) {
  const gr_model_t *m = g->cur_model;
  const size_t n = m->n_dof;
  double *Clin = gr_calloc(n * n, sizeof *Clin, err);
  if (!Clin)
    return GR_E_NOMEM;
  for (size_t i = 0; i < n * n; ++i)
    Clin[i] = g->c.C[i] + m->C[i] - m->C_struct[i];
  const gr_ode2_t lin = {.n = n, .M = m->M, .C = Clin, .K = m->K};
  double h_max = 0, w_max = 0;
  gr_status st = gr_stability_limit(&lin, GR_SOLVER_RK4, &h_max, &w_max, err);
  free(Clin);
  if (st == GR_OK && g->o.h > h_max)
    st =
        gr_error_add(err, GR_E_INPUT,
                     "gear orbit: step %g s exceeds the RK4 stability limit %g s of this model (highest mode "
                     "%g Hz); use a step below it or a coarser mesh",
                     g->o.h, h_max, w_max / (2 * GR_PI));
  return st;
}

/* The model, forces and first-order context at parameter value p. */
static gr_status ensure(gr_gear_orbit_t *g, double p, gr_error_t *err) {
  if (g->have && g->p == p)
    return GR_OK;
  release(g);
  gr_status st = GR_OK;
  if (g->o.builder) {
    if ((st = g->o.builder->build(g->o.builder->user, p, &g->cstudy, &g->cmodel, err)) != GR_OK)
      return st;
    g->built = true;
    g->cur_study = &g->cstudy;
    g->cur_model = &g->cmodel;
    g->speed = g->o.speed;
    if (g->cmodel.n_dof != g->n_dof) {
      st = gr_error_add(err, GR_E_INPUT,
                        "gear orbit: the model has %zu DOF at parameter %.9g, %zu at the start; a parameter "
                        "that changes the mesh cannot be continued",
                        g->cmodel.n_dof, p, g->n_dof);
      release(g);
      return st;
    }
  } else {
    g->cur_study = g->study;
    g->cur_model = g->red ? &g->red->model : g->model;
    g->speed = p;
  }
  if (!(g->speed > 0) || !isfinite(g->speed)) {
    st = gr_error_add(err, GR_E_INPUT, "gear orbit: the speed must be positive (got %g rad/s)", g->speed);
    release(g);
    return st;
  }
  /* Above the speed its frequencies were checked at, the reduced model is not known to be the full
   * model's (gr_simulate builds another one there; an orbit cannot change its coordinates). */
  if (g->red && !gr_reduced_covers(g->red, g->speed)) {
    st = gr_error_add(err, GR_E_INPUT,
                      "gear orbit: %.1f rpm is above the %.1f rpm the reduced model was checked at",
                      g->speed * 60 / (2 * GR_PI), g->red->speed * 60 / (2 * GR_PI));
    release(g);
    return st;
  }
  size_t n_rb = 0;
  if ((st = gr_forces_create(g->cur_model, g->speed, &g->o.forces, &g->forces, err)) != GR_OK ||
      (st = gr__gl_build_ctx(g->cur_model, g->forces, g->speed, &g->c, err)) != GR_OK ||
      (st = gr__gl_rigid_projector(g->cur_model, g->c.C, true, &g->c, &n_rb, err)) != GR_OK) {
    release(g);
    return st;
  }
  const bool first = g->s0 == 0;
  if (first)
    g->s0 = g->c.s;
  g->c.s = g->s0;
  /* The rigid rotation's multiplier moves from 1 to exp(-sigma T): Newton needs M - I regular. */
  if (g->c.R)
    g->c.sigma = fmin(1e4, 0.05 / g->o.h);
  gr__gl_jac_template(&g->c);
  g->n_guards = gr_forces_guard_count(g->forces);
  if (g->n_guards > 64)
    st = gr_error_add(err, GR_E_INPUT, "gear orbit: %zu switching functions; at most 64", g->n_guards);
  if (st == GR_OK && first)
    st = check_step(g, err);
  if (st != GR_OK) {
    release(g);
    return st;
  }
  g->have = true;
  g->p = p;
  return GR_OK;
}

/* The flow over `revs` driver revolutions from t = 0. */
static gr_status flow_revs(gr_gear_orbit_t *g, double revs, double p, const double *y0, double *y1,
                           double *mono, gr_error_t *err) {
  gr_status st = ensure(g, p, err);
  if (st != GR_OK)
    return st;
  const double T = revs * 2 * GR_PI / g->speed;
  const size_t steps = (size_t)ceil(T / g->o.h - 1e-9);
  const gr_ode_t ode = {.n = 2 * g->n_dof,
                        .rhs = gr__gl_rhs,
                        .jac = gr__gl_jac,
                        .jac_prod = gr__gl_jac_prod,
                        .guard = g->n_guards ? gr__gl_guard : NULL,
                        .n_guards = g->n_guards,
                        .ctx = &g->c};
  memcpy(y1, y0, 2 * g->n_dof * sizeof *y1);
  st = gr_orbit_rk4_flow(&ode, 0, T, steps ? steps : 1, y1, mono, err);
  if (st != GR_OK)
    gr_error_add(err, st, "gear orbit: the flow failed at %.1f rpm (parameter %.9g)",
                 g->speed * 60 / (2 * GR_PI), p);
  return st;
}

static gr_status flow(void *ctx, double p, const double *y0, double *y1, double *mono, gr_error_t *err) {
  gr_gear_orbit_t *g = ctx;
  return flow_revs(g, g->period_revs, p, y0, y1, mono, err);
}

/* One period of the mesh stiffness: the Jacobian's own period (gr_orbit_problem_t.sub_flow). */
static gr_status sub_flow(void *ctx, double p, const double *y0, double *y1, double *mono, gr_error_t *err) {
  gr_gear_orbit_t *g = ctx;
  return flow_revs(g, g->period_revs / (double)g->pb.sub_periods, p, y0, y1, mono, err);
}

static gr_status probe(void *ctx, double p, const double *y, double *values, gr_error_t *err) {
  gr_gear_orbit_t *g = ctx;
  gr_status st = ensure(g, p, err);
  if (st != GR_OK)
    return st;
  const size_t n = g->n_dof;
  double *v = g->c.w; /* n workspace of the context, free between flows */
  for (size_t i = 0; i < n; ++i)
    v[i] = g->c.s * y[n + i];
  const gr_probe_t *pr = &g->probe;
  gr_mesh_state_t ms;
  gr_bearing_state_t bs;
  switch (pr->kind) {
  case GR_PROBE_DOF:
    values[0] = g->red ? gr_reduced_value(g->red, pr->index, y) : y[pr->index];
    break;
  case GR_PROBE_DOF_VELOCITY:
    values[0] = g->red ? gr_reduced_value(g->red, pr->index, v) : v[pr->index];
    break;
  case GR_PROBE_MESH_DEFLECTION:
  case GR_PROBE_MESH_RATE:
  case GR_PROBE_MESH_FORCE:
  case GR_PROBE_MESH_CONTACT:
    gr_forces_mesh_state(g->forces, pr->index, 0.0, y, v, &ms);
    values[0] = pr->kind == GR_PROBE_MESH_DEFLECTION ? ms.deflection
                : pr->kind == GR_PROBE_MESH_RATE     ? ms.rate
                : pr->kind == GR_PROBE_MESH_FORCE    ? ms.force
                                                     : (double)ms.contact;
    break;
  case GR_PROBE_BEARING_FX:
  case GR_PROBE_BEARING_FY:
  case GR_PROBE_BEARING_CONTACT:
    gr_forces_bearing_state(g->forces, pr->index, 0.0, y, v, &bs);
    values[0] = pr->kind == GR_PROBE_BEARING_FX   ? bs.fx
                : pr->kind == GR_PROBE_BEARING_FY ? bs.fy
                                                  : (double)bs.contact;
    break;
  }
  return GR_OK;
}

gr_status gr_gear_orbit_create(const gr_study_t *study, const gr_model_t *model,
                               const gr_gear_orbit_opts_t *opt, gr_gear_orbit_t **out, gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  *out = NULL;
  if (!gr_forcing_is_periodic(sys, model))
    return gr_error_add(
        err, GR_E_INPUT,
        "gear orbit: the forcing is not periodic (a ball bearing's rolling-element passage is "
        "not commensurate with the shaft speed), so there is no periodic orbit to shoot for; "
        "use a sweep (Poincare sections on the probe's maxima) instead");
  gr_gear_orbit_t *g = gr_calloc(1, sizeof *g, err);
  if (!g)
    return GR_E_NOMEM;
  g->study = study;
  g->model = model;
  g->o = opt ? *opt : gr_gear_orbit_opts_default();
  if (!(g->o.h > 0))
    g->o.h = 5e-6;
  if (g->o.builder && !(g->o.speed > 0))
    g->o.speed = study->operating.speed;
  /* Each parameter value of a builder has its own model and reduced basis, and continuation needs one
   * set of coordinates: with a builder the flow stays on the full model. */
  g->red = g->o.reduced && !g->o.builder ? model->reduced : NULL;
  g->n_dof = g->red ? g->red->model.n_dof : model->n_dof;
  g->period_revs = gr_forcing_least_period_revs(sys, model);
  g->scale = gr_calloc(2 * g->n_dof, sizeof *g->scale, err);
  if (!g->scale) {
    gr_gear_orbit_free(g);
    return GR_E_NOMEM;
  }
  for (size_t i = 0; i < 2 * g->n_dof; ++i)
    g->scale[i] = 1e-6;
  gr_status st = gr_probe_lookup(sys, model, g->o.probe[0] ? g->o.probe : "mesh.dte", &g->probe, err);
  if (st != GR_OK) {
    gr_gear_orbit_free(g);
    return st;
  }
  g->pb = (gr_orbit_problem_t){.n = 2 * g->n_dof,
                               .flow = flow,
                               .probe = probe,
                               .n_probes = 1,
                               .ctx = g,
                               .scale = g->scale,
                               .p_scale = 1.0};
  /* The unbalance repeats only after several driver revolutions (5 for 40 against 50 teeth), but it
   * is an additive force: the Jacobian along an orbit changes with time through the mesh stiffness,
   * whose period divides that one. Shooting then estimates the long period's monodromy from one mesh
   * period's (orbit.h), 200 times cheaper for that pair. */
  const double sub = gr_forcing_coefficient_period_revs(sys, model);
  if (sub > 0 && g->period_revs > 1.5 * sub) {
    const double q = round(g->period_revs / sub);
    if (fabs(q * sub - g->period_revs) <= 1e-9 * g->period_revs) {
      g->pb.sub_periods = (size_t)q;
      g->pb.sub_flow = sub_flow;
    }
  }
  *out = g;
  return GR_OK;
}

const gr_orbit_problem_t *gr_gear_orbit_problem(gr_gear_orbit_t *g) {
  return &g->pb;
}

double gr_gear_orbit_period_revs(const gr_gear_orbit_t *g) {
  return g->period_revs;
}

double gr_gear_orbit_period(const gr_gear_orbit_t *g, double p) {
  const double speed = g->o.builder ? g->o.speed : p;
  return g->period_revs * 2 * GR_PI / speed;
}

/* Per block (displacements, scaled velocities): the largest entry, so that Newton's tolerance and
 * the arclength are relative to the size of the motion, not to each DOF's (a near-zero axial DOF
 * would otherwise weigh as much as the mesh deflection). */
static void set_scales(gr_gear_orbit_t *g, const double *y) {
  const size_t n = g->n_dof;
  for (int b = 0; b < 2; ++b) {
    double mx = 0;
    for (size_t i = 0; i < n; ++i)
      mx = fmax(mx, fabs(y[b * n + i]));
    if (!(mx > 0))
      mx = 1e-6;
    for (size_t i = 0; i < n; ++i)
      g->scale[b * n + i] = mx;
  }
}

/* y = [x; v / s] of the physical x, v (projected on the reduced coordinates when the flow runs on them:
 * exact for a state of the reduced model, such as a reduced time response's), and the problem's scales
 * from it (after ensure). */
static void to_orbit_state(gr_gear_orbit_t *g, const double *x, const double *v, double *y) {
  const size_t n = g->n_dof;
  if (g->red) {
    gr_reduced_project(g->red, x, y);
    gr_reduced_project(g->red, v, y + n);
  } else {
    memcpy(y, x, n * sizeof *y);
    memcpy(y + n, v, n * sizeof *y);
  }
  for (size_t i = 0; i < n; ++i)
    y[n + i] /= g->c.s;
  set_scales(g, y);
}

gr_status gr_gear_orbit_start(gr_gear_orbit_t *g, double p, double transient_revs, double *y_out,
                              gr_error_t *err) {
  gr_status st = ensure(g, p, err);
  if (st != GR_OK)
    return st;
  const gr_study_t *cur = g->cur_study;
  gr_simulate_request_t req = gr_simulate_request_default(cur->operating.speed, &cur->solver, &cur->simulate);
  req.speed = g->speed;
  req.forces = g->o.forces;
  /* Whole revolutions are whole forcing periods (the least period divides one, or is a whole number
   * of them). */
  const double P = g->period_revs >= 1 ? g->period_revs : 1.0;
  req.transient_revs = fmax(0.0, ceil(transient_revs / P) * P - P);
  req.revs = P;
  req.samples_per_rev = 4;
  gr_simulation_t sim;
  memset(&sim, 0, sizeof sim);
  /* gr_simulate takes the full model (and integrates its reduced one where it has it). */
  const gr_model_t *full = g->built ? &g->cmodel : g->model;
  if ((st = gr_simulate(&cur->system, full, &req, &sim, err)) != GR_OK)
    return gr_error_add(err, st, "gear orbit: the start's time response failed at %.1f rpm",
                        g->speed * 60 / (2 * GR_PI));
  to_orbit_state(g, sim.x_final, sim.v_final, y_out);
  gr_simulation_free(&sim);
  return GR_OK;
}

gr_status gr_gear_orbit_state_of(gr_gear_orbit_t *g, double p, const double *x, const double *v, double *y,
                                 gr_error_t *err) {
  gr_status st = ensure(g, p, err);
  if (st != GR_OK)
    return st;
  to_orbit_state(g, x, v, y);
  return GR_OK;
}

void gr_gear_orbit_physical(const gr_gear_orbit_t *g, const double *y, double *x, double *v) {
  const size_t n = g->n_dof;
  if (g->red) {
    gr_reduced_expand(g->red, y, x);
    gr_reduced_expand(g->red, y + n, v);
    cblas_dscal((int)g->red->n_full, g->s0, v, 1);
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    x[i] = y[i];
    v[i] = g->s0 * y[n + i];
  }
}

const gr_reduced_t *gr_gear_orbit_reduced(const gr_gear_orbit_t *g) {
  return g->red;
}
