/* The arguments of each command, as the parser leaves them: commands.c binds options to their
 * fields, cmd_NAME.c reads them. */
#ifndef GR_CLI_ARGS_H
#define GR_CLI_ARGS_H

#include "gearrotor/render.h"
#include "gearrotor/simulate.h"
#include "gearrotor/solve.h"
#include "gearrotor/sweep.h"
#include "options.h"

#include <stdbool.h>

typedef struct {
  gr_cli_common_t c;
  const char *csv, *fig;
  double from, to, step;
  bool have_from, have_to, have_step;
  long count;
} campbell_args_t;

typedef struct {
  gr_cli_common_t c;
  double from, to, step;
  bool have_from, have_to, have_step;
} kv_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *csv, *fig;
  double from, to;
  bool have_from, have_to;
  long points, count;
} ucs_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *shapes;
  double speed;
  bool speed_given;
  long count;
} modes_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *out, *ext;
  long profile_points, face_slices;
} mesh_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *file, *column;
  double rate, period;
  bool have_rate, have_period;
  bool section; /* --section: one sample per forcing period */
} an_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *param, *from_text, *to_text, *step_text, *max_step_text, *probe;
  double transient, dt, tol;
  bool have_transient, no_switch;
  long periods, max_points;
} cont_args_t;

typedef struct {
  gr_cli_common_t c;
  double speed, revs, transient, settle, dt, tau;
  bool have_speed, have_revs, have_transient, have_dt, have_tau, all, two;
  long count;
} lyap_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *out;
  long mode;
  double speed;
  bool have_mode, have_speed, keep_frames, have_scale, have_transient;
  bool have_frames, have_fps, have_size, have_view; /* else the study's render section */
  long frames, fps;
  int width, height;
  gr_view view;
  double scale, transient;
  bool video;
} render_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *out, *fig, *probe;
  gr_simulate_request_t req;
  bool have_speed, have_solver, have_step, linear;
  double speed, revs, transient, step;
  bool have_revs, have_transient;
  long spr;
  bool have_spr;
  gr_solver_kind solver;
} sim_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *out, *param, *probe, *versus;
  const char *from_text, *to_text, *step_text;
  double revs, transient, dt, lyapunov_revs, lyapunov_step, section_revs;
  bool have_revs, have_transient, have_dt, have_solver, resume;
  int direction; /* 0 up, 1 down, 2 both */
  long chunk;
  gr_solver_kind solver;
  gr_section_kind section;
  gr_sweep_method method;
  gr_cli_sets_t versus_set;
} sweep_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *out, *param, *probe, *map_name, *method;
  const char *from_text, *to_text, *step_text;
  double speed_from, speed_to, speed_step, revs, transient;
  bool have_speed_from, have_speed_to, have_speed_step, have_revs, have_transient, lyapunov, resume;
  long chunk;
  bool have_chunk;
} map_args_t;

#define GR_CLI_MAX_PROBES 32

typedef struct {
  gr_cli_common_t c;
  const char *csv, *fig;
  const char *probes[GR_CLI_MAX_PROBES];
  size_t n_probes;
  double from, to, step;
  bool have_from, have_to, have_step;
  const char *grade; /* --grade, NULL: the study's */
} response_args_t;

typedef struct {
  gr_cli_common_t c;
  const char *csv, *fig, *in, *out, *kind, *grid;
  double speed, from, to;
  bool have_speed, have_from, have_to;
  long points;
} frf_args_t;

#endif
