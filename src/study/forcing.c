/* What forces a gear system periodically, and at which frequencies: the shaft speeds, the mesh
 * frequencies and the ball passage of rolling bearings. The sweep's sections and the spectrum
 * names follow from these. */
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

double gr_forcing_period_revs(const gr_system_t *sys, const gr_model_t *model) {
  (void)model;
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
  return (double)period;
}

double gr_forcing_least_period_revs(const gr_system_t *sys, const gr_model_t *model) {
  if (model->n_unbalance > 0 || model->n_meshes == 0)
    return gr_forcing_period_revs(sys, model);
  /* Only the meshes force: their frequencies are whole orders of the driver speed, so the common
   * period is 1 / gcd(orders) revolution (one mesh period for a single pair). */
  long g = 0;
  for (size_t m = 0; m < model->n_meshes; ++m) {
    const double order = model->meshes[m].order;
    const long k = lround(order);
    if (k <= 0 || fabs(order - (double)k) > 1e-9 * order)
      return gr_forcing_period_revs(sys, model);
    g = gcd(g, k);
  }
  return 1.0 / (double)g;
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

bool gr_forcing_is_periodic(const gr_system_t *sys, const gr_model_t *model) {
  (void)sys;
  for (size_t b = 0; b < model->n_bearings; ++b)
    if (model->bearings[b].law == GR_BEARING_BALL && model->bearings[b].n_balls > 0)
      return false;
  return true;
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
  return n;
}
