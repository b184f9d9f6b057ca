/* Hand-built gr_model_t instances for the modal tests: the model module is tested on its own, and
 * these tests need systems whose modes are known in closed form. */
#ifndef GR_TEST_MODAL_FIXTURE_H
#define GR_TEST_MODAL_FIXTURE_H

#include "gearrotor/model.h"

/* n_nodes nodes, all on shaft 0 unless moved; n_shafts shafts with spin ratio +1. M, K, C, G zero. */
gr_model_t *fx_model(size_t n_nodes, size_t n_shafts);
void fx_free(gr_model_t *m);

/* Column-major element access. */
#define FX(A, m, i, j) ((A)[(i) + (j) * (m)->n_dof])

/* A spring (or damper) of value k between DOF i and j, and one from DOF i to ground. */
void fx_link(double *A, const gr_model_t *m, size_t i, size_t j, double k);
void fx_ground(double *A, const gr_model_t *m, size_t i, double k);

/* Adds a mesh link of the given order (mesh-order excitation line). */
void fx_add_mesh(gr_model_t *m, double order);

#endif
