/* Study files: YAML -> gr_study_t, with every problem reported as FILE:LINE:COL.
 *
 * The walk is one pass over the sections in dependency order (materials before shafts, shafts
 * before what sits on them, gears before meshes, operating before a drive given as power), so a
 * reference can always be resolved against what is already read. A section that fails still
 * leaves its entries in place (with defaults), so later sections report their own errors rather
 * than a cascade of "unknown name"; checks that would only repeat an earlier error (positions on
 * a shaft whose length is bad, meshes of gears whose geometry is bad) are skipped. */
#include "schema.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PI             3.14159265358979323846
#define DEG            (PI / 180.0)
#define N_OF(a)        (sizeof(a) / sizeof((a)[0]))
#define MAX_FILE_BYTES (16u << 20)

/* Reference resolution reads the name at the start of each entity. */
_Static_assert(offsetof(gr_material_t, name) == 0, "name first");
_Static_assert(offsetof(gr_shaft_t, name) == 0, "name first");
_Static_assert(offsetof(gr_gear_t, name) == 0, "name first");
_Static_assert(offsetof(gr_disk_t, name) == 0, "name first");
_Static_assert(offsetof(gr_bearing_t, name) == 0, "name first");
_Static_assert(offsetof(gr_mesh_t, name) == 0, "name first");

typedef struct {
  gr__ctx c;
  gr_study_t *study;
  gr_system_t *sys; /* &study->system */
  bool *shaft_ok;   /* segments all valid: positions along it can be checked */
  bool *gear_ok;    /* teeth, module, angles, hand and shaft valid: meshes can be checked */
  bool *mesh_ok;    /* both gears resolved */
  bool speed_ok;
  const gr__ynode *root; /* the parsed file (with overrides), for the key paths sweeps name */
} loader_t;

/* ---- schema tables: one per mapping ---------------------------------------------------------- */

/* A row binds a key to a field of its section struct (AT: offsetof relative to that struct, whose
 * address the call of gr__map_read passes), with its default (DEFAULT) and the gr_source_t that
 * records where it was given (SRC_AT); BY_CODE: the code after the table read reads the key (a
 * reference to another entity, a value with no field of its own). */
#define AT           GR__AT
#define DEFAULT      GR__DEFAULT
#define DEFAULT_TEXT GR__DEFAULT_TEXT
#define SRC_AT       GR__SRC_AT
#define BY_CODE      .store = GR__S_NONE

#define NUM(k, quant, fl, l, h, r, ...)                                                                      \
  { .key = k, .kind = GR__K_NUM, .q = quant, .flags = fl, .lo = l, .hi = h, .rule = r, __VA_ARGS__ }
#define POSITIVE(k, quant, fl, ...) NUM(k, quant, (fl) | GR__LO_GT, 0.0, 0.0, "must be > 0", __VA_ARGS__)
#define NONNEG(k, quant, fl, ...)   NUM(k, quant, (fl) | GR__LO_GE, 0.0, 0.0, "must be >= 0", __VA_ARGS__)
#define ANYNUM(k, quant, fl, ...)   NUM(k, quant, fl, 0.0, 0.0, NULL, __VA_ARGS__)
/* A whole number from l to h (both included). */
#define INT(k, fl, l, h, r, ...)                                                                             \
  {                                                                                                          \
    .key = k, .kind = GR__K_INT, .flags = (fl) | GR__LO_GE | GR__HI_LE, .lo = l, .hi = h, .rule = r,         \
    __VA_ARGS__                                                                                              \
  }
/* Driver revolutions integrated: a million is days of computing on any model; more is a typo that
 * would otherwise run until killed. */
#define REVS(k, lo_flag, r, ...) NUM(k, GR_Q_DIMENSIONLESS, (lo_flag) | GR__HI_LE, 0.0, 1e6, r, __VA_ARGS__)
#define NAME(k, fl, ...)                                                                                     \
  { .key = k, .kind = GR__K_NAME, .flags = fl, __VA_ARGS__ }
#define TEXT(k, fl, ...)                                                                                     \
  { .key = k, .kind = GR__K_TEXT, .flags = fl, __VA_ARGS__ }
#define BOOL(k, fl, ...)                                                                                     \
  { .key = k, .kind = GR__K_BOOL, .flags = fl, __VA_ARGS__ }
#define ENUM(k, fl, opts, ...)                                                                               \
  { .key = k, .kind = GR__K_ENUM, .flags = fl, .options = opts, __VA_ARGS__ }
/* A nested mapping or a list: its own code reads it. */
#define KIND(k, kd, fl)                                                                                      \
  { .key = k, .kind = kd, .flags = fl }

static const char *const hand_names[] = {"right", "left", NULL}; /* = gr_hand order */
/* = gr_bearing_law order */
static const char *const law_names[] = {"linear", "clearance-axes", "clearance-radial", "ball", NULL};
static const char *const beam_names[] = {"euler-bernoulli", "timoshenko", NULL};
/* = gr_mesh_stiffness_model order */
static const char *const stiffness_model_names[] = {"fourier", "iso6336", NULL};
/* = gr_solver_kind order */
static const char *const solver_names[] = {"rk4", "arkode-erk", "arkode-imex", "cvode-bdf", "newmark", NULL};
/* A sweep's steady states: shooting where an orbit attracts, else simulation; or simulation always. */
static const char *const sweep_method_names[] = {"auto", "simulate", NULL};
/* The spellings of render.h's gr_view_name, which the renderer parses back. */
static const char *const view_names[] = {"iso", "front", "side", "axial", NULL};

_Static_assert(N_OF(law_names) == GR_BEARING_BALL + 2, "law_names follows gr_bearing_law");
_Static_assert(N_OF(stiffness_model_names) == GR_MESH_STIFFNESS_ISO6336 + 2,
               "stiffness_model_names follows gr_mesh_stiffness_model");
_Static_assert(N_OF(solver_names) == GR_SOLVER_NEWMARK + 2, "solver_names follows gr_solver_kind");

static const gr__keydef top_keys[] = {
    KIND("study", GR__K_MAP, 0),         KIND("materials", GR__K_LIST, GR__REQ),
    KIND("shafts", GR__K_LIST, GR__REQ), KIND("disks", GR__K_LIST, 0),
    KIND("gears", GR__K_LIST, 0),        KIND("bearings", GR__K_LIST, 0),
    KIND("meshes", GR__K_LIST, 0),       KIND("drive", GR__K_MAP, 0),
    KIND("load", GR__K_MAP, 0),          KIND("operating", GR__K_MAP, GR__REQ),
    KIND("model", GR__K_MAP, 0),         KIND("reference", GR__K_MAP, 0),
    KIND("solver", GR__K_MAP, 0),        KIND("simulate", GR__K_MAP, 0),
    KIND("render", GR__K_MAP, 0),        KIND("analyses", GR__K_MAP, 0),
    KIND("variants", GR__K_LIST, 0),     KIND("criteria", GR__K_LIST, 0),
    KIND("budget", GR__K_MAP, 0),        KIND("excitations", GR__K_LIST, 0),
};

static const gr__keydef budget_keys[] = {
    POSITIVE("memory", GR_Q_DATA, 0, AT(gr_budget_t, memory), SRC_AT(gr_budget_t, memory_src)),
    POSITIVE("disk", GR_Q_DATA, 0, AT(gr_budget_t, disk), SRC_AT(gr_budget_t, disk_src)),
};

/* (the name's default is the file's base name: parse_study) */
static const gr__keydef study_keys[] = {
    NAME("name", 0, AT(gr_system_t, name)),
    TEXT("title", 0, AT(gr_system_t, title)),
};

static const gr__keydef material_keys[] = {
    NAME("name", GR__REQ, AT(gr_material_t, name)),
    POSITIVE("youngs_modulus", GR_Q_PRESSURE, GR__REQ, AT(gr_material_t, youngs_modulus)),
    POSITIVE("shear_modulus", GR_Q_PRESSURE, 0, AT(gr_material_t, shear_modulus)),
    /* no field of its own: it gives shear_modulus */
    NUM("poisson_ratio", GR_Q_DIMENSIONLESS, GR__LO_GT | GR__HI_LT, -1.0, 0.5, "must be > -1 and < 0.5",
        BY_CODE),
    POSITIVE("density", GR_Q_DENSITY, GR__REQ, AT(gr_material_t, density)),
};

static const gr__keydef shaft_keys[] = {
    NAME("name", GR__REQ, AT(gr_shaft_t, name)),
    POSITIVE("element_length", GR_Q_LENGTH, GR__GEOMETRY, AT(gr_shaft_t, element_length), DEFAULT(0.025),
             SRC_AT(gr_shaft_t, element_length_src)),
    KIND("segments", GR__K_LIST, GR__REQ),
    KIND("mesh", GR__K_MAP, 0),
};

static const gr__keydef segment_keys[] = {
    POSITIVE("length", GR_Q_LENGTH, GR__REQ | GR__GEOMETRY, AT(gr_segment_t, length)),
    POSITIVE("outer_diameter", GR_Q_LENGTH, GR__REQ | GR__GEOMETRY, AT(gr_segment_t, outer_diameter)),
    NONNEG("inner_diameter", GR_Q_LENGTH, GR__GEOMETRY, AT(gr_segment_t, inner_diameter)),
    NAME("material", GR__REQ, BY_CODE),
    /* A segment of more elements than the whole model may have nodes could never be built. */
    INT("elements", 0, 1, GR_MAX_MODEL_NODES - 1, "must be >= 1 and <= 999 (a model has at most 1000 nodes)",
        AT(gr_segment_t, elements), SRC_AT(gr_segment_t, elements_src)),
};

/* (a disk's name defaults to disk<N>: parse_disks) */
static const gr__keydef disk_keys[] = {
    NAME("name", 0, AT(gr_disk_t, name)),
    NAME("shaft", GR__REQ, BY_CODE),
    NONNEG("position", GR_Q_LENGTH, GR__REQ, AT(gr_disk_t, position)),
    POSITIVE("mass", GR_Q_MASS, 0, AT(gr_disk_t, mass)),
    NONNEG("polar_inertia", GR_Q_INERTIA, 0, AT(gr_disk_t, polar_inertia)),
    NONNEG("diametral_inertia", GR_Q_INERTIA, 0, AT(gr_disk_t, diametral_inertia)),
    POSITIVE("outer_diameter", GR_Q_LENGTH, GR__GEOMETRY, AT(gr_disk_t, outer_diameter)),
    NONNEG("inner_diameter", GR_Q_LENGTH, GR__GEOMETRY, AT(gr_disk_t, inner_diameter)),
    POSITIVE("width", GR_Q_LENGTH, GR__GEOMETRY, AT(gr_disk_t, width)),
    NAME("material", 0, BY_CODE),
};

static const gr__keydef gear_keys[] = {
    NAME("name", GR__REQ, AT(gr_gear_t, name)),
    NAME("shaft", GR__REQ, BY_CODE),
    NONNEG("position", GR_Q_LENGTH, GR__REQ, AT(gr_gear_t, position)),
    INT("teeth", GR__REQ, 5, 10000, "must be >= 5 and <= 10000", AT(gr_gear_t, teeth)),
    POSITIVE("normal_module", GR_Q_LENGTH, GR__REQ | GR__GEOMETRY, AT(gr_gear_t, normal_module)),
    NUM("helix_angle", GR_Q_ANGLE, GR__LO_GE | GR__HI_LT, 0.0, 90.0 * DEG, "must be >= 0 deg and < 90 deg",
        AT(gr_gear_t, helix_angle)),
    ENUM("hand", 0, hand_names, AT(gr_gear_t, hand)),
    NUM("pressure_angle", GR_Q_ANGLE, GR__LO_GT | GR__HI_LT, 0.0, 45.0 * DEG, "must be > 0 deg and < 45 deg",
        AT(gr_gear_t, normal_pressure_angle), DEFAULT(20.0 * DEG)),
    POSITIVE("face_width", GR_Q_LENGTH, GR__REQ | GR__GEOMETRY, AT(gr_gear_t, face_width)),
    POSITIVE("base_radius", GR_Q_LENGTH, GR__GEOMETRY, AT(gr_gear_t, base_radius)),
    NONNEG("addendum", GR_Q_DIMENSIONLESS, 0, AT(gr_gear_t, addendum_coefficient), DEFAULT(1.0)),
    NONNEG("dedendum", GR_Q_DIMENSIONLESS, 0, AT(gr_gear_t, dedendum_coefficient), DEFAULT(1.25)),
    POSITIVE("bore_diameter", GR_Q_LENGTH, GR__GEOMETRY, AT(gr_gear_t, bore_diameter)),
    POSITIVE("mass", GR_Q_MASS, 0, AT(gr_gear_t, mass)),
    NAME("material", 0, BY_CODE),
    NONNEG("polar_inertia", GR_Q_INERTIA, 0, AT(gr_gear_t, polar_inertia)),
    NONNEG("diametral_inertia", GR_Q_INERTIA, 0, AT(gr_gear_t, diametral_inertia)),
    NONNEG("eccentricity", GR_Q_LENGTH, 0, AT(gr_gear_t, eccentricity)),
    ANYNUM("unbalance_phase", GR_Q_ANGLE, 0, AT(gr_gear_t, unbalance_phase)),
    KIND("mesh", GR__K_MAP, 0),
};

/* (a bearing's name defaults to bearing<N>: parse_bearings) */
static const gr__keydef bearing_keys[] = {
    NAME("name", 0, AT(gr_bearing_t, name)),
    NAME("shaft", GR__REQ, BY_CODE),
    NONNEG("position", GR_Q_LENGTH, GR__REQ, AT(gr_bearing_t, position)),
    ENUM("law", 0, law_names, AT(gr_bearing_t, law)),
    /* The isotropic shorthands set kxx = kyy and cxx = cyy; with them, the per-direction keys are an
     * error, so those are read only without them. */
    NONNEG("stiffness", GR_Q_STIFFNESS, 0, BY_CODE),
    NONNEG("damping", GR_Q_DAMPING, 0, BY_CODE),
    NONNEG("kxx", GR_Q_STIFFNESS, GR__LATER, AT(gr_bearing_t, kxx)),
    NONNEG("kyy", GR_Q_STIFFNESS, GR__LATER, AT(gr_bearing_t, kyy)),
    ANYNUM("kxy", GR_Q_STIFFNESS, 0, AT(gr_bearing_t, kxy)),
    ANYNUM("kyx", GR_Q_STIFFNESS, 0, AT(gr_bearing_t, kyx)),
    NONNEG("cxx", GR_Q_DAMPING, GR__LATER, AT(gr_bearing_t, cxx)),
    NONNEG("cyy", GR_Q_DAMPING, GR__LATER, AT(gr_bearing_t, cyy)),
    ANYNUM("cxy", GR_Q_DAMPING, 0, AT(gr_bearing_t, cxy)),
    ANYNUM("cyx", GR_Q_DAMPING, 0, AT(gr_bearing_t, cyx)),
    NONNEG("axial_stiffness", GR_Q_STIFFNESS, 0, AT(gr_bearing_t, kzz)),
    NONNEG("axial_damping", GR_Q_DAMPING, 0, AT(gr_bearing_t, czz)),
    NONNEG("tilting_stiffness", GR_Q_ROT_STIFFNESS, 0, AT(gr_bearing_t, ktilt)),
    NONNEG("tilting_damping", GR_Q_ROT_DAMPING, 0, AT(gr_bearing_t, ctilt)),
    NONNEG("torsional_stiffness", GR_Q_ROT_STIFFNESS, 0, AT(gr_bearing_t, ktorsion)),
    NONNEG("torsional_damping", GR_Q_ROT_DAMPING, 0, AT(gr_bearing_t, ctorsion)),
    /* Nonlinear laws; which law takes which key is bearing_law_keys below, and a key is read only
     * for a law that takes it. */
    NONNEG("clearance", GR_Q_LENGTH, GR__LATER, AT(gr_bearing_t, clearance)),
    POSITIVE("contact_stiffness", GR_Q_STIFFNESS, GR__LATER, AT(gr_bearing_t, contact_stiffness)),
    INT("balls", GR__LATER, 3, 1000, "must be >= 3 and <= 1000", AT(gr_bearing_t, n_balls)),
    POSITIVE("ball_diameter", GR_Q_LENGTH, GR__GEOMETRY | GR__LATER, AT(gr_bearing_t, ball_diameter)),
    POSITIVE("pitch_diameter", GR_Q_LENGTH, GR__GEOMETRY | GR__LATER, AT(gr_bearing_t, pitch_diameter)),
    NUM("contact_angle", GR_Q_ANGLE, GR__LO_GE | GR__HI_LT | GR__LATER, 0.0, 90.0 * DEG,
        "must be >= 0 deg and < 90 deg", AT(gr_bearing_t, contact_angle)),
    POSITIVE("hertz_constant", GR_Q_HERTZ, GR__LATER, AT(gr_bearing_t, hertz_constant)),
    KIND("mesh", GR__K_MAP, 0),
};

#define LAW_BIT(l)     (1u << (l))
#define CLEARANCE_LAWS (LAW_BIT(GR_BEARING_CLEARANCE_AXES) | LAW_BIT(GR_BEARING_CLEARANCE_RADIAL))

/* The keys of the nonlinear laws: which laws take them, which require them. */
static const struct {
  const char *key;
  unsigned laws;     /* LAW_BIT of every law that takes the key */
  unsigned required; /* LAW_BIT of every law that needs it */
  const char *which; /* the laws, as users read them */
} bearing_law_keys[] = {
    {"clearance", CLEARANCE_LAWS | LAW_BIT(GR_BEARING_BALL), CLEARANCE_LAWS,
     "laws 'clearance-axes', 'clearance-radial' and 'ball'"},
    {"contact_stiffness", CLEARANCE_LAWS, 0, "laws 'clearance-axes' and 'clearance-radial'"},
    {"balls", LAW_BIT(GR_BEARING_BALL), LAW_BIT(GR_BEARING_BALL), "law 'ball'"},
    {"ball_diameter", LAW_BIT(GR_BEARING_BALL), LAW_BIT(GR_BEARING_BALL), "law 'ball'"},
    {"pitch_diameter", LAW_BIT(GR_BEARING_BALL), LAW_BIT(GR_BEARING_BALL), "law 'ball'"},
    {"contact_angle", LAW_BIT(GR_BEARING_BALL), 0, "law 'ball'"},
    {"hertz_constant", LAW_BIT(GR_BEARING_BALL), LAW_BIT(GR_BEARING_BALL), "law 'ball'"},
};

/* (a mesh's name defaults to mesh<N>: parse_meshes) */
static const gr__keydef mesh_keys[] = {
    NAME("name", 0, AT(gr_mesh_t, name)),
    NAME("driver", GR__REQ, BY_CODE),
    NAME("driven", GR__REQ, BY_CODE),
    ANYNUM("position_angle", GR_Q_ANGLE, 0, AT(gr_mesh_t, position_angle)),
    /* required unless stiffness_model: iso6336, which derives it (and refuses it) */
    POSITIVE("stiffness", GR_Q_STIFFNESS, GR__LATER, AT(gr_mesh_t, stiffness)),
    ENUM("stiffness_model", 0, stiffness_model_names, AT(gr_mesh_t, stiffness_model)),
    KIND("stiffness_harmonics", GR__K_LIST, 0),
    NONNEG("damping", GR_Q_DAMPING, 0, AT(gr_mesh_t, damping)),
    NUM("damping_ratio", GR_Q_DIMENSIONLESS, GR__LO_GE | GR__HI_LT, 0.0, 2.0, "must be >= 0 and < 2",
        AT(gr_mesh_t, damping_ratio), DEFAULT(0.1)),
    NONNEG("backlash", GR_Q_LENGTH, 0, AT(gr_mesh_t, backlash)),
    KIND("transmission_error", GR__K_MAP, 0),
    /* checked against the sum of the pitch radii, which is what the mesh keeps */
    POSITIVE("center_distance", GR_Q_LENGTH, GR__GEOMETRY, BY_CODE),
};

/* One harmonic n of a Fourier series: cos and sin coefficients (each default 0), items of a list
 * that go to two arrays (parse_harmonics). */
static const gr__keydef stiffness_harmonic_keys[] = {
    ANYNUM("cos", GR_Q_STIFFNESS, 0, BY_CODE),
    ANYNUM("sin", GR_Q_STIFFNESS, 0, BY_CODE),
};
static const gr__keydef te_harmonic_keys[] = {
    ANYNUM("cos", GR_Q_LENGTH, 0, BY_CODE),
    ANYNUM("sin", GR_Q_LENGTH, 0, BY_CODE),
};
/* (a mapping inside a mesh, whose values the mesh keeps) */
static const gr__keydef te_keys[] = {
    ANYNUM("mean", GR_Q_LENGTH, 0, AT(gr_mesh_t, te_mean)),
    KIND("harmonics", GR__K_LIST, 0),
};

static const gr__keydef drive_keys[] = {
    NAME("shaft", 0, BY_CODE),
    NONNEG("position", GR_Q_LENGTH, 0, AT(gr_torque_t, position)),
    NONNEG("torque", GR_Q_TORQUE, 0, AT(gr_torque_t, torque)),
    NONNEG("power", GR_Q_POWER, 0, BY_CODE), /* gives the torque at the operating speed */
    KIND("harmonics", GR__K_LIST, 0),
};

static const gr__keydef load_keys[] = {
    NAME("shaft", 0, BY_CODE),
    NONNEG("position", GR_Q_LENGTH, 0, AT(gr_torque_t, position)),
    NONNEG("torque", GR_Q_TORQUE, 0, AT(gr_torque_t, torque)),
    KIND("harmonics", GR__K_LIST, 0),
};

/* One harmonic of a torque (drive.harmonics[], load.harmonics[]): A cos(w t + phase) with w an
 * order of the shaft's speed or a fixed frequency (parse_harmonic_spec: exactly one of the two). */
static const gr__keydef torque_harmonic_keys[] = {
    NONNEG("amplitude", GR_Q_TORQUE, GR__REQ, AT(gr_harmonic_t, amplitude)),
    ANYNUM("phase", GR_Q_ANGLE, 0, AT(gr_harmonic_t, phase)),
    NUM("order", GR_Q_DIMENSIONLESS, GR__LO_GT | GR__HI_LE, 0.0, 1e4, "must be > 0 and <= 10000",
        AT(gr_harmonic_t, order)),
    POSITIVE("frequency", GR_Q_FREQUENCY, 0, AT(gr_harmonic_t, frequency)),
};

/* = the gr_dir order of model.h */
static const char *const direction_names[] = {"x", "y", "z", "theta_x", "theta_y", "theta_z", NULL};

/* excitations[]: a harmonic force (x, y, z) or moment (theta_*) at a point of a shaft, given by shaft
 * and position or by a gear or disk; the amplitude's quantity follows from the direction. */
static const gr__keydef excitation_keys[] = {
    NAME("name", 0, AT(gr_node_excitation_t, name)),
    NAME("shaft", 0, BY_CODE),
    NONNEG("position", GR_Q_LENGTH, 0, AT(gr_node_excitation_t, position)),
    NAME("gear", 0, BY_CODE),
    NAME("disk", 0, BY_CODE),
    ENUM("direction", GR__REQ, direction_names, BY_CODE),
    NONNEG("amplitude", GR_Q_FORCE, GR__REQ, BY_CODE),
    ANYNUM("phase", GR_Q_ANGLE, 0, AT(gr_node_excitation_t, harmonic.phase)),
    NUM("order", GR_Q_DIMENSIONLESS, GR__LO_GT | GR__HI_LE, 0.0, 1e4, "must be > 0 and <= 10000",
        AT(gr_node_excitation_t, harmonic.order)),
    POSITIVE("frequency", GR_Q_FREQUENCY, 0, AT(gr_node_excitation_t, harmonic.frequency)),
};
static const gr__keydef excitation_force = NONNEG("amplitude", GR_Q_FORCE, 0, BY_CODE);
static const gr__keydef excitation_moment = NONNEG("amplitude", GR_Q_TORQUE, 0, BY_CODE);

static const gr__keydef operating_keys[] = {
    POSITIVE("speed", GR_Q_ANGULAR_SPEED, GR__REQ, AT(gr_operating_t, speed)),
    KIND("range", GR__K_LIST, 0),
};
static const gr__keydef range_item = POSITIVE("range", GR_Q_ANGULAR_SPEED, 0, BY_CODE);

/* What a study runs, its variants and its criteria. */
static const gr__keydef analyses_keys[] = {
    KIND("modes", GR__K_MAP, 0),   KIND("campbell", GR__K_MAP, 0),   KIND("response", GR__K_MAP, 0),
    KIND("sweeps", GR__K_LIST, 0), KIND("snapshots", GR__K_LIST, 0), KIND("frf", GR__K_MAP, 0),
    KIND("ucs", GR__K_MAP, 0),     KIND("maps", GR__K_LIST, 0),
};
static const gr__keydef modes_keys[] = {
    POSITIVE("speed", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, modes_speed)),
    INT("count", 0, 1, 200, "must be >= 1 and <= 200", AT(gr_analyses_t, modes_count), DEFAULT(10)),
    KIND("videos", GR__K_LIST, 0),
};
static const gr__keydef video_item = INT("videos", 0, 1, 200, "a mode number >= 1 and <= 200", BY_CODE);
static const gr__keydef campbell_keys[] = {
    NONNEG("from", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, campbell_from)),
    POSITIVE("to", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, campbell_to)),
    POSITIVE("step", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, campbell_step)),
    INT("count", 0, 1, 200, "must be >= 1 and <= 200", AT(gr_analyses_t, campbell_count), DEFAULT(10)),
};
/* The linear unbalance response (docs/forced-response.md); probes are checked against the gears
 * (parse_response_section). */
static const gr__keydef response_keys[] = {
    NONNEG("from", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, response_from)),
    POSITIVE("to", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, response_to)),
    POSITIVE("step", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, response_step)),
    KIND("probes", GR__K_LIST, 0),
    KIND("unbalance", GR__K_MAP, 0), /* {grade: G2.5} or {GEAR: E, ...} (parse_response_unbalance) */
};
/* A frequency response function (docs/forced-response.md): the `gearrotor frf` command's options;
 * in and out are checked against the gears, the range across keys (parse_frf_section). */
static const char *const frf_grid_names[] = {"log", "linear", NULL};
static const char *const frf_kind_names[] = {"receptance", "mobility", "accelerance", NULL}; /* gr_frf_kind */
static const gr__keydef frf_keys[] = {
    TEXT("in", GR__REQ, AT(gr_analyses_t, frf_in), SRC_AT(gr_analyses_t, frf_in_src)),
    TEXT("out", 0, AT(gr_analyses_t, frf_out), SRC_AT(gr_analyses_t, frf_out_src)),
    POSITIVE("speed", GR_Q_ANGULAR_SPEED, 0, AT(gr_analyses_t, frf_speed)),
    NONNEG("from", GR_Q_FREQUENCY, 0, AT(gr_analyses_t, frf_from)),
    POSITIVE("to", GR_Q_FREQUENCY, 0, AT(gr_analyses_t, frf_to)),
    INT("points", 0, 2, 100000, "must be >= 2 and <= 100000", AT(gr_analyses_t, frf_points), DEFAULT(400)),
    ENUM("grid", 0, frf_grid_names, AT(gr_analyses_t, frf_linear), DEFAULT(0)),
    ENUM("kind", 0, frf_kind_names, AT(gr_analyses_t, frf_kind), DEFAULT(0)),
};
/* The undamped critical-speed map: the `gearrotor ucs` command's options. */
static const gr__keydef ucs_keys[] = {
    POSITIVE("from", GR_Q_STIFFNESS, 0, AT(gr_analyses_t, ucs_from)),
    POSITIVE("to", GR_Q_STIFFNESS, 0, AT(gr_analyses_t, ucs_to)),
    INT("points", 0, 2, 10000, "must be >= 2 and <= 10000", AT(gr_analyses_t, ucs_points), DEFAULT(49)),
    INT("count", 0, 1, 50, "must be >= 1 and <= 50", AT(gr_analyses_t, ucs_count), DEFAULT(3)),
};
static const gr__keydef test_eccentricity_item =
    NUM("unbalance", GR_Q_LENGTH, GR__LO_GE, 0.0, 0.0, "must be >= 0: an eccentricity (e.g. 3 um)", BY_CODE);
/* from, to and step are kept as written: a speed sweep converts them, another key's schema does at
 * each point (parse_sweep_spec). */
/* What a sweep and a map's rows share after their name and param: the values and each point's run. */
#define SWEEP_POINT_KEYS                                                                                     \
  TEXT("from", 0, AT(gr_sweep_spec_t, from_text)), TEXT("to", 0, AT(gr_sweep_spec_t, to_text)),              \
      TEXT("step", 0, AT(gr_sweep_spec_t, step_text)), KIND("values", GR__K_LIST, 0),                        \
      REVS("revs", GR__LO_GT, "must be > 0 and <= 1e6", AT(gr_sweep_spec_t, revs)),                          \
      REVS("transient_revs", GR__LO_GE, "must be >= 0 and <= 1e6", AT(gr_sweep_spec_t, transient_revs)),     \
      TEXT("probe", 0, AT(gr_sweep_spec_t, probe), SRC_AT(gr_sweep_spec_t, probe_src)),                      \
      BOOL("lyapunov", 0, AT(gr_sweep_spec_t, lyapunov)),                                                    \
      ENUM("method", 0, sweep_method_names, AT(gr_sweep_spec_t, simulate_only)), /* simulate: true */        \
      INT("chunk", 0, 1, 100000, "must be >= 1 and <= 100000", AT(gr_sweep_spec_t, chunk))
static const gr__keydef sweep_keys[] = {
    NAME("name", GR__REQ, AT(gr_sweep_spec_t, name)),
    TEXT("param", 0, AT(gr_sweep_spec_t, param), DEFAULT_TEXT("speed")),
    SWEEP_POINT_KEYS,
    BOOL("continuation", 0, AT(gr_sweep_spec_t, continuation)),
    INT("periods", 0, 1, 64, "must be >= 1 and <= 64", AT(gr_sweep_spec_t, continuation_periods), DEFAULT(1)),
};
static const gr__keydef sweep_speed_item = POSITIVE("from", GR_Q_ANGULAR_SPEED, 0, BY_CODE);
/* A map: the keys of a sweep over its second key (rows), without continuation (a map classifies states;
 * an orbit continued over both parameters is not what it computes), and its speeds. */
static const gr__keydef map_keys[] = {
    NAME("name", GR__REQ, AT(gr_sweep_spec_t, name)),
    TEXT("param", GR__REQ, AT(gr_sweep_spec_t, param)),
    SWEEP_POINT_KEYS,
    KIND("speed", GR__K_MAP, GR__REQ),
};
static const gr__keydef map_speed_keys[] = {
    POSITIVE("from", GR_Q_ANGULAR_SPEED, GR__REQ, AT(gr_map_spec_t, speed_from)),
    POSITIVE("to", GR_Q_ANGULAR_SPEED, GR__REQ, AT(gr_map_spec_t, speed_to)),
    POSITIVE("step", GR_Q_ANGULAR_SPEED, GR__REQ, AT(gr_map_spec_t, speed_step)),
};
static const gr__keydef snapshot_item = POSITIVE("snapshots", GR_Q_ANGULAR_SPEED, 0, BY_CODE);
static const gr__keydef variant_keys[] = {
    NAME("name", GR__REQ, AT(gr_variant_t, name)),
    KIND("set", GR__K_MAP, GR__REQ),
};
static const char *const criterion_names[] = {"no_chaos",
                                              "max_rms",
                                              "max_peak_to_peak",
                                              "separation_margin",
                                              "no_contact_loss",
                                              "bearing_clearance_not_exceeded",
                                              "no_period_doubling",
                                              "max_unbalance_response",
                                              "min_log_dec",
                                              "max_dynamic_factor",
                                              NULL}; /* = gr_criterion_kind order */
/* min_log_dec's limit: the least log decrement, a bare number. Negative limits would let an unstable
 * mode pass; 10 is far beyond any bearing-supported rotor (zeta 0.85). */
static const gr__keydef log_dec_limit =
    NUM("limit", GR_Q_DIMENSIONLESS, GR__LO_GE | GR__HI_LE, 0.0, 10.0,
        "must be a bare number >= 0 and <= 10: the least log decrement (e.g. 0.1)", BY_CODE);
/* (from and to default to the operating range: parse_criteria) */
static const gr__keydef criterion_keys[] = {
    ENUM("kind", GR__REQ, criterion_names, AT(gr_criterion_t, kind)),
    TEXT("sweep", 0, AT(gr_criterion_t, sweep)),
    NONNEG("from", GR_Q_ANGULAR_SPEED, 0, AT(gr_criterion_t, from)),
    POSITIVE("to", GR_Q_ANGULAR_SPEED, 0, AT(gr_criterion_t, to)),
    /* A length, but min_log_dec's (log_dec_limit) and max_dynamic_factor's (criterion_kv_limit) are
     * bare numbers: read by parse_criteria once the kind is known. */
    POSITIVE("limit", GR_Q_LENGTH, GR__LATER, AT(gr_criterion_t, limit)),
    TEXT("probe", 0, AT(gr_criterion_t, probe), SRC_AT(gr_criterion_t, probe_src)),
    NUM("order_margin", GR_Q_FRACTION, GR__LO_GE | GR__HI_LT, 0.0, 1.0, "must be >= 0 % and < 100 %",
        AT(gr_criterion_t, order_margin), DEFAULT(GR_ORDER_MARGIN_DEFAULT)),
};

/* max_dynamic_factor's limit: K_v = peak / static mesh force, which is >= 1 in any steady state (the
 * mean force is the static one), so a limit below 1 could never pass; above 100 is a typo. */
static const gr__keydef criterion_kv_limit =
    NUM("limit", GR_Q_DIMENSIONLESS, GR__LO_GE | GR__HI_LE, 1.0, 100.0,
        "must be a bare number >= 1 and <= 100 (K_v = peak / static mesh force)", AT(gr_criterion_t, limit));

static const gr__keydef model_keys[] = {
    ENUM("beam", 0, beam_names, AT(gr_model_options_t, beam), DEFAULT(GR_BEAM_EULER_BERNOULLI)),
    BOOL("rotary_inertia", 0, AT(gr_model_options_t, rotary_inertia), DEFAULT(true)),
    BOOL("gyroscopic", 0, AT(gr_model_options_t, gyroscopic), DEFAULT(true)),
    NONNEG("rayleigh_alpha", GR_Q_INVERSE_TIME, 0, AT(gr_model_options_t, rayleigh_alpha)),
    NONNEG("rayleigh_beta", GR_Q_TIME, 0, AT(gr_model_options_t, rayleigh_beta)),
    NONNEG("gravity", GR_Q_ACCELERATION, 0, BY_CODE), /* the field is a vector: -g along y */
};

static const gr__keydef solver_keys[] = {
    ENUM("method", 0, solver_names, AT(gr_solver_options_t, kind), DEFAULT(GR_SOLVER_NEWMARK)),
    /* 0: the solver's own default */
    POSITIVE("step", GR_Q_TIME, 0, AT(gr_solver_options_t, step), DEFAULT(0.0)),
    NUM("rtol", GR_Q_DIMENSIONLESS, GR__LO_GT | GR__HI_LE, 0.0, 0.1, "must be > 0 and <= 0.1",
        AT(gr_solver_options_t, rtol), DEFAULT(1e-6)),
    POSITIVE("atol", GR_Q_DIMENSIONLESS, 0, AT(gr_solver_options_t, atol), DEFAULT(1e-12)),
    /* 0: the solver's own default */
    {.key = "max_steps",
     .kind = GR__K_INT,
     .flags = GR__LO_GE,
     .lo = 1,
     .rule = "must be >= 1",
     AT(gr_solver_options_t, max_steps),
     DEFAULT(0)},
    BOOL("allow_unstable_step", 0, AT(gr_solver_options_t, allow_unstable_step), DEFAULT(false)),
    TEXT("reduction", 0, BY_CODE), /* auto, none, or a number of modes */
    /* rk4: locate the contact switches. The struct stores the exception, so that a zero-initialised
     * gr_solver_options_t locates events too. */
    BOOL("events", GR__NEGATE, AT(gr_solver_options_t, no_events), DEFAULT(true)),
};

static const gr__keydef simulate_keys[] = {
    REVS("transient_revs", GR__LO_GE, "must be >= 0 and <= 1e6", AT(gr_simulate_options_t, transient_revs),
         DEFAULT(200.0)),
    REVS("revs", GR__LO_GT, "must be > 0 and <= 1e6", AT(gr_simulate_options_t, revs), DEFAULT(100.0)),
    INT("samples_per_rev", 0, 1, 1000000, "must be >= 1 and <= 1000000",
        AT(gr_simulate_options_t, samples_per_rev), DEFAULT(64)),
};

/* A part's own mesh file. `scale` is a length: the size of one unit of the file (1 = metres,
 * `1 mm` = a file in millimetres). */
static const gr__keydef part_mesh_keys[] = {
    TEXT("file", GR__REQ, BY_CODE), /* no limit but the study file's own size: the text is the node's */
    POSITIVE("scale", GR_Q_LENGTH, 0, AT(gr_part_mesh_t, scale), DEFAULT(1.0)),
    KIND("rotate", GR__K_LIST, 0),
    KIND("translate", GR__K_LIST, 0),
};
static const gr__keydef rotate_item = ANYNUM("rotate", GR_Q_ANGLE, 0, BY_CODE);
static const gr__keydef translate_item = ANYNUM("translate", GR_Q_LENGTH, 0, BY_CODE);

/* gearrotor render's own defaults, so a study without a render section draws as before (the size,
 * a list, is 1280 x 720: init_defaults). */
static const gr__keydef render_keys[] = {
    KIND("size", GR__K_LIST, 0),
    ENUM("view", 0, view_names, AT(gr_render_options_t, view), DEFAULT(0)),
    TEXT("exaggeration", 0, BY_CODE), /* auto, or a number > 0 */
    INT("frames", 0, GR_RENDER_FRAMES_MIN, GR_RENDER_FRAMES_MAX, "must be >= 2 and <= 1000",
        AT(gr_render_options_t, frames), DEFAULT(48)),
    INT("fps", 0, GR_RENDER_FPS_MIN, GR_RENDER_FPS_MAX, "must be >= 1 and <= 120",
        AT(gr_render_options_t, fps), DEFAULT(24)),
};
static const gr__keydef size_item =
    INT("size", 0, GR_RENDER_SIZE_MIN, GR_RENDER_SIZE_MAX, "must be >= 64 and <= 7680 pixels", BY_CODE);

static const gr__keydef reference_keys[] = {KIND("shaft_stiffness", GR__K_MAP, 0)};
static const gr__keydef reference_stiffness = POSITIVE("shaft_stiffness", GR_Q_STIFFNESS, 0, BY_CODE);

/* ---- helpers ---------------------------------------------------------------------------------- */

static void set_src(loader_t *L, gr_source_t *src, const gr__ynode *node) {
  src->file = L->sys->source_file;
  src->line = node ? node->line : 0;
  src->column = node ? node->column : 0;
}

static void *alloc_items(loader_t *L, size_t n, size_t size) {
  void *p = calloc(n ? n : 1, size);
  if (!p && !L->c.nomem) {
    L->c.nomem = true;
    gr_error_add(L->c.err, GR_E_NOMEM, "%s: out of memory", L->c.file);
  }
  return p;
}

static const char *entity_name(const void *base, size_t stride, size_t i) {
  return (const char *)base + i * stride;
}

/* Reports a name already used by an earlier entry of the same list. */
static void check_unique(loader_t *L, gr__map *m, const char *list_path, const void *base, size_t stride,
                         size_t i, const gr_source_t *srcs, size_t src_stride) {
  const char *name = entity_name(base, stride, i);
  if (!name[0])
    return;
  for (size_t j = 0; j < i; j++) {
    if (strcmp(entity_name(base, stride, j), name) != 0)
      continue;
    const gr_source_t *s = (const gr_source_t *)((const char *)srcs + j * src_stride);
    char path[GR__PATH_LEN];
    gr__path_key(path, m->path, "name");
    gr__report(&L->c, gr__map_at(m, "name"), path, name, "duplicate name (%s[%zu] at line %d has it too)",
               list_path, j, s->line);
    return;
  }
}

/* Looks a name up in a list of entities; reports an unknown name with the known ones. */
static gr__got resolve(loader_t *L, gr__map *m, const char *key, const char *what, const void *base, size_t n,
                       size_t stride, size_t *idx) {
  char name[GR_NAME_MAX];
  gr__got g = gr__get_name(m, key, name, sizeof name);
  if (g != GR__GOT_OK)
    return g;
  for (size_t i = 0; i < n; i++)
    if (strcmp(entity_name(base, stride, i), name) == 0) {
      *idx = i;
      return GR__GOT_OK;
    }
  /* Materials and shafts are required lists: their absence is already reported, and an
   * "unknown" on every reference to them would bury that one real error. */
  if (n == 0 && (strcmp(what, "material") == 0 || strcmp(what, "shaft") == 0))
    return GR__GOT_BAD;
  char known[512];
  size_t o = 0, best = (size_t)-1;
  const char *suggest = NULL;
  known[0] = '\0';
  for (size_t i = 0; i < n; i++) {
    const char *k = entity_name(base, stride, i);
    if (!k[0])
      continue;
    if (o < sizeof known)
      o += (size_t)snprintf(known + o, sizeof known - o, "%s%s", o ? ", " : "", k);
    size_t d = gr_edit_distance(name, k);
    if (d < best) {
      best = d;
      suggest = k;
    }
  }
  char path[GR__PATH_LEN], hint[128] = "";
  gr__path_key(path, m->path, key);
  if (suggest && (best <= 2 || best * 3 <= strlen(name)))
    snprintf(hint, sizeof hint, "; did you mean '%s'?", suggest);
  if (known[0])
    gr__report(&L->c, gr__map_value(m, key), path, name, "unknown %s (known: %s)%s", what, known, hint);
  else
    gr__report(&L->c, gr__map_value(m, key), path, name, "unknown %s (none is defined)", what);
  return GR__GOT_BAD;
}

static const char *mm(double meters, char *buf, size_t len) {
  snprintf(buf, len, "%.6g mm", meters * 1e3);
  return buf;
}

/* A position read from `key` must lie on the shaft; tiny overshoots from unit conversion are
 * clamped. Skipped when the shaft's own length is in error. */
static bool check_position(loader_t *L, gr__map *m, const char *key, size_t shaft, double *pos) {
  if (!L->shaft_ok[shaft])
    return false;
  const gr_shaft_t *s = &L->sys->shafts[shaft];
  double len = gr_shaft_length(s), tol = 1e-9 * len;
  if (*pos < -tol || *pos > len + tol) {
    char path[GR__PATH_LEN], b1[64];
    gr__path_key(path, m->path, key);
    gr__report(&L->c, gr__map_value(m, key), path, gr__map_text(m, key),
               "must lie on the shaft, from 0 to %s (shaft '%s' is %s long)", mm(len, b1, sizeof b1), s->name,
               b1);
    return false;
  }
  *pos = fmin(fmax(*pos, 0.0), len);
  return true;
}

/* Outer diameter of the shaft at a position; at a shoulder the larger of the two, which is
 * what a bore sliding on from either side must clear. */
static double shaft_od_at(const gr_shaft_t *s, double pos) {
  double z = 0.0, od = 0.0, tol = 1e-9 * gr_shaft_length(s);
  for (size_t i = 0; i < s->n_segments; i++) {
    double z1 = z + s->segments[i].length;
    if (pos >= z - tol && pos <= z1 + tol && s->segments[i].outer_diameter > od)
      od = s->segments[i].outer_diameter;
    z = z1;
  }
  return od;
}

static bool rel_equal(double a, double b, double rel) {
  return fabs(a - b) <= rel * fmax(fabs(a), fabs(b));
}

/* Principal moments of a rigid body obey Ip <= Id + Id (triangle inequality about the axis). */
static void check_inertias(loader_t *L, gr__map *m, double ip, double id) {
  if (ip <= 2.0 * id * (1.0 + 1e-6))
    return;
  char path[GR__PATH_LEN];
  gr__path_key(path, m->path, "polar_inertia");
  gr__report(&L->c, gr__map_value(m, "polar_inertia"), path, gr__map_text(m, "polar_inertia"),
             "must not exceed 2 x diametral_inertia (%s) for a rigid body; are the two swapped?",
             gr__map_text(m, "diametral_inertia"));
}

/* A list of exactly three numbers [x, y, z] of the item's quantity at `key`; absent leaves out as it is. */
static bool parse_vec3(loader_t *L, gr__map *m, const char *key, const gr__keydef *item, const char *what,
                       double out[3]) {
  const gr__ynode *v = gr__map_value(m, key);
  if (!v)
    return true;
  char kpath[GR__PATH_LEN], ipath[GR__PATH_LEN], buf[256];
  gr__path_key(kpath, m->path, key);
  if (v->kind != GR__Y_SEQ || v->n_kids != 3) {
    gr__report(&L->c, v, kpath, gr__show(v, buf, sizeof buf), "expected a list of three %s, [x, y, z]", what);
    return false;
  }
  double got[3] = {0};
  bool ok = true;
  for (size_t k = 0; k < 3; k++) {
    gr__path_index(ipath, kpath, k);
    ok &= gr__scalar_num(&L->c, v->kids[k], ipath, item, &got[k]) == GR__GOT_OK;
  }
  if (ok)
    memcpy(out, got, sizeof got);
  return ok;
}

/* A relative mesh path is taken from the study file's folder (the working folder for a study given as
 * text under a name without one), so a study and its meshes can move together. Malloc'd; NULL when
 * out of memory. */
static char *mesh_path(const char *study, const char *file) {
  const char *slash = strrchr(study, '/');
  return file[0] == '/' || !slash ? gr_strdup_printf(NULL, "%s", file)
                                  : gr_strdup_printf(NULL, "%.*s/%s", (int)(slash - study), study, file);
}

/* Whether a regular file can be opened for reading; otherwise why. A FIFO or device is refused
 * without opening it: opening a FIFO waits for a writer that may never come. */
static bool readable(const char *path, char *why, size_t len) {
  struct stat st;
  if (stat(path, &st) != 0) {
    snprintf(why, len, "%s", strerror(errno));
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    snprintf(why, len, "it is %s, not a regular file",
             S_ISDIR(st.st_mode) ? "a folder" : "a device, FIFO or socket");
    return false;
  }
  const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    snprintf(why, len, "%s", strerror(errno));
    return false;
  }
  close(fd);
  return true;
}

/* The `mesh:` of a shaft, gear or bearing. Only the keys and the file's presence are checked here: the
 * renderer reads the file (with assimp), so that checking a study does not pay for loading meshes. */
static void parse_part_mesh(loader_t *L, gr__map *part, gr_part_mesh_t *pm) {
  const gr__ynode *node = gr__map_value(part, "mesh");
  char path[GR__PATH_LEN], fpath[GR__PATH_LEN], why[256];
  gr__path_key(path, part->path, "mesh");
  gr__path_key(fpath, path, "file");
  if (node)
    set_src(L, &pm->src, gr__map_key_node(part, "mesh"));
  gr__map m;
  if (!gr__map_read(&m, &L->c, node, path, part_mesh_keys, N_OF(part_mesh_keys), pm) || !node)
    return;
  const gr__ynode *at = gr__map_value(&m, "file");
  gr__got fg = gr__get_text(&m, "file", NULL, 0);
  const char *file = fg == GR__GOT_OK ? at->text : "";
  parse_vec3(L, &m, "rotate", &rotate_item, "angles", pm->rotate);
  parse_vec3(L, &m, "translate", &translate_item, "lengths", pm->translate);
  if (fg != GR__GOT_OK)
    return;
  if (!file[0])
    gr__report(&L->c, at, fpath, "''", "expected the path of a mesh file (STL, glTF, OBJ, PLY, ...)");
  else if (!(pm->file = mesh_path(L->c.file, file)))
    L->c.nomem = true;
  else if (!readable(pm->file, why, sizeof why))
    gr__report(&L->c, at, fpath, file, "cannot read the mesh file '%s': %s", pm->file, why);
  else
    pm->given = true;
}

/* Item i of a list of entities: where it is, and its mapping read against its table into the
 * entity (gr__map_read); the item's path is m->path. */
static bool read_item(loader_t *L, gr__map *m, const gr__ynode *list, const char *path, size_t i,
                      const gr__keydef *defs, size_t n_defs, void *item, gr_source_t *src) {
  char ipath[GR__PATH_LEN];
  gr__path_index(ipath, path, i);
  set_src(L, src, list->kids[i]);
  return gr__map_read(m, &L->c, list->kids[i], ipath, defs, n_defs, item);
}

/* ---- sections --------------------------------------------------------------------------------- */

static void parse_materials(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  size_t n = gr__list_open(&L->c, node, path, true);
  if (!n || !(sys->materials = alloc_items(L, n, sizeof *sys->materials)))
    return;
  sys->n_materials = n;
  for (size_t i = 0; i < n; i++) {
    gr_material_t *mat = &sys->materials[i];
    char kpath[GR__PATH_LEN];
    gr__map m;
    if (!read_item(L, &m, node, path, i, material_keys, N_OF(material_keys), mat, &mat->src))
      continue;
    if (gr__map_got(&m, "name") == GR__GOT_OK)
      check_unique(L, &m, path, sys->materials, sizeof *mat, i, &sys->materials[0].src, sizeof *mat);
    bool e_ok = gr__map_got(&m, "youngs_modulus") == GR__GOT_OK;
    double nu = 0.0;
    gr__got g_got = gr__map_got(&m, "shear_modulus");
    gr__got nu_got = gr__get_num(&m, "poisson_ratio", &nu);
    bool has_g = gr__map_has(&m, "shear_modulus"), has_nu = gr__map_has(&m, "poisson_ratio");
    if (has_g && has_nu) {
      gr__path_key(kpath, m.path, "poisson_ratio");
      gr__report(&L->c, gr__map_value(&m, "poisson_ratio"), kpath, gr__map_text(&m, "poisson_ratio"),
                 "give shear_modulus or poisson_ratio, not both (shear_modulus is %s)",
                 gr__map_text(&m, "shear_modulus"));
    } else if (!has_g && !has_nu) {
      gr__path_key(kpath, m.path, "shear_modulus");
      gr__report(&L->c, m.node, kpath, NULL,
                 "missing required key 'shear_modulus' (or give 'poisson_ratio')");
    } else if (nu_got == GR__GOT_OK && e_ok) {
      mat->shear_modulus = mat->youngs_modulus / (2.0 * (1.0 + nu));
    } else if (g_got == GR__GOT_OK && e_ok) {
      double implied = mat->youngs_modulus / (2.0 * mat->shear_modulus) - 1.0;
      if (!(implied < 0.5)) {
        gr__path_key(kpath, m.path, "shear_modulus");
        gr__report(&L->c, gr__map_value(&m, "shear_modulus"), kpath, gr__map_text(&m, "shear_modulus"),
                   "with youngs_modulus %s this implies a Poisson ratio of %.4g; an isotropic material "
                   "needs shear_modulus > youngs_modulus / 3",
                   gr__map_text(&m, "youngs_modulus"), implied);
      }
    }
  }
}

static void parse_shafts(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  size_t n = gr__list_open(&L->c, node, path, true);
  if (!n || !(sys->shafts = alloc_items(L, n, sizeof *sys->shafts)))
    return;
  sys->n_shafts = n;
  if (!(L->shaft_ok = alloc_items(L, n, sizeof *L->shaft_ok)))
    return;
  for (size_t i = 0; i < n; i++) {
    gr_shaft_t *sh = &sys->shafts[i];
    char kpath[GR__PATH_LEN];
    gr__map m;
    if (!read_item(L, &m, node, path, i, shaft_keys, N_OF(shaft_keys), sh, &sh->src))
      continue;
    if (gr__map_got(&m, "name") == GR__GOT_OK)
      check_unique(L, &m, path, sys->shafts, sizeof *sh, i, &sys->shafts[0].src, sizeof *sh);
    parse_part_mesh(L, &m, &sh->mesh);

    gr__path_key(kpath, m.path, "segments");
    const gr__ynode *segs = gr__map_value(&m, "segments");
    size_t ns = gr__list_open(&L->c, segs, kpath, true);
    if (!ns || !(sh->segments = alloc_items(L, ns, sizeof *sh->segments)))
      continue;
    sh->n_segments = ns;
    bool ok = true;
    for (size_t j = 0; j < ns; j++) {
      gr_segment_t *seg = &sh->segments[j];
      char dpath[GR__PATH_LEN];
      gr__map sm;
      if (!read_item(L, &sm, segs, kpath, j, segment_keys, N_OF(segment_keys), seg, &seg->src)) {
        ok = false;
        continue;
      }
      ok &= gr__map_got(&sm, "length") == GR__GOT_OK;
      bool od_ok = gr__map_got(&sm, "outer_diameter") == GR__GOT_OK;
      bool id_ok = gr__map_got(&sm, "inner_diameter") != GR__GOT_BAD;
      ok &= od_ok && id_ok;
      if (od_ok && id_ok && seg->inner_diameter >= seg->outer_diameter) {
        gr__path_key(dpath, sm.path, "inner_diameter");
        gr__report(&L->c, gr__map_value(&sm, "inner_diameter"), dpath, gr__map_text(&sm, "inner_diameter"),
                   "must be smaller than outer_diameter (%s)", gr__map_text(&sm, "outer_diameter"));
        ok = false;
      }
      resolve(L, &sm, "material", "material", sys->materials, sys->n_materials, sizeof *sys->materials,
              &seg->material);
    }
    L->shaft_ok[i] = ok;
  }
}

/* The shaft and position of a component; true when both are valid and the position is on it. */
static bool parse_placement(loader_t *L, gr__map *m, size_t *shaft, double *pos) {
  gr_system_t *sys = L->sys;
  bool s_ok =
      resolve(L, m, "shaft", "shaft", sys->shafts, sys->n_shafts, sizeof *sys->shafts, shaft) == GR__GOT_OK;
  bool p_ok = gr__map_got(m, "position") == GR__GOT_OK;
  return s_ok && p_ok && check_position(L, m, "position", *shaft, pos);
}

static void missing(loader_t *L, gr__map *m, const char *key, const char *why) {
  char kpath[GR__PATH_LEN];
  gr__path_key(kpath, m->path, key);
  gr__report(&L->c, m->node, kpath, NULL, "missing key '%s' (%s)", key, why);
}

static void parse_disks(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  size_t n = gr__list_open(&L->c, node, path, false);
  if (!n || !(sys->disks = alloc_items(L, n, sizeof *sys->disks)))
    return;
  sys->n_disks = n;
  static const char *const inertial[] = {"mass", "polar_inertia", "diametral_inertia"};
  static const char *const geometric[] = {"outer_diameter", "width", "material"};
  for (size_t i = 0; i < n; i++) {
    gr_disk_t *d = &sys->disks[i];
    char kpath[GR__PATH_LEN];
    gr__map m;
    snprintf(d->name, sizeof d->name, "disk%zu", i + 1);
    if (!read_item(L, &m, node, path, i, disk_keys, N_OF(disk_keys), d, &d->src))
      continue;
    check_unique(L, &m, path, sys->disks, sizeof *d, i, &sys->disks[0].src, sizeof *d);
    bool placed = parse_placement(L, &m, &d->shaft, &d->position);

    bool m_ok = gr__map_got(&m, "mass") == GR__GOT_OK;
    bool ip_ok = gr__map_got(&m, "polar_inertia") == GR__GOT_OK;
    bool id_ok = gr__map_got(&m, "diametral_inertia") == GR__GOT_OK;
    size_t n_inertial = 0;
    for (size_t k = 0; k < 3; k++)
      n_inertial += gr__map_has(&m, inertial[k]);

    bool od_ok = gr__map_got(&m, "outer_diameter") == GR__GOT_OK;
    bool w_ok = gr__map_got(&m, "width") == GR__GOT_OK;
    gr__got bore_got = gr__map_got(&m, "inner_diameter");
    size_t mat = 0;
    gr__got mat_got = gr__map_has(&m, "material") ? resolve(L, &m, "material", "material", sys->materials,
                                                            sys->n_materials, sizeof *sys->materials, &mat)
                                                  : GR__GOT_NONE;
    bool bore_ok = bore_got == GR__GOT_OK;
    if (bore_got == GR__GOT_NONE && placed) {
      d->inner_diameter = shaft_od_at(&sys->shafts[d->shaft], d->position);
      bore_ok = true;
    }
    if (od_ok && bore_ok && d->inner_diameter >= d->outer_diameter) {
      char b1[64];
      gr__path_key(kpath, m.path, "inner_diameter");
      if (bore_got == GR__GOT_OK)
        gr__report(&L->c, gr__map_value(&m, "inner_diameter"), kpath, gr__map_text(&m, "inner_diameter"),
                   "must be smaller than outer_diameter (%s)", gr__map_text(&m, "outer_diameter"));
      else {
        gr__path_key(kpath, m.path, "outer_diameter");
        gr__report(&L->c, gr__map_value(&m, "outer_diameter"), kpath, gr__map_text(&m, "outer_diameter"),
                   "must be larger than the shaft's outer diameter there (%s, the default inner_diameter)",
                   mm(d->inner_diameter, b1, sizeof b1));
      }
      bore_ok = false;
    }

    if (n_inertial == 3) {
      if (m_ok && ip_ok && id_ok)
        check_inertias(L, &m, d->polar_inertia, d->diametral_inertia);
    } else if (n_inertial > 0) {
      for (size_t k = 0; k < 3; k++)
        if (!gr__map_has(&m, inertial[k]))
          missing(L, &m, inertial[k], "mass, polar_inertia and diametral_inertia go together");
    } else {
      for (size_t k = 0; k < 3; k++)
        if (!gr__map_has(&m, geometric[k]))
          missing(L, &m, geometric[k],
                  "a disk needs mass, polar_inertia and diametral_inertia, or outer_diameter, width and "
                  "material");
      if (od_ok && w_ok && bore_ok && mat_got == GR__GOT_OK) {
        double o = d->outer_diameter, b = d->inner_diameter, w = d->width;
        d->mass = sys->materials[mat].density * PI * (o * o - b * b) * w / 4.0;
        d->polar_inertia = d->mass * (o * o + b * b) / 8.0;
        d->diametral_inertia = d->polar_inertia / 2.0 + d->mass * w * w / 12.0;
      }
    }
  }
}

static void parse_gears(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  size_t n = gr__list_open(&L->c, node, path, false);
  if (!n || !(sys->gears = alloc_items(L, n, sizeof *sys->gears)))
    return;
  sys->n_gears = n;
  if (!(L->gear_ok = alloc_items(L, n, sizeof *L->gear_ok)))
    return;
  for (size_t i = 0; i < n; i++) {
    gr_gear_t *g = &sys->gears[i];
    char kpath[GR__PATH_LEN], b1[64];
    gr__map m;
    if (!read_item(L, &m, node, path, i, gear_keys, N_OF(gear_keys), g, &g->src))
      continue;
    if (gr__map_got(&m, "name") == GR__GOT_OK)
      check_unique(L, &m, path, sys->gears, sizeof *g, i, &sys->gears[0].src, sizeof *g);
    bool shaft_ok = resolve(L, &m, "shaft", "shaft", sys->shafts, sys->n_shafts, sizeof *sys->shafts,
                            &g->shaft) == GR__GOT_OK;
    bool placed = gr__map_got(&m, "position") == GR__GOT_OK && shaft_ok &&
                  check_position(L, &m, "position", g->shaft, &g->position);
    bool z_ok = gr__map_got(&m, "teeth") == GR__GOT_OK;
    bool mn_ok = gr__map_got(&m, "normal_module") == GR__GOT_OK;
    bool beta_ok = gr__map_got(&m, "helix_angle") != GR__GOT_BAD;
    bool an_ok = gr__map_got(&m, "pressure_angle") != GR__GOT_BAD;
    bool hand_ok = gr__map_got(&m, "hand") != GR__GOT_BAD;
    if (beta_ok && g->helix_angle == 0.0) {
      g->hand = GR_HAND_SPUR;
    } else if (beta_ok && gr__map_got(&m, "hand") == GR__GOT_NONE) {
      missing(L, &m, "hand", "required when helix_angle > 0: right or left");
      hand_ok = false;
    }
    bool b_ok = gr__map_got(&m, "face_width") == GR__GOT_OK;
    gr__got rb_got = gr__map_got(&m, "base_radius");
    bool hf_ok = gr__map_got(&m, "dedendum") != GR__GOT_BAD;
    gr__got bore_got = gr__map_got(&m, "bore_diameter");
    gr__got mass_got = gr__map_got(&m, "mass");
    size_t mat = 0;
    gr__got mat_got = gr__map_has(&m, "material") ? resolve(L, &m, "material", "material", sys->materials,
                                                            sys->n_materials, sizeof *sys->materials, &mat)
                                                  : GR__GOT_NONE;
    gr__got ip_got = gr__map_got(&m, "polar_inertia");
    gr__got id_got = gr__map_got(&m, "diametral_inertia");
    parse_part_mesh(L, &m, &g->mesh);

    bool geo_ok = z_ok && mn_ok && beta_ok && an_ok;
    if (geo_ok) {
      double beta = g->helix_angle;
      g->transverse_pressure_angle = atan(tan(g->normal_pressure_angle) / cos(beta));
      g->pitch_radius = g->teeth * g->normal_module / (2.0 * cos(beta));
      g->base_helix_angle = atan(tan(beta) * cos(g->transverse_pressure_angle));
      if (rb_got == GR__GOT_OK) {
        g->base_radius_given = true;
        if (g->base_radius >= g->pitch_radius) {
          gr__path_key(kpath, m.path, "base_radius");
          gr__report(&L->c, gr__map_value(&m, "base_radius"), kpath, gr__map_text(&m, "base_radius"),
                     "must be smaller than the pitch radius z m_n / (2 cos beta) = %s",
                     mm(g->pitch_radius, b1, sizeof b1));
        }
      } else {
        g->base_radius = g->pitch_radius * cos(g->transverse_pressure_angle);
      }
    }
    L->gear_ok[i] = geo_ok && shaft_ok && hand_ok;

    bool bore_ok = bore_got == GR__GOT_OK;
    if (bore_got == GR__GOT_NONE && placed) {
      g->bore_diameter = shaft_od_at(&sys->shafts[g->shaft], g->position);
      bore_ok = true;
    }
    if (geo_ok && hf_ok && bore_ok) {
      double root = 2.0 * (g->pitch_radius - g->dedendum_coefficient * g->normal_module);
      if (g->bore_diameter >= root) {
        const char *key = bore_got == GR__GOT_OK ? "bore_diameter" : "teeth";
        gr__path_key(kpath, m.path, key);
        gr__report(&L->c, gr__map_at(&m, key), kpath, gr__map_text(&m, key),
                   "the bore (%s) must be smaller than the root diameter (%s)",
                   mm(g->bore_diameter, b1, sizeof b1), mm(root, b1 + 32, 32));
        bore_ok = false;
      }
    }

    /* Mass and inertias of an annulus from the pitch circle to the bore, as the brief's default. */
    bool have_mass = mass_got == GR__GOT_OK;
    if (mass_got == GR__GOT_NONE && mat_got == GR__GOT_NONE)
      missing(L, &m, "material", "needed to compute the gear's mass when 'mass' is not given");
    if (mass_got == GR__GOT_NONE && mat_got == GR__GOT_OK && geo_ok && b_ok && bore_ok) {
      double ro = g->pitch_radius, ri = g->bore_diameter / 2.0;
      g->mass = sys->materials[mat].density * PI * (ro * ro - ri * ri) * g->face_width;
      have_mass = true;
    }
    if (have_mass && geo_ok && b_ok && bore_ok) {
      double ro = g->pitch_radius, ri = g->bore_diameter / 2.0, b = g->face_width;
      if (ip_got == GR__GOT_NONE)
        g->polar_inertia = g->mass * (ro * ro + ri * ri) / 2.0;
      if (id_got == GR__GOT_NONE)
        g->diametral_inertia = g->mass * (3.0 * (ro * ro + ri * ri) + b * b) / 12.0;
    }
    if (ip_got == GR__GOT_OK && id_got == GR__GOT_OK)
      check_inertias(L, &m, g->polar_inertia, g->diametral_inertia);
  }
}

/* The keys of the nonlinear radial laws. A key the bearing's law does not take is an error at the
 * key (it would otherwise be silently ignored); with an unknown law only the values themselves are
 * checked, since which keys apply is not known. */
static void parse_bearing_law(loader_t *L, gr__map *m, gr_bearing_t *b, bool law_ok, bool kxx_ok) {
  char kpath[GR__PATH_LEN];
  unsigned bit = LAW_BIT(b->law);
  const char *law = law_names[b->law];
  for (size_t k = 0; law_ok && k < N_OF(bearing_law_keys); k++) {
    const char *key = bearing_law_keys[k].key;
    if (gr__map_has(m, key) && !(bearing_law_keys[k].laws & bit)) {
      gr__path_key(kpath, m->path, key);
      gr__report(&L->c, gr__map_key_node(m, key), kpath, NULL,
                 "'%s' applies to %s only (this bearing's law is '%s')", key, bearing_law_keys[k].which, law);
    } else if (!gr__map_has(m, key) && (bearing_law_keys[k].required & bit) && !gr__map_suggested(m, key)) {
      char why[128];
      snprintf(why, sizeof why, "required by law '%s'", law);
      missing(L, m, key, why);
    }
  }
  /* The values of the keys the law takes (of every key, when the law is unknown). */
  for (size_t k = 0; k < N_OF(bearing_law_keys); k++)
    if (!law_ok || (bearing_law_keys[k].laws & bit))
      gr__read_key(m, bearing_law_keys[k].key);
  if (law_ok && (CLEARANCE_LAWS & bit) && gr__map_got(m, "contact_stiffness") == GR__GOT_NONE) {
    b->contact_stiffness = b->kxx;
    if (kxx_ok && !(b->kxx > 0.0) && !gr__map_suggested(m, "contact_stiffness"))
      missing(L, m, "contact_stiffness",
              "its default is the bearing's kxx, which is 0 here; a clearance law needs a contact "
              "stiffness > 0");
  }
  if (gr__map_got(m, "ball_diameter") == GR__GOT_OK && gr__map_got(m, "pitch_diameter") == GR__GOT_OK &&
      !(b->pitch_diameter > b->ball_diameter)) {
    gr__path_key(kpath, m->path, "pitch_diameter");
    gr__report(&L->c, gr__map_value(m, "pitch_diameter"), kpath, gr__map_text(m, "pitch_diameter"),
               "must be larger than ball_diameter (%s): the ball centres lie on the pitch circle",
               gr__map_text(m, "ball_diameter"));
  }
}

static void parse_bearings(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  size_t n = gr__list_open(&L->c, node, path, false);
  if (!n || !(sys->bearings = alloc_items(L, n, sizeof *sys->bearings)))
    return;
  sys->n_bearings = n;
  for (size_t i = 0; i < n; i++) {
    gr_bearing_t *b = &sys->bearings[i];
    char kpath[GR__PATH_LEN];
    gr__map m;
    snprintf(b->name, sizeof b->name, "bearing%zu", i + 1);
    if (!read_item(L, &m, node, path, i, bearing_keys, N_OF(bearing_keys), b, &b->src))
      continue;
    check_unique(L, &m, path, sys->bearings, sizeof *b, i, &sys->bearings[0].src, sizeof *b);
    parse_placement(L, &m, &b->shaft, &b->position);
    bool law_ok = gr__map_got(&m, "law") != GR__GOT_BAD;

    /* The isotropic shorthands and the per-direction keys must not both be given: which one wins
     * would be a silent guess. */
    static const struct {
      const char *shorthand, *xx, *yy;
    } pairs[] = {{"stiffness", "kxx", "kyy"}, {"damping", "cxx", "cyy"}};
    double *targets[2][2] = {{&b->kxx, &b->kyy}, {&b->cxx, &b->cyy}};
    bool kxx_ok = true; /* kxx (the default contact stiffness) is not in error */
    for (size_t k = 0; k < 2; k++) {
      double v = 0.0;
      gr__got short_got = gr__get_num(&m, pairs[k].shorthand, &v);
      bool has_short = short_got == GR__GOT_OK;
      if (k == 0 && short_got == GR__GOT_BAD)
        kxx_ok = false;
      if (has_short)
        *targets[k][0] = *targets[k][1] = v;
      const char *dirs[2] = {pairs[k].xx, pairs[k].yy};
      for (size_t d = 0; d < 2; d++) {
        if (!gr__map_has(&m, dirs[d]))
          continue;
        if (gr__map_has(&m, pairs[k].shorthand)) {
          gr__path_key(kpath, m.path, dirs[d]);
          gr__report(&L->c, gr__map_value(&m, dirs[d]), kpath, gr__map_text(&m, dirs[d]),
                     "give either %s (sets %s = %s) or %s/%s, not both", pairs[k].shorthand, pairs[k].xx,
                     pairs[k].yy, pairs[k].xx, pairs[k].yy);
          if (k == 0 && d == 0)
            kxx_ok = false;
          continue;
        }
        if (gr__read_key(&m, dirs[d]) == GR__GOT_BAD && k == 0 && d == 0)
          kxx_ok = false;
      }
    }
    parse_bearing_law(L, &m, b, law_ok, kxx_ok);
    parse_part_mesh(L, &m, &b->mesh);
  }
}

static void check_mesh_pair(loader_t *L, gr__map *m, const gr_mesh_t *me, bool cd_given, double cd) {
  const gr_system_t *sys = L->sys;
  const gr_gear_t *g1 = &sys->gears[me->gear1], *g2 = &sys->gears[me->gear2];
  char kpath[GR__PATH_LEN], b1[64], b2[64];
  gr__path_key(kpath, m->path, "driven");
  const gr__ynode *at = gr__map_value(m, "driven");
  if (me->gear1 == me->gear2) {
    gr__report(&L->c, at, kpath, g2->name, "a gear cannot mesh with itself (driver is '%s' too)", g1->name);
    return;
  }
  if (!L->gear_ok[me->gear1] || !L->gear_ok[me->gear2])
    return;
  if (g1->shaft == g2->shaft) {
    gr__report(&L->c, at, kpath, g2->name,
               "is on shaft '%s', like the driver gear '%s'; a mesh joins gears on two different shafts",
               sys->shafts[g2->shaft].name, g1->name);
    return;
  }
  bool ok = true;
  if (!rel_equal(g1->normal_module, g2->normal_module, 1e-9)) {
    gr__report(&L->c, at, kpath, g2->name,
               "normal_module %s differs from the driver gear '%s' (%s); meshing gears need the same module",
               mm(g2->normal_module, b2, sizeof b2), g1->name, mm(g1->normal_module, b1, sizeof b1));
    ok = false;
  }
  if (!rel_equal(g1->normal_pressure_angle, g2->normal_pressure_angle, 1e-9)) {
    gr__report(&L->c, at, kpath, g2->name,
               "pressure_angle %.6g deg differs from the driver gear '%s' (%.6g deg); meshing gears need the "
               "same normal pressure angle",
               g2->normal_pressure_angle / DEG, g1->name, g1->normal_pressure_angle / DEG);
    ok = false;
  }
  if (!rel_equal(g1->helix_angle, g2->helix_angle, 1e-9)) {
    gr__report(&L->c, at, kpath, g2->name,
               "helix_angle %.6g deg differs from the driver gear '%s' (%.6g deg); gears on parallel shafts "
               "need the same helix angle",
               g2->helix_angle / DEG, g1->name, g1->helix_angle / DEG);
    ok = false;
  } else if (g1->hand != GR_HAND_SPUR && g1->hand == g2->hand) {
    gr__report(&L->c, at, kpath, g2->name,
               "has a %s-hand helix like the driver gear '%s'; gears on parallel shafts need opposite hands",
               hand_names[g2->hand], g1->name);
    ok = false;
  }
  if (!ok || !cd_given)
    return;
  if (fabs(cd - me->center_distance) > 1e-3 * me->center_distance) {
    char b3[64];
    gr__path_key(kpath, m->path, "center_distance");
    gr__report(
        &L->c, gr__map_value(m, "center_distance"), kpath, gr__map_text(m, "center_distance"),
        "must equal the sum of the pitch radii, %s ('%s' %s + '%s' %s), within 0.1 %% (no profile shift)",
        mm(me->center_distance, b3, sizeof b3), g1->name, mm(g1->pitch_radius, b1, sizeof b1), g2->name,
        mm(g2->pitch_radius, b2, sizeof b2));
  }
}

/* Opens a list of harmonics, at most GR_MAX_HARMONICS (the rest reported at the first one too many). */
static size_t open_harmonics(loader_t *L, const gr__ynode *node, const char *path) {
  size_t n = gr__list_open(&L->c, node, path, false);
  if (n > GR_MAX_HARMONICS) {
    char ipath[GR__PATH_LEN];
    gr__path_index(ipath, path, GR_MAX_HARMONICS);
    gr__report(&L->c, node->kids[GR_MAX_HARMONICS], ipath, NULL,
               "too many harmonics: at most %d are allowed (this list has %zu)", GR_MAX_HARMONICS, n);
    n = GR_MAX_HARMONICS;
  }
  return n;
}

/* A Fourier series' harmonics: a list whose item n (from 1) is {cos: a_n, sin: b_n}. */
static size_t parse_harmonics(loader_t *L, const gr__ynode *node, const char *path, const gr__keydef *defs,
                              size_t n_defs, double *cos_n, double *sin_n) {
  size_t n = open_harmonics(L, node, path);
  for (size_t i = 0; i < n; i++) {
    char ipath[GR__PATH_LEN];
    gr__path_index(ipath, path, i);
    gr__map hm;
    if (!gr__map_open(&hm, &L->c, node->kids[i], ipath, defs, n_defs))
      continue;
    gr__get_num(&hm, "cos", &cos_n[i]);
    gr__get_num(&hm, "sin", &sin_n[i]);
  }
  return n;
}

/* What a mesh says about k_m(t), c_m, backlash and transmission error. */
static void parse_mesh_dynamics(loader_t *L, gr__map *m, gr_mesh_t *me) {
  char kpath[GR__PATH_LEN];
  if (me->stiffness_model == GR_MESH_STIFFNESS_ISO6336) {
    static const char *const derived[] = {"stiffness", "stiffness_harmonics"};
    for (size_t k = 0; k < N_OF(derived); k++) {
      if (!gr__map_has(m, derived[k]))
        continue;
      gr__path_key(kpath, m->path, derived[k]);
      gr__report(
          &L->c, gr__map_key_node(m, derived[k]), kpath, NULL,
          "'%s' must not be given with stiffness_model: iso6336 (it is derived from the gear geometry)",
          derived[k]);
    }
  } else {
    gr__read_key(m, "stiffness");
    if (gr__map_got(m, "stiffness_model") != GR__GOT_BAD && !gr__map_has(m, "stiffness") &&
        !gr__map_suggested(m, "stiffness")) {
      gr__path_key(kpath, m->path, "stiffness");
      gr__report(&L->c, m->node, kpath, NULL,
                 "missing required key 'stiffness' (or give stiffness_model: iso6336 to derive it)");
    }
    gr__path_key(kpath, m->path, "stiffness_harmonics");
    me->n_harmonics =
        parse_harmonics(L, gr__map_value(m, "stiffness_harmonics"), kpath, stiffness_harmonic_keys,
                        N_OF(stiffness_harmonic_keys), me->stiffness_cos, me->stiffness_sin);
  }

  me->damping_given = gr__map_got(m, "damping") == GR__GOT_OK;
  if (gr__map_has(m, "damping") && gr__map_has(m, "damping_ratio")) {
    gr__path_key(kpath, m->path, "damping_ratio");
    gr__report(&L->c, gr__map_value(m, "damping_ratio"), kpath, gr__map_text(m, "damping_ratio"),
               "give damping or damping_ratio, not both (damping is %s)", gr__map_text(m, "damping"));
  }

  const gr__ynode *te = gr__map_value(m, "transmission_error");
  gr__map tm;
  gr__path_key(kpath, m->path, "transmission_error");
  if (te && gr__map_read(&tm, &L->c, te, kpath, te_keys, N_OF(te_keys), me)) {
    char hpath[GR__PATH_LEN];
    gr__path_key(hpath, kpath, "harmonics");
    me->n_te = parse_harmonics(L, gr__map_value(&tm, "harmonics"), hpath, te_harmonic_keys,
                               N_OF(te_harmonic_keys), me->te_cos, me->te_sin);
  }
}

static void parse_meshes(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  size_t n = gr__list_open(&L->c, node, path, false);
  if (!n || !(sys->meshes = alloc_items(L, n, sizeof *sys->meshes)))
    return;
  sys->n_meshes = n;
  if (!(L->mesh_ok = alloc_items(L, n, sizeof *L->mesh_ok)))
    return;
  for (size_t i = 0; i < n; i++) {
    gr_mesh_t *me = &sys->meshes[i];
    gr__map m;
    snprintf(me->name, sizeof me->name, "mesh%zu", i + 1);
    if (!read_item(L, &m, node, path, i, mesh_keys, N_OF(mesh_keys), me, &me->src))
      continue;
    check_unique(L, &m, path, sys->meshes, sizeof *me, i, &sys->meshes[0].src, sizeof *me);
    bool ok1 = resolve(L, &m, "driver", "gear", sys->gears, sys->n_gears, sizeof *sys->gears, &me->gear1) ==
               GR__GOT_OK;
    bool ok2 = resolve(L, &m, "driven", "gear", sys->gears, sys->n_gears, sizeof *sys->gears, &me->gear2) ==
               GR__GOT_OK;
    parse_mesh_dynamics(L, &m, me);
    double cd = 0.0;
    bool cd_given = gr__get_num(&m, "center_distance", &cd) == GR__GOT_OK;
    L->mesh_ok[i] = ok1 && ok2;
    if (ok1 && ok2) {
      me->center_distance = sys->gears[me->gear1].pitch_radius + sys->gears[me->gear2].pitch_radius;
      check_mesh_pair(L, &m, me, cd_given, cd);
    }
  }
}

static void parse_operating(loader_t *L, const gr__ynode *node, const char *path) {
  gr_operating_t *op = &L->study->operating;
  gr__map m;
  set_src(L, &op->src, node);
  if (!node || !gr__map_read(&m, &L->c, node, path, operating_keys, N_OF(operating_keys), op))
    return;
  L->speed_ok = gr__map_got(&m, "speed") == GR__GOT_OK;
  op->speed_min = op->speed_max = op->speed;
  const gr__ynode *range = gr__map_value(&m, "range");
  if (!range)
    return;
  char kpath[GR__PATH_LEN], ipath[GR__PATH_LEN], buf[256];
  gr__path_key(kpath, path, "range");
  if (range->kind != GR__Y_SEQ || range->n_kids != 2) {
    gr__report(&L->c, range, kpath, gr__show(range, buf, sizeof buf),
               "expected a list of two speeds, [minimum, maximum]");
    return;
  }
  double lo = 0.0, hi = 0.0;
  gr__path_index(ipath, kpath, 0);
  bool ok = gr__scalar_num(&L->c, range->kids[0], ipath, &range_item, &lo) == GR__GOT_OK;
  gr__path_index(ipath, kpath, 1);
  ok &= gr__scalar_num(&L->c, range->kids[1], ipath, &range_item, &hi) == GR__GOT_OK;
  if (!ok)
    return;
  if (!(lo < hi)) {
    gr__report(&L->c, range, kpath, gr__show(range, buf, sizeof buf),
               "the minimum (first) must be smaller than the maximum (second)");
    return;
  }
  op->speed_min = lo;
  op->speed_max = hi;
}

/* Exactly one of order and frequency in a harmonic's mapping. */
static void check_order_or_frequency(loader_t *L, gr__map *m) {
  const bool o = gr__map_has(m, "order"), f = gr__map_has(m, "frequency");
  if (o && f) {
    char kpath[GR__PATH_LEN];
    gr__path_key(kpath, m->path, "frequency");
    gr__report(&L->c, gr__map_value(m, "frequency"), kpath, gr__map_text(m, "frequency"),
               "give order or frequency, not both (order is %s)", gr__map_text(m, "order"));
  } else if (!o && !f)
    missing(
        L, m, "order",
        "a harmonic needs order (a multiple of the shaft's speed, e.g. 2) or frequency (fixed, e.g. 50 Hz)");
}

/* drive.harmonics[] / load.harmonics[]: torque ripple along the mean torque. */
static void parse_torque_harmonics(loader_t *L, const gr__ynode *node, const char *path, gr_torque_t *t) {
  size_t n = open_harmonics(L, node, path);
  for (size_t i = 0; i < n; i++) {
    gr_harmonic_t *h = &t->harmonics[i];
    gr__map hm;
    if (!read_item(L, &hm, node, path, i, torque_harmonic_keys, N_OF(torque_harmonic_keys), h, &h->src))
      continue;
    check_order_or_frequency(L, &hm);
  }
  t->n_harmonics = n;
}

static void parse_excitations(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  size_t n = gr__list_open(&L->c, node, path, false);
  if (!n || !(sys->excitations = alloc_items(L, n, sizeof *sys->excitations)))
    return;
  sys->n_excitations = n;
  for (size_t i = 0; i < n; i++) {
    gr_node_excitation_t *e = &sys->excitations[i];
    gr__map m;
    snprintf(e->name, sizeof e->name, "excitation%zu", i + 1);
    if (!read_item(L, &m, node, path, i, excitation_keys, N_OF(excitation_keys), e, &e->src))
      continue;
    e->harmonic.src = e->src;
    check_unique(L, &m, path, sys->excitations, sizeof *e, i, &sys->excitations[0].src, sizeof *e);
    /* Where: shaft and position, or a gear, or a disk (one of the three). */
    const bool by_gear = gr__map_has(&m, "gear"), by_disk = gr__map_has(&m, "disk");
    const bool by_shaft = gr__map_has(&m, "shaft") || gr__map_has(&m, "position");
    char kpath[GR__PATH_LEN];
    if ((int)by_gear + (int)by_disk + (int)by_shaft > 1) {
      const char *key = by_gear && by_disk ? "disk" : (by_gear ? "gear" : "disk");
      gr__path_key(kpath, m.path, key);
      gr__report(&L->c, gr__map_value(&m, key), kpath, gr__map_text(&m, key),
                 "give one place: shaft and position, or gear, or disk");
    } else if (by_gear) {
      size_t g = 0;
      if (resolve(L, &m, "gear", "gear", sys->gears, sys->n_gears, sizeof *sys->gears, &g) == GR__GOT_OK) {
        e->shaft = sys->gears[g].shaft;
        e->position = sys->gears[g].position;
      }
    } else if (by_disk) {
      size_t d = 0;
      if (resolve(L, &m, "disk", "disk", sys->disks, sys->n_disks, sizeof *sys->disks, &d) == GR__GOT_OK) {
        e->shaft = sys->disks[d].shaft;
        e->position = sys->disks[d].position;
      }
    } else {
      if (!gr__map_has(&m, "shaft"))
        missing(L, &m, "shaft", "an excitation acts at shaft and position, or at a gear or disk");
      else if (!gr__map_has(&m, "position"))
        missing(L, &m, "position", "the point on the shaft where the excitation acts");
      else
        parse_placement(L, &m, &e->shaft, &e->position);
    }
    int dir = 0;
    const bool dir_ok = gr__get_enum(&m, "direction", &dir) == GR__GOT_OK;
    e->direction = dir;
    if (dir_ok && gr__map_has(&m, "amplitude")) {
      gr__path_key(kpath, m.path, "amplitude");
      gr__scalar_num(&L->c, gr__map_value(&m, "amplitude"), kpath,
                     dir >= 3 ? &excitation_moment : &excitation_force, &e->harmonic.amplitude);
    }
    check_order_or_frequency(L, &m);
  }
}

static void parse_torque(loader_t *L, const gr__ynode *node, const char *path, bool is_drive,
                         size_t shaft_default, gr_torque_t *t) {
  gr_system_t *sys = L->sys;
  gr__map m;
  t->shaft = shaft_default;
  bool placed_default = true;
  set_src(L, &t->src, node);
  if (node && gr__map_read(&m, &L->c, node, path, is_drive ? drive_keys : load_keys,
                           is_drive ? N_OF(drive_keys) : N_OF(load_keys), t)) {
    gr__got sg = resolve(L, &m, "shaft", "shaft", sys->shafts, sys->n_shafts, sizeof *sys->shafts, &t->shaft);
    if (sg == GR__GOT_BAD)
      t->shaft = shaft_default;
    gr__got pg = gr__map_got(&m, "position");
    if (pg == GR__GOT_OK && sg != GR__GOT_BAD && sys->n_shafts > 0)
      check_position(L, &m, "position", t->shaft, &t->position);
    placed_default = pg == GR__GOT_NONE;
    t->given = gr__map_has(&m, "torque");
    if (is_drive && gr__map_has(&m, "power")) {
      double power = 0.0;
      bool pw = gr__get_num(&m, "power", &power) == GR__GOT_OK;
      char kpath[GR__PATH_LEN];
      if (t->given) {
        gr__path_key(kpath, path, "power");
        gr__report(&L->c, gr__map_value(&m, "power"), kpath, gr__map_text(&m, "power"),
                   "give torque or power, not both (torque is %s)", gr__map_text(&m, "torque"));
      } else if (pw && L->speed_ok) {
        t->torque = power / L->study->operating.speed;
        t->given = true;
      }
    }
    char hpath[GR__PATH_LEN];
    gr__path_key(hpath, path, "harmonics");
    parse_torque_harmonics(L, gr__map_value(&m, "harmonics"), hpath, t);
  }
  /* Drive defaults to the shaft start, load to the shaft end: input and output ends. */
  if (placed_default)
    t->position = (!is_drive && t->shaft < sys->n_shafts) ? gr_shaft_length(&sys->shafts[t->shaft]) : 0.0;
}

static void parse_model(loader_t *L, const gr__ynode *node, const char *path) {
  gr_model_options_t *o = &L->sys->options;
  gr__map m;
  if (!node || !gr__map_read(&m, &L->c, node, path, model_keys, N_OF(model_keys), o))
    return;
  double g = 9.81;
  if (gr__get_num(&m, "gravity", &g) == GR__GOT_OK)
    o->gravity[1] = -g;
}

static void parse_reduction(loader_t *L, gr__map *m, gr_solver_options_t *o) {
  char text[64], kpath[GR__PATH_LEN];
  if (gr__get_text(m, "reduction", text, sizeof text) != GR__GOT_OK)
    return;
  char *end = NULL;
  const long k = strtol(text, &end, 10);
  if (strcmp(text, "auto") == 0)
    o->reduction = GR_REDUCTION_AUTO;
  else if (strcmp(text, "none") == 0)
    o->reduction = GR_REDUCTION_NONE;
  else if (end != text && *end == '\0' && k >= 1 && k <= 100000)
    o->reduction = (int)k;
  else {
    gr__path_key(kpath, m->path, "reduction");
    gr__report(&L->c, gr__map_value(m, "reduction"), kpath, text,
               "expected auto, none or a number of modes >= 1");
  }
}

static void parse_solver(loader_t *L, const gr__ynode *node, const char *path) {
  gr_solver_options_t *o = &L->study->solver;
  gr__map m;
  if (!node || !gr__map_read(&m, &L->c, node, path, solver_keys, N_OF(solver_keys), o))
    return;
  parse_reduction(L, &m, o);
}

static void parse_simulate(loader_t *L, const gr__ynode *node, const char *path) {
  gr_simulate_options_t *o = &L->study->simulate;
  gr__map m;
  set_src(L, &o->src, node);
  if (node)
    gr__map_read(&m, &L->c, node, path, simulate_keys, N_OF(simulate_keys), o);
}

static void parse_render_size(loader_t *L, gr__map *m, gr_render_options_t *o) {
  const gr__ynode *v = gr__map_value(m, "size");
  if (!v)
    return;
  char kpath[GR__PATH_LEN], ipath[GR__PATH_LEN], buf[256];
  gr__path_key(kpath, m->path, "size");
  if (v->kind != GR__Y_SEQ || v->n_kids != 2) {
    gr__report(&L->c, v, kpath, gr__show(v, buf, sizeof buf),
               "expected a list of two whole numbers, [width, height] in pixels");
    return;
  }
  long wh[2] = {0, 0};
  bool ok = true;
  for (size_t k = 0; k < 2; k++) {
    gr__path_index(ipath, kpath, k);
    if (gr__scalar_int(&L->c, v->kids[k], ipath, &size_item, &wh[k]) != GR__GOT_OK)
      ok = false;
    else if (wh[k] % 2 != 0) {
      gr__report(&L->c, v->kids[k], ipath, v->kids[k]->text,
                 "must be even (the H.264 video's 4:2:0 colour planes are half the size)");
      ok = false;
    }
  }
  if (ok) {
    o->width = (int)wh[0];
    o->height = (int)wh[1];
  }
}

static void parse_exaggeration(loader_t *L, gr__map *m, gr_render_options_t *o) {
  char text[128], why[256], kpath[GR__PATH_LEN];
  if (gr__get_text(m, "exaggeration", text, sizeof text) != GR__GOT_OK)
    return;
  if (strcmp(text, "auto") == 0) {
    o->exaggeration = 0.0;
    return;
  }
  double v = 0.0;
  gr__path_key(kpath, m->path, "exaggeration");
  if (gr_units_parse(text, GR_Q_DIMENSIONLESS, &v, why, sizeof why) != GR_OK)
    gr__report(&L->c, gr__map_value(m, "exaggeration"), kpath, text,
               "expected auto or a bare number > 0 (%s)", why);
  else if (!(v > 0.0))
    gr__report(&L->c, gr__map_value(m, "exaggeration"), kpath, text, "must be > 0 (or auto)");
  else
    o->exaggeration = v;
}

static void parse_render(loader_t *L, const gr__ynode *node, const char *path) {
  gr_render_options_t *o = &L->study->render;
  gr__map m;
  set_src(L, &o->src, node);
  if (!node || !gr__map_read(&m, &L->c, node, path, render_keys, N_OF(render_keys), o))
    return;
  parse_render_size(L, &m, o);
  parse_exaggeration(L, &m, o);
}

static void parse_budget(loader_t *L, const gr__ynode *node, const char *path) {
  gr_budget_t *b = &L->study->budget;
  gr__map m;
  if (node)
    gr__map_read(&m, &L->c, node, path, budget_keys, N_OF(budget_keys), b);
}

static void parse_reference(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  gr__map m;
  if (!node || !gr__map_open(&m, &L->c, node, path, reference_keys, N_OF(reference_keys)))
    return;
  const gr__ynode *ks = gr__map_value(&m, "shaft_stiffness");
  char kpath[GR__PATH_LEN], buf[256];
  gr__path_key(kpath, path, "shaft_stiffness");
  if (!ks || gr__ynode_is_null(ks))
    return;
  if (ks->kind != GR__Y_MAP) {
    gr__report(&L->c, ks, kpath, gr__show(ks, buf, sizeof buf),
               "expected a mapping of shaft name to stiffness ('driver: 2.61e7 N/m')");
    return;
  }
  for (size_t i = 0; i + 1 < ks->n_kids; i += 2) {
    const gr__ynode *k = ks->kids[i], *v = ks->kids[i + 1];
    if (k->kind != GR__Y_SCALAR) {
      gr__report(&L->c, k, kpath, NULL, "keys must be shaft names");
      continue;
    }
    char epath[GR__PATH_LEN];
    gr__path_key(epath, kpath, k->text);
    bool dup = false;
    for (size_t j = 0; j < i && !dup; j += 2)
      if (ks->kids[j]->kind == GR__Y_SCALAR && strcmp(ks->kids[j]->text, k->text) == 0) {
        gr__report(&L->c, k, epath, NULL, "duplicate key '%s' (first given at line %d)", k->text,
                   ks->kids[j]->line);
        dup = true;
      }
    if (dup)
      continue;
    size_t idx = sys->n_shafts;
    for (size_t s = 0; s < sys->n_shafts; s++)
      if (strcmp(sys->shafts[s].name, k->text) == 0)
        idx = s;
    double val = NAN;
    if (gr__scalar_num(&L->c, v, epath, &reference_stiffness, &val) != GR__GOT_OK)
      continue;
    if (idx == sys->n_shafts) {
      char known[512];
      size_t o = 0;
      known[0] = '\0';
      for (size_t s = 0; s < sys->n_shafts && o < sizeof known; s++)
        o += (size_t)snprintf(known + o, sizeof known - o, "%s%s", s ? ", " : "", sys->shafts[s].name);
      gr__report(&L->c, k, epath, NULL, "unknown shaft '%s' (known: %s)", k->text, known);
    } else if (idx >= N_OF(sys->reference_shaft_stiffness)) {
      gr__report(&L->c, k, epath, NULL, "reference values are kept for the first %zu shafts only",
                 N_OF(sys->reference_shaft_stiffness));
    } else {
      sys->reference_shaft_stiffness[idx] = val;
    }
  }
}

/* The study name defaults to the file's base name without .yaml / .yml, made a valid name. */
static void default_name(const char *file, char *out, size_t len) {
  const char *base = strrchr(file, '/');
  base = base ? base + 1 : file;
  size_t n = strlen(base);
  if (n > 5 && strcmp(base + n - 5, ".yaml") == 0)
    n -= 5;
  else if (n > 4 && strcmp(base + n - 4, ".yml") == 0)
    n -= 4;
  if (n >= len)
    n = len - 1;
  for (size_t i = 0; i < n; i++) {
    char c = base[i];
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
              c == '-' || (c == '.' && i > 0);
    out[i] = ok ? c : '_';
  }
  out[n] = '\0';
  if (n == 0)
    snprintf(out, len, "study");
}

static void parse_study(loader_t *L, const gr__ynode *node, const char *path) {
  gr_system_t *sys = L->sys;
  default_name(L->c.file, sys->name, sizeof sys->name);
  gr__map m;
  if (node)
    gr__map_read(&m, &L->c, node, path, study_keys, N_OF(study_keys), sys);
}

static void parse_modes_section(loader_t *L, const gr__ynode *node, const char *path, gr_analyses_t *a) {
  gr__map m;
  if (!node || !gr__map_read(&m, &L->c, node, path, modes_keys, N_OF(modes_keys), a))
    return;
  a->modes = true;
  const gr__ynode *v = gr__map_value(&m, "videos");
  char kpath[GR__PATH_LEN], ipath[GR__PATH_LEN], buf[256];
  gr__path_key(kpath, path, "videos");
  const size_t count = gr__list_open(&L->c, v, kpath, false);
  if (count > GR_MAX_MODE_VIDEOS) {
    gr__report(&L->c, v, kpath, gr__show(v, buf, sizeof buf), "at most %d mode videos", GR_MAX_MODE_VIDEOS);
    return;
  }
  for (size_t i = 0; i < count; i++) {
    gr__path_index(ipath, kpath, i);
    long k = 0;
    if (gr__scalar_int(&L->c, v->kids[i], ipath, &video_item, &k) == GR__GOT_OK)
      a->mode_videos[a->n_mode_videos++] = (int)k;
  }
}

static void parse_campbell_section(loader_t *L, const gr__ynode *node, const char *path, gr_analyses_t *a) {
  gr__map m;
  if (!node || !gr__map_read(&m, &L->c, node, path, campbell_keys, N_OF(campbell_keys), a))
    return;
  a->campbell = true;
  if (a->campbell_to > 0 && !(a->campbell_to > a->campbell_from)) {
    char kpath[GR__PATH_LEN];
    gr__path_key(kpath, path, "to");
    gr__report(&L->c, gr__map_value(&m, "to"), kpath, gr__map_text(&m, "to"), "must be above 'from' (%s)",
               gr__map_text(&m, "from"));
    return;
  }
  /* Each speed is an eigenvalue solve and a row of every track: a step in the wrong unit would run
   * out of memory only after the modes. The runner widens the diagram to the margins of the critical
   * speeds (at most twice the range top, an order margin being < 100 %), so the count is bounded on
   * that wider span. */
  const gr_operating_t *op = &L->study->operating;
  const double top_req = a->campbell_to > 0 ? a->campbell_to : 1.2 * op->speed_max;
  const double step = a->campbell_step > 0 ? a->campbell_step : (top_req - a->campbell_from) / 99.0;
  const double top = fmax(fmax(top_req, 2.0 * op->speed_max), fmax(a->modes_speed, op->speed));
  const double count = step > 0 ? floor(top / step) + 2 : 0;
  if (a->campbell_step > 0 && count > GR_MAX_CAMPBELL_SPEEDS) {
    char kpath[GR__PATH_LEN];
    gr__path_key(kpath, path, "step");
    gr__report(&L->c, gr__map_value(&m, "step"), kpath, gr__map_text(&m, "step"),
               "gives about %.3g speeds over 0 to %.0f rpm (the diagram spans the margins of the critical "
               "speeds); at most %d speeds, so a step of at least %.3g rpm",
               count, top * 60 / (2 * PI), GR_MAX_CAMPBELL_SPEEDS,
               top / (GR_MAX_CAMPBELL_SPEEDS - 2) * 60 / (2 * PI));
  }
}

/* The DOF suffixes a response probe may name (GEAR.x ...), as gr_probe_lookup reads them. */
static const char *const response_dofs[] = {"x", "y", "z", "rx", "ry", "rz"};

/* Whether `name` is GEAR.DOF with GEAR a gear of the study. */
static bool response_probe_ok(const gr_system_t *sys, const char *name) {
  const char *dot = strrchr(name, '.');
  if (!dot)
    return false;
  bool dof = false;
  for (size_t k = 0; k < N_OF(response_dofs); ++k)
    dof = dof || strcmp(dot + 1, response_dofs[k]) == 0;
  for (size_t g = 0; dof && g < sys->n_gears; ++g)
    if (strlen(sys->gears[g].name) == (size_t)(dot - name) && !strncmp(sys->gears[g].name, name, dot - name))
      return true;
  return false;
}

/* ISO 21940-11 balance grades G (mm/s) a test unbalance may name. */
static const double balance_grades[] = {0.4, 1, 2.5, 6.3, 16, 40};
#define BALANCE_GRADES_ALLOWED                                                                               \
  "G0.4, G1, G2.5, G6.3, G16 or G40 (ISO 21940-11), or a speed in mm/s (e.g. 2.5 mm/s)"

bool gr_config_balance_grade(const char *text, double *g, char *why, size_t why_len) {
  const char *t = text;
  while (isspace((unsigned char)*t))
    ++t;
  if (*t == 'G' || *t == 'g') {
    char *end = NULL;
    const double v = strtod(t + 1, &end);
    while (end && isspace((unsigned char)*end))
      ++end;
    if (end == t + 1 || !end || *end) {
      snprintf(why, why_len, "not a balance grade: allowed %s", BALANCE_GRADES_ALLOWED);
      return false;
    }
    for (size_t k = 0; k < N_OF(balance_grades); ++k)
      if (fabs(v - balance_grades[k]) < 1e-9 * balance_grades[k]) {
        *g = v * 1e-3;
        return true;
      }
    snprintf(why, why_len, "not one of the balance grades: allowed %s", BALANCE_GRADES_ALLOWED);
    return false;
  }
  char *end = NULL;
  const double v = strtod(t, &end);
  while (end && isspace((unsigned char)*end))
    ++end;
  if (end == t || !end || strcmp(end, "mm/s") != 0) {
    snprintf(why, why_len, "not a balance grade: allowed %s", BALANCE_GRADES_ALLOWED);
    return false;
  }
  if (!(v > 0) || !(v <= 4000)) {
    snprintf(why, why_len, "a balance grade must be > 0 and <= 4000 mm/s (G4000): allowed %s",
             BALANCE_GRADES_ALLOWED);
    return false;
  }
  *g = v * 1e-3;
  return true;
}

/* analyses.response.unbalance: {grade: G} or {GEAR: E, ...} (docs/study-format.md). */
static void parse_response_unbalance(loader_t *L, const gr__ynode *node, const char *path, gr_analyses_t *a) {
  const gr_system_t *sys = L->sys;
  char kpath[GR__PATH_LEN], buf[256], why[256], gears[192];
  if (!node)
    return;
  if (node->kind != GR__Y_MAP) {
    gr__report(&L->c, node, path, gr__show(node, buf, sizeof buf),
               "expected a mapping: allowed {grade: G2.5} (ISO 21940-11) or eccentricities of gears, e.g. "
               "{%s: 3 um}",
               sys->n_gears ? sys->gears[0].name : "pinion");
    return;
  }
  set_src(L, &a->response_unbalance_src, node);
  if (node->n_kids == 0) {
    gr__report(&L->c, node, path, "{}",
               "empty: allowed {grade: G2.5} (ISO 21940-11) or eccentricities of gears, e.g. {%s: 3 um}",
               sys->n_gears ? sys->gears[0].name : "pinion");
    return;
  }
  size_t used = 0;
  gears[0] = '\0';
  for (size_t g = 0; g < sys->n_gears && used + 1 < sizeof gears; ++g)
    used += (size_t)snprintf(gears + used, sizeof gears - used, "%s%s", g ? ", " : "", sys->gears[g].name);
  const gr__ynode *grade = NULL;
  for (size_t i = 0; i + 1 < node->n_kids; i += 2)
    if (node->kids[i]->kind == GR__Y_SCALAR && !strcmp(node->kids[i]->text, "grade"))
      grade = node->kids[i + 1];
  if (grade) {
    gr__path_key(kpath, path, "grade");
    if (node->n_kids > 2) {
      gr__report(&L->c, node, path, gr__show(node, buf, sizeof buf),
                 "grade and per-gear eccentricities exclude each other: allowed {grade: G2.5} or "
                 "{GEAR: ECCENTRICITY, ...}");
      return;
    }
    if (grade->kind != GR__Y_SCALAR || gr__ynode_is_null(grade) ||
        !gr_config_balance_grade(grade->text, &a->response_grade, why, sizeof why)) {
      if (grade->kind != GR__Y_SCALAR || gr__ynode_is_null(grade))
        snprintf(why, sizeof why, "not a balance grade: allowed %s", BALANCE_GRADES_ALLOWED);
      gr__report(&L->c, grade, kpath, gr__show(grade, buf, sizeof buf), "%s", why);
      return;
    }
    snprintf(a->response_grade_text, sizeof a->response_grade_text, "%s", grade->text);
    a->response_unbalance = GR_RESPONSE_UNBALANCE_GRADE;
    return;
  }
  bool ok = true, any = false;
  for (size_t i = 0; i + 1 < node->n_kids; i += 2) {
    const gr__ynode *k = node->kids[i], *v = node->kids[i + 1];
    if (k->kind != GR__Y_SCALAR) {
      gr__report(&L->c, k, path, gr__show(k, buf, sizeof buf), "a key must be a gear's name");
      ok = false;
      continue;
    }
    gr__path_key(kpath, path, k->text);
    bool dup = false;
    for (size_t j = 0; j < a->n_response_gears; ++j)
      dup = dup || !strcmp(a->response_gear[j], k->text);
    if (dup) {
      gr__report(&L->c, k, kpath, k->text, "given twice");
      ok = false;
      continue;
    }
    size_t g = 0;
    while (g < sys->n_gears && strcmp(sys->gears[g].name, k->text))
      ++g;
    if (g == sys->n_gears) {
      gr__report(&L->c, k, kpath, k->text, "not a gear of the study: allowed grade or a gear (%s)", gears);
      ok = false;
      continue;
    }
    if (a->n_response_gears >= GR_MAX_RESPONSE_UNBALANCE) {
      gr__report(&L->c, k, kpath, k->text, "at most %d gears", GR_MAX_RESPONSE_UNBALANCE);
      ok = false;
      continue;
    }
    double e = 0;
    if (gr__scalar_num(&L->c, v, kpath, &test_eccentricity_item, &e) != GR__GOT_OK) {
      ok = false;
      continue;
    }
    any = any || e > 0;
    snprintf(a->response_gear[a->n_response_gears], sizeof a->response_gear[0], "%s", k->text);
    a->response_eccentricity[a->n_response_gears++] = e;
  }
  if (ok && !any) {
    gr__report(&L->c, node, path, gr__show(node, buf, sizeof buf),
               "every eccentricity is 0: a test unbalance needs one > 0 (e.g. %s: 3 um) or a grade "
               "({grade: G2.5})",
               sys->n_gears ? sys->gears[0].name : "pinion");
    ok = false;
  }
  if (ok)
    a->response_unbalance = GR_RESPONSE_UNBALANCE_GEARS;
}

static void parse_response_section(loader_t *L, const gr__ynode *node, const char *path, gr_analyses_t *a) {
  gr__map m;
  set_src(L, &a->response_src, node);
  if (!node || !gr__map_read(&m, &L->c, node, path, response_keys, N_OF(response_keys), a))
    return;
  a->response = true;
  char kpath[GR__PATH_LEN], ipath[GR__PATH_LEN], buf[256];
  const gr_operating_t *op = &L->study->operating;
  const double to = a->response_to > 0 ? a->response_to : 1.2 * op->speed_max;
  if (!(to > a->response_from)) {
    if (a->response_to > 0) {
      gr__path_key(kpath, path, "to");
      gr__report(&L->c, gr__map_value(&m, "to"), kpath, gr__map_text(&m, "to"), "must be above 'from' (%s)",
                 gr__map_text(&m, "from"));
    } else {
      gr__path_key(kpath, path, "from");
      gr__report(&L->c, gr__map_value(&m, "from"), kpath, gr__map_text(&m, "from"),
                 "must be below 'to' (not given: 1.2 x the operating range's top, %.0f rpm)",
                 to * 60 / (2 * PI));
    }
    return;
  }
  if (a->response_step > 0 && (to - a->response_from) / a->response_step + 1 > GR_MAX_RESPONSE_SPEEDS) {
    gr__path_key(kpath, path, "step");
    gr__report(&L->c, gr__map_value(&m, "step"), kpath, gr__map_text(&m, "step"),
               "gives %.3g speeds; at most %d speeds, so a step of at least %.3g rpm",
               floor((to - a->response_from) / a->response_step) + 1, GR_MAX_RESPONSE_SPEEDS,
               (to - a->response_from) / (GR_MAX_RESPONSE_SPEEDS - 1) * 60 / (2 * PI));
  }
  const gr_system_t *sys = L->sys;
  const gr__ynode *probes = gr__map_value(&m, "probes");
  gr__path_key(kpath, path, "probes");
  size_t n = gr__list_open(&L->c, probes, kpath, false);
  if (n > GR_MAX_RESPONSE_PROBES) {
    gr__report(&L->c, probes, kpath, gr__show(probes, buf, sizeof buf), "%zu probes; at most %d", n,
               GR_MAX_RESPONSE_PROBES);
    n = 0;
  }
  for (size_t i = 0; i < n; ++i) {
    const gr__ynode *p = probes->kids[i];
    gr__path_index(ipath, kpath, i);
    if (p->kind != GR__Y_SCALAR || gr__ynode_is_null(p) || strlen(p->text) >= sizeof a->response_probes[0] ||
        !response_probe_ok(sys, p->text)) {
      gr__report(&L->c, p, ipath, gr__show(p, buf, sizeof buf),
                 "not a DOF of a gear: allowed GEAR.x, GEAR.y, GEAR.z, GEAR.rx, GEAR.ry or GEAR.rz with GEAR "
                 "a gear of the study (e.g. %s.x)",
                 sys->n_gears ? sys->gears[0].name : "pinion");
      continue;
    }
    snprintf(a->response_probes[a->n_response_probes], sizeof a->response_probes[0], "%s", p->text);
    set_src(L, &a->response_probe_src[a->n_response_probes++], p);
  }
  const gr__ynode *unbalance = gr__map_value(&m, "unbalance");
  if (unbalance) {
    gr__path_key(kpath, path, "unbalance");
    parse_response_unbalance(L, unbalance, kpath, a);
    return;
  }
  /* Without an unbalance the response is zero everywhere: a study asking for it has forgotten one. */
  bool unbalanced = false;
  for (size_t g = 0; g < sys->n_gears; ++g)
    unbalanced = unbalanced || sys->gears[g].eccentricity > 0;
  if (!unbalanced && sys->n_gears)
    gr__report(&L->c, node, path, NULL,
               "the unbalance response needs an unbalance, and no gear has one: give the analysis a test "
               "unbalance, analyses.response.unbalance: {grade: G2.5} (ISO 21940-11; the time responses "
               "keep none), or set gears.%s.eccentricity (e.g. 20 um; it also enters every time response)",
               sys->gears[0].name);
}

static void check_frf_dof(loader_t *L, gr__map *m, const char *path, const char *key, const char *value) {
  if (!gr__map_has(m, key) || response_probe_ok(L->sys, value))
    return;
  char kpath[GR__PATH_LEN];
  gr__path_key(kpath, path, key);
  gr__report(&L->c, gr__map_value(m, key), kpath, value,
             "not a DOF of a gear: allowed GEAR.x, GEAR.y, GEAR.z (a force) or GEAR.rx, GEAR.ry, GEAR.rz (a "
             "moment) with GEAR a gear of the study (e.g. %s.x)",
             L->sys->n_gears ? L->sys->gears[0].name : "pinion");
}

/* analyses.frf: a frequency response function, as `gearrotor frf` computes it. */
static void parse_frf_section(loader_t *L, const gr__ynode *node, const char *path, gr_analyses_t *a) {
  gr__map m;
  set_src(L, &a->frf_src, node);
  if (!node || !gr__map_read(&m, &L->c, node, path, frf_keys, N_OF(frf_keys), a))
    return;
  a->frf = true;
  check_frf_dof(L, &m, path, "in", a->frf_in);
  check_frf_dof(L, &m, path, "out", a->frf_out);
  char kpath[GR__PATH_LEN];
  if (!a->frf_linear && gr__map_got(&m, "from") == GR__GOT_OK && !(a->frf_from > 0)) {
    gr__path_key(kpath, path, "from");
    gr__report(
        &L->c, gr__map_value(&m, "from"), kpath, gr__map_text(&m, "from"),
        "a log grid starts above 0 Hz (a model with a rigid-body mode has no response at 0 Hz): give a "
        "frequency > 0, or grid: linear");
  } else if (a->frf_to > 0 && !(a->frf_to > a->frf_from)) {
    gr__path_key(kpath, path, "to");
    gr__report(&L->c, gr__map_value(&m, "to"), kpath, gr__map_text(&m, "to"), "must be above 'from' (%s)",
               gr__map_text(&m, "from"));
  }
}

/* analyses.ucs: the undamped critical-speed map, as `gearrotor ucs` computes it. */
static void parse_ucs_section(loader_t *L, const gr__ynode *node, const char *path, gr_analyses_t *a) {
  gr__map m;
  set_src(L, &a->ucs_src, node);
  if (!node || !gr__map_read(&m, &L->c, node, path, ucs_keys, N_OF(ucs_keys), a))
    return;
  a->ucs = true;
  char kpath[GR__PATH_LEN];
  if (a->ucs_from > 0 && a->ucs_to > 0 && !(a->ucs_to > a->ucs_from)) {
    gr__path_key(kpath, path, "to");
    gr__report(&L->c, gr__map_value(&m, "to"), kpath, gr__map_text(&m, "to"), "must be above 'from' (%s)",
               gr__map_text(&m, "from"));
  }
  /* Without a bearing stiffness there is nothing to vary (and no default range). */
  bool stiff = false;
  for (size_t b = 0; b < L->sys->n_bearings; ++b)
    stiff = stiff || L->sys->bearings[b].kxx > 0 || L->sys->bearings[b].kyy > 0;
  if (!stiff)
    gr__report(&L->c, node, path, NULL,
               "the critical-speed map varies the bearings' radial stiffness, and no bearing has one "
               "(give a bearing 'stiffness', or remove analyses.ucs)");
}

/* ---- study key paths (swept parameters) ------------------------------------------------------- */

static const gr__ynode *tree_get(const gr__ynode *map, const char *key, size_t len) {
  for (size_t i = 0; i + 1 < map->n_kids; i += 2) {
    const gr__ynode *k = map->kids[i];
    if (k->kind == GR__Y_SCALAR && strlen(k->text) == len && strncmp(k->text, key, len) == 0)
      return map->kids[i + 1];
  }
  return NULL;
}

/* The list item a path segment selects, as an override selects it (override.c): the item whose name
 * is the longest match, else a 0-based index; *used is the length of the path it took. */
static const gr__ynode *tree_item(const gr__ynode *seq, const char *p, size_t *used) {
  const gr__ynode *best = NULL;
  size_t best_len = 0;
  for (size_t i = 0; i < seq->n_kids; ++i) {
    const gr__ynode *item = seq->kids[i];
    const gr__ynode *name = item->kind == GR__Y_MAP ? tree_get(item, "name", 4) : NULL;
    if (!name || name->kind != GR__Y_SCALAR)
      continue;
    const size_t n = strlen(name->text);
    if (n > best_len && strncmp(p, name->text, n) == 0 && (p[n] == '.' || p[n] == '\0')) {
      best = item;
      best_len = n;
    }
  }
  if (best) {
    *used = best_len;
    return best;
  }
  size_t seg = strcspn(p, "."), index = 0;
  if (seg == 0 || seg > 9 || strspn(p, "0123456789") < seg)
    return NULL;
  for (size_t i = 0; i < seg; ++i)
    index = 10 * index + (size_t)(p[i] - '0');
  *used = seg;
  return index < seq->n_kids ? seq->kids[index] : NULL;
}

/* What a mapping or list holds, for "(has: ...)". */
static void tree_choices(const gr__ynode *node, char *buf, size_t len) {
  size_t o = 0;
  buf[0] = '\0';
  for (size_t i = 0; i < node->n_kids && o + 1 < len; ++i) {
    char index[24];
    const char *label = NULL;
    if (node->kind == GR__Y_MAP) {
      if (i % 2)
        continue;
      label = node->kids[i]->text;
    } else {
      const gr__ynode *name = node->kids[i]->kind == GR__Y_MAP ? tree_get(node->kids[i], "name", 4) : NULL;
      snprintf(index, sizeof index, "%zu", i);
      label = name && name->kind == GR__Y_SCALAR ? name->text : index;
    }
    o += (size_t)snprintf(buf + o, len - o, "%s%s", o ? ", " : "", label ? label : "?");
  }
}

/* The key definition a study key path names, resolved over the file as an override resolves it, so
 * that a swept parameter is checked at load and not only when the first point applies it. A key the
 * file leaves out is fine when its mapping's table has it (the sweep adds it). Only numeric keys can
 * be swept. On failure writes why (with the keys or items there are). */
static const gr__keydef *key_def(const loader_t *L, const char *key, char *why, size_t len) {
  const gr__ynode *node = L->root;
  const char *p = key;
  char choices[512], where[GR__PATH_LEN] = "at the top level";
  while (node) {
    if (p != key)
      snprintf(where, sizeof where, "in %.*s", (int)(p - key - 1), key);
    size_t seg = strcspn(p, ".");
    if (seg == 0) {
      snprintf(why, len, "empty segment in the key path");
      return NULL;
    }
    if (node->kind == GR__Y_MAP) {
      const gr__ynode *next = tree_get(node, p, seg);
      if (p[seg] == '\0') {
        const gr__opened *o = gr__ctx_opened(&L->c, node);
        if (!o) {
          snprintf(why, len, "'%s' is not in a section of the study schema", p);
          return NULL;
        }
        const gr__keydef *def = NULL;
        const char *near = NULL;
        size_t best = (size_t)-1, a = 0;
        char allowed[768];
        allowed[0] = '\0';
        for (size_t d = 0; d < o->n_defs; ++d) {
          if (!strcmp(o->defs[d].key, p))
            def = &o->defs[d];
          const size_t dist = gr_edit_distance(p, o->defs[d].key);
          if (dist < best) {
            best = dist;
            near = o->defs[d].key;
          }
          if (o->defs[d].kind == GR__K_NUM || o->defs[d].kind == GR__K_INT)
            a += (size_t)snprintf(allowed + a, a < sizeof allowed ? sizeof allowed - a : 0, "%s%s",
                                  a ? ", " : "", o->defs[d].key);
        }
        if (!allowed[0])
          tree_choices(node, allowed, sizeof allowed);
        if (!def) {
          char hint[128] = "";
          if (near && (best <= 2 || best * 3 <= strlen(p)))
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
          snprintf(why, len, "no key '%s' %s%s (%s: %s)", p, where, hint,
                   o->defs == top_keys ? "the sections are" : "its numeric keys are", allowed);
          return NULL;
        }
        if (def->kind != GR__K_NUM && def->kind != GR__K_INT) {
          snprintf(why, len, "'%s' %s is not a number, so it cannot be swept (the numeric keys there: %s)", p,
                   where, allowed);
          return NULL;
        }
        if (next && next->kind != GR__Y_SCALAR) {
          snprintf(why, len, "'%s' holds a %s, not one value", p,
                   next->kind == GR__Y_SEQ ? "list" : "mapping");
          return NULL;
        }
        return def;
      }
      if (!next) {
        tree_choices(node, choices, sizeof choices);
        snprintf(why, len, "no key '%.*s' %s (the study has: %s)", (int)seg, p, where, choices);
        return NULL;
      }
      node = next;
    } else if (node->kind == GR__Y_SEQ) {
      size_t used = 0;
      const gr__ynode *item = tree_item(node, p, &used);
      if (!item) {
        tree_choices(node, choices, sizeof choices);
        snprintf(why, len, "no list item named '%.*s' %s (items: %s; or a 0-based index)", (int)seg, p, where,
                 choices);
        return NULL;
      }
      if (p[used] == '\0') {
        snprintf(why, len, "'%s' names a list item, not a key that holds one number", p);
        return NULL;
      }
      seg = used;
      node = item;
    } else {
      snprintf(why, len, "'%.*s' is inside a value, not a mapping", (int)seg, p);
      return NULL;
    }
    p += seg + 1;
  }
  snprintf(why, len, "the study is empty");
  return NULL;
}

/* The unit text written after a number ("um" of "20 um"), as the sweep reads it back. */
static const char *unit_of(const char *text) {
  char *end = NULL;
  strtod(text, &end);
  while (end && *end == ' ')
    ++end;
  return end ? end : "";
}

/* One value of a sweep over a study key: converted and bounded by the key's own definition (so that
 * "-5 um" for a backlash fails at the sweep's line, not at its first point) and written in the unit
 * of the sweep's first value, since the sweep computes its points in that unit. */
static bool check_key_value(loader_t *L, const gr__ynode *v, const char *path, const gr__keydef *def,
                            const char *unit, const char *first_key) {
  char buf[256];
  if (!v || v->kind != GR__Y_SCALAR) {
    gr__report(&L->c, v, path, v ? gr__show(v, buf, sizeof buf) : NULL, "expected one value with its unit");
    return false;
  }
  if (def->kind == GR__K_INT) {
    long k = 0;
    if (gr__scalar_int(&L->c, v, path, def, &k) != GR__GOT_OK)
      return false;
  } else {
    double x = 0;
    if (gr__scalar_num(&L->c, v, path, def, &x) != GR__GOT_OK)
      return false;
  }
  if (strcmp(unit_of(v->text), unit) != 0) {
    gr__report(&L->c, v, path, v->text, "write every value of the sweep in one unit (%s is in '%s')",
               first_key, unit);
    return false;
  }
  return true;
}

/* A sweep over a study key: every key it names exists and holds a number, every value passes that
 * key's schema, a range has from <= to and a positive step in the same unit, a whole-number key moves
 * in whole steps, a list increases, and the points are not beyond counting. */
static void check_key_sweep(loader_t *L, gr__map *m, const char *path, const gr_sweep_spec_t *sw) {
  char kpath[GR__PATH_LEN], why[1024], keys[sizeof sw->param];
  gr__path_key(kpath, path, "param");
  const gr__ynode *at = gr__map_value(m, "param");
  const gr__keydef *def = NULL;
  snprintf(keys, sizeof keys, "%s", sw->param);
  for (char *k = keys, *next; k && *k; k = next) {
    next = strchr(k, ',');
    if (next)
      *next++ = '\0';
    while (*k == ' ')
      ++k;
    size_t n = strlen(k);
    while (n && k[n - 1] == ' ')
      k[--n] = '\0';
    const gr__keydef *d = key_def(L, k, why, sizeof why);
    if (!d) {
      gr__report(&L->c, at, kpath, sw->param, "not a study key that holds a number: %s", why);
      return;
    }
    if (def && (d->kind != def->kind || d->q != def->q)) {
      gr__report(&L->c, at, kpath, sw->param,
                 "the keys of one sweep take the same value, so they must be the same quantity ('%s' is %s)",
                 k, d->kind == GR__K_INT ? "a whole number" : gr__quantity_article(d->q));
      return;
    }
    if (!def)
      def = d;
  }
  if (!def)
    return;
  const bool whole = def->kind == GR__K_INT;
  if (sw->n_values) {
    const gr__ynode *values = gr__map_value(m, "values");
    char vpath[GR__PATH_LEN], ipath[GR__PATH_LEN];
    gr__path_key(vpath, path, "values");
    const char *unit = unit_of(sw->values_text[0]);
    for (size_t i = 0; i < sw->n_values; ++i) {
      gr__path_index(ipath, vpath, i);
      if (!check_key_value(L, values->kids[i], ipath, def, unit, "values[0]"))
        return;
      if (i > 0 && !(strtod(sw->values_text[i], NULL) > strtod(sw->values_text[i - 1], NULL))) {
        gr__report(&L->c, values->kids[i], ipath, sw->values_text[i],
                   "the values must increase (the one before is %s)", sw->values_text[i - 1]);
        return;
      }
    }
    return;
  }
  static const char *const names[3] = {"from", "to", "step"};
  const char *unit = unit_of(sw->from_text);
  /* The step is a difference of values: the key's quantity, > 0, not the key's own bounds. */
  const gr__keydef step_def = {
      .key = "step",
      .kind = def->kind,
      .q = def->q,
      .flags = whole ? GR__LO_GE : GR__LO_GT,
      .lo = whole ? 1 : 0,
      .rule = whole ? "the key is a whole number, so the step must be a whole number >= 1" : "must be > 0"};
  for (int k = 0; k < 3; ++k) {
    char vpath[GR__PATH_LEN];
    gr__path_key(vpath, path, names[k]);
    if (!check_key_value(L, gr__map_value(m, names[k]), vpath, k == 2 ? &step_def : def, unit, "from"))
      return;
  }
  const double from = strtod(sw->from_text, NULL), to = strtod(sw->to_text, NULL),
               step = strtod(sw->step_text, NULL);
  if (!(to >= from)) {
    gr__path_key(kpath, path, "to");
    gr__report(&L->c, gr__map_value(m, "to"), kpath, sw->to_text, "must be >= 'from' (%s)", sw->from_text);
    return;
  }
  if ((to - from) / step + 1 > GR_MAX_SWEEP_POINTS) {
    gr__path_key(kpath, path, "step");
    gr__report(&L->c, gr__map_value(m, "step"), kpath, sw->step_text,
               "gives %.3g points from %s to %s; at most %d points in a sweep", floor((to - from) / step) + 1,
               sw->from_text, sw->to_text, GR_MAX_SWEEP_POINTS);
  }
}

/* A speed sweep's from/to/step are speeds, checked here; another key's range is text that the key's
 * own schema converts at each point of the sweep. */
static bool parse_sweep_body(loader_t *L, const gr__ynode *node, const char *path, gr_sweep_spec_t *sw,
                             const gr__keydef *table, size_t n_table, gr__map *mp) {
  gr__map m;
  set_src(L, &sw->src, node);
  if (!gr__map_read(&m, &L->c, node, path, table, n_table, sw))
    return false;
  *mp = m;
  const bool speed = !strcmp(sw->param, "speed") || !strcmp(sw->param, "operating.speed");
  const bool range = gr__map_has(&m, "from") || gr__map_has(&m, "to") || gr__map_has(&m, "step");
  const gr__ynode *values = gr__map_value(&m, "values");
  if (values && range) {
    char kpath[GR__PATH_LEN];
    gr__path_key(kpath, path, "values");
    gr__report(&L->c, values, kpath, NULL, "give either from/to/step or values, not both");
    return true;
  }
  if (values) {
    char kpath[GR__PATH_LEN], ipath[GR__PATH_LEN], buf[256];
    gr__path_key(kpath, path, "values");
    const size_t n = gr__list_open(&L->c, values, kpath, true);
    if (n > GR_MAX_SWEEP_VALUES) {
      gr__report(&L->c, values, kpath, NULL, "%zu values; at most %d", n, GR_MAX_SWEEP_VALUES);
      return true;
    }
    for (size_t i = 0; i < n; ++i) {
      gr__path_index(ipath, kpath, i);
      const gr__ynode *v = values->kids[i];
      if (v->kind != GR__Y_SCALAR || strlen(v->text) >= sizeof sw->values_text[0]) {
        gr__report(&L->c, v, ipath, gr__show(v, buf, sizeof buf), "expected one value with its unit");
        return true;
      }
      snprintf(sw->values_text[i], sizeof sw->values_text[i], "%s", v->text);
      if (speed && gr__scalar_num(&L->c, v, ipath, &sweep_speed_item, &sw->values[i]) != GR__GOT_OK)
        return true;
      if (speed && i > 0 && !(sw->values[i] > sw->values[i - 1])) {
        gr__report(&L->c, v, ipath, v->text, "the values must increase (the one before is %s)",
                   sw->values_text[i - 1]);
        return true;
      }
    }
    sw->n_values = n;
    if (!speed)
      check_key_sweep(L, &m, path, sw);
    return true;
  }
  if (!gr__map_has(&m, "from") || !gr__map_has(&m, "to") || !gr__map_has(&m, "step")) {
    gr__report(&L->c, m.node, path, NULL, "a sweep needs from, to and step, or a list of values");
    return true;
  }
  if (!speed) {
    check_key_sweep(L, &m, path, sw);
    return true;
  }
  const char *keys[3] = {"from", "to", "step"};
  double *out[3] = {&sw->from, &sw->to, &sw->step};
  bool ok = true;
  for (int k = 0; k < 3; ++k) {
    char kpath[GR__PATH_LEN];
    gr__path_key(kpath, path, keys[k]);
    const gr__ynode *v = gr__map_value(&m, keys[k]);
    if (v && gr__scalar_num(&L->c, v, kpath, &sweep_speed_item, out[k]) != GR__GOT_OK)
      ok = false;
  }
  if (ok && !(sw->to >= sw->from)) {
    char kpath[GR__PATH_LEN];
    gr__path_key(kpath, path, "to");
    gr__report(&L->c, gr__map_value(&m, "to"), kpath, sw->to_text, "must be >= 'from' (%s)", sw->from_text);
  } else if (ok && (sw->to - sw->from) / sw->step + 1 > GR_MAX_SWEEP_POINTS) {
    char kpath[GR__PATH_LEN];
    gr__path_key(kpath, path, "step");
    gr__report(&L->c, gr__map_value(&m, "step"), kpath, sw->step_text,
               "gives %.3g points from %s to %s; at most %d points in a sweep",
               floor((sw->to - sw->from) / sw->step) + 1, sw->from_text, sw->to_text, GR_MAX_SWEEP_POINTS);
  }
  return true;
}

static void parse_sweep_spec(loader_t *L, const gr__ynode *node, const char *path, gr_sweep_spec_t *sw) {
  gr__map m;
  parse_sweep_body(L, node, path, sw, sweep_keys, N_OF(sweep_keys), &m);
}

/* Points of a sweep spec over a study key: its list, or its range as written. */
static double key_sweep_points(const gr_sweep_spec_t *sw) {
  if (sw->n_values)
    return (double)sw->n_values;
  const double from = strtod(sw->from_text, NULL), to = strtod(sw->to_text, NULL),
               step = strtod(sw->step_text, NULL);
  return step > 0 && to >= from ? floor((to - from) / step + 1e-9) + 1 : 0;
}

/* A map: its rows by the rules of a sweep over the second key, its columns a range of driver speeds. */
static void parse_map_spec(loader_t *L, const gr__ynode *node, const char *path, gr_map_spec_t *map) {
  gr__map m;
  char kpath[GR__PATH_LEN];
  if (!parse_sweep_body(L, node, path, &map->rows, map_keys, N_OF(map_keys), &m))
    return;
  if (!strcmp(map->rows.param, "speed") || !strcmp(map->rows.param, "operating.speed")) {
    gr__path_key(kpath, path, "param");
    gr__report(&L->c, gr__map_value(&m, "param"), kpath, map->rows.param,
               "a map's rows are a study key other than the speed (the speed runs along its columns: "
               "speed: {from: ..., to: ..., step: ...})");
    return;
  }
  const gr__ynode *speed = gr__map_value(&m, "speed");
  gr__path_key(kpath, path, "speed");
  set_src(L, &map->speed_src, speed);
  gr__map sm;
  if (!gr__map_read(&sm, &L->c, speed, kpath, map_speed_keys, N_OF(map_speed_keys), map))
    return;
  char spath[GR__PATH_LEN];
  if (!(map->speed_to >= map->speed_from)) {
    gr__path_key(spath, kpath, "to");
    gr__report(&L->c, gr__map_value(&sm, "to"), spath, gr__map_text(&sm, "to"), "must be >= 'from' (%s)",
               gr__map_text(&sm, "from"));
    return;
  }
  const double cols = floor((map->speed_to - map->speed_from) / map->speed_step + 1e-9) + 1,
               rows = key_sweep_points(&map->rows);
  if (cols * rows > GR_MAX_SWEEP_POINTS) {
    gr__path_key(spath, kpath, "step");
    gr__report(&L->c, gr__map_value(&sm, "step"), spath, gr__map_text(&sm, "step"),
               "gives %.3g speeds x %.3g rows = %.3g points; at most %d points in a map", cols, rows,
               cols * rows, GR_MAX_SWEEP_POINTS);
  }
}

static void parse_analyses(loader_t *L, const gr__ynode *node, const char *path) {
  gr_analyses_t *a = &L->study->analyses;
  gr__map m;
  set_src(L, &a->src, node);
  if (!node || !gr__map_open(&m, &L->c, node, path, analyses_keys, N_OF(analyses_keys)))
    return;
  a->given = true;
  char kpath[GR__PATH_LEN], ipath[GR__PATH_LEN], buf[256];
  gr__path_key(kpath, path, "modes");
  parse_modes_section(L, gr__map_value(&m, "modes"), kpath, a);
  gr__path_key(kpath, path, "campbell");
  parse_campbell_section(L, gr__map_value(&m, "campbell"), kpath, a);
  gr__path_key(kpath, path, "response");
  parse_response_section(L, gr__map_value(&m, "response"), kpath, a);
  gr__path_key(kpath, path, "frf");
  parse_frf_section(L, gr__map_value(&m, "frf"), kpath, a);
  gr__path_key(kpath, path, "ucs");
  parse_ucs_section(L, gr__map_value(&m, "ucs"), kpath, a);

  const gr__ynode *sweeps = gr__map_value(&m, "sweeps");
  gr__path_key(kpath, path, "sweeps");
  size_t n = gr__list_open(&L->c, sweeps, kpath, false);
  if (n > GR_MAX_SWEEPS) {
    gr__report(&L->c, sweeps, kpath, NULL, "%zu sweeps; at most %d", n, GR_MAX_SWEEPS);
    n = 0;
  }
  for (size_t i = 0; i < n; i++) {
    gr__path_index(ipath, kpath, i);
    parse_sweep_spec(L, sweeps->kids[i], ipath, &a->sweeps[i]);
    for (size_t j = 0; j < i; j++)
      if (a->sweeps[i].name[0] && strcmp(a->sweeps[i].name, a->sweeps[j].name) == 0)
        gr__report(&L->c, sweeps->kids[i], ipath, a->sweeps[i].name,
                   "a sweep of this name is already given at line %d", a->sweeps[j].src.line);
  }
  a->n_sweeps = n;

  const gr__ynode *maps = gr__map_value(&m, "maps");
  gr__path_key(kpath, path, "maps");
  n = gr__list_open(&L->c, maps, kpath, false);
  if (n > GR_MAX_MAPS) {
    gr__report(&L->c, maps, kpath, NULL, "%zu maps; at most %d", n, GR_MAX_MAPS);
    n = 0;
  }
  for (size_t i = 0; i < n; i++) {
    gr__path_index(ipath, kpath, i);
    parse_map_spec(L, maps->kids[i], ipath, &a->maps[i]);
    for (size_t j = 0; j < i; j++)
      if (a->maps[i].rows.name[0] && strcmp(a->maps[i].rows.name, a->maps[j].rows.name) == 0)
        gr__report(&L->c, maps->kids[i], ipath, a->maps[i].rows.name,
                   "a map of this name is already given at line %d", a->maps[j].rows.src.line);
  }
  a->n_maps = n;

  const gr__ynode *snaps = gr__map_value(&m, "snapshots");
  gr__path_key(kpath, path, "snapshots");
  n = gr__list_open(&L->c, snaps, kpath, false);
  if (n > GR_MAX_SNAPSHOTS) {
    gr__report(&L->c, snaps, kpath, gr__show(snaps, buf, sizeof buf), "at most %d snapshot speeds",
               GR_MAX_SNAPSHOTS);
    n = 0;
  }
  for (size_t i = 0; i < n; i++) {
    gr__path_index(ipath, kpath, i);
    if (gr__scalar_num(&L->c, snaps->kids[i], ipath, &snapshot_item, &a->snapshots[a->n_snapshots]) ==
        GR__GOT_OK)
      set_src(L, &a->snapshot_src[a->n_snapshots++], snaps->kids[i]);
  }
}

/* A variant's `set` is free-form: each key is a study key path (as for `--set`), checked when the
 * variant is loaded with it; here only its shape. */
static void parse_variants(loader_t *L, const gr__ynode *node, const char *path) {
  gr_study_t *study = L->study;
  size_t n = gr__list_open(&L->c, node, path, false);
  if (n > GR_MAX_VARIANTS) {
    gr__report(&L->c, node, path, NULL, "%zu variants; at most %d", n, GR_MAX_VARIANTS);
    return;
  }
  if (!n || !(study->variants = alloc_items(L, n, sizeof *study->variants)))
    return;
  study->n_variants = n;
  for (size_t i = 0; i < n; i++) {
    gr_variant_t *v = &study->variants[i];
    char kpath[GR__PATH_LEN], buf[256];
    gr__map m;
    if (!read_item(L, &m, node, path, i, variant_keys, N_OF(variant_keys), v, &v->src))
      continue;
    if (gr__map_got(&m, "name") == GR__GOT_OK)
      for (size_t j = 0; j < i; j++)
        if (strcmp(study->variants[j].name, v->name) == 0)
          gr__report(&L->c, gr__map_value(&m, "name"), m.path, v->name,
                     "a variant of this name is already given at line %d", study->variants[j].src.line);
    const gr__ynode *set = gr__map_value(&m, "set");
    gr__path_key(kpath, m.path, "set");
    if (!set || set->kind != GR__Y_MAP) {
      if (set)
        gr__report(&L->c, set, kpath, gr__show(set, buf, sizeof buf),
                   "expected a mapping of study keys to values ('shafts.driver.segments.0.length: 400 mm')");
      continue;
    }
    for (size_t k = 0; k + 1 < set->n_kids; k += 2) {
      const gr__ynode *key = set->kids[k], *val = set->kids[k + 1];
      char vpath[GR__PATH_LEN];
      gr__path_key(vpath, kpath, key->text ? key->text : "?");
      if (val->kind != GR__Y_SCALAR || gr__ynode_is_null(val)) {
        gr__report(&L->c, val, vpath, gr__show(val, buf, sizeof buf),
                   "expected one value (a number with its unit)");
        continue;
      }
      if (v->n_set >= GR_MAX_VARIANT_SETS) {
        gr__report(&L->c, key, vpath, NULL, "at most %d changes per variant", GR_MAX_VARIANT_SETS);
        break;
      }
      if (strlen(key->text) >= sizeof v->set_key[0] || strlen(val->text) >= sizeof v->set_value[0]) {
        gr__report(&L->c, key, vpath, NULL, "key or value too long");
        continue;
      }
      snprintf(v->set_key[v->n_set], sizeof v->set_key[0], "%s", key->text);
      snprintf(v->set_value[v->n_set], sizeof v->set_value[0], "%s", val->text);
      v->n_set++;
    }
  }
}

/* A plain scalar starting with a letter: a named limit (api617), not a number with a unit. */
static bool limit_is_word(const gr__ynode *v) {
  return v && v->kind == GR__Y_SCALAR && v->text && isalpha((unsigned char)v->text[0]);
}

static void parse_criteria(loader_t *L, const gr__ynode *node, const char *path) {
  gr_study_t *study = L->study;
  size_t n = gr__list_open(&L->c, node, path, false);
  if (n > GR_MAX_CRITERIA) {
    gr__report(&L->c, node, path, NULL, "%zu criteria; at most %d", n, GR_MAX_CRITERIA);
    return;
  }
  for (size_t i = 0; i < n; i++) {
    gr_criterion_t *c = &study->criteria[i];
    char kpath[GR__PATH_LEN];
    gr__map m;
    c->from = study->operating.speed_min;
    c->to = study->operating.speed_max;
    if (!read_item(L, &m, node, path, i, criterion_keys, N_OF(criterion_keys), c, &c->src))
      continue;
    const char *kind = criterion_names[c->kind];
    const bool kv = c->kind == GR_CRITERION_MAX_DYNAMIC_FACTOR;
    gr__got limit_got = GR__GOT_NONE;
    if (c->kind == GR_CRITERION_MIN_LOG_DEC) {
      /* A log decrement, not a length; 0.1 when not given (GR_MIN_LOG_DEC_DEFAULT). */
      c->limit = GR_MIN_LOG_DEC_DEFAULT;
      if (gr__map_has(&m, "limit")) {
        gr__path_key(kpath, m.path, "limit");
        double v = 0;
        limit_got = gr__scalar_num(&L->c, gr__map_value(&m, "limit"), kpath, &log_dec_limit, &v);
        if (limit_got == GR__GOT_OK)
          c->limit = v;
      }
      if (!study->analyses.campbell) {
        gr__path_key(kpath, m.path, "kind");
        gr__report(&L->c, gr__map_value(&m, "kind"), kpath, kind,
                   "needs analyses.campbell (the damping of the tracked modes it reads), e.g. campbell: "
                   "{count: 10}");
      }
    } else if (kv && gr__map_has(&m, "limit")) {
      gr__path_key(kpath, m.path, "limit");
      double x = 0;
      limit_got = gr__scalar_num(&L->c, gr__map_value(&m, "limit"), kpath, &criterion_kv_limit, &x);
      if (limit_got == GR__GOT_OK)
        c->limit = x;
    } else if (c->kind == GR_CRITERION_MAX_UNBALANCE_RESPONSE && gr__map_has(&m, "limit") &&
               limit_is_word(gr__map_value(&m, "limit"))) {
      /* A word, not a length: the one allowed is api617 (docs/forced-response.md). */
      const gr__ynode *v = gr__map_value(&m, "limit");
      gr__path_key(kpath, m.path, "limit");
      if (!strcmp(v->text, "api617")) {
        c->limit_api617 = true;
        c->limit = 0;
        limit_got = GR__GOT_OK;
      } else {
        gr__report(&L->c, v, kpath, v->text,
                   "allowed a length, 0-peak (e.g. 50 um), or api617 (the API 617-style limit "
                   "25.4 um sqrt(12000 rpm / N_mc) peak-to-peak, at most 25.4 um, N_mc the operating range's "
                   "top)");
        limit_got = GR__GOT_BAD;
      }
    } else if (!kv) {
      limit_got = gr__read_key(&m, "limit");
    }
    if (kv) {
      if (limit_got == GR__GOT_NONE) {
        gr__path_key(kpath, m.path, "limit");
        gr__report(&L->c, m.node, kpath, NULL, "%s needs a limit (a bare K_v >= 1, e.g. 1.6)", kind);
      }
      if (!L->sys->n_meshes) {
        gr__path_key(kpath, m.path, "kind");
        gr__report(&L->c, gr__map_value(&m, "kind"), kpath, kind,
                   "needs a mesh (K_v is the peak tooth force over the static one): the machine has none");
      } else if (!study->analyses.n_sweeps) {
        gr__path_key(kpath, m.path, "kind");
        gr__report(&L->c, gr__map_value(&m, "kind"), kpath, kind,
                   "needs a sweep in analyses.sweeps (the time responses K_v is read from)");
      }
    }
    if (gr__map_got(&m, "order_margin") == GR__GOT_OK && c->kind != GR_CRITERION_SEPARATION_MARGIN) {
      gr__path_key(kpath, m.path, "order_margin");
      gr__report(&L->c, gr__map_value(&m, "order_margin"), kpath, NULL,
                 "only separation_margin takes an order_margin (%s does not)", kind);
    }
    /* A limit given with a wrong unit has had its own error (the value and the allowed units). */
    if (limit_got == GR__GOT_NONE &&
        (c->kind == GR_CRITERION_MAX_RMS || c->kind == GR_CRITERION_MAX_PEAK_TO_PEAK)) {
      gr__path_key(kpath, m.path, "limit");
      gr__report(&L->c, m.node, kpath, NULL, "%s needs a limit (a length, e.g. 20 um)", kind);
    }
    if (c->kind == GR_CRITERION_MAX_UNBALANCE_RESPONSE) {
      const gr_analyses_t *an = &study->analyses;
      /* Over the response's range unless narrowed (the runner clips to it); limit: api617 over the
       * operating range, the speeds its limit is stated for (docs/forced-response.md). */
      const gr_operating_t *op = &study->operating;
      if (gr__map_got(&m, "from") == GR__GOT_NONE)
        c->from = c->limit_api617 ? (op->speed_min > 0 ? op->speed_min : op->speed) : 0;
      if (gr__map_got(&m, "to") == GR__GOT_NONE)
        c->to = c->limit_api617 ? (op->speed_max > 0 ? op->speed_max : op->speed) : INFINITY;
      if (limit_got == GR__GOT_NONE) {
        gr__path_key(kpath, m.path, "limit");
        gr__report(&L->c, m.node, kpath, NULL, "%s needs a limit (a length, e.g. 50 um, 0-peak)", kind);
      }
      if (!an->response) {
        gr__path_key(kpath, m.path, "kind");
        gr__report(&L->c, gr__map_value(&m, "kind"), kpath, kind,
                   "needs analyses.response (the linear unbalance response it reads)");
      } else if (c->probe[0]) {
        bool found = false;
        for (size_t p = 0; p < an->n_response_probes; ++p)
          found = found || !strcmp(an->response_probes[p], c->probe);
        if (!an->n_response_probes) {
          const char *dot = strrchr(c->probe, '.');
          found = response_probe_ok(L->sys, c->probe) && dot && (!strcmp(dot, ".x") || !strcmp(dot, ".y"));
        }
        if (!found) {
          char allowed[512] = "";
          if (an->n_response_probes)
            for (size_t p = 0; p < an->n_response_probes; ++p)
              snprintf(allowed + strlen(allowed), sizeof allowed - strlen(allowed), "%s%s", p ? ", " : "",
                       an->response_probes[p]);
          else
            for (size_t g = 0; g < L->sys->n_gears; ++g)
              snprintf(allowed + strlen(allowed), sizeof allowed - strlen(allowed), "%s%s.x, %s.y",
                       g ? ", " : "", L->sys->gears[g].name, L->sys->gears[g].name);
          gr__path_key(kpath, m.path, "probe");
          gr__report(&L->c, gr__map_value(&m, "probe"), kpath, c->probe,
                     "not a probe of analyses.response: allowed %s", allowed);
        }
      }
    } else if (gr__map_got(&m, "probe") == GR__GOT_OK) {
      gr__path_key(kpath, m.path, "probe");
      gr__report(&L->c, gr__map_value(&m, "probe"), kpath, c->probe,
                 c->kind == GR_CRITERION_MIN_LOG_DEC
                     ? "only max_unbalance_response takes a probe (%s judges every tracked mode)"
                     : "only max_unbalance_response takes a probe (%s reads its sweep's probe)",
                 kind);
    }
    if (c->sweep[0] && c->kind == GR_CRITERION_MAX_UNBALANCE_RESPONSE) {
      gr__path_key(kpath, m.path, "sweep");
      gr__report(&L->c, gr__map_value(&m, "sweep"), kpath, c->sweep,
                 "max_unbalance_response reads analyses.response, not a sweep");
    } else if (c->sweep[0] && c->kind == GR_CRITERION_MIN_LOG_DEC) {
      gr__path_key(kpath, m.path, "sweep");
      gr__report(&L->c, gr__map_value(&m, "sweep"), kpath, c->sweep,
                 "min_log_dec reads analyses.campbell, not a sweep");
    } else if (c->sweep[0]) {
      bool found = false;
      for (size_t s = 0; s < study->analyses.n_sweeps; s++)
        found = found || strcmp(study->analyses.sweeps[s].name, c->sweep) == 0;
      if (!found) {
        gr__path_key(kpath, m.path, "sweep");
        gr__report(&L->c, gr__map_value(&m, "sweep"), kpath, c->sweep,
                   "no sweep of this name in analyses.sweeps");
      }
    }
    /* Period doublings come from the continuation of the periodic orbit, which a sweep runs only
     * when asked to. */
    if (c->kind == GR_CRITERION_NO_PERIOD_DOUBLING) {
      const gr_sweep_spec_t *sw = NULL;
      for (size_t s = 0; s < study->analyses.n_sweeps; s++)
        if (!c->sweep[0] || strcmp(study->analyses.sweeps[s].name, c->sweep) == 0) {
          sw = &study->analyses.sweeps[s];
          break;
        }
      if (sw && !sw->continuation) {
        gr__path_key(kpath, m.path, "kind");
        gr__report(&L->c, gr__map_value(&m, "kind"), kpath, "no_period_doubling",
                   "needs its sweep ('%s') to set continuation: true", sw->name);
      } else if (!sw) {
        gr__path_key(kpath, m.path, "kind");
        gr__report(&L->c, gr__map_value(&m, "kind"), kpath, "no_period_doubling",
                   "needs a sweep with continuation: true in analyses.sweeps");
      }
    }
  }
  study->n_criteria = n;
}

static void walk(loader_t *L, const gr__ynode *root) {
  gr_system_t *sys = L->sys;
  gr__map top;
  if (!gr__map_open(&top, &L->c, root, "", top_keys, N_OF(top_keys)))
    return;
  parse_study(L, gr__map_value(&top, "study"), "study");
  parse_materials(L, gr__map_value(&top, "materials"), "materials");
  parse_shafts(L, gr__map_value(&top, "shafts"), "shafts");
  if (L->c.nomem)
    return;
  parse_disks(L, gr__map_value(&top, "disks"), "disks");
  parse_gears(L, gr__map_value(&top, "gears"), "gears");
  parse_bearings(L, gr__map_value(&top, "bearings"), "bearings");
  if (L->c.nomem)
    return;
  parse_meshes(L, gr__map_value(&top, "meshes"), "meshes");
  parse_operating(L, gr__map_value(&top, "operating"), "operating");
  if (L->c.nomem)
    return;

  size_t drive_default = 0;
  if (sys->n_meshes > 0 && L->mesh_ok && L->mesh_ok[0])
    drive_default = sys->gears[sys->meshes[0].gear1].shaft;
  parse_torque(L, gr__map_value(&top, "drive"), "drive", true, drive_default, &sys->drive);
  sys->driver_shaft = sys->drive.shaft;
  /* The load sits where the power leaves: the last mesh's driven gear. */
  size_t load_default = sys->drive.shaft;
  if (sys->n_meshes > 0 && L->mesh_ok && L->mesh_ok[sys->n_meshes - 1])
    load_default = sys->gears[sys->meshes[sys->n_meshes - 1].gear2].shaft;
  parse_torque(L, gr__map_value(&top, "load"), "load", false, load_default, &sys->load);
  parse_excitations(L, gr__map_value(&top, "excitations"), "excitations");

  parse_model(L, gr__map_value(&top, "model"), "model");
  parse_solver(L, gr__map_value(&top, "solver"), "solver");
  parse_simulate(L, gr__map_value(&top, "simulate"), "simulate");
  parse_reference(L, gr__map_value(&top, "reference"), "reference");
  parse_render(L, gr__map_value(&top, "render"), "render");
  parse_analyses(L, gr__map_value(&top, "analyses"), "analyses");
  parse_variants(L, gr__map_value(&top, "variants"), "variants");
  parse_criteria(L, gr__map_value(&top, "criteria"), "criteria");
  parse_budget(L, gr__map_value(&top, "budget"), "budget");
}

static void init_defaults(gr_study_t *study) {
  memset(study, 0, sizeof *study);
  gr_system_t *sys = &study->system;
  /* The sections a study may leave out take their tables' defaults (a section given stores them
   * again as it is read); what is not one key's value is set here. */
  gr__table_defaults(model_keys, N_OF(model_keys), &sys->options);
  gr__table_defaults(solver_keys, N_OF(solver_keys), &study->solver);
  gr__table_defaults(simulate_keys, N_OF(simulate_keys), &study->simulate);
  gr__table_defaults(render_keys, N_OF(render_keys), &study->render);
  gr__table_defaults(modes_keys, N_OF(modes_keys), &study->analyses);
  gr__table_defaults(campbell_keys, N_OF(campbell_keys), &study->analyses);
  sys->options.gravity[1] = -9.81;
  study->solver.reduction =
      GR_REDUCTION_AUTO; /* measured: 4x on the 25 mm seed model, neutral on coarse ones */
  study->render.width = 1280;
  study->render.height = 720;
  study->render.exaggeration = 0.0; /* auto */
  for (size_t i = 0; i < N_OF(sys->reference_shaft_stiffness); i++)
    sys->reference_shaft_stiffness[i] = NAN;
}

static gr_status load_text(const char *text, size_t len, const char *name, const gr_config_override_t *ov,
                           size_t n_ov, gr_study_t *study, gr_error_t *err) {
  if (!study)
    return gr_error_add(err, GR_E_INTERNAL, "gr_config_load_string: no study to fill");
  memset(study, 0, sizeof *study);
  gr_system_t *sys = &study->system;
  if (!name)
    name = "(string)";
  if (!text)
    return gr_error_add(err, GR_E_INTERNAL, "%s: no text to load", name);

  gr__ynode *root = NULL;
  gr_status st = gr__yaml_parse(text, len, name, &root, err);
  if (st != GR_OK)
    return st;
  if (n_ov && (st = gr__apply_overrides(root, name, ov, n_ov, err)) != GR_OK) {
    gr__ynode_free(root);
    return st;
  }

  init_defaults(study);
  if (!(sys->source_file = gr_strdup_printf(err, "%s", name))) {
    gr__ynode_free(root);
    return GR_E_NOMEM;
  }
  loader_t L;
  memset(&L, 0, sizeof L);
  L.c.file = name;
  L.c.err = err;
  L.study = study;
  L.c.source_file = sys->source_file;
  L.sys = sys;
  if (!root || gr__ynode_is_null(root)) {
    gr__ynode start = {.kind = GR__Y_SCALAR, .line = 1, .column = 1};
    gr__report(&L.c, root ? root : &start, "", NULL,
               "the study file is empty (expected a mapping with materials, shafts and operating)");
  } else {
    L.root = root;
    walk(&L, root);
  }
  gr__flush(&L.c);
  gr__ctx_release(&L.c);
  gr__ynode_free(root);
  GR_FREE_ALL(L.shaft_ok, L.gear_ok, L.mesh_ok);
  if (L.c.nomem || L.c.n_errors > 0) {
    gr_study_free(study);
    return L.c.nomem ? GR_E_NOMEM : GR_E_INPUT;
  }
  return GR_OK;
}

gr_status gr_config_load_string(const char *text, size_t len, const char *name, gr_study_t *study,
                                gr_error_t *err) {
  return load_text(text, len, name, NULL, 0, study, err);
}

/* Reads a whole study file (NUL-terminated) into *buf, with the study's own wording of the errors. */
static gr_status read_study(const char *path, char **buf_out, size_t *len_out, gr_error_t *err) {
  gr_error_t ferr;
  gr_error_init(&ferr);
  const gr_status st = gr_read_file(path, MAX_FILE_BYTES, 0, buf_out, len_out, &ferr);
  if (st == GR_OK)
    return GR_OK;
  if (st == GR_E_INPUT && strstr(ferr.text, ": larger than "))
    return gr_error_add(err, st, "%s: error: the study file is larger than %u MiB", path,
                        MAX_FILE_BYTES >> 20);
  /* gr_read_file names the path first; the study's wording puts it before "error:" */
  const size_t n = strlen(path);
  const char *reason =
      strncmp(ferr.text, path, n) == 0 && ferr.text[n] == ':' ? ferr.text + n + 2 : ferr.text;
  if (st == GR_E_INPUT)
    return gr_error_add(err, st, "%s: error: the study file %s", path, reason);
  const char *why = strstr(ferr.text, "cannot open: ");
  if (st == GR_E_IO && why)
    return gr_error_add(err, st, "%s: error: cannot open the study file: %s", path,
                        why + strlen("cannot open: "));
  return gr_error_add(err, st, "%s: error: %s", path, reason);
}

gr_status gr_config_load_overrides(const char *path, const gr_config_override_t *overrides, size_t n,
                                   gr_study_t *study, gr_error_t *err) {
  if (study)
    memset(study, 0, sizeof *study);
  if (!path)
    return gr_error_add(err, GR_E_INTERNAL, "gr_config_load: no path");
  char *buf;
  size_t len;
  gr_status st = read_study(path, &buf, &len, err);
  if (st != GR_OK)
    return st;
  st = load_text(buf, len, path, overrides, n, study, err);
  free(buf);
  return st;
}

gr_status gr_config_load(const char *path, gr_study_t *study, gr_error_t *err) {
  return gr_config_load_overrides(path, NULL, 0, study, err);
}

gr_status gr_config_lookup(const char *path, const char *key, char *value, size_t len, gr_error_t *err) {
  if (!path || !key || !value || len == 0)
    return gr_error_add(err, GR_E_INTERNAL, "gr_config_lookup: bad arguments");
  value[0] = '\0';
  char *buf;
  size_t n;
  gr_status st = read_study(path, &buf, &n, err);
  if (st != GR_OK)
    return st;
  gr__ynode *root = NULL;
  st = gr__yaml_parse(buf, n, path, &root, err);
  if (st == GR_OK)
    st = gr__lookup_scalar(root, path, key, value, len, err);
  gr__ynode_free(root);
  free(buf);
  return st;
}

gr_status gr_config_key_info(const char *path, const char *key, gr_config_key_t *info, gr_error_t *err) {
  memset(info, 0, sizeof *info);
  if (!path || !key)
    return gr_error_add(err, GR_E_INTERNAL, "gr_config_key_info: bad arguments");
  char *buf;
  size_t len;
  gr_status st = read_study(path, &buf, &len, err);
  if (st != GR_OK)
    return st;
  gr__ynode *root = NULL;
  st = gr__yaml_parse(buf, len, path, &root, err);
  free(buf);
  if (st != GR_OK)
    return st;
  gr_study_t study;
  init_defaults(&study);
  loader_t L;
  memset(&L, 0, sizeof L);
  L.c.file = path;
  L.c.err = err;
  L.study = &study;
  L.sys = &study.system;
  L.c.source_file = study.system.source_file;
  L.root = root;
  if (root && !gr__ynode_is_null(root))
    walk(&L, root);
  gr__flush(&L.c);
  if (!L.c.nomem && L.c.n_errors == 0) {
    char keys[512], why[1024];
    snprintf(keys, sizeof keys, "%s", key);
    for (char *k = keys, *next; k && *k && st == GR_OK; k = next) {
      next = strchr(k, ',');
      if (next)
        *next++ = '\0';
      while (*k == ' ')
        ++k;
      const gr__keydef *def = L.root ? key_def(&L, k, why, sizeof why) : NULL;
      if (!def) {
        st = gr_error_add(err, GR_E_INPUT, "%s: error: '%s' is not a study key that holds a number: %s", path,
                          k, L.root ? why : "the study is empty");
      } else if (k == keys) {
        info->quantity = def->q;
        info->integer = def->kind == GR__K_INT;
      }
    }
  } else {
    st = L.c.nomem ? GR_E_NOMEM : GR_E_INPUT;
  }
  gr__ctx_release(&L.c);
  gr__ynode_free(root);
  GR_FREE_ALL(L.shaft_ok, L.gear_ok, L.mesh_ok);
  gr_study_free(&study);
  return st;
}

gr_status gr_config_check_variants(const char *path, const gr_study_t *study, gr_error_t *err) {
  gr_status worst = GR_OK;
  for (size_t v = 0; v < study->n_variants; ++v) {
    const gr_variant_t *var = &study->variants[v];
    gr_config_override_t set[GR_MAX_VARIANT_SETS];
    for (size_t k = 0; k < var->n_set; ++k)
      set[k] = (gr_config_override_t){var->set_key[k], var->set_value[k]};
    gr_study_t vs;
    gr_error_t verr;
    gr_error_init(&verr);
    const gr_status st = gr_config_load_overrides(path, set, var->n_set, &vs, &verr);
    if (st == GR_OK) {
      gr_study_free(&vs);
      continue;
    }
    worst = st;
    gr_error_add(err, st, "%s:%d:%d: error: variants[%zu] '%s' does not load with its changes:", path,
                 var->src.line, var->src.column, v, var->name);
    gr_error_add(err, st, "%s", verr.text);
  }
  return worst;
}
