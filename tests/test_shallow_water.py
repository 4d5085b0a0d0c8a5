"""Shallow-water floodwater, the solver (issue 15): exact references of references.md.

Every test runs the scheme as the time loop does (:func:`shallow_water.advance`: CFL
sub-steps of the second-order scheme) on grids built from box compartments
(:func:`deck_grid.deck_grid`), at the default cell size (a tenth of the room's breadth)
unless stated.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shipstab_cli.flooding import shallow_water as SW  # noqa: N812
from shipstab_cli.flooding.deck_grid import deck_grid
from shipstab_cli.geometry.boxes import box_mesh

G = 9.81


def _room(x, y, z=(0.0, 2.0), cell=None):
    return deck_grid(box_mesh(x, y, z, 5.0), cell)


def _advance(grid, h, hu, hv, g0, duration, manning=0.0, bed=None, amat=None):
    work = SW.make_work(grid.act.size)
    return SW.advance(grid.nx, grid.ny, grid.dx, grid.dy, grid.act,
                      grid.bed if bed is None else bed, grid.cx, grid.cy, h, hu, hv,
                      np.asarray(g0, float), np.zeros((3, 3)) if amat is None else amat,
                      0.0, manning, duration, work)


@pytest.mark.parametrize("floor_deg, heel_deg", [(10, 0), (30, 0), (0, 10), (0, 30), (10, 30)])
def test_lake_at_rest_on_a_tilted_floor(floor_deg, heel_deg):
    """A layer at rest on a floor tilted in body axes (floor_deg) and/or under gravity tilted
    by a heel (heel_deg), with a dry shoreline across the room: 2000 sub-steps keep the
    velocities below 1e-10 m/s, the depths to round-off and the mass to 1e-12."""
    gr = _room((0.0, 20.0), (0.0, 10.0), cell=1.0)
    bed = gr.bed + math.tan(math.radians(floor_deg)) * gr.cx
    a = math.radians(heel_deg)
    g0 = np.array([G * math.sin(a), 0.0, -G * math.cos(a)])
    work = SW.make_work(gr.act.size)
    gn, gx, gy, bpot = work[5], work[6], work[7], work[16]
    SW.head_field(gr.act, gr.cx, gr.cy, bed, g0, np.zeros((3, 3)), gn, gx, gy, bpot)
    wet = gr.act > 0
    eta = np.percentile(bpot[wet], 40.0)  # 40 % of the floor under water, the rest dry
    h = np.where(wet, np.maximum(eta - bpot, 0.0), 0.0)
    hu, hv = np.zeros_like(h), np.zeros_like(h)
    h0 = h.copy()
    assert 0 < np.count_nonzero(h0) < np.count_nonzero(wet)
    for _ in range(2000):
        SW.substep(gr.nx, gr.ny, gr.dx, gr.dy, gr.act, h, hu, hv, gn, gx, gy, bpot, 0.0, 0.012,
                   0.02, work)
    speed = np.hypot(hu, hv)[h > SW.H_DRY] / h[h > SW.H_DRY]
    assert speed.max() <= 1e-10
    assert np.abs(h - h0).max() <= 1e-13
    assert abs(h.sum() / h0.sum() - 1.0) <= 1e-12


@pytest.mark.parametrize("floor_deg, heel_deg", [(0, 0), (10, 30)])
def test_a_dry_room_is_left_exactly_as_it_is(floor_deg, heel_deg):
    """The time loop skips the sub-step of a room without water (shallow_water_room, via
    :func:`is_dry`): that is exact only if the sub-step leaves such a room as it is. Under
    tilted gravity, a rotating field and a yaw rate: 50 sub-steps keep h, hu, hv all +0.0,
    bit for bit, and the CFL rate is 0; one drop of water makes it wet."""
    gr = _room((0.0, 20.0), (0.0, 10.0), cell=1.0)
    bed = gr.bed + math.tan(math.radians(floor_deg)) * gr.cx
    a = math.radians(heel_deg)
    g0 = np.array([G * math.sin(a), 0.3, -G * math.cos(a)])
    amat = np.array([[-0.01, 0.02, 0.0], [0.03, -0.02, 0.01], [0.0, -0.01, 0.0]])
    work = SW.make_work(gr.act.size)
    gn, gx, gy, bpot = work[5], work[6], work[7], work[16]
    SW.head_field(gr.act, gr.cx, gr.cy, bed, g0, amat, gn, gx, gy, bpot)
    h, hu, hv = np.zeros(gr.act.size), np.zeros(gr.act.size), np.zeros(gr.act.size)
    assert SW.is_dry(gr.act, h, hu, hv)
    assert SW.max_rate(gr.nx, gr.ny, gr.dx, gr.dy, gr.act, h, hu, hv, gn, work[27]) == 0.0
    SW.cube_roots(gr.act, h, work[17])
    for _ in range(50):
        SW.substep(gr.nx, gr.ny, gr.dx, gr.dy, gr.act, h, hu, hv, gn, gx, gy, bpot, 0.05,
                   0.012, 0.2, work)
    zero = np.zeros(gr.act.size).tobytes()
    assert h.tobytes() == zero and hu.tobytes() == zero and hv.tobytes() == zero
    h[np.flatnonzero(gr.act)[7]] = 1e-9
    assert not SW.is_dry(gr.act, h, hu, hv)
    h[:] = 0.0
    hv[np.flatnonzero(gr.act)[3]] = 1e-12
    assert not SW.is_dry(gr.act, h, hu, hv)


def _ritter(cell):
    """Dam break on a dry floor (Ritter 1892): h0 = 0.5 m behind x = 0 in a 200 m x 20 m
    room, t = 10 s. Returns the L1 depth error over the exact solution's span
    −c₀t ≤ x ≤ 2c₀t, as a fraction of h0, and where the depth falls to 1 % of h0 (m),
    numerical and exact."""
    h0, t = 0.5, 10.0
    gr = _room((-100.0, 100.0), (0.0, 20.0), cell=cell)
    wet = gr.act > 0
    h = np.where(wet & (gr.cx < 0.0), h0, 0.0)
    hu, hv = np.zeros_like(h), np.zeros_like(h)
    _advance(gr, h, hu, hv, (0.0, 0.0, -G), t)
    c0 = math.sqrt(G * h0)
    x, hh = gr.cx[wet], h[wet]
    xi = x / t
    exact = np.where(xi <= -c0, h0, np.where(xi >= 2 * c0, 0.0, (2 * c0 - xi) ** 2 / (9 * G)))
    l1 = np.abs(hh - exact).sum() * gr.dx * gr.dy / (3 * c0 * t * 20.0) / h0
    # where the depth falls to 1 % of h0: exact 2c₀t − 3t√(0.01 g h0)
    front = x[hh > 0.01 * h0].max() + 0.5 * gr.dx
    return l1, front, 2 * c0 * t - 3 * t * math.sqrt(0.01 * G * h0)


def test_ritter_dam_break_on_a_dry_floor():
    """L1 depth error ≤ 3 % of h0 at the default cell (2 m in the 20 m-wide room) and falling
    as the cell halves (measured: 1.47 %, 0.77 %, 0.38 % at 2, 1, 0.5 m). The thin tip of the
    front lags, as hydrostatic-reconstruction schemes' dry fronts do: where the depth falls to
    1 % of h0 (exact 37.7 m) it is 5.7 m behind at 2 m cells, 4.7 m at 1 m, 2.7 m at 0.5 m."""
    gr = _room((-100.0, 100.0), (0.0, 20.0))
    assert gr.dx == pytest.approx(2.0) and gr.dy == pytest.approx(2.0)
    e2, front2, exact = _ritter(None)
    e1, _, _ = _ritter(1.0)
    e05, front05, _ = _ritter(0.5)
    assert e2 <= 0.03
    assert e05 < 0.7 * e1 < 0.7 * 0.7 * e2
    assert exact - front2 <= 6.0
    assert exact - front05 < 0.6 * (exact - front2)


def test_stoker_dam_break_on_a_wet_floor():
    """h_r/h_l = 0.1 (references.md: h_m/h_l = 0.39617, bore speed S = 0.99139 √(g h_l)):
    the plateau behind the bore and the bore's speed (its mid-height position / t) within 2 %
    at the default cell (measured: 0.14 % and 0.02 %)."""
    hl, hr, t = 1.0, 0.1, 20.0
    gr = _room((-200.0, 200.0), (0.0, 20.0))
    wet = gr.act > 0
    h = np.where(wet, np.where(gr.cx < 0.0, hl, hr), 0.0)
    hu, hv = np.zeros_like(h), np.zeros_like(h)
    _advance(gr, h, hu, hv, (0.0, 0.0, -G), t)
    row = wet & (gr.cy == gr.cy[wet].min())
    x, hh = gr.cx[row], h[row]
    c = math.sqrt(G * hl)
    hm, s, um = 0.39617 * hl, 0.99139 * c, 0.74115 * c
    tail = (um - math.sqrt(G * hm)) * t
    mid = (x > tail + 0.25 * (s * t - tail)) & (x < tail + 0.75 * (s * t - tail))
    assert hh[mid].mean() == pytest.approx(hm, rel=0.02)
    half = 0.5 * (hm + hr)
    i = np.nonzero((hh[:-1] >= half) & (hh[1:] < half) & (x[:-1] > 0.0))[0][-1]
    xb = x[i] + (hh[i] - half) / (hh[i] - hh[i + 1]) * gr.dx
    assert xb / t == pytest.approx(s, rel=0.02)


def _slosh(depth, cell=None, periods=6):
    """First mode in a 20 m pool (20 m wide), amplitude 1 % of the depth, no friction:
    (measured ω / √(g k tanh kh) − 1, amplitude ratio over one period)."""
    L = 20.0
    gr = _room((0.0, L), (0.0, 20.0), cell=cell)
    wet = gr.act > 0
    a = 0.01 * depth
    basis = np.where(wet, np.cos(math.pi * gr.cx / L), 0.0)
    h = np.where(wet, depth, 0.0) + a * basis
    hu, hv = np.zeros_like(h), np.zeros_like(h)
    k = math.pi / L
    w = math.sqrt(G * k * math.tanh(k * depth))
    n_per = 200
    dt = 2 * math.pi / w / n_per
    amp = []
    for _ in range(periods * n_per):
        _advance(gr, h, hu, hv, (0.0, 0.0, -G), dt)
        amp.append(float(((h - np.where(wet, depth, 0.0)) * basis).sum() / (basis ** 2).sum()))
    amp = np.array(amp)
    t = dt * np.arange(1, amp.size + 1)
    zc = [t[i] - amp[i] * dt / (amp[i + 1] - amp[i]) for i in range(amp.size - 1)
          if amp[i] * amp[i + 1] < 0]
    period = 2 * float(np.mean(np.diff(zc)))
    peaks = [abs(amp[i]) for i in range(1, amp.size - 1)
             if abs(amp[i]) >= abs(amp[i - 1]) and abs(amp[i]) >= abs(amp[i + 1])]
    return 2 * math.pi / period / w - 1.0, peaks[2] / peaks[0]


@pytest.mark.parametrize("depth", [0.2, 0.5])
def test_sloshing_frequency_in_a_rectangular_pool(depth):
    """Frequency within 2 % of √(g k tanh kh), k = π/L, at the default cell (2 m: 10 cells
    over the pool; measured +0.36 % at 0.2 m, +0.44 % at 0.5 m). The numerical amplitude
    loss per period without friction (measured 0.72 of the amplitude left after one period
    at 2 m cells, 0.92 at 1 m, 0.98 at 0.5 m, for both depths) falls as the cell halves."""
    err, decay = _slosh(depth)
    assert abs(err) <= 0.02
    err1, decay1 = _slosh(depth, cell=1.0)
    assert abs(err1) <= 0.02
    assert 0.0 < decay < decay1 < 1.0


def _exact_cbrt_ulps(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """|y − x^{1/3}| in units in the last place of the exact root, the root to 50 digits
    (Newton's iteration in :mod:`decimal` from the float64 guess)."""
    from decimal import Decimal, localcontext

    out = np.empty(x.size)
    with localcontext() as ctx:
        ctx.prec = 50
        for i, (xi, yi) in enumerate(zip(x.tolist(), y.tolist(), strict=True)):
            d = Decimal(xi)
            r = Decimal(xi ** (1.0 / 3.0))
            for _ in range(5):
                r -= (r * r * r - d) / (3 * r * r)
            out[i] = float(abs(Decimal(yi) - r) / Decimal(math.ulp(float(r))))
    return out


def test_cube_roots_are_within_one_ulp():
    """The friction's h^{1/3} (:func:`SW.cube_roots`: a bit-trick guess and three Halley
    steps) is within one unit in the last place of the exact cube root (50 digits) for depths
    uniform in [0, 3] m, log-uniform over every exponent down to the subnormals, the powers of
    two and their neighbours; exact for exact cubes of powers of two (2^{3k} → 2^k); zero and
    dry cells give 0."""
    rng = np.random.default_rng(7)
    tiny = np.finfo(float).tiny
    edge = np.array([5e-324, 1e-310, tiny, np.nextafter(tiny, 0.0), 1e308])
    p2 = np.ldexp(1.0, np.arange(-1074, 1024, 7))
    h = np.concatenate([rng.uniform(0.0, 3.0, 6000), np.exp(rng.uniform(-744.0, 709.0, 6000)),
                        edge, p2, np.nextafter(p2, 0.0), np.nextafter(p2, np.inf)])
    h = h[h > 0.0]
    act = np.ones(h.size, np.int8)
    out = np.empty_like(h)
    SW.cube_roots(act, h, out)
    ulps = _exact_cbrt_ulps(h, out)
    assert ulps.max() <= 1.0, (h[np.argmax(ulps)], ulps.max())
    cubes = np.ldexp(1.0, 3 * np.arange(-340, 341))
    SW.cube_roots(np.ones(cubes.size, np.int8), cubes, root := np.empty_like(cubes))
    assert np.array_equal(root, np.ldexp(1.0, np.arange(-340, 341)))
    dry = np.array([0.0, 0.5, 1.0])
    act = np.array([1, 0, 1], np.int8)
    SW.cube_roots(act, dry, root := np.empty(3))
    assert root[0] == 0.0 and root[1] == 0.0 and root[2] == 1.0
