/* Benchmark (not a test): a 1,000,000-point bifurcation figure written as PNG + SVG.
 * Usage: bench_plot [OUT_DIR] [repeats]
 * The data are a logistic-map sweep (2000 parameter values x 500 samples: branches, chaos and windows,
 * the structure of a real sweep) with three state bands. Prints the wall time of each run, the median
 * and minimum, the CPU time, and the file sizes. */
#include "gearrotor/plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <time.h>

#define STEPS   2000
#define SAMPLES 500

static double clock_s(clockid_t id) {
  struct timespec t;
  clock_gettime(id, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static long file_size(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "/tmp";
  const int repeats = argc > 2 ? atoi(argv[2]) : 3;
  if (repeats < 1 || repeats > 100)
    return 2;
  const size_t n = (size_t)STEPS * SAMPLES;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  if (!x || !y)
    return 4;
  for (int i = 0; i < STEPS; i++) {
    const double r = 2.9 + 1.1 * i / (STEPS - 1);
    double v = 0.4;
    for (int k = 0; k < 300; k++)
      v = r * v * (1 - v);
    for (int k = 0; k < SAMPLES; k++) {
      v = r * v * (1 - v);
      x[(size_t)i * SAMPLES + k] = 1000 + 5000.0 * i / (STEPS - 1);
      y[(size_t)i * SAMPLES + k] = 20 * (v - 0.5);
    }
  }
  const double to_rpm = 5000 / 1.1;
  const gr_plot_band_t bands[3] = {
      {1000, 1000 + 0.6699 * to_rpm, "period doubling", GR_PLOT_STATE_PERIODIC},
      {1000 + 0.6699 * to_rpm, 1000 + 0.9284 * to_rpm, "chaotic", GR_PLOT_STATE_CHAOTIC},
      {1000 + 0.9284 * to_rpm, 6000, "window + chaos", GR_PLOT_STATE_OTHER},
  };
  gr_plot_bifurcation_t data = {x, y, n, bands, 3, NULL, 0};
  gr_plot_options_t opt = gr_plot_options_default();
  opt.title = "Bifurcation diagram (10<sup>6</sup> points)";
  opt.x_label = "speed <i>n</i> (rpm)";
  opt.y_label = "<i>x</i><sub>p</sub> (µm)";
  char base[1024];
  snprintf(base, sizeof base, "%s/bench_plot_bifurcation", dir);
  double *t = malloc((size_t)repeats * sizeof *t), *cpu = malloc((size_t)repeats * sizeof *cpu);
  gr_error_t err;
  for (int r = 0; r < repeats; r++) {
    gr_error_init(&err);
    const double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    if (gr_plot_bifurcation(&data, &opt, base, &err) != GR_OK) {
      fprintf(stderr, "%s\n", err.text);
      return 4;
    }
    t[r] = clock_s(CLOCK_MONOTONIC) - t0;
    cpu[r] = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0; /* CPU time: less sensitive to a busy machine */
    printf("run %d: wall %.3f s, cpu %.3f s\n", r + 1, t[r], cpu[r]);
  }
  qsort(t, (size_t)repeats, sizeof *t, cmp);
  qsort(cpu, (size_t)repeats, sizeof *cpu, cmp);
  char png[1100], svg[1100];
  snprintf(png, sizeof png, "%s.png", base);
  snprintf(svg, sizeof svg, "%s.svg", base);
  printf("bifurcation %zu points, PNG + SVG: wall median %.3f s, min %.3f s; cpu median %.3f s (%d runs); "
         "PNG %ld bytes, SVG %ld bytes\n",
         n, t[repeats / 2], t[0], cpu[repeats / 2], repeats, file_size(png), file_size(svg));
  free(t);
  free(cpu);
  free(x);
  free(y);
  return 0;
}
