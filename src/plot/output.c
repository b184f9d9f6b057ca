/* Files: the PNG pass (2x scale, written with libpng), the SVG pass (cairo's SVG surface into memory,
 * then given a <title>, a <desc> and an invisible text layer, since cairo 1.16 draws text as glyph
 * outlines only), and the temporary-name-then-rename that keeps a failed run from leaving half a file. */
#include "plot_internal.h"

#include <cairo-svg.h>
#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- growable byte buffer ---------------------------------------------------------------------- */

typedef struct {
  char *data;
  size_t n, cap;
  int failed;
} buf_t;

static void buf_put(buf_t *b, const char *s, size_t n) {
  if (b->failed)
    return;
  if (b->n + n + 1 > b->cap) {
    size_t c = b->cap ? b->cap : 65536;
    while (c < b->n + n + 1)
      c *= 2;
    char *p = realloc(b->data, c);
    if (!p) {
      b->failed = 1;
      return;
    }
    b->data = p;
    b->cap = c;
  }
  memcpy(b->data + b->n, s, n);
  b->n += n;
  b->data[b->n] = '\0';
}

static void buf_puts(buf_t *b, const char *s) {
  buf_put(b, s, strlen(s));
}

static void buf_escaped(buf_t *b, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
    case '&':
      buf_puts(b, "&amp;");
      break;
    case '<':
      buf_puts(b, "&lt;");
      break;
    case '>':
      buf_puts(b, "&gt;");
      break;
    case '"':
      buf_puts(b, "&quot;");
      break;
    default:
      buf_put(b, s, 1);
    }
  }
}

static cairo_status_t buf_write(void *closure, const unsigned char *data, unsigned int length) {
  buf_t *b = closure;
  buf_put(b, (const char *)data, length);
  return b->failed ? CAIRO_STATUS_NO_MEMORY : CAIRO_STATUS_SUCCESS;
}

/* ---- files: the core output primitives (a temporary beside the target, renamed at commit) ------ */

typedef struct {
  char *target;
  gr_out_t out;
  FILE *f;
} tmpfile_t;

static gr_status tmp_open(const char *base, const char *ext, tmpfile_t *t, gr_error_t *err) {
  memset(t, 0, sizeof *t);
  t->out.fd = -1;
  t->target = gr_strdup_printf(err, "%s%s", base, ext);
  if (!t->target)
    return GR_E_NOMEM;
  gr_status st = gr_out_open(t->target, &t->out, err);
  if (st == GR_OK)
    t->f = t->out.f;
  return st;
}

/* Ends the writing; the commit (rename) follows in tmp_commit, after every part of the figure is
 * written, so a failure leaves neither file half-done. */
static gr_status tmp_close(tmpfile_t *t, gr_error_t *err) {
  (void)t;
  (void)err;
  return GR_OK;
}

static gr_status tmp_commit(tmpfile_t *t, gr_error_t *err) {
  t->f = NULL;
  return gr_out_commit(&t->out, err);
}

static void tmp_discard(tmpfile_t *t) {
  gr_out_abort(&t->out);
  free(t->target);
  t->f = NULL;
  t->target = NULL;
}

/* ---- PNG --------------------------------------------------------------------------------------- */

typedef struct {
  char message[256];
} png_ctx_t;

static void png_error_cb(png_structp png, png_const_charp msg) {
  png_ctx_t *ctx = png_get_error_ptr(png);
  snprintf(ctx->message, sizeof ctx->message, "%s", msg);
  png_longjmp(png, 1);
}

static void png_warning_cb(png_structp png, png_const_charp msg) {
  (void)png;
  (void)msg;
}

/* Where the encoder's bytes go: a FILE or a growable buffer. */
typedef struct {
  FILE *f;
  buf_t *mem;
} png_sink_t;

static void png_sink_write(png_structp png, png_bytep data, size_t length) {
  png_sink_t *sink = png_get_io_ptr(png);
  if (sink->f) {
    if (fwrite(data, 1, length, sink->f) != length)
      png_error(png, strerror(errno));
  } else {
    buf_put(sink->mem, (const char *)data, length);
    if (sink->mem->failed)
      png_error(png, "out of memory");
  }
}

static void png_sink_flush(png_structp png) {
  png_sink_t *sink = png_get_io_ptr(png);
  if (sink->f)
    fflush(sink->f);
}

/* Encodes a cairo image (premultiplied native-endian 0xAARRGGBB words) as 8-bit RGB, or RGBA with
 * `alpha`. Figures are opaque (the background is white): RGB is a quarter smaller and as exact. */
static gr_status encode_png(cairo_surface_t *img, bool alpha, png_sink_t *sink, const char *path,
                            unsigned char *row, gr_error_t *err) {
  const int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
  const int stride = cairo_image_surface_get_stride(img);
  const unsigned char *data = cairo_image_surface_get_data(img);
  png_ctx_t ctx = {{0}};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, png_error_cb, png_warning_cb);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    return gr_error_add(err, GR_E_NOMEM, "plot: cannot start a PNG writer for %s", path);
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return gr_error_add(err, GR_E_IO, "plot: writing %s failed: %s", path, ctx.message);
  }
  png_set_write_fn(png, sink, png_sink_write, png_sink_flush);
  png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8,
               alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  /* 2 x 96 dpi = 192 dpi = 7559 px/m: viewers that honour pHYs show the figure at its CSS size */
  png_set_pHYs(png, info, 7559, 7559, PNG_RESOLUTION_METER);
  /* figures are flat areas and thin lines: the "up" filter alone at zlib level 3 gives files 1 % larger
   * than adaptive filtering at level 6 and takes a sixth off the CPU time of a whole figure (bench_plot) */
  png_set_filter(png, 0, PNG_FILTER_UP);
  png_set_compression_level(png, alpha ? 6 : 3);
  png_write_info(png, info);
  const int channels = alpha ? 4 : 3;
  for (int y = 0; y < h; y++) {
    const unsigned char *src = data + (size_t)y * (size_t)stride;
    for (int x = 0; x < w; x++) {
      uint32_t p;
      memcpy(&p, src + 4 * (size_t)x, 4);
      unsigned r = (p >> 16) & 0xffu, g = (p >> 8) & 0xffu, b = p & 0xffu, a = p >> 24;
      if (alpha && a != 0 && a != 255) { /* un-premultiply */
        r = (r * 255 + a / 2) / a;
        g = (g * 255 + a / 2) / a;
        b = (b * 255 + a / 2) / a;
      }
      unsigned char *out = row + (size_t)channels * (size_t)x;
      out[0] = (unsigned char)r;
      out[1] = (unsigned char)g;
      out[2] = (unsigned char)b;
      if (alpha)
        out[3] = (unsigned char)a;
    }
    png_write_row(png, row);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return GR_OK;
}

static gr_status write_png(cairo_surface_t *img, FILE *f, const char *path, unsigned char *row,
                           gr_error_t *err) {
  png_sink_t sink = {.f = f};
  return encode_png(img, false, &sink, path, row, err);
}

void gr__attach_png(cairo_surface_t *img) {
  const unsigned char *have = NULL;
  unsigned long have_len = 0;
  cairo_surface_get_mime_data(img, CAIRO_MIME_TYPE_PNG, &have, &have_len);
  if (have)
    return;
  buf_t mem = {0};
  png_sink_t sink = {.mem = &mem};
  unsigned char *row = malloc(4 * (size_t)cairo_image_surface_get_width(img));
  gr_error_t quiet;
  gr_error_init(&quiet);
  const gr_status st = row ? encode_png(img, true, &sink, "an SVG raster", row, &quiet) : GR_E_NOMEM;
  free(row);
  if (st != GR_OK || mem.failed ||
      cairo_surface_set_mime_data(img, CAIRO_MIME_TYPE_PNG, (const unsigned char *)mem.data, mem.n, free,
                                  mem.data) != CAIRO_STATUS_SUCCESS)
    free(mem.data);
}

static gr_status render_png(gr_plot_chart_t *chart, tmpfile_t *t, gr_error_t *err) {
  const int w = (int)lround(chart->width * GR__PNG_SCALE), h = (int)lround(chart->height * GR__PNG_SCALE);
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    return gr_error_add(err, GR_E_NOMEM, "plot: cannot allocate a %d x %d image for %s", w, h, t->target);
  }
  cairo_t *cr = cairo_create(img);
  cairo_scale(cr, GR__PNG_SCALE, GR__PNG_SCALE);
  gr_status st = gr__chart_render(chart, cr, err);
  cairo_destroy(cr);
  cairo_surface_flush(img);
  unsigned char *row = st == GR_OK ? gr_calloc((size_t)w, 3, err) : NULL;
  if (st == GR_OK && !row)
    st = GR_E_NOMEM;
  if (st == GR_OK)
    st = write_png(img, t->f, t->target, row, err);
  free(row);
  cairo_surface_destroy(img);
  return st;
}

/* ---- SVG --------------------------------------------------------------------------------------- */

static void svg_desc(const gr_plot_chart_t *c, buf_t *b) {
  char *x = gr__plain_text(c->x_label), *y = gr__plain_text(c->y_label);
  buf_puts(b, "x axis: ");
  buf_escaped(b, x ? x : "(none)");
  buf_puts(b, "; y axis: ");
  buf_escaped(b, y ? y : "(none)");
  free(x);
  free(y);
  int first = 1;
  for (size_t i = 0; i < c->n_series; i++) {
    if (!c->series[i].label)
      continue;
    char *s = gr__plain_text(c->series[i].label);
    buf_puts(b, first ? "; series: " : ", ");
    buf_escaped(b, s);
    free(s);
    first = 0;
  }
  if (c->colorbar.present && c->colorbar.label) {
    char *s = gr__plain_text(c->colorbar.label);
    buf_puts(b, "; colour: ");
    buf_escaped(b, s);
    free(s);
  }
}

static void svg_text_layer(const gr_plot_chart_t *c, buf_t *b) {
  char tmp[256];
  buf_puts(b, "<g id=\"gr-text\" fill-opacity=\"0\" stroke=\"none\" font-family=\"" GR__FONT_FAMILY
              ", sans-serif\">\n");
  for (size_t i = 0; i < c->n_texts; i++) {
    const gr__text_t *t = &c->texts[i];
    snprintf(tmp, sizeof tmp, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"%.1f\"%s", t->x, t->y, t->size,
             t->bold ? " font-weight=\"bold\"" : "");
    buf_puts(b, tmp);
    if (t->angle != 0) {
      snprintf(tmp, sizeof tmp, " transform=\"rotate(%.2f %.2f %.2f)\"", t->angle * 180.0 / GR_PI, t->x,
               t->y);
      buf_puts(b, tmp);
    }
    buf_puts(b, ">");
    buf_escaped(b, t->plain);
    buf_puts(b, "</text>\n");
  }
  buf_puts(b, "</g>\n");
}

/* cairo names images and surfaces in the SVG by process-wide counters ("image1073"), so the second
 * figure of a run would differ from the first. Renumbers them by first appearance. The prefixes `id="`
 * and `#` cannot occur inside the base64 image data, so only references are touched. */
typedef struct {
  unsigned long from[256], to[256];
  size_t n;
  unsigned long next;
} renumber_t;

static unsigned long renumbered(renumber_t *r, unsigned long id) {
  for (size_t i = 0; i < r->n; i++)
    if (r->from[i] == id)
      return r->to[i];
  if (r->n < sizeof r->from / sizeof r->from[0]) {
    r->from[r->n] = id;
    r->to[r->n++] = ++r->next;
    return r->next;
  }
  return id;
}

static void put_renumbered(buf_t *out, const char *s, size_t n) {
  static const char *const names[2] = {"image", "surface"};
  renumber_t map[2] = {{{0}, {0}, 0, 0}, {{0}, {0}, 0, 0}};
  size_t done = 0;
  for (size_t i = 0; i < n; i++) {
    if (s[i] != '#' && !(s[i] == '"' && i >= 3 && memcmp(s + i - 3, "id=", 3) == 0))
      continue;
    for (int k = 0; k < 2; k++) {
      const size_t len = strlen(names[k]);
      if (i + 1 + len >= n || memcmp(s + i + 1, names[k], len) != 0 || s[i + 1 + len] < '0' ||
          s[i + 1 + len] > '9')
        continue;
      char *end;
      const unsigned long id = strtoul(s + i + 1 + len, &end, 10);
      char num[32];
      snprintf(num, sizeof num, "%lu", renumbered(&map[k], id));
      buf_put(out, s + done, i + 1 + len - done);
      buf_puts(out, num);
      done = (size_t)(end - s);
      i = done - 1;
      break;
    }
  }
  buf_put(out, s + done, n - done);
}

static gr_status write_svg(const gr_plot_chart_t *c, const buf_t *svg, tmpfile_t *t, gr_error_t *err) {
  const char *open = strstr(svg->data, "<svg");
  const char *open_end = open ? strchr(open, '>') : NULL;
  const char *close = NULL;
  for (const char *p = svg->data; (p = strstr(p, "</svg>")) != NULL; p++)
    close = p;
  if (!open_end || !close || close < open_end)
    return gr_error_add(err, GR_E_INTERNAL, "plot: cairo's SVG output for %s has no <svg> element",
                        t->target);
  buf_t out = {0};
  buf_put(&out, svg->data, (size_t)(open_end + 1 - svg->data));
  buf_puts(&out, "\n<title>");
  char *title = gr__plain_text(c->title);
  buf_escaped(&out, title ? title : "figure");
  free(title);
  buf_puts(&out, "</title>\n<desc>");
  svg_desc(c, &out);
  buf_puts(&out, "</desc>");
  put_renumbered(&out, open_end + 1, (size_t)(close - open_end - 1));
  svg_text_layer(c, &out);
  buf_puts(&out, close);
  gr_status st = GR_OK;
  if (out.failed)
    st = gr_error_add(err, GR_E_NOMEM, "plot: out of memory writing %s", t->target);
  else if (fwrite(out.data, 1, out.n, t->f) != out.n)
    st = gr_error_add(err, GR_E_IO, "plot: writing %s failed: %s", t->target, strerror(errno));
  free(out.data);
  return st;
}

static gr_status render_svg(gr_plot_chart_t *chart, tmpfile_t *t, gr_error_t *err) {
  buf_t svg = {0};
  cairo_surface_t *surface =
      cairo_svg_surface_create_for_stream(buf_write, &svg, chart->width, chart->height);
  cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PX);
  cairo_t *cr = cairo_create(surface);
  gr_status st = gr__chart_render(chart, cr, err);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t cs = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (st == GR_OK && (cs != CAIRO_STATUS_SUCCESS || svg.failed || !svg.data))
    st = gr_error_add(err, GR_E_INTERNAL, "plot: SVG rendering of %s failed: %s", t->target,
                      svg.failed ? "out of memory" : cairo_status_to_string(cs));
  if (st == GR_OK)
    st = write_svg(chart, &svg, t, err);
  free(svg.data);
  return st;
}

gr_status gr__write_figure(gr_plot_chart_t *chart, const char *base, gr_error_t *err) {
  if (!chart)
    return gr_error_add(err, GR_E_INPUT, "plot: chart is NULL");
  if (!base || !*base)
    return gr_error_add(err, GR_E_INPUT, "plot: output path is %s; give BASE to write BASE.png and BASE.svg",
                        base ? "empty" : "NULL");
  tmpfile_t png = {0}, svg = {0};
  gr_status st = tmp_open(base, ".png", &png, err);
  if (st == GR_OK)
    st = tmp_open(base, ".svg", &svg, err);
  if (st == GR_OK)
    st = render_png(chart, &png, err);
  if (st == GR_OK)
    st = render_svg(chart, &svg, err);
  if (st == GR_OK)
    st = tmp_close(&png, err);
  if (st == GR_OK)
    st = tmp_close(&svg, err);
  if (st == GR_OK)
    st = tmp_commit(&png, err);
  if (st == GR_OK)
    st = tmp_commit(&svg, err);
  tmp_discard(&png);
  tmp_discard(&svg);
  return st;
}

gr_status gr_plot_chart_write(gr_plot_chart_t *chart, const char *base, gr_error_t *err) {
  return gr__write_figure(chart, base, err);
}
