/* The no-impact band of a gear-backlash oscillator under load-torque ripple (issue 20; docs/validation.md
 * §2.6).
 *
 * Sources: R. J. Comparin and R. Singh, "Non-linear frequency response characteristics of an impact pair",
 * J. Sound Vib. 134(2) (1989) 259-290; A. Kahraman and R. Singh, "Non-linear dynamics of a spur gear pair",
 * J. Sound Vib. 142(1) (1990) 49-75. Their oscillator is m_e d'' + c d' + k f(d) = F_m + F_a cos(W t), f
 * the dead zone of half-width b. While the teeth stay in contact it is linear, so the response is the
 * linear one, d = b + F_m / k + X cos(W t - phi), X = (F_a / k) / sqrt((1 - r^2)^2 + (2 zeta r)^2),
 * r = W / w_n, w_n = sqrt(k / m_e). The teeth stay in contact exactly while X < F_m / k (their no-impact
 * regime, whose boundary those papers give); X = F_m / k has two roots r_lo < 1 < r_hi, and the teeth
 * separate between them.
 *
 * tests/data/backlash-oscillator.yaml reduces the machine to that oscillator: spur gears, constant mesh
 * stiffness, no transmission error, stiff short shafts, stiff bearings at the gears, no unbalance, no
 * gravity, no structural damping. The pair's coordinate d = r_b1 th1 - r_b2 th2 (each angle along its
 * shaft's spin) gives m_e = 1 / (r_b1^2 / I1 + r_b2^2 / I2), and the load ripple A on the wheel
 * F_a = m_e r_b2 A / I2 (the derivation is in docs/validation.md §2.6). Every reference value is computed
 * from the study's values, none from the code's results (one extra cross-check uses the model's mode).
 *
 * Tolerances (found in brackets):
 * - mesh mode against sqrt(k / m_e): 1e-3 relative (-2.0e-4). What separates the model from the
 *   oscillator is the bearings' compliance in series with the mesh: k / k_b = 2e-4 per gear, -2e-4 in
 *   frequency.
 * - no impact: separation fraction exactly 0, at r_lo x 0.90, 0.94, 0.98 and r_hi x 1.02, where the linear
 *   X is 0.64, 0.74, 0.90 and 0.84 times F_m / k; impact: > 0, at r_lo x 1.02 and r_hi x 0.98 (1.13 and
 *   1.21 times F_m / k).
 * - at the no-impact points, 0.5 % on X (the probe's half range) and on the mesh force's dynamic
 *   amplitude k X sqrt(1 + (2 zeta r)^2) (found 5.8e-4 to 1.5e-3), and 0.5 % of X on the Poincare sample
 *   (d, d' / W) against X (cos phi, sin phi), the phase (6.6e-4 to 1.8e-3). The sampled range misses at
 *   most 1 - cos(pi / 256) = 8e-5; the series compliance moves X by about 1e-3 next to the band. With
 *   the model's own mesh mode in place of sqrt(k / m_e), X must agree to 5e-4 (at most 8e-5): the time
 *   response and the modal analysis agree once the series compliance is in both.
 * - mean deflection b + F_m / k and mean force F_m = T / r_b1: 1e-6 relative (torque balance). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gearrotor/config.h"
#include "gearrotor/modal.h"
#include "gearrotor/sweep.h"

static const double RPM = 2 * GR_PI / 60;

/* The single-DOF oscillator the study reduces to, from the study's values. */
typedef struct {
  double I1, I2;   /* polar inertia of each rigid shaft with its gear, kg m^2 */
  double rb1, rb2; /* base radii, m */
  double me;       /* m_e = 1 / (rb1^2 / I1 + rb2^2 / I2), kg */
  double k, c;     /* mesh stiffness N/m and damping N s/m */
  double zeta;     /* c / (2 sqrt(k m_e)) */
  double wn;       /* sqrt(k / m_e), rad/s */
  double b;        /* backlash (half-width of the dead zone), m */
  double Fm, Fa;   /* mean mesh force T / rb1 and the ripple's force amplitude m_e rb2 A / I2, N */
  double ratio;    /* wheel speed / driver speed = z1 / z2 */
  double order;    /* of the ripple, in wheel speeds */
} sdof_t;

static void load(const char *file, gr_study_t *study, gr_model_t *model) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load(file, study, &err);
  if (st == GR_OK && model)
    st = gr_study_build_model(study, model, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

/* A shaft so stiff that it turns as one body with its gear (its torsion mode is at 89 kHz) adds its
 * whole polar inertia rho J L to the gear's. */
static double shaft_polar_inertia(const gr_system_t *sys, size_t s) {
  const gr_shaft_t *sh = &sys->shafts[s];
  double ip = 0;
  for (size_t i = 0; i < sh->n_segments; ++i) {
    const gr_segment_t *g = &sh->segments[i];
    const double rho = sys->materials[g->material].density;
    ip += rho * GR_PI * (pow(g->outer_diameter, 4) - pow(g->inner_diameter, 4)) / 32 * g->length;
  }
  return ip;
}

/* The reduction holds only for what the study file promises: a spur pair with constant stiffness, no
 * transmission error, one gear per shaft with the drive and the load at it, one load ripple, and no
 * other forcing or damping. Checked so that an edit of the file cannot silently void the reference. */
static sdof_t reduce(const gr_study_t *study) {
  const gr_system_t *sys = &study->system;
  assert_int_equal(sys->n_meshes, 1);
  assert_int_equal(sys->n_gears, 2);
  assert_int_equal(sys->n_disks, 0);
  assert_int_equal(sys->n_excitations, 0);
  const gr_mesh_t *m = &sys->meshes[0];
  const gr_gear_t *g1 = &sys->gears[m->gear1], *g2 = &sys->gears[m->gear2];
  assert_true(g1->helix_angle == 0 && g2->helix_angle == 0);
  assert_int_equal(m->stiffness_model, GR_MESH_STIFFNESS_FOURIER);
  assert_int_equal(m->n_harmonics, 0);
  assert_int_equal(m->n_te, 0);
  assert_true(m->te_mean == 0 && m->backlash > 0 && !m->damping_given);
  assert_true(g1->eccentricity == 0 && g2->eccentricity == 0);
  assert_true(sys->options.rayleigh_alpha == 0 && sys->options.rayleigh_beta == 0);
  assert_true(sys->options.gravity[0] == 0 && sys->options.gravity[1] == 0 && sys->options.gravity[2] == 0);
  assert_true(sys->drive.shaft == g1->shaft && sys->drive.position == g1->position);
  assert_true(sys->load.shaft == g2->shaft && sys->load.position == g2->position);
  assert_int_equal(sys->drive.n_harmonics, 0);
  assert_int_equal(sys->load.n_harmonics, 1);
  assert_false(sys->load.given); /* the load balances the drive through the ratio */
  const gr_harmonic_t *h = &sys->load.harmonics[0];
  assert_true(h->order > 0 && h->frequency == 0 && h->phase == 0);

  sdof_t o;
  o.I1 = g1->polar_inertia + shaft_polar_inertia(sys, g1->shaft);
  o.I2 = g2->polar_inertia + shaft_polar_inertia(sys, g2->shaft);
  o.rb1 = g1->base_radius;
  o.rb2 = g2->base_radius;
  o.me = 1 / (o.rb1 * o.rb1 / o.I1 + o.rb2 * o.rb2 / o.I2);
  o.k = m->stiffness;
  /* The mesh damper is c_m = 2 zeta_m sqrt(k0 m_e) with the gears' own inertias (docs/model.md,
   * "Damping"); against the whole shafts' m_e its ratio is 3e-4 lower. */
  const double me_gears = 1 / (o.rb1 * o.rb1 / g1->polar_inertia + o.rb2 * o.rb2 / g2->polar_inertia);
  o.c = 2 * m->damping_ratio * sqrt(o.k * me_gears);
  o.zeta = o.c / (2 * sqrt(o.k * o.me));
  o.wn = sqrt(o.k / o.me);
  o.b = m->backlash;
  o.Fm = sys->drive.torque / o.rb1;
  o.Fa = o.me * o.rb2 * h->amplitude / o.I2;
  o.ratio = (double)g1->teeth / g2->teeth;
  o.order = h->order;
  return o;
}

static double amplitude(const sdof_t *o, double r) {
  return (o->Fa / o->k) / sqrt(pow(1 - r * r, 2) + pow(2 * o->zeta * r, 2));
}

/* X(r) = F_m / k: with s = r^2, (1 - s)^2 + 4 zeta^2 s = (F_a / F_m)^2, a quadratic in s. */
static void band(const sdof_t *o, double *r_lo, double *r_hi) {
  const double q = pow(o->Fa / o->Fm, 2), p = 1 - 2 * o->zeta * o->zeta;
  const double disc = p * p - (1 - q);
  assert_true(disc > 0 && 1 - q > 0); /* a band, with no-impact motion on both sides */
  *r_lo = sqrt(p - sqrt(disc));
  *r_hi = sqrt(p + sqrt(disc));
}

/* The ripple turns at `order` wheel speeds, the wheel at `ratio` driver speeds. */
static double driver_speed(const sdof_t *o, double r) {
  return r * o->wn / (o->order * o->ratio);
}

static sdof_t load_oscillator(gr_study_t *study, gr_model_t *model) {
  load(GR_SOURCE_DIR "/tests/data/backlash-oscillator.yaml", study, model);
  const sdof_t o = reduce(study);
  double r_lo, r_hi;
  band(&o, &r_lo, &r_hi);
  print_message("m_e %.6f kg, w_n %.4f rad/s (%.4f Hz), zeta %.6f, F_m %.4f N (F_m/k %.5e m), F_a %.4f N\n",
                o.me, o.wn, o.wn / (2 * GR_PI), o.zeta, o.Fm, o.Fm / o.k, o.Fa);
  print_message("r_lo %.6f (driver %.2f rpm), r_hi %.6f (driver %.2f rpm)\n", r_lo,
                driver_speed(&o, r_lo) / RPM, r_hi, driver_speed(&o, r_hi) / RPM);
  return o;
}

/* The mode the mesh strains most (the largest share of its strain energy in the mesh springs). Solved
 * into *modes (the caller frees it); returns its index there. */
static size_t mesh_mode(const gr_study_t *study, const gr_model_t *model, gr_modes_t *modes, double *share) {
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_modal_solve(model, study->operating.speed, modes, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  size_t best = modes->n_modes;
  *share = 0;
  for (size_t i = 0; i < modes->n_modes; ++i) {
    if (modes->modes[i].rigid)
      continue;
    const double e = gr_mode_mesh_energy(model, modes, i);
    if (e > *share) {
      *share = e;
      best = i;
    }
  }
  assert_true(best < modes->n_modes);
  return best;
}

/* 1. The reduction holds: the mode the mesh strains is sqrt(k / m_e) and lies far below every other. */
static void test_mesh_mode(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  const sdof_t o = load_oscillator(&study, &model);
  gr_modes_t modes;
  double share;
  const size_t im = mesh_mode(&study, &model, &modes, &share);
  const gr_mode_t *m = &modes.modes[im];
  size_t n_rigid = 0;
  for (size_t i = 0; i < modes.n_modes; ++i)
    n_rigid += modes.modes[i].rigid;
  assert_int_equal(n_rigid, 1); /* the free drivetrain rotation */
  const double rel = m->wn_rad_s / o.wn - 1;
  print_message("mesh mode %zu: %.4f rad/s against sqrt(k/m_e) %.4f rad/s (%.2e), %.5f of its strain "
                "energy in the mesh, zeta %.5f against %.5f\n",
                m->number, m->wn_rad_s, o.wn, rel, share, m->zeta, o.zeta);
  assert_int_equal(m->number, 1);
  assert_int_equal(m->kind, GR_KIND_TORSIONAL);
  assert_true(fabs(rel) < 1e-3);
  assert_true(share > 0.999);
  /* Isolated: the next mode (a tilting mode) is more than 20 times higher. */
  const gr_mode_t *next = gr_modes_find(&modes, 2);
  assert_non_null(next);
  print_message("next mode: %.1f Hz (%s)\n", next->f_hz, gr_mode_kind_name(next->kind));
  assert_true(next->wn_rad_s > 20 * o.wn);
  gr_modes_free(&modes);
  gr_model_free(&model);
  gr_study_free(&study);
}

static void run_sweep(const gr_study_t *study, const gr_model_t *model, const double *speeds, size_t n,
                      gr_sweep_direction dir, size_t chunk, gr_sweep_t *out) {
  gr_sweep_request_t req = gr_sweep_request_default(study, speeds[0], speeds[n - 1], 1);
  req.values = speeds;
  req.n_values = n;
  req.direction = dir;
  req.chunk_size = chunk;
  /* Every transient integrated from where the point starts, so that what is measured is the motion the
   * start leads to, not an orbit found by shooting. */
  req.method = GR_SWEEP_METHOD_SIMULATE;
  req.jobs = 1;
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_sweep_run(study, model, NULL, &req, NULL, NULL, out, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  assert_int_equal(out->n_points, n);
  assert_string_equal(out->probe, "mesh.dte");
  for (size_t i = 0; i < n; ++i) {
    assert_int_equal(out->points[i].status, GR_OK);
    assert_int_equal(out->points[i].n_mesh_loads, 1);
  }
}

/* 2. A slow sweep up in speed: one chunk, each point continued from the previous one's final state, from
 * the static equilibrium at the first. No separation below the band
 * and above it, separation just inside both edges, and outside it the linear response.
 *
 * Why continued and not each point from rest: below r_lo the no-impact motion coexists with an impact
 * motion (test_jump_below_band), and a start from rest falls into the impact motion's basin from
 * r_lo (1 - 1.4 %) on (measured: none at 15200 rpm, 44 % apart at 15225 rpm), 0.6 % from the test's
 * point. A sweep up in steps of 4 % stays on the no-impact branch up to its end (checked to r_lo x 0.995
 * with 5 % steps); on the upper edge the branches join without a jump. */
static void test_band_edges(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  const sdof_t o = load_oscillator(&study, &model);
  double r_lo, r_hi;
  band(&o, &r_lo, &r_hi);
  enum { N = 6 };
  const double r[N] = {r_lo * 0.90, r_lo * 0.94, r_lo * 0.98, r_lo * 1.02, r_hi * 0.98, r_hi * 1.02};
  const bool impact[N] = {false, false, false, true, true, false};
  double speeds[N];
  for (int i = 0; i < N; ++i)
    speeds[i] = driver_speed(&o, r[i]);
  /* The model's own mesh mode, for the sharper check below. */
  gr_modes_t modes;
  double share;
  const size_t im = mesh_mode(&study, &model, &modes, &share);
  const double wn_model = modes.modes[im].wn_rad_s;
  gr_modes_free(&modes);
  gr_sweep_t sw;
  run_sweep(&study, &model, speeds, N, GR_SWEEP_UP, N, &sw);
  for (int i = 0; i < N; ++i) {
    const gr_sweep_point_t *p = &sw.points[i];
    const gr_mesh_load_t *l = &p->mesh_loads[0];
    const double X = amplitude(&o, r[i]);
    print_message("r %.5f (%.2f rpm): linear X %.4e m = %.4f F_m/k; apart %.4f, back flank %.4f, "
                  "dte %.6e m +- %.6e m, force %.4f N, dynamic RMS %.4f N, min %.3f N\n",
                  r[i], p->speed / RPM, X, X * o.k / o.Fm, l->separation_fraction, l->back_flank_fraction,
                  p->mean, p->peak_to_peak / 2, l->mean, l->rms_dynamic, l->min);
    assert_true(fabs(p->speed - speeds[i]) <= 1e-12 * speeds[i]);
    assert_true(fabs(l->static_force / o.Fm - 1) < 1e-6);
    if (impact[i]) {
      assert_true(X > o.Fm / o.k);
      assert_true(l->separation_fraction > 0);
      continue;
    }
    assert_true(X < o.Fm / o.k);
    assert_true(l->separation_fraction == 0);
    assert_true(l->back_flank_fraction == 0);
    /* The linear response: the mean deflection and force of the static load, the amplitudes of the
     * linear oscillator. */
    const double x_rel = (p->peak_to_peak / 2) / X - 1;
    const double f_dyn = sqrt(2) * l->rms_dynamic; /* whole periods of a sinusoid, sampled evenly */
    const double f_want = o.k * X * sqrt(1 + pow(2 * o.zeta * r[i], 2));
    const double f_rel = f_dyn / f_want - 1;
    /* What is left is the bearings' series compliance, which moves the mode by -2e-4: taking r against
     * the model's mode instead, the time response and the modal analysis agree to the sampling. */
    const double x_rel_model = (p->peak_to_peak / 2) / amplitude(&o, r[i] * o.wn / wn_model) - 1;
    print_message("  X: %.4e against %.4e (%.2e; %.2e against the model's mode); force amplitude %.4f N "
                  "against %.4f N (%.2e); means %.1e, %.1e\n",
                  p->peak_to_peak / 2, X, x_rel, x_rel_model, f_dyn, f_want, f_rel,
                  p->mean / (o.b + o.Fm / o.k) - 1, l->mean / o.Fm - 1);
    assert_true(fabs(p->mean / (o.b + o.Fm / o.k) - 1) < 1e-6);
    assert_true(fabs(l->mean / o.Fm - 1) < 1e-6);
    assert_true(fabs(x_rel) < 5e-3);
    assert_true(fabs(f_rel) < 5e-3);
    assert_true(fabs(x_rel_model) < 5e-4);
    /* The phase, which fixes the sign of F_a: the Poincare samples fall at whole forcing periods of
     * t, the time since the transient's start, where the ripple is at A cos 0, so d - b - F_m / k =
     * X cos(phi) and d' = W X sin(phi), phi = atan2(2 zeta r, 1 - r^2). A ripple pushing the other way
     * would give minus both. */
    const double *strobe, *rate, *waterfall;
    gr_error_t err;
    gr_error_init(&err);
    assert_int_equal(gr_sweep_point_samples(&sw, (size_t)i, &strobe, &rate, &waterfall, &err), GR_OK);
    assert_non_null(rate);
    assert_true(p->n_strobe >= 10);
    const double W = r[i] * o.wn, phi = atan2(2 * o.zeta * r[i], 1 - r[i] * r[i]);
    const double dy = strobe[p->n_strobe - 1] - (o.b + o.Fm / o.k) - X * cos(phi);
    const double dv = rate[p->n_strobe - 1] / W - X * sin(phi);
    const double z_rel = hypot(dy, dv) / X;
    print_message("  phase: %.3f deg (linear), section %.6e m, %.6e m/s: complex error %.2e\n",
                  phi * 180 / GR_PI, strobe[p->n_strobe - 1], rate[p->n_strobe - 1], z_rel);
    assert_true(z_rel < 5e-3);
  }
  gr_sweep_free(&sw);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* The jump: below r_lo the no-impact motion is not the only one. Continued downward from inside the band
 * (one chunk: the second point starts from the first's final state), the teeth still separate at
 * r_lo (1 - 2 %), where the start from rest of test_band_edges gives none. This is the multivalued
 * region on the low-frequency side of the softening dead-zone oscillator, the jump both papers describe;
 * its lower end has no closed form, so only its existence is checked. */
static void test_jump_below_band(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  const sdof_t o = load_oscillator(&study, &model);
  double r_lo, r_hi;
  band(&o, &r_lo, &r_hi);
  const double speeds[2] = {driver_speed(&o, r_lo * 0.98), driver_speed(&o, r_lo * 1.02)};
  gr_sweep_t sw;
  run_sweep(&study, &model, speeds, 2, GR_SWEEP_DOWN, 2, &sw);
  const gr_sweep_point_t *in = &sw.points[0], *below = &sw.points[1];
  assert_true(fabs(below->speed - speeds[0]) <= 1e-12 * speeds[0]);
  print_message("down: %.2f rpm apart %.4f, then %.2f rpm apart %.4f (min force %.3f N)\n", in->speed / RPM,
                in->mesh_loads[0].separation_fraction, below->speed / RPM,
                below->mesh_loads[0].separation_fraction, below->mesh_loads[0].min);
  assert_true(in->mesh_loads[0].separation_fraction > 0);
  assert_true(below->mesh_loads[0].separation_fraction > 0);
  gr_sweep_free(&sw);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* examples/backlash-oscillator.yaml is this machine with a report's analyses: the same oscillator to the
 * last bit, and the same solver and records. */
static void test_example_is_the_same_machine(void **state) {
  (void)state;
  gr_study_t a, b;
  load(GR_SOURCE_DIR "/tests/data/backlash-oscillator.yaml", &a, NULL);
  load(GR_SOURCE_DIR "/examples/backlash-oscillator.yaml", &b, NULL);
  const sdof_t oa = reduce(&a), ob = reduce(&b);
  assert_memory_equal(&oa, &ob, sizeof oa);
  assert_true(a.solver.kind == b.solver.kind && a.solver.step == b.solver.step);
  assert_true(a.simulate.transient_revs == b.simulate.transient_revs && a.simulate.revs == b.simulate.revs);
  for (size_t i = 0; i < a.system.n_bearings; ++i)
    assert_true(a.system.bearings[i].kxx == b.system.bearings[i].kxx &&
                a.system.bearings[i].ktilt == b.system.bearings[i].ktilt);
  gr_study_free(&a);
  gr_study_free(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mesh_mode),
      cmocka_unit_test(test_band_edges),
      cmocka_unit_test(test_jump_below_band),
      cmocka_unit_test(test_example_is_the_same_machine),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
