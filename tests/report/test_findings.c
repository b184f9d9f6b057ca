/* Key findings are written from summary.json: each test builds the summary a run would have written
 * and checks the sentence a reviewer reads. */
#include "report_internal.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

static json_t *band(double from, double to, const char *state, double rms_max) {
  return json_pack("{s:f, s:f, s:s, s:f, s:f, s:s}", "from", from, "to", to, "state", state, "rms_min_um",
                   rms_max / 2, "rms_max_um", rms_max, "dominant", "f_m");
}

static json_t *summary_with_sweep(json_t *bands, double chaotic_width) {
  json_t *sw = json_pack("{s:s, s:s, s:s, s:o, s:f}", "name", "baseline", "unit", "rpm", "probe", "mesh.dte",
                         "bands", bands, "chaotic_width", chaotic_width);
  return json_pack("{s:[o]}", "sweeps", sw);
}

static const char *finding(const json_t *f, size_t i) {
  return json_string_value(json_array_get(f, i));
}

static void test_single_band_reads_throughout(void **state) {
  (void)state;
  json_t *s = summary_with_sweep(json_pack("[o]", band(2000, 8000, "period-1", 0.76)), 0);
  json_t *f = gr__report_findings(s);
  assert_int_equal(json_array_size(f), 1);
  assert_string_equal(finding(f, 0),
                      "Sweep baseline: period-1 throughout 2000–8000 rpm. Largest mesh.dte RMS (about the "
                      "mean) 0.76 µm, in the 2000–8000 rpm band.");
  json_decref(f);
  json_decref(s);
}

/* The departures from the main state come worst first, every chaotic range is named, and the largest
 * RMS points at the band where it occurs. */
static void test_departures_listed_worst_first(void **state) {
  (void)state;
  json_t *bands = json_pack("[o, o, o, o, o]", band(2000, 4000, "period-1", 1.0),
                            band(4100, 4300, "period-2", 3.0), band(4400, 5000, "period-1", 2.0),
                            band(5100, 5200, "chaotic", 12.5), band(5300, 5300, "chaotic", 9.0));
  json_t *s = summary_with_sweep(bands, 300);
  json_t *f = gr__report_findings(s);
  const char *t = finding(f, 0);
  assert_non_null(
      strstr(t, "mostly period-1; chaotic at 5100–5200 and 5300 rpm; period-2 at 4100–4300 rpm."));
  assert_non_null(strstr(t, "Largest mesh.dte RMS (about the mean) 12.5 µm, in the 5100–5200 rpm band."));
  assert_non_null(strstr(t, "Chaotic bands total 300 rpm."));
  json_decref(f);
  json_decref(s);
}

/* The continuation's bifurcations are named with their kind, place and multiplier. */
static void test_continuation_bifurcations_named(void **state) {
  (void)state;
  json_t *s = summary_with_sweep(json_pack("[o]", band(5200, 5500, "period-1", 13.7)), 0);
  json_t *sw = json_array_get(json_object_get(s, "sweeps"), 0);
  json_object_set_new(sw, "continuation",
                      json_pack("{s:[{s:s, s:f, s:f, s:f}]}", "bifurcations", "type", "period-doubling",
                                "value", 5323.4, "multiplier_re", -1.0, "multiplier_im", 0.0));
  json_t *f = gr__report_findings(s);
  assert_non_null(
      strstr(finding(f, 0),
             "Continuation of the periodic orbit finds period-doubling at 5323 rpm (multiplier -1.000)."));
  json_decref(f);
  json_object_set_new(sw, "continuation", json_pack("{s:[]}", "bifurcations"));
  f = gr__report_findings(s);
  assert_non_null(strstr(finding(f, 0), "stays stable with no bifurcation"));
  json_decref(f);
  json_decref(s);
}

static json_t *variant(const char *name, json_t *rows, double wa, double wb, json_t *change) {
  json_t *sweep =
      json_pack("{s:s, s:s, s:o, s:f, s:f, s:o}", "name", "speed", "unit", "rpm", "rows", rows,
                "chaotic_width_a", wa, "chaotic_width_b", wb, "chaotic_width_change_percent", change);
  json_t *cmp =
      json_pack("{s:s, s:[o], s:[], s:[]}", "against", "baseline", "sweeps", sweep, "modes", "critical");
  return json_pack("{s:s, s:{s:i, s:i}, s:o}", "name", name, "verdict", "criteria", 4, "failed", 1,
                   "comparison", cmp);
}

static void test_variant_states_width_change_and_rms(void **state) {
  (void)state;
  json_t *rows =
      json_pack("[{s:f,s:f,s:s,s:s,s:f},{s:f,s:f,s:s,s:s,s:f}]", "from", 2000.0, "to", 5000.0, "state_a",
                "period-1", "state_b", "period-1", "rms_change_um", -0.2, "from", 5100.0, "to", 5300.0,
                "state_a", "chaotic", "state_b", "period-2", "rms_change_um", -4.0);
  json_t *s = json_pack("{s:[o]}", "variants", variant("damping +50%", rows, 300, 210, json_real(-30)));
  json_t *f = gr__report_findings(s);
  assert_string_equal(
      finding(f, 0),
      "Variant damping +50% against baseline: 3 of 4 criteria passed; sweep speed: chaotic width "
      "300 → 210 rpm (-30 %), RMS (about the mean) changes by -4 to -0.2 µm per band, most (-4 "
      "µm) at 5100–5300 rpm; the state differs in 1 of 2 bands, first at 5100–5300 rpm (chaotic → "
      "period-2).");
  json_decref(f);
  json_decref(s);
}

/* One band compared: one RMS change, and no plural; the largest critical-speed shift and mode change. */
static void test_variant_of_one_band_with_shifts(void **state) {
  (void)state;
  json_t *rows = json_pack("[{s:f,s:f,s:s,s:s,s:f}]", "from", 2000.0, "to", 8000.0, "state_a", "period-1",
                           "state_b", "period-1", "rms_change_um", -0.00737);
  json_t *v = variant("shaft-400mm", rows, 0, 0, json_null());
  json_t *cmp = json_object_get(v, "comparison");
  json_array_append_new(json_object_get(cmp, "critical"),
                        json_pack("{s:s, s:i, s:f, s:f, s:f, s:s, s:s}", "excitation", "1X driver", "mode", 1,
                                  "base_rpm", 8658.0, "variant_rpm", 6612.0, "shift_rpm", -2046.0,
                                  "status_base", "within margin", "status_variant", "inside"));
  json_array_append_new(json_object_get(cmp, "critical"),
                        json_pack("{s:s, s:i, s:f, s:f, s:f, s:s, s:s}", "excitation", "f_m", "mode", 11,
                                  "base_rpm", 4044.0, "variant_rpm", 4000.0, "shift_rpm", -44.0,
                                  "status_base", "inside", "status_variant", "inside"));
  json_array_append_new(json_object_get(cmp, "modes"),
                        json_pack("{s:i, s:f, s:f, s:f}", "mode", 1, "f_base_hz", 144.3, "f_variant_hz",
                                  110.2, "change_percent", -23.6));
  json_t *s = json_pack("{s:[o]}", "variants", v);
  json_t *f = gr__report_findings(s);
  assert_string_equal(
      finding(f, 0),
      "Variant shaft-400mm against baseline: 3 of 4 criteria passed; critical speed of mode 1 (1X "
      "driver) moves -2046 rpm, 8658 → 6612 rpm (within margin → inside); mode 1 changes most, "
      "144.3 → 110.2 Hz (-23.6 %); sweep speed: no chaotic band in either, RMS (about the mean) "
      "changes by -0.00737 µm; the same state throughout.");
  json_decref(f);
  json_decref(s);
}

static json_t *critical(double rpm, double f, int mode, const char *exc, const char *rule, double margin,
                        double required, const char *status) {
  return json_pack("{s:f, s:f, s:i, s:s, s:s, s:f, s:f, s:f, s:s}", "speed_rpm", rpm, "f_hz", f, "mode", mode,
                   "excitation", exc, "rule", rule, "margin_percent", margin, "required_percent", required,
                   "amplification", 111.0, "status", status);
}

static void test_failed_criteria_and_critical_speeds_named(void **state) {
  (void)state;
  json_t *crit =
      json_pack("[o, o, o, o]", critical(4044.5, 2696.4, 11, "f_m", "order margin", -49.4, 10, "inside"),
                critical(4122.9, 2748.6, 12, "f_m", "order margin", -48.5, 10, "inside"),
                critical(8658, 144.3, 1, "1X driver", "API 684", 8.2, 26, "within margin"),
                critical(1358, 905.2, 10, "f_m", "order margin", 32.1, 10, "clear"));
  json_t *s =
      json_pack("{s:{s:{s:o, s:f, s:f, s:s}}, s:[{s:s,s:b,s:s,s:s}], s:{s:i, s:i, s:[{}]}}", "modal",
                "campbell", "critical", crit, "range_from_rpm", 2000.0, "range_to_rpm", 8000.0, "coverage",
                "36 modes tracked", "criteria", "name", "separation_margin 1X", "passed", 0, "value", "8.2 %",
                "limit", ">= 26.0 %", "verdict", "criteria", 2, "failed", 1, "cases");
  json_t *f = gr__report_findings(s);
  assert_int_equal(json_array_size(f), 4);
  assert_string_equal(finding(f, 0),
                      "2 critical speeds lie inside the operating range 2000–8000 rpm: 4044 rpm "
                      "(mode 11, 2696 Hz, f_m), 4123 rpm (mode 12, 2749 Hz, f_m).");
  assert_string_equal(finding(f, 1),
                      "Critical speed 8658 rpm (mode 1, 144.3 Hz, 1X driver) is 8.2 % from the "
                      "operating range; API 684 asks for 26.0 % (AF 111).");
  assert_string_equal(finding(f, 2), "Campbell diagram: 36 modes tracked");
  assert_string_equal(finding(f, 3),
                      "1 of 2 criteria passed. Failed: separation_margin 1X (8.2 %; limit >= 26.0 %).");
  json_decref(f);
  json_decref(s);
}

/* A study that computes no Campbell diagram says that its verdict does not cover resonances. */
static void test_no_campbell_said(void **state) {
  (void)state;
  json_t *s = summary_with_sweep(json_pack("[o]", band(2000, 8000, "period-1", 0.76)), 0);
  json_object_set_new(s, "criteria", json_array());
  json_object_set_new(s, "modal", json_null());
  json_t *f = gr__report_findings(s);
  assert_string_equal(finding(f, 0),
                      "No Campbell diagram in this study: its criteria judge no critical speed, so its "
                      "verdict says nothing about resonances in the operating range.");
  json_decref(f);
  json_decref(s);
}

/* The unbalance response: the largest amplitude and the sharpest determined peak, in one sentence. */
static void test_response_finding(void **state) {
  (void)state;
  json_t *s =
      json_pack("{s:{s:f, s:f, s:[{s:s, s:s, s:f, s:f}, {s:s, s:s, s:f, s:f}], s:[{s:s, s:s, s:f, s:f, s:b}, "
                "{s:s, s:s, s:f, s:o, s:b}]}}",
                "response", "from_rpm", 0.0, "to_rpm", 9600.0, "probes", "name", "pinion.x", "shown_unit",
                "um", "max_shown", 19.22, "max_speed_rpm", 8660.0, "name", "wheel.y", "shown_unit", "um",
                "max_shown", 79.5, "max_speed_rpm", 8660.0, "peaks", "probe", "wheel.y", "shaft", "driver",
                "speed_rpm", 8659.5, "af", 110.2, "determined", 1, "probe", "pinion.x", "shaft", "driven",
                "speed_rpm", 9580.0, "af", json_null(), "determined", 0);
  json_t *f = gr__report_findings(s);
  assert_int_equal(json_array_size(f), 1);
  assert_string_equal(finding(f, 0),
                      "Unbalance response (linear, 0–9600 rpm): largest 79.5 µm 0-peak at wheel.y, "
                      "8660 rpm; its sharpest peak at 8660 rpm has AF 110 (wheel.y, driver "
                      "unbalance). Backlash and bearing clearance are not in this model.");
  json_decref(f);
  json_decref(s);
}

/* A state map: its counts, the lowest row where chaos and quasi-periodic motion first appear, and how
 * often the teeth separate. */
static void test_map_finding(void **state) {
  (void)state;
  json_t *s =
      json_pack("{s:[{s:s, s:s, s:s, s:f, s:[f, f, f], s:[{s:s, s:f}, {s:s, s:f}, {s:s, s:f}], s:f, "
                "s:[{s:f, s:[s, s, s]}, {s:f, s:[s, s, s]}]}]}",
                "maps", "name", "te", "param", "meshes.mesh.transmission_error.harmonics.0.cos", "unit_shown",
                "µm", "points", 6.0, "speeds_rpm", 2000.0, 5000.0, 8000.0, "counts", "state", "period-1",
                "points", 4.0, "state", "quasi-periodic", "points", 1.0, "state", "chaotic", "points", 1.0,
                "separating_points", 3.0, "grid", "value", 0.0, "states", "period-1", "period-1", "period-1",
                "value", 10.0, "states", "period-1", "quasi-periodic", "chaotic");
  json_t *f = gr__report_findings(s);
  assert_int_equal(json_array_size(f), 1);
  assert_string_equal(
      finding(f, 0),
      "State map te (driver speed × meshes.mesh.transmission_error.harmonics.0.cos, 6 points): "
      "4 period-1, 1 quasi-periodic, 1 chaotic; the first chaotic point at "
      "meshes.mesh.transmission_error.harmonics.0.cos = 10 µm, 8000 rpm; the first "
      "quasi-periodic point at meshes.mesh.transmission_error.harmonics.0.cos = 10 µm, 5000 rpm; "
      "the teeth separate at 3 points.");
  json_decref(f);
  json_decref(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_single_band_reads_throughout),
      cmocka_unit_test(test_response_finding),
      cmocka_unit_test(test_departures_listed_worst_first),
      cmocka_unit_test(test_continuation_bifurcations_named),
      cmocka_unit_test(test_variant_states_width_change_and_rms),
      cmocka_unit_test(test_variant_of_one_band_with_shifts),
      cmocka_unit_test(test_failed_criteria_and_critical_speeds_named),
      cmocka_unit_test(test_no_campbell_said),
      cmocka_unit_test(test_map_finding),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
