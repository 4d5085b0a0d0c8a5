# HSVA Ship A after Chang & Blume (seed 000, "Survivability of Damaged Ro-Ro Passenger
# Vessels", 3rd Stability Workshop, Crete 1997; references.md, "Ships from the seeds").
# Version A deck (original: no transverse deck subdivision), midship damage D9+10, intact
# draft 6.40 m. The study's files: hsva_ship_a_t59 / _t62 / _t64.yaml (Version A
# at 5.9 / 6.2 / 6.4 m) and hsva_ship_a_t62_e.yaml (Version E at 6.2 m); they differ only in
# loading.draft, the KG grid (placed by a pilot where p(capsize) goes 0 -> 1) and, in
# Version E, the vehicle-deck compartments. Run by validation/hsva_ship_a.py.
#
# From the seed (its text; Figures 1-3 and Tables 1-3 did not survive the OCR):
#   Loa 161 m, Lpp 144.00 m, B 29.00 m, design draught 6.05 m, vehicle deck 8.10 m above base
#   at midship; tested at intact drafts 5.9, 6.2 and 6.4 m; damage opening on the PORT side,
#   7.32 m long (3 m + 0.03 L), B/5 = 5.8 m deep, from the bottom up to 16 m above base; the
#   midship damage D9+10 floods compartments below the main (vehicle) deck; static heel of
#   the damaged ship <= 4 deg to port; model with bilge keels; beam seas, dead ship, damage
#   facing the waves; JONSWAP gamma 3.3, Tp 8 and 12 s, H1/3 4 m, 30 min per run.
#   Version A deck: a longitudinal centre trunk from frame 36 to frame 163 with a 1.5 m gap
#   between frames 122 and 124 (so 0.75 m frame spacing); Version E adds full transverse
#   deck bulkheads at frames 40 and 137.
# Not in the seed (assumptions, the same for every variant; nothing fitted to a result):
# - Hull: the parametric ro-ro family, Cb 0.58 at the design draught 6.05 m, Cm 0.97 (a
#   beamy, shallow ferry section), 30 % parallel midbody, 25 deg stem rake, no flare. No lines
#   plan, displacement, KG or GM of the ship is given; at 6.20 m this hull displaces 15496 t,
#   KMT 15.43 m. Drafts are even-keel intact drafts (trim 0: G over the LCB).
# - Depth 16.0 m: the hull is closed at the top of the damage opening (16 m above base); the
#   vehicle-deck space runs from the vehicle deck at 8.10 m to there. The deck is flat (no
#   camber, no sheer).
# - Compartments D9+10: two full-breadth rooms of 12 frames (9.0 m) each, 63-72 m and
#   72-81 m, over a 1.5 m double bottom (B/20, not flooded), up to the vehicle deck,
#   permeability 0.95; the Res.14 opening is centred on their common bulkhead at midship
#   (72 m). Damaged (lost buoyancy, vehicle deck dry): drafts 6.93 / 7.30 / 7.54 m at
#   5.9 / 6.2 / 6.4 m intact, i.e. 1.2 / 0.8 / 0.56 m residual freeboard amidships.
#   The rooms are symmetric, so the damaged ship floats upright (the seed's <= 4 deg heel to
#   port is not reproduced); the run starts with 1 deg toward the damage (MSC.141 4.4).
# - Vehicle deck: one space 1-138 m, permeability 0.95, frame 0 at the AP. Version A's
#   centre trunk is not modelled (a wall with a 1.5 m gap along the deck's centre line; the
#   shallow-water deck runs across the full breadth).
# - Radii of gyration: roll 0.37 B = 10.7 m, pitch and yaw 0.25 Lpp = 36 m.
# - Roll damping: Ikeda's method with bilge keels 40 m long, 0.45 m deep at 70 m (the seed
#   says the model had bilge keels, not their size).
# - Seaway: the sweep preset validation/cases/hsva_res14.yaml sets the sea (the case's own
#   seaway below is the same: Hs 4 m, Tp 8 s).
# - Every variant has the same `name`, so every variant meets the same seas (common random
#   numbers: realisation N is the same sea in each file).
schema_version: 1
name: hsva-ship-a
description: HSVA Ship A (seed 000), Version A deck, damage D9+10, intact draft 6.40 m.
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
  draft: 6.4                     # m, intact, even keel
  trim: 0.0
  kg: [7.75, 8.0, 8.25, 8.5, 8.75, 9.0]   # 2026-12-22 (was 6.25-7.5 m, placed for the
  # quasi-static deck; with the shallow-water deck all 180 runs there survived)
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
