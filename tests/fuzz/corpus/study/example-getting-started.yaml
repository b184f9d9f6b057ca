# A first study: one steel shaft, one disk in the middle, a bearing at each end.
# Load it with `gearrotor check examples/getting-started.yaml`. Values take units ("300 mm", "3000 rpm");
# a bare number is SI. docs/study-format.md lists every key.
study:
  name: getting-started                # the report folder's name; defaults to the file name
  title: "Getting started: a Jeffcott-like rotor"

# Materials are named once and referred to by name.
materials:
  - name: steel
    youngs_modulus: 210 GPa            # assumed: generic structural steel
    poisson_ratio: 0.3                 # assumed: generic steel (or give shear_modulus instead)
    density: 7850 kg/m^3               # assumed: generic steel

# A shaft is a chain of segments laid end to end from position 0.
shafts:
  - name: rotor
    element_length: 25 mm              # assumed: fine enough for the first few modes
    segments:
      - length: 500 mm                 # assumed: tutorial geometry
        outer_diameter: 25 mm          # assumed: tutorial geometry
        material: steel

# A rigid disk, here given by geometry; mass and inertias are computed from it.
disks:
  - name: flywheel
    shaft: rotor
    position: 250 mm                   # assumed: mid-span, the classic Jeffcott layout
    outer_diameter: 200 mm             # assumed: tutorial geometry
    width: 25 mm                       # assumed: tutorial geometry
    material: steel                    # inner_diameter defaults to the shaft diameter here (25 mm)

# Linear bearings; "stiffness" sets kxx = kyy.
bearings:
  - name: left
    shaft: rotor
    position: 0 mm                     # assumed: at the shaft end
    stiffness: 5e7 N/m                 # assumed: a typical rolling-element bearing
    axial_stiffness: 5e7 N/m           # assumed: this bearing locates the shaft axially
  - name: right
    shaft: rotor
    position: 500 mm                   # assumed: at the other end
    stiffness: 5e7 N/m                 # assumed: as the left bearing

operating:
  speed: 3000 rpm                      # assumed: tutorial operating point
  range: [0.5 rev/s, 10000 rpm]        # assumed: range for the Campbell diagram (any speed unit works)

model:
  beam: euler-bernoulli                # default; timoshenko adds shear deformation
  rayleigh_alpha: 0 1/s                # assumed: no proportional damping in the tutorial
  rayleigh_beta: 1e-5 s                # assumed: light stiffness-proportional damping
