/* The report: the fixture summary (tests/report/fixtures) rendered with templates/ into a temporary study
 * folder must give a balanced page whose every relative link exists, with the verdict, criteria, bands
 * and well-formatted numbers in it; empty sections must vanish; template errors must name the template
 * line and leave no index.html behind. `test_report --render-into DIR` only writes the fixture page into
 * DIR (for browser_check.sh). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gearrotor/report.h"
#include "report_internal.h"

#define FIXTURES     GR_TEST_DATA "/fixtures"
#define PATH_MAX_LEN 4096

/* ------------------------------------------------------------------------------------------------
 * Files */
static void join_path(char *out, size_t n, const char *dir, const char *rel) {
  if (snprintf(out, n, "%s/%s", dir, rel) >= (int)n)
    fail_msg("path too long: %s/%s", dir, rel);
}

static int copy_file(const char *from, const char *to) {
  FILE *in = fopen(from, "rb");
  FILE *out = in ? fopen(to, "wb") : NULL;
  int ok = in && out;
  char buf[8192];
  size_t n;
  while (ok && (n = fread(buf, 1, sizeof buf, in)) > 0)
    ok = fwrite(buf, 1, n, out) == n;
  if (in)
    fclose(in);
  if (out && fclose(out) != 0)
    ok = 0;
  return ok;
}

static int copy_dir(const char *from, const char *to) {
  if (mkdir(to, 0777) != 0 && errno != EEXIST)
    return 0;
  DIR *d = opendir(from);
  if (!d)
    return 0;
  int ok = 1;
  struct dirent *e;
  while (ok && (e = readdir(d)) != NULL) {
    if (e->d_name[0] == '.')
      continue;
    char a[PATH_MAX_LEN], b[PATH_MAX_LEN];
    join_path(a, sizeof a, from, e->d_name);
    join_path(b, sizeof b, to, e->d_name);
    ok = copy_file(a, b);
  }
  closedir(d);
  return ok;
}

/* What the runner leaves before the report is written: fig/, data/, video/ and summary.json. */
static int copy_fixture(const char *dir) {
  static const char *const SUB[] = {"fig", "data", "video"};
  char a[PATH_MAX_LEN], b[PATH_MAX_LEN];
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return 0;
  for (size_t k = 0; k < 3; ++k) {
    join_path(a, sizeof a, FIXTURES, SUB[k]);
    join_path(b, sizeof b, dir, SUB[k]);
    if (!copy_dir(a, b))
      return 0;
  }
  join_path(b, sizeof b, dir, "summary.json");
  return copy_file(FIXTURES "/summary.json", b);
}

static void remove_tree(const char *path) {
  DIR *d = opendir(path);
  if (d) {
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
      if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
        continue;
      char p[PATH_MAX_LEN];
      join_path(p, sizeof p, path, e->d_name);
      remove_tree(p);
    }
    closedir(d);
    rmdir(path);
  } else {
    unlink(path);
  }
}

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  assert_non_null(s);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = '\0';
  fclose(f);
  return s;
}

static int exists(const char *dir, const char *rel) {
  char p[PATH_MAX_LEN];
  join_path(p, sizeof p, dir, rel);
  return access(p, F_OK) == 0;
}

/* Names in dir that start with prefix (temporary files left by a failed write would). */
static int count_prefixed(const char *dir, const char *prefix) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
  closedir(d);
  return n;
}

typedef struct {
  char dir[PATH_MAX_LEN];
  json_t *summary;
} study_t;

static void study_open(study_t *s) {
  snprintf(s->dir, sizeof s->dir, "/tmp/gr-test-report-XXXXXX");
  assert_non_null(mkdtemp(s->dir));
  assert_true(copy_fixture(s->dir));
  json_error_t jerr;
  s->summary = json_load_file(FIXTURES "/summary.json", 0, &jerr);
  if (!s->summary)
    fail_msg("fixture summary.json: %s:%d: %s", jerr.source, jerr.line, jerr.text);
}

static void study_close(study_t *s) {
  json_decref(s->summary);
  remove_tree(s->dir);
}

/* Renders and returns index.html (caller frees). */
static char *render_ok(study_t *s) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_report_write(s->summary, GR_TEMPLATES_DIR, s->dir, &err);
  if (st != GR_OK)
    fail_msg("gr_report_write failed: %s", err.text);
  char p[PATH_MAX_LEN];
  join_path(p, sizeof p, s->dir, "index.html");
  char *html = read_text(p);
  assert_non_null(html);
  assert_true(exists(s->dir, "style.css"));
  assert_int_equal(count_prefixed(s->dir, "index.html.tmp"), 0);
  assert_int_equal(count_prefixed(s->dir, "style.css.tmp"), 0);
  return html;
}

/* ------------------------------------------------------------------------------------------------
 * Page checks */

/* Every opened tag of a structural kind is closed, in order. Script bodies and comments are skipped;
 * returns the number of tags checked, or fails with the first mismatch. */
static int check_balance(const char *html) {
  static const char *const KINDS[] = {"html",    "head",       "body",  "header", "footer", "nav",   "main",
                                      "section", "article",    "table", "thead",  "tbody",  "tfoot", "tr",
                                      "figure",  "figcaption", "video", "ul",     "ol",     "div",   "p"};
  const char *stack[256];
  size_t depth = 0;
  int checked = 0;
  for (const char *p = strchr(html, '<'); p; p = strchr(p + 1, '<')) {
    if (strncmp(p, "<!--", 4) == 0) {
      p = strstr(p, "-->");
      assert_non_null(p);
      continue;
    }
    if (strncmp(p, "<script", 7) == 0) {
      p = strstr(p, "</script>");
      assert_non_null(p);
      continue;
    }
    int closing = p[1] == '/';
    const char *name = p + 1 + closing;
    size_t len = strspn(name, "abcdefghijklmnopqrstuvwxyz0123456789");
    for (size_t k = 0; k < sizeof KINDS / sizeof KINDS[0]; ++k) {
      if (strlen(KINDS[k]) != len || strncmp(name, KINDS[k], len) != 0)
        continue;
      ++checked;
      if (!closing) {
        assert_true(depth < 256);
        stack[depth++] = KINDS[k];
      } else {
        if (depth == 0)
          fail_msg("</%s> closes nothing (at \"%.40s\")", KINDS[k], p);
        if (stack[depth - 1] != KINDS[k])
          fail_msg("</%s> closes <%s> (at \"%.40s\")", KINDS[k], stack[depth - 1], p);
        --depth;
      }
    }
  }
  if (depth != 0)
    fail_msg("<%s> is never closed", stack[depth - 1]);
  return checked;
}

/* Every src=, href= and poster= value is relative and names a file of the study folder, or is an anchor
 * of the page. Returns how many references were checked. */
static int check_references(const char *html, const char *dir) {
  static const char *const ATTRS[] = {" src=\"", " href=\"", " poster=\""};
  int checked = 0;
  for (size_t a = 0; a < 3; ++a) {
    for (const char *p = strstr(html, ATTRS[a]); p; p = strstr(p + 1, ATTRS[a])) {
      const char *v = p + strlen(ATTRS[a]);
      const char *end = strchr(v, '"');
      assert_non_null(end);
      char ref[PATH_MAX_LEN];
      snprintf(ref, sizeof ref, "%.*s", (int)(end - v), v);
      if (ref[0] == '\0' || ref[0] == '/' || strstr(ref, "://") || strncmp(ref, "data:", 5) == 0)
        fail_msg("reference \"%s\" is empty, absolute or external", ref);
      if (ref[0] == '#') {
        char id[PATH_MAX_LEN + 8];
        snprintf(id, sizeof id, "id=\"%s\"", ref + 1);
        if (!strstr(html, id))
          fail_msg("anchor %s has no element", ref);
      } else if (!exists(dir, ref)) {
        fail_msg("reference \"%s\" does not exist in the study folder", ref);
      }
      ++checked;
    }
  }
  return checked;
}

static int count(const char *html, const char *needle) {
  int n = 0;
  for (const char *p = strstr(html, needle); p; p = strstr(p + 1, needle))
    ++n;
  return n;
}

static void assert_contains(const char *html, const char *needle) {
  if (!strstr(html, needle))
    fail_msg("the page does not contain \"%s\"", needle);
}

static void assert_lacks(const char *html, const char *needle) {
  if (strstr(html, needle))
    fail_msg("the page contains \"%s\"", needle);
}

/* ------------------------------------------------------------------------------------------------
 * Tests */
static void test_format_numbers(void **state) {
  (void)state;
  static const struct {
    const char *json;
    int plus, percent;
    const char *want;
  } CASES[] = {
      {"0.00449999", 0, 0, "0.0045"},
      {"144.28734", 0, 0, "144.3"},
      {"2.1034e7", 0, 0, "2.1 × 10⁷"},
      {"1e-12", 0, 0, "1 × 10⁻¹²"},
      {"5e-6", 0, 0, "5 × 10⁻⁶"},
      {"9.996e7", 0, 0, "1 × 10⁸"},
      {"0.0", 0, 0, "0"},
      {"-15.384615", 1, 1, "-15.4"},
      {"-15.384615", 1, 0, "-15.38"},
      {"89.2", 0, 1, "89.2"},
      {"26", 0, 1, "26"},
      {"-3.623", 1, 1, "-3.6"},
      {"16.54", 1, 0, "+16.54"},
      {"12345.6", 0, 0, "12346"},
      {"9999.7", 0, 0, "10000"},
      {"99999.7", 0, 0, "1 × 10⁵"},
      {"0.000123", 0, 0, "1.23 × 10⁻⁴"},
      {"156", 0, 0, "156"},
      {"100", 1, 0, "+100"},
      {"-3", 1, 0, "-3"},
      {"null", 0, 0, "—"},
  };
  for (size_t k = 0; k < sizeof CASES / sizeof CASES[0]; ++k) {
    json_t *v = json_loads(CASES[k].json, JSON_DECODE_ANY, NULL);
    assert_non_null(v);
    char buf[64];
    gr__report_format_number(v, CASES[k].plus, CASES[k].percent, buf, sizeof buf);
    if (strcmp(buf, CASES[k].want) != 0)
      fail_msg("%s formats as \"%s\", want \"%s\"", CASES[k].json, buf, CASES[k].want);
    json_decref(v);
  }
}

static void test_prepare_adds_view(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  gr_error_t err;
  gr_error_init(&err);
  json_t *data = NULL;
  assert_int_equal(gr_report_prepare(s.summary, s.dir, &data, &err), GR_OK);
  /* The summary itself is left alone. */
  assert_true(json_is_string(json_object_get(json_object_get(s.summary, "model"), "render")));
  json_t *fig = json_object_get(
      json_object_get(json_array_get(json_object_get(data, "sweeps"), 0), "figures"), "bifurcation");
  assert_string_equal(json_string_value(json_object_get(fig, "png")), "fig/sweep-baseline-bifurcation.png");
  assert_string_equal(json_string_value(json_object_get(fig, "svg")), "fig/sweep-baseline-bifurcation.svg");
  assert_string_equal(json_string_value(json_object_get(fig, "data")), "data/sweep-baseline-points.csv");
  /* A summary figure's data is what it names: none for the snapshot's. */
  json_t *snap = json_object_get(
      json_object_get(json_array_get(json_object_get(data, "snapshots"), 0), "figures"), "time");
  assert_string_equal(json_string_value(json_object_get(snap, "png")), "fig/snap-3000-time.png");
  assert_true(json_is_null(json_object_get(snap, "data")));
  assert_int_equal(json_integer_value(json_object_get(fig, "width")), 400);
  assert_int_equal(json_integer_value(json_object_get(fig, "height")), 250);
  json_t *render = json_object_get(json_object_get(data, "model"), "render");
  assert_int_equal(json_integer_value(json_object_get(render, "width")), 480);
  assert_true(json_is_null(json_object_get(render, "svg")));
  json_t *variant = json_array_get(json_object_get(data, "variants"), 0);
  json_t *row = json_array_get(
      json_object_get(json_array_get(json_object_get(json_object_get(variant, "comparison"), "sweeps"), 0),
                      "rows"),
      1);
  assert_true(json_is_true(json_object_get(row, "state_changed")));
  assert_string_equal(json_string_value(json_object_get(row, "range_text")), "7900");
  assert_string_equal(json_string_value(json_object_get(row, "rms_change_um_text")), "+12.95");
  json_t *stiff = json_array_get(json_object_get(json_object_get(data, "model"), "shaft_stiffness"), 0);
  assert_string_equal(json_string_value(json_object_get(stiff, "difference_percent_text")), "-19.4");
  json_t *view = json_object_get(data, "view");
  assert_true(json_is_true(json_object_get(view, "has_sweeps")));
  assert_true(json_is_false(json_object_get(view, "has_omitted")));
  json_decref(data);
  study_close(&s);
}

static void test_fixture_page(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  char *html = render_ok(&s);
  assert_true(check_balance(html) > 100);
  assert_true(check_references(html, s.dir) > 40);
  assert_contains(
      html, "<strong>FAIL</strong> · 2 of 5 acceptance criteria failed over the base and its variants.");
  assert_contains(html, "<th scope=\"row\">no chaos in the operating range</th>");
  /* the bearing dynamic loads of the unbalance response: one row per bearing */
  assert_contains(html, "<table class=\"data response-bearings\">");
  assert_contains(html, "<tr><td>driver-left</td><td>driver</td><td class=\"num\">1 × 10⁸, 1 × 10⁸</td>");
  assert_contains(html, "<td class=\"num\">93.85</td><td class=\"num\">8660</td>");
  /* the base's failed criterion, the variant's, its section's badge, the failed cases (2), and the
   * critical speed within its margin in the near and the full table */
  assert_int_equal(count(html, "class=\"badge fail\""), 7);
  assert_contains(html, "<tr class=\"crit-margin\"><td class=\"num\">8657</td>");
  /* Table 3's layout: band, state, RMS range, dominant frequencies. */
  assert_contains(html,
                  "<td class=\"num\">2000–7800</td><td><span class=\"state state-period-1\">period-1</span>"
                  "</td><td class=\"num\">0.629–17.3</td><td>f_m, 2 f_m, 0.5 f_m</td>");
  assert_contains(html, "<td class=\"num\">8000</td><td><span class=\"state state-chaotic\">chaotic</span>");
  /* Numbers as a reader wants them, not %.6g. */
  assert_contains(html, "<td class=\"num\">0.0045</td>");
  assert_contains(html, "<td class=\"num\">144.3</td>");
  assert_contains(html,
                  "<td class=\"num\">2.1 × 10⁷</td><td class=\"num\">2.2 × 10⁷</td><td class=\"num\">2.61 × "
                  "10⁷</td><td class=\"num\">-19.4</td><td class=\"num\">-15.7</td>");
  assert_lacks(html, "0.00449999");
  assert_lacks(html, "e+07");
  /* The gear loads of the speed sweep that has them (docs/gear-loads.md): K_v and where, the ISO K_v
   * there and N_ref, the bearing table; none for the sweep whose gear_loads is null. */
  assert_int_equal(count(html, "<h4>Gear loads</h4>"), 1);
  assert_contains(html, "id=\"gear-loads-baseline\"");
  assert_contains(html, "<td>mesh</td><td class=\"num\">886.8</td><td class=\"num\">1.466 at 8000 rpm</td>"
                        "<td class=\"num\">2.574</td><td class=\"num\">5487</td>");
  assert_contains(html,
                  "<td>driver-left</td><td class=\"num\">414.2</td><td class=\"num\">424.6 at 8000 rpm</td>");
  /* Comparisons: percent change, or why there is none. */
  assert_contains(html, "-15.4 %");
  assert_contains(html, "no per-cent change: the base has no chaotic band");
  assert_int_equal(count(html, "<tr class=\"changed\">"), 3);
  /* Figures: one <img> each, with the PNG's size, its SVG and CSV links; videos with their posters. */
  /* The state map: its figure, its counts and each row's states in words. */
  assert_contains(html, "<section id=\"maps\">");
  assert_contains(html, "<td class=\"num\">10</td><td>chaotic 8000 rpm</td>");
  assert_contains(html, "<img src=\"fig/map-te.png\"");
  assert_int_equal(count(html, "<img "), 20);
  assert_contains(html,
                  "<img src=\"fig/sweep-te10-rms.png\" alt=\"RMS of mesh.dte against speed, sweep te10\" "
                  "width=\"400\" height=\"250\">");
  assert_contains(html,
                  "<a href=\"fig/campbell.svg\">SVG</a> · <a href=\"data/campbell.csv\">data (CSV)</a>");
  assert_lacks(html, "sweep-te10-lambda1");
  assert_int_equal(count(html, "<video "), 2);
  assert_contains(
      html, "<video src=\"video/mode-1.mp4\" poster=\"fig/mode-1.png\" controls loop muted playsinline");
  /* Every section and its nav link; nothing left out, so no "not part of this study" line. */
  static const char *const IDS[] = {"summary",   "model",    "modal",     "sweeps",
                                    "snapshots", "variants", "provenance"};
  for (size_t k = 0; k < 7; ++k) {
    char a[64], b[64];
    snprintf(a, sizeof a, "<section id=\"%s\">", IDS[k]);
    snprintf(b, sizeof b, "<a href=\"#%s\">", IDS[k]);
    assert_int_equal(count(html, a), 1);
    assert_int_equal(count(html, b), 1);
  }
  assert_lacks(html, "Not part of this study");
  assert_contains(html, "<code class=\"hash\">3f1c9a4be0d27d16");
  assert_lacks(html, "{{");
  free(html);
  study_close(&s);
}

static void test_passed_verdict(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  json_t *verdict = json_object_get(s.summary, "verdict");
  json_object_set_new(verdict, "passed", json_true());
  json_object_set_new(verdict, "failed", json_integer(0));
  char *html = render_ok(&s);
  assert_contains(
      html, "<strong>PASS</strong> · all 5 acceptance criteria are met, in the base and every variant.");
  assert_lacks(html, "verdict-fail");
  free(html);
  study_close(&s);
}

static void test_empty_sections_vanish(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  json_object_set_new(s.summary, "sweeps", json_array());
  json_object_set_new(s.summary, "snapshots", json_array());
  json_object_set_new(s.summary, "maps", json_array());
  json_object_set_new(s.summary, "variants", json_array());
  json_object_set_new(s.summary, "modal", json_null());
  char *html = render_ok(&s);
  check_balance(html);
  check_references(html, s.dir);
  static const char *const GONE[] = {"sweeps", "snapshots", "variants", "modal", "maps"};
  for (size_t k = 0; k < 5; ++k) {
    char a[64], b[64];
    snprintf(a, sizeof a, "id=\"%s\"", GONE[k]);
    snprintf(b, sizeof b, "href=\"#%s\"", GONE[k]);
    assert_lacks(html, a);
    assert_lacks(html, b);
  }
  assert_lacks(html, "<video");
  assert_lacks(html, "<table class=\"data bands\">");
  assert_contains(html, "<section id=\"model\">");
  assert_contains(html, "<section id=\"provenance\">");
  assert_contains(html, "Not part of this study (no data):");
  assert_contains(html, "<span class=\"tag\">sweeps</span>");
  assert_contains(html, "<span class=\"tag\">state maps</span>");
  assert_contains(html, "<span class=\"tag\">modes</span>");
  assert_lacks(html, "<span class=\"tag\">model</span>");
  /* Only the render is left of the figures. */
  assert_int_equal(count(html, "<img "), 1);
  free(html);
  study_close(&s);
}

/* Line (from 1) of the first line of a template file that contains needle. */
static int template_line(const char *file, const char *needle) {
  char *text = read_text(file);
  assert_non_null(text);
  char *hit = strstr(text, needle);
  assert_non_null(hit);
  int line = 1;
  for (char *p = text; p < hit; ++p)
    line += *p == '\n';
  free(text);
  return line;
}

static void test_strict_error_names_template_line(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  json_object_del(json_array_get(json_object_get(s.summary, "criteria"), 0), "limit");
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_report_write(s.summary, GR_TEMPLATES_DIR, s.dir, &err), GR_E_INPUT);
  char want[PATH_MAX_LEN];
  snprintf(want, sizeof want, "partials/summary.html:%d:",
           template_line(GR_TEMPLATES_DIR "/partials/summary.html", "{{limit}}"));
  if (!strstr(err.text, want) || !strstr(err.text, "limit"))
    fail_msg("error does not name %s and the key: %s", want, err.text);
  assert_non_null(strstr(err.text, "included from"));
  assert_false(exists(s.dir, "index.html"));
  assert_false(exists(s.dir, "style.css"));
  assert_int_equal(count_prefixed(s.dir, "index.html"), 0);
  study_close(&s);
}

static void test_failed_render_keeps_previous_page(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  char *before = render_ok(&s);
  json_object_del(s.summary, "sweeps"); /* a missing optional section is an error, not an empty one */
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_report_write(s.summary, GR_TEMPLATES_DIR, s.dir, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "sweeps"));
  assert_non_null(strstr(err.text, "summary.html:"));
  char p[PATH_MAX_LEN];
  join_path(p, sizeof p, s.dir, "index.html");
  char *after = read_text(p);
  assert_non_null(after);
  assert_string_equal(before, after);
  assert_int_equal(count_prefixed(s.dir, "index.html"), 1);
  free(before);
  free(after);
  study_close(&s);
}

static void test_deterministic(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  char *a = render_ok(&s);
  char *b = render_ok(&s);
  assert_string_equal(a, b);
  free(a);
  free(b);
  study_close(&s);
}

/* A figure links the data file the summary names for it, and none when it names none. */
static void test_figure_data_links_as_given(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  char p[PATH_MAX_LEN];
  join_path(p, sizeof p, s.dir, "data/snap-3000-time.csv");
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs("time_ms,mesh.dte [um]\n0,0\n", f);
  fclose(f);
  json_t *time = json_object_get(
      json_object_get(json_array_get(json_object_get(s.summary, "snapshots"), 0), "figures"), "time");
  json_object_set_new(time, "data", json_string("data/snap-3000-time.csv"));
  char *html = render_ok(&s);
  assert_int_equal(count(html, "href=\"data/snap-3000-time.csv\""), 1);
  assert_lacks(html, "data/snap-8000-time.csv");
  check_references(html, s.dir);
  free(html);
  study_close(&s);
}

static void test_missing_figure_still_renders(void **state) {
  (void)state;
  study_t s;
  study_open(&s);
  char p[PATH_MAX_LEN];
  join_path(p, sizeof p, s.dir, "fig/campbell.png");
  assert_int_equal(unlink(p), 0);
  char *html = render_ok(&s);
  /* The page keeps its layout with the default size; the page script marks the figure missing
   * (browser_check.sh sees that side). */
  assert_contains(html,
                  "<img src=\"fig/campbell.png\" alt=\"Campbell diagram: natural frequencies against speed "
                  "with every excitation order\" width=\"640\" height=\"400\">");
  free(html);
  study_close(&s);
}

static void test_io_and_input_errors(void **state) {
  (void)state;
  json_t *summary = json_load_file(FIXTURES "/summary.json", 0, NULL);
  assert_non_null(summary);
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_report_write(summary, GR_TEMPLATES_DIR, "/nonexistent/gr-study", &err), GR_E_IO);
  assert_non_null(strstr(err.text, "/nonexistent/gr-study"));
  gr_error_init(&err);
  assert_int_equal(gr_report_write(summary, "/nonexistent/templates", "/tmp", &err), GR_E_IO);
  assert_non_null(strstr(err.text, "/nonexistent/templates/index.html"));
  json_t *array = json_array();
  gr_error_init(&err);
  assert_int_equal(gr_report_write(array, GR_TEMPLATES_DIR, "/tmp", &err), GR_E_INPUT);
  json_decref(array);
  json_decref(summary);
}

static int render_into(const char *dir) {
  json_t *summary = json_load_file(FIXTURES "/summary.json", 0, NULL);
  if (!summary || !copy_fixture(dir)) {
    fprintf(stderr, "test_report: cannot set up the fixture in %s\n", dir);
    json_decref(summary);
    return 1;
  }
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = gr_report_write(summary, GR_TEMPLATES_DIR, dir, &err);
  json_decref(summary);
  if (st != GR_OK) {
    fprintf(stderr, "%s\n", err.text);
    return 1;
  }
  printf("%s/index.html\n", dir);
  return 0;
}

int main(int argc, char **argv) {
  if (argc == 3 && strcmp(argv[1], "--render-into") == 0)
    return render_into(argv[2]);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_format_numbers),
      cmocka_unit_test(test_prepare_adds_view),
      cmocka_unit_test(test_fixture_page),
      cmocka_unit_test(test_passed_verdict),
      cmocka_unit_test(test_empty_sections_vanish),
      cmocka_unit_test(test_strict_error_names_template_line),
      cmocka_unit_test(test_failed_render_keeps_previous_page),
      cmocka_unit_test(test_deterministic),
      cmocka_unit_test(test_figure_data_links_as_given),
      cmocka_unit_test(test_missing_figure_still_renders),
      cmocka_unit_test(test_io_and_input_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
