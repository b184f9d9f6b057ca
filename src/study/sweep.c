/* Parameter sweeps of the time response, in fixed chunks with continuation inside each chunk.
 * Each point is simulated, sectioned, measured (RMS, spectrum, 0-1 test, optionally lambda1) and
 * classified with all of its indicators; the evidence stays with the point. */
#include "gearrotor/sweep.h"

#include "gearrotor/gear_lyapunov.h"
#include "sweep_internal.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The 0-1 test needs this many Poincare samples (gr_zero_one_test); with fewer, K abstains. */
#define MIN_K_SAMPLES 100

/* K of the Poincare samples, computed only when they are not period-N: the 0-1 test separates chaos
 * from quasi-periodic motion, while on period-N samples it measures what is left over, the round-off
 * and the last of the transient (a slow monotone drift reads K ~ 1), and would outvote the exact
 * recurrence the period test found. */
static double zero_one_k(const gr_sweep_point_t *pt, const gr_classify_result_t *first) {
  if (first->period || pt->n_strobe < MIN_K_SAMPLES)
    return NAN;
  gr_zero_one_options_t zo;
  gr_zero_one_options_default(&zo);
  gr_error_t err;
  gr_error_init(&err);
  double k;
  return gr_zero_one_test(pt->strobe, pt->n_strobe, &zo, &k, NULL, &err) == GR_OK ? k : NAN;
}

gr_sweep_request_t gr_sweep_request_default(const gr_study_t *study, double from, double to, double step) {
  gr_sweep_request_t r = {0};
  r.from = from;
  r.to = to;
  r.step = step;
  r.direction = GR_SWEEP_UP;
  r.transient_revs = study->simulate.transient_revs;
  r.revs = study->simulate.revs;
  r.samples_per_rev = study->simulate.samples_per_rev;
  snprintf(r.probe, sizeof r.probe, "%s", study->system.n_meshes ? "mesh.dte" : "");
  r.chunk_size = 8;
  r.solver = study->solver;
  r.section = GR_SECTION_AUTO;
  return r;
}

gr_sweep_request_t gr_sweep_request_from_spec(const gr_study_t *study, const gr_sweep_spec_t *spec,
                                              double from, double to, double step) {
  gr_sweep_request_t req = gr_sweep_request_default(study, from, to, step);
  if (spec->revs > 0)
    req.revs = spec->revs;
  if (spec->transient_revs > 0)
    req.transient_revs = spec->transient_revs;
  if (spec->probe[0])
    snprintf(req.probe, sizeof req.probe, "%s", spec->probe);
  if (spec->lyapunov)
    req.lyapunov_revs = 40;
  req.method = spec->simulate_only ? GR_SWEEP_METHOD_SIMULATE : GR_SWEEP_METHOD_AUTO;
  if (spec->chunk > 0)
    req.chunk_size = (size_t)spec->chunk;
  return req;
}

const char *gr_section_kind_name(gr_section_kind kind) {
  static const char *const names[] = {
      [GR_SECTION_AUTO] = "auto", [GR_SECTION_STROBE] = "stroboscopic", [GR_SECTION_MAXIMA] = "maxima"};
  return GR_ENUM_NAME(names, kind, "auto");
}

/* Halves of at least this many samples are also compared with their sampling noise (settled). */
#define SETTLED_STAT_MIN_HALF 25

/* A transient that has not died leaves the Poincare points drifting: their mean or their spread
 * changes between the first and the second half of the record. Such points would pass for
 * quasi-periodic (a slowly closing spiral), so they are not classified until they settle. */
bool gr__sweep_settled(const double *strobe, size_t n, double min_spread) {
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
  /* Measured against the motion (min_spread: 1 % of the probe's peak-to-peak): a fixed point whose
   * samples agree to round-off is settled even though its own spread is nothing. */
  const double spread = hi - lo, scale = fmax(fmax(spread, min_spread), 1e-9 * fabs(m1) + 1e-300);
  if (fabs(m2 - m1) <= 0.05 * scale && fabs((hi1 - lo1) - (hi2 - lo2)) <= 0.2 * scale)
    return true;
  /* The halves of a stationary scattered record (chaos) differ by chance, and their ranges most: a
   * range is set by two extreme samples. The 10 um TE variant at 8000 rpm gave half ranges 37 % of the
   * whole apart (the rule above allows 20 %) in three records in a row, and half means 4.4 % apart (5 %
   * allowed) in another, so its label turned on rounding. With enough samples the halves are therefore
   * also compared as the transient's check compares blocks (gr_settle_stationary): means to the same
   * 5 %, standard deviations to a quarter of the range rule's 20 % (a range spans about four of them),
   * of the samples and of their steps, each plus three standard errors of the halves' sampling noise.
   * A drift or a closing spiral is not noise: it moves the mean or shrinks the steps beyond that. */
  if (h < SETTLED_STAT_MIN_HALF)
    return false;
  gr_settle_options_t o = gr_settle_options_default();
  o.block = h;
  o.min_samples = 2 * h;
  o.tol_mean = 0.05;
  o.tol_spread = 0.05;
  const double floor = fmax(min_spread, 1e-9 * fabs(m1) + 1e-300);
  return gr_settle_stationary(strobe, n, 1, &floor, &o);
}

/* Rounds revolutions up to a whole number of forcing periods, so that every run ends where the
 * forcing is in the phase it starts from and continuation carries a consistent state. */
static double whole_periods(double revs, double period) {
  return ceil(revs / period - 1e-9) * period;
}

/* Per-sweep scratch reused from point to point (the spectrum plan only changes with the length). */
typedef struct {
  gr_spectrum_plan_t *plan;
  gr_spectrum_t spec;
  double *series;
  size_t series_cap;
  double *t_max, *y_max;
  size_t max_cap;
  double *settle; /* a checked transient's Poincare samples and each period's extremes (settle_ctx_t) */
  size_t settle_cap;
} scratch_t;

/* Ends a simulated point's transient (method AUTO) once its Poincare samples have settled
 * (gr_settle_stationary, analysis.h), instead of after the fixed count of --transient-revs, which
 * stays the bound. Why this test: what the record needs from the transient is that its samples no
 * longer drift, the property the record's own check (settled) asks of it afterwards. The samples of
 * the probe and of its rate are compared in blocks of 25 forcing periods, mean and spread of the
 * samples and of their steps, to 1 % and 5 % of the motion (or of 1 % of the probe's peak-to-peak over
 * those periods, for samples that converge to points) plus the blocks' sampling noise: a chaotic
 * attractor's samples scatter by chance, a transient's drift or shrink systematically. Checked at the
 * end of each block from 50 periods on (the run-in). The test is five times stricter than the record's
 * check, so an early end rarely costs a longer record; when it does, the record's check still runs it
 * longer as before. --method simulate (the paper's method, the reference) keeps the fixed transient. */
typedef struct {
  double *samples, *lo, *hi; /* cap x n_obs each, in s->settle */
  size_t n_obs, cap;
  gr_settle_options_t opt;
} settle_ctx_t;

static bool transient_settled(void *user, size_t period, const double *values, const double *lo,
                              const double *hi) {
  settle_ctx_t *c = user;
  if (period >= c->cap)
    return false;
  const size_t m = c->n_obs, n = period + 1;
  for (size_t j = 0; j < m; ++j) {
    c->samples[period * m + j] = values[j];
    c->lo[period * m + j] = lo[j];
    c->hi[period * m + j] = hi[j];
  }
  if (n < c->opt.min_samples || n % c->opt.block)
    return false;
  double scale_floor[2] = {0, 0};
  for (size_t j = 0; j < m && j < 2; ++j) {
    double a = INFINITY, b = -INFINITY;
    for (size_t i = n - 2 * c->opt.block; i < n; ++i) {
      a = fmin(a, c->lo[i * m + j]);
      b = fmax(b, c->hi[i * m + j]);
    }
    scale_floor[j] = 0.01 * (b - a);
  }
  return gr_settle_stationary(c->samples, n, m, scale_floor, &c->opt);
}

int gr_sweep_samples_per_rev(const gr_model_t *model, int requested) {
  return gr_samples_per_rev(model, requested, 5);
}

static void scratch_free(scratch_t *s) {
  gr_spectrum_plan_destroy(s->plan);
  gr_spectrum_free(&s->spec);
  GR_FREE_ALL(s->series, s->t_max, s->y_max, s->settle);
}

/* Poincare samples of the probe (column 0) and its rate (column 1, when the probe has one): every
 * stride-th sample, or the section d(probe)/dt = 0 crossed downward. With the rate recorded that is a
 * true hyperplane crossing of the integrated derivative; without it, the refined maxima of the probe. */
static gr_status take_section(const gr_simulation_t *sim, bool has_rate, gr_section_kind kind, size_t stride,
                              scratch_t *s, gr_sweep_point_t *pt, gr_error_t *err) {
  free(pt->strobe);
  free(pt->strobe_rate);
  pt->strobe = pt->strobe_rate = NULL;
  pt->n_strobe = 0;
  const size_t np = sim->n_probes;
  size_t n = 0;
  if (kind == GR_SECTION_STROBE) {
    n = (sim->n_samples - 1) / stride + 1;
    if (s->max_cap < n * 2) {
      free(s->t_max);
      free(s->y_max);
      s->max_cap = n * 2;
      s->t_max = gr_calloc(s->max_cap, sizeof *s->t_max, err);
      s->y_max = gr_calloc(s->max_cap, sizeof *s->y_max, err);
      if (!s->t_max || !s->y_max) {
        s->max_cap = 0;
        return GR_E_NOMEM;
      }
    }
    for (size_t i = 0; i < n; ++i) {
      s->y_max[2 * i] = sim->values[i * stride * np];
      s->y_max[2 * i + 1] = has_rate ? sim->values[i * stride * np + 1] : NAN;
    }
  } else {
    if (s->max_cap < 2 * sim->n_samples) {
      free(s->t_max);
      free(s->y_max);
      s->max_cap = 2 * sim->n_samples;
      s->t_max = gr_calloc(s->max_cap, sizeof *s->t_max, err);
      s->y_max = gr_calloc(s->max_cap, sizeof *s->y_max, err);
      if (!s->t_max || !s->y_max) {
        s->max_cap = 0;
        return GR_E_NOMEM;
      }
    }
    gr_status st;
    if (has_rate) {
      st = gr_section_hyperplane(sim->t, sim->values, sim->n_samples, np, 2, 1, 0.0, -1, s->t_max, s->y_max,
                                 sim->n_samples, &n, err);
    } else {
      st = gr_section_maxima(sim->t, sim->values, sim->n_samples, np, s->t_max, s->t_max + sim->n_samples,
                             sim->n_samples, &n, err);
      for (size_t i = 0; i < n && i < sim->n_samples; ++i) {
        s->y_max[2 * i] = s->t_max[sim->n_samples + i];
        s->y_max[2 * i + 1] = NAN;
      }
    }
    if (st != GR_OK)
      return st;
    if (n > sim->n_samples)
      n = sim->n_samples;
  }
  pt->n_strobe = n;
  if (!n)
    return GR_OK;
  pt->strobe = gr_calloc(n, sizeof *pt->strobe, err);
  pt->strobe_rate = has_rate ? gr_calloc(n, sizeof *pt->strobe_rate, err) : NULL;
  if (!pt->strobe || (has_rate && !pt->strobe_rate))
    return GR_E_NOMEM;
  for (size_t i = 0; i < n; ++i) {
    pt->strobe[i] = s->y_max[2 * i];
    if (has_rate)
      pt->strobe_rate[i] = s->y_max[2 * i + 1];
  }
  return GR_OK;
}

/* Hann spectrum of the probe over the whole recorded revolutions: its named peaks and the waterfall
 * row. Leaves the spectrum in s->spec for the harmonic-grid fraction. */
static gr_status measure_spectrum(const gr_system_t *sys, const gr_model_t *model, const gr_simulation_t *sim,
                                  size_t p, const gr_sweep_request_t *req, int spr, size_t bins, scratch_t *s,
                                  gr_sweep_point_t *pt, gr_error_t *err) {
  const size_t n = sim->n_samples - 1; /* the last sample repeats the first revolution phase */
  if (n < 16)
    return GR_OK;
  if (!s->plan || gr_spectrum_plan_length(s->plan) != n) {
    gr_spectrum_plan_destroy(s->plan);
    s->plan = NULL;
    gr_status st = gr_spectrum_plan_create(n, GR_WINDOW_HANN, &s->plan, err);
    if (st != GR_OK)
      return st;
  }
  if (s->series_cap < n) {
    free(s->series);
    s->series = gr_calloc(n, sizeof *s->series, err);
    if (!s->series)
      return GR_E_NOMEM;
    s->series_cap = n;
  }
  for (size_t i = 0; i < n; ++i)
    s->series[i] = sim->values[i * sim->n_probes + p];
  const double rate = (double)spr * pt->speed / (2 * GR_PI);
  gr_status st = gr_spectrum_compute(s->plan, s->series, rate, true, &s->spec, err);
  if (st != GR_OK)
    return st;

  gr_peak_options_t po;
  gr_peak_options_default(&po);
  po.max_peaks = GR_SWEEP_PEAKS;
  gr_peak_t *peaks = NULL;
  size_t n_peaks = 0;
  st = gr_spectrum_find_peaks(&s->spec, &po, &peaks, &n_peaks, err);
  if (st != GR_OK)
    return st;
  gr_base_freq_t bases[16];
  const size_t n_bases = gr_forcing_frequencies(sys, model, pt->speed, bases, 16);
  gr_naming_options_t no;
  gr_naming_options_default(&no);
  /* A Hann main lobe is +-2 bins wide: a peak read off by up to 2 bins is still the same line. */
  no.tol_bins = 2;
  if (n_peaks && n_bases)
    st = gr_spectrum_name_peaks(&s->spec, peaks, n_peaks, bases, n_bases, &no, err);
  pt->n_peaks = n_peaks < GR_SWEEP_PEAKS ? n_peaks : GR_SWEEP_PEAKS;
  memcpy(pt->peaks, peaks, pt->n_peaks * sizeof *peaks);
  free(peaks);
  if (st != GR_OK)
    return st;

  double orders = req->waterfall_orders;
  if (!(orders > 0)) {
    orders = 10;
    for (size_t m = 0; m < model->n_meshes; ++m)
      orders = fmax(orders, 2.5 * model->meshes[m].order);
  }
  const double f_top = fmin(orders * pt->speed / (2 * GR_PI), s->spec.freq[s->spec.n_bins - 1]);
  pt->waterfall_df = f_top / (double)bins;
  pt->waterfall = gr_calloc(bins, sizeof *pt->waterfall, err);
  if (!pt->waterfall)
    return GR_E_NOMEM;
  for (size_t k = 1; k < s->spec.n_bins; ++k) {
    const size_t b = (size_t)(s->spec.freq[k] / pt->waterfall_df);
    if (b < bins)
      pt->waterfall[b] = fmax(pt->waterfall[b], s->spec.amp[k]);
  }
  return GR_OK;
}

/* The largest Lyapunov exponent from the point's final state, or NaN with the reason in the evidence
 * when the tangent run is not possible (e.g. a step beyond the RK4 stability limit). */
static double point_lambda1(const gr_system_t *sys, const gr_model_t *model, const gr_sweep_request_t *req,
                            double speed, const double *x, const double *v, char *why, size_t why_len) {
  gr_gear_lyap_request_t lr = gr_gear_lyap_request_default();
  lr.revs = req->lyapunov_revs;
  lr.transient_revs = 0;
  if (req->lyapunov_step > 0)
    lr.h = req->lyapunov_step;
  lr.x0 = x;
  lr.v0 = v;
  gr_gear_lyap_result_t res;
  gr_error_t err;
  gr_error_init(&err);
  double lambda = NAN;
  if (gr_gear_lyapunov(sys, model, speed, &lr, &res, &err) == GR_OK)
    lambda = res.exponents[0];
  else
    snprintf(why, why_len, "lambda1 not computed: %.*s", (int)why_len - 40, err.text);
  gr_gear_lyap_result_free(&res);
  return lambda;
}

/* Classifies with every indicator. The harmonic grid follows the period the samples suggest (a
 * period-2 motion puts its power on f/2), so the samples are classified once to find it. */
static void classify_point(gr_sweep_point_t *pt, const scratch_t *s, double f_section) {
  /* The samples are measured against the motion's size (1 % of the probe's peak-to-peak), so the
   * round-off and the last of the transient on a fixed point do not pass for structure. */
  gr_classify_opts_t opt = gr_classify_default_opts();
  opt.min_spread = isfinite(pt->peak_to_peak) ? 0.01 * pt->peak_to_peak : 0.0;
  /* A simulated periodic record puts all but rounding of its power on the harmonic grid, while chaos
   * under strong mesh forcing keeps most of its power at the forced harmonics (0.998 at 8000 rpm with
   * 10 um of transmission error, where K = 0.85): the fraction confirms periodicity only above 0.9999
   * and still refutes it below 0.5. */
  opt.hpf_periodic = 0.9999;
  gr_classify_result_t first, res;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_classify(pt->strobe, pt->n_strobe, 1, NULL, &opt, &first, &err) != GR_OK) {
    pt->label = GR_STATE_UNDETERMINED;
    snprintf(pt->evidence, sizeof pt->evidence, "%.*s", (int)sizeof pt->evidence - 1, err.text);
    return;
  }
  pt->k01 = zero_one_k(pt, &first);
  gr_classify_indicators_t ind = {
      .lambda1 = pt->lambda1, .k01 = pt->k01, .harmonic_power_fraction = NAN, .d2 = NAN};
  pt->harmonic_power_fraction = NAN;
  if (f_section > 0 && s->spec.n_bins) {
    const size_t n = first.period ? first.period : 1;
    pt->harmonic_power_fraction = gr_spectrum_power_on_grid(&s->spec, f_section / (double)n);
  }
  ind.harmonic_power_fraction = pt->harmonic_power_fraction;
  if (gr_classify(pt->strobe, pt->n_strobe, 1, &ind, &opt, &res, &err) == GR_OK) {
    pt->label = res.label;
    pt->period = res.period;
    snprintf(pt->evidence, sizeof pt->evidence, "%s", res.summary);
  } else {
    pt->label = GR_STATE_UNDETERMINED;
    snprintf(pt->evidence, sizeof pt->evidence, "%.*s", (int)sizeof pt->evidence - 1, err.text);
  }
}

/* Appends to the point's evidence line (truncated at its size). */
static void add_evidence(gr_sweep_point_t *pt, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add_evidence(gr_sweep_point_t *pt, const char *fmt, ...) {
  const size_t used = strlen(pt->evidence);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(pt->evidence + used, sizeof pt->evidence - used, fmt, ap);
  va_end(ap);
}

typedef struct {
  const gr_study_t *study;
  const gr_model_t *model;
  double *x, *v; /* continuation state */
  size_t n_dof;
  bool have_state;
  /* The probe and its rate (n_probes of them), then the load columns (gr__loads_probes): n_cols. */
  gr_probe_t probes[2 + 2 * (GR_SWEEP_MAX_MESHES + GR_SWEEP_MAX_BEARINGS)];
  size_t n_probes, n_cols;
  gr__static_loads_t stat; /* the static loads of the model, when stat_fresh */
  bool stat_fresh;
  gr__orbit_memo_t memo; /* the last point's orbit (method AUTO): its periods and monodromy */
} point_ctx_t;

/* Simulates one point (up to three times when its record has not settled) and measures it.
 * Returns a status only for failures that are not a property of the point (memory, bad probe). */
static gr_status run_point(point_ctx_t *c, const gr_sweep_request_t *req, size_t bins, scratch_t *s,
                           gr_sweep_point_t *pt, gr_error_t *err) {
  const gr_system_t *sys = &c->study->system;
  const gr_model_t *model = c->model;
  const bool periodic = gr_forcing_is_periodic_at(sys, model, pt->speed);
  pt->section = req->section != GR_SECTION_AUTO ? req->section
                : periodic                      ? GR_SECTION_STROBE
                                                : GR_SECTION_MAXIMA;
  /* A period asked for replaces the least common forcing period (whole revolutions). */
  const double period = req->section_revs > 0 ? fmax(1.0, round(req->section_revs))
                        : periodic            ? gr_forcing_period_revs_at(sys, model, pt->speed)
                                              : gr_forcing_period_revs(sys, model);
  if (req->section_revs > 0)
    pt->section = GR_SECTION_STROBE;
  pt->section_period_revs = pt->section == GR_SECTION_STROBE ? period : 0;
  const gr_simulate_options_t sim = {
      .transient_revs = req->transient_revs, .revs = req->revs, .samples_per_rev = req->samples_per_rev};
  gr_simulate_request_t sr = gr_simulate_request_default(pt->speed, &req->solver, &sim);
  sr.solver.interrupt = req->interrupt; /* a point in flight is abandoned, not finished */
  const int spr = gr_sweep_samples_per_rev(model, req->samples_per_rev);
  sr.transient_revs = whole_periods(req->transient_revs, period);
  sr.revs = whole_periods(req->revs, period);
  sr.samples_per_rev = spr;
  sr.x0 = c->have_state ? c->x : NULL;
  sr.v0 = c->have_state ? c->v : NULL;
  /* The probe and its rate, and the gear loads' columns (each mesh's force and contact state, each
   * bearing's fx and fy): a point's record is at most 2 + 2 (GR_SWEEP_MAX_MESHES +
   * GR_SWEEP_MAX_BEARINGS) columns wide whatever the model. */
  gr_status pst = gr_probe_lookup(sys, model, req->probe, &c->probes[0], err);
  if (pst != GR_OK)
    return req->probe[0] ? gr_error_add(err, pst, "sweep: --probe %s", req->probe) : pst;
  c->n_probes = gr_probe_rate(sys, &c->probes[0], &c->probes[1]) ? 2 : 1;
  c->n_cols = c->n_probes + gr__loads_probes(sys, model, c->probes + c->n_probes);
  if (!c->stat_fresh) {
    if ((pst = gr__loads_static(model, &c->stat, err)) != GR_OK)
      return pst;
    c->stat_fresh = true;
  }
  sr.probes = c->probes;
  sr.n_probes = c->n_cols;
  pt->lambda1 = pt->k01 = pt->harmonic_power_fraction = NAN;
  pt->from_orbit = false;
  /* Shooting stands in for the transient only where the section is the forcing's own period: then a
   * periodic orbit gives exactly the samples the simulation would settle on. */
  bool try_orbit = req->method == GR_SWEEP_METHOD_AUTO && periodic && pt->section == GR_SECTION_STROBE &&
                   !(req->section_revs > 0) && sys->n_meshes > 0;
  char orbit_note[160] = "";
  size_t strobe_period = 0;
  /* The transient check of a simulated point (method AUTO only), its buffers made here, once. */
  settle_ctx_t settle = {.n_obs = c->n_probes, .opt = gr_settle_options_default()};
  /* The check reads the probe and its rate: the load columns are not evaluated in the transient. */
  gr_transient_stop_t stop = {
      .period_revs = period, .check = transient_settled, .user = &settle, .n_values = c->n_probes};
  if (req->method == GR_SWEEP_METHOD_AUTO && pt->section == GR_SECTION_STROBE && sr.transient_revs > 0) {
    settle.cap = (size_t)floor(sr.transient_revs / period + 1e-9);
    if (s->settle_cap < 3 * settle.cap * settle.n_obs) {
      free(s->settle);
      s->settle_cap = 3 * settle.cap * settle.n_obs;
      s->settle = gr_calloc(s->settle_cap, sizeof *s->settle, err);
      if (!s->settle) {
        s->settle_cap = 0;
        return GR_E_NOMEM;
      }
    }
    settle.samples = s->settle;
    settle.lo = s->settle + settle.cap * settle.n_obs;
    settle.hi = s->settle + 2 * settle.cap * settle.n_obs;
    sr.transient_stop = &stop;
  }
  char transient_note[120] = "";
  for (int attempt = 0; attempt < 3; ++attempt) {
    gr_simulation_t sim;
    gr_error_t perr;
    gr_error_init(&perr);
    if (attempt > 0) {
      sr.transient_revs = 0;
      sr.x0 = c->x;
      sr.v0 = c->v;
    }
    bool shot = false;
    if (try_orbit && attempt == 0) {
      const gr_status os = gr__sweep_orbit_point(c->study, model, req, &sr, period, &c->memo, &sim, &shot,
                                                 &strobe_period, orbit_note, sizeof orbit_note);
      if (os != GR_OK)
        return gr_error_add(err, os, "sweep: out of memory shooting the orbit at %.1f rpm",
                            pt->speed * 60 / (2 * GR_PI));
    }
    pt->from_orbit = shot;
    gr_status ps = shot ? GR_OK : gr_simulate(sys, model, &sr, &sim, &perr);
    if (ps == GR_OK && !shot && sr.transient_stop && sim.transient_revs < sr.transient_revs)
      snprintf(transient_note, sizeof transient_note,
               "transient ended after %.0f of %.0f revolutions (Poincare samples settled)",
               sim.transient_revs, sr.transient_revs);
    else if (!shot)
      transient_note[0] = '\0';
    if (ps != GR_OK && req->interrupt && *req->interrupt) /* abandoned: not a failed point */
      return gr_error_add(err, GR_E_IO, "sweep: interrupted at %.1f rpm", pt->speed * 60 / (2 * GR_PI));
    if (ps != GR_OK) {
      pt->status = ps;
      /* Keep the head of the report: it names the point, the time and the solver. */
      snprintf(pt->message, sizeof pt->message, "%.*s", (int)sizeof pt->message - 1, perr.text);
      pt->mean = pt->rms = pt->peak_to_peak = pt->min = pt->max = NAN;
      gr__loads_fail(pt, c->stat.n_meshes, c->stat.n_bearings);
      free(pt->strobe);
      free(pt->strobe_rate);
      pt->strobe = pt->strobe_rate = NULL;
      pt->n_strobe = 0;
      c->have_state = false;
      if (ps == GR_E_NOMEM || ps == GR_E_INPUT) /* not a property of this point: stop */
        return gr_error_add(err, ps, "%s", perr.text);
      return GR_OK;
    }
    const size_t p = 0; /* the probe; its rate, when it has one, is column 1 */
    pt->mean = gr_simulation_mean(&sim, p);
    pt->rms = gr_simulation_rms(&sim, p);
    pt->peak_to_peak = gr_simulation_peak_to_peak(&sim, p);
    pt->min = sim.n_samples ? INFINITY : NAN;
    pt->max = sim.n_samples ? -INFINITY : NAN;
    for (size_t k = 0; k < sim.n_samples; ++k) {
      pt->min = fmin(pt->min, sim.values[k * sim.n_probes + p]);
      pt->max = fmax(pt->max, sim.values[k * sim.n_probes + p]);
    }
    gr__loads_measure(&sim, c->n_probes, &c->stat, pt);
    const size_t stride = (size_t)llround(period * spr);
    gr_status st = take_section(&sim, c->n_probes == 2, pt->section, stride, s, pt, err);
    free(pt->waterfall);
    pt->waterfall = NULL;
    if (st == GR_OK)
      st = measure_spectrum(sys, model, &sim, p, req, spr, bins, s, pt, err);
    memcpy(c->x, sim.x_final, c->n_dof * sizeof *c->x);
    memcpy(c->v, sim.v_final, c->n_dof * sizeof *c->v);
    c->have_state = true;
    pt->wall_seconds += sim.wall_seconds;
    gr_simulation_free(&sim);
    if (st != GR_OK)
      return st;
    const bool done = gr__sweep_settled(pt->strobe, pt->n_strobe, 0.01 * pt->peak_to_peak);
    if (!done && attempt < 2)
      continue;
    char lyap_note[200] = "";
    if (req->lyapunov_revs > 0)
      pt->lambda1 = point_lambda1(sys, model, req, pt->speed, c->x, c->v, lyap_note, sizeof lyap_note);
    const double f_section =
        pt->section == GR_SECTION_STROBE ? pt->speed / (2 * GR_PI) / pt->section_period_revs : 0;
    classify_point(pt, s, f_section);
    if (shot && !(pt->label == GR_STATE_PERIODIC && pt->period && strobe_period % pt->period == 0)) {
      /* Not what an attracting orbit records: leave the point to the simulation, from the orbit. */
      snprintf(orbit_note, sizeof orbit_note, "simulated (the orbit's record read %s)",
               gr_state_label_name(pt->label));
      try_orbit = false;
      pt->from_orbit = false;
      sr.transient_revs = whole_periods(req->transient_revs, period);
      attempt = -1;
      continue;
    }
    /* Indicators that disagree get the longer record that settledness would get. */
    if (done && pt->label == GR_STATE_UNDETERMINED && attempt < 2)
      continue;
    if (done && pt->label == GR_STATE_UNDETERMINED && attempt > 0)
      add_evidence(pt, "; still undetermined after %d longer runs", attempt);
    if (!done) {
      pt->label = GR_STATE_UNDETERMINED;
      pt->period = 0;
      snprintf(pt->evidence, sizeof pt->evidence,
               "not settled after two longer runs: the Poincare points still drift");
    } else if (pt->section == GR_SECTION_MAXIMA && pt->label == GR_STATE_PERIODIC) {
      add_evidence(pt, "; N counts maxima of the probe");
    }
    if (done && lyap_note[0])
      add_evidence(pt, "; %s", lyap_note);
    if (orbit_note[0])
      add_evidence(pt, "; %s", orbit_note);
    if (transient_note[0])
      add_evidence(pt, "; %s", transient_note);
    break;
  }
  return GR_OK;
}

static void free_built(gr_study_t *study, gr_model_t *model, bool *built) {
  if (*built) {
    gr_model_free(model);
    gr_study_free(study);
    *built = false;
  }
}

/* What the chunks of one sweep share; each chunk writes only its own points and its chunks[] entry. */
typedef struct {
  const gr_study_t *study;
  const gr_model_t *model;
  const gr_sweep_builder_t *builder;
  const gr_sweep_request_t *req;
  gr_sweep_t *out;
  gr__layout_t lay;
  gr__chunk_t *chunks;
  const char *journal; /* NULL: chunks are not kept */
  gr_sweep_progress_fn progress;
  void *user;
  pthread_mutex_t lock; /* next_pending, done, stop, the progress callback */
  size_t *pending;      /* the chunks this process computes, in sweep order */
  size_t n_pending, next_pending, done;
  bool stop;
} sweep_job_t;

static bool interrupted(const gr_sweep_request_t *req) {
  return req->interrupt && *req->interrupt;
}

/* A point that failed names its swept value (the key, for a study-key sweep) before the solver's
 * report, which names the operating point and the time. */
static void name_failed_point(const sweep_job_t *job, gr_sweep_point_t *pt) {
  if (pt->status == GR_OK || !job->builder)
    return;
  char head[400];
  const struct gr_sweep_param *o = job->req->origin;
  if (o && o->key[0])
    snprintf(head, sizeof head, "%s = %.9g%s%s: ", o->key, pt->value, o->unit[0] ? " " : "", o->unit);
  else
    snprintf(head, sizeof head, "point %.9g: ", pt->value);
  const size_t h = strlen(head) < sizeof pt->message / 2 ? strlen(head) : sizeof pt->message / 2;
  memmove(pt->message + h, pt->message, sizeof pt->message - 1 - h);
  pt->message[sizeof pt->message - 1] = '\0';
  memcpy(pt->message, head, h);
}

/* The points of one chunk, in visiting order, with continuation from point to point; the first
 * starts from the static equilibrium. */
static gr_status run_chunk(sweep_job_t *job, size_t j, gr_error_t *err) {
  const gr_sweep_request_t *req = job->req;
  const size_t n = job->lay.n;
  gr_study_t point_study;
  gr_model_t point_model;
  bool built = false;
  point_ctx_t c = {.study = job->study, .model = job->model};
  scratch_t s = {0};
  gr_status st = GR_OK;
  gr__chunk_t *info = &job->chunks[j];
  const size_t first = j * job->lay.chunk, last = first + job->lay.chunk < n ? first + job->lay.chunk : n;
  for (size_t k = first; k < last && st == GR_OK; ++k) {
    if (interrupted(req)) {
      st = gr_error_add(err, GR_E_IO, "sweep: interrupted");
      break;
    }
    const size_t i = req->direction == GR_SWEEP_UP ? k : n - 1 - k;
    gr_sweep_point_t *pt = &job->out->points[k];
    pt->value = req->values ? req->values[i] : req->from + req->step * (double)i;
    if (job->builder) {
      free_built(&point_study, &point_model, &built);
      if ((st = job->builder->build(job->builder->user, pt->value, &point_study, &point_model, err)) != GR_OK)
        break;
      built = true;
      c.stat_fresh = false; /* another model: its own static loads */
      c.study = &point_study;
      c.model = &point_model;
      pt->speed = point_study.operating.speed;
    } else {
      pt->speed = pt->value;
    }
    if (c.n_dof != c.model->n_dof) {
      /* A parameter that changes the mesh of the model (a shaft length) breaks continuation. */
      free(c.x);
      free(c.v);
      c.n_dof = c.model->n_dof;
      c.x = gr_calloc(c.n_dof, sizeof *c.x, err);
      c.v = gr_calloc(c.n_dof, sizeof *c.v, err);
      c.have_state = false;
      if (!c.x || !c.v) {
        st = GR_E_NOMEM;
        break;
      }
    }
    if (k == first)
      info->period_revs = gr_forcing_strobe_revs(&c.study->system, c.model, pt->speed);
    st = run_point(&c, req, job->lay.bins, &s, pt, err);
    name_failed_point(job, pt);
    if (st == GR_OK && k == first && c.n_probes) {
      snprintf(info->unit, sizeof info->unit, "%s", c.probes[0].unit);
      snprintf(info->rate_unit, sizeof info->rate_unit, "%s", c.n_probes == 2 ? c.probes[1].unit : "");
    }
    pthread_mutex_lock(&job->lock);
    const size_t done = ++job->done;
    if (st == GR_OK && job->stop)
      st = gr_error_add(err, GR_E_IO, "sweep: stopped");
    if (st == GR_OK && job->progress && job->progress(job->user, done, n, pt)) {
      job->stop = true;
      st = gr_error_add(err, GR_E_IO, "sweep: stopped after %zu of %zu points", done, n);
    }
    pthread_mutex_unlock(&job->lock);
  }
  free_built(&point_study, &point_model, &built);
  scratch_free(&s);
  free(c.x);
  free(c.v);
  gr__orbit_memo_free(&c.memo);
  return st;
}

/* Once a chunk is journalled (or received), its samples may leave memory. */
static gr_status spill_chunk(sweep_job_t *job, size_t j, gr_error_t *err) {
  const size_t first = j * job->lay.chunk;
  const size_t last = first + job->lay.chunk < job->lay.n ? first + job->lay.chunk : job->lay.n;
  return gr__spill_points(job->out, first, last, err);
}

/* A worker takes the next chunk until none is left; which worker runs a chunk changes nothing in it.
 * A finished chunk goes to the journal before the next one starts. */
static void *sweep_worker(void *arg) {
  sweep_job_t *job = arg;
  for (;;) {
    pthread_mutex_lock(&job->lock);
    const bool go = job->next_pending < job->n_pending && !job->stop && !interrupted(job->req);
    const size_t j = go ? job->pending[job->next_pending++] : SIZE_MAX;
    pthread_mutex_unlock(&job->lock);
    if (j == SIZE_MAX)
      return NULL;
    gr__chunk_t *c = &job->chunks[j];
    gr_error_init(&c->err);
    c->status = run_chunk(job, j, &c->err);
    if (c->status == GR_OK && job->journal)
      c->status = gr__journal_save(job->journal, &job->lay, j, c, job->out->points, &c->err);
    if (c->status == GR_OK)
      c->status = spill_chunk(job, j, &c->err);
    c->have = true;
    if (c->status != GR_OK) {
      pthread_mutex_lock(&job->lock);
      job->stop = true;
      pthread_mutex_unlock(&job->lock);
    }
  }
}

static gr_status check_request(const gr_sweep_builder_t *builder, const gr_sweep_request_t *req,
                               size_t *n_out, gr_error_t *err) {
  if (req->values) {
    for (size_t i = 0; i < req->n_values; ++i)
      if (!isfinite(req->values[i]) || (i > 0 && !(req->values[i] > req->values[i - 1])) ||
          (!builder && !(req->values[i] > 0)))
        return gr_error_add(err, GR_E_INPUT, "sweep: value %zu (%g) of the list: the values must increase%s",
                            i, req->values[i], builder ? "" : " and be positive speeds");
    if (!req->n_values)
      return gr_error_add(err, GR_E_INPUT, "sweep: an empty list of values");
  } else if (!(req->step > 0) || !(req->to >= req->from) || (!builder && !(req->from > 0))) {
    return gr_error_add(err, GR_E_INPUT, "sweep: need from <= to and step > 0%s (got %g, %g, %g)",
                        builder ? "" : " and a positive speed", req->from, req->to, req->step);
  }
  const size_t n = req->values ? req->n_values : (size_t)floor((req->to - req->from) / req->step + 1e-9) + 1;
  if (n > 100000)
    return gr_error_add(err, GR_E_INPUT, "sweep: %zu points; at most 100000", n);
  if (req->samples_per_rev < 4)
    return gr_error_add(err, GR_E_INPUT, "sweep: samples_per_rev %d; at least 4", req->samples_per_rev);
  if (req->jobs < 0 || req->jobs > 256)
    return gr_error_add(err, GR_E_INPUT, "sweep: %d jobs; 1 to 256 (0 = 1)", req->jobs);
  *n_out = n;
  return GR_OK;
}

/* Another process can rebuild the sweep only from a study file, and only with the study-key builder
 * of that same origin (or none, for a speed sweep). */
static bool portable(const gr_sweep_builder_t *builder, const gr_sweep_request_t *req) {
  if (!req->origin || !req->origin->study_path || !req->origin->study_path[0])
    return false;
  if (!builder)
    return !req->origin->key[0];
  return builder->build == gr_sweep_param_build && builder->user == (const void *)req->origin &&
         req->origin->key[0];
}

/* Runs the pending chunks on the calling thread and up to jobs - 1 more. */
static void run_pending(sweep_job_t *job) {
  pthread_mutex_init(&job->lock, NULL);
  size_t workers = job->req->jobs > 1 ? (size_t)job->req->jobs : 1;
  if (workers > job->n_pending)
    workers = job->n_pending ? job->n_pending : 1;
  pthread_t threads[256];
  size_t started = 0;
  for (; started + 1 < workers; ++started)
    if (pthread_create(&threads[started], NULL, sweep_worker, job) != 0)
      break; /* fewer threads: the calling thread still takes every chunk that is left */
  sweep_worker(job);
  for (size_t t = 0; t < started; ++t)
    pthread_join(threads[t], NULL);
  pthread_mutex_destroy(&job->lock);
}

/* Reports the points of chunks that were not computed here (journal, other ranks) to the progress
 * callback, so its count still reaches the total. */
static void report_chunk(sweep_job_t *job, size_t j) {
  if (!job->progress)
    return;
  const size_t first = j * job->lay.chunk,
               last = first + job->lay.chunk < job->lay.n ? first + job->lay.chunk : job->lay.n;
  for (size_t k = first; k < last; ++k)
    job->progress(job->user, ++job->done, job->lay.n, &job->out->points[k]);
}

/* Rank 0 collects every other rank's chunks; the other ranks send theirs. */
static gr_status exchange(sweep_job_t *job, int rank, int size, gr_error_t *err) {
  gr__buf_t mine = {0}, all = {0};
  if (rank > 0)
    for (size_t j = (size_t)rank; j < job->lay.n_chunks; j += (size_t)size)
      if (job->chunks[j].have)
        gr__chunk_encode(&mine, &job->lay, j, &job->chunks[j], job->out->points);
  if (mine.failed) {
    gr__buf_free(&mine);
    mine = (gr__buf_t){0}; /* rank 0 then finds the chunks missing and says so */
  }
  gr_status st = gr__dist_gather(job->req->dist, &mine, rank == 0 ? &all : NULL, err);
  gr__reader_t r = {all.data, all.len, 0, false};
  while (st == GR_OK && rank == 0 && r.pos < r.len) {
    const size_t j = gr__chunk_decode(&r, &job->lay, job->chunks, job->out->points);
    if (j == SIZE_MAX) {
      st = gr_error_add(err, GR_E_INTERNAL, "sweep: a damaged chunk record from another rank");
      break;
    }
    report_chunk(job, j);
    st = spill_chunk(job, j, err);
  }
  gr__buf_free(&mine);
  gr__buf_free(&all);
  return st;
}

/* Chunks are owned round-robin by rank; an owned chunk already in the journal is read back instead of
 * computed. */
static gr_status plan_chunks(sweep_job_t *job, int rank, int size, gr_error_t *err) {
  job->pending = gr_calloc(job->lay.n_chunks ? job->lay.n_chunks : 1, sizeof *job->pending, err);
  if (!job->pending)
    return GR_E_NOMEM;
  for (size_t j = (size_t)rank; j < job->lay.n_chunks; j += (size_t)size) {
    if (job->journal && job->req->resume &&
        gr__journal_load(job->journal, &job->lay, j, job->chunks, job->out->points) &&
        job->chunks[j].status == GR_OK) {
      ++job->out->resumed_chunks;
      if (rank == 0)
        report_chunk(job, j);
      gr_status st = spill_chunk(job, j, err);
      if (st != GR_OK)
        return st;
      continue;
    }
    job->pending[job->n_pending++] = j;
  }
  return GR_OK;
}

/* The first failing chunk in sweep order reports; a later one may only have been stopped by it. */
static gr_status sweep_status(const sweep_job_t *job, gr_error_t *err) {
  for (size_t j = 0; j < job->lay.n_chunks; ++j) {
    const gr__chunk_t *c = &job->chunks[j];
    if (c->have && c->status != GR_OK)
      return gr_error_add(err, c->status, "%s", c->err.text);
  }
  for (size_t j = 0; j < job->lay.n_chunks; ++j)
    if (!job->chunks[j].have)
      return gr_error_add(err, GR_E_INTERNAL, "sweep: chunk %zu of %zu was not computed", j,
                          job->lay.n_chunks);
  return GR_OK;
}

gr_status gr_sweep_run(const gr_study_t *study, const gr_model_t *model, const gr_sweep_builder_t *builder,
                       const gr_sweep_request_t *req, gr_sweep_progress_fn progress, void *user,
                       gr_sweep_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  size_t n = 0;
  gr_status st = check_request(builder, req, &n, err);
  if (st != GR_OK)
    return st;
  const bool from_file = portable(builder, req);
  sweep_job_t job = {.study = study,
                     .model = model,
                     .builder = builder,
                     .req = req,
                     .out = out,
                     .lay = {.n = n,
                             .chunk = req->chunk_size ? req->chunk_size : 8,
                             .bins = req->waterfall_bins ? req->waterfall_bins : 256},
                     .progress = progress,
                     .user = user};
  job.lay.n_chunks = (n + job.lay.chunk - 1) / job.lay.chunk;
  if (from_file && req->journal && gr__journal_key(req, req->origin, job.lay.key))
    job.journal = req->journal;
  const int size = from_file ? gr_dist_size(req->dist) : 1, rank = size > 1 ? gr_dist_rank(req->dist) : 0;
  out->points = gr_calloc(n, sizeof *out->points, err);
  job.chunks = gr_calloc(job.lay.n_chunks, sizeof *job.chunks, err);
  if (!out->points || !job.chunks) {
    free(out->points);
    out->points = NULL;
    free(job.chunks);
    if (size > 1 && rank > 0) { /* rank 0 waits for this rank's share: it gets none */
      gr__buf_t none = {0};
      gr__dist_gather(req->dist, &none, NULL, err);
    }
    return GR_E_NOMEM;
  }
  out->n_points = n;
  out->waterfall_bins = job.lay.bins;
  out->n_chunks = job.lay.n_chunks;
  snprintf(out->probe, sizeof out->probe, "%s", req->probe);
  gr__loads_count(model, &out->n_mesh_loads, &out->n_bearing_loads);
  for (size_t m = 0; m < out->n_mesh_loads; ++m)
    snprintf(out->mesh_names[m], sizeof out->mesh_names[m], "%s", study->system.meshes[m].name);
  for (size_t b = 0; b < out->n_bearing_loads; ++b)
    snprintf(out->bearing_names[b], sizeof out->bearing_names[b], "%s", study->system.bearings[b].name);
  /* Only the process that keeps the result spills; serving ranks send their chunks from memory. */
  if (req->spill && rank == 0)
    st = gr__spill_open(out, err);
  bool sent = false;
  if (st == GR_OK && size > 1 && rank == 0) {
    gr__buf_t msg = {0};
    gr__job_encode(&msg, req, builder != NULL);
    st = msg.failed ? gr_error_add(err, GR_E_NOMEM, "sweep: out of memory")
                    : gr__dist_send_job(req->dist, &msg, err);
    sent = st == GR_OK;
    gr__buf_free(&msg);
  }
  if (st == GR_OK)
    st = plan_chunks(&job, rank, size, err);
  if (st == GR_OK)
    run_pending(&job);
  /* Once the ranks have the job, every one of them joins the exchange whatever happened here. */
  if (size > 1 && (rank > 0 || sent)) {
    const gr_status xs = exchange(&job, rank, size, err);
    if (st == GR_OK)
      st = xs;
  }
  if (st == GR_OK && rank == 0)
    st = sweep_status(&job, err);
  if (st == GR_OK) {
    out->strobe_period_revs = job.chunks[0].period_revs;
    snprintf(out->unit, sizeof out->unit, "%s", job.chunks[0].unit);
    snprintf(out->rate_unit, sizeof out->rate_unit, "%s", job.chunks[0].rate_unit);
  }
  free(job.pending);
  free(job.chunks);
  if (st != GR_OK)
    gr_sweep_free(out);
  return st;
}

void gr_sweep_free(gr_sweep_t *sweep) {
  if (!sweep)
    return;
  for (size_t i = 0; i < sweep->n_points; ++i) {
    GR_FREE_ALL(sweep->points[i].strobe, sweep->points[i].strobe_rate, sweep->points[i].waterfall);
  }
  free(sweep->points);
  gr__spill_close(sweep);
  memset(sweep, 0, sizeof *sweep);
}
