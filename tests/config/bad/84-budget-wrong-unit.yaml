# expect: 48:11 'mm' is a length, not an amount of data
study:
  name: getting-started                # the report folder's name; defaults to the file name
  title: "Getting started: a Jeffcott-like rotor"

materials:
  - name: steel
    youngs_modulus: 210 GPa            # assumed: generic structural steel
    poisson_ratio: 0.3                 # assumed: generic steel (or give shear_modulus instead)
    density: 7850 kg/m^3               # assumed: generic steel

shafts:
  - name: rotor
    element_length: 25 mm              # assumed: fine enough for the first few modes
    segments:
      - length: 500 mm                 # assumed: tutorial geometry
        outer_diameter: 25 mm          # assumed: tutorial geometry
        material: steel

disks:
  - name: flywheel
    shaft: rotor
    position: 250 mm                   # assumed: mid-span, the classic Jeffcott layout
    outer_diameter: 200 mm             # assumed: tutorial geometry
    width: 25 mm                       # assumed: tutorial geometry
    material: steel                    # inner_diameter defaults to the shaft diameter here (25 mm)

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
budget:
  memory: 2 mm
