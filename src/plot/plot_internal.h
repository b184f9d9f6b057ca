/* Module-internal declarations of gr_plot: the chart object, the drawing state and the helpers the
 * figure kinds share. Coordinates called "px" are CSS pixels (the SVG's user units); the PNG pass draws
 * the same calls under a 2x scale. */
#ifndef GR_PLOT_INTERNAL_H
#define GR_PLOT_INTERNAL_H

#include "gearrotor/plot.h"

#include <cairo.h>
#include <pango/pangocairo.h>

#define GR__FONT_FAMILY "DejaVu Sans"
#define GR__SIZE_TICK   11.0
#define GR__SIZE_LABEL  12.5
#define GR__SIZE_TITLE  14.0
#define GR__SIZE_SMALL  11.0
/* Device pixels per px of the PNG. */
#define GR__PNG_SCALE 2

typedef struct {
  double x0, y0, x1, y1;
} gr__rect_t;

typedef struct {
  gr_plot_scale_t scale;
  double req_min, req_max; /* NaN = from the data */
  int tight;               /* no padding beyond the data (time axes, spectra, sweeps) */
  double lo, hi;           /* resolved range */
  double min_span;         /* least automatic linear range (0 = none) */
  double cover[2]; /* interval an automatic linear range includes (ignored unless cover[0] < cover[1]) */
} gr__axis_t;

typedef struct {
  double *x, *y;
  size_t n;
  char *label;
  gr_plot_draw_t draw;
  int color;     /* resolved palette index */
  double rgb[3]; /* its colour; figure kinds may set one outside the palette */
  gr_plot_dash_t dash;
  gr_plot_marker_t marker;
  double line_width, marker_size;
  unsigned legend_seq; /* legend order among series, spans and keys */
} gr__series_t;

typedef struct {
  gr_plot_axis_t axis;
  double value;
  char *label;
  int emphasis;
} gr__ref_t;

typedef struct {
  double slope;
  char *label;
} gr__ray_t;

typedef struct {
  double from, to;
  char *label;
  gr_plot_state_t kind;
} gr__band_t;

typedef struct {
  double x, y;
  char *markup;
} gr__note_t;

typedef struct {
  gr_plot_axis_t axis;
  double from, to;
  char *label;
  unsigned legend_seq;
} gr__span_t;

/* A marker with its own fill and outline (critical speeds). */
typedef struct {
  gr_plot_marker_t shape; /* GR_PLOT_MARKER_NONE = none */
  double size;            /* px */
  int filled;
  double fill[3];
  double stroke[3];    /* outline colour */
  double stroke_width; /* px; 0 = none */
} gr__marker_style_t;

/* A marker drawn over the series, and an optional label placed after every marker has taken its place;
 * a label without a free place is left out. */
typedef struct {
  double x, y;
  gr__marker_style_t style;
  int priority; /* labels are placed in ascending priority, then in the order added */
  char *label;  /* markup; NULL = none */
} gr__mark_t;

/* Sample of a legend entry that is no series: a line of up to three coloured segments and/or a marker. */
typedef struct {
  int n_segments; /* 0 = no line */
  double segment_rgb[3][3];
  double line_width;
  gr_plot_dash_t dash;
  gr__marker_style_t marker;
} gr__key_style_t;

typedef struct {
  gr__key_style_t style;
  char *label;
  unsigned legend_seq;
} gr__key_t;

/* Plain text of one drawn label, for the SVG's text layer. */
typedef struct {
  char *plain;
  double x, y, size, angle;
  int bold;
} gr__text_t;

/* Fills a w x h premultiplied ARGB32 image (row 0 at the top) covering the axes' range; may set
 * *colorbar_hi when the top of the colour key depends on the image (the largest density). */
typedef gr_status (*gr__raster_fn)(const void *ctx, const gr__axis_t *ax, const gr__axis_t *ay, int w, int h,
                                   unsigned char *data, int stride, double *colorbar_hi, gr_error_t *err);

/* Colour key of a raster: value v in [lo, hi] (on its scale) maps to viridis(t_lo + u (t_hi - t_lo)). */
typedef struct {
  int present;
  double lo, hi;
  gr_plot_scale_t scale;
  double t_lo, t_hi;
  char *label;
} gr__colorbar_t;

struct gr_plot_chart {
  double width, height;
  char *title, *x_label, *y_label;
  gr__axis_t axis[2];
  int equal_aspect;
  gr__series_t *series;
  size_t n_series, cap_series;
  int next_color;
  gr__ref_t *refs;
  size_t n_refs, cap_refs;
  gr__ray_t *rays;
  size_t n_rays, cap_rays;
  int rays_light; /* white order lines over a dark raster */
  gr__band_t *bands;
  size_t n_bands, cap_bands;
  gr__note_t *notes;
  size_t n_notes, cap_notes;
  gr__span_t *spans;
  size_t n_spans, cap_spans;
  gr__mark_t *marks;
  size_t n_marks, cap_marks;
  gr__key_t *keys;
  size_t n_keys, cap_keys;
  unsigned next_legend_seq;
  int legend_outside;
  /* raster behind the series; its data extent takes part in the automatic ranges */
  gr__raster_fn raster;
  const void *raster_ctx;
  double raster_extent[4]; /* x0, x1, y0, y1; NaN = none */
  int raster_has_data;
  cairo_surface_t *raster_image; /* rendered once, reused by both passes */
  gr__colorbar_t colorbar;
  gr__rect_t last_plot;   /* axes box of the last render (px) */
  gr__rect_t last_legend; /* legend box of the last render (px); all 0 = no legend */
  /* texts drawn by the last render */
  gr__text_t *texts;
  size_t n_texts, cap_texts;
};

/* Drawing state of one render pass. */
typedef struct {
  gr_plot_chart_t *chart;
  cairo_t *cr;
  PangoContext *pango;
  gr__rect_t plot;
  gr__rect_t *taken; /* label boxes placed so far */
  size_t n_taken, cap_taken;
  gr_error_t *err;
  gr_status status;
} gr__draw_t;

/* One legend entry: a series, a span, a key, a band kind (all three NULL) or text only (label only). */
typedef struct {
  const gr__series_t *series;
  const gr__span_t *span;
  const gr__key_t *key;
  int band; /* a band swatch of kind */
  gr_plot_state_t kind;
  const char *label;
  double wrap;   /* line width the label is broken at, 0 = one line */
  double w, h;   /* text size */
  double line_h; /* height of one line of the label */
  double x, y;   /* top-left corner in the legend box (outside layout) */
} gr__legend_entry_t;

#define GR__LEGEND_MAX 64

typedef struct {
  gr__legend_entry_t e[GR__LEGEND_MAX];
  size_t n, shown;       /* collected; drawn (the outside column may not hold them all) */
  size_t dropped;        /* beyond the collection's capacity */
  char more[48];         /* text of the last entry when some are left out, "" = none */
  double more_x, more_y; /* its place (outside layout) */
  double w, h;           /* box size (outside layout) */
} gr__legend_t;

/* chart.c */
gr_status gr__grow(void **items, size_t *cap, size_t need, size_t size, gr_error_t *err);
char *gr__strdup(const char *s, gr_error_t *err);
gr_status gr__check_markup(const char *what, const char *markup, gr_error_t *err);
gr_status gr__check_options(const gr_plot_options_t *opt, const char *base, gr_error_t *err);
void gr__chart_tight(gr_plot_chart_t *chart, gr_plot_axis_t axis);
void gr__chart_raster(gr_plot_chart_t *chart, gr__raster_fn fn, const void *ctx, double x0, double x1,
                      double y0, double y1, int has_data);
gr_status gr__chart_colorbar(gr_plot_chart_t *chart, double lo, double hi, gr_plot_scale_t scale, double t_lo,
                             double t_hi, const char *label, gr_error_t *err);
void gr__resolve_ranges(gr_plot_chart_t *chart);
int gr__chart_has_data(const gr_plot_chart_t *chart);
void gr__chart_legend_outside(gr_plot_chart_t *chart);
/* Gives the last series added a colour outside the palette. */
void gr__chart_last_series_rgb(gr_plot_chart_t *chart, const double rgb[3]);
/* A marker at (x, y) with an optional label (markup); non-finite points are skipped. */
gr_status gr__chart_add_mark(gr_plot_chart_t *chart, double x, double y, const gr__marker_style_t *style,
                             int priority, const char *label, gr_error_t *err);
/* A legend entry after those added so far; an empty label adds none. */
gr_status gr__chart_add_key(gr_plot_chart_t *chart, const gr__key_style_t *style, const char *label,
                            gr_error_t *err);

/* draw.c */
gr_status gr__chart_render(gr_plot_chart_t *chart, cairo_t *cr, gr_error_t *err);
double gr__map(const gr__axis_t *axis, double v, double p0, double p1);

/* text.c */
PangoLayout *gr__layout(gr__draw_t *d, const char *markup, double size, int bold);
void gr__text_size(gr__draw_t *d, const char *markup, double size, int bold, double *w, double *h);
/* Draws markup with its box's point (ax, ay) in [0, 1]^2 of width x height at (x, y); angle in radians. */
void gr__text(gr__draw_t *d, const char *markup, double x, double y, double ax, double ay, double size,
              int bold, double angle, const double rgb[3]);
/* The same, broken into lines at most wrap px wide (words longer than that stay whole), with its top-left
 * corner at (x, y). */
void gr__text_size_wrapped(gr__draw_t *d, const char *markup, double size, double wrap, double *w, double *h);
void gr__text_wrapped(gr__draw_t *d, const char *markup, double x, double y, double size, double wrap,
                      const double rgb[3]);
char *gr__plain_text(const char *markup);

/* place.c */
typedef enum { GR__PLACE_ABOVE, GR__PLACE_RAY_TOP, GR__PLACE_RAY_RIGHT } gr__place_t;
int gr__rect_overlap(const gr__rect_t *a, const gr__rect_t *b);
void gr__take(gr__draw_t *d, gr__rect_t r);
/* Finds a box of w x h near the anchor inside the axes not overlapping taken boxes; returns 0 when the
 * best it could do overlaps (the box is still set). */
int gr__place(gr__draw_t *d, double ax, double ay, double w, double h, gr__place_t how, gr__rect_t *box);

/* legend.c */
/* Gathers the entries in legend order (series, spans and keys as added, then the band kinds present) and
 * measures them; outside = the column layout, whose long labels wrap. */
void gr__legend_collect(gr__draw_t *d, gr__legend_t *lg, int outside);
/* Outside layout: fills columns of at most avail_h px, at most max_w px wide in all; entries that do not
 * fit are summarised as "+ N more". Sets lg->w and lg->h (0 when there is nothing to show). */
void gr__legend_fit(gr__draw_t *d, gr__legend_t *lg, double avail_h, double max_w);
/* Draws an outside legend with its top-left corner at (x, y), or an inside one (x, y NaN) in the corner
 * of the axes that hides the least data; records the box in the chart and takes it. */
void gr__legend_draw(gr__draw_t *d, gr__legend_t *lg, double x, double y);

/* style.c */
void gr__band_rgb(gr_plot_state_t kind, int strong, double rgb[3]);
/* Span shading: the colour and opacity of the fill, and the colour of its edges. */
void gr__span_style(double fill[3], double *alpha, double edge[3]);
const char *gr__band_name(gr_plot_state_t kind);
void gr__set_dash(cairo_t *cr, gr_plot_dash_t dash, double width);
gr_plot_dash_t gr__auto_dash(int index);
gr_plot_marker_t gr__auto_marker(int index);
void gr__marker_path(cairo_t *cr, gr_plot_marker_t marker, double x, double y, double size);
int gr__marker_filled(gr_plot_marker_t marker);
/* A marker filled and/or outlined (stroke_width 0 = no outline). */
void gr__styled_marker(cairo_t *cr, const gr__marker_style_t *style, double x, double y);
/* Premultiplied opaque ARGB32 pixel of viridis(t). */
unsigned gr__colormap_argb(double t);

/* ticks.c */
/* Markup of a tick value; step is the tick step (linear) and exp10 the common power of ten taken out. */
void gr__tick_label(double v, double step, int exp10, gr_plot_scale_t scale, int minor_as_major, char *buf,
                    size_t cap);
/* Power of ten (multiple of 3) to factor out of linear tick labels, 0 when none is needed. */
int gr__tick_exponent(double lo, double hi);

/* figures.c: the charts of some figure kinds before they are written, for tests that look at the
 * resolved axes and the layout (the public functions write these and free them). */
gr_status gr__poincare_chart(const double *x, const double *v, size_t n, const gr_plot_options_t *opt,
                             const char *base, gr_plot_chart_t **chart, gr_error_t *err);
gr_status gr__orbit_chart(const double *x, const double *y, size_t n, const gr_plot_options_t *opt,
                          const char *base, gr_plot_chart_t **chart, gr_error_t *err);
gr_status gr__campbell_chart(const gr_plot_campbell_t *data, const gr_plot_options_t *opt, const char *base,
                             gr_plot_chart_t **chart, gr_error_t *err);

/* output.c */
gr_status gr__write_figure(gr_plot_chart_t *chart, const char *base, gr_error_t *err);
/* Attaches the image's own PNG encoding (RGBA, the figures' fast settings) as its CAIRO_MIME_TYPE_PNG
 * data, which cairo's SVG surface embeds as it is instead of encoding the image again at zlib's default
 * level: two thirds of the time of a waterfall's SVG. Without memory it attaches nothing and cairo
 * encodes the image itself. */
void gr__attach_png(cairo_surface_t *img);

/* raster.c */
gr_status gr__bifurcation_raster(const void *ctx, const gr__axis_t *ax, const gr__axis_t *ay, int w, int h,
                                 unsigned char *data, int stride, double *colorbar_hi, gr_error_t *err);
/* ctx: gr__waterfall_ctx_t */
typedef struct {
  const gr_plot_waterfall_t *data;
  double max_amplitude, range_db;
} gr__waterfall_ctx_t;
gr_status gr__waterfall_raster(const void *ctx, const gr__axis_t *ax, const gr__axis_t *ay, int w, int h,
                               unsigned char *data, int stride, double *colorbar_hi, gr_error_t *err);
/* Colour key ends of the bifurcation density: sparse (light) to dense (dark). */
#define GR__DENSITY_T_SPARSE 0.78
#define GR__DENSITY_T_DENSE  0.0
/* Spreads each occupied column over the empty columns up to half-way to its occupied neighbours, when the
 * gap is at most 4 median gaps, and each count one row down: a sweep over a parameter grid reads as
 * continuous branches. */
void gr__density_spread(unsigned *counts, size_t nx, size_t ny);

#endif
