/* Campbell diagram of a gyroscopic rigid disk on springs, where every branch is known in closed
 * form: tilt  Id w^2 -/+ Ip W w - kt = 0  (forward rises, backward falls), axial and lateral
 * translation constant, torsion free (a rigid-body mode that must never be tracked). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fixture.h"
#include "gearrotor/modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559

static const double d_m = 10.0, d_id = 0.3, d_ip = 0.1, d_kt = 2.0e5, d_kz = 9.0e6, d_klat = 4.0e7;

static gr_model_t *disk(void) {
  gr_model_t *m = fx_model(1, 1);
  const double mass[6] = {d_m, d_m, d_m, d_id, d_id, d_ip};
  const double k[6] = {d_klat, d_klat, d_kz, d_kt, d_kt, 0.0};
  for (size_t d = 0; d < 6; d++) {
    FX(m->M, m, d, d) = mass[d];
    FX(m->K, m, d, d) = k[d];
  }
  FX(m->G, m, GR_DIR_RX, GR_DIR_RY) = d_ip;
  FX(m->G, m, GR_DIR_RY, GR_DIR_RX) = -d_ip;
  fx_add_mesh(m, 2.0);
  return m;
}

static double fw(double w) {
  double a = d_ip * w;
  return (a + sqrt(a * a + 4.0 * d_id * d_kt)) / (2.0 * d_id);
}
static double bw(double w) {
  double a = d_ip * w;
  return (-a + sqrt(a * a + 4.0 * d_id * d_kt)) / (2.0 * d_id);
}

enum { N_SPEEDS = 1001 };
static const double w_max = 1500.0;

static size_t find_track(const gr_campbell_t *c, double f_last) {
  for (size_t t = 0; t < c->n_tracks; t++)
    if (fabs(c->f_hz[t * c->n_speeds + c->n_speeds - 1] - f_last) < 1e-6 * f_last)
      return t;
  fail_msg("no track ends at %.9g Hz", f_last);
  return SIZE_MAX;
}

static const gr_critical_t *find_critical(const gr_campbell_t *c, size_t track, gr_excitation_kind kind) {
  const gr_critical_t *hit = NULL;
  for (size_t k = 0; k < c->n_critical; k++)
    if (c->critical[k].track == track && c->critical[k].kind == kind) {
      assert_null(hit); /* each of these branches meets each line once */
      hit = &c->critical[k];
    }
  assert_non_null(hit);
  return hit;
}

static void test_campbell_disk(void **state) {
  (void)state;
  gr_model_t *m = disk();
  double *speeds = malloc(N_SPEEDS * sizeof *speeds);
  for (size_t k = 0; k < N_SPEEDS; k++)
    speeds[k] = w_max * (double)k / (double)(N_SPEEDS - 1);
  gr_campbell_t c;
  gr_error_t err;
  gr_error_init(&err);
  /* the two lines the closed forms below are written for: 1X and the mesh order */
  const gr_excitation_t lines[2] = {{GR_EXCITATION_SHAFT, 0, 1, 1.0}, {GR_EXCITATION_MESH, 0, 1, 2.0}};
  assert_int_equal(gr_campbell(m, speeds, N_SPEEDS, 3, lines, 2, &c, &err), GR_OK);
  assert_int_equal(c.n_tracks, 3);
  assert_int_equal(c.n_speeds, N_SPEEDS);

  /* The forward branch starts below the axial mode (816 < 949 rad/s) and ends above it (1104):
   * ordering by frequency would swap the two tracks there, MAC tracking must not. */
  size_t tf = find_track(&c, fw(w_max) / TWO_PI), tb = find_track(&c, bw(w_max) / TWO_PI);
  size_t ta = find_track(&c, sqrt(d_kz / d_m) / TWO_PI);
  assert_true(tf != tb && tf != ta && tb != ta);
  for (size_t k = 0; k < N_SPEEDS; k++) {
    double w = speeds[k];
    assert_true(fabs(c.f_hz[tf * N_SPEEDS + k] - fw(w) / TWO_PI) < 1e-9 * fw(w));
    if (!(fabs(c.f_hz[tb * N_SPEEDS + k] - bw(w) / TWO_PI) < 1e-9 * bw(w)))
      fail_msg("k %zu: backward track %.12g Hz, want %.12g; forward track %.12g want %.12g", k,
               c.f_hz[tb * N_SPEEDS + k], bw(w) / TWO_PI, c.f_hz[tf * N_SPEEDS + k], fw(w) / TWO_PI);
    assert_true(fabs(c.f_hz[ta * N_SPEEDS + k] - sqrt(d_kz / d_m) / TWO_PI) < 1e-9 * sqrt(d_kz / d_m));
    assert_int_equal(c.kind[ta * N_SPEEDS + k], GR_KIND_AXIAL);
    assert_int_equal(c.kind[tf * N_SPEEDS + k], GR_KIND_LATERAL);
    /* at rest the degenerate pair is split into forward and backward orbits as well */
    assert_int_equal(c.whirl[tf * N_SPEEDS + k], GR_WHIRL_FORWARD);
    assert_int_equal(c.whirl[tb * N_SPEEDS + k], GR_WHIRL_BACKWARD);
    assert_int_equal(c.whirl[ta * N_SPEEDS + k], GR_WHIRL_NONE);
    assert_true(fabs(c.zeta[tf * N_SPEEDS + k]) < 1e-9);
    if (k > 0) {
      assert_true(c.f_hz[tf * N_SPEEDS + k] > c.f_hz[tf * N_SPEEDS + k - 1]);
      assert_true(c.f_hz[tb * N_SPEEDS + k] < c.f_hz[tb * N_SPEEDS + k - 1]);
    }
  }

  /* Critical speeds. Linear interpolation of g(W) = f(W) - order W / 2 pi between grid points
   * misplaces a root by about h^2 |g''| / (8 |g'|). On the forward branch at the 1X crossing
   * (W = 1000 rad/s): f'' = Ip^2 4 Id kt / (2 Id (Ip^2 W^2 + 4 Id kt)^1.5) / 2 pi = 5.1e-6 Hz s^2,
   * |g'| = (1 - 0.2) / 2 pi = 0.127, h = 1.5 rad/s, so the error is ~1e-5 rad/s; the backward and
   * mesh-order crossings are smaller still. 1e-4 rad/s (1e-7 relative) covers it; the axial branch
   * is constant, so its crossing is exact to rounding. */
  const double tol = 1e-4;
  /* 1X: (Id - Ip) W^2 = kt forward, (Id + Ip) W^2 = kt backward, W = w_axial */
  assert_true(fabs(find_critical(&c, tf, GR_EXCITATION_SHAFT)->speed - sqrt(d_kt / (d_id - d_ip))) < tol);
  assert_true(fabs(find_critical(&c, tb, GR_EXCITATION_SHAFT)->speed - sqrt(d_kt / (d_id + d_ip))) < tol);
  assert_true(fabs(find_critical(&c, ta, GR_EXCITATION_SHAFT)->speed - sqrt(d_kz / d_m)) < 1e-9);
  const gr_critical_t *cf = find_critical(&c, tf, GR_EXCITATION_SHAFT);
  assert_true(fabs(cf->f_hz - cf->speed / TWO_PI) < 1e-6);
  assert_true(cf->order == 1.0 && cf->source == 0);
  /* mesh order 2: w = 2 W in the branch equations */
  const gr_critical_t *mf = find_critical(&c, tf, GR_EXCITATION_MESH);
  assert_true(fabs(mf->speed - sqrt(d_kt / (4.0 * d_id - 2.0 * d_ip))) < tol);
  assert_true(mf->order == 2.0 && mf->source == 0);
  assert_true(
      fabs(find_critical(&c, tb, GR_EXCITATION_MESH)->speed - sqrt(d_kt / (4.0 * d_id + 2.0 * d_ip))) < tol);
  assert_true(fabs(find_critical(&c, ta, GR_EXCITATION_MESH)->speed - 0.5 * sqrt(d_kz / d_m)) < 1e-9);
  assert_int_equal(c.n_critical, 6);
  for (size_t k = 1; k < c.n_critical; k++)
    assert_true(c.critical[k].speed >= c.critical[k - 1].speed);

  gr_campbell_free(&c);
  free(speeds);
  fx_free(m);
}

/* An excitation line through a grid point exactly is one crossing, not two. */
static void test_campbell_exact_grid_crossing(void **state) {
  (void)state;
  gr_model_t *m = disk();
  free(m->meshes);
  m->meshes = NULL;
  m->n_meshes = 0;
  double wa = sqrt(d_kz / d_m);
  /* 1X meets the axial mode at W = wa; put a grid point there (f is computed, so the crossing
   * is exact only to rounding: either way there must be exactly one) */
  double speeds[5] = {0.5 * wa, 0.9 * wa, wa, 1.1 * wa, 1.3 * wa};
  gr_campbell_t c;
  const gr_excitation_t one_x = {GR_EXCITATION_SHAFT, 0, 1, 1.0};
  assert_int_equal(gr_campbell(m, speeds, 5, 3, &one_x, 1, &c, NULL), GR_OK);
  size_t ta = SIZE_MAX, hits = 0;
  for (size_t t = 0; t < c.n_tracks; t++)
    if (c.kind[t * 5] == GR_KIND_AXIAL)
      ta = t;
  assert_true(ta != SIZE_MAX);
  for (size_t k = 0; k < c.n_critical; k++)
    if (c.critical[k].track == ta) {
      hits++;
      assert_true(fabs(c.critical[k].speed - wa) < 1e-9 * wa);
    }
  assert_int_equal(hits, 1);
  gr_campbell_free(&c);
  fx_free(m);
}

/* Two modes that do not interact cross exactly on a grid speed: the disk with a torsional spring
 * whose constant mode (700 rad/s) the falling backward tilt branch meets at
 * W_c = (kt - Id w_t^2) / (Ip w_t). There the eigenvalues coincide to rounding and LAPACK returns
 * arbitrary mixtures of the two shapes (a "coupled" mode with a circular tilt and a twist); the
 * tracking must re-base them on the previous shapes, so each track keeps its identity through the
 * crossing, whatever the basis LAPACK picked. The same with the crossing 1e-9 off the grid. */
static const double t_wt = 700.0;

static gr_model_t *disk_torsion(void) {
  gr_model_t *m = disk();
  FX(m->K, m, GR_DIR_RZ, GR_DIR_RZ) = d_ip * t_wt * t_wt;
  return m;
}

static void check_torsion_crossing(double offset) {
  gr_model_t *m = disk_torsion();
  const double wc = (d_kt - d_id * t_wt * t_wt) / (d_ip * t_wt);
  enum { N = 1001, MID = 500 };
  double *speeds = malloc(N * sizeof *speeds);
  for (size_t k = 0; k < N; k++)
    speeds[k] = wc * (1.0 + offset) * (double)k / (double)MID;
  speeds[MID] = wc * (1.0 + offset);
  gr_campbell_t c;
  assert_int_equal(gr_campbell(m, speeds, N, 3, NULL, 0, &c, NULL), GR_OK);
  assert_int_equal(c.n_tracks, 3);
  /* at rest: torsion 700, the tilt pair 816.5 (backward first) */
  size_t tt = SIZE_MAX, tb = SIZE_MAX, tf = SIZE_MAX;
  for (size_t t = 0; t < c.n_tracks; t++) {
    if (c.kind[t * N] == GR_KIND_TORSIONAL)
      tt = t;
    else if (c.whirl[t * N] == GR_WHIRL_BACKWARD)
      tb = t;
    else if (c.whirl[t * N] == GR_WHIRL_FORWARD)
      tf = t;
  }
  assert_true(tt != SIZE_MAX && tb != SIZE_MAX && tf != SIZE_MAX);
  for (size_t k = 0; k < N; k++) {
    double w = speeds[k];
    /* within the cluster (|dW| <= 1e-6 relative) a shape may take its partner's eigenvalue: off by
     * at most the gap, GR_CLUSTER_TOL; everywhere else the branch exactly */
    double tol = fabs(w - wc) < 1e-5 * wc ? 1e-6 : 1e-9;
    if (!(fabs(c.f_hz[tt * N + k] - t_wt / TWO_PI) < tol * t_wt / TWO_PI))
      fail_msg("k %zu: torsional track %.12g Hz, want %.12g", k, c.f_hz[tt * N + k], t_wt / TWO_PI);
    if (!(fabs(c.f_hz[tb * N + k] - bw(w) / TWO_PI) < tol * bw(w) / TWO_PI))
      fail_msg("k %zu: backward track %.12g Hz, want %.12g", k, c.f_hz[tb * N + k], bw(w) / TWO_PI);
    assert_true(fabs(c.f_hz[tf * N + k] - fw(w) / TWO_PI) < 1e-9 * fw(w));
    if (c.kind[tt * N + k] != GR_KIND_TORSIONAL || c.whirl[tt * N + k] != GR_WHIRL_NONE)
      fail_msg("k %zu: torsional track is %s, %s", k, gr_mode_kind_name(c.kind[tt * N + k]),
               gr_whirl_name(c.whirl[tt * N + k]));
    if (c.kind[tb * N + k] != GR_KIND_LATERAL || c.whirl[tb * N + k] != GR_WHIRL_BACKWARD)
      fail_msg("k %zu: backward track is %s, %s", k, gr_mode_kind_name(c.kind[tb * N + k]),
               gr_whirl_name(c.whirl[tb * N + k]));
    assert_int_equal(c.kind[tf * N + k], GR_KIND_LATERAL);
    assert_int_equal(c.whirl[tf * N + k], GR_WHIRL_FORWARD);
  }
  /* the backward branch meets the torsional line: below it before W_c, above it after */
  assert_true(c.f_hz[tb * N + MID - 1] > c.f_hz[tt * N + MID - 1]);
  assert_true(c.f_hz[tb * N + MID + 1] < c.f_hz[tt * N + MID + 1]);
  gr_campbell_free(&c);
  free(speeds);
  fx_free(m);
}

static void test_campbell_uncoupled_crossing_on_grid(void **state) {
  (void)state;
  check_torsion_crossing(0.0);
  check_torsion_crossing(1e-9);
  check_torsion_crossing(-1e-9);
}

/* Only the crossing speed and its neighbours: a coarse grid gives the tracking no small steps to
 * lean on, and the result at the crossing must not depend on the basis LAPACK returns there. */
static void test_campbell_uncoupled_crossing_coarse(void **state) {
  (void)state;
  gr_model_t *m = disk_torsion();
  const double wc = (d_kt - d_id * t_wt * t_wt) / (d_ip * t_wt);
  double speeds[3] = {0.8 * wc, wc, 1.2 * wc};
  gr_campbell_t c;
  assert_int_equal(gr_campbell(m, speeds, 3, 3, NULL, 0, &c, NULL), GR_OK);
  size_t tt = SIZE_MAX;
  for (size_t t = 0; t < c.n_tracks; t++)
    if (c.kind[t * 3] == GR_KIND_TORSIONAL)
      tt = t;
  assert_true(tt != SIZE_MAX);
  for (size_t k = 0; k < 3; k++) {
    assert_int_equal(c.kind[tt * 3 + k], GR_KIND_TORSIONAL);
    assert_true(fabs(c.f_hz[tt * 3 + k] - t_wt / TWO_PI) < 1e-6 * t_wt / TWO_PI);
  }
  for (size_t t = 0; t < c.n_tracks; t++)
    if (t != tt)
      for (size_t k = 0; k < 3; k++)
        assert_int_equal(c.kind[t * 3 + k], GR_KIND_LATERAL);
  gr_campbell_free(&c);
  fx_free(m);
}

static void test_campbell_errors(void **state) {
  (void)state;
  gr_model_t *m = disk();
  gr_campbell_t c;
  gr_error_t err;
  double down[3] = {100.0, 50.0, 200.0};
  gr_error_init(&err);
  assert_int_equal(gr_campbell(m, down, 3, 2, NULL, 0, &c, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "ascending"));
  assert_null(c.f_hz);
  double same[2] = {100.0, 100.0};
  assert_int_equal(gr_campbell(m, same, 2, 2, NULL, 0, &c, NULL), GR_E_INPUT);
  assert_int_equal(gr_campbell(m, down, 0, 2, NULL, 0, &c, NULL), GR_E_INPUT);
  assert_int_equal(gr_campbell(m, down, 1, 0, NULL, 0, &c, NULL), GR_E_INPUT);
  /* more tracks than flexible modes: clamped (6 DOF, 1 rigid: 5 flexible) */
  double one[1] = {10.0};
  assert_int_equal(gr_campbell(m, one, 1, 50, NULL, 0, &c, NULL), GR_OK);
  assert_int_equal(c.n_tracks, 5);
  for (size_t t = 0; t < c.n_tracks; t++)
    assert_true(c.f_hz[t] > 0.0 && c.kind[t] != GR_KIND_RIGID);
  gr_campbell_free(&c);
  fx_free(m);
}

/* The default lines are 1X and 2X of the shaft and 1, 2, 3 times the mesh order; each meets each of the
 * disk's branches where the closed form says: forward tilt W^2 (Id k^2 - Ip k) = kt, backward
 * W^2 (Id k^2 + Ip k) = kt, axial k W = w_axial, for the line of order k. */
static void test_campbell_default_excitations(void **state) {
  (void)state;
  gr_model_t *m = disk();
  gr_excitation_t exc[GR_MAX_EXCITATIONS];
  const size_t n_exc = gr_excitations(m, exc, GR_MAX_EXCITATIONS);
  assert_int_equal(n_exc, 5);
  const double orders[5] = {1, 2, 2, 4, 6};
  const gr_excitation_kind kinds[5] = {GR_EXCITATION_SHAFT, GR_EXCITATION_SHAFT, GR_EXCITATION_MESH,
                                       GR_EXCITATION_MESH, GR_EXCITATION_MESH};
  const int harmonics[5] = {1, 2, 1, 2, 3};
  for (size_t e = 0; e < n_exc; e++) {
    assert_int_equal(exc[e].kind, kinds[e]);
    assert_int_equal(exc[e].harmonic, harmonics[e]);
    assert_true(exc[e].order == orders[e]);
  }
  char name[64];
  gr_excitation_name(&exc[1], NULL, name, sizeof name);
  assert_string_equal(name, "2X shaft 1");
  gr_excitation_name(&exc[0], NULL, name, sizeof name);
  assert_string_equal(name, "1X shaft 1");
  gr_excitation_name(&exc[2], NULL, name, sizeof name);
  assert_string_equal(name, "f_m");
  gr_excitation_name(&exc[4], NULL, name, sizeof name);
  assert_string_equal(name, "3 f_m");

  double *speeds = malloc(N_SPEEDS * sizeof *speeds);
  for (size_t k = 0; k < N_SPEEDS; k++)
    speeds[k] = w_max * (double)k / (double)(N_SPEEDS - 1);
  gr_campbell_t c;
  assert_int_equal(gr_campbell(m, speeds, N_SPEEDS, 3, NULL, 0, &c, NULL), GR_OK);
  assert_int_equal(c.n_excitations, 5);
  size_t tf = find_track(&c, fw(w_max) / TWO_PI), tb = find_track(&c, bw(w_max) / TWO_PI);
  size_t ta = find_track(&c, sqrt(d_kz / d_m) / TWO_PI);
  size_t found = 0;
  for (size_t e = 0; e < n_exc; e++) {
    /* the shaft's 2X and the mesh order 2 are the same line, counted once each */
    const double k = orders[e];
    const double want[3] = {sqrt(d_kt / (d_id * k * k - d_ip * k)), sqrt(d_kt / (d_id * k * k + d_ip * k)),
                            sqrt(d_kz / d_m) / k};
    const size_t track[3] = {tf, tb, ta};
    for (int b = 0; b < 3; b++) {
      if (want[b] > w_max)
        continue;
      size_t hits = 0;
      for (size_t i = 0; i < c.n_critical; i++)
        if (c.critical[i].excitation == e && c.critical[i].track == track[b]) {
          ++hits;
          assert_true(fabs(c.critical[i].speed - want[b]) < 1e-4);
          assert_int_equal(c.critical[i].harmonic, harmonics[e]);
          assert_true(c.critical[i].order == k);
        }
      assert_int_equal(hits, 1);
      ++found;
    }
  }
  assert_int_equal(c.n_critical, found);
  gr_campbell_free(&c);
  free(speeds);
  fx_free(m);
}

/* A chain of masses on springs with a gyroscopic-free spectrum spread over a decade: tracks numbered
 * at a grid speed take the numbers of the modes there; coverage adds tracks until every mode below the
 * need is followed. */
static gr_model_t *chain(size_t n_nodes) {
  gr_model_t *m = fx_model(n_nodes, 1);
  for (size_t i = 0; i < n_nodes; i++)
    for (size_t d = 0; d < 6; d++) {
      FX(m->M, m, 6 * i + d, 6 * i + d) = d < 3 ? 1.0 + 0.1 * (double)i : 0.01;
      fx_ground(m->K, m, 6 * i + d, 1e6 * (1.0 + (double)(6 * i + d)));
    }
  return m;
}

static void test_campbell_number_and_cover(void **state) {
  (void)state;
  gr_model_t *m = chain(4); /* 24 DOF, all flexible */
  double speeds[5] = {0, 100, 200, 300, 400};
  gr_modes_t modes;
  assert_int_equal(gr_modal_solve(m, 200.0, &modes, NULL), GR_OK);
  assert_int_equal(modes.n_modes, 24);
  char label[16];
  gr_mode_label(&modes.modes[0], label, sizeof label);
  assert_string_equal(label, "1");
  assert_ptr_equal(gr_modes_find(&modes, 3), &modes.modes[2]);
  assert_null(gr_modes_find(&modes, 25));
  /* a need between the 9th and 10th frequency */
  const double f_need = 0.5 * (modes.modes[8].f_hz + modes.modes[9].f_hz);
  gr_campbell_t c;
  gr_campbell_cover_t cov;
  assert_int_equal(gr_campbell_cover(m, speeds, 5, 3, f_need, NULL, 0, &c, &cov, NULL), GR_OK);
  assert_true(cov.covered);
  assert_int_equal(cov.requested, 3);
  assert_true(cov.tracked >= 10 && cov.tracked == c.n_tracks);
  assert_true(cov.f_top_hz >= f_need);
  assert_int_equal(cov.flexible, 24);
  assert_int_equal(gr_campbell_number(&c, &modes, NULL), GR_OK);
  for (size_t t = 0; t < c.n_tracks; t++) {
    assert_true(c.number[t] >= 1 && c.number[t] <= 24);
    assert_true(fabs(c.f_hz[t * 5 + 2] - gr_modes_find(&modes, c.number[t])->f_hz) <
                1e-9 * c.f_hz[t * 5 + 2]);
    for (size_t u = 0; u < t; u++)
      assert_true(c.number[t] != c.number[u]);
  }
  /* a floor above the need is kept */
  gr_campbell_free(&c);
  assert_int_equal(gr_campbell_cover(m, speeds, 5, 20, f_need, NULL, 0, &c, &cov, NULL), GR_OK);
  assert_int_equal(c.n_tracks, 20);
  gr_campbell_free(&c);
  /* a speed off the grid cannot number */
  modes.speed = 150.0;
  assert_int_equal(gr_campbell_cover(m, speeds, 5, 3, f_need, NULL, 0, &c, &cov, NULL), GR_OK);
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_campbell_number(&c, &modes, &err), GR_E_INPUT);
  gr_campbell_free(&c);
  gr_modes_free(&modes);
  fx_free(m);
}

/* The stability of a track: the log decrement 2 pi zeta / sqrt(1 - zeta^2) (e.g. Friswell et al. 2010,
 * section 2.3), its minimum and where, and the onset speed where zeta crosses 0, interpolated linearly
 * between the diagram's speeds; a track that starts unstable has its onset at the first speed, a stable
 * or neutral one (zeta 0, the eigensolver's round-off already zeroed) none. */
static void test_campbell_stability(void **state) {
  (void)state;
  double speeds[4] = {0, 100, 200, 300};
  double zeta[12] = {0.02,   0.01, 0.004, -0.002, /* crosses 0 between 200 and 300: at 200 + 100 * 4/6 */
                     -0.001, 0.01, 0.02,  0.03,   /* unstable at the first speed */
                     0.0,    0.0,  0.0,   0.0};   /* neutral */
  gr_campbell_t c = {.n_speeds = 4, .speeds = speeds, .n_tracks = 3, .zeta = zeta};
  assert_true(fabs(gr_log_decrement(0.1) - 2 * GR_PI * 0.1 / sqrt(0.99)) <= 1e-15);
  assert_true(gr_log_decrement(0.0) == 0.0);
  assert_true(gr_log_decrement(-0.05) < 0.0);
  assert_true(isinf(gr_log_decrement(1.0)));
  gr_track_stability_t t;
  gr_campbell_stability(&c, 0, &t);
  assert_true(fabs(t.onset - (200 + 100 * 0.004 / 0.006)) <= 1e-9);
  assert_true(t.min_at == 300);
  assert_true(fabs(t.min_log_dec - gr_log_decrement(-0.002)) <= 1e-15);
  gr_campbell_stability(&c, 1, &t);
  assert_true(t.onset == 0);
  assert_true(t.min_at == 0);
  gr_campbell_stability(&c, 2, &t);
  assert_true(isnan(t.onset));
  assert_true(t.min_log_dec == 0.0);
  gr_campbell_stability(&c, 3, &t); /* no such track */
  assert_true(isnan(t.onset) && isnan(t.min_log_dec));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_campbell_disk),
      cmocka_unit_test(test_campbell_exact_grid_crossing),
      cmocka_unit_test(test_campbell_uncoupled_crossing_on_grid),
      cmocka_unit_test(test_campbell_uncoupled_crossing_coarse),
      cmocka_unit_test(test_campbell_errors),
      cmocka_unit_test(test_campbell_default_excitations),
      cmocka_unit_test(test_campbell_number_and_cover),
      cmocka_unit_test(test_campbell_stability),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
