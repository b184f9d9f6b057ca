/* gearrotor ucs: the undamped critical-speed map (gr_ucs of modal/ucs.c; docs/forced-response.md). */
#include "args.h"
#include "cli.h"
#include "gearrotor/modal.h"
#include "gearrotor/plot.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define UCS_POINTS 49 /* 8 a decade over the default six decades */
#define UCS_COUNT  3
/* The default range: three decades either side of the bearings' own stiffness. */
#define UCS_DECADES 3.0

static int parse_args(int argc, char **argv, ucs_args_t *a) {
  *a = (ucs_args_t){0};
  const int rc = gr_cli_parse(&gr_cli_ucs_spec, argc, argv, &a->c, NULL, a);
  if (rc != 0)
    return rc;
  if (a->have_from && a->have_to && !(a->to > a->from))
    return gr_cli_usage_error("ucs", "--to (%.6g N/m) must be greater than --from (%.6g N/m)", a->to,
                              a->from);
  if (a->points == 0)
    a->points = UCS_POINTS;
  if (a->count == 0)
    a->count = UCS_COUNT;
  return 0;
}

static double at(const gr_ucs_t *u, size_t i, size_t j) {
  return u->speed[i * u->count + j] * GR_RPM_PER_RAD_S;
}

static json_t *jnum(double v) {
  return isfinite(v) ? json_real(v) : json_null();
}

static int write_csv(const char *path, const gr_study_t *study, const gr_ucs_t *u, size_t n_shafts) {
  gr_out_t out;
  FILE *f = gr_cli_out_open("ucs", path, &out);
  if (!f)
    return 4;
  fprintf(f, "k_n_per_m");
  for (size_t s = 0; s < n_shafts; ++s)
    for (size_t j = 0; j < u[s].count; ++j)
      fprintf(f, ",%s_1x_critical_%zu_rpm", study->system.shafts[s].name, j + 1);
  fputc('\n', f);
  for (size_t i = 0; i < u[0].n_k; ++i) {
    fprintf(f, "%.9g", u[0].k[i]);
    for (size_t s = 0; s < n_shafts; ++s)
      for (size_t j = 0; j < u[s].count; ++j) {
        const double v = at(&u[s], i, j);
        if (isfinite(v))
          fprintf(f, ",%.9g", v);
        else
          fprintf(f, ",");
      }
    fputc('\n', f);
  }
  return gr_cli_out_commit("ucs", &out);
}

/* The bearings' distinct stiffness values (kxx and kyy), each with the names of its bearings. */
typedef struct {
  double k;
  char label[192];
} kline_t;

static size_t bearing_lines(const gr_study_t *study, const gr_ucs_t *u, kline_t *lines, size_t cap) {
  size_t n = 0;
  for (size_t b = 0; b < u->n_bearings; ++b)
    for (int d = 0; d < 2; ++d) {
      const double k = d ? u->bearing_kyy[b] : u->bearing_kxx[b];
      if (!(k > 0.0))
        continue;
      size_t l = 0;
      while (l < n && fabs(lines[l].k - k) > 1e-9 * k)
        l++;
      const char *name = study->system.bearings[b].name;
      if (l == n) {
        if (n == cap)
          continue;
        lines[n].k = k;
        snprintf(lines[n].label, sizeof lines[n].label, "%s", name);
        n++;
      } else if (!strstr(lines[l].label, name)) {
        const size_t len = strlen(lines[l].label);
        snprintf(lines[l].label + len, sizeof lines[l].label - len, ", %s", name);
      }
    }
  for (size_t l = 0; l < n; ++l) {
    /* a line every bearing shares says so in few words (the label sits at the line's top) */
    size_t shared = 0;
    for (size_t b = 0; b < u->n_bearings; ++b)
      shared += fabs(u->bearing_kxx[b] - lines[l].k) <= 1e-9 * lines[l].k &&
                fabs(u->bearing_kyy[b] - lines[l].k) <= 1e-9 * lines[l].k;
    if (shared == u->n_bearings && u->n_bearings > 1)
      snprintf(lines[l].label, sizeof lines[l].label, "all %zu bearings", u->n_bearings);
    const size_t len = strlen(lines[l].label);
    snprintf(lines[l].label + len, sizeof lines[l].label - len, ": %.3g N/m", lines[l].k);
  }
  return n;
}

static int figure(const char *base, const gr_study_t *study, const gr_model_t *model, const gr_ucs_t *u,
                  const gr_ucs_t *built, size_t n_shafts) {
  const size_t nk = u[0].n_k;
  double *x = malloc(nk * sizeof *x), *y = malloc(nk * sizeof *y);
  gr_error_t err;
  gr_error_init(&err);
  gr_plot_chart_t *chart = NULL;
  gr_status st = !x || !y ? GR_E_NOMEM : GR_OK;
  char title[GR_NAME_MAX + 64];
  snprintf(title, sizeof title, "Undamped critical-speed map: %s", study->system.name);
  gr_plot_options_t o = gr_plot_options_default();
  o.title = title;
  o.x_label = "bearing stiffness <i>k</i> (N/m), every bearing, both radial directions";
  o.y_label = "critical speed (driver rpm)";
  o.legend_outside = true;
  if (st == GR_OK)
    st = gr_plot_chart_create(&o, &chart, &err);
  if (st == GR_OK)
    st = gr_plot_chart_axis(chart, GR_PLOT_AXIS_X, GR_PLOT_LOG, u[0].k[0], u[0].k[nk - 1], &err);
  /* whole decades on the speed axis, so that it carries at least two labelled ticks */
  double lo = INFINITY, hi = 0.0;
  for (size_t s = 0; s < n_shafts; ++s)
    for (size_t q = 0; q < nk * u[s].count; ++q)
      if (isfinite(u[s].speed[q]) && u[s].speed[q] > 0.0) {
        lo = fmin(lo, u[s].speed[q] * GR_RPM_PER_RAD_S);
        hi = fmax(hi, u[s].speed[q] * GR_RPM_PER_RAD_S);
      }
  if (st == GR_OK && hi > 0.0)
    st = gr_plot_chart_axis(chart, GR_PLOT_AXIS_Y, GR_PLOT_LOG, pow(10.0, floor(log10(lo))),
                            pow(10.0, ceil(log10(hi))), &err);
  for (size_t s = 0; s < n_shafts && st == GR_OK; ++s)
    for (size_t j = 0; j < u[s].count && st == GR_OK; ++j) {
      size_t n = 0;
      for (size_t i = 0; i < nk; ++i)
        if (isfinite(at(&u[s], i, j))) {
          x[n] = u[s].k[i];
          y[n++] = at(&u[s], i, j);
        }
      if (n < 2)
        continue;
      char label[GR_NAME_MAX + 48];
      snprintf(label, sizeof label, "critical %zu, 1X %s", j + 1, study->system.shafts[s].name);
      const gr_plot_series_t ser = {.x = x,
                                    .y = y,
                                    .n = n,
                                    .label = label,
                                    .color = (int)(j % 8),
                                    .dash =
                                        s == model->driver_shaft ? GR_PLOT_DASH_SOLID : GR_PLOT_DASH_DASHED};
      st = gr_plot_chart_add_series(chart, &ser, &err);
    }
  kline_t lines[16];
  const size_t n_lines = bearing_lines(study, &u[0], lines, 16);
  for (size_t l = 0; l < n_lines && st == GR_OK; ++l)
    st = gr_plot_chart_add_ref_line(chart, GR_PLOT_AXIS_X, lines[l].k, lines[l].label, 0, &err);
  /* The machine as built, where its bearings are all alike (then it lies on the curves). */
  if (n_lines == 1) {
    /* criticals within 15 % of each other share one label (two labels would crowd their markers) */
    const gr_ucs_t *b = &built[model->driver_shaft];
    for (size_t j = 0; j < b->count && st == GR_OK;) {
      const double v = at(b, 0, j);
      if (!isfinite(v)) {
        ++j;
        continue;
      }
      char label[160];
      int len = snprintf(label, sizeof label, "%.0f", v);
      size_t e = j + 1;
      for (; e < b->count && isfinite(at(b, 0, e)) && at(b, 0, e) <= 1.15 * v && len < 120; ++e)
        len += snprintf(label + len, sizeof label - (size_t)len, ", %.0f", at(b, 0, e));
      snprintf(label + len, sizeof label - (size_t)len, " rpm");
      st = gr_plot_chart_add_label(chart, lines[0].k, v, label, &err);
      j = e;
    }
  }
  if (st == GR_OK)
    st = gr_plot_chart_write(chart, base, &err);
  gr_plot_chart_free(chart);
  free(x);
  free(y);
  if (st != GR_OK) {
    gr_cli_report(&err);
    return gr_status_exit_code(st);
  }
  return 0;
}

int gr_cli_ucs(int argc, char **argv) {
  ucs_args_t a;
  int rc = parse_args(argc, argv, &a);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if ((rc = gr_cli_out_check("ucs", a.csv)) != 0 || (rc = gr_cli_figure_check("ucs", a.fig)) != 0)
    return rc;
  gr_study_t study;
  gr_model_t model;
  rc = gr_cli_load(a.c.files[0], &a.c.sets, &study, &model, GR_CLI_MODAL_MODEL);
  if (rc != 0)
    return rc;
  const size_t n_shafts = model.n_shafts, count = (size_t)a.count, nk = (size_t)a.points;
  gr_ucs_t *u = calloc(n_shafts + 1, sizeof *u), *built = calloc(n_shafts + 1, sizeof *built);
  double *k = malloc(nk * sizeof *k);
  if (!u || !built || !k) {
    rc = 4;
    goto done;
  }
  double kmin = INFINITY, kmax = 0.0;
  for (size_t b = 0; b < model.n_bearings; ++b) {
    const double kb[2] = {model.bearings[b].kxx, model.bearings[b].kyy};
    for (int d = 0; d < 2; ++d)
      if (kb[d] > 0.0) {
        kmin = fmin(kmin, kb[d]);
        kmax = fmax(kmax, kb[d]);
      }
  }
  if (model.n_bearings == 0 || !(kmax > 0.0)) {
    rc = gr_cli_usage_error("ucs", "%s has no bearing with a radial stiffness to vary", a.c.files[0]);
    goto done;
  }
  const double from = a.have_from ? a.from : kmin * pow(10.0, -UCS_DECADES);
  const double to = a.have_to ? a.to : kmax * pow(10.0, UCS_DECADES);
  if (!(to > from)) {
    rc = gr_cli_usage_error("ucs", "%s (%.6g N/m) must be greater than %s (%.6g N/m)",
                            a.have_to ? "--to" : "the default --to", to,
                            a.have_from ? "--from" : "the default --from", from);
    goto done;
  }
  for (size_t i = 0; i < nk; ++i)
    k[i] = from * pow(to / from, (double)i / (double)(nk - 1));
  gr_error_t err;
  gr_error_init(&err);
  const double own = 0.0;
  for (size_t s = 0; s < n_shafts && rc == 0; ++s) {
    const double order = fabs(model.spin_ratio[s]);
    gr_status st = gr_ucs(&model, k, nk, count, order, &u[s], &err);
    if (st == GR_OK)
      st = gr_ucs(&model, &own, 1, count, order, &built[s], &err);
    if (st != GR_OK) {
      gr_cli_report(&err);
      rc = gr_status_exit_code(st);
    }
  }
  if (rc != 0)
    goto done;
  if (a.csv && (rc = write_csv(a.csv, &study, u, n_shafts)) != 0)
    goto done;
  if (a.fig && (rc = figure(a.fig, &study, &model, u, built, n_shafts)) != 0)
    goto done;

  if (a.c.json) {
    json_t *root = json_object();
    json_object_set_new(root, "study", json_string(study.system.name));
    json_object_set_new(root, "n_dof", json_integer((json_int_t)model.n_dof));
    json_t *jk = json_array();
    for (size_t i = 0; i < nk; ++i)
      json_array_append_new(jk, json_real(k[i]));
    json_object_set_new(root, "k_n_per_m", jk);
    json_t *jb = json_array();
    for (size_t b = 0; b < model.n_bearings; ++b) {
      json_t *o = json_object();
      json_object_set_new(o, "name", json_string(study.system.bearings[b].name));
      json_object_set_new(o, "kxx", json_real(model.bearings[b].kxx));
      json_object_set_new(o, "kyy", json_real(model.bearings[b].kyy));
      json_array_append_new(jb, o);
    }
    json_object_set_new(root, "bearings", jb);
    json_t *js = json_array();
    for (size_t s = 0; s < n_shafts; ++s) {
      json_t *o = json_object();
      json_object_set_new(o, "shaft", json_string(study.system.shafts[s].name));
      json_object_set_new(o, "order", json_real(u[s].order));
      json_t *jc = json_array();
      for (size_t j = 0; j < count; ++j) {
        json_t *c = json_object(), *sp = json_array(), *f = json_array(), *kind = json_array(),
               *wh = json_array();
        for (size_t i = 0; i < nk; ++i) {
          const size_t q = i * count + j;
          const bool ok = isfinite(u[s].speed[q]);
          json_array_append_new(sp, jnum(at(&u[s], i, j)));
          json_array_append_new(f, jnum(u[s].f_hz[q]));
          json_array_append_new(kind, ok ? json_string(gr_mode_kind_name(u[s].kind[q])) : json_null());
          json_array_append_new(wh, ok ? json_string(gr_whirl_name(u[s].whirl[q])) : json_null());
        }
        json_object_set_new(c, "number", json_integer((json_int_t)(j + 1)));
        json_object_set_new(c, "speed_rpm", sp);
        json_object_set_new(c, "f_hz", f);
        json_object_set_new(c, "kind", kind);
        json_object_set_new(c, "whirl", wh);
        json_array_append_new(jc, c);
      }
      json_object_set_new(o, "criticals", jc);
      json_t *ja = json_array();
      for (size_t j = 0; j < count; ++j) {
        const bool ok = isfinite(built[s].speed[j]);
        json_t *c = json_object();
        json_object_set_new(c, "speed_rpm", jnum(at(&built[s], 0, j)));
        json_object_set_new(c, "kind", ok ? json_string(gr_mode_kind_name(built[s].kind[j])) : json_null());
        json_object_set_new(c, "whirl", ok ? json_string(gr_whirl_name(built[s].whirl[j])) : json_null());
        json_array_append_new(ja, c);
      }
      json_object_set_new(o, "at_bearings", ja);
      json_array_append_new(js, o);
    }
    json_object_set_new(root, "shafts", js);
    json_dumpf(root, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
    json_decref(root);
    goto done;
  }

  printf("Undamped critical-speed map of '%s' (%zu DOF): every bearing at k in both radial directions, no "
         "damping, gyroscopics on; speeds in driver rpm\n",
         study.system.name, model.n_dof);
  printf("bearings as built (in-contact radial stiffness):\n");
  for (size_t b = 0; b < model.n_bearings; ++b)
    printf("  %-20s kxx %.4g N/m, kyy %.4g N/m\n", study.system.bearings[b].name, model.bearings[b].kxx,
           model.bearings[b].kyy);
  for (size_t s = 0; s < n_shafts; ++s) {
    printf("criticals for 1X %s (excitation = %.6g x driver speed) at the bearings as built:",
           study.system.shafts[s].name, u[s].order);
    for (size_t j = 0; j < count; ++j) {
      const double v = at(&built[s], 0, j);
      if (isfinite(v))
        printf(" %.1f (%s, %s)", v, gr_mode_kind_name(built[s].kind[j]), gr_whirl_name(built[s].whirl[j]));
    }
    printf("\n");
  }
  printf("\n%12s", "k (N/m)");
  for (size_t s = 0; s < n_shafts; ++s)
    for (size_t j = 0; j < count; ++j) {
      char h[GR_NAME_MAX + 32];
      snprintf(h, sizeof h, "%s %zu", study.system.shafts[s].name, j + 1);
      printf(" %12.12s", h);
    }
  printf("\n");
  for (size_t i = 0; i < nk; ++i) {
    printf("%12.4g", k[i]);
    for (size_t s = 0; s < n_shafts; ++s)
      for (size_t j = 0; j < count; ++j) {
        const double v = at(&u[s], i, j);
        if (isfinite(v))
          printf(" %12.1f", v);
        else
          printf(" %12s", "-");
      }
    printf("\n");
  }
done:
  for (size_t s = 0; u && built && s < n_shafts; ++s) {
    gr_ucs_free(&u[s]);
    gr_ucs_free(&built[s]);
  }
  free(u);
  free(built);
  free(k);
  gr_model_free(&model);
  gr_study_free(&study);
  return rc;
}
