/* The option table of the command line and the parser and help printer made from it (options.h). */
#include "options.h"

#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SOLVERS "rk4 | arkode-erk | arkode-imex | cvode-bdf | newmark"

/* Every option, once. Help texts are one paragraph each; the printer wraps them. */
static const gr_cli_option_t table[] = {
    {GR_OPT_SET, "--set", NULL, 0, GR_ARG_SET, "KEY=VALUE",
     "change a study value (repeatable), e.g. gears.pinion.eccentricity=20um or "
     "shafts.driver.element_length=100mm; a YAML flow value ({...} or [...]) replaces a whole mapping or "
     "list",
     NULL, 0, 0, false},
    {GR_OPT_JSON, "--json", NULL, 0, GR_ARG_FLAG, NULL, "print the results as JSON on stdout", NULL, 0, 0,
     false},
    {GR_OPT_QUIET, "--quiet", NULL, 0, GR_ARG_FLAG, NULL, "no progress lines on stderr", NULL, 0, 0, false},
    {GR_OPT_JOBS, "--jobs", NULL, 0, GR_ARG_COUNT, "N",
     "threads over the sweeps' chunks; under mpirun the cores are shared among the ranks of a machine; the "
     "results do not change",
     "the cores", 1, 256, false},

    {GR_OPT_SPEED, "--speed", NULL, 0, GR_ARG_SPEED, "RPM",
     "driver speed; bare numbers are rpm, units allowed: '314 rad/s'", "the study's operating speed", 0, 0,
     false},
    {GR_OPT_SOLVER, "--solver", NULL, 0, GR_ARG_TEXT, "NAME", "the integrator: " SOLVERS,
     "the study's solver section", 0, 0, false},
    {GR_OPT_DT, "--dt", "--step", 0, GR_ARG_NUMBER, "S",
     "fixed time step of rk4 and newmark, seconds (e.g. 2e-6); rk4 is explicit: a step beyond the model's "
     "stability limit is refused with the limit stated",
     "the study's solver section", 0, 0, true},
    {GR_OPT_RK4_DT, "--dt", "--step", 0, GR_ARG_NUMBER, "S",
     "RK4 time step, seconds; it must be below the explicit stability limit, which the error message gives "
     "(coarse meshes allow larger steps)",
     "5e-6", 0, 0, true},
    {GR_OPT_REVS, "--revs", NULL, 0, GR_ARG_NUMBER, "N", "recorded driver revolutions",
     "the study's simulate section", 0, 0, true},
    {GR_OPT_TRANSIENT_REVS, "--transient-revs", NULL, 0, GR_ARG_NUMBER, "N",
     "driver revolutions integrated and discarded first", "the study's simulate section", 0, 0, false},
    {GR_OPT_PROBE, "--probe", NULL, 0, GR_ARG_TEXT, "NAME",
     "the probe recorded (the probes are listed in 'gearrotor simulate --help')", "mesh.dte", 0, 0, false},

    {GR_OPT_PARAM, "--param", NULL, 0, GR_ARG_TEXT, "KEY",
     "'speed', or a numeric study key as a dot path (list items by name or index): meshes.mesh.backlash, "
     "shafts.driver.segments.0.length, ...; several keys separated by commas take the same value",
     NULL, 0, 0, false},
    {GR_OPT_FROM, "--from", NULL, 0, GR_ARG_TEXT, "A",
     "start of the range: a value with a unit ('20 um', '15 deg'); a bare number takes the unit the study "
     "writes for KEY (rpm for speed), SI if it writes none",
     NULL, 0, 0, false},
    {GR_OPT_TO, "--to", NULL, 0, GR_ARG_TEXT, "B", "end of the range, as --from", NULL, 0, 0, false},
    {GR_OPT_SWEEP_STEP, "--step", NULL, 0, GR_ARG_TEXT, "S", "step of the range, as --from", NULL, 0, 0,
     false},
    {GR_OPT_CONTINUE_STEP, "--step", NULL, 0, GR_ARG_TEXT, "S",
     "first continuation step, in KEY's unit; the step grows after easy Newton corrections and halves "
     "after hard or failed ones",
     "(B - A) / 50", 0, 0, false},
    {GR_OPT_SPEED_FROM, "--from", NULL, 0, GR_ARG_SPEED, "RPM",
     "lowest driver speed of the range (bare numbers are rpm; '300 rad/s' also works)", NULL, 0, 0, false},
    {GR_OPT_SPEED_TO, "--to", NULL, 0, GR_ARG_SPEED, "RPM", "highest driver speed of the range, as --from",
     NULL, 0, 0, false},
    {GR_OPT_SPEED_STEP, "--step", NULL, 0, GR_ARG_SPEED, "RPM", "speed step", "100 speeds over the range", 0,
     0, false},

    {GR_OPT_RUN_OUT, "--out", NULL, 'o', GR_ARG_PATH, "OUTDIR", "write the report folder under OUTDIR", NULL,
     0, 0, false},
    {GR_OPT_JUNIT, "--junit", NULL, 0, GR_ARG_PATH, "FILE",
     "also write the criteria as JUnit XML test cases (for CI systems)", NULL, 0, 0, false},
    {GR_OPT_RESUME, "--resume", NULL, 0, GR_ARG_FLAG, NULL,
     "reuse the chunks journalled by an interrupted run of the same study (and output)", NULL, 0, 0, false},

    {GR_OPT_MODES_COUNT, "--count", NULL, 0, GR_ARG_COUNT, "N",
     "number of flexible modes to list (rigid-body modes come on top)", "12", 1, 100000, false},
    {GR_OPT_SHAPES, "--shapes", NULL, 0, GR_ARG_PATH, "F",
     "write the listed modes' shapes to CSV: one row per DOF, named by the DOF map "
     "(shaft@position:direction, "
     "SI units), real and imaginary part of each mode",
     NULL, 0, 0, false},

    {GR_OPT_CAMPBELL_COUNT, "--count", NULL, 0, GR_ARG_COUNT, "N",
     "track at least this many lowest flexible modes", "10", 1, 1000, false},
    {GR_OPT_CAMPBELL_CSV, "--csv", NULL, 0, GR_ARG_PATH, "OUT.csv",
     "write speed and every track's frequency, damping and whirl", NULL, 0, 0, false},
    {GR_OPT_CAMPBELL_FIG, "--fig", NULL, 0, GR_ARG_PATH, "BASE",
     "draw the diagram to BASE.png and BASE.svg: tracks (forward solid, backward dashed), the excitation "
     "lines, the operating range and the critical speeds marked by where they lie against it",
     NULL, 0, 0, false},

    {GR_OPT_SAMPLES_PER_REV, "--samples-per-rev", NULL, 0, GR_ARG_COUNT, "N",
     "output samples per driver revolution", "the study's simulate section", 1, 100000, false},
    {GR_OPT_LINEAR, "--linear", NULL, 0, GR_ARG_FLAG, NULL,
     "switch every nonlinearity off (linear mesh and bearings, constant k0)", NULL, 0, 0, false},
    {GR_OPT_SIMULATE_OUT, "--out", NULL, 0, GR_ARG_PATH, "FILE.csv",
     "write time and every probe (the header names each probe with its unit)", NULL, 0, 0, false},
    {GR_OPT_SIMULATE_FIG, "--fig", NULL, 0, GR_ARG_PATH, "DIR",
     "draw the snapshot figures of --probe into DIR (PNG and SVG): time history, spectrum with named peaks, "
     "phase portrait, Poincare map, first gear's orbit; samples per revolution are raised to >= 32 per mesh "
     "cycle for them",
     NULL, 0, 0, false},

    {GR_OPT_DIRECTION, "--direction", NULL, 0, GR_ARG_TEXT, "D", "up, down, or both (up then down)", "up", 0,
     0, false},
    {GR_OPT_VERSUS, "--versus", NULL, 0, GR_ARG_PATH, "FILE2",
     "run the same sweep on a second study and compare the two (the paper's Tables 4 and 5); FILE2 defaults "
     "to FILE when only --versus-set is given",
     NULL, 0, 0, false},
    {GR_OPT_VERSUS_SET, "--versus-set", NULL, 0, GR_ARG_SET, "KEY=VALUE",
     "change a value of the second study (repeatable)", NULL, 0, 0, false},
    {GR_OPT_SECTION, "--section", NULL, 0, GR_ARG_TEXT, "KIND", "auto, strobe or maxima", "auto", 0, 0,
     false},
    {GR_OPT_SECTION_REVS, "--section-revs", NULL, 0, GR_ARG_NUMBER, "N",
     "stroboscopic samples every N driver revolutions", "the least common period of the forcing", 0, 0, true},
    {GR_OPT_LYAPUNOV, "--lyapunov", NULL, 0, GR_ARG_NUMBER, "REVS",
     "also compute lambda1 per point by the tangent method over REVS driver revolutions (RK4; about 10x the "
     "cost of a plain run of that length)",
     NULL, 0, 0, true},
    {GR_OPT_LYAPUNOV_STEP, "--lyapunov-step", NULL, 0, GR_ARG_NUMBER, "S",
     "RK4 step of the tangent run, seconds (below the stability limit)", "5e-6", 0, 0, true},
    {GR_OPT_CHUNK, "--chunk", NULL, 0, GR_ARG_COUNT, "N",
     "points per chunk: each chunk starts from the static equilibrium and its points continue from one "
     "another",
     "8", 1, 100000, false},
    {GR_OPT_METHOD, "--method", NULL, 0, GR_ARG_TEXT, "M",
     "auto: a periodic orbit found by shooting that attracts within the transient stands for the point; "
     "simulate: every transient integrated",
     "auto", 0, 0, false},
    {GR_OPT_SWEEP_OUT, "--out", NULL, 'o', GR_ARG_PATH, "DIR",
     "write DIR/points.csv, strobe.csv (the bifurcation diagram), waterfall.csv, bands.csv and bands.md; "
     "with --versus also the -b files and compare.csv, compare.md (docs/sweeps.md). DIR appears complete or "
     "not at all",
     NULL, 0, 0, false},

    {GR_OPT_PERIODS, "--periods", NULL, 0, GR_ARG_COUNT, "N", "orbit of N forcing periods", "1", 1, 64,
     false},
    {GR_OPT_MAX_STEP, "--max-step", NULL, 0, GR_ARG_TEXT, "S", "largest continuation step", "8 x --step", 0,
     0, false},
    {GR_OPT_MAX_POINTS, "--max-points", NULL, 0, GR_ARG_COUNT, "N", "points per branch", "200", 2, 100000,
     false},
    {GR_OPT_TOL, "--tol", NULL, 0, GR_ARG_NUMBER, "X", "Newton tolerance on the scaled residual", "1e-9", 0,
     0, true},
    {GR_OPT_NO_SWITCH, "--no-switch", NULL, 0, GR_ARG_FLAG, NULL, "do not follow period-doubled branches",
     NULL, 0, 0, false},

    {GR_OPT_COLUMN, "--column", NULL, 0, GR_ARG_TEXT, "NAME",
     "the column to analyse; \"pinion.x\" also matches a header \"pinion.x [m]\"", NULL, 0, 0, false},
    {GR_OPT_RATE, "--rate", NULL, 0, GR_ARG_NUMBER, "HZ",
     "sampling rate (takes precedence over the time column)",
     "from a uniform time column named time, time [s] or t", 0, 0, true},
    {GR_OPT_PERIOD, "--period", NULL, 0, GR_ARG_NUMBER, "S",
     "forcing period in seconds (e.g. one mesh or shaft period). The classifier and the 0-1 test get one "
     "sample per period, at t = k S (cubic interpolation between samples when S is not a multiple of 1/rate; "
     "the output says so), the spectrum covers the largest whole number of periods and its peaks are named "
     "against f_0 = 1/S (\"f_0\", \"2 f_0\", \"0.5 f_0\", ...)",
     "the period of the dominant spectral peak", 0, 0, true},
    {GR_OPT_SECTION_SAMPLES, "--section-samples", NULL, 0, GR_ARG_FLAG, NULL,
     "the samples are already a section: one per forcing period (a Poincare or stroboscopic set, a map). "
     "They are analysed as they are, each a step of the map (rather than --period equal to the sample "
     "interval); without a time column or --rate, the rate is 1 (one period per sample)",
     NULL, 0, 0, false},

    {GR_OPT_LYAP_COUNT, "--count", NULL, 0, GR_ARG_COUNT, "K", "exponents wanted", "1", 1, 100000, false},
    {GR_OPT_ALL, "--all", NULL, 0, GR_ARG_FLAG, NULL,
     "the full spectrum (2 x DOF exponents) and the sum-rule check; the stiff modes need short "
     "renormalisation intervals: --tau-revs defaults to 0.001",
     NULL, 0, 0, false},
    {GR_OPT_LYAP_REVS, "--revs", NULL, 0, GR_ARG_NUMBER, "N", "averaging revolutions", "20", 0, 1e6, true},
    {GR_OPT_SETTLE_REVS, "--settle-revs", NULL, 0, GR_ARG_NUMBER, "N",
     "leave the first N averaging revolutions out of the reported exponents (the tangent vectors' own "
     "transient). Finite-time estimates approach the limit as 1/T: lightly damped rotors need hundreds of "
     "revs",
     "0", 0, 1e6, false},
    {GR_OPT_TAU_REVS, "--tau-revs", NULL, 0, GR_ARG_NUMBER, "N", "revolutions between renormalisations", "1",
     0, 1e6, true},
    {GR_OPT_TWO_TRAJECTORY, "--two-trajectory", NULL, 0, GR_ARG_FLAG, NULL,
     "lambda1 by the two-trajectory (Benettin) method instead, as a cross-check", NULL, 0, 0, false},

    {GR_OPT_MODE, "--mode", NULL, 0, GR_ARG_COUNT, "N",
     "flexible mode N as 'gearrotor modes' numbers it at the study's operating speed (1 = the lowest "
     "flexible mode; rigid-body modes, R1 ..., are not drawn), as the report, the Campbell diagram and the "
     "criteria number it. The frame at phase phi shows Re(shape e^(i phi)); the animation runs one period, "
     "phi = 2 pi k / frames",
     NULL, 1, 1000000, false},
    {GR_OPT_ODS_SPEED, "--speed", NULL, 0, GR_ARG_SPEED, "RPM",
     "operating deflection shape: the nonlinear time response at RPM (study's solver and forces), started "
     "from the static equilibrium, run through the transient and recorded over one driver revolution at "
     "'frames' samples; every DOF's mean over that revolution (the static deflection under gravity and "
     "torque) is subtracted, so the frames show the vibration about it. Units allowed: '314 rad/s'",
     NULL, 0, 0, false},
    {GR_OPT_RENDER_OUT, "--out", NULL, 'o', GR_ARG_PATH, "PATH",
     "PATH.png: one frame (phase 0, or the first sample of the revolution); PATH.mp4: the looping "
     "animation, H.264 at the study's render.fps",
     NULL, 0, 0, false},
    {GR_OPT_KEEP_FRAMES, "--keep-frames", NULL, 0, GR_ARG_FLAG, NULL,
     "with .mp4: also write the PNG frames into PATH-without-extension_frames/", NULL, 0, 0, false},
    {GR_OPT_FRAMES, "--frames", NULL, 0, GR_ARG_COUNT, "N", "frames per period or revolution (render.frames)",
     "48", GR_RENDER_FRAMES_MIN, GR_RENDER_FRAMES_MAX, false},
    {GR_OPT_FPS, "--fps", NULL, 0, GR_ARG_COUNT, "N", "frames per second of the .mp4 (render.fps)", "24",
     GR_RENDER_FPS_MIN, GR_RENDER_FPS_MAX, false},
    {GR_OPT_SIZE, "--size", NULL, 0, GR_ARG_TEXT, "WxH",
     "frame size in pixels, both even, 64 to 7680 (render.size)", "1280x720", 0, 0, false},
    {GR_OPT_VIEW, "--view", NULL, 0, GR_ARG_TEXT, "NAME",
     "the camera (render.view): iso - isometric, from (-x, +y, +z), y up; front - along -y onto the plane "
     "of the shaft axes: z to the right, x up; side - along +x: z to the right, y up (gravity down); axial - "
     "along the shaft axis (-z): x to the right, y up; orbits and torsion",
     "iso", 0, 0, false},
    {GR_OPT_SCALE, "--scale", NULL, 0, GR_ARG_NUMBER, "X",
     "exaggeration: drawn displacement = X times the actual one (for --mode, metres per unit of the "
     "normalised shape)",
     "render.exaggeration; when that is auto, the largest displacement of the animation is drawn as 10 % of "
     "the assembly's largest extent",
     0, 0, true},

    {GR_OPT_MESH_OUT, "--out", NULL, 'o', GR_ARG_PATH, "DIR", "output folder (required; created if missing)",
     NULL, 0, 0, false},
    {GR_OPT_FORMAT, "--format", NULL, 0, GR_ARG_TEXT, "glb|obj",
     "binary glTF 2 or Wavefront OBJ (each .obj gets its .mtl)", "glb", 0, 0, false},
    {GR_OPT_PROFILE_POINTS, "--profile-points", NULL, 0, GR_ARG_COUNT, "N", "points per involute flank", "12",
     2, 10000, false},
    {GR_OPT_FACE_SLICES, "--face-slices", NULL, 0, GR_ARG_COUNT, "N", "slices along a gear's face width",
     "one per 0.01 rad of twist", 1, 100000, false},

    {GR_OPT_RESPONSE_PROBE, "--probe", NULL, 0, GR_ARG_TEXT, "DOF",
     "a gear's DOF whose response is reported (repeatable): GEAR.x, GEAR.y, GEAR.z (m) or GEAR.rx, GEAR.ry, "
     "GEAR.rz (rad); x and y (rx and ry) also give the orbit ellipse of the gear's centre (its tilt)",
     "every gear's x", 0, 0, false},
    {GR_OPT_RESPONSE_STEP, "--step", NULL, 0, GR_ARG_SPEED, "RPM",
     "speed step; the half-power speeds are interpolated linearly between steps, so a step of a tenth of the "
     "half-power band (N_c / AF) or finer gives the AF to about 1 %",
     "1000 speeds over the range", 0, 0, false},
    {GR_OPT_RESPONSE_GRADE, "--grade", NULL, 0, GR_ARG_TEXT, "G",
     "a test unbalance of ISO 21940-11 balance grade G (G0.4, G1, G2.5, G6.3, G16, G40, or a speed such as "
     "'2.5 mm/s'): each gear e = G / its shaft's speed at the top of the study's operating range; it "
     "replaces the study's analyses.response.unbalance and the gears' eccentricity",
     "the study's analyses.response.unbalance, else the gears' eccentricity", 0, 0, false},
    {GR_OPT_FORCED_CSV, "--csv", NULL, 0, GR_ARG_PATH, "OUT.csv",
     "write the curves as CSV, one row per speed (response) or frequency (frf); the header names every "
     "column "
     "with its unit",
     NULL, 0, 0, false},
    {GR_OPT_FRF_IN, "--in", NULL, 0, GR_ARG_TEXT, "DOF",
     "where the unit harmonic force acts: GEAR.x, GEAR.y, GEAR.z (a force, N) or GEAR.rx, GEAR.ry, GEAR.rz "
     "(a "
     "moment, N m)",
     NULL, 0, 0, false},
    {GR_OPT_FRF_OUT, "--out", NULL, 0, GR_ARG_TEXT, "DOF", "where the response is read, as --in",
     "--in (the driving point)", 0, 0, false},
    {GR_OPT_FRF_FROM, "--from", NULL, 0, GR_ARG_NUMBER, "HZ",
     "lowest frequency, Hz (> 0 on a log grid; a model with a rigid-body mode has no response at 0 Hz)",
     "--to / 1000 (log), --to / --points (linear)", 0, 0, false},
    {GR_OPT_FRF_TO, "--to", NULL, 0, GR_ARG_NUMBER, "HZ", "highest frequency, Hz",
     "1.25 times the 12th flexible mode at --speed (the highest when fewer)", 0, 0, true},
    {GR_OPT_FRF_POINTS, "--points", NULL, 0, GR_ARG_COUNT, "N",
     "frequencies of the grid (one complex LU each); a peak is located to the grid's spacing", "400", 2,
     1000000, false},
    {GR_OPT_FRF_KIND, "--kind", NULL, 0, GR_ARG_TEXT, "K",
     "receptance H = X/F (m/N), mobility i w H ((m/s)/N) or accelerance -w^2 H ((m/s^2)/N); rad and N m "
     "in place of m and N for rotations",
     "receptance", 0, 0, false},
    {GR_OPT_FRF_GRID, "--grid", NULL, 0, GR_ARG_TEXT, "G", "log (equal ratios) or linear (equal steps)",
     "log", 0, 0, false},
    {GR_OPT_FORCED_FIG, "--fig", NULL, 0, GR_ARG_PATH, "BASE",
     "draw BASE.png and BASE.svg: response: every probe's combined amplitude (um) against speed, each peak "
     "labelled with its speed and AF; frf: the magnitude against frequency (log) with the damped natural "
     "frequencies marked, and the phase in BASE-phase.png/.svg",
     NULL, 0, 0, false},
    {GR_OPT_UCS_FROM, "--from", NULL, 0, GR_ARG_NUMBER, "N/M",
     "lowest bearing stiffness of the map, N/m (a bare number, e.g. 1e5)", "the bearings' lowest / 1000", 0,
     0, true},
    {GR_OPT_UCS_TO, "--to", NULL, 0, GR_ARG_NUMBER, "N/M", "highest bearing stiffness of the map, N/m",
     "the bearings' highest x 1000", 0, 0, true},
    {GR_OPT_UCS_POINTS, "--points", NULL, 0, GR_ARG_COUNT, "P",
     "stiffness values, spaced equally on a log scale (one complex generalised eigenproblem each, per shaft)",
     "49", 2, 10000, false},
    {GR_OPT_UCS_COUNT, "--count", NULL, 0, GR_ARG_COUNT, "C", "critical speeds per stiffness value", "3", 1,
     50, false},
    {GR_OPT_UCS_CSV, "--csv", NULL, 0, GR_ARG_PATH, "OUT.csv",
     "write the map as CSV: one row per stiffness value, a column per shaft and critical (rpm)", NULL, 0, 0,
     false},
    {GR_OPT_UCS_FIG, "--fig", NULL, 0, GR_ARG_PATH, "BASE",
     "draw BASE.png and BASE.svg: critical speed (rpm) against bearing stiffness (N/m), log-log, one curve "
     "per critical (1X driver solid, other shafts dashed), the bearings' own stiffness as labelled vertical "
     "lines",
     NULL, 0, 0, false},
    {GR_OPT_MAP_SPEED_FROM, "--speed-from", NULL, 0, GR_ARG_SPEED, "RPM",
     "lowest driver speed of the map's columns (bare numbers are rpm)", "the operating range's lowest", 0, 0,
     false},
    {GR_OPT_MAP_SPEED_TO, "--speed-to", NULL, 0, GR_ARG_SPEED, "RPM", "highest driver speed of the columns",
     "the operating range's highest", 0, 0, false},
    {GR_OPT_MAP_SPEED_STEP, "--speed-step", NULL, 0, GR_ARG_SPEED, "RPM", "speed step of the columns",
     "20 speeds over the range", 0, 0, false},
    {GR_OPT_MAP_NAME, "--map", NULL, 0, GR_ARG_TEXT, "NAME",
     "without --param: run the study's analyses.maps entry of this name", "its first map", 0, 0, false},
    {GR_OPT_MAP_LYAPUNOV, "--lyapunov", NULL, 0, GR_ARG_FLAG, NULL,
     "also compute lambda1 at every point (the tangent method over 40 revolutions; about 10x the cost)", NULL,
     0, 0, false},
    {GR_OPT_MAP_OUT, "--out", NULL, 'o', GR_ARG_PATH, "DIR",
     "write DIR/map.csv (every point), DIR/map.png|svg (the states with RMS contours) and, with lambda1, "
     "DIR/map-lambda1.png|svg; DIR appears complete or not at all",
     NULL, 0, 0, false},
};

const gr_cli_option_t *gr_cli_option(gr_opt_id id) {
  for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i)
    if (table[i].id == id)
      return &table[i];
  return NULL;
}

bool gr_cli_takes(const gr_cli_spec_t *spec, gr_opt_id id) {
  for (size_t i = 0; i < spec->n_options; ++i)
    if (spec->options[i] == id)
      return true;
  return false;
}

bool gr_cli_add_set(const char *cmd, const char *opt, const char *text, gr_cli_sets_t *sets) {
  if (sets->n >= GR_CLI_MAX_SETS) {
    gr_cli_usage_error(cmd, "%s: at most %d settings", opt, GR_CLI_MAX_SETS);
    return false;
  }
  if (!gr_cli_parse_set(cmd, opt, text, sets->key[sets->n], sizeof sets->key[sets->n], &sets->set[sets->n]))
    return false;
  sets->n++;
  return true;
}

/* Whether word is one of the space-separated names of list. */
static bool in_list(const char *list, const char *word) {
  const size_t n = strlen(word);
  for (const char *p = list; p && *p;) {
    const size_t k = strcspn(p, " ");
    if (k == n && !strncmp(p, word, n))
      return true;
    p += k + (p[k] == ' ');
  }
  return false;
}

/* The option of the command that arg names: its own name or letter first, then an alias (which never
 * stands for an option when another option of the command has that name). */
static const gr_cli_option_t *find(const gr_cli_spec_t *spec, const char *arg) {
  for (size_t i = 0; i < spec->n_options; ++i) {
    const gr_cli_option_t *o = gr_cli_option(spec->options[i]);
    if (!strcmp(o->name, arg) || (o->letter && arg[0] == '-' && arg[1] == o->letter && !arg[2]))
      return o;
  }
  for (size_t i = 0; i < spec->n_options; ++i) {
    const gr_cli_option_t *o = gr_cli_option(spec->options[i]);
    if (in_list(o->aliases, arg))
      return o;
  }
  return NULL;
}

/* The names a mistyped option is compared with: every name first (so a tie goes to it), the letters,
 * then the aliases; *n_names of them are names (the list a far-off word is shown). */
static size_t candidates(const gr_cli_spec_t *spec, const char **out, size_t cap, size_t *n_names,
                         char letters[][3], char aliases[][32]) {
  size_t n = 0, n_aliases = 0;
  for (size_t i = 0; i < spec->n_options && n < cap; ++i)
    out[n++] = gr_cli_option(spec->options[i])->name;
  *n_names = n;
  for (size_t i = 0; i < spec->n_options && n < cap; ++i) {
    const gr_cli_option_t *o = gr_cli_option(spec->options[i]);
    if (o->letter) {
      letters[i][0] = '-';
      letters[i][1] = o->letter;
      letters[i][2] = '\0';
      out[n++] = letters[i];
    }
  }
  if (n < cap)
    out[n++] = "--help";
  /* The aliases, each word of the list, as long as it names no option of the command itself. */
  for (size_t i = 0; i < spec->n_options; ++i) {
    const gr_cli_option_t *o = gr_cli_option(spec->options[i]);
    for (const char *p = o->aliases; p && *p && n < cap;) {
      const size_t k = strcspn(p, " ");
      if (k < sizeof aliases[0]) {
        snprintf(aliases[n_aliases], sizeof aliases[0], "%.*s", (int)k, p);
        if (find(spec, aliases[n_aliases]) == o)
          out[n++] = aliases[n_aliases++];
      }
      p += k + (p[k] == ' ');
    }
  }
  return n;
}

static int unknown(const gr_cli_spec_t *spec, const char *arg) {
  const char *names[3 * GR_OPT_COUNT_ + 1];
  char letters[GR_OPT_COUNT_][3], aliases[GR_OPT_COUNT_][32];
  size_t n_names;
  const size_t n = candidates(spec, names, sizeof names / sizeof names[0], &n_names, letters, aliases);
  /* "--out=DIR" and a typo are judged against every spelling the command takes, the list of a far-off
   * word shows the names. */
  const char *eq = strchr(arg, '=');
  const bool near = gr_cli_suggest(arg, names, n) != NULL;
  if ((eq && eq > arg) || near)
    return gr_cli_unknown_option(spec->name, arg, names, n);
  return gr_cli_unknown_option(spec->name, arg, names, n_names);
}

static int value_of(const gr_cli_spec_t *spec, const gr_cli_option_t *o, const char *opt, const char *text,
                    gr_cli_value_t *v) {
  *v = (gr_cli_value_t){.text = text};
  switch (o->kind) {
  case GR_ARG_FLAG:
  case GR_ARG_TEXT:
  case GR_ARG_SET:
    return 0;
  case GR_ARG_PATH:
    return gr_cli_path_arg(spec->name, opt, text) ? 0 : GR_EXIT_USAGE;
  case GR_ARG_SPEED:
    return gr_cli_parse_speed(opt, text, &v->number) ? 0 : GR_EXIT_USAGE;
  case GR_ARG_COUNT:
    return gr_cli_parse_count(opt, text, (long)o->min, (long)o->max, &v->count) ? 0 : GR_EXIT_USAGE;
  case GR_ARG_NUMBER: {
    char *end = NULL;
    errno = 0;
    const double x = strtod(text, &end);
    if (end == text || *end || errno || !isfinite(x) || x < o->min || (o->open && x == o->min))
      return gr_cli_usage_error(spec->name, "%s: '%s': expected a number %s %g", opt, text,
                                o->open ? ">" : ">=", o->min);
    v->number = x;
    return 0;
  }
  }
  return 0;
}

/* Stores v where b says, by the type the option's kind gives; an internal error when the binding's
 * type is not that type (a table mistake, found by the option-table test). */
static int store(const gr_cli_spec_t *spec, const gr_cli_bind_t *b, const gr_cli_option_t *o,
                 const gr_cli_value_t *v, void *user) {
  char *base = user;
  const gr_bind_type want = o->kind == GR_ARG_FLAG                                ? GR_BIND_BOOL
                            : o->kind == GR_ARG_COUNT                             ? GR_BIND_LONG
                            : o->kind == GR_ARG_SPEED || o->kind == GR_ARG_NUMBER ? GR_BIND_DOUBLE
                                                                                  : GR_BIND_TEXT;
  if (b->type != want) {
    fprintf(stderr, "gearrotor %s: internal error: %s is bound to a field of another type\n", spec->name,
            o->name);
    return 3; /* exit status 3: an internal error */
  }
  switch (b->type) {
  case GR_BIND_BOOL:
    *(bool *)(base + b->at) = true;
    break;
  case GR_BIND_TEXT:
    *(const char **)(base + b->at) = v->text;
    break;
  case GR_BIND_DOUBLE:
    *(double *)(base + b->at) = v->number;
    break;
  case GR_BIND_LONG:
    *(long *)(base + b->at) = v->count;
    break;
  }
  if (b->has_given)
    *(bool *)(base + b->given_at) = true;
  return 0;
}

static const gr_cli_bind_t *bind_of(const gr_cli_spec_t *spec, gr_opt_id id) {
  for (size_t i = 0; i < spec->n_binds; ++i)
    if (spec->binds[i].id == id)
      return &spec->binds[i];
  return NULL;
}

int gr_cli_parse(const gr_cli_spec_t *spec, int argc, char **argv, gr_cli_common_t *common,
                 gr_cli_handler_t handler, void *user) {
  memset(common, 0, sizeof *common);
  for (int i = 1; i < argc; ++i) {
    if (gr_cli_is_help(argv[i])) {
      gr_cli_print_help(spec, stdout);
      return -1;
    }
  }
  for (int i = 1; i < argc; ++i) {
    const char *arg = argv[i];
    if (arg[0] != '-' || !arg[1]) {
      if (!spec->max_files) {
        const gr_cli_value_t v = {.text = arg};
        const int rc = handler(user, GR_OPT_ARG, NULL, &v);
        if (rc)
          return rc;
        continue;
      }
      if (!gr_cli_path_arg(spec->name, NULL, arg))
        return GR_EXIT_USAGE;
      if (common->n_files >= spec->max_files) {
        if (spec->max_files == 1)
          return gr_cli_usage_error(spec->name, "more than one study file ('%s' and '%s')", common->files[0],
                                    arg);
        return gr_cli_usage_error(spec->name, "at most %zu study files", spec->max_files);
      }
      common->files[common->n_files++] = arg;
      continue;
    }
    /* Before "needs a value": a misspelt flag at the end has none. */
    const gr_cli_option_t *o = find(spec, arg);
    if (!o)
      return unknown(spec, arg);
    const char *text = NULL;
    if (o->kind != GR_ARG_FLAG) {
      if (i + 1 >= argc)
        return gr_cli_usage_error(spec->name, "%s needs a value", arg);
      text = argv[++i];
    }
    gr_cli_value_t v;
    int rc = value_of(spec, o, arg, text, &v);
    if (rc)
      return rc;
    switch (o->id) {
    case GR_OPT_SET:
      rc = gr_cli_add_set(spec->name, arg, text, &common->sets) ? 0 : GR_EXIT_USAGE;
      break;
    case GR_OPT_JSON:
      common->json = true;
      break;
    case GR_OPT_QUIET:
      common->quiet = true;
      break;
    case GR_OPT_JOBS:
      common->jobs = v.count;
      break;
    default: {
      const gr_cli_bind_t *b = bind_of(spec, o->id);
      if (b)
        rc = store(spec, b, o, &v, user);
      else if (handler)
        rc = handler(user, o->id, arg, &v);
      else /* a table mistake, found by the option-table test */
        rc = gr_cli_usage_error(spec->name, "internal error: %s is taken but neither bound nor handled", arg);
    }
    }
    if (rc)
      return rc;
  }
  if (common->n_files < spec->min_files)
    return gr_cli_usage_error(spec->name, "expected a study file");
  return 0;
}

/* Words of text from the current column on, wrapped before width, continued at indent. */
static void wrap(FILE *out, const char *text, size_t col, size_t indent, size_t width) {
  for (const char *p = text; *p;) {
    while (*p == ' ')
      ++p;
    const size_t n = strcspn(p, " ");
    if (!n)
      break;
    if (col > indent && col + 1 + n > width) {
      fprintf(out, "\n%*s", (int)indent, "");
      col = indent;
    } else if (col > indent) {
      fputc(' ', out);
      ++col;
    }
    fwrite(p, 1, n, out);
    col += n;
    p += n;
  }
  fputc('\n', out);
}

/* "-o, --out DIR" (and the aliases, "also --step") as the help list shows an option. */
static size_t label(const gr_cli_option_t *o, char *buf, size_t len) {
  int n = 0;
  if (o->letter)
    n = snprintf(buf, len, "-%c, ", o->letter);
  n += snprintf(buf + n, len - (size_t)n, "%s%s%s", o->name, o->metavar ? " " : "",
                o->metavar ? o->metavar : "");
  return (size_t)n;
}

void gr_cli_print_help(const gr_cli_spec_t *spec, FILE *out) {
  enum { WIDTH = 100, MAX_COL = 26 };
  fputs(spec->usage, out);
  fprintf(out, "%s\n", spec->options_title ? spec->options_title : "Options:");
  size_t col = 0;
  char buf[96];
  for (size_t i = 0; i < spec->n_options; ++i) {
    const size_t n = label(gr_cli_option(spec->options[i]), buf, sizeof buf) + 4;
    if (n > col && n <= MAX_COL)
      col = n;
  }
  for (size_t i = 0; i < spec->n_options; ++i) {
    const gr_cli_option_t *o = gr_cli_option(spec->options[i]);
    const size_t n = label(o, buf, sizeof buf);
    fprintf(out, "  %s", buf);
    size_t at = 2 + n;
    if (at + 2 > col) {
      fprintf(out, "\n%*s", (int)col, "");
    } else {
      fprintf(out, "%*s", (int)(col - at), "");
    }
    /* The help, its default and the old spellings, as one paragraph. */
    char *text =
        gr_strdup_printf(NULL, "%s%s%s%s%s%s", o->help, o->dflt ? " (default: " : "", o->dflt ? o->dflt : "",
                         o->dflt ? ")" : "", o->aliases && find(spec, o->aliases) == o ? "; also spelt " : "",
                         o->aliases && find(spec, o->aliases) == o ? o->aliases : "");
    wrap(out, text ? text : o->help, col, col, WIDTH);
    free(text);
  }
  fprintf(out, "  %-*s%s\n", (int)(col - 2), "-h, --help", "this help");
  if (spec->trailer)
    fprintf(out, "\n%s", spec->trailer);
}
