/* `gearrotor run -o` end to end on a small study (tests/data/report-smoke.yaml): the folder holds
 * every file the report links, summary.json has the documented sections, the criteria set the exit
 * status and the JUnit file, and a failed run leaves no folder behind. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <jansson.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define OUT GR_TEST_OUT

static int run(const char *args, char *out, size_t len) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "'%s' %s 2>/dev/null", GR_CLI_PATH, args);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  size_t n = fread(out, 1, len - 1, p);
  out[n] = '\0';
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f)
    fail_msg("%s is missing", path);
  fseek(f, 0, SEEK_END);
  const long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = '\0';
  fclose(f);
  return s;
}

static bool exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Every src="..." and href="..." of the page that is a relative link names a file of the folder. */
static size_t check_links(const char *html, const char *dir) {
  size_t n = 0;
  const char *attrs[] = {"src=\"", "href=\"", "poster=\""};
  for (int a = 0; a < 3; ++a)
    for (const char *p = strstr(html, attrs[a]); p; p = strstr(p + 1, attrs[a])) {
      const char *v = p + strlen(attrs[a]), *e = strchr(v, '"');
      if (!e || e == v || *v == '#' || !strncmp(v, "http", 4) || !strncmp(v, "mailto:", 7))
        continue;
      char path[2048];
      snprintf(path, sizeof path, "%s/%.*s", dir, (int)(e - v), v);
      if (!exists(path))
        fail_msg("the report links %.*s, which is not in the folder", (int)(e - v), v);
      ++n;
    }
  return n;
}

static void test_report_folder(void **state) {
  (void)state;
  int rc = system("rm -rf " OUT);
  char out[4096];
  rc =
      run("run '" GR_SOURCE_DIR "/tests/data/report-smoke.yaml' -o " OUT " --junit " OUT "/junit.xml --quiet",
          out, sizeof out);
  /* One critical speed of the coarse seed model sits 8 % above the range where API 684 asks for 26 %:
   * a failed criterion, exit status 1. */
  assert_int_equal(rc, 1);
  assert_string_equal(out, OUT "/report-smoke/index.html\n");
  const char *dir = OUT "/report-smoke";
  const char *files[] = {"index.html",       "summary.json",     "style.css",        "fig/assembly.png",
                         "fig/campbell.png", "fig/campbell.svg", "video/mode-2.mp4", "fig/mode-2.png"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, files[i]);
    if (!exists(path))
      fail_msg("%s was not written", path);
  }
  char *html = slurp(OUT "/report-smoke/index.html");
  assert_true(check_links(html, dir) >= 10);
  assert_non_null(strstr(html, "</html>"));
  assert_non_null(strstr(html, "separation_margin"));
  free(html);

  json_error_t e;
  json_t *s = json_load_file(OUT "/report-smoke/summary.json", 0, &e);
  assert_non_null(s);
  const char *sections[] = {"schema", "study",  "verdict",   "findings",    "criteria",  "model",
                            "modal",  "sweeps", "snapshots", "comparisons", "provenance"};
  for (size_t i = 0; i < sizeof sections / sizeof sections[0]; ++i)
    if (!json_object_get(s, sections[i]))
      fail_msg("summary.json has no '%s'", sections[i]);
  assert_string_equal(json_string_value(json_object_get(s, "schema")), "gearrotor-summary/1");
  json_t *verdict = json_object_get(s, "verdict");
  assert_false(json_boolean_value(json_object_get(verdict, "passed")));
  const size_t n_criteria = (size_t)json_integer_value(json_object_get(verdict, "criteria"));
  const size_t n_failed = (size_t)json_integer_value(json_object_get(verdict, "failed"));
  assert_true(n_criteria >= 4 && n_failed >= 1);
  assert_int_equal(json_array_size(json_object_get(s, "criteria")), n_criteria);
  json_t *sweep = json_array_get(json_object_get(s, "sweeps"), 0);
  assert_non_null(json_object_get(sweep, "bands"));
  assert_int_equal(json_array_size(json_object_get(s, "comparisons")), 1);
  assert_int_equal(strlen(json_string_value(json_object_get(json_object_get(s, "study"), "sha256"))), 64);
  /* The study's "# assumed: why" comments become the assumed-values table. */
  json_t *assumed = json_object_get(json_object_get(s, "model"), "assumed");
  bool torque = false;
  size_t ai;
  json_t *row;
  json_array_foreach(assumed, ai, row) {
    if (!strcmp(json_string_value(json_object_get(row, "name")), "drive: torque")) {
      torque = true;
      assert_string_equal(json_string_value(json_object_get(row, "value")), "50 N*m");
      assert_non_null(strstr(json_string_value(json_object_get(row, "why")), "the paper gives no torque"));
    }
  }
  assert_true(torque);
  json_decref(s);

  char *junit = slurp(OUT "/junit.xml");
  char expect[128];
  snprintf(expect, sizeof expect, "tests=\"%zu\" failures=\"%zu\"", n_criteria, n_failed);
  assert_non_null(strstr(junit, expect));
  free(junit);
  rc = system("rm -rf " OUT);
  (void)rc;
}

/* A study that cannot run (bad input) exits 2 and leaves no report folder, not even a temporary one. */
static void test_failed_run_leaves_nothing(void **state) {
  (void)state;
  int rc = system("rm -rf " OUT " && mkdir -p " OUT);
  char out[4096];
  rc = run("run /nonexistent/study.yaml -o " OUT, out, sizeof out);
  assert_true(rc == 2 || rc == 4);
  assert_string_equal(out, "");
  rc = system("test -z \"$(ls -A " OUT ")\"");
  assert_int_equal(rc, 0);
  rc = system("rm -rf " OUT);
  (void)rc;
}

/* Several studies in one run: each gets its folder and OUT/index.html links them with their verdicts. */
static void test_several_studies(void **state) {
  (void)state;
  int rc = system("rm -rf " OUT " && mkdir -p " OUT
                  " && sed 's/  name: report-smoke/  name: report-smoke-b/' '" GR_SOURCE_DIR
                  "/tests/data/report-smoke.yaml' > " OUT "/b.yaml");
  assert_int_equal(rc, 0);
  char out[4096];
  rc = run("run '" GR_SOURCE_DIR "/tests/data/report-smoke.yaml' " OUT "/b.yaml -o " OUT "/runs --quiet", out,
           sizeof out);
  assert_int_equal(rc, 1); /* both fail their separation-margin criterion */
  assert_non_null(strstr(out, OUT "/runs/index.html\n"));
  char *html = slurp(OUT "/runs/index.html");
  assert_non_null(strstr(html, "href=\"report-smoke/index.html\""));
  assert_non_null(strstr(html, "href=\"report-smoke-b/index.html\""));
  assert_true(check_links(html, OUT "/runs") >= 3);
  free(html);
  rc = run("run '" GR_SOURCE_DIR "/tests/data/report-smoke.yaml' " OUT "/b.yaml", out, sizeof out);
  assert_int_equal(rc, 2); /* several studies need -o */
  rc = system("rm -rf " OUT);
  (void)rc;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_report_folder),
      cmocka_unit_test(test_failed_run_leaves_nothing),
      cmocka_unit_test(test_several_studies),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
