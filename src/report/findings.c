/* Key findings: the sentences at the top of a report, written from summary.json alone, so that what the
 * reader is told is exactly what the tables below it say. A reviewer scans them for: where the motion
 * stops being periodic, how large it gets, what a design change does, which critical speeds sit too
 * near the operating range, and which criteria failed. */
#include "report_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

/* At most this many ranges are listed per state; the rest are counted. */
#define MAX_RANGES_LISTED 4

typedef struct {
  char text[1024];
  size_t len;
} line_t;

static void put(line_t *l, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(line_t *l, const char *fmt, ...) {
  if (l->len >= sizeof l->text - 1)
    return;
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(l->text + l->len, sizeof l->text - l->len, fmt, ap);
  va_end(ap);
  if (n > 0)
    l->len = l->len + (size_t)n < sizeof l->text ? l->len + (size_t)n : sizeof l->text - 1;
}

static double num(const json_t *o, const char *key) {
  const json_t *v = json_object_get(o, key);
  return json_is_number(v) ? json_number_value(v) : NAN;
}

static const char *str(const json_t *o, const char *key) {
  const char *s = json_string_value(json_object_get(o, key));
  return s ? s : "";
}

/* A parameter value as the tables print it: speeds in whole rpm, other values to 4 digits. */
static void put_value(line_t *l, double v, const char *unit) {
  if (!strcmp(unit, "rpm"))
    put(l, "%.0f", v);
  else
    put(l, "%.4g", v);
}

static void put_range(line_t *l, double from, double to, const char *unit) {
  put_value(l, from, unit);
  if (to != from) {
    put(l, "–");
    put_value(l, to, unit);
  }
}

/* "chaotic at 7900–8000 and 8200 rpm" for every band of one state. */
static size_t put_state_ranges(line_t *l, const json_t *bands, const char *state, const char *unit) {
  size_t k, n = 0, listed = 0;
  const json_t *b;
  json_array_foreach(bands, k, b) {
    n += !strcmp(str(b, "state"), state);
  }
  if (!n)
    return 0;
  put(l, "%s at ", state);
  json_array_foreach(bands, k, b) {
    if (strcmp(str(b, "state"), state) || listed == MAX_RANGES_LISTED)
      continue;
    if (listed)
      put(l, listed + 1 == n ? " and " : ", ");
    put_range(l, num(b, "from"), num(b, "to"), unit);
    ++listed;
  }
  if (n > listed)
    put(l, " and %zu more bands", n - listed);
  if (unit[0])
    put(l, " %s", unit);
  return n;
}

/* The state that covers most of the sweep, by band width (ties to the first). */
static const char *dominant_state(const json_t *bands) {
  const char *best = "";
  double best_w = -1;
  size_t i, j;
  const json_t *a, *b;
  json_array_foreach(bands, i, a) {
    double w = 0;
    json_array_foreach(bands, j, b) {
      if (!strcmp(str(a, "state"), str(b, "state")))
        w += num(b, "to") - num(b, "from") + 1e-9;
    }
    if (w > best_w) {
      best_w = w;
      best = str(a, "state");
    }
  }
  return best;
}

/* Where the continued periodic orbit bifurcates, and how: the statement a review can sign ("the
 * orbit loses stability by period doubling at 5323 rpm"). */
static void put_continuation(line_t *l, const json_t *c, const char *unit) {
  if (!json_is_object(c))
    return;
  const json_t *bifs = json_object_get(c, "bifurcations");
  if (!json_array_size(bifs)) {
    put(l, " The periodic orbit, continued over the range, stays stable with no bifurcation.");
    return;
  }
  put(l, " Continuation of the periodic orbit finds ");
  size_t k;
  const json_t *b;
  json_array_foreach(bifs, k, b) {
    if (k == MAX_RANGES_LISTED) {
      put(l, " and %zu more", json_array_size(bifs) - k);
      break;
    }
    if (k)
      put(l, k + 1 == json_array_size(bifs) ? " and " : ", ");
    put(l, "%s at ", str(b, "type"));
    put_value(l, num(b, "value"), unit);
    if (unit[0])
      put(l, " %s", unit);
    put(l, " (multiplier %.3f", num(b, "multiplier_re"));
    if (num(b, "multiplier_im") != 0)
      put(l, " %+.3fi", num(b, "multiplier_im"));
    put(l, ")");
  }
  put(l, ".");
}

static void sweep_findings(const json_t *sw, json_t *out) {
  const json_t *bands = json_object_get(sw, "bands");
  const char *unit = str(sw, "unit"), *name = str(sw, "name"), *probe = str(sw, "probe");
  const size_t n = json_array_size(bands);
  if (!n)
    return;
  line_t l = {.len = 0};
  put(&l, "Sweep %s: ", name);
  const char *main_state = dominant_state(bands);
  if (n == 1) {
    put(&l, "%s throughout ", main_state);
    put_range(&l, num(json_array_get(bands, 0), "from"), num(json_array_get(bands, n - 1), "to"), unit);
    if (unit[0])
      put(&l, " %s", unit);
  } else {
    put(&l, "mostly %s; ", main_state);
    /* The departures from the main state, worst first: that is the order a reviewer reads them in. */
    static const char *order[] = {"failed", "chaotic", "quasi-periodic", "undetermined"};
    size_t written = 0;
    for (size_t s = 0; s < sizeof order / sizeof order[0]; ++s) {
      if (!strcmp(order[s], main_state))
        continue;
      line_t part = {.len = 0};
      if (put_state_ranges(&part, bands, order[s], unit)) {
        put(&l, "%s%s", written++ ? "; " : "", part.text);
      }
    }
    /* Period-N states other than the main one, in the order they appear. */
    size_t k;
    const json_t *b;
    json_array_foreach(bands, k, b) {
      const char *st = str(b, "state");
      if (strncmp(st, "period-", 7) || !strcmp(st, main_state))
        continue;
      bool seen = false;
      for (size_t j = 0; j < k; ++j)
        seen |= !strcmp(str(json_array_get(bands, j), "state"), st);
      if (seen)
        continue;
      line_t part = {.len = 0};
      put_state_ranges(&part, bands, st, unit);
      put(&l, "%s%s", written++ ? "; " : "", part.text);
    }
  }
  put(&l, ".");
  /* The largest response and where it occurs: the number a design limit is set against. */
  double worst = -INFINITY;
  const json_t *at = NULL;
  size_t k;
  const json_t *b;
  json_array_foreach(bands, k, b) {
    const double v = num(b, "rms_max_um");
    if (isfinite(v) && v > worst) {
      worst = v;
      at = b;
    }
  }
  if (at) {
    put(&l, " Largest %s RMS (about the mean) %.3g µm, in the ", probe, worst);
    put_range(&l, num(at, "from"), num(at, "to"), unit);
    if (unit[0])
      put(&l, " %s", unit);
    put(&l, " band.");
  }
  const double w = num(sw, "chaotic_width");
  if (w > 0)
    put(&l, " Chaotic bands total %.4g%s%s.", w, unit[0] ? " " : "", unit);
  put_continuation(&l, json_object_get(sw, "continuation"), unit);
  json_array_append_new(out, json_string(l.text));
}

/* What a variant changes, largest differences first: its verdict, the critical speed that moved most,
 * the RMS change per band, the chaotic width and where the state differs. */
static void variant_findings(const json_t *v, json_t *out) {
  line_t l = {.len = 0};
  const json_t *cmp = json_object_get(v, "comparison"), *verdict = json_object_get(v, "verdict");
  const double n_crit = num(verdict, "criteria"), n_failed = num(verdict, "failed");
  put(&l, "Variant %s against %s: ", str(v, "name"), str(cmp, "against"));
  if (n_crit > 0)
    put(&l, "%.0f of %.0f criteria passed", n_crit - n_failed, n_crit);
  /* The largest critical-speed shift among those that matter in either case. */
  const json_t *crit = json_object_get(cmp, "critical"), *c, *most = NULL;
  size_t k;
  json_array_foreach(crit, k, c) {
    const double d = num(c, "shift_rpm");
    if (isfinite(d) && (!most || fabs(d) > fabs(num(most, "shift_rpm"))))
      most = c;
  }
  if (most)
    put(&l, "%scritical speed of mode %.0f (%s) moves %+.0f rpm, %.0f → %.0f rpm (%s → %s)",
        n_crit > 0 ? "; " : "", num(most, "mode"), str(most, "excitation"), num(most, "shift_rpm"),
        num(most, "base_rpm"), num(most, "variant_rpm"), str(most, "status_base"),
        str(most, "status_variant"));
  const json_t *modes = json_object_get(cmp, "modes"), *m, *mm = NULL;
  /* Only modes of one kind in both cases: numbers follow frequency order, and where a shorter or
   * longer part reorders the modes, mode k of the variant is another mode than the base's. */
  json_array_foreach(modes, k, m) {
    const double d = num(m, "change_percent");
    if (isfinite(d) && !strcmp(str(m, "kind_base"), str(m, "kind_variant")) &&
        (!mm || fabs(d) > fabs(num(mm, "change_percent"))))
      mm = m;
  }
  if (mm)
    put(&l, "; mode %.0f changes most, %.4g → %.4g Hz (%+.1f %%)", num(mm, "mode"), num(mm, "f_base_hz"),
        num(mm, "f_variant_hz"), num(mm, "change_percent"));
  const json_t *sweeps = json_object_get(cmp, "sweeps"), *sw;
  json_array_foreach(sweeps, k, sw) {
    const char *unit = str(sw, "unit");
    put(&l, "; sweep %s: ", str(sw, "name"));
    const double wa = num(sw, "chaotic_width_a"), wb = num(sw, "chaotic_width_b"),
                 pc = num(sw, "chaotic_width_change_percent");
    if (wa > 0 || wb > 0) {
      put(&l, "chaotic width %.4g → %.4g %s", wa, wb, unit);
      if (isfinite(pc))
        put(&l, " (%+.0f %%)", pc);
      put(&l, ", ");
    } else {
      put(&l, "no chaotic band in either, ");
    }
    const json_t *rows = json_object_get(sw, "rows");
    double lo = INFINITY, hi = -INFINITY;
    size_t changed = 0, j;
    const json_t *row, *first_changed = NULL, *biggest = NULL;
    json_array_foreach(rows, j, row) {
      const double d = num(row, "rms_change_um");
      if (isfinite(d)) {
        lo = fmin(lo, d);
        hi = fmax(hi, d);
        if (!biggest || fabs(d) > fabs(num(biggest, "rms_change_um")))
          biggest = row;
      }
      if (strcmp(str(row, "state_a"), str(row, "state_b"))) {
        if (!changed)
          first_changed = row;
        ++changed;
      }
    }
    char a[32], b[32];
    snprintf(a, sizeof a, "%+.3g", lo);
    snprintf(b, sizeof b, "%+.3g", hi);
    if (isfinite(lo) && strcmp(a, b) == 0) {
      put(&l, "RMS (about the mean) changes by %s µm", a);
    } else if (biggest) {
      put(&l, "RMS (about the mean) changes by %s to %s µm per band, most (%+.3g µm) at ", a, b,
          num(biggest, "rms_change_um"));
      put_range(&l, num(biggest, "from"), num(biggest, "to"), unit);
      put(&l, "%s%s", unit[0] ? " " : "", unit);
    }
    if (changed) {
      put(&l, "; the state differs in %zu of %zu bands, first at ", changed, json_array_size(rows));
      put_range(&l, num(first_changed, "from"), num(first_changed, "to"), unit);
      put(&l, "%s%s (%s → %s)", unit[0] ? " " : "", unit, str(first_changed, "state_a"),
          str(first_changed, "state_b"));
    } else if (json_array_size(rows)) {
      put(&l, "; the same state %s", json_array_size(rows) == 1 ? "throughout" : "in every band");
    }
  }
  put(&l, ".");
  json_array_append_new(out, json_string(l.text));
}

/* Critical speeds inside the operating range or within their margin, by rule: the design reviewer's
 * first question. Then how far the diagram looked. */
static void critical_speed_findings(const json_t *summary, json_t *out) {
  const json_t *campbell = json_object_get(json_object_get(summary, "modal"), "campbell");
  const json_t *crit = json_object_get(campbell, "critical");
  const double n_min = num(campbell, "range_from_rpm"), n_max = num(campbell, "range_to_rpm");
  size_t i;
  const json_t *c;
  size_t inside = 0, margin = 0;
  json_array_foreach(crit, i, c) {
    inside += !strcmp(str(c, "status"), "inside");
    margin += !strcmp(str(c, "status"), "within margin");
  }
  if (inside) {
    /* Most strained by the mesh first: those are the ones its forcing drives hardest. */
    const json_t *order[64];
    size_t n_order = 0;
    json_array_foreach(crit, i, c) {
      if (strcmp(str(c, "status"), "inside"))
        continue;
      const double e = num(c, "mesh_energy_percent");
      size_t at = n_order < 64 ? n_order++ : 64;
      if (at == 64) {
        if (!(e > num(order[63], "mesh_energy_percent")))
          continue;
        at = 63;
      }
      order[at] = c;
      while (at > 0 && num(order[at], "mesh_energy_percent") > num(order[at - 1], "mesh_energy_percent")) {
        const json_t *t = order[at - 1];
        order[at - 1] = order[at];
        order[at] = t;
        --at;
      }
    }
    line_t l = {.len = 0};
    put(&l, "%zu critical speed%s inside the operating range %.0f–%.0f rpm", inside,
        inside == 1 ? " lies" : "s lie", n_min, n_max);
    const bool energies = isfinite(num(order[0], "mesh_energy_percent"));
    put(&l, energies && inside > 1 ? ", the modes the mesh strains most first: " : ": ");
    const size_t listed = n_order < 2 * MAX_RANGES_LISTED ? n_order : 2 * MAX_RANGES_LISTED;
    for (size_t j = 0; j < listed; ++j) {
      put(&l, "%s%.0f rpm (mode %.0f, %.0f Hz, %s", j ? ", " : "", num(order[j], "speed_rpm"),
          num(order[j], "mode"), num(order[j], "f_hz"), str(order[j], "excitation"));
      if (isfinite(num(order[j], "mesh_energy_percent")))
        put(&l, ", %.2g %% mesh energy", num(order[j], "mesh_energy_percent"));
      put(&l, ")");
    }
    if (inside > listed)
      put(&l, " and %zu more", inside - listed);
    put(&l, ".");
    json_array_append_new(out, json_string(l.text));
  }
  size_t told = 0;
  json_array_foreach(crit, i, c) {
    if (strcmp(str(c, "status"), "within margin"))
      continue;
    if (told++ == MAX_RANGES_LISTED) {
      char more[160];
      const size_t rest = margin - MAX_RANGES_LISTED;
      snprintf(more, sizeof more, "%zu more critical speed%s within %s separation margin (see the table).",
               rest, rest == 1 ? " lies" : "s lie", rest == 1 ? "its" : "their");
      json_array_append_new(out, json_string(more));
      break;
    }
    char line[600];
    if (!strcmp(str(c, "rule"), "API 684"))
      snprintf(line, sizeof line,
               "Critical speed %.0f rpm (mode %.0f, %.1f Hz, %s) is %.1f %% from the operating range; API "
               "684 asks "
               "for %.1f %% (AF %.3g).",
               num(c, "speed_rpm"), num(c, "mode"), num(c, "f_hz"), str(c, "excitation"),
               num(c, "margin_percent"), num(c, "required_percent"), num(c, "amplification"));
    else
      snprintf(
          line, sizeof line,
          "Critical speed %.0f rpm (mode %.0f, %.1f Hz, %s) is %.1f %% from the operating range, inside its "
          "%.0f %% separation margin.",
          num(c, "speed_rpm"), num(c, "mode"), num(c, "f_hz"), str(c, "excitation"), num(c, "margin_percent"),
          num(c, "required_percent"));
    json_array_append_new(out, json_string(line));
  }
  if (json_is_object(campbell) && str(campbell, "coverage")[0]) {
    char line[1100];
    snprintf(line, sizeof line, "Campbell diagram: %s", str(campbell, "coverage"));
    json_array_append_new(out, json_string(line));
  }
}

static void criteria_findings(const json_t *summary, json_t *out) {
  const json_t *verdict = json_object_get(summary, "verdict");
  const double n = num(verdict, "criteria"), failed = num(verdict, "failed");
  if (!(n > 0))
    return;
  const size_t cases = json_array_size(json_object_get(verdict, "cases"));
  line_t l = {.len = 0};
  put(&l, "%.0f of %.0f criteria passed", n - failed, n);
  if (cases > 1)
    put(&l, " over %zu cases (the base and %zu variant%s)", cases, cases - 1, cases == 2 ? "" : "s");
  put(&l, ".");
  if (failed > 0) {
    put(&l, " Failed:");
    size_t listed = 0, k;
    const json_t *c;
    const json_t *lists[1 + 64];
    size_t n_lists = 0;
    lists[n_lists++] = json_object_get(summary, "criteria");
    const json_t *v;
    json_array_foreach(json_object_get(summary, "variants"), k, v) {
      if (n_lists < sizeof lists / sizeof lists[0])
        lists[n_lists++] = json_object_get(v, "criteria");
    }
    for (size_t li = 0; li < n_lists; ++li)
      json_array_foreach(lists[li], k, c) {
        if (json_is_true(json_object_get(c, "passed")))
          continue;
        put(&l, "%s %s%s%s (%s; limit %s)", listed++ ? ";" : "", li ? str(c, "case") : "", li ? ": " : "",
            str(c, "name"), str(c, "value"), str(c, "limit"));
      }
    put(&l, ".");
  }
  json_array_append_new(out, json_string(l.text));
}

/* The unbalance response in one sentence: where it is largest, and the sharpest determined peak. */
static void response_findings(const json_t *summary, json_t *out) {
  const json_t *r = json_object_get(summary, "response");
  if (!json_is_object(r))
    return;
  line_t l = {.len = 0};
  const json_t *best = NULL, *p;
  size_t i;
  json_array_foreach(json_object_get(r, "probes"), i, p) {
    if (!best || num(p, "max_shown") > num(best, "max_shown"))
      best = p;
  }
  if (!best)
    return;
  put(&l, "Unbalance response (linear, %.0f–%.0f rpm): largest %.3g %s 0-peak at %s, %.0f rpm",
      num(r, "from_rpm"), num(r, "to_rpm"), num(best, "max_shown"),
      !strcmp(str(best, "shown_unit"), "um") ? "µm" : str(best, "shown_unit"), str(best, "name"),
      num(best, "max_speed_rpm"));
  const json_t *sharp = NULL;
  json_array_foreach(json_object_get(r, "peaks"), i, p) {
    if (json_is_true(json_object_get(p, "determined")) && (!sharp || num(p, "af") > num(sharp, "af")))
      sharp = p;
  }
  if (sharp)
    put(&l, "; its sharpest peak at %.0f rpm has AF %.3g (%s, %s unbalance)", num(sharp, "speed_rpm"),
        num(sharp, "af"), str(sharp, "probe"), str(sharp, "shaft"));
  else
    put(&l, "; no peak with a determined AF in the range");
  if (json_is_string(json_object_get(r, "unbalance_text")))
    put(&l, "; unbalance: %s", str(r, "unbalance_text"));
  put(&l, ". Backlash and bearing clearance are not in this model.");
  json_array_append_new(out, json_string(l.text));
}

/* "State map te (driver speed x KEY, 65 points): 64 period-1, 1 chaotic; the first chaotic point at
 * KEY = 10 um, 8000 rpm; the teeth separate at 51 points." The lowest row first: the value of the second
 * key where the motion stops being periodic is what a reviewer looks for. */
static void map_findings(const json_t *m, json_t *out) {
  line_t l = {.len = 0};
  const char *unit = str(m, "unit_shown");
  put(&l, "State map %s (driver speed × %s, %.0f points): ", str(m, "name"), str(m, "param"),
      num(m, "points"));
  size_t i;
  const json_t *c;
  json_array_foreach(json_object_get(m, "counts"), i, c) {
    put(&l, "%s%.0f %s", i ? ", " : "", num(c, "points"), str(c, "state"));
  }
  static const char *const kinds[2] = {"chaotic", "quasi-periodic"};
  const json_t *speeds = json_object_get(m, "speeds_rpm");
  for (int k = 0; k < 2; ++k) {
    const json_t *row;
    bool found = false;
    json_array_foreach(json_object_get(m, "grid"), i, row) {
      size_t j;
      const json_t *st;
      json_array_foreach(json_object_get(row, "states"), j, st) {
        if (strcmp(json_string_value(st) ? json_string_value(st) : "", kinds[k]))
          continue;
        put(&l, "; the first %s point at %s = %.4g%s%s, %.0f rpm", kinds[k], str(m, "param"),
            num(row, "value"), unit[0] ? " " : "", unit, json_number_value(json_array_get(speeds, j)));
        found = true;
        break;
      }
      if (found)
        break;
    }
  }
  const double apart = num(m, "separating_points");
  if (apart > 0)
    put(&l, "; the teeth separate at %.0f points", apart);
  put(&l, ".");
  json_array_append_new(out, json_string(l.text));
}

json_t *gr__report_findings(const json_t *summary) {
  json_t *out = json_array();
  size_t i;
  const json_t *o;
  critical_speed_findings(summary, out);
  /* A verdict without a Campbell diagram has not looked at resonances: say so before a PASS is read
   * as "no critical speed in range". */
  const json_t *campbell = json_object_get(json_object_get(summary, "modal"), "campbell");
  if (!json_is_object(campbell) && json_object_get(summary, "criteria"))
    json_array_append_new(
        out, json_string("No Campbell diagram in this study: its criteria judge no critical speed, "
                         "so its verdict says nothing about resonances in the operating range."));
  response_findings(summary, out);
  json_array_foreach(json_object_get(summary, "sweeps"), i, o) {
    sweep_findings(o, out);
  }
  json_array_foreach(json_object_get(summary, "maps"), i, o) {
    map_findings(o, out);
  }
  json_array_foreach(json_object_get(summary, "variants"), i, o) {
    variant_findings(o, out);
  }
  criteria_findings(summary, out);
  return out;
}
