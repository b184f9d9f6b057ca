/* gearrotor: nonlinear dynamics of helical-gear flexible-rotor-bearing systems. */
#include "cli.h"

#include <cblas.h>
#include <signal.h>
#include <string.h>

#ifndef GR_VERSION
#define GR_VERSION "dev"
#endif

static const gr_cli_command_t commands[] = {
    {"run", "run a study and write its report (-o); default: the one-minute review of the paper's system",
     &gr_cli_run_spec, gr_cli_run},
    {"check", "validate a study file without running it", &gr_cli_check_spec, gr_cli_check},
    {"modes", "natural frequencies, damping, whirl and mode kind at one speed", &gr_cli_modes_spec,
     gr_cli_modes},
    {"campbell", "Campbell diagram and critical speeds over a speed range", &gr_cli_campbell_spec,
     gr_cli_campbell},
    {"kv", "ISO 6336-1 dynamic factor K_v of the gear meshes against speed, with n_E1", &gr_cli_kv_spec,
     gr_cli_kv},
    {"ucs", "undamped critical-speed map: critical speeds against a common bearing stiffness",
     &gr_cli_ucs_spec, gr_cli_ucs},
    {"simulate", "nonlinear time response at one speed (probes, RMS, CSV)", &gr_cli_simulate_spec,
     gr_cli_simulate},
    {"sweep", "speed sweep of the time response: bifurcation-diagram data", &gr_cli_sweep_spec, gr_cli_sweep},
    {"map", "state map: the steady state over driver speed x a second study key", &gr_cli_map_spec,
     gr_cli_map},
    {"continue", "periodic orbits continued in a parameter: stability, bifurcations", &gr_cli_continue_spec,
     gr_cli_continue},
    {"analyze", "spectrum, embedding, D2, 0-1 test, lambda1 and state label of a CSV series",
     &gr_cli_analyze_spec, gr_cli_analyze},
    {"lyapunov", "Lyapunov exponents of the gear model at one speed (tangent method, sum rule)",
     &gr_cli_lyapunov_spec, gr_cli_lyapunov},
    {"response", "linear unbalance response over a speed range: amplitude, phase, orbit, API 684 AF",
     &gr_cli_response_spec, gr_cli_response},
    {"frf", "frequency response function between two DOF at one speed, with the modes marked",
     &gr_cli_frf_spec, gr_cli_frf},
    {"static", "static deflection under gravity and drive torque; shaft stiffness", &gr_cli_static_spec,
     gr_cli_static},
    {"render", "3D picture or MP4 of a mode shape or the operating deflection", &gr_cli_render_spec,
     gr_cli_render},
    {"mesh", "write the study's gears, shafts and bearing housings as .glb/.obj meshes", &gr_cli_mesh_spec,
     gr_cli_mesh},
};
static const size_t n_commands = sizeof commands / sizeof commands[0];

static void print_help(FILE *out) {
  fprintf(out,
          "gearrotor %s - nonlinear dynamics of helical-gear flexible-rotor-bearing systems\n"
          "\n"
          "Usage: gearrotor COMMAND [ARGS]   (gearrotor alone runs the default study)\n"
          "\n"
          "Commands:\n",
          GR_VERSION);
  for (size_t i = 0; i < n_commands; ++i)
    fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].summary);
  fprintf(out, "\n"
               "A study is a YAML file describing shafts, gears, bearings, meshes and the operating\n"
               "point; values take units (300 mm, 20 um, 3000 rpm, 20 deg, 1e8 N/m), bare numbers are SI.\n"
               "Start from examples/getting-started.yaml (installed: PREFIX/share/gearrotor/examples); the\n"
               "format is in docs/study-format.md (installed: PREFIX/share/doc/gearrotor/docs).\n"
               "\n"
               "Exit status: 0 success, 1 a criterion failed, 2 bad input or usage, 3 numerical failure,\n"
               "4 I/O error.\n"
               "\n"
               "'gearrotor COMMAND --help' explains a command.\n");
}

/* Says what the user most likely meant by a word that is no command. Returns GR_EXIT_USAGE. */
static int unknown_command(const char *word) {
  const char *names[sizeof commands / sizeof commands[0]];
  for (size_t i = 0; i < n_commands; ++i)
    names[i] = commands[i].name;
  const char *near = gr_cli_suggest(word, names, n_commands);
  const size_t n = strlen(word);
  fputs("gearrotor: error: unknown command '", stderr);
  gr_put_safe(stderr, word, false);
  fputc('\'', stderr);
  if (near && word[0] != '-') {
    fprintf(stderr, "; did you mean '%s'?\n(see 'gearrotor --help')\n", near);
  } else if (word[0] == '-') {
    /* Options belong to a command: "gearrotor --jobs 2 study.yaml" meant "gearrotor run --jobs 2 ...". */
    fputs(": options follow a command, as in 'gearrotor run ", stderr);
    gr_put_safe(stderr, word, false);
    fputs(" ...'\n(see 'gearrotor --help')\n", stderr);
  } else if ((n > 5 && !strcmp(word + n - 5, ".yaml")) || (n > 4 && !strcmp(word + n - 4, ".yml"))) {
    fputs(": to run a study, 'gearrotor run STUDY.yaml -o OUTDIR'; to check it, 'gearrotor check "
          "STUDY.yaml'\n",
          stderr);
  } else {
    fputs("\n\n", stderr);
    print_help(stderr);
  }
  return GR_EXIT_USAGE;
}

static int dispatch(int argc, char **argv) {
  /* gearrotor parallelises over operating points (Campbell speeds, sweep chunks); BLAS threads
   * inside each small dense solve would only compete with those workers for the cores. */
  openblas_set_num_threads(1);
  /* Past a file-size limit (ulimit -f) a write must fail with EFBIG and be reported as an I/O error
   * that removes the half-written report, not kill the process and leave the folder behind. */
  signal(SIGXFSZ, SIG_IGN);
  if (argc < 2)
    return gr_cli_run(1, argv);
  const char *cmd = argv[1];
  if (gr_cli_is_help(cmd) || strcmp(cmd, "help") == 0) {
    if (argc > 2 && strcmp(cmd, "help") == 0) {
      for (size_t i = 0; i < n_commands; ++i)
        if (strcmp(commands[i].name, argv[2]) == 0) {
          gr_cli_print_help(commands[i].spec, stdout);
          return 0;
        }
      return unknown_command(argv[2]);
    }
    print_help(stdout);
    return 0;
  }
  if (strcmp(cmd, "--version") == 0) {
    printf("gearrotor %s\n", GR_VERSION);
    return 0;
  }
  for (size_t i = 0; i < n_commands; ++i)
    if (strcmp(commands[i].name, cmd) == 0)
      return commands[i].run(argc - 1, argv + 1);
  return unknown_command(cmd);
}

int main(int argc, char **argv) {
  return gr_cli_finish(dispatch(argc, argv));
}
