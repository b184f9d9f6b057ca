/* gearrotor sweep: a parameter sweep of the time response (the data of a bifurcation diagram).
 *
 * Points are visited up or down; each point starts from the previous point's final state
 * (continuation), integrates the transient revolutions, and records the chosen probe at the
 * stroboscopic instants (one per least common period of the forcing) and over whole revolutions.
 * The points are cut into chunks of a fixed size; a chunk starts from the static equilibrium at
 * its first point, so chunks are independent of each other and of the number of workers that
 * run them: the same sweep gives the same numbers however it is scheduled.
 */
#ifndef GEARROTOR_SWEEP_H
#define GEARROTOR_SWEEP_H

#include "gearrotor/classify.h"
#include "gearrotor/core.h"
#include "gearrotor/model.h"
#include "gearrotor/simulate.h"
#include "gearrotor/system.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { GR_SWEEP_UP = 0, GR_SWEEP_DOWN = 1 } gr_sweep_direction;

typedef struct {
  double from, to, step; /* driver speed, rad/s; from < to, step > 0 (the direction sets the order) */
  gr_sweep_direction direction;
  double transient_revs;
  double revs;
  int samples_per_rev;
  char probe[96];    /* probe name, e.g. "pinion.y" (default "mesh.dte") */
  size_t chunk_size; /* points per chunk (default 8) */
  gr_solver_options_t solver;
} gr_sweep_request_t;

/* A request from the study's solver and simulate sections, sweeping from..to with step. */
gr_sweep_request_t gr_sweep_request_default(const gr_system_t *sys, double from, double to, double step);

typedef struct {
  double speed;                   /* rad/s */
  gr_status status;               /* GR_OK, or the failure of this point */
  char message[512];              /* the failure, with the operating point and time */
  double mean, rms, peak_to_peak; /* of the probe over the recorded revolutions */
  size_t n_strobe;
  double *strobe;       /* probe at the stroboscopic instants */
  gr_state_label label; /* from the stroboscopic recurrence (classify.h); more indicators to come */
  size_t period;        /* N of a period-N motion, else 0 */
  char evidence[256];   /* the classifier's one-line summary */
  double wall_seconds;
} gr_sweep_point_t;

typedef struct {
  size_t n_points;
  gr_sweep_point_t *points; /* in visiting order */
  char probe[96];
  char unit[8];
  double strobe_period_revs; /* driver revolutions between stroboscopic samples */
} gr_sweep_t;

/* Driver revolutions of the least common period of the periodic forcing: 1 when only the driver
 * and the mesh force the system (the mesh period divides a driver revolution), z2/gcd(z1, z2) per
 * mesh when the driven gear carries unbalance (40/50 teeth: 5 revolutions). */
double gr_forcing_period_revs(const gr_system_t *sys, const gr_model_t *model);

/* Called after each point; return nonzero to stop. */
typedef int (*gr_sweep_progress_fn)(void *user, size_t done, size_t total, const gr_sweep_point_t *point);

gr_status gr_sweep_run(const gr_system_t *sys, const gr_model_t *model, const gr_sweep_request_t *req,
                       gr_sweep_progress_fn progress, void *user, gr_sweep_t *out, gr_error_t *err);
void gr_sweep_free(gr_sweep_t *sweep);

#ifdef __cplusplus
}
#endif
#endif
