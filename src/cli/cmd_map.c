/* gearrotor map: a state map over driver speed and a second study key (docs/state-maps.md).
 *
 * The options define a map the way a study file does: they are written into an analyses.maps override
 * of the study and loaded by the study format's own rules, so the command and `gearrotor check` /
 * `run` accept and refuse the same maps with the same messages. */
#include "args.h"
#include "cli.h"
#include "gearrotor/figures.h"
#include "gearrotor/study.h"

#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The name of the map the options define. */
#define OPTION_MAP "map"

/* text as a double-quoted YAML scalar: the user's keys and probe names cannot change the structure. */
static bool put_quoted(char *buf, size_t len, size_t *o, const char *text) {
  if (*o + 1 >= len)
    return false;
  buf[(*o)++] = '"';
  for (const char *c = text; *c; ++c) {
    if (*o + 3 >= len)
      return false;
    if (*c == '"' || *c == '\\')
      buf[(*o)++] = '\\';
    buf[(*o)++] = *c;
  }
  buf[(*o)++] = '"';
  buf[*o] = '\0';
  return true;
}

static bool put(char *buf, size_t len, size_t *o, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static bool put(char *buf, size_t len, size_t *o, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(buf + *o, len - *o, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= len - *o)
    return false;
  *o += (size_t)n;
  return true;
}

/* A value of the rows as the study file would write it: a bare number takes the unit the study writes
 * for the key (as `gearrotor sweep` reads one). */
static void row_value(const char *text, const char *study_unit, char *buf, size_t len) {
  char *end = NULL;
  strtod(text, &end);
  while (end && *end == ' ')
    ++end;
  const bool bare = end && end != text && !*end;
  snprintf(buf, len, "%s%s%s", text, bare && study_unit[0] ? " " : "", bare ? study_unit : "");
}

/* The analyses.maps entry the options describe, as a YAML flow list. */
static bool option_map_yaml(const map_args_t *a, double from, double to, double step, char *buf, size_t len) {
  char unit[32], v_from[96], v_to[96], v_step[96];
  gr_cli_study_unit(a->c.files[0], a->param, unit, sizeof unit);
  row_value(a->from_text, unit, v_from, sizeof v_from);
  row_value(a->to_text, unit, v_to, sizeof v_to);
  row_value(a->step_text, unit, v_step, sizeof v_step);
  size_t o = 0;
  bool ok =
      put(buf, len, &o, "[{name: %s, param: ", OPTION_MAP) && put_quoted(buf, len, &o, a->param) &&
      put(buf, len, &o, ", from: ") && put_quoted(buf, len, &o, v_from) && put(buf, len, &o, ", to: ") &&
      put_quoted(buf, len, &o, v_to) && put(buf, len, &o, ", step: ") && put_quoted(buf, len, &o, v_step) &&
      put(buf, len, &o, ", speed: {from: %.17g rad/s, to: %.17g rad/s, step: %.17g rad/s}", from, to, step);
  if (ok && a->probe)
    ok = put(buf, len, &o, ", probe: ") && put_quoted(buf, len, &o, a->probe);
  if (ok && a->have_revs)
    ok = put(buf, len, &o, ", revs: %.17g", a->revs);
  if (ok && a->have_transient)
    ok = put(buf, len, &o, ", transient_revs: %.17g", a->transient);
  if (ok && a->lyapunov)
    ok = put(buf, len, &o, ", lyapunov: true");
  if (ok && a->have_chunk)
    ok = put(buf, len, &o, ", chunk: %ld", a->chunk);
  if (ok && a->method)
    ok = put(buf, len, &o, ", method: ") && put_quoted(buf, len, &o, a->method);
  return ok && put(buf, len, &o, "}]");
}

static int check_args(const map_args_t *a) {
  if (a->param && (!a->from_text || !a->to_text || !a->step_text))
    return gr_cli_usage_error("map", "--param needs --from, --to and --step (the values of its rows)");
  if (!a->param && (a->from_text || a->to_text || a->step_text || a->have_speed_from || a->have_speed_to ||
                    a->have_speed_step || a->probe || a->have_revs || a->have_transient || a->lyapunov ||
                    a->have_chunk || a->method))
    return gr_cli_usage_error("map", "--from, --to, --step, --speed-*, --probe, --revs, --transient-revs, "
                                     "--lyapunov, --chunk and --method define a map with --param; without "
                                     "--param the study's own analyses.maps entry runs as it is written");
  if (a->param && a->map_name)
    return gr_cli_usage_error("map", "--map names a map of the study; --param defines one instead");
  if (a->method && strcmp(a->method, "auto") && strcmp(a->method, "simulate"))
    return gr_cli_usage_error("map", "--method: '%s': expected auto or simulate", a->method);
  return 0;
}

/* The speeds of an option-defined map: given, else the operating range in 20 speeds. */
static int option_speeds(const map_args_t *a, const gr_study_t *study, double *from, double *to,
                         double *step) {
  *from = a->have_speed_from ? a->speed_from : study->operating.speed_min;
  *to = a->have_speed_to ? a->speed_to : study->operating.speed_max;
  if (!(*from > 0) || !(*to >= *from))
    return gr_cli_usage_error("map", "the speeds need 0 < --speed-from <= --speed-to (got %.6g and %.6g rpm)",
                              *from * GR_RPM_PER_RAD_S, *to * GR_RPM_PER_RAD_S);
  *step = a->have_speed_step ? a->speed_step : *to > *from ? (*to - *from) / 19 : 1;
  if (!(*step > 0))
    return gr_cli_usage_error("map", "--speed-step must be > 0");
  return 0;
}

static int progress(void *user, size_t done, size_t total, const gr_sweep_point_t *pt) {
  (void)user;
  char lab[48];
  gr_state_text(pt->label, pt->period, pt->status != GR_OK, lab, sizeof lab);
  fprintf(stderr, "map: %zu/%zu  %.0f rpm  %s  rms %.4g  (%.1f s)\n", done, total,
          pt->speed * GR_RPM_PER_RAD_S, lab, pt->rms, pt->wall_seconds);
  return 0;
}

/* ---- output ---- */

static bool out_file(const char *name, void *user) {
  (void)user;
  static const char *const ours[] = {"map.csv", "map.png", "map.svg", "map-lambda1.png", "map-lambda1.svg"};
  for (size_t i = 0; i < sizeof ours / sizeof ours[0]; ++i)
    if (!strcmp(name, ours[i]))
      return true;
  return false;
}

static bool result_folder(const char *dir, void *user) {
  return gr_dir_holds_only(dir, out_file, user);
}

static int write_outputs(const char *dir, const gr_study_map_t *m) {
  char *tmp = NULL, *csv = NULL, *fig = NULL, *lambda = NULL;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_dir_make_temp(dir, &tmp, &err) != GR_OK) {
    gr_cli_report(&err);
    return 4;
  }
  gr_status st = (csv = gr_strdup_printf(&err, "%s/map.csv", tmp)) &&
                         (fig = gr_strdup_printf(&err, "%s/map", tmp)) &&
                         (lambda = gr_strdup_printf(&err, "%s/map-lambda1", tmp))
                     ? GR_OK
                     : GR_E_NOMEM;
  if (st == GR_OK)
    st = gr_figures_map_csv(m, csv, &err);
  if (st == GR_OK)
    st = gr_figures_map(m, fig, gr_figures_map_has_lambda(m) ? lambda : NULL, &err);
  /* Only an older result of this command is replaced: anything else at DIR stays as it is. */
  if (st == GR_OK)
    st = gr_dir_put(tmp, dir, result_folder, NULL, &err);
  if (st != GR_OK) {
    gr_cli_report(&err);
    gr_dir_remove_tree(tmp);
  }
  GR_FREE_ALL(tmp, csv, fig, lambda);
  return st == GR_OK ? 0 : 4;
}

static json_t *json_num(double v) {
  return isfinite(v) ? json_real(v) : json_null();
}

static void print_json(const gr_study_t *study, const gr_study_map_t *m) {
  json_t *root = json_object(), *points = json_array(), *values = json_array(), *speeds = json_array();
  json_object_set_new(root, "study", json_string(study->system.name));
  json_object_set_new(root, "map", json_string(m->spec->rows.name));
  json_object_set_new(root, "param", json_string(m->spec->rows.param));
  json_object_set_new(root, "unit", json_string(m->unit));
  json_object_set_new(root, "probe", json_string(m->n_rows ? m->rows[0].probe : ""));
  json_object_set_new(root, "probe_unit", json_string(m->n_rows ? m->rows[0].unit : ""));
  for (size_t r = 0; r < m->n_rows; ++r)
    json_array_append_new(values, json_real(m->row_values[r]));
  for (size_t k = 0; k < m->n_speeds; ++k)
    json_array_append_new(speeds, json_real(m->speeds[k] * GR_RPM_PER_RAD_S));
  for (size_t r = 0; r < m->n_rows; ++r)
    for (size_t k = 0; k < m->n_speeds; ++k) {
      const gr_sweep_point_t *p = gr_study_map_point(m, r, k);
      const bool ok = p->status == GR_OK;
      char lab[48];
      gr_state_text(p->label, p->period, !ok, lab, sizeof lab);
      json_array_append_new(
          points,
          json_pack("{s:f, s:f, s:s, s:I, s:o, s:o, s:o, s:b, s:o}", "value", m->row_values[r], "speed_rpm",
                    p->speed * GR_RPM_PER_RAD_S, "state", lab, "period", (json_int_t)p->period, "rms",
                    json_num(ok ? p->rms : NAN), "lambda1", json_num(ok ? p->lambda1 : NAN),
                    "separation_fraction",
                    json_num(ok && p->n_mesh_loads ? p->mesh_loads[0].separation_fraction : NAN),
                    "from_orbit", p->from_orbit, "message", ok ? json_null() : json_string(p->message)));
    }
  json_object_set_new(root, "values", values);
  json_object_set_new(root, "speeds_rpm", speeds);
  json_object_set_new(root, "points", points);
  char *text = json_dumps(root, JSON_INDENT(1) | JSON_REAL_PRECISION(10));
  if (text)
    printf("%s\n", text);
  free(text);
  json_decref(root);
}

/* Per row, the states other than period-1 along the speed, as bands. */
static void print_table(const gr_study_t *study, const gr_study_map_t *m) {
  printf("State map '%s' of %s: driver speed %.0f-%.0f rpm (%zu speeds) x %s (%zu values), probe %s\n\n",
         m->spec->rows.name, study->system.name, m->speeds[0] * GR_RPM_PER_RAD_S,
         m->speeds[m->n_speeds - 1] * GR_RPM_PER_RAD_S, m->n_speeds, m->spec->rows.param, m->n_rows,
         m->n_rows ? m->rows[0].probe : "");
  printf("| %s (%s) | states other than period-1 |\n|---:|---|\n", m->spec->rows.param, m->unit);
  for (size_t r = 0; r < m->n_rows; ++r) {
    gr_band_t *bands = NULL;
    size_t nb = 0;
    printf("| %.6g | ", m->row_values[r]);
    bool any = false;
    if (gr_sweep_bands(&m->rows[r], &bands, &nb, NULL) == GR_OK)
      for (size_t b = 0; b < nb; ++b) {
        if (!bands[b].failed && bands[b].label == GR_STATE_PERIODIC && bands[b].period <= 1)
          continue;
        char lab[48];
        gr_state_text(bands[b].label, bands[b].period, bands[b].failed, lab, sizeof lab);
        printf("%s%s %.0f-%.0f rpm", any ? "; " : "", lab, bands[b].from * GR_RPM_PER_RAD_S,
               bands[b].to * GR_RPM_PER_RAD_S);
        any = true;
      }
    printf("%s |\n", any ? "" : "period-1 throughout");
    free(bands);
  }
}

/* ---- the command ---- */

typedef struct {
  gr_config_override_t set[GR_CLI_MAX_SETS + 1];
  const char *opts[GR_CLI_MAX_SETS + 1];
  size_t n;
  char yaml[4096];
} overrides_t;

/* The user's --set, then the option-defined map. */
static int build_overrides(const map_args_t *a, overrides_t *ov) {
  ov->n = 0;
  for (size_t i = 0; i < a->c.sets.n; ++i) {
    ov->opts[ov->n] = "--set";
    ov->set[ov->n++] = a->c.sets.set[i];
  }
  if (!a->param)
    return 0;
  gr_study_t study;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load_overrides(a->c.files[0], ov->set, ov->n, &study, &err);
  if (st != GR_OK) {
    gr_cli_report_overrides(&err, ov->set, ov->n, ov->opts);
    return gr_status_exit_code(st);
  }
  double from = 0, to = 0, step = 0;
  int rc = option_speeds(a, &study, &from, &to, &step);
  /* An override replaces a key the file has; a study without analyses gets the whole section. */
  const bool has_analyses = study.analyses.given;
  gr_study_free(&study);
  if (rc != 0)
    return rc;
  char list[sizeof ov->yaml - 16];
  if (!option_map_yaml(a, from, to, step, list, sizeof list))
    return gr_cli_usage_error("map", "the map's options are too long (%zu bytes at most)", sizeof list);
  snprintf(ov->yaml, sizeof ov->yaml, has_analyses ? "%s" : "{maps: %s}", list);
  ov->opts[ov->n] = "gearrotor map's options:";
  ov->set[ov->n++] = (gr_config_override_t){has_analyses ? "analyses.maps" : "analyses", ov->yaml};
  return 0;
}

static const gr_map_spec_t *pick_map(const map_args_t *a, const gr_study_t *study) {
  const gr_analyses_t *an = &study->analyses;
  const char *name = a->param ? OPTION_MAP : a->map_name;
  for (size_t i = 0; i < an->n_maps; ++i)
    if (!name || !strcmp(an->maps[i].rows.name, name))
      return &an->maps[i];
  if (name && an->n_maps) {
    fprintf(stderr, "gearrotor map: error: %s has no map named '%s'; its maps:", a->c.files[0], name);
    for (size_t i = 0; i < an->n_maps; ++i)
      fprintf(stderr, " %s", an->maps[i].rows.name);
    fputc('\n', stderr);
  } else {
    fprintf(stderr,
            "gearrotor map: error: %s has no analyses.maps; define one with --param KEY --from A --to B "
            "--step S (see gearrotor map --help)\n",
            a->c.files[0]);
  }
  return NULL;
}

static int map_command(int argc, char **argv, gr_dist_t *dist) {
  map_args_t a;
  memset(&a, 0, sizeof a);
  int rc = gr_cli_parse(&gr_cli_map_spec, argc, argv, &a.c, NULL, &a);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if ((rc = check_args(&a)) != 0)
    return rc;
  overrides_t *ov = calloc(1, sizeof *ov);
  if (!ov) {
    fprintf(stderr, "gearrotor map: out of memory\n");
    return 4;
  }
  if ((rc = build_overrides(&a, ov)) != 0) {
    free(ov);
    return rc;
  }
  gr_error_t err;
  gr_error_init(&err);
  gr_study_result_t res;
  gr_status st = gr_study_check_load(a.c.files[0], ov->set, ov->n, &res, &err);
  if (st != GR_OK) {
    gr_cli_report_overrides(&err, ov->set, ov->n, ov->opts);
    free(ov);
    return gr_status_exit_code(st);
  }
  const gr_map_spec_t *spec = pick_map(&a, &res.base.study);
  gr_lock_t lock = {.fd = -1};
  char *journal = NULL;
  if (!spec)
    rc = GR_EXIT_USAGE;
  else if ((rc = gr_cli_dir_check("map", a.out, result_folder)) == 0 && a.out) {
    /* One run at a time writes DIR and its journal (across hosts sharing the folder too). */
    char *lock_path = gr_strdup_printf(&err, "%s.lock", a.out);
    journal = gr_strdup_printf(&err, "%s.journal", a.out);
    if (!lock_path || !journal || gr_lock_take(lock_path, &lock, &err) != GR_OK) {
      gr_cli_report(&err);
      rc = 4;
    }
    free(lock_path);
  }
  gr_study_map_t map = {0};
  bool have_map = false;
  if (rc == 0) {
    gr_cli_catch_interrupts();
    const gr_study_map_options_t o = {.jobs = gr_cli_jobs(a.c.jobs, dist),
                                      .dist = dist,
                                      .journal = journal,
                                      .resume = a.resume,
                                      .interrupt = &gr_cli_interrupted,
                                      .set = ov->n ? ov->set : NULL,
                                      .n_set = ov->n,
                                      .progress = a.c.json || a.c.quiet ? NULL : progress};
    st = gr_study_map_run(a.c.files[0], &res.base.study, spec, &o, &map, &err);
    if (st != GR_OK) {
      if (gr_cli_interrupted) {
        fprintf(stderr, "gearrotor map: interrupted; nothing written%s\n",
                journal ? ", the finished chunks are kept (run again with --resume)" : "");
        rc = 130;
      } else {
        gr_cli_report(&err);
        rc = gr_status_exit_code(st);
      }
    } else {
      have_map = true;
    }
  }
  if (rc == 0 && a.out && (rc = write_outputs(a.out, &map)) == 0)
    gr_sweep_journal_remove(journal); /* DIR is complete: the kept chunks have served */
  if (rc == 0 && a.c.json)
    print_json(&res.base.study, &map);
  else if (rc == 0)
    print_table(&res.base.study, &map);
  size_t failed = 0;
  for (size_t r = 0; have_map && r < map.n_rows; ++r)
    for (size_t k = 0; k < map.rows[r].n_points; ++k)
      if (map.rows[r].points[k].status != GR_OK) {
        if (!failed++)
          fprintf(stderr, "gearrotor map: failed points:\n");
        fprintf(stderr, "  %s = %.6g, %.0f rpm: %s\n", spec->rows.param, map.row_values[r],
                map.rows[r].points[k].speed * GR_RPM_PER_RAD_S, map.rows[r].points[k].message);
      }
  if (rc == 0 && failed)
    rc = 3;
  if (have_map)
    gr_study_map_free(&map);
  gr_lock_release(&lock);
  free(journal);
  gr_study_result_free(&res);
  free(ov);
  return rc;
}

int gr_cli_map(int argc, char **argv) {
  return gr_cli_distributed(argc, argv, map_command);
}
