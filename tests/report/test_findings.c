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
                      "Sweep baseline: period-1 throughout 2000–8000 rpm. Largest mesh.dte RMS "
                      "0.76 µm, in the 2000–8000 rpm band.");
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
  assert_non_null(strstr(t, "Largest mesh.dte RMS 12.5 µm, in the 5100–5200 rpm band."));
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

static void test_comparison_states_width_change_and_rms(void **state) {
  (void)state;
  json_t *rows =
      json_pack("[{s:f,s:f,s:s,s:s,s:f},{s:f,s:f,s:s,s:s,s:f}]", "from", 2000.0, "to", 5000.0, "state_a",
                "period-1", "state_b", "period-1", "rms_change_um", -0.2, "from", 5100.0, "to", 5300.0,
                "state_a", "chaotic", "state_b", "period-2", "rms_change_um", -4.0);
  json_t *c =
      json_pack("{s:s, s:s, s:o, s:f, s:f, s:f}", "name", "damping +50%", "against", "baseline", "rows", rows,
                "chaotic_width_a", 300.0, "chaotic_width_b", 210.0, "chaotic_width_change_percent", -30.0);
  json_t *s = json_pack("{s:[{s:s}], s:[o]}", "sweeps", "unit", "rpm", "comparisons", c);
  json_t *f = gr__report_findings(s);
  assert_string_equal(finding(f, 0),
                      "Variant damping +50% against baseline: chaotic width 300 → 210 (-30 %); RMS "
                      "changes by -4 to -0.2 µm per band; the state differs in 1 of 2 bands, first "
                      "at 5100–5300 rpm (chaotic → period-2).");
  json_decref(f);
  json_decref(s);
}

/* One band compared: one RMS change, and no plural. */
static void test_comparison_of_one_band(void **state) {
  (void)state;
  json_t *rows = json_pack("[{s:f,s:f,s:s,s:s,s:f}]", "from", 2000.0, "to", 8000.0, "state_a", "period-1",
                           "state_b", "period-1", "rms_change_um", -0.00737);
  json_t *c = json_pack("{s:s, s:s, s:o, s:f, s:f, s:n}", "name", "shaft-400mm", "against", "base", "rows",
                        rows, "chaotic_width_a", 0.0, "chaotic_width_b", 0.0, "chaotic_width_change_percent");
  json_t *s = json_pack("{s:[{s:s}], s:[o]}", "sweeps", "unit", "rpm", "comparisons", c);
  json_t *f = gr__report_findings(s);
  assert_string_equal(finding(f, 0),
                      "Variant shaft-400mm against base: no chaotic band in either; RMS changes by "
                      "-0.00737 µm; the same state throughout.");
  json_decref(f);
  json_decref(s);
}

static void test_failed_criteria_and_critical_speeds_named(void **state) {
  (void)state;
  json_t *s = json_pack("{s:{s:{s:[{s:f,s:f,s:s,s:f,s:f,s:b}]}}, s:[{s:s,s:b,s:s,s:s},{s:s,s:b,s:s,s:s}]}",
                        "modal", "campbell", "critical", "speed_rpm", 8658.0, "f_hz", 144.3, "excitation",
                        "1X", "margin_percent", 8.2, "required_percent", 26.0, "passed", 0, "criteria",
                        "name", "margin", "passed", 0, "value", "8.2 %", "limit", "26 %", "name", "no chaos",
                        "passed", 1, "value", "0 rpm", "limit", "none");
  json_t *f = gr__report_findings(s);
  assert_int_equal(json_array_size(f), 2);
  assert_string_equal(finding(f, 0),
                      "Critical speed 8658 rpm (144.3 Hz, 1X) is 8.2 % from the operating range; "
                      "API 684 asks for 26.0 %.");
  assert_string_equal(finding(f, 1), "1 of 2 criteria passed. Failed: margin (8.2 %; limit 26 %).");
  json_decref(f);
  json_decref(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_single_band_reads_throughout),
      cmocka_unit_test(test_departures_listed_worst_first),
      cmocka_unit_test(test_continuation_bifurcations_named),
      cmocka_unit_test(test_comparison_states_width_change_and_rms),
      cmocka_unit_test(test_comparison_of_one_band),
      cmocka_unit_test(test_failed_criteria_and_critical_speeds_named),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
