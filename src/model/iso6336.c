/* Mesh stiffness of a helical pair by ISO 6336-1:2019, method B (clause 9, "Tooth stiffness
 * parameters c' and c_gamma"), for external gears without profile shift, and the variation of the
 * total contact-line length over a mesh cycle. The numbers of docs/validation.md §1.4 are the
 * check (tests/model/test_iso6336.c).
 *
 * Method B in brief:
 *   q'     = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2 + C7 x2/z_n2 + C8 x1^2 + C9 x2^2
 *            (mm um / N), the minimum flexibility of one tooth pair; z_n = z / (cos^2 beta_b cos beta).
 *            Without profile shift (x1 = x2 = 0) the C4 ... C9 terms vanish, which is why only
 *            C1 = 0.04723, C2 = 0.15551, C3 = 0.25791 appear below.
 *   c'_th  = 1 / q'                                    (N / (mm um))
 *   c'     = c'_th C_M C_R C_B cos(beta)              C_M = 0.8 (theoretical -> measured),
 *                                                     C_R = 1 (solid gear blanks),
 *                                                     C_B = [1 + 0.5 (1.2 - h_fP/m_n)] [1 - 0.02 (20 deg -
 * alpha_Pn)] and, below a line load F_t K_A / b of 100 N/mm, c' *= (F_t K_A / b / 100)^0.25. c_gamma_alpha =
 * c' (0.75 eps_alpha + 0.25)        (the mean mesh stiffness used for dynamics). ISO also defines
 * c_gamma_beta = 0.85 c_gamma_alpha for the face-load factor: an alternative for a different use, not a term
 * to add (docs/validation.md §1.4).
 *
 * Choices a careful reader should know:
 * - Geometry is recomputed from z, m_n, beta and alpha_n (the standard's inputs). A base radius the
 *   study gave explicitly (the paper's Table 1 disagrees with its own z, m_n, alpha_n) does not enter.
 * - The common face width b is the smaller of the two gears' widths.
 * - The racks may differ: C_B is then the mean of the two gears' values, as ISO prescribes.
 * - Torque 0 means "load unknown": no line-load correction (ISO's factor would go to zero) and
 *   line_load is reported as 0. K_A = 1: the application factor belongs to a rating, not to a
 *   dynamic model that resolves the dynamic load itself.
 * - k0 = c_gamma_alpha b is used as the stiffness along the tooth normal (docs/validation.md §1.4).
 */
#include "gearrotor/model.h"

#include <math.h>
#include <string.h>

static double sinc(double x) {
  if (fabs(x) < 1e-12)
    return 1.0;
  return sin(GR_PI * x) / (GR_PI * x);
}

/* ISO 6336-1 basic-rack factor for one gear: h_fP/m_n is the dedendum coefficient of the basic rack
 * (1.25 for the standard rack), alpha_Pn its normal pressure angle (in degrees in the formula). */
static double basic_rack_factor(const gr_gear_t *g) {
  const double alpha_deg = g->normal_pressure_angle * 180.0 / GR_PI;
  return (1 + 0.5 * (1.2 - g->dedendum_coefficient)) * (1 - 0.02 * (20.0 - alpha_deg));
}

gr_status gr_mesh_iso6336(const gr_gear_t *driver, const gr_gear_t *driven, double torque, size_t n_harmonics,
                          gr_iso6336_t *out, gr_error_t *err) {
  if (!driver || !driven || !out)
    return gr_error_add(err, GR_E_INTERNAL, "ISO 6336: missing gear or output");
  memset(out, 0, sizeof *out);
  const gr_gear_t *g[2] = {driver, driven};
  if (n_harmonics > GR_MAX_HARMONICS)
    return gr_error_add(err, GR_E_INTERNAL, "ISO 6336: %zu harmonics asked, at most %d", n_harmonics,
                        GR_MAX_HARMONICS);
  for (int i = 0; i < 2; ++i) {
    if (g[i]->teeth < 1 || !(g[i]->normal_module > 0) || !(g[i]->face_width > 0) ||
        !(g[i]->helix_angle >= 0 && g[i]->helix_angle < 0.5 * GR_PI) ||
        !(g[i]->normal_pressure_angle > 0 && g[i]->normal_pressure_angle < 0.5 * GR_PI))
      return gr_error_add(
          err, GR_E_INPUT,
          "ISO 6336: gear %s: needs teeth >= 1 (%d), module > 0 (%g m), face width > 0 (%g m), "
          "0 <= helix < 90 deg (%g rad), 0 < pressure angle < 90 deg (%g rad)",
          g[i]->name, g[i]->teeth, g[i]->normal_module, g[i]->face_width, g[i]->helix_angle,
          g[i]->normal_pressure_angle);
    if (!(g[i]->addendum_coefficient > 0) || !(g[i]->dedendum_coefficient > 0))
      return gr_error_add(err, GR_E_INPUT,
                          "ISO 6336: gear %s: addendum and dedendum coefficients must be > 0 (got %g and %g)",
                          g[i]->name, g[i]->addendum_coefficient, g[i]->dedendum_coefficient);
  }
  /* A pair meshes only with one module, one helix angle and one pressure angle. */
  const double mn = driver->normal_module, beta = driver->helix_angle,
               alpha_n = driver->normal_pressure_angle;
  if (fabs(driven->normal_module - mn) > 1e-9 * mn || fabs(driven->helix_angle - beta) > 1e-9 ||
      fabs(driven->normal_pressure_angle - alpha_n) > 1e-9)
    return gr_error_add(
        err, GR_E_INPUT,
        "ISO 6336: gears %s and %s differ in normal module (%g / %g m), helix angle (%g / %g rad) "
        "or normal pressure angle (%g / %g rad): they cannot mesh",
        driver->name, driven->name, mn, driven->normal_module, beta, driven->helix_angle, alpha_n,
        driven->normal_pressure_angle);

  /* Geometry (ISO 21771): transverse pressure angle, pitch, base and tip radii. Without profile
   * shift the working pressure angle alpha_wt is alpha_t and the centre distance a = r_p1 + r_p2. */
  const double alpha_t = atan(tan(alpha_n) / cos(beta));
  const double beta_b = atan(tan(beta) * cos(alpha_t));
  double rp[2], rb[2], ra[2];
  for (int i = 0; i < 2; ++i) {
    rp[i] = g[i]->teeth * mn / (2 * cos(beta));
    rb[i] = rp[i] * cos(alpha_t);
    ra[i] = rp[i] + g[i]->addendum_coefficient * mn;
  }
  const double a = rp[0] + rp[1];
  const double b = driver->face_width < driven->face_width ? driver->face_width : driven->face_width;
  const double p_t = GR_PI * mn / cos(beta); /* transverse pitch; p_t cos(alpha_t) is the base pitch */
  const double g_alpha = sqrt(ra[0] * ra[0] - rb[0] * rb[0]) + sqrt(ra[1] * ra[1] - rb[1] * rb[1]) -
                         a * sin(alpha_t); /* length of the path of contact */
  const double eps_a = g_alpha / (p_t * cos(alpha_t));
  const double eps_b = b * sin(beta) / (GR_PI * mn);
  if (!(eps_a > 0))
    return gr_error_add(err, GR_E_INPUT, "ISO 6336: gears %s / %s: no path of contact (eps_alpha = %g)",
                        driver->name, driven->name, eps_a);

  out->transverse_pressure_angle = alpha_t;
  out->face_width = b;
  for (int i = 0; i < 2; ++i) {
    out->pitch_radius[i] = rp[i];
    out->base_radius[i] = rb[i];
    out->tip_radius[i] = ra[i];
  }
  out->transverse_contact_ratio = eps_a;
  out->overlap_ratio = eps_b;

  /* Method B single-tooth stiffness (ISO 6336-1:2019, 9.3). */
  const double cbb = cos(beta_b);
  for (int i = 0; i < 2; ++i)
    out->virtual_teeth[i] = g[i]->teeth / (cbb * cbb * cos(beta));
  const double C1 = 0.04723, C2 = 0.15551, C3 = 0.25791;
  out->q_prime = C1 + C2 / out->virtual_teeth[0] + C3 / out->virtual_teeth[1];
  out->c_prime_th = 1.0 / out->q_prime;
  const double C_M = 0.8, C_R = 1.0;
  out->basic_rack_factor = 0.5 * (basic_rack_factor(driver) + basic_rack_factor(driven));
  out->c_prime = out->c_prime_th * C_M * C_R * out->basic_rack_factor * cos(beta);

  /* Line-load correction: F_t at the driver's reference (pitch) circle, b in mm. */
  const double b_mm = b * 1e3;
  if (torque != 0) {
    const double F_t = fabs(torque) / rp[0];
    out->line_load = F_t / b_mm;
    if (out->line_load < 100)
      out->c_prime *= pow(out->line_load / 100, 0.25);
  }
  out->c_gamma_alpha = out->c_prime * (0.75 * eps_a + 0.25);
  /* c_gamma_alpha is N/(mm um) per mm of face width: times b in mm it is N/um = 1e6 N/m. */
  out->k0 = out->c_gamma_alpha * b_mm * 1e6;

  /* Variation over a mesh cycle. With a uniform stiffness per unit contact length, k_m is
   * proportional to the total contact-line length L. In the plane of action, unrolled to a
   * rectangle of length g_alpha (= eps_a base pitches p_bt) along the path of contact and width b,
   * the contact lines are parallel, inclined by beta_b, spaced p_bt apart; across the face a line
   * advances b tan(beta_b) = eps_b p_bt. Measuring the path in base pitches (u) and the face in
   * fractions of b (s), line k at mesh time tau (in mesh periods) is u = tau + k - eps_b s, and
   *   L(tau) = (b / cos beta_b) int_0^1 sum_k 1[0 <= tau + k - eps_b s <= eps_a] ds.
   * The sum over k is the periodic box train of width eps_a; its Fourier coefficients are
   * eps_a sinc(n eps_a) e^{-i pi n eps_a}, and the average over s of e^{-2 pi i n eps_b s} is
   * sinc(n eps_b) e^{-i pi n eps_b}. Hence, with L_bar = b eps_a / cos(beta_b),
   *   L / L_bar = 1 + 2 sum_n sinc(n eps_a) sinc(n eps_b) cos(2 pi n tau - pi n (eps_a + eps_b)),
   * sinc(x) = sin(pi x)/(pi x) (docs/validation.md §1.4; tests/model/test_iso6336.c checks it against a
   * brute-force clipping of the contact lines). tau = 0 is the instant a contact line enters the field at
   * the face end s = 0. With tau = w_m t / 2 pi and k_m = k0 L / L_bar,
   *   a_n = 2 k0 s_n cos(pi n (eps_a + eps_b)),  b_n = 2 k0 s_n sin(pi n (eps_a + eps_b)). */
  out->n_harmonics = n_harmonics;
  for (size_t h = 0; h < n_harmonics; ++h) {
    const double nn = (double)(h + 1);
    const double s_n = sinc(nn * eps_a) * sinc(nn * eps_b);
    const double phase = GR_PI * nn * (eps_a + eps_b);
    out->harmonic_cos[h] = 2 * out->k0 * s_n * cos(phase);
    out->harmonic_sin[h] = 2 * out->k0 * s_n * sin(phase);
    out->harmonic_magnitude[h] = 2 * fabs(s_n);
  }
  return GR_OK;
}

/* ---- Dynamic factor K_v, ISO 6336-1:2019 method B (6.4) ----
 *
 * Equation numbers are those of ISO 6336-1:2019 clause 6.4 as we read them (2006 edition: the same
 * formulas in 6.5.9): (6) n_E1, (7)/(8) m_red and m*, (9) N, (11)/(12) N_S, (13)/(14) K_v and K in
 * the subcritical range, (15)-(17) B_p, B_f, B_k, (18)/(19) f_pb,eff and f_f,eff, (20) main
 * resonance, (21) supercritical, (22) intermediate; Table 4 (C_v1 ... C_v7). docs/kv-iso6336.md
 * writes out the seed pair by hand with these numbers (tests/model/test_kv_iso6336.c checks it).
 *
 * Choices:
 * - m_red is the standard's general form from each gear's polar moment of inertia per unit face
 *   width reduced to its base circle, m* = J* / r_b^2 (eq. (8)), with the study's own J (given, or
 *   the annulus from the pitch circle to the bore that config derives), not the solid-disk
 *   approximation of eq. (30) with the mean diameter d_m and the density. r_b comes from the ISO
 *   geometry (r_p cos alpha_t), as c_gamma does.
 * - c' and c_gamma_alpha are gr_mesh_iso6336's at the torque times K_A, i.e. with the standard's
 *   line-load correction (F_t K_A / b / 100)^0.25 below 100 N/mm.
 * - Below the line load 100 N/mm N_S = 0.5 + 0.35 sqrt(F_t K_A / (100 b)) (eq. (11)), else 0.85
 *   (eq. (12)). K_v jumps at N_S by the standard's own formulas; it is continuous at 1.15 and 1.5. */

/* ISO 1328-1:2013 rounding of a tolerance: to 0.1 um below 10 um, to 1 um from 10 um. */
static double iso1328_round(double um) {
  return um < 10.0 ? round(um * 10.0) / 10.0 : round(um);
}

gr_status gr_kv_options_default(const gr_gear_t *driver, const gr_gear_t *driven, int grade,
                                gr_kv_options_t *opt, gr_error_t *err) {
  if (!driver || !driven || !opt)
    return gr_error_add(err, GR_E_INTERNAL, "ISO 6336 K_v: missing gear or options");
  if (grade < 1 || grade > 11)
    return gr_error_add(err, GR_E_INPUT, "ISO 6336 K_v: accuracy grade %d: ISO 1328-1 has grades 1 to 11",
                        grade);
  memset(opt, 0, sizeof *opt);
  opt->application_factor = 1.0;
  const double step = pow(sqrt(2.0), grade - 5); /* ISO 1328-1:2013: each grade sqrt(2) from grade 5 */
  const gr_gear_t *g[2] = {driver, driven};
  for (int i = 0; i < 2; ++i) {
    const double mn = g[i]->normal_module * 1e3;                            /* mm */
    const double d = g[i]->teeth * mn / cos(g[i]->helix_angle);             /* reference diameter, mm */
    const double f_pt = iso1328_round((0.001 * d + 0.4 * mn + 5.0) * step); /* single pitch f_pT */
    const double f_fa = iso1328_round((0.55 * mn + 5.0) * step);            /* profile form f_falphaT */
    opt->f_pb = fmax(opt->f_pb, f_pt);
    opt->f_falpha = fmax(opt->f_falpha, f_fa);
  }
  /* ISO 6336-1 running-in allowance for case-hardened or nitrided steel: y_alpha = 0.075 f, y <= 3 um
   * (y_p = y_alpha from f_pb, y_f from f_f_alpha). */
  opt->y_p = fmin(0.075 * opt->f_pb, 3.0);
  opt->y_f = fmin(0.075 * opt->f_falpha, 3.0);
  opt->tip_relief = 0.0;
  return GR_OK;
}

gr_status gr_kv_iso6336(const gr_gear_t *driver, const gr_gear_t *driven, double torque, double speed,
                        const gr_kv_options_t *opt, gr_kv_iso6336_t *out, gr_error_t *err) {
  if (!driver || !driven || !opt || !out)
    return gr_error_add(err, GR_E_INTERNAL, "ISO 6336 K_v: missing gear, options or output");
  memset(out, 0, sizeof *out);
  if (!(torque != 0) || !isfinite(torque))
    return gr_error_add(err, GR_E_INPUT, "ISO 6336 K_v: needs a finite, nonzero torque (got %g N m)", torque);
  if (!isfinite(speed))
    return gr_error_add(err, GR_E_INPUT, "ISO 6336 K_v: speed %g rad/s is not finite", speed);
  if (!(opt->application_factor > 0) || !(opt->f_pb >= 0) || !(opt->f_falpha >= 0) || !(opt->y_p >= 0) ||
      !(opt->y_f >= 0) || !(opt->tip_relief >= 0))
    return gr_error_add(err, GR_E_INPUT,
                        "ISO 6336 K_v: K_A must be > 0 (%g) and f_pb, f_f_alpha, y_p, y_f, C_a >= 0 "
                        "(%g, %g, %g, %g, %g um)",
                        opt->application_factor, opt->f_pb, opt->f_falpha, opt->y_p, opt->y_f,
                        opt->tip_relief);
  const gr_gear_t *g[2] = {driver, driven};
  for (int i = 0; i < 2; ++i)
    if (!(g[i]->polar_inertia > 0))
      return gr_error_add(err, GR_E_INPUT, "ISO 6336 K_v: gear %s needs a polar inertia > 0 (got %g kg m^2)",
                          g[i]->name, g[i]->polar_inertia);
  gr_status st = gr_mesh_iso6336(driver, driven, torque * opt->application_factor, 0, &out->mesh, err);
  if (st != GR_OK)
    return st;
  const gr_iso6336_t *iso = &out->mesh;
  const double b_mm = iso->face_width * 1e3;
  out->tangential_force = fabs(torque) / iso->pitch_radius[0];
  out->line_load = out->tangential_force * opt->application_factor / b_mm; /* F_t K_A / b, N/mm */

  /* eq. (8): m* = J* / r_b^2 per unit face width (kg/mm); eq. (7): m_red = m1* m2* / (m1* + m2*). */
  for (int i = 0; i < 2; ++i)
    out->mass_per_width[i] = g[i]->polar_inertia / (iso->base_radius[i] * iso->base_radius[i]) / b_mm;
  out->reduced_mass =
      out->mass_per_width[0] * out->mass_per_width[1] / (out->mass_per_width[0] + out->mass_per_width[1]);

  /* eq. (6): n_E1 = 30000 / (pi z1) sqrt(c_gamma_alpha / m_red), rpm, c_gamma_alpha in N/(mm um). */
  const double z1 = driver->teeth;
  out->resonance_rpm = 30000.0 / (GR_PI * z1) * sqrt(iso->c_gamma_alpha / out->reduced_mass);
  out->resonance_speed = out->resonance_rpm * GR_PI / 30.0;
  out->speed_rpm = fabs(speed) * 30.0 / GR_PI;
  out->resonance_ratio = out->speed_rpm / out->resonance_rpm; /* eq. (9) */

  /* eq. (11), (12) */
  out->n_s = out->line_load < 100.0 ? 0.5 + 0.35 * sqrt(out->line_load / 100.0) : 0.85;

  /* Table 4: C_v1 ... C_v7 from the total contact ratio eps_gamma = eps_alpha + eps_beta. */
  const double eg = iso->transverse_contact_ratio + iso->overlap_ratio;
  out->total_contact_ratio = eg;
  double *cv = out->c_v;
  cv[0] = 0.32;
  cv[1] = eg <= 2.0 ? 0.34 : 0.57 / (eg - 0.3);
  cv[2] = eg <= 2.0 ? 0.23 : 0.096 / (eg - 1.56);
  cv[3] = eg <= 2.0 ? 0.90 : (0.57 - 0.05 * eg) / (eg - 1.44);
  cv[4] = 0.47;
  cv[5] = eg <= 2.0 ? 0.47 : 0.12 / (eg - 1.74);
  cv[6] = eg <= 1.5 ? 0.75 : (eg <= 2.5 ? 0.125 * sin(GR_PI * (eg - 2.0)) + 0.875 : 1.0);

  /* eq. (18), (19): effective deviations after running-in. */
  out->f_pb_eff = fmax(opt->f_pb - opt->y_p, 0.0);
  out->f_f_eff = fmax(opt->f_falpha - opt->y_f, 0.0);
  /* eq. (15)-(17), c' in N/(mm um), deviations in um, line load in N/mm. */
  const double w = out->line_load, cp = iso->c_prime;
  out->b_p = cp * out->f_pb_eff / w;
  out->b_f = cp * out->f_f_eff / w;
  out->b_k = fabs(1.0 - cp * opt->tip_relief / w);

  out->k_sub = cv[0] * out->b_p + cv[1] * out->b_f + cv[2] * out->b_k; /* eq. (14) */
  const double N = out->resonance_ratio;
  out->kv_subcritical = N * out->k_sub + 1.0;                                       /* eq. (13) */
  out->kv_resonance = cv[0] * out->b_p + cv[1] * out->b_f + cv[3] * out->b_k + 1.0; /* eq. (20) */
  out->kv_supercritical = cv[4] * out->b_p + cv[5] * out->b_f + cv[6];              /* eq. (21) */
  if (N <= out->n_s) {
    out->range = "subcritical";
    out->kv = out->kv_subcritical;
  } else if (N <= 1.15) {
    out->range = "main resonance";
    out->kv = out->kv_resonance;
  } else if (N < 1.5) {
    out->range = "intermediate"; /* eq. (22): linear between K_v(1.15) and K_v(1.5) */
    out->kv = out->kv_supercritical + (out->kv_resonance - out->kv_supercritical) / 0.35 * (1.5 - N);
  } else {
    out->range = "supercritical";
    out->kv = out->kv_supercritical;
  }
  return GR_OK;
}
