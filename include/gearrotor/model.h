/* gearrotor model: the finite-element model of a system.
 *
 * Assembles M, K, C and the gyroscopic matrix G of  M X'' + (C + Omega G) X' + K X = P(t),
 * with X the nodal displacements, 6 DOF per node in the order x, y, z, theta_x, theta_y, theta_z
 * (z is the shaft axis; theta is the small rotation vector, so dx/dz = theta_y, dy/dz = -theta_x).
 * G is stored per unit driver speed (rad/s): each shaft's part is already scaled by its own spin
 * ratio (the driven shaft spins opposite at -z1/z2), so C + Omega G is the damping-plus-gyroscopic
 * matrix at driver speed Omega.
 *
 * Matrices are dense, column-major, n_dof x n_dof (LAPACK's layout).
 */
#ifndef GEARROTOR_MODEL_H
#define GEARROTOR_MODEL_H

#include "gearrotor/core.h"
#include "gearrotor/system.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GR_DOF_PER_NODE 6

typedef enum { GR_DIR_X = 0, GR_DIR_Y, GR_DIR_Z, GR_DIR_RX, GR_DIR_RY, GR_DIR_RZ } gr_dir;

/* Name of a direction: "x", "y", "z", "rx", "ry", "rz". */
const char *gr_dir_name(gr_dir dir);

typedef struct {
  size_t shaft;    /* index into the system's shafts */
  size_t node;     /* global node index */
  size_t local;    /* node index within its shaft (0 = shaft start) */
  double position; /* m from the shaft start */
} gr_node_t;

/* One named DOF: index = 6 * node + dir. */
typedef struct {
  size_t node;
  gr_dir dir;
} gr_dof_t;

/* The linearised mesh: deflection along the tooth normal  delta = v . X[dof] - e(t).
 * dof[0..5] are gear1's node DOF, dof[6..11] gear2's. */
typedef struct {
  size_t dof[12];
  double v[12];
  double normal[3];  /* unit tooth normal n (global frame) */
  double contact[3]; /* mesh point P relative to gear1's centre */
  double stiffness;  /* k0, N/m */
  double damping;    /* c_m, N s/m */
  double order;      /* mesh frequency / driver speed: teeth of gear1 times its shaft's |spin ratio| */
} gr_mesh_link_t;

typedef struct {
  size_t n_nodes;
  gr_node_t *nodes;
  size_t n_dof; /* = 6 n_nodes */
  gr_dof_t *dofs;

  double *M; /* mass */
  double *K; /* stiffness (shafts, bearings, linear mesh) */
  double *C; /* damping: Rayleigh alpha M + beta K plus bearing and mesh damping */
  double *G; /* gyroscopic, per unit driver speed (rad/s); skew-symmetric */

  size_t n_shafts;
  size_t *shaft_first_node; /* per shaft: first global node */
  size_t *shaft_node_count; /* per shaft: number of nodes */
  double *spin_ratio;       /* per shaft: spin / driver spin (+1 driver, -z1/z2 driven, ...) */
  size_t driver_shaft;

  size_t *gear_node;    /* per gear of the system: global node */
  size_t *disk_node;    /* per disk */
  size_t *bearing_node; /* per bearing */

  size_t n_meshes;
  gr_mesh_link_t *meshes;

  double *f_gravity; /* static load vector from gravity, N and N m */
  double *f_torque;  /* static load vector from the drive and load torques */
} gr_model_t;

/* Builds the model of a validated system. Errors name the entity and its source line. */
gr_status gr_model_build(const gr_system_t *sys, gr_model_t *model, gr_error_t *err);
void gr_model_free(gr_model_t *model);

/* Global DOF index of (node, dir). */
static inline size_t gr_dof_index(size_t node, gr_dir dir) {
  return GR_DOF_PER_NODE * node + (size_t)dir;
}

/* Global node nearest to a position on a shaft (nodes are placed at every component position). */
size_t gr_model_node_at(const gr_model_t *model, size_t shaft, double position);

/* Describes a DOF for tables and CSV headers, e.g. "driver@150.0mm:x". */
void gr_model_dof_label(const gr_model_t *model, const gr_system_t *sys, size_t dof, char *buf, size_t len);

/* Mesh kinematics (docs/mesh-kinematics.md): fills link->normal, link->contact and link->v for a
 * driver gear whose shaft spins with sign driver_spin_sign (+1 about +z, -1 about -z).
 * Leaves dof, stiffness, damping and order untouched. */
void gr_mesh_kinematics(const gr_gear_t *driver, const gr_gear_t *driven, double position_angle,
                        double driver_spin_sign, gr_mesh_link_t *link);

/* ---- Element matrices (exposed for validation tests) ---- */

typedef struct {
  double length;
  double outer_diameter, inner_diameter;
  double youngs_modulus, shear_modulus, density;
  bool timoshenko;
  bool rotary_inertia;
} gr_beam_props_t;

/* 12x12 element matrices in the DOF order [x, y, z, rx, ry, rz] at node 0 then node 1,
 * column-major. G is per unit spin speed (rad/s) about +z. Any output may be NULL. */
void gr_beam_element(const gr_beam_props_t *props, double *Me, double *Ke, double *Ge);

/* ---- Static analysis ---- */

/* Solves K u = f for a static load. Rigid-body motions the load does not excite are removed
 * (minimum-norm solution); a load with a component along a rigid-body motion is an error. */
gr_status gr_model_static(const gr_model_t *model, const double *f, double *u, gr_error_t *err);

/* Equivalent static lateral stiffness of a shaft at a node: radial force / deflection with the
 * shaft on its own bearings and no mesh (rigid_supports = true: bearings replaced by pins). */
gr_status gr_shaft_lateral_stiffness(const gr_system_t *sys, size_t shaft, size_t gear, bool rigid_supports,
                                     double *stiffness, gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
