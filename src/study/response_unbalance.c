/* The unbalance of a study's linear unbalance response: the machine's eccentricities or the test
 * unbalance of analyses.response.unbalance (study_spec.h, docs/forced-response.md). */
#include "gearrotor/study_spec.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void gr_response_unbalance_free(gr_response_unbalance_t *u) {
  if (!u)
    return;
  free(u->eccentricity);
  free(u->u);
  *u = (gr_response_unbalance_t){0};
}

static void append(char *buf, size_t cap, const char *fmt, double a, const char *name) {
  const size_t used = strlen(buf);
  if (used + 1 < cap)
    snprintf(buf + used, cap - used, fmt, name, a);
}

gr_status gr_response_unbalance(const gr_study_t *study, const gr_model_t *model,
                                gr_response_unbalance_t *out, gr_error_t *err) {
  *out = (gr_response_unbalance_t){0};
  const gr_system_t *sys = &study->system;
  const gr_analyses_t *a = &study->analyses;
  out->kind = a->response_unbalance;
  out->n_gears = sys->n_gears;
  out->eccentricity = gr_calloc(sys->n_gears + 1, sizeof *out->eccentricity, err);
  out->u = gr_calloc(sys->n_gears + 1, sizeof *out->u, err);
  if (!out->eccentricity || !out->u) {
    gr_response_unbalance_free(out);
    return GR_E_NOMEM;
  }
  const gr_operating_t *op = &study->operating;
  out->top_speed = op->speed_max > 0 ? op->speed_max : op->speed;
  out->grade = a->response_unbalance == GR_RESPONSE_UNBALANCE_GRADE ? a->response_grade : 0;
  for (size_t g = 0; g < sys->n_gears; ++g) {
    const gr_gear_t *gear = &sys->gears[g];
    const double ratio = fabs(model->spin_ratio[gear->shaft]);
    double e = 0;
    switch (a->response_unbalance) {
    case GR_RESPONSE_UNBALANCE_MACHINE:
      e = gear->eccentricity;
      break;
    case GR_RESPONSE_UNBALANCE_GRADE:
      e = ratio > 0 && out->top_speed > 0 ? a->response_grade / (ratio * out->top_speed) : 0;
      break;
    case GR_RESPONSE_UNBALANCE_GEARS:
      for (size_t k = 0; k < a->n_response_gears; ++k)
        if (!strcmp(a->response_gear[k], gear->name))
          e = a->response_eccentricity[k];
      break;
    }
    out->eccentricity[g] = e;
    if (e > 0)
      out->u[out->n++] = (gr_unbalance_t){.node = model->gear_node[g],
                                          .me = gear->mass * e,
                                          .phase = gear->unbalance_phase,
                                          .spin_ratio = model->spin_ratio[gear->shaft]};
  }
  switch (a->response_unbalance) {
  case GR_RESPONSE_UNBALANCE_MACHINE:
    snprintf(out->text, sizeof out->text, "the machine's eccentricities");
    break;
  case GR_RESPONSE_UNBALANCE_GRADE:
    snprintf(out->text, sizeof out->text, "test unbalance, ISO 21940-11 G %.3g at %.0f rpm", out->grade * 1e3,
             out->top_speed * GR_RPM_PER_RAD_S);
    break;
  case GR_RESPONSE_UNBALANCE_GEARS:
    snprintf(out->text, sizeof out->text, "test unbalance");
    break;
  }
  bool first = true;
  for (size_t g = 0; g < sys->n_gears; ++g) {
    if (!(out->eccentricity[g] > 0))
      continue;
    append(out->text, sizeof out->text, first ? ": %s e = %.3g um" : ", %s e = %.3g um",
           out->eccentricity[g] * 1e6, sys->gears[g].name);
    first = false;
  }
  if (first && strlen(out->text) + 7 < sizeof out->text)
    strcat(out->text, ": none");
  return GR_OK;
}

gr_model_t gr_response_unbalance_model(const gr_model_t *model, const gr_response_unbalance_t *u) {
  gr_model_t m = *model;
  m.unbalance = u->u;
  m.n_unbalance = u->n;
  return m;
}
