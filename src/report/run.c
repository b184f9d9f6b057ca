/* The study runner: the analyses a study asks for, its variants and criteria, into summary.json,
 * the figures, the videos and the HTML report of one folder (study_run.h). */
/* nftw */
#define _XOPEN_SOURCE 700

#include "gearrotor/study_run.h"

#include "gearrotor/config.h"
#include "gearrotor/criteria.h"
#include "gearrotor/figures.h"
#include "gearrotor/junit.h"
#include "gearrotor/modal.h"
#include "gearrotor/render.h"
#include "gearrotor/report.h"
#include "gearrotor/simulate.h"
#include "gearrotor/sweep.h"
#include "gearrotor/video.h"
#include "report_internal.h"

#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <jansson.h>
#include <math.h>
#include <nettle/sha2.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#define RPM (60.0 / (2.0 * GR_PI))
/* Paths built from the study folder (at most 1200 bytes) and a file name. */
#define PATH_BUF 4096

typedef struct {
  const gr_run_options_t *opt;
  const char *study_path;
  char dir[1200];     /* the temporary study folder being written */
  char journal[1200]; /* OUT/.<study>.journal: the sweeps' finished chunks, until the report is in place */
  size_t failed_points;
  gr_system_t sys;
  gr_model_t model;
  json_t *summary;
  json_t *timings;
  gr_sweep_t sweeps[GR_MAX_SWEEPS];
  gr_orbit_diagram_t orbits[GR_MAX_SWEEPS]; /* the continued periodic orbit of a sweep, if asked for */
  bool have_orbits[GR_MAX_SWEEPS];
  double orbit_period_revs[GR_MAX_SWEEPS];
  double sweep_step_rpm[GR_MAX_SWEEPS];
  gr_campbell_t campbell;
  bool have_campbell;
  double started;
} run_t;

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void say(const run_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(const run_t *r, const char *fmt, ...) {
  if (r->opt->quiet)
    return;
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "run: ");
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

static void timing(run_t *r, const char *stage, double t0) {
  json_t *o = json_object();
  json_object_set_new(o, "stage", json_string(stage));
  json_object_set_new(o, "seconds", json_real(now() - t0));
  json_array_append_new(r->timings, o);
}

static gr_status make_dirs(run_t *r, gr_error_t *err) {
  const char *sub[] = {"", "/fig", "/data", "/video"};
  for (size_t i = 0; i < 4; ++i) {
    char path[PATH_BUF];
    snprintf(path, sizeof path, "%s%s", r->dir, sub[i]);
    if (mkdir(path, 0777) != 0 && errno != EEXIST)
      return gr_error_add(err, GR_E_IO, "run: %s: cannot create the folder (%s)", path, strerror(errno));
  }
  return GR_OK;
}

/* ---- model ---- */

static json_t *param_row(const char *group, const char *name, const char *value) {
  json_t *o = json_object();
  json_object_set_new(o, "group", json_string(group));
  json_object_set_new(o, "name", json_string(name));
  json_object_set_new(o, "value", json_string(value));
  json_object_set_new(o, "source", json_string("study file"));
  return o;
}

/* The study files of this project mark every value the source does not give with a comment
 * "# assumed: why" on the value's line (libyaml drops comments, so they are read from the text). Each
 * becomes a row: the key path as far as the lines show it (the enclosing list item's name, the key),
 * the value and the reason. */
static json_t *assumed_values(const char *path) {
  json_t *rows = json_array();
  char *text = NULL;
  size_t len = 0;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_read_file(path, 16u << 20, 0, &text, &len, &err) != GR_OK)
    return rows;
  char item[128] = "", section[128] = "";
  json_t *last = NULL; /* the row a continued comment belongs to */
  long last_hash_col = 0;
  for (char *line = text; line && *line;) {
    char *next = strchr(line, '\n');
    if (next)
      *next++ = '\0';
    const char *hash = strchr(line, '#');
    const char *p = line;
    while (*p == ' ')
      ++p;
    const size_t indent = (size_t)(p - line);
    if (indent == 0 && *p && *p != '#' && strchr(p, ':')) {
      snprintf(section, sizeof section, "%.*s", (int)(strchr(p, ':') - p), p);
      item[0] = '\0';
    }
    /* A comment-only line aligned under the reason continues it. */
    if (*p == '#' && last && (long)(p - line) >= last_hash_col) {
      const char *more = p + 1;
      while (*more == ' ')
        ++more;
      char why[1024];
      snprintf(why, sizeof why, "%s %s", json_string_value(json_object_get(last, "why")), more);
      json_object_set_new(last, "why", json_string(why));
      line = next;
      continue;
    }
    last = NULL;
    const bool dash = p[0] == '-' && p[1] == ' ';
    const char *key = dash ? p + 2 : p;
    while (*key == ' ')
      ++key;
    const char *colon = strchr(key, ':');
    if (dash && colon && !strncmp(key, "name:", 5)) {
      const char *v = key + 5;
      while (*v == ' ')
        ++v;
      snprintf(item, sizeof item, "%.*s", (int)strcspn(v, " #"), v);
    }
    const char *mark = hash ? strstr(hash, "assumed") : NULL;
    if (mark && colon && colon < hash && *key != '#') {
      const char *v = colon + 1;
      while (*v == ' ')
        ++v;
      size_t vlen = (size_t)(hash - v);
      while (vlen && v[vlen - 1] == ' ')
        --vlen;
      const char *why = mark + strlen("assumed");
      while (*why == ':' || *why == ' ')
        ++why;
      if (vlen) {
        char name[320];
        snprintf(name, sizeof name, "%s%s%s%s%.*s", section, item[0] && indent ? " " : "", indent ? item : "",
                 section[0] ? ": " : "", (int)(colon - key), key);
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(name));
        char value[128];
        snprintf(value, sizeof value, "%.*s", (int)(vlen < 127 ? vlen : 127), v);
        json_object_set_new(o, "value", json_string(value));
        json_object_set_new(o, "why", json_string(*why ? why : "assumed"));
        json_array_append_new(rows, o);
        last = o;
        last_hash_col = (long)(hash - line);
      }
    }
    line = next;
  }
  free(text);
  return rows;
}

static void model_section(run_t *r) {
  const gr_system_t *s = &r->sys;
  json_t *m = json_object(), *params = json_array(), *ks = json_array();
  json_object_set_new(m, "dof", json_integer((json_int_t)r->model.n_dof));
  json_object_set_new(m, "nodes", json_integer((json_int_t)r->model.n_nodes));
  json_object_set_new(m, "shafts", json_integer((json_int_t)s->n_shafts));
  json_object_set_new(m, "gears", json_integer((json_int_t)s->n_gears));
  json_object_set_new(m, "bearings", json_integer((json_int_t)s->n_bearings));
  json_object_set_new(m, "meshes", json_integer((json_int_t)s->n_meshes));
  /* What the time response integrates, and how well it stands for the full model. */
  const gr_reduced_t *red = r->model.reduced;
  json_object_set_new(m, "reduction",
                      red ? json_pack("{s:I, s:I, s:I, s:I, s:f, s:f, s:I}", "coordinates",
                                      (json_int_t)red->model.n_dof, "boundary", (json_int_t)red->n_boundary,
                                      "modes", (json_int_t)red->n_modes, "static", (json_int_t)red->n_static,
                                      "max_error_pct", 100 * red->max_error, "f_limit_hz", red->f_limit,
                                      "checked", (json_int_t)red->n_checked)
                          : json_null());
  char v[128], g[96];
  for (size_t i = 0; i < s->n_shafts; ++i) {
    snprintf(g, sizeof g, "shaft %s", s->shafts[i].name);
    snprintf(v, sizeof v, "%.1f mm", 1e3 * gr_shaft_length(&s->shafts[i]));
    json_array_append_new(params, param_row(g, "length", v));
    snprintf(v, sizeof v, "%zu", s->shafts[i].n_segments);
    json_array_append_new(params, param_row(g, "segments", v));
  }
  for (size_t i = 0; i < s->n_gears; ++i) {
    const gr_gear_t *gr = &s->gears[i];
    snprintf(g, sizeof g, "gear %s", gr->name);
    snprintf(v, sizeof v, "%d", gr->teeth);
    json_array_append_new(params, param_row(g, "teeth", v));
    snprintf(v, sizeof v, "%.3g mm", 1e3 * gr->normal_module);
    json_array_append_new(params, param_row(g, "normal module", v));
    snprintf(v, sizeof v, "%.3g deg", gr->helix_angle * 180 / GR_PI);
    json_array_append_new(params, param_row(g, "helix angle", v));
    snprintf(v, sizeof v, "%.3g mm", 1e3 * gr->face_width);
    json_array_append_new(params, param_row(g, "face width", v));
    snprintf(v, sizeof v, "%.4g kg", gr->mass);
    json_array_append_new(params, param_row(g, "mass", v));
    snprintf(v, sizeof v, "%.3g um", 1e6 * gr->eccentricity);
    json_array_append_new(params, param_row(g, "eccentricity", v));
  }
  for (size_t i = 0; i < s->n_meshes; ++i) {
    snprintf(g, sizeof g, "mesh %s", s->meshes[i].name);
    snprintf(v, sizeof v, "%.4g N/m", r->model.n_meshes > i ? r->model.meshes[i].stiffness : NAN);
    json_array_append_new(params, param_row(g, "mean stiffness k0", v));
    snprintf(v, sizeof v, "%.3g um", 1e6 * s->meshes[i].backlash);
    json_array_append_new(params, param_row(g, "backlash (half)", v));
  }
  snprintf(v, sizeof v, "%.0f rpm (range %.0f-%.0f rpm)", s->operating.speed * RPM,
           s->operating.speed_min * RPM, s->operating.speed_max * RPM);
  json_array_append_new(params, param_row("operating", "speed", v));
  json_object_set_new(m, "parameters", params);
  json_object_set_new(m, "assumed", assumed_values(r->study_path));
  for (size_t sh = 0; sh < s->n_shafts; ++sh)
    for (size_t gi = 0; gi < s->n_gears; ++gi) {
      if (s->gears[gi].shaft != sh)
        continue;
      double k = NAN;
      gr_error_t e;
      gr_error_init(&e);
      if (gr_shaft_lateral_stiffness(s, sh, gi, false, &k, &e) != GR_OK)
        k = NAN;
      json_t *o = json_object();
      json_object_set_new(o, "shaft", json_string(s->shafts[sh].name));
      json_object_set_new(o, "model_n_per_m", isfinite(k) ? json_real(k) : json_null());
      const double ref = sh < 8 ? s->reference_shaft_stiffness[sh] : NAN;
      json_object_set_new(o, "reference_n_per_m", isfinite(ref) ? json_real(ref) : json_null());
      json_array_append_new(ks, o);
      break;
    }
  json_object_set_new(m, "shaft_stiffness", ks);
  json_object_set_new(m, "render", json_null());
  json_object_set_new(r->summary, "model", m);
}

/* The undeformed assembly as a picture for the model section. */
static gr_status render_assembly(run_t *r, gr_error_t *err) {
  gr_render_scene_t *scene = NULL;
  gr_renderer_t *renderer = NULL;
  const int w = r->sys.render.width ? r->sys.render.width : 1280,
            h = r->sys.render.height ? r->sys.render.height : 720;
  unsigned char *rgba = NULL;
  double *zero = gr_calloc(r->model.n_dof, sizeof *zero, err);
  gr_status st = zero ? gr_render_scene_build(&r->sys, &r->model, NULL, &scene, err) : GR_E_NOMEM;
  if (st == GR_OK)
    st = gr_renderer_create(w, h, &renderer, err);
  if (st == GR_OK && !(rgba = malloc((size_t)w * h * 4)))
    st = gr_error_add(err, GR_E_NOMEM, "run: out of memory for a %dx%d frame", w, h);
  if (st == GR_OK) {
    gr_render_frame_options_t o = {.view = GR_VIEW_ISO, .scale = 1, .no_ghost = true, .no_overlay = true};
    st = gr_renderer_draw(renderer, scene, zero, &o, rgba, err);
  }
  char path[PATH_BUF];
  snprintf(path, sizeof path, "%s/fig/assembly.png", r->dir);
  if (st == GR_OK)
    st = gr_render_write_png(path, w, h, rgba, err);
  if (st == GR_OK)
    json_object_set_new(json_object_get(r->summary, "model"), "render", json_string("fig/assembly.png"));
  free(rgba);
  free(zero);
  gr_renderer_free(renderer);
  gr_render_scene_free(scene);
  return st;
}

/* ---- modal ---- */

static gr_status mode_video(run_t *r, const gr_modes_t *modes, size_t index, const char *caption,
                            gr_error_t *err) {
  const int w = r->sys.render.width ? r->sys.render.width : 1280,
            h = r->sys.render.height ? r->sys.render.height : 720;
  const int frames = r->sys.render.frames ? r->sys.render.frames : 48,
            fps = r->sys.render.fps ? r->sys.render.fps : 24;
  gr_render_scene_t *scene = NULL;
  gr_renderer_t *renderer = NULL;
  gr_video_t *video = NULL;
  const size_t n = r->model.n_dof;
  double *x = gr_calloc((size_t)frames * n, sizeof *x, err);
  unsigned char *rgba = malloc((size_t)w * h * 4);
  gr_status st = x && rgba ? gr_render_scene_build(&r->sys, &r->model, NULL, &scene, err) : GR_E_NOMEM;
  if (st == GR_OK)
    st = gr_renderer_create(w, h, &renderer, err);
  for (int f = 0; st == GR_OK && f < frames; ++f)
    gr_render_mode_dofs(modes, index, 2 * GR_PI * f / frames, x + (size_t)f * n);
  const double scale = st == GR_OK ? gr_render_auto_scale(scene, x, (size_t)frames, 0.1) : 0;
  char path[PATH_BUF], poster[PATH_BUF];
  snprintf(path, sizeof path, "%s/video/mode-%zu.mp4", r->dir, index + 1);
  snprintf(poster, sizeof poster, "%s/fig/mode-%zu.png", r->dir, index + 1);
  const gr_video_options_t vo = {.width = w, .height = h, .fps = fps};
  if (st == GR_OK)
    st = gr_video_open(path, &vo, &video, err);
  for (int f = 0; st == GR_OK && f < frames; ++f) {
    gr_render_frame_options_t o = {
        .view = GR_VIEW_ISO, .scale = scale > 0 ? scale : 1, .title = r->sys.title, .caption = caption};
    st = gr_renderer_draw(renderer, scene, x + (size_t)f * n, &o, rgba, err);
    if (st == GR_OK && f == 0)
      st = gr_render_write_png(poster, w, h, rgba, err);
    if (st == GR_OK)
      st = gr_video_write_rgba(video, rgba, (size_t)w * 4, err);
  }
  if (st == GR_OK)
    st = gr_video_close(video, err);
  else
    gr_video_abort(video);
  free(x);
  free(rgba);
  gr_renderer_free(renderer);
  gr_render_scene_free(scene);
  return st;
}

static gr_status modal_section(run_t *r, gr_error_t *err) {
  const gr_analyses_t *a = &r->sys.analyses;
  if (!a->modes && !a->campbell) {
    json_object_set_new(r->summary, "modal", json_null());
    return GR_OK;
  }
  json_t *m = json_object(), *list = json_array();
  const double speed = a->modes_speed > 0 ? a->modes_speed : r->sys.operating.speed;
  json_object_set_new(m, "speed_rpm", json_real(speed * RPM));
  gr_status st = GR_OK;
  if (a->modes) {
    const double t0 = now();
    gr_modes_t modes;
    if ((st = gr_modal_solve(&r->model, speed, &modes, err)) != GR_OK) {
      json_decref(m);
      json_decref(list);
      return st;
    }
    size_t shown = 0;
    for (size_t i = 0; i < modes.n_modes && shown < (size_t)a->modes_count + 1; ++i) {
      const gr_mode_t *md = &modes.modes[i];
      json_t *o = json_object();
      json_object_set_new(o, "index", json_integer((json_int_t)md->index));
      json_object_set_new(o, "f_hz", json_real(md->f_hz));
      json_object_set_new(o, "zeta", json_real(md->zeta));
      json_object_set_new(o, "whirl", json_string(gr_whirl_name(md->whirl)));
      json_object_set_new(o, "kind", json_string(md->rigid ? "rigid" : gr_mode_kind_name(md->kind)));
      json_object_set_new(o, "video", json_null());
      json_object_set_new(o, "poster", json_null());
      for (size_t v = 0; v < a->n_mode_videos; ++v)
        if ((size_t)a->mode_videos[v] == md->index) {
          char caption[200], rel[64];
          snprintf(caption, sizeof caption, "Mode %zu: %.2f Hz, %s whirl, %s, zeta = %.4f (at %.0f rpm)",
                   md->index, md->f_hz, gr_whirl_name(md->whirl), gr_mode_kind_name(md->kind), md->zeta,
                   speed * RPM);
          say(r, "mode video %zu (%.2f Hz)", md->index, md->f_hz);
          if ((st = mode_video(r, &modes, i, caption, err)) != GR_OK)
            break;
          snprintf(rel, sizeof rel, "video/mode-%zu.mp4", i + 1);
          json_object_set_new(o, "video", json_string(rel));
          snprintf(rel, sizeof rel, "fig/mode-%zu.png", i + 1);
          json_object_set_new(o, "poster", json_string(rel));
        }
      json_array_append_new(list, o);
      shown += !md->rigid;
      if (st != GR_OK)
        break;
    }
    gr_modes_free(&modes);
    timing(r, "modes", t0);
  }
  json_object_set_new(m, "modes", list);
  json_object_set_new(m, "campbell", json_null());
  if (st == GR_OK && a->campbell) {
    const double t0 = now();
    const double to = a->campbell_to > 0 ? a->campbell_to : 1.2 * r->sys.operating.speed_max;
    const double from = a->campbell_from;
    const double step = a->campbell_step > 0 ? a->campbell_step : (to - from) / 99.0;
    const size_t n = (size_t)floor((to - from) / step + 1e-9) + 1;
    double *speeds = gr_calloc(n, sizeof *speeds, err);
    st = speeds ? GR_OK : GR_E_NOMEM;
    for (size_t i = 0; st == GR_OK && i < n; ++i)
      speeds[i] = from + step * (double)i;
    say(r, "Campbell diagram, %zu speeds", n);
    if (st == GR_OK &&
        (st = gr_campbell(&r->model, speeds, n, (size_t)a->campbell_count, &r->campbell, err)) == GR_OK)
      r->have_campbell = true;
    free(speeds);
    char base[PATH_BUF];
    snprintf(base, sizeof base, "%s/fig/campbell", r->dir);
    if (st == GR_OK)
      st = gr_figures_campbell(base, &r->sys, &r->model, &r->campbell, err);
    if (st == GR_OK) {
      json_t *c = json_object(), *crit = json_array();
      json_object_set_new(c, "figure", json_string("fig/campbell"));
      json_object_set_new(c, "data", json_null());
      for (size_t k = 0; k < r->campbell.n_critical; ++k) {
        const gr_critical_t *cs = &r->campbell.critical[k];
        json_t *o = json_object();
        json_object_set_new(o, "speed_rpm", json_real(cs->speed * RPM));
        json_object_set_new(o, "f_hz", json_real(cs->f_hz));
        json_object_set_new(o, "excitation", json_string(cs->kind == GR_EXCITATION_MESH ? "mesh" : "1X"));
        /* API 684 separation from the operating range, with the amplification factor 1/(2 zeta) of the
         * mode at the crossing (criteria.h). */
        const double nmin = r->sys.operating.speed_min, nmax = r->sys.operating.speed_max;
        const double af =
            gr_criterion_amplification_factor(gr_criterion_zeta_at(&r->campbell, cs->track, cs->speed));
        const bool above = cs->speed > nmax;
        const double margin = above              ? 100 * (cs->speed - nmax) / nmax
                              : cs->speed < nmin ? 100 * (nmin - cs->speed) / nmin
                                                 : -100 * fmin(cs->speed - nmin, nmax - cs->speed) / nmax;
        const double required = gr_criterion_required_margin(af, above);
        json_object_set_new(o, "margin_percent", json_real(margin));
        json_object_set_new(o, "required_percent", isfinite(required) ? json_real(required) : json_null());
        json_object_set_new(o, "amplification", isfinite(af) ? json_real(af) : json_null());
        json_object_set_new(o, "passed",
                            json_boolean(margin >= 0 && (!isfinite(required) || margin >= required)));
        json_array_append_new(crit, o);
      }
      json_object_set_new(c, "critical", crit);
      json_object_set_new(m, "campbell", c);
    }
    timing(r, "Campbell diagram", t0);
  }
  json_object_set_new(r->summary, "modal", m);
  return st;
}

/* ---- sweeps ---- */

typedef struct {
  run_t *r;
  const char *name;
  double started; /* for the time left */
} progress_t;

/* On a terminal a bar with the time left, redrawn in place; in a log (CI) one plain line per point. */
static int sweep_progress(void *user, size_t done, size_t total, const gr_sweep_point_t *pt) {
  const progress_t *p = user;
  if (p->r->opt->quiet)
    return 0;
  char lab[48];
  gr_state_text(pt->label, pt->period, 0, lab, sizeof lab);
  if (pt->status != GR_OK)
    say(p->r, "%ssweep %s: FAILED %s", isatty(STDERR_FILENO) ? "\n" : "", p->name, pt->message);
  if (!isatty(STDERR_FILENO)) {
    say(p->r, "sweep %s %zu/%zu at %.0f rpm: %s", p->name, done, total, pt->speed * RPM,
        pt->status == GR_OK ? lab : "FAILED");
    return 0;
  }
  const double elapsed = now() - p->started, left = elapsed / (double)done * (double)(total - done);
  char bar[31];
  const size_t filled = total ? 30 * done / total : 30;
  for (size_t i = 0; i < 30; ++i)
    bar[i] = i < filled ? '#' : '.';
  bar[30] = '\0';
  fprintf(stderr, "\rrun: sweep %-20.20s [%s] %zu/%zu  %d:%02d left  (%.0f rpm: %-14s)", p->name, bar, done,
          total, (int)(left / 60), (int)fmod(left, 60), pt->speed * RPM,
          pt->status == GR_OK ? lab : "FAILED");
  if (done == total)
    fputc('\n', stderr);
  return 0;
}

static double display_speed(const gr_sweep_figure_axis_t *axis, double value) {
  (void)axis;
  return value * RPM;
}

static double display_plain(const gr_sweep_figure_axis_t *axis, double value) {
  (void)axis;
  return value;
}

/* Total width of the chaotic bands, in the displayed unit (each band spans its points +- half a step). */
static double chaotic_width(const gr_band_t *b, size_t n, double step, bool speed) {
  double w = 0;
  for (size_t i = 0; i < n; ++i)
    if (!b[i].failed && b[i].label == GR_STATE_CHAOTIC)
      w += (speed ? (b[i].to - b[i].from) * RPM : b[i].to - b[i].from) + step;
  return w;
}

/* Runs one sweep of the study (sys/model the base or a variant's) into *out. */
static gr_status run_sweep(run_t *r, const gr_system_t *sys, const gr_model_t *model,
                           const gr_sweep_spec_t *spec, const gr_config_override_t *fixed, size_t n_fixed,
                           const char *tag, gr_sweep_t *out, double *step_display, gr_error_t *err) {
  const bool speed = !strcmp(spec->param, "speed") || !strcmp(spec->param, "operating.speed");
  gr_sweep_param_t param = {.fixed = fixed, .n_fixed = n_fixed};
  /* The study file and overrides also let other MPI ranks rebuild the sweep and key its journal. */
  snprintf(param.study_path, sizeof param.study_path, "%s", r->study_path);
  double from = spec->from, to = spec->to, step = spec->step;
  if (!speed) {
    char *end;
    from = strtod(spec->from_text, &end);
    while (*end == ' ')
      ++end;
    snprintf(param.unit, sizeof param.unit, "%s", end);
    to = strtod(spec->to_text, NULL);
    step = strtod(spec->step_text, NULL);
    snprintf(param.study_path, sizeof param.study_path, "%s", r->study_path);
    snprintf(param.key, sizeof param.key, "%s", spec->param);
  }
  double list[GR_MAX_SWEEP_VALUES];
  if (spec->n_values) {
    for (size_t i = 0; i < spec->n_values; ++i)
      list[i] = speed ? spec->values[i] : strtod(spec->values_text[i], NULL);
    if (!speed) {
      char *end;
      strtod(spec->values_text[0], &end);
      while (*end == ' ')
        ++end;
      snprintf(param.unit, sizeof param.unit, "%s", end);
      snprintf(param.study_path, sizeof param.study_path, "%s", r->study_path);
      snprintf(param.key, sizeof param.key, "%s", spec->param);
    }
    /* bands of a list span half the smallest spacing on either side */
    step = INFINITY;
    for (size_t i = 1; i < spec->n_values; ++i)
      step = fmin(step, list[i] - list[i - 1]);
    if (!isfinite(step))
      step = 0;
  }
  *step_display = speed ? step * RPM : step;
  gr_sweep_request_t req = gr_sweep_request_default(sys, from, to, step);
  if (spec->n_values) {
    req.values = list;
    req.n_values = spec->n_values;
  }
  if (spec->revs > 0)
    req.revs = spec->revs;
  if (spec->transient_revs > 0)
    req.transient_revs = spec->transient_revs;
  if (spec->probe[0])
    snprintf(req.probe, sizeof req.probe, "%s", spec->probe);
  if (spec->lyapunov)
    req.lyapunov_revs = 40;
  req.method = spec->simulate_only ? GR_SWEEP_METHOD_SIMULATE : GR_SWEEP_METHOD_AUTO;
  req.spill = true;
  req.jobs = r->opt->jobs;
  if (spec->chunk > 0)
    req.chunk_size = (size_t)spec->chunk;
  req.origin = &param;
  req.dist = r->opt->dist;
  req.journal = r->journal;
  req.resume = r->opt->resume;
  req.interrupt = r->opt->interrupt;
  const gr_sweep_builder_t builder = {gr_sweep_param_build, &param};
  progress_t pr = {r, tag, now()};
  const gr_status st = gr_sweep_run(sys, model, speed ? NULL : &builder, &req, sweep_progress, &pr, out, err);
  for (size_t k = 0; st == GR_OK && k < out->n_points; ++k)
    r->failed_points += out->points[k].status != GR_OK;
  if (st == GR_OK && out->resumed_chunks)
    say(r, "sweep %s: %zu of %zu chunks from the journal", tag, out->resumed_chunks, out->n_chunks);
  return st;
}

static json_t *bands_json(const gr_sweep_t *sw, bool speed, double *width, double step, gr_error_t *err) {
  gr_band_t *bands = NULL;
  size_t n = 0;
  json_t *arr = json_array();
  if (gr_sweep_bands(sw, &bands, &n, err) != GR_OK)
    return arr;
  const double scale = !strcmp(sw->unit, "m") ? 1e6 : 1;
  for (size_t i = 0; i < n; ++i) {
    char st[32];
    gr_state_text(bands[i].label, bands[i].period, bands[i].failed, st, sizeof st);
    json_t *o = json_object();
    json_object_set_new(o, "from", json_real(speed ? bands[i].from * RPM : bands[i].from));
    json_object_set_new(o, "to", json_real(speed ? bands[i].to * RPM : bands[i].to));
    json_object_set_new(o, "state", json_string(st));
    json_object_set_new(o, "rms_min_um",
                        isfinite(bands[i].rms_min) ? json_real(scale * bands[i].rms_min) : json_null());
    json_object_set_new(o, "rms_max_um",
                        isfinite(bands[i].rms_max) ? json_real(scale * bands[i].rms_max) : json_null());
    json_object_set_new(o, "dominant", json_string(bands[i].dominant));
    json_array_append_new(arr, o);
  }
  *width = chaotic_width(bands, n, step, speed);
  free(bands);
  return arr;
}

/* A number of a table, or an empty field where there is none (a failed point, lambda1 not computed). */
static void csv_number(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, ",%.9g", v);
  else
    fputc(',', f);
}

static gr_status write_points_csv(const char *path, const gr_sweep_t *sw, bool speed, gr_error_t *err) {
  char tmp[PATH_BUF + 8];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f)
    return gr_error_add(err, GR_E_IO, "run: %s: %s", tmp, strerror(errno));
  fprintf(f, "value,speed_rpm,status,label,period,mean [%s],rms [%s],peak_to_peak [%s],lambda1 [1/s],k01\n",
          sw->unit, sw->unit, sw->unit);
  for (size_t k = 0; k < sw->n_points; ++k) {
    const gr_sweep_point_t *p = &sw->points[k];
    fprintf(f, "%.9g,%.6f,%s,%s,%zu", speed ? p->value * RPM : p->value, p->speed * RPM,
            p->status == GR_OK ? "ok" : "failed",
            p->status == GR_OK ? gr_state_label_name(p->label) : "failed", p->period);
    const double v[5] = {p->mean, p->rms, p->peak_to_peak, p->lambda1, p->k01};
    for (int c = 0; c < 5; ++c)
      csv_number(f, v[c]);
    fputc('\n', f);
  }
  const bool bad = ferror(f) != 0;
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    remove(tmp);
    return gr_error_add(err, GR_E_IO, "run: %s: cannot write (%s)", path, strerror(errno));
  }
  return GR_OK;
}

/* The unit a non-speed sweep's values are written in, as the study file gives them ("deg" of
 * "10 deg"); the band tables and findings print values in it. */
static const char *study_unit(const gr_sweep_spec_t *spec) {
  const char *text = spec->n_values ? spec->values_text[0] : spec->from_text;
  char *end;
  strtod(text, &end);
  while (*end == ' ')
    ++end;
  return end;
}

static double display_speed_rpm(double value) {
  return value * RPM;
}

static double display_identity(double value) {
  return value;
}

typedef struct {
  const run_t *r;
  const char *name;
  double scale; /* parameter -> displayed unit */
} orbit_progress_t;

static int orbit_progress(void *user, const gr_orbit_point_t *pt, const gr_orbit_diagram_t *d) {
  const orbit_progress_t *p = user;
  if (d->n_points % 10 == 1)
    say(p->r, "continuation of sweep %s: %zu orbits, at %.6g (%s, max |multiplier| %.4f)", p->name,
        d->n_points, pt->p * p->scale, pt->stable ? "stable" : "unstable", pt->max_abs_mu);
  return 0;
}

/* The sweep's periodic orbit continued over the sweep's range, with the sweep's parameter. */
static gr_status continue_sweep(run_t *r, size_t i, gr_error_t *err) {
  const gr_sweep_spec_t *spec = &r->sys.analyses.sweeps[i];
  const bool speed = !strcmp(spec->param, "speed") || !strcmp(spec->param, "operating.speed");
  gr_sweep_param_t param = {.fixed = NULL, .n_fixed = 0};
  double from = spec->from, to = spec->to, step = spec->step;
  if (spec->n_values) {
    from = speed ? spec->values[0] : strtod(spec->values_text[0], NULL);
    to = speed ? spec->values[spec->n_values - 1] : strtod(spec->values_text[spec->n_values - 1], NULL);
    step = 0;
  } else if (!speed) {
    from = strtod(spec->from_text, NULL);
    to = strtod(spec->to_text, NULL);
    step = strtod(spec->step_text, NULL);
  }
  if (!speed) {
    snprintf(param.unit, sizeof param.unit, "%s", study_unit(spec));
    snprintf(param.study_path, sizeof param.study_path, "%s", r->study_path);
    snprintf(param.key, sizeof param.key, "%s", spec->param);
  }
  const gr_sweep_builder_t builder = {gr_sweep_param_build, &param};
  const double t0 = now();
  orbit_progress_t pr = {r, spec->name, speed ? RPM : 1};
  gr_status st = gr__report_continuation(&r->sys, &r->model, spec, speed ? NULL : &builder, from, to, step,
                                         orbit_progress, &pr, &r->orbits[i], &r->orbit_period_revs[i], err);
  r->have_orbits[i] = st == GR_OK;
  char stage[128];
  snprintf(stage, sizeof stage, "continuation %s", spec->name);
  timing(r, stage, t0);
  return st;
}

static gr_status sweeps_section(run_t *r, gr_error_t *err) {
  const gr_analyses_t *a = &r->sys.analyses;
  json_t *arr = json_array();
  json_object_set_new(r->summary, "sweeps", arr);
  for (size_t i = 0; i < a->n_sweeps; ++i) {
    const gr_sweep_spec_t *spec = &a->sweeps[i];
    const bool speed = !strcmp(spec->param, "speed") || !strcmp(spec->param, "operating.speed");
    const double t0 = now();
    gr_status st = run_sweep(r, &r->sys, &r->model, spec, NULL, 0, spec->name, &r->sweeps[i],
                             &r->sweep_step_rpm[i], err);
    if (st == GR_OK && spec->continuation)
      st = continue_sweep(r, i, err);
    if (st != GR_OK)
      return st;
    char label[320], base[PATH_BUF], rel[200];
    snprintf(label, sizeof label, "%s", speed ? "driver speed <i>n</i> (rpm)" : spec->param);
    const gr_sweep_figure_axis_t axis = {label, r->sweep_step_rpm[i],
                                         speed, speed ? display_speed : display_plain,
                                         NULL,  r->have_orbits[i] ? &r->orbits[i] : NULL};
    double orders[3] = {1, 0, 0};
    const char *names[3] = {"1X", "driven 1X", "mesh"};
    size_t n_orders = 1;
    for (size_t sh = 0; sh < r->model.n_shafts && n_orders < 2; ++sh)
      if (sh != r->model.driver_shaft)
        orders[n_orders++] = fabs(r->model.spin_ratio[sh]);
    if (r->model.n_meshes)
      orders[n_orders++] = r->model.meshes[0].order;
    char fig[PATH_BUF];
    snprintf(fig, sizeof fig, "%s/fig/sweep-%s", r->dir, spec->name);
    if (mkdir(fig, 0777) != 0 && errno != EEXIST)
      return gr_error_add(err, GR_E_IO, "run: %s: %s", fig, strerror(errno));
    if ((st = gr_figures_sweep(&r->sweeps[i], 1, &axis, orders, names, n_orders, fig, err)) != GR_OK)
      return st;
    snprintf(base, sizeof base, "%s/data/sweep-%s-points.csv", r->dir, spec->name);
    if ((st = write_points_csv(base, &r->sweeps[i], speed, err)) != GR_OK)
      return st;
    json_t *o = json_object(), *figs = json_object();
    json_object_set_new(o, "name", json_string(spec->name));
    json_object_set_new(o, "param", json_string(speed ? "speed" : spec->param));
    json_object_set_new(o, "unit", json_string(speed ? "rpm" : study_unit(spec)));
    json_object_set_new(o, "probe", json_string(r->sweeps[i].probe));
    json_object_set_new(
        o, "section",
        json_string(r->sweeps[i].n_points ? gr_section_kind_name(r->sweeps[i].points[0].section) : ""));
    const char *kinds[4] = {"bifurcation", "rms", "lambda1", "waterfall"};
    for (int k = 0; k < 4; ++k) {
      snprintf(rel, sizeof rel, "fig/sweep-%s/%s", spec->name, kinds[k]);
      snprintf(base, sizeof base, "%s/%s.png", r->dir, rel);
      json_object_set_new(figs, kinds[k], access(base, F_OK) == 0 ? json_string(rel) : json_null());
    }
    json_object_set_new(o, "figures", figs);
    size_t from_orbit = 0;
    for (size_t k = 0; k < r->sweeps[i].n_points; ++k)
      from_orbit += r->sweeps[i].points[k].from_orbit;
    json_object_set_new(o, "method", json_string(spec->simulate_only ? "simulate" : "auto"));
    json_object_set_new(o, "points_from_orbit", json_integer((json_int_t)from_orbit));
    snprintf(rel, sizeof rel, "data/sweep-%s-points.csv", spec->name);
    json_object_set_new(o, "data", json_string(rel));
    double width = 0;
    json_object_set_new(o, "bands", bands_json(&r->sweeps[i], speed, &width, r->sweep_step_rpm[i], err));
    json_object_set_new(o, "chaotic_width", json_real(width));
    const double probe_scale = !strcmp(r->sweeps[i].unit, "m") ? 1e6 : 1;
    json_t *orbits = json_null();
    if (r->have_orbits[i]) {
      orbits = gr__report_continuation_json(&r->orbits[i], r->orbit_period_revs[i],
                                            speed ? display_speed_rpm : display_identity, probe_scale);
      snprintf(rel, sizeof rel, "data/sweep-%s-orbits.csv", spec->name);
      snprintf(base, sizeof base, "%s/%s", r->dir, rel);
      json_object_set_new(orbits, "data", json_string(rel));
      if ((st = gr__report_continuation_csv(base, &r->orbits[i], speed ? display_speed_rpm : display_identity,
                                            probe_scale, err)) != GR_OK) {
        json_decref(orbits);
        json_decref(o);
        return st;
      }
    }
    json_object_set_new(o, "continuation", orbits);
    json_t *failed = json_array();
    for (size_t k = 0; k < r->sweeps[i].n_points; ++k) {
      const gr_sweep_point_t *p = &r->sweeps[i].points[k];
      if (p->status == GR_OK)
        continue;
      json_t *fp = json_object();
      json_object_set_new(fp, "value", json_real(speed ? p->value * RPM : p->value));
      json_object_set_new(fp, "speed_rpm", json_real(p->speed * RPM));
      json_object_set_new(fp, "message", json_string(p->message));
      json_array_append_new(failed, fp);
    }
    json_object_set_new(o, "failed_points", failed);
    json_array_append_new(arr, o);
    char stage[128];
    snprintf(stage, sizeof stage, "sweep %s", spec->name);
    timing(r, stage, t0);
  }
  return GR_OK;
}

/* ---- snapshots ---- */

/* The state of a snapshot from its stroboscopic samples (one per least common forcing period), measured
 * against 1 % of the probe's peak-to-peak as the sweeps do. */
static void snapshot_label(const run_t *r, const gr_simulation_t *sim, size_t probe, int spr, char *out,
                           size_t len) {
  const double period = gr_forcing_period_revs(&r->sys, &r->model);
  const size_t stride = (size_t)llround(period * spr), n = (sim->n_samples - 1) / stride + 1;
  double *x = malloc(n * sizeof *x);
  if (!x)
    return;
  for (size_t i = 0; i < n; ++i)
    x[i] = sim->values[i * stride * sim->n_probes + probe];
  gr_classify_opts_t opt = gr_classify_default_opts();
  opt.min_spread = 0.01 * gr_simulation_peak_to_peak(sim, probe);
  gr_classify_result_t res;
  gr_error_t err;
  gr_error_init(&err);
  if (gr_classify(x, n, 1, NULL, &opt, &res, &err) == GR_OK)
    gr_state_text(res.label, res.period, false, out, len);
  free(x);
}

static gr_status snapshots_section(run_t *r, gr_error_t *err) {
  const gr_analyses_t *a = &r->sys.analyses;
  json_t *arr = json_array();
  json_object_set_new(r->summary, "snapshots", arr);
  for (size_t i = 0; i < a->n_snapshots; ++i) {
    const double t0 = now();
    const double speed = a->snapshots[i];
    gr_probe_t *probes = NULL;
    size_t n = 0, pi = 0, ri = 0;
    gr_status st = gr_probes_with_rate(&r->sys, &r->model, NULL, &probes, &n, &pi, &ri, err);
    if (st != GR_OK)
      return st;
    gr_simulate_request_t req = gr_simulate_request_default(&r->sys);
    req.speed = speed;
    req.probes = probes;
    req.n_probes = n;
    const int spr = gr_samples_per_rev(&r->model, req.samples_per_rev, 32);
    req.samples_per_rev = spr;
    if (req.revs > 50)
      req.revs = 50; /* figures, not statistics: 50 revolutions resolve the spectrum to f_r / 50 */
    say(r, "snapshot at %.0f rpm", speed * RPM);
    gr_simulation_t sim;
    st = gr_simulate(&r->sys, &r->model, &req, &sim, err);
    free(probes);
    if (st != GR_OK)
      return st;
    char dir[PATH_BUF], rel[96];
    snprintf(rel, sizeof rel, "fig/snap-%.0f", speed * RPM);
    snprintf(dir, sizeof dir, "%s/%s", r->dir, rel);
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
      st = gr_error_add(err, GR_E_IO, "run: %s: %s", dir, strerror(errno));
    if (st == GR_OK)
      st = gr_figures_snapshot(&r->sys, &r->model, &sim, pi, ri, speed, spr, dir, err);
    char label[48] = "";
    if (st == GR_OK)
      snapshot_label(r, &sim, pi, spr, label, sizeof label);
    gr_simulation_free(&sim);
    if (st != GR_OK)
      return st;
    json_t *o = json_object(), *figs = json_object();
    json_object_set_new(o, "speed_rpm", json_real(speed * RPM));
    json_object_set_new(o, "label", label[0] ? json_string(label) : json_null());
    const char *kinds[5] = {"time", "spectrum", "phase", "poincare", "orbit"};
    for (int k = 0; k < 5; ++k) {
      char f[160];
      snprintf(f, sizeof f, "%s/%s", rel, kinds[k]);
      json_object_set_new(figs, kinds[k], json_string(f));
    }
    json_object_set_new(o, "figures", figs);
    json_array_append_new(arr, o);
    timing(r, "snapshot", t0);
  }
  return GR_OK;
}

/* ---- variants ---- */

static gr_status comparisons_section(run_t *r, gr_error_t *err) {
  json_t *arr = json_array();
  json_object_set_new(r->summary, "comparisons", arr);
  if (!r->sys.n_variants || !r->sys.analyses.n_sweeps)
    return GR_OK;
  const gr_sweep_spec_t *spec = &r->sys.analyses.sweeps[0];
  const bool speed = !strcmp(spec->param, "speed") || !strcmp(spec->param, "operating.speed");
  for (size_t v = 0; v < r->sys.n_variants; ++v) {
    const gr_variant_t *var = &r->sys.variants[v];
    gr_config_override_t set[GR_MAX_VARIANT_SETS];
    for (size_t k = 0; k < var->n_set; ++k)
      set[k] = (gr_config_override_t){var->set_key[k], var->set_value[k]};
    const double t0 = now();
    gr_system_t vs;
    gr_model_t vm;
    gr_status st = gr_config_load_overrides(r->study_path, set, var->n_set, &vs, err);
    if (st == GR_OK && (st = gr_model_build(&vs, &vm, err)) != GR_OK)
      gr_system_free(&vs);
    if (st != GR_OK)
      return gr_error_add(err, st, "run: variant '%s' (line %d) does not load", var->name, var->src.line);
    gr_sweep_t sw;
    double step;
    char tag[160];
    snprintf(tag, sizeof tag, "%s/%s", spec->name, var->name);
    st = run_sweep(r, &vs, &vm, spec, set, var->n_set, tag, &sw, &step, err);
    gr_band_compare_t *rows = NULL;
    size_t n = 0;
    if (st == GR_OK)
      st = gr_sweep_compare(&r->sweeps[0], &sw, &rows, &n, err);
    if (st == GR_OK) {
      json_t *o = json_object(), *jr = json_array();
      json_object_set_new(o, "name", json_string(var->name));
      json_object_set_new(o, "against", json_string(r->sys.name));
      const double scale = !strcmp(sw.unit, "m") ? 1e6 : 1;
      for (size_t k = 0; k < n; ++k) {
        char sa[32], sb[32];
        gr_state_text(rows[k].label_a, rows[k].period_a, rows[k].failed_a, sa, sizeof sa);
        gr_state_text(rows[k].label_b, rows[k].period_b, rows[k].failed_b, sb, sizeof sb);
        json_t *row = json_object();
        json_object_set_new(row, "from", json_real(speed ? rows[k].from * RPM : rows[k].from));
        json_object_set_new(row, "to", json_real(speed ? rows[k].to * RPM : rows[k].to));
        json_object_set_new(row, "state_a", json_string(sa));
        json_object_set_new(row, "state_b", json_string(sb));
        const double d = scale * (rows[k].rms_b - rows[k].rms_a);
        json_object_set_new(row, "rms_change_um", isfinite(d) ? json_real(d) : json_null());
        json_array_append_new(jr, row);
      }
      json_object_set_new(o, "rows", jr);
      double wa = 0, wb = 0;
      json_decref(bands_json(&r->sweeps[0], speed, &wa, r->sweep_step_rpm[0], err));
      json_decref(bands_json(&sw, speed, &wb, step, err));
      json_object_set_new(o, "chaotic_width_a", json_real(wa));
      json_object_set_new(o, "chaotic_width_b", json_real(wb));
      json_object_set_new(o, "chaotic_width_change_percent",
                          wa > 0 ? json_real(100 * (wb - wa) / wa) : json_null());
      json_array_append_new(arr, o);
    }
    free(rows);
    gr_sweep_free(&sw);
    gr_model_free(&vm);
    gr_system_free(&vs);
    if (st != GR_OK)
      return st;
    char stage[160];
    snprintf(stage, sizeof stage, "variant %s", var->name);
    timing(r, stage, t0);
  }
  return GR_OK;
}

/* ---- criteria ---- */

static const gr_sweep_t *sweep_named(const run_t *r, const char *name) {
  for (size_t i = 0; i < r->sys.analyses.n_sweeps; ++i)
    if (!name[0] || !strcmp(r->sys.analyses.sweeps[i].name, name))
      return &r->sweeps[i];
  return NULL;
}

static json_t *criterion_json(const gr_criterion_result_t *c) {
  json_t *o = json_object();
  json_object_set_new(o, "name", json_string(c->name));
  json_object_set_new(o, "kind", json_string(gr_criterion_kind_name(c->kind)));
  json_object_set_new(o, "passed", json_boolean(c->passed));
  json_object_set_new(o, "value", json_string(c->measured));
  json_object_set_new(o, "limit", json_string(c->limit));
  json_object_set_new(o, "detail", json_string(c->detail));
  return o;
}

static gr_status criteria_section(run_t *r, gr_run_result_t *res, gr_error_t *err) {
  json_t *arr = json_array();
  json_object_set_new(r->summary, "criteria", arr);
  gr_junit_case_t cases[64];
  gr_criterion_result_t results[64];
  size_t n = 0;
  for (size_t i = 0; i < r->sys.n_criteria && n < 64; ++i) {
    const gr_criterion_t *c = &r->sys.criteria[i];
    const gr_sweep_t *sw = sweep_named(r, c->sweep);
    gr_status st = GR_OK;
    gr_criterion_result_t out;
    memset(&out, 0, sizeof out);
    if (c->kind == GR_CRITERION_SEPARATION_MARGIN) {
      if (!r->have_campbell)
        return gr_error_add(err, GR_E_INPUT,
                            "%s:%d:%d: error: criteria[%zu]: separation_margin needs "
                            "analyses.campbell",
                            c->src.file, c->src.line, c->src.column, i);
      gr_criterion_result_t *list = NULL;
      size_t m = 0;
      st = gr_criterion_separation_margin(&r->campbell, c->from, c->to, false, &list, &m, err);
      for (size_t k = 0; st == GR_OK && k < m && n < 64; ++k)
        results[n++] = list[k];
      free(list);
      if (st != GR_OK)
        return st;
      continue;
    }
    if (!sw)
      return gr_error_add(err, GR_E_INPUT,
                          "%s:%d:%d: error: criteria[%zu]: %s needs a sweep in analyses.sweeps", c->src.file,
                          c->src.line, c->src.column, i, gr_criterion_kind_name(c->kind));
    const size_t si = (size_t)(sw - r->sweeps);
    const double step = r->sys.analyses.sweeps[si].step;
    switch (c->kind) {
    case GR_CRITERION_NO_CHAOS:
      st = gr_criterion_no_chaos(sw, c->from, c->to, step, &out, err);
      break;
    case GR_CRITERION_MAX_RMS:
    case GR_CRITERION_MAX_PEAK_TO_PEAK:
      st = gr_criterion_max_probe(sw, c->kind, c->from, c->to, c->limit, &out, err);
      break;
    case GR_CRITERION_NO_CONTACT_LOSS:
      st = gr_criterion_no_contact_loss(sw, c->from, c->to, r->sys.n_meshes ? r->sys.meshes[0].backlash : 0,
                                        &out, err);
      break;
    case GR_CRITERION_BEARING_CLEARANCE:
      st = gr_criterion_bearing_clearance(sw, c->from, c->to, &out, err);
      break;
    case GR_CRITERION_NO_PERIOD_DOUBLING: {
      const size_t k = sw ? (size_t)(sw - r->sweeps) : 0;
      const gr_sweep_spec_t *spec = &r->sys.analyses.sweeps[k];
      st = gr_criterion_no_period_doubling(r->have_orbits[k] ? &r->orbits[k] : NULL,
                                           !strcmp(spec->param, "speed") ||
                                               !strcmp(spec->param, "operating.speed"),
                                           c->from, c->to, &out, err);
      break;
    }
    default:
      break;
    }
    if (st != GR_OK)
      return st;
    results[n++] = out;
  }
  char classname[160];
  snprintf(classname, sizeof classname, "gearrotor.%s", r->sys.name);
  for (size_t k = 0; k < n; ++k) {
    json_array_append_new(arr, criterion_json(&results[k]));
    cases[k] = (gr_junit_case_t){results[k].name,     classname,         results[k].passed,
                                 results[k].measured, results[k].detail, 0};
    res->n_failed += !results[k].passed;
  }
  res->n_criteria = n;
  res->passed = res->n_failed == 0;
  if (r->opt->junit_path)
    return gr_junit_write(r->opt->junit_path, r->sys.name, cases, n, now() - r->started, err);
  return GR_OK;
}

/* ---- summary ---- */

/* The study file's SHA-256 (nettle), so a report names exactly the input it came from. */
static const char *sha256_of(const char *path, char hex[65]) {
  hex[0] = '\0';
  FILE *f = fopen(path, "rb");
  if (!f)
    return hex;
  struct sha256_ctx ctx;
  sha256_init(&ctx);
  unsigned char buf[8192];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, f)) > 0)
    sha256_update(&ctx, got, buf);
  fclose(f);
  uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
  for (int i = 0; i < SHA256_DIGEST_SIZE; ++i)
    snprintf(hex + 2 * i, 3, "%02x", digest[i]);
  return hex;
}

static void provenance(run_t *r) {
  json_t *p = json_object();
  struct utsname u;
  char machine[256] = "unknown";
  if (uname(&u) == 0)
    snprintf(machine, sizeof machine, "%s %s %s, %ld cores", u.sysname, u.release, u.machine,
             sysconf(_SC_NPROCESSORS_ONLN));
  json_object_set_new(p, "version", json_string(r->opt->version ? r->opt->version : "dev"));
  json_object_set_new(p, "commit", r->opt->commit ? json_string(r->opt->commit) : json_null());
  json_object_set_new(p, "solver", json_string(gr_solver_name(r->sys.solver.kind)));
  json_object_set_new(p, "step", json_real(r->sys.solver.step));
  json_object_set_new(p, "rtol", json_real(r->sys.solver.rtol));
  json_object_set_new(p, "atol", json_real(r->sys.solver.atol));
  json_object_set_new(p, "machine", json_string(machine));
  json_object_set_new(p, "mpi_ranks", json_integer(gr_dist_size(r->opt->dist)));
  json_object_set_new(p, "threads", json_integer(r->opt->jobs));
  char started[64];
  const time_t t = time(NULL);
  strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", gmtime(&t));
  json_object_set_new(p, "started", json_string(started));
  json_object_set_new(p, "wall_seconds", json_real(now() - r->started));
  json_object_set_new(p, "timings", json_incref(r->timings));
  json_object_set_new(r->summary, "provenance", p);
}

static int remove_entry(const char *path, const struct stat *st, int type, struct FTW *ftw) {
  (void)st;
  (void)type;
  (void)ftw;
  remove(path);
  return 0;
}

/* Removes a report folder the runner wrote (depth first: files, then their folders). */
static void remove_tree(const char *dir) {
  nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static gr_status run_all(run_t *r, gr_run_result_t *res, gr_error_t *err) {
  gr_status st = make_dirs(r, err);
  if (st != GR_OK)
    return st;
  json_t *study = json_object();
  json_object_set_new(study, "name", json_string(r->sys.name));
  json_object_set_new(study, "title", json_string(r->sys.title));
  json_object_set_new(study, "file", json_string(r->study_path));
  char hex[65];
  json_object_set_new(study, "sha256", json_string(sha256_of(r->study_path, hex)));
  json_object_set_new(r->summary, "schema", json_string("gearrotor-summary/1"));
  json_object_set_new(r->summary, "study", study);
  model_section(r);
  double t0 = now();
  say(r, "assembly picture");
  if ((st = render_assembly(r, err)) != GR_OK)
    return st;
  timing(r, "assembly picture", t0);
  if ((st = modal_section(r, err)) != GR_OK || (st = sweeps_section(r, err)) != GR_OK ||
      (st = snapshots_section(r, err)) != GR_OK || (st = comparisons_section(r, err)) != GR_OK ||
      (st = criteria_section(r, res, err)) != GR_OK)
    return st;
  json_t *verdict = json_object();
  json_object_set_new(verdict, "passed", json_boolean(res->passed));
  json_object_set_new(verdict, "failed", json_integer((json_int_t)res->n_failed));
  json_object_set_new(verdict, "criteria", json_integer((json_int_t)res->n_criteria));
  json_object_set_new(r->summary, "verdict", verdict);
  json_object_set_new(r->summary, "findings", gr__report_findings(r->summary));
  provenance(r);
  char path[PATH_BUF];
  snprintf(path, sizeof path, "%s/summary.json", r->dir);
  if (json_dump_file(r->summary, path, JSON_INDENT(2) | JSON_REAL_PRECISION(10) | JSON_SORT_KEYS) != 0)
    return gr_error_add(err, GR_E_IO, "run: %s: cannot write", path);
  return gr_report_write(r->summary, r->opt->templates_dir, r->dir, err);
}

/* The temporary folders (NAME.tmp-PID, NAME.old-PID) of runs of this study that were killed before
 * they could clean up: their process is gone. A live run's folders are left alone. */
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
    char *end;
    const long pid = strtol(rest + 5, &end, 10);
    if (*end != '\0' || pid <= 0 || (kill((pid_t)pid, 0) == 0 || errno != ESRCH))
      continue;
    char path[PATH_BUF];
    snprintf(path, sizeof path, "%s/%s", out_root, e->d_name);
    remove_tree(path);
  }
  closedir(d);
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
  r->started = now();
  gr_status st = gr_config_load(study_path, &r->sys, err);
  if (st == GR_OK && (st = gr_model_build(&r->sys, &r->model, err)) != GR_OK)
    gr_system_free(&r->sys);
  /* A variant that does not load fails the run before anything is computed, not after the base. */
  if (st == GR_OK && (st = gr_config_check_variants(study_path, &r->sys, err)) != GR_OK) {
    gr_model_free(&r->model);
    gr_system_free(&r->sys);
  }
  /* The templates are used last; a broken one must not cost the whole run. */
  if (st == GR_OK && ((st = gr_report_check_templates(options->templates_dir, err)) != GR_OK ||
                      (st = gr_report_check_meshes(&r->sys, &r->model, err)) != GR_OK)) {
    gr_model_free(&r->model);
    gr_system_free(&r->sys);
  }
  if (st != GR_OK) {
    free(r);
    return st;
  }
  const bool created_root = mkdir(options->out_root, 0777) == 0;
  if (!created_root && errno != EEXIST) {
    st = gr_error_add(err, GR_E_IO, "run: %s: cannot create (%s)", options->out_root, strerror(errno));
  } else {
    snprintf(result->study_dir, sizeof result->study_dir, "%s/%s", options->out_root, r->sys.name);
    snprintf(r->dir, sizeof r->dir, "%s.tmp-%ld", result->study_dir, (long)getpid());
    snprintf(r->journal, sizeof r->journal, "%s/.%s.journal", options->out_root, r->sys.name);
    remove_abandoned(options->out_root, r->sys.name);
    r->summary = json_object();
    r->timings = json_array();
    /* Say before the first sweep point, not after an hour, that the run will not fit. */
    st = gr_report_check_budget(&r->sys, options->jobs > 0 ? options->jobs : 1, options->out_root, err);
    if (st == GR_OK)
      st = run_all(r, result, err);
  }
  if (st == GR_OK) {
    /* Replace an older report only now that the new one is complete. */
    char old[PATH_BUF];
    snprintf(old, sizeof old, "%s.old-%ld", result->study_dir, (long)getpid());
    const bool had = rename(result->study_dir, old) == 0;
    if (rename(r->dir, result->study_dir) != 0) {
      st = gr_error_add(err, GR_E_IO, "run: %s: cannot rename into place (%s)", result->study_dir,
                        strerror(errno));
      if (had)
        rename(old, result->study_dir);
    } else if (had) {
      remove_tree(old);
    }
    /* The report is in place: the chunks kept for a resume have served. */
    if (st == GR_OK)
      remove_tree(r->journal);
  }
  result->n_failed_points = r->failed_points;
  if (st != GR_OK && r->dir[0])
    remove_tree(r->dir);
  if (st != GR_OK && created_root)
    rmdir(options->out_root); /* only if empty: a failed run leaves no folder it made */
  result->wall_seconds = now() - r->started;
  for (size_t i = 0; i < GR_MAX_SWEEPS; ++i)
    gr_sweep_free(&r->sweeps[i]);
  for (size_t i = 0; i < GR_MAX_SWEEPS; ++i)
    if (r->have_orbits[i])
      gr_orbit_diagram_free(&r->orbits[i]);
  if (r->have_campbell)
    gr_campbell_free(&r->campbell);
  json_decref(r->summary);
  json_decref(r->timings);
  gr_model_free(&r->model);
  gr_system_free(&r->sys);
  free(r);
  return st;
}
