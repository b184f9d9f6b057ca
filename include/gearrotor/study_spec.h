/* gearrotor study: what a study file asks to be done with its machine, in SI units. Owned by the
 * study module; the config module fills a gr_study_t from a study file (config.h), the study runner,
 * the report and the commands read it.
 *
 * A gr_study_t holds the machine (gr_system_t, machine.h: the model module's input) beside the options
 * of each module that works on it: the integrator (gr_solver_options_t, solve.h), the time response
 * (gr_simulate_options_t, simulate.h), the pictures (gr_render_options_t, render.h), and what only a
 * study has: its operating range, budget, analyses (sweeps, snapshots), variants and criteria
 * (docs/study-format.md). Lower modules take the part they need as a parameter; none of them sees the
 * whole study.
 */
#ifndef GEARROTOR_STUDY_SPEC_H
#define GEARROTOR_STUDY_SPEC_H

#include "gearrotor/core.h"
#include "gearrotor/machine.h"
#include "gearrotor/model.h"
#include "gearrotor/render.h"
#include "gearrotor/simulate.h"
#include "gearrotor/solve.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Speeds of a Campbell diagram and points of one sweep: each costs an eigenvalue solve or a time
 * response, so more than this is a step written in the wrong unit, not a study. */
#define GR_MAX_CAMPBELL_SPEEDS 100000
#define GR_MAX_SWEEP_POINTS    100000
/* Speeds of an unbalance response: each is one complex LU of the model per shaft with unbalance. */
#define GR_MAX_RESPONSE_SPEEDS 100000
/* Probes of an unbalance response (GEAR.x ...). */
#define GR_MAX_RESPONSE_PROBES 16
/* Gears a test unbalance names (analyses.response.unbalance: {GEAR: E, ...}). */
#define GR_MAX_RESPONSE_UNBALANCE 16

typedef struct {
  double speed;     /* driver shaft speed, rad/s */
  double speed_min; /* operating range (rad/s); equal to speed when not given */
  double speed_max;
  gr_source_t src;
} gr_operating_t;

/* What a run may use at most (the `budget` section); 0 = not stated: the machine's physical memory
 * and the free space of the output's file system. Checked against an estimate before a run starts. */
typedef struct {
  double memory, disk; /* bytes */
  gr_source_t memory_src, disk_src;
} gr_budget_t;

/* ---------------------------------------------------------------------------------------------------
 * What a study runs (`analyses`), its variants and its acceptance criteria (docs/study-format.md). */

#define GR_MAX_SWEEPS       8
#define GR_MAX_SWEEP_VALUES 64
#define GR_MAX_SNAPSHOTS    16
#define GR_MAX_MODE_VIDEOS  16
#define GR_MAX_VARIANTS     16
#define GR_MAX_VARIANT_SETS 32
#define GR_MAX_CRITERIA     32

/* A sweep of the study: the driver speed (param "speed"), or any numeric study key, whose range is
 * then kept as the text written (it is converted by the key's own schema at each point). */
typedef struct {
  char name[GR_NAME_MAX];
  char param[256];                                /* "speed" or a dot path such as meshes.mesh.backlash */
  double from, to, step;                          /* speed sweeps: rad/s */
  char from_text[64], to_text[64], step_text[64]; /* other keys: as written, e.g. "20 um" */
  size_t n_values;                           /* a list of values instead of from/to/step (0: the range) */
  double values[GR_MAX_SWEEP_VALUES];        /* speed sweeps: rad/s */
  char values_text[GR_MAX_SWEEP_VALUES][64]; /* as written */
  double revs, transient_revs;               /* 0: the study's simulate section */
  char probe[96];                            /* "" = mesh.dte */
  bool lyapunov;                             /* lambda1 per point (the tangent method; RK4) */
  bool simulate_only; /* method: simulate (every point's transient integrated), not auto (shooting first) */
  bool continuation;  /* also continue the periodic orbit over the range (shooting, Floquet) */
  int continuation_periods; /* forcing periods of the continued orbit (1) */
  int chunk;                /* points per chunk (0: 8); chunks run in parallel with --jobs */
  gr_source_t src;
  gr_source_t probe_src; /* the `probe:` value (line 0: not given) */
} gr_sweep_spec_t;

/* A state map (`analyses.maps`, docs/state-maps.md): speed sweeps of the driver speed (the columns),
 * one per value of a second study key (the rows). rows holds everything but the speeds: the second key
 * and its values (param, from/to/step or values, as text), the probe, revolutions, method, lyapunov and
 * chunk, read by the rules of a sweep over that key; it comes first, so a sweep key's offset is the
 * map's too. */
#define GR_MAX_MAPS 4
typedef struct {
  gr_sweep_spec_t rows;
  double speed_from, speed_to, speed_step; /* rad/s */
  gr_source_t speed_src;
} gr_map_spec_t;

typedef enum {
  GR_RESPONSE_UNBALANCE_MACHINE = 0, /* the gears' eccentricity */
  GR_RESPONSE_UNBALANCE_GRADE,       /* a test unbalance from a balance grade */
  GR_RESPONSE_UNBALANCE_GEARS        /* a test unbalance given per gear */
} gr_response_unbalance_kind;

typedef struct {
  bool given;
  bool modes;           /* modal table at modes_speed */
  double modes_speed;   /* rad/s; default the operating speed */
  int modes_count;      /* flexible modes listed (default 10) */
  size_t n_mode_videos; /* mode numbers (as `gearrotor modes` counts them) drawn as videos */
  int mode_videos[GR_MAX_MODE_VIDEOS];
  bool campbell;
  double campbell_from, campbell_to, campbell_step; /* rad/s; default 0 .. 1.2 x the range top */
  int campbell_count;
  /* The linear unbalance response (`analyses.response`, docs/forced-response.md): driver speeds
   * from..to by step (rad/s; default 0 .. 1.2 x the range top, as Campbell's, in 400 speeds) at the
   * probes (DOF names GEAR.x ...; none given: every gear's x and y). */
  bool response;
  double response_from, response_to, response_step; /* rad/s; 0: the default */
  size_t n_response_probes;
  char response_probes[GR_MAX_RESPONSE_PROBES][96];
  gr_source_t response_probe_src[GR_MAX_RESPONSE_PROBES];
  gr_source_t response_src;
  /* Its unbalance (`analyses.response.unbalance`): the machine's gear eccentricities (MACHINE, the
   * key absent), or a test unbalance used by the response and max_unbalance_response only, never by
   * a time response: an ISO 21940-11 balance grade (GRADE: every gear e = G / its shaft's speed at
   * the operating range's top) or eccentricities of named gears (GEARS; the others none). */
  gr_response_unbalance_kind response_unbalance;
  double response_grade;        /* G, m/s (G 2.5 = 2.5e-3 m/s) */
  char response_grade_text[32]; /* as written ("G2.5", "2.5 mm/s") */
  size_t n_response_gears;
  char response_gear[GR_MAX_RESPONSE_UNBALANCE][GR_NAME_MAX];
  double response_eccentricity[GR_MAX_RESPONSE_UNBALANCE]; /* m, >= 0 */
  gr_source_t response_unbalance_src;
  /* A frequency response function (`analyses.frf`, docs/forced-response.md; the `gearrotor frf`
   * command's options): a unit harmonic force at DOF frf_in (GEAR.x ...), the response at frf_out ("":
   * frf_in), at driver speed frf_speed (rad/s; 0: the operating speed), frf_points frequencies from
   * frf_from to frf_to (Hz; 0: the defaults of modal.h), on a log grid (frf_linear false) or a linear
   * one; frf_kind a gr_frf_kind (receptance, mobility, accelerance). */
  bool frf;
  char frf_in[96], frf_out[96];
  double frf_speed, frf_from, frf_to;
  int frf_points;
  unsigned frf_linear;
  unsigned frf_kind;
  gr_source_t frf_src, frf_in_src, frf_out_src;
  /* The undamped critical-speed map (`analyses.ucs`, the `gearrotor ucs` command's options):
   * ucs_points bearing stiffness values from ucs_from to ucs_to (N/m; 0: GR_UCS_DEFAULT_DECADES either
   * side of the bearings' own), ucs_count criticals each. */
  bool ucs;
  double ucs_from, ucs_to;
  int ucs_points, ucs_count;
  gr_source_t ucs_src;
  size_t n_sweeps;
  gr_sweep_spec_t sweeps[GR_MAX_SWEEPS];
  size_t n_maps;
  gr_map_spec_t maps[GR_MAX_MAPS];
  size_t n_snapshots; /* time response, spectrum, phase portrait, Poincare map, orbit at these speeds */
  double snapshots[GR_MAX_SNAPSHOTS]; /* rad/s */
  gr_source_t snapshot_src[GR_MAX_SNAPSHOTS];
  gr_source_t src;
} gr_analyses_t;

/* A variant: the base study with some keys changed (the same overrides as `--set`), run as its own
 * case and compared with the base. */
typedef struct {
  char name[GR_NAME_MAX];
  size_t n_set;
  char set_key[GR_MAX_VARIANT_SETS][256];
  char set_value[GR_MAX_VARIANT_SETS][128];
  gr_source_t src;
} gr_variant_t;

/* The study file's names, in this order: no_chaos, max_rms, max_peak_to_peak, separation_margin,
 * no_contact_loss, bearing_clearance_not_exceeded, no_period_doubling, max_unbalance_response,
 * min_log_dec, max_dynamic_factor (criteria.h evaluates them). */
typedef enum {
  GR_CRITERION_NO_CHAOS = 0,           /* no chaotic point of a sweep inside [from, to] */
  GR_CRITERION_MAX_RMS,                /* the sweep probe's RMS stays below limit */
  GR_CRITERION_MAX_PEAK_TO_PEAK,       /* the sweep probe's peak-to-peak stays below limit */
  GR_CRITERION_SEPARATION_MARGIN,      /* critical speeds keep the API 684 margin from the operating range */
  GR_CRITERION_NO_CONTACT_LOSS,        /* the mesh never opens on its drive flank in a sweep */
  GR_CRITERION_BEARING_CLEARANCE,      /* bearings stay within their clearance */
  GR_CRITERION_NO_PERIOD_DOUBLING,     /* no period doubling of the continued orbit inside [from, to] */
  GR_CRITERION_MAX_UNBALANCE_RESPONSE, /* the linear unbalance response at a probe stays below limit */
  GR_CRITERION_MIN_LOG_DEC,            /* the tracked modes' log decrement stays at or above limit */
  GR_CRITERION_MAX_DYNAMIC_FACTOR /* the time response's K_v of every mesh in a sweep stays below limit */
} gr_criterion_kind;

/* min_log_dec without a limit: 0.1 (assumed: the threshold commonly quoted from API 617's stability
 * analysis, not checked against the standard's text; docs/study-format.md). */
#define GR_MIN_LOG_DEC_DEFAULT 0.1

typedef struct {
  gr_criterion_kind kind;
  char sweep[GR_NAME_MAX]; /* the sweep it reads ("" = the first) */
  double from, to;         /* rad/s; default the operating range */
  double limit;            /* max_rms: SI of the probe; min_log_dec: the least log decrement (bare);
                              max_dynamic_factor: K_v (1) */
  /* separation_margin: the separation every excitation order but 1X (2X, mesh harmonics, ball pass)
   * must keep from the operating range, as a fraction (GR_ORDER_MARGIN_DEFAULT; criteria.h says why) */
  double order_margin;
  /* max_unbalance_response: the response probe judged ("" = every probe of analyses.response); from
   * and to default to the response's range (0 and INFINITY here: clipped to it by the runner) */
  char probe[96];
  gr_source_t probe_src;
  /* max_unbalance_response `limit: api617`: the limit is the API 617-style L_v from the operating
   * range's top (gr_api617_limit_pp, criteria.h), 0-peak L_v / 2; limit is 0 here */
  bool limit_api617;
  gr_source_t src;
} gr_criterion_t;

/* 10 %: the separation API 617 and API 613 ask of every torsional natural frequency from every
 * excitation frequency in the operating range; used for all modes and all non-synchronous orders. */
#define GR_ORDER_MARGIN_DEFAULT 0.10

/* A study: the machine and everything the study file says to do with it. */
typedef struct {
  gr_system_t system; /* the machine (machine.h) */
  gr_operating_t operating;
  gr_solver_options_t solver;
  gr_simulate_options_t simulate;
  gr_render_options_t render;
  gr_budget_t budget;

  gr_analyses_t analyses;
  size_t n_variants;
  gr_variant_t *variants;
  size_t n_criteria;
  gr_criterion_t criteria[GR_MAX_CRITERIA];
} gr_study_t;

/* Releases everything a loaded study owns (the struct itself is the caller's) and zeroes it, so a
 * second free is harmless. NULL is fine. Inline: config frees a study it failed to load, and the
 * study module, which calls config, has no library below config to put it in. */
static inline void gr_study_free(gr_study_t *study) {
  if (!study)
    return;
  gr_system_free(&study->system);
  free(study->variants);
  memset(study, 0, sizeof *study);
}

/* The highest driver speed of a study: operating speed and range, speed sweeps, snapshots (rad/s);
 * the speed its reduced model is checked at (src/study/spec.c). */
double gr_study_check_speed(const gr_study_t *study);

/* The model a study's runs use: gr_model_build of its machine, then the reduced model its
 * solver.reduction asks for, checked at gr_study_check_speed (gr_model_reduce_study). On failure
 * the model is freed. */
gr_status gr_study_build_model(const gr_study_t *study, gr_model_t *model, gr_error_t *err);
/* gr_study_build_model for what the caller does with the model: without a time response (modes,
 * Campbell diagrams, static deflection, checks) the automatic reduction is not searched, and
 * model->reduced stays NULL. */
gr_status gr_study_build_model_for(const gr_study_t *study, bool time_response, gr_model_t *model,
                                   gr_error_t *err);

/* The unbalance the linear unbalance response of a study applies (analyses.response.unbalance,
 * docs/forced-response.md): the model's own unbalances (the gears' eccentricity) when the study gives
 * no test unbalance, else the test unbalance, which only the response and max_unbalance_response
 * see (the model a time response integrates never carries it). Each unbalance is the gear's mass
 * times its e at its unbalance_phase, turning with the gear's shaft. A grade G gives each gear
 * e = G / (|spin ratio of its shaft| x the operating range's top driver speed). */
typedef struct {
  gr_response_unbalance_kind kind;
  double grade;         /* GRADE: G, m/s */
  double top_speed;     /* GRADE: the driver speed G is taken at (the operating range's top), rad/s */
  size_t n_gears;       /* the study's gears */
  double *eccentricity; /* per gear of the study, m (0: no unbalance at that gear) */
  size_t n;             /* unbalances in u (the gears with e > 0) */
  gr_unbalance_t *u;
  /* For a reader: "test unbalance, ISO 21940-11 G 2.5 at 8000 rpm: pinion e = 2.98 um, wheel e =
   * 3.73 um", "test unbalance: pinion e = 3 um", "the machine's eccentricities: pinion e = 20 um". */
  char text[512];
} gr_response_unbalance_t;

/* The response unbalance of study on its model (built from that study). */
gr_status gr_response_unbalance(const gr_study_t *study, const gr_model_t *model,
                                gr_response_unbalance_t *out, gr_error_t *err);
void gr_response_unbalance_free(gr_response_unbalance_t *u);
/* model with its unbalances replaced by u's (a shallow copy: it shares every array with model and
 * u, and must not be freed), the model gr_unbalance_response is given. */
gr_model_t gr_response_unbalance_model(const gr_model_t *model, const gr_response_unbalance_t *u);

#ifdef __cplusplus
}
#endif
#endif
