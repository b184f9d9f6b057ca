/* The unbalance response of a study, drawn with the plot module: the Bode pair, amplitude (log) and
 * phase against the driver speed, per probe, the operating range shaded and the determined peaks
 * labelled with their speed and amplification factor (API 684 half-power). */
#include "gearrotor/figures.h"

#include "gearrotor/plot.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Peak labels at most: the table lists every peak. */
#define MAX_LABELS 8

static double probe_scale(const gr_probe_t *p) {
  return p->unit[0] == 'r' ? 1e3 : 1e6;
}

gr_status gr_figures_response(const char *base, const char *phase_base, const gr_system_t *sys,
                              const gr_figure_response_t *fig, gr_error_t *err) {
  const gr_unbalance_response_t *r = fig ? fig->r : NULL;
  if (!r || r->n_speeds < 2 || !r->n_probes)
    return gr_error_add(err, GR_E_INPUT, "figures: an unbalance response figure needs two speeds or more");
  const size_t n = r->n_speeds, np = r->n_probes, nc = r->n_components;
  double *x = gr_calloc(n, sizeof *x, err), *y = gr_calloc(n * np * (nc ? nc : 1), sizeof *y, err);
  gr_status st = x && y ? GR_OK : GR_E_NOMEM;
  for (size_t s = 0; st == GR_OK && s < n; ++s)
    x[s] = r->speeds[s] * GR_RPM_PER_RAD_S;
  char title[300];
  snprintf(title, sizeof title, "Unbalance response of %s (linear model)", sys->name);
  bool tilt = false;
  for (size_t p = 0; p < np; ++p)
    tilt = tilt || fig->probes[p].unit[0] == 'r';
  for (int which = 0; which < 2 && st == GR_OK; ++which) {
    gr_plot_options_t o = gr_plot_options_default();
    o.title = fig->title ? fig->title : title;
    o.x_label = "driver speed <i>n</i> (rpm)";
    o.y_label = which == 0 ? (tilt ? "amplitude, 0-peak (µm; mrad for a tilt)" : "amplitude, 0-peak (µm)")
                           : "phase (deg)";
    o.legend_outside = true;
    gr_plot_chart_t *chart = NULL;
    st = gr_plot_chart_create(&o, &chart, err);
    /* Four decades below the tallest peak: the response near 0 rpm tends to 0 and would otherwise
     * stretch the log axis over decades nobody reads. */
    double top = 0;
    for (size_t p = 0; p < np; ++p)
      for (size_t s = 0; s < n; ++s)
        top = fmax(top, probe_scale(&fig->probes[p]) * r->peak[s * np + p]);
    const double bottom = top > 0 ? top * 1e-4 : 1e-6;
    if (st == GR_OK && which == 0)
      st = gr_plot_chart_axis(chart, GR_PLOT_AXIS_Y, GR_PLOT_LOG, bottom, top > 0 ? 2 * top : 1, err);
    if (st == GR_OK && which == 1)
      st = gr_plot_chart_axis(chart, GR_PLOT_AXIS_Y, GR_PLOT_LINEAR, -180, 180, err);
    if (st == GR_OK && fig->range_to > fig->range_from)
      st = gr_plot_chart_add_span(chart, GR_PLOT_AXIS_X, fig->range_from * GR_RPM_PER_RAD_S,
                                  fig->range_to * GR_RPM_PER_RAD_S, "operating range", err);
    if (which == 0) {
      /* The combined amplitude of each probe; a log axis holds the resonances and the flanks alike. */
      for (size_t p = 0; p < np && st == GR_OK; ++p) {
        double *yp = y + p * n;
        const double k = probe_scale(&fig->probes[p]);
        for (size_t s = 0; s < n; ++s)
          yp[s] = fmax(k * r->peak[s * np + p], bottom);
        const gr_plot_series_t ser = {.x = x,
                                      .y = yp,
                                      .n = n,
                                      .label = fig->probes[p].name,
                                      .color = (int)(p % 8),
                                      .dash = GR_PLOT_DASH_SOLID};
        st = gr_plot_chart_add_series(chart, &ser, err);
      }
      /* The tallest determined peaks first, labelled at the probe's combined curve. */
      size_t n_lab = 0;
      for (size_t p = 0; p < np && st == GR_OK; ++p)
        for (size_t c = 0; c < nc && st == GR_OK; ++c) {
          const size_t pc = p * nc + c;
          for (size_t j = 0; j < fig->n_peaks[pc] && st == GR_OK && n_lab < MAX_LABELS; ++j) {
            const gr_af_peak_t *pk = &fig->peaks[pc * fig->peaks_cap + j];
            if (!pk->determined)
              continue;
            char label[200];
            snprintf(label, sizeof label, "%s %.0f rpm, AF %.3g", fig->probes[p].name,
                     pk->speed * GR_RPM_PER_RAD_S, pk->af);
            st = gr_plot_chart_add_label(chart, x[pk->index], y[p * n + pk->index], label, err);
            ++n_lab;
          }
        }
    } else {
      for (size_t p = 0; p < np && st == GR_OK; ++p)
        for (size_t c = 0; c < nc && st == GR_OK; ++c) {
          double *yp = y + (p * nc + c) * n;
          for (size_t s = 0; s < n; ++s) {
            const double complex a = r->amplitude[(s * nc + c) * np + p];
            yp[s] = cabs(a) > 0 ? carg(a) * 180 / GR_PI : NAN;
          }
          char label[200];
          if (nc > 1)
            snprintf(label, sizeof label, "%s, %s", fig->probes[p].name,
                     fig->shaft_names ? fig->shaft_names[c] : "?");
          else
            snprintf(label, sizeof label, "%s", fig->probes[p].name);
          const gr_plot_series_t ser = {.x = x,
                                        .y = yp,
                                        .n = n,
                                        .label = label,
                                        .color = (int)(p % 8),
                                        .dash = c == 0 ? GR_PLOT_DASH_SOLID : GR_PLOT_DASH_DASHED};
          st = gr_plot_chart_add_series(chart, &ser, err);
        }
    }
    if (st == GR_OK)
      st = gr_plot_chart_write(chart, which == 0 ? base : phase_base, err);
    gr_plot_chart_free(chart);
  }
  free(x);
  free(y);
  return st;
}
