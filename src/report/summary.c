/* summary.json of a computed study (docs/summary-schema.md): the machine-readable form of everything the
 * report shows. The page is rendered from it, so a number a reviewer reads is a number a pipeline can
 * check. Paths name files of the study folder; a figure or data file is named only when it was written
 * (the writer runs first), so no link of the report points at nothing. */
#include "report_internal.h"

#include "gearrotor/criteria.h"
#include "gearrotor/solve.h"

#include <complex.h>
#include <math.h>
#include <nettle/sha2.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

typedef struct {
  const gr_study_result_t *res;
  const gr__summary_info_t *info;
  const char *dir; /* the study folder being written */
} ctx_t;

static json_t *num(double v) {
  return isfinite(v) ? json_real(v) : json_null();
}

/* The relative path when the file exists in the study folder, else null. */
static json_t *existing(const ctx_t *x, const char *rel) {
  char *abs = gr_strdup_printf(NULL, "%s/%s", x->dir, rel);
  const bool ok = abs && access(abs, R_OK) == 0;
  free(abs);
  return ok ? json_string(rel) : json_null();
}

/* A figure {base, data} when BASE.png exists; data is null when that file does not. */
static json_t *figure(const ctx_t *x, const char *base, const char *data) {
  char png[600];
  snprintf(png, sizeof png, "%s.png", base);
  json_t *p = existing(x, png);
  if (json_is_null(p))
    return p;
  json_decref(p);
  return json_pack("{s:s, s:o}", "base", base, "data", data ? existing(x, data) : json_null());
}

void gr__report_case_prefix(const gr_study_case_t *c, char *buf, size_t len) {
  if (c->variant)
    snprintf(buf, len, "variant-%s/", c->name);
  else
    buf[0] = '\0';
}

/* ---- model ---- */

static json_t *param_row(const char *group, const char *name, const char *value) {
  return json_pack("{s:s, s:s, s:s, s:s}", "group", group, "name", name, "value", value, "source",
                   "study file");
}

/* "A at order o (phase p deg)" or "A at f Hz": a harmonic component as the study gives it. */
static void harmonic_text(const gr_harmonic_t *h, const char *unit, char *buf, size_t len) {
  if (h->order > 0)
    snprintf(buf, len, "%.4g %s at order %.6g of its shaft, phase %.4g deg", h->amplitude, unit, h->order,
             h->phase * 180 / GR_PI);
  else
    snprintf(buf, len, "%.4g %s at %.6g Hz, phase %.4g deg", h->amplitude, unit, h->frequency,
             h->phase * 180 / GR_PI);
}

/* What forces the time responses beside the mesh stiffness and the unbalance: the transmission error,
 * the torques and their ripple, the harmonic excitations at nodes (docs/model.md). */
static void forcing_rows(const gr_system_t *s, json_t *params) {
  char v[256], g[96], n[96];
  for (size_t i = 0; i < s->n_meshes; ++i) {
    const gr_mesh_t *me = &s->meshes[i];
    snprintf(g, sizeof g, "mesh %s", me->name);
    if (me->te_mean != 0) {
      snprintf(v, sizeof v, "%.4g um", 1e6 * me->te_mean);
      json_array_append_new(params, param_row(g, "transmission error, mean", v));
    }
    for (size_t k = 0; k < me->n_te; ++k) {
      snprintf(n, sizeof n, "transmission error at %zu f_m", k + 1);
      snprintf(v, sizeof v, "cos %.4g um, sin %.4g um", 1e6 * me->te_cos[k], 1e6 * me->te_sin[k]);
      json_array_append_new(params, param_row(g, n, v));
    }
  }
  const gr_torque_t *t[2] = {&s->drive, &s->load};
  static const char *const who[2] = {"drive", "load"};
  for (int w = 0; w < 2; ++w)
    for (size_t k = 0; k < t[w]->n_harmonics; ++k) {
      snprintf(g, sizeof g, "%s on %s", who[w], s->shafts[t[w]->shaft].name);
      snprintf(n, sizeof n, "torque ripple %s%zu", who[w], k + 1);
      harmonic_text(&t[w]->harmonics[k], "N*m", v, sizeof v);
      json_array_append_new(params, param_row(g, n, v));
    }
  static const char *const dirs[6] = {"x", "y", "z", "theta_x", "theta_y", "theta_z"};
  for (size_t i = 0; i < s->n_excitations; ++i) {
    const gr_node_excitation_t *e = &s->excitations[i];
    snprintf(g, sizeof g, "excitation %s", e->name);
    snprintf(n, sizeof n, "%s at %s, %.4g mm",
             e->direction >= 0 && e->direction < 6 ? dirs[e->direction] : "?", s->shafts[e->shaft].name,
             1e3 * e->position);
    harmonic_text(&e->harmonic, e->direction >= 3 ? "N*m" : "N", v, sizeof v);
    json_array_append_new(params, param_row(g, n, v));
  }
}

static json_t *model_json(const ctx_t *x) {
  const gr_system_t *s = &x->res->base.study.system;
  const gr_model_t *model = &x->res->base.model;
  json_t *m = json_object(), *params = json_array(), *ks = json_array();
  json_object_set_new(m, "dof", json_integer((json_int_t)model->n_dof));
  json_object_set_new(m, "nodes", json_integer((json_int_t)model->n_nodes));
  json_object_set_new(m, "shafts", json_integer((json_int_t)s->n_shafts));
  json_object_set_new(m, "gears", json_integer((json_int_t)s->n_gears));
  json_object_set_new(m, "bearings", json_integer((json_int_t)s->n_bearings));
  json_object_set_new(m, "meshes", json_integer((json_int_t)s->n_meshes));
  /* What the time response integrates, and how well it stands for the full model. */
  const gr_reduced_t *red = model->reduced;
  json_object_set_new(m, "reduction",
                      red ? json_pack("{s:I, s:I, s:I, s:I, s:f, s:f, s:I}", "coordinates",
                                      (json_int_t)red->model.n_dof, "boundary", (json_int_t)red->n_boundary,
                                      "modes", (json_int_t)red->n_modes, "static", (json_int_t)red->n_static,
                                      "max_error_pct", 100 * red->max_error, "f_limit_hz", red->f_limit,
                                      "checked", (json_int_t)red->n_checked)
                          : json_null());
  char v[128], g[96];
  for (size_t i = 0; i < s->n_shafts; ++i) {
    snprintf(g, sizeof g, "shaft %s", s->shafts[i].name);
    snprintf(v, sizeof v, "%.1f mm", 1e3 * gr_shaft_length(&s->shafts[i]));
    json_array_append_new(params, param_row(g, "length", v));
    snprintf(v, sizeof v, "%zu", s->shafts[i].n_segments);
    json_array_append_new(params, param_row(g, "segments", v));
  }
  for (size_t i = 0; i < s->n_gears; ++i) {
    const gr_gear_t *gr = &s->gears[i];
    snprintf(g, sizeof g, "gear %s", gr->name);
    snprintf(v, sizeof v, "%d", gr->teeth);
    json_array_append_new(params, param_row(g, "teeth", v));
    snprintf(v, sizeof v, "%.3g mm", 1e3 * gr->normal_module);
    json_array_append_new(params, param_row(g, "normal module", v));
    snprintf(v, sizeof v, "%.3g deg", gr->helix_angle * 180 / GR_PI);
    json_array_append_new(params, param_row(g, "helix angle", v));
    snprintf(v, sizeof v, "%.3g mm", 1e3 * gr->face_width);
    json_array_append_new(params, param_row(g, "face width", v));
    snprintf(v, sizeof v, "%.4g kg", gr->mass);
    json_array_append_new(params, param_row(g, "mass", v));
    snprintf(v, sizeof v, "%.3g um", 1e6 * gr->eccentricity);
    json_array_append_new(params, param_row(g, "eccentricity", v));
  }
  for (size_t i = 0; i < s->n_meshes; ++i) {
    snprintf(g, sizeof g, "mesh %s", s->meshes[i].name);
    snprintf(v, sizeof v, "%.4g N/m", model->n_meshes > i ? model->meshes[i].stiffness : NAN);
    json_array_append_new(params, param_row(g, "mean stiffness k0", v));
    snprintf(v, sizeof v, "%.3g um", 1e6 * s->meshes[i].backlash);
    json_array_append_new(params, param_row(g, "backlash (half)", v));
  }
  forcing_rows(s, params);
  const gr_operating_t *op = &x->res->base.study.operating;
  snprintf(v, sizeof v, "%.0f rpm (range %.0f-%.0f rpm)", op->speed * GR_RPM_PER_RAD_S,
           op->speed_min * GR_RPM_PER_RAD_S, op->speed_max * GR_RPM_PER_RAD_S);
  json_array_append_new(params, param_row("operating", "speed", v));
  json_object_set_new(m, "parameters", params);
  json_object_set_new(m, "assumed", gr__report_assumed(x->info->study_path));
  /* Two definitions of "shaft stiffness" meet here: the model's is the force over the deflection at the
   * gear with the shaft on its own (elastic) bearings, the paper's is not stated (its 2.61e7 N/m follows
   * from no textbook formula for L and D, docs/paper.md); so the row also gives the model's value on
   * pinned supports, the definition a reader most likely compares with. */
  for (size_t sh = 0; sh < s->n_shafts; ++sh)
    for (size_t gi = 0; gi < s->n_gears; ++gi) {
      if (s->gears[gi].shaft != sh)
        continue;
      double k = NAN, k_pinned = NAN;
      gr_error_t e;
      gr_error_init(&e);
      if (gr_shaft_lateral_stiffness(s, sh, gi, false, &k, &e) != GR_OK)
        k = NAN;
      if (gr_shaft_lateral_stiffness(s, sh, gi, true, &k_pinned, &e) != GR_OK)
        k_pinned = NAN;
      const double ref = sh < 8 ? s->reference_shaft_stiffness[sh] : NAN;
      json_array_append_new(ks, json_pack("{s:s, s:s, s:o, s:o, s:o}", "shaft", s->shafts[sh].name, "gear",
                                          s->gears[gi].name, "model_n_per_m", num(k), "pinned_n_per_m",
                                          num(k_pinned), "reference_n_per_m", num(ref)));
      break;
    }
  json_object_set_new(m, "shaft_stiffness", ks);
  json_object_set_new(m, "render", existing(x, "fig/assembly.png"));
  return m;
}

/* ---- modes, Campbell diagram, critical speeds ---- */

static json_t *modes_json(const ctx_t *x, const gr_study_case_t *c, const char *prefix) {
  const gr_study_modal_t *m = &c->modal;
  json_t *list = json_array();
  size_t listed = 0;
  for (size_t k = 0; k < m->modes.n_modes && listed < m->n_listed; ++k) {
    const gr_mode_t *md = &m->modes.modes[k];
    char label[24], video[64], poster[64];
    gr_mode_label(md, label, sizeof label);
    snprintf(video, sizeof video, "video/mode-%s.mp4", label);
    snprintf(poster, sizeof poster, "fig/mode-%s.png", label);
    const bool drawn = !c->variant && x->info->videos_written && x->info->videos_written[k];
    json_array_append_new(
        list, json_pack("{s:s, s:o, s:f, s:f, s:s, s:s, s:o, s:o, s:o}", "label", label, "number",
                        md->rigid ? json_null() : json_integer((json_int_t)md->number), "f_hz", md->f_hz,
                        "zeta", md->zeta, "whirl", gr_whirl_name(md->whirl), "kind",
                        md->rigid ? "rigid" : gr_mode_kind_name(md->kind), "mesh_energy_percent",
                        num(100 * m->mesh_energy[k]), "video", drawn ? existing(x, video) : json_null(),
                        "poster", drawn ? existing(x, poster) : json_null()));
    listed += !md->rigid;
  }
  (void)prefix;
  return list;
}

static const char *rule_name(gr_separation_rule r) {
  return r == GR_SEPARATION_API684 ? "API 684" : "order margin";
}

static json_t *critical_json(const gr_study_case_t *c, size_t k) {
  const gr_study_modal_t *m = &c->modal;
  const gr_campbell_t *cb = &m->campbell;
  const gr_critical_t *cr = &cb->critical[k];
  const gr_separation_t *sep = &m->separation[k];
  char exc[96], group[16], mode[24];
  gr_excitation_name(&cb->excitations[cr->excitation], &c->study.system, exc, sizeof exc);
  gr_excitation_group(&cb->excitations[cr->excitation], group, sizeof group);
  snprintf(mode, sizeof mode, "%zu", cb->number[cr->track]);
  /* The mode's whirl and kind at the diagram speed nearest the crossing. */
  size_t nearest = 0;
  for (size_t i = 1; i < cb->n_speeds; ++i)
    if (fabs(cb->speeds[i] - cr->speed) < fabs(cb->speeds[nearest] - cr->speed))
      nearest = i;
  const size_t at = cr->track * cb->n_speeds + nearest;
  json_t *o = json_object();
  json_object_set_new(o, "speed_rpm", json_real(cr->speed * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "f_hz", json_real(cr->f_hz));
  json_object_set_new(o, "mode", json_integer((json_int_t)cb->number[cr->track]));
  json_object_set_new(o, "whirl", json_string(gr_whirl_name(cb->whirl[at])));
  json_object_set_new(o, "kind", json_string(gr_mode_kind_name(cb->kind[at])));
  json_object_set_new(o, "excitation", json_string(exc));
  json_object_set_new(o, "group", json_string(group));
  json_object_set_new(o, "order", json_real(cr->order));
  /* How much of the mode's strain energy the mesh holds, from the modes at the modes speed. */
  const gr_mode_t *md = gr_modes_find(&m->modes, cb->number[cr->track]);
  json_object_set_new(o, "mesh_energy_percent",
                      md ? num(100 * m->mesh_energy[md - m->modes.modes]) : json_null());
  json_object_set_new(o, "rule", json_string(rule_name(sep->rule)));
  json_object_set_new(o, "margin_percent", json_real(sep->margin));
  json_object_set_new(o, "required_percent", num(sep->required));
  json_object_set_new(o, "zeta", num(sep->zeta));
  json_object_set_new(o, "amplification", num(sep->af));
  json_object_set_new(o, "status", json_string(gr__report_status_name(sep->status)));
  json_object_set_new(o, "status_id",
                      json_string(sep->status == GR_CRITICAL_INSIDE   ? "inside"
                                  : sep->status == GR_CRITICAL_MARGIN ? "margin"
                                                                      : "clear"));
  json_object_set_new(o, "passed", json_boolean(sep->passed));
  return o;
}

static json_t *excitations_json(const gr_study_case_t *c) {
  const gr_study_modal_t *m = &c->modal;
  const gr_campbell_t *cb = &m->campbell;
  json_t *arr = json_array();
  for (size_t e = 0; e < cb->n_excitations; ++e) {
    const gr_excitation_t *x = &cb->excitations[e];
    char name[96], group[16];
    gr_excitation_name(x, &c->study.system, name, sizeof name);
    gr_excitation_group(x, group, sizeof group);
    const bool api = x->kind == GR_EXCITATION_SHAFT && x->harmonic == 1;
    json_array_append_new(arr, json_pack("{s:s, s:s, s:f, s:s, s:f, s:f}", "name", name, "group", group,
                                         "order", x->order, "rule", api ? "API 684" : "order margin",
                                         "f_min_hz", x->order * m->n_min / (2 * GR_PI), "f_max_hz",
                                         x->order * m->n_max / (2 * GR_PI)));
  }
  return arr;
}

/* The sentence that says how far the diagram looks and why: the reviewer must know that the tracked
 * modes do not stop short of the excitation. */
static void coverage_text(const gr_study_case_t *c, char *buf, size_t len) {
  const gr_study_modal_t *m = &c->modal;
  const gr_campbell_cover_t *cv = &m->cover;
  char top[96] = "";
  if (m->campbell.n_excitations)
    gr_excitation_name(&m->campbell.excitations[m->top_excitation], &c->study.system, top, sizeof top);
  const bool api = m->campbell.n_excitations &&
                   m->campbell.excitations[m->top_excitation].kind == GR_EXCITATION_SHAFT &&
                   m->campbell.excitations[m->top_excitation].harmonic == 1;
  const int n =
      snprintf(buf, len,
               "%zu modes tracked (the study asks for at least %zu): the highest excitation in range, "
               "%s at %.0f rpm, plus its %.0f %% margin reaches %.0f Hz",
               cv->tracked, cv->requested, top, m->n_max * GR_RPM_PER_RAD_S,
               api ? 26.0 : 100 * m->order_margin, cv->f_need_hz);
  if (n < 0 || (size_t)n >= len)
    return;
  if (cv->covered && cv->tracked >= cv->flexible)
    snprintf(buf + n, len - (size_t)n, "; the model's %zu flexible modes are all tracked.", cv->flexible);
  else if (cv->covered)
    snprintf(buf + n, len - (size_t)n,
             ", and the highest tracked mode stays at or above %.0f Hz over the diagram.", cv->f_top_hz);
  else if (cv->complete_hz > 0 && cv->complete_hz < cv->f_need_hz)
    snprintf(
        buf + n, len - (size_t)n,
        ", but the modes are known only up to %.0f Hz (the highest tracked one falls to %.0f Hz): above, "
        "the roots crowd where damping makes them overdamped, and modes up to %.0f Hz may be missing "
        "from the diagram.",
        cv->complete_hz, cv->f_top_hz, cv->f_need_hz);
  else
    snprintf(
        buf + n, len - (size_t)n,
        ", but the highest tracked mode falls to %.0f Hz: modes between may be missing from the diagram.",
        cv->f_top_hz);
  const size_t used = strlen(buf);
  if (m->campbell.basis_size > 0 && used < len)
    snprintf(buf + used, len - used,
             " The model is large: its speeds were solved on a projection onto %zu vectors (its undamped "
             "modes and their static corrections), whose frequencies are within %.1e (relative) of the full "
             "model's by a refinement check.",
             m->campbell.basis_size, fmax(m->campbell.error_bound, 1e-16));
}

static json_t *campbell_json(const ctx_t *x, const gr_study_case_t *c, const char *prefix) {
  const gr_study_modal_t *m = &c->modal;
  if (!m->have_campbell)
    return json_null();
  char data[128], crit[128];
  snprintf(data, sizeof data, "data/%scampbell.csv", prefix);
  snprintf(crit, sizeof crit, "data/%scritical-speeds.csv", prefix);
  json_t *o = json_object(), *list = json_array();
  /* Variants are drawn over the base's figures, so only the base has its own. */
  json_object_set_new(o, "figure", c->variant ? json_null() : figure(x, "fig/campbell", data));
  json_object_set_new(o, "figure_shaft_orders",
                      c->variant ? json_null() : figure(x, "fig/campbell-shaft-orders", data));
  json_object_set_new(o, "data", existing(x, data));
  json_object_set_new(o, "critical_data", existing(x, crit));
  json_object_set_new(o, "from_rpm", json_real(m->from * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "to_rpm", json_real(m->to * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "from_requested_rpm", json_real(m->from_requested * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "to_requested_rpm", json_real(m->to_requested * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "range_from_rpm", json_real(m->n_min * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "range_to_rpm", json_real(m->n_max * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "tracks", json_integer((json_int_t)m->cover.tracked));
  json_object_set_new(o, "tracks_requested", json_integer((json_int_t)m->cover.requested));
  json_object_set_new(o, "flexible_modes", json_integer((json_int_t)m->cover.flexible));
  json_object_set_new(o, "f_need_hz", json_real(m->cover.f_need_hz));
  json_object_set_new(o, "f_top_hz", num(m->cover.f_top_hz));
  json_object_set_new(o, "covered", json_boolean(m->cover.covered));
  json_object_set_new(o, "complete_hz", num(m->cover.complete_hz));
  /* a large model's speeds solved on a projection: its size and the refinement check's bound */
  json_object_set_new(o, "projection_basis", json_integer((json_int_t)m->campbell.basis_size));
  json_object_set_new(o, "frequency_error_bound", json_real(m->campbell.error_bound));
  char text[1000];
  coverage_text(c, text, sizeof text);
  json_object_set_new(o, "coverage", json_string(text));
  json_object_set_new(o, "order_margin_percent", json_real(100 * m->order_margin));
  json_object_set_new(o, "excitations", excitations_json(c));
  size_t near = 0;
  for (size_t k = 0; k < m->campbell.n_critical; ++k) {
    json_array_append_new(list, critical_json(c, k));
    near += m->separation[k].status != GR_CRITICAL_CLEAR;
  }
  json_object_set_new(o, "critical", list);
  json_object_set_new(o, "critical_near", json_integer((json_int_t)near));
  json_object_set_new(o, "any_near", json_boolean(near > 0));
  return o;
}

static json_t *modal_json(const ctx_t *x, const gr_study_case_t *c) {
  const gr_study_modal_t *m = &c->modal;
  if (!m->have_modes)
    return json_null();
  char prefix[GR_NAME_MAX + 16], data[160], numbering[300];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(data, sizeof data, "data/%smodes.csv", prefix);
  snprintf(
      numbering, sizeof numbering,
      "Flexible modes are numbered 1, 2, ... in order of frequency at %.0f rpm; rigid-body modes are R1, "
      "R2, ... (0 Hz). The Campbell tracks, critical speeds and criteria use the same numbers.",
      m->speed * GR_RPM_PER_RAD_S);
  json_t *o = json_object();
  json_object_set_new(o, "speed_rpm", json_real(m->speed * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "numbering", json_string(numbering));
  json_object_set_new(o, "listed", json_integer((json_int_t)m->n_listed));
  json_object_set_new(o, "requested", json_integer((json_int_t)m->count_requested));
  json_object_set_new(o, "modes", c->study.analyses.modes ? modes_json(x, c, prefix) : json_array());
  json_object_set_new(o, "data", existing(x, data));
  json_object_set_new(o, "campbell", campbell_json(x, c, prefix));
  return o;
}

/* ---- the unbalance response ---- */

/* What the linear model leaves out, in docs/forced-response.md's words. */
static const char RESPONSE_LINEAR_NOTE[] =
    "Linear model, as the modes and the Campbell diagram: the mesh acts with its mean stiffness and the "
    "teeth are taken in contact (backlash ignored, the dead zone never opened); the bearings act with their "
    "in-contact stiffness (the clearance is not in this response). The mesh stiffness variation and the "
    "transmission error are not excitations here: they belong to the time response. Where the teeth "
    "separate or a journal leaves contact inside its clearance, the sweeps and snapshots describe the "
    "machine, not this response (docs/forced-response.md, Limitations).";

static const char *shaft_of(const gr_system_t *sys, size_t shaft) {
  return shaft < sys->n_shafts ? sys->shafts[shaft].name : "?";
}

static json_t *response_json(const ctx_t *x, const gr_study_case_t *c) {
  const gr_study_response_t *u = &c->response;
  if (!u->have)
    return json_null();
  const gr_unbalance_response_t *r = &u->r;
  const gr_system_t *sys = &c->study.system;
  const size_t np = r->n_probes, nc = r->n_components;
  char prefix[GR_NAME_MAX + 16], data[160];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(data, sizeof data, "data/%sresponse.csv", prefix);
  json_t *o = json_object(), *comps = json_array(), *probes = json_array(), *peaks = json_array(),
         *unb = json_array();
  json_object_set_new(o, "figure", c->variant ? json_null() : figure(x, "fig/response", data));
  json_object_set_new(o, "figure_phase", c->variant ? json_null() : figure(x, "fig/response-phase", data));
  json_object_set_new(o, "data", existing(x, data));
  json_object_set_new(o, "from_rpm", json_real(r->speeds[0] * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "to_rpm", json_real(r->speeds[r->n_speeds - 1] * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "step_rpm", json_real(u->step * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "speeds", json_integer((json_int_t)r->n_speeds));
  json_object_set_new(o, "range_from_rpm", json_real(u->range_from * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "range_to_rpm", json_real(u->range_to * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "linear_note", json_string(RESPONSE_LINEAR_NOTE));
  /* The unbalance applied: the test unbalance of analyses.response.unbalance, or the machine's. */
  const gr_response_unbalance_t *ub = &u->unbalance;
  for (size_t g = 0; g < sys->n_gears && g < ub->n_gears; ++g)
    if (ub->eccentricity[g] > 0)
      json_array_append_new(unb, json_pack("{s:s, s:s, s:f, s:f}", "gear", sys->gears[g].name, "shaft",
                                           shaft_of(sys, sys->gears[g].shaft), "eccentricity_um",
                                           1e6 * ub->eccentricity[g], "mass_kg", sys->gears[g].mass));
  json_object_set_new(o, "unbalance", unb);
  static const char *const sources[] = {[GR_RESPONSE_UNBALANCE_MACHINE] = "machine",
                                        [GR_RESPONSE_UNBALANCE_GRADE] = "test_grade",
                                        [GR_RESPONSE_UNBALANCE_GEARS] = "test_gears"};
  json_object_set_new(o, "unbalance_source", json_string(sources[ub->kind]));
  json_object_set_new(o, "unbalance_text", json_string(ub->text));
  const bool grade = ub->kind == GR_RESPONSE_UNBALANCE_GRADE;
  json_object_set_new(o, "unbalance_grade_mm_s", grade ? json_real(ub->grade * 1e3) : json_null());
  json_object_set_new(o, "unbalance_grade_speed_rpm",
                      grade ? json_real(ub->top_speed * GR_RPM_PER_RAD_S) : json_null());
  char note[600];
  if (ub->kind == GR_RESPONSE_UNBALANCE_MACHINE)
    snprintf(note, sizeof note,
             "the unbalance of its gears, their eccentricity (the same unbalance the time responses carry)");
  else if (grade)
    snprintf(note, sizeof note,
             "a test unbalance (API 684 practice), ISO 21940-11 balance grade G %.3g: each gear e = G / its "
             "shaft's speed at the operating range's top, %.0f rpm of the driver. Only this response and "
             "max_unbalance_response apply it; the time responses carry the machine's own unbalance%s",
             ub->grade * 1e3, ub->top_speed * GR_RPM_PER_RAD_S, c->model.n_unbalance ? "" : " (none here)");
  else
    snprintf(note, sizeof note,
             "a test unbalance given per gear (analyses.response.unbalance). Only this response and its "
             "criterion apply it; the time responses carry the machine's own unbalance%s",
             c->model.n_unbalance ? "" : " (none here)");
  json_object_set_new(o, "unbalance_note", json_string(note));
  for (size_t k = 0; k < nc; ++k)
    json_array_append_new(comps, json_pack("{s:s, s:f}", "shaft", shaft_of(sys, r->component_shaft[k]),
                                           "spin_ratio", r->component_ratio[k]));
  json_object_set_new(o, "components", comps);
  size_t n_determined = 0;
  for (size_t p = 0; p < np; ++p) {
    const char *shown;
    const double k = gr__report_response_scale(&u->probes[p], &shown);
    const size_t sm = u->max_index[p];
    json_array_append_new(probes, json_pack("{s:s, s:s, s:s, s:f, s:f, s:f}", "name", u->probes[p].name,
                                            "unit", u->probes[p].unit, "shown_unit", shown, "max_speed_rpm",
                                            r->speeds[sm] * GR_RPM_PER_RAD_S, "max", r->peak[sm * np + p],
                                            "max_shown", k * r->peak[sm * np + p]));
    for (size_t ci = 0; ci < nc; ++ci) {
      const size_t pc = p * nc + ci;
      for (size_t j = 0; j < u->n_peaks[pc]; ++j) {
        const gr_af_peak_t *pk = &u->peaks[pc * GR_STUDY_RESPONSE_PEAKS + j];
        n_determined += pk->determined;
        const char *why =
            pk->determined ? ""
            : isnan(pk->n1) && isnan(pk->n2)
                ? "not determined: the curve does not fall to peak/√2 on either side inside the "
                  "range"
            : isnan(pk->n1) ? "not determined: the curve does not fall to peak/√2 below the peak "
                              "inside the range"
                            : "not determined: the curve does not fall to peak/√2 above the peak "
                              "inside the range";
        json_array_append_new(
            peaks, json_pack("{s:s, s:s, s:f, s:f, s:f, s:s, s:o, s:o, s:o, s:b, s:s}", "probe",
                             u->probes[p].name, "shaft", shaft_of(sys, r->component_shaft[ci]), "speed_rpm",
                             pk->speed * GR_RPM_PER_RAD_S, "amplitude", pk->amplitude, "amplitude_shown",
                             k * pk->amplitude, "shown_unit", shown, "n1_rpm", num(pk->n1 * GR_RPM_PER_RAD_S),
                             "n2_rpm", num(pk->n2 * GR_RPM_PER_RAD_S), "af", num(pk->af), "determined",
                             pk->determined, "note", why));
      }
    }
  }
  json_object_set_new(o, "probes", probes);
  /* Bearing dynamic loads from the same linear response: |K_b x + C_b v| (0-peak), combined. */
  json_t *bl = json_array();
  const size_t nb = r->n_bearings;
  for (size_t b = 0; b < nb && u->bearing_max_index && u->bearing_coef; ++b) {
    const gr_bearing_t *bb = b < sys->n_bearings ? &sys->bearings[b] : NULL;
    const size_t sm = u->bearing_max_index[b];
    const size_t si = u->bearing_range_max_index ? u->bearing_range_max_index[b] : SIZE_MAX;
    const gr_bearing_coef_t *k = &u->bearing_coef[b];
    json_t *row = json_object();
    json_object_set_new(row, "bearing", json_string(bb ? bb->name : "?"));
    json_object_set_new(row, "shaft", json_string(bb ? shaft_of(sys, bb->shaft) : "?"));
    json_object_set_new(row, "kxx_n_per_m", json_real(k->k[0]));
    json_object_set_new(row, "kyy_n_per_m", json_real(k->k[3]));
    json_object_set_new(row, "cxx_n_s_per_m", json_real(k->c[0]));
    json_object_set_new(row, "cyy_n_s_per_m", json_real(k->c[3]));
    json_object_set_new(row, "max_n", json_real(r->bearing_load_peak[sm * nb + b]));
    json_object_set_new(row, "max_speed_rpm", json_real(r->speeds[sm] * GR_RPM_PER_RAD_S));
    json_object_set_new(row, "range_max_n",
                        si == SIZE_MAX ? json_null() : json_real(r->bearing_load_peak[si * nb + b]));
    json_object_set_new(row, "range_max_speed_rpm",
                        si == SIZE_MAX ? json_null() : json_real(r->speeds[si] * GR_RPM_PER_RAD_S));
    json_array_append_new(bl, row);
  }
  json_object_set_new(o, "bearing_loads", bl);
  json_object_set_new(o, "has_bearing_loads", json_boolean(json_array_size(bl) > 0));
  json_object_set_new(o, "figure_bearings",
                      c->variant || !nb ? json_null() : figure(x, "fig/response-bearings", data));
  /* One polar plot per probe (the base's; fig/response-polar-PROBE with '.' as '-'). */
  json_t *polar = json_array();
  for (size_t p = 0; p < np && !c->variant; ++p) {
    char fb[GR_NAME_MAX + 64];
    gr__report_polar_base(u->probes[p].name, fb, sizeof fb);
    json_t *f = figure(x, fb, data);
    if (json_is_null(f))
      continue;
    json_array_append_new(polar, json_pack("{s:s, s:o}", "probe", u->probes[p].name, "figure", f));
  }
  json_object_set_new(o, "figures_polar", polar);
  json_object_set_new(o, "has_peaks", json_boolean(json_array_size(peaks) > 0));
  json_object_set_new(o, "peaks", peaks);
  json_object_set_new(o, "peaks_determined", json_integer((json_int_t)n_determined));
  return o;
}

/* ---- stability against speed, FRF, critical-speed map ---- */

/* Sorts rows {min_log_dec} ascending (insertion: ten rows), a null last. */
static void json_array_sort_by_log_dec(json_t *a) {
  const size_t n = json_array_size(a);
  for (size_t i = 1; i < n; ++i)
    for (size_t j = i; j > 0; --j) {
      const json_t *p = json_object_get(json_array_get(a, j - 1), "min_log_dec"),
                   *q = json_object_get(json_array_get(a, j), "min_log_dec");
      const double vp = json_is_number(p) ? json_number_value(p) : INFINITY,
                   vq = json_is_number(q) ? json_number_value(q) : INFINITY;
      if (!(vq < vp))
        break;
      json_t *x = json_incref(json_array_get(a, j - 1));
      json_array_set(a, j - 1, json_array_get(a, j));
      json_array_set_new(a, j, x);
    }
}

static json_t *track_stability_json(const gr_study_case_t *c, size_t t) {
  const gr_study_modal_t *m = &c->modal;
  const gr_campbell_t *cb = &m->campbell;
  const gr_track_stability_t *s = &m->stability[t], *in = &m->stability_range[t];
  bool neutral_all = true;
  for (size_t k = 0; k < cb->n_speeds && neutral_all; ++k)
    neutral_all = cb->zeta[t * cb->n_speeds + k] == 0.0;
  char label[32], state[160];
  if (cb->number[t])
    snprintf(label, sizeof label, "%zu", cb->number[t]);
  else
    snprintf(label, sizeof label, "track %zu", t + 1);
  const char *key = isfinite(s->onset) ? "unstable" : s->min_log_dec == 0.0 ? "neutral" : "stable";
  if (isfinite(s->onset))
    snprintf(state, sizeof state, "UNSTABLE from %.0f rpm", s->onset * GR_RPM_PER_RAD_S);
  else if (neutral_all)
    snprintf(state, sizeof state, "neutral: no damping at any speed (not unstable)");
  else if (s->min_log_dec == 0.0)
    snprintf(state, sizeof state, "neutral at %.0f rpm (no damping there; not unstable)",
             s->min_at * GR_RPM_PER_RAD_S);
  else
    snprintf(state, sizeof state, "stable at every speed");
  json_t *o = json_object();
  json_object_set_new(o, "track", json_integer((json_int_t)(t + 1)));
  json_object_set_new(o, "mode", cb->number[t] ? json_integer((json_int_t)cb->number[t]) : json_null());
  json_object_set_new(o, "label", json_string(label));
  json_object_set_new(o, "min_log_dec", num(s->min_log_dec));
  json_object_set_new(o, "min_log_dec_at_rpm", num(s->min_at * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "instability_onset_rpm", num(s->onset * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "range_min_log_dec", num(in->min_log_dec));
  json_object_set_new(o, "range_min_log_dec_at_rpm", num(in->min_at * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "state", json_string(key));
  json_object_set_new(o, "state_text", json_string(state));
  json_object_set_new(o, "unstable", json_boolean(isfinite(s->onset)));
  return o;
}

static json_t *stability_json(const ctx_t *x, const gr_study_case_t *c) {
  const gr_study_modal_t *m = &c->modal;
  if (!m->have_campbell || !m->stability)
    return json_null();
  const gr_campbell_t *cb = &m->campbell;
  char prefix[GR_NAME_MAX + 16], data[160];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(data, sizeof data, "data/%sstability.csv", prefix);
  bool *pick = gr_calloc(cb->n_tracks ? cb->n_tracks : 1, sizeof *pick, NULL);
  if (!pick)
    return json_null();
  gr__report_stability_pick(m, pick);
  json_t *o = json_object(), *all = json_array(), *least = json_array(), *onsets = json_array();
  json_object_set_new(o, "figure", c->variant ? json_null() : figure(x, "fig/stability", data));
  json_object_set_new(o, "data", existing(x, data));
  json_object_set_new(o, "from_rpm", json_real(m->from * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "to_rpm", json_real(m->to * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "range_from_rpm", json_real(m->n_min * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "range_to_rpm", json_real(m->n_max * GR_RPM_PER_RAD_S));
  size_t worst = SIZE_MAX, worst_in = SIZE_MAX, n_unstable = 0, n_neutral = 0;
  for (size_t t = 0; t < cb->n_tracks; ++t) {
    const gr_track_stability_t *s = &m->stability[t], *in = &m->stability_range[t];
    json_t *row = track_stability_json(c, t);
    if (pick[t])
      json_array_append(least, row);
    json_array_append_new(all, row);
    if (isfinite(s->onset)) {
      ++n_unstable;
      char name[32];
      if (cb->number[t])
        snprintf(name, sizeof name, "mode %zu", cb->number[t]);
      else
        snprintf(name, sizeof name, "track %zu", t + 1);
      json_array_append_new(onsets,
                            json_pack("{s:s, s:f}", "label", name, "onset_rpm", s->onset * GR_RPM_PER_RAD_S));
    } else if (s->min_log_dec == 0.0)
      ++n_neutral;
    if (isfinite(s->min_log_dec) && (worst == SIZE_MAX || s->min_log_dec < m->stability[worst].min_log_dec))
      worst = t;
    if (isfinite(in->min_log_dec) &&
        (worst_in == SIZE_MAX || in->min_log_dec < m->stability_range[worst_in].min_log_dec))
      worst_in = t;
  }
  free(pick);
  /* the table's rows, least damped first */
  json_array_sort_by_log_dec(least);
  json_object_set_new(o, "tracks", all);
  json_object_set_new(o, "least_damped", least);
  json_object_set_new(o, "not_shown", json_integer((json_int_t)(cb->n_tracks - json_array_size(least))));
  json_object_set_new(o, "unstable", json_integer((json_int_t)n_unstable));
  json_object_set_new(o, "neutral", json_integer((json_int_t)n_neutral));
  json_object_set_new(o, "onsets", onsets);
  json_object_set_new(o, "has_onsets", json_boolean(n_unstable > 0));
  json_object_set_new(o, "min_log_dec",
                      worst == SIZE_MAX ? json_null() : num(m->stability[worst].min_log_dec));
  json_object_set_new(o, "min_log_dec_mode",
                      worst == SIZE_MAX || !cb->number[worst] ? json_null()
                                                              : json_integer((json_int_t)cb->number[worst]));
  json_object_set_new(o, "min_log_dec_at_rpm",
                      worst == SIZE_MAX ? json_null() : num(m->stability[worst].min_at * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "range_min_log_dec",
                      worst_in == SIZE_MAX ? json_null() : num(m->stability_range[worst_in].min_log_dec));
  json_object_set_new(o, "range_min_log_dec_mode",
                      worst_in == SIZE_MAX || !cb->number[worst_in]
                          ? json_null()
                          : json_integer((json_int_t)cb->number[worst_in]));
  json_object_set_new(o, "range_min_log_dec_at_rpm",
                      worst_in == SIZE_MAX ? json_null()
                                           : num(m->stability_range[worst_in].min_at * GR_RPM_PER_RAD_S));
  return o;
}

static json_t *frf_json(const ctx_t *x, const gr_study_case_t *c) {
  const gr_study_frf_t *r = &c->frf;
  if (!r->have)
    return json_null();
  char prefix[GR_NAME_MAX + 16], data[160];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(data, sizeof data, "data/%sfrf.csv", prefix);
  json_t *o = json_object(), *peaks = json_array(), *modes = json_array();
  json_object_set_new(o, "figure", c->variant ? json_null() : figure(x, "fig/frf", data));
  json_object_set_new(o, "figure_phase", c->variant ? json_null() : figure(x, "fig/frf-phase", data));
  json_object_set_new(o, "data", existing(x, data));
  json_object_set_new(o, "speed_rpm", json_real(r->frf.speed * GR_RPM_PER_RAD_S));
  json_object_set_new(o, "in", json_string(r->in.name));
  json_object_set_new(o, "out", json_string(r->out.name));
  json_object_set_new(o, "kind", json_string(gr_frf_kind_name(r->kind)));
  json_object_set_new(o, "unit", json_string(r->unit));
  json_object_set_new(o, "grid", json_string(r->log_grid ? "log" : "linear"));
  json_object_set_new(o, "points", json_integer((json_int_t)r->frf.n));
  json_object_set_new(o, "from_hz", json_real(r->frf.f_hz[0]));
  json_object_set_new(o, "to_hz", json_real(r->frf.f_hz[r->frf.n - 1]));
  const double top = r->frf.f_hz[r->frf.n - 1];
  for (size_t j = 0; j < r->frf.modes.n_modes; ++j) {
    const gr_mode_t *md = &r->frf.modes.modes[j];
    const double fd = md->wd_rad_s / (2 * GR_PI);
    if (md->rigid || md->zeta >= GR_FRF_RESONANT_ZETA || fd > top)
      continue;
    char label[24];
    gr_mode_label(md, label, sizeof label);
    json_array_append_new(modes, json_pack("{s:s, s:f, s:f, s:f, s:s, s:s}", "label", label, "f_hz", md->f_hz,
                                           "fd_hz", fd, "zeta", md->zeta, "whirl", gr_whirl_name(md->whirl),
                                           "kind", gr_mode_kind_name(md->kind)));
  }
  for (size_t p = 0; p < r->n_peaks; ++p) {
    const size_t k = r->peak[p];
    const double complex h = gr_frf_value(&r->frf, k, r->kind);
    json_t *row = json_pack("{s:f, s:f, s:f}", "f_hz", r->frf.f_hz[k], "magnitude", cabs(h), "phase_deg",
                            carg(h) * 180 / GR_PI);
    const size_t j = r->peak_mode[p];
    if (j < r->frf.modes.n_modes) {
      char label[24];
      gr_mode_label(&r->frf.modes.modes[j], label, sizeof label);
      json_object_set_new(row, "mode", json_string(label));
      json_object_set_new(row, "mode_fd_hz", json_real(r->frf.modes.modes[j].wd_rad_s / (2 * GR_PI)));
    } else {
      json_object_set_new(row, "mode", json_null());
      json_object_set_new(row, "mode_fd_hz", json_null());
    }
    json_array_append_new(peaks, row);
  }
  json_object_set_new(o, "modes", modes);
  json_object_set_new(o, "peaks", peaks);
  json_object_set_new(o, "has_peaks", json_boolean(r->n_peaks > 0));
  return o;
}

static json_t *ucs_json(const ctx_t *x, const gr_study_case_t *c) {
  const gr_study_ucs_t *u = &c->ucs;
  if (!u->have || !u->n_shafts)
    return json_null();
  const gr_system_t *sys = &c->study.system;
  char prefix[GR_NAME_MAX + 16], data[160];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(data, sizeof data, "data/%sucs.csv", prefix);
  json_t *o = json_object(), *bearings = json_array(), *shafts = json_array(), *built = json_array();
  const gr_ucs_t *u0 = &u->maps[0];
  json_object_set_new(o, "figure", c->variant ? json_null() : figure(x, "fig/ucs", data));
  json_object_set_new(o, "data", existing(x, data));
  json_object_set_new(o, "from_n_per_m", json_real(u0->k[0]));
  json_object_set_new(o, "to_n_per_m", json_real(u0->k[u0->n_k - 1]));
  json_object_set_new(o, "points", json_integer((json_int_t)u0->n_k));
  json_object_set_new(o, "count", json_integer((json_int_t)u0->count));
  for (size_t b = 0; b < u0->n_bearings && b < sys->n_bearings; ++b)
    json_array_append_new(bearings, json_pack("{s:s, s:f, s:f}", "name", sys->bearings[b].name, "kxx_n_per_m",
                                              u0->bearing_kxx[b], "kyy_n_per_m", u0->bearing_kyy[b]));
  json_object_set_new(o, "bearings", bearings);
  for (size_t s = 0; s < u->n_shafts; ++s) {
    const gr_ucs_t *b = &u->built[s];
    json_t *list = json_array();
    for (size_t j = 0; j < b->count; ++j) {
      const bool ok = isfinite(b->speed[j]);
      json_t *row =
          json_pack("{s:s, s:I, s:o, s:o, s:o, s:o}", "shaft", sys->shafts[s].name, "number",
                    (json_int_t)(j + 1), "speed_rpm", num(b->speed[j] * GR_RPM_PER_RAD_S), "f_hz",
                    num(b->f_hz[j]), "kind", ok ? json_string(gr_mode_kind_name(b->kind[j])) : json_null(),
                    "whirl", ok ? json_string(gr_whirl_name(b->whirl[j])) : json_null());
      json_array_append(built, row);
      json_array_append_new(list, row);
    }
    json_array_append_new(shafts, json_pack("{s:s, s:f, s:o}", "shaft", sys->shafts[s].name, "order",
                                            u->maps[s].order, "at_bearings", list));
  }
  json_object_set_new(o, "shafts", shafts);
  json_object_set_new(o, "at_bearings", built);
  return o;
}

/* ---- sweeps ---- */

static json_t *bands_json(const gr_study_sweep_t *s) {
  json_t *arr = json_array();
  const double k = !strcmp(s->sweep.unit, "m") ? 1e6 : 1;
  for (size_t i = 0; i < s->n_bands; ++i) {
    const gr_band_t *b = &s->bands[i];
    char st[32];
    gr_state_text(b->label, b->period, b->failed, st, sizeof st);
    json_array_append_new(arr, json_pack("{s:f, s:f, s:s, s:I, s:o, s:o, s:s}", "from",
                                         gr_study_sweep_display(s, b->from), "to",
                                         gr_study_sweep_display(s, b->to), "state", st, "points",
                                         (json_int_t)b->n_points, "rms_min_um", num(k * b->rms_min),
                                         "rms_max_um", num(k * b->rms_max), "dominant", b->dominant));
  }
  return arr;
}

static double display_rpm(double v) {
  return v * GR_RPM_PER_RAD_S;
}

static double display_same(double v) {
  return v;
}

/* The gear loads of a speed sweep (docs/gear-loads.md, docs/summary-schema.md): per mesh the largest
 * time-response K_v and where, with the ISO 6336-1 method B K_v there and its resonance speed N_ref,
 * the largest peak and dynamic RMS force, the largest separation and back-flank fractions and how many
 * points separate, and how far the record mean strays from the static force; per bearing the static,
 * largest peak and largest RMS radial load. Every point's numbers are in data (the CSV). */
static json_t *gear_loads_json(const ctx_t *x, const gr_study_case_t *c, const gr_study_sweep_t *s) {
  const gr_sweep_t *sw = &s->sweep;
  if (!s->speed || (!sw->n_mesh_loads && !sw->n_bearing_loads))
    return json_null();
  char prefix[GR_NAME_MAX + 16], data[300];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(data, sizeof data, "data/%sgear_loads.csv", prefix);
  json_t *o = json_object(), *meshes = json_array(), *bearings = json_array();
  json_object_set_new(o, "data", existing(x, data));
  for (size_t m = 0; m < sw->n_mesh_loads; ++m) {
    const gr_study_kv_iso_t *iso = &s->kv_iso[m];
    double kv = NAN, kv_at = NAN, iso_at = NAN, peak = NAN, rms = NAN, sep = NAN, sep_at = NAN, back = NAN,
           stat = NAN, dev = NAN;
    size_t n_sep = 0, n_back = 0;
    for (size_t k = 0; k < sw->n_points; ++k) {
      const gr_sweep_point_t *p = &sw->points[k];
      const gr_mesh_load_t *l = &p->mesh_loads[m];
      if (p->status != GR_OK || m >= p->n_mesh_loads)
        continue;
      if (isfinite(l->kv) && !(l->kv <= kv)) {
        kv = l->kv;
        kv_at = p->speed;
        iso_at = iso->have ? iso->kv_at_point[k] : NAN;
      }
      peak = isfinite(l->max) && !(l->max <= peak) ? l->max : peak;
      rms = isfinite(l->rms_dynamic) && !(l->rms_dynamic <= rms) ? l->rms_dynamic : rms;
      if (isfinite(l->separation_fraction) && !(l->separation_fraction <= sep)) {
        sep = l->separation_fraction;
        sep_at = p->speed;
      }
      back = isfinite(l->back_flank_fraction) && !(l->back_flank_fraction <= back) ? l->back_flank_fraction
                                                                                   : back;
      n_sep += l->separation_fraction > 0;
      n_back += l->back_flank_fraction > 0;
      if (isfinite(l->static_force)) {
        stat = l->static_force;
        const double d = fabs(l->mean - l->static_force) / fabs(l->static_force);
        dev = isfinite(d) && !(d <= dev) ? d : dev;
      }
    }
    json_t *jiso = json_null();
    if (iso->have)
      jiso = json_pack("{s:f, s:f, s:f, s:f, s:i, s:o, s:s}", "resonance_rpm",
                       iso->resonance_speed * GR_RPM_PER_RAD_S, "main_resonance_from_rpm",
                       iso->n_s * iso->resonance_speed * GR_RPM_PER_RAD_S, "main_resonance_to_rpm",
                       1.15 * iso->resonance_speed * GR_RPM_PER_RAD_S, "torque_nm", iso->torque,
                       "accuracy_grade", GR_STUDY_KV_GRADE, "kv_at_kv_max", num(iso_at), "assumptions",
                       "docs/kv-iso6336.md: K_A 1, ISO 1328-1 grade 6, no tip relief");
    json_t *e = json_pack(
        "{s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:I, s:I, s:o, s:o, s:s}", "mesh",
        sw->mesh_names[m], "static_force_n", num(stat), "kv_max", num(kv), "kv_max_rpm",
        num(kv_at * GR_RPM_PER_RAD_S), "peak_force_max_n", num(peak), "rms_dynamic_force_max_n", num(rms),
        "separation_fraction_max", num(sep), "separation_max_percent", num(100 * sep), "separation_max_rpm",
        num(n_sep ? sep_at * GR_RPM_PER_RAD_S : NAN), "back_flank_fraction_max", num(back),
        "separating_points", (json_int_t)n_sep, "back_flank_points", (json_int_t)n_back,
        "mean_static_deviation_max", num(dev), "iso6336", jiso, "iso6336_note", iso->have ? "" : iso->note);
    json_array_append_new(meshes, e);
  }
  for (size_t b = 0; b < sw->n_bearing_loads; ++b) {
    double stat = NAN, peak = NAN, peak_at = NAN, rms = NAN;
    for (size_t k = 0; k < sw->n_points; ++k) {
      const gr_sweep_point_t *p = &sw->points[k];
      const gr_bearing_load_t *l = &p->bearing_loads[b];
      if (p->status != GR_OK || b >= p->n_bearing_loads)
        continue;
      stat = isfinite(l->static_load) ? l->static_load : stat;
      if (isfinite(l->peak) && !(l->peak <= peak)) {
        peak = l->peak;
        peak_at = p->speed;
      }
      rms = isfinite(l->rms) && !(l->rms <= rms) ? l->rms : rms;
    }
    json_array_append_new(bearings, json_pack("{s:s, s:o, s:o, s:o, s:o}", "bearing", sw->bearing_names[b],
                                              "static_load_n", num(stat), "peak_load_max_n", num(peak),
                                              "peak_load_max_rpm", num(peak_at * GR_RPM_PER_RAD_S),
                                              "rms_load_max_n", num(rms)));
  }
  json_object_set_new(o, "meshes", meshes);
  json_object_set_new(o, "bearings", bearings);
  return o;
}

static json_t *sweep_json(const ctx_t *x, const gr_study_case_t *c, const gr_study_sweep_t *s) {
  const gr_sweep_spec_t *spec = s->spec;
  char prefix[GR_NAME_MAX + 16], points[300], poincare[300], waterfall[300], orbits[300], dir[300];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(points, sizeof points, "data/%ssweep-%s-points.csv", prefix, spec->name);
  snprintf(poincare, sizeof poincare, "data/%ssweep-%s-poincare.csv", prefix, spec->name);
  snprintf(waterfall, sizeof waterfall, "data/%ssweep-%s-waterfall.csv", prefix, spec->name);
  snprintf(orbits, sizeof orbits, "data/%ssweep-%s-orbits.csv", prefix, spec->name);
  snprintf(dir, sizeof dir, "fig/sweep-%s", spec->name);
  json_t *o = json_object(), *figs = json_object();
  json_object_set_new(o, "name", json_string(spec->name));
  json_object_set_new(o, "param", json_string(s->speed ? "speed" : spec->param));
  json_object_set_new(o, "unit", json_string(s->unit));
  json_object_set_new(o, "probe", json_string(s->sweep.probe));
  json_object_set_new(o, "section",
                      json_string(s->sweep.n_points ? gr_section_kind_name(s->sweep.points[0].section) : ""));
  size_t from_orbit = 0;
  for (size_t k = 0; k < s->sweep.n_points; ++k)
    from_orbit += s->sweep.points[k].from_orbit;
  json_object_set_new(o, "method", json_string(spec->simulate_only ? "simulate" : "auto"));
  json_object_set_new(o, "points", json_integer((json_int_t)s->sweep.n_points));
  json_object_set_new(o, "points_from_orbit", json_integer((json_int_t)from_orbit));
  json_object_set_new(o, "data", existing(x, points));
  json_object_set_new(o, "poincare_data", existing(x, poincare));
  json_object_set_new(o, "waterfall_data", existing(x, waterfall));
  if (!c->variant) {
    static const char *const kinds[4] = {"bifurcation", "rms", "lambda1", "waterfall"};
    const char *data[4] = {poincare, points, points, waterfall};
    for (int k = 0; k < 4; ++k) {
      char base[400];
      snprintf(base, sizeof base, "%s/%s", dir, kinds[k]);
      json_object_set_new(figs, kinds[k], figure(x, base, data[k]));
    }
    /* The gear loads' figures (speed sweeps): K_v beside ISO 6336, forces, separation. */
    static const char *const loads[3] = {"kv", "loads", "separation"};
    char gl[300];
    snprintf(gl, sizeof gl, "data/%sgear_loads.csv", prefix);
    for (int k = 0; k < 3 && s->speed; ++k) {
      char base[400];
      snprintf(base, sizeof base, "%s/%s", dir, loads[k]);
      json_object_set_new(figs, loads[k], figure(x, base, gl));
    }
  }
  json_object_set_new(o, "figures", c->variant ? json_null() : figs);
  if (c->variant)
    json_decref(figs);
  json_object_set_new(o, "bands", bands_json(s));
  json_object_set_new(o, "chaotic_width", json_real(s->chaotic_width));
  json_t *cont = json_null();
  if (s->have_orbits) {
    cont =
        gr__report_continuation_json(&s->orbits, s->orbit_period_revs, s->speed ? display_rpm : display_same,
                                     !strcmp(s->sweep.unit, "m") ? 1e6 : 1);
    json_object_set_new(cont, "data", existing(x, orbits));
  }
  json_object_set_new(o, "continuation", cont);
  json_t *failed = json_array();
  for (size_t k = 0; k < s->sweep.n_points; ++k) {
    const gr_sweep_point_t *p = &s->sweep.points[k];
    if (p->status != GR_OK)
      json_array_append_new(failed,
                            json_pack("{s:f, s:f, s:s}", "value", gr_study_sweep_display(s, p->value),
                                      "speed_rpm", p->speed * GR_RPM_PER_RAD_S, "message", p->message));
  }
  json_object_set_new(o, "failed_points", failed);
  json_object_set_new(o, "gear_loads", gear_loads_json(x, c, s));
  return o;
}

static json_t *sweeps_json(const ctx_t *x, const gr_study_case_t *c) {
  json_t *arr = json_array();
  for (size_t i = 0; i < c->n_sweeps; ++i)
    json_array_append_new(arr, sweep_json(x, c, &c->sweeps[i]));
  return arr;
}

/* ---- state maps ---- */

/* A row of a map in words: its bands other than period-1, e.g. "period-2 3000-3400 rpm; chaotic 5200 rpm". */
static void map_row_text(const gr_sweep_t *row, char *buf, size_t len, gr_error_t *err) {
  gr_band_t *bands = NULL;
  size_t nb = 0;
  buf[0] = '\0';
  if (gr_sweep_bands(row, &bands, &nb, err) != GR_OK) {
    snprintf(buf, len, "(bands not available)");
    return;
  }
  size_t o = 0;
  for (size_t b = 0; b < nb && o < len; ++b) {
    const gr_band_t *bd = &bands[b];
    if (!bd->failed && bd->label == GR_STATE_PERIODIC && bd->period <= 1)
      continue;
    char lab[48];
    gr_state_text(bd->label, bd->period, bd->failed, lab, sizeof lab);
    const double a = bd->from * GR_RPM_PER_RAD_S, z = bd->to * GR_RPM_PER_RAD_S;
    if (bd->n_points > 1)
      o += (size_t)snprintf(buf + o, len - o, "%s%s %.0f–%.0f rpm", o ? "; " : "", lab, a, z);
    else
      o += (size_t)snprintf(buf + o, len - o, "%s%s %.0f rpm", o ? "; " : "", lab, a);
  }
  if (!o)
    snprintf(buf, len, "period-1 throughout");
  free(bands);
}

static json_t *map_json(const ctx_t *x, const gr_study_case_t *c, const gr_study_map_t *m) {
  const gr_sweep_spec_t *spec = &m->spec->rows;
  char prefix[GR_NAME_MAX + 16], data[300], fig[300], fig_l[300];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  snprintf(data, sizeof data, "data/%smap-%s.csv", prefix, spec->name);
  snprintf(fig, sizeof fig, "fig/map-%s", spec->name);
  snprintf(fig_l, sizeof fig_l, "fig/map-%s-lambda1", spec->name);
  const char *probe_unit = m->n_rows ? m->rows[0].unit : "";
  const double scale = !strcmp(probe_unit, "m") ? 1e6 : 1;
  json_t *o = json_object(), *values = json_array(), *speeds = json_array(), *grid = json_array(),
         *table = json_array(), *counts = json_array();
  json_object_set_new(o, "name", json_string(spec->name));
  json_object_set_new(o, "param", json_string(spec->param));
  json_object_set_new(o, "unit", json_string(m->unit));
  /* as a reader writes it: the study's ASCII "um" is a micrometre */
  json_object_set_new(o, "unit_shown", json_string(!strcmp(m->unit, "um") ? "µm" : m->unit));
  json_object_set_new(o, "probe", json_string(m->n_rows ? m->rows[0].probe : spec->probe));
  json_object_set_new(o, "probe_unit", json_string(probe_unit));
  json_object_set_new(o, "rms_unit", json_string(scale == 1e6 ? "µm" : probe_unit));
  json_object_set_new(o, "method", json_string(spec->simulate_only ? "simulate" : "auto"));
  json_object_set_new(o, "lyapunov", json_boolean(spec->lyapunov));
  json_object_set_new(o, "rows", json_integer((json_int_t)m->n_rows));
  json_object_set_new(o, "speeds", json_integer((json_int_t)m->n_speeds));
  json_object_set_new(o, "points", json_integer((json_int_t)(m->n_rows * m->n_speeds)));
  json_object_set_new(o, "chunks", json_integer((json_int_t)m->n_chunks));
  json_object_set_new(o, "data", existing(x, data));
  json_object_set_new(o, "figure", c->variant ? json_null() : figure(x, fig, data));
  json_object_set_new(o, "figure_lambda", c->variant ? json_null() : figure(x, fig_l, data));
  for (size_t k = 0; k < m->n_speeds; ++k)
    json_array_append_new(speeds, json_real(m->speeds[k] * GR_RPM_PER_RAD_S));
  /* points of each state, as the figure's legend names them */
  size_t n_state[8] = {0}, from_orbit = 0, failed = 0, separating = 0;
  static const char *const names[8] = {"period-1",       "period-2", "period-4",     "period-N, other",
                                       "quasi-periodic", "chaotic",  "undetermined", "failed"};
  for (size_t r = 0; r < m->n_rows; ++r) {
    json_array_append_new(values, json_real(m->row_values[r]));
    json_t *states = json_array(), *rms = json_array(), *lambda = json_array();
    double rms_max = -INFINITY;
    size_t row_failed = 0;
    for (size_t k = 0; k < m->n_speeds; ++k) {
      const gr_sweep_point_t *p = gr_study_map_point(m, r, k);
      const bool ok = p->status == GR_OK;
      char lab[48];
      gr_state_text(p->label, p->period, !ok, lab, sizeof lab);
      json_array_append_new(states, json_string(lab));
      json_array_append_new(rms, num(ok ? p->rms * scale : NAN));
      json_array_append_new(lambda, num(ok ? p->lambda1 : NAN));
      from_orbit += p->from_orbit;
      row_failed += !ok;
      separating += ok && p->n_mesh_loads &&
                    p->mesh_loads[0].separation_fraction + p->mesh_loads[0].back_flank_fraction > 0;
      if (ok)
        rms_max = fmax(rms_max, p->rms * scale);
      const size_t kind = !ok                                   ? 7
                          : p->label == GR_STATE_PERIODIC       ? (p->period <= 1   ? 0
                                                                   : p->period == 2 ? 1
                                                                   : p->period == 4 ? 2
                                                                                    : 3)
                          : p->label == GR_STATE_QUASI_PERIODIC ? 4
                          : p->label == GR_STATE_CHAOTIC        ? 5
                                                                : 6;
      ++n_state[kind];
    }
    failed += row_failed;
    char text[1024];
    map_row_text(&m->rows[r], text, sizeof text, NULL);
    json_array_append_new(grid, json_pack("{s:f, s:o, s:o, s:o}", "value", m->row_values[r], "states", states,
                                          "rms", rms, "lambda1", lambda));
    json_array_append_new(table, json_pack("{s:f, s:s, s:o, s:I}", "value", m->row_values[r], "states", text,
                                           "rms_max", num(rms_max), "failed", (json_int_t)row_failed));
  }
  for (size_t k = 0; k < 8; ++k)
    if (n_state[k])
      json_array_append_new(counts,
                            json_pack("{s:s, s:I}", "state", names[k], "points", (json_int_t)n_state[k]));
  json_object_set_new(o, "values", values);
  json_object_set_new(o, "speeds_rpm", speeds);
  json_object_set_new(o, "counts", counts);
  json_object_set_new(o, "points_from_orbit", json_integer((json_int_t)from_orbit));
  json_object_set_new(o, "failed_points", json_integer((json_int_t)failed));
  json_object_set_new(o, "separating_points", json_integer((json_int_t)separating));
  json_object_set_new(o, "table", table);
  json_object_set_new(o, "grid", grid);
  return o;
}

static json_t *maps_json(const ctx_t *x, const gr_study_case_t *c) {
  json_t *arr = json_array();
  for (size_t i = 0; i < c->n_maps; ++i)
    json_array_append_new(arr, map_json(x, c, &c->maps[i]));
  return arr;
}

/* ---- criteria and verdicts ---- */

static json_t *criteria_json(const gr_study_case_t *c) {
  json_t *arr = json_array();
  for (size_t k = 0; k < c->n_criteria; ++k) {
    const gr_criterion_result_t *r = &c->criteria[k];
    json_array_append_new(arr,
                          json_pack("{s:s, s:s, s:s, s:b, s:s, s:s, s:s}", "name", r->name, "case", c->name,
                                    "kind", gr_criterion_kind_name(r->kind), "passed", r->passed, "value",
                                    r->measured, "limit", r->limit, "detail", r->detail));
  }
  return arr;
}

static json_t *case_verdict(const gr_study_case_t *c) {
  return json_pack("{s:s, s:b, s:I, s:I}", "case", c->name, "passed", c->n_failed == 0, "failed",
                   (json_int_t)c->n_failed, "criteria", (json_int_t)c->n_criteria);
}

/* ---- variants ---- */

static json_t *band_rows_json(const gr_study_sweep_t *s, const gr_band_compare_t *rows, size_t n) {
  json_t *arr = json_array();
  const double k = !strcmp(s->sweep.unit, "m") ? 1e6 : 1;
  for (size_t i = 0; i < n; ++i) {
    char sa[32], sb[32];
    gr_state_text(rows[i].label_a, rows[i].period_a, rows[i].failed_a, sa, sizeof sa);
    gr_state_text(rows[i].label_b, rows[i].period_b, rows[i].failed_b, sb, sizeof sb);
    json_array_append_new(
        arr, json_pack("{s:f, s:f, s:s, s:s, s:o, s:o, s:o}", "from", gr_study_sweep_display(s, rows[i].from),
                       "to", gr_study_sweep_display(s, rows[i].to), "state_a", sa, "state_b", sb, "rms_a_um",
                       num(k * rows[i].rms_a), "rms_b_um", num(k * rows[i].rms_b), "rms_change_um",
                       num(k * (rows[i].rms_b - rows[i].rms_a))));
  }
  return arr;
}

static json_t *comparison_json(const gr_study_case_t *base, const gr_study_case_t *v) {
  json_t *o = json_object(), *sweeps = json_array(), *modes = json_array(), *crit = json_array();
  json_object_set_new(o, "against", json_string(base->name));
  for (size_t i = 0; i < v->n_sweeps && i < base->n_sweeps; ++i) {
    const double wa = base->sweeps[i].chaotic_width, wb = v->sweeps[i].chaotic_width;
    json_array_append_new(sweeps, json_pack("{s:s, s:s, s:o, s:f, s:f, s:o}", "name", v->sweeps[i].spec->name,
                                            "unit", v->sweeps[i].unit, "rows",
                                            band_rows_json(&v->sweeps[i], v->compare[i], v->n_compare[i]),
                                            "chaotic_width_a", wa, "chaotic_width_b", wb,
                                            "chaotic_width_change_percent",
                                            wa > 0 ? json_real(100 * (wb - wa) / wa) : json_null()));
  }
  json_object_set_new(o, "sweeps", sweeps);
  /* The listed modes side by side, by number. */
  if (base->modal.have_modes && v->modal.have_modes) {
    const size_t n = base->modal.n_listed < v->modal.n_listed ? base->modal.n_listed : v->modal.n_listed;
    for (size_t k = 1; k <= n; ++k) {
      const gr_mode_t *a = gr_modes_find(&base->modal.modes, k), *b = gr_modes_find(&v->modal.modes, k);
      if (!a || !b)
        continue;
      json_array_append_new(modes, json_pack("{s:I, s:f, s:f, s:o, s:s, s:s}", "mode", (json_int_t)k,
                                             "f_base_hz", a->f_hz, "f_variant_hz", b->f_hz, "change_percent",
                                             num(100 * (b->f_hz / a->f_hz - 1)), "kind_base",
                                             gr_mode_kind_name(a->kind), "kind_variant",
                                             gr_mode_kind_name(b->kind)));
    }
  }
  json_object_set_new(o, "has_modes", json_boolean(json_array_size(modes) > 0));
  json_object_set_new(o, "modes", modes);
  /* Critical speeds that matter in either case, beside their counterpart. */
  for (size_t i = 0; i < v->n_shifts; ++i) {
    const gr_study_shift_t *sh = &v->shifts[i];
    const gr_critical_t *cv = &v->modal.campbell.critical[sh->critical];
    const gr_separation_t *sv = &v->modal.separation[sh->critical];
    const bool has_base = sh->base_critical != SIZE_MAX;
    const gr_separation_t *sb = has_base ? &base->modal.separation[sh->base_critical] : NULL;
    if (sv->status == GR_CRITICAL_CLEAR && (!sb || sb->status == GR_CRITICAL_CLEAR))
      continue;
    const gr_critical_t *cb = has_base ? &base->modal.campbell.critical[sh->base_critical] : NULL;
    char exc[96];
    gr_excitation_name(&v->modal.campbell.excitations[cv->excitation], &v->study.system, exc, sizeof exc);
    json_array_append_new(
        crit, json_pack("{s:s, s:I, s:o, s:f, s:o, s:o, s:s}", "excitation", exc, "mode",
                        (json_int_t)v->modal.campbell.number[cv->track], "base_rpm",
                        cb ? json_real(cb->speed * GR_RPM_PER_RAD_S) : json_null(), "variant_rpm",
                        cv->speed * GR_RPM_PER_RAD_S, "shift_rpm",
                        cb ? json_real((cv->speed - cb->speed) * GR_RPM_PER_RAD_S) : json_null(),
                        "status_base", sb ? json_string(gr__report_status_name(sb->status)) : json_null(),
                        "status_variant", gr__report_status_name(sv->status)));
  }
  json_object_set_new(o, "critical", crit);
  json_object_set_new(o, "has_campbell", json_boolean(v->modal.have_campbell && base->modal.have_campbell));
  return o;
}

static json_t *variant_json(const ctx_t *x, const gr_study_case_t *v) {
  const gr_study_case_t *base = &x->res->base;
  json_t *o = json_object(), *set = json_array();
  json_object_set_new(o, "name", json_string(v->name));
  json_object_set_new(o, "line", json_integer(v->variant ? v->variant->src.line : 0));
  for (size_t k = 0; k < v->n_set; ++k)
    json_array_append_new(set, json_pack("{s:s, s:s}", "key", v->set[k].key, "value", v->set[k].value));
  json_object_set_new(o, "set", set);
  json_object_set_new(o, "group", json_integer((json_int_t)(v - x->res->variants) + 1));
  json_object_set_new(o, "verdict", case_verdict(v));
  json_object_set_new(o, "criteria", criteria_json(v));
  json_object_set_new(o, "modal", modal_json(x, v));
  json_object_set_new(o, "response", response_json(x, v));
  json_object_set_new(o, "stability", stability_json(x, v));
  json_object_set_new(o, "frf", frf_json(x, v));
  json_object_set_new(o, "ucs", ucs_json(x, v));
  json_object_set_new(o, "sweeps", sweeps_json(x, v));
  json_object_set_new(o, "comparison", comparison_json(base, v));
  return o;
}

/* ---- snapshots ---- */

static json_t *snapshots_json(const ctx_t *x) {
  json_t *arr = json_array();
  static const char *const kinds[5] = {"time", "spectrum", "phase", "poincare", "orbit"};
  for (size_t i = 0; i < x->res->n_snapshots; ++i) {
    const gr_study_snapshot_t *s = &x->res->snapshots[i];
    json_t *figs = json_object();
    for (int k = 0; k < 5; ++k) {
      char base[128], data[128];
      snprintf(base, sizeof base, "fig/snap-%.0f/%s", s->speed * GR_RPM_PER_RAD_S, kinds[k]);
      snprintf(data, sizeof data, "data/snap-%.0f/%s.csv", s->speed * GR_RPM_PER_RAD_S, kinds[k]);
      json_object_set_new(figs, kinds[k], figure(x, base, data));
    }
    json_array_append_new(arr, json_pack("{s:f, s:o, s:o, s:o}", "speed_rpm", s->speed * GR_RPM_PER_RAD_S,
                                         "label", s->label[0] ? json_string(s->label) : json_null(), "record",
                                         s->note[0] ? json_string(s->note) : json_null(), "figures", figs));
  }
  return arr;
}

/* ---- provenance ---- */

/* The study file's SHA-256 (nettle), so a report names exactly the input it came from. */
static const char *sha256_of(const char *path, char hex[65]) {
  hex[0] = '\0';
  FILE *f = fopen(path, "rb");
  if (!f)
    return hex;
  struct sha256_ctx ctx;
  sha256_init(&ctx);
  unsigned char buf[8192];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, f)) > 0)
    sha256_update(&ctx, got, buf);
  fclose(f);
  uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
  for (int i = 0; i < SHA256_DIGEST_SIZE; ++i)
    snprintf(hex + 2 * i, 3, "%02x", digest[i]);
  return hex;
}

static json_t *provenance_json(const ctx_t *x) {
  const gr_study_t *study = &x->res->base.study;
  const gr__summary_info_t *in = x->info;
  json_t *p = json_object(), *timings = json_array();
  struct utsname u;
  char machine[256] = "unknown";
  if (uname(&u) == 0)
    snprintf(machine, sizeof machine, "%s %s %s, %ld cores", u.sysname, u.release, u.machine,
             sysconf(_SC_NPROCESSORS_ONLN));
  json_object_set_new(p, "version", json_string(in->version ? in->version : "dev"));
  json_object_set_new(p, "commit", in->commit ? json_string(in->commit) : json_null());
  json_object_set_new(p, "solver", json_string(gr_solver_name(study->solver.kind)));
  json_object_set_new(p, "step", json_real(study->solver.step));
  json_object_set_new(p, "rtol", json_real(study->solver.rtol));
  json_object_set_new(p, "atol", json_real(study->solver.atol));
  json_object_set_new(p, "machine", json_string(machine));
  json_object_set_new(p, "mpi_ranks", json_integer(in->mpi_ranks));
  json_object_set_new(p, "threads", json_integer(in->threads));
  char started[64];
  const time_t t = time(NULL);
  strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", gmtime(&t));
  json_object_set_new(p, "started", json_string(started));
  json_object_set_new(p, "wall_seconds", json_real(in->wall_seconds));
  for (size_t i = 0; i < x->res->n_timings; ++i)
    json_array_append_new(timings, json_pack("{s:s, s:f}", "stage", x->res->timings[i].stage, "seconds",
                                             x->res->timings[i].seconds));
  if (in->report_timings)
    json_array_extend(timings, in->report_timings);
  json_object_set_new(p, "timings", timings);
  return p;
}

json_t *gr__report_summary(const gr_study_result_t *res, const gr__summary_info_t *info,
                           const char *study_dir) {
  const ctx_t x = {res, info, study_dir};
  const gr_study_case_t *base = &res->base;
  json_t *s = json_object(), *variants = json_array(), *cases = json_array();
  char hex[65];
  json_object_set_new(s, "schema", json_string("gearrotor-summary/2"));
  json_object_set_new(s, "study",
                      json_pack("{s:s, s:s, s:s, s:s}", "name", base->study.system.name, "title",
                                base->study.system.title, "file", info->study_path, "sha256",
                                sha256_of(info->study_path, hex)));
  json_array_append_new(cases, case_verdict(base));
  for (size_t v = 0; v < res->n_variants; ++v)
    json_array_append_new(cases, case_verdict(&res->variants[v]));
  json_object_set_new(s, "verdict",
                      json_pack("{s:b, s:I, s:I, s:o}", "passed", res->passed, "failed",
                                (json_int_t)res->n_failed, "criteria", (json_int_t)res->n_criteria, "cases",
                                cases));
  json_object_set_new(s, "criteria", criteria_json(base));
  json_object_set_new(s, "model", model_json(&x));
  json_object_set_new(s, "modal", modal_json(&x, base));
  json_object_set_new(s, "response", response_json(&x, base));
  json_object_set_new(s, "stability", stability_json(&x, base));
  json_object_set_new(s, "frf", frf_json(&x, base));
  json_object_set_new(s, "ucs", ucs_json(&x, base));
  json_object_set_new(s, "sweeps", sweeps_json(&x, base));
  json_object_set_new(s, "maps", maps_json(&x, base));
  json_object_set_new(s, "snapshots", snapshots_json(&x));
  for (size_t v = 0; v < res->n_variants; ++v)
    json_array_append_new(variants, variant_json(&x, &res->variants[v]));
  json_object_set_new(s, "variants", variants);
  json_object_set_new(s, "findings", gr__report_findings(s));
  json_object_set_new(s, "provenance", provenance_json(&x));
  return s;
}
