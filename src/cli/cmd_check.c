#include "cli.h"

#include "gearrotor/report.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

const char gr_cli_check_help[] =
    "Usage: gearrotor check FILE...\n"
    "\n"
    "Validates study files without running anything: YAML syntax, unknown or missing keys, types,\n"
    "units, physical ranges, references between components, that a model can be assembled, the\n"
    "variants, and that every user mesh file loads.\n"
    "Every problem is reported as FILE:LINE:COLUMN: error: KEY: VALUE: what is allowed.\n"
    "\n"
    "Exit status: 0 every file is valid, 2 at least one is not.\n";

int gr_cli_check(int argc, char **argv) {
  if (argc < 2)
    return gr_cli_usage_error("check", "expected a study file");
  int status = 0;
  for (int i = 1; i < argc; ++i) {
    if (gr_cli_is_help(argv[i])) {
      fputs(gr_cli_check_help, stdout);
      return 0;
    }
  }
  for (int i = 1; i < argc; ++i) {
    gr_system_t sys;
    gr_model_t model;
    int rc = gr_cli_load(argv[i], &sys, &model, true);
    if (rc == 0) {
      gr_error_t err;
      gr_error_init(&err);
      gr_status vst = gr_config_check_variants(argv[i], &sys, &err);
      if (vst == GR_OK)
        vst = gr_report_check_meshes(&sys, &model, &err);
      if (vst != GR_OK) {
        gr_cli_report(&err);
        rc = gr_status_exit_code(vst);
      } else {
        printf("%s: ok (%zu shafts, %zu gears, %zu bearings, %zu meshes; model %zu nodes, %zu DOF", argv[i],
               sys.n_shafts, sys.n_gears, sys.n_bearings, sys.n_meshes, model.n_nodes, model.n_dof);
        if (sys.n_variants)
          printf("; %zu variant%s", sys.n_variants, sys.n_variants == 1 ? "" : "s");
        gr_run_estimate_t need;
        gr_report_estimate(&sys, (int)sysconf(_SC_NPROCESSORS_ONLN), &need);
        printf("; a run needs up to about %.0f MB of memory and %.0f MB of disk)\n", ceil(need.memory / 1e6),
               ceil(need.disk / 1e6));
      }
      gr_model_free(&model);
      gr_system_free(&sys);
    }
    if (rc != 0 && (status == 0 || rc < status)) {
      status = rc;
    }
  }
  return status;
}
