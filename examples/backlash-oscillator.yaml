# A spur gear pair reduced to the single-DOF gear-backlash oscillator of Comparin & Singh (J. Sound Vib.
# 134(2), 1989) and Kahraman & Singh (J. Sound Vib. 142(1), 1990):
#   m_e d'' + c d' + k f(d) = F_m + F_a cos(W t),   f the dead zone of half-width b,
# with d = r_b1 th1 - r_b2 th2 the mesh deflection, m_e = 1 / (r_b1^2/I1 + r_b2^2/I2), F_m = T / r_b1 and,
# from a load-torque ripple A cos(W t) on the wheel, F_a = m_e r_b2 A / I2 (docs/validation.md section 2.6).
# While the teeth stay in contact the oscillator is linear; they separate only in a band of speeds around
# the mesh resonance, whose edges have a closed form. `gearrotor run` sweeps the speed across it: see the
# report's "Tooth separation" figure, and data/gear_loads.csv. tests/data/backlash-oscillator.yaml is the
# same machine without the analyses; tests/validation/test_backlash_band.c checks it against the closed
# form, and checks that both files hold the same machine.
#
# Everything that is not the oscillator is removed or pushed far away:
# - spur gears, a constant mesh stiffness (no stiffness_harmonics) and no transmission_error: the mesh
#   force is k f(d) + c d' and nothing else excites at the mesh frequency;
# - each gear sits on a bearing at its own node, so the lateral and tilting modes (3.5 kHz and up) are
#   more than 20 times the mesh mode (146 Hz) and the bearings' compliance in series with the mesh
#   (k / k_b = 2e-4 per gear) lowers it by only 2e-4;
# - 10 mm stubs of 50 mm shaft: they turn with their gears (torsion at 89 kHz); their polar inertia
#   (4.8e-5 kg m^2) is counted in I1 and I2;
# - drive and load act at the gears' nodes; no unbalance, no gravity, no Rayleigh damping, no gyroscopic
#   terms (they touch only the tilting modes): the mesh damper is the only damping.
study:
  name: backlash-oscillator
  title: "Gear-backlash oscillator under load-torque ripple: the no-impact band"

materials:
  - {name: steel, youngs_modulus: 211 GPa, shear_modulus: 81.2 GPa, density: 7810 kg/m^3}

shafts:
  - name: driver
    segments:
      - {length: 10 mm, outer_diameter: 50 mm, material: steel}
  - name: driven
    segments:
      - {length: 10 mm, outer_diameter: 50 mm, material: steel}

# The inertias stand for each gear with the rotor of its motor or brake on it (a 200 mm, 10 kg disk
# and a 283 mm, 40 kg one): they put the mesh mode at 146 Hz.
gears:
  - {name: pinion, shaft: driver, position: 0 mm, teeth: 20, normal_module: 4 mm, face_width: 20 mm,
     mass: 10 kg, polar_inertia: 0.05 kg*m^2, diametral_inertia: 0.03 kg*m^2}
  - {name: wheel, shaft: driven, position: 0 mm, teeth: 40, normal_module: 4 mm, face_width: 20 mm,
     mass: 40 kg, polar_inertia: 0.4 kg*m^2, diametral_inertia: 0.21 kg*m^2}

bearings:
  - {name: pinion-bearing, shaft: driver, position: 0 mm, stiffness: 1e11 N/m, axial_stiffness: 1e11 N/m,
     tilting_stiffness: 1e8 N*m/rad}
  - {name: wheel-bearing, shaft: driven, position: 0 mm, stiffness: 1e11 N/m, axial_stiffness: 1e11 N/m,
     tilting_stiffness: 1e8 N*m/rad}

# k = 2e7 N/m, zeta = 0.05, b = 50 um (back-flank contact would need 2 b more travel than separation).
meshes:
  - {name: mesh, driver: pinion, driven: wheel, stiffness: 2e7 N/m, damping_ratio: 0.05, backlash: 50 um}

# F_m = 7.5 N m / r_b1 = 199.5 N (F_m / k = 10.0 um). The load torque balances the drive through the
# ratio (15 N m); its ripple of 11 N m at 1 x the wheel's speed gives F_a = 48.8 N, F_m / F_a = 4.09, so
# the teeth separate for 0.878 < r < 1.104 (r = wheel speed / w_n): 15442 to 19402 rpm of the driver.
drive:
  shaft: driver
  position: 0 mm
  torque: 7.5 N*m

load:
  shaft: driven
  position: 0 mm
  harmonics:
    - {amplitude: 11 N*m, phase: 0 deg, order: 1}

operating:
  speed: 17500 rpm
  range: [12000 rpm, 24000 rpm]

model:
  gyroscopic: false
  rayleigh_alpha: 0 1/s
  rayleigh_beta: 0 s
  gravity: 0 m/s^2

# RK4 on the reduced model: its limit here is 2.85e-5 s (the axial and radial modes at 15.8 kHz); 5e-6 s
# is some 1300 steps per forcing cycle.
solver:
  method: rk4
  step: 5e-6 s

# The ripple's period is 2 driver revolutions: 100 revolutions of transient are 50 of its cycles, in
# which a free transient at zeta = 0.05 decays to e^-14 or less (r up to 1.13).
simulate:
  transient_revs: 100
  revs: 20
  samples_per_rev: 64

# The driver speed, not the wheel's, is swept, upward, each point continued from the one before (one
# chunk) and every transient integrated: a slow sweep up. The teeth separate from 15500 to 19250 rpm on
# this grid; the closed form says 15442 to 19402 rpm. A start from rest at each point (chunk: 1) finds
# the impact motion from 15225 rpm already, and a sweep down (`gearrotor sweep --direction down`) keeps
# it down to 12750 rpm: below the band the two motions coexist, the jump of docs/validation.md
# section 2.6. `gearrotor run` takes about 7 s on one core.
analyses:
  modes: {count: 3}
  sweeps:
    - {name: speed, from: 12000 rpm, to: 24000 rpm, step: 250 rpm, chunk: 100, method: simulate}
