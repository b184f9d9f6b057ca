/* Parameter sweeps of the time response, in fixed chunks with continuation inside each chunk. */
#include "gearrotor/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

gr_sweep_request_t gr_sweep_request_default(const gr_system_t *sys, double from, double to, double step) {
  gr_sweep_request_t r = {0};
  r.from = from;
  r.to = to;
  r.step = step;
  r.direction = GR_SWEEP_UP;
  r.transient_revs = sys->simulate.transient_revs;
  r.revs = sys->simulate.revs;
  r.samples_per_rev = sys->simulate.samples_per_rev;
  snprintf(r.probe, sizeof r.probe, "%s", sys->n_meshes ? "mesh.dte" : "");
  r.chunk_size = 8;
  r.solver = sys->solver;
  return r;
}

static long gcd(long a, long b) {
  while (b) {
    long t = a % b;
    a = b;
    b = t;
  }
  return a < 0 ? -a : a;
}

double gr_forcing_period_revs(const gr_system_t *sys, const gr_model_t *model) {
  (void)model;
  long period = 1;
  for (size_t m = 0; m < sys->n_meshes; ++m) {
    const gr_gear_t *g1 = &sys->gears[sys->meshes[m].gear1], *g2 = &sys->gears[sys->meshes[m].gear2];
    bool driven_unbalance = false;
    for (size_t g = 0; g < sys->n_gears; ++g)
      if (sys->gears[g].shaft == g2->shaft && sys->gears[g].eccentricity > 0)
        driven_unbalance = true;
    if (driven_unbalance) {
      /* The driven shaft turns z1/z2 per driver revolution: it is back in phase after
       * z2 / gcd(z1, z2) driver revolutions; the common period is the least common multiple. */
      const long p = g2->teeth / gcd(g1->teeth, g2->teeth);
      period = period / gcd(period, p) * p;
    }
  }
  return (double)period;
}

/* A transient that has not died leaves the stroboscopic points drifting: their mean or their
 * spread changes between the first and the second half of the record. Such points would pass
 * for quasi-periodic (a slowly closing spiral), so they are not classified until they settle. */
static bool settled(const double *strobe, size_t n) {
  if (n < 8)
    return true;
  const size_t h = n / 2;
  double m1 = 0, m2 = 0, lo = INFINITY, hi = -INFINITY, lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY,
         hi2 = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    lo = fmin(lo, strobe[i]);
    hi = fmax(hi, strobe[i]);
    if (i < h) {
      m1 += strobe[i];
      lo1 = fmin(lo1, strobe[i]);
      hi1 = fmax(hi1, strobe[i]);
    } else {
      m2 += strobe[i];
      lo2 = fmin(lo2, strobe[i]);
      hi2 = fmax(hi2, strobe[i]);
    }
  }
  m1 /= (double)h;
  m2 /= (double)(n - h);
  const double spread = hi - lo, scale = fmax(spread, 1e-9 * fabs(m1) + 1e-300);
  return fabs(m2 - m1) <= 0.05 * scale && fabs((hi1 - lo1) - (hi2 - lo2)) <= 0.2 * scale;
}

/* Label from the stroboscopic samples alone for now: the recurrence of the Poincaré points and
 * their expansion. Lyapunov, 0-1 and spectral indicators join as NaN-free values later. */
static void classify_point(gr_sweep_point_t *pt) {
  const gr_classify_indicators_t ind = {
      .lambda1 = NAN, .k01 = NAN, .harmonic_power_fraction = NAN, .d2 = NAN};
  const gr_classify_opts_t opt = gr_classify_default_opts();
  gr_classify_result_t res;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_classify(pt->strobe, pt->n_strobe, 1, &ind, &opt, &res, &err) == GR_OK) {
    pt->label = res.label;
    pt->period = res.period;
    snprintf(pt->evidence, sizeof pt->evidence, "%s", res.summary);
  } else {
    pt->label = GR_STATE_UNDETERMINED;
    snprintf(pt->evidence, sizeof pt->evidence, "%.*s", (int)sizeof pt->evidence - 1, err.text);
  }
}

static size_t find_probe(const gr_simulation_t *sim, const char *name) {
  for (size_t p = 0; p < sim->n_probes; ++p)
    if (strcmp(sim->probes[p].name, name) == 0)
      return p;
  return (size_t)-1;
}

/* Rounds revolutions up to a whole number of forcing periods, so that every run ends where the
 * forcing is in the phase it starts from and continuation carries a consistent state. */
static double whole_periods(double revs, double period) {
  return ceil(revs / period - 1e-9) * period;
}

gr_status gr_sweep_run(const gr_system_t *sys, const gr_model_t *model, const gr_sweep_request_t *req,
                       gr_sweep_progress_fn progress, void *user, gr_sweep_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  if (!(req->step > 0) || !(req->to >= req->from) || !(req->from > 0))
    return gr_error_add(err, GR_E_INPUT, "sweep: need 0 < from <= to and step > 0 (got %g, %g, %g rpm)",
                        req->from * 60 / (2 * GR_PI), req->to * 60 / (2 * GR_PI),
                        req->step * 60 / (2 * GR_PI));
  const size_t n = (size_t)floor((req->to - req->from) / req->step + 1e-9) + 1;
  if (n > 100000)
    return gr_error_add(err, GR_E_INPUT, "sweep: %zu points; at most 100000", n);
  const size_t chunk = req->chunk_size ? req->chunk_size : 8;
  const double period = gr_forcing_period_revs(sys, model);
  const double transient = whole_periods(req->transient_revs, period),
               revs = whole_periods(req->revs, period);
  out->points = gr_calloc(n, sizeof *out->points, err);
  if (!out->points)
    return GR_E_NOMEM;
  out->n_points = n;
  out->strobe_period_revs = period;
  snprintf(out->probe, sizeof out->probe, "%s", req->probe);

  const size_t n_dof = model->n_dof;
  double *x = gr_calloc(n_dof, sizeof *x, err), *v = gr_calloc(n_dof, sizeof *v, err);
  if (!x || !v) {
    free(x);
    free(v);
    gr_sweep_free(out);
    return GR_E_NOMEM;
  }
  gr_status st = GR_OK;
  bool have_state = false;
  for (size_t k = 0; k < n && st == GR_OK; ++k) {
    const size_t i = req->direction == GR_SWEEP_UP ? k : n - 1 - k;
    gr_sweep_point_t *pt = &out->points[k];
    pt->speed = req->from + req->step * (double)i;
    if (k % chunk == 0)
      have_state = false; /* a chunk starts from the static equilibrium */
    gr_simulate_request_t sr = gr_simulate_request_default(sys);
    sr.speed = pt->speed;
    sr.solver = req->solver;
    sr.transient_revs = transient;
    sr.revs = revs;
    sr.samples_per_rev = req->samples_per_rev;
    sr.x0 = have_state ? x : NULL;
    sr.v0 = have_state ? v : NULL;
    gr_simulation_t sim;
    gr_error_t perr;
    /* Up to two longer runs (continuing the same trajectory) when the first record has not
     * settled; the label says "undetermined" if it still has not. */
    for (int attempt = 0; attempt < 3 && st == GR_OK; ++attempt) {
      gr_error_init(&perr);
      if (attempt > 0) {
        sr.transient_revs = 0;
        sr.x0 = x;
        sr.v0 = v;
        free(pt->strobe);
        pt->strobe = NULL;
      }
      gr_status ps = gr_simulate(sys, model, &sr, &sim, &perr);
      if (ps != GR_OK) {
        pt->status = ps;
        /* Keep the head of the report: it names the point, the time and the solver. */
        snprintf(pt->message, sizeof pt->message, "%.*s", (int)sizeof pt->message - 1, perr.text);
        pt->mean = pt->rms = pt->peak_to_peak = NAN;
        pt->n_strobe = 0;
        have_state = false;
        if (ps == GR_E_NOMEM || ps == GR_E_INPUT) /* not a property of this point: stop */
          st = gr_error_add(err, ps, "%s", perr.text);
        break;
      }
      const size_t p = find_probe(&sim, req->probe);
      if (p == (size_t)-1) {
        st = gr_error_add(err, GR_E_INPUT, "sweep: no probe named '%s' (e.g. pinion.x, mesh.dte, mesh.force)",
                          req->probe);
        gr_simulation_free(&sim);
        break;
      }
      if (k == 0)
        snprintf(out->unit, sizeof out->unit, "%s", sim.probes[p].unit);
      pt->mean = gr_simulation_mean(&sim, p);
      pt->rms = gr_simulation_rms(&sim, p);
      pt->peak_to_peak = gr_simulation_peak_to_peak(&sim, p);
      const size_t stride = (size_t)llround(period * req->samples_per_rev);
      pt->n_strobe = (sim.n_samples - 1) / stride + 1;
      pt->strobe = gr_calloc(pt->n_strobe, sizeof *pt->strobe, err);
      if (!pt->strobe) {
        st = GR_E_NOMEM;
        gr_simulation_free(&sim);
        break;
      }
      for (size_t s = 0; s < pt->n_strobe; ++s)
        pt->strobe[s] = sim.values[s * stride * sim.n_probes + p];
      memcpy(x, sim.x_final, n_dof * sizeof *x);
      memcpy(v, sim.v_final, n_dof * sizeof *v);
      have_state = true;
      pt->wall_seconds += sim.wall_seconds;
      gr_simulation_free(&sim);
      const bool done = settled(pt->strobe, pt->n_strobe);
      if (done || attempt == 2) {
        classify_point(pt);
        if (!done) {
          pt->label = GR_STATE_UNDETERMINED;
          pt->period = 0;
          snprintf(pt->evidence, sizeof pt->evidence,
                   "not settled after two longer runs: the stroboscopic points still drift");
        }
        break;
      }
    }
    if (st == GR_OK && progress && progress(user, k + 1, n, pt))
      st = gr_error_add(err, GR_E_IO, "sweep: stopped after %zu of %zu points", k + 1, n);
  }
  free(x);
  free(v);
  if (st != GR_OK)
    gr_sweep_free(out);
  return st;
}

void gr_sweep_free(gr_sweep_t *sweep) {
  if (!sweep)
    return;
  for (size_t i = 0; i < sweep->n_points; ++i)
    free(sweep->points[i].strobe);
  free(sweep->points);
  memset(sweep, 0, sizeof *sweep);
}
