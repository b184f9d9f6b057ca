/* gearrotor analysis (part 1): spectra, delay embedding, correlation dimension, the 0-1 test for chaos
 * and the largest Lyapunov exponent from data (Rosenstein). The module knows nothing of gears: every
 * function works on a plain time series or on a set of state vectors.
 *
 * Conventions
 * - Time series are arrays of double sampled at a uniform rate `sample_rate` [1/s] (or per-map-step: use
 *   sample_rate = 1 for maps); frequencies are in Hz (cycles per unit of time), exponents in 1/s.
 * - State vectors are row-major: point i, coordinate k is x[i * dim + k].
 * - Every function returns gr_status and reports details through a caller-owned gr_error_t (may be NULL).
 * - Outputs allocated by the library are freed by the matching *_free / *_destroy function (NULL is fine).
 * - All results are deterministic: no global mutable state, random choices use a private fixed-seed PRNG.
 */
#ifndef GEARROTOR_ANALYSIS_H
#define GEARROTOR_ANALYSIS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "gearrotor/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------------
 * Spectrum (FFTW3)
 * ------------------------------------------------------------------------------------------------- */

/* Windows are periodic (DFT-even): w[j] = sum_m (-1)^m a_m cos(2 pi m j / n).
 * RECT: no window; exact for a signal covering a whole number of periods.
 * HANN: a = {0.5, 0.5}; main lobe +-2 bins.
 * FLATTOP: a = {0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368} (SRS flat-top); the
 *          amplitude of an off-bin tone reads within ~1e-3 without interpolation; main lobe +-5 bins. */
typedef enum { GR_WINDOW_RECT = 0, GR_WINDOW_HANN = 1, GR_WINDOW_FLATTOP = 2 } gr_window;

/* A reusable FFT plan for one length and one window (the window and its coherent gain are precomputed).
 * Create once per length and reuse for any number of series. Plan creation is serialised internally
 * (FFTW's planner is not re-entrant); gr_spectrum_compute on distinct plans may run concurrently, and on
 * one plan from one thread at a time. Plans use FFTW_ESTIMATE, so results do not depend on timing. */
typedef struct gr_spectrum_plan gr_spectrum_plan_t;

gr_status gr_spectrum_plan_create(size_t n, gr_window window, gr_spectrum_plan_t **out, gr_error_t *err);
void gr_spectrum_plan_destroy(gr_spectrum_plan_t *plan);
size_t gr_spectrum_plan_length(const gr_spectrum_plan_t *plan);

/* One-sided amplitude spectrum, bins k = 0 .. n/2, freq[k] = k * df, df = sample_rate / n.
 * amp[k] is corrected for the window's coherent gain (sum of w / n): a sinusoid A sin(2 pi f t + phi)
 * with f on bin k (0 < k < n/2) reads amp[k] = A; a constant c reads amp[0] = |c|.
 * power[k] is the mean-square contribution of bin k: amp^2 / 2 for 0 < k < n/2, amp^2 at k = 0 and at
 * the Nyquist bin (so with RECT on whole periods, sum(power) = mean(x^2), Parseval). */
typedef struct {
  size_t n;      /* number of samples transformed */
  size_t n_bins; /* n / 2 + 1 */
  double df;     /* bin width [Hz] */
  double sample_rate;
  gr_window window;
  double *freq;  /* [n_bins] Hz */
  double *amp;   /* [n_bins] same unit as the input */
  double *power; /* [n_bins] unit^2 */
} gr_spectrum_t;

/* Computes the spectrum of x[0 .. plan length - 1]. If remove_mean, the sample mean is subtracted first
 * (amp[0] is then ~0). out must be zero-initialised ({0}) or hold an earlier result; its arrays
 * are reused when the length matches. Free it with gr_spectrum_free. */
gr_status gr_spectrum_compute(gr_spectrum_plan_t *plan, const double *x, double sample_rate, bool remove_mean,
                              gr_spectrum_t *out, gr_error_t *err);
void gr_spectrum_free(gr_spectrum_t *spec);

/* Noise floor estimate: the median of amp[1 .. n_bins - 1]. */
double gr_spectrum_noise_floor(const gr_spectrum_t *spec);

#define GR_PEAK_NAME_MAX 64

typedef struct {
  size_t bin;                  /* bin of the local maximum */
  double freq;                 /* interpolated frequency [Hz] */
  double amp;                  /* interpolated amplitude (scalloping corrected) */
  char name[GR_PEAK_NAME_MAX]; /* filled by gr_spectrum_name_peaks ("" = unnamed) */
  double name_error;           /* freq - named frequency [Hz] */
} gr_peak_t;

typedef struct {
  double rel_threshold; /* keep maxima with amp >= rel_threshold * largest amp (default 1e-3) */
  double floor_factor;  /* ... and amp >= floor_factor * noise floor (default 10) */
  size_t max_peaks;     /* at most this many, largest first (0 = no limit) */
  bool skip_dc;         /* ignore bins below the window's main-lobe half width (default true) */
} gr_peak_options_t;

void gr_peak_options_default(gr_peak_options_t *opt);

/* Local maxima of amp (amp[k] > amp[k-1] and amp[k] >= amp[k+1]) above both thresholds, sorted by
 * decreasing amplitude. Frequency and amplitude are interpolated on the main lobe:
 * RECT and HANN use the exact two-bin ratio of the window kernel (Grandke): for RECT
 * delta = a_+/(a_0 + a_+), for HANN delta = (2 a_+ - a_0)/(a_0 + a_+) (a_+ the larger neighbour, delta
 * towards it), then amp = a_0 / |W(delta)|; FLATTOP solves (a_+1 - a_-1) / a_0 = (W(d-1) - W(d+1)) / W(d)
 * for d on its kernel W (cosine sum of sincs) by bisection, then amp = a_0 / W(d). *peaks is malloc'd
 * (free()); *n_peaks may be 0. */
gr_status gr_spectrum_find_peaks(const gr_spectrum_t *spec, const gr_peak_options_t *opt, gr_peak_t **peaks,
                                 size_t *n_peaks, gr_error_t *err);

/* A named base frequency, e.g. {"f_m", 2000}. */
typedef struct {
  const char *name;
  double freq; /* Hz, > 0 */
} gr_base_freq_t;

typedef struct {
  int max_harmonic; /* n = 1 .. max_harmonic for "n f" and sideband carriers (default 5) */
  int max_sideband; /* k = 1 .. max_sideband for "n f_a +- k f_b" (default 3) */
  bool halves;      /* also "0.5 f", "1.5 f", ... up to max_harmonic (default true) */
  double tol_bins;  /* |freq - candidate| <= tol_bins * df (default 1) */
} gr_naming_options_t;

void gr_naming_options_default(gr_naming_options_t *opt);

/* Names a frequency against the bases: candidates are "f" (n = 1), "n f", "0.5 f" / "1.5 f" ... (halves),
 * and sidebands "n f_a + k f_b", "n f_a - k f_b" of a carrier f_a modulated by a lower base f_b < f_a
 * (written "f_a - f_b" for n = k = 1; half orders are not carriers). Among the
 * candidates within tolerance the simplest wins, cost = n (half orders: m/2 + 0.5) + k per sideband;
 * ties go to the smaller |error|. Returns true and writes name (and *error = freq - candidate) if one
 * matches; otherwise name = "" and returns false. */
bool gr_name_frequency(double freq, double tol_hz, const gr_base_freq_t *bases, size_t n_bases,
                       const gr_naming_options_t *opt, char name[GR_PEAK_NAME_MAX], double *error);

/* Fills peaks[i].name via gr_name_frequency with tol_hz = opt->tol_bins * spec->df. */
gr_status gr_spectrum_name_peaks(const gr_spectrum_t *spec, gr_peak_t *peaks, size_t n_peaks,
                                 const gr_base_freq_t *bases, size_t n_bases, const gr_naming_options_t *opt,
                                 gr_error_t *err);

/* Fraction of power on a harmonic grid: sum of power[k] over bins within +-1 bin of m * base_freq
 * (m = 1, 2, ... up to Nyquist; DC bin k = 0 excluded everywhere) divided by the total power of bins
 * k >= 1. 1 for a periodic signal of fundamental base_freq (whole periods), small for broadband or
 * incommensurate content. Returns 0 if the total power is zero. */
double gr_spectrum_power_on_grid(const gr_spectrum_t *spec, double base_freq);

/* ---------------------------------------------------------------------------------------------------
 * Delay embedding
 * ------------------------------------------------------------------------------------------------- */

/* Number of delay vectors of a series of n samples: n - (dim - 1) * delay (0 if negative). */
size_t gr_embed_count(size_t n, size_t delay, size_t dim);

/* Delay vectors y_i = (x_i, x_{i+delay}, ..., x_{i+(dim-1) delay}), row-major, *out malloc'd (free()). */
gr_status gr_embed(const double *x, size_t n, size_t delay, size_t dim, double **out, size_t *n_out,
                   gr_error_t *err);

/* Average mutual information I(tau) [nats] between x_t and x_{t+tau} for tau = 0 .. max_lag (mi has
 * max_lag + 1 entries). Histogram estimator on n_bins equal-width bins per axis over [min, max] (as
 * TISEAN's `mutual`, the fixed-partition form of Fraser & Swinney 1986; 0 selects 16), averaged over
 * 8 x 8 grids shifted independently on each axis by 1/8 of a bin (averaged shifted histogram). Without
 * the averaging, a noise-free tone's I(tau) zigzags by ~0.05 nat with tau (the thin curve's cell
 * crossings) and its first minimum lands at random small lags; equiprobable (rank) bins were also
 * tried and are worse for this. Cost: 64 (max_lag + 1) n. */
gr_status gr_mutual_information(const double *x, size_t n, size_t max_lag, size_t n_bins, double *mi,
                                gr_error_t *err);

/* Delay = first local minimum t of I(tau) over 1 .. max_lag (I(t) < I(t-1) and I(t) <= I(t+1)); if the
 * minimum is a flat bottom (a run of lags around t with |I - I(t)| <= 0.01 (I(0) - I(t)), as binning
 * makes it for a pure tone), the middle of that run.
 * GR_E_NUMERIC if there is none; mi_out (max_lag + 1 entries) may be NULL. */
gr_status gr_embedding_delay(const double *x, size_t n, size_t max_lag, size_t n_bins, size_t *delay,
                             double *mi_out, gr_error_t *err);

/* False nearest neighbours (Kennel, Brown & Abarbanel 1992). For d = 1 .. max_dim, each delay vector in
 * dimension d (restricted to points that have a (d+1)-th coordinate) gets its Euclidean nearest
 * neighbour (excluding |i - j| <= theiler); it is false if |x_{i+d tau} - x_{j+d tau}| / R_d > r_tol
 * (criterion 1) or R_{d+1} / R_A > a_tol (criterion 2, R_A the standard deviation of x). Neighbours
 * closer than 1e-10 R_A are duplicates (exactly repeating series) and skipped. fraction[d-1]
 * is the false fraction; *dim is the first d with fraction < threshold. GR_E_NUMERIC if none.
 * Defaults: r_tol = 15, a_tol = 2, threshold = 0.01; at most max_points vectors are used (the first,
 * 0 = all) so the O(N^2) search stays bounded. fraction may be NULL (else max_dim entries). */
typedef struct {
  size_t max_dim;
  size_t theiler;
  double r_tol;
  double a_tol;
  double threshold;
  size_t max_points;
} gr_fnn_options_t;

void gr_fnn_options_default(gr_fnn_options_t *opt);
gr_status gr_embedding_fnn(const double *x, size_t n, size_t delay, const gr_fnn_options_t *opt, size_t *dim,
                           double *fraction, gr_error_t *err);

/* ---------------------------------------------------------------------------------------------------
 * Correlation dimension (Grassberger-Procaccia)
 * ------------------------------------------------------------------------------------------------- */

typedef struct {
  size_t theiler;      /* exclude pairs with |i - j| <= theiler (default 10) */
  size_t n_radii;      /* log-spaced radii (default 48) */
  double r_min, r_max; /* radius range; 0 = automatic: r_max = bounding-box diagonal, r_min = r_max * 1e-4 */
  size_t max_ref;      /* reference points: every ceil(N / max_ref)-th point (default 2000; 0 = all) */
  double slope_tol;    /* scaling region tolerance, relative to the median slope (default 0.05) */
  size_t min_region;   /* minimum number of local slopes in the region (default 6) */
  size_t min_pairs;    /* radii with fewer pairs inside are not used (default 200) */
} gr_corrdim_options_t;

void gr_corrdim_options_default(gr_corrdim_options_t *opt);

typedef struct {
  double d2;         /* least-squares slope of log C vs log r over the scaling region */
  double error;      /* sqrt(stderr^2 + (half range of local slopes in the region)^2) */
  double r_lo, r_hi; /* scaling region bounds (radii) */
  size_t n_radii;
  double *radius;              /* [n_radii] */
  double *corr;                /* [n_radii] C(r) = fraction of admissible pairs with distance < r */
  double *slope;               /* [n_radii] local slope (centred difference; NAN where undefined) */
  size_t region_lo, region_hi; /* indices into radius[], inclusive */
} gr_corrdim_t;

/* Correlation sum and D2 on n state vectors of dimension dim (row-major, Euclidean distance).
 * Scaling region rule: the local slopes s_k = d log C / d log r are formed by centred differences at
 * radii whose C counts at least min_pairs pairs and with C(r) < 0.5 (below saturation). The region
 * is the widest contiguous index range [a, b] (b - a + 1 >= min_region) such that every s_k in it
 * satisfies |s_k - median(s_a .. s_b)| <= slope_tol * median; ties prefer the smaller radii.
 * GR_E_NUMERIC if no region qualifies. Free with gr_corrdim_free. */
gr_status gr_correlation_dimension(const double *points, size_t n, size_t dim,
                                   const gr_corrdim_options_t *opt, gr_corrdim_t *out, gr_error_t *err);
void gr_corrdim_free(gr_corrdim_t *res);

/* ---------------------------------------------------------------------------------------------------
 * 0-1 test for chaos (Gottwald & Melbourne 2009, correlation method)
 * ------------------------------------------------------------------------------------------------- */

typedef struct {
  size_t n_c;    /* number of random c in (pi/5, 4 pi/5) (default 100) */
  uint64_t seed; /* private PRNG seed (default 0x5eed0001) */
  size_t n_cut;  /* displacement lags 1 .. n_cut (default n / 10) */
} gr_zero_one_options_t;

void gr_zero_one_options_default(gr_zero_one_options_t *opt);

/* K in [0, 1]: ~1 chaotic, ~0 regular. phi must be sampled once per forcing period (or a map's
 * iterates): an oversampled flow reads as regular. Uses the modified mean-square displacement
 * D_c(n) = M_c(n) - (E phi)^2 (1 - cos n c) / (1 - cos c) and K = median_c corr(n, D_c(n)), clamped
 * to [0, 1]. K_c values may be returned in kc (n_c entries) or NULL. */
gr_status gr_zero_one_test(const double *phi, size_t n, const gr_zero_one_options_t *opt, double *k,
                           double *kc, gr_error_t *err);

/* ---------------------------------------------------------------------------------------------------
 * Largest Lyapunov exponent from a time series (Rosenstein, Collins & De Luca 1993)
 * ------------------------------------------------------------------------------------------------- */

typedef struct {
  size_t delay, dim;     /* embedding (required, >= 1) */
  size_t theiler;        /* neighbours must satisfy |i - j| > theiler (0 = delay * dim) */
  size_t max_steps;      /* curve length in samples; must reach the plateau (default 800) */
  size_t max_ref;        /* reference points: every ceil(M / max_ref)-th vector (default 2000, 0 = all) */
  size_t fit_lo, fit_hi; /* fit range in steps; fit_hi = 0 selects it automatically */
} gr_rosenstein_options_t;

void gr_rosenstein_options_default(gr_rosenstein_options_t *opt);

typedef struct {
  double lambda; /* largest exponent [1/s] = slope of the curve / (1 / sample_rate) */
  double intercept;
  size_t fit_lo, fit_hi; /* steps used (inclusive) */
  size_t n_steps;
  double *divergence; /* [n_steps] mean ln distance after i steps */
} gr_rosenstein_t;

/* Each reference vector's nearest neighbour (Euclidean, outside the Theiler window) is followed for
 * max_steps; divergence[i] = mean over pairs of ln |y_{j+i} - y_{nn(j)+i}| (zero distances skipped;
 * neighbours closer than 1e-10 rms(x) sqrt(dim) are duplicates of an exactly repeating series and
 * are not chosen).
 * Automatic fit range: y0 = divergence[0], y_sat = mean of the last quarter of the curve,
 * Delta = y_sat - y0; if Delta < 0.5 (no growth) the whole curve is fitted, otherwise the fit runs from
 * the first step where the curve exceeds y0 + 0.3 Delta to the first step after it exceeding
 * y0 + 0.7 Delta (skipping the initial fast alignment and the bend into saturation; choose max_steps
 * so the curve saturates, or give fit_lo/fit_hi). lambda is the least-squares slope times sample_rate. Free
 * with gr_rosenstein_free. */
gr_status gr_lyapunov_rosenstein(const double *x, size_t n, double sample_rate,
                                 const gr_rosenstein_options_t *opt, gr_rosenstein_t *out, gr_error_t *err);
void gr_rosenstein_free(gr_rosenstein_t *res);

/* ---------------------------------------------------------------------------------------------------
 * Poincare sections of a sampled trajectory
 *
 * A stroboscopic section needs forcing with a common period; when the forcing is not periodic (ball
 * passage at an irrational ratio to the shaft speed) the section is a hyperplane in the state space
 * instead. Trajectories are row-major samples x[i * stride + k] at times t[i] (strictly increasing).
 * Each crossing between samples i and i + 1 is located on the cubic Lagrange interpolant through the
 * samples i - 1 .. i + 2 (fewer at the ends), so the error falls as h^4 with the sample step h, and the
 * other coordinates are interpolated at the crossing with the same weights.
 * ------------------------------------------------------------------------------------------------- */

/* Crossings of x[col] = level: direction +1 upward, -1 downward, 0 both. Up to cap crossings are
 * written: times to t_cross, full rows (dim coordinates) to x_cross (cap * dim); *n_cross is the number
 * found (which may exceed cap: the rest are counted, not written). */
gr_status gr_section_hyperplane(const double *t, const double *x, size_t n, size_t stride, size_t dim,
                                size_t col, double level, int direction, double *t_cross, double *x_cross,
                                size_t cap, size_t *n_cross, gr_error_t *err);

/* Local maxima of one coordinate y[i * stride]: the section dy/dt = 0 crossed downward, each refined
 * to the maximum of the cubic interpolant around the largest sample. Writes up to cap times and values;
 * *n_max counts all. A plateau of equal samples counts once. */
gr_status gr_section_maxima(const double *t, const double *y, size_t n, size_t stride, double *t_max,
                            double *y_max, size_t cap, size_t *n_max, gr_error_t *err);

/* ---------------------------------------------------------------------------------------------------
 * Settling of a transient
 *
 * Whether a sequence of Poincare samples (one per forcing period, n_obs coordinates per sample,
 * row-major) has stopped drifting, so that a transient may end there. The last two blocks of `block`
 * samples are compared, coordinate by coordinate, by two statistics of each: the sample x itself and
 * the step |x_i - x_(i-1)| between successive samples. For each, the blocks' means and their standard
 * deviations must agree within
 *     tol * scale + z * (standard error of the difference, as for independent samples),
 * scale = max(range of x over both blocks, floor[j]).
 * - The first term is the deterministic part: near a periodic orbit the samples converge to a few
 *   points and their scatter vanishes, so the blocks must agree to a small fraction of the motion's
 *   size (floor: e.g. 1 % of the probe's peak-to-peak over the revolutions).
 * - The second is sampling noise: the blocks of a stationary chaotic or quasi-periodic sequence differ
 *   by chance, by about s sqrt(2 / block) in the mean and s / sqrt(block) in the spread.
 * - A drift is not noise: a monotone approach (x_k = x* + a mu^k, 0 < mu < 1) moves the mean by about
 *   3.5 times the blocks' own scatter, whatever its size, and an alternating or spiralling approach
 *   (mu < 0 or complex) shrinks the steps and the spread; either fails until it is below the
 *   deterministic tolerance.
 * - Never settled with fewer than min_samples samples (the run-in), nor with fewer than 2 block.
 * - Being statistical, it sees a drift or a change of spread of a scattered sequence only when it is
 *   larger than the allowance: with blocks of 25, a drift of the mean of more than about 0.9 standard
 *   deviations a block, a change of the spread of more than about 40 %. Smaller ones the caller's
 *   check of the record (which compares 50 samples with 50) has to find.
 * What it cannot see: a decay too slow to show within two blocks (|mu|^block near 1), and transient
 * chaos that would fall onto another attractor later. The run-in and the caller's own check of the
 * recorded samples are the guard against the first; nothing but a longer run guards the second.
 * ------------------------------------------------------------------------------------------------- */

typedef struct {
  size_t block;       /* samples per block (25) */
  size_t min_samples; /* the run-in: no verdict of "settled" below this many samples (50) */
  double tol_mean;    /* deterministic tolerance on the block means, fraction of the scale (0.01) */
  double tol_spread;  /* the same on the block standard deviations (0.05) */
  double z;           /* sampling-noise allowance, in standard errors (3) */
} gr_settle_options_t;

gr_settle_options_t gr_settle_options_default(void);

/* True when the last 2 * block samples of x (n samples of n_obs coordinates) pass the test above for
 * every coordinate. floor: n_obs least scales (NULL: none). Allocates nothing; x is not modified. */
bool gr_settle_stationary(const double *x, size_t n, size_t n_obs, const double *floor,
                          const gr_settle_options_t *opt);

/* ---------------------------------------------------------------------------------------------------
 * Measured series from CSV
 * ------------------------------------------------------------------------------------------------- */

/* Lines longer than this (bytes, without the newline) are refused. */
#define GR_SERIES_CSV_MAX_LINE (1u << 20)
#define GR_SERIES_NAME_MAX     128

/* One column of a CSV file, with the sampling rate inferred from a time column when there is one. */
typedef struct {
  size_t n;                             /* samples (data rows) */
  double *x;                            /* [n] the selected column, malloc'd (free() or gr_series_free) */
  bool has_time;                        /* a time column was found */
  double t0;                            /* its first value [s] (0 without a time column) */
  double rate;                          /* 1 / its uniform step [1/s] (0 without a time column) */
  size_t column;                        /* 0-based index of the selected column */
  char column_name[GR_SERIES_NAME_MAX]; /* the header cell as written (truncated) */
  char time_name[GR_SERIES_NAME_MAX];   /* "" without a time column */
} gr_series_t;

/* Reads the column `column` of a comma-separated file with a header row. Fields are trimmed of blanks;
 * a field wrapped in double quotes loses them (quoted commas are not supported). Blank lines and lines
 * starting with '#' are skipped; CRLF line ends are accepted.
 * Column selection: an exact header match, else a match ignoring a trailing " [unit]" ("pinion.x [m]"
 * matches "pinion.x"); two such matches are ambiguous (error). The time column is the first named
 * "time" or "t" (with or without a unit); it must be strictly increasing with a uniform step: every
 * |t_i - (t_0 + i dt)| <= 1e-6 dt + 1e-11 |t_i| (the second term allows for the printed precision),
 * dt = (t_last - t_0) / (n - 1); else the error names the first offending row. Every row must have
 * the header's number of fields; only the selected and the time column must hold finite numbers.
 * Errors name path:line[:column] and what was expected (the available columns for a missing one).
 * Never reads or writes out of bounds on any input. Free the result with gr_series_free. */
gr_status gr_series_csv_read(const char *path, const char *column, gr_series_t *out, gr_error_t *err);

/* The same on an in-memory text of len bytes (need not be NUL-terminated); `source` names it in errors. */
gr_status gr_series_csv_parse(const char *text, size_t len, const char *source, const char *column,
                              gr_series_t *out, gr_error_t *err);

void gr_series_free(gr_series_t *series);

#ifdef __cplusplus
}
#endif
#endif
