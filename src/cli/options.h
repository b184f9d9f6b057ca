/* The command line's options: one table (options.c) defines each option once, with its name, the
 * old spellings it still accepts, its short letter, the kind of value it takes, the metavar and help
 * text its --help line shows and the default it states. Each command lists the options of the table
 * it takes (gr_cli_spec_t); the parser, the "did you mean" of a mistyped option and every command's
 * list of options in --help are all made from that one table.
 *
 * An option with the same name but another meaning in another command ("--out" a folder in sweep, a
 * file in simulate; "--step" the range's step in sweep, the first continuation step in continue) is
 * its own entry: a command never takes two entries of one name, and an alias never stands for an
 * option when the command takes another option of that name (the command's own name comes first). */
#ifndef GR_CLI_OPTIONS_H
#define GR_CLI_OPTIONS_H

#include "gearrotor/config.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* The options of the table. GR_OPT_ARG is no option: a positional argument given to the handler. */
typedef enum {
  GR_OPT_ARG = 0,
  /* common: the parser handles these itself (gr_cli_common_t) */
  GR_OPT_SET,
  GR_OPT_JSON,
  GR_OPT_QUIET,
  GR_OPT_JOBS,
  /* the operating point and the time integration */
  GR_OPT_SPEED,
  GR_OPT_SOLVER,
  GR_OPT_DT,
  GR_OPT_RK4_DT,
  GR_OPT_REVS,
  GR_OPT_TRANSIENT_REVS,
  GR_OPT_PROBE,
  /* parameter ranges */
  GR_OPT_PARAM,
  GR_OPT_FROM,
  GR_OPT_TO,
  GR_OPT_SWEEP_STEP,
  GR_OPT_CONTINUE_STEP,
  GR_OPT_SPEED_FROM,
  GR_OPT_SPEED_TO,
  GR_OPT_SPEED_STEP,
  /* run */
  GR_OPT_RUN_OUT,
  GR_OPT_JUNIT,
  GR_OPT_RESUME,
  /* check */
  /* modes */
  GR_OPT_MODES_COUNT,
  GR_OPT_SHAPES,
  /* campbell */
  GR_OPT_CAMPBELL_COUNT,
  GR_OPT_CAMPBELL_CSV,
  GR_OPT_CAMPBELL_FIG,
  /* simulate */
  GR_OPT_SAMPLES_PER_REV,
  GR_OPT_LINEAR,
  GR_OPT_SIMULATE_OUT,
  GR_OPT_SIMULATE_FIG,
  /* sweep */
  GR_OPT_DIRECTION,
  GR_OPT_VERSUS,
  GR_OPT_VERSUS_SET,
  GR_OPT_SECTION,
  GR_OPT_SECTION_REVS,
  GR_OPT_LYAPUNOV,
  GR_OPT_LYAPUNOV_STEP,
  GR_OPT_CHUNK,
  GR_OPT_METHOD,
  GR_OPT_SWEEP_OUT,
  /* continue */
  GR_OPT_PERIODS,
  GR_OPT_MAX_STEP,
  GR_OPT_MAX_POINTS,
  GR_OPT_TOL,
  GR_OPT_NO_SWITCH,
  /* analyze */
  GR_OPT_COLUMN,
  GR_OPT_RATE,
  GR_OPT_PERIOD,
  GR_OPT_SECTION_SAMPLES,
  /* lyapunov */
  GR_OPT_LYAP_COUNT,
  GR_OPT_ALL,
  GR_OPT_LYAP_REVS,
  GR_OPT_SETTLE_REVS,
  GR_OPT_TAU_REVS,
  GR_OPT_TWO_TRAJECTORY,
  /* render */
  GR_OPT_MODE,
  GR_OPT_ODS_SPEED,
  GR_OPT_RENDER_OUT,
  GR_OPT_KEEP_FRAMES,
  GR_OPT_FRAMES,
  GR_OPT_FPS,
  GR_OPT_SIZE,
  GR_OPT_VIEW,
  GR_OPT_SCALE,
  /* mesh */
  GR_OPT_MESH_OUT,
  GR_OPT_FORMAT,
  GR_OPT_PROFILE_POINTS,
  GR_OPT_FACE_SLICES,
  /* response, frf */
  GR_OPT_RESPONSE_PROBE,
  GR_OPT_RESPONSE_STEP,
  GR_OPT_RESPONSE_GRADE,
  GR_OPT_FORCED_CSV,
  GR_OPT_FRF_IN,
  GR_OPT_FRF_OUT,
  GR_OPT_FRF_FROM,
  GR_OPT_FRF_TO,
  GR_OPT_FRF_POINTS,
  GR_OPT_FRF_KIND,
  GR_OPT_FRF_GRID,
  GR_OPT_FORCED_FIG,
  /* ucs */
  GR_OPT_UCS_FROM,
  GR_OPT_UCS_TO,
  GR_OPT_UCS_POINTS,
  GR_OPT_UCS_COUNT,
  GR_OPT_UCS_CSV,
  GR_OPT_UCS_FIG,
  /* map */
  GR_OPT_MAP_SPEED_FROM,
  GR_OPT_MAP_SPEED_TO,
  GR_OPT_MAP_SPEED_STEP,
  GR_OPT_MAP_NAME,
  GR_OPT_MAP_LYAPUNOV,
  GR_OPT_MAP_OUT,
  GR_OPT_COUNT_
} gr_opt_id;

/* What an option's value is, and how the parser checks it before the command sees it. */
typedef enum {
  GR_ARG_FLAG,   /* no value */
  GR_ARG_TEXT,   /* any text */
  GR_ARG_PATH,   /* a file or folder name: not empty */
  GR_ARG_SPEED,  /* a speed: bare numbers rpm, or with a unit; value.number in rad/s */
  GR_ARG_COUNT,  /* a whole number from min to max; value.count */
  GR_ARG_NUMBER, /* a finite number >= min (> min when open); value.number */
  GR_ARG_SET     /* KEY=VALUE, a study override */
} gr_arg_kind;

typedef struct {
  gr_opt_id id;
  const char *name;    /* "--dt" */
  const char *aliases; /* old spellings still taken, space-separated ("--step"), or NULL */
  char letter;         /* 'o' for "-o", or 0 */
  gr_arg_kind kind;
  const char *metavar; /* "S" (NULL for a flag) */
  const char *help;    /* what it does, one paragraph (wrapped by the help printer) */
  const char *dflt;    /* the default stated in --help, or NULL */
  double min, max;     /* GR_ARG_COUNT: the range; GR_ARG_NUMBER: min and, when max > 0, the cap */
  bool open;           /* GR_ARG_NUMBER: value > min rather than >= min */
} gr_cli_option_t;

/* The table's entry of an option. */
const gr_cli_option_t *gr_cli_option(gr_opt_id id);

#define GR_CLI_MAX_SETS  32
#define GR_CLI_MAX_FILES 64

/* Overrides given on the command line: the strings of each live here (the values in argv). */
typedef struct {
  gr_config_override_t set[GR_CLI_MAX_SETS];
  char key[GR_CLI_MAX_SETS][256];
  size_t n;
} gr_cli_sets_t;

/* Adds "KEY=VALUE" of option opt to sets; a usage error of cmd (false) when malformed or too many. */
bool gr_cli_add_set(const char *cmd, const char *opt, const char *text, gr_cli_sets_t *sets);

/* What every command may take, filled by the parser: the --set overrides, --json, --quiet, --jobs (0:
 * not given) and the study files (positional arguments, for a command whose spec has max_files > 0). */
typedef struct {
  gr_cli_sets_t sets;
  bool json, quiet;
  long jobs;
  const char *files[GR_CLI_MAX_FILES];
  size_t n_files;
} gr_cli_common_t;

/* A parsed value: the text as given and, by the option's kind, its number or count. */
typedef struct {
  const char *text;
  double number;
  long count;
} gr_cli_value_t;

/* Called for each option of the command that is not common (and each positional argument as
 * GR_OPT_ARG when the spec takes no files): returns 0 or the exit status of the usage error it
 * printed. opt is the option as typed (an alias or "-o" included). */
typedef int (*gr_cli_handler_t)(void *user, gr_opt_id id, const char *opt, const gr_cli_value_t *value);

/* Where the parser stores a command's own option in its arguments (the handler's user): the value at
 * field `at`, typed by the option's kind (a flag: bool true; text and paths: const char *; speeds and
 * numbers: double; counts: long), and, when has_given, true at the bool at given_at. Options bound so
 * need no code in the command; the handler gets the rest. */
typedef enum { GR_BIND_BOOL, GR_BIND_TEXT, GR_BIND_DOUBLE, GR_BIND_LONG } gr_bind_type;
typedef struct {
  gr_opt_id id;
  gr_bind_type type;
  size_t at, given_at;
  bool has_given;
} gr_cli_bind_t;

/* The offset of field f of T, which must be of type `type` (a compile error otherwise). */
#define GR__FIELD(T, f, type)                                                                                \
  (offsetof(T, f) + 0 * sizeof(char[_Generic(((T *)0)->f, type : 1, default : -1)]))
#define GR_BIND_TEXT(T, id, f)                                                                               \
  { (id), GR_BIND_TEXT, GR__FIELD(T, f, const char *), 0, false }
#define GR_BIND_FLAG(T, id, f)                                                                               \
  { (id), GR_BIND_BOOL, GR__FIELD(T, f, bool), 0, false }
#define GR_BIND_DOUBLE(T, id, f)                                                                             \
  { (id), GR_BIND_DOUBLE, GR__FIELD(T, f, double), 0, false }
#define GR_BIND_LONG(T, id, f)                                                                               \
  { (id), GR_BIND_LONG, GR__FIELD(T, f, long), 0, false }
#define GR_BIND_DOUBLE_GIVEN(T, id, f, given)                                                                \
  { (id), GR_BIND_DOUBLE, GR__FIELD(T, f, double), GR__FIELD(T, given, bool), true }
#define GR_BIND_LONG_GIVEN(T, id, f, given)                                                                  \
  { (id), GR_BIND_LONG, GR__FIELD(T, f, long), GR__FIELD(T, given, bool), true }

typedef struct {
  const char *name;          /* the command */
  const char *usage;         /* the usage line(s) and the intro, hand-written, ending with a blank line */
  const char *options_title; /* the heading of the options list ("Options:" when NULL) */
  const gr_opt_id *options;  /* the options it takes, in the order its --help lists them */
  size_t n_options;
  const char *trailer;         /* after the options (probes, examples, ...), or NULL */
  size_t min_files, max_files; /* study files it takes (max 0: positional arguments go to the handler) */
  const gr_cli_bind_t *binds;  /* where its own options are stored (the others go to the handler) */
  size_t n_binds;
} gr_cli_spec_t;

/* Parses argv[1..argc-1] by the spec: help (-h, --help) prints the command's help and returns -1;
 * a usage error is printed and returns GR_EXIT_USAGE (or the handler's status); 0 otherwise. */
int gr_cli_parse(const gr_cli_spec_t *spec, int argc, char **argv, gr_cli_common_t *common,
                 gr_cli_handler_t handler, void *user);

/* Prints the command's help: its usage and intro, its options from the table, its trailer. */
void gr_cli_print_help(const gr_cli_spec_t *spec, FILE *out);

/* Whether the command takes the option. */
bool gr_cli_takes(const gr_cli_spec_t *spec, gr_opt_id id);

#endif
