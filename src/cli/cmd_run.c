#include "cli.h"
#include "gearrotor/modal.h"

#include <jansson.h>
#include <string.h>

const char gr_cli_run_help[] =
    "Usage: gearrotor run [STUDY.yaml]\n"
    "\n"
    "Runs a study. With no file it runs the default study shipped with gearrotor, the system of the\n"
    "seed paper (examples/seed-baseline.yaml; override with GEARROTOR_DEFAULT_STUDY).\n"
    "For now a run is the linear analysis: the model summary, the modes at the operating speed and\n"
    "the equivalent shaft stiffness beside the paper's value.\n";

void gr_cli_print_modes(FILE *out, const gr_system_t *sys, const gr_model_t *model, const gr_modes_t *modes,
                        long count);
int gr_cli_print_shaft_stiffness(FILE *out, const gr_system_t *sys, json_t *json);

int gr_cli_run(int argc, char **argv) {
  const char *file = NULL;
  for (int i = 1; i < argc; ++i) {
    if (gr_cli_is_help(argv[i])) {
      fputs(gr_cli_run_help, stdout);
      return 0;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return gr_cli_usage_error("run", "unknown option '%s'", argv[i]);
    } else if (!file) {
      file = argv[i];
    } else {
      return gr_cli_usage_error("run", "more than one study file");
    }
  }
  if (!file)
    file = gr_cli_default_study();
  gr_system_t sys;
  gr_model_t model;
  int rc = gr_cli_load(file, &sys, &model, true);
  if (rc != 0)
    return rc;
  printf("gearrotor run: %s (%s)\n", sys.name, file);
  if (sys.title[0])
    printf("%s\n", sys.title);
  printf("%zu shafts, %zu gears, %zu bearings, %zu meshes; FE model: %zu nodes, %zu DOF\n\n", sys.n_shafts,
         sys.n_gears, sys.n_bearings, sys.n_meshes, model.n_nodes, model.n_dof);
  gr_modes_t modes = {0};
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_modal_solve(&model, sys.operating.speed, &modes, &err);
  if (st != GR_OK) {
    gr_cli_report(&err);
    rc = gr_status_exit_code(st);
  } else {
    gr_cli_print_modes(stdout, &sys, &model, &modes, 12);
    printf("\nEquivalent static lateral stiffness of each shaft at its gears:\n");
    rc = gr_cli_print_shaft_stiffness(stdout, &sys, NULL);
  }
  gr_modes_free(&modes);
  gr_model_free(&model);
  gr_system_free(&sys);
  return rc;
}
