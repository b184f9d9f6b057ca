/* Spectrum: amplitude calibration per window, DC removal, peak interpolation, naming, harmonic grid. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gearrotor/analysis.h"

static void tone(double *x, size_t n, double fs, double a, double f, double ph, double dc) {
  for (size_t j = 0; j < n; ++j)
    x[j] = dc + a * sin(2 * GR_PI * f * (double)j / fs + ph);
}

static void add_tone(double *x, size_t n, double fs, double a, double f, double ph) {
  for (size_t j = 0; j < n; ++j)
    x[j] += a * sin(2 * GR_PI * f * (double)j / fs + ph);
}

/* Rectangular window, whole periods: the amplitude is exact, all power in one bin. */
static void test_rect_whole_periods(void **state) {
  (void)state;
  size_t n = 1024;
  double fs = 1024, *x = malloc(n * sizeof *x);
  tone(x, n, fs, 2.5, 37, 0.3, 0);
  gr_spectrum_plan_t *p;
  assert_int_equal(gr_spectrum_plan_create(n, GR_WINDOW_RECT, &p, NULL), GR_OK);
  gr_spectrum_t s = {0};
  assert_int_equal(gr_spectrum_compute(p, x, fs, false, &s, NULL), GR_OK);
  assert_int_equal(s.n_bins, 513);
  assert_true(fabs(s.df - 1.0) < 1e-15);
  assert_true(fabs(s.amp[37] - 2.5) < 1e-9);
  assert_true(s.amp[36] < 1e-9 && s.amp[38] < 1e-9);
  double tot = 0;
  for (size_t k = 0; k < s.n_bins; ++k)
    tot += s.power[k];
  assert_true(fabs(tot - 2.5 * 2.5 / 2) < 1e-9); /* Parseval: mean square */
  /* Plan reuse for a second series. */
  tone(x, n, fs, 0.75, 100, 1.0, 0);
  assert_int_equal(gr_spectrum_compute(p, x, fs, false, &s, NULL), GR_OK);
  assert_true(fabs(s.amp[100] - 0.75) < 1e-9);
  assert_true(s.amp[37] < 1e-9);
  gr_spectrum_free(&s);
  gr_spectrum_plan_destroy(p);
  free(x);
}

/* Hann and flat-top on bin read A exactly (coherent gain); flat-top off bin within 1e-3 raw. */
static void test_window_gain(void **state) {
  (void)state;
  size_t n = 2048;
  double fs = 2048, *x = malloc(n * sizeof *x);
  gr_window wins[2] = {GR_WINDOW_HANN, GR_WINDOW_FLATTOP};
  for (int w = 0; w < 2; ++w) {
    gr_spectrum_plan_t *p;
    assert_int_equal(gr_spectrum_plan_create(n, wins[w], &p, NULL), GR_OK);
    gr_spectrum_t s = {0};
    tone(x, n, fs, 1.7, 200, 0.1, 0);
    assert_int_equal(gr_spectrum_compute(p, x, fs, false, &s, NULL), GR_OK);
    assert_true(fabs(s.amp[200] - 1.7) < 1e-9);
    if (wins[w] == GR_WINDOW_FLATTOP) {
      for (double off = 0.1; off < 0.55; off += 0.1) {
        tone(x, n, fs, 1.7, 300 + off, 0.4, 0);
        assert_int_equal(gr_spectrum_compute(p, x, fs, false, &s, NULL), GR_OK);
        double mx = 0;
        for (size_t k = 290; k < 310; ++k)
          mx = fmax(mx, s.amp[k]);
        /* raw scalloping of this flat-top: <= 0.0097 dB (1.12e-3 at half a bin) */
        assert_true(fabs(mx - 1.7) / 1.7 < 1.2e-3);
        gr_peak_t *pk;
        size_t np;
        assert_int_equal(gr_spectrum_find_peaks(&s, NULL, &pk, &np, NULL), GR_OK);
        assert_true(np >= 1);
        printf("flat-top off-bin %.1f: raw %.2e, interpolated amp %.2e, freq %.2e bin\n", off,
               fabs(mx - 1.7) / 1.7, fabs(pk[0].amp - 1.7) / 1.7, fabs(pk[0].freq - (300 + off)));
        assert_true(fabs(pk[0].amp - 1.7) / 1.7 < 1e-4);
        assert_true(fabs(pk[0].freq - (300 + off)) < 0.01);
        free(pk);
      }
    }
    gr_spectrum_free(&s);
    gr_spectrum_plan_destroy(p);
  }
  free(x);
}

/* Hann peak interpolation: frequency < 0.05 bin and amplitude < 1 % for off-bin tones; two tones. */
static void test_hann_interpolation_two_tones(void **state) {
  (void)state;
  size_t n = 4096;
  double fs = 1000, df = fs / (double)n, *x = malloc(n * sizeof *x);
  gr_spectrum_plan_t *p;
  assert_int_equal(gr_spectrum_plan_create(n, GR_WINDOW_HANN, &p, NULL), GR_OK);
  gr_spectrum_t s = {0};
  for (int i = 0; i < 9; ++i) {
    double f1 = (100 + 0.1 * i) * df, f2 = (700.37 + 0.07 * i) * df;
    tone(x, n, fs, 1.0, f1, 0.2 * i, 0);
    add_tone(x, n, fs, 0.3, f2, 1.1);
    assert_int_equal(gr_spectrum_compute(p, x, fs, false, &s, NULL), GR_OK);
    gr_peak_t *pk;
    size_t np;
    gr_peak_options_t po;
    gr_peak_options_default(&po);
    po.rel_threshold = 0.05;
    assert_int_equal(gr_spectrum_find_peaks(&s, &po, &pk, &np, NULL), GR_OK);
    assert_int_equal(np, 2);
    assert_true(fabs(pk[0].freq - f1) / df < 0.05);
    assert_true(fabs(pk[1].freq - f2) / df < 0.05);
    assert_true(fabs(pk[0].amp - 1.0) < 0.01);
    assert_true(fabs(pk[1].amp - 0.3) < 0.01 * 0.3 + 2e-3);
    free(pk);
  }
  gr_spectrum_free(&s);
  gr_spectrum_plan_destroy(p);
  free(x);
}

/* Rectangular window off bin: the sinc-ratio interpolation recovers frequency and amplitude. */
static void test_rect_interpolation(void **state) {
  (void)state;
  size_t n = 8192;
  double fs = 8192, *x = malloc(n * sizeof *x);
  gr_spectrum_plan_t *p;
  assert_int_equal(gr_spectrum_plan_create(n, GR_WINDOW_RECT, &p, NULL), GR_OK);
  gr_spectrum_t s = {0};
  for (double off = -0.4; off < 0.45; off += 0.2) {
    tone(x, n, fs, 2.0, 1000 + off, 0.5, 0);
    assert_int_equal(gr_spectrum_compute(p, x, fs, false, &s, NULL), GR_OK);
    gr_peak_t *pk;
    size_t np;
    gr_peak_options_t po;
    gr_peak_options_default(&po);
    po.max_peaks = 1;
    assert_int_equal(gr_spectrum_find_peaks(&s, &po, &pk, &np, NULL), GR_OK);
    assert_int_equal(np, 1);
    assert_true(fabs(pk[0].freq - (1000 + off)) < 0.01);
    assert_true(fabs(pk[0].amp - 2.0) < 0.01 * 2.0);
    free(pk);
  }
  gr_spectrum_free(&s);
  gr_spectrum_plan_destroy(p);
  free(x);
}

static void test_dc_removal(void **state) {
  (void)state;
  size_t n = 1000;
  double fs = 1000, *x = malloc(n * sizeof *x);
  tone(x, n, fs, 1.0, 50, 0, 3.0);
  gr_spectrum_plan_t *p;
  assert_int_equal(gr_spectrum_plan_create(n, GR_WINDOW_RECT, &p, NULL), GR_OK);
  gr_spectrum_t s = {0};
  assert_int_equal(gr_spectrum_compute(p, x, fs, false, &s, NULL), GR_OK);
  assert_true(fabs(s.amp[0] - 3.0) < 1e-9);
  assert_true(fabs(s.amp[50] - 1.0) < 1e-9);
  assert_int_equal(gr_spectrum_compute(p, x, fs, true, &s, NULL), GR_OK);
  assert_true(s.amp[0] < 1e-12);
  assert_true(fabs(s.amp[50] - 1.0) < 1e-9);
  gr_spectrum_free(&s);
  gr_spectrum_plan_destroy(p);
  free(x);
}

static const gr_base_freq_t bases[] = {{"f_r1", 50}, {"f_r2", 40}, {"f_m", 2000}, {"f_vc", 189.5}};

static void test_naming(void **state) {
  (void)state;
  gr_naming_options_t o;
  gr_naming_options_default(&o);
  char name[GR_PEAK_NAME_MAX];
  double e;
  struct {
    double f;
    const char *want;
  } cases[] = {{2000, "f_m"},          {1950, "f_m - f_r1"},   {1000, "0.5 f_m"}, {4000, "2 f_m"},
               {2100, "f_m + 2 f_r1"}, {1960.2, "f_m - f_r2"}, {50.1, "f_r1"},    {189.5, "f_vc"},
               {379, "2 f_vc"},        {6000, "3 f_m"},        {3000, "1.5 f_m"}, {4080, "2 f_m + 2 f_r2"}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    assert_true(gr_name_frequency(cases[i].f, 0.5, bases, 4, &o, name, &e));
    assert_string_equal(name, cases[i].want);
  }
  assert_false(gr_name_frequency(1234.567, 0.5, bases, 4, &o, name, &e));
  assert_string_equal(name, "");
}

/* Peaks of a synthetic mesh signal named end to end through the spectrum. */
static void test_named_peaks(void **state) {
  (void)state;
  size_t n = 16000;
  double fs = 16000, *x = malloc(n * sizeof *x);
  tone(x, n, fs, 1.0, 2000, 0, 0);
  add_tone(x, n, fs, 0.2, 1950, 0.3);
  add_tone(x, n, fs, 0.1, 1000, 0.7);
  add_tone(x, n, fs, 0.05, 1234.5, 0.7);
  gr_spectrum_plan_t *p;
  assert_int_equal(gr_spectrum_plan_create(n, GR_WINDOW_HANN, &p, NULL), GR_OK);
  gr_spectrum_t s = {0};
  assert_int_equal(gr_spectrum_compute(p, x, fs, true, &s, NULL), GR_OK);
  gr_peak_t *pk;
  size_t np;
  assert_int_equal(gr_spectrum_find_peaks(&s, NULL, &pk, &np, NULL), GR_OK);
  assert_int_equal(np, 4);
  assert_int_equal(gr_spectrum_name_peaks(&s, pk, np, bases, 4, NULL, NULL), GR_OK);
  assert_string_equal(pk[0].name, "f_m");
  assert_string_equal(pk[1].name, "f_m - f_r1");
  assert_string_equal(pk[2].name, "0.5 f_m");
  assert_string_equal(pk[3].name, "");
  assert_true(fabs(pk[3].freq - 1234.5) < 0.05);
  free(pk);
  gr_spectrum_free(&s);
  gr_spectrum_plan_destroy(p);
  free(x);
}

static void test_power_on_grid(void **state) {
  (void)state;
  size_t n = 4000;
  double fs = 4000, *x = malloc(n * sizeof *x);
  /* Periodic: fundamental 20 Hz with harmonics; whole periods. */
  tone(x, n, fs, 1.0, 20, 0, 0.5);
  add_tone(x, n, fs, 0.5, 40, 0.3);
  add_tone(x, n, fs, 0.2, 100, 1.3);
  gr_spectrum_plan_t *p;
  assert_int_equal(gr_spectrum_plan_create(n, GR_WINDOW_HANN, &p, NULL), GR_OK);
  gr_spectrum_t s = {0};
  assert_int_equal(gr_spectrum_compute(p, x, fs, true, &s, NULL), GR_OK);
  assert_true(fabs(gr_spectrum_power_on_grid(&s, 20) - 1.0) < 1e-9);
  /* Incommensurate: equal tones at 20 Hz and 20 sqrt(2) Hz. */
  tone(x, n, fs, 1.0, 20, 0, 0);
  add_tone(x, n, fs, 1.0, 20 * sqrt(2.0), 0.3);
  assert_int_equal(gr_spectrum_compute(p, x, fs, true, &s, NULL), GR_OK);
  double fr = gr_spectrum_power_on_grid(&s, 20);
  assert_true(fr < 0.5 && fr > 0.4);
  gr_spectrum_free(&s);
  gr_spectrum_plan_destroy(p);
  free(x);
}

static void test_bad_input(void **state) {
  (void)state;
  gr_spectrum_plan_t *p = (gr_spectrum_plan_t *)1;
  gr_error_t e;
  gr_error_init(&e);
  assert_int_equal(gr_spectrum_plan_create(2, GR_WINDOW_HANN, &p, &e), GR_E_INPUT);
  assert_null(p);
  assert_true(strstr(e.text, "length 2") != NULL);
  gr_spectrum_plan_destroy(NULL);
  gr_spectrum_free(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rect_whole_periods),
      cmocka_unit_test(test_window_gain),
      cmocka_unit_test(test_hann_interpolation_two_tones),
      cmocka_unit_test(test_dc_removal),
      cmocka_unit_test(test_rect_interpolation),
      cmocka_unit_test(test_naming),
      cmocka_unit_test(test_named_peaks),
      cmocka_unit_test(test_power_on_grid),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
