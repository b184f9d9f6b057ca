/* State maps: a speed sweep per value of a second study key (docs/state-maps.md).
 *
 * Each row is a whole speed sweep of the study with the row's value set as an override, run through
 * gr_sweep_run with an origin. That origin (the study file, the case's overrides and the row's key)
 * is what keys the row's journal chunks and what the other MPI ranks rebuild the row from, so a map
 * inherits the sweeps' durability and distribution, and its numbers do not depend on the number of
 * threads or ranks: every chunk of a row starts from the static equilibrium at its first speed and
 * continues along the speed from there. */
#include "gearrotor/study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The unit the second key's values are written in ("um" of "20 um"). */
static const char *row_unit(const gr_sweep_spec_t *rows) {
  const char *text = rows->n_values ? rows->values_text[0] : rows->from_text;
  char *end;
  strtod(text, &end);
  while (*end == ' ')
    ++end;
  return end;
}

static gr_status row_values(const gr_sweep_spec_t *rows, double **out, size_t *n_out, gr_error_t *err) {
  size_t n = rows->n_values;
  const double from = strtod(rows->from_text, NULL), to = strtod(rows->to_text, NULL),
               step = strtod(rows->step_text, NULL);
  if (!n) {
    if (!(step > 0) || !(to >= from))
      return gr_error_add(err, GR_E_INPUT, "map %s: %s needs from <= to and step > 0 (got %s, %s, %s)",
                          rows->name, rows->param, rows->from_text, rows->to_text, rows->step_text);
    n = (size_t)floor((to - from) / step + 1e-9) + 1;
  }
  if (n > GR_MAX_SWEEP_POINTS)
    return gr_error_add(err, GR_E_INPUT, "map %s: %zu rows; at most %d", rows->name, n, GR_MAX_SWEEP_POINTS);
  double *v = gr_calloc(n, sizeof *v, err);
  if (!v)
    return GR_E_NOMEM;
  for (size_t i = 0; i < n; ++i)
    v[i] = rows->n_values ? strtod(rows->values_text[i], NULL) : from + step * (double)i;
  *out = v;
  *n_out = n;
  return GR_OK;
}

typedef struct {
  const gr_study_map_options_t *o;
  size_t row, n_speeds, total;
} map_progress_t;

static int row_progress(void *user, size_t done, size_t total, const gr_sweep_point_t *point) {
  const map_progress_t *p = user;
  (void)total;
  return p->o->progress(p->o->user, p->row * p->n_speeds + done, p->total, point);
}

/* The overrides of one row: the case's, then every key of the map's param (commas separate keys that
 * take the same value) set to the row's value, written to 17 digits so that every rank and the journal
 * see the very double the row was computed with. */
typedef struct {
  char text[96];
  char keys[sizeof((gr_sweep_spec_t *)0)->param];
  gr_config_override_t *ov;
  size_t n;
} row_set_t;

static gr_status row_set(const gr_study_map_options_t *o, const gr_sweep_spec_t *rows, const char *unit,
                         double value, row_set_t *rs, gr_error_t *err) {
  snprintf(rs->text, sizeof rs->text, "%.17g%s%s", value, unit[0] ? " " : "", unit);
  snprintf(rs->keys, sizeof rs->keys, "%s", rows->param);
  size_t n_keys = 1;
  for (const char *c = rs->keys; *c; ++c)
    n_keys += *c == ',';
  rs->ov = gr_calloc(o->n_set + n_keys, sizeof *rs->ov, err);
  if (!rs->ov)
    return GR_E_NOMEM;
  for (size_t i = 0; i < o->n_set; ++i)
    rs->ov[i] = o->set[i];
  rs->n = o->n_set;
  for (char *k = rs->keys, *next; k && *k; k = next) {
    next = strchr(k, ',');
    if (next)
      *next++ = '\0';
    while (*k == ' ')
      ++k;
    for (size_t e = strlen(k); e && k[e - 1] == ' '; --e)
      k[e - 1] = '\0';
    rs->ov[rs->n++] = (gr_config_override_t){k, rs->text};
  }
  return GR_OK;
}

/* Only each point's numbers stay: a map of thousands of points draws no Poincare section per point. */
static void drop_samples(gr_sweep_t *row) {
  for (size_t k = 0; k < row->n_points; ++k) {
    gr_sweep_point_t *pt = &row->points[k];
    GR_FREE_ALL(pt->strobe, pt->strobe_rate, pt->waterfall);
    pt->strobe = pt->strobe_rate = pt->waterfall = NULL;
  }
}

static gr_status run_row(const char *study_path, const gr_map_spec_t *spec, const gr_study_map_options_t *o,
                         gr_study_map_t *out, size_t r, gr_error_t *err) {
  const gr_sweep_spec_t *rows = &spec->rows;
  row_set_t rs = {0};
  gr_status st = row_set(o, rows, out->unit, out->row_values[r], &rs, err);
  if (st != GR_OK)
    return st;
  gr_study_t study;
  gr_model_t model;
  bool have_study = false, have_model = false;
  if ((st = gr_config_load_overrides(study_path, rs.ov, rs.n, &study, err)) != GR_OK)
    gr_error_add(err, st, "map %s: %s = %s: the study does not load with this value", rows->name, rows->param,
                 rs.text);
  else
    have_study = true;
  if (st == GR_OK && (st = gr_study_build_model(&study, &model, err)) != GR_OK)
    gr_error_add(err, st, "map %s: %s = %s: the model cannot be built", rows->name, rows->param, rs.text);
  else if (st == GR_OK)
    have_model = true;
  if (st == GR_OK) {
    /* key "": a speed sweep; the row's value travels in the fixed overrides */
    gr_sweep_param_t origin = {.study_path = study_path, .fixed = rs.ov, .n_fixed = rs.n};
    gr_sweep_request_t req =
        gr_sweep_request_from_spec(&study, rows, spec->speed_from, spec->speed_to, spec->speed_step);
    req.jobs = o->jobs;
    req.origin = &origin;
    req.dist = o->dist;
    req.journal = o->journal;
    req.resume = o->resume;
    req.interrupt = o->interrupt;
    map_progress_t pr = {o, r, out->n_speeds, out->n_rows * out->n_speeds};
    st = gr_sweep_run(&study, &model, NULL, &req, o->progress ? row_progress : NULL, &pr, &out->rows[r], err);
    if (st != GR_OK)
      gr_error_add(err, st, "map %s: the row %s = %s", rows->name, rows->param, rs.text);
  }
  if (st == GR_OK) {
    drop_samples(&out->rows[r]);
    out->n_chunks += out->rows[r].n_chunks;
    out->resumed_chunks += out->rows[r].resumed_chunks;
  }
  if (have_model)
    gr_model_free(&model);
  if (have_study)
    gr_study_free(&study);
  free(rs.ov);
  return st;
}

gr_status gr_study_map_run(const char *study_path, const gr_study_t *study, const gr_map_spec_t *spec,
                           const gr_study_map_options_t *o, gr_study_map_t *out, gr_error_t *err) {
  (void)study;
  memset(out, 0, sizeof *out);
  out->spec = spec;
  const double t0 = gr_monotonic_seconds();
  snprintf(out->unit, sizeof out->unit, "%s", row_unit(&spec->rows));
  if (!(spec->speed_step > 0) || !(spec->speed_to >= spec->speed_from) || !(spec->speed_from > 0))
    return gr_error_add(err, GR_E_INPUT, "map %s: the speeds need 0 < from <= to and step > 0",
                        spec->rows.name);
  gr_status st = row_values(&spec->rows, &out->row_values, &out->n_rows, err);
  if (st != GR_OK)
    return st;
  out->n_speeds = (size_t)floor((spec->speed_to - spec->speed_from) / spec->speed_step + 1e-9) + 1;
  if ((double)out->n_speeds * (double)out->n_rows > GR_MAX_SWEEP_POINTS) {
    st = gr_error_add(err, GR_E_INPUT, "map %s: %zu speeds x %zu rows; at most %d points", spec->rows.name,
                      out->n_speeds, out->n_rows, GR_MAX_SWEEP_POINTS);
  } else if (!(out->speeds = gr_calloc(out->n_speeds, sizeof *out->speeds, err)) ||
             !(out->rows = gr_calloc(out->n_rows, sizeof *out->rows, err))) {
    st = GR_E_NOMEM;
  }
  for (size_t k = 0; st == GR_OK && k < out->n_speeds; ++k)
    out->speeds[k] = spec->speed_from + spec->speed_step * (double)k;
  for (size_t r = 0; st == GR_OK && r < out->n_rows; ++r)
    st = run_row(study_path, spec, o, out, r, err);
  out->seconds = gr_monotonic_seconds() - t0;
  if (st != GR_OK)
    gr_study_map_free(out);
  return st;
}

void gr_study_map_free(gr_study_map_t *map) {
  if (!map)
    return;
  for (size_t r = 0; map->rows && r < map->n_rows; ++r)
    gr_sweep_free(&map->rows[r]);
  GR_FREE_ALL(map->rows, map->row_values, map->speeds);
  memset(map, 0, sizeof *map);
}
