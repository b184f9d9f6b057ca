/* gearrotor kv: the ISO 6336-1 method B dynamic factor of every mesh against the driver speed
 * (gr_kv_iso6336; docs/kv-iso6336.md). */
#include "args.h"
#include "cli.h"
#include "gearrotor/model.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define KV_GRADE 6 /* ISO 1328-1:2013 accuracy grade assumed (the study has no key for it) */

static int parse_args(int argc, char **argv, kv_args_t *a) {
  *a = (kv_args_t){0};
  const int rc = gr_cli_parse(&gr_cli_kv_spec, argc, argv, &a->c, NULL, a);
  if (rc != 0)
    return rc;
  if (a->have_from && !(a->from >= 0))
    return gr_cli_usage_error("kv", "--from must not be negative");
  if (a->have_from && a->have_to && !(a->to > a->from))
    return gr_cli_usage_error("kv", "--to (%.6g rpm) must be greater than --from (%.6g rpm)",
                              a->to * GR_RPM_PER_RAD_S, a->from * GR_RPM_PER_RAD_S);
  if (a->have_step && !(a->step > 0))
    return gr_cli_usage_error("kv", "--step must be positive");
  return 0;
}

typedef struct {
  const gr_mesh_t *mesh;
  const gr_gear_t *g1, *g2;
  double torque; /* at gear 1, N m */
  double ratio;  /* gear 1's speed / the driver shaft's speed */
} kv_mesh_t;

static json_t *kv_json_head(const kv_mesh_t *m, const gr_kv_iso6336_t *r, const gr_kv_options_t *opt) {
  json_t *o = json_object();
  json_object_set_new(o, "mesh", json_string(m->mesh->name));
  json_object_set_new(o, "driver", json_string(m->g1->name));
  json_object_set_new(o, "driven", json_string(m->g2->name));
  json_object_set_new(o, "torque_nm", json_real(m->torque));
  json_object_set_new(o, "tangential_force_n", json_real(r->tangential_force));
  json_object_set_new(o, "line_load_n_per_mm", json_real(r->line_load));
  json_object_set_new(o, "c_prime", json_real(r->mesh.c_prime));
  json_object_set_new(o, "c_gamma_alpha", json_real(r->mesh.c_gamma_alpha));
  json_object_set_new(o, "reduced_mass_kg_per_mm", json_real(r->reduced_mass));
  json_object_set_new(o, "n_e1_rpm", json_real(r->resonance_rpm));
  json_object_set_new(o, "n_ref_rpm", json_real(r->resonance_rpm / m->ratio));
  json_object_set_new(o, "n_s", json_real(r->n_s));
  json_t *cv = json_array();
  for (int i = 0; i < 7; ++i)
    json_array_append_new(cv, json_real(r->c_v[i]));
  json_object_set_new(o, "c_v", cv);
  json_object_set_new(o, "b_p", json_real(r->b_p));
  json_object_set_new(o, "b_f", json_real(r->b_f));
  json_object_set_new(o, "b_k", json_real(r->b_k));
  json_t *as = json_object();
  json_object_set_new(as, "accuracy_grade_iso1328", json_integer(KV_GRADE));
  json_object_set_new(as, "application_factor", json_real(opt->application_factor));
  json_object_set_new(as, "f_pb_um", json_real(opt->f_pb));
  json_object_set_new(as, "f_falpha_um", json_real(opt->f_falpha));
  json_object_set_new(as, "y_p_um", json_real(opt->y_p));
  json_object_set_new(as, "y_f_um", json_real(opt->y_f));
  json_object_set_new(as, "tip_relief_um", json_real(opt->tip_relief));
  json_object_set_new(o, "assumptions", as);
  return o;
}

static void kv_print_head(const kv_mesh_t *m, const gr_kv_iso6336_t *r, const gr_kv_options_t *opt) {
  printf("mesh %s (%s -> %s), ISO 6336-1:2019 method B\n", m->mesh->name, m->g1->name, m->g2->name);
  printf("  torque %.6g N m at %s: F_t = %.6g N, F_t K_A / b = %.6g N/mm\n", m->torque, m->g1->name,
         r->tangential_force, r->line_load);
  printf("  c' = %.6g N/(mm um), c_gamma_alpha = %.6g N/(mm um), m_red = %.6g kg/mm\n", r->mesh.c_prime,
         r->mesh.c_gamma_alpha, r->reduced_mass);
  printf("  n_E1 = %.6g rpm of %s (N_ref = %.6g rpm driver speed), N_S = %.6g\n", r->resonance_rpm,
         m->g1->name, r->resonance_rpm / m->ratio, r->n_s);
  printf("  B_p = %.6g, B_f = %.6g, B_k = %.6g\n", r->b_p, r->b_f, r->b_k);
  printf("  assumed: ISO 1328-1 grade %d (f_pb %.3g um, f_f_alpha %.3g um), y_p %.3g um, y_f %.3g um, "
         "K_A %.3g, C_a %.3g um\n",
         KV_GRADE, opt->f_pb, opt->f_falpha, opt->y_p, opt->y_f, opt->application_factor, opt->tip_relief);
  printf("  %10s  %8s  %-15s  %8s\n", "speed_rpm", "N", "range", "K_v");
}

int gr_cli_kv(int argc, char **argv) {
  kv_args_t a;
  int rc = parse_args(argc, argv, &a);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  gr_study_t study;
  gr_model_t model;
  rc = gr_cli_load(a.c.files[0], &a.c.sets, &study, &model, GR_CLI_MODAL_MODEL);
  if (rc != 0)
    return rc;
  const gr_system_t *sys = &study.system;
  gr_error_t err;
  gr_error_init(&err);
  if (sys->n_meshes == 0) {
    gr_error_add(&err, GR_E_INPUT, "%s: the study has no gear mesh: K_v is a property of a mesh",
                 a.c.files[0]);
    rc = 2;
  } else if (!(sys->drive.torque != 0)) {
    gr_error_add(&err, GR_E_INPUT,
                 "%s: drive.torque is 0: K_v needs the transmitted load (give drive.torque)", a.c.files[0]);
    rc = 2;
  }
  json_t *root = NULL, *list = NULL;
  if (rc == 0 && a.c.json) {
    root = json_object();
    json_object_set_new(root, "study", json_string(sys->name));
    list = json_array();
    json_object_set_new(root, "meshes", list);
  }
  for (size_t k = 0; rc == 0 && k < sys->n_meshes; ++k) {
    kv_mesh_t m = {&sys->meshes[k], &sys->gears[sys->meshes[k].gear1], &sys->gears[sys->meshes[k].gear2], 0,
                   1};
    const double s_drive = fabs(model.spin_ratio[sys->drive.shaft]),
                 s_g1 = fabs(model.spin_ratio[m.g1->shaft]);
    m.ratio = s_g1;
    m.torque = sys->drive.torque * s_drive / s_g1; /* power through the mesh: T1 w1 = T w */
    gr_kv_options_t opt;
    gr_kv_iso6336_t r;
    gr_status st = gr_kv_options_default(m.g1, m.g2, KV_GRADE, &opt, &err);
    if (st == GR_OK)
      st = gr_kv_iso6336(m.g1, m.g2, m.torque, 0.0, &opt, &r, &err);
    if (st != GR_OK) {
      rc = gr_status_exit_code(st);
      break;
    }
    /* speeds of the driver shaft, rad/s */
    const double n_ref = r.resonance_speed / m.ratio;
    const double from = a.have_from ? a.from : 0.0, to = a.have_to ? a.to : 1.6 * n_ref;
    if (!(to > from)) {
      rc = gr_cli_usage_error("kv", "--to (%.6g rpm) must be greater than --from (%.6g rpm)",
                              to * GR_RPM_PER_RAD_S, from * GR_RPM_PER_RAD_S);
      break;
    }
    const double step = a.have_step ? a.step : (to - from) / 100.0;
    if ((to - from) / step > 100000) {
      rc = gr_cli_usage_error("kv", "--step gives more than 100000 speeds");
      break;
    }
    const size_t n = (size_t)floor((to - from) / step + 1e-9) + 1;
    json_t *o = NULL, *pts = NULL;
    if (root) {
      o = kv_json_head(&m, &r, &opt);
      pts = json_array();
      json_object_set_new(o, "points", pts);
      json_array_append_new(list, o);
    } else {
      kv_print_head(&m, &r, &opt);
    }
    for (size_t i = 0; i < n && st == GR_OK; ++i) {
      const double speed = from + step * (double)i;
      st = gr_kv_iso6336(m.g1, m.g2, m.torque, speed * m.ratio, &opt, &r, &err);
      if (st != GR_OK)
        break;
      if (pts) {
        json_t *p = json_object();
        json_object_set_new(p, "speed_rpm", json_real(speed * GR_RPM_PER_RAD_S));
        json_object_set_new(p, "n", json_real(r.resonance_ratio));
        json_object_set_new(p, "range", json_string(r.range));
        json_object_set_new(p, "kv", json_real(r.kv));
        json_array_append_new(pts, p);
      } else {
        printf("  %10.1f  %8.4f  %-15s  %8.4f\n", speed * GR_RPM_PER_RAD_S, r.resonance_ratio, r.range, r.kv);
      }
    }
    if (st != GR_OK)
      rc = gr_status_exit_code(st);
  }
  if (err.count)
    gr_cli_report(&err);
  if (root && rc == 0) {
    json_dumpf(root, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
  }
  json_decref(root);
  gr_model_free(&model);
  gr_study_free(&study);
  return rc;
}
