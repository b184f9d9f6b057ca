#include "fixture.h"

#include <stdlib.h>

gr_model_t *fx_model(size_t n_nodes, size_t n_shafts) {
  gr_model_t *m = calloc(1, sizeof *m);
  size_t n = GR_DOF_PER_NODE * n_nodes;
  m->n_nodes = n_nodes;
  m->n_dof = n;
  m->nodes = calloc(n_nodes, sizeof *m->nodes);
  m->dofs = calloc(n, sizeof *m->dofs);
  m->M = calloc(n * n, sizeof(double));
  m->K = calloc(n * n, sizeof(double));
  m->C = calloc(n * n, sizeof(double));
  m->G = calloc(n * n, sizeof(double));
  m->n_shafts = n_shafts;
  m->shaft_first_node = calloc(n_shafts, sizeof(size_t));
  m->shaft_node_count = calloc(n_shafts, sizeof(size_t));
  m->spin_ratio = calloc(n_shafts, sizeof(double));
  for (size_t s = 0; s < n_shafts; s++)
    m->spin_ratio[s] = 1.0;
  if (n_shafts > 0)
    m->shaft_node_count[0] = n_nodes;
  for (size_t k = 0; k < n_nodes; k++) {
    m->nodes[k].node = k;
    m->nodes[k].local = k;
    m->nodes[k].position = 0.1 * (double)k;
  }
  for (size_t i = 0; i < n; i++) {
    m->dofs[i].node = i / GR_DOF_PER_NODE;
    m->dofs[i].dir = (gr_dir)(i % GR_DOF_PER_NODE);
  }
  return m;
}

void fx_free(gr_model_t *m) {
  if (!m)
    return;
  free(m->nodes);
  free(m->dofs);
  free(m->M);
  free(m->K);
  free(m->C);
  free(m->G);
  free(m->shaft_first_node);
  free(m->shaft_node_count);
  free(m->spin_ratio);
  free(m->meshes);
  free(m);
}

void fx_link(double *A, const gr_model_t *m, size_t i, size_t j, double k) {
  FX(A, m, i, i) += k;
  FX(A, m, j, j) += k;
  FX(A, m, i, j) -= k;
  FX(A, m, j, i) -= k;
}

void fx_ground(double *A, const gr_model_t *m, size_t i, double k) {
  FX(A, m, i, i) += k;
}

void fx_add_mesh(gr_model_t *m, double order) {
  m->meshes = realloc(m->meshes, (m->n_meshes + 1) * sizeof *m->meshes);
  gr_mesh_link_t *l = &m->meshes[m->n_meshes++];
  *l = (gr_mesh_link_t){0};
  l->order = order;
}
