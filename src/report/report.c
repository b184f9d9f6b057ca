/* The report: prepares the render data of a summary (report.h lists what is added and why) and writes
 * index.html and style.css into the study folder, each atomically. */
#include "gearrotor/report.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gearrotor/template.h"
#include "report_internal.h"

#define EM_DASH "\xE2\x80\x94"
#define EN_DASH "\xE2\x80\x93"
#define TIMES   "\xC3\x97"

/* The PNG size used for width/height when a figure's file cannot be read: the page still lays out and
 * the page script marks the figure missing. */
#define DEFAULT_FIG_WIDTH  640
#define DEFAULT_FIG_HEIGHT 400

/* ------------------------------------------------------------------------------------------------
 * Numbers as a reader wants them: %.6g (the engine's default) prints 0.00449999 and 2.1034e+07. */
static const char *const SUPERSCRIPT[10] = {"\xE2\x81\xB0", "\xC2\xB9",     "\xC2\xB2",     "\xC2\xB3",
                                            "\xE2\x81\xB4", "\xE2\x81\xB5", "\xE2\x81\xB6", "\xE2\x81\xB7",
                                            "\xE2\x81\xB8", "\xE2\x81\xB9"};
#define SUPERSCRIPT_MINUS "\xE2\x81\xBB"

/* "m × 10ⁿ" with 3 significant digits; printf does the rounding, so 9.996e7 becomes 1 × 10⁸. */
static void format_scientific(double x, char *buf, size_t n) {
  char tmp[64];
  snprintf(tmp, sizeof tmp, "%.2e", x);
  char *e = strchr(tmp, 'e');
  if (!e) {
    snprintf(buf, n, "%s", tmp);
    return;
  }
  long exponent = strtol(e + 1, NULL, 10);
  *e = '\0';
  size_t m = strlen(tmp);
  while (m > 0 && tmp[m - 1] == '0')
    tmp[--m] = '\0';
  if (m > 0 && tmp[m - 1] == '.')
    tmp[--m] = '\0';
  char sup[64] = "";
  if (exponent < 0)
    strcat(sup, SUPERSCRIPT_MINUS);
  char digits[24];
  snprintf(digits, sizeof digits, "%ld", labs(exponent));
  for (const char *d = digits; *d; ++d)
    strcat(sup, SUPERSCRIPT[*d - '0']);
  snprintf(buf, n, "%s " TIMES " 10%s", tmp, sup);
}

static void format_real(double x, int plus, char *buf, size_t n) {
  double a = fabs(x);
  const char *sign = plus && x > 0 ? "+" : "";
  char body[96];
  if (a == 0.0)
    snprintf(body, sizeof body, "0");
  else if (a >= 1e-3 && a < 9999.5)
    snprintf(body, sizeof body, "%.4g", x);
  else if (a >= 9999.5 && a < 99999.5)
    snprintf(body, sizeof body, "%.0f", x);
  else
    format_scientific(x, body, sizeof body);
  snprintf(buf, n, "%s%s", sign, body);
}

void gr__report_format_number(const json_t *number, int plus, int percent, char *buf, size_t n) {
  if (json_is_integer(number)) {
    json_int_t i = json_integer_value(number);
    snprintf(buf, n, "%s%" JSON_INTEGER_FORMAT, plus && i > 0 ? "+" : "", i);
  } else if (json_is_real(number) && percent && fabs(json_real_value(number)) < 99999.5) {
    /* Percentages line up in a column with one decimal ("-3.6", "-19.4"); 4 significant digits would
     * give "-3.623" beside "-19.41". */
    double x = json_real_value(number);
    snprintf(buf, n, "%s%.1f", plus && x > 0 ? "+" : "", x);
  } else if (json_is_real(number)) {
    format_real(json_real_value(number), plus, buf, n);
  } else {
    snprintf(buf, n, EM_DASH);
  }
}

static int ends_with(const char *s, const char *suffix) {
  size_t a = strlen(s), b = strlen(suffix);
  return a >= b && strcmp(s + a - b, suffix) == 0;
}

static int is_signed_key(const char *key) {
  return ends_with(key, "_change_percent") || ends_with(key, "_change_um") ||
         ends_with(key, "difference_percent") || ends_with(key, "change_percent") ||
         ends_with(key, "shift_rpm");
}

/* ------------------------------------------------------------------------------------------------
 * Render data */
static gr_status nomem(gr_error_t *err) {
  return gr_error_add(err, GR_E_NOMEM, "report: out of memory while preparing the render data");
}

static gr_status set_new(json_t *obj, const char *key, json_t *value, gr_error_t *err) {
  if (!value || json_object_set_new(obj, key, value) != 0)
    return nomem(err);
  return GR_OK;
}

/* Adds KEY_text beside every number and null, in every object of the tree. The additions are collected
 * first: inserting into an object while iterating it is not allowed. */
static gr_status add_text_copies(json_t *v, gr_error_t *err) {
  if (json_is_array(v)) {
    size_t i;
    json_t *item;
    json_array_foreach(v, i, item) {
      gr_status st = add_text_copies(item, err);
      if (st != GR_OK)
        return st;
    }
    return GR_OK;
  }
  if (!json_is_object(v))
    return GR_OK;
  json_t *extra = json_object();
  if (!extra)
    return nomem(err);
  const char *key;
  json_t *value;
  gr_status st = GR_OK;
  json_object_foreach(v, key, value) {
    if (json_is_number(value) || json_is_null(value)) {
      char name[256], text[128];
      if (snprintf(name, sizeof name, "%s_text", key) >= (int)sizeof name || json_object_get(v, name))
        continue;
      gr__report_format_number(value, is_signed_key(key), ends_with(key, "_percent"), text, sizeof text);
      st = set_new(extra, name, json_string(text), err);
    } else {
      st = add_text_copies(value, err);
    }
    if (st != GR_OK)
      break;
  }
  if (st == GR_OK && json_object_update(v, extra) != 0)
    st = nomem(err);
  json_decref(extra);
  return st;
}

/* "LO–HI", or "LO" when both print the same; "–" when one is null (a band of failed points). Nothing
 * when the keys are absent. */
static gr_status add_range(json_t *obj, const char *lo_key, const char *hi_key, const char *out_key,
                           gr_error_t *err) {
  const json_t *lo = json_object_get(obj, lo_key), *hi = json_object_get(obj, hi_key);
  if (lo && hi && (json_is_null(lo) || json_is_null(hi)) && !json_object_get(obj, out_key))
    return set_new(obj, out_key, json_string(EN_DASH), err);
  if (!json_is_number(lo) || !json_is_number(hi) || json_object_get(obj, out_key))
    return GR_OK;
  char a[128], b[128], text[300];
  gr__report_format_number(lo, 0, 0, a, sizeof a);
  gr__report_format_number(hi, 0, 0, b, sizeof b);
  if (strcmp(a, b) == 0)
    snprintf(text, sizeof text, "%s", a);
  else
    snprintf(text, sizeof text, "%s" EN_DASH "%s", a, b);
  return set_new(obj, out_key, json_string(text), err);
}

static gr_status add_row_fields(json_t *obj, gr_error_t *err) {
  gr_status st = add_range(obj, "from", "to", "range_text", err);
  if (st == GR_OK)
    st = add_range(obj, "rms_min_um", "rms_max_um", "rms_range_text", err);
  const json_t *a = json_object_get(obj, "state_a"), *b = json_object_get(obj, "state_b");
  if (st == GR_OK && json_is_string(a) && json_is_string(b) && !json_object_get(obj, "state_changed"))
    st = set_new(obj, "state_changed", json_boolean(strcmp(json_string_value(a), json_string_value(b)) != 0),
                 err);
  return st;
}

/* Applies add_row_fields to every object of the tree (bands, comparison rows, and harmlessly others). */
static gr_status add_rows(json_t *v, gr_error_t *err) {
  gr_status st = GR_OK;
  if (json_is_array(v)) {
    size_t i;
    json_t *item;
    json_array_foreach(v, i, item) {
      if ((st = add_rows(item, err)) != GR_OK)
        return st;
    }
  } else if (json_is_object(v)) {
    const char *key;
    json_t *value;
    json_object_foreach(v, key, value) {
      if ((st = add_rows(value, err)) != GR_OK)
        return st;
    }
    st = add_row_fields(v, err);
  }
  return st;
}

static gr_status add_stiffness_differences(json_t *model, gr_error_t *err) {
  size_t i;
  json_t *row;
  json_array_foreach(json_object_get(model, "shaft_stiffness"), i, row) {
    const json_t *m = json_object_get(row, "model_n_per_m"), *r = json_object_get(row, "reference_n_per_m");
    if (!json_is_object(row) || json_object_get(row, "difference_percent"))
      continue;
    json_t *d = json_is_number(m) && json_is_number(r) && json_number_value(r) != 0.0
                    ? json_real(100.0 * (json_number_value(m) / json_number_value(r) - 1.0))
                    : json_null();
    gr_status st = set_new(row, "difference_percent", d, err);
    if (st != GR_OK)
      return st;
    const json_t *pinned = json_object_get(row, "pinned_n_per_m");
    if (!json_object_get(row, "pinned_difference_percent") &&
        (st = set_new(row, "pinned_difference_percent",
                      json_is_number(pinned) && json_is_number(r) && json_number_value(r) != 0.0
                          ? json_real(100.0 * (json_number_value(pinned) / json_number_value(r) - 1.0))
                          : json_null(),
                      err)) != GR_OK)
      return st;
  }
  return GR_OK;
}

/* Width and height from the PNG's IHDR chunk (bytes 16..23, big-endian); 0 when it is not a PNG. */
static int png_size(const char *path, int *w, int *h) {
  static const unsigned char SIG[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  unsigned char b[24];
  FILE *f = fopen(path, "rb");
  if (!f)
    return 0;
  size_t got = fread(b, 1, sizeof b, f);
  fclose(f);
  if (got != sizeof b || memcmp(b, SIG, 8) != 0 || memcmp(b + 12, "IHDR", 4) != 0)
    return 0;
  unsigned long uw =
      (unsigned long)b[16] << 24 | (unsigned long)b[17] << 16 | (unsigned long)b[18] << 8 | b[19];
  unsigned long uh =
      (unsigned long)b[20] << 24 | (unsigned long)b[21] << 16 | (unsigned long)b[22] << 8 | b[23];
  if (uw == 0 || uh == 0 || uw > 100000 || uh > 100000)
    return 0;
  *w = (int)uw;
  *h = (int)uh;
  return 1;
}

static char *join(const char *a, const char *sep, const char *b, const char *c, gr_error_t *err) {
  size_t n = strlen(a) + strlen(sep) + strlen(b) + strlen(c) + 1;
  char *s = gr_calloc(n, 1, err);
  if (s)
    snprintf(s, n, "%s%s%s%s", a, sep, b, c);
  return s;
}

static int file_exists(const char *path) {
  return access(path, R_OK) == 0;
}

typedef struct {
  const char *study_dir;
  gr_error_t *err;
} prep_t;

/* The figure object that replaces a figure value. is_base: value is BASE (BASE.png + BASE.svg), else the
 * PNG's own path. data: the CSV to link, or NULL to look for data/NAME.csv in the study folder. */
static gr_status figure_object(const prep_t *p, const char *value, int is_base, const char *data,
                               json_t **out) {
  *out = NULL;
  char *png = is_base ? join(value, "", ".png", "", p->err) : join(value, "", "", "", p->err);
  char *svg = is_base ? join(value, "", ".svg", "", p->err) : NULL;
  char *png_path = png ? join(p->study_dir, "/", png, "", p->err) : NULL;
  char *csv = NULL;
  gr_status st = png && png_path && (svg || !is_base) ? GR_OK : GR_E_NOMEM;
  if (st == GR_OK && !data) {
    const char *slash = strrchr(value, '/');
    char *rel = join("data/", "", slash ? slash + 1 : value, ".csv", p->err);
    char *abs = rel ? join(p->study_dir, "/", rel, "", p->err) : NULL;
    if (!rel || !abs)
      st = GR_E_NOMEM;
    else if (file_exists(abs))
      csv = rel, rel = NULL;
    free(rel);
    free(abs);
  }
  int w = DEFAULT_FIG_WIDTH, h = DEFAULT_FIG_HEIGHT;
  json_t *fig = NULL;
  if (st == GR_OK) {
    if (!png_size(png_path, &w, &h)) {
      w = DEFAULT_FIG_WIDTH;
      h = DEFAULT_FIG_HEIGHT;
    }
    const char *d = data ? data : csv;
    fig = json_pack("{s:s, s:s, s:o, s:o, s:i, s:i}", "base", value, "png", png, "svg",
                    svg ? json_string(svg) : json_null(), "data", d ? json_string(d) : json_null(), "width",
                    w, "height", h);
    if (!fig)
      st = GR_E_NOMEM;
  }
  GR_FREE_ALL(png, svg, png_path, csv);
  if (st != GR_OK)
    return nomem(p->err);
  *out = fig;
  return GR_OK;
}

/* Replaces obj[key] by its figure object when it is a string (a base, or a PNG path) or a summary
 * figure {base, data}; null or absent stays as it is. A summary figure's data is exactly what it names
 * (null: no data link). */
static gr_status convert_figure(const prep_t *p, json_t *obj, const char *key, int is_base,
                                const char *data) {
  const json_t *v = json_object_get(obj, key);
  json_t *fig;
  gr_status st;
  if (json_is_object(v) && json_is_string(json_object_get(v, "base"))) {
    const json_t *d = json_object_get(v, "data");
    st = figure_object(p, json_string_value(json_object_get(v, "base")), 1,
                       json_is_string(d) ? json_string_value(d) : "", &fig);
    if (st == GR_OK && !json_is_string(d))
      json_object_set_new(fig, "data", json_null());
    return st == GR_OK ? set_new(obj, key, fig, p->err) : st;
  }
  if (!json_is_string(v))
    return GR_OK;
  st = figure_object(p, json_string_value(v), is_base, data, &fig);
  return st == GR_OK ? set_new(obj, key, fig, p->err) : st;
}

static gr_status convert_figure_set(const prep_t *p, json_t *figures, const char *data) {
  if (!json_is_object(figures))
    return GR_OK;
  const char *key;
  json_t *value;
  void *tmp;
  /* Values are replaced, never inserted, so the iteration stays valid. The KEY_text copies beside null
   * figures are text, not figures. */
  json_object_foreach_safe(figures, tmp, key, value) {
    if (ends_with(key, "_text"))
      continue;
    gr_status st = convert_figure(p, figures, key, 1, data);
    if (st != GR_OK)
      return st;
  }
  return GR_OK;
}

static gr_status convert_figures(const prep_t *p, json_t *root) {
  json_t *model = json_object_get(root, "model");
  gr_status st = json_is_object(model) ? convert_figure(p, model, "render", 0, NULL) : GR_OK;
  json_t *campbell = json_object_get(json_object_get(root, "modal"), "campbell");
  if (st == GR_OK && json_is_object(campbell))
    st = convert_figure(p, campbell, "figure", 1, json_string_value(json_object_get(campbell, "data")));
  if (st == GR_OK && json_is_object(campbell))
    st = convert_figure(p, campbell, "figure_shaft_orders", 1,
                        json_string_value(json_object_get(campbell, "data")));
  json_t *response = json_object_get(root, "response");
  if (st == GR_OK && json_is_object(response))
    st = convert_figure(p, response, "figure", 1, json_string_value(json_object_get(response, "data")));
  if (st == GR_OK && json_is_object(response))
    st = convert_figure(p, response, "figure_phase", 1, json_string_value(json_object_get(response, "data")));
  if (st == GR_OK && json_is_object(response))
    st = convert_figure(p, response, "figure_bearings", 1,
                        json_string_value(json_object_get(response, "data")));
  json_t *polar = json_is_object(response) ? json_object_get(response, "figures_polar") : NULL;
  for (size_t k = 0; st == GR_OK && k < json_array_size(polar); ++k)
    st = convert_figure(p, json_array_get(polar, k), "figure", 1,
                        json_string_value(json_object_get(response, "data")));
  /* the linear analyses beside the response: stability against speed, the FRF, the UCS map */
  static const struct {
    const char *section, *key;
  } LINEAR[] = {{"stability", "figure"}, {"frf", "figure"}, {"frf", "figure_phase"}, {"ucs", "figure"}};
  for (size_t k = 0; k < sizeof LINEAR / sizeof LINEAR[0]; ++k) {
    json_t *sec = json_object_get(root, LINEAR[k].section);
    if (st == GR_OK && json_is_object(sec))
      st = convert_figure(p, sec, LINEAR[k].key, 1, json_string_value(json_object_get(sec, "data")));
  }
  size_t i;
  json_t *item;
  json_array_foreach(json_object_get(root, "sweeps"), i, item) {
    if (st == GR_OK)
      st = convert_figure_set(p, json_object_get(item, "figures"),
                              json_string_value(json_object_get(item, "data")));
  }
  json_array_foreach(json_object_get(root, "maps"), i, item) {
    const char *data = json_string_value(json_object_get(item, "data"));
    if (st == GR_OK)
      st = convert_figure(p, item, "figure", 1, data);
    if (st == GR_OK)
      st = convert_figure(p, item, "figure_lambda", 1, data);
  }
  json_array_foreach(json_object_get(root, "snapshots"), i, item) {
    if (st == GR_OK)
      st = convert_figure_set(p, json_object_get(item, "figures"), NULL);
  }
  return st;
}

static int has_content(const json_t *v) {
  return v && !json_is_null(v) && !(json_is_array(v) && json_array_size(v) == 0);
}

static gr_status add_view(json_t *root, gr_error_t *err) {
  static const char *const SECTIONS[] = {"model",  "modal", "response",  "stability", "frf",       "ucs",
                                         "sweeps", "maps",  "snapshots", "variants",  "provenance"};
  json_t *view = json_object();
  if (!view)
    return nomem(err);
  int omitted = 0;
  gr_status st = GR_OK;
  for (size_t k = 0; k < sizeof SECTIONS / sizeof SECTIONS[0] && st == GR_OK; ++k) {
    char flag[32];
    int has = has_content(json_object_get(root, SECTIONS[k]));
    omitted |= !has;
    snprintf(flag, sizeof flag, "has_%s", SECTIONS[k]);
    st = set_new(view, flag, json_boolean(has), err);
  }
  if (st == GR_OK)
    st = set_new(view, "has_omitted", json_boolean(omitted), err);
  if (st != GR_OK) {
    json_decref(view);
    return st;
  }
  return set_new(root, "view", view, err);
}

gr_status gr_report_prepare(const json_t *summary, const char *study_dir, json_t **out, gr_error_t *err) {
  *out = NULL;
  if (!json_is_object(summary))
    return gr_error_add(err, GR_E_INPUT, "report: the summary must be a JSON object");
  if (!study_dir)
    return gr_error_add(err, GR_E_INPUT, "report: no study folder given");
  json_t *root = json_deep_copy(summary);
  if (!root)
    return nomem(err);
  prep_t p = {study_dir, err};
  json_t *model = json_object_get(root, "model");
  /* Derived numbers first, so they get their _text copies too; figures last, so their width and height
   * (layout attributes) are not mistaken for data. */
  gr_status st = json_is_object(model) ? add_stiffness_differences(model, err) : GR_OK;
  if (st == GR_OK)
    st = add_text_copies(root, err);
  if (st == GR_OK)
    st = add_rows(root, err);
  if (st == GR_OK)
    st = convert_figures(&p, root);
  if (st == GR_OK)
    st = add_view(root, err);
  if (st != GR_OK) {
    json_decref(root);
    return st;
  }
  *out = root;
  return GR_OK;
}

/* ------------------------------------------------------------------------------------------------
 * Files */
static gr_status read_file(const char *path, char **text, size_t *len, gr_error_t *err) {
  return gr_read_file(path, 64u << 20, 0, text, len, err);
}

static gr_status render_page(const json_t *data, const char *templates_dir, const char *page, char **html,
                             size_t *len, gr_error_t *err) {
  *html = NULL;
  char *index = join(templates_dir, "/", page, "", err);
  char *partials = join(templates_dir, "/", "partials", "", err);
  gr_template_t *tpl = NULL;
  gr_status st = index && partials ? GR_OK : GR_E_NOMEM;
  if (st == GR_OK)
    st = gr_template_compile_file(index, &tpl, err);
  if (st == GR_OK) {
    gr_template_options_t opt = {.strict = 1, .load = gr_template_load_dir, .load_user = partials};
    st = gr_template_render(tpl, data, &opt, html, len, err);
  }
  gr_template_free(tpl);
  free(index);
  free(partials);
  return st;
}

static gr_status check_study_dir(const char *study_dir, gr_error_t *err) {
  if (access(study_dir, W_OK | X_OK) != 0)
    return gr_error_add(err, GR_E_IO, "%s: study folder is not a writable folder: %s", study_dir,
                        strerror(errno));
  return GR_OK;
}

/* Renders one page of templates_dir into dir/index.html with style.css beside it. Everything that can
 * fail on input is done in memory before the first file is written, and index.html is written last. */
static gr_status write_page(const json_t *data, const char *templates_dir, const char *page, const char *dir,
                            gr_error_t *err) {
  char *html = NULL, *css = NULL, *css_src = NULL, *css_dst = NULL, *index = NULL;
  size_t html_len = 0, css_len = 0;
  gr_status st = check_study_dir(dir, err);
  if (st == GR_OK)
    st = render_page(data, templates_dir, page, &html, &html_len, err);
  if (st == GR_OK) {
    css_src = join(templates_dir, "/", "style.css", "", err);
    css_dst = join(dir, "/", "style.css", "", err);
    index = join(dir, "/", "index.html", "", err);
    st = css_src && css_dst && index ? GR_OK : GR_E_NOMEM;
  }
  if (st == GR_OK)
    st = read_file(css_src, &css, &css_len, err);
  if (st == GR_OK)
    st = gr_write_file(css_dst, css, css_len, err);
  if (st == GR_OK)
    st = gr_write_file(index, html, html_len, err);
  GR_FREE_ALL(html, css, css_src, css_dst, index);
  return st;
}

gr_status gr_report_write(const json_t *summary, const char *templates_dir, const char *study_dir,
                          gr_error_t *err) {
  if (!templates_dir)
    return gr_error_add(err, GR_E_INPUT, "report: no templates folder given");
  json_t *data = NULL;
  gr_status st = gr_report_prepare(summary, study_dir, &data, err);
  if (st == GR_OK)
    st = write_page(data, templates_dir, "index.html", study_dir, err);
  json_decref(data);
  return st;
}

gr_status gr_report_write_index(const json_t *runs, const char *templates_dir, const char *out_dir,
                                gr_error_t *err) {
  if (!templates_dir)
    return gr_error_add(err, GR_E_INPUT, "report: no templates folder given");
  return write_page(runs, templates_dir, "runs.html", out_dir, err);
}
