/* gearrotor figures (part of the report module): the figures of a study's results, composed from the
 * plot module's figure kinds. The commands (sweep --out, simulate --fig, campbell --fig) and the study
 * runner draw through these, so a figure looks the same wherever it is made. */
#ifndef GEARROTOR_FIGURES_H
#define GEARROTOR_FIGURES_H

#include "gearrotor/modal.h"
#include "gearrotor/model.h"
#include "gearrotor/orbit.h"
#include "gearrotor/simulate.h"
#include "gearrotor/sweep.h"
#include "gearrotor/system.h"

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* How the swept value is shown on the x axis. */
typedef struct gr_sweep_figure_axis {
  const char *label; /* markup, with the unit */
  double step;       /* the sweep step in displayed units */
  bool is_speed;     /* order lines are drawn only against speed in rpm */
  double (*display)(const struct gr_sweep_figure_axis *axis, double value);
  const void *user; /* for display */
  /* Periodic orbits continued over the sweep's range (parameter in the sweep's value units, probe 0
   * the sweep's probe at the Poincare point), drawn over the bifurcation diagram; NULL: none. */
  const gr_orbit_diagram_t *orbits;
} gr_sweep_figure_axis_t;

/* Writes dir/bifurcation, waterfall, rms and (when computed) lambda1 as .png and .svg. orders are the
 * driver orders of the lines on the waterfall (1X, the driven shaft's ratio, the mesh order). */
gr_status gr_figures_sweep(const gr_sweep_t *sw, size_t n_sweeps, const gr_sweep_figure_axis_t *axis,
                           const double *orders, const char *const *order_names, size_t n_orders,
                           const char *dir, gr_error_t *err);

/* Snapshot figures of one time response (the paper's Figure 2) into the existing folder dir: time,
 * spectrum, phase, poincare and orbit (.png, .svg). probe and rate are columns of sim (the probe and
 * its time derivative); samples_per_rev as simulated. */
gr_status gr_figures_snapshot(const gr_system_t *sys, const gr_model_t *model, const gr_simulation_t *sim,
                              size_t probe, size_t rate, double speed, int samples_per_rev, const char *dir,
                              gr_error_t *err);

/* The Campbell diagram to base.png and base.svg: tracks by whirl, 1X of both shafts, the mesh-order
 * line and the critical speeds. */
gr_status gr_figures_campbell(const char *base, const gr_system_t *sys, const gr_model_t *model,
                              const gr_campbell_t *campbell, gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
