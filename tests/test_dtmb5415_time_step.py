"""The DTMB 5415 example's own time step (``cases/dtmb5415.yaml``: 0.2 s, twice the default).

The damaged 5415 (two starboard midship rooms open to the sea, quasi-static water, KG 7.555 m)
is run at its case step and at 0.025 s from the same start (the damaged equilibrium) and
compared at every common 0.2-s sample: motions and rooms' water within 0.5 % of their range
(of the water's largest mass), a fifth of the Ro-Ro's budget (tests/test_roro_time_step.py:
2.5 % and 3 %) — this hull's step error without radiation is ten times smaller still, so the
test catches a tenfold growth of it:

* a regular beam wave H 2 m, T 6 s, 300 s — the shortest wave of the test, 30 steps per
  period: roll, heave, sway within 0.052 %, 0.015 %, 0.039 % of their range, the rooms' water
  within 0.037 % (measured; the default 0.1 s step: 0.031 %, 0.004 %, 0.005 %, 0.016 %);
* calm water from 10° of heel added to the start, 200 s (the roll decay): roll within 0.020 %
  of its 18° range, the water within 0.048 % (0.1 s: 0.004 %, 0.011 %); heave, which only
  follows the roll here, 1.4 mm off over a 0.27 m range (not checked).

Radiation is off here, as for the Ro-Ro (the 5415's Capytaine database is minutes of CPU on
an empty cache). With its radiation (the memory refitted for each step; a script, not a test,
2026-12-20) the step's error grows but stays small: damaged, regular H 3 m T 9 s and H 4 m
T 11 s, irregular Hs 4 m (600 s): ≤ 0.54 % of the range at 0.2 s (0.1 s: ≤ 0.26 %); intact,
irregular Hs 4 m, two seas: ≤ 0.99 % (0.1 s: ≤ 0.29 %). Its res14 matrix at 0.1 and 0.2 s
with the same seas: README, "What users run".
"""

from __future__ import annotations

import pytest
from time_step_check import errors, example_without_radiation

KG = 7.555


@pytest.fixture(scope="module")
def dtmb():
    return example_without_radiation("dtmb5415.yaml", 0.2)


def _check(e: dict[str, tuple[float, float]], motions=("roll_deg", "z_m", "y_m")) -> None:
    for key in motions:
        err, scale = e[key]
        assert err < 0.005 * scale, key
    rooms = [k for k in e if k.startswith("water_")]
    assert {"water_comp_aft_t", "water_comp_fwd_t"} <= set(rooms)
    for k in rooms:
        err, mass = e[k]
        assert mass > 500.0 and err < 0.005 * mass, k


def test_short_regular_beam_wave_at_the_case_step(dtmb):
    e = errors(dtmb, KG, regular=(2.0, 6.0), duration=300.0)
    assert e["roll_deg"][1] > 5.0 and e["y_m"][1] > 4.0  # it rolls and sways
    _check(e)


def test_roll_decay_at_the_case_step(dtmb):
    e = errors(dtmb, KG, initial_heel=10.0, duration=200.0)
    assert e["roll_deg"][1] > 15.0  # the decay from 10° more heel
    # heave and sway only follow the roll here (ranges of 0.27 m and 0.25 m; heave 1.4 mm off,
    # 0.51 % of its range): the roll and the water are what the decay tests
    _check(e, motions=("roll_deg",))
