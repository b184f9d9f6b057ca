/* The study sections that say what to run: analyses, variants and criteria. Values land in the
 * system as SI; wrong shapes and names are reported at their line. */
#include "gearrotor/config.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

static const double RPM = 2 * 3.14159265358979323846 / 60;

/* The seed study with extra sections appended. */
static gr_status load_with(const char *extra, gr_study_t *study, gr_error_t *err) {
  FILE *f = fopen(GR_SOURCE_DIR "/examples/seed-baseline.yaml", "rb");
  assert_non_null(f);
  static char text[1 << 16];
  size_t n = fread(text, 1, sizeof text - 4096, f);
  fclose(f);
  n += (size_t)snprintf(text + n, sizeof text - n, "\n%s", extra);
  gr_error_init(err);
  return gr_config_load_string(text, n, "study.yaml", study, err);
}

static void analyses_variants_and_criteria_load(void **state) {
  (void)state;
  const char *extra =
      "analyses:\n"
      "  modes: {speed: 3000 rpm, count: 8, videos: [2, 3]}\n"
      "  campbell: {from: 0 rpm, to: 9000 rpm, step: 100 rpm}\n"
      "  sweeps:\n"
      "    - {name: baseline, from: 2000 rpm, to: 8000 rpm, step: 250 rpm, revs: 50}\n"
      "    - {name: backlash, param: meshes.mesh.backlash, from: 20 um, to: 60 um, step: 10 um}\n"
      "    - {name: list, values: [2500 rpm, 3100 rpm, 3400 rpm]}\n"
      "  snapshots: [3000 rpm, 6000 rpm]\n"
      "  maps:\n"
      "    - {name: te, param: meshes.mesh.backlash, values: [20 um, 60 um], lyapunov: true, method: "
      "simulate,\n"
      "       chunk: 3, speed: {from: 2000 rpm, to: 8000 rpm, step: 250 rpm}}\n"
      "variants:\n"
      "  - name: long-shaft\n"
      "    set: {shafts.driver.segments.0.length: 400 mm, shafts.driven.segments.0.length: 400 mm}\n"
      "criteria:\n"
      "  - {kind: no_chaos, sweep: baseline}\n"
      "  - {kind: max_rms, limit: 20 um, from: 2500 rpm, to: 7000 rpm}\n"
      "  - {kind: separation_margin}\n";
  gr_study_t study;
  gr_error_t err;
  gr_status st = load_with(extra, &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  const gr_analyses_t *a = &study.analyses;
  assert_true(a->given && a->modes && a->campbell);
  assert_true(fabs(a->modes_speed - 3000 * RPM) < 1e-9);
  assert_int_equal(a->modes_count, 8);
  assert_int_equal(a->n_mode_videos, 2);
  assert_int_equal(a->mode_videos[1], 3);
  assert_true(fabs(a->campbell_to - 9000 * RPM) < 1e-9);
  assert_int_equal(a->campbell_count, 10); /* default */
  assert_int_equal(a->n_sweeps, 3);
  assert_int_equal(a->sweeps[2].n_values, 3);
  assert_true(fabs(a->sweeps[2].values[1] - 3100 * RPM) < 1e-9);
  assert_string_equal(a->sweeps[2].values_text[2], "3400 rpm");
  assert_string_equal(a->sweeps[0].param, "speed");
  assert_true(fabs(a->sweeps[0].step - 250 * RPM) < 1e-9);
  assert_true(a->sweeps[0].revs == 50);
  assert_string_equal(a->sweeps[1].param, "meshes.mesh.backlash");
  assert_string_equal(a->sweeps[1].from_text, "20 um");
  assert_int_equal(a->n_snapshots, 2);
  assert_true(fabs(a->snapshots[1] - 6000 * RPM) < 1e-9);
  assert_int_equal(a->n_maps, 1);
  assert_string_equal(a->maps[0].rows.name, "te");
  assert_string_equal(a->maps[0].rows.param, "meshes.mesh.backlash");
  assert_int_equal(a->maps[0].rows.n_values, 2);
  assert_string_equal(a->maps[0].rows.values_text[1], "60 um");
  assert_true(a->maps[0].rows.lyapunov && a->maps[0].rows.simulate_only && a->maps[0].rows.chunk == 3);
  assert_true(fabs(a->maps[0].speed_from - 2000 * RPM) < 1e-9);
  assert_true(fabs(a->maps[0].speed_step - 250 * RPM) < 1e-9);
  assert_int_equal(study.n_variants, 1);
  assert_string_equal(study.variants[0].name, "long-shaft");
  assert_int_equal(study.variants[0].n_set, 2);
  assert_string_equal(study.variants[0].set_key[1], "shafts.driven.segments.0.length");
  assert_string_equal(study.variants[0].set_value[1], "400 mm");
  assert_int_equal(study.n_criteria, 3);
  assert_int_equal(study.criteria[0].kind, GR_CRITERION_NO_CHAOS);
  assert_string_equal(study.criteria[0].sweep, "baseline");
  /* without from/to a criterion reads the operating range */
  assert_true(fabs(study.criteria[0].from - 2000 * RPM) < 1e-9 &&
              fabs(study.criteria[0].to - 8000 * RPM) < 1e-9);
  assert_true(fabs(study.criteria[1].limit - 20e-6) < 1e-15);
  assert_int_equal(study.criteria[2].kind, GR_CRITERION_SEPARATION_MARGIN);
  gr_study_free(&study);
}

/* The seed study with an unbalance on the pinion (eccentricity) and extra sections appended. */
static gr_status load_unbalanced(const char *extra, gr_study_t *study, gr_error_t *err) {
  FILE *f = fopen(GR_SOURCE_DIR "/examples/seed-baseline.yaml", "rb");
  assert_non_null(f);
  static char raw[1 << 16], text[1 << 16];
  const size_t n = fread(raw, 1, sizeof raw - 1, f);
  fclose(f);
  raw[n] = '\0';
  const char *at = strstr(raw, "    mass: 1.82 kg");
  assert_non_null(at);
  const int len =
      snprintf(text, sizeof text, "%.*s    eccentricity: 20 um\n%s\n%s", (int)(at - raw), raw, at, extra);
  gr_error_init(err);
  return gr_config_load_string(text, (size_t)len, "study.yaml", study, err);
}

/* limit: api617: no length stored, the flag set, the criterion's range the study's operating range
 * unless given; a `to` given is kept. */
static void api617_limit_loads(void **state) {
  (void)state;
  gr_study_t study;
  gr_error_t err;
  gr_status st = load_unbalanced("analyses:\n  response: {}\n"
                                 "criteria:\n  - {kind: max_unbalance_response, limit: api617}\n"
                                 "  - {kind: max_unbalance_response, limit: api617, to: 5000 rpm}\n",
                                 &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  const gr_criterion_t *c = &study.criteria[0];
  assert_true(c->limit_api617 && c->limit == 0);
  const gr_operating_t *op = &study.operating;
  const double lo = op->speed_min > 0 ? op->speed_min : op->speed,
               hi = op->speed_max > 0 ? op->speed_max : op->speed;
  assert_true(c->from == lo && c->to == hi);
  assert_true(study.criteria[1].limit_api617 && fabs(study.criteria[1].to - 5000 * RPM) < 1e-9);
  gr_study_free(&study);
  /* a length still loads as before; another word is refused, naming the key, the value and what is allowed */
  st = load_unbalanced("analyses:\n  response: {}\n"
                       "criteria:\n  - {kind: max_unbalance_response, limit: api618}\n",
                       &study, &err);
  assert_int_equal(st, GR_E_INPUT);
  if (!strstr(err.text, "criteria[0].limit") || !strstr(err.text, "api618") ||
      !strstr(err.text, "or api617") || !strstr(err.text, "study.yaml:"))
    fail_msg("unexpected error: %s", err.text);
  gr_study_free(&study);
}

static void response_section_and_criterion_load(void **state) {
  (void)state;
  gr_study_t study;
  gr_error_t err;
  /* Defaults: 0 .. 1.2 x the range top (left to the runner: 0 here), every gear's x and y. */
  gr_status st = load_unbalanced("analyses:\n  response: {}\n"
                                 "criteria:\n  - {kind: max_unbalance_response, limit: 50 um}\n",
                                 &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  assert_true(study.analyses.response);
  assert_true(study.analyses.response_from == 0 && study.analyses.response_to == 0 &&
              study.analyses.response_step == 0);
  assert_int_equal(study.analyses.n_response_probes, 0);
  assert_int_equal(study.criteria[0].kind, GR_CRITERION_MAX_UNBALANCE_RESPONSE);
  assert_true(fabs(study.criteria[0].limit - 50e-6) < 1e-15);
  assert_string_equal(study.criteria[0].probe, "");
  /* the response's whole range unless narrowed */
  assert_true(study.criteria[0].from == 0 && isinf(study.criteria[0].to));
  gr_study_free(&study);
  st = load_unbalanced(
      "analyses:\n  response: {from: 1000 rpm, to: 9000 rpm, step: 25 rpm, probes: [wheel.y, "
      "pinion.rx]}\n"
      "criteria:\n  - {kind: max_unbalance_response, probe: pinion.rx, limit: 0.5 mm, to: 8000 rpm}\n",
      &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  const gr_analyses_t *a = &study.analyses;
  assert_true(fabs(a->response_from - 1000 * RPM) < 1e-9 && fabs(a->response_to - 9000 * RPM) < 1e-9 &&
              fabs(a->response_step - 25 * RPM) < 1e-9);
  assert_int_equal(a->n_response_probes, 2);
  assert_string_equal(a->response_probes[1], "pinion.rx");
  assert_int_equal(a->response_probe_src[0].line > 0, 1);
  assert_string_equal(study.criteria[0].probe, "pinion.rx");
  assert_true(study.criteria[0].from == 0 && fabs(study.criteria[0].to - 8000 * RPM) < 1e-9);
  gr_study_free(&study);
  /* Bad ones, each at its key. */
  struct {
    const char *extra, *expect;
  } cases[] = {
      {"analyses:\n  response: {to: 9000 rpm, probes: [pinion]}\n",
       "analyses.response.probes[0]: pinion: not a DOF"},
      {"analyses:\n  response: {from: 12000 rpm}\n", "analyses.response.from: 12000 rpm: must be below 'to'"},
      {"analyses:\n  response: {step: 0.05 rpm}\n", "at most 100000 speeds"},
      {"analyses:\n  response: {}\ncriteria:\n  - {kind: max_unbalance_response, limit: 1 um, sweep: s}\n",
       "reads analyses.response, not a sweep"},
      {"criteria:\n  - {kind: max_rms, limit: 1 um, probe: pinion.x}\n",
       "only max_unbalance_response takes a probe"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    st = load_unbalanced(cases[i].extra, &study, &err);
    if (st != GR_E_INPUT || !strstr(err.text, cases[i].expect))
      fail_msg("case %zu: status %d, wanted '%s' in:\n%s", i, st, cases[i].expect, err.text);
    assert_non_null(strstr(err.text, "study.yaml:"));
  }
  /* Without any eccentricity: the error says which key to set. */
  st = load_with("analyses:\n  response: {}\n", &study, &err);
  assert_int_equal(st, GR_E_INPUT);
  assert_non_null(strstr(err.text, "set gears.pinion.eccentricity"));
}

/* analyses.frf and analyses.ucs (the `frf` and `ucs` commands' options) and the min_log_dec criterion
 * (issue 19): the values as SI, the defaults, and bad input at its key with the value and what is
 * allowed. */
static void linear_analyses_and_min_log_dec_load(void **state) {
  (void)state;
  gr_study_t study;
  gr_error_t err;
  gr_status st =
      load_with("analyses:\n"
                "  campbell: {count: 6}\n"
                "  frf: {in: pinion.x, out: wheel.ry, speed: 4000 rpm, from: 5 Hz, to: 2 kHz, points: 300,\n"
                "        grid: linear, kind: accelerance}\n"
                "  ucs: {from: 1e6 N/m, to: 1e10 N/m, points: 21, count: 4}\n"
                "criteria:\n"
                "  - {kind: min_log_dec, limit: 0.2, from: 2500 rpm}\n"
                "  - {kind: min_log_dec}\n",
                &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  const gr_analyses_t *a = &study.analyses;
  assert_true(a->frf && a->ucs);
  assert_string_equal(a->frf_in, "pinion.x");
  assert_string_equal(a->frf_out, "wheel.ry");
  assert_true(fabs(a->frf_speed - 4000 * RPM) < 1e-9);
  assert_true(a->frf_from == 5 && a->frf_to == 2000);
  assert_int_equal(a->frf_points, 300);
  assert_int_equal(a->frf_linear, 1);
  assert_int_equal(a->frf_kind, 2); /* GR_FRF_ACCELERANCE */
  assert_true(a->frf_in_src.line > 0 && a->frf_src.line > 0);
  assert_true(a->ucs_from == 1e6 && a->ucs_to == 1e10);
  assert_int_equal(a->ucs_points, 21);
  assert_int_equal(a->ucs_count, 4);
  assert_int_equal(study.n_criteria, 2);
  assert_int_equal(study.criteria[0].kind, GR_CRITERION_MIN_LOG_DEC);
  assert_true(study.criteria[0].limit == 0.2);
  assert_true(fabs(study.criteria[0].from - 2500 * RPM) < 1e-9 &&
              fabs(study.criteria[0].to - 8000 * RPM) < 1e-9);
  assert_true(study.criteria[1].limit == GR_MIN_LOG_DEC_DEFAULT); /* 0.1 */
  gr_study_free(&study);

  /* The defaults: the commands' own. */
  st = load_with("analyses:\n  frf: {in: wheel.y}\n  ucs:\n", &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  a = &study.analyses;
  assert_true(a->frf && a->ucs);
  assert_string_equal(a->frf_out, "");
  assert_true(a->frf_speed == 0 && a->frf_from == 0 && a->frf_to == 0);
  assert_int_equal(a->frf_points, 400);
  assert_int_equal(a->frf_linear, 0);
  assert_int_equal(a->frf_kind, 0); /* receptance */
  assert_int_equal(a->ucs_points, 49);
  assert_int_equal(a->ucs_count, 3);
  gr_study_free(&study);

  struct {
    const char *extra, *expect;
  } cases[] = {
      {"analyses:\n  frf: {out: pinion.x}\n", "analyses.frf.in: missing required key 'in'"},
      {"analyses:\n  frf: {in: pinion}\n",
       "study.yaml:144:13: error: analyses.frf.in: pinion: not a DOF of a gear"},
      {"analyses:\n  frf: {in: pinion.x, out: gear9.x}\n", "analyses.frf.out: gear9.x: not a DOF of a gear"},
      {"analyses:\n  frf: {in: pinion.x, kind: inertance}\n", "analyses.frf.kind: inertance"},
      {"analyses:\n  frf: {in: pinion.x, grid: logarithmic}\n", "analyses.frf.grid: logarithmic"},
      {"analyses:\n  frf: {in: pinion.x, from: 0 Hz, to: 100 Hz}\n",
       "analyses.frf.from: 0 Hz: a log grid starts above 0 Hz"},
      {"analyses:\n  frf: {in: pinion.x, from: 50 Hz, to: 10 Hz}\n",
       "analyses.frf.to: 10 Hz: must be above 'from'"},
      {"analyses:\n  frf: {in: pinion.x, points: 1}\n", "analyses.frf.points: 1: must be >= 2"},
      {"analyses:\n  frf: {in: pinion.x, speed: 3000 Hz}\n", "analyses.frf.speed: 3000 Hz"},
      {"analyses:\n  ucs: {from: 1e9 N/m, to: 1e6 N/m}\n", "analyses.ucs.to: 1e6 N/m: must be above 'from'"},
      {"analyses:\n  ucs: {from: 5 um}\n", "analyses.ucs.from: 5 um"},
      {"analyses:\n  ucs: {count: 0}\n", "analyses.ucs.count: 0: must be >= 1 and <= 50"},
      {"analyses:\n  ucs: {stiffness: 1e8 N/m}\n", "analyses.ucs.stiffness: unknown key"},
      {"criteria:\n  - {kind: min_log_dec}\n", "criteria[0].kind: min_log_dec: needs analyses.campbell"},
      {"analyses:\n  campbell: {}\ncriteria:\n  - {kind: min_log_dec, limit: 20 um}\n",
       "criteria[0].limit: 20 um"},
      {"analyses:\n  campbell: {}\ncriteria:\n  - {kind: min_log_dec, limit: -0.1}\n",
       "criteria[0].limit: -0.1: must be a bare number >= 0 and <= 10"},
      {"analyses:\n  campbell: {}\ncriteria:\n  - {kind: min_log_dec, probe: pinion.x}\n",
       "only max_unbalance_response takes a probe (min_log_dec judges every tracked mode)"},
      {"analyses:\n  campbell: {}\ncriteria:\n  - {kind: min_log_dec, sweep: s}\n",
       "min_log_dec reads analyses.campbell, not a sweep"},
      /* max_rms keeps its length limit */
      {"criteria:\n  - {kind: max_rms, limit: 0.1 rpm}\n", "criteria[0].limit: 0.1 rpm"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    st = load_with(cases[i].extra, &study, &err);
    if (st != GR_E_INPUT || !strstr(err.text, cases[i].expect))
      fail_msg("case %zu: status %d, wanted '%s' in:\n%s", i, st, cases[i].expect, err.text);
    assert_non_null(strstr(err.text, "study.yaml:"));
  }
}

/* analyses.response.unbalance: a test unbalance by grade or per gear, needing no eccentricity of the
 * machine; its errors name the key, the value and what is allowed. */
static void response_test_unbalance_loads(void **state) {
  (void)state;
  gr_study_t study;
  gr_error_t err;
  gr_status st = load_with("analyses:\n  response: {unbalance: {grade: G2.5}}\n", &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  assert_int_equal(study.analyses.response_unbalance, GR_RESPONSE_UNBALANCE_GRADE);
  assert_true(fabs(study.analyses.response_grade - 2.5e-3) < 1e-15);
  assert_string_equal(study.analyses.response_grade_text, "G2.5");
  assert_true(study.analyses.response_unbalance_src.line > 0);
  for (size_t g = 0; g < study.system.n_gears; ++g)
    assert_true(study.system.gears[g].eccentricity == 0); /* the machine keeps none */
  gr_study_free(&study);
  st = load_with("analyses:\n  response: {unbalance: {grade: G 6.3}}\n", &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  assert_true(fabs(study.analyses.response_grade - 6.3e-3) < 1e-15);
  gr_study_free(&study);
  st = load_with("analyses:\n  response: {unbalance: {grade: 4 mm/s}}\n", &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  assert_true(fabs(study.analyses.response_grade - 4e-3) < 1e-15);
  gr_study_free(&study);
  st = load_with("analyses:\n  response:\n    unbalance: {pinion: 3 um, wheel: 4 um}\n", &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  const gr_analyses_t *a = &study.analyses;
  assert_int_equal(a->response_unbalance, GR_RESPONSE_UNBALANCE_GEARS);
  assert_int_equal(a->n_response_gears, 2);
  assert_string_equal(a->response_gear[0], "pinion");
  assert_string_equal(a->response_gear[1], "wheel");
  assert_true(fabs(a->response_eccentricity[0] - 3e-6) < 1e-18 &&
              fabs(a->response_eccentricity[1] - 4e-6) < 1e-18);
  gr_study_free(&study);
  /* a test unbalance on one gear only; the machine's own stays as it is */
  st = load_unbalanced("analyses:\n  response: {unbalance: {wheel: 1 um}}\n", &study, &err);
  if (st != GR_OK)
    fail_msg("%s", err.text);
  assert_int_equal(study.analyses.n_response_gears, 1);
  assert_true(fabs(study.system.gears[0].eccentricity - 20e-6) < 1e-18);
  gr_study_free(&study);
  struct {
    const char *extra, *expect;
  } cases[] = {
      {"analyses:\n  response: {unbalance: {grade: G3}}\n",
       "analyses.response.unbalance.grade: G3: not one of the balance grades: allowed G0.4, G1, G2.5"},
      {"analyses:\n  response: {unbalance: {grade: 2.5}}\n",
       "analyses.response.unbalance.grade: 2.5: not a balance grade: allowed"},
      {"analyses:\n  response: {unbalance: {grade: -1 mm/s}}\n", "must be > 0 and <= 4000 mm/s"},
      {"analyses:\n  response: {unbalance: {grade: G2.5, pinion: 3 um}}\n", "exclude each other"},
      {"analyses:\n  response: {unbalance: {pinon: 3 um}}\n",
       "analyses.response.unbalance.pinon: pinon: not a gear of the study: allowed grade or a gear (pinion, "
       "wheel)"},
      {"analyses:\n  response: {unbalance: {pinion: -3 um}}\n",
       "analyses.response.unbalance.pinion: -3 um: must be >= 0"},
      {"analyses:\n  response: {unbalance: {pinion: 3 rpm}}\n", "analyses.response.unbalance.pinion: 3 rpm"},
      {"analyses:\n  response: {unbalance: {pinion: 0 um}}\n", "every eccentricity is 0"},
      {"analyses:\n  response: {unbalance: {}}\n", "analyses.response.unbalance: {}: empty"},
      {"analyses:\n  response: {unbalance: G2.5}\n", "analyses.response.unbalance"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    st = load_with(cases[i].extra, &study, &err);
    if (st != GR_E_INPUT || !strstr(err.text, cases[i].expect))
      fail_msg("case %zu: status %d, wanted '%s' in:\n%s", i, st, cases[i].expect, err.text);
    assert_non_null(strstr(err.text, "study.yaml:"));
  }
  /* Without eccentricity or test unbalance: the error suggests both. */
  st = load_with("analyses:\n  response: {}\n", &study, &err);
  assert_int_equal(st, GR_E_INPUT);
  assert_non_null(strstr(err.text, "analyses.response.unbalance: {grade: G2.5}"));
}

static void bad_sections_are_reported_with_their_key(void **state) {
  (void)state;
  struct {
    const char *extra, *expect;
  } cases[] = {
      {"analyses:\n  modes: {count: 0}\n", "analyses.modes.count"},
      {"analyses:\n  sweeps:\n    - {name: a, from: 2000 rpm, to: 1000 rpm, step: 100 rpm}\n",
       "must be >= 'from'"},
      {"analyses:\n  sweeps:\n    - {name: a, from: 2 mm, to: 3 mm, step: 1 mm}\n",
       "analyses.sweeps[0].from"},
      {"analyses:\n  sweeps:\n    - {name: a, from: 1 rpm, to: 2 rpm, step: 1 rpm}\n"
       "    - {name: a, from: 1 rpm, to: 2 rpm, step: 1 rpm}\n",
       "already given"},
      {"analyses:\n  snapshots: [3000 mm]\n", "analyses.snapshots[0]"},
      {"analyses:\n  sweeps:\n    - {name: a, values: [3000 rpm, 2000 rpm]}\n", "the values must increase"},
      {"analyses:\n  sweeps:\n    - {name: a, values: [3000 rpm], from: 1 rpm}\n", "not both"},
      {"analyses:\n  sweeps:\n    - {name: a, from: 1 rpm, to: 2 rpm}\n", "needs from, to and step"},
      {"analyses:\n  sweps: []\n", "did you mean 'sweeps'"},
      {"variants:\n  - {name: v, set: [a, b]}\n", "expected a mapping of study keys"},
      {"variants:\n  - {name: v, set: {a.b: {c: 1}}}\n", "expected one value"},
      {"criteria:\n  - {kind: no_chaoss}\n", "no_chaos"},
      {"criteria:\n  - {kind: max_rms}\n", "max_rms needs a limit"},
      {"criteria:\n  - {kind: no_chaos, sweep: nothing}\n", "no sweep of this name"},
      /* state maps: the rows follow the sweep rules of their key, the speed is the columns */
      {"analyses:\n  maps:\n    - {name: m, param: speed, from: 1 rpm, to: 2 rpm, step: 1 rpm,\n"
       "       speed: {from: 2000 rpm, to: 3000 rpm, step: 500 rpm}}\n",
       "a map's rows are a study key other than the speed"},
      {"analyses:\n  maps:\n    - {name: m, param: meshes.mesh.backlash, from: 20 um, to: 60 um, step: 10 "
       "um}\n",
       "analyses.maps[0].speed: missing required key 'speed'"},
      {"analyses:\n  maps:\n    - {name: m, param: meshes.mesh.backlash, from: 20 um, to: 60 um, step: 10 "
       "um,\n"
       "       speed: {from: 2000 rpm, to: 3000 rpm}}\n",
       "analyses.maps[0].speed"},
      {"analyses:\n  maps:\n    - {name: m, param: meshes.mesh.backlash, from: -20 um, to: 60 um, step: 10 "
       "um,\n"
       "       speed: {from: 2000 rpm, to: 3000 rpm, step: 500 rpm}}\n",
       "analyses.maps[0].from: -20 um"},
      {"analyses:\n  maps:\n    - {name: m, param: meshes.mesh.backlash, from: 20 um, to: 60 um, step: 10 "
       "um,\n"
       "       speed: {from: 2000 rpm, to: 1000 rpm, step: 500 rpm}}\n",
       "analyses.maps[0].speed.to"},
      {"analyses:\n  maps:\n    - {name: m, param: meshes.mesh.backlash, from: 20 um, to: 60 um, step: 0.01 "
       "um,\n"
       "       speed: {from: 2000 rpm, to: 8000 rpm, step: 1 rpm}}\n",
       "at most 100000 points in a map"},
      {"analyses:\n  maps:\n    - {name: m, param: meshes.mesh.backlash, values: [20 um], continuation: "
       "true,\n"
       "       speed: {from: 2000 rpm, to: 3000 rpm, step: 500 rpm}}\n",
       "continuation"},
      {"analyses:\n  maps:\n    - {name: m, param: meshes.mesh.backlash, values: [20 um],\n"
       "       speed: {from: 2000 rpm, to: 3000 rpm, step: 500 rpm}}\n"
       "    - {name: m, param: drive.torque, values: [20 N*m],\n"
       "       speed: {from: 2000 rpm, to: 3000 rpm, step: 500 rpm}}\n",
       "a map of this name is already given"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    gr_study_t study;
    gr_error_t err;
    gr_status st = load_with(cases[i].extra, &study, &err);
    if (st != GR_E_INPUT || !strstr(err.text, cases[i].expect))
      fail_msg("case %zu: status %d, wanted '%s' in:\n%s", i, st, cases[i].expect, err.text);
    assert_non_null(strstr(err.text, "study.yaml:"));
  }
}

/* A variant whose change does not load is reported, with its name, before anything runs. */
static void variants_are_checked_with_their_changes(void **state) {
  (void)state;
  char path[] = "/tmp/gr_variant_study_XXXXXX";
  const int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  FILE *in = fopen(GR_SOURCE_DIR "/examples/seed-baseline.yaml", "rb");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, in)) > 0)
    fwrite(buf, 1, n, f);
  fclose(in);
  fputs("\nvariants:\n  - {name: ok, set: {meshes.mesh.damping_ratio: 0.15}}\n"
        "  - {name: typo, set: {gears.pinion.eccentricty: 20 um}}\n"
        "  - {name: unit, set: {meshes.mesh.backlash: 3 rpm}}\n",
        f);
  fclose(f);
  gr_study_t study;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(path, &study, &err), GR_OK);
  assert_int_equal(gr_config_check_variants(path, &study, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "variants[1] 'typo' does not load"));
  assert_non_null(strstr(err.text, "eccentricity")); /* the schema's "did you mean" */
  assert_non_null(strstr(err.text, "variants[2] 'unit'"));
  assert_null(strstr(err.text, "'ok'"));
  gr_study_free(&study);
  remove(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(analyses_variants_and_criteria_load),
      cmocka_unit_test(response_section_and_criterion_load),
      cmocka_unit_test(response_test_unbalance_loads),
      cmocka_unit_test(linear_analyses_and_min_log_dec_load),
      cmocka_unit_test(api617_limit_loads),
      cmocka_unit_test(bad_sections_are_reported_with_their_key),
      cmocka_unit_test(variants_are_checked_with_their_changes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
