/* What forces a gear system periodically, and at which frequencies: the shaft speeds, the mesh
 * frequencies, the ball passage of rolling bearings, the torque ripple and the harmonic excitations. The
 * sweep's sections and the spectrum names follow from these. */
#include "gearrotor/sweep.h"

#include <math.h>

static long gcd(long a, long b) {
  while (b) {
    long t = a % b;
    a = b;
    b = t;
  }
  return a < 0 ? -a : a;
}

/* A positive number as a fraction a / b (lowest terms, b <= max_den) within a relative 1e-9, by
 * continued fractions; false when there is none. */
static bool rationalize(double q, long max_den, long *a, long *b) {
  if (!(q > 0) || !isfinite(q) || q > 1e9)
    return false;
  long h0 = 0, h1 = 1, k0 = 1, k1 = 0; /* convergents h/k */
  double x = q;
  for (int it = 0; it < 64; ++it) {
    const double fl = floor(x);
    if (fl > 1e12)
      return false;
    const long c = (long)fl;
    const long h2 = c * h1 + h0, k2 = c * k1 + k0;
    if (k2 > max_den)
      return false;
    h0 = h1;
    h1 = h2;
    k0 = k1;
    k1 = k2;
    if (fabs((double)h1 / (double)k1 - q) <= 1e-9 * q) {
      *a = h1;
      *b = k1;
      return true;
    }
    const double frac = x - fl;
    if (frac < 1e-15)
      return false;
    x = 1.0 / frac;
  }
  return false;
}

/* Periods are kept as fractions n / d of a driver revolution; no period beyond this is periodic for
 * a sweep or an orbit (the records would hold a handful of sections). */
#define MAX_PERIOD_REVS 100000L
#define MAX_ORDER_DEN   1000L /* denominators of orders as written (1.5 = 3/2, 0.001 = 1/1000) */
#define MAX_FIXED_DEN   16L /* a fixed frequency commensurate with the driver: f / f_driver = a/b, b <= 16 */

typedef struct {
  long n, d; /* the period n / d driver revolutions, lowest terms */
} period_t;

/* The common period of p and a line of driver order a/b (its period b/a): lcm(n1/d1, b/a) =
 * lcm(n1, b) / gcd(d1, a). False when it exceeds MAX_PERIOD_REVS. */
static bool period_join(period_t *p, long a, long b) {
  const long n = p->n / gcd(p->n, b) * b;
  const long d = gcd(p->d, a);
  if (n / d > MAX_PERIOD_REVS || n <= 0)
    return false;
  p->n = n;
  p->d = d;
  return true;
}

/* Joins the harmonic loads into p: orders always, fixed frequencies at driver speed `speed` (0: a
 * fixed frequency makes the forcing not periodic). False when some line has no common period. */
static bool join_harmonics(const gr_model_t *model, double speed, period_t *p) {
  for (size_t k = 0; k < model->n_harmonic; ++k) {
    const gr_harmonic_load_t *h = &model->harmonic[k];
    long a = 0, b = 0;
    if (h->frequency > 0) {
      if (!(fabs(speed) > 0))
        return false;
      if (!rationalize(h->frequency * 2 * GR_PI / fabs(speed), MAX_FIXED_DEN, &a, &b))
        return false;
    } else if (h->order > 0) {
      /* The order as written (of its shaft's speed) must be a fraction with a denominator up to 1000;
       * the driver order, that times the shaft's spin ratio (z1/z2 ...), is then one as well, with a
       * larger denominator. */
      long a0 = 0, b0 = 0;
      if (!rationalize(h->shaft_order, MAX_ORDER_DEN, &a0, &b0) ||
          !rationalize(h->order, MAX_ORDER_DEN * MAX_ORDER_DEN, &a, &b))
        return false;
    } else
      continue;
    if (!period_join(p, a, b))
      return false;
  }
  return true;
}

/* The period of the gears and unbalance alone, whole driver revolutions. */
static long base_period_revs(const gr_system_t *sys) {
  long period = 1;
  for (size_t m = 0; m < sys->n_meshes; ++m) {
    const gr_gear_t *g1 = &sys->gears[sys->meshes[m].gear1], *g2 = &sys->gears[sys->meshes[m].gear2];
    bool driven_unbalance = false;
    for (size_t g = 0; g < sys->n_gears; ++g)
      if (sys->gears[g].shaft == g2->shaft && sys->gears[g].eccentricity > 0)
        driven_unbalance = true;
    if (driven_unbalance) {
      /* The driven shaft turns z1/z2 per driver revolution: it is back in phase after
       * z2 / gcd(z1, z2) driver revolutions; the common period is the least common multiple. */
      const long p = g2->teeth / gcd(g1->teeth, g2->teeth);
      period = period / gcd(period, p) * p;
    }
  }
  return period;
}

double gr_forcing_period_revs_at(const gr_system_t *sys, const gr_model_t *model, double speed) {
  period_t p = {base_period_revs(sys), 1};
  if (!join_harmonics(model, speed, &p))
    return 0;
  /* Sweeps sample once per period in whole revolutions: n / d revolutions repeat after n. */
  return (double)p.n;
}

double gr_forcing_period_revs(const gr_system_t *sys, const gr_model_t *model) {
  /* Without a speed, fixed frequencies are left out (gr_forcing_is_periodic says they break it). */
  period_t p = {base_period_revs(sys), 1};
  for (size_t k = 0; k < model->n_harmonic; ++k) {
    long a = 0, b = 0;
    const gr_harmonic_load_t *h = &model->harmonic[k];
    if (h->frequency > 0 || !(h->order > 0))
      continue;
    if (!rationalize(h->order, MAX_ORDER_DEN * MAX_ORDER_DEN, &a, &b) || !period_join(&p, a, b))
      return (double)base_period_revs(sys);
  }
  return (double)p.n;
}

/* gcd of the mesh orders when all are whole (the meshes repeat every 1 / gcd revolution), else 0. */
static long mesh_order_gcd(const gr_model_t *model) {
  long g = 0;
  for (size_t m = 0; m < model->n_meshes; ++m) {
    const double order = model->meshes[m].order;
    const long k = lround(order);
    if (k <= 0 || fabs(order - (double)k) > 1e-9 * order)
      return 0;
    g = gcd(g, k);
  }
  return g;
}

double gr_forcing_least_period_revs(const gr_system_t *sys, const gr_model_t *model) {
  if (model->n_unbalance > 0 || model->n_meshes == 0)
    return gr_forcing_period_revs(sys, model);
  /* The meshes force at whole orders of the driver speed: their common period is 1 / gcd(orders)
   * revolution (one mesh period for a single pair); torque ripple and excitations join it. */
  const long g = mesh_order_gcd(model);
  if (g == 0)
    return gr_forcing_period_revs(sys, model);
  period_t p = {1, g};
  if (!join_harmonics(model, 0, &p))
    return gr_forcing_period_revs(sys, model);
  return (double)p.n / (double)p.d;
}

double gr_forcing_coefficient_period_revs(const gr_system_t *sys, const gr_model_t *model) {
  (void)sys;
  if (!gr_forcing_is_periodic(sys, model) || model->n_meshes == 0)
    return 0;
  /* The mesh stiffness and transmission error run at whole orders of the driver speed: every one of
   * them repeats after 1 / gcd(orders) revolution. Unbalance and torques are additive. */
  long g = 0;
  for (size_t m = 0; m < model->n_meshes; ++m) {
    const double order = model->meshes[m].order;
    const long k = lround(order);
    if (k <= 0 || fabs(order - (double)k) > 1e-9 * order)
      return 0;
    g = gcd(g, k);
  }
  return 1.0 / (double)g;
}

bool gr_forcing_is_periodic_at(const gr_system_t *sys, const gr_model_t *model, double speed) {
  for (size_t b = 0; b < model->n_bearings; ++b)
    if (model->bearings[b].law == GR_BEARING_BALL && model->bearings[b].n_balls > 0)
      return false;
  period_t p = {base_period_revs(sys), 1};
  return join_harmonics(model, speed, &p);
}

bool gr_forcing_is_periodic(const gr_system_t *sys, const gr_model_t *model) {
  return gr_forcing_is_periodic_at(sys, model, 0);
}

bool gr_forcing_has_fixed_frequency(const gr_model_t *model) {
  for (size_t k = 0; k < model->n_harmonic; ++k)
    if (model->harmonic[k].frequency > 0)
      return true;
  return false;
}

size_t gr_forcing_frequencies(const gr_system_t *sys, const gr_model_t *model, double speed,
                              gr_base_freq_t *bases, size_t cap) {
  (void)sys;
  static const char *shaft_names[] = {"f_r1", "f_r2", "f_r3", "f_r4", "f_r5", "f_r6", "f_r7", "f_r8"};
  static const char *mesh_names[] = {"f_m1", "f_m2", "f_m3", "f_m4", "f_m5", "f_m6", "f_m7", "f_m8"};
  static const char *vc_names[] = {"f_vc1", "f_vc2", "f_vc3", "f_vc4", "f_vc5", "f_vc6", "f_vc7", "f_vc8"};
  const double f = fabs(speed) / (2 * GR_PI);
  size_t n = 0;
  for (size_t s = 0; s < model->n_shafts && s < 8 && n < cap; ++s)
    bases[n++] = (gr_base_freq_t){shaft_names[s], fabs(model->spin_ratio[s]) * f};
  for (size_t m = 0; m < model->n_meshes && m < 8 && n < cap; ++m)
    bases[n++] = (gr_base_freq_t){model->n_meshes == 1 ? "f_m" : mesh_names[m], model->meshes[m].order * f};
  /* Ball passage frequencies, one name per distinct value. */
  double seen[8];
  size_t n_seen = 0;
  for (size_t b = 0; b < model->n_bearings; ++b) {
    const gr_bearing_link_t *l = &model->bearings[b];
    if (l->law != GR_BEARING_BALL || l->n_balls < 1)
      continue;
    const double fvc = l->n_balls * l->cage_ratio * fabs(l->spin_ratio) * f;
    bool dup = false;
    for (size_t i = 0; i < n_seen; ++i)
      dup = dup || fabs(seen[i] - fvc) <= 1e-9 * fvc;
    if (!dup && n_seen < 8)
      seen[n_seen++] = fvc;
  }
  for (size_t i = 0; i < n_seen && n < cap; ++i)
    bases[n++] = (gr_base_freq_t){n_seen == 1 ? "f_vc" : vc_names[i], seen[i]};
  /* Torque ripple and excitations, under the model's names (drive1, load1, an excitation's name). */
  for (size_t k = 0; k < model->n_harmonic && n < cap; ++k) {
    const gr_harmonic_load_t *h = &model->harmonic[k];
    const double fh = h->frequency > 0 ? h->frequency : h->order * f;
    if (fh > 0)
      bases[n++] = (gr_base_freq_t){h->name, fh};
  }
  return n;
}

double gr_forcing_strobe_revs(const gr_system_t *sys, const gr_model_t *model, double speed) {
  const double at = gr_forcing_period_revs_at(sys, model, speed);
  return at > 0 ? at : gr_forcing_period_revs(sys, model);
}
