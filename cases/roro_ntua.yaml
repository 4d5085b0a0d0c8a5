# Ro-Ro ferry after the NTUA model of Papanikolaou et al. (seed 001, references.md).
# Seed 001 Tables 1-3 (OCR drops zeros: "11. m" is 110 m, "-1,32.75" is -1,302.75 t):
#   Lpp 110 m, B 17.2 m, depth to the bulkhead deck 6.6 m, intact draft amidships 4.781 m
#   (trim 0.192 m aft), displacement 4538.56 t, KG 6.914 m, GM fluid 1.958 m, KMT 8.982 m,
#   TPcm 14.7; damaged: engine room 1302.75 t of water (LCB 39.64 m, VCB 3.62 m) and auxiliary
#   engine room 836.5 t (LCB 52.97 m, VCB 3.77 m), permeability 0.95.
# No lines plan survives: the hull is the parametric ro-ro family with Cb 0.49 (4538.56 t at
# 4.781 m). Its LCB lies at 49.4 m, aft of the model's LCG 51.832 m, so the case floats it on
# an even keel (trim 0) rather than copy an LCG that belongs to another hull.
# The model's flare (TPcm 14.7 intact against 13.6 here, and a damaged KMT of 9.166 m above the
# intact 8.982 m although the flooded rooms lose waterplane) is given to the ends above the
# waterline: flare_fullness 0.12 over 1.8 m fills the plan out toward the bulkhead deck, leaving
# Cb, the midship section and the design waterplane unchanged; it is the value that brings the
# damaged KMT to 9.159 m and GM to 2.245 m (Table 3: 9.166 m, 2.252 m). The intact KMT stays
# 8.590 m (GM 1.676 m against 1.958 m): the design waterplane of this family is not the model's.
# Rooms of Table 3's flooded volumes across the full breadth would sink the hull below the
# bulkhead deck; they are sized instead as 12 m wide (wing tanks outboard, as the model's
# damaged TPcm 12.5 shows the rooms do not span the waterplane), 13 m and 10 m long, over a
# 1.0 m double bottom, the engine room centred near Table 3's 39.6 m. Damaged (lost buoyancy,
# vehicle deck dry): draft 5.67 m (Table 3: FP 5.768 m, AP 6.44 m), GZ 0.31 m at 10 deg. The
# vehicle deck space runs above the bulkhead deck to a 5 m high upper deck; the Res.14 opening
# is centred on the bulkhead between the two rooms and reaches B/5 = 3.44 m inboard, into both
# rooms, and upward into the vehicle deck.
schema_version: 1
name: roro-ntua
description: NTUA Ro-Ro (seed 001), engine room and auxiliary engine room open to the sea.
environment: {water_density: 1025.0, gravity: 9.81, water_depth: .inf}
hull:
  parametric:
    length_bp: 110.0
    breadth: 17.2
    depth: 11.6                  # upper deck: bulkhead deck 6.6 m + vehicle space 5.0 m
    draft: 4.781
    block_coefficient: 0.49
    midship_coefficient: 0.95
    parallel_midbody: 0.25
    stem_rake: 25.0
    transom_immersion: 0.25
    flare_fullness: 0.12         # ends flare out above T (see the note above)
    flare_height: 1.8            # m above T: the flare is complete at the bulkhead deck
  panel_size: 1.5
loading:
  displacement: 4538.56          # t
  trim: 0.0                      # deg: G over the hull's LCB (see the note above)
  kg: {start: 6.0, stop: 7.5, step: 0.5}
  radii_of_gyration: {roll: 6.2, pitch: 26.0, yaw: 26.0}
compartments:
  - name: engine_room
    hull_bounded: {x: [33.1, 46.1], z: [1.0, 6.6], y: [-6.0, 6.0]}
    permeability: 0.95
  - name: aux_engine_room
    hull_bounded: {x: [46.1, 56.1], z: [1.0, 6.6], y: [-6.0, 6.0]}
    permeability: 0.95
  - name: vehicle_deck
    hull_bounded: {x: [4.0, 100.0], z: [6.6, 11.6]}
    permeability: 0.95
    floodwater: {model: shallow-water}   # water runs on the deck (design §6.6)
openings:
  - name: damage
    res14: {x_centre: 46.1, side: starboard}
    discharge_coefficient: 0.6
seaway:
  spectrum: jonswap
  gamma: 3.3
  hs: [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
  tp: 4*sqrt(hs)
  heading: damage-facing
  components: 120
hydrodynamics:
  radiation: capytaine
  roll_damping: {fraction_of_critical: 0.05, quadratic: 0.0}
simulation:
  start: damaged-equilibrium
  duration: 1800
  time_step: 0.25             # s (Runge–Kutta–Nyström). 2.5 times the default 0.1 s, verified for
                              # this ship: tests/test_roro_time_step.py (against 0.025 s) and the
                              # res14 matrix at 0.1, 0.2 and 0.25 s (README). 0.3 s fails the test.
  ramp: 30
  realisations: 10
  capsize: {roll: 30, mean_heel: 20, mean_heel_window: 180}
