"""The hull pressure's per-vertex look-ups in passes (dynamics.hull_pressure._pressure_loop)
against the single loop they replaced (issue 17): the same ζ, pressures and cut-scan bounds
bit for bit, for every combination of its two compile-time cases (row brackets inside the
wave table or clamped to it; level bins aligned with the levels or not)."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
import pytest

from shipstab_cli.dynamics import hull_pressure as HP  # noqa: N812
from shipstab_cli.waves.table import (
    _EPS_Z,
    _aligned,
    _bracket,
    _n_bins,
    _row_bracket,
    level_affine,
    level_bins,
)


@nb.njit(error_model="numpy")
def _one_loop(zabs, xv, j0, exact, tab, n_rows, eta_max, z_levels, lbin, inv_bin, aligned,
              inv_dz, lab, rg, zeta, pres):
    """The loop before 2026-12-21 (one vertex's whole chain after the other), as it was."""
    n_l = z_levels.shape[0]
    n_lc = tab.shape[1]
    tf = tab.reshape(tab.size)
    lim = eta_max + _EPS_Z
    z_top = z_levels[0]
    z_bot = z_levels[n_l - 1]
    n_bins = lbin.shape[0] - 1
    n_v = zabs.shape[0]
    j_max = n_rows - 2
    wet_hi = -1
    dry_lo = n_v
    for v in range(n_v):
        z = zabs[v]
        if z > lim:
            zeta[v] = np.inf
            pres[v] = 0.0
            dry_lo = min(dry_lo, v)
            continue
        x = xv[v] - j0
        if exact:
            j = int(x)
            w = x - j
        else:
            j, w = _row_bracket(x, j_max)
        r0 = j * n_lc
        w1 = 1.0 - w
        r1 = r0 + n_lc
        ze = z - (tf[r0] * w1 + tf[r1] * w)
        zeta[v] = ze
        zc = min(max(ze, z_bot), z_top)
        if aligned:
            bu = min(int((z_top - zc) * inv_bin), n_bins)
            l = lbin[bu]
            f = min(max(lab[bu, 0] - zc * lab[bu, 1], 0.0), 1.0)
        else:
            l = _bracket(zc, z_levels, lbin, inv_bin)
            f = min(max((z_levels[l] - zc) * inv_dz[l], 0.0), 1.0)
        c1 = 1 + l
        c2 = 2 + l
        hd = (1.0 - f) * (tf[r0 + c1] * w1 + tf[r1 + c1] * w) + f * (
            tf[r0 + c2] * w1 + tf[r1 + c2] * w)
        pres[v] = rg * (hd - z) if ze < 0.0 else 0.0
        wet_hi = v if ze < 0.0 else wet_hi
        dry_lo = v if (ze > 0.0 and v < dry_lo) else dry_lo
    return wet_hi, dry_lo


def _draw(seed: int, exact: bool, aligned: bool):
    """A wave table (rows of η and of the head at each level), levels, and a hull's vertices
    sorted roughly by height, heeled: some above the table's highest η (dry without a
    look-up) among the last ones and a few further down, wet and dry ones mixed near the
    surface, some below the lowest level (the end level's head)."""
    rng = np.random.default_rng(seed)
    n_rows, n_v = 37, 2000
    z_levels = (-np.arange(9) * 1.5 if aligned else
                -np.concatenate([[0.0], np.cumsum(0.5 * 1.4 ** np.arange(8))]))
    tab = np.empty((n_rows, z_levels.size + 1))
    s = np.arange(n_rows)[:, None]
    tab[:, :1] = 1.2 * np.sin(0.3 * s + seed) + 0.3 * np.cos(0.71 * s)
    tab[:, 1:] = tab[:, :1] * np.exp(0.08 * z_levels)[None, :] + rng.normal(0, 0.05,
                                                                             (n_rows, 9))
    eta_max = float(tab[:, 0].max())
    zb = np.sort(rng.uniform(-9.0, 6.0, n_v))
    zabs = zb + rng.normal(0.0, 1.0, n_v)  # heeled: earth z not sorted
    zabs[rng.choice(n_v, 25, replace=False)] = eta_max + rng.uniform(0.01, 2.0, 25)
    j0 = 3.0
    lo, hi = (j0, j0 + n_rows - 1.0 - 1e-9) if exact else (j0 - 4.0, j0 + n_rows + 3.0)
    xv = rng.uniform(lo, hi, n_v)
    if not exact:
        xv[:3] = [j0 - 7.5, j0 + n_rows + 5.0, j0 + n_rows - 1.0]  # past both ends, the end
    lbin = np.empty(_n_bins(z_levels), dtype=np.int64)
    inv_dz = np.empty(z_levels.size - 1)
    inv_bin = level_bins(z_levels, lbin, inv_dz)
    assert _aligned(z_levels, inv_bin) == aligned
    lab = level_affine(z_levels, lbin, inv_dz)
    return (zabs, xv, j0, exact, np.ascontiguousarray(tab), n_rows, eta_max, z_levels, lbin,
            inv_bin, aligned, inv_dz, lab, 1025.0 * 9.81)


@pytest.mark.parametrize("exact", [True, False])
@pytest.mark.parametrize("aligned", [True, False])
@pytest.mark.parametrize("seed", range(3))
def test_pressure_passes_equal_the_single_loop_bit_for_bit(seed, aligned, exact):
    """ζ (+inf where dry above the table's η), p (0 where ζ ≥ 0) and the bounds (last wet
    vertex, first dry one) of _hull_pressure against the loop it replaced, as bits."""
    args = _draw(seed, exact, aligned)
    n_v = args[0].shape[0]
    za, pa = np.full(n_v, np.nan), np.full(n_v, np.nan)
    zb, pb = np.full(n_v, np.nan), np.full(n_v, np.nan)
    ref = _one_loop(*args, za, pa)
    got = HP._hull_pressure(*args, zb, pb, np.zeros((2, n_v), np.int64), np.zeros((2, n_v)))
    assert 0.35 < np.mean(pa != 0.0) < 0.75  # wet and dry vertices both
    assert np.isinf(za).sum() >= 25 and (za > 0).sum() > np.isinf(za).sum()
    assert np.array_equal(za.view(np.uint64), zb.view(np.uint64))
    assert np.array_equal(pa.view(np.uint64), pb.view(np.uint64))
    assert tuple(got) == tuple(ref)
    assert ref[0] > n_v // 2 and ref[1] < n_v // 2  # the bounds are not the trivial ones


def test_a_hull_dry_above_the_table_has_no_wet_vertex():
    """Every vertex above the highest η: no look-up, ζ = +inf, p = 0, bounds (−1, 0)."""
    args = list(_draw(0, True, True))
    args[0] = np.full(args[0].shape[0], args[6] + 1.0)
    n_v = args[0].shape[0]
    zeta, pres = np.zeros(n_v), np.ones(n_v)
    got = HP._hull_pressure(*args, zeta, pres, np.zeros((2, n_v), np.int64),
                            np.zeros((2, n_v)))
    assert tuple(got) == (-1, 0)
    assert np.all(np.isinf(zeta)) and np.all(pres == 0.0) and not math.isnan(pres.sum())
