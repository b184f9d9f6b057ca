/* gearrotor plot: 2D figures (cairo + pango), each written as BASE.png (2x pixel density) and BASE.svg
 * with one shared style.
 *
 * The module knows nothing of gears or of the analysis structs: data arrive as plain arrays in the
 * units the figure shows (rpm, Hz, µm, ...); the caller converts from SI once, when it labels the axis.
 *
 * Style. Categorical series use the Okabe-Ito palette (Okabe & Ito 2008, "Color Universal Design",
 * https://jfly.uni-koeln.de/color/) and, series by series, a distinct marker and dash pattern so a
 * greyscale print still tells them apart. Densities and rasters use viridis (van der Walt & Smith 2015,
 * matplotlib's `viridis`), interpolated from ten published samples; its lightness rises monotonically,
 * so it survives colour blindness and greyscale. Text is pango markup in "DejaVu Sans" (Debian package
 * fonts-dejavu-core): "λ<sub>1</sub>", "f<sub>m</sub>", "ω" all work in titles and labels.
 *
 * Files. Every figure is rendered twice from the same calls: a PNG of 2 width x 2 height pixels (with a
 * 192 dpi pHYs chunk) and an SVG of width x height px. cairo's SVG surface draws text as glyph outlines,
 * so the writer also puts the plain text of the title and axis labels into the SVG's <title> and <desc>,
 * and every text it draws into an invisible <text> layer: a browser's find, a screen reader and a test
 * can see it. Both files are written under a temporary name beside the target and renamed when complete.
 * The same data give byte-identical files (no timestamps).
 *
 * Data. Non-finite values (NaN, inf) are skipped, and on a log axis so are values <= 0; empty data give
 * an empty axes with a "no data" note. Bad options (zero size, NULL base path) return GR_E_INPUT. */
#ifndef GEARROTOR_PLOT_H
#define GEARROTOR_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#include "gearrotor/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------------
 * Options shared by every figure. Strings are pango markup (escape '&' and '<' as &amp; and &lt;). */
typedef struct {
  const char *title;   /* NULL or "" = none */
  const char *x_label; /* with unit, e.g. "speed <i>n</i> (rpm)" */
  const char *y_label;
  double width;  /* CSS px at 1x (the PNG has twice as many pixels); > 0, at most GR_PLOT_MAX_SIZE */
  double height; /* CSS px at 1x */
  /* The legend in a column right of the axes (and of a colour key) instead of in the emptiest inside
   * corner: nothing under it is hidden. The figure keeps its size; the axes get narrower. Long entries
   * wrap; more columns are used when one is too short, up to 40 % of the width, and entries beyond
   * that are summarised as "+ N more". */
  bool legend_outside;
  /* Least data span an automatic linear axis range covers (display units; 0 = none), centred on the
   * data (or grown from the requested end when one end is fixed), before the padding to nice ticks: a
   * fixed point reads as one dot in a box as wide as the signal's peak-to-peak, not as a cloud with
   * ten-digit ticks. Finite and >= 0; log axes ignore it. */
  double min_span_x, min_span_y;
  /* An interval an automatic linear axis range includes, in display units (ignored unless
   * cover[0] < cover[1]): the signal's own range for a Poincare map, so that a fixed point sits where
   * it lies on the orbit, in the phase portrait's box. */
  double cover_x[2], cover_y[2];
} gr_plot_options_t;

#define GR_PLOT_MAX_SIZE 8000.0

/* 800 x 500 px, no texts, legend inside, no minimum spans: the report's figure size. */
gr_plot_options_t gr_plot_options_default(void);

/* ---------------------------------------------------------------------------------------------------
 * Generic xy chart: the engine every figure kind is built on. */
typedef enum { GR_PLOT_LINEAR = 0, GR_PLOT_LOG = 1 } gr_plot_scale_t;

typedef enum {
  GR_PLOT_MARKER_AUTO = 0, /* by series index (only when the series draws markers) */
  GR_PLOT_MARKER_NONE,
  GR_PLOT_MARKER_CIRCLE,
  GR_PLOT_MARKER_SQUARE,
  GR_PLOT_MARKER_TRIANGLE,
  GR_PLOT_MARKER_DIAMOND,
  GR_PLOT_MARKER_TRIANGLE_DOWN,
  GR_PLOT_MARKER_PLUS,
  GR_PLOT_MARKER_CROSS,
  GR_PLOT_MARKER_DOT /* a 1 px square: scatter of many points */
} gr_plot_marker_t;

typedef enum {
  GR_PLOT_DASH_AUTO = 0, /* by series index: solid, dashed, dotted, dash-dot, long dash */
  GR_PLOT_DASH_SOLID,
  GR_PLOT_DASH_DASHED,
  GR_PLOT_DASH_DOTTED,
  GR_PLOT_DASH_DASHDOT,
  GR_PLOT_DASH_LONG
} gr_plot_dash_t;

typedef enum { GR_PLOT_DRAW_LINE = 1, GR_PLOT_DRAW_MARKERS = 2, GR_PLOT_DRAW_BOTH = 3 } gr_plot_draw_t;

/* One series; the chart copies the data. */
typedef struct {
  const double *x, *y;
  size_t n;
  const char *label;   /* legend entry (markup); NULL = not in the legend */
  gr_plot_draw_t draw; /* 0 = line */
  int color;           /* Okabe-Ito index 0..7 in series order (see gr_plot_palette), -1 = by series index */
  gr_plot_dash_t dash;
  gr_plot_marker_t marker;
  double line_width;  /* px; 0 = 1.5 */
  double marker_size; /* px; 0 = 6 */
} gr_plot_series_t;

/* Steady-state kind of an x-band; the values match gr_state_label of classify.h, so a caller may cast. */
typedef enum {
  GR_PLOT_STATE_OTHER = 0, /* undetermined, transient */
  GR_PLOT_STATE_PERIODIC = 1,
  GR_PLOT_STATE_QUASI_PERIODIC = 2,
  GR_PLOT_STATE_CHAOTIC = 3
} gr_plot_state_t;

/* A shaded x-interval [from, to], e.g. {2000, 2600, "period-2", GR_PLOT_STATE_PERIODIC}. */
typedef struct {
  double from, to;
  const char *label; /* markup; written in the strip above the axes where it fits */
  gr_plot_state_t kind;
} gr_plot_band_t;

typedef struct gr_plot_chart gr_plot_chart_t;

gr_status gr_plot_chart_create(const gr_plot_options_t *opt, gr_plot_chart_t **chart, gr_error_t *err);
void gr_plot_chart_free(gr_plot_chart_t *chart);

/* Axis scale and range (NaN = from the data; padded to nice ticks on a linear axis). */
typedef enum { GR_PLOT_AXIS_X = 0, GR_PLOT_AXIS_Y = 1 } gr_plot_axis_t;
gr_status gr_plot_chart_axis(gr_plot_chart_t *chart, gr_plot_axis_t axis, gr_plot_scale_t scale, double min,
                             double max, gr_error_t *err);
/* Equal data units per pixel on both axes (orbits): the shorter range is widened about its centre. */
void gr_plot_chart_equal_aspect(gr_plot_chart_t *chart);

gr_status gr_plot_chart_add_series(gr_plot_chart_t *chart, const gr_plot_series_t *series, gr_error_t *err);
/* A reference line across the axes at x = value (or y = value), label written at its end.
 * emphasis != 0 draws it black and heavier (the zero line of λ1). */
gr_status gr_plot_chart_add_ref_line(gr_plot_chart_t *chart, gr_plot_axis_t axis, double value,
                                     const char *label, int emphasis, gr_error_t *err);
/* A straight line y = slope x through the origin (order lines f = order n / 60), labelled where it
 * leaves the axes. */
gr_status gr_plot_chart_add_ray(gr_plot_chart_t *chart, double slope, const char *label, gr_error_t *err);
gr_status gr_plot_chart_add_band(gr_plot_chart_t *chart, const gr_plot_band_t *band, gr_error_t *err);
/* A light neutral shading of [from, to] on axis (across the whole other axis) behind the data, edged by
 * thin lines, e.g. the operating range. Unlike a band it says nothing about the steady state, so its
 * shade (#e0e5f0 on white, translucent) is a grey-blue no state band uses. label (markup) is its legend
 * entry; NULL = none. The span takes part in the automatic range of its axis; non-finite or equal ends are
 * skipped, like a band's. */
gr_status gr_plot_chart_add_span(gr_plot_chart_t *chart, gr_plot_axis_t axis, double from, double to,
                                 const char *label, gr_error_t *err);
/* A text label pointing at (x, y): a small marker at the point and the text placed nearby without
 * overlapping earlier labels (greedy: the first added gets the best place). */
gr_status gr_plot_chart_add_label(gr_plot_chart_t *chart, double x, double y, const char *markup,
                                  gr_error_t *err);

/* Writes BASE.png and BASE.svg. */
gr_status gr_plot_chart_write(gr_plot_chart_t *chart, const char *base, gr_error_t *err);

/* One-call xy chart of n_series series. */
gr_status gr_plot_xy(const gr_plot_series_t *series, size_t n_series, const gr_plot_options_t *opt,
                     const char *base, gr_error_t *err);

/* ---------------------------------------------------------------------------------------------------
 * Figure kinds. */

/* 1. Bifurcation diagram: Poincaré samples y at parameter values x (millions of points), drawn as a
 * density raster: points binned into the PNG's pixel grid, log count through viridis from light green
 * (one sample) to dark purple (dense), with a colour key. Dense = dark so periodic branches read as
 * dark lines on white and chaotic clouds as a lighter haze. A parameter grid coarser than the pixels is
 * spread over the columns half-way to its neighbours (gaps of more than 4 median spacings, i.e.
 * missing points, stay empty). Optional state bands are shaded behind and named in a strip above. */
typedef struct {
  const double *x, *y;
  size_t n;
  const gr_plot_band_t *bands;
  size_t n_bands;
  /* Drawn over the raster: periodic-orbit branches from continuation (stable solid, unstable dashed)
   * and bifurcation points as markers, each with its legend entry. */
  const gr_plot_series_t *overlay;
  size_t n_overlay;
} gr_plot_bifurcation_t;
gr_status gr_plot_bifurcation(const gr_plot_bifurcation_t *data, const gr_plot_options_t *opt,
                              const char *base, gr_error_t *err);

/* 2. Spectrum: amplitude (log axis) against frequency, named peaks labelled. */
typedef struct {
  double frequency;
  double amplitude; /* NaN = the largest amplitude within 2 bins of the frequency */
  const char *label;
} gr_plot_peak_t;
typedef struct {
  const double *frequency, *amplitude; /* ascending frequency */
  size_t n;
  const gr_plot_peak_t *peaks;
  size_t n_peaks;
  double floor; /* amplitudes below are drawn at the floor; 0 = max(smallest positive, 1e-5 x largest).
                   The axis runs from the decade at or just under the floor to a decade above 4 x the
                   largest amplitude (headroom for the labels). */
} gr_plot_spectrum_t;
gr_status gr_plot_spectrum(const gr_plot_spectrum_t *data, const gr_plot_options_t *opt, const char *base,
                           gr_error_t *err);

/* Straight order line f = order x speed_to_frequency x speed, e.g. {1, "1X"} or {25, "mesh"}. */
typedef struct {
  double order;
  const char *label;
} gr_plot_order_t;

/* 3. Waterfall as a speed x frequency colour raster of log amplitude (dB re the largest amplitude),
 * order lines overlaid. A raster rather than offset lines: stacked lines hide peaks behind their
 * neighbours beyond some twenty speeds, while the raster shows every speed, and with speed on x and
 * frequency on y it has the axes of the Campbell diagram, so order lines are the same straight rays
 * and resonances that do not move with speed are horizontal stripes. Each pixel row takes the largest
 * amplitude of the bins it covers, so narrow peaks survive resampling; each speed fills the columns
 * half-way to its neighbours. amplitude is row-major [speed][frequency]; speeds ascending (any
 * spacing), frequencies ascending and shared by every spectrum. */
typedef struct {
  const double *speed;
  size_t n_speed;
  const double *frequency;
  size_t n_freq;
  const double *amplitude;
  const gr_plot_order_t *orders;
  size_t n_orders;
  double speed_to_frequency; /* y units per x unit of the 1X line; 0 = 1/60 (rpm -> Hz) */
  double range_db;           /* colour range below the maximum; 0 = 60 dB */
  double max_frequency;      /* 0 = the last frequency */
} gr_plot_waterfall_t;
gr_status gr_plot_waterfall(const gr_plot_waterfall_t *data, const gr_plot_options_t *opt, const char *base,
                            gr_error_t *err);

/* 4. Phase portrait x against v (a line). A line within one pixel (a fixed point's) is drawn as a dot;
 * give the options' min_span_x/y (e.g. the signal's peak-to-peak) so that it sits in a box of sensible
 * size, in 4 to 7 alike. */
gr_status gr_plot_phase_portrait(const double *x, const double *v, size_t n, const gr_plot_options_t *opt,
                                 const char *base, gr_error_t *err);
/* 5. Poincaré map: scatter of (x, v). */
gr_status gr_plot_poincare(const double *x, const double *v, size_t n, const gr_plot_options_t *opt,
                           const char *base, gr_error_t *err);
/* 6. Time history: n_series series y[k][0..n) against t[0..n); labels may be NULL. */
gr_status gr_plot_time_history(const double *t, const double *const *y, const char *const *labels,
                               size_t n_series, size_t n, const gr_plot_options_t *opt, const char *base,
                               gr_error_t *err);
/* 7. Orbit x against y with equal aspect ratio. */
gr_status gr_plot_orbit(const double *x, const double *y, size_t n, const gr_plot_options_t *opt,
                        const char *base, gr_error_t *err);

/* 8. Campbell diagram: natural-frequency tracks against speed, excitation order lines through the
 * origin, the operating range shaded and critical speeds marked by how they sit against it; variants of
 * the study overlaid in their own colours. The legend is always outside the axes. */
typedef enum {
  GR_PLOT_WHIRL_FORWARD = 0,
  GR_PLOT_WHIRL_BACKWARD = 1,
  GR_PLOT_WHIRL_OTHER = 2
} gr_plot_whirl_t;
typedef struct {
  const double *speed, *frequency;
  size_t n;
  gr_plot_whirl_t whirl; /* forward solid, backward dashed, other dotted */
  int mode; /* colour of a group-0 track when color_by_whirl is false: the forward and backward track of
               one mode share it; -1 = by track index */
  const char *label; /* legend entry; NULL = none (the usual case with many tracks) */
  int group;         /* 0 = the base study; k >= 1 = variant k, drawn thinner in gr_plot_group_color(k) */
} gr_plot_track_t;
typedef enum {
  GR_PLOT_CRITICAL_CLEAR = 0, /* clear of the operating range: a small hollow grey circle (in the legend
                                 "critical speed" when no range is given) */
  GR_PLOT_CRITICAL_MARGIN,    /* within the separation margin: a filled orange circle */
  GR_PLOT_CRITICAL_INSIDE     /* inside the operating range: a larger filled vermillion circle */
} gr_plot_critical_status_t;
typedef struct {
  double speed, frequency;
  const char *label; /* text beside the marker (markup); NULL = none. Placed INSIDE first, then MARGIN,
                        then CLEAR; a label with no free place is left out (the marker stays). */
  gr_plot_critical_status_t status;
  int group; /* 0 = base; k >= 1 = variant k: a diamond in the variant's colour, filled when not CLEAR */
} gr_plot_critical_t;
typedef struct {
  const gr_plot_track_t *tracks;
  size_t n_tracks;
  const gr_plot_order_t *orders; /* excitation lines, each labelled where it leaves the axes */
  size_t n_orders;
  const gr_plot_critical_t *criticals;
  size_t n_criticals;
  double speed_to_frequency; /* 0 = 1/60 (rpm -> Hz) */
  /* operating range, shaded and labelled "operating range" in the legend; both 0 = none */
  double range_from, range_to;
  /* top of the frequency axis: tracks and order lines are clipped to it and critical speeds above it
   * are not marked; 0 = from the tracks */
  double frequency_max;
  /* group-0 tracks coloured by whirl (forward vermillion, backward blue, other grey) instead of by mode;
   * the natural choice with many tracks or with variants, whose colours avoid these two (by mode, the
   * base's colours come from the same palette as the variants') */
  bool color_by_whirl;
  /* legend names of groups 0..n_groups-1 (markup, e.g. "quick-review", "shaft-400mm"); NULL = no group
   * entries */
  const char *const *group_names;
  size_t n_groups;
} gr_plot_campbell_t;
gr_status gr_plot_campbell(const gr_plot_campbell_t *data, const gr_plot_options_t *opt, const char *base,
                           gr_error_t *err);

/* 9. λ1 against the parameter (zero line emphasised) and 10. RMS against the parameter: series over a
 * parameter with optional state bands. */
typedef struct {
  const gr_plot_series_t *series;
  size_t n_series;
  const gr_plot_band_t *bands;
  size_t n_bands;
} gr_plot_sweep_t;
gr_status gr_plot_lambda(const gr_plot_sweep_t *data, const gr_plot_options_t *opt, const char *base,
                         gr_error_t *err);
gr_status gr_plot_rms(const gr_plot_sweep_t *data, const gr_plot_options_t *opt, const char *base,
                      gr_error_t *err);

/* 11. State map: the steady state at every point of a speed x parameter grid as a coloured cell (each
 * cell spans half-way to its neighbours; period-1, period-2 and longer periods in lighter to darker blue,
 * quasi-periodic orange, chaotic vermillion, undetermined light grey, failed dark grey; the legend lists
 * the kinds present), with contour lines of a value on the same grid (the probe's RMS) labelled with
 * their levels. Grids are row-major [y][x]. */
typedef struct {
  const double *x, *y; /* cell centres, ascending */
  size_t nx, ny;
  const int *state;      /* gr_plot_state_t per point, or -1: the point failed */
  const size_t *period;  /* N of a periodic point (NULL: every periodic point period-1) */
  const double *contour; /* the contoured value per point (NaN: none there); NULL: no contours */
  const double *levels;  /* contour levels; n_levels 0: up to 5 nice levels inside the value's range */
  size_t n_levels;
  const char *contour_unit;  /* written after each level's label, e.g. "µm" */
  const unsigned char *flag; /* nonzero: a cross at the point (e.g. the teeth separate there); NULL: none */
  const char *flag_label;    /* the crosses' legend entry (markup) */
} gr_plot_state_map_t;
gr_status gr_plot_state_map(const gr_plot_state_map_t *data, const gr_plot_options_t *opt, const char *base,
                            gr_error_t *err);

/* 12. Value map: a value at every grid point as a viridis cell with its colour key, and its zero contour
 * drawn heavy (lambda1 = 0 divides regular from chaotic motion). NaN cells are left white. */
typedef struct {
  const double *x, *y;
  size_t nx, ny;
  const double *value;
  const char *value_label; /* the colour key's label (markup) */
  const char *zero_label;  /* legend entry of the zero contour (markup); NULL: no zero contour */
} gr_plot_value_map_t;
gr_status gr_plot_value_map(const gr_plot_value_map_t *data, const gr_plot_options_t *opt, const char *base,
                            gr_error_t *err);

/* Contour segments of a grid (row-major [y][x], cell centres x and y ascending) at `level` by marching
 * squares (linear interpolation on cell edges, saddles split by the mean of the four corners); cells with
 * a NaN corner have none. Writes segment k as (xy[4k], xy[4k+1]) - (xy[4k+2], xy[4k+3]); returns the
 * number of segments, at most cap (the rest are dropped; 2 (nx - 1)(ny - 1) is always enough). */
size_t gr_plot_contour(const double *x, size_t nx, const double *y, size_t ny, const double *value,
                       double level, double *xy, size_t cap);

/* ---------------------------------------------------------------------------------------------------
 * Building blocks, public for tests and for other figure writers. */

/* Nice ticks covering [lo, hi] (lo < hi, finite). Linear: the first of the steps {1, 2, 5} x 10^k,
 * smallest first, that gives at most max_ticks ticks inside [lo, hi] (max_ticks >= 2). Log (lo > 0): the
 * decades inside [lo, hi] as major ticks and 2..9 x 10^k as minor ticks (minor[i] != 0); when the range
 * holds fewer than two decades every minor tick is major. Returns the count, at most cap. */
size_t gr_plot_nice_ticks(double lo, double hi, size_t max_ticks, gr_plot_scale_t scale, double *ticks,
                          int *minor, size_t cap);

/* Bins points into an nx x ny grid over [x0, x1) x [y0, y1) (row 0 at y1, the top, as images are
 * stored); counts[row * nx + col] is incremented, so call it with a zeroed grid. Non-finite points and
 * points outside are skipped (x == x1 or y == y1 fall in the last column/row). Returns the number binned. */
size_t gr_plot_density_bin(const double *x, const double *y, size_t n, double x0, double x1, double y0,
                           double y1, size_t nx, size_t ny, unsigned *counts);

/* viridis at t in [0, 1] (clamped) as sRGB in [0, 1]. */
void gr_plot_colormap(double t, double rgb[3]);
/* Okabe-Ito colour i (mod 8) in series order: blue, vermillion, bluish green, reddish purple, orange,
 * sky blue, black, yellow. */
void gr_plot_palette(int i, double rgb[3]);
/* Palette index of study variant `group` in every figure that overlays variants, so one variant has one
 * colour throughout a report: group 0 (the base) is black (6); groups 1, 2, 3, 4, ... take bluish green,
 * reddish purple, sky blue, orange and then repeat, avoiding the vermillion and blue of the Campbell
 * diagram's whirl colours. Negative groups are treated as 0. */
int gr_plot_group_color(int group);

#ifdef __cplusplus
}
#endif
#endif
