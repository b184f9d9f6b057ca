/* Event location of the fixed-step RK4 (gr_ode2_t guards): the order it restores on a dead-zone
 * oscillator, the bit-identity of the plain path, and the gear model with teeth separating. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gearrotor/config.h"
#include "gearrotor/simulate.h"
#include "gearrotor/solve.h"

/* x'' = -k dz(x), dz the backlash law: x - l above l, x + l below -l, 0 in the gap. From x = 0,
 * v = v0 > 0 the motion is exact in pieces: free flight across the gap at +-v0 (which RK4
 * integrates exactly), half a sine of frequency w = sqrt(k) in each contact, period
 * 4 l / v0 + 2 pi / w. The only error left with events located is RK4's own in the contacts. */
typedef struct {
  double k, l, v0;
} deadzone_t;

/* The coarse mesh (100 mm elements, 60 DOF, RK4 at 5e-6 s) the tests on examples/paper-speed-sweep.yaml
 * were written for; the example itself runs the fine model (25 mm). */
static void coarse_mesh(gr_study_t *study) {
  for (size_t s = 0; s < study->system.n_shafts; ++s)
    study->system.shafts[s].element_length = 0.1;
  study->solver.step = 5e-6;
}

static double dead_zone(double x, double l) {
  return x > l ? x - l : (x < -l ? x + l : 0.0);
}

static void dz_force(void *ctx, double t, const double *x, const double *v, double *out) {
  (void)t, (void)v;
  const deadzone_t *p = ctx;
  out[0] = -p->k * dead_zone(x[0], p->l);
}

static void dz_guard(void *ctx, double t, const double *x, const double *v, double *g) {
  (void)t, (void)v;
  const deadzone_t *p = ctx;
  g[0] = x[0] - p->l;
  g[1] = x[0] + p->l;
}

/* A guard that never changes sign: every trial step is accepted as it is. */
static void never_guard(void *ctx, double t, const double *x, const double *v, double *g) {
  (void)ctx, (void)t, (void)x, (void)v;
  g[0] = 1.0;
}

static void dz_exact(const deadzone_t *p, double t, double *x, double *v) {
  const double w = sqrt(p->k), gap = p->l / p->v0, hit = GR_PI / w;
  const double period = 4 * gap + 2 * hit;
  double s = fmod(t, period);
  if (s < gap) {
    *x = p->v0 * s, *v = p->v0;
    return;
  }
  s -= gap;
  if (s < hit) {
    *x = p->l + p->v0 / w * sin(w * s), *v = p->v0 * cos(w * s);
    return;
  }
  s -= hit;
  if (s < 2 * gap) {
    *x = p->l - p->v0 * s, *v = -p->v0;
    return;
  }
  s -= 2 * gap;
  if (s < hit) {
    *x = -p->l - p->v0 / w * sin(w * s), *v = -p->v0 * cos(w * s);
    return;
  }
  s -= hit;
  *x = -p->l + p->v0 * s, *v = p->v0;
}

static const deadzone_t DZ = {.k = 100.0, .l = 0.5, .v0 = 1.0};
static const double T_END = 10.0; /* 3.8 periods: 15 switches */
enum { N_PHASES = 16 };

/* Error at T_END (displacement and velocity / w, the larger) of RK4 with N steps from the exact
 * state at time tau of the motion. */
static double dz_error(long N, double tau, bool events, long *splits) {
  static const double M = 1.0, K = 0.0, C = 0.0;
  gr_ode2_t o = {.n = 1, .M = &M, .C = &C, .K = &K, .force = dz_force, .ctx = (void *)&DZ};
  o.n_guards = 2;
  o.guard = dz_guard;
  gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_RK4);
  opt.step = T_END / (double)N;
  opt.no_events = !events;
  double x, v, xe, ve;
  dz_exact(&DZ, tau, &x, &v);
  gr_solve_stats_t st;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_integrate(&o, &opt, 0.0, &x, &v, &T_END, 1, NULL, NULL, &st, &err), GR_OK);
  assert_int_equal(st.steps, N); /* the grid is the plain one with or without splits */
  if (splits)
    *splits = st.event_splits;
  dz_exact(&DZ, tau + T_END, &xe, &ve);
  return fmax(fabs(x - xe), fabs(v - ve) / sqrt(DZ.k));
}

/* Steps N0, 2 N0, 4 N0, 8 N0 (h w = 0.2 .. 0.025), each the mean error over N_PHASES starting
 * phases of the motion. Without events each of the 15 switches leaves a local velocity error
 * k v0 h^2 E(theta) (RK4's quadrature of f is Simpson's rule, here over a kink of f in time:
 * E(theta) = (theta - 3 theta^2) / 6 for a kink at theta h, theta < 1/2, mirrored above), so the
 * global error is O(h^2). But E has zero mean over theta (and zeros at 0, 1/3, 2/3), so one run's
 * error depends on where the grid happens to cut each switch: single starts measured orders from
 * 0.1 to 5.8 for one halving. The mean over starting phases shows the O(h^2) (measured 2.47, 2.10,
 * 2.05 for the three halvings). With events the error is RK4's own in the contacts: its phase error
 * (h^4) and amplitude error (h^5, which the gap flight turns into phase), measured 4.78, 4.67,
 * 4.52. */
static void test_deadzone_order(void **state) {
  (void)state;
  enum { NH = 4 };
  const long N0 = 500;
  const double period = 4 * DZ.l / DZ.v0 + 2 * GR_PI / sqrt(DZ.k);
  double e_ev[NH] = {0}, e_pl[NH] = {0};
  for (int i = 0; i < NH; ++i) {
    long splits_min = 1000000, splits_max = 0;
    for (int j = 0; j < N_PHASES; ++j) {
      /* Over half a period: the other half mirrors it (x -> -x), with the same errors. */
      const double tau = 0.5 * period * (double)j / N_PHASES;
      long splits = 0;
      e_ev[i] += dz_error(N0 << i, tau, true, &splits) / N_PHASES;
      e_pl[i] += dz_error(N0 << i, tau, false, NULL) / N_PHASES;
      splits_min = splits < splits_min ? splits : splits_min;
      splits_max = splits > splits_max ? splits : splits_max;
    }
    print_message("h = %.5f: mean error with events %.3e (%ld..%ld splits), plain %.3e\n",
                  T_END / (double)(N0 << i), e_ev[i], splits_min, splits_max, e_pl[i]);
    /* Every switch located once: 14 to 16 in [tau, tau + T_END], 4 a period. */
    assert_true(splits_min >= 14 && splits_max <= 16);
  }
  const double p_ev = log2(e_ev[0] / e_ev[NH - 1]) / (NH - 1), p_pl = log2(e_pl[0] / e_pl[NH - 1]) / (NH - 1);
  print_message("observed order over h = %.3f .. %.4f: with events %.2f, plain %.2f\n", T_END / (double)N0,
                T_END / (double)(N0 << (NH - 1)), p_ev, p_pl);
  for (int i = 0; i + 1 < NH; ++i)
    print_message("  halving %d: with events %.2f, plain %.2f\n", i, log2(e_ev[i] / e_ev[i + 1]),
                  log2(e_pl[i] / e_pl[i + 1]));
  assert_true(p_ev > 3.0);
  assert_true(p_pl < 2.5);
  for (int i = 0; i < NH; ++i)
    assert_true(e_ev[i] * 10 < e_pl[i]);
}

/* The plain path is the old one bit for bit: no guards, a guard count of 0, guards switched off by
 * no_events, and guards that never change sign (each trial step is the plain step) all give the
 * same final state to the last bit. */
static void test_plain_bit_identical(void **state) {
  (void)state;
  static const double M = 1.0, K = 3.0, C = 0.05;
  const double t_out[3] = {1.0, 2.5, 7.0};
  double xs[5], vs[5];
  for (int variant = 0; variant < 5; ++variant) {
    gr_ode2_t o = {.n = 1, .M = &M, .C = &C, .K = &K, .force = dz_force, .ctx = (void *)&DZ};
    gr_solver_options_t opt = gr_solver_options_default(GR_SOLVER_RK4);
    opt.step = 0.013;
    if (variant == 1)
      o.guard = dz_guard; /* n_guards 0: none */
    if (variant == 2) {
      o.guard = dz_guard, o.n_guards = 2;
      opt.no_events = true;
    }
    if (variant == 3)
      o.guard = never_guard, o.n_guards = 1;
    double x = 0.0, v = 2.0;
    if (variant == 4) { /* reference for the contact check below: the same with events */
      o.guard = dz_guard, o.n_guards = 2;
    }
    gr_solve_stats_t st;
    gr_error_t err;
    gr_error_init(&err);
    assert_int_equal(gr_integrate(&o, &opt, 0.0, &x, &v, t_out, 3, NULL, NULL, &st, &err), GR_OK);
    xs[variant] = x, vs[variant] = v;
    if (variant == 4)
      assert_true(st.event_splits > 0);
    else
      assert_int_equal(st.event_splits, 0);
  }
  for (int variant = 1; variant < 4; ++variant) {
    assert_memory_equal(&xs[variant], &xs[0], sizeof xs[0]);
    assert_memory_equal(&vs[variant], &vs[0], sizeof vs[0]);
  }
  /* And the located run does differ (the state does reach the contacts). */
  assert_true(xs[4] != xs[0]);
}

static const double RPM = 2 * GR_PI / 60;

enum { N_SAMPLES = 641 }; /* 10 revolutions at 64 a revolution, both ends */

/* One run: the DTE RMS, the DTE record (N_SAMPLES) and the solver statistics. */
static void sim_dte(const gr_study_t *study, const gr_model_t *model, double h, bool events, double *rms,
                    double *series, gr_solve_stats_t *stats) {
  gr_simulate_request_t req =
      gr_simulate_request_default(study->operating.speed, &study->solver, &study->simulate);
  req.speed = 6000 * RPM;
  req.transient_revs = 10;
  req.revs = 10;
  req.samples_per_rev = 64;
  req.solver.step = h;
  req.solver.no_events = !events;
  gr_simulation_t sim;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_simulate(&study->system, model, &req, &sim, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
  size_t dte = sim.n_probes, contact = sim.n_probes;
  for (size_t p = 0; p < sim.n_probes; ++p) {
    if (!strcmp(sim.probes[p].name, "mesh.dte"))
      dte = p;
    if (!strcmp(sim.probes[p].name, "mesh.contact"))
      contact = p;
  }
  assert_true(dte < sim.n_probes && contact < sim.n_probes);
  size_t separated = 0;
  assert_int_equal(sim.n_samples, N_SAMPLES);
  for (size_t k = 0; k < sim.n_samples; ++k) {
    separated += sim.values[k * sim.n_probes + contact] != 1.0;
    series[k] = sim.values[k * sim.n_probes + dte];
  }
  *rms = gr_simulation_rms(&sim, dte);
  *stats = sim.stats;
  print_message("h = %.3g s, events %s: DTE RMS %.6e m, %ld steps, %ld splits, %zu of %zu samples out of "
                "drive-flank contact, %.2f s wall\n",
                h, events ? "on " : "off", *rms, sim.stats.steps, sim.stats.event_splits, separated,
                sim.n_samples, sim.wall_seconds);
  gr_simulation_free(&sim);
}

/* The paper's model with 10 um of first-harmonic transmission error at 6000 rpm (the teeth lose
 * contact every mesh cycle there, docs/paper-table3.md): located switches, and a DTE RMS at the
 * model's 5e-6 s step closer to a 4x finer run than the plain steps give. */
static void test_gear_model_separation(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", &study, &err), GR_OK);
  coarse_mesh(&study);
  assert_false(study.solver.no_events); /* solver.events defaults to true */
  study.system.meshes[0].n_te = 1;
  study.system.meshes[0].te_cos[0] = 10e-6;
  study.system.meshes[0].te_sin[0] = 0;
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  double r_ev, r_pl, r_ref, r_ref_pl;
  static double d_ev[N_SAMPLES], d_pl[N_SAMPLES], d_ref[N_SAMPLES], d_ref_pl[N_SAMPLES];
  gr_solve_stats_t s_ev, s_pl, s_ref, s_ref_pl;
  sim_dte(&study, &model, 5e-6, true, &r_ev, d_ev, &s_ev);
  sim_dte(&study, &model, 5e-6, false, &r_pl, d_pl, &s_pl);
  sim_dte(&study, &model, 1.25e-6, true, &r_ref, d_ref, &s_ref);
  sim_dte(&study, &model, 1.25e-6, false, &r_ref_pl, d_ref_pl, &s_ref_pl);
  /* The record itself, sample by sample: a sharper measure than its RMS. */
  double e_ev = 0, e_pl = 0;
  for (size_t k = 0; k < N_SAMPLES; ++k) {
    e_ev = fmax(e_ev, fabs(d_ev[k] - d_ref[k]));
    e_pl = fmax(e_pl, fabs(d_pl[k] - d_ref[k]));
  }
  print_message("DTE record at 5e-6 s, largest deviation from the 1.25e-6 s run with events: events %.3e m, "
                "plain %.3e m (DTE RMS %.3e m)\n",
                e_ev, e_pl, r_ref);
  print_message("DTE RMS at 5e-6 s, relative to the 1.25e-6 s run with events: events %.3e, plain %.3e; "
                "to the plain 1.25e-6 s run: events %.3e, plain %.3e\n",
                fabs(r_ev - r_ref) / r_ref, fabs(r_pl - r_ref) / r_ref, fabs(r_ev - r_ref_pl) / r_ref_pl,
                fabs(r_pl - r_ref_pl) / r_ref_pl);
  assert_true(s_ev.event_splits > 0);
  assert_int_equal(s_pl.event_splits, 0);
  assert_int_equal(s_ev.steps, s_pl.steps);
  /* The same switches at both steps (measured 1605 and 1607: the teeth leave and meet again once a
   * mesh cycle, 800 cycles): each is located once, not found again by the rest of its step. */
  assert_true(labs(s_ev.event_splits - s_ref.event_splits) <= s_ref.event_splits / 50);
  /* Measured: the 5e-6 s run with events is 4.3e-6 (relative) from the fine run with events and
   * 1.9e-6 from the fine plain one; the plain 5e-6 s run is 3.6e-5 and 3.8e-5 from them. The DTE RMS
   * is a forgiving measure (all four agree to 4e-5); the inequality is what holds with margin. */
  assert_true(fabs(r_ev - r_ref) < fabs(r_pl - r_ref));
  assert_true(fabs(r_ev - r_ref_pl) < fabs(r_pl - r_ref_pl));
  /* Sample by sample (measured 2.1e-10 m against 4.3e-8 m): the plain steps lose about h^2 at
   * each of the 1600 switches, the located ones RK4's own h^4. */
  assert_true(20 * e_ev < e_pl);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* gr_transient_stop_t: the check sees every period of the transient and can end it at a whole period. */
typedef struct {
  size_t calls, stop_at; /* stop_at: the period (0 first) where the check says settled; SIZE_MAX never */
  double last_dte, last_lo, last_hi;
} stop_probe_t;

static bool stop_check(void *user, size_t period, const double *values, const double *lo, const double *hi) {
  stop_probe_t *p = user;
  assert_int_equal(period, p->calls);
  ++p->calls;
  p->last_dte = values[0];
  p->last_lo = lo[0];
  p->last_hi = hi[0];
  assert_true(lo[0] <= values[0] && values[0] <= hi[0]);
  return period == p->stop_at;
}

static void run_stopped(const gr_study_t *study, const gr_model_t *model, double transient, size_t stop_at,
                        stop_probe_t *probe, gr_simulation_t *sim) {
  gr_simulate_request_t req =
      gr_simulate_request_default(study->operating.speed, &study->solver, &study->simulate);
  req.speed = 6000 * RPM;
  req.transient_revs = transient;
  req.revs = 2;
  req.samples_per_rev = 64;
  gr_probe_t dte;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_probe_lookup(&study->system, model, "mesh.dte", &dte, &err), GR_OK);
  req.probes = &dte;
  req.n_probes = 1;
  *probe = (stop_probe_t){.stop_at = stop_at};
  const gr_transient_stop_t stop = {.period_revs = 1, .check = stop_check, .user = probe};
  req.transient_stop = &stop;
  assert_int_equal(gr_simulate(&study->system, model, &req, sim, &err), GR_OK);
}

static void test_transient_stop(void **state) {
  (void)state;
  gr_study_t study;
  gr_model_t model;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", &study, &err), GR_OK);
  coarse_mesh(&study);
  assert_int_equal(gr_study_build_model(&study, &model, &err), GR_OK);
  const double t_rev = 2 * GR_PI / (6000 * RPM);
  stop_probe_t a, b;
  gr_simulation_t sa, sb;
  /* Ended by the check after its third period: the record starts 3 revolutions in. */
  run_stopped(&study, &model, 6, 2, &a, &sa);
  assert_int_equal(a.calls, 3);
  assert_true(sa.transient_revs == 3.0);
  assert_true(fabs(sa.t[0] - 3 * t_rev) < 1e-12 * t_rev);
  assert_int_equal(sa.n_samples, 2 * 64 + 1);
  /* The check's sample is the state the record starts from. */
  assert_true(sa.values[0] == a.last_dte);
  /* A transient of 3 whose check never ends it: every period checked, the same steps, the same record. */
  run_stopped(&study, &model, 3, SIZE_MAX, &b, &sb);
  assert_int_equal(b.calls, 3);
  assert_true(sb.transient_revs == 3.0);
  assert_memory_equal(sa.values, sb.values, sa.n_samples * sizeof *sa.values);
  assert_memory_equal(sa.x_final, sb.x_final, sa.n_dof * sizeof *sa.x_final);
  assert_true(a.last_lo < a.last_hi); /* the extremes over a period of a moving probe */
  gr_simulation_free(&sa);
  gr_simulation_free(&sb);
  gr_model_free(&model);
  gr_study_free(&study);
}

/* solver.events: true by default, false switches location off, anything else is refused. */
static void test_events_key(void **state) {
  (void)state;
  static const char *const values[] = {NULL, "false", "true", "maybe"};
  for (int i = 0; i < 4; ++i) {
    const gr_config_override_t o = {"solver.events", values[i]};
    gr_study_t study;
    gr_error_t err;
    gr_error_init(&err);
    const gr_status st = gr_config_load_overrides(GR_SOURCE_DIR "/examples/paper-speed-sweep.yaml", &o,
                                                  values[i] ? 1 : 0, &study, &err);
    if (i == 3) {
      assert_int_not_equal(st, GR_OK);
      assert_non_null(strstr(err.text, "solver.events"));
      continue;
    }
    assert_int_equal(st, GR_OK);
    assert_int_equal(study.solver.no_events, i == 1);
    gr_study_free(&study);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_deadzone_order),        cmocka_unit_test(test_plain_bit_identical),
      cmocka_unit_test(test_gear_model_separation), cmocka_unit_test(test_events_key),
      cmocka_unit_test(test_transient_stop),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
