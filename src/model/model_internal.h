/* Helpers shared inside the model module (not public). */
#ifndef GR_MODEL_INTERNAL_H
#define GR_MODEL_INTERNAL_H

#include "gearrotor/model.h"

/* Node positions along one shaft: segment ends, every component position, and the element grid
 * (explicit counts or the target element length). *pos is malloc'ed, ascending. */
gr_status gr__shaft_mesh(const gr_system_t *sys, size_t shaft, double **pos, size_t *n, gr_error_t *err);

/* Adds the beam elements of one shaft whose first node is global node `first` (nodes at pos[0..n-1]).
 * G is per unit spin of this shaft (the caller scales); any matrix may be NULL. ld = leading dimension. */
void gr__add_shaft_elements(const gr_system_t *sys, size_t shaft, const double *pos, size_t n, size_t first,
                            double *M, double *K, double *G, size_t ld);

/* Adds a bearing's linear stiffness and damping at global node `node`; with radial = false the
 * radial stiffness (kxx, kxy, kyx, kyy) is left out (a nonlinear law provides it). */
void gr__add_bearing(const gr_bearing_t *b, size_t node, bool radial, double *K, double *C, size_t ld);

/* Index of the node nearest to position in pos[0..n-1]. */
size_t gr__nearest(const double *pos, size_t n, double position);

#endif
