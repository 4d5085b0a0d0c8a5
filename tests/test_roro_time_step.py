"""The Ro-Ro example's own time step (``cases/roro_ntua.yaml``: 0.25 s since 2026-12-21, 0.2 s
before; the default 0.1 s).

The damaged Ro-Ro (engine rooms open to the sea, shallow-water vehicle deck) is run at its
case step and at 0.025 s from the same start (the damaged equilibrium plus 1° toward the
damage, KG 6.5 m) and compared at every sample both record (every 0.5 s at 0.25 s, every
0.2 s at 0.2 s):

* calm water, 200 s (the rooms settle, the ship rolls back upright): roll within 1e-4 of its
  range and each room's water within 1e-4 of its mass (measured 3.5e-5 and 6.6e-5; at 0.2 s
  1.4e-5 and 4.8e-5);
* a regular beam wave H 2.5 m, T 7.5 s, 300 s (roll ±23°, 390 t on the vehicle deck): roll,
  heave and sway within 2.5 % of their range (measured 2.1 %, 1.3 %, 1.6 %; at 0.2 s 2.0 %,
  1.2 %, 1.5 %, at the default 0.1 s 1.3 %, 1.1 %, 1.4 %), and each room's water within 3 %
  of its largest mass (measured: vehicle deck 2.4 %, engine rooms 0.2 %; at 0.2 s 2.5 % and
  0.2 %, at 0.1 s 1.8 % and 0.2 %). The deck water's error hardly falls with the step: the
  deck's own CFL sub-steps do not shrink with the ship's. 0.3 s gives 2.6 % in roll, beyond
  the 2.5 %.

Radiation is off here (the case's Capytaine database costs a minute of CPU): the memory
model's step dependence is tested on the barge (tests/test_dynamics_radiation.py), the Ro-Ro's
memory at its step keeps every pair (tests/test_bem_speed_accuracy.py), and the Ro-Ro with its
radiation over the whole res14 matrix (280 runs, the same seas) gave, at 0.2 s against 0.1 s,
279 equal outcomes, at 0.25 s against 0.2 s 279 and against 0.1 s 278, and no cell whose
p(capsize) differs in any (exact McNemar, Holm 5 %; README).
"""

from __future__ import annotations

import pytest
from time_step_check import errors, example_without_radiation

KG = 6.5


@pytest.fixture(scope="module")
def roro():
    return example_without_radiation("roro_ntua.yaml", 0.25)


def test_calm_water_at_the_case_step(roro):
    e = errors(roro, KG, duration=200.0)
    err, scale = e["roll_deg"]
    assert scale > 1.0 and err < 1e-4 * scale
    rooms = [k for k in e if k.startswith("water_")]
    assert {"water_engine_room_t", "water_aux_engine_room_t"} <= set(rooms)
    for k in rooms:
        err, mass = e[k]
        assert err <= 1e-4 * mass


def test_regular_beam_wave_at_the_case_step(roro):
    e = errors(roro, KG, regular=(2.5, 7.5), duration=300.0)
    assert e["roll_deg"][1] > 40.0  # it rolls ±20° and more
    for key in ("roll_deg", "z_m", "y_m"):
        err, scale = e[key]
        assert err < 0.025 * scale, key
    assert e["water_vehicle_deck_t"][1] > 300.0  # the deck takes water
    for k in (k for k in e if k.startswith("water_")):
        err, mass = e[k]
        assert err < 0.03 * mass, k
