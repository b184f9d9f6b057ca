# Sweeps for the MPI, journal and resume tests (tests/cli/mpi_identical.sh, resume_identical.sh): the
# report-smoke system with several small chunks (a speed sweep and a study-key sweep) and cheap other analyses.
# The seed paper's helical-gear flexible-rotor-bearing system (docs/paper.md), baseline case:
# two parallel 300 mm shafts, a 40/50-tooth helical pair at mid-span, two bearings per shaft with
# the paper's radial clearance, backlash and time-varying stiffness in the mesh.
# Every value the paper does not state is marked "assumed" with the reason beside it.
study:
  name: mpi-smoke
  title: "Helical gear pair on flexible shafts, L = 300 mm (seed paper baseline)"

materials:
  - name: steel
    youngs_modulus: 211 GPa     # assumed: the paper names no material; common rotor steel (Friswell)
    shear_modulus: 81.2 GPa     # assumed: same steel, nu = 0.3
    density: 7810 kg/m^3        # assumed: same steel

shafts:
  - name: driver
    element_length: 100 mm      # coarse: a fast end-to-end test
    segments:
      - length: 300 mm          # paper: L = 300 mm
        outer_diameter: 20 mm   # paper: D = 20 mm
        material: steel         # assumed: solid steel shaft
  - name: driven
    element_length: 100 mm      # coarse: a fast end-to-end test
    segments:
      - length: 300 mm          # assumed: the paper gives one shaft geometry; the driven shaft is taken equal
        outer_diameter: 20 mm   # assumed: as the driver shaft
        material: steel

gears:
  - name: pinion
    shaft: driver
    position: 150 mm            # assumed: mid-span (the paper does not place the gears)
    teeth: 40                   # paper
    normal_module: 3 mm         # paper
    helix_angle: 20 deg         # paper
    hand: right                 # assumed: the paper gives no hands; pinion right, wheel left (they must differ)
    pressure_angle: 20 deg      # assumed alpha_n = 20 deg (standard rack). The paper's alpha_t = 20 deg and
                                # r_b = 57.3 mm cannot both hold; with alpha_n = 20 deg, alpha_t = 21.17 deg
                                # and the base radius is derived (59.54 mm), so base_radius is not given here.
    face_width: 20 mm           # assumed: as docs/validation.md section 1.4
    mass: 1.82 kg               # paper; inertias follow from the pitch-circle annulus (default)
  - name: wheel
    shaft: driven
    position: 150 mm            # assumed: mid-span
    teeth: 50                   # paper
    normal_module: 3 mm         # paper
    helix_angle: 20 deg         # paper
    hand: left                  # assumed: opposite to the pinion
    pressure_angle: 20 deg      # assumed alpha_n = 20 deg; derived r_b = 74.43 mm, not the paper's 71.6 mm
    face_width: 20 mm           # assumed: as the pinion
    mass: 2.13 kg               # paper

bearings:
  - name: driver-left
    shaft: driver
    position: 0 mm              # assumed: bearings at the shaft ends
    law: clearance-radial       # paper: piecewise-linear clearance law; assumed: on the radial distance |(x, y)|
                                # (a bearing's play is round), not per axis (clearance-axes is the paper's literal form)
    clearance: 10 um            # paper: c_b
    contact_stiffness: 1e8 N/m  # paper: k_b, the stiffness once the clearance is taken up
    stiffness: 1e8 N/m          # paper: k_b, both radial directions (the in-contact stiffness of the linear analyses)
    axial_stiffness: 1e8 N/m    # assumed: one locating bearing per shaft carries the axial mesh force
  - name: driver-right
    shaft: driver
    position: 300 mm            # assumed: shaft end
    law: clearance-radial       # paper (as driver-left)
    clearance: 10 um            # paper: c_b
    contact_stiffness: 1e8 N/m  # paper: k_b
    stiffness: 1e8 N/m          # paper: k_b (linear analyses)
  - name: driven-left
    shaft: driven
    position: 0 mm              # assumed: shaft end
    law: clearance-radial       # paper (as driver-left)
    clearance: 10 um            # paper: c_b
    contact_stiffness: 1e8 N/m  # paper: k_b
    stiffness: 1e8 N/m          # paper: k_b (linear analyses)
    axial_stiffness: 1e8 N/m    # assumed: locating bearing of the driven shaft
  - name: driven-right
    shaft: driven
    position: 300 mm            # assumed: shaft end
    law: clearance-radial       # paper (as driver-left)
    clearance: 10 um            # paper: c_b
    contact_stiffness: 1e8 N/m  # paper: k_b
    stiffness: 1e8 N/m          # paper: k_b (linear analyses)
  # Bearing damping and tilting stiffness are 0: assumed, the paper's Rayleigh damping covers dissipation.

meshes:
  - name: mesh
    driver: pinion
    driven: wheel
    position_angle: 0 deg       # assumed: wheel centre along +x from the pinion centre
    stiffness: 3.85e8 N/m       # assumed: ISO 6336 mean mesh stiffness c_gamma_alpha b (docs/validation.md section 1.4)
    # assumed: contact-line variation of the helical pair (docs/validation.md section 1.4) with uniform
    # stiffness per unit contact length: k_m = k0 (1 + 2 sum_n s_n cos(n w_m t - phi_n)),
    # s_n = sinc(n eps_a) sinc(n eps_b) (sign kept), sinc(x) = sin(pi x)/(pi x), phi_n = pi n (eps_a + eps_b),
    # eps_a = 1.585, eps_b = 0.726, so cos = 2 k0 s_n cos(phi_n), sin = 2 k0 s_n sin(phi_n) with k0 = 3.85e8 N/m:
    #   n = 1: s_n = -0.064408, 2|s_n| = 0.1288;  n = 2: s_n = 0.011078, 0.0222;  n = 3: s_n = 0.003612, 0.0072
    # (t = 0 where the validation formula puts tau = 0; the paper gives no phase).
    stiffness_harmonics:
      - {cos: -2.7747e7 N/m, sin: -4.1106e7 N/m}   # n = 1, |a + ib| = 0.1288 k0
      - {cos: -3.1900e6 N/m, sin: 7.9113e6 N/m}    # n = 2, 0.0222 k0
      - {cos: -2.7198e6 N/m, sin: 5.8109e5 N/m}    # n = 3, 0.0072 k0
    backlash: 40 um             # paper: l_b, half the total backlash
    damping_ratio: 0.1          # paper: c_m = 0.1 of critical (2 zeta sqrt(k0 m_e))
    # transmission_error: none, assumed 0: the paper writes e_m in the mesh deflection but gives no value.
    center_distance: 143.664 mm # r_p1 + r_p2 = 63.851 + 79.813 mm, stated as a cross-check

drive:
  shaft: driver
  position: 0 mm                # assumed: motor at the driver shaft's start
  torque: 50 N*m                # assumed: the paper gives no torque; load torque balances it through the ratio
  harmonics: [{amplitude: 2 N*m, order: 40}]  # a small ripple at the mesh order (the least period stays one
                                              # mesh period, so the shot orbits cost what they did): the ranks
                                              # must agree on ripple forcing too, and the report lists it

operating:
  speed: 3000 rpm               # paper: a periodic state of its Table 3
  range: [2000 rpm, 8000 rpm]   # paper: bifurcation range

model:
  beam: euler-bernoulli         # paper
  rotary_inertia: true          # assumed: standard for rotor models
  gyroscopic: true              # assumed: standard for rotor models
  rayleigh_alpha: 0.1 1/s       # paper
  rayleigh_beta: 1e-5 s         # paper
  gravity: 9.81 m/s^2           # assumed: horizontal shafts, gravity along -y

solver:
  method: rk4                   # assumed: the paper's RK4 at h = 1e-5 s is far beyond its stability limit on
                                # this mesh with the paper's Rayleigh beta (gearrotor reports the limit);
                                # Newmark-beta, the paper's cross-check, is implicit and steps through contact.
  step: 5e-6 s                  # paper: h = 1e-5 s (20 steps per mesh period at 6000 rpm)
  rtol: 1e-6                    # assumed: default, for the adaptive solvers (--solver arkode-imex, cvode-bdf)
  atol: 1e-12                   # assumed: default (SI: m, m/s)

simulate:
  transient_revs: 200           # assumed: default; the paper says only "after transients die out"
  revs: 100                     # assumed: default; recorded driver revolutions
  samples_per_rev: 64           # assumed: default

reference:
  shaft_stiffness:              # paper, Table 2 (L = 300 mm); printed beside the model's own value
    driver: 2.61e7 N/m
    driven: 2.61e7 N/m

render: {size: [160, 90], frames: 2, fps: 2}

analyses:
  modes: {count: 2}
  sweeps:
    # Short records: these tests compare files and chunk bookkeeping, not labels. The speed sweep keeps
    # method auto, so the shooting path is what the ranks and threads must agree on; the clearance
    # sweep integrates every point.
    - {name: speed, from: 2000 rpm, to: 3500 rpm, step: 500 rpm, revs: 3, transient_revs: 3, chunk: 1}
    - {name: clearance, param: bearings.driver-left.clearance, values: [5 um, 20 um], revs: 3,
       transient_revs: 3, method: simulate, chunk: 1}
  maps:
    # One-point chunks, so that the ranks share each row (rank 0 reports 3000 rpm second); simulated, as
    # the speed sweep already takes the shooting path across the ranks.
    - {name: torque, param: drive.torque, values: [30 N*m, 60 N*m], revs: 3, transient_revs: 3, chunk: 1,
       method: simulate, speed: {from: 2000 rpm, to: 3500 rpm, step: 500 rpm}}

variants:
  - name: long-shaft
    set: {shafts.driver.segments.0.length: 400 mm}

criteria:
  - {kind: no_chaos, from: 2000 rpm, to: 3500 rpm}   # the speed sweep's span: a criterion fails where its sweep does not reach
