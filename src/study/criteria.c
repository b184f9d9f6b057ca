/* Acceptance criteria of a design review: each turns a sweep or a Campbell diagram into one pass/fail
 * result with the numbers that decided it (criteria.h states every definition). */
#include "gearrotor/criteria.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Points named in a detail before "and N more": enough to locate a band, short enough for one line. */
#define LIST_MAX 6

const char *gr_criterion_kind_name(gr_criterion_kind kind) {
  static const char *const names[] = {[GR_CRITERION_NO_CHAOS] = "no_chaos",
                                      [GR_CRITERION_MAX_RMS] = "max_rms",
                                      [GR_CRITERION_MAX_PEAK_TO_PEAK] = "max_peak_to_peak",
                                      [GR_CRITERION_SEPARATION_MARGIN] = "separation_margin",
                                      [GR_CRITERION_NO_CONTACT_LOSS] = "no_contact_loss",
                                      [GR_CRITERION_BEARING_CLEARANCE] = "bearing_clearance_not_exceeded",
                                      [GR_CRITERION_NO_PERIOD_DOUBLING] = "no_period_doubling",
                                      [GR_CRITERION_MAX_UNBALANCE_RESPONSE] = "max_unbalance_response",
                                      [GR_CRITERION_MIN_LOG_DEC] = "min_log_dec",
                                      [GR_CRITERION_MAX_DYNAMIC_FACTOR] = "max_dynamic_factor"};
  return GR_ENUM_NAME(names, kind, "unknown");
}

/* ---- text ---- */

/* Appends to a bounded line; what does not fit is cut and the line ends in "..." so a reader sees the
 * cut instead of a silently shorter list. */
__attribute__((format(printf, 3, 4))) static void append(char *buf, size_t cap, const char *fmt, ...) {
  const size_t used = strlen(buf);
  if (used + 1 >= cap)
    return;
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(buf + used, cap - used, fmt, ap);
  va_end(ap);
  if (n >= 0 && (size_t)n >= cap - used && cap >= 4)
    memcpy(buf + cap - 4, "...", 4);
}

/* Whole rpm where that is precise enough (a sweep's speeds are round numbers of rpm). */
static void fmt_speed(char *buf, size_t cap, double w) {
  const double rpm = w * GR_RPM_PER_RAD_S;
  snprintf(buf, cap, fabs(rpm) >= 100 ? "%.0f rpm" : "%.3g rpm", rpm);
}

static void fmt_range(char *buf, size_t cap, double from, double to) {
  const double a = from * GR_RPM_PER_RAD_S, b = to * GR_RPM_PER_RAD_S;
  snprintf(buf, cap, fabs(a) >= 100 && fabs(b) >= 100 ? "%.0f-%.0f rpm" : "%.3g-%.3g rpm", a, b);
}

/* A probe value in the unit an engineer reads it in (um rather than m). */
static void fmt_quantity(char *buf, size_t cap, double v, const char *unit) {
  if (strcmp(unit, "m") == 0)
    snprintf(buf, cap, "%.4g um", v * 1e6);
  else if (strcmp(unit, "rad") == 0)
    snprintf(buf, cap, "%.4g mrad", v * 1e3);
  else if (unit[0] && strcmp(unit, "1") != 0)
    snprintf(buf, cap, "%.4g %s", v, unit);
  else
    snprintf(buf, cap, "%.4g", v);
}

/* "; 2 points undetermined: 7900 rpm, 8000 rpm" (nothing when the list is empty). */
static void append_points(char *buf, size_t cap, const char *what, const gr_sweep_point_t *const *pts,
                          size_t n) {
  if (!n)
    return;
  append(buf, cap, "; %zu point%s %s:", n, n == 1 ? "" : "s", what);
  for (size_t i = 0; i < n && i < LIST_MAX; ++i) {
    char s[32];
    fmt_speed(s, sizeof s, pts[i]->speed);
    append(buf, cap, "%s %s", i ? "," : "", s);
  }
  if (n > LIST_MAX)
    append(buf, cap, " and %zu more", n - LIST_MAX);
}

static bool has_suffix(const char *s, const char *suffix) {
  const size_t ls = strlen(s), lx = strlen(suffix);
  return ls >= lx && strcmp(s + ls - lx, suffix) == 0;
}

/* ---- the points of a sweep in a speed range ---- */

typedef struct {
  const gr_sweep_point_t **all; /* every point, ascending speed */
  size_t n_all;
  size_t first, n;               /* the slice of all inside the range */
  const gr_sweep_point_t **pick; /* scratch lists for the detail (n_all entries each) */
  const gr_sweep_point_t **pick2;
} range_t;

static int cmp_speed(const void *pa, const void *pb) {
  const double a = (*(const gr_sweep_point_t *const *)pa)->speed;
  const double b = (*(const gr_sweep_point_t *const *)pb)->speed;
  return (a > b) - (a < b);
}

static void range_free(range_t *r) {
  GR_FREE_ALL(r->all, r->pick, r->pick2);
}

static gr_status check_range(const char *what, double from, double to, gr_error_t *err) {
  if (!isfinite(from) || !isfinite(to) || from > to)
    return gr_error_add(err, GR_E_INPUT, "%s: speed range %g..%g rad/s: need finite from <= to", what, from,
                        to);
  return GR_OK;
}

static gr_status range_of(const gr_sweep_t *sw, const char *what, double from, double to, range_t *r,
                          gr_error_t *err) {
  memset(r, 0, sizeof *r);
  if (!sw)
    return gr_error_add(err, GR_E_INPUT, "%s: no sweep", what);
  gr_status st = check_range(what, from, to, err);
  if (st != GR_OK)
    return st;
  const size_t n = sw->n_points ? sw->n_points : 1;
  r->all = gr_calloc(n, sizeof *r->all, err);
  r->pick = gr_calloc(n, sizeof *r->pick, err);
  r->pick2 = gr_calloc(n, sizeof *r->pick2, err);
  if (!r->all || !r->pick || !r->pick2) {
    range_free(r);
    return GR_E_NOMEM;
  }
  r->n_all = sw->n_points;
  for (size_t i = 0; i < sw->n_points; ++i)
    r->all[i] = &sw->points[i];
  qsort(r->all, r->n_all, sizeof *r->all, cmp_speed);
  const double tol = 1e-9 * fmax(fabs(from), fabs(to));
  size_t i = 0;
  while (i < r->n_all && r->all[i]->speed < from - tol)
    ++i;
  r->first = i;
  while (i < r->n_all && r->all[i]->speed <= to + tol)
    ++i;
  r->n = i - r->first;
  return GR_OK;
}

static const gr_sweep_point_t *range_at(const range_t *r, size_t i) {
  return r->all[r->first + i];
}

/* The smallest spacing of consecutive speeds: the sweep's step whichever points are missing. */
static double sweep_step(const range_t *r) {
  double step = INFINITY;
  for (size_t i = 1; i < r->n_all; ++i) {
    const double d = r->all[i]->speed - r->all[i - 1]->speed;
    if (d > 0)
      step = fmin(step, d);
  }
  return isfinite(step) ? step : 0.0;
}

/* The start of a sweep criterion's result; false (with the result failed and explained) when the range
 * holds no point. */
static bool start_result(gr_criterion_result_t *out, gr_criterion_kind kind, const char *probe,
                         const range_t *r, double from, double to) {
  char range[64];
  fmt_range(range, sizeof range, from, to);
  memset(out, 0, sizeof *out);
  out->kind = kind;
  out->value = out->limit_value = NAN;
  snprintf(out->name, sizeof out->name, "%s%s%s %s", gr_criterion_kind_name(kind), probe ? " " : "",
           probe ? probe : "", range);
  if (r->n)
    return true;
  snprintf(out->measured, sizeof out->measured, "no point");
  if (r->n_all) {
    char cover[64];
    fmt_range(cover, sizeof cover, r->all[0]->speed, r->all[r->n_all - 1]->speed);
    snprintf(out->detail, sizeof out->detail, "no sweep point in %s (the sweep covers %s): nothing to check",
             range, cover);
  } else {
    snprintf(out->detail, sizeof out->detail, "the sweep has no points: nothing to check in %s", range);
  }
  return false;
}

/* The sweep's points in [from, to] and the result's name; GR_OK with r->n == 0 (and r released)
 * when no point lies there, which start_result has already said in out. */
static gr_status open_range(const gr_sweep_t *sweep, gr_criterion_kind kind, const char *probe, double from,
                            double to, gr_criterion_result_t *out, range_t *r, gr_error_t *err) {
  const gr_status st = range_of(sweep, gr_criterion_kind_name(kind), from, to, r, err);
  if (st == GR_OK && !start_result(out, kind, probe, r, from, to)) {
    range_free(r);
    r->n = 0;
  }
  return st;
}

void gr_criterion_require_coverage(const gr_sweep_t *sweep, double from, double to,
                                   gr_criterion_result_t *out) {
  if (!sweep->n_points)
    return; /* start_result has said that there is nothing to check */
  double lo = INFINITY, hi = -INFINITY, step = INFINITY;
  for (size_t i = 0; i < sweep->n_points; ++i) {
    lo = fmin(lo, sweep->points[i].speed);
    hi = fmax(hi, sweep->points[i].speed);
    if (i && sweep->points[i].speed != sweep->points[i - 1].speed)
      step = fmin(step, fabs(sweep->points[i].speed - sweep->points[i - 1].speed));
  }
  const double half = isfinite(step) ? 0.5 * step : 0;
  if (lo <= from + half + 1e-9 * fabs(from) && hi >= to - half - 1e-9 * fabs(to))
    return;
  char range[64], cover[64];
  fmt_range(range, sizeof range, from, to);
  fmt_range(cover, sizeof cover, lo, hi);
  out->passed = false;
  const size_t used = strlen(out->detail);
  if (used + 1 < sizeof out->detail)
    snprintf(out->detail + used, sizeof out->detail - used,
             "%sthe sweep covers only %s of %s: the rest of the range is not judged, so this cannot pass",
             used ? "; " : "", cover, range);
}

/* ---- no_chaos ---- */

static bool chaotic(const gr_sweep_point_t *p) {
  return p->status == GR_OK && p->label == GR_STATE_CHAOTIC;
}

gr_status gr_criterion_no_chaos(const gr_sweep_t *sweep, double from, double to, double step,
                                gr_criterion_result_t *out, gr_error_t *err) {
  if (!(step >= 0) || !isfinite(step))
    return gr_error_add(err, GR_E_INPUT, "no_chaos: step %g rad/s must be finite and >= 0", step);
  range_t r;
  gr_status st = open_range(sweep, GR_CRITERION_NO_CHAOS, NULL, from, to, out, &r, err);
  if (st != GR_OK || r.n == 0)
    return st;
  if (step == 0)
    step = sweep_step(&r);
  char range[64], text[64];
  fmt_range(range, sizeof range, from, to);
  char bands[GR_CRITERION_DETAIL_MAX] = "";
  double width = 0;
  size_t n_chaotic = 0, n_bands = 0, n_undet = 0, n_failed = 0;
  for (size_t i = 0; i < r.n; ++i) {
    const gr_sweep_point_t *p = range_at(&r, i);
    if (p->status != GR_OK)
      r.pick2[n_failed++] = p;
    else if (p->label == GR_STATE_UNDETERMINED)
      r.pick[n_undet++] = p;
    if (!chaotic(p))
      continue;
    size_t j = i;
    while (j + 1 < r.n && chaotic(range_at(&r, j + 1)))
      ++j;
    const double a = p->speed, b = range_at(&r, j)->speed;
    width += fmax(0.0, fmin(b + 0.5 * step, to) - fmax(a - 0.5 * step, from));
    n_chaotic += j - i + 1;
    if (n_bands++ < LIST_MAX) {
      fmt_range(text, sizeof text, a, b);
      append(bands, sizeof bands, "%s%s (%zu point%s)", n_bands > 1 ? ", " : "", text, j - i + 1,
             j > i ? "s" : "");
    }
    i = j;
  }
  if (n_bands > LIST_MAX)
    append(bands, sizeof bands, " and %zu more", n_bands - LIST_MAX);
  out->passed = n_chaotic == 0;
  out->value = width;
  out->limit_value = 0;
  fmt_speed(out->measured, sizeof out->measured, width);
  snprintf(out->limit, sizeof out->limit, "0 rpm");
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  if (out->passed) {
    append(d, cap, "no chaotic point among %zu points in %s", r.n, range);
  } else {
    fmt_speed(text, sizeof text, step);
    append(d, cap, "%zu chaotic point%s of %zu in %s, %zu band%s: %s; chaotic width %s", n_chaotic,
           n_chaotic == 1 ? "" : "s", r.n, range, n_bands, n_bands == 1 ? "" : "s", bands, out->measured);
    append(d, cap, " (each point counts for step %s, clipped to the range)", text);
  }
  append_points(d, cap, "undetermined", r.pick, n_undet);
  append_points(d, cap, "failed (not judged)", r.pick2, n_failed);
  range_free(&r);
  return GR_OK;
}

/* ---- max_rms / max_peak_to_peak ---- */

gr_status gr_criterion_max_probe(const gr_sweep_t *sweep, gr_criterion_kind kind, double from, double to,
                                 double limit, gr_criterion_result_t *out, gr_error_t *err) {
  if (kind != GR_CRITERION_MAX_RMS && kind != GR_CRITERION_MAX_PEAK_TO_PEAK)
    return gr_error_add(err, GR_E_INPUT, "max_probe: criterion %s is not max_rms or max_peak_to_peak",
                        gr_criterion_kind_name(kind));
  const char *what = gr_criterion_kind_name(kind);
  if (!isfinite(limit) || limit < 0)
    return gr_error_add(err, GR_E_INPUT, "%s: limit %g must be finite and >= 0", what, limit);
  range_t r;
  gr_status st = open_range(sweep, kind, sweep->probe, from, to, out, &r, err);
  if (st != GR_OK || r.n == 0)
    return st;
  const bool rms = kind == GR_CRITERION_MAX_RMS;
  const char *stat = rms ? "RMS" : "peak-to-peak";
  const gr_sweep_point_t *worst = NULL;
  size_t n_judged = 0, n_over = 0, n_failed = 0;
  for (size_t i = 0; i < r.n; ++i) {
    const gr_sweep_point_t *p = range_at(&r, i);
    const double v = rms ? p->rms : p->peak_to_peak;
    if (p->status != GR_OK || !isfinite(v)) {
      r.pick2[n_failed++] = p;
      continue;
    }
    ++n_judged;
    if (v > limit)
      r.pick[n_over++] = p;
    if (!worst || v > (rms ? worst->rms : worst->peak_to_peak))
      worst = p;
  }
  char range[64], lim[32], at[32];
  fmt_range(range, sizeof range, from, to);
  fmt_quantity(lim, sizeof lim, limit, sweep->unit);
  out->limit_value = limit;
  snprintf(out->limit, sizeof out->limit, "<= %s", lim);
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  if (!worst) {
    snprintf(out->measured, sizeof out->measured, "no value");
    append(d, cap, "no point in %s has a %s of %s (limit %s)", range, stat, sweep->probe, lim);
  } else {
    out->value = rms ? worst->rms : worst->peak_to_peak;
    out->passed = n_over == 0;
    fmt_quantity(out->measured, sizeof out->measured, out->value, sweep->unit);
    fmt_speed(at, sizeof at, worst->speed);
    append(d, cap, "largest %s of %s %s at %s (limit %s) over %zu point%s in %s", stat, sweep->probe,
           out->measured, at, lim, n_judged, n_judged == 1 ? "" : "s", range);
    append_points(d, cap, "above the limit", r.pick, n_over);
  }
  append_points(d, cap, "failed (not judged)", r.pick2, n_failed);
  range_free(&r);
  return GR_OK;
}

/* ---- max_dynamic_factor ---- */

gr_status gr_criterion_max_dynamic_factor(const gr_sweep_t *sweep, double from, double to, double limit,
                                          gr_criterion_result_t *out, gr_error_t *err) {
  const char *what = gr_criterion_kind_name(GR_CRITERION_MAX_DYNAMIC_FACTOR);
  if (!isfinite(limit) || !(limit > 0))
    return gr_error_add(err, GR_E_INPUT, "%s: limit %g must be finite and > 0", what, limit);
  if (sweep && !sweep->n_mesh_loads)
    return gr_error_add(err, GR_E_INPUT, "%s: the sweep records no mesh: the machine has none", what);
  range_t r;
  gr_status st = open_range(sweep, GR_CRITERION_MAX_DYNAMIC_FACTOR, NULL, from, to, out, &r, err);
  if (st != GR_OK || r.n == 0)
    return st;
  const gr_sweep_point_t *worst = NULL;
  size_t worst_mesh = 0, n_judged = 0, n_over = 0, n_failed = 0;
  double worst_kv = -INFINITY;
  for (size_t i = 0; i < r.n; ++i) {
    const gr_sweep_point_t *p = range_at(&r, i);
    double kv = -INFINITY;
    size_t at = 0;
    for (size_t m = 0; p->status == GR_OK && m < p->n_mesh_loads; ++m)
      if (isfinite(p->mesh_loads[m].kv) && p->mesh_loads[m].kv > kv) {
        kv = p->mesh_loads[m].kv;
        at = m;
      }
    if (!isfinite(kv)) {
      r.pick2[n_failed++] = p;
      continue;
    }
    ++n_judged;
    if (kv > limit)
      r.pick[n_over++] = p;
    if (kv > worst_kv) {
      worst_kv = kv;
      worst = p;
      worst_mesh = at;
    }
  }
  char range[64], at[32];
  fmt_range(range, sizeof range, from, to);
  out->limit_value = limit;
  snprintf(out->limit, sizeof out->limit, "<= %.4g", limit);
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  if (!worst) {
    snprintf(out->measured, sizeof out->measured, "no value");
    append(d, cap, "no point in %s has a dynamic factor K_v (limit %.4g)", range, limit);
  } else {
    out->value = worst_kv;
    out->passed = n_over == 0;
    snprintf(out->measured, sizeof out->measured, "%.4g", worst_kv);
    fmt_speed(at, sizeof at, worst->speed);
    append(d, cap,
           "largest K_v = peak / static mesh force %.4g at %s (mesh %s: peak %.4g N, static %.4g N; limit "
           "%.4g) over %zu point%s in %s",
           worst_kv, at, sweep->mesh_names[worst_mesh], worst->mesh_loads[worst_mesh].max,
           worst->mesh_loads[worst_mesh].static_force, limit, n_judged, n_judged == 1 ? "" : "s", range);
    append_points(d, cap, "above the limit", r.pick, n_over);
  }
  append_points(d, cap, "failed (not judged)", r.pick2, n_failed);
  range_free(&r);
  return GR_OK;
}

/* ---- no_contact_loss ---- */

gr_status gr_criterion_no_contact_loss(const gr_sweep_t *sweep, double from, double to, double backlash,
                                       gr_criterion_result_t *out, gr_error_t *err) {
  if (!isfinite(backlash) || backlash < 0)
    return gr_error_add(err, GR_E_INPUT, "no_contact_loss: backlash %g m must be finite and >= 0", backlash);
  if (sweep && !has_suffix(sweep->probe, ".dte"))
    return gr_error_add(err, GR_E_INPUT,
                        "no_contact_loss: the sweep's probe is '%s'; it needs a mesh deflection MESH.dte "
                        "(e.g. mesh.dte)",
                        sweep->probe);
  range_t r;
  gr_status st = open_range(sweep, GR_CRITERION_NO_CONTACT_LOSS, sweep->probe, from, to, out, &r, err);
  if (st != GR_OK || r.n == 0)
    return st;
  double lowest = INFINITY, lowest_at = NAN;
  size_t n_judged = 0, n_lost = 0, n_failed = 0, n_bound = 0;
  for (size_t i = 0; i < r.n; ++i) {
    const gr_sweep_point_t *p = range_at(&r, i);
    double m = p->min;
    if (p->status == GR_OK && !isfinite(m)) {
      m = p->mean - p->peak_to_peak;
      n_bound += isfinite(m);
    }
    if (p->status != GR_OK || !isfinite(m)) {
      r.pick2[n_failed++] = p;
      continue;
    }
    ++n_judged;
    if (m < backlash)
      r.pick[n_lost++] = p;
    if (m < lowest) {
      lowest = m;
      lowest_at = p->speed;
    }
  }
  char range[64], lb[32], at[32], gap[32];
  fmt_range(range, sizeof range, from, to);
  fmt_quantity(lb, sizeof lb, backlash, "m");
  out->limit_value = backlash;
  snprintf(out->limit, sizeof out->limit, ">= %s", lb);
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  if (!n_judged) {
    snprintf(out->measured, sizeof out->measured, "no value");
    append(d, cap, "no point in %s has a recorded %s (backlash half-width l_b %s)", range, sweep->probe, lb);
  } else {
    out->value = lowest;
    out->passed = n_lost == 0;
    fmt_quantity(out->measured, sizeof out->measured, lowest, "m");
    fmt_speed(at, sizeof at, lowest_at);
    fmt_quantity(gap, sizeof gap, fabs(lowest - backlash), "m");
    if (out->passed)
      append(d, cap,
             "smallest mesh deflection %s = %s at %s stays >= the backlash half-width l_b %s (by %s): drive "
             "flank in contact at all %zu point%s in %s",
             sweep->probe, out->measured, at, lb, gap, n_judged, n_judged == 1 ? "" : "s", range);
    else
      append(d, cap,
             "smallest mesh deflection %s = %s at %s is %s below the backlash half-width l_b %s: the drive "
             "flank opens at %zu of %zu points in %s",
             sweep->probe, out->measured, at, gap, lb, n_lost, n_judged, range);
    append_points(d, cap, "losing contact", r.pick, n_lost);
    if (n_bound)
      append(d, cap, "; %zu point%s without a recorded min judged by the bound mean - peak_to_peak", n_bound,
             n_bound == 1 ? "" : "s");
  }
  append_points(d, cap, "failed (not judged)", r.pick2, n_failed);
  range_free(&r);
  return GR_OK;
}

/* ---- bearing_clearance_not_exceeded ---- */

gr_status gr_criterion_bearing_clearance(const gr_sweep_t *sweep, double from, double to,
                                         gr_criterion_result_t *out, gr_error_t *err) {
  if (sweep && !has_suffix(sweep->probe, ".contact"))
    return gr_error_add(err, GR_E_INPUT,
                        "bearing_clearance_not_exceeded: the sweep's probe is '%s'; it needs a bearing "
                        "contact state BEARING.contact",
                        sweep->probe);
  range_t r;
  gr_status st = open_range(sweep, GR_CRITERION_BEARING_CLEARANCE, sweep->probe, from, to, out, &r, err);
  if (st != GR_OK || r.n == 0)
    return st;
  double most = -INFINITY, most_at = NAN;
  size_t n_judged = 0, n_contact = 0, n_failed = 0;
  for (size_t i = 0; i < r.n; ++i) {
    const gr_sweep_point_t *p = range_at(&r, i);
    const bool known = isfinite(p->max) || (isfinite(p->mean) && isfinite(p->peak_to_peak));
    if (p->status != GR_OK || !known) {
      r.pick2[n_failed++] = p;
      continue;
    }
    ++n_judged;
    if (isfinite(p->max) ? p->max > 0 : (p->mean > 0 || p->peak_to_peak > 0))
      r.pick[n_contact++] = p;
    const double share = isfinite(p->mean) ? p->mean : 0.0;
    if (share > most) {
      most = share;
      most_at = p->speed;
    }
  }
  char range[64], at[32];
  fmt_range(range, sizeof range, from, to);
  out->limit_value = 0;
  snprintf(out->limit, sizeof out->limit, "0 %% in contact");
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  if (!n_judged) {
    snprintf(out->measured, sizeof out->measured, "no value");
    append(d, cap, "no point in %s has a recorded %s", range, sweep->probe);
  } else {
    out->value = most;
    out->passed = n_contact == 0;
    snprintf(out->measured, sizeof out->measured, "%.3g %% in contact", 100 * most);
    if (out->passed) {
      append(d, cap, "%s stays 0 (journal inside the clearance) at all %zu point%s in %s", sweep->probe,
             n_judged, n_judged == 1 ? "" : "s", range);
    } else {
      fmt_speed(at, sizeof at, most_at);
      append(d, cap,
             "%s: the journal reaches the bearing clearance at %zu of %zu points in %s; longest contact %.3g "
             "%% of the record at %s",
             sweep->probe, n_contact, n_judged, range, 100 * most, at);
    }
    append_points(d, cap, "in contact", r.pick, n_contact);
  }
  append_points(d, cap, "failed (not judged)", r.pick2, n_failed);
  range_free(&r);
  return GR_OK;
}

/* ---- separation_margin ---- */

double gr_criterion_amplification_factor(double zeta) {
  if (isnan(zeta))
    return NAN;
  return zeta > 0 ? 1.0 / (2.0 * zeta) : INFINITY;
}

double gr_criterion_required_margin(double af, bool above) {
  if (isnan(af))
    return NAN;
  if (af < 2.5)
    return 0.0;
  const double sm = 17.0 * (1.0 - 1.0 / (af - 1.5));
  return above ? fmin(26.0, 10.0 + sm) : fmin(16.0, sm);
}

double gr_criterion_zeta_at(const gr_campbell_t *c, size_t track, double speed) {
  if (!c || track >= c->n_tracks || !c->n_speeds || !c->zeta)
    return NAN;
  const double *z = c->zeta + track * c->n_speeds;
  const size_t n = c->n_speeds;
  if (n == 1 || speed <= c->speeds[0])
    return z[0];
  if (speed >= c->speeds[n - 1])
    return z[n - 1];
  size_t k = 0;
  while (k + 2 < n && c->speeds[k + 1] < speed)
    ++k;
  const double t = (speed - c->speeds[k]) / (c->speeds[k + 1] - c->speeds[k]);
  return z[k] + t * (z[k + 1] - z[k]);
}

double gr_separation_margin(double speed, double n_min, double n_max) {
  if (speed < n_min)
    return 100 * (n_min - speed) / n_min;
  if (speed > n_max)
    return 100 * (speed - n_max) / n_max;
  const double to_min = (speed - n_min) / n_min, to_max = (n_max - speed) / n_max;
  return -100 * fmin(to_min, to_max);
}

void gr_separation_judge(const gr_campbell_t *c, const gr_critical_t *cr, double n_min, double n_max,
                         double order_margin, gr_separation_t *out) {
  memset(out, 0, sizeof *out);
  /* Ranges converted from rpm must catch critical speeds computed from the same numbers. */
  const double tol = 1e-9 * n_max;
  out->below = cr->speed < n_min - tol;
  out->above = cr->speed > n_max + tol;
  out->margin = out->below || out->above ? gr_separation_margin(cr->speed, n_min, n_max)
                                         : fmin(0.0, gr_separation_margin(cr->speed, n_min, n_max));
  out->zeta = out->af = NAN;
  if (cr->kind == GR_EXCITATION_SHAFT && cr->harmonic == 1) {
    out->rule = GR_SEPARATION_API684;
    out->zeta = gr_criterion_zeta_at(c, cr->track, cr->speed);
    out->af = gr_criterion_amplification_factor(out->zeta);
    out->required = out->below || out->above ? gr_criterion_required_margin(out->af, out->above) : 0.0;
  } else {
    out->rule = GR_SEPARATION_ORDER;
    out->required = 100 * order_margin;
  }
  if (!out->below && !out->above)
    out->status = GR_CRITICAL_INSIDE;
  else if (isnan(out->required) || out->margin < out->required)
    out->status = GR_CRITICAL_MARGIN;
  else
    out->status = GR_CRITICAL_CLEAR;
  out->passed = out->status == GR_CRITICAL_CLEAR;
}

void gr_excitation_group(const gr_excitation_t *e, char *buf, size_t len) {
  if (e->kind == GR_EXCITATION_SHAFT)
    snprintf(buf, len, "%dX", e->harmonic);
  else if (e->kind == GR_EXCITATION_MESH)
    snprintf(buf, len, "mesh");
  else
    snprintf(buf, len, "ball pass");
}

/* The groups of a diagram's lines, in the order they are reported: 1X, 2X, ..., mesh, ball pass. */
typedef struct {
  char name[16];
  int rank;
} group_t;

static int group_rank(const gr_excitation_t *e) {
  return e->kind == GR_EXCITATION_SHAFT ? e->harmonic : e->kind == GR_EXCITATION_MESH ? 1000 : 2000;
}

static size_t diagram_groups(const gr_campbell_t *c, group_t *g, size_t cap) {
  size_t n = 0;
  for (size_t e = 0; e < c->n_excitations; ++e) {
    group_t x;
    gr_excitation_group(&c->excitations[e], x.name, sizeof x.name);
    x.rank = group_rank(&c->excitations[e]);
    bool seen = false;
    for (size_t i = 0; i < n; ++i)
      seen = seen || !strcmp(g[i].name, x.name);
    if (seen || n == cap)
      continue;
    size_t at = n++;
    while (at > 0 && g[at - 1].rank > x.rank) {
      g[at] = g[at - 1];
      --at;
    }
    g[at] = x;
  }
  return n;
}

static void critical_text(const gr_campbell_t *c, const gr_system_t *sys, const gr_critical_t *cr,
                          const gr_separation_t *sep, char *buf, size_t cap) {
  char nc[32], exc[64];
  fmt_speed(nc, sizeof nc, cr->speed);
  gr_excitation_name(&c->excitations[cr->excitation], sys, exc, sizeof exc);
  const size_t number = c->number && cr->track < c->n_tracks ? c->number[cr->track] : cr->track + 1;
  if (sep->status == GR_CRITICAL_INSIDE)
    snprintf(buf, cap, "%s (mode %zu, %.4g Hz, %s)", nc, number, cr->f_hz, exc);
  else if (sep->rule == GR_SEPARATION_API684)
    snprintf(buf, cap, "%s (mode %zu, %.4g Hz, %s: %.1f %% %s, zeta %.3g, AF %.3g, needs %.1f %%)", nc,
             number, cr->f_hz, exc, sep->margin, sep->below ? "below N_min" : "above N_max", sep->zeta,
             sep->af, sep->required);
  else
    snprintf(buf, cap, "%s (mode %zu, %.4g Hz, %s: %.1f %% %s)", nc, number, cr->f_hz, exc, sep->margin,
             sep->below ? "below N_min" : "above N_max");
}

/* A group without a crossing passes only when the diagram could have shown one that matters. */
static void judge_empty_group(const gr_campbell_t *c, const char *group, bool api, double n_min, double n_max,
                              double order_margin, gr_criterion_result_t *out) {
  const double m_lo = api ? 0.16 : order_margin, m_hi = api ? 0.26 : order_margin;
  const double need_lo = n_min / (1 + m_lo), need_hi = n_max * (1 + m_hi);
  char need[40], have[40] = "no speeds";
  fmt_range(need, sizeof need, need_lo, need_hi);
  const double tol = 1e-9 * n_max;
  if (c->n_speeds) {
    fmt_range(have, sizeof have, c->speeds[0], c->speeds[c->n_speeds - 1]);
    out->passed = c->speeds[0] <= need_lo + tol && c->speeds[c->n_speeds - 1] >= need_hi - tol;
  }
  out->value = out->limit_value = NAN;
  snprintf(out->measured, sizeof out->measured, "no critical speed");
  snprintf(out->limit, sizeof out->limit, "Campbell covers %s", need);
  snprintf(out->detail, sizeof out->detail,
           "no %s line meets a tracked mode in the Campbell diagram (%s, %zu tracks); %s %s, the band its "
           "separation margins reach",
           group, have, c->n_tracks,
           out->passed ? "it covers" : "it does not cover, so a critical speed may be missed in", need);
}

static void judge_group(const gr_campbell_t *c, const gr_system_t *sys, const char *group, double n_min,
                        double n_max, double order_margin, gr_criterion_result_t *out) {
  memset(out, 0, sizeof *out);
  out->kind = GR_CRITERION_SEPARATION_MARGIN;
  snprintf(out->name, sizeof out->name, "separation_margin %s", group);
  const bool api = !strcmp(group, "1X");
  size_t n = 0, n_inside = 0, n_margin = 0;
  double worst = INFINITY, worst_required = NAN;
  bool worst_inside = false;
  for (size_t i = 0; i < c->n_critical; ++i) {
    char g[16];
    gr_excitation_group(&c->excitations[c->critical[i].excitation], g, sizeof g);
    if (strcmp(g, group))
      continue;
    gr_separation_t sep;
    gr_separation_judge(c, &c->critical[i], n_min, n_max, order_margin, &sep);
    ++n;
    n_inside += sep.status == GR_CRITICAL_INSIDE;
    n_margin += sep.status == GR_CRITICAL_MARGIN;
    /* The deciding one: the smallest margin, or one whose damping is unknown. */
    const double key = isnan(sep.required) ? -INFINITY : sep.margin - sep.required;
    if (key < worst) {
      worst = key;
      out->value = sep.margin;
      worst_required = sep.required;
      worst_inside = sep.status == GR_CRITICAL_INSIDE;
    }
  }
  if (!n) {
    judge_empty_group(c, group, api, n_min, n_max, order_margin, out);
    return;
  }
  char range[40];
  fmt_range(range, sizeof range, n_min, n_max);
  out->passed = n_inside == 0 && n_margin == 0;
  out->limit_value = worst_required;
  snprintf(out->measured, sizeof out->measured, "%.1f %%", out->value);
  if (worst_inside)
    snprintf(out->limit, sizeof out->limit, "outside %s", range);
  else if (isnan(worst_required))
    snprintf(out->limit, sizeof out->limit, "unknown");
  else
    snprintf(out->limit, sizeof out->limit, ">= %.1f %%", worst_required);
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  if (api)
    append(d, cap,
           "%zu critical speed%s of the 1X lines, API 684 margins from the mode's damping (AF = 1/(2 zeta))",
           n, n == 1 ? "" : "s");
  else
    append(d, cap, "%zu critical speed%s of the %s lines, %.0f %% separation from %s required", n,
           n == 1 ? "" : "s", group, 100 * order_margin, range);
  if (out->passed) {
    append(d, cap, "; all clear, the nearest %.1f %% from the range (needs %.1f %%)", out->value,
           worst_required);
    return;
  }
  /* The failing ones, inside the range first. */
  for (int pass = 0; pass < 2; ++pass) {
    const gr_critical_status want = pass == 0 ? GR_CRITICAL_INSIDE : GR_CRITICAL_MARGIN;
    const size_t count = pass == 0 ? n_inside : n_margin;
    if (!count)
      continue;
    if (pass == 0)
      append(d, cap, "; %zu inside the operating range %s: ", count, range);
    else
      append(d, cap, "; %zu within the margin: ", count);
    size_t listed = 0;
    for (size_t i = 0; i < c->n_critical && listed < LIST_MAX; ++i) {
      char g[16];
      gr_excitation_group(&c->excitations[c->critical[i].excitation], g, sizeof g);
      if (strcmp(g, group))
        continue;
      gr_separation_t sep;
      gr_separation_judge(c, &c->critical[i], n_min, n_max, order_margin, &sep);
      if (sep.status != want)
        continue;
      char text[200];
      critical_text(c, sys, &c->critical[i], &sep, text, sizeof text);
      append(d, cap, "%s%s", listed++ ? ", " : "", text);
    }
    if (count > listed)
      append(d, cap, " and %zu more", count - listed);
  }
}

gr_status gr_criterion_separation_margin(const gr_campbell_t *campbell, const gr_system_t *sys, double n_min,
                                         double n_max, double order_margin, gr_criterion_result_t **results,
                                         size_t *n_results, gr_error_t *err) {
  *results = NULL;
  *n_results = 0;
  if (!campbell)
    return gr_error_add(err, GR_E_INPUT, "separation_margin: no Campbell diagram");
  if (!isfinite(n_min) || !isfinite(n_max) || !(n_min > 0) || n_min > n_max)
    return gr_error_add(err, GR_E_INPUT,
                        "separation_margin: operating range %g..%g rad/s: need finite 0 < N_min <= N_max",
                        n_min, n_max);
  if (!(order_margin >= 0) || !(order_margin < 1))
    return gr_error_add(err, GR_E_INPUT, "separation_margin: order margin %g: need 0 <= margin < 1",
                        order_margin);
  group_t groups[GR_MAX_EXCITATIONS];
  const size_t n = diagram_groups(campbell, groups, GR_MAX_EXCITATIONS);
  gr_criterion_result_t *out = gr_calloc(n ? n : 1, sizeof *out, err);
  if (!out)
    return GR_E_NOMEM;
  for (size_t g = 0; g < n; ++g)
    judge_group(campbell, sys, groups[g].name, n_min, n_max, order_margin, &out[g]);
  *results = out;
  *n_results = n;
  return GR_OK;
}

gr_status gr_criterion_no_period_doubling(const gr_orbit_diagram_t *d, bool speed, double from, double to,
                                          gr_criterion_result_t *out, gr_error_t *err) {
  if (!d)
    return gr_error_add(err, GR_E_INPUT, "no_period_doubling: the sweep has no continuation");
  memset(out, 0, sizeof *out);
  out->kind = GR_CRITERION_NO_PERIOD_DOUBLING;
  char range[64], text[64];
  if (speed)
    fmt_range(range, sizeof range, from, to);
  else
    snprintf(range, sizeof range, "the sweep's range");
  snprintf(out->name, sizeof out->name, "no_period_doubling %s", range);
  size_t n = 0;
  char list[GR_CRITERION_DETAIL_MAX] = "";
  for (size_t i = 0; i < d->n_bifs; ++i) {
    const gr_orbit_bif_t *b = &d->bifs[i];
    if (b->type != GR_BIF_PERIOD_DOUBLING || (speed && (b->p < from || b->p > to)))
      continue;
    if (++n <= LIST_MAX) {
      if (speed)
        fmt_speed(text, sizeof text, b->p);
      else
        snprintf(text, sizeof text, "%.6g", b->p);
      append(list, sizeof list, "%s%s (multiplier %.4f, orbit of %zu forcing period%s)", n > 1 ? ", " : "",
             text, b->mu_re, d->branches[b->branch].periods, d->branches[b->branch].periods == 1 ? "" : "s");
    }
  }
  if (n > LIST_MAX)
    append(list, sizeof list, " and %zu more", n - LIST_MAX);
  out->passed = n == 0;
  out->value = (double)n;
  out->limit_value = 0;
  snprintf(out->measured, sizeof out->measured, "%zu", n);
  snprintf(out->limit, sizeof out->limit, "0");
  if (out->passed)
    snprintf(out->detail, sizeof out->detail,
             "the periodic orbit, continued over %zu points, has no period doubling in %s", d->n_points,
             range);
  else
    snprintf(out->detail, sizeof out->detail, "period doubling in %s at %s", range, list);
  return GR_OK;
}

gr_status gr_criterion_max_unbalance_response(const gr_unbalance_response_t *r, const char *const *names,
                                              const char *const *units, size_t probe, double from, double to,
                                              double limit, gr_criterion_result_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  out->kind = GR_CRITERION_MAX_UNBALANCE_RESPONSE;
  const char *what = gr_criterion_kind_name(GR_CRITERION_MAX_UNBALANCE_RESPONSE);
  if (!r || !r->n_speeds || !r->n_probes)
    return gr_error_add(err, GR_E_INPUT, "%s: no unbalance response to judge", what);
  if (!isfinite(limit) || limit < 0)
    return gr_error_add(err, GR_E_INPUT, "%s: limit %g must be finite and >= 0", what, limit);
  if (probe != SIZE_MAX && probe >= r->n_probes)
    return gr_error_add(err, GR_E_INPUT, "%s: probe %zu of %zu", what, probe, r->n_probes);
  from = fmax(from, r->speeds[0]);
  to = fmin(to, r->speeds[r->n_speeds - 1]);
  char range[64], lim[32], at[32];
  /* whole rpm: the response starts at 0 rpm, which fmt_range would print with its big end in %g */
  snprintf(range, sizeof range, "%.0f-%.0f rpm", from * GR_RPM_PER_RAD_S, to * GR_RPM_PER_RAD_S);
  const size_t p0 = probe == SIZE_MAX ? 0 : probe, p1 = probe == SIZE_MAX ? r->n_probes : probe + 1;
  const char *unit = units[p0];
  snprintf(out->name, sizeof out->name, "%s %s %s", what, probe == SIZE_MAX ? "every probe" : names[probe],
           range);
  fmt_quantity(lim, sizeof lim, limit, unit);
  out->limit_value = limit;
  snprintf(out->limit, sizeof out->limit, "<= %s", lim);
  size_t worst_s = SIZE_MAX, worst_p = 0, n_judged = 0, n_over = 0;
  double first_over = NAN, last_over = NAN;
  for (size_t s = 0; s < r->n_speeds; ++s) {
    const double w = r->speeds[s];
    if (w < from - 1e-9 * fmax(1.0, from) || w > to + 1e-9 * fmax(1.0, to))
      continue;
    ++n_judged;
    bool over = false;
    for (size_t p = p0; p < p1; ++p) {
      const double v = r->peak[s * r->n_probes + p];
      over = over || v > limit;
      if (worst_s == SIZE_MAX || v > r->peak[worst_s * r->n_probes + worst_p]) {
        worst_s = s;
        worst_p = p;
      }
    }
    if (over) {
      if (!n_over)
        first_over = w;
      last_over = w;
      ++n_over;
    }
  }
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  if (worst_s == SIZE_MAX) {
    snprintf(out->measured, sizeof out->measured, "no value");
    append(d, cap, "no speed of the unbalance response lies in %s (limit %s)", range, lim);
    return GR_OK;
  }
  out->value = r->peak[worst_s * r->n_probes + worst_p];
  out->passed = n_over == 0;
  fmt_quantity(out->measured, sizeof out->measured, out->value, units[worst_p]);
  fmt_speed(at, sizeof at, r->speeds[worst_s]);
  append(d, cap, "largest linear unbalance response (0-peak) %s at %s, %s (limit %s) over %zu speed%s in %s",
         out->measured, names[worst_p], at, lim, n_judged, n_judged == 1 ? "" : "s", range);
  if (n_over) {
    char a[32], b[32];
    fmt_speed(a, sizeof a, first_over);
    fmt_speed(b, sizeof b, last_over);
    append(d, cap, "; above the limit at %zu speed%s between %s and %s", n_over, n_over == 1 ? "" : "s", a,
           b);
  }
  return GR_OK;
}

double gr_api617_limit_pp(double n_mc) {
  if (!(n_mc > 0) || !isfinite(n_mc))
    return NAN;
  const double n_rpm = n_mc * GR_RPM_PER_RAD_S;
  return 25.4e-6 * fmin(1.0, sqrt(12000.0 / n_rpm));
}

/* ---- min_log_dec ---- */

/* "mode 3", or "track 4" for a track that has no mode number. */
static void track_name(const gr_campbell_t *c, size_t t, char *buf, size_t len) {
  if (c->number && c->number[t])
    snprintf(buf, len, "mode %zu", c->number[t]);
  else
    snprintf(buf, len, "track %zu", t + 1);
}

gr_status gr_criterion_min_log_dec(const gr_campbell_t *c, double from, double to, double limit,
                                   gr_criterion_result_t *out, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  out->kind = GR_CRITERION_MIN_LOG_DEC;
  out->value = NAN;
  out->limit_value = limit;
  const char *what = gr_criterion_kind_name(GR_CRITERION_MIN_LOG_DEC);
  if (!c)
    return gr_error_add(err, GR_E_INPUT, "%s: no Campbell diagram to judge", what);
  if (!isfinite(limit))
    return gr_error_add(err, GR_E_INPUT, "%s: limit %g must be finite", what, limit);
  char range[64], lim[32];
  fmt_range(range, sizeof range, from, to);
  snprintf(out->name, sizeof out->name, "%s %s", what, range);
  snprintf(lim, sizeof lim, "%.3g", limit);
  snprintf(out->limit, sizeof out->limit, ">= %s", lim);
  char *d = out->detail;
  const size_t cap = sizeof out->detail;
  size_t worst = SIZE_MAX, n_judged = 0, n_below = 0, n_neutral = 0;
  gr_track_stability_t w = {NAN, NAN, NAN};
  for (size_t t = 0; t < c->n_tracks; ++t) {
    gr_track_stability_t s;
    gr_campbell_stability_in(c, t, from, to, &s);
    if (isnan(s.min_log_dec))
      continue;
    ++n_judged;
    n_below += s.min_log_dec < limit;
    n_neutral += s.min_log_dec == 0.0;
    if (worst == SIZE_MAX || s.min_log_dec < w.min_log_dec) {
      worst = t;
      w = s;
    }
  }
  if (worst == SIZE_MAX) {
    char cover[64] = "no speeds";
    if (c->n_speeds)
      fmt_range(cover, sizeof cover, c->speeds[0], c->speeds[c->n_speeds - 1]);
    snprintf(out->measured, sizeof out->measured, "no mode");
    append(d, cap,
           "no tracked mode with a damping ratio in %s (the Campbell diagram covers %s): nothing to "
           "check",
           range, cover);
    return GR_OK;
  }
  out->value = w.min_log_dec;
  out->passed = n_below == 0;
  char name[32], at[32];
  track_name(c, worst, name, sizeof name);
  fmt_speed(at, sizeof at, w.min_at);
  snprintf(out->measured, sizeof out->measured, "%.3g (%s)", w.min_log_dec, name);
  append(d, cap, "smallest log decrement %.4g of %s at %s (limit %s) over the %zu tracked mode%s in %s",
         w.min_log_dec, name, at, lim, n_judged, n_judged == 1 ? "" : "s", range);
  if (c->n_speeds && (from < c->speeds[0] || to > c->speeds[c->n_speeds - 1])) {
    char cover[64];
    fmt_range(cover, sizeof cover, c->speeds[0], c->speeds[c->n_speeds - 1]);
    append(d, cap, " (judged where the Campbell diagram reaches, %s)", cover);
  }
  /* Unstable first (with where it starts), then neutral (no damping, which is not instability), then
   * the damped modes below the limit. */
  for (int pass = 0; pass < 3; ++pass) {
    size_t listed = 0;
    for (size_t t = 0; t < c->n_tracks; ++t) {
      gr_track_stability_t s;
      gr_campbell_stability_in(c, t, from, to, &s);
      const bool pick = pass == 0   ? s.min_log_dec < 0.0
                        : pass == 1 ? s.min_log_dec == 0.0 && limit > 0.0
                                    : s.min_log_dec > 0.0 && s.min_log_dec < limit;
      if (!pick)
        continue;
      track_name(c, t, name, sizeof name);
      if (listed++ == 0)
        append(d, cap, "%s",
               pass == 0   ? "; UNSTABLE: "
               : pass == 1 ? "; neutral (no damping within the eigensolver's accuracy: not unstable, "
                             "but below the limit): "
                           : "; below the limit: ");
      else
        append(d, cap, ", ");
      if (pass == 0) {
        char on[32];
        fmt_speed(on, sizeof on, s.onset);
        append(d, cap, "%s from %s (log dec %.3g)", name, on, s.min_log_dec);
      } else if (pass == 1)
        append(d, cap, "%s", name);
      else {
        fmt_speed(at, sizeof at, s.min_at);
        append(d, cap, "%s %.3g at %s", name, s.min_log_dec, at);
      }
    }
  }
  if (n_neutral && limit <= 0.0)
    append(d, cap, "; %zu neutral mode%s (no damping): not unstable", n_neutral, n_neutral == 1 ? "" : "s");
  return GR_OK;
}
