/* Helpers of the report module shared with its tests; not public API. */
#ifndef GEARROTOR_REPORT_INTERNAL_H
#define GEARROTOR_REPORT_INTERNAL_H

#include <stddef.h>

#include <jansson.h>

#include "gearrotor/orbit.h"
#include "gearrotor/sweep.h"
#include "gearrotor/system.h"

/* Writes the reader's text of a JSON number into buf (NUL-terminated, truncated to n), by the rules in
 * report.h: plus nonzero puts '+' before a positive value, percent nonzero prints a real below 1e5 with
 * one decimal. Anything but a number gives an em dash. */
void gr__report_format_number(const json_t *number, int plus, int percent, char *buf, size_t n);

/* The report's key findings, sentences written from a summary.json object (its sweeps, comparisons,
 * critical speeds and criteria); a new array. */
json_t *gr__report_findings(const json_t *summary);

/* Continues the periodic orbit of a sweep (spec; builder NULL for a speed sweep, else the sweep's
 * study key) from `from` to `to` in the sweep's value units, steps no longer than step, with period
 * doubled branches followed; *period_revs is the orbit's forcing period in driver revolutions. */
gr_status gr__report_continuation(const gr_system_t *sys, const gr_model_t *model,
                                  const gr_sweep_spec_t *spec, const gr_sweep_builder_t *builder, double from,
                                  double to, double step, gr_orbit_progress_fn progress, void *user,
                                  gr_orbit_diagram_t *out, double *period_revs, gr_error_t *err);
/* summary.json's "continuation" of a sweep and the data behind its overlay (value, branch, periods,
 * stable, max |multiplier|, probe, residual); display converts the parameter to the report's unit and
 * probe_scale the probe (m -> um). */
json_t *gr__report_continuation_json(const gr_orbit_diagram_t *d, double period_revs,
                                     double (*display)(double), double probe_scale);
gr_status gr__report_continuation_csv(const char *path, const gr_orbit_diagram_t *d,
                                      double (*display)(double), double probe_scale, gr_error_t *err);

#endif
