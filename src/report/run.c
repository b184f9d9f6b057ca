/* `gearrotor run -o OUT`: one study into one report folder. The study module computes (study.h); this
 * file only lays the result out as files: data/ (CSV), fig/ (figures and the assembly picture), video/
 * (mode animations), summary.json, index.html and the JUnit file, in a temporary folder beside the
 * target that is renamed into place when complete. */

#include "gearrotor/study_run.h"

#include "gearrotor/figures.h"
#include "gearrotor/junit.h"
#include "gearrotor/plot.h"
#include "gearrotor/render.h"
#include "gearrotor/report.h"
#include "gearrotor/study.h"
#include "gearrotor/video.h"
#include "report_internal.h"

#include <dirent.h>
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct {
  const gr_run_options_t *opt;
  const char *study_path;
  char *dir;     /* the temporary study folder being written */
  char *journal; /* OUT/.<study>.journal: the sweeps' finished chunks, until the report is in place */
  gr_study_result_t res;
  json_t *timings; /* the report's own stages */
  bool *videos_written;
  double started;
} run_t;

/* Progress on stderr unless --quiet; titles, names and messages in it come from files anyone may write,
 * so they are printed safe. */
#define say(r, ...) GR_SAY_UNLESS((r)->opt->quiet, "run: ", __VA_ARGS__)

static void timing(run_t *r, const char *stage, double t0) {
  json_array_append_new(r->timings,
                        json_pack("{s:s, s:f}", "stage", stage, "seconds", gr_monotonic_seconds() - t0));
}

/* DIR/rel as a new string (paths of any length). */
static char *in_dir(const run_t *r, gr_error_t *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static char *in_dir(const run_t *r, gr_error_t *err, const char *fmt, ...) {
  char rel[1024];
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(rel, sizeof rel, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= sizeof rel) {
    gr_error_add(err, GR_E_INPUT, "run: a file name inside the report is longer than %zu bytes", sizeof rel);
    return NULL;
  }
  return gr_strdup_printf(err, "%s/%s", r->dir, rel);
}

static gr_status make_dir(const char *path, gr_error_t *err) {
  return gr_dir_ensure(path, NULL, err);
}

static gr_status make_sub(const run_t *r, const char *rel, gr_error_t *err) {
  char *p = in_dir(r, err, "%s", rel);
  gr_status st = p ? make_dir(p, err) : GR_E_NOMEM;
  free(p);
  return st;
}

/* ---- data files ---- */

typedef gr_status (*sweep_writer_t)(const char *path, const gr_study_sweep_t *s, gr_error_t *err);

static gr_status write_case_data(const run_t *r, const gr_study_case_t *c, gr_error_t *err) {
  char prefix[GR_NAME_MAX + 16];
  gr__report_case_prefix(c, prefix, sizeof prefix);
  gr_status st = GR_OK;
  if (prefix[0]) {
    char sub[GR_NAME_MAX + 24];
    snprintf(sub, sizeof sub, "data/%.*s", (int)strlen(prefix) - 1, prefix);
    st = make_sub(r, sub, err);
  }
  const gr_study_modal_t *m = &c->modal;
  char *p = NULL;
  if (st == GR_OK && m->have_modes && c->study.analyses.modes) {
    st = (p = in_dir(r, err, "data/%smodes.csv", prefix)) ? gr__report_csv_modes(p, m, err) : GR_E_NOMEM;
    free(p);
  }
  if (st == GR_OK && m->have_campbell) {
    st = (p = in_dir(r, err, "data/%scampbell.csv", prefix)) ? gr__report_csv_campbell(p, &m->campbell, err)
                                                             : GR_E_NOMEM;
    free(p);
    p = NULL;
    if (st == GR_OK)
      st = (p = in_dir(r, err, "data/%scritical-speeds.csv", prefix))
               ? gr__report_csv_critical(p, m, &c->study.system, err)
               : GR_E_NOMEM;
    free(p);
  }
  if (st == GR_OK && c->response.have) {
    st = (p = in_dir(r, err, "data/%sresponse.csv", prefix))
             ? gr__report_csv_response(p, &c->response, &c->study.system, err)
             : GR_E_NOMEM;
    free(p);
    p = NULL;
  }
  if (st == GR_OK && m->have_campbell) {
    st = (p = in_dir(r, err, "data/%sstability.csv", prefix)) ? gr__report_csv_stability(p, &m->campbell, err)
                                                              : GR_E_NOMEM;
    free(p);
    p = NULL;
  }
  if (st == GR_OK && c->frf.have) {
    st = (p = in_dir(r, err, "data/%sfrf.csv", prefix)) ? gr__report_csv_frf(p, &c->frf, err) : GR_E_NOMEM;
    free(p);
    p = NULL;
  }
  if (st == GR_OK && c->ucs.have) {
    st = (p = in_dir(r, err, "data/%sucs.csv", prefix))
             ? gr__report_csv_ucs(p, &c->ucs, &c->study.system, err)
             : GR_E_NOMEM;
    free(p);
    p = NULL;
  }
  static const struct {
    const char *suffix;
    sweep_writer_t write;
  } files[] = {{"points", gr__report_csv_sweep_points},
               {"poincare", gr__report_csv_sweep_poincare},
               {"waterfall", gr__report_csv_sweep_waterfall}};
  if (st == GR_OK) {
    st = (p = in_dir(r, err, "data/%sgear_loads.csv", prefix)) ? gr__report_csv_gear_loads(p, c, err)
                                                               : GR_E_NOMEM;
    free(p);
    p = NULL;
  }
  for (size_t i = 0; st == GR_OK && i < c->n_sweeps; ++i) {
    const gr_study_sweep_t *s = &c->sweeps[i];
    for (size_t f = 0; st == GR_OK && f < sizeof files / sizeof files[0]; ++f) {
      st = (p = in_dir(r, err, "data/%ssweep-%s-%s.csv", prefix, s->spec->name, files[f].suffix))
               ? files[f].write(p, s, err)
               : GR_E_NOMEM;
      free(p);
    }
    if (st == GR_OK && s->have_orbits) {
      st = (p = in_dir(r, err, "data/%ssweep-%s-orbits.csv", prefix, s->spec->name))
               ? gr__report_continuation_csv(p, &s->orbits, s->display_scale,
                                             !strcmp(s->sweep.unit, "m") ? 1e6 : 1, err)
               : GR_E_NOMEM;
      free(p);
    }
  }
  for (size_t i = 0; st == GR_OK && i < c->n_maps; ++i) {
    st = (p = in_dir(r, err, "data/%smap-%s.csv", prefix, c->maps[i].spec->rows.name))
             ? gr_figures_map_csv(&c->maps[i], p, err)
             : GR_E_NOMEM;
    free(p);
    p = NULL;
  }
  return st;
}

/* ---- the assembly picture and the mode videos ---- */

static void frame_size(const gr_study_t *study, int *w, int *h) {
  *w = study->render.width ? study->render.width : 1280;
  *h = study->render.height ? study->render.height : 720;
}

static gr_status render_assembly(run_t *r, gr_error_t *err) {
  const gr_study_case_t *c = &r->res.base;
  int w, h;
  frame_size(&c->study, &w, &h);
  gr_render_scene_t *scene = NULL;
  gr_renderer_t *renderer = NULL;
  unsigned char *rgba = NULL;
  char *path = NULL;
  double *zero = gr_calloc(c->model.n_dof, sizeof *zero, err);
  gr_status st = zero ? gr_render_scene_build(&c->study.system, &c->model, NULL, &scene, err) : GR_E_NOMEM;
  if (st == GR_OK)
    st = gr_renderer_create(w, h, &renderer, err);
  if (st == GR_OK && !(rgba = malloc((size_t)w * (size_t)h * 4)))
    st = gr_error_add(err, GR_E_NOMEM, "run: out of memory for a %dx%d frame", w, h);
  if (st == GR_OK) {
    gr_render_frame_options_t o = {.view = GR_VIEW_ISO, .scale = 1, .no_ghost = true, .no_overlay = true};
    st = gr_renderer_draw(renderer, scene, zero, &o, rgba, err);
  }
  if (st == GR_OK)
    st =
        (path = in_dir(r, err, "fig/assembly.png")) ? gr_render_write_png(path, w, h, rgba, err) : GR_E_NOMEM;
  GR_FREE_ALL(path, rgba, zero);
  gr_renderer_free(renderer);
  gr_render_scene_free(scene);
  return st;
}

typedef struct {
  gr_video_t *video;
  const char *poster;
  int width, height;
} video_sink_t;

/* Every frame into the video; the first also as the poster the page shows before playing. */
static gr_status video_frame(void *user, size_t frame, const unsigned char *rgba,
                             const gr_render_frame_info_t *info, gr_error_t *err) {
  (void)info;
  video_sink_t *s = user;
  gr_status st = GR_OK;
  if (frame == 0)
    st = gr_render_write_png(s->poster, s->width, s->height, rgba, err);
  if (st == GR_OK)
    st = gr_video_write_rgba(s->video, rgba, (size_t)s->width * 4, err);
  return st;
}

gr_status gr__report_mode_video(const gr_study_t *study, const gr_model_t *model, const gr_modes_t *modes,
                                size_t k, const char *caption, const char *video_path,
                                const char *poster_path, gr_render_frame_sink_fn observe, void *observer,
                                gr_error_t *err) {
  const gr_system_t *sys = &study->system;
  int w, h;
  frame_size(study, &w, &h);
  const int frames = study->render.frames ? study->render.frames : 48,
            fps = study->render.fps ? study->render.fps : 24;
  const size_t n = model->n_dof, n_path = 96;
  gr_render_scene_t *scene = NULL;
  gr_renderer_t *renderer = NULL;
  gr_video_t *video = NULL;
  size_t nodes[256];
  const size_t n_nodes = gr_render_orbit_nodes(sys, model, nodes, sizeof nodes / sizeof nodes[0]);
  double *x = gr_calloc((size_t)frames * n, sizeof *x, err);
  double *path = gr_calloc(n_nodes * n_path * 3 + 1, sizeof *path, err);
  gr_status st = x && path ? gr_render_scene_build(sys, model, NULL, &scene, err) : GR_E_NOMEM;
  if (st == GR_OK)
    st = gr_renderer_create(w, h, &renderer, err);
  for (int f = 0; st == GR_OK && f < frames; ++f)
    gr_render_mode_dofs(modes, k, 2 * GR_PI * f / frames, x + (size_t)f * n);
  if (st == GR_OK)
    gr_render_mode_orbits(modes, k, nodes, n_nodes, n_path, path);
  const gr_video_options_t vo = {.width = w, .height = h, .fps = fps};
  if (st == GR_OK && video_path)
    st = gr_video_open(video_path, &vo, &video, err);
  const gr_render_orbits_t orbits = {n_nodes, nodes, n_path, path};
  const gr_render_animation_options_t ao = {.view = GR_VIEW_ISO,
                                            .title = sys->title,
                                            .caption = caption,
                                            .frame_counter = false,
                                            .orbits = n_nodes ? &orbits : NULL};
  video_sink_t sink = {video, poster_path, w, h};
  if (st == GR_OK)
    st = gr_render_animate(renderer, scene, x, (size_t)frames, &ao, observe ? observe : video_frame,
                           observe ? observer : &sink, err);
  if (video) {
    if (st == GR_OK)
      st = gr_video_close(video, err);
    else
      gr_video_abort(video);
  }
  free(x);
  free(path);
  gr_renderer_free(renderer);
  gr_render_scene_free(scene);
  return st;
}

static gr_status mode_videos(run_t *r, gr_error_t *err) {
  const gr_study_case_t *c = &r->res.base;
  const gr_analyses_t *a = &c->study.analyses;
  const gr_modes_t *modes = &c->modal.modes;
  if (!c->modal.have_modes || !a->modes)
    return GR_OK;
  if (!(r->videos_written = gr_calloc(modes->n_modes ? modes->n_modes : 1, sizeof *r->videos_written, err)))
    return GR_E_NOMEM;
  const double t0 = gr_monotonic_seconds();
  gr_status st = GR_OK;
  for (size_t v = 0; st == GR_OK && v < a->n_mode_videos; ++v) {
    const gr_mode_t *md = gr_modes_find(modes, (size_t)a->mode_videos[v]);
    if (!md) {
      say(r, "mode video %d: the model has no flexible mode of that number", a->mode_videos[v]);
      continue;
    }
    const size_t k = (size_t)(md - modes->modes);
    char caption[240];
    snprintf(caption, sizeof caption, "Mode %zu: %.2f Hz, %s whirl, %s, zeta = %.4f (at %.0f rpm)",
             md->number, md->f_hz, gr_whirl_name(md->whirl), gr_mode_kind_name(md->kind), md->zeta,
             c->modal.speed * GR_RPM_PER_RAD_S);
    say(r, "mode video %zu (%.2f Hz)", md->number, md->f_hz);
    char *video = in_dir(r, err, "video/mode-%zu.mp4", md->number);
    char *poster = in_dir(r, err, "fig/mode-%zu.png", md->number);
    st = video && poster
             ? gr__report_mode_video(&c->study, &c->model, modes, k, caption, video, poster, NULL, NULL, err)
             : GR_E_NOMEM;
    r->videos_written[k] = st == GR_OK;
    free(video);
    free(poster);
  }
  timing(r, "mode videos", t0);
  return st;
}

/* ---- figures ---- */

static gr_status campbell_figures(run_t *r, gr_error_t *err) {
  const gr_study_case_t *base = &r->res.base;
  const gr_study_modal_t *m = &base->modal;
  if (!m->have_campbell)
    return GR_OK;
  const double t0 = gr_monotonic_seconds();
  const size_t n_cases = 1 + r->res.n_variants;
  gr_figure_campbell_case_t *cases = gr_calloc(n_cases, sizeof *cases, err);
  if (!cases)
    return GR_E_NOMEM;
  cases[0] = (gr_figure_campbell_case_t){base->name, &m->campbell, m->separation};
  size_t n = 1;
  for (size_t v = 0; v < r->res.n_variants; ++v)
    if (r->res.variants[v].modal.have_campbell)
      cases[n++] = (gr_figure_campbell_case_t){r->res.variants[v].name, &r->res.variants[v].modal.campbell,
                                               r->res.variants[v].modal.separation};
  char title[300];
  snprintf(title, sizeof title, "Campbell diagram of %s", base->study.system.name);
  gr_figure_campbell_options_t o = {m->n_min, m->n_max, 0, title};
  char *path = in_dir(r, err, "fig/campbell");
  gr_status st = path ? gr_figures_campbell(path, &base->study.system, cases, n, &o, err) : GR_E_NOMEM;
  free(path);
  /* The shaft orders (1X, 2X) live far below the mesh orders: a second figure up to the highest of
   * them over the diagram, so the crossings that API 684 judges are not squeezed onto the axis. */
  double f_shaft = 0;
  for (size_t e = 0; e < m->campbell.n_excitations; ++e)
    if (m->campbell.excitations[e].kind == GR_EXCITATION_SHAFT)
      f_shaft = fmax(f_shaft, m->campbell.excitations[e].order * m->to / (2 * GR_PI));
  if (st == GR_OK && f_shaft > 0) {
    snprintf(title, sizeof title, "Campbell diagram of %s: the shaft orders", base->study.system.name);
    o.frequency_max_hz = 1.15 * f_shaft;
    st = (path = in_dir(r, err, "fig/campbell-shaft-orders"))
             ? gr_figures_campbell(path, &base->study.system, cases, n, &o, err)
             : GR_E_NOMEM;
    free(path);
  }
  free(cases);
  timing(r, "Campbell figures", t0);
  return st;
}

/* The base's unbalance response: the amplitude and phase against speed (the variants' numbers are in
 * their tables and data files). */
static gr_status response_figures(run_t *r, gr_error_t *err) {
  const gr_study_case_t *base = &r->res.base;
  const gr_study_response_t *u = &base->response;
  if (!u->have || u->r.n_speeds < 2)
    return GR_OK;
  const double t0 = gr_monotonic_seconds();
  const gr_system_t *sys = &base->study.system;
  const char **shafts = gr_calloc(u->r.n_components + 1, sizeof *shafts, err);
  if (!shafts)
    return GR_E_NOMEM;
  for (size_t c = 0; c < u->r.n_components; ++c)
    shafts[c] = u->r.component_shaft[c] < sys->n_shafts ? sys->shafts[u->r.component_shaft[c]].name : "?";
  const gr_figure_response_t fig = {.r = &u->r,
                                    .probes = u->probes,
                                    .peaks = u->peaks,
                                    .n_peaks = u->n_peaks,
                                    .peaks_cap = GR_STUDY_RESPONSE_PEAKS,
                                    .shaft_names = shafts,
                                    .range_from = u->range_from,
                                    .range_to = u->range_to};
  char *a = in_dir(r, err, "fig/response"), *b = in_dir(r, err, "fig/response-phase");
  gr_status st = a && b ? gr_figures_response(a, b, sys, &fig, err) : GR_E_NOMEM;
  GR_FREE_ALL(a, b);
  if (st == GR_OK && u->r.n_bearings) {
    char *c = in_dir(r, err, "fig/response-bearings");
    st = c ? gr_figures_response_bearings(c, sys, &fig, err) : GR_E_NOMEM;
    free(c);
  }
  for (size_t p = 0; st == GR_OK && p < u->r.n_probes; ++p) {
    char fb[GR_NAME_MAX + 64];
    gr__report_polar_base(u->probes[p].name, fb, sizeof fb);
    char *c = in_dir(r, err, "%s", fb);
    st = c ? gr_figures_response_polar(c, sys, &fig, p, err) : GR_E_NOMEM;
    free(c);
  }
  free(shafts);
  timing(r, "unbalance response figures", t0);
  return st;
}

/* The base's linear analyses beside the unbalance response: stability against speed (from the
 * Campbell diagram), the FRF and the undamped critical-speed map. */
static gr_status linear_figures(run_t *r, gr_error_t *err) {
  const gr_study_case_t *base = &r->res.base;
  const gr_system_t *sys = &base->study.system;
  const double t0 = gr_monotonic_seconds();
  gr_status st = GR_OK;
  char *a = NULL, *b = NULL;
  if (base->modal.have_campbell && base->modal.campbell.n_speeds >= 2 && base->modal.campbell.n_tracks) {
    double limit = NAN;
    for (size_t i = 0; i < base->study.n_criteria; ++i)
      if (base->study.criteria[i].kind == GR_CRITERION_MIN_LOG_DEC)
        limit = isnan(limit) ? base->study.criteria[i].limit : fmax(limit, base->study.criteria[i].limit);
    bool *pick = gr_calloc(base->modal.campbell.n_tracks, sizeof *pick, err);
    if (!pick)
      return GR_E_NOMEM;
    gr__report_stability_pick(&base->modal, pick);
    const gr_figure_stability_t fig = {.stability = base->modal.stability,
                                       .draw = pick,
                                       .range_from = base->modal.n_min,
                                       .range_to = base->modal.n_max,
                                       .limit = limit};
    st = (a = in_dir(r, err, "fig/stability"))
             ? gr_figures_stability(a, sys, &base->modal.campbell, &fig, err)
             : GR_E_NOMEM;
    GR_FREE_ALL(a, pick);
    a = NULL;
  }
  const gr_study_frf_t *f = &base->frf;
  if (st == GR_OK && f->have && f->frf.n >= 2) {
    char title[3 * 96 + GR_NAME_MAX + 96];
    snprintf(title, sizeof title, "%s %s → %s at %.0f rpm: %s", gr_frf_kind_name(f->kind), f->in.name,
             f->out.name, f->frf.speed * GR_RPM_PER_RAD_S, sys->name);
    const gr_figure_frf_t fig = {f->kind, f->unit, f->log_grid, title};
    a = in_dir(r, err, "fig/frf");
    b = in_dir(r, err, "fig/frf-phase");
    st = a && b ? gr_figures_frf(a, b, &f->frf, &fig, err) : GR_E_NOMEM;
    GR_FREE_ALL(a, b);
    a = b = NULL;
  }
  const gr_study_ucs_t *u = &base->ucs;
  if (st == GR_OK && u->have && u->n_shafts && u->maps[0].n_k >= 2) {
    st = (a = in_dir(r, err, "fig/ucs"))
             ? gr_figures_ucs(a, sys, base->model.driver_shaft, u->maps, u->built, u->n_shafts,
                              base->study.operating.speed_min, base->study.operating.speed_max, NULL, err)
             : GR_E_NOMEM;
    free(a);
  }
  timing(r, "stability, FRF and critical-speed map figures", t0);
  return st;
}

static double display_value(const gr_sweep_figure_axis_t *axis, double value) {
  return value * *(const double *)axis->user;
}

static gr_status sweep_figures(run_t *r, gr_error_t *err) {
  const gr_study_case_t *c = &r->res.base;
  const double t0 = gr_monotonic_seconds();
  const gr_sweep_t *overlays[GR_MAX_VARIANTS];
  const char *names[GR_MAX_VARIANTS];
  gr_status st = GR_OK;
  for (size_t i = 0; st == GR_OK && i < c->n_sweeps; ++i) {
    const gr_study_sweep_t *s = &c->sweeps[i];
    size_t n_over = 0;
    for (size_t v = 0; v < r->res.n_variants && n_over < GR_MAX_VARIANTS; ++v)
      if (i < r->res.variants[v].n_sweeps) {
        overlays[n_over] = &r->res.variants[v].sweeps[i].sweep;
        names[n_over++] = r->res.variants[v].name;
      }
    char label[320];
    snprintf(label, sizeof label, "%s", s->speed ? "driver speed <i>n</i> (rpm)" : s->spec->param);
    const gr_sweep_figure_axis_t axis = {.label = label,
                                         .step = s->step_display,
                                         .is_speed = s->speed,
                                         .display = display_value,
                                         .user = &s->display_scale,
                                         .orbits = s->have_orbits ? &s->orbits : NULL,
                                         .overlays = overlays,
                                         .overlay_names = names,
                                         .n_overlays = n_over,
                                         .base_name = c->name};
    double orders[3] = {1, 0, 0};
    const char *order_names[3] = {"1X", "driven 1X", "mesh"};
    size_t n_orders = 1;
    for (size_t sh = 0; sh < c->model.n_shafts && n_orders < 2; ++sh)
      if (sh != c->model.driver_shaft)
        orders[n_orders++] = fabs(c->model.spin_ratio[sh]);
    if (c->model.n_meshes)
      orders[n_orders++] = c->model.meshes[0].order;
    char rel[GR_NAME_MAX + 16];
    snprintf(rel, sizeof rel, "fig/sweep-%s", s->spec->name);
    char *dir = in_dir(r, err, "%s", rel);
    st = dir ? make_dir(dir, err) : GR_E_NOMEM;
    if (st == GR_OK)
      st = gr_figures_sweep(&s->sweep, 1, &axis, orders, order_names, n_orders, dir, err);
    if (st == GR_OK && s->speed) {
      /* The gear loads of the base case alone: K_v beside ISO 6336, forces, separation. */
      const gr_sweep_figure_axis_t alone = {.label = label,
                                            .step = s->step_display,
                                            .is_speed = true,
                                            .display = display_value,
                                            .user = &s->display_scale};
      gr_figure_kv_iso_t iso[GR_SWEEP_MAX_MESHES];
      for (size_t m = 0; m < GR_SWEEP_MAX_MESHES; ++m) {
        const gr_study_kv_iso_t *k = &s->kv_iso[m];
        iso[m] = (gr_figure_kv_iso_t){.speed = k->speed,
                                      .kv = k->kv,
                                      .n = k->have ? GR_STUDY_KV_GRID : 0,
                                      .resonance_speed = k->resonance_speed,
                                      .n_s = k->n_s,
                                      .grade = GR_STUDY_KV_GRADE};
      }
      st = gr_figures_gear_loads(&s->sweep, &alone, iso, dir, err);
    }
    free(dir);
  }
  timing(r, "sweep figures", t0);
  return st;
}

/* The base case's maps (a variant's are in its data, not drawn). */
static gr_status map_figures(run_t *r, gr_error_t *err) {
  const gr_study_case_t *c = &r->res.base;
  const double t0 = gr_monotonic_seconds();
  gr_status st = GR_OK;
  for (size_t i = 0; st == GR_OK && i < c->n_maps; ++i) {
    const gr_study_map_t *m = &c->maps[i];
    char *fig = in_dir(r, err, "fig/map-%s", m->spec->rows.name),
         *lambda = in_dir(r, err, "fig/map-%s-lambda1", m->spec->rows.name);
    st = fig && lambda ? gr_figures_map(m, fig, gr_figures_map_has_lambda(m) ? lambda : NULL, err)
                       : GR_E_NOMEM;
    GR_FREE_ALL(fig, lambda);
  }
  timing(r, "map figures", t0);
  return st;
}

static gr_status snapshot_figures(run_t *r, gr_error_t *err) {
  const gr_study_case_t *c = &r->res.base;
  gr_status st = GR_OK;
  for (size_t i = 0; st == GR_OK && i < r->res.n_snapshots; ++i) {
    const gr_study_snapshot_t *s = &r->res.snapshots[i];
    const double t0 = gr_monotonic_seconds();
    char *fig = in_dir(r, err, "fig/snap-%.0f", s->speed * GR_RPM_PER_RAD_S),
         *data = in_dir(r, err, "data/snap-%.0f", s->speed * GR_RPM_PER_RAD_S);
    st = fig && data ? make_dir(fig, err) : GR_E_NOMEM;
    if (st == GR_OK)
      st = make_dir(data, err);
    if (st == GR_OK)
      st = gr_figures_snapshot(&c->study.system, &c->model, &s->sim, s->probe, s->rate, s->speed,
                               s->samples_per_rev, fig, data, err);
    free(fig);
    free(data);
    timing(r, "snapshot figures", t0);
  }
  return st;
}

/* ---- criteria as JUnit ---- */

static gr_status write_junit(const run_t *r, gr_error_t *err) {
  if (!r->opt->junit_path)
    return GR_OK;
  const gr_study_result_t *res = &r->res;
  gr_junit_case_t *cases = gr_calloc(res->n_criteria ? res->n_criteria : 1, sizeof *cases, err);
  char(*classnames)[2 * GR_NAME_MAX + 16] = gr_calloc(1 + res->n_variants, sizeof *classnames, err);
  if (!cases || !classnames) {
    free(cases);
    free(classnames);
    return GR_E_NOMEM;
  }
  size_t n = 0;
  for (size_t k = 0; k <= res->n_variants; ++k) {
    const gr_study_case_t *c = k == 0 ? &res->base : &res->variants[k - 1];
    /* One class per case, so a CI page groups the variant's checks under its name. */
    if (k == 0)
      snprintf(classnames[k], sizeof classnames[k], "gearrotor.%s", res->base.name);
    else
      snprintf(classnames[k], sizeof classnames[k], "gearrotor.%s.%s", res->base.name, c->name);
    for (size_t i = 0; i < c->n_criteria && n < res->n_criteria; ++i)
      cases[n++] = (gr_junit_case_t){c->criteria[i].name,     classnames[k],         c->criteria[i].passed,
                                     c->criteria[i].measured, c->criteria[i].detail, c->criteria[i].seconds};
  }
  gr_status st =
      gr_junit_write(r->opt->junit_path, res->base.name, cases, n, gr_monotonic_seconds() - r->started, err);
  free(cases);
  free(classnames);
  return st;
}

/* ---- the folder ---- */

static gr_status write_all(run_t *r, gr_run_result_t *out, gr_error_t *err) {
  static const char *const subs[] = {"fig", "data", "video"};
  gr_status st = gr_dir_ensure(r->dir, NULL, err);
  for (size_t i = 0; st == GR_OK && i < sizeof subs / sizeof subs[0]; ++i)
    st = make_sub(r, subs[i], err);
  if (st == GR_OK)
    st = write_case_data(r, &r->res.base, err);
  for (size_t v = 0; st == GR_OK && v < r->res.n_variants; ++v)
    st = write_case_data(r, &r->res.variants[v], err);
  double t0 = gr_monotonic_seconds();
  if (st == GR_OK) {
    say(r, "assembly picture");
    st = render_assembly(r, err);
    timing(r, "assembly picture", t0);
  }
  if (st == GR_OK)
    st = mode_videos(r, err);
  if (st == GR_OK)
    st = campbell_figures(r, err);
  if (st == GR_OK)
    st = response_figures(r, err);
  if (st == GR_OK)
    st = linear_figures(r, err);
  if (st == GR_OK)
    st = sweep_figures(r, err);
  if (st == GR_OK)
    st = map_figures(r, err);
  if (st == GR_OK)
    st = snapshot_figures(r, err);
  if (st != GR_OK)
    return st;
  const gr__summary_info_t info = {.study_path = r->study_path,
                                   .version = r->opt->version,
                                   .commit = r->opt->commit,
                                   .threads = r->opt->jobs,
                                   .mpi_ranks = gr_dist_size(r->opt->dist),
                                   .wall_seconds = gr_monotonic_seconds() - r->started,
                                   .report_timings = r->timings,
                                   .videos_written = r->videos_written};
  json_t *summary = gr__report_summary(&r->res, &info, r->dir);
  char *path = in_dir(r, err, "summary.json");
  if (!summary || !path)
    st = GR_E_NOMEM;
  else if (json_dump_file(summary, path, JSON_INDENT(2) | JSON_REAL_PRECISION(10) | JSON_SORT_KEYS) != 0)
    st = gr_error_add(err, GR_E_IO, "run: %s: cannot write", path);
  free(path);
  if (st == GR_OK)
    st = gr_report_write(summary, r->opt->templates_dir, r->dir, err);
  json_decref(summary);
  if (st == GR_OK)
    st = write_junit(r, err);
  out->n_criteria = r->res.n_criteria;
  out->n_failed = r->res.n_failed;
  out->passed = r->res.passed;
  out->n_failed_points = r->res.failed_points;
  return st;
}

/* The temporary folders (NAME.tmp-XXXXXX, and NAME.old-* of older versions) that runs of this study
 * left when they were killed. Called only while this run holds the study's lock: no other run of the
 * study is writing anywhere, on this host or another, so every such folder is abandoned. */
static void remove_abandoned(const char *out_root, const char *name) {
  DIR *d = opendir(out_root);
  if (!d)
    return;
  const size_t n = strlen(name);
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    const char *rest = e->d_name + n;
    if (strncmp(e->d_name, name, n) != 0 ||
        (strncmp(rest, ".tmp-", 5) != 0 && strncmp(rest, ".old-", 5) != 0))
      continue;
    char *path = gr_strdup_printf(NULL, "%s/%s", out_root, e->d_name);
    struct stat ls;
    if (path && lstat(path, &ls) == 0 && S_ISDIR(ls.st_mode))
      gr_dir_remove_tree(path);
    free(path);
  }
  closedir(d);
}

/* What may be replaced at OUT/<study>: an earlier report (its summary.json says so), or an empty
 * folder. Anything else there is someone's data. */
static bool empty_entry(const char *name, void *user) {
  (void)name;
  (void)user;
  return false;
}

static bool report_folder(const char *dir, void *user) {
  (void)user;
  char *path = gr_strdup_printf(NULL, "%s/summary.json", dir);
  char *text = NULL;
  size_t len = 0;
  const bool ours = path && gr_read_file(path, 1u << 26, 0, &text, &len, NULL) == GR_OK &&
                    strstr(text, "\"gearrotor-summary/");
  free(text);
  free(path);
  return ours || gr_dir_holds_only(dir, empty_entry, NULL);
}

void gr_run_result_free(gr_run_result_t *result) {
  if (!result)
    return;
  free(result->study_dir);
  result->study_dir = NULL;
}

gr_status gr_study_run(const char *study_path, const gr_run_options_t *options, gr_run_result_t *result,
                       gr_error_t *err) {
  memset(result, 0, sizeof *result);
  result->passed = true;
  run_t *r = calloc(1, sizeof *r);
  if (!r)
    return gr_error_add(err, GR_E_NOMEM, "run: out of memory");
  r->opt = options;
  r->study_path = study_path;
  r->started = gr_monotonic_seconds();
  gr_status st = gr_study_load_with(study_path, options->set, options->n_set, &r->res, err);
  /* The templates are used last; a broken one must not cost the whole run. */
  if (st == GR_OK && (st = gr_report_check_templates(options->templates_dir, err)) == GR_OK)
    st = gr_report_check_meshes(&r->res.base.study.system, &r->res.base.model, err);
  if (st != GR_OK) {
    gr_study_result_free(&r->res);
    free(r);
    return st;
  }
  const char *name = r->res.base.study.system.name;
  bool created_root = false;
  char *target = NULL, *lock_path = NULL;
  gr_lock_t lock = {.fd = -1};
  /* OUT may be anything the user names; a link to a folder there is the user's choice and is followed. */
  st = options->out_root && options->out_root[0]
           ? GR_OK
           : gr_error_add(err, GR_E_INPUT, "run: the output folder (-o) is empty");
  if (st == GR_OK && mkdir(options->out_root, 0777) == 0)
    created_root = true;
  else if (st == GR_OK && errno != EEXIST)
    st = errno == ENOENT ? gr_error_add(err, GR_E_IO,
                                        "run: %s: cannot create the output folder: the folder that "
                                        "would hold it does not exist (-o makes one level only)",
                                        options->out_root)
                         : gr_error_add(err, GR_E_IO, "run: %s: cannot create the output folder (%s)",
                                        options->out_root, strerror(errno));
  if (st == GR_OK) {
    target = gr_strdup_printf(err, "%s/%s", options->out_root, name);
    r->journal = gr_strdup_printf(err, "%s/.%s.journal", options->out_root, name);
    lock_path = gr_strdup_printf(err, "%s/.%s.lock", options->out_root, name);
    st = target && r->journal && lock_path ? GR_OK : GR_E_NOMEM;
  }
  if (st == GR_OK)
    st = gr_lock_take(lock_path, &lock, err);
  if (st == GR_OK && (st = gr_dir_make_temp(target, &r->dir, err)) == GR_OK) {
    result->study_dir = gr_strdup_printf(err, "%s", target);
    remove_abandoned(options->out_root, name);
    /* a link planted where the journal goes is refused before anything is computed */
    struct stat js;
    if (lstat(r->journal, &js) == 0 && !S_ISDIR(js.st_mode))
      st = gr_error_add(err, GR_E_IO, "run: %s: is not a folder (a link?): move it away", r->journal);
  }
  if (st == GR_OK) {
    r->timings = json_array();
    /* Say before the first sweep point, not after an hour, that the run will not fit. */
    st = gr_report_check_budget(&r->res.base.study, options->jobs > 0 ? options->jobs : 1, options->out_root,
                                err);
  }
  if (st == GR_OK) {
    const gr_study_options_t so = {.quiet = options->quiet,
                                   .jobs = options->jobs,
                                   .dist = options->dist,
                                   .journal = r->journal,
                                   .resume = options->resume,
                                   .interrupt = options->interrupt,
                                   .set = options->set,
                                   .n_set = options->n_set};
    st = gr_study_compute(study_path, &so, &r->res, err);
  }
  const bool computed = st == GR_OK;
  if (st == GR_OK)
    st = write_all(r, result, err);
  /* An hour of sweeps must not be lost to a full disk at the end: the journal stays for a resume. */
  struct stat js;
  if (st != GR_OK && computed && r->journal && stat(r->journal, &js) == 0 && S_ISDIR(js.st_mode))
    gr_error_add(
        err, st,
        "run: the computed sweep chunks are kept in %s; once the report can be written, run again with "
        "--resume to finish without computing them again",
        r->journal);
  if (st == GR_OK && (st = gr_dir_put(r->dir, target, report_folder, NULL, err)) == GR_OK)
    gr_sweep_journal_remove(
        r->journal); /* the report is in place: the chunks kept for a resume have served */
  result->n_failed_points = r->res.failed_points;
  if (st != GR_OK && r->dir)
    gr_dir_remove_tree(r->dir);
  gr_lock_release(&lock);
  if (st != GR_OK && created_root)
    rmdir(options->out_root); /* only if empty: a failed run leaves no folder it made */
  if (st != GR_OK)
    gr_run_result_free(result);
  result->wall_seconds = gr_monotonic_seconds() - r->started;
  GR_FREE_ALL(target, lock_path, r->dir, r->journal, r->videos_written);
  json_decref(r->timings);
  gr_study_result_free(&r->res);
  free(r);
  return st;
}
