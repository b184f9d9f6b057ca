/* gearrotor modal: complex modes of  M X'' + (C + Omega G) X' + K X = 0  and Campbell diagrams.
 *
 * Works on any gr_model_t (it reads M, K, C, G, the DOF map and per-shaft spin ratios only).
 * Modes are the eigenpairs of the first-order (state-space) form, one per conjugate pair,
 * sorted by undamped natural frequency; rigid-body modes (the null space of K) come first and
 * are flagged.
 */
#ifndef GEARROTOR_MODAL_H
#define GEARROTOR_MODAL_H

#include "gearrotor/core.h"
#include "gearrotor/model.h"

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { GR_WHIRL_FORWARD = 0, GR_WHIRL_BACKWARD, GR_WHIRL_MIXED, GR_WHIRL_NONE } gr_whirl;
typedef enum {
  GR_KIND_LATERAL = 0,
  GR_KIND_TORSIONAL,
  GR_KIND_AXIAL,
  GR_KIND_COUPLED,
  GR_KIND_RIGID
} gr_mode_kind;

const char *gr_whirl_name(gr_whirl whirl);     /* "forward", "backward", "mixed", "none" */
const char *gr_mode_kind_name(gr_mode_kind k); /* "lateral", "torsional", "axial", "coupled", "rigid" */

typedef struct {
  size_t index;    /* 1-based, in sorted order */
  double f_hz;     /* undamped natural frequency |lambda| / 2 pi */
  double wn_rad_s; /* |lambda| */
  double wd_rad_s; /* damped frequency Im(lambda) >= 0 */
  double zeta;     /* -Re(lambda) / |lambda| */
  double log_dec;  /* 2 pi zeta / sqrt(1 - zeta^2); INFINITY when overdamped */
  bool rigid;      /* rigid-body mode */
  gr_whirl whirl;
  gr_mode_kind kind;
  double share_lateral, share_torsional, share_axial; /* kinetic-energy shares, sum 1 */
  double complex lambda;
} gr_mode_t;

typedef struct {
  double speed; /* driver speed, rad/s */
  size_t n_modes;
  gr_mode_t *modes;
  size_t n_dof;
  double complex *shapes; /* n_dof x n_modes column-major; each column scaled so its largest entry is 1 */
} gr_modes_t;

/* Computes all modes at a driver speed (rad/s). */
gr_status gr_modal_solve(const gr_model_t *model, double speed, gr_modes_t *out, gr_error_t *err);
void gr_modes_free(gr_modes_t *modes);

/* Modal assurance criterion of two complex shapes of length n. */
double gr_mac(const double complex *a, const double complex *b, size_t n);

typedef enum { GR_EXCITATION_SHAFT = 0, GR_EXCITATION_MESH = 1 } gr_excitation_kind;

/* A critical speed: the driver speed where an excitation line crosses a tracked mode. */
typedef struct {
  size_t track; /* index of the tracked mode (0-based) */
  gr_excitation_kind kind;
  size_t source; /* shaft index (1X of that shaft) or mesh index */
  double order;  /* excitation frequency / driver speed */
  double speed;  /* driver speed at the crossing, rad/s */
  double f_hz;   /* mode frequency there */
} gr_critical_t;

typedef struct {
  size_t n_speeds;
  double *speeds;     /* rad/s */
  size_t n_tracks;    /* tracked (non-rigid) modes */
  double *f_hz;       /* n_tracks x n_speeds, track-major: f_hz[t * n_speeds + s] */
  double *zeta;       /* same layout */
  gr_whirl *whirl;    /* same layout */
  gr_mode_kind *kind; /* same layout */
  size_t n_critical;
  gr_critical_t *critical;
} gr_campbell_t;

/* Campbell diagram: modes at each speed (ascending), tracked between speeds by MAC, and the
 * critical speeds of the 1X line of every shaft and the mesh-order line of every mesh.
 * n_tracks: how many lowest non-rigid modes to follow. */
gr_status gr_campbell(const gr_model_t *model, const double *speeds, size_t n_speeds, size_t n_tracks,
                      gr_campbell_t *out, gr_error_t *err);
void gr_campbell_free(gr_campbell_t *c);

#ifdef __cplusplus
}
#endif
#endif
