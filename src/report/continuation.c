/* The periodic orbit of a study's sweep, continued over the sweep's range (orbit module, through the
 * gear adapter of the study module): its stability, the bifurcation points and their kind, for the
 * report's bifurcation diagram, its table and the no_period_doubling criterion. */
#include "gearrotor/gear_orbit.h"
#include "report_internal.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

gr_status gr__report_continuation(const gr_system_t *sys, const gr_model_t *model,
                                  const gr_sweep_spec_t *spec, const gr_sweep_builder_t *builder, double from,
                                  double to, double step, gr_orbit_progress_fn progress, void *user,
                                  gr_orbit_diagram_t *out, double *period_revs, gr_error_t *err) {
  memset(out, 0, sizeof *out);
  gr_gear_orbit_opts_t go = gr_gear_orbit_opts_default();
  go.builder = builder;
  if (spec->probe[0])
    snprintf(go.probe, sizeof go.probe, "%s", spec->probe);
  gr_gear_orbit_t *g = NULL;
  double *y = NULL;
  gr_status st = gr_gear_orbit_create(sys, model, &go, &g, err);
  if (st == GR_OK && !(y = gr_calloc(2 * model->n_dof, sizeof *y, err)))
    st = GR_E_NOMEM;
  /* The sweep's own transient settles the first orbit, as it settled the sweep's first point. */
  const double transient = spec->transient_revs > 0 ? spec->transient_revs : sys->simulate.transient_revs;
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
    *period_revs = gr_gear_orbit_period_revs(g);
    st = gr_orbit_continue(&pb, y, &o, progress, user, out, err);
  }
  if (st != GR_OK)
    gr_error_add(err, st, "run: sweep '%s': continuation of the periodic orbit from %g to %g failed",
                 spec->name, from, to);
  free(y);
  gr_gear_orbit_free(g);
  return st;
}

json_t *gr__report_continuation_json(const gr_orbit_diagram_t *d, double period_revs,
                                     double (*display)(double), double probe_scale) {
  json_t *o = json_object(), *bifs = json_array(), *branches = json_array();
  json_object_set_new(o, "period_revs", json_real(period_revs));
  json_object_set_new(o, "points", json_integer((json_int_t)d->n_points));
  json_object_set_new(o, "stop_reason", json_string(d->stop_reason));
  for (size_t b = 0; b < d->n_branches; ++b) {
    const gr_orbit_branch_t *br = &d->branches[b];
    if (!br->count)
      continue; /* a branch switch that found no orbit */
    size_t stable = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = br->first; k < br->first + br->count; ++k) {
      stable += d->points[k].stable;
      lo = fmin(lo, display(d->points[k].p));
      hi = fmax(hi, display(d->points[k].p));
    }
    json_array_append_new(branches,
                          json_pack("{s:I, s:I, s:I, s:f, s:f}", "periods", (json_int_t)br->periods, "points",
                                    (json_int_t)br->count, "stable_points", (json_int_t)stable, "from",
                                    isfinite(lo) ? lo : 0.0, "to", isfinite(hi) ? hi : 0.0));
  }
  for (size_t i = 0; i < d->n_bifs; ++i) {
    const gr_orbit_bif_t *b = &d->bifs[i];
    const gr_orbit_point_t *pt = &d->points[b->after_point < d->n_points ? b->after_point : 0];
    const double probe = pt->n_probes ? probe_scale * pt->probes[0] : NAN;
    json_t *j = json_pack("{s:s, s:f, s:f, s:f, s:f, s:f, s:b, s:I}", "type", gr_bif_type_name(b->type),
                          "value", display(b->p), "bracket_from", display(b->p_lo), "bracket_to",
                          display(b->p_hi), "multiplier_re", b->mu_re, "multiplier_im", b->mu_im, "refined",
                          b->refined, "periods", (json_int_t)d->branches[b->branch].periods);
    json_object_set_new(j, "probe", isfinite(probe) ? json_real(probe) : json_null());
    json_array_append_new(bifs, j);
  }
  json_object_set_new(o, "branches", branches);
  json_object_set_new(o, "bifurcations", bifs);
  return o;
}

gr_status gr__report_continuation_csv(const char *path, const gr_orbit_diagram_t *d,
                                      double (*display)(double), double probe_scale, gr_error_t *err) {
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f)
    return gr_error_add(err, GR_E_IO, "run: %s: cannot write", tmp);
  fprintf(f, "value,branch,periods,stable,max_abs_multiplier,probe,residual\n");
  for (size_t k = 0; k < d->n_points; ++k) {
    const gr_orbit_point_t *p = &d->points[k];
    fprintf(f, "%.9g,%zu,%zu,%d,%.9g,", display(p->p), p->branch, p->periods, p->stable ? 1 : 0,
            p->max_abs_mu);
    if (p->n_probes && isfinite(p->probes[0]))
      fprintf(f, "%.9g", probe_scale * p->probes[0]);
    fprintf(f, ",%.3g\n", p->residual);
  }
  const bool bad = ferror(f) != 0;
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    remove(tmp);
    return gr_error_add(err, GR_E_IO, "run: %s: cannot write", path);
  }
  return GR_OK;
}
