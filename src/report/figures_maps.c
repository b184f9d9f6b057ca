/* State-map figures and data: a study's analyses.maps, and `gearrotor map --out`. */
#include "gearrotor/figures.h"
#include "gearrotor/plot.h"
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The probe's RMS in the unit the figures show it in: um for a length, else as recorded. */
static double rms_scale(const gr_study_map_t *m, const char **unit) {
  const char *u = m->n_rows ? m->rows[0].unit : "";
  if (!strcmp(u, "m")) {
    *unit = "µm";
    return 1e6;
  }
  *unit = u;
  return 1;
}

bool gr_figures_map_has_lambda(const gr_study_map_t *m) {
  for (size_t r = 0; r < m->n_rows; ++r)
    for (size_t k = 0; k < m->rows[r].n_points; ++k)
      if (isfinite(m->rows[r].points[k].lambda1))
        return true;
  return false;
}

gr_status gr_figures_map(const gr_study_map_t *m, const char *base, const char *lambda_base,
                         gr_error_t *err) {
  const size_t nx = m->n_speeds, ny = m->n_rows, n = nx * ny;
  double *x = gr_calloc(nx ? nx : 1, sizeof *x, err), *rms = gr_calloc(n ? n : 1, sizeof *rms, err),
         *lambda = gr_calloc(n ? n : 1, sizeof *lambda, err);
  int *state = gr_calloc(n ? n : 1, sizeof *state, err);
  size_t *period = gr_calloc(n ? n : 1, sizeof *period, err);
  unsigned char *apart = gr_calloc(n ? n : 1, sizeof *apart, err);
  gr_status st = x && rms && lambda && state && period && apart ? GR_OK : GR_E_NOMEM;
  bool any_apart = false;
  const char *unit = "";
  const double scale = rms_scale(m, &unit);
  for (size_t k = 0; st == GR_OK && k < nx; ++k)
    x[k] = m->speeds[k] * GR_RPM_PER_RAD_S;
  for (size_t r = 0; st == GR_OK && r < ny; ++r)
    for (size_t k = 0; k < nx; ++k) {
      const gr_sweep_point_t *p = gr_study_map_point(m, r, k);
      const size_t i = r * nx + k;
      const bool ok = p->status == GR_OK;
      state[i] = ok ? (int)p->label : -1;
      period[i] = p->period;
      rms[i] = ok ? p->rms * scale : NAN;
      lambda[i] = ok ? p->lambda1 : NAN;
      /* contact lost on the drive flank: what the design review's no_contact_loss reads */
      apart[i] = ok && p->n_mesh_loads &&
                 p->mesh_loads[0].separation_fraction + p->mesh_loads[0].back_flank_fraction > 0;
      any_apart |= apart[i];
    }
  char y_label[400];
  const gr_sweep_spec_t *rows = &m->spec->rows;
  snprintf(y_label, sizeof y_label, "%s%s%s%s", rows->param, m->unit[0] ? " (" : "",
           !strcmp(m->unit, "um") ? "µm" : m->unit, m->unit[0] ? ")" : "");
  gr_plot_options_t opt = gr_plot_options_default();
  opt.x_label = "driver speed <i>n</i> (rpm)";
  opt.y_label = y_label;
  opt.width = 900;
  opt.height = 520;
  opt.legend_outside = true;
  char contour_unit[24];
  snprintf(contour_unit, sizeof contour_unit, "%s", unit);
  if (st == GR_OK) {
    const gr_plot_state_map_t data = {.x = x,
                                      .y = m->row_values,
                                      .nx = nx,
                                      .ny = ny,
                                      .state = state,
                                      .period = period,
                                      .contour = rms,
                                      .contour_unit = contour_unit[0] ? contour_unit : NULL,
                                      .flag = any_apart ? apart : NULL,
                                      .flag_label = "teeth separate (mesh 1)"};
    st = gr_plot_state_map(&data, &opt, base, err);
  }
  if (st == GR_OK && lambda_base) {
    const gr_plot_value_map_t data = {.x = x,
                                      .y = m->row_values,
                                      .nx = nx,
                                      .ny = ny,
                                      .value = lambda,
                                      .value_label = "λ<sub>1</sub> (1/s)",
                                      .zero_label = "λ<sub>1</sub> = 0"};
    st = gr_plot_value_map(&data, &opt, lambda_base, err);
  }
  GR_FREE_ALL(x, rms, lambda, state, period, apart);
  return st;
}

gr_status gr_figures_map_csv(const gr_study_map_t *m, const char *path, gr_error_t *err) {
  FILE *f = gr__csv_open(path, err);
  if (!f)
    return GR_E_IO;
  char value_col[300];
  snprintf(value_col, sizeof value_col, "%s%s%s", m->spec->rows.param, m->unit[0] ? "_" : "", m->unit);
  gr__csv_text(f, value_col);
  const char *u = m->n_rows ? m->rows[0].unit : "";
  fprintf(
      f,
      ",speed_rpm,state,period,rms_%s,peak_to_peak_%s,mean_%s,lambda1_per_s,k01,mesh1_separation_fraction,"
      "mesh1_back_flank_fraction,mesh1_kv,from_orbit,message\n",
      u, u, u);
  for (size_t r = 0; r < m->n_rows; ++r)
    for (size_t k = 0; k < m->n_speeds; ++k) {
      const gr_sweep_point_t *p = gr_study_map_point(m, r, k);
      char lab[48];
      gr_state_text(p->label, p->period, p->status != GR_OK, lab, sizeof lab);
      fprintf(f, "%.9g,%.9g,%s,%zu,", m->row_values[r], p->speed * GR_RPM_PER_RAD_S, lab, p->period);
      const bool ok = p->status == GR_OK;
      gr__csv_number(f, ok ? p->rms : NAN);
      fputc(',', f);
      gr__csv_number(f, ok ? p->peak_to_peak : NAN);
      fputc(',', f);
      gr__csv_number(f, ok ? p->mean : NAN);
      fputc(',', f);
      gr__csv_number(f, ok ? p->lambda1 : NAN);
      fputc(',', f);
      gr__csv_number(f, ok ? p->k01 : NAN);
      const bool loads = ok && p->n_mesh_loads;
      fputc(',', f);
      gr__csv_number(f, loads ? p->mesh_loads[0].separation_fraction : NAN);
      fputc(',', f);
      gr__csv_number(f, loads ? p->mesh_loads[0].back_flank_fraction : NAN);
      fputc(',', f);
      gr__csv_number(f, loads ? p->mesh_loads[0].kv : NAN);
      fprintf(f, ",%d,", p->from_orbit ? 1 : 0);
      gr__csv_text(f, ok ? "" : p->message);
      fputc('\n', f);
    }
  return gr__csv_close(f, path, err);
}
