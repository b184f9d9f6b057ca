/* gearrotor figures (part of the report module): the figures of a study's results, composed from the
 * plot module's figure kinds. The commands (sweep --out, simulate --fig, campbell --fig) and the study
 * runner draw through these, so a figure looks the same wherever it is made. */
#ifndef GEARROTOR_FIGURES_H
#define GEARROTOR_FIGURES_H

#include "gearrotor/criteria.h"
#include "gearrotor/modal.h"
#include "gearrotor/model.h"
#include "gearrotor/orbit.h"
#include "gearrotor/simulate.h"
#include "gearrotor/study.h"
#include "gearrotor/study_spec.h"
#include "gearrotor/sweep.h"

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
  /* Other cases of the same sweep (a study's variants) drawn over the first, each in its colour
   * (gr_plot_group_color of its 1-based index) and named in the legend with base_name for the first;
   * n_overlays 0: none. */
  const gr_sweep_t *const *overlays;
  const char *const *overlay_names;
  size_t n_overlays;
  const char *base_name;
} gr_sweep_figure_axis_t;

/* Writes dir/bifurcation, waterfall, rms and (when computed) lambda1 as .png and .svg. orders are the
 * driver orders of the lines on the waterfall (1X, the driven shaft's ratio, the mesh order). */
gr_status gr_figures_sweep(const gr_sweep_t *sw, size_t n_sweeps, const gr_sweep_figure_axis_t *axis,
                           const double *orders, const char *const *order_names, size_t n_orders,
                           const char *dir, gr_error_t *err);

/* A state map (study.h, gr_study_map_t) to BASE.png|svg: the state of every point as a cell, driver rpm
 * across and the second key up, the probe's RMS (um for a length) as labelled contours; and, when its
 * points carry lambda1 (lambda_base not NULL), lambda1 as a colour map with its zero contour to
 * LAMBDA_BASE.png|svg. */
gr_status gr_figures_map(const gr_study_map_t *map, const char *base, const char *lambda_base,
                         gr_error_t *err);
/* Every point of a state map as one CSV row (docs/state-maps.md lists the columns). */
gr_status gr_figures_map_csv(const gr_study_map_t *map, const char *path, gr_error_t *err);
/* Whether some point of the map has a finite lambda1. */
bool gr_figures_map_has_lambda(const gr_study_map_t *map);

/* The ISO 6336-1 method B K_v of one mesh, drawn beside the time response's (study.h computes it). */
typedef struct {
  const double *speed, *kv; /* n: driver speed (rad/s) and K_v */
  size_t n;
  double resonance_speed; /* N_ref (rad/s): a labelled vertical line */
  double n_s;             /* the main resonance range N_S N_ref .. 1.15 N_ref, shaded */
  int grade;              /* the ISO 1328-1 accuracy grade assumed, for the legend */
} gr_figure_kv_iso_t;

/* The gear loads of a speed sweep (sweep.h gr_mesh_load_t) into dir: kv (the time response's K_v of
 * every mesh against speed, the ISO curve of iso[m] (NULL or n 0: none) with N_ref marked and its main
 * resonance range shaded), loads (peak and dynamic RMS mesh force, the static mesh force as a line, and
 * every bearing's peak radial load, N) and separation (the share of the recorded samples with the teeth
 * apart and on the back flank, %), each .png and .svg. Nothing when the sweep records no mesh. */
gr_status gr_figures_gear_loads(const gr_sweep_t *sw, const gr_sweep_figure_axis_t *axis,
                                const gr_figure_kv_iso_t *iso, const char *dir, gr_error_t *err);

/* Snapshot figures of one time response (the paper's Figure 2) into the existing folder dir: time,
 * spectrum, phase, poincare and orbit (.png, .svg). probe and rate are columns of sim (the probe and
 * its time derivative); samples_per_rev as simulated. data_dir (an existing folder, or NULL) receives
 * the numbers each figure draws as time.csv, spectrum.csv, phase.csv, poincare.csv and orbit.csv.
 * The Poincare map and phase portrait span at least the signal's peak-to-peak on each axis, so a fixed
 * point reads as one point and not as a cloud of rounding. */
gr_status gr_figures_snapshot(const gr_system_t *sys, const gr_model_t *model, const gr_simulation_t *sim,
                              size_t probe, size_t rate, double speed, int samples_per_rev, const char *dir,
                              const char *data_dir, gr_error_t *err);

/* One case of a Campbell figure: the base study, or a variant drawn over it in its colour. */
typedef struct {
  const char *name;
  const gr_campbell_t *campbell;     /* tracks numbered (gr_campbell_number) */
  const gr_separation_t *separation; /* one per critical speed (NULL: all drawn as clear) */
} gr_figure_campbell_case_t;

typedef struct {
  double range_from, range_to; /* the operating range, rad/s, shaded (0 and 0: none) */
  double frequency_max_hz;     /* top of the frequency axis (0: the tracks') */
  const char *title;           /* NULL: "Campbell diagram of <study>" */
} gr_figure_campbell_options_t;

/* The Campbell diagram to base.png and base.svg: the first case's tracks by whirl, every excitation
 * line of its diagram, the critical speeds marked by where they lie (inside the range, within its
 * margin, clear), the operating range shaded, the legend beside the axes; further cases' tracks and
 * critical speeds in their colours. */
gr_status gr_figures_campbell(const char *base, const gr_system_t *sys,
                              const gr_figure_campbell_case_t *cases, size_t n_cases,
                              const gr_figure_campbell_options_t *options, gr_error_t *err);

/* The linear unbalance response of a study (modal.h): BASE.png|svg the combined amplitude (0-peak, um;
 * mrad for a tilt probe) of every probe against the driver speed on a log axis, each determined peak of
 * a shaft component labelled with its speed and AF; PHASE_BASE.png|svg the phase of every probe's
 * components. probes[p].name and .unit name the probes of r; peaks and n_peaks as gr_study_response_t
 * lays them out (peaks_cap per probe and component); the operating range [range_from, range_to] (rad/s)
 * is shaded. shaft_names[c] names component c's shaft. */
typedef struct {
  const gr_unbalance_response_t *r;
  const gr_probe_t *probes;
  const gr_af_peak_t *peaks;
  const size_t *n_peaks;
  size_t peaks_cap;
  const char *const *shaft_names;
  double range_from, range_to;
  const char *title; /* NULL: "Unbalance response of <study>" */
} gr_figure_response_t;

gr_status gr_figures_response(const char *base, const char *phase_base, const gr_system_t *sys,
                              const gr_figure_response_t *fig, gr_error_t *err);

/* The bearings' dynamic loads of the same response (r->n_bearings, named by sys->bearings): BASE.png|svg
 * the combined 0-peak load |K_b x + C_b v| (N) of every bearing against the driver speed on a log axis
 * (four decades below the largest), the operating range shaded, each bearing's largest value labelled. */
gr_status gr_figures_response_bearings(const char *base, const gr_system_t *sys,
                                       const gr_figure_response_t *fig, gr_error_t *err);

/* The polar plot of probe p: BASE.png|svg the complex amplitude X of the probe's DOF (Re X against Im X,
 * um; mrad for a tilt) of each shaft's component over the speeds, equal scales on both axes, the origin
 * marked, the speed labelled at a few evenly spaced speeds and at the determined peaks of the probe. */
gr_status gr_figures_response_polar(const char *base, const gr_system_t *sys, const gr_figure_response_t *fig,
                                    size_t p, gr_error_t *err);

/* Stability against speed (modal.h, gr_campbell_stability): BASE.png|svg the log decrement of every
 * tracked mode of c against the driver speed, the zero line emphasised, the operating range
 * [range_from, range_to] (rad/s) shaded, a limit drawn across (NaN: none), the onset speed labelled
 * where a mode's damping crosses zero; a neutral track (zeta exactly 0 at every speed: damping within
 * the eigensolver's accuracy) is drawn black and dotted on the zero line and named neutral in the
 * legend. The axis is cut at cap (0: the largest log decrement drawn). stability[t] per track (NULL:
 * no onsets); draw[t] false leaves track t out (NULL: every track). */
typedef struct {
  const gr_track_stability_t *stability;
  const bool *draw;
  double range_from, range_to;
  double limit;
  double cap;
  const char *title; /* NULL: "Stability against speed: <study>" */
} gr_figure_stability_t;

/* The undamped critical-speed map (modal.h, gr_ucs_shafts) to BASE.png|svg: critical speed (driver rpm)
 * against the bearing stiffness, log-log, one curve per critical of each shaft's 1X (the driver shaft
 * solid, the others dashed), the bearings' own stiffness drawn across as labelled vertical lines and,
 * when every bearing has the same, the criticals as built labelled on it; the operating range
 * [range_from, range_to] (driver rad/s; 0 and 0: none) shaded across. u[s], built[s] per shaft (built
 * may be NULL); title NULL: "Undamped critical-speed map: <study>". */
gr_status gr_figures_ucs(const char *base, const gr_system_t *sys, size_t driver_shaft, const gr_ucs_t *u,
                         const gr_ucs_t *built, size_t n_shafts, double range_from, double range_to,
                         const char *title, gr_error_t *err);
/* The bearings' distinct radial stiffness values of u (kxx and kyy), each labelled with its bearings
 * ("all 4 bearings: 1e+08 N/m"); at most cap. Returns the count. */
typedef struct {
  double k;
  char label[192];
} gr_ucs_line_t;
size_t gr_figures_ucs_bearing_lines(const gr_system_t *sys, const gr_ucs_t *u, gr_ucs_line_t *lines,
                                    size_t cap);

/* A frequency response function (modal.h, gr_frf) to BASE.png|svg, its magnitude (log; log frequency
 * axis on a log grid) with the damped natural frequencies of the resonant modes (zeta <
 * GR_FRF_RESONANT_ZETA) marked by mode number, and PHASE_BASE.png|svg its phase. */
typedef struct {
  gr_frf_kind kind;
  const char *unit; /* gr_frf_unit */
  bool log_grid;
  const char *title;
} gr_figure_frf_t;
gr_status gr_figures_frf(const char *base, const char *phase_base, const gr_frf_t *frf,
                         const gr_figure_frf_t *fig, gr_error_t *err);

gr_status gr_figures_stability(const char *base, const gr_system_t *sys, const gr_campbell_t *c,
                               const gr_figure_stability_t *fig, gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
