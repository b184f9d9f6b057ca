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

#include "gearrotor/analysis.h"
#include "gearrotor/classify.h"
#include "gearrotor/config.h"
#include "gearrotor/core.h"
#include "gearrotor/model.h"
#include "gearrotor/simulate.h"
#include "gearrotor/study_spec.h"

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { GR_SWEEP_UP = 0, GR_SWEEP_DOWN = 1 } gr_sweep_direction;

/* How the Poincare samples of a point are taken. STROBE: the probe at every least common period of
 * the forcing (exact when the forcing is periodic). MAXIMA: the hyperplane d(probe)/dt = 0 crossed
 * downward (the probe's rate crossing zero, located on cubic interpolants), for forcing that has no common
 * period: ball passage at an irrational ratio to the shaft speed. AUTO picks MAXIMA exactly when the
 * forcing is not periodic (gr_forcing_is_periodic). */
typedef enum { GR_SECTION_AUTO = 0, GR_SECTION_STROBE = 1, GR_SECTION_MAXIMA = 2 } gr_section_kind;

const char *gr_section_kind_name(gr_section_kind kind); /* "auto", "stroboscopic", "maxima" */

/* How a point's steady state is found. SIMULATE: the time response through the transient revolutions
 * (the paper's method). AUTO: first the periodic orbit by shooting (gear_orbit.h) from the state the
 * point starts from; when Newton converges and the orbit attracts so fast that the transient would
 * have reached it (max |mu|^(forcing periods of the transient) <= 1e-3), the point is that orbit:
 * one revolution of it is integrated and the recorded revolutions repeat it. Points where shooting
 * fails or the orbit is unstable or slow to attract are simulated, so quasi-periodic and chaotic
 * motion and coexisting attractors are found as before. Needs periodic forcing and stroboscopic
 * sections; otherwise AUTO simulates. */
typedef enum { GR_SWEEP_METHOD_AUTO = 0, GR_SWEEP_METHOD_SIMULATE = 1 } gr_sweep_method;

const char *gr_sweep_method_name(gr_sweep_method method); /* "auto", "simulate" */
/* "auto" or "simulate" (also "orbit" for auto); false for anything else. */
bool gr_sweep_method_parse(const char *text, gr_sweep_method *out);

/* Builds the study and model of one value of a swept study parameter (gr_sweep_param_build is the
 * one for study keys). Whatever it fills is freed by the sweep with gr_model_free / gr_study_free. */
typedef struct {
  gr_status (*build)(void *user, double value, gr_study_t *study, gr_model_t *model, gr_error_t *err);
  void *user;
} gr_sweep_builder_t;

/* The MPI ranks of one program (distribute.c); NULL or one rank: this process alone. */
typedef struct gr_dist gr_dist_t;

/* Where a sweep's system and model come from (a study file and the overrides applied to it, and for
 * a study key the key): what another process needs to rebuild them, and what a journal is keyed by. */
struct gr_sweep_param;

typedef struct {
  double from, to, step; /* the swept value: driver speed in rad/s without a builder, else the builder's
                            unit; from <= to, step > 0 (the direction sets the order) */
  gr_sweep_direction direction;
  double transient_revs;
  double revs;
  int samples_per_rev;  /* raised by gr_sweep_samples_per_rev where the mesh frequency needs it */
  char probe[96];       /* probe name, e.g. "pinion.y" (default "mesh.dte") */
  size_t chunk_size;    /* points per chunk (default 8) */
  const double *values; /* a list of values, increasing, instead of from/to/step (NULL: the range) */
  size_t n_values;
  int jobs; /* threads that run chunks (0 or 1: the calling thread only); the numbers do
               not depend on it: every chunk starts from the static equilibrium */
  gr_solver_options_t solver;
  gr_section_kind section;
  gr_sweep_method method;  /* AUTO (default): periodic orbits by shooting where they attract */
  double section_revs;     /* > 0: stroboscopic samples every this many driver revolutions (rounded to a
                              whole number) instead of the least common forcing period */
  double lyapunov_revs;    /* > 0: lambda1 by the tangent method over this many revolutions after the
                              recorded ones (costs ~10x a plain run of the same length); 0: not computed */
  double lyapunov_step;    /* RK4 step of the tangent run, s (0: the gear_lyapunov default) */
  size_t waterfall_bins;   /* spectrum bins kept per point for the waterfall (0: 256) */
  double waterfall_orders; /* the waterfall spans 0 .. this many driver orders (0: 2.5 x the highest
                              mesh order, or 10 without a mesh) */
  /* Scheduling and durability; none of it changes a number of the result. */
  const struct gr_sweep_param *origin; /* NULL: sys and model exist only here (no MPI, no journal) */
  gr_dist_t *dist;                     /* with origin: chunk j runs on rank j mod size */
  const char *journal; /* with origin: folder where each finished chunk is kept durably (NULL: none) */
  bool resume;         /* reuse the journal's chunks of this very sweep (same study text and request) */
  const volatile sig_atomic_t *interrupt; /* nonzero: stop after the points in flight (GR_E_IO) */
  bool spill; /* move each finished chunk's Poincare samples and waterfall rows to a temporary file, so
                 that memory holds only the chunks in flight (read them with gr_sweep_point_samples) */
} gr_sweep_request_t;

/* A request from the study's solver and simulate sections, sweeping from..to with step. */
gr_sweep_request_t gr_sweep_request_default(const gr_study_t *study, double from, double to, double step);
/* The same with what a study's sweep spec (a sweep, or a map's rows) sets per point: its revs,
 * transient_revs, probe, lyapunov (lambda1 over 40 revolutions), method and chunk. */
gr_sweep_request_t gr_sweep_request_from_spec(const gr_study_t *study, const gr_sweep_spec_t *spec,
                                              double from, double to, double step);

#define GR_SWEEP_PEAKS 4

/* Gear loads of a sweep point (docs/gear-loads.md). Every point records, beside its probe, each mesh's
 * tooth-normal force and contact state and each bearing's radial force (fx, fy) at the recorded
 * instants, and keeps these statistics of them. At most GR_SWEEP_MAX_MESHES meshes and
 * GR_SWEEP_MAX_BEARINGS bearings are recorded, the first ones of the system in its order; the sweep says
 * how many (gr_sweep_t.n_mesh_loads, n_bearing_loads). A failed point has NaN everywhere. */
#define GR_SWEEP_MAX_MESHES   4
#define GR_SWEEP_MAX_BEARINGS 8

typedef struct {
  /* Over the recorded revolutions: mean and RMS over the samples of whole forcing periods (the record's
   * last sample, which repeats the first phase, left out); max and min over every sample. N. */
  double mean, max, min;
  double rms_dynamic;         /* RMS of F - mean, N */
  double static_force;        /* F of the static equilibrium the time response starts from (the model's mean
                                 mesh stiffness, the mesh closed on its drive flank), N; the same at every
                                 point of one model */
  double kv;                  /* time-response dynamic factor: max / static_force */
  double separation_fraction; /* share of the samples with the teeth apart (contact 0) */
  double back_flank_fraction; /* share of the samples on the back flank (contact -1) */
} gr_mesh_load_t;

typedef struct {
  double peak;        /* largest radial load |F| = hypot(fx, fy) over every recorded sample, N */
  double rms;         /* RMS of |F| (not about its mean) over the samples of whole forcing periods, N */
  double static_load; /* |F| of the static equilibrium (the bearing's in-contact stiffness), N */
} gr_bearing_load_t;

typedef struct {
  double value;                   /* the swept value (as in the request) */
  double speed;                   /* driver speed of the point, rad/s */
  gr_status status;               /* GR_OK, or the failure of this point */
  char message[512];              /* the failure, with the operating point and time */
  double mean, rms, peak_to_peak; /* of the probe over the recorded revolutions */
  double min, max;                /* extremes of the recorded probe (NaN when the point failed) */
  gr_section_kind section;        /* how the Poincare samples were taken (never AUTO) */
  double section_period_revs;     /* STROBE: driver revolutions between samples; MAXIMA: 0 */
  size_t n_strobe;
  double *strobe;                 /* the Poincare samples of the probe */
  double *strobe_rate;            /* and of its time derivative (a 2-D Poincare map), NULL if it has none */
  gr_state_label label;           /* from all indicators (classify.h) */
  size_t period;                  /* N of a period-N motion, else 0 */
  double lambda1;                 /* largest Lyapunov exponent, 1/s (NaN: not computed or failed) */
  double k01;                     /* 0-1 test K on the Poincare samples (NaN: fewer than 64) */
  double harmonic_power_fraction; /* of the probe's spectrum on the grid f_section / N */
  size_t n_peaks;
  gr_peak_t peaks[GR_SWEEP_PEAKS]; /* largest spectral peaks, named against the forcing frequencies */
  double waterfall_df;             /* Hz per waterfall bin */
  double *waterfall;               /* waterfall_bins amplitudes (the largest spectrum bin in each) */
  char evidence[256];              /* the classifier's one-line summary */
  bool from_orbit;                 /* the steady state came from shooting (method AUTO), not a transient */
  double wall_seconds;
  size_t n_mesh_loads, n_bearing_loads; /* as the sweep's (0 when the point has no record at all) */
  gr_mesh_load_t mesh_loads[GR_SWEEP_MAX_MESHES];
  gr_bearing_load_t bearing_loads[GR_SWEEP_MAX_BEARINGS];
} gr_sweep_point_t;

typedef struct {
  size_t n_points;
  gr_sweep_point_t *points; /* in visiting order */
  char probe[96];
  char unit[8];
  char rate_unit[8];         /* of the probe's derivative, "" if it has none */
  double strobe_period_revs; /* driver revolutions between stroboscopic samples at the first point */
  size_t waterfall_bins;
  size_t n_chunks, resumed_chunks; /* chunks of the sweep, and those this process read from the journal */
  struct gr_sweep_spill *spill;    /* where spilled samples are kept (NULL: all in memory) */
  /* The meshes and bearings whose loads every point keeps (gr_mesh_load_t), named as the system names
   * them: the first min(n, GR_SWEEP_MAX_...) of the study's system. */
  size_t n_mesh_loads, n_bearing_loads;
  char mesh_names[GR_SWEEP_MAX_MESHES][GR_NAME_MAX];
  char bearing_names[GR_SWEEP_MAX_BEARINGS][GR_NAME_MAX];
} gr_sweep_t;

/* The Poincare samples, their rates (NULL when the probe has none) and the waterfall row (NULL for a
 * failed point) of point k, from memory or read back from the spill file (gr_sweep_request_t.spill).
 * The pointers stay valid until the next call on the same sweep or gr_sweep_free. */
gr_status gr_sweep_point_samples(const gr_sweep_t *sweep, size_t k, const double **strobe,
                                 const double **rate, const double **waterfall, gr_error_t *err);

/* Driver revolutions of the least common period of the periodic forcing: 1 when only the driver
 * and the mesh force the system (the mesh period divides a driver revolution), z2/gcd(z1, z2) per
 * mesh when the driven gear carries unbalance (40/50 teeth: 5 revolutions). Torque ripple and
 * excitations of rational driver order a/b (lowest terms) join with b revolutions (orders 1 and 1.5:
 * 2); fixed frequencies are left out here (see gr_forcing_period_revs_at). */
double gr_forcing_period_revs(const gr_system_t *sys, const gr_model_t *model);

/* The same at driver speed `speed` (rad/s), fixed frequencies included: a fixed frequency f is
 * commensurate when f / f_driver is a fraction a/b with b <= 16 (within 1e-9 relative), and then
 * joins with b revolutions. 0 when the forcing is not periodic at that speed. */
double gr_forcing_period_revs_at(const gr_system_t *sys, const gr_model_t *model, double speed);

/* Driver revolutions between stroboscopic samples at driver speed `speed` (rad/s): the period with
 * the fixed frequencies where they are commensurate there (gr_forcing_period_revs_at), else the period
 * without them (gr_forcing_period_revs), which a sweep point then does not strobe at (its sections are
 * the probe's maxima). What snapshots and a sweep's header use, so that they agree with the points. */
double gr_forcing_strobe_revs(const gr_system_t *sys, const gr_model_t *model, double speed);

/* The true least period, for periodic orbits: 1 / gcd(mesh orders) revolution (1/z1: one mesh period)
 * when no unbalance acts, else gr_forcing_period_revs (sweeps keep that one: one sample a revolution). */
double gr_forcing_least_period_revs(const gr_system_t *sys, const gr_model_t *model);

/* The period, in driver revolutions, of what changes the linearised forces with time: the mesh
 * stiffness and transmission error, 1 / gcd(mesh orders) (unbalance and torques are additive forces).
 * 0 when there is none or it is not periodic (no mesh, a mesh order that is not whole, ball passage). */
double gr_forcing_coefficient_period_revs(const gr_system_t *sys, const gr_model_t *model);

/* False when some forcing has no common period with the shafts: a ball bearing's varying compliance
 * turns at n_balls x the cage speed, an irrational multiple of the shaft speed in general. */
bool gr_forcing_is_periodic(const gr_system_t *sys, const gr_model_t *model);
/* The same at driver speed `speed` (rad/s): a fixed-frequency excitation or ripple is periodic with
 * the shafts only where it is commensurate (gr_forcing_period_revs_at); gr_forcing_is_periodic, which
 * has no speed, counts every fixed frequency as breaking the period. Orders that are not fractions
 * with denominators up to 1000 (and periods beyond 1e5 revolutions) are not periodic either. */
bool gr_forcing_is_periodic_at(const gr_system_t *sys, const gr_model_t *model, double speed);
/* Whether some torque ripple or excitation has a fixed frequency (its period in revolutions then
 * changes with speed: no orbit continues through it). */
bool gr_forcing_has_fixed_frequency(const gr_model_t *model);

/* The forcing frequencies at driver speed `speed` (rad/s) under the names spectra use: f_r1, f_r2, ...
 * (shaft speeds, by shaft order), f_m (or f_m1, f_m2 ...: mesh frequencies), f_vc (ball passage of
 * ball bearings, f_vc1 ... when they differ), then one line per torque ripple component (drive1,
 * drive2, ... load1, ...: item n of drive.harmonics / load.harmonics) and per excitation (its name).
 * Writes at most cap entries; returns how many. The names point into static storage or into the
 * model (valid while it lives). */
size_t gr_forcing_frequencies(const gr_system_t *sys, const gr_model_t *model, double speed,
                              gr_base_freq_t *bases, size_t cap);

/* Samples per driver revolution a sweep records: the requested number, doubled until twice the
 * highest mesh frequency lies below the Nyquist frequency with a margin (>= 5 x the mesh order), so
 * that f_m and 2 f_m appear in the spectra instead of their aliases. */
int gr_sweep_samples_per_rev(const gr_model_t *model, int requested);

/* Called after each point, from the thread that ran it (one call at a time; with several jobs the
 * points arrive out of order and `done` counts them); return nonzero to stop. */
typedef int (*gr_sweep_progress_fn)(void *user, size_t done, size_t total, const gr_sweep_point_t *point);

/* Runs a sweep. builder NULL: a speed sweep of study and model. Otherwise each point's study and model
 * come from the builder (study and model then only give the defaults of the request); continuation
 * carries the state from point to point while the number of DOF stays the same. */
gr_status gr_sweep_run(const gr_study_t *study, const gr_model_t *model, const gr_sweep_builder_t *builder,
                       const gr_sweep_request_t *req, gr_sweep_progress_fn progress, void *user,
                       gr_sweep_t *out, gr_error_t *err);
void gr_sweep_free(gr_sweep_t *sweep);

/* Removes a journal folder (gr_sweep_request_t.journal) with the chunk files in it. */
void gr_sweep_journal_remove(const char *dir);

/* A study key as the swept parameter: each value v becomes the override key = "v unit" of the study
 * file (config.h), and the system and model are built from it. Keys separated by commas all take the
 * value ("gears.pinion.helix_angle,gears.wheel.helix_angle"). unit is the text written after the
 * number ("um", "deg"; "" = SI). */
typedef struct gr_sweep_param {
  const char *study_path; /* borrowed: outlives the sweep; a path of any length */
  char key[256];          /* "" with origin of a speed sweep: only the fixed overrides apply */
  char unit[32];
  const gr_config_override_t *fixed; /* applied first, at every point (e.g. a variant's settings) */
  size_t n_fixed;
} gr_sweep_param_t;

gr_status gr_sweep_param_build(void *param, double value, gr_study_t *study, gr_model_t *model,
                               gr_error_t *err);

/* ---------------------------------------------------------------------------------------------------
 * MPI (OpenMPI): rank 0 runs the program, the other ranks serve the sweeps it distributes
 * ------------------------------------------------------------------------------------------------- */

/* Joins the MPI job when the process was launched by mpirun (OMPI_COMM_WORLD_SIZE set); otherwise
 * sets *out NULL and never touches MPI. */
gr_status gr_dist_start(gr_dist_t **out, gr_error_t *err);
int gr_dist_rank(const gr_dist_t *dist); /* 0 for NULL */
int gr_dist_size(const gr_dist_t *dist); /* 1 for NULL */
/* Ranks sharing this machine (OMPI_COMM_WORLD_LOCAL_SIZE), so threads per rank can split the cores. */
int gr_dist_local_size(const gr_dist_t *dist);
/* Ranks > 0: runs the chunks rank 0 sends until it finishes; returns rank 0's exit status. */
int gr_dist_serve(gr_dist_t *dist);
/* Rank 0: releases the serving ranks with the exit status. Every rank: leaves MPI and frees dist.
 * Returns the status to exit with (the same on every rank). NULL: returns status. */
int gr_dist_finish(gr_dist_t *dist, int status);

/* ---------------------------------------------------------------------------------------------------
 * Band tables (the paper's Table 3) and comparisons of two sweeps (its Tables 4 and 5)
 * ------------------------------------------------------------------------------------------------- */

typedef struct {
  double from, to;      /* swept values of the first and last point of the band */
  gr_state_label label; /* shared by every point of the band */
  size_t period;        /* period-N (the same N throughout), 0 otherwise */
  bool failed;          /* a band of failed points */
  size_t n_points;
  double rms_min, rms_max;
  char dominant[128]; /* the most frequent names of the largest peaks, e.g. "f_m, 2 f_m"; "broadband" */
} gr_band_t;

/* Merges consecutive points (in increasing value; a sweep visited downward is read backward) with the
 * same label and period into bands. *bands is malloc'd (free()). */
gr_status gr_sweep_bands(const gr_sweep_t *sweep, gr_band_t **bands, size_t *n_bands, gr_error_t *err);

/* One row of a comparison: a range where both sweeps keep one label each. */
typedef struct {
  double from, to;
  gr_state_label label_a, label_b;
  size_t period_a, period_b;
  bool failed_a, failed_b;
  double rms_a, rms_b; /* mean RMS over the range's points */
} gr_band_compare_t;

/* Compares two sweeps over the same values (each value of a must appear in b within 1e-9 relative; a
 * value missing from b is an error naming it). Consecutive values with the same pair of labels are
 * merged. *rows is malloc'd (free()). */
gr_status gr_sweep_compare(const gr_sweep_t *a, const gr_sweep_t *b, gr_band_compare_t **rows, size_t *n_rows,
                           gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
