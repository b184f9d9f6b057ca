#include "args.h"
#include "cli.h"
#include "gearrotor/modal.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <string.h>

static json_t *mode_json(const gr_mode_t *m) {
  json_t *o = json_object();
  char label[24];
  gr_mode_label(m, label, sizeof label);
  json_object_set_new(o, "index", json_integer((json_int_t)m->index));
  json_object_set_new(o, "number", m->rigid ? json_null() : json_integer((json_int_t)m->number));
  json_object_set_new(o, "label", json_string(label));
  json_object_set_new(o, "f_hz", json_real(m->f_hz));
  json_object_set_new(o, "wn_rad_s", json_real(m->wn_rad_s));
  json_object_set_new(o, "wd_rad_s", json_real(m->wd_rad_s));
  json_object_set_new(o, "zeta", json_real(m->zeta));
  json_object_set_new(o, "log_dec", isfinite(m->log_dec) ? json_real(m->log_dec) : json_null());
  json_object_set_new(o, "damping_accuracy", json_real(m->zeta_accuracy));
  json_object_set_new(o, "whirl", json_string(gr_whirl_name(m->whirl)));
  json_object_set_new(o, "kind", json_string(gr_mode_kind_name(m->kind)));
  json_object_set_new(o, "rigid", json_boolean(m->rigid));
  json_t *sh = json_object();
  json_object_set_new(sh, "lateral", json_real(m->share_lateral));
  json_object_set_new(sh, "torsional", json_real(m->share_torsional));
  json_object_set_new(sh, "axial", json_real(m->share_axial));
  json_object_set_new(o, "energy_share", sh);
  return o;
}

/* Prints the modes table; shared with `run`. */
void gr_cli_print_modes(FILE *out, const gr_system_t *sys, const gr_model_t *model, const gr_modes_t *modes,
                        long count);

void gr_cli_print_modes(FILE *out, const gr_system_t *sys, const gr_model_t *model, const gr_modes_t *modes,
                        long count) {
  size_t n_rigid = 0;
  for (size_t i = 0; i < modes->n_modes; ++i)
    n_rigid += modes->modes[i].rigid;
  fprintf(out, "Modes of '%s' at %.1f rpm (%zu nodes, %zu DOF, %zu rigid-body mode%s)\n", sys->name,
          modes->speed * GR_RPM_PER_RAD_S, model->n_nodes, model->n_dof, n_rigid, n_rigid == 1 ? "" : "s");
  fprintf(out, "%4s %11s %12s %12s %9s %9s  %-8s %-9s %s\n", "mode", "f (Hz)", "wn (rad/s)", "wd (rad/s)",
          "zeta", "log dec", "whirl", "kind", "energy lat/tor/ax");
  long shown = 0;
  for (size_t i = 0; i < modes->n_modes; ++i) {
    const gr_mode_t *m = &modes->modes[i];
    if (!m->rigid && shown >= count)
      break;
    char label[24];
    gr_mode_label(m, label, sizeof label);
    if (m->rigid) {
      fprintf(out, "%4s %11s %12s %12s %9s %9s  %-8s %-9s %4.2f/%4.2f/%4.2f\n", label, "0 (rigid)", "-", "-",
              "-", "-", "-", "rigid", m->share_lateral, m->share_torsional, m->share_axial);
      continue;
    }
    /* Round-off leaves undamped modes at zeta ~ -1e-17; print those as the 0 they are. */
    const double zeta = fabs(m->zeta) < 5e-6 ? 0.0 : m->zeta;
    const double log_dec = fabs(m->log_dec) < 5e-5 ? 0.0 : m->log_dec;
    char logdec[32];
    if (isfinite(m->log_dec))
      snprintf(logdec, sizeof logdec, "%9.4f", log_dec);
    else /* |zeta| >= 1: a real root, decaying (overdamped) or growing (statically unstable) */
      snprintf(logdec, sizeof logdec, "%9s", m->zeta > 0 ? "overdamp" : "unstable");
    fprintf(out, "%4s %11.3f %12.2f %12.2f %9.5f %s  %-8s %-9s %4.2f/%4.2f/%4.2f\n", label, m->f_hz,
            m->wn_rad_s, m->wd_rad_s, zeta, logdec, gr_whirl_name(m->whirl), gr_mode_kind_name(m->kind),
            m->share_lateral, m->share_torsional, m->share_axial);
    ++shown;
  }
}

/* Writes the shapes of the listed modes, beside the target and renamed into place. */
static int write_shapes(const char *path, const gr_system_t *sys, const gr_model_t *model,
                        const gr_modes_t *modes, long count) {
  gr_out_t out;
  FILE *f = gr_cli_out_open("modes", path, &out);
  if (!f)
    return 4;
  size_t last = 0;
  long shown = 0;
  for (size_t i = 0; i < modes->n_modes; ++i) {
    if (!modes->modes[i].rigid && shown >= count)
      break;
    shown += !modes->modes[i].rigid;
    last = i + 1;
  }
  fprintf(f, "dof,shaft,position_m,direction");
  for (size_t k = 0; k < last; ++k) {
    char label[24];
    gr_mode_label(&modes->modes[k], label, sizeof label);
    fprintf(f, ",mode%s_%.6ghz_re,mode%s_%.6ghz_im", label, modes->modes[k].f_hz, label,
            modes->modes[k].f_hz);
  }
  fputc('\n', f);
  for (size_t d = 0; d < model->n_dof; ++d) {
    char label[GR_NAME_MAX + 48];
    gr_model_dof_label(model, sys, d, label, sizeof label);
    const gr_node_t *nd = &model->nodes[model->dofs[d].node];
    fprintf(f, "%s,%s,%.9g,%s", label, sys->shafts[nd->shaft].name, nd->position,
            gr_dir_name(model->dofs[d].dir));
    for (size_t k = 0; k < last; ++k) {
      const double complex z = modes->shapes[d + model->n_dof * k];
      fprintf(f, ",%.9g,%.9g", creal(z), cimag(z));
    }
    fputc('\n', f);
  }
  return gr_cli_out_commit("modes", &out);
}

int gr_cli_modes(int argc, char **argv) {
  modes_args_t a = {.count = 12};
  int rc = gr_cli_parse(&gr_cli_modes_spec, argc, argv, &a.c, NULL, &a);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if ((rc = gr_cli_out_check("modes", a.shapes)) != 0)
    return rc;
  gr_study_t study;
  gr_model_t model;
  rc = gr_cli_load(a.c.files[0], &a.c.sets, &study, &model, GR_CLI_MODAL_MODEL);
  if (rc != 0)
    return rc;
  const double speed = a.speed_given ? a.speed : study.operating.speed;
  gr_modes_t modes = {0};
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_modal_solve_lowest(&model, speed, (size_t)a.count, 0.0, &modes, &err);
  if (st != GR_OK) {
    gr_cli_report(&err);
    rc = gr_status_exit_code(st);
  } else if (a.shapes && (rc = write_shapes(a.shapes, &study.system, &model, &modes, a.count)) != 0) {
    /* reported */
  } else if (a.c.json) {
    json_t *root = json_object();
    json_object_set_new(root, "study", json_string(study.system.name));
    json_object_set_new(root, "speed_rpm", json_real(speed * GR_RPM_PER_RAD_S));
    json_object_set_new(root, "n_dof", json_integer((json_int_t)model.n_dof));
    json_t *list = json_array();
    long shown = 0;
    for (size_t i = 0; i < modes.n_modes; ++i) {
      if (!modes.modes[i].rigid && shown >= a.count)
        break;
      shown += !modes.modes[i].rigid;
      json_array_append_new(list, mode_json(&modes.modes[i]));
    }
    json_object_set_new(root, "modes", list);
    json_dumpf(root, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
    json_decref(root);
  } else {
    gr_cli_print_modes(stdout, &study.system, &model, &modes, a.count);
  }
  gr_modes_free(&modes);
  gr_model_free(&model);
  gr_study_free(&study);
  return rc;
}
