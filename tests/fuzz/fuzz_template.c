/* libFuzzer target: template text compiled and rendered against a fixed context, loose and strict.
 * The partial "self" is the input itself, so partial recursion and depth limits are reached too. */
#include "fuzz_check.h"

#include <string.h>

#include "gearrotor/template.h"

typedef struct {
  const uint8_t *data;
  size_t size;
} input_t;

static char *copy_text(const char *p, size_t n) {
  char *s = malloc(n + 1);
  if (s) {
    if (n)
      memcpy(s, p, n);
    s[n] = '\0';
  }
  return s;
}

static gr_status load_partial(void *user, const char *name, gr_template_source_t *src, gr_error_t *err) {
  (void)err;
  const input_t *in = user;
  static const struct {
    const char *name, *text;
  } fixed[] = {
      {"badge", "<span class=\"{{state}}\">{{label}}</span>\n"},
      {"list", "  {{#items}}\n  <li>{{name}}{{.}}</li>\n  {{/items}}\n"},
      {"deep/er.x", "{{#obj}}{{a.b}}{{/obj}}"},
  };
  if (strcmp(name, "self") == 0) {
    src->text = copy_text((const char *)in->data, in->size);
    src->len = in->size;
  } else {
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; ++i)
      if (strcmp(name, fixed[i].name) == 0) {
        src->len = strlen(fixed[i].text);
        src->text = copy_text(fixed[i].text, src->len);
      }
  }
  return GR_OK;
}

static json_t *context(void) {
  json_error_t jerr;
  return json_loads(
      "{\"title\": \"Review <A&B> \\\"q\\\" 'x'\", \"n\": 3, \"r\": 0.125, \"big\": 1e300,"
      " \"t\": true, \"f\": false, \"z\": null, \"e\": \"\", \"state\": \"chaotic\","
      " \"label\": \"\\u00b5m\", \"items\": [1, \"two\", {\"name\": \"three\", \"items\": [4, 5]}],"
      " \"obj\": {\"a\": {\"b\": \"deep\"}, \"list\": []}, \"\\u00e9t\\u00e9\": \"utf8 key\"}",
      0, &jerr);
}

static void render(const gr_template_t *tpl, const json_t *data, input_t *in, int strict) {
  gr_template_options_t opt = {
      .strict = strict, .load = load_partial, .load_user = in, .max_output = (size_t)1 << 20};
  char *out = NULL;
  size_t out_len = 0;
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_template_render(tpl, data, &opt, &out, &out_len, &err);
  if (st == GR_OK) {
    FUZZ_CHECK(out != NULL && out[out_len] == '\0');
    FUZZ_CHECK(out_len <= opt.max_output);
  } else {
    FUZZ_CHECK(out == NULL);
    FUZZ_CHECK(err.count > 0);
  }
  free(out);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  input_t in = {data, size};
  gr_template_t *tpl = NULL;
  gr_error_t err;
  gr_error_init(&err);
  const gr_status st = gr_template_compile((const char *)data, size, "fuzz.html", &tpl, &err);
  if (st != GR_OK) {
    FUZZ_CHECK(tpl == NULL);
    FUZZ_CHECK(err.count > 0 && strstr(err.text, "fuzz.html") != NULL);
    return 0;
  }
  json_t *ctx = context();
  FUZZ_CHECK(ctx != NULL);
  render(tpl, ctx, &in, 0);
  render(tpl, ctx, &in, 1);
  render(tpl, NULL, &in, 0);
  json_decref(ctx);
  gr_template_free(tpl);
  return 0;
}
