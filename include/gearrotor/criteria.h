/* gearrotor criteria: the acceptance criteria of a design review (issue 6), each evaluated into one
 * pass/fail result with its numbers, so that CI can fail a pipeline and a reader can see why.
 *
 * Every result carries the measured value and the limit twice: as text for people (engineering units:
 * rpm, um, per cent) and as doubles for machines (SI, except margins, which are per cent). The detail
 * is one line that says what was measured over which points, with numbers and units.
 *
 * Speed ranges are driver speeds in rad/s, closed ([from, to], a point on an edge is inside, within a
 * relative 1e-9 so that ranges converted from rpm catch the points computed from the same numbers). A
 * sweep criterion that finds no point in its range fails: a check that looked at nothing must not pass.
 * Points that failed numerically (status != GR_OK) are not judged by any sweep criterion; they are named
 * in the detail.
 *
 * Separation margins follow API RP 684 (rotordynamic tutorial) / API 617, as implemented by the ROSS
 * rotordynamics package (petrobras/ross, ross/api_report.py, which cites API 684 SP6.8.2.1 and
 * SP6.8.2.10):
 *  - amplification factor AF = N_c / (N_2 - N_1), N_1 and N_2 the half-power (0.707 peak) speeds of the
 *    unbalance response. From a modal analysis we have the damping ratio zeta of the mode instead: the
 *    half-power bandwidth of a lightly damped single-DOF resonance is f_2 - f_1 = 2 zeta f_n, so
 *    AF = 1 / (2 zeta). This is an approximation (exact only for one isolated, lightly damped mode).
 *  - AF < 2.5: the response is critically damped, no separation margin is required;
 *  - else, for a critical speed below the minimum operating speed N_min:
 *      SM = min(16, 17 (1 - 1 / (AF - 1.5))) per cent of N_min,
 *    and for one above the maximum continuous speed N_max:
 *      SM = min(26, 10 + 17 (1 - 1 / (AF - 1.5))) per cent of N_max.
 *    The caps (16 %, 26 %) are the standard's "whichever is less"; some texts state the upper margin
 *    against the trip speed instead of N_max; N_max is used here.
 *  - actual margin: (N_min - N_c) / N_min or (N_c - N_max) / N_max, per cent. A critical speed inside
 *    [N_min, N_max] fails whatever its AF (its margin, minus the distance to the nearer edge, is <= 0);
 *    this is stricter than the standard, which requires no margin at all when AF < 2.5.
 */
#ifndef GEARROTOR_CRITERIA_H
#define GEARROTOR_CRITERIA_H

#include "gearrotor/core.h"
#include "gearrotor/modal.h"
#include "gearrotor/orbit.h"
#include "gearrotor/sweep.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* gr_criterion_kind is the study file's vocabulary and lives in study_spec.h (the config module reads it). */

/* "no_chaos", "max_rms", "max_peak_to_peak", "separation_margin", "no_contact_loss",
 * "bearing_clearance_not_exceeded", "no_period_doubling", "max_unbalance_response", "min_log_dec" (the
 * names of the study file). */
const char *gr_criterion_kind_name(gr_criterion_kind kind);

#define GR_CRITERION_TEXT_MAX   64
#define GR_CRITERION_DETAIL_MAX 1024

typedef struct {
  char name[128]; /* a default "<kind> <range>"; the caller may overwrite it with the study's name */
  gr_criterion_kind kind;
  bool passed;
  char measured[GR_CRITERION_TEXT_MAX]; /* e.g. "400 rpm", "12.5 um", "8.2 %" */
  char limit[GR_CRITERION_TEXT_MAX];    /* e.g. "0 rpm", "<= 10 um", ">= 15 %" */
  char detail[GR_CRITERION_DETAIL_MAX]; /* one line; long lists end in "..." */
  double value;                         /* measured: SI (rad/s, the probe's unit, m), margins in % */
  double limit_value;                   /* the limit in the same unit */
  /* Wall time of what the criterion judged, s: the computation of its sweep (with its continuation),
   * Campbell diagram or unbalance response, and its own evaluation (the study runner fills it; JUnit
   * testcase time). Criteria that judge the same analysis each carry its whole time. */
  double seconds;
} gr_criterion_result_t;

/* A sweep criterion judges [from, to] from the points it finds there, so a speed sweep that covers
 * only part of the range would let the rest pass unseen. When the sweep's first or last speed lies more
 * than half a step (its smallest spacing) inside the range, the result fails and its detail says which
 * speeds were judged; otherwise it is left as it is. */
void gr_criterion_require_coverage(const gr_sweep_t *sweep, double from, double to,
                                   gr_criterion_result_t *out);

/* No chaos in [from, to]: fails when a point labelled chaotic lies in the range. value: the width of
 * the chaotic bands inside the range, rad/s: each band (a run of consecutive chaotic points) spans
 * [first - step/2, last + step/2] (width last - first + step), clipped to the range. step is the
 * spacing of the sweep (0: the smallest spacing of its consecutive speeds). Undetermined points do not
 * fail the criterion; they are named in the detail. */
gr_status gr_criterion_no_chaos(const gr_sweep_t *sweep, double from, double to, double step,
                                gr_criterion_result_t *out, gr_error_t *err);

/* The linear unbalance response stays <= limit (m, 0-peak) over [from, to] (clipped to the response's
 * speeds) at probe `probe` of r (SIZE_MAX: at every probe; names[p] and units[p] name them). The value
 * judged is the combined peak r->peak (the sum over the shafts' components of |amplitude|: what |x(t)|
 * reaches, an upper bound when the components' frequencies are commensurate). The detail names the
 * worst probe, speed and value and the speeds above the limit. */
gr_status gr_criterion_max_unbalance_response(const gr_unbalance_response_t *r, const char *const *names,
                                              const char *const *units, size_t probe, double from, double to,
                                              double limit, gr_criterion_result_t *out, gr_error_t *err);

/* The API 617-style unbalance-response amplitude limit (docs/forced-response.md, a documented option, not
 * a certified API check): L_v = 25.4 um sqrt(12000 rpm / N_mc), at most 25.4 um, PEAK-TO-PEAK, in m,
 * with N_mc the maximum continuous speed in rad/s (> 0; NaN otherwise). The 0-peak limit judged against
 * the response is L_v / 2. */
double gr_api617_limit_pp(double n_mc);

/* The smallest log decrement (2 pi zeta / sqrt(1 - zeta^2)) of every tracked mode of the Campbell diagram
 * over the driver speeds [from, to] (rad/s; clipped to the diagram's, the ends interpolated:
 * gr_campbell_stability_in) stays >= limit. value: that smallest log decrement. A mode whose damping is
 * within the eigensolver's accuracy has exactly 0 (modal.h): it is "neutral", never "unstable", and
 * passes a limit of 0; a negative log decrement is unstable, and the detail names where it starts (the
 * onset, interpolated). Fails, "nothing to check", when no tracked mode has a damping ratio in range. */
gr_status gr_criterion_min_log_dec(const gr_campbell_t *campbell, double from, double to, double limit,
                                   gr_criterion_result_t *out, gr_error_t *err);

/* The largest RMS (kind GR_CRITERION_MAX_RMS; about the mean, as gr_sweep_point_t.rms) or peak-to-peak
 * (GR_CRITERION_MAX_PEAK_TO_PEAK) of the sweep's probe over [from, to] stays <= limit (the probe's SI
 * unit). The detail names where the largest value is and every point above the limit. */
gr_status gr_criterion_max_probe(const gr_sweep_t *sweep, gr_criterion_kind kind, double from, double to,
                                 double limit, gr_criterion_result_t *out, gr_error_t *err);

/* No loss of contact on the drive flank of a mesh over [from, to]. The sweep's probe must be a mesh
 * deflection ("MESH.dte"); backlash is the half-width l_b of the dead zone, m. Contact on the drive
 * flank needs delta >= l_b (model.h); it is lost at a point when the smallest recorded delta (the
 * point's min) is < l_b. A point without min (NaN) is judged by the bound min >= mean - peak_to_peak
 * (the mean lies between min and max), which can only report a loss that did not happen, never hide
 * one. value: the smallest delta over the range; limit_value: l_b. Only the recorded revolutions are
 * checked: a loss between samples or in the transient is not seen. */
gr_status gr_criterion_no_contact_loss(const gr_sweep_t *sweep, double from, double to, double backlash,
                                       gr_criterion_result_t *out, gr_error_t *err);

/* The time response's dynamic factor stays <= limit over [from, to]: at every point, the largest K_v
 * (gr_mesh_load_t.kv: peak tooth-normal force / static mesh force) of the sweep's meshes. value: the
 * largest K_v in the range; the detail names its speed, mesh, peak and static force and every point
 * above the limit. Failed points are not judged (named). limit > 0. */
gr_status gr_criterion_max_dynamic_factor(const gr_sweep_t *sweep, double from, double to, double limit,
                                          gr_criterion_result_t *out, gr_error_t *err);

/* A bearing's journal stays inside its clearance over [from, to]. The sweep's probe must be a bearing
 * contact state ("BEARING.contact"): for the clearance laws it is 1 exactly while the displacement
 * reaches the clearance (radial law: hypot(x, y) >= c; per-axis law: |x| or |y| >= c), 0 otherwise; for
 * the ball law it counts loaded rolling elements, and the linear law is always 1, so the criterion is
 * meaningful for the clearance laws only. Fails when any point's max of the state is > 0 (without max:
 * mean > 0 or peak_to_peak > 0, exact for a state that is never negative). value: the largest mean of
 * the state, i.e. for the clearance laws the largest fraction of the record in contact; limit_value 0. */
gr_status gr_criterion_bearing_clearance(const gr_sweep_t *sweep, double from, double to,
                                         gr_criterion_result_t *out, gr_error_t *err);

/* AF = 1 / (2 zeta) (the half-power approximation above); INFINITY for zeta <= 0, NaN for NaN. */
double gr_criterion_amplification_factor(double zeta);

/* Required separation margin, per cent, for a critical speed below the operating range (above = false)
 * or above it (above = true): 0 when AF < 2.5, else the capped API formulas above. */
double gr_criterion_required_margin(double af, bool above);

/* The damping ratio of a Campbell track at a driver speed (rad/s): linear between the two grid speeds
 * around it, the end value outside the grid; NaN for a track out of range or an empty diagram. */
double gr_criterion_zeta_at(const gr_campbell_t *campbell, size_t track, double speed);

/* ---- Separation of critical speeds from the operating range ----
 *
 * Every critical speed of a Campbell diagram (every excitation line of the machine, modal.h) is judged
 * by one of two rules:
 *  - 1X (a shaft's own speed: unbalance): API 684 as above, from the mode's damping at the crossing;
 *  - every other order (2X, the mesh frequency and its harmonics, ball pass): a fixed separation, the
 *    study's order_margin (GR_ORDER_MARGIN_DEFAULT, 10 %: the separation API 617 and API 613 ask of
 *    torsional natural frequencies from every excitation frequency in the operating range; no API
 *    formula exists for lateral modes against non-synchronous orders, and this is the customary one).
 *    For a line of order k, a natural frequency 10 % away from k N_min or k N_max is the same as a
 *    critical speed 10 % away from N_min or N_max, so both rules use one margin.
 * The margin (gr_separation_margin), per cent of the nearer edge of [N_min, N_max]:
 *   (N_min - N_c) / N_min below the range, (N_c - N_max) / N_max above it, and inside it minus the
 *   distance to the nearer edge over that edge. A critical speed inside the range always fails. */
typedef enum { GR_SEPARATION_API684 = 0, GR_SEPARATION_ORDER } gr_separation_rule;
/* Where a critical speed lies: inside [N_min, N_max], outside but closer than the rule asks (MARGIN),
 * or clear of the range. */
typedef enum { GR_CRITICAL_CLEAR = 0, GR_CRITICAL_MARGIN, GR_CRITICAL_INSIDE } gr_critical_status;

typedef struct {
  gr_separation_rule rule;
  gr_critical_status status;
  bool passed;     /* CLEAR and the required margin known */
  bool below;      /* below N_min */
  bool above;      /* above N_max */
  double margin;   /* per cent (gr_separation_margin) */
  double required; /* per cent; NaN when the damping of a 1X crossing is unknown */
  double zeta, af; /* API 684: the mode's damping ratio at the crossing and AF = 1/(2 zeta); else NaN */
} gr_separation_t;

double gr_separation_margin(double speed, double n_min, double n_max);

/* Judges one critical speed of c (order_margin: the fixed rule's separation, a fraction). */
void gr_separation_judge(const gr_campbell_t *c, const gr_critical_t *cr, double n_min, double n_max,
                         double order_margin, gr_separation_t *out);

/* The group a line is judged and reported in: "1X", "2X" (any harmonic h >= 2 of a shaft: "3X" ...),
 * "mesh" (every harmonic of every mesh) or "ball pass". */
void gr_excitation_group(const gr_excitation_t *e, char *buf, size_t len);

/* separation_margin: one result per excitation group of the diagram (in the order 1X, 2X.., mesh, ball
 * pass), named "separation_margin 1X", "separation_margin mesh" ...: it passes when every critical
 * speed of the group passes. value: the smallest margin of the group (%); limit_value: the margin
 * required there. The detail lists the critical speeds that fail (inside, then within the margin),
 * with mode numbers (c->number) and excitation names (sys may be NULL). A group with no critical
 * speed passes when the diagram's speeds cover [N_min / (1 + m), N_max (1 + m)] for the group's widest
 * margin m (26 % / 16 % for 1X), so nothing that matters was missed, and fails otherwise.
 * *results is malloc'd (free()). */
gr_status gr_criterion_separation_margin(const gr_campbell_t *campbell, const gr_system_t *sys, double n_min,
                                         double n_max, double order_margin, gr_criterion_result_t **results,
                                         size_t *n_results, gr_error_t *err);

/* No period doubling of the continued periodic orbit (any branch) with its parameter in [from, to]
 * (rad/s) when speed is true, anywhere on the continuation otherwise. value: the number of them. */
gr_status gr_criterion_no_period_doubling(const gr_orbit_diagram_t *d, bool speed, double from, double to,
                                          gr_criterion_result_t *out, gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
