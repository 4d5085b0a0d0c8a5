# Box barge L x B x D = 100 x 20 x 10 m at T = 5 m: the exact references of references.md.
schema_version: 1
name: box-barge
description: Rectangular barge with a full-breadth midship compartment and a Res.14 opening.
environment: {water_density: 1025.0, gravity: 9.81}
hull:
  box: {length: 100.0, breadth: 20.0, depth: 10.0}
  panel_size: 2.5
loading:
  displacement: 10250.0          # t  (T = 5 m)
  lcg: 50.0                      # m from AP
  kg: [5.0, 6.0, 7.0, 8.0]       # m
  radii_of_gyration: {roll: 7.0, pitch: 25.0, yaw: 25.0}
compartments:
  - {name: midship, box: {x: [40.0, 60.0], y: [-10.0, 10.0], z: [0.0, 10.0]}, permeability: 1.0}
openings:
  - name: damage
    res14: {x_centre: 50.0, side: starboard}
    discharge_coefficient: 0.6
seaway:
  spectrum: jonswap
  gamma: 3.3
  hs: [1.0, 2.0, 3.0, 4.0]
  tp: 4*sqrt(hs)
simulation:
  duration: 1800
  time_step: 0.1              # s (Runge–Kutta–Nyström; verified against 0.05 and 0.025 s in the tests)
  realisations: 10
