#include "cli.h"
#include "gearrotor/sweep.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char gr_cli_sweep_help[] =
    "Usage: gearrotor sweep FILE --param speed --from RPM --to RPM --step RPM [--direction up|down|both]\n"
    "                       [--probe NAME] [--revs N] [--transient-revs N] [--solver NAME] [--dt S]\n"
    "                       [--chunk N] [--out DIR] [--json]\n"
    "\n"
    "Speed sweep of the nonlinear time response: the data of a bifurcation diagram. Each point starts\n"
    "from the previous point's final state (continuation), integrates the transient revolutions and\n"
    "records the probe at the stroboscopic instants (one per least common period of the forcing: one\n"
    "driver revolution, or z2/gcd(z1, z2) when the driven gear carries unbalance) and its mean, RMS and\n"
    "peak-to-peak over the recorded revolutions. Points run in fixed chunks (--chunk, default 8) that\n"
    "each start from the static equilibrium, so the numbers do not depend on how the sweep is scheduled.\n"
    "A point whose integration fails is reported with its speed and time and marked failed; the sweep\n"
    "goes on and the exit status is 3.\n"
    "\n"
    "Options:\n"
    "  --param speed           the swept parameter (the driver speed; other study keys are not sweepable "
    "yet)\n"
    "  --from, --to, --step    range and step, rpm\n"
    "  --direction D           up (default), down, or both (up then down)\n"
    "  --probe NAME            probe to record (default mesh.dte); see 'gearrotor simulate --help'\n"
    "  --revs N, --transient-revs N   per point (default: the study's simulate section), rounded up to\n"
    "                          whole forcing periods\n"
    "  --solver NAME, --dt S   integrator and its fixed step (default: the study's solver section)\n"
    "  --out DIR               write DIR/points.csv (one row per point) and DIR/strobe.csv (the\n"
    "                          stroboscopic samples: the bifurcation diagram); DIR appears complete or\n"
    "                          not at all\n"
    "  --json                  print the points as JSON\n"
    "\n"
    "Example: gearrotor sweep examples/seed-baseline.yaml --param speed --from 2000 --to 8000 --step 100 \\\n"
    "           --revs 20 --transient-revs 100 --out sweep-baseline\n";

typedef struct {
  const char *file, *out, *param, *probe;
  double from, to, step, revs, transient, dt;
  bool have_from, have_to, have_step, have_revs, have_transient, have_dt, have_solver, json;
  int direction; /* 0 up, 1 down, 2 both */
  long chunk;
  gr_solver_kind solver;
} sweep_args_t;

static bool number(const char *opt, const char *val, double *out, bool positive) {
  char *end = NULL;
  errno = 0;
  double v = strtod(val, &end);
  if (end == val || *end || errno || !isfinite(v) || v < 0 || (positive && v == 0)) {
    fprintf(stderr, "gearrotor sweep: error: %s: '%s': expected a number %s\n", opt, val,
            positive ? "> 0" : ">= 0");
    return false;
  }
  *out = v;
  return true;
}

static int parse(int argc, char **argv, sweep_args_t *a) {
  memset(a, 0, sizeof *a);
  a->chunk = 8;
  for (int i = 1; i < argc; ++i) {
    const char *arg = argv[i];
    if (gr_cli_is_help(arg)) {
      fputs(gr_cli_sweep_help, stdout);
      return -1;
    }
    if (!strcmp(arg, "--json")) {
      a->json = true;
      continue;
    }
    if (arg[0] == '-' && arg[1]) {
      if (i + 1 >= argc)
        return gr_cli_usage_error("sweep", "%s needs a value", arg);
      const char *val = argv[++i];
      bool ok = true;
      if (!strcmp(arg, "--param"))
        a->param = val;
      else if (!strcmp(arg, "--from"))
        ok = a->have_from = gr_cli_parse_speed(arg, val, &a->from);
      else if (!strcmp(arg, "--to"))
        ok = a->have_to = gr_cli_parse_speed(arg, val, &a->to);
      else if (!strcmp(arg, "--step"))
        ok = a->have_step = gr_cli_parse_speed(arg, val, &a->step);
      else if (!strcmp(arg, "--revs"))
        ok = a->have_revs = number(arg, val, &a->revs, true);
      else if (!strcmp(arg, "--transient-revs"))
        ok = a->have_transient = number(arg, val, &a->transient, false);
      else if (!strcmp(arg, "--dt"))
        ok = a->have_dt = number(arg, val, &a->dt, true);
      else if (!strcmp(arg, "--chunk"))
        ok = gr_cli_parse_count(arg, val, 1, 100000, &a->chunk);
      else if (!strcmp(arg, "--probe"))
        a->probe = val;
      else if (!strcmp(arg, "--out"))
        a->out = val;
      else if (!strcmp(arg, "--solver")) {
        if (!(a->have_solver = gr_solver_parse(val, &a->solver)))
          return gr_cli_usage_error(
              "sweep", "--solver: '%s': expected rk4, arkode-erk, arkode-imex, cvode-bdf or newmark", val);
      } else if (!strcmp(arg, "--direction")) {
        if (!strcmp(val, "up"))
          a->direction = 0;
        else if (!strcmp(val, "down"))
          a->direction = 1;
        else if (!strcmp(val, "both"))
          a->direction = 2;
        else
          return gr_cli_usage_error("sweep", "--direction: '%s': expected up, down or both", val);
      } else
        return gr_cli_usage_error("sweep", "unknown option '%s'", arg);
      if (!ok)
        return GR_EXIT_USAGE;
    } else if (!a->file) {
      a->file = arg;
    } else {
      return gr_cli_usage_error("sweep", "more than one study file");
    }
  }
  if (!a->file)
    return gr_cli_usage_error("sweep", "expected a study file");
  if (!a->param || strcmp(a->param, "speed") != 0)
    return gr_cli_usage_error("sweep", "--param: '%s': only 'speed' can be swept so far",
                              a->param ? a->param : "");
  if (!a->have_from || !a->have_to || !a->have_step)
    return gr_cli_usage_error("sweep", "--from, --to and --step are required");
  if (!(a->from > 0) || !(a->to >= a->from) || !(a->step > 0))
    return gr_cli_usage_error("sweep", "need 0 < --from <= --to and --step > 0");
  return 0;
}

static int progress(void *user, size_t done, size_t total, const gr_sweep_point_t *pt) {
  (void)user;
  fprintf(stderr, "sweep: %zu/%zu  %.1f rpm  %s  %s%s  rms %.4g  (%.1f s)\n", done, total,
          pt->speed * GR_RPM_PER_RAD_S, pt->status == GR_OK ? "ok" : "FAILED", gr_state_label_name(pt->label),
          "", pt->rms, pt->wall_seconds);
  return 0;
}

static const char *direction_name(size_t n_sweeps, size_t s, int direction) {
  if (n_sweeps == 2)
    return s == 0 ? "up" : "down";
  return direction == 1 ? "down" : "up";
}

static int write_outputs(const char *dir, const gr_sweep_t *sw, size_t n_sweeps, int direction) {
  char tmp[GR_PATH_MAX + 16], path[GR_PATH_MAX + 32];
  snprintf(tmp, sizeof tmp, "%s.tmp-%ld", dir, (long)getpid());
  if (mkdir(tmp, 0777) != 0) {
    fprintf(stderr, "gearrotor sweep: error: %s: cannot create (%s)\n", tmp, strerror(errno));
    return 4;
  }
  snprintf(path, sizeof path, "%s/points.csv", tmp);
  FILE *f = fopen(path, "w");
  snprintf(path, sizeof path, "%s/strobe.csv", tmp);
  FILE *g = f ? fopen(path, "w") : NULL;
  int rc = (f && g) ? 0 : 4;
  if (rc == 0) {
    fprintf(f,
            "direction,speed_rpm,status,label,period,mean [%s],rms [%s],peak_to_peak "
            "[%s],strobe_samples,message\n",
            sw[0].unit, sw[0].unit, sw[0].unit);
    fprintf(g, "direction,speed_rpm,index,%s [%s]\n", sw[0].probe, sw[0].unit);
    for (size_t s = 0; s < n_sweeps; ++s)
      for (size_t k = 0; k < sw[s].n_points; ++k) {
        const gr_sweep_point_t *p = &sw[s].points[k];
        const char *dirname = direction_name(n_sweeps, s, direction);
        if (p->status == GR_OK)
          fprintf(f, "%s,%.6f,ok,%s,%zu,%.9g,%.9g,%.9g,%zu,\n", dirname, p->speed * GR_RPM_PER_RAD_S,
                  gr_state_label_name(p->label), p->period, p->mean, p->rms, p->peak_to_peak, p->n_strobe);
        else {
          char msg[512];
          snprintf(msg, sizeof msg, "%s", p->message);
          for (char *c = msg; *c; ++c)
            if (*c == '"' || *c == '\n' || *c == ',')
              *c = ' ';
          fprintf(f, "%s,%.6f,failed,,,,,,0,\"%s\"\n", dirname, p->speed * GR_RPM_PER_RAD_S, msg);
        }
        for (size_t i = 0; i < p->n_strobe; ++i)
          fprintf(g, "%s,%.6f,%zu,%.9g\n", dirname, p->speed * GR_RPM_PER_RAD_S, i, p->strobe[i]);
      }
  }
  if (f && fclose(f) != 0)
    rc = 4;
  if (g && fclose(g) != 0)
    rc = 4;
  if (rc == 0) {
    /* Replace an older result only now that the new one is complete. */
    char old[GR_PATH_MAX + 16];
    snprintf(old, sizeof old, "%s.old-%ld", dir, (long)getpid());
    const bool had = rename(dir, old) == 0;
    if (rename(tmp, dir) != 0) {
      rc = 4;
      if (had)
        rename(old, dir);
    } else if (had) {
      snprintf(path, sizeof path, "%s/points.csv", old);
      remove(path);
      snprintf(path, sizeof path, "%s/strobe.csv", old);
      remove(path);
      rmdir(old);
    }
  }
  if (rc != 0) {
    fprintf(stderr, "gearrotor sweep: error: %s: cannot write the results (%s)\n", dir, strerror(errno));
    snprintf(path, sizeof path, "%s/points.csv", tmp);
    remove(path);
    snprintf(path, sizeof path, "%s/strobe.csv", tmp);
    remove(path);
    rmdir(tmp);
  }
  return rc;
}

int gr_cli_sweep(int argc, char **argv) {
  sweep_args_t a;
  int rc = parse(argc, argv, &a);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  gr_system_t sys;
  gr_model_t model;
  rc = gr_cli_load(a.file, &sys, &model, true);
  if (rc != 0)
    return rc;
  gr_sweep_request_t req = gr_sweep_request_default(&sys, a.from, a.to, a.step);
  if (a.probe)
    snprintf(req.probe, sizeof req.probe, "%s", a.probe);
  if (a.have_revs)
    req.revs = a.revs;
  if (a.have_transient)
    req.transient_revs = a.transient;
  if (a.have_solver)
    req.solver = gr_solver_options_default(a.solver);
  if (a.have_dt)
    req.solver.step = a.dt;
  req.chunk_size = (size_t)a.chunk;
  gr_sweep_t sw[2] = {{0}};
  size_t n_sweeps = a.direction == 2 ? 2 : 1;
  gr_error_t err;
  gr_error_init(&err);
  size_t failed = 0;
  for (size_t s = 0; s < n_sweeps && rc == 0; ++s) {
    req.direction = (a.direction == 1 || s == 1) ? GR_SWEEP_DOWN : GR_SWEEP_UP;
    gr_status st = gr_sweep_run(&sys, &model, &req, a.json ? NULL : progress, NULL, &sw[s], &err);
    if (st != GR_OK) {
      gr_cli_report(&err);
      rc = gr_status_exit_code(st);
    }
    for (size_t k = 0; k < sw[s].n_points; ++k)
      failed += sw[s].points[k].status != GR_OK;
  }
  if (rc == 0 && a.out)
    rc = write_outputs(a.out, sw, n_sweeps, a.direction);
  if (rc == 0 && a.json) {
    json_t *root = json_object(), *pts = json_array();
    json_object_set_new(root, "study", json_string(sys.name));
    json_object_set_new(root, "probe", json_string(sw[0].probe));
    json_object_set_new(root, "strobe_period_revs", json_real(sw[0].strobe_period_revs));
    for (size_t s = 0; s < n_sweeps; ++s)
      for (size_t k = 0; k < sw[s].n_points; ++k) {
        const gr_sweep_point_t *p = &sw[s].points[k];
        json_t *o = json_object(), *st = json_array();
        json_object_set_new(o, "direction", json_string(direction_name(n_sweeps, s, a.direction)));
        json_object_set_new(o, "speed_rpm", json_real(p->speed * GR_RPM_PER_RAD_S));
        json_object_set_new(o, "status", json_string(p->status == GR_OK ? "ok" : "failed"));
        if (p->status == GR_OK) {
          json_object_set_new(o, "mean", json_real(p->mean));
          json_object_set_new(o, "rms", json_real(p->rms));
          json_object_set_new(o, "peak_to_peak", json_real(p->peak_to_peak));
          json_object_set_new(o, "label", json_string(gr_state_label_name(p->label)));
          json_object_set_new(o, "period", json_integer((json_int_t)p->period));
          json_object_set_new(o, "evidence", json_string(p->evidence));
          for (size_t i = 0; i < p->n_strobe; ++i)
            json_array_append_new(st, json_real(p->strobe[i]));
        } else {
          json_object_set_new(o, "message", json_string(p->message));
        }
        json_object_set_new(o, "strobe", st);
        json_array_append_new(pts, o);
      }
    json_object_set_new(root, "points", pts);
    json_dumpf(root, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
    json_decref(root);
  }
  if (rc == 0 && failed) {
    fprintf(stderr, "gearrotor sweep: %zu point(s) failed; see the message column\n", failed);
    rc = 3;
  }
  gr_sweep_free(&sw[0]);
  gr_sweep_free(&sw[1]);
  gr_model_free(&model);
  gr_system_free(&sys);
  return rc;
}
