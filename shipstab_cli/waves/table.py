"""Incident-wave tables of the time loop: elevation and stretched dynamic pressure head
tabulated along the propagation direction (design §8).

For a long-crested sea the dynamic pressure depends on the position along the propagation
direction s = x cos β + y sin β and on z′ only; it is tabulated on a grid of s (spacing ``ds``)
and of fixed z′ levels and interpolated bilinearly (:mod:`shipstab_cli.dynamics.hull_pressure`
integrates it over the hull; the floodwater seam reads the elevation at the openings).

How the tables are kept cheap (issue 4):

* The s grid is fixed to the earth, s_j = j·ds (j integer), so a table depends on the time
  alone: the step evaluates stages 2 and 3 at the same t + dt/2 and stage 4 at the next t,
  and two cached tables (:func:`_update_table`) serve the four stages — per step two tables
  of the rows under the hull, extended by the few rows a later stage's pose needs. (The grid
  used to start at the hull's smallest s in each stage; the linear-interpolation error, at
  most (ds²/8) Σ a_i k_i², is now a fixed function of the earth position instead of moving
  with the ship: the motions differ from the old grid by less than they do between ds and
  ds/2.) Only the z′ columns that the lowest hull point can reach are built (more are added
  if a later stage goes deeper). A table is the product (rows × components)·(components ×
  levels), in 4 × 3 register blocks (:func:`_gemm`), in float32: the cosine rows and the
  depth-amplitude matrix a_i f_i(z′_l) are rounded to float32 for the product (8 SIMD lanes
  instead of 4, ~1.5× faster) and the sums accumulate in float32; the table itself, the
  phasors and all the time stepping stay float64 (the phasor chains run over 18,000 steps, a
  table is built from scratch each time). Safe because a table entry's float32 error
  (≲ 1e-6 of Σ a_i, i.e. ~1e-6 m) is far below the table's own interpolation error (a few %
  of the head between rows and levels): over 300 s of the bench sea, roll, heave and sway of
  the DTMB 5415 and of the box barge differ from the float64 product by ≤ 1.5e-7 of their
  ranges (the slowest-varying small motions, pitch/yaw/surge of the box, by ≤ 3e-6 of their
  tiny ranges). The cosines along s come from the angle-addition recurrence across the
  components (:func:`_recur`), started from the other table's first-row phasors times
  e^{−iω dt/2} and the row shift (exact cos/sin every 256 such products), not from
  2 × 120 cos/sin per table.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)

# A vertex is dry without a look-up when it is this far (m) above the highest tabulated
# elevation; the bound on the deepest z′ gets the same margin (round-off of the interpolant).
_EPS_Z = 1e-9


# -- wave table ---------------------------------------------------------------------------------

@nb.njit(cache=True, error_model="numpy")
def _exact_phasor(t: float, s_start: float, omega: np.ndarray, k: np.ndarray,
                  phase: np.ndarray, cvec: np.ndarray, svec: np.ndarray) -> None:
    """(cvec, svec)_i ← (cos, sin)(k_i s_start − ω_i t + φ_i)."""
    for i in range(omega.shape[0]):
        th = k[i] * s_start - omega[i] * t + phase[i]
        cvec[i] = math.cos(th)
        svec[i] = math.sin(th)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _load_phasor(ph: np.ndarray, s: int, cvec: np.ndarray, svec: np.ndarray) -> None:
    """(cvec, svec) ← (ph[s, 0], ph[s, 1]) for ph (2, 2, n_c), element by element: a slice
    assignment between two arrays may copy through a temporary, an allocation, which the
    time loop's stages cannot make (they run without numba's reference counting,
    :func:`~shipstab_cli.dynamics.motion._rhs`)."""
    for i in range(cvec.shape[0]):
        cvec[i] = ph[s, 0, i]
        svec[i] = ph[s, 1, i]


@nb.njit(cache=True, inline="always", error_model="numpy")
def _store_phasor(cvec: np.ndarray, svec: np.ndarray, ph: np.ndarray, s: int) -> None:
    """(ph[s, 0], ph[s, 1]) ← (cvec, svec), element by element (as :func:`_load_phasor`)."""
    for i in range(cvec.shape[0]):
        ph[s, 0, i] = cvec[i]
        ph[s, 1, i] = svec[i]


@nb.njit(cache=True, error_model="numpy")
def _recur(n_rows: int, dc: np.ndarray, dsn: np.ndarray, cvec: np.ndarray, svec: np.ndarray,
           cos_work: np.ndarray) -> None:
    """cos_work[r, i] ← Re of (cvec + i svec)_i (dc + i dsn)_i^r, r < n_rows, by the
    angle-addition recurrence; (cvec, svec) are left at r = n_rows. The inner loop runs across
    the components (independent, so it vectorises instead of waiting on one chain)."""
    n_c = cvec.shape[0]
    for r in range(n_rows):
        row = cos_work[r]
        for i in range(n_c):
            c = cvec[i]
            s = svec[i]
            row[i] = c
            cvec[i] = c * dc[i] - s * dsn[i]
            svec[i] = s * dc[i] + c * dsn[i]


@nb.njit(cache=True, error_model="numpy")
def _cos_rows(
    t: float, s_start: float, n_rows: int, omega: np.ndarray, k: np.ndarray, phase: np.ndarray,
    dc: np.ndarray, dsn: np.ndarray, cvec: np.ndarray, svec: np.ndarray, cos_work: np.ndarray,
) -> None:
    """cos_work[r, i] = cos(k_i (s_start + r ds) − ω_i t + φ_i), r < n_rows, with
    (dc, dsn) = (cos k_i ds, sin k_i ds): one exact cos/sin per component, then :func:`_recur`.
    cvec, svec (n_c,) scratch."""
    _exact_phasor(t, s_start, omega, k, phase, cvec, svec)
    _recur(n_rows, dc, dsn, cvec, svec, cos_work)


@nb.njit(cache=True, error_model="numpy")
def _rotate(cvec: np.ndarray, svec: np.ndarray, mc: np.ndarray, ms: np.ndarray,
            times: int, conj: bool) -> None:
    """(cvec + i svec) ← (cvec + i svec)·(mc ± i ms)^times, component-wise (− if conj)."""
    sg = -1.0 if conj else 1.0
    for _ in range(times):
        for i in range(cvec.shape[0]):
            c = cvec[i]
            s = svec[i]
            cvec[i] = c * mc[i] - sg * s * ms[i]
            svec[i] = s * mc[i] + sg * c * ms[i]


# fastmath (reassociation) lets LLVM vectorise the component sums; results stay deterministic
# for a given machine and build, which is what reproducibility needs here.
@nb.njit(cache=True, fastmath=True, error_model="numpy")
def _gemm(cos_work: np.ndarray, n_rows: int, amp: np.ndarray, tab: np.ndarray, dst0: int,
          c0: int, c1: int, ramp: float) -> None:
    """tab[dst0 + r, l] = ramp Σ_i cos_work[r, i] amp[l, i] for r < n_rows, c0 ≤ l < c1.

    4 rows × 3 columns per block: the component loop is vectorised (AVX2: 4 lanes), so the 12
    accumulators and the 4 row vectors fit the 16 vector registers (a 4 × 4 block spilled its
    accumulators to the stack on every iteration, ~1.6× slower; each sum is the same vectorised
    reduction, so the values are identical); the blocks at the ends overlap their neighbours
    instead of branching (same values written twice).
    """
    n_c = amp.shape[1]
    if n_rows <= 0 or c1 <= c0:
        return
    # the accumulators take the inputs' type (float32 + float64 unifies to float64)
    zero = np.float32(0.0)
    for j in range(0, n_rows, 4):
        j1 = min(j + 1, n_rows - 1)
        j2 = min(j + 2, n_rows - 1)
        j3 = min(j + 3, n_rows - 1)
        x0 = cos_work[j]
        x1 = cos_work[j1]
        x2 = cos_work[j2]
        x3 = cos_work[j3]
        if c1 - c0 >= 3:
            for l0 in range(c0, c1, 3):
                lb = min(l0, c1 - 3)
                a0 = amp[lb]
                a1 = amp[lb + 1]
                a2 = amp[lb + 2]
                s00 = s01 = s02 = s10 = s11 = s12 = zero
                s20 = s21 = s22 = s30 = s31 = s32 = zero
                for i in range(n_c):
                    u0 = x0[i]
                    u1 = x1[i]
                    u2 = x2[i]
                    u3 = x3[i]
                    b0 = a0[i]
                    b1 = a1[i]
                    b2 = a2[i]
                    s00 += u0 * b0
                    s01 += u0 * b1
                    s02 += u0 * b2
                    s10 += u1 * b0
                    s11 += u1 * b1
                    s12 += u1 * b2
                    s20 += u2 * b0
                    s21 += u2 * b1
                    s22 += u2 * b2
                    s30 += u3 * b0
                    s31 += u3 * b1
                    s32 += u3 * b2
                d0 = dst0 + j
                tab[d0, lb] = ramp * s00
                tab[d0, lb + 1] = ramp * s01
                tab[d0, lb + 2] = ramp * s02
                d1 = dst0 + j1
                tab[d1, lb] = ramp * s10
                tab[d1, lb + 1] = ramp * s11
                tab[d1, lb + 2] = ramp * s12
                d2 = dst0 + j2
                tab[d2, lb] = ramp * s20
                tab[d2, lb + 1] = ramp * s21
                tab[d2, lb + 2] = ramp * s22
                d3 = dst0 + j3
                tab[d3, lb] = ramp * s30
                tab[d3, lb + 1] = ramp * s31
                tab[d3, lb + 2] = ramp * s32
        else:
            for lb in range(c0, c1):
                a0 = amp[lb]
                s00 = s10 = s20 = s30 = zero
                for i in range(n_c):
                    b0 = a0[i]
                    s00 += x0[i] * b0
                    s10 += x1[i] * b0
                    s20 += x2[i] * b0
                    s30 += x3[i] * b0
                tab[dst0 + j, lb] = ramp * s00
                tab[dst0 + j1, lb] = ramp * s10
                tab[dst0 + j2, lb] = ramp * s20
                tab[dst0 + j3, lb] = ramp * s30


@nb.njit(cache=True, error_model="numpy")
def wave_table(
    t: float,
    s0: float,
    ds: float,
    n_used: int,
    omega: np.ndarray,
    k: np.ndarray,
    phase: np.ndarray,
    depth_amp_t: np.ndarray,
    ramp: float,
    cos_work: np.ndarray,
    table: np.ndarray,
) -> None:
    """Tabulate η (column 0) and the stretched dynamic pressure head η_d(s, z′_l) (m).

    Rows j < ``n_used`` of ``table`` (n_s, n_levels + 1): table[j, 0] = ramp · Σ a_i cos θ_ij
    and table[j, 1 + l] = ramp · Σ a_i f_i(z′_l) cos θ_ij, θ_ij = k_i (s0 + j ds) − ω_i t + φ_i,
    f_i the depth factor. ``depth_amp_t`` (n_levels + 1, n_comp) holds a_i f_i(z′_l), row 0 =
    a_i. cos_work : (n_s, n_comp) scratch. Stand-alone evaluation (it allocates four (n_comp,)
    vectors); the time loop uses the cached tables of :func:`_update_table`, the same
    arithmetic but a float32 product (``cos_work`` and ``depth_amp_t`` float32 here give it too).
    """
    n_c = omega.shape[0]
    dc = np.empty(n_c)
    dsn = np.empty(n_c)
    cvec = np.empty(n_c)
    svec = np.empty(n_c)
    _phasor_steps(k, ds, dc, dsn)
    _cos_rows(t, s0, n_used, omega, k, phase, dc, dsn, cvec, svec, cos_work)
    _gemm(cos_work, n_used, depth_amp_t, table, 0, 0, table.shape[1], ramp)


@nb.njit(cache=True, error_model="numpy")
def _phasor_steps(k: np.ndarray, ds: float, dc: np.ndarray, dsn: np.ndarray) -> None:
    for i in range(k.shape[0]):
        dc[i] = math.cos(k[i] * ds)
        dsn[i] = math.sin(k[i] * ds)


@nb.njit(cache=True, error_model="numpy")
def level_bins(z_levels: np.ndarray, lbin: np.ndarray, inv_dz: np.ndarray) -> float:
    """Index of the z′ levels for a bracket search in O(1); returns 1/bin width.

    z_levels (n_l,) decreasing. Bins of width h (the finest level spacing) below
    z_levels[0]; lbin (:func:`_n_bins`,) ← the bracket l (z_levels[l + 1] ≤ z′ < z_levels[l])
    of each bin's midpoint: exact inside a bin when the levels are multiples of h from the top
    (the default levels are), a starting guess otherwise (:func:`_bracket` then walks).
    inv_dz (n_l − 1,) ← 1 / (z_levels[l] − z_levels[l + 1]).
    """
    n_l = z_levels.shape[0]
    h = np.inf
    for l in range(n_l - 1):
        inv_dz[l] = 1.0 / (z_levels[l] - z_levels[l + 1])
        h = min(h, z_levels[l] - z_levels[l + 1])
    if n_l < 2:
        lbin[:] = 0
        return 1.0
    for b in range(lbin.shape[0]):
        zm = z_levels[0] - (b + 0.5) * h
        l = 0
        while l < n_l - 2 and z_levels[l + 1] > zm:
            l += 1
        lbin[b] = l
    return 1.0 / h


@nb.njit(cache=True, error_model="numpy")
def level_affine(z_levels: np.ndarray, lbin: np.ndarray, inv_dz: np.ndarray) -> np.ndarray:
    """Per bin of :func:`level_bins`, (a, b) with the bracket's level fraction
    f = (z_l − ζ)/(z_l − z_l+1) = a − b ζ, l = lbin[bin]: array (n_bins, 2)."""
    lab = np.empty((lbin.shape[0], 2))
    for b in range(lbin.shape[0]):
        l = lbin[b]
        lab[b, 0] = z_levels[l] * inv_dz[l]
        lab[b, 1] = inv_dz[l]
    return lab


@nb.njit(cache=True, error_model="numpy")
def _aligned(z_levels: np.ndarray, inv_bin: float) -> bool:
    """All levels on the bins of :func:`level_bins` (then each bin lies in one bracket)."""
    for l in range(z_levels.shape[0]):
        m = (z_levels[0] - z_levels[l]) * inv_bin
        if abs(m - round(m)) > 1e-9:
            return False
    return True


@nb.njit(cache=True, inline="always", error_model="numpy")
def _bracket(zeta: float, z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float) -> int:
    """l with z_levels[l + 1] ≤ ζ < z_levels[l] for z_levels[-1] < ζ < z_levels[0] (the
    linear search's answer: the walks fix a bin index that rounding put one bin off); 0 at
    ζ = z_levels[0] and n_l − 2 at ζ = z_levels[-1]. Needs n_l ≥ 2."""
    b = int((z_levels[0] - zeta) * inv_bin)
    if b >= lbin.shape[0]:
        b = lbin.shape[0] - 1
    l = lbin[np.uint64(b)]
    while l > 0 and z_levels[np.uint64(l)] <= zeta:
        l -= 1
    while z_levels[np.uint64(l + 1)] > zeta:
        l += 1
    return l


@nb.njit(cache=True, error_model="numpy")
def _cols_needed(zeta_lo: float, z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float,
                 n_lc: int) -> int:
    """Table columns the pressure look-up reads for any ζ ≥ ``zeta_lo``."""
    n_l = z_levels.shape[0]
    if zeta_lo <= z_levels[n_l - 1]:
        return n_lc
    if zeta_lo >= z_levels[0]:
        return 2
    return min(3 + _bracket(zeta_lo, z_levels, lbin, inv_bin), n_lc)


@nb.njit(cache=True, error_model="numpy")
def _eta_range(tab: np.ndarray, n_rows: int, tmeta: np.ndarray, slot: int) -> None:
    emax = -np.inf
    emin = np.inf
    for r in range(n_rows):
        e = tab[r, 0]
        emax = max(emax, e)
        emin = min(emin, e)
    tmeta[slot, 1] = emax
    tmeta[slot, 2] = emin


# Phasors carried from table to table instead of exact cos/sin: at most this many complex
# multiplications (relative error ~2e-16 each) before an exact re-anchoring, and at most this
# many grid rows of shift per table. The old exact cos(θ) of a phase θ ~ ω t ~ 10⁴ rad carried
# an error ~|θ| ε ≈ 1e-12 itself, so this is below round-off of the direct evaluation.
_CHAIN = 256
_MAX_SHIFT = 8


@nb.njit(cache=True, error_model="numpy")
def _update_table(
    t: float, ramp: float, xmin: float, xmax: float, zmin: float, ds: float,
    omega: np.ndarray, k: np.ndarray, phase: np.ndarray, depth_amp_t: np.ndarray,
    z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float, tw: tuple,
) -> int:
    """Return the slot of the cached wave table at time t covering the grid rows ⌊xmin⌋ …
    ⌊xmax⌋ + 1 (positions along s in rows, x = s/ds: :func:`_place_zs`) with the z′ columns
    reachable from a hull whose lowest point is at z = ``zmin``.

    Slot q: tables[q] (n_s, n_lc), row r ↔ s = (imeta[q, 0] + r)·ds; imeta[q] = (first row
    index, rows, columns built, phasor chain length); tmeta[q] = (t, max η, min η over the
    rows); sph[q], eph[q] (2, n_c) the phasors e^{iθ} of its first row and of the row after
    its last. A request at a cached time extends the rows and columns it lacks; at a new time
    it replaces the older slot. More rows than n_s are cut at n_s (the look-up clamps beyond,
    as the table size from the hull's extent allows for ±20° of yaw). A new table half a step
    (tpar[0] = dt/2 > 0) after the other slot's starts from that slot's first-row phasors
    times e^{−iω dt/2} (tstep) and the row shift, not from cos/sin.
    """
    tables, tmeta, imeta, cos_work, cvec, svec, dc, dsn, sph, eph, tstep, tpar = tw
    n_s = tables.shape[1]
    n_lc = tables.shape[2]
    a = int(math.floor(xmin))
    b = int(math.floor(xmax)) + 1
    if b - a + 1 > n_s:
        b = a + n_s - 1
    slot = -1
    for q in range(2):
        if tmeta[q, 0] == t:
            slot = q
    fresh = slot < 0
    if fresh:
        t0 = tmeta[0, 0]
        t1 = tmeta[1, 0]
        slot = 0 if (t0 != t0 or (t1 == t1 and t0 <= t1)) else 1
    tab = tables[slot]
    if not fresh:
        j0 = imeta[slot, 0]
        n = imeta[slot, 1]
        nc = imeta[slot, 2]
        lo = min(a, j0)
        hi = max(b, j0 + n - 1)
        if hi - lo + 1 > n_s:
            fresh = True
        elif lo < j0 or hi > j0 + n - 1:
            if lo < j0:
                sh = j0 - lo
                for r in range(n - 1, -1, -1):
                    for c in range(nc):
                        tab[r + sh, c] = tab[r, c]
                if sh <= _MAX_SHIFT and imeta[slot, 3] + sh <= _CHAIN:
                    _load_phasor(sph, slot, cvec, svec)
                    _rotate(cvec, svec, dc, dsn, sh, True)
                    imeta[slot, 3] += sh
                else:
                    _exact_phasor(t, lo * ds, omega, k, phase, cvec, svec)
                    imeta[slot, 3] = 0
                _store_phasor(cvec, svec, sph, slot)
                _recur(sh, dc, dsn, cvec, svec, cos_work)
                _gemm(cos_work, sh, depth_amp_t, tab, 0, 0, nc, ramp)
            if hi > j0 + n - 1:
                m = hi - (j0 + n - 1)
                _load_phasor(eph, slot, cvec, svec)
                _recur(m, dc, dsn, cvec, svec, cos_work)
                _store_phasor(cvec, svec, eph, slot)
                _gemm(cos_work, m, depth_amp_t, tab, j0 + n - lo, 0, nc, ramp)
            imeta[slot, 0] = lo
            imeta[slot, 1] = hi - lo + 1
            _eta_range(tab, hi - lo + 1, tmeta, slot)
        if not fresh:
            m = _cols_needed(zmin - tmeta[slot, 1] - _EPS_Z, z_levels, lbin, inv_bin, n_lc)
            if m > nc:
                _load_phasor(sph, slot, cvec, svec)
                _recur(imeta[slot, 1], dc, dsn, cvec, svec, cos_work)
                _gemm(cos_work, imeta[slot, 1], depth_amp_t, tab, 0, nc, m, ramp)
                imeta[slot, 2] = m
            return slot
    n = b - a + 1
    o = 1 - slot
    half = tpar[0]
    to = tmeta[o, 0]
    da = a - imeta[o, 0]
    if (half > 0.0 and to == to and abs(t - to - half) <= 1e-9 * half
            and abs(da) <= _MAX_SHIFT and imeta[o, 3] + 1 + abs(da) <= _CHAIN):
        _load_phasor(sph, o, cvec, svec)
        _rotate(cvec, svec, tstep[0], tstep[1], 1, False)
        _rotate(cvec, svec, dc, dsn, abs(da), da < 0)
        imeta[slot, 3] = imeta[o, 3] + 1 + abs(da)
    else:
        _exact_phasor(t, a * ds, omega, k, phase, cvec, svec)
        imeta[slot, 3] = 0
    _store_phasor(cvec, svec, sph, slot)
    _recur(n, dc, dsn, cvec, svec, cos_work)
    _store_phasor(cvec, svec, eph, slot)
    _gemm(cos_work, n, depth_amp_t, tab, 0, 0, 1, ramp)
    tmeta[slot, 0] = t
    imeta[slot, 0] = a
    imeta[slot, 1] = n
    _eta_range(tab, n, tmeta, slot)
    m = _cols_needed(zmin - tmeta[slot, 1] - _EPS_Z, z_levels, lbin, inv_bin, n_lc)
    _gemm(cos_work, n, depth_amp_t, tab, 0, 1, m, ramp)
    imeta[slot, 2] = max(m, 1)
    return slot


@nb.njit(cache=True, error_model="numpy")
def time_phasor(omega: np.ndarray, half_dt: float, tw: tuple) -> None:
    """Set the half-step phasors e^{−iω dt/2} of the table cache ``tw`` and forget its
    tables (called by :func:`simulate` before the time loop)."""
    tmeta, tstep, tpar = tw[1], tw[10], tw[11]
    for i in range(omega.shape[0]):
        tstep[0, i] = math.cos(omega[i] * half_dt)
        tstep[1, i] = -math.sin(omega[i] * half_dt)
    tpar[0] = half_dt
    for q in range(2):
        tmeta[q, 0] = np.nan


@nb.njit(cache=True, inline="always", error_model="numpy")
def _interp(tab: np.ndarray, s0: float, inv_ds: float, n: int, s: float, col: int) -> float:
    """Linear interpolation of column ``col`` of the first ``n`` rows (row j at s0 + j ds)."""
    return _interp_rows(tab, n, (s - s0) * inv_ds, col)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _row_bracket(x: float, j_max: int) -> tuple[int, float]:
    """The row bracket (j, f) of x rows from row 0 (the value is row j · (1 − f) + row
    j + 1 · f), clamped to the table as :func:`_interp_rows` clamps it, without branches:
    x ≤ 0 gives j = 0, f = 0 (row 0); x ≥ j_max + 1 gives j = j_max, f = 1 (the last row);
    j_max = n − 2 for n rows."""
    x = max(x, 0.0)
    j = min(int(x), j_max)
    return j, min(x - j, 1.0)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _interp_rows(tab: np.ndarray, n: int, x: float, col: int) -> float:
    """Linear interpolation of column ``col`` of the first ``n`` rows at x rows from row 0,
    clamped to the end rows."""
    if x <= 0.0:
        return tab[0, col]
    if x >= n - 1:
        return tab[n - 1, col]
    j = int(x)
    f = x - j
    return tab[j, col] * (1.0 - f) + tab[j + 1, col] * f


@nb.njit(cache=True, error_model="numpy")
def _n_bins(z_levels: np.ndarray) -> int:
    n_l = z_levels.shape[0]
    if n_l < 2:
        return 1
    h = np.inf
    for l in range(n_l - 1):
        h = min(h, z_levels[l] - z_levels[l + 1])
    return int((z_levels[0] - z_levels[n_l - 1]) / h) + 2
