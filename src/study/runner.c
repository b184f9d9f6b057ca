/* The study runner: the base case and every variant in full, and the base's snapshots, into one result
 * (study.h). It computes and does not format; report/ writes the result. */
#include "gearrotor/study.h"

#include "gearrotor/classify.h"
#include "gearrotor/config.h"
#include "gearrotor/gear_orbit.h"
#include "linear_internal.h"
#include "sweep_internal.h"

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* API 684's widest margins (below and above the range) for 1X, whatever the damping. */
#define API_MARGIN_BELOW 0.16
#define API_MARGIN_ABOVE 0.26
/* Campbell speeds when the study gives no step. */
#define CAMPBELL_DEFAULT_SPEEDS 100

typedef struct {
  const gr_study_options_t *opt;
  const char *study_path;
  gr_study_result_t *res;
} runner_t;

/* Progress on stderr unless --quiet; titles, names and messages in it come from files anyone may write,
 * so they are printed safe. */
#define say(r, ...) GR_SAY_UNLESS((r)->opt->quiet, "run: ", __VA_ARGS__)

static void timing(runner_t *r, double t0, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void timing(runner_t *r, double t0, const char *fmt, ...) {
  gr_study_result_t *res = r->res;
  if (res->n_timings == GR_STUDY_MAX_TIMINGS)
    return;
  gr_study_timing_t *t = &res->timings[res->n_timings++];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(t->stage, sizeof t->stage, fmt, ap);
  va_end(ap);
  t->seconds = gr_monotonic_seconds() - t0;
}

static bool is_speed(const gr_sweep_spec_t *spec) {
  return !strcmp(spec->param, "speed") || !strcmp(spec->param, "operating.speed");
}

/* The unit a non-speed sweep's values are written in, as the study file gives them ("deg" of
 * "10 deg"). */
static const char *study_unit(const gr_sweep_spec_t *spec) {
  const char *text = spec->n_values ? spec->values_text[0] : spec->from_text;
  char *end;
  strtod(text, &end);
  while (*end == ' ')
    ++end;
  return end;
}

double gr_study_sweep_display(const gr_study_sweep_t *sweep, double value) {
  return value * sweep->display_scale;
}

/* ---- modes and the Campbell diagram ---- */

/* The separation a line's critical speeds are judged by, as a fraction, above the range. */
static double line_margin(const gr_excitation_t *e, double order_margin) {
  return e->kind == GR_EXCITATION_SHAFT && e->harmonic == 1 ? API_MARGIN_ABOVE : order_margin;
}

/* The order margin of the study: the widest its separation criteria ask (the default without one). */
static double study_order_margin(const gr_study_t *study) {
  double m = -1;
  for (size_t i = 0; i < study->n_criteria; ++i)
    if (study->criteria[i].kind == GR_CRITERION_SEPARATION_MARGIN)
      m = fmax(m, study->criteria[i].order_margin);
  return m >= 0 ? m : GR_ORDER_MARGIN_DEFAULT;
}

/* Ascending speeds from..to by step, the last at or above `to`, with `extra` inserted where it is not on
 * the grid already. */
static gr_status campbell_speeds(double from, double to, double step, double extra, double **out,
                                 size_t *n_out, gr_error_t *err) {
  const size_t n = (size_t)ceil((to - from) / step - 1e-9) + 1;
  double *s = gr_calloc(n + 1, sizeof *s, err);
  if (!s)
    return GR_E_NOMEM;
  size_t k = 0;
  bool placed = !(extra >= from) || extra > from + step * (double)(n - 1);
  for (size_t i = 0; i < n; ++i) {
    const double v = from + step * (double)i;
    if (!placed && fabs(v - extra) <= 1e-9 * fmax(1.0, extra))
      placed = true;
    else if (!placed && extra < v) {
      s[k++] = extra;
      placed = true;
    }
    s[k++] = v;
  }
  *out = s;
  *n_out = k;
  return GR_OK;
}

static gr_status case_modal(runner_t *r, gr_study_case_t *c, gr_error_t *err) {
  const gr_analyses_t *a = &c->study.analyses;
  gr_study_modal_t *m = &c->modal;
  if (!a->modes && !a->campbell)
    return GR_OK;
  const double t0 = gr_monotonic_seconds();
  const gr_operating_t *op = &c->study.operating;
  m->speed = a->modes_speed > 0 ? a->modes_speed : op->speed;
  m->n_min = op->speed_min > 0 ? op->speed_min : op->speed;
  m->n_max = op->speed_max > 0 ? op->speed_max : op->speed;
  m->order_margin = study_order_margin(&c->study);
  gr_excitation_t exc[GR_MAX_EXCITATIONS];
  const size_t n_exc = gr_excitations(&c->model, exc, GR_MAX_EXCITATIONS);
  /* What the lines reach in frequency: every mode below is one a margin can bring into play. */
  double f_need = 0;
  for (size_t e = 0; e < n_exc; ++e) {
    const double f = exc[e].order * m->n_max * (1 + line_margin(&exc[e], m->order_margin)) / (2 * GR_PI);
    if (f > f_need) {
      f_need = f;
      m->top_excitation = e;
    }
  }
  m->count_requested = a->modes_count > 0 ? (size_t)a->modes_count : 10;
  /* A large model gets its lowest modes only: those the lines reach and the count asked for. */
  gr_status st = gr_modal_solve_lowest(&c->model, m->speed, m->count_requested, f_need, &m->modes, err);
  if (st != GR_OK)
    return st;
  m->have_modes = true;
  if (!(m->mesh_energy = gr_calloc(m->modes.n_modes ? m->modes.n_modes : 1, sizeof *m->mesh_energy, err)))
    return GR_E_NOMEM;
  for (size_t k = 0; k < m->modes.n_modes; ++k)
    m->mesh_energy[k] = gr_mode_mesh_energy(&c->model, &m->modes, k);
  if (m->modes.complete_hz < f_need)
    say(r,
        "warning: %s: the modes are complete up to %.0f Hz only, short of the %.0f Hz the excitations "
        "reach: the roots above crowd (Rayleigh beta or strong damping makes them overdamped)",
        c->name, m->modes.complete_hz, f_need);
  size_t below = 0, flexible = 0;
  for (size_t k = 0; k < m->modes.n_modes; ++k)
    if (!m->modes.modes[k].rigid) {
      ++flexible;
      below += m->modes.modes[k].f_hz <= f_need;
    }
  /* Every mode the lines reach, and the first one beyond, to show where the reach ends. */
  m->n_listed = below + 1 > m->count_requested ? below + 1 : m->count_requested;
  if (m->n_listed > flexible)
    m->n_listed = flexible;
  if (a->modes)
    timing(r, t0, "modes (%s)", c->name);

  if (!a->campbell)
    return GR_OK;
  const double t1 = gr_monotonic_seconds();
  m->from_requested = a->campbell_from;
  m->to_requested = a->campbell_to > 0 ? a->campbell_to : 1.2 * m->n_max;
  const double widest_above = fmax(API_MARGIN_ABOVE, m->order_margin),
               widest_below = fmax(API_MARGIN_BELOW, m->order_margin);
  m->from = fmax(0.0, fmin(m->from_requested, m->n_min / (1 + widest_below)));
  /* The modes speed is in the grid too: the tracks take their numbers there. */
  m->from = fmin(m->from, m->speed);
  m->to = fmax(fmax(m->to_requested, m->n_max * (1 + widest_above)), m->speed);
  const double step = a->campbell_step > 0
                          ? a->campbell_step
                          : (m->to_requested - m->from_requested) / (CAMPBELL_DEFAULT_SPEEDS - 1);
  double *speeds = NULL;
  size_t n = 0;
  if ((st = campbell_speeds(m->from, m->to, step, m->speed, &speeds, &n, err)) != GR_OK)
    return st;
  m->to = speeds[n - 1];
  const size_t count = a->campbell_count > 0 ? (size_t)a->campbell_count : m->count_requested;
  say(r, "Campbell diagram of %s: %zu speeds, %zu tracks at least, every mode below %.0f Hz", c->name, n,
      count, f_need);
  st = gr_campbell_cover(&c->model, speeds, n, count, f_need, exc, n_exc, &m->campbell, &m->cover, err);
  free(speeds);
  if (st != GR_OK)
    return st;
  m->have_campbell = true;
  if ((st = gr_campbell_number(&m->campbell, &m->modes, err)) != GR_OK)
    return st;
  const size_t nc = m->campbell.n_critical;
  m->separation = gr_calloc(nc ? nc : 1, sizeof *m->separation, err);
  if (!m->separation)
    return GR_E_NOMEM;
  for (size_t k = 0; k < nc; ++k)
    gr_separation_judge(&m->campbell, &m->campbell.critical[k], m->n_min, m->n_max, m->order_margin,
                        &m->separation[k]);
  /* Stability against speed: each track's smallest log decrement and onset of instability. */
  const size_t nt = m->campbell.n_tracks ? m->campbell.n_tracks : 1;
  m->stability = gr_calloc(nt, sizeof *m->stability, err);
  m->stability_range = gr_calloc(nt, sizeof *m->stability_range, err);
  if (!m->stability || !m->stability_range)
    return GR_E_NOMEM;
  for (size_t t = 0; t < m->campbell.n_tracks; ++t) {
    gr_campbell_stability(&m->campbell, t, &m->stability[t]);
    gr_campbell_stability_in(&m->campbell, t, m->n_min, m->n_max, &m->stability_range[t]);
  }
  timing(r, t1, "Campbell diagram (%s)", c->name);
  m->campbell_seconds = gr_monotonic_seconds() - t1;
  return GR_OK;
}

/* ---- the unbalance response ---- */

/* Speeds of the response when the study gives no step. */
#define RESPONSE_DEFAULT_SPEEDS 400

static gr_status case_response(runner_t *r, gr_study_case_t *c, gr_error_t *err) {
  const gr_analyses_t *a = &c->study.analyses;
  gr_study_response_t *u = &c->response;
  if (!a->response)
    return GR_OK;
  const double t0 = gr_monotonic_seconds();
  const gr_operating_t *op = &c->study.operating;
  u->range_from = op->speed_min > 0 ? op->speed_min : op->speed;
  u->range_to = op->speed_max > 0 ? op->speed_max : op->speed;
  u->from = a->response_from;
  u->to = a->response_to > 0 ? a->response_to : 1.2 * u->range_to;
  u->step = a->response_step > 0 ? a->response_step : (u->to - u->from) / (RESPONSE_DEFAULT_SPEEDS - 1);
  /* The grid of `gearrotor response --from --to --step`: from + k step up to to. */
  const size_t n = (size_t)floor((u->to - u->from) / u->step + 1e-9) + 1;
  const gr_system_t *sys = &c->study.system;
  size_t np = 0;
  size_t dofs[GR_MAX_RESPONSE_PROBES];
  gr_status st = GR_OK;
  for (size_t g = 0; a->n_response_probes == 0 && g < sys->n_gears && np + 2 <= GR_MAX_RESPONSE_PROBES; ++g)
    for (int k = 0; k < 2 && st == GR_OK; ++k) {
      char name[GR_NAME_MAX + 8];
      snprintf(name, sizeof name, "%s.%s", sys->gears[g].name, k ? "y" : "x");
      st = gr_probe_lookup(sys, &c->model, name, &u->probes[np], err);
      dofs[np] = u->probes[np].index;
      ++np;
    }
  for (size_t p = 0; st == GR_OK && p < a->n_response_probes; ++p) {
    st = gr_probe_lookup(sys, &c->model, a->response_probes[p], &u->probes[np], err);
    dofs[np] = u->probes[np].index;
    ++np;
  }
  if (st != GR_OK)
    return st;
  /* The test unbalance, or the machine's: the model the sweeps integrate keeps its own. */
  st = gr_response_unbalance(&c->study, &c->model, &u->unbalance, err);
  if (st != GR_OK)
    return st;
  if (u->unbalance.n == 0)
    return gr_error_add(
        err, GR_E_INPUT,
        "%s:%d:%d: error: analyses.response: %s has no unbalance (%s): give analyses.response.unbalance "
        "(e.g. {grade: G2.5}) or set gears.%s.eccentricity",
        a->response_src.file, a->response_src.line, a->response_src.column, c->name,
        a->response_unbalance == GR_RESPONSE_UNBALANCE_MACHINE ? "no gear with an eccentricity"
                                                               : "its test unbalance is zero at every gear",
        sys->n_gears ? sys->gears[0].name : "GEAR");
  const gr_model_t forced = gr_response_unbalance_model(&c->model, &u->unbalance);
  double *speeds = gr_calloc(n, sizeof *speeds, err);
  if (!speeds)
    return GR_E_NOMEM;
  for (size_t s = 0; s < n; ++s)
    speeds[s] = u->from + u->step * (double)s;
  say(r, "unbalance response of %s: %zu speeds, %zu probes; %s", c->name, n, np, u->unbalance.text);
  /* Every bearing's radial coefficients as K and C carry them (gr__add_bearing: kxx .. kyy for every
   * law, the in-contact stiffness of a nonlinear one; cxx .. cyy): the dynamic load from the same
   * solve. */
  const size_t nb = sys->n_bearings;
  u->bearing_coef = gr_calloc(nb + 1, sizeof *u->bearing_coef, err);
  u->bearing_max_index = gr_calloc(nb + 1, sizeof *u->bearing_max_index, err);
  u->bearing_range_max_index = gr_calloc(nb + 1, sizeof *u->bearing_range_max_index, err);
  if (!u->bearing_coef || !u->bearing_max_index || !u->bearing_range_max_index) {
    free(speeds);
    return GR_E_NOMEM;
  }
  for (size_t b = 0; b < nb; ++b) {
    const gr_bearing_t *bb = &sys->bearings[b];
    u->bearing_coef[b] = (gr_bearing_coef_t){.node = c->model.bearing_node[b],
                                             .k = {bb->kxx, bb->kxy, bb->kyx, bb->kyy},
                                             .c = {bb->cxx, bb->cxy, bb->cyx, bb->cyy}};
  }
  st = gr_unbalance_response_bearings(&forced, speeds, n, dofs, np, u->bearing_coef, nb, &u->r, err);
  free(speeds);
  if (st != GR_OK)
    return st;
  const double lo = u->range_from - 1e-9 * fmax(1, u->range_from),
               hi = u->range_to + 1e-9 * fmax(1, u->range_to);
  for (size_t b = 0; b < nb; ++b) {
    size_t *in = &u->bearing_range_max_index[b];
    *in = SIZE_MAX;
    for (size_t s = 0; s < n; ++s) {
      const double v = u->r.bearing_load_peak[s * nb + b];
      if (v > u->r.bearing_load_peak[u->bearing_max_index[b] * nb + b])
        u->bearing_max_index[b] = s;
      if (u->r.speeds[s] >= lo && u->r.speeds[s] <= hi &&
          (*in == SIZE_MAX || v > u->r.bearing_load_peak[*in * nb + b]))
        *in = s;
    }
  }
  u->have = true;
  const size_t nc = u->r.n_components, npc = np * nc;
  u->peaks = gr_calloc(npc ? npc * GR_STUDY_RESPONSE_PEAKS : 1, sizeof *u->peaks, err);
  u->n_peaks = gr_calloc(npc ? npc : 1, sizeof *u->n_peaks, err);
  u->max_index = gr_calloc(np ? np : 1, sizeof *u->max_index, err);
  double *curve = gr_calloc(n, sizeof *curve, err);
  if (!u->peaks || !u->n_peaks || !u->max_index || !curve) {
    free(curve);
    return GR_E_NOMEM;
  }
  for (size_t p = 0; p < np; ++p) {
    for (size_t s = 1; s < n; ++s)
      if (u->r.peak[s * np + p] > u->r.peak[u->max_index[p] * np + p])
        u->max_index[p] = s;
    for (size_t k = 0; k < nc; ++k) {
      for (size_t s = 0; s < n; ++s)
        curve[s] = cabs(u->r.amplitude[(s * nc + k) * np + p]);
      const size_t pc = p * nc + k;
      u->n_peaks[pc] =
          n >= 3 ? gr_amplification_factors(u->r.speeds, curve, n, &u->peaks[pc * GR_STUDY_RESPONSE_PEAKS],
                                            GR_STUDY_RESPONSE_PEAKS)
                 : 0;
    }
  }
  free(curve);
  timing(r, t0, "unbalance response (%s)", c->name);
  u->seconds = gr_monotonic_seconds() - t0;
  return GR_OK;
}

/* ---- sweeps ---- */

typedef struct {
  const runner_t *r;
  const char *tag; /* "sweep NAME" or "map NAME" (with /VARIANT) */
  double started;
} progress_t;

/* On a terminal a bar with the time left, redrawn in place; in a log (CI) one plain line per point. */
static int sweep_progress(void *user, size_t done, size_t total, const gr_sweep_point_t *pt) {
  const progress_t *p = user;
  if (p->r->opt->quiet)
    return 0;
  char lab[48];
  gr_state_text(pt->label, pt->period, 0, lab, sizeof lab);
  if (pt->status != GR_OK)
    say(p->r, "%s%s: FAILED %s", isatty(STDERR_FILENO) ? "\n" : "", p->tag, pt->message);
  if (!isatty(STDERR_FILENO)) {
    say(p->r, "%s %zu/%zu at %.0f rpm: %s", p->tag, done, total, pt->speed * GR_RPM_PER_RAD_S,
        pt->status == GR_OK ? lab : "FAILED");
    return 0;
  }
  const double elapsed = gr_monotonic_seconds() - p->started,
               left = elapsed / (double)done * (double)(total - done);
  char bar[31];
  const size_t filled = total ? 30 * done / total : 30;
  for (size_t i = 0; i < 30; ++i)
    bar[i] = i < filled ? '#' : '.';
  bar[30] = '\0';
  fprintf(stderr, "\rrun: %-26.26s [%s] %zu/%zu  %d:%02d left  (%.0f rpm: %-14s)", p->tag, bar, done, total,
          (int)(left / 60), (int)fmod(left, 60), pt->speed * GR_RPM_PER_RAD_S,
          pt->status == GR_OK ? lab : "FAILED");
  if (done == total)
    fputc('\n', stderr);
  return 0;
}

/* The values a sweep spec asks for in the unit the sweep runs in (rad/s for speed, else the study's). */
static void spec_range(const gr_sweep_spec_t *spec, bool speed, double *from, double *to, double *step,
                       double *list) {
  *from = speed ? spec->from : strtod(spec->from_text, NULL);
  *to = speed ? spec->to : strtod(spec->to_text, NULL);
  *step = speed ? spec->step : strtod(spec->step_text, NULL);
  if (!spec->n_values)
    return;
  for (size_t i = 0; i < spec->n_values; ++i)
    list[i] = speed ? spec->values[i] : strtod(spec->values_text[i], NULL);
  /* bands of a list span half the smallest spacing on either side */
  *step = INFINITY;
  for (size_t i = 1; i < spec->n_values; ++i)
    *step = fmin(*step, list[i] - list[i - 1]);
  if (!isfinite(*step))
    *step = 0;
  *from = list[0];
  *to = list[spec->n_values - 1];
}

static void fill_param(const runner_t *r, const gr_study_case_t *c, const gr_sweep_spec_t *spec, bool speed,
                       gr_sweep_param_t *param) {
  memset(param, 0, sizeof *param);
  param->fixed = c->n_set ? c->set : NULL;
  param->n_fixed = c->n_set;
  /* The study file and overrides also let other MPI ranks rebuild the sweep and key its journal. */
  param->study_path = r->study_path;
  if (!speed) {
    snprintf(param->unit, sizeof param->unit, "%s", study_unit(spec));
    snprintf(param->key, sizeof param->key, "%s", spec->param);
  }
}

/* Total width of the chaotic bands, in the shown unit (each band spans its points +- half a step). */
static double chaotic_width(const gr_study_sweep_t *s) {
  double w = 0;
  for (size_t i = 0; i < s->n_bands; ++i)
    if (!s->bands[i].failed && s->bands[i].label == GR_STATE_CHAOTIC)
      w += (s->bands[i].to - s->bands[i].from) * s->display_scale + s->step_display;
  return w;
}

typedef struct {
  const runner_t *r;
  const char *tag;
  double scale;
} orbit_progress_t;

static int orbit_progress(void *user, const gr_orbit_point_t *pt, const gr_orbit_diagram_t *d) {
  const orbit_progress_t *p = user;
  if (d->n_points % 10 == 1)
    say(p->r, "continuation of sweep %s: %zu orbits, at %.6g (%s, max |multiplier| %.4f)", p->tag,
        d->n_points, pt->p * p->scale, pt->stable ? "stable" : "unstable", pt->max_abs_mu);
  return 0;
}

/* The sweep's periodic orbit continued over the sweep's range with the sweep's parameter: its
 * stability and bifurcations. */
static gr_status continue_orbit(const runner_t *r, const gr_study_case_t *c, gr_study_sweep_t *s,
                                const gr_sweep_builder_t *builder, double from, double to, double step,
                                const char *tag, gr_error_t *err) {
  const gr_sweep_spec_t *spec = s->spec;
  gr_gear_orbit_opts_t go = gr_gear_orbit_opts_default();
  go.builder = builder;
  if (spec->probe[0])
    snprintf(go.probe, sizeof go.probe, "%s", spec->probe);
  gr_gear_orbit_t *g = NULL;
  double *y = NULL;
  gr_status st = gr_gear_orbit_create(&c->study, &c->model, &go, &g, err);
  if (st == GR_OK && !(y = gr_calloc(2 * c->model.n_dof, sizeof *y, err)))
    st = GR_E_NOMEM;
  /* The sweep's own transient settles the first orbit, as it settled the sweep's first point. */
  const double transient = spec->transient_revs > 0 ? spec->transient_revs : c->study.simulate.transient_revs;
  if (st == GR_OK)
    st = gr_gear_orbit_start(g, from, transient, y, err);
  if (st == GR_OK) {
    gr_orbit_problem_t pb = *gr_gear_orbit_problem(g);
    pb.p_scale = fabs(to - from) > 0 ? fabs(to - from) : 1;
    gr_orbit_cont_opts_t o = gr_orbit_cont_opts_default(from, to);
    o.periods = spec->continuation_periods > 0 ? (size_t)spec->continuation_periods : 1;
    /* Steps of the sweep's spacing at most: a bifurcation is then located between two sweep points. */
    o.ds = (step > 0 ? step : pb.p_scale / 50) / pb.p_scale;
    o.ds_max = o.ds;
    o.switch_doubling = true;
    s->orbit_period_revs = gr_gear_orbit_period_revs(g);
    orbit_progress_t pr = {r, tag, s->speed ? GR_RPM_PER_RAD_S : 1};
    st = gr_orbit_continue(&pb, y, &o, orbit_progress, &pr, &s->orbits, err);
  }
  if (st != GR_OK)
    gr_error_add(err, st, "run: sweep '%s': continuation of the periodic orbit from %g to %g failed", tag,
                 from, to);
  s->have_orbits = st == GR_OK;
  free(y);
  gr_gear_orbit_free(g);
  return st;
}

/* The ISO 6336-1 method B K_v of mesh m beside a speed sweep (gr_study_kv_iso_t): what the standard
 * estimates for the pair the time response integrates. A pair the method cannot rate (no torque, no
 * inertia) is said in the note, not an error of the study. */
static gr_status sweep_kv_iso(const gr_study_t *study, const gr_model_t *model, const gr_sweep_t *sw,
                              size_t m, gr_study_kv_iso_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  const gr_system_t *sys = &study->system;
  if (!sw->n_points)
    return GR_OK;
  const gr_mesh_t *mesh = &sys->meshes[m];
  const gr_gear_t *g1 = &sys->gears[mesh->gear1], *g2 = &sys->gears[mesh->gear2];
  const double s_drive = fabs(model->spin_ratio[sys->drive.shaft]), s_g1 = fabs(model->spin_ratio[g1->shaft]);
  if (!(sys->drive.torque != 0) || !(s_g1 > 0)) {
    snprintf(out->note, sizeof out->note, "drive.torque is 0: ISO 6336 K_v needs the transmitted load");
    return GR_OK;
  }
  out->torque = sys->drive.torque * s_drive / s_g1; /* power through the mesh: T1 w1 = T w */
  gr_kv_options_t opt;
  gr_kv_iso6336_t kv;
  gr_error_t kerr;
  gr_error_init(&kerr);
  gr_status st = gr_kv_options_default(g1, g2, GR_STUDY_KV_GRADE, &opt, &kerr);
  if (st == GR_OK)
    st = gr_kv_iso6336(g1, g2, out->torque, 0.0, &opt, &kv, &kerr);
  if (st == GR_E_NOMEM)
    return gr_error_add(err, st, "%s", kerr.text);
  if (st != GR_OK) {
    snprintf(out->note, sizeof out->note, "ISO 6336 K_v not computed: %.200s", kerr.text);
    return GR_OK;
  }
  out->resonance_speed = kv.resonance_speed / s_g1;
  out->n_s = kv.n_s;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; k < sw->n_points; ++k) {
    lo = fmin(lo, sw->points[k].speed);
    hi = fmax(hi, sw->points[k].speed);
  }
  out->kv_at_point = gr_calloc(sw->n_points, sizeof *out->kv_at_point, err);
  if (!out->kv_at_point)
    return GR_E_NOMEM;
  for (size_t k = 0; st == GR_OK && k < GR_STUDY_KV_GRID; ++k) {
    out->speed[k] = lo + (hi - lo) * (double)k / (GR_STUDY_KV_GRID - 1);
    st = gr_kv_iso6336(g1, g2, out->torque, out->speed[k] * s_g1, &opt, &kv, &kerr);
    out->kv[k] = kv.kv;
  }
  for (size_t k = 0; st == GR_OK && k < sw->n_points; ++k) {
    st = gr_kv_iso6336(g1, g2, out->torque, sw->points[k].speed * s_g1, &opt, &kv, &kerr);
    out->kv_at_point[k] = kv.kv;
  }
  if (st != GR_OK) {
    free(out->kv_at_point);
    memset(out, 0, sizeof *out);
    snprintf(out->note, sizeof out->note, "ISO 6336 K_v not computed: %.200s", kerr.text);
    return GR_OK;
  }
  out->have = true;
  return GR_OK;
}

static gr_status case_sweep(runner_t *r, gr_study_case_t *c, size_t i, gr_error_t *err) {
  const gr_sweep_spec_t *spec = &c->study.analyses.sweeps[i];
  gr_study_sweep_t *s = &c->sweeps[i];
  s->spec = spec;
  s->speed = is_speed(spec);
  snprintf(s->unit, sizeof s->unit, "%s", s->speed ? "rpm" : study_unit(spec));
  s->display_scale = s->speed ? GR_RPM_PER_RAD_S : 1;
  char tag[2 * GR_NAME_MAX + 2];
  if (c->variant)
    snprintf(tag, sizeof tag, "%s/%s", spec->name, c->name);
  else
    snprintf(tag, sizeof tag, "%s", spec->name);
  const double t0 = gr_monotonic_seconds();
  double from, to, step, list[GR_MAX_SWEEP_VALUES];
  spec_range(spec, s->speed, &from, &to, &step, list);
  s->step_display = step * s->display_scale;
  gr_sweep_param_t param;
  fill_param(r, c, spec, s->speed, &param);
  gr_sweep_request_t req = gr_sweep_request_from_spec(&c->study, spec, from, to, step);
  if (spec->n_values) {
    req.values = list;
    req.n_values = spec->n_values;
  }
  req.spill = true;
  req.jobs = r->opt->jobs;
  req.origin = &param;
  req.dist = r->opt->dist;
  req.journal = r->opt->journal;
  req.resume = r->opt->resume;
  req.interrupt = r->opt->interrupt;
  /* A speed sweep of a variant runs on the variant's own model; other keys rebuild it per point. */
  const gr_sweep_builder_t builder = {gr_sweep_param_build, &param};
  char progress_tag[sizeof tag + 8];
  snprintf(progress_tag, sizeof progress_tag, "sweep %s", tag);
  progress_t pr = {r, progress_tag, gr_monotonic_seconds()};
  gr_status st = gr_sweep_run(&c->study, &c->model, s->speed ? NULL : &builder, &req, sweep_progress, &pr,
                              &s->sweep, err);
  if (st != GR_OK)
    return st;
  for (size_t k = 0; k < s->sweep.n_points; ++k)
    c->failed_points += s->sweep.points[k].status != GR_OK;
  if (s->sweep.resumed_chunks)
    say(r, "sweep %s: %zu of %zu chunks from the journal", tag, s->sweep.resumed_chunks, s->sweep.n_chunks);
  if ((st = gr_sweep_bands(&s->sweep, &s->bands, &s->n_bands, err)) != GR_OK)
    return st;
  s->chaotic_width = chaotic_width(s);
  for (size_t m = 0; m < s->sweep.n_mesh_loads; ++m) {
    if (!s->speed) {
      snprintf(s->kv_iso[m].note, sizeof s->kv_iso[m].note,
               "not a speed sweep: ISO 6336 K_v is drawn against speed only");
      continue;
    }
    if ((st = sweep_kv_iso(&c->study, &c->model, &s->sweep, m, &s->kv_iso[m], err)) != GR_OK)
      return st;
  }
  timing(r, t0, "sweep %s", tag);
  if (spec->continuation) {
    const double t1 = gr_monotonic_seconds();
    st = continue_orbit(r, c, s, s->speed ? NULL : &builder, from, to, spec->n_values ? 0 : step, tag, err);
    timing(r, t1, "continuation %s", tag);
  }
  s->seconds = gr_monotonic_seconds() - t0;
  return st;
}

/* ---- state maps ---- */

static gr_status case_map(runner_t *r, gr_study_case_t *c, size_t i, gr_error_t *err) {
  const gr_map_spec_t *spec = &c->study.analyses.maps[i];
  char tag[2 * GR_NAME_MAX + 8];
  if (c->variant)
    snprintf(tag, sizeof tag, "map %s/%s", spec->rows.name, c->name);
  else
    snprintf(tag, sizeof tag, "map %s", spec->rows.name);
  const double t0 = gr_monotonic_seconds();
  progress_t pr = {r, tag, gr_monotonic_seconds()};
  const gr_study_map_options_t o = {.jobs = r->opt->jobs,
                                    .dist = r->opt->dist,
                                    .journal = r->opt->journal,
                                    .resume = r->opt->resume,
                                    .interrupt = r->opt->interrupt,
                                    .set = c->n_set ? c->set : NULL,
                                    .n_set = c->n_set,
                                    .progress = sweep_progress,
                                    .user = &pr};
  gr_study_map_t *m = &c->maps[i];
  gr_status st = gr_study_map_run(r->study_path, &c->study, spec, &o, m, err);
  if (st != GR_OK)
    return st;
  for (size_t row = 0; row < m->n_rows; ++row)
    for (size_t k = 0; k < m->rows[row].n_points; ++k)
      c->failed_points += m->rows[row].points[k].status != GR_OK;
  if (m->resumed_chunks)
    say(r, "%s: %zu of %zu chunks from the journal", tag, m->resumed_chunks, m->n_chunks);
  timing(r, t0, "%s", tag);
  return GR_OK;
}

/* ---- criteria ---- */

static const gr_study_sweep_t *sweep_named(const gr_study_case_t *c, const char *name) {
  for (size_t i = 0; i < c->n_sweeps; ++i)
    if (!name[0] || !strcmp(c->sweeps[i].spec->name, name))
      return &c->sweeps[i];
  return NULL;
}

static gr_status push_result(gr_study_case_t *c, const gr_criterion_result_t *res, gr_error_t *err) {
  if (c->n_criteria == sizeof c->criteria / sizeof c->criteria[0])
    return gr_error_add(err, GR_E_INPUT, "run: %s: more criterion results than %zu", c->name,
                        sizeof c->criteria / sizeof c->criteria[0]);
  c->criteria[c->n_criteria++] = *res;
  c->n_failed += !res->passed;
  return GR_OK;
}

static gr_status case_criteria(gr_study_case_t *c, gr_error_t *err) {
  const gr_system_t *sys = &c->study.system;
  for (size_t i = 0; i < c->study.n_criteria; ++i) {
    const gr_criterion_t *cr = &c->study.criteria[i];
    gr_status st = GR_OK;
    gr_criterion_result_t out;
    memset(&out, 0, sizeof out);
    const double t_eval = gr_monotonic_seconds();
    if (cr->kind == GR_CRITERION_MAX_UNBALANCE_RESPONSE) {
      const gr_study_response_t *u = &c->response;
      if (!u->have)
        return gr_error_add(err, GR_E_INPUT,
                            "%s:%d:%d: error: criteria[%zu]: max_unbalance_response needs analyses.response",
                            cr->src.file, cr->src.line, cr->src.column, i);
      const char *names[GR_MAX_RESPONSE_PROBES], *units[GR_MAX_RESPONSE_PROBES];
      size_t probe = SIZE_MAX;
      for (size_t p = 0; p < u->r.n_probes; ++p) {
        names[p] = u->probes[p].name;
        units[p] = u->probes[p].unit;
        if (cr->probe[0] && !strcmp(cr->probe, u->probes[p].name))
          probe = p;
      }
      if (cr->probe[0] && probe == SIZE_MAX)
        return gr_error_add(err, GR_E_INPUT,
                            "%s:%d:%d: error: criteria[%zu].probe: '%s' is not a probe of analyses.response",
                            cr->probe_src.file, cr->probe_src.line, cr->probe_src.column, i, cr->probe);
      /* limit: api617: L_v / 2 (0-peak) from the operating range's top as N_mc (criteria.h). */
      const double lv = cr->limit_api617 ? gr_api617_limit_pp(u->range_to) : NAN;
      if (cr->limit_api617 && !isfinite(lv))
        return gr_error_add(err, GR_E_INPUT,
                            "%s:%d:%d: error: criteria[%zu].limit: api617 needs a maximum continuous speed: "
                            "give operating.range (its top is N_mc) or operating.speed",
                            cr->src.file, cr->src.line, cr->src.column, i);
      st = gr_criterion_max_unbalance_response(&u->r, names, units, probe, cr->from, cr->to,
                                               cr->limit_api617 ? lv / 2 : cr->limit, &out, err);
      if (st == GR_OK && cr->limit_api617) {
        char more[300];
        snprintf(more, sizeof more,
                 "; limit api617: L_v = 25.4 um x min(1, sqrt(12000 / %.0f rpm)) = %.3g um peak-to-peak at "
                 "N_mc = the operating range's top, judged 0-peak as L_v / 2 (an API 617-style option, not a "
                 "certified API check)",
                 u->range_to * GR_RPM_PER_RAD_S, lv * 1e6);
        const size_t used = strlen(out.detail);
        if (used + 1 < sizeof out.detail)
          snprintf(out.detail + used, sizeof out.detail - used, "%s", more);
        snprintf(out.limit, sizeof out.limit, "<= %.3g um (api617)", lv / 2 * 1e6);
      }
      out.seconds = u->seconds + (gr_monotonic_seconds() - t_eval);
      if (st == GR_OK)
        st = push_result(c, &out, err);
      if (st != GR_OK)
        return st;
      continue;
    }
    if (cr->kind == GR_CRITERION_MIN_LOG_DEC) {
      if (!c->modal.have_campbell)
        return gr_error_add(err, GR_E_INPUT,
                            "%s:%d:%d: error: criteria[%zu]: min_log_dec needs analyses.campbell",
                            cr->src.file, cr->src.line, cr->src.column, i);
      st = gr_criterion_min_log_dec(&c->modal.campbell, cr->from, cr->to, cr->limit, &out, err);
      out.seconds = c->modal.campbell_seconds + (gr_monotonic_seconds() - t_eval);
      if (st == GR_OK)
        st = push_result(c, &out, err);
      if (st != GR_OK)
        return st;
      continue;
    }
    if (cr->kind == GR_CRITERION_SEPARATION_MARGIN) {
      if (!c->modal.have_campbell)
        return gr_error_add(err, GR_E_INPUT,
                            "%s:%d:%d: error: criteria[%zu]: separation_margin needs analyses.campbell",
                            cr->src.file, cr->src.line, cr->src.column, i);
      gr_criterion_result_t *list = NULL;
      size_t m = 0;
      st = gr_criterion_separation_margin(&c->modal.campbell, sys, cr->from, cr->to, cr->order_margin, &list,
                                          &m, err);
      const double seconds = c->modal.campbell_seconds + (gr_monotonic_seconds() - t_eval);
      for (size_t k = 0; st == GR_OK && k < m; ++k) {
        list[k].seconds = seconds;
        st = push_result(c, &list[k], err);
      }
      free(list);
      if (st != GR_OK)
        return st;
      continue;
    }
    const gr_study_sweep_t *sw = sweep_named(c, cr->sweep);
    if (!sw)
      return gr_error_add(err, GR_E_INPUT,
                          "%s:%d:%d: error: criteria[%zu]: %s needs a sweep in analyses.sweeps", cr->src.file,
                          cr->src.line, cr->src.column, i, gr_criterion_kind_name(cr->kind));
    switch (cr->kind) {
    case GR_CRITERION_NO_CHAOS:
      st = gr_criterion_no_chaos(&sw->sweep, cr->from, cr->to, sw->spec->step, &out, err);
      break;
    case GR_CRITERION_MAX_RMS:
    case GR_CRITERION_MAX_PEAK_TO_PEAK:
      st = gr_criterion_max_probe(&sw->sweep, cr->kind, cr->from, cr->to, cr->limit, &out, err);
      break;
    case GR_CRITERION_NO_CONTACT_LOSS:
      st = gr_criterion_no_contact_loss(&sw->sweep, cr->from, cr->to,
                                        sys->n_meshes ? sys->meshes[0].backlash : 0, &out, err);
      break;
    case GR_CRITERION_BEARING_CLEARANCE:
      st = gr_criterion_bearing_clearance(&sw->sweep, cr->from, cr->to, &out, err);
      break;
    case GR_CRITERION_MAX_DYNAMIC_FACTOR:
      st = gr_criterion_max_dynamic_factor(&sw->sweep, cr->from, cr->to, cr->limit, &out, err);
      break;
    case GR_CRITERION_NO_PERIOD_DOUBLING:
      st = gr_criterion_no_period_doubling(sw->have_orbits ? &sw->orbits : NULL, sw->speed, cr->from, cr->to,
                                           &out, err);
      break;
    default:
      break;
    }
    if (st == GR_OK && sw->speed && cr->kind != GR_CRITERION_NO_PERIOD_DOUBLING)
      gr_criterion_require_coverage(&sw->sweep, cr->from, cr->to, &out);
    out.seconds = sw->seconds + (gr_monotonic_seconds() - t_eval);
    if (st == GR_OK)
      st = push_result(c, &out, err);
    if (st != GR_OK)
      return st;
  }
  return GR_OK;
}

/* ---- variants against the base ---- */

static bool same_line(const gr_excitation_t *a, const gr_excitation_t *b) {
  return a->kind == b->kind && a->source == b->source && a->harmonic == b->harmonic;
}

/* Each critical speed of the variant beside the base's of the same line and mode number (the nearest
 * when the base's mode meets the line more than once). */
static gr_status critical_shifts(const gr_study_case_t *base, gr_study_case_t *v, gr_error_t *err) {
  if (!v->modal.have_campbell || !base->modal.have_campbell)
    return GR_OK;
  const gr_campbell_t *cb = &base->modal.campbell, *cv = &v->modal.campbell;
  v->shifts = gr_calloc(cv->n_critical ? cv->n_critical : 1, sizeof *v->shifts, err);
  if (!v->shifts)
    return GR_E_NOMEM;
  for (size_t k = 0; k < cv->n_critical; ++k) {
    const gr_critical_t *x = &cv->critical[k];
    size_t best = SIZE_MAX;
    double best_d = INFINITY;
    for (size_t j = 0; j < cb->n_critical; ++j) {
      const gr_critical_t *y = &cb->critical[j];
      if (!same_line(&cv->excitations[x->excitation], &cb->excitations[y->excitation]) ||
          cv->number[x->track] != cb->number[y->track] || cv->number[x->track] == 0)
        continue;
      const double d = fabs(y->speed - x->speed);
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    }
    v->shifts[v->n_shifts++] = (gr_study_shift_t){k, best};
  }
  return GR_OK;
}

static void compare_sweeps(const runner_t *r, const gr_study_case_t *base, gr_study_case_t *v) {
  for (size_t i = 0; i < v->n_sweeps && i < base->n_sweeps; ++i) {
    gr_error_t e;
    gr_error_init(&e);
    if (gr_sweep_compare(&base->sweeps[i].sweep, &v->sweeps[i].sweep, &v->compare[i], &v->n_compare[i], &e) !=
        GR_OK) {
      /* A variant that changes the sweep's own values has no band-by-band comparison; the rest stands. */
      say(r, "variant %s: sweep %s not compared band by band: %s", v->name, v->sweeps[i].spec->name, e.text);
      v->compare[i] = NULL;
      v->n_compare[i] = 0;
    }
  }
}

/* ---- snapshots ---- */

/* The state of a snapshot from its stroboscopic samples (one per least common forcing period), measured
 * against 1 % of the probe's peak-to-peak as the sweeps do. */
static void snapshot_label(const gr_study_case_t *c, gr_study_snapshot_t *s) {
  const gr_simulation_t *sim = &s->sim;
  const double period = gr_forcing_strobe_revs(&c->study.system, &c->model, s->speed);
  const size_t stride = (size_t)llround(period * s->samples_per_rev), n = (sim->n_samples - 1) / stride + 1;
  double *x = malloc(n * sizeof *x);
  if (!x)
    return;
  for (size_t i = 0; i < n; ++i)
    x[i] = sim->values[i * stride * sim->n_probes + s->probe];
  gr_classify_opts_t opt = gr_classify_default_opts();
  opt.min_spread = 0.01 * gr_simulation_peak_to_peak(sim, s->probe);
  gr_classify_result_t res;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_classify(x, n, 1, NULL, &opt, &res, &err) == GR_OK)
    gr_state_text(res.label, res.period, false, s->label, sizeof s->label);
  free(x);
}

/* Revolutions a snapshot records: figures, not statistics; 50 revolutions resolve the spectrum to
 * f_r / 50. */
#define SNAPSHOT_REVS_MAX 50

/* A snapshot's record. Its transient is what a sweep point's is (method auto, docs/sweeps.md): where the
 * periodic orbit of the forcing attracts the start so closely that the time response would record it,
 * the record is that orbit's cycle, shot and repeated; otherwise the transient is integrated. Why: on
 * the fine model the 200 revolutions of transient were nearly all of a speed sweep study's time (4
 * snapshots 121 s of 148 s), for figures of an orbit a few Newton steps find. */
static gr_status snapshot_record(const gr_study_case_t *c, const gr_simulate_request_t *req,
                                 const char *probe, gr_study_snapshot_t *s, gr_error_t *err) {
  const gr_system_t *sys = &c->study.system;
  const double period = gr_forcing_strobe_revs(sys, &c->model, s->speed);
  bool taken = false;
  if (gr_forcing_is_periodic(sys, &c->model) && sys->n_meshes > 0) {
    gr_sweep_request_t sw = gr_sweep_request_default(&c->study, s->speed, s->speed, 1);
    snprintf(sw.probe, sizeof sw.probe, "%s", probe);
    gr_simulate_request_t sr = *req;
    sr.transient_revs = ceil(req->transient_revs / period - 1e-9) * period;
    gr__orbit_memo_t memo = {0};
    size_t strobe_period = 0;
    const gr_status st = gr__sweep_orbit_point(&c->study, &c->model, &sw, &sr, period, &memo, &s->sim, &taken,
                                               &strobe_period, s->note, sizeof s->note);
    gr__orbit_memo_free(&memo);
    if (st != GR_OK)
      return gr_error_add(err, st, "run: snapshot at %.0f rpm: out of memory shooting its orbit",
                          s->speed * GR_RPM_PER_RAD_S);
  }
  if (taken)
    return GR_OK;
  return gr_simulate(sys, &c->model, req, &s->sim, err);
}

static gr_status snapshots(runner_t *r, gr_error_t *err) {
  gr_study_case_t *c = &r->res->base;
  const gr_analyses_t *a = &c->study.analyses;
  for (size_t i = 0; i < a->n_snapshots; ++i) {
    const double t0 = gr_monotonic_seconds();
    gr_study_snapshot_t *s = &r->res->snapshots[i];
    s->speed = a->snapshots[i];
    gr_probe_t *probes = NULL;
    size_t n = 0, ri = 0;
    gr_status st = gr_probes_with_rate(&c->study.system, &c->model, NULL, &probes, &n, &s->probe, &ri, err);
    if (st != GR_OK)
      return st;
    s->rate = ri;
    gr_simulate_request_t req =
        gr_simulate_request_default(c->study.operating.speed, &c->study.solver, &c->study.simulate);
    req.speed = s->speed;
    req.probes = probes;
    req.n_probes = n;
    req.solver.interrupt = r->opt->interrupt; /* SIGTERM abandons a snapshot too */
    s->samples_per_rev = gr_samples_per_rev(&c->model, req.samples_per_rev, 32);
    req.samples_per_rev = s->samples_per_rev;
    if (req.revs > SNAPSHOT_REVS_MAX)
      req.revs = SNAPSHOT_REVS_MAX;
    say(r, "snapshot at %.0f rpm", s->speed * GR_RPM_PER_RAD_S);
    st = snapshot_record(c, &req, probes[s->probe].name, s, err);
    free(probes);
    if (st != GR_OK)
      return st;
    r->res->n_snapshots = i + 1;
    snapshot_label(c, s);
    timing(r, t0, "snapshot %.0f rpm", s->speed * GR_RPM_PER_RAD_S);
  }
  return GR_OK;
}

/* ---- cases ---- */

static gr_status case_compute(runner_t *r, gr_study_case_t *c, gr_error_t *err) {
  gr_status st = case_modal(r, c, err);
  if (st == GR_OK)
    st = case_response(r, c, err);
  if (st == GR_OK && c->study.analyses.frf) {
    const double t0 = gr_monotonic_seconds();
    say(r, "frequency response function of %s", c->name);
    if ((st = gr__study_case_frf(c, err)) == GR_OK)
      timing(r, t0, "frequency response function (%s)", c->name);
  }
  if (st == GR_OK && c->study.analyses.ucs) {
    const double t0 = gr_monotonic_seconds();
    say(r, "undamped critical-speed map of %s", c->name);
    if ((st = gr__study_case_ucs(c, err)) == GR_OK)
      timing(r, t0, "undamped critical-speed map (%s)", c->name);
  }
  c->n_sweeps = c->study.analyses.n_sweeps;
  for (size_t i = 0; st == GR_OK && i < c->n_sweeps; ++i)
    st = case_sweep(r, c, i, err);
  /* Maps run on the base case only: a map already spans a second key, and a variant's map would be
   * that many points again with no figure to compare it in. */
  c->n_maps = c->variant ? 0 : c->study.analyses.n_maps;
  for (size_t i = 0; st == GR_OK && i < c->n_maps; ++i)
    st = case_map(r, c, i, err);
  return st;
}

static gr_status variant_load(runner_t *r, size_t v, gr_error_t *err) {
  gr_study_case_t *base = &r->res->base, *c = &r->res->variants[v];
  const gr_variant_t *var = &base->study.variants[v];
  c->variant = var;
  snprintf(c->name, sizeof c->name, "%s", var->name);
  /* The whole study's overrides first, the variant's own after them (so the variant's win). */
  const size_t n_global = r->opt->n_set;
  if (n_global + var->n_set > GR_MAX_VARIANT_SETS)
    return gr_error_add(err, GR_E_INPUT,
                        "run: variant '%s' (line %d): %zu overrides with the study's %zu; at most %d",
                        var->name, var->src.line, var->n_set, n_global, GR_MAX_VARIANT_SETS);
  c->n_set = n_global + var->n_set;
  for (size_t k = 0; k < n_global; ++k)
    c->set[k] = r->opt->set[k];
  for (size_t k = 0; k < var->n_set; ++k)
    c->set[n_global + k] = (gr_config_override_t){var->set_key[k], var->set_value[k]};
  gr_status st = gr_config_load_overrides(r->study_path, c->set, c->n_set, &c->study, err);
  if (st == GR_OK && (st = gr_study_build_model(&c->study, &c->model, err)) != GR_OK)
    gr_study_free(&c->study);
  if (st != GR_OK) {
    memset(&c->study, 0, sizeof c->study);
    return gr_error_add(err, st, "run: variant '%s' (line %d) does not load", var->name, var->src.line);
  }
  return GR_OK;
}

gr_status gr_study_load(const char *study_path, gr_study_result_t *res, gr_error_t *err) {
  return gr_study_load_with(study_path, NULL, 0, res, err);
}

/* Loads the base case; for_run builds the model a run integrates (with its reduced model), else the
 * model the checks need: the reduced one only where rk4's stability at the snapshots is checked on it. */
static gr_status load_base(const char *study_path, const gr_config_override_t *set, size_t n_set,
                           bool for_run, gr_study_result_t *res, gr_error_t *err);

gr_status gr_study_load_with(const char *study_path, const gr_config_override_t *set, size_t n_set,
                             gr_study_result_t *res, gr_error_t *err) {
  return load_base(study_path, set, n_set, true, res, err);
}

gr_status gr_study_check_load(const char *study_path, const gr_config_override_t *set, size_t n_set,
                              gr_study_result_t *res, gr_error_t *err) {
  return load_base(study_path, set, n_set, false, res, err);
}

static gr_status load_base(const char *study_path, const gr_config_override_t *set, size_t n_set,
                           bool for_run, gr_study_result_t *res, gr_error_t *err) {
  memset(res, 0, sizeof *res);
  gr_study_case_t *c = &res->base;
  if (n_set > GR_MAX_VARIANT_SETS)
    return gr_error_add(err, GR_E_INPUT, "%s: %zu overrides; at most %d", study_path, n_set,
                        GR_MAX_VARIANT_SETS);
  for (size_t k = 0; k < n_set; ++k)
    c->set[k] = set[k];
  c->n_set = n_set;
  gr_status st = gr_config_load_overrides(study_path, set, n_set, &c->study, err);
  if (st != GR_OK) {
    memset(&c->study, 0, sizeof c->study);
    return st;
  }
  snprintf(c->name, sizeof c->name, "%s", c->study.system.name);
  /* With one job: the least the run needs, known before the build allocates any of it; the run checks
   * again with its jobs before it computes (gr_report_check_budget). */
  gr_study_memory_t need;
  if ((st = gr_study_memory(&c->study, 1, &need, err)) == GR_OK)
    st = gr_study_check_memory(&c->study, &need, need.peak, "this study", err);
  const gr_study_t *study = &c->study;
  const bool rk4_snapshots = study->solver.kind == GR_SOLVER_RK4 && !study->solver.allow_unstable_step &&
                             study->analyses.n_snapshots > 0;
  if (st == GR_OK)
    st = gr_study_build_model_for(study, for_run || rk4_snapshots, &c->model, err);
  if (st == GR_OK && (st = gr_study_check(&c->study, &c->model, err)) != GR_OK)
    gr_model_free(&c->model);
  if (st != GR_OK) {
    gr_study_free(&c->study);
    memset(&c->study, 0, sizeof c->study);
    return st;
  }
  /* A variant that does not load fails the run before anything is computed, not after the base. */
  if ((st = gr_config_check_variants(study_path, &c->study, err)) != GR_OK) {
    gr_study_result_free(res);
    return st;
  }
  return GR_OK;
}

gr_status gr_study_compute(const char *study_path, const gr_study_options_t *options, gr_study_result_t *res,
                           gr_error_t *err) {
  runner_t r = {options, study_path, res};
  gr_study_case_t *base = &res->base;
  gr_status st = case_compute(&r, base, err);
  if (st == GR_OK)
    st = snapshots(&r, err);
  const size_t n_var = base->study.n_variants;
  if (st == GR_OK && n_var && !(res->variants = gr_calloc(n_var, sizeof *res->variants, err)))
    st = GR_E_NOMEM;
  for (size_t v = 0; st == GR_OK && v < n_var; ++v) {
    const double t0 = gr_monotonic_seconds();
    if ((st = variant_load(&r, v, err)) != GR_OK)
      break;
    res->n_variants = v + 1;
    gr_study_case_t *c = &res->variants[v];
    if ((st = case_compute(&r, c, err)) != GR_OK)
      break;
    compare_sweeps(&r, base, c);
    st = critical_shifts(base, c, err);
    timing(&r, t0, "variant %s", c->name);
  }
  if (st == GR_OK)
    st = case_criteria(base, err);
  for (size_t v = 0; st == GR_OK && v < res->n_variants; ++v)
    st = case_criteria(&res->variants[v], err);
  res->n_criteria = base->n_criteria;
  res->n_failed = base->n_failed;
  res->failed_points = base->failed_points;
  for (size_t v = 0; v < res->n_variants; ++v) {
    res->n_criteria += res->variants[v].n_criteria;
    res->n_failed += res->variants[v].n_failed;
    res->failed_points += res->variants[v].failed_points;
  }
  res->passed = res->n_failed == 0;
  return st;
}

static void case_free(gr_study_case_t *c) {
  gr_modes_free(&c->modal.modes);
  free(c->modal.mesh_energy);
  if (c->modal.have_campbell)
    gr_campbell_free(&c->modal.campbell);
  free(c->modal.separation);
  free(c->modal.stability);
  free(c->modal.stability_range);
  gr_unbalance_response_free(&c->response.r);
  gr_response_unbalance_free(&c->response.unbalance);
  free(c->response.peaks);
  free(c->response.n_peaks);
  free(c->response.max_index);
  free(c->response.bearing_max_index);
  free(c->response.bearing_range_max_index);
  free(c->response.bearing_coef);
  gr__study_linear_free(c);
  for (size_t i = 0; i < GR_MAX_SWEEPS; ++i) {
    gr_sweep_free(&c->sweeps[i].sweep);
    for (size_t m = 0; m < GR_SWEEP_MAX_MESHES; ++m)
      free(c->sweeps[i].kv_iso[m].kv_at_point);
    free(c->sweeps[i].bands);
    if (c->sweeps[i].have_orbits)
      gr_orbit_diagram_free(&c->sweeps[i].orbits);
    free(c->compare[i]);
  }
  for (size_t i = 0; i < GR_MAX_MAPS; ++i)
    gr_study_map_free(&c->maps[i]);
  free(c->shifts);
  gr_model_free(&c->model);
  gr_study_free(&c->study);
  memset(c, 0, sizeof *c);
}

void gr_study_result_free(gr_study_result_t *res) {
  if (!res)
    return;
  for (size_t i = 0; i < res->n_snapshots; ++i)
    gr_simulation_free(&res->snapshots[i].sim);
  for (size_t v = 0; v < res->n_variants; ++v)
    case_free(&res->variants[v]);
  free(res->variants);
  case_free(&res->base);
  memset(res, 0, sizeof *res);
}
