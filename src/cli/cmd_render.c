/* gearrotor render: PNG frames and MP4 animations of mode shapes and operating deflection shapes. */
#include "args.h"
#include "cli.h"
#include "gearrotor/modal.h"
#include "gearrotor/render.h"
#include "gearrotor/simulate.h"
#include "gearrotor/video.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static bool ends_with(const char *s, const char *suffix) {
  const size_t n = strlen(s), k = strlen(suffix);
  return n >= k && strcmp(s + n - k, suffix) == 0;
}

static int parse_size(const char *text, render_args_t *a) {
  char *end = NULL;
  errno = 0;
  const long w = strtol(text, &end, 10);
  long h = 0;
  bool ok = end != text && (*end == 'x' || *end == 'X') && errno == 0;
  if (ok) {
    const char *p = end + 1;
    h = strtol(p, &end, 10);
    ok = end != p && *end == '\0' && errno == 0;
  }
  if (!ok)
    return gr_cli_usage_error("render", "--size: '%s': expected WIDTHxHEIGHT in pixels, e.g. 1280x720", text);
  if (w < GR_RENDER_SIZE_MIN || h < GR_RENDER_SIZE_MIN || w > GR_RENDER_SIZE_MAX || h > GR_RENDER_SIZE_MAX)
    return gr_cli_usage_error("render", "--size: '%s': each side must be %d to %d pixels", text,
                              GR_RENDER_SIZE_MIN, GR_RENDER_SIZE_MAX);
  if (w % 2 || h % 2)
    return gr_cli_usage_error("render", "--size: '%s': width and height must be even (H.264 yuv420p)", text);
  a->width = (int)w;
  a->height = (int)h;
  a->have_size = true;
  return 0;
}

/* The values that need their own check: the speed, the size and the view. */
static int take(void *user, gr_opt_id id, const char *opt, const gr_cli_value_t *v) {
  render_args_t *a = user;
  if (id == GR_OPT_SIZE)
    return parse_size(v->text, a);
  if (id == GR_OPT_VIEW) {
    if (!gr_view_parse(v->text, &a->view))
      return gr_cli_usage_error("render", "%s: unknown view '%s'; allowed: iso, front, side, axial", opt,
                                v->text);
    a->have_view = true;
    return 0;
  }
  if (!(v->number > 0)) /* --speed */
    return gr_cli_usage_error("render", "%s: '%s': the operating deflection needs a speed > 0", opt, v->text);
  a->speed = v->number;
  a->have_speed = true;
  return 0;
}

static int parse_args(int argc, char **argv, render_args_t *a) {
  *a = (render_args_t){0};
  const int rc = gr_cli_parse(&gr_cli_render_spec, argc, argv, &a->c, take, a);
  if (rc != 0)
    return rc;
  if (a->have_mode == a->have_speed)
    return gr_cli_usage_error("render", "give exactly one of --mode N and --speed RPM");
  if (!a->out)
    return gr_cli_usage_error("render", "--out PATH is required (PATH.png or PATH.mp4)");
  if (ends_with(a->out, ".mp4"))
    a->video = true;
  else if (!ends_with(a->out, ".png"))
    return gr_cli_usage_error("render", "--out '%s': the file name must end in .png or .mp4", a->out);
  if (a->keep_frames && !a->video)
    return gr_cli_usage_error("render", "--keep-frames needs an .mp4 output");
  if (a->have_transient && !a->have_speed)
    return gr_cli_usage_error("render", "--transient-revs applies to --speed only");
  if (a->have_fps && !a->video)
    return gr_cli_usage_error("render", "--fps needs an .mp4 output");
  return 0;
}

/* The study's render section fills in what the command line left out. */
static void apply_study(const gr_render_options_t *r, render_args_t *a) {
  if (!a->have_size) {
    a->width = r->width;
    a->height = r->height;
  }
  if (!a->have_view && !gr_view_parse(r->view, &a->view))
    a->view = GR_VIEW_ISO; /* the loader admits only gr_view_name's spellings */
  if (!a->have_frames)
    a->frames = r->frames;
  if (!a->have_fps)
    a->fps = r->fps;
  if (!a->have_scale && r->exaggeration > 0) {
    a->scale = r->exaggeration;
    a->have_scale = true;
  }
}

/* Points per orbit of a mode: smooth at 1280x720 for any frame count. */
enum { MODE_ORBIT_POINTS = 96 };

/* What the frames show: n_frames DOF vectors and their captions, and the whirl orbits of the gear and
 * bearing centres over one cycle. */
typedef struct {
  size_t n_frames, n_dof;
  double *x; /* n_frames x n_dof */
  bool physical;
  char caption[256];
  char phase_unit[16]; /* "phase" for modes, "revolution" for ODS */
  size_t n_orbit_nodes, n_path;
  size_t *orbit_nodes;
  double *path; /* n_orbit_nodes x n_path x 3 */
} shapes_t;

static void shapes_free(shapes_t *s) {
  GR_FREE_ALL(s->x, s->orbit_nodes, s->path);
}

/* The nodes whose orbits are drawn, and room for n_path points of each. */
static bool orbit_alloc(const gr_system_t *sys, const gr_model_t *model, size_t n_path, shapes_t *out) {
  const size_t cap = sys->n_gears + sys->n_bearings;
  out->orbit_nodes = malloc((cap ? cap : 1) * sizeof *out->orbit_nodes);
  if (!out->orbit_nodes)
    return false;
  out->n_orbit_nodes = gr_render_orbit_nodes(sys, model, out->orbit_nodes, cap);
  out->n_path = n_path;
  out->path = malloc((out->n_orbit_nodes * n_path * 3 + 1) * sizeof *out->path);
  return out->path != NULL;
}

static int mode_shapes(const render_args_t *a, const gr_study_t *study, const gr_model_t *model,
                       shapes_t *out) {
  const gr_system_t *sys = &study->system;
  gr_modes_t modes = {0};
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_modal_solve_lowest(model, study->operating.speed, a->mode > 0 ? (size_t)a->mode : 1, 0.0,
                                       &modes, &err);
  if (st != GR_OK) {
    gr_cli_report(&err);
    return gr_status_exit_code(st);
  }
  const double rpm = study->operating.speed * GR_RPM_PER_RAD_S;
  const gr_mode_t *m = gr_modes_find(&modes, (size_t)a->mode);
  if (!m) {
    size_t n_flexible = 0;
    for (size_t i = 0; i < modes.n_modes; ++i)
      n_flexible += !modes.modes[i].rigid;
    gr_modes_free(&modes);
    return gr_cli_usage_error(
        "render",
        "--mode %ld: the model has %zu flexible modes at %.0f rpm (1 to %zu; see 'gearrotor "
        "modes')",
        a->mode, n_flexible, rpm, n_flexible);
  }
  const size_t k = (size_t)(m - modes.modes);
  snprintf(out->caption, sizeof out->caption,
           "Mode %zu: %.2f Hz, %s whirl, %s, \xce\xb6 = %.4f  (at %.0f rpm)", m->number, m->f_hz,
           gr_whirl_name(m->whirl), gr_mode_kind_name(m->kind), fabs(m->zeta) < 5e-6 ? 0.0 : m->zeta, rpm);
  snprintf(out->phase_unit, sizeof out->phase_unit, "phase");
  out->n_dof = model->n_dof;
  out->n_frames = a->video ? (size_t)a->frames : 1;
  out->x = malloc(out->n_frames * out->n_dof * sizeof *out->x);
  if (!out->x || !orbit_alloc(sys, model, MODE_ORBIT_POINTS, out)) {
    gr_modes_free(&modes);
    fprintf(stderr, "gearrotor render: error: out of memory\n");
    return 4;
  }
  for (size_t f = 0; f < out->n_frames; ++f)
    gr_render_mode_dofs(&modes, k, 2 * GR_PI * (double)f / (double)a->frames, out->x + f * out->n_dof);
  gr_render_mode_orbits(&modes, k, out->orbit_nodes, out->n_orbit_nodes, out->n_path, out->path);
  gr_modes_free(&modes);
  return 0;
}

/* The operating deflection: one recorded revolution of every DOF, minus each DOF's mean over it. */
static int ods_shapes(const render_args_t *a, const gr_study_t *study, const gr_model_t *model,
                      shapes_t *out) {
  const gr_system_t *sys = &study->system;
  const size_t n = model->n_dof;
  gr_probe_t *probes = calloc(n, sizeof *probes);
  if (!probes) {
    fprintf(stderr, "gearrotor render: error: out of memory\n");
    return 4;
  }
  for (size_t d = 0; d < n; ++d) {
    probes[d].kind = GR_PROBE_DOF;
    probes[d].index = d;
    snprintf(probes[d].name, sizeof probes[d].name, "dof%zu", d);
    snprintf(probes[d].unit, sizeof probes[d].unit, "%s", model->dofs[d].dir < GR_DIR_RX ? "m" : "rad");
  }
  gr_simulate_request_t req =
      gr_simulate_request_default(study->operating.speed, &study->solver, &study->simulate);
  req.speed = a->speed;
  req.revs = 1;
  req.samples_per_rev = (int)a->frames;
  if (a->have_transient)
    req.transient_revs = a->transient;
  req.probes = probes;
  req.n_probes = n;
  fprintf(stderr, "render: simulating %s at %.1f rpm, %g transient + 1 recorded revolution, solver %s...\n",
          sys->name, a->speed * GR_RPM_PER_RAD_S, req.transient_revs, gr_solver_name(req.solver.kind));
  gr_simulation_t sim;
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_simulate(sys, model, &req, &sim, &err);
  free(probes);
  if (st != GR_OK) {
    gr_cli_report(&err);
    return gr_status_exit_code(st);
  }
  /* samples_per_rev + 1 samples: the last is the first of the next revolution, left out of the loop. */
  const size_t per_rev = (size_t)a->frames;
  out->n_dof = n;
  out->n_frames = a->video ? per_rev : 1;
  out->physical = true;
  out->x = malloc(out->n_frames * n * sizeof *out->x);
  double *mean = calloc(n, sizeof *mean);
  if (!out->x || !mean || sim.n_samples < per_rev || !orbit_alloc(sys, model, per_rev, out)) {
    free(mean);
    gr_simulation_free(&sim);
    fprintf(stderr, "gearrotor render: error: out of memory\n");
    return 4;
  }
  for (size_t k = 0; k < per_rev; ++k)
    for (size_t d = 0; d < n; ++d)
      mean[d] += sim.values[k * n + d] / (double)per_rev;
  for (size_t f = 0; f < out->n_frames; ++f)
    for (size_t d = 0; d < n; ++d)
      out->x[f * n + d] = sim.values[f * n + d] - mean[d];
  /* The orbits are the recorded revolution itself, also when only its first frame is drawn. */
  for (size_t i = 0; i < out->n_orbit_nodes; ++i)
    for (size_t k = 0; k < per_rev; ++k)
      for (size_t c = 0; c < 3; ++c) {
        const size_t d = GR_DOF_PER_NODE * out->orbit_nodes[i] + c;
        out->path[3 * (i * per_rev + k) + c] = sim.values[k * n + d] - mean[d];
      }
  free(mean);
  gr_simulation_free(&sim);
  snprintf(out->caption, sizeof out->caption,
           "Operating deflection at %.0f rpm (mean deflection over the revolution removed)",
           a->speed * GR_RPM_PER_RAD_S);
  snprintf(out->phase_unit, sizeof out->phase_unit, "revolution");
  return 0;
}

/* The frames folder is filled under a fresh temporary name and put in place when complete. */
static int frames_dir(const char *out, char **dir, char **tmp) {
  const size_t stem = strlen(out) - strlen(".mp4");
  gr_error_t err;
  gr_error_init(&err);
  *dir = gr_strdup_printf(&err, "%.*s_frames", (int)stem, out);
  if (!*dir || gr_dir_make_temp(*dir, tmp, &err) != GR_OK) {
    gr_cli_report(&err);
    return 4;
  }
  return 0;
}

/* A frames folder this command wrote before: frame_NNNN.png only. */
static bool frame_file(const char *name, void *user) {
  (void)user;
  return strncmp(name, "frame_", 6) == 0 && strlen(name) >= 14 && !strcmp(name + strlen(name) - 4, ".png");
}

static bool frames_folder(const char *dir, void *user) {
  return gr_dir_holds_only(dir, frame_file, user);
}

static int commit_frames(const char *tmp, const char *dir) {
  gr_error_t err;
  gr_error_init(&err);
  if (gr_dir_put(tmp, dir, frames_folder, NULL, &err) != GR_OK) {
    gr_cli_report(&err);
    return 4;
  }
  return 0;
}

/* Where the frames go: the PNG, or the video and the kept frame PNGs. */
typedef struct {
  const render_args_t *a;
  gr_video_t *video;
  const char *tmp_dir;
  double scale; /* the exaggeration the frames used, for the closing message */
} sink_t;

static gr_status write_frame(void *user, size_t frame, const unsigned char *rgba,
                             const gr_render_frame_info_t *info, gr_error_t *err) {
  sink_t *s = user;
  const render_args_t *a = s->a;
  s->scale = info->scale;
  if (!a->video)
    return gr_render_write_png(a->out, a->width, a->height, rgba, err);
  gr_status st = gr_video_write_rgba(s->video, rgba, (size_t)a->width * 4, err);
  if (st == GR_OK && a->keep_frames) {
    char *path = gr_strdup_printf(err, "%s/frame_%04zu.png", s->tmp_dir, frame);
    st = path ? gr_render_write_png(path, a->width, a->height, rgba, err) : GR_E_NOMEM;
    free(path);
  }
  return st;
}

static int render_all(const render_args_t *a, const gr_system_t *sys, const gr_render_scene_t *scene,
                      const shapes_t *shapes) {
  gr_error_t err;
  gr_error_init(&err);
  gr_renderer_t *renderer = NULL;
  char *dir = NULL, *tmp_dir = NULL;
  sink_t sink = {.a = a};
  int rc = 0;
  gr_status st = gr_renderer_create(a->width, a->height, &renderer, &err);
  if (st != GR_OK)
    goto fail;
  if (a->video) {
    const gr_video_options_t vo = {.width = a->width, .height = a->height, .fps = (int)a->fps};
    if ((st = gr_video_open(a->out, &vo, &sink.video, &err)) != GR_OK)
      goto fail;
    if (a->keep_frames && (rc = frames_dir(a->out, &dir, &tmp_dir)) != 0)
      goto fail;
    sink.tmp_dir = tmp_dir;
  }
  const gr_render_orbits_t orbits = {.n_nodes = shapes->n_orbit_nodes,
                                     .nodes = shapes->orbit_nodes,
                                     .n_path = shapes->n_path,
                                     .path = shapes->path};
  const gr_render_animation_options_t ao = {.view = a->view,
                                            .scale = a->have_scale ? a->scale : 0,
                                            .physical = shapes->physical,
                                            .title = sys->title[0] ? sys->title : sys->name,
                                            .caption = shapes->caption,
                                            .frame_counter = a->video,
                                            .phase_unit = shapes->phase_unit,
                                            .orbits = &orbits};
  if ((st = gr_render_animate(renderer, scene, shapes->x, shapes->n_frames, &ao, write_frame, &sink, &err)) !=
      GR_OK)
    goto fail;
  if (sink.video) {
    st = gr_video_close(sink.video, &err);
    sink.video = NULL;
    if (st != GR_OK)
      goto fail;
  }
  if (a->keep_frames && (rc = commit_frames(tmp_dir, dir)) != 0)
    goto fail;
  char rate[32] = "";
  if (a->video)
    snprintf(rate, sizeof rate, " at %ld fps", a->fps);
  fprintf(stderr, "render: wrote %s (%zu frame%s%s, %dx%d, view %s, exaggeration x%.3g)%s%s\n", a->out,
          shapes->n_frames, shapes->n_frames == 1 ? "" : "s", rate, a->width, a->height,
          gr_view_name(a->view), sink.scale, a->keep_frames ? " and " : "", a->keep_frames ? dir : "");
  gr_renderer_free(renderer);
  free(dir);
  free(tmp_dir);
  return 0;
fail:
  if (st != GR_OK) {
    gr_cli_report(&err);
    rc = gr_status_exit_code(st);
  }
  gr_video_abort(sink.video);
  if (tmp_dir)
    gr_dir_remove_tree(tmp_dir);
  free(dir);
  free(tmp_dir);
  gr_renderer_free(renderer);
  return rc;
}

int gr_cli_render(int argc, char **argv) {
  render_args_t a;
  int rc = parse_args(argc, argv, &a);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if ((rc = gr_cli_out_check("render", a.out)) != 0)
    return rc;
  if (a.keep_frames) {
    char *frames = gr_strdup_printf(NULL, "%.*s_frames", (int)(strlen(a.out) - strlen(".mp4")), a.out);
    rc = frames ? gr_cli_dir_check("render", frames, frames_folder) : 4;
    free(frames);
    if (rc != 0)
      return rc;
  }
  gr_study_t study;
  gr_model_t model;
  if ((rc = gr_cli_load(a.c.files[0], &a.c.sets, &study, &model, GR_CLI_TIME_MODEL)) != 0)
    return rc;
  apply_study(&study.render, &a);
  /* The scene first: a user mesh that cannot be read fails before a long time response is run. */
  gr_render_scene_t *scene = NULL;
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_render_scene_build(&study.system, &model, NULL, &scene, &err);
  shapes_t shapes = {0};
  if (st != GR_OK) {
    gr_cli_report(&err);
    rc = gr_status_exit_code(st);
  } else {
    rc = a.have_mode ? mode_shapes(&a, &study, &model, &shapes) : ods_shapes(&a, &study, &model, &shapes);
  }
  if (rc == 0)
    rc = render_all(&a, &study.system, scene, &shapes);
  gr_render_scene_free(scene);
  shapes_free(&shapes);
  gr_model_free(&model);
  gr_study_free(&study);
  return rc;
}
