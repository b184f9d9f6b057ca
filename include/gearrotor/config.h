/* gearrotor config: study files (YAML) and engineering units.
 *
 * A study file is YAML. Every error names file:line:column, the key path, the bad value and what
 * is allowed; loading reports all problems it finds, not only the first. Values take units
 * ("300 mm", "20 um", "3000 rpm", "20 deg", "1e8 N/m"); bare numbers are SI.
 * The schema is documented in docs/study-format.md.
 */
#ifndef GEARROTOR_CONFIG_H
#define GEARROTOR_CONFIG_H

#include "gearrotor/core.h"
#include "gearrotor/study_spec.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Physical quantities a study value can have; each key of the schema has one. */
typedef enum {
  GR_Q_DIMENSIONLESS = 0,
  GR_Q_LENGTH,        /* m */
  GR_Q_ANGLE,         /* rad */
  GR_Q_MASS,          /* kg */
  GR_Q_INERTIA,       /* kg m^2 */
  GR_Q_DENSITY,       /* kg/m^3 */
  GR_Q_PRESSURE,      /* Pa (moduli) */
  GR_Q_STIFFNESS,     /* N/m */
  GR_Q_DAMPING,       /* N s/m */
  GR_Q_ROT_STIFFNESS, /* N m/rad */
  GR_Q_ROT_DAMPING,   /* N m s/rad */
  GR_Q_ANGULAR_SPEED, /* rad/s */
  GR_Q_FREQUENCY,     /* Hz = 1/s */
  GR_Q_TORQUE,        /* N m */
  GR_Q_FORCE,         /* N */
  GR_Q_POWER,         /* W */
  GR_Q_ACCELERATION,  /* m/s^2 */
  GR_Q_TIME,          /* s */
  GR_Q_INVERSE_TIME,  /* 1/s (Rayleigh alpha) */
  GR_Q_HERTZ,         /* N/m^1.5 (Hertzian point-contact constant, F = K delta^1.5) */
  GR_Q_DATA,          /* bytes (memory and disk budgets) */
  GR_Q_FRACTION,      /* a ratio: bare (0.1) or in per cent (10 %) */
  GR_Q_COUNT
} gr_quantity;

/* Name of a quantity and its SI unit, e.g. "length (m)". */
const char *gr_quantity_name(gr_quantity q);

/* Units accepted for a quantity, as a comma-separated list for error messages. */
const char *gr_quantity_units(gr_quantity q);

/* Parses "number [unit]" into SI. On failure returns GR_E_INPUT and writes the reason
 * (e.g. "unit 'rpm' is an angular speed, not a length") into why. */
gr_status gr_units_parse(const char *text, gr_quantity q, double *si, char *why, size_t why_len);

/* Whether a value (SI) has a magnitude any real machine can have: 0, or within the quantity's
 * plausible range (docs/study-format.md, "Limits": a length 1 nm to 1000 m, a density 1 to 1e5 kg/m^3,
 * a stiffness 1e-3 to 1e14 N/m, ...). Dimensionless values and fractions are not checked. When not,
 * writes why ("too large for a length in any real machine (the plausible magnitude is ...)"). Every
 * numeric value of a study file is checked so when it is loaded. */
bool gr_units_plausible(gr_quantity q, double si, char *why, size_t why_len);

/* An ISO 21940-11 balance grade as a study or `gearrotor response --grade` writes it: a grade name
 * ("G2.5", "G 2.5": G0.4, G1, G2.5, G6.3, G16 or G40) or a speed in mm/s ("2.5 mm/s", > 0 and at most
 * 4000 mm/s). G in m/s (G2.5 = 2.5e-3); false and why (what is allowed) otherwise. */
bool gr_config_balance_grade(const char *text, double *g, char *why, size_t why_len);

/* Loads and validates a study file into study (which the caller later frees with gr_study_free). */
gr_status gr_config_load(const char *path, gr_study_t *study, gr_error_t *err);

/* Same, from text in memory; name is used as the file name in messages. */
gr_status gr_config_load_string(const char *text, size_t len, const char *name, gr_study_t *study,
                                gr_error_t *err);

/* One study key replaced before validation: key is a dot path from the document root
 * ("meshes.mesh.backlash", "gears.pinion.eccentricity", "shafts.driver.segments.0.length"; list items
 * by name or 0-based index), value the text as it would be written in the file ("30 um"). A key the
 * file leaves out is added, and the schema decides whether it is allowed there. */
typedef struct {
  const char *key;
  const char *value;
} gr_config_override_t;

/* gr_config_load with overrides applied in order. */
gr_status gr_config_load_overrides(const char *path, const gr_config_override_t *overrides, size_t n,
                                   gr_study_t *study, gr_error_t *err);

/* Loads every variant of a loaded study (study->variants) with its changes, so that a key or value a
 * variant gets wrong is reported before anything runs; each error line names the variant. */
gr_status gr_config_check_variants(const char *path, const gr_study_t *study, gr_error_t *err);

/* The text a study file writes for a key path (e.g. "40 um"), or "" when the file leaves that key
 * out (its default applies). A path through a missing mapping or list item is GR_E_INPUT. */
gr_status gr_config_lookup(const char *path, const char *key, char *value, size_t len, gr_error_t *err);

/* What a numeric study key holds (for a sweep over it): its quantity and whether it is a whole number
 * (teeth, elements, ...), which a sweep can move in whole steps only. */
typedef struct {
  gr_quantity quantity;
  bool integer;
} gr_config_key_t;

/* Resolves a key path (comma-separated keys: each must resolve) against a study file's schema:
 * GR_E_INPUT naming the key and what the file has there when it does not name a number the study
 * can hold; errors of the study itself are reported as gr_config_load reports them. info is the first
 * key's. */
gr_status gr_config_key_info(const char *path, const char *key, gr_config_key_t *info, gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
