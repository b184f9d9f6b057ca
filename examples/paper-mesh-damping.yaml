# The seed paper's mesh-damping study (+50 %, its claim: chaotic intervals -30 %), on the fine model of examples/seed-baseline.yaml:
# 25 mm elements (156 DOF), integrated on its reduced (Craig-Bampton) model (solver.reduction: auto, 74
# coordinates) by the paper's RK4 at 2.5e-6 s, inside that model's stability limit of 2.94e-6 s.
# The coarse mesh (100 mm elements, 60 DOF; its modes above 12 kHz are 17 % off, docs/paper-table3.md)
# stays for exploration: --set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm
# Every value the paper does not state is marked "assumed" with the reason beside it.
# The claim is about chaotic widths, so the study assumes a transmission error (the meshes section says why):
# without one the machine is period-1 at every speed and damping. Beside the base-against-variant sweep it maps
# speed against the damping ratio (docs/state-maps.md); docs/paper-table3.md ("The paper's route") compares.
# Run: gearrotor run examples/paper-mesh-damping.yaml -o out --jobs 2   (about 6 min on a 2-core AMD EPYC
# machine: 319 s wall, 404 s CPU at commit 0410b10 with the sweep from 4000 rpm; the 8 points below it, added
# since, are period-1 and come from shot orbits).
study:
  name: paper-mesh-damping
  title: "Seed paper: mesh damping +50 % (0.1 -> 0.15 of critical)"

materials:
  - name: steel
    youngs_modulus: 211 GPa     # assumed: the paper names no material; common rotor steel (Friswell)
    shear_modulus: 81.2 GPa     # assumed: same steel, nu = 0.3
    density: 7810 kg/m^3        # assumed: same steel

shafts:
  - name: driver
    element_length: 25 mm       # assumed: the fine model, 12 elements over 300 mm (as examples/seed-baseline.yaml);
                                # 100 mm (3 elements, 60 DOF) is the coarse mesh for exploration, see the header
    segments:
      - length: 300 mm          # paper: L = 300 mm
        outer_diameter: 20 mm   # paper: D = 20 mm
        material: steel         # assumed: solid steel shaft
  - name: driven
    element_length: 25 mm       # assumed: as the driver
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
    transmission_error:         # assumed: the paper writes e_m in the mesh deflection but gives no value; 20 um of
                                # first harmonic is the smallest amplitude of docs/paper-table3.md's TE map (0, 5,
                                # 10, 15, 20 um) at which chaotic bands lie between periodic ones, as in the paper;
                                # without it the system is period-1 at every speed, angle and damping
      harmonics: [{cos: 20 um, sin: 0 um}]
    center_distance: 143.664 mm # r_p1 + r_p2 = 63.851 + 79.813 mm, stated as a cross-check

drive:
  shaft: driver
  position: 0 mm                # assumed: motor at the driver shaft's start
  torque: 50 N*m                # assumed: the paper gives no torque; load torque balances it through the ratio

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
  method: rk4                   # paper: RK4. On the reduced fine model its stability limit is 2.94e-6 s (5.37e-6 s
                                # with 400 mm shafts; its highest mode is 151 kHz); on the full fine model 1.7e-7 s
  step: 2.5e-6 s                # assumed: a quarter of the paper's 1e-5 s, below that limit (the paper's is above it;
                                # on the coarse mesh, whose limit is 8.5e-6 s, this step is also what runs)
  reduction: auto               # assumed: default; the time response and the shooting run on the Craig-Bampton
                                # model, checked to 0.5 % against the full one up to 3 x the top mesh frequency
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

render:
  size: [960, 540]              # assumed: report size
  frames: 24

analyses:
  sweeps:
    - name: speed
      from: 2000 rpm            # paper: the bifurcation range (the criteria judge all of it)
      to: 8000 rpm
      step: 250 rpm             # assumed: coarse enough for the comparison
      revs: 100                 # assumed: recorded revolutions per point
      transient_revs: 200       # assumed: enough for the lightly damped modes to settle
  maps:
    - name: damping
      param: meshes.mesh.damping_ratio
      values: [0.05, 0.1, 0.15, 0.2]   # paper: 0.1 and +50 % (0.15); assumed: 0.05 and 0.2 either side
      speed: {from: 4000 rpm, to: 8000 rpm, step: 250 rpm}
      revs: 100
      transient_revs: 200

variants:
  - name: damping-plus-50       # paper: c_m increased by 50 %
    set: {meshes.mesh.damping_ratio: 0.15}

criteria:
  - {kind: no_chaos}            # no chaotic band in the operating range
  - {kind: no_contact_loss}     # the teeth stay in contact on the drive flank
