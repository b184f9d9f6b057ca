/* The test unbalance of the unbalance response (analyses.response.unbalance): a grade gives each gear
 * e = G / its shaft's top speed and the response equals that of the same eccentricities given per gear
 * or as the machine's; the model a time response integrates carries none of it. */
#include "gearrotor/config.h"
#include "gearrotor/modal.h"
#include "gearrotor/study_spec.h"

#include <complex.h>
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
static const char GRADE_LINE[] = "    unbalance: {grade: G2.5}";

/* examples/quick-review.yaml (no gear eccentricity, a G 2.5 test unbalance) with its unbalance line
 * replaced by `line` (NULL: kept; "": the whole analyses.response removed), loaded with the
 * overrides. */
static void load(const char *line, const gr_config_override_t *set, size_t n_set, gr_study_t *study) {
  FILE *f = fopen(GR_SOURCE_DIR "/examples/quick-review.yaml", "rb");
  assert_non_null(f);
  static char raw[1 << 16], text[1 << 16];
  const size_t n = fread(raw, 1, sizeof raw - 1, f);
  fclose(f);
  raw[n] = '\0';
  const char *at = strstr(raw, GRADE_LINE);
  assert_non_null(at);
  const char *rest = at + strlen(GRADE_LINE);
  if (line && !line[0]) { /* from "  response:" to "  sweeps:" */
    at = strstr(raw, "  response:");
    rest = strstr(raw, "  sweeps:");
    assert_true(at && rest && at < rest);
  }
  const int len = line ? snprintf(text, sizeof text, "%.*s%s%s", (int)(at - raw), raw, line, rest)
                       : snprintf(text, sizeof text, "%s", raw);
  char path[] = "/tmp/gr-test-unbalance-XXXXXX";
  const int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *out = fdopen(fd, "wb");
  assert_non_null(out);
  assert_int_equal(fwrite(text, 1, (size_t)len, out), (size_t)len);
  fclose(out);
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_config_load_overrides(path, set, n_set, study, &err);
  remove(path);
  if (st != GR_OK)
    fail_msg("%s", err.text);
}

/* The response of the study's response unbalance at every gear's x and y over 0..9600 rpm. */
static void respond(const gr_study_t *study, gr_response_unbalance_t *ub, gr_unbalance_response_t *r) {
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_study_build_model_for(study, false, &model, &err) != GR_OK)
    fail_msg("%s", err.text);
  if (gr_response_unbalance(study, &model, ub, &err) != GR_OK)
    fail_msg("%s", err.text);
  size_t dofs[8], np = 0;
  for (size_t g = 0; g < study->system.n_gears && np + 2 <= 8; ++g) {
    dofs[np++] = gr_dof_index(model.gear_node[g], GR_DIR_X);
    dofs[np++] = gr_dof_index(model.gear_node[g], GR_DIR_Y);
  }
  double speeds[97];
  for (size_t s = 0; s < 97; ++s)
    speeds[s] = 100.0 * RPM * (double)s;
  const gr_model_t forced = gr_response_unbalance_model(&model, ub);
  if (gr_unbalance_response(&forced, speeds, 97, dofs, np, r, &err) != GR_OK)
    fail_msg("%s", err.text);
  gr_model_free(&model);
}

static void same_response(const gr_unbalance_response_t *a, const gr_unbalance_response_t *b) {
  assert_int_equal(a->n_speeds, b->n_speeds);
  assert_int_equal(a->n_probes, b->n_probes);
  assert_int_equal(a->n_components, b->n_components);
  const size_t n = a->n_speeds * a->n_components * a->n_probes;
  double big = 0, diff = 0;
  for (size_t k = 0; k < n; ++k) {
    big = fmax(big, cabs(a->amplitude[k]));
    diff = fmax(diff, cabs(a->amplitude[k] - b->amplitude[k]));
  }
  assert_true(big > 1e-6); /* micrometres at the peak: a response, not zeros */
  if (!(diff <= 1e-12 * big))
    fail_msg("responses differ by %.3g of their largest amplitude %.3g m", diff / big, big);
  for (size_t k = 0; k < a->n_speeds * a->n_probes; ++k)
    assert_true(fabs(a->peak[k] - b->peak[k]) <= 1e-12 * big);
}

static void grade_equals_its_eccentricities(void **state) {
  (void)state;
  gr_study_t grade;
  load(NULL, NULL, 0, &grade);
  assert_int_equal(grade.analyses.response_unbalance, GR_RESPONSE_UNBALANCE_GRADE);
  gr_response_unbalance_t ug;
  gr_unbalance_response_t rg = {0};
  respond(&grade, &ug, &rg);
  /* e = G / omega at the range top: 8000 rpm on the pinion, 8000 x 40/50 on the wheel */
  assert_int_equal(ug.n, 2);
  assert_true(fabs(ug.eccentricity[0] - 2.5e-3 / (8000 * RPM)) < 1e-15 * 1e-6);
  assert_true(fabs(ug.eccentricity[1] - 2.5e-3 / (6400 * RPM)) < 1e-15 * 1e-6);
  assert_non_null(strstr(ug.text, "test unbalance, ISO 21940-11 G 2.5 at 8000 rpm: pinion e = 2.98 um, "
                                  "wheel e = 3.73 um"));

  /* the same eccentricities per gear */
  char line[256];
  snprintf(line, sizeof line, "    unbalance: {pinion: %.17g, wheel: %.17g}", ug.eccentricity[0],
           ug.eccentricity[1]);
  gr_study_t gears;
  load(line, NULL, 0, &gears);
  assert_int_equal(gears.analyses.response_unbalance, GR_RESPONSE_UNBALANCE_GEARS);
  gr_response_unbalance_t ue;
  gr_unbalance_response_t re = {0};
  respond(&gears, &ue, &re);
  assert_non_null(strstr(ue.text, "test unbalance: pinion e = 2.98 um"));
  same_response(&rg, &re);

  /* and as the machine's own eccentricities, without a test unbalance */
  char e0[64], e1[64];
  snprintf(e0, sizeof e0, "%.17g", ug.eccentricity[0]);
  snprintf(e1, sizeof e1, "%.17g", ug.eccentricity[1]);
  const gr_config_override_t set[] = {{"gears.pinion.eccentricity", e0}, {"gears.wheel.eccentricity", e1}};
  gr_study_t machine;
  load("    # no test unbalance", set, 2, &machine);
  assert_int_equal(machine.analyses.response_unbalance, GR_RESPONSE_UNBALANCE_MACHINE);
  gr_response_unbalance_t um;
  gr_unbalance_response_t rm = {0};
  respond(&machine, &um, &rm);
  assert_string_equal(um.text, "the machine's eccentricities: pinion e = 2.98 um, wheel e = 3.73 um");
  same_response(&rg, &rm);

  gr_unbalance_response_free(&rg);
  gr_unbalance_response_free(&re);
  gr_unbalance_response_free(&rm);
  gr_response_unbalance_free(&ug);
  gr_response_unbalance_free(&ue);
  gr_response_unbalance_free(&um);
  gr_study_free(&grade);
  gr_study_free(&gears);
  gr_study_free(&machine);
}

/* The model of the time responses (sweeps, snapshots, simulate) of a study with a test unbalance and
 * no eccentricity has no unbalance, reduced or not, and is the model of the same study without
 * analyses.response. */
static void time_response_model_has_no_test_unbalance(void **state) {
  (void)state;
  gr_study_t with, without;
  load(NULL, NULL, 0, &with);
  load("", NULL, 0, &without);
  assert_true(with.analyses.response && !without.analyses.response);
  gr_model_t a, b;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_study_build_model(&with, &a, &err) != GR_OK || gr_study_build_model(&without, &b, &err) != GR_OK)
    fail_msg("%s", err.text);
  assert_int_equal(a.n_unbalance, 0);
  assert_int_equal(a.n_dof, b.n_dof);
  assert_int_equal(b.n_unbalance, 0);
  assert_true((a.reduced != NULL) == (b.reduced != NULL));
  for (size_t i = 0; i < a.n_dof * a.n_dof; ++i)
    assert_true(a.K[i] == b.K[i] && a.M[i] == b.M[i] && a.C[i] == b.C[i]);
  gr_model_free(&a);
  gr_model_free(&b);
  gr_study_free(&with);
  gr_study_free(&without);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(grade_equals_its_eccentricities),
      cmocka_unit_test(time_response_model_has_no_test_unbalance),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
