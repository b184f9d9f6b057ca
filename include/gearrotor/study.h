/* gearrotor study: runs what a study file asks for into one result structure, and formats nothing.
 *
 * A study is a base case and its variants, and each case is analysed in full: the modes at the modes
 * speed, the Campbell diagram with every excitation order of the machine (modal.h) and the critical
 * speeds judged against the operating range (criteria.h), every sweep (with its continuation where
 * asked), and every criterion. The snapshots (time responses at chosen speeds) belong to the base.
 *
 * What the excitations reach, not a fixed count, sets how many modes are followed: the study's
 * `count` of modes and of Campbell tracks is a floor, raised until every mode below
 *   f_need = max over the lines (order x N_max x (1 + m)) / 2 pi
 * is tracked, m the widest separation margin of the line (26 % for 1X, API 684's cap above the
 * range; the order margin for the others). The Campbell range is widened in the same way to
 * [N_min / 1.16, N_max (1 + m)] when the study's is narrower, so every critical speed that a margin can
 * reach is in the diagram.
 *
 * Mode numbers are those of modal.h (flexible modes 1, 2, ... by frequency at the modes speed, rigid
 * ones R1 ...), in the modes table, the Campbell tracks, the critical speeds and the criteria alike:
 * the Campbell grid holds the modes speed so that its tracks take those numbers.
 *
 * The report module writes this result as summary.json, data files, figures and HTML (report.h). */
#ifndef GEARROTOR_STUDY_H
#define GEARROTOR_STUDY_H

#include "gearrotor/core.h"
#include "gearrotor/criteria.h"
#include "gearrotor/modal.h"
#include "gearrotor/model.h"
#include "gearrotor/orbit.h"
#include "gearrotor/simulate.h"
#include "gearrotor/study_spec.h"
#include "gearrotor/sweep.h"

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  bool quiet;           /* no progress lines on stderr */
  int jobs;             /* threads over each sweep's chunks (0 or 1: one) */
  struct gr_dist *dist; /* MPI ranks sharing the sweep chunks (sweep.h; NULL: this process alone) */
  const char *journal;  /* folder of the sweeps' finished chunks (NULL: none) */
  bool resume;          /* reuse the journal's chunks */
  const volatile sig_atomic_t *interrupt; /* nonzero: stop at the next sweep point, journal kept */
  /* Overrides of the whole study (the command line's --set), as gr_study_load_with took them: applied
   * to every variant before the variant's own changes. */
  const gr_config_override_t *set;
  size_t n_set;
} gr_study_options_t;

/* The modes, Campbell diagram and critical speeds of one case. */
typedef struct {
  bool have_modes;
  gr_modes_t modes;    /* every mode at `speed` (shapes included: the report draws them) */
  double speed;        /* rad/s */
  double *mesh_energy; /* per mode of `modes`: gr_mode_mesh_energy (NaN: rigid, or no mesh) */
  size_t n_listed;     /* flexible modes a table lists: the study's count, raised to reach f_need */
  size_t count_requested;

  bool have_campbell;
  gr_campbell_t campbell; /* tracks numbered as `modes` (gr_campbell_number) */
  gr_campbell_cover_t cover;
  double from, to;                     /* the diagram's speed range, rad/s */
  double from_requested, to_requested; /* as the study gave it (or its defaults) */
  double n_min, n_max;                 /* the operating range the critical speeds are judged against */
  double order_margin;                 /* fraction, for every line but 1X */
  gr_separation_t *separation;         /* one per campbell.critical */
  size_t top_excitation;               /* the line whose reach set f_need (index into the diagram's) */
  /* Per track of `campbell`: its smallest log decrement over the diagram's speeds, where, and the
   * onset of instability (gr_campbell_stability); and the same over the operating range */
  gr_track_stability_t *stability;
  gr_track_stability_t *stability_range;
  double campbell_seconds; /* wall time of the Campbell diagram and its separations */
} gr_study_modal_t;

/* Peaks listed per (probe, component) of an unbalance response, at most. */
#define GR_STUDY_RESPONSE_PEAKS 16

/* The linear unbalance response of one case (analyses.response; modal.h, docs/forced-response.md): the
 * response itself and, per probe and component, the peaks of |amplitude| with their API 684 half-power
 * amplification factors. */
typedef struct {
  bool have;
  double from, to, step;       /* the speeds asked for, rad/s (the last speed is at or below to) */
  double range_from, range_to; /* the operating range, rad/s */
  gr_probe_t probes[GR_MAX_RESPONSE_PROBES];
  gr_response_unbalance_t unbalance; /* what the response applies (the test unbalance or the machine's) */
  gr_unbalance_response_t r;         /* r.n_probes probes, as probes[] */
  /* peaks of probe p, component c: peaks[(p * n_components + c) * GR_STUDY_RESPONSE_PEAKS + k] for
   * k < n_peaks[p * n_components + c] */
  gr_af_peak_t *peaks;
  size_t *n_peaks;
  size_t *max_index; /* per probe: the speed index of the largest combined peak r.peak */
  /* Bearing dynamic loads: r.n_bearings = the system's bearings, in order; per bearing the speed index
   * of the largest combined load r.bearing_load_peak, and its coefficients as the linear model has them */
  size_t *bearing_max_index;
  size_t *bearing_range_max_index; /* the same inside the operating range; SIZE_MAX: no speed there */
  gr_bearing_coef_t *bearing_coef;
  double seconds; /* wall time of the response and its peaks */
} gr_study_response_t;

/* Peaks of an FRF's magnitude listed, at most. */
#define GR_STUDY_FRF_PEAKS 32

/* The frequency response function of one case (analyses.frf; modal.h gr_frf, docs/forced-response.md):
 * the curve, the modes at its speed (frf.modes) and the local maxima of |value| (of the kind asked for),
 * each beside the resonant mode (zeta < GR_FRF_RESONANT_ZETA) whose damped frequency is nearest. */
typedef struct {
  bool have;
  gr_probe_t in, out;
  gr_frf_kind kind;
  bool log_grid;
  char unit[32]; /* gr_frf_unit */
  gr_frf_t frf;
  size_t n_peaks;
  size_t peak[GR_STUDY_FRF_PEAKS]; /* sample index of each peak, ascending frequency */
  size_t
      peak_mode[GR_STUDY_FRF_PEAKS]; /* index into frf.modes of the nearest resonant mode (SIZE_MAX: none) */
} gr_study_frf_t;

/* The undamped critical-speed map of one case (analyses.ucs; modal.h gr_ucs_shafts): per shaft of the
 * model its 1X map over the stiffness values and its criticals at the bearings as built. */
typedef struct {
  bool have;
  size_t n_shafts;
  gr_ucs_t *maps, *built;
} gr_study_ucs_t;

/* Speeds of the ISO 6336-1 method B K_v curve drawn beside a speed sweep's time-response K_v. */
#define GR_STUDY_KV_GRID 401

/* ISO 6336-1:2019 method B K_v of one mesh over a speed sweep's range (gr_kv_iso6336 with
 * gr_kv_options_default at accuracy grade GR_STUDY_KV_GRADE; docs/kv-iso6336.md), for the same pair,
 * geometry and load as the time response: the drive torque carried to gear 1 of the mesh (T1 w1 =
 * T w). Speeds are the driver shaft's. */
#define GR_STUDY_KV_GRADE 6
typedef struct {
  bool have; /* false: note says why (not a speed sweep, no drive torque, ...) */
  char note[256];
  double torque;                  /* at gear 1, N m */
  double resonance_speed;         /* N_ref: the resonance speed n_E1 as driver speed, rad/s */
  double n_s;                     /* N_S: the main resonance range starts at N_S N_ref */
  double speed[GR_STUDY_KV_GRID]; /* driver speed, rad/s, evenly over the sweep's first to last point */
  double kv[GR_STUDY_KV_GRID];
  double *kv_at_point; /* the ISO K_v at each sweep point's speed (n_points), malloc'd */
} gr_study_kv_iso_t;

/* One sweep of one case. */
typedef struct {
  const gr_sweep_spec_t *spec; /* the study's (owned by the case's study) */
  bool speed;                  /* a sweep of the driver speed */
  char unit[32];               /* unit the swept values are shown in: "rpm", or the study's ("deg") */
  double display_scale;        /* swept value (rad/s or the study unit) x this = the shown value */
  double step_display;         /* the spacing in the shown unit (list: the smallest) */
  gr_sweep_t sweep;
  gr_band_t *bands;
  size_t n_bands;
  double chaotic_width; /* shown unit: each chaotic band spans its points +- half a step */
  bool have_orbits;
  gr_orbit_diagram_t orbits; /* the continued periodic orbit (spec->continuation) */
  double orbit_period_revs;
  double seconds; /* wall time of the sweep, its bands and its continuation (chunks from a journal: 0) */
  gr_study_kv_iso_t kv_iso[GR_SWEEP_MAX_MESHES]; /* per mesh of sweep.n_mesh_loads (speed sweeps) */
} gr_study_sweep_t;

/* One state map of one case (analyses.maps, docs/state-maps.md): a speed sweep per value of the map's
 * second key. Row r is rows[r], whose points are the speeds in increasing order; only each point's
 * numbers are kept (its Poincare samples and waterfall row are freed once the row is done). */
typedef struct {
  const gr_map_spec_t *spec; /* the study's (owned by the case's study) */
  char unit[32];             /* of the second key's values as written ("um"; "" = SI) */
  size_t n_rows, n_speeds;
  double *row_values; /* n_rows, in unit, increasing */
  double *speeds;     /* n_speeds, rad/s, increasing */
  gr_sweep_t *rows;   /* n_rows */
  size_t n_chunks, resumed_chunks;
  double seconds;
} gr_study_map_t;

/* The point of map m at row r and speed column k. */
static inline const gr_sweep_point_t *gr_study_map_point(const gr_study_map_t *m, size_t r, size_t k) {
  return &m->rows[r].points[k];
}

/* A critical speed of a variant set against the base's of the same line and mode number. */
typedef struct {
  size_t critical;      /* index in the variant's campbell.critical */
  size_t base_critical; /* index in the base's, SIZE_MAX when the base has none of that line and mode */
} gr_study_shift_t;

typedef struct {
  char name[GR_NAME_MAX];      /* the study's name for the base, else the variant's */
  const gr_variant_t *variant; /* NULL for the base (points into the base study) */
  gr_config_override_t set[GR_MAX_VARIANT_SETS];
  size_t n_set;
  gr_study_t study;
  gr_model_t model;
  gr_study_modal_t modal;
  gr_study_response_t response;
  gr_study_frf_t frf;
  gr_study_ucs_t ucs;
  size_t n_sweeps;
  gr_study_sweep_t sweeps[GR_MAX_SWEEPS];
  size_t n_maps;
  gr_study_map_t maps[GR_MAX_MAPS];
  /* Variants only: each sweep's bands against the base's sweep of the same name, and the critical
   * speeds against the base's. */
  gr_band_compare_t *compare[GR_MAX_SWEEPS];
  size_t n_compare[GR_MAX_SWEEPS];
  gr_study_shift_t *shifts;
  size_t n_shifts;
  size_t n_criteria, n_failed;
  gr_criterion_result_t criteria[4 * GR_MAX_CRITERIA]; /* a separation_margin gives one per line group */
  size_t failed_points;
} gr_study_case_t;

typedef struct {
  double speed; /* rad/s */
  gr_simulation_t sim;
  size_t probe, rate; /* columns of sim: the probe and its time derivative */
  int samples_per_rev;
  char label[48]; /* the state from the stroboscopic samples ("" when it could not be classified) */
  /* How the record was had: "orbit of 1 mesh period by shooting: ...; record = its cycle repeated", or
   * "simulated (why the orbit was not taken)"; "" when the forcing is not periodic (simulated). */
  char note[160];
} gr_study_snapshot_t;

typedef struct {
  char stage[160];
  double seconds;
} gr_study_timing_t;

#define GR_STUDY_MAX_TIMINGS 128

typedef struct {
  gr_study_case_t base;
  size_t n_variants;
  gr_study_case_t *variants;
  size_t n_snapshots;
  gr_study_snapshot_t snapshots[GR_MAX_SNAPSHOTS];
  size_t n_timings;
  gr_study_timing_t timings[GR_STUDY_MAX_TIMINGS];
  size_t n_criteria, n_failed; /* over every case */
  size_t failed_points;        /* sweep points that failed numerically, over every case */
  bool passed;                 /* every criterion of every case passed */
} gr_study_result_t;

/* The peak resident memory of each stage of a run (`gearrotor run`, the report included), estimated
 * from the study before its model is built (the model's size is counted, not built;
 * docs/study-format.md, `budget`). Every stage includes the shared libraries and what the stages
 * before it keep; the model's stages grow as n^2 in its DOF n (dense matrices): the build about 16 n^2
 * doubles with the reduction, the modes 19.5 n^2 with the model, each Campbell worker 16 n^2 more. */
typedef struct {
  gr_model_size_t size;   /* of the base model */
  double libraries;       /* the shared libraries, resident from the start */
  double build;           /* the base model's build (with the reduction of solver.reduction) */
  double modes;           /* the model and one complete modal solve */
  double campbell;        /* the model, the modes and the Campbell diagram's workers (0 without one) */
  double sweeps;          /* the model, the modes and the sweeps' points and workers (0 without sweeps) */
  double kept;            /* what every case keeps for the report once computed (models, modes, points) */
  double report;          /* what is kept, the renderer and the mode videos' frames and encoder */
  double peak;            /* the largest stage, variants included: the run's peak */
  const char *peak_stage; /* "the modes", "the Campbell diagram", "the sweeps", "a variant", ... */
  size_t sweep_points;    /* over all sweeps and variants */
} gr_study_memory_t;

/* jobs: the workers of each sweep. GR_E_INPUT when a model of the study (the base, a variant, a
 * sweep's extreme value) exceeds GR_MAX_MODEL_NODES, at the line that makes it so large. */
gr_status gr_study_memory(const gr_study_t *study, int jobs, gr_study_memory_t *out, gr_error_t *err);

/* The base model's build and one complete modal solve only (no sweeps, no variants): what every
 * command that builds a model needs at least. */
gr_status gr_study_model_memory(const gr_study_t *study, gr_study_memory_t *out, gr_error_t *err);

/* 90 % of the machine's physical memory: what a run may use when the study states no budget. */
double gr_study_machine_memory(void);

/* GR_E_INPUT when `need` bytes (a stage of m, or a command's own figure) exceed the study's
 * budget.memory (naming its FILE:LINE:COL) or, without one, the machine's memory (naming the
 * element_length or elements line of the largest segment when the model's dense matrices are what
 * does not fit). `what` says who needs it ("this study", "gearrotor modes"). */
gr_status gr_study_check_memory(const gr_study_t *study, const gr_study_memory_t *m, double need,
                                const char *what, gr_error_t *err);

/* What a loaded study can get wrong that only its model shows, checked before anything is computed:
 * each sweep's probe names one the model records (with the closest name when not), and with solver rk4
 * the step is within the stability limit at every snapshot speed. GR_E_INPUT at the study's line. */
gr_status gr_study_check(const gr_study_t *study, const gr_model_t *model, gr_error_t *err);

/* Loads the study, checks that its models fit (the memory of a run with one job against its budget,
 * before the model is built), builds its model, checks what gr_study_check checks and that every
 * variant loads: everything that can be wrong with the input, before anything is computed (the
 * result holds the base study and model only). */
gr_status gr_study_load(const char *study_path, gr_study_result_t *result, gr_error_t *err);
/* gr_study_load of the study with overrides applied (at most GR_MAX_VARIANT_SETS; the strings must
 * outlive the result): the base case's set, fixed in its sweeps, and given again to gr_study_compute
 * (options->set) for the variants. */
gr_status gr_study_load_with(const char *study_path, const gr_config_override_t *set, size_t n_set,
                             gr_study_result_t *result, gr_error_t *err);
/* gr_study_load_with for checking only (gearrotor check, the preflight of several studies): the same
 * validation and errors, without the reduced-model search a run's time responses need. */
gr_status gr_study_check_load(const char *study_path, const gr_config_override_t *set, size_t n_set,
                              gr_study_result_t *res, gr_error_t *err);

/* Computes a loaded study (gr_study_load). On error the result keeps what was computed (free it). */
gr_status gr_study_compute(const char *study_path, const gr_study_options_t *options,
                           gr_study_result_t *result, gr_error_t *err);

void gr_study_result_free(gr_study_result_t *result);

/* How a state map is scheduled; none of it changes a number of the map. */
typedef struct {
  int jobs;                               /* threads over each row's chunks (0 or 1: one) */
  struct gr_dist *dist;                   /* MPI ranks sharing each row's chunks (NULL: this process) */
  const char *journal;                    /* folder keeping each finished chunk (NULL: none) */
  bool resume;                            /* reuse the journal's chunks of this very map */
  const volatile sig_atomic_t *interrupt; /* nonzero: stop after the points in flight */
  const gr_config_override_t *set;        /* the case's overrides, applied before the row's key */
  size_t n_set;
  gr_sweep_progress_fn progress; /* done and total count the whole map's points; NULL: none */
  void *user;
} gr_study_map_options_t;

/* Computes state map `spec` of the study at study_path (its defaults read from `study`, loaded from that
 * file with o->set): for each value of the second key, in increasing order, a speed sweep of the study
 * with that value (gr_sweep_run with an origin, so journal, resume and MPI ranks work row by row, and the
 * same map gives the same numbers however it is scheduled). Continuation runs along the speed within a
 * row's chunks. On error *out is freed. */
gr_status gr_study_map_run(const char *study_path, const gr_study_t *study, const gr_map_spec_t *spec,
                           const gr_study_map_options_t *o, gr_study_map_t *out, gr_error_t *err);
void gr_study_map_free(gr_study_map_t *map);

/* The shown value of a swept value (rad/s -> rpm for speed). */
double gr_study_sweep_display(const gr_study_sweep_t *sweep, double value);

#ifdef __cplusplus
}
#endif
#endif
