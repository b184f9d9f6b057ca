/* What belongs to a study as a whole rather than to one module: the top of its speeds and the model
 * its runs use (study_spec.h). */
#include "gearrotor/study_spec.h"

#include "gearrotor/modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double gr_study_check_speed(const gr_study_t *study) {
  double w = fmax(study->operating.speed, study->operating.speed_max);
  const gr_analyses_t *a = &study->analyses;
  for (size_t s = 0; s < a->n_sweeps; ++s) {
    const gr_sweep_spec_t *sw = &a->sweeps[s];
    if (strcmp(sw->param, "speed") != 0)
      continue;
    w = fmax(w, fmax(sw->from, sw->to));
    for (size_t v = 0; v < sw->n_values; ++v)
      w = fmax(w, sw->values[v]);
  }
  for (size_t s = 0; s < a->n_snapshots; ++s)
    w = fmax(w, a->snapshots[s]);
  for (size_t m = 0; m < a->n_maps; ++m)
    w = fmax(w, a->maps[m].speed_to);
  return w;
}

gr_status gr_study_build_model(const gr_study_t *study, gr_model_t *model, gr_error_t *err) {
  return gr_study_build_model_for(study, true, model, err);
}

/* The full model's undamped frequencies that the reduced model is checked against. model's own dense
 * solve of the 2n state matrix is (2n)^3 work, most of a fine model's build (75 s at 1212 DOF); a
 * large model takes modal's sparse path instead, on the model without damping (the check's terms),
 * asked for every mode up to the check's limit. NULL (the dense solve in model) when the model is
 * small or the sparse set does not reach the limit. */
static gr_status full_frequencies(const gr_model_t *model, double speed, double **f_out, size_t *n_out,
                                  gr_error_t *err) {
  *f_out = NULL;
  *n_out = 0;
  if (model->n_dof < GR_MODAL_SPARSE_MIN_DOF)
    return GR_OK;
  gr_model_t undamped = *model;
  undamped.C = NULL;
  const double f_limit = gr_reduce_forcing_limit(model, speed);
  gr_modes_t modes = {0};
  gr_error_t local;
  gr_error_init(&local);
  /* A failure here only means the dense solve runs: not the study's error. */
  if (gr_modal_solve_lowest(&undamped, speed, 1, 1.05 * f_limit, &modes, &local) != GR_OK)
    return GR_OK;
  gr_status st = GR_OK;
  if (modes.complete_hz >= f_limit && modes.n_modes > 0) {
    if ((*f_out = gr_calloc(modes.n_modes, sizeof **f_out, err))) {
      for (size_t k = 0; k < modes.n_modes; ++k)
        (*f_out)[k] = modes.modes[k].f_hz;
      *n_out = modes.n_modes;
    } else {
      st = GR_E_NOMEM;
    }
  }
  gr_modes_free(&modes);
  return st;
}

gr_status gr_study_build_model_for(const gr_study_t *study, bool time_response, gr_model_t *model,
                                   gr_error_t *err) {
  gr_status st = gr_model_build(&study->system, model, err);
  if (st != GR_OK)
    return st;
  /* Only a time response integrates the reduced model. The automatic search for it is most of a
   * build's time on a fine mesh, and it cannot fail on a valid study (without a reduced model the
   * full one is integrated), so modal work skips it; an explicit mode count is still reduced, since it
   * can be refused. */
  if (!time_response && study->solver.reduction == GR_REDUCTION_AUTO)
    return GR_OK;
  const double speed = gr_study_check_speed(study);
  double *f_full = NULL;
  size_t n_f_full = 0;
  if ((st = full_frequencies(model, speed, &f_full, &n_f_full, err)) == GR_OK)
    st = gr_model_reduce_study_with(model, study->solver.reduction, speed, f_full, n_f_full, err);
  free(f_full);
  if (st != GR_OK)
    gr_model_free(model);
  return st;
}
