/* Shared pieces of the gearrotor command-line front end. */
#ifndef GR_CLI_H
#define GR_CLI_H

#include "gearrotor/config.h"
#include "gearrotor/core.h"
#include "gearrotor/model.h"
#include "gearrotor/study_spec.h"
#include "gearrotor/sweep.h"

#include "options.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* Exit status for wrong command-line usage (same class as bad input). */
#define GR_EXIT_USAGE 2

typedef struct {
  const char *name;
  const char *summary;
  const gr_cli_spec_t *spec; /* its options and help */
  int (*run)(int argc, char **argv);
} gr_cli_command_t;

int gr_cli_check(int argc, char **argv);
int gr_cli_modes(int argc, char **argv);
int gr_cli_campbell(int argc, char **argv);
int gr_cli_kv(int argc, char **argv);
int gr_cli_ucs(int argc, char **argv);
int gr_cli_static(int argc, char **argv);
int gr_cli_run(int argc, char **argv);
int gr_cli_simulate(int argc, char **argv);
int gr_cli_sweep(int argc, char **argv);
int gr_cli_map(int argc, char **argv);
int gr_cli_continue(int argc, char **argv);
int gr_cli_analyze(int argc, char **argv);
int gr_cli_lyapunov(int argc, char **argv);
int gr_cli_render(int argc, char **argv);
int gr_cli_mesh(int argc, char **argv);
int gr_cli_response(int argc, char **argv);
int gr_cli_frf(int argc, char **argv);

extern const gr_cli_spec_t gr_cli_check_spec;
extern const gr_cli_spec_t gr_cli_modes_spec;
extern const gr_cli_spec_t gr_cli_campbell_spec;
extern const gr_cli_spec_t gr_cli_kv_spec;
extern const gr_cli_spec_t gr_cli_ucs_spec;
extern const gr_cli_spec_t gr_cli_static_spec;
extern const gr_cli_spec_t gr_cli_run_spec;
extern const gr_cli_spec_t gr_cli_simulate_spec;
extern const gr_cli_spec_t gr_cli_sweep_spec;
extern const gr_cli_spec_t gr_cli_map_spec;
extern const gr_cli_spec_t gr_cli_continue_spec;
extern const gr_cli_spec_t gr_cli_analyze_spec;
extern const gr_cli_spec_t gr_cli_lyapunov_spec;
extern const gr_cli_spec_t gr_cli_render_spec;
extern const gr_cli_spec_t gr_cli_mesh_spec;
extern const gr_cli_spec_t gr_cli_response_spec;
extern const gr_cli_spec_t gr_cli_frf_spec;

/* gearrotor's data folder (templates/, examples/, assets/; docs/architecture.md, "Install layout"):
 * GEARROTOR_DATA_DIR, else GR_DATA_FROM_BIN (../share/gearrotor) from the folder of the running binary
 * (/proc/self/exe), never the source tree. malloc'd; NULL when the binary's folder is unknown. */
char *gr_cli_data_dir(void);
/* The file or folder relative in the data folder, or the value of the environment variable env_name
 * when set and not empty (GEARROTOR_DEFAULT_STUDY, GEARROTOR_TEMPLATES). malloc'd; NULL (said on stderr)
 * when there is no data folder; a note on stderr when the path does not exist. */
char *gr_cli_data_path(const char *env_name, const char *relative);
/* Path of the study shipped as the default job (gr_cli_data_path of examples/quick-review.yaml). */
char *gr_cli_default_study(void);

/* Prints an error report (every line prefixed by "gearrotor: " unless it already names a file). */
void gr_cli_report(const gr_error_t *err);

/* Whether a --param names the driver speed ("speed", "operating.speed"). */
bool gr_cli_is_speed_param(const char *param);
/* A range value "20", "20 um" or "20um": the number and the unit text after it; a usage error of
 * command naming opt otherwise. */
bool gr_cli_split_value(const char *command, const char *opt, const char *text, double *v, char *unit,
                        size_t len);
/* The unit a study writes after the number of a key ("40 um" -> "um"; of the first key when several,
 * comma-separated, take the value); "" when it writes none. */
void gr_cli_study_unit(const char *file, const char *keys, char *unit, size_t len);

/* Runs a command that distributes sweeps over MPI ranks: under mpirun every rank but 0 serves the
 * sweeps of rank 0's command, and all exit with rank 0's status; without mpirun it is command alone. */
int gr_cli_distributed(int argc, char **argv, int (*command)(int argc, char **argv, gr_dist_t *dist));

/* What a command does with the model it loads: nothing, modal work (modes, Campbell, static: no
 * reduced model is searched), or time responses (the reduced model the study asks for). */
typedef enum { GR_CLI_NO_MODEL, GR_CLI_MODAL_MODEL, GR_CLI_TIME_MODEL } gr_cli_model_use;

/* Loads a study with the command line's overrides (sets: NULL or none for the file as it is) and
 * builds its model for use; prints errors (naming each override as "--set KEY=VALUE"); returns the
 * exit status (0 on success). The one place the commands load a study. */
int gr_cli_load(const char *path, const gr_cli_sets_t *sets, gr_study_t *study, gr_model_t *model,
                gr_cli_model_use use);

/* Parses "KEY=VALUE" of a --set option into an override; key (key_len bytes) holds the key. Prints a
 * usage error and returns false when malformed. */
bool gr_cli_parse_set(const char *cmd, const char *opt, const char *text, char *key, size_t key_len,
                      gr_config_override_t *out);

/* gr_study_build_model once the model's build and one modal solve are known to fit the study's budget
 * or, without one, the machine (GR_E_INPUT at the budget's or the element_length line otherwise). */
gr_status gr_cli_build_model(const gr_study_t *study, gr_cli_model_use use, gr_model_t *model,
                             gr_error_t *err);

/* The threads of a command's parallel work: --jobs when given, else the cores (shared among the MPI
 * ranks of this machine under mpirun). */
int gr_cli_jobs(long given, const gr_dist_t *dist);

/* Set by SIGINT/SIGTERM once gr_cli_catch_interrupts has run: the sweeps stop at their next point and
 * the command removes what it had half written. (A signal handler can reach nothing else, hence
 * file scope.) */
extern volatile sig_atomic_t gr_cli_interrupted;
void gr_cli_catch_interrupts(void);

/* Parses a speed option: a bare number is rpm; a unit is allowed ("314 rad/s", "50 Hz" is not).
 * Returns false and prints an error naming the option when invalid. */
bool gr_cli_parse_speed(const char *option, const char *text, double *rad_s);

/* Parses a positive integer option. */
bool gr_cli_parse_count(const char *option, const char *text, long min, long max, long *value);

/* Prints "gearrotor CMD: error: ..." and a hint to --help; returns GR_EXIT_USAGE. */
int gr_cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Output files follow the core's output rules (core.h: a temporary beside the target renamed into
 * place when complete, a device written in place, a link followed, a folder refused), so a failed run
 * never leaves a file that looks whole and never replaces what is not a file. Both print the error
 * (naming cmd and path): gr_cli_out_open returns NULL, gr_cli_out_commit 4 (it always ends out). */
FILE *gr_cli_out_open(const char *cmd, const char *path, gr_out_t *out);
int gr_cli_out_commit(const char *cmd, gr_out_t *out);
/* Before the work: whether the file output path (or, for a figure, BASE.png and BASE.svg; for a folder,
 * a folder replaceable() accepts) can be written. Prints the error and returns 4 when not, 0 when it
 * can (or path is NULL: no such output). */
int gr_cli_out_check(const char *cmd, const char *path);
int gr_cli_figure_check(const char *cmd, const char *base);
int gr_cli_dir_check(const char *cmd, const char *path, bool (*replaceable)(const char *dir, void *user));

/* The exit status once standard output is flushed: what a command printed to a full disk, /dev/full or
 * a closed descriptor was lost, so 0 (or 1) becomes 4 with a message. */
int gr_cli_finish(int rc);

/* Threads for work split into fixed chunks: the online cores (results do not depend on it). */
int gr_cli_default_jobs(void);

/* True when the argument asks for help. */
bool gr_cli_is_help(const char *arg);

/* ---- "did you mean" (suggest.c) ---- */

/* The candidate the user most likely meant by word (an unknown command, option or value): one equal to
 * it but for case; else the nearest by edit distance when it is near enough to be a typo (1 edit in
 * words of up to 4 letters, 2 up to 8, 3 beyond; the dashes of an option do not count); else the one
 * candidate that word abbreviates (2 letters or more). On a tie the earlier candidate is taken. NULL
 * when nothing is close. */
const char *gr_cli_suggest(const char *word, const char *const *candidates, size_t n);

/* The usage error of an option cmd does not know, with the option it most likely meant or else the
 * list of its options; for "--out=DIR" it says to give the value as the next argument. Returns
 * GR_EXIT_USAGE. */
int gr_cli_unknown_option(const char *cmd, const char *arg, const char *const *options, size_t n);

/* ---- text in and out (text.c) ---- */

/* A load error printed as gr_cli_report prints it, but naming each of the command line's overrides as
 * the user wrote it: "--set KEY=VALUE: error: ..." (options[i] is the option of set[i]; NULL: all
 * "--set") where the library says "override KEY=VALUE". */
void gr_cli_report_overrides(const gr_error_t *err, const gr_config_override_t *set, size_t n,
                             const char *const *options);

/* Whether a path given to cmd (the value of opt, or a file argument when opt is NULL) can be used: not
 * empty. Otherwise prints the usage error and returns false. */
bool gr_cli_path_arg(const char *cmd, const char *opt, const char *path);

/* Whether the text of opt has at most max characters (the room of the buffer it is copied to);
 * otherwise prints the usage error, saying what the text is, and returns false: text is refused, never
 * cut to something else. */
bool gr_cli_text_arg(const char *cmd, const char *opt, const char *text, size_t max, const char *what);

#endif
