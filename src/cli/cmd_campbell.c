#include "args.h"
#include "cli.h"
#include "gearrotor/criteria.h"
#include "gearrotor/figures.h"
#include "gearrotor/modal.h"
#include "gearrotor/study.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int parse_args(int argc, char **argv, campbell_args_t *a) {
  *a = (campbell_args_t){.count = 10};
  const int rc = gr_cli_parse(&gr_cli_campbell_spec, argc, argv, &a->c, NULL, a);
  if (rc != 0)
    return rc;
  if (!a->have_from || !a->have_to)
    return gr_cli_usage_error("campbell", "--from and --to are required");
  if (!(a->to > a->from))
    return gr_cli_usage_error("campbell", "--to (%.6g rpm) must be greater than --from (%.6g rpm)",
                              a->to * GR_RPM_PER_RAD_S, a->from * GR_RPM_PER_RAD_S);
  if (a->have_step && !(a->step > 0))
    return gr_cli_usage_error("campbell", "--step must be positive");
  if (a->have_step && (a->to - a->from) / a->step > 100000)
    return gr_cli_usage_error("campbell", "--step gives more than 100000 speeds");
  return 0;
}

static const char *excitation_name(const gr_system_t *sys, const gr_campbell_t *c, const gr_critical_t *cr,
                                   char *buf, size_t len) {
  gr_excitation_name(&c->excitations[cr->excitation], sys, buf, len);
  return buf;
}

static double range_min(const gr_study_t *study) {
  return study->operating.speed_min > 0 ? study->operating.speed_min : study->operating.speed;
}

static double range_max(const gr_study_t *study) {
  return study->operating.speed_max > 0 ? study->operating.speed_max : study->operating.speed;
}

static int write_figure(const char *base, const gr_study_t *study, const gr_campbell_t *c,
                        const gr_separation_t *sep) {
  const gr_system_t *sys = &study->system;
  gr_error_t err;
  gr_error_init(&err);
  const gr_figure_campbell_case_t one = {sys->name, c, sep};
  const gr_figure_campbell_options_t o = {range_min(study), range_max(study), 0, NULL};
  const gr_status st = gr_figures_campbell(base, sys, &one, 1, &o, &err);
  if (st != GR_OK) {
    gr_cli_report(&err);
    return gr_status_exit_code(st);
  }
  return 0;
}

static int write_csv(const char *path, const gr_campbell_t *c) {
  gr_out_t out;
  FILE *f = gr_cli_out_open("campbell", path, &out);
  if (!f)
    return 4;
  fprintf(f, "speed_rpm");
  for (size_t t = 0; t < c->n_tracks; ++t)
    fprintf(f, ",mode%zu_f_hz,mode%zu_zeta,mode%zu_whirl", c->number[t], c->number[t], c->number[t]);
  fputc('\n', f);
  for (size_t s = 0; s < c->n_speeds; ++s) {
    fprintf(f, "%.6f", c->speeds[s] * GR_RPM_PER_RAD_S);
    for (size_t t = 0; t < c->n_tracks; ++t) {
      const size_t k = t * c->n_speeds + s;
      fprintf(f, ",%.9g,%.9g,%s", c->f_hz[k], c->zeta[k], gr_whirl_name(c->whirl[k]));
    }
    fputc('\n', f);
  }
  return gr_cli_out_commit("campbell", &out);
}

int gr_cli_campbell(int argc, char **argv) {
  campbell_args_t a;
  int rc = parse_args(argc, argv, &a);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  const double step = a.have_step ? a.step : (a.to - a.from) / 99.0;
  size_t n = (size_t)floor((a.to - a.from) / step + 1e-9) + 1;
  double *speeds = malloc(n * sizeof *speeds);
  if (!speeds)
    return 4;
  for (size_t i = 0; i < n; ++i)
    speeds[i] = a.from + step * (double)i;

  gr_study_t study;
  gr_model_t model;
  if ((rc = gr_cli_out_check("campbell", a.csv)) == 0 && (rc = gr_cli_figure_check("campbell", a.fig)) == 0)
    rc = gr_cli_load(a.c.files[0], &a.c.sets, &study, &model, GR_CLI_MODAL_MODEL);
  if (rc != 0) {
    free(speeds);
    return rc;
  }
  gr_campbell_t c = {0};
  gr_campbell_cover_t cover;
  gr_modes_t numbering = {0};
  gr_separation_t *sep = NULL;
  gr_error_t err;
  gr_error_init(&err);
  /* Every mode the lines reach inside the diagram: the highest line at --to. */
  gr_excitation_t exc[GR_MAX_EXCITATIONS];
  const size_t n_exc = gr_excitations(&model, exc, GR_MAX_EXCITATIONS);
  double f_need = 0;
  for (size_t e = 0; e < n_exc; ++e)
    f_need = fmax(f_need, exc[e].order * speeds[n - 1] / (2 * GR_PI));
  /* Numbered as `gearrotor modes` numbers them: at the operating speed, put into the grid. */
  double at = study.operating.speed >= a.from && study.operating.speed <= speeds[n - 1]
                  ? study.operating.speed
                  : a.from;
  size_t k_at = n;
  for (size_t i = 0; i < n; ++i)
    if (fabs(speeds[i] - at) <= 1e-9 * fmax(1.0, at))
      k_at = i;
  if (k_at == n) {
    double *more = realloc(speeds, (n + 1) * sizeof *speeds);
    if (!more) {
      rc = 4;
      goto done;
    }
    speeds = more;
    size_t i = n;
    while (i > 0 && speeds[i - 1] > at) {
      speeds[i] = speeds[i - 1];
      --i;
    }
    speeds[i] = at;
    ++n;
  }
  /* The diagram's workers each hold a state matrix and its Hessenberg and Schur forms (16 n^2 doubles):
   * the build's check counted one modal solve only. */
  gr_study_memory_t need;
  gr_status st = gr_study_model_memory(&study, &need, &err);
  if (st == GR_OK) {
    need.campbell = need.libraries + gr_model_bytes(model.n_dof) + gr_campbell_bytes(model.n_dof, n);
    need.peak = need.campbell;
    need.peak_stage = "the Campbell diagram";
    st = gr_study_check_memory(&study, &need, need.peak, "gearrotor campbell", &err);
  }
  if (st == GR_OK)
    st = gr_campbell_cover(&model, speeds, n, (size_t)a.count, f_need, exc, n_exc, &c, &cover, &err);
  if (st == GR_OK)
    st = gr_modal_solve_lowest(&model, at, c.n_tracks, 0.0, &numbering, &err);
  if (st == GR_OK)
    st = gr_campbell_number(&c, &numbering, &err);
  if (st == GR_OK && !(sep = gr_calloc(c.n_critical ? c.n_critical : 1, sizeof *sep, &err)))
    st = GR_E_NOMEM;
  if (st != GR_OK) {
    gr_cli_report(&err);
    rc = gr_status_exit_code(st);
    goto done;
  }
  for (size_t i = 0; i < c.n_critical; ++i)
    gr_separation_judge(&c, &c.critical[i], range_min(&study), range_max(&study), GR_ORDER_MARGIN_DEFAULT,
                        &sep[i]);
  if (a.csv && (rc = write_csv(a.csv, &c)) != 0)
    goto done;
  if (a.fig && (rc = write_figure(a.fig, &study, &c, sep)) != 0)
    goto done;
  char name[128];
  if (a.c.json) {
    json_t *root = json_object();
    json_object_set_new(root, "study", json_string(study.system.name));
    json_t *sp = json_array();
    for (size_t s = 0; s < c.n_speeds; ++s)
      json_array_append_new(sp, json_real(c.speeds[s] * GR_RPM_PER_RAD_S));
    json_object_set_new(root, "speeds_rpm", sp);
    json_t *tracks = json_array();
    for (size_t t = 0; t < c.n_tracks; ++t) {
      json_t *tr = json_object(), *f = json_array(), *z = json_array(), *w = json_array();
      for (size_t s = 0; s < c.n_speeds; ++s) {
        const size_t k = t * c.n_speeds + s;
        json_array_append_new(f, json_real(c.f_hz[k]));
        json_array_append_new(z, json_real(c.zeta[k]));
        json_array_append_new(w, json_string(gr_whirl_name(c.whirl[k])));
      }
      json_object_set_new(tr, "mode", json_integer((json_int_t)c.number[t]));
      json_object_set_new(tr, "f_hz", f);
      json_object_set_new(tr, "zeta", z);
      gr_track_stability_t stab;
      gr_campbell_stability(&c, t, &stab);
      json_object_set_new(tr, "min_log_dec",
                          isfinite(stab.min_log_dec) ? json_real(stab.min_log_dec) : json_null());
      json_object_set_new(tr, "min_log_dec_at_rpm",
                          isfinite(stab.min_at) ? json_real(stab.min_at * GR_RPM_PER_RAD_S) : json_null());
      json_object_set_new(tr, "instability_onset_rpm",
                          isnan(stab.onset) ? json_null() : json_real(stab.onset * GR_RPM_PER_RAD_S));
      json_object_set_new(tr, "whirl", w);
      json_array_append_new(tracks, tr);
    }
    json_object_set_new(root, "tracks", tracks);
    json_t *crit = json_array();
    for (size_t i = 0; i < c.n_critical; ++i) {
      const gr_critical_t *cs = &c.critical[i];
      json_t *o = json_object();
      json_object_set_new(o, "speed_rpm", json_real(cs->speed * GR_RPM_PER_RAD_S));
      json_object_set_new(o, "f_hz", json_real(cs->f_hz));
      char group[16];
      gr_excitation_group(&c.excitations[cs->excitation], group, sizeof group);
      json_object_set_new(o, "mode", json_integer((json_int_t)c.number[cs->track]));
      json_object_set_new(o, "excitation",
                          json_string(excitation_name(&study.system, &c, cs, name, sizeof name)));
      json_object_set_new(o, "group", json_string(group));
      json_object_set_new(o, "order", json_real(cs->order));
      json_object_set_new(o, "margin_percent", json_real(sep[i].margin));
      json_object_set_new(o, "status",
                          json_string(sep[i].status == GR_CRITICAL_INSIDE   ? "inside"
                                      : sep[i].status == GR_CRITICAL_MARGIN ? "within margin"
                                                                            : "clear"));
      json_array_append_new(crit, o);
    }
    json_object_set_new(root, "critical_speeds", crit);
    json_object_set_new(root, "tracks_requested", json_integer(a.count));
    json_object_set_new(root, "f_need_hz", json_real(f_need));
    json_object_set_new(root, "covered", json_boolean(cover.covered));
    json_object_set_new(root, "complete_hz",
                        isfinite(cover.complete_hz) ? json_real(cover.complete_hz) : json_null());
    json_object_set_new(root, "projection_basis", json_integer((json_int_t)c.basis_size));
    json_object_set_new(root, "frequency_error_bound", json_real(c.error_bound));
    json_dumpf(root, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
    json_decref(root);
  } else {
    printf("Campbell diagram of '%s': %zu speeds from %.1f to %.1f rpm, %zu tracked modes\n",
           study.system.name, c.n_speeds, a.from * GR_RPM_PER_RAD_S,
           c.speeds[c.n_speeds - 1] * GR_RPM_PER_RAD_S, c.n_tracks);
    printf("(at least %ld; every mode below %.0f Hz, the highest excitation line at %.0f rpm%s)\n", a.count,
           f_need, c.speeds[c.n_speeds - 1] * GR_RPM_PER_RAD_S,
           cover.covered ? "" : ", NOT reached: modes may be missing");
    if (c.basis_size > 0)
      printf("(a large model: every speed solved on a projection onto %zu vectors, frequencies within "
             "%.1e of the full model's by a refinement check)\n",
             c.basis_size, fmax(c.error_bound, 1e-16));
    printf("Modes numbered by frequency at %.0f rpm.\n", at * GR_RPM_PER_RAD_S);
    printf("%5s %14s %14s  %-9s %-9s %12s %10s  %s\n", "mode", "f at start Hz", "f at end Hz", "whirl",
           "kind", "min log dec", "at rpm", "stability");
    for (size_t t = 0; t < c.n_tracks; ++t) {
      const size_t k0 = t * c.n_speeds, k1 = k0 + c.n_speeds - 1;
      gr_track_stability_t stab;
      gr_campbell_stability(&c, t, &stab);
      char onset[64] = "stable at every speed";
      if (stab.min_log_dec == 0.0)
        snprintf(onset, sizeof onset, "neutral: no damping at %.0f rpm", stab.min_at * GR_RPM_PER_RAD_S);
      if (!isnan(stab.onset))
        snprintf(onset, sizeof onset, "UNSTABLE from %.0f rpm", stab.onset * GR_RPM_PER_RAD_S);
      printf("%5zu %14.3f %14.3f  %-9s %-9s %12.4g %10.0f  %s\n", c.number[t], c.f_hz[k0], c.f_hz[k1],
             gr_whirl_name(c.whirl[k1]), gr_mode_kind_name(c.kind[k1]), stab.min_log_dec,
             stab.min_at * GR_RPM_PER_RAD_S, onset);
    }
    printf("\nCritical speeds (%zu):\n%12s %10s %5s  %-22s %s\n", c.n_critical, "speed (rpm)", "f (Hz)",
           "mode", "excitation", "against the operating range");
    for (size_t i = 0; i < c.n_critical; ++i)
      printf("%12.1f %10.3f %5zu  %-22s %s (%.1f %%)\n", c.critical[i].speed * GR_RPM_PER_RAD_S,
             c.critical[i].f_hz, c.number[c.critical[i].track],
             excitation_name(&study.system, &c, &c.critical[i], name, sizeof name),
             sep[i].status == GR_CRITICAL_INSIDE   ? "INSIDE"
             : sep[i].status == GR_CRITICAL_MARGIN ? "within margin"
                                                   : "clear",
             sep[i].margin);
    if (study.operating.speed_max > study.operating.speed_min) {
      printf("\nOperating range %.0f-%.0f rpm.\n", study.operating.speed_min * GR_RPM_PER_RAD_S,
             study.operating.speed_max * GR_RPM_PER_RAD_S);
    }
  }
done:
  free(sep);
  gr_modes_free(&numbering);
  gr_campbell_free(&c);
  gr_model_free(&model);
  gr_study_free(&study);
  free(speeds);
  return rc;
}
