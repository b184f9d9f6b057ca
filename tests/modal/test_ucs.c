/* Undamped critical-speed map (src/modal/ucs.c) against its two limits and invariants, on the rotor of
 * Friswell, Penny, Garvey and Lees, Dynamics of Rotating Machines (Cambridge 2010), Example 5.9.1
 * (examples/friswell-5.9.1.yaml: a 1.5 m, 50 mm steel shaft, six Timoshenko elements, two disks, a
 * bearing at each end, no gears).
 *
 * - Stiff bearings: the criticals tend to the rigid-support (pinned) frequencies of the shaft, the
 *   eigenvalues of K, M of one bending plane (y, theta_x of every node) with the bearings' y DOF removed
 *   (LAPACK dsygvd, independent of the map's zggev and of its bearing stiffness). Without gyroscopics
 *   (G removed) the synchronous problem is K phi = w^2 M phi. Friswell et al. 2010, section 3.5 and
 *   chapter 5 (supports of infinite stiffness: pinned ends); API 684 (2005) section 2.3.2 and fig. 2-5 (the
 *   UCS map's right-hand asymptote).
 * - Soft bearings: the lowest criticals tend to the rigid-body modes of the whole rotor on two springs,
 *   a 2-DOF system: translation y of the centre of mass and rotation theta about it, springs k at
 *   a_1 = -x_G and a_2 = L - x_G: K = k [[2, a_1 + a_2], [a_1 + a_2, a_1^2 + a_2^2]], M = diag(m, I_G),
 *   m and I_G by hand from the geometry (shaft: rho pi D^2 L / 4, I = m (L^2 / 12 + D^2 / 16) with the
 *   rotary inertia the Timoshenko model carries; disks: their m and Id from the model's system, parallel
 *   axes). For a uniform bar alone this is the textbook omega^2 = 2 k / m (bounce) and 6 k / m
 *   (rocking: I = m L^2 / 12, springs at +-L/2); here the disks make the two modes coupled. With
 *   gyroscopics, forward synchronous rocking has I_G - I_p (Friswell et al. 2010, section 3.5.2, eq.
 *   3.80: forward whirl at w = W sees Id - Ip), I_p of the disks and the shaft (m D^2 / 8).
 * - Monotonic: every critical is non-decreasing in k (a stiffer support cannot lower a Rayleigh quotient;
 *   with gyroscopics the synchronous roots of a definite pencil follow the same rule).
 * - Consistency: at the book's 1 MN/m, gr_modal_solve at each critical driver speed has a forward mode
 *   at that frequency (the 1X line's crossing of the Campbell diagram); the same on the geared seed
 *   system for 1X of both shafts.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "gearrotor/config.h"
#include "gearrotor/modal.h"
#include "gearrotor/study_spec.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846264338327950

static gr_model_t fris;
static gr_study_t fris_study;

static int setup(void **state) {
  (void)state;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_config_load(GR_SOURCE_DIR "/examples/friswell-5.9.1.yaml", &fris_study, &err) != GR_OK ||
      gr_study_build_model(&fris_study, &fris, &err) != GR_OK) {
    print_error("%s\n", err.text);
    return -1;
  }
  return 0;
}

static int teardown(void **state) {
  (void)state;
  gr_model_free(&fris);
  gr_study_free(&fris_study);
  return 0;
}

static void assert_rel(double got, double want, double tol, const char *what) {
  const double rel = fabs(got - want) / fabs(want);
  if (!(rel <= tol))
    fail_msg("%s: got %.12g, want %.12g (relative error %.3g > %.3g)", what, got, want, rel, tol);
}

static void ucs(const gr_model_t *m, const double *k, size_t n_k, size_t count, gr_ucs_t *u) {
  gr_error_t err;
  gr_error_init(&err);
  if (gr_ucs(m, k, n_k, count, 1.0, u, &err) != GR_OK)
    fail_msg("%s", err.text);
}

/* The pinned frequencies (rad/s, ascending) of one bending plane with the bearings' y removed. */
static size_t pinned(const gr_model_t *m, double *w, size_t cap) {
  const size_t n = m->n_dof;
  size_t *keep = calloc(n, sizeof *keep), r = 0;
  for (size_t i = 0; i < n; ++i) {
    if (m->dofs[i].dir != GR_DIR_Y && m->dofs[i].dir != GR_DIR_RX)
      continue;
    bool bearing = false;
    for (size_t b = 0; b < m->n_bearings; ++b)
      bearing |= i == m->bearings[b].dof_y;
    if (!bearing)
      keep[r++] = i;
  }
  double *K = calloc(r * r, sizeof *K), *M = calloc(r * r, sizeof *M), *e = calloc(r, sizeof *e);
  for (size_t j = 0; j < r; ++j)
    for (size_t i = 0; i < r; ++i) {
      K[i + r * j] = m->K[keep[i] + n * keep[j]];
      M[i + r * j] = m->M[keep[i] + n * keep[j]];
    }
  assert_int_equal(
      LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'N', 'L', (lapack_int)r, K, (lapack_int)r, M, (lapack_int)r, e), 0);
  size_t got = 0;
  for (size_t i = 0; i < r && got < cap; ++i)
    w[got++] = sqrt(e[i]);
  free(keep);
  free(K);
  free(M);
  free(e);
  return got;
}

/* At k = 1e12 N/m (1e6 times the shaft's lateral stiffness at a bearing, ~EI/l^3 = 4e6 N/m for l =
 * 0.25 m) the first three criticals without gyroscopics are the pinned frequencies to 1e-5: the error of
 * a spring k in place of a pin is of order k_shaft / k; measured below 1e-6. */
static void test_stiff_bearings_pinned(void **state) {
  (void)state;
  gr_model_t m = fris;
  m.G = NULL;
  double w[3];
  assert_int_equal(pinned(&m, w, 3), 3);
  const double k = 1e12;
  gr_ucs_t u;
  ucs(&m, &k, 1, 3, &u);
  for (size_t j = 0; j < 3; ++j) {
    char what[64];
    snprintf(what, sizeof what, "critical %zu at 1e12 N/m against pinned", j + 1);
    assert_rel(u.speed[j], w[j], 1e-5, what);
  }
  gr_ucs_free(&u);
}

/* The rigid rotor on two springs: m, I_G about the centre of mass and the springs' arms. */
typedef struct {
  double m, Ig, Ip, a1, a2;
} rigid_t;

static rigid_t rigid_rotor(void) {
  const gr_system_t *s = &fris_study.system;
  const gr_segment_t *seg = &s->shafts[0].segments[0];
  const double rho = s->materials[seg->material].density, D = seg->outer_diameter, L = seg->length;
  const double ms = rho * PI * D * D / 4 * L;
  double m = ms, mx = ms * L / 2;
  for (size_t d = 0; d < s->n_disks; ++d) {
    m += s->disks[d].mass;
    mx += s->disks[d].mass * s->disks[d].position;
  }
  const double xg = mx / m;
  double Ig = ms * (L * L / 12 + D * D / 16) + ms * (L / 2 - xg) * (L / 2 - xg);
  double Ip = ms * D * D / 8;
  for (size_t d = 0; d < s->n_disks; ++d) {
    const double a = s->disks[d].position - xg;
    Ig += s->disks[d].diametral_inertia + s->disks[d].mass * a * a;
    Ip += s->disks[d].polar_inertia;
  }
  return (rigid_t){
      .m = m, .Ig = Ig, .Ip = Ip, .a1 = s->bearings[0].position - xg, .a2 = s->bearings[1].position - xg};
}

/* Eigenvalues of K = k [[2, b], [b, c]] against diag(m, I): the roots of
 * m I w^4 - k (2 I + c m) w^2 + k^2 (2 c - b^2) = 0. */
static void rigid_w(const rigid_t *r, double k, double Ir, double w[2]) {
  const double b = r->a1 + r->a2, c = r->a1 * r->a1 + r->a2 * r->a2;
  const double A = r->m * Ir, B = -k * (2 * Ir + c * r->m), C = k * k * (2 * c - b * b);
  const double disc = sqrt(B * B - 4 * A * C);
  w[0] = sqrt((-B - disc) / (2 * A));
  w[1] = sqrt((-B + disc) / (2 * A));
}

/* At k = 1e3 N/m the two lowest criticals are the rigid modes (4.3 and 10.6 rad/s) to 1e-3: the
 * shaft's own flexibility lowers them by a fraction proportional to k (of order w_rigid^2 over the free-free
 * bending mode's w^2); measured 7.2e-4 and 2.3e-4 (2.4e-4 with gyroscopics), and 7.2e-5 and 2.3e-5 at
 * k = 1e2 N/m, tenfold less as a limit should. The hand formula is first checked on a bare uniform bar. */
static void test_soft_bearings_rigid_modes(void **state) {
  (void)state;
  /* the formulas on a bare uniform bar (m = 1, L = 1, I = 1/12, springs at -+1/2) */
  const rigid_t bar = {.m = 1.0, .Ig = 1.0 / 12, .a1 = -0.5, .a2 = 0.5};
  double wb[2];
  rigid_w(&bar, 1.0, bar.Ig, wb);
  assert_rel(wb[0] * wb[0], 2.0, 1e-14, "bar bounce 2k/m");
  assert_rel(wb[1] * wb[1], 6.0, 1e-14, "bar rocking 6k/m");

  const rigid_t r = rigid_rotor();
  const double k = 1e3;
  double w[2];
  gr_ucs_t u;
  /* without gyroscopics */
  gr_model_t m = fris;
  m.G = NULL;
  rigid_w(&r, k, r.Ig, w);
  ucs(&m, &k, 1, 3, &u);
  assert_rel(u.speed[0], w[0], 1e-3, "bounce-rocking 1 without gyroscopics");
  assert_rel(u.speed[1], w[1], 1e-3, "bounce-rocking 2 without gyroscopics");
  gr_ucs_free(&u);
  /* with gyroscopics: forward synchronous whirl sees I_G - I_p */
  rigid_w(&r, k, r.Ig - r.Ip, w);
  ucs(&fris, &k, 1, 3, &u);
  assert_rel(u.speed[0], w[0], 1e-3, "bounce-rocking 1 forward synchronous");
  assert_rel(u.speed[1], w[1], 1e-3, "bounce-rocking 2 forward synchronous");
  assert_int_equal(u.whirl[0], GR_WHIRL_FORWARD);
  assert_int_equal(u.whirl[1], GR_WHIRL_FORWARD);
  gr_ucs_free(&u);
}

/* 73 values from 1e3 to 1e12 N/m (8 a decade), four criticals, gyroscopics on: each non-decreasing to
 * 1e-9 relative (rounding of zggev is ~1e-12 here). */
static void test_monotonic(void **state) {
  (void)state;
  enum { NK = 73, NC = 4 };
  double k[NK];
  for (size_t i = 0; i < NK; ++i)
    k[i] = pow(10.0, 3.0 + 9.0 * (double)i / (NK - 1));
  gr_ucs_t u;
  ucs(&fris, k, NK, NC, &u);
  for (size_t j = 0; j < NC; ++j)
    for (size_t i = 0; i < NK; ++i) {
      const double s = u.speed[i * NC + j];
      if (!isfinite(s))
        fail_msg("critical %zu missing at k = %g N/m", j + 1, k[i]);
      if (i > 0 && !(s >= u.speed[(i - 1) * NC + j] * (1 - 1e-9)))
        fail_msg("critical %zu falls from %.9g to %.9g rad/s between k = %g and %g N/m", j + 1,
                 u.speed[(i - 1) * NC + j], s, k[i - 1], k[i]);
    }
  gr_ucs_free(&u);
}

/* At the book's 1 MN/m: at each critical driver speed W the modes of gr_modal_solve (undamped: the
 * study has no damping) include a forward one at w = W, to 1e-8 relative (two eigensolvers on the same
 * problem). The map also returns the model's own bearing stiffness. */
static void test_campbell_crossing(void **state) {
  (void)state;
  const double k = 1e6;
  gr_ucs_t u;
  ucs(&fris, &k, 1, 3, &u);
  assert_int_equal(u.n_bearings, 2);
  assert_rel(u.bearing_kxx[0], 1e6, 1e-15, "bearing kxx");
  assert_rel(u.bearing_kyy[1], 1e6, 1e-15, "bearing kyy");
  for (size_t j = 0; j < 3; ++j) {
    gr_error_t err;
    gr_error_init(&err);
    gr_modes_t modes;
    if (gr_modal_solve(&fris, u.speed[j], &modes, &err) != GR_OK)
      fail_msg("%s", err.text);
    double best = INFINITY;
    for (size_t q = 0; q < modes.n_modes; ++q)
      if (!modes.modes[q].rigid && modes.modes[q].whirl == GR_WHIRL_FORWARD)
        best = fmin(best, fabs(modes.modes[q].wn_rad_s - u.speed[j]) / u.speed[j]);
    if (!(best <= 1e-8))
      fail_msg("critical %zu at %.9g rad/s: nearest forward mode %.3g off", j + 1, u.speed[j], best);
    gr_modes_free(&modes);
  }
  gr_ucs_free(&u);
}

/* The geared seed system (50 mm elements), damping removed: for 1X of each shaft (r = 1 and z1/z2 = 0.8)
 * and the bearings as built (k = 0), gr_modal_solve at each critical driver speed W has a mode at w = r W,
 * to 1e-8: the driven shaft's order and the spin-ratio-scaled G enter as they should. The driver's first
 * critical is mode 1 near 8658 rpm, classified backward at every station but elliptical (the mesh makes
 * the rotor anisotropic): the speed where the unbalance response peaks (docs/forced-response.md), so the
 * map must not leave it out. */
static void test_seed_both_shafts(void **state) {
  (void)state;
  gr_study_t st;
  gr_model_t seed;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_config_load(GR_SOURCE_DIR "/examples/seed-baseline.yaml", &st, &err) != GR_OK)
    fail_msg("%s", err.text);
  for (size_t s = 0; s < st.system.n_shafts; ++s)
    st.system.shafts[s].element_length = 0.05;
  if (gr_study_build_model(&st, &seed, &err) != GR_OK)
    fail_msg("%s", err.text);
  gr_model_t m = seed;
  m.C = calloc(seed.n_dof * seed.n_dof, sizeof *m.C);
  assert_int_equal(m.n_shafts, 2);
  for (size_t s = 0; s < 2; ++s) {
    const double r = fabs(m.spin_ratio[s]), own = 0.0;
    gr_ucs_t u;
    if (gr_ucs(&m, &own, 1, 3, r, &u, &err) != GR_OK)
      fail_msg("%s", err.text);
    for (size_t j = 0; j < 3; ++j) {
      gr_modes_t modes;
      if (gr_modal_solve(&m, u.speed[j], &modes, &err) != GR_OK)
        fail_msg("%s", err.text);
      double best = INFINITY;
      for (size_t q = 0; q < modes.n_modes; ++q)
        if (!modes.modes[q].rigid)
          best = fmin(best, fabs(modes.modes[q].wn_rad_s - r * u.speed[j]) / (r * u.speed[j]));
      if (!(best <= 1e-8))
        fail_msg("shaft %zu critical %zu at %.9g rad/s: nearest mode %.3g off", s, j + 1, u.speed[j], best);
      if (s == 0 && j == 0) {
        const double rpm = u.speed[0] * 60 / (2 * GR_PI);
        print_message("driver 1X critical 1: %.1f rpm (%s whirl)\n", rpm, gr_whirl_name(u.whirl[0]));
        assert_true(fabs(rpm - 8658) <= 0.01 * 8658);
      }
      gr_modes_free(&modes);
    }
    gr_ucs_free(&u);
  }
  free(m.C);
  gr_model_free(&seed);
  gr_study_free(&st);
}

static void test_bad_input(void **state) {
  (void)state;
  gr_error_t err;
  gr_error_init(&err);
  gr_ucs_t u;
  const double bad[] = {-1.0};
  assert_int_equal(gr_ucs(&fris, bad, 1, 3, 1.0, &u, &err), GR_E_INPUT);
  const double k = 1e6;
  gr_error_init(&err);
  assert_int_equal(gr_ucs(&fris, &k, 1, 3, 0.0, &u, &err), GR_E_INPUT);
  gr_error_init(&err);
  assert_int_equal(gr_ucs(&fris, &k, 1, 0, 1.0, &u, &err), GR_E_INPUT);
  gr_ucs_free(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stiff_bearings_pinned),
      cmocka_unit_test(test_soft_bearings_rigid_modes),
      cmocka_unit_test(test_monotonic),
      cmocka_unit_test(test_campbell_crossing),
      cmocka_unit_test(test_seed_both_shafts),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
