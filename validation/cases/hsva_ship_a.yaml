# HSVA Ship A after Chang & Blume (seed 000): the whole test programme in one case file.
# The case itself is Version A at the intact draft 6.20 m (hsva_ship_a_t62.yaml, whose notes
# give every assumption); each variant deep-merges its keys into it (docs/variants.md:
# mappings merged, lists replaced). Versions: A (no transverse deck subdivision) and E (full
# transverse deck bulkheads at frames 40 and 137); drafts 5.9 / 6.2 / 6.4 m. Every variant
# keeps the name hsva-ship-a, so every variant meets the same seas.
# A-T5.9, A-T6.2, A-T6.4 and E-T6.2 are exactly hsva_ship_a_t59 / _t62 / _t64 / _t62_e.yaml
# (tests/test_case_variants.py checks it); E-T5.9 and E-T6.4 are new: their KG grids were a
# wide first guess around E-T6.2's, and the first programme run (2026-12-20, Hs 3/4/5 m)
# found each limit inside its grid. A-T6.4's grid was placed for the quasi-static deck: with
# the shallow-water deck all its 180 runs survived, so its limit lay above KG 7.5 m; a
# supplementary sweep over KG 7.75-9.0 m found it at 8.06 m (Hs 4 m; docs/validation.md,
# HSVA section), and since the full run of 2026-12-22 that is A-T6.4's grid.
#   shipstab sweep validation/cases/hsva_ship_a.yaml --preset validation/cases/hsva_res14.yaml
schema_version: 1
name: hsva-ship-a
description: HSVA Ship A (seed 000), damage D9+10; Versions A and E at intact drafts 5.9, 6.2, 6.4 m.
environment: {water_density: 1025.0, gravity: 9.81, water_depth: .inf}
hull:
  parametric:
    length_bp: 144.0
    breadth: 29.0
    depth: 16.0                  # top of the damage opening (see the note above)
    draft: 6.05                  # design draught: the hull's shape
    block_coefficient: 0.58
    midship_coefficient: 0.97
    parallel_midbody: 0.30
    stem_rake: 25.0
    transom_immersion: 0.25
  panel_size: 2.0
loading:
  draft: 6.2                     # m, intact, even keel
  trim: 0.0
  kg: [7.5, 7.75, 8.0, 8.25, 8.5, 8.75]
  radii_of_gyration: {roll: 10.7, pitch: 36.0, yaw: 36.0}
compartments:
  - name: room_9
    hull_bounded: {x: [63.0, 72.0], z: [1.5, 8.1]}
    permeability: 0.95
  - name: room_10
    hull_bounded: {x: [72.0, 81.0], z: [1.5, 8.1]}
    permeability: 0.95
  - name: vehicle_deck
    hull_bounded: {x: [1.0, 138.0], z: [8.1, 16.0]}
    permeability: 0.95
    floodwater: {model: shallow-water}   # water runs on the deck (design §6.6)
openings:
  - name: damage
    res14: {x_centre: 72.0, side: port}
    discharge_coefficient: 0.6
seaway:
  spectrum: jonswap
  gamma: 3.3
  hs: [4.0]
  tp: [8.0]
  heading: damage-facing
  components: 120
hydrodynamics:
  radiation: capytaine
  roll_damping:
    method: ikeda
    bilge_keel: {length: 40.0, breadth: 0.45, x_centre: 70.0}
simulation:
  start: damaged-equilibrium
  duration: 1800
  ramp: 30
  realisations: 10
  capsize: {roll: 30, mean_heel: 20, mean_heel_window: 180}
variants:
  - name: A-T5.9
    loading: {draft: 5.9, kg: [9.0, 9.25, 9.5, 9.75, 10.0, 10.25]}
  - name: A-T6.2
  - name: A-T6.4
    loading: {draft: 6.4, kg: [7.75, 8.0, 8.25, 8.5, 8.75, 9.0]}
  - name: E-T5.9
    loading: {draft: 5.9, kg: [10.0, 10.5, 11.0, 11.5, 12.0, 12.5]}
    compartments: &version_e
      - name: room_9
        hull_bounded: {x: [63.0, 72.0], z: [1.5, 8.1]}
        permeability: 0.95
      - name: room_10
        hull_bounded: {x: [72.0, 81.0], z: [1.5, 8.1]}
        permeability: 0.95
      # deck bulkheads at frames 40 and 137 (30.0 m, 102.75 m): three deck spaces, the
      # opening (65.7-78.3 m at its top) cuts only the middle one
      - name: vehicle_deck_aft
        hull_bounded: {x: [1.0, 30.0], z: [8.1, 16.0]}
        permeability: 0.95
        floodwater: {model: shallow-water}
      - name: vehicle_deck_mid
        hull_bounded: {x: [30.0, 102.75], z: [8.1, 16.0]}
        permeability: 0.95
        floodwater: {model: shallow-water}
      - name: vehicle_deck_fwd
        hull_bounded: {x: [102.75, 138.0], z: [8.1, 16.0]}
        permeability: 0.95
        floodwater: {model: shallow-water}
  - name: E-T6.2
    loading: {kg: [10.0, 10.25, 10.5, 10.75, 11.0, 11.25]}
    compartments: *version_e
  - name: E-T6.4
    loading: {draft: 6.4, kg: [9.0, 9.5, 10.0, 10.5, 11.0, 11.5]}
    compartments: *version_e
