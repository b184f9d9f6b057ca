/* State maps (study.h gr_study_map_run, docs/state-maps.md) on tests/data/mpi-smoke.yaml's 2 x 4 map of
 * drive torque against speed (the seed pair on 100 mm elements, short simulated records): a map is nothing
 * but its rows, so every point equals the point of a speed sweep of the study loaded with the row's value,
 * bit for bit; the numbers do not depend on the threads; the journal gives the same map back; and the static
 * part of the mesh deflection follows the torque (k x = F). The MPI ranks are checked end to end by
 * tests/cli/mpi_identical.sh. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gearrotor/config.h"
#include "gearrotor/study.h"

#define STUDY GR_SOURCE_DIR "/tests/data/mpi-smoke.yaml"

static void load(const gr_config_override_t *set, size_t n, gr_study_t *study) {
  gr_error_t err;
  gr_error_init(&err);
  if (gr_config_load_overrides(STUDY, set, n, study, &err) != GR_OK)
    fail_msg("%s", err.text);
}

static void run_map(const gr_study_t *study, int jobs, const char *journal, bool resume, gr_study_map_t *m) {
  gr_error_t err;
  gr_error_init(&err);
  const gr_study_map_options_t o = {.jobs = jobs, .journal = journal, .resume = resume};
  if (gr_study_map_run(STUDY, study, &study->analyses.maps[0], &o, m, &err) != GR_OK)
    fail_msg("%s", err.text);
}

/* Every number a map keeps of a point. */
static void same_point(const gr_sweep_point_t *a, const gr_sweep_point_t *b) {
  assert_int_equal(a->status, b->status);
  assert_int_equal(a->label, b->label);
  assert_int_equal(a->period, b->period);
  assert_int_equal(a->from_orbit, b->from_orbit);
  assert_true(a->speed == b->speed);
  assert_true(a->rms == b->rms && a->mean == b->mean && a->peak_to_peak == b->peak_to_peak);
  assert_true(a->n_strobe == b->n_strobe);
  assert_true(a->mesh_loads[0].kv == b->mesh_loads[0].kv);
}

static void test_map_is_its_rows(void **state) {
  (void)state;
  gr_study_t study;
  load(NULL, 0, &study);
  const gr_map_spec_t *spec = &study.analyses.maps[0];
  assert_string_equal(spec->rows.param, "drive.torque");
  gr_study_map_t m;
  run_map(&study, 1, NULL, false, &m);
  assert_int_equal(m.n_rows, 2);
  assert_int_equal(m.n_speeds, 4);
  assert_string_equal(m.unit, "N*m");
  assert_true(m.row_values[0] == 30 && m.row_values[1] == 60);
  for (size_t r = 0; r < m.n_rows; ++r) {
    /* the row by hand: the study with the row's value, swept in speed with the map's settings */
    char text[64];
    snprintf(text, sizeof text, "%.17g N*m", m.row_values[r]);
    const gr_config_override_t set = {"drive.torque", text};
    gr_study_t row_study;
    gr_model_t row_model;
    load(&set, 1, &row_study);
    assert_true(row_study.system.drive.torque == m.row_values[r]);
    gr_error_t err;
    gr_error_init(&err);
    assert_int_equal(gr_study_build_model(&row_study, &row_model, &err), GR_OK);
    gr_sweep_request_t req =
        gr_sweep_request_default(&row_study, spec->speed_from, spec->speed_to, spec->speed_step);
    req.revs = spec->rows.revs;
    req.transient_revs = spec->rows.transient_revs;
    req.chunk_size = (size_t)spec->rows.chunk;
    req.method = spec->rows.simulate_only ? GR_SWEEP_METHOD_SIMULATE : GR_SWEEP_METHOD_AUTO;
    gr_sweep_t sw;
    assert_int_equal(gr_sweep_run(&row_study, &row_model, NULL, &req, NULL, NULL, &sw, &err), GR_OK);
    assert_int_equal(sw.n_points, m.n_speeds);
    for (size_t k = 0; k < m.n_speeds; ++k) {
      assert_true(fabs(gr_study_map_point(&m, r, k)->speed - m.speeds[k]) < 1e-12 * m.speeds[k]);
      same_point(gr_study_map_point(&m, r, k), &sw.points[k]);
    }
    gr_sweep_free(&sw);
    gr_model_free(&row_model);
    gr_study_free(&row_study);
  }
  /* The mean deflection above the backlash is the static F / k: twice the torque, twice the
   * deflection (the mesh stiffness varies by 13 %, so within a few per cent). */
  const double backlash = study.system.meshes[0].backlash;
  for (size_t k = 0; k < m.n_speeds; ++k) {
    const double d30 = gr_study_map_point(&m, 0, k)->mean - backlash,
                 d60 = gr_study_map_point(&m, 1, k)->mean - backlash;
    if (!(fabs(d60 / d30 - 2) < 0.05))
      fail_msg("at %.0f rpm the static deflection goes from %.4g to %.4g m for twice the torque",
               m.speeds[k] * 60 / (2 * GR_PI), d30, d60);
  }
  /* Two threads, and a journal written then read back: the same map. */
  char journal[] = "/tmp/gr-test-map-XXXXXX";
  assert_non_null(mkdtemp(journal));
  gr_study_map_t t, j;
  run_map(&study, 2, journal, false, &t);
  assert_int_equal(t.resumed_chunks, 0);
  run_map(&study, 1, journal, true, &j);
  assert_int_equal(j.resumed_chunks, j.n_chunks);
  assert_int_equal(j.n_chunks, 8); /* one-point chunks, 4 a row */
  for (size_t r = 0; r < m.n_rows; ++r)
    for (size_t k = 0; k < m.n_speeds; ++k) {
      same_point(gr_study_map_point(&m, r, k), gr_study_map_point(&t, r, k));
      same_point(gr_study_map_point(&m, r, k), gr_study_map_point(&j, r, k));
    }
  gr_sweep_journal_remove(journal);
  gr_study_map_free(&m);
  gr_study_map_free(&t);
  gr_study_map_free(&j);
  gr_study_free(&study);
}

/* A row value the study refuses stops the map with the key and the value named. */
static void test_bad_row_is_named(void **state) {
  (void)state;
  gr_study_t study;
  load(NULL, 0, &study);
  gr_map_spec_t spec = study.analyses.maps[0];
  snprintf(spec.rows.param, sizeof spec.rows.param, "meshes.mesh.backlash");
  spec.rows.n_values = 1;
  snprintf(spec.rows.values_text[0], sizeof spec.rows.values_text[0], "-5 um");
  gr_study_map_t m;
  gr_error_t err;
  gr_error_init(&err);
  const gr_study_map_options_t o = {.jobs = 1};
  assert_int_equal(gr_study_map_run(STUDY, &study, &spec, &o, &m, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "meshes.mesh.backlash = -5 um"));
  assert_null(m.rows);
  gr_study_free(&study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_map_is_its_rows),
      cmocka_unit_test(test_bad_row_is_named),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
