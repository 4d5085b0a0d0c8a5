# DTMB 5415 (US Navy destroyer research hull), full scale, from the shared closed STL mesh.
# T = 6.15 m, KG 7.555 m -> GMt 1.95 m (SIMMAN 2014); kxx 6.932 m (seed 002).
# Damage after seed 002: two midship compartments on the starboard side open to the sea (their
# exact geometry is not in the seeds; here starboard halves of the hull between 61.6 and 81.6 m,
# double bottom 1.0 m up to 10.5 m, below the main deck (10.7-11.0 m amidships)).
schema_version: 1
name: dtmb5415
hull:
  mesh: {file: ../../shared/hulls/dtmb5415.stl, scale: 1.0, translate: [0.0, 0.0, 0.0]}
  panel_size: 2.0
loading:
  draft: 6.15
  trim: 0.0
  kg: [7.0, 7.555, 8.0, 8.5]
  radii_of_gyration: {roll: 6.932, pitch: 36.0, yaw: 36.0}
compartments:
  - {name: comp_aft, hull_bounded: {x: [61.6, 71.6], z: [1.0, 10.5], y: [-11.0, 0.0]}, permeability: 0.95}
  - {name: comp_fwd, hull_bounded: {x: [71.6, 81.6], z: [1.0, 10.5], y: [-11.0, 0.0]}, permeability: 0.95}
openings:
  - name: damage
    res14: {x_centre: 71.6, side: starboard}
    discharge_coefficient: 0.6
seaway:
  spectrum: jonswap
  gamma: 3.3
  hs: [2.0, 3.0, 4.0]
  tp: 4*sqrt(hs)
simulation:
  time_step: 0.2              # s (Runge–Kutta–Nyström). Twice the default 0.1 s, verified for this
                              # ship: tests/test_dtmb5415_time_step.py (against 0.025 s) and its res14
                              # matrix at 0.1 and 0.2 s (README, "What users run")
