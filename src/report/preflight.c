/* Checks made before a study starts computing, so that what can only fail at the end (a template that
 * does not parse, an output folder that cannot be written) fails in the first second instead of after
 * an hour of sweeps. */
#include "gearrotor/render.h"
#include "gearrotor/report.h"
#include "gearrotor/template.h"

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PATH_BUF 4096
/* Partials nest (a partial may include others); deeper than this is a loop. */
#define MAX_NESTING 16

static gr_status check_template_file(const char *templates_dir, const char *path, int depth, gr_error_t *err);

/* Every partial a template names ({{> name}}) must exist and compile, recursively. The engine resolves
 * partials only while rendering, which is the last step of a run. */
static gr_status check_partials_of(const char *templates_dir, const char *text, const char *path, int depth,
                                   gr_error_t *err) {
  for (const char *p = strstr(text, "{{>"); p; p = strstr(p + 3, "{{>")) {
    const char *name = p + 3;
    while (*name == ' ')
      ++name;
    const char *end = strstr(name, "}}");
    if (!end)
      break; /* the compile step has already reported an unclosed tag */
    size_t len = (size_t)(end - name);
    while (len && name[len - 1] == ' ')
      --len;
    char partial[PATH_BUF];
    snprintf(partial, sizeof partial, "%s/partials/%.*s.html", templates_dir, (int)len, name);
    if (access(partial, R_OK) != 0) {
      int line = 1;
      for (const char *q = text; q < p; ++q)
        line += *q == '\n';
      return gr_error_add(err, GR_E_IO, "%s:%d: error: partial '%.*s': %s: %s", path, line, (int)len, name,
                          partial, strerror(errno));
    }
    gr_status st = check_template_file(templates_dir, partial, depth + 1, err);
    if (st != GR_OK)
      return st;
  }
  return GR_OK;
}

static gr_status check_template_file(const char *templates_dir, const char *path, int depth,
                                     gr_error_t *err) {
  if (depth > MAX_NESTING)
    return gr_error_add(err, GR_E_INPUT,
                        "%s: error: partials nest deeper than %d (a partial includes itself?)", path,
                        MAX_NESTING);
  gr_template_t *tpl = NULL;
  gr_status st = gr_template_compile_file(path, &tpl, err);
  gr_template_free(tpl);
  if (st != GR_OK)
    return st;
  char *text = NULL;
  size_t len = 0;
  if ((st = gr_read_file(path, 16u << 20, 0, &text, &len, err)) != GR_OK)
    return st;
  st = check_partials_of(templates_dir, text, path, depth, err);
  free(text);
  return st;
}

gr_status gr_report_check_templates(const char *templates_dir, gr_error_t *err) {
  if (!templates_dir)
    return gr_error_add(err, GR_E_INPUT, "report: no templates folder given");
  static const char *pages[] = {"index.html", "runs.html"};
  char path[PATH_BUF];
  for (size_t i = 0; i < sizeof pages / sizeof pages[0]; ++i) {
    snprintf(path, sizeof path, "%s/%s", templates_dir, pages[i]);
    gr_status st = check_template_file(templates_dir, path, 0, err);
    if (st != GR_OK)
      return gr_error_add(err, st, "report: the templates in %s cannot be used (GEARROTOR_TEMPLATES)",
                          templates_dir);
  }
  snprintf(path, sizeof path, "%s/style.css", templates_dir);
  if (access(path, R_OK) != 0)
    return gr_error_add(err, GR_E_IO, "%s: %s (the report's style sheet)", path, strerror(errno));
  return GR_OK;
}

gr_status gr_report_check_meshes(const gr_system_t *sys, const gr_model_t *model, gr_error_t *err) {
  bool any = false;
  for (size_t i = 0; i < sys->n_shafts; ++i)
    any |= sys->shafts[i].mesh.given;
  for (size_t i = 0; i < sys->n_gears; ++i)
    any |= sys->gears[i].mesh.given;
  for (size_t i = 0; i < sys->n_bearings; ++i)
    any |= sys->bearings[i].mesh.given;
  if (!any)
    return GR_OK;
  /* Loading the files is the check: assimp alone knows whether bytes are a mesh. */
  gr_render_scene_t *scene = NULL;
  const gr_status st = gr_render_scene_build(sys, model, NULL, &scene, err);
  gr_render_scene_free(scene);
  return st;
}
