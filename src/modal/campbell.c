/* Campbell diagram: modes over a speed grid, followed by shape (MAC) rather than by frequency
 * order, so that two modes crossing in frequency keep their identity; then the critical speeds where
 * a 1X or mesh-order excitation line meets a tracked mode. */
#include "modal_internal.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define GR_TWO_PI 6.283185307179586476925286766559

/* Speeds solved ahead of the (sequential) tracking, split over the workers. Fixed, so memory stays
 * bounded on long sweeps and the split does not depend on the worker count; each speed's solve is
 * independent, so results are identical whatever the number of workers. */
#define GR_CAMPBELL_CHUNK       16
#define GR_CAMPBELL_MAX_WORKERS 4
/* A track is continued only by a mode at least this similar; below it the track has left the
 * candidates (NaN at that speed) rather than jumping to an unrelated mode. */
#define GR_TRACK_MAC_MIN 0.05

typedef struct {
  double mac, df;
  size_t t, c;
} pair_t;

static int cmp_pair(const void *pa, const void *pb) {
  const pair_t *a = pa, *b = pb;
  if (a->mac != b->mac)
    return a->mac > b->mac ? -1 : 1;
  if (a->df != b->df)
    return a->df < b->df ? -1 : 1;
  if (a->t != b->t)
    return a->t < b->t ? -1 : 1;
  return a->c < b->c ? -1 : (a->c > b->c);
}

static int cmp_critical(const void *pa, const void *pb) {
  const gr_critical_t *a = pa, *b = pb;
  if (a->speed != b->speed)
    return a->speed < b->speed ? -1 : 1;
  if (a->track != b->track)
    return a->track < b->track ? -1 : 1;
  if (a->kind != b->kind)
    return a->kind < b->kind ? -1 : 1;
  return a->source < b->source ? -1 : (a->source > b->source);
}

void gr_campbell_free(gr_campbell_t *c) {
  if (!c)
    return;
  free(c->speeds);
  free(c->f_hz);
  free(c->zeta);
  free(c->whirl);
  free(c->kind);
  free(c->critical);
  memset(c, 0, sizeof *c);
}

typedef struct {
  gr_critical_t *items;
  size_t count, cap;
} crit_list_t;

static gr_status crit_push(crit_list_t *l, gr_critical_t c, gr_error_t *err) {
  if (l->count == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 16;
    gr_critical_t *p = realloc(l->items, cap * sizeof *p);
    if (!p)
      return gr_error_add(err, GR_E_NOMEM, "out of memory collecting critical speeds");
    l->items = p;
    l->cap = cap;
  }
  l->items[l->count++] = c;
  return GR_OK;
}

/* Every place where f_track - order * speed / 2 pi changes sign, linearly interpolated; a zero exactly
 * on a grid point is one crossing (the two intervals beside it are not counted again). */
static gr_status line_crossings(const gr_campbell_t *c, size_t t, gr_excitation_kind kind, size_t source,
                                double order, crit_list_t *list, gr_error_t *err) {
  size_t ns = c->n_speeds;
  const double *f = c->f_hz + t * ns;
  for (size_t k = 0; k < ns; k++) {
    double gk = f[k] - order * c->speeds[k] / GR_TWO_PI;
    if (!isfinite(gk))
      continue;
    gr_critical_t cr = {.track = t, .kind = kind, .source = source, .order = order};
    if (gk == 0.0) {
      cr.speed = c->speeds[k];
      cr.f_hz = f[k];
      if (crit_push(list, cr, err) != GR_OK)
        return GR_E_NOMEM;
      continue;
    }
    if (k + 1 == ns)
      break;
    double gn = f[k + 1] - order * c->speeds[k + 1] / GR_TWO_PI;
    if (!isfinite(gn) || gn == 0.0 || (gk > 0.0) == (gn > 0.0))
      continue;
    double theta = gk / (gk - gn);
    cr.speed = c->speeds[k] + theta * (c->speeds[k + 1] - c->speeds[k]);
    cr.f_hz = f[k] + theta * (f[k + 1] - f[k]);
    if (crit_push(list, cr, err) != GR_OK)
      return GR_E_NOMEM;
  }
  return GR_OK;
}

static gr_status critical_speeds(const gr_model_t *model, gr_campbell_t *c, gr_error_t *err) {
  crit_list_t list = {0};
  gr_status st = GR_OK;
  for (size_t t = 0; t < c->n_tracks && st == GR_OK; t++) {
    for (size_t s = 0; model->spin_ratio && s < model->n_shafts && st == GR_OK; s++) {
      double order = fabs(model->spin_ratio[s]);
      if (order > 0.0)
        st = line_crossings(c, t, GR_EXCITATION_SHAFT, s, order, &list, err);
    }
    for (size_t m = 0; model->meshes && m < model->n_meshes && st == GR_OK; m++) {
      double order = model->meshes[m].order;
      if (order > 0.0)
        st = line_crossings(c, t, GR_EXCITATION_MESH, m, order, &list, err);
    }
  }
  if (st != GR_OK) {
    free(list.items);
    return st;
  }
  if (list.count > 0)
    qsort(list.items, list.count, sizeof *list.items, cmp_critical);
  c->critical = list.items;
  c->n_critical = list.count;
  return GR_OK;
}

static void record(gr_campbell_t *c, size_t t, size_t s, const gr_mode_t *m) {
  size_t k = t * c->n_speeds + s;
  if (m) {
    c->f_hz[k] = m->f_hz;
    c->zeta[k] = m->zeta;
    c->whirl[k] = m->whirl;
    c->kind[k] = m->kind;
  } else {
    c->f_hz[k] = NAN;
    c->zeta[k] = NAN;
    c->whirl[k] = GR_WHIRL_NONE;
    c->kind[k] = GR_KIND_COUPLED;
  }
}

typedef struct {
  gr__modal_ctx_t ctx;
  const double *speeds;
  size_t n_low;
  size_t first, last, stride; /* speeds first, first + stride, ... < last */
  size_t chunk_start;
  gr_modes_t *results; /* indexed by speed - chunk_start */
  gr_status *status;
  gr_error_t *errors;
} worker_t;

static void *worker_run(void *arg) {
  worker_t *w = arg;
  for (size_t s = w->first; s < w->last; s += w->stride) {
    size_t k = s - w->chunk_start;
    gr_error_init(&w->errors[k]);
    w->status[k] = gr__modal_ctx_solve(&w->ctx, w->speeds[s], w->n_low, &w->results[k], &w->errors[k]);
  }
  return NULL;
}

/* OpenBLAS (the BLAS gr_modal links) reports its own thread count; not in a public header of every
 * OpenBLAS package, hence the declaration here. */
int openblas_get_num_threads(void);

/* Workers over speeds only when BLAS runs single-threaded: when OpenBLAS already spreads every call
 * over the cores, a second level of threads oversubscribes them (measured on 2 cores, 132 DOF,
 * 100 speeds: 7.4 s with both levels, 3.0 s BLAS threads only, 1.5 s speed workers only). */
static size_t worker_count(size_t n_speeds) {
  if (openblas_get_num_threads() > 1)
    return 1;
  long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  size_t w = cpus > 0 ? (size_t)cpus : 1;
  if (w > GR_CAMPBELL_MAX_WORKERS)
    w = GR_CAMPBELL_MAX_WORKERS;
  if (w > n_speeds)
    w = n_speeds;
  return w > 0 ? w : 1;
}

/* Solves speeds [start, end) on the workers (worker 0 in the calling thread). */
static void solve_chunk(worker_t *workers, size_t n_workers, size_t start, size_t end) {
  pthread_t threads[GR_CAMPBELL_MAX_WORKERS];
  bool started[GR_CAMPBELL_MAX_WORKERS] = {false};
  for (size_t w = 0; w < n_workers; w++) {
    workers[w].chunk_start = start;
    workers[w].first = start + w;
    workers[w].last = end;
    workers[w].stride = n_workers;
  }
  for (size_t w = 1; w < n_workers; w++)
    started[w] = pthread_create(&threads[w], NULL, worker_run, &workers[w]) == 0;
  worker_run(&workers[0]);
  for (size_t w = 1; w < n_workers; w++) {
    if (started[w])
      pthread_join(threads[w], NULL);
    else
      worker_run(&workers[w]); /* no thread to spare: same work, here */
  }
}

/* Greedy maximum-MAC assignment of tracks to this speed's candidates; frequency proximity only
 * breaks exact ties. */
static void assign(const gr_modes_t *modes, size_t n_rb, const double complex *ref, const double *f_prev,
                   size_t n_tracks, size_t n, pair_t *pairs, bool *taken, long *assigned) {
  size_t nc = modes->n_modes - n_rb, np = 0;
  for (size_t t = 0; t < n_tracks; t++)
    for (size_t c = 0; c < nc; c++) {
      const gr_mode_t *m = &modes->modes[n_rb + c];
      double mac = gr_mac(ref + t * n, modes->shapes + (n_rb + c) * n, n);
      if (mac >= GR_TRACK_MAC_MIN)
        pairs[np++] = (pair_t){mac, fabs(m->f_hz - f_prev[t]), t, c};
    }
  qsort(pairs, np, sizeof *pairs, cmp_pair);
  for (size_t c = 0; c < nc; c++)
    taken[c] = false;
  for (size_t t = 0; t < n_tracks; t++)
    assigned[t] = -1;
  for (size_t p = 0; p < np; p++) {
    if (assigned[pairs[p].t] >= 0 || taken[pairs[p].c])
      continue;
    assigned[pairs[p].t] = (long)pairs[p].c;
    taken[pairs[p].c] = true;
  }
}

gr_status gr_campbell(const gr_model_t *model, const double *speeds, size_t n_speeds, size_t n_tracks,
                      gr_campbell_t *out, gr_error_t *err) {
  if (!out)
    return gr_error_add(err, GR_E_INPUT, "campbell: no output given");
  memset(out, 0, sizeof *out);
  if (!speeds || n_speeds == 0)
    return gr_error_add(err, GR_E_INPUT, "campbell: no speeds given (need at least one)");
  if (n_tracks == 0)
    return gr_error_add(err, GR_E_INPUT, "campbell: the number of tracked modes must be at least 1");
  for (size_t k = 0; k < n_speeds; k++) {
    if (!isfinite(speeds[k]))
      return gr_error_add(err, GR_E_INPUT, "campbell: speed %zu (%g rad/s) is not finite", k + 1, speeds[k]);
    if (k > 0 && !(speeds[k] > speeds[k - 1]))
      return gr_error_add(
          err, GR_E_INPUT,
          "campbell: speeds must be strictly ascending, but speed %zu (%g rad/s) follows %g rad/s", k + 1,
          speeds[k], speeds[k - 1]);
  }
  size_t n_workers = worker_count(n_speeds);
  worker_t workers[GR_CAMPBELL_MAX_WORKERS];
  memset(workers, 0, sizeof workers);
  size_t n_ready = 0;
  gr_status st = gr__modal_ctx_init(&workers[0].ctx, model, err);
  if (st != GR_OK)
    return st;
  for (n_ready = 1; n_ready < n_workers; n_ready++)
    if (gr__modal_ctx_share(&workers[n_ready].ctx, &workers[0].ctx, NULL) != GR_OK)
      break;
  n_workers = n_ready; /* fewer workers if memory is short: not an error, the results do not change */

  size_t n = workers[0].ctx.n, n_rb = workers[0].ctx.n_rb;
  gr_modes_t *results = gr_calloc(GR_CAMPBELL_CHUNK, sizeof *results, err);
  gr_status *status = gr_calloc(GR_CAMPBELL_CHUNK, sizeof *status, err);
  gr_error_t *errors = gr_calloc(GR_CAMPBELL_CHUNK, sizeof *errors, err);
  out->n_speeds = n_speeds;
  out->n_tracks = n_tracks;
  out->speeds = gr_calloc(n_speeds, sizeof *out->speeds, err);
  out->f_hz = gr_calloc(n_tracks * n_speeds, sizeof *out->f_hz, err);
  out->zeta = gr_calloc(n_tracks * n_speeds, sizeof *out->zeta, err);
  out->whirl = gr_calloc(n_tracks * n_speeds, sizeof *out->whirl, err);
  out->kind = gr_calloc(n_tracks * n_speeds, sizeof *out->kind, err);
  double complex *ref = gr_calloc(n * n_tracks, sizeof *ref, err);
  double *f_prev = gr_calloc(n_tracks, sizeof *f_prev, err);
  /* candidates are bounded by the modes there are */
  pair_t *pairs = gr_calloc(n_tracks * 2 * n, sizeof *pairs, err);
  bool *taken = gr_calloc(2 * n, sizeof *taken, err);
  long *assigned = gr_calloc(n_tracks, sizeof *assigned, err);
  if (!results || !status || !errors || !out->speeds || !out->f_hz || !out->zeta || !out->whirl ||
      !out->kind || !ref || !f_prev || !pairs || !taken || !assigned) {
    st = GR_E_NOMEM;
    goto done;
  }
  memcpy(out->speeds, speeds, n_speeds * sizeof *speeds);
  for (size_t w = 0; w < n_workers; w++) {
    workers[w].speeds = speeds;
    workers[w].n_low = n_tracks;
    workers[w].results = results;
    workers[w].status = status;
    workers[w].errors = errors;
  }

  for (size_t start = 0; start < n_speeds && st == GR_OK; start += GR_CAMPBELL_CHUNK) {
    size_t end = start + GR_CAMPBELL_CHUNK < n_speeds ? start + GR_CAMPBELL_CHUNK : n_speeds;
    solve_chunk(workers, n_workers, start, end);
    for (size_t s = start; s < end; s++) {
      gr_modes_t *modes = &results[s - start];
      if (st == GR_OK && status[s - start] != GR_OK) {
        st = gr_error_add(err, status[s - start], "%s", errors[s - start].text);
        continue;
      }
      if (st != GR_OK)
        continue;
      size_t nc = modes->n_modes - n_rb;
      if (s == 0) {
        if (nc == 0) {
          st = gr_error_add(err, GR_E_INPUT, "campbell: the model has no non-rigid mode to track");
          continue;
        }
        /* Fewer flexible modes than asked for: track what there is (the arrays' tails go unused). */
        if (nc < out->n_tracks)
          out->n_tracks = nc;
        for (size_t t = 0; t < out->n_tracks; t++)
          assigned[t] = (long)t;
      } else {
        assign(modes, n_rb, ref, f_prev, out->n_tracks, n, pairs, taken, assigned);
      }
      for (size_t t = 0; t < out->n_tracks; t++) {
        if (assigned[t] < 0) {
          record(out, t, s, NULL);
          continue;
        }
        size_t c = n_rb + (size_t)assigned[t];
        record(out, t, s, &modes->modes[c]);
        memcpy(ref + t * n, modes->shapes + c * n, n * sizeof *ref);
        f_prev[t] = modes->modes[c].f_hz;
      }
    }
    for (size_t s = start; s < end; s++)
      gr_modes_free(&results[s - start]);
  }
  if (st == GR_OK)
    st = critical_speeds(model, out, err);
done:
  free(results);
  free(status);
  free(errors);
  free(ref);
  free(f_prev);
  free(pairs);
  free(taken);
  free(assigned);
  for (size_t w = n_workers; w-- > 0;)
    gr__modal_ctx_free(&workers[w].ctx);
  if (st != GR_OK)
    gr_campbell_free(out);
  return st;
}
