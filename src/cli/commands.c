/* Every command of the CLI: its usage, its teaching text and which options of the one table
 * (options.c) it takes, in the order its --help lists them. The parsing of each command's own values
 * and what it then does stay in cmd_NAME.c. */
#include "args.h"
#include "cli.h"
#include "options.h"

static const gr_opt_id analyze_options[] = {GR_OPT_COLUMN, GR_OPT_RATE, GR_OPT_PERIOD, GR_OPT_SECTION_SAMPLES,
                                            GR_OPT_JSON};

static const gr_cli_bind_t analyze_binds[] = {
    GR_BIND_DOUBLE_GIVEN(an_args_t, GR_OPT_RATE, rate, have_rate),
    GR_BIND_DOUBLE_GIVEN(an_args_t, GR_OPT_PERIOD, period, have_period),
    GR_BIND_FLAG(an_args_t, GR_OPT_SECTION_SAMPLES, section),
};

const gr_cli_spec_t gr_cli_analyze_spec = {
    .name = "analyze",
    .usage =
        "Usage: gearrotor analyze SERIES.csv --column NAME [--rate HZ] [--period S | --section-samples]\n"
        "       [--json]\n"
        "\n"
        "Analyses one column of a CSV file (a header row naming the columns is required; the CSV that\n"
        "'simulate --out' writes works as is): amplitude spectrum with named peaks, delay embedding\n"
        "(delay at the first minimum of the mutual information, dimension by false nearest neighbours),\n"
        "correlation dimension D2 of the embedded series, the 0-1 test for chaos, the largest Lyapunov\n"
        "exponent by Rosenstein's method and the state label (periodic N, quasi-periodic, chaotic).\n"
        "\n",
    .options = analyze_options,
    .n_options = sizeof analyze_options / sizeof analyze_options[0],
    .trailer =
        "Without --period the period is that of the dominant spectral peak f_d: the classifier and the\n"
        "0-1 test are strobed at 1/f_d and peaks are named against f_d (the output states the period used).\n"
        "A sampling rate below 2.5 times the forcing frequency f_0 = 1/S is warned about, with the numbers:\n"
        "the spectrum then aliases the forcing and its harmonics. Samples that are one per period already\n"
        "(a Poincare section, 'sweep' strobe data, a map) take --section-samples.\n"
        "\n"
        "Spectrum: Hann window, mean removed. lambda1 is in 1/s (per sample for --rate 1). D2 is that of "
        "the\n"
        "delay-embedded series (a limit cycle reads ~1, a 2-torus ~2); it is reported but not given to the\n"
        "classifier, which expects D2 of the stroboscopic set. lambda1 of a sampled flow reads ~0 for\n"
        "periodic and quasi-periodic motion alike, so with more than one sample per period it is given to\n"
        "the classifier (in units of 1/period) only when positive beyond the classifier's tolerance.\n"
        "\n"
        "Exit status: 0 success, 2 bad input or usage, 3 numerical failure, 4 I/O error.\n"
        "\n"
        "Example: gearrotor analyze run.csv --column pinion.x --period 5e-4 --json\n",
    .binds = analyze_binds,
    .n_binds = sizeof analyze_binds / sizeof analyze_binds[0]};

static const gr_opt_id campbell_options[] = {GR_OPT_SPEED_FROM,     GR_OPT_SPEED_TO,     GR_OPT_SPEED_STEP,
                                             GR_OPT_CAMPBELL_COUNT, GR_OPT_CAMPBELL_CSV, GR_OPT_CAMPBELL_FIG,
                                             GR_OPT_JSON,           GR_OPT_SET};

static const gr_cli_bind_t campbell_binds[] = {
    GR_BIND_DOUBLE_GIVEN(campbell_args_t, GR_OPT_SPEED_FROM, from, have_from),
    GR_BIND_DOUBLE_GIVEN(campbell_args_t, GR_OPT_SPEED_TO, to, have_to),
    GR_BIND_DOUBLE_GIVEN(campbell_args_t, GR_OPT_SPEED_STEP, step, have_step),
    GR_BIND_LONG(campbell_args_t, GR_OPT_CAMPBELL_COUNT, count),
    GR_BIND_TEXT(campbell_args_t, GR_OPT_CAMPBELL_FIG, fig),
    GR_BIND_TEXT(campbell_args_t, GR_OPT_CAMPBELL_CSV, csv),
};

const gr_cli_spec_t gr_cli_campbell_spec = {
    .name = "campbell",
    .usage =
        "Usage: gearrotor campbell FILE --from RPM --to RPM [--step RPM] [--count N] [--csv OUT.csv]\n"
        "                          [--fig BASE] [--json] [--set KEY=VALUE ...]\n"
        "\n"
        "Campbell diagram: the modes at every speed of the range, each mode followed from speed to speed\n"
        "by its shape (modal assurance criterion), so curves that cross keep their identity. Critical\n"
        "speeds are where a tracked mode meets an excitation line: 1X and 2X of every shaft, 1, 2 and 3\n"
        "times every mesh frequency, and the ball pass of ball bearings. Every mode the lines reach inside\n"
        "the diagram (up to the highest line at --to) is tracked; --count only sets the least number.\n"
        "Modes are numbered as 'gearrotor modes' numbers them at the operating speed (flexible modes\n"
        "from 1) when it lies in the range, else at --from. Each critical speed is judged against the\n"
        "operating range: 1X by API 684, the other orders by a 10 % separation (docs/study-format.md).\n"
        "\n",
    .options = campbell_options,
    .n_options = sizeof campbell_options / sizeof campbell_options[0],
    .trailer = "Example: gearrotor campbell examples/seed-baseline.yaml --from 0 --to 8000 --step 80\n",
    .min_files = 1,
    .max_files = 1,
    .binds = campbell_binds,
    .n_binds = sizeof campbell_binds / sizeof campbell_binds[0]};

static const gr_opt_id check_options[] = {GR_OPT_SET, GR_OPT_JOBS};

const gr_cli_spec_t gr_cli_check_spec = {
    .name = "check",
    .usage =
        "Usage: gearrotor check FILE... [--set KEY=VALUE ...] [--jobs N]\n"
        "\n"
        "Validates study files without running anything, as `gearrotor run` validates them before it\n"
        "computes: YAML syntax, unknown or missing keys, types, units, physical ranges (every value within\n"
        "what a real machine can have: a length 1 nm to 1000 m, a density 1 to 1e5 kg/m^3, ...), references\n"
        "between components, the sweeps (their keys and values, their probes), the Campbell speed count,\n"
        "that a model can be assembled (at most 1000 nodes, 6000 DOF) with plausible matrices, the rk4\n"
        "step at the snapshot speeds, the variants, and that every user mesh file loads.\n"
        "Every problem is reported as FILE:LINE:COLUMN: error: KEY: VALUE: what is allowed.\n"
        "\n"
        "For a valid study it prints the model's size and what a run needs: the peak memory (estimated\n"
        "from the model's DOF count and what the study runs, with the sweeps on --jobs workers) and the\n"
        "disk of the report. A study whose estimate exceeds its `budget` (or, without one, 90 % of this\n"
        "machine's memory) is refused as `run` would refuse it, naming the budget's line, or the\n"
        "element_length or elements line whose model does not fit. With --set every file is checked with\n"
        "the changes, as `run --set` would run it.\n"
        "\n",
    .options = check_options,
    .n_options = sizeof check_options / sizeof check_options[0],
    .trailer =
        "Exit status: 0 every file is valid, 2 at least one is not, 3 a model's matrices are not usable\n"
        "(named), 4 a file cannot be read.\n",
    .min_files = 1,
    .max_files = GR_CLI_MAX_FILES};

static const gr_opt_id continue_options[] = {GR_OPT_PARAM,     GR_OPT_FROM,          GR_OPT_TO,
                                             GR_OPT_PERIODS,   GR_OPT_CONTINUE_STEP, GR_OPT_MAX_STEP,
                                             GR_OPT_SET,       GR_OPT_PROBE,         GR_OPT_TRANSIENT_REVS,
                                             GR_OPT_RK4_DT,    GR_OPT_MAX_POINTS,    GR_OPT_TOL,
                                             GR_OPT_NO_SWITCH, GR_OPT_JSON};

static const gr_cli_bind_t continue_binds[] = {
    GR_BIND_TEXT(cont_args_t, GR_OPT_PARAM, param),
    GR_BIND_TEXT(cont_args_t, GR_OPT_FROM, from_text),
    GR_BIND_TEXT(cont_args_t, GR_OPT_TO, to_text),
    GR_BIND_TEXT(cont_args_t, GR_OPT_CONTINUE_STEP, step_text),
    GR_BIND_TEXT(cont_args_t, GR_OPT_MAX_STEP, max_step_text),
    GR_BIND_TEXT(cont_args_t, GR_OPT_PROBE, probe),
    GR_BIND_LONG(cont_args_t, GR_OPT_PERIODS, periods),
    GR_BIND_LONG(cont_args_t, GR_OPT_MAX_POINTS, max_points),
    GR_BIND_DOUBLE_GIVEN(cont_args_t, GR_OPT_TRANSIENT_REVS, transient, have_transient),
    GR_BIND_DOUBLE(cont_args_t, GR_OPT_RK4_DT, dt),
    GR_BIND_DOUBLE(cont_args_t, GR_OPT_TOL, tol),
    GR_BIND_FLAG(cont_args_t, GR_OPT_NO_SWITCH, no_switch),
};

const gr_cli_spec_t gr_cli_continue_spec = {
    .name = "continue",
    .usage =
        "Usage: gearrotor continue FILE --param KEY --from A --to B [--periods N] [--step S] [--max-step S]\n"
        "                          [--set KEY=VALUE ...] [--probe NAME] [--transient-revs N] [--dt S]\n"
        "                          [--max-points N] [--tol X] [--no-switch] [--json]\n"
        "\n"
        "Periodic orbits of the gear model and where they lose stability. A sweep shows what the machine\n"
        "settles to; this follows one periodic orbit, stable or not, from A to B and says at which value "
        "and\n"
        "how it bifurcates. The orbit is found by shooting (Newton, KINSOL) from the time response after\n"
        "--transient-revs at A, then continued by pseudo-arclength (so it passes folds). At every point the\n"
        "Floquet multipliers mu (eigenvalues of the monodromy matrix) give the stability: stable when all\n"
        "|mu| < 1. Where a multiplier leaves the unit circle the point is located and named:\n"
        "  fold             mu = +1: the orbit turns back; a jump to another solution follows\n"
        "  period-doubling  mu = -1: a period-2N orbit is born (sub-harmonic 1/2 in the spectrum); it is\n"
        "                   followed as a new branch unless --no-switch\n"
        "  neimark-sacker   a complex pair crosses |mu| = 1: a torus, quasi-periodic motion\n"
        "The forcing period is the least one (one mesh period without unbalance); ball bearings have none\n"
        "and are refused. Details and formulas: docs/continuation.md.\n"
        "\n"
        "With a study key as --param the speed is the study's.\n"
        "\n",
    .options = continue_options,
    .n_options = sizeof continue_options / sizeof continue_options[0],
    .trailer =
        "Output: a table of branch points (value, periods, stable, max |mu|, probe) and a table of\n"
        "bifurcations (value, type, critical multiplier). Exit 0, 2 bad input, 3 no orbit at A.\n"
        "\n"
        "Examples:\n"
        "  gearrotor continue examples/quick-review.yaml --param speed --from 2000 --to 8000\n"
        "  gearrotor continue examples/quick-review.yaml --param speed --from 5000 --to 6000 --step 20 \\\n"
        "      --set 'meshes.mesh.transmission_error={harmonics: [{cos: 10 um, sin: 0 um}]}' --json\n",
    .min_files = 1,
    .max_files = 1,
    .binds = continue_binds,
    .n_binds = sizeof continue_binds / sizeof continue_binds[0]};

static const gr_opt_id lyapunov_options[] = {GR_OPT_SPEED,     GR_OPT_LYAP_COUNT,     GR_OPT_ALL,
                                             GR_OPT_LYAP_REVS, GR_OPT_TRANSIENT_REVS, GR_OPT_SETTLE_REVS,
                                             GR_OPT_RK4_DT,    GR_OPT_TAU_REVS,       GR_OPT_TWO_TRAJECTORY,
                                             GR_OPT_SET,       GR_OPT_JSON,           GR_OPT_QUIET};

static const gr_cli_bind_t lyapunov_binds[] = {
    GR_BIND_DOUBLE_GIVEN(lyap_args_t, GR_OPT_SPEED, speed, have_speed),
    GR_BIND_LONG(lyap_args_t, GR_OPT_LYAP_COUNT, count),
    GR_BIND_FLAG(lyap_args_t, GR_OPT_ALL, all),
    GR_BIND_FLAG(lyap_args_t, GR_OPT_TWO_TRAJECTORY, two),
    GR_BIND_DOUBLE_GIVEN(lyap_args_t, GR_OPT_RK4_DT, dt, have_dt),
};

const gr_cli_spec_t gr_cli_lyapunov_spec = {
    .name = "lyapunov",
    .usage =
        "Usage: gearrotor lyapunov FILE [--speed RPM] [--count K | --all] [--revs N] [--transient-revs N]\n"
        "                          [--settle-revs N] [--dt S] [--tau-revs N] [--two-trajectory]\n"
        "                          [--set KEY=VALUE ...] [--json] [--quiet]\n"
        "\n"
        "Lyapunov exponents of the nonlinear gear model at one operating point, by the tangent "
        "(variational)\n"
        "method: the first-order form with the hand-written Jacobian of the mesh and bearing laws "
        "(one-sided\n"
        "derivatives, RK4 steps split where backlash or clearance switch), re-orthonormalised by QR every\n"
        "--tau-revs revolutions from the start. The free drivetrain rotation is deflated, so lambda1 is the\n"
        "largest exponent of the flexible motion: negative for a stable periodic state, about 0 on a torus,\n"
        "positive when chaotic. With --all the whole spectrum is computed and checked against the sum rule:\n"
        "the sum of the exponents equals the time average of the Jacobian's trace, -tr(M^-1 C).\n"
        "A run longer than a few seconds prints progress lines on stderr (--quiet: none); --json prints\n"
        "exponents, the trace average, the sum-rule mismatch and run figures.\n"
        "\n",
    .options = lyapunov_options,
    .n_options = sizeof lyapunov_options / sizeof lyapunov_options[0],
    .trailer =
        "A run is at most 1000000 revolutions (each option) and 1e9 RK4 steps in all: each step integrates\n"
        "the whole model and its tangent vectors, so the limit is already hours to days of computing, while\n"
        "a finite-time estimate's error falls as 1/revs: hundreds to a few thousand revolutions suffice.\n"
        "\n"
        "Example: gearrotor lyapunov examples/seed-baseline.yaml --speed 3000 --revs 40 --dt 5e-6 \\\n"
        "           --set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm\n",
    .min_files = 1,
    .max_files = 1,
    .binds = lyapunov_binds,
    .n_binds = sizeof lyapunov_binds / sizeof lyapunov_binds[0]};

static const gr_opt_id mesh_options[] = {GR_OPT_MESH_OUT, GR_OPT_FORMAT, GR_OPT_PROFILE_POINTS,
                                         GR_OPT_FACE_SLICES, GR_OPT_SET};

static const gr_cli_bind_t mesh_binds[] = {
    GR_BIND_TEXT(mesh_args_t, GR_OPT_MESH_OUT, out),
    GR_BIND_LONG(mesh_args_t, GR_OPT_PROFILE_POINTS, profile_points),
    GR_BIND_LONG(mesh_args_t, GR_OPT_FACE_SLICES, face_slices),
};

const gr_cli_spec_t gr_cli_mesh_spec = {
    .name = "mesh",
    .usage =
        "Usage: gearrotor mesh FILE --out DIR [--format glb|obj] [--profile-points N] [--face-slices N]\n"
        "                      [--set KEY=VALUE ...]\n"
        "\n"
        "Writes a triangle mesh of every part of a study into DIR (created if missing), each in its\n"
        "part's own frame, SI metres, the part's axis along +z:\n"
        "  gear-NAME.glb      every gear: involute helical teeth from the study's teeth, normal module,\n"
        "                     helix angle and hand, pressure angle, addendum and dedendum, face width\n"
        "                     and bore; centred on its mid-face plane (z = 0), tooth 0 on +x\n"
        "  shaft-NAME.glb     every shaft: its segments as stepped cylinders (hollow where the study\n"
        "                     says so) in one mesh, from z = 0 at the shaft start\n"
        "  bearing-NAME.glb   every bearing: a pillow-block housing around the shaft, centred on the\n"
        "                     bearing's plane (z = 0), its base towards -y\n"
        "NAME is the part's name in the study (characters other than letters, digits, '.', '_' and '-'\n"
        "become '_'). Files are written under a temporary name and renamed into place.\n"
        "\n",
    .options = mesh_options,
    .n_options = sizeof mesh_options / sizeof mesh_options[0],
    .trailer = "Example: gearrotor mesh examples/seed-baseline.yaml --out assets/seed-baseline\n",
    .min_files = 1,
    .max_files = 1,
    .binds = mesh_binds,
    .n_binds = sizeof mesh_binds / sizeof mesh_binds[0]};

static const gr_opt_id modes_options[] = {GR_OPT_SPEED, GR_OPT_MODES_COUNT, GR_OPT_JSON, GR_OPT_SHAPES,
                                          GR_OPT_SET};

static const gr_cli_bind_t modes_binds[] = {
    GR_BIND_DOUBLE_GIVEN(modes_args_t, GR_OPT_SPEED, speed, speed_given),
    GR_BIND_LONG(modes_args_t, GR_OPT_MODES_COUNT, count),
    GR_BIND_TEXT(modes_args_t, GR_OPT_SHAPES, shapes),
};

const gr_cli_spec_t gr_cli_modes_spec = {
    .name = "modes",
    .usage = "Usage: gearrotor modes FILE [--speed RPM] [--count N] [--json] [--shapes OUT.csv]\n"
             "                       [--set KEY=VALUE ...]\n"
             "\n"
             "Complex modes of the linear model M x'' + (C + Omega G) x' + K x = 0 at one driver speed:\n"
             "natural frequency (Hz, rad/s), damped frequency, damping ratio, logarithmic decrement,\n"
             "whirl direction relative to each shaft's own spin (forward / backward / mixed) and mode kind\n"
             "from the kinetic-energy shares (lateral / torsional / axial / coupled). Rigid-body modes (the\n"
             "free rotation of the drivetrain, an axially unrestrained shaft) are listed first, as such.\n"
             "\n",
    .options = modes_options,
    .n_options = sizeof modes_options / sizeof modes_options[0],
    .trailer =
        "JSON: {\"speed_rpm\", \"modes\": [{\"index\", \"f_hz\", \"wn_rad_s\", \"wd_rad_s\", \"zeta\",\n"
        "\"log_dec\", \"damping_accuracy\", \"whirl\", \"kind\", \"rigid\", ...}]}. damping_accuracy is the\n"
        "eigensolver's accuracy in zeta (docs/model.md); a |zeta| within it is reported as exactly 0.\n"
        "\n"
        "Example: gearrotor modes examples/seed-baseline.yaml --speed 3000 --count 8\n",
    .min_files = 1,
    .max_files = 1,
    .binds = modes_binds,
    .n_binds = sizeof modes_binds / sizeof modes_binds[0]};

static const gr_opt_id render_options[] = {
    GR_OPT_MODE, GR_OPT_ODS_SPEED, GR_OPT_RENDER_OUT, GR_OPT_KEEP_FRAMES,    GR_OPT_FRAMES, GR_OPT_FPS,
    GR_OPT_SIZE, GR_OPT_VIEW,      GR_OPT_SCALE,      GR_OPT_TRANSIENT_REVS, GR_OPT_SET};

static const gr_cli_bind_t render_binds[] = {
    GR_BIND_LONG_GIVEN(render_args_t, GR_OPT_MODE, mode, have_mode),
    GR_BIND_LONG_GIVEN(render_args_t, GR_OPT_FRAMES, frames, have_frames),
    GR_BIND_LONG_GIVEN(render_args_t, GR_OPT_FPS, fps, have_fps),
    GR_BIND_DOUBLE_GIVEN(render_args_t, GR_OPT_SCALE, scale, have_scale),
    GR_BIND_DOUBLE_GIVEN(render_args_t, GR_OPT_TRANSIENT_REVS, transient, have_transient),
    GR_BIND_FLAG(render_args_t, GR_OPT_KEEP_FRAMES, keep_frames),
    GR_BIND_TEXT(render_args_t, GR_OPT_RENDER_OUT, out),
};

const gr_cli_spec_t gr_cli_render_spec = {
    .name = "render",
    .usage =
        "Usage: gearrotor render FILE (--mode N | --speed RPM) --out PATH [--frames N] [--fps N] [--size "
        "WxH]\n"
        "                        [--view NAME] [--scale X] [--transient-revs N] [--keep-frames]\n"
        "                        [--set KEY=VALUE ...]\n"
        "\n"
        "Off-screen 3D picture (OSMesa, 4x antialiased) of the assembly deformed by a mode shape or by the\n"
        "operating deflection shape at one speed. Shafts bend and twist with the beam elements' shape\n"
        "functions, gears and disks move rigidly with their node, bearing housings are the fixed ground.\n"
        "Colour is the displacement magnitude (viridis, legend on the right); the undeformed assembly is\n"
        "drawn as a faint grey ghost. The exaggeration is stated on every frame. Parts whose study entry "
        "has\n"
        "a 'mesh:' key are drawn from that file (read with assimp) instead of the generated shape.\n"
        "Every frame of an animation keeps one colour bar and one camera (the largest displacement of all\n"
        "frames). Over the picture, the orbit of each gear and bearing centre over one period (or the\n"
        "recorded revolution) is drawn with arrows in its direction of travel and a dot where the node is "
        "in\n"
        "the frame: orange when it whirls forward (with its own shaft's spin), blue backward, grey on a "
        "line.\n"
        "\n"
        "The input is one of --mode N and --speed RPM; the output is --out PATH. --frames, --fps, --size,\n"
        "--view and --scale each override the study's 'render:' section, whose defaults are shown;\n"
        "--transient-revs applies to --speed.\n"
        "\n",
    .options = render_options,
    .n_options = sizeof render_options / sizeof render_options[0],
    .trailer =
        "Axes: z is the shaft axis, the driver shaft on it from z = 0, the driven shaft at the centre\n"
        "distance along the mesh's position angle; y is up when gravity is along -y.\n"
        "\n"
        "Examples:\n"
        "  gearrotor render examples/seed-baseline.yaml --mode 7 --out mode7.png\n"
        "  gearrotor render examples/seed-baseline.yaml --mode 7 --view axial --out mode7.mp4 --keep-frames\n"
        "  gearrotor render examples/seed-baseline.yaml --speed 3000 --transient-revs 20 --out ods.png\n",
    .min_files = 1,
    .max_files = 1,
    .binds = render_binds,
    .n_binds = sizeof render_binds / sizeof render_binds[0]};

static const gr_opt_id run_options[] = {GR_OPT_RUN_OUT, GR_OPT_SET,    GR_OPT_JUNIT,
                                        GR_OPT_JOBS,    GR_OPT_RESUME, GR_OPT_QUIET};

const gr_cli_spec_t gr_cli_run_spec = {
    .name = "run",
    .usage =
        "Usage: gearrotor run [STUDY.yaml ...] [-o OUTDIR] [--set KEY=VALUE ...] [--junit FILE] [--jobs N]\n"
        "                     [--resume] [--quiet]\n"
        "\n"
        "Runs a study. With no file it runs the default study shipped with gearrotor, a one-minute design\n"
        "review of the seed paper's system (examples/quick-review.yaml; override with\n"
        "GEARROTOR_DEFAULT_STUDY).\n"
        "\n"
        "With -o OUTDIR it runs what the study's analyses section asks for (modes and mode videos, Campbell\n"
        "diagram, sweeps, snapshots), its variants and its criteria, and writes the design-review report\n"
        "OUTDIR/<study>/index.html with summary.json, data/, fig/ and video/ (docs/summary-schema.md).\n"
        "The folder appears complete or not at all. Exit status 1 when a criterion fails, 3 when a sweep\n"
        "point failed numerically (it is reported with its value, time and the solver's message, marked\n"
        "'failed' in the tables, and the sweep goes on). Several studies each get their folder, and\n"
        "OUTDIR/index.html lists their verdicts.\n"
        "Each finished sweep chunk is kept in OUTDIR/.<study>.journal until the report is in place; after\n"
        "a crash or Ctrl-C (exit status 130, no report written) --resume computes only the rest, with the\n"
        "same result. Under mpirun (mpirun -np N gearrotor run ...) the ranks share the sweep chunks and\n"
        "rank 0 writes the report; the data files do not change.\n"
        "Without -o it prints the model summary (mesh stiffness and damping as derived, bearing laws and\n"
        "frequencies), the modes at the operating speed and the equivalent shaft stiffness.\n"
        "\n"
        "With --set every study given runs with the changes, its variants too (each variant's own\n"
        "changes after them); the report is that of the changed study.\n"
        "\n",
    .options = run_options,
    .n_options = sizeof run_options / sizeof run_options[0],
    .max_files = GR_CLI_MAX_FILES};

static const gr_opt_id simulate_options[] = {GR_OPT_SPEED,        GR_OPT_REVS,         GR_OPT_TRANSIENT_REVS,
                                             GR_OPT_SOLVER,       GR_OPT_DT,           GR_OPT_SAMPLES_PER_REV,
                                             GR_OPT_LINEAR,       GR_OPT_SIMULATE_OUT, GR_OPT_SET,
                                             GR_OPT_SIMULATE_FIG, GR_OPT_PROBE,        GR_OPT_JSON};

static const gr_cli_bind_t simulate_binds[] = {
    GR_BIND_DOUBLE_GIVEN(sim_args_t, GR_OPT_REVS, revs, have_revs),
    GR_BIND_DOUBLE_GIVEN(sim_args_t, GR_OPT_TRANSIENT_REVS, transient, have_transient),
    GR_BIND_DOUBLE_GIVEN(sim_args_t, GR_OPT_DT, step, have_step),
    GR_BIND_LONG_GIVEN(sim_args_t, GR_OPT_SAMPLES_PER_REV, spr, have_spr),
    GR_BIND_FLAG(sim_args_t, GR_OPT_LINEAR, linear),
    GR_BIND_TEXT(sim_args_t, GR_OPT_SIMULATE_OUT, out),
    GR_BIND_TEXT(sim_args_t, GR_OPT_SIMULATE_FIG, fig),
    GR_BIND_TEXT(sim_args_t, GR_OPT_PROBE, probe),
};

const gr_cli_spec_t gr_cli_simulate_spec = {
    .name = "simulate",
    .usage =
        "Usage: gearrotor simulate FILE [--speed RPM] [--revs N] [--transient-revs N] [--solver NAME]\n"
        "                          [--dt S] [--samples-per-rev N] [--linear] [--set KEY=VALUE ...]\n"
        "                          [--out FILE.csv] [--fig DIR [--probe NAME]] [--json]\n"
        "\n"
        "Nonlinear time response at one operating point: M X'' + (C + W G) X' + K X = P(t) with the\n"
        "helical mesh (time-varying stiffness, backlash, transmission error, mesh damping), the bearing\n"
        "laws of the study (clearance, Hertzian balls), unbalance, gravity and the drive and load\n"
        "torques. The run starts from the static equilibrium, discards the transient revolutions and\n"
        "records every probe at exact instants, samples-per-rev per driver revolution. --json prints\n"
        "RMS and peak-to-peak of every probe, solver statistics and the wall time.\n"
        "\n",
    .options_title = "Options (defaults from the study's solver and simulate sections):",
    .options = simulate_options,
    .n_options = sizeof simulate_options / sizeof simulate_options[0],
    .trailer =
        "Probes: each gear's x, y, z (m) and rx, ry, rz (rad); each mesh's dynamic transmission error\n"
        "dte (m), tooth-normal force (N) and contact state (+1 drive flank, 0 separated, -1 back flank);\n"
        "each bearing's radial force fx, fy (N) and contact state.\n"
        "\n"
        "Example: gearrotor simulate examples/seed-baseline.yaml --speed 3000 --revs 20 --out run.csv\n",
    .min_files = 1,
    .max_files = 1,
    .binds = simulate_binds,
    .n_binds = sizeof simulate_binds / sizeof simulate_binds[0]};

static const gr_opt_id static_options[] = {GR_OPT_JSON, GR_OPT_SET};

const gr_cli_spec_t gr_cli_static_spec = {
    .name = "static",
    .usage =
        "Usage: gearrotor static FILE [--json] [--set KEY=VALUE ...]\n"
        "\n"
        "Static deflection of the linear model under gravity and the drive and load torques: the\n"
        "displacement of every gear and disk, the static mesh deflection and tooth-normal force, the\n"
        "bearing reactions, and the equivalent lateral stiffness of every shaft at each of its gears\n"
        "(radial force over deflection, the shaft alone on its own bearings and on rigid pins), printed\n"
        "beside the reference value the study quotes (e.g. the paper's k_s).\n"
        "\n",
    .options = static_options,
    .n_options = sizeof static_options / sizeof static_options[0],
    .min_files = 1,
    .max_files = 1};

static const gr_opt_id sweep_options[] = {GR_OPT_PARAM,
                                          GR_OPT_FROM,
                                          GR_OPT_TO,
                                          GR_OPT_SWEEP_STEP,
                                          GR_OPT_DIRECTION,
                                          GR_OPT_SET,
                                          GR_OPT_VERSUS,
                                          GR_OPT_VERSUS_SET,
                                          GR_OPT_PROBE,
                                          GR_OPT_REVS,
                                          GR_OPT_TRANSIENT_REVS,
                                          GR_OPT_SECTION,
                                          GR_OPT_SECTION_REVS,
                                          GR_OPT_LYAPUNOV,
                                          GR_OPT_LYAPUNOV_STEP,
                                          GR_OPT_SOLVER,
                                          GR_OPT_DT,
                                          GR_OPT_CHUNK,
                                          GR_OPT_METHOD,
                                          GR_OPT_JOBS,
                                          GR_OPT_RESUME,
                                          GR_OPT_SWEEP_OUT,
                                          GR_OPT_JSON,
                                          GR_OPT_QUIET};

static const gr_cli_bind_t sweep_binds[] = {
    GR_BIND_TEXT(sweep_args_t, GR_OPT_PARAM, param),
    GR_BIND_TEXT(sweep_args_t, GR_OPT_FROM, from_text),
    GR_BIND_TEXT(sweep_args_t, GR_OPT_TO, to_text),
    GR_BIND_TEXT(sweep_args_t, GR_OPT_SWEEP_STEP, step_text),
    GR_BIND_DOUBLE_GIVEN(sweep_args_t, GR_OPT_REVS, revs, have_revs),
    GR_BIND_DOUBLE_GIVEN(sweep_args_t, GR_OPT_TRANSIENT_REVS, transient, have_transient),
    GR_BIND_DOUBLE_GIVEN(sweep_args_t, GR_OPT_DT, dt, have_dt),
    GR_BIND_DOUBLE(sweep_args_t, GR_OPT_SECTION_REVS, section_revs),
    GR_BIND_DOUBLE(sweep_args_t, GR_OPT_LYAPUNOV, lyapunov_revs),
    GR_BIND_DOUBLE(sweep_args_t, GR_OPT_LYAPUNOV_STEP, lyapunov_step),
    GR_BIND_LONG(sweep_args_t, GR_OPT_CHUNK, chunk),
    GR_BIND_TEXT(sweep_args_t, GR_OPT_PROBE, probe),
    GR_BIND_TEXT(sweep_args_t, GR_OPT_SWEEP_OUT, out),
    GR_BIND_TEXT(sweep_args_t, GR_OPT_VERSUS, versus),
    GR_BIND_FLAG(sweep_args_t, GR_OPT_RESUME, resume),
};

const gr_cli_spec_t gr_cli_sweep_spec = {
    .name = "sweep",
    .usage =
        "Usage: gearrotor sweep FILE --param KEY --from A --to B --step S [--direction up|down|both]\n"
        "                       [--set KEY=VALUE ...] [--versus FILE2] [--versus-set KEY=VALUE ...]\n"
        "                       [--probe NAME] [--revs N] [--transient-revs N] [--section KIND]\n"
        "                       [--section-revs N] [--lyapunov REVS] [--lyapunov-step S] [--solver NAME]\n"
        "                       [--dt S] [--chunk N] [--method auto|simulate] [--jobs N] [--resume]\n"
        "                       [--out DIR] [--json] [--quiet]\n"
        "\n"
        "Sweep of the nonlinear time response over one study parameter: bifurcation-diagram data and the\n"
        "table of where the machine runs periodic, quasi-periodic or chaotic. Points continue from one\n"
        "another in fixed chunks (--chunk) that start from the static equilibrium, so results do not\n"
        "depend on scheduling. Per point: Poincare samples (stroboscopic, or the probe's maxima when the\n"
        "forcing has no common period), RMS, named peaks, K, lambda1 (--lyapunov), the label and its\n"
        "evidence. A failed point is reported with its value and time; the sweep goes on and exits 3.\n"
        "--revs and --transient-revs are per point, rounded up to whole forcing periods; --solver and --dt\n"
        "replace the study's solver section; --resume (with --out) reuses the chunks journalled in\n"
        "DIR.journal by a killed run; --json prints the points (label, period, lambda1, d2, k01, peaks,\n"
        "...). Details: docs/sweeps.md.\n"
        "\n",
    .options = sweep_options,
    .n_options = sizeof sweep_options / sizeof sweep_options[0],
    .trailer =
        "Examples:\n"
        "  gearrotor sweep examples/seed-baseline.yaml --param speed --from 2000 --to 8000 --step 100 \\\n"
        "      --revs 50 --transient-revs 200 --out sweep-baseline\n"
        "  gearrotor sweep examples/seed-baseline.yaml --param speed --from 2000 --to 8000 --step 250 \\\n"
        "      --versus-set gears.pinion.eccentricity=20um --out cmp\n",
    .min_files = 1,
    .max_files = 1,
    .binds = sweep_binds,
    .n_binds = sizeof sweep_binds / sizeof sweep_binds[0]};

static const gr_opt_id map_options[] = {
    GR_OPT_PARAM,        GR_OPT_FROM,           GR_OPT_TO,           GR_OPT_SWEEP_STEP, GR_OPT_MAP_SPEED_FROM,
    GR_OPT_MAP_SPEED_TO, GR_OPT_MAP_SPEED_STEP, GR_OPT_MAP_NAME,     GR_OPT_SET,        GR_OPT_PROBE,
    GR_OPT_REVS,         GR_OPT_TRANSIENT_REVS, GR_OPT_MAP_LYAPUNOV, GR_OPT_CHUNK,      GR_OPT_METHOD,
    GR_OPT_JOBS,         GR_OPT_RESUME,         GR_OPT_MAP_OUT,      GR_OPT_JSON,       GR_OPT_QUIET};

static const gr_cli_bind_t map_binds[] = {
    GR_BIND_TEXT(map_args_t, GR_OPT_PARAM, param),
    GR_BIND_TEXT(map_args_t, GR_OPT_FROM, from_text),
    GR_BIND_TEXT(map_args_t, GR_OPT_TO, to_text),
    GR_BIND_TEXT(map_args_t, GR_OPT_SWEEP_STEP, step_text),
    GR_BIND_DOUBLE_GIVEN(map_args_t, GR_OPT_MAP_SPEED_FROM, speed_from, have_speed_from),
    GR_BIND_DOUBLE_GIVEN(map_args_t, GR_OPT_MAP_SPEED_TO, speed_to, have_speed_to),
    GR_BIND_DOUBLE_GIVEN(map_args_t, GR_OPT_MAP_SPEED_STEP, speed_step, have_speed_step),
    GR_BIND_TEXT(map_args_t, GR_OPT_MAP_NAME, map_name),
    GR_BIND_TEXT(map_args_t, GR_OPT_PROBE, probe),
    GR_BIND_DOUBLE_GIVEN(map_args_t, GR_OPT_REVS, revs, have_revs),
    GR_BIND_DOUBLE_GIVEN(map_args_t, GR_OPT_TRANSIENT_REVS, transient, have_transient),
    GR_BIND_FLAG(map_args_t, GR_OPT_MAP_LYAPUNOV, lyapunov),
    GR_BIND_LONG_GIVEN(map_args_t, GR_OPT_CHUNK, chunk, have_chunk),
    GR_BIND_TEXT(map_args_t, GR_OPT_METHOD, method),
    GR_BIND_FLAG(map_args_t, GR_OPT_RESUME, resume),
    GR_BIND_TEXT(map_args_t, GR_OPT_MAP_OUT, out),
};

const gr_cli_spec_t gr_cli_map_spec = {
    .name = "map",
    .usage =
        "Usage: gearrotor map FILE --param KEY --from A --to B --step S [--speed-from RPM] [--speed-to RPM]\n"
        "                     [--speed-step RPM] [--set KEY=VALUE ...] [--probe NAME] [--revs N]\n"
        "                     [--transient-revs N] [--lyapunov] [--chunk N] [--method auto|simulate]\n"
        "                     [--jobs N] [--resume] [--out DIR] [--json] [--quiet]\n"
        "       gearrotor map FILE [--map NAME] [--set KEY=VALUE ...] [--jobs N] [--out DIR] [--json]\n"
        "\n"
        "State map: the steady state (period-N, quasi-periodic, chaotic) at every point of a grid of driver\n"
        "speed (the columns) against a second numeric study key (the rows), with the probe's RMS and, with\n"
        "--lyapunov, lambda1. Each row is a speed sweep at one value of KEY, so points continue along the\n"
        "speed within chunks (--chunk) that start from the static equilibrium, and the numbers do not "
        "depend\n"
        "on --jobs or on MPI ranks (mpirun -np N gearrotor map ...). The options are the study format's\n"
        "analyses.maps keys and are checked by the same rules; without --param the study's own map runs.\n"
        "Prints, per row, the states other than period-1 along the speed. --resume (with --out) reuses the\n"
        "chunks journalled in DIR.journal by a killed run. Details: docs/state-maps.md.\n"
        "\n",
    .options = map_options,
    .n_options = sizeof map_options / sizeof map_options[0],
    .trailer =
        "Examples:\n"
        "  gearrotor map examples/quick-review.yaml --param drive.torque --from 10 N*m --to 90 N*m \\\n"
        "      --step 20 N*m --speed-from 2000 --speed-to 8000 --speed-step 500 --out torque-map\n"
        "  gearrotor map examples/paper-helix-angle.yaml --jobs 2 --out helix-map\n",
    .min_files = 1,
    .max_files = 1,
    .binds = map_binds,
    .n_binds = sizeof map_binds / sizeof map_binds[0]};

static const gr_opt_id response_options[] = {
    GR_OPT_SPEED_FROM,     GR_OPT_SPEED_TO,       GR_OPT_RESPONSE_STEP,
    GR_OPT_RESPONSE_PROBE, GR_OPT_RESPONSE_GRADE, GR_OPT_FORCED_CSV,
    GR_OPT_FORCED_FIG,     GR_OPT_JSON,           GR_OPT_SET};

static const gr_cli_bind_t response_binds[] = {
    GR_BIND_DOUBLE_GIVEN(response_args_t, GR_OPT_SPEED_FROM, from, have_from),
    GR_BIND_DOUBLE_GIVEN(response_args_t, GR_OPT_SPEED_TO, to, have_to),
    GR_BIND_DOUBLE_GIVEN(response_args_t, GR_OPT_RESPONSE_STEP, step, have_step),
    GR_BIND_TEXT(response_args_t, GR_OPT_FORCED_CSV, csv),
    GR_BIND_TEXT(response_args_t, GR_OPT_FORCED_FIG, fig),
    GR_BIND_TEXT(response_args_t, GR_OPT_RESPONSE_GRADE, grade),
};

const gr_cli_spec_t gr_cli_response_spec = {
    .name = "response",
    .usage =
        "Usage: gearrotor response FILE --to RPM [--from RPM] [--step RPM] [--probe DOF ...] [--grade G]\n"
        "                          [--csv OUT.csv] [--fig BASE] [--json] [--set KEY=VALUE ...]\n"
        "\n"
        "Unbalance response of the linear model over a range of driver speeds: the steady-state solution of\n"
        "(K + i w (C + W G) - w^2 M) X = F at every speed W, with the model linearised as 'gearrotor modes'\n"
        "linearises it (mean mesh stiffness, bearings in contact; backlash and clearance do not enter).\n"
        "The unbalance is a test unbalance (API 684 practice) when --grade G or the study's\n"
        "analyses.response.unbalance gives one (--grade replaces the study's): with a grade, each gear\n"
        "gets e = G / its shaft's speed at the top of the operating range (ISO 21940-11); it enters this\n"
        "response only, never a time response. Otherwise it is the machine's own: the gears'\n"
        "eccentricity (as --set gears.GEAR.eccentricity=... changes it). Every gear with an e forces\n"
        "m e w^2, rotating with its shaft at that shaft's speed w. The two shafts of a gear pair turn at "
        "different speeds, so each\n"
        "shaft's unbalance is a component of its own frequency; the components are solved separately and\n"
        "superposed. Per probe and component: amplitude (m, 0-peak; rad for a tilt), phase (deg, in\n"
        "x(t) = A cos(w t + phase): a response lagging the force has a negative phase), the orbit ellipse's\n"
        "semi-axes (m) and whirl (forward: the way the component's shaft spins). Combined: the sum of the\n"
        "components' amplitudes, the peak |x(t)| reaches when their frequencies are incommensurate.\n"
        "Per component, every peak of the amplitude curve with its amplification factor by the half-power\n"
        "method of API 684: AF = N_c / (N2 - N1), N1 and N2 where the amplitude is peak / sqrt(2); a peak\n"
        "whose curve does not fall that far on both sides inside the range is reported without an AF.\n"
        "A study without either has nothing to respond to: give --grade G2.5, or an eccentricity with\n"
        "--set (example below).\n"
        "--to is required; --from defaults to 0 rpm.\n"
        "Details and formulas: docs/forced-response.md.\n"
        "\n",
    .options = response_options,
    .n_options = sizeof response_options / sizeof response_options[0],
    .trailer = "JSON: {\"speeds_rpm\", \"components\": [{\"shaft\", \"spin_ratio\"}], \"probes\": "
               "[{\"name\", \"unit\",\n"
               "\"peak\", \"orbit_peak\", \"max\": {\"speed_rpm\", \"amplitude\"}, \"components\": "
               "[{\"shaft\", \"amplitude\",\n"
               "\"phase_deg\", \"major\", \"minor\", \"whirl\", \"peaks\": [{\"speed_rpm\", \"amplitude\", "
               "\"n1_rpm\",\n"
               "\"n2_rpm\", \"af\", \"determined\"}]}]}]} (arrays over the speeds; SI: m or rad).\n"
               "\n"
               "Exit status: 0 success, 2 bad input or usage, 3 numerical failure, 4 I/O error.\n"
               "\n"
               "Example: gearrotor response examples/seed-baseline.yaml --from 0 --to 10000 --step 10 \\\n"
               "    --set gears.pinion.eccentricity=20um --set gears.wheel.eccentricity=20um \\\n"
               "    --probe pinion.x --probe wheel.x\n"
               "         gearrotor response examples/quick-review.yaml --to 9600 --step 10 --grade G2.5\n",
    .min_files = 1,
    .max_files = 1,
    .binds = response_binds,
    .n_binds = sizeof response_binds / sizeof response_binds[0]};

static const gr_opt_id frf_options[] = {
    GR_OPT_SPEED,      GR_OPT_FRF_IN,   GR_OPT_FRF_OUT,    GR_OPT_FRF_FROM,   GR_OPT_FRF_TO, GR_OPT_FRF_GRID,
    GR_OPT_FRF_POINTS, GR_OPT_FRF_KIND, GR_OPT_FORCED_CSV, GR_OPT_FORCED_FIG, GR_OPT_JSON,   GR_OPT_SET};

static const gr_cli_bind_t frf_binds[] = {
    GR_BIND_DOUBLE_GIVEN(frf_args_t, GR_OPT_SPEED, speed, have_speed),
    GR_BIND_TEXT(frf_args_t, GR_OPT_FRF_IN, in),
    GR_BIND_TEXT(frf_args_t, GR_OPT_FRF_OUT, out),
    GR_BIND_DOUBLE_GIVEN(frf_args_t, GR_OPT_FRF_FROM, from, have_from),
    GR_BIND_DOUBLE_GIVEN(frf_args_t, GR_OPT_FRF_TO, to, have_to),
    GR_BIND_TEXT(frf_args_t, GR_OPT_FRF_GRID, grid),
    GR_BIND_LONG(frf_args_t, GR_OPT_FRF_POINTS, points),
    GR_BIND_TEXT(frf_args_t, GR_OPT_FRF_KIND, kind),
    GR_BIND_TEXT(frf_args_t, GR_OPT_FORCED_CSV, csv),
    GR_BIND_TEXT(frf_args_t, GR_OPT_FORCED_FIG, fig),
};

const gr_cli_spec_t gr_cli_frf_spec = {
    .name = "frf",
    .usage =
        "Usage: gearrotor frf FILE --in DOF [--out DOF] [--speed RPM] [--from HZ] [--to HZ]\n"
        "                     [--grid log|linear] [--points N] [--kind receptance|mobility|accelerance]\n"
        "                     [--csv OUT.csv] [--fig BASE] [--json] [--set KEY=VALUE ...]\n"
        "\n"
        "Frequency response function of the linear model at one driver speed W: a unit harmonic force\n"
        "F e^{i w t} on DOF --in, the response X e^{i w t} at DOF --out, from\n"
        "(K + i w (C + W G) - w^2 M) X = F, with the model linearised as 'gearrotor modes' linearises it.\n"
        "Receptance H = X / F (m/N), mobility i w H ((m/s)/N), accelerance -w^2 H ((m/s^2)/N): magnitude "
        "and\n"
        "phase (deg) at every frequency of the grid. The damped natural frequencies at W (the modes of\n"
        "'gearrotor modes --speed W') are listed beside the curve's peaks, so a peak can be named by its "
        "mode.\n"
        "At W = 0 the matrices are symmetric and H from a to b equals H from b to a (reciprocity); at speed\n"
        "the gyroscopic term breaks it. Details: docs/forced-response.md.\n"
        "\n",
    .options = frf_options,
    .n_options = sizeof frf_options / sizeof frf_options[0],
    .trailer =
        "JSON: {\"speed_rpm\", \"in\", \"out\", \"kind\", \"unit\", \"f_hz\", \"magnitude\", \"phase_deg\", "
        "\"re\", \"im\",\n"
        "\"peaks\": [{\"f_hz\", \"magnitude\"}], \"modes\": [{\"number\", \"label\", \"f_hz\", \"fd_hz\", "
        "\"zeta\", \"whirl\"}]}\n"
        "\n"
        "Exit status: 0 success, 2 bad input or usage, 3 numerical failure, 4 I/O error.\n"
        "\n"
        "Example: gearrotor frf examples/seed-baseline.yaml --speed 3000 --in pinion.x --out wheel.x \\\n"
        "    --from 10 --to 3000 --points 600\n",
    .min_files = 1,
    .max_files = 1,
    .binds = frf_binds,
    .n_binds = sizeof frf_binds / sizeof frf_binds[0]};
static const gr_opt_id kv_options[] = {GR_OPT_SPEED_FROM, GR_OPT_SPEED_TO, GR_OPT_SPEED_STEP, GR_OPT_JSON,
                                       GR_OPT_SET};

static const gr_cli_bind_t kv_binds[] = {
    GR_BIND_DOUBLE_GIVEN(kv_args_t, GR_OPT_SPEED_FROM, from, have_from),
    GR_BIND_DOUBLE_GIVEN(kv_args_t, GR_OPT_SPEED_TO, to, have_to),
    GR_BIND_DOUBLE_GIVEN(kv_args_t, GR_OPT_SPEED_STEP, step, have_step),
};

const gr_cli_spec_t gr_cli_kv_spec = {
    .name = "kv",
    .usage = "Usage: gearrotor kv FILE [--from RPM] [--to RPM] [--step RPM] [--json] [--set KEY=VALUE ...]\n"
             "\n"
             "Dynamic factor K_v of every gear mesh by ISO 6336-1:2019 method B against the driver speed,\n"
             "under the study's drive torque: the resonance speed n_E1 (N_ref, in rpm of the mesh's driving\n"
             "gear), the resonance ratio N, its range (subcritical, main resonance, intermediate,\n"
             "supercritical) and K_v. The reduced mass comes from the gears' own polar inertias.\n"
             "\n",
    .options = kv_options,
    .n_options = sizeof kv_options / sizeof kv_options[0],
    .trailer = "The range defaults to 0 to 1.6 n_E1 in 100 steps. Assumed (the study has no keys for them):\n"
               "ISO 1328-1:2013 accuracy grade 6, application factor K_A = 1, running-in of case-hardened\n"
               "steel, no tip relief (docs/kv-iso6336.md).\n"
               "\n"
               "Exit status: 0 success, 2 bad input or usage, 3 numerical failure, 4 I/O error.\n"
               "\n"
               "Example: gearrotor kv examples/seed-baseline.yaml --from 500 --to 9000 --step 500\n",
    .min_files = 1,
    .max_files = 1,
    .binds = kv_binds,
    .n_binds = sizeof kv_binds / sizeof kv_binds[0]};

static const gr_opt_id ucs_options[] = {GR_OPT_UCS_FROM, GR_OPT_UCS_TO,  GR_OPT_UCS_POINTS, GR_OPT_UCS_COUNT,
                                        GR_OPT_UCS_CSV,  GR_OPT_UCS_FIG, GR_OPT_JSON,       GR_OPT_SET};

static const gr_cli_bind_t ucs_binds[] = {
    GR_BIND_DOUBLE_GIVEN(ucs_args_t, GR_OPT_UCS_FROM, from, have_from),
    GR_BIND_DOUBLE_GIVEN(ucs_args_t, GR_OPT_UCS_TO, to, have_to),
    GR_BIND_LONG(ucs_args_t, GR_OPT_UCS_POINTS, points),
    GR_BIND_LONG(ucs_args_t, GR_OPT_UCS_COUNT, count),
    GR_BIND_TEXT(ucs_args_t, GR_OPT_UCS_CSV, csv),
    GR_BIND_TEXT(ucs_args_t, GR_OPT_UCS_FIG, fig),
};

const gr_cli_spec_t gr_cli_ucs_spec = {
    .name = "ucs",
    .usage =
        "Usage: gearrotor ucs FILE [--from N/M] [--to N/M] [--points P] [--count C] [--csv OUT.csv]\n"
        "                     [--fig BASE] [--json] [--set KEY=VALUE ...]\n"
        "\n"
        "Undamped critical-speed map (API 684): the critical speeds of the machine against the stiffness of\n"
        "its bearings. At each stiffness k of the range every bearing's radial stiffness is set to k in "
        "both\n"
        "directions (no cross-coupling; its axial, tilt and torsional stiffness stay the study's), damping "
        "is\n"
        "removed, and the speeds W where a mode whirls at the shaft's speed are solved for directly, with\n"
        "gyroscopics: K(k) phi = w^2 (M - i G / r) phi, w = r W, r the shaft's speed over the driver's. "
        "Kept:\n"
        "lateral and coupled modes that do not whirl backward (forward, mixed or planar), the lowest C.\n"
        "Every shaft's own 1X is solved: on a gear pair the driven shaft turns at z1/z2 of the driver, so "
        "its\n"
        "unbalance meets the modes at other driver speeds. The bearings' own in-contact stiffness is "
        "printed\n"
        "and drawn across the map: where the curves cross it are the undamped criticals of the machine as\n"
        "built. Left of the map the criticals are the rigid rotor bouncing and rocking on its bearings; "
        "right\n"
        "of it they tend to the shaft's frequencies on rigid (pinned) supports. Speeds are driver rpm.\n"
        "Details and formulas: docs/forced-response.md, 'Undamped critical-speed map'.\n"
        "\n",
    .options = ucs_options,
    .n_options = sizeof ucs_options / sizeof ucs_options[0],
    .trailer =
        "JSON: {\"study\", \"k_n_per_m\", \"bearings\": [{\"name\", \"kxx\", \"kyy\"}], \"shafts\": "
        "[{\"shaft\", \"order\",\n"
        "\"criticals\": [{\"number\", \"speed_rpm\", \"f_hz\", \"kind\", \"whirl\"}] (arrays over k), "
        "\"at_bearings\": [{\"speed_rpm\",\n"
        "\"kind\", \"whirl\"}]}]} (at_bearings: at the bearings' own stiffness; null where fewer "
        "criticals).\n"
        "\n"
        "Exit status: 0 success, 2 bad input or usage, 3 numerical failure, 4 I/O error.\n"
        "\n"
        "Example: gearrotor ucs examples/seed-baseline.yaml --from 1e6 --to 1e11 --points 51 --fig ucs\n",
    .min_files = 1,
    .max_files = 1,
    .binds = ucs_binds,
    .n_binds = sizeof ucs_binds / sizeof ucs_binds[0]};
