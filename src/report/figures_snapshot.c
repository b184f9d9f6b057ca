/* Snapshot figures of one time response (the paper's Figure 2), drawn with the plot module. */
#include "gearrotor/figures.h"

#include "gearrotor/analysis.h"
#include "gearrotor/plot.h"
#include "gearrotor/sweep.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Display scale and unit of a probe: metres in um, m/s in mm/s, as engineers read gear vibration. */
static double scale_of(const char *unit, const char **shown) {
  if (!strcmp(unit, "m")) {
    *shown = "µm";
    return 1e6;
  }
  if (!strcmp(unit, "m/s")) {
    *shown = "mm/s";
    return 1e3;
  }
  *shown = unit;
  return 1.0;
}

/* The numbers a figure draws, as CSV in data_dir/NAME.csv (nothing when data_dir is NULL). */
static gr_status write_xy(const char *data_dir, const char *name, const char *head_x, const char *head_y,
                          const double *x, const double *y, size_t n, gr_error_t *err) {
  if (!data_dir)
    return GR_OK;
  char *path = gr_strdup_printf(err, "%s/%s.csv", data_dir, name);
  if (!path)
    return GR_E_NOMEM;
  FILE *f = fopen(path, "w");
  gr_status st = GR_OK;
  if (!f) {
    st = gr_error_add(err, GR_E_IO, "figures: %s: cannot create", path);
  } else {
    fprintf(f, "%s,%s\n", head_x, head_y);
    for (size_t i = 0; i < n; ++i)
      fprintf(f, "%.9g,%.9g\n", x[i], y[i]);
    const bool bad = ferror(f) != 0;
    if (fclose(f) != 0 || bad)
      st = gr_error_add(err, GR_E_IO, "figures: %s: cannot write", path);
  }
  free(path);
  return st;
}

/* Smallest and largest of a column over the whole record, in the shown unit. */
static void column_range(const gr_simulation_t *sim, size_t p, double scale, double range[2]) {
  range[0] = INFINITY;
  range[1] = -INFINITY;
  for (size_t i = 0; i < sim->n_samples; ++i) {
    const double v = scale * sim->values[i * sim->n_probes + p];
    range[0] = fmin(range[0], v);
    range[1] = fmax(range[1], v);
  }
}

static size_t find(const gr_simulation_t *sim, const char *name) {
  for (size_t p = 0; p < sim->n_probes; ++p)
    if (!strcmp(sim->probes[p].name, name))
      return p;
  return (size_t)-1;
}

/* Column p of the last n samples, scaled. */
static double *column(const gr_simulation_t *sim, size_t p, size_t first, size_t n, double scale,
                      gr_error_t *err) {
  double *c = gr_calloc(n ? n : 1, sizeof *c, err);
  if (c)
    for (size_t i = 0; i < n; ++i)
      c[i] = scale * sim->values[(first + i) * sim->n_probes + p];
  return c;
}

static gr_status spectrum_figure(const gr_system_t *sys, const gr_model_t *model, const gr_simulation_t *sim,
                                 size_t probe, double speed, int spr, const char *base, const char *title,
                                 const char *data_dir, gr_error_t *err) {
  const char *unit;
  const double scale = scale_of(sim->probes[probe].unit, &unit);
  const size_t n = sim->n_samples - 1; /* whole revolutions */
  gr_spectrum_plan_t *plan = NULL;
  gr_spectrum_t spec = {0};
  gr_peak_t *peaks = NULL;
  size_t n_peaks = 0;
  double *x = column(sim, probe, 0, n, scale, err);
  gr_status st = x ? gr_spectrum_plan_create(n, GR_WINDOW_HANN, &plan, err) : GR_E_NOMEM;
  if (st == GR_OK)
    st = gr_spectrum_compute(plan, x, (double)spr * speed / (2 * GR_PI), true, &spec, err);
  gr_peak_options_t po;
  gr_peak_options_default(&po);
  po.max_peaks = 8;
  if (st == GR_OK)
    st = gr_spectrum_find_peaks(&spec, &po, &peaks, &n_peaks, err);
  gr_base_freq_t bases[16];
  const size_t n_bases = gr_forcing_frequencies(sys, model, speed, bases, 16);
  gr_naming_options_t no;
  gr_naming_options_default(&no);
  no.tol_bins = 2;
  if (st == GR_OK && n_peaks && n_bases)
    st = gr_spectrum_name_peaks(&spec, peaks, n_peaks, bases, n_bases, &no, err);
  gr_plot_peak_t marks[8];
  size_t n_marks = 0;
  for (size_t i = 0; st == GR_OK && i < n_peaks && n_marks < 8; ++i)
    if (peaks[i].name[0])
      marks[n_marks++] = (gr_plot_peak_t){peaks[i].freq, peaks[i].amp, peaks[i].name};
  if (st == GR_OK) {
    char ylabel[96];
    snprintf(ylabel, sizeof ylabel, "amplitude (%s)", unit);
    gr_plot_options_t opt = gr_plot_options_default();
    opt.title = title;
    opt.x_label = "frequency <i>f</i> (Hz)";
    opt.y_label = ylabel;
    const gr_plot_spectrum_t data = {spec.freq + 1, spec.amp + 1, spec.n_bins - 1, marks, n_marks, 0};
    st = gr_plot_spectrum(&data, &opt, base, err);
    char head[96];
    snprintf(head, sizeof head, "amplitude [%s]", !strcmp(unit, "µm") ? "um" : unit);
    if (st == GR_OK)
      st = write_xy(data_dir, "spectrum", "frequency_hz", head, spec.freq + 1, spec.amp + 1, spec.n_bins - 1,
                    err);
  }
  free(peaks);
  gr_spectrum_free(&spec);
  gr_spectrum_plan_destroy(plan);
  free(x);
  return st;
}

gr_status gr_figures_snapshot(const gr_system_t *sys, const gr_model_t *model, const gr_simulation_t *sim,
                              size_t probe, size_t rate, double speed, int spr, const char *dir,
                              const char *data_dir, gr_error_t *err) {
  if (sim->n_samples < (size_t)(2 * spr + 1))
    return gr_error_add(err, GR_E_INPUT, "snapshot figures: record at least 2 revolutions (--revs 2)");
  const char *pu, *ru;
  const double ps = scale_of(sim->probes[probe].unit, &pu), rs = scale_of(sim->probes[rate].unit, &ru);
  const char *name = sim->probes[probe].name;
  char *base = NULL, title[256], xl[128], yl[128];
  const double rpm = speed * 60 / (2 * GR_PI);
  /* the last two revolutions for the time history, the last five for the portraits */
  const size_t n_time = sim->n_samples < (size_t)(2 * spr + 1) ? sim->n_samples : (size_t)(2 * spr + 1);
  const size_t n_port = sim->n_samples < (size_t)(5 * spr + 1) ? sim->n_samples : (size_t)(5 * spr + 1);
  gr_plot_options_t opt = gr_plot_options_default();

  double *t = gr_calloc(n_time, sizeof *t, err),
         *y = column(sim, probe, sim->n_samples - n_time, n_time, ps, err);
  gr_status st = t && y ? GR_OK : GR_E_NOMEM;
  if (st == GR_OK) {
    const double t0 = sim->t[sim->n_samples - n_time];
    for (size_t i = 0; i < n_time; ++i)
      t[i] = 1e3 * (sim->t[sim->n_samples - n_time + i] - t0);
    snprintf(title, sizeof title, "%s at %.0f rpm: the last two revolutions", name, rpm);
    snprintf(yl, sizeof yl, "%s (%s)", name, pu);
    opt.title = title;
    opt.x_label = "time <i>t</i> (ms)";
    opt.y_label = yl;
    const double *series[1] = {y};
    free(base);
    base = gr_strdup_printf(err, "%s/time", dir);
    st = gr_plot_time_history(t, series, NULL, 1, n_time, &opt, base, err);
    char head[160];
    snprintf(head, sizeof head, "%s [%s]", name, !strcmp(pu, "µm") ? "um" : pu);
    if (st == GR_OK)
      st = write_xy(data_dir, "time", "time_ms", head, t, y, n_time, err);
  }
  free(t);
  free(y);
  if (st == GR_OK) {
    snprintf(title, sizeof title, "Spectrum of %s at %.0f rpm (Hann, %zu revolutions)", name, rpm,
             (sim->n_samples - 1) / (size_t)spr);
    free(base);
    base = gr_strdup_printf(err, "%s/spectrum", dir);
    st = spectrum_figure(sys, model, sim, probe, speed, spr, base, title, data_dir, err);
  }
  double *x = NULL, *v = NULL;
  if (st == GR_OK) {
    x = column(sim, probe, sim->n_samples - n_port, n_port, ps, err);
    v = column(sim, rate, sim->n_samples - n_port, n_port, rs, err);
    st = x && v ? GR_OK : GR_E_NOMEM;
  }
  snprintf(xl, sizeof xl, "%s (%s)", name, pu);
  snprintf(yl, sizeof yl, "d/dt %s (%s)", name, ru);
  char hx[160], hv[160];
  snprintf(hx, sizeof hx, "%s [%s]", name, !strcmp(pu, "µm") ? "um" : pu);
  snprintf(hv, sizeof hv, "d/dt %s [%s]", name, !strcmp(ru, "mm/s") ? "mm/s" : ru);
  /* A Poincare map of a periodic state is one point repeated to rounding: autoscaled, its 1e-8 spread
   * would fill the axes like a cloud. Both portraits span at least the signal's own range, so the map's
   * points sit where they lie on the orbit of the phase portrait beside it. */
  double range_x[2], range_v[2];
  column_range(sim, probe, ps, range_x);
  column_range(sim, rate, rs, range_v);
  if (st == GR_OK) {
    snprintf(title, sizeof title, "Phase portrait at %.0f rpm (last five revolutions)", rpm);
    opt.title = title;
    opt.x_label = xl;
    opt.y_label = yl;
    memcpy(opt.cover_x, range_x, sizeof range_x);
    memcpy(opt.cover_y, range_v, sizeof range_v);
    free(base);
    base = gr_strdup_printf(err, "%s/phase", dir);
    st = gr_plot_phase_portrait(x, v, n_port, &opt, base, err);
    if (st == GR_OK)
      st = write_xy(data_dir, "phase", hx, hv, x, v, n_port, err);
  }
  free(x);
  free(v);
  x = v = NULL;
  if (st == GR_OK) {
    /* one point per least common forcing period, over the whole record */
    const double period = gr_forcing_strobe_revs(sys, model, speed);
    const size_t stride = (size_t)llround(period * spr), n = (sim->n_samples - 1) / stride + 1;
    x = gr_calloc(n, sizeof *x, err);
    v = gr_calloc(n, sizeof *v, err);
    st = x && v ? GR_OK : GR_E_NOMEM;
    for (size_t i = 0; st == GR_OK && i < n; ++i) {
      x[i] = ps * sim->values[i * stride * sim->n_probes + probe];
      v[i] = rs * sim->values[i * stride * sim->n_probes + rate];
    }
    if (st == GR_OK) {
      const char *note = gr_forcing_is_periodic(sys, model) ? "" : "; forcing not periodic";
      if (period == 1)
        snprintf(title, sizeof title, "Poincaré map at %.0f rpm (every driver revolution%s)", rpm, note);
      else
        snprintf(title, sizeof title, "Poincaré map at %.0f rpm (every %g driver revolutions%s)", rpm, period,
                 note);
      opt.title = title;
      free(base);
      base = gr_strdup_printf(err, "%s/poincare", dir);
      st = gr_plot_poincare(x, v, n, &opt, base, err);
      if (st == GR_OK)
        st = write_xy(data_dir, "poincare", hx, hv, x, v, n, err);
    }
  }
  free(x);
  free(v);
  x = v = NULL;
  if (st == GR_OK && sys->n_gears) {
    char nx[160], ny[160];
    snprintf(nx, sizeof nx, "%s.x", sys->gears[0].name);
    snprintf(ny, sizeof ny, "%s.y", sys->gears[0].name);
    const size_t px = find(sim, nx), py = find(sim, ny);
    if (px != (size_t)-1 && py != (size_t)-1) {
      x = column(sim, px, sim->n_samples - n_port, n_port, 1e6, err);
      v = column(sim, py, sim->n_samples - n_port, n_port, 1e6, err);
      st = x && v ? GR_OK : GR_E_NOMEM;
      if (st == GR_OK) {
        snprintf(title, sizeof title, "Orbit of the %s centre at %.0f rpm", sys->gears[0].name, rpm);
        snprintf(xl, sizeof xl, "<i>x</i> (µm)");
        snprintf(yl, sizeof yl, "<i>y</i> (µm)");
        opt.title = title;
        opt.x_label = xl;
        opt.y_label = yl;
        opt.cover_x[0] = opt.cover_x[1] = opt.cover_y[0] = opt.cover_y[1] = 0;
        free(base);
        base = gr_strdup_printf(err, "%s/orbit", dir);
        st = gr_plot_orbit(x, v, n_port, &opt, base, err);
        if (st == GR_OK)
          st = write_xy(data_dir, "orbit", "x [um]", "y [um]", x, v, n_port, err);
      }
    }
  }
  GR_FREE_ALL(x, v, base);
  return st;
}
