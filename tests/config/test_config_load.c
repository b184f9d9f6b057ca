/* Study loader: the shipped examples load, derived values and defaults are right. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "gearrotor/config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI  3.14159265358979323846
#define DEG (PI / 180.0)

static void load_ok(const char *rel, gr_system_t *sys) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", GR_SOURCE_DIR, rel);
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load(path, sys, &err);
  if (st != GR_OK)
    fail_msg("%s: status %d:\n%s", rel, (int)st, err.text);
  assert_int_equal(err.count, 0);
}

static void load_text_ok(const char *text, gr_system_t *sys) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_config_load_string(text, strlen(text), "inline.yaml", sys, &err);
  if (st != GR_OK)
    fail_msg("inline study: status %d:\n%s", (int)st, err.text);
}

/* Relative agreement to n significant figures of the reference. */
static void assert_close(double got, double want, double rel, const char *what) {
  if (!(fabs(got - want) <= rel * fabs(want)))
    fail_msg("%s: got %.9g, want %.9g (rel tol %g)", what, got, want, rel);
}

static void test_seed_baseline(void **state) {
  (void)state;
  gr_system_t sys;
  load_ok("examples/seed-baseline.yaml", &sys);
  assert_string_equal(sys.name, "seed-baseline");
  assert_int_equal(sys.n_materials, 1);
  assert_int_equal(sys.n_shafts, 2);
  assert_int_equal(sys.n_gears, 2);
  assert_int_equal(sys.n_bearings, 4);
  assert_int_equal(sys.n_meshes, 1);
  assert_int_equal(sys.n_disks, 0);
  for (size_t s = 0; s < 2; s++) {
    assert_close(gr_shaft_length(&sys.shafts[s]), 0.3, 1e-12, "shaft length");
    assert_close(sys.shafts[s].element_length, 0.025, 1e-12, "element length");
    assert_int_equal(sys.shafts[s].segments[0].elements, 0);
    assert_true(sys.shafts[s].segments[0].inner_diameter == 0.0);
  }
  const gr_gear_t *p = &sys.gears[0], *w = &sys.gears[1];
  /* ../shared/validation/README.md section 1.4 */
  assert_close(p->transverse_pressure_angle / DEG, 21.1728, 5e-6, "alpha_t");
  assert_close(w->transverse_pressure_angle / DEG, 21.1728, 5e-6, "alpha_t wheel");
  assert_close(p->pitch_radius * 1e3, 63.851, 1e-5, "r_p pinion");
  assert_close(w->pitch_radius * 1e3, 79.813, 1e-5, "r_p wheel");
  assert_close(p->base_radius * 1e3, 59.540, 1e-5, "r_b pinion");
  assert_close(w->base_radius * 1e3, 74.426, 1e-5, "r_b wheel");
  assert_false(p->base_radius_given);
  double beta_b = atan(tan(20.0 * DEG) * cos(p->transverse_pressure_angle));
  assert_close(p->base_helix_angle, beta_b, 1e-12, "beta_b");
  assert_close(p->base_helix_angle / DEG, 18.747, 1e-4, "beta_b value");
  assert_int_equal(p->hand, GR_HAND_RIGHT);
  assert_int_equal(w->hand, GR_HAND_LEFT);
  assert_int_equal(p->teeth, 40);
  assert_int_equal(w->teeth, 50);
  assert_close(p->mass, 1.82, 1e-12, "pinion mass");
  assert_close(w->mass, 2.13, 1e-12, "wheel mass");
  assert_close(p->addendum_coefficient, 1.0, 0, "addendum default");
  assert_close(p->dedendum_coefficient, 1.25, 0, "dedendum default");
  assert_close(p->bore_diameter, 0.02, 1e-12, "bore default = shaft OD");
  /* Default inertias: annulus from the pitch circle to the bore with the given mass. */
  double ro = p->pitch_radius, ri = 0.01, b = 0.02;
  assert_close(p->polar_inertia, 1.82 * (ro * ro + ri * ri) / 2.0, 1e-12, "Ip pinion");
  assert_close(p->diametral_inertia, 1.82 * (3.0 * (ro * ro + ri * ri) + b * b) / 12.0, 1e-12, "Id pinion");
  assert_int_equal(p->shaft, 0);
  assert_int_equal(w->shaft, 1);
  assert_close(p->position, 0.15, 1e-12, "pinion position");

  const gr_mesh_t *m = &sys.meshes[0];
  assert_int_equal(m->gear1, 0);
  assert_int_equal(m->gear2, 1);
  assert_close(m->center_distance * 1e3, 143.664, 1e-5, "center distance");
  assert_close(m->stiffness, 3.85e8, 1e-12, "mesh stiffness");
  assert_true(m->damping == 0.0);

  const gr_bearing_t *b0 = &sys.bearings[0], *b1 = &sys.bearings[1];
  assert_string_equal(b0->name, "driver-left");
  assert_close(b0->kxx, 1e8, 0, "kxx");
  assert_close(b0->kyy, 1e8, 0, "kyy");
  assert_close(b0->kzz, 1e8, 0, "kzz");
  assert_true(b1->kzz == 0.0 && b0->kxy == 0.0 && b0->cxx == 0.0 && b0->ktilt == 0.0);
  assert_close(b1->position, 0.3, 1e-12, "bearing position");
  assert_int_equal(sys.bearings[2].shaft, 1);

  assert_int_equal(sys.driver_shaft, 0);
  assert_int_equal(sys.drive.shaft, 0);
  assert_true(sys.drive.given);
  assert_close(sys.drive.torque, 50.0, 0, "drive torque");
  assert_false(sys.load.given);
  assert_int_equal(sys.load.shaft, 1);                 /* default: the driven gear's shaft */
  assert_close(sys.load.position, 0.3, 1e-12, "load"); /* default: its far end */

  assert_close(sys.operating.speed, 100.0 * PI, 1e-12, "speed");
  assert_close(sys.operating.speed_min, 2000.0 * 2.0 * PI / 60.0, 1e-12, "speed min");
  assert_close(sys.operating.speed_max, 8000.0 * 2.0 * PI / 60.0, 1e-12, "speed max");
  assert_int_equal(sys.options.beam, GR_BEAM_EULER_BERNOULLI);
  assert_true(sys.options.rotary_inertia && sys.options.gyroscopic);
  assert_close(sys.options.rayleigh_alpha, 0.1, 0, "alpha");
  assert_close(sys.options.rayleigh_beta, 1e-5, 0, "beta");
  assert_true(sys.options.gravity[0] == 0.0 && sys.options.gravity[2] == 0.0);
  assert_close(sys.options.gravity[1], -9.81, 0, "gravity");
  assert_close(sys.reference_shaft_stiffness[0], 2.61e7, 0, "k_s driver");
  assert_close(sys.reference_shaft_stiffness[1], 2.61e7, 0, "k_s driven");
  for (size_t i = 2; i < 8; i++)
    assert_true(isnan(sys.reference_shaft_stiffness[i]));

  /* Sources point into the file. */
  assert_true(strstr(sys.gears[0].src.file, "seed-baseline.yaml") != NULL);
  assert_true(sys.gears[0].src.line > 1 && sys.gears[0].src.column > 1);
  assert_true(sys.shafts[1].segments[0].src.line > sys.shafts[1].src.line);
  assert_true(sys.operating.src.line > 0 && sys.drive.src.line > 0);
  assert_true(strstr(sys.source_file, "seed-baseline.yaml") != NULL);
  gr_system_free(&sys);
  assert_null(sys.shafts);
  gr_system_free(&sys); /* harmless twice */
  gr_system_free(NULL);
}

static void test_seed_flexible(void **state) {
  (void)state;
  gr_system_t sys;
  load_ok("examples/seed-flexible-shaft.yaml", &sys);
  assert_string_equal(sys.name, "seed-flexible-shaft");
  assert_close(gr_shaft_length(&sys.shafts[0]), 0.4, 1e-12, "length");
  assert_close(gr_shaft_length(&sys.shafts[1]), 0.4, 1e-12, "length");
  assert_close(sys.gears[0].position, 0.2, 1e-12, "gear position");
  assert_close(sys.gears[1].position, 0.2, 1e-12, "gear position");
  assert_close(sys.bearings[3].position, 0.4, 1e-12, "bearing position");
  assert_close(sys.reference_shaft_stiffness[0], 1.14e7, 0, "k_s");
  assert_close(sys.reference_shaft_stiffness[1], 1.14e7, 0, "k_s");
  gr_system_free(&sys);
}

static void test_friswell(void **state) {
  (void)state;
  gr_system_t sys;
  load_ok("examples/friswell-5.9.1.yaml", &sys);
  assert_int_equal(sys.n_shafts, 1);
  assert_int_equal(sys.shafts[0].n_segments, 1);
  assert_int_equal(sys.shafts[0].segments[0].elements, 6);
  assert_int_equal(sys.n_disks, 2);
  assert_int_equal(sys.n_gears, 0);
  assert_int_equal(sys.n_meshes, 0);
  /* ../shared/validation/README.md section 1.3, to the figures quoted there. */
  const gr_disk_t *d1 = &sys.disks[0], *d2 = &sys.disks[1];
  assert_close(d1->mass, 32.58973, 5e-7, "disk 1 mass");
  assert_close(d1->polar_inertia, 0.329564, 5e-6, "disk 1 Ip");
  assert_close(d1->diametral_inertia, 0.178089, 5e-6, "disk 1 Id");
  assert_close(d2->mass, 51.52526, 5e-7, "disk 2 mass");
  assert_close(d2->polar_inertia, 0.805082, 5e-6, "disk 2 Ip");
  assert_close(d2->diametral_inertia, 0.423581, 5e-6, "disk 2 Id");
  assert_close(d2->inner_diameter, 0.05, 1e-12, "default bore = shaft OD");
  assert_close(d1->outer_diameter, 0.28, 1e-12, "geometry kept");
  assert_close(d1->width, 0.07, 1e-12, "geometry kept");
  assert_close(sys.bearings[0].kxx, 1e6, 0, "k");
  assert_close(sys.bearings[1].kyy, 1e6, 0, "k");
  assert_true(sys.bearings[0].kzz == 0.0 && sys.bearings[0].ktilt == 0.0 && sys.bearings[0].ktorsion == 0.0);
  assert_int_equal(sys.options.beam, GR_BEAM_TIMOSHENKO);
  assert_true(sys.options.gravity[1] == 0.0);
  assert_true(sys.options.rayleigh_alpha == 0.0 && sys.options.rayleigh_beta == 0.0);
  assert_close(sys.operating.speed, 4000.0 * 2.0 * PI / 60.0, 1e-12, "speed");
  assert_close(sys.operating.speed_min, sys.operating.speed, 0, "range defaults to the speed");
  assert_close(sys.operating.speed_max, sys.operating.speed, 0, "range defaults to the speed");
  /* No meshes: drive on shafts[0] at its start, load on the drive shaft at its end, neither given. */
  assert_int_equal(sys.driver_shaft, 0);
  assert_false(sys.drive.given);
  assert_true(sys.drive.torque == 0.0);
  assert_close(sys.load.position, 1.5, 1e-12, "load at the far end");
  assert_true(isnan(sys.reference_shaft_stiffness[0]));
  gr_system_free(&sys);
}

static void test_getting_started(void **state) {
  (void)state;
  gr_system_t sys;
  load_ok("examples/getting-started.yaml", &sys);
  assert_int_equal(sys.n_disks, 1);
  assert_close(sys.materials[0].shear_modulus, 210e9 / 2.6, 1e-12, "G from nu");
  assert_close(sys.disks[0].inner_diameter, 0.025, 1e-12, "bore default");
  assert_true(sys.disks[0].mass > 0.0);
  assert_close(sys.operating.speed_min, PI, 1e-12, "0.5 rev/s");
  gr_system_free(&sys);
}

/* A minimal study: every optional key takes its default. */
static const char *minimal = "materials:\n"
                             "  - {name: s, youngs_modulus: 200 GPa, poisson_ratio: 0.25, density: 8000}\n"
                             "shafts:\n"
                             "  - name: a\n"
                             "    segments: [{length: 0.2, outer_diameter: 0.02, material: s},\n"
                             "               {length: 100 mm, outer_diameter: 30 mm, inner_diameter: 10 mm,"
                             " material: s, elements: 3}]\n"
                             "  - name: b\n"
                             "    segments: [{length: 0.3, outer_diameter: 0.02, material: s}]\n"
                             "gears:\n"
                             "  - {name: g1, shaft: a, position: 200 mm, teeth: 20, normal_module: 2 mm,"
                             " face_width: 10 mm, material: s}\n"
                             "  - {name: g2, shaft: b, position: 0.1, teeth: 30, normal_module: 2 mm,"
                             " face_width: 10 mm, material: s, hand: left, base_radius: 27 mm}\n"
                             "meshes:\n"
                             "  - {driver: g1, driven: g2, stiffness: 2e8 N/m}\n"
                             "bearings:\n"
                             "  - {shaft: a, position: 0, kxx: 1e7, kyy: 2e7, kxy: -1e6, cxx: 10, cyy: 20}\n"
                             "drive:\n"
                             "  power: 15 kW\n"
                             "operating:\n"
                             "  speed: 1500 rpm\n";

static void test_defaults(void **state) {
  (void)state;
  gr_system_t sys;
  load_text_ok(minimal, &sys);
  assert_string_equal(sys.name, "inline");
  assert_string_equal(sys.title, "");
  assert_close(sys.materials[0].shear_modulus, 200e9 / 2.5, 1e-12, "G");
  assert_close(sys.shafts[0].element_length, 0.025, 0, "element_length default");
  assert_close(gr_shaft_length(&sys.shafts[0]), 0.3, 1e-12, "two segments");
  assert_int_equal(sys.shafts[0].segments[1].elements, 3);
  const gr_gear_t *g1 = &sys.gears[0], *g2 = &sys.gears[1];
  assert_int_equal(g1->hand, GR_HAND_SPUR);
  assert_true(g1->helix_angle == 0.0);
  assert_close(g1->normal_pressure_angle, 20.0 * DEG, 1e-12, "alpha_n default");
  assert_close(g1->transverse_pressure_angle, 20.0 * DEG, 1e-12, "spur alpha_t = alpha_n");
  assert_true(g1->base_helix_angle == 0.0);
  assert_close(g1->pitch_radius, 0.02, 1e-12, "spur r_p");
  /* At the shoulder between a 20 mm and a 30 mm segment the bore clears the larger one. */
  assert_close(g1->bore_diameter, 0.03, 1e-12, "bore at a shoulder");
  double ro = 0.02, ri = 0.015, b = 0.01;
  double mass = 8000.0 * PI * (ro * ro - ri * ri) * b;
  assert_close(g1->mass, mass, 1e-12, "gear mass from geometry");
  assert_close(g1->polar_inertia, mass * (ro * ro + ri * ri) / 2.0, 1e-12, "Ip");
  assert_close(g1->diametral_inertia, mass * (3.0 * (ro * ro + ri * ri) + b * b) / 12.0, 1e-12, "Id");
  assert_int_equal(g2->hand, GR_HAND_SPUR); /* hand ignored for a spur gear */
  assert_true(g2->base_radius_given);
  assert_close(g2->base_radius, 0.027, 1e-12, "given r_b kept");
  assert_true(g1->eccentricity == 0.0 && g1->unbalance_phase == 0.0);
  assert_string_equal(sys.meshes[0].name, "mesh1");
  assert_true(sys.meshes[0].position_angle == 0.0 && sys.meshes[0].damping == 0.0);
  assert_close(sys.meshes[0].center_distance, 0.05, 1e-12, "center distance");
  const gr_bearing_t *br = &sys.bearings[0];
  assert_string_equal(br->name, "bearing1");
  assert_int_equal(br->law, GR_BEARING_LINEAR);
  assert_true(br->kxx == 1e7 && br->kyy == 2e7 && br->kxy == -1e6 && br->kyx == 0.0);
  assert_true(br->cxx == 10.0 && br->cyy == 20.0);
  /* Drive defaults to the first mesh's driver shaft; power becomes torque at the operating speed. */
  assert_int_equal(sys.driver_shaft, 0);
  assert_true(sys.drive.position == 0.0);
  assert_true(sys.drive.given);
  assert_close(sys.drive.torque, 15e3 / (1500.0 * 2.0 * PI / 60.0), 1e-12, "torque from power");
  assert_int_equal(sys.load.shaft, 1);
  assert_false(sys.load.given);
  assert_int_equal(sys.options.beam, GR_BEAM_EULER_BERNOULLI);
  assert_true(sys.options.rotary_inertia && sys.options.gyroscopic);
  assert_true(sys.options.rayleigh_alpha == 0.0 && sys.options.rayleigh_beta == 0.0);
  assert_close(sys.options.gravity[1], -9.81, 0, "gravity default");
  for (size_t i = 0; i < 8; i++)
    assert_true(isnan(sys.reference_shaft_stiffness[i]));
  gr_system_free(&sys);
}

/* Several problems in one file are all reported, each on its own line. */
static void test_collects_all_errors(void **state) {
  (void)state;
  const char *text = "materials:\n"
                     "  - {name: s, youngs_modulus: -1 GPa, shear_modulus: 80 GPa, density: 8000}\n"
                     "shafts:\n"
                     "  - name: a\n"
                     "    segments: [{length: 20 rpm, outer_diameter: 0.02, material: t}]\n"
                     "operating: {speed: 0 rpm, colour: red}\n";
  gr_system_t sys;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load_string(text, strlen(text), "multi.yaml", &sys, &err), GR_E_INPUT);
  assert_int_equal(err.status, GR_E_INPUT);
  assert_int_equal(err.count, 5);
  assert_non_null(
      strstr(err.text, "multi.yaml:2:31: error: materials[0].youngs_modulus: -1 GPa: must be > 0"));
  assert_non_null(strstr(err.text,
                         "multi.yaml:5:25: error: shafts[0].segments[0].length: 20 rpm: 'rpm' is an "
                         "angular speed, not a length (allowed: m, cm, mm"));
  assert_non_null(strstr(err.text, "shafts[0].segments[0].material: t: unknown material (known: s)"));
  assert_non_null(strstr(err.text, "multi.yaml:6:20: error: operating.speed: 0 rpm: must be > 0"));
  assert_non_null(
      strstr(err.text, "multi.yaml:6:27: error: operating.colour: unknown key (allowed: speed, range)"));
  assert_null(sys.materials);
  assert_int_equal(sys.n_shafts, 0);
}

static void test_io_errors(void **state) {
  (void)state;
  gr_system_t sys;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load("/nonexistent/study.yaml", &sys, &err), GR_E_IO);
  assert_non_null(strstr(err.text, "/nonexistent/study.yaml"));
  gr_error_init(&err);
  assert_int_equal(gr_config_load_string("", 0, "empty.yaml", &sys, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "empty.yaml:1:1: error:"));
  assert_int_equal(sys.n_shafts, 0);
  /* err may be NULL: the status alone still tells the caller. */
  assert_int_equal(gr_config_load_string("x: [", 4, "n.yaml", &sys, NULL), GR_E_INPUT);
}

/* Anchors and aliases are plain YAML and work (the copy keeps the alias's position). */
static void test_aliases(void **state) {
  (void)state;
  const char *text = "materials: [{name: s, youngs_modulus: 200 GPa, poisson_ratio: 0.3, density: 8000}]\n"
                     "shafts:\n"
                     "  - name: a\n"
                     "    segments: [&seg {length: 0.2, outer_diameter: 0.02, material: s}, *seg]\n"
                     "operating: {speed: 100 rad/s}\n";
  gr_system_t sys;
  load_text_ok(text, &sys);
  assert_int_equal(sys.shafts[0].n_segments, 2);
  assert_close(gr_shaft_length(&sys.shafts[0]), 0.4, 1e-12, "aliased segment");
  gr_system_free(&sys);
  const char *bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
                     "b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
                     "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\n"
                     "d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
                     "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\n"
                     "f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
                     "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]\n";
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_config_load_string(bomb, strlen(bomb), "bomb.yaml", &sys, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "too many nodes"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_seed_baseline), cmocka_unit_test(test_seed_flexible),
      cmocka_unit_test(test_friswell),      cmocka_unit_test(test_getting_started),
      cmocka_unit_test(test_defaults),      cmocka_unit_test(test_collects_all_errors),
      cmocka_unit_test(test_io_errors),     cmocka_unit_test(test_aliases),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
