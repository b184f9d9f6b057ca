/* What a study needs and whether it can run, decided before its model is built or anything computed:
 * the memory of every stage from the size of its models (counted, not built), and the checks that
 * need the model but not a computation (the sweeps' probes, the rk4 step at the snapshot speeds), so
 * that `check` and `run` refuse the same studies, at their lines, in the first seconds. */
#include "gearrotor/config.h"
#include "gearrotor/study.h"
#include "linear_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The shared libraries (LAPACK, OpenBLAS, SUNDIALS, libyaml, assimp, and the renderer's LLVM through
 * OSMesa and libav, which a run opens at its first frame and video): 94 MB measured as the peak of
 * `gearrotor check` on a 60-DOF study when all of them were linked (Debian 12, bench/results/), rounded
 * up. `check` itself, which opens neither, now peaks at about 23 MB. */
#define LIBRARIES_BYTES 100e6
#define WATERFALL_BYTES 8192.0 /* a point's waterfall row and spectral peaks */
#define PROBES_RECORDED 4.0    /* the sweep probe, its rate, and two more for the figures */
/* What the report adds while it draws, beside what the computation keeps: the renderer (its GL
 * context, 4x MSAA buffers and the figures' surfaces) and, for mode videos, every frame of an animation
 * (4 B per pixel) and the H.264 encoder's look-ahead. Fitted to runs of the example studies at 160x90
 * to 1920x1080 (60 to 156 DOF): 40 MB + 33 B per pixel without videos, 100 to 175 B per pixel more with
 * them. The study module draws nothing, but a run's peak is often the report's. */
#define RENDERER_BYTES       40e6
#define RENDERER_PIXEL_BYTES 36.0
#define VIDEO_PIXEL_BYTES    80.0 /* the encoder's, beside 4 B per pixel per frame */
/* Reduced coordinates a time response integrates beyond the boundary DOF, an upper figure of what
 * the automatic reduction keeps (26 to 60 modes on the example studies). */
#define REDUCED_MODES 200.0
/* n x n doubles one time-response worker holds for an n-coordinate model: C, the two split matrices
 * and the implicit solvers' iteration matrix and its factor. */
#define INTEGRATOR_MATRICES 6.0

static bool is_speed(const gr_sweep_spec_t *s) {
  return !strcmp(s->param, "speed") || !strcmp(s->param, "operating.speed");
}

static size_t sweep_points(const gr_sweep_spec_t *s) {
  if (s->n_values)
    return s->n_values;
  const bool speed = is_speed(s);
  const double from = speed ? s->from : strtod(s->from_text, NULL),
               to = speed ? s->to : strtod(s->to_text, NULL),
               step = speed ? s->step : strtod(s->step_text, NULL);
  const double n = step > 0 && to >= from ? floor((to - from) / step + 1e-9) + 1 : 1;
  return n < GR_MAX_SWEEP_POINTS ? (size_t)n : GR_MAX_SWEEP_POINTS;
}

/* The Campbell grid's speed count as the runner makes it (runner.c: the widened range, the default of
 * 100 speeds over the requested one). */
static size_t campbell_speeds(const gr_study_t *study) {
  const gr_analyses_t *a = &study->analyses;
  const double top_req = a->campbell_to > 0 ? a->campbell_to : 1.2 * study->operating.speed_max;
  const double step = a->campbell_step > 0 ? a->campbell_step : (top_req - a->campbell_from) / 99.0;
  const double top = fmax(top_req, 1.26 * study->operating.speed_max);
  const double n = step > 0 ? ceil(top / step) + 2 : 100;
  return n < GR_MAX_CAMPBELL_SPEEDS ? (size_t)n : GR_MAX_CAMPBELL_SPEEDS;
}

/* The size of the model of the study with some keys changed (a variant, a sweep's extreme value). */
static gr_status size_with(const gr_system_t *sys, const gr_config_override_t *set, size_t n_set,
                           gr_model_size_t *size, gr_error_t *err) {
  gr_study_t vs;
  gr_status st = gr_config_load_overrides(sys->source_file, set, n_set, &vs, err);
  if (st != GR_OK)
    return st;
  st = gr_model_size(&vs.system, size, err);
  gr_study_free(&vs);
  return st;
}

/* The largest model a sweep over a study key builds at one of its points: the key may be one that
 * meshes the shafts (a length), so its extreme values are sized as the points will be. */
static gr_status sweep_model_dof(const gr_system_t *sys, const gr_variant_t *var, const gr_sweep_spec_t *s,
                                 size_t base_dof, size_t *dof, gr_error_t *err) {
  *dof = base_dof;
  if (is_speed(s) || !sys->source_file[0])
    return GR_OK;
  const char *ends[2] = {s->n_values ? s->values_text[0] : s->from_text,
                         s->n_values ? s->values_text[s->n_values - 1] : s->to_text};
  for (int e = 0; e < 2; ++e) {
    gr_config_override_t set[GR_MAX_VARIANT_SETS + 8];
    size_t n = 0;
    for (size_t k = 0; var && k < var->n_set; ++k)
      set[n++] = (gr_config_override_t){var->set_key[k], var->set_value[k]};
    char keys[sizeof s->param];
    snprintf(keys, sizeof keys, "%s", s->param);
    for (char *k = keys, *next; k && *k && n < sizeof set / sizeof set[0]; k = next) {
      next = strchr(k, ',');
      if (next)
        *next++ = '\0';
      while (*k == ' ')
        ++k;
      set[n++] = (gr_config_override_t){k, ends[e]};
    }
    gr_model_size_t size = {0}; /* read below only when size_with got as far as counting */
    gr_error_t local;
    gr_error_init(&local);
    gr_status st = size_with(sys, set, n, &size, &local);
    if (st == GR_OK && size.n_dof > *dof)
      *dof = size.n_dof;
    /* A point that does not load fails as a point; only a model too large to build stops the run. */
    if (st == GR_E_INPUT && size.n_nodes > GR_MAX_MODEL_NODES)
      return gr_error_add(err, st,
                          "%s:%d:%d: error: analyses.sweeps '%s': its point %s = %s makes the model too "
                          "large: %s",
                          s->src.file, s->src.line, s->src.column, s->name, s->param, ends[e], local.text);
  }
  return GR_OK;
}

/* Memory of one case (the base or a variant) of n DOF: the stages run one after the other, and what
 * each keeps for the report (the model, the modes' shapes) stays while the next runs. */
typedef struct {
  double build, modes, campbell, sweeps, kept;
} case_memory_t;

static gr_status case_memory(const gr_study_t *study, const gr_variant_t *var, size_t n, int jobs,
                             case_memory_t *out, size_t *points, gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  memset(out, 0, sizeof *out);
  const gr_analyses_t *a = &study->analyses;
  const double n2 = (double)n * (double)n * sizeof(double);
  const double model = gr_model_bytes(n);
  out->build = gr_model_build_bytes(n, study->solver.reduction != GR_REDUCTION_NONE);
  const bool modal = a->modes || a->campbell;
  const double shapes = modal ? 2.0 * n2 : 0; /* the modes' complex shapes, kept for the report */
  out->modes = modal ? model + gr_modal_solve_bytes(n) : model;
  out->campbell = a->campbell ? model + shapes + gr_campbell_bytes(n, campbell_speeds(study)) : 0;
  const double workers = jobs > 0 ? jobs : 1;
  /* Samples per revolution as a sweep raises them (5 per mesh cycle of a 40-tooth pinion and more). */
  double spr = study->simulate.samples_per_rev;
  for (size_t i = 0; i < sys->n_meshes; ++i) {
    const double teeth = sys->gears[sys->meshes[i].gear1].teeth;
    while (spr < 5 * teeth)
      spr *= 2;
  }
  const double boundary = 12.0 * (double)sys->n_meshes + 2.0 * (double)sys->n_bearings + 6.0;
  double record = 0, points_memory = 0, integrator = 0;
  for (size_t i = 0; i < a->n_sweeps; ++i) {
    const gr_sweep_spec_t *s = &a->sweeps[i];
    const double revs = s->revs > 0 ? s->revs : study->simulate.revs, np = (double)sweep_points(s);
    /* Every point keeps its scalars and evidence; its Poincare samples (value and rate, one per
     * revolution at most) and waterfall row stay in memory only while its chunk is in flight, then go
     * to the spill file, and come back for the bifurcation figure's arrays (x and y per sample). Each
     * worker holds one point's time record. */
    const double chunk = s->chunk > 0 ? s->chunk : 8, samples = 2 * 8 * revs + WATERFALL_BYTES;
    points_memory += np * ((double)sizeof(gr_sweep_point_t) + 2 * 8 * revs) + workers * chunk * samples;
    /* ... and the gear loads' columns beside the probe: each mesh's force and contact, each bearing's
     * fx and fy (sweep.h, at most GR_SWEEP_MAX_MESHES and GR_SWEEP_MAX_BEARINGS). */
    const double nm = fmin((double)sys->n_meshes, GR_SWEEP_MAX_MESHES),
                 nb = fmin((double)sys->n_bearings, GR_SWEEP_MAX_BEARINGS);
    record = fmax(record, (revs * spr + 1) * (PROBES_RECORDED + 2 * (nm + nb)) * 8);
    *points += (size_t)np;
    /* Each worker integrates the reduced model (the full one with reduction: none), and a sweep over
     * a study key builds each point's model itself. */
    size_t point_dof = n;
    gr_status st = sweep_model_dof(sys, var, s, n, &point_dof, err);
    if (st != GR_OK)
      return st;
    const double coords = study->solver.reduction == GR_REDUCTION_NONE
                              ? (double)point_dof
                              : fmin((double)point_dof, boundary + REDUCED_MODES);
    double per_worker = INTEGRATOR_MATRICES * coords * coords * sizeof(double);
    if (!is_speed(s))
      per_worker += gr_model_build_bytes(point_dof, study->solver.reduction != GR_REDUCTION_NONE);
    integrator = fmax(integrator, per_worker);
  }
  /* State maps (the base case's only): every point keeps its scalars; a row's Poincare samples and
   * waterfall rows live until the row ends; each row builds its own model. */
  for (size_t i = 0; !var && i < a->n_maps; ++i) {
    const gr_map_spec_t *m = &a->maps[i];
    const double revs = m->rows.revs > 0 ? m->rows.revs : study->simulate.revs,
                 speeds = floor((m->speed_to - m->speed_from) / m->speed_step + 1e-9) + 1,
                 np = speeds * (double)sweep_points(&m->rows);
    points_memory += np * (double)sizeof(gr_sweep_point_t) + speeds * (2 * 8 * revs + WATERFALL_BYTES);
    const double nm = fmin((double)sys->n_meshes, GR_SWEEP_MAX_MESHES),
                 nb = fmin((double)sys->n_bearings, GR_SWEEP_MAX_BEARINGS);
    record = fmax(record, (revs * spr + 1) * (PROBES_RECORDED + 2 * (nm + nb)) * 8);
    *points += (size_t)np;
    size_t row_dof = n;
    gr_status st = sweep_model_dof(sys, var, &m->rows, n, &row_dof, err);
    if (st != GR_OK)
      return st;
    const double coords = study->solver.reduction == GR_REDUCTION_NONE
                              ? (double)row_dof
                              : fmin((double)row_dof, boundary + REDUCED_MODES);
    integrator =
        fmax(integrator, INTEGRATOR_MATRICES * coords * coords * sizeof(double) +
                             gr_model_build_bytes(row_dof, study->solver.reduction != GR_REDUCTION_NONE));
  }
  /* The unbalance response, after the modes (counted in their stage): one complex dynamic stiffness
   * factored in place, and the response kept for the report: per speed, probe and shaft a complex
   * amplitude, the orbit's semi-axes and sense, and per speed and probe the combined values. */
  double response = 0;
  if (a->response) {
    const double top = a->response_to > 0 ? a->response_to : 1.2 * study->operating.speed_max;
    const double step = a->response_step > 0 ? a->response_step : (top - a->response_from) / 399.0;
    const double ns = step > 0 ? floor((top - a->response_from) / step + 1e-9) + 1 : 1;
    const double np = a->n_response_probes ? (double)a->n_response_probes : 2.0 * (double)sys->n_gears;
    response = ns * ((double)sys->n_shafts * np * (16 + 8 + 8 + 1) + np * 16 + 8);
    out->modes = fmax(out->modes, model + shapes + 2 * n2 + response);
  }
  out->sweeps = a->n_sweeps || (!var && a->n_maps)
                    ? model + shapes + response + points_memory + workers * (record + integrator)
                    : 0;
  out->kept = model + shapes + response + points_memory;
  return GR_OK;
}

gr_status gr_study_model_memory(const gr_study_t *study, gr_study_memory_t *out, gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  memset(out, 0, sizeof *out);
  gr_status st = gr_model_size(sys, &out->size, err);
  if (st != GR_OK)
    return st;
  const size_t n = out->size.n_dof;
  out->libraries = LIBRARIES_BYTES;
  out->build = LIBRARIES_BYTES + gr_model_build_bytes(n, study->solver.reduction != GR_REDUCTION_NONE);
  out->modes = LIBRARIES_BYTES + gr_model_bytes(n) + gr_modal_solve_bytes(n);
  out->kept = gr_model_bytes(n);
  out->peak = fmax(out->build, out->modes);
  out->peak_stage = out->modes >= out->build ? "the modes" : "the model's build";
  return GR_OK;
}

gr_status gr_study_memory(const gr_study_t *study, int jobs, gr_study_memory_t *out, gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  memset(out, 0, sizeof *out);
  gr_status st = gr_model_size(sys, &out->size, err);
  if (st != GR_OK)
    return st;
  case_memory_t base;
  size_t points = 0;
  if ((st = case_memory(study, NULL, out->size.n_dof, jobs, &base, &points, err)) != GR_OK)
    return st;
  out->libraries = LIBRARIES_BYTES;
  out->build = LIBRARIES_BYTES + base.build;
  out->modes = LIBRARIES_BYTES + base.modes;
  out->campbell = LIBRARIES_BYTES + base.campbell;
  out->sweeps = LIBRARIES_BYTES + base.sweeps;
  out->peak = out->build;
  out->peak_stage = "the model's build";
  const double stages[3] = {out->modes, out->campbell, out->sweeps};
  static const char *const names[3] = {"the modes", "the Campbell diagram", "the sweeps"};
  for (int k = 0; k < 3; ++k)
    if (stages[k] > out->peak) {
      out->peak = stages[k];
      out->peak_stage = names[k];
    }
  /* Variants run after the base, which keeps its results; each builds its own model, whose size a
   * variant may change (a longer shaft has more elements). */
  double kept = base.kept;
  for (size_t v = 0; v < study->n_variants && sys->source_file[0]; ++v) {
    const gr_variant_t *var = &study->variants[v];
    gr_config_override_t set[GR_MAX_VARIANT_SETS];
    for (size_t k = 0; k < var->n_set; ++k)
      set[k] = (gr_config_override_t){var->set_key[k], var->set_value[k]};
    gr_model_size_t size = {0}; /* read below only when size_with got as far as counting */
    gr_error_t local;
    gr_error_init(&local);
    st = size_with(sys, set, var->n_set, &size, &local);
    if (st == GR_E_INPUT && size.n_nodes > GR_MAX_MODEL_NODES)
      return gr_error_add(err, st,
                          "%s:%d:%d: error: variants[%zu] '%s': its changes make the model too large: %s",
                          var->src.file, var->src.line, var->src.column, v, var->name, local.text);
    if (st != GR_OK)
      continue; /* gr_config_check_variants reports a variant that does not load */
    case_memory_t c;
    if ((st = case_memory(study, var, size.n_dof, jobs, &c, &points, err)) != GR_OK)
      return st;
    const double peak = LIBRARIES_BYTES + kept + fmax(fmax(c.build, c.modes), fmax(c.campbell, c.sweeps));
    if (peak > out->peak) {
      out->peak = peak;
      out->peak_stage = "a variant";
    }
    kept += c.kept;
  }
  /* The snapshots' time records stay for their figures: every probe at 32 samples per mesh cycle (as
   * the runner raises them) over at most 50 revolutions. */
  if (study->analyses.n_snapshots) {
    double order = 0;
    for (size_t i = 0; i < sys->n_meshes; ++i)
      order = fmax(order, sys->gears[sys->meshes[i].gear1].teeth);
    double spr = study->simulate.samples_per_rev > 4 ? study->simulate.samples_per_rev : 4;
    while (spr < 32 * order && spr < 65536)
      spr *= 2;
    const double probes = 6.0 * sys->n_gears + 3.0 * sys->n_meshes + 3.0 * sys->n_bearings + 2.0;
    const double revs = fmin(study->simulate.revs, 50.0);
    kept += (double)study->analyses.n_snapshots * (revs * spr + 1) * (probes + 1) * sizeof(double);
  }
  out->kept = kept;
  out->sweep_points = points;
  const double pixels = (double)study->render.width * study->render.height;
  out->report =
      LIBRARIES_BYTES + kept + RENDERER_BYTES + RENDERER_PIXEL_BYTES * pixels +
      (study->analyses.n_mode_videos ? pixels * (4.0 * study->render.frames + VIDEO_PIXEL_BYTES) : 0);
  if (out->report > out->peak) {
    out->peak = out->report;
    out->peak_stage = "the report";
  }
  return GR_OK;
}

double gr_study_machine_memory(void) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? 0.9 * (double)pages * (double)page : INFINITY;
}

gr_status gr_study_check_memory(const gr_study_t *study, const gr_study_memory_t *m, double need,
                                const char *what, gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  const gr_budget_t *b = &study->budget;
  const double have = b->memory > 0 ? b->memory : gr_study_machine_memory();
  if (!(need > have))
    return GR_OK;
  char need_s[32], have_s[32];
  gr_format_bytes(need_s, sizeof need_s, need, 1);
  gr_format_bytes(have_s, sizeof have_s, have, 1);
  const gr_model_size_t *z = &m->size;
  /* The model's own stages grow as n^2: when one of them is what does not fit, the element count is
   * what to change; otherwise the sweeps or the pictures are. */
  const bool sweeps = !strcmp(m->peak_stage, "the sweeps"), report = !strcmp(m->peak_stage, "the report");
  const bool model_bound = !sweeps && !report;
  const char *advice = sweeps   ? "fewer points, revolutions or jobs"
                       : report ? "a smaller render size, fewer frames or fewer mode videos"
                                : "a coarser model (fewer nodes: its matrices are dense)";
  if (b->memory > 0)
    return gr_error_add(err, GR_E_INPUT,
                        "%s:%d:%d: error: budget.memory: %s: %s needs about %s (at its peak, %s; a %zu-DOF "
                        "model, %zu sweep points); raise the budget, or use %s",
                        b->memory_src.file, b->memory_src.line, b->memory_src.column, have_s, what, need_s,
                        m->peak_stage, z->n_dof, m->sweep_points, advice);
  if (model_bound && z->blame.line > 0)
    return gr_error_add(
        err, GR_E_INPUT,
        "%s:%d:%d: error: %s: %s: makes a model of %zu nodes (%zu DOF), and %s needs about %s "
        "for it (%s: the matrices are dense); this machine has %s; use %s",
        z->blame.file, z->blame.line, z->blame.column, z->blame_key, z->blame_value, z->n_nodes, z->n_dof,
        what, need_s, m->peak_stage, have_s,
        !strchr(z->blame_key, '.')                            ? "fewer components on it"
        : sys->shafts[z->shaft].segments[z->segment].elements ? "fewer elements"
                                                              : "a longer element_length");
  return gr_error_add(err, GR_E_INPUT,
                      "%s: error: %s needs about %s of memory (at its peak, %s; %zu sweep points) and the "
                      "machine has %s; use %s",
                      sys->source_file, what, need_s, m->peak_stage, m->sweep_points, have_s, advice);
}

/* ---- what needs the model but no computation ---- */

/* A sweep's probe must be one the model records: checked here, at its line, with the closest name,
 * rather than when the sweep's first point asks for it. */
static gr_status check_probe(const gr_system_t *sys, const gr_model_t *model, const gr_sweep_spec_t *s,
                             const char *list, size_t index, gr_error_t *err) {
  if (!s->probe[0])
    return GR_OK;
  gr_probe_t probe;
  gr_error_t local;
  gr_error_init(&local);
  if (gr_probe_lookup(sys, model, s->probe, &probe, &local) == GR_OK)
    return GR_OK;
  gr_probe_t *all = NULL;
  size_t n = 0;
  gr_status st = gr_probes_default(sys, model, &all, &n, err);
  if (st != GR_OK)
    return st;
  char names[1024] = "", near[96] = "";
  size_t o = 0, best = (size_t)-1;
  for (size_t i = 0; i < n; ++i) {
    gr_probe_t both[2] = {all[i]};
    const int k = gr_probe_rate(sys, &all[i], &both[1]) ? 2 : 1;
    for (int j = 0; j < k; ++j) {
      const size_t d = gr_edit_distance(s->probe, both[j].name);
      if (d < best) {
        best = d;
        snprintf(near, sizeof near, "%s", both[j].name);
      }
      if (o < sizeof names)
        o += (size_t)snprintf(names + o, sizeof names - o, "%s%s", o ? ", " : "", both[j].name);
    }
  }
  free(all);
  char hint[160] = "";
  if (near[0] && (best <= 3 || best * 3 <= strlen(s->probe)))
    snprintf(hint, sizeof hint, "did you mean '%s'? ", near);
  const gr_source_t *at = s->probe_src.line ? &s->probe_src : &s->src;
  return gr_error_add(err, GR_E_INPUT,
                      "%s:%d:%d: error: analyses.%s[%zu].probe: %s: no such probe; %s(probes: %s)", at->file,
                      at->line, at->column, list, index, s->probe, hint, names);
}

/* The rk4 step at each snapshot speed: an explicit step beyond the stability limit is refused by the
 * integrator, which would say so only after the modes, the Campbell diagram and the sweeps. */
static gr_status check_snapshot_steps(const gr_study_t *study, const gr_model_t *model, gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  const gr_analyses_t *a = &study->analyses;
  if (study->solver.kind != GR_SOLVER_RK4 || study->solver.allow_unstable_step || !a->n_snapshots)
    return GR_OK;
  const double step =
      study->solver.step > 0 ? study->solver.step : gr_solver_options_default(GR_SOLVER_RK4).step;
  for (size_t i = 0; i < a->n_snapshots; ++i) {
    gr_simulate_request_t req =
        gr_simulate_request_default(study->operating.speed, &study->solver, &study->simulate);
    req.speed = a->snapshots[i];
    req.stability_only = true;
    req.revs = 1; /* nothing is recorded; keeps the sample arrays small */
    gr_simulation_t sim;
    gr_status st = gr_simulate(sys, model, &req, &sim, err);
    const double limit = sim.stats.stability_limit, wmax = sim.stats.omega_max;
    gr_simulation_free(&sim);
    if (st != GR_OK)
      return gr_error_add(err, st,
                          "%s:%d:%d: error: analyses.snapshots[%zu]: the stability of rk4 at this speed "
                          "cannot be checked",
                          a->snapshot_src[i].file, a->snapshot_src[i].line, a->snapshot_src[i].column, i);
    if (limit > 0 && step > limit) {
      const gr_source_t *at = &a->snapshot_src[i];
      return gr_error_add(
          err, GR_E_INPUT,
          "%s:%d:%d: error: analyses.snapshots[%zu]: %.6g rpm: the rk4 step %g s exceeds the "
          "stability limit %.3g s of the model at this speed (its highest mode is %.4g Hz); set "
          "solver.step below %.3g s, or use an implicit solver (newmark, arkode-imex, cvode-bdf)",
          at->file, at->line, at->column, i, a->snapshots[i] * 60 / (2 * GR_PI), step, limit,
          wmax / (2 * GR_PI), limit);
    }
  }
  return GR_OK;
}

gr_status gr_study_check(const gr_study_t *study, const gr_model_t *model, gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  gr_status worst = GR_OK;
  for (size_t i = 0; i < study->analyses.n_sweeps; ++i) {
    const gr_status st = check_probe(sys, model, &study->analyses.sweeps[i], "sweeps", i, err);
    if (st != GR_OK)
      worst = st;
  }
  for (size_t i = 0; i < study->analyses.n_maps; ++i) {
    const gr_status st = check_probe(sys, model, &study->analyses.maps[i].rows, "maps", i, err);
    if (st != GR_OK)
      worst = st;
  }
  if (worst != GR_OK)
    return worst;
  /* A given FRF 'from' above the default 'to' (the model's modes set it): run would fail on it. */
  if (study->analyses.frf && study->analyses.frf_from > 0 && !(study->analyses.frf_to > 0)) {
    double speed, from, to;
    const gr_status st = gr__study_frf_range(study, model, &speed, &from, &to, err);
    if (st != GR_OK)
      return st;
  }
  return check_snapshot_steps(study, model, err);
}
