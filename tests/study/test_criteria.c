/* Acceptance criteria on hand-made sweeps and Campbell diagrams: which points fail, the exact numbers
 * (chaotic widths, API 684 margins, contact deflections) and that every detail line states them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gearrotor/criteria.h"

static const double RPM = 2 * GR_PI / 60;
static const double UM = 1e-6;

/* n periodic points from from_rpm in steps of step_rpm, stored in visiting order (down: last first). */
static void make_sweep(gr_sweep_t *sw, gr_sweep_point_t *pts, size_t n, double from_rpm, double step_rpm,
                       bool down, const char *probe, const char *unit) {
  memset(sw, 0, sizeof *sw);
  for (size_t i = 0; i < n; ++i) {
    gr_sweep_point_t *p = &pts[down ? n - 1 - i : i];
    memset(p, 0, sizeof *p);
    p->speed = p->value = (from_rpm + step_rpm * (double)i) * RPM;
    p->status = GR_OK;
    p->label = GR_STATE_PERIODIC;
    p->period = 1;
  }
  sw->n_points = n;
  sw->points = pts;
  snprintf(sw->probe, sizeof sw->probe, "%s", probe);
  snprintf(sw->unit, sizeof sw->unit, "%s", unit);
}

/* The point at a speed, whichever order the sweep was stored in. */
static gr_sweep_point_t *at_rpm(gr_sweep_t *sw, double rpm) {
  for (size_t i = 0; i < sw->n_points; ++i)
    if (fabs(sw->points[i].speed - rpm * RPM) < 1e-9)
      return &sw->points[i];
  fail_msg("no point at %g rpm", rpm);
  return NULL;
}

static void label_rpm(gr_sweep_t *sw, double from, double to, gr_state_label label) {
  for (double r = from; r <= to + 1e-9; r += 100)
    at_rpm(sw, r)->label = label;
}

static void assert_contains(const char *text, const char *part) {
  if (!strstr(text, part))
    fail_msg("'%s' not in '%s'", part, text);
}

/* A speed sweep that covers only part of a criterion's range fails it and says what was judged; one
 * that reaches each end within half a step leaves the result alone. */
static void test_partial_coverage_fails(void **state) {
  (void)state;
  gr_sweep_point_t pts[17];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 17, 4000, 250, false, "mesh.dte", "m");
  gr_criterion_result_t out;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_criterion_no_chaos(&sw, 2000 * RPM, 8000 * RPM, 0, &out, &err), GR_OK);
  assert_true(out.passed); /* no chaotic point among the ones it has */
  gr_criterion_require_coverage(&sw, 2000 * RPM, 8000 * RPM, &out);
  assert_false(out.passed);
  assert_contains(out.detail, "the sweep covers only 4000-8000 rpm of 2000-8000 rpm");
  /* 4000-8000 judged over 3900-8100: within half a step at both ends, nothing changes */
  assert_int_equal(gr_criterion_no_chaos(&sw, 3900 * RPM, 8100 * RPM, 0, &out, &err), GR_OK);
  gr_criterion_require_coverage(&sw, 3900 * RPM, 8100 * RPM, &out);
  assert_true(out.passed);
  assert_null(strstr(out.detail, "covers only"));
  /* the top missing: 4000-8000 judged up to 8500 */
  assert_int_equal(gr_criterion_no_chaos(&sw, 4000 * RPM, 8500 * RPM, 0, &out, &err), GR_OK);
  gr_criterion_require_coverage(&sw, 4000 * RPM, 8500 * RPM, &out);
  assert_false(out.passed);
}

static void test_no_chaos_band_inside(void **state) {
  (void)state;
  gr_sweep_point_t pts[21];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 21, 1000, 100, true, "mesh.dte", "m");
  label_rpm(&sw, 1500, 1800, GR_STATE_CHAOTIC);
  label_rpm(&sw, 2500, 2600, GR_STATE_UNDETERMINED);
  at_rpm(&sw, 2900)->status = GR_E_NUMERIC;
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_no_chaos(&sw, 1000 * RPM, 3000 * RPM, 0, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_int_equal(r.kind, GR_CRITERION_NO_CHAOS);
  /* 4 points of 100 rpm each: 1450 .. 1850 rpm */
  assert_true(fabs(r.value - 400 * RPM) < 1e-9);
  assert_true(r.limit_value == 0);
  assert_string_equal(r.measured, "400 rpm");
  assert_string_equal(r.limit, "0 rpm");
  assert_string_equal(r.name, "no_chaos 1000-3000 rpm");
  assert_contains(r.detail, "4 chaotic points of 21 in 1000-3000 rpm, 1 band: 1500-1800 rpm (4 points)");
  assert_contains(r.detail, "chaotic width 400 rpm");
  assert_contains(r.detail, "step 100 rpm");
  assert_contains(r.detail, "2 points undetermined: 2500 rpm, 2600 rpm");
  assert_contains(r.detail, "1 point failed (not judged): 2900 rpm");
}

static void test_no_chaos_outside_range_and_undetermined(void **state) {
  (void)state;
  gr_sweep_point_t pts[31];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 31, 1000, 100, false, "mesh.dte", "m");
  label_rpm(&sw, 3500, 3800, GR_STATE_CHAOTIC);
  label_rpm(&sw, 2000, 2000, GR_STATE_UNDETERMINED);
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_no_chaos(&sw, 1000 * RPM, 3000 * RPM, 0, &r, NULL), GR_OK);
  assert_true(r.passed); /* undetermined points do not fail it */
  assert_true(r.value == 0);
  assert_contains(r.detail, "no chaotic point among 21 points in 1000-3000 rpm");
  assert_contains(r.detail, "1 point undetermined: 2000 rpm");
  /* the same sweep over its whole range sees the band */
  assert_int_equal(gr_criterion_no_chaos(&sw, 1000 * RPM, 4000 * RPM, 0, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_true(fabs(r.value - 400 * RPM) < 1e-9);
}

static void test_no_chaos_width_clipped(void **state) {
  (void)state;
  gr_sweep_point_t pts[31];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 31, 1000, 100, false, "mesh.dte", "m");
  label_rpm(&sw, 1000, 1000, GR_STATE_CHAOTIC); /* cell 950..1050, clipped to 1000..1050: 50 rpm */
  label_rpm(&sw, 1300, 1300, GR_STATE_CHAOTIC); /* a band of one point: 100 rpm */
  label_rpm(&sw, 2900, 3200, GR_STATE_CHAOTIC); /* 2850..3250, clipped to 2850..3000: 150 rpm */
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_no_chaos(&sw, 1000 * RPM, 3000 * RPM, 0, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_true(fabs(r.value - 300 * RPM) < 1e-9);
  assert_contains(r.detail, "4 chaotic points of 21 in 1000-3000 rpm, 3 bands: 1000-1000 rpm (1 point), "
                            "1300-1300 rpm (1 point), 2900-3000 rpm (2 points); chaotic width 300 rpm");
  /* an explicit step overrides the spacing: 50 rpm cells */
  assert_int_equal(gr_criterion_no_chaos(&sw, 1000 * RPM, 3000 * RPM, 50 * RPM, &r, NULL), GR_OK);
  assert_true(fabs(r.value - (25 + 50 + 125) * RPM) < 1e-9);
}

static void test_no_chaos_empty_range_and_bad_input(void **state) {
  (void)state;
  gr_sweep_point_t pts[5];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 5, 1000, 100, false, "mesh.dte", "m");
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_no_chaos(&sw, 5000 * RPM, 6000 * RPM, 0, &r, NULL), GR_OK);
  assert_false(r.passed); /* nothing checked is not a pass */
  assert_contains(r.detail, "no sweep point in 5000-6000 rpm (the sweep covers 1000-1400 rpm)");
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_criterion_no_chaos(&sw, 3000 * RPM, 1000 * RPM, 0, &r, &err), GR_E_INPUT);
  assert_contains(err.text, "from <= to");
}

static void test_max_rms_at_the_limit(void **state) {
  (void)state;
  gr_sweep_point_t pts[11];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 11, 1000, 100, false, "mesh.dte", "m");
  for (size_t i = 0; i < 11; ++i) {
    pts[i].rms = (5.0 + (double)i) * UM;  /* largest 15 um at 2000 rpm */
    pts[i].peak_to_peak = 3 * pts[i].rms; /* largest 45 um */
  }
  gr_criterion_result_t r;
  assert_int_equal(
      gr_criterion_max_probe(&sw, GR_CRITERION_MAX_RMS, 1000 * RPM, 2000 * RPM, 15 * UM, &r, NULL), GR_OK);
  assert_true(r.passed); /* equal to the limit is within it */
  assert_true(fabs(r.value - 15 * UM) < 1e-18);
  assert_string_equal(r.measured, "15 um");
  assert_string_equal(r.limit, "<= 15 um");
  assert_contains(r.detail, "largest RMS of mesh.dte 15 um at 2000 rpm (limit 15 um) over 11 points in "
                            "1000-2000 rpm");
  assert_int_equal(
      gr_criterion_max_probe(&sw, GR_CRITERION_MAX_RMS, 1000 * RPM, 2000 * RPM, 13.5 * UM, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_contains(r.detail, "2 points above the limit: 1900 rpm, 2000 rpm");
  /* a range that leaves the largest points out */
  assert_int_equal(
      gr_criterion_max_probe(&sw, GR_CRITERION_MAX_RMS, 1000 * RPM, 1800 * RPM, 13.5 * UM, &r, NULL), GR_OK);
  assert_true(r.passed);
  assert_contains(r.detail, "13 um at 1800 rpm");
  assert_int_equal(
      gr_criterion_max_probe(&sw, GR_CRITERION_MAX_PEAK_TO_PEAK, 1000 * RPM, 2000 * RPM, 40 * UM, &r, NULL),
      GR_OK);
  assert_false(r.passed);
  assert_true(fabs(r.value - 45 * UM) < 1e-18);
  assert_contains(r.detail, "largest peak-to-peak of mesh.dte 45 um at 2000 rpm (limit 40 um)");
  assert_int_equal(gr_criterion_max_probe(&sw, GR_CRITERION_NO_CHAOS, 0, 1, 1, &r, NULL), GR_E_INPUT);
}

static void test_api684_formulas(void **state) {
  (void)state;
  assert_true(fabs(gr_criterion_amplification_factor(0.05) - 10.0) < 1e-12);
  /* AF = 10: 17 (1 - 1/8.5) = 15.0 % below, 25.0 % above */
  assert_true(fabs(gr_criterion_required_margin(10.0, false) - 15.0) < 1e-12);
  assert_true(fabs(gr_criterion_required_margin(10.0, true) - 25.0) < 1e-12);
  /* AF < 2.5 (zeta > 0.2): critically damped, none required */
  assert_true(gr_criterion_required_margin(gr_criterion_amplification_factor(0.25), false) == 0.0);
  assert_true(gr_criterion_required_margin(2.49, true) == 0.0);
  /* AF = 2.5 exactly: 17 (1 - 1/1) = 0 below, 10 above */
  assert_true(fabs(gr_criterion_required_margin(2.5, true) - 10.0) < 1e-12);
  /* light damping reaches the standard's caps, 16 % and 26 % */
  assert_true(gr_criterion_required_margin(gr_criterion_amplification_factor(0.001), false) == 16.0);
  assert_true(gr_criterion_required_margin(gr_criterion_amplification_factor(0.0), true) == 26.0);
  assert_true(isnan(gr_criterion_required_margin(NAN, true)));
}

/* Speeds 100..400 rad/s; track 0: zeta 0.04 -> 0.07 (0.05 at 150 rad/s only by interpolation), track 1:
 * 0.05 flat, track 2: 0.3 (AF 1.67). */
static double c_speeds[4] = {100, 200, 300, 400};
static double c_zeta[12] = {0.04, 0.06, 0.065, 0.07, 0.05, 0.05, 0.05, 0.05, 0.3, 0.3, 0.3, 0.3};
static double c_f[12] = {20, 21, 22, 23, 50, 51, 52, 53, 30, 30, 30, 30};

static gr_excitation_t c_exc[3] = {
    {GR_EXCITATION_SHAFT, 0, 1, 1.0}, {GR_EXCITATION_SHAFT, 1, 1, 0.8}, {GR_EXCITATION_MESH, 0, 1, 25.0}};

static gr_campbell_t campbell(gr_critical_t *crit, size_t n, size_t n_exc) {
  return (gr_campbell_t){.n_speeds = 4,
                         .speeds = c_speeds,
                         .n_tracks = 3,
                         .f_hz = c_f,
                         .zeta = c_zeta,
                         .n_excitations = n_exc,
                         .excitations = c_exc,
                         .n_critical = n,
                         .critical = crit};
}

static void test_zeta_interpolation(void **state) {
  (void)state;
  gr_campbell_t c = campbell(NULL, 0, 3);
  assert_true(fabs(gr_criterion_zeta_at(&c, 0, 150) - 0.05) < 1e-15);
  assert_true(fabs(gr_criterion_zeta_at(&c, 0, 250) - 0.0625) < 1e-15);
  assert_true(gr_criterion_zeta_at(&c, 0, 50) == 0.04); /* end values outside the grid */
  assert_true(gr_criterion_zeta_at(&c, 0, 900) == 0.07);
  assert_true(gr_criterion_zeta_at(&c, 1, 300) == 0.05); /* on a grid point */
  assert_true(isnan(gr_criterion_zeta_at(&c, 3, 150)));
}

/* One formula for the margin, used by the table and the criterion alike. */
static void test_separation_margin_formula(void **state) {
  (void)state;
  assert_true(fabs(gr_separation_margin(150, 200, 300) - 25.0) < 1e-12);
  assert_true(fabs(gr_separation_margin(330, 200, 300) - 10.0) < 1e-12);
  /* inside: minus the distance to the nearer edge over that edge */
  assert_true(fabs(gr_separation_margin(210, 200, 300) - -5.0) < 1e-12);
  assert_true(fabs(gr_separation_margin(285, 200, 300) - -5.0) < 1e-12);
  gr_campbell_t c = campbell(NULL, 0, 3);
  gr_separation_t sep;
  /* mesh order: a fixed 10 %; 8 % above N_max is within the margin */
  const gr_critical_t mesh = {
      .track = 1, .excitation = 2, .kind = GR_EXCITATION_MESH, .order = 25, .speed = 324};
  gr_separation_judge(&c, &mesh, 200, 300, 0.10, &sep);
  assert_int_equal(sep.rule, GR_SEPARATION_ORDER);
  assert_int_equal(sep.status, GR_CRITICAL_MARGIN);
  assert_false(sep.passed);
  assert_true(fabs(sep.margin - 8.0) < 1e-9 && sep.required == 10.0 && isnan(sep.af));
  gr_separation_judge(&c, &mesh, 200, 300, 0.05, &sep);
  assert_int_equal(sep.status, GR_CRITICAL_CLEAR);
  assert_true(sep.passed);
  /* 1X: API 684 from the damping */
  const gr_critical_t one_x = {
      .track = 1, .excitation = 0, .kind = GR_EXCITATION_SHAFT, .harmonic = 1, .order = 1, .speed = 324};
  gr_separation_judge(&c, &one_x, 200, 300, 0.10, &sep);
  assert_int_equal(sep.rule, GR_SEPARATION_API684);
  assert_true(fabs(sep.af - 10.0) < 1e-9 && fabs(sep.required - 25.0) < 1e-9);
  assert_int_equal(sep.status, GR_CRITICAL_MARGIN);
  const gr_critical_t inside = {
      .track = 1, .excitation = 0, .kind = GR_EXCITATION_SHAFT, .harmonic = 1, .order = 1, .speed = 250};
  gr_separation_judge(&c, &inside, 200, 300, 0.10, &sep);
  assert_int_equal(sep.status, GR_CRITICAL_INSIDE);
  assert_true(sep.margin < 0);
  char g[16];
  gr_excitation_group(&c_exc[2], g, sizeof g);
  assert_string_equal(g, "mesh");
  const gr_excitation_t two_x = {GR_EXCITATION_SHAFT, 0, 2, 2.0};
  gr_excitation_group(&two_x, g, sizeof g);
  assert_string_equal(g, "2X");
}

static void test_separation_margin(void **state) {
  (void)state;
  gr_critical_t crit[5] = {
      /* 150 rad/s, 25 % below N_min 200 with zeta 0.05 (interpolated): AF 10, 15 % required -> pass */
      {.track = 0,
       .excitation = 0,
       .kind = GR_EXCITATION_SHAFT,
       .harmonic = 1,
       .order = 1,
       .speed = 150,
       .f_hz = 23.87},
      /* 172: 14 % below, zeta 0.0544 (interpolated), AF 9.19 -> 14.79 % required -> fail */
      {.track = 0,
       .excitation = 0,
       .kind = GR_EXCITATION_SHAFT,
       .harmonic = 1,
       .order = 1,
       .speed = 172,
       .f_hz = 27.4},
      /* 190: 5 % below, AF 1.67 < 2.5 -> none required -> pass */
      {.track = 2,
       .excitation = 1,
       .kind = GR_EXCITATION_SHAFT,
       .source = 1,
       .harmonic = 1,
       .order = 0.8,
       .speed = 190,
       .f_hz = 30},
      /* 250: inside the range -> fail */
      {.track = 1,
       .excitation = 2,
       .kind = GR_EXCITATION_MESH,
       .harmonic = 1,
       .order = 25,
       .speed = 250,
       .f_hz = 994.7},
      /* 320: 6.67 % above N_max 300, AF 10 needs 25 % -> fail */
      {.track = 1,
       .excitation = 0,
       .kind = GR_EXCITATION_SHAFT,
       .harmonic = 1,
       .order = 1,
       .speed = 320,
       .f_hz = 50.9},
  };
  gr_campbell_t c = campbell(crit, 5, 3);
  gr_criterion_result_t *r;
  size_t n;
  assert_int_equal(gr_criterion_separation_margin(&c, NULL, 200, 300, 0.10, &r, &n, NULL), GR_OK);
  assert_int_equal(n, 2);
  assert_string_equal(r[0].name, "separation_margin 1X");
  assert_false(r[0].passed);
  /* the deciding one is the furthest short of its requirement: 320 rad/s */
  assert_true(fabs(r[0].value - 100.0 * 20 / 300) < 1e-12 && fabs(r[0].limit_value - 25.0) < 1e-9);
  assert_string_equal(r[0].measured, "6.7 %");
  assert_string_equal(r[0].limit, ">= 25.0 %");
  assert_contains(r[0].detail, "4 critical speeds of the 1X lines");
  assert_contains(r[0].detail,
                  "2 within the margin: 1642 rpm (mode 1, 27.4 Hz, 1X shaft 1: 14.0 % below N_min");
  assert_contains(r[0].detail, "3056 rpm (mode 2, 50.9 Hz, 1X shaft 1: 6.7 % above N_max, zeta 0.05, AF 10, "
                               "needs 25.0 %)");
  assert_string_equal(r[1].name, "separation_margin mesh");
  assert_false(r[1].passed);
  assert_true(r[1].value < 0 && fabs(r[1].value - -100.0 * 50 / 300) < 1e-12);
  assert_contains(r[1].detail,
                  "1 inside the operating range 1910-2865 rpm: 2387 rpm (mode 2, 994.7 Hz, f_m)");
  assert_string_equal(r[1].limit, "outside 1910-2865 rpm");
  free(r);

  /* numbered tracks name their modes */
  size_t numbers[3] = {4, 7, 9};
  c.number = numbers;
  assert_int_equal(gr_criterion_separation_margin(&c, NULL, 200, 300, 0.10, &r, &n, NULL), GR_OK);
  assert_contains(r[1].detail, "(mode 7, 994.7 Hz, f_m)");
  free(r);

  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_criterion_separation_margin(&c, NULL, 300, 200, 0.1, &r, &n, &err), GR_E_INPUT);
  assert_null(r);
  assert_int_equal(gr_criterion_separation_margin(&c, NULL, 200, 300, 1.5, &r, &n, &err), GR_E_INPUT);
}

static void test_separation_margin_without_criticals(void **state) {
  (void)state;
  gr_campbell_t c = campbell(NULL, 0, 1);
  gr_criterion_result_t *r;
  size_t n;
  /* 150 / 1.16 = 129 >= 100 and 1.26 x 300 = 378 <= 400: covered */
  assert_int_equal(gr_criterion_separation_margin(&c, NULL, 150, 300, 0.1, &r, &n, NULL), GR_OK);
  assert_int_equal(n, 1);
  assert_true(r[0].passed);
  assert_contains(r[0].detail,
                  "no 1X line meets a tracked mode in the Campbell diagram (955-3820 rpm, 3 tracks); it "
                  "covers 1235-3610 rpm");
  free(r);
  /* 1.26 x 350 = 441 > 400: a critical above could be missed */
  assert_int_equal(gr_criterion_separation_margin(&c, NULL, 150, 350, 0.1, &r, &n, NULL), GR_OK);
  assert_false(r[0].passed);
  assert_contains(r[0].detail, "does not cover");
  free(r);
}

static void test_no_contact_loss(void **state) {
  (void)state;
  gr_sweep_point_t pts[11];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 11, 1000, 100, false, "mesh.dte", "m");
  for (size_t i = 0; i < 11; ++i) {
    pts[i].mean = 30 * UM;
    pts[i].peak_to_peak = 10 * UM;
    pts[i].min = 25 * UM - (double)i * UM; /* 25 um at 1000 rpm .. 15 um at 2000 rpm */
    pts[i].max = pts[i].min + 10 * UM;
  }
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_no_contact_loss(&sw, 1000 * RPM, 2000 * RPM, 10 * UM, &r, NULL), GR_OK);
  assert_true(r.passed);
  assert_true(fabs(r.value - 15 * UM) < 1e-18 && r.limit_value == 10 * UM);
  assert_string_equal(r.measured, "15 um");
  assert_string_equal(r.limit, ">= 10 um");
  assert_contains(r.detail, "smallest mesh deflection mesh.dte = 15 um at 2000 rpm stays >= the backlash "
                            "half-width l_b 10 um (by 5 um)");
  assert_contains(r.detail, "all 11 points in 1000-2000 rpm");

  at_rpm(&sw, 1500)->min = 8 * UM; /* the drive flank opens there */
  assert_int_equal(gr_criterion_no_contact_loss(&sw, 1000 * RPM, 2000 * RPM, 10 * UM, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_true(fabs(r.value - 8 * UM) < 1e-18);
  assert_contains(r.detail, "= 8 um at 1500 rpm is 2 um below the backlash half-width l_b 10 um: the drive "
                            "flank opens at 1 of 11 points");
  assert_contains(r.detail, "1 point losing contact: 1500 rpm");

  /* without a recorded min the bound mean - peak_to_peak decides: 30 - 10 = 20 um >= 10 um */
  for (size_t i = 0; i < 11; ++i)
    pts[i].min = pts[i].max = NAN;
  assert_int_equal(gr_criterion_no_contact_loss(&sw, 1000 * RPM, 2000 * RPM, 10 * UM, &r, NULL), GR_OK);
  assert_true(r.passed);
  assert_true(fabs(r.value - 20 * UM) < 1e-18);
  assert_contains(r.detail, "11 points without a recorded min judged by the bound mean - peak_to_peak");
  /* ... and is conservative: 30 - 10 < 22 um fails although the true minimum could be higher */
  assert_int_equal(gr_criterion_no_contact_loss(&sw, 1000 * RPM, 2000 * RPM, 22 * UM, &r, NULL), GR_OK);
  assert_false(r.passed);

  gr_error_t err;
  gr_error_init(&err);
  snprintf(sw.probe, sizeof sw.probe, "pinion.x");
  assert_int_equal(gr_criterion_no_contact_loss(&sw, 1000 * RPM, 2000 * RPM, 10 * UM, &r, &err), GR_E_INPUT);
  assert_contains(err.text, "'pinion.x'");
}

static void test_max_dynamic_factor(void **state) {
  (void)state;
  gr_sweep_point_t pts[7];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 7, 2000, 1000, false, "mesh.dte", "m");
  sw.n_mesh_loads = 1;
  snprintf(sw.mesh_names[0], sizeof sw.mesh_names[0], "mesh");
  for (size_t i = 0; i < 7; ++i) {
    pts[i].n_mesh_loads = 1;
    pts[i].mesh_loads[0] = (gr_mesh_load_t){.static_force = 886.8, .kv = 1.02 + 0.07 * (double)i};
    pts[i].mesh_loads[0].max = pts[i].mesh_loads[0].kv * 886.8;
  }
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_max_dynamic_factor(&sw, 2000 * RPM, 8000 * RPM, 1.6, &r, NULL), GR_OK);
  assert_true(r.passed);
  assert_true(fabs(r.value - 1.44) < 1e-12 && r.limit_value == 1.6);
  assert_string_equal(r.measured, "1.44");
  assert_string_equal(r.limit, "<= 1.6");
  assert_contains(r.detail,
                  "largest K_v = peak / static mesh force 1.44 at 8000 rpm (mesh mesh: peak 1277 N, "
                  "static 886.8 N; limit 1.6) over 7 points in 2000-8000 rpm");

  /* Above the limit at 7000 and 8000 rpm; a failed point (NaN) is named, not judged. */
  assert_int_equal(gr_criterion_max_dynamic_factor(&sw, 2000 * RPM, 8000 * RPM, 1.35, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_contains(r.detail, "2 points above the limit: 7000 rpm, 8000 rpm");
  at_rpm(&sw, 8000)->status = GR_E_NUMERIC;
  at_rpm(&sw, 8000)->mesh_loads[0].kv = NAN;
  assert_int_equal(gr_criterion_max_dynamic_factor(&sw, 2000 * RPM, 8000 * RPM, 1.6, &r, NULL), GR_OK);
  assert_true(r.passed && fabs(r.value - 1.37) < 1e-12);
  assert_contains(r.detail, "1 point failed (not judged): 8000 rpm");
  /* The range narrows what is judged. */
  assert_int_equal(gr_criterion_max_dynamic_factor(&sw, 2000 * RPM, 4000 * RPM, 1.1, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_true(fabs(r.value - 1.16) < 1e-12);

  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_criterion_max_dynamic_factor(&sw, 2000 * RPM, 8000 * RPM, 0, &r, &err), GR_E_INPUT);
  sw.n_mesh_loads = 0;
  assert_int_equal(gr_criterion_max_dynamic_factor(&sw, 2000 * RPM, 8000 * RPM, 1.6, &r, &err), GR_E_INPUT);
  assert_contains(err.text, "no mesh");
}

static void test_bearing_clearance(void **state) {
  (void)state;
  gr_sweep_point_t pts[6];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 6, 1000, 100, false, "left.contact", "1");
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_bearing_clearance(&sw, 1000 * RPM, 1500 * RPM, &r, NULL), GR_OK);
  assert_true(r.passed);
  assert_true(r.value == 0);
  assert_contains(r.detail, "left.contact stays 0 (journal inside the clearance) at all 6 points in "
                            "1000-1500 rpm");
  gr_sweep_point_t *p = at_rpm(&sw, 1300);
  p->max = 1;
  p->mean = 0.35;
  p->peak_to_peak = 1;
  assert_int_equal(gr_criterion_bearing_clearance(&sw, 1000 * RPM, 1500 * RPM, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_true(fabs(r.value - 0.35) < 1e-15);
  assert_string_equal(r.measured, "35 % in contact");
  assert_contains(r.detail,
                  "reaches the bearing clearance at 1 of 6 points in 1000-1500 rpm; longest contact "
                  "35 % of the record at 1300 rpm; 1 point in contact: 1300 rpm");
  /* outside the range it is not judged */
  assert_int_equal(gr_criterion_bearing_clearance(&sw, 1000 * RPM, 1200 * RPM, &r, NULL), GR_OK);
  assert_true(r.passed);
}

static void test_long_lists_are_cut(void **state) {
  (void)state;
  gr_sweep_point_t pts[200];
  gr_sweep_t sw;
  make_sweep(&sw, pts, 200, 1000, 100, false, "mesh.dte", "m");
  for (size_t i = 0; i < 200; i += 2)
    pts[i].label = GR_STATE_CHAOTIC; /* 100 bands of one point */
  for (size_t i = 1; i < 200; i += 2)
    pts[i].label = GR_STATE_UNDETERMINED;
  gr_criterion_result_t r;
  assert_int_equal(gr_criterion_no_chaos(&sw, 950 * RPM, 20900 * RPM, 0, &r, NULL), GR_OK);
  assert_false(r.passed);
  assert_true(fabs(r.value - 100 * 100 * RPM) < 1e-6);
  assert_contains(r.detail, "100 bands");
  assert_contains(r.detail, "and 94 more");
  assert_contains(r.detail, "100 points undetermined: 1100 rpm, 1300 rpm");
  assert_true(strlen(r.detail) < sizeof r.detail);
}

/* max_unbalance_response on a response made by hand: 5 speeds 0..4000 rpm, two probes, the worst
 * probe and speed named, the range clipped to the response's speeds, one probe or all. */
static void test_max_unbalance_response(void **state) {
  (void)state;
  double speeds[5], peak[10];
  for (size_t s = 0; s < 5; ++s) {
    speeds[s] = 1000.0 * (double)s * RPM;
    peak[s * 2 + 0] = 1e-6 * (double)(s + 1); /* pinion.x: 1 .. 5 um */
    peak[s * 2 + 1] = s == 3 ? 40e-6 : 2e-6;  /* pinion.y: 40 um at 3000 rpm */
  }
  gr_unbalance_response_t r = {.n_speeds = 5, .speeds = speeds, .n_probes = 2, .peak = peak};
  const char *names[] = {"pinion.x", "pinion.y"}, *units[] = {"m", "m"};
  gr_criterion_result_t out;
  assert_int_equal(gr_criterion_max_unbalance_response(&r, names, units, 0, 0, INFINITY, 10e-6, &out, NULL),
                   GR_OK);
  assert_int_equal(out.kind, GR_CRITERION_MAX_UNBALANCE_RESPONSE);
  assert_true(out.passed);
  assert_true(fabs(out.value - 5e-6) < 1e-15);
  assert_string_equal(out.name, "max_unbalance_response pinion.x 0-4000 rpm");
  assert_contains(out.detail, "5 um at pinion.x, 4000 rpm (limit 10 um) over 5 speeds");
  assert_int_equal(gr_criterion_max_unbalance_response(&r, names, units, SIZE_MAX, 500 * RPM, 3500 * RPM,
                                                       10e-6, &out, NULL),
                   GR_OK);
  assert_false(out.passed);
  assert_true(fabs(out.value - 40e-6) < 1e-15);
  assert_string_equal(out.limit, "<= 10 um");
  assert_contains(out.name, "every probe 500-3500 rpm");
  assert_contains(out.detail, "40 um at pinion.y, 3000 rpm");
  assert_contains(out.detail, "over 3 speeds");
  assert_contains(out.detail, "above the limit at 1 speed between 3000 rpm and 3000 rpm");
  /* a range that holds no speed of the response, and bad input */
  assert_int_equal(
      gr_criterion_max_unbalance_response(&r, names, units, 1, 1200 * RPM, 1800 * RPM, 10e-6, &out, NULL),
      GR_OK);
  assert_string_equal(out.measured, "no value");
  assert_int_equal(gr_criterion_max_unbalance_response(&r, names, units, 2, 0, INFINITY, 1e-6, &out, NULL),
                   GR_E_INPUT);
  assert_int_equal(gr_criterion_max_unbalance_response(&r, names, units, 0, 0, INFINITY, NAN, &out, NULL),
                   GR_E_INPUT);
}

/* The API 617-style limit L_v = 25.4 um sqrt(12000 / N_mc), at most 25.4 um (peak-to-peak), against
 * the formula written out here: below 12000 rpm the cap holds, above it the root. */
static void test_api617_limit(void **state) {
  (void)state;
  const double rpm[] = {3000, 8000, 12000, 15000, 20000, 48000};
  for (size_t i = 0; i < sizeof rpm / sizeof rpm[0]; ++i) {
    const double want = rpm[i] <= 12000 ? 25.4e-6 : 25.4e-6 * sqrt(12000.0 / rpm[i]);
    const double got = gr_api617_limit_pp(rpm[i] * RPM);
    if (!(fabs(got - want) <= 1e-12 * want))
      fail_msg("N_mc %.0f rpm: L_v %.15g m, want %.15g m", rpm[i], got, want);
  }
  /* 48000 rpm: sqrt(1/4) = 1/2 exactly, 12.7 um; 8000 rpm (the quick review's range top): the cap */
  assert_true(fabs(gr_api617_limit_pp(48000 * RPM) - 12.7e-6) < 1e-15);
  assert_true(fabs(gr_api617_limit_pp(8000 * RPM) - 25.4e-6) < 1e-15);
  assert_true(25.4e-6 * sqrt(12000.0 / 8000) > 25.4e-6); /* the uncapped root would be 31.1 um */
  assert_true(isnan(gr_api617_limit_pp(0)) && isnan(gr_api617_limit_pp(-1)) &&
              isnan(gr_api617_limit_pp(NAN)));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_max_unbalance_response),
      cmocka_unit_test(test_api617_limit),
      cmocka_unit_test(test_partial_coverage_fails),
      cmocka_unit_test(test_no_chaos_band_inside),
      cmocka_unit_test(test_no_chaos_outside_range_and_undetermined),
      cmocka_unit_test(test_no_chaos_width_clipped),
      cmocka_unit_test(test_no_chaos_empty_range_and_bad_input),
      cmocka_unit_test(test_max_rms_at_the_limit),
      cmocka_unit_test(test_api684_formulas),
      cmocka_unit_test(test_zeta_interpolation),
      cmocka_unit_test(test_separation_margin_formula),
      cmocka_unit_test(test_separation_margin),
      cmocka_unit_test(test_separation_margin_without_criticals),
      cmocka_unit_test(test_no_contact_loss),
      cmocka_unit_test(test_max_dynamic_factor),
      cmocka_unit_test(test_bearing_clearance),
      cmocka_unit_test(test_long_lists_are_cut),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
